//! `drillcal simulate --stream`: the timed stream of a simulated module carried through a
//! profile by an operator (drillcal::simulate::stream), at once or in real time.

use super::io::{json, write_file};
use drillcal::live::ProfileChoice;
use drillcal::simulate::stream::{handheld_stream, stream, StreamOptions};
use std::io::Write;

#[derive(clap::Args)]
pub struct StreamArgs {
    /// A timed stream (with a t column) of the module carried through the profile instead of one reading per orientation
    #[arg(long)]
    pub stream: bool,
    /// Stream: readings a second
    #[arg(long, default_value_t = 20.0)]
    rate: f64,
    /// Stream: seconds at rest in each orientation
    #[arg(long, default_value_t = 3.0)]
    dwell: f64,
    /// Stream: every N-th station is first set in a wrong orientation, then corrected [default: never]
    #[arg(long, value_name = "N")]
    wrong_every: Option<usize>,
    /// Stream: extra accelerometer noise σ while the table stands (vibration)
    #[arg(long, default_value_t = 0.0)]
    vibration: f64,
    /// Stream: write at the stream's own pace (real time) instead of at once
    #[arg(long)]
    realtime: bool,
    /// Stream: a hand-held instrument instead of a table (rests at random attitudes; for acquire --profile handheld)
    #[arg(long, requires = "stream")]
    handheld: bool,
    /// Stream --handheld: the rests (shots held still)
    #[arg(long, default_value_t = drillcal::simulate::stream::HANDHELD_RESTS, requires = "handheld")]
    rests: usize,
}

/// Writes the stream to `out` (standard output if none) and the module's truth to `truth`.
pub fn run(
    a: &StreamArgs,
    profile: &str,
    dip_deg: f64,
    seed: u64,
    noise: f64,
    out: Option<&str>,
    truth: Option<&str>,
) -> Result<(), String> {
    let o = StreamOptions {
        dip_deg,
        seed,
        rate_hz: a.rate,
        dwell_s: a.dwell,
        wrong_every: a.wrong_every,
        vibration: a.vibration,
        noise,
        ..Default::default()
    };
    let s = if a.handheld {
        handheld_stream(&o, a.rests).map_err(|e| e.to_string())?
    } else {
        let choice = ProfileChoice::named(profile).map_err(|e| format!("--profile: {e}"))?;
        let list = choice
            .orientations(dip_deg)
            .map_err(|e| e.to_string())?
            .ok_or("--profile: a recorded stream follows a fixed profile (dual, common, optimized)")?;
        stream(&o, &list).map_err(|e| e.to_string())?
    };
    if let Some(p) = truth {
        #[derive(serde::Serialize)]
        struct Truth<'a> {
            accelerometer: &'a drillcal::simulate::TriadTruth,
            magnetometer: &'a drillcal::simulate::TriadTruth,
            stations: usize,
            readings: usize,
        }
        write_file(
            p,
            &json(&Truth {
                accelerometer: &s.accelerometer,
                magnetometer: &s.magnetometer,
                stations: s.stations.len(),
                readings: s.readings,
            })?,
        )?;
    }
    if let Some(p) = out.filter(|_| !a.realtime) {
        return write_file(p, &s.text);
    }
    let mut sink: Box<dyn Write> = match out {
        Some(p) => Box::new(std::fs::File::create(p).map_err(|x| format!("{p}: {x}"))?),
        None => Box::new(std::io::stdout().lock()),
    };
    let start = std::time::Instant::now();
    for (k, l) in s.text.lines().enumerate() {
        if a.realtime && k > 0 {
            let due = std::time::Duration::from_secs_f64((k - 1) as f64 / a.rate);
            if let Some(wait) = due.checked_sub(start.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        // a closed pipe or a hung-up reader ends the stream quietly
        if writeln!(sink, "{l}").and_then(|()| sink.flush()).is_err() {
            return Ok(());
        }
    }
    Ok(())
}
