//! Adaptive acquisition (docs/MODEL.md §4.6): the first set determines every parameter,
//! each proposal is the candidate with the smallest predicted worst σ (checked against an
//! independent recomputation through the full inverse), the stop rule fires at the target.
//! The station counts over seeded modules and dips are `cargo test --release --test
//! adaptive -- --ignored stations_to_dual --nocapture` (BENCHMARKS.md).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::geometry::Orientation;
use drillcal::base::information::{normal_equations, worst_sf_std};
use drillcal::base::params::{Step, NOMINAL_SF};
use drillcal::calibrate::{calibrate, Options};
use drillcal::design::adaptive::{
    candidates, dual_target, dual_worst, first_set, predicted_worst, propose, propose_next, AdaptiveOptions, Candidates,
};
use drillcal::design::optimize::stds;
use drillcal::profile::{Profile, Timing};
use drillcal::simulate::{read_module, ErrorSizes, Rng, SimOptions, TriadTruth};

fn options(dip: f64, candidates: Candidates) -> AdaptiveOptions {
    AdaptiveOptions { dip_deg: dip, noise_g: 1.0, noise_h: 1.0, candidates, target: None }
}

fn dual(dip: f64) -> Vec<Orientation> {
    Profile::new(dip, &Timing::default()).expect("profile").profiles.dual.iter().map(|s| s.orientation()).collect()
}

/// Smallest singular value of JᵀJ scaled to unit diagonal: far from 0 means full rank.
fn scaled_min_singular(list: &[[f64; 3]]) -> f64 {
    let (jtj, _, _) = normal_equations(&NOMINAL_SF, list, 1.0);
    let d: Vec<f64> = (0..9).map(|k| jtj[(k, k)].sqrt()).collect();
    let s = nalgebra::DMatrix::from_fn(9, 9, |i, j| jtj[(i, j)] / (d[i] * d[j]));
    s.singular_values().min()
}

/// Nine stations in three roll groups of three: both sensor frames of full rank (scaled
/// smallest singular value above 10⁻³), every one of the 24 parameters with a finite
/// predicted σ, and the calibrator runs all three steps on a simulated module's readings.
#[test]
fn the_first_set_determines_every_parameter() {
    for dip in [10.0, 73.0] {
        let first = first_set(&options(dip, Candidates::Profiles)).expect("first set");
        assert_eq!(first.len(), 9);
        for sensor in 0..2 {
            let f: Vec<[f64; 3]> = first.iter().map(|o| if sensor == 0 { o.gravity().into() } else { o.field(dip).into() }).collect();
            let s = scaled_min_singular(&f);
            assert!(s > 1e-3, "dip {dip} sensor {sensor}: scaled smallest singular value {s}");
        }
        let all = stds(&first, 3, dip).expect("all 24 determined");
        assert!(all.iter().flatten().all(|v| v.is_finite() && *v > 0.0));
        let mut rng = Rng::new(7);
        let acc = TriadTruth::random(&mut rng, &ErrorSizes::default(), 1e-3, 1.0);
        let mag = TriadTruth::random(&mut rng, &ErrorSizes::default(), 1e-3, 1.0);
        let sim = SimOptions { dip_deg: dip, ..Default::default() };
        let s = read_module(&sim, acc, mag, &first, &mut rng);
        let r = calibrate(&s.samples(), &Options { dip_deg: Some(dip), ..Default::default() }).expect("calibrates");
        assert_eq!(r.steps_run, vec![Step::Sf, Step::Za, Step::Xa]);
    }
}

/// Before the parameters are determined the proposal is the first set, in its order.
#[test]
fn before_the_first_set_the_proposal_is_its_next_station() {
    let o = options(45.0, Candidates::Grid15);
    let first = first_set(&o).expect("first set");
    for k in [0, 4, 8] {
        let p = propose(&first[..k], None, &o).expect("propose");
        assert_eq!(p.next, Some(first[k]));
        assert_eq!(p.worst_now, None);
        assert!(!p.done);
        assert!(p.limiting.contains("not yet determined"), "{}", p.limiting);
    }
    // the ninth station determines them: its worst_after is the first set's σ
    let p = propose(&first[..8], None, &o).expect("propose");
    assert!((p.worst_after - worst_sf_std(&first, 45.0)).abs() < 1e-9, "{} vs {}", p.worst_after, worst_sf_std(&first, 45.0));
}

