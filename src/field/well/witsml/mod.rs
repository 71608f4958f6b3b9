//! WITSML 1.4.1.1 trajectories (namespace `http://www.witsml.org/schemas/1series`), read
//! and written: the stations (md, inclination, azimuth), the readings (`rawData`), the
//! corrections applied (`corUsed`), the checks (`valid`), the magnetic reference and the
//! error model's name (SPEC §11, docs/FORMATS.md "WITSML").
//!
//! Body axes: axial = z, tran1 = x, tran2 = y. Units are converted on reading: md to
//! metres (the file's unit kept in [`Trajectory::depth_unit`]), gravity to m/s², the
//! magnetic field to nT, angles to degrees. Elements drillcal does not use are passed
//! over; a file without stations, with a unit it does not know or a number it cannot
//! read is refused naming the element, and nothing of it is returned.

mod convert;
mod tree;
mod write;

pub use convert::{apply_text, from_apply, from_uncertainty, parse_survey, report_declination, samples_for, to_samples, to_survey};
pub use write::write;

use super::survey::DepthUnit;
use crate::base::error::Parameter;
use crate::{Error, Result};
use serde::Serialize;
use tree::Node;

/// The WITSML 1.x data-object namespace.
pub const NAMESPACE: &str = "http://www.witsml.org/schemas/1series";
/// The one version read and written.
pub const VERSION: &str = "1.4.1.1";
/// Standard gravity (m/s²), the unit `gn`.
const GN: f64 = 9.80665;

/// The north the azimuths are measured from (`aziRef`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum North {
    True,
    Magnetic,
    Grid,
    Unknown,
}

impl North {
    /// The `aziRef` word.
    pub fn word(self) -> &'static str {
        match self {
            North::True => "true north",
            North::Magnetic => "magnetic north",
            North::Grid => "grid north",
            North::Unknown => "unknown",
        }
    }
    fn parse(text: &str) -> Option<North> {
        [North::True, North::Magnetic, North::Grid, North::Unknown].into_iter().find(|n| n.word() == text.trim())
    }
}

/// The reference field a station was checked against.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MagneticReference {
    pub g_ms2: Option<f64>,
    pub total_field_nt: Option<f64>,
    pub dip_deg: Option<f64>,
    /// `magModelUsed`: the model the reference came from (WMM, IFR …).
    pub model: Option<String>,
}

/// One station's readings in the body frame, x y z (gravity m/s², field nT).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RawData {
    pub g_ms2: Option<[f64; 3]>,
    pub h_nt: Option<[f64; 3]>,
}

/// The survey corrections applied to a station; each correction is corrected − measured.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Corrections {
    /// `axialMagInterferenceCorUsed`: the axial (drill string) correction ran.
    pub axial: bool,
    /// `MSACorUsed`: multi-station analysis ran.
    pub msa: bool,
    /// `magAxialDrlstrCor` (nT).
    pub axial_nt: Option<f64>,
    /// `magTran1MSACor`, `magTran2MSACor`, `magAxialMSACor` as x y z (nT).
    pub msa_nt: Option<[f64; 3]>,
    /// `stnMagDeclUsed` (degrees).
    pub declination_deg: Option<f64>,
}

/// The station's own totals (`valid`).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Valid {
    pub total_field_nt: Option<f64>,
    pub dip_deg: Option<f64>,
    pub g_ms2: Option<f64>,
}

/// One `trajectoryStation`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectoryStation {
    /// Measured depth (metres).
    pub md_m: f64,
    pub inc_deg: f64,
    pub azi_deg: f64,
    /// `typeTrajStation` (`MWD`, `tie in point`, …).
    pub kind: String,
    /// North, east, TVD (metres), where known (`dispNs`, `dispEw`, `tvd`).
    pub nev_m: Option<[f64; 3]>,
    pub raw: RawData,
    pub corrections: Corrections,
    pub valid: Valid,
}

/// One trajectory of a `trajectorys` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    pub well: String,
    pub wellbore: String,
    pub name: String,
    /// The unit the file gives md in.
    pub depth_unit: DepthUnit,
    pub north: North,
    /// `magDeclUsed` (degrees, east positive).
    pub declination_deg: Option<f64>,
    /// The first station's reference (`gravTotalFieldReference` …).
    pub reference: MagneticReference,
    /// `iscwsaToolErrorModel` (or `modelToolError`) of the first station that names one.
    pub error_model: Option<String>,
    pub stations: Vec<TrajectoryStation>,
}

