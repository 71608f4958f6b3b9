//! Conformance with ISCWSA's MWD Rev5 example workbooks, wells #1 (m) and #2 (ft): every
//! station's total NEV covariance and each term's contribution at a subset of stations,
//! within ISCWSA's tolerance for its conformance data (|Δ| ≤ 5·10⁻⁵ m² or ≤ 10⁻⁴
//! relative), each well run with the magnitudes of its own model sheet. Also the
//! minimum-curvature TVD against the workbook's column, and the sensor weighting
//! functions against finite differences of inclination and azimuth computed from
//! simulated sensor readings. Natively and in wasm (fixtures by `include_str!`).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::field::well::survey::{self, DepthUnit, HeaderOptions, Survey};
use drillcal::field::well::terms::{Term, Weighting};
use drillcal::field::well::weighting::{weight, At};
use drillcal::field::well::{contributions, uncertainty};
use serde_json::Value;

struct Well {
    name: &'static str,
    header: &'static str,
    survey: &'static str,
    model: &'static str,
    totals: &'static str,
    terms: &'static str,
}

const WELLS: [Well; 2] = [
    Well {
        name: "ISCWSA #1",
        header: include_str!("data/iscwsa/well1/header.json"),
        survey: include_str!("data/iscwsa/well1/survey.csv"),
        model: include_str!("data/iscwsa/well1/model.csv"),
        totals: include_str!("data/iscwsa/well1/totals.csv"),
        terms: include_str!("data/iscwsa/well1/terms.csv"),
    },
    Well {
        name: "ISCWSA #2",
        header: include_str!("data/iscwsa/well2/header.json"),
        survey: include_str!("data/iscwsa/well2/survey.csv"),
        model: include_str!("data/iscwsa/well2/model.csv"),
        totals: include_str!("data/iscwsa/well2/totals.csv"),
        terms: include_str!("data/iscwsa/well2/terms.csv"),
    },
];

/// ISCWSA's conformance tolerance on one covariance element (m²).
fn within(got: f64, want: f64) -> bool {
    let d = (got - want).abs();
    d <= 5e-5 || d <= 1e-4 * want.abs()
}

fn rows(text: &str) -> Vec<Vec<String>> {
    text.lines().skip(1).filter(|l| !l.trim().is_empty()).map(|l| l.split(',').map(|c| c.trim().to_string()).collect()).collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s:?}"))
}

/// The workbook's model sheet as terms. Its Prop. column prints R for XYM2 and S for
/// XYM4E; its own totals need XYM2 systematic and XYM4E random, as ISCWSA's Rev5-1
/// listing has them (PROVENANCE.md), so those two are read that way.
fn model(w: &Well) -> Vec<Term> {
    rows(w.model)
        .iter()
        .map(|r| {
            let prop = match r[1].as_str() {
                "XYM2" => "S",
                "XYM4E" => "R",
                _ => r[8].as_str(),
            };
            Term::new(&r[1], &r[3], num(&r[6]), &r[7], prop, &r[2]).unwrap_or_else(|e| panic!("{}: {e}", w.name))
        })
        .collect()
}

fn survey(w: &Well) -> Survey {
    let h: Value = serde_json::from_str(w.header).expect("header");
    let o = HeaderOptions {
        latitude_deg: h["Latitude (deg)"].as_f64(),
        g_ms2: h["G (m/s2)"].as_f64(),
        total_field_nt: h["Btotal (nT)"].as_f64(),
        dip_deg: h["Dip (deg)"].as_f64(),
        declination_deg: h["Declination (deg)"].as_f64(),
        depth_unit: DepthUnit::parse(h["Depth Units"].as_str().unwrap_or("")),
        place: None,
    };
    survey::parse(w.survey, &o).unwrap_or_else(|e| panic!("{}: {e}", w.name))
}

/// [nn, ee, vv, ne, nv, ev] of a 3×3 covariance.
fn six(c: &nalgebra::Matrix3<f64>) -> [f64; 6] {
    [c[(0, 0)], c[(1, 1)], c[(2, 2)], c[(0, 1)], c[(0, 2)], c[(1, 2)]]
}

#[test]
fn every_station_total_within_the_iscwsa_tolerance() {
    for w in &WELLS {
        let s = survey(w);
        let u = uncertainty(&s, &model(w), w.name, 1.0).expect("uncertainty");
        let want = rows(w.totals);
        assert_eq!(want.len(), u.stations.len(), "{}", w.name);
        let (mut worst, mut at, mut used) = (0.0f64, String::new(), 0.0f64);
        for (r, st) in want.iter().zip(&u.stations) {
            assert_eq!(num(&r[0]), st.md, "{}", w.name);
            let c = nalgebra::Matrix3::from(st.cov_nev);
            for (j, (g, x)) in six(&c).iter().zip(&r[1..]).enumerate() {
                let x = num(x);
                assert!(within(*g, x), "{} md {}: element {j}: {g} against {x}", w.name, r[0]);
                used = used.max(((g - x).abs() / 5e-5).min((g - x).abs() / (1e-4 * x.abs())));
                if (g - x).abs() > worst {
                    worst = (g - x).abs();
                    at = format!("md {} element {j}", r[0]);
                }
            }
        }
        println!("{}: largest |Δ| of the totals {worst:.3e} m² ({at}); largest share of the tolerance {used:.3}", w.name);
    }
}

