//! Applying a calibration: survey angles within their predicted errors of the truth,
//! interference caught by QC, the World Magnetic Model's reference, limits and units,
//! schema refusals, a hand-made temperature model, the coefficient CSV and the
//! certificate's ratios. Natively and in wasm (no files: fixtures by `include_str!`).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::geometry::{wrap_deg, Orientation};
use drillcal::base::limits::{parse_limits, BLimit, Limits, LimitsGiven};
use drillcal::base::rng::Rng;
use drillcal::base::units::UnitSource;
use drillcal::base::warning::Warning;
use drillcal::calibrate::{calibrate, Options};
use drillcal::field::apply::{apply, ApplyOptions, ApplyReport, Place, Source};
use drillcal::field::calfile::UnitOptions;
use drillcal::field::calfile::{self, Calibration};
use drillcal::field::certificate::certificate;
use drillcal::profile::{Profile, Timing};
use drillcal::simulate::survey::{survey, SurveyOptions};
use drillcal::simulate::{read_module, ErrorSizes, SimOptions, TriadTruth};
use serde_json::Value;

const TEMPERATURE: &str = include_str!("data/cal-temperature.json");

/// A random module whose magnetometer reads `h` (nT, or 1 = normalized) with noise
/// `noise` of each field, read over the dual profile at `dip`, calibrated, and the
/// calibration file read back.
fn calibrated(seed: u64, dip: f64, h: f64, noise: f64) -> (TriadTruth, TriadTruth, Calibration, String) {
    let mut rng = Rng::new(seed);
    let acc = TriadTruth::random(&mut rng, &ErrorSizes::default(), noise, 1.0);
    let mag = TriadTruth::random(&mut rng, &ErrorSizes::default(), noise * h, h);
    let p = Profile::new(dip, &Timing::default()).expect("profile");
    let stations: Vec<Orientation> = p.profiles.dual.iter().map(|s| s.orientation()).collect();
    let sim = read_module(&SimOptions { dip_deg: dip, ..Default::default() }, acc.clone(), mag.clone(), &stations, &mut rng);
    let o = Options { dip_deg: Some(dip), h, meta: [("module".to_string(), format!("SIM-{seed}"))].into(), ..Default::default() };
    let report = calibrate(&sim.samples(), &o).expect("calibrates");
    let json = serde_json::to_string(&report).expect("json");
    (acc, mag, calfile::load(&json).expect("loads"), json)
}

fn err(e: drillcal::Error) -> String {
    e.to_string()
}

#[test]
fn survey_angles_within_their_predicted_errors() {
    // 20 modules × 30 shots at random attitudes, shot noise as the calibration's
    let mut z: [Vec<f64>; 4] = Default::default();
    for seed in 0..20 {
        let (acc, mag, cal, _) = calibrated(100 + seed, 73.0, 51000.0, 1e-3);
        let sv = survey(&acc, &mag, &SurveyOptions { shots: 30, seed: 500 + seed, dip_deg: 73.0, ..Default::default() }).expect("survey");
        let r = apply(&cal, &sv.samples(false), &ApplyOptions::default()).expect("applies");
        assert!(r.predicted);
        for (row, shot) in r.rows.iter().zip(&sv.shots) {
            let got = [row.inclination_deg, row.azimuth_deg, row.toolface_gravity_deg, row.toolface_magnetic_deg];
            let want = [shot.inclination_deg, shot.azimuth_deg, shot.toolface_deg, shot.toolface_magnetic_deg];
            let sd = [row.inclination_std_deg, row.azimuth_std_deg, row.toolface_gravity_std_deg, row.toolface_magnetic_std_deg];
            for k in 0..4 {
                let e = wrap_deg(got[k].expect("angle") - want[k], 360.0);
                z[k].push(e / sd[k].expect("predicted"));
            }
        }
    }
    for (k, name) in ["inclination", "azimuth", "gravity tool face", "magnetic tool face"].iter().enumerate() {
        let rms = (z[k].iter().map(|x| x * x).sum::<f64>() / z[k].len() as f64).sqrt();
        let worst = z[k].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        eprintln!("{name}: {} shots, rms |error|/predicted {rms:.3}, worst {worst:.2}", z[k].len());
        assert!((0.8..1.2).contains(&rms), "{name}: rms error/predicted {rms}");
        assert!(worst < 4.5, "{name}: worst error/predicted {worst}");
    }
}

