//! What readings tell about a triad's sensor frame: the normal equations of the
//! sensor-frame residual (docs/MODEL.md §3.1), accumulated row by row in blocks, with
//! the parameters optionally polynomials in temperature (§6), and the worst standard
//! deviation a list of orientations gives (§4.5). The calibrator's solver, the profile's
//! pairing choice and the optimizer all use these.

use crate::base::blocks;
use crate::base::geometry::Orientation;
use crate::base::model::sf_residual_grad;
use crate::base::params::NOMINAL_SF;
use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DVector, DefaultAllocator, Dim, Dyn, OMatrix, OVector, U1};

/// The 45 products `g_a·g_b`, a ≤ b, of the nine-parameter gradient.
const PAIRS: [(u8, u8); 45] = {
    let mut p = [(0u8, 0u8); 45];
    let (mut a, mut k) = (0, 0);
    while a < 9 {
        let mut b = a;
        while b < 9 {
            p[k] = (a as u8, b as u8);
            k += 1;
            b += 1;
        }
        a += 1;
    }
    p
};

/// The index in [`PAIRS`] of the product of gradient entries a and b (either order).
const PAIR_OF: [[u8; 9]; 9] = {
    let mut m = [[0u8; 9]; 9];
    let mut k = 0;
    while k < 45 {
        let (a, b) = PAIRS[k];
        m[a as usize][b as usize] = k as u8;
        m[b as usize][a as usize] = k as u8;
        k += 1;
    }
    m
};

/// Sensor-frame parameters as polynomials of order `order` in a temperature coordinate x
/// per row: parameter `a` at row i is `Σ_j θ[a·(order + 1) + j]·x_i^j`. Order 0 (or no x)
/// is the plain nine-parameter frame.
#[derive(Debug, Clone, Copy)]
pub struct Poly<'a> {
    pub order: usize,
    pub x: Option<&'a [f64]>,
}

impl Poly<'_> {
    /// Coefficients per parameter.
    pub fn width(&self) -> usize {
        self.order + 1
    }
    /// Number of coefficients, 9·(order + 1).
    pub fn len(&self) -> usize {
        9 * self.width()
    }
    pub fn is_empty(&self) -> bool {
        false
    }
    /// The temperature coordinate of row `i` (0 without temperatures).
    pub fn x(&self, i: usize) -> f64 {
        self.x.map_or(0.0, |x| x[i])
    }
    /// A gradient in the nine parameters at temperature coordinate `x`, spread over the
    /// coefficients (`J ⊗ (1, x, x², …)`) into `out`'s first [`Poly::len`] entries.
    pub fn spread(&self, g: &[f64; 9], x: f64, out: &mut [f64]) {
        let w = self.width();
        for (chunk, ga) in out[..9 * w].chunks_exact_mut(w).zip(g) {
            let mut xs = 1.0;
            for o in chunk {
                *o = ga * xs;
                xs *= x;
            }
        }
    }
    /// The nine parameters at row `i`.
    pub fn at(&self, theta: &[f64], i: usize) -> [f64; 9] {
        let w = self.width();
        if w == 1 {
            return std::array::from_fn(|a| theta[a]);
        }
        let x = self.x(i);
        match w {
            2 => horner::<2>(theta, x),
            3 => horner::<3>(theta, x),
            4 => horner::<4>(theta, x),
            _ => std::array::from_fn(|a| theta[a * w..(a + 1) * w].iter().rev().fold(0.0, |s, c| s * x + c)),
        }
    }
}

/// [`Poly::at`] for `W` coefficients per parameter, unrolled (the same operations in the
/// same order: Horner from the highest power).
#[inline]
fn horner<const W: usize>(theta: &[f64], x: f64) -> [f64; 9] {
    let t = &theta[..9 * W];
    std::array::from_fn(|a| {
        let c = &t[a * W..a * W + W];
        let mut s = 0.0;
        for j in (0..W).rev() {
            s = s * x + c[j];
        }
        s
    })
}

/// Sums of one pass over the rows: the normal equations `JᵀJ`, `Jᵀe` (through the
/// moments `Σ g_a g_b x^s`, which depend on s = j + l only), the cost and residual figures.
#[derive(Debug, Clone)]
pub struct Moments {
    order: usize,
    s: Vec<[f64; 45]>,
    t: Vec<[f64; 9]>,
    pub cost: f64,
    pub max_abs: f64,
    /// `Σ |∂e/∂r|²`.
    pub d2: f64,
    pub rows: usize,
    /// Every row has a positive diagonal of M.
    pub valid: bool,
}

