//! Temperature-compensated calibration (docs/MODEL.md §6) against simulated modules whose
//! sensor frames are known polynomials in temperature (fixed seeds): set-points, a
//! continuous cooling record, a cubic truth; the order chosen; honest standard errors;
//! the correction between the set-points. Runs natively and in headless Chromium (the
//! 200-module coverage check natively only).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::geometry::{inclination, Orientation};
use drillcal::base::params::SF_NAMES;
use drillcal::base::rng::Rng;
use drillcal::calibrate::{calibrate, Options, Report, TriadReport};
use drillcal::simulate::{simulate, SimOptions, Simulation, TriadTruth};
use nalgebra::Vector3;

const SETPOINTS: [f64; 5] = [25.0, 60.0, 95.0, 130.0, 165.0];

fn run(o: &SimOptions, temp_order: Option<usize>) -> (Report, Simulation) {
    let sim = simulate(o).expect("simulate");
    let r = calibrate(&sim.samples(), &Options { dip_deg: Some(o.dip_deg), temp_order, ..Default::default() }).expect("calibrate");
    (r, sim)
}

fn sim(seed: u64, temps: &[f64], cooling: Option<[f64; 2]>, truth_order: usize, noise: f64) -> SimOptions {
    let mut o = SimOptions {
        dip_deg: 73.0,
        profile: "dual".into(),
        seed,
        temps: temps.to_vec(),
        cooling,
        noise_g: noise,
        noise_h: noise,
        ..Default::default()
    };
    o.tempco.order = truth_order;
    if cooling.is_some() {
        o.repeats = 10;
    }
    o
}

/// (estimate − truth)/standard error of every temperature coefficient of a triad (the
/// truth's missing higher powers are 0).
fn coefficient_z(t: &TriadReport, truth: &TriadTruth) -> Vec<f64> {
    let (tp, tt) = (t.temperature.as_ref().expect("temperature"), truth.temperature.as_ref().expect("truth"));
    let mut z = Vec::new();
    for name in SF_NAMES {
        for (j, v) in tp.coefficients[name].iter().enumerate() {
            let w = tt.coefficients[name].get(j).copied().unwrap_or(0.0);
            z.push((v - w) / tp.std_err[name][j].expect("std err"));
        }
    }
    z
}

fn both<'a>(r: &'a Report, s: &'a Simulation) -> [(&'a TriadReport, &'a TriadTruth); 2] {
    [(r.accelerometer.as_ref().expect("g"), &s.accelerometer), (r.magnetometer.as_ref().expect("h"), &s.magnetometer)]
}

/// Set-points, a cooling record and a cubic truth: every coefficient within 4 standard
/// errors of the truth, over several seeds; the order chosen is the truth's in at least
/// 80 % of the triads (the rule of docs/MODEL.md §6 raises the order when any of nine new coefficients
/// exceeds 3σ: a false raise about 2.5 % of the time per step).
#[test]
fn coefficients_recovered_and_order_chosen() {
    let seeds: u64 = if cfg!(target_arch = "wasm32") { 3 } else { 10 };
    let cubic = [25.0, 53.0, 81.0, 109.0, 137.0, 165.0];
    for (name, temps, cooling, order, noise) in [
        ("set-points", &SETPOINTS[..], None, 2, 1e-3),
        ("cooling", &[][..], Some([165.0, 25.0]), 2, 1e-3),
        ("cubic, 6 set-points", &cubic[..], None, 3, 1e-4),
    ] {
        let (mut right, mut worst, mut n) = (0, 0.0f64, 0);
        for seed in 0..seeds {
            let (r, s) = run(&sim(100 + seed, temps, cooling, order, noise), None);
            for (t, truth) in both(&r, &s) {
                let tp = t.temperature.as_ref().expect("temperature");
                right += (tp.order == order) as usize;
                n += 1;
                if tp.order == order {
                    for z in coefficient_z(t, truth) {
                        worst = worst.max(z.abs());
                    }
                }
            }
        }
        eprintln!("{name}: order {order} chosen for {right} of {n} triads; worst |z| {worst:.2}");
        assert!(right * 10 >= n * 8, "{name}: the true order {order} chosen for only {right} of {n}");
        assert!(worst < 4.0, "{name}: a coefficient {worst:.2} standard errors from the truth");
    }
}