/// The chosen candidate's predicted worst σ (rank-one update) equals the full
/// recomputation `worst_sf_std(taken + c)` within 10⁻⁹ relative, and no candidate's is
/// smaller (same tolerance).
#[test]
fn the_proposal_is_the_candidate_with_the_smallest_worst_sigma() {
    // the grid's 6,384 full recomputations once, the profiles' three times at three dips
    for (dip, cands, turns) in
        [(10.0, Candidates::Profiles, 3), (73.0, Candidates::Profiles, 3), (85.0, Candidates::Profiles, 3), (73.0, Candidates::Grid15, 1)]
    {
        {
            let mut o = options(dip, cands);
            o.target = Some(1e-6); // never done: proposals in a row
            let mut taken = first_set(&o).expect("first set");
            let list = candidates(&o).expect("candidates");
            for _ in 0..turns {
                let p = propose(&taken, None, &o).expect("propose");
                let next = p.next.expect("a proposal");
                let full = |c: &Orientation| worst_sf_std(&[taken.clone(), vec![*c]].concat(), dip);
                let chosen = full(&next);
                assert!((p.worst_after - chosen).abs() <= 1e-9 * chosen, "dip {dip}: {} vs {chosen}", p.worst_after);
                let best = list.iter().map(full).fold(f64::INFINITY, f64::min);
                assert!(chosen <= best * (1.0 + 1e-9), "dip {dip}: chose {chosen}, a candidate gives {best}");
                assert_eq!(p.worst_now, Some(worst_sf_std(&taken, dip)));
                taken.push(next);
            }
        }
    }
}

/// With the dual profile as the candidates and the nominal module: the σ after the 24
/// dual stations is `worst_sf_std` of the dual list (10⁻⁹ relative), and that is the
/// default target (times the noise).
#[test]
fn after_the_dual_stations_the_sigma_is_the_dual_profiles() {
    for dip in [10.0, 45.0, 73.0] {
        let d = dual(dip);
        let mut o = options(dip, Candidates::List(vec![d[23]]));
        o.target = Some(1e-6);
        let p = propose(&d[..23], None, &o).expect("propose");
        let want = worst_sf_std(&d, dip);
        assert!((p.worst_after - want).abs() <= 1e-9 * want, "dip {dip}: {} vs {want}", p.worst_after);
        let o = AdaptiveOptions { noise_g: 2e-3, noise_h: 2e-3, ..options(dip, Candidates::Grid15) };
        let t = dual_target(&o).expect("target");
        assert!((t - 2e-3 * want).abs() <= 1e-9 * t, "dip {dip}: target {t} vs {}", 2e-3 * want);
        assert!((predicted_worst(&d, None, &o).expect("worst") - t).abs() <= 1e-12 * t);
    }
}

/// Done exactly when the worst σ now is at or below the target; the default target is the
/// dual's, so the dual list itself is done.
#[test]
fn done_fires_at_the_target() {
    let dip = 73.0;
    let o = options(dip, Candidates::Profiles);
    let first = first_set(&o).expect("first set");
    let now = worst_sf_std(&first, dip);
    for (factor, done) in [(1.0 + 1e-9, true), (1.0, true), (1.0 - 1e-9, false)] {
        let p = propose(&first, None, &AdaptiveOptions { target: Some(now * factor), ..o.clone() }).expect("propose");
        assert_eq!((p.done, p.next.is_none()), (done, done), "target {factor} × worst");
        assert_eq!(p.target, now * factor);
    }
    let p = propose(&dual(dip), None, &o).expect("propose");
    assert!(p.done && p.next.is_none());
    assert_eq!(p.worst_now, Some(p.target));
    // a session that stops by its calibration's σ asks for the best next station anyway
    let q = propose_next(&dual(dip), None, &o).expect("propose");
    assert!(!q.done && q.next.is_some() && q.worst_after < p.target);
    // the target per triad: the larger of the two, each at its own noise
    let [g, h] = dual_worst(dip).expect("dual");
    assert_eq!(g.max(h), p.target);
    let t = dual_target(&AdaptiveOptions { noise_g: 2.0, noise_h: 0.5, ..o }).expect("target");
    assert_eq!(t, (2.0 * g).max(0.5 * h));
}

