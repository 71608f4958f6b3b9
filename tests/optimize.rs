//! Common profiles designed from the information of the calibrator's residuals.
// the Monte Carlo checks below are native only; their helpers are unused in wasm
#![cfg_attr(target_arch = "wasm32", allow(unused_imports, dead_code))]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::geometry::Orientation;
use drillcal::base::model::PARAM_NAMES;
use drillcal::calibrate::{calibrate, Options};
use drillcal::design::accuracy::{monte_carlo_over, predict, summarize_over, AccuracyOptions};
use drillcal::design::optimize::{compare, optimize, OptimizeOptions, Optimized};
use drillcal::simulate::{read_module, ErrorSizes, Rng, SimOptions, TriadTruth};

fn list(o: &Optimized) -> Vec<Orientation> {
    o.orientations.iter().map(|s| Orientation::new(s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg)).collect()
}

/// 3 stations × 4 rolls: the worst sensor-frame std at equal total time (×√(12/24)) is at
/// most 0.75 σ for both sensors at every dip from −90° to 90° in 5° steps; the worst
/// alignment-angle std is reported beside it (and is below the dual profile's).
#[test]
fn worst_sensor_frame_std_at_most_075_sigma_everywhere() {
    let step = if cfg!(target_arch = "wasm32") { 30 } else { 5 };
    let mut worst: f64 = 0.0;
    for d in (-90i32..=90).step_by(step) {
        let o = optimize(d as f64, &OptimizeOptions::default()).expect("optimize");
        assert_eq!(o.orientations.len(), 12);
        assert!(o.worst_sf_std_g <= 0.75 && o.worst_sf_std_h <= 0.75, "dip {d}: {} / {}", o.worst_sf_std_g, o.worst_sf_std_h);
        assert!(
            o.worst_alignment_std_deg.is_finite() && o.worst_alignment_std_deg < 30.0,
            "dip {d}: alignment {}°/σ",
            o.worst_alignment_std_deg
        );
        worst = worst.max(o.worst_sf_std_g).max(o.worst_sf_std_h);
    }
    eprintln!("worst sensor-frame std over all dips: {worst:.3} σ");
}

#[test]
fn deterministic_and_better_than_dual_and_common() {
    let a = optimize(73.0, &OptimizeOptions::default()).expect("a");
    let b = optimize(73.0, &OptimizeOptions::default()).expect("b");
    assert_eq!(a.objective, b.objective);
    let c = compare(73.0, &OptimizeOptions::default(), &Default::default()).expect("compare");
    let names: Vec<&str> = c.candidates.iter().map(|x| x.name).collect();
    assert_eq!(names, ["optimized", "dual", "common", "paper common"]);
    let opt = &c.candidates[0];
    for other in &c.candidates[1..] {
        assert!(
            opt.worst_equal_time < 0.75 * other.worst_equal_time,
            "{}: {} vs {}",
            other.name,
            opt.worst_equal_time,
            other.worst_equal_time
        );
        assert!(other.time_to_match_s > 2.0 * opt.time_to_match_s, "{}", other.name);
    }
    let e = optimize(73.0, &OptimizeOptions { rolls: 2, ..Default::default() }).expect_err("2 rolls").to_string();
    assert!(e.starts_with("rolls: must be between 3 and 12"), "{e}");
}

/// 500 modules through the real calibrator over the optimized profile, at 73° and 10°:
/// every parameter's observed RMS error within 10 % of the prediction.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn monte_carlo_agrees_500() {
    let o = AccuracyOptions::default();
    for dip in [73.0, 10.0] {
        let opt = list(&optimize(dip, &OptimizeOptions::default()).expect("optimize"));
        let p = predict(&opt, dip, o.noise_g, o.noise_h).expect("predict");
        let sums = monte_carlo_over(&[opt.clone(), opt], dip, &o, 0, 500).expect("mc");
        let m = summarize_over(&sums, [&p, &p]);
        let mut w: f64 = 0.0;
        for s in 0..2 {
            for k in 0..12 {
                w = w.max((m.observed_rms[0][s][k] / m.predicted_std[0][s][k] - 1.0).abs());
            }
        }
        assert!(w < 0.10, "dip {dip}: worst |observed/predicted − 1| = {w:.3}");
    }
}

/// The calibrate issue's recovery test over the optimized profile: 400 modules, share
/// within 1 reported standard error in [64 %, 73 %], within 3 in ≥ 99.3 %.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn optimized_profile_passes_recovery() {
    let (mut n, mut in1, mut in3) = (0usize, 0usize, 0usize);
    for (i, dip) in [73.0, 30.0, 0.0, -45.0].into_iter().enumerate() {
        let opt = list(&optimize(dip, &OptimizeOptions::default()).expect("optimize"));
        for seed in 0..100u64 {
            let mut rng = Rng::new(77_000 + 100 * i as u64 + seed);
            let acc = TriadTruth::random(&mut rng, &ErrorSizes::default(), 1e-3, 1.0);
            let mag = TriadTruth::random(&mut rng, &ErrorSizes::default(), 1e-3, 1.0);
            let s = read_module(&SimOptions { dip_deg: dip, ..Default::default() }, acc, mag, &opt, &mut rng);
            let r = calibrate(&s.samples(), &Options { dip_deg: Some(dip), ..Default::default() }).expect("calibrate");
            assert_eq!(r.steps_run, [drillcal::base::params::Step::Sf, drillcal::base::params::Step::Za, drillcal::base::params::Step::Xa]);
            for (t, truth) in
                [(r.accelerometer.as_ref().expect("g"), &s.accelerometer), (r.magnetometer.as_ref().expect("h"), &s.magnetometer)]
            {
                let (e, w, cov) = (t.cal.params(), truth.cal.params(), t.covariance.clone().expect("cov"));
                for k in 0..12 {
                    let se = if k < 9 { t.std_err[PARAM_NAMES[k]].expect("se") } else { cov[(k, k)].sqrt() };
                    let z = (e[k] - w[k]) / se;
                    n += 1;
                    in1 += (z.abs() <= 1.0) as usize;
                    in3 += (z.abs() <= 3.0) as usize;
                }
            }
        }
    }
    let (p1, p3) = (in1 as f64 / n as f64, in3 as f64 / n as f64);
    eprintln!("optimized profile: {:.2} % within 1σ, {:.2} % within 3σ over {n}", 100.0 * p1, 100.0 * p3);
    assert!((0.64..=0.73).contains(&p1) && p3 >= 0.993, "{p1} {p3}");
}
