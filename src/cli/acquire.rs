//! `drillcal acquire`: a live session from a serial device or any byte stream (SPEC §12).
//! Bytes go to the raw log (`SESSION.csv.raw`) before the session reads them; each station
//! and each refusal is printed as it happens; the stations CSV is rewritten and the raw log
//! flushed at every station. Ends at the profile's last station, at the end of the input or
//! when the port hangs up.

use super::io::write_file;
use drillcal::acquire::Framing;
use drillcal::base::dip;
use drillcal::live::{Event, ProfileChoice, Session, SessionOptions};
use std::io::{Read, Write};

#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("source").required(true).args(["port", "input"])))]
pub struct Args {
    /// A serial device (e.g. /dev/ttyUSB0, /dev/pts/3), read 8N1 (this or --input)
    #[arg(long, value_name = "PATH")]
    port: Option<String>,
    /// Baud rate of the serial device
    #[arg(long, default_value_t = 115_200)]
    baud: u32,
    /// A file of the stream, or - for standard input (a raw log replays; this or --port)
    #[arg(long, value_name = "FILE|-")]
    input: Option<String>,
    /// Orientations: dual, common, optimized, adaptive, a CSV list with ai, am, ao columns, or handheld (no table: every rest a shot, guided by coverage, until enough)
    #[arg(long, value_name = "dual|common|optimized|adaptive|handheld|LIST.csv")]
    profile: String,
    /// Magnetic dip δ (degrees)
    #[arg(long, allow_hyphen_values = true)]
    dip: String,
    /// The stations CSV to write (the raw log goes beside it, SESSION.csv.raw)
    #[arg(long, value_name = "SESSION.csv")]
    session: String,
    /// Names of headerless numeric lines, e.g. gx,gy,gz,hx,hy,hz,temp [default: a header line in the stream]
    #[arg(long)]
    columns: Option<String>,
    /// Text before each reading on its line, stripped (e.g. Raw:) [default: none]
    #[arg(long)]
    prefix: Option<String>,
    /// Rest window (seconds)
    #[arg(long, default_value_t = 2.0)]
    window: f64,
    /// Accelerometer reading noise σ in the stream's units [default: from the first dwell]
    #[arg(long)]
    noise_g: Option<f64>,
    /// Readings a second where the stream has no t column and no arrival time (a file)
    #[arg(long, default_value_t = 20.0)]
    rate: f64,
    /// Gravity modulus G in the units of the stream (1 = normalized)
    #[arg(long, default_value_t = 1.0)]
    g: f64,
    /// Earth-field modulus H in the units of the stream (1 = normalized)
    #[arg(long, default_value_t = 1.0)]
    h: f64,
    /// Adaptive mode's candidate orientations: the three profiles' (profiles), a 15° grid of the table (grid15), or a lab's list (a CSV with ai, am, ao columns)
    #[arg(long, value_name = "profiles|grid15|LIST.csv", default_value = "profiles")]
    candidates: String,
    /// Adaptive mode stops when every sensor-frame σ is at or below this (the stream's units) [default: the dual profile's worst σ at the module's noise]
    #[arg(long, value_name = "SIGMA", allow_hyphen_values = true)]
    target: Option<f64>,
}

/// The candidates of `--candidates`: a name, or a list file.
fn candidates(c: &str) -> Result<drillcal::design::adaptive::Candidates, String> {
    match SessionOptions::candidates_named(c) {
        Ok(c) => Ok(c),
        Err(e) if c.ends_with(".csv") || std::path::Path::new(c).is_file() => {
            let text = std::fs::read_to_string(c).map_err(|x| format!("--candidates {c}: {x} ({e})"))?;
            drillcal::acquire::read_list(&text)
                .map(drillcal::design::adaptive::Candidates::List)
                .map_err(|x| format!("--candidates {c}: {x}"))
        }
        Err(e) => Err(format!("--candidates: {e}")),
    }
}

/// The profile choice of `--profile`: a name, or a list file.
fn profile(p: &str) -> Result<ProfileChoice, String> {
    match ProfileChoice::named(p) {
        Ok(c) => Ok(c),
        Err(e) if p.ends_with(".csv") || std::path::Path::new(p).is_file() => {
            let text = std::fs::read_to_string(p).map_err(|x| format!("{p}: {x} ({e})"))?;
            drillcal::acquire::read_list(&text).map(ProfileChoice::List).map_err(|x| format!("{p}: {x}"))
        }
        Err(e) => Err(format!("--profile: {e}")),
    }
}

/// Where the bytes come from, and whether their arrival time is the time base.
enum Source {
    Reader(Box<dyn Read>),
    Port(Box<dyn serialport::SerialPort>),
}

fn open(a: &Args) -> Result<Source, String> {
    if let Some(p) = &a.port {
        let port = serialport::new(p, a.baud)
            .data_bits(serialport::DataBits::Eight)
            .parity(serialport::Parity::None)
            .stop_bits(serialport::StopBits::One)
            .timeout(std::time::Duration::from_millis(200))
            .open()
            .map_err(|e| format!("--port {p}: {e}"))?;
        return Ok(Source::Port(port));
    }
    match a.input.as_deref() {
        Some("-") | None => Ok(Source::Reader(Box::new(std::io::stdin()))),
        Some(f) => Ok(Source::Reader(Box::new(std::fs::File::open(f).map_err(|x| format!("{f}: {x}"))?))),
    }
}

