//! A calibration applied to later readings (an acceptance run on the table, survey shots
//! from the field): per row the corrected readings, inclination, magnetic azimuth, tool
//! faces, Gtotal, Btotal and dip, checked against a reference field with acceptance limits.
//!
//! Conventions: inclination `acos(g_z/|g|)`; azimuth the standard MWD formula from
//! corrected g and h ([`crate::base::geometry::azimuth`]); tool faces `atan2(v_y, −v_x)`,
//! reported in [0°, 360°); dip `asin(g·h/(|g||h|))`.
//!
//! Units: corrected g and Gtotal are in the accelerometer calibration's units; corrected
//! h, Btotal, the reference field and the Btotal limit are in nT whenever the
//! magnetometer's unit is known ([`crate::base::units`]), in its field units otherwise.

pub mod correct;
pub mod output;
pub mod predict;
pub mod qc;
mod rows;

use crate::base::error::{Error, Parameter, Result};
use crate::base::limits::{parse_limits, Check, Limits, LimitsGiven, DEFAULT_LIMITS};
use crate::base::params::Sensor;
use crate::base::samples::Samples;
use crate::base::stats::median;
use crate::base::units::{self, FieldUnit};
use crate::base::warning::{self, Warning};
use crate::field::calfile::{Calibration, TriadFile};
use crate::field::correct::Method;
pub use qc::{Declination, DeclinationSource, Place, Reference, Source};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Settings of `drillcal apply` (and the page's Check view).
#[derive(Debug, Clone, Default, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(default)]
pub struct ApplyOptions {
    /// Reference total field: a bare number in the check's unit (nT when the
    /// magnetometer's unit is known), or with a unit (`48500nT`, `48.5uT`).
    pub reference_field: Option<String>,
    pub reference_dip_deg: Option<f64>,
    /// Reference gravity in the accelerometer calibration's units (default: its field).
    pub reference_g: Option<f64>,
    /// Survey place and date for the World Magnetic Model's field and dip.
    pub place: Option<Place>,
    /// `g=0.003,b=300,dip=0.25` or any part of it, or the values per check
    /// ([`DEFAULT_LIMITS`] when `None`).
    pub limits: Option<LimitsGiven>,
    /// The magnetometer's unit (`nT`, `uT`, `48500nT` …; default: meta `h_units`, else inferred).
    pub h_units: Option<String>,
    /// The accelerometer's unit (`m/s2`, `g` …; default: meta `g_units`, else inferred).
    pub g_units: Option<String>,
    /// Reading noise σ of a shot per triad (raw units) for the predicted errors; default
    /// the calibration's noise estimate.
    pub shot_noise_g: Option<f64>,
    pub shot_noise_h: Option<f64>,
    /// Survey correction: `axial` or `msa` (docs/MODEL.md §8); `None`: none.
    pub correct: Option<Method>,
    /// The reference's uncertainty, `f=130,dip=0.20,f_random=60,dip_random=0.08` or part of it.
    pub reference_sigma: Option<crate::field::correct::sigma::SizesGiven>,
    /// The reference model whose field and dip σ the correction takes (docs/MODEL.md §8;
    /// `reference_sigma`'s keys override it); `None`: the default σ.
    pub reference_model: Option<crate::field::correct::reference_model::ReferenceModel>,
    /// A corrected azimuth with a larger 1σ (degrees) is weak (default 1°).
    pub weak_azimuth_deg: Option<f64>,
    /// MSA's drift allowance, `mbxy=70,mbz=70,msxy=0.0016,msz=0.0016,axial=1000` or part of it.
    pub msa_drift: Option<crate::field::correct::sigma::SizesGiven>,
    /// Declination (degrees, east positive) for the true azimuths; default: the file's
    /// `declination` line, else the World Magnetic Model at `place`.
    pub declination_deg: Option<f64>,
}

/// Above this many rows the predicted errors are skipped (they cost ~60 corrections a row).
pub const MAX_PREDICTED_ROWS: usize = 100_000;

/// One row: corrected readings, survey angles (degrees), totals, QC and, with table
/// angles, the errors against the table; `None` where not applicable.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable, rename = "AppliedRow"))]
pub struct Row {
    pub line: usize,
    pub temp_c: Option<f64>,
    /// Corrected gravity (accelerometer's units).
    pub g: Option<[f64; 3]>,
    /// Corrected field (the check's unit: nT when known).
    pub h: Option<[f64; 3]>,
    pub inclination_deg: Option<f64>,
    pub azimuth_deg: Option<f64>,
    pub toolface_gravity_deg: Option<f64>,
    pub toolface_magnetic_deg: Option<f64>,
    pub g_total: Option<f64>,
    pub b_total: Option<f64>,
    pub dip_deg: Option<f64>,
    /// `g_total − G`, `b_total − field`, `dip − δ` of the reference.
    pub g_total_diff: Option<f64>,
    pub b_total_diff: Option<f64>,
    pub dip_diff_deg: Option<f64>,
    pub g_ok: Option<bool>,
    pub b_ok: Option<bool>,
    pub dip_ok: Option<bool>,
    pub pass: bool,
    /// The checks that failed: `g_total`, `b_total`, `dip`.
    pub failed: Vec<Check>,
    pub inclination_error_deg: Option<f64>,
    pub azimuth_error_deg: Option<f64>,
    pub toolface_error_deg: Option<f64>,
    /// Predicted 1σ errors (calibration uncertainty and the shot's reading noise).
    pub inclination_std_deg: Option<f64>,
    pub azimuth_std_deg: Option<f64>,
    pub toolface_gravity_std_deg: Option<f64>,
    pub toolface_magnetic_std_deg: Option<f64>,
    /// Measured depth (metres) and survey run, where the file has them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub md_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub run: Option<String>,
    /// The azimuth from true north (`azimuth_deg` + declination), where the declination is known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub azimuth_true_deg: Option<f64>,
    /// The shot after `--correct`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corrected: Option<crate::field::correct::Corrected>,
}

/// Rows failed per check.
#[derive(Debug, Clone, Default, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct FailedBy {
    pub g_total: usize,
    pub b_total: usize,
    pub dip: usize,
}

