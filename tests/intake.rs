//! Reading real files (docs/FORMATS.md "CSV input"): one test per rule, each from a file
//! in tests/data/intake/ written the way a field tool or a spreadsheet writes it
//! (tests/data/intake/make.py). Every file holds readings of the same simulated run, so
//! each test compares what it reads with `reference.csv`, exactly.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::params::Sensor;
use drillcal::base::warning::Warning;
use drillcal::calibrate::{calibrate, calibrate_csv, Options};
use drillcal::intake::{parse, read, Parsed, Samples, Stream};

const REFERENCE: &str = include_str!("data/intake/reference.csv");

fn reference() -> Samples {
    let p = parse(REFERENCE).expect("reference");
    assert!(p.warnings.is_empty());
    p.samples
}

fn ok(text: &str) -> Parsed {
    parse(text).unwrap_or_else(|e| panic!("{e}"))
}

fn err(text: &str) -> String {
    parse(text).expect_err("should be refused").to_string()
}

fn messages(p: &Parsed) -> Vec<String> {
    p.warnings.iter().map(|w| w.to_string()).collect()
}

/// Rows `k` of the reference: gravity, field, angles.
fn rows<T: Clone>(v: &Option<Vec<T>>, k: std::ops::Range<usize>) -> Option<Vec<T>> {
    v.as_ref().map(|v| v[k].to_vec())
}

#[test]
fn logger_preamble_and_units_in_brackets() {
    let p = ok(include_str!("data/intake/logger-preamble.csv"));
    let r = reference();
    assert_eq!(p.warnings, [Warning::Preamble { lines: vec![1, 2, 3, 4] }]);
    assert_eq!(messages(&p), ["lines 1–4 above the header skipped: neither column names nor readings"]);
    let s = &p.samples;
    assert_eq!(s.lines, [6, 7, 8, 9, 10, 11]);
    assert_eq!(s.g, rows(&r.g, 0..6));
    assert_eq!(s.h, rows(&r.h, 0..6));
    assert_eq!(s.g.as_ref().map(|g| g[0]), Some([-0.976528403, 0.061622562, 0.029190639]));
    assert_eq!(s.temp, Some(vec![24.8, 24.9, 25.0, 25.1, 25.2, 25.3]), "Temp [°C] is the temperature");
    assert_eq!(s.ignored_columns, ["Time [s]"]);
    assert!(s.angles.is_none());
}

#[test]
fn excel_semicolons_decimal_commas_crlf_bom() {
    let text = include_str!("data/intake/excel-semicolon.csv");
    assert!(text.starts_with('\u{feff}') && text.contains("\r\n"));
    let p = ok(text);
    assert_eq!(p.warnings, [Warning::DecimalComma { separator: ";".into(), line: 2 }]);
    assert_eq!(messages(&p), ["numbers with a decimal comma read as decimals (columns separated by ';'), from line 2"]);
    let (s, r) = (&p.samples, reference());
    assert_eq!((&s.lines, &s.g, &s.h, &s.angles), (&r.lines, &r.g, &r.h, &r.angles));
}

#[test]
fn tabs_with_decimal_commas() {
    let p = ok(include_str!("data/intake/libreoffice-tab.tsv"));
    assert_eq!(p.warnings, [Warning::DecimalComma { separator: "\t".into(), line: 2 }]);
    assert_eq!(messages(&p), ["numbers with a decimal comma read as decimals (columns separated by tabs), from line 2"]);
    let r = reference();
    assert_eq!((p.samples.g, p.samples.h), (rows(&r.g, 0..4), rows(&r.h, 0..4)));
}

#[test]
fn quoted_fields_and_header() {
    let p = ok(include_str!("data/intake/quoted.csv"));
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    let (s, r) = (&p.samples, reference());
    assert_eq!(s.lines, [2, 3, 4, 5]);
    assert_eq!((&s.g, &s.angles), (&rows(&r.g, 0..4), &rows(&r.angles, 0..4)));
    assert_eq!(s.group_labels, ["roll, run 1", "roll, run 2"], "a quoted comma stays in its field");
    assert_eq!(s.group, Some(vec![0, 0, 1, 1]));
}

