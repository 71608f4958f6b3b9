//! Gross errors (docs/MODEL.md §3.8): a reading bumped on the table, a tool laid down
//! nearby. After a fit, every row's residual is tested against 5 robust standard
//! deviations; the suspects are left out and the fit repeated until no new row is flagged.
//!
//! The residual: with table angles, the whole corrected vector minus the field the table
//! says it should see (a bump in any direction shows); without angles, each triad's
//! modulus residual and, with both triads, the row's dip minus the mean dip. The fit pulls
//! towards every row it uses, by the row's leverage (12 parameters per 24 rows in a small
//! profile), so each residual is studentized: with D = ∂ρ/∂r, C = ∂ρ/∂θ, L_i the row's
//! influence on the estimate (§3.6) and U = Σ_j L_j L_jᵀ,
//! `ρ_i ≈ (D + C·L_i)·n_i + C·Σ_{j≠i} L_j·n_j`, whose covariance whitens it (a row the fit
//! did not use: `D·Dᵀ + C·U·Cᵀ`). Above 20,000 rows the terms in C are O(p/N) and left out.
//! σ is 1.4826·MAD of the whitened residuals of the rows fitted, floored at 10⁻⁶ of the
//! field.

use super::expected::Expected;
use super::fit::{Fit, Triad};
use super::uncertainty::{self, Propagation};
use super::z_align::RollGroup;
use super::Options;
use crate::dual::Dual;
use crate::error::Result;
use crate::geometry::dip;
use crate::model::{ortho, x_align, z_align};
use crate::params::Sensor;
use crate::samples::Samples;
use crate::warning::Warning;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use serde::Serialize;
use std::borrow::Cow;

/// A row's residual beyond this many robust σ is a suspected gross error — or beyond the
/// limit that keeps the chance of any false alarm in a clean file at [`FALSE_ALARM`],
/// where that is higher (large files: 6.4 σ for a million rows with table angles).
pub const LIMIT_SIGMA: f64 = 5.0;
/// Chance that a clean file has a row beyond the limit, above 5 σ.
pub const FALSE_ALARM: f64 = 0.01;

/// `erfc(x)` (Numerical Recipes' Chebyshev fit, relative error below 1.2e-7).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let c = [-1.26551223, 1.00002368, 0.37409196, 0.09678418, -0.18628806, 0.27886807, -1.13520398, 1.48851587, -0.82215223, 0.17087277];
    let poly = c.iter().rev().fold(0.0, |acc, k| acc * t + k);
    let r = t * (-z * z + poly).exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// P(|w| > x) for a whitened residual of `dims` (1 or 3) unit normal components.
fn tail(x: f64, dims: usize) -> f64 {
    let one = erfc(x / std::f64::consts::SQRT_2);
    if dims == 1 {
        one
    } else {
        one + (2.0 / std::f64::consts::PI).sqrt() * x * (-0.5 * x * x).exp()
    }
}

/// The limit for `tests` residuals of `dims` components: the larger of [`LIMIT_SIGMA`] and
/// the level a clean file exceeds with probability [`FALSE_ALARM`] (Bonferroni).
pub fn limit_for(tests: usize, dims: usize) -> f64 {
    let p = FALSE_ALARM / tests.max(1) as f64;
    let (mut lo, mut hi) = (LIMIT_SIGMA, 40.0);
    if tail(lo, dims) <= p {
        return LIMIT_SIGMA;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if tail(mid, dims) > p {
            lo = mid
        } else {
            hi = mid
        }
    }
    hi
}
/// More than this share of rows beyond the limit: the readings are not static.
pub const NOT_STATIC_SHARE: f64 = 0.2;
/// Above this many rows the leverage terms (O(p/N)) are left out.
const LEVERAGE_ROWS: usize = 20_000;
/// A row whose leverage exceeds this cannot be checked: the fit rests on it alone, and
/// an error there is absorbed instead of showing in its residual.
pub const MAX_LEVERAGE: f64 = 0.9;

