//! Linearized uncertainty of the three-step estimator.
//!
//! Each step's estimate solves its own least-squares problem on the same readings, so
//! a reading error δr_i moves the sensor-frame parameters, and through them (and
//! directly) the alignment angles. With the Gauss–Newton sensitivities of each step,
//! - sf: `δp = −(JᵀJ)⁻¹ Σ_i J_iᵀ (∂e_i/∂r_i) δr_i`,
//! - za: `δ(φ,θ) = −H_za⁻¹ Σ_i J̃_iᵀ (∂e_i/∂r_i δr_i + ∂e_i/∂p δp)`, J̃ centred per roll group,
//! - xa: `δψ = −H_xa⁻¹ Σ_i J_iᵀ (∂e_i/∂r_i δr_i + ∂e_i/∂p δp + ∂e_i/∂(φ,θ) δ(φ,θ))`,
//!
//! so `δθ = Σ_i L_i δr_i` and, for isotropic reading noise σ² per component,
//! `Cov = σ² Σ_i L_i L_iᵀ` (12×12). All derivatives are dual-number derivatives of
//! the residual code in [`crate::model`]. The same function gives the calibrator's
//! standard errors (σ̂ from the residuals) and the profile accuracy prediction (σ given).

use super::z_align::RollGroup;
use crate::model::{gradient, ortho, sf_residual, xa_residual, z_align, za_residual};
use nalgebra::{SMatrix, SVector};

pub type Mat12 = SMatrix<f64, 12, 12>;

/// What the steps estimated, for the propagation.
pub struct Steps<'a> {
    pub raw: &'a [[f64; 3]],
    pub field: f64,
    pub p: [f64; 9],
    pub jtj_inv: SMatrix<f64, 9, 9>,
    /// Roll groups and (φ, θ), if step 2 ran.
    pub za: Option<(&'a [RollGroup], f64, f64)>,
    /// Rows used, expected tool face per row (all rows), ψ — if step 3 ran.
    pub xa: Option<(&'a [usize], &'a [f64], f64)>,
}

fn sf_row(p: &[f64; 9], r: &[f64; 3], field: f64) -> (f64, [f64; 12]) {
    let x: [f64; 12] = std::array::from_fn(|k| if k < 9 { p[k] } else { r[k - 9] });
    gradient(&x, |v| {
        let q: [_; 9] = std::array::from_fn(|k| v[k]);
        sf_residual(&q, &[v[9], v[10], v[11]], field)
    })
}

fn za_row(phi: f64, theta: f64, p: &[f64; 9], r: &[f64; 3]) -> (f64, [f64; 14]) {
    let x: [f64; 14] = std::array::from_fn(|k| match k {
        0 => phi,
        1 => theta,
        2..=10 => p[k - 2],
        _ => r[k - 11],
    });
    gradient(&x, |v| {
        let q: [_; 9] = std::array::from_fn(|k| v[k + 2]);
        za_residual(v[0], v[1], &ortho(&q, &[v[11], v[12], v[13]]))
    })
}

fn xa_row(psi: f64, phi: f64, theta: f64, p: &[f64; 9], r: &[f64; 3], tf: f64) -> (f64, [f64; 15]) {
    let x: [f64; 15] = std::array::from_fn(|k| match k {
        0 => psi,
        1 => phi,
        2 => theta,
        3..=11 => p[k - 3],
        _ => r[k - 12],
    });
    gradient(&x, |v| {
        let q: [_; 9] = std::array::from_fn(|k| v[k + 3]);
        xa_residual(v[0], &z_align(v[1], v[2], &ortho(&q, &[v[12], v[13], v[14]])), tf)
    })
}

/// Covariance and noise estimate of the three-step estimator.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// `Σ L_i L_iᵀ`: the covariance for unit reading noise (angles in radians).
    pub unit_cov: Mat12,
    /// Pooled reading noise σ̂² per component (raw units), NaN without redundancy.
    pub sigma2: f64,
    /// Degrees of freedom behind σ̂² (expected residual sum of squares / σ² per step,
    /// in units of each step's mean |∂e/∂r|²).
    pub dof: f64,
}

