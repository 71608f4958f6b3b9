//! Derivatives of the residual code against central differences, sensitivities against
//! the closed-form shapes of docs/MODEL.md §4.1, and the geometry identities of §1. Seeded
//! pseudo-random points (the crate's own generator), so it runs the same in wasm.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::geometry::{azimuth, inclination, modulo, toolface, wrap_deg, Orientation};
use drillcal::base::model::{gradient, ortho, sf_residual, xa_residual, z_align, za_residual, TriadCal};
use drillcal::profile::sensitivity;
use drillcal::simulate::Rng;
use nalgebra::{Matrix3, Vector3};

fn rand_in(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.uniform()
}

/// Central-difference gradient, step h.
fn fd<const N: usize>(x: &[f64; N], f: impl Fn(&[f64; N]) -> f64, h: f64) -> [f64; N] {
    std::array::from_fn(|k| {
        let (mut a, mut b) = (*x, *x);
        a[k] += h;
        b[k] -= h;
        (f(&a) - f(&b)) / (2.0 * h)
    })
}

fn close<const N: usize>(a: &[f64; N], b: &[f64; N], tol: f64, what: &str) {
    for k in 0..N {
        assert!((a[k] - b[k]).abs() <= tol * (1.0 + b[k].abs()), "{what}[{k}]: dual {} vs fd {}", a[k], b[k]);
    }
}

/// Each residual's dual-number Jacobian (in every parameter and in the reading) agrees
/// with central differences to 1e-7 relative, at 200 random points.
#[test]
fn jacobians_match_finite_differences() {
    let mut rng = Rng::new(11);
    for _ in 0..200 {
        let x: [f64; 12] = std::array::from_fn(|k| match k {
            0 | 3 | 5 => rand_in(&mut rng, 0.5, 2.0),
            1 | 2 | 4 => rand_in(&mut rng, -0.3, 0.3),
            6..=8 => rand_in(&mut rng, -0.2, 0.2),
            _ => rand_in(&mut rng, -1.5, 1.5),
        });
        let sf = |v: &[f64; 12]| sf_residual(&std::array::from_fn(|k| v[k]), &[v[9], v[10], v[11]], 1.3);
        let (_, g) = gradient(&x, |v| sf_residual(&std::array::from_fn(|k| v[k]), &[v[9], v[10], v[11]], 1.3));
        close(&g, &fd(&x, sf, 1e-6), 1e-7, "sf");

        let y: [f64; 5] = [rand_in(&mut rng, -0.5, 0.5), rand_in(&mut rng, -0.5, 0.5), x[9], x[10], x[11]];
        let za = |v: &[f64; 5]| za_residual(v[0], v[1], &[v[2], v[3], v[4]]);
        let (_, g) = gradient(&y, |v| za_residual(v[0], v[1], &[v[2], v[3], v[4]]));
        close(&g, &fd(&y, za, 1e-6), 1e-7, "za");

        let tf = rand_in(&mut rng, -3.0, 3.0);
        let xa = |v: &[f64; 5]| xa_residual(v[0], &[v[2], v[3], v[4]], tf);
        let (_, g) = gradient(&y, |v| xa_residual(v[0], &[v[2], v[3], v[4]], tf));
        close(&g, &fd(&y, xa, 1e-6), 1e-7, "xa");
    }
}

/// The §4.1 shapes at the nominal calibration: r_x², r_x r_y, r_x r_z, r_y², r_y r_z, r_z²,
/// r_x, r_y, r_z (abs), |r_y|, |r_x|, |r_xy| — to 1e-12 at random unit fields.
#[test]
fn sensitivities_are_the_spec_shapes() {
    let mut rng = Rng::new(5);
    for _ in 0..500 {
        let r = Vector3::new(rng.normal(), rng.normal(), rng.normal()).normalize();
        let want =
            [r.x * r.x, r.x * r.y, r.x * r.z, r.y * r.y, r.y * r.z, r.z * r.z, r.x, r.y, r.z, r.y, r.x, r.x.hypot(r.y)].map(f64::abs);
        for k in 0..12 {
            assert!((sensitivity(k, &r) - want[k]).abs() < 1e-12, "param {k}: {} vs {}", sensitivity(k, &r), want[k]);
        }
    }
}

/// §1: closed-form gravity, tool face α_I, inclination α_M, azimuth α_O, RᵀR = I,
/// and h_B(α_I, α_M)/H = g_B(α_I, α_M + δ − 90°)/G, at 1000 random angles.
#[test]
fn geometry_identities() {
    let mut rng = Rng::new(3);
    for _ in 0..1000 {
        let (ai, am, ao, dip) = (
            rand_in(&mut rng, -180.0, 180.0),
            rand_in(&mut rng, 1.0, 179.0),
            rand_in(&mut rng, 0.0, 360.0),
            rand_in(&mut rng, -89.0, 89.0),
        );
        let o = Orientation::new(ai, am, ao);
        let r = o.rotation();
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14 && (r.determinant() - 1.0).abs() < 1e-14);
        let (a, m) = (ai.to_radians(), am.to_radians());
        let g = o.gravity();
        assert!((g - Vector3::new(-m.sin() * a.cos(), m.sin() * a.sin(), m.cos())).norm() < 1e-14);
        assert!(wrap_deg(toolface(&g).to_degrees() - ai, 360.0).abs() < 1e-9);
        assert!((inclination(&g).to_degrees() - am).abs() < 1e-9);
        let az = azimuth(&g, &o.field(dip)).expect("defined off vertical").to_degrees();
        assert!(wrap_deg(az - ao, 360.0).abs() < 1e-8, "azimuth {az} vs α_O {ao}");
        let h = Orientation::new(ai, am, 0.0).field(dip);
        let shifted = Orientation::new(ai, am + dip - 90.0, 0.0).gravity();
        assert!((h - shifted).norm() < 1e-14, "the §1 identity");
        assert!((drillcal::base::geometry::dip(&g, &o.field(dip)).to_degrees() - dip).abs() < 1e-9);
    }
}

