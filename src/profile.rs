//! Sensitivities, optimal and common orientations, dilution and profiles (SPEC 4).
//!
//! The sensitivity of a parameter for a sensor at a table orientation is the absolute
//! partial derivative of that step's residual ([`crate::model`]) at the nominal
//! calibration, for the unit field the sensor sees there. It is obtained by
//! differentiating the residual code with dual numbers, never from a typed copy of its
//! closed form. With α_O = 0 and α_I at the accelerometer optimum, each curve is
//! periodic in α_M with period P (90° or 180°, found numerically); the common angle is
//! the periodic midpoint (19): `α_M = α_M,G + wrap_P(α_M,H − α_M,G)/2`.
//!
//! ```
//! let p = drillcal::profile::Profile::new(73.0, &drillcal::profile::Timing::default()).unwrap();
//! let m_xx = &p.parameters[0];
//! assert_eq!((m_xx.alpha_m_g_deg, m_xx.alpha_m_h_deg), (90.0, 107.0));
//! assert!((m_xx.alpha_m_common_deg - 98.5).abs() < 1e-9);
//! assert_eq!(format!("{:.1}", p.dilution_pct_max.scale), "2.2");
//! ```

use crate::error::{Error, Result};
use crate::geometry::{toolface, wrap_deg, Orientation};
use crate::model::{sf_residual, xa_residual, za_residual, Dual, PARAM_NAMES};
use nalgebra::Vector3;
use serde::Serialize;

/// Which sensor triad.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Sensor {
    Accelerometer,
    Magnetometer,
}

/// The calibration step a parameter belongs to.
pub fn step_of(k: usize) -> &'static str {
    match k {
        0..=8 => "sf",
        9 | 10 => "za",
        _ => "xa",
    }
}

/// Parameter group for the dilution maxima.
pub fn group_of(k: usize) -> &'static str {
    match k {
        0 | 3 | 5 => "scale",
        1 | 2 | 4 => "misalignment",
        6..=8 => "bias",
        _ => "alignment",
    }
}

/// Sensitivity of parameter `k` ([`PARAM_NAMES`] order) for the unit field `r` in the
/// body frame: the absolute derivative of the step's residual at the nominal
/// calibration (M = I, b = 0, R = I, F = 1).
pub fn sensitivity(k: usize, r: &Vector3<f64>) -> f64 {
    let rr = [Dual::<1>::from(r.x), Dual::from(r.y), Dual::from(r.z)];
    let d = match k {
        0..=8 => {
            let nominal = [1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0];
            let p: [Dual<1>; 9] = std::array::from_fn(|j| if j == k { Dual::var(nominal[j], 0) } else { nominal[j].into() });
            sf_residual(&p, &rr, 1.0)
        }
        9 => za_residual(Dual::var(0.0, 0), 0.0.into(), &rr),
        10 => za_residual(0.0.into(), Dual::var(0.0, 0), &rr),
        _ => xa_residual(Dual::var(0.0, 0), &rr, toolface(r)),
    };
    d.eps[0].abs()
}

impl<const N: usize> From<f64> for Dual<N> {
    fn from(x: f64) -> Self {
        Dual { re: x, eps: [0.0; N] }
    }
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
        sensitivity(self.k, &field_at(self.sensor, self.alpha_i, am, self.dip))
    }
    /// All global maxima over [0°, 360°) (equal within 1e-9 relative), ascending.
    pub fn peaks(&self) -> (f64, Vec<f64>) {
        let f = |x: f64| self.at(x);
        let peaks = local_maxima(&f);
        let top = peaks.iter().map(|p| p.1).fold(0.0, f64::max);
        let at: Vec<f64> = peaks.iter().filter(|p| p.1 >= top * (1.0 - 1e-9)).map(|p| p.0).collect();
        (top, at)
    }
    /// Period in α_M: the smaller of 90° and 180° under which the curve repeats.
    pub fn period(&self) -> f64 {
        let repeats = |p: f64| (0..24).all(|i| {
            let x = 7.3 + 15.0 * i as f64;
            (self.at(x) - self.at(x + p)).abs() < 1e-12
        });
        if repeats(90.0) { 90.0 } else { 180.0 }
    }
}

