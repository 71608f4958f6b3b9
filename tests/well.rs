//! The module's error model (sensor terms from its calibration, drift from a previous one,
//! JSON and IPM out, JSON back in) and the survey input's refusals; natively and in wasm.
//! The command line's exit status and JSON keys natively.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::field::calfile;
use drillcal::field::calfile::UnitOptions;
use drillcal::field::certificate::certificate;
use drillcal::field::well::library;
use drillcal::field::well::model::{ErrorModel, BENCH_ONLY};
use drillcal::field::well::survey::{self, HeaderOptions, Place};
use drillcal::field::well::terms::SENSOR_CODES;
use drillcal::field::well::uncertainty;
use serde_json::Value;

const CAL: &str = include_str!("data/cal-temperature.json");

/// The fixture with the magnetometer's z bias moved by `db` (raw nT).
fn moved(db: f64) -> calfile::Calibration {
    let mut v: Value = serde_json::from_str(CAL).expect("json");
    let b = v["magnetometer"]["bias"][2].as_f64().unwrap_or(0.0);
    v["magnetometer"]["bias"][2] = Value::from(b + db);
    // the temperature model's constant term is the bias at its reference temperature
    let p0 = v["magnetometer"]["temperature"]["coefficients"]["b_z"][0].as_f64().unwrap_or(0.0);
    v["magnetometer"]["temperature"]["coefficients"]["b_z"][0] = Value::from(p0 + db);
    calfile::load(&v.to_string()).expect("loads")
}

#[test]
fn bench_only_model_takes_the_certificates_standard_errors() {
    let cal = calfile::load(CAL).expect("loads");
    let o = UnitOptions::default();
    let m = ErrorModel::from_calibration(&cal, None, &o).expect("model");
    assert!(m.bench_only && m.notes.iter().any(|n| n == BENCH_ONLY), "{:?}", m.notes);
    let cert = certificate(&cal, None, &o).expect("certificate");
    let rev5 = ErrorModel::rev5();
    for (k, t) in m.terms.iter().enumerate() {
        if !SENSOR_CODES.contains(&t.code.as_str()) {
            assert_eq!(t, &rev5.terms[k], "{} keeps its Rev5 magnitude", t.code);
            continue;
        }
        let acc = t.code.starts_with('A');
        let em = &cert.triads.iter().find(|c| (c.sensor.letter() == 'g') == acc).expect("triad").error_model;
        let v = if t.code.contains("B") { em.bias_std } else { em.scale_std }.map(|x| x.expect("se"));
        let want = if t.code.contains("XY") { v[0].max(v[1]) } else { v[2] };
        assert!((t.magnitude - want).abs() <= 1e-15 * want, "{}: {} against {want}", t.code, t.magnitude);
        assert!(t.magnitude > 0.0 && t.magnitude < rev5.terms[k].magnitude, "{}: {}", t.code, t.magnitude);
    }
}

#[test]
fn drift_adds_in_quadrature() {
    let cal = calfile::load(CAL).expect("loads");
    let o = UnitOptions::default();
    let bench = ErrorModel::from_calibration(&cal, None, &o).expect("bench");
    let m = ErrorModel::from_calibration(&cal, Some(&moved(-100.0)), &o).expect("model");
    assert!(!m.bench_only && m.notes.is_empty(), "{:?}", m.notes);
    let k = m.terms.iter().position(|t| t.code == "MBZ").expect("MBZ");
    let s = m.measured[k].clone().expect("measured");
    // the corrected z axis sees A·Δb: A[2][2] Δb_z (A upper-triangular up to the small angles)
    let a = cal.magnetometer.as_ref().expect("mag").cal.a_matrix();
    let want = (a * nalgebra::Vector3::new(0.0, 0.0, 100.0))[2].abs();
    assert!((s.drift - want).abs() < 1e-9 * want, "{} against {want}", s.drift);
    assert!((m.terms[k].magnitude - s.se.hypot(s.drift)).abs() < 1e-12 * m.terms[k].magnitude);
    assert_eq!(s.se, bench.terms[k].magnitude);
    assert_eq!(s.rev5, 70.0);
    // a term whose parameters did not move keeps its standard error
    let j = m.terms.iter().position(|t| t.code == "ABZ").expect("ABZ");
    assert_eq!(m.terms[j].magnitude, bench.terms[j].magnitude);
}

