//! The `drillcal` binary: the JSON keys of docs/FORMATS.md, exit codes, one-line errors.
#![cfg(not(target_arch = "wasm32"))]

use serde_json::Value;
use std::process::Command;

fn drillcal(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_drillcal")).args(args).output().expect("runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn json(args: &[&str]) -> Value {
    let (code, out, err) = drillcal(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).expect("json")
}

fn has(v: &Value, keys: &[&str]) {
    for k in keys {
        assert!(v.get(k).is_some(), "missing key {k} in {}", v);
    }
}

#[test]
fn profile_json_keys() {
    for dip in ["73", "61°50'", "61d50m", "--dip=-35"] {
        let args: Vec<&str> = if dip.starts_with("--") {
            vec!["profile", dip, "--format", "json"]
        } else {
            vec!["profile", "--dip", dip, "--format", "json"]
        };
        let v = json(&args);
        has(&v, &["dip_deg", "parameters", "dilution_pct_max", "profiles"]);
        let p = v["parameters"].as_array().expect("array");
        assert_eq!(p.len(), 12);
        for q in p {
            has(q, &["name", "step", "alpha_i_deg", "alpha_m_g_deg", "alpha_m_h_deg", "alpha_m_common_deg", "dilution_pct"]);
        }
        has(&v["dilution_pct_max"], &["scale", "misalignment", "bias", "alignment"]);
        for list in ["dual", "common"] {
            for s in v["profiles"][list].as_array().expect("list") {
                has(s, &["alpha_i_deg", "alpha_m_deg", "alpha_o_deg"]);
            }
        }
    }
    let v = json(&["profile", "--dip", "61d50m", "--format", "json"]);
    assert!((v["dip_deg"].as_f64().expect("dip") - 61.833333333).abs() < 1e-6);
    assert_eq!(v["parameters"][0]["name"], "m_xx");
    let v = json(&["profile", "--dip=-35", "--format", "json"]);
    assert_eq!(v["dip_deg"], -35.0);
}

#[test]
fn profile_from_location() {
    // Bucharest, 2026-06-01: WMM2025 dip about 61.9°
    let v = json(&["profile", "--lat", "44.43", "--lon", "26.10", "--date", "2026-06-01", "--format", "json"]);
    let d = v["dip_deg"].as_f64().expect("dip");
    assert!((61.0..63.0).contains(&d), "dip {d}");
    assert_eq!(v["location"]["model"], "WMM2025");
    let (code, _, err) = drillcal(&["profile", "--lat", "44.43", "--lon", "26.10", "--date", "2031-01-01"]);
    assert_eq!(code, 2);
    assert_eq!(err.trim(), "drillcal: date: 2031-01-01 is outside the World Magnetic Model's validity (2020-01-01 to 2029-12-31)");
}

#[test]
fn simulate_then_calibrate_json_keys() {
    let dir = std::env::temp_dir().join(format!("drillcal-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let (csv, truth, corrected) = (dir.join("s.csv"), dir.join("t.json"), dir.join("c.csv"));
    let (code, _, err) = drillcal(&[
        "simulate",
        "--dip",
        "73",
        "--profile",
        "dual",
        "--seed",
        "4",
        "--out",
        csv.to_str().unwrap_or(""),
        "--truth",
        truth.to_str().unwrap_or(""),
    ]);
    assert_eq!(code, 0, "{err}");
    let t: Value = serde_json::from_str(&std::fs::read_to_string(&truth).expect("truth")).expect("json");
    has(&t, &["accelerometer", "magnetometer", "dip_deg", "seed"]);
    let v = json(&[
        "calibrate",
        csv.to_str().unwrap_or(""),
        "--dip",
        "73",
        "--format",
        "json",
        "--corrected",
        corrected.to_str().unwrap_or(""),
    ]);
    has(&v, &["accelerometer", "magnetometer", "steps_run", "warnings", "quality"]);
    for s in ["accelerometer", "magnetometer"] {
        has(
            &v[s],
            &[
                "bias",
                "m",
                "phi_deg",
                "theta_deg",
                "psi_deg",
                "matrix",
                "std_err",
                "residual_rms",
                "residual_max",
                "condition_number",
                "unobservable",
            ],
        );
        has(&v[s]["m"], &["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz"]);
        assert_eq!(v[s]["matrix"].as_array().map(Vec::len), Some(3));
        // the estimate is near the truth: within 5 reported standard errors
        let (e, w, se) = (
            v[s]["m"]["m_xx"].as_f64().unwrap_or(0.0),
            t[s]["m"][0].as_f64().unwrap_or(9.0),
            v[s]["std_err"]["m_xx"].as_f64().unwrap_or(0.0),
        );
        assert!((e - w).abs() < 5.0 * se, "{s} m_xx {e} vs {w} ± {se}");
    }
    assert_eq!(v["steps_run"], serde_json::json!(["sf", "za", "xa"]));
    has(
        &v["quality"],
        &["dip_mean_deg", "dip_std_deg", "g_modulus_error_rms", "h_modulus_error_rms", "roll_inclination_spread_deg_max", "rows"],
    );
    let row = &v["quality"]["rows"][0];
    has(
        row,
        &[
            "g_modulus_error",
            "h_modulus_error",
            "dip_deg",
            "inclination_deg",
            "inclination_error_deg",
            "toolface_error_deg",
            "azimuth_error_deg",
        ],
    );
    assert_eq!(std::fs::read_to_string(&corrected).expect("corrected").lines().count(), 25);
    let (code, table, _) = drillcal(&["calibrate", csv.to_str().unwrap_or(""), "--dip", "73"]);
    assert_eq!(code, 0);
    assert!(table.contains("steps run: sf, za, xa"), "{table}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let cases: [(&[&str], &str); 8] = [
        (
            &["profile", "--dip", "abc"],
            "drillcal: dip: cannot read \"abc\" as an angle: unexpected character 'a' (examples: 73, -35.5, 61°50', 61d50m)",
        ),
        (&["profile", "--dip", "95"], "drillcal: dip: must be between -90° and 90°, got 95"),
        (&["profile", "--dip", "73", "--format", "xml"], "drillcal: invalid value 'xml' for '--format <FORMAT>'"),
        (&["calibrate", "/nonexistent/x.csv"], "drillcal: /nonexistent/x.csv: No such file or directory (os error 2)"),
        (&["simulate", "--dip", "73", "--profile", "triple"], "drillcal: invalid value 'triple' for '--profile <PROFILE>'"),
        (&["frobnicate"], "drillcal: unrecognized subcommand 'frobnicate'"),
        (&["profile", "--dip", "73", "--stations", "4"], "drillcal: the following required arguments were not provided:"),
        (&["calibrate", "x.csv", "--g", "one"], "drillcal: invalid value 'one' for '--g <G>': invalid float literal"),
    ];
    for (args, want) in cases {
        let (code, out, err) = drillcal(args);
        assert_eq!(code, 2, "{args:?}");
        assert!(out.is_empty());
        assert_eq!(err.lines().next(), Some(want), "{args:?}");
    }
}

/// One format type, each command's own values: a format another command writes is refused
/// with the list this command takes.
#[test]
fn each_command_takes_its_own_formats() {
    for (command, other, listed) in [
        ("profile", "csv", "table, json"),
        ("calibrate", "ipm", "table, json"),
        ("apply", "ipm", "table, json, csv, witsml"),
        ("errormodel", "csv", "table, json, ipm"),
        ("uncertainty", "ipm", "table, json, csv, witsml"),
    ] {
        let (code, _, err) = drillcal(&[command, "--format", other]);
        assert_eq!(code, 2, "{command}");
        assert!(err.starts_with(&format!("drillcal: invalid value '{other}' for '--format <FORMAT>'")), "{command}: {err}");
        assert!(err.contains(&format!("[possible values: {listed}]")), "{command}: {err}");
        let (_, help, _) = drillcal(&[command, "--help"]);
        assert!(help.contains(&format!("[default: table] [possible values: {listed}]")), "{command}: {help}");
    }
}

#[test]
fn calibrate_reports_csv_errors_with_the_file() {
    let p = std::env::temp_dir().join(format!("drillcal-bad-{}.csv", std::process::id()));
    std::fs::write(&p, "gx,gy,gz\n1,2,3\n1,oops,3\n").expect("write");
    let (code, _, err) = drillcal(&["calibrate", p.to_str().unwrap_or("")]);
    assert_eq!(code, 2);
    assert!(err.trim().ends_with("line 3, column 2 (gy): \"oops\" is not a number (decimal point '.')"), "{err}");
    let _ = std::fs::remove_file(&p);
}

/// `--help` on every command lists every option with its default; `--version` and
/// `help` work; a negative dip is a value, in both spellings.
#[test]
fn help_version_and_negative_values() {
    let options: [(&str, &[&str]); 5] = [
        (
            "profile",
            &["--dip", "--lat", "--lon", "--date", "--height", "--dwell", "--move-rate", "--optimize", "--stations", "--rolls", "--format"],
        ),
        ("calibrate", &["--dip", "--g", "--h", "--g-axes", "--h-axes", "--format", "--corrected", "--meta", "--temp-order", "--temp-ref"]),
        (
            "simulate",
            &[
                "--dip",
                "--profile",
                "--seed",
                "--noise-g",
                "--noise-h",
                "--repeats",
                "--temps",
                "--cooling",
                "--tempco",
                "--temp-ref",
                "--out",
                "--truth",
            ],
        ),
        ("accuracy", &["--dip", "--runs", "--noise-g", "--noise-h", "--format"]),
        (
            "acquire",
            &["--port", "--baud", "--input", "--profile", "--dip", "--session", "--columns", "--prefix", "--window", "--noise-g", "--rate"],
        ),
    ];
    for (cmd, flags) in options {
        let (code, out, err) = drillcal(&[cmd, "--help"]);
        assert_eq!(code, 0, "{cmd} --help: {err}");
        for f in flags {
            assert!(out.contains(&format!("{f} ")), "{cmd} --help lacks {f}:\n{out}");
        }
        // every option with a value states its default, but for those that have none
        let no_default = [
            "--dip <",
            "--lat <",
            "--lon <",
            "--out <",
            "--truth <",
            "--corrected <",
            "--meta <",
            "--temps <",
            "--cooling <",
            "--reference-error <",
            "--monte-carlo <",
            // acquire: one source of two, and what the session is
            "--port <",
            "--input <",
            "--profile <dual|common|optimized|adaptive|handheld|LIST.csv>",
            "--session <",
        ];
        // an option with its help, on one line or (clap's long layout) on the lines below it
        let mut entries: Vec<String> = Vec::new();
        for line in out.lines().map(str::trim_start) {
            match entries.last_mut() {
                _ if line.starts_with('-') => entries.push(line.to_string()),
                Some(e) if !line.is_empty() => e.push_str(&format!(" {line}")),
                _ => {}
            }
        }
        for e in entries.iter().filter(|e| e.starts_with("--") && e.split_whitespace().nth(1).is_some_and(|w| w.starts_with('<'))) {
            assert!(e.contains("[default: ") || no_default.iter().any(|p| e.starts_with(p)), "{cmd}: no default in {e:?}");
        }
        let (code, help, _) = drillcal(&["help", cmd]);
        assert_eq!((code, help.lines().next()), (0, out.lines().next()), "drillcal help {cmd}");
    }
    let (_, out, _) = drillcal(&["profile", "--help"]);
    assert!(out.contains("[default: 30]") && out.contains("[default: 10]") && out.contains("[default: table]"), "{out}");
    let (code, out, _) = drillcal(&["--version"]);
    assert_eq!(code, 0);
    assert!(out.starts_with(&format!("drillcal {} (", env!("CARGO_PKG_VERSION"))), "{out}");
    for args in [&["profile", "--dip", "-35", "--format", "json"][..], &["profile", "--dip=-35", "--format", "json"]] {
        assert_eq!(json(args)["dip_deg"], -35.0, "{args:?}");
    }
    let v = json(&["profile", "--lat", "-33.9", "--lon", "18.4", "--date", "2026-06-01", "--format", "json"]);
    assert!(v["dip_deg"].as_f64().expect("dip") < -50.0, "Cape Town dip {}", v["dip_deg"]);
    let (code, out, _) = drillcal(&["completions", "bash"]);
    assert_eq!(code, 0);
    assert!(out.contains("drillcal") && out.contains("calibrate"), "completions");
}

/// The CLI renders the core's warnings in its own words: the flag that fixes them.
#[test]
fn warnings_name_the_flag() {
    let dir = std::env::temp_dir().join(format!("drillcal-cli-w-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let csv = dir.join("s.csv");
    let (code, _, err) = drillcal(&[
        "simulate",
        "--dip",
        "73",
        "--profile",
        "dual",
        "--seed",
        "8",
        "--noise-g",
        "0",
        "--noise-h",
        "0",
        "--out",
        csv.to_str().unwrap_or(""),
    ]);
    assert_eq!(code, 0, "{err}");
    // a specific-force accelerometer: every gravity column negated
    let text = std::fs::read_to_string(&csv).expect("csv");
    let flipped: String = text
        .lines()
        .map(|l| {
            let f: Vec<String> = l
                .split(',')
                .enumerate()
                .map(|(i, x)| {
                    if (3..6).contains(&i) && !l.starts_with(['#', 'a']) {
                        format!("{}", -x.parse::<f64>().unwrap_or(0.0))
                    } else {
                        x.to_string()
                    }
                })
                .collect();
            f.join(",") + "\n"
        })
        .collect();
    std::fs::write(&csv, flipped).expect("write");
    let (code, table, _) = drillcal(&["calibrate", csv.to_str().unwrap_or(""), "--dip", "73"]);
    assert_eq!(code, 0);
    assert!(table.contains("accelerometer: the triad is mirrored (left-handed)") && table.contains("use --g-axes=-X-Y-Z"), "{table}");
    let v = json(&["calibrate", csv.to_str().unwrap_or(""), "--dip", "73", "--format", "json"]);
    let w = v["warnings"].as_array().expect("warnings").iter().find(|w| w["code"] == "mirrored").expect("mirrored");
    assert_eq!((w["sensor"].as_str(), w["mapping"].as_str()), (Some("accelerometer"), Some("-X-Y-Z")));
    assert!(!w["message"].as_str().unwrap_or("--").contains("--"), "the core's message names no flag: {w}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The table of a temperature calibration prints the polynomials: the order and why, one
/// row per parameter with p_0 … p_k each ± its standard error, and the same figures as the
/// JSON (4 significant digits).
#[test]
fn calibrate_table_shows_the_temperature_polynomials() {
    let dir = std::env::temp_dir().join(format!("drillcal-cli-temp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let csv = dir.join("oven.csv");
    let csv = csv.to_str().expect("path");
    let (code, _, err) = drillcal(&["simulate", "--dip", "73", "--seed", "1", "--temps", "25,60,95,130,165", "--out", csv]);
    assert_eq!(code, 0, "{err}");
    let (code, table, err) = drillcal(&["calibrate", csv, "--dip", "73", "--temp-order", "2"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&["calibrate", csv, "--dip", "73", "--temp-order", "2", "--format", "json"]);
    assert_eq!(table.matches("  temperature: 25.0–165.0 °C, T_ref 25 °C; order 2 as requested").count(), 2, "{table}");
    for sensor in ["accelerometer", "magnetometer"] {
        let t = &v[sensor]["temperature"];
        let c = t["coefficients"]["m_zz"].as_array().expect("m_zz");
        let e = t["std_err"]["m_zz"].as_array().expect("m_zz se");
        let row = format!(
            "  m_zz  {:>22}{:>22}{:>22}",
            format!("{:+.3e} ± {:.1e}", c[0].as_f64().expect("p0"), e[0].as_f64().expect("se0")),
            format!("{:+.3e} ± {:.1e}", c[1].as_f64().expect("p1"), e[1].as_f64().expect("se1")),
            format!("{:+.3e} ± {:.1e}", c[2].as_f64().expect("p2"), e[2].as_f64().expect("se2"))
        );
        assert!(table.contains(&row), "{sensor}: {row:?} not in\n{table}");
    }
    assert_eq!(
        table.matches("set-points fitted alone: 25.0 °C (12 rows), 60.0 °C (12 rows)").count(),
        2,
        "the common profile: 12 rows each"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// WITSML end to end: apply writes a trajectory that uncertainty reads (and writes one that
/// reads back to the same positions); a bad file is refused naming the element.
#[test]
fn witsml_from_apply_to_uncertainty() {
    let dir = std::env::temp_dir().join(format!("drillcal-witsml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let p = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let run = |args: &[&str]| {
        let (code, out, err) = drillcal(args);
        assert_eq!(code, 0, "{args:?}: {err}");
        out
    };
    run(&["simulate", "--dip", "73", "--profile", "dual", "--seed", "7", "--out", &p("cal-run.csv")]);
    std::fs::write(p("cal.json"), run(&["calibrate", &p("cal-run.csv"), "--dip", "73", "--h", "51000", "--format", "json"]))
        .expect("write");
    run(&["simulate", "--dip", "73", "--seed", "7", "--survey", "--shots", "12", "--axial", "800", "--out", &p("survey.csv")]);
    let place = ["--lat", "60", "--lon", "5", "--date", "2025-06-01"];
    let xml = run(&[&["apply", &p("cal.json"), &p("survey.csv"), "--correct", "axial", "--format", "witsml"][..], &place].concat());
    assert!(xml.contains("<aziRef>true north</aziRef>") && xml.contains("<axialMagInterferenceCorUsed>true"), "{xml}");
    assert_eq!(xml.matches("<trajectoryStation ").count(), 12);
    std::fs::write(p("apply.xml"), &xml).expect("write");
    let csv = run(&["uncertainty", &p("apply.xml"), "--format", "csv"]);
    let out = run(&["uncertainty", &p("apply.xml"), "--format", "witsml"]);
    assert!(out.contains("<iscwsaToolErrorModel>ISCWSA MWD Rev5</iscwsaToolErrorModel>"));
    std::fs::write(p("unc.xml"), &out).expect("write");
    assert_eq!(run(&["uncertainty", &p("unc.xml"), "--format", "csv"]), csv);
    // without the place the azimuths stay magnetic, and say so
    let magnetic = run(&["apply", &p("cal.json"), &p("survey.csv"), "--format", "witsml"]);
    assert!(magnetic.contains("<aziRef>magnetic north</aziRef>") && !magnetic.contains("magDeclUsed"));
    std::fs::write(p("bad.xml"), xml.replacen("<md uom=\"m\">", "<md uom=\"yd\">", 1)).expect("write");
    let (code, out, err) = drillcal(&["uncertainty", &p("bad.xml")]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(err.contains("trajectoryStation 1, md") && err.contains("\"yd\""), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
