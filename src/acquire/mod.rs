//! Live acquisition, below the calibration (SPEC §12): bytes off the wire framed into
//! readings ([`framing`]), dwells at rest found in them ([`dwell`], thresholds in
//! docs/MODEL.md §10.1), a dwell's orientation checked against the one expected
//! ([`orientation`]), the raw log kept byte for byte. [`Acquisition`] is the three in one:
//! chunks in, events out; the session above it ([`crate::live`]) decides what a dwell
//! becomes. Uses the intake (column names, numbers) and nothing above it.

pub mod dwell;
pub mod framing;
pub mod list;
pub mod orientation;

pub use dwell::{Dwell, RestDetector};
pub use framing::{Framed, Framer, Framing, Reading, Refusal};
pub use list::read_list;
pub use orientation::{check, read_orientation, WrongOrientation};

use crate::base::error::{Error, Parameter, Result};
use serde::Serialize;

/// The options of an acquisition.
#[derive(Debug, Clone)]
pub struct AcquireOptions {
    pub framing: Framing,
    /// The rest window (seconds).
    pub window_s: f64,
    /// The accelerometer's reading σ; `None`: from the first dwell.
    pub noise_g: Option<f64>,
    /// The readings' rate where a stream has no `t` column and no arrival time is known
    /// (a file replayed): reading k is at k / rate seconds.
    pub rate_hz: f64,
}

impl Default for AcquireOptions {
    fn default() -> Self {
        AcquireOptions { framing: Framing::default(), window_s: 2.0, noise_g: None, rate_hz: 20.0 }
    }
}

/// A reading as the live trace shows it: its time (seconds), the moduli of g and h, and
/// whether the module is at rest.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Trace {
    pub t: f64,
    pub g_norm: f64,
    pub h_norm: f64,
    pub rest: bool,
}

/// What a chunk gave. The session above passes readings and refusals on as they are
/// ([`crate::live::Event`] carries the same [`Trace`] and [`Refusal`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// A reading, at most ten a second.
    Reading(Trace),
    Dwell(Dwell),
    Refused(Refusal),
}

/// Framing, rest detection and the raw log of one stream.
pub struct Acquisition {
    framer: Framer,
    rest: RestDetector,
    raw: Vec<u8>,
    rate_hz: f64,
    readings: usize,
    refused: usize,
    /// The time of the last reading event sent.
    last_event: Option<f64>,
    last_rest: bool,
    scratch: Vec<Framed>,
}

/// Readings events at most this often (seconds).
const EVENT_INTERVAL_S: f64 = 0.1;

impl Acquisition {
    pub fn new(o: &AcquireOptions) -> Result<Acquisition> {
        if !(o.window_s.is_finite() && o.window_s > 0.0 && o.window_s <= 600.0) {
            return Err(Error::input(Parameter::Window, format!("must be between 0 and 600 s, got {}", o.window_s)));
        }
        if let Some(s) = o.noise_g {
            if !(s.is_finite() && s > 0.0) {
                return Err(Error::input(Parameter::NoiseG, format!("must be a positive number, got {s}")));
            }
        }
        if !(o.rate_hz.is_finite() && o.rate_hz > 0.0) {
            return Err(Error::input(Parameter::Options, format!("rate must be positive, got {}", o.rate_hz)));
        }
        Ok(Acquisition {
            framer: Framer::new(&o.framing)?,
            rest: RestDetector::new(o.window_s, o.noise_g),
            raw: vec![],
            rate_hz: o.rate_hz,
            readings: 0,
            refused: 0,
            last_event: None,
            last_rest: false,
            scratch: vec![],
        })
    }

    /// A chunk as it came off the wire, arrived at `arrival` seconds (`None`: unknown, the
    /// readings are then timed by their count at the options' rate). It is appended to
    /// the raw log before it is read.
    pub fn push(&mut self, chunk: &[u8], arrival: Option<f64>) -> Vec<Event> {
        self.raw.extend_from_slice(chunk);
        let mut framed = std::mem::take(&mut self.scratch);
        let t = arrival.unwrap_or(self.readings as f64 / self.rate_hz);
        self.framer.push(chunk, t, &mut framed);
        let out = self.take(&mut framed, arrival.is_none());
        self.scratch = framed;
        out
    }

    /// The end of the stream: a line cut short is refused.
    pub fn finish(&mut self) -> Vec<Event> {
        let mut framed = vec![];
        self.framer.finish(&mut framed);
        self.take(&mut framed, false)
    }

    fn take(&mut self, framed: &mut Vec<Framed>, by_count: bool) -> Vec<Event> {
        let mut out = vec![];
        for f in framed.drain(..) {
            match f {
                Framed::Reading(mut r) => {
                    if by_count && !self.framer.names().is_some_and(has_time) {
                        r.t = self.readings as f64 / self.rate_hz;
                    }
                    self.readings += 1;
                    let (t, g_norm, h_norm) = (r.t, norm(&r.g), norm(&r.h));
                    let dwell = self.rest.push(r);
                    let rest = self.rest.at_rest();
                    if rest != self.last_rest || self.last_event.is_none_or(|l| t - l >= EVENT_INTERVAL_S || t < l) {
                        out.push(Event::Reading(Trace { t, g_norm, h_norm, rest }));
                        self.last_event = Some(t);
                        self.last_rest = rest;
                    }
                    if let Some(d) = dwell {
                        out.push(Event::Dwell(d));
                    }
                }
                Framed::Refused(r) => {
                    self.refused += 1;
                    out.push(Event::Refused(r));
                }
                Framed::Header { .. } => {}
            }
        }
        out
    }

    /// Everything pushed, byte for byte.
    pub fn raw_log(&self) -> &[u8] {
        &self.raw
    }
    /// Lines read (ended) and lines refused.
    pub fn lines(&self) -> (usize, usize) {
        (self.framer.lines(), self.refused)
    }
    pub fn readings(&self) -> usize {
        self.readings
    }
    pub fn at_rest(&self) -> bool {
        self.rest.at_rest()
    }
    /// The accelerometer's reading σ per axis, once known.
    pub fn noise(&self) -> Option<[f64; 3]> {
        self.rest.noise()
    }
}

fn has_time(names: &[String]) -> bool {
    names.iter().any(|n| crate::intake::fields::column_of(n) == crate::intake::fields::Column::Time)
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}
