//! Two calibrations of one module compared parameter by parameter: the change, its
//! standard error `√(se_old² + se_new²)` (the two calibrations' noise is independent),
//! `z = change / se`, flagged where |z| > 3 — drift measured in the module's own
//! uncertainty.

use crate::base::error::{Error, Result};
use crate::base::geometry::wrap_deg;
use crate::base::params::{Sensor, PARAM_NAMES, SF_NAMES};
use crate::field::calfile::{Calibration, TriadFile};
use serde::Serialize;
use std::collections::BTreeMap;

/// |z| above which a change is flagged.
pub const Z_FLAG: f64 = 3.0;

/// One parameter's change.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Parameter {
    pub sensor: Sensor,
    /// `m_xx` … `b_z`, `phi_deg` …, and temperature coefficients as `m_xx_t1` (per °C).
    pub name: String,
    pub old: f64,
    pub new: f64,
    /// `new − old` (angles wrapped to ±180°).
    pub diff: f64,
    /// `√(se_old² + se_new²)`; `None` where either calibration has no standard error.
    pub se: Option<f64>,
    pub z: Option<f64>,
    pub flagged: bool,
}

/// Two calibrations of one module compared: each parameter's change in its own uncertainty.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct CalibrationChange {
    pub old_meta: BTreeMap<String, String>,
    pub new_meta: BTreeMap<String, String>,
    pub parameters: Vec<Parameter>,
    /// Parameters with a z, and those flagged.
    pub compared: usize,
    pub flagged: usize,
    pub max_abs_z: Option<f64>,
    pub z_flag: f64,
    pub notes: Vec<String>,
}

fn refuse(message: String) -> Error {
    Error::input(crate::base::error::Parameter::Compare, message)
}

/// Refuses triads whose numbers do not mean the same thing.
fn comparable(a: &TriadFile, b: &TriadFile) -> Result<()> {
    let s = a.sensor;
    if a.axes != b.axes {
        return Err(refuse(format!(
            "the {s} axis mappings differ ({} and {}): the raw columns mean different things, so m and the biases are not comparable; calibrate both with the same --{}-axes",
            a.axes,
            b.axes,
            s.letter()
        )));
    }
    if (a.field - b.field).abs() > 1e-9 * a.field.max(b.field) {
        return Err(refuse(format!(
            "the {s} calibrations are scaled to different fields ({} and {}): their m differ by that ratio; calibrate both with the same --{} (or compare at one field)",
            a.field,
            b.field,
            s.letter()
        )));
    }
    if let (Some(x), Some(y)) = (&a.temperature, &b.temperature) {
        if x.ref_c != y.ref_c {
            return Err(refuse(format!(
                "the {s} temperature models have different reference temperatures ({} °C and {} °C): their coefficients are not comparable",
                x.ref_c, y.ref_c
            )));
        }
    }
    Ok(())
}

fn parameter(sensor: Sensor, name: String, old: f64, new: f64, se: (Option<f64>, Option<f64>), angle: bool) -> Parameter {
    let diff = if angle { wrap_deg(new - old, 360.0) } else { new - old };
    let se = se.0.zip(se.1).map(|(a, b)| a.hypot(b)).filter(|s| *s > 0.0 && s.is_finite());
    let z = se.map(|s| diff / s);
    Parameter { sensor, name, old, new, diff, se, z, flagged: z.is_some_and(|z| z.abs() > Z_FLAG) }
}

/// Compares every parameter of the triads both calibrations have (see the module docs).
pub fn compare(old: &Calibration, new: &Calibration) -> Result<CalibrationChange> {
    let mut parameters = Vec::new();
    let mut notes = Vec::new();
    for sensor in Sensor::BOTH {
        let (a, b) = match (old.triad(sensor), new.triad(sensor)) {
            (Some(a), Some(b)) => (a, b),
            (None, None) => continue,
            (a, _) => {
                notes.push(format!("only the {} calibration has a {sensor}: not compared", if a.is_some() { "old" } else { "new" }));
                continue;
            }
        };
        comparable(a, b)?;
        let (pa, pb) = (a.cal.params(), b.cal.params());
        for (k, name) in PARAM_NAMES.iter().enumerate() {
            let angle = k >= 9;
            let key = if angle { format!("{name}_deg") } else { name.to_string() };
            let (x, y) = if angle { (pa[k].to_degrees(), pb[k].to_degrees()) } else { (pa[k], pb[k]) };
            let p = parameter(sensor, key.clone(), x, y, (a.se(&key), b.se(&key)), angle);
            if p.se.is_none() {
                notes.push(format!(
                    "{sensor} {key}: no standard error in {}",
                    if a.se(&key).is_none() { "the old calibration" } else { "the new one" }
                ));
            }
            parameters.push(p);
        }
        match (&a.temperature, &b.temperature) {
            (Some(x), Some(y)) => {
                for (k, name) in SF_NAMES.iter().enumerate() {
                    for j in 1..=x.order.min(y.order) {
                        let (Some(&cx), Some(&cy)) = (x.coefficients[k].get(j), y.coefficients[k].get(j)) else { continue };
                        let se = (x.std_err[k].get(j).copied().flatten(), y.std_err[k].get(j).copied().flatten());
                        parameters.push(parameter(sensor, format!("{name}_t{j}"), cx, cy, se, false));
                    }
                }
                if x.order != y.order {
                    notes.push(format!("{sensor}: temperature models of order {} and {}: coefficients compared up to order {}", x.order, y.order, x.order.min(y.order)));
                }
            }
            (None, None) => {}
            (x, _) => notes.push(format!(
                "{sensor}: only the {} calibration has a temperature model: its m and biases are at its reference temperature, the other's at the calibration's own",
                if x.is_some() { "old" } else { "new" }
            )),
        }
    }
    if parameters.is_empty() {
        return Err(refuse("the two calibrations have no triad in common".into()));
    }
    let zs: Vec<f64> = parameters.iter().filter_map(|p| p.z).collect();
    Ok(CalibrationChange {
        old_meta: old.meta.clone(),
        new_meta: new.meta.clone(),
        compared: zs.len(),
        flagged: parameters.iter().filter(|p| p.flagged).count(),
        max_abs_z: zs.iter().map(|z| z.abs()).fold(None, |m: Option<f64>, z| Some(m.map_or(z, |m| m.max(z)))),
        z_flag: Z_FLAG,
        parameters,
        notes,
    })
}