/// Residual bookkeeping of one step for the noise estimate.
#[derive(Default)]
struct Ssr {
    ssr: f64,
    u: Mat12,
    cross: f64,
    local: f64,
    d2: f64,
    n: usize,
}

impl Ssr {
    /// Adds a residual; `weight` > 0 also adds its share of the O(p) terms (U, cross),
    /// which for large N are taken from every k-th row with weight k.
    fn add(&mut self, e: f64, u: &SVector<f64, 12>, l: &SMatrix<f64, 12, 3>, d: &SMatrix<f64, 1, 3>, group_n: Option<usize>, weight: f64) {
        self.ssr += e * e;
        if weight > 0.0 {
            self.u.syger(weight, u, u, 1.0);
            self.cross += weight * (u.transpose() * l * d.transpose())[(0, 0)];
        }
        let d2 = d.norm_squared();
        self.local += d2 * group_n.map_or(1.0, |n| 1.0 - 1.0 / n as f64);
        self.d2 += d2;
        self.n += 1;
    }
    /// `E[Σe²]/σ²`.
    fn expected(&self, s: &Mat12) -> f64 {
        let mut u = self.u;
        u.fill_upper_triangle_with_lower_triangle();
        (u * s).trace() + 2.0 * self.cross + self.local
    }
}

