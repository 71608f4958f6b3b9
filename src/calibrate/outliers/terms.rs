//! One row's residual studentized (docs/MODEL.md §3.8) from its derivatives: ρ with k = 3
//! components (table angles) or 1 (the modulus), D = ∂ρ/∂r, C = ∂ρ/∂θ and, for a row the
//! fit used, its influence L. The covariance that whitens ρ is k×k, so it lives in a 3×3
//! block (zero beyond k) and C's k rows in one slice: the test builds it for every row, and
//! small dynamic matrices cost several times their arithmetic.

use super::{MAX_LEVERAGE, MAX_PREDICTION_SPREAD};
use crate::base::stats::robust_sigma;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// One row's residual and its derivatives (see [`super::residuals`]'s `TriadTest::terms`).
#[derive(Debug, Clone)]
pub(super) struct Terms {
    /// Components of ρ: 3 or 1.
    pub k: usize,
    pub rho: Vector3<f64>,
    /// `D`'s k rows (the rest zero).
    pub d: Matrix3<f64>,
    /// `C`'s k rows of m coefficients each, row after row; empty without the leverage terms.
    pub c: Vec<f64>,
    /// `L` (m×3) of a row the fit used.
    pub l: Option<DMatrix<f64>>,
    /// What [`TriadTerms::prepare`] computes: `C·L`, `C·U·Cᵀ`, the leverage and the lower
    /// Cholesky factor of ρ's covariance (padded with a unit diagonal beyond k).
    cl: Matrix3<f64>,
    cuc: Matrix3<f64>,
    lev: f64,
    factor: Option<Matrix3<f64>>,
    /// A row the fit did not use whose prediction the fit does not determine: the spread of
    /// the prediction, in its own reading's noise, exceeds [`MAX_PREDICTION_SPREAD`] in some
    /// direction (see [`TriadTerms::prepare`]).
    undetermined: bool,
}

impl Terms {
    pub fn new(k: usize, rho: Vector3<f64>, d: Matrix3<f64>, c: Vec<f64>, l: Option<DMatrix<f64>>) -> Self {
        Terms { k, rho, d, c, l, cl: Matrix3::zeros(), cuc: Matrix3::zeros(), lev: 0.0, factor: None, undetermined: false }
    }
    /// The share of an error in the row's own reading the fit absorbs, `1 − ‖D + C·L‖/‖D‖`.
    pub fn leverage(&self) -> f64 {
        self.lev
    }
    /// Whether the row can be tested: its leverage at most [`MAX_LEVERAGE`] and, for a row the
    /// fit did not use, its prediction determined by the rows that were.
    pub fn testable(&self) -> bool {
        self.lev <= MAX_LEVERAGE && !self.undetermined
    }
    /// `G⁻¹·X·G⁻ᵀ` with `G·Gᵀ = D·Dᵀ` (the row's own reading noise), on the k×k block: a
    /// covariance in units of that noise. `None` where D is degenerate.
    fn in_own_noise(&self, x: &Matrix3<f64>) -> Option<Matrix3<f64>> {
        let g = pad(self.d * self.d.transpose(), self.k).cholesky()?.l();
        let left = g.solve_lower_triangular(x)?;
        let both = g.solve_lower_triangular(&left.transpose())?;
        Some(Matrix3::from_fn(|r, s| if r < self.k && s < self.k { both[(r, s)] } else { 0.0 }))
    }
    fn c_row(&self, r: usize, m: usize) -> &[f64] {
        &self.c[r * m..(r + 1) * m]
    }
    /// `ρ + C·δθ`: the residual after the estimate moves by `δθ`.
    fn moved(&self, shift: &[f64]) -> Vector3<f64> {
        if self.c.is_empty() {
            return self.rho;
        }
        let m = shift.len();
        Vector3::from_fn(|r, _| if r < self.k { self.rho[r] + dot(self.c_row(r, m), shift) } else { 0.0 })
    }
}

/// One triad's test over the rows: their terms, the unit covariance U and the robust σ.
#[derive(Debug, Clone)]
pub struct TriadTerms {
    pub(super) rows: Vec<Terms>,
    /// U row after row (m×m), where the leverage terms are kept.
    unit: Option<Vec<f64>>,
    pub(super) sigma: f64,
    pub(super) floor: f64,
}