/// What one read gave.
enum Got {
    Bytes(usize),
    /// Nothing yet (a port's timeout).
    Nothing,
    /// End of input or the port hung up, and why.
    End(Option<String>),
}

impl Source {
    fn read(&mut self, buf: &mut [u8]) -> Got {
        use std::io::ErrorKind::{Interrupted, TimedOut, WouldBlock};
        let r = match self {
            Source::Reader(r) => r.read(buf),
            Source::Port(p) => p.read(buf),
        };
        match r {
            Ok(0) => Got::End(None),
            Ok(n) => Got::Bytes(n),
            Err(e) if matches!(e.kind(), Interrupted | TimedOut | WouldBlock) => Got::Nothing,
            Err(e) => Got::End(Some(e.to_string())),
        }
    }
}

/// One event as a line of the terminal (none for readings).
/// A hand-held station's angles are the attitude as read (to 5°), so they are "about".
fn line(e: &Event, total: Option<usize>, handheld: bool) -> Option<String> {
    let of = total.map_or(String::new(), |n| format!("/{n}"));
    let about = if handheld { "about " } else { "" };
    Some(match e {
        Event::Reading(_) => return None,
        Event::Station { station: s } => format!(
            "station {}{of}: {about}ai {} am {} ao {}, {} readings, spread g {:.2e} h {:.2e}",
            s.index + 1,
            s.ai,
            s.am,
            s.ao,
            s.count,
            s.spread_g,
            s.spread_h
        ),
        Event::WrongOrientation { message, .. } | Event::Duplicate { message, .. } => format!("not taken: {message}"),
        Event::Refused(r) => format!("line {} refused: {}", r.line, r.message),
        Event::Calibrated { calibration: c } => format!(
            "calibration of {} stations: {}, worst σ {:.3e} (target {:.3e}, {})",
            c.stations, c.verdict, c.worst_sigma, c.target, c.limiting
        ),
        Event::Retake { reason, .. } => format!("retake: {reason}"),
        Event::Done { message } => format!("done: {message}"),
    })
}

pub fn run(a: Args) -> Result<(), String> {
    let mut o = SessionOptions::new(profile(&a.profile)?, dip::parse_dip(&a.dip).map_err(|x| format!("--dip: {x}"))?);
    (o.g, o.h) = (a.g, a.h);
    o.acquire.framing = Framing { columns: a.columns.clone(), prefix: a.prefix.clone() };
    o.acquire.window_s = a.window;
    o.acquire.noise_g = a.noise_g;
    o.acquire.rate_hz = a.rate;
    o.candidates = candidates(&a.candidates)?;
    o.set_target(a.target).map_err(|x| format!("--target: {x}"))?;
    let total = o.profile.orientations(o.dip_deg).ok().flatten().map(|l| l.len());
    let mut session = Session::new(o).map_err(|x| x.to_string())?;
    let raw_path = format!("{}.raw", a.session);
    let mut raw = std::fs::File::create(&raw_path).map_err(|x| format!("{raw_path}: {x}"))?;
    write_file(&a.session, &session.export_csv())?;
    let mut source = open(&a)?;
    let timed_by_arrival = matches!(source, Source::Port(_));
    let start = std::time::Instant::now();
    let mut buf = vec![0u8; 4096];
    let mut out = std::io::stdout().lock();
    let mut events;
    let ended = loop {
        let n = match source.read(&mut buf) {
            Got::Bytes(n) => n,
            Got::Nothing => continue,
            Got::End(why) => break why,
        };
        // the raw log first: nothing read is lost, whatever happens next
        raw.write_all(&buf[..n]).map_err(|x| format!("{raw_path}: {x}"))?;
        let arrival = timed_by_arrival.then(|| start.elapsed().as_secs_f64());
        events = session.push(&buf[..n], arrival);
        report(&events, total, &mut out, &mut raw, &session, &a.session)?;
        if session.done() {
            break None;
        }
    };
    events = if session.done() { vec![] } else { session.finish() };
    if let Some(why) = ended {
        let _ = writeln!(out, "the port hung up: {why}");
    }
    report(&events, total, &mut out, &mut raw, &session, &a.session)?;
    raw.sync_data().map_err(|x| format!("{raw_path}: {x}"))?;
    write_file(&a.session, &session.export_csv())
}

/// Prints the events; at a station, writes the session and flushes the raw log.
fn report(
    events: &[Event],
    total: Option<usize>,
    out: &mut impl Write,
    raw: &mut std::fs::File,
    s: &Session,
    path: &str,
) -> Result<(), String> {
    for e in events {
        if let Some(l) = line(e, total, s.options().profile == ProfileChoice::Handheld) {
            let _ = writeln!(out, "{l}");
        }
        if matches!(e, Event::Station { .. }) {
            raw.sync_data().map_err(|x| format!("{path}.raw: {x}"))?;
            write_file(path, &s.export_csv())?;
        }
    }
    // hand-held mode: what is still missing and the next shot, once a station's events are out
    if let Some(h) = events.iter().any(|e| matches!(e, Event::Station { .. })).then(|| s.snapshot().handheld).flatten() {
        if !h.enough {
            let _ = writeln!(out, "  missing: {}", h.missing.join("; "));
            let _ = writeln!(out, "  next: {}", h.guidance);
        }
    }
    let _ = out.flush();
    Ok(())
}
