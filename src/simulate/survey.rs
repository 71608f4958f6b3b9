//! Survey shots of a simulated module at random attitudes (tests, and the page's
//! example for the Check view): each shot reads gravity and the Earth field at a
//! seeded random inclination, azimuth and tool face, optionally with magnetic
//! interference (a body-frame field of a given size, as from drill-string
//! magnetization), and keeps its truth.
//!
//! An attitude is the table orientation `(α_I, α_M, α_O) = (tool face, inclination,
//! azimuth)` of [`crate::base::geometry`], so the shots can be written with the table columns
//! and checked against them.
//!
//! For the survey corrections (docs/MODEL.md §8) a survey can also follow a well path
//! (measured depth, inclination and azimuth along it, a random tool face per shot), be cut
//! into runs, and carry what the corrections estimate, each drawn per run and kept as
//! truth: an axial interference (a constant body-frame h_z), residual magnetometer
//! errors since the calibration (`measured = (1 + s)·true + b` per corrected axis) and a
//! reference-field error (the field the shots see differs from the reference F, δ by a
//! common draw per run and an independent one per shot).

use super::TriadTruth;
use crate::base::error::{Error, Parameter, Result};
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
    /// A well path instead of random attitudes.
    pub path: Option<WellPath>,
    /// Runs the shots are cut into, consecutively and as evenly as possible (≥ 1).
    pub runs: usize,
    /// Axial interference of every shot (field units, along +z of the body frame).
    pub axial: f64,
    /// 1σ of the residual magnetometer biases (field units) and scale factors drawn per run.
    pub residual_bias: f64,
    pub residual_scale: f64,
    /// 1σ of the reference-field error (field units, degrees): common per run, per shot.
    pub reference_error: Option<ReferenceError>,
}

/// A well path: shot k at measured depth `md_start_m + k·md_step_m`, with inclination and
/// azimuth linear in k from the first value to the second (degrees), and the tool face
/// random per shot unless one is given (a run that never turns the tool).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WellPath {
    pub md_start_m: f64,
    pub md_step_m: f64,
    pub inclination_deg: [f64; 2],
    pub azimuth_deg: [f64; 2],
    #[serde(default)]
    pub toolface_deg: Option<f64>,
}

/// 1σ of the reference-field error: `f`, `dip_deg` common to a run, `f_random`,
/// `dip_random_deg` per shot (field units, degrees).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ReferenceError {
    pub f: f64,
    pub dip_deg: f64,
    pub f_random: f64,
    pub dip_random_deg: f64,
}

/// What was planted in one run: the terms MSA estimates, in its names and signs.
#[derive(Debug, Clone, Serialize)]
pub struct RunTruth {
    pub run: usize,
    /// 0-based shots of the run.
    pub shots: [usize; 2],
    /// Residual sensor biases (field units) and scale factors: `measured = (1 + s)·true + b`.
    pub bias: [f64; 3],
    pub scale: [f64; 3],
    /// The axial interference (field units).
    pub axial: f64,
    /// What MSA's `b_x b_y b_z s_x s_y s_z` should find: b_z carries the axial field,
    /// `b_z + (1 + s_z)·axial`.
    pub terms: [f64; 6],
    /// The run's true field minus the reference (field units, degrees).
    pub delta_f: f64,
    pub delta_dip_deg: f64,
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
            path: None,
            runs: 1,
            axial: 0.0,
            residual_bias: 0.0,
            residual_scale: 0.0,
            reference_error: None,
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
    /// Measured depth (metres), on a well path.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub md_m: Option<f64>,
    /// The run (1-based) and the Earth field the shot saw (field units, degrees), with runs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub run: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub earth_field: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub earth_dip_deg: Option<f64>,
}

/// The shots of a simulated survey.
#[derive(Debug, Clone, Serialize)]
pub struct Survey {
    pub seed: u64,
    pub dip_deg: f64,
    pub g: f64,
    pub h: f64,
    pub shots: Vec<Shot>,
    /// Per run what was planted (empty for a plain survey).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub runs: Vec<RunTruth>,
}

