//! With table angles: is each triad's frame the body frame, or mirrored or permuted
//! (docs/MODEL.md §3.5)? A left-handed triad cannot be represented (det A > 0) and does
//! not show in step 1, so it is found here and reported with the mapping that fixes it.

use super::expected::Expected;
use super::triad::Triad;
use crate::base::axes::AxisMap;
use crate::base::warning::Warning;
use nalgebra::{Matrix3, Vector3};

/// Above this angle (degrees) between a triad's frame and the body frame, the triad's
/// columns are taken to be permuted.
const PERMUTED_DEG: f64 = 30.0;

/// Compares every triad's sensor-frame output with the fields the table says it sees
/// (`expected`; `temps` the rows' temperature coordinates).
pub fn check(triads: &[Triad], x: &Expected, temps: Option<&[f64]>) -> Vec<Warning> {
    let mut warnings = Vec::new();
    for t in triads {
        if x.of(t.sensor, 0).is_none() {
            continue; // the magnetometer without a dip
        }
        // best orthogonal map (proper or not) from the readings to the expected fields
        let ortho = t.ortho_at(temps);
        let block = |rows: std::ops::Range<usize>| {
            rows.fold(Matrix3::zeros(), |w, i| w + x.of(t.sensor, i).unwrap_or_else(Vector3::zeros) * ortho(i).normalize().transpose())
        };
        let w = crate::base::blocks::fold(t.raw.len(), block, |a, b| *a += b).unwrap_or_else(Matrix3::zeros);
        let svd = w.svd(true, true);
        let (Some(u), Some(vt)) = (svd.u, svd.v_t) else { continue };
        let q = u * vt;
        let mapping = AxisMap::nearest(&(q * t.axes.matrix()));
        if q.determinant() < 0.0 {
            warnings.push(Warning::Mirrored { sensor: t.sensor, mapping });
            continue;
        }
        let angle_deg = ((q.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos().to_degrees();
        if angle_deg > PERMUTED_DEG {
            warnings.push(Warning::AxesOffBody { sensor: t.sensor, angle_deg, mapping });
        }
    }
    warnings
}
