//! From a station's NEV covariance: the standard deviations along high side, lateral and
//! along hole, and the horizontal error ellipse.

use super::min_curvature::{along_hole, high_side, lateral};
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// σ along high side h, lateral l and along hole t: √(uᵀ Σ u) for u = h, l, t.
pub fn sigma_hla(cov: &Matrix3<f64>, inc: f64, azi: f64) -> [f64; 3] {
    let s = |u: [f64; 3]| {
        let u = Vector3::from(u);
        (u.transpose() * cov * u)[(0, 0)].max(0.0).sqrt()
    };
    [s(high_side(inc, azi)), s(lateral(azi)), s(along_hole(inc, azi))]
}

/// The horizontal error ellipse at k σ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Ellipse {
    /// k √λ₁ of the north-east block (m).
    pub semi_major: f64,
    /// k √λ₂ (m).
    pub semi_minor: f64,
    /// Of the major axis, clockwise from north, 0° ≤ · < 180°.
    pub azimuth_deg: f64,
}

/// The ellipse of the north-east block [[σ_nn, σ_ne], [σ_ne, σ_ee]] at `k` σ: eigenvalues
/// (σ_nn + σ_ee)/2 ± √(((σ_nn − σ_ee)/2)² + σ_ne²), the major axis at ½·atan2(2σ_ne, σ_nn − σ_ee).
pub fn horizontal(cov: &Matrix3<f64>, k: f64) -> Ellipse {
    let (a, b, c) = (cov[(0, 0)], cov[(0, 1)], cov[(1, 1)]);
    let mid = (a + c) / 2.0;
    let r = ((a - c) / 2.0).hypot(b);
    let az = if r == 0.0 { 0.0 } else { (0.5 * (2.0 * b).atan2(a - c)).to_degrees().rem_euclid(180.0) };
    Ellipse { semi_major: k * (mid + r).max(0.0).sqrt(), semi_minor: k * (mid - r).max(0.0).sqrt(), azimuth_deg: az }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipse_of_a_rotated_covariance() {
        // σ₁ = 3 along azimuth 30°, σ₂ = 1 across: Σ = R diag(9, 1) Rᵀ
        let (s, c) = 30f64.to_radians().sin_cos();
        let r = nalgebra::Matrix2::new(c, -s, s, c);
        let h = r * nalgebra::Matrix2::new(9.0, 0.0, 0.0, 1.0) * r.transpose();
        let mut cov = Matrix3::identity();
        cov.fixed_view_mut::<2, 2>(0, 0).copy_from(&h);
        let e = horizontal(&cov, 2.0);
        assert!((e.semi_major - 6.0).abs() < 1e-12 && (e.semi_minor - 2.0).abs() < 1e-12, "{e:?}");
        assert!((e.azimuth_deg - 30.0).abs() < 1e-9, "{e:?}");
        // a vertical hole: high side is north (azimuth 0), lateral east, along hole down
        let d = Matrix3::from_diagonal(&Vector3::new(4.0, 9.0, 16.0));
        assert_eq!(sigma_hla(&d, 0.0, 0.0), [2.0, 3.0, 4.0]);
    }
}
