//! Optimal and common table orientations, dilution and profiles (docs/MODEL.md §4).
//!
//! [`sensitivity`](mod@sensitivity) gives each parameter's sensitivity curve and its peaks; the common
//! angle is the periodic midpoint rule `α_M = α_M,G + wrap_P(α_M,H − α_M,G)/2`;
//! [`stations`] builds the orientation lists and picks the pairing; [`timing`] says
//! how long a list takes; [`sweep`] is dilution versus dip for the plots.
//!
//! ```
//! let p = drillcal::profile::Profile::new(73.0, &drillcal::profile::Timing::default()).unwrap();
//! let m_xx = &p.parameters[0];
//! assert_eq!((m_xx.alpha_m_g_deg, m_xx.alpha_m_h_deg), (90.0, 107.0));
//! assert!((m_xx.alpha_m_common_deg - 98.5).abs() < 1e-9);
//! assert_eq!(format!("{:.1}", p.dilution_pct_max.scale), "2.2");
//! ```

pub mod sensitivity;
pub mod stations;
pub mod sweep;
pub mod timing;

use crate::base::error::Result;
use crate::base::geometry::wrap_deg;
use crate::base::params::{group_of, step_of, ParamGroup, Step, PARAM_NAMES};
use sensitivity::{accel_optima, snap_mod, AccelOptimum, Curve};
pub use sensitivity::{field_at, optimal_alpha_i, sensitivity, Sensor};
use serde::Serialize;
use stations::{group_max_of, paired_stations, pairings, station_list};
pub use stations::{Pairing, Station};
pub use sweep::{curves, dilution_sweep, CurveSet, DipSweep};
pub use timing::Timing;

/// Result for one parameter (its JSON keys are documented in docs/FORMATS.md).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct ParameterProfile {
    pub name: &'static str,
    pub step: Step,
    pub group: ParamGroup,
    pub alpha_i_deg: f64,
    /// True when the sensitivity does not depend on α_I (the table's "−").
    pub roll_invariant: bool,
    pub period_deg: f64,
    pub alpha_m_g_deg: f64,
    pub alpha_m_h_deg: f64,
    /// Periodic midpoint rule (19), in [0°, 180°).
    pub alpha_m_common_deg: f64,
    /// Numeric crossover of the normalized curves nearest both peaks, in [0°, 180°).
    pub alpha_m_crossover_deg: f64,
    /// The two peaks are exactly half a period apart: both crossovers are equally good.
    pub tie: bool,
    pub dilution_pct: f64,
    /// Accelerometer and magnetometer normalized sensitivities at the common angle.
    pub norm_g_at_common: f64,
    pub norm_h_at_common: f64,
    /// The smaller of the two: the worse sensor's normalized sensitivity at the common angle.
    pub norm_worse_at_common: f64,
    /// Best accelerometer / magnetometer orientation α_M for this parameter in the common
    /// profile of the pairing in use (`alpha_m_paired_deg` is the accelerometer's).
    pub alpha_m_paired_deg: f64,
    pub alpha_m_paired_h_deg: f64,
    /// Dilution in the common profile of the pairing in use: 1 − min over both sensors of
    /// the best normalized sensitivity over that profile's orientations (%).
    pub dilution_paired_pct: f64,
    /// Where the printed Table 1 of the paper differs, why (one line); only at the paper's
    /// dip ([`PAPER_DIP_DEG`]), the one its Table 1 is printed for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table1_note: Option<&'static str>,
}

/// Dilution maxima per parameter group (%).
#[derive(Debug, Clone, Copy, Serialize, Default)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct GroupMax {
    pub scale: f64,
    pub misalignment: f64,
    pub bias: f64,
    pub alignment: f64,
}

impl GroupMax {
    /// The largest of the four groups' maxima (%).
    pub fn worst(&self) -> f64 {
        self.scale.max(self.misalignment).max(self.bias).max(self.alignment)
    }