/// Between the set-points, on fresh noise-free readings at random orientations: the
/// corrected field modulus is within 0.6× the reading noise (RMS), and the inclination
/// from corrected gravity within 0.03° at noise 10⁻⁴; a single calibration that ignores
/// the temperature is several times worse there.
#[test]
fn correction_between_the_setpoints() {
    for (noise, limit) in [(1e-3, 0.6e-3), (1e-4, 0.6e-4)] {
        let (r, s) = run(&sim(7, &SETPOINTS, None, 2, noise), Some(2));
        let flat = calibrate(
            &drillcal::base::samples::Samples { temp: None, ..s.samples() },
            &Options { dip_deg: Some(73.0), ..Default::default() },
        )
        .expect("flat");
        let mut rng = Rng::new(9);
        for (k, (t, truth)) in both(&r, &s).into_iter().enumerate() {
            let flat_t = if k == 0 { flat.accelerometer.as_ref() } else { flat.magnetometer.as_ref() }.expect("flat triad");
            let (mut e2, mut flat2, mut inc, mut count) = (0.0, 0.0, 0.0f64, 0.0);
            for t_c in [42.5, 77.5, 112.5, 147.5] {
                let cal = t.cal_at(t_c);
                for _ in 0..50 {
                    let o = Orientation::new(360.0 * rng.uniform(), 180.0 * rng.uniform(), 360.0 * rng.uniform());
                    let v = if k == 0 { o.gravity() } else { o.field(73.0) };
                    let raw = Vector3::from(truth.read_exact_at(&v, Some(t_c)));
                    let c = cal.apply(&raw);
                    e2 += (c.norm() - truth.field).powi(2);
                    flat2 += (flat_t.cal.apply(&raw).norm() - truth.field).powi(2);
                    if k == 0 {
                        inc = inc.max((inclination(&c) - inclination(&v)).abs().to_degrees());
                    }
                    count += 1.0;
                }
            }
            let (rms, flat_rms) = ((e2 / count).sqrt(), (flat2 / count).sqrt());
            eprintln!("noise {noise:e}, triad {k}: |c| − F rms {rms:.2e} (single calibration {flat_rms:.2e}), inclination max {inc:.4}°");
            assert!(rms < limit, "noise {noise:e}: |c| − F rms {rms:.2e} ≥ {limit:.2e}");
            assert!(flat_rms > 2.0 * rms, "the temperature model should matter: {flat_rms:.2e} vs {rms:.2e}");
            if k == 0 && noise < 5e-4 {
                assert!(inc < 0.03, "inclination error {inc:.4}° at noise {noise:e}");
            }
        }
    }
}

/// One temperature, or a span under 10 °C: the column is read and said to be (nearly)
/// constant, and there is no temperature model (nothing to extrapolate); an order asked
/// for keeps the model; an order beyond what the set-points allow is an error naming both.
#[test]
fn no_temperature_model_for_one_temperature_or_a_small_span() {
    let (r, _) = run(&sim(3, &[60.0], None, 2, 1e-3), None);
    assert!(r.accelerometer.as_ref().is_some_and(|t| t.temperature.is_none()));
    assert!(r.magnetometer.as_ref().is_some_and(|t| t.temperature.is_none()));
    let said: Vec<String> = r.warnings.iter().map(|w| w.to_string()).collect();
    assert!(said.iter().any(|w| w == "temperature 60.0 °C throughout: no temperature model"), "{said:?}");
    let (r, _) = run(&sim(3, &[60.0, 66.0], None, 2, 1e-3), None);
    assert!(r.magnetometer.as_ref().is_some_and(|t| t.temperature.is_none()));
    let said: Vec<String> = r.warnings.iter().map(|w| w.to_string()).collect();
    assert!(said.iter().any(|w| w.starts_with("temperatures 60.0–66.0 °C, a span under the 10 °C")), "{said:?}");
    let (r, _) = run(&sim(3, &[60.0], None, 2, 1e-3), Some(0));
    let tp = r.accelerometer.as_ref().and_then(|t| t.temperature.as_ref()).expect("temperature model asked for");
    assert_eq!((tp.order, tp.setpoints.len(), tp.range_c), (0, 1, [60.0, 60.0]));
    let s = simulate(&sim(3, &[25.0, 95.0], None, 2, 1e-3)).expect("simulate");
    let e = calibrate(&s.samples(), &Options { dip_deg: Some(73.0), temp_order: Some(2), ..Default::default() })
        .expect_err("order 2 from 2 set-points");
    assert!(e.to_string().contains("order 2 needs at least 3 distinct temperatures") && e.to_string().contains("the file has 2"), "{e}");
}

