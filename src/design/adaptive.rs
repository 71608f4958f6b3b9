//! Adaptive acquisition (docs/MODEL.md §4.6): after a first station set that determines
//! every parameter, the next table orientation is the candidate that most lowers the worst
//! sensor-frame standard deviation of both triads, and the session is done when that worst
//! σ is below a target (by default the dual profile's at the same reading noise).
//!
//! The information is the calibrator's own: the sensor-frame normal equations
//! ([`normal_equations`]) of the stations taken, at the current estimate of the module
//! (or the nominal one), and each candidate's row gradient from the same residual
//! ([`sf_residual_grad`]); a candidate's effect on every variance is the rank-one update of
//! the inverse. σ are in field units per triad (the calibrator's sensor-frame standard
//! errors of a normalized calibration): `noise · √diag (JᵀJ)⁻¹`.

use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::Orientation;
use crate::base::information::normal_equations;
use crate::base::model::sf_residual_grad;
use crate::base::params::NOMINAL_SF;
use crate::design::optimize::{optimize, OptimizeOptions};
use crate::profile::{Profile, Timing};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Where the next orientation may come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Candidates {
    /// The dual, common and optimized (3 × 4) profiles' orientations at the dip.
    Profiles,
    /// Every table orientation on a 15° grid (α_I, α_O in [0°, 360°), α_M in [0°, 180°]).
    Grid15,
    /// The lab's own list.
    List(Vec<Orientation>),
}

/// Settings of an adaptive session.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveOptions {
    pub dip_deg: f64,
    /// Reading noise per station (field units: the station mean's σ, equal dwell per
    /// station), accelerometer and magnetometer.
    pub noise_g: f64,
    pub noise_h: f64,
    pub candidates: Candidates,
    /// Stop when every sensor-frame σ is below this (field units); `None`: the dual
    /// profile's worst σ at this noise.
    pub target: Option<f64>,
}

/// What to do next.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Proposal {
    /// The next orientation; `None` when done.
    pub next: Option<Orientation>,
    /// Worst sensor-frame σ of the stations so far (field units); `None` while some
    /// parameter is not determined.
    pub worst_now: Option<f64>,
    /// The worst σ expected once `next` is taken (`worst_now` when done; ∞ while the
    /// parameters are still not all determined after it).
    pub worst_after: f64,
    /// The parameter that sets `worst_now` (or, before that, the first undetermined one),
    /// in words, e.g. "magnetometer x bias".
    pub limiting: String,
    pub target: f64,
    pub done: bool,
}

/// The nine sensor-frame parameters in words ([`crate::base::params::SF_NAMES`] order).
const WORDS: [&str; 9] = [
    "x scale factor",
    "xy misalignment",
    "xz misalignment",
    "y scale factor",
    "yz misalignment",
    "z scale factor",
    "x bias",
    "y bias",
    "z bias",
];

/// Rows of the optimized profile that starts a session: 3 roll stations × 3 rolls (the
/// fewest that determine every parameter, za's roll groups included).
const FIRST_SET: OptimizeOptions = OptimizeOptions { stations: 3, rolls: 3, starts: 8, seed: 1 };

/// The first station set: the optimized profile of 3 roll stations × 3 rolls at the dip,
/// 9 stations (the sensor frame's nine parameters need nine; three roll groups give the
/// Z-axis step; its tool faces the X-axis step).
pub fn first_set(o: &AdaptiveOptions) -> Result<Vec<Orientation>> {
    check(o)?;
    optimized(o.dip_deg, &FIRST_SET)
}

/// The optimized profile's orientations at `dip`, remembered: the optimizer takes ~0.2 s
/// and a session asks at every station for the same dip (deterministic, so remembering
/// changes no result; the last [`REMEMBERED`] are kept).
fn optimized(dip: f64, opts: &OptimizeOptions) -> Result<Vec<Orientation>> {
    type Memo = Vec<((u64, usize, usize, usize, u64), Vec<Orientation>)>;
    static MEMO: std::sync::Mutex<Memo> = std::sync::Mutex::new(Vec::new());
    let key = (dip.to_bits(), opts.stations, opts.rolls, opts.starts, opts.seed);
    if let Some(v) = MEMO.lock().ok().and_then(|m| m.iter().find(|(k, _)| *k == key).map(|(_, v)| v.clone())) {
        return Ok(v);
    }
    let opt = optimize(dip, opts)?;
    let v: Vec<Orientation> = opt.orientations.iter().map(|s| Orientation::new(s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg)).collect();
    if let Ok(mut m) = MEMO.lock() {
        if m.len() >= REMEMBERED {
            m.remove(0);
        }
        m.push((key, v.clone()));
    }
    Ok(v)
}

