//! Readings taken in motion (docs/MODEL.md §3.9). A module moved by hand or vibrating
//! reads gravity plus its own acceleration: the modulus residual follows the motion, so
//! it is serially correlated in file order. At rest, the residuals of different
//! orientations are independent — but repeated readings of one orientation share its
//! systematic residual, and a model that leaves one makes them correlated too.
//!
//! So the test looks only at consecutive readings that are *not* repeats: the readings
//! are cut into dwells (each within [`DWELL_SIGMA`] reading-noise σ of the dwell's first
//! reading, in every triad: comparing with the first lets a slow drift end a dwell, as a
//! comparison with the previous reading would not), and over the pairs that step from one
//! dwell to the next the
//! lag-1 autocorrelation of the modulus residual `|c_i| − F` is, at rest, about normal
//! with mean 0 and standard deviation 1/√n; above [`MOTION_Z`]/√n the module moved.
//!
//! The reading noise σ comes from the readings themselves, not from the residuals (which
//! motion inflates): the [`DWELL_QUANTILE`] quantile of the consecutive differences
//! `|r_{i+1} − r_i|`, over that quantile of `√2·σ·χ₃` (the norm of the difference of two
//! readings at rest). With repeats, at least half the differences are repeats, and the
//! quantile is theirs; without, it is larger, and fewer pairs count as repeats — harmless,
//! since then no repeats are there to be correlated.

use super::{Code, Reason, Status, DWELL_QUANTILE, DWELL_SIGMA, MOTION_Z};
use crate::base::model::sf_residual;
use crate::base::params::Sensor;
use crate::base::samples::Samples;
use crate::calibrate::report::{Report, TriadReport};
use nalgebra::Vector3;
use serde::Serialize;

/// The test of one triad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MotionTest {
    pub sensor: Sensor,
    /// Lag-1 autocorrelation of the modulus residual over the pairs that are not repeats.
    pub autocorrelation: f64,
    /// Those pairs.
    pub pairs: usize,
    /// Readings that repeat their dwell's first within the noise.
    pub repeats: usize,
    /// [`MOTION_Z`]/√pairs.
    pub limit: f64,
    /// The reading noise σ the repeats were judged with (raw units).
    pub noise: f64,
}

impl MotionTest {
    /// Whether the test says the module moved.
    pub fn moving(&self) -> bool {
        self.limit < 1.0 && self.autocorrelation > self.limit
    }
}

/// `P(√2·χ₃ ≤ x)`: the norm of the difference of two readings of unit noise per component.
fn difference_cdf(x: f64) -> f64 {
    1.0 - crate::base::distributions::normal_tail(x / std::f64::consts::SQRT_2, 3)
}

