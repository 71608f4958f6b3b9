//! The live session (SPEC §12): one state machine behind the CLI (`drillcal acquire`) and
//! the page (wasm::acquire). Chunks of the stream go in ([`Session::push`]); the
//! acquisition below ([`crate::acquire`]) frames them and finds dwells; here a dwell in
//! the orientation asked for becomes a station, and from the first set that determines
//! every parameter each new station recalibrates with the calibrator
//! ([`calibration`]); a station the gross-error test names is offered for a retake. The
//! session exports the stations CSV ([`export`]) that `drillcal calibrate` reads to the
//! same result, and the raw log that replays to the same session.

pub mod adaptive;
pub mod calibration;
pub mod demo;
pub mod export;
pub mod handheld;
pub mod options;
pub mod plan;

pub use calibration::Live;
pub use options::{ProfileChoice, SessionOptions};

use crate::acquire::{self, Acquisition};
use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::Orientation;
use serde::Serialize;

/// A station taken.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Station {
    pub index: usize,
    /// The orientation asked for (degrees); in hand-held mode the one the module reads,
    /// to 5° (docs/MODEL.md §10.2).
    pub ai: f64,
    pub am: f64,
    pub ao: f64,
    /// Readings averaged.
    pub count: usize,
    /// The dwell's mean readings.
    pub g: [f64; 3],
    pub h: [f64; 3],
    /// The largest axis standard deviation of its readings.
    pub spread_g: f64,
    pub spread_h: f64,
    pub t_start: f64,
    pub t_end: f64,
}

impl Station {
    /// The station a dwell makes, numbered `index`, at the orientation `at`.
    fn of_dwell(index: usize, at: &Orientation, d: &acquire::Dwell) -> Station {
        Station {
            index,
            ai: at.alpha_i_deg,
            am: at.alpha_m_deg,
            ao: at.alpha_o_deg,
            count: d.count,
            g: d.g,
            h: d.h,
            spread_g: d.spread_g,
            spread_h: d.spread_h,
            t_start: d.t_start,
            t_end: d.t_end,
        }
    }
}

/// Table angles (degrees).
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Angles {
    pub ai: f64,
    pub am: f64,
    pub ao: f64,
}

impl From<Orientation> for Angles {
    fn from(o: Orientation) -> Angles {
        Angles { ai: o.alpha_i_deg, am: o.alpha_m_deg, ao: o.alpha_o_deg }
    }
}

/// What happened, in order. Readings and refusals are the acquisition's own
/// ([`acquire::Trace`], [`acquire::Refusal`]), passed on as they came.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Event {
    /// A reading (at most ten a second): its moduli and the rest state.
    Reading(acquire::Trace),
    Station {
        station: Station,
    },
    WrongOrientation {
        expected: Angles,
        reads: Angles,
        message: String,
    },
    /// Hand-held mode: a shot that repeats station `of` (not taken).
    Duplicate {
        of: usize,
        message: String,
    },
    /// A line that did not parse.
    Refused(acquire::Refusal),
    Calibrated {
        calibration: Live,
    },
    /// The gross-error test names station `index`.
    Retake {
        index: usize,
        reason: String,
    },
    Done {
        message: String,
    },
}

/// The orientation asked for next.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Next {
    pub ai: f64,
    pub am: f64,
    pub ao: f64,
    /// In words, for the operator.
    pub words: String,
}

/// Lines read and refused.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Lines {
    pub read: usize,
    pub refused: usize,
}

/// The session as the page draws it.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Snapshot {
    pub next: Option<Next>,
    pub stations: Vec<Station>,
    pub lines: Lines,
    pub rest: bool,
    pub calibration: Option<Live>,
    pub done: bool,
    pub coverage: coverage::Coverage,
    /// Hand-held mode's coverage, what it still lacks and the next shot (`None` on a table).
    pub handheld: Option<handheld::Handheld>,
}

pub mod coverage;

/// A session.
pub struct Session {
    options: SessionOptions,
    acquisition: Acquisition,
    /// The orientations asked for (`None`: hand-held mode, which asks for none).
    plan: Option<plan::Plan>,
    stations: Vec<Station>,
    calibration: Option<Live>,
    /// The dual profile's worst σ per unit station noise, per triad (the target's scale).
    dual_worst: [f64; 2],
    /// Stations already offered for a retake (by t_start, which a retake does not reuse).
    offered: Vec<f64>,
    done: bool,
}

