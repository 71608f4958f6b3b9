//! Levenberg–Marquardt on the normal equations, the one solver of the sensor frame
//! (docs/MODEL.md §3.1) and of the survey correction's multi-station analysis.
//!
//! At x with cost `c = Σ r²`, normal matrix `N = JᵀJ` and gradient `g = Jᵀr`, a trial step
//! solves `(N + λ·diag(N))·δ = −g` (Marquardt's scaling, each diagonal floored at 1e-300);
//! a step that does not raise the cost is taken and λ falls tenfold (not below the
//! settings' minimum), one that does is refused and λ rises tenfold. It stops when one of
//! the settings' criteria says the minimum is reached, at the iteration limit, when λ
//! passes its limit (no step lowers the cost), or when even then the damped normal
//! equations cannot be factored (they are not positive definite: a non-finite or
//! indefinite `N`). A solve that stops early is a [`Termination`], not an error.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector};

/// Each diagonal element of N adds at least this times λ (a column with no information
/// still gets a pivot).
const DIAGONAL_FLOOR: f64 = 1e-300;
/// The cost's floor in the relative cost-change test.
const COST_FLOOR: f64 = 1e-300;

/// When a step counts as small.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SmallStep {
    /// `|δ| ≤ tolerance·(|x| + floor)`, Euclidean norms (x before the step).
    Relative { tolerance: f64, floor: f64 },
    /// `max_k |δ_k| < tolerance`.
    Largest(f64),
}

impl SmallStep {
    fn holds<D: Dim>(&self, step: &OVector<f64, D>, x: &OVector<f64, D>) -> bool
    where
        DefaultAllocator: Allocator<D>,
    {
        match *self {
            SmallStep::Relative { tolerance, floor } => step.norm() <= tolerance * (x.norm() + floor),
            SmallStep::Largest(tolerance) => step.amax() < tolerance,
        }
    }
}

/// The solver's tolerances and limits; a criterion that is `None` is not used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// λ at the start.
    pub initial_damping: f64,
    /// λ never falls below this.
    pub min_damping: f64,
    /// Above this λ the solve stops ([`Termination::DampingLimit`], or
    /// [`Termination::Singular`] when the normal equations could not be factored).
    pub max_damping: f64,
    /// Trial steps, refused ones and failed factorizations included.
    pub max_iterations: usize,
    /// Converged when a step taken lowers the cost by at most this share of it.
    pub cost_change: Option<f64>,
    /// Converged when a refused step raises the cost by at most this share of it (it was
    /// refused by rounding alone).
    pub rounding: Option<f64>,
    /// Converged when the Gauss–Newton decrease `δᵀNδ` of a step is at most this share of
    /// the cost (after the step if taken, before it if refused): where the cost's own
    /// rounding is larger than its change, a step far below the standard errors.
    pub decrease: Option<f64>,
    /// Converged when a step taken was small.
    pub small_step: SmallStep,
    /// At the damping limit: converged when the gradient's largest component is at most
    /// this times `1 + √c` (no step lowers the cost because none can).
    pub gradient: Option<f64>,
}

/// Which criterion said the minimum was reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// [`Settings::cost_change`].
    CostChange,
    /// [`Settings::rounding`].
    Rounding,
    /// [`Settings::decrease`].
    Decrease,
    /// [`Settings::small_step`].
    SmallStep,
    /// [`Settings::gradient`].
    Gradient,
}

/// Why the solver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    Converged(Criterion),
    /// The iteration limit.
    MaxIterations,
    /// No step lowered the cost up to the largest damping.
    DampingLimit,
    /// The damped normal equations could not be factored even at the largest damping.
    Singular,
}

