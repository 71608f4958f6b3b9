//! The Acquire view's door to the live session ([`crate::live`]): the session as a JS
//! object whose methods translate (options and results as plain objects), and the Demo
//! device (its stream, or its operator who follows an adaptive session). The page stores each chunk (its raw log) before it pushes it.

use super::{err, to_js, Failure};
use crate::base::error::Parameter;
use crate::base::geometry::Orientation;
use crate::live::demo::Demo;
use crate::live::{Session, SessionOptions};
use wasm_bindgen::prelude::*;

/// Options object (snake_case) → JSON value for the core's reader.
fn value(options: JsValue) -> Result<serde_json::Value, Failure> {
    serde_wasm_bindgen::from_value(options).map_err(|e| Failure::input(Parameter::Options, e.to_string().trim_start_matches("Error: ")))
}

/// A live session: `new AcquireSession({profile, dip_deg, h_nt?, columns?, prefix?,
/// window_s?, noise_g?, candidates?, target?})`.
#[wasm_bindgen]
pub struct AcquireSession {
    inner: Session,
}

#[wasm_bindgen]
impl AcquireSession {
    #[wasm_bindgen(constructor)]
    pub fn new(options: JsValue) -> Result<AcquireSession, Failure> {
        let o = SessionOptions::from_data(&value(options)?).map_err(err)?;
        Ok(AcquireSession { inner: Session::new(o).map_err(err)? })
    }

    /// A raw text chunk as it came off the wire (split anywhere); `arrival_s`: when it
    /// arrived (seconds; leave it out to time readings by their count) → the events.
    pub fn push(&mut self, text: &str, arrival_s: Option<f64>) -> Result<JsValue, Failure> {
        to_js(&self.inner.push(text.as_bytes(), arrival_s))
    }

    /// The end of the stream (the port closed): a line cut short is refused → the events.
    pub fn finish(&mut self) -> Result<JsValue, Failure> {
        to_js(&self.inner.finish())
    }

    pub fn snapshot(&self) -> Result<JsValue, Failure> {
        to_js(&self.inner.snapshot())
    }

    /// Drops station `index`; its orientation is asked for next again.
    pub fn retake(&mut self, index: usize) -> Result<JsValue, Failure> {
        to_js(&self.inner.retake(index).map_err(err)?)
    }

    /// The stations CSV that `drillcal calibrate` reads to the same result.
    pub fn export_csv(&self) -> String {
        self.inner.export_csv()
    }

    /// Everything pushed, as pushed.
    pub fn raw_log(&self) -> String {
        String::from_utf8_lossy(self.inner.raw_log()).into_owned()
    }
}

/// The demo device: a simulated module's timed stream through a profile
/// (`{profile, dip_deg, seed, dwell_s?, rate_hz?, wrong_every?, vibration?, noise?}`).
#[wasm_bindgen]
pub fn simulate_stream(options: JsValue) -> Result<String, Failure> {
    Ok(crate::live::options::demo_stream(&value(options)?).map_err(err)?.text)
}

/// The Demo device as the page's worker plays it ([`crate::live::demo`]): `new
/// DemoDevice({profile, dip_deg, seed, …, asked?})`, `start()` the text to send now,
/// `follows` whether the operator then waits for `go(stations, ai, am, ao)` (the session's
/// next orientation, handed on as the operator reads it; "" when asked already), `asked()`
/// what it was asked (the page keeps it with the session, to rebuild the device).
#[wasm_bindgen]
pub struct DemoDevice {
    inner: Demo,
}

#[wasm_bindgen]
impl DemoDevice {
    #[wasm_bindgen(constructor)]
    pub fn new(options: JsValue) -> Result<DemoDevice, Failure> {
        Ok(DemoDevice { inner: Demo::new(&value(options)?).map_err(err)? })
    }

    pub fn start(&mut self) -> String {
        self.inner.start()
    }

    #[wasm_bindgen(getter)]
    pub fn follows(&self) -> bool {
        self.inner.follows()
    }

    pub fn go(&mut self, stations: usize, ai: f64, am: f64, ao: f64) -> String {
        self.inner.go(stations, Orientation::new(ai, am, ao))
    }

    pub fn asked(&self) -> Result<JsValue, Failure> {
        to_js(&self.inner.asked())
    }
}
