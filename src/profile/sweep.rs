//! Dilution versus dip and the normalized curves, for the plots.

use super::sensitivity::{accel_optima, Curve, Sensor};
use super::stations::{best_over, group_max_of, paired_stations, pairings, Pairing};
use super::{parameter_profile, GroupMax, ParameterProfile};
use crate::base::error::{Error, Parameter, Result};
use crate::base::params::PARAM_NAMES;
use serde::Serialize;

/// Worst dilution per group versus dip.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct DipSweep {
    pub dip_deg: Vec<f64>,
    pub scale: Vec<f64>,
    pub misalignment: Vec<f64>,
    pub bias: Vec<f64>,
    pub alignment: Vec<f64>,
    /// The same for the cross-axis pairing's common profile.
    pub scale_cross: Vec<f64>,
    pub misalignment_cross: Vec<f64>,
    pub bias_cross: Vec<f64>,
    pub alignment_cross: Vec<f64>,
    /// The better pairing at each dip.
    pub pairing: Vec<Pairing>,
}

/// Group-maximum dilution at `n` dips evenly spaced over [−90°, 90°].
pub fn dilution_sweep(n: usize) -> Result<DipSweep> {
    if !(2..=10_000).contains(&n) {
        return Err(Error::input(Parameter::Points, format!("must be between 2 and 10000, got {n}")));
    }
    let optima = accel_optima();
    let mut s = DipSweep {
        dip_deg: vec![],
        scale: vec![],
        misalignment: vec![],
        bias: vec![],
        alignment: vec![],
        scale_cross: vec![],
        misalignment_cross: vec![],
        bias_cross: vec![],
        alignment_cross: vec![],
        pairing: vec![],
    };
    for i in 0..n {
        let dip = -90.0 + 180.0 * i as f64 / (n - 1) as f64;
        let params: Vec<ParameterProfile> = (0..12).map(|k| parameter_profile(k, &optima[k], dip)).collect();
        let g = GroupMax::from_params(&params);
        s.dip_deg.push(dip);
        s.scale.push(g.scale);
        s.misalignment.push(g.misalignment);
        s.bias.push(g.bias);
        s.alignment.push(g.alignment);
        let cross = paired_stations(&params, Pairing::CrossAxis, dip);
        let c = group_max_of(&params, &best_over(&cross, dip, optima));
        s.scale_cross.push(c.scale);
        s.misalignment_cross.push(c.misalignment);
        s.bias_cross.push(c.bias);
        s.alignment_cross.push(c.alignment);
        s.pairing.push(pairings(&params, dip, optima)[0].0);
    }
    Ok(s)
}

/// Normalized sensitivity curves of one parameter over α_M ∈ [0°, 360°] for the plots.
#[derive(Debug, Clone, Serialize)]
pub struct CurveSet {
    pub name: &'static str,
    pub alpha_m_deg: Vec<f64>,
    pub g_norm: Vec<f64>,
    pub h_norm: Vec<f64>,
}

/// The twelve parameters' normalized curves at `n` points over [0°, 360°].
pub fn curves(dip_deg: f64, n: usize) -> Result<Vec<CurveSet>> {
    crate::base::validate::dip(dip_deg)?;
    if !(2..=100_000).contains(&n) {
        return Err(Error::input(Parameter::Points, format!("must be between 2 and 100000, got {n}")));
    }
    let optima = accel_optima();
    let xs: Vec<f64> = (0..n).map(|i| 360.0 * i as f64 / (n - 1) as f64).collect();
    let turns: Vec<(f64, f64)> = xs.iter().map(|x| x.to_radians().sin_cos()).collect(); // shared by the 24 curves
    Ok((0..12)
        .map(|k| {
            let ai = optima[k].alpha_i.unwrap_or(0.0);
            let g = Curve { k, sensor: Sensor::Accelerometer, alpha_i: ai, dip: dip_deg }.prepared();
            let h = Curve { k, sensor: Sensor::Magnetometer, alpha_i: ai, dip: dip_deg };
            let top_h = h.top();
            let h = h.prepared();
            CurveSet {
                name: PARAM_NAMES[k],
                g_norm: turns.iter().map(|&t| g.at_sc(t) / optima[k].top_g).collect(),
                h_norm: turns.iter().map(|&t| h.at_sc(t) / top_h).collect(),
                alpha_m_deg: xs.clone(),
            }
        })
        .collect())
}
