//! A calibration file read back: the JSON of `drillcal calibrate` (the page's JSON
//! download) as a typed [`Calibration`], checked before anything uses it.
//!
//! Per triad the file holds the model `c = R·M·(raw' − b)` (raw' the raw columns after
//! the axis mapping), the field F it is scaled to, standard errors, the 12×12
//! covariance (angles in degrees in the file, radians here) and, optionally, a
//! temperature model: each sensor-frame parameter `p(T) = Σ_j p_j (T − T_ref)^j`, the
//! angles constant, with `m` and `bias` the values at T_ref.

use crate::base::axes::AxisMap;
use crate::base::error::{Error, Parameter, Result};
use crate::base::model::TriadCal;
use crate::base::params::Step;
use crate::base::params::{Sensor, PARAM_NAMES, SF_NAMES};
use crate::base::warning::Warning;
use crate::calibrate::quality::Quality;
use crate::calibrate::report::{DipSource, NamedCovariance, Report, TriadReport};
use crate::calibrate::temperature::TemperatureReport;
use crate::calibrate::SCHEMA;
use nalgebra::{SMatrix, Vector3};
use serde::Deserialize;
use serde_json::Value;
use std::collections::BTreeMap;

mod coefficients;
mod units;
pub use coefficients::coefficients_csv;
pub use units::{lab_units, LabUnits, UnitOptions};

/// 12×12 covariance in [`PARAM_NAMES`] order (angles in radians).
pub type Cov12 = SMatrix<f64, 12, 12>;

pub use crate::base::tempmodel::TemperatureModel;

/// One triad of a calibration file: the file's own figures ([`TriadReport`], the type
/// `calibrate` writes) and, checked and derived from them, what applying it needs.
#[derive(Debug, Clone)]
pub struct TriadFile {
    pub sensor: Sensor,
    /// The calibration (at T_ref when there is a temperature model).
    pub cal: TriadCal,
    /// Applied to the raw columns before `cal`.
    pub axes: AxisMap,
    /// The modulus F the corrected readings are scaled to.
    pub field: f64,
    /// The twelve parameters' covariance at T_ref (radians), where the file has one.
    pub covariance: Option<Cov12>,
    pub temperature: Option<TemperatureModel>,
    /// The triad as the file has it.
    pub file: TriadReport,
}

impl TriadFile {
    /// The calibration at temperature `t_c` (at T_ref without a temperature or a model).
    pub fn cal_at(&self, t_c: Option<f64>) -> TriadCal {
        match (&self.temperature, t_c) {
            (Some(tm), Some(t)) => TriadCal::from_sf(&tm.sf_at(t)).with_angles(&self.cal),
            _ => self.cal,
        }
    }
    /// A raw reading (file columns) mapped to the body axes.
    pub fn mapped(&self, raw: &[f64; 3]) -> [f64; 3] {
        self.axes.apply(raw)
    }
    /// The corrected reading of raw file columns at `t_c`.
    pub fn correct(&self, raw: &[f64; 3], t_c: Option<f64>) -> Vector3<f64> {
        self.cal_at(t_c).apply(&Vector3::from(self.mapped(raw)))
    }
    /// Reading noise per component (raw units) the calibration found.
    pub fn noise(&self) -> Option<f64> {
        Some(self.file.noise_estimate).filter(|x| x.is_finite() && *x > 0.0)
    }
    /// A figure of the file, `None` where it has none (or not a finite one).
    fn figure(x: f64) -> Option<f64> {
        x.is_finite().then_some(x)
    }
    pub fn residual_rms(&self) -> Option<f64> {
        Self::figure(self.file.residual_rms)
    }
    pub fn residual_max(&self) -> Option<f64> {
        Self::figure(self.file.residual_max)
    }
    pub fn condition_number_scaled(&self) -> Option<f64> {
        Self::figure(self.file.condition_number_scaled)
    }
    /// The standard error of a parameter by its file name (angles `*_deg`, in degrees):
    /// the file's `std_err`, else the covariance's diagonal.
    pub fn se(&self, name: &str) -> Option<f64> {
        if let Some(Some(s)) = self.file.std_err.get(name).map(|s| s.filter(|x| x.is_finite() && *x >= 0.0)) {
            return Some(s);
        }
        let k = PARAM_NAMES.iter().position(|p| *p == name.trim_end_matches("_deg"))?;
        let scale = if k >= 9 { 180.0 / std::f64::consts::PI } else { 1.0 };
        self.covariance.map(|c| c[(k, k)].max(0.0).sqrt() * scale).filter(|s| *s > 0.0)
    }
}

