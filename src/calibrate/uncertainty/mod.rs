//! Linearized uncertainty of the three-step estimator (docs/MODEL.md §3.6).
//!
//! Each step's estimate solves its own least-squares problem on the same readings, so
//! a reading error δr_i moves the sensor-frame coefficients, and through them (and
//! directly) the alignment angles. With the Gauss–Newton sensitivities of each step,
//! `δθ = Σ_i L_i δr_i` and, for isotropic reading noise σ² per component,
//! `Cov = σ² Σ_i L_i L_iᵀ`. Each `L_i = P·m_i`: P is the same for every row (the steps'
//! normal matrices and couplings) and m_i stacks the row's own terms
//! `[J_i d_iᵀ; J̃_i d_za,iᵀ; w_ψ,i d_xa,iᵀ]`, so `Cov = P (Σ_i m_i m_iᵀ) Pᵀ` takes one pass
//! over the rows. The reading noise is pooled over all steps' residuals, each divided by
//! its expected sum of squares under the same linearization.
//!
//! Parameter order: the sensor-frame coefficients ([`Poly`] order), then φ, θ, ψ. The
//! derivatives are the exact ones of [`crate::base::model`] (checked against its dual numbers).

mod sums;

use super::expected::Expected;
use super::rolls::RollGroup;
use crate::base::blocks;
use crate::base::information::Poly;
use crate::base::model::{ortho, sf_residual_grad, through_ortho, xa_residual_grad, za_residual_grad, Angles};
use crate::base::params::Sensor;
use nalgebra::{DMatrix, DVector};
use sums::Sums;

/// What the steps estimated, for the propagation.
#[derive(Clone, Copy)]
pub struct Steps<'a> {
    pub raw: &'a [[f64; 3]],
    pub field: f64,
    pub poly: Poly<'a>,
    pub theta: &'a [f64],
    /// `(JᵀJ)⁻¹` of step 1.
    pub jtj_inv: &'a DMatrix<f64>,
    /// Roll groups and (φ, θ), if step 2 ran.
    pub za: Option<(&'a [RollGroup], f64, f64)>,
    /// Step 3, if it ran.
    pub xa: Option<XaInputs<'a>>,
}

/// What step 3 used: its rows, the expected tool faces, and ψ.
#[derive(Clone, Copy)]
pub struct XaInputs<'a> {
    pub used: &'a [bool],
    pub toolface: ToolFaces<'a>,
    pub psi: f64,
}

/// The tool face (radians) each row should show.
#[derive(Clone, Copy)]
pub enum ToolFaces<'a> {
    /// One per row.
    Rows(&'a [f64]),
    /// From the rows' table angles, for a sensor.
    Table(&'a Expected, Sensor),
}

impl ToolFaces<'_> {
    /// Its sine and cosine (the table's are computed once per orientation).
    fn sin_cos(&self, i: usize) -> (f64, f64) {
        match self {
            ToolFaces::Rows(t) => (t[i].sin(), t[i].cos()),
            ToolFaces::Table(x, sensor) => x.toolface(*sensor, i).map_or((0.0, 1.0), |t| (t[1], t[2])),
        }
    }
}

/// Covariance and noise estimate of the three-step estimator.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// `Σ L_i L_iᵀ`: the covariance for unit reading noise (angles in radians).
    pub unit_cov: DMatrix<f64>,
    /// Pooled reading noise σ̂² per component (raw units), NaN without redundancy.
    pub sigma2: f64,
    /// Degrees of freedom behind σ̂² (expected residual sum of squares / σ² per step,
    /// in units of each step's mean |∂e/∂r|²).
    pub dof: f64,
}

/// The derivatives of one row, for every step it takes part in.
struct Row {
    /// Step 1: residual, gradient in the nine parameters, ∂e/∂r.
    e: f64,
    g: [f64; 9],
    d: [f64; 3],
    /// Powers of the temperature coordinate, 1, x, x², x³.
    pw: [f64; 4],
    za: Option<ZaRow>,
    xa: Option<XaRow>,
}

/// Step 2 (a row in a roll group): centred residual, centred ∂/∂(φ, θ), ∂/∂p, ∂/∂r, group size.
type ZaRow = (f64, [f64; 2], [f64; 9], [f64; 3], usize);
/// Step 3 (a row used): residual, ∂/∂ψ, ∂/∂(φ, θ), ∂/∂p, ∂/∂r.
type XaRow = (f64, f64, [f64; 2], [f64; 9], [f64; 3]);

