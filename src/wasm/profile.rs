//! Profiles, accuracy, Monte Carlo and optimized profiles.

use super::{dip_of, err, from_js, to_js, Failure};
use crate::base::error::Parameter;
use crate::profile::{self, Profile, Timing};
use wasm_bindgen::prelude::*;

/// The curves as `[{name, alpha_m_deg, g_norm, h_norm}]` with Float64Arrays: 12 × 3 × 361
/// numbers, which as JS arrays of numbers took half the call.
fn curves_js(curves: &[profile::CurveSet]) -> Result<JsValue, Failure> {
    let list = js_sys::Array::new();
    for c in curves {
        let o = js_sys::Object::new();
        let set = |k: &str, v: &JsValue| js_sys::Reflect::set(&o, &k.into(), v).map(|_| ());
        set("name", &c.name.into())
            .and_then(|_| set("alpha_m_deg", &js_sys::Float64Array::from(&c.alpha_m_deg[..]).into()))
            .and_then(|_| set("g_norm", &js_sys::Float64Array::from(&c.g_norm[..]).into()))
            .and_then(|_| set("h_norm", &js_sys::Float64Array::from(&c.h_norm[..]).into()))
            .map_err(|_| Failure::Internal("internal: cannot convert the curves".into()))?;
        list.push(&o);
    }
    Ok(list.into())
}

/// How the lists are timed, as the page sends it: `{dwell_s, move_rate_deg_s, setpoints,
/// settle_min}`, each absent one at its default.
fn timing(v: JsValue) -> Result<Timing, Failure> {
    let t: Timing = from_js(v, Parameter::Timing)?;
    t.validate().map_err(err)?;
    Ok(t)
}

fn accuracy_options(v: JsValue) -> Result<crate::design::accuracy::AccuracyOptions, Failure> {
    from_js(v, Parameter::Options)
}

/// The profile for one dip ([`super::dip_of`]: degrees, or a text as [`super::parse_dip`]),
/// with the normalized curves at `curve_points` points over α_M ∈ [0°, 360°]; `timing` as
/// [`timing`] (an oven's set-points time a temperature calibration).
#[wasm_bindgen(js_name = profile)]
pub fn profile_js(dip: JsValue, timing_js: JsValue, curve_points: usize) -> Result<JsValue, Failure> {
    let d = dip_of(&dip)?;
    let p = Profile::new(d, &timing(timing_js)?).map_err(err)?;
    let curves = profile::curves(d, curve_points).map_err(err)?;
    let out = to_js(&p)?;
    js_sys::Reflect::set(&out, &"curves".into(), &curves_js(&curves)?)
        .map_err(|_| Failure::Internal("internal: cannot convert the curves".into()))?;
    Ok(out)
}

/// Worst dilution per group at `n` dips over [−90°, 90°].
#[wasm_bindgen(js_name = dilutionSweep)]
pub fn dilution_sweep(n: usize) -> Result<JsValue, Failure> {
    to_js(&profile::dilution_sweep(n).map_err(err)?)
}

/// Predicted accuracy, dual vs common at `dip`; options `{noise_g, noise_h}`.
#[wasm_bindgen(js_name = accuracy)]
pub fn accuracy(dip: JsValue, options: JsValue) -> Result<JsValue, Failure> {
    let d = dip_of(&dip)?;
    to_js(&crate::design::accuracy::compare(d, &accuracy_options(options)?).map_err(err)?)
}

/// Common/dual error ratios at `n` dips over [−90°, 90°].
#[wasm_bindgen(js_name = accuracySweep)]
pub fn accuracy_sweep(n: usize, options: JsValue) -> Result<JsValue, Failure> {
    to_js(&crate::design::accuracy::ratio_sweep(n, &accuracy_options(options)?).map_err(err)?)
}

/// Monte Carlo runs at `dip` (degrees: the prediction's `dip_deg`) `first .. first + count` (sums, to merge in the worker for progress).
#[wasm_bindgen(js_name = monteCarloChunk)]
pub fn monte_carlo_chunk(dip: f64, options: JsValue, first: f64, count: usize) -> Result<JsValue, Failure> {
    let d = dip_of(&dip.into())?;
    if !(first.is_finite() && first >= 0.0 && first.fract() == 0.0) {
        return Err(Failure::input(Parameter::First, format!("must be a non-negative integer, got {first}")));
    }
    to_js(&crate::design::accuracy::monte_carlo(d, &accuracy_options(options)?, first as u64, count).map_err(err)?)
}

/// Merged Monte Carlo sums → observed RMS next to the prediction.
#[wasm_bindgen(js_name = monteCarloSummary)]
pub fn monte_carlo_summary(dip: f64, options: JsValue, sums: JsValue) -> Result<JsValue, Failure> {
    let d = dip_of(&dip.into())?;
    let o = accuracy_options(options)?;
    let s: crate::design::accuracy::McSums = from_js(sums, Parameter::Sums)?;
    let c = crate::design::accuracy::compare(d, &o).map_err(err)?;
    to_js(&crate::design::accuracy::summarize(&s, &c))
}

/// Optimized common profile next to the dual and common ones at `dip` (degrees: the
/// profile's `dip_deg`); options `{stations, rolls, starts, seed}`, timing as in [`profile_js`].
#[wasm_bindgen(js_name = optimize)]
pub fn optimize(dip: f64, options: JsValue, timing_js: JsValue) -> Result<JsValue, Failure> {
    let d = dip_of(&dip.into())?;
    let o: crate::design::optimize::OptimizeOptions = from_js(options, Parameter::Options)?;
    to_js(&crate::design::optimize::compare(d, &o, &timing(timing_js)?).map_err(err)?)
}

/// Worst-case std (equal total time) of the optimized, dual and common profiles at one
/// dip: `[optimized, dual, common]` (null where not observable).
#[wasm_bindgen(js_name = optimizeWorstAt)]
pub fn optimize_worst_at(dip: f64, options: JsValue) -> Result<JsValue, Failure> {
    let o: crate::design::optimize::OptimizeOptions = from_js(options, Parameter::Options)?;
    to_js(&crate::design::optimize::worst_at(dip, &o).map_err(err)?)
}

/// Merges two Monte Carlo chunks' sums (`a` may be null).
#[wasm_bindgen(js_name = monteCarloMerge)]
pub fn monte_carlo_merge(a: JsValue, b: JsValue) -> Result<JsValue, Failure> {
    let mut a: crate::design::accuracy::McSums = from_js(a, Parameter::FirstSums)?;
    let b: crate::design::accuracy::McSums = from_js(b, Parameter::SecondSums)?;
    a.merge(&b);
    to_js(&a)
}
