//! `drillcal simulate`: readings of a module with known errors, and its truth as JSON.

use super::io::{json, print, write_file};
use drillcal::dip;
use drillcal::simulate::{simulate, SimOptions};

#[derive(clap::Args)]
pub struct Args {
    /// Magnetic dip δ (degrees)
    #[arg(long, allow_hyphen_values = true)]
    dip: String,
    /// Orientation list: dual, common (the better pairing) or paper (the paper's same-axis common list)
    #[arg(long, default_value = "common", value_parser = ["dual", "common", "paper"])]
    profile: String,
    /// Seed of the module's errors and the noise
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Accelerometer reading noise σ (unit field)
    #[arg(long, default_value_t = 1e-3)]
    noise_g: f64,
    /// Magnetometer reading noise σ (unit field)
    #[arg(long, default_value_t = 1e-3)]
    noise_h: f64,
    /// Readings per orientation
    #[arg(long, default_value_t = 1)]
    repeats: usize,
    /// Write the readings (CSV) here [default: standard output]
    #[arg(long, value_name = "FILE.csv")]
    out: Option<String>,
    /// Write the simulated module's truth (JSON) here
    #[arg(long, value_name = "TRUTH.json")]
    truth: Option<String>,
}

pub fn run(a: Args) -> Result<(), String> {
    let o = SimOptions {
        dip_deg: dip::parse_dip(&a.dip).map_err(|x| x.to_string())?,
        profile: a.profile,
        seed: a.seed,
        noise_g: a.noise_g,
        noise_h: a.noise_h,
        repeats: a.repeats,
        ..Default::default()
    };
    let sim = simulate(&o).map_err(|x| x.to_string())?;
    match &a.out {
        Some(p) => write_file(p, &sim.csv())?,
        None => print(&sim.csv()),
    }
    if let Some(p) = &a.truth {
        write_file(p, &json(&sim)?)?;
    }
    Ok(())
}
