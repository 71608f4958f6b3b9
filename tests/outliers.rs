//! Gross errors (docs/MODEL.md §3.8) on simulated modules with known truth (fixed seeds):
//! one bumped reading is named and left out, clean runs lose nothing, a module moved by
//! hand is said not to be static, and the user can keep the suspects. Runs natively and
//! in headless Chromium (fewer seeds there).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::rng::Rng;
use drillcal::base::samples::Samples;
use drillcal::calibrate::outliers::OutlierMode;
use drillcal::calibrate::{calibrate, Options, Report, TriadReport, Warning};
use drillcal::simulate::{simulate, SimOptions};

/// A mapping as the CLI reads `--g-axes`.
fn axes(text: &str) -> drillcal::base::axes::AxisMap {
    drillcal::base::axes::AxisMap::parse(text, drillcal::base::error::Parameter::GAxes).expect("a mapping")
}

const SEEDS: u64 = if cfg!(target_arch = "wasm32") { 8 } else { 40 };

fn run(s: &Samples, dip: f64, outliers: OutlierMode) -> Report {
    calibrate(s, &Options { dip_deg: Some(dip), outliers, ..Default::default() }).expect("calibrate")
}

/// Largest |estimate − reference| over a triad's twelve parameters, in the estimate's own
/// standard errors.
fn shift(a: &TriadReport, reference: &TriadReport) -> f64 {
    let (pa, pb) = (a.cal.params(), reference.cal.params());
    let cov = a.covariance.as_ref().expect("covariance");
    (0..12).map(|k| ((pa[k] - pb[k]) / cov[(k, k)].sqrt()).abs()).fold(0.0, f64::max)
}

fn both(r: &Report) -> [&TriadReport; 2] {
    [r.accelerometer.as_ref().expect("g"), r.magnetometer.as_ref().expect("h")]
}

/// Adds a bump of `size` (field units) in a random direction to one reading of one triad.
fn bump(s: &mut Samples, rng: &mut Rng, sensor: usize, size: f64) -> usize {
    let row = (rng.uniform() * s.len() as f64) as usize % s.len();
    let d = [rng.normal(), rng.normal(), rng.normal()];
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let t = if sensor == 0 { s.g.as_mut() } else { s.h.as_mut() }.expect("triad");
    for (k, v) in t[row].iter_mut().enumerate() {
        *v += size * d[k] / n;
    }
    row
}

/// The dual profile (24 orientations), one reading of one triad bumped by 10, 30 and
/// 100 σ in a random direction: the row is named in `excluded_rows` and a warning, and
/// every estimate is within 1.0 of its standard errors of the clean fit's in at least
/// 95 % of the runs (the allowance rounded up to whole runs: 1 of the 16 on wasm, 4 of
/// the 80 natively) and within 1.5 always (leaving a good row out moves the estimate by
/// that row's own share: up to ~1.1 σ for the few rows that carry a parameter).
#[test]
fn one_bumped_reading_is_named_and_left_out() {
    for size_sigma in [10.0, 30.0, 100.0] {
        let (mut named, mut within, mut worst, mut n) = (0, 0, 0.0f64, 0usize);
        for seed in 0..SEEDS {
            let sim = simulate(&SimOptions { dip_deg: 73.0, profile: "dual".into(), seed, ..Default::default() }).expect("simulate");
            let clean = run(&sim.samples(), 73.0, OutlierMode::Keep);
            let mut rng = Rng::new(seed + 1000);
            for sensor in 0..2 {
                let mut s = sim.samples();
                let row = bump(&mut s, &mut rng, sensor, size_sigma * 1e-3);
                let r = run(&s, 73.0, OutlierMode::Exclude);
                n += 1;
                let line = s.line(row);
                if r.excluded_rows.iter().any(|e| e.line == line)
                    && r.warnings.iter().any(|w| matches!(w, Warning::GrossError { line: l, .. } if *l == line))
                {
                    named += 1;
                }
                assert_eq!(r.rows, 24);
                assert_eq!(r.quality.rows.len(), 24, "nothing disappears from the report");
                assert!(r.quality.rows.iter().any(|q| q.line == line && q.excluded), "the row is marked");
                let w = both(&r).iter().zip(both(&clean)).map(|(a, b)| shift(a, b)).fold(0.0, f64::max);
                within += (w <= 1.0) as usize;
                worst = worst.max(w);
            }
        }
        eprintln!("{size_sigma} σ: named {named}/{n}; within 1 SE {within}/{n}; worst {worst:.2} SE");
        assert_eq!(named, n, "{size_sigma} σ: every bumped row named");
        let allowed = n.div_ceil(20);
        assert!(n - within <= allowed && worst <= 1.5, "{size_sigma} σ: {within}/{n} within 1 SE, worst {worst:.2}");
    }
}