/// Per roll group: mean residual and mean ∂/∂(φ, θ) of step 2, and the mean gradient in
/// the coefficients (for the centred residual's expected sum of squares).
struct GroupMeans {
    of_row: Vec<u32>,
    e: Vec<f64>,
    j: Vec<[f64; 2]>,
    c: Vec<DVector<f64>>,
    n: Vec<usize>,
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

struct Ctx<'a> {
    s: Steps<'a>,
    /// φ, θ (0 without step 2) and ψ (0 without step 3).
    angles: Angles,
    groups: Option<GroupMeans>,
    q: usize,
}

impl Ctx<'_> {
    fn row(&self, i: usize) -> Row {
        let s = self.s;
        let r = &s.raw[i];
        let p = s.poly.at(s.theta, i);
        let x = s.poly.x(i);
        let pw = [1.0, x, x * x, x * x * x];
        let (e, g, d) = sf_residual_grad(&p, r, s.field);
        let u = [r[0] - p[6], r[1] - p[7], r[2] - p[8]];
        let c = ortho(&p, r);
        let za = match (&self.groups, s.za) {
            (Some(gm), Some(_)) if gm.of_row[i] != u32::MAX => {
                let k = gm.of_row[i] as usize;
                let (z, jz, wc) = za_residual_grad(&self.angles, &c);
                let (zp, zr) = through_ortho(&p, &u, &wc);
                Some((z - gm.e[k], [jz[0] - gm.j[k][0], jz[1] - gm.j[k][1]], zp, zr, gm.n[k]))
            }
            _ => None,
        };
        let xa = match s.xa {
            Some(x) if x.used[i] => {
                let (w, wpsi, wa, wc) = xa_residual_grad(&self.angles, &c, x.toolface.sin_cos(i));
                let (wp, wr) = through_ortho(&p, &u, &wc);
                Some((w, wpsi, wa, wp, wr))
            }
            _ => None,
        };
        Row { e, g, d, pw, za, xa }
    }

    /// `L = P·m_i` of a row. m_i's columns combine `J ⊗ powers` and the three angle unit
    /// vectors, so `P·m_i = (P·(J ⊗ powers))·dᵀ` plus P's last three columns times the
    /// angle terms: one product per row.
    fn influence(&self, p: &DMatrix<f64>, row: &Row) -> DMatrix<f64> {
        let (q, w) = (self.q, self.s.poly.width());
        let n = q + 3;
        let col = |j: usize| &p.as_slice()[j * n..(j + 1) * n];
        // P·(J ⊗ powers), column by column of P
        let mut pa = vec![0.0; n];
        for a in 0..9 {
            for j in 0..w {
                let s = row.g[a] * row.pw[j];
                for (o, x) in pa.iter_mut().zip(col(a * w + j)) {
                    *o += x * s;
                }
            }
        }
        let mut out = DMatrix::zeros(n, 3);
        for (c, o) in out.as_mut_slice().chunks_exact_mut(n).enumerate() {
            for (o, x) in o.iter_mut().zip(&pa) {
                *o = x * row.d[c];
            }
            if let Some((_, jt, _, zr, _)) = &row.za {
                let (a, b) = (jt[0] * zr[c], jt[1] * zr[c]);
                for ((o, x), y) in o.iter_mut().zip(col(q)).zip(col(q + 1)) {
                    *o += x * a + y * b;
                }
            }
            if let Some((_, wpsi, _, _, wr)) = &row.xa {
                let a = wpsi * wr[c];
                for (o, x) in o.iter_mut().zip(col(q + 2)) {
                    *o += x * a;
                }
            }
        }
        out
    }

    /// `J ⊗ powers`: a gradient in the nine parameters spread over the coefficients.
    fn spread(&self, g: &[f64; 9], pw: &[f64; 4], out: &mut DVector<f64>, at: usize) {
        self.s.poly.spread(g, pw[1], &mut out.as_mut_slice()[at..]);
    }
}

