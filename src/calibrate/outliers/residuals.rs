//! Step 1 of the gross-error test: every row's residual studentized (docs/MODEL.md §3.8),
//! in robust σ: its derivatives, the covariance that whitens it, the row's leverage, the
//! robust σ. The residuals do not depend on the limit they are held to ([`super::limit`]).

use super::terms::{Terms, TriadTerms};
use super::{RowTest, Suspect, LEVERAGE_ROWS};
use crate::base::axes::AxisMap;
use crate::base::dual::Dual;
use crate::base::geometry::dip;
use crate::base::model::{ortho, x_align, z_align};
use crate::base::samples::Samples;
use crate::base::stats::{median, robust_sigma, robust_sigma_mean};
use crate::calibrate::expected::Expected;
use crate::calibrate::fit::Fit;
use crate::calibrate::triad::Triad;
use crate::calibrate::uncertainty::Propagation;
use nalgebra::{Matrix3, Vector3};
use std::borrow::Cow;

/// Below this many rows a fit on some rows is tested in its own noise estimate σ̂ (§3.6),
/// whose distribution is known where a robust σ of few residuals is not; from this many on,
/// in the robust σ, which many bad rows in the fit (a hand-moved module's) cannot inflate,
/// and which is as good as σ̂ there (§3.8).
const NOISE_SCALE_ROWS: usize = 200;

/// Every row's residual in robust σ, and its leverage.
#[derive(Debug, Clone, Default)]
pub struct Residuals {
    /// Each row's largest residual in robust σ and what it is (none where not tested).
    pub stats: Vec<Option<RowTest>>,
    /// Empty where the leverage terms were left out (above 20,000 rows: all about 0).
    pub leverage: Vec<f32>,
    /// Each triad's terms, for the leave-one-out test (none without the leverage terms).
    pub triads: Vec<TriadTerms>,
    /// For a fit on some rows: the degrees of freedom of its least-squares scale (the
    /// fewest over the triads), which every residual is divided by.
    pub dof: Option<f64>,
}

/// The residuals of every row of `all` against a fit made on the rows `used` (ascending
/// indices into `all`; `None`: all of them): with the leverage terms up to 20,000 rows
/// fitted, whitened by `D·Dᵀ` alone above.
pub fn studentized(fit: &Fit, all: &Samples, used: Option<&[usize]>) -> Residuals {
    let every: Vec<usize>;
    let (used, some) = match used {
        Some(u) => (u, u.len() < NOISE_SCALE_ROWS),
        None if all.len() > LEVERAGE_ROWS => return plain(fit, all, &Used::All(all.len())),
        None => {
            every = (0..all.len()).collect();
            (&every[..], false)
        }
    };
    if used.len() > LEVERAGE_ROWS {
        return plain(fit, all, &Used::Rows(used));
    }
    with_leverage(fit, all, used, some)
}

