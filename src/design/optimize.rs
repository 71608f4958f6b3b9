//! Common profiles designed from the information of the calibrator's residuals
//! (docs/MODEL.md §4.5): S roll stations (α_M, α_O, a starting α_I) with R rolls each, α_I spaced
//! 360°/R. Objective: the worst predicted standard deviation over both sensors' twelve
//! parameters (nine sensor-frame in field units, φ θ ψ in radians, per unit reading
//! noise) — the same linearized propagation as the calibrator's standard errors
//! ([`crate::calibrate::uncertainty::analyze`]) on a nominal module. Deterministic:
//! seeded multi-start Nelder–Mead.

use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::{toolface, Orientation};
use crate::base::information::Poly;
use crate::base::information::{normal_equations, worst_sf_std};
use crate::base::model::PARAM_NAMES;
use crate::base::params::{Sensor, NOMINAL_SF};
use crate::base::rng::Rng;
use crate::calibrate::rolls::RollGroup;
use crate::calibrate::uncertainty::{analyze, Steps, ToolFaces, XaInputs};
use crate::calibrate::x_align::MIN_WEIGHT;
use nalgebra::DMatrix;
use serde::Serialize;

/// Unit-noise covariance of one triad calibrated over `stations` (grouped into roll
/// groups of `rolls` consecutive rows), reading the unit fields `fields`.
fn triad_cov(fields: &[[f64; 3]], groups: &[RollGroup]) -> Option<DMatrix<f64>> {
    let (jtj, _, _) = normal_equations(&NOMINAL_SF, fields, 1.0);
    let jtj_inv = jtj.try_inverse()?;
    // the orientations step 3 uses, and their expected tool faces
    let used = |f: &[f64; 3]| f[0].powi(2) + f[1].powi(2) >= MIN_WEIGHT;
    let tf: Vec<f64> = fields.iter().map(|f| toolface(&nalgebra::Vector3::from(*f))).collect();
    let used: Vec<bool> = fields.iter().map(used).collect();
    if used.iter().filter(|&&u| u).count() < 2 {
        return None;
    }
    let st = Steps {
        raw: fields,
        field: 1.0,
        poly: Poly { order: 0, x: None },
        theta: &NOMINAL_SF,
        jtj_inv: &jtj_inv,
        za: Some((groups, 0.0, 0.0)),
        xa: Some(XaInputs { used: &used, toolface: ToolFaces::Rows(&tf), psi: 0.0 }),
    };
    let c = analyze(&st).unit_cov;
    let ok = (0..12).all(|k| c[(k, k)].is_finite() && c[(k, k)] > 0.0);
    // a near-singular information matrix shows as huge variances
    if ok {
        Some(c)
    } else {
        None
    }
}

/// Both triads' unit-noise standard deviations over a list of orientations in roll
/// groups of `rolls` (G then H, [`PARAM_NAMES`] order, angles in radians).
pub fn stds(stations: &[Orientation], rolls: usize, dip: f64) -> Option<[[f64; 12]; 2]> {
    let groups: Vec<RollGroup> = (0..stations.len() / rolls.max(1))
        .map(|s| RollGroup { label: format!("station {}", s + 1), rows: (s * rolls..(s + 1) * rolls).map(|i| i as u32).collect() })
        .collect();
    let g: Vec<[f64; 3]> = stations.iter().map(|o| o.gravity().into()).collect();
    let h: Vec<[f64; 3]> = stations.iter().map(|o| o.field(dip).into()).collect();
    let (cg, ch) = (triad_cov(&g, &groups)?, triad_cov(&h, &groups)?);
    Some([std::array::from_fn(|k| cg[(k, k)].sqrt()), std::array::from_fn(|k| ch[(k, k)].sqrt())])
}