impl Session {
    pub fn new(options: SessionOptions) -> Result<Session> {
        crate::base::validate::dip(options.dip_deg)?;
        let acquisition = Acquisition::new(&options.acquire)?;
        let plan = match options.profile {
            ProfileChoice::Handheld => None,
            _ => Some(plan::Plan::new(&options.profile, options.dip_deg, options.acquire.noise_g.unwrap_or(1e-3), &options.candidates)?),
        };
        let dual_worst = crate::design::adaptive::dual_worst(options.dip_deg)?;
        Ok(Session { options, acquisition, plan, stations: vec![], calibration: None, dual_worst, offered: vec![], done: false })
    }

    /// A chunk as it came off the wire, split anywhere, arrived at `arrival` seconds
    /// (`None`: unknown); appended to the raw log before it is read.
    pub fn push(&mut self, chunk: &[u8], arrival: Option<f64>) -> Vec<Event> {
        let events = self.acquisition.push(chunk, arrival);
        self.handle(events)
    }

    /// The end of the stream (end of input, a port that hung up).
    pub fn finish(&mut self) -> Vec<Event> {
        let events = self.acquisition.finish();
        let mut out = self.handle(events);
        if !self.done {
            let of = self.plan.as_ref().and_then(|p| p.total).map_or(String::new(), |n| format!(" of {n}"));
            out.push(Event::Done { message: format!("the stream ended after {}{of} stations", self.stations.len()) });
        }
        out
    }

    fn handle(&mut self, events: Vec<acquire::Event>) -> Vec<Event> {
        let mut out = vec![];
        for e in events {
            match e {
                acquire::Event::Reading(r) => out.push(Event::Reading(r)),
                acquire::Event::Refused(r) => out.push(Event::Refused(r)),
                acquire::Event::Dwell(d) => self.dwell(d, &mut out),
            }
        }
        out
    }

    /// A dwell: a station if it is in the orientation asked for, named otherwise.
    fn dwell(&mut self, d: acquire::Dwell, out: &mut Vec<Event>) {
        let Some(plan) = &self.plan else { return self.handheld_dwell(d, out) };
        let Some(expected) = plan.next().filter(|_| !self.done) else { return };
        if let Err(w) = acquire::check(&d.g, &d.h, &expected, self.options.dip_deg) {
            out.push(Event::WrongOrientation { expected: w.expected.into(), reads: w.reads.into(), message: w.message });
            return;
        }
        let station = Station::of_dwell(self.stations.len(), &expected, &d);
        self.stations.push(station.clone());
        if let Some(p) = &mut self.plan {
            p.taken();
        }
        out.push(Event::Station { station });
        self.recalibrate(out);
        if self.plan.as_ref().is_some_and(plan::Plan::done) {
            self.done = true;
            let verdict = self.calibration.as_ref().map_or(String::new(), |c| format!("; verdict {}", c.verdict));
            out.push(Event::Done { message: format!("all {} stations taken{verdict}", self.stations.len()) });
        }
    }

    /// The calibration of the stations so far, and the retakes it asks for. Its target and
    /// adaptive mode's stop are in the calibration's own σ (docs/MODEL.md §4.6, §10.3).
    fn recalibrate(&mut self, out: &mut Vec<Event>) {
        let o = calibration::options(self.options.dip_deg, self.options.g, self.options.h);
        let report = match self.plan {
            Some(_) => calibration::calibrate(&self.stations, &o),
            None if self.stations.len() >= handheld::MIN_STATIONS => {
                calibration::calibrate_samples(&calibration::samples_without_angles(&self.stations), &o)
            }
            None => None,
        };
        let taken: Vec<Orientation> = self.stations.iter().map(|s| Orientation::new(s.ai, s.am, s.ao)).collect();
        let estimate = report.as_ref().and_then(calibration::estimate);
        let noise = report.as_ref().and_then(calibration::noise).or_else(|| self.station_noise().map(|s| [s, s]));
        let live = report.as_ref().map(|r| calibration::live(r, self.target(noise), self.stations.len()));
        // Enough is the target met by a calibration the verdict does not fail: nine stations
        // meet the target at most dips but determine the sensor frame exactly, with nothing
        // left to check it (docs/MODEL.md §4.6), so the session asks for a tenth.
        let judged = report.as_ref().is_some_and(|r| r.verdict.status != crate::calibrate::verdict::Status::Fail);
        let done = judged && live.as_ref().is_some_and(|l| l.worst_sigma <= l.target);
        if let Err(e) = self.plan.as_mut().map_or(Ok(()), |p| p.update(&taken, estimate.as_ref(), noise, done)) {
            out.push(Event::Done { message: format!("adaptive mode stopped: {e}") });
            self.done = true;
        }
        let (Some(r), Some(live)) = (report, live) else {
            self.calibration = None;
            return;
        };
        for &k in &live.flagged {
            let Some(s) = self.stations.get(k) else { continue };
            if self.offered.contains(&s.t_start) {
                continue;
            }
            self.offered.push(s.t_start);
            let sigma =
                r.excluded_rows.iter().filter(|e| e.line == k + calibration::FIRST_LINE).map(|e| e.residual_sigma).fold(0.0, f64::max);
            let at = if self.plan.is_some() { "" } else { "about " };
            let reason =
                format!("station {} ({at}ai {} am {} ao {}) is a suspected gross error: residual {sigma:.1} σ", k + 1, s.ai, s.am, s.ao);
            out.push(Event::Retake { index: k, reason });
        }
        out.push(Event::Calibrated { calibration: live.clone() });
        self.calibration = Some(live);
    }

