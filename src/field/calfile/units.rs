//! The units a calibration's triads are in (what one field unit is in nT or m/s²): given,
//! in the file's meta, or inferred — a normalized magnetometer from the lab's World
//! Magnetic Model field where the lab's place and date are known — and a triad's
//! uncertainty against the ISCWSA sensor terms in those units.

use super::{Calibration, TriadFile};
use crate::base::dip::FieldAt;
use crate::base::error::Result;
use crate::base::iscwsa::{error_model_ratios, ErrorModelRatios};
use crate::base::params::Sensor;
use crate::base::units::{self, FieldUnit};
use crate::field::apply::Place;
use nalgebra::Matrix3;
use serde::Deserialize;

/// What the units need beyond the file (the certificate's and the error model's options).
#[derive(Debug, Clone, Default, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(default)]
pub struct UnitOptions {
    pub g_units: Option<String>,
    pub h_units: Option<String>,
    /// The lab's place and date: its World Magnetic Model field gives a normalized
    /// magnetometer's unit (default: meta `lat`, `lon`, `date`, `height`).
    pub lab: Option<Place>,
}

impl Calibration {
    /// A number the meta records (`dwell_s`, `height` …), where it is one.
    pub fn meta_number(&self, key: &str) -> Option<f64> {
        self.meta.get(key).and_then(|v| v.trim().parse::<f64>().ok()).filter(|x| x.is_finite())
    }
}

/// The lab's place: the options', else the meta's `lat`, `lon`, `date` (and `height`).
fn lab_place(cal: &Calibration, o: &UnitOptions) -> Option<Place> {
    o.lab.clone().or_else(|| {
        let lat = crate::base::dip::parse_angle(cal.meta.get("lat")?, crate::base::error::Parameter::Lat).ok()?;
        let lon = crate::base::dip::parse_angle(cal.meta.get("lon")?, crate::base::error::Parameter::Lon).ok()?;
        Some(Place { lat_deg: lat, lon_deg: lon, height_m: cal.meta_number("height").unwrap_or(0.0), date: cal.meta.get("date")?.clone() })
    })
}

/// The lab's field (where its place is known), each triad's unit, and what was assumed.
pub struct LabUnits {
    pub lab_field: Option<FieldAt>,
    /// Per triad of the calibration, in its order.
    pub units: Vec<FieldUnit>,
    pub notes: Vec<String>,
}

/// The units of every triad of `cal`: the options', the meta's, else inferred.
pub fn lab_units(cal: &Calibration, o: &UnitOptions) -> Result<LabUnits> {
    let mut notes = Vec::new();
    let lab_field = match lab_place(cal, o) {
        Some(p) => match crate::base::dip::field_at(p.lat_deg, p.lon_deg, p.height_m, &p.date) {
            Ok(f) => Some(f),
            Err(e) if o.lab.is_some() => return Err(e),
            Err(e) => {
                notes.push(format!("the lab's field from meta lat/lon/date: {e}"));
                None
            }
        },
        None => None,
    };
    let mut out = Vec::new();
    for t in cal.triads() {
        let key = format!("{}_units", t.sensor.letter());
        let given = match t.sensor {
            Sensor::Accelerometer => o.g_units.as_deref(),
            Sensor::Magnetometer => o.h_units.as_deref(),
        };
        let unit =
            units::resolve(t.sensor, t.field, given, cal.meta.get(&key).map(String::as_str), lab_field.as_ref().map(|f| f.total_field_nt))?;
        if let Some(n) = unit.note.clone().filter(|_| unit.source.assumed()) {
            notes.push(n);
        }
        out.push(unit);
    }
    Ok(LabUnits { lab_field, units: out, notes })
}

impl TriadFile {
    /// This triad's uncertainty against the ISCWSA sensor terms, in `unit`: the biases'
    /// covariance the file's (raw units), else from their standard errors.
    pub fn sensor_terms(&self, unit: &FieldUnit) -> ErrorModelRatios {
        let bias_cov: Option<Matrix3<f64>> = match &self.covariance {
            Some(c) => Some(c.fixed_view::<3, 3>(6, 6).into_owned()),
            None => {
                let s: Vec<Option<f64>> = ["b_x", "b_y", "b_z"].iter().map(|k| self.se(k)).collect();
                s.iter()
                    .all(Option::is_some)
                    .then(|| Matrix3::from_diagonal(&nalgebra::Vector3::from_fn(|i, _| s[i].unwrap_or(0.0).powi(2))))
            }
        };
        error_model_ratios(self.sensor, &self.cal, bias_cov, ["m_xx", "m_yy", "m_zz"].map(|n| self.se(n)), unit)
    }
}
