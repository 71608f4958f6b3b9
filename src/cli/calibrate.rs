//! `drillcal calibrate FILE.csv`: the three steps, as a table or JSON.

use super::io::{open_file, print, print_json, warning_line, write_file};
use super::Format;
use drillcal::base::axes::AxisMap;
use drillcal::base::dip;
use drillcal::base::error::Parameter;
use drillcal::calibrate::outliers::OutlierMode;
use drillcal::calibrate::{self, Options, Report};
use std::fmt::Write;

#[derive(clap::Args)]
pub struct Args {
    /// CSV of raw readings (docs/FORMATS.md)
    file: String,
    /// Magnetic dip δ (degrees) for the X-axis step of the magnetometer [default: the mean of (24) over the rows]
    #[arg(long, allow_hyphen_values = true)]
    dip: Option<String>,
    /// Gravity modulus G in the units of the file (1 = normalized)
    #[arg(long, default_value_t = 1.0)]
    g: f64,
    /// Earth-field modulus H in the units of the file (1 = normalized)
    #[arg(long, default_value_t = 1.0)]
    h: f64,
    /// Accelerometer axis mapping: the signed raw column of body x, y, z (e.g. -X-Y-Z) [default: +X+Y+Z]
    #[arg(long, allow_hyphen_values = true)]
    g_axes: Option<String>,
    /// Magnetometer axis mapping (e.g. +X-Z+Y) [default: +X+Y+Z]
    #[arg(long, allow_hyphen_values = true)]
    h_axes: Option<String>,
    /// Output format
    #[arg(long, value_parser = super::TABLE_JSON, default_value = "table")]
    format: Format,
    /// Also write the corrected readings to this CSV
    #[arg(long, value_name = "OUT.csv")]
    corrected: Option<String>,
    /// Order of the temperature polynomials of the sensor frame: 0 to 3, or auto (with a temperature column)
    #[arg(long, default_value = "auto", value_parser = temp_order)]
    temp_order: TempOrder,
    /// Reference temperature T_ref (°C) of the polynomials
    #[arg(long, default_value_t = 25.0, allow_negative_numbers = true)]
    temp_ref: f64,
    /// Suspected gross errors (residuals beyond 5 robust σ, more in long files): leave them out of the fit, keep them (named), or do not test the rows (off)
    #[arg(long, value_enum, default_value_t = Outliers::Exclude)]
    outliers: Outliers,
    /// Field acceptance limits the verdict holds the module's own residuals to (at half of each), as for apply: g as a fraction of G, b in nT (field units where the unit is unknown, or 0.6% of the field), dip in degrees; off turns a check off
    #[arg(long, default_value = drillcal::base::limits::DEFAULT_LIMITS)]
    limits: String,
    /// About the run, into the calibration file's `meta` (repeatable): module=SN123, operator=…, place=…, date=…, profile=…
    #[arg(long, value_name = "KEY=VALUE", value_parser = key_value)]
    meta: Vec<(String, String)>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Outliers {
    Exclude,
    Keep,
    Off,
}

#[derive(Clone, Copy)]
struct TempOrder(Option<usize>);

fn temp_order(s: &str) -> Result<TempOrder, String> {
    match s {
        "auto" => Ok(TempOrder(None)),
        _ => s
            .parse::<usize>()
            .ok()
            .filter(|k| *k <= 3)
            .map(|k| TempOrder(Some(k)))
            .ok_or_else(|| format!("{s:?} is not 0, 1, 2, 3 or auto")),
    }
}

fn key_value(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.trim().to_string())),
        _ => Err(format!("{s:?} is not KEY=VALUE (e.g. module=SN1234)")),
    }
}

pub fn run(a: Args) -> Result<(), String> {
    let file = open_file(&a.file)?;
    // the mappings are read once, here; a bad one is the file's command's error, as the core's are
    let axes = |t: &Option<String>, p: Parameter| {
        t.as_deref().filter(|t| !t.trim().is_empty()).map(|t| AxisMap::parse(t, p)).transpose().map_err(|x| format!("{}: {x}", a.file))
    };
    let dip_deg = a.dip.as_deref().map(dip::parse_dip).transpose().map_err(|x| x.to_string())?;
    let (g_axes, h_axes) = (axes(&a.g_axes, Parameter::GAxes)?, axes(&a.h_axes, Parameter::HAxes)?);
    let o = Options {
        dip_deg,
        g: a.g,
        h: a.h,
        g_axes,
        h_axes,
        corrected_csv: a.corrected.is_some(),
        meta: a.meta.into_iter().collect(),
        temp_order: a.temp_order.0,
        temp_ref_c: a.temp_ref,
        outliers: match a.outliers {
            Outliers::Exclude => OutlierMode::Exclude,
            Outliers::Keep => OutlierMode::Keep,
            Outliers::Off => OutlierMode::Off,
        },
        limits: Some(drillcal::base::limits::LimitsGiven::Text(a.limits)),
    };
    let len = super::io::file_len(&file);
    let mut r = calibrate::calibrate_reader(file, len, &o).map_err(|x| format!("{}: {x}", a.file))?;
    if let (Some(path), Some(csv)) = (&a.corrected, r.corrected_csv.take()) {
        write_file(path, &csv)?;
    }
    match a.format {
        Format::Json => print_json(&r)?,
        _ => print(&table(&r)), // the parser takes table and json only
    }
    Ok(())
}