/// The angle modulo without `fmod` is `rem_euclid` bit for bit, at the edges too.
#[test]
fn modulo_is_rem_euclid_bit_for_bit() {
    let mut rng = Rng::new(4);
    for period in [360.0, 180.0, std::f64::consts::TAU, 1e-3] {
        let mut xs = vec![0.0, -0.0, period, -period, 2.0 * period, -2.0 * period, f64::MIN_POSITIVE, -f64::MIN_POSITIVE, 1e300, -1e300];
        xs.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, period * (1.0 - f64::EPSILON), -period * (1.0 - f64::EPSILON)]);
        xs.extend((0..2000).map(|_| rand_in(&mut rng, -3.0 * period, 3.0 * period)));
        for x in xs {
            let (got, want) = (modulo(x, period), x.rem_euclid(period));
            assert!(got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()), "{x} mod {period}: {got} vs {want}");
        }
    }
}

/// A = R·M round trip: from_matrix then a_matrix, and apply() = A·(raw − b).
#[test]
fn calibration_matrix_round_trip() {
    let mut rng = Rng::new(9);
    for _ in 0..200 {
        let a = Matrix3::identity() + Matrix3::from_fn(|_, _| 0.1 * rng.normal());
        let b = [rng.normal(), rng.normal(), rng.normal()];
        let cal = TriadCal::from_matrix(&a, b).expect("det > 0");
        assert!((cal.a_matrix() - a).norm() < 1e-12);
        assert!(cal.m[0] > 0.0 && cal.m[3] > 0.0 && cal.m[5] > 0.0);
        let raw = Vector3::new(rng.normal(), rng.normal(), rng.normal());
        assert!((cal.apply(&raw) - a * (raw - Vector3::from(b))).norm() < 1e-12);
        assert!((cal.corrector()(&raw) - cal.apply(&raw)).norm() < 1e-14);
        let c = ortho(&cal.sf(), &[raw.x, raw.y, raw.z]);
        let zc = z_align(cal.phi, cal.theta, &c);
        assert!((Vector3::from(drillcal::base::model::x_align(cal.psi, &zc)) - cal.apply(&raw)).norm() < 1e-12);
    }
    assert!(TriadCal::from_matrix(&Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)), [0.0; 3]).is_none());
}

/// The exact derivatives the hot loops use equal the dual-number derivatives of the one
/// residual code, to 1e-13, at random parameters, readings and angles (seeded).
#[test]
fn analytic_derivatives_equal_the_dual_numbers() {
    use drillcal::base::model::{sf_residual_grad, xa_residual_grad, za_residual_grad};
    let mut rng = drillcal::base::rng::Rng::new(7);
    let mut u = || rng.uniform() * 2.0 - 1.0;
    for _ in 0..200 {
        let p: [f64; 9] =
            [1.0 + 0.1 * u(), 0.05 * u(), 0.05 * u(), 1.0 + 0.1 * u(), 0.05 * u(), 1.0 + 0.1 * u(), 0.1 * u(), 0.1 * u(), 0.1 * u()];
        let r = [u(), u(), u()];
        let (phi, theta, psi, tf) = (0.3 * u(), 0.3 * u(), 3.0 * u(), 3.0 * u());
        let x: [f64; 12] = std::array::from_fn(|k| if k < 9 { p[k] } else { r[k - 9] });
        let (e, g) = gradient(&x, |v| sf_residual(&std::array::from_fn(|k| v[k]), &[v[9], v[10], v[11]], 1.3));
        let (e2, gp, gr) = sf_residual_grad(&p, &r, 1.3);
        assert!((e - e2).abs() < 1e-15);
        for k in 0..12 {
            let a = if k < 9 { gp[k] } else { gr[k - 9] };
            assert!((a - g[k]).abs() < 1e-13, "sf {k}: {a} vs {}", g[k]);
        }
        let c = ortho(&p, &r);
        let (z, g) = gradient(&[phi, theta, c[0], c[1], c[2]], |v| za_residual(v[0], v[1], &[v[2], v[3], v[4]]));
        let an = drillcal::base::model::Angles::new(phi, theta, psi);
        let (z2, ga, gc) = za_residual_grad(&an, &c);
        assert!((z - z2).abs() < 1e-15);
        for k in 0..5 {
            let a = if k < 2 { ga[k] } else { gc[k - 2] };
            assert!((a - g[k]).abs() < 1e-13, "za {k}: {a} vs {}", g[k]);
        }
        let (w, g) = gradient(&[psi, phi, theta, c[0], c[1], c[2]], |v| xa_residual(v[0], &z_align(v[1], v[2], &[v[3], v[4], v[5]]), tf));
        let (w2, gpsi, ga, gc) = xa_residual_grad(&an, &c, (tf.sin(), tf.cos()));
        assert!((w - w2).abs() < 1e-15);
        let all = [gpsi, ga[0], ga[1], gc[0], gc[1], gc[2]];
        for k in 0..6 {
            assert!((all[k] - g[k]).abs() < 1e-13, "xa {k}: {} vs {}", all[k], g[k]);
        }
    }
}
