//! With both triads: checks that they share axes (the dip (24) must be nearly constant
//! and have the sign of the given dip) and, without table angles, aligns the
//! magnetometer to the accelerometer so that the dip is as constant as possible
//! (docs/MODEL.md §3.4).

use super::triad::Triad;
use crate::base::axes::AxisMap;
use crate::base::dual::{gradient, Dual};
use crate::base::geometry::{dip_stats, dip_stats_of, rx, ry, rz, zyx_angles};
use crate::base::model::{x_align as rot_z, z_align as rot_zy};
use crate::base::params::Sensor;
use crate::base::warning::Warning;
use nalgebra::{SMatrix, Vector3};
use serde::Serialize;

/// Relative alignment of the magnetometer to the accelerometer (no table angles).
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Relative {
    /// (φ, θ, ψ) of the extra rotation applied to the magnetometer, degrees.
    pub rotation_deg: [f64; 3],
    pub dip_std_before_deg: f64,
    pub dip_std_after_deg: f64,
}

/// Above this dip spread (degrees) the triads are taken not to share axes.
const SHARED_AXES_MAX_DIP_STD: f64 = 5.0;

/// What the dip checks found, and the relative alignment.
#[derive(Default)]
pub struct Relation {
    pub warnings: Vec<Warning>,
    /// The magnetometer mapping that makes the dip most constant, where the triads do not
    /// share axes (the magnetometer's roll-axis warning should then suggest the same).
    pub magnetometer_mapping: Option<AxisMap>,
    /// Without table angles: the magnetometer's angles (φ, θ, ψ, radians) once aligned to
    /// the accelerometer, and the alignment.
    pub aligned: Option<([f64; 3], Relative)>,
}

/// The dip checks of the two triads (accelerometer, magnetometer) and, without table
/// angles, the relative alignment; `user_dip` the dip the user gave.
pub fn check_and_align(g: &Triad, h: &Triad, x: Option<&[f64]>, has_angles: bool, user_dip: Option<f64>) -> Relation {
    let mut out = Relation::default();
    let n = g.raw.len();
    let (mean, std) = {
        let (cg, ch) = (g.corrector(x), h.corrector(x));
        dip_stats_of(n, 1, |i| (cg.at(i), ch.at(i)))
    };
    let reversed = user_dip.is_some_and(|d| d != 0.0 && mean.signum() != d.signum() && std <= SHARED_AXES_MAX_DIP_STD);
    if std > SHARED_AXES_MAX_DIP_STD || reversed {
        // the search works on the sensor-frame output, before any rotation, against the
        // accelerometer with its roll axis on z (as its own warning suggests)
        let fix_g = g.roll_fix.unwrap_or(AxisMap::IDENTITY).matrix();
        let g_fixed: Vec<Vector3<f64>> = g.ortho(x).iter().map(|v| fix_g * v).collect();
        let (map, std_best, mean_best) = best_relative_mapping(&g_fixed, &h.ortho(x), user_dip);
        let mapping = AxisMap::nearest(&(map.matrix() * h.axes.matrix()));
        if std > SHARED_AXES_MAX_DIP_STD && std_best < 0.5 * std {
            out.magnetometer_mapping = Some(mapping);
            out.warnings.push(Warning::AxesNotShared {
                sensor: Sensor::Magnetometer,
                dip_std_deg: std,
                dip_mean_deg: mean,
                rows: n,
                mapping,
                mapped_dip_mean_deg: mean_best,
                mapped_dip_std_deg: std_best,
            });
        }
        if reversed {
            out.warnings.push(Warning::ReversedTriad {
                sensor: Sensor::Magnetometer,
                dip_mean_deg: mean,
                given_dip_deg: user_dip.unwrap_or(0.0),
                mapping,
                mapped_dip_mean_deg: mean_best,
            });
        }
    }
    if !has_angles && std <= SHARED_AXES_MAX_DIP_STD {
        let (cg, ch) = (g.corrected(x), h.corrected(x));
        let rel = relative_alignment(&cg, &ch, g.za_ok && h.za_ok);
        if rel.dip_std_after_deg < rel.dip_std_before_deg {
            let r = rel.rotation_deg.map(f64::to_radians);
            let total = rz(r[2]) * ry(r[1]) * rx(r[0]) * h.cal.r_matrix();
            let (phi, theta, psi) = zyx_angles(&total);
            out.aligned = Some(([phi, theta, psi], rel));
        }
    }
    out
}

