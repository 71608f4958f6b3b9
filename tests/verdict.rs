//! The verdict on simulated calibrations: clean table runs pass, hand-moved logs fail
//! with the motion reason, a mislabelled orientation is named, mapping faults get the one
//! mapping per triad that fixes them, a wrong typed dip is caught. Runs natively and in
//! wasm; the false-alarm table over 1,000 clean runs is `cargo test --release --test
//! verdict -- --ignored false_alarms --nocapture`.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::geometry::Orientation;
use drillcal::base::params::Sensor;
use drillcal::base::samples::Samples;
use drillcal::base::warning::Warning;
use drillcal::calibrate::verdict::{Code, Status, Verdict};
use drillcal::calibrate::{calibrate, Options, Report};
use drillcal::simulate::handheld::{handheld, HandheldOptions};
use drillcal::simulate::{faults, simulate, simulate_over, Rng, SimOptions, TriadTruth};

/// A mapping as the CLI reads `--g-axes`.
fn axes(text: &str) -> drillcal::base::axes::AxisMap {
    drillcal::base::axes::AxisMap::parse(text, drillcal::base::error::Parameter::GAxes).expect("a mapping")
}

/// Reading noise of a module fit for the MWD error model: 10⁻⁴ g and 10⁻⁴ of the field
/// (5 nT at 50,000 nT) per reading, what a dwell of a few seconds gives.
const MWD_NOISE: f64 = 1e-4;

fn clean(profile: &str, seed: u64) -> SimOptions {
    SimOptions { dip_deg: 73.0, profile: profile.into(), seed, noise_g: MWD_NOISE, noise_h: MWD_NOISE, ..Default::default() }
}

fn calibrated(s: &Samples, dip: Option<f64>) -> Report {
    calibrate(s, &Options { dip_deg: dip, ..Default::default() }).expect("calibrates")
}

fn describe(v: &Verdict) -> String {
    v.reasons.iter().map(|r| format!("[{} {:?}] {}", r.status, r.code, r.message)).collect::<Vec<_>>().join("\n")
}

/// The optimized profile at 73° (3 stations × 4 rolls), computed once per test.
fn optimized_stations() -> Vec<Orientation> {
    let o = drillcal::design::optimize::optimize(73.0, &Default::default()).expect("optimizes");
    o.orientations.iter().map(|s| Orientation::new(s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg)).collect()
}

/// The six kinds of clean table run, each from `seed`.
fn clean_runs(seed: u64, optimized: &[Orientation]) -> Vec<(&'static str, Samples)> {
    let mut runs = vec![
        ("dual", simulate(&clean("dual", seed)).expect("sim").samples()),
        ("common", simulate(&clean("common", seed)).expect("sim").samples()),
        ("optimized", simulate_over(&clean("optimized", seed), optimized).expect("sim").samples()),
        ("repeats", simulate(&SimOptions { repeats: 3, ..clean("common", seed) }).expect("sim").samples()),
    ];
    // a systematic residual of 3 noise σ per orientation, read 4 times each
    let mut sys = simulate(&SimOptions { repeats: 4, ..clean("dual", seed) }).expect("sim");
    faults::with_orientation_residual(&mut sys, 3.0 * MWD_NOISE, seed).expect("residual");
    runs.push(("systematic", sys.samples()));
    let oven = SimOptions { temps: vec![25.0, 60.0, 95.0, 130.0, 165.0], ..clean("common", seed) };
    runs.push(("temperature", simulate(&oven).expect("sim").samples()));
    runs
}

#[test]
fn clean_table_runs_pass() {
    let optimized = optimized_stations();
    for (kind, s) in clean_runs(1, &optimized) {
        let r = calibrated(&s, Some(73.0));
        assert_eq!(r.verdict.status, Status::Pass, "{kind}: {}", describe(&r.verdict));
        assert!(r.verdict.reasons.is_empty(), "{kind}");
    }
}

