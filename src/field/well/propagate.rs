//! The ISCWSA propagation (SPE 67616 Appendix A): an error source's weight at every
//! station → its NEV covariance at every station.
//!
//! A source εᵢ at station k moves the two courses that meet there. With the balanced
//! tangential derivatives of SPE 67616, per unit of (D, I, Λ = sin I·A):
//! - course k (ending at k): ∂r/∂D = (t_{k−1} + t_k)/2, ∂r/∂I = ΔD_k/2 · h_k,
//!   ∂r/∂Λ = ΔD_k/2 · l_k;
//! - course k+1 (starting at k): ∂r/∂D = −(t_k + t_{k+1})/2, ∂r/∂I = ΔD_{k+1}/2 · h_k,
//!   ∂r/∂Λ = ΔD_{k+1}/2 · l_k.
//!
//! The first course starts at the tie-on, which carries no measured direction: station
//! 1's inclination and azimuth set the whole first course, ∂r/∂I = ΔD₁ · h₁ and
//! ∂r/∂Λ = ΔD₁ · l₁ (the Rev5 workbooks' "surface tie-on"; docs/DECISIONS.md).
//!
//! eᵢ,ₖ = σᵢ (∂r_k/∂p + ∂r_{k+1}/∂p) wᵢ,ₖ is the source's effect on every station below k,
//! e*ᵢ,ₖ = σᵢ ∂r_k/∂p wᵢ,ₖ its effect at k itself. At station K:
//! - random: Σ = Σ_{k<K} e_k e_kᵀ + e*_K e*_Kᵀ;
//! - systematic, per-well, global (one realisation along one well):
//!   Σ = (Σ_{k<K} e_k + e*_K)(Σ_{k<K} e_k + e*_K)ᵀ.
//!
//! The tie-on (station 0) carries no error.

use super::min_curvature::{along_hole, high_side, lateral};
use super::terms::{Term, Weighting};
use super::weighting::{weight, At};
use nalgebra::{Matrix3, Vector3};

/// XCL's default tortuosity: 1°/100 ft, in rad/m.
pub const XCL_TORTUOSITY: f64 = std::f64::consts::PI / 180.0 / 30.48;