    fn from_params(ps: &[ParameterProfile]) -> Self {
        let mut g = GroupMax::default();
        for p in ps {
            let slot = match p.group {
                ParamGroup::Scale => &mut g.scale,
                ParamGroup::Misalignment => &mut g.misalignment,
                ParamGroup::Bias => &mut g.bias,
                ParamGroup::Alignment => &mut g.alignment,
            };
            *slot = slot.max(p.dilution_pct);
        }
        g
    }
}

/// The orientation lists.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Profiles {
    pub accelerometer: Vec<Station>,
    pub magnetometer: Vec<Station>,
    pub dual: Vec<Station>,
    /// The common list of the pairing in use ([`Profile::pairing`]).
    pub common: Vec<Station>,
    /// The paper's (same-axis) common list, for comparison.
    pub paper_common: Vec<Station>,
}

/// Counts and setup times of the dual and common lists.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Times {
    pub dual_count: usize,
    pub common_count: usize,
    pub dual_s: f64,
    pub common_s: f64,
    pub saving_s: f64,
    pub saving_pct: f64,
    /// The same at every oven set-point, settling included.
    pub oven: OvenTimes,
}

/// Table and oven time of a temperature calibration: each list at every set-point.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct OvenTimes {
    pub setpoints: usize,
    pub settle_min: f64,
    pub dual_s: f64,
    pub common_s: f64,
    pub saving_s: f64,
}

/// The profile for one dip (docs/MODEL.md §4).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Profile {
    pub dip_deg: f64,
    pub parameters: Vec<ParameterProfile>,
    pub dilution_pct_max: GroupMax,
    pub profiles: Profiles,
    pub timing: Timing,
    pub times: Times,
    /// The pairing `profiles.common` is built from (the better of the two at this dip).
    pub pairing: Pairing,
    /// Group maxima of the paired dilution (the pairing in use).
    pub dilution_paired_pct_max: GroupMax,
    /// The same for the other pairing, for comparison.
    pub dilution_other_pairing_pct_max: GroupMax,
    /// Its worst over all groups (%).
    pub dilution_other_pairing_pct_worst: f64,
    /// Orientations in the paper's (same-axis) common list.
    pub paper_common_count: usize,
}

fn parameter_profile(k: usize, a: &AccelOptimum, dip: f64) -> ParameterProfile {
    let ai = a.alpha_i.unwrap_or(0.0);
    let g = Curve { k, sensor: Sensor::Accelerometer, alpha_i: ai, dip };
    let h = Curve { k, sensor: Sensor::Magnetometer, alpha_i: ai, dip };
    let (top_h, h_at) = h.peaks();
    let p = a.period;
    let gm = a.alpha_m_g;
    // every H peak is congruent mod P; report the one that continues the G peak under the
    // §1 shift (nearest α_M,G + 90° − δ mod 180°: 62° for m_xz at 73°, 90° at 45°)
    let target = gm + 90.0 - dip;
    let hm = h_at
        .iter()
        .copied()
        .filter(|x| *x < 180.0)
        .min_by(|x, y| wrap_deg(x - target, 180.0).abs().total_cmp(&wrap_deg(y - target, 180.0).abs()))
        .unwrap_or(h_at[0]);
    let w = wrap_deg(hm - gm, p);
    let tie = (w.abs() - p / 2.0).abs() < 1e-6;
    let common = snap_mod(gm + w / 2.0, 180.0);
    let (gp, hp) = (g.prepared(), h.prepared());
    let gn = |x: f64| gp.at(x) / a.top_g;
    let hn = |x: f64| hp.at(x) / top_h;
    // numeric crossover: root of Gn − Hn on the arc from the G peak towards the H peak
    let (mut lo, mut hi) = (gm, gm + w);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if gn(mid) - hn(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
        if (hi - lo).abs() < 1e-12 {
            break;
        }
    }
    let crossover = snap_mod(0.5 * (lo + hi), 180.0);
    let (ng, nh) = (gn(common), hn(common));
    ParameterProfile {
        name: PARAM_NAMES[k],
        step: step_of(k),
        group: group_of(k),
        alpha_i_deg: ai,
        roll_invariant: a.alpha_i.is_none(),
        period_deg: p,
        alpha_m_g_deg: gm,
        alpha_m_h_deg: hm,
        alpha_m_common_deg: common,
        alpha_m_crossover_deg: crossover,
        tie,
        dilution_pct: 100.0 * (1.0 - ng.min(nh)),
        norm_g_at_common: ng,
        norm_h_at_common: nh,
        norm_worse_at_common: ng.min(nh),
        alpha_m_paired_deg: common,
        alpha_m_paired_h_deg: common,
        dilution_paired_pct: 100.0 * (1.0 - ng.min(nh)),
        table1_note: if (dip - PAPER_DIP_DEG).abs() < 1e-9 { table1_note(k) } else { None },
    }
}

