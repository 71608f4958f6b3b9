//! The calibration of the stations taken so far, with the existing calibrator
//! (crate::calibrate), and what the session shows of it: verdict, the worst sensor-frame
//! σ against the target, the parameter that sets it, the verdict's reasons, the stations
//! the gross-error test names. The stations go in as the exported CSV reads back (same
//! numbers, same lines), so `drillcal calibrate` on the export gives the same result.

use super::Station;
use crate::base::params::SF_NAMES;
use crate::base::samples::Samples;
use crate::calibrate::{Options, Report, TriadReport};
use serde::Serialize;

/// The live calibration as the session shows it.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Live {
    /// `pass`, `review` or `fail`.
    pub verdict: String,
    /// The worst sensor-frame standard error over both triads (field units).
    pub worst_sigma: f64,
    /// The σ to reach: the dual profile's worst at this calibration's noise ([`noise`],
    /// docs/MODEL.md §10.3); in adaptive mode the session stops once `worst_sigma` is at
    /// or below it.
    pub target: f64,
    /// The parameter that sets `worst_sigma`, in words.
    pub limiting: String,
    pub reasons: Vec<String>,
    /// Stations (indices) the gross-error test names.
    pub flagged: Vec<usize>,
    /// The fit's residual RMS per triad (field units).
    pub residual_rms_g: f64,
    pub residual_rms_h: f64,
    pub stations: usize,
}

/// The least number of stations before a calibration is tried (nine parameters a triad).
pub const MIN_STATIONS: usize = 9;

/// The first line of the export that holds a station (line 1 is the header).
pub const FIRST_LINE: usize = 2;

/// The stations as samples, line `FIRST_LINE + k` for station k, angles the ones asked for.
pub fn samples(stations: &[Station]) -> Samples {
    Samples {
        lines: (0..stations.len()).map(|k| (FIRST_LINE + k) as u32).collect(),
        g: Some(stations.iter().map(|s| s.g).collect()),
        h: Some(stations.iter().map(|s| s.h).collect()),
        angles: Some(stations.iter().map(|s| [s.ai, s.am, s.ao]).collect()),
        ..Default::default()
    }
}

/// The stations as samples without table angles (hand-held mode: the calibrator then runs
/// the sensor frames and the relative step, docs/MODEL.md §3.4), lines as [`samples`].
pub fn samples_without_angles(stations: &[Station]) -> Samples {
    Samples { angles: None, ..samples(stations) }
}

/// The calibration options of a session: its dip and field moduli, the rest as
/// `drillcal calibrate` defaults them.
pub fn options(dip_deg: f64, g: f64, h: f64) -> Options {
    Options { dip_deg: Some(dip_deg), g, h, ..Default::default() }
}

/// The calibration of `stations`, when they determine every parameter (`None` before).
pub fn calibrate(stations: &[Station], o: &Options) -> Option<Report> {
    calibrate_samples(&samples(stations), o)
}

/// The calibration of stations given as samples (one row a station), when they determine
/// every parameter.
pub fn calibrate_samples(s: &Samples, o: &Options) -> Option<Report> {
    if s.lines.len() < MIN_STATIONS {
        return None;
    }
    let r = crate::calibrate::calibrate(s, o).ok()?;
    let determined = |t: &Option<TriadReport>| t.as_ref().is_some_and(|t| t.unobservable.is_empty());
    (determined(&r.accelerometer) && determined(&r.magnetometer)).then_some(r)
}

/// The worst sensor-frame σ of a report and the parameter that sets it.
pub fn worst(r: &Report) -> (f64, String) {
    let mut w = (0.0, String::new());
    for (sensor, t) in [("accelerometer", &r.accelerometer), ("magnetometer", &r.magnetometer)] {
        let Some(t) = t else { continue };
        for name in SF_NAMES {
            if let Some(Some(s)) = t.std_err.get(name) {
                if *s > w.0 {
                    w = (*s, format!("{sensor} {}", words(name)));
                }
            }
        }
    }
    w
}

/// A sensor-frame parameter in words (`b_x` → "x bias").
fn words(name: &str) -> String {
    match name.split_once('_') {
        Some(("b", a)) => format!("{a} bias"),
        Some(("m", ij)) if ij.len() == 2 && ij[..1] == ij[1..] => format!("{} scale", &ij[..1]),
        Some(("m", ij)) => format!("{ij} misalignment"),
        _ => name.to_string(),
    }
}

/// The sensor-frame parameters of a report in the nine-parameter order (design's estimate).
pub fn estimate(r: &Report) -> Option<[[f64; 9]; 2]> {
    let of = |t: &Option<TriadReport>| -> Option<[f64; 9]> {
        let t = t.as_ref()?;
        let mut p = [0.0; 9];
        for (k, name) in SF_NAMES.iter().enumerate() {
            p[k] = if k < 6 { *t.m.get(*name)? } else { t.bias[k - 6] };
        }
        Some(p)
    };
    Some([of(&r.accelerometer)?, of(&r.magnetometer)?])
}

/// Each triad's noise per station as the report's standard errors use it (field units):
/// the pooled residual σ̂ (`noise_estimate`, raw units, docs/MODEL.md §3.6) times the scale
/// of M (the geometric mean of its diagonal: raw units to field units). `None` where a
/// triad is missing or has none.
pub fn noise(r: &Report) -> Option<[f64; 2]> {
    let of = |t: &Option<TriadReport>| {
        let t = t.as_ref()?;
        let scale = (t.m.get("m_xx")? * t.m.get("m_yy")? * t.m.get("m_zz")?).cbrt();
        let s = t.noise_estimate * scale;
        (s.is_finite() && s > 0.0).then_some(s)
    };
    Some([of(&r.accelerometer)?, of(&r.magnetometer)?])
}

/// The session's view of a report; `target` as [`Live::target`].
pub fn live(r: &Report, target: f64, stations: usize) -> Live {
    let (worst_sigma, limiting) = worst(r);
    let mut flagged: Vec<usize> = r.excluded_rows.iter().map(|e| e.line.saturating_sub(FIRST_LINE)).collect();
    flagged.sort_unstable();
    flagged.dedup();
    Live {
        verdict: r.verdict.status.name().to_string(),
        worst_sigma,
        target,
        limiting,
        reasons: r.verdict.reasons.iter().map(|x| x.message.clone()).collect(),
        flagged,
        residual_rms_g: r.accelerometer.as_ref().map_or(0.0, |t| t.residual_rms),
        residual_rms_h: r.magnetometer.as_ref().map_or(0.0, |t| t.residual_rms),
        stations,
    }
}

#[cfg(test)]
mod tests {
    use super::words;

    #[test]
    fn parameters_in_words() {
        assert_eq!(words("b_x"), "x bias");
        assert_eq!(words("m_yy"), "y scale");
        assert_eq!(words("m_xz"), "xz misalignment");
    }
}