#[test]
fn mems_names_and_trailing_separators() {
    let p = ok(include_str!("data/intake/mems-names.csv"));
    assert_eq!(
        messages(&p),
        ["line 1: ax, ay, az read as the accelerometer (gx, gy, gz)", "line 1: mx, my, mz read as the magnetometer (hx, hy, hz)"]
    );
    assert_eq!(
        p.warnings[1],
        Warning::ColumnsReadAs { sensor: Sensor::Magnetometer, line: 1, columns: vec!["mx".into(), "my".into(), "mz".into()] }
    );
    let r = reference();
    assert_eq!((p.samples.g, p.samples.h), (rows(&r.g, 0..4), rows(&r.h, 0..4)));
    assert_eq!(p.samples.ignored_columns, ["t_ms"]);
}

#[test]
fn vendor_names_after_a_slash_preamble() {
    let p = ok(include_str!("data/intake/imu-export.txt"));
    assert_eq!(
        messages(&p),
        [
            "lines 1–3 above the header skipped: neither column names nor readings",
            "line 4: Acc_X, Acc_Y, Acc_Z read as the accelerometer (gx, gy, gz)",
            "line 4: Mag_X, Mag_Y, Mag_Z read as the magnetometer (hx, hy, hz)",
        ]
    );
    let r = reference();
    assert_eq!(p.samples.lines, [5, 6, 7, 8]);
    assert_eq!((p.samples.g, p.samples.h), (rows(&r.g, 0..4), rows(&r.h, 0..4)));
    assert_eq!(p.samples.ignored_columns, ["PacketCounter", "Gyr_X", "Gyr_Y", "Gyr_Z"]);
}

#[test]
fn drilling_names_calibrate_both_triads() {
    let text = include_str!("data/intake/bx-by-bz.csv");
    let p = ok(text);
    assert_eq!(messages(&p), ["line 1: Bx, By, Bz read as the magnetometer (hx, hy, hz)"]);
    let r = reference();
    assert_eq!((&p.samples.g, &p.samples.h, &p.samples.angles), (&r.g, &r.h, &r.angles));
    assert_eq!(p.samples.ignored_columns, ["Btotal"]);
    // the whole calibration, magnetometer included, as from the plain file; the intake's warnings first
    let o = Options { dip_deg: Some(73.0), ..Default::default() };
    let (got, want) = (calibrate_csv(text, &o).expect("calibrate"), calibrate(&r, &o).expect("calibrate"));
    assert!(got.magnetometer.is_some());
    for (a, b) in [(&got.accelerometer, &want.accelerometer), (&got.magnetometer, &want.magnetometer)] {
        let (a, b) = (a.as_ref().expect("triad"), b.as_ref().expect("triad"));
        assert_eq!(a.cal.params(), b.cal.params());
    }
    assert_eq!(got.warnings[0], p.warnings[0]);
    assert_eq!(got.warnings[1], Warning::IgnoredColumns { columns: vec!["Btotal".into()] });
}

#[test]
fn units_row_under_the_header() {
    let p = ok(include_str!("data/intake/units-row.csv"));
    assert_eq!(p.warnings, [Warning::UnitsRow { lines: vec![2] }]);
    assert_eq!(messages(&p), ["line 2 under the header skipped: every cell non-numeric (units)"]);
    let r = reference();
    assert_eq!(p.samples.lines, [3, 4, 5, 6]);
    assert_eq!(p.samples.g, rows(&r.g, 0..4));
}

#[test]
fn repeated_header_of_joined_files() {
    let p = ok(include_str!("data/intake/concatenated.csv"));
    assert_eq!(p.warnings, [Warning::RepeatedHeader { lines: vec![7] }]);
    assert_eq!(messages(&p), ["line 7 repeating the header skipped"]);
    let r = reference();
    assert_eq!(p.samples.lines, [3, 4, 5, 8, 9, 10]);
    assert_eq!((p.samples.g, p.samples.h), (rows(&r.g, 0..6), rows(&r.h, 0..6)));
}

