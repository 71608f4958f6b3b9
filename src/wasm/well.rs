//! The well: position uncertainty of a survey (CSV text or a WITSML trajectory) under the Rev5 model or a
//! module's own, and that model from a calibration as JSON and IPM text.

use super::{err, from_js, to_js, Failure};
use crate::base::error::Parameter;
use crate::field::calfile::UnitOptions;
use crate::field::correct::reference_model::ReferenceModel;
use crate::field::correct::Method;
use crate::field::well::applied::{self, AppliedSurvey};
use crate::field::well::family::{self, MsaTerms};
use crate::field::well::library;
use crate::field::well::model::ErrorModel;
use crate::field::well::survey::{HeaderOptions, Survey};
use crate::field::well::witsml;
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

/// Options of [`uncertainty_csv`]: header values beside the file, the ellipse's k.
#[derive(Deserialize, Default)]
#[serde(default)]
struct Options {
    header: HeaderOptions,
    sigma: Option<f64>,
}

/// A model from the page: `undefined` or `"rev5"` is Rev5; an OWSG short name
/// (`"MWD+IFR1+AX"`) that model; IPM text (its `#`-header); else a model JSON (object or
/// text), ISCWSA's or drillcal's.
fn model(v: &JsValue) -> Result<ErrorModel, Failure> {
    if v.is_undefined() || v.is_null() {
        return Ok(ErrorModel::rev5());
    }
    let text = match v.as_string() {
        Some(t) => t,
        None => js_sys::JSON::stringify(v).map_err(|_| Failure::input(Parameter::Model, "not an error model"))?.into(),
    };
    if text.trim_start().starts_with('#') { ErrorModel::from_ipm(&text) } else { library::model(&text) }.map_err(err)
}

/// The short names of the OWSG models the core has (`MWD+SRGM`, `MWD+IFR1+AX`, …), for the
/// Well tab's choice of the generic model.
#[wasm_bindgen(js_name = owsgModels)]
pub fn owsg_models() -> Vec<String> {
    library::owsg_names()
}

/// A survey from the page: text (a survey CSV, apply's CSV or JSON) or the stations the
/// Check view handed over (an [`AppliedSurvey`]), with the header values beside it; and
/// the notes apply's output gives.
fn survey(v: &JsValue, header: &HeaderOptions) -> Result<(Survey, Vec<String>), Failure> {
    match v.as_string() {
        Some(text) => applied::read(&text, header).map_err(err),
        None => {
            let a: AppliedSurvey = from_js(v.clone(), Parameter::Survey)?;
            Ok((a.survey(header).map_err(err)?, a.notes))
        }
    }
}

/// Positions and the position uncertainty at every station of a survey (CSV text);
/// `model` as [`model`], options `{header: {total_field_nt, dip_deg, declination_deg,
/// place, …}, sigma}`.
#[wasm_bindgen(js_name = uncertaintyCsv)]
pub fn uncertainty_csv(csv: &str, model_js: JsValue, options: JsValue) -> Result<JsValue, Failure> {
    let o: Options = from_js(options, Parameter::Options)?;
    let m = model(&model_js)?;
    let (s, _) = applied::read(csv, &o.header).map_err(err)?;
    to_js(&crate::field::well::uncertainty(&s, &m.terms, &m.short_name, o.sigma.unwrap_or(2.0)).map_err(err)?)
}

/// `{json, ipm}` of a module's error model from its calibration (and a previous one).
#[wasm_bindgen(js_name = errorModel)]
pub fn error_model(cal: JsValue, previous: JsValue, options: JsValue) -> Result<JsValue, Failure> {
    #[derive(Serialize)]
    struct Out {
        json: serde_json::Value,
        ipm: String,
    }
    let c = super::check::calibration(&cal, Parameter::Calibration)?;
    let p = if previous.is_undefined() || previous.is_null() {
        None
    } else {
        Some(super::check::calibration(&previous, Parameter::PreviousCalibration)?)
    };
    let o: UnitOptions = from_js(options, Parameter::Options)?;
    let m = ErrorModel::from_calibration(&c, p.as_ref(), &o).map_err(err)?;
    to_js(&Out { json: library::model_json(&m), ipm: m.to_ipm().map_err(err)? })
}

/// `{json, ipm}` of the ISCWSA MWD Rev5 model.
#[wasm_bindgen(js_name = rev5Model)]
pub fn rev5_model() -> Result<JsValue, Failure> {
    #[derive(Serialize)]
    struct Out {
        json: serde_json::Value,
        ipm: String,
    }
    let m = ErrorModel::rev5();
    to_js(&Out { json: library::model_json(&m), ipm: m.to_ipm().map_err(err)? })
}

/// ISCWSA example well #1 as a survey CSV (header lines and stations): the panel's example.
#[wasm_bindgen(js_name = exampleWell)]
pub fn example_well() -> String {
    crate::field::well::plan::example_well_csv()
}

