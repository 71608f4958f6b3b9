//! The calibration model and its residuals: the one source of truth used by the
//! optimizer (profile sensitivities), the calibrator and the simulator.
//!
//! Per triad (docs/MODEL.md §2): `c = A·(raw − b)`, `A = R·M`,
//! `M = [[m_xx, m_xy, m_xz], [0, m_yy, m_yz], [0, 0, m_zz]]`,
//! `R = Rz(ψ)·Ry(θ)·Rx(φ)`.
//!
//! Residuals (docs/MODEL.md §3), written once, generic over [`Real`] so that the same code runs
//! on `f64` and on forward-mode [`Dual`] numbers for exact Jacobians:
//! - sensor frame: `e_sf = |M(r − b)| − F`;
//! - Z-axis alignment: `e_za = [Ry(θ)·Rx(φ)·c]_z` (minus its roll-group mean);
//! - X-axis alignment: `e_xa = û × (Rz(ψ)·c)_xy`, the cross-track component of the
//!   in-plane field relative to the expected tool-face direction `û = (−cos t, sin t)`.

pub use crate::base::dual::{gradient, Dual, Real};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

pub use crate::base::params::{NOMINAL_SF, PARAM_NAMES, SF_NAMES};

/// Ortho-normalized reading `M·(r − b)`; `p = [m_xx, m_xy, m_xz, m_yy, m_yz, m_zz, b_x, b_y, b_z]`.
pub fn ortho<T: Real>(p: &[T; 9], r: &[T; 3]) -> [T; 3] {
    let u = [r[0] - p[6], r[1] - p[7], r[2] - p[8]];
    [p[0] * u[0] + p[1] * u[1] + p[2] * u[2], p[3] * u[1] + p[4] * u[2], p[5] * u[2]]
}

/// Sensor-frame residual `e_sf = |M(r − b)| − F` (field units).
pub fn sf_residual<T: Real>(p: &[T; 9], r: &[T; 3], field: f64) -> T {
    let y = ortho(p, r);
    (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt() - T::cst(field)
}

/// `Ry(θ)·Rx(φ)·c`, the Z-axis alignment of an ortho-normalized reading.
pub fn z_align<T: Real>(phi: T, theta: T, c: &[T; 3]) -> [T; 3] {
    let (sp, cp) = (phi.sin(), phi.cos());
    let (st, ct) = (theta.sin(), theta.cos());
    let (x, y, z) = (c[0], cp * c[1] - sp * c[2], sp * c[1] + cp * c[2]);
    [ct * x + st * z, y, ct * z - st * x]
}

/// `Rz(ψ)·c`, the X-axis alignment.
pub fn x_align<T: Real>(psi: T, c: &[T; 3]) -> [T; 3] {
    let (s, k) = (psi.sin(), psi.cos());
    [k * c[0] - s * c[1], s * c[0] + k * c[1], c[2]]
}

/// Z-axis alignment residual before the group mean: `[Ry(θ)·Rx(φ)·c]_z`.
pub fn za_residual<T: Real>(phi: T, theta: T, c: &[T; 3]) -> T {
    z_align(phi, theta, c)[2]
}

/// X-axis alignment residual: cross-track component of `(Rz(ψ)·c)_xy` relative to the
/// expected tool-face direction `û = (−cos t, sin t)` (so that `atan2(v_y, −v_x) = t`).
/// Its derivative in ψ at alignment is the lever arm `|c_xy|`.
pub fn xa_residual<T: Real>(psi: T, c: &[T; 3], expected_toolface: f64) -> T {
    let v = x_align(psi, c);
    let (ux, uy) = (-expected_toolface.cos(), expected_toolface.sin());
    T::cst(ux) * v[1] - T::cst(uy) * v[0]
}

/// Calibration of one triad: `c = R·M·(raw − b)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct TriadCal {
    /// `[m_xx, m_xy, m_xz, m_yy, m_yz, m_zz]`.
    pub m: [f64; 6],
    pub b: [f64; 3],
    /// Rotation angles (radians).
    pub phi: f64,
    pub theta: f64,
    pub psi: f64,
}

