//! WebAssembly bindings: translate JS values to core types and back; no maths here.
//! Every export returns `Result<_, JsError>` so bad input is a JS `Error`, never a trap.
//! [`profile`]: profiles, accuracy, optimizer; [`calibrate`]: calibration, streaming,
//! simulation; [`check`]: apply, compare, certificate; [`well`]: position uncertainty
//! along a survey and the module's error model.

pub mod calibrate;
pub mod check;
pub mod profile;
pub mod well;

pub use calibrate::{calibrate_csv, simulate, CsvStream};
pub use profile::profile_js;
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

fn from_js<T: serde::de::DeserializeOwned + Default>(v: JsValue, what: &str) -> Result<T, JsError> {
    if v.is_undefined() || v.is_null() {
        return Ok(T::default());
    }
    serde_wasm_bindgen::from_value(v).map_err(|e| {
        // the core's own checks name their parameter (`dip: …`); serde's say what, not where
        let text = e.to_string();
        let text = text.trim_start_matches("Error: ");
        let serde_own = ["invalid ", "unknown ", "missing ", "duplicate ", "data did not "].iter().any(|p| text.starts_with(p));
        JsError::new(&if serde_own { format!("{what}: {text}") } else { text.to_string() })
    })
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
    crate::base::dip::parse_dip(text).map_err(err)
}

/// A dip from the page, read once where it enters: degrees (a number, checked) or a text
/// as [`parse_dip`]; the exports that follow take the number the first one returned.
pub(crate) fn dip_of(v: &JsValue) -> Result<f64, JsError> {
    if let Some(x) = v.as_f64() {
        crate::base::validate::dip(x).map_err(err)?;
        return Ok(x);
    }
    match v.as_string() {
        Some(t) => crate::base::dip::parse_dip(&t).map_err(err),
        None => Err(JsError::new("dip: must be a number of degrees or a text such as 73 or 61°50'")),
    }
}

/// Dip and field at a place and date (`YYYY-MM-DD`) from the World Magnetic Model.
#[wasm_bindgen(js_name = fieldAt)]
pub fn field_at(lat_deg: f64, lon_deg: f64, height_m: f64, date: &str) -> Result<JsValue, JsError> {
    to_js(&crate::base::dip::field_at(lat_deg, lon_deg, height_m, date).map_err(err)?)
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
        return Err(crate::Error::file_too_large(Some(bytes), crate::intake::limits::MAX_BYTES).into());
    }
    Ok(())
}
