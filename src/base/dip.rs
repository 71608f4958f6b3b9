//! Dip input: angle text (`61.8333`, `61°50'`, `61d50m`, `-35°30'15"`, `61 50`) and
//! latitude / longitude / date → dip with the World Magnetic Model.

use crate::base::error::{Error, Parameter, Result};
use serde::Serialize;
use world_magnetic_model::time::{Date, Month};
use world_magnetic_model::uom::si::angle::degree;
use world_magnetic_model::uom::si::f32::{Angle, Length};
use world_magnetic_model::uom::si::length::meter;
use world_magnetic_model::uom::si::magnetic_flux_density::nanotesla;
use world_magnetic_model::GeomagneticField;

/// Parses an angle in degrees: decimal (`61.8333`), degrees-minutes-seconds with
/// `°`/`d`, `'`/`m`/`′`, `"`/`s`/`″` (`61°50'`, `61d50m`, `61°50'30"`) or space-separated
/// (`61 50 30`); a leading `-` (or a trailing `S`) means south of the magnetic equator.
/// A decimal comma (`73,5`) is a decimal point, as in the CSV intake.
/// `what` names the parameter in the error.
pub fn parse_angle(text: &str, what: Parameter) -> Result<f64> {
    let t = text.trim();
    let bad = |why: &str| Error::input(what.clone(), format!("cannot read {t:?} as an angle: {why} (examples: 73, -35.5, 61°50', 61d50m)"));
    if t.is_empty() {
        return Err(bad("it is empty"));
    }
    if t.len() > 64 {
        return Err(bad("longer than 64 characters"));
    }
    let (t, south) = match t.strip_suffix(['S', 's']) {
        Some(rest) if !rest.trim_end().ends_with(['d', 'D']) => (rest.trim_end(), true),
        _ => match t.strip_suffix(['N', 'n']) {
            Some(rest) => (rest.trim_end(), false),
            None => (t, false),
        },
    };
    let (neg, body) = match t.strip_prefix(['-', '−']) {
        Some(rest) => (true, rest.trim_start()),
        None => (false, t.strip_prefix('+').unwrap_or(t).trim_start()),
    };
    // split into numeric fields at unit marks or whitespace
    let mut fields: Vec<(String, Option<char>)> = Vec::new();
    let mut cur = String::new();
    for ch in body.chars() {
        match ch {
            '0'..='9' | '.' => cur.push(ch),
            ',' => cur.push('.'),
            '°' | 'd' | 'D' | 'º' => fields.push((std::mem::take(&mut cur), Some('d'))),
            '\'' | '′' | 'm' | 'M' | '’' => fields.push((std::mem::take(&mut cur), Some('m'))),
            '"' | '″' | 's' | 'S' | '”' => fields.push((std::mem::take(&mut cur), Some('s'))),
            ' ' | '\t' => {
                if !cur.is_empty() {
                    fields.push((std::mem::take(&mut cur), None));
                }
            }
            _ => return Err(bad(&format!("unexpected character {ch:?}"))),
        }
    }
    if !cur.is_empty() {
        fields.push((cur, None));
    }
    if fields.is_empty() || fields.len() > 3 {
        return Err(bad("expected degrees, optionally minutes and seconds"));
    }
    let mut value = 0.0;
    for (i, (num, unit)) in fields.iter().enumerate() {
        let expected = ['d', 'm', 's'][i];
        if let Some(u) = unit {
            if *u != expected {
                return Err(bad("units must come in the order degrees, minutes, seconds"));
            }
        }
        if num.is_empty() {
            return Err(bad("a unit mark without a number"));
        }
        let x: f64 = num.parse().map_err(|_| bad(&format!("{num:?} is not a number")))?;
        if i > 0 && !(0.0..60.0).contains(&x) {
            return Err(bad("minutes and seconds must be in [0, 60)"));
        }
        if i > 0 && fields[i - 1].0.contains('.') {
            return Err(bad("only the last field may have a decimal point"));
        }
        value += x / [1.0, 60.0, 3600.0][i];
    }
    Ok(if neg ^ south { -value } else { value })
}