/// The test of every row: its largest residual in robust σ, and its leverage (the share
/// of its own reading the fit absorbs; the largest over the triads).
#[derive(Debug, Clone, Default)]
pub struct Tested {
    pub stats: Vec<Option<RowTest>>,
    /// Empty where the leverage terms were left out (above 20,000 rows: all about 0).
    pub leverage: Vec<f32>,
    /// The limit in robust σ for this file (see [`limit_for`]).
    pub limit: f64,
    triads: Vec<TriadTerms>,
}

/// What the test said of one row (the largest over what was tested).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RowTest {
    /// Residual in robust σ (a test statistic: single precision is plenty, and a million
    /// rows take 8 MB).
    pub sigma: f32,
    /// Which residual: a triad, or the dip of the pair.
    pub by: Suspect,
}

/// What flagged a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Suspect {
    Accelerometer,
    Magnetometer,
    Dip,
}

impl From<Sensor> for Suspect {
    fn from(s: Sensor) -> Self {
        match s {
            Sensor::Accelerometer => Suspect::Accelerometer,
            Sensor::Magnetometer => Suspect::Magnetometer,
        }
    }
}

impl std::fmt::Display for Suspect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Suspect::Accelerometer => "accelerometer",
            Suspect::Magnetometer => "magnetometer",
            Suspect::Dip => "dip",
        })
    }
}

/// A row left out of the fit (`excluded_rows[]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExcludedRow {
    pub line: usize,
    pub triad: Suspect,
    pub residual_sigma: f64,
}

/// Tests every row of `all` against a fit made on the rows `used` (ascending indices into
/// `all`): each row's largest residual in robust σ (none where its leverage is beyond
/// [`MAX_LEVERAGE`]).
pub fn test(fit: &Fit, all: &Samples, used: &[usize]) -> Tested {
    if used.len() > LEVERAGE_ROWS {
        return test_large(fit, all, used);
    }
    let n = all.len();
    let mut fitted = vec![u32::MAX; n];
    for (k, &i) in used.iter().enumerate() {
        fitted[i] = k as u32;
    }
    let expected = all.angles.as_ref().map(|a| Expected::new(a, fit.dip_used));
    let mut out = Tested { stats: vec![None; n], leverage: vec![0.0; n], limit: file_limit(fit, all), triads: vec![] };
    let mut corrected: Vec<Option<Vec<Vector3<f64>>>> = vec![None, None];
    for t in &fit.triads {
        let Some(raw) = all.triad(t.sensor) else { continue };
        let v = expected.as_ref().and_then(|e| (0..n).map(|i| e.of(t.sensor, i)).collect::<Option<Vec<_>>>());
        let tt = TriadTest::new(fit, t, raw, all.temp.as_deref(), used.len());
        let rows: Vec<Terms> = (0..n).map(|i| tt.terms(i, fitted[i], v.as_ref().map(|v| v[i]))).collect();
        let mut terms =
            TriadTerms { rows, unit: tt.prop.as_ref().map(|p| p.analysis.unit_cov.clone()), sigma: 1.0, floor: 1e-6 * tt.raw_scale() };
        let w: Vec<Option<DVector<f64>>> = (0..n).map(|i| terms.whitened(i)).collect();
        terms.sigma = robust_sigma(used.iter().filter_map(|&i| w[i].as_ref()).flat_map(|w| w.iter().copied()), terms.floor);
        for (i, wi) in w.iter().enumerate() {
            out.leverage[i] = out.leverage[i].max(terms.rows[i].leverage() as f32);
            if let Some(wi) = wi {
                merge(&mut out.stats[i], wi.norm() / terms.sigma, t.sensor.into());
            }
        }
        corrected[t.sensor as usize] = Some((0..n).map(|i| tt.corrected(i)).collect());
        out.triads.push(terms);
    }
    if let (None, [Some(g), Some(h)]) = (&expected, corrected.as_slice()) {
        let d: Vec<f64> = g.iter().zip(h).map(|(a, b)| dip(a, b).to_degrees()).collect();
        dip_test(&mut out, &d, used);
    }
    out
}

