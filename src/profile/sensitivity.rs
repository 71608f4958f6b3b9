//! Sensitivity curves and their peaks (docs/MODEL.md §4.1).
//!
//! The sensitivity of a parameter for a sensor at a table orientation is the absolute
//! partial derivative of that step's residual ([`crate::base::model`]) at the nominal
//! calibration, for the unit field the sensor sees there. It is obtained by
//! differentiating the residual code with dual numbers, never from a typed copy of its
//! closed form. With α_O = 0 and α_I at the accelerometer optimum, each curve is
//! periodic in α_M with period P (90° or 180°, found numerically).

use crate::base::geometry::{field_lab, gravity_lab, rotation_sc, toolface, wrap_deg, Orientation};
use crate::base::model::{sf_residual, xa_residual, za_residual, Dual, NOMINAL_SF};
pub use crate::base::params::Sensor;
use nalgebra::Vector3;

/// Sensitivity of parameter `k` ([`PARAM_NAMES`](crate::base::params::PARAM_NAMES) order) for the unit field `r` in the
/// body frame: the absolute derivative of the step's residual at the nominal
/// calibration (M = I, b = 0, R = I, F = 1).
pub fn sensitivity(k: usize, r: &Vector3<f64>) -> f64 {
    let rr = [Dual::<1>::from(r.x), Dual::from(r.y), Dual::from(r.z)];
    let d = match k {
        0..=8 => {
            let p: [Dual<1>; 9] = std::array::from_fn(|j| if j == k { Dual::var(NOMINAL_SF[j], 0) } else { NOMINAL_SF[j].into() });
            sf_residual(&p, &rr, 1.0)
        }
        9 => za_residual(Dual::var(0.0, 0), 0.0.into(), &rr),
        10 => za_residual(0.0.into(), Dual::var(0.0, 0), &rr),
        _ => xa_residual(Dual::var(0.0, 0), &rr, toolface(r)),
    };
    d.eps[0].abs()
}

/// Unit field that `sensor` sees at (α_I, α_M), α_O = 0, dip δ (degrees).
pub fn field_at(sensor: Sensor, ai: f64, am: f64, dip: f64) -> Vector3<f64> {
    let o = Orientation::new(ai, am, 0.0);
    match sensor {
        Sensor::Accelerometer => o.gravity(),
        Sensor::Magnetometer => o.field(dip),
    }
}

/// One sensitivity curve versus α_M (degrees) at fixed α_I, α_O = 0.
#[derive(Debug, Clone, Copy)]
pub struct Curve {
    pub k: usize,
    pub sensor: Sensor,
    pub alpha_i: f64,
    pub dip: f64,
}

impl Curve {
    pub fn at(&self, am: f64) -> f64 {
        self.prepared().at(am)
    }
    /// The curve with what does not depend on α_M computed once.
    pub fn prepared(&self) -> PreparedCurve {
        let lab = match self.sensor {
            Sensor::Accelerometer => gravity_lab(),
            Sensor::Magnetometer => field_lab(self.dip.to_radians()),
        };
        PreparedCurve { k: self.k, inner: self.alpha_i.to_radians().sin_cos(), outer: 0f64.sin_cos(), lab }
    }
    /// All global maxima over [0°, 360°) (equal within 1e-9 relative), ascending.
    pub fn peaks(&self) -> (f64, Vec<f64>) {
        let c = self.prepared();
        let f = |x: f64| c.at(x);
        let peaks = local_maxima(&f, PEAK_TOL_DEG);
        let top = peaks.iter().map(|p| p.1).fold(0.0, f64::max);
        let at: Vec<f64> = peaks.iter().filter(|p| p.1 >= top * (1.0 - 1e-9)).map(|p| p.0).collect();
        (top, at)
    }
    /// The value of the highest peak, [`Curve::peaks`]'s first, with the peaks located to
    /// ~1e-7° only: a smooth curve is flat to second order at its peak, so the value is
    /// the same to ~1e-16 relative, for less than half the evaluations.
    pub fn top(&self) -> f64 {
        let c = self.prepared();
        local_maxima(&|x: f64| c.at(x), TOP_TOL_DEG).iter().map(|p| p.1).fold(0.0, f64::max)
    }
    /// Period in α_M: the smaller of 90° and 180° under which the curve repeats.
    pub fn period(&self) -> f64 {
        let c = self.prepared();
        let repeats = |p: f64| {
            (0..24).all(|i| {
                let x = 7.3 + 15.0 * i as f64;
                (c.at(x) - c.at(x + p)).abs() < 1e-12
            })
        };
        if repeats(90.0) {
            90.0
        } else {
            180.0
        }
    }
}