/// The `q` quantile of `difference_cdf` (bisection).
fn difference_quantile(q: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 20.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if difference_cdf(mid) < q {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// The reading noise σ of a triad from its consecutive differences (see the module docs),
/// floored at 10⁻⁶ of the readings' size so that noise-free repeats still count as repeats.
fn repeat_noise(raw: &[[f64; 3]]) -> f64 {
    let mut d: Vec<f64> = raw.windows(2).map(|w| (Vector3::from(w[1]) - Vector3::from(w[0])).norm()).collect();
    let size = raw.iter().map(|r| Vector3::from(*r).norm()).sum::<f64>() / raw.len().max(1) as f64;
    if d.is_empty() {
        return 1e-6 * size;
    }
    let k = ((DWELL_QUANTILE * d.len() as f64) as usize).min(d.len() - 1);
    let (_, q, _) = d.select_nth_unstable_by(k, f64::total_cmp);
    (*q / difference_quantile(DWELL_QUANTILE)).max(1e-6 * size)
}

/// Each row's modulus residual `|M(T_i)(P·r_i − b(T_i))| − F` under the report's calibration.
fn modulus_residuals(raw: &[[f64; 3]], t: &TriadReport, temp: Option<&[f64]>) -> Vec<f64> {
    let fixed = t.cal.sf();
    raw.iter()
        .enumerate()
        .map(|(i, r)| {
            let p = match (temp, &t.temperature) {
                (Some(tc), Some(_)) => t.cal_at(tc[i]).sf(),
                _ => fixed,
            };
            sf_residual(&p, &t.axes.apply(r), t.field)
        })
        .collect()
}

/// Pearson correlation of `e_i` and `e_{i+1}` over the pairs `i` in `pairs`.
fn lag1(e: &[f64], pairs: &[usize]) -> f64 {
    let n = pairs.len() as f64;
    let (mx, my) = pairs.iter().fold((0.0, 0.0), |(a, b), &i| (a + e[i], b + e[i + 1]));
    let (mx, my) = (mx / n, my / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for &i in pairs {
        let (x, y) = (e[i] - mx, e[i + 1] - my);
        sxy += x * y;
        sxx += x * x;
        syy += y * y;
    }
    if sxx > 0.0 && syy > 0.0 {
        sxy / (sxx * syy).sqrt()
    } else {
        0.0
    }
}

/// The motion test of every triad of the report (rows the fit left out do not count).
pub fn test(s: &Samples, r: &Report) -> Vec<MotionTest> {
    let triads: Vec<(Sensor, &[[f64; 3]], &TriadReport)> =
        [(Sensor::Accelerometer, &r.accelerometer), (Sensor::Magnetometer, &r.magnetometer)]
            .into_iter()
            .filter_map(|(sensor, t)| Some((sensor, s.triad(sensor)?, t.as_ref()?)))
            .collect();
    let n = s.len();
    if n < 3 || triads.is_empty() {
        return vec![];
    }
    let out: std::collections::HashSet<usize> = r.excluded_rows.iter().map(|e| e.line).collect();
    // each triad's passes over the rows on their own (natively side by side)
    let noise: Vec<f64> = crate::base::blocks::each_of(n, &triads, |(_, raw, _)| repeat_noise(raw));
    // a dwell: readings within the noise of its first one, in every triad (one triad
    // moving is motion); comparing with the first, not the previous, lets slow drift end it
    let repeats_of = |start: usize, i: usize| {
        triads
            .iter()
            .zip(&noise)
            .all(|((_, raw, _), &sigma)| (Vector3::from(raw[i]) - Vector3::from(raw[start])).norm() <= DWELL_SIGMA * sigma)
    };
    let mut pairs = Vec::new();
    let (mut repeats, mut start) = (0, None);
    for i in 0..n {
        if !out.is_empty() && out.contains(&s.line(i)) {
            start = None; // a row left out ends the dwell and pairs with nothing
            continue;
        }
        match start {
            Some(b) if repeats_of(b, i) => repeats += 1,
            Some(_) => {
                pairs.push(i - 1);
                start = Some(i);
            }
            None => start = Some(i),
        }
    }
    let with_noise: Vec<_> = triads.iter().zip(noise).collect();
    crate::base::blocks::each_of(n, &with_noise, |((sensor, raw, t), sigma)| {
        let e = modulus_residuals(raw, t, s.temp.as_deref());
        let autocorrelation = if pairs.len() >= 2 { lag1(&e, &pairs) } else { 0.0 };
        let limit = MOTION_Z / (pairs.len().max(1) as f64).sqrt();
        MotionTest { sensor: *sensor, autocorrelation, pairs: pairs.len(), repeats, limit, noise: *sigma }
    })
}

/// The motion reason, if some triad moved (the strongest).
pub fn judge(s: &Samples, r: &Report) -> Option<Reason> {
    judge_tests(&test(s, r))
}

/// The motion reason of these tests, if some triad moved (the strongest).
pub fn judge_tests(tests: &[MotionTest]) -> Option<Reason> {
    let worst = tests
        .iter()
        .copied()
        .filter(MotionTest::moving)
        .max_by(|a, b| (a.autocorrelation / a.limit).total_cmp(&(b.autocorrelation / b.limit)))?;
    let m = format!(
        "the readings were taken in motion: the {} modulus residual is serially correlated (lag-1 autocorrelation {:.2} over {} consecutive readings that are not repeats; at rest it stays below {:.2} = {}/√n) — a table calibration needs readings at rest",
        worst.sensor, worst.autocorrelation, worst.pairs, worst.limit, MOTION_Z
    );
    Some(Reason::new(Code::Motion, Status::Fail, m).of(worst.sensor).measured(worst.autocorrelation, worst.limit))
}
