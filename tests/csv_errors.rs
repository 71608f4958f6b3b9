//! Every bad input gets its own clear message naming the line, column or parameter.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::axes::AxisMap;
use drillcal::calibrate::{calibrate_csv, Options};
use drillcal::intake::parse;
use drillcal::simulate::{simulate, SimOptions};

fn err(text: &str) -> String {
    parse(text).expect_err("should fail").to_string()
}

fn cal_err(text: &str, o: &Options) -> String {
    calibrate_csv(text, o).expect_err("should fail").to_string()
}

#[test]
fn empty_file() {
    assert_eq!(err(""), "line 1: the file is empty: expected a header row such as gx,gy,gz,hx,hy,hz");
    assert!(err("# only a comment\n\n").contains("the file is empty"));
}

#[test]
fn header_only() {
    assert_eq!(err("gx,gy,gz\n"), "line 1: header only: the file has no data rows");
}

#[test]
fn required_column_missing() {
    assert_eq!(err("gx,gy,hx\n1,2,3\n"), "line 1: required column gz is missing (the header has gx, gy)");
    assert!(err("a,b,c\n1,2,3\n").contains("need gx,gy,gz and/or hx,hy,hz"));
    assert!(err("gx,gy,gz,ai,am\n1,2,3,4,5\n").contains("required column ao is missing"));
}

#[test]
fn duplicate_columns() {
    assert_eq!(err("gx,gy,gz,GX\n1,2,3,4\n"), "line 1, column 4 (GX): duplicate column: \"GX\" is also column 1");
    assert!(err("gx,gy,gz,ai,am,ao,inner\n1,2,3,4,5,6,7\n").contains("\"inner\" means the same as \"ai\" (column 4)"));
}

/// A line break inside a quoted field, blank lines and comments: errors still name the line
/// their record starts on (the row's own, and every row's after it).
#[test]
fn lines_counted_past_quoted_line_breaks() {
    let cases = [
        ("group,gx,gy,gz\n\"roll\nrun 1\",1,x,3\n", "line 2, column 3 (gy)"),
        ("gx,gy,gz,group\n1,2,3,\"a\nb\nc\"\n\n# note\n1,x,3,d\n", "line 7, column 2 (gy)"),
        ("gx,gy,gz,group\n\n\n1,2,3,\"a\nb\"\n1,2,3,e\n1,2,x,f\n", "line 7, column 3 (gz)"),
    ];
    for (text, want) in cases {
        let e = err(text);
        assert!(e.starts_with(want), "{e:?} should start with {want:?}");
    }
    let p = parse("gx,gy,gz,group\n1,0,0,\"a\nb\"\n\n0,1,0,c\n").expect("parses");
    assert_eq!((p.samples.line(0), p.samples.line(1)), (2, 5));
}

#[test]
fn bad_cells_name_line_and_column() {
    let cases = [
        ("gx,gy,gz\n1,2,3\n1,x,3\n", "line 3, column 2 (gy): \"x\" is not a number (decimal point '.')"),
        ("gx,gy,gz\n1,2,3\n1,,3\n", "line 3, column 2 (gy): empty cell: a number is required"),
        ("gx,gy,gz\n1,2,NaN\n", "line 2, column 3 (gz): \"NaN\" is not a finite number"),
        ("gx,gy,gz\n1,inf,3\n", "line 2, column 2 (gy): \"inf\" is not a finite number"),
        ("gx,gy,gz\n1,-infinity,3\n", "line 2, column 2 (gy): \"-infinity\" is not a finite number"),
        (
            "gx,gy,gz\n1,\"2,5\",3\n",
            "line 2, column 2 (gy): \"2,5\" is not a number: write decimals with a point, or separate columns with ';' to use decimal commas",
        ),
    ];
    for (text, want) in cases {
        assert_eq!(err(text), want);
    }
}

#[test]
fn ragged_rows() {
    assert_eq!(err("gx,gy,gz\n1,2,3\n# c\n1,2\n"), "line 4: ragged row: 2 fields, the header has 3");
    assert_eq!(err("gx,gy,gz\n1,2,3,4,5\n"), "line 2: ragged row: 5 fields, the header has 3");
}

#[test]
fn accepted_dialects() {
    let s = parse("\u{feff}# c\n\nGX;Gy;gz;Alpha_I;middle;AO;temp;group\r\n1;2;3;0;90;0;25.1;r1\r\n\n4;5;6;90;90;0;25.2;\n")
        .expect("ok")
        .samples;
    assert_eq!(s.len(), 2);
    assert_eq!(s.lines, [4, 6]);
    assert_eq!(s.g.as_ref().map(|g| g[1]), Some([4.0, 5.0, 6.0]));
    assert_eq!(s.angles.as_ref().map(|a| a[0]), Some([0.0, 90.0, 0.0]));
    assert_eq!(s.temp, Some(vec![25.1, 25.2])); // a column read since temperature is modelled
    assert!(s.ignored_columns.is_empty());
    assert_eq!((s.group_of(0), s.group_of(1)), (Some("r1"), None));
    let t = parse("hx\thy\thz\n1\t2\t3\n").expect("tab").samples;
    assert!(t.h.is_some() && t.g.is_none());
}

