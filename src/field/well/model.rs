//! An error model: the Rev5 term set, or the module's own — its 14 sensor terms replaced
//! by what its calibration measured — written as ISCWSA's model JSON
//! ([`super::iscwsa_json::write`]) and as IPM text ([`super::ipm`]); drillcal's earlier layout
//! (`"schema": "drillcal.errormodel/1"`) is still read ([`ErrorModel::from_json`]).
//!
//! A sensor term of this module is √(se² + drift²): se the calibration's standard error
//! as the certificate takes it for its ISCWSA ratios (a bias as its effect on the
//! corrected reading in m/s² or nT, a scale as σ(m_ii)/m_ii; an x/y term the larger of
//! the two axes), drift the change since a previous calibration of the module (a bias
//! change Δb as A·Δb in the same units, a scale change as Δm_ii/m_ii). Without a previous
//! calibration drift is 0 and the model says "bench only: no drift allowance".

use super::terms::{self, Term};
use crate::base::error::Parameter;
use crate::base::params::Sensor;
use crate::field::calfile::{lab_units, Calibration, UnitOptions};
use crate::field::compare::compare;
use crate::{Error, Result};
use nalgebra::Vector3;
use serde::Serialize;
use serde_json::Value;

/// The `schema` of drillcal's error-model JSON.
pub const SCHEMA: &str = "drillcal.errormodel/1";
/// What a model without a previous calibration says.
pub const BENCH_ONLY: &str = "bench only: no drift allowance";

/// Where a sensor term's magnitude came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measured {
    /// The calibration's standard error, in the term's unit.
    pub se: f64,
    /// The change since the previous calibration (0 without one).
    pub drift: f64,
    /// The generic magnitude it replaces (Rev5's, or the OWSG model's the module's model
    /// is built on).
    pub rev5: f64,
    /// Whether `se` is the posterior σ of a survey's MSA run rather than the calibration's.
    pub msa: bool,
}

/// An error model.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorModel {
    pub short_name: String,
    pub long_name: String,
    pub terms: Vec<Term>,
    /// Per term: `Some` where the calibration set it.
    pub measured: Vec<Option<Measured>>,
    pub bench_only: bool,
    pub notes: Vec<String>,
    /// The model does not apply within this angle (degrees) of horizontal magnetic east /
    /// west (the axial-corrected models' `applicability.hor_ew_exclusion`; 0: none).
    pub hor_ew_exclusion_deg: f64,
    /// The model's `revision_date` (`YYYY-MM-DD`): the calibration's meta `date`, or the
    /// date of the model file read; None: none known (docs/FORMATS.md "Error model").
    pub revision_date: Option<String>,
    /// ISCWSA's `origin` of the model: the file it was made from and its SHA-256
    /// (`{file, sha256}`, set by whoever read the calibration file), or the workbook sheet
    /// of a model file read; None: none known.
    pub origin: Option<Value>,
}

impl ErrorModel {
    /// ISCWSA MWD Rev5 at the Rev 5.11 magnitudes.
    pub fn rev5() -> ErrorModel {
        let terms = terms::rev5();
        ErrorModel {
            short_name: "ISCWSA MWD Rev5".into(),
            long_name: "ISCWSA MWD Revision 5 (Rev 5.11 magnitudes)".into(),
            measured: vec![None; terms.len()],
            terms,
            bench_only: false,
            notes: vec![],
            hor_ew_exclusion_deg: 0.0,
            revision_date: None,
            origin: None,
        }
    }

    /// The model of the module a calibration describes (see the module docs).
    pub fn from_calibration(cal: &Calibration, previous: Option<&Calibration>, o: &UnitOptions) -> Result<ErrorModel> {
        let mut m = ErrorModel::rev5();
        m.revision_date = cal.meta.get("date").and_then(|d| super::canonical::iso_date(d));
        m.short_name = match cal.meta.get("serial").or(cal.meta.get("module")) {
            Some(s) => format!("drillcal MWD {s}"),
            None => "drillcal MWD module".into(),
        };
        m.long_name = "ISCWSA MWD Rev5 with this module's sensor terms from its calibration".into();
        let units = lab_units(cal, o)?.units;
        let cmp = previous.map(|p| compare(p, cal)).transpose()?;
        m.bench_only = cmp.is_none();
        if m.bench_only {
            m.notes.push(BENCH_ONLY.into());
        }
        for sensor in Sensor::BOTH {
            let Some((t, unit)) = cal.triads().zip(&units).find(|(t, _)| t.sensor == sensor) else {
                m.notes.push(format!("no {sensor} in the calibration: its terms stay at Rev5"));
                continue;
            };
            let what = |k: &str| {
                Error::input(Parameter::Errormodel, format!("the {sensor} has no standard error for {k}: its ISCWSA terms cannot be set"))
            };
            let si = unit.si.ok_or_else(|| {
                Error::input(Parameter::Errormodel, format!("the {sensor}'s field unit is unknown ({}): give its unit", unit.name))
            })?;
            let terms = t.sensor_terms(unit);
            let bias: Vec<f64> = (0..3).map(|i| terms.bias_std[i].ok_or_else(|| what(["b_x", "b_y", "b_z"][i]))).collect::<Result<_>>()?;
            let scale: Vec<f64> =
                (0..3).map(|i| terms.scale_std[i].ok_or_else(|| what(["m_xx", "m_yy", "m_zz"][i]))).collect::<Result<_>>()?;
            let (mut bias_drift, mut scale_drift) = ([0.0; 3], [0.0; 3]);
            if let Some(c) = &cmp {
                let diff = |name: &str| c.parameters.iter().find(|p| p.sensor == sensor && p.name == name).map_or(0.0, |p| p.diff);
                let db = t.cal.a_matrix() * Vector3::new(diff("b_x"), diff("b_y"), diff("b_z"));
                bias_drift = [0, 1, 2].map(|i| db[i].abs() * si);
                scale_drift = [("m_xx", 0), ("m_yy", 3), ("m_zz", 5)].map(|(n, k)| (diff(n) / t.cal.m[k]).abs());
            }
            let xy = |v: &[f64], d: &[f64; 3]| (v[0].max(v[1]), d[0].max(d[1]));
            let pre = if sensor == Sensor::Accelerometer { 'A' } else { 'M' };
            let sets = [
                (format!("{pre}BXY-TI1S"), xy(&bias, &bias_drift)),
                (format!("{pre}BXY-TI2S"), xy(&bias, &bias_drift)),
                (format!("{pre}BZ"), (bias[2], bias_drift[2])),
                (format!("{pre}SXY-TI1S"), xy(&scale, &scale_drift)),
                (format!("{pre}SXY-TI2S"), xy(&scale, &scale_drift)),
                (format!("{pre}SXY-TI3S"), xy(&scale, &scale_drift)),
                (format!("{pre}SZ"), (scale[2], scale_drift[2])),
            ];
            for (code, (se, drift)) in sets {
                if let Some(k) = m.terms.iter().position(|t| t.code == code) {
                    let rev5 = m.terms[k].magnitude;
                    m.terms[k].magnitude = se.hypot(drift);
                    m.measured[k] = Some(Measured { se, drift, rev5, msa: false });
                }
            }
        }
        Ok(m)
    }

