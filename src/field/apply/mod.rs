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

use crate::base::error::{Error, Result};
use crate::base::geometry::{dip, inclination, toolface, wrap_deg, Orientation};
use crate::base::limits::{parse_limits, LimitsGiven, DEFAULT_LIMITS};
use crate::base::params::Sensor;
use crate::base::samples::Samples;
use crate::base::stats::{median, RmsMax};
use crate::base::units::{self, FieldUnit};
use crate::base::warning::{self, Warning};
use crate::field::calfile::{Calibration, TriadFile};
use nalgebra::Vector3;
pub use qc::{Limits, Place, Reference};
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
    pub correct: Option<String>,
    /// The reference's uncertainty, `f=130,dip=0.20,f_random=60,dip_random=0.08` or part of it.
    pub reference_sigma: Option<crate::field::correct::sigma::SizesGiven>,
    /// A corrected azimuth with a larger 1σ (degrees) is weak (default 1°).
    pub weak_azimuth_deg: Option<f64>,
    /// MSA's drift allowance, `mbxy=70,mbz=70,msxy=0.0016,msz=0.0016,axial=1000` or part of it.
    pub msa_drift: Option<crate::field::correct::sigma::SizesGiven>,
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
    pub failed: Vec<&'static str>,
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
}

/// Parses CSV text and applies the calibration to it.
pub fn apply_csv(cal: &Calibration, text: &str, o: &ApplyOptions) -> Result<ApplyReport> {
    apply_parsed(cal, crate::intake::parse(text)?, o)
}

/// Applies the calibration to a file read by [`crate::intake`] (its warnings first).
pub fn apply_parsed(cal: &Calibration, parsed: crate::intake::Parsed, o: &ApplyOptions) -> Result<ApplyReport> {
    let mut r = apply(cal, &parsed.samples, o)?;
    r.warnings.splice(0..0, parsed.warnings); // how the file was read comes first
    Ok(r)
}

/// One triad's raw rows and its calibration.
type Used<'a> = (&'a [[f64; 3]], &'a TriadFile);

fn triad<'a>(s: &'a Samples, cal: &'a Calibration, sensor: Sensor, notes: &mut Vec<Warning>) -> Result<Option<Used<'a>>> {
    match (s.triad(sensor), cal.triad(sensor)) {
        (Some(r), Some(t)) => Ok(Some((r, t))),
        (Some(_), None) => {
            notes.push(Warning::ColumnsUnused { sensor });
            Ok(None)
        }
        (None, Some(_)) => {
            notes.push(Warning::TriadUnused { sensor });
            Ok(None)
        }
        (None, None) => Ok(None),
    }
}

/// Row `i` of a triad for the prediction.
fn side<'a>(x: Option<Used<'a>>, i: usize, t_c: Option<f64>, noise: Option<f64>) -> Option<predict::Side<'a>> {
    x.map(|(raw, t)| predict::Side {
        cal: t.cal_at(t_c),
        cov: t.covariance.as_ref(),
        noise,
        raw: Vector3::from(t.mapped(&raw[i])),
        tilt_estimated: t.se("phi_deg").is_some() && t.se("theta_deg").is_some(),
        psi_estimated: t.se("psi_deg").is_some(),
    })
}

