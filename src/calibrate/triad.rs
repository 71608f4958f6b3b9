//! One triad through the steps: its readings (axis mapping applied), its sensor frame and
//! its calibration as the steps leave it, and the calibration applied row by row.

use super::sensor_frame::SfFit;
use super::temperature::{Basis, OrderChoice};
use crate::base::axes::AxisMap;
use crate::base::information::Poly;
use crate::base::model::{ortho, TriadCal};
use crate::base::params::Sensor;
use nalgebra::{Matrix3, Vector3};
use std::borrow::Cow;

/// One triad through the steps.
pub struct Triad<'a> {
    pub sensor: Sensor,
    /// Raw readings with the axis mapping applied (the file's own column, borrowed, where
    /// the mapping is the identity).
    pub raw: Cow<'a, [[f64; 3]]>,
    pub field: f64,
    pub axes: AxisMap,
    pub sf: SfFit,
    /// The temperature order and why, where the file has temperatures.
    pub order_choice: Option<OrderChoice>,
    /// The angles, and M and b at the reference temperature (or the only ones).
    pub cal: TriadCal,
    pub za_ok: bool,
    /// Where the roll axis is far from z: the mapping of the current (mapped) axes that
    /// puts it there.
    pub roll_fix: Option<AxisMap>,
    /// Step 3 ran: the rows it used.
    pub xa: Option<Vec<bool>>,
    pub unobservable: Vec<String>,
}

impl Triad<'_> {
    /// The sensor-frame output `M(T_i)(r_i − b(T_i))` of every row (computed when asked,
    /// not stored: it is as long as the file); `x` the rows' temperature coordinates.
    pub fn ortho(&self, x: Option<&[f64]>) -> Vec<Vector3<f64>> {
        let f = self.ortho_at(x);
        (0..self.raw.len()).map(f).collect()
    }
    /// The sensor-frame output of row `i`, as a function of `i`.
    pub fn ortho_at<'c>(&'c self, x: Option<&'c [f64]>) -> impl Fn(usize) -> Vector3<f64> + 'c {
        let poly = self.poly(x);
        let m = TriadCal::from_sf(&poly.at(&self.sf.theta, 0));
        let (a, b, order) = (m.m_matrix(), Vector3::from(m.b), self.sf.order);
        move |i| {
            if order == 0 {
                a * (Vector3::from(self.raw[i]) - b)
            } else {
                Vector3::from(ortho(&poly.at(&self.sf.theta, i), &self.raw[i]))
            }
        }
    }
    /// The readings corrected by the calibration as it stands.
    pub fn corrected(&self, x: Option<&[f64]>) -> Vec<Vector3<f64>> {
        rotate(&self.ortho(x), self.cal.phi, self.cal.theta, self.cal.psi)
    }
    /// The sensor-frame polynomials over the rows' temperature coordinates.
    pub fn poly<'a>(&self, x: Option<&'a [f64]>) -> Poly<'a> {
        Poly { order: self.sf.order, x }
    }
    /// The calibration row by row, for the report.
    pub fn corrector<'c>(&'c self, x: Option<&'c [f64]>) -> Corrector<'c> {
        self.corrector_of(Cow::Borrowed(&self.raw), x.map(Cow::Borrowed))
    }
    /// The calibration applied to other rows: raw file columns (mapped here) and, with a
    /// temperature model, their temperatures.
    pub fn corrector_for<'c>(&'c self, raw: &[[f64; 3]], temp: Option<&[f64]>, temps: Option<&Temps>) -> Corrector<'c> {
        let mapped: Vec<[f64; 3]> = raw.iter().map(|r| self.axes.apply(r)).collect();
        let x = temps.zip(temp).map(|(tp, t)| Cow::Owned(t.iter().map(|&v| tp.basis.x(v)).collect()));
        self.corrector_of(Cow::Owned(mapped), x)
    }
    fn corrector_of<'c>(&'c self, raw: Cow<'c, [[f64; 3]]>, x: Option<Cow<'c, [f64]>>) -> Corrector<'c> {
        let cal = self.cal;
        Corrector {
            raw,
            x,
            order: self.sf.order,
            theta: &self.sf.theta,
            rot: cal.r_matrix(),
            a: cal.a_matrix(),
            b: Vector3::from(cal.b),
            field: self.field,
        }
    }
}

/// A triad's correction at every row, `c_i = R·M(T_i)·(r_i − b(T_i))`; without temperature
/// terms `A = R·M` is formed once.
pub struct Corrector<'a> {
    raw: Cow<'a, [[f64; 3]]>,
    x: Option<Cow<'a, [f64]>>,
    order: usize,
    theta: &'a [f64],
    rot: Matrix3<f64>,
    a: Matrix3<f64>,
    b: Vector3<f64>,
    /// The field modulus F the triad is calibrated to.
    pub field: f64,
}

impl Corrector<'_> {
    /// The corrected reading of row `i`.
    pub fn at(&self, i: usize) -> Vector3<f64> {
        if self.order == 0 {
            return self.a * (Vector3::from(self.raw[i]) - self.b);
        }
        let poly = Poly { order: self.order, x: self.x.as_deref() };
        self.rot * Vector3::from(ortho(&poly.at(self.theta, i), &self.raw[i]))
    }
    /// The (mapped) raw reading of row `i`.
    pub fn raw(&self, i: usize) -> [f64; 3] {
        self.raw[i]
    }
    pub fn len(&self) -> usize {
        self.raw.len()
    }
    pub fn is_empty(&self) -> bool {
        self.raw.is_empty()
    }
}

/// The rows' temperatures as the fit uses them.
pub struct Temps {
    pub basis: Basis,
    /// Coordinate of each row, `x = (T − centre)/half-span`.
    pub x: Vec<f64>,
    pub ref_c: f64,
    pub range_c: [f64; 2],
    /// Set-points: mean temperature and rows.
    pub setpoints: Vec<(f64, Vec<usize>)>,
}

/// A triad's readings, borrowed from the file or mapped into a copy.
pub type Readings<'a> = Cow<'a, [[f64; 3]]>;

/// A triad's readings with its axis mapping applied: `borrowed`, the file's own column
/// where the mapping is the identity, else `raw` mapped into a copy.
pub fn mapped<'a>(raw: Option<&[[f64; 3]]>, borrowed: Option<&'a [[f64; 3]]>, axes: Option<AxisMap>) -> Option<(Readings<'a>, AxisMap)> {
    let map = axes.unwrap_or(AxisMap::IDENTITY);
    raw.map(|r| match borrowed {
        Some(b) if map == AxisMap::IDENTITY => (Cow::Borrowed(b), map),
        _ => (Cow::Owned(r.iter().map(|x| map.apply(x)).collect()), map),
    })
}

/// Applies (φ, θ, ψ) to sensor-frame outputs: `Rz(ψ)·Ry(θ)·Rx(φ)·c`, the matrix formed once.
pub fn rotate(c: &[Vector3<f64>], phi: f64, theta: f64, psi: f64) -> Vec<Vector3<f64>> {
    let r = TriadCal { phi, theta, psi, ..TriadCal::default() }.r_matrix();
    c.iter().map(|v| r * v).collect()
}
