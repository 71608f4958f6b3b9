//! Step 1, sensor frame (docs/MODEL.md §3.1): minimize `f_sf = Σ (|M(r_i − b)| − F)²`
//! over the nine parameters — or over their temperature polynomials (§6) — from an
//! algebraic ellipsoid start, by Levenberg–Marquardt.
//!
//! The solver accumulates the normal equations row by row ([`crate::base::information`])
//! instead of forming the N×9 Jacobian: memory stays O(1) in the number of rows (a
//! million-row file would otherwise need a 72 MB Jacobian and its QR), and with
//! unit-scale fields the normal equations are well conditioned (the condition number is
//! reported and checked).

use super::ellipsoid;
use crate::base::error::{Error, Parameter, Result};
pub use crate::base::information::Poly;
use crate::base::information::{accumulate, normal_equations, Moments};
use crate::base::levenberg;
use crate::base::model::SF_NAMES;
use crate::base::params::Sensor;
use nalgebra::allocator::Allocator;
use nalgebra::{Const, DMatrix, DefaultAllocator, Dim, Dyn, OMatrix, OVector, SMatrix, SymmetricEigen, Vector3, U1};

/// Why the solver stopped (a non-converging solve is reported, not an error).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// Relative change of the cost below 1e-14, or a step far below the standard errors.
    Converged,
    /// Step smaller than 1e-12 relative to the parameters, or no step lowers the cost
    /// (the damping limit).
    SmallStep,
    /// Iteration limit (100) reached.
    MaxIterations,
    /// The damped normal equations could not be factored even at the largest damping:
    /// the solve stopped where it was.
    Singular,
}

/// Result of the sensor-frame step.
#[derive(Debug, Clone)]
pub struct SfFit {
    /// The coefficients, [`Poly`] order (the nine parameters when the order is 0).
    pub theta: Vec<f64>,
    pub order: usize,
    /// Rows fitted.
    pub rows: usize,
    /// `(JᵀJ)⁻¹` at the solution.
    pub jtj_inv: DMatrix<f64>,
    pub residual_rms: f64,
    pub residual_max: f64,
    /// Residual sum of squares.
    pub ssr: f64,
    /// mean |∂e/∂r|² over the rows (field units per raw unit, squared).
    pub d2_mean: f64,
    pub condition_number: f64,
    /// Condition number of `D⁻½·JᵀJ·D⁻½`, D = diag(JᵀJ) (unit-free).
    pub condition_number_scaled: f64,
    pub iterations: usize,
    pub termination: Termination,
    /// Parameters in the weakest directions when the scaled condition number exceeds 1e6.
    pub weak: Vec<String>,
}

impl SfFit {
    /// Residual degrees of freedom, rows − coefficients.
    pub fn dof(&self) -> f64 {
        self.rows as f64 - self.theta.len() as f64
    }
}

/// Names of the coefficients in [`Poly`] order: `m_xx`, `m_xx·ΔT`, `m_xx·ΔT²` …
pub fn coefficient_names(order: usize) -> Vec<String> {
    let power = ["", "·ΔT", "·ΔT²", "·ΔT³"];
    SF_NAMES.iter().flat_map(|n| (0..=order).map(move |j| format!("{n}{}", power.get(j).copied().unwrap_or("·ΔT^k")))).collect()
}

