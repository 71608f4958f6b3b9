//! What readings tell about a triad's sensor frame: the normal equations of the
//! sensor-frame residual (docs/MODEL.md §3.1), accumulated row by row, and the worst
//! standard deviation a list of orientations gives (docs/MODEL.md §4.5). The
//! calibrator's solver, the profile's pairing choice and the optimizer all use these.

use crate::dual::gradient;
use crate::geometry::Orientation;
use crate::model::sf_residual;
use crate::params::NOMINAL_SF;
use nalgebra::{SMatrix, SVector};

pub type Mat9 = SMatrix<f64, 9, 9>;
pub type Vec9 = SVector<f64, 9>;

/// Normal equations `JᵀJ`, `Jᵀe` and the cost `Σe²` of the sensor-frame residual at `p`.
pub fn normal_equations(p: &[f64; 9], r: &[[f64; 3]], field: f64) -> (Mat9, Vec9, f64) {
    let mut jtj = Mat9::zeros();
    let mut jte = Vec9::zeros();
    let mut cost = 0.0;
    for ri in r {
        let (e, j) = gradient(p, |q| sf_residual(q, &ri.map(Into::into), field));
        let j = Vec9::from(j);
        jtj.syger(1.0, &j, &j, 1.0);
        jte += e * j;
        cost += e * e;
    }
    jtj.fill_upper_triangle_with_lower_triangle();
    (jtj, jte, cost)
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
