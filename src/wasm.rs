//! WebAssembly bindings: translate JS values to core types and back; no maths here.
//! Every export returns `Result<_, JsError>` so bad input is a JS `Error`, never a trap.

use crate::profile::{self, Profile, Timing};
use serde::Serialize;
use wasm_bindgen::prelude::*;

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("internal: cannot convert the result: {e}")))
}

fn err(e: crate::Error) -> JsError {
    JsError::new(&e.to_string())
}

#[derive(Serialize)]
struct ProfileView<'a> {
    #[serde(flatten)]
    profile: &'a Profile,
    curves: Vec<profile::CurveSet>,
}

/// Version and commit of this build: `{version, commit}`.
#[wasm_bindgen(js_name = buildInfo)]
pub fn build_info() -> Result<JsValue, JsError> {
    #[derive(Serialize)]
    struct B {
        version: &'static str,
        commit: &'static str,
    }
    to_js(&B { version: crate::build::VERSION, commit: crate::build::COMMIT })
}

/// Parses a dip (`73`, `61°50'`, `61d50m`, `-35.5`) to degrees.
#[wasm_bindgen(js_name = parseDip)]
pub fn parse_dip(text: &str) -> Result<f64, JsError> {
    crate::dip::parse_dip(text).map_err(err)
}

/// Section 4 for one dip (text as [`parse_dip`]), with the normalized curves at
/// `curve_points` points over α_M ∈ [0°, 360°].
#[wasm_bindgen(js_name = profile)]
pub fn profile_js(dip: &str, dwell_s: f64, move_rate_deg_s: f64, curve_points: usize) -> Result<JsValue, JsError> {
    let d = crate::dip::parse_dip(dip).map_err(err)?;
    let p = Profile::new(d, &Timing { dwell_s, move_rate_deg_s }).map_err(err)?;
    let curves = profile::curves(d, curve_points).map_err(err)?;
    to_js(&ProfileView { profile: &p, curves })
}

/// Worst dilution per group at `n` dips over [−90°, 90°].
#[wasm_bindgen(js_name = dilutionSweep)]
pub fn dilution_sweep(n: usize) -> Result<JsValue, JsError> {
    to_js(&profile::dilution_sweep(n).map_err(err)?)
}

/// Dip and field at a place and date (`YYYY-MM-DD`) from the World Magnetic Model.
#[wasm_bindgen(js_name = fieldAt)]
pub fn field_at(lat_deg: f64, lon_deg: f64, height_m: f64, date: &str) -> Result<JsValue, JsError> {
    to_js(&crate::dip::field_at(lat_deg, lon_deg, height_m, date).map_err(err)?)
}

/// Options of [`calibrate_csv`] as the page sends them (dip as text).
#[derive(serde::Deserialize, Default)]
#[serde(default)]
struct CalibrateOptionsJs {
    dip: Option<String>,
    g: Option<f64>,
    h: Option<f64>,
    g_axes: Option<String>,
    h_axes: Option<String>,
    corrected_csv: bool,
    meta: std::collections::BTreeMap<String, String>,
    temp_order: Option<usize>,
    temp_ref_c: Option<f64>,
    outliers: crate::calibrate::outliers::OutlierMode,
}

fn from_js<T: serde::de::DeserializeOwned + Default>(v: JsValue, what: &str) -> Result<T, JsError> {
    if v.is_undefined() || v.is_null() {
        return Ok(T::default());
    }
    serde_wasm_bindgen::from_value(v).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

/// Parses and calibrates a CSV text; options `{dip, g, h, g_axes, h_axes, corrected_csv}`.
#[wasm_bindgen(js_name = calibrateCsv)]
pub fn calibrate_csv(text: &str, options: JsValue) -> Result<JsValue, JsError> {
    let o: CalibrateOptionsJs = from_js(options, "options")?;
    let dip_deg = match o.dip.as_deref().map(str::trim) {
        Some(d) if !d.is_empty() => Some(crate::dip::parse_dip(d).map_err(err)?),
        _ => None,
    };
    let opts = crate::calibrate::Options {
        dip_deg,
        g: o.g.unwrap_or(1.0),
        h: o.h.unwrap_or(1.0),
        g_axes: o.g_axes,
        h_axes: o.h_axes,
        corrected_csv: o.corrected_csv,
        meta: o.meta,
        temp_order: o.temp_order,
        temp_ref_c: o.temp_ref_c.unwrap_or(25.0),
        outliers: o.outliers,
    };
    to_js(&crate::calibrate::calibrate_csv(text, &opts).map_err(err)?)
}

#[derive(serde::Deserialize, Default)]
#[serde(default)]
struct SimulateOptionsJs {
    dip: Option<String>,
    profile: Option<String>,
    seed: Option<f64>,
    noise_g: Option<f64>,
    noise_h: Option<f64>,
}

#[derive(Serialize)]
struct SimulationView<'a> {
    csv: String,
    truth: &'a crate::simulate::Simulation,
}

/// A simulated module's readings `{csv, truth}`; options `{dip, profile, seed, noise_g, noise_h}`.
#[wasm_bindgen(js_name = simulate)]
pub fn simulate(options: JsValue) -> Result<JsValue, JsError> {
    let o: SimulateOptionsJs = from_js(options, "options")?;
    let d = crate::dip::parse_dip(o.dip.as_deref().unwrap_or("73")).map_err(err)?;
    let seed = o.seed.unwrap_or(1.0);
    if !(seed.is_finite() && seed >= 0.0 && seed.fract() == 0.0 && seed < 9.0e15) {
        return Err(JsError::new(&format!("seed: must be a non-negative integer, got {seed}")));
    }
    let defaults = crate::simulate::SimOptions::default();
    let so = crate::simulate::SimOptions {
        dip_deg: d,
        profile: o.profile.unwrap_or_else(|| "common".into()),
        seed: seed as u64,
        noise_g: o.noise_g.unwrap_or(defaults.noise_g),
        noise_h: o.noise_h.unwrap_or(defaults.noise_h),
        ..defaults
    };
    let sim = crate::simulate::simulate(&so).map_err(err)?;
    to_js(&SimulationView { csv: sim.csv(), truth: &sim })
}

