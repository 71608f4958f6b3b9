//! The paper's printed figures and its Table 1 as corrected in docs/MODEL.md §4.2, reproduced by the profile code.
//! Runs natively and, through wasm-bindgen-test, in headless Chromium.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::geometry::wrap_deg;
use drillcal::profile::{dilution_sweep, Profile, Timing};

fn profile(dip: f64) -> Profile {
    Profile::new(dip, &Timing::default()).expect("valid dip")
}

/// Paper, footnotes 4, 8, 9, 10 (docs/MODEL.md §4.2): group maxima to the printed digit.
#[test]
fn dilution_figures_to_the_printed_digit() {
    let cases =
        [(73.0, ["2.2", "4.4", "1.1", "1.1"]), (61.0 + 50.0 / 60.0, ["5.9", "11.8", "3.0", "3.0"]), (45.0, ["14.6", "29.3", "7.6", "7.6"])];
    for (dip, want) in cases {
        let g = profile(dip).dilution_pct_max;
        let got = [g.scale, g.misalignment, g.bias, g.alignment].map(|x| format!("{x:.1}"));
        assert_eq!(got, want, "dip {dip}");
    }
}

/// The corrected Table 1 at δ = 73°: α_I / α_M,G → α_M,H → common, exact to 1e-9°.
#[test]
fn table1_at_73() {
    // (name, α_I or None for "−", α_M,G, α_M,H, common); b_z's printed 180° is 0° mod its 180° period
    let rows: [(&str, Option<f64>, f64, f64, f64); 12] = [
        ("m_xx", Some(0.0), 90.0, 107.0, 98.5),
        ("m_xy", Some(45.0), 90.0, 107.0, 98.5),
        ("m_xz", Some(0.0), 45.0, 62.0, 53.5),
        ("m_yy", Some(90.0), 90.0, 107.0, 98.5),
        ("m_yz", Some(90.0), 45.0, 62.0, 53.5),
        ("m_zz", None, 0.0, 17.0, 8.5),
        ("b_x", Some(0.0), 90.0, 107.0, 98.5),
        ("b_y", Some(90.0), 90.0, 107.0, 98.5),
        ("b_z", None, 0.0, 17.0, 8.5),
        ("phi", Some(90.0), 90.0, 107.0, 98.5),
        ("theta", Some(0.0), 90.0, 107.0, 98.5),
        ("psi", None, 90.0, 107.0, 98.5),
    ];
    let p = profile(73.0);
    for (q, (name, ai, g, h, c)) in p.parameters.iter().zip(rows) {
        assert_eq!(q.name, name);
        assert_eq!(q.roll_invariant, ai.is_none(), "{name} roll invariance");
        if let Some(ai) = ai {
            assert!((q.alpha_i_deg - ai).abs() < 1e-9, "{name} α_I {}", q.alpha_i_deg);
        }
        for (got, want, what) in [(q.alpha_m_g_deg, g, "G"), (q.alpha_m_h_deg, h, "H"), (q.alpha_m_common_deg, c, "common")] {
            assert!((got - want).abs() < 1e-9, "{name} α_M,{what} = {got}, want {want}");
        }
        assert!(!q.tie);
    }
    // the three entries that differ from the print carry a note
    let noted: Vec<&str> = p.parameters.iter().filter(|q| q.table1_note.is_some()).map(|q| q.name).collect();
    assert_eq!(noted, ["m_yz", "m_zz", "b_x"]);
}

/// Closed forms of docs/MODEL.md §4.2 with Δ = |wrap_P(α_M,H − α_M,G)|/2.
fn closed_form_dilution(name: &str, delta_deg: f64) -> f64 {
    let d = delta_deg.to_radians();
    100.0
        * match name {
            "m_xx" | "m_yy" | "m_zz" | "m_xy" => d.sin().powi(2),
            "m_xz" | "m_yz" => 1.0 - (2.0 * d).cos(),
            _ => 1.0 - d.cos(),
        }
}

/// Numeric crossover = periodic midpoint within 0.1°, closed-form dilution within
/// 0.01 pp, for every parameter at every dip from −90° to 90° in 1° steps; ties exactly
/// where the peaks are half a period apart.
#[test]
fn crossover_and_closed_forms_over_all_dips() {
    for i in -90i32..=90 {
        let dip = i as f64;
        let p = profile(dip);
        for q in &p.parameters {
            let gap = wrap_deg(q.alpha_m_crossover_deg - q.alpha_m_common_deg, q.period_deg / 2.0).abs();
            assert!(gap < 0.1, "dip {dip} {}: crossover {} vs midpoint {}", q.name, q.alpha_m_crossover_deg, q.alpha_m_common_deg);
            let delta = wrap_deg(q.alpha_m_h_deg - q.alpha_m_g_deg, q.period_deg).abs() / 2.0;
            let cf = closed_form_dilution(q.name, delta);
            assert!((q.dilution_pct - cf).abs() < 0.01, "dip {dip} {}: {} vs closed form {cf}", q.name, q.dilution_pct);
            let expect_tie = match q.name {
                "m_xz" | "m_yz" => i.abs() == 45,
                _ => i == 0,
            };
            assert_eq!(q.tie, expect_tie, "dip {dip} {} tie", q.name);
        }
    }
}