/// How many optimized profiles [`optimized`] remembers.
const REMEMBERED: usize = 8;

fn check(o: &AdaptiveOptions) -> Result<()> {
    crate::base::validate::dip(o.dip_deg)?;
    crate::base::validate::noise(o.noise_g, Parameter::NoiseG)?;
    crate::base::validate::noise(o.noise_h, Parameter::NoiseH)?;
    if let Some(t) = o.target {
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::input(Parameter::Profile, format!("the adaptive target must be a finite number > 0, got {t}")));
        }
    }
    if let Candidates::List(l) = &o.candidates {
        if l.is_empty() {
            return Err(Error::input(Parameter::Profile, "the adaptive candidate list is empty"));
        }
    }
    Ok(())
}

/// The candidate orientations of `o`.
pub fn candidates(o: &AdaptiveOptions) -> Result<Vec<Orientation>> {
    Ok(match &o.candidates {
        Candidates::List(l) => l.clone(),
        Candidates::Grid15 => {
            let mut v = Vec::new();
            for m in 0..=12 {
                // at α_M = 0° or 180° only α_I + α_O (resp. α_I − α_O) counts: one α_O
                let outer = if m == 0 || m == 12 { 1 } else { 24 };
                for out in 0..outer {
                    for i in 0..24 {
                        v.push(Orientation::new(15.0 * i as f64, 15.0 * m as f64, 15.0 * out as f64));
                    }
                }
            }
            v
        }
        Candidates::Profiles => {
            let p = Profile::new(o.dip_deg, &Timing::default())?;
            let mut v: Vec<Orientation> = p.profiles.dual.iter().chain(&p.profiles.common).map(|s| s.orientation()).collect();
            v.extend(optimized(o.dip_deg, &OptimizeOptions::default())?);
            dedup(v)
        }
    })
}

/// Drops orientations equal to an earlier one within 0.01° on every axis.
fn dedup(v: Vec<Orientation>) -> Vec<Orientation> {
    let mut out: Vec<Orientation> = Vec::with_capacity(v.len());
    for o in v {
        if !out.iter().any(|x| same(x, &o)) {
            out.push(o);
        }
    }
    out
}

fn same(a: &Orientation, b: &Orientation) -> bool {
    let d = |x: f64, y: f64| crate::base::geometry::wrap_deg(x - y, 360.0).abs() < 0.01;
    d(a.alpha_i_deg, b.alpha_i_deg) && d(a.alpha_m_deg, b.alpha_m_deg) && d(a.alpha_o_deg, b.alpha_o_deg)
}

/// One triad's sensor frame as the design sees it: the parameters (normalized: the raw
/// scale divided out) and the reading they predict for a unit field direction.
struct Frame {
    p: [f64; 9],
}

impl Frame {
    /// The estimate scaled to raw readings of about unit size: `M/s`, `b·s` with `s` the
    /// geometric mean of M's diagonal, so that σ come out in field units whatever the raw
    /// units (the nominal frame is its own normalization).
    fn new(estimate: Option<&[f64; 9]>) -> Result<Frame> {
        let Some(p) = estimate else { return Ok(Frame { p: NOMINAL_SF }) };
        let s = (p[0] * p[3] * p[5]).cbrt();
        if !(p.iter().all(|x| x.is_finite()) && p[0] > 0.0 && p[3] > 0.0 && p[5] > 0.0 && s.is_finite() && s > 0.0) {
            return Err(Error::input(Parameter::Calibration, "the sensor-frame estimate needs finite values and a positive diagonal of M"));
        }
        let mut q = *p;
        for k in 0..6 {
            q[k] /= s;
        }
        for k in 6..9 {
            q[k] *= s;
        }
        Ok(Frame { p: q })
    }
    /// The raw reading of unit field direction `u`: `b + M⁻¹u` (M upper triangular).
    fn reading(&self, u: &[f64; 3]) -> [f64; 3] {
        let p = &self.p;
        let z = u[2] / p[5];
        let y = (u[1] - p[4] * z) / p[3];
        let x = (u[0] - p[1] * y - p[2] * z) / p[0];
        [x + p[6], y + p[7], z + p[8]]
    }
}