/// Whether `text` is a WITSML document (its start has `<trajectorys` or the namespace).
pub fn is_witsml(text: &str) -> bool {
    let head: String = text.chars().take(2000).collect();
    head.trim_start_matches('\u{feff}').trim_start().starts_with('<') && (head.contains("<trajectorys") || head.contains(NAMESPACE))
}

fn refuse(place: &str, reason: impl std::fmt::Display) -> Error {
    Error::input(Parameter::Survey, format!("WITSML {place}: {reason}"))
}

/// A measure: its number and its unit's factor to the SI unit of `units`.
fn measure(n: &Node, place: &str, units: &[(&str, f64)]) -> Result<f64> {
    let at = format!("{place}, {}", n.name);
    let text = n.text.trim();
    let x = match text.parse::<f64>() {
        Ok(x) if x.is_finite() => x,
        _ => return Err(refuse(&at, format!("{text:?} is not a number"))),
    };
    let uom = n.attr("uom").unwrap_or("");
    match units.iter().find(|(u, _)| *u == uom) {
        Some((_, f)) => Ok(x * f),
        None => {
            let known: Vec<&str> = units.iter().map(|(u, _)| *u).collect();
            Err(refuse(&at, format!("unknown uom {uom:?} (drillcal reads {})", known.join(", "))))
        }
    }
}

const DEPTH: &[(&str, f64)] = &[("m", 1.0), ("ft", super::survey::FT)];
const ANGLE: &[(&str, f64)] = &[("dega", 1.0), ("rad", 180.0 / std::f64::consts::PI)];
const GRAVITY: &[(&str, f64)] = &[("m/s2", 1.0), ("gn", GN)];
const FIELD: &[(&str, f64)] = &[("nT", 1.0), ("uT", 1e3), ("µT", 1e3), ("gauss", 1e5)];

/// The child `name` of `n` as a measure, if present.
fn opt(n: &Node, name: &str, place: &str, units: &[(&str, f64)]) -> Result<Option<f64>> {
    n.child(name).map(|c| measure(c, place, units)).transpose()
}

/// Three children as x y z (`names` in axial, tran1, tran2 order), all or none.
fn triad(n: &Node, names: [&str; 3], place: &str, units: &[(&str, f64)]) -> Result<Option<[f64; 3]>> {
    let [z, x, y] = names.map(|c| opt(n, c, place, units));
    match (z?, x?, y?) {
        (Some(z), Some(x), Some(y)) => Ok(Some([x, y, z])),
        (None, None, None) => Ok(None),
        _ => {
            let missing: Vec<&str> = names.into_iter().filter(|c| n.child(c).is_none()).collect();
            Err(refuse(&format!("{place}, {}", n.name), format!("{} missing (all three axes or none)", missing.join(", "))))
        }
    }
}

fn flag(n: &Node, name: &str) -> bool {
    n.child(name).is_some_and(|c| matches!(c.text.trim(), "true" | "1"))
}

fn text_of(n: &Node, name: &str) -> Option<String> {
    n.child(name).map(|c| c.text.trim().to_string()).filter(|t| !t.is_empty())
}

