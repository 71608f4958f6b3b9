//! Step 3, X-axis alignment (docs/MODEL.md §3.3): `Rz(ψ)` lowers a tool face by ψ, so ψ is the
//! circular mean of (measured − expected tool face), weighted by the squared in-plane
//! field `|v_xy|²/|v|²` of each row. Rows within ~5.7° of the field's z axis
//! (weight < 0.01) do not count.

use crate::geometry::toolface;
use nalgebra::Vector3;

/// Smallest in-plane weight that counts.
pub const MIN_WEIGHT: f64 = 0.01;

/// ψ (radians) and the rows used, from z-aligned readings and expected tool faces.
pub fn solve(c: &[Vector3<f64>], expected_tf: &[f64]) -> Option<(f64, Vec<usize>)> {
    let (mut s, mut k) = (0.0, 0.0);
    let mut used = Vec::new();
    for (i, v) in c.iter().enumerate() {
        let w = (v.x * v.x + v.y * v.y) / v.norm_squared();
        if w.is_nan() || w < MIN_WEIGHT {
            continue;
        }
        let d = toolface(v) - expected_tf[i];
        s += w * d.sin();
        k += w * d.cos();
        used.push(i);
    }
    if used.len() < 2 || s.hypot(k) == 0.0 {
        return None;
    }
    Some((s.atan2(k), used))
}
