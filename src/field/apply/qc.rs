//! The reference a survey is checked against and the acceptance limits, in the units
//! the check is made in: nanotesla for the magnetometer whenever its unit is known, the
//! calibration's field units otherwise; gravity always relative to G.

use super::ApplyOptions;
use crate::base::error::{Error, Parameter, Result};
use crate::base::limits::{BLimit, Limits};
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

/// Where a reference figure came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub enum Source {
    /// Given by the user.
    #[serde(rename = "user")]
    User,
    /// The World Magnetic Model at the survey's place and date.
    #[serde(rename = "WMM")]
    Wmm,
    /// The calibration's own field or dip (a check in the same lab).
    #[serde(rename = "calibration")]
    Calibration,
    /// No such figure: the check is not made.
    #[serde(rename = "none")]
    Missing,
}

impl Source {
    /// The word the JSON and the CSV write.
    pub fn word(self) -> &'static str {
        match self {
            Source::User => "user",
            Source::Wmm => "WMM",
            Source::Calibration => "calibration",
            Source::Missing => "none",
        }
    }
}

impl std::fmt::Display for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.word())
    }
}

/// The declination apply turns magnetic azimuths into true ones with (east positive:
/// true = magnetic + declination).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Declination {
    pub deg: f64,
    pub source: DeclinationSource,
}

/// Where the declination came from: the user's wins over the file's (a CSV header line or a
/// WITSML survey's `magDeclUsed`), which wins over the World Magnetic Model's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub enum DeclinationSource {
    /// Given by the user (`--declination`, the page's field).
    #[serde(rename = "user")]
    User,
    /// The survey file's `declination` header line.
    #[serde(rename = "header")]
    Header,
    /// The World Magnetic Model at the survey's place and date.
    #[serde(rename = "WMM")]
    Wmm,
    /// The WITSML trajectory's `magDeclUsed` (the declination the survey was reported with).
    #[serde(rename = "WITSML")]
    Witsml,
}

impl DeclinationSource {
    /// The word the JSON and the CSV write.
    pub fn word(self) -> &'static str {
        match self {
            DeclinationSource::User => "user",
            DeclinationSource::Header => "header",
            DeclinationSource::Wmm => "WMM",
            DeclinationSource::Witsml => "WITSML",
        }
    }
    /// The source a word names (the CSV's header line read back).
    pub fn from_word(word: &str) -> Option<Self> {
        [DeclinationSource::User, DeclinationSource::Header, DeclinationSource::Wmm, DeclinationSource::Witsml]
            .into_iter()
            .find(|s| s.word() == word)
    }
}

/// The declination: the user's, else the survey file's header line (`header`: its line
/// and text) or a WITSML survey's `magDeclUsed` (`witsml`, degrees), else the World Magnetic
/// Model's at the reference's place; `None` without any.
pub fn declination(
    given: Option<f64>,
    header: Option<&(usize, String)>,
    witsml: Option<f64>,
    r: &Reference,
) -> Result<Option<Declination>> {
    let check = |d: f64, e: Error| if d.is_finite() && (-180.0..=180.0).contains(&d) { Ok(d) } else { Err(e) };
    if let Some(d) = given {
        let d = check(d, Error::input(Parameter::Declination, format!("must be between -180° and 180°, got {d}")))?;
        return Ok(Some(Declination { deg: d, source: DeclinationSource::User }));
    }
    if let Some((line, text)) = header {
        let bad = || Error::csv(*line, Some(2), Some("declination"), format!("cannot read {text:?} as a declination in degrees"));
        let d = crate::base::dip::parse_angle(text, Parameter::Declination).map_err(|_| bad())?;
        return Ok(Some(Declination { deg: check(d, bad())?, source: DeclinationSource::Header }));
    }
    if let Some(d) = witsml {
        let d = check(
            d,
            Error::input(Parameter::Declination, format!("the WITSML file's magDeclUsed must be between -180° and 180°, got {d}")),
        )?;
        return Ok(Some(Declination { deg: d, source: DeclinationSource::Witsml }));
    }
    Ok(r.wmm.as_ref().map(|w| Declination { deg: w.field.declination_deg, source: DeclinationSource::Wmm }))
}

