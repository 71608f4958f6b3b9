//! The `drillcal` command line: parse arguments, read files, call the core, print.
//! Exit status 0 on success, 2 on bad input with a one-line reason on stderr.

use drillcal::calibrate::{self, Options, Report};
use drillcal::profile::{Profile, Timing};
use drillcal::simulate::{simulate, SimOptions};
use drillcal::{dip, Error};
use std::collections::HashMap;
use std::process::ExitCode;

const USAGE: &str = "usage:
  drillcal profile (--dip D | --lat LAT --lon LON [--date YYYY-MM-DD] [--height M]) [--dwell S] [--move-rate DEG_S] [--format json|table]
  drillcal calibrate FILE.csv [--dip D] [--g 1] [--h 1] [--g-axes MAP] [--h-axes MAP] [--format json|table] [--corrected OUT.csv]
  drillcal simulate --dip D --profile dual|common|paper [--seed S] [--noise-g SIGMA] [--noise-h SIGMA] [--out FILE.csv] [--truth TRUTH.json]
  drillcal accuracy --dip D [--runs N] [--noise-g SIGMA] [--noise-h SIGMA] [--format json|table]
angles take 73, -35.5, 61°50', 61d50m; negative values also as --dip=-35";

struct Args {
    positional: Vec<String>,
    flags: HashMap<String, String>,
}

impl Args {
    fn parse(raw: &[String], allowed: &[&str]) -> Result<Args, String> {
        let mut a = Args { positional: vec![], flags: HashMap::new() };
        let mut it = raw.iter();
        while let Some(t) = it.next() {
            if let Some(flag) = t.strip_prefix("--") {
                let (name, value) = match flag.split_once('=') {
                    Some((n, v)) => (n.to_string(), v.to_string()),
                    None => {
                        let v = it.next().ok_or_else(|| format!("--{flag} needs a value"))?;
                        (flag.to_string(), v.clone())
                    }
                };
                if !allowed.contains(&name.as_str()) {
                    return Err(format!("unknown option --{name} (options here: {})", allowed.iter().map(|s| format!("--{s}")).collect::<Vec<_>>().join(" ")));
                }
                if a.flags.insert(name.clone(), value).is_some() {
                    return Err(format!("--{name} given twice"));
                }
            } else {
                a.positional.push(t.clone());
            }
        }
        Ok(a)
    }
    fn get(&self, k: &str) -> Option<&str> {
        self.flags.get(k).map(String::as_str)
    }
    fn num(&self, k: &str, default: f64) -> Result<f64, String> {
        match self.get(k) {
            None => Ok(default),
            Some(v) => v.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("--{k}: {v:?} is not a finite number")),
        }
    }
    fn format(&self) -> Result<&str, String> {
        match self.get("format").unwrap_or("table") {
            f @ ("json" | "table") => Ok(f),
            other => Err(format!("--format: must be json or table, got {other:?}")),
        }
    }
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let result = match argv.first().map(String::as_str) {
        Some("profile") => cmd_profile(&argv[1..]),
        Some("calibrate") => cmd_calibrate(&argv[1..]),
        Some("simulate") => cmd_simulate(&argv[1..]),
        Some("accuracy") => cmd_accuracy(&argv[1..]),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown command {other:?}\n{USAGE}")),
        None => Err(USAGE.to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("drillcal: {}", msg.lines().next().unwrap_or(""));
            for l in msg.lines().skip(1) {
                eprintln!("{l}");
            }
            ExitCode::from(2)
        }
    }
}

fn e(x: Error) -> String {
    x.to_string()
}

fn json<T: serde::Serialize>(v: &T) -> Result<String, String> {
    serde_json::to_string_pretty(v).map_err(|x| format!("internal: {x}"))
}

