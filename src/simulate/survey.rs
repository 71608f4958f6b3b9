//! Survey shots of a simulated module at random attitudes (tests, and the page's
//! example for the Check view): each shot reads gravity and the Earth field at a
//! seeded random inclination, azimuth and tool face, optionally with magnetic
//! interference (a body-frame field of a given size, as from drill-string
//! magnetization), and keeps its truth.
//!
//! An attitude is the table orientation `(α_I, α_M, α_O) = (tool face, inclination,
//! azimuth)` of [`crate::base::geometry`], so the shots can be written with the table columns
//! and checked against them.

use super::TriadTruth;
use crate::base::error::{Error, Result};
use crate::base::geometry::{dip, toolface, Orientation};
use crate::base::rng::Rng;
use crate::base::samples::Samples;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Settings of a simulated survey.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default)]
pub struct SurveyOptions {
    pub shots: usize,
    pub seed: u64,
    /// Dip of the Earth field at the survey (degrees).
    pub dip_deg: f64,
    /// Gravity and total field at the survey, in the units of each truth's `field`
    /// (default: the truth's own field: the survey is where the module was calibrated).
    pub g: Option<f64>,
    pub h: Option<f64>,
    /// Reading noise σ per component (raw units; default: each truth's noise).
    pub noise_g: Option<f64>,
    pub noise_h: Option<f64>,
    /// Inclinations are drawn uniformly from this range (degrees); azimuth and tool face
    /// uniformly from [0°, 360°).
    pub inclination_range_deg: [f64; 2],
    /// Shots (0-based) that carry magnetic interference.
    pub interference_shots: Vec<usize>,
    /// Its size, in the magnetometer's field units; its direction is random per shot.
    pub interference: f64,
}

impl Default for SurveyOptions {
    fn default() -> Self {
        SurveyOptions {
            shots: 50,
            seed: 1,
            dip_deg: 73.0,
            g: None,
            h: None,
            noise_g: None,
            noise_h: None,
            inclination_range_deg: [5.0, 95.0],
            interference_shots: Vec::new(),
            interference: 0.0,
        }
    }
}

/// One shot and its truth.
#[derive(Debug, Clone, Serialize)]
pub struct Shot {
    pub inclination_deg: f64,
    pub azimuth_deg: f64,
    /// Gravity tool face (the table's α_I).
    pub toolface_deg: f64,
    /// Magnetic tool face of the Earth field alone, in [0°, 360°).
    pub toolface_magnetic_deg: f64,
    /// The interference field added in the body frame (magnetometer field units).
    pub interference: Option<[f64; 3]>,
    /// Total field and dip the magnetometer saw, interference included.
    pub b_total: f64,
    pub dip_deg: f64,
    /// The raw readings.
    pub g_raw: [f64; 3],
    pub h_raw: [f64; 3],
}

/// The shots of a simulated survey.
#[derive(Debug, Clone, Serialize)]
pub struct Survey {
    pub seed: u64,
    pub dip_deg: f64,
    pub g: f64,
    pub h: f64,
    pub shots: Vec<Shot>,
}

fn check(o: &SurveyOptions) -> Result<()> {
    crate::base::validate::dip(o.dip_deg)?;
    if !(1..=1_000_000).contains(&o.shots) {
        return Err(Error::input("shots", format!("must be between 1 and 1000000, got {}", o.shots)));
    }
    for (v, what) in [(o.g, "g"), (o.h, "h")] {
        if let Some(v) = v {
            crate::base::validate::field_modulus(v, what)?;
        }
    }
    for (v, what) in [(o.noise_g, "noise-g"), (o.noise_h, "noise-h"), (Some(o.interference), "interference")] {
        if v.is_some_and(|v| !(v.is_finite() && v >= 0.0)) {
            return Err(Error::input(what, format!("must be a finite number ≥ 0, got {v:?}")));
        }
    }
    let [lo, hi] = o.inclination_range_deg;
    if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi && hi <= 180.0) {
        return Err(Error::input("inclination range", format!("must be 0 ≤ low ≤ high ≤ 180°, got {lo}, {hi}")));
    }
    if let Some(&k) = o.interference_shots.iter().find(|&&k| k >= o.shots) {
        return Err(Error::input("interference shots", format!("shot {k} is beyond the {} shots (0-based)", o.shots)));
    }
    Ok(())
}

