//! `drillcal errormodel CAL.json [--previous OLD.json] [--reference R] [--correction C]
//! [--msa REPORT.json]`: the ISCWSA MWD Rev5 model with this module's sensor terms, or,
//! with a reference model or a correction, the OWSG model of that family with them
//! (docs/MODEL.md §9.2), as a table, JSON or IPM text.

use super::io::{print, print_json, read_text};
use super::{Format, Formats};
use clap::builder::{PossibleValuesParser, TypedValueParser};
use drillcal::field::calfile;
use drillcal::field::calfile::UnitOptions;
use drillcal::field::correct::reference_model::ReferenceModel;
use drillcal::field::correct::Method;
use drillcal::field::well::family::{self, MsaTerms};
use drillcal::field::well::iscwsa_json;
use drillcal::field::well::model::ErrorModel;
use std::fmt::Write;

#[derive(clap::Args)]
pub struct Args {
    /// Calibration file (the JSON of drillcal calibrate --format json)
    calibration: String,
    /// An earlier calibration of the same module: the change since then is the drift allowance [default: none, "bench only"]
    #[arg(long)]
    previous: Option<String>,
    /// The magnetometer calibration's unit: nT, uT, gauss, or one unit of a normalized calibration, e.g. 48500nT [default: meta h_units, else inferred from its field]
    #[arg(long)]
    h_units: Option<String>,
    /// The accelerometer calibration's unit: m/s2, g [default: meta g_units, else inferred from its field]
    #[arg(long)]
    g_units: Option<String>,
    /// The reference model of the survey: srgm, hdgm, ifr1, ifr2; gives the OWSG model of that family [default: with --correction or --msa, the MSA report's, else srgm; without them, the ISCWSA MWD Rev5 model]
    #[arg(long, value_parser = PossibleValuesParser::new(["srgm", "hdgm", "ifr1", "ifr2"]).try_map(|s| s.parse::<ReferenceModel>()))]
    reference: Option<ReferenceModel>,
    /// The survey's correction: none, axial (the family's axial-corrected terms take the module's values) or msa (with --msa) [default: none, or msa with --msa]
    #[arg(long, value_parser = PossibleValuesParser::new(["none", "axial", "msa"]))]
    correction: Option<String>,
    /// The survey's MSA report (drillcal apply --correct msa --format json): each magnetometer term its run resolved takes the posterior σ
    #[arg(long, value_name = "REPORT.json")]
    msa: Option<String>,
    /// Output format
    #[arg(long, value_parser = Formats(&[Format::Table, Format::Json, Format::Ipm]), default_value = "table")]
    format: Format,
}

pub fn run(a: Args) -> Result<(), String> {
    let load = |p: &str| calfile::load(&read_text(p)?).map_err(|x| format!("{p}: {x}"));
    let cal_text = read_text(&a.calibration)?;
    let cal = calfile::load(&cal_text).map_err(|x| format!("{}: {x}", a.calibration))?;
    let previous = a.previous.as_deref().map(load).transpose()?;
    let o = UnitOptions { g_units: a.g_units, h_units: a.h_units, lab: None };
    let msa = a.msa.as_deref().map(|p| MsaTerms::from_report(&read_text(p)?).map_err(|x| format!("{p}: {x}"))).transpose()?;
    let correction = match (a.correction.as_deref(), &msa) {
        (Some("axial"), _) => Some(Method::Axial),
        (Some("msa"), _) | (None, Some(_)) => Some(Method::Msa),
        _ => None,
    };
    let family = a.reference.is_some() || a.correction.is_some() || msa.is_some();
    let mut m = if family {
        let reference = a.reference.or(msa.as_ref().and_then(|r| r.reference_model)).unwrap_or(ReferenceModel::Srgm);
        family::module_model(&cal, previous.as_ref(), &o, reference, correction, msa.as_ref()).map(|(m, _)| m)
    } else {
        ErrorModel::from_calibration(&cal, previous.as_ref(), &o)
    }
    .map_err(|x| super::io::error_line(&x))?;
    // the model is made from the calibration file: ISCWSA's origin names it and its SHA-256
    m.origin = Some(iscwsa_json::file_origin(&a.calibration, cal_text.as_bytes()));
    match a.format {
        Format::Json => print_json(&drillcal::field::well::library::model_json(&m))?,
        Format::Ipm => print(&m.to_ipm().map_err(|x| super::io::error_line(&x))?),
        _ => print(&table(&m)), // table: the parser takes table, json and ipm only
    }
    Ok(())
}

fn table(m: &ErrorModel) -> String {
    let mut o = format!("{}\n", m.short_name);
    let _ = writeln!(
        o,
        "{:<10} {:<9} {:>12} {:<7} {:<4} {:>12} {:>12} {:>12}",
        "term", "weighting", "value", "units", "prop", "se", "drift", "Rev5"
    );
    for (t, s) in m.terms.iter().zip(&m.measured) {
        let (se, drift, rev5) = match s {
            Some(s) => (format!("{:.4e}", s.se), format!("{:.4e}", s.drift), format!("{}", s.rev5)),
            None => ("—".into(), "—".into(), "(Rev5)".into()),
        };
        let _ = writeln!(
            o,
            "{:<10} {:<9} {:>12} {:<7} {:<4} {:>12} {:>12} {:>12}",
            t.code,
            t.weighting.name(),
            format!("{:.5}", t.magnitude),
            t.unit.text(),
            t.propagation.letter(),
            se,
            drift,
            rev5
        );
    }
    for n in &m.notes {
        let _ = writeln!(o, "note: {n}");
    }
    o
}