fn check(o: &SurveyOptions) -> Result<()> {
    crate::base::validate::dip(o.dip_deg)?;
    if !(1..=1_000_000).contains(&o.shots) {
        return Err(Error::input(Parameter::Shots, format!("must be between 1 and 1000000, got {}", o.shots)));
    }
    for (v, what) in [(o.g, Parameter::G), (o.h, Parameter::H)] {
        if let Some(v) = v {
            crate::base::validate::field_modulus(v, what)?;
        }
    }
    for (v, what) in [(o.noise_g, Parameter::NoiseG), (o.noise_h, Parameter::NoiseH), (Some(o.interference), Parameter::Interference)] {
        if v.is_some_and(|v| !(v.is_finite() && v >= 0.0)) {
            return Err(Error::input(what, format!("must be a finite number ≥ 0, got {v:?}")));
        }
    }
    let [lo, hi] = o.inclination_range_deg;
    if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi && hi <= 180.0) {
        return Err(Error::input(Parameter::InclinationRange, format!("must be 0 ≤ low ≤ high ≤ 180°, got {lo}, {hi}")));
    }
    if !(1..=o.shots).contains(&o.runs) {
        return Err(Error::input(Parameter::Runs, format!("must be between 1 and the {} shots, got {}", o.shots, o.runs)));
    }
    let e = o.reference_error.unwrap_or_default();
    for (v, what) in [
        (o.axial, Parameter::Axial),
        (o.residual_bias, Parameter::ResidualBias),
        (o.residual_scale, Parameter::ResidualScale),
        (e.f, Parameter::ReferenceErrorF),
        (e.dip_deg, Parameter::ReferenceErrorDip),
        (e.f_random, Parameter::ReferenceErrorFRandom),
        (e.dip_random_deg, Parameter::ReferenceErrorDipRandom),
    ] {
        let axial = what == Parameter::Axial;
        if !v.is_finite() || (!axial && v < 0.0) {
            return Err(Error::input(what, format!("must be a finite number{}, got {v}", if axial { "" } else { " ≥ 0" })));
        }
    }
    if let Some(p) = &o.path {
        let ok = [p.md_start_m, p.md_step_m].iter().all(|v| v.is_finite() && *v >= 0.0)
            && p.inclination_deg.iter().all(|v| v.is_finite() && (0.0..=180.0).contains(v))
            && p.azimuth_deg.iter().all(|v| v.is_finite());
        if !ok {
            return Err(Error::input(Parameter::Path, format!("md ≥ 0, inclination 0–180°, finite azimuth, got {p:?}")));
        }
    }
    if let Some(&k) = o.interference_shots.iter().find(|&&k| k >= o.shots) {
        return Err(Error::input(Parameter::InterferenceShots, format!("shot {k} is beyond the {} shots (0-based)", o.shots)));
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
    let runs = plant(o);
    let along = |k: usize, [a, b]: [f64; 2]| a + (b - a) * k as f64 / (o.shots.max(2) - 1) as f64;
    // the per-shot reference errors from a stream of their own: a plain survey's stream is unchanged
    let mut rng_ref = Rng::new(o.seed ^ 0x05EE_D0FF_1E1D);
    for k in 0..o.shots {
        let (inc, az, tf) = match &o.path {
            Some(p) => {
                let tf = 360.0 * rng.uniform();
                (along(k, p.inclination_deg), along(k, p.azimuth_deg).rem_euclid(360.0), p.toolface_deg.unwrap_or(tf))
            }
            None => (lo + (hi - lo) * rng.uniform(), 360.0 * rng.uniform(), 360.0 * rng.uniform()),
        };
        let at = Orientation::new(tf, inc, az);
        let gb = at.gravity() * g;
        let run = runs.iter().find(|r| (r.shots[0]..=r.shots[1]).contains(&k));
        let e = o.reference_error.unwrap_or_default();
        let (field_k, dip_k) = match run {
            Some(r) => (h + r.delta_f + e.f_random * rng_ref.normal(), o.dip_deg + r.delta_dip_deg + e.dip_random_deg * rng_ref.normal()),
            None => (h, o.dip_deg),
        };
        let earth = at.field(dip_k) * field_k;
        let interference = o.interference_shots.contains(&k).then(|| {
            let d = Vector3::new(rng.normal(), rng.normal(), rng.normal());
            d / d.norm().max(f64::MIN_POSITIVE) * o.interference
        });
        let hb = earth + interference.unwrap_or_else(Vector3::zeros) + Vector3::new(0.0, 0.0, o.axial);
        // what the calibrated magnetometer reads: its residual errors in the corrected frame
        let measured = match run {
            Some(r) => Vector3::from_fn(|i, _| (1.0 + r.scale[i]) * hb[i] + r.bias[i]),
            None => hb,
        };
        shots.push(Shot {
            inclination_deg: inc,
            azimuth_deg: az,
            toolface_deg: tf,
            toolface_magnetic_deg: toolface(&earth).to_degrees().rem_euclid(360.0),
            interference: interference.map(Into::into),
            b_total: hb.norm(),
            dip_deg: dip(&gb, &hb).to_degrees(),
            g_raw: acc.read(&(gb / acc.field), &mut rng),
            h_raw: mag.read(&(measured / mag.field), &mut rng),
            md_m: o.path.map(|p| p.md_start_m + p.md_step_m * k as f64),
            run: run.map(|r| r.run),
            earth_field: run.map(|_| field_k),
            earth_dip_deg: run.map(|_| dip_k),
        });
    }
    Ok(Survey { seed: o.seed, dip_deg: o.dip_deg, g, h, shots, runs })
}

