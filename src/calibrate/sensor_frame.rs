//! Step 1, sensor frame: minimize `f_sf = Σ (|M(r_i − b)| − F)²` over the nine
//! parameters, from an algebraic ellipsoid start, by Levenberg–Marquardt.
//!
//! The solver accumulates the 9×9 normal equations row by row instead of forming the
//! N×9 Jacobian: memory stays O(1) in the number of rows (a million-row file would
//! otherwise need a 72 MB Jacobian and its QR), and with unit-scale fields the normal
//! equations are well conditioned (the condition number is reported and checked).

use crate::error::{Error, Result};
pub use crate::information::{normal_equations, Mat9, Vec9};
use crate::model::{gradient, sf_residual, SF_NAMES};
use nalgebra::{Matrix3, SMatrix, SVector, SymmetricEigen, Vector3};

/// Why the solver stopped (a non-converging solve is reported, not an error).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// Relative change of the cost below 1e-14, or a step far below the standard errors.
    Converged,
    /// Step smaller than 1e-12 relative to the parameters.
    SmallStep,
    /// Iteration limit (100) reached.
    MaxIterations,
}

/// Result of the sensor-frame step.
#[derive(Debug, Clone)]
pub struct SfFit {
    pub p: [f64; 9],
    /// `(JᵀJ)⁻¹` at the solution.
    pub jtj_inv: Mat9,
    pub residual_rms: f64,
    pub residual_max: f64,
    /// mean |∂e/∂r|² over the rows (field units per raw unit, squared).
    pub d2_mean: f64,
    pub condition_number: f64,
    /// Condition number of `D⁻½·JᵀJ·D⁻½`, D = diag(JᵀJ) (unit-free).
    pub condition_number_scaled: f64,
    pub iterations: usize,
    pub termination: Termination,
    /// Parameters in the weakest directions when the scaled condition number exceeds 1e6.
    pub weak: Vec<&'static str>,
}

fn cost(p: &[f64; 9], r: &[[f64; 3]], field: f64) -> f64 {
    r.iter().map(|ri| sf_residual(p, ri, field).powi(2)).sum()
}