/// Hand-moved logs (10–100 Hz, 0.01–0.1 g of acceleration, 20–60 s): the motion reason
/// in at least 99 % of those that calibrate; a log the hand did not turn through enough
/// orientations is refused as unobservable (not a pass either), in at most 2 %.
#[test]
fn hand_moved_logs_fail_with_the_motion_reason() {
    let seeds = 100;
    let (mut missed, mut refused, mut lowest) = (vec![], 0, f64::INFINITY);
    for seed in 1..=seeds {
        let log = handheld(&HandheldOptions::random(seed)).expect("log");
        let Ok(r) = calibrate(&log.samples(), &Options::default()) else {
            refused += 1;
            continue;
        };
        match r.verdict.reasons.iter().find(|x| x.code == Code::Motion) {
            Some(m) if r.verdict.status == Status::Fail => {
                assert!(m.message.contains("a table calibration needs readings at rest"), "{}", m.message);
                let (v, l) = (m.value.unwrap_or(0.0), m.limit.unwrap_or(1.0));
                assert!(v > l, "{v} {l}");
                lowest = lowest.min(v / l);
            }
            _ => missed.push((seed, log.g.len(), describe(&r.verdict))),
        }
    }
    let tested = seeds as usize - refused;
    eprintln!(
        "motion found in {} of {tested} hand-moved logs ({refused} refused as unobservable); smallest autocorrelation / limit {lowest:.2}",
        tested - missed.len()
    );
    assert!(refused * 50 <= seeds as usize, "{refused} refused");
    assert!(missed.len() * 100 <= tested, "missed: {missed:#?}");
}

/// One orientation read with the table at 90° where the file says 45°: not a pass, and
/// the rows are named.
#[test]
fn a_mislabelled_orientation_is_named() {
    for repeats in [1, 2] {
        let o = SimOptions { repeats, ..clean("dual", 5) };
        let p = drillcal::profile::Profile::new(73.0, &Default::default()).expect("profile");
        let stations: Vec<Orientation> = p.profiles.dual.iter().map(|s| s.orientation()).collect();
        let k = stations.iter().position(|s| s.alpha_m_deg == 45.0 && s.alpha_i_deg == 0.0).expect("a 45° station");
        let mut rng = Rng::new(5);
        let acc = TriadTruth::random(&mut rng, &o.errors, o.noise_g, o.g);
        let mag = TriadTruth::random(&mut rng, &o.errors, o.noise_h, o.h);
        let actual = Orientation::new(0.0, 90.0, 0.0);
        let sim = faults::mislabelled(&o, acc, mag, &stations, k, actual).expect("sim");
        let lines = faults::lines_at(&sim, &stations[k]);
        let r = calibrated(&sim.samples(), Some(73.0));
        assert_ne!(r.verdict.status, Status::Pass, "{}", describe(&r.verdict));
        let named: Vec<usize> = r.verdict.reasons.iter().flat_map(|x| x.lines.iter().copied()).collect();
        assert!(lines.iter().all(|l| named.contains(l)), "repeats {repeats}: lines {lines:?} not all named: {}", describe(&r.verdict));
        assert!(named.iter().all(|l| lines.contains(l)), "repeats {repeats}: other lines named too: {named:?} vs {lines:?}");
    }
}

/// The magnetometer's columns permuted (its y and z swapped and x negated): fail, with
/// the mapping that undoes it, and nothing said about the accelerometer.
#[test]
fn a_permuted_magnetometer_fails_with_its_mapping() {
    let map = axes("-X+Z+Y");
    for (angles, dip) in [(true, Some(73.0)), (false, None)] {
        let mut sim = simulate(&clean("dual", 3)).expect("sim");
        faults::permute_magnetometer(&mut sim, map);
        let mut s = sim.samples();
        if !angles {
            s.angles = None;
        }
        let r = calibrated(&s, dip);
        assert_eq!(r.verdict.status, Status::Fail, "{}", describe(&r.verdict));
        let m: Vec<_> = r.verdict.reasons.iter().filter(|x| x.code == Code::AxisMapping).collect();
        assert_eq!(m.len(), 1, "angles {angles}: {}", describe(&r.verdict));
        assert_eq!(m[0].sensor, Some(Sensor::Magnetometer));
        let fix = m[0].mapping.expect("a mapping");
        // applied once, it gives a clean calibration
        let again = calibrate(&s, &Options { dip_deg: dip, h_axes: Some(fix), ..Default::default() }).expect("calibrates");
        assert!(!again.verdict.has(Code::AxisMapping), "angles {angles}, fix {fix}: {}", describe(&again.verdict));
        assert!(again.quality.dip_std_deg.unwrap_or(9.0) < 0.05, "{:?}", again.quality.dip_std_deg);
    }
}

