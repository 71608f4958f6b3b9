//! Hand-held mode through the binding in headless Chromium: the Demo device's hand-held
//! stream pushed in chunks gives a session that stops by itself with enough, its
//! snapshot's hand-held part (cells, rolls, guidance) as plain JS values, a repeated shot
//! named, and the export without table angles.
#![cfg(target_arch = "wasm32")]

use drillcal::wasm::acquire::{simulate_stream, AcquireSession};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn get(v: &JsValue, k: &str) -> JsValue {
    js_sys::Reflect::get(v, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED)
}

#[wasm_bindgen_test]
fn the_hand_held_demo_stream_makes_a_session_that_says_enough() {
    let options = js_sys::JSON::parse(r#"{"profile": "handheld", "dip_deg": 73, "seed": 4}"#).unwrap();
    let text = simulate_stream(options.clone()).expect("stream");
    let mut s = AcquireSession::new(options).expect("session");
    let mut kinds = vec![];
    let mut rest = text.as_str();
    let mut guided = false;
    while !rest.is_empty() {
        let cut = rest.char_indices().nth(997).map_or(rest.len(), |(i, _)| i);
        let events = js_sys::Array::from(&s.push(&rest[..cut], None).expect("push"));
        kinds.extend(events.iter().map(|e| get(&e, "kind").as_string().unwrap_or_default()));
        rest = &rest[cut..];
        let h = get(&s.snapshot().expect("snapshot"), "handheld");
        guided |= get(&h, "guidance").as_string().is_some_and(|g| g.starts_with("point the nose"));
    }
    let snap = s.snapshot().expect("snapshot");
    assert_eq!(get(&snap, "done").as_bool(), Some(true));
    assert!(get(&snap, "next").is_null() || get(&snap, "next").is_undefined());
    let h = get(&snap, "handheld");
    assert_eq!(get(&h, "enough").as_bool(), Some(true));
    assert_eq!(js_sys::Array::from(&get(&h, "g_cells")).length(), 24);
    assert_eq!(js_sys::Array::from(&get(&h, "rolls")).length(), 8);
    assert!(guided, "the guidance named an attitude on the way");
    assert!(kinds.iter().any(|k| k == "duplicate"));
    assert!(kinds.iter().any(|k| k == "calibrated"));
    assert!(s.export_csv().starts_with("gx,gy,gz,hx,hy,hz,count"));
    let n = js_sys::Array::from(&get(&snap, "stations")).length() as usize;
    assert_eq!(s.export_csv().lines().count(), n + 1);
}
