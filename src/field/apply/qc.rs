//! The reference a survey is checked against and the acceptance limits, in the units
//! the check is made in: nanotesla for the magnetometer whenever its unit is known, the
//! calibration's field units otherwise; gravity always relative to G.

use super::ApplyOptions;
use crate::base::error::{Error, Result};
use crate::base::limits::{BLimit, LimitSpec};
use crate::base::params::Sensor;
use crate::base::units::{self, FieldUnit};
use crate::field::calfile::Calibration;
use serde::{Deserialize, Serialize};

/// Where a survey was taken, for the World Magnetic Model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Place {
    pub lat_deg: f64,
    pub lon_deg: f64,
    #[serde(default)]
    pub height_m: f64,
    /// `YYYY-MM-DD`.
    pub date: String,
}

/// The World Magnetic Model's figures used as the reference.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct WmmReference {
    #[serde(flatten)]
    pub place: Place,
    #[serde(flatten)]
    pub field: crate::base::dip::FieldAt,
}

/// What each row is checked against.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Reference {
    /// Gravity G, in the accelerometer's units.
    pub g: Option<f64>,
    /// `user` or `calibration` (the field the accelerometer was calibrated to).
    pub g_source: &'static str,
    /// Total magnetic field, in `field_units`.
    pub field: Option<f64>,
    /// `nT` or `field units`.
    pub field_units: String,
    /// `user`, `WMM`, `calibration` (the field the magnetometer was calibrated to) or `none`.
    pub field_source: &'static str,
    pub dip_deg: Option<f64>,
    /// `user`, `WMM`, `calibration` (the dip the calibration used) or `none`.
    pub dip_source: &'static str,
    pub wmm: Option<WmmReference>,
    /// Why the field is missing although a magnetometer is there.
    #[serde(skip)]
    pub field_missing: Option<String>,
}

/// The acceptance limits in the units of the check.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Limits {
    /// |g_total − G| limit as a fraction of G; `None`: not checked.
    pub g_fraction: Option<f64>,
    /// The same in the accelerometer's units.
    pub g: Option<f64>,
    /// |b_total − field| limit, in `b_units`.
    pub b: Option<f64>,
    pub b_units: String,
    pub dip_deg: Option<f64>,
    /// The limits as given (`g=0.003,b=300,dip=0.25`).
    pub text: String,
}