#[test]
fn model_json_round_trips_and_other_schemas_are_refused() {
    let cal = calfile::load(CAL).expect("loads");
    let m = ErrorModel::from_calibration(&cal, None, &UnitOptions::default()).expect("model");
    let json = drillcal::field::well::iscwsa_json::write(&m);
    // ISCWSA's model layout: terms {term, magnitude} over the rev5 library; drillcal's keys in metadata.tags
    assert_eq!(json["terms"].as_array().map(Vec::len), Some(35));
    assert_eq!(json["terms"][19]["term"], "DEC-OH");
    assert_eq!(json["terms"][19]["magnitude"], 0.21);
    assert_eq!(json["terms"][34]["term"], "XCLA");
    assert_eq!(json["libraries"][0]["id"], "iscwsa:rev5");
    let tags: Vec<&str> = json["metadata"]["tags"].as_array().map_or(vec![], |t| t.iter().filter_map(Value::as_str).collect());
    assert_eq!(tags[0], drillcal::field::well::iscwsa_json::TAG_SCHEMA);
    assert!(tags.contains(&"drillcal:term=XCLA;code=XCLL"), "{tags:?}");
    assert!(tags.iter().any(|t| t.starts_with("drillcal:term=MBXY-TI1S;source=calibration;se=")), "{tags:?}");
    assert!(json.get("x_drillcal").is_none() && json["metadata"]["status"] == "candidate");
    let back = library::model(&json.to_string()).expect("reads back");
    assert_eq!(back.terms.len(), m.terms.len());
    for ((b, t), (bs, ts)) in back.terms.iter().zip(&m.terms).zip(back.measured.iter().zip(&m.measured)) {
        // exactly: a sensor term's se and drift are in its tag as Rust writes an f64
        let near = |a: f64, b: f64| a == b;
        assert!(near(b.magnitude, t.magnitude), "{}", t.code);
        assert_eq!((&b.code, b.weighting, b.unit, b.propagation), (&t.code, t.weighting, t.unit, t.propagation));
        let same = match (bs, ts) {
            (Some(x), Some(y)) => near(x.se, y.se) && near(x.drift, y.drift) && x.rev5 == y.rev5 && x.msa == y.msa,
            (x, y) => x == y,
        };
        assert!(same, "{}: {bs:?} {ts:?}", t.code);
    }
    assert!(back.bench_only && back.notes == m.notes);
    // and so the same covariance, bit for bit
    let s =
        survey::parse(&format!("{HEAD}md,inc,azi\n0,0,0\n300,10,40\n600,30,60\n900,60,80\n"), &HeaderOptions::default()).expect("survey");
    let cov =
        |m: &ErrorModel| uncertainty(&s, &m.terms, "m", 2.0).expect("uncertainty").stations.iter().map(|x| x.cov_nev).collect::<Vec<_>>();
    assert_eq!(cov(&back), cov(&m));
    // a magnitude edited away from its tag's se and drift is refused naming the term
    let mut edited = json.clone();
    edited["terms"][12]["magnitude"] = Value::from(1.0);
    let e = library::model(&edited.to_string()).expect_err("edited").to_string();
    assert!(e.contains("term MBZ: se") && e.contains("magnitude is 1"), "{e}");
    // drillcal's earlier layout (drillcal.errormodel/1) is still read
    let old_text = include_str!("data/errormodel-drillcal-1.json");
    let old = library::model(old_text).expect("old layout");
    assert_eq!(old.terms.len(), 35);
    // a magnitude in another unit than its weighting function takes is refused naming the term
    let deg = old_text.replacen("\"units\": \"nT\"", "\"units\": \"deg\"", 1);
    let e = library::model(&deg).expect_err("unit").to_string();
    assert!(e.contains("MBXY-TI1S") && e.contains("takes nT"), "{e}");
    let e = ErrorModel::from_json(CAL).expect_err("a calibration file");
    assert!(e.to_string().contains("is not an error model"), "{e}");
    let mut bad = json.clone();
    bad["terms"][12]["term"] = Value::from("MBQ");
    let e = library::model(&bad.to_string()).expect_err("term");
    assert!(e.to_string().contains("MBQ") && e.to_string().contains("not a term"), "{e}");
    let retag = |from: &str, to: &str| {
        let text = json.to_string();
        assert!(text.contains(from), "{from}");
        library::model(&text.replacen(from, to, 1)).expect_err(to).to_string()
    };
    let e = retag("MBXY-TI1S;source=calibration", "MBXY-TI1S;source=guess");
    assert!(e.contains("metadata.tags[") && e.contains("term MBXY-TI1S: source") && e.contains("guess"), "{e}");
    let e = retag("MBXY-TI1S;source=calibration;se=", "MBXY-TI1S;source=calibration;se=70 nT;x=");
    assert!(e.contains("term MBXY-TI1S: se"), "{e}");
    // the earlier layout, drillcal's keys under a top-level x_drillcal (drillcal.errormodel/2),
    // is still read, and its terms and sources come back as written
    let v2 = include_str!("data/errormodel-drillcal-2.json");
    let old = library::model(v2).expect("x_drillcal layout");
    assert!(old.bench_only && old.measured.iter().filter(|s| s.is_some()).count() == 14);
    assert_eq!(
        old.terms.iter().find(|t| t.weighting == drillcal::field::well::terms::Weighting::XCLL).map(|t| t.code.as_str()),
        Some("XCLL")
    );
    let mut bad: Value = serde_json::from_str(v2).expect("json");
    bad["x_drillcal"]["terms"][12]["source"] = Value::from("guess");
    let e = library::model(&bad.to_string()).expect_err("source").to_string();
    assert!(e.contains("x_drillcal.terms[12].source"), "{e}");
    let mut bad: Value = serde_json::from_str(v2).expect("json");
    bad["x_drillcal"]["terms"][12]["se"] = Value::from("70 nT");
    let e = library::model(&bad.to_string()).expect_err("se").to_string();
    assert!(e.contains("x_drillcal.terms[12].se"), "{e}");
    let ipm = m.to_ipm().expect("ipm");
    assert!(ipm.starts_with("#ShortName:\tdrillcal MWD TEMP-1\n"), "{ipm}");
    assert!(ipm.contains("#Note:\tbench only: no drift allowance\n"));
    assert!(ipm.contains("\nDRFR\te\tr\tm\t0.35\t1\n") && ipm.contains("\nDEC-OH\ta\tg\td\t0.21\t1\n"), "{ipm}");
    // ABZ has an inclination and an azimuth row of one name
    assert_eq!(ipm.lines().filter(|l| l.starts_with("ABZ\t")).count(), 2);
}

