//! The field acceptance limits: as given — `g=0.003,b=300,dip=0.25` on the command line,
//! values per check from the page — checked and parsed into [`Limits<BLimit>`]; `field::apply`
//! turns them into the units of a check ([`Limits`], what a survey and its correction are
//! checked with), the calibration's verdict holds the module's own residuals to half of each.

use crate::base::error::{Error, Parameter, Result};
use crate::base::params::Sensor;
use crate::base::units;
use serde::{Deserialize, Serialize};

/// The default limits: the common MWD acceptance rule (Btotal ±300 nT, dip ±0.25°) and
/// Gtotal ±0.003 of G.
pub const DEFAULT_LIMITS: &str = "g=0.003,b=300,dip=0.25";

/// A check a survey row (or corrected shot) can fail, by the words the JSON, the CSV and
/// the page use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "snake_case")]
pub enum Check {
    /// |g_total − G| beyond the g limit.
    GTotal,
    /// |b_total − field| beyond the b limit.
    BTotal,
    /// |dip − δ| beyond the dip limit.
    Dip,
    /// A shot the survey correction could not correct (kept as measured).
    NotCorrected,
}

impl Check {
    /// The word: `g_total`, `b_total`, `dip`, `not_corrected`.
    pub fn word(self) -> &'static str {
        match self {
            Check::GTotal => "g_total",
            Check::BTotal => "b_total",
            Check::Dip => "dip",
            Check::NotCorrected => "not_corrected",
        }
    }
    /// The words of `checks` joined by `sep` (`g_total;dip`).
    pub fn join(checks: &[Check], sep: &str) -> String {
        checks.iter().map(|c| c.word()).collect::<Vec<_>>().join(sep)
    }
}

/// A Btotal limit as typed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BLimit {
    /// A bare number: nT when the magnetometer's unit is known, field units otherwise.
    Plain(f64),
    /// With a unit (`300nT`, `0.3uT`): nanotesla.
    Nt(f64),
    /// A percentage of the reference field (`0.6%`).
    Fraction(f64),
}

/// The acceptance limits, `None` for a check turned off. As given (`Limits<BLimit>`, from
/// [`parse_limits`] or [`LimitsGiven::spec`]): `g_fraction` and `dip_deg` set, `b` as typed,
/// `g` unset and `b_units` empty. In the units of a check (`Limits`, from
/// `field::apply::qc::limits`): `g` in the accelerometer's units and `b` a number in `b_units`.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Limits<B = f64> {
    /// |g_total − G| limit as a fraction of G.
    pub g_fraction: Option<f64>,
    /// The same in the accelerometer's units, once G is known.
    pub g: Option<f64>,
    /// |b_total − field| limit.
    pub b: Option<B>,
    /// The unit of `b` in a check (`nT` or `field units`).
    pub b_units: String,
    pub dip_deg: Option<f64>,
    /// The limits as given (`g=0.003,b=300,dip=0.25`).
    pub text: String,
}

const KEYS: &str = "g (fraction of G: 0.003, 3mg or 0.3%), b (nT: 300, 300nT, or a share of the reference field: 0.6%) and dip (degrees)";

/// Limits as given: the command line's text (`g=0.003,b=300,dip=0.25`, any part of it), or
/// the page's values per check (`{g: 0.003, b: "0.6%", dip: "off"}`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(untagged)]
pub enum LimitsGiven {
    Text(String),
    Values(LimitValues),
}

impl From<&str> for LimitsGiven {
    fn from(text: &str) -> Self {
        LimitsGiven::Text(text.into())
    }
}

/// One value per check; an absent one keeps its default.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(default, deny_unknown_fields)]
pub struct LimitValues {
    pub g: Option<LimitValue>,
    pub b: Option<LimitValue>,
    pub dip: Option<LimitValue>,
}

/// A limit: a number (g a fraction of G, b in nT or field units, dip in degrees), or a text
/// as `--limits` writes it (`3mg`, `0.3%`, `300nT`, `0.6%`, `0.25°`, `off`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(untagged)]
pub enum LimitValue {
    Number(f64),
    Text(String),
}

impl std::fmt::Display for LimitValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LimitValue::Number(x) => write!(f, "{x}"),
            LimitValue::Text(t) => f.write_str(t.trim()),
        }
    }
}

impl LimitsGiven {
    /// The limits these give, each checked ([`parse_limits`] for a text).
    pub fn spec(&self) -> Result<Limits<BLimit>> {
        match self {
            LimitsGiven::Text(t) => parse_limits(t),
            LimitsGiven::Values(v) => {
                let given = [("g", &v.g), ("b", &v.b), ("dip", &v.dip)];
                let text = given.iter().filter_map(|(k, x)| x.as_ref().map(|x| format!("{k}={x}"))).collect::<Vec<_>>().join(",");
                let mut spec = Limits { text, ..default_spec() };
                for (key, value) in given {
                    if let Some(value) = value {
                        set_limit(&mut spec, key, value)?;
                    }
                }
                Ok(spec)
            }
        }
    }
}

