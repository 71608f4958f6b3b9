//! `apply`'s output as a survey: its report (the page's hand-over), its CSV or its JSON
//! read as they are, each made into the same [`AppliedSurvey`] — stations with md from
//! `md_m`, the inclination, the true azimuth (the corrected one where a correction ran),
//! the shot behind each — and then, with the reference field, dip and declination, a
//! [`Survey`] for the propagation ([`AppliedSurvey::survey`]).
//!
//! The declination is the one given beside the file, else apply's, else the World
//! Magnetic Model's at the place given; without one the survey is refused naming
//! [`Parameter::Declination`]. Rows that failed QC stay stations (a note says which).

use super::survey::{self, DepthUnit, Header, HeaderOptions, Shot, Station, Survey, G_STANDARD};
use crate::base::error::Parameter;
use crate::base::geometry::modulo;
use crate::field::apply::{ApplyReport, Declination, DeclinationSource};
use crate::field::correct::Method;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Apply's stations and what it knew of the reference: the field (nT, where apply's unit
/// is nT) and dip it checked against, the declination and its source.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct AppliedSurvey {
    pub total_field_nt: Option<f64>,
    pub dip_deg: Option<f64>,
    pub declination: Option<Declination>,
    /// `azi_deg` from true north where the declination is known; until then the magnetic
    /// azimuth (each station's `shot` has it either way).
    pub stations: Vec<Station>,
    /// What a user should know: rows that failed QC, shots the correction left.
    #[serde(default)]
    pub notes: Vec<String>,
}

/// One row of apply's output as read from any of its forms.
#[derive(Debug, Clone, Default)]
struct Row {
    line: usize,
    md_m: Option<f64>,
    inc: Option<f64>,
    azi: Option<f64>,
    /// The azimuth from true north as apply wrote it, where it had a declination.
    azi_true: Option<f64>,
    g: Option<[f64; 3]>,
    h: Option<[f64; 3]>,
    run: Option<String>,
    pass: bool,
    /// After a correction: the corrected azimuth, magnetic and true (`None`: the shot was
    /// not corrected), and its QC.
    corrected: Option<(Option<f64>, Option<f64>, bool)>,
}

/// Apply's output as read: the reference, the declination, the correction and the rows.
#[derive(Debug, Clone, Default)]
struct Applied {
    field_nt: Option<f64>,
    dip_deg: Option<f64>,
    declination: Option<Declination>,
    correction: Option<Method>,
    rows: Vec<Row>,
}

/// The lines of a list, at most 20 of them.
fn lines(l: &[usize]) -> String {
    let mut s: Vec<String> = l.iter().take(20).map(usize::to_string).collect();
    if l.len() > 20 {
        s.push("…".into());
    }
    s.join(", ")
}

impl Applied {
    /// The stations: md, inclination, the corrected magnetic azimuth where the correction
    /// ran (else the calibration's), made true with the declination where it is known.
    fn survey(self) -> Result<AppliedSurvey> {
        let (mut failed, mut left) = (Vec::new(), Vec::new());
        let mut stations = Vec::with_capacity(self.rows.len());
        for r in self.rows {
            let md = r.md_m.ok_or_else(|| {
                Error::input(Parameter::Survey, format!("line {}: apply's output has no md_m: the survey file needs an md column", r.line))
            })?;
            let (Some(inc), Some(azi)) = (r.inc, r.azi) else {
                return Err(Error::input(
                    Parameter::Survey,
                    format!("line {}: apply's output has no inclination and azimuth (both triads are needed)", r.line),
                ));
            };
            let (azimuth, written, correction, pass) = match (r.corrected, self.correction) {
                (Some((Some(a), t, pass)), method) => (a, t, method, pass),
                (Some((None, _, _)), _) => {
                    left.push(r.line);
                    (azi, r.azi_true, None, r.pass)
                }
                (None, _) => (azi, r.azi_true, None, r.pass),
            };
            if !pass {
                failed.push(r.line);
            }
            // the true azimuth as apply wrote it, else made here from the magnetic one
            let true_north = match self.declination {
                Some(d) => written.unwrap_or_else(|| modulo(azimuth + d.deg, 360.0)),
                None => azimuth,
            };
            let shot = Shot { line: r.line, run: r.run, g: r.g, h: r.h, azimuth_magnetic_deg: azimuth, correction, pass };
            stations.push(Station { md, inc_deg: inc, azi_deg: true_north, shot: Some(Box::new(shot)) });
        }
        let mut notes = Vec::new();
        if !failed.is_empty() {
            notes.push(format!(
                "{} of {} stations failed apply's QC (lines {}): they are stations all the same; check them before relying on the positions",
                failed.len(),
                stations.len(),
                lines(&failed)
            ));
        }
        if !left.is_empty() {
            notes.push(format!("{} shots were not corrected (lines {}): their uncorrected azimuth is used", left.len(), lines(&left)));
        }
        Ok(AppliedSurvey { total_field_nt: self.field_nt, dip_deg: self.dip_deg, declination: self.declination, stations, notes })
    }
}