const HEAD: &str = "latitude,60\ntotal field (nT),50000\ndip,72\ndeclination,-4\n";

#[test]
fn survey_refusals_say_what_and_where() {
    let o = HeaderOptions::default();
    let e = survey::parse(&format!("{HEAD}md,inc,azi\n0,0,0\n100,5,10\n90,6,10\n"), &o).expect_err("md");
    assert_eq!(e.to_string(), "line 8, column 1 (md): md must increase: 90 after 100");
    let e = survey::parse(&format!("{HEAD}md,inc,azi\n0,0,0\n100,185,10\n"), &o).expect_err("inc");
    assert_eq!(e.to_string(), "line 7, column 2 (inc): inclination 185° is outside 0–180°");
    let e = survey::parse("dip,72\nmd,inc,azi\n0,0,0\n100,5,10\n", &o).expect_err("header");
    assert!(e.to_string().starts_with("survey header: missing total field (nT), declination: add header lines"), "{e}");
    assert!(e.to_string().contains("the place and date"), "{e}");
    let e = survey::parse("total field,50,\ndip,72\ndeclination,1\nmd,inc,azi\n0,0,0\n100,5,10\n", &o).expect_err("µT");
    assert!(e.to_string().contains("give it in nT"), "{e}");
    // the World Magnetic Model fills what the file does not give
    let place = HeaderOptions {
        place: Some(Place { lat_deg: 60.0, lon_deg: 5.0, height_m: 0.0, date: "2026-01-01".into() }),
        ..Default::default()
    };
    let s = survey::parse("md;inc;azi\n0;0;0\n100;5;10\n", &place).expect("wmm");
    assert!((s.header.total_field_nt - 51_000.0).abs() < 2000.0 && (s.header.dip_deg - 73.0).abs() < 3.0, "{:?}", s.header);
}