/// The QC summary.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Qc {
    pub reference: Reference,
    pub limits: Limits,
    pub rows_passed: usize,
    pub rows_failed: usize,
    pub failed_lines: Vec<usize>,
    pub failed_by: FailedBy,
    pub pass: bool,
}

/// RMS and largest |error| against the table angles (degrees).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct TableErrors {
    pub inclination_rms_deg: Option<f64>,
    pub inclination_max_deg: Option<f64>,
    pub azimuth_rms_deg: Option<f64>,
    pub azimuth_max_deg: Option<f64>,
    pub toolface_rms_deg: Option<f64>,
    pub toolface_max_deg: Option<f64>,
}

/// The unit of each triad and of the magnetic output.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Units {
    pub g: Option<FieldUnit>,
    pub h: Option<FieldUnit>,
    /// The unit of corrected h, `b_total`, the reference field and the Btotal limit.
    pub h_output: String,
}

/// The result of applying a calibration.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct ApplyReport {
    /// The calibration's meta (module, operator, place, date, profile …).
    pub meta: BTreeMap<String, String>,
    pub units: Units,
    pub rows: Vec<Row>,
    pub qc: Qc,
    pub table_errors: Option<TableErrors>,
    /// Whether the rows carry predicted errors.
    pub predicted: bool,
    #[serde(serialize_with = "warning::serialize_all")]
    #[cfg_attr(feature = "ts", ts(as = "Vec<warning::WarningWithMessage>"))]
    pub warnings: Vec<Warning>,
    #[serde(serialize_with = "warning::serialize_all")]
    #[cfg_attr(feature = "ts", ts(as = "Vec<warning::WarningWithMessage>"))]
    pub notes: Vec<Warning>,
    /// The survey correction, with `--correct`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub correction: Option<crate::field::correct::Correction>,
    /// The reference model the correction's σ came from, with `--reference`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_model: Option<crate::field::correct::reference_model::ReferenceModel>,
    /// The declination of the true azimuths and its source, where one is known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub declination: Option<Declination>,
}

/// Parses CSV text and applies the calibration to it.
pub fn apply_csv(cal: &Calibration, text: &str, o: &ApplyOptions) -> Result<ApplyReport> {
    apply_parsed(cal, crate::intake::parse(text)?, o)
}

/// Applies the calibration to a file read by [`crate::intake`] (its warnings first).
pub fn apply_parsed(cal: &Calibration, parsed: crate::intake::Parsed, o: &ApplyOptions) -> Result<ApplyReport> {
    let mut r = apply_with(cal, &parsed.samples, o, parsed.declination.as_ref(), None)?;
    r.warnings.splice(0..0, parsed.warnings); // how the file was read comes first
    Ok(r)
}

/// One triad's raw rows and its calibration.
type Used<'a> = (&'a [[f64; 3]], &'a TriadFile);

/// The triads both the file and the calibration have, with each one's shot noise σ (raw
/// units: the one given, else the calibration's estimate).
#[derive(Clone, Copy)]
struct Triads<'a> {
    g: Option<Used<'a>>,
    h: Option<Used<'a>>,
    noise_g: Option<f64>,
    noise_h: Option<f64>,
}

