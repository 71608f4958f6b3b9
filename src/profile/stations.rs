//! Orientation lists: each sensor's optima, the common list of a pairing, and what a
//! list delivers per parameter (docs/MODEL.md §4.2–4.3).

use super::sensitivity::{field_at, sensitivity, snap, AccelOptimum, Sensor};
use super::{GroupMax, ParameterProfile};
use crate::base::geometry::{wrap_deg, Orientation};
use crate::base::information::worst_sf_std;
use crate::base::params::Step;
use serde::Serialize;

/// One orientation of a profile, with the parameters it serves.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable, rename = "ProfileStation"))]
pub struct Station {
    pub alpha_i_deg: f64,
    pub alpha_m_deg: f64,
    pub alpha_o_deg: f64,
    pub steps: Vec<Step>,
    pub serves: Vec<&'static str>,
}

impl Station {
    pub fn orientation(&self) -> Orientation {
        Orientation::new(self.alpha_i_deg, self.alpha_m_deg, self.alpha_o_deg)
    }
}

/// Orientation list from per-parameter α_M values: each sensor-frame α_M with its mirror
/// (α_I + 180°, or α_M + 180° for the roll-invariant z terms), each alignment α_M as a
/// roll at α_I ∈ {0°, 90°, 180°, 270°}; duplicates (within 0.01°) merged.
pub(super) fn station_list(params: &[ParameterProfile], alpha_m: impl Fn(&ParameterProfile) -> Vec<f64>) -> Vec<Station> {
    let mut list: Vec<Station> = Vec::new();
    let mut add = |ai: f64, am: f64, p: &ParameterProfile| {
        let (ai, am) = (snap(ai.rem_euclid(360.0)), snap(am.rem_euclid(360.0)));
        let same = |s: &Station| wrap_deg(s.alpha_i_deg - ai, 360.0).abs() < 0.01 && wrap_deg(s.alpha_m_deg - am, 360.0).abs() < 0.01;
        match list.iter_mut().find(|s| same(s)) {
            Some(s) => {
                if !s.steps.contains(&p.step) {
                    s.steps.push(p.step);
                }
                if !s.serves.contains(&p.name) {
                    s.serves.push(p.name);
                }
            }
            None => list.push(Station { alpha_i_deg: ai, alpha_m_deg: am, alpha_o_deg: 0.0, steps: vec![p.step], serves: vec![p.name] }),
        }
    };
    for p in params.iter().filter(|p| p.step == Step::Sf) {
        for am in alpha_m(p) {
            if p.roll_invariant {
                add(0.0, am, p);
                add(0.0, am + 180.0, p);
            } else {
                add(p.alpha_i_deg, am, p);
                add(p.alpha_i_deg + 180.0, am, p);
            }
        }
    }
    for p in params.iter().filter(|p| p.step != Step::Sf) {
        for am in alpha_m(p) {
            for ai in [0.0, 90.0, 180.0, 270.0] {
                add(ai, am, p);
            }
        }
    }
    list
}

/// How the accelerometer's and the magnetometer's optimal orientations are merged into
/// one common set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "kebab-case")]
pub enum Pairing {
    /// The paper's rule: each parameter's two optima, midpoint (19).
    SameAxis,
    /// Each optimum of a roll-dependent parameter paired with the other sensor's optimum
    /// of the roll-invariant z terms (m_zz, b_z), which fits any α_I: near the equator the
    /// accelerometer's m_xx orientation (α_M = 90°) meets the magnetometer's m_zz
    /// orientation (α_M = 90° − δ) at 90° − δ/2, dilution sin²(δ/2).
    CrossAxis,
}

impl std::fmt::Display for Pairing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Pairing::SameAxis => "same-axis",
            Pairing::CrossAxis => "cross-axis",
        })
    }
}