/// The limit for a file: a residual per triad per row (3 components with table angles,
/// else 1, and the dip of the pair).
fn file_limit(fit: &Fit, all: &Samples) -> f64 {
    let triads = fit.triads.len();
    let per_row = if all.angles.is_some() { triads } else { triads + (triads == 2) as usize };
    limit_for(all.len() * per_row, if all.angles.is_some() { 3 } else { 1 })
}

/// Without angles the pair's dip is a residual too: the row's dip minus the median.
fn dip_test(out: &mut Tested, d: &[f64], used: &[usize]) {
    let centre = median(used.iter().map(|&i| d[i]).collect());
    let sigma = robust_sigma(used.iter().map(|&i| d[i] - centre), 1e-6);
    for (i, di) in d.iter().enumerate() {
        merge(&mut out.stats[i], (di - centre).abs() / sigma, Suspect::Dip);
    }
}

/// [`test`] for many rows: the leverage terms are O(p/N) and left out, so each row's
/// residual is whitened by `D·Dᵀ` alone (`|A⁻¹·ρ|` with table angles, `ρ/|D|` for the
/// modulus); σ from at most ~100,000 rows; in blocks, nothing stored per row but the result.
fn test_large(fit: &Fit, all: &Samples, used: &[usize]) -> Tested {
    let n = all.len();
    let expected = all.angles.as_ref().map(|a| Expected::new(a, fit.dip_used));
    let mut out = Tested { stats: vec![None; n], leverage: vec![], limit: file_limit(fit, all), triads: vec![] };
    let mut dips: Option<Vec<f64>> = None;
    let testers: Vec<TriadTest> =
        fit.triads.iter().filter_map(|t| Some(TriadTest::new(fit, t, all.triad(t.sensor)?, all.temp.as_deref(), used.len()))).collect();
    for tt in &testers {
        let v = |i: usize| expected.as_ref().and_then(|e| e.of(tt.t.sensor, i));
        let stride = used.len().div_ceil(100_000).max(1);
        let sigma = robust_sigma(used.iter().step_by(stride).flat_map(|&i| tt.whitened_plain(i, v(i))), 1e-6 * tt.raw_scale());
        let norms = crate::blocks::fold(
            n,
            |rows| rows.map(|i| tt.whitened_plain(i, v(i)).iter().map(|x| x * x).sum::<f64>().sqrt() / sigma).collect::<Vec<f64>>(),
            |a, b| a.extend(b),
        )
        .unwrap_or_default();
        for (i, z) in norms.into_iter().enumerate() {
            merge(&mut out.stats[i], z, tt.t.sensor.into());
        }
    }
    if expected.is_none() && testers.len() == 2 {
        dips = Some((0..n).map(|i| dip(&testers[0].corrected(i), &testers[1].corrected(i)).to_degrees()).collect());
    }
    if let Some(d) = dips {
        dip_test(&mut out, &d, used);
    }
    out
}

impl Tested {
    /// Row `k` as a fit without it would test it, to first order (the largest over the
    /// triads; `None` without the leverage terms).
    fn left_out(&self, k: usize, used: &[usize]) -> Option<f64> {
        self.triads.iter().filter_map(|t| t.left_out(k, used)).reduce(f64::max)
    }
}

