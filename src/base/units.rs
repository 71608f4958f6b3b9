//! What one unit of a calibrated triad's field is in SI: nanotesla for the magnetometer,
//! m/s² for the accelerometer.
//!
//! A calibration scales each triad to its `field` F in whatever unit the user calibrated
//! with (1 = normalized, 9.80665 m/s², 48 500 nT, 48.5 µT …); the file does not say which.
//! The unit is, in this order: what the user says (`--h-units`, `--g-units`), the
//! calibration's `meta` (`h_units`, `g_units`), or inferred from F:
//! - magnetometer: 1000 ≤ F ≤ 100 000 → nT, 10 ≤ F ≤ 100 → µT (the Earth's field is
//!   22 000–67 000 nT); anything else (a normalized F = 1 among them) is unknown;
//! - accelerometer: 9.7 ≤ F ≤ 9.9 → m/s², F = 1 → 1 g = 9.80665 m/s² (a normalized
//!   accelerometer reads the lab's gravity as 1, within 0.3 % of standard gravity).
//!
//! An inferred unit always says so in its `note`, so a wrong guess shows next to the
//! numbers it changes.

use crate::base::error::{Error, Parameter, Result};
use crate::base::params::Sensor;
use serde::Serialize;

/// Standard gravity (m/s²).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// How a triad's unit was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "lowercase")]
pub enum UnitSource {
    /// Given by the user (`--h-units`, the page's field).
    Given,
    /// The calibration's meta (`h_units`, `g_units`).
    Meta,
    /// Inferred from the triad's field.
    Inferred,
    /// Not known: the check is made in field units.
    Unknown,
}

impl UnitSource {
    /// Whether nobody said the unit (inferred, or unknown).
    pub fn assumed(self) -> bool {
        matches!(self, UnitSource::Inferred | UnitSource::Unknown)
    }
}

impl std::fmt::Display for UnitSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            UnitSource::Given => "given",
            UnitSource::Meta => "meta",
            UnitSource::Inferred => "inferred",
            UnitSource::Unknown => "unknown",
        })
    }
}

/// The unit of one triad's corrected readings and of its `field`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct FieldUnit {
    /// `nT`, `µT`, `48500 nT`, `m/s²`, `g` … or `field units` when unknown.
    pub name: String,
    /// One unit in SI: nT (magnetometer) or m/s² (accelerometer); `None` when unknown.
    pub si: Option<f64>,
    /// Given, meta, inferred or unknown.
    pub source: UnitSource,
    /// How the unit was found, in words (always present for `inferred` and `unknown`).
    pub note: Option<String>,
}

impl FieldUnit {
    /// The SI unit this triad is converted to (`nT`, `m/s²`).
    pub fn si_name(sensor: Sensor) -> &'static str {
        match sensor {
            Sensor::Accelerometer => "m/s²",
            Sensor::Magnetometer => "nT",
        }
    }
}

/// A number with an optional unit (`48500`, `48500nT`, `48.5 uT`): the number and, for
/// a unit, its SI value (nT or m/s² per unit). `what` names the option in errors.
pub fn parse_quantity(text: &str, sensor: Sensor, what: Parameter) -> Result<(f64, Option<f64>)> {
    let t = text.trim();
    let split = t.find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E'))).unwrap_or(t.len());
    // an exponent's `e` must not swallow a unit that starts with e: there is none
    let (num, unit) = (t[..split].trim(), t[split..].trim());
    let x: f64 = if num.is_empty() && !unit.is_empty() {
        1.0
    } else {
        num.parse().map_err(|_| {
            Error::input(what.clone(), format!("cannot read {t:?} as a number (with an optional unit: {})", examples(sensor)))
        })?
    };
    if !x.is_finite() {
        return Err(Error::input(what.clone(), format!("{t:?} is not a finite number")));
    }
    if unit.is_empty() {
        return Ok((x, None));
    }
    let si = unit_si(unit, sensor).ok_or_else(|| {
        if num.is_empty() {
            Error::input(what.clone(), format!("cannot read {t:?} as a number (with an optional unit: {})", examples(sensor)))
        } else {
            Error::input(what.clone(), format!("unknown unit {unit:?} in {t:?}: use {}", examples(sensor)))
        }
    })?;
    Ok((x, Some(si)))
}

fn examples(sensor: Sensor) -> &'static str {
    match sensor {
        Sensor::Magnetometer => "nT, uT (µT), mT, gauss, e.g. 48500nT",
        Sensor::Accelerometer => "m/s2, g, mg, e.g. 9.80665m/s2",
    }
}

/// SI value of a unit name (case matters only for `mT` vs `MT`, which nobody writes).
fn unit_si(unit: &str, sensor: Sensor) -> Option<f64> {
    let u = unit.replace(['²', '^'], "2").replace(['µ', 'μ'], "u");
    match sensor {
        Sensor::Magnetometer => match u.to_ascii_lowercase().as_str() {
            "nt" => Some(1.0),
            "ut" => Some(1e3),
            "mt" => Some(1e6),
            "t" => Some(1e9),
            "gauss" | "gs" => Some(1e5),
            "mgauss" | "mgs" => Some(1e2),
            _ => None,
        },
        Sensor::Accelerometer => match u.to_ascii_lowercase().as_str() {
            "m/s2" | "m/s/s" | "ms-2" => Some(1.0),
            "g" | "g0" | "gn" => Some(STANDARD_GRAVITY),
            "mg" => Some(STANDARD_GRAVITY * 1e-3),
            "cm/s2" | "gal" => Some(1e-2),
            _ => None,
        },
    }
}