impl Calibration {
    /// Per triad whose temperature model does not cover `low_c`…`high_c` °C, why (a
    /// triad without a model covers nothing but its one calibration temperature); a range
    /// whose low end is above its high end (or not a number) is refused.
    pub fn temperature_coverage(&self, low_c: f64, high_c: f64) -> Result<Vec<String>> {
        if !(low_c.is_finite() && high_c.is_finite()) {
            return Err(Error::input(Parameter::JobTemperatures, format!("must be numbers, got {low_c} and {high_c}")));
        }
        if low_c > high_c {
            return Err(Error::input(Parameter::JobTemperatures, format!("the low end ({low_c} °C) is above the high end ({high_c} °C)")));
        }
        let mut out = Vec::new();
        for t in [&self.accelerometer, &self.magnetometer].into_iter().flatten() {
            match &t.temperature {
                Some(m) if m.contains(low_c) && m.contains(high_c) => {}
                Some(m) => out.push(format!(
                    "{}: calibrated over {}–{} °C; the job's {}–{} °C is outside it, where the correction is extrapolated",
                    t.sensor, m.range_c[0], m.range_c[1], low_c, high_c
                )),
                None => out.push(format!(
                    "{}: calibrated at one temperature, with no temperature model: the job's {}–{} °C is not covered",
                    t.sensor, low_c, high_c
                )),
            }
        }
        Ok(out)
    }
}

/// A calibration file, checked: the fields of the [`Report`] that `calibrate` wrote, each
/// triad with what applying it needs.
#[derive(Debug, Clone)]
pub struct Calibration {
    pub meta: BTreeMap<String, String>,
    pub accelerometer: Option<TriadFile>,
    pub magnetometer: Option<TriadFile>,
    /// The dip the calibration used (degrees), if any.
    pub dip_used_deg: Option<f64>,
    pub dip_source: DipSource,
    pub steps_run: Vec<Step>,
    pub rows: usize,
    pub quality: Quality,
    pub warnings: Vec<Warning>,
    /// The calibration's verdict (pass in a file written before verdicts).
    pub verdict: crate::calibrate::verdict::Verdict,
}

impl Calibration {
    pub fn triad(&self, sensor: Sensor) -> Option<&TriadFile> {
        match sensor {
            Sensor::Accelerometer => self.accelerometer.as_ref(),
            Sensor::Magnetometer => self.magnetometer.as_ref(),
        }
    }
    pub fn triads(&self) -> impl Iterator<Item = &TriadFile> {
        self.accelerometer.iter().chain(self.magnetometer.iter())
    }
}

fn bad(message: impl Into<String>) -> Error {
    Error::input(Parameter::Calibration, message)
}

/// How to make a calibration file with this version.
pub const REGENERATE: &str = "calibrate the run again with this version and use the calibration file it writes";

