//! The single-station (short-collar) axial correction: per shot, keep gravity and the
//! transverse field h_x, h_y and replace the axial h_z by the value z that minimises
//!
//! `J(z) = r₁² + r₂²`, `r₁ = (|B(z)| − F)/σ₁`, `r₂ = (δ(g, B(z)) − δ_ref)/σ₂`,
//! `B(z) = (h_x, h_y, z)`,
//!
//! with `σ₁² = σ_F² + σ_F,random² + σ_h²` and `σ₂² = σ_δ² + σ_δ,random² + (σ_h/F)² +
//! (σ_g/|g|)²`: the reference's common and per-shot σ and the shot's sensor noise as it
//! moves |B| and δ. Near a horizontal tool J has a second minimum, the mirror root
//! (azimuth A → 180° − A); the minimum nearest the measured h_z is taken, never the other.
//!
//! The corrected azimuth's variance is first order (Gauss–Newton): with θ the reference
//! (F, δ_ref) and the readings (g, h_x, h_y), `dz/dθ = −(Σ_k ∂r_k/∂z · ∂r_k/∂θ)/I`,
//! `I = Σ_k (∂r_k/∂z)²`, and `dA/dθ = ∂A/∂θ + ∂A/∂h_z · dz/dθ`. As the tool points
//! magnetic east–west at high inclination both ∂r_k/∂z vanish, I → 0, and the azimuth's
//! σ grows without bound: such a shot is weak, and named.

use super::angles::{self, Graded};
use super::{Corrected, Setup, Shot, SIGMA_FLOOR};
use crate::base::warning::Warning;
use nalgebra::Vector3;

/// Scan points over the search interval for the minima of J (each then refined).
const SCAN: usize = 4096;
/// A shot whose axial component the reference constrains by no better than the field
/// itself (σ_z > F) is not determined.
const NOT_DETERMINED: f64 = 1.0;
/// A corrected shot whose combined misfit √J exceeds this many σ is named.
const MISFIT: f64 = 5.0;

/// The weights σ₁ (field units) and σ₂ (radians) of a shot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    pub s1: f64,
    pub s2: f64,
}

impl Weights {
    pub fn new(s: &Setup, g: &Vector3<f64>) -> Weights {
        let sg = &s.sigma;
        let s1 = (sg.f * sg.f + sg.f_random * sg.f_random + s.noise_h * s.noise_h).sqrt();
        let dip2 = sg.dip_deg.to_radians().powi(2) + sg.dip_random_deg.to_radians().powi(2);
        let gn = g.norm().max(f64::MIN_POSITIVE);
        let s2 = (dip2 + (s.noise_h / s.field).powi(2) + (s.noise_g / gn).powi(2)).sqrt();
        Weights { s1: s1.max(s.floor_f()), s2: s2.max(SIGMA_FLOOR) }
    }
}

/// The two residuals at z and their derivatives in z, with the total and dip graded.
struct Eval {
    r: [f64; 2],
    dz: [f64; 2],
    total: Graded,
    dip: Graded,
}

fn eval(g: &Vector3<f64>, h: &Vector3<f64>, z: f64, field: f64, dip_ref: f64, w: &Weights) -> Option<Eval> {
    let b = Vector3::new(h.x, h.y, z);
    let total = angles::total(&b);
    let dip = angles::dip(g, &b)?;
    let r = [(total.value - field) / w.s1, (dip.value - dip_ref) / w.s2];
    let dz = [total.d_h.z / w.s1, dip.d_h.z / w.s2];
    Some(Eval { r, dz, total, dip })
}

/// The fitted axial component of a shot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialFit {
    /// The corrected h_z (field units).
    pub z: f64,
    /// Gauss–Newton information `I` on z (1/field units²).
    pub info: f64,
    /// The minimised J.
    pub cost: f64,
}

/// The minimum of J nearest the measured h_z, or why there is none worth taking.
pub fn fit(g: &Vector3<f64>, h: &Vector3<f64>, s: &Setup) -> Result<AxialFit, String> {
    let w = Weights::new(s, g);
    let (field, dip_ref) = (s.field, s.dip_ref());
    let bh = h.x.hypot(h.y);
    if bh > field + 3.0 * w.s1 {
        return Err(format!(
            "its transverse field {bh:.6} exceeds the reference {field:.6} by more than 3σ: no axial component gives the reference total field (interference across the tool, or a wrong reference)"
        ));
    }
    let slope = |z: f64| eval(g, h, z, field, dip_ref, &w).map(|e| e.r[0] * e.dz[0] + e.r[1] * e.dz[1]);
    // every minimum of J lies where |B| is within reach of F; J grows beyond
    let span = 2.0 * field + h.z.abs() + bh;
    let at = |k: usize| -span + 2.0 * span * k as f64 / SCAN as f64;
    let mut minima: Vec<f64> = Vec::new();
    let mut prev = (at(0), slope(at(0)));
    for k in 1..=SCAN {
        let z = at(k);
        let d = slope(z);
        if let (Some(a), Some(b)) = (prev.1, d) {
            if a < 0.0 && b >= 0.0 {
                minima.push(bisect(&slope, prev.0, z));
            }
        }
        prev = (z, d);
    }
    let z = minima
        .into_iter()
        .min_by(|a, b| (a - h.z).abs().total_cmp(&(b - h.z).abs()))
        .ok_or("J has no minimum (the field is parallel to gravity)")?;
    let e = eval(g, h, z, field, dip_ref, &w).ok_or("the corrected field is parallel to gravity")?;
    let info = e.dz[0] * e.dz[0] + e.dz[1] * e.dz[1];
    if !(info.is_finite() && info > 0.0 && 1.0 / info.sqrt() <= NOT_DETERMINED * field) {
        return Err(
            "its axial component is not determined: neither the total field nor the dip changes with it (the tool points magnetic east–west, near horizontal)".into(),
        );
    }
    Ok(AxialFit { z, info, cost: e.r[0] * e.r[0] + e.r[1] * e.r[1] })
}