/// The estimate enters through the module's shape only: in raw units 50,000 times the
/// field (M/50,000, b·50,000) it proposes what it proposes normalized, the nominal
/// estimate what `None` does; and the rank-one update matches the full recomputation at a
/// non-nominal estimate (10⁻⁹ relative).
#[test]
fn the_estimate_is_read_in_field_units() {
    let dip = 60.0;
    let mut o = options(dip, Candidates::Grid15);
    o.target = Some(1e-6);
    let first = first_set(&o).expect("first set");
    let est: [[f64; 9]; 2] =
        [[1.03, 0.01, -0.02, 0.98, 0.015, 1.01, 0.02, -0.03, 0.01], [0.97, -0.012, 0.008, 1.02, -0.01, 0.99, -0.02, 0.01, 0.03]];
    let raw = est.map(|p| std::array::from_fn(|k| if k < 6 { p[k] / 5e4 } else { p[k] * 5e4 }));
    let a = propose(&first, Some(&est), &o).expect("propose");
    let b = propose(&first, Some(&raw), &o).expect("propose");
    assert_eq!(a.next, b.next);
    assert!((a.worst_after - b.worst_after).abs() <= 1e-9 * a.worst_after);
    let nominal = [NOMINAL_SF, NOMINAL_SF];
    assert_eq!(propose(&first, Some(&nominal), &o).expect("propose"), propose(&first, None, &o).expect("propose"));
    let next = a.next.expect("a proposal");
    let full = predicted_worst(&[first.clone(), vec![next]].concat(), Some(&est), &o).expect("worst");
    assert!((a.worst_after - full).abs() <= 1e-9 * full, "{} vs {full}", a.worst_after);
    // and it differs from the nominal figure: the estimate is used
    assert!((a.worst_after - propose(&first, None, &o).expect("propose").worst_after).abs() > 1e-4 * full);
}

#[test]
fn bad_options_are_named() {
    let bad = |o: AdaptiveOptions| propose(&[], None, &o).expect_err("refused").to_string();
    assert!(bad(AdaptiveOptions { target: Some(-1.0), ..options(73.0, Candidates::Grid15) }).contains("target"));
    assert!(bad(options(73.0, Candidates::List(vec![]))).contains("empty"));
    assert!(bad(AdaptiveOptions { noise_g: f64::NAN, ..options(73.0, Candidates::Grid15) }).starts_with("noise-g"));
    assert!(bad(options(91.0, Candidates::Grid15)).starts_with("dip"));
    let est = [[1.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0], NOMINAL_SF];
    let o = options(73.0, Candidates::Grid15);
    assert!(propose(&[], Some(&est), &o).expect_err("refused").to_string().contains("positive diagonal"));
}

/// Reading noise of a station mean in the measurement (field units; equal dwell per
/// station, so equal noise per station).
#[cfg(not(target_arch = "wasm32"))]
const NOISE: f64 = 1e-3;

/// Both triads' nine sensor-frame parameters.
#[cfg(not(target_arch = "wasm32"))]
type Sf = [[f64; 9]; 2];