/// Propagates reading noise through the three steps (see the module docs).
pub fn analyze(s: &Steps) -> Analysis {
    let n = s.raw.len();
    let (phi, theta) = s.za.map(|z| (z.1, z.2)).unwrap_or((0.0, 0.0));
    // step 2 pre-pass: group means of the za residual and its Jacobian, H_za and C_za
    let mut group_of = vec![u32::MAX; n];
    let mut gmean: Vec<(f64, [f64; 11], usize)> = Vec::new();
    let mut h_za = SMatrix::<f64, 2, 2>::zeros();
    let mut c_za = SMatrix::<f64, 2, 9>::zeros();
    if let Some((groups, _, _)) = s.za {
        for (gi, g) in groups.iter().enumerate() {
            let rows: Vec<(f64, [f64; 14])> = g.rows.iter().map(|&i| za_row(phi, theta, &s.p, &s.raw[i])).collect();
            let k = rows.len() as f64;
            let e_mean = rows.iter().map(|r| r.0).sum::<f64>() / k;
            let j_mean: [f64; 11] = std::array::from_fn(|c| rows.iter().map(|r| r.1[c]).sum::<f64>() / k);
            for (&i, (_, d)) in g.rows.iter().zip(&rows) {
                group_of[i] = gi as u32;
                let jt = SVector::<f64, 2>::new(d[0] - j_mean[0], d[1] - j_mean[1]);
                h_za += jt * jt.transpose();
                c_za += jt * SMatrix::<f64, 1, 9>::from_fn(|_, k| d[2 + k]);
            }
            gmean.push((e_mean, j_mean, rows.len()));
        }
    }
    let h_za_inv = h_za.try_inverse().unwrap_or_else(SMatrix::zeros);
    // step 3 pre-pass
    let mut used = vec![false; n];
    let (mut h_xa, mut c_xa_sf, mut c_xa_za) = (0.0, SMatrix::<f64, 1, 9>::zeros(), SMatrix::<f64, 1, 2>::zeros());
    if let Some((rows, tf, psi)) = s.xa {
        for &i in rows {
            used[i] = true;
            let (_, d) = xa_row(psi, phi, theta, &s.p, &s.raw[i], tf[i]);
            h_xa += d[0] * d[0];
            c_xa_sf += d[0] * SMatrix::<f64, 1, 9>::from_fn(|_, k| d[3 + k]);
            c_xa_za += d[0] * SMatrix::<f64, 1, 2>::new(d[1], d[2]);
        }
    }
    let h_xa_inv = if h_xa > 0.0 { 1.0 / h_xa } else { 0.0 };
    let mut cov = Mat12::zeros();
    let (mut sf_ssr, mut za_ssr, mut xa_ssr) = (Ssr::default(), Ssr::default(), Ssr::default());
    // the O(p) terms of E[Σe²] (p/N of the total) from at most ~20000 rows
    let stride = n.div_ceil(20_000).max(1);
    for i in 0..n {
        let weight = if i % stride == 0 { stride as f64 } else { 0.0 };
        let r = &s.raw[i];
        let (e_sf, g) = sf_row(&s.p, r, s.field);
        let j = SVector::<f64, 9>::from_fn(|k, _| g[k]);
        let d_sf = SMatrix::<f64, 1, 3>::new(g[9], g[10], g[11]);
        let l_sf: SMatrix<f64, 9, 3> = -(s.jtj_inv * j) * d_sf;
        let mut l_za = SMatrix::<f64, 2, 3>::zeros();
        let mut za_here = None;
        if s.za.is_some() {
            let mut src = c_za * l_sf;
            if group_of[i] != u32::MAX {
                let (e, z) = za_row(phi, theta, &s.p, r);
                let (em, jm, gn) = gmean[group_of[i] as usize];
                let jt = SVector::<f64, 2>::new(z[0] - jm[0], z[1] - jm[1]);
                let d = SMatrix::<f64, 1, 3>::new(z[11], z[12], z[13]);
                src += jt * d;
                let u = SVector::<f64, 12>::from_fn(|k, _| match k {
                    0..=8 => z[2 + k] - jm[2 + k],
                    9 | 10 => z[k - 9] - jm[k - 9],
                    _ => 0.0,
                });
                za_here = Some((e - em, u, d, gn));
            }
            l_za = -(h_za_inv * src);
        }
        let mut l_xa = SMatrix::<f64, 1, 3>::zeros();
        let mut xa_here = None;
        if let Some((_, tf, psi)) = s.xa {
            let mut src = c_xa_sf * l_sf + c_xa_za * l_za;
            if used[i] {
                let (e, x) = xa_row(psi, phi, theta, &s.p, r, tf[i]);
                let d = SMatrix::<f64, 1, 3>::new(x[12], x[13], x[14]);
                src += x[0] * d;
                let u = SVector::<f64, 12>::from_fn(|k, _| match k {
                    0..=8 => x[3 + k],
                    9 | 10 => x[k - 8],
                    _ => x[0],
                });
                xa_here = Some((e, u, d));
            }
            l_xa = -(h_xa_inv * src);
        }
        let mut l = SMatrix::<f64, 12, 3>::zeros();
        l.fixed_view_mut::<9, 3>(0, 0).copy_from(&l_sf);
        l.fixed_view_mut::<2, 3>(9, 0).copy_from(&l_za);
        l.fixed_view_mut::<1, 3>(11, 0).copy_from(&l_xa);
        cov.syger(1.0, &l.column(0), &l.column(0), 1.0);
        cov.syger(1.0, &l.column(1), &l.column(1), 1.0);
        cov.syger(1.0, &l.column(2), &l.column(2), 1.0);
        let u_sf = SVector::<f64, 12>::from_fn(|k, _| if k < 9 { g[k] } else { 0.0 });
        sf_ssr.add(e_sf, &u_sf, &l, &d_sf, None, weight);
        if let Some((e, u, d, gn)) = za_here {
            za_ssr.add(e, &u, &l, &d, Some(gn), weight);
        }
        if let Some((e, u, d)) = xa_here {
            xa_ssr.add(e, &u, &l, &d, None, weight);
        }
    }
    cov.fill_upper_triangle_with_lower_triangle();
    let (mut ssr, mut expected, mut dof) = (0.0, 0.0, 0.0);
    for t in [&sf_ssr, &za_ssr, &xa_ssr] {
        if t.n == 0 {
            continue;
        }
        let ex = t.expected(&cov);
        if ex > 1e-9 * t.d2 {
            ssr += t.ssr;
            expected += ex;
            dof += ex / (t.d2 / t.n as f64);
        }
    }
    Analysis { unit_cov: cov, sigma2: if expected > 0.0 { ssr / expected } else { f64::NAN }, dof }
}