fn cmd_profile(argv: &[String]) -> Result<(), String> {
    // --optimize takes no value: strip it before the key-value parse
    let optimize_flag = argv.iter().any(|a| a == "--optimize");
    let argv: Vec<String> = argv.iter().filter(|a| *a != "--optimize").cloned().collect();
    let a = Args::parse(&argv, &["dip", "lat", "lon", "date", "height", "dwell", "move-rate", "format", "stations", "rolls"])?;
    if !optimize_flag && (a.get("stations").is_some() || a.get("rolls").is_some()) {
        return Err("--stations and --rolls need --optimize".into());
    }
    let fmt = a.format()?;
    let mut location = None;
    let d = match (a.get("dip"), a.get("lat"), a.get("lon")) {
        (Some(d), None, None) => dip::parse_dip(d).map_err(e)?,
        (None, Some(lat), Some(lon)) => {
            let lat = dip::parse_angle(lat, "lat").map_err(e)?;
            let lon = dip::parse_angle(lon, "lon").map_err(e)?;
            let today = a.get("date").map(str::to_string).unwrap_or_else(today);
            let f = dip::field_at(lat, lon, a.num("height", 0.0)?, &today).map_err(e)?;
            let d = f.dip_deg;
            location = Some(f);
            d
        }
        (None, None, None) => return Err("profile needs --dip D, or --lat and --lon".into()),
        _ => return Err("give either --dip or both --lat and --lon".into()),
    };
    let t = Timing { dwell_s: a.num("dwell", 30.0)?, move_rate_deg_s: a.num("move-rate", 10.0)? };
    let p = Profile::new(d, &t).map_err(e)?;
    let opt = if optimize_flag {
        let count = |k: &str, default: usize| -> Result<usize, String> {
            match a.get(k) {
                None => Ok(default),
                Some(v) => v.trim().parse::<usize>().map_err(|_| format!("--{k}: {v:?} is not a positive integer")),
            }
        };
        let o = drillcal::optimize::OptimizeOptions { stations: count("stations", 3)?, rolls: count("rolls", 4)?, ..Default::default() };
        Some(drillcal::optimize::compare(d, &o, &t).map_err(e)?)
    } else {
        None
    };
    if fmt == "json" {
        let mut v = serde_json::to_value(&p).map_err(|x| format!("internal: {x}"))?;
        if let Some(f) = location {
            v["location"] = serde_json::to_value(f).map_err(|x| format!("internal: {x}"))?;
        }
        if let Some(c) = &opt {
            v["profiles"]["optimized"] = serde_json::to_value(&c.optimized.orientations).map_err(|x| format!("internal: {x}"))?;
            v["optimized"] = serde_json::to_value(c).map_err(|x| format!("internal: {x}"))?;
            v["optimized"]["std"] = serde_json::to_value(&c.optimized.std).map_err(|x| format!("internal: {x}"))?;
        }
        println!("{}", json(&v)?);
        return Ok(());
    }
    if let Some(f) = &location {
        println!("{} at the given place and date: dip {:.2}° ± {:.2}°, field {:.0} nT, declination {:.2}° (valid {} to {})", f.model, f.dip_deg, f.dip_uncertainty_deg, f.total_field_nt, f.declination_deg, f.valid_from, f.valid_to);
    }
    print!("{}", profile_table(&p));
    if let Some(c) = &opt {
        print!("{}", optimized_table(c, &t));
    }
    Ok(())
}

fn optimized_table(c: &drillcal::optimize::Comparison, t: &Timing) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let opt = &c.optimized;
    let _ = writeln!(o, "optimized common profile: {} roll stations × {} rolls (α_I, α_M, α_O):", opt.stations, opt.rolls);
    for (i, s) in opt.orientations.iter().enumerate() {
        let _ = writeln!(o, "  {:>2}  {:>7.2} {:>7.2} {:>7.2}  station {}", i + 1, s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg, s.station);
    }
    let _ = writeln!(o, "worst sensor-frame std at equal total time: accelerometer {:.3} σ, magnetometer {:.3} σ; worst alignment angle {:.2}°/σ", opt.worst_sf_std_g, opt.worst_sf_std_h, opt.worst_alignment_std_deg);
    let _ = writeln!(o, "{:<13} {:>5} {:>13} {:>13} {:>10} {:>20}", "profile", "n", "worst (dwell)", "worst (time)", "time", "time to match opt.");
    for k in &c.candidates {
        let _ = writeln!(o, "{:<13} {:>5} {:>11.3} σ {:>11.3} σ {:>10} {:>20}", k.name, k.orientations, k.worst_equal_dwell, k.worst_equal_time, mmss(k.time_s), mmss(k.time_to_match_s));
    }
    let _ = writeln!(o, "(std per unit reading noise σ: field units; angles in rad for the worst; times at {} s dwell, {} °/s)", t.dwell_s, t.move_rate_deg_s);
    o
}

