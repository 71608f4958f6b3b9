//! Live acquisition end to end (SPEC §12): a simulated module carried through the dual
//! profile at 20 Hz, with turns between the stations and one dwell in a wrong orientation,
//! read by the session from chunks split anywhere, from stdin and from a pseudo-terminal
//! (`drillcal acquire`); the stations against the truth, the raw log's replay, the
//! export against `drillcal calibrate`, bad input of every kind.
#![cfg(not(target_arch = "wasm32"))]

use drillcal::base::geometry::Orientation;
use drillcal::live::{Event, ProfileChoice, Session, SessionOptions};
use drillcal::simulate::stream::{stream, Stream, StreamOptions};

const DIP: f64 = 73.0;

fn dual() -> Vec<Orientation> {
    ProfileChoice::Dual.orientations(DIP).unwrap().unwrap()
}

/// The dual profile's stream, seed 3, the 13th station first set wrong.
fn dual_stream() -> Stream {
    let o = StreamOptions { dip_deg: DIP, seed: 3, wrong_every: Some(13), ..Default::default() };
    stream(&o, &dual()).unwrap()
}

/// The session of `bytes` pushed in chunks of `chunk` bytes.
fn session_of(bytes: &[u8], chunk: usize) -> (Session, Vec<Event>) {
    live_session::pushed(ProfileChoice::Dual, DIP, bytes, chunk)
}

#[path = "common/live_session.rs"]
mod live_session;

#[test]
fn the_dual_profile_stream_gives_its_24_stations_near_the_truth() {
    let st = dual_stream();
    let (s, events) = session_of(st.text.as_bytes(), 37);
    let stations = s.stations();
    assert_eq!(stations.len(), 24);
    let wrong: Vec<&String> =
        events.iter().filter_map(|e| if let Event::WrongOrientation { message, .. } = e { Some(message) } else { None }).collect();
    assert_eq!(wrong.len(), 1, "{wrong:?}");
    assert_eq!(wrong[0], "expected ai 0 am 107 ao 0; the module reads about ai 0 am 155 ao 355");
    let sigma = 1e-3;
    let mut worst: f64 = 0.0;
    for (k, (station, o)) in stations.iter().zip(dual()).enumerate() {
        assert_eq!((station.ai, station.am, station.ao), (o.alpha_i_deg, o.alpha_m_deg, o.alpha_o_deg), "station {k}");
        let (g, h) = st.truth_at(&o, DIP);
        let limit = sigma / (station.count as f64).sqrt();
        for a in 0..3 {
            worst = worst.max((station.g[a] - g[a]).abs() / limit).max((station.h[a] - h[a]).abs() / limit);
        }
        assert!(station.count >= 39, "station {k}: {} readings", station.count);
    }
    assert!(worst < 5.0, "worst deviation {worst:.2} σ/√n");
    println!("worst deviation {worst:.2} σ/√n");
    assert!(events.iter().any(|e| matches!(e, Event::Done { .. })));
    let live = s.calibration().expect("calibrated");
    assert_eq!(live.stations, 24);
    assert!(events.iter().filter(|e| matches!(e, Event::Calibrated { .. })).count() >= 10);
    assert!(live.flagged.is_empty(), "{:?}", live.flagged);
}

#[test]
fn chunks_of_any_size_and_a_replay_give_the_same_session() {
    let st = dual_stream();
    let (a, _) = session_of(st.text.as_bytes(), 4096);
    let (b, _) = session_of(st.text.as_bytes(), 1);
    assert_eq!(a.export_csv(), b.export_csv());
    assert_eq!(a.raw_log(), st.text.as_bytes());
    let (c, _) = session_of(a.raw_log(), 333);
    assert_eq!(c.export_csv(), a.export_csv());
}