/// Shots of the module `acc`, `mag` (see the module docs).
pub fn survey(acc: &TriadTruth, mag: &TriadTruth, o: &SurveyOptions) -> Result<Survey> {
    check(o)?;
    let mut rng = Rng::new(o.seed);
    let (g, h) = (o.g.unwrap_or(acc.field), o.h.unwrap_or(mag.field));
    let with_noise = |t: &TriadTruth, n: Option<f64>| TriadTruth { noise: n.unwrap_or(t.noise), ..t.clone() };
    let (acc, mag) = (with_noise(acc, o.noise_g), with_noise(mag, o.noise_h));
    let [lo, hi] = o.inclination_range_deg;
    let mut shots = Vec::with_capacity(o.shots);
    for k in 0..o.shots {
        let inc = lo + (hi - lo) * rng.uniform();
        let az = 360.0 * rng.uniform();
        let tf = 360.0 * rng.uniform();
        let at = Orientation::new(tf, inc, az);
        let gb = at.gravity() * g;
        let earth = at.field(o.dip_deg) * h;
        let interference = o.interference_shots.contains(&k).then(|| {
            let d = Vector3::new(rng.normal(), rng.normal(), rng.normal());
            d / d.norm().max(f64::MIN_POSITIVE) * o.interference
        });
        let hb = earth + interference.unwrap_or_else(Vector3::zeros);
        shots.push(Shot {
            inclination_deg: inc,
            azimuth_deg: az,
            toolface_deg: tf,
            toolface_magnetic_deg: toolface(&earth).to_degrees().rem_euclid(360.0),
            interference: interference.map(Into::into),
            b_total: hb.norm(),
            dip_deg: dip(&gb, &hb).to_degrees(),
            g_raw: acc.read(&(gb / acc.field), &mut rng),
            h_raw: mag.read(&(hb / mag.field), &mut rng),
        });
    }
    Ok(Survey { seed: o.seed, dip_deg: o.dip_deg, g, h, shots })
}

impl Survey {
    /// As parsed samples; `with_angles` adds the attitudes as table angles.
    pub fn samples(&self, with_angles: bool) -> Samples {
        Samples {
            lines: (1..=self.shots.len()).map(|l| l as u32).collect(),
            g: Some(self.shots.iter().map(|s| s.g_raw).collect()),
            h: Some(self.shots.iter().map(|s| s.h_raw).collect()),
            angles: with_angles.then(|| self.shots.iter().map(|s| [s.toolface_deg, s.inclination_deg, s.azimuth_deg]).collect()),
            ..Default::default()
        }
    }
    /// The shots as CSV (`ai,am,ao` = tool face, inclination, azimuth when `with_angles`).
    pub fn csv(&self, with_angles: bool) -> String {
        use std::fmt::Write;
        let mut s = format!("# drillcal survey simulation: seed {}, dip {}, g {}, h {}\n", self.seed, self.dip_deg, self.g, self.h);
        s.push_str(if with_angles { "ai,am,ao,gx,gy,gz,hx,hy,hz\n" } else { "gx,gy,gz,hx,hy,hz\n" });
        for sh in &self.shots {
            if with_angles {
                let _ = write!(s, "{:.6},{:.6},{:.6},", sh.toolface_deg, sh.inclination_deg, sh.azimuth_deg);
            }
            let (g, h) = (sh.g_raw, sh.h_raw);
            let _ = writeln!(s, "{:.9},{:.9},{:.9},{:.9},{:.9},{:.9}", g[0], g[1], g[2], h[0], h[1], h[2]);
        }
        s
    }
}
