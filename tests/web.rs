//! The wasm bindings in headless Chromium: results cross as plain JS objects and every
//! bad input is a JS `Error` with the core's message — never a trap.
#![cfg(target_arch = "wasm32")]

use drillcal::wasm;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn message(e: wasm_bindgen::JsError) -> String {
    let v: JsValue = e.into();
    v.dyn_into::<js_sys::Error>().map(|e| String::from(e.message())).unwrap_or_else(|_| "not an Error".into())
}

fn get(v: &JsValue, k: &str) -> JsValue {
    js_sys::Reflect::get(v, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED)
}

#[wasm_bindgen_test]
fn profile_crosses_as_an_object() {
    let p = wasm::profile_js("73", 30.0, 10.0, 361).expect("profile");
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
    assert!(message(wasm::profile_js("95", 30.0, 10.0, 10).expect_err("dip")).starts_with("dip: must be between"));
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