    /// Reads drillcal's error-model JSON; another schema, an unknown weighting function or
    /// a magnitude in the wrong unit is an error naming the term.
    pub fn from_json(text: &str) -> Result<ErrorModel> {
        let bad = |m: String| Error::input(Parameter::Model, m);
        let v: Value = serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {e}")))?;
        match v.get("schema").and_then(Value::as_str) {
            Some(SCHEMA) => {}
            Some(s) => return Err(bad(format!("schema {s:?} is not an error model: expected {SCHEMA:?}, an error model drillcal wrote"))),
            None => return Err(bad(format!("no \"schema\": expected {SCHEMA:?}, an error model drillcal wrote"))),
        }
        let meta = &v["metadata"];
        let text_of = |t: &Value, k: &str| t.get(k).and_then(Value::as_str).unwrap_or("").to_string();
        let list = v.get("terms").and_then(Value::as_array).ok_or_else(|| bad("no \"terms\" list".into()))?;
        let mut terms = Vec::with_capacity(list.len());
        for (k, t) in list.iter().enumerate() {
            let name = text_of(t, "name");
            let value =
                t.get("value").and_then(Value::as_f64).ok_or_else(|| bad(format!("term {} ({name}): no numeric \"value\"", k + 1)))?;
            terms.push(Term::new(
                &name,
                &text_of(t, "weighting_function"),
                value,
                &text_of(t, "units"),
                &text_of(t, "propagation_mode"),
                &text_of(t, "description"),
            )?);
        }
        let bench_only = meta.get("bench_only").and_then(Value::as_bool).unwrap_or(false);
        let notes =
            meta.get("notes").and_then(Value::as_array).map_or(vec![], |n| n.iter().filter_map(|x| x.as_str().map(String::from)).collect());
        ErrorModel::of_terms(meta, terms, bench_only, notes)
    }

    /// A model of `terms` named by `meta`'s `short_name` and `long_name` (a model file's
    /// metadata), none of its terms measured; refused when it has no terms.
    pub(crate) fn of_terms(meta: &Value, terms: Vec<Term>, bench_only: bool, notes: Vec<String>) -> Result<ErrorModel> {
        if terms.is_empty() {
            return Err(Error::input(Parameter::Model, "the model has no terms"));
        }
        let text_of = |k: &str| meta.get(k).and_then(Value::as_str).unwrap_or("").to_string();
        Ok(ErrorModel {
            short_name: text_of("short_name"),
            long_name: text_of("long_name"),
            measured: vec![None; terms.len()],
            terms,
            bench_only,
            notes,
            hor_ew_exclusion_deg: 0.0,
            revision_date: None,
            origin: None,
        })
    }

    /// The model as IPM text in the industry layout ([`super::ipm`], docs/FORMATS.md "IPM").
    pub fn to_ipm(&self) -> Result<String> {
        super::ipm::write(&self.short_name, &self.long_name, &self.notes, &self.terms)
    }

    /// A model from IPM text ([`super::ipm::read`]); a note [`BENCH_ONLY`] makes it bench only.
    pub fn from_ipm(text: &str) -> Result<ErrorModel> {
        let m = super::ipm::read(text)?;
        Ok(ErrorModel {
            short_name: m.short_name,
            long_name: m.long_name,
            measured: vec![None; m.terms.len()],
            terms: m.terms,
            bench_only: m.notes.iter().any(|n| n == BENCH_ONLY),
            notes: m.notes,
            hor_ew_exclusion_deg: 0.0,
            revision_date: None,
            origin: None,
        })
    }
}