/// The 12-orientation common profile leaves little redundancy: a bumped reading there is
/// either left out or said — kept, or not removable without losing the fit — never silent.
#[test]
fn in_a_minimal_profile_a_bump_is_never_silent() {
    let mut left_out = 0;
    for seed in 0..SEEDS {
        let sim = simulate(&SimOptions { dip_deg: 73.0, profile: "common".into(), seed, ..Default::default() }).expect("simulate");
        let mut rng = Rng::new(seed + 2000);
        let mut s = sim.samples();
        let row = bump(&mut s, &mut rng, (seed % 2) as usize, 0.1);
        let r = run(&s, 73.0, OutlierMode::Exclude);
        let line = s.line(row);
        let said = r.excluded_rows.iter().any(|e| e.line == line)
            || r.warnings
                .iter()
                .any(|w| matches!(w, Warning::ExclusionFailed { .. } | Warning::Untestable { .. } | Warning::NotStatic { .. }));
        assert!(said, "seed {seed}: a 100 σ bump at line {line} passed without a word: {:?}", r.warnings);
        left_out += r.excluded_rows.iter().any(|e| e.line == line) as usize;
    }
    eprintln!("common profile, 100 σ: left out in {left_out} of {SEEDS} runs, said in the others");
}

/// Clean simulated runs over many dips, profiles and noise levels: false exclusions in at
/// most 1 % of the runs.
#[test]
fn clean_runs_lose_nothing() {
    let seeds = if cfg!(target_arch = "wasm32") { 40 } else { 200 };
    let mut runs_with_loss = 0;
    for seed in 0..seeds {
        let dip = [73.0, 45.0, 20.0, -35.0, -80.0, 61.8, 30.0, 0.0, -60.0, -10.0][seed as usize % 10];
        let profile = if seed % 2 == 0 { "dual" } else { "common" };
        let noise = [5e-4, 1e-3, 2e-3][seed as usize % 3];
        let o =
            SimOptions { dip_deg: dip, profile: profile.into(), seed: 3000 + seed, noise_g: noise, noise_h: noise, ..Default::default() };
        let r = run(&simulate(&o).expect("simulate").samples(), dip, OutlierMode::Exclude);
        if !r.excluded_rows.is_empty() {
            runs_with_loss += 1;
            eprintln!("seed {seed} ({profile}, {dip}°): {:?}", r.excluded_rows);
        }
    }
    eprintln!("false exclusions in {runs_with_loss} of {seeds} clean runs");
    assert!(runs_with_loss * 100 <= seeds, "{runs_with_loss} of {seeds} clean runs lost rows");
}

/// A module moved by hand: a hand's tremor (3 mg) on every reading and, on a third of
/// them, the acceleration of moving it (100 mg RMS): the calibration says the readings
/// are not static and leaves nothing out.
#[test]
fn a_hand_moved_module_is_not_static() {
    let sim =
        simulate(&SimOptions { dip_deg: 73.0, profile: "dual".into(), seed: 4, repeats: 20, ..Default::default() }).expect("simulate");
    let mut s = sim.samples();
    let mut rng = Rng::new(77);
    for r in s.g.as_mut().expect("g") {
        let moving = rng.uniform() < 1.0 / 3.0;
        r.iter_mut().for_each(|v| *v += if moving { 0.1 } else { 0.003 } * rng.normal());
    }
    let r = run(&s, 73.0, OutlierMode::Exclude);
    assert!(r.excluded_rows.is_empty(), "{:?}", r.excluded_rows.len());
    let w = r.warnings.iter().find(|w| matches!(w, Warning::NotStatic { .. })).expect("not static");
    assert!(w.to_string().contains("the readings are not static"), "{w}");
}

/// `--outliers keep`: the bumped row is named in a warning, nothing is left out.
#[test]
fn kept_when_the_user_says_so() {
    let sim = simulate(&SimOptions { dip_deg: 73.0, profile: "dual".into(), seed: 5, ..Default::default() }).expect("simulate");
    let mut s = sim.samples();
    let row = bump(&mut s, &mut Rng::new(5), 0, 0.05);
    let r = run(&s, 73.0, OutlierMode::Keep);
    assert!(r.excluded_rows.is_empty());
    assert_eq!(r.rows_used, 24);
    assert!(r.warnings.iter().any(|w| matches!(w, Warning::GrossErrorsKept { lines, .. } if lines == &[s.line(row)])), "{:?}", r.warnings);
    let q = r.quality.rows.iter().find(|q| q.line == s.line(row)).expect("row");
    assert!(!q.excluded && q.residual_sigma.expect("tested") > 5.0);
}