/// A triad's temperature polynomials: `p(T) = p_0 + p_1·ΔT + …`, each ± its standard error.
fn temperature_table(o: &mut String, tm: &drillcal::calibrate::temperature::TemperatureReport) {
    let _ = writeln!(o, "  temperature: {:.1}–{:.1} °C, T_ref {} °C; {}", tm.range_c[0], tm.range_c[1], tm.ref_c, tm.order_reason);
    let head: Vec<String> = (0..=tm.order).map(|j| format!("{:>22}", ["p_0", "p_1 /°C", "p_2 /°C²", "p_3 /°C³"][j])).collect();
    let _ = writeln!(o, "  {:<6}{}", "", head.join(""));
    for k in drillcal::base::params::SF_NAMES {
        let Some(c) = tm.coefficients.get(k) else { continue };
        let se = tm.std_err.get(k);
        let cells: Vec<String> = c
            .iter()
            .enumerate()
            .map(|(j, v)| {
                let e = se.and_then(|s| s.get(j).copied().flatten()).map(|e| format!("{e:.1e}")).unwrap_or_else(|| "—".into());
                format!("{:>22}", format!("{v:+.3e} ± {e}"))
            })
            .collect();
        let _ = writeln!(o, "  {k:<6}{}", cells.join(""));
    }
    if !tm.setpoints.is_empty() {
        let sp: Vec<String> = tm.setpoints.iter().map(|s| format!("{:.1} °C ({} rows)", s.temp_c, s.rows)).collect();
        let _ = writeln!(o, "  set-points fitted alone: {}", sp.join(", "));
    }
}

/// The verdict first: its line, then each reason with its status (the worst first).
fn verdict_lines(o: &mut String, v: &drillcal::calibrate::verdict::Verdict) {
    let _ = writeln!(o, "{}", v.headline());
    if v.reasons.len() > 1 {
        for r in &v.reasons {
            let _ = writeln!(o, "  {}: {}", r.status, r.message);
        }
    }
}

fn table(r: &Report) -> String {
    let mut o = String::new();
    verdict_lines(&mut o, &r.verdict);
    let steps: Vec<String> = r.steps_run.iter().map(|s| s.to_string()).collect();
    let _ = writeln!(o, "{} rows; steps run: {}", r.rows, steps.join(", "));
    if let Some(d) = r.dip_used_deg {
        let _ = writeln!(o, "dip used: {d:.3}° ({})", r.dip_source);
    }
    for (name, t) in [("accelerometer", &r.accelerometer), ("magnetometer", &r.magnetometer)] {
        let Some(t) = t else { continue };
        let _ = writeln!(
            o,
            "{name} (axes {}, F = {}): residual rms {:.3e} (field units; {:.4} raw units), max {:.3e}, condition number {:.1} ({:.1} scaled)",
            t.axes, t.field, t.residual_rms, t.residual_rms_raw, t.residual_max, t.condition_number, t.condition_number_scaled
        );
        let se = |k: &str| t.std_err.get(k).copied().flatten().map(|v| format!("{v:.2e}")).unwrap_or_else(|| "—".into());
        for (k, v) in &t.m {
            let _ = writeln!(o, "  {k:<6} {v:>+12.6} ± {}", se(k));
        }
        for (i, k) in ["b_x", "b_y", "b_z"].iter().enumerate() {
            let _ = writeln!(o, "  {k:<6} {:>+12.6} ± {}", t.bias[i], se(k));
        }
        for (k, v) in [("phi_deg", t.phi_deg), ("theta_deg", t.theta_deg), ("psi_deg", t.psi_deg)] {
            let _ = writeln!(o, "  {:<6} {:>+11.4}° ± {}", k.trim_end_matches("_deg"), v, se(k));
        }
        if !t.unobservable.is_empty() {
            let _ = writeln!(o, "  not observable: {}", t.unobservable.join(", "));
        }
        if let Some(tm) = &t.temperature {
            temperature_table(&mut o, tm);
        }
    }
    let q = &r.quality;
    let f = |x: Option<f64>, p: usize| x.map(|v| format!("{v:.p$}")).unwrap_or_else(|| "—".into());
    let _ = writeln!(
        o,
        "quality: dip {}° ± {}°, |g| error rms {}, |h| error rms {}, roll-test inclination spread max {}°",
        f(q.dip_mean_deg, 3),
        f(q.dip_std_deg, 3),
        f(q.g_modulus_error_rms, 6),
        f(q.h_modulus_error_rms, 6),
        f(q.roll_inclination_spread_deg_max, 3)
    );
    if r.has_angles {
        let _ = writeln!(
            o,
            "  vs table: inclination rms {}°, tool face rms {}°, azimuth rms {}°",
            f(q.inclination_error_rms_deg, 3),
            f(q.toolface_error_rms_deg, 3),
            f(q.azimuth_error_rms_deg, 3)
        );
    }
    for w in &r.warnings {
        let _ = writeln!(o, "{}", warning_line(w));
    }
    o
}
