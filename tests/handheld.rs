//! Hand-held mode end to end (SPEC §12, docs/MODEL.md §10.4): a simulated hand-held
//! instrument held still at random attitudes (fixed seed) is read by the session, which
//! names the repeated shots, stops by itself when it has enough (coverage, a pass verdict,
//! every σ at or below the target), and calibrates without table angles to within 4σ of
//! the truth; the export calibrates to the same result, in-process and through
//! `drillcal calibrate`; `drillcal acquire --profile handheld` reads the same stream
//! from standard input and from a pseudo-terminal to the same session.
#![cfg(not(target_arch = "wasm32"))]

use drillcal::base::params::SF_NAMES;
use drillcal::live::{Event, ProfileChoice, Session, SessionOptions};
use drillcal::simulate::stream::{handheld_stream, Stream, StreamOptions};
use drillcal::simulate::TriadTruth;

const DIP: f64 = 73.0;

fn shots(seed: u64) -> Stream {
    handheld_stream(&StreamOptions { dip_deg: DIP, seed, ..Default::default() }, 80).unwrap()
}

fn session_of(bytes: &[u8], chunk: usize) -> (Session, Vec<Event>) {
    live_session::pushed(ProfileChoice::Handheld, DIP, bytes, chunk)
}

#[path = "common/live_session.rs"]
mod live_session;

/// The largest |estimate − truth| / σ over the nine sensor-frame parameters of a triad.
fn worst_z(t: &drillcal::calibrate::TriadReport, truth: &TriadTruth) -> f64 {
    let mut w: f64 = 0.0;
    for (k, name) in SF_NAMES.iter().enumerate() {
        let (est, tru) = if k < 6 { (t.m[*name], truth.m[k]) } else { (t.bias[k - 6], truth.bias[k - 6]) };
        let sigma = t.std_err[*name].expect("σ");
        w = w.max((est - tru).abs() / sigma);
    }
    w
}

#[test]
fn a_hand_held_session_stops_by_itself_when_it_has_enough() {
    let st = shots(4);
    let (s, events) = session_of(st.text.as_bytes(), 97);
    assert!(s.done(), "the session did not say enough");
    let n = s.stations().len();
    let duplicates = events.iter().filter(|e| matches!(e, Event::Duplicate { .. })).count();
    let done: Vec<&String> = events.iter().filter_map(|e| if let Event::Done { message } = e { Some(message) } else { None }).collect();
    assert_eq!(done.len(), 1, "{done:?}");
    assert!(done[0].starts_with(&format!("enough after {n} stations")), "{}", done[0]);
    let snap = s.snapshot();
    let h = snap.handheld.expect("hand-held status");
    assert!(h.enough && h.coverage_met && h.missing.is_empty());
    let live = s.calibration().expect("calibrated");
    assert_eq!(live.verdict, "pass");
    assert!(live.worst_sigma <= live.target);
    let r = drillcal::live::calibration::calibrate_samples(
        &drillcal::live::calibration::samples_without_angles(s.stations()),
        &drillcal::live::calibration::options(DIP, 1.0, 1.0),
    )
    .unwrap();
    assert!(r.steps_run.iter().any(|x| format!("{x:?}").to_lowercase().contains("relative")), "{:?}", r.steps_run);
    let zg = worst_z(r.accelerometer.as_ref().unwrap(), &st.accelerometer);
    let zh = worst_z(r.magnetometer.as_ref().unwrap(), &st.magnetometer);
    let count = |v: &[bool]| v.iter().filter(|x| **x).count();
    println!(
        "hand-held: {n} stations to enough ({duplicates} duplicates named) of {} rests; worst σ {:.3e}, target {:.3e} ({}); \
         coverage g {}/24 h {}/24 rolls {}/8; |estimate − truth| worst {zg:.2} σ (accelerometer), {zh:.2} σ (magnetometer)",
        st.stations.len(),
        live.worst_sigma,
        live.target,
        live.limiting,
        count(&h.g_cells),
        count(&h.h_cells),
        count(&h.rolls)
    );
    assert!(zg < 4.0 && zh < 4.0, "accelerometer {zg:.2} σ, magnetometer {zh:.2} σ from the truth");
    assert!(duplicates >= 1, "the stream repeats a shot every 11 rests");
    let retakes: Vec<&Event> = events.iter().filter(|e| matches!(e, Event::Retake { .. })).collect();
    assert!(retakes.is_empty(), "a clean stream has no gross error: {retakes:?}");
    assert!(n < st.stations.len() - duplicates, "the session stopped before the stream's end");
}

