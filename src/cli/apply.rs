//! `drillcal apply CAL.json FILE.csv`: a calibration applied to later readings, with QC
//! against the reference field, as a table, JSON or CSV.

use super::io::{open_file, print, print_json, read_text, PlaceArgs};
use super::{Format, Formats};
use clap::builder::{PossibleValuesParser, TypedValueParser};
use drillcal::base::limits::Check;
use drillcal::base::limits::DEFAULT_LIMITS;
use drillcal::field::apply::{apply_parsed, ApplyOptions, ApplyReport};
use drillcal::field::correct::reference_model::ReferenceModel;
use drillcal::field::correct::Method;
use drillcal::field::well::witsml;
use drillcal::{base::dip, field::calfile};
use std::fmt::Write;

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Calibration file (the JSON of drillcal calibrate --format json)
    calibration: String,
    /// CSV of raw readings to correct (the same columns as for calibrate), or a WITSML 1.4.1.1 trajectory with rawData
    file: String,
    /// Reference total field: a number in nT (in field units when the magnetometer's unit is unknown), or with a unit: 48500nT, 48.5uT [default: the World Magnetic Model with --lat/--lon, else the calibration's own field]
    #[arg(long, allow_hyphen_values = true)]
    reference_field: Option<String>,
    /// Reference dip (degrees) [default: the World Magnetic Model with --lat/--lon, else the dip the calibration used]
    #[arg(long, allow_hyphen_values = true)]
    reference_dip: Option<String>,
    /// Reference gravity, in the accelerometer calibration's units [default: its field]
    #[arg(long)]
    reference_g: Option<f64>,
    /// Declination (degrees, east positive) for the true azimuths, azimuth_true_deg = azimuth + declination [default: the file's declination line or a WITSML file's magDeclUsed, else the World Magnetic Model with --lat/--lon]
    #[arg(long, allow_hyphen_values = true)]
    declination: Option<String>,
    #[command(flatten)]
    place: PlaceArgs,
    /// Acceptance limits: g as a fraction of G (or 3mg), b in nT (or 0.6% of the field), dip in degrees; off turns a check off
    #[arg(long, default_value = DEFAULT_LIMITS)]
    limits: String,
    /// The magnetometer calibration's unit: nT, uT, gauss, or one unit of a normalized calibration, e.g. 48500nT [default: meta h_units, else nT for a field of 1000–100000, µT for 10–100]
    #[arg(long)]
    h_units: Option<String>,
    /// The accelerometer calibration's unit: m/s2, g [default: meta g_units, else inferred from its field]
    #[arg(long)]
    g_units: Option<String>,
    /// Output format
    #[arg(long, value_parser = Formats(&[Format::Table, Format::Json, Format::Csv, Format::Witsml]), default_value = "table")]
    format: Format,
    /// Survey correction against the reference: axial (per shot, the axial field) or msa (per run, the magnetometer's residual errors) [default: none]
    #[arg(long, value_parser = PossibleValuesParser::new(["axial", "msa"]).try_map(|s| s.parse::<Method>()))]
    correct: Option<Method>,
    /// The reference's 1σ: f (nT, or a share of the field: 0.27%) and dip (degrees) common to a run, f_random and dip_random per shot; keys given override --reference's [default: f=130,dip=0.20,f_random=60,dip_random=0.08]
    #[arg(long, value_name = "KEY=VALUE,…")]
    reference_sigma: Option<String>,
    /// The reference model of the correction's σ, the OWSG magnitudes of its total field and dip terms (the table errormodel --reference reads): srgm, hdgm (needs --reference-sigma), ifr1, ifr2 [default: --reference-sigma's]
    #[arg(long, value_parser = PossibleValuesParser::new(["srgm", "hdgm", "ifr1", "ifr2"]).try_map(|s| s.parse::<ReferenceModel>()))]
    reference: Option<ReferenceModel>,
    /// A corrected azimuth whose 1σ exceeds this (degrees) is weak
    #[arg(long, default_value_t = drillcal::field::apply::correct::WEAK_AZIMUTH_DEG)]
    weak_azimuth: f64,
    /// MSA's drift allowance added to the calibration's standard errors: mbxy, mbz (nT), msxy, msz, and axial (nT), the drill string's field b_z absorbs
    #[arg(long, value_name = "KEY=VALUE,…", default_value = drillcal::field::correct::sigma::DEFAULT_MSA_DRIFT)]
    msa_drift: String,
}