/// Reads a calibration file. Refuses a file without `schema` (an older drillcal: the
/// message says how to regenerate it) and any schema but [`SCHEMA`].
pub fn load(text: &str) -> Result<Calibration> {
    let v: Value = serde_json::from_str(text).map_err(|e| bad(format!("not a JSON file: {e}")))?;
    let Some(obj) = v.as_object() else {
        return Err(bad("not a calibration file: expected a JSON object"));
    };
    match obj.get("schema") {
        None | Some(Value::Null) => {
            // a drillcal report has a triad or the steps it ran; anything else is not ours
            if !["accelerometer", "magnetometer", "steps_run"].iter().any(|k| obj.contains_key(*k)) {
                let keys: Vec<&str> = obj.keys().take(6).map(String::as_str).collect();
                let keys = if keys.is_empty() { "none".to_string() } else { keys.join(", ") };
                return Err(bad(format!(
                    "not a drillcal calibration file: a JSON object with no \"schema\" and no accelerometer or magnetometer (its keys: {keys})"
                )));
            }
            return Err(bad(format!("the file has no \"schema\": it was written by an older drillcal; {REGENERATE}")));
        }
        Some(Value::String(s)) if s == SCHEMA => {}
        Some(other) => {
            let s = other.as_str().map(str::to_string).unwrap_or_else(|| other.to_string());
            let hint = if s.starts_with("drillcal.calibration/") { "written by another version of drillcal? " } else { "" };
            return Err(bad(format!("the file's schema is {s:?}, not {SCHEMA:?}, the one this drillcal reads ({hint}{REGENERATE})")));
        }
    }
    if let Some(m) = obj.get("meta").filter(|m| !m.is_null() && !m.is_object()) {
        return Err(bad(format!("\"meta\" must be an object of strings, not {m}")));
    }
    let report = Report::deserialize(&v).map_err(|e| {
        // say which triad, where the fault is in one
        let side = Sensor::BOTH.into_iter().find(|s| obj.get(s.name()).is_some_and(|t| TriadReport::deserialize(t).is_err()));
        match side {
            Some(s) => bad(format!("{s}: {e}")),
            None => bad(e.to_string()),
        }
    })?;
    let Report { meta, accelerometer, magnetometer, steps_run, warnings, dip_used_deg, dip_source, rows, quality, verdict, .. } = report;
    let triad = |sensor: Sensor, t: Option<TriadReport>| -> Result<Option<TriadFile>> {
        t.map(|t| triad_file(sensor, t)).transpose().map_err(|e| match e {
            Error::Input { reason, .. } => bad(format!("{sensor}: {reason}")),
            other => other,
        })
    };
    let (accelerometer, magnetometer) = (triad(Sensor::Accelerometer, accelerometer)?, triad(Sensor::Magnetometer, magnetometer)?);
    if accelerometer.is_none() && magnetometer.is_none() {
        return Err(bad("the file calibrates neither an accelerometer nor a magnetometer"));
    }
    let dip_used_deg = dip_used_deg.filter(|d| d.is_finite());
    if let Some(d) = dip_used_deg {
        crate::base::validate::dip(d).map_err(|_| bad(format!("dip_used_deg {d} is not a dip")))?;
    }
    Ok(Calibration { meta, accelerometer, magnetometer, dip_used_deg, dip_source, steps_run, rows, quality, warnings, verdict })
}

fn finite(x: f64, what: &str) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(bad(format!("{what} is not a finite number")))
    }
}

fn triad_file(sensor: Sensor, mut r: TriadReport) -> Result<TriadFile> {
    let mut m = [0.0; 6];
    for (k, name) in SF_NAMES[..6].iter().enumerate() {
        m[k] = finite(*r.m.get(*name).ok_or_else(|| bad(format!("m has no {name}")))?, name)?;
    }
    if let Some(extra) = r.m.keys().find(|k| !SF_NAMES[..6].contains(&k.as_str())) {
        return Err(bad(format!("m has an unknown entry {extra:?}")));
    }
    if m[0] <= 0.0 || m[3] <= 0.0 || m[5] <= 0.0 {
        return Err(bad("the diagonal of m (m_xx, m_yy, m_zz) must be positive"));
    }
    for (i, b) in r.bias.iter().enumerate() {
        finite(*b, SF_NAMES[6 + i])?;
    }
    let angles = [finite(r.phi_deg, "phi_deg")?, finite(r.theta_deg, "theta_deg")?, finite(r.psi_deg, "psi_deg")?];
    let cal = TriadCal { m, b: r.bias, phi: angles[0].to_radians(), theta: angles[1].to_radians(), psi: angles[2].to_radians() };
    crate::base::validate::field_modulus(r.field, Parameter::Field)
        .map_err(|_| bad(format!("field must be a finite number > 0, got {}", r.field)))?;
    if let Some(a) = r.matrix {
        let want = cal.a_matrix();
        let scale = want.abs().max();
        let worst = (0..9).map(|k| (a[k / 3][k % 3] - want[(k / 3, k % 3)]).abs()).fold(0.0, f64::max);
        if worst.is_nan() || worst > 1e-9 * scale {
            return Err(bad(format!("matrix differs from R·M of m and the angles by {worst:.1e}: the file was edited; {REGENERATE}")));
        }
    }
    let covariance = r.covariance_named.as_ref().map(covariance).transpose()?;
    let temperature = r.temperature.as_ref().map(|t| temperature(t, &cal)).transpose()?;
    r.cal = cal;
    Ok(TriadFile { sensor, cal, axes: r.axes, field: r.field, covariance, temperature, file: r })
}