impl Moments {
    pub fn new(order: usize) -> Self {
        Moments {
            order,
            s: vec![[0.0; 45]; 2 * order + 1],
            t: vec![[0.0; 9]; order + 1],
            cost: 0.0,
            max_abs: 0.0,
            d2: 0.0,
            rows: 0,
            valid: true,
        }
    }
    /// Adds a row with residual `e`, gradient `g` in its nine parameters, coordinate `x`.
    #[inline]
    pub fn add(&mut self, e: f64, g: &[f64; 9], x: f64, d2: f64) {
        let mut gg = [0.0; 45];
        let mut k = 0;
        for a in 0..9 {
            for b in a..9 {
                gg[k] = g[a] * g[b];
                k += 1;
            }
        }
        self.cost += e * e;
        self.max_abs = self.max_abs.max(e.abs());
        self.d2 += d2;
        self.rows += 1;
        if self.order == 0 {
            // the plain frame: no powers of x
            for (s, v) in self.s[0].iter_mut().zip(gg) {
                *s += v;
            }
            for (s, v) in self.t[0].iter_mut().zip(g) {
                *s += e * v;
            }
            return;
        }
        let mut xs = 1.0;
        for (s, row) in self.s.iter_mut().enumerate() {
            if s > 0 {
                xs *= x;
            }
            for k in 0..45 {
                row[k] += gg[k] * xs;
            }
        }
        let mut xj = 1.0;
        for (j, row) in self.t.iter_mut().enumerate() {
            if j > 0 {
                xj *= x;
            }
            for a in 0..9 {
                row[a] += e * g[a] * xj;
            }
        }
    }
    /// [`Moments::add`] of two rows `(e, g, x, d2)`, the first before the second; without
    /// temperature terms each sum is loaded once for both (the same bits as two adds).
    #[inline]
    pub fn add_pair(&mut self, a: (f64, &[f64; 9], f64, f64), b: Option<(f64, &[f64; 9], f64, f64)>) {
        let Some(b) = b.filter(|_| self.order == 0) else {
            self.add(a.0, a.1, a.2, a.3);
            if let Some(b) = b {
                self.add(b.0, b.1, b.2, b.3);
            }
            return;
        };
        let ((e0, g0, _, d0), (e1, g1, _, d1)) = (a, b);
        pair_sums(&mut self.s[0], &mut self.t[0], (e0, g0), (e1, g1));
        self.cost = self.cost + e0 * e0 + e1 * e1;
        self.max_abs = self.max_abs.max(e0.abs()).max(e1.abs());
        self.d2 = self.d2 + d0 + d1;
        self.rows += 2;
    }
    /// Adds another block's sums.
    pub fn merge(&mut self, o: Moments) {
        for (a, b) in self.s.iter_mut().zip(&o.s) {
            for k in 0..45 {
                a[k] += b[k];
            }
        }
        for (a, b) in self.t.iter_mut().zip(&o.t) {
            for k in 0..9 {
                a[k] += b[k];
            }
        }
        self.cost += o.cost;
        self.max_abs = self.max_abs.max(o.max_abs);
        self.d2 += o.d2;
        self.rows += o.rows;
        self.valid &= o.valid;
    }
    /// `JᵀJ` and `Jᵀe` in matrices of dimension `d` (the number of coefficients: fixed for the
    /// plain frame, where the solver then works without the heap).
    pub fn normal_in<D: Dim>(&self, d: D) -> (OMatrix<f64, D, D>, OVector<f64, D>)
    where
        DefaultAllocator: Allocator<D, D> + Allocator<D>,
    {
        let w = self.order + 1;
        if w == 1 {
            // the plain frame: the 45 sums into both triangles
            let s = &self.s[0];
            return (
                OMatrix::from_fn_generic(d, d, |a, b| s[PAIR_OF[a][b] as usize]),
                OVector::from_fn_generic(d, U1, |a, _| self.t[0][a]),
            );
        }
        let jtj = OMatrix::<f64, D, D>::from_fn_generic(d, d, |i, j| self.s[i % w + j % w][PAIR_OF[i / w][j / w] as usize]);
        let jte = OVector::<f64, D>::from_fn_generic(d, U1, |i, _| self.t[i % w][i / w]);
        (jtj, jte)
    }
    /// `JᵀJ` (coefficients in [`Poly`] order).
    pub fn jtj(&self) -> DMatrix<f64> {
        self.normal_in(Dyn(9 * (self.order + 1))).0
    }
}

