//! The calibration options as data (the page's, as JSON): the core's [`Options`] fields by
//! name, with the dip and the axis mappings read here, once, so that a bad one is refused
//! naming its parameter as data ([`Parameter::Dip`], [`Parameter::GAxes`], …).

use super::Options;
use crate::base::axes::AxisMap;
use crate::base::error::{Error, Parameter, Result};
use serde::Deserialize;
use serde_json::Value;

impl Options {
    /// Options from data: every field of [`Options`] by its name (absent: the default);
    /// `dip` or `dip_deg` a number of degrees or a text such as `61°50'`; `g_axes`,
    /// `h_axes` texts such as `-Y+Z-X`. A null or blank value is no value.
    pub fn from_data(v: &Value) -> Result<Options> {
        let mut o = match v {
            Value::Null => Options::default(),
            _ => Options::deserialize(v).map_err(|e| Error::input(Parameter::Options, e.to_string()))?,
        };
        o.dip_deg = given(v, "dip").or_else(|| given(v, "dip_deg")).map(dip).transpose()?;
        o.g_axes = given(v, "g_axes").map(|m| axes(m, Parameter::GAxes)).transpose()?;
        o.h_axes = given(v, "h_axes").map(|m| axes(m, Parameter::HAxes)).transpose()?;
        Ok(o)
    }
}

/// The value of `key`, unless absent, null or a blank text.
fn given<'a>(v: &'a Value, key: &str) -> Option<&'a Value> {
    v.get(key).filter(|x| !(x.is_null() || x.as_str().is_some_and(|t| t.trim().is_empty())))
}

fn dip(v: &Value) -> Result<f64> {
    match v {
        Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            crate::base::validate::dip(x)?;
            Ok(x)
        }
        Value::String(t) => crate::base::dip::parse_dip(t),
        _ => Err(Error::input(Parameter::Dip, "must be a number of degrees or a text such as 73 or 61°50'")),
    }
}

fn axes(v: &Value, p: Parameter) -> Result<AxisMap> {
    match v.as_str() {
        Some(t) => AxisMap::parse(t, p),
        None => Err(Error::input(p, "must be a text such as +X+Y-Z or -Y+Z-X")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn of(json: &str) -> Result<Options> {
        Options::from_data(&serde_json::from_str(json).map_err(|e| Error::input(Parameter::Options, e.to_string()))?)
    }

    #[test]
    fn mappings_and_other_fields_are_read_by_name() {
        let o = of(r#"{"g_axes": "-Y+Z-X", "h_axes": " ", "g": 9.80665, "corrected_csv": true}"#).expect("reads");
        assert_eq!(o.g_axes.map(|m| m.to_string()).as_deref(), Some("-Y+Z-X"));
        assert!(o.h_axes.is_none(), "a blank mapping is none");
        assert!(o.corrected_csv && o.g == 9.80665);
        assert!(of("null").is_ok_and(|o| o.dip_deg.is_none()), "no options: the defaults");
    }

    #[test]
    fn bad_values_name_their_parameter() {
        let param = |json: &str| match of(json) {
            Err(Error::Input { parameter, .. }) => Some(parameter),
            _ => None,
        };
        assert_eq!(param(r#"{"g_axes": "+X+X+Z"}"#), Some(Parameter::GAxes));
        assert_eq!(param(r#"{"h_axes": 3}"#), Some(Parameter::HAxes));
        assert_eq!(param(r#"{"dip": true}"#), Some(Parameter::Dip));
        assert_eq!(param(r#"{"g": "much"}"#), Some(Parameter::Options));
    }
}
