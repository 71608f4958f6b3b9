//! The committed fuzz corpus (fuzz/corpus/TARGET/*) run natively through the same
//! entry points as the fuzz targets (fuzz/src/lib.rs, included below): none may panic.
//! Minimized reproducers of any crash the fuzzer finds go here as named tests.
//! Fuzzing itself: `bash scripts/fuzz.sh [SECONDS]`.
#![cfg(not(target_arch = "wasm32"))]

#[path = "../fuzz/src/lib.rs"]
#[allow(dead_code)]
mod harness;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.is_file() && !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "{}: only {} seed files", dir.display(), files.len());
    files
        .into_iter()
        .map(|p| {
            let b = std::fs::read(&p).expect("read seed");
            (p, b)
        })
        .collect()
}

/// Runs every seed of `target` through `f`; fails naming each seed that panicked.
fn run_all(target: &str, f: fn(&[u8])) {
    let prev = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {})); // the failures are listed below, once
    let failed: Vec<String> = corpus(target)
        .iter()
        .filter_map(|(p, data)| {
            catch_unwind(AssertUnwindSafe(|| f(data))).err().map(|e| {
                let msg =
                    e.downcast_ref::<String>().cloned().or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default();
                format!("{}: {msg}", p.display())
            })
        })
        .collect();
    std::panic::set_hook(prev);
    assert!(failed.is_empty(), "{} seed(s) of {target} panicked:\n{}", failed.len(), failed.join("\n"));
}

#[test]
fn csv_parse_corpus_never_panics() {
    run_all("csv_parse", harness::csv_parse);
}

#[test]
fn dip_parse_corpus_never_panics() {
    run_all("dip_parse", harness::dip_parse);
}

#[test]
fn calibrate_corpus_never_panics() {
    run_all("calibrate", harness::calibrate);
}

/// Every CSV seed also goes through the calibrator (default options) and every text
/// seed through the CSV reader: the targets' corpora cross-checked.
#[test]
fn cross_entry_points_never_panic() {
    run_all("csv_parse", |d| harness::calibrate(&[&[0u8; harness::HEADER][..], d].concat()));
    run_all("dip_parse", harness::csv_parse);
    run_all("calibrate", |d| harness::csv_parse(&d[harness::HEADER.min(d.len())..]));
}

/// The option header decodes as documented (the seeds depend on it).
#[test]
fn calibrate_header_round_trips() {
    let h = harness::header_for(Some(73.0), Some("-Y+Z-X"), Some("+X-Z+Y"), true);
    let o = harness::options(&h).expect("options");
    assert_eq!(o.dip_deg, Some(73.0));
    assert_eq!(o.g_axes.map(|m| m.to_string()).as_deref(), Some("-Y+Z-X"));
    assert_eq!(o.h_axes.map(|m| m.to_string()).as_deref(), Some("+X-Z+Y"));
    assert!(o.corrected_csv);
    assert_eq!((o.g, o.h), (1.0, 1.0));
    let o = harness::options(&[0; harness::HEADER]).expect("options");
    assert_eq!((o.dip_deg, o.g_axes, o.h_axes, o.corrected_csv), (None, None, None, false));
}

/// The real SAP6 seeds, with the mappings of data/real/sap6/PROVENANCE.md, calibrate
/// (the seeds exercise the full path, not only the error paths).
#[test]
fn sap6_seeds_calibrate() {
    let seeds: Vec<_> = corpus("calibrate")
        .into_iter()
        .filter(|(p, _)| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("sap6-mapped-")))
        .collect();
    assert!(seeds.len() >= 5);
    for (p, data) in seeds {
        let (o, text) = harness::calibrate_input(&data).expect("header");
        let r = drillcal::calibrate::calibrate_csv(&text, &o).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(r.steps_run.contains(&drillcal::base::params::Step::Za), "{}: steps {:?}", p.display(), r.steps_run);
        let dip = r.quality.dip_mean_deg.unwrap_or(f64::NAN);
        assert!((60.0..75.0).contains(&dip), "{}: mean dip {dip}", p.display());
    }
}

/// A lone carriage return is data, not a line end: two records never share a line
/// number (found by mutating the intake fixtures).
#[test]
fn lone_carriage_return_is_not_a_line_end() {
    harness::csv_parse(b"gx,gy,gz\n1,2,3\r4,5,6\n7,8,9\n");
    let e = drillcal::intake::parse("gx,gy,gz\n1,2,3\r4,5,6\n").expect_err("one line of five fields");
    assert_eq!(e.to_string(), "line 2: ragged row: 5 fields, the header has 3");
    let p = drillcal::intake::parse("gx,gy,gz\r\n1,2,3\r\n\r\n4,5,6\r\n").expect("CRLF");
    assert_eq!(p.samples.lines, [2, 4]);
}