#[test]
fn truncated_last_line_is_dropped() {
    let text = include_str!("data/intake/truncated.csv");
    assert!(!text.ends_with('\n'));
    let p = ok(text);
    assert_eq!(p.warnings, [Warning::TruncatedLastLine { line: 5, fields: 5, columns: 9 }]);
    assert_eq!(messages(&p), ["line 5, the last, dropped: 5 of 9 fields and no line end (logging stopped mid-line)"]);
    assert_eq!(p.samples.lines, [2, 3, 4]);
    assert_eq!(p.samples.h, rows(&reference().h, 0..3));
    // with a line end it is a short line like any other
    assert_eq!(err(&format!("{text}\n")), "line 5: ragged row: 5 fields, the header has 9");
}

#[test]
fn mixed_decimal_separators_are_refused() {
    assert_eq!(
        err(include_str!("data/intake/mixed-decimals.csv")),
        "line 4, column 1 (gx): \"-0.665821826\" has a decimal point, but line 2 has a decimal comma (\"-0,976528403\"): write every number with the same decimal separator"
    );
}

#[test]
fn two_columns_for_one_role_are_refused() {
    assert_eq!(
        err(include_str!("data/intake/duplicate-role.csv")),
        "line 1, column 7 (Bx): duplicate column: \"Bx\" means the same as \"hx\" (column 4), the magnetometer x axis: remove or rename one"
    );
    assert!(err("ax,ay,az,accel_x\n1,2,3,4\n").contains("\"accel_x\" means the same as \"ax\" (column 1), the accelerometer x axis"));
    assert!(err("gx,gy,gz,temp,Temperature [°C]\n1,2,3,4,5\n").contains("the temperature: remove or rename one"));
}

#[test]
fn non_numeric_cell_names_line_column_and_the_form() {
    assert_eq!(err(include_str!("data/intake/non-numeric.csv")), "line 4, column 5 (gy): \"ERR\" is not a number (decimal point '.')");
    assert_eq!(
        err("gx,gy,gz\n1,\"0,5\",3\n"),
        "line 2, column 2 (gy): \"0,5\" is not a number: write decimals with a point, or separate columns with ';' to use decimal commas"
    );
}

#[test]
fn short_line_in_the_middle_is_refused() {
    assert_eq!(err(include_str!("data/intake/short-line.csv")), "line 3: ragged row: 8 fields, the header has 9");
}

#[test]
fn headers_that_cannot_be_read() {
    // a second header with other columns: two files that cannot be one
    assert_eq!(
        err("gx,gy,gz\n1,2,3\nhx,hy,hz\n4,5,6\n"),
        "line 3: a header with other columns than line 1's: files with different columns were joined here; split the file above line 3"
    );
    let e = err("Serial,SN1\ntime,x,y,z\n1,2,3,4\n");
    assert_eq!(
        e,
        "line 1: required columns missing: need gx,gy,gz and/or hx,hy,hz (or ax…, Bx…, mx…, accel_x…, mag_x…) in a header row (line 1 has Serial, SN1)"
    );
    assert!(err("ax,ay\n1,2\n").starts_with("line 1: required column az is missing (the header has ax, ay)"));
    let utf16: Vec<u8> = [0xff, 0xfe].into_iter().chain("gx,gy,gz\n".bytes().flat_map(|b| [b, 0])).collect();
    let mut s = Stream::new();
    let e = s.push(&utf16).and_then(|()| s.finish().map(|_| ())).expect_err("UTF-16");
    assert_eq!(e.to_string(), "line 1: the file is UTF-16 text: save it as CSV UTF-8");
}

#[test]
fn comments_blank_and_empty_rows_are_not_data() {
    let p = ok("# made by hand\n\ngx;gy;gz\n;;\n  # indented comment\n1;2;3\n   \n");
    assert!(p.warnings.is_empty());
    assert_eq!(p.samples.lines, [6]);
}

