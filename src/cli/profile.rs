//! `drillcal profile`: the orientations for a dip, as a table or JSON.

use super::io::{mmss, print, print_json, PlaceArgs};
use super::Format;
use drillcal::design::optimize::{compare, OptimizeOptions, OptimizedVersusCandidates};
use drillcal::profile::{Pairing, Profile, Timing};
use drillcal::{base::dip, Error};
use std::fmt::Write;

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Magnetic dip δ, degrees, down positive (73, -35.5, 61°50', 61d50m)
    #[arg(long, allow_hyphen_values = true, required_unless_present = "lat", conflicts_with_all = ["lat", "lon"])]
    dip: Option<String>,
    #[command(flatten)]
    place: PlaceArgs,
    /// Dwell per orientation (s)
    #[arg(long, default_value_t = 30.0)]
    dwell: f64,
    /// Table move rate (°/s)
    #[arg(long, default_value_t = 10.0)]
    move_rate: f64,
    /// Oven set-points of a temperature calibration (the lists are run at each)
    #[arg(long, default_value_t = 1)]
    setpoints: usize,
    /// Oven settling time before each set-point (minutes)
    #[arg(long, default_value_t = 45.0)]
    settle: f64,
    /// Also design a common profile from the information: S stations × R rolls
    #[arg(long)]
    optimize: bool,
    /// Roll stations of the optimized profile
    #[arg(long, default_value_t = 3, requires = "optimize")]
    stations: usize,
    /// Rolls per station of the optimized profile
    #[arg(long, default_value_t = 4, requires = "optimize")]
    rolls: usize,
    /// Output format
    #[arg(long, value_parser = super::TABLE_JSON, default_value = "table")]
    format: Format,
}

fn e(x: Error) -> String {
    x.to_string()
}

pub fn run(a: Args) -> Result<(), String> {
    let mut location = None;
    let place = if a.dip.is_none() { a.place.place()? } else { None };
    let d = match (&a.dip, place) {
        (Some(d), _) => dip::parse_dip(d).map_err(e)?,
        (None, Some(p)) => {
            let f = dip::field_at(p.lat_deg, p.lon_deg, p.height_m, &p.date).map_err(e)?;
            let d = f.dip_deg;
            location = Some(f);
            d
        }
        _ => return Err("profile needs --dip D, or --lat and --lon".into()),
    };
    let t = Timing { dwell_s: a.dwell, move_rate_deg_s: a.move_rate, setpoints: a.setpoints, settle_min: a.settle };
    let p = Profile::new(d, &t).map_err(e)?;
    let opt = if a.optimize {
        let o = OptimizeOptions { stations: a.stations, rolls: a.rolls, ..Default::default() };
        Some(compare(d, &o, &t).map_err(e)?)
    } else {
        None
    };
    if a.format == Format::Json {
        let mut v = value(&p)?;
        if let Some(f) = &location {
            v["location"] = value(f)?;
        }
        if let Some(c) = &opt {
            v["profiles"]["optimized"] = value(&c.optimized.orientations)?;
            v["optimized"] = value(c)?;
            v["optimized"]["std"] = value(&c.optimized.std)?;
        }
        print_json(&v)?;
        return Ok(());
    }
    if let Some(f) = &location {
        print(&format!(
            "{} at the given place and date: dip {:.2}° ± {:.2}°, field {:.0} nT, declination {:.2}° (valid {} to {})\n",
            f.model, f.dip_deg, f.dip_uncertainty_deg, f.total_field_nt, f.declination_deg, f.valid_from, f.valid_to
        ));
    }
    print(&profile_table(&p));
    if let Some(c) = &opt {
        print(&optimized_table(c, &t));
    }
    Ok(())
}

/// Seconds as `h:mm` (oven times run to hours).
fn hmm(s: f64) -> String {
    let m = (s / 60.0).round() as i64;
    format!("{}:{:02} h", m / 60, m % 60)
}

fn value<T: serde::Serialize>(x: &T) -> Result<serde_json::Value, String> {
    serde_json::to_value(x).map_err(|x| format!("internal: {x}"))
}

