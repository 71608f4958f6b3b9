//! The page's Demo device (SPEC §12, "A device to try it without one"): the simulated
//! module behind the same reader as a serial port. For a fixed profile it is the recorded
//! stream of [`super::options::demo_stream`]. In adaptive mode no stream can be recorded
//! ahead, since the session chooses each station from the ones before: the device's
//! operator follows the session instead. The page hands it the session's next orientation
//! as an operator reads it off the screen ([`Demo::go`]), and the operator turns the table
//! there and dwells ([`Operator::follow`]). What it was asked is kept ([`Demo::asked`]), so
//! a device rebuilt from the same options and asks writes the same text again (a reconnect
//! or a resumed session goes on where it stopped).

use super::options::{stream_options, ProfileChoice, SessionOptions};
use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::Orientation;
use crate::simulate::stream::{Operator, HEADER};
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// One orientation the operator was asked for, and how many stations the session had then.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Asked {
    pub ai: f64,
    pub am: f64,
    pub ao: f64,
    pub stations: usize,
}

/// The Demo device.
pub struct Demo {
    /// What it has to send and has not given yet.
    text: String,
    /// The operator who follows the session (adaptive mode); `None`: a recorded stream.
    operator: Option<Operator>,
    asked: Vec<Asked>,
}

impl Demo {
    /// From the page's options (those of [`super::options::demo_stream`], and `asked`: the
    /// asks of this session so far, replayed).
    pub fn new(v: &Value) -> Result<Demo> {
        let o = SessionOptions::from_data(v)?;
        // a fixed profile and hand-held mode (shots anywhere, asked for nothing) play a stream
        if o.profile == ProfileChoice::Handheld || o.profile.orientations(o.dip_deg)?.is_some() {
            return Ok(Demo { text: super::options::demo_stream(v)?.text, operator: None, asked: vec![] });
        }
        let asked: Vec<Asked> = match v.get("asked") {
            None | Some(Value::Null) => vec![],
            Some(a) => serde_json::from_value(a.clone())
                .map_err(|e| Error::input(Parameter::Options, format!("asked is a list of {{ai, am, ao, stations}}: {e}")))?,
        };
        let mut operator = Operator::new(&stream_options(v, o.dip_deg))?;
        for a in &asked {
            operator.follow(&Orientation::new(a.ai, a.am, a.ao));
        }
        let text = format!("{HEADER}{}", operator.take_text());
        Ok(Demo { text, operator: Some(operator), asked })
    }

    /// The text to send now: the whole recorded stream, or the header and the asks replayed.
    pub fn start(&mut self) -> String {
        std::mem::take(&mut self.text)
    }

    /// Whether the operator follows the session (then the stream never ends by itself).
    pub fn follows(&self) -> bool {
        self.operator.is_some()
    }

    /// The session, with `stations` taken, asks for `next`: the text of the operator turning
    /// the table there and dwelling (set wrong first now and then, as the options say).
    /// Empty when this was asked already at this station count (the page hands on every
    /// snapshot), and for a recorded stream.
    pub fn go(&mut self, stations: usize, next: Orientation) -> String {
        let Some(op) = &mut self.operator else { return String::new() };
        let ask = Asked { ai: next.alpha_i_deg, am: next.alpha_m_deg, ao: next.alpha_o_deg, stations };
        if self.asked.last() == Some(&ask) {
            return String::new();
        }
        self.asked.push(ask);
        op.follow(&next);
        op.take_text()
    }

    /// What the operator was asked, in order.
    pub fn asked(&self) -> &[Asked] {
        &self.asked
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::live::{Event, Session};

    /// A hand-held Demo device is the hand-held stream (the session asks for no orientation,
    /// so an operator following it would never move).
    #[test]
    fn a_hand_held_device_plays_its_stream() {
        let v = serde_json::json!({"profile": "handheld", "dip_deg": 73, "seed": 4});
        let mut demo = Demo::new(&v).unwrap();
        assert!(!demo.follows());
        let text = demo.start();
        assert_eq!(text, super::super::options::demo_stream(&v).unwrap().text);
        assert!(text.lines().count() > 1000, "{} lines", text.lines().count());
    }

    /// The operator follows an adaptive session to its stop; a device rebuilt from the asks
    /// writes the same text; a fixed profile's device is its recorded stream.
    #[test]
    fn the_operator_follows_an_adaptive_session() {
        let v = serde_json::json!({"profile": "adaptive", "dip_deg": 73, "seed": 4, "wrong_every": 4});
        let mut demo = Demo::new(&v).unwrap();
        assert!(demo.follows());
        let mut s = Session::new(SessionOptions::from_data(&v).unwrap()).unwrap();
        let mut text = demo.start();
        let mut wrong = 0;
        s.push(text.as_bytes(), None);
        while let Some(next) = s.snapshot().next {
            assert!(demo.asked().len() < 30, "the session did not stop");
            let n = s.stations().len();
            let said = demo.go(n, Orientation::new(next.ai, next.am, next.ao));
            assert_eq!(demo.go(n, Orientation::new(next.ai, next.am, next.ao)), "", "asked once");
            text.push_str(&said);
            wrong += s.push(said.as_bytes(), None).iter().filter(|e| matches!(e, Event::WrongOrientation { .. })).count();
        }
        assert!(s.done() && (9..24).contains(&s.stations().len()), "{} stations", s.stations().len());
        assert_eq!(demo.asked().len(), s.stations().len());
        assert_eq!(wrong, s.stations().len() / 4);
        let mut again = v.clone();
        again["asked"] = serde_json::to_value(demo.asked()).unwrap();
        assert_eq!(Demo::new(&again).unwrap().start(), text);
        let mut fixed = Demo::new(&serde_json::json!({"profile": "common", "dip_deg": 73, "seed": 2})).unwrap();
        assert!(!fixed.follows());
        assert_eq!(fixed.go(0, Orientation::new(0.0, 90.0, 0.0)), "");
        assert_eq!(
            fixed.start(),
            super::super::options::demo_stream(&serde_json::json!({"profile": "common", "dip_deg": 73, "seed": 2})).unwrap().text
        );
        assert!(Demo::new(&serde_json::json!({"profile": "adaptive", "dip_deg": 73, "asked": 3})).is_err());
    }
}
