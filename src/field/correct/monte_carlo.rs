//! A Monte Carlo of the survey corrections (docs/MODEL.md §8): the RMS azimuth error of
//! simulated survey runs before and after the axial and the MSA correction, at given
//! sizes of axial interference, and the improvement factor (RMS before over RMS after).
//! `drillcal simulate --survey --monte-carlo 200,800,2000` prints it.
//!
//! Each run: a perfectly calibrated module (the corrected frame is the body frame) read
//! with 1 mg and 30 nT of noise at 50,000 nT and dip 73°, random attitudes (inclination
//! 10–95°, azimuth and tool face uniform), the interference along the tool axis, residual
//! magnetometer errors of the ISCWSA MWD sizes (70 nT, 0.0016) and a reference error of
//! the OWSG MWD+AX sizes (130 nT, 0.20° per run; 60 nT, 0.08° per shot), all drawn per
//! seed. Both corrections use the default reference σ and, for MSA, the default prior.
//! Weak axial shots (σ above 1°) are left out of both the before and the after figure of
//! the axial row, as a user leaves them out; MSA counts every shot.

use super::sigma::{parse_drift, parse_reference_sigma, prior_sd};
use super::{correct, Method, MsaPrior, Setup, Shot};
use crate::base::error::Parameter;
use crate::base::geometry::wrap_deg;
use crate::base::limits::Limits;
use crate::simulate::survey::{survey, ReferenceError, SurveyOptions};
use crate::simulate::TriadTruth;
use crate::{Error, Result};
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

const F_NT: f64 = 50_000.0;
const DIP_DEG: f64 = 73.0;

/// One interference level's figures (degrees).
#[derive(Debug, Clone, Serialize)]
pub struct McRow {
    pub axial_nt: f64,
    pub shots: usize,
    /// RMS azimuth error of the shots as measured, and after MSA.
    pub before_rms_deg: f64,
    pub msa_rms_deg: f64,
    pub msa_factor: f64,
    /// The same over the shots the axial correction did not call weak, before and after.
    pub axial_before_rms_deg: f64,
    pub axial_rms_deg: f64,
    pub axial_factor: f64,
    /// Share of shots the axial correction called weak (or could not correct).
    pub axial_weak_share: f64,
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// The Monte Carlo at each of `levels_nt`, `runs` runs of `shots` shots each from `seed`.
pub fn monte_carlo(levels_nt: &[f64], runs: usize, shots: usize, seed: u64) -> Result<Vec<McRow>> {
    if !(1..=10_000).contains(&runs) || !(crate::field::correct::msa::MIN_SHOTS..=1000).contains(&shots) {
        return Err(Error::input(Parameter::MonteCarlo, format!("1–10000 runs of 5–1000 shots, got {runs} of {shots}")));
    }
    let acc = TriadTruth::new(Matrix3::identity(), [0.0; 3], 1e-3, 1.0);
    let mag = TriadTruth::new(Matrix3::identity(), [0.0; 3], 30.0, F_NT);
    let sigma = parse_reference_sigma(None)?.resolve(F_NT, Some(1.0))?;
    let prior = prior_sd([None; 6], &parse_drift(None)?.resolve(F_NT, Some(1.0))?);
    let setup = Setup {
        field: F_NT,
        dip_deg: DIP_DEG,
        sigma,
        noise_g: 1e-3,
        noise_h: 30.0,
        weak_azimuth_deg: 1.0,
        g_ref: None,
        limits: Limits::default(),
        msa: Some(MsaPrior { sd: prior, drift: None }),
    };
    let mut out = Vec::new();
    for &level in levels_nt {
        let (mut before, mut after_msa, mut before_ax, mut after_ax, mut weak) = (vec![], vec![], vec![], vec![], 0);
        for r in 0..runs as u64 {
            let o = SurveyOptions {
                shots,
                seed: seed.wrapping_add(r),
                dip_deg: DIP_DEG,
                inclination_range_deg: [10.0, 95.0],
                axial: level,
                residual_bias: 70.0,
                residual_scale: 0.0016,
                reference_error: Some(ReferenceError { f: 130.0, dip_deg: 0.20, f_random: 60.0, dip_random_deg: 0.08 }),
                ..Default::default()
            };
            let sv = survey(&acc, &mag, &o)?;
            let list: Vec<Shot> = sv
                .shots
                .iter()
                .enumerate()
                .map(|(i, s)| Shot { line: i + 1, g: Vector3::from(s.g_raw), h: Vector3::from(s.h_raw) })
                .collect();
            let ax = correct(&list, None, &setup, Method::Axial)?;
            let ms = correct(&list, None, &setup, Method::Msa)?;
            for (k, s) in sv.shots.iter().enumerate() {
                let err = |a: Option<f64>| a.map(|a| wrap_deg(a - s.azimuth_deg, 360.0));
                let Some(b) = err(crate::base::geometry::azimuth(&list[k].g, &list[k].h).map(f64::to_degrees)) else { continue };
                before.push(b);
                if let Some(e) = err(ms.shots[k].azimuth_deg) {
                    after_msa.push(e);
                }
                match err(ax.shots[k].azimuth_deg).filter(|_| !ax.shots[k].weak) {
                    Some(e) => {
                        before_ax.push(b);
                        after_ax.push(e);
                    }
                    None => weak += 1,
                }
            }
        }
        let (b, m, ba, a) = (rms(&before), rms(&after_msa), rms(&before_ax), rms(&after_ax));
        out.push(McRow {
            axial_nt: level,
            shots: before.len(),
            before_rms_deg: b,
            msa_rms_deg: m,
            msa_factor: b / m,
            axial_before_rms_deg: ba,
            axial_rms_deg: a,
            axial_factor: ba / a,
            axial_weak_share: weak as f64 / before.len().max(1) as f64,
        });
    }
    Ok(out)
}