/// Parameters with weight in the near-null space (eigenvalues below `tol`·λ_max) of the
/// column-scaled `JᵀJ`.
pub fn null_space_names(jtj: &DMatrix<f64>, names: &[String], tol: f64) -> Vec<String> {
    let q = jtj.nrows();
    let d: Vec<f64> = (0..q).map(|k| jtj[(k, k)]).collect();
    let top = d.iter().cloned().fold(0.0, f64::max);
    if top <= 0.0 {
        return names.to_vec();
    }
    let mut weight = vec![0.0; q];
    for k in 0..q {
        if d[k] <= 1e-14 * top {
            weight[k] = 1.0; // a column with no information at all
        }
    }
    let s: Vec<f64> = d.iter().map(|&x| if x > 1e-14 * top { 1.0 / x.sqrt() } else { 0.0 }).collect();
    let scaled = DMatrix::from_fn(q, q, |i, j| jtj[(i, j)] * s[i] * s[j]);
    let eig = SymmetricEigen::new(scaled);
    let lmax = eig.eigenvalues.max();
    for (m, &l) in eig.eigenvalues.iter().enumerate() {
        if l < tol * lmax && s.iter().any(|&x| x > 0.0) {
            for k in 0..q {
                if s[k] > 0.0 {
                    weight[k] += eig.eigenvectors[(k, m)].powi(2);
                }
            }
        }
    }
    (0..q).filter(|&k| weight[k] > 0.05).map(|k| names[k].clone()).collect()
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

fn strings(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}

/// Why the data cannot pin an ellipsoid: the parameters a sphere start cannot resolve.
fn not_an_ellipsoid(r: &[[f64; 3]], field: f64, sensor: Sensor, directions: usize) -> Error {
    let n = r.len();
    let (c0, s0) = ellipsoid::centre_and_spread(r);
    let sc = field / s0.max(1e-300);
    let (jtj, _, _) = normal_equations(&[sc, 0.0, 0.0, sc, 0.0, sc, c0.x, c0.y, c0.z], r, field);
    let mut names = null_space_names(&jtj, &strings(&SF_NAMES), 1e-9);
    if names.is_empty() {
        names = strings(&SF_NAMES);
    }
    let reason = if directions < 9 {
        format!("the {n} readings span only {directions} distinct orientations; 9 parameters need at least 9 in general position")
    } else {
        "the readings lie on a plane or a cone (coplanar orientations): no unique ellipsoid passes through them; add orientations out of that plane".to_string()
    };
    Error::Unobservable { sensor, parameters: names, reason }
}

/// Fits the sensor frame of one triad; `poly` gives the temperature polynomials (order 0:
/// none), `start` the coefficients to start from (the ellipsoid fit when `None`, order 0
/// only). `sensor` names the triad in errors.
pub fn fit(r: &[[f64; 3]], poly: Poly, field: f64, sensor: Sensor, start: Option<&[f64]>) -> Result<SfFit> {
    let n = r.len();
    let q = poly.len();
    if n < q {
        let what = if q == 9 {
            "9 sensor-frame parameters (at least 9, better 12 or more)".to_string()
        } else {
            format!("{q} coefficients (order {})", poly.order)
        };
        return Err(Error::input(Parameter::Readings(sensor), format!("fewer rows than parameters: {n} rows for {what}")));
    }
    let k = distinct_directions(r, 9);
    if k <= 1 {
        return Err(Error::Unobservable {
            sensor,
            parameters: strings(&SF_NAMES),
            reason: format!("all {n} rows are at one orientation (their readings point within 1° of each other); the sensor frame needs at least 9 distinct orientations"),
        });
    }
    let theta0: Vec<f64> = match start {
        Some(s) if s.len() == q => s.to_vec(),
        _ => match ellipsoid::start(r, field) {
            Some(p) if q == 9 => p.to_vec(),
            Some(p) => (0..q).map(|i| if i % poly.width() == 0 { p[i / poly.width()] } else { 0.0 }).collect(),
            None => return Err(not_an_ellipsoid(r, field, sensor, k)),
        },
    };
    let names = || coefficient_names(poly.order); // for the messages only
    let (theta, m, iterations, termination) = levenberg_marquardt(theta0, poly, r, field);
    let jtj = m.jtj();
    let (lmin, lmax) = eigen_range(&jtj);
    let condition_number = if lmin > 0.0 { lmax / lmin } else { f64::INFINITY };
    let dsc: Vec<f64> = (0..q).map(|k| 1.0 / jtj[(k, k)].max(1e-300).sqrt()).collect();
    let (smin, smax) = eigen_range(&DMatrix::from_fn(q, q, |i, j| jtj[(i, j)] * dsc[i] * dsc[j]));
    let condition_number_scaled = if smin > 0.0 { smax / smin } else { f64::INFINITY };
    let unobservable = if condition_number_scaled > 1e9 { null_space_names(&jtj, &names(), 1e-9) } else { vec![] };
    // nearly unobservable: fitted, but said
    let weak = if condition_number_scaled > 1e6 { null_space_names(&jtj, &names(), 1e-6) } else { vec![] };
    let jtj_inv = inverse(&jtj);
    let Some(jtj_inv) = jtj_inv.filter(|_| unobservable.is_empty()) else {
        return Err(Error::Unobservable {
            sensor,
            parameters: if unobservable.is_empty() { names() } else { unobservable },
            reason: format!("the information matrix JᵀJ is singular (condition number {condition_number:.1e}): the orientations do not separate these parameters"),
        });
    };
    Ok(SfFit {
        theta,
        order: poly.order,
        rows: n,
        jtj_inv,
        residual_rms: (m.cost / n as f64).sqrt(),
        residual_max: m.max_abs,
        ssr: m.cost,
        d2_mean: m.d2 / n as f64,
        condition_number,
        condition_number_scaled,
        iterations,
        termination,
        weak,
    })
}

/// The smallest and largest eigenvalue of a symmetric matrix (nine parameters: in a
/// fixed-size matrix, the same algorithm without the heap).
fn eigen_range(m: &DMatrix<f64>) -> (f64, f64) {
    if m.nrows() == 9 {
        let ev = SMatrix::<f64, 9, 9>::from_iterator(m.iter().copied()).symmetric_eigenvalues();
        return (ev.min(), ev.max());
    }
    let ev = m.symmetric_eigenvalues();
    (ev.min(), ev.max())
}

/// `m⁻¹` (nine parameters: fixed size).
fn inverse(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    if m.nrows() == 9 {
        let inv = SMatrix::<f64, 9, 9>::from_iterator(m.iter().copied()).try_inverse()?;
        return Some(DMatrix::from_iterator(9, 9, inv.iter().copied()));
    }
    m.clone().try_inverse()
}

/// The solver's settings for `rows` rows: converged when the cost no longer changes
/// (1e-14 of it), when a refused step differs from it by rounding alone (1e-12), or, above
/// 10,000 rows, where the cost's own rounding is larger, when the Gauss–Newton decrease is
/// below 1e-12 of the cost (a step ~1e-6 of the standard errors); a small step is 1e-12
/// of the coefficients.
fn solver_settings(rows: usize) -> levenberg::Settings {
    levenberg::Settings {
        initial_damping: 1e-6,
        min_damping: 1e-12,
        max_damping: 1e10,
        max_iterations: 100,
        cost_change: Some(1e-14),
        rounding: Some(1e-12),
        decrease: (rows > 10_000).then_some(1e-12),
        small_step: levenberg::SmallStep::Relative { tolerance: 1e-12, floor: 1e-12 },
        gradient: None,
    }
}

/// One pass over the rows at some coefficients: the cost and the normal equations
/// (coefficients with a non-positive diagonal of M are outside the model).
impl<D: Dim> levenberg::Evaluation<D> for Moments
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    fn cost(&self) -> f64 {
        self.cost
    }
    fn admissible(&self) -> bool {
        self.valid
    }
    fn normal_equations(&self, d: D) -> (OMatrix<f64, D, D>, OVector<f64, D>) {
        self.normal_in(d)
    }
}