#[test]
fn every_term_within_the_iscwsa_tolerance() {
    for w in &WELLS {
        let s = survey(w);
        let terms = model(w);
        let per = contributions(&s, &terms);
        let mds: Vec<f64> = s.stations.iter().map(|x| x.md).collect();
        let mut checked = 0;
        for r in rows(w.terms) {
            let md = num(&r[0]);
            let k = terms.iter().position(|t| t.code == r[1]).unwrap_or_else(|| panic!("{}: term {}", w.name, r[1]));
            let j = mds.iter().position(|m| *m == md).unwrap_or_else(|| panic!("{}: md {md}", w.name));
            for (e, (g, x)) in six(&per[k][j]).iter().zip(&r[2..]).enumerate() {
                let x = num(x);
                assert!(within(*g, x), "{} {} md {md}: element {e}: {g} against {x}", w.name, r[1]);
            }
            checked += 1;
        }
        assert!(checked > 1000, "{}: {checked} rows", w.name);
    }
}

#[test]
fn minimum_curvature_tvd_matches_the_workbook() {
    // The workbook prints TVD to 0.01. Well 1's angles are whole degrees: its TVD agrees
    // to the rounding. Well 2's turn is printed to 0.01° while its TVD comes from the
    // unrounded path, so each course's ΔTVD is checked, within two roundings of TVD and
    // the ±0.005° of both angles (|∂ΔV/∂I| ≤ ΔD/2 at each end).
    for (n, w) in WELLS.iter().enumerate() {
        let s = survey(w);
        let u = uncertainty(&s, &model(w), w.name, 1.0).expect("uncertainty");
        let r = rows(w.survey);
        for k in 1..r.len() {
            let st = &u.stations[k];
            if n == 0 {
                assert!((st.tvd - num(&r[k][3])).abs() <= 0.005 + 1e-9, "{} md {}: tvd {} against {}", w.name, r[k][0], st.tvd, r[k][3]);
            } else {
                let dv = st.tvd - u.stations[k - 1].tvd;
                let want = num(&r[k][3]) - num(&r[k - 1][3]);
                let tol = 0.01 + (num(&r[k][0]) - num(&r[k - 1][0])) * 0.005f64.to_radians() + 1e-9;
                assert!((dv - want).abs() <= tol, "{} md {}: ΔTVD {dv} against {want}", w.name, r[k][0]);
            }
        }
    }
}