fn group_means(s: &Steps<'_>, angles: &Angles) -> Option<GroupMeans> {
    let (groups, _, _) = s.za?;
    let q = s.poly.len();
    let w = s.poly.width();
    let mut gm = GroupMeans { of_row: vec![u32::MAX; s.raw.len()], e: vec![], j: vec![], c: vec![], n: vec![] };
    for (k, g) in groups.iter().enumerate() {
        let (mut e, mut j, mut c) = (0.0, [0.0; 2], DVector::zeros(q));
        for i in g.iter() {
            gm.of_row[i] = k as u32;
            let r = &s.raw[i];
            let p = s.poly.at(s.theta, i);
            let x = s.poly.x(i);
            let (z, jz, wc) = za_residual_grad(angles, &ortho(&p, r));
            let (zp, _) = through_ortho(&p, &[r[0] - p[6], r[1] - p[7], r[2] - p[8]], &wc);
            e += z;
            j[0] += jz[0];
            j[1] += jz[1];
            for a in 0..9 {
                let mut xs = 1.0;
                for l in 0..w {
                    c[a * w + l] += zp[a] * xs;
                    xs *= x;
                }
            }
        }
        let n = g.rows.len() as f64;
        gm.e.push(e / n);
        gm.j.push([j[0] / n, j[1] / n]);
        gm.c.push(c / n);
        gm.n.push(g.rows.len());
    }
    Some(gm)
}

/// `P`: every row's influence is `L_i = P·m_i`.
fn influence_matrix(s: &Steps<'_>, sums: &Sums, q: usize) -> DMatrix<f64> {
    let n = q + 3;
    let mut p = DMatrix::zeros(n, n);
    let g = s.jtj_inv;
    p.view_mut((0, 0), (q, q)).copy_from(&(-g));
    let h = nalgebra::Matrix2::new(sums.h_za[0][0], sums.h_za[0][1], sums.h_za[1][0], sums.h_za[1][1]);
    let h_inv = if s.za.is_some() { h.try_inverse().unwrap_or_else(nalgebra::Matrix2::zeros) } else { nalgebra::Matrix2::zeros() };
    let hi = DMatrix::from_fn(2, 2, |a, b| h_inv[(a, b)]);
    // za rows: H⁻¹ C G (sf part), −H⁻¹ (own part)
    let za_sf = &hi * &sums.c_za() * g;
    p.view_mut((q, 0), (2, q)).copy_from(&za_sf);
    p.view_mut((q, q), (2, 2)).copy_from(&(-&hi));
    if s.xa.is_some() && sums.h_xa > 0.0 {
        let hx = 1.0 / sums.h_xa;
        let c_sf = DMatrix::from_row_slice(1, q, &sums.c_xa[..q]);
        let c_za = DMatrix::from_row_slice(1, 2, &sums.c_xa_za);
        // l_xa = −h⁻¹ (C_sf l_sf + C_za l_za + own): l_sf = −G a, l_za = H⁻¹CG a − H⁻¹ b
        let sf = (&c_sf * g - &c_za * &za_sf) * hx;
        let za = &c_za * &hi * hx;
        p.view_mut((q + 2, 0), (1, q)).copy_from(&sf);
        p.view_mut((q + 2, q), (1, 2)).copy_from(&za);
        p[(q + 2, q + 2)] = -hx;
    }
    p
}

/// The propagation of one fit: its covariance and noise, and each row's influence.
#[derive(Debug, Clone)]
pub struct Propagation {
    /// Every row's influence, kept from the noise estimate when it took every row (at most
    /// 20,000 rows, where the gross-error test's leverage terms need them); none above.
    influences: Vec<DMatrix<f64>>,
    pub analysis: Analysis,
}

impl Propagation {
    /// `L_i`: how row i's reading moves the estimate (coefficients, then φ, θ, ψ; n×3),
    /// where kept.
    pub fn influence(&self, i: usize) -> Option<&DMatrix<f64>> {
        self.influences.get(i)
    }
}

/// Propagates reading noise through the three steps (see the module docs).
pub fn analyze(s: &Steps) -> Analysis {
    propagate(*s).analysis
}

