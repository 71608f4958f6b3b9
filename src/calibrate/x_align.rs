//! Step 3, X-axis alignment (docs/MODEL.md §3.3): `Rz(ψ)` lowers a tool face by ψ, so ψ is the
//! circular mean of (measured − expected tool face), weighted by the squared in-plane
//! field `|v_xy|²/|v|²` of each row. Rows within ~5.7° of the field's z axis
//! (weight < 0.01) do not count.

use super::expected::Expected;
use super::triad::Triad;
use crate::base::model::TriadCal;
use crate::base::params::Sensor;
use crate::base::warning::Warning;
use nalgebra::Vector3;

/// Smallest in-plane weight that counts.
pub const MIN_WEIGHT: f64 = 0.01;

/// ψ (radians) and which rows it used, from z-aligned readings and the expected tool faces
/// (their sines and cosines, `expected(i)`): `w·sin(τ_i − τ̂_i)` with τ_i = atan2(v_y, −v_x)
/// is `(v_y cos τ̂ + v_x sin τ̂)·|v_xy|/|v|²`, and likewise the cosine, so no angle is
/// taken per row.
pub fn solve(
    n: usize,
    c: impl Fn(usize) -> Vector3<f64> + Sync,
    expected: impl Fn(usize) -> (f64, f64) + Sync,
) -> Option<(f64, Vec<bool>)> {
    let blocks = crate::base::blocks::results(n, |rows| {
        let (mut s, mut k) = (0.0, 0.0);
        let mut used = vec![false; rows.len()];
        for (u, i) in used.iter_mut().zip(rows) {
            let v = &c(i);
            let r2 = v.x * v.x + v.y * v.y;
            let n2 = v.norm_squared();
            let w = r2 / n2;
            if w.is_nan() || w < MIN_WEIGHT {
                continue;
            }
            let (se, ce) = expected(i);
            let f = r2.sqrt() / n2;
            s += f * (v.y * ce + v.x * se);
            k += f * (v.y * se - v.x * ce);
            *u = true;
        }
        (s, k, used)
    });
    let (mut s, mut k) = (0.0, 0.0);
    let mut used = Vec::with_capacity(n);
    for (bs, bk, bu) in blocks {
        (s, k) = (s + bs, k + bk);
        used.extend(bu);
    }
    let count = used.iter().filter(|&&u| u).count();
    if count < 2 || s.hypot(k) == 0.0 {
        return None;
    }
    Some((s.atan2(k), used))
}

/// ψ (radians) and the rows it used, where step 3 ran for a triad.
pub type Aligned = Option<(f64, Vec<bool>)>;

/// Step 3 for each triad (in their order): ψ and the rows it used, or `None` where it
/// cannot run (the magnetometer without a dip, too few rows off the roll axis). Needs the
/// table's expected fields; `dip` is the dip they were made with.
pub fn align(triads: &[Triad], expected: &Expected, dip: Option<f64>, x: Option<&[f64]>) -> (Vec<Aligned>, Vec<Warning>) {
    let mut warnings = Vec::new();
    let out = triads
        .iter()
        .map(|t| {
            if t.sensor == Sensor::Magnetometer && dip.is_none() {
                warnings.push(Warning::XAlignNeedsDip { sensor: t.sensor });
                return None;
            }
            let at = |i: usize| expected.toolface(t.sensor, i).unwrap_or([0.0, 0.0, 1.0]);
            let rz = TriadCal { phi: t.cal.phi, theta: t.cal.theta, psi: 0.0, ..TriadCal::default() }.r_matrix();
            let ortho = t.ortho_at(x);
            let solved = solve(
                t.raw.len(),
                |i| rz * ortho(i),
                |i| {
                    let [_, s, c] = at(i);
                    (s, c)
                },
            );
            if solved.is_none() {
                warnings.push(Warning::XAlignSkipped { sensor: t.sensor });
            }
            solved
        })
        .collect();
    (out, warnings)
}
