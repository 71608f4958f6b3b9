//! `drillcal simulate --survey`: survey shots of the simulated module along a well path,
//! with axial interference, residual magnetometer errors and a reference-field error,
//! and their truth; `--monte-carlo` the corrections' azimuth error before and after.

use super::io::{json, print, write_file};
use drillcal::field::correct::monte_carlo::monte_carlo as mc;
use drillcal::simulate::survey::{survey, ReferenceError, SurveyOptions, WellPath};
use drillcal::simulate::Simulation;
use std::fmt::Write;

fn pair(v: &[f64], what: &str) -> Result<[f64; 2], String> {
    match v {
        [a, b] => Ok([*a, *b]),
        _ => Err(format!("--{what}: give FIRST,LAST (two values), got {} values", v.len())),
    }
}

fn reference_error(s: &str) -> Result<ReferenceError, String> {
    let mut e = ReferenceError::default();
    for item in s.split(',').map(str::trim).filter(|x| !x.is_empty()) {
        let (k, v) = item.split_once('=').ok_or_else(|| format!("{item:?} is not KEY=VALUE"))?;
        let x: f64 = v.trim().parse().map_err(|_| format!("{k}: {v:?} is not a number"))?;
        match k.trim() {
            "f" => e.f = x,
            "dip" => e.dip_deg = x,
            "f_random" => e.f_random = x,
            "dip_random" => e.dip_random_deg = x,
            other => return Err(format!("unknown key {other:?} (keys: f, dip, f_random, dip_random)")),
        }
    }
    Ok(e)
}

#[derive(clap::Args)]
pub struct SurveyArgs {
    /// Survey shots of the simulated module along a well path instead of a table run
    #[arg(long)]
    pub survey: bool,
    /// Survey: number of shots
    #[arg(long, default_value_t = 40)]
    shots: usize,
    /// Survey: runs the shots are cut into (each with its own residual errors and reference error)
    #[arg(long, default_value_t = 1)]
    runs: usize,
    /// Survey: the field at the survey in nT (one unit of the simulated magnetometer; calibrate with the same --h)
    #[arg(long, default_value_t = 51000.0)]
    field_nt: f64,
    /// Survey: measured depth of the first shot and between shots (metres)
    #[arg(long, default_value_t = 300.0)]
    md_start: f64,
    #[arg(long, default_value_t = 28.5)]
    md_step: f64,
    /// Survey: inclination at the first and last shot (degrees)
    #[arg(long, value_name = "FIRST,LAST", value_delimiter = ',', default_value = "10,85")]
    inclination: Vec<f64>,
    /// Survey: magnetic azimuth at the first and last shot (degrees)
    #[arg(long, value_name = "FIRST,LAST", value_delimiter = ',', default_value = "40,130", allow_negative_numbers = true)]
    azimuth: Vec<f64>,
    /// Survey: one tool face for every shot (degrees) [default: random per shot]
    #[arg(long, allow_negative_numbers = true)]
    toolface: Option<f64>,
    /// Survey: axial interference (nT along the tool axis, every shot)
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    axial: f64,
    /// Survey: 1σ of the residual magnetometer biases (nT) drawn per run
    #[arg(long, default_value_t = 0.0)]
    residual_bias: f64,
    /// Survey: 1σ of the residual magnetometer scale factors drawn per run
    #[arg(long, default_value_t = 0.0)]
    residual_scale: f64,
    /// Survey: 1σ of the reference-field error: f (nT), dip (degrees) per run, f_random, dip_random per shot
    #[arg(long, value_name = "KEY=VALUE,…", value_parser = reference_error)]
    reference_error: Option<ReferenceError>,
    /// The survey corrections' Monte Carlo at these axial interferences (nT): RMS azimuth error before and after
    #[arg(long, value_name = "NT,…", value_delimiter = ',')]
    pub monte_carlo: Vec<f64>,
    /// Monte Carlo: runs per level, shots per run
    #[arg(long, default_value_t = 100)]
    mc_runs: usize,
    #[arg(long, default_value_t = 20)]
    mc_shots: usize,
}

/// Writes the survey CSV (`md,run,` with runs, then the triads) and its truth.
pub fn run(a: &SurveyArgs, sim: &Simulation, out: Option<&str>, truth: Option<&str>) -> Result<(), String> {
    if !(a.field_nt.is_finite() && a.field_nt > 0.0) {
        return Err(format!("--field-nt must be a number of nT > 0, got {}", a.field_nt));
    }
    let unit = a.field_nt; // nT per unit of the simulated magnetometer
    let e = a.reference_error.map(|e| ReferenceError { f: e.f / unit, f_random: e.f_random / unit, ..e });
    let o = SurveyOptions {
        shots: a.shots,
        seed: sim.seed.wrapping_add(1000),
        dip_deg: sim.dip_deg,
        path: Some(WellPath {
            md_start_m: a.md_start,
            md_step_m: a.md_step,
            inclination_deg: pair(&a.inclination, "inclination")?,
            azimuth_deg: pair(&a.azimuth, "azimuth")?,
            toolface_deg: a.toolface,
        }),
        runs: a.runs,
        axial: a.axial / unit,
        residual_bias: a.residual_bias / unit,
        residual_scale: a.residual_scale,
        reference_error: e,
        ..Default::default()
    };
    let sv = survey(&sim.accelerometer, &sim.magnetometer, &o).map_err(|x| x.to_string())?;
    let csv = sv.csv(false);
    match out {
        Some(p) => write_file(p, &csv)?,
        None => print(&csv),
    }
    if let Some(p) = truth {
        let v = serde_json::json!({ "nt_per_unit": unit, "module": sim, "survey": sv });
        write_file(p, &json(&v)?)?;
    }
    Ok(())
}

/// Prints the Monte Carlo table.
pub fn monte_carlo(a: &SurveyArgs, seed: u64) -> Result<(), String> {
    let rows = mc(&a.monte_carlo, a.mc_runs, a.mc_shots, seed).map_err(|x| x.to_string())?;
    let mut s = format!("# drillcal simulate --survey --monte-carlo: {} runs of {} shots per level, seed {seed}\n", a.mc_runs, a.mc_shots);
    s.push_str(
        "axial_nt  shots  before_rms_deg  msa_rms_deg  msa_factor  axial_before_rms_deg  axial_rms_deg  axial_factor  axial_weak_pct\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{:>8.0} {:>6} {:>15.3} {:>12.3} {:>11.1} {:>21.3} {:>14.3} {:>13.1} {:>15.1}",
            r.axial_nt,
            r.shots,
            r.before_rms_deg,
            r.msa_rms_deg,
            r.msa_factor,
            r.axial_before_rms_deg,
            r.axial_rms_deg,
            r.axial_factor,
            100.0 * r.axial_weak_share
        );
    }
    print(&s);
    Ok(())
}