#[test]
fn a_straight_vertical_hole_has_the_depth_terms_alone_along_hole() {
    // vertical: along hole is V; DRFR (random, 0.35 m) and DSFS (systematic, 0.00056·D)
    // and DSTG (global, 2.5e-7·D·V) add along V; nothing else moves V
    let s = survey::parse(&format!("{HEAD}md,inc,azi\n0,0,0\n500,0,0\n1000,0,0\n"), &HeaderOptions::default()).expect("survey");
    let u = uncertainty(&s, &ErrorModel::rev5().terms, "rev5", 2.0).expect("u");
    let vv = u.stations[2].cov_nev[2][2];
    let want = 0.35f64.powi(2) + (0.00056 * 1000.0f64).powi(2) + (2.5e-7 * 1000.0 * 1000.0f64).powi(2);
    assert!((vv - want).abs() < 1e-12, "{vv} against {want}");
    assert!((u.stations[2].sigma_hla[2] - want.sqrt()).abs() < 1e-12);
    let e = u.stations[2].ellipse;
    assert!(e.semi_major >= e.semi_minor && e.semi_minor > 0.0, "{e:?}");
}

#[cfg(not(target_arch = "wasm32"))]
mod cli {
    use std::process::Command;

    fn drillcal(args: &[&str]) -> (i32, String, String) {
        let out = Command::new(env!("CARGO_BIN_EXE_drillcal")).args(args).output().expect("runs");
        (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
    }

    fn file(name: &str, text: &str) -> String {
        let p = std::env::temp_dir().join(format!("drillcal-well-{}-{name}", std::process::id()));
        std::fs::write(&p, text).expect("write");
        p.to_string_lossy().into_owned()
    }

    #[test]
    fn uncertainty_json_keys_and_bad_input_exit_2() {
        let s = file("s.csv", &format!("{}md,inc,azi\n0,0,0\n300,10,40\n600,20,45\n", super::HEAD));
        let (code, out, err) = drillcal(&["uncertainty", &s, "--format", "json", "--sigma", "2"]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).expect("json");
        let st = &v["stations"][2];
        for k in ["md", "north", "east", "tvd", "cov_nev", "sigma_hla", "ellipse"] {
            assert!(!st[k].is_null(), "{k}");
        }
        for k in ["semi_major", "semi_minor", "azimuth_deg"] {
            assert!(st["ellipse"][k].is_number(), "{k}");
        }
        assert_eq!(st["cov_nev"].as_array().map(Vec::len), Some(3));
        let (code, out, _) = drillcal(&["uncertainty", &s, "--format", "csv"]);
        assert_eq!((code, out.lines().count()), (0, 4));
        let bad = file("b.csv", "md,inc,azi\n0,0,0\n100,5,10\n");
        let (code, _, err) = drillcal(&["uncertainty", &bad]);
        assert_eq!(code, 2);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("missing total field (nT), dip, declination"), "{err}");
        let cal = file("cal.json", super::CAL);
        let (code, _, err) = drillcal(&["uncertainty", &s, "--model", &cal]);
        assert_eq!(code, 2);
        assert!(err.contains("is not an error model"), "{err}");
    }

