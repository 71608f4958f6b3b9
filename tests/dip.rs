//! Dip input: decimal, degrees-minutes(-seconds), southern hemisphere; WMM lookups.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::dip::{field_at, parse_dip};

#[test]
fn angle_forms() {
    let m = 61.0 + 50.0 / 60.0;
    for (t, want) in [
        ("73", 73.0),
        ("-35.5", -35.5),
        ("61°50'", m),
        ("61d50m", m),
        ("61° 50′", m),
        ("61 50", m),
        ("-61°50'", -m),
        ("61°50'S", -m),
        ("61°50'30\"", m + 30.0 / 3600.0),
        ("+45", 45.0),
        ("90", 90.0),
        ("73,5", 73.5),
        ("-35,25", -35.25),
        ("61°50,5'", m + 0.5 / 60.0),
    ] {
        let d = parse_dip(t).unwrap_or(f64::NAN);
        assert!((d - want).abs() < 1e-12, "{t}: {d}");
    }
}

#[test]
fn angle_errors_say_why() {
    for (t, why) in [
        ("", "it is empty"),
        ("abc", "unexpected character 'a'"),
        ("61°70'", "minutes and seconds must be in [0, 60)"),
        ("61'50°", "units must come in the order degrees, minutes, seconds"),
        ("61.5°30'", "only the last field may have a decimal point"),
        ("7,3,5", "is not a number"),
        ("95", "must be between -90° and 90°, got 95"),
    ] {
        let e = parse_dip(t).expect_err(t).to_string();
        assert!(e.starts_with("dip: ") && e.contains(why), "{t}: {e}");
    }
}

/// WMM2025 at East Grand Forks (the paper's 73°) and Bucharest (61°50′), 2026.
#[test]
fn world_magnetic_model() {
    let egf = field_at(47.93, -97.02, 250.0, "2026-06-01").expect("in range");
    assert!((egf.dip_deg - 73.0).abs() < 1.0, "East Grand Forks dip {}", egf.dip_deg);
    assert_eq!((egf.model.as_str(), egf.valid_to.as_str()), ("WMM2025", "2029-12-31"));
    let buc = field_at(44.43, 26.10, 80.0, "2026-06-01").expect("in range");
    assert!((buc.dip_deg - 61.83).abs() < 1.0, "Bucharest dip {}", buc.dip_deg);
    let south = field_at(-33.87, 151.21, 0.0, "2026-06-01").expect("Sydney");
    assert!(south.dip_deg < -60.0, "Sydney dip {}", south.dip_deg);
    let e = field_at(44.43, 26.10, 80.0, "2019-12-31").expect_err("too early").to_string();
    assert_eq!(e, "date: 2019-12-31 is outside the World Magnetic Model's validity (2020-01-01 to 2029-12-31)");
    assert!(field_at(91.0, 0.0, 0.0, "2026-01-01").expect_err("lat").to_string().starts_with("latitude:"));
    assert!(field_at(0.0, 0.0, 0.0, "2026-13-01").expect_err("date").to_string().starts_with("date: cannot read"));
}

/// Options that come as data (the page's) take the dip as a number or as text, parsed
/// once where they are read.
#[test]
fn options_take_the_dip_as_number_or_text() {
    use drillcal::calibrate::Options;
    let dip = |json: &str| {
        let v: serde_json::Value = serde_json::from_str(json).map_err(|e| e.to_string())?;
        Options::from_data(&v).map(|o| o.dip_deg).map_err(|e| e.to_string())
    };
    assert_eq!(dip(r#"{"dip": "61°50'"}"#), Ok(Some(61.0 + 50.0 / 60.0)));
    assert_eq!(dip(r#"{"dip": -35.5}"#), Ok(Some(-35.5)));
    assert_eq!(dip(r#"{"dip_deg": 73}"#), Ok(Some(73.0)));
    assert_eq!(dip(r#"{"dip": "  "}"#), Ok(None));
    assert_eq!(dip(r#"{}"#), Ok(None));
    assert!(dip(r#"{"dip": "95"}"#).is_err_and(|e| e.contains("dip")), "a dip beyond 90° is refused");
    assert!(dip(r#"{"dip": 95}"#).is_err(), "as a number too");
}
