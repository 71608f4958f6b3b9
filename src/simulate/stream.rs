//! A timed stream of a simulated module carried through a profile by an operator (SPEC
//! §12 "A device to try it without one"): the table turns from one orientation to the next
//! at a steady rate, dwells, the table vibrates a little, and now and then the operator
//! sets a wrong orientation first, dwells there, and then corrects it. Lines
//! `t,gx,gy,gz,hx,hy,hz` at a fixed rate; the module's truth is kept.

use super::truth::{ErrorSizes, TriadTruth};
use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::{wrap_deg, Orientation};
use crate::base::rng::Rng;
use std::fmt::Write;

/// The operator and the module.
#[derive(Debug, Clone)]
pub struct StreamOptions {
    pub dip_deg: f64,
    pub seed: u64,
    /// Readings a second.
    pub rate_hz: f64,
    /// Seconds at rest in each orientation.
    pub dwell_s: f64,
    /// Every N-th station is first set in a wrong orientation (a dwell there, then the right
    /// one); `None`: never.
    pub wrong_every: Option<usize>,
    /// Extra accelerometer noise σ while the table stands (its vibration), field units.
    pub vibration: f64,
    /// Reading noise σ of both triads (unit field).
    pub noise: f64,
    /// The table's turning rate (degrees a second).
    pub turn_rate_deg_s: f64,
}

impl Default for StreamOptions {
    fn default() -> Self {
        StreamOptions {
            dip_deg: 73.0,
            seed: 1,
            rate_hz: 20.0,
            dwell_s: 3.0,
            wrong_every: None,
            vibration: 0.0,
            noise: 1e-3,
            turn_rate_deg_s: 30.0,
        }
    }
}

/// The stream and what made it.
#[derive(Debug, Clone)]
pub struct Stream {
    /// The text, header first.
    pub text: String,
    pub accelerometer: TriadTruth,
    pub magnetometer: TriadTruth,
    /// The orientations the operator was asked for, in order.
    pub stations: Vec<Orientation>,
    /// The wrong orientations set (the index of the station they came before).
    pub wrong: Vec<(usize, Orientation)>,
    /// Readings written.
    pub readings: usize,
}

impl Stream {
    /// The noise-free mean readings (g, h) of the module in orientation `o`.
    pub fn truth_at(&self, o: &Orientation, dip_deg: f64) -> ([f64; 3], [f64; 3]) {
        (self.accelerometer.read_exact(&o.gravity()), self.magnetometer.read_exact(&o.field(dip_deg)))
    }
}

/// The orientation a careless operator sets instead of `o`: 45° off in the middle axis.
pub fn wrong_of(o: &Orientation) -> Orientation {
    let am = if o.alpha_m_deg < 135.0 { o.alpha_m_deg + 45.0 } else { o.alpha_m_deg - 45.0 };
    Orientation::new(o.alpha_i_deg, am, o.alpha_o_deg)
}

fn check(o: &StreamOptions) -> Result<()> {
    crate::base::validate::dip(o.dip_deg)?;
    let positive = |x: f64, what: &str| {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err(Error::input(Parameter::Options, format!("{what} must be a positive number, got {x}")))
        }
    };
    positive(o.rate_hz, "rate")?;
    positive(o.dwell_s, "dwell")?;
    positive(o.turn_rate_deg_s, "turn rate")?;
    if o.rate_hz > 10_000.0 || o.dwell_s > 3600.0 {
        return Err(Error::input(Parameter::Options, "rate at most 10 kHz, dwell at most an hour"));
    }
    if !(o.vibration.is_finite() && o.vibration >= 0.0 && o.noise.is_finite() && o.noise >= 0.0) {
        return Err(Error::input(Parameter::NoiseG, "noise and vibration must be ≥ 0"));
    }
    if o.wrong_every == Some(0) {
        return Err(Error::input(Parameter::Options, "wrong_every must be at least 1"));
    }
    Ok(())
}

/// The stream of a random module (from the seed) carried through `stations`.
pub fn stream(o: &StreamOptions, stations: &[Orientation]) -> Result<Stream> {
    let mut op = Operator::new(o)?;
    for s in stations {
        op.ask(s);
    }
    op.set(&Orientation::new(0.0, 0.0, 0.0));
    let readings = op.readings();
    let (text, accelerometer, magnetometer, wrong) = (op.take_text(), op.acc, op.mag, op.wrong);
    Ok(Stream { readings, text: format!("{HEADER}{text}"), accelerometer, magnetometer, stations: stations.to_vec(), wrong })
}

/// The rests of the demo device's hand-held stream (more than a session needs).
pub const HANDHELD_RESTS: usize = 80;