fn merge(slot: &mut Option<RowTest>, sigma: f64, by: Suspect) {
    let sigma = if sigma.is_finite() { sigma as f32 } else { f32::INFINITY };
    if slot.is_none_or(|r| sigma > r.sigma) {
        *slot = Some(RowTest { sigma, by });
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let k = v.len() / 2;
    v.select_nth_unstable_by(k, f64::total_cmp);
    v[k]
}

/// Robust standard deviation: 1.4826·MAD about the median, then the RMS of the values
/// within 3 of those σ (corrected for the truncation of a normal at ±3σ): as robust — a
/// value beyond 3σ does not enter — but with a few dozen residuals far less scattered
/// than the MAD (±14 % at 72 values, which would move a 5σ limit to 4.3σ now and then).
/// At least `floor`; from at most ~300,000 values.
fn robust_sigma(values: impl Iterator<Item = f64>, floor: f64) -> f64 {
    let all: Vec<f64> = values.collect();
    let stride = all.len().div_ceil(300_000).max(1);
    let v: Vec<f64> = all.iter().step_by(stride).copied().collect();
    let m = median(v.clone());
    let mad = (1.4826 * median(v.iter().map(|x| (x - m).abs()).collect())).max(floor);
    let (mut s2, mut n) = (0.0, 0.0);
    for x in v.iter().map(|x| x - m).filter(|x| x.abs() <= 3.0 * mad) {
        s2 += x * x;
        n += 1.0;
    }
    // E[x² | |x| ≤ 3σ] = σ²·(1 − 6φ(3)/(2Φ(3) − 1)) = 0.97333·σ²
    if n > 0.0 {
        (s2 / (n * 0.973_33)).sqrt().max(floor)
    } else {
        mad
    }
}

/// One row's residual and its derivatives (see [`TriadTest::terms`]).
#[derive(Debug, Clone)]
struct Terms {
    rho: DVector<f64>,
    d: DMatrix<f64>,
    c: Option<DMatrix<f64>>,
    l: Option<DMatrix<f64>>,
}

impl Terms {
    /// The covariance of ρ for unit noise: `(D + C·L)(D + C·L)ᵀ + C(U − L·Lᵀ)Cᵀ` for a row
    /// the fit used, `D·Dᵀ + C·U·Cᵀ` for another, `D·Dᵀ` without the leverage terms.
    fn var(&self, unit: Option<&DMatrix<f64>>) -> DMatrix<f64> {
        let dd = &self.d * self.d.transpose();
        match (&self.c, &self.l, unit) {
            (Some(c), Some(l), Some(u)) => {
                let own = &self.d + c * l;
                &own * own.transpose() + c * (u - l * l.transpose()) * c.transpose()
            }
            (Some(c), None, Some(u)) => dd + c * u * c.transpose(),
            _ => dd,
        }
    }
    /// The share of an error in the row's own reading the fit absorbs, `1 − ‖D + C·L‖/‖D‖`.
    fn leverage(&self) -> f64 {
        match (&self.c, &self.l) {
            (Some(c), Some(l)) => (1.0 - ((&self.d + c * l).norm() / self.d.norm())).clamp(0.0, 1.0),
            _ => 0.0,
        }
    }
}

/// One triad's test over the rows: their terms, the unit covariance and the robust σ.
#[derive(Debug, Clone)]
pub struct TriadTerms {
    rows: Vec<Terms>,
    unit: Option<DMatrix<f64>>,
    sigma: f64,
    floor: f64,
}

impl TriadTerms {
    fn whitened(&self, i: usize) -> Option<DVector<f64>> {
        let t = &self.rows[i];
        (t.leverage() <= MAX_LEVERAGE).then(|| whiten(&t.rho, &t.var(self.unit.as_ref())))
    }
    /// Row `k`'s residual as a fit without it would give it, to first order: the estimate
    /// moves by `−L_k·n_k` with `n_k` the reading error that explains `ρ_k`; every other
    /// row's residual moves with it, and so does the robust σ. In robust σ.
    fn left_out(&self, k: usize, used: &[usize]) -> Option<f64> {
        let (tk, u) = (&self.rows[k], self.unit.as_ref()?);
        let (c, l) = (tk.c.as_ref()?, tk.l.as_ref()?);
        let own = &tk.d + c * l;
        let n_k = own.transpose() * (&own * own.transpose()).try_inverse()? * &tk.rho;
        let shift = -(l * n_k);
        let moved = |t: &Terms| t.c.as_ref().map_or(t.rho.clone(), |c| &t.rho + c * &shift);
        let others = used.iter().filter(|&&j| j != k).filter(|&&j| self.rows[j].leverage() <= MAX_LEVERAGE);
        let w: Vec<f64> =
            others.flat_map(|&j| whiten(&moved(&self.rows[j]), &self.rows[j].var(Some(u))).iter().copied().collect::<Vec<_>>()).collect();
        let sigma = robust_sigma(w.into_iter(), self.floor);
        let var = &tk.d * tk.d.transpose() + c * (u - l * l.transpose()) * c.transpose();
        Some(whiten(&moved(tk), &var).norm() / sigma)
    }
}

/// One triad's residuals on any row of the file.
struct TriadTest<'a> {
    t: &'a Triad,
    raw: Vec<[f64; 3]>,
    x: Option<Vec<f64>>,
    rot: Matrix3<f64>,
    /// The influence of the fitted rows, where the leverage terms are kept.
    prop: Option<Propagation<'a>>,
}