fn today() -> String {
    // days since 1970-01-01 → civil date (Howard Hinnant's algorithm)
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0) as i64;
    let z = secs / 86400 + 719468;
    let era = z.div_euclid(146097);
    let doe = z - era * 146097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + if m <= 2 { 1 } else { 0 };
    format!("{y:04}-{m:02}-{d:02}")
}

fn mmss(s: f64) -> String {
    let t = s.round() as i64;
    format!("{}:{:02}", t / 60, t % 60)
}

fn profile_table(p: &Profile) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(o, "dip {:.4}°   (α_O = 0°; angles in degrees)", p.dip_deg);
    let _ = writeln!(o, "{:<6} {:<4} {:>6} {:>8} {:>8} {:>9} {:>10} {:>8} {:>8} {:>10}  note", "param", "step", "α_I", "α_M,G", "α_M,H", "common", "dilution", "paired G", "paired H", "dilution");
    for q in &p.parameters {
        let ai = if q.roll_invariant { "−".to_string() } else { format!("{:.1}", q.alpha_i_deg) };
        let _ = writeln!(
            o,
            "{:<6} {:<4} {:>6} {:>8.2} {:>8.2} {:>8.2}{} {:>9.2}% {:>8.2} {:>8.2} {:>9.2}%  {}",
            q.name,
            q.step,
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
    let _ = writeln!(o, "worst dilution, paper's midpoint rule: scale {:.1}%, misalignment {:.1}%, bias {:.1}%, alignment {:.1}%", g.scale, g.misalignment, g.bias, g.alignment);
    let pg = &p.dilution_paired_pct_max;
    let name = match p.pairing {
        drillcal::profile::Pairing::SameAxis => "same-axis (the paper's)",
        drillcal::profile::Pairing::CrossAxis => "cross-axis",
    };
    let _ = writeln!(o, "common profile uses the {name} pairing: worst dilution scale {:.1}%, misalignment {:.1}%, bias {:.1}%, alignment {:.1}%", pg.scale, pg.misalignment, pg.bias, pg.alignment);
    let t = &p.times;
    let _ = writeln!(
        o,
        "dual profile: {} orientations, {}; common profile: {} orientations, {} (saves {}, {:.0}%) at {} s dwell, {} °/s",
        t.dual_count, mmss(t.dual_s), t.common_count, mmss(t.common_s), mmss(t.saving_s), t.saving_pct, p.timing.dwell_s, p.timing.move_rate_deg_s
    );
    for (name, list) in [("dual", &p.profiles.dual), ("common", &p.profiles.common)] {
        let _ = writeln!(o, "{name} orientations (α_I, α_M, α_O):");
        for (i, s) in list.iter().enumerate() {
            let _ = writeln!(o, "  {:>2}  {:>7.2} {:>7.2} {:>7.2}  {}", i + 1, s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg, s.serves.join(" "));
        }
    }
    o
}

fn read_file(path: &str) -> Result<String, String> {
    let meta = std::fs::metadata(path).map_err(|x| format!("{path}: {x}"))?;
    if meta.len() as usize > drillcal::csv::limits::MAX_BYTES {
        return Err(format!("{path}: the file is too large: {:.1} MiB (limit {} MiB)", meta.len() as f64 / 1048576.0, drillcal::csv::limits::MAX_BYTES >> 20));
    }
    let bytes = std::fs::read(path).map_err(|x| format!("{path}: {x}"))?;
    String::from_utf8(bytes).map_err(|x| format!("{path}: not UTF-8 text (byte {})", x.utf8_error().valid_up_to()))
}

fn write_file(path: &str, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|x| format!("{path}: {x}"))
}

