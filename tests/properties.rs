//! Property tests (proptest): geometry identities over random angles and the
//! calibrator's totality (any finite input gives Ok or a typed error, never a panic).
#![cfg(not(target_arch = "wasm32"))]

use drillcal::calibrate::{calibrate, Options};
use drillcal::samples::Samples;
use drillcal::geometry::Orientation;
use proptest::prelude::*;

proptest! {
    // fixed seed: the same cases on every run (CI reproducible); failures persist in a regressions file
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(20261214), ..ProptestConfig::default() })]

    /// SPEC 1: with α_O = 0, h_B(α_I, α_M)/H = g_B(α_I, α_M + δ − 90°)/G.
    #[test]
    fn magnetometer_is_shifted_accelerometer(ai in -720.0f64..720.0, am in -360.0f64..360.0, dip in -90.0f64..=90.0) {
        let h = Orientation::new(ai, am, 0.0).field(dip);
        let g = Orientation::new(ai, am + dip - 90.0, 0.0).gravity();
        prop_assert!((h - g).norm() < 1e-12);
    }

    /// simulate → calibrate round trip over random modules, dips and profiles: the three
    /// steps run and every parameter is within 6 standard deviations of the truth (the
    /// linearized covariance at the simulated noise; the estimated noise is tested by the
    /// coverage tests — with 12 rows its few degrees of freedom make rare 6σ̂ excursions).
    #[test]
    fn simulate_calibrate_round_trip(seed in 0u64..1_000_000, dip in -90.0f64..=90.0, dual in any::<bool>(), noise in 1e-4f64..3e-3) {
        let o = drillcal::simulate::SimOptions { dip_deg: dip, profile: if dual { "dual" } else { "common" }.into(), seed, noise_g: noise, noise_h: noise, ..Default::default() };
        let sim = drillcal::simulate::simulate(&o).expect("simulate");
        let r = calibrate(&sim.samples(), &Options { dip_deg: Some(dip), ..Default::default() });
        let r = match r { Ok(r) => r, Err(e) => { prop_assert!(false, "dip {dip} {}: {e}", o.profile); unreachable!() } };
        prop_assert_eq!(&r.steps_run, &vec![drillcal::params::Step::Sf, drillcal::params::Step::Za, drillcal::params::Step::Xa]);
        for (t, truth) in [(r.accelerometer.as_ref(), &sim.accelerometer), (r.magnetometer.as_ref(), &sim.magnetometer)] {
            let t = t.expect("triad");
            let (e, w, cov) = (t.cal.params(), truth.cal.params(), t.unit_covariance.expect("cov"));
            for k in 0..12 {
                let se = cov[(k, k)].sqrt() * noise;
                prop_assert!((e[k] - w[k]).abs() <= 6.0 * se, "dip {} param {}: {} vs {} ± {}", dip, k, e[k], w[k], se);
            }
        }
    }

    /// Any finite readings and angles: Ok or a typed error, never a panic.
    #[test]
    fn calibrate_is_total(
        rows in proptest::collection::vec((proptest::array::uniform3(-1e3f64..1e3), proptest::array::uniform3(-1e3f64..1e3), proptest::array::uniform3(-400.0f64..400.0)), 0..40),
        angles in any::<bool>(),
        dip in proptest::option::of(-90.0f64..=90.0),
    ) {
        let s = Samples {
            lines: (2..rows.len() + 2).collect(),
            g: Some(rows.iter().map(|r| r.0).collect()),
            h: Some(rows.iter().map(|r| r.1).collect()),
            angles: if angles { Some(rows.iter().map(|r| r.2).collect()) } else { None },
            ..Default::default()
        };
        let _ = calibrate(&s, &Options { dip_deg: dip, ..Default::default() });
    }
}