/// Applies a calibration to parsed readings (see the module docs).
pub fn apply(cal: &Calibration, s: &Samples, o: &ApplyOptions) -> Result<ApplyReport> {
    let n = s.len();
    let lengths = [s.g.as_ref().map(Vec::len), s.h.as_ref().map(Vec::len), s.angles.as_ref().map(Vec::len), s.temp.as_ref().map(Vec::len)];
    if lengths.iter().flatten().any(|&l| l != n) {
        return Err(Error::input("samples", format!("{n} lines but columns of {lengths:?} rows")));
    }
    if n == 0 {
        return Err(Error::input("file", "no rows to apply the calibration to"));
    }
    let mut notes = Vec::new();
    let mut warnings = Vec::new();
    let g = triad(s, cal, Sensor::Accelerometer, &mut notes)?;
    let h = triad(s, cal, Sensor::Magnetometer, &mut notes)?;
    if g.is_none() && h.is_none() {
        return Err(Error::input(
            "file",
            "the file has no triad the calibration calibrates (gx, gy, gz for an accelerometer, hx, hy, hz for a magnetometer)",
        ));
    }
    let unit = |t: Option<Used>, given: &Option<String>| -> Result<Option<FieldUnit>> {
        t.map(|(_, t)| {
            let key = format!("{}_units", t.sensor.letter());
            units::resolve(t.sensor, t.field, given.as_deref(), cal.meta.get(&key).map(String::as_str), None)
        })
        .transpose()
    };
    let (g_unit, h_unit) = (unit(g, &o.g_units)?, unit(h, &o.h_units)?);
    // gravity is checked relative to G: only the magnetometer's unit changes a result
    notes.extend(h_unit.iter().filter(|u| u.source == "inferred" || u.source == "unknown").filter_map(|u| {
        Some(Warning::UnitAssumed { sensor: Sensor::Magnetometer, unit: u.name.clone(), known: u.si.is_some(), note: u.note.clone()? })
    }));
    // the calibration's triads used, for the reference
    let used = Calibration { accelerometer: g.map(|t| t.1.clone()), magnetometer: h.map(|t| t.1.clone()), ..cal.clone() };
    let reference = qc::reference(&used, o, h_unit.as_ref())?;
    let spec = match &o.limits {
        Some(l) => l.spec()?,
        None => parse_limits(DEFAULT_LIMITS)?,
    };
    let limits = qc::limits(&spec, &reference, h_unit.as_ref())?;
    if spec.dip_deg.is_some() && g.is_some() && h.is_some() && reference.dip_deg.is_none() {
        notes.push(Warning::DipNotChecked);
    }
    if reference.field_source == "calibration" || reference.dip_source == "calibration" {
        notes.push(Warning::ReferenceIsCalibration);
    }
    if let Some(w) = reference.wmm.as_ref().and_then(|w| w.field.warning.clone()) {
        notes.push(Warning::ModelNote { text: w });
    }
    let h_scale = h_unit.as_ref().and_then(|u| u.si).unwrap_or(1.0);
    let temps = s.temp.as_deref();
    let models: Vec<&crate::field::calfile::TemperatureModel> = g.iter().chain(h.iter()).filter_map(|t| t.1.temperature.as_ref()).collect();
    if !models.is_empty() && temps.is_none() {
        let unread =
            s.ignored_columns.iter().find(|c| matches!(c.to_ascii_lowercase().as_str(), "temp" | "temperature" | "temp_c" | "t_c"));
        notes.push(Warning::TemperatureNotRead { column: unread.cloned(), ref_c: models.iter().map(|m| m.ref_c).collect() });
    }
    let predict = s.len() <= MAX_PREDICTED_ROWS;
    if !predict {
        notes.push(Warning::PredictionSkipped { rows: s.len(), limit: MAX_PREDICTED_ROWS });
    }
    let noise = |t: Option<Used>, given: Option<f64>| given.filter(|x| x.is_finite() && *x >= 0.0).or(t.and_then(|t| t.1.noise()));
    let (noise_g, noise_h) = (noise(g, o.shot_noise_g), noise(h, o.shot_noise_h));
    let (mut ie, mut ae, mut te) = (RmsMax::default(), RmsMax::default(), RmsMax::default());
    let mut outside: Vec<usize> = Vec::new();
    let mut rows = Vec::with_capacity(s.len());
    let mut failed_by = FailedBy::default();
    let table_dip = reference.dip_deg.unwrap_or(60.0);
    for i in 0..s.len() {
        let t_c = temps.map(|t| t[i]);
        if let Some(t) = t_c {
            if models.iter().any(|m| !m.contains(t)) {
                outside.push(i);
            }
        }
        let (sg, sh) = (side(g, i, t_c, noise_g), side(h, i, t_c, noise_h));
        let cg = sg.as_ref().map(|x| x.cal.apply(&x.raw));
        let ch = sh.as_ref().map(|x| x.cal.apply(&x.raw) * h_scale);
        let [inc, az, gtf, mtf] = predict::angles(cg.as_ref(), ch.as_ref());
        let std = if predict { predict::std_devs(sg.as_ref(), sh.as_ref()) } else { [None; 4] };
        let g_total = cg.map(|v| v.norm());
        let b_total = ch.map(|v| v.norm());
        let dip_deg = cg.zip(ch).map(|(a, b)| dip(&a, &b).to_degrees());
        let g_diff = g_total.zip(reference.g).map(|(x, r)| x - r);
        let b_diff = b_total.zip(reference.field).map(|(x, r)| x - r);
        let dip_diff = dip_deg.zip(reference.dip_deg).map(|(x, r)| x - r);
        let ok = |d: Option<f64>, l: Option<f64>| d.zip(l).map(|(d, l)| d.abs() <= l);
        let (g_ok, b_ok, dip_ok) = (ok(g_diff, limits.g), ok(b_diff, limits.b), ok(dip_diff, limits.dip_deg));
        let mut failed = Vec::new();
        for (flag, name, count) in
            [(g_ok, "g_total", &mut failed_by.g_total), (b_ok, "b_total", &mut failed_by.b_total), (dip_ok, "dip", &mut failed_by.dip)]
        {
            if flag == Some(false) {
                failed.push(name);
                *count += 1;
            }
        }
        let (mut inc_e, mut az_e, mut tf_e) = (None, None, None);
        if let Some(a) = s.angles.as_ref().map(|a| a[i]) {
            let at = Orientation::new(a[0], a[1], a[2]);
            let (gx, hx) = (at.gravity(), at.field(table_dip));
            let inc0 = inclination(&gx).to_degrees();
            inc_e = inc.map(|x| x - inc0);
            if gx.x.hypot(gx.y) > 0.1 {
                tf_e = gtf.map(|x| wrap_deg(x - toolface(&gx).to_degrees(), 360.0));
            }
            if (1.0..179.0).contains(&inc0) {
                az_e = az.zip(crate::base::geometry::azimuth(&gx, &hx)).map(|(x, w)| wrap_deg(x - w.to_degrees(), 360.0));
            }
            ie.add(inc_e);
            ae.add(az_e);
            te.add(tf_e);
        }
        rows.push(Row {
            line: s.line(i),
            temp_c: t_c,
            g: cg.map(Into::into),
            h: ch.map(Into::into),
            inclination_deg: inc,
            azimuth_deg: az,
            toolface_gravity_deg: gtf,
            toolface_magnetic_deg: mtf,
            g_total,
            b_total,
            dip_deg,
            g_total_diff: g_diff,
            b_total_diff: b_diff,
            dip_diff_deg: dip_diff,
            g_ok,
            b_ok,
            dip_ok,
            pass: failed.is_empty(),
            failed,
            inclination_error_deg: inc_e,
            azimuth_error_deg: az_e,
            toolface_error_deg: tf_e,
            inclination_std_deg: std[0],
            azimuth_std_deg: std[1],
            toolface_gravity_std_deg: std[2],
            toolface_magnetic_std_deg: std[3],
            md_m: s.md.as_ref().map(|m| m[i]),
            run: s.run_of(i).map(str::to_string),
            corrected: None,
        });
    }
    if !outside.is_empty() {
        let lo = models.iter().map(|m| m.range_c[0]).fold(f64::MIN, f64::max);
        let hi = models.iter().map(|m| m.range_c[1]).fold(f64::MAX, f64::min);
        warnings.push(Warning::TemperatureOutOfRange {
            range_c: [lo, hi],
            rows: outside.len(),
            lines: outside.iter().take(100).map(|&i| s.line(i)).collect(),
        });
    }
    for (sensor, total, r, u) in [
        (
            Sensor::Accelerometer,
            median(rows.iter().filter_map(|r| r.g_total).collect()),
            reference.g,
            g_unit.as_ref().map(|u| u.name.clone()),
        ),
        (
            Sensor::Magnetometer,
            median(rows.iter().filter_map(|r| r.b_total).collect()),
            reference.field,
            Some(reference.field_units.clone()),
        ),
    ] {
        if let (Some(m), Some(r)) = (total, r) {
            if (m / r - 1.0).abs() > 0.1 {
                warnings.push(Warning::FarFromReference { sensor, median: m, reference: r, units: u.unwrap_or_default() });
            }
        }
    }
    let predicted = predict && rows.iter().any(|r| r.inclination_std_deg.is_some() || r.toolface_magnetic_std_deg.is_some());
    if predict && !predicted {
        notes.push(Warning::NoPrediction);
    } else if predicted && (g.is_some() && noise_g.is_none() || h.is_some() && noise_h.is_none()) {
        notes.push(Warning::PredictionWithoutNoise);
    }
    let correction =
        correct::run(o, s, &rows, g, h, &reference, &limits, h_unit.as_ref().is_some_and(|u| u.si.is_some()), h_scale, (noise_g, noise_h))?;
    if let Some(c) = &correction {
        for (row, shot) in rows.iter_mut().zip(&c.shots) {
            row.corrected = Some(shot.clone());
        }
    }
    let failed_lines: Vec<usize> = rows.iter().filter(|r| !r.pass).map(|r| r.line).collect();
    let has_angles = s.angles.is_some();
    Ok(ApplyReport {
        meta: cal.meta.clone(),
        units: Units { g: g_unit, h: h_unit, h_output: reference.field_units.clone() },
        qc: Qc {
            rows_passed: rows.len() - failed_lines.len(),
            rows_failed: failed_lines.len(),
            pass: failed_lines.is_empty(),
            failed_lines,
            failed_by,
            reference,
            limits,
        },
        rows,
        table_errors: has_angles.then(|| TableErrors {
            inclination_rms_deg: ie.rms(),
            inclination_max_deg: ie.max(),
            azimuth_rms_deg: ae.rms(),
            azimuth_max_deg: ae.max(),
            toolface_rms_deg: te.rms(),
            toolface_max_deg: te.max(),
        }),
        predicted,
        warnings,
        notes,
        correction,
    })
}