#[test]
fn axis_mappings() {
    let m = AxisMap::parse("-Y+Z-X", drillcal::base::error::Parameter::GAxes).expect("valid");
    assert_eq!(m.apply(&[1.0, 2.0, 3.0]), [-2.0, 3.0, -1.0]);
    assert_eq!(m.to_string(), "-Y+Z-X");
    assert_eq!(AxisMap::parse("xyz", drillcal::base::error::Parameter::GAxes).expect("plain").to_string(), "+X+Y+Z");
    for bad in ["+X+X+Z", "+X+Y", "+X+Y+Z+X", "+A+B+C"] {
        let e = AxisMap::parse(bad, drillcal::base::error::Parameter::HAxes).expect_err("invalid").to_string();
        assert!(e.starts_with("h-axes: "), "{e}");
    }
}

fn sim_csv(profile: &str) -> String {
    simulate(&SimOptions { profile: profile.into(), ..Default::default() }).expect("sim").csv()
}

#[test]
fn fewer_rows_than_parameters() {
    let text: String = sim_csv("common").lines().take(2 + 8).map(|l| format!("{l}\n")).collect();
    assert_eq!(
        cal_err(&text, &Options::default()),
        "accelerometer readings: fewer rows than parameters: 8 rows for 9 sensor-frame parameters (at least 9, better 12 or more)"
    );
}

#[test]
fn all_rows_at_one_orientation() {
    let text = "gx,gy,gz\n".to_string() + &"0.01,0.02,1.0\n".repeat(12);
    let e = cal_err(&text, &Options::default());
    assert!(
        e.starts_with(
            "accelerometer: not observable: m_xx, m_xy, m_xz, m_yy, m_yz, m_zz, b_x, b_y, b_z — all 12 rows are at one orientation"
        ),
        "{e}"
    );
}

#[test]
fn coplanar_orientations_name_the_unobservable_parameters() {
    // rolls of a horizontal tool only: gravity stays in the body x-y plane
    let mut text = String::from("gx,gy,gz\n");
    for i in 0..16 {
        let a = (i as f64 * 22.5).to_radians();
        text += &format!("{},{},0.0\n", -a.cos() * 1.01 + 0.02, a.sin() * 0.99 - 0.01);
    }
    let e = cal_err(&text, &Options::default());
    assert!(e.starts_with("accelerometer: not observable: m_xz, m_yz, m_zz, b_z — "), "{e}");
    assert!(e.contains("coplanar"), "{e}");
}

#[test]
fn roll_groups_need_three_distinct_roll_angles() {
    let mut text = String::from("ai,am,ao,gx,gy,gz,group\n");
    let sim = simulate(&SimOptions::default()).expect("sim");
    for (k, l) in sim.csv().lines().skip(2).enumerate() {
        let label = if k < 2 { "r1" } else { "" };
        text += &format!("{},{label}\n", l.split(',').take(6).collect::<Vec<_>>().join(","));
    }
    let e = cal_err(&text, &Options::default());
    assert_eq!(e, "group: roll group \"r1\" has 2 row(s) (lines 2, 3); a roll group needs at least 3 rows at distinct roll angles");
    // table angles in which no (α_M, α_O) is shared by 3 distinct α_I: no roll group
    let mut text = String::from("ai,am,ao,gx,gy,gz\n");
    for (k, l) in sim.csv().lines().skip(2).enumerate() {
        let f: Vec<&str> = l.split(',').collect();
        text += &format!("{},{},{},{}\n", f[0], 1.0 + k as f64, f[2], f[3..6].join(","));
    }
    let e = cal_err(&text, &Options::default());
    assert_eq!(e, "roll groups: Z-axis alignment needs a roll group — rows sharing (α_M, α_O) within 0.5° with at least 3 distinct α_I, or a `group` column; the best candidate, α_M 1.0°, α_O 0.0° (lines 2), has 1 distinct α_I");
}

#[cfg(not(target_arch = "wasm32"))] // 200 MB in the browser's test page; the page's path is checkSize (tests/web.rs)
#[test]
fn oversized_input_is_refused_with_its_size() {
    let big = "gx,gy,gz\n".to_string() + &"0.1234567,0.1234567,0.1234567\n".repeat(200 * 1024 * 1024 / 30);
    let e = err(&big);
    assert!(e.starts_with("the CSV file is too large: 200.0 MiB (limit 128 MiB)"), "{e}");
}

#[test]
fn bad_options() {
    let text = sim_csv("dual");
    assert_eq!(cal_err(&text, &Options { g: 0.0, ..Default::default() }), "g: the field modulus must be a finite number > 0, got 0");
    // a mapping is read where it enters (the CLI, the page): the refusal names the option
    let e = drillcal::base::axes::AxisMap::parse("+X+Y", drillcal::base::error::Parameter::GAxes).expect_err("two axes");
    assert!(e.to_string().starts_with("g-axes: \"+X+Y\" is not an axis mapping"), "{e}");
    assert_eq!(e.parameter(), Some(&drillcal::base::error::Parameter::GAxes));
    assert!(cal_err(&text, &Options { dip_deg: Some(100.0), ..Default::default() }).starts_with("dip: must be between"));
}