/// The runs of a survey with something planted (none for a plain one), drawn from a
/// stream of their own.
fn plant(o: &SurveyOptions) -> Vec<RunTruth> {
    let planted = o.runs > 1 || o.axial != 0.0 || o.residual_bias > 0.0 || o.residual_scale > 0.0 || o.reference_error.is_some();
    if !planted {
        return Vec::new();
    }
    let mut rng = Rng::new(o.seed.wrapping_mul(0x9E37_79B9) ^ 0xA11A_5EED);
    let e = o.reference_error.unwrap_or_default();
    (0..o.runs)
        .map(|r| {
            let shots = [r * o.shots / o.runs, (r + 1) * o.shots / o.runs - 1];
            let bias: [f64; 3] = std::array::from_fn(|_| o.residual_bias * rng.normal());
            let scale: [f64; 3] = std::array::from_fn(|_| o.residual_scale * rng.normal());
            let (delta_f, delta_dip_deg) = (e.f * rng.normal(), e.dip_deg * rng.normal());
            let mut terms = [bias[0], bias[1], bias[2], scale[0], scale[1], scale[2]];
            terms[2] += (1.0 + scale[2]) * o.axial;
            RunTruth { run: r + 1, shots, bias, scale, axial: o.axial, terms, delta_f, delta_dip_deg }
        })
        .collect()
}

impl Survey {
    /// As parsed samples; `with_angles` adds the attitudes as table angles.
    pub fn samples(&self, with_angles: bool) -> Samples {
        Samples {
            lines: (1..=self.shots.len()).map(|l| l as u32).collect(),
            g: Some(self.shots.iter().map(|s| s.g_raw).collect()),
            h: Some(self.shots.iter().map(|s| s.h_raw).collect()),
            angles: with_angles.then(|| self.shots.iter().map(|s| [s.toolface_deg, s.inclination_deg, s.azimuth_deg]).collect()),
            md: self.shots.iter().map(|s| s.md_m).collect(),
            run: (!self.runs.is_empty()).then(|| self.shots.iter().map(|s| s.run.map_or(0, |r| r as u32 - 1)).collect()),
            run_labels: self.runs.iter().map(|r| r.run.to_string()).collect(),
            ..Default::default()
        }
    }
    /// The shots as CSV (`ai,am,ao` = tool face, inclination, azimuth when `with_angles`;
    /// `md` on a well path and `run` with runs first).
    pub fn csv(&self, with_angles: bool) -> String {
        use std::fmt::Write;
        let mut s = format!("# drillcal survey simulation: seed {}, dip {}, g {}, h {}\n", self.seed, self.dip_deg, self.g, self.h);
        let (md, run) = (self.shots.iter().any(|x| x.md_m.is_some()), !self.runs.is_empty());
        s.push_str(match (md, run) {
            (true, true) => "md,run,",
            (true, false) => "md,",
            (false, true) => "run,",
            _ => "",
        });
        s.push_str(if with_angles { "ai,am,ao,gx,gy,gz,hx,hy,hz\n" } else { "gx,gy,gz,hx,hy,hz\n" });
        for sh in &self.shots {
            if let Some(m) = sh.md_m {
                let _ = write!(s, "{m:.2},");
            }
            if let Some(r) = sh.run.filter(|_| run) {
                let _ = write!(s, "{r},");
            }
            if with_angles {
                let _ = write!(s, "{:.6},{:.6},{:.6},", sh.toolface_deg, sh.inclination_deg, sh.azimuth_deg);
            }
            let (g, h) = (sh.g_raw, sh.h_raw);
            let _ = writeln!(s, "{:.9},{:.9},{:.9},{:.9},{:.9},{:.9}", g[0], g[1], g[2], h[0], h[1], h[2]);
        }
        s
    }
}
