//! What the common profile costs in accuracy. Predictions from the information of the
//! calibrator's own residuals, checked against figures computed independently, pinned at
//! the paper's three dips, and against Monte Carlo runs through the real calibrator.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::design::accuracy::{compare, monte_carlo, predict, summarize, AccuracyOptions};
use drillcal::profile::{Profile, Station, Timing};

fn worst_sf(v: &[f64]) -> f64 {
    v[..9].iter().cloned().fold(0.0, f64::max)
}

fn list(l: &[Station]) -> Vec<drillcal::base::geometry::Orientation> {
    l.iter().map(Station::orientation).collect()
}

/// An independent table (sensor-frame step, unit field, σ per reading; equal total time scales
/// a K-orientation profile by √(K/24)): dual 1.24/1.34 σ at 73°, 1.43/1.50 at 45°,
/// 1.61/1.61 at 0°; the paper's common 1.22/1.45 at 73°, and singular at 0°. To 0.01 σ.
#[test]
fn independent_reference_figures() {
    for (dip, g, h) in [(73.0, 1.24, 1.34), (45.0, 1.43, 1.50), (0.0, 1.61, 1.61)] {
        let p = Profile::new(dip, &Timing::default()).expect("profile");
        let d = predict(&list(&p.profiles.dual), dip, 1.0, 1.0).expect("dual");
        assert!(
            (worst_sf(&d.std_g) - g).abs() < 0.01 && (worst_sf(&d.std_h) - h).abs() < 0.01,
            "dip {dip}: {} / {}",
            worst_sf(&d.std_g),
            worst_sf(&d.std_h)
        );
    }
    let p = Profile::new(73.0, &Timing::default()).expect("profile");
    let c = predict(&list(&p.profiles.paper_common), 73.0, 1.0, 1.0).expect("common");
    let f = (c.orientations as f64 / 24.0).sqrt();
    assert!((f * worst_sf(&c.std_g) - 1.22).abs() < 0.01 && (f * worst_sf(&c.std_h) - 1.45).abs() < 0.01);
    let p = Profile::new(0.0, &Timing::default()).expect("profile");
    assert!(predict(&list(&p.profiles.paper_common), 0.0, 1.0, 1.0).is_err(), "the paper's common list is singular at 0°");
}

/// common/dual standard-deviation ratios, pinned (4 decimals) at 73°, 61°50′, 45°:
/// (dip, equal dwell G[12], H[12], survey [inc, az, tf], equal time G, H, survey).
#[allow(clippy::type_complexity, clippy::approx_constant)] // measured ratios, not constants
const PINNED: [(f64, [f64; 12], [f64; 12], [f64; 3], [f64; 12], [f64; 12], [f64; 3]); 3] = [
    (
        73.0,
        [1.4001, 1.3947, 1.5039, 1.4019, 1.4421, 1.4365, 1.4224, 1.4118, 1.4429, 1.4018, 1.4018, 1.4025],
        [1.4104, 1.3940, 1.6424, 1.4104, 1.5293, 1.4368, 1.5584, 1.4969, 1.4427, 1.4053, 1.4053, 1.4045],
        [1.4443, 1.4455, 1.4305],
        [0.9900, 0.9862, 1.0634, 0.9913, 1.0197, 1.0158, 1.0058, 0.9983, 1.0203, 0.9912, 0.9912, 0.9918],
        [0.9973, 0.9857, 1.1613, 0.9973, 1.0814, 1.0160, 1.1020, 1.0585, 1.0201, 0.9937, 0.9937, 0.9932],
        [1.0213, 1.0221, 1.0115],
    ),
    (
        61.833333333333336,
        [1.3834, 1.3693, 1.5972, 1.3792, 1.4547, 1.5605, 1.4113, 1.3903, 1.5065, 1.3792, 1.3792, 1.3882],
        [1.4209, 1.3674, 2.1213, 1.4145, 1.8382, 1.6055, 1.9385, 1.7679, 1.5801, 1.3959, 1.3959, 1.4028],
        [1.4790, 1.4623, 1.4429],
        [0.9782, 0.9682, 1.1294, 0.9752, 1.0286, 1.1034, 0.9979, 0.9831, 1.0652, 0.9753, 0.9753, 0.9816],
        [1.0048, 0.9669, 1.5000, 1.0002, 1.2998, 1.1353, 1.3707, 1.2501, 1.1173, 0.9870, 0.9870, 0.9920],
        [1.0458, 1.0340, 1.0203],
    ),
    (
        45.0,
        [2.0985, 1.4241, 1.9038, 1.9793, 1.6412, 1.5811, 2.0213, 1.9116, 1.8098, 1.6664, 1.7103, 1.5135],
        [1.5781, 1.3521, 3.7162, 1.5403, 2.9271, 2.4500, 3.4125, 2.8734, 2.6634, 1.3998, 1.3998, 1.4865],
        [1.9027, 1.9362, 1.9289],
        [1.4207, 0.9641, 1.2889, 1.3400, 1.1111, 1.0704, 1.3684, 1.2941, 1.2252, 1.1282, 1.1579, 1.0246],
        [1.0684, 0.9154, 2.5159, 1.0428, 1.9817, 1.6587, 2.3103, 1.9453, 1.8032, 0.9477, 0.9477, 1.0064],
        [1.2881, 1.3108, 1.3059],
    ),
];