/// 200 seeded modules at five set-points (order 2 requested, so that no choice biases it):
/// 64–73 % of the coefficients within 1 standard error of the truth, ≥ 99 % within 3.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn coefficient_standard_errors_are_honest() {
    let (mut n, mut in1, mut in3) = (0usize, 0usize, 0usize);
    for seed in 0..200u64 {
        let dip = [73.0, 45.0, 20.0, -35.0, 61.8][seed as usize % 5];
        let profile = if seed % 2 == 0 { "dual" } else { "common" };
        let o = SimOptions {
            dip_deg: dip,
            profile: profile.into(),
            ..sim(5000 + seed, &SETPOINTS, None, 2, [5e-4, 1e-3, 2e-3][seed as usize % 3])
        };
        let (r, s) = run(&o, Some(2));
        for (t, truth) in both(&r, &s) {
            for z in coefficient_z(t, truth) {
                n += 1;
                in1 += (z.abs() <= 1.0) as usize;
                in3 += (z.abs() <= 3.0) as usize;
            }
        }
    }
    let (p1, p3) = (in1 as f64 / n as f64, in3 as f64 / n as f64);
    eprintln!("temperature coefficients: {n} estimates, {:.2} % within 1σ, {:.2} % within 3σ", 100.0 * p1, 100.0 * p3);
    assert!((0.64..=0.73).contains(&p1), "within 1σ: {p1:.4}");
    assert!(p3 >= 0.99, "within 3σ: {p3:.4}");
}

/// Without a temperature column nothing changes (the golden file checks every value);
/// with one, the report has a temperature object per triad whose value at T_ref is the
/// reported m and bias.
#[test]
fn the_report_at_t_ref_is_the_polynomial_at_t_ref() {
    let (r, _) = run(&sim(11, &SETPOINTS, None, 2, 1e-3), None);
    for t in [r.accelerometer.as_ref(), r.magnetometer.as_ref()].into_iter().flatten() {
        let tp = t.temperature.as_ref().expect("temperature");
        assert_eq!(tp.ref_c, 25.0);
        assert_eq!(tp.range_c, [25.0, 165.0]);
        assert_eq!(tp.setpoints.len(), 5);
        for (k, name) in ["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz"].iter().enumerate() {
            assert!((tp.coefficients[*name][0] - t.m[*name]).abs() < 1e-12, "{name}");
            assert!((t.cal.m[k] - t.m[*name]).abs() < 1e-15);
        }
        for (k, name) in ["b_x", "b_y", "b_z"].iter().enumerate() {
            assert!((tp.coefficients[*name][0] - t.bias[k]).abs() < 1e-12, "{name}");
        }
        // the set-points lie on the polynomials within a few of their standard errors
        let model = tp.model();
        for sp in &tp.setpoints {
            let p = model.sf_at(sp.temp_c);
            let z = (sp.m["m_xx"] - p[0]) / sp.std_err["m_xx"].expect("se");
            assert!(z.abs() < 5.0, "set-point {} °C: m_xx {z:.1} σ off the polynomial", sp.temp_c);
        }
    }
    let (plain, _) = run(&sim(11, &[], None, 2, 1e-3), None);
    assert!(plain.accelerometer.as_ref().expect("g").temperature.is_none());
}

/// The calibration file carries the temperature model: loaded back and applied to fresh
/// readings of the module between the set-points (with their temperatures), the field
/// modulus is right to 0.6× the reading noise; a row outside the range is named.
#[test]
fn the_file_carries_the_model_to_apply() {
    let (r, s) = run(&sim(13, &SETPOINTS, None, 2, 1e-3), None);
    let cal = drillcal::field::calfile::load(&serde_json::to_string(&r).expect("json")).expect("loads");
    let mut rng = Rng::new(3);
    let mut text = String::from("gx,gy,gz,hx,hy,hz,temp\n");
    let temps = [40.0, 75.0, 110.0, 150.0, 180.0];
    for (k, &t_c) in temps.iter().cycle().take(40).enumerate() {
        let o = Orientation::new(360.0 * rng.uniform(), 180.0 * rng.uniform(), 360.0 * rng.uniform());
        let g = s.accelerometer.read_exact_at(&o.gravity(), Some(t_c));
        let h = s.magnetometer.read_exact_at(&o.field(73.0), Some(t_c));
        text.push_str(&format!("{},{},{},{},{},{},{t_c}\n", g[0], g[1], g[2], h[0], h[1], h[2]));
        let _ = k;
    }
    let o = drillcal::field::apply::ApplyOptions { limits: Some("g=off,b=off,dip=off".into()), ..Default::default() };
    let a = drillcal::field::apply::apply_csv(&cal, &text, &o).expect("applies");
    let inside: Vec<f64> =
        a.rows.iter().filter(|row| row.temp_c.is_some_and(|t| t <= 165.0)).map(|row| row.g_total.expect("g") - 1.0).collect();
    let rms = (inside.iter().map(|e| e * e).sum::<f64>() / inside.len() as f64).sqrt();
    assert!(rms < 0.6e-3, "|g| − 1 rms {rms:.2e} inside the range");
    let out = a.warnings.iter().find(|w| matches!(w, drillcal::calibrate::Warning::TemperatureOutOfRange { .. })).expect("180 °C named");
    assert!(out.to_string().contains("25–165 °C"), "{out}");
}
