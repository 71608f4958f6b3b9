//! The start of step 1 (docs/MODEL.md §3.1): the quadric through the readings by linear
//! least squares (the smallest eigenvector of DᵀD), its shape matrix's Cholesky factor as
//! the upper-triangular M and its centre as b.

use crate::base::blocks;
use nalgebra::{Matrix3, SMatrix, SymmetricEigen, Vector3};

type Mat10 = SMatrix<f64, 10, 10>;

/// Mean and RMS distance from the mean of the readings.
pub fn centre_and_spread(r: &[[f64; 3]]) -> (Vector3<f64>, f64) {
    let n = r.len() as f64;
    let c0 = r.iter().fold(Vector3::zeros(), |a, x| a + Vector3::from(*x)) / n;
    let s0 = (r.iter().map(|x| (Vector3::from(*x) - c0).norm_squared()).sum::<f64>() / n).sqrt();
    (c0, s0)
}

/// `[m_xx, m_xy, m_xz, m_yy, m_yz, m_zz, b_x, b_y, b_z]` of the ellipsoid through the
/// readings scaled to the field modulus; `None` when the quadric is not an ellipsoid
/// (degenerate data).
pub fn start(r: &[[f64; 3]], field: f64) -> Option<[f64; 9]> {
    let (c0, s0) = centre_and_spread(r);
    if s0.is_nan() || s0 <= 0.0 {
        return None;
    }
    let mut dtd = blocks::fold(
        r.len(),
        |rows| {
            // the lower triangle of Σ d dᵀ, two rows per turn (each sum adds row i before
            // i + 1, as a rank-one update per row would)
            let mut m = Mat10::zeros();
            let d = |i: usize| {
                let v = (Vector3::from(r[i]) - c0) / s0;
                let (x, y, z) = (v.x, v.y, v.z);
                [x * x, y * y, z * z, 2.0 * x * y, 2.0 * x * z, 2.0 * y * z, 2.0 * x, 2.0 * y, 2.0 * z, 1.0]
            };
            let end = rows.end;
            for i in rows.step_by(2) {
                let (a, b) = (d(i), if i + 1 < end { d(i + 1) } else { [0.0; 10] });
                for c in 0..10 {
                    for k in c..10 {
                        m[(k, c)] = m[(k, c)] + a[c] * a[k] + b[c] * b[k];
                    }
                }
            }
            m
        },
        |a, b| *a += b,
    )?;
    dtd.fill_upper_triangle_with_lower_triangle();
    let eig = SymmetricEigen::new(dtd);
    let mut order: Vec<usize> = (0..10).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let lmax = eig.eigenvalues.max();
    if eig.eigenvalues[order[1]] < 1e-10 * lmax {
        return None; // more than one quadric fits: the data do not pin an ellipsoid
    }
    let q = eig.eigenvectors.column(order[0]);
    let qm = Matrix3::new(q[0], q[3], q[4], q[3], q[1], q[5], q[4], q[5], q[2]);
    let pv = Vector3::new(q[6], q[7], q[8]);
    let center = -qm.try_inverse()? * pv;
    let t = center.dot(&(qm * center)) - q[9];
    let shape = qm / t;
    // raw coordinates: (r − b)ᵀ (F²·shape/s0²) (r − b) = F²
    let chol = (shape * (field * field / (s0 * s0))).cholesky()?;
    let m = chol.l().transpose();
    let b = c0 + center * s0;
    Some([m[(0, 0)], m[(0, 1)], m[(0, 2)], m[(1, 1)], m[(1, 2)], m[(2, 2)], b.x, b.y, b.z])
}
