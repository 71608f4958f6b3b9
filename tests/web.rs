//! The wasm bindings in headless Chromium: results cross as plain JS objects and every
//! bad input is a JS `Error` with the core's message — never a trap.
#![cfg(target_arch = "wasm32")]

use drillcal::wasm;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn message(e: wasm::Failure) -> String {
    let v: JsValue = e.into();
    v.dyn_into::<js_sys::Error>().map(|e| String::from(e.message())).unwrap_or_else(|_| "not an Error".into())
}

/// The `detail` of the JS `Error` a failure becomes.
fn detail(e: wasm::Failure) -> JsValue {
    get(&e.into(), "detail")
}

fn get(v: &JsValue, k: &str) -> JsValue {
    js_sys::Reflect::get(v, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED)
}

#[wasm_bindgen_test]
fn profile_crosses_as_an_object() {
    let p = wasm::profile_js("73".into(), JsValue::UNDEFINED, 361).expect("profile");
    let max = get(&p, "dilution_pct_max");
    assert_eq!(format!("{:.1}", get(&max, "misalignment").as_f64().unwrap_or(0.0)), "4.4");
    let params = js_sys::Array::from(&get(&p, "parameters"));
    assert_eq!(params.length(), 12);
    assert_eq!(get(&params.get(0), "alpha_m_common_deg").as_f64(), Some(98.5));
    let curves = js_sys::Array::from(&get(&p, "curves"));
    assert_eq!(js_sys::Array::from(&get(&curves.get(0), "g_norm")).length(), 361);
}

#[wasm_bindgen_test]
fn bad_inputs_are_js_errors() {
    let bad_csv = [
        ("", "line 1: the file is empty"),
        ("gx,gy,gz\n", "line 1: header only"),
        ("gx,gy\n1,2\n", "line 1: required column gz is missing"),
        ("gx,gy,gz,gx\n1,2,3,4\n", "duplicate column"),
        ("gx,gy,gz\n1,x,3\n", "line 2, column 2 (gy): \"x\" is not a number"),
        ("gx,gy,gz\n1,,3\n", "line 2, column 2 (gy): empty cell"),
        ("gx,gy,gz\n1,NaN,3\n", "line 2, column 2 (gy): \"NaN\" is not a finite number"),
        ("gx,gy,gz\n1,2,inf\n", "line 2, column 3 (gz): \"inf\" is not a finite number"),
        ("gx,gy,gz\n1,2,3\n1,2\n", "line 3: ragged row"),
        ("gx,gy,gz\n1,2,3\n1,2,4\n", "fewer rows than parameters"),
    ];
    for (text, want) in bad_csv {
        let e = message(wasm::calibrate_csv(text, JsValue::UNDEFINED).expect_err(text));
        assert!(e.contains(want), "{text:?}: {e}");
    }
    let one = "gx,gy,gz\n".to_string() + &"0.01,0.02,1.0\n".repeat(12);
    assert!(message(wasm::calibrate_csv(&one, JsValue::UNDEFINED).expect_err("one")).contains("all 12 rows are at one orientation"));
    assert!(message(wasm::parse_dip("abc").expect_err("dip")).starts_with("dip: cannot read"));
    assert!(message(wasm::profile_js("95".into(), JsValue::UNDEFINED, 10).expect_err("dip")).starts_with("dip: must be between"));
    // a dip as degrees is checked as a typed one is; the timing is the core's own type
    assert!(message(wasm::profile_js(95.0.into(), JsValue::UNDEFINED, 10).expect_err("dip")).starts_with("dip: must be between"));
    let slow = js_sys::JSON::parse("{\"move_rate_deg_s\": 0}").unwrap_or(JsValue::NULL);
    assert!(message(wasm::profile_js(73.0.into(), slow, 10).expect_err("rate")).starts_with("move rate: must be"));
    assert!(
        message(wasm::check_size(200.0 * 1048576.0).expect_err("size")).starts_with("the CSV file is too large: 200.0 MiB (limit 128 MiB)")
    );
    assert!(message(wasm::field_at(0.0, 0.0, 0.0, "2035-01-01").expect_err("date")).contains("outside the World Magnetic Model's validity"));
    let opts = js_sys::JSON::parse("{\"g_axes\": \"+X+X+Z\"}").unwrap_or(JsValue::NULL);
    let sim = wasm::simulate(JsValue::UNDEFINED).expect("simulate");
    let csv = get(&sim, "csv").as_string().unwrap_or_default();
    assert!(message(wasm::calibrate_csv(&csv, opts).expect_err("axes")).starts_with("g-axes:"));
    let opts = js_sys::JSON::parse("{\"g\": \"one\"}").unwrap_or(JsValue::NULL);
    assert!(message(wasm::calibrate_csv(&csv, opts).expect_err("type")).starts_with("options:"));
}