impl<'a> TriadTest<'a> {
    fn new(fit: &'a Fit, t: &'a Triad, raw: &[[f64; 3]], temp: Option<&[f64]>, used: usize) -> Self {
        let x = fit.temps.as_ref().zip(temp).map(|(tp, temp)| temp.iter().map(|&v| tp.basis.x(v)).collect());
        let prop = (used <= LEVERAGE_ROWS).then(|| uncertainty::propagate(steps(fit, t)));
        TriadTest { t, raw: raw.iter().map(|r| t.axes.apply(r)).collect(), x, rot: t.cal.r_matrix(), prop }
    }
    fn p(&self, i: usize) -> [f64; 9] {
        self.t.poly(self.x.as_deref()).at(&self.t.sf.theta, i)
    }
    fn corrected(&self, i: usize) -> Vector3<f64> {
        self.rot * Vector3::from(ortho(&self.p(i), &self.raw[i]))
    }
    /// Mean |raw − b|: the field in raw units, for the floor of σ.
    fn raw_scale(&self) -> f64 {
        let b = Vector3::from(self.t.cal.b);
        self.raw.iter().map(|r| (Vector3::from(*r) - b).norm()).sum::<f64>() / self.raw.len().max(1) as f64
    }
    /// The row's residual whitened by `D·Dᵀ` alone (no leverage terms): `A⁻¹·ρ` with table
    /// angles (`v` the expected unit field), `ρ/|D|` for the modulus.
    fn whitened_plain(&self, i: usize, v: Option<Vector3<f64>>) -> Vec<f64> {
        let (p, r) = (self.p(i), self.raw[i]);
        let y = Vector3::from(ortho(&p, &r));
        let c = self.rot * y;
        let m = crate::model::TriadCal::from_sf(&p).m_matrix();
        match v {
            Some(v) => {
                let rho = c - v * self.t.field;
                // A = R·M: A⁻¹·ρ = M⁻¹·Rᵀ·ρ, M upper triangular
                let w = m.solve_upper_triangular(&(self.rot.transpose() * rho)).unwrap_or(rho);
                vec![w.x, w.y, w.z]
            }
            None => {
                let u = c / c.norm().max(1e-300);
                let d = (self.rot * m).transpose() * u;
                vec![(c.norm() - self.t.field) / d.norm().max(1e-300)]
            }
        }
    }
    /// The row's residual ρ with what its test needs: D = ∂ρ/∂r and, where the leverage
    /// terms are kept, C = ∂ρ/∂θ and (a row the fit used, `fitted` its index there) its
    /// influence L. `v`: the expected unit field (table angles), else the modulus residual.
    fn terms(&self, i: usize, fitted: u32, v: Option<Vector3<f64>>) -> Terms {
        let (p, r) = (self.p(i), self.raw[i]);
        let c = self.rot * Vector3::from(ortho(&p, &r));
        let a = self.rot * crate::model::TriadCal::from_sf(&p).m_matrix(); // ∂c/∂r
        let (rho, d): (DVector<f64>, DMatrix<f64>) = match v {
            Some(v) => (DVector::from_column_slice((c - v * self.t.field).as_slice()), DMatrix::from_fn(3, 3, |k, l| a[(k, l)])),
            None => {
                let u = c / c.norm().max(1e-300);
                (DVector::from_element(1, c.norm() - self.t.field), DMatrix::from_row_slice(1, 3, (u.transpose() * a).as_slice()))
            }
        };
        let Some(prop) = &self.prop else { return Terms { rho, d, c: None, l: None } };
        let cj = self.jacobian(i, &p, &r, v.is_none().then_some(c));
        let l = (fitted != u32::MAX).then(|| prop.influence(fitted as usize));
        Terms { rho, d, c: Some(cj), l }
    }
    /// `∂ρ/∂θ` over the fit's coefficients and the three angles: the corrected reading's
    /// derivatives by dual numbers of the residual code, projected on `c` for the modulus.
    fn jacobian(&self, i: usize, p: &[f64; 9], r: &[f64; 3], modulus_of: Option<Vector3<f64>>) -> DMatrix<f64> {
        let cal = &self.t.cal;
        let vars: [Dual<12>; 12] = std::array::from_fn(|k| Dual::var(if k < 9 { p[k] } else { [cal.phi, cal.theta, cal.psi][k - 9] }, k));
        let pd: [Dual<12>; 9] = std::array::from_fn(|k| vars[k]);
        let c = x_align(vars[11], &z_align(vars[9], vars[10], &ortho(&pd, &r.map(Dual::from))));
        let poly = self.t.poly(self.x.as_deref());
        let (q, w) = (poly.len(), poly.width());
        let xi = poly.x(i);
        let row = |dc: [f64; 12]| -> Vec<f64> {
            let mut out = vec![0.0; q + 3];
            for a in 0..9 {
                let mut xs = 1.0;
                for j in 0..w {
                    out[a * w + j] = dc[a] * xs;
                    xs *= xi;
                }
            }
            out[q..].copy_from_slice(&dc[9..]);
            out
        };
        let rows: Vec<Vec<f64>> = c.iter().map(|ck| row(ck.eps)).collect();
        match modulus_of {
            Some(c) => {
                let u = c / c.norm().max(1e-300);
                DMatrix::from_fn(1, q + 3, |_, k| u.x * rows[0][k] + u.y * rows[1][k] + u.z * rows[2][k])
            }
            None => DMatrix::from_fn(3, q + 3, |j, k| rows[j][k]),
        }
    }
}