fn cmd_calibrate(argv: &[String]) -> Result<(), String> {
    let a = Args::parse(argv, &["dip", "g", "h", "g-axes", "h-axes", "format", "corrected"])?;
    let fmt = a.format()?;
    let [file] = a.positional.as_slice() else { return Err("calibrate needs exactly one FILE.csv".into()) };
    let text = read_file(file)?;
    let o = Options {
        dip_deg: a.get("dip").map(dip::parse_dip).transpose().map_err(e)?,
        g: a.num("g", 1.0)?,
        h: a.num("h", 1.0)?,
        g_axes: a.get("g-axes").map(str::to_string),
        h_axes: a.get("h-axes").map(str::to_string),
        corrected_csv: a.get("corrected").is_some(),
    };
    let mut r = calibrate::calibrate_csv(&text, &o).map_err(|x| format!("{file}: {x}"))?;
    if let (Some(path), Some(csv)) = (a.get("corrected"), r.corrected_csv.take()) {
        write_file(path, &csv)?;
    }
    if fmt == "json" {
        println!("{}", json(&r)?);
    } else {
        print!("{}", calibration_table(&r));
    }
    Ok(())
}

fn calibration_table(r: &Report) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(o, "{} rows; steps run: {}", r.rows, r.steps_run.join(", "));
    if let Some(d) = r.dip_used_deg {
        let _ = writeln!(o, "dip used: {d:.3}° ({})", r.dip_source);
    }
    for (name, t) in [("accelerometer", &r.accelerometer), ("magnetometer", &r.magnetometer)] {
        let Some(t) = t else { continue };
        let _ = writeln!(o, "{name} (axes {}, F = {}): residual rms {:.3e} (field units; {:.4} raw units), max {:.3e}, condition number {:.1} ({:.1} scaled)", t.axes, t.field, t.residual_rms, t.residual_rms_raw, t.residual_max, t.condition_number, t.condition_number_scaled);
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
    }
    let q = &r.quality;
    let f = |x: Option<f64>, p: usize| x.map(|v| format!("{v:.p$}")).unwrap_or_else(|| "—".into());
    let _ = writeln!(o, "quality: dip {}° ± {}°, |g| error rms {}, |h| error rms {}, roll-test inclination spread max {}°", f(q.dip_mean_deg, 3), f(q.dip_std_deg, 3), f(q.g_modulus_error_rms, 6), f(q.h_modulus_error_rms, 6), f(q.roll_inclination_spread_deg_max, 3));
    if r.has_angles {
        let _ = writeln!(o, "  vs table: inclination rms {}°, tool face rms {}°, azimuth rms {}°", f(q.inclination_error_rms_deg, 3), f(q.toolface_error_rms_deg, 3), f(q.azimuth_error_rms_deg, 3));
    }
    for w in &r.warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    o
}

fn cmd_simulate(argv: &[String]) -> Result<(), String> {
    let a = Args::parse(argv, &["dip", "profile", "seed", "noise-g", "noise-h", "out", "truth", "repeats"])?;
    let d = dip::parse_dip(a.get("dip").ok_or("simulate needs --dip D")?).map_err(e)?;
    let seed = match a.get("seed") {
        None => 1,
        Some(s) => s.trim().parse::<u64>().map_err(|_| format!("--seed: {s:?} is not a non-negative integer"))?,
    };
    let o = SimOptions {
        dip_deg: d,
        profile: a.get("profile").unwrap_or("common").to_string(),
        seed,
        noise_g: a.num("noise-g", 1e-3)?,
        noise_h: a.num("noise-h", 1e-3)?,
        repeats: a.num("repeats", 1.0)? as usize,
        ..Default::default()
    };
    let sim = simulate(&o).map_err(e)?;
    match a.get("out") {
        Some(p) => write_file(p, &sim.csv())?,
        None => print!("{}", sim.csv()),
    }
    if let Some(p) = a.get("truth") {
        write_file(p, &json(&sim)?)?;
    }
    Ok(())
}