fn optimized_table(c: &OptimizedVersusCandidates, t: &Timing) -> String {
    let mut o = String::new();
    let opt = &c.optimized;
    let _ = writeln!(o, "optimized common profile: {} roll stations × {} rolls (α_I, α_M, α_O):", opt.stations, opt.rolls);
    for (i, s) in opt.orientations.iter().enumerate() {
        let _ = writeln!(o, "  {:>2}  {:>7.2} {:>7.2} {:>7.2}  station {}", i + 1, s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg, s.station);
    }
    let _ = writeln!(
        o,
        "worst sensor-frame std at equal total time: accelerometer {:.3} σ, magnetometer {:.3} σ; worst alignment angle {:.2}°/σ",
        opt.worst_sf_std_g, opt.worst_sf_std_h, opt.worst_alignment_std_deg
    );
    let _ = writeln!(
        o,
        "{:<13} {:>5} {:>13} {:>13} {:>10} {:>20}",
        "profile", "n", "worst (dwell)", "worst (time)", "time", "time to match opt."
    );
    for k in &c.candidates {
        let _ = writeln!(
            o,
            "{:<13} {:>5} {:>11.3} σ {:>11.3} σ {:>10} {:>20}",
            k.name,
            k.orientations,
            k.worst_equal_dwell,
            k.worst_equal_time,
            mmss(k.time_s),
            mmss(k.time_to_match_s)
        );
    }
    let _ = writeln!(
        o,
        "(std per unit reading noise σ: field units; angles in rad for the worst; times at {} s dwell, {} °/s)",
        t.dwell_s, t.move_rate_deg_s
    );
    o
}

fn profile_table(p: &Profile) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "dip {:.4}°   (α_O = 0°; angles in degrees)", p.dip_deg);
    let _ = writeln!(
        o,
        "{:<6} {:<4} {:>6} {:>8} {:>8} {:>9} {:>10} {:>8} {:>8} {:>10}  note",
        "param", "step", "α_I", "α_M,G", "α_M,H", "common", "dilution", "paired G", "paired H", "dilution"
    );
    for q in &p.parameters {
        let ai = if q.roll_invariant { "−".to_string() } else { format!("{:.1}", q.alpha_i_deg) };
        let _ = writeln!(
            o,
            "{:<6} {:<4} {:>6} {:>8.2} {:>8.2} {:>8.2}{} {:>9.2}% {:>8.2} {:>8.2} {:>9.2}%  {}",
            q.name,
            q.step.to_string(),
            ai,
            q.alpha_m_g_deg,
            q.alpha_m_h_deg,
            q.alpha_m_common_deg,
            if q.tie { "*" } else { " " },
            q.dilution_pct,
            q.alpha_m_paired_deg,
            q.alpha_m_paired_h_deg,
            q.dilution_paired_pct,
            q.table1_note.unwrap_or("")
        );
    }
    if p.parameters.iter().any(|q| q.tie) {
        let _ = writeln!(o, "* tie: the two peaks are half a period apart; both crossovers are equally good");
    }
    let g = &p.dilution_pct_max;
    let _ = writeln!(
        o,
        "worst dilution, paper's midpoint rule: scale {:.1}%, misalignment {:.1}%, bias {:.1}%, alignment {:.1}%",
        g.scale, g.misalignment, g.bias, g.alignment
    );
    let pg = &p.dilution_paired_pct_max;
    let name = match p.pairing {
        Pairing::SameAxis => "same-axis (the paper's)",
        Pairing::CrossAxis => "cross-axis",
    };
    let _ = writeln!(
        o,
        "common profile uses the {name} pairing: worst dilution scale {:.1}%, misalignment {:.1}%, bias {:.1}%, alignment {:.1}%",
        pg.scale, pg.misalignment, pg.bias, pg.alignment
    );
    let t = &p.times;
    let _ = writeln!(
        o,
        "dual profile: {} orientations, {}; common profile: {} orientations, {} (saves {}, {:.0}%) at {} s dwell, {} °/s",
        t.dual_count,
        mmss(t.dual_s),
        t.common_count,
        mmss(t.common_s),
        mmss(t.saving_s),
        t.saving_pct,
        p.timing.dwell_s,
        p.timing.move_rate_deg_s
    );
    if t.oven.setpoints > 1 {
        let ov = &t.oven;
        let _ = writeln!(
            o,
            "at {} oven set-points ({} min settling each): dual {}, common {} (saves {})",
            ov.setpoints,
            ov.settle_min,
            hmm(ov.dual_s),
            hmm(ov.common_s),
            hmm(ov.saving_s)
        );
    }
    for (name, list) in [("dual", &p.profiles.dual), ("common", &p.profiles.common)] {
        let _ = writeln!(o, "{name} orientations (α_I, α_M, α_O):");
        for (i, s) in list.iter().enumerate() {
            let steps: Vec<String> = s.serves.iter().map(|x| x.to_string()).collect();
            let _ =
                writeln!(o, "  {:>2}  {:>7.2} {:>7.2} {:>7.2}  {}", i + 1, s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg, steps.join(" "));
        }
    }
    o
}