/// The body field directions a triad sees over `list`: gravity (0) or the Earth field (1).
fn fields(list: &[Orientation], sensor: usize, dip: f64) -> Vec<[f64; 3]> {
    list.iter().map(|o| if sensor == 0 { o.gravity().into() } else { o.field(dip).into() }).collect()
}

/// One triad's information so far: `(JᵀJ)⁻¹` when every parameter is determined.
struct Triad {
    frame: Frame,
    noise: f64,
    inv: Option<SMatrix<f64, 9, 9>>,
}

/// Largest accepted `σ/noise` of a parameter: beyond it the direction counts as not
/// determined (a near-singular JᵀJ shows as huge variances).
const UNDETERMINED: f64 = 1e6;

impl Triad {
    fn new(frame: Frame, noise: f64, taken: &[[f64; 3]]) -> Triad {
        let rows: Vec<[f64; 3]> = taken.iter().map(|u| frame.reading(u)).collect();
        let (jtj, _, _) = normal_equations(&frame.p, &rows, 1.0);
        // on the stack: the proposal updates it once per candidate
        let jtj = SMatrix::<f64, 9, 9>::from_fn(|i, j| jtj[(i, j)]);
        let inv = (taken.len() >= 9)
            .then(|| jtj.try_inverse())
            .flatten()
            .filter(|c| (0..9).all(|k| c[(k, k)].is_finite() && c[(k, k)] > 0.0 && c[(k, k)].sqrt() < UNDETERMINED));
        Triad { frame, noise, inv }
    }
    /// σ of each parameter now (field units).
    fn stds(&self) -> Option<[f64; 9]> {
        let c = self.inv.as_ref()?;
        Some(std::array::from_fn(|k| self.noise * c[(k, k)].sqrt()))
    }
    /// σ of each parameter once a station sees unit field `u`: the rank-one update
    /// `C − (Cg)(Cg)ᵀ/(1 + gᵀCg)` of the inverse, diagonal only.
    fn stds_after(&self, u: &[f64; 3]) -> Option<[f64; 9]> {
        let c = self.inv.as_ref()?;
        let (_, g, _) = sf_residual_grad(&self.frame.p, &self.frame.reading(u), 1.0);
        let cg: SVector<f64, 9> = c * SVector::<f64, 9>::from(g);
        let denom = 1.0 + cg.iter().zip(&g).map(|(a, b)| a * b).sum::<f64>();
        Some(std::array::from_fn(|k| self.noise * (c[(k, k)] - cg[k] * cg[k] / denom).max(0.0).sqrt()))
    }
}

/// The worst of both triads' σ and the parameter that sets it (sensor, index).
fn worst_of(s: &[[f64; 9]; 2]) -> (f64, usize, usize) {
    let mut w = (f64::NEG_INFINITY, 0, 0);
    for (t, v) in s.iter().enumerate() {
        for (k, x) in v.iter().enumerate() {
            if *x > w.0 {
                w = (*x, t, k);
            }
        }
    }
    w
}

fn words(sensor: usize, k: usize) -> String {
    format!("{} {}", if sensor == 0 { "accelerometer" } else { "magnetometer" }, WORDS[k])
}

/// The default target: the dual profile's worst sensor-frame σ at this noise (field units;
/// with equal noises, [`crate::base::information::worst_sf_std`] of the dual list times it).
pub fn dual_target(o: &AdaptiveOptions) -> Result<f64> {
    check(o)?;
    let [g, h] = dual_worst(o.dip_deg)?;
    Ok((g * o.noise_g).max(h * o.noise_h))
}

/// The dual profile's worst sensor-frame σ per unit station noise at `dip`, accelerometer
/// and magnetometer (the nominal module).
pub fn dual_worst(dip: f64) -> Result<[f64; 2]> {
    crate::base::validate::dip(dip)?;
    let p = Profile::new(dip, &Timing::default())?;
    let dual: Vec<Orientation> = p.profiles.dual.iter().map(|s| s.orientation()).collect();
    let mut w = [0.0; 2];
    for (sensor, w) in w.iter_mut().enumerate() {
        let t = Triad::new(Frame::new(None)?, 1.0, &fields(&dual, sensor, dip));
        let s = t.stds().ok_or_else(|| Error::input(Parameter::Profile, "the dual profile does not determine the sensor frame"))?;
        *w = s.iter().cloned().fold(0.0, f64::max);
    }
    Ok(w)
}

