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