/// [`studentized`] with the leverage terms; `some`: the fit left rows out (and has fewer
/// than [`NOISE_SCALE_ROWS`]), and is tested in its own noise estimate σ̂ (§3.8) — the
/// rows it left out are then tested as the fit without them predicts them, in a scale they
/// took no part in.
fn with_leverage(fit: &Fit, all: &Samples, used: &[usize], some: bool) -> Residuals {
    let n = all.len();
    let mut fitted = vec![u32::MAX; n];
    for (k, &i) in used.iter().enumerate() {
        fitted[i] = k as u32;
    }
    let mut own = None;
    let expected = expected_for(fit, all, &mut own);
    let mut out = Residuals { stats: vec![None; n], leverage: vec![0.0; n], triads: vec![], dof: None };
    let mut corrected: Vec<Option<Vec<Vector3<f64>>>> = vec![None, None];
    // each triad on its own (natively at the same time), then merged in order
    let one = |t: &Triad| {
        let raw = all.triad(t.sensor)?;
        let v = expected.and_then(|e| (0..n).map(|i| e.of(t.sensor, i)).collect::<Option<Vec<_>>>());
        let tt = TriadTest::new(fit, t, raw, all.temp.as_deref(), used.len());
        let rows: Vec<Terms> = (0..n).map(|i| tt.terms(i, fitted[i], v.as_ref().map(|v| v[i]))).collect();
        let mut terms = TriadTerms::new(rows, tt.prop.as_ref().map(|p| &p.analysis.unit_cov), 1e-6 * tt.raw_scale());
        let w: Vec<Option<Vector3<f64>>> = (0..n).map(|i| terms.whitened(i)).collect();
        let k = |i: usize| terms.rows[i].k;
        // the fit's own noise estimate (§3.6): each step's residual sum of squares over its
        // expected value, on the degrees of freedom it counts
        let least_squares = tt
            .prop
            .filter(|p| some && p.analysis.sigma2.is_finite() && p.analysis.sigma2 > 0.0 && p.analysis.dof > 0.0)
            .map(|p| (p.analysis.sigma2.sqrt().max(terms.floor), p.analysis.dof));
        let robust =
            robust_sigma(used.iter().filter_map(|&i| Some((w[i]?, k(i)))).flat_map(|(w, k)| (0..k).map(move |c| w[c])), terms.floor);
        // never below the spread the residuals themselves show (the robust σ, its small-sample
        // bias taken out): where they carry what the steps' residuals do not — a residual
        // per orientation — that is the scale a row must stand out from
        let components = used.iter().filter(|&&i| w[i].is_some()).map(|&i| k(i)).sum();
        terms.sigma = match least_squares {
            Some((sigma, _)) => sigma.max(robust / robust_sigma_mean(components)),
            None => robust,
        };
        let dof = least_squares.map(|(_, dof)| dof);
        let norms: Vec<Option<f64>> = w.iter().map(|wi| wi.map(|wi| wi.norm() / terms.sigma)).collect();
        Some((t.sensor, terms, norms, (0..n).map(|i| tt.corrected(i)).collect::<Vec<_>>(), dof))
    };
    for (sensor, terms, norms, c, dof) in crate::base::blocks::each_of(n, &fit.triads, one).into_iter().flatten() {
        if let Some(dof) = dof {
            out.dof = Some(out.dof.map_or(dof, |d: f64| d.min(dof)));
        }
        for (i, z) in norms.into_iter().enumerate() {
            out.leverage[i] = out.leverage[i].max(terms.rows[i].leverage() as f32);
            if let Some(z) = z {
                merge(&mut out.stats[i], z, sensor.into());
            }
        }
        corrected[sensor as usize] = Some(c);
        out.triads.push(terms);
    }
    if let (None, [Some(g), Some(h)]) = (&expected, corrected.as_slice()) {
        let d: Vec<f64> = g.iter().zip(h).map(|(a, b)| dip(a, b).to_degrees()).collect();
        dip_residuals(&mut out, &d, &Used::Rows(used));
    }
    out
}

/// The expected fields of `all`'s rows: the fit's own where `all` is the fit's file (then
/// they are the same), else computed into `own`.
fn expected_for<'a>(fit: &'a Fit, all: &Samples, own: &'a mut Option<Expected>) -> Option<&'a Expected> {
    if std::ptr::eq(all, fit.samples.as_ref()) {
        return fit.expected.as_ref();
    }
    *own = all.angles.as_ref().map(|a| Expected::new(a, fit.dip_used));
    own.as_ref()
}

/// The rows a fit used: all of the file's, or some.
enum Used<'a> {
    All(usize),
    Rows(&'a [usize]),
}

impl Used<'_> {
    fn len(&self) -> usize {
        match self {
            Used::All(n) => *n,
            Used::Rows(r) => r.len(),
        }
    }
    /// The `k`-th row used.
    fn at(&self, k: usize) -> usize {
        match self {
            Used::All(_) => k,
            Used::Rows(r) => r[k],
        }
    }
    /// Every `stride`-th row used.
    fn every(&self, stride: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).step_by(stride).map(|k| self.at(k))
    }
}