/// The 73° example with its gx column negated (and a dual run read twice at each
/// orientation): one accelerometer mapping, and nothing about the magnetometer, motion or
/// gross errors.
#[test]
fn a_mirrored_accelerometer_axis_gets_one_mapping() {
    for o in
        [SimOptions { seed: 1, ..Default::default() }, SimOptions { seed: 4, profile: "dual".into(), repeats: 2, ..Default::default() }]
    {
        let mut s = simulate(&o).expect("sim").samples();
        for g in s.g.iter_mut().flatten() {
            g[0] = -g[0];
        }
        let r = calibrated(&s, Some(73.0));
        assert_eq!(r.verdict.status, Status::Fail);
        assert_eq!(r.verdict.reasons.len(), 1, "{}", describe(&r.verdict));
        let m = &r.verdict.reasons[0];
        assert_eq!((m.code, m.sensor, m.mapping), (Code::AxisMapping, Some(Sensor::Accelerometer), Some(axes("-X+Y+Z"))));
        // the warnings suggest the same, and only that; no row is called a gross error
        let suggested: Vec<_> = r.warnings.iter().filter_map(|w| w.suggested_mapping()).collect();
        assert_eq!(suggested, vec![(Sensor::Accelerometer, axes("-X+Y+Z"))], "{:?}", r.warnings);
        assert!(r.excluded_rows.is_empty(), "{:?}", r.excluded_rows);
        assert!(r.warnings.iter().all(|w| !matches!(w, Warning::NotStatic { .. } | Warning::GrossError { .. })), "{:?}", r.warnings);
        let fixed =
            calibrate(&s, &Options { dip_deg: Some(73.0), g_axes: Some(axes("-X+Y+Z")), ..Default::default() }).expect("calibrates");
        assert!(!fixed.verdict.has(Code::AxisMapping), "{}", describe(&fixed.verdict));
        assert!(fixed.quality.dip_std_deg.unwrap_or(9.0) < 0.2, "{:?}", fixed.quality.dip_std_deg);
    }
}

/// Dip 60 typed on the 73° example: fail, saying both dips.
#[test]
fn a_wrong_typed_dip_fails_saying_both() {
    let s = simulate(&clean("common", 1)).expect("sim").samples();
    let r = calibrated(&s, Some(60.0));
    let d = r.verdict.reasons.iter().find(|x| x.code == Code::DipDisagrees).expect("dip reason");
    assert_eq!(d.status, Status::Fail);
    assert!(d.message.contains("60.00°") && d.message.contains("73.0"), "{}", d.message);
    assert!((d.value.unwrap_or(0.0) - 13.0).abs() < 0.2, "{:?}", d.value);
    // within 0.5° of the data's dip: no reason (the WMM's own uncertainty is ~0.3°)
    let near = calibrated(&s, Some(73.3));
    assert!(!near.verdict.has(Code::DipDisagrees), "{}", describe(&near.verdict));
}

/// A static table run with repeats and a systematic residual per orientation much larger
/// than the noise is not called moving, however serially correlated its residual is.
#[test]
fn repeats_with_a_systematic_residual_are_not_motion() {
    for (repeats, size) in [(2, 10.0), (5, 10.0), (20, 30.0)] {
        let mut sim = simulate(&SimOptions { repeats, ..clean("dual", 2) }).expect("sim");
        faults::with_orientation_residual(&mut sim, size * MWD_NOISE, 2).expect("residual");
        let s = sim.samples();
        let r = calibrated(&s, Some(73.0));
        let tests = drillcal::calibrate::verdict::motion::test(&s, &r);
        assert!(!r.verdict.has(Code::Motion), "repeats {repeats}: {tests:?}\n{}", describe(&r.verdict));
        // the plain lag-1 autocorrelation over every row is high: the test must not use it
        assert!(tests.iter().all(|t| t.repeats >= (repeats - 1) * 24 - 2), "{tests:?}");
    }
}