#[test]
fn ratios_pinned_at_the_papers_dips() {
    for (dip, dg, dh, ds, tg, th, ts) in PINNED {
        let c = compare(dip, &AccuracyOptions::default()).expect("compare");
        let pairs: [(&[f64], &[f64]); 6] = [
            (&c.ratio_equal_dwell.g, &dg),
            (&c.ratio_equal_dwell.h, &dh),
            (&c.ratio_equal_dwell.survey, &ds),
            (&c.ratio_equal_time.g, &tg),
            (&c.ratio_equal_time.h, &th),
            (&c.ratio_equal_time.survey, &ts),
        ];
        for (got, want) in pairs {
            for (a, b) in got.iter().zip(want) {
                assert!((a - b).abs() < 6e-5, "dip {dip}: {a} vs pinned {b}");
            }
        }
        // equal total time is equal dwell scaled by sqrt(N_common / N_dual)
        let f = (c.common_equal_dwell.orientations as f64 / c.dual.orientations as f64).sqrt();
        assert!((c.ratio_equal_time.g[0] - f * c.ratio_equal_dwell.g[0]).abs() < 1e-9);
    }
}

/// N = 500 modules at 73°: every parameter's observed RMS error (both profiles, both
/// sensors) within 10 % of the prediction, survey angles within 10 %.
#[test]
fn monte_carlo_agrees_with_prediction_500() {
    let o = AccuracyOptions::default();
    let c = compare(73.0, &o).expect("compare");
    let m = summarize(&monte_carlo(73.0, &o, 0, 500).expect("mc"), &c);
    assert!(m.worst_relative_deviation < 0.10, "worst |observed/predicted − 1| = {:.3}", m.worst_relative_deviation);
    for p in 0..2 {
        for (obs, pred) in m.survey_observed_rms_deg[p].iter().zip(&m.survey_predicted_std_deg[p]) {
            for i in 0..3 {
                assert!((obs[i] / pred[i] - 1.0).abs() < 0.10, "survey {i}: {} vs {}", obs[i], pred[i]);
            }
        }
    }
}

/// Smaller N = 100 at 45° and at the equator (cross-axis pairing): within 25 % (the RMS
/// of 100 draws has ~7 % relative sampling error; 48 comparisons).
#[test]
fn monte_carlo_agrees_with_prediction_100() {
    let o = AccuracyOptions::default();
    for dip in [45.0, 0.0] {
        let c = compare(dip, &o).expect("compare");
        let m = summarize(&monte_carlo(dip, &o, 10_000, 100).expect("mc"), &c);
        assert!(m.worst_relative_deviation < 0.25, "dip {dip}: {:.3}", m.worst_relative_deviation);
    }
}

#[test]
fn bad_accuracy_inputs() {
    assert!(compare(73.0, &AccuracyOptions { noise_g: 0.0, noise_h: 1e-3 }).expect_err("zero").to_string().starts_with("noise-g: "));
    assert!(compare(95.0, &AccuracyOptions::default()).expect_err("dip").to_string().starts_with("dip: "));
}