#[test]
fn the_export_calibrates_to_the_live_result() {
    let st = dual_stream();
    let (s, _) = session_of(st.text.as_bytes(), 500);
    let csv = s.export_csv();
    let o = drillcal::live::calibration::options(DIP, 1.0, 1.0);
    let from_file = drillcal::calibrate::calibrate_csv(&csv, &o).unwrap();
    let live = s.calibration().unwrap();
    let from = drillcal::live::calibration::live(&from_file, live.target, 24);
    assert_eq!(&from, live);
    let again = drillcal::calibrate::calibrate(&drillcal::live::calibration::samples(s.stations()), &o).unwrap();
    assert_eq!(serde_json::to_string(&again.accelerometer).unwrap(), serde_json::to_string(&from_file.accelerometer).unwrap());
    assert_eq!(serde_json::to_string(&again.magnetometer).unwrap(), serde_json::to_string(&from_file.magnetometer).unwrap());
}

#[path = "common/acquire_cli.rs"]
mod acquire_cli;

mod cli {
    use super::*;
    use std::process::Command;

    fn dir(name: &str) -> std::path::PathBuf {
        acquire_cli::dir("acquire", name)
    }

    fn acquire(source: &[&str], session: &std::path::Path) -> Command {
        acquire_cli::acquire("dual", source, session)
    }

    /// The session through standard input, in `d` → (stdout, session CSV, raw log).
    fn through_stdin(bytes: &[u8], d: &std::path::Path) -> (String, String, Vec<u8>) {
        let (out, csv) = acquire_cli::through_stdin("dual", bytes, &d.join("stdin.csv"));
        (out, csv, std::fs::read(d.join("stdin.csv.raw")).unwrap())
    }

    /// The session through a pseudo-terminal pair, in `d` → (stdout, session CSV, raw log).
    fn through_pty(bytes: &[u8], d: &std::path::Path) -> (String, String, Vec<u8>) {
        let (out, csv) = acquire_cli::through_pty("dual", bytes, &d.join("pty.csv"));
        (out, csv, std::fs::read(d.join("pty.csv.raw")).unwrap())
    }

