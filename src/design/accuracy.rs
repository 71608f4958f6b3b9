//! What the common profile costs in accuracy (docs/MODEL.md §4.5): predicted standard deviations
//! of every parameter and of the survey angles, from the information of the same
//! residuals the calibrator minimizes, and a Monte Carlo check through the calibrator.
//!
//! Prediction: the calibrator runs on noise-free readings of a nominal module
//! (M = I, b = 0, R = I, F = 1) over the profile; its linearized covariance for unit
//! reading noise ([`crate::calibrate::uncertainty`]) times σ² is the prediction. Survey
//! angles (inclination, azimuth, gravity tool face) at [`ATTITUDES`] are propagated
//! through the dual-sensor calibration by central differences.
//!
//! Fairness, both ways: **equal dwell** (each orientation read for the same time, so the
//! common profile has fewer readings) and **equal total time** (the common profile
//! dwells N_dual/N_common times longer per orientation, so its noise is
//! σ·√(N_common/N_dual)); dwell time only, moves not counted.

use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::{azimuth, inclination, toolface, wrap_deg, Orientation};
use crate::base::model::{TriadCal, PARAM_NAMES};
use crate::base::params::Step;
use crate::base::rng::Rng;
use crate::base::samples::Samples;
use crate::calibrate::{calibrate, Options, TriadReport};
use crate::profile::{Profile, Station, Timing};
use crate::simulate::{read_module, ErrorSizes, SimOptions, TriadTruth};
use nalgebra::{SMatrix, Vector3};
use serde::Serialize;

/// A survey attitude: inclination, azimuth (from magnetic north), gravity tool face.
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Attitude {
    pub inclination_deg: f64,
    pub azimuth_deg: f64,
    pub toolface_deg: f64,
}

const fn att(inclination_deg: f64, azimuth_deg: f64, toolface_deg: f64) -> Attitude {
    Attitude { inclination_deg, azimuth_deg, toolface_deg }
}

/// Representative attitudes: near vertical, build-up, tangent, and horizontal sections
/// heading north, east and west (east/west is where azimuth is most sensitive).
pub const ATTITUDES: [Attitude; 7] = [
    att(5.0, 45.0, 30.0),
    att(30.0, 0.0, 90.0),
    att(60.0, 135.0, 200.0),
    att(85.0, 80.0, 300.0),
    att(90.0, 0.0, 60.0),
    att(90.0, 90.0, 0.0),
    att(90.0, 270.0, 135.0),
];

impl Attitude {
    fn orientation(&self) -> Orientation {
        Orientation::new(self.toolface_deg, self.inclination_deg, self.azimuth_deg)
    }
}

/// Survey angles (degrees) from corrected g and h: inclination, azimuth, tool face.
fn survey(g: &Vector3<f64>, h: &Vector3<f64>) -> [f64; 3] {
    [inclination(g).to_degrees(), azimuth(g, h).map_or(f64::NAN, f64::to_degrees), toolface(g).to_degrees()]
}

/// Survey-angle errors (degrees) at an attitude of calibrations `cg`, `ch` of a module
/// whose true readings there are `rg`, `rh`.
fn survey_error(a: &Attitude, cg: &TriadCal, ch: &TriadCal, rg: &Vector3<f64>, rh: &Vector3<f64>) -> [f64; 3] {
    let s = survey(&cg.apply(rg), &ch.apply(rh));
    let want = [a.inclination_deg, a.azimuth_deg, a.toolface_deg];
    std::array::from_fn(|k| if k == 0 { s[0] - want[0] } else { wrap_deg(s[k] - want[k], 360.0) })
}

/// Predicted standard deviations of one profile.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Prediction {
    pub orientations: usize,
    pub noise_g: f64,
    pub noise_h: f64,
    /// Per parameter (PARAM_NAMES order; angles in degrees): accelerometer, magnetometer.
    pub std_g: Vec<f64>,
    pub std_h: Vec<f64>,
    /// Per attitude: inclination, azimuth, tool face standard deviation (degrees).
    pub survey_std_deg: Vec<[f64; 3]>,
    /// RMS over the attitudes of each survey angle's standard deviation.
    pub survey_rms_deg: [f64; 3],
    #[serde(skip)]
    pub cov_g: SMatrix<f64, 12, 12>,
    #[serde(skip)]
    pub cov_h: SMatrix<f64, 12, 12>,
}