/// Sensor readings (accelerometer in m/s², magnetometer in nT) of a tool at inclination
/// `i`, magnetic azimuth `a`, tool face `tf` (radians): the tool's axes in (N, E, V) of
/// magnetic north are x = cos tf·h + sin tf·l, y = −sin tf·h + cos tf·l, z = t.
fn readings(i: f64, a: f64, tf: f64, g: f64, b: f64, dip: f64) -> ([f64; 3], [f64; 3]) {
    let t = [i.sin() * a.cos(), i.sin() * a.sin(), i.cos()];
    let h = [i.cos() * a.cos(), i.cos() * a.sin(), -i.sin()];
    let l = [-a.sin(), a.cos(), 0.0];
    let x: Vec<f64> = (0..3).map(|k| tf.cos() * h[k] + tf.sin() * l[k]).collect();
    let y: Vec<f64> = (0..3).map(|k| -tf.sin() * h[k] + tf.cos() * l[k]).collect();
    let field = [b * dip.cos(), 0.0, b * dip.sin()];
    let dot = |u: &[f64], v: &[f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let down = [0.0, 0.0, g];
    ([dot(&x, &down), dot(&y, &down), dot(&t, &down)], [dot(&x, &field), dot(&y, &field), dot(&t, &field)])
}

/// Inclination and magnetic azimuth from readings (the standard MWD formulas).
fn angles(gr: [f64; 3], hr: [f64; 3]) -> (f64, f64) {
    let [gx, gy, gz] = gr;
    let [hx, hy, hz] = hr;
    let gn = (gx * gx + gy * gy + gz * gz).sqrt();
    let inc = (gx * gx + gy * gy).sqrt().atan2(gz);
    let azi = ((gx * hy - gy * hx) * gn).atan2(hz * (gx * gx + gy * gy) - gz * (gx * hx + gy * hy));
    (inc, azi)
}

/// ∂(I, sin I·A)/∂ε of an error ε applied to the readings by `apply`, central differences.
/// An error applied to (accelerometer, magnetometer) readings by its size.
type Apply = fn(&mut [f64; 3], &mut [f64; 3], f64);

fn fd(i: f64, a: f64, tf: f64, apply: &Apply, step: f64) -> [f64; 2] {
    let (g, b, dip) = (9.80665, 50_000.0, 72f64.to_radians());
    let at = |e: f64| {
        let (mut gr, mut hr) = readings(i, a, tf, g, b, dip);
        apply(&mut gr, &mut hr, e);
        angles(gr, hr)
    };
    let ((i1, a1), (i2, a2)) = (at(step), at(-step));
    let da = (a1 - a2 + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
    [(i1 - i2) / (2.0 * step), i.sin() * da / (2.0 * step)]
}

fn station(i: f64, a: f64) -> At {
    At { md: 1000.0, tvd: 900.0, inc: i, azi_true: a, azi_mag: a, dmd: 30.0, g: 9.80665, b_nt: 50_000.0, dip: 72f64.to_radians() }
}

#[test]
fn readings_reproduce_the_attitude() {
    for (i, a) in [(0.3, 0.2), (1.2, -2.5), (2.0, 1.0)] {
        let (gr, hr) = readings(i, a, 0.7, 9.80665, 50_000.0, 72f64.to_radians());
        let (ri, ra) = angles(gr, hr);
        assert!((ri - i).abs() < 1e-12 && (ra - a).abs() < 1e-12, "{i} {a}: {ri} {ra}");
    }
}

#[test]
fn axial_weighting_functions_are_the_derivatives_of_inclination_and_azimuth() {
    // z-axis terms are tool-face independent: the weight is the derivative itself
    let cases: [(Weighting, Apply, f64); 5] = [
        (Weighting::ABZ, |g, _, e| g[2] += e, 1e-4),
        (Weighting::ASZ, |g, _, e| g[2] *= 1.0 + e, 1e-6),
        (Weighting::MBZ, |_, h, e| h[2] += e, 1e-1),
        (Weighting::MSZ, |_, h, e| h[2] *= 1.0 + e, 1e-6),
        (Weighting::AMIL, |_, h, e| h[2] += e, 1e-1),
    ];
    for (wf, apply, step) in cases {
        for (i, a) in [(0.3, 0.4), (0.9, 2.0), (1.4, -1.0), (2.2, 3.0)] {
            let w = weight(wf, &station(i, a));
            let d = fd(i, a, 0.9, &apply, step);
            for k in 0..2 {
                let tol = 1e-6 * (w[1].abs() + w[2].abs()).max(1e-9);
                assert!((w[k + 1] - d[k]).abs() <= tol, "{wf:?} at I {i} A {a}: weight {:?} against {d:?}", &w[1..]);
            }
        }
    }
}

#[test]
fn xy_weighting_functions_are_the_tool_face_average_of_the_derivatives() {
    // an x/y error source acts through the tool face; the TI terms are chosen so that their
    // covariance Σ wₖwₖᵀ in (I, sin I·A) equals the mean over tool faces of the x and y
    // errors' J Jᵀ (exact over 64 equally spaced faces: the integrands are trigonometric
    // polynomials of low degree)
    let sets: [(&[Weighting], [Apply; 2], f64); 4] = [
        (&[Weighting::ABXY_TI1, Weighting::ABXY_TI2], [|g, _, e| g[0] += e, |g, _, e| g[1] += e], 1e-4),
        (&[Weighting::ASXY_TI1, Weighting::ASXY_TI2, Weighting::ASXY_TI3], [|g, _, e| g[0] *= 1.0 + e, |g, _, e| g[1] *= 1.0 + e], 1e-6),
        (&[Weighting::MBXY_TI1, Weighting::MBXY_TI2], [|_, h, e| h[0] += e, |_, h, e| h[1] += e], 1e-1),
        (&[Weighting::MSXY_TI1, Weighting::MSXY_TI2, Weighting::MSXY_TI3], [|_, h, e| h[0] *= 1.0 + e, |_, h, e| h[1] *= 1.0 + e], 1e-6),
    ];
    for (terms, apply, step) in sets {
        for (i, a) in [(0.3, 0.4), (0.9, 2.0), (1.4, -1.0), (2.2, 3.0)] {
            let mut mean = [[0.0; 2]; 2];
            let n = 64;
            for f in 0..n {
                let tf = 2.0 * std::f64::consts::PI * f as f64 / n as f64;
                for ap in &apply {
                    let d = fd(i, a, tf, ap, step);
                    for r in 0..2 {
                        for c in 0..2 {
                            mean[r][c] += d[r] * d[c] / n as f64;
                        }
                    }
                }
            }
            let mut model = [[0.0; 2]; 2];
            for wf in terms {
                let w = weight(*wf, &station(i, a));
                for r in 0..2 {
                    for c in 0..2 {
                        model[r][c] += w[r + 1] * w[c + 1];
                    }
                }
            }
            let scale = mean[0][0].abs().max(mean[1][1].abs());
            for r in 0..2 {
                for c in 0..2 {
                    assert!((model[r][c] - mean[r][c]).abs() <= 1e-5 * scale, "{terms:?} at I {i} A {a}: {model:?} against {mean:?}");
                }
            }
        }
    }
}
