//! Calibration against simulated modules with known truth (fixed seeds) and against
//! the real SAP6 data. Runs natively and in headless Chromium.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::params::{Sensor, Step, PARAM_NAMES};
use drillcal::calibrate::Warning;
use drillcal::calibrate::{calibrate, calibrate_csv, Options, Report, TriadReport};
use drillcal::simulate::{simulate, SimOptions, TriadTruth};

/// A mapping as the CLI reads `--g-axes`.
fn axes(text: &str) -> drillcal::base::axes::AxisMap {
    drillcal::base::axes::AxisMap::parse(text, drillcal::base::error::Parameter::GAxes).expect("a mapping")
}

/// Normalized errors (estimate − truth)/σ̂ of the twelve parameters of a triad.
fn z_scores(t: &TriadReport, truth: &TriadTruth) -> Vec<f64> {
    let (est, tr) = (t.cal.params(), truth.cal.params());
    let cov = t.covariance.clone().expect("covariance");
    (0..12)
        .map(|k| {
            let se = if k < 9 { t.std_err[PARAM_NAMES[k]].expect("std err") } else { cov[(k, k)].sqrt() };
            let d =
                if k < 9 { est[k] - tr[k] } else { drillcal::base::geometry::wrap_deg((est[k] - tr[k]).to_degrees(), 360.0).to_radians() };
            d / se
        })
        .collect()
}

fn run(dip: f64, profile: &str, seed: u64, noise: f64) -> (Report, drillcal::simulate::Simulation) {
    let o = SimOptions { dip_deg: dip, profile: profile.into(), seed, noise_g: noise, noise_h: noise, ..Default::default() };
    let sim = simulate(&o).expect("simulate");
    let r = calibrate(&sim.samples(), &Options { dip_deg: Some(dip), ..Default::default() }).expect("calibrate");
    (r, sim)
}

/// 200 seeded modules at five dips, dual and common profiles: the share of the 24
/// parameters within 1 reported standard error of the truth is in [64 %, 73 %]
/// (68.3 % expected; ±4.5 % is ~7 binomial σ for 4800 draws less their correlation),
/// within 3 in ≥ 99.3 %; the noise estimate (dof-corrected residual, raw units) is
/// within 10 % of the simulated noise in the pool.
#[test]
fn truth_recovered_and_uncertainty_honest() {
    let (mut n, mut in1, mut in3) = (0usize, 0usize, 0usize);
    let (mut noise2, mut sim2, mut count) = (0.0, 0.0, 0.0);
    for seed in 0..200u64 {
        let profile = if seed % 2 == 0 { "dual" } else { "common" };
        let dip = [73.0, 45.0, 20.0, -35.0, -80.0, 61.8, 30.0, 0.0, -60.0, -10.0][seed as usize % 10];
        let noise = [5e-4, 1e-3, 2e-3][seed as usize % 3];
        let (r, sim) = run(dip, profile, 1000 + seed, noise);
        assert_eq!(r.steps_run, [Step::Sf, Step::Za, Step::Xa], "seed {seed}");
        for (t, truth) in [(r.accelerometer.as_ref(), &sim.accelerometer), (r.magnetometer.as_ref(), &sim.magnetometer)] {
            let t = t.expect("triad");
            for z in z_scores(t, truth) {
                n += 1;
                in1 += (z.abs() <= 1.0) as usize;
                in3 += (z.abs() <= 3.0) as usize;
            }
            noise2 += t.noise_estimate.powi(2);
            sim2 += noise * noise;
            count += 1.0;
        }
    }
    let (p1, p3) = (in1 as f64 / n as f64, in3 as f64 / n as f64);
    eprintln!("coverage over {n} parameter estimates: {:.2} % within 1σ, {:.2} % within 3σ", 100.0 * p1, 100.0 * p3);
    assert!((0.64..=0.73).contains(&p1), "within 1σ: {p1:.4}");
    assert!(p3 >= 0.993, "within 3σ: {p3:.4}");
    let ratio = (noise2 / sim2).sqrt();
    eprintln!("pooled noise estimate / simulated noise = {ratio:.4}");
    assert!((ratio - 1.0).abs() < 0.10, "noise estimate / simulated noise = {ratio:.4} (pooled over {count} triads)");
}