/// One simulated adaptive session as the live session runs it (src/live): a seeded module
/// read over the first set, calibrated, then each proposal read and the module recalibrated
/// from every station so far, until the calibration's worst σ is at or below its target
/// (the dual profile's worst σ at the calibration's own noise per triad; at most 40
/// stations). Returns the stations, the estimated and true sensor-frame parameters at the
/// stop, and the calibration's worst σ and target there.
#[cfg(not(target_arch = "wasm32"))]
fn session(dip: f64, seed: u64, o: &AdaptiveOptions) -> (Vec<Orientation>, Sf, Sf, f64, f64) {
    let mut rng = Rng::new(0xada_0000 + seed);
    let acc = TriadTruth::random(&mut rng, &ErrorSizes::default(), NOISE, 1.0);
    let mag = TriadTruth::random(&mut rng, &ErrorSizes::default(), NOISE, 1.0);
    let sim = SimOptions { dip_deg: dip, noise_g: NOISE, noise_h: NOISE, ..Default::default() };
    let copts = Options { dip_deg: Some(dip), outliers: drillcal::calibrate::outliers::OutlierMode::Off, ..Default::default() };
    let mut taken = first_set(o).expect("first set");
    let first = read_module(&sim, acc.clone(), mag.clone(), &taken, &mut rng);
    let (mut g, mut h) = (first.g, first.h);
    let truth = [acc.cal.params(), mag.cal.params()].map(|p| std::array::from_fn(|k| p[k]));
    loop {
        let samples = drillcal::base::samples::Samples {
            lines: (1..=taken.len()).map(|l| l as u32).collect(),
            g: Some(g.clone()),
            h: Some(h.clone()),
            angles: Some(taken.iter().map(|o| [o.alpha_i_deg, o.alpha_m_deg, o.alpha_o_deg]).collect()),
            ..Default::default()
        };
        let r = calibrate(&samples, &copts).expect("calibrates");
        let sf = |t: &Option<drillcal::calibrate::TriadReport>| -> [f64; 9] {
            let p = t.as_ref().expect("triad").cal.params();
            std::array::from_fn(|k| p[k])
        };
        let est = [sf(&r.accelerometer), sf(&r.magnetometer)];
        let noise = drillcal::live::calibration::noise(&r).expect("noise");
        let dual = dual_worst(dip).expect("dual");
        let target = (dual[0] * noise[0]).max(dual[1] * noise[1]);
        let worst = drillcal::live::calibration::worst(&r).0;
        // the live session's stop: the target met by a calibration the verdict does not fail
        let judged = r.verdict.status != drillcal::calibrate::verdict::Status::Fail;
        if (worst <= target && judged) || taken.len() >= 40 {
            return (taken, est, truth, worst, target);
        }
        let at = AdaptiveOptions { noise_g: noise[0], noise_h: noise[1], ..o.clone() };
        let next = propose_next(&taken, Some(&est), &at).expect("propose").next.expect("a proposal");
        let s = read_module(&sim, acc.clone(), mag.clone(), &[next], &mut rng);
        g.extend(s.g);
        h.extend(s.h);
        taken.push(next);
    }
}

/// Predicted σ of each sensor-frame parameter over `list` at the nominal module (field
/// units), from the full inverse of the normal equations.
#[cfg(not(target_arch = "wasm32"))]
fn predicted(list: &[Orientation], dip: f64) -> [[f64; 9]; 2] {
    std::array::from_fn(|s| {
        let f: Vec<[f64; 3]> = list.iter().map(|o| if s == 0 { o.gravity().into() } else { o.field(dip).into() }).collect();
        let inv = normal_equations(&NOMINAL_SF, &f, 1.0).0.try_inverse().expect("determined");
        std::array::from_fn(|k| NOISE * inv[(k, k)].sqrt())
    })
}

