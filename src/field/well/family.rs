//! The module's error model for a survey as it was corrected (docs/MODEL.md §9.2): the
//! OWSG model of the family, reference model × correction (MWD+IFR1+AX, MWD+IFR2+SAG+MS,
//! …), with its reference terms from the one reference-model table
//! ([`crate::field::correct::reference_model`], which also gives the correction its σ)
//! and this module's sensor terms put in:
//!
//! - `none`: ABXY-TI1S … MSZ take the module's √(se² + drift²) ([`ErrorModel::from_calibration`]);
//! - `axial`: the family's own axial-corrected sensor terms (ABIXY-TI1S, ABIZ, ASIXY-*,
//!   ASIZ, MBIXY-*, MSIXY-*) take the values of their uncorrected counterparts;
//! - `msa`: as `none`, then each magnetometer term the run's MSA resolved takes
//!   √(posterior² + drift²) from the MSA report ([`MsaTerms`]): MBXY-TI1S/TI2S from b_x,
//!   b_y (both resolved; the larger σ), MBZ from b_z, MSXY-TI1S/2S/3S from s_x, s_y, MSZ
//!   from s_z; over several runs the largest posterior, resolved only where every run
//!   resolved it.

use super::library;
use super::model::{ErrorModel, Measured};
use crate::base::error::Parameter;
use crate::field::calfile::{Calibration, UnitOptions};
use crate::field::correct::reference_model::ReferenceModel;
use crate::field::correct::Method;
use crate::{Error, Result};
use serde_json::Value;

/// The OWSG model of a reference model and a correction (`None`: uncorrected), or why
/// OWSG set A has none. IFR2 models exist only with the sag correction (`+SAG`).
pub fn owsg_name(reference: ReferenceModel, correction: Option<Method>) -> Result<&'static str> {
    use Method::{Axial, Msa};
    use ReferenceModel::*;
    let name = match (reference, correction) {
        (Srgm, None) => Some("MWD+SRGM"),
        (Srgm, Some(Axial)) => Some("MWD+SRGM+AX"),
        (Hdgm, None) => Some("MWD+HRGM"),
        (Ifr1, None) => Some("MWD+IFR1"),
        (Ifr1, Some(Axial)) => Some("MWD+IFR1+AX"),
        (Ifr1, Some(Msa)) => Some("MWD+IFR1+MS"),
        (Ifr2, None) => Some("MWD+IFR2+SAG"),
        (Ifr2, Some(Axial)) => Some("MWD+IFR2+AX+SAG"),
        (Ifr2, Some(Msa)) => Some("MWD+IFR2+SAG+MS"),
        (Srgm | Hdgm, Some(_)) => None,
    };
    name.ok_or_else(|| {
        let c = correction.map_or("none", Method::word);
        let has = match reference {
            Hdgm => "only MWD+HRGM, uncorrected",
            _ => "MWD+SRGM and MWD+SRGM+AX; MSA models exist for ifr1 and ifr2",
        };
        Error::input(Parameter::Correction, format!("OWSG set A has no model of {reference} with the {c} correction (it has {has})"))
    })
}

/// The generic OWSG model of the family, its reference terms set from the table; a
/// reference term of the model that the table lacks is an error (the table would disagree).
pub fn generic(reference: ReferenceModel, correction: Option<Method>) -> Result<ErrorModel> {
    let name = owsg_name(reference, correction)?;
    let mut m = library::owsg(name).ok_or_else(|| Error::input(Parameter::Model, format!("{name} is not embedded")))??;
    let e = reference.entry();
    for t in &mut m.terms {
        let is_reference = ["DEC", "DBH", "MFI", "MDI"].iter().any(|p| t.code.starts_with(p));
        if !is_reference {
            continue;
        }
        let Some((_, v)) = e.declination.iter().chain(e.field_dip).find(|(c, _)| *c == t.code) else {
            return Err(Error::input(
                Parameter::ErrorModelTerm(t.code.clone()),
                format!("{name}'s reference term is not in the {reference} row of the reference-model table"),
            ));
        };
        t.magnitude = *v;
    }
    m.hor_ew_exclusion_deg = library::hor_ew_exclusion_deg(name);
    if reference == ReferenceModel::Ifr2 {
        m.notes.push("OWSG set A has IFR2 models only with the sag correction (+SAG: SAGE 0.08°)".into());
    }
    Ok(m)
}