/// `--limits` changes the acceptance limits: a tight dip limit makes a clean run `review`.
#[test]
fn limits_change_the_acceptance_reasons() {
    let s = simulate(&clean("dual", 1)).expect("sim").samples();
    let tight =
        calibrate(&s, &Options { dip_deg: Some(73.0), limits: Some("dip=0.005,b=0.00005".into()), ..Default::default() }).expect("ok");
    assert_eq!(tight.verdict.status, Status::Review, "{}", describe(&tight.verdict));
    assert!(tight.verdict.has(Code::DipSpread) && tight.verdict.has(Code::BTotal), "{}", describe(&tight.verdict));
    let bad = calibrate(&s, &Options { limits: Some("dip=abc".into()), ..Default::default() });
    assert!(bad.expect_err("refused").to_string().starts_with("limits dip: cannot read"));
}

/// The false-alarm rate of every reason over 1,000 clean runs of each kind.
#[cfg(not(target_arch = "wasm32"))] // a measurement, natively
#[test]
#[ignore = "about a minute in release: cargo test --release --test verdict -- --ignored false_alarms --nocapture"]
fn false_alarms() {
    // fewer runs while developing: DRILLCAL_RUNS=200
    let runs = std::env::var("DRILLCAL_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(1000u64);
    let optimized = optimized_stations();
    let mut counts: std::collections::BTreeMap<(String, String), usize> = Default::default();
    let mut kinds = vec![];
    let mut worst_excluded: std::collections::BTreeMap<String, f64> = Default::default();
    for seed in 1..=runs {
        for (kind, s) in clean_runs(seed, &optimized) {
            if seed == 1 {
                kinds.push(kind);
            }
            let r = calibrated(&s, Some(73.0));
            let top = r.excluded_rows.iter().map(|e| e.residual_sigma).fold(0.0, f64::max);
            let worst = worst_excluded.entry(kind.to_string()).or_insert(0.0f64);
            *worst = worst.max(top);
            *counts.entry((kind.to_string(), r.verdict.status.to_string())).or_default() += 1;
            let mut codes: Vec<String> = r.verdict.reasons.iter().map(|x| format!("{}:{:?}", x.status, x.code)).collect();
            codes.dedup();
            for c in codes {
                *counts.entry((kind.to_string(), c)).or_default() += 1;
            }
        }
    }
    println!(
        "| run ({runs} each) | pass | review (95 % interval) | fail | reasons (runs) | largest row left out |\n|---|---|---|---|---|---|"
    );
    for kind in kinds {
        let get = |k: &str| counts.get(&(kind.to_string(), k.to_string())).copied().unwrap_or(0);
        let reasons: Vec<String> =
            counts.iter().filter(|((k, c), _)| k == kind && c.contains(':')).map(|((_, c), n)| format!("{c} {n}")).collect();
        let (lo, hi) = wilson(get("review"), runs as usize);
        let worst = worst_excluded.get(kind).copied().unwrap_or(0.0);
        println!(
            "| {kind} | {} | {} ({:.1} – {:.1} %) | {} | {} | {worst:.1} σ |",
            get("pass"),
            get("review"),
            100.0 * lo,
            100.0 * hi,
            get("fail"),
            reasons.join(", ")
        );
    }
    assert_eq!(counts.iter().filter(|((_, c), _)| c == "fail").map(|(_, n)| n).sum::<usize>(), 0);
}

/// The deletion test's statistic on clean runs (docs/MODEL.md §3.8): every row against the
/// fit without it, in that fit's own noise estimate. Per kind: the share of row statistics
/// (the larger of the two triads') beyond 3 and 4 σ against the stated tail, two triads'
/// F(3, ν) with ν = 3·(n − 1) − 12; the share of runs whose largest statistic exceeds the
/// limit (the family-wise rate the limit is set to: 1 %); that largest statistic's 99 %
/// quantile against the limit. `cargo test --release --test verdict -- --ignored deletion
/// --nocapture` (DRILLCAL_RUNS to change the 1,000).
#[cfg(not(target_arch = "wasm32"))]
#[test]
#[ignore = "a measurement: cargo test --release --test verdict -- --ignored deletion --nocapture"]
fn deletion_statistic_has_its_stated_distribution() {
    use drillcal::base::distributions::studentized_tail;
    let runs = std::env::var("DRILLCAL_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(1000u64);
    let optimized = optimized_stations();
    println!("| run ({runs} each) | rows | beyond 3 σ (stated) | beyond 4 σ (stated) | runs beyond the limit | largest: 99 % quantile (limit) | untestable rows |");
    println!("|---|---|---|---|---|---|---|");
    for kind in ["common", "optimized", "dual"] {
        let (mut over3, mut over4, mut count, mut beyond, mut maxima, mut limits, mut untestable, mut rows) =
            (0, 0, 0usize, 0, vec![], vec![], 0, 0);
        for seed in 1..=runs {
            let s = match kind {
                "optimized" => simulate_over(&clean("optimized", seed), &optimized).expect("sim").samples(),
                k => simulate(&clean(k, seed)).expect("sim").samples(),
            };
            rows = s.len();
            let o = Options { dip_deg: Some(73.0), ..Default::default() };
            let tests = drillcal::calibrate::outliers::deletion_test(&s, &o, drillcal::calibrate::steps).expect("refits");
            let max = tests.iter().filter_map(|t| t.0).fold(0.0, f64::max);
            let limit = tests.iter().map(|t| t.1).fold(0.0, f64::max);
            for t in tests.iter().filter_map(|t| t.0) {
                over3 += usize::from(t > 3.0);
                over4 += usize::from(t > 4.0);
                count += 1;
            }
            untestable += tests.iter().filter(|t| t.0.is_none()).count();
            beyond += usize::from(max > limit);
            maxima.push(max);
            limits.push(limit);
        }
        maxima.sort_by(f64::total_cmp);
        limits.sort_by(f64::total_cmp);
        let nu = 3.0 * (rows as f64 - 1.0) - 12.0;
        let stated = |x: f64| 100.0 * (1.0 - (1.0 - studentized_tail(x, 3, nu)).powi(2));
        let share = |k: usize| 100.0 * k as f64 / count.max(1) as f64;
        let q99 = maxima[((0.99 * maxima.len() as f64) as usize).saturating_sub(1)];
        println!(
            "| {kind} | {rows} | {:.2} % ({:.2} %) | {:.3} % ({:.3} %) | {beyond} ({:.1} %) | {q99:.2} σ ({:.2} σ) | {untestable} |",
            share(over3),
            stated(3.0),
            share(over4),
            stated(4.0),
            100.0 * beyond as f64 / runs as f64,
            limits[limits.len() / 2]
        );
    }
}

/// The deletion test names what it cannot test: in the 12-row common profile the row read
/// alone at its setting (the others do not predict it), in the 24-row dual profile none.
#[test]
fn the_deletion_test_names_the_row_the_others_do_not_predict() {
    let o = Options { dip_deg: Some(73.0), ..Default::default() };
    for (profile, untestable) in [("common", 1), ("dual", 0)] {
        let s = simulate(&clean(profile, 1)).expect("sim").samples();
        let tests = drillcal::calibrate::outliers::deletion_test(&s, &o, drillcal::calibrate::steps).expect("refits");
        assert_eq!(tests.iter().filter(|t| t.0.is_none()).count(), untestable, "{profile}: {tests:?}");
        assert!(tests.iter().all(|t| t.0.is_none_or(|x| x < t.1)), "{profile}: a clean row beyond its limit: {tests:?}");
    }
}

/// The Wilson score interval (95 %) of a rate of `k` in `n`.
#[cfg(not(target_arch = "wasm32"))]
fn wilson(k: usize, n: usize) -> (f64, f64) {
    let (k, n, z) = (k as f64, n.max(1) as f64, 1.96);
    let p = k / n;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The verdict travels in the calibration file: read back, the certificate prints it, and
/// a `fail` says so in its title.
#[test]
fn the_certificate_carries_the_verdict() {
    let s = simulate(&clean("common", 1)).expect("sim").samples();
    for (dip, status, title) in
        [(73.0, Status::Pass, "Calibration certificate"), (60.0, Status::Fail, "Calibration certificate — FAILED: not fit for use")]
    {
        let r = calibrated(&s, Some(dip));
        let json = serde_json::to_string(&r).expect("json");
        let v: serde_json::Value = serde_json::from_str(&json).expect("parse");
        assert_eq!(v["verdict"]["status"], status.to_string());
        let cal = drillcal::field::calfile::load(&json).expect("loads");
        let c = drillcal::field::certificate::certificate(&cal, None, &Default::default()).expect("certificate");
        assert_eq!((c.verdict.status, c.title.as_str()), (status, title));
        // the same reasons (a figure may differ in its last bit through the JSON text)
        let said = |v: &Verdict| v.reasons.iter().map(|x| (x.code, x.message.clone())).collect::<Vec<_>>();
        assert_eq!(said(&c.verdict), said(&r.verdict));
    }
}

/// A `fail` calibration says so where it is taken: the JSON's first key, the first line
/// of the corrected CSV and of the coefficient CSV (a `#` comment, which calibrate's and
/// apply's readers skip); a pass says nothing of the kind.
#[test]
fn files_of_a_failed_calibration_say_fail_first() {
    let s = simulate(&clean("common", 1)).expect("sim").samples();
    for (dip, failed) in [(60.0, true), (73.0, false)] {
        let r = calibrate(&s, &Options { dip_deg: Some(dip), corrected_csv: true, ..Default::default() }).expect("calibrates");
        assert_eq!(r.verdict.status == Status::Fail, failed);
        let json = serde_json::to_string(&r).expect("json");
        assert_eq!(json.starts_with(r#"{"fail":"verdict: FAIL — "#), failed, "{}", &json[..80]);
        let csv = r.corrected_csv.as_deref().expect("corrected csv");
        let first = csv.lines().next().unwrap_or_default();
        assert_eq!(first.starts_with("# verdict: FAIL — ") && first.ends_with("not fit for use"), failed, "{first}");
        let cal = drillcal::field::calfile::load(&json).expect("the calibration file loads");
        let coefficients = drillcal::field::calfile::coefficients_csv(&cal);
        assert_eq!(coefficients.starts_with("# verdict: FAIL — "), failed, "{}", coefficients.lines().next().unwrap_or_default());
        assert!(coefficients.lines().nth(usize::from(failed)).is_some_and(|l| l.starts_with("# drillcal calibration coefficients")));
        // the corrected CSV read back by calibrate's reader and by apply's: the comment is skipped silently
        let again = drillcal::calibrate::calibrate_csv(csv, &Options { dip_deg: Some(73.0), ..Default::default() }).expect("reads");
        assert_eq!(again.rows, s.len());
        assert!(again.warnings.iter().all(|w| !w.to_string().contains("before the header")), "{:?}", again.warnings);
        let o = drillcal::field::apply::ApplyOptions { h_units: Some("50000nT".into()), ..Default::default() };
        let applied = drillcal::field::apply::apply_csv(&cal, csv, &o).expect("apply reads it");
        assert_eq!(applied.rows.len(), s.len());
    }
}

/// The 12-row review rate cannot regress unseen: 200 seeded clean runs each of the common
/// and the optimized profile (seeds 1–200 of the 1,000 measured in `false_alarms`). At the
/// measured ~1.5 % the count is binomial with mean 3 and σ 1.7; at most 8 (4 %) holds with
/// probability 99.6 % at that rate, and a rate of 6 % (the flat 5σ limit's) exceeds it
/// with probability 90 %. Over 1,000 runs each the rates are now 0.4 % and 0.5 % (docs/MODEL.md §3.8).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn small_files_rarely_go_to_review() {
    let optimized = optimized_stations();
    for kind in ["common", "optimized"] {
        let reviewed = (1..=200u64)
            .filter(|&seed| {
                let s = if kind == "common" {
                    simulate(&clean("common", seed)).expect("sim").samples()
                } else {
                    simulate_over(&clean("optimized", seed), &optimized).expect("sim").samples()
                };
                calibrated(&s, Some(73.0)).verdict.status != Status::Pass
            })
            .count();
        eprintln!("{kind}: {reviewed} of 200 clean 12-row runs not passed");
        assert!(reviewed <= 8, "{kind}: {reviewed} of 200 clean 12-row runs not passed");
    }
}
