//! The page's built-in examples: simulated runs a user can try every view on.

use super::survey::{survey, SurveyOptions};
use super::{read_module, SimOptions, TriadTruth};
use crate::base::error::Result;
use crate::base::geometry::Orientation;
use crate::base::rng::Rng;
use crate::calibrate::{calibrate, Options, Report};
use nalgebra::Matrix3;
use serde::Serialize;

/// A module calibrated on the table, a survey of it later, and its calibration of a year
/// before: for the Check view (apply, QC, compare, certificate).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct CheckExample {
    /// Today's calibration (magnetometer in nT, accelerometer in g).
    pub calibration: Report,
    /// The same module a year before: the magnetometer's x bias has drifted since.
    pub previous: Report,
    /// Survey shots at random attitudes, three of them near a magnetized tool.
    pub survey_csv: String,
    /// The 0-based shots with interference.
    pub interference_shots: Vec<usize>,
}

/// Field at the lab (nT) and the survey's interference (nT).
const H_NT: f64 = 50_000.0;
const INTERFERENCE_NT: f64 = 1_500.0;

fn calibrated(o: &SimOptions, acc: &TriadTruth, mag: &TriadTruth, stations: &[Orientation], rng: &mut Rng, date: &str) -> Result<Report> {
    let s = read_module(o, acc.clone(), mag.clone(), stations, rng).samples();
    let meta = [
        ("module", "SIM-0001"),
        ("operator", "example"),
        ("place", "simulated lab"),
        ("date", date),
        ("profile", "dual"),
        ("h_units", "nT"),
        ("g_units", "g"),
    ];
    let opts = Options {
        dip_deg: Some(o.dip_deg),
        h: H_NT,
        meta: meta.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect(),
        ..Default::default()
    };
    calibrate(&s, &opts)
}

/// The example of [`CheckExample`], from `seed`.
pub fn check_example(seed: u64) -> Result<CheckExample> {
    let o = SimOptions { dip_deg: 73.0, profile: "dual".into(), seed, h: H_NT, noise_h: 30.0, noise_g: 1e-3, ..Default::default() };
    let p = crate::profile::Profile::new(o.dip_deg, &Default::default())?;
    let stations: Vec<Orientation> = p.profiles.dual.iter().map(|s| s.orientation()).collect();
    let mut rng = Rng::new(seed);
    let acc = TriadTruth::random(&mut rng, &o.errors, o.noise_g, o.g);
    let mag = TriadTruth::random(&mut rng, &o.errors, o.noise_h, o.h);
    let calibration = calibrated(&o, &acc, &mag, &stations, &mut rng, "2026-12-01")?;
    // a year before, the magnetometer's x bias was 600 nT lower
    let mut bias = mag.bias;
    bias[0] -= 600.0;
    let forward = Matrix3::from_fn(|i, j| mag.forward[i][j]);
    let before = TriadTruth::new(forward, bias, mag.noise, mag.field);
    let previous = calibrated(&o, &acc, &before, &stations, &mut rng, "2025-12-01")?;
    let interference_shots = vec![7, 19, 33];
    let so = SurveyOptions {
        shots: 40,
        seed: seed + 1,
        dip_deg: o.dip_deg,
        interference_shots: interference_shots.clone(),
        interference: INTERFERENCE_NT,
        ..Default::default()
    };
    let survey_csv = survey(&acc, &mag, &so)?.csv(false);
    Ok(CheckExample { calibration, previous, survey_csv, interference_shots })
}