/// Every fixture, pushed byte by byte (inside UTF-8 characters, quoted fields, CRLF) and
/// read from an `io::Read`, reads as parsed whole.
#[test]
fn stream_and_read_agree_with_parse() {
    let files = [
        include_str!("data/intake/logger-preamble.csv"),
        include_str!("data/intake/excel-semicolon.csv"),
        include_str!("data/intake/quoted.csv"),
        include_str!("data/intake/concatenated.csv"),
        include_str!("data/intake/truncated.csv"),
        include_str!("data/intake/units-row.csv"),
        include_str!("data/intake/mixed-decimals.csv"),
    ];
    for text in files {
        let whole = format!("{:?}", parse(text));
        let mut s = Stream::new();
        let mut failed = None;
        for b in text.as_bytes().chunks(1) {
            if let Err(e) = s.push(b) {
                failed = Some(e);
                break;
            }
        }
        let bytewise = match failed {
            Some(e) => format!("{:?}", Err::<Parsed, _>(e)),
            None => format!("{:?}", s.finish()),
        };
        assert_eq!(bytewise, whole);
        // with the length unknown, known, or wrong: the room for the rows only
        for len in [0, text.len(), 7] {
            assert_eq!(format!("{:?}", read(text.as_bytes(), len)), whole);
        }
    }
}

/// A long file reads the same whole, pushed in 4 KiB pieces and from an `io::Read`, with
/// what depends on earlier lines placed all through it: the decimal separator decided late, a repeated
/// header with a units row, roll-group labels first seen late, comments, blank and CRLF
/// lines, a quote, and errors whose messages name their lines.
#[test]
fn long_files_read_the_same_in_any_pieces() {
    let row = |i: usize, comma: bool| {
        let (a, b) = (i % 997, (i * 7) % 1013);
        let num = |x: usize| if comma { format!("{},{:03}", x / 1000, x % 1000) } else { x.to_string() };
        format!("{};-{};{};{};{};-{};G{}\n", num(a * 1000 + b), b, a, num(b * 1000 + a), a + b, a, (i / 5000) % 40)
    };
    let base = |special: &dyn Fn(usize) -> Option<String>| {
        let mut t = String::from("gx;gy;gz;hx;hy;hz;group\n");
        for i in 0..70_000 {
            match special(i) {
                Some(s) => t.push_str(&s),
                None => t.push_str(&row(i, false)),
            }
        }
        t
    };
    let header_again = "gx;gy;gz;hx;hy;hz;group\n[g];[g];[g];[nT];[nT];[nT];\n".to_string();
    let variants: Vec<(&str, String)> = vec![
        ("plain", base(&|_| None)),
        ("late decimal commas", base(&|i| (i >= 21_000).then(|| row(i, true)))),
        ("repeated header, units", base(&|i| (i % 21_000 == 20_000).then(|| header_again.clone() + &row(i, false)))),
        (
            "comments, blanks, CRLF",
            base(&|i| (i % 9_001 == 0).then(|| format!("# note {i}\n\n;;;;;;\n{}", row(i, false).replace('\n', "\r\n")))),
        ),
        ("a quote", base(&|i| (i == 30_000).then(|| format!("\"1\";2;3;4;5;6;\"G{i}\"\n")))),
        ("a bad cell", base(&|i| (i == 45_000).then(|| "1;2;x;4;5;6;G\n".into()))),
        ("a ragged row", base(&|i| (i == 52_345).then(|| "1;2;3;4;5;6;G;7;8\n".into()))),
        (
            "a late comma, points before",
            base(&|i| if i < 100 { Some(row(i, false).replacen(';', ".5;", 1)) } else { (i == 40_000).then(|| row(i, true)) }),
        ),
    ];
    for (what, text) in &variants {
        assert!(text.len() > 2 << 20, "{what}: longer than the readers' buffers");
        let whole = format!("{:?}", parse(text));
        let mut s = Stream::new();
        let pieces = match text.as_bytes().chunks(4096).try_for_each(|c| s.push(c)) {
            Err(e) => format!("{:?}", Err::<Parsed, _>(e)),
            Ok(()) => format!("{:?}", s.finish()),
        };
        assert_eq!(whole, pieces, "{what}");
        assert_eq!(format!("{:?}", read(text.as_bytes(), text.len())), pieces, "{what}: read");
    }
    // the errors are the ones of their lines
    let e = |k: usize| parse(&variants[k].1).expect_err(variants[k].0).to_string();
    assert!(e(5).starts_with("line 45002, column 3 (gz): \"x\""), "{}", e(5));
    assert!(e(6).starts_with("line 52347: ragged row"), "{}", e(6));
    assert!(e(7).starts_with("line 40002, column 1 (gx)"), "{}", e(7));
}
