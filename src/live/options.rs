//! A session's options as the CLI and the page give them (the page's as a JSON object,
//! snake_case: `profile`, `dip_deg`, `h_nt`, `columns`, `prefix`, `window_s`, `noise_g`,
//! and for adaptive mode `candidates` (`profiles` or `grid15`) and `target`),
//! and the orientation list of each profile choice at the dip.

use crate::acquire::{AcquireOptions, Framing};
use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::Orientation;
use crate::design::adaptive::Candidates;
use serde_json::Value;

/// Which orientations the session asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum ProfileChoice {
    /// The 24 orientations of the dual profile (docs/MODEL.md §4).
    Dual,
    /// The common profile (12 at most dips).
    Common,
    /// The information-optimized profile (docs/MODEL.md §4, design::optimize).
    Optimized,
    /// The first determining set, then the orientation that most reduces the worst σ.
    Adaptive,
    /// A lab's own list.
    List(Vec<Orientation>),
    /// No table: every dwell at rest is a station, guided by coverage, calibrated with the
    /// relative step (docs/MODEL.md §10.4).
    Handheld,
}

impl ProfileChoice {
    /// `dual`, `common`, `optimized`, `adaptive`; a list is given as data.
    pub fn named(name: &str) -> Result<ProfileChoice> {
        match name.trim().to_ascii_lowercase().as_str() {
            "dual" => Ok(ProfileChoice::Dual),
            "common" => Ok(ProfileChoice::Common),
            "optimized" | "optimised" => Ok(ProfileChoice::Optimized),
            "adaptive" => Ok(ProfileChoice::Adaptive),
            "handheld" | "hand-held" => Ok(ProfileChoice::Handheld),
            other => Err(Error::input(
                Parameter::Profile,
                format!("must be dual, common, optimized, adaptive, handheld or an orientation list, got {other:?}"),
            )),
        }
    }

    /// The name written in the session's header.
    pub fn name(&self) -> &'static str {
        match self {
            ProfileChoice::Dual => "dual",
            ProfileChoice::Common => "common",
            ProfileChoice::Optimized => "optimized",
            ProfileChoice::Adaptive => "adaptive",
            ProfileChoice::List(_) => "list",
            ProfileChoice::Handheld => "handheld",
        }
    }

    /// The orientations of a fixed profile at `dip_deg` (`None` for adaptive and hand-held
    /// mode, which ask as they go).
    pub fn orientations(&self, dip_deg: f64) -> Result<Option<Vec<Orientation>>> {
        let profile = || crate::profile::Profile::new(dip_deg, &Default::default());
        let of = |l: &[crate::profile::stations::Station]| l.iter().map(|s| s.orientation()).collect::<Vec<_>>();
        Ok(Some(match self {
            ProfileChoice::Dual => of(&profile()?.profiles.dual),
            ProfileChoice::Common => of(&profile()?.profiles.common),
            ProfileChoice::Optimized => crate::design::optimize::optimize(dip_deg, &Default::default())?
                .orientations
                .iter()
                .map(|s| Orientation::new(s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg))
                .collect(),
            ProfileChoice::List(l) => l.clone(),
            ProfileChoice::Adaptive | ProfileChoice::Handheld => return Ok(None),
        }))
    }
}

/// The options of a session.
#[derive(Debug, Clone)]
pub struct SessionOptions {
    pub profile: ProfileChoice,
    pub dip_deg: f64,
    /// The field moduli the calibration normalizes to (`calibrate --g --h`); 1: unit.
    pub g: f64,
    pub h: f64,
    pub acquire: AcquireOptions,
    /// Adaptive mode's candidate orientations (docs/MODEL.md §4.6).
    pub candidates: Candidates,
    /// The worst σ to reach (field units); `None`: the dual profile's at the calibration's
    /// noise (docs/MODEL.md §10.3).
    pub target: Option<f64>,
}

impl SessionOptions {
    pub fn new(profile: ProfileChoice, dip_deg: f64) -> SessionOptions {
        SessionOptions {
            profile,
            dip_deg,
            g: 1.0,
            h: 1.0,
            acquire: AcquireOptions::default(),
            candidates: Candidates::Profiles,
            target: None,
        }
    }

    /// The page's options object (see the module's documentation).
    pub fn from_data(v: &Value) -> Result<SessionOptions> {
        let bad = |p: Parameter, m: &str| Error::input(p, m.to_string());
        let profile = match v.get("profile") {
            Some(Value::String(s)) => ProfileChoice::named(s)?,
            Some(Value::Array(list)) => {
                let angle = |o: &Value, k: &str| o.get(k).and_then(Value::as_f64);
                let l: Option<Vec<Orientation>> =
                    list.iter().map(|o| Some(Orientation::new(angle(o, "ai")?, angle(o, "am")?, angle(o, "ao").unwrap_or(0.0)))).collect();
                match l {
                    Some(l) if !l.is_empty() => ProfileChoice::List(l),
                    _ => return Err(bad(Parameter::Profile, "an orientation list is [{ai, am, ao}, …] in degrees")),
                }
            }
            _ => return Err(bad(Parameter::Profile, "must be dual, common, optimized, adaptive, handheld or [{ai, am, ao}, …]")),
        };
        let dip_deg = match v.get("dip_deg").or_else(|| v.get("dip")) {
            Some(Value::Number(n)) => n.as_f64().unwrap_or(f64::NAN),
            Some(Value::String(s)) => crate::base::dip::parse_dip(s)?,
            _ => return Err(bad(Parameter::Dip, "a dip in degrees is needed")),
        };
        crate::base::validate::dip(dip_deg)?;
        let text = |k: &str| v.get(k).and_then(Value::as_str).filter(|s| !s.trim().is_empty()).map(str::to_string);
        let num = |k: &str| v.get(k).and_then(Value::as_f64);
        let mut o = SessionOptions::new(profile, dip_deg);
        o.h = num("h_nt").unwrap_or(1.0);
        o.acquire.framing = Framing { columns: text("columns"), prefix: text("prefix") };
        o.acquire.window_s = num("window_s").unwrap_or(2.0);
        o.acquire.noise_g = num("noise_g");
        if let Some(c) = text("candidates") {
            o.candidates = Self::candidates_named(&c)?;
        }
        o.set_target(num("target"))?;
        Ok(o)
    }