const GRID_DEG: f64 = 15.0;

/// Local maxima of a 360°-periodic function: a grid, then golden-section refinement.
fn local_maxima(f: &impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let n = (360.0 / GRID_DEG) as usize;
    let ys: Vec<f64> = (0..n).map(|i| f(i as f64 * GRID_DEG)).collect();
    let mut out: Vec<(f64, f64)> = Vec::new();
    let top = ys.iter().cloned().fold(0.0, f64::max);
    for i in 0..n {
        let (yl, y, yr) = (ys[(i + n - 1) % n], ys[i], ys[(i + 1) % n]);
        // curves are trigonometric of period ≥ 90°: a global peak's grid neighbour is ≥ 0.8 of it
        if (y >= yl && y > yr || (y > yl && y >= yr)) && y >= 0.8 * top {
            let x = golden_max(f, i as f64 * GRID_DEG - GRID_DEG, i as f64 * GRID_DEG + GRID_DEG);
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
fn snap(x: f64) -> f64 {
    snap_mod(x, 360.0)
}

/// [`snap`] into [0, period).
fn snap_mod(x: f64, period: f64) -> f64 {
    let x = x.rem_euclid(period);
    let r = (x * 1e6).round() / 1e6;
    let r = if (x - r).abs() < 1e-7 { r } else { x };
    if r >= period { r - period } else { r }
}

/// Peak of `f` inside the bracket [a, b] around a grid maximum: the zero of the
/// symmetric difference `f(x + h) − f(x − h)`, by bisection. The curves are harmonics in
/// α_M, symmetric about their peaks, so a wide h (0.5°) is exact and keeps rounding out:
/// peaks located to ~1e-12°.
fn golden_max(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    const H: f64 = 0.5;
    let slope = |x: f64| f(x + H) - f(x - H);
    if slope(a) <= 0.0 {
        return a;
    }
    if slope(b) >= 0.0 {
        return b;
    }
    for _ in 0..52 {
        let m = 0.5 * (a + b);
        if slope(m) > 0.0 { a = m } else { b = m }
    }
    0.5 * (a + b)
}

/// Accelerometer-optimal α_I of parameter `k` in [0°, 180°), or `None` when the
/// sensitivity does not depend on α_I (roll-invariant: m_zz, b_z, ψ).
pub fn optimal_alpha_i(k: usize) -> Option<f64> {
    let best = |ai: f64| Curve { k, sensor: Sensor::Accelerometer, alpha_i: ai, dip: 0.0 }.peaks().0;
    let vals: Vec<f64> = (0..36).map(|i| best(i as f64 * 5.0)).collect();
    let (lo, hi) = vals.iter().fold((f64::MAX, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    if hi - lo < 1e-9 * hi {
        return None;
    }
    let i = vals.iter().position(|&v| v >= hi * (1.0 - 1e-12)).unwrap_or(0);
    let x = golden_max(&best, i as f64 * 5.0 - 5.0, i as f64 * 5.0 + 5.0);
    Some(snap_mod(x, 180.0))
}

/// Result for one parameter (JSON keys of SPEC 5).
#[derive(Debug, Clone, Serialize)]
pub struct ParameterProfile {
    pub name: &'static str,
    pub step: &'static str,
    pub group: &'static str,
    pub alpha_i_deg: f64,
    /// True when the sensitivity does not depend on α_I (the table's "−").
    pub roll_invariant: bool,
    pub period_deg: f64,
    pub alpha_m_g_deg: f64,
    pub alpha_m_h_deg: f64,
    /// Periodic midpoint rule (19), in [0°, 180°).
    pub alpha_m_common_deg: f64,
    /// Numeric crossover of the normalized curves nearest both peaks, in [0°, 180°).
    pub alpha_m_crossover_deg: f64,
    /// The two peaks are exactly half a period apart: both crossovers are equally good.
    pub tie: bool,
    pub dilution_pct: f64,
    /// Accelerometer and magnetometer normalized sensitivities at the common angle.
    pub norm_g_at_common: f64,
    pub norm_h_at_common: f64,
    /// Best accelerometer / magnetometer orientation α_M for this parameter in the common
    /// profile of the pairing in use (`alpha_m_paired_deg` is the accelerometer's).
    pub alpha_m_paired_deg: f64,
    pub alpha_m_paired_h_deg: f64,
    /// Dilution in the common profile of the pairing in use: 1 − min over both sensors of
    /// the best normalized sensitivity over that profile's orientations (%).
    pub dilution_paired_pct: f64,
    /// Where the printed Table 1 of the paper differs, why (one line).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table1_note: Option<&'static str>,
}

/// How the orientation lists are timed.
#[derive(Debug, Clone, Copy, Serialize, serde::Deserialize)]
pub struct Timing {
    /// Dwell per orientation (s).
    pub dwell_s: f64,
    /// Table move rate (°/s); axes move together, so a move takes the largest axis change.
    pub move_rate_deg_s: f64,
}

impl Default for Timing {
    fn default() -> Self {
        Timing { dwell_s: 30.0, move_rate_deg_s: 10.0 }
    }
}

impl Timing {
    pub fn validate(&self) -> Result<()> {
        if !(self.dwell_s.is_finite() && self.dwell_s >= 0.0) {
            return Err(Error::input("dwell", format!("must be a finite number of seconds ≥ 0, got {}", self.dwell_s)));
        }
        if !(self.move_rate_deg_s.is_finite() && self.move_rate_deg_s > 0.0) {
            return Err(Error::input("move rate", format!("must be a finite rate > 0 °/s, got {}", self.move_rate_deg_s)));
        }
        Ok(())
    }
    /// Total time (s) of an orientation list in its order: dwell at each plus the moves.
    pub fn total_s(&self, list: &[Station]) -> f64 {
        let moves: f64 = list
            .windows(2)
            .map(|w| {
                let d = |a: f64, b: f64| wrap_deg(b - a, 360.0).abs();
                d(w[0].alpha_i_deg, w[1].alpha_i_deg)
                    .max(d(w[0].alpha_m_deg, w[1].alpha_m_deg))
                    .max(d(w[0].alpha_o_deg, w[1].alpha_o_deg))
            })
            .sum();
        list.len() as f64 * self.dwell_s + moves / self.move_rate_deg_s
    }
}

/// One orientation of a profile, with the parameters it serves.
#[derive(Debug, Clone, Serialize)]
pub struct Station {
    pub alpha_i_deg: f64,
    pub alpha_m_deg: f64,
    pub alpha_o_deg: f64,
    pub steps: Vec<&'static str>,
    pub serves: Vec<&'static str>,
}

impl Station {
    pub fn orientation(&self) -> Orientation {
        Orientation::new(self.alpha_i_deg, self.alpha_m_deg, self.alpha_o_deg)
    }
}

/// Dilution maxima per parameter group (%).
#[derive(Debug, Clone, Copy, Serialize, Default)]
pub struct GroupMax {
    pub scale: f64,
    pub misalignment: f64,
    pub bias: f64,
    pub alignment: f64,
}

impl GroupMax {
    fn from_params(ps: &[ParameterProfile]) -> Self {
        let mut g = GroupMax::default();
        for p in ps {
            let slot = match p.group {
                "scale" => &mut g.scale,
                "misalignment" => &mut g.misalignment,
                "bias" => &mut g.bias,
                _ => &mut g.alignment,
            };
            *slot = slot.max(p.dilution_pct);
        }
        g
    }
}

/// The orientation lists.
#[derive(Debug, Clone, Serialize)]
pub struct Profiles {
    pub accelerometer: Vec<Station>,
    pub magnetometer: Vec<Station>,
    pub dual: Vec<Station>,
    /// The common list of the pairing in use ([`Profile::pairing`]).
    pub common: Vec<Station>,
    /// The paper's (same-axis) common list, for comparison.
    pub paper_common: Vec<Station>,
}

/// Counts and setup times of the dual and common lists.
#[derive(Debug, Clone, Serialize)]
pub struct Times {
    pub dual_count: usize,
    pub common_count: usize,
    pub dual_s: f64,
    pub common_s: f64,
    pub saving_s: f64,
    pub saving_pct: f64,
}

/// Section 4 for one dip.
#[derive(Debug, Clone, Serialize)]
pub struct Profile {
    pub dip_deg: f64,
    pub parameters: Vec<ParameterProfile>,
    pub dilution_pct_max: GroupMax,
    pub profiles: Profiles,
    pub timing: Timing,
    pub times: Times,
    /// The pairing `profiles.common` is built from (the better of the two at this dip).
    pub pairing: Pairing,
    /// Group maxima of the paired dilution (the pairing in use).
    pub dilution_paired_pct_max: GroupMax,
    /// The same for the other pairing, for comparison.
    pub dilution_other_pairing_pct_max: GroupMax,
    /// Orientations in the paper's (same-axis) common list.
    pub paper_common_count: usize,
}

/// The accelerometer-side facts of a parameter, which do not depend on dip.
#[derive(Debug, Clone, Copy)]
struct AccelOptimum {
    alpha_i: Option<f64>,
    alpha_m_g: f64,
    top_g: f64,
    period: f64,
}

/// Dip-independent, so computed once.
fn accel_optima() -> &'static [AccelOptimum; 12] {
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

/// Checks a dip in degrees.
pub fn check_dip(dip: f64) -> Result<()> {
    if !dip.is_finite() || !(-90.0..=90.0).contains(&dip) {
        return Err(Error::input("dip", format!("must be between -90° and 90°, got {dip}")));
    }
    Ok(())
}

fn parameter_profile(k: usize, a: &AccelOptimum, dip: f64) -> ParameterProfile {
    let ai = a.alpha_i.unwrap_or(0.0);
    let g = Curve { k, sensor: Sensor::Accelerometer, alpha_i: ai, dip };
    let h = Curve { k, sensor: Sensor::Magnetometer, alpha_i: ai, dip };
    let (top_h, h_at) = h.peaks();
    let p = a.period;
    let gm = a.alpha_m_g;
    // every H peak is congruent mod P; report the one that continues the G peak under the
    // SPEC 1 shift (nearest α_M,G + 90° − δ mod 180°: 62° for m_xz at 73°, 90° at 45°)
    let target = gm + 90.0 - dip;
    let hm = h_at
        .iter()
        .copied()
        .filter(|x| *x < 180.0)
        .min_by(|x, y| wrap_deg(x - target, 180.0).abs().total_cmp(&wrap_deg(y - target, 180.0).abs()))
        .unwrap_or(h_at[0]);
    let w = wrap_deg(hm - gm, p);
    let tie = (w.abs() - p / 2.0).abs() < 1e-6;
    let common = snap_mod(gm + w / 2.0, 180.0);
    let gn = |x: f64| g.at(x) / a.top_g;
    let hn = |x: f64| h.at(x) / top_h;
    // numeric crossover: root of Gn − Hn on the arc from the G peak towards the H peak
    let (mut lo, mut hi) = (gm, gm + w);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if gn(mid) - hn(mid) > 0.0 { lo = mid } else { hi = mid }
        if (hi - lo).abs() < 1e-12 { break; }
    }
    let crossover = snap_mod(0.5 * (lo + hi), 180.0);
    let (ng, nh) = (gn(common), hn(common));
    ParameterProfile {
        name: PARAM_NAMES[k],
        step: step_of(k),
        group: group_of(k),
        alpha_i_deg: ai,
        roll_invariant: a.alpha_i.is_none(),
        period_deg: p,
        alpha_m_g_deg: gm,
        alpha_m_h_deg: hm,
        alpha_m_common_deg: common,
        alpha_m_crossover_deg: crossover,
        tie,
        dilution_pct: 100.0 * (1.0 - ng.min(nh)),
        norm_g_at_common: ng,
        norm_h_at_common: nh,
        alpha_m_paired_deg: common,
        alpha_m_paired_h_deg: common,
        dilution_paired_pct: 100.0 * (1.0 - ng.min(nh)),
        table1_note: table1_note(k),
    }
}

/// One line on each entry where the paper's printed Table 1 differs from this model.
pub fn table1_note(k: usize) -> Option<&'static str> {
    match PARAM_NAMES[k] {
        "m_zz" => Some("printed as 45° → 135° − δ → 53.5° (the m_yz row): r_z² peaks at α_M = 0°/180°, where b_z peaks"),
        "m_yz" => Some("printed as 180° → 90° − δ → 98.5° (the m_zz row): r_y·r_z at α_I = 90° mirrors m_xz, 45° → 135° − δ"),
        "b_x" => Some("printed common 8.5° is on the wrong branch: it is 81.5° from the accelerometer peak at 90°"),
        _ => None,
    }
}

/// Orientation list from per-parameter α_M values: each sensor-frame α_M with its mirror
/// (α_I + 180°, or α_M + 180° for the roll-invariant z terms), each alignment α_M as a
/// roll at α_I ∈ {0°, 90°, 180°, 270°}; duplicates (within 0.01°) merged.
fn station_list(params: &[ParameterProfile], alpha_m: impl Fn(&ParameterProfile) -> Vec<f64>) -> Vec<Station> {
    let mut list: Vec<Station> = Vec::new();
    let mut add = |ai: f64, am: f64, p: &ParameterProfile| {
        let (ai, am) = (snap(ai.rem_euclid(360.0)), snap(am.rem_euclid(360.0)));
        let same = |s: &Station| {
            wrap_deg(s.alpha_i_deg - ai, 360.0).abs() < 0.01 && wrap_deg(s.alpha_m_deg - am, 360.0).abs() < 0.01
        };
        match list.iter_mut().find(|s| same(s)) {
            Some(s) => {
                if !s.steps.contains(&p.step) { s.steps.push(p.step); }
                if !s.serves.contains(&p.name) { s.serves.push(p.name); }
            }
            None => list.push(Station { alpha_i_deg: ai, alpha_m_deg: am, alpha_o_deg: 0.0, steps: vec![p.step], serves: vec![p.name] }),
        }
    };
    for p in params.iter().filter(|p| p.step == "sf") {
        for am in alpha_m(p) {
            if p.roll_invariant {
                add(0.0, am, p);
                add(0.0, am + 180.0, p);
            } else {
                add(p.alpha_i_deg, am, p);
                add(p.alpha_i_deg + 180.0, am, p);
            }
        }
    }
    for p in params.iter().filter(|p| p.step != "sf") {
        for am in alpha_m(p) {
            for ai in [0.0, 90.0, 180.0, 270.0] {
                add(ai, am, p);
            }
        }
    }
    list
}

/// How the accelerometer's and the magnetometer's optimal orientations are merged into
/// one common set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Pairing {
    /// The paper's rule: each parameter's two optima, midpoint (19).
    SameAxis,
    /// Each optimum of a roll-dependent parameter paired with the other sensor's optimum
    /// of the roll-invariant z terms (m_zz, b_z), which fits any α_I: near the equator the
    /// accelerometer's m_xx orientation (α_M = 90°) meets the magnetometer's m_zz
    /// orientation (α_M = 90° − δ) at 90° − δ/2, dilution sin²(δ/2).
    CrossAxis,
}

impl std::fmt::Display for Pairing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Pairing::SameAxis => "same-axis",
            Pairing::CrossAxis => "cross-axis",
        })
    }
}