/// Noise-free readings: every parameter recovered to 1e-9 (angles 1e-9 rad), at dips
/// over the whole range, for both profiles; quality figures are zero.
#[test]
fn exact_recovery_without_noise() {
    for dip in [-80.0, -45.0, -10.0, 30.0, 73.0, 89.0] {
        for profile in ["dual", "common"] {
            let (r, sim) = run(dip, profile, 42, 0.0);
            for (t, truth) in
                [(r.accelerometer.as_ref().expect("g"), &sim.accelerometer), (r.magnetometer.as_ref().expect("h"), &sim.magnetometer)]
            {
                let (e, w) = (t.cal.params(), truth.cal.params());
                for k in 0..12 {
                    assert!((e[k] - w[k]).abs() < 1e-9, "dip {dip} {profile} {}: {} vs {}", PARAM_NAMES[k], e[k], w[k]);
                }
            }
            let q = &r.quality;
            assert!(q.g_modulus_error_rms.expect("g") < 1e-12 && q.h_modulus_error_rms.expect("h") < 1e-12);
            assert!((q.dip_mean_deg.expect("dip") - dip).abs() < 1e-9 && q.dip_std_deg.expect("std") < 1e-9);
            assert!(q.azimuth_error_rms_deg.expect("az") < 1e-7 && q.toolface_error_rms_deg.expect("tf") < 1e-7);
        }
    }
}

/// The CSV text path gives the same result as the in-memory samples.
#[test]
fn csv_round_trip() {
    let o = SimOptions { dip_deg: 73.0, profile: "dual".into(), seed: 5, ..Default::default() };
    let sim = simulate(&o).expect("simulate");
    let opts = Options { dip_deg: Some(73.0), corrected_csv: true, ..Default::default() };
    let a = calibrate_csv(&sim.csv(), &opts).expect("csv");
    let b = calibrate(&sim.samples(), &opts).expect("samples");
    let (ca, cb) = (a.accelerometer.expect("g").cal.params(), b.accelerometer.expect("g").cal.params());
    for k in 0..12 {
        assert!((ca[k] - cb[k]).abs() < 1e-8, "{}", PARAM_NAMES[k]); // CSV keeps 9 decimals
    }
    let csv = a.corrected_csv.expect("corrected");
    assert_eq!(csv.lines().next(), Some("line,ai,am,ao,gx,gy,gz,hx,hy,hz"));
    assert_eq!(csv.lines().count(), 25);
    assert_eq!(a.quality.rows[0].line, 3);
}

/// A triad read in the specific-force convention (+1 g pointing up, mapping -X-Y-Z) is
/// mirrored: the calibrator says so and gives the mapping; with it, the fit is exact.
#[test]
fn mirrored_triad_is_reported_with_its_fix() {
    let o = SimOptions { dip_deg: 73.0, profile: "dual".into(), seed: 8, noise_g: 0.0, noise_h: 0.0, ..Default::default() };
    let sim = simulate(&o).expect("simulate");
    let mut s = sim.samples();
    if let Some(g) = s.g.as_mut() {
        g.iter_mut().for_each(|r| *r = r.map(|x| -x));
    }
    let r = calibrate(&s, &Options { dip_deg: Some(73.0), ..Default::default() }).expect("runs");
    let mirrored = Warning::Mirrored { sensor: Sensor::Accelerometer, mapping: axes("-X-Y-Z") };
    assert!(r.warnings.contains(&mirrored), "{:?}", r.warnings);
    assert!(mirrored.to_string().starts_with("accelerometer: the triad is mirrored (left-handed)"), "{mirrored}");
    let fixed = calibrate(&s, &Options { dip_deg: Some(73.0), g_axes: Some(axes("-X-Y-Z")), ..Default::default() }).expect("fixed");
    assert!(fixed.warnings.is_empty(), "{:?}", fixed.warnings);
    assert!(fixed.quality.toolface_error_rms_deg.expect("tf") < 1e-6);
}

const SAP6_BB: &str = include_str!("data/sap6/BB.csv");
const SAP6_HC: &str = include_str!("data/sap6/HC.csv");

/// Real data (tests/data/sap6, PROVENANCE.md): with the documented mappings the sensor
/// frame and roll groups run, the relative alignment too, and the mean dip is about
/// +68° (67°–69°) with a spread under 0.5°; residual RMS is reported in the raw µT.
#[test]
fn sap6_with_mappings() {
    for text in [SAP6_BB, SAP6_HC] {
        let o = Options { g_axes: Some(axes("-Y+Z-X")), h_axes: Some(axes("+X-Z+Y")), ..Default::default() };
        let r = calibrate_csv(text, &o).expect("calibrates");
        assert_eq!(r.steps_run, [Step::Sf, Step::Za, Step::Relative]);
        let q = &r.quality;
        let dip = q.dip_mean_deg.expect("dip");
        assert!((67.0..69.0).contains(&dip), "mean dip {dip}");
        assert!(q.dip_std_deg.expect("std") < 0.5, "dip std {:?}", q.dip_std_deg);
        let h = r.magnetometer.as_ref().expect("h");
        // field residual in µT: a real instrument, a few hundredths to a tenth of a µT
        assert!((0.005..0.2).contains(&h.residual_rms_raw), "h residual {} µT", h.residual_rms_raw);
        // the 8 static shots leave two of them alone in their directions: said, not hidden
        assert!(r.warnings.iter().all(|w| matches!(w, Warning::Untestable { .. })), "{:?}", r.warnings);
        assert_eq!(q.roll_groups.len(), 2);
        assert!(q.roll_inclination_spread_deg_max.expect("spread") < 1.5);
    }
}