impl Default for TriadCal {
    fn default() -> Self {
        TriadCal::from_sf(&NOMINAL_SF)
    }
}

impl TriadCal {
    /// The nine sensor-frame parameters in vector order.
    pub fn sf(&self) -> [f64; 9] {
        let (m, b) = (self.m, self.b);
        [m[0], m[1], m[2], m[3], m[4], m[5], b[0], b[1], b[2]]
    }
    /// All twelve parameters in [`PARAM_NAMES`] order (angles in radians).
    pub fn params(&self) -> [f64; 12] {
        let s = self.sf();
        std::array::from_fn(|k| if k < 9 { s[k] } else { [self.phi, self.theta, self.psi][k - 9] })
    }
    /// From twelve parameters in [`PARAM_NAMES`] order (angles in radians).
    pub fn from_params(p: &[f64; 12]) -> Self {
        TriadCal { m: [p[0], p[1], p[2], p[3], p[4], p[5]], b: [p[6], p[7], p[8]], phi: p[9], theta: p[10], psi: p[11] }
    }
    pub fn from_sf(p: &[f64; 9]) -> Self {
        TriadCal { m: [p[0], p[1], p[2], p[3], p[4], p[5]], b: [p[6], p[7], p[8]], phi: 0.0, theta: 0.0, psi: 0.0 }
    }
    /// These m and b with the angles of `other`.
    pub fn with_angles(self, other: &TriadCal) -> Self {
        TriadCal { phi: other.phi, theta: other.theta, psi: other.psi, ..self }
    }
    pub fn m_matrix(&self) -> Matrix3<f64> {
        let m = self.m;
        Matrix3::new(m[0], m[1], m[2], 0.0, m[3], m[4], 0.0, 0.0, m[5])
    }
    pub fn r_matrix(&self) -> Matrix3<f64> {
        crate::base::geometry::rz(self.psi) * crate::base::geometry::ry(self.theta) * crate::base::geometry::rx(self.phi)
    }
    /// `A = R·M`.
    pub fn a_matrix(&self) -> Matrix3<f64> {
        self.r_matrix() * self.m_matrix()
    }
    /// Corrected reading `c = R·M·(raw − b)`, through the same residual code.
    pub fn apply(&self, raw: &Vector3<f64>) -> Vector3<f64> {
        let c = ortho(&self.sf(), &[raw.x, raw.y, raw.z]);
        let c = x_align(self.psi, &z_align(self.phi, self.theta, &c));
        Vector3::new(c[0], c[1], c[2])
    }
    /// [`TriadCal::apply`] for many readings: `A = R·M` formed once (equal to 1e-15).
    pub fn corrector(&self) -> impl Fn(&Vector3<f64>) -> Vector3<f64> {
        let (a, b) = (self.a_matrix(), Vector3::from(self.b));
        move |raw| a * (raw - b)
    }
    /// The calibration that inverts `raw = A⁻¹·v + b`: `A = R·M` by QR decomposition
    /// (M upper triangular with positive diagonal; every invertible A with det > 0 has one).
    pub fn from_matrix(a: &Matrix3<f64>, b: [f64; 3]) -> Option<Self> {
        if a.determinant() <= 0.0 {
            return None;
        }
        let qr = a.qr();
        let (mut q, mut r) = (qr.q(), qr.r());
        for k in 0..3 {
            if r[(k, k)] < 0.0 {
                r.row_mut(k).neg_mut();
                q.column_mut(k).neg_mut();
            }
        }
        let (phi, theta, psi) = crate::base::geometry::zyx_angles(&q);
        Some(TriadCal { m: [r[(0, 0)], r[(0, 1)], r[(0, 2)], r[(1, 1)], r[(1, 2)], r[(2, 2)]], b, phi, theta, psi })
    }
}