/// Apply's report as stations (the page hands these to the Well tab).
pub fn from_report(r: &ApplyReport) -> Result<AppliedSurvey> {
    let reference = &r.qc.reference;
    let applied = Applied {
        field_nt: reference.field.filter(|_| reference.field_units == "nT"),
        dip_deg: reference.dip_deg,
        declination: r.declination,
        correction: r.correction.as_ref().map(|c| c.mode),
        rows: r
            .rows
            .iter()
            .map(|row| Row {
                line: row.line,
                md_m: row.md_m,
                inc: row.inclination_deg,
                azi: row.azimuth_deg,
                azi_true: row.azimuth_true_deg,
                g: row.g,
                h: row.h,
                run: row.run.clone(),
                pass: row.pass,
                corrected: row.corrected.as_ref().map(|c| (c.azimuth_deg, c.azimuth_true_deg, c.pass)),
            })
            .collect(),
    };
    applied.survey()
}

impl AppliedSurvey {
    /// The survey for the propagation. Field, dip and declination: those of `o`, else
    /// apply's, else the World Magnetic Model's at `o.place`; a declination of `o` other
    /// than apply's makes the azimuths true again from the magnetic ones. md in metres.
    pub fn survey(&self, o: &HeaderOptions) -> Result<Survey> {
        let wmm = match (&o.place, (o.total_field_nt.or(self.total_field_nt), o.dip_deg.or(self.dip_deg), self.declination)) {
            (Some(p), (None, _, _) | (_, None, _) | (_, _, None)) => {
                Some(crate::base::dip::field_at(p.lat_deg, p.lon_deg, p.height_m, &p.date)?)
            }
            _ => None,
        };
        let field = o.total_field_nt.or(self.total_field_nt).or(wmm.as_ref().map(|w| w.total_field_nt));
        let dip = o.dip_deg.or(self.dip_deg).or(wmm.as_ref().map(|w| w.dip_deg));
        let declination = match (o.declination_deg, self.declination, &wmm) {
            (Some(d), _, _) => Some(Declination { deg: d, source: DeclinationSource::User }),
            (None, Some(d), _) => Some(d),
            (None, None, Some(w)) => Some(Declination { deg: w.declination_deg, source: DeclinationSource::Wmm }),
            (None, None, None) => None,
        };
        let Some(dec) = declination else {
            return Err(Error::input(
                Parameter::Declination,
                "apply's output has no declination, so its azimuths are magnetic: give the declination, or the place and date for the World Magnetic Model",
            ));
        };
        let (Some(field), Some(dip)) = (field, dip) else {
            let missing: Vec<&str> =
                [("total field (nT)", field), ("dip", dip)].iter().filter(|(_, v)| v.is_none()).map(|(n, _)| *n).collect();
            return Err(Error::input(
                Parameter::SurveyHeader,
                format!("apply's output gives no {}: give it, or the place and date for the World Magnetic Model", missing.join(", ")),
            ));
        };
        let again = self.declination != Some(dec);
        let stations = self
            .stations
            .iter()
            .map(|s| match (&s.shot, again) {
                (Some(shot), true) => Station { azi_deg: modulo(shot.azimuth_magnetic_deg + dec.deg, 360.0), ..s.clone() },
                _ => s.clone(),
            })
            .collect();
        let header = Header {
            latitude_deg: o.latitude_deg.or(o.place.as_ref().map(|p| p.lat_deg)),
            g_ms2: o.g_ms2.unwrap_or(G_STANDARD),
            total_field_nt: field,
            dip_deg: dip,
            declination_deg: dec.deg,
            depth_unit: DepthUnit::M,
        };
        Survey::new(header, stations)
    }
}