/// Parameters with weight in the near-null space (eigenvalues below `tol`·λ_max) of the
/// column-scaled `JᵀJ`.
pub fn null_space_names(jtj: &Mat9, names: &[&'static str; 9], tol: f64) -> Vec<&'static str> {
    let d: Vec<f64> = (0..9).map(|k| jtj[(k, k)]).collect();
    let top = d.iter().cloned().fold(0.0, f64::max);
    if top <= 0.0 {
        return names.to_vec();
    }
    let mut weight = [0.0; 9];
    let mut scaled = *jtj;
    for k in 0..9 {
        if d[k] <= 1e-14 * top {
            weight[k] = 1.0; // a column with no information at all
        }
    }
    let s: Vec<f64> = d.iter().map(|&x| if x > 1e-14 * top { 1.0 / x.sqrt() } else { 0.0 }).collect();
    for i in 0..9 {
        for j in 0..9 {
            scaled[(i, j)] *= s[i] * s[j];
        }
    }
    let eig = SymmetricEigen::new(scaled);
    let lmax = eig.eigenvalues.max();
    for (m, &l) in eig.eigenvalues.iter().enumerate() {
        if l < tol * lmax && s.iter().any(|&x| x > 0.0) {
            for k in 0..9 {
                if s[k] > 0.0 {
                    weight[k] += eig.eigenvectors[(k, m)].powi(2);
                }
            }
        }
    }
    (0..9).filter(|&k| weight[k] > 0.05).map(|k| names[k]).collect()
}

/// Number of distinct reading directions (1° apart), counted up to `cap`.
pub fn distinct_directions(r: &[[f64; 3]], cap: usize) -> usize {
    let mut seen: Vec<Vector3<f64>> = Vec::new();
    let cos1 = 1f64.to_radians().cos();
    for ri in r {
        let v = Vector3::from(*ri);
        let n = v.norm();
        if n == 0.0 {
            continue;
        }
        let u = v / n;
        if !seen.iter().any(|s| s.dot(&u) > cos1) {
            seen.push(u);
            if seen.len() >= cap {
                break;
            }
        }
    }
    seen.len()
}

/// Algebraic ellipsoid fit (quadric by linear least squares, smallest eigenvector of
/// DᵀD), then the shape matrix's Cholesky factor as the upper-triangular M.
/// `None` when the quadric is not an ellipsoid (degenerate data).
fn ellipsoid_start(r: &[[f64; 3]], field: f64) -> Option<[f64; 9]> {
    let n = r.len() as f64;
    let c0 = r.iter().fold(Vector3::zeros(), |a, x| a + Vector3::from(*x)) / n;
    let s0 = (r.iter().map(|x| (Vector3::from(*x) - c0).norm_squared()).sum::<f64>() / n).sqrt();
    if s0.is_nan() || s0 <= 0.0 {
        return None;
    }
    let mut dtd = SMatrix::<f64, 10, 10>::zeros();
    for ri in r {
        let v = (Vector3::from(*ri) - c0) / s0;
        let (x, y, z) = (v.x, v.y, v.z);
        let d = SVector::<f64, 10>::from([x * x, y * y, z * z, 2.0 * x * y, 2.0 * x * z, 2.0 * y * z, 2.0 * x, 2.0 * y, 2.0 * z, 1.0]);
        dtd.syger(1.0, &d, &d, 1.0);
    }
    dtd.fill_upper_triangle_with_lower_triangle();
    let eig = SymmetricEigen::new(dtd);
    let mut order: Vec<usize> = (0..10).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let lmax = eig.eigenvalues.max();
    if eig.eigenvalues[order[1]] < 1e-10 * lmax {
        return None; // more than one quadric fits: the data do not pin an ellipsoid
    }
    let q = eig.eigenvectors.column(order[0]);
    let qm = Matrix3::new(q[0], q[3], q[4], q[3], q[1], q[5], q[4], q[5], q[2]);
    let pv = Vector3::new(q[6], q[7], q[8]);
    let center = -qm.try_inverse()? * pv;
    let t = center.dot(&(qm * center)) - q[9];
    let shape = qm / t;
    // raw coordinates: (r − b)ᵀ (F²·shape/s0²) (r − b) = F²
    let chol = (shape * (field * field / (s0 * s0))).cholesky()?;
    let m = chol.l().transpose();
    let b = c0 + center * s0;
    Some([m[(0, 0)], m[(0, 1)], m[(0, 2)], m[(1, 1)], m[(1, 2)], m[(2, 2)], b.x, b.y, b.z])
}

/// Fits the sensor frame of one triad. `sensor` names it in errors.
pub fn fit(r: &[[f64; 3]], field: f64, sensor: &str) -> Result<SfFit> {
    let n = r.len();
    if n < 9 {
        return Err(Error::input(
            format!("{sensor} readings"),
            format!("fewer rows than parameters: {n} rows for 9 sensor-frame parameters (at least 9, better 12 or more)"),
        ));
    }
    let k = distinct_directions(r, 9);
    if k <= 1 {
        return Err(Error::Unobservable {
            sensor: sensor.into(),
            parameters: SF_NAMES.to_vec().iter().map(|s| s.to_string()).collect(),
            reason: format!("all {n} rows are at one orientation (their readings point within 1° of each other); the sensor frame needs at least 9 distinct orientations"),
        });
    }
    let start = ellipsoid_start(r, field);
    let p0 = match start {
        Some(p) => p,
        None => {
            // a sphere start, only to name what the data cannot determine
            let nn = n as f64;
            let c0 = r.iter().fold(Vector3::zeros(), |a, x| a + Vector3::from(*x)) / nn;
            let s0 = (r.iter().map(|x| (Vector3::from(*x) - c0).norm_squared()).sum::<f64>() / nn).sqrt().max(1e-300);
            let sc = field / s0;
            let p = [sc, 0.0, 0.0, sc, 0.0, sc, c0.x, c0.y, c0.z];
            let (jtj, _, _) = normal_equations(&p, r, field);
            let mut names = null_space_names(&jtj, &SF_NAMES, 1e-9);
            if names.is_empty() {
                names = SF_NAMES.to_vec();
            }
            let why = if k < 9 {
                format!("the {n} readings span only {k} distinct orientations; 9 parameters need at least 9 in general position")
            } else {
                "the readings lie on a plane or a cone (coplanar orientations): no unique ellipsoid passes through them; add orientations out of that plane".to_string()
            };
            return Err(Error::Unobservable {
                sensor: sensor.into(),
                parameters: names.iter().map(|s| s.to_string()).collect(),
                reason: why,
            });
        }
    };
    let mut p = p0;
    let (mut jtj, mut jte, mut c) = normal_equations(&p, r, field);
    let mut lambda = 1e-6;
    let mut termination = Termination::MaxIterations;
    let mut iterations = 0;
    while iterations < 100 {
        iterations += 1;
        let mut a = jtj;
        for k in 0..9 {
            a[(k, k)] += lambda * jtj[(k, k)].max(1e-300);
        }
        let Some(step) = a.cholesky().map(|ch| ch.solve(&(-jte))) else {
            lambda *= 10.0;
            if lambda > 1e10 {
                break;
            }
            continue;
        };
        let trial: [f64; 9] = std::array::from_fn(|k| p[k] + step[k]);
        let valid = trial[0] > 0.0 && trial[3] > 0.0 && trial[5] > 0.0;
        let ct = if valid { cost(&trial, r, field) } else { f64::INFINITY };
        if ct <= c {
            let small = step.norm() <= 1e-12 * (Vec9::from(p).norm() + 1e-12);
            // converged: the cost no longer changes, or (above 10,000 rows, where the
            // cost's own rounding is larger) the Gauss–Newton decrease δᵀJᵀJδ of this step
            // is below 1e-12 of the cost: a step ~1e-6 of the standard errors
            let decrease = (step.transpose() * jtj * step)[(0, 0)];
            let converged = c - ct <= 1e-14 * c.max(1e-300) || (n > 10_000 && decrease <= 1e-12 * ct);
            p = trial;
            (jtj, jte, c) = normal_equations(&p, r, field);
            lambda = (lambda * 0.1).max(1e-12);
            if converged {
                termination = Termination::Converged;
                break;
            }
            if small {
                termination = Termination::SmallStep;
                break;
            }
        } else {
            // rejected only by rounding (the trial's cost equals the current one to 1e-12),
            // or a step far below the standard errors: this is the minimum
            let decrease = (step.transpose() * jtj * step)[(0, 0)];
            if ct.is_finite() && (ct - c <= 1e-12 * c || (n > 10_000 && decrease <= 1e-12 * c)) {
                termination = Termination::Converged;
                break;
            }
            lambda *= 10.0;
            if lambda > 1e10 {
                termination = Termination::SmallStep;
                break;
            }
        }
    }
    let ev = jtj.symmetric_eigenvalues();
    let (lmin, lmax) = (ev.min(), ev.max());
    let condition_number = if lmin > 0.0 { lmax / lmin } else { f64::INFINITY };
    let dsc: [f64; 9] = std::array::from_fn(|k| 1.0 / jtj[(k, k)].max(1e-300).sqrt());
    let scaled = Mat9::from_fn(|i, j| jtj[(i, j)] * dsc[i] * dsc[j]);
    let es = scaled.symmetric_eigenvalues();
    let condition_number_scaled = if es.min() > 0.0 { es.max() / es.min() } else { f64::INFINITY };
    let names = if condition_number_scaled > 1e9 { null_space_names(&jtj, &SF_NAMES, 1e-9) } else { vec![] };
    // nearly unobservable: fitted, but said
    let weak = if condition_number_scaled > 1e6 { null_space_names(&jtj, &SF_NAMES, 1e-6) } else { vec![] };
    let jtj_inv = jtj.try_inverse();
    if !names.is_empty() || jtj_inv.is_none() {
        return Err(Error::Unobservable {
            sensor: sensor.into(),
            parameters: if names.is_empty() { SF_NAMES.iter().map(|s| s.to_string()).collect() } else { names.iter().map(|s| s.to_string()).collect() },
            reason: format!("the information matrix JᵀJ is singular (condition number {condition_number:.1e}): the orientations do not separate these parameters"),
        });
    }
    let res: Vec<f64> = r.iter().map(|ri| sf_residual(&p, ri, field)).collect();
    let d2_mean = r
        .iter()
        .map(|ri| {
            let (_, g) = gradient(ri, |x| sf_residual(&p.map(Into::into), x, field));
            g[0] * g[0] + g[1] * g[1] + g[2] * g[2]
        })
        .sum::<f64>()
        / n as f64;
    let ssr: f64 = res.iter().map(|e| e * e).sum();
    Ok(SfFit {
        p,
        jtj_inv: jtj_inv.unwrap_or_else(Mat9::zeros),
        residual_rms: (ssr / n as f64).sqrt(),
        residual_max: res.iter().fold(0.0, |a, e| a.max(e.abs())),
        d2_mean,
        condition_number,
        condition_number_scaled,
        iterations,
        termination,
        weak,
    })
}
