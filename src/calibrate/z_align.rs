//! Step 2, Z-axis alignment from roll groups (docs/MODEL.md §3.2): during a roll about body z the
//! body-z component of the field is constant. The roll axis `u` in the
//! ortho-normalized frame is the eigenvector of the smallest eigenvalue of the pooled
//! within-group scatter `Σ_g Σ_i (c_i − c̄_g)(c_i − c̄_g)ᵀ`; then `φ = atan2(u_y, u_z)`,
//! `θ = atan2(−u'_x, u'_z)` with `u' = Rx(φ)·u`, so that `Ry(θ)·Rx(φ)·u = ẑ`.

use super::expected::Expected;
use super::rolls::RollGroup;
use super::triad::Triad;
use crate::base::axes::AxisMap;
use crate::base::error::{Error, Result};
use crate::base::geometry::rx;
use crate::base::params::Sensor;
use crate::base::warning::Warning;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
/// The sum of a vector or matrix over blocks of `0..n` (in parallel natively; zero for none).
fn sum_over<T: std::ops::AddAssign + Send>(n: usize, zero: T, f: impl Fn(std::ops::Range<usize>) -> T + Sync + Send) -> T {
    crate::base::blocks::fold(n, f, |a, b| *a += b).unwrap_or(zero)
}

/// Closed-form roll axis and (φ, θ) in radians. `expected_z[i]`, where known, is the
/// body-z component the field should have at row i (fixes the sign of the axis);
/// otherwise the axis is taken with u_z ≥ 0.
pub fn solve(
    c: impl Fn(usize) -> Vector3<f64> + Sync,
    n: usize,
    groups: &[RollGroup],
    expected_z: Option<&[f64]>,
    sensor: Sensor,
) -> Result<(f64, f64, Vector3<f64>)> {
    let mut scatter = Matrix3::zeros();
    for g in groups {
        let sum = sum_over(g.rows.len(), Vector3::zeros(), |k| g.rows[k].iter().fold(Vector3::zeros(), |a, &i| a + c(i as usize)));
        let mean = sum / g.rows.len() as f64;
        // the first block goes on from the groups before (one block: one running sum, as a loop)
        let before = scatter;
        scatter = sum_over(g.rows.len(), before, |k| {
            let start = if k.start == 0 { before } else { Matrix3::zeros() };
            g.rows[k].iter().fold(start, |s, &i| {
                let d = c(i as usize) - mean;
                s + d * d.transpose()
            })
        });
    }
    let eig = SymmetricEigen::new(scatter);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let (l0, l1) = (eig.eigenvalues[order[0]], eig.eigenvalues[order[1]]);
    if l1.is_nan() || l1 <= 100.0 * l0.max(0.0) || l1 <= 0.0 {
        return Err(Error::Unobservable {
            sensor,
            parameters: vec!["phi".into(), "theta".into()],
            reason:
                "the roll groups do not move the field around a single axis (the field is along the roll axis, or the rolls are too small)"
                    .into(),
        });
    }
    let mut u: Vector3<f64> = eig.eigenvectors.column(order[0]).into_owned();
    let score = match expected_z {
        Some(ez) => crate::base::blocks::fold(n, |rows| rows.fold(0.0, |a, i| a + c(i).dot(&u) * ez[i]), |a, b| *a += b).unwrap_or(0.0),
        None => 0.0,
    };
    if score < 0.0 || (score.abs() < 1e-9 && u.z < 0.0) {
        u = -u;
    }
    let phi = u.y.atan2(u.z);
    let up = rx(phi) * u;
    let theta = (-up.x).atan2(up.z);
    Ok((phi, theta, u))
}

/// Above this tilt (degrees) of the roll axis from a triad's z axis, its columns are
/// taken to be mapped wrongly.
const ROLL_AXIS_TILTED_DEG: f64 = 30.0;

/// What step 2 found for one triad.
pub enum Outcome {
    /// φ, θ (radians); where the roll axis is far from z, the mapping of the triad's
    /// (mapped) axes that puts it there.
    Aligned { phi: f64, theta: f64, roll_fix: Option<AxisMap> },
    /// The roll groups cannot give these angles.
    Unobservable { parameters: Vec<String> },
}

/// Step 2 for each triad (in their order), with what it says; nothing without roll groups.
pub fn align(
    triads: &[Triad],
    groups: &[RollGroup],
    expected: Option<&Expected>,
    x: Option<&[f64]>,
) -> Result<(Vec<Outcome>, Vec<Warning>)> {
    let (mut out, mut warnings) = (Vec::new(), Vec::new());
    if groups.is_empty() {
        return Ok((out, warnings));
    }
    for t in triads {
        let n = t.raw.len();
        let expected_z: Option<Vec<f64>> = expected.and_then(|x| (0..n).map(|i| x.of(t.sensor, i).map(|v| v.z)).collect());
        match solve(t.ortho_at(x), n, groups, expected_z.as_deref(), t.sensor) {
            Ok((phi, theta, u)) => {
                let tilt_deg = u.z.clamp(-1.0, 1.0).acos().to_degrees();
                let roll_fix = (tilt_deg > ROLL_AXIS_TILTED_DEG).then(|| AxisMap::with_z_along(&u));
                if let Some(fix) = roll_fix {
                    let mapping = AxisMap::nearest(&(fix.matrix() * t.axes.matrix()));
                    warnings.push(Warning::RollAxisTilted { sensor: t.sensor, tilt_deg, mapping });
                }
                out.push(Outcome::Aligned { phi, theta, roll_fix });
            }
            Err(Error::Unobservable { parameters, reason, .. }) => {
                warnings.push(Warning::ZAlignSkipped { sensor: t.sensor, reason });
                out.push(Outcome::Unobservable { parameters });
            }
            Err(e) => return Err(e),
        }
    }
    Ok((out, warnings))
}