/// `L⁻¹·ρ` with `S = L·Lᵀ` (Cholesky); `ρ` unchanged when S is not positive definite.
fn whiten(rho: &DVector<f64>, s: &DMatrix<f64>) -> DVector<f64> {
    match s.clone().cholesky() {
        Some(ch) => ch.l().solve_lower_triangular(rho).unwrap_or_else(|| rho.clone()),
        None => rho.clone(),
    }
}

/// The uncertainty inputs of one triad of a fit.
fn steps<'a>(fit: &'a Fit, t: &'a Triad) -> uncertainty::Steps<'a> {
    let groups: &'a [RollGroup] = &fit.groups;
    uncertainty::Steps {
        raw: &t.raw,
        field: t.field,
        poly: t.poly(fit.x()),
        theta: &t.sf.theta,
        jtj_inv: &t.sf.jtj_inv,
        za: if t.za_ok { Some((groups, t.cal.phi, t.cal.theta)) } else { None },
        xa: t.xa.as_ref().map(|(u, tf)| (u.as_slice(), tf.as_slice(), t.cal.psi)),
    }
}

/// Keep suspected gross errors in the fit (`--outliers keep`) or leave them out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OutlierMode {
    #[default]
    Exclude,
    Keep,
}

/// What the gross-error test did.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// Per row of the file: its largest residual in robust σ against the final fit, and
    /// its leverage.
    pub tested: Tested,
    /// Rows left out of the fit.
    pub excluded: Vec<ExcludedRow>,
    pub warnings: Vec<Warning>,
}

impl Outcome {
    /// Whether row `i` was left out.
    pub fn mask(&self, lines: &[usize]) -> Vec<bool> {
        if self.excluded.is_empty() {
            return vec![];
        }
        let out: std::collections::HashSet<usize> = self.excluded.iter().map(|e| e.line).collect();
        lines.iter().map(|l| out.contains(l)).collect()
    }
}

/// Rows beyond the limit, ascending.
fn beyond(tested: &Tested) -> Vec<usize> {
    tested.stats.iter().enumerate().filter(|(_, t)| t.is_some_and(|t| f64::from(t.sigma) > tested.limit)).map(|(i, _)| i).collect()
}