/// The thrown error carries the error as data: the page reads `detail`, not the message.
#[wasm_bindgen_test]
fn errors_carry_their_data() {
    let d = detail(wasm::parse_dip("abc").expect_err("dip"));
    assert_eq!((get(&d, "kind").as_string(), get(&d, "parameter").as_string()), (Some("input".into()), Some("dip".into())));
    assert!(get(&d, "message").as_string().is_some_and(|m| m.starts_with("dip: cannot read")));
    let sim = wasm::simulate(JsValue::UNDEFINED).expect("simulate");
    let csv = get(&sim, "csv").as_string().unwrap_or_default();
    for (options, parameter) in [("{\"dip\": \"95\"}", "dip"), ("{\"h_axes\": \"+X+Y\"}", "h_axes"), ("{\"g\": \"one\"}", "options")] {
        let opts = js_sys::JSON::parse(options).unwrap_or(JsValue::NULL);
        let d = detail(wasm::calibrate_csv(&csv, opts).expect_err(options));
        assert_eq!(
            (get(&d, "kind").as_string(), get(&d, "parameter").as_string()),
            (Some("input".into()), Some(parameter.into())),
            "{options}"
        );
    }
    let d = detail(wasm::calibrate_csv("gx,gy,gz\n1,x,3\n", JsValue::UNDEFINED).expect_err("csv"));
    assert_eq!(
        (get(&d, "kind").as_string(), get(&d, "line").as_f64(), get(&d, "column_name").as_string()),
        (Some("csv".into()), Some(2.0), Some("gy".into()))
    );
    let d = detail(wasm::check_size(200.0 * 1048576.0).expect_err("size"));
    assert_eq!(
        (get(&d, "kind").as_string(), get(&d, "unit").as_string(), get(&d, "limit").as_f64()),
        (Some("too_large".into()), Some("MiB".into()), Some(128.0))
    );
}

#[wasm_bindgen_test]
fn simulate_and_calibrate_in_the_browser() {
    let opts = js_sys::JSON::parse("{\"dip\": \"73\", \"profile\": \"common\", \"seed\": 1}").unwrap_or(JsValue::NULL);
    let sim = wasm::simulate(opts).expect("simulate");
    let csv = get(&sim, "csv").as_string().unwrap_or_default();
    let copts = js_sys::JSON::parse("{\"dip\": \"73\", \"corrected_csv\": true}").unwrap_or(JsValue::NULL);
    let r = wasm::calibrate_csv(&csv, copts).expect("calibrate");
    let steps: Vec<String> = js_sys::Array::from(&get(&r, "steps_run")).iter().filter_map(|s| s.as_string()).collect();
    assert_eq!(steps, ["sf", "za", "xa"]);
    let dip = get(&get(&r, "quality"), "dip_mean_deg").as_f64().unwrap_or(0.0);
    assert!((dip - 73.0).abs() < 0.5, "{dip}");
    assert!(get(&r, "corrected_csv").as_string().unwrap_or_default().starts_with("line,ai,am,ao,gx"));
}