/// The magnetometer optimum is the accelerometer's shifted by 90° − δ (mod the period).
#[test]
fn magnetometer_optimum_is_shifted_by_90_minus_dip() {
    for i in (-90i32..=90).step_by(7) {
        let dip = i as f64;
        for q in profile(dip).parameters {
            let shift = wrap_deg(q.alpha_m_h_deg - q.alpha_m_g_deg - (90.0 - dip), q.period_deg);
            assert!(shift.abs() < 1e-6, "dip {dip} {}: {shift}", q.name);
        }
    }
}

/// The profiles (docs/MODEL.md §4.3): 24 dual and 12 common orientations at 73°, every one within
/// the table's reach, and the common list at the common angles.
#[test]
fn orientation_lists_at_73() {
    let p = profile(73.0);
    assert_eq!((p.times.dual_count, p.times.common_count), (24, 12));
    let ams: Vec<f64> = p.profiles.common.iter().map(|s| s.alpha_m_deg).collect();
    for am in &ams {
        assert!([98.5, 53.5, 8.5, 188.5].iter().any(|c| (c - am).abs() < 1e-9), "common α_M {am}");
    }
    // time: 30 s dwell each plus moves at 10 °/s; common takes well under the dual
    assert!(p.times.common_s < 0.55 * p.times.dual_s);
    assert!((p.times.dual_s - 24.0 * 30.0) > 0.0 && (p.times.common_s - 12.0 * 30.0) > 0.0);
    let t = Timing { dwell_s: 10.0, move_rate_deg_s: 1e9, ..Default::default() };
    let total = t.stations_s(&p.profiles.common);
    assert!((total - 120.0).abs() < 1e-5, "{total}");
}

/// The sweep's group maxima are the single-dip figures and peak at ±45°.
#[test]
fn sweep_matches_profiles() {
    let s = dilution_sweep(181).expect("sweep");
    assert_eq!(s.dip_deg.len(), 181);
    for (i, d) in s.dip_deg.iter().enumerate().step_by(15) {
        let g = profile(*d).dilution_pct_max;
        assert!((s.scale[i] - g.scale).abs() < 1e-12 && (s.bias[i] - g.bias).abs() < 1e-12);
    }
    let at = |d: f64| s.dip_deg.iter().position(|x| (x - d).abs() < 1e-9).expect("dip on grid");
    assert_eq!(format!("{:.1}", s.misalignment[at(45.0)]), "29.3");
    assert_eq!(format!("{:.1}", s.misalignment[at(-45.0)]), "29.3");
}

#[test]
fn bad_dips_are_errors() {
    for d in [91.0, -90.5, f64::NAN, f64::INFINITY] {
        let e = Profile::new(d, &Timing::default()).expect_err("out of range");
        assert!(e.to_string().starts_with("dip:"), "{e}");
    }
    let e = Profile::new(73.0, &Timing { dwell_s: 30.0, move_rate_deg_s: 0.0, ..Default::default() }).expect_err("zero rate");
    assert!(e.to_string().contains("move rate"), "{e}");
}

/// The better pairing's worst dilution is 0 at δ = 0° and ±90° and peaks at ±45°
/// at the paper's 14.6 / 29.3 / 7.6 %; it follows the closed forms with
/// Δ = min(|δ|, 90° − |δ|)/2 (sin²Δ, 1 − cos 2Δ, 1 − cos Δ) within 0.01 pp at every dip.
#[test]
fn better_pairing_over_all_dips() {
    for i in -90i32..=90 {
        let d = i as f64;
        let p = profile(d);
        let g = p.dilution_paired_pct_max;
        let delta = (d.abs().min(90.0 - d.abs()) / 2.0).to_radians();
        let want = [delta.sin().powi(2), 1.0 - (2.0 * delta).cos(), 1.0 - delta.cos(), 1.0 - delta.cos()].map(|x| 100.0 * x);
        let got = [g.scale, g.misalignment, g.bias, g.alignment];
        for k in 0..4 {
            assert!((got[k] - want[k]).abs() < 0.01, "dip {d}: group {k} {} vs {}", got[k], want[k]);
        }
        let expect = if i.abs() < 45 { drillcal::profile::Pairing::CrossAxis } else { drillcal::profile::Pairing::SameAxis };
        assert_eq!(p.pairing, expect, "dip {d}");
        if i.abs() == 45 {
            assert_eq!([g.scale, g.misalignment, g.bias].map(|x| format!("{x:.1}")), ["14.6", "29.3", "7.6"]);
        }
        if i == 0 || i.abs() == 90 {
            assert!(got.iter().all(|x| x.abs() < 1e-9), "dip {d}: {got:?}");
        }
        // the paired fields of the paper's pairing reproduce its midpoint dilution
        if p.pairing == drillcal::profile::Pairing::SameAxis {
            for q in &p.parameters {
                assert!((q.dilution_paired_pct - q.dilution_pct).abs() < 1e-9, "dip {d} {}", q.name);
            }
        }
    }
}
