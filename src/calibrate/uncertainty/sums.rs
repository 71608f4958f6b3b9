//! The sums of the propagation's pass over the rows (see the parent module): `Σ m_i m_iᵀ`
//! and the steps' couplings, in fixed arrays. Each entry gets the same products in the same
//! row order however the rows are blocked.

use super::{dot3, Ctx, Row};
use crate::base::information::Moments;
use nalgebra::DMatrix;

/// Most sensor-frame coefficients (order 3: nine parameters × four powers).
const MAX_Q: usize = 36;

/// Sums of the pass over every row, in fixed arrays (q ≤ [`MAX_Q`] entries used).
pub(super) struct Sums {
    pub(super) q: usize,
    /// `Σ |d|² J Jᵀ` through moments.
    pub(super) aa: Moments,
    /// The rest of `Σ m mᵀ`: its coefficient rows of the angle columns (`sf_ang[c][r]` is
    /// the entry (r, q + c)) and the angles' block.
    pub(super) sf_ang: [[f64; MAX_Q]; 3],
    pub(super) ang: [[f64; 3]; 3],
    pub(super) h_za: [[f64; 2]; 2],
    pub(super) c_za: [[f64; MAX_Q]; 2],
    pub(super) h_xa: f64,
    /// Step 3's coupling to the coefficients, then to (φ, θ).
    pub(super) c_xa: [f64; MAX_Q],
    pub(super) c_xa_za: [f64; 2],
    /// Per step: Σ e², Σ |d|²·(1 − 1/n_group), Σ |d|², rows.
    pub(super) ssr: [[f64; 4]; 3],
}

/// `out`'s first 9·w entries += (c·v) ⊗ (1, x, …): the products in the order
/// `(c·v_p)·x^j`, unrolled for each polynomial width.
#[inline(always)]
fn kron(w: usize, out: &mut [f64; MAX_Q], c: f64, v: &[f64; 9], pw: &[f64; 4]) {
    #[inline(always)]
    fn of<const W: usize>(out: &mut [f64; MAX_Q], c: f64, v: &[f64; 9], pw: &[f64; 4]) {
        for p in 0..9 {
            let cv = c * v[p];
            for j in 0..W {
                out[p * W + j] += cv * pw[j];
            }
        }
    }
    match w {
        1 => of::<1>(out, c, v, pw),
        2 => of::<2>(out, c, v, pw),
        3 => of::<3>(out, c, v, pw),
        _ => of::<4>(out, c, v, pw),
    }
}

fn add_to<const N: usize>(a: &mut [f64; N], b: &[f64; N]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x += y;
    }
}