fn cmd_accuracy(argv: &[String]) -> Result<(), String> {
    use drillcal::accuracy::{compare, monte_carlo, summarize, AccuracyOptions, ATTITUDES};
    use drillcal::model::PARAM_NAMES;
    let a = Args::parse(argv, &["dip", "runs", "noise-g", "noise-h", "format"])?;
    let fmt = a.format()?;
    let d = dip::parse_dip(a.get("dip").ok_or("accuracy needs --dip D")?).map_err(e)?;
    let runs = match a.get("runs") {
        None => 200,
        Some(s) => s.trim().parse::<usize>().map_err(|_| format!("--runs: {s:?} is not a non-negative integer"))?,
    };
    let o = AccuracyOptions { noise_g: a.num("noise-g", 1e-3)?, noise_h: a.num("noise-h", 1e-3)? };
    let c = compare(d, &o).map_err(e)?;
    let mc = if runs > 0 { Some(summarize(&monte_carlo(d, &o, 0, runs).map_err(e)?, &c)) } else { None };
    if fmt == "json" {
        #[derive(serde::Serialize)]
        struct Out<'a> {
            #[serde(flatten)]
            c: &'a drillcal::accuracy::Comparison,
            monte_carlo: Option<drillcal::accuracy::MonteCarlo>,
        }
        println!("{}", json(&Out { c: &c, monte_carlo: mc })?);
        return Ok(());
    }
    use std::fmt::Write;
    let mut t = String::new();
    let _ = writeln!(t, "dip {d:.4}°, noise σ_g = {}, σ_h = {} (unit field); dual {} vs common {} orientations ({} pairing)", o.noise_g, o.noise_h, c.dual.orientations, c.common_equal_dwell.orientations, c.pairing);
    let _ = writeln!(t, "predicted standard deviation (angles in degrees); ratio = common/dual at equal dwell | equal total time{}", if mc.is_some() { "; MC = observed RMS / predicted" } else { "" });
    let _ = writeln!(t, "{:<7} {:>10} {:>14} {:>14} {:>10} {:>14} {:>14}{}", "param", "G dual", "G ratio", "", "H dual", "H ratio", "", if mc.is_some() { "   MC G dual/common  MC H dual/common" } else { "" });
    for k in 0..12 {
        let _ = write!(t, "{:<7} {:>10.3e} {:>6.3} | {:>5.3} {:>10.3e} {:>6.3} | {:>5.3}", PARAM_NAMES[k], c.dual.std_g[k], c.ratio_equal_dwell.g[k], c.ratio_equal_time.g[k], c.dual.std_h[k], c.ratio_equal_dwell.h[k], c.ratio_equal_time.h[k]);
        if let Some(m) = &mc {
            let r = |p: usize, s: usize| m.observed_rms[p][s][k] / m.predicted_std[p][s][k];
            let _ = write!(t, "   {:>6.3} {:>6.3}       {:>6.3} {:>6.3}", r(0, 0), r(1, 0), r(0, 1), r(1, 1));
        }
        let _ = writeln!(t);
    }
    let _ = writeln!(t, "survey angles at {} attitudes (inclination, azimuth, tool face), RMS of the std over attitudes:", ATTITUDES.len());
    let s = &c.dual.survey_rms_deg;
    let _ = writeln!(t, "  dual {:.4}° {:.4}° {:.4}°; ratio equal dwell {:.3} {:.3} {:.3}; equal time {:.3} {:.3} {:.3}", s[0], s[1], s[2], c.ratio_equal_dwell.survey[0], c.ratio_equal_dwell.survey[1], c.ratio_equal_dwell.survey[2], c.ratio_equal_time.survey[0], c.ratio_equal_time.survey[1], c.ratio_equal_time.survey[2]);
    for (i, at) in ATTITUDES.iter().enumerate() {
        let (sd, sc) = (c.dual.survey_std_deg[i], c.common_equal_dwell.survey_std_deg[i]);
        let _ = writeln!(t, "  I {:>4.0}° A {:>4.0}° TF {:>4.0}°: dual {:.4}° {:.4}° {:.4}°  common {:.4}° {:.4}° {:.4}°", at.inclination_deg, at.azimuth_deg, at.toolface_deg, sd[0], sd[1], sd[2], sc[0], sc[1], sc[2]);
    }
    if let Some(m) = &mc {
        let _ = writeln!(t, "Monte Carlo: {} modules, worst |observed/predicted − 1| over the parameters = {:.3}", m.runs, m.worst_relative_deviation);
    }
    print!("{t}");
    Ok(())
}