    #[test]
    fn a_pseudo_terminal_and_stdin_give_the_same_session_and_calibrate_reads_it() {
        let st = dual_stream();
        let d = dir("pty");
        let (out_stdin, session_stdin, raw_stdin) = through_stdin(st.text.as_bytes(), &d);
        let (out_pty, session_pty, raw_pty) = through_pty(st.text.as_bytes(), &d);
        assert_eq!(session_stdin, session_pty, "the same session both ways");
        assert_eq!(session_stdin.lines().count(), 25);
        for out in [&out_stdin, &out_pty] {
            assert_eq!(out.lines().filter(|l| l.starts_with("station ")).count(), 24, "{out}");
            assert!(out.contains("not taken: expected ai 0 am 107 ao 0; the module reads about ai 0 am 155"), "{out}");
            assert!(out.contains("done: all 24 stations taken"), "{out}");
        }
        // what was read is a prefix of the stream, byte for byte, and replays to the same session
        for raw in [&raw_stdin, &raw_pty] {
            assert!(st.text.as_bytes().starts_with(raw) && raw.len() > st.text.len() / 2);
            std::fs::write(d.join("replay.raw"), raw).unwrap();
            let replay = d.join("replay.raw").to_string_lossy().into_owned();
            let out = acquire(&["--input", &replay], &d.join("replay.csv")).output().unwrap();
            assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
            assert_eq!(std::fs::read_to_string(d.join("replay.csv")).unwrap(), session_stdin);
        }
        // calibrate on the session CSV gives the live calibration's result
        let (s, _) = session_of(st.text.as_bytes(), 700);
        let live = s.calibration().unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_drillcal"))
            .args(["calibrate", "--dip", "73", "--format", "json"])
            .arg(d.join("stdin.csv"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(r["verdict"]["status"], live.verdict.as_str());
        let mut worst: f64 = 0.0;
        for t in ["accelerometer", "magnetometer"] {
            for name in drillcal::base::params::SF_NAMES {
                worst = worst.max(r[t]["std_err"][name].as_f64().unwrap());
            }
        }
        // exactly: the JSON's floats read back to the f64 written (serde_json's float_roundtrip)
        let same = |a: f64, b: f64| a == b;
        assert!(same(worst, live.worst_sigma), "calibrate {worst} and the live calibration {}", live.worst_sigma);
        assert!(same(r["accelerometer"]["residual_rms"].as_f64().unwrap(), live.residual_rms_g));
        assert!(same(r["magnetometer"]["residual_rms"].as_f64().unwrap(), live.residual_rms_h));
        assert_eq!(r["excluded_rows"].as_array().map_or(0, Vec::len), live.flagged.len());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn adaptive_mode_takes_its_candidates_and_target_from_the_command_line() {
        let d = dir("adaptive-flags");
        let run = |extra: &[&str]| {
            let mut c = acquire_cli::acquire("adaptive", &["--input", "-"], &d.join("s.csv"));
            let out = c.args(extra).stdin(std::process::Stdio::null()).output().unwrap();
            (out.status.success(), String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr))
        };
        let list = d.join("candidates.csv");
        std::fs::write(&list, "ai,am,ao\n0,90,0\n90,90,0\n0,0,0\n").unwrap();
        let list = list.to_string_lossy().into_owned();
        for ok in [&["--candidates", "grid15", "--target", "1e-4"][..], &["--candidates", "profiles"], &["--candidates", &list]] {
            let (success, out) = run(ok);
            assert!(success && out.contains("done: the stream ended"), "{ok:?}: {out}");
        }
        for (bad, says) in [
            (&["--target", "-1"][..], "--target"),
            (&["--target", "0"], "--target"),
            (&["--candidates", "grid5"], "--candidates"),
            (&["--candidates", "missing.csv"], "--candidates missing.csv"),
        ] {
            let (success, out) = run(bad);
            assert!(!success && out.contains(says), "{bad:?}: {out}");
        }
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_port_that_hangs_up_mid_session_keeps_what_was_taken() {
        let st = dual_stream();
        let half = &st.text.as_bytes()[..st.text.len() / 2 + 17]; // cut mid-line too
        let d = dir("hangup");
        let (out, session, raw) = through_pty(half, &d);
        let taken = out.lines().filter(|l| l.starts_with("station ")).count();
        assert!((8..20).contains(&taken), "{out}");
        assert_eq!(session.lines().count(), taken + 1, "every station taken is in the session");
        assert_eq!(raw, half, "the raw log holds every byte read");
        assert!(out.contains("refused: the stream stopped in the middle of this line"), "{out}");
        assert!(out.contains(&format!("done: the stream ended after {taken} of 24 stations")), "{out}");
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn adaptive_mode_asks_as_it_goes_and_stops_by_itself() {
    use drillcal::simulate::stream::{Operator, HEADER};
    let o = StreamOptions { dip_deg: DIP, seed: 5, ..Default::default() };
    let mut op = Operator::new(&o).unwrap();
    let mut s = Session::new(SessionOptions::new(ProfileChoice::Adaptive, DIP)).unwrap();
    s.push(HEADER.as_bytes(), None);
    let mut asked = 0;
    while let Some(next) = s.snapshot().next {
        asked += 1;
        assert!(asked <= 30, "adaptive mode did not stop");
        println!("{}", next.words);
        op.set(&Orientation::new(next.ai, next.am, next.ao));
        for e in s.push(op.take_text().as_bytes(), None) {
            if let Event::Done { message } = &e {
                assert!(!message.contains("stopped"), "{message}");
            }
        }
    }
    assert!(s.done());
    let n = s.stations().len();
    let live = s.calibration().unwrap();
    println!("adaptive: {n} stations, worst σ {:.3e}, target {:.3e}", live.worst_sigma, live.target);
    assert!((9..24).contains(&n), "{n} stations");
}

/// The page's path (tests/web_acquire.rs runs it through the binding in a browser): the
/// demo stream from the page's options, a retake of a finished session.
#[test]
fn the_demo_stream_and_a_retake() {
    let o = serde_json::json!({"profile": "common", "dip_deg": 73, "seed": 2, "wrong_every": 5});
    let text = drillcal::live::options::demo_stream(&o).unwrap().text;
    let mut s = Session::new(SessionOptions::from_data(&o).unwrap()).unwrap();
    let mut kinds = vec![];
    for c in text.as_bytes().chunks(333) {
        kinds.extend(s.push(c, None));
    }
    assert_eq!(s.stations().len(), 12);
    assert!(s.done());
    assert_eq!(kinds.iter().filter(|e| matches!(e, Event::WrongOrientation { .. })).count(), 2);
    assert_eq!(s.export_csv().lines().count(), 13);
    assert!(text.as_bytes().starts_with(s.raw_log()));
    let snap = s.retake(3).unwrap();
    let next = snap.next.unwrap();
    assert_eq!((next.ai, next.am, snap.stations.len(), snap.done), (225.0, 98.5, 11, false));
    assert!(s.retake(40).is_err());
}

#[test]
fn bad_lines_of_every_kind_are_counted_and_named_and_nothing_is_lost() {
    let st = dual_stream();
    let mut lines: Vec<&str> = st.text.lines().collect();
    // inside dwells and turns alike: garbage, too few and too many fields, a non-numeric field
    let bad = ["\u{1}\u{2}garbage\u{7f}", "1.0,0.5,0.2", "1,2,3,4,5,6,7,8", "3.5,0.1,abc,0.9,0.3,0.1,0.9"];
    for (k, b) in bad.iter().enumerate() {
        lines.insert(200 + 700 * k, b);
    }
    let mut text = lines.join("\n").into_bytes();
    text.splice(500..500, [0xff, 0xfe, b'\n']); // bytes that are no text
    text.extend_from_slice(b"\n1.5,0.2"); // the stream stops mid-line
    let (s, events) = session_of(&text, 101);
    let refused: Vec<(usize, &String)> =
        events.iter().filter_map(|e| if let Event::Refused(r) = e { Some((r.line, &r.message)) } else { None }).collect();
    assert_eq!(refused.len(), 6, "{refused:?}");
    assert_eq!(s.snapshot().lines.refused, 6);
    let words: Vec<&str> = refused.iter().map(|r| r.1.as_str()).collect();
    assert_eq!(words.iter().filter(|w| w.contains("garbage")).count(), 2, "{words:?}");
    assert!(words.iter().any(|w| w.starts_with("3 fields")) && words.iter().any(|w| w.starts_with("8 fields")), "{words:?}");
    assert!(words.iter().any(|w| w.contains("\"abc\" is not a number")), "{words:?}");
    assert!(words.last().is_some_and(|w| w.contains("stopped in the middle")));
    assert_eq!(s.stations().len(), 24, "no station lost to a bad line");
}

/// Readings and refusals cross to the page as the acquisition gave them, in the shape the
/// page reads: `{kind: "reading", t, g_norm, h_norm, rest}`, `{kind: "refused", line, message}`.
#[test]
fn events_keep_their_shape() {
    use drillcal::acquire::{Refusal, Trace};
    let r = serde_json::to_value(Event::Reading(Trace { t: 1.5, g_norm: 1.0, h_norm: 0.5, rest: true })).unwrap();
    assert_eq!(r, serde_json::json!({"kind": "reading", "t": 1.5, "g_norm": 1.0, "h_norm": 0.5, "rest": true}));
    let f = serde_json::to_value(Event::Refused(Refusal { line: 7, message: "3 fields".into() })).unwrap();
    assert_eq!(f, serde_json::json!({"kind": "refused", "line": 7, "message": "3 fields"}));
}