/// What each row is checked against.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Reference {
    /// Gravity G, in the accelerometer's units.
    pub g: Option<f64>,
    /// User or calibration (the field the accelerometer was calibrated to).
    pub g_source: Source,
    /// Total magnetic field, in `field_units`.
    pub field: Option<f64>,
    /// `nT` or `field units`.
    pub field_units: String,
    /// User, WMM, calibration (the field the magnetometer was calibrated to) or none.
    pub field_source: Source,
    pub dip_deg: Option<f64>,
    /// User, WMM, calibration (the dip the calibration used) or none.
    pub dip_source: Source,
    pub wmm: Option<WmmReference>,
    /// Why the field is missing although a magnetometer is there.
    #[serde(skip)]
    pub field_missing: Option<String>,
}

/// The reference: the user's figures, else the World Magnetic Model at `o.place`, else
/// the calibration's own field and dip (a check run in the same lab).
pub fn reference(cal: &Calibration, o: &ApplyOptions, h_unit: Option<&FieldUnit>) -> Result<Reference> {
    let g_field = cal.accelerometer.as_ref().map(|t| t.field);
    let (g, g_source) = match (o.reference_g, g_field) {
        (_, None) => (None, Source::Missing),
        (Some(x), Some(_)) => {
            crate::base::validate::field_modulus(x, Parameter::ReferenceG)?;
            (Some(x), Source::User)
        }
        (None, Some(f)) => (Some(f), Source::Calibration),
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
        (None, _) => (None, Source::Missing),
        (Some(_), Some(text)) => match units::parse_quantity(text, Sensor::Magnetometer, Parameter::ReferenceField)? {
            (x, None) => (Some(x), Source::User),
            (x, Some(x_si)) => match si {
                Some(_) => (Some(x * x_si), Source::User),
                None => return Err(Error::input(Parameter::ReferenceField, unknown(format!("{text:?}")))),
            },
        },
        (Some(t), None) => match (&wmm, si) {
            (Some(w), Some(_)) => (Some(w.field.total_field_nt), Source::Wmm),
            (Some(w), None) => {
                field_missing = Some(unknown(format!("the World Magnetic Model's field {:.0} nT", w.field.total_field_nt)));
                (None, Source::Missing)
            }
            (None, _) => (Some(t.field * si.unwrap_or(1.0)), Source::Calibration),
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
            crate::base::validate::dip(d)
                .map_err(|_| Error::input(Parameter::ReferenceDip, format!("must be between -90° and 90°, got {d}")))?;
            (Some(d), Source::User)
        }
        (None, Some(w), _) => (Some(w.field.dip_deg), Source::Wmm),
        (None, None, Some(d)) => (Some(d), Source::Calibration),
        (None, None, None) => (None, Source::Missing),
    };
    let both = cal.accelerometer.is_some() && cal.magnetometer.is_some();
    Ok(Reference {
        g,
        g_source,
        field,
        field_units: if si.is_some() { "nT".into() } else { "field units".into() },
        field_source,
        dip_deg: if both { dip_deg } else { None },
        dip_source: if both { dip_source } else { Source::Missing },
        wmm,
        field_missing,
    })
}

/// The limits in the units of the check; refuses a Btotal limit that cannot mean what it
/// says (nT on a calibration of unknown unit, or a limit of 5 % of the field or more).
pub fn limits(spec: &Limits<BLimit>, r: &Reference, h_unit: Option<&FieldUnit>) -> Result<Limits> {
    let si = h_unit.and_then(|u| u.si);
    let units_note = || h_unit.and_then(|u| u.note.clone()).unwrap_or_default();
    let b = match (spec.b, h_unit) {
        (None, _) | (_, None) => None,
        (Some(b), Some(_)) => {
            let Some(field) = r.field else {
                return Err(Error::input(
                    Parameter::LimitsB,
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
                        Parameter::LimitsB,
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
                    Parameter::LimitsB,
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
        g_fraction: spec.g_fraction.filter(|_| r.g.is_some()),
        g: spec.g_fraction.zip(r.g).map(|(f, g)| f * g),
        b,
        b_units: r.field_units.clone(),
        dip_deg: spec.dip_deg.filter(|_| r.dip_deg.is_some()),
        text: spec.text.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::Source;

    #[test]
    fn sources_write_their_json_words() {
        for s in [Source::User, Source::Wmm, Source::Calibration, Source::Missing] {
            assert_eq!(serde_json::to_value(s).ok(), Some(serde_json::Value::from(s.word())));
            assert_eq!(s.to_string(), s.word());
        }
    }
}
