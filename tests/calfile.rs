//! The calibration file is one type both ways: what `calibrate` writes is what
//! `field::calfile` reads back (every figure, typed warnings, the dip source), and a file
//! written by an earlier drillcal — fewer keys, the old dip-source text — still loads.
//! Natively and in wasm (fixtures by `include_str!`).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::warning::Warning;
use drillcal::calibrate::report::DipSource;
use drillcal::calibrate::{calibrate_csv, Options};
use drillcal::field::calfile;
use serde_json::Value;

const DUAL: &str = include_str!("data/sim-73-dual.csv");
const OLD: &str = include_str!("data/cal-temperature.json");

fn report_json(csv: &str, o: &Options) -> String {
    serde_json::to_string(&calibrate_csv(csv, o).expect("calibrates")).expect("serializes")
}

#[test]
fn what_is_written_is_read_back_unchanged() {
    let text = report_json(DUAL, &Options { dip_deg: Some(73.0), ..Default::default() });
    let written: Value = serde_json::from_str(&text).expect("json");
    let cal = calfile::load(&text).expect("loads");
    for t in cal.triads() {
        let back = serde_json::to_value(&t.file).expect("serializes");
        assert_eq!(back, written[t.sensor.name()], "{} differs after a round trip", t.sensor);
    }
    assert_eq!(cal.dip_source, DipSource::Given);
    assert_eq!(serde_json::to_value(&cal.steps_run).expect("steps"), written["steps_run"]);
    assert_eq!(serde_json::to_value(&cal.quality).expect("quality"), written["quality"]);
}

#[test]
fn warnings_come_back_typed() {
    // gx negated: a mirrored accelerometer, which the calibration names with its mapping
    let mut lines = DUAL.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().expect("header");
    let gx = header.split(',').position(|c| c.trim() == "gx").expect("gx column");
    let mut csv = format!("{header}\n");
    for l in lines {
        let mut cells: Vec<String> = l.split(',').map(str::to_string).collect();
        if let Ok(x) = cells[gx].trim().parse::<f64>() {
            cells[gx] = format!("{}", -x);
        }
        csv += &cells.join(",");
        csv.push('\n');
    }
    let r = calibrate_csv(&csv, &Options { dip_deg: Some(73.0), ..Default::default() }).expect("calibrates");
    assert!(!r.warnings.is_empty(), "a mirrored triad gives warnings");
    let cal = calfile::load(&serde_json::to_string(&r).expect("json")).expect("loads");
    assert_eq!(cal.warnings, r.warnings);
    assert!(cal.warnings.iter().all(|w| !matches!(w, Warning::Other { .. })));
}

#[test]
fn a_file_of_an_earlier_version_loads() {
    // written by hand in the layout of an earlier drillcal: no condition number, no
    // iterations or termination, dip source as the earlier text
    let cal = calfile::load(OLD).expect("loads");
    assert_eq!(cal.dip_source, DipSource::Given);
    let g = cal.accelerometer.as_ref().expect("accelerometer");
    assert!(g.file.condition_number.is_nan(), "a figure the file lacks reads as absent, not zero");
    assert!(g.temperature.is_some());
    let mut v: Value = serde_json::from_str(OLD).expect("json");
    v["dip_source"] = Value::from("mean of (24) over the rows");
    v["warnings"] = serde_json::json!([{"code": "from_a_newer_version", "message": "something new", "x": 1}]);
    let cal = calfile::load(&v.to_string()).expect("loads");
    assert_eq!(cal.dip_source, DipSource::RowMean);
    assert_eq!(cal.warnings.len(), 1);
    assert_eq!(cal.warnings[0].to_string(), "something new", "an unknown warning keeps its message");
}

#[test]
fn a_bad_figure_names_its_triad() {
    let mut v: Value = serde_json::from_str(OLD).expect("json");
    v["magnetometer"]["phi_deg"] = Value::from("zero");
    let e = calfile::load(&v.to_string()).expect_err("refused").to_string();
    assert!(e.contains("magnetometer") && e.contains("invalid type"), "{e}");
}

/// A mapping in a file is its text (`-X-Y-Z`): read into the typed warning, written back
/// as the same text; a text that is no mapping keeps the warning's message as `Other`.
#[test]
fn mappings_in_a_file_read_as_written() {
    let entry = serde_json::json!({"code": "mirrored", "sensor": "accelerometer", "mapping": "-X-Y-Z", "message": "m"});
    let w: Warning = serde_json::from_value(entry).expect("typed");
    assert_eq!(w.suggested_mapping().map(|m| m.1.to_string()).as_deref(), Some("-X-Y-Z"));
    assert_eq!(serde_json::to_value(&w).expect("json")["mapping"], "-X-Y-Z");
    let bad = serde_json::json!([{"code": "mirrored", "sensor": "accelerometer", "mapping": "+X+X+Z", "message": "kept"}]);
    let read = drillcal::base::warning::deserialize_all(bad).expect("read");
    assert_eq!(read, [Warning::Other { original_code: "mirrored".into(), text: "kept".into() }]);
}
