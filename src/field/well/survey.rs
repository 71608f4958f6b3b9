//! A survey: stations (md, inclination, azimuth true north) and the header the error model
//! needs (total field, dip, declination; gravity, latitude, depth unit), read from CSV.
//!
//! The file: header lines `name,value` (or `name: value`) before a column header with
//! `md`, `inc`, `azi` (other columns are ignored), then one station per row. Header
//! names: `latitude`, `total field` (nT), `dip`, `declination` (east positive), `g`
//! (m/s², default 9.80665), `depth units` (`m` or `ft`, default m). Records are read by
//! csv-core (quotes, `,` `;` or tab).

use super::weighting::At;
use crate::base::error::Parameter;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Standard gravity (m/s²), the default G.
pub const G_STANDARD: f64 = 9.80665;
/// Metres per foot.
pub const FT: f64 = 0.3048;

/// The unit of md, north, east and TVD.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "lowercase")]
pub enum DepthUnit {
    #[default]
    M,
    Ft,
}

impl DepthUnit {
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            DepthUnit::M => 1.0,
            DepthUnit::Ft => FT,
        }
    }
    pub fn parse(text: &str) -> Option<Self> {
        match text.trim().to_ascii_lowercase().as_str() {
            "m" | "metre" | "metres" | "meter" | "meters" => Some(DepthUnit::M),
            "ft" | "feet" | "foot" => Some(DepthUnit::Ft),
            _ => None,
        }
    }
}

/// The reference field and place of a survey.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Header {
    pub latitude_deg: Option<f64>,
    pub g_ms2: f64,
    pub total_field_nt: f64,
    pub dip_deg: f64,
    /// East positive: magnetic azimuth = true azimuth − declination.
    pub declination_deg: f64,
    pub depth_unit: DepthUnit,
}

/// Header values given beside the file (the command line's, the page's); they win over
/// the file's. `place` (`lat`, `lon`, `date`) fills total field, dip and declination that
/// neither gives from the World Magnetic Model.
#[derive(Debug, Clone, Default, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(default)]
pub struct HeaderOptions {
    pub latitude_deg: Option<f64>,
    pub g_ms2: Option<f64>,
    pub total_field_nt: Option<f64>,
    pub dip_deg: Option<f64>,
    pub declination_deg: Option<f64>,
    pub depth_unit: Option<DepthUnit>,
    pub place: Option<Place>,
}

impl HeaderOptions {
    /// `[total field, dip, declination, latitude]` as known, with what is missing of the
    /// first three (and the latitude) from the World Magnetic Model at `place`, if given.
    pub(crate) fn with_place(&self, known: [Option<f64>; 4]) -> Result<[Option<f64>; 4]> {
        let [field, dip, dec, latitude] = known;
        match &self.place {
            Some(p) if field.is_none() || dip.is_none() || dec.is_none() => {
                let f = crate::base::dip::field_at(p.lat_deg, p.lon_deg, p.height_m, &p.date)?;
                Ok([
                    field.or(Some(f.total_field_nt)),
                    dip.or(Some(f.dip_deg)),
                    dec.or(Some(f.declination_deg)),
                    latitude.or(Some(p.lat_deg)),
                ])
            }
            _ => Ok(known),
        }
    }
}

pub use crate::field::apply::Place;

/// One survey station: md in the survey's depth unit, angles in degrees, the azimuth
/// from true north; where `apply` made it, the shot it came from. The one station type
/// from apply to the propagation (docs/DECISIONS.md "One survey station type").
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable, rename = "SurveyStation"))]
pub struct Station {
    pub md: f64,
    pub inc_deg: f64,
    pub azi_deg: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shot: Option<Box<Shot>>,
}

impl Station {
    /// A station typed as md, inclination and true azimuth, without a shot behind it.
    pub fn new(md: f64, inc_deg: f64, azi_deg: f64) -> Station {
        Station { md, inc_deg, azi_deg, shot: None }
    }
}