/// What the rows are checked against, in the check's units.
struct Basis {
    g_unit: Option<FieldUnit>,
    h_unit: Option<FieldUnit>,
    /// nT per field unit of the magnetometer (1 when its unit is unknown).
    h_scale: f64,
    reference: Reference,
    limits: Limits,
}

fn triad<'a>(s: &'a Samples, cal: &'a Calibration, sensor: Sensor, notes: &mut Vec<Warning>) -> Option<Used<'a>> {
    match (s.triad(sensor), cal.triad(sensor)) {
        (Some(r), Some(t)) => Some((r, t)),
        (Some(_), None) => {
            notes.push(Warning::ColumnsUnused { sensor });
            None
        }
        (None, Some(_)) => {
            notes.push(Warning::TriadUnused { sensor });
            None
        }
        (None, None) => None,
    }
}

/// Applies a calibration to parsed readings (see the module docs): the triads used, their
/// units, the reference and limits, the rows, what the rows say together, the correction.
pub fn apply(cal: &Calibration, s: &Samples, o: &ApplyOptions) -> Result<ApplyReport> {
    apply_with(cal, s, o, None, None)
}

/// [`apply`] to a WITSML survey's readings with its `magDeclUsed` (degrees, east positive),
/// if it has one: the declination where none is given (its source `WITSML`).
pub fn apply_witsml(cal: &Calibration, s: &Samples, o: &ApplyOptions, mag_decl_used: Option<f64>) -> Result<ApplyReport> {
    apply_with(cal, s, o, None, mag_decl_used)
}

/// [`apply`] with the file's `declination` header line, if any (its line and text), or a
/// WITSML file's `magDeclUsed`.
fn apply_with(
    cal: &Calibration,
    s: &Samples,
    o: &ApplyOptions,
    header_declination: Option<&(usize, String)>,
    witsml_declination: Option<f64>,
) -> Result<ApplyReport> {
    check_columns(s)?;
    let mut notes = Vec::new();
    let triads = triads(cal, s, o, &mut notes)?;
    let basis = basis(cal, &triads, o, &mut notes)?;
    let temps = rows::temperatures(&triads, s, &mut notes);
    let predict = s.len() <= MAX_PREDICTED_ROWS;
    if !predict {
        notes.push(Warning::PredictionSkipped { rows: s.len(), limit: MAX_PREDICTED_ROWS });
    }
    let mut checked = rows::check(s, &triads, &basis, &temps, predict);
    let mut warnings = temps.out_of_range(s, &checked.outside).into_iter().collect::<Vec<_>>();
    warnings.extend(far_from_reference(&checked.rows, &basis));
    let predicted = predict && checked.rows.iter().any(|r| r.inclination_std_deg.is_some() || r.toolface_magnetic_std_deg.is_some());
    if predict && !predicted {
        notes.push(Warning::NoPrediction);
    } else if predicted && (triads.g.is_some() && triads.noise_g.is_none() || triads.h.is_some() && triads.noise_h.is_none()) {
        notes.push(Warning::PredictionWithoutNoise);
    }
    let declination = qc::declination(o.declination_deg, header_declination, witsml_declination, &basis.reference)?;
    let mut correction = correct::run(o, s, &checked.rows, &triads, &basis)?;
    if let Some(d) = declination {
        let true_north = |az: Option<f64>| az.map(|a| crate::base::geometry::modulo(a + d.deg, 360.0));
        for row in &mut checked.rows {
            row.azimuth_true_deg = true_north(row.azimuth_deg);
        }
        for shot in correction.iter_mut().flat_map(|c| c.shots.iter_mut()) {
            shot.azimuth_true_deg = true_north(shot.azimuth_deg);
        }
    }
    if let Some(c) = &correction {
        for (row, shot) in checked.rows.iter_mut().zip(&c.shots) {
            row.corrected = Some(shot.clone());
        }
    }
    let failed_lines: Vec<usize> = checked.rows.iter().filter(|r| !r.pass).map(|r| r.line).collect();
    let Basis { g_unit, h_unit, reference, limits, .. } = basis;
    Ok(ApplyReport {
        meta: cal.meta.clone(),
        units: Units { g: g_unit, h: h_unit, h_output: reference.field_units.clone() },
        qc: Qc {
            rows_passed: checked.rows.len() - failed_lines.len(),
            rows_failed: failed_lines.len(),
            pass: failed_lines.is_empty(),
            failed_lines,
            failed_by: checked.failed_by,
            reference,
            limits,
        },
        rows: checked.rows,
        table_errors: checked.table_errors,
        predicted,
        warnings,
        notes,
        reference_model: o.reference_model.filter(|_| correction.is_some()),
        correction,
        declination,
    })
}

