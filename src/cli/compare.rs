//! `drillcal compare OLD.json NEW.json`: every parameter's change in its own uncertainty.

use super::io::{print, print_json, read_text};
use super::Format;
use drillcal::field::calfile;
use drillcal::field::compare::{compare, CalibrationChange};
use std::fmt::Write;

#[derive(clap::Args)]
pub struct Args {
    /// The earlier calibration file (drillcal calibrate --format json)
    old: String,
    /// The later calibration file
    new: String,
    /// Output format
    #[arg(long, value_parser = super::TABLE_JSON, default_value = "table")]
    format: Format,
}

pub fn run(a: Args) -> Result<(), String> {
    let load = |p: &str| calfile::load(&read_text(p)?).map_err(|x| format!("{p}: {x}"));
    let (old, new) = (load(&a.old)?, load(&a.new)?);
    let c = compare(&old, &new).map_err(|x| x.to_string())?;
    match a.format {
        Format::Json => print_json(&c)?,
        _ => print(&table(&c, &a.old, &a.new)), // the parser takes table and json only
    }
    Ok(())
}

fn g(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
        format!("{x:+.4e}")
    } else {
        format!("{x:+.6}")
    }
}

fn table(c: &CalibrationChange, old: &str, new: &str) -> String {
    let mut o = String::new();
    for (label, path, m) in [("old", old, &c.old_meta), ("new", new, &c.new_meta)] {
        let meta: Vec<String> = m.iter().map(|(k, v)| format!("{k}={v}")).collect();
        let _ = writeln!(o, "{label}: {path}{}{}", if meta.is_empty() { "" } else { "  " }, meta.join(", "));
    }
    let _ = writeln!(o, "{:<14} {:<10} {:>13} {:>13} {:>13} {:>11} {:>8}", "sensor", "parameter", "old", "new", "change", "se", "z");
    for p in &c.parameters {
        let _ = writeln!(
            o,
            "{:<14} {:<10} {:>13} {:>13} {:>13} {:>11} {:>8}{}",
            p.sensor.name(),
            p.name,
            g(p.old),
            g(p.new),
            g(p.diff),
            p.se.map_or("—".into(), |s| format!("{s:.3e}")),
            p.z.map_or("—".into(), |z| format!("{z:+.2}")),
            if p.flagged { "  *" } else { "" }
        );
    }
    let _ = writeln!(
        o,
        "{} of {} parameters flagged (* |z| > {}); largest |z| {}",
        c.flagged,
        c.compared,
        c.z_flag,
        c.max_abs_z.map_or("—".into(), |z| format!("{z:.2}"))
    );
    for n in &c.notes {
        let _ = writeln!(o, "note: {n}");
    }
    o
}