impl Sums {
    pub(super) fn new(order: usize, q: usize) -> Self {
        Sums {
            q,
            aa: Moments::new(order),
            sf_ang: [[0.0; MAX_Q]; 3],
            ang: [[0.0; 3]; 3],
            h_za: [[0.0; 2]; 2],
            c_za: [[0.0; MAX_Q]; 2],
            h_xa: 0.0,
            c_xa: [0.0; MAX_Q],
            c_xa_za: [0.0; 2],
            ssr: [[0.0; 4]; 3],
        }
    }
    pub(super) fn merge(&mut self, o: Sums) {
        self.aa.merge(o.aa);
        for c in 0..3 {
            add_to(&mut self.sf_ang[c], &o.sf_ang[c]);
            add_to(&mut self.ang[c], &o.ang[c]);
            add_to(&mut self.ssr[c], &o.ssr[c]);
        }
        for a in 0..2 {
            add_to(&mut self.h_za[a], &o.h_za[a]);
            add_to(&mut self.c_za[a], &o.c_za[a]);
        }
        self.h_xa += o.h_xa;
        add_to(&mut self.c_xa, &o.c_xa);
        add_to(&mut self.c_xa_za, &o.c_xa_za);
    }
    /// Adds row `a`, then row `b` if there is one.
    pub(super) fn add_pair(&mut self, ctx: &Ctx, a: &Row, b: Option<&Row>) {
        // the sf-sf block Σ |d|² J Jᵀ: moments of the gradient scaled by |d|
        let scaled = |row: &Row| -> [f64; 9] {
            let sq = dot3(&row.d, &row.d).sqrt();
            std::array::from_fn(|k| row.g[k] * sq)
        };
        let (ga, gb) = (scaled(a), b.map(scaled));
        self.aa.add_pair((0.0, &ga, a.pw[1], 0.0), b.zip(gb.as_ref()).map(|(b, g)| (0.0, g, b.pw[1], 0.0)));
        self.add_rest(ctx, a);
        if let Some(b) = b {
            self.add_rest(ctx, b);
        }
    }
    /// Every sum of a row but the sf-sf block.
    fn add_rest(&mut self, ctx: &Ctx, row: &Row) {
        let w = ctx.s.poly.width();
        let d2 = dot3(&row.d, &row.d);
        self.ssr[0][0] += row.e * row.e;
        self.ssr[0][1] += d2;
        self.ssr[0][2] += d2;
        self.ssr[0][3] += 1.0;
        let jv = |out: &mut [f64; MAX_Q], scale: f64| kron(w, out, scale, &row.g, &row.pw);
        if let Some((e, jt, zp, zr, n)) = &row.za {
            for a in 0..2 {
                for b in 0..2 {
                    self.h_za[a][b] += jt[a] * jt[b];
                }
                kron(w, &mut self.c_za[a], jt[a], zp, &row.pw);
            }
            let dz = dot3(&row.d, zr);
            jv(&mut self.sf_ang[0], jt[0] * dz);
            jv(&mut self.sf_ang[1], jt[1] * dz);
            let zz = dot3(zr, zr);
            for a in 0..2 {
                for b in 0..2 {
                    self.ang[a][b] += zz * jt[a] * jt[b];
                }
            }
            self.ssr[1][0] += e * e;
            self.ssr[1][1] += zz * (1.0 - 1.0 / *n as f64);
            self.ssr[1][2] += zz;
            self.ssr[1][3] += 1.0;
        }
        if let Some((e, wpsi, wa, wp, wr)) = &row.xa {
            self.h_xa += wpsi * wpsi;
            kron(w, &mut self.c_xa, *wpsi, wp, &row.pw);
            self.c_xa_za[0] += wpsi * wa[0];
            self.c_xa_za[1] += wpsi * wa[1];
            jv(&mut self.sf_ang[2], wpsi * dot3(&row.d, wr));
            if let Some((_, jt, _, zr, _)) = &row.za {
                let zw = dot3(zr, wr) * wpsi;
                self.ang[0][2] += jt[0] * zw;
                self.ang[1][2] += jt[1] * zw;
            }
            let ww = dot3(wr, wr);
            self.ang[2][2] += ww * wpsi * wpsi;
            self.ssr[2][0] += e * e;
            self.ssr[2][1] += ww;
            self.ssr[2][2] += ww;
            self.ssr[2][3] += 1.0;
        }
    }
    /// `Σ m mᵀ` ((q + 3)², symmetric).
    pub(super) fn mm(&self) -> DMatrix<f64> {
        let q = self.q;
        let mut mm = DMatrix::zeros(q + 3, q + 3);
        mm.view_mut((0, 0), (q, q)).copy_from(&self.aa.jtj());
        for c in 0..3 {
            for r in 0..q {
                mm[(r, q + c)] = self.sf_ang[c][r];
            }
            for r in 0..3 {
                mm[(q + r, q + c)] = self.ang[r][c];
            }
        }
        mm.fill_lower_triangle_with_upper_triangle(); // the pass filled the upper triangle
        mm
    }
    /// Step 2's coupling to the coefficients (2 × q).
    pub(super) fn c_za(&self) -> DMatrix<f64> {
        DMatrix::from_fn(2, self.q, |a, k| self.c_za[a][k])
    }
}