/// Every column as long as the file, and at least one row.
fn check_columns(s: &Samples) -> Result<()> {
    let n = s.len();
    let lengths = [s.g.as_ref().map(Vec::len), s.h.as_ref().map(Vec::len), s.angles.as_ref().map(Vec::len), s.temp.as_ref().map(Vec::len)];
    if lengths.iter().flatten().any(|&l| l != n) {
        return Err(Error::input(Parameter::Samples, format!("{n} lines but columns of {lengths:?} rows")));
    }
    if n == 0 {
        return Err(Error::input(Parameter::File, "no rows to apply the calibration to"));
    }
    Ok(())
}

/// The triads the file and the calibration share (at least one), and their shot noise.
fn triads<'a>(cal: &'a Calibration, s: &'a Samples, o: &ApplyOptions, notes: &mut Vec<Warning>) -> Result<Triads<'a>> {
    let g = triad(s, cal, Sensor::Accelerometer, notes);
    let h = triad(s, cal, Sensor::Magnetometer, notes);
    if g.is_none() && h.is_none() {
        return Err(Error::input(
            Parameter::File,
            "the file has no triad the calibration calibrates (gx, gy, gz for an accelerometer, hx, hy, hz for a magnetometer)",
        ));
    }
    let noise = |t: Option<Used>, given: Option<f64>| given.filter(|x| x.is_finite() && *x >= 0.0).or(t.and_then(|t| t.1.noise()));
    Ok(Triads { g, h, noise_g: noise(g, o.shot_noise_g), noise_h: noise(h, o.shot_noise_h) })
}

/// The triads' units, the reference and the limits in the check's units.
fn basis(cal: &Calibration, t: &Triads, o: &ApplyOptions, notes: &mut Vec<Warning>) -> Result<Basis> {
    let unit = |t: Option<Used>, given: &Option<String>| -> Result<Option<FieldUnit>> {
        t.map(|(_, t)| {
            let key = format!("{}_units", t.sensor.letter());
            units::resolve(t.sensor, t.field, given.as_deref(), cal.meta.get(&key).map(String::as_str), None)
        })
        .transpose()
    };
    let (g_unit, h_unit) = (unit(t.g, &o.g_units)?, unit(t.h, &o.h_units)?);
    // gravity is checked relative to G: only the magnetometer's unit changes a result
    notes.extend(h_unit.iter().filter(|u| u.source.assumed()).filter_map(|u| {
        Some(Warning::UnitAssumed { sensor: Sensor::Magnetometer, unit: u.name.clone(), known: u.si.is_some(), note: u.note.clone()? })
    }));
    // the calibration's triads used, for the reference
    let used = Calibration { accelerometer: t.g.map(|t| t.1.clone()), magnetometer: t.h.map(|t| t.1.clone()), ..cal.clone() };
    let reference = qc::reference(&used, o, h_unit.as_ref())?;
    let given = match &o.limits {
        Some(l) => l.spec()?,
        None => parse_limits(DEFAULT_LIMITS)?,
    };
    let limits = qc::limits(&given, &reference, h_unit.as_ref())?;
    if given.dip_deg.is_some() && t.g.is_some() && t.h.is_some() && reference.dip_deg.is_none() {
        notes.push(Warning::DipNotChecked);
    }
    if reference.field_source == Source::Calibration || reference.dip_source == Source::Calibration {
        notes.push(Warning::ReferenceIsCalibration);
    }
    if let Some(w) = reference.wmm.as_ref().and_then(|w| w.field.warning.clone()) {
        notes.push(Warning::ModelNote { text: w });
    }
    let h_scale = h_unit.as_ref().and_then(|u| u.si).unwrap_or(1.0);
    Ok(Basis { g_unit, h_unit, h_scale, reference, limits })
}

/// The rows' median Gtotal and Btotal against the reference: more than 10 % off says the
/// units or the place differ.
fn far_from_reference(rows: &[Row], b: &Basis) -> Vec<Warning> {
    let r = &b.reference;
    let mut out = Vec::new();
    for (sensor, total, reference, units) in [
        (Sensor::Accelerometer, median(rows.iter().filter_map(|r| r.g_total).collect()), r.g, b.g_unit.as_ref().map(|u| u.name.clone())),
        (Sensor::Magnetometer, median(rows.iter().filter_map(|r| r.b_total).collect()), r.field, Some(r.field_units.clone())),
    ] {
        if let (Some(m), Some(x)) = (total, reference) {
            if (m / x - 1.0).abs() > 0.1 {
                out.push(Warning::FarFromReference { sensor, median: m, reference: x, units: units.unwrap_or_default() });
            }
        }
    }
    out
}