/// The orientations of S stations `x = [α_M, α_O, α_I0]*S` (degrees) with R rolls.
pub fn expand(x: &[f64], rolls: usize) -> Vec<Orientation> {
    let mut v = Vec::with_capacity(x.len() / 3 * rolls);
    for s in x.chunks(3) {
        for r in 0..rolls {
            let ai = (s[2] + 360.0 * r as f64 / rolls as f64).rem_euclid(360.0);
            v.push(Orientation::new(ai, s[0].rem_euclid(360.0), s[1].rem_euclid(360.0)));
        }
    }
    v
}

/// The sensor-frame part of the objective alone: ~10× cheaper, used for the
/// multi-start search before the full objective polishes.
fn sf_objective(x: &[f64], rolls: usize, dip: f64) -> f64 {
    worst_sf_std(&expand(x, rolls), dip)
}

fn objective(x: &[f64], rolls: usize, dip: f64) -> f64 {
    match stds(&expand(x, rolls), rolls, dip) {
        Some(s) => s.iter().flatten().cloned().fold(0.0, f64::max),
        None => f64::INFINITY,
    }
}

/// Nelder–Mead from `x0` with initial step `step` (degrees), `iters` iterations.
fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, x0: &[f64], step: f64, iters: usize) -> (Vec<f64>, f64) {
    let n = x0.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    simplex.push((x0.to_vec(), f(x0)));
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += step;
        let v = f(&x);
        simplex.push((x, v));
    }
    for _ in 0..iters {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let worst = simplex[n].clone();
        let centroid: Vec<f64> = (0..n).map(|j| simplex[..n].iter().map(|s| s.0[j]).sum::<f64>() / n as f64).collect();
        let along = |t: f64| -> Vec<f64> { (0..n).map(|j| centroid[j] + t * (worst.0[j] - centroid[j])).collect() };
        let xr = along(-1.0);
        let fr = f(&xr);
        if fr < simplex[0].1 {
            let xe = along(-2.0);
            let fe = f(&xe);
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let xc = along(0.5);
            let fc = f(&xc);
            if fc < worst.1 {
                simplex[n] = (xc, fc);
            } else {
                let best = simplex[0].0.clone();
                for s in simplex.iter_mut().skip(1) {
                    let x: Vec<f64> = (0..n).map(|j| best[j] + 0.5 * (s.0[j] - best[j])).collect();
                    *s = (x.clone(), f(&x));
                }
            }
        }
        let spread = simplex.iter().map(|s| s.1).fold(f64::MIN, f64::max) - simplex.iter().map(|s| s.1).fold(f64::MAX, f64::min);
        if spread.abs() < 1e-10 && simplex[0].1.is_finite() {
            break;
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex.swap_remove(0)
}

/// Optimizer settings.
#[derive(Debug, Clone, Copy, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(default)]
pub struct OptimizeOptions {
    pub stations: usize,
    pub rolls: usize,
    pub starts: usize,
    pub seed: u64,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions { stations: 3, rolls: 4, starts: 8, seed: 1 }
    }
}

/// One optimized orientation.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct OptimizedStation {
    pub alpha_i_deg: f64,
    pub alpha_m_deg: f64,
    pub alpha_o_deg: f64,
    /// 1-based roll station.
    pub station: usize,
}

/// A parameter's predicted standard deviation (σ units; angles in degrees per σ).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct ParamStd {
    pub name: &'static str,
    pub sensor: Sensor,
    pub std: f64,
}

/// The optimized profile.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Optimized {
    pub stations: usize,
    pub rolls: usize,
    /// The rolls' spacing in α_I at each station: 360°/R.
    pub roll_spacing_deg: f64,
    pub orientations: Vec<OptimizedStation>,
    /// At equal total time with a 24-orientation run (×√(K/24)), in σ (angles: rad per σ
    /// for the objective, reported in degrees per σ with name `…_deg`).
    pub std: Vec<ParamStd>,
    pub worst_sf_std_g: f64,
    pub worst_sf_std_h: f64,
    pub worst_alignment_std_deg: f64,
    /// The objective's value (worst over all 24, angles in radians), own dwell.
    pub objective: f64,
}