/// `--outliers off`: no row is tested or left out, no warning about them, and the
/// estimates are exactly those of `keep` (the same fit of every row).
#[test]
fn off_tests_nothing_and_fits_every_row() {
    let sim = simulate(&SimOptions { dip_deg: 73.0, profile: "dual".into(), seed: 5, ..Default::default() }).expect("simulate");
    let mut s = sim.samples();
    bump(&mut s, &mut Rng::new(5), 0, 0.05);
    let (off, keep) = (run(&s, 73.0, OutlierMode::Off), run(&s, 73.0, OutlierMode::Keep));
    assert!(off.excluded_rows.is_empty() && off.rows_used == 24);
    assert_eq!(off.gross_error_limit_sigma, None);
    // the limit the rows were tested against (by the fit without the suspect: 23 rows, in
    // its own noise estimate on at most 3·23 − 12 = 57 degrees of freedom): F(3, 57) over
    // 46 tests at 1 % asks for less than 5 σ, so 5
    let limit = keep.gross_error_limit_sigma.expect("tested");
    assert!(drillcal::calibrate::outliers::limit_for(46, 3, 57.0) == 5.0 && limit == 5.0, "{limit}");
    assert!(off.quality.rows.iter().all(|q| q.residual_sigma.is_none() && !q.excluded));
    assert!(!off
        .warnings
        .iter()
        .any(|w| matches!(w, Warning::GrossErrorsKept { .. } | Warning::GrossError { .. } | Warning::Untestable { .. })));
    for (a, b) in both(&off).iter().zip(both(&keep)) {
        assert_eq!(a.m, b.m);
        assert_eq!(a.bias, b.bias);
        assert_eq!((a.phi_deg, a.theta_deg, a.psi_deg), (b.phi_deg, b.theta_deg, b.psi_deg));
    }
}

/// Without table angles (the real SAP6 shots): the modulus and the dip are the residuals; a
/// bumped magnetometer reading (3 % of the field) is named, the clean file loses nothing.
#[test]
fn without_angles_the_modulus_and_the_dip_catch_a_bump() {
    let text = include_str!("data/sap6/BB.csv");
    let o = Options { g_axes: Some(axes("-Y+Z-X")), h_axes: Some(axes("+X-Z+Y")), ..Default::default() };
    let clean = drillcal::calibrate::calibrate_csv(text, &o).expect("clean");
    assert!(clean.excluded_rows.is_empty(), "{:?}", clean.excluded_rows);
    let mut s = drillcal::intake::parse(text).expect("parse").samples;
    let h = s.h.as_mut().expect("h");
    h[4] = h[4].map(|v| v * 1.03);
    let r = calibrate(&s, &o).expect("bumped");
    assert!(r.excluded_rows.iter().any(|e| e.line == s.line(4)), "{:?} {:?}", r.excluded_rows, r.warnings);
}

/// The limit stays 5 σ for the files of a table calibration, rises for large ones and for
/// the smallest (σ on few degrees of freedom) so that a clean file of any size has at most
/// a 1 % chance of a false alarm: a clean 100,008-row run loses nothing.
#[test]
fn the_limit_keeps_large_clean_files_clean() {
    use drillcal::calibrate::outliers::limit_for;
    // a 24-row profile with angles: 48 tests, σ on 3·24 − 12 = 60 degrees of freedom
    assert_eq!(limit_for(48, 3, 60.0), 5.0);
    assert_eq!(limit_for(2_000, 1, 1991.0), 5.0);
    // a 12-row profile: σ on 24 degrees of freedom lifts it (5.13119 by integrating the F
    // density numerically, Simpson's rule on 20,000 intervals, independently of the code)
    let small = limit_for(24, 3, 24.0);
    assert!((small - 5.13119).abs() < 2e-4, "{small}");
    let big = limit_for(2_000_016, 3, 6e6);
    assert!((6.3..6.6).contains(&big), "{big}");
    let repeats = if cfg!(target_arch = "wasm32") { 400 } else { 4167 };
    let sim = simulate(&SimOptions { dip_deg: 73.0, profile: "dual".into(), seed: 9, repeats, ..Default::default() }).expect("simulate");
    let r = run(&sim.samples(), 73.0, OutlierMode::Exclude);
    assert!(r.excluded_rows.is_empty(), "{} rows lost", r.excluded_rows.len());
    assert!(r.warnings.iter().all(|w| !matches!(w, Warning::GrossErrorsKept { .. } | Warning::NotStatic { .. })));
}