/// A [`Curve`] with the sines and cosines of α_I and α_O and the lab field computed: its
/// values are the same bits as [`field_at`] and [`sensitivity`] give.
#[derive(Debug, Clone, Copy)]
pub struct PreparedCurve {
    k: usize,
    inner: (f64, f64),
    outer: (f64, f64),
    lab: Vector3<f64>,
}

impl PreparedCurve {
    /// The sensitivity at α_M = `am` degrees.
    pub fn at(&self, am: f64) -> f64 {
        self.at_sc(am.to_radians().sin_cos())
    }
    /// The sensitivity at the α_M whose (sine, cosine) is `middle` (for many curves over
    /// one grid).
    pub fn at_sc(&self, middle: (f64, f64)) -> f64 {
        sensitivity(self.k, &(rotation_sc(self.inner, middle, self.outer).transpose() * self.lab))
    }
}

const GRID_DEG: f64 = 15.0;
/// How closely a peak is located in its 30° bracket: to the last bits of the angle.
const PEAK_TOL_DEG: f64 = 1e-13;
/// The same for a peak's value only ([`Curve::top`]): a smooth curve is flat to second
/// order at its peak, so 1e-7° gives its value to ~1e-16 relative.
const TOP_TOL_DEG: f64 = 1e-7;

/// Local maxima of a 360°-periodic function: a grid, then `steps` of bisection.
fn local_maxima(f: &impl Fn(f64) -> f64, tol: f64) -> Vec<(f64, f64)> {
    let n = (360.0 / GRID_DEG) as usize;
    let ys: Vec<f64> = (0..n).map(|i| f(i as f64 * GRID_DEG)).collect();
    let mut out: Vec<(f64, f64)> = Vec::new();
    let top = ys.iter().cloned().fold(0.0, f64::max);
    for i in 0..n {
        let (yl, y, yr) = (ys[(i + n - 1) % n], ys[i], ys[(i + 1) % n]);
        // curves are trigonometric of period ≥ 90°: a global peak's grid neighbour is ≥ 0.8 of it
        if (y >= yl && y > yr || (y > yl && y >= yr)) && y >= 0.8 * top {
            let x = peak_between(f, i as f64 * GRID_DEG - GRID_DEG, i as f64 * GRID_DEG + GRID_DEG, tol);
            let x = snap(x.rem_euclid(360.0));
            if !out.iter().any(|p| (wrap_deg(p.0 - x, 360.0)).abs() < 1e-6) {
                out.push((x, f(x)));
            }
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Rounds away floating-point dust (angles within 1e-7° of a multiple of 1e-6°).
pub(super) fn snap(x: f64) -> f64 {
    snap_mod(x, 360.0)
}

/// [`snap`] into [0, period).
pub(super) fn snap_mod(x: f64, period: f64) -> f64 {
    let x = x.rem_euclid(period);
    let r = (x * 1e6).round() / 1e6;
    let r = if (x - r).abs() < 1e-7 { r } else { x };
    if r >= period {
        r - period
    } else {
        r
    }
}

/// Peak of `f` inside the bracket [a, b] around a grid maximum, to within `tol`: the zero
/// of the symmetric difference `f(x + h) − f(x − h)`. The curves are harmonics in α_M,
/// symmetric about their peaks, so a wide h (0.5°) is exact and keeps rounding out. The
/// zero is found by [`brent_zero`], which needs ~10 differences where bisection needs ~50.
fn peak_between(f: &impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    const H: f64 = 0.5;
    let slope = |x: f64| f(x + H) - f(x - H);
    let (sa, sb) = (slope(a), slope(b));
    if sa <= 0.0 {
        return a;
    }
    if sb >= 0.0 {
        return b;
    }
    brent_zero(&slope, (a, sa), (b, sb), tol)
}

/// Zero of `g` in [a, b], where g(a) and g(b) have opposite signs, to within `tol`:
/// Brent's method (inverse quadratic interpolation or the secant where they stay inside
/// the bracket and shrink it fast enough, bisection where not), so it never converges
/// slower than bisection and, on a smooth `g`, superlinearly.
fn brent_zero(g: &impl Fn(f64) -> f64, (mut a, mut ga): (f64, f64), (mut b, mut gb): (f64, f64), tol: f64) -> f64 {
    // c is the other end of the bracket [b, c]; b the best estimate so far, a the previous one
    let (mut c, mut gc) = (a, ga);
    let mut step = b - a;
    let mut last = step;
    for _ in 0..200 {
        if (gb > 0.0) == (gc > 0.0) {
            (c, gc) = (a, ga);
            step = b - a;
            last = step;
        }
        if gc.abs() < gb.abs() {
            (a, ga) = (b, gb);
            (b, gb) = (c, gc);
            (c, gc) = (a, ga);
        }
        let slack = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let half = 0.5 * (c - b);
        if half.abs() <= slack || gb == 0.0 {
            return b;
        }
        if last.abs() >= slack && ga.abs() > gb.abs() {
            let s = gb / ga;
            let (mut p, mut q) = if a == c {
                (2.0 * half * s, 1.0 - s) // secant
            } else {
                let (q, r) = (ga / gc, gb / gc); // inverse quadratic
                (s * (2.0 * half * q * (q - r) - (b - a) * (r - 1.0)), (q - 1.0) * (r - 1.0) * (s - 1.0))
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * half * q - (slack * q).abs()).min((last * q).abs()) {
                last = step;
                step = p / q;
            } else {
                step = half;
                last = half;
            }
        } else {
            step = half;
            last = half;
        }
        (a, ga) = (b, gb);
        b += if step.abs() > slack { step } else { slack.copysign(half) };
        gb = g(b);
    }
    b
}

/// Accelerometer-optimal α_I of parameter `k` in [0°, 180°), or `None` when the
/// sensitivity does not depend on α_I (roll-invariant: m_zz, b_z, ψ).
pub fn optimal_alpha_i(k: usize) -> Option<f64> {
    let best = |ai: f64| Curve { k, sensor: Sensor::Accelerometer, alpha_i: ai, dip: 0.0 }.top();
    let vals: Vec<f64> = (0..36).map(|i| best(i as f64 * 5.0)).collect();
    let (lo, hi) = vals.iter().fold((f64::MAX, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    if hi - lo < 1e-9 * hi {
        return None;
    }
    let i = vals.iter().position(|&v| v >= hi * (1.0 - 1e-12)).unwrap_or(0);
    // to ~1e-11°, as precise as the peaks it compares
    let x = peak_between(&best, i as f64 * 5.0 - 5.0, i as f64 * 5.0 + 5.0, 1e-11);
    Some(snap_mod(x, 180.0))
}

/// The accelerometer-side facts of a parameter, which do not depend on dip.
#[derive(Debug, Clone, Copy)]
pub(super) struct AccelOptimum {
    pub alpha_i: Option<f64>,
    pub alpha_m_g: f64,
    pub top_g: f64,
    pub period: f64,
}

/// Dip-independent, so computed once.
pub(super) fn accel_optima() -> &'static [AccelOptimum; 12] {
    static CELL: std::sync::OnceLock<[AccelOptimum; 12]> = std::sync::OnceLock::new();
    CELL.get_or_init(compute_accel_optima)
}

fn compute_accel_optima() -> [AccelOptimum; 12] {
    std::array::from_fn(|k| {
        let alpha_i = optimal_alpha_i(k);
        let c = Curve { k, sensor: Sensor::Accelerometer, alpha_i: alpha_i.unwrap_or(0.0), dip: 0.0 };
        let (top_g, at) = c.peaks();
        AccelOptimum { alpha_i, alpha_m_g: at[0], top_g, period: c.period() }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn brent_finds_closed_form_zeros_in_few_evaluations() {
        // cos has its zero at 90°; a cubic with a double-precision root at ∛2
        let n = Cell::new(0);
        let cos = |x: f64| {
            n.set(n.get() + 1);
            x.to_radians().cos()
        };
        let x = brent_zero(&cos, (10.0, cos(10.0)), (170.0, cos(170.0)), 1e-13);
        assert!((x - 90.0).abs() < 1e-12, "{x}");
        assert!(n.get() < 15, "{} evaluations (bisection: 53)", n.get());
        let cubic = |x: f64| 2.0 - x * x * x;
        let x = brent_zero(&cubic, (0.0, 2.0), (3.0, -25.0), 1e-15);
        assert!((x - 2f64.cbrt()).abs() < 4e-15, "{x}");
    }

    #[test]
    fn brent_falls_back_to_bisection_on_a_step() {
        // no interpolation helps on a sign step: it must still shrink the bracket to tol
        let step = |x: f64| if x < 0.3 { 1.0 } else { -1.0 };
        let x = brent_zero(&step, (0.0, 1.0), (1.0, -1.0), 1e-12);
        assert!((x - 0.3).abs() < 1e-12, "{x}");
    }

    #[test]
    fn peaks_of_a_harmonic_where_they_are_in_closed_form() {
        // 1 + 0.4 cos(2(x − 23.456789°)): peaks at 23.456789° and 203.456789°, value 1.4
        let f = |x: f64| 1.0 + 0.4 * (2.0 * (x - 23.456789f64).to_radians()).cos();
        let p = local_maxima(&f, PEAK_TOL_DEG);
        assert_eq!(p.len(), 2, "{p:?}");
        for (got, want) in p.iter().zip([23.456789, 203.456789]) {
            assert!((got.0 - want).abs() < 1e-11, "{} vs {want}", got.0);
            assert!((got.1 - 1.4).abs() < 1e-15, "{}", got.1);
        }
    }
}
