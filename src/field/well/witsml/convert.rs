//! Between a [`Trajectory`] and drillcal's own types: a survey for the propagation, the
//! shots `apply` reads, and the trajectories of `apply` and `uncertainty`.

use super::{refuse, Corrections, MagneticReference, North, RawData, Trajectory, TrajectoryStation, Valid};
use crate::base::params::Sensor;
use crate::base::samples::Samples;
use crate::base::units;
use crate::field::apply::{ApplyOptions, ApplyReport, Source};
use crate::field::calfile::{Calibration, TriadFile};
use crate::field::correct::Method;
use crate::field::well::survey::{self, Header, HeaderOptions, Station, Survey};
use crate::field::well::Uncertainty;
use crate::Result;

/// The survey of a trajectory: md in the file's unit, azimuths true north (a magnetic
/// azimuth plus the declination), its reference as the header; `o` fills or overrides
/// the header as for a survey CSV, `place` from the World Magnetic Model.
pub fn to_survey(t: &Trajectory, o: &HeaderOptions) -> Result<Survey> {
    let r = &t.reference;
    let [field, dip, dec, latitude] = o.with_place([
        o.total_field_nt.or(r.total_field_nt),
        o.dip_deg.or(r.dip_deg),
        o.declination_deg.or(t.declination_deg),
        o.latitude_deg,
    ])?;
    let missing: Vec<&str> = [("magTotalFieldReference", field), ("magDipAngleReference", dip), ("magDeclUsed", dec)]
        .iter()
        .filter(|(_, v)| v.is_none())
        .map(|(n, _)| *n)
        .collect();
    if !missing.is_empty() {
        return Err(refuse(
            "trajectory",
            format!("no {}: give total field, dip and declination, or the place and date for the World Magnetic Model", missing.join(", ")),
        ));
    }
    let declination_deg = dec.unwrap_or_default();
    // `unknown` is taken as true north, as a survey CSV's azimuths are
    let shift = match t.north {
        North::Magnetic => declination_deg,
        North::True | North::Unknown => 0.0,
        North::Grid => {
            return Err(refuse("trajectory, aziRef", "grid north: grid convergence is not modelled; give true or magnetic azimuths"))
        }
    };
    let unit = o.depth_unit.unwrap_or(t.depth_unit);
    let stations =
        t.stations.iter().map(|s| Station::new(s.md_m / unit.metres(), s.inc_deg, (s.azi_deg + shift).rem_euclid(360.0))).collect();
    let header = Header {
        latitude_deg: latitude,
        g_ms2: o.g_ms2.or(r.g_ms2).unwrap_or(survey::G_STANDARD),
        total_field_nt: field.unwrap_or_default(),
        dip_deg: dip.unwrap_or_default(),
        declination_deg,
        depth_unit: unit,
    };
    Survey::new(header, stations)
}

/// A survey from text: a WITSML trajectory (recognized by content, [`super::is_witsml`])
/// or a survey CSV ([`survey::parse`]).
pub fn parse_survey(text: &str, o: &HeaderOptions) -> Result<Survey> {
    if super::is_witsml(text) {
        to_survey(&super::read(text)?, o)
    } else {
        survey::parse(text, o)
    }
}

/// A calibration applied to text: a WITSML trajectory's `rawData` ([`samples_for`], the
/// units as `o` gives them) or a CSV ([`crate::field::apply::apply_csv`]).
pub fn apply_text(cal: &Calibration, text: &str, o: &ApplyOptions) -> Result<ApplyReport> {
    if super::is_witsml(text) {
        let t = super::read(text)?;
        let s = samples_for(&t, cal, o.g_units.as_deref(), o.h_units.as_deref())?;
        crate::field::apply::apply_witsml(cal, &s, o, t.declination_deg)
    } else {
        crate::field::apply::apply_csv(cal, text, o)
    }
}

/// The declination a report knows: the one its true azimuths use (typed, the file's header
/// or the World Magnetic Model), else the World Magnetic Model's where it gave the reference.
pub fn report_declination(r: &ApplyReport) -> Option<f64> {
    r.declination.as_ref().map(|d| d.deg).or_else(|| r.qc.reference.wmm.as_ref().map(|w| w.field.declination_deg))
}

/// The shots of a trajectory for `apply`: each station's `rawData` (gravity × `g_scale`,
/// field × `h_scale`: the calibration's units per m/s² and per nT) and md (metres); the
/// station's number stands for its line.
pub fn to_samples(t: &Trajectory, g_scale: f64, h_scale: f64) -> Result<Samples> {
    let triad = |f: fn(&RawData) -> Option<[f64; 3]>, scale: f64| -> Option<Vec<[f64; 3]>> {
        t.stations.iter().map(|s| f(&s.raw).map(|v| v.map(|x| x * scale))).collect()
    };
    let g = triad(|r| r.g_ms2, g_scale);
    let h = triad(|r| r.h_nt, h_scale);
    if g.is_none() && h.is_none() {
        return Err(refuse("trajectoryStation", "apply needs rawData (gravAxialRaw … magTran2Raw) at every station"));
    }
    Ok(Samples {
        lines: (1..=t.stations.len() as u32).collect(),
        g,
        h,
        md: Some(t.stations.iter().map(|s| s.md_m).collect()),
        ..Samples::default()
    })
}