/// The next orientation after `taken` (in the order taken), from the information of the
/// stations so far at `estimate` (each triad's nine sensor-frame parameters, accelerometer
/// then magnetometer, as the calibrator reports them; `None`: the nominal module).
///
/// While the stations taken do not determine every parameter, the next is the first
/// station of [`first_set`] not yet taken. After that, it is the candidate whose station
/// gives the smallest worst σ of both triads (ties: the smaller sum of squared σ, then the
/// first in the candidate list); done when the worst σ now is at or below the target.
pub fn propose(taken: &[Orientation], estimate: Option<&[[f64; 9]; 2]>, o: &AdaptiveOptions) -> Result<Proposal> {
    proposal(taken, estimate, o, true)
}

/// As [`propose`], but never done: the best next station whatever the target. A session
/// that stops by the σ its calibration reports (crate::live, docs/MODEL.md §4.6 "Stop")
/// asks this, so that the stop and the σ on screen are one figure.
pub fn propose_next(taken: &[Orientation], estimate: Option<&[[f64; 9]; 2]>, o: &AdaptiveOptions) -> Result<Proposal> {
    proposal(taken, estimate, o, false)
}

fn proposal(taken: &[Orientation], estimate: Option<&[[f64; 9]; 2]>, o: &AdaptiveOptions, stop: bool) -> Result<Proposal> {
    check(o)?;
    let target = match o.target {
        Some(t) => t,
        None => dual_target(o)?,
    };
    let triads: Vec<Triad> = (0..2)
        .map(|s| {
            let frame = Frame::new(estimate.map(|e| &e[s]))?;
            Ok(Triad::new(frame, if s == 0 { o.noise_g } else { o.noise_h }, &fields(taken, s, o.dip_deg)))
        })
        .collect::<Result<_>>()?;
    let now = match (triads[0].stds(), triads[1].stds()) {
        (Some(g), Some(h)) => Some([g, h]),
        _ => None,
    };
    let Some(now) = now else {
        // not yet determined: the first set, in its order
        let first = first_set(o)?;
        let next = first.iter().find(|f| !taken.iter().any(|t| same(t, f))).copied();
        let limiting = match triads.iter().position(|t| t.inv.is_none()) {
            Some(0) => "accelerometer sensor frame (not yet determined)",
            _ => "magnetometer sensor frame (not yet determined)",
        };
        let mut after = taken.to_vec();
        after.extend(next);
        let worst_after = predicted_worst(&after, estimate, o)?;
        return Ok(Proposal { next, worst_now: None, worst_after, limiting: limiting.into(), target, done: false });
    };
    let (worst, ws, wk) = worst_of(&now);
    let limiting = words(ws, wk);
    if stop && worst <= target {
        return Ok(Proposal { next: None, worst_now: Some(worst), worst_after: worst, limiting, target, done: true });
    }
    let cands = candidates(o)?;
    let mut best: Option<(f64, f64, Orientation)> = None;
    for c in &cands {
        let u = [c.gravity().into(), c.field(o.dip_deg).into()];
        let (Some(g), Some(h)) = (triads[0].stds_after(&u[0]), triads[1].stds_after(&u[1])) else { continue };
        let s = [g, h];
        let w = worst_of(&s).0;
        let sum: f64 = s.iter().flatten().map(|x| x * x).sum();
        let better = match &best {
            None => true,
            Some((bw, bs, _)) => w < *bw * (1.0 - 1e-12) || (w <= *bw * (1.0 + 1e-12) && sum < *bs),
        };
        if better {
            best = Some((w, sum, *c));
        }
    }
    let (worst_after, _, next) = best.ok_or_else(|| Error::input(Parameter::Profile, "no adaptive candidate orientation"))?;
    Ok(Proposal { next: Some(next), worst_now: Some(worst), worst_after, limiting, target, done: false })
}

/// The worst sensor-frame σ of both triads over `list` at `estimate` (field units; ∞ when
/// some parameter is not determined).
pub fn predicted_worst(list: &[Orientation], estimate: Option<&[[f64; 9]; 2]>, o: &AdaptiveOptions) -> Result<f64> {
    let mut w: f64 = 0.0;
    for s in 0..2 {
        let t = Triad::new(Frame::new(estimate.map(|e| &e[s]))?, if s == 0 { o.noise_g } else { o.noise_h }, &fields(list, s, o.dip_deg));
        match t.stds() {
            Some(v) => w = w.max(v.iter().cloned().fold(0.0, f64::max)),
            None => return Ok(f64::INFINITY),
        }
    }
    Ok(w)
}
