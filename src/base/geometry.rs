//! Frames, table kinematics and fields (docs/MODEL.md §1).
//!
//! Lab frame L is NED (x magnetic north, y east, z down). The table is a ZYZ gimbal,
//! outer → middle → inner: `R_LB(α_I, α_M, α_O) = Rz(α_O)·Ry(α_M)·Rz(α_I)`, and a field
//! `v_L` reads `v_B = R_LBᵀ·v_L` in the body frame. Angles are radians here; the
//! user-facing [`Orientation`] is in degrees.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Active right-handed rotation about x.
pub fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Active right-handed rotation about y.
pub fn ry(a: f64) -> Matrix3<f64> {
    ry_sc(a.sin_cos())
}

/// Active right-handed rotation about z.
pub fn rz(a: f64) -> Matrix3<f64> {
    rz_sc(a.sin_cos())
}

/// [`ry`] from the angle's (sine, cosine).
pub fn ry_sc((s, c): (f64, f64)) -> Matrix3<f64> {
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// [`rz`] from the angle's (sine, cosine).
pub fn rz_sc((s, c): (f64, f64)) -> Matrix3<f64> {
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `R_LB` from the (sine, cosine) of α_I, α_M, α_O (radians): the same products as
/// [`Orientation::rotation`], for callers that reuse some of the three.
pub fn rotation_sc(i: (f64, f64), m: (f64, f64), o: (f64, f64)) -> Matrix3<f64> {
    rz_sc(o) * ry_sc(m) * rz_sc(i)
}

/// A table orientation in degrees: inner (roll), middle (inclination), outer (azimuth).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Orientation {
    pub alpha_i_deg: f64,
    pub alpha_m_deg: f64,
    pub alpha_o_deg: f64,
}

impl Orientation {
    pub fn new(alpha_i_deg: f64, alpha_m_deg: f64, alpha_o_deg: f64) -> Self {
        Orientation { alpha_i_deg, alpha_m_deg, alpha_o_deg }
    }
    /// `R_LB = Rz(α_O)·Ry(α_M)·Rz(α_I)`.
    pub fn rotation(&self) -> Matrix3<f64> {
        let sc = |deg: f64| deg.to_radians().sin_cos();
        rotation_sc(sc(self.alpha_i_deg), sc(self.alpha_m_deg), sc(self.alpha_o_deg))
    }
    /// Unit gravity in the body frame, `R_LBᵀ·(0, 0, 1)`.
    pub fn gravity(&self) -> Vector3<f64> {
        self.rotation().transpose() * gravity_lab()
    }
    /// Unit Earth field in the body frame for dip `dip_deg`, `R_LBᵀ·(cos δ, 0, sin δ)`.
    pub fn field(&self, dip_deg: f64) -> Vector3<f64> {
        self.rotation().transpose() * field_lab(dip_deg.to_radians())
    }
}

/// Unit gravity in NED (drilling convention: a tool pointing down reads +1 on z).
pub fn gravity_lab() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, 1.0)
}

/// Unit Earth field in NED, `(cos δ, 0, sin δ)`, δ positive down.
pub fn field_lab(dip: f64) -> Vector3<f64> {
    Vector3::new(dip.cos(), 0.0, dip.sin())
}

/// Tool face `atan2(v_y, −v_x)` (radians); gravity tool face is α_I on the table.
pub fn toolface(v: &Vector3<f64>) -> f64 {
    v.y.atan2(-v.x)
}

/// Inclination of the roll (z) axis from gravity, `acos(g_z/|g|)` (radians).
pub fn inclination(g: &Vector3<f64>) -> f64 {
    (g.z / g.norm()).clamp(-1.0, 1.0).acos()
}

/// Dip from a pair of readings, the paper's (24): `asin(g·h/(|g||h|))` (radians).
pub fn dip(g: &Vector3<f64>, h: &Vector3<f64>) -> f64 {
    (g.dot(h) / (g.norm() * h.norm())).clamp(-1.0, 1.0).asin()
}

/// Magnetic azimuth of the tool (z) axis from body-frame g and h (radians, [0, 2π)).
///
/// Down `d = g/|g|`, east `e = d×h/|d×h|`, north `n = e×d`; azimuth is
/// `atan2(e_z, n_z)`, which is α_O on the table. `None` where the tool axis is
/// within 1e-6 rad of vertical or the field is parallel to gravity.
pub fn azimuth(g: &Vector3<f64>, h: &Vector3<f64>) -> Option<f64> {
    let d = g.normalize();
    let e = d.cross(h);
    if e.norm() < 1e-9 * h.norm() {
        return None;
    }
    let e = e.normalize();
    let n = e.cross(&d);
    if (e.z * e.z + n.z * n.z).sqrt() < 1e-6 {
        return None;
    }
    Some(modulo(e.z.atan2(n.z), std::f64::consts::TAU))
}

/// The direction of a reading (a zero vector stays zero).
pub fn unit(v: &[f64; 3]) -> Vector3<f64> {
    let v = Vector3::from(*v);
    v / v.norm().max(1e-300)
}

/// The angle between two unit vectors (degrees).
pub fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
}

/// Wraps an angle in degrees to [−period/2, period/2).
pub fn wrap_deg(x: f64, period: f64) -> f64 {
    modulo(x + period / 2.0, period) - period / 2.0
}

/// `x.rem_euclid(period)` (period > 0), bit for bit, without its `fmod` call where
/// |x| < period (every angle here): there `x % period` is x itself, exactly.
#[inline]
pub fn modulo(x: f64, period: f64) -> f64 {
    if (0.0..period).contains(&x) {
        x
    } else if x < 0.0 && x > -period {
        x + period
    } else {
        x.rem_euclid(period)
    }
}

/// Angle of a rotation matrix about each ZYX axis, for `R = Rz(ψ)·Ry(θ)·Rx(φ)`:
/// returns (φ, θ, ψ) in radians.
pub fn zyx_angles(r: &Matrix3<f64>) -> (f64, f64, f64) {
    let theta = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    let phi = r[(2, 1)].atan2(r[(2, 2)]);
    let psi = r[(1, 0)].atan2(r[(0, 0)]);
    (phi, theta, psi)
}

/// Mean and standard deviation of the dip (24) over the rows (every `stride`-th).
pub fn dip_stats(g: &[Vector3<f64>], h: &[Vector3<f64>], stride: usize) -> (f64, f64) {
    dip_stats_of(g.len().min(h.len()), stride, |i| (g[i], h[i]))
}

/// [`dip_stats`] of `n` rows whose pair of readings `pair(i)` gives.
pub fn dip_stats_of(n: usize, stride: usize, pair: impl Fn(usize) -> (Vector3<f64>, Vector3<f64>) + Sync) -> (f64, f64) {
    let stride = stride.max(1);
    let block = |rows: std::ops::Range<usize>| {
        let mut w = crate::base::stats::Welford::default();
        for i in rows {
            let (g, h) = pair(i * stride);
            w.add(dip(&g, &h).to_degrees());
        }
        w
    };
    let w = crate::base::blocks::fold(n.div_ceil(stride), block, |a, b| a.merge(b)).unwrap_or_default();
    if w.n == 0.0 {
        (f64::NAN, f64::NAN)
    } else {
        (w.mean, w.std())
    }
}