fn std_list(s: &[[f64; 12]; 2], scale: f64) -> Vec<ParamStd> {
    let mut v = Vec::new();
    for (si, sensor) in Sensor::BOTH.into_iter().enumerate() {
        for k in 0..12 {
            let deg = if k >= 9 { 180.0 / std::f64::consts::PI } else { 1.0 };
            v.push(ParamStd { name: PARAM_NAMES[k], sensor, std: s[si][k] * scale * deg });
        }
    }
    v
}

/// Worst sensor-frame std per sensor and worst alignment std (degrees).
fn worst(s: &[[f64; 12]; 2], scale: f64) -> (f64, f64, f64) {
    let sf = |i: usize| s[i][..9].iter().cloned().fold(0.0, f64::max) * scale;
    let al = s.iter().flat_map(|x| x[9..].iter()).cloned().fold(0.0, f64::max) * scale;
    (sf(0), sf(1), al.to_degrees())
}

/// Optimizes S × R stations at `dip` (degrees).
pub fn optimize(dip: f64, o: &OptimizeOptions) -> Result<Optimized> {
    crate::base::validate::dip(dip)?;
    if !(2..=8).contains(&o.stations) {
        return Err(Error::input(Parameter::Stations, format!("must be between 2 and 8, got {}", o.stations)));
    }
    if !(3..=12).contains(&o.rolls) {
        return Err(Error::input(Parameter::Rolls, format!("must be between 3 and 12 (the Z-axis step needs 3), got {}", o.rolls)));
    }
    if !(1..=64).contains(&o.starts) {
        return Err(Error::input(Parameter::Starts, format!("must be between 1 and 64, got {}", o.starts)));
    }
    let f = |x: &[f64]| objective(x, o.rolls, dip);
    let f_sf = |x: &[f64]| sf_objective(x, o.rolls, dip);
    let mut rng = Rng::new(o.seed);
    let mut best: (Vec<f64>, f64) = (vec![], f64::INFINITY);
    for start in 0..o.starts {
        // stations spread over α_M, α_O; the first start is a regular pattern
        let x0: Vec<f64> = (0..o.stations)
            .flat_map(|s| {
                let frac = (s as f64 + 0.5) / o.stations as f64;
                if start == 0 {
                    [180.0 * frac, 360.0 * frac, 0.0]
                } else {
                    [180.0 * rng.uniform(), 360.0 * rng.uniform(), 90.0 * rng.uniform()]
                }
            })
            .collect();
        let (x, v) = nelder_mead(&f_sf, &x0, 25.0, 100 * 3 * o.stations);
        if v < best.1 {
            best = (x, v);
        }
    }
    // polish the best start on the full objective (sensor frame and alignment angles)
    let (x, v) = nelder_mead(&f, &best.0, 3.0, 30 * 3 * o.stations);
    best = (x, v);
    if !best.1.is_finite() {
        return Err(Error::input(Parameter::Optimize, "no observable profile found"));
    }
    let list = expand(&best.0, o.rolls);
    let s = stds(&list, o.rolls, dip).ok_or_else(|| Error::input(Parameter::Optimize, "the optimized profile is not observable"))?;
    let scale = (list.len() as f64 / 24.0).sqrt();
    let (wg, wh, wa) = worst(&s, scale);
    Ok(Optimized {
        stations: o.stations,
        rolls: o.rolls,
        roll_spacing_deg: 360.0 / o.rolls as f64,
        orientations: list
            .iter()
            .enumerate()
            .map(|(i, x)| OptimizedStation {
                alpha_i_deg: round6(x.alpha_i_deg),
                alpha_m_deg: round6(x.alpha_m_deg),
                alpha_o_deg: round6(x.alpha_o_deg),
                station: i / o.rolls + 1,
            })
            .collect(),
        std: std_list(&s, scale),
        worst_sf_std_g: wg,
        worst_sf_std_h: wh,
        worst_alignment_std_deg: wa,
        objective: best.1,
    })
}

fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// One profile in the side-by-side comparison.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Candidate {
    pub name: &'static str,
    pub orientations: usize,
    /// Per parameter std in σ at equal dwell (the profile's own dwell) and at equal total
    /// time with a 24-orientation run.
    pub std_equal_dwell: Vec<ParamStd>,
    pub std_equal_time: Vec<ParamStd>,
    pub worst_equal_dwell: f64,
    pub worst_equal_time: f64,
    /// Table time (s) at the given dwell and move rate.
    pub time_s: f64,
    /// Table and oven time (s) at every set-point of the timing.
    pub oven_s: f64,
    /// Table time (s) to reach the optimized profile's worst-case accuracy (dwell scaled
    /// by (worst/worst_optimized)²).
    pub time_to_match_s: f64,
}

/// The optimized, dual and common profiles side by side.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct OptimizedVersusCandidates {
    pub dip_deg: f64,
    pub optimized: Optimized,
    pub candidates: Vec<Candidate>,
}

fn candidate(
    name: &'static str,
    list: &[Orientation],
    rolls_of: Option<usize>,
    dip: f64,
    t: &crate::profile::Timing,
    target: Option<f64>,
) -> Option<Candidate> {
    let s = match rolls_of {
        Some(r) => stds(list, r, dip)?,
        None => {
            let p = crate::design::accuracy::predict(list, dip, 1.0, 1.0).ok()?;
            let rad = |v: &[f64]| -> [f64; 12] { std::array::from_fn(|k| if k >= 9 { v[k].to_radians() } else { v[k] }) };
            [rad(&p.std_g), rad(&p.std_h)]
        }
    };
    let scale = (list.len() as f64 / 24.0).sqrt();
    let w = s.iter().flatten().cloned().fold(0.0, f64::max);
    let time_s = t.total_s(list);
    let target = target.unwrap_or(w);
    let dwell = t.dwell_s * (w / target).powi(2);
    let time_to_match_s = crate::profile::Timing { dwell_s: dwell, ..*t }.total_s(list);
    Some(Candidate {
        name,
        orientations: list.len(),
        std_equal_dwell: std_list(&s, 1.0),
        std_equal_time: std_list(&s, scale),
        worst_equal_dwell: w,
        worst_equal_time: w * scale,
        time_s,
        oven_s: t.oven_s(time_s),
        time_to_match_s,
    })
}

/// Optimizes and compares with the dual and the common (pairing in use) and the paper's
/// common profiles (those that are observable at this dip).
pub fn compare(dip: f64, o: &OptimizeOptions, t: &crate::profile::Timing) -> Result<OptimizedVersusCandidates> {
    let opt = optimize(dip, o)?;
    let p = crate::profile::Profile::new(dip, t)?;
    let list = |l: &[crate::profile::Station]| l.iter().map(|s| s.orientation()).collect::<Vec<_>>();
    let ol: Vec<Orientation> = opt.orientations.iter().map(|s| Orientation::new(s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg)).collect();
    let mut candidates = Vec::new();
    let first =
        candidate("optimized", &ol, Some(o.rolls), dip, t, None).ok_or_else(|| Error::input(Parameter::Optimize, "not observable"))?;
    let target = first.worst_equal_dwell;
    candidates.push(first);
    for (name, l) in [("dual", &p.profiles.dual), ("common", &p.profiles.common), ("paper common", &p.profiles.paper_common)] {
        if let Some(c) = candidate(name, &list(l), None, dip, t, Some(target)) {
            candidates.push(c);
        }
    }
    Ok(OptimizedVersusCandidates { dip_deg: dip, optimized: opt, candidates })
}

/// Worst-case std (equal total time, σ) of the optimized, dual and common profiles at
/// one dip (a worker calls it dip by dip, with progress in between).
pub fn worst_at(dip: f64, o: &OptimizeOptions) -> Result<[Option<f64>; 3]> {
    let c = compare(dip, o, &crate::profile::Timing::default())?;
    let get = |n: &str| c.candidates.iter().find(|x| x.name == n).map(|x| x.worst_equal_time);
    Ok([get("optimized"), get("dual"), get("common")])
}