    /// The worst σ to reach: the one given, else the dual profile's at each triad's station
    /// σ `noise` (the calibration's; 0 when unknown).
    fn target(&self, noise: Option<[f64; 2]>) -> f64 {
        self.options.target.unwrap_or_else(|| noise.map_or(0.0, |[g, h]| (self.dual_worst[0] * g).max(self.dual_worst[1] * h)))
    }

    /// A station's σ: the accelerometer reading σ (mean over its axes) over √(mean count).
    fn station_noise(&self) -> Option<f64> {
        let sigma = self.acquisition.noise()?.iter().sum::<f64>() / 3.0;
        let n = self.stations.iter().map(|s| s.count).sum::<usize>() as f64 / self.stations.len().max(1) as f64;
        Some(sigma / n.max(1.0).sqrt())
    }

    /// Drops station `index`: its orientation is asked for next again.
    pub fn retake(&mut self, index: usize) -> Result<Snapshot> {
        if index >= self.stations.len() {
            return Err(Error::input(
                Parameter::StationIndex,
                format!("there is no station {index} (the session has {})", self.stations.len()),
            ));
        }
        let s = self.stations.remove(index);
        for (k, st) in self.stations.iter_mut().enumerate() {
            st.index = k;
        }
        if let Some(p) = &mut self.plan {
            p.retake(Orientation::new(s.ai, s.am, s.ao));
        }
        self.done = false;
        let mut ignored = vec![];
        self.recalibrate(&mut ignored);
        Ok(self.snapshot())
    }

    pub fn snapshot(&self) -> Snapshot {
        let (read, refused) = self.acquisition.lines();
        let plan = self.plan.as_ref();
        let next = plan.and_then(plan::Plan::next).filter(|_| !self.done).map(|o| Next {
            ai: o.alpha_i_deg,
            am: o.alpha_m_deg,
            ao: o.alpha_o_deg,
            words: format!(
                "inner (roll) {}°, middle (inclination) {}°, outer (azimuth) {}°{}",
                o.alpha_i_deg,
                o.alpha_m_deg,
                o.alpha_o_deg,
                plan.and_then(plan::Plan::words).map_or(String::new(), |w| format!(" — {w}"))
            ),
        });
        Snapshot {
            next,
            stations: self.stations.clone(),
            lines: Lines { read, refused },
            rest: self.acquisition.at_rest(),
            calibration: self.calibration.clone(),
            done: self.done,
            coverage: coverage::of(&self.stations),
            handheld: self.plan.is_none().then(|| self.handheld_status()),
        }
    }

    pub fn stations(&self) -> &[Station] {
        &self.stations
    }
    pub fn calibration(&self) -> Option<&Live> {
        self.calibration.as_ref()
    }
    pub fn done(&self) -> bool {
        self.done
    }
    /// The stations CSV that `drillcal calibrate` reads.
    pub fn export_csv(&self) -> String {
        match self.plan {
            Some(_) => export::stations_csv(&self.stations),
            None => export::handheld_csv(&self.stations),
        }
    }
    /// Everything pushed, byte for byte.
    pub fn raw_log(&self) -> &[u8] {
        self.acquisition.raw_log()
    }
    pub fn options(&self) -> &SessionOptions {
        &self.options
    }
}