/// Every this many rests, the hand-held operator shoots the same attitude again after a
/// glance away (a duplicate the session names).
pub const HANDHELD_REPEAT_EVERY: usize = 11;

/// A hand-held instrument (SPEC §12, hand-held mode): no table; the operator turns it by
/// hand (three times the table's turning rate) to `rests` random attitudes — the nose
/// direction uniform on the sphere, roll and heading uniform, each rounded to 1° — and
/// holds it still at each; every [`HANDHELD_REPEAT_EVERY`]-th rest repeats the one
/// before after a turn away and back. `stations` holds every attitude held, in order.
pub fn handheld_stream(o: &StreamOptions, rests: usize) -> Result<Stream> {
    let o = StreamOptions { wrong_every: None, turn_rate_deg_s: 3.0 * o.turn_rate_deg_s, ..o.clone() };
    let mut op = Operator::new(&o)?;
    let mut rng = Rng::new(o.seed ^ 0x5348_4f54); // "SHOT": other draws than the module's
    let mut held: Vec<Orientation> = vec![];
    for k in 0..rests {
        let pose = match held.last() {
            Some(last) if (k + 1) % HANDHELD_REPEAT_EVERY == 0 => {
                let away = Orientation::new(last.alpha_i_deg, (last.alpha_m_deg + 60.0) % 180.0, last.alpha_o_deg);
                op.pass(&away);
                *last
            }
            _ => {
                let ai = (360.0 * rng.uniform()).round() % 360.0;
                let am = (1.0 - 2.0 * rng.uniform()).clamp(-1.0, 1.0).acos().to_degrees().round();
                let ao = (360.0 * rng.uniform()).round() % 360.0;
                Orientation::new(ai, am, ao)
            }
        };
        op.set(&pose);
        held.push(pose);
    }
    let readings = op.readings();
    let (text, accelerometer, magnetometer) = (op.take_text(), op.acc, op.mag);
    Ok(Stream { readings, text: format!("{HEADER}{text}"), accelerometer, magnetometer, stations: held, wrong: vec![] })
}

/// The stream's header line.
pub const HEADER: &str = "t,gx,gy,gz,hx,hy,hz\n";

/// The operator with the module on the table, for a session that asks as it goes
/// (adaptive mode): each [`Operator::set`] turns the table to an orientation and dwells;
/// [`Operator::ask`] is a station asked for (set wrong first every N-th time), and
/// [`Operator::follow`] one asked for by a session that may ask again where the table stands.
pub struct Operator {
    text: String,
    k: usize,
    rate: f64,
    rng: Rng,
    pub acc: TriadTruth,
    pub mag: TriadTruth,
    dip: f64,
    vibration: f64,
    dwell_s: f64,
    turn_rate: f64,
    at: Orientation,
    wrong_every: Option<usize>,
    /// Stations asked for so far.
    asked: usize,
    /// The wrong orientations set (the index of the station they came before).
    pub wrong: Vec<(usize, Orientation)>,
}

impl Operator {
    /// A random module (from the seed) at the table's home orientation (0, 0, 0).
    pub fn new(o: &StreamOptions) -> Result<Operator> {
        check(o)?;
        let mut rng = Rng::new(o.seed);
        let acc = TriadTruth::random(&mut rng, &ErrorSizes::default(), o.noise, 1.0);
        let mag = TriadTruth::random(&mut rng, &ErrorSizes::default(), o.noise, 1.0);
        Ok(Operator {
            text: String::new(),
            k: 0,
            rate: o.rate_hz,
            rng,
            acc,
            mag,
            dip: o.dip_deg,
            vibration: o.vibration,
            dwell_s: o.dwell_s,
            turn_rate: o.turn_rate_deg_s,
            at: Orientation::new(0.0, 0.0, 0.0),
            wrong_every: o.wrong_every,
            asked: 0,
            wrong: vec![],
        })
    }

    /// The next station asked for is `o`: every `wrong_every`-th one the table is first
    /// set wrong ([`wrong_of`]) and dwells there, then set right.
    pub fn ask(&mut self, o: &Orientation) {
        if self.wrong_every.is_some_and(|n| (self.asked + 1) % n == 0) {
            let w = wrong_of(o);
            self.set(&w);
            self.wrong.push((self.asked, w));
        }
        self.set(o);
        self.asked += 1;
    }

