//! The live session's binding in headless Chromium: the demo device's stream pushed in
//! chunks gives the common profile's stations, the snapshot and the export cross as plain
//! JS values, a retake asks for the station again, bad options are JS errors; the Demo
//! device's operator follows an adaptive session to its stop.
#![cfg(target_arch = "wasm32")]

use drillcal::wasm::acquire::{simulate_stream, AcquireSession, DemoDevice};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn get(v: &JsValue, k: &str) -> JsValue {
    js_sys::Reflect::get(v, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED)
}

fn options(profile: &str) -> JsValue {
    js_sys::JSON::parse(&format!(r#"{{"profile": "{profile}", "dip_deg": 73, "seed": 2, "wrong_every": 5}}"#)).unwrap()
}

#[wasm_bindgen_test]
fn the_demo_stream_makes_a_session() {
    let text = simulate_stream(options("common")).expect("stream");
    let mut s = AcquireSession::new(options("common")).expect("session");
    let mut kinds = vec![];
    let mut rest = text.as_str();
    while !rest.is_empty() {
        let cut = rest.char_indices().nth(333).map_or(rest.len(), |(i, _)| i);
        let events = js_sys::Array::from(&s.push(&rest[..cut], None).expect("push"));
        kinds.extend(events.iter().map(|e| get(&e, "kind").as_string().unwrap_or_default()));
        rest = &rest[cut..];
    }
    let snap = s.snapshot().expect("snapshot");
    assert_eq!(js_sys::Array::from(&get(&snap, "stations")).length(), 12);
    assert_eq!(get(&snap, "done").as_bool(), Some(true));
    assert!(kinds.iter().any(|k| k == "wrong_orientation"));
    assert!(kinds.iter().any(|k| k == "calibrated"));
    assert_eq!(s.export_csv().lines().count(), 13);
    assert!(text.starts_with(&s.raw_log()));
    let again = s.retake(3).expect("retake");
    assert_eq!(get(&get(&again, "next"), "ai").as_f64(), Some(225.0));
    assert!(s.retake(40).is_err());
}

#[wasm_bindgen_test]
fn bad_options_are_errors() {
    assert!(AcquireSession::new(js_sys::JSON::parse(r#"{"profile": "nine", "dip_deg": 73}"#).unwrap()).is_err());
    assert!(AcquireSession::new(js_sys::JSON::parse(r#"{"profile": "dual"}"#).unwrap()).is_err());
    assert!(simulate_stream(js_sys::JSON::parse(r#"{"profile": "adaptive", "dip_deg": 73}"#).unwrap()).is_err());
}

#[wasm_bindgen_test]
fn the_demo_device_follows_an_adaptive_session() {
    let o = || js_sys::JSON::parse(r#"{"profile": "adaptive", "dip_deg": 73, "seed": 5}"#).unwrap();
    let mut d = DemoDevice::new(o()).expect("device");
    assert!(d.follows());
    let mut s = AcquireSession::new(o()).expect("session");
    s.push(&d.start(), None).expect("push");
    for _ in 0..30 {
        let snap = s.snapshot().expect("snapshot");
        let next = get(&snap, "next");
        if next.is_null() {
            break;
        }
        let n = js_sys::Array::from(&get(&snap, "stations")).length() as usize;
        let at = |k: &str| get(&next, k).as_f64().unwrap_or(f64::NAN);
        let text = d.go(n, at("ai"), at("am"), at("ao"));
        assert_eq!(d.go(n, at("ai"), at("am"), at("ao")), "", "asked once");
        s.push(&text, None).expect("push");
    }
    let snap = s.snapshot().expect("snapshot");
    assert_eq!(get(&snap, "done").as_bool(), Some(true));
    let n = js_sys::Array::from(&get(&snap, "stations")).length();
    assert!((9..24).contains(&n), "{n} stations");
    assert_eq!(js_sys::Array::from(&d.asked().expect("asked")).length(), n);
}