/// XCL (SPE 187249): a long course hides curvature between its stations. The position of
/// station k moves by ΔD_k · max(|curvature of the course|, τ·ΔD_k) · σ along the high
/// side (XCLH, the inclination change) or the lateral (XCLL, sin I · the azimuth change,
/// none after a vertical station). It moves the stations below by the same vector.
fn xcl(w: Weighting, at: &[At], k: usize, sigma: f64) -> Vector3<f64> {
    let (s, p) = (&at[k], &at[k - 1]);
    let floor = XCL_TORTUOSITY * s.dmd;
    if w == Weighting::XCLH {
        let bend = (s.inc - p.inc).abs().max(floor);
        Vector3::from(high_side(s.inc, s.azi_true)) * (s.dmd * bend * sigma)
    } else {
        let turn = if p.inc.sin() < 1e-12 {
            0.0
        } else {
            let d = (s.azi_true - p.azi_true + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
            (s.inc.sin() * d).abs()
        };
        Vector3::from(lateral(s.azi_true)) * (s.dmd * turn.max(floor) * sigma)
    }
}

/// (e_k, e*_k) of `term` at station k ≥ 1.
fn effects(term: &Term, at: &[At], k: usize, sigma: f64) -> (Vector3<f64>, Vector3<f64>) {
    if matches!(term.weighting, Weighting::XCLH | Weighting::XCLL) {
        let v = xcl(term.weighting, at, k, sigma);
        return (v, v);
    }
    let (e, star) = spread(at, k, weight(term.weighting, &at[k]));
    (e * sigma, star * sigma)
}

/// (e_k, e*_k) of a unit (∂D, ∂I, ∂Λ) at station k ≥ 1: the balanced tangential derivatives
/// of the two courses meeting at k (the module docs).
fn spread(at: &[At], k: usize, w: [f64; 3]) -> (Vector3<f64>, Vector3<f64>) {
    let s = &at[k];
    let t = Vector3::from(along_hole(s.inc, s.azi_true));
    let h = Vector3::from(high_side(s.inc, s.azi_true));
    let l = Vector3::from(lateral(s.azi_true));
    let tp = Vector3::from(along_hole(at[k - 1].inc, at[k - 1].azi_true));
    let half = if k == 1 { 1.0 } else { 0.5 };
    let here = (tp + t) * (0.5 * w[0]) + (h * w[1] + l * w[2]) * (half * s.dmd);
    let below = match at.get(k + 1) {
        Some(n) => {
            let tn = Vector3::from(along_hole(n.inc, n.azi_true));
            (t + tn) * (-0.5 * w[0]) + (h * w[1] + l * w[2]) * (0.5 * n.dmd)
        }
        None => Vector3::zeros(),
    };
    (here + below, here)
}

/// The NEV covariance (m²) of one term at every station.
pub fn term_covariance(term: &Term, at: &[At]) -> Vec<Matrix3<f64>> {
    let sigma = term.si();
    let mut out = vec![Matrix3::zeros(); at.len()];
    let mut sum_sq = Matrix3::zeros();
    let mut sum = Vector3::zeros();
    for k in 1..at.len() {
        let (e, star) = effects(term, at, k, sigma);
        if term.propagation.is_random() {
            out[k] = sum_sq + star * star.transpose();
            sum_sq += e * e.transpose();
        } else {
            let s = sum + star;
            out[k] = s * s.transpose();
            sum += e;
        }
    }
    out
}

/// The total NEV covariance of all terms at every station.
pub fn total_covariance(terms: &[Term], at: &[At]) -> Vec<Matrix3<f64>> {
    let mut total = vec![Matrix3::zeros(); at.len()];
    for t in terms {
        for (a, c) in total.iter_mut().zip(term_covariance(t, at)) {
            *a += c;
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::well::min_curvature::positions;

    /// A 10 m-station path building `build` and turning `turn` degrees per course, as `At`s.
    fn path(build: f64, turn: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<At>) {
        let n = 40;
        let md: Vec<f64> = (0..n).map(|k| 10.0 * k as f64).collect();
        let inc: Vec<f64> = (0..n).map(|k| (20.0 + build * k as f64).to_radians()).collect();
        let azi: Vec<f64> = (0..n).map(|k| (40.0 + turn * k as f64).to_radians()).collect();
        let p = positions(&md, &inc, &azi);
        let at = (0..n)
            .map(|k| At {
                md: md[k],
                tvd: p[k][2],
                inc: inc[k],
                azi_true: azi[k],
                azi_mag: azi[k],
                dmd: if k == 0 { 0.0 } else { 10.0 },
                g: 9.80665,
                b_nt: 50_000.0,
                dip: 1.2,
            })
            .collect();
        (md, inc, azi, at)
    }

    /// The largest |balanced tangential − exact| / |exact| over three stations, the three
    /// unit weights and both the station and the end of the path; and the largest dogleg.
    fn derivative_error(build: f64, turn: f64) -> (f64, f64) {
        let (md, inc, azi, at) = path(build, turn);
        let n = md.len();
        let h = 1e-6;
        let mut worst = 0.0f64;
        for k in [3, 17, 30] {
            for (j, w) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].into_iter().enumerate() {
                let moved = |sign: f64| {
                    let (mut m, mut i, mut a) = (md.clone(), inc.clone(), azi.clone());
                    match j {
                        // a depth error at k alone: station k moves, the others keep their md
                        0 => m[k] += sign * h,
                        1 => i[k] += sign * h,
                        _ => a[k] += sign * h / inc[k].sin(),
                    }
                    positions(&m, &i, &a)
                };
                let (p, q) = (moved(1.0), moved(-1.0));
                let d = |s: usize| Vector3::from_fn(|r, _| (p[s][r] - q[s][r]) / (2.0 * h));
                let (e, star) = spread(&at, k, w);
                for (got, want) in [(star, d(k)), (e, d(n - 1))] {
                    worst = worst.max((got - want).norm() / want.norm().max(star.norm()));
                }
            }
        }
        let beta = (1..n).map(|k| super::super::min_curvature::dogleg(inc[k - 1], azi[k - 1], inc[k], azi[k])).fold(0.0, f64::max);
        (worst, beta)
    }

    #[test]
    fn course_derivatives_are_those_of_the_minimum_curvature_position() {
        // SPE 67616's balanced tangential derivatives against central differences of the
        // exact minimum-curvature positions: they differ by the curvature of the courses,
        // to first order in the dogleg β — below β/2 here, and halving the curvature
        // halves the difference.
        let (e1, b1) = derivative_error(1.5, 2.0);
        let (e2, b2) = derivative_error(0.75, 1.0);
        assert!(e1 < 0.5 * b1 && e2 < 0.5 * b2, "{e1} at β {b1}, {e2} at β {b2}");
        assert!((0.4..0.6).contains(&(e2 / e1)), "{e1} at β {b1}, {e2} at β {b2}");
    }
}
