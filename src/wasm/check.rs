//! After the calibration: apply it to a survey, compare two calibrations, the numbers of
//! a certificate, the coefficient CSV, and the Check view's example. Calibrations cross
//! as the JS object of a calibration report (or a loaded calibration file).

use super::{err, from_js, to_js, Failure};
use crate::base::error::Parameter;
use crate::field::well::witsml;
use crate::field::{apply, calfile, certificate, compare};
use wasm_bindgen::prelude::*;

/// A calibration object from the page → the core's calibration file; `what` is the
/// page's name for it.
pub(super) fn calibration(v: &JsValue, what: Parameter) -> Result<calfile::Calibration, Failure> {
    let text = match v.as_string() {
        Some(t) => t,
        None => js_sys::JSON::stringify(v).map_err(|_| Failure::input(what.clone(), "not a calibration"))?.into(),
    };
    // the core names the file "calibration": the page's name for it replaces that, once
    calfile::load(&text).map_err(|e| match e {
        crate::Error::Input { reason, .. } => Failure::input(what, reason),
        other => Failure::input(what, other.to_string()),
    })
}

/// Applies a calibration to a survey or acceptance run (CSV text); options as
/// `drillcal apply` (`{reference_field, reference_dip_deg, place, limits, …}`, and for a
/// survey correction `correct` (`axial` | `msa`), `reference_sigma`, `weak_azimuth_deg`,
/// `msa_drift`); with `csv: true` the result carries `csv`, the applied (and corrected)
/// survey as `drillcal apply --format csv` writes it; with `witsml: true`, `witsml`, its
/// WITSML trajectory (where the shots have md). The text may be a WITSML trajectory.
/// Where the rows have md the result carries `survey`, the core's stations for the Well
/// tab ([`crate::field::well::applied::from_report`]), else `survey_error`, why not.
#[wasm_bindgen(js_name = applyCsv)]
pub fn apply_csv(cal: JsValue, csv: &str, options: JsValue) -> Result<JsValue, Failure> {
    #[derive(serde::Deserialize, Default)]
    #[serde(default)]
    struct Extra {
        csv: bool,
        witsml: bool,
    }
    let extra: Extra = from_js(options.clone(), Parameter::Options)?;
    let o: apply::ApplyOptions = from_js(options, Parameter::Options)?;
    let r = witsml::apply_text(&calibration(&cal, Parameter::Calibration)?, csv, &o).map_err(err)?;
    let out = to_js(&r)?;
    let set = |key: &str, v: &JsValue| {
        js_sys::Reflect::set(&out, &key.into(), v).map(|_| ()).map_err(|_| Failure::Internal(format!("internal: cannot set {key}")))
    };
    match crate::field::well::applied::from_report(&r) {
        Ok(s) => set("survey", &to_js(&s)?)?,
        Err(e) => set("survey_error", &e.to_string().into())?,
    }
    if extra.csv {
        set("csv", &r.csv().into())?;
    }
    // a WITSML trajectory only where the shots have md; else none (the page leaves its button off)
    if extra.witsml {
        if let Ok(t) = witsml::from_apply(&r, witsml::report_declination(&r)) {
            set("witsml", &witsml::write(&t).into())?;
        }
    }
    Ok(out)
}

/// Every parameter's change from `old` to `new` in its own uncertainty.
#[wasm_bindgen(js_name = compareCalibrations)]
pub fn compare_calibrations(old: JsValue, new: JsValue) -> Result<JsValue, Failure> {
    to_js(&compare::compare(&calibration(&old, Parameter::PreviousCalibration)?, &calibration(&new, Parameter::Calibration)?).map_err(err)?)
}

/// What the certificate shows; with a survey (CSV text and apply options) its QC too.
#[wasm_bindgen(js_name = certificate)]
pub fn certificate_js(cal: JsValue, survey_csv: Option<String>, apply_options: JsValue, options: JsValue) -> Result<JsValue, Failure> {
    let c = calibration(&cal, Parameter::Calibration)?;
    let ao: apply::ApplyOptions = from_js(apply_options, Parameter::ApplyOptions)?;
    let applied = survey_csv.map(|t| apply::apply_csv(&c, &t, &ao)).transpose().map_err(err)?;
    let o: crate::field::calfile::UnitOptions = from_js(options, Parameter::Options)?;
    to_js(&certificate::certificate(&c, applied.as_ref(), &o).map_err(err)?)
}

/// The coefficients as CSV (one row per sensor and parameter).
#[wasm_bindgen(js_name = coefficientsCsv)]
pub fn coefficients_csv(cal: JsValue) -> Result<String, Failure> {
    Ok(calfile::coefficients_csv(&calibration(&cal, Parameter::Calibration)?))
}

/// The Check view's example: `{calibration, previous, survey_csv, interference_shots}`.
#[wasm_bindgen(js_name = checkExample)]
pub fn check_example(seed: f64) -> Result<JsValue, Failure> {
    if !(seed.is_finite() && seed >= 0.0 && seed.fract() == 0.0 && seed < 9.0e15) {
        return Err(Failure::input(Parameter::Seed, format!("must be a non-negative integer, got {seed}")));
    }
    to_js(&crate::simulate::examples::check_example(seed as u64).map_err(err)?)
}

/// Where a job's temperatures (°C, lowest and highest) leave a calibration's temperature
/// range: one sentence per triad whose model does not cover them (none: covered).
#[wasm_bindgen(js_name = temperatureCoverage)]
pub fn temperature_coverage(cal: JsValue, low_c: f64, high_c: f64) -> Result<JsValue, Failure> {
    let c = calibration(&cal, Parameter::Calibration)?;
    to_js(&c.temperature_coverage(low_c, high_c).map_err(err)?)
}