/// The derivatives of a function of the ortho-normalized reading `c = M(r − b)` with
/// respect to the nine sensor-frame parameters and the reading, given its gradient `w`
/// in c and `u = r − b`: `∂f/∂m_ab = w_a·u_b`, `∂f/∂b = −Mᵀw`, `∂f/∂r = Mᵀw`.
pub fn through_ortho(p: &[f64; 9], u: &[f64; 3], w: &[f64; 3]) -> ([f64; 9], [f64; 3]) {
    let dr = [p[0] * w[0], p[1] * w[0] + p[3] * w[1], p[2] * w[0] + p[4] * w[1] + p[5] * w[2]];
    (([w[0] * u[0], w[0] * u[1], w[0] * u[2], w[1] * u[1], w[1] * u[2], w[2] * u[2], -dr[0], -dr[1], -dr[2]]), dr)
}

/// [`sf_residual`] with its exact derivatives: `(e, ∂e/∂p, ∂e/∂r)`. The hot loops use this;
/// it is checked against the dual-number derivatives of [`sf_residual`] (tests/model.rs).
pub fn sf_residual_grad(p: &[f64; 9], r: &[f64; 3], field: f64) -> (f64, [f64; 9], [f64; 3]) {
    let u = [r[0] - p[6], r[1] - p[7], r[2] - p[8]];
    let y = [p[0] * u[0] + p[1] * u[1] + p[2] * u[2], p[3] * u[1] + p[4] * u[2], p[5] * u[2]];
    let n = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
    let w = if n > 0.0 { [y[0] / n, y[1] / n, y[2] / n] } else { [0.0; 3] };
    let (dp, dr) = through_ortho(p, &u, &w);
    (n - field, dp, dr)
}

/// Sines and cosines of the alignment angles (φ, θ, ψ), once for many rows.
#[derive(Debug, Clone, Copy)]
pub struct Angles {
    pub phi: (f64, f64),
    pub theta: (f64, f64),
    pub psi: (f64, f64),
}

impl Angles {
    pub fn new(phi: f64, theta: f64, psi: f64) -> Self {
        Angles { phi: phi.sin_cos(), theta: theta.sin_cos(), psi: psi.sin_cos() }
    }
}

/// [`za_residual`] with its exact derivatives: `(z, ∂z/∂(φ, θ), ∂z/∂c)`.
pub fn za_residual_grad(a: &Angles, c: &[f64; 3]) -> (f64, [f64; 2], [f64; 3]) {
    let ((sp, cp), (st, ct)) = (a.phi, a.theta);
    let (x, y, zz) = (c[0], cp * c[1] - sp * c[2], sp * c[1] + cp * c[2]);
    (ct * zz - st * x, [ct * y, -st * zz - ct * x], [-st, ct * sp, ct * cp])
}

/// [`xa_residual`] of the Z-aligned reading with its exact derivatives:
/// `(w, ∂w/∂ψ, ∂w/∂(φ, θ), ∂w/∂c)`, where `w = xa_residual(ψ, z_align(φ, θ, c), t)`
/// and `an` holds (φ, θ, ψ); `(sin, cos)` of the expected tool face t.
pub fn xa_residual_grad(an: &Angles, c: &[f64; 3], (t_sin, t_cos): (f64, f64)) -> (f64, f64, [f64; 2], [f64; 3]) {
    let ((sp, cp), (st, ct), (s, k)) = (an.phi, an.theta, an.psi);
    let (ux, uy) = (-t_cos, t_sin);
    let (x, y, zz) = (c[0], cp * c[1] - sp * c[2], sp * c[1] + cp * c[2]);
    let a = [ct * x + st * zz, y, ct * zz - st * x];
    let v = [k * a[0] - s * a[1], s * a[0] + k * a[1]];
    let w = ux * v[1] - uy * v[0];
    let qa = [ux * s - uy * k, ux * k + uy * s]; // ∂w/∂a (its z part is 0)
    let da_phi = [st * y, -zz];
    let da_theta = [-st * x + ct * zz, 0.0];
    let dc = [qa[0] * ct, qa[0] * st * sp + qa[1] * cp, qa[0] * st * cp - qa[1] * sp];
    (w, ux * v[0] + uy * v[1], [qa[0] * da_phi[0] + qa[1] * da_phi[1], qa[0] * da_theta[0] + qa[1] * da_theta[1]], dc)
}