    /// As [`Operator::ask`], for a session that asks as it goes: asked for the orientation
    /// the table already stands in (a retake of the station just taken), the operator
    /// turns away (to [`wrong_of`] it, without a dwell) and back, as a station is taken
    /// again only after the module moved (docs/MODEL.md §10.1, "Taken once").
    pub fn follow(&mut self, o: &Orientation) {
        let here = self.at;
        let d = |a: f64, b: f64| wrap_deg(a - b, 360.0).abs() < 1e-9;
        if self.k > 0 && d(here.alpha_i_deg, o.alpha_i_deg) && d(here.alpha_m_deg, o.alpha_m_deg) && d(here.alpha_o_deg, o.alpha_o_deg) {
            let away = wrong_of(o);
            self.turn(&here, &away);
            self.at = away;
        }
        self.ask(o);
    }

    /// Where the table stands.
    pub fn at(&self) -> Orientation {
        self.at
    }

    /// Turns the table to `o` and dwells there.
    pub fn set(&mut self, o: &Orientation) {
        let from = self.at;
        self.turn(&from, o);
        self.dwell(o);
        self.at = *o;
    }

    /// Turns to `o` without dwelling there.
    pub fn pass(&mut self, o: &Orientation) {
        let from = self.at;
        self.turn(&from, o);
        self.at = *o;
    }

    /// The lines written since the last call (no header).
    pub fn take_text(&mut self) -> String {
        std::mem::take(&mut self.text)
    }

    pub fn readings(&self) -> usize {
        self.k
    }

    fn line(&mut self, o: &Orientation, standing: bool) {
        let mut g = self.acc.read(&o.gravity(), &mut self.rng);
        if standing && self.vibration > 0.0 {
            for x in &mut g {
                *x += self.vibration * self.rng.normal();
            }
        }
        let h = self.mag.read(&o.field(self.dip), &mut self.rng);
        let t = self.k as f64 / self.rate;
        let _ = writeln!(self.text, "{t:.3},{:.7},{:.7},{:.7},{:.7},{:.7},{:.7}", g[0], g[1], g[2], h[0], h[1], h[2]);
        self.k += 1;
    }

    /// From `a` to `b`, every axis at once, the largest turn at the turning rate.
    fn turn(&mut self, a: &Orientation, b: &Orientation) {
        let d =
            [wrap_deg(b.alpha_i_deg - a.alpha_i_deg, 360.0), b.alpha_m_deg - a.alpha_m_deg, wrap_deg(b.alpha_o_deg - a.alpha_o_deg, 360.0)];
        let largest = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let n = (largest / self.turn_rate * self.rate).ceil() as usize;
        for j in 1..n {
            let f = j as f64 / n as f64;
            let o = Orientation::new(a.alpha_i_deg + f * d[0], a.alpha_m_deg + f * d[1], a.alpha_o_deg + f * d[2]);
            self.line(&o, false);
        }
    }

    fn dwell(&mut self, o: &Orientation) {
        for _ in 0..(self.dwell_s * self.rate).round() as usize {
            self.line(o, true);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stream_turns_and_dwells() {
        let list = [Orientation::new(0.0, 90.0, 0.0), Orientation::new(180.0, 90.0, 0.0)];
        let o = StreamOptions { wrong_every: Some(2), ..Default::default() };
        let s = stream(&o, &list).unwrap();
        assert_eq!(s.wrong, [(1, wrong_of(&list[1]))]);
        // three dwells of 60 readings, turns between them
        assert!(s.readings > 180 && s.readings < 180 + 20 * 20, "{}", s.readings);
        assert!(s.text.starts_with("t,gx,gy,gz,hx,hy,hz\n0.000,"));
        assert_eq!(stream(&o, &list).unwrap().text, s.text, "seeded");
        assert!(stream(&StreamOptions { rate_hz: 0.0, ..o }, &list).is_err());
    }

    #[test]
    fn an_operator_asked_as_it_goes_writes_what_the_stream_writes() {
        let list = [Orientation::new(0.0, 90.0, 0.0), Orientation::new(180.0, 90.0, 0.0), Orientation::new(90.0, 45.0, 30.0)];
        let o = StreamOptions { wrong_every: Some(2), ..Default::default() };
        let mut op = Operator::new(&o).unwrap();
        let mut text = String::from(HEADER);
        for s in &list {
            op.follow(s);
            text.push_str(&op.take_text());
        }
        op.set(&Orientation::new(0.0, 0.0, 0.0));
        text.push_str(&op.take_text());
        let s = stream(&o, &list).unwrap();
        assert_eq!(text, s.text);
        assert_eq!(op.wrong, s.wrong);
        // asked again where it stands: it turns away and back, then dwells
        let mut op = Operator::new(&StreamOptions::default()).unwrap();
        op.follow(&list[0]);
        let first = op.readings();
        op.follow(&list[0]);
        let turns = op.readings() - first - 60;
        assert_eq!(op.at(), list[0]);
        // 45° away and back at 30°/s and 20 Hz: two turns of 30 steps, 29 lines each
        assert_eq!(turns, 58);
    }
}