/// Without angles the pair's dip is a residual too: the row's dip minus the median.
fn dip_residuals(out: &mut Residuals, d: &[f64], used: &Used) {
    let centre = median(used.every(1).map(|i| d[i]).collect()).unwrap_or(0.0);
    let sigma = robust_sigma(used.every(1).map(|i| d[i] - centre), 1e-6);
    for (i, di) in d.iter().enumerate() {
        merge(&mut out.stats[i], (di - centre).abs() / sigma, Suspect::Dip);
    }
}

/// [`studentized`] for many rows: the leverage terms are O(p/N) and left out, so each
/// row's residual is whitened by `D·Dᵀ` alone (`|A⁻¹·ρ|` with table angles, `ρ/|D|` for
/// the modulus); σ from at most ~100,000 rows; in blocks, nothing stored per row but the result.
fn plain(fit: &Fit, all: &Samples, used: &Used) -> Residuals {
    let n = all.len();
    let mut own = None;
    let expected = expected_for(fit, all, &mut own);
    let mut out = Residuals { stats: vec![None; n], leverage: vec![], triads: vec![], dof: None };
    let mut dips: Option<Vec<f64>> = None;
    let testers: Vec<TriadTest> =
        fit.triads.iter().filter_map(|t| Some(TriadTest::new(fit, t, all.triad(t.sensor)?, all.temp.as_deref(), used.len()))).collect();
    // each triad on its own (natively at the same time), then merged in order
    let one = |tt: &TriadTest| {
        let v = |i: usize| expected.and_then(|e| e.of(tt.t.sensor, i));
        let stride = used.len().div_ceil(100_000).max(1);
        let sigma = robust_sigma(
            used.every(stride).flat_map(|i| {
                let (w, k) = tt.whitened_plain(i, v(i));
                w.into_iter().take(k)
            }),
            1e-6 * tt.raw_scale(),
        );
        // in single precision, as the result keeps them
        let norms = crate::base::blocks::results(n, |rows| {
            rows.map(|i| {
                let (w, k) = tt.whitened_plain(i, v(i));
                (w[..k].iter().map(|x| x * x).sum::<f64>().sqrt() / sigma) as f32
            })
            .collect::<Vec<f32>>()
        });
        (tt.t.sensor, norms)
    };
    for (sensor, norms) in crate::base::blocks::each_of(n, &testers, one) {
        for (i, z) in norms.into_iter().flatten().enumerate() {
            merge(&mut out.stats[i], z.into(), sensor.into());
        }
    }
    if expected.is_none() && testers.len() == 2 {
        dips = Some((0..n).map(|i| dip(&testers[0].corrected(i), &testers[1].corrected(i)).to_degrees()).collect());
    }
    if let Some(d) = dips {
        dip_residuals(&mut out, &d, used);
    }
    out
}

fn merge(slot: &mut Option<RowTest>, sigma: f64, by: Suspect) {
    let sigma = if sigma.is_finite() { sigma as f32 } else { f32::INFINITY };
    if slot.is_none_or(|r| sigma > r.sigma) {
        *slot = Some(RowTest { sigma, by });
    }
}

/// One triad's residuals on any row of the file.
struct TriadTest<'a> {
    t: &'a Triad<'a>,
    /// The file's readings with the triad's axis mapping (borrowed where it is the identity).
    raw: Cow<'a, [[f64; 3]]>,
    x: Option<Vec<f64>>,
    rot: Matrix3<f64>,
    /// The influence of the fitted rows, where the leverage terms are kept.
    prop: Option<&'a Propagation>,
}

