//! `drillcal accuracy`: predicted standard deviations of the dual and common profiles,
//! and a Monte Carlo check through the calibrator.

use super::io::{print, print_json};
use super::Format;
use drillcal::base::dip;
use drillcal::base::params::PARAM_NAMES;
use drillcal::design::accuracy::{compare, monte_carlo, summarize, AccuracyOptions, ATTITUDES};

#[derive(clap::Args)]
pub struct Args {
    /// Magnetic dip δ (degrees)
    #[arg(long, allow_hyphen_values = true)]
    dip: String,
    /// Monte Carlo modules (0: prediction only)
    #[arg(long, default_value_t = 200)]
    runs: usize,
    /// Accelerometer reading noise σ (unit field)
    #[arg(long, default_value_t = 1e-3)]
    noise_g: f64,
    /// Magnetometer reading noise σ (unit field)
    #[arg(long, default_value_t = 1e-3)]
    noise_h: f64,
    /// Output format
    #[arg(long, value_parser = super::TABLE_JSON, default_value = "table")]
    format: Format,
}

pub fn run(a: Args) -> Result<(), String> {
    let d = dip::parse_dip(&a.dip).map_err(|x| x.to_string())?;
    let runs = a.runs;
    let o = AccuracyOptions { noise_g: a.noise_g, noise_h: a.noise_h };
    let c = compare(d, &o).map_err(|x| x.to_string())?;
    let mc = if runs > 0 { Some(summarize(&monte_carlo(d, &o, 0, runs).map_err(|x| x.to_string())?, &c)) } else { None };
    if a.format == Format::Json {
        #[derive(serde::Serialize)]
        struct Out<'a> {
            #[serde(flatten)]
            c: &'a drillcal::design::accuracy::DualVersusCommon,
            monte_carlo: Option<drillcal::design::accuracy::MonteCarlo>,
        }
        print_json(&Out { c: &c, monte_carlo: mc })?;
        return Ok(());
    }
    use std::fmt::Write;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "dip {d:.4}°, noise σ_g = {}, σ_h = {} (unit field); dual {} vs common {} orientations ({} pairing)",
        o.noise_g, o.noise_h, c.dual.orientations, c.common_equal_dwell.orientations, c.pairing
    );
    let _ = writeln!(
        t,
        "predicted standard deviation (angles in degrees); ratio = common/dual at equal dwell | equal total time{}",
        if mc.is_some() { "; MC = observed RMS / predicted" } else { "" }
    );
    let _ = writeln!(
        t,
        "{:<7} {:>10} {:>14} {:>14} {:>10} {:>14} {:>14}{}",
        "param",
        "G dual",
        "G ratio",
        "",
        "H dual",
        "H ratio",
        "",
        if mc.is_some() { "   MC G dual/common  MC H dual/common" } else { "" }
    );
    for k in 0..12 {
        let _ = write!(
            t,
            "{:<7} {:>10.3e} {:>6.3} | {:>5.3} {:>10.3e} {:>6.3} | {:>5.3}",
            PARAM_NAMES[k],
            c.dual.std_g[k],
            c.ratio_equal_dwell.g[k],
            c.ratio_equal_time.g[k],
            c.dual.std_h[k],
            c.ratio_equal_dwell.h[k],
            c.ratio_equal_time.h[k]
        );
        if let Some(m) = &mc {
            let r = |p: usize, s: usize| m.observed_rms[p][s][k] / m.predicted_std[p][s][k];
            let _ = write!(t, "   {:>6.3} {:>6.3}       {:>6.3} {:>6.3}", r(0, 0), r(1, 0), r(0, 1), r(1, 1));
        }
        let _ = writeln!(t);
    }
    let _ = writeln!(t, "survey angles at {} attitudes (inclination, azimuth, tool face), RMS of the std over attitudes:", ATTITUDES.len());
    let s = &c.dual.survey_rms_deg;
    let _ = writeln!(
        t,
        "  dual {:.4}° {:.4}° {:.4}°; ratio equal dwell {:.3} {:.3} {:.3}; equal time {:.3} {:.3} {:.3}",
        s[0],
        s[1],
        s[2],
        c.ratio_equal_dwell.survey[0],
        c.ratio_equal_dwell.survey[1],
        c.ratio_equal_dwell.survey[2],
        c.ratio_equal_time.survey[0],
        c.ratio_equal_time.survey[1],
        c.ratio_equal_time.survey[2]
    );
    for (i, at) in ATTITUDES.iter().enumerate() {
        let (sd, sc) = (c.dual.survey_std_deg[i], c.common_equal_dwell.survey_std_deg[i]);
        let _ = writeln!(
            t,
            "  I {:>4.0}° A {:>4.0}° TF {:>4.0}°: dual {:.4}° {:.4}° {:.4}°  common {:.4}° {:.4}° {:.4}°",
            at.inclination_deg, at.azimuth_deg, at.toolface_deg, sd[0], sd[1], sd[2], sc[0], sc[1], sc[2]
        );
    }
    if let Some(m) = &mc {
        let _ = writeln!(
            t,
            "Monte Carlo: {} modules, worst |observed/predicted − 1| over the parameters = {:.3}",
            m.runs, m.worst_relative_deviation
        );
    }
    print(&t);
    Ok(())
}