/// The uncorrected counterpart of an axial-corrected sensor term (`ABIXY-TI1S` → `ABXY-TI1S`).
fn uncorrected_code(code: &str) -> Option<String> {
    let (pre, rest) = code.split_at_checked(2)?;
    let rest = rest.strip_prefix('I')?;
    matches!(pre, "AB" | "AS" | "MB" | "MS").then(|| format!("{pre}{rest}"))
}

/// The magnetometer terms of an MSA report (`apply --correct msa --format json`): per
/// term `b_x b_y b_z s_x s_y s_z` its posterior σ (nT, fractions) and whether it was
/// resolved; and the reference model the run's σ came from, if the report names one.
#[derive(Debug, Clone, PartialEq)]
pub struct MsaTerms {
    /// (posterior σ, resolved) of b_x, b_y, b_z, s_x, s_y, s_z.
    pub terms: [(f64, bool); 6],
    pub runs: usize,
    pub reference_model: Option<ReferenceModel>,
}

const NAMES: [&str; 6] = ["b_x", "b_y", "b_z", "s_x", "s_y", "s_z"];

impl MsaTerms {
    /// Reads an MSA report; anything else (not apply's JSON, another correction, a field
    /// unit other than nT, a term without its σ) is refused naming the field.
    pub fn from_report(text: &str) -> Result<MsaTerms> {
        let bad = |field: &str, m: String| Error::input(Parameter::MsaReport, format!("{field}: {m}"));
        let v: Value = serde_json::from_str(text).map_err(|e| bad("the file", format!("not JSON: {e}")))?;
        if v.get("rows").is_none() || v.get("qc").is_none() {
            return Err(bad("the file", "not an apply report (drillcal apply --correct msa --format json)".into()));
        }
        let c = v.get("correction").ok_or_else(|| bad("correction", "none: the survey was applied without --correct msa".into()))?;
        match c.get("mode").and_then(Value::as_str) {
            Some("msa") => {}
            m => return Err(bad("correction.mode", format!("{}, not msa", m.map_or("missing".into(), |m| format!("{m:?}"))))),
        }
        let units = v.pointer("/qc/reference/field_units").and_then(Value::as_str).unwrap_or("");
        if units != "nT" {
            return Err(bad(
                "qc.reference.field_units",
                format!("{units:?}: the magnetometer terms need nT (give apply the magnetometer's unit)"),
            ));
        }
        let runs = c.get("runs").and_then(Value::as_array).filter(|r| !r.is_empty());
        let runs = runs.ok_or_else(|| bad("correction.runs", "no runs".into()))?;
        let mut terms = [(0.0_f64, true); 6];
        for (r, run) in runs.iter().enumerate() {
            let list = run.get("terms").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
            for (k, name) in NAMES.iter().enumerate() {
                let field = format!("correction.runs[{r}].terms {name}");
                let t = list.iter().find(|t| t.get("name").and_then(Value::as_str) == Some(name));
                let t = t.ok_or_else(|| bad(&field, "missing".into()))?;
                let std = t.get("std").and_then(Value::as_f64).filter(|s| s.is_finite() && *s >= 0.0);
                let std = std.ok_or_else(|| bad(&field, "no \"std\" ≥ 0".into()))?;
                let resolved = t.get("resolved").and_then(Value::as_bool).ok_or_else(|| bad(&field, "no \"resolved\"".into()))?;
                terms[k] = (terms[k].0.max(std), terms[k].1 && resolved);
            }
        }
        let reference_model = match v.get("reference_model").and_then(Value::as_str) {
            Some(w) => Some(w.parse().map_err(|_| bad("reference_model", format!("{w:?} is not srgm, hdgm, ifr1 or ifr2")))?),
            None => None,
        };
        Ok(MsaTerms { terms, runs: runs.len(), reference_model })
    }