/// The shot behind a station that `apply` made: its file line, run, the readings as the
/// calibration corrected them (body frame, apply's units), the magnetic azimuth the true
/// one was made from (the corrected one where a correction ran), the correction and QC.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable, rename = "SurveyShot"))]
pub struct Shot {
    pub line: usize,
    #[serde(default)]
    pub run: Option<String>,
    #[serde(default)]
    pub g: Option<[f64; 3]>,
    #[serde(default)]
    pub h: Option<[f64; 3]>,
    pub azimuth_magnetic_deg: f64,
    /// The correction behind `azimuth_magnetic_deg` (`None`: the calibration's azimuth).
    #[serde(default)]
    pub correction: Option<crate::field::correct::Method>,
    /// The QC of the shot as used (the corrected shot's where a correction ran).
    pub pass: bool,
}

/// A checked survey: md increasing, inclination within 0–180°.
#[derive(Debug, Clone, PartialEq)]
pub struct Survey {
    pub header: Header,
    pub stations: Vec<Station>,
}

impl Survey {
    /// Checks the stations and the header (the first station is the tie-on).
    pub fn new(header: Header, stations: Vec<Station>) -> Result<Survey> {
        check_header(&header)?;
        if stations.len() < 2 {
            return Err(Error::input(Parameter::Survey, format!("needs a tie-on and at least one station, got {} row(s)", stations.len())));
        }
        for (k, s) in stations.iter().enumerate() {
            check_station(s, k + 1)?;
            if k > 0 && s.md <= stations[k - 1].md {
                return Err(Error::input(
                    Parameter::Survey,
                    format!("md must increase: station {} has md {} after {}", k + 1, s.md, stations[k - 1].md),
                ));
            }
        }
        Ok(Survey { header, stations })
    }

    /// The stations as the propagation reads them (SI units, radians) and their TVD.
    pub fn stations_at(&self) -> Vec<At> {
        let h = &self.header;
        let f = h.depth_unit.metres();
        let md: Vec<f64> = self.stations.iter().map(|s| s.md * f).collect();
        let inc: Vec<f64> = self.stations.iter().map(|s| s.inc_deg.to_radians()).collect();
        let azi: Vec<f64> = self.stations.iter().map(|s| s.azi_deg.to_radians()).collect();
        let pos = super::min_curvature::positions(&md, &inc, &azi);
        let dec = h.declination_deg.to_radians();
        (0..md.len())
            .map(|k| At {
                md: md[k],
                tvd: pos[k][2],
                inc: inc[k],
                azi_true: azi[k],
                azi_mag: azi[k] - dec,
                dmd: if k == 0 { 0.0 } else { md[k] - md[k - 1] },
                g: h.g_ms2,
                b_nt: h.total_field_nt,
                dip: h.dip_deg.to_radians(),
            })
            .collect()
    }
}

fn check_station(s: &Station, row: usize) -> Result<()> {
    let bad = |m: String| Error::input(Parameter::Survey, format!("station {row}: {m}"));
    if !(s.md.is_finite() && s.inc_deg.is_finite() && s.azi_deg.is_finite()) {
        return Err(bad("md, inc and azi must be finite numbers".into()));
    }
    if !(0.0..=180.0).contains(&s.inc_deg) {
        return Err(bad(format!("inclination {}° is outside 0–180°", s.inc_deg)));
    }
    Ok(())
}

fn check_header(h: &Header) -> Result<()> {
    let range = |name: Parameter, v: f64, lo: f64, hi: f64, unit: &str| {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(Error::input(name, format!("must be between {lo} and {hi} {unit}, got {v}")))
        }
    };
    range(Parameter::TotalField, h.total_field_nt, 1000.0, 100_000.0, "nT (a field in µT or gauss: give it in nT)")?;
    range(Parameter::Dip, h.dip_deg, -89.9, 89.9, "degrees")?;
    range(Parameter::Declination, h.declination_deg, -180.0, 180.0, "degrees")?;
    range(Parameter::G, h.g_ms2, 9.7, 9.9, "m/s²")?;
    if let Some(l) = h.latitude_deg {
        range(Parameter::Latitude, l, -90.0, 90.0, "degrees")?;
    }
    Ok(())
}

