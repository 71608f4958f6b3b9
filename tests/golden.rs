//! Same answers everywhere: the calibrations of every fixture, the profile at
//! five dips and the accuracy prediction, checked against `tests/data/golden.json` to
//! 1e-12 relative (plus 1e-14 absolute for values at zero), natively and in wasm — so
//! native and wasm agree to 2e-12. Regenerate natively with
//! `DRILLCAL_BLESS=1 cargo test --release --test golden`.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::base::axes::AxisMap;
use drillcal::base::error::Parameter;
use drillcal::calibrate::{calibrate_csv, Options};
use drillcal::profile::{Profile, Timing};
use std::collections::BTreeMap;

/// name, CSV text, dip (NaN: none), axis mappings (g, h).
type Fixture = (&'static str, &'static str, f64, Option<(&'static str, &'static str)>);

const FIXTURES: [Fixture; 5] = [
    ("sim-73-dual", include_str!("data/sim-73-dual.csv"), 73.0, None),
    ("sim-73-common", include_str!("data/sim-73-common.csv"), 73.0, None),
    ("sim-m20-cross", include_str!("data/sim-m20-cross.csv"), -20.0, None),
    ("sap6-BB", include_str!("data/sap6/BB.csv"), f64::NAN, Some(("-Y+Z-X", "+X-Z+Y"))),
    ("sim-73-temps", include_str!("data/sim-73-temps.csv"), 73.0, None),
];

fn values() -> BTreeMap<String, f64> {
    let mut v = BTreeMap::new();
    for (name, text, dip, axes) in FIXTURES {
        // the numerics with every row kept: the same as before gross errors were looked for
        let o = Options {
            dip_deg: if dip.is_nan() { None } else { Some(dip) },
            g_axes: axes.map(|a| AxisMap::parse(a.0, Parameter::GAxes).expect("g-axes")),
            h_axes: axes.map(|a| AxisMap::parse(a.1, Parameter::HAxes).expect("h-axes")),
            outliers: drillcal::calibrate::outliers::OutlierMode::Keep,
            ..Default::default()
        };
        let r = calibrate_csv(text, &o).expect("fixture calibrates");
        for (s, t) in [("g", &r.accelerometer), ("h", &r.magnetometer)] {
            let t = t.as_ref().expect("triad");
            for (k, x) in t.cal.params().iter().enumerate() {
                v.insert(format!("{name}/{s}/p{k:02}"), *x);
            }
            for (k, x) in &t.std_err {
                v.insert(format!("{name}/{s}/se/{k}"), x.unwrap_or(-1.0));
            }
            v.insert(format!("{name}/{s}/rms"), t.residual_rms);
            v.insert(format!("{name}/{s}/noise"), t.noise_estimate);
        }
        v.insert(format!("{name}/dip_mean"), r.quality.dip_mean_deg.unwrap_or(-1.0));
        v.insert(format!("{name}/dip_std"), r.quality.dip_std_deg.unwrap_or(-1.0));
        for (s, t) in [("g", &r.accelerometer), ("h", &r.magnetometer)] {
            let Some(tp) = t.as_ref().and_then(|t| t.temperature.as_ref()) else { continue };
            for (k, c) in &tp.coefficients {
                for (j, x) in c.iter().enumerate() {
                    v.insert(format!("{name}/{s}/temp/{k}/{j}"), *x);
                    v.insert(format!("{name}/{s}/temp/{k}/{j}/se"), tp.std_err[k][j].unwrap_or(-1.0));
                }
            }
        }
        // and as calibrated by default: suspected gross errors left out
        let r = calibrate_csv(text, &Options { outliers: Default::default(), ..o }).expect("fixture calibrates");
        v.insert(format!("{name}/default/rows_used"), r.rows_used as f64);
        // the verdict: 0 pass, 1 review, 2 fail, and how many reasons
        v.insert(format!("{name}/default/verdict"), r.verdict.status as u8 as f64);
        v.insert(format!("{name}/default/verdict_reasons"), r.verdict.reasons.len() as f64);
        v.insert(format!("{name}/default/dip_mean"), r.quality.dip_mean_deg.unwrap_or(-1.0));
        for (s, t) in [("g", &r.accelerometer), ("h", &r.magnetometer)] {
            let t = t.as_ref().expect("triad");
            v.insert(format!("{name}/default/{s}/rms"), t.residual_rms);
            v.insert(format!("{name}/default/{s}/se_m_xx"), t.std_err["m_xx"].unwrap_or(-1.0));
        }
    }
    for dip in [73.0, 61.0 + 50.0 / 60.0, 45.0, 0.0, -20.0] {
        let p = Profile::new(dip, &Timing::default()).expect("profile");
        for q in &p.parameters {
            for (k, x) in [
                ("g", q.alpha_m_g_deg),
                ("h", q.alpha_m_h_deg),
                ("c", q.alpha_m_common_deg),
                ("x", q.alpha_m_crossover_deg),
                ("d", q.dilution_pct),
                ("dp", q.dilution_paired_pct),
            ] {
                v.insert(format!("profile/{dip:.4}/{}/{k}", q.name), x);
            }
        }
        v.insert(format!("profile/{dip:.4}/time_common"), p.times.common_s);
    }
    let c = drillcal::design::accuracy::compare(73.0, &Default::default()).expect("accuracy");
    for k in 0..12 {
        v.insert(format!("accuracy/dual/g/{k:02}"), c.dual.std_g[k]);
        v.insert(format!("accuracy/dual/h/{k:02}"), c.dual.std_h[k]);
        v.insert(format!("accuracy/ratio/g/{k:02}"), c.ratio_equal_dwell.g[k]);
    }
    v
}

#[test]
fn same_answers_as_the_golden_file() {
    let got = values();
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("DRILLCAL_BLESS").is_some() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden.json");
        std::fs::write(path, serde_json::to_string_pretty(&got).expect("json") + "\n").expect("write golden");
        return;
    }
    let want: BTreeMap<String, f64> = serde_json::from_str(include_str!("data/golden.json")).expect("golden.json");
    assert_eq!(got.keys().collect::<Vec<_>>(), want.keys().collect::<Vec<_>>(), "the set of values changed: re-bless");
    let mut worst: (f64, &str) = (0.0, "");
    for (k, a) in &got {
        let b = want[k];
        let tol = 1e-12 * a.abs().max(b.abs()) + 1e-14;
        let rel = (a - b).abs() / (a.abs().max(b.abs()) + 1e-300);
        if (a - b).abs() > 0.0 && rel > worst.0 {
            worst = (rel, k);
        }
        assert!((a - b).abs() <= tol, "{k}: {a:e} vs golden {b:e} (rel {rel:.1e})");
    }
    eprintln!("{} values, largest relative difference {:.1e} ({})", got.len(), worst.0, worst.1);
}