/// A file pushed in chunks of any size calibrates as its whole text does; a stream
/// cannot be calibrated twice; a bad chunk is a JS Error.
#[wasm_bindgen_test]
fn a_file_streamed_in_chunks() {
    let sim =
        wasm::simulate(js_sys::JSON::parse("{\"dip\": \"73\", \"profile\": \"dual\", \"temps\": [25, 95, 165]}").unwrap_or(JsValue::NULL))
            .expect("simulate");
    let csv = get(&sim, "csv").as_string().unwrap_or_default();
    let opts = || js_sys::JSON::parse("{\"dip\": \"73\"}").unwrap_or(JsValue::NULL);
    let whole = wasm::calibrate_csv(&csv, opts()).expect("whole");
    let mut s = wasm::CsvStream::new(Some(csv.len() as f64));
    for chunk in csv.as_bytes().chunks(37) {
        s.push(chunk).expect("push");
    }
    assert_eq!(s.bytes(), csv.len() as f64);
    let streamed = s.calibrate(opts()).expect("streamed");
    let m = |r: &JsValue| get(&get(&get(&get(r, "accelerometer"), "temperature"), "coefficients"), "m_xx");
    assert_eq!(js_sys::JSON::stringify(&m(&whole)).ok(), js_sys::JSON::stringify(&m(&streamed)).ok());
    assert!(message(s.calibrate(opts()).expect_err("twice")).contains("already calibrated"));
    // a bad row is refused as soon as its chunk arrives
    let mut bad = wasm::CsvStream::new(None);
    assert!(message(bad.push(b"gx,gy,gz\n1,x,3\n").expect_err("bad")).contains("line 2, column 2 (gy)"));
}

/// The Check view's example through the exports: apply fails the three shots near a
/// magnetized tool, compare flags the drifted bias, the certificate has both triads.
#[wasm_bindgen_test]
fn apply_compare_certificate() {
    let ex = wasm::check::check_example(1.0).expect("example");
    let (cal, prev) = (get(&ex, "calibration"), get(&ex, "previous"));
    let csv = get(&ex, "survey_csv").as_string().unwrap_or_default();
    let r = wasm::check::apply_csv(cal.clone(), &csv, JsValue::UNDEFINED).expect("apply");
    let failed: Vec<f64> = js_sys::Array::from(&get(&get(&r, "qc"), "failed_lines")).iter().filter_map(|v| v.as_f64()).collect();
    assert_eq!(failed, [10.0, 22.0, 36.0]);
    let c = wasm::check::compare_calibrations(prev, cal.clone()).expect("compare");
    let flagged: Vec<String> = js_sys::Array::from(&get(&c, "parameters"))
        .iter()
        .filter(|p| get(p, "flagged").as_bool() == Some(true))
        .map(|p| format!("{}/{}", get(&p, "sensor").as_string().unwrap_or_default(), get(&p, "name").as_string().unwrap_or_default()))
        .collect();
    assert_eq!(flagged, ["magnetometer/b_x"]);
    let cert = wasm::check::certificate_js(cal.clone(), Some(csv), JsValue::UNDEFINED, JsValue::UNDEFINED).expect("certificate");
    assert_eq!(js_sys::Array::from(&get(&cert, "triads")).length(), 2);
    assert!(wasm::check::coefficients_csv(cal).expect("csv").lines().count() > 18);
    assert!(
        message(wasm::check::apply_csv(JsValue::from_str("{}"), "gx,gy,gz\n", JsValue::UNDEFINED).expect_err("schema")).contains("schema")
    );
}

/// Oven time in the profile: N set-points, each after the oven settles.
#[wasm_bindgen_test]
fn oven_time_in_the_profile() {
    let oven = js_sys::JSON::parse("{\"dwell_s\": 30, \"setpoints\": 5, \"settle_min\": 45}").unwrap_or(JsValue::NULL);
    let p = wasm::profile_js(73.0.into(), oven, 10).expect("profile");
    let t = get(&p, "times");
    let (dual, oven) = (get(&t, "dual_s").as_f64().unwrap_or(0.0), get(&t, "oven"));
    assert_eq!(get(&oven, "dual_s").as_f64(), Some(5.0 * (dual + 45.0 * 60.0)));
}