/// A root of a slope that is negative at `a` and not negative at `b`, to the last bits.
fn bisect(slope: &dyn Fn(f64) -> Option<f64>, mut a: f64, mut b: f64) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        match slope(m) {
            Some(d) if d < 0.0 => a = m,
            _ => b = m,
        }
    }
    0.5 * (a + b)
}

/// The corrected azimuth (radians) and its gradient with respect to
/// `θ = (F, δ_ref [rad], g_x, g_y, g_z, h_x, h_y)` through the fitted z (see the module docs).
pub fn azimuth_gradient(g: &Vector3<f64>, h: &Vector3<f64>, z: f64, s: &Setup) -> Option<(f64, [f64; 7])> {
    let w = Weights::new(s, g);
    let e = eval(g, h, z, s.field, s.dip_ref(), &w)?;
    let info = e.dz[0] * e.dz[0] + e.dz[1] * e.dz[1];
    let a = angles::azimuth(g, &Vector3::new(h.x, h.y, z))?;
    // ∂r_k/∂θ for θ = F, δ_ref, g_x, g_y, g_z, h_x, h_y
    let mut dr = [[0.0; 7]; 2];
    dr[0][0] = -1.0 / w.s1;
    dr[1][1] = -1.0 / w.s2;
    for k in 0..3 {
        dr[1][2 + k] = e.dip.d_g[k] / w.s2;
    }
    for k in 0..2 {
        dr[0][5 + k] = e.total.d_h[k] / w.s1;
        dr[1][5 + k] = e.dip.d_h[k] / w.s2;
    }
    let direct = [0.0, 0.0, a.d_g.x, a.d_g.y, a.d_g.z, a.d_h.x, a.d_h.y];
    let grad = std::array::from_fn(|j| {
        let dz = -(e.dz[0] * dr[0][j] + e.dz[1] * dr[1][j]) / info;
        direct[j] + a.d_h.z * dz
    });
    Some((a.value, grad))
}

/// The corrected azimuth's variance (rad²) from its gradient: F and δ_ref with the
/// reference's common and per-shot σ, g and h_x, h_y with the sensor noise.
pub fn azimuth_variance(grad: &[f64; 7], s: &Setup) -> f64 {
    let sg = &s.sigma;
    let vf = sg.f * sg.f + sg.f_random * sg.f_random;
    let vd = sg.dip_deg.to_radians().powi(2) + sg.dip_random_deg.to_radians().powi(2);
    let (vg, vh) = (s.noise_g * s.noise_g, s.noise_h * s.noise_h);
    grad[0] * grad[0] * vf
        + grad[1] * grad[1] * vd
        + (2..5).map(|j| grad[j] * grad[j] * vg).sum::<f64>()
        + (5..7).map(|j| grad[j] * grad[j] * vh).sum::<f64>()
}

/// One shot's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct AxialShot {
    pub fit: Result<AxialFit, String>,
    /// Corrected azimuth and its σ (degrees); σ infinite where the azimuth is not defined.
    pub azimuth: Option<(f64, f64)>,
}

/// The axial correction of one shot.
pub fn axial_shot(shot: &Shot, s: &Setup) -> AxialShot {
    let fit = if shot.g.norm() > 0.0 { fit(&shot.g, &shot.h, s) } else { Err("its gravity reading is zero".into()) };
    let azimuth = fit.as_ref().ok().and_then(|f| {
        let (a, grad) = azimuth_gradient(&shot.g, &shot.h, f.z, s)?;
        Some((a.to_degrees(), azimuth_variance(&grad, s).sqrt().to_degrees()))
    });
    AxialShot { fit, azimuth }
}

impl AxialShot {
    pub(super) fn corrected(&self, shot: &Shot, s: &Setup) -> Corrected {
        match &self.fit {
            Ok(f) => {
                let mut c = Corrected::new(shot.line, s, &shot.g, Vector3::new(shot.h.x, shot.h.y, f.z), self.azimuth);
                c.delta_bz = Some(shot.h.z - f.z);
                c
            }
            Err(_) => Corrected::uncorrected(shot.line),
        }
    }
}

/// The shots that were not corrected, with why, as one warning per reason.
pub(super) fn notices(shots: &[Shot], results: &[AxialShot], s: &Setup, out: &mut Vec<Warning>) {
    let mut by_reason: Vec<(String, Vec<usize>)> = Vec::new();
    for (shot, r) in shots.iter().zip(results) {
        if let Err(why) = &r.fit {
            let why = if why.starts_with("its transverse") {
                "its transverse field exceeds the reference by more than 3σ: no axial component gives the reference total field (interference across the tool, or a wrong reference)".to_string()
            } else {
                why.clone()
            };
            match by_reason.iter_mut().find(|(w, _)| *w == why) {
                Some((_, l)) => l.push(shot.line),
                None => by_reason.push((why, vec![shot.line])),
            }
        }
    }
    let misfit: Vec<usize> =
        shots.iter().zip(results).filter(|(_, r)| r.fit.as_ref().is_ok_and(|f| f.cost > MISFIT * MISFIT)).map(|(s, _)| s.line).collect();
    if !misfit.is_empty() {
        out.push(Warning::AxialMisfit { lines: misfit, limit_sigma: MISFIT });
    }
    for (reason, lines) in by_reason {
        out.push(Warning::NotCorrected { lines, reason, field: s.field, dip_deg: s.dip_deg });
    }
}