/// The signed axis permutation of the magnetometer (relative to the accelerometer's
/// axes) that makes the dip most constant; the sign of the dip is taken from the
/// user's dip if given, else the mapping keeps the magnetometer's handedness.
fn best_relative_mapping(g: &[Vector3<f64>], h: &[Vector3<f64>], user_dip: Option<f64>) -> (AxisMap, f64, f64) {
    let mut best = (AxisMap::IDENTITY, f64::INFINITY, 0.0);
    let stride = g.len().div_ceil(4096).max(1); // a spread needs no more than ~4096 rows
    let gg: Vec<Vector3<f64>> = g.iter().step_by(stride).copied().collect();
    for m in AxisMap::all() {
        let p = m.matrix();
        if user_dip.is_none() && (p.determinant() - 1.0).abs() > 0.5 {
            continue;
        }
        let hh: Vec<Vector3<f64>> = h.iter().step_by(stride).map(|v| p * v).collect();
        let (mean, std) = dip_stats(&gg, &hh, 1);
        if user_dip.is_some_and(|d| d != 0.0 && mean.signum() != d.signum()) {
            continue;
        }
        if std < best.1 {
            best = (m, std, mean);
        }
    }
    best
}

/// Rotation of the magnetometer (φ, θ, ψ; only ψ when both triads are z-aligned) that
/// makes `ĝ·R·ĥ` most constant: Gauss–Newton with dual-number Jacobians.
fn relative_alignment(g: &[Vector3<f64>], h: &[Vector3<f64>], z_only: bool) -> Relative {
    let gu: Vec<[f64; 3]> = g.iter().map(|v| v.normalize().into()).collect();
    let hu: Vec<[f64; 3]> = h.iter().map(|v| v.normalize().into()).collect();
    let resid = |x: &[Dual<4>; 4], i: usize| {
        let hh = hu[i].map(Dual::<4>::from);
        let r = rot_z(x[2], &rot_zy(x[0], x[1], &hh));
        let gg = gu[i];
        r[0] * gg[0].into() + r[1] * gg[1].into() + r[2] * gg[2].into() - x[3]
    };
    let s0 = gu.iter().zip(&hu).map(|(a, b)| a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).sum::<f64>() / gu.len() as f64;
    let mut x = [0.0, 0.0, 0.0, s0];
    let free = if z_only { [false, false, true, true] } else { [true; 4] };
    for _ in 0..20 {
        let mut jtj = SMatrix::<f64, 4, 4>::zeros();
        let mut jte = SMatrix::<f64, 4, 1>::zeros();
        for i in 0..gu.len() {
            let (e, j) = gradient(&x, |v| resid(v, i));
            let j = SMatrix::<f64, 4, 1>::from_fn(|k, _| if free[k] { j[k] } else { 0.0 });
            jtj += j * j.transpose();
            jte += j * e;
        }
        let scale = (0..4).map(|k| jtj[(k, k)]).fold(0.0, f64::max).max(1e-300);
        for k in 0..4 {
            jtj[(k, k)] += if free[k] { 1e-9 * scale } else { 1.0 };
        }
        let Some(step) = jtj.cholesky().map(|c| c.solve(&(-jte))) else { break };
        for k in 0..4 {
            x[k] += step[k];
        }
        if step.norm() < 1e-13 {
            break;
        }
    }
    let after: Vec<Vector3<f64>> = h.iter().map(|v| Vector3::from(rot_z(x[2], &rot_zy(x[0], x[1], &[v.x, v.y, v.z])))).collect();
    Relative {
        rotation_deg: [x[0].to_degrees(), x[1].to_degrees(), x[2].to_degrees()],
        dip_std_before_deg: dip_stats(g, h, 1).1,
        dip_std_after_deg: dip_stats(g, &after, 1).1,
    }
}