impl From<levenberg::Termination> for Termination {
    fn from(t: levenberg::Termination) -> Self {
        use levenberg::{Criterion, Termination as Solver};
        match t {
            Solver::Converged(Criterion::SmallStep) | Solver::DampingLimit => Termination::SmallStep,
            Solver::Converged(_) => Termination::Converged,
            Solver::MaxIterations => Termination::MaxIterations,
            Solver::Singular => Termination::Singular,
        }
    }
}

/// Levenberg–Marquardt ([`levenberg`]) on the normal equations; each trial's pass over
/// the rows also gives the next normal equations. Returns the coefficients, the sums at
/// them, the iterations and why it stopped. The plain frame's nine parameters are solved
/// in fixed-size matrices (no heap), the temperature polynomials' in dynamic ones: the
/// same algorithm.
fn levenberg_marquardt(theta: Vec<f64>, poly: Poly, r: &[[f64; 3]], field: f64) -> (Vec<f64>, Moments, usize, Termination) {
    match theta.len() {
        9 => lm_in(Const::<9>, theta, poly, r, field),
        q => lm_in(Dyn(q), theta, poly, r, field),
    }
}

fn lm_in<D: Dim>(d: D, theta: Vec<f64>, poly: Poly, r: &[[f64; 3]], field: f64) -> (Vec<f64>, Moments, usize, Termination)
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    let x0 = OVector::<f64, D>::from_iterator_generic(d, U1, theta);
    let sol = levenberg::minimize(x0, &solver_settings(r.len()), |x: &OVector<f64, D>| accumulate(x.as_slice(), poly, r, field));
    (sol.x.iter().copied().collect(), sol.at, sol.iterations, sol.termination.into())
}