impl TriadTerms {
    pub(super) fn new(rows: Vec<Terms>, unit: Option<&DMatrix<f64>>, floor: f64) -> Self {
        // Uᵀ's column-major storage is U's rows
        let unit = unit.map(|u| u.transpose().as_slice().to_vec());
        let mut t = TriadTerms { rows, unit, sigma: 1.0, floor };
        t.prepare();
        t
    }
    /// Whether the leverage terms were kept (up to 20,000 rows).
    pub fn has_leverage(&self) -> bool {
        self.unit.is_some()
    }
    /// Each row's `C·L`, `C·U·Cᵀ`, leverage and whitening factor, once (the leave-one-out
    /// test reuses them).
    fn prepare(&mut self) {
        let mut scratch = Vec::new();
        for t in &mut self.rows {
            if let (Some(u), false) = (&self.unit, t.c.is_empty()) {
                let m = t.c.len() / t.k;
                t.cuc = sandwich(&t.c, t.k, u, m, &mut scratch);
                if let Some(l) = &t.l {
                    t.cl = Matrix3::from_fn(|r, s| if r < t.k { dot(t.c_row(r, m), &l.as_slice()[s * m..(s + 1) * m]) } else { 0.0 });
                    t.lev = (1.0 - ((t.d + t.cl).norm() / t.d.norm())).clamp(0.0, 1.0);
                }
            }
            // (D + C·L)(D + C·L)ᵀ + C(U − L·Lᵀ)Cᵀ for a row the fit used, D·Dᵀ + C·U·Cᵀ for
            // another (C·L = 0), D·Dᵀ without the leverage terms (C·U·Cᵀ = 0 too)
            let own = t.d + t.cl;
            let var = own * own.transpose() + t.cuc - t.cl * t.cl.transpose();
            t.factor = pad(var, t.k).cholesky().map(|ch| ch.l());
            // a row left out: its prediction's spread C·U·Cᵀ in its own noise; in least
            // squares that is h/(1 − h) for a row of leverage h (§3.8), so the bound is the
            // leverage bound's
            if t.l.is_none() && !t.c.is_empty() {
                t.undetermined = t.in_own_noise(&t.cuc).is_none_or(|s| s.symmetric_eigenvalues().max() > MAX_PREDICTION_SPREAD);
            }
        }
    }
    /// Row i's residual whitened (its first k components), unless its leverage is too high.
    pub(super) fn whitened(&self, i: usize) -> Option<Vector3<f64>> {
        let t = &self.rows[i];
        t.testable().then(|| whiten_by(&t.rho, t.factor.as_ref()))
    }
    /// Row `k`'s residual as a fit without it would give it, to first order: the estimate
    /// moves by `−L_k·n_k` with `n_k` the reading error that explains `ρ_k`; every other
    /// row's residual moves with it, and so does the robust σ. In robust σ.
    pub(super) fn left_out(&self, k: usize, used: &[usize]) -> Option<f64> {
        let tk = &self.rows[k];
        let l = tk.l.as_ref().filter(|_| self.has_leverage() && !tk.c.is_empty())?;
        let own = tk.d + tk.cl;
        let n_k = own.transpose() * pad(own * own.transpose(), tk.k).try_inverse()? * tk.rho;
        let m = l.nrows();
        let shift: Vec<f64> = (0..m).map(|j| -(l[(j, 0)] * n_k[0] + l[(j, 1)] * n_k[1] + l[(j, 2)] * n_k[2])).collect();
        // every other row's residual moved, whitened in place: one buffer for them all
        let mut w = Vec::with_capacity(3 * used.len());
        for &j in used.iter().filter(|&&j| j != k) {
            let t = &self.rows[j];
            if t.leverage() <= MAX_LEVERAGE {
                w.extend(whiten_by(&t.moved(&shift), t.factor.as_ref()).iter().take(t.k));
            }
        }
        let sigma = robust_sigma(w.into_iter(), self.floor);
        let var = tk.d * tk.d.transpose() + tk.cuc - tk.cl * tk.cl.transpose();
        let factor = pad(var, tk.k).cholesky().map(|ch| ch.l());
        Some(whiten_by(&tk.moved(&shift), factor.as_ref()).norm() / sigma)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `C·U·Cᵀ` for C's k rows of m (row after row) and U's rows: each row of C·U as a sum of
/// U's rows (contiguous, so the inner loop vectorizes), then its dot with C's rows.
fn sandwich(c: &[f64], k: usize, u_rows: &[f64], m: usize, cu: &mut Vec<f64>) -> Matrix3<f64> {
    cu.clear();
    cu.resize(k * m, 0.0);
    for r in 0..k {
        let out = &mut cu[r * m..(r + 1) * m];
        for (j, &crj) in c[r * m..(r + 1) * m].iter().enumerate() {
            for (o, &u) in out.iter_mut().zip(&u_rows[j * m..(j + 1) * m]) {
                *o += crj * u;
            }
        }
    }
    let mut s = Matrix3::zeros();
    for r in 0..k {
        for t in 0..=r {
            let v = dot(&cu[r * m..(r + 1) * m], &c[t * m..(t + 1) * m]);
            s[(r, t)] = v;
            s[(t, r)] = v;
        }
    }
    s
}

/// A k×k block in a 3×3 matrix, with a unit diagonal beyond k (so that its Cholesky factor
/// and inverse are the block's, padded the same way).
fn pad(mut a: Matrix3<f64>, k: usize) -> Matrix3<f64> {
    for i in k..3 {
        a[(i, i)] = 1.0;
    }
    a
}

/// `L⁻¹·ρ` with `L` a lower Cholesky factor; `ρ` unchanged without one.
fn whiten_by(rho: &Vector3<f64>, l: Option<&Matrix3<f64>>) -> Vector3<f64> {
    l.and_then(|l| l.solve_lower_triangular(rho)).unwrap_or(*rho)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernel against nalgebra's products, for both shapes of ρ (tolerance: rounding).
    #[test]
    fn sandwich_is_c_u_ct() {
        for (k, m) in [(3, 12), (1, 12), (3, 39), (1, 30)] {
            let c = DMatrix::from_fn(k, m, |r, j| ((r * 7 + j * 3) % 11) as f64 - 4.5);
            let a = DMatrix::from_fn(m, m, |r, j| ((r * 5 + j * 13) % 17) as f64 / 17.0 - 0.3);
            let u = &a * a.transpose();
            let rows: Vec<f64> = (0..k).flat_map(|r| c.row(r).iter().copied().collect::<Vec<_>>()).collect();
            let got = sandwich(&rows, k, u.transpose().as_slice(), m, &mut Vec::new());
            let want = &c * &u * c.transpose();
            for r in 0..3 {
                for s in 0..3 {
                    let w = if r < k && s < k { want[(r, s)] } else { 0.0 };
                    assert!((got[(r, s)] - w).abs() <= 1e-12 * want.norm(), "k={k} m={m} ({r},{s}): {} vs {w}", got[(r, s)]);
                }
            }
        }
    }
}