    #[test]
    fn uncertainty_takes_owsg_models_by_name_and_iscwsa_json() {
        let s = file("s3.csv", &format!("{}md,inc,azi\n0,0,0\n300,10,40\n600,20,45\n", super::HEAD));
        let (code, out, err) = drillcal(&["uncertainty", &s, "--model", "MWD+IFR1+AX", "--format", "csv"]);
        assert_eq!(code, 0, "{err}");
        let named = out;
        let text = drillcal::field::well::library::OWSG[5].1;
        let m = file("a006.json", text);
        let (code, out, err) = drillcal(&["uncertainty", &s, "--model", &m, "--format", "csv"]);
        assert_eq!((code, &out), (0, &named), "{err}");
        let (_, table, err) = drillcal(&["uncertainty", &s, "--model", "MWD+IFR1+AX"]);
        assert!(table.starts_with("model: MWD+IFR1+AX;") && err.is_empty(), "{table}{err}");
        let ew = file("ew.csv", &format!("{}md,inc,azi\n0,0,0\n300,10,90\n600,85,88\n900,89,92\n", super::HEAD));
        let (code, _, err) = drillcal(&["uncertainty", &ew, "--model", "MWD+IFR1+AX"]);
        assert_eq!(code, 0, "{err}");
        assert!(err.starts_with("drillcal: warning: 2 stations (md 600 to 900) are within 15° of horizontal magnetic east/west"), "{err}");
        assert!(drillcal(&["uncertainty", &ew, "--model", "MWD+IFR1"]).2.is_empty());
        let bad = file("bad-term.json", &text.replacen("\"term\": \"MDI-CI\"", "\"term\": \"MDI-XX\"", 1));
        let (code, _, err) = drillcal(&["uncertainty", &s, "--model", &bad]);
        assert_eq!((code, err.lines().count()), (2, 1), "{err}");
        assert!(err.contains("MDI-XX") && err.contains("not a term of the iscwsa:rev5 library"), "{err}");
        let (code, _, err) = drillcal(&["uncertainty", &s, "--model", "MWD+NOPE"]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("\"MWD+NOPE\" is neither rev5, an OWSG model (MWD+SRGM, "), "{err}");
    }

    #[test]
    fn errormodel_formats() {
        let cal = file("cal2.json", super::CAL);
        let (code, out, err) = drillcal(&["errormodel", &cal]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("note: bench only: no drift allowance"), "{out}");
        let (code, out, _) = drillcal(&["errormodel", &cal, "--previous", &cal, "--format", "json"]);
        assert_eq!(code, 0);
        let v: serde_json::Value = serde_json::from_str(&out).expect("json");
        assert_eq!(v["metadata"]["tags"][0], drillcal::field::well::iscwsa_json::TAG_SCHEMA);
        assert_eq!(v["metadata"]["tags"][1], "drillcal:bench_only=false");
        // ISCWSA's origin: the calibration file it was made from and its SHA-256
        assert!(v["origin"]["file"].as_str().is_some_and(|f| f.ends_with("cal2.json") && !f.contains('/')), "{}", v["origin"]);
        assert_eq!(v["origin"]["sha256"], drillcal::field::well::canonical::sha256_hex(super::CAL.as_bytes()));
        let m = file("m.json", &out);
        let s = file("s2.csv", &format!("{}md,inc,azi\n0,0,0\n300,10,40\n", super::HEAD));
        assert_eq!(drillcal(&["uncertainty", &s, "--model", &m]).0, 0);
        let (code, out, _) = drillcal(&["errormodel", &cal, "--format", "ipm"]);
        assert!(code == 0 && out.starts_with("#ShortName:"), "{out}");
    }
}

/// The certificate's error-model section: this module's 14 sensor terms beside Rev5's, and
/// the 2σ horizontal ellipse at the last station of ISCWSA example well #1 by both.
#[test]
fn the_certificate_shows_the_module_model_on_well_1() {
    use drillcal::field::well::reference::{on_well1, WELL1_NAME};
    // the generic model against itself: the same ellipse
    let rev5 = on_well1(&ErrorModel::rev5()).expect("rev5 on well 1");
    assert_eq!(rev5.md, 8000.0);
    assert!(rev5.semi_major_rev5 > 1.0 && rev5.ratio == 1.0, "{rev5:?}");
    assert!(rev5.terms.is_empty(), "Rev5 measures no term");
    let cal = calfile::load(CAL).expect("loads");
    let cert = certificate(&cal, None, &UnitOptions::default()).expect("certificate");
    let m = cert.module_error_model.expect("a module model (the fixture's units are known)");
    assert_eq!(m.well, WELL1_NAME);
    assert_eq!(m.terms.len(), SENSOR_CODES.len(), "{:?}", m.terms.iter().map(|t| &t.code).collect::<Vec<_>>());
    for t in &m.terms {
        assert!((t.module - t.se.hypot(t.drift)).abs() <= 1e-15 * t.module && t.drift == 0.0, "{t:?}");
    }
    assert!(m.bench_only);
    // every sensor term below Rev5 (the bench-only test above): a smaller ellipse, and the
    // generic one is the same as on its own
    assert!(m.ratio > 0.0 && m.ratio < 1.0, "ratio {}", m.ratio);
    assert_eq!(m.semi_major_rev5, rev5.semi_major_rev5);
}