    /// Adaptive mode's candidates by name: `profiles` or `grid15` (a lab's list is
    /// [`Candidates::List`]).
    pub fn candidates_named(name: &str) -> Result<Candidates> {
        match name.trim() {
            "profiles" => Ok(Candidates::Profiles),
            "grid15" => Ok(Candidates::Grid15),
            other => Err(Error::input(Parameter::Profile, format!("candidates must be profiles or grid15, got {other:?}"))),
        }
    }

    /// The worst σ to reach (`None`: the dual profile's); refused unless finite and > 0.
    pub fn set_target(&mut self, target: Option<f64>) -> Result<()> {
        if let Some(t) = target.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(Error::input(Parameter::Profile, format!("the target must be a finite number > 0, got {t}")));
        }
        self.target = target;
        Ok(())
    }
}

/// The demo device's stream from the page's options (`profile`, `dip_deg`, `seed`,
/// `dwell_s`, `rate_hz`, `wrong_every`, `vibration`, `noise`; hand-held: `rests`): the
/// simulated module carried through the profile (a fixed one: adaptive mode asks as it
/// goes, which a recorded stream cannot follow: there the Demo device's operator follows
/// the session, [`super::demo`]), or held at rest in random directions (hand-held mode).
pub fn demo_stream(v: &Value) -> Result<crate::simulate::stream::Stream> {
    let o = SessionOptions::from_data(v)?;
    let s = stream_options(v, o.dip_deg);
    if o.profile == ProfileChoice::Handheld {
        let rests =
            v.get("rests").and_then(Value::as_f64).map_or(crate::simulate::stream::HANDHELD_RESTS, |x| x.clamp(1.0, 1000.0) as usize);
        return crate::simulate::stream::handheld_stream(&s, rests);
    }
    let Some(list) = o.profile.orientations(o.dip_deg)? else {
        return Err(Error::input(
            Parameter::Profile,
            "a recorded stream follows a fixed profile (dual, common, optimized or a list), not adaptive mode",
        ));
    };
    crate::simulate::stream::stream(&s, &list)
}

/// The simulated operator and module of the page's options (defaults where left out).
pub fn stream_options(v: &Value, dip_deg: f64) -> crate::simulate::stream::StreamOptions {
    let num = |k: &str| v.get(k).and_then(Value::as_f64);
    let d = crate::simulate::stream::StreamOptions::default();
    crate::simulate::stream::StreamOptions {
        dip_deg,
        seed: num("seed").map_or(d.seed, |x| x.max(0.0) as u64),
        rate_hz: num("rate_hz").unwrap_or(d.rate_hz),
        dwell_s: num("dwell_s").unwrap_or(d.dwell_s),
        wrong_every: num("wrong_every").filter(|x| *x >= 1.0).map(|x| x as usize),
        vibration: num("vibration").unwrap_or(0.0),
        noise: num("noise").unwrap_or(d.noise),
        turn_rate_deg_s: d.turn_rate_deg_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_from_the_page() {
        let o = SessionOptions::from_data(&serde_json::json!({"profile": "dual", "dip_deg": 73, "prefix": "Raw:", "window_s": 3})).unwrap();
        assert_eq!((o.profile.name(), o.dip_deg, o.acquire.window_s), ("dual", 73.0, 3.0));
        assert_eq!(o.profile.orientations(73.0).unwrap().unwrap().len(), 24);
        let l = SessionOptions::from_data(&serde_json::json!({"profile": [{"ai": 0, "am": 90, "ao": 0}], "dip_deg": "61°50'"})).unwrap();
        assert_eq!(l.profile, ProfileChoice::List(vec![Orientation::new(0.0, 90.0, 0.0)]));
        assert!(SessionOptions::from_data(&serde_json::json!({"profile": "nine", "dip_deg": 73})).is_err());
        assert!(SessionOptions::from_data(&serde_json::json!({"profile": "dual"})).is_err());
        let a =
            SessionOptions::from_data(&serde_json::json!({"profile": "adaptive", "dip_deg": 73, "candidates": "grid15", "target": 1e-4}))
                .unwrap();
        assert_eq!((a.candidates, a.target), (Candidates::Grid15, Some(1e-4)));
        assert!(SessionOptions::from_data(&serde_json::json!({"profile": "adaptive", "dip_deg": 73, "candidates": "all"})).is_err());
        assert!(SessionOptions::from_data(&serde_json::json!({"profile": "adaptive", "dip_deg": 73, "target": -1})).is_err());
        let d = demo_stream(&serde_json::json!({"profile": "common", "dip_deg": 73, "seed": 2, "dwell_s": 2.5})).unwrap();
        assert_eq!(d.stations.len(), 12);
        assert!(demo_stream(&serde_json::json!({"profile": "adaptive", "dip_deg": 73})).is_err());
    }
}