    /// The (posterior σ) of an ISCWSA magnetometer term, if the run resolved it.
    fn posterior(&self, code: &str) -> Option<f64> {
        let pick = |ks: &[usize]| ks.iter().all(|&k| self.terms[k].1).then(|| ks.iter().map(|&k| self.terms[k].0).fold(0.0, f64::max));
        match code {
            "MBXY-TI1S" | "MBXY-TI2S" => pick(&[0, 1]),
            "MBZ" => pick(&[2]),
            "MSXY-TI1S" | "MSXY-TI2S" | "MSXY-TI3S" => pick(&[3, 4]),
            "MSZ" => pick(&[5]),
            _ => None,
        }
    }
}

/// The module's model for the survey as corrected and the generic model of the same
/// family (see the module docs). `msa` is required for the `msa` correction and refused
/// otherwise; a report naming another reference model than `reference` is refused.
pub fn module_model(
    cal: &Calibration,
    previous: Option<&Calibration>,
    units: &UnitOptions,
    reference: ReferenceModel,
    correction: Option<Method>,
    msa: Option<&MsaTerms>,
) -> Result<(ErrorModel, ErrorModel)> {
    let generic = generic(reference, correction)?;
    match (correction, msa) {
        (Some(Method::Msa), None) => {
            return Err(Error::input(
                Parameter::MsaReport,
                "the msa correction needs the run's MSA report (apply --correct msa --format json)",
            ))
        }
        (c, Some(_)) if c != Some(Method::Msa) => {
            return Err(Error::input(Parameter::MsaReport, "an MSA report is for --correction msa only"))
        }
        (_, Some(r)) if r.reference_model.is_some_and(|m| m != reference) => {
            let m = r.reference_model.map_or("", ReferenceModel::word);
            return Err(Error::input(
                Parameter::ReferenceModel,
                format!("the MSA report's correction ran against {m}, not {reference}: the model and the correction would disagree"),
            ));
        }
        _ => {}
    }
    let own = ErrorModel::from_calibration(cal, previous, units)?;
    let mut m = generic.clone();
    let serial = own.short_name.strip_prefix("drillcal MWD ").unwrap_or(&own.short_name).to_string();
    m.short_name = format!("drillcal {} {serial}", generic.short_name);
    m.long_name = format!("OWSG {} with this module's sensor terms", generic.short_name);
    m.measured = vec![None; m.terms.len()];
    m.bench_only = own.bench_only;
    // the module's model is made from the calibration, not the generic model's workbook
    m.revision_date = own.revision_date.clone();
    m.origin = None;
    m.notes = own.notes.clone();
    m.notes.extend(generic.notes.iter().cloned());
    m.hor_ew_exclusion_deg = library::hor_ew_exclusion_deg(&generic.short_name);
    for (k, t) in m.terms.iter_mut().enumerate() {
        let code = if correction == Some(Method::Axial) { uncorrected_code(&t.code).unwrap_or(t.code.clone()) } else { t.code.clone() };
        let Some(mine) = own.terms.iter().zip(&own.measured).find(|(o, _)| o.code == code).and_then(|(_, s)| s.clone()) else {
            continue;
        };
        let generic_value = t.magnitude;
        let (se, msa_used) = match msa.and_then(|r| r.posterior(&t.code)) {
            Some(p) => (p, true),
            None => (mine.se, false),
        };
        t.magnitude = se.hypot(mine.drift);
        m.measured[k] = Some(Measured { se, drift: mine.drift, rev5: generic_value, msa: msa_used });
    }
    if let Some(r) = msa {
        let used: Vec<&str> =
            m.terms.iter().zip(&m.measured).filter(|(_, s)| s.as_ref().is_some_and(|s| s.msa)).map(|(t, _)| t.code.as_str()).collect();
        m.notes.push(match used.is_empty() {
            true => format!("the MSA run(s) ({}) resolved no magnetometer term: the calibration's values stand", r.runs),
            false => format!("from the MSA report ({} run(s)), posterior σ: {}", r.runs, used.join(", ")),
        });
    }
    Ok((m, generic))
}
