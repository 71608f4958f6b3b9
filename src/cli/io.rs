//! Files, JSON and the small text formats the commands share.

use drillcal::base::error::Parameter;
use drillcal::base::params::Sensor;
use drillcal::calibrate::Warning;

/// Opens a file for reading in blocks, refusing one larger than the CSV limit before reading it.
/// The length of an opened file (0 if the system cannot say).
pub fn file_len(f: &std::io::BufReader<std::fs::File>) -> usize {
    f.get_ref().metadata().map_or(0, |m| m.len() as usize)
}

pub fn open_file(path: &str) -> Result<std::io::BufReader<std::fs::File>, String> {
    let file = std::fs::File::open(path).map_err(|x| format!("{path}: {x}"))?;
    let meta = file.metadata().map_err(|x| format!("{path}: {x}"))?;
    let max = drillcal::intake::limits::MAX_BYTES;
    if meta.len() > max as u64 {
        return Err(format!("{path}: the file is too large: {:.1} MiB (limit {} MiB)", meta.len() as f64 / 1048576.0, max >> 20));
    }
    Ok(std::io::BufReader::with_capacity(1 << 16, file))
}

/// Reads a whole text file (a calibration JSON), with the size limit of [`open_file`].
pub fn read_text(path: &str) -> Result<String, String> {
    use std::io::Read;
    let mut text = String::new();
    open_file(path)?.read_to_string(&mut text).map_err(|x| format!("{path}: {x}"))?;
    Ok(text)
}

/// Writes to standard output; a closed pipe (`drillcal … | head`) ends the output quietly.
pub fn print(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}

pub fn write_file(path: &str, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|x| format!("{path}: {x}"))
}

/// Writes `v` as pretty JSON and a newline to standard output, streamed (a large report is
/// never one string); a closed pipe ends the output quietly.
pub fn print_json<T: serde::Serialize>(v: &T) -> Result<(), String> {
    use std::io::Write;
    let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    match serde_json::to_writer_pretty(&mut out, v) {
        Err(e) if !e.is_io() => return Err(format!("internal: {e}")),
        _ => {}
    }
    let _ = out.write_all(b"\n").and_then(|()| out.flush());
    Ok(())
}

pub fn json<T: serde::Serialize>(v: &T) -> Result<String, String> {
    serde_json::to_string_pretty(v).map_err(|x| format!("internal: {x}"))
}

/// Today's date (UTC) as `YYYY-MM-DD`.
pub fn today() -> String {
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

/// Seconds as `m:ss`.
pub fn mmss(s: f64) -> String {
    let t = s.round() as i64;
    format!("{}:{:02}", t / 60, t % 60)
}

fn axes_flag(sensor: Sensor) -> &'static str {
    match sensor {
        Sensor::Accelerometer => "--g-axes",
        Sensor::Magnetometer => "--h-axes",
    }
}

/// A warning in the command line's words: the core's message and the flag to change.
pub fn warning_line(w: &Warning) -> String {
    format!("warning: {w}{}", hint(w))
}

/// An error with the flags that change what it names (the core names them in words).
pub fn error_line(e: &drillcal::Error) -> String {
    let flags = match e {
        drillcal::Error::Input { parameter, .. } => match parameter {
            Parameter::LimitsB => " [--h-units for the magnetometer's unit, --reference-field, or --limits b=…]",
            Parameter::Correct => " [--reference-field and --reference-dip, or --lat/--lon/--date]",
            Parameter::Errormodel => " [--g-units / --h-units]",
            Parameter::SurveyHeader => " [or --lat --lon --date]",
            Parameter::Declination => " [--declination, or --lat/--lon/--date]",
            _ => "",
        },
        _ => "",
    };
    format!("{e}{flags}")
}

/// What to change on the command line about a warning or note: the core's messages name
/// what to give in neutral words, the CLI names its flags.
pub fn hint(w: &Warning) -> String {
    match w {
        Warning::AxesNotShared { mapping, .. } => format!("; set --h-axes={mapping} (and --g-axes so the roll axis is z)"),
        Warning::XAlignNeedsDip { .. } => ": give --dip".into(),
        Warning::DipNotChecked => " [--reference-dip, or --lat/--lon/--date]".into(),
        Warning::ReferenceIsCalibration => " [--reference-field and --reference-dip, or --lat/--lon/--date]".into(),
        Warning::UnitAssumed { sensor, .. } => format!(" [--{}-units]", sensor.letter()),
        _ => match w.suggested_mapping() {
            Some((sensor, mapping)) => format!(": use {}={mapping}", axes_flag(sensor)),
            None => String::new(),
        },
    }
}

/// Where and when, for the World Magnetic Model: `--lat --lon [--date] [--height]`.
#[derive(clap::Args)]
pub struct PlaceArgs {
    /// Latitude (°N), for the World Magnetic Model's field and dip
    #[arg(long, allow_hyphen_values = true, requires = "lon")]
    pub lat: Option<String>,
    /// Longitude (°E)
    #[arg(long, allow_hyphen_values = true, requires = "lat")]
    pub lon: Option<String>,
    /// Date, YYYY-MM-DD [default: today]
    #[arg(long, requires = "lat")]
    pub date: Option<String>,
    /// Height above the WGS 84 ellipsoid (m)
    #[arg(long, default_value_t = 0.0, requires = "lat")]
    pub height: f64,
}

impl PlaceArgs {
    /// The place, where latitude and longitude are given (the date today unless given).
    pub fn place(&self) -> Result<Option<drillcal::field::apply::Place>, String> {
        let (Some(lat), Some(lon)) = (&self.lat, &self.lon) else { return Ok(None) };
        Ok(Some(drillcal::field::apply::Place {
            lat_deg: drillcal::base::dip::parse_angle(lat, Parameter::Lat).map_err(|x| x.to_string())?,
            lon_deg: drillcal::base::dip::parse_angle(lon, Parameter::Lon).map_err(|x| x.to_string())?,
            height_m: self.height,
            date: self.date.clone().unwrap_or_else(today),
        }))
    }
}