fn default_spec() -> Limits<BLimit> {
    Limits {
        g_fraction: Some(0.003),
        g: None,
        b: Some(BLimit::Plain(300.0)),
        b_units: String::new(),
        dip_deg: Some(0.25),
        text: DEFAULT_LIMITS.into(),
    }
}

/// Parses `g=0.003,b=300,dip=0.25` (any subset; the others keep their defaults; `off`
/// turns a check off). Every error names the key.
pub fn parse_limits(text: &str) -> Result<Limits<BLimit>> {
    let mut spec = Limits { text: text.trim().to_string(), ..default_spec() };
    let mut seen: Vec<&str> = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some((key, value)) = item.split_once('=') else {
            return Err(Error::input(Parameter::Limits, format!("{item:?} is not KEY=VALUE; the keys are {KEYS}")));
        };
        let key = key.trim().to_ascii_lowercase();
        let key = match key.as_str() {
            "g" | "gtotal" | "g_total" => "g",
            "b" | "btotal" | "b_total" => "b",
            "dip" | "dip_deg" => "dip",
            _ => return Err(Error::input(Parameter::Limits, format!("unknown key {key:?} in {item:?}; the keys are {KEYS}"))),
        };
        if seen.contains(&key) {
            return Err(Error::input(Parameter::Limits, format!("{key} is given twice")));
        }
        seen.push(key);
        set_limit(&mut spec, key, &LimitValue::Text(value.trim().into()))?;
    }
    Ok(spec)
}

/// Sets check `key` (`g`, `b` or `dip`) of `spec` from one value.
fn set_limit(spec: &mut Limits<BLimit>, key: &str, given: &LimitValue) -> Result<()> {
    let what = match key {
        "g" => Parameter::LimitsG,
        "b" => Parameter::LimitsB,
        _ => Parameter::LimitsDip,
    };
    let value = given.to_string();
    if matches!(value.to_ascii_lowercase().as_str(), "off" | "none") {
        match key {
            "g" => spec.g_fraction = None,
            "b" => spec.b = None,
            _ => spec.dip_deg = None,
        }
        return Ok(());
    }
    let positive = |x: f64| -> Result<f64> {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(Error::input(what.clone(), format!("must be a number > 0 (or off), got {value:?}")))
        }
    };
    let number = |t: &str| -> Result<f64> {
        match given {
            LimitValue::Number(x) => Ok(*x),
            LimitValue::Text(_) => {
                t.trim().parse::<f64>().map_err(|_| Error::input(what.clone(), format!("cannot read {value:?} as a number")))
            }
        }
    };
    let text = value.as_str();
    match key {
        "g" => {
            let x = if let Some(p) = text.strip_suffix('%') {
                number(p)? / 100.0
            } else if let Some(m) = text.strip_suffix("mg").or(text.strip_suffix("mG")) {
                number(m)? * 1e-3
            } else {
                number(text)?
            };
            let x = positive(x)?;
            if x >= 0.1 {
                return Err(Error::input(
                    what.clone(),
                    format!("{value:?} is {:.0} % of G: g is a fraction of G (0.003 = 3 mg)", x * 100.0),
                ));
            }
            spec.g_fraction = Some(x);
        }
        "b" => {
            spec.b = Some(match (given, text.strip_suffix('%')) {
                (LimitValue::Number(x), _) => BLimit::Plain(positive(*x)?),
                (LimitValue::Text(_), Some(p)) => BLimit::Fraction(positive(number(p)? / 100.0)?),
                (LimitValue::Text(_), None) => match units::parse_quantity(text, Sensor::Magnetometer, what.clone())? {
                    (x, None) => BLimit::Plain(positive(x)?),
                    (x, Some(si)) => BLimit::Nt(positive(x * si)?),
                },
            });
        }
        _ => {
            let t = text.trim_end_matches(['°']).trim_end_matches("deg");
            let x = positive(number(t)?)?;
            if x >= 10.0 {
                return Err(Error::input(what.clone(), format!("{x}° checks nothing: the usual limit is 0.25°")));
            }
            spec.dip_deg = Some(x);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_write_their_json_words() {
        for c in [Check::GTotal, Check::BTotal, Check::Dip, Check::NotCorrected] {
            assert_eq!(serde_json::to_value(c).ok(), Some(serde_json::Value::from(c.word())));
        }
        assert_eq!(Check::join(&[Check::GTotal, Check::Dip], ";"), "g_total;dip");
    }

    #[test]
    fn limits_as_given_keep_the_fraction_of_g() {
        let l = parse_limits("g=3mg,b=off").ok();
        assert_eq!(l.as_ref().map(|l| (l.g_fraction, l.g, l.b, l.dip_deg)), Some((Some(0.003), None, None, Some(0.25))));
    }
}