/// The shots of a trajectory in the units of `cal`'s triads: `g_units`, `h_units` as
/// apply's options say (given, else the calibration's meta, else inferred from its field).
pub fn samples_for(t: &Trajectory, cal: &Calibration, g_units: Option<&str>, h_units: Option<&str>) -> Result<Samples> {
    let scale = |tf: Option<&TriadFile>, given: Option<&str>| -> Result<f64> {
        let Some(tf) = tf else { return Ok(1.0) };
        let key = format!("{}_units", tf.sensor.letter());
        let u = units::resolve(tf.sensor, tf.field, given, cal.meta.get(&key).map(String::as_str), None)?;
        u.si.map(|si| 1.0 / si).ok_or_else(|| {
            let flag = if tf.sensor == Sensor::Accelerometer { "g" } else { "h" };
            refuse(
                "rawData",
                format!("the calibration's {} unit is unknown: give it (--{flag}-units) to read readings in SI units", tf.sensor),
            )
        })
    };
    to_samples(t, scale(cal.accelerometer.as_ref(), g_units)?, scale(cal.magnetometer.as_ref(), h_units)?)
}

/// The trajectory of an applied survey: per row md, inclination and azimuth (the
/// corrected azimuth where a correction ran), true north with `declination_deg`, else
/// magnetic; the calibrated readings as `rawData` (where their unit is known), the
/// correction as `corUsed`, the row's totals as `valid` and the reference.
pub fn from_apply(r: &ApplyReport, declination_deg: Option<f64>) -> Result<Trajectory> {
    let g_si = r.units.g.as_ref().and_then(|u| u.si);
    let h_si = (r.units.h_output == "nT").then_some(1.0);
    let mode = r.correction.as_ref().map(|c| c.mode);
    let mut stations = Vec::with_capacity(r.rows.len());
    for row in &r.rows {
        let at = format!("row of line {}", row.line);
        let md_m = row.md_m.ok_or_else(|| refuse(&at, "no md: the file needs an md column for a trajectory"))?;
        let inc_deg = row.inclination_deg.ok_or_else(|| refuse(&at, "no inclination (needs the accelerometer)"))?;
        let c = row.corrected.as_ref().filter(|c| c.azimuth_deg.is_some());
        let azimuth = c.and_then(|c| c.azimuth_deg).or(row.azimuth_deg);
        let azi = azimuth.ok_or_else(|| refuse(&at, "no azimuth (needs both triads)"))?;
        let mut corrections = Corrections { declination_deg, ..Corrections::default() };
        if let (Some(c), Some(s)) = (c, h_si) {
            match mode {
                Some(Method::Axial) => {
                    corrections.axial = true;
                    corrections.axial_nt = c.delta_bz.map(|d| -d * s);
                }
                Some(Method::Msa) => {
                    corrections.msa = true;
                    corrections.msa_nt = c.h.zip(row.h).map(|(a, b)| [0, 1, 2].map(|k| (a[k] - b[k]) * s));
                }
                None => {}
            }
        }
        let scale = |v: Option<[f64; 3]>, si: Option<f64>| v.zip(si).map(|(v, s)| v.map(|x| x * s));
        stations.push(TrajectoryStation {
            md_m,
            inc_deg,
            azi_deg: (azi + declination_deg.unwrap_or(0.0)).rem_euclid(360.0),
            kind: "magnetic MWD".into(),
            nev_m: None,
            raw: RawData { g_ms2: scale(row.g, g_si), h_nt: scale(row.h, h_si) },
            corrections,
            valid: Valid {
                total_field_nt: row.b_total.zip(h_si).map(|(b, s)| b * s),
                dip_deg: row.dip_deg,
                g_ms2: row.g_total.zip(g_si).map(|(g, s)| g * s),
            },
        });
    }
    let q = &r.qc.reference;
    Ok(Trajectory {
        well: r.meta.get("well").cloned().unwrap_or_default(),
        wellbore: String::new(),
        name: "drillcal apply".into(),
        depth_unit: survey::DepthUnit::M,
        north: if declination_deg.is_some() { North::True } else { North::Magnetic },
        declination_deg,
        reference: MagneticReference {
            g_ms2: q.g.zip(g_si).map(|(g, s)| g * s),
            total_field_nt: q.field.zip(h_si).map(|(f, s)| f * s),
            dip_deg: q.dip_deg,
            model: q.wmm.as_ref().filter(|_| q.field_source == Source::Wmm).map(|w| w.field.model.clone()),
        },
        error_model: None,
        stations,
    })
}

/// The trajectory of a propagated survey: its stations with their positions, true north,
/// the header's reference and declination, and the error model's name.
pub fn from_uncertainty(u: &Uncertainty) -> Trajectory {
    let h = &u.header;
    let f = h.depth_unit.metres();
    let stations = u
        .stations
        .iter()
        .map(|s| TrajectoryStation {
            md_m: s.md * f,
            inc_deg: s.inc_deg,
            azi_deg: s.azi_deg,
            kind: "unknown".into(),
            nev_m: Some([s.north * f, s.east * f, s.tvd * f]),
            raw: RawData::default(),
            corrections: Corrections::default(),
            valid: Valid::default(),
        })
        .collect();
    Trajectory {
        well: String::new(),
        wellbore: String::new(),
        name: "drillcal uncertainty".into(),
        depth_unit: h.depth_unit,
        north: North::True,
        declination_deg: Some(h.declination_deg),
        reference: MagneticReference {
            g_ms2: Some(h.g_ms2),
            total_field_nt: Some(h.total_field_nt),
            dip_deg: Some(h.dip_deg),
            model: None,
        },
        error_model: Some(u.model.clone()),
        stations,
    }
}