/// Without the mappings the triads roll about their x axes and do not share axes: the dip
/// spread is tens of degrees; the warnings suggest mappings (the accelerometer's puts its
/// roll axis on z, the magnetometer's matches it), and with them the calibration is
/// clean: no warning, dip about +68° ± < 0.5°.
#[test]
fn sap6_without_mappings_warns_and_suggests() {
    let r = calibrate_csv(SAP6_BB, &Options::default()).expect("calibrates");
    let std = r.quality.dip_std_deg.expect("std");
    assert!(std > 10.0, "dip std {std}");
    let w = r.warnings.iter().find(|w| matches!(w, Warning::AxesNotShared { .. })).expect("warning");
    assert!(w.to_string().contains("do not share axes. Mapping the magnetometer by"), "{w}");
    let suggested =
        |s: Sensor| r.warnings.iter().filter_map(|w| w.suggested_mapping()).filter(|m| m.0 == s).map(|m| m.1).collect::<Vec<_>>();
    let (g, h) = (suggested(Sensor::Accelerometer), suggested(Sensor::Magnetometer));
    assert_eq!(g.len(), 1, "{g:?}");
    assert!(h.len() == 2 && h[0] == h[1], "the magnetometer's warnings agree: {h:?}");
    let o = Options { g_axes: Some(g[0]), h_axes: Some(h[0]), ..Default::default() };
    let fixed = calibrate_csv(SAP6_BB, &o).expect("with the suggestions");
    assert!(fixed.warnings.iter().all(|w| matches!(w, Warning::Untestable { .. })), "{:?}", fixed.warnings);
    let dip = fixed.quality.dip_mean_deg.expect("dip");
    assert!((67.0..69.0).contains(&dip) && fixed.quality.dip_std_deg.expect("std") < 0.5, "dip {dip}");
}

/// The paper's midpoint rule merges orientations for −40° ≤ δ ≤ 0°: its common
/// profile has 8 orientations and the sensor frame is not observable — said, not fitted.
/// (The cross-axis pairing, in use there, has 16.)
#[test]
fn common_profile_of_the_paper_is_degenerate_near_the_equator() {
    let o = SimOptions { dip_deg: -20.0, profile: "paper".into(), ..Default::default() };
    let sim = simulate(&o).expect("simulate");
    assert_eq!(sim.stations.len(), 8);
    let e = calibrate(&sim.samples(), &Options::default()).expect_err("8 orientations").to_string();
    assert!(e.starts_with("accelerometer readings: fewer rows than parameters: 8 rows"), "{e}");
}

/// Natively the triads, the roll groups and the quality figures run side by side and the
/// row sums in blocks on every core: the report is the same, to the bit, as on one thread
/// (what the page's single worker computes). Files past the side-by-side threshold: a bumped
/// reading in 120 rows (the leave-one-out search), five oven set-points, and 24,000 rows
/// (the large-file test without leverage terms).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn same_report_on_one_thread_as_on_many() {
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("pool");
    let cases: [(SimOptions, bool); 3] = [
        (SimOptions { dip_deg: 73.0, profile: "dual".into(), seed: 3, repeats: 5, ..Default::default() }, true),
        (
            SimOptions {
                dip_deg: 73.0,
                profile: "dual".into(),
                seed: 4,
                temps: vec![25.0, 60.0, 95.0, 130.0, 165.0],
                ..Default::default()
            },
            false,
        ),
        (SimOptions { dip_deg: 60.0, profile: "dual".into(), seed: 5, repeats: 1000, ..Default::default() }, false),
    ];
    for (o, bump) in cases {
        let mut s = simulate(&o).expect("simulate").samples();
        assert!(s.len() >= drillcal::base::blocks::CONCURRENT_ROWS, "{} rows: below the threshold", s.len());
        if bump {
            s.g.as_mut().expect("g")[17][1] += 0.05;
        }
        let opts = Options { dip_deg: Some(o.dip_deg), ..Default::default() };
        let many = calibrate(&s, &opts).expect("calibrate");
        let one = one_thread.install(|| calibrate(&s, &opts)).expect("calibrate");
        if bump {
            assert_eq!(many.warnings.iter().filter(|w| matches!(w, Warning::GrossError { .. })).count(), 1, "{:?}", many.warnings);
        }
        let (a, b) = (serde_json::to_string(&many).expect("json"), serde_json::to_string(&one).expect("json"));
        assert!(a == b, "{} rows: the reports differ", s.len());
    }
}