fn nominal_samples(stations: &[Orientation], dip: f64) -> Samples {
    Samples {
        lines: (1..=stations.len()).map(|l| l as u32).collect(),
        g: Some(stations.iter().map(|o| o.gravity().into()).collect()),
        h: Some(stations.iter().map(|o| o.field(dip).into()).collect()),
        angles: Some(stations.iter().map(|o| [o.alpha_i_deg, o.alpha_m_deg, o.alpha_o_deg]).collect()),
        ..Default::default()
    }
}

fn unit_cov(t: &Option<TriadReport>) -> Result<SMatrix<f64, 12, 12>> {
    let c = t
        .as_ref()
        .and_then(|t| t.unit_covariance.as_ref())
        .ok_or_else(|| Error::input(Parameter::Profile, "the calibration did not estimate this triad"))?;
    Ok(SMatrix::<f64, 12, 12>::from_fn(|i, j| c[(i, j)]))
}

/// Predicts the accuracy of calibrating over `stations` at `dip` with reading noise
/// σ_g, σ_h (field units, unit field). An unobservable profile is an error naming why.
pub fn predict(stations: &[Orientation], dip: f64, noise_g: f64, noise_h: f64) -> Result<Prediction> {
    crate::base::validate::noise(noise_g, Parameter::NoiseG)?;
    crate::base::validate::noise(noise_h, Parameter::NoiseH)?;
    let o = Options { dip_deg: Some(dip), outliers: crate::calibrate::outliers::OutlierMode::Off, ..Default::default() };
    let r = calibrate(&nominal_samples(stations, dip), &o)?;
    let not_run: Vec<String> = [Step::Za, Step::Xa].into_iter().filter(|s| !r.steps_run.contains(s)).map(|s| s.to_string()).collect();
    if !not_run.is_empty() {
        return Err(Error::input(Parameter::Profile, format!("the profile does not allow step(s) {}", not_run.join(", "))));
    }
    let cov_g = unit_cov(&r.accelerometer)? * (noise_g * noise_g);
    let cov_h = unit_cov(&r.magnetometer)? * (noise_h * noise_h);
    let std = |c: &SMatrix<f64, 12, 12>| {
        (0..12).map(|k| c[(k, k)].sqrt() * if k >= 9 { 180.0 / std::f64::consts::PI } else { 1.0 }).collect::<Vec<_>>()
    };
    let nominal = TriadCal::default();
    let mut survey_std_deg = Vec::new();
    for a in &ATTITUDES {
        let o = a.orientation();
        let (rg, rh) = (o.gravity(), o.field(dip));
        // Jacobian of the three survey angles in the 24 parameters, central differences
        let mut var = [0.0; 3];
        for (sensor, cov) in [(0, &cov_g), (1, &cov_h)] {
            let mut j = SMatrix::<f64, 3, 12>::zeros();
            for k in 0..12 {
                let step = 1e-6;
                let mut p = nominal.params();
                p[k] += step;
                let plus = TriadCal::from_params(&p);
                p[k] -= 2.0 * step;
                let minus = TriadCal::from_params(&p);
                let (ep, em) = if sensor == 0 {
                    (survey_error(a, &plus, &nominal, &rg, &rh), survey_error(a, &minus, &nominal, &rg, &rh))
                } else {
                    (survey_error(a, &nominal, &plus, &rg, &rh), survey_error(a, &nominal, &minus, &rg, &rh))
                };
                for i in 0..3 {
                    j[(i, k)] = (ep[i] - em[i]) / (2.0 * step);
                }
            }
            let v = j * cov * j.transpose();
            for i in 0..3 {
                var[i] += v[(i, i)];
            }
        }
        survey_std_deg.push(var.map(f64::sqrt));
    }
    let survey_rms_deg =
        std::array::from_fn(|i| (survey_std_deg.iter().map(|s| s[i] * s[i]).sum::<f64>() / survey_std_deg.len() as f64).sqrt());
    Ok(Prediction {
        orientations: stations.len(),
        noise_g,
        noise_h,
        std_g: std(&cov_g),
        std_h: std(&cov_h),
        survey_std_deg,
        survey_rms_deg,
        cov_g,
        cov_h,
    })
}

fn orientations(list: &[Station]) -> Vec<Orientation> {
    list.iter().map(Station::orientation).collect()
}

/// Settings of `drillcal accuracy`.
#[derive(Debug, Clone, Copy, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(default)]
pub struct AccuracyOptions {
    pub noise_g: f64,
    pub noise_h: f64,
}

impl Default for AccuracyOptions {
    fn default() -> Self {
        AccuracyOptions { noise_g: 1e-3, noise_h: 1e-3 }
    }
}