/// The rows to leave out next: those beyond the limit within a factor 2 of the worst. A
/// large error also pulls the fit away from good rows, which then look bad too; they come
/// back once the worst is out. Errors of like size go together (a million rows need not
/// be refitted once per bumped reading).
fn worst_of(tested: &Tested, rows: &[usize]) -> Vec<usize> {
    let top = rows.iter().filter_map(|&i| tested.stats[i]).map(|t| f64::from(t.sigma)).fold(0.0, f64::max);
    rows.iter().copied().filter(|&i| tested.stats[i].is_some_and(|t| f64::from(t.sigma) >= (0.5 * top).max(tested.limit))).collect()
}

/// The steps of docs/MODEL.md §3.1–3.5 on some rows.
pub fn fit_steps<'a>(s: Cow<'a, Samples>, o: &'a Options) -> Result<Fit<'a>> {
    let mut fit = Fit::sensor_frames(s, o)?;
    fit.align_z()?;
    fit.align_x();
    super::relative::check_and_align(&mut fit);
    super::axis_check::check(&mut fit);
    Ok(fit)
}

fn rows_of(excluded: &[usize], n: usize) -> Vec<usize> {
    let mut out = vec![true; n];
    for &i in excluded {
        out[i] = false;
    }
    (0..n).filter(|&i| out[i]).collect()
}

/// Up to this many rows, the candidates are ranked by a leave-one-out test (see
/// [`TriadTerms::left_out`]): a large error in a small file pulls the whole fit, and the
/// robust σ, towards it, and shows fully only once its row is left out.
const TRY_WORST_ROWS: usize = 1000;
/// Candidates looked at by the leave-one-out test.
const CANDIDATES: usize = 5;

/// The next rows to leave out, and whether the plain test already flagged them.
fn candidates(tested: &Tested, used: &[usize], n: usize) -> Option<(Vec<usize>, bool)> {
    let stat = |i: usize| tested.stats[i].map_or(0.0, |t| f64::from(t.sigma));
    let suspects: Vec<usize> = used.iter().copied().filter(|&i| stat(i) > tested.limit).collect();
    if n > TRY_WORST_ROWS || tested.triads.iter().all(|t| t.unit.is_none()) {
        return (!suspects.is_empty()).then(|| (worst_of(tested, &suspects), true));
    }
    let mut top: Vec<usize> = used.iter().copied().filter(|&i| tested.stats[i].is_some()).collect();
    top.sort_by(|&a, &b| stat(b).total_cmp(&stat(a)));
    top.truncate(CANDIDATES);
    let score = |i: usize| tested.left_out(i, used).unwrap_or(0.0).max(stat(i));
    let best = top.into_iter().max_by(|&a, &b| score(a).total_cmp(&score(b)))?;
    // close calls are settled by a real refit
    (score(best) > 0.8 * tested.limit).then(|| (vec![best], stat(best) > tested.limit))
}

/// What the search found: the rows to leave out, the fit and the test without them, and
/// a row that could not be left out too.
type Found<'a> = (Vec<usize>, Fit<'a>, Tested, Option<Warning>);

/// Finds the gross errors: fits, tests every row, and refits without the worst suspects
/// until the fit without them finds none among the rows it uses; a row stays out only if
/// the fit without it puts it beyond the limit. Returns the rows to leave out with the
/// fit and the test without them, or why nothing is left out.
fn search<'a>(s: &'a Samples, o: &'a Options, tested0: &Tested) -> std::result::Result<Option<Found<'a>>, Warning> {
    let n = s.len();
    let lines = |rows: &[usize]| rows.iter().map(|&i| s.lines[i]).collect::<Vec<_>>();
    let (mut excluded, mut found): (Vec<usize>, Option<(Fit, Tested)>) = (Vec::new(), None);
    let mut failed = None;
    for _ in 0..n {
        let tested = found.as_ref().map_or(tested0, |f| &f.1);
        let Some((next, flagged)) = candidates(tested, &rows_of(&excluded, n), n) else { break };
        let mut out = excluded.clone();
        out.extend(&next);
        out.sort_unstable();
        if out.len() as f64 > NOT_STATIC_SHARE * n as f64 {
            if !flagged {
                break;
            }
            return Err(Warning::NotStatic { rows_beyond: out.len(), rows: n, limit_sigma: tested.limit });
        }
        let used = rows_of(&out, n);
        let refit = match fit_steps(Cow::Owned(s.subset(&used)), o) {
            Ok(f) => f,
            Err(_) if !flagged => break,
            Err(e) => {
                let w = Warning::ExclusionFailed { lines: lines(&next), reason: e.to_string() };
                if found.is_none() {
                    return Err(w);
                }
                failed = Some(w); // keep what was found, say what could not go
                break;
            }
        };
        // a row the fit cannot do without (leaving it out makes a sensor frame nearly
        // unobservable) is not tested by leaving it out: its prediction means nothing
        if refit.triads.iter().any(|t| !t.sf.weak.is_empty()) {
            if flagged {
                failed = Some(Warning::ExclusionFailed {
                    lines: lines(&next),
                    reason: "without it a sensor frame is nearly unobservable".into(),
                });
            }
            break;
        }
        let retested = test(&refit, s, &used);
        if next.iter().all(|&i| retested.stats[i].is_none_or(|t| f64::from(t.sigma) <= retested.limit)) {
            break; // predicted by the fit without them, they are fine
        }
        excluded = out;
        found = Some((refit, retested));
    }
    Ok(found.map(|(f, t)| (excluded, f, t, failed)))
}