#[test]
fn interference_fails_qc_and_clean_shots_pass() {
    let (acc, mag, cal, _) = calibrated(7, 73.0, 51000.0, 1e-3);
    let bad = vec![3, 11, 25, 40, 52];
    let o = SurveyOptions {
        shots: 60,
        seed: 8,
        noise_g: Some(2e-4),
        noise_h: Some(2e-4 * 51000.0),
        interference_shots: bad.clone(),
        interference: 1500.0,
        ..Default::default()
    };
    let sv = survey(&acc, &mag, &o).expect("survey");
    for &k in &bad {
        let s = &sv.shots[k];
        // in truth each of these is outside the 300 nT / 0.25° rule
        assert!((s.b_total - 51000.0).abs() > 300.0 || (s.dip_deg - 73.0).abs() > 0.25, "shot {k}: {} nT, {}°", s.b_total, s.dip_deg);
    }
    let r = apply(&cal, &sv.samples(true), &ApplyOptions::default()).expect("applies");
    let want: Vec<usize> = bad.iter().map(|k| k + 1).collect();
    assert_eq!(r.qc.failed_lines, want);
    assert_eq!((r.qc.rows_passed, r.qc.rows_failed, r.qc.pass), (55, 5, false));
    let worst_clean = r.rows.iter().filter(|x| x.pass).map(|x| x.b_total_diff.expect("b").abs()).fold(0.0, f64::max);
    let worst_dip = r.rows.iter().filter(|x| x.pass).map(|x| x.dip_diff_deg.expect("dip").abs()).fold(0.0, f64::max);
    eprintln!("clean shots: worst |ΔB| {worst_clean:.0} nT, worst |Δdip| {worst_dip:.3}°; failed {:?}", r.qc.failed_lines);
    assert_eq!(r.qc.reference.field_source, Source::Calibration);
    assert_eq!(r.units.h_output, "nT");
    assert!(r.table_errors.is_some());
}

#[test]
fn reference_and_limits_from_the_world_magnetic_model() {
    let place = Place { lat_deg: 44.43, lon_deg: 26.10, height_m: 0.0, date: "2026-06-01".into() };
    let f = drillcal::base::dip::field_at(44.43, 26.10, 0.0, "2026-06-01").expect("wmm");
    let (acc, mag, cal, _) = calibrated(21, f.dip_deg, f.total_field_nt, 5e-4);
    let sv = survey(&acc, &mag, &SurveyOptions { shots: 40, seed: 22, dip_deg: f.dip_deg, ..Default::default() }).expect("survey");
    let o = ApplyOptions { place: Some(place), ..Default::default() };
    let r = apply(&cal, &sv.samples(false), &o).expect("applies");
    let q = &r.qc;
    assert_eq!((q.reference.field, q.reference.dip_deg), (Some(f.total_field_nt), Some(f.dip_deg)));
    assert_eq!((q.reference.field_source, q.reference.dip_source, q.reference.field_units.as_str()), (Source::Wmm, Source::Wmm, "nT"));
    assert_eq!(q.reference.wmm.as_ref().map(|w| w.field.model.as_str()), Some("WMM2025"));
    assert_eq!((q.limits.g, q.limits.b, q.limits.dip_deg), (Some(0.003), Some(300.0), Some(0.25)));
    assert!(q.pass, "failed {:?}", q.failed_lines);
    // the same shots checked against Houston's field fail on Btotal and dip
    let houston = drillcal::base::dip::field_at(29.76, -95.37, 0.0, "2026-06-01").expect("wmm");
    let o = ApplyOptions {
        place: Some(Place { lat_deg: 29.76, lon_deg: -95.37, height_m: 0.0, date: "2026-06-01".into() }),
        ..Default::default()
    };
    let r = apply(&cal, &sv.samples(false), &o).expect("applies");
    assert_eq!(r.qc.reference.field, Some(houston.total_field_nt));
    assert_eq!((r.qc.failed_by.b_total, r.qc.failed_by.dip), (40, 40));
    eprintln!(
        "WMM2025 Bucharest {:.0} nT {:.3}°, Houston {:.0} nT {:.3}°",
        f.total_field_nt, f.dip_deg, houston.total_field_nt, houston.dip_deg
    );
}