/// Dual versus common at one dip, both ways of being fair.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct DualVersusCommon {
    pub dip_deg: f64,
    pub pairing: crate::profile::Pairing,
    pub parameters: Vec<&'static str>,
    pub attitudes: Vec<Attitude>,
    pub dual: Prediction,
    /// Common profile, same dwell per orientation (same σ).
    pub common_equal_dwell: Prediction,
    /// Common profile, same total dwell time (σ·√(N_common/N_dual)).
    pub common_equal_time: Prediction,
    /// common/dual standard-deviation ratios, per parameter (accelerometer, magnetometer)
    /// and per survey angle (RMS over the attitudes), equal dwell.
    pub ratio_equal_dwell: Ratios,
    pub ratio_equal_time: Ratios,
    /// N_dual / N_common: how many times longer the common profile dwells per orientation
    /// at equal total time.
    pub dwell_factor: f64,
}

/// Ratios common/dual.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Ratios {
    pub g: Vec<f64>,
    pub h: Vec<f64>,
    /// Inclination, azimuth, tool face.
    pub survey: [f64; 3],
}

fn ratios(c: &Prediction, d: &Prediction) -> Ratios {
    Ratios {
        g: c.std_g.iter().zip(&d.std_g).map(|(a, b)| a / b).collect(),
        h: c.std_h.iter().zip(&d.std_h).map(|(a, b)| a / b).collect(),
        survey: std::array::from_fn(|i| c.survey_rms_deg[i] / d.survey_rms_deg[i]),
    }
}

/// The prediction for the dual and the common profile at `dip`.
pub fn compare(dip: f64, o: &AccuracyOptions) -> Result<DualVersusCommon> {
    let p = Profile::new(dip, &Timing::default())?;
    let (dual_st, common_st) = (orientations(&p.profiles.dual), orientations(&p.profiles.common));
    let dual = predict(&dual_st, dip, o.noise_g, o.noise_h)?;
    let common_equal_dwell = predict(&common_st, dip, o.noise_g, o.noise_h)?;
    let f = (common_st.len() as f64 / dual_st.len() as f64).sqrt();
    let common_equal_time = predict(&common_st, dip, o.noise_g * f, o.noise_h * f)?;
    Ok(DualVersusCommon {
        dip_deg: dip,
        pairing: p.pairing,
        parameters: PARAM_NAMES.to_vec(),
        attitudes: ATTITUDES.to_vec(),
        ratio_equal_dwell: ratios(&common_equal_dwell, &dual),
        ratio_equal_time: ratios(&common_equal_time, &dual),
        dwell_factor: dual_st.len() as f64 / common_st.len() as f64,
        dual,
        common_equal_dwell,
        common_equal_time,
    })
}

/// Common/dual worst-parameter std ratio versus dip (equal total time), per sensor,
/// and the survey azimuth ratio.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct RatioSweep {
    pub dip_deg: Vec<f64>,
    pub g_worst_ratio: Vec<f64>,
    pub h_worst_ratio: Vec<f64>,
    pub azimuth_ratio: Vec<f64>,
    pub inclination_ratio: Vec<f64>,
}

/// [`RatioSweep`] at `n` dips evenly spaced over [−90°, 90°].
pub fn ratio_sweep(n: usize, o: &AccuracyOptions) -> Result<RatioSweep> {
    if !(2..=1000).contains(&n) {
        return Err(Error::input(Parameter::Points, format!("must be between 2 and 1000, got {n}")));
    }
    let mut s =
        RatioSweep { dip_deg: vec![], g_worst_ratio: vec![], h_worst_ratio: vec![], azimuth_ratio: vec![], inclination_ratio: vec![] };
    let worst = |v: &[f64]| v[..9].iter().cloned().fold(0.0, f64::max);
    for i in 0..n {
        let dip = -90.0 + 180.0 * i as f64 / (n - 1) as f64;
        let c = compare(dip, o)?;
        s.dip_deg.push(dip);
        s.g_worst_ratio.push(worst(&c.common_equal_time.std_g) / worst(&c.dual.std_g));
        s.h_worst_ratio.push(worst(&c.common_equal_time.std_h) / worst(&c.dual.std_h));
        s.azimuth_ratio.push(c.ratio_equal_time.survey[1]);
        s.inclination_ratio.push(c.ratio_equal_time.survey[0]);
    }
    Ok(s)
}

