//! The survey quantities a correction fits and reports — total field, dip and magnetic
//! azimuth of corrected body-frame readings — each with its exact gradient, so that the
//! fits' Jacobians and the azimuth's propagated σ come from one place (checked against
//! central differences in tests/correct.rs).

use nalgebra::Vector3;

/// A value and its gradients with respect to the gravity and the field readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Graded {
    pub value: f64,
    pub d_g: Vector3<f64>,
    pub d_h: Vector3<f64>,
}

/// Total field `|h|` and its gradient `h/|h|` (zero for a zero field).
pub fn total(h: &Vector3<f64>) -> Graded {
    let t = h.norm();
    let d_h = if t > 0.0 { h / t } else { Vector3::zeros() };
    Graded { value: t, d_g: Vector3::zeros(), d_h }
}

/// Dip `δ = asin(s)`, `s = g·h/(|g||h|)` (radians), with
/// `∂s/∂h = g/(|g||h|) − s·h/|h|²`, `∂s/∂g = h/(|g||h|) − s·g/|g|²` and `∂δ = ∂s/cos δ`.
/// `None` where the field is parallel to gravity (cos δ = 0) or a reading is zero.
pub fn dip(g: &Vector3<f64>, h: &Vector3<f64>) -> Option<Graded> {
    let (ng, nh) = (g.norm(), h.norm());
    if ng == 0.0 || nh == 0.0 {
        return None;
    }
    let s = (g.dot(h) / (ng * nh)).clamp(-1.0, 1.0);
    let c = (1.0 - s * s).sqrt();
    if c < 1e-12 {
        return None;
    }
    let d_h = (g / (ng * nh) - h * (s / (nh * nh))) / c;
    let d_g = (h / (ng * nh) - g * (s / (ng * ng))) / c;
    Some(Graded { value: s.asin(), d_g, d_h })
}

/// Magnetic azimuth of the tool axis (radians, [0, 2π)): the formula of
/// [`crate::base::geometry::azimuth`] in closed form,
/// `A = atan2(|g|(g_x h_y − g_y h_x), h_z(g_x² + g_y²) − g_z(g_x h_x + g_y h_y))`,
/// with its gradient `dA = (den·d num − num·d den)/(num² + den²)`. `None` where the tool
/// axis is vertical or the field parallel to gravity (the azimuth is not defined: both
/// parts vanish to 1e-9 of |g|²|h|).
pub fn azimuth(g: &Vector3<f64>, h: &Vector3<f64>) -> Option<Graded> {
    let ng = g.norm();
    let cross = g.x * h.y - g.y * h.x;
    let num = ng * cross;
    let dot_xy = g.x * h.x + g.y * h.y;
    let den = h.z * (g.x * g.x + g.y * g.y) - g.z * dot_xy;
    let r2 = num * num + den * den;
    if r2.is_nan() || r2.sqrt() <= 1e-9 * ng * ng * h.norm() {
        return None;
    }
    let dnum_g = if ng > 0.0 { g * (cross / ng) } else { Vector3::zeros() } + Vector3::new(h.y, -h.x, 0.0) * ng;
    let dnum_h = Vector3::new(-g.y, g.x, 0.0) * ng;
    let dden_g = Vector3::new(2.0 * g.x * h.z - g.z * h.x, 2.0 * g.y * h.z - g.z * h.y, -dot_xy);
    let dden_h = Vector3::new(-g.z * g.x, -g.z * g.y, g.x * g.x + g.y * g.y);
    let value = num.atan2(den).rem_euclid(std::f64::consts::TAU);
    Some(Graded { value, d_g: (dnum_g * den - dden_g * num) / r2, d_h: (dnum_h * den - dden_h * num) / r2 })
}

/// The difference of two angles (radians) wrapped to [−π, π).
pub fn wrap(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    (a + PI).rem_euclid(TAU) - PI
}
