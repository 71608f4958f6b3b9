//! The numbers of a calibration certificate (the page lays them out on one page): meta,
//! reference, profile and its table time, both triads' coefficients ± standard error,
//! the quality summary, the QC of an applied check run, and this calibration's
//! uncertainty against the ISCWSA MWD tool model's sensor terms, as ratios.
//!
//! Ratios (1σ against 1σ), per corrected axis x, y, z:
//! - bias: `√(A·Σ_b·Aᵀ)_ii` (Σ_b the biases' covariance in raw units, A = R·M, so the
//!   bias error as the corrected reading sees it, in field units) times the SI value of
//!   one field unit ([`crate::base::units`]), over 0.004 m/s² (accelerometer) or 70 nT
//!   (magnetometer);
//! - scale: the relative standard error `σ(m_ii)/m_ii` of M's diagonal, over 0.0005
//!   (accelerometer) or 0.0016 (magnetometer).
//!
//! A ratio well below 1 says the calibration supports the error model its clients
//! assume; near or above 1, the profile or the noise do not. Without the field's unit
//! the bias ratios are `None` and a note says why: they are never guessed.

use crate::base::error::Result;
use crate::base::model::TriadCal;
use crate::base::params::{Sensor, PARAM_NAMES};
use crate::base::units::{self, FieldUnit};
use crate::calibrate::report::DipSource;
use crate::field::apply::{ApplyReport, Limits, Place, Reference, TableErrors};
use crate::field::calfile::{Calibration, TriadFile};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// ISCWSA MWD sensor terms (1σ): accelerometer bias (m/s²) and scale factor.
pub const ISCWSA_ACC_BIAS_MS2: f64 = 0.004;
pub const ISCWSA_ACC_SCALE: f64 = 0.0005;
/// ISCWSA MWD sensor terms (1σ): magnetometer bias (nT) and scale factor.
pub const ISCWSA_MAG_BIAS_NT: f64 = 70.0;
pub const ISCWSA_MAG_SCALE: f64 = 0.0016;

/// What the certificate needs beyond the file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct CertificateOptions {
    pub g_units: Option<String>,
    pub h_units: Option<String>,
    /// The lab's place and date: its World Magnetic Model field gives a normalized
    /// magnetometer's unit (default: meta `lat`, `lon`, `date`, `height`).
    pub lab: Option<Place>,
}

/// One coefficient ± its standard error.
#[derive(Debug, Clone, Serialize)]
pub struct Coefficient {
    pub name: String,
    pub value: f64,
    pub std_err: Option<f64>,
    /// `field/raw`, `raw` or `deg`.
    pub unit: &'static str,
}

/// A triad's uncertainty against the error model's terms.
#[derive(Debug, Clone, Serialize)]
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

/// One triad on the certificate.
#[derive(Debug, Clone, Serialize)]
pub struct TriadCertificate {
    pub sensor: Sensor,
    pub axes: String,
    pub field: f64,
    pub unit: FieldUnit,
    pub coefficients: Vec<Coefficient>,
    pub residual_rms: Option<f64>,
    pub noise_estimate: Option<f64>,
    pub condition_number_scaled: Option<f64>,
    pub unobservable: Vec<String>,
    /// `[ref_c, order, range low, range high]` of a temperature model.
    pub temperature: Option<[f64; 4]>,
    pub error_model: ErrorModelRatios,
}

/// The profile used and its table time.
#[derive(Debug, Clone, Serialize)]
pub struct ProfileTime {
    pub profile: Option<String>,
    pub orientations: Option<usize>,
    pub table_time_s: Option<f64>,
    /// `meta` (recorded) or how it was computed.
    pub source: String,
}

/// The QC of an applied check run.
#[derive(Debug, Clone, Serialize)]
pub struct QcSummary {
    pub reference: Reference,
    pub limits: Limits,
    pub rows: usize,
    pub rows_passed: usize,
    pub rows_failed: usize,
    /// The first 50.
    pub failed_lines: Vec<usize>,
    pub pass: bool,
    pub table_errors: Option<TableErrors>,
}