/// Sums of squared errors of a batch of Monte Carlo runs (mergeable, for progress).
#[derive(Debug, Clone, Serialize, serde::Deserialize, Default)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct McSums {
    pub runs: usize,
    /// `[profile][sensor][parameter]` (for [`monte_carlo`] profile 0 is the dual, 1 the
    /// common; angles in degrees).
    pub param_sq: Vec<[[f64; 12]; 2]>,
    /// `[profile][attitude][inclination, azimuth, tool face]` (degrees²).
    pub survey_sq: Vec<[[f64; 3]; 7]>,
}

impl McSums {
    pub fn merge(&mut self, o: &McSums) {
        if self.param_sq.is_empty() {
            *self = o.clone();
            return;
        }
        self.runs += o.runs;
        for p in 0..self.param_sq.len().min(o.param_sq.len()) {
            for s in 0..2 {
                for k in 0..12 {
                    self.param_sq[p][s][k] += o.param_sq[p][s][k];
                }
            }
            for a in 0..7 {
                for i in 0..3 {
                    self.survey_sq[p][a][i] += o.survey_sq[p][a][i];
                }
            }
        }
    }
}

/// Monte Carlo runs `first .. first + count` at `dip`: each a random module (seeded by
/// its index), read with noise over the dual and the common profile (equal dwell) and
/// calibrated by [`calibrate`]; squared errors of every parameter and survey angle.
pub fn monte_carlo(dip: f64, o: &AccuracyOptions, first: u64, count: usize) -> Result<McSums> {
    let p = Profile::new(dip, &Timing::default())?;
    monte_carlo_over(&[orientations(&p.profiles.dual), orientations(&p.profiles.common)], dip, o, first, count)
}

/// [`monte_carlo`] over any orientation lists (the same modules read over each list).
pub fn monte_carlo_over(lists: &[Vec<Orientation>], dip: f64, o: &AccuracyOptions, first: u64, count: usize) -> Result<McSums> {
    crate::base::validate::noise(o.noise_g, Parameter::NoiseG)?;
    crate::base::validate::noise(o.noise_h, Parameter::NoiseH)?;
    crate::base::validate::dip(dip)?;
    if count > 1_000_000 {
        return Err(Error::input(Parameter::Runs, format!("at most 1000000, got {count}")));
    }
    let sim = SimOptions { dip_deg: dip, noise_g: o.noise_g, noise_h: o.noise_h, ..Default::default() };
    // the estimator the prediction describes: every reading kept
    let copts = Options { dip_deg: Some(dip), outliers: crate::calibrate::outliers::OutlierMode::Off, ..Default::default() };
    let mut sums = McSums { runs: count, param_sq: vec![[[0.0; 12]; 2]; lists.len()], survey_sq: vec![[[0.0; 3]; 7]; lists.len()] };
    for run in first..first + count as u64 {
        let mut rng = Rng::new(0x5eed_0000 + run);
        let acc = TriadTruth::random(&mut rng, &ErrorSizes::default(), o.noise_g, 1.0);
        let mag = TriadTruth::random(&mut rng, &ErrorSizes::default(), o.noise_h, 1.0);
        for (pi, list) in lists.iter().enumerate() {
            let s = read_module(&sim, acc.clone(), mag.clone(), list, &mut rng);
            let r = calibrate(&s.samples(), &copts)?;
            let (Some(g), Some(h)) = (&r.accelerometer, &r.magnetometer) else {
                return Err(Error::input(Parameter::AccuracyMonteCarlo, "a triad was not calibrated"));
            };
            for (si, (t, truth)) in [(g, &acc), (h, &mag)].into_iter().enumerate() {
                let (e, w) = (t.cal.params(), truth.cal.params());
                for k in 0..12 {
                    let d = if k < 9 { e[k] - w[k] } else { wrap_deg((e[k] - w[k]).to_degrees(), 360.0) };
                    sums.param_sq[pi][si][k] += d * d;
                }
            }
            for (ai, a) in ATTITUDES.iter().enumerate() {
                let at = a.orientation();
                let rg = Vector3::from(acc.read_exact(&at.gravity()));
                let rh = Vector3::from(mag.read_exact(&at.field(dip)));
                let err = survey_error(a, &g.cal, &h.cal, &rg, &rh);
                for (s, e) in sums.survey_sq[pi][ai].iter_mut().zip(err) {
                    *s += e * e;
                }
            }
        }
    }
    Ok(sums)
}