/// The common orientation list of a pairing.
pub(super) fn paired_stations(params: &[ParameterProfile], pairing: Pairing, dip: f64) -> Vec<Station> {
    match pairing {
        Pairing::SameAxis => station_list(params, |p| vec![p.alpha_m_common_deg]),
        Pairing::CrossAxis => {
            // partners: the roll-invariant z terms of the sensor frame (m_zz, b_z)
            let inv: Vec<&ParameterProfile> = params.iter().filter(|p| p.roll_invariant && p.step == Step::Sf).collect();
            let side = |from: f64, partners: &[f64]| {
                let w = partners.iter().map(|c| wrap_deg(c - from, 180.0)).min_by(|a, b| a.abs().total_cmp(&b.abs())).unwrap_or(0.0);
                from + w / 2.0
            };
            let h_inv: Vec<f64> = inv.iter().map(|p| p.alpha_m_h_deg).collect();
            let g_inv: Vec<f64> = inv.iter().map(|p| p.alpha_m_g_deg).collect();
            // period-90° parameters (m_xz, m_yz) keep their midpoint, on whichever of the
            // two equivalent branches (α_M or α_M + 90°) gives the better-conditioned
            // sensor frame: near δ = 45° one branch leaves only two planes of h_z
            let variant = |k: f64| {
                station_list(params, |p| {
                    if p.period_deg < 180.0 {
                        vec![p.alpha_m_common_deg + 90.0 * k]
                    } else if p.roll_invariant {
                        vec![] // served by the other parameters' orientations
                    } else {
                        vec![side(p.alpha_m_g_deg, &h_inv), side(p.alpha_m_h_deg, &g_inv)]
                    }
                })
            };
            let (a, b) = (variant(0.0), variant(1.0));
            let worst = |l: &[Station]| worst_sf_std(&l.iter().map(Station::orientation).collect::<Vec<_>>(), dip);
            let mut list = if worst(&b) < worst(&a) { b } else { a };
            // the roll-invariant terms ride on the others' orientations: name them where
            // the list reaches their best sensitivity
            for (k, p) in params.iter().enumerate().filter(|(_, p)| p.roll_invariant && p.period_deg >= 180.0) {
                serve_at_best(&mut list, k, p, dip);
            }
            list
        }
    }
}

/// Adds parameter `p` (index `k`) to the steps and serves of every station of `list`
/// where either sensor's sensitivity to it is within 1e-9 (relative) of its best over the list.
fn serve_at_best(list: &mut [Station], k: usize, p: &ParameterProfile, dip: f64) {
    let at = |s: &Station, sensor: Sensor| sensitivity(k, &field_at(sensor, s.alpha_i_deg, s.alpha_m_deg, dip));
    for sensor in Sensor::BOTH {
        let best = list.iter().map(|s| at(s, sensor)).fold(0.0, f64::max);
        if best <= 0.0 {
            continue;
        }
        for i in 0..list.len() {
            if at(&list[i], sensor) >= best * (1.0 - 1e-9) {
                let s = &mut list[i];
                if !s.steps.contains(&p.step) {
                    s.steps.push(p.step);
                }
                if !s.serves.contains(&p.name) {
                    s.serves.push(p.name);
                }
            }
        }
    }
}

/// Per parameter and sensor: the best normalized sensitivity over a list and its α_M.
pub(super) type Best = [[(f64, f64); 2]; 12];

/// Best normalized sensitivity of every parameter for both sensors over a list of
/// orientations, with the α_M where each is reached.
pub(super) fn best_over(stations: &[Station], dip: f64, optima: &[AccelOptimum; 12]) -> Best {
    std::array::from_fn(|k| {
        Sensor::BOTH.map(|sensor| {
            stations.iter().fold((0.0, 0.0), |best, s| {
                let v = sensitivity(k, &field_at(sensor, s.alpha_i_deg, s.alpha_m_deg, dip)) / optima[k].top_g;
                if v > best.0 + 1e-12 {
                    (v, s.alpha_m_deg)
                } else {
                    best
                }
            })
        })
    })
}

/// (worst, sum) of the per-parameter dilutions: compared worst first, then the sum.
fn dilution_score(best: &Best) -> (f64, f64) {
    let d = best.iter().map(|b| 1.0 - b[0].0.min(b[1].0));
    (d.clone().fold(0.0, f64::max), d.sum())
}

/// Both pairings' common lists and per-parameter evaluation; the better first (lower
/// worst dilution, then lower total; the paper's on a tie within 1e-9).
pub(super) fn pairings(params: &[ParameterProfile], dip: f64, optima: &[AccelOptimum; 12]) -> [(Pairing, Vec<Station>, Best); 2] {
    let eval = |p: Pairing| {
        let st = paired_stations(params, p, dip);
        let b = best_over(&st, dip, optima);
        (p, st, b)
    };
    let (same, cross) = (eval(Pairing::SameAxis), eval(Pairing::CrossAxis));
    let (c, s) = (dilution_score(&cross.2), dilution_score(&same.2));
    let better = c.0 < s.0 - 1e-9 || ((c.0 - s.0).abs() <= 1e-9 && c.1 < s.1 - 1e-9);
    if better {
        [cross, same]
    } else {
        [same, cross]
    }
}

pub(super) fn group_max_of(params: &[ParameterProfile], best: &Best) -> GroupMax {
    let ps: Vec<ParameterProfile> =
        params.iter().zip(best).map(|(p, b)| ParameterProfile { dilution_pct: 100.0 * (1.0 - b[0].0.min(b[1].0)), ..p.clone() }).collect();
    GroupMax::from_params(&ps)
}
