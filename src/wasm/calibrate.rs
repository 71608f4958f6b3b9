//! Calibration: CSV text or a file streamed in chunks, and the simulated examples.

use super::{err, from_js, to_js, Failure};
use crate::base::error::Parameter;
use crate::calibrate::{calibrate_csv as calibrate_text, calibrate_parsed, Options};
use crate::intake;
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// The page's options, read by the core ([`Options::from_data`]: the dip and the axis
/// mappings once, a bad one named as data).
fn options(v: JsValue) -> Result<Options, Failure> {
    let data: serde_json::Value = from_js(v, Parameter::Options)?;
    Options::from_data(&data).map_err(Failure::from)
}

/// Parses and calibrates a CSV text; options `{dip, g, h, g_axes, h_axes, corrected_csv,
/// meta, temp_order, temp_ref_c, outliers, limits}`; the result carries its `verdict`.
#[wasm_bindgen(js_name = calibrateCsv)]
pub fn calibrate_csv(text: &str, options_js: JsValue) -> Result<JsValue, Failure> {
    to_js(&calibrate_text(text, &options(options_js)?).map_err(err)?)
}

/// A CSV file read in chunks (the worker pushes `File.stream()`'s), so that its text is
/// never one string; then calibrated.
#[wasm_bindgen]
pub struct CsvStream {
    inner: Option<intake::Stream>,
    bytes: f64,
}

#[wasm_bindgen]
impl CsvStream {
    /// A reader for a file of `size` bytes (a File's `size`; leave it out if unknown): the
    /// rows get their room once instead of growing.
    #[wasm_bindgen(constructor)]
    #[allow(clippy::new_without_default)] // a JS constructor
    pub fn new(size: Option<f64>) -> CsvStream {
        let len = size.filter(|s| s.is_finite() && *s > 0.0).map_or(0, |s| s.min(usize::MAX as f64) as usize);
        CsvStream { inner: Some(intake::Stream::with_len_hint(len)), bytes: 0.0 }
    }
    /// The next chunk of the file's bytes (any boundary).
    pub fn push(&mut self, chunk: &[u8]) -> Result<(), Failure> {
        let s = self.inner.as_mut().ok_or_else(|| Failure::Internal("the file was already calibrated".into()))?;
        self.bytes += chunk.len() as f64;
        s.push(chunk).map_err(err)
    }
    /// Bytes pushed so far.
    pub fn bytes(&self) -> f64 {
        self.bytes
    }
    /// Ends the file and calibrates it (options as [`calibrate_csv`]).
    pub fn calibrate(&mut self, options_js: JsValue) -> Result<JsValue, Failure> {
        let o = options(options_js)?;
        let s = self.inner.take().ok_or_else(|| Failure::Internal("the file was already calibrated".into()))?;
        to_js(&calibrate_parsed(s.finish().map_err(err)?, &o).map_err(err)?)
    }
}

/// The unit of a triad calibrated to `field` (`sensor`: `g` or `h`; `unit`: what the
/// report's meta says, `g_units` / `h_units`, if anything), as the core finds it
/// (`base::units::resolve`): what the page names a triad's field-unit figures in.
#[wasm_bindgen(js_name = fieldUnit)]
pub fn field_unit(sensor: &str, field: f64, unit: Option<String>) -> Result<JsValue, Failure> {
    let sensor = match sensor {
        "g" => crate::base::params::Sensor::Accelerometer,
        "h" => crate::base::params::Sensor::Magnetometer,
        _ => return Err(Failure::Internal(format!("internal: no sensor {sensor:?} (g or h)"))),
    };
    to_js(&crate::base::units::resolve(sensor, field, None, unit.as_deref(), None).map_err(err)?)
}

#[derive(serde::Deserialize, Default)]
#[serde(default)]
struct SimulateOptionsJs {
    dip: Option<String>,
    profile: Option<String>,
    seed: Option<f64>,
    noise_g: Option<f64>,
    noise_h: Option<f64>,
    repeats: Option<usize>,
    temps: Vec<f64>,
    cooling: Option<[f64; 2]>,
    tempco: Option<crate::simulate::TempCo>,
}

#[derive(Serialize)]
struct SimulationView<'a> {
    csv: String,
    truth: &'a crate::simulate::Simulation,
}

fn seed(x: Option<f64>) -> Result<u64, Failure> {
    let s = x.unwrap_or(1.0);
    if !(s.is_finite() && s >= 0.0 && s.fract() == 0.0 && s < 9.0e15) {
        return Err(Failure::input(Parameter::Seed, format!("must be a non-negative integer, got {s}")));
    }
    Ok(s as u64)
}

/// A simulated module's readings `{csv, truth}`; options `{dip, profile, seed, noise_g,
/// noise_h, repeats, temps, cooling, tempco}`.
#[wasm_bindgen(js_name = simulate)]
pub fn simulate(options_js: JsValue) -> Result<JsValue, Failure> {
    let o: SimulateOptionsJs = from_js(options_js, Parameter::Options)?;
    let d = crate::simulate::SimOptions::default();
    let so = crate::simulate::SimOptions {
        dip_deg: crate::base::dip::parse_dip(o.dip.as_deref().unwrap_or("73")).map_err(err)?,
        profile: o.profile.unwrap_or_else(|| d.profile.clone()),
        seed: seed(o.seed)?,
        noise_g: o.noise_g.unwrap_or(d.noise_g),
        noise_h: o.noise_h.unwrap_or(d.noise_h),
        repeats: o.repeats.unwrap_or(d.repeats),
        temps: o.temps,
        cooling: o.cooling,
        tempco: o.tempco.unwrap_or(d.tempco),
        ..d
    };
    let sim = crate::simulate::simulate(&so).map_err(err)?;
    to_js(&SimulationView { csv: sim.csv(), truth: &sim })
}