fn station(n: &Node, k: usize) -> Result<(TrajectoryStation, DepthUnit, MagneticReference, Option<String>)> {
    let place = format!("trajectoryStation {k}");
    let required = |name: &str, units| match n.child(name) {
        Some(c) => measure(c, &place, units),
        None => Err(refuse(&place, format!("no {name}"))),
    };
    let md_m = required("md", DEPTH)?;
    let unit = match n.child("md").and_then(|m| m.attr("uom")) {
        Some("ft") => DepthUnit::Ft,
        _ => DepthUnit::M,
    };
    let (inc_deg, azi_deg) = (required("incl", ANGLE)?, required("azi", ANGLE)?);
    if !(0.0..=180.0).contains(&inc_deg) {
        return Err(refuse(&format!("{place}, incl"), format!("{inc_deg}° is outside 0–180°")));
    }
    let disp = [opt(n, "dispNs", &place, DEPTH)?, opt(n, "dispEw", &place, DEPTH)?, opt(n, "tvd", &place, DEPTH)?];
    let raw = match n.child("rawData") {
        Some(r) => RawData {
            g_ms2: triad(r, ["gravAxialRaw", "gravTran1Raw", "gravTran2Raw"], &place, GRAVITY)?,
            h_nt: triad(r, ["magAxialRaw", "magTran1Raw", "magTran2Raw"], &place, FIELD)?,
        },
        None => RawData::default(),
    };
    let mut corrections =
        Corrections { axial: flag(n, "axialMagInterferenceCorUsed"), msa: flag(n, "MSACorUsed"), ..Corrections::default() };
    if let Some(c) = n.child("corUsed") {
        corrections.axial_nt = opt(c, "magAxialDrlstrCor", &place, FIELD)?;
        corrections.msa_nt = triad(c, ["magAxialMSACor", "magTran1MSACor", "magTran2MSACor"], &place, FIELD)?;
        corrections.declination_deg = opt(c, "stnMagDeclUsed", &place, ANGLE)?;
    }
    let valid = match n.child("valid") {
        Some(v) => Valid {
            total_field_nt: opt(v, "magTotalFieldCalc", &place, FIELD)?,
            dip_deg: opt(v, "magDipAngleCalc", &place, ANGLE)?,
            g_ms2: opt(v, "gravTotalFieldCalc", &place, GRAVITY)?,
        },
        None => Valid::default(),
    };
    let reference = MagneticReference {
        g_ms2: opt(n, "gravTotalFieldReference", &place, GRAVITY)?,
        total_field_nt: opt(n, "magTotalFieldReference", &place, FIELD)?,
        dip_deg: opt(n, "magDipAngleReference", &place, ANGLE)?,
        model: text_of(n, "magModelUsed"),
    };
    let model = text_of(n, "iscwsaToolErrorModel").or_else(|| text_of(n, "modelToolError"));
    let nev_m = match disp {
        [Some(a), Some(b), Some(c)] => Some([a, b, c]),
        _ => None,
    };
    let kind = text_of(n, "typeTrajStation").unwrap_or_else(|| "unknown".into());
    Ok((TrajectoryStation { md_m, inc_deg, azi_deg, kind, nev_m, raw, corrections, valid }, unit, reference, model))
}

/// Reads a WITSML 1.4.1.1 `trajectorys` document with one trajectory (see the module docs).
pub fn read(text: &str) -> Result<Trajectory> {
    let root = tree::parse(text)?;
    if root.name != "trajectorys" {
        return Err(refuse(&format!("<{}>", root.name), "the root element must be <trajectorys> (a WITSML 1.4.1.1 trajectory)"));
    }
    match root.attr("version") {
        Some(VERSION) => {}
        v => return Err(refuse("trajectorys", format!("version {:?}: drillcal reads {VERSION}", v.unwrap_or("")))),
    }
    let mut all = root.all("trajectory");
    let t = all.next().ok_or_else(|| refuse("trajectorys", "no trajectory"))?;
    if all.next().is_some() {
        return Err(refuse("trajectorys", "more than one trajectory: drillcal reads one per file"));
    }
    let declination_deg = opt(t, "magDeclUsed", "trajectory", ANGLE)?;
    let north = match text_of(t, "aziRef") {
        Some(w) => North::parse(&w).ok_or_else(|| refuse("trajectory, aziRef", format!("{w:?} is not a north WITSML names")))?,
        None => North::Unknown,
    };
    let mut stations = Vec::new();
    let (mut unit, mut reference, mut error_model) = (None, None, None);
    for (k, n) in t.all("trajectoryStation").enumerate() {
        let (s, u, r, m) = station(n, k + 1)?;
        unit = unit.or(Some(u));
        if reference.is_none() && r != MagneticReference::default() {
            reference = Some(r);
        }
        error_model = error_model.or(m);
        stations.push(s);
    }
    if stations.is_empty() {
        return Err(refuse("trajectory", "no trajectoryStation"));
    }
    Ok(Trajectory {
        well: text_of(t, "nameWell").unwrap_or_default(),
        wellbore: text_of(t, "nameWellbore").unwrap_or_default(),
        name: text_of(t, "name").unwrap_or_default(),
        depth_unit: unit.unwrap_or_default(),
        north,
        declination_deg,
        reference: reference.unwrap_or_default(),
        error_model,
        stations,
    })
}

#[cfg(test)]
mod tests;