pub fn run(a: Args) -> Result<(), String> {
    let cal = calfile::load(&read_text(&a.calibration)?).map_err(|x| format!("{}: {x}", a.calibration))?;
    let mut file = open_file(&a.file)?;
    let len = super::io::file_len(&file);
    let head = std::io::BufRead::fill_buf(&mut file).map_err(|x| format!("{}: {x}", a.file))?;
    // a WITSML survey: its readings, and its magDeclUsed as the declination where none is given
    let (parsed, witsml_declination) = if witsml::is_witsml(&String::from_utf8_lossy(head)) {
        let t = witsml::read(&read_text(&a.file)?).map_err(|x| format!("{}: {x}", a.file))?;
        let samples = witsml::samples_for(&t, &cal, a.g_units.as_deref(), a.h_units.as_deref()).map_err(|x| format!("{}: {x}", a.file))?;
        (drillcal::intake::Parsed { samples, warnings: Vec::new(), declination: None }, Some(t.declination_deg))
    } else {
        (drillcal::intake::read(file, len).map_err(|x| format!("{}: {x}", a.file))?, None)
    };
    let place = a.place.place()?;
    let o = ApplyOptions {
        reference_field: a.reference_field,
        reference_dip_deg: a
            .reference_dip
            .as_deref()
            .map(|d| dip::parse_angle(d, drillcal::base::error::Parameter::ReferenceDip))
            .transpose()
            .map_err(|x| x.to_string())?,
        reference_g: a.reference_g,
        place,
        limits: Some(drillcal::base::limits::LimitsGiven::Text(a.limits)),
        h_units: a.h_units,
        g_units: a.g_units,
        correct: a.correct,
        reference_sigma: a.reference_sigma.map(drillcal::field::correct::sigma::SizesGiven::Text),
        reference_model: a.reference,
        weak_azimuth_deg: Some(a.weak_azimuth),
        msa_drift: Some(drillcal::field::correct::sigma::SizesGiven::Text(a.msa_drift)),
        declination_deg: a
            .declination
            .as_deref()
            .map(|d| dip::parse_angle(d, drillcal::base::error::Parameter::Declination))
            .transpose()
            .map_err(|x| x.to_string())?,
        ..Default::default()
    };
    let applied = match witsml_declination {
        Some(d) => drillcal::field::apply::apply_witsml(&cal, &parsed.samples, &o, d),
        None => apply_parsed(&cal, parsed, &o),
    };
    let r = applied.map_err(|x| match x {
        drillcal::Error::Csv { .. } => format!("{}: {x}", a.file),
        other => super::io::error_line(&other),
    })?;
    match a.format {
        Format::Json => print_json(&r)?,
        Format::Csv => print(&r.csv()),
        Format::Witsml => {
            // true north where the World Magnetic Model gave the place's declination, else magnetic
            print(&witsml::write(&witsml::from_apply(&r, witsml::report_declination(&r)).map_err(|x| x.to_string())?))
        }
        _ => print(&(table(&r) + &super::correction::table(&r))), // table: the parser takes table, json, csv and witsml only
    }
    Ok(())
}

fn f(x: Option<f64>, p: usize) -> String {
    x.map(|v| format!("{v:.p$}")).unwrap_or_else(|| "—".into())
}

/// An angle in degrees, or `—`.
fn deg(x: Option<f64>, p: usize) -> String {
    x.map(|v| format!("{v:.p$}°")).unwrap_or_else(|| "—".into())
}

