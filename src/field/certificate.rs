//! The numbers of a calibration certificate (the page lays them out on one page): meta,
//! reference, profile and its table time, both triads' coefficients ± standard error,
//! the quality summary, the QC of an applied check run, and this calibration's
//! uncertainty against the ISCWSA MWD tool model's sensor terms, as ratios.
//!
//! The ratios (1σ against 1σ, per corrected axis) are [`crate::base::iscwsa`]'s. A ratio
//! well below 1 says the calibration supports the error model its clients assume; near
//! or above 1, the profile or the noise do not.

use crate::base::error::Result;
use crate::base::iscwsa::{ErrorModelRatios, ERROR_MODEL};
use crate::base::limits::Limits;
use crate::base::params::{Sensor, PARAM_NAMES};
use crate::base::units::FieldUnit;
use crate::calibrate::report::DipSource;
use crate::field::apply::{ApplyReport, Reference, TableErrors};
use crate::field::calfile::{lab_units, Calibration, LabUnits, TriadFile, UnitOptions};
use serde::Serialize;
use std::collections::BTreeMap;

/// One coefficient ± its standard error.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Coefficient {
    pub name: String,
    pub value: f64,
    pub std_err: Option<f64>,
    /// `field/raw`, `raw` or `deg`.
    pub unit: &'static str,
}

/// One triad on the certificate.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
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
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct ProfileTime {
    pub profile: Option<String>,
    pub orientations: Option<usize>,
    pub table_time_s: Option<f64>,
    /// `meta` (recorded) or how it was computed.
    pub source: String,
}

/// The QC of an applied check run.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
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
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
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
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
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
    /// The calibration's verdict and its reasons; a `fail` is in the certificate's title.
    pub verdict: crate::calibrate::verdict::Verdict,
    /// `Calibration certificate`, or `Calibration certificate — FAILED` for a `fail`.
    pub title: String,
    pub qc: Option<QcSummary>,
    /// The terms the ratios are against, in words.
    pub error_model: &'static str,
    /// This module's ISCWSA error model (its sensor terms beside Rev5's) and what it
    /// gives on a stated reference well; `None` where the triads' units are unknown.
    pub module_error_model: Option<crate::field::well::reference::OnReferenceWell>,
    pub notes: Vec<String>,
}

fn triad(t: &TriadFile, unit: FieldUnit) -> TriadCertificate {
    let error_model = t.sensor_terms(&unit);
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

fn profile_time(cal: &Calibration, notes: &mut Vec<String>) -> ProfileTime {
    let profile = cal.meta.get("profile").cloned();
    if let Some(t) = cal.meta_number("table_time_s") {
        return ProfileTime { profile, orientations: None, table_time_s: Some(t), source: "meta".into() };
    }
    let name = profile.as_deref().map(|p| p.trim().to_ascii_lowercase());
    let dip = cal.dip_used_deg.or_else(|| cal.meta_number("dip"));
    if let (Some(name @ ("dual" | "common")), Some(dip)) = (name.as_deref(), dip) {
        let timing = crate::profile::Timing {
            dwell_s: cal.meta_number("dwell_s").unwrap_or(30.0),
            move_rate_deg_s: cal.meta_number("move_rate_deg_s").unwrap_or(10.0),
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
pub fn certificate(cal: &Calibration, applied: Option<&ApplyReport>, o: &UnitOptions) -> Result<Certificate> {
    let LabUnits { lab_field, units, mut notes } = lab_units(cal, o)?;
    let mut triads = Vec::new();
    for (t, unit) in cal.triads().zip(units) {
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
    let module_error_model = crate::field::well::model::ErrorModel::from_calibration(cal, None, o)
        .and_then(|m| crate::field::well::reference::on_well1(&m))
        .map_err(|e| notes.push(format!("no error model of this module: {e}")))
        .ok();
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
        title: match cal.verdict.status {
            crate::calibrate::verdict::Status::Fail => "Calibration certificate — FAILED: not fit for use".into(),
            _ => "Calibration certificate".into(),
        },
        verdict: cal.verdict.clone(),
        qc,
        error_model: ERROR_MODEL,
        module_error_model,
        notes,
    })
}