/// Fits, finds the gross errors ([`search`]) and refits without them — unless the user
/// keeps them, or so many rows fail that the readings cannot have been static (more than
/// 20 % would have to go).
pub fn fit_robust<'a>(s: &'a Samples, o: &'a Options) -> Result<(Fit<'a>, Outcome)> {
    let n = s.len();
    let all: Vec<usize> = (0..n).collect();
    let fit0 = fit_steps(Cow::Borrowed(s), o)?;
    let tested0 = test(&fit0, s, &all);
    let lines = |rows: &[usize]| rows.iter().map(|&i| s.lines[i]).collect::<Vec<_>>();
    let untestable: Vec<usize> = (0..n).filter(|&i| tested0.leverage.get(i).is_some_and(|&h| f64::from(h) > MAX_LEVERAGE)).collect();
    let mut outcome = Outcome { tested: tested0.clone(), ..Default::default() };
    if !untestable.is_empty() {
        outcome.warnings.push(Warning::Untestable { lines: lines(&untestable), max_leverage: MAX_LEVERAGE });
    }
    // most rows beyond the limit: not a few bumps (those are searched for below)
    if beyond(&tested0).len() as f64 > 0.5 * n as f64 {
        outcome.warnings.push(Warning::NotStatic { rows_beyond: beyond(&tested0).len(), rows: n, limit_sigma: tested0.limit });
        return Ok((fit0, outcome));
    }
    // a nearly unobservable fit cannot tell a bad reading from a weak direction: its
    // suspects are named, not left out
    if fit0.triads.iter().any(|t| !t.sf.weak.is_empty()) {
        let suspects = beyond(&tested0);
        if !suspects.is_empty() {
            outcome.warnings.push(Warning::GrossErrorsKept { lines: lines(&suspects), limit_sigma: tested0.limit });
        }
        return Ok((fit0, outcome));
    }
    let (excluded, fit, tested) = match search(s, o, &tested0) {
        Ok(Some((excluded, fit, tested, failed))) => {
            outcome.warnings.extend(failed);
            (excluded, fit, tested)
        }
        Ok(None) => return Ok((fit0, outcome)),
        Err(w) => {
            outcome.warnings.push(w);
            return Ok((fit0, outcome));
        }
    };
    if o.outliers == OutlierMode::Keep {
        outcome.warnings.push(Warning::GrossErrorsKept { lines: lines(&excluded), limit_sigma: tested.limit });
        outcome.tested = tested; // each row against the fit without the suspects
        return Ok((fit0, outcome));
    }
    for &i in &excluded {
        let t = tested.stats[i].unwrap_or(RowTest { sigma: f32::NAN, by: Suspect::Dip });
        outcome.excluded.push(ExcludedRow { line: s.lines[i], triad: t.by, residual_sigma: f64::from(t.sigma) });
    }
    outcome.tested = tested;
    Ok((fit, outcome))
}