/// The reference: the user's figures, else the World Magnetic Model at `o.place`, else
/// the calibration's own field and dip (a check run in the same lab).
pub fn reference(cal: &Calibration, o: &ApplyOptions, h_unit: Option<&FieldUnit>) -> Result<Reference> {
    let g_field = cal.accelerometer.as_ref().map(|t| t.field);
    let (g, g_source) = match (o.reference_g, g_field) {
        (_, None) => (None, "none"),
        (Some(x), Some(_)) => {
            crate::base::validate::field_modulus(x, "reference-g")?;
            (Some(x), "user")
        }
        (None, Some(f)) => (Some(f), "calibration"),
    };
    let wmm = match &o.place {
        Some(p) => Some(WmmReference { place: p.clone(), field: crate::base::dip::field_at(p.lat_deg, p.lon_deg, p.height_m, &p.date)? }),
        None => None,
    };
    let si = h_unit.and_then(|u| u.si);
    let unknown = |what: String| {
        format!(
            "{what} is in nT, but {}",
            h_unit.and_then(|u| u.note.clone()).unwrap_or_else(|| "the magnetometer's unit is unknown".into())
        )
    };
    let mut field_missing = None;
    let (field, field_source) = match (cal.magnetometer.as_ref(), &o.reference_field) {
        (None, _) => (None, "none"),
        (Some(_), Some(text)) => match units::parse_quantity(text, Sensor::Magnetometer, "reference-field")? {
            (x, None) => (Some(x), "user"),
            (x, Some(x_si)) => match si {
                Some(_) => (Some(x * x_si), "user"),
                None => return Err(Error::input("reference-field", unknown(format!("{text:?}")))),
            },
        },
        (Some(t), None) => match (&wmm, si) {
            (Some(w), Some(_)) => (Some(w.field.total_field_nt), "WMM"),
            (Some(w), None) => {
                field_missing = Some(unknown(format!("the World Magnetic Model's field {:.0} nT", w.field.total_field_nt)));
                (None, "none")
            }
            (None, _) => (Some(t.field * si.unwrap_or(1.0)), "calibration"),
        },
    };
    // the calibration's own dip: the one it was given, else its calibrated rows' mean — not
    // the estimate step 3 took from the frames before alignment (a misalignment moves that)
    let own_dip = match cal.dip_source {
        crate::calibrate::report::DipSource::RowMean => cal.quality.dip_mean_deg.or(cal.dip_used_deg),
        _ => cal.dip_used_deg,
    };
    let (dip_deg, dip_source) = match (o.reference_dip_deg, &wmm, own_dip) {
        (Some(d), _, _) => {
            crate::base::validate::dip(d).map_err(|_| Error::input("reference-dip", format!("must be between -90° and 90°, got {d}")))?;
            (Some(d), "user")
        }
        (None, Some(w), _) => (Some(w.field.dip_deg), "WMM"),
        (None, None, Some(d)) => (Some(d), "calibration"),
        (None, None, None) => (None, "none"),
    };
    let both = cal.accelerometer.is_some() && cal.magnetometer.is_some();
    Ok(Reference {
        g,
        g_source,
        field,
        field_units: if si.is_some() { "nT".into() } else { "field units".into() },
        field_source,
        dip_deg: if both { dip_deg } else { None },
        dip_source: if both { dip_source } else { "none" },
        wmm,
        field_missing,
    })
}

/// The limits in the units of the check; refuses a Btotal limit that cannot mean what it
/// says (nT on a calibration of unknown unit, or a limit of 5 % of the field or more).
pub fn limits(spec: &LimitSpec, r: &Reference, h_unit: Option<&FieldUnit>) -> Result<Limits> {
    let si = h_unit.and_then(|u| u.si);
    let units_note = || h_unit.and_then(|u| u.note.clone()).unwrap_or_default();
    let b = match (spec.b, h_unit) {
        (None, _) | (_, None) => None,
        (Some(b), Some(_)) => {
            let Some(field) = r.field else {
                return Err(Error::input(
                    "limits b",
                    format!(
                        "{}; give the reference field in the calibration's units, or turn the Btotal check off",
                        r.field_missing.clone().unwrap_or_else(|| "no reference field".into())
                    ),
                ));
            };
            let x = match (b, si) {
                (BLimit::Fraction(f), _) => f * field,
                (BLimit::Plain(x), _) | (BLimit::Nt(x), Some(_)) => x,
                (BLimit::Nt(x), None) => {
                    return Err(Error::input(
                        "limits b",
                        format!("{x} nT cannot be checked: {}; or give b as a share of the field (b=0.6%)", units_note()),
                    ));
                }
            };
            if x >= 0.05 * field {
                let why = if si.is_none() {
                    format!(
                        "{}. A bare b is then in field units; give b as a share of the field (b=0.6%) or in field units (b=0.006)",
                        units_note()
                    )
                } else {
                    "the usual limit is 300 nT".into()
                };
                return Err(Error::input(
                    "limits b",
                    format!(
                        "{} {} is {:.0} % of the reference field {}: it checks nothing; {why}",
                        units::short(x),
                        r.field_units,
                        100.0 * x / field,
                        units::short(field)
                    ),
                ));
            }
            Some(x)
        }
    };
    Ok(Limits {
        g_fraction: spec.g.filter(|_| r.g.is_some()),
        g: spec.g.zip(r.g).map(|(f, g)| f * g),
        b,
        b_units: r.field_units.clone(),
        dip_deg: spec.dip_deg.filter(|_| r.dip_deg.is_some()),
        text: spec.text.clone(),
    })
}