impl<'a> TriadTest<'a> {
    fn new(fit: &'a Fit, t: &'a Triad<'a>, raw: &'a [[f64; 3]], temp: Option<&[f64]>, used: usize) -> Self {
        let x = fit.temps.as_ref().zip(temp).map(|(tp, temp)| temp.iter().map(|&v| tp.basis.x(v)).collect());
        let prop = (used <= LEVERAGE_ROWS).then(|| fit.propagation(t));
        let raw = if t.axes == AxisMap::IDENTITY { Cow::Borrowed(raw) } else { Cow::Owned(raw.iter().map(|r| t.axes.apply(r)).collect()) };
        TriadTest { t, raw, x, rot: t.cal.r_matrix(), prop }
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
    /// Its components: the first 3 (table angles) or 1 (the modulus).
    fn whitened_plain(&self, i: usize, v: Option<Vector3<f64>>) -> ([f64; 3], usize) {
        let (p, r) = (self.p(i), self.raw[i]);
        let y = Vector3::from(ortho(&p, &r));
        let c = self.rot * y;
        let m = crate::base::model::TriadCal::from_sf(&p).m_matrix();
        match v {
            Some(v) => {
                let rho = c - v * self.t.field;
                // A = R·M: A⁻¹·ρ = M⁻¹·Rᵀ·ρ, M upper triangular
                let w = m.solve_upper_triangular(&(self.rot.transpose() * rho)).unwrap_or(rho);
                ([w.x, w.y, w.z], 3)
            }
            None => {
                let u = c / c.norm().max(1e-300);
                let d = (self.rot * m).transpose() * u;
                ([(c.norm() - self.t.field) / d.norm().max(1e-300), 0.0, 0.0], 1)
            }
        }
    }
    /// The row's residual ρ with what its test needs: D = ∂ρ/∂r and, where the leverage
    /// terms are kept, C = ∂ρ/∂θ and (a row the fit used, `fitted` its index there) its
    /// influence L. `v`: the expected unit field (table angles), else the modulus residual.
    fn terms(&self, i: usize, fitted: u32, v: Option<Vector3<f64>>) -> Terms {
        let (p, r) = (self.p(i), self.raw[i]);
        let c = self.rot * Vector3::from(ortho(&p, &r));
        let a = self.rot * crate::base::model::TriadCal::from_sf(&p).m_matrix(); // ∂c/∂r
        let (k, rho, d) = match v {
            Some(v) => (3, c - v * self.t.field, a),
            None => {
                let u = c / c.norm().max(1e-300);
                let du = u.transpose() * a;
                (1, Vector3::new(c.norm() - self.t.field, 0.0, 0.0), Matrix3::from_fn(|k, l| if k == 0 { du[l] } else { 0.0 }))
            }
        };
        let Some(prop) = &self.prop else { return Terms::new(k, rho, d, vec![], None) };
        let cj = self.jacobian(i, &p, &r, v.is_none().then_some(c));
        let l = (fitted != u32::MAX).then(|| prop.influence(fitted as usize).cloned()).flatten();
        Terms::new(k, rho, d, cj, l)
    }
    /// `∂ρ/∂θ` over the fit's coefficients and the three angles, row after row: the
    /// corrected reading's derivatives by dual numbers of the residual code, projected on
    /// `c` for the modulus.
    fn jacobian(&self, i: usize, p: &[f64; 9], r: &[f64; 3], modulus_of: Option<Vector3<f64>>) -> Vec<f64> {
        let cal = &self.t.cal;
        let vars: [Dual<12>; 12] = std::array::from_fn(|k| Dual::var(if k < 9 { p[k] } else { [cal.phi, cal.theta, cal.psi][k - 9] }, k));
        let pd: [Dual<12>; 9] = std::array::from_fn(|k| vars[k]);
        let c = x_align(vars[11], &z_align(vars[9], vars[10], &ortho(&pd, &r.map(Dual::from))));
        let poly = self.t.poly(self.x.as_deref());
        let q = poly.len();
        let mut rows = vec![0.0; 3 * (q + 3)];
        for (out, ck) in rows.chunks_exact_mut(q + 3).zip(&c) {
            poly.spread(&std::array::from_fn(|a| ck.eps[a]), poly.x(i), out);
            out[q..].copy_from_slice(&ck.eps[9..]);
        }
        match modulus_of {
            Some(c) => {
                let u = c / c.norm().max(1e-300);
                let (r0, rest) = rows.split_at(q + 3);
                let (r1, r2) = rest.split_at(q + 3);
                (0..q + 3).map(|k| u.x * r0[k] + u.y * r1[k] + u.z * r2[k]).collect()
            }
            None => rows,
        }
    }
}