/// The cost and normal equations at one point, as the problem computes them.
pub trait Evaluation<D: Dim>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// `c = Σ r²`.
    fn cost(&self) -> f64;
    /// Whether the model admits the point (a trial that it does not is refused).
    fn admissible(&self) -> bool {
        true
    }
    /// `(N, g)`: `JᵀJ` and `Jᵀr`, `d` their dimension.
    fn normal_equations(&self, d: D) -> (OMatrix<f64, D, D>, OVector<f64, D>);
}

/// Where the solver stopped: the point, the problem's evaluation there, the iterations
/// and why.
#[derive(Debug, Clone)]
pub struct Solution<D: Dim, E>
where
    DefaultAllocator: Allocator<D>,
{
    pub x: OVector<f64, D>,
    pub at: E,
    pub iterations: usize,
    pub termination: Termination,
}

/// Minimizes the problem `evaluate` from `x0` (see the module docs).
pub fn minimize<D: Dim, E: Evaluation<D>>(
    x0: OVector<f64, D>,
    settings: &Settings,
    mut evaluate: impl FnMut(&OVector<f64, D>) -> E,
) -> Solution<D, E>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    let s = settings;
    let d = x0.shape_generic().0;
    let q = x0.len();
    let mut x = x0;
    let mut at = evaluate(&x);
    let ((mut n, mut g), mut c) = (at.normal_equations(d), at.cost());
    let mut lambda = s.initial_damping;
    let (mut iterations, mut termination) = (0, Termination::MaxIterations);
    while iterations < s.max_iterations {
        iterations += 1;
        let mut damped = n.clone();
        for k in 0..q {
            damped[(k, k)] += lambda * n[(k, k)].max(DIAGONAL_FLOOR);
        }
        let Some(step) = damped.cholesky().map(|ch| ch.solve(&(-&g))) else {
            lambda *= 10.0;
            if lambda > s.max_damping {
                termination = Termination::Singular;
                break;
            }
            continue;
        };
        let trial = &x + &step;
        let at_trial = evaluate(&trial);
        let ct = if at_trial.admissible() { at_trial.cost() } else { f64::INFINITY };
        // the Gauss–Newton decrease δᵀNδ of this step
        let decrease = s.decrease.map(|tol| (step.dot(&(&n * &step)), tol));
        if ct.is_finite() && ct <= c {
            let small = s.small_step.holds(&step, &x);
            let converged = if s.cost_change.is_some_and(|tol| c - ct <= tol * c.max(COST_FLOOR)) {
                Some(Criterion::CostChange)
            } else {
                decrease.is_some_and(|(dec, tol)| dec <= tol * ct).then_some(Criterion::Decrease)
            };
            (x, at) = (trial, at_trial);
            ((n, g), c) = (at.normal_equations(d), at.cost());
            lambda = (lambda * 0.1).max(s.min_damping);
            if let Some(criterion) = converged.or(small.then_some(Criterion::SmallStep)) {
                termination = Termination::Converged(criterion);
                break;
            }
        } else {
            if ct.is_finite() {
                let converged = if s.rounding.is_some_and(|tol| ct - c <= tol * c) {
                    Some(Criterion::Rounding)
                } else {
                    decrease.is_some_and(|(dec, tol)| dec <= tol * c).then_some(Criterion::Decrease)
                };
                if let Some(criterion) = converged {
                    termination = Termination::Converged(criterion);
                    break;
                }
            }
            lambda *= 10.0;
            if lambda > s.max_damping {
                let flat = s.gradient.is_some_and(|tol| g.amax() <= tol * (1.0 + c.sqrt()));
                termination = if flat { Termination::Converged(Criterion::Gradient) } else { Termination::DampingLimit };
                break;
            }
        }
    }
    Solution { x, at, iterations, termination }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Const, DMatrix, DVector, Dyn, Matrix2, Vector2};

    /// The settings the sensor frame uses, on a few rows.
    const SETTINGS: Settings = Settings {
        initial_damping: 1e-6,
        min_damping: 1e-12,
        max_damping: 1e10,
        max_iterations: 100,
        cost_change: Some(1e-14),
        rounding: Some(1e-12),
        decrease: None,
        small_step: SmallStep::Relative { tolerance: 1e-12, floor: 1e-12 },
        gradient: None,
    };

    /// A problem's residuals and Jacobian at a point.
    struct Point<D: Dim>
    where
        DefaultAllocator: Allocator<D, D> + Allocator<D>,
    {
        r: DVector<f64>,
        j: DMatrix<f64>,
        n: Option<OMatrix<f64, D, D>>,
    }

    impl<D: Dim> Evaluation<D> for Point<D>
    where
        DefaultAllocator: Allocator<D, D> + Allocator<D>,
    {
        fn cost(&self) -> f64 {
            self.r.norm_squared()
        }
        fn normal_equations(&self, d: D) -> (OMatrix<f64, D, D>, OVector<f64, D>) {
            let jtj = self.j.transpose() * &self.j;
            let jtr = self.j.transpose() * &self.r;
            let n = self.n.clone().unwrap_or_else(|| OMatrix::from_fn_generic(d, d, |a, b| jtj[(a, b)]));
            (n, OVector::from_fn_generic(d, Const::<1>, |a, _| jtr[a]))
        }
    }

    /// y = a + b·t through five points: the closed form (normal equations solved directly).
    #[test]
    fn a_linear_least_squares_problem_reaches_the_closed_form() {
        let (t, y) = ([0.0, 1.0, 2.0, 3.0, 4.0], [1.1, 2.9, 5.2, 7.1, 8.8]);
        let j = DMatrix::from_fn(5, 2, |i, k| if k == 0 { 1.0 } else { t[i] });
        let exact = (j.transpose() * &j).try_inverse().expect("regular") * j.transpose() * DVector::from_row_slice(&y);
        let sol = minimize(Vector2::new(0.0, 0.0), &SETTINGS, |x: &Vector2<f64>| Point::<Const<2>> {
            r: DVector::from_fn(5, |i, _| x[0] + x[1] * t[i] - y[i]),
            j: j.clone(),
            n: None,
        });
        assert!(matches!(sol.termination, Termination::Converged(_)), "{:?}", sol.termination);
        assert!((sol.x[0] - exact[0]).abs() < 1e-10 && (sol.x[1] - exact[1]).abs() < 1e-10, "{} vs {exact}", sol.x);
        assert!(sol.iterations < 10);
    }

    /// Rosenbrock's function as least squares, r = (10(y − x²), 1 − x): its minimum is (1, 1).
    fn rosenbrock(x: &DVector<f64>) -> Point<Dyn> {
        Point {
            r: DVector::from_vec(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]),
            j: DMatrix::from_row_slice(2, 2, &[-20.0 * x[0], 10.0, -1.0, 0.0]),
            n: None,
        }
    }

    #[test]
    fn rosenbrocks_valley_ends_at_its_minimum() {
        let sol = minimize(DVector::from_vec(vec![-1.2, 1.0]), &SETTINGS, rosenbrock);
        assert!(matches!(sol.termination, Termination::Converged(_)), "{:?}", sol.termination);
        assert!((sol.x[0] - 1.0).abs() < 1e-9 && (sol.x[1] - 1.0).abs() < 1e-9, "{}", sol.x);
        assert!(sol.at.cost() < 1e-20);
        // the iteration limit, said as such
        let short = minimize(DVector::from_vec(vec![-1.2, 1.0]), &Settings { max_iterations: 3, ..SETTINGS }, rosenbrock);
        assert_eq!((short.termination, short.iterations), (Termination::MaxIterations, 3));
    }

    /// The largest-step test with the gradient at the damping limit (the survey
    /// correction's settings) on the same valley.
    #[test]
    fn the_largest_step_and_gradient_criteria_end_at_the_minimum() {
        let s = Settings {
            initial_damping: 1e-3,
            max_iterations: 200,
            cost_change: None,
            rounding: None,
            small_step: SmallStep::Largest(1e-11),
            gradient: Some(1e-9),
            ..SETTINGS
        };
        let sol = minimize(DVector::from_vec(vec![-1.2, 1.0]), &s, rosenbrock);
        assert!(matches!(sol.termination, Termination::Converged(Criterion::SmallStep | Criterion::Gradient)), "{:?}", sol.termination);
        assert!((sol.x[0] - 1.0).abs() < 1e-9 && (sol.x[1] - 1.0).abs() < 1e-9, "{}", sol.x);
    }

    /// r = a + b − y_i: only a + b is determined. Marquardt's damping keeps every trial
    /// system positive definite, so the solve ends at a minimum (a + b = mean of y) and does
    /// not stop as singular; the rank deficiency is the caller's to find (the sensor frame
    /// reports it from the condition number).
    #[test]
    fn a_rank_deficient_problem_ends_on_its_valley_floor() {
        let y = [1.0, 2.0, 6.0];
        let sol = minimize(Vector2::new(0.0, 0.0), &SETTINGS, |x: &Vector2<f64>| Point::<Const<2>> {
            r: DVector::from_fn(3, |i, _| x[0] + x[1] - y[i]),
            j: DMatrix::from_element(3, 2, 1.0),
            n: None,
        });
        assert!(matches!(sol.termination, Termination::Converged(_)), "{:?}", sol.termination);
        assert!((sol.x[0] + sol.x[1] - 3.0).abs() < 1e-12, "{}", sol.x);
        assert!((sol.x[0] - sol.x[1]).abs() < 1e-10, "from the origin, the shortest step: {}", sol.x);
    }

    /// Normal equations that no damping makes positive definite (a rank-deficient normal
    /// matrix whose zero pivot has gone negative by rounding, or a non-finite one): the
    /// solve stops as singular once λ passes its limit, at the start, after the
    /// factorizations that failed (λ tenfold from 1e-6 until it passes 1e10).
    #[test]
    fn normal_equations_no_damping_can_factor_stop_as_singular() {
        let (mut lambda, mut tries) = (SETTINGS.initial_damping, 0);
        while lambda <= SETTINGS.max_damping {
            (lambda, tries) = (lambda * 10.0, tries + 1);
        }
        assert!((16..=17).contains(&tries));
        for bad in [-1e-18, f64::NAN] {
            let n = Matrix2::new(1.0, 1.0, 1.0, bad);
            let sol = minimize(Vector2::new(0.5, 0.5), &SETTINGS, |x: &Vector2<f64>| Point::<Const<2>> {
                r: DVector::from_vec(vec![x[0] + x[1] - 1.0]),
                j: DMatrix::from_element(1, 2, 1.0),
                n: Some(n),
            });
            assert_eq!((sol.termination, sol.iterations), (Termination::Singular, tries), "N₂₂ = {bad}");
            assert_eq!(sol.x, Vector2::new(0.5, 0.5));
        }
    }

    /// A gradient that points uphill: no step lowers the cost, and the solve says so.
    #[test]
    fn a_wrong_gradient_stops_at_the_damping_limit() {
        struct Uphill(f64);
        impl Evaluation<Const<1>> for Uphill {
            fn cost(&self) -> f64 {
                self.0 * self.0
            }
            fn normal_equations(&self, _: Const<1>) -> (OMatrix<f64, Const<1>, Const<1>>, OVector<f64, Const<1>>) {
                (OMatrix::<f64, Const<1>, Const<1>>::new(1.0), OVector::<f64, Const<1>>::new(-self.0))
            }
        }
        let sol = minimize(OVector::<f64, Const<1>>::new(2.0), &SETTINGS, |x| Uphill(x[0]));
        assert_eq!(sol.termination, Termination::DampingLimit);
        assert_eq!(sol.x[0], 2.0);
    }
}
