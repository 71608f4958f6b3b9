//! The three-step body-frame calibration and its report (docs/MODEL.md §3).
//!
//! [`calibrate`] runs named steps in order:
//! 1. [`sensor_frame`]: scale factors, misalignments and biases from the field modulus;
//! 2. [`z_align`]: φ, θ from roll groups;
//! 3. [`x_align`]: ψ from tool faces (needs table angles);
//! 4. [`relative`]: with both triads, the dip checks and, without table angles, the
//!    magnetometer aligned to the accelerometer;
//! 5. [`axis_check`]: mirrored or permuted triads (needs table angles);
//! 6. [`report`]: uncertainties ([`uncertainty`]), quality figures ([`quality`]).

pub mod axis_check;
pub mod corrected;
pub mod ellipsoid;
pub mod expected;
pub mod fit;
pub mod outliers;
pub mod quality;
pub mod relative;
pub mod report;
pub mod sensor_frame;
pub mod temperature;
pub mod uncertainty;
pub mod x_align;
pub mod z_align;

use crate::base::error::Result;
use crate::base::samples::Samples;
pub use crate::base::warning::Warning;
pub use relative::Relative;
pub use report::{NamedCovariance, Report, TriadReport, SCHEMA};

/// Calibration options (`drillcal calibrate`, the page's Calibrate view).
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(default)]
pub struct Options {
    /// The user's dip (degrees); if none, the mean of (24) over the rows.
    pub dip_deg: Option<f64>,
    /// Field moduli F (1 = normalized).
    pub g: f64,
    pub h: f64,
    pub g_axes: Option<String>,
    pub h_axes: Option<String>,
    /// Include the corrected CSV in the result.
    pub corrected_csv: bool,
    /// What the user says about the run (module serial, operator, place, date, profile …),
    /// copied into the report's `meta`.
    pub meta: std::collections::BTreeMap<String, String>,
    /// Order of the temperature polynomials (0–3); `None`: chosen from the data.
    pub temp_order: Option<usize>,
    /// Reference temperature T_ref (°C) of the polynomials.
    pub temp_ref_c: f64,
    /// Leave suspected gross errors out of the fit, or keep them.
    pub outliers: outliers::OutlierMode,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            dip_deg: None,
            g: 1.0,
            h: 1.0,
            g_axes: None,
            h_axes: None,
            corrected_csv: false,
            meta: Default::default(),
            temp_order: None,
            temp_ref_c: 25.0,
            outliers: outliers::OutlierMode::Exclude,
        }
    }
}

impl Options {
    fn validate(&self) -> Result<()> {
        crate::base::validate::field_modulus(self.g, "g")?;
        crate::base::validate::field_modulus(self.h, "h")?;
        if let Some(d) = self.dip_deg {
            crate::base::validate::dip(d)?;
        }
        if !self.temp_ref_c.is_finite() || self.temp_ref_c.abs() > 1000.0 {
            return Err(crate::Error::input("temperature reference", format!("must be a temperature in °C, got {}", self.temp_ref_c)));
        }
        Ok(())
    }
}

/// Parses CSV text and calibrates it; the intake's warnings come first.
pub fn calibrate_csv(text: &str, o: &Options) -> Result<Report> {
    calibrate_parsed(crate::intake::parse(text)?, o)
}

/// Reads CSV from `r` (a file of `len` bytes, 0 if unknown, streamed) and calibrates it;
/// the intake's warnings come first.
pub fn calibrate_reader<R: std::io::Read>(r: R, len: usize, o: &Options) -> Result<Report> {
    calibrate_parsed(crate::intake::read(r, len)?, o)
}

fn calibrate_parsed(p: crate::intake::Parsed, o: &Options) -> Result<Report> {
    let mut r = calibrate(&p.samples, o)?;
    r.warnings.splice(0..0, p.warnings);
    Ok(r)
}

/// Calibrates parsed samples: the steps, repeated without suspected gross errors, then
/// the report over every row.
pub fn calibrate(s: &Samples, o: &Options) -> Result<Report> {
    o.validate()?;
    let (fit, outcome) = outliers::fit_robust(s, o)?;
    Ok(report::build(fit, s, outcome))
}