/// A survey file as `uncertainty` and the Well tab take it: apply's CSV (its first line
/// `# drillcal apply`) or JSON (an object with `rows` and `qc`), else a survey CSV
/// ([`survey::parse`]); with the notes apply's output gives.
pub fn read(text: &str, o: &HeaderOptions) -> Result<(Survey, Vec<String>)> {
    let t = text.trim_start_matches('\u{feff}').trim_start();
    let applied = if t.starts_with('{') {
        Some(from_json(t)?)
    } else if t.starts_with("# drillcal apply") {
        Some(from_csv(t)?)
    } else {
        None
    };
    match applied {
        Some(a) => Ok((a.survey(o)?, a.notes)),
        // a survey CSV or a WITSML trajectory (told apart by content)
        None => Ok((super::witsml::parse_survey(text, o)?, Vec::new())),
    }
}

/// Apply's JSON (`drillcal apply --format json`).
pub fn from_json(text: &str) -> Result<AppliedSurvey> {
    #[derive(Deserialize)]
    struct Report {
        rows: Vec<JsonRow>,
        qc: Qc,
        #[serde(default)]
        declination: Option<Declination>,
        #[serde(default)]
        correction: Option<Mode>,
    }
    #[derive(Deserialize)]
    struct Qc {
        reference: Reference,
    }
    #[derive(Deserialize)]
    struct Reference {
        field: Option<f64>,
        field_units: String,
        dip_deg: Option<f64>,
    }
    #[derive(Deserialize)]
    struct Mode {
        mode: Method,
    }
    #[derive(Deserialize)]
    struct JsonRow {
        line: usize,
        g: Option<[f64; 3]>,
        h: Option<[f64; 3]>,
        inclination_deg: Option<f64>,
        azimuth_deg: Option<f64>,
        #[serde(default)]
        azimuth_true_deg: Option<f64>,
        pass: bool,
        #[serde(default)]
        md_m: Option<f64>,
        #[serde(default)]
        run: Option<String>,
        #[serde(default)]
        corrected: Option<JsonCorrected>,
    }
    #[derive(Deserialize)]
    struct JsonCorrected {
        azimuth_deg: Option<f64>,
        #[serde(default)]
        azimuth_true_deg: Option<f64>,
        pass: bool,
    }
    let r: Report = serde_json::from_str(text).map_err(|e| {
        Error::input(Parameter::Survey, format!("a JSON survey must be apply's output (drillcal apply --format json): {e}"))
    })?;
    let reference = r.qc.reference;
    let applied = Applied {
        field_nt: reference.field.filter(|_| reference.field_units == "nT"),
        dip_deg: reference.dip_deg,
        declination: r.declination,
        correction: r.correction.map(|c| c.mode),
        rows: r
            .rows
            .into_iter()
            .map(|row| Row {
                line: row.line,
                md_m: row.md_m,
                inc: row.inclination_deg,
                azi: row.azimuth_deg,
                azi_true: row.azimuth_true_deg,
                g: row.g,
                h: row.h,
                run: row.run,
                pass: row.pass,
                corrected: row.corrected.map(|c| (c.azimuth_deg, c.azimuth_true_deg, c.pass)),
            })
            .collect(),
    };
    applied.survey()
}

/// The number after `word ` in a `#` line (`field 48500 nT (WMM)` → 48500), if any.
fn after(line: &str, word: &str) -> Option<f64> {
    let rest = &line[line.find(word)? + word.len()..];
    rest.split_whitespace().next()?.trim_end_matches([',', ';']).parse().ok()
}

