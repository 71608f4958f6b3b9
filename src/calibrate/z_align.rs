//! Step 2, Z-axis alignment from roll groups (docs/MODEL.md §3.2): during a roll about body z the
//! body-z component of the field is constant. The roll axis `u` in the
//! ortho-normalized frame is the eigenvector of the smallest eigenvalue of the pooled
//! within-group scatter `Σ_g Σ_i (c_i − c̄_g)(c_i − c̄_g)ᵀ`; then `φ = atan2(u_y, u_z)`,
//! `θ = atan2(−u'_x, u'_z)` with `u' = Rx(φ)·u`, so that `Ry(θ)·Rx(φ)·u = ẑ`.

use super::expected::Expected;
use super::triad::Triad;
use crate::base::axes::AxisMap;
use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::{rx, wrap_deg};
use crate::base::params::Sensor;
use crate::base::samples::Samples;
use crate::base::warning::Warning;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// A roll group: row indices and a label.
#[derive(Debug, Clone)]
pub struct RollGroup {
    pub label: String,
    /// Its rows (32-bit: a file has at most 2,000,000).
    pub rows: Vec<u32>,
}

impl RollGroup {
    /// Its rows as indices.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.rows.iter().map(|&i| i as usize)
    }
}

fn rows32(rows: &[usize]) -> Vec<u32> {
    rows.iter().map(|&i| i as u32).collect()
}

/// Roll groups (docs/MODEL.md §3.2): rows sharing a non-empty `group` label (≥ 3 rows, and with
/// table angles ≥ 3 distinct α_I), else rows sharing (α_M, α_O) within 0.5° with ≥ 3
/// distinct α_I. A labelled group that is too small is an error naming its lines.
pub fn roll_groups(s: &Samples) -> Result<Vec<RollGroup>> {
    let distinct_ai = |rows: &[usize], a: &[[f64; 3]]| {
        let mut v: Vec<f64> = Vec::new();
        for &i in rows {
            if !v.iter().any(|x| wrap_deg(x - a[i][0], 360.0).abs() < 0.5) {
                v.push(a[i][0]);
            }
        }
        v.len()
    };
    if let Some(ids) = &s.group {
        let mut out = Vec::new();
        let mut members: Vec<Vec<usize>> = vec![Vec::new(); s.group_labels.len()];
        for (i, &id) in ids.iter().enumerate() {
            if let Some(m) = members.get_mut(id as usize) {
                m.push(i);
            }
        }
        for (label, rows) in s.group_labels.iter().zip(members) {
            let lines = || rows.iter().map(|&i| s.line(i).to_string()).collect::<Vec<_>>().join(", ");
            if rows.len() < 3 {
                return Err(Error::input(
                    Parameter::Group,
                    format!(
                        "roll group {label:?} has {} row(s) (lines {}); a roll group needs at least 3 rows at distinct roll angles",
                        rows.len(),
                        lines()
                    ),
                ));
            }
            if let Some(a) = &s.angles {
                let d = distinct_ai(&rows, a);
                if d < 3 {
                    return Err(Error::input(
                        Parameter::Group,
                        format!("roll group {label:?} has only {d} distinct α_I (lines {}); a roll group needs at least 3", lines()),
                    ));
                }
            }
            out.push(RollGroup { label: label.clone(), rows: rows32(&rows) });
        }
        if !out.is_empty() {
            return Ok(out);
        }
    }
    let Some(a) = &s.angles else { return Ok(vec![]) };
    // clusters of (α_M, α_O) within 0.5° of their first row, found through 1° cells
    let mut clusters: Vec<(f64, f64, Vec<usize>)> = Vec::new();
    let mut cells: std::collections::HashMap<(i64, i64), Vec<usize>> = std::collections::HashMap::new();
    let cell = |x: f64| x.rem_euclid(360.0).floor() as i64;
    // the clusters of recent exact (α_M, α_O): a table repeats its orientations exactly
    let mut seen: Vec<(u64, u64, usize)> = Vec::new();
    for (i, ang) in a.iter().enumerate() {
        let key = (ang[1].to_bits(), ang[2].to_bits());
        if let Some(&(_, _, k)) = seen.iter().find(|m| (m.0, m.1) == key) {
            clusters[k].2.push(i);
            continue;
        }
        let (cm, co) = (cell(ang[1]), cell(ang[2]));
        let near = |c: &(f64, f64, Vec<usize>)| wrap_deg(c.0 - ang[1], 360.0).abs() <= 0.5 && wrap_deg(c.1 - ang[2], 360.0).abs() <= 0.5;
        let mut found = None;
        'search: for dm in -1..=1 {
            for dn in -1..=1 {
                if let Some(list) = cells.get(&((cm + dm).rem_euclid(360), (co + dn).rem_euclid(360))) {
                    if let Some(&k) = list.iter().find(|&&k| near(&clusters[k])) {
                        found = Some(k);
                        break 'search;
                    }
                }
            }
        }
        let k = match found {
            Some(k) => k,
            None => {
                cells.entry((cm, co)).or_default().push(clusters.len());
                clusters.push((ang[1], ang[2], Vec::new()));
                clusters.len() - 1
            }
        };
        clusters[k].2.push(i);
        if seen.len() < 64 {
            seen.push((key.0, key.1, k));
        }
    }
    let groups: Vec<RollGroup> = clusters
        .iter()
        .filter(|c| distinct_ai(&c.2, a) >= 3)
        .map(|c| RollGroup { label: format!("α_M {:.1}°, α_O {:.1}°", c.0, c.1), rows: rows32(&c.2) })
        .collect();
    if groups.is_empty() {
        let best = clusters.iter().rev().max_by_key(|c| distinct_ai(&c.2, a)); // the first of equals
        let detail = match best {
            Some(c) => format!(
                "the best candidate, α_M {:.1}°, α_O {:.1}° (lines {}), has {} distinct α_I",
                c.0,
                c.1,
                c.2.iter().map(|&i| s.line(i).to_string()).collect::<Vec<_>>().join(", "),
                distinct_ai(&c.2, a)
            ),
            None => "there are no rows".into(),
        };
        return Err(Error::input(Parameter::RollGroups,
            format!("Z-axis alignment needs a roll group — rows sharing (α_M, α_O) within 0.5° with at least 3 distinct α_I, or a `group` column; {detail}"),
        ));
    }
    Ok(groups)
}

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