/// One pass over the rows at coefficients `theta`: the sums of [`Moments`].
pub fn accumulate(theta: &[f64], poly: Poly, r: &[[f64; 3]], field: f64) -> Moments {
    blocks::fold(
        r.len(),
        |rows| {
            let mut m = Moments::new(poly.order);
            if poly.order == 0 {
                plain_block(&mut m, &poly.at(theta, 0), &r[rows], field);
                return m;
            }
            for i in rows {
                let p = poly.at(theta, i);
                m.valid &= p[0] > 0.0 && p[3] > 0.0 && p[5] > 0.0;
                let (e, g, d) = sf_residual_grad(&p, &r[i], field);
                m.add(e, &g, poly.x(i), d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            }
            m
        },
        Moments::merge,
    )
    .unwrap_or_else(|| Moments::new(poly.order))
}

/// `JᵀJ`'s 45 sums and `Jᵀe`'s 9 gaining two rows `(e, g)`, the first before the second:
/// each sum is loaded once for both, and still adds row i before row i + 1 (the same bits).
#[inline(always)]
fn pair_sums(s: &mut [f64; 45], t: &mut [f64; 9], (e0, g0): (f64, &[f64; 9]), (e1, g1): (f64, &[f64; 9])) {
    let mut k = 0;
    for a in 0..9 {
        for b in a..9 {
            s[k] = s[k] + g0[a] * g0[b] + g1[a] * g1[b];
            k += 1;
        }
        t[a] = t[a] + e0 * g0[a] + e1 * g1[a];
    }
}

/// [`accumulate`]'s block for the plain frame (no temperature terms): the same sums in the
/// same order as [`Moments::add`], kept in locals for the block, two rows per turn
/// ([`pair_sums`]; an odd last row is paired with zeros, which change no sum). Not through
/// [`Moments::add_pair`]: with the sums behind `&mut self` the pass took ~30 % longer (100k
/// rows, one thread).
fn plain_block(m: &mut Moments, p: &[f64; 9], r: &[[f64; 3]], field: f64) {
    let (mut s, mut t) = ([0.0; 45], [0.0; 9]);
    let (mut cost, mut max_abs, mut d2) = (0.0, 0.0_f64, 0.0);
    let row = |ri: &[f64; 3]| sf_residual_grad(p, ri, field);
    for pair in r.chunks(2) {
        let (e0, g0, d0) = row(&pair[0]);
        let (e1, g1, d1) = pair.get(1).map_or((0.0, [0.0; 9], [0.0; 3]), row);
        pair_sums(&mut s, &mut t, (e0, &g0), (e1, &g1));
        cost = cost + e0 * e0 + e1 * e1;
        max_abs = max_abs.max(e0.abs()).max(e1.abs());
        d2 = d2 + (d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2]) + (d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2]);
    }
    (m.s[0], m.t[0], m.cost, m.max_abs, m.d2, m.rows) = (s, t, cost, max_abs, d2, r.len());
    m.valid = r.is_empty() || (p[0] > 0.0 && p[3] > 0.0 && p[5] > 0.0);
}

/// Normal equations `JᵀJ`, `Jᵀe` and the cost `Σe²` of the nine-parameter residual at `p`.
pub fn normal_equations(p: &[f64; 9], r: &[[f64; 3]], field: f64) -> (DMatrix<f64>, DVector<f64>, f64) {
    let m = accumulate(p, Poly { order: 0, x: None }, r, field);
    let (jtj, jte) = m.normal_in(Dyn(9));
    (jtj, jte, m.cost)
}

/// Worst sensor-frame standard deviation over both triads, per unit reading noise, of a
/// nominal module read once at each orientation (`√diag (JᵀJ)⁻¹` at M = I, b = 0, F = 1,
/// unit fields); ∞ when a triad's sensor frame is not observable from the list.
pub fn worst_sf_std(list: &[Orientation], dip_deg: f64) -> f64 {
    let mut w: f64 = 0.0;
    for sensor in 0..2 {
        let f: Vec<[f64; 3]> = list.iter().map(|o| if sensor == 0 { o.gravity().into() } else { o.field(dip_deg).into() }).collect();
        let (jtj, _, _) = normal_equations(&NOMINAL_SF, &f, 1.0);
        let Some(inv) = jtj.try_inverse() else { return f64::INFINITY };
        for k in 0..9 {
            let v = inv[(k, k)];
            if v.is_nan() || v <= 0.0 {
                return f64::INFINITY;
            }
            w = w.max(v.sqrt());
        }
    }
    w
}