/// [`analyze`], keeping the rows' influences ([`Propagation::influence`]).
pub fn propagate(s: Steps<'_>) -> Propagation {
    let n = s.raw.len();
    let q = s.poly.len();
    let (phi, theta) = s.za.map_or((0.0, 0.0), |z| (z.1, z.2));
    let angles = Angles::new(phi, theta, s.xa.map_or(0.0, |x| x.psi));
    let ctx = Ctx { s, angles, groups: group_means(&s, &angles), q };
    let sums = blocks::fold(
        n,
        |rows| {
            let mut sum = Sums::new(s.poly.order, q);
            let end = rows.end;
            for i in rows.step_by(2) {
                sum.add_pair(&ctx, &ctx.row(i), (i + 1 < end).then(|| ctx.row(i + 1)).as_ref());
            }
            sum
        },
        Sums::merge,
    )
    .unwrap_or_else(|| Sums::new(s.poly.order, q));
    let p = influence_matrix(&s, &sums, q);
    let cov = &p * &sums.mm() * p.transpose();
    let (sigma2, dof, influences) = pooled_noise(&ctx, &p, &cov, &sums);
    Propagation { influences, analysis: Analysis { unit_cov: cov, sigma2, dof } }
}

/// σ̂²: the residuals' sum of squares over all steps divided by its expected value
/// `tr(U·Cov) + 2·cross + local` per unit σ², where the O(p) terms U and cross come from
/// every k-th row with weight k (at most ~20,000 rows). Per row and step, with g the
/// residual's gradient in the estimate and v its derivative in the reading: U gains
/// `g·gᵀ` and `cross` gains `gᵀ·L_i·v`. Also returns the rows' influences L_i when it took
/// every row (the gross-error test needs them again).
fn pooled_noise(ctx: &Ctx, p: &DMatrix<f64>, cov: &DMatrix<f64>, sums: &Sums) -> (f64, f64, Vec<DMatrix<f64>>) {
    let (s, q) = (&ctx.s, ctx.q);
    let n = s.raw.len();
    let stride = n.div_ceil(20_000).max(1);
    let np = q + 3;
    let mut u = [DMatrix::zeros(np, np), DMatrix::zeros(np, np), DMatrix::zeros(np, np)];
    let mut cross = [0.0; 3];
    let mut g = DVector::zeros(np);
    let mut kept = Vec::with_capacity(if stride == 1 { n } else { 0 });
    for i in (0..n).step_by(stride) {
        let weight = stride as f64;
        let row = ctx.row(i);
        let l = ctx.influence(p, &row);
        let mut add = |k: usize, g: &DVector<f64>, v: &[f64; 3]| {
            cross[k] += weight * (0..3).map(|c| v[c] * g.dot(&l.column(c))).sum::<f64>();
            u[k].syger(weight, g, g, 1.0);
        };
        g.fill(0.0);
        ctx.spread(&row.g, &row.pw, &mut g, 0);
        add(0, &g, &row.d);
        if let (Some((_, jt, zp, zr, _)), Some(gm)) = (&row.za, &ctx.groups) {
            ctx.spread(zp, &row.pw, &mut g, 0);
            g.rows_mut(0, q).axpy(-1.0, &gm.c[gm.of_row[i] as usize], 1.0);
            (g[q], g[q + 1], g[q + 2]) = (jt[0], jt[1], 0.0);
            add(1, &g, zr);
        }
        if let Some((_, wpsi, wa, wp, wr)) = &row.xa {
            ctx.spread(wp, &row.pw, &mut g, 0);
            (g[q], g[q + 1], g[q + 2]) = (wa[0], wa[1], *wpsi);
            add(2, &g, wr);
        }
        if stride == 1 {
            kept.push(l);
        }
    }
    // tr(U·Cov) from U's lower triangle (syger fills only that)
    let trace = |u: &DMatrix<f64>| {
        let mut t = 0.0;
        for c in 0..np {
            t += u[(c, c)] * cov[(c, c)];
            for r in c + 1..np {
                t += 2.0 * u[(r, c)] * cov[(r, c)];
            }
        }
        t
    };
    let (mut ssr, mut expected, mut dof) = (0.0, 0.0, 0.0);
    for k in 0..3 {
        let [e2, local, d2, rows] = sums.ssr[k];
        if rows == 0.0 {
            continue;
        }
        let ex = trace(&u[k]) + 2.0 * cross[k] + local;
        if ex > 1e-9 * d2 {
            ssr += e2;
            expected += ex;
            dof += ex / (d2 / rows);
        }
    }
    (if expected > 0.0 { ssr / expected } else { f64::NAN }, dof, kept)
}