/// The file's named covariance (angles in degrees) → [`PARAM_NAMES`] order, radians: the
/// twelve parameters at T_ref; the temperature coefficients' rows (`m_xx*dT`, `m_xx*dT^2`
/// …) are not needed to apply the calibration and are left out.
fn covariance(c: &NamedCovariance) -> Result<Cov12> {
    let n = c.names.len();
    if c.matrix.len() != n || c.matrix.iter().any(|r| r.len() != n) {
        return Err(bad(format!("covariance: {n} names need a {n}×{n} matrix")));
    }
    let mut index: [Option<usize>; 12] = [None; 12];
    for (i, name) in c.names.iter().enumerate() {
        if name.contains("*dT") {
            continue;
        }
        let base = name.strip_suffix("_deg").unwrap_or(name);
        let k = PARAM_NAMES.iter().position(|p| *p == base).ok_or_else(|| bad(format!("covariance: unknown name {name:?}")))?;
        if k >= 9 && !name.ends_with("_deg") {
            return Err(bad(format!("covariance: the angle {name:?} must be named {name}_deg (degrees)")));
        }
        if index[k].is_some() {
            return Err(bad(format!("covariance: {name:?} appears twice")));
        }
        index[k] = Some(i);
    }
    let Some(index) = index.iter().copied().collect::<Option<Vec<usize>>>() else {
        return Err(bad("covariance: it must name all twelve parameters (m_xx … b_z, phi_deg, theta_deg, psi_deg)"));
    };
    let to_rad = |k: usize| if k >= 9 { std::f64::consts::PI / 180.0 } else { 1.0 };
    let mut out = Cov12::zeros();
    for a in 0..12 {
        for b in 0..12 {
            let x = c.matrix[index[a]][index[b]];
            if !x.is_finite() {
                return Err(bad("covariance: every entry must be a finite number"));
            }
            out[(a, b)] = x * to_rad(a) * to_rad(b);
        }
    }
    if (0..12).any(|k| out[(k, k)] < 0.0) {
        return Err(bad("covariance: a variance is negative"));
    }
    Ok(out)
}

fn temperature(t: &TemperatureReport, cal: &TriadCal) -> Result<TemperatureModel> {
    let what = |m: String| bad(format!("temperature: {m}"));
    finite(t.ref_c, "temperature ref_c")?;
    if !(t.range_c[0].is_finite() && t.range_c[1].is_finite() && t.range_c[0] <= t.range_c[1]) {
        return Err(what(format!("range_c must be [low, high] in °C, got {:?}", t.range_c)));
    }
    if t.order > 6 {
        return Err(what(format!("order {} is above 6", t.order)));
    }
    if let Some(extra) = t.coefficients.keys().chain(t.std_err.keys()).find(|k| !SF_NAMES.contains(&k.as_str())) {
        return Err(what(format!("unknown parameter {extra:?} (the angles are constant; the model covers {})", SF_NAMES.join(", "))));
    }
    let at_ref = cal.sf();
    let mut coefficients: [Vec<f64>; 9] = Default::default();
    let mut std_err: [Vec<Option<f64>>; 9] = Default::default();
    for (k, name) in SF_NAMES.iter().enumerate() {
        let c = t.coefficients.get(*name).ok_or_else(|| what(format!("coefficients has no {name}")))?;
        if c.len() != t.order + 1 {
            return Err(what(format!("{name} has {} coefficients; order {} needs {}", c.len(), t.order, t.order + 1)));
        }
        for x in c {
            finite(*x, &format!("temperature coefficient of {name}"))?;
        }
        if (c[0] - at_ref[k]).abs() > 1e-9 * (c[0].abs() + at_ref[k].abs()) + 1e-300 {
            return Err(what(format!("{name}'s p_0 {} is not its value at ref_c {} (the file was edited?)", c[0], at_ref[k])));
        }
        coefficients[k] = c.clone();
        std_err[k] = match t.std_err.get(*name) {
            Some(s) if s.len() == c.len() => s.iter().map(|x| x.filter(|v| v.is_finite() && *v >= 0.0)).collect(),
            Some(s) => return Err(what(format!("std_err of {name} has {} entries, its coefficients {}", s.len(), c.len()))),
            None => vec![None; c.len()],
        };
    }
    Ok(TemperatureModel { ref_c: t.ref_c, order: t.order, range_c: t.range_c, coefficients, std_err })
}
