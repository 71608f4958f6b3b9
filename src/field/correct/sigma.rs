//! The uncertainties a correction weighs: the reference field's (`--reference-sigma`,
//! defaults the ISCWSA OWSG MWD+AX magnitudes) and, for MSA, the drift allowance added to
//! the calibration's standard errors in the prior (`--msa-drift`, defaults the ISCWSA MWD
//! Rev5 sensor magnitudes). Field sizes are written in nT (`130`, `130nT`, `0.13uT`) or
//! as a share of the reference field (`0.27%`), and resolved to the check's field units.

use crate::base::error::Parameter;
use crate::{Error, Result};

/// σ_F 130 nT and σ_δ 0.20° common to a run, 60 nT and 0.08° per shot (OWSG MWD+AX).
pub const DEFAULT_REFERENCE_SIGMA: &str = "f=130,dip=0.20,f_random=60,dip_random=0.08";
/// MBXY / MBZ 70 nT, MSXY / MSZ 0.0016 (ISCWSA MWD Rev5), and the axial interference
/// that b_z must be free to absorb (1000 nT, 1σ).
pub const DEFAULT_MSA_DRIFT: &str = "mbxy=70,mbz=70,msxy=0.0016,msz=0.0016,axial=1000";

/// Sizes as given: the command line's text (`f=130,dip=0.20`), or the page's values per
/// key (a number, or a text with its unit or `%`: `{f: 130, f_random: "0.12%"}`).
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(untagged)]
pub enum SizesGiven {
    Text(String),
    Values(std::collections::BTreeMap<String, crate::base::limits::LimitValue>),
}

impl From<&str> for SizesGiven {
    fn from(text: &str) -> Self {
        SizesGiven::Text(text.into())
    }
}

impl SizesGiven {
    /// The sizes in `key=value` form, as [`parse_reference_sigma`] and [`parse_drift`] read them.
    pub fn text(&self) -> String {
        match self {
            SizesGiven::Text(t) => t.clone(),
            SizesGiven::Values(v) => v.iter().map(|(k, x)| format!("{k}={x}")).collect::<Vec<_>>().join(","),
        }
    }
}

/// A field size as written: nT, or a share of the reference field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldSize {
    Nt(f64),
    Share(f64),
}

impl FieldSize {
    fn parse(key: Parameter, v: &str) -> Result<FieldSize> {
        let v = v.trim();
        let (num, make): (&str, fn(f64) -> FieldSize) = if let Some(n) = v.strip_suffix('%') {
            (n, |x| FieldSize::Share(x / 100.0))
        } else if let Some(n) = v.strip_suffix("nT").or_else(|| v.strip_suffix("nt")) {
            (n, FieldSize::Nt)
        } else if let Some(n) = v.strip_suffix("uT").or_else(|| v.strip_suffix("µT")) {
            (n, |x| FieldSize::Nt(x * 1000.0))
        } else {
            (v, FieldSize::Nt)
        };
        Ok(make(number(key, num)?))
    }
    /// In field units: nT over `nt_per_unit` (the magnetometer's unit in nT, `None` when
    /// unknown), or the share of `field`.
    pub fn resolve(self, key: Parameter, field: f64, nt_per_unit: Option<f64>) -> Result<f64> {
        match (self, nt_per_unit) {
            (FieldSize::Share(p), _) => Ok(p * field),
            (FieldSize::Nt(x), Some(u)) if u > 0.0 => Ok(x / u),
            (FieldSize::Nt(x), _) => Err(Error::input(
                key,
                format!("{x} nT needs the magnetometer's unit, which is unknown: give the unit, or the size as a share of the field (e.g. 0.27%)"),
            )),
        }
    }
}

fn number(key: Parameter, v: &str) -> Result<f64> {
    match v.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(Error::input(key, format!("{v:?} is not a number ≥ 0"))),
    }
}

/// `key=value` pairs separated by commas; every key must be one of `keys`.
fn pairs<'a>(what: Parameter, text: &'a str, keys: &[&str]) -> Result<Vec<(&'a str, &'a str)>> {
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let Some((k, v)) = part.split_once('=') else {
            return Err(Error::input(what.clone(), format!("{part:?} is not key=value (keys: {})", keys.join(", "))));
        };
        let k = k.trim();
        if !keys.contains(&k) {
            return Err(Error::input(what.clone(), format!("unknown key {k:?} (keys: {})", keys.join(", "))));
        }
        out.push((k, v));
    }
    Ok(out)
}

/// The reference's uncertainty as written (`--reference-sigma`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSigmaSpec {
    pub f: FieldSize,
    pub dip_deg: f64,
    pub f_random: FieldSize,
    pub dip_random_deg: f64,
}

