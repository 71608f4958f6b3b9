//! Forward-mode dual numbers: exact first derivatives of the residual code in
//! [`crate::base::model`], which is written once, generic over [`Real`], and runs on `f64`
//! for values and on [`Dual`] for Jacobians (docs/MODEL.md §3.6).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The scalar operations the residuals need.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    fn cst(x: f64) -> Self;
    fn re(self) -> f64;
    fn sqrt(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
}

impl Real for f64 {
    fn cst(x: f64) -> Self {
        x
    }
    fn re(self) -> f64 {
        self
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
}

/// Forward-mode dual number with `N` derivative components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    pub re: f64,
    pub eps: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// The `k`-th independent variable at value `x`.
    pub fn var(x: f64, k: usize) -> Self {
        let mut eps = [0.0; N];
        if k < N {
            eps[k] = 1.0;
        }
        Dual { re: x, eps }
    }
    fn chain(self, f: f64, df: f64) -> Self {
        let mut eps = self.eps;
        eps.iter_mut().for_each(|e| *e *= df);
        Dual { re: f, eps }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(mut self, o: Self) -> Self {
        self.re += o.re;
        self.eps.iter_mut().zip(o.eps).for_each(|(a, b)| *a += b);
        self
    }
}
impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(mut self, o: Self) -> Self {
        self.re -= o.re;
        self.eps.iter_mut().zip(o.eps).for_each(|(a, b)| *a -= b);
        self
    }
}
#[allow(clippy::suspicious_arithmetic_impl)] // the product rule adds
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let eps = std::array::from_fn(|k| self.eps[k] * o.re + self.re * o.eps[k]);
        Dual { re: self.re * o.re, eps }
    }
}
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        let q = self.re * inv;
        let eps = std::array::from_fn(|k| (self.eps[k] - q * o.eps[k]) * inv);
        Dual { re: q, eps }
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    fn neg(self) -> Self {
        self.chain(-self.re, -1.0)
    }
}
impl<const N: usize> From<f64> for Dual<N> {
    fn from(x: f64) -> Self {
        Dual { re: x, eps: [0.0; N] }
    }
}

impl<const N: usize> Real for Dual<N> {
    fn cst(x: f64) -> Self {
        Dual { re: x, eps: [0.0; N] }
    }
    fn re(self) -> f64 {
        self.re
    }
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        self.chain(s, if s > 0.0 { 0.5 / s } else { 0.0 })
    }
    fn sin(self) -> Self {
        self.chain(self.re.sin(), self.re.cos())
    }
    fn cos(self) -> Self {
        self.chain(self.re.cos(), -self.re.sin())
    }
}

/// Value and gradient of a scalar function of `N` variables, by forward-mode duals.
pub fn gradient<const N: usize>(x: &[f64; N], f: impl Fn(&[Dual<N>; N]) -> Dual<N>) -> (f64, [f64; N]) {
    let xs: [Dual<N>; N] = std::array::from_fn(|k| Dual::var(x[k], k));
    let y = f(&xs);
    (y.re, y.eps)
}
