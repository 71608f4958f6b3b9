//! Comparing calibrations: the same module twice flags (almost) nothing, a bias moved by
//! 20σ is flagged, and calibrations that cannot be compared are refused. Natively and in wasm.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::geometry::Orientation;
use drillcal::base::params::Sensor;
use drillcal::base::rng::Rng;
use drillcal::calibrate::{calibrate, Options};
use drillcal::field::calfile::{self, Calibration};
use drillcal::field::compare::compare;
use drillcal::profile::{Profile, Timing};
use drillcal::simulate::{read_module, ErrorSizes, SimOptions, TriadTruth};
use nalgebra::Matrix3;
use serde_json::Value;

const DIP: f64 = 73.0;

fn stations() -> Vec<Orientation> {
    Profile::new(DIP, &Timing::default()).expect("profile").profiles.dual.iter().map(|s| s.orientation()).collect()
}

/// A calibration file of the module read once more with fresh noise from `rng`.
fn calibration(acc: &TriadTruth, mag: &TriadTruth, st: &[Orientation], rng: &mut Rng) -> (Calibration, String) {
    let sim = read_module(&SimOptions { dip_deg: DIP, ..Default::default() }, acc.clone(), mag.clone(), st, rng);
    let r = calibrate(&sim.samples(), &Options { dip_deg: Some(DIP), ..Default::default() }).expect("calibrates");
    let json = serde_json::to_string(&r).expect("json");
    (calfile::load(&json).expect("loads"), json)
}

fn module(seed: u64) -> (TriadTruth, TriadTruth, Rng) {
    let mut rng = Rng::new(seed);
    let acc = TriadTruth::random(&mut rng, &ErrorSizes::default(), 1e-3, 1.0);
    let mag = TriadTruth::random(&mut rng, &ErrorSizes::default(), 1e-3, 1.0);
    (acc, mag, rng)
}

#[test]
fn the_same_module_twice_flags_almost_nothing() {
    let st = stations();
    let (mut n, mut at3, mut at4, mut worst) = (0usize, 0usize, 0usize, 0.0f64);
    for seed in 0..100 {
        let (acc, mag, mut rng) = module(9000 + seed);
        let (a, _) = calibration(&acc, &mag, &st, &mut rng);
        let (b, _) = calibration(&acc, &mag, &st, &mut rng);
        let c = compare(&a, &b).expect("compares");
        for p in &c.parameters {
            let z = p.z.expect("every parameter has a standard error");
            n += 1;
            at3 += usize::from(z.abs() > 3.0);
            at4 += usize::from(z.abs() > 4.0);
            worst = worst.max(z.abs());
        }
        assert_eq!(c.flagged, c.parameters.iter().filter(|p| p.z.is_some_and(|z| z.abs() > 3.0)).count());
    }
    let rate = at3 as f64 / n as f64;
    eprintln!(
        "same module twice, 100 seeds: {at3} of {n} parameters at |z| > 3 ({:.2} %), {at4} at |z| > 4, largest |z| {worst:.2}",
        100.0 * rate
    );
    assert_eq!(n, 100 * 24);
    assert!(rate <= 0.01, "false-flag rate {rate}");
    assert_eq!(at4, 0);
}

#[test]
fn a_bias_moved_by_20_sigma_is_flagged() {
    let st = stations();
    let (acc, mag, mut rng) = module(77);
    let (a, _) = calibration(&acc, &mag, &st, &mut rng);
    let se = a.magnetometer.as_ref().and_then(|t| t.se("b_y")).expect("se");
    let mut bias = mag.bias;
    bias[1] += 20.0 * se;
    let moved = TriadTruth::new(Matrix3::from_fn(|i, j| mag.forward[i][j]), bias, mag.noise, mag.field);
    let (b, _) = calibration(&acc, &moved, &st, &mut rng);
    let c = compare(&a, &b).expect("compares");
    let p = c.parameters.iter().find(|p| p.sensor == Sensor::Magnetometer && p.name == "b_y").expect("b_y");
    eprintln!("b_y moved by 20 σ ({:.3e}): change {:.3e}, se {:.3e}, z {:.2}", 20.0 * se, p.diff, p.se.unwrap_or(0.0), p.z.unwrap_or(0.0));
    assert!(p.flagged && p.z.is_some_and(|z| z > 10.0));
    assert_eq!(c.flagged, 1, "{:?}", c.parameters.iter().filter(|p| p.flagged).map(|p| &p.name).collect::<Vec<_>>());
}

fn edited(json: &str, f: impl FnOnce(&mut Value)) -> Calibration {
    let mut v: Value = serde_json::from_str(json).expect("json");
    f(&mut v);
    calfile::load(&v.to_string()).expect("loads")
}

#[test]
fn identical_files_and_refusals() {
    let (acc, mag, mut rng) = module(5);
    let (a, json) = calibration(&acc, &mag, &stations(), &mut rng);
    let c = compare(&a, &a).expect("compares");
    assert_eq!((c.flagged, c.compared, c.max_abs_z), (0, 24, Some(0.0)));
    let keys = serde_json::to_value(&c.parameters[0]).expect("json");
    for k in ["sensor", "name", "old", "new", "diff", "se", "z", "flagged"] {
        assert!(keys.get(k).is_some(), "{k}");
    }
    let axes = edited(&json, |v| v["accelerometer"]["axes"] = "-X-Y+Z".into());
    let e = compare(&a, &axes).expect_err("axes").to_string();
    assert!(e.starts_with("compare: the accelerometer axis mappings differ (+X+Y+Z and -X-Y+Z)"), "{e}");
    let field = edited(&json, |v| v["magnetometer"]["field"] = 51000.0.into());
    let e = compare(&a, &field).expect_err("field").to_string();
    assert!(e.starts_with("compare: the magnetometer calibrations are scaled to different fields (1 and 51000)"), "{e}");
    let g_only = edited(&json, |v| v["magnetometer"] = Value::Null);
    let c = compare(&a, &g_only).expect("one triad");
    assert_eq!(c.parameters.len(), 12);
    assert!(c.notes.iter().any(|n| n.contains("only the old calibration has a magnetometer")));
}

#[test]
fn temperature_coefficients_are_compared_too() {
    let text = include_str!("data/cal-temperature.json");
    let a = calfile::load(text).expect("loads");
    let b = edited(text, |v| {
        let c = &mut v["accelerometer"]["temperature"]["coefficients"]["m_xx"][1];
        *c = (c.as_f64().unwrap_or(0.0) + 10.0 * 6.001e-6 * std::f64::consts::SQRT_2).into();
    });
    let c = compare(&a, &b).expect("compares");
    // 24 parameters, 9 × 2 accelerometer and 9 × 1 magnetometer temperature coefficients
    assert_eq!(c.parameters.len(), 24 + 18 + 9);
    let p = c.parameters.iter().find(|p| p.name == "m_xx_t1" && p.sensor == Sensor::Accelerometer).expect("m_xx_t1");
    assert!(p.flagged && (p.z.unwrap_or(0.0) - 10.0).abs() < 1e-6, "{p:?}");
    assert_eq!(c.flagged, 1);
    let shifted = edited(text, |v| v["magnetometer"]["temperature"]["ref_c"] = 30.0.into());
    let e = compare(&a, &shifted).expect_err("ref").to_string();
    assert!(e.contains("different reference temperatures (25 °C and 30 °C)"), "{e}");
}