/// The dip of the paper's Table 1 (East Grand Forks, MN).
pub const PAPER_DIP_DEG: f64 = 73.0;

/// One line on each entry where the paper's printed Table 1 (δ = 73°) differs from this model.
pub fn table1_note(k: usize) -> Option<&'static str> {
    match PARAM_NAMES[k] {
        "m_zz" => Some("printed as 45° → 135° − δ → 53.5° (the m_yz row): r_z² peaks at α_M = 0°/180°, where b_z peaks"),
        "m_yz" => Some("printed as 180° → 90° − δ → 98.5° (the m_zz row): r_y·r_z at α_I = 90° mirrors m_xz, 45° → 135° − δ"),
        "b_x" => Some("printed common 8.5° is on the wrong branch: it is 81.5° from the accelerometer peak at 90°"),
        _ => None,
    }
}

impl Profile {
    /// The profile at dip `dip_deg` (degrees, [−90°, 90°]).
    pub fn new(dip_deg: f64, timing: &Timing) -> Result<Self> {
        Self::with_optima(dip_deg, timing, accel_optima())
    }

    fn with_optima(dip_deg: f64, timing: &Timing, optima: &[AccelOptimum; 12]) -> Result<Self> {
        crate::base::validate::dip(dip_deg)?;
        timing.validate()?;
        let mut parameters: Vec<ParameterProfile> = (0..12).map(|k| parameter_profile(k, &optima[k], dip_deg)).collect();
        let accelerometer = station_list(&parameters, |p| vec![p.alpha_m_g_deg]);
        let magnetometer = station_list(&parameters, |p| vec![p.alpha_m_h_deg]);
        let [(pairing, common, best), (_, _, other)] = pairings(&parameters, dip_deg, optima);
        let dilution_paired_pct_max = group_max_of(&parameters, &best);
        let dilution_other_pairing_pct_max = group_max_of(&parameters, &other);
        let paper_common = paired_stations(&parameters, Pairing::SameAxis, dip_deg);
        let paper_common_count = paper_common.len();
        for (p, b) in parameters.iter_mut().zip(&best) {
            p.alpha_m_paired_deg = b[0].1;
            p.alpha_m_paired_h_deg = b[1].1;
            p.dilution_paired_pct = 100.0 * (1.0 - b[0].0.min(b[1].0));
        }
        let dual: Vec<Station> = accelerometer.iter().chain(magnetometer.iter()).cloned().collect();
        let (dual_s, common_s) = (timing.stations_s(&dual), timing.stations_s(&common));
        Ok(Profile {
            dip_deg,
            dilution_pct_max: GroupMax::from_params(&parameters),
            times: Times {
                dual_count: dual.len(),
                common_count: common.len(),
                dual_s,
                common_s,
                saving_s: dual_s - common_s,
                saving_pct: 100.0 * (dual_s - common_s) / dual_s,
                oven: OvenTimes {
                    setpoints: timing.setpoints,
                    settle_min: timing.settle_min,
                    dual_s: timing.oven_s(dual_s),
                    common_s: timing.oven_s(common_s),
                    saving_s: timing.oven_s(dual_s) - timing.oven_s(common_s),
                },
            },
            profiles: Profiles { accelerometer, magnetometer, dual, common, paper_common },
            parameters,
            timing: *timing,
            pairing,
            dilution_paired_pct_max,
            dilution_other_pairing_pct_worst: dilution_other_pairing_pct_max.worst(),
            dilution_other_pairing_pct_max,
            paper_common_count,
        })
    }
}