/// The Well panel's call: a survey (as [`survey`]: text or the Check view's stations) under
/// the generic model (Rev5, an OWSG model, or with `reference` the OWSG model of the family
/// reference × `correction`) and, with a calibration (and a previous one for the drift),
/// under the module's own (with `reference`: that family's with its sensor terms, an MSA
/// report's posterior for `msa`) — both uncertainties, their tables as CSV, plan views,
/// the comparison at TD, the named ratio and the models as `{json, ipm}` and WITSML.
/// Options as [`uncertainty_csv`]'s plus `ellipses` (about how many in the plan view),
/// `units` (the calibration's unit options, as [`error_model`]'s), `generic`,
/// `reference`, `correction`, `msa_report`.
#[wasm_bindgen(js_name = wellSideBySide)]
pub fn well_side_by_side(survey_in: JsValue, cal: JsValue, previous: JsValue, options: JsValue) -> Result<JsValue, Failure> {
    #[derive(Deserialize, Default)]
    #[serde(default)]
    struct PanelOptions {
        header: HeaderOptions,
        sigma: Option<f64>,
        ellipses: Option<usize>,
        units: UnitOptions,
        /// The generic model: `rev5` (the default) or an OWSG short name; ignored with `reference`.
        generic: Option<String>,
        /// The reference model (`srgm`, `hdgm`, `ifr1`, `ifr2`): the generic model is the
        /// OWSG model of the family and the module's is that model with its sensor terms.
        reference: Option<ReferenceModel>,
        /// The survey's correction: `none` (the default), `axial`, `msa`.
        correction: Option<String>,
        /// For `msa`: the Check view's apply report (its MSA run).
        msa_report: Option<serde_json::Value>,
        /// The calibration file's name, where `cal` is a file's text: the module model's
        /// `origin` (its name and the SHA-256 of that text), as `drillcal errormodel` writes it.
        calibration_file: Option<String>,
    }
    #[derive(Serialize)]
    struct Model {
        json: serde_json::Value,
        ipm: Option<String>,
        ipm_error: Option<String>,
        notes: Vec<String>,
        bench_only: bool,
    }
    #[derive(Serialize)]
    struct Out {
        #[serde(flatten)]
        both: crate::field::well::plan::SideBySide,
        generic_model: Model,
        module_model: Option<Model>,
        /// What apply's output says of its stations (rows that failed QC …).
        survey_notes: Vec<String>,
        /// Each uncertainty as a WITSML 1.4.1.1 trajectory (`uncertainty --format witsml`).
        generic_witsml: String,
        module_witsml: Option<String>,
    }
    let o: PanelOptions = from_js(options, Parameter::Options)?;
    let (s, survey_notes) = survey(&survey_in, &o.header)?;
    let correction = match o.correction.as_deref() {
        None | Some("none") => None,
        Some(c) => Some(c.parse::<Method>().map_err(err)?),
    };
    // the MSA report matters only to a family's model (with a reference model)
    let msa = match (&o.msa_report, correction, o.reference) {
        (Some(r), Some(Method::Msa), Some(_)) => Some(MsaTerms::from_report(&r.to_string()).map_err(err)?),
        _ => None,
    };
    let calibrations = if cal.is_undefined() || cal.is_null() {
        None
    } else {
        let c = super::check::calibration(&cal, Parameter::Calibration)?;
        let p = if previous.is_undefined() || previous.is_null() {
            None
        } else {
            Some(super::check::calibration(&previous, Parameter::PreviousCalibration)?)
        };
        Some((c, p))
    };
    let (generic, mut module) = match o.reference {
        Some(reference) => match &calibrations {
            Some((c, p)) => {
                let (m, g) = family::module_model(c, p.as_ref(), &o.units, reference, correction, msa.as_ref()).map_err(err)?;
                (g, Some(m))
            }
            None => (family::generic(reference, correction).map_err(err)?, None),
        },
        None => {
            let module = match &calibrations {
                Some((c, p)) => Some(ErrorModel::from_calibration(c, p.as_ref(), &o.units).map_err(err)?),
                None => None,
            };
            let generic = match o.generic.as_deref() {
                None | Some("rev5") => ErrorModel::rev5(),
                Some(name) => library::owsg(name)
                    .ok_or_else(|| Failure::input(Parameter::Model, format!("{name:?} is not rev5 or an OWSG model the core has")))?
                    .map_err(err)?,
            };
            (generic, module)
        }
    };
    if let (Some(m), Some(name), Some(text)) = (module.as_mut(), &o.calibration_file, cal.as_string()) {
        m.origin = Some(crate::field::well::iscwsa_json::file_origin(name, text.as_bytes()));
    }
    let both = crate::field::well::plan::side_by_side_with(&s, &generic, module.as_ref(), o.sigma.unwrap_or(2.0), o.ellipses.unwrap_or(8))
        .map_err(err)?;
    // a model IPM cannot carry (a term without an IPM formula) has no IPM text: the reason instead
    let text = |m: &ErrorModel| {
        let (ipm, ipm_error) = match m.to_ipm() {
            Ok(t) => (Some(t), None),
            Err(e) => (None, Some(e.to_string())),
        };
        Model { json: library::model_json(m), ipm, ipm_error, notes: m.notes.clone(), bench_only: m.bench_only }
    };
    let trajectory = |u: &crate::field::well::Uncertainty| witsml::write(&witsml::from_uncertainty(u));
    to_js(&Out {
        generic_witsml: trajectory(&both.generic),
        module_witsml: both.module.as_ref().map(trajectory),
        both,
        generic_model: text(&generic),
        module_model: module.as_ref().map(text),
        survey_notes,
    })
}