/// Worst sensor-frame standard deviation (unit reading noise, both sensors) of a list,
/// from the calibrator's own normal equations at the nominal calibration; ∞ if singular.
pub fn sf_worst_std(stations: &[Station], dip: f64) -> f64 {
    let nominal = [1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let mut w: f64 = 0.0;
    for sensor in [Sensor::Accelerometer, Sensor::Magnetometer] {
        let f: Vec<[f64; 3]> = stations.iter().map(|s| field_at(sensor, s.alpha_i_deg, s.alpha_m_deg, dip).into()).collect();
        let (jtj, _, _) = crate::calibrate::sensor_frame::normal_equations(&nominal, &f, 1.0);
        let Some(inv) = jtj.try_inverse() else { return f64::INFINITY };
        for k in 0..9 {
            let v = inv[(k, k)];
            if v.is_nan() || v <= 0.0 {
                return f64::INFINITY;
            }
            w = w.max(v.sqrt());
        }
    }
    w
}

/// The common orientation list of a pairing.
fn paired_stations(params: &[ParameterProfile], pairing: Pairing, dip: f64) -> Vec<Station> {
    match pairing {
        Pairing::SameAxis => station_list(params, |p| vec![p.alpha_m_common_deg]),
        Pairing::CrossAxis => {
            // partners: the roll-invariant z terms of the sensor frame (m_zz, b_z)
            let inv: Vec<&ParameterProfile> = params.iter().filter(|p| p.roll_invariant && p.step == "sf").collect();
            let side = |from: f64, partners: &[f64]| {
                let w = partners.iter().map(|c| wrap_deg(c - from, 180.0)).min_by(|a, b| a.abs().total_cmp(&b.abs())).unwrap_or(0.0);
                from + w / 2.0
            };
            let h_inv: Vec<f64> = inv.iter().map(|p| p.alpha_m_h_deg).collect();
            let g_inv: Vec<f64> = inv.iter().map(|p| p.alpha_m_g_deg).collect();
            // period-90° parameters (m_xz, m_yz) keep their midpoint, on whichever of the
            // two equivalent branches (α_M or α_M + 90°) gives the better-conditioned
            // sensor frame: near δ = 45° one branch leaves only two planes of h_z
            let variant = |k: f64| {
                station_list(params, |p| {
                    if p.period_deg < 180.0 {
                        vec![p.alpha_m_common_deg + 90.0 * k]
                    } else if p.roll_invariant {
                        vec![] // served by the other parameters' orientations
                    } else {
                        vec![side(p.alpha_m_g_deg, &h_inv), side(p.alpha_m_h_deg, &g_inv)]
                    }
                })
            };
            let (a, b) = (variant(0.0), variant(1.0));
            if sf_worst_std(&b, dip) < sf_worst_std(&a, dip) { b } else { a }
        }
    }
}

/// Best normalized sensitivity of every parameter for both sensors over a list of
/// orientations, with the α_M where each is reached.
fn best_over(stations: &[Station], dip: f64, optima: &[AccelOptimum; 12]) -> [[(f64, f64); 2]; 12] {
    std::array::from_fn(|k| {
        [Sensor::Accelerometer, Sensor::Magnetometer].map(|sensor| {
            stations.iter().fold((0.0, 0.0), |best, s| {
                let v = sensitivity(k, &field_at(sensor, s.alpha_i_deg, s.alpha_m_deg, dip)) / optima[k].top_g;
                if v > best.0 + 1e-12 { (v, s.alpha_m_deg) } else { best }
            })
        })
    })
}

/// (worst, sum) of the per-parameter dilutions: compared worst first, then the sum.
fn dilution_score(best: &[[(f64, f64); 2]; 12]) -> (f64, f64) {
    let d = best.iter().map(|b| 1.0 - b[0].0.min(b[1].0));
    (d.clone().fold(0.0, f64::max), d.sum())
}

/// Both pairings' common lists and per-parameter evaluation; the better first (lower
/// worst dilution, then lower total; the paper's on a tie within 1e-9).
fn pairings(params: &[ParameterProfile], dip: f64, optima: &[AccelOptimum; 12]) -> [(Pairing, Vec<Station>, [[(f64, f64); 2]; 12]); 2] {
    let eval = |p: Pairing| {
        let st = paired_stations(params, p, dip);
        let b = best_over(&st, dip, optima);
        (p, st, b)
    };
    let (same, cross) = (eval(Pairing::SameAxis), eval(Pairing::CrossAxis));
    let (c, s) = (dilution_score(&cross.2), dilution_score(&same.2));
    let better = c.0 < s.0 - 1e-9 || ((c.0 - s.0).abs() <= 1e-9 && c.1 < s.1 - 1e-9);
    if better { [cross, same] } else { [same, cross] }
}

fn group_max_of(params: &[ParameterProfile], best: &[[(f64, f64); 2]; 12]) -> GroupMax {
    let ps: Vec<ParameterProfile> = params
        .iter()
        .zip(best)
        .map(|(p, b)| ParameterProfile { dilution_pct: 100.0 * (1.0 - b[0].0.min(b[1].0)), ..p.clone() })
        .collect();
    GroupMax::from_params(&ps)
}

impl Profile {
    /// Section 4 at dip `dip_deg` (degrees, [−90°, 90°]).
    pub fn new(dip_deg: f64, timing: &Timing) -> Result<Self> {
        Self::with_optima(dip_deg, timing, accel_optima())
    }

    fn with_optima(dip_deg: f64, timing: &Timing, optima: &[AccelOptimum; 12]) -> Result<Self> {
        check_dip(dip_deg)?;
        timing.validate()?;
        let mut parameters: Vec<ParameterProfile> = (0..12).map(|k| parameter_profile(k, &optima[k], dip_deg)).collect();
        let accelerometer = station_list(&parameters, |p| vec![p.alpha_m_g_deg]);
        let magnetometer = station_list(&parameters, |p| vec![p.alpha_m_h_deg]);
        let [(pairing, common, best), (_, _, other)] = pairings(&parameters, dip_deg, optima);
        let dilution_paired_pct_max = group_max_of(&parameters, &best);
        let dilution_other_pairing_pct_max = group_max_of(&parameters, &other);
        let paper_common = paired_stations(&parameters, Pairing::SameAxis, dip_deg);
        let paper_common_count = paper_common.len();
        for (p, b) in parameters.iter_mut().zip(&best) {
            p.alpha_m_paired_deg = b[0].1;
            p.alpha_m_paired_h_deg = b[1].1;
            p.dilution_paired_pct = 100.0 * (1.0 - b[0].0.min(b[1].0));
        }
        let dual: Vec<Station> = accelerometer.iter().chain(magnetometer.iter()).cloned().collect();
        let (dual_s, common_s) = (timing.total_s(&dual), timing.total_s(&common));
        Ok(Profile {
            dip_deg,
            dilution_pct_max: GroupMax::from_params(&parameters),
            times: Times {
                dual_count: dual.len(),
                common_count: common.len(),
                dual_s,
                common_s,
                saving_s: dual_s - common_s,
                saving_pct: 100.0 * (dual_s - common_s) / dual_s,
            },
            profiles: Profiles { accelerometer, magnetometer, dual, common, paper_common },
            parameters,
            timing: *timing,
            pairing,
            dilution_paired_pct_max,
            dilution_other_pairing_pct_max,
            paper_common_count,
        })
    }
}

/// Worst dilution per group versus dip.
#[derive(Debug, Clone, Serialize)]
pub struct DipSweep {
    pub dip_deg: Vec<f64>,
    pub scale: Vec<f64>,
    pub misalignment: Vec<f64>,
    pub bias: Vec<f64>,
    pub alignment: Vec<f64>,
    /// The same for the cross-axis pairing's common profile.
    pub scale_cross: Vec<f64>,
    pub misalignment_cross: Vec<f64>,
    pub bias_cross: Vec<f64>,
    pub alignment_cross: Vec<f64>,
    /// The better pairing at each dip.
    pub pairing: Vec<Pairing>,
}

/// Group-maximum dilution at `n` dips evenly spaced over [−90°, 90°].
pub fn dilution_sweep(n: usize) -> Result<DipSweep> {
    if !(2..=10_000).contains(&n) {
        return Err(Error::input("points", format!("must be between 2 and 10000, got {n}")));
    }
    let optima = accel_optima();
    let mut s = DipSweep {
        dip_deg: vec![],
        scale: vec![],
        misalignment: vec![],
        bias: vec![],
        alignment: vec![],
        scale_cross: vec![],
        misalignment_cross: vec![],
        bias_cross: vec![],
        alignment_cross: vec![],
        pairing: vec![],
    };
    for i in 0..n {
        let dip = -90.0 + 180.0 * i as f64 / (n - 1) as f64;
        let params: Vec<ParameterProfile> = (0..12).map(|k| parameter_profile(k, &optima[k], dip)).collect();
        let g = GroupMax::from_params(&params);
        s.dip_deg.push(dip);
        s.scale.push(g.scale);
        s.misalignment.push(g.misalignment);
        s.bias.push(g.bias);
        s.alignment.push(g.alignment);
        let cross = paired_stations(&params, Pairing::CrossAxis, dip);
        let c = group_max_of(&params, &best_over(&cross, dip, optima));
        s.scale_cross.push(c.scale);
        s.misalignment_cross.push(c.misalignment);
        s.bias_cross.push(c.bias);
        s.alignment_cross.push(c.alignment);
        s.pairing.push(pairings(&params, dip, optima)[0].0);
    }
    Ok(s)
}

/// Normalized sensitivity curves of one parameter over α_M ∈ [0°, 360°] for the plots.
#[derive(Debug, Clone, Serialize)]
pub struct CurveSet {
    pub name: &'static str,
    pub alpha_m_deg: Vec<f64>,
    pub g_norm: Vec<f64>,
    pub h_norm: Vec<f64>,
}

/// The twelve parameters' normalized curves at `n` points over [0°, 360°].
pub fn curves(dip_deg: f64, n: usize) -> Result<Vec<CurveSet>> {
    check_dip(dip_deg)?;
    if !(2..=100_000).contains(&n) {
        return Err(Error::input("points", format!("must be between 2 and 100000, got {n}")));
    }
    let optima = accel_optima();
    Ok((0..12)
        .map(|k| {
            let ai = optima[k].alpha_i.unwrap_or(0.0);
            let g = Curve { k, sensor: Sensor::Accelerometer, alpha_i: ai, dip: dip_deg };
            let h = Curve { k, sensor: Sensor::Magnetometer, alpha_i: ai, dip: dip_deg };
            let top_h = h.peaks().0;
            let xs: Vec<f64> = (0..n).map(|i| 360.0 * i as f64 / (n - 1) as f64).collect();
            CurveSet {
                name: PARAM_NAMES[k],
                g_norm: xs.iter().map(|&x| g.at(x) / optima[k].top_g).collect(),
                h_norm: xs.iter().map(|&x| h.at(x) / top_h).collect(),
                alpha_m_deg: xs,
            }
        })
        .collect())
}