/// Apply's CSV (`drillcal apply --format csv`): its `#` lines and its columns by name.
pub fn from_csv(text: &str) -> Result<AppliedSurvey> {
    let mut a = Applied::default();
    let mut cols: Option<Vec<String>> = None;
    for l in text.lines().map(str::trim).take_while(|l| l.starts_with('#')) {
        if let Some(r) = l.strip_prefix("# reference:") {
            a.field_nt = after(r, " field ").filter(|_| r.contains(" nT ("));
            a.dip_deg = after(r, " dip ");
        } else if let Some(d) = l.strip_prefix("# declination:") {
            let deg = d.split_whitespace().next().and_then(|x| x.parse().ok());
            let source = d.split(['(', ')']).nth(1).and_then(DeclinationSource::from_word);
            a.declination = deg.zip(source).map(|(deg, source)| Declination { deg, source });
        } else if let Some(m) = l.strip_prefix("# correction:") {
            a.correction = m.split_whitespace().next().and_then(|m| m.parse().ok());
        }
    }
    for (line, cells) in survey::records(text, b',') {
        let Some(names) = &cols else {
            if cells.first().map(String::as_str) == Some("line") {
                cols = Some(cells);
            }
            continue;
        };
        let cell =
            |name: &str| names.iter().position(|n| n == name).and_then(|k| cells.get(k)).map(String::as_str).filter(|c| !c.is_empty());
        let number = |name: &str| -> Result<Option<f64>> {
            cell(name)
                .map(|c| c.parse::<f64>().map_err(|_| Error::csv(line, None, Some(name), format!("{c:?} is not a number"))))
                .transpose()
        };
        let three = |names: [&str; 3]| -> Result<Option<[f64; 3]>> {
            Ok(match (number(names[0])?, number(names[1])?, number(names[2])?) {
                (Some(x), Some(y), Some(z)) => Some([x, y, z]),
                _ => None,
            })
        };
        let corrected = names.iter().any(|n| n == "corrected_azimuth_deg");
        a.rows.push(Row {
            line: cell("line").and_then(|l| l.parse().ok()).unwrap_or(line),
            md_m: number("md_m")?,
            inc: number("inclination_deg")?,
            azi: number("azimuth_deg")?,
            azi_true: number("azimuth_true_deg")?,
            g: three(["gx", "gy", "gz"])?,
            h: three(["hx", "hy", "hz"])?,
            run: cell("run").map(str::to_string),
            pass: cell("pass") == Some("true"),
            corrected: corrected
                .then(|| -> Result<_> {
                    Ok((number("corrected_azimuth_deg")?, number("corrected_azimuth_true_deg")?, cell("corrected_pass") == Some("true")))
                })
                .transpose()?,
        });
    }
    if cols.is_none() {
        return Err(Error::csv(1, None, None, "apply's CSV without its column header (line,temp_c,gx,…)"));
    }
    a.survey()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn station(md: f64, magnetic: f64, pass: bool) -> Row {
        Row { line: md as usize, md_m: Some(md), inc: Some(10.0), azi: Some(magnetic), pass, ..Row::default() }
    }

    #[test]
    fn a_hash_line_gives_its_numbers() {
        let r = " G 1 (calibration), field 51000 nT (WMM), dip 73.5 (user); limits g=0.003";
        assert_eq!((after(r, " field "), after(r, " dip ")), (Some(51000.0), Some(73.5)));
        assert_eq!(after(" G 1 (none), field  nT (none), dip  (none)", " dip "), None);
    }

    #[test]
    fn the_declination_makes_the_magnetic_azimuths_true_and_a_later_one_wins() {
        let a = Applied {
            field_nt: Some(50_000.0),
            dip_deg: Some(70.0),
            declination: Some(Declination { deg: 5.0, source: DeclinationSource::Header }),
            rows: vec![station(100.0, 358.0, true), station(130.0, 10.0, false)],
            ..Applied::default()
        };
        let s = a.survey().unwrap_or_default();
        assert_eq!(s.stations.iter().map(|s| s.azi_deg).collect::<Vec<_>>(), [3.0, 15.0]);
        assert!(s.notes[0].starts_with("1 of 2 stations failed apply's QC (lines 130)"), "{:?}", s.notes);
        let o = HeaderOptions { declination_deg: Some(-2.0), ..HeaderOptions::default() };
        let got = s.survey(&o).map(|v| (v.header.declination_deg, v.stations.iter().map(|s| s.azi_deg).collect::<Vec<_>>()));
        assert_eq!(got.ok(), Some((-2.0, vec![356.0, 8.0])));
        let magnetic = AppliedSurvey { declination: None, ..s };
        let e =
            magnetic.survey(&HeaderOptions::default()).err().map(|e| matches!(e, Error::Input { parameter: Parameter::Declination, .. }));
        assert_eq!(e, Some(true));
    }
}