/// Parses a dip and checks it is in [−90°, 90°].
pub fn parse_dip(text: &str) -> Result<f64> {
    let d = parse_angle(text, Parameter::Dip)?;
    crate::base::validate::dip(d)?;
    Ok(d)
}

/// The Earth field at a place and date, from the World Magnetic Model.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct FieldAt {
    pub dip_deg: f64,
    pub dip_uncertainty_deg: f64,
    pub declination_deg: f64,
    pub total_field_nt: f64,
    pub horizontal_field_nt: f64,
    pub model: String,
    pub valid_from: String,
    pub valid_to: String,
    /// Blackout / caution zone near the magnetic poles, if any.
    pub warning: Option<String>,
}

/// Validity window of the bundled models.
pub const WMM_VALID: (&str, &str) = ("2020-01-01", "2029-12-31");

fn parse_date(text: &str) -> Result<Date> {
    let bad = || Error::input(Parameter::Date, format!("cannot read {text:?} as a date: use YYYY-MM-DD"));
    let parts: Vec<&str> = text.trim().split('-').collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let y: i32 = parts[0].parse().map_err(|_| bad())?;
    let m: u8 = parts[1].parse().map_err(|_| bad())?;
    let d: u8 = parts[2].parse().map_err(|_| bad())?;
    let month = Month::try_from(m).map_err(|_| bad())?;
    Date::from_calendar_date(y, month, d).map_err(|_| bad())
}

/// Dip and field at latitude / longitude (degrees, WGS 84), height above the ellipsoid
/// (m) and date (`YYYY-MM-DD`). A date outside the model's validity is an error that
/// gives the window.
pub fn field_at(lat_deg: f64, lon_deg: f64, height_m: f64, date: &str) -> Result<FieldAt> {
    if !lat_deg.is_finite() || !(-90.0..=90.0).contains(&lat_deg) {
        return Err(Error::input(Parameter::Latitude, format!("must be between -90° and 90°, got {lat_deg}")));
    }
    if !lon_deg.is_finite() || !(-180.0..=180.0).contains(&lon_deg) {
        return Err(Error::input(Parameter::Longitude, format!("must be between -180° and 180°, got {lon_deg}")));
    }
    if !height_m.is_finite() || !(-1000.0..=850_000.0).contains(&height_m) {
        return Err(Error::input(Parameter::Height, format!("must be between -1000 m and 850 km, got {height_m} m")));
    }
    let day = parse_date(date)?;
    let f = GeomagneticField::new(
        Length::new::<meter>(height_m as f32),
        Angle::new::<degree>(lat_deg as f32),
        Angle::new::<degree>(lon_deg as f32),
        day,
    )
    .map_err(|e| match e {
        world_magnetic_model::Error::DateOutsideOfValidityRange { min_date, max_date } => {
            Error::input(Parameter::Date, format!("{date} is outside the World Magnetic Model's validity ({min_date} to {max_date})"))
        }
        other => Error::input(Parameter::Location, other.to_string()),
    })?;
    let model = if day.year() >= 2025 { "WMM2025" } else { "WMM2020" };
    let (from, to) = if day.year() >= 2025 { ("2025-01-01", "2029-12-31") } else { ("2020-01-01", "2024-12-31") };
    Ok(FieldAt {
        dip_deg: f.inclination().get::<degree>() as f64,
        dip_uncertainty_deg: f.inclination_uncertainty().get::<degree>() as f64,
        declination_deg: f.declination().get::<degree>() as f64,
        total_field_nt: f.f().get::<nanotesla>() as f64,
        horizontal_field_nt: f.h().get::<nanotesla>() as f64,
        model: model.to_string(),
        valid_from: from.to_string(),
        valid_to: to.to_string(),
        warning: f.declination_warning().map(|w| format!("{w:?}")),
    })
}