fn table(r: &ApplyReport) -> String {
    let mut o = String::new();
    if !r.meta.is_empty() {
        let m: Vec<String> = r.meta.iter().map(|(k, v)| format!("{k}={v}")).collect();
        let _ = writeln!(o, "calibration: {}", m.join(", "));
    }
    let q = &r.qc;
    let rf = &q.reference;
    let hu = &r.units.h_output;
    let nt = hu == "nT";
    let bp = if nt { 0 } else { 5 };
    let _ = writeln!(
        o,
        "reference: G {} ({}), field {} {hu} ({}), dip {} ({})",
        f(rf.g, 5),
        rf.g_source,
        f(rf.field, bp),
        rf.field_source,
        deg(rf.dip_deg, 3),
        rf.dip_source
    );
    if let Some(w) = &rf.wmm {
        let _ = writeln!(
            o,
            "  {} at {:.4}°, {:.4}°, {} m, {}: {:.0} nT, dip {:.3}°, declination {:.3}°",
            w.field.model,
            w.place.lat_deg,
            w.place.lon_deg,
            w.place.height_m,
            w.place.date,
            w.field.total_field_nt,
            w.field.dip_deg,
            w.field.declination_deg
        );
    }
    let l = &q.limits;
    let _ = writeln!(
        o,
        "limits: |ΔG| ≤ {}, |ΔB| ≤ {}, |Δdip| ≤ {}  ({})",
        l.g.map_or("off".into(), |g| format!("{g:.5} ({:.1} mG)", l.g_fraction.unwrap_or(0.0) * 1e3)),
        l.b.map_or("off".into(), |b| format!("{b:.bp$} {hu}")),
        l.dip_deg.map_or("off".into(), |d| format!("{d:.3}°")),
        l.text
    );
    let _ = writeln!(
        o,
        "{:>6} {:>7} {:>8} {:>7} {:>7} {:>9} {:>11} {:>8} {:>9} {:>10} {:>7}  result",
        "line",
        "inc",
        "azimuth",
        "GTF",
        "MTF",
        "Gtotal",
        format!("Btotal {}", if nt { "nT" } else { "" }).trim(),
        "dip",
        "ΔG",
        "ΔB",
        "Δdip"
    );
    for row in &r.rows {
        let result = if row.pass { "pass".to_string() } else { format!("FAIL {}", Check::join(&row.failed, ", ")) };
        let _ = writeln!(
            o,
            "{:>6} {:>7} {:>8} {:>7} {:>7} {:>9} {:>11} {:>8} {:>9} {:>10} {:>7}  {result}",
            row.line,
            f(row.inclination_deg, 2),
            f(row.azimuth_deg, 2),
            f(row.toolface_gravity_deg, 1),
            f(row.toolface_magnetic_deg, 1),
            f(row.g_total, 5),
            f(row.b_total, if nt { 0 } else { 5 }),
            f(row.dip_deg, 3),
            f(row.g_total_diff, 5),
            f(row.b_total_diff, if nt { 0 } else { 5 }),
            f(row.dip_diff_deg, 3),
        );
    }
    if let Some(t) = &r.table_errors {
        let _ = writeln!(
            o,
            "vs table: inclination rms {} (max {}), azimuth rms {} (max {}), tool face rms {} (max {})",
            deg(t.inclination_rms_deg, 3),
            deg(t.inclination_max_deg, 3),
            deg(t.azimuth_rms_deg, 3),
            deg(t.azimuth_max_deg, 3),
            deg(t.toolface_rms_deg, 3),
            deg(t.toolface_max_deg, 3)
        );
    }
    let fb = &q.failed_by;
    let lines: Vec<String> = q.failed_lines.iter().take(30).map(usize::to_string).collect();
    let _ = writeln!(
        o,
        "QC {}: {} of {} rows pass{}",
        if q.pass { "PASS" } else { "FAIL" },
        q.rows_passed,
        q.rows_passed + q.rows_failed,
        if q.pass {
            String::new()
        } else {
            format!(
                "; failed lines {}{} (Gtotal {}, Btotal {}, dip {})",
                lines.join(", "),
                if q.failed_lines.len() > 30 { " …" } else { "" },
                fb.g_total,
                fb.b_total,
                fb.dip
            )
        }
    );
    for n in &r.notes {
        let _ = writeln!(o, "note: {n}{}", super::io::hint(n));
    }
    for w in &r.warnings {
        let _ = writeln!(o, "{}", super::io::warning_line(w));
    }
    o
}