/// A header or column name as compared: lower case, letters and digits only, without a
/// unit in brackets (`Btotal (nT)` → `btotal`).
fn key(name: &str) -> String {
    let s = name.trim();
    let s = match s.find(['(', '[']) {
        Some(k) if k > 0 => &s[..k],
        _ => s,
    };
    s.chars().filter(char::is_ascii_alphanumeric).collect::<String>().to_ascii_lowercase()
}

#[derive(Clone, Copy, PartialEq)]
enum HeaderKey {
    Latitude,
    Field,
    Dip,
    Declination,
    Gravity,
    DepthUnit,
}

fn header_key(k: &str) -> Option<HeaderKey> {
    Some(match k {
        "latitude" | "lat" => HeaderKey::Latitude,
        "totalfield" | "btotal" | "bfield" | "b" | "mtot" | "field" | "f" => HeaderKey::Field,
        "dip" | "dipangle" | "magneticdip" => HeaderKey::Dip,
        "declination" | "dec" | "magneticdeclination" => HeaderKey::Declination,
        "g" | "gravity" | "gtotal" | "gtot" | "gfield" => HeaderKey::Gravity,
        "depthunits" | "depthunit" | "units" => HeaderKey::DepthUnit,
        _ => return None,
    })
}

fn column(k: &str) -> Option<usize> {
    match k {
        "md" | "measureddepth" | "depth" => Some(0),
        "inc" | "incl" | "inclination" => Some(1),
        "azi" | "az" | "azimuth" | "azt" | "azimuthtrue" => Some(2),
        _ => None,
    }
}

/// The records of `text` (csv-core), each with its 1-based line; blank lines skipped.
pub(super) fn records(text: &str, delimiter: u8) -> Vec<(usize, Vec<String>)> {
    let mut out = Vec::new();
    let mut r = csv_core::ReaderBuilder::new().delimiter(delimiter).build();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        // one line at a time with its terminator: csv-core then ends the record in one call
        let mut bytes = line.trim_end_matches('\r').as_bytes().to_vec();
        bytes.push(b'\n');
        let mut buf = vec![0u8; bytes.len()];
        let mut ends = vec![0usize; bytes.len()];
        r.reset();
        let (_, _, _, count) = r.read_record(&bytes, &mut buf, &mut ends);
        let mut start = 0;
        let cells = ends[..count]
            .iter()
            .map(|&end| {
                let c = String::from_utf8_lossy(&buf[start..end]).trim().to_string();
                start = end;
                c
            })
            .collect();
        out.push((n + 1, cells));
    }
    out
}

/// The delimiter of the column header line: `;` or tab where the line has them, else `,`.
fn delimiter(text: &str) -> u8 {
    let head = text.lines().find(|l| {
        let k: Vec<String> = l.split([',', ';', '\t']).map(key).collect();
        [0, 1, 2].iter().all(|c| k.iter().any(|x| column(x) == Some(*c)))
    });
    match head {
        Some(l) if l.contains(';') => b';',
        Some(l) if l.contains('\t') && !l.contains(',') => b'\t',
        _ => b',',
    }
}

fn number(cell: &str, line: usize, col: usize, name: &str) -> Result<f64> {
    match cell.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ if cell.is_empty() => Err(Error::csv(line, Some(col), Some(name), "empty cell")),
        _ => Err(Error::csv(line, Some(col), Some(name), format!("{cell:?} is not a finite number"))),
    }
}