#[test]
fn the_export_calibrates_to_the_live_result_and_a_replay_to_the_same_session() {
    let st = shots(4);
    let (s, _) = session_of(st.text.as_bytes(), 500);
    let csv = s.export_csv();
    assert!(csv.starts_with("gx,gy,gz,hx,hy,hz,count"), "no table angles: {}", &csv[..40]);
    let o = drillcal::live::calibration::options(DIP, 1.0, 1.0);
    let from_file = drillcal::calibrate::calibrate_csv(&csv, &o).unwrap();
    let live = s.calibration().unwrap();
    assert_eq!(&drillcal::live::calibration::live(&from_file, live.target, s.stations().len()), live);
    let (b, _) = session_of(s.raw_log(), 1);
    assert_eq!(b.export_csv(), csv);
}

#[test]
fn a_repeated_shot_is_named_and_not_taken() {
    let st = shots(4);
    let (_, events) = session_of(st.text.as_bytes(), 4096);
    let first = events.iter().find_map(|e| if let Event::Duplicate { of, message } = e { Some((*of, message)) } else { None });
    let (of, message) = first.expect("a duplicate");
    assert!(message.starts_with(&format!("this shot repeats station {} (g ", of + 1)), "{message}");
    assert!(message.ends_with("not taken; turn the instrument to a new direction"), "{message}");
}

#[test]
fn the_guidance_names_an_empty_cell_and_an_attitude() {
    let st = shots(4);
    let mut s = Session::new(SessionOptions::new(ProfileChoice::Handheld, DIP)).unwrap();
    let text = st.text.as_bytes();
    // the first few stations
    let mut k = 0;
    while s.stations().len() < 3 {
        s.push(&text[k..k + 200], None);
        k += 200;
    }
    let h = s.snapshot().handheld.unwrap();
    assert!(!h.enough && !h.coverage_met);
    assert!(h.guidance.starts_with("point the nose"), "{}", h.guidance);
    assert!(h.guidance.contains("— the g cell nose"), "{}", h.guidance);
    assert!(h.guidance.contains("g cells and"), "{}", h.guidance);
    assert!(h.suggest.is_some());
    assert!(h.missing[0].starts_with("coverage: g ") && h.missing[0].contains(" of 24 cells (18 needed), h "), "{:?}", h.missing);
    assert_eq!(h.missing[1], "a calibration: it runs from 18 stations on");
    assert!(s.snapshot().next.is_none(), "no table orientation is asked for");
}

#[path = "common/acquire_cli.rs"]
mod acquire_cli;

mod cli {
    use super::*;
    use std::process::Command;

    fn dir(name: &str) -> std::path::PathBuf {
        acquire_cli::dir("handheld", name)
    }

    fn through_stdin(bytes: &[u8], session: &std::path::Path) -> (String, String) {
        acquire_cli::through_stdin("handheld", bytes, session)
    }

    fn through_pty(bytes: &[u8], session: &std::path::Path) -> (String, String) {
        acquire_cli::through_pty("handheld", bytes, session)
    }

    #[test]
    fn simulate_and_acquire_by_stdin_and_a_pseudo_terminal_give_the_session_calibrate_reads() {
        let d = dir("cli");
        let stream = d.join("stream.csv");
        let out = Command::new(env!("CARGO_BIN_EXE_drillcal"))
            .args(["simulate", "--stream", "--handheld", "--dip", "73", "--seed", "4", "--out"])
            .arg(&stream)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = std::fs::read(&stream).unwrap();
        assert_eq!(text, shots(4).text.as_bytes(), "simulate --stream --handheld is the core's stream");
        let (out_stdin, csv_stdin) = through_stdin(&text, &d.join("stdin.csv"));
        let (out_pty, csv_pty) = through_pty(&text, &d.join("pty.csv"));
        assert_eq!(csv_stdin, csv_pty, "the same session both ways");
        let (s, _) = session_of(&text, 700);
        assert_eq!(csv_stdin, s.export_csv());
        let n = s.stations().len();
        for out in [&out_stdin, &out_pty] {
            assert_eq!(out.lines().filter(|l| l.starts_with("station ")).count(), n, "{out}");
            // the attitude as read, not a table's setting
            assert!(out.lines().filter(|l| l.starts_with("station ")).all(|l| l.contains(": about ai ")), "{out}");
            assert!(out.contains("not taken: this shot repeats station"), "{out}");
            assert!(out.contains("  next: point the nose"), "{out}");
            assert!(out.contains(&format!("done: enough after {n} stations")), "{out}");
        }
        let live = s.calibration().unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_drillcal"))
            .args(["calibrate", "--dip", "73", "--format", "json"])
            .arg(d.join("stdin.csv"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(r["verdict"]["status"], "pass");
        let mut worst: f64 = 0.0;
        for t in ["accelerometer", "magnetometer"] {
            for name in SF_NAMES {
                worst = worst.max(r[t]["std_err"][name].as_f64().unwrap());
            }
        }
        // exactly: the JSON's floats read back to the f64 written (serde_json's float_roundtrip)
        assert_eq!(worst, live.worst_sigma);
        assert!(r["steps_run"].to_string().to_lowercase().contains("relative"), "{}", r["steps_run"]);
        let _ = std::fs::remove_dir_all(&d);
    }
}
