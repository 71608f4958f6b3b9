//! `drillcal apply` and `drillcal compare` on the command line: calibrate → apply →
//! compare with files, JSON keys, exit status 2 with one line on bad input, defaults in --help.
#![cfg(not(target_arch = "wasm32"))]

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

fn drillcal(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_drillcal")).args(args).output().expect("runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn ok(args: &[&str]) -> String {
    let (code, out, err) = drillcal(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    out
}

/// A bad input: exit 2 and exactly one line on stderr.
fn refused(args: &[&str]) -> String {
    let (code, out, err) = drillcal(args);
    assert_eq!(code, 2, "{args:?}: {out}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    err.trim_end().to_string()
}

/// `tmp/NAME` in a directory of this test process.
fn dir(test: &str) -> impl Fn(&str) -> String {
    let d: PathBuf = std::env::temp_dir().join(format!("drillcal-cli-apply-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).expect("tmp");
    move |name: &str| d.join(name).to_string_lossy().into_owned()
}

/// simulate → calibrate (--h 51000: nT) for seed `seed` and `profile`: the calibration file's path.
fn calibration(p: &impl Fn(&str) -> String, seed: &str, profile: &str, name: &str) -> String {
    let run = p(&format!("{name}.csv"));
    ok(&["simulate", "--dip", "73", "--profile", profile, "--seed", seed, "--out", &run]);
    let json = ok(&["calibrate", &run, "--dip", "73", "--h", "51000", "--meta", "module=SN1", "--format", "json"]);
    let cal = p(&format!("{name}.json"));
    std::fs::write(&cal, json).expect("write");
    cal
}

#[test]
fn calibrate_apply_compare() {
    let p = dir("flow");
    let cal = calibration(&p, "7", "dual", "cal");
    let check = p("check.csv");
    ok(&["simulate", "--dip", "73", "--profile", "common", "--seed", "7", "--repeats", "2", "--out", &check]);
    let table = ok(&["apply", &cal, &check]);
    assert!(table.contains("QC PASS: 24 of 24 rows pass"), "{table}");
    assert!(table.contains("note: nT inferred from the magnetometer's field 51000"), "{table}");
    let v: Value = serde_json::from_str(&ok(&["apply", &cal, &check, "--format", "json"])).expect("json");
    let row = &v["rows"][0];
    for k in [
        "line",
        "g",
        "h",
        "inclination_deg",
        "azimuth_deg",
        "toolface_gravity_deg",
        "toolface_magnetic_deg",
        "g_total",
        "b_total",
        "dip_deg",
        "g_total_diff",
        "b_total_diff",
        "dip_diff_deg",
        "pass",
        "inclination_error_deg",
        "azimuth_error_deg",
        "toolface_error_deg",
        "inclination_std_deg",
    ] {
        assert!(row.get(k).is_some(), "row key {k}");
    }
    for k in ["reference", "limits", "rows_passed", "rows_failed", "failed_lines", "pass"] {
        assert!(v["qc"].get(k).is_some(), "qc key {k}");
    }
    assert_eq!(v["qc"]["limits"]["b"], 300.0);
    assert_eq!(v["units"]["h_output"], "nT");
    let csv = ok(&["apply", &cal, &check, "--format", "csv"]);
    assert!(csv.lines().any(|l| l.starts_with("line,temp_c,gx,gy,gz,hx,hy,hz,inclination_deg,azimuth_deg")), "{csv}");
    assert_eq!(csv.lines().filter(|l| !l.starts_with('#')).count(), 25);
    // tight limits: the table says which rows failed and why
    let t = ok(&["apply", &cal, &check, "--limits", "b=20,dip=0.05"]);
    assert!(t.contains("FAIL b_total") || t.contains("FAIL dip"), "{t}");
    assert!(t.contains("QC FAIL: "), "{t}");
    // compare: the same module (dual then common profile) against another module
    let same = calibration(&p, "7", "common", "same");
    let other = calibration(&p, "8", "dual", "other");
    let v: Value = serde_json::from_str(&ok(&["compare", &cal, &same, "--format", "json"])).expect("json");
    assert_eq!(v["parameters"].as_array().map(Vec::len), Some(24));
    for k in ["sensor", "name", "old", "new", "diff", "se", "z", "flagged"] {
        assert!(v["parameters"][0].get(k).is_some(), "{k}");
    }
    let flagged_same = v["flagged"].as_u64().expect("flagged");
    let v: Value = serde_json::from_str(&ok(&["compare", &cal, &other, "--format", "json"])).expect("json");
    let flagged_other = v["flagged"].as_u64().expect("flagged");
    assert!(flagged_same <= 1 && flagged_other >= 12, "same {flagged_same}, other {flagged_other}");
    let t = ok(&["compare", &cal, &other]);
    assert!(t.contains(&format!("{flagged_other} of 24 parameters flagged")), "{t}");
}

#[test]
fn world_magnetic_model_reference_on_the_command_line() {
    let p = dir("wmm");
    let cal = calibration(&p, "3", "dual", "cal");
    let run = p("cal.csv");
    let v: Value =
        serde_json::from_str(&ok(&["apply", &cal, &run, "--lat", "44.43", "--lon", "26.10", "--date", "2026-06-01", "--format", "json"]))
            .expect("json");
    let r = &v["qc"]["reference"];
    assert_eq!(
        (r["field_source"].as_str(), r["dip_source"].as_str(), r["wmm"]["model"].as_str()),
        (Some("WMM"), Some("WMM"), Some("WMM2025"))
    );
    // the readings are of a 51 000 nT, 73° field: Bucharest's 48 900 nT, 62° fails every row
    assert_eq!(v["qc"]["pass"], false);
    let (code, _, _) = drillcal(&["apply", &cal, &run, "--lat", "44.43", "--lon", "26.10", "--date", "2031-01-01"]);
    assert_eq!(code, 2);
}

#[test]
fn bad_input_is_exit_2_with_one_line() {
    let p = dir("bad");
    let cal = calibration(&p, "5", "dual", "cal");
    let run = p("cal.csv");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&cal).expect("read")).expect("json");
    v.as_object_mut().map(|o| o.remove("schema"));
    let old = p("old.json");
    std::fs::write(&old, v.to_string()).expect("write");
    let e = refused(&["apply", &old, &run]);
    assert!(
        e.starts_with(&format!("drillcal: {old}: calibration: the file has no \"schema\": it was written by an older drillcal")),
        "{e}"
    );
    assert!(e.contains("calibrate the run again with this version"), "{e}");
    let e = refused(&["compare", &cal, &old]);
    assert!(e.contains("older drillcal"), "{e}");
    v["schema"] = "something.else/1".into();
    let other = p("other.json");
    std::fs::write(&other, v.to_string()).expect("write");
    let e = refused(&["apply", &other, &run]);
    assert!(e.contains("\"something.else/1\"") && e.contains("\"drillcal.calibration/1\""), "{e}");
    let e = refused(&["apply", &cal, &run, "--limits", "g=0.003,bt=300"]);
    assert!(e.starts_with("drillcal: limits: unknown key \"bt\""), "{e}");
    let e = refused(&["apply", &cal, &run, "--limits", "dip=wide"]);
    assert!(e.starts_with("drillcal: limits dip: cannot read \"wide\""), "{e}");
    let e = refused(&["apply", &cal, &run, "--h-units", "furlongs"]);
    assert!(e.starts_with("drillcal: h-units:"), "{e}");
    let e = refused(&["apply", &cal, &p("missing.csv")]);
    assert!(e.contains("missing.csv"), "{e}");
    std::fs::write(p("bad.csv"), "gx,gy,gz,hx,hy,hz\n1,2,x,4,5,6\n").expect("write");
    let e = refused(&["apply", &cal, &p("bad.csv")]);
    assert!(e.ends_with("bad.csv: line 2, column 3 (gz): \"x\" is not a number (decimal point '.')"), "{e}");
    // a normalized calibration: the nT default limit is refused, with the way out
    let norm = p("norm.json");
    std::fs::write(&norm, ok(&["calibrate", &run, "--dip", "73", "--format", "json"])).expect("write");
    let e = refused(&["apply", &norm, &run]);
    assert!(e.contains("--h-units") && e.contains("b=0.6%"), "{e}");
    let t = ok(&["apply", &norm, &run, "--limits", "b=0.6%"]);
    assert!(t.contains("QC PASS"), "{t}");
}

#[test]
fn help_lists_every_default() {
    let h = ok(&["apply", "--help"]);
    for want in [
        "[default: g=0.003,b=300,dip=0.25]",
        "[default: table]",
        "[possible values: table, json, csv, witsml]",
        "[default: 0]",
        "--h-units",
        "--reference-field",
    ] {
        assert!(h.contains(want), "apply --help lacks {want}:\n{h}");
    }
    let h = ok(&["compare", "--help"]);
    assert!(h.contains("[default: table]"), "{h}");
    assert!(ok(&["help"]).contains("apply") && ok(&["help"]).contains("compare"));
}

/// A WITSML survey's `magDeclUsed` is apply's declination where none is typed, named
/// `WITSML`; a typed one wins.
#[test]
fn a_witsml_survey_s_declination_is_its_mag_decl_used() {
    let p = dir("witsml");
    let cal = calibration(&p, "7", "dual", "cal");
    let survey = p("survey.csv");
    ok(&["simulate", "--dip", "73", "--seed", "7", "--survey", "--shots", "5", "--out", &survey]);
    let xml = p("survey.xml");
    std::fs::write(&xml, ok(&["apply", &cal, &survey, "--declination", "2.25", "--format", "witsml"])).expect("write");
    let csv = ok(&["apply", &cal, &xml, "--format", "csv"]);
    assert!(csv.contains("# declination: 2.25 (WITSML), east positive"), "{csv}");
    let json: Value = serde_json::from_str(&ok(&["apply", &cal, &xml, "--format", "json"])).expect("json");
    assert_eq!((json["declination"]["deg"].as_f64(), json["declination"]["source"].as_str()), (Some(2.25), Some("WITSML")));
    let typed: Value = serde_json::from_str(&ok(&["apply", &cal, &xml, "--declination", "-1", "--format", "json"])).expect("json");
    assert_eq!(typed["declination"]["source"], "user");
}