#[test]
fn limits_parse_and_refuse_what_cannot_be_checked() {
    let d = parse_limits("g=0.003,b=300,dip=0.25").expect("default");
    assert_eq!((d.g_fraction, d.b, d.dip_deg), (Some(0.003), Some(BLimit::Plain(300.0)), Some(0.25)));
    let l = parse_limits("b=0.6%, dip=off, g=3mg").expect("parts");
    assert_eq!((l.g_fraction, l.b, l.dip_deg), (Some(0.003), Some(BLimit::Fraction(0.006)), None));
    assert_eq!(parse_limits("b=0.3uT").expect("unit").b, Some(BLimit::Nt(300.0)));
    for (text, want) in [
        ("x=3", "limits: unknown key \"x\" in \"x=3\""),
        ("b=abc", "limits b: cannot read \"abc\""),
        ("dip=-1", "limits dip: must be a number > 0"),
        ("g=0.5", "limits g: \"0.5\" is 50 % of G"),
        ("b=300furlongs", "limits b: unknown unit \"furlongs\""),
        ("b=300,b=200", "limits: b is given twice"),
        ("b300", "limits: \"b300\" is not KEY=VALUE"),
    ] {
        let e = err(parse_limits(text).expect_err(text));
        assert!(e.starts_with(want), "{text}: {e}");
    }
    // the page's values per check: numbers, texts with units, off; one error names its key
    let given = |json: &str| serde_json::from_str::<LimitsGiven>(json).expect(json).spec();
    let v = given(r#"{"g": 0.002, "b": "0.6%", "dip": "off"}"#).expect("values");
    assert_eq!(
        (v.g_fraction, v.b, v.dip_deg, v.text.as_str()),
        (Some(0.002), Some(BLimit::Fraction(0.006)), None, "g=0.002,b=0.6%,dip=off")
    );
    assert_eq!(given(r#"{"b": 250}"#).expect("b").b, Some(BLimit::Plain(250.0)));
    assert_eq!(
        given(r#"{"b": "0.3uT", "g": "3mg"}"#).expect("units"),
        parse_limits("b=0.3uT,g=3mg").map(|l| Limits { text: "g=3mg,b=0.3uT".into(), ..l }).expect("text")
    );
    assert!(err(given(r#"{"dip": -1}"#).expect_err("negative")).starts_with("limits dip: must be a number > 0"));
    assert!(err(given(r#"{"g": 0.5}"#).expect_err("half of G")).starts_with("limits g: \"0.5\" is 50 % of G"));
    assert!(serde_json::from_str::<LimitsGiven>(r#"{"bt": 3}"#).is_err());
    // a normalized magnetometer: 300 (nT) means nothing in its field units
    let (acc, mag, cal, _) = calibrated(31, 73.0, 1.0, 1e-3);
    let s = survey(&acc, &mag, &SurveyOptions { shots: 10, seed: 32, ..Default::default() }).expect("survey").samples(false);
    let e = err(apply(&cal, &s, &ApplyOptions::default()).expect_err("default b on normalized"));
    assert!(e.starts_with("limits b: 300 field units is 30000 % of the reference field 1"), "{e}");
    assert!(e.contains("magnetometer's unit") && e.contains("b=0.6%"), "{e}");
    let o = ApplyOptions { limits: Some("b=300nT".into()), ..Default::default() };
    assert!(err(apply(&cal, &s, &o).expect_err("nT on unknown")).contains("cannot be checked"));
    let o = ApplyOptions {
        place: Some(Place { lat_deg: 47.9, lon_deg: -97.0, height_m: 0.0, date: "2026-01-01".into() }),
        ..Default::default()
    };
    assert!(err(apply(&cal, &s, &o).expect_err("WMM nT on unknown")).contains("the World Magnetic Model's field"));
    let o = ApplyOptions { limits: Some("b=0.6%".into()), ..Default::default() };
    let r = apply(&cal, &s, &o).expect("relative limit");
    assert_eq!((r.qc.limits.b, r.units.h_output.as_str()), (Some(0.006), "field units"));
    assert!(r.qc.pass);
    // told its unit, the same calibration is checked in nT
    let o = ApplyOptions { h_units: Some("51000nT".into()), ..Default::default() };
    let r = apply(&cal, &s, &o).expect("with units");
    assert_eq!((r.qc.limits.b, r.qc.reference.field), (Some(300.0), Some(51000.0)));
    assert!((r.rows[0].b_total.expect("b") - 51000.0).abs() < 300.0);
    // a reference in the wrong unit is impossible to miss
    let o = ApplyOptions {
        h_units: Some("51000nT".into()),
        reference_field: Some("51".into()),
        limits: Some("b=0.6%".into()),
        ..Default::default()
    };
    let r = apply(&cal, &s, &o).expect("wrong unit");
    assert!(r.warnings.iter().any(|w| w.to_string().contains("the units of the calibration and the reference differ")), "{:?}", r.warnings);
    assert_eq!(r.qc.rows_failed, 10);
}

fn edited(json: &str, f: impl FnOnce(&mut Value)) -> String {
    let mut v: Value = serde_json::from_str(json).expect("json");
    f(&mut v);
    v.to_string()
}

#[test]
fn schema_refusals() {
    let (_, _, cal, json) = calibrated(41, 73.0, 1.0, 1e-3);
    assert!(cal.accelerometer.is_some() && cal.magnetometer.is_some());
    let old = edited(&json, |v| {
        v.as_object_mut().map(|o| o.remove("schema"));
    });
    let e = err(calfile::load(&old).expect_err("no schema"));
    assert_eq!(
        e,
        "calibration: the file has no \"schema\": it was written by an older drillcal; calibrate the run again with this version and use the calibration file it writes"
    );
    let other = edited(&json, |v| v["schema"] = "drillcal.calibration/2".into());
    let e = err(calfile::load(&other).expect_err("other schema"));
    assert!(e.contains("\"drillcal.calibration/2\"") && e.contains("\"drillcal.calibration/1\""), "{e}");
    assert!(err(calfile::load("{\"schema\": ").expect_err("not json")).starts_with("calibration: not a JSON file"));
    assert!(err(calfile::load("[1, 2]").expect_err("array")).contains("expected a JSON object"));
    // a JSON of something else is called that, not an older drillcal's
    assert_eq!(
        err(calfile::load("{\"hello\": 1}").expect_err("foreign")),
        "calibration: not a drillcal calibration file: a JSON object with no \"schema\" and no accelerometer or magnetometer (its keys: hello)"
    );
    let none = edited(&json, |v| {
        v["accelerometer"] = Value::Null;
        v["magnetometer"] = Value::Null;
    });
    assert!(err(calfile::load(&none).expect_err("no triads")).contains("neither an accelerometer nor a magnetometer"));
    let hand = edited(&json, |v| v["accelerometer"]["m"]["m_xx"] = 1.5.into());
    assert!(err(calfile::load(&hand).expect_err("edited")).starts_with("calibration: accelerometer: matrix differs from R·M"));
    let missing = edited(&json, |v| {
        v["magnetometer"].as_object_mut().map(|o| o.remove("bias"));
    });
    assert!(err(calfile::load(&missing).expect_err("bias")).starts_with("calibration: magnetometer: missing field `bias`"));
}

#[test]
fn a_calibration_file_reads_back_exactly() {
    let (_, _, cal, json) = calibrated(51, 73.0, 1.0, 1e-3);
    let v: Value = serde_json::from_str(&json).expect("json");
    let t = cal.accelerometer.as_ref().expect("g");
    assert_eq!(t.cal.b[1], v["accelerometer"]["bias"][1].as_f64().expect("b_y"));
    assert_eq!(t.se("m_yz"), v["accelerometer"]["std_err"]["m_yz"].as_f64());
    let cov = t.covariance.expect("covariance");
    let file = v["accelerometer"]["covariance"]["matrix"][11][11].as_f64().expect("psi");
    assert!((cov[(11, 11)].to_degrees().to_degrees() - file).abs() <= 1e-12 * file);
    assert_eq!(cal.meta.get("module").map(String::as_str), Some("SIM-51"));
    assert_eq!(cal.dip_used_deg, Some(73.0));
}

/// The correction at temperature T by hand: p(T) = Σ p_j ΔT^j, c = Rz(ψ)Ry(θ)Rx(φ)·M(T)·(r − b(T)).
fn by_hand(t: &Value, raw: [f64; 3], temp: f64) -> [f64; 3] {
    let names = ["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz", "b_x", "b_y", "b_z"];
    let dt = temp - t["temperature"]["ref_c"].as_f64().expect("ref");
    let p: Vec<f64> = names
        .iter()
        .map(|n| {
            let c = t["temperature"]["coefficients"][n].as_array().expect("coefficients");
            c.iter().enumerate().map(|(j, x)| x.as_f64().expect("number") * dt.powi(j as i32)).sum()
        })
        .collect();
    let u = [raw[0] - p[6], raw[1] - p[7], raw[2] - p[8]];
    let mut c = [p[0] * u[0] + p[1] * u[1] + p[2] * u[2], p[3] * u[1] + p[4] * u[2], p[5] * u[2]];
    let ang = |k: &str| t[k].as_f64().expect("angle").to_radians();
    let (s, k) = ang("phi_deg").sin_cos();
    c = [c[0], k * c[1] - s * c[2], s * c[1] + k * c[2]];
    let (s, k) = ang("theta_deg").sin_cos();
    c = [k * c[0] + s * c[2], c[1], -s * c[0] + k * c[2]];
    let (s, k) = ang("psi_deg").sin_cos();
    [k * c[0] - s * c[1], s * c[0] + k * c[1], c[2]]
}

#[test]
fn hand_made_temperature_model() {
    let cal = calfile::load(TEMPERATURE).expect("loads");
    let v: Value = serde_json::from_str(TEMPERATURE).expect("json");
    let m = cal.accelerometer.as_ref().and_then(|t| t.temperature.as_ref()).expect("model");
    assert_eq!((m.ref_c, m.order, m.range_c), (25.0, 2, [20.0, 150.0]));
    let temps = vec![25.0, 90.0, 150.0, 170.0, 10.0, 60.0];
    let g: Vec<[f64; 3]> = vec![[0.1, 0.2, 0.98], [-0.5, 0.3, 0.8], [0.7, -0.7, 0.1], [0.0, 0.0, 1.0], [0.3, 0.9, -0.3], [1.0, 0.0, 0.0]];
    let h: Vec<[f64; 3]> = g.iter().map(|r| [r[2] * 21000.0 + 300.0, r[0] * 40000.0, r[1] * 30000.0 - 100.0]).collect();
    let s = drillcal::base::samples::Samples {
        lines: (10..16).collect(),
        g: Some(g.clone()),
        h: Some(h.clone()),
        temp: Some(temps.clone()),
        ..Default::default()
    };
    let r = apply(&cal, &s, &ApplyOptions { limits: Some("g=off,b=off,dip=off".into()), ..Default::default() }).expect("applies");
    let mut worst: f64 = 0.0;
    for (i, row) in r.rows.iter().enumerate() {
        for (got, want, scale) in [
            (row.g.expect("g"), by_hand(&v["accelerometer"], g[i], temps[i]), 1.0),
            (row.h.expect("h"), by_hand(&v["magnetometer"], h[i], temps[i]), 50000.0),
        ] {
            for k in 0..3 {
                worst = worst.max((got[k] - want[k]).abs() / scale);
            }
        }
        assert_eq!(row.temp_c, Some(temps[i]));
    }
    eprintln!("temperature model: worst |apply − hand formula| {worst:.1e} of the field");
    assert!(worst < 1e-13, "{worst}");
    // the model moves the correction: at 150 °C m_xx is 1.01 + 125·1.2e-4 − 125²·3e-7
    let t150 = cal.accelerometer.as_ref().expect("g").cal_at(Some(150.0));
    assert!((t150.m[0] - (1.01 + 125.0 * 1.2e-4 - 125.0 * 125.0 * 3e-7)).abs() < 1e-15);
    let out: Vec<String> =
        r.warnings.iter().filter(|w| matches!(w, Warning::TemperatureOutOfRange { .. })).map(|w| w.to_string()).collect();
    assert_eq!(out, ["2 rows outside the calibration's temperature range 20–150 °C, corrected by extrapolating its model: lines 13–14"]);
    // without a temperature column: corrected at the reference temperature, with a note
    let s25 = drillcal::base::samples::Samples { temp: None, ..s };
    let r = apply(&cal, &s25, &ApplyOptions { limits: Some("g=off,b=off,dip=off".into()), ..Default::default() }).expect("applies");
    assert!(r.notes.iter().any(|n| matches!(n, Warning::TemperatureNotRead { column: None, .. })), "{:?}", r.notes);
    let at_ref: [f64; 3] = cal.accelerometer.as_ref().expect("g").correct(&g[0], None).into();
    assert_eq!(r.rows[0].g.expect("g"), at_ref);
    // an edited p_0 is refused
    let bad = edited(TEMPERATURE, |v| v["magnetometer"]["temperature"]["coefficients"]["b_y"][0] = (-140.0).into());
    assert!(err(calfile::load(&bad).expect_err("p0")).contains("b_y's p_0 -140 is not its value at ref_c -145"));
}

#[test]
fn coefficient_csv() {
    let cal = calfile::load(TEMPERATURE).expect("loads");
    let csv = calfile::coefficients_csv(&cal);
    let rows: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows[0], "sensor,parameter,value,std_err,unit,p1,p1_std_err,p2,p2_std_err");
    assert_eq!(rows.len(), 1 + 24);
    assert_eq!(rows[1], "accelerometer,m_xx,1.01,0.0002,field/raw,0.00012,0.000006001,-0.0000003,0.000000015999999999999998");
    assert!(rows.contains(&"magnetometer,b_x,310,15,raw,0.8,0.04000000100000001,,"), "{csv}");
    assert!(rows.contains(&"magnetometer,psi_deg,1.2,0.02,deg,,,,"), "{csv}");
    assert!(csv.contains("# meta module: TEMP-1\n"));
    // a calibration without temperature models has the five columns only
    let (_, _, cal, _) = calibrated(61, 73.0, 1.0, 1e-3);
    let csv = calfile::coefficients_csv(&cal);
    assert!(csv.lines().any(|l| l == "sensor,parameter,value,std_err,unit"));
    assert_eq!(csv.lines().filter(|l| l.starts_with("magnetometer,")).count(), 12);
}

fn hand_cert() -> String {
    serde_json::json!({
        "schema": "drillcal.calibration/1",
        "meta": {"module": "CERT-1", "profile": "common"},
        "dip_used_deg": 73.0,
        "accelerometer": {
            "bias": [0.01, 0.0, -0.01], "m": {"m_xx": 1.02, "m_xy": 0.0, "m_xz": 0.0, "m_yy": 0.99, "m_yz": 0.0, "m_zz": 1.01},
            "phi_deg": 0.0, "theta_deg": 0.0, "psi_deg": 0.0, "field": 1.0, "axes": "+X+Y+Z",
            "std_err": {"m_xx": 5e-4, "m_yy": 2e-4, "m_zz": 1e-4, "b_x": 1e-4, "b_y": 2e-4, "b_z": 3e-4}
        },
        "magnetometer": {
            "bias": [100.0, 50.0, 0.0], "m": {"m_xx": 1.0, "m_xy": 0.0, "m_xz": 0.0, "m_yy": 1.0, "m_yz": 0.0, "m_zz": 1.0},
            "phi_deg": 0.0, "theta_deg": 0.0, "psi_deg": 90.0, "field": 50000.0,
            "std_err": {"m_xx": 8e-4, "m_yy": 8e-4, "m_zz": 8e-4},
            "covariance": {
                "names": ["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz", "b_x", "b_y", "b_z", "phi_deg", "theta_deg", "psi_deg"],
                "matrix": (0..12).map(|i| (0..12).map(|j| if i != j { 0.0 } else { [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 100.0, 1225.0, 400.0, 0.0, 0.0, 0.0][i] }).collect::<Vec<f64>>()).collect::<Vec<_>>()
            }
        }
    })
    .to_string()
}

#[test]
fn certificate_ratios_against_a_hand_computation() {
    let cal = calfile::load(&hand_cert()).expect("loads");
    let c = certificate(&cal, None, &UnitOptions::default()).expect("certificate");
    let g = &c.triads[0].error_model;
    // accelerometer: σ_bias,i = m_ii·σ_b,i (field units) × 9.80665 m/s² per unit, over 0.004 m/s²
    let want = [1.02 * 1e-4, 0.99 * 2e-4, 1.01 * 3e-4].map(|x: f64| x * 9.80665 / 0.004);
    for i in 0..3 {
        assert!((g.bias_ratio[i].expect("ratio") - want[i]).abs() < 1e-12, "{i}: {:?} vs {want:?}", g.bias_ratio);
    }
    assert!((g.scale_ratio[0].expect("scale") - 5e-4 / 1.02 / 0.0005).abs() < 1e-12);
    assert!((g.scale_ratio[2].expect("scale") - 1e-4 / 1.01 / 0.0005).abs() < 1e-12);
    // magnetometer in nT (inferred from 50000), ψ = 90°: corrected x sees the raw y bias (35 nT: 0.5 of 70 nT)
    let h = &c.triads[1].error_model;
    let want = [35.0 / 70.0, 10.0 / 70.0, 20.0 / 70.0];
    for i in 0..3 {
        assert!((h.bias_ratio[i].expect("ratio") - want[i]).abs() < 1e-12, "{i}: {:?}", h.bias_ratio);
    }
    assert_eq!(h.bias_ratio_max, Some(0.5));
    assert!((h.scale_ratio_max.expect("scale") - 0.5).abs() < 1e-12);
    assert_eq!(c.triads[1].unit.source, UnitSource::Inferred);
    // the common profile at the calibration's dip: its table time, computed
    let p = Profile::new(73.0, &Timing::default()).expect("profile");
    assert_eq!((c.profile.orientations, c.profile.table_time_s), (Some(p.times.common_count), Some(p.times.common_s)));
    // a normalized magnetometer's bias ratio needs its unit: none without, exact with
    let norm = edited(&hand_cert(), |v| v["magnetometer"]["field"] = 1.0.into());
    let cal = calfile::load(&norm).expect("loads");
    let c = certificate(&cal, None, &UnitOptions::default()).expect("certificate");
    assert_eq!(c.triads[1].error_model.bias_ratio, [None, None, None]);
    assert!(c.notes.iter().any(|n| n.contains("magnetometer's unit is unknown")), "{:?}", c.notes);
    let c = certificate(&cal, None, &UnitOptions { h_units: Some("0.01nT".into()), ..Default::default() }).expect("certificate");
    assert!((c.triads[1].error_model.bias_ratio[0].expect("ratio") - 35.0 * 0.01 / 70.0).abs() < 1e-12);
}

#[test]
fn certificate_of_a_calibration_with_its_check_run() {
    let (acc, mag, cal, _) = calibrated(71, 73.0, 51000.0, 1e-3);
    let sv = survey(&acc, &mag, &SurveyOptions { shots: 20, seed: 72, ..Default::default() }).expect("survey");
    let r: ApplyReport = apply(&cal, &sv.samples(true), &ApplyOptions::default()).expect("applies");
    let c = certificate(&cal, Some(&r), &UnitOptions::default()).expect("certificate");
    let qc = c.qc.as_ref().expect("qc");
    assert_eq!((qc.rows, qc.pass), (20, r.qc.pass));
    for t in &c.triads {
        let m = &t.error_model;
        eprintln!(
            "{}: bias ratio max {:.3}, scale ratio max {:.3} ({})",
            t.sensor,
            m.bias_ratio_max.unwrap_or(f64::NAN),
            m.scale_ratio_max.unwrap_or(f64::NAN),
            m.conversion
        );
        assert!(m.bias_ratio_max.is_some() && m.scale_ratio_max.is_some());
    }
    let v = serde_json::to_value(&c).expect("json");
    for k in ["meta", "schema", "generated_by", "profile", "triads", "quality", "qc", "error_model", "notes"] {
        assert!(v.get(k).is_some(), "{k}");
    }
}

fn leaves(v: &Value, path: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| leaves(x, format!("{path}/{k}"), out)),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| leaves(x, format!("{path}/{i}"), out)),
        _ => out.push(path),
    }
}

#[test]
fn edited_files_never_panic() {
    // every leaf of a calibration file (the hand-made one with temperature models, and a
    // calibrated one's magnetometer) set to odd values: loaded, applied, compared and
    // certified, each either works or says why
    let (acc, mag, _, json) = calibrated(81, 73.0, 51000.0, 1e-3);
    let sv = survey(&acc, &mag, &SurveyOptions { shots: 5, seed: 82, ..Default::default() }).expect("survey");
    let s = sv.samples(true);
    let s_temp = drillcal::base::samples::Samples { temp: Some(vec![-40.0, 25.0, 90.0, 200.0, 1e6]), ..s.clone() };
    let base = calfile::load(TEMPERATURE).expect("loads");
    let (mut cases, mut loaded) = (0, 0);
    for text in [TEMPERATURE, json.as_str()] {
        let doc: Value = serde_json::from_str(text).expect("json");
        let mut paths = Vec::new();
        for key in ["schema", "meta", "accelerometer", "magnetometer", "dip_used_deg"] {
            if let Some(v) = doc.get(key) {
                leaves(v, format!("/{key}"), &mut paths);
            }
        }
        for p in &paths {
            for odd in [Value::from(0.0), Value::from(-1.0), Value::from(1e300), Value::Null, Value::from("+X-Z+Y"), Value::from(7u64)] {
                let mut d = doc.clone();
                if let Some(slot) = d.pointer_mut(p) {
                    *slot = odd;
                }
                cases += 1;
                let Ok(cal) = calfile::load(&d.to_string()) else { continue };
                loaded += 1;
                for samples in [&s, &s_temp] {
                    for o in [
                        ApplyOptions::default(),
                        ApplyOptions { limits: Some("b=0.6%".into()), h_units: Some("nT".into()), ..Default::default() },
                    ] {
                        let _ = apply(&cal, samples, &o);
                    }
                }
                let _ = drillcal::field::compare::compare(&base, &cal);
                let _ = certificate(&cal, None, &UnitOptions::default());
                let _ = calfile::coefficients_csv(&cal);
            }
        }
    }
    eprintln!("{cases} edited files, {loaded} loaded; none panicked");
    assert!(cases > 1000 && loaded > 0);
}

/// A calibration without a typed dip checks later runs against its calibrated rows' own
/// dip (the quality report's mean), not the estimate step 3 took before the alignment
/// (which a mounting misalignment of a few tenths of a degree moves): its own table run,
/// read at 10⁻⁴ noise, passes the dip check.
#[test]
fn the_calibrations_own_dip_is_that_of_its_calibrated_rows() {
    let sim = drillcal::simulate::simulate(&SimOptions {
        dip_deg: 73.0,
        profile: "common".into(),
        seed: 1,
        noise_g: 1e-4,
        noise_h: 1e-4,
        ..Default::default()
    })
    .expect("simulate");
    let csv = sim.csv();
    let r = drillcal::calibrate::calibrate_csv(&csv, &Options::default()).expect("calibrates");
    let cal = calfile::load(&serde_json::to_string(&r).expect("json")).expect("loads");
    let mean = cal.quality.dip_mean_deg.expect("a dip from the rows");
    let step3 = cal.dip_used_deg.expect("the dip step 3 used");
    assert!((mean - step3).abs() > 0.1, "the two differ in this module (step 3 {step3}, rows {mean})");
    let o = ApplyOptions { limits: Some(LimitsGiven::from("b=0.6%")), ..Default::default() };
    let a = apply(&cal, &drillcal::intake::parse(&csv).expect("parses").samples, &o).expect("applies");
    assert_eq!(a.qc.reference.dip_deg, Some(mean));
    assert!(a.qc.pass, "its own rows pass: failed {:?}", a.qc.failed_lines);
}