/// The unit of one unit of a triad's field: `48500nT` means "one unit is 48 500 nT"
/// (a normalized calibration made at a 48 500 nT lab), `nT` means nanotesla.
pub fn parse_unit(text: &str, sensor: Sensor, what: Parameter) -> Result<f64> {
    let (x, si) = parse_quantity(text, sensor, what.clone())?;
    match si {
        Some(si) if x > 0.0 => Ok(x * si),
        Some(_) => Err(Error::input(what.clone(), format!("{text:?}: one unit must be a positive amount"))),
        None => Err(Error::input(what.clone(), format!("{text:?} has no unit: write e.g. {}", examples(sensor)))),
    }
}

fn describe(si: f64, sensor: Sensor) -> String {
    let named: &[(f64, &str)] = match sensor {
        Sensor::Magnetometer => &[(1.0, "nT"), (1e3, "µT"), (1e5, "gauss"), (1e6, "mT")],
        Sensor::Accelerometer => &[(1.0, "m/s²"), (STANDARD_GRAVITY, "g"), (STANDARD_GRAVITY * 1e-3, "mg")],
    };
    named
        .iter()
        .find(|(v, _)| (si - v).abs() <= 1e-12 * v)
        .map(|(_, n)| n.to_string())
        .unwrap_or_else(|| format!("{} {}", crate::base::units::short(si), FieldUnit::si_name(sensor)))
}

/// A number in few characters (`48500`, `9.81`, `1.2e-5`).
pub fn short(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e6 || x.abs() < 1e-3) {
        format!("{x:.4e}")
    } else {
        let s = format!("{x:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// The unit of a triad calibrated to `field`: the user's (`given`), the meta's, or
/// inferred from the field; `lab_nt`, where the caller knows the lab's field in nT
/// (the certificate, from the World Magnetic Model), makes a normalized magnetometer's
/// unit that field over F.
pub fn resolve(sensor: Sensor, field: f64, given: Option<&str>, meta: Option<&str>, lab_nt: Option<f64>) -> Result<FieldUnit> {
    let flag = match sensor {
        Sensor::Magnetometer => Parameter::HUnits,
        Sensor::Accelerometer => Parameter::GUnits,
    };
    if let Some(t) = given.filter(|t| !t.trim().is_empty()) {
        let si = parse_unit(t, sensor, flag)?;
        return Ok(FieldUnit { name: describe(si, sensor), si: Some(si), source: UnitSource::Given, note: None });
    }
    if let Some(t) = meta.filter(|t| !t.trim().is_empty()) {
        let si = parse_unit(t, sensor, Parameter::MetaUnits(sensor))?;
        return Ok(FieldUnit { name: describe(si, sensor), si: Some(si), source: UnitSource::Meta, note: None });
    }
    let inferred =
        |si: f64, why: String| FieldUnit { name: describe(si, sensor), si: Some(si), source: UnitSource::Inferred, note: Some(why) };
    let f = short(field);
    Ok(match sensor {
        Sensor::Magnetometer if (1000.0..=100_000.0).contains(&field) => {
            inferred(1.0, format!("nT inferred from the magnetometer's field {f} (give the magnetometer's unit if it is not nT)"))
        }
        Sensor::Magnetometer if (10.0..=100.0).contains(&field) => {
            inferred(1e3, format!("µT inferred from the magnetometer's field {f} (give the magnetometer's unit if it is not µT)"))
        }
        Sensor::Magnetometer => match lab_nt {
            Some(nt) if nt > 0.0 => inferred(
                nt / field,
                format!("one unit = {} nT: the lab's field from the World Magnetic Model over the calibration's field {f}", short(nt / field)),
            ),
            _ => FieldUnit {
                name: "field units".into(),
                si: None,
                source: UnitSource::Unknown,
                note: Some(format!(
                    "the magnetometer's unit is unknown (field {f}{}): give the magnetometer's unit, e.g. nT, or 48500nT for a calibration normalized at a 48 500 nT lab",
                    if field == 1.0 { ", normalized" } else { "" }
                )),
            },
        },
        Sensor::Accelerometer if (9.7..=9.9).contains(&field) => {
            inferred(1.0, format!("m/s² inferred from the accelerometer's field {f} (give the accelerometer's unit if it is not m/s²)"))
        }
        Sensor::Accelerometer if field == 1.0 => inferred(
            STANDARD_GRAVITY,
            "a normalized accelerometer (field 1) taken as 1 g = 9.80665 m/s² (the lab's gravity is within 0.3 % of it)".into(),
        ),
        Sensor::Accelerometer => FieldUnit {
            name: "field units".into(),
            si: None,
            source: UnitSource::Unknown,
            note: Some(format!("the accelerometer's unit is unknown (field {f}): give the accelerometer's unit, e.g. m/s2 or g")),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::UnitSource;

    #[test]
    fn unit_sources_write_their_json_words() {
        for s in [UnitSource::Given, UnitSource::Meta, UnitSource::Inferred, UnitSource::Unknown] {
            assert_eq!(serde_json::to_value(s).ok(), Some(serde_json::Value::from(s.to_string())));
        }
        assert!(UnitSource::Inferred.assumed() && !UnitSource::Meta.assumed());
    }
}