/// The input limits (bytes, rows, line and field length), for the page to check a file's
/// size before reading it.
#[wasm_bindgen(js_name = limits)]
pub fn limits() -> Result<JsValue, JsError> {
    use crate::intake::limits::*;
    #[derive(Serialize)]
    struct L {
        max_bytes: usize,
        max_rows: usize,
        max_line: usize,
        max_field: usize,
        max_columns: usize,
    }
    to_js(&L { max_bytes: MAX_BYTES, max_rows: MAX_ROWS, max_line: MAX_LINE, max_field: MAX_FIELD, max_columns: MAX_COLUMNS })
}

/// Refuses a file larger than the limit with a message that gives both sizes.
#[wasm_bindgen(js_name = checkSize)]
pub fn check_size(bytes: f64) -> Result<(), JsError> {
    let max = crate::intake::limits::MAX_BYTES as f64;
    if bytes.is_nan() || bytes > max {
        return Err(err(crate::Error::TooLarge {
            what: "the CSV file".into(),
            limit: format!("{} MiB", crate::intake::limits::MAX_BYTES >> 20),
            found: format!("{:.1} MiB", bytes / 1048576.0),
        }));
    }
    Ok(())
}

fn accuracy_options(v: JsValue) -> Result<crate::accuracy::AccuracyOptions, JsError> {
    from_js(v, "options")
}

/// Predicted accuracy, dual vs common at `dip`; options `{noise_g, noise_h}`.
#[wasm_bindgen(js_name = accuracy)]
pub fn accuracy(dip: &str, options: JsValue) -> Result<JsValue, JsError> {
    let d = crate::dip::parse_dip(dip).map_err(err)?;
    to_js(&crate::accuracy::compare(d, &accuracy_options(options)?).map_err(err)?)
}

/// Common/dual error ratios at `n` dips over [−90°, 90°].
#[wasm_bindgen(js_name = accuracySweep)]
pub fn accuracy_sweep(n: usize, options: JsValue) -> Result<JsValue, JsError> {
    to_js(&crate::accuracy::ratio_sweep(n, &accuracy_options(options)?).map_err(err)?)
}

/// Monte Carlo runs `first .. first + count` (sums, to merge in the worker for progress).
#[wasm_bindgen(js_name = monteCarloChunk)]
pub fn monte_carlo_chunk(dip: &str, options: JsValue, first: f64, count: usize) -> Result<JsValue, JsError> {
    let d = crate::dip::parse_dip(dip).map_err(err)?;
    if !(first.is_finite() && first >= 0.0 && first.fract() == 0.0) {
        return Err(JsError::new(&format!("first: must be a non-negative integer, got {first}")));
    }
    to_js(&crate::accuracy::monte_carlo(d, &accuracy_options(options)?, first as u64, count).map_err(err)?)
}

/// Merged Monte Carlo sums → observed RMS next to the prediction.
#[wasm_bindgen(js_name = monteCarloSummary)]
pub fn monte_carlo_summary(dip: &str, options: JsValue, sums: JsValue) -> Result<JsValue, JsError> {
    let d = crate::dip::parse_dip(dip).map_err(err)?;
    let o = accuracy_options(options)?;
    let s: crate::accuracy::McSums = serde_wasm_bindgen::from_value(sums).map_err(|e| JsError::new(&format!("sums: {e}")))?;
    let c = crate::accuracy::compare(d, &o).map_err(err)?;
    to_js(&crate::accuracy::summarize(&s, &c))
}

/// Optimized common profile next to the dual and common ones; options
/// `{stations, rolls, starts, seed}`, timing as in [`profile_js`].
#[wasm_bindgen(js_name = optimize)]
pub fn optimize(dip: &str, options: JsValue, dwell_s: f64, move_rate_deg_s: f64) -> Result<JsValue, JsError> {
    let d = crate::dip::parse_dip(dip).map_err(err)?;
    let o: crate::optimize::OptimizeOptions = from_js(options, "options")?;
    let t = Timing { dwell_s, move_rate_deg_s };
    t.validate().map_err(err)?;
    to_js(&crate::optimize::compare(d, &o, &t).map_err(err)?)
}

/// Worst-case std (equal total time) of the optimized, dual and common profiles at one
/// dip: `[optimized, dual, common]` (null where not observable).
#[wasm_bindgen(js_name = optimizeWorstAt)]
pub fn optimize_worst_at(dip: f64, options: JsValue) -> Result<JsValue, JsError> {
    let o: crate::optimize::OptimizeOptions = from_js(options, "options")?;
    to_js(&crate::optimize::worst_at(dip, &o).map_err(err)?)
}

/// Merges two Monte Carlo chunks' sums (`a` may be null).
#[wasm_bindgen(js_name = monteCarloMerge)]
pub fn monte_carlo_merge(a: JsValue, b: JsValue) -> Result<JsValue, JsError> {
    let mut a: crate::accuracy::McSums = from_js(a, "a")?;
    let b: crate::accuracy::McSums = from_js(b, "b")?;
    a.merge(&b);
    to_js(&a)
}