/// Stations adaptive mode needs to reach the dual profile's worst sensor-frame σ, over
/// 200 seeded modules at each of four dips, for both candidate sets; and what the
/// calibrations at the stop achieve: the RMS over seeds of (estimated − true) of every
/// sensor-frame parameter against the target, and against each session's own predicted σ
/// (ratios whose sampling scatter is 1/√(2·200) = 0.05: held within 4 of it, 1.2, the
/// largest of 144 ratios).
#[cfg(not(target_arch = "wasm32"))]
#[test]
#[ignore = "a measurement (BENCHMARKS.md): cargo test --release --test adaptive -- --ignored stations_to_dual --nocapture"]
fn stations_to_dual() {
    let seeds: u64 = std::env::var("ADAPTIVE_SEEDS").ok().and_then(|s| s.parse().ok()).unwrap_or(200);
    let tolerance = 1.0 + 4.0 / (2.0 * seeds as f64).sqrt();
    println!("| dip | candidates | target σ | dual (24) | optimized (12) | first set (9) | stations: median | 90th pct | max | RMS error / target, worst | RMS error / own σ, range |");
    println!("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    let mut worst_all: f64 = 0.0;
    for dip in [10.0, 45.0, 73.0, 85.0] {
        let opt12: Vec<Orientation> = {
            let op = drillcal::design::optimize::optimize(dip, &Default::default()).expect("optimize");
            op.orientations.iter().map(|s| Orientation::new(s.alpha_i_deg, s.alpha_m_deg, s.alpha_o_deg)).collect()
        };
        for (name, cands) in [("profiles", Candidates::Profiles), ("15° grid", Candidates::Grid15)] {
            let o = AdaptiveOptions { dip_deg: dip, noise_g: NOISE, noise_h: NOISE, candidates: cands, target: None };
            let target = dual_target(&o).expect("target");
            let first = first_set(&o).expect("first set");
            let mut counts = vec![];
            let (mut sq, mut zsq) = ([[0.0; 9]; 2], [[0.0; 9]; 2]);
            for seed in 1..=seeds {
                let (list, est, truth, at_stop, own_target) = session(dip, seed, &o);
                assert!(at_stop <= own_target, "dip {dip} seed {seed}: stopped at {at_stop} above its target {own_target}");
                counts.push(list.len());
                let own = predicted(&list, dip);
                for s in 0..2 {
                    for k in 0..9 {
                        let e = est[s][k] - truth[s][k];
                        sq[s][k] += e * e;
                        zsq[s][k] += (e / own[s][k]).powi(2);
                    }
                }
            }
            counts.sort_unstable();
            let pct = |q: f64| counts[((q * counts.len() as f64).ceil() as usize).clamp(1, counts.len()) - 1];
            let n = seeds as f64;
            let rms: Vec<f64> = sq.iter().flatten().map(|v| (v / n).sqrt()).collect();
            let z: Vec<f64> = zsq.iter().flatten().map(|v| (v / n).sqrt()).collect();
            let worst_rms = rms.iter().cloned().fold(0.0, f64::max) / target;
            let (zlo, zhi) = (z.iter().cloned().fold(f64::INFINITY, f64::min), z.iter().cloned().fold(0.0, f64::max));
            println!(
                "| {dip}° | {name} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {} | {} | {worst_rms:.3} | {zlo:.3} – {zhi:.3} |",
                target / NOISE,
                worst_sf_std(&dual(dip), dip),
                worst_sf_std(&opt12, dip),
                worst_sf_std(&first, dip),
                pct(0.5),
                pct(0.9),
                counts[counts.len() - 1]
            );
            if std::env::var_os("ADAPTIVE_DETAIL").is_some() {
                println!(
                    "  RMS error / own σ per parameter (g, h): {z:.3?}\n  RMS error / target: {:.3?}",
                    rms.iter().map(|r| r / target).collect::<Vec<_>>()
                );
            }
            assert!(worst_rms <= tolerance, "dip {dip} {name}: RMS error {worst_rms} × the target");
            assert!(zlo >= 2.0 - tolerance && zhi <= tolerance, "dip {dip} {name}: RMS error / own σ {zlo} – {zhi}");
            worst_all = worst_all.max(counts[counts.len() - 1] as f64);
        }
    }
    println!("(σ per unit reading noise; {seeds} seeds per row; reading noise {NOISE} of the field per station)");
    assert!(worst_all <= 12.0, "adaptive mode needed {worst_all} stations");
}