/// Reads a survey file (see the module docs); `o` fills or overrides header values.
pub fn parse(text: &str, o: &HeaderOptions) -> Result<Survey> {
    let mut vals: [Option<(usize, String)>; 6] = Default::default();
    let mut cols: Option<[usize; 3]> = None;
    let mut stations = Vec::new();
    for (line, cells) in records(text, delimiter(text)) {
        let Some(c) = cols else {
            let keys: Vec<String> = cells.iter().map(|c| key(c)).collect();
            let idx: Vec<Option<usize>> = (0..3).map(|j| keys.iter().position(|k| column(k) == Some(j))).collect();
            if let [Some(a), Some(b), Some(z)] = idx[..] {
                cols = Some([a, b, z]);
                continue;
            }
            // `name,value` or `name: value` (a `#` before the name is allowed)
            let first = cells.first().map(|c| c.trim_start_matches('#').to_string()).unwrap_or_default();
            let (name, value) = match first.split_once([':', '=']) {
                Some((n, v)) if cells.len() == 1 || cells[1].is_empty() => (n.to_string(), v.trim().to_string()),
                _ => (first.clone(), cells.get(1).cloned().unwrap_or_default()),
            };
            if let Some(h) = header_key(&key(&name)) {
                vals[h as usize] = Some((line, value));
            }
            continue;
        };
        if cells.len() == 1 && cells[0].starts_with('#') {
            continue;
        }
        let get = |j: usize| -> Result<f64> {
            let name = ["md", "inc", "azi"][j];
            let cell = cells.get(c[j]).ok_or_else(|| Error::csv(line, Some(c[j] + 1), Some(name), "missing cell"))?;
            number(cell, line, c[j] + 1, name)
        };
        let s = Station::new(get(0)?, get(1)?, get(2)?);
        if let Some(p) = stations.last().map(|p: &Station| p.md).filter(|p| s.md <= *p) {
            return Err(Error::csv(line, Some(c[0] + 1), Some("md"), format!("md must increase: {} after {p}", s.md)));
        }
        if !(0.0..=180.0).contains(&s.inc_deg) {
            return Err(Error::csv(line, Some(c[1] + 1), Some("inc"), format!("inclination {}° is outside 0–180°", s.inc_deg)));
        }
        stations.push(s);
    }
    if cols.is_none() {
        return Err(Error::csv(1, None, None, "no column header with md, inc and azi"));
    }
    let value = |h: HeaderKey, what: &str| -> Result<Option<f64>> {
        match &vals[h as usize] {
            Some((line, v)) => {
                let v = v.trim().trim_end_matches("nT").trim_end_matches('°').trim();
                crate::base::dip::parse_angle(v, Parameter::SurveyHeader)
                    .map(Some)
                    .map_err(|_| Error::csv(*line, Some(2), Some(what), format!("cannot read {v:?}")))
            }
            None => Ok(None),
        }
    };
    let unit = match (&o.depth_unit, &vals[HeaderKey::DepthUnit as usize]) {
        (Some(u), _) => *u,
        (None, Some((line, v))) => {
            DepthUnit::parse(v).ok_or_else(|| Error::csv(*line, Some(2), Some("depth units"), format!("{v:?}: m or ft")))?
        }
        (None, None) => DepthUnit::M,
    };
    let [field, dip, dec, latitude] = o.with_place([
        o.total_field_nt.or(value(HeaderKey::Field, "total field")?),
        o.dip_deg.or(value(HeaderKey::Dip, "dip")?),
        o.declination_deg.or(value(HeaderKey::Declination, "declination")?),
        o.latitude_deg.or(value(HeaderKey::Latitude, "latitude")?),
    ])?;
    let missing: Vec<&str> =
        [("total field (nT)", field), ("dip", dip), ("declination", dec)].iter().filter(|(_, v)| v.is_none()).map(|(n, _)| *n).collect();
    if !missing.is_empty() {
        return Err(Error::input(Parameter::SurveyHeader,
            format!(
                "missing {}: add header lines such as `total field,50000` `dip,72` `declination,-4` before the md,inc,azi header, or give the place and date for the World Magnetic Model",
                missing.join(", ")
            ),
        ));
    }
    let header = Header {
        latitude_deg: latitude,
        g_ms2: o.g_ms2.or(value(HeaderKey::Gravity, "g")?).unwrap_or(G_STANDARD),
        total_field_nt: field.unwrap_or_default(),
        dip_deg: dip.unwrap_or_default(),
        declination_deg: dec.unwrap_or_default(),
        depth_unit: unit,
    };
    Survey::new(header, stations)
}
