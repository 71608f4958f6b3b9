//! The ISCWSA MWD tool model's sensor terms (SPE 67616; the Rev5 term set's magnitudes)
//! and a triad's calibration uncertainty against them, as ratios (docs/MODEL.md §7):
//! - bias: `√(A·Σ_b·Aᵀ)_ii` (Σ_b the biases' covariance in raw units, A = R·M, so the
//!   bias error as the corrected reading sees it, in field units) times the SI value of
//!   one field unit ([`crate::base::units`]), over 0.004 m/s² (accelerometer) or 70 nT
//!   (magnetometer);
//! - scale: the relative standard error `σ(m_ii)/m_ii` of M's diagonal, over 0.0005
//!   (accelerometer) or 0.0016 (magnetometer).
//!
//! The certificate prints them, the verdict holds a calibration to them, and the module's
//! own error model takes its sensor terms from them. Without the field's unit the bias
//! figures are `None`: they are never guessed.

use crate::base::model::TriadCal;
use crate::base::params::Sensor;
use crate::base::units::{self, FieldUnit};
use nalgebra::Matrix3;
use serde::Serialize;

/// ISCWSA MWD sensor terms (1σ): accelerometer bias (m/s²) and scale factor.
pub const ISCWSA_ACC_BIAS_MS2: f64 = 0.004;
pub const ISCWSA_ACC_SCALE: f64 = 0.0005;
/// ISCWSA MWD sensor terms (1σ): magnetometer bias (nT) and scale factor.
pub const ISCWSA_MAG_BIAS_NT: f64 = 70.0;
pub const ISCWSA_MAG_SCALE: f64 = 0.0016;

/// A triad's uncertainty against the error model's terms.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct ErrorModelRatios {
    /// `m/s²` or `nT`.
    pub si_unit: &'static str,
    /// Per corrected axis x, y, z: the calibration's bias 1σ in `si_unit`.
    pub bias_std: [Option<f64>; 3],
    pub bias_term: f64,
    pub bias_ratio: [Option<f64>; 3],
    pub bias_ratio_max: Option<f64>,
    /// Per axis: σ(m_ii)/m_ii.
    pub scale_std: [Option<f64>; 3],
    pub scale_term: f64,
    pub scale_ratio: [Option<f64>; 3],
    pub scale_ratio_max: Option<f64>,
    /// How the bias was converted, in words.
    pub conversion: String,
}

/// The error model, as printed.
pub const ERROR_MODEL: &str =
    "ISCWSA MWD tool model sensor terms (1σ): accelerometer bias 0.004 m/s², scale factor 0.0005; magnetometer bias 70 nT, scale factor 0.0016";

fn ratio(x: Option<f64>, term: f64) -> Option<f64> {
    x.map(|x| x / term)
}

fn max3(v: &[Option<f64>; 3]) -> Option<f64> {
    v.iter().flatten().copied().fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))))
}

/// A triad's uncertainty against the ISCWSA MWD terms: `bias_cov` the biases' covariance
/// (raw units), `scale_se` the standard errors of m_xx, m_yy, m_zz (the ratios of the
/// module docs). The certificate and the calibration's verdict both use it.
pub fn error_model_ratios(
    sensor: Sensor,
    cal: &TriadCal,
    bias_cov: Option<Matrix3<f64>>,
    scale_se: [Option<f64>; 3],
    unit: &FieldUnit,
) -> ErrorModelRatios {
    let (si_unit, bias_term, scale_term) = match sensor {
        Sensor::Accelerometer => ("m/s²", ISCWSA_ACC_BIAS_MS2, ISCWSA_ACC_SCALE),
        Sensor::Magnetometer => ("nT", ISCWSA_MAG_BIAS_NT, ISCWSA_MAG_SCALE),
    };
    let a = cal.a_matrix();
    let in_field = bias_cov.map(|c| a * c * a.transpose());
    let bias_std: [Option<f64>; 3] = std::array::from_fn(|i| in_field.zip(unit.si).map(|(c, si)| c[(i, i)].max(0.0).sqrt() * si));
    let scale_std: [Option<f64>; 3] = std::array::from_fn(|i| scale_se[i].map(|s| s / cal.m[[0, 3, 5][i]]));
    let conversion = match unit.si {
        Some(si) => format!(
            "bias σ per corrected axis = √(A·Σ_b·Aᵀ)ᵢᵢ in field units × {} {si_unit} per field unit ({}, {})",
            units::short(si),
            unit.name,
            unit.source
        ),
        None => format!("no bias ratio: {}", unit.note.clone().unwrap_or_else(|| "the field's unit is unknown".into())),
    };
    let bias_ratio = bias_std.map(|x| ratio(x, bias_term));
    let scale_ratio = scale_std.map(|x| ratio(x, scale_term));
    ErrorModelRatios {
        si_unit,
        bias_std,
        bias_term,
        bias_ratio_max: max3(&bias_ratio),
        bias_ratio,
        scale_std,
        scale_term,
        scale_ratio_max: max3(&scale_ratio),
        scale_ratio,
        conversion,
    }
}