/// The reference's 1σ in field units and degrees: `f`, `dip_deg` common to the shots of a
/// run, `f_random`, `dip_random_deg` independent per shot.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct ReferenceSigma {
    pub f: f64,
    pub dip_deg: f64,
    pub f_random: f64,
    pub dip_random_deg: f64,
}

/// Reads `f=…,dip=…,f_random=…,dip_random=…`; keys not given keep their defaults.
pub fn parse_reference_sigma(text: Option<&str>) -> Result<ReferenceSigmaSpec> {
    const KEY: Parameter = Parameter::ReferenceSigma;
    let mut s = ReferenceSigmaSpec { f: FieldSize::Nt(130.0), dip_deg: 0.20, f_random: FieldSize::Nt(60.0), dip_random_deg: 0.08 };
    for (k, v) in pairs(KEY, text.unwrap_or(DEFAULT_REFERENCE_SIGMA), &["f", "dip", "f_random", "dip_random"])? {
        match k {
            "f" => s.f = FieldSize::parse(KEY, v)?,
            "f_random" => s.f_random = FieldSize::parse(KEY, v)?,
            "dip" => s.dip_deg = number(KEY, v.trim().trim_end_matches('°'))?,
            _ => s.dip_random_deg = number(KEY, v.trim().trim_end_matches('°'))?,
        }
    }
    Ok(s)
}

impl ReferenceSigmaSpec {
    pub fn resolve(&self, field: f64, nt_per_unit: Option<f64>) -> Result<ReferenceSigma> {
        Ok(ReferenceSigma {
            f: self.f.resolve(Parameter::ReferenceSigmaF, field, nt_per_unit)?,
            dip_deg: self.dip_deg,
            f_random: self.f_random.resolve(Parameter::ReferenceSigmaFRandom, field, nt_per_unit)?,
            dip_random_deg: self.dip_random_deg,
        })
    }
}

/// The drift allowance as written (`--msa-drift`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriftSpec {
    pub bxy: FieldSize,
    pub bz: FieldSize,
    pub sxy: f64,
    pub sz: f64,
    pub axial: FieldSize,
}

/// The drift allowance in field units: magnetometer biases `bxy`, `bz`, scale factors
/// `sxy`, `sz` (fractions), and `axial`, the drill string's axial field b_z absorbs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Drift {
    pub bxy: f64,
    pub bz: f64,
    pub sxy: f64,
    pub sz: f64,
    pub axial: f64,
}

/// Reads `mbxy=…,mbz=…,msxy=…,msz=…,axial=…`; keys not given keep their defaults.
pub fn parse_drift(text: Option<&str>) -> Result<DriftSpec> {
    const KEY: Parameter = Parameter::MsaDrift;
    let mut d = DriftSpec { bxy: FieldSize::Nt(70.0), bz: FieldSize::Nt(70.0), sxy: 0.0016, sz: 0.0016, axial: FieldSize::Nt(1000.0) };
    for (k, v) in pairs(KEY, text.unwrap_or(DEFAULT_MSA_DRIFT), &["mbxy", "mbz", "msxy", "msz", "axial"])? {
        match k {
            "mbxy" => d.bxy = FieldSize::parse(KEY, v)?,
            "mbz" => d.bz = FieldSize::parse(KEY, v)?,
            "axial" => d.axial = FieldSize::parse(KEY, v)?,
            "msxy" => d.sxy = number(KEY, v)?,
            _ => d.sz = number(KEY, v)?,
        }
    }
    Ok(d)
}

impl DriftSpec {
    pub fn resolve(&self, field: f64, nt_per_unit: Option<f64>) -> Result<Drift> {
        Ok(Drift {
            bxy: self.bxy.resolve(Parameter::MsaDriftMbxy, field, nt_per_unit)?,
            bz: self.bz.resolve(Parameter::MsaDriftMbz, field, nt_per_unit)?,
            sxy: self.sxy,
            sz: self.sz,
            axial: self.axial.resolve(Parameter::MsaDriftAxial, field, nt_per_unit)?,
        })
    }
}

/// The prior σ of the six sensor terms `b_x b_y b_z s_x s_y s_z`: `√(se² + drift²)` with
/// `se` the calibration's standard error of each (field units, fractions; `None` counts
/// as 0), and for b_z also the axial allowance, since b_z absorbs the drill string's
/// axial field.
pub fn prior_sd(se: [Option<f64>; 6], d: &Drift) -> [f64; 6] {
    let drift = [d.bxy, d.bxy, d.bz.hypot(d.axial), d.sxy, d.sxy, d.sz];
    std::array::from_fn(|k| se[k].unwrap_or(0.0).hypot(drift[k]))
}