/// The figures of the calibration's own quality report that a certificate shows.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct QualitySummary {
    pub dip_mean_deg: Option<f64>,
    pub dip_std_deg: Option<f64>,
    pub g_modulus_error_rms: Option<f64>,
    pub h_modulus_error_rms: Option<f64>,
    pub roll_inclination_spread_deg_max: Option<f64>,
    pub inclination_error_rms_deg: Option<f64>,
    pub toolface_error_rms_deg: Option<f64>,
    pub azimuth_error_rms_deg: Option<f64>,
}

impl From<&crate::calibrate::quality::Quality> for QualitySummary {
    fn from(q: &crate::calibrate::quality::Quality) -> Self {
        QualitySummary {
            dip_mean_deg: q.dip_mean_deg,
            dip_std_deg: q.dip_std_deg,
            g_modulus_error_rms: q.g_modulus_error_rms,
            h_modulus_error_rms: q.h_modulus_error_rms,
            roll_inclination_spread_deg_max: q.roll_inclination_spread_deg_max,
            inclination_error_rms_deg: q.inclination_error_rms_deg,
            toolface_error_rms_deg: q.toolface_error_rms_deg,
            azimuth_error_rms_deg: q.azimuth_error_rms_deg,
        }
    }
}

/// Everything the certificate shows that is computation.
#[derive(Debug, Clone, Serialize)]
pub struct Certificate {
    pub meta: BTreeMap<String, String>,
    pub schema: &'static str,
    /// `drillcal <version> (<commit>)`.
    pub generated_by: String,
    pub steps_run: Vec<crate::base::params::Step>,
    pub rows: Option<usize>,
    pub dip_used_deg: Option<f64>,
    pub dip_source: DipSource,
    /// The World Magnetic Model at the lab, where its place and date are known.
    pub lab_field: Option<crate::base::dip::FieldAt>,
    pub profile: ProfileTime,
    pub triads: Vec<TriadCertificate>,
    pub quality: QualitySummary,
    pub warnings: Vec<String>,
    pub qc: Option<QcSummary>,
    /// The terms the ratios are against, in words.
    pub error_model: &'static str,
    pub notes: Vec<String>,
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

fn triad(t: &TriadFile, unit: FieldUnit) -> TriadCertificate {
    // the biases' covariance (raw units): the file's, else its standard errors
    let bias_cov: Option<Matrix3<f64>> = match &t.covariance {
        Some(c) => Some(c.fixed_view::<3, 3>(6, 6).into_owned()),
        None => {
            let s: Vec<Option<f64>> = ["b_x", "b_y", "b_z"].iter().map(|k| t.se(k)).collect();
            s.iter().all(Option::is_some).then(|| Matrix3::from_diagonal(&nalgebra::Vector3::from_fn(|i, _| s[i].unwrap_or(0.0).powi(2))))
        }
    };
    let error_model = error_model_ratios(t.sensor, &t.cal, bias_cov, ["m_xx", "m_yy", "m_zz"].map(|n| t.se(n)), &unit);
    let p = t.cal.params();
    let coefficients = PARAM_NAMES
        .iter()
        .enumerate()
        .map(|(k, n)| match k {
            0..=5 => Coefficient { name: n.to_string(), value: p[k], std_err: t.se(n), unit: "field/raw" },
            6..=8 => Coefficient { name: n.to_string(), value: p[k], std_err: t.se(n), unit: "raw" },
            _ => {
                let name = format!("{n}_deg");
                Coefficient { std_err: t.se(&name), name, value: p[k].to_degrees(), unit: "deg" }
            }
        })
        .collect();
    TriadCertificate {
        sensor: t.sensor,
        axes: t.axes.to_string(),
        field: t.field,
        coefficients,
        residual_rms: t.residual_rms(),
        noise_estimate: t.noise(),
        condition_number_scaled: t.condition_number_scaled(),
        unobservable: t.file.unobservable.clone(),
        temperature: t.temperature.as_ref().map(|m| [m.ref_c, m.order as f64, m.range_c[0], m.range_c[1]]),
        error_model,
        unit,
    }
}

fn meta_number(cal: &Calibration, key: &str) -> Option<f64> {
    cal.meta.get(key).and_then(|v| v.trim().parse::<f64>().ok()).filter(|x| x.is_finite())
}

/// The lab's place: the options', else the meta's `lat`, `lon`, `date` (and `height`).
fn lab_place(cal: &Calibration, o: &CertificateOptions) -> Option<Place> {
    o.lab.clone().or_else(|| {
        let lat = crate::base::dip::parse_angle(cal.meta.get("lat")?, "lat").ok()?;
        let lon = crate::base::dip::parse_angle(cal.meta.get("lon")?, "lon").ok()?;
        Some(Place { lat_deg: lat, lon_deg: lon, height_m: meta_number(cal, "height").unwrap_or(0.0), date: cal.meta.get("date")?.clone() })
    })
}

fn profile_time(cal: &Calibration, notes: &mut Vec<String>) -> ProfileTime {
    let profile = cal.meta.get("profile").cloned();
    if let Some(t) = meta_number(cal, "table_time_s") {
        return ProfileTime { profile, orientations: None, table_time_s: Some(t), source: "meta".into() };
    }
    let name = profile.as_deref().map(|p| p.trim().to_ascii_lowercase());
    let dip = cal.dip_used_deg.or_else(|| meta_number(cal, "dip"));
    if let (Some(name @ ("dual" | "common")), Some(dip)) = (name.as_deref(), dip) {
        let timing = crate::profile::Timing {
            dwell_s: meta_number(cal, "dwell_s").unwrap_or(30.0),
            move_rate_deg_s: meta_number(cal, "move_rate_deg_s").unwrap_or(10.0),
            ..Default::default()
        };
        match crate::profile::Profile::new(dip, &timing) {
            Ok(p) => {
                let (n, s) = if name == "dual" { (p.times.dual_count, p.times.dual_s) } else { (p.times.common_count, p.times.common_s) };
                return ProfileTime {
                    profile,
                    orientations: Some(n),
                    table_time_s: Some(s),
                    source: format!(
                        "computed: the {name} profile at dip {dip:.2}°, {} s dwell, {} °/s",
                        timing.dwell_s, timing.move_rate_deg_s
                    ),
                };
            }
            Err(e) => notes.push(format!("table time not computed: {e}")),
        }
    }
    ProfileTime {
        profile,
        orientations: None,
        table_time_s: None,
        source: "not recorded (meta table_time_s, or profile dual/common)".into(),
    }
}

/// The certificate's numbers for a calibration and, optionally, a check run applied with it.
pub fn certificate(cal: &Calibration, applied: Option<&ApplyReport>, o: &CertificateOptions) -> Result<Certificate> {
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
    let mut triads = Vec::new();
    for t in cal.triads() {
        let key = format!("{}_units", t.sensor.letter());
        let given = match t.sensor {
            Sensor::Accelerometer => o.g_units.as_deref(),
            Sensor::Magnetometer => o.h_units.as_deref(),
        };
        let unit =
            units::resolve(t.sensor, t.field, given, cal.meta.get(&key).map(String::as_str), lab_field.as_ref().map(|f| f.total_field_nt))?;
        if let Some(n) = unit.note.clone().filter(|_| unit.source != "given" && unit.source != "meta") {
            notes.push(n);
        }
        if t.covariance.is_none() {
            notes.push(format!("{}: no covariance in the file: the bias ratios use the standard errors alone", t.sensor));
        }
        triads.push(triad(t, unit));
    }
    let qc = applied.map(|r| QcSummary {
        reference: r.qc.reference.clone(),
        limits: r.qc.limits.clone(),
        rows: r.rows.len(),
        rows_passed: r.qc.rows_passed,
        rows_failed: r.qc.rows_failed,
        failed_lines: r.qc.failed_lines.iter().take(50).copied().collect(),
        pass: r.qc.pass,
        table_errors: r.table_errors.clone(),
    });
    Ok(Certificate {
        meta: cal.meta.clone(),
        schema: crate::calibrate::SCHEMA,
        generated_by: format!("drillcal {} ({})", crate::build::VERSION, crate::build::COMMIT),
        steps_run: cal.steps_run.clone(),
        rows: (cal.rows > 0).then_some(cal.rows),
        dip_used_deg: cal.dip_used_deg,
        dip_source: cal.dip_source,
        lab_field,
        profile: profile_time(cal, &mut notes),
        triads,
        quality: QualitySummary::from(&cal.quality),
        warnings: cal.warnings.iter().map(|w| w.to_string()).collect(),
        qc,
        error_model: ERROR_MODEL,
        notes,
    })
}