/// Observed RMS errors next to the prediction.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct MonteCarlo {
    pub runs: usize,
    /// `[profile: dual, common][sensor: g, h][parameter]`: observed RMS / predicted std.
    pub observed_rms: [[Vec<f64>; 2]; 2],
    pub predicted_std: [[Vec<f64>; 2]; 2],
    /// `[profile][attitude][inclination, azimuth, tool face]` observed RMS (degrees).
    pub survey_observed_rms_deg: [Vec<[f64; 3]>; 2],
    pub survey_predicted_std_deg: [Vec<[f64; 3]>; 2],
    /// Largest |observed/predicted − 1| over all parameters of both profiles.
    pub worst_relative_deviation: f64,
    /// `[profile][sensor][parameter]` observed RMS / predicted std, and whether it is
    /// further than [`RATIO_TOLERANCE`] from 1.
    pub ratio: [[Vec<f64>; 2]; 2],
    pub ratio_off: [[Vec<bool>; 2]; 2],
    /// `[profile][attitude][inclination, azimuth, tool face]`: the same for the survey angles.
    pub survey_ratio: [Vec<[f64; 3]>; 2],
    pub survey_ratio_off: [Vec<[bool; 3]>; 2],
    /// The tolerance itself (0.1: 10 %).
    pub ratio_tolerance: f64,
    /// The sampling scatter of one ratio, ≈ 1/√(2N) for N runs (the RMS of N normal errors).
    pub ratio_scatter: f64,
}

/// How far a Monte Carlo ratio observed / predicted may be from 1 before it is marked.
pub const RATIO_TOLERANCE: f64 = 0.1;

/// Turns sums into RMS next to the comparison's equal-dwell predictions.
pub fn summarize(sums: &McSums, c: &DualVersusCommon) -> MonteCarlo {
    summarize_over(sums, [&c.dual, &c.common_equal_dwell])
}

/// Observed RMS of two lists' sums next to their predictions.
pub fn summarize_over(sums: &McSums, preds: [&Prediction; 2]) -> MonteCarlo {
    let n = sums.runs.max(1) as f64;
    let zero = [[0.0; 12]; 2];
    let psq = |p: usize| sums.param_sq.get(p).unwrap_or(&zero);
    let zs = [[0.0; 3]; 7];
    let ssq = |p: usize| sums.survey_sq.get(p).unwrap_or(&zs);
    let observed_rms: [[Vec<f64>; 2]; 2] =
        std::array::from_fn(|p| std::array::from_fn(|s| psq(p)[s].iter().map(|x| (x / n).sqrt()).collect()));
    let predicted_std: [[Vec<f64>; 2]; 2] = std::array::from_fn(|p| [preds[p].std_g.clone(), preds[p].std_h.clone()]);
    let mut worst: f64 = 0.0;
    for p in 0..2 {
        for s in 0..2 {
            for k in 0..12 {
                let (o, w): (f64, f64) = (observed_rms[p][s][k], predicted_std[p][s][k]);
                worst = worst.max((o / w - 1.0).abs());
            }
        }
    }
    let survey_observed_rms_deg: [Vec<[f64; 3]>; 2] = std::array::from_fn(|p| ssq(p).iter().map(|a| a.map(|x| (x / n).sqrt())).collect());
    let survey_predicted_std_deg: [Vec<[f64; 3]>; 2] = std::array::from_fn(|p| preds[p].survey_std_deg.clone());
    let ratio: [[Vec<f64>; 2]; 2] =
        std::array::from_fn(|p| std::array::from_fn(|s| observed_rms[p][s].iter().zip(&predicted_std[p][s]).map(|(o, w)| o / w).collect()));
    let off = |q: f64| (q - 1.0).abs() > RATIO_TOLERANCE;
    let survey_ratio: [Vec<[f64; 3]>; 2] = std::array::from_fn(|p| {
        survey_observed_rms_deg[p].iter().zip(&survey_predicted_std_deg[p]).map(|(o, w)| std::array::from_fn(|j| o[j] / w[j])).collect()
    });
    MonteCarlo {
        runs: sums.runs,
        ratio_off: std::array::from_fn(|p| std::array::from_fn(|s| ratio[p][s].iter().map(|&q| off(q)).collect())),
        survey_ratio_off: std::array::from_fn(|p| survey_ratio[p].iter().map(|a| a.map(off)).collect()),
        ratio,
        survey_ratio,
        observed_rms,
        predicted_std,
        survey_observed_rms_deg,
        survey_predicted_std_deg,
        worst_relative_deviation: worst,
        ratio_tolerance: RATIO_TOLERANCE,
        ratio_scatter: 1.0 / (2.0 * n).sqrt(),
    }
}
