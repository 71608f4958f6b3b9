//! The OWSG MWD family (SPE 63275 axial correction; ISCWSA Rev5 library): the
//! axial-corrected weighting functions against finite differences of an axial-corrected
//! azimuth computed from simulated readings; every term the OWSG set A models use known;
//! 17 OWSG models by name against an independent engine (welleng 0.30.0, its figures
//! recorded by tests/oracle/welleng_owsg.py) on a well that is not an ISCWSA example,
//! within 1e-3 relative at every station; the Rev0 models of SPE 67616 Table 3 refused,
//! naming what is missing. Natively and in wasm (fixtures by `include_str!`).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use drillcal::field::well::library;
use drillcal::field::well::survey::{self, HeaderOptions};
use drillcal::field::well::terms::Weighting;
use drillcal::field::well::uncertainty;
use drillcal::field::well::weighting::{axial_sensitivity, weight, At};
use std::f64::consts::PI;

const G: f64 = 9.80665;
const B: f64 = 50_000.0;
const DIP_DEG: f64 = 72.0;

/// Accelerometer and magnetometer readings (x, y, z) at inclination i, azimuth a, tool face tf.
fn readings(i: f64, a: f64, tf: f64) -> ([f64; 3], [f64; 3]) {
    let dip = DIP_DEG.to_radians();
    let t = [i.sin() * a.cos(), i.sin() * a.sin(), i.cos()];
    let h = [i.cos() * a.cos(), i.cos() * a.sin(), -i.sin()];
    let l = [-a.sin(), a.cos(), 0.0];
    let x: Vec<f64> = (0..3).map(|k| tf.cos() * h[k] + tf.sin() * l[k]).collect();
    let y: Vec<f64> = (0..3).map(|k| -tf.sin() * h[k] + tf.cos() * l[k]).collect();
    let field = [B * dip.cos(), 0.0, B * dip.sin()];
    let dot = |u: &[f64], v: &[f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let down = [0.0, 0.0, G];
    ([dot(&x, &down), dot(&y, &down), dot(&t, &down)], [dot(&x, &field), dot(&y, &field), dot(&t, &field)])
}

/// The axial-corrected survey (SPE 63275): inclination and tool face from the
/// accelerometers; the azimuth the one whose predicted transverse field (reference field
/// `b`, dip `dip`) fits the two transverse magnetometers best in least squares. The
/// along-hole magnetometer is not read. Newton's method from `start`.
fn axial_corrected(gr: [f64; 3], hr: [f64; 3], b: f64, dip: f64, start: f64) -> (f64, f64) {
    let [gx, gy, gz] = gr;
    let inc = (gx * gx + gy * gy).sqrt().atan2(gz);
    let tf = gy.atan2(-gx);
    let hs = tf.cos() * hr[0] - tf.sin() * hr[1];
    let lat = tf.sin() * hr[0] + tf.cos() * hr[1];
    let (si, ci) = inc.sin_cos();
    let u = hs / b + si * dip.sin();
    let v = -lat / b;
    let cd = dip.cos();
    let mut a = start;
    for _ in 0..60 {
        let f = u * ci * a.sin() - v * a.cos() + cd * si * si * a.sin() * a.cos();
        let df = u * ci * a.cos() + v * a.sin() + cd * si * si * (2.0 * a).cos();
        a -= f / df;
    }
    (inc, a)
}

/// An error applied to (accelerometer, magnetometer) readings and to the reference (field, dip).
type Apply = fn(&mut [f64; 3], &mut [f64; 3], &mut [f64; 2], f64);

/// ∂(I, sin I·A)/∂ε, central differences through the axial correction.
fn fd(i: f64, a: f64, tf: f64, apply: &Apply, step: f64) -> [f64; 2] {
    let at = |e: f64| {
        let (mut gr, mut hr) = readings(i, a, tf);
        let mut reference = [B, DIP_DEG.to_radians()];
        apply(&mut gr, &mut hr, &mut reference, e);
        axial_corrected(gr, hr, reference[0], reference[1], a)
    };
    let ((i1, a1), (i2, a2)) = (at(step), at(-step));
    let da = (a1 - a2 + PI).rem_euclid(2.0 * PI) - PI;
    [(i1 - i2) / (2.0 * step), i.sin() * da / (2.0 * step)]
}

fn station(i: f64, a: f64) -> At {
    At { md: 1000.0, tvd: 900.0, inc: i, azi_true: a, azi_mag: a, dmd: 30.0, g: G, b_nt: B, dip: DIP_DEG.to_radians() }
}

/// Attitudes away from vertical and from horizontal east / west (where the correction fails).
const ATTITUDES: [(f64, f64); 4] = [(0.3, 0.4), (0.9, 2.0), (1.4, -0.3), (2.2, 3.0)];

#[test]
fn the_axial_correction_reproduces_the_attitude() {
    for (i, a) in ATTITUDES {
        let (gr, hr) = readings(i, a, 0.7);
        let (ri, ra) = axial_corrected(gr, hr, B, DIP_DEG.to_radians(), a + 0.05);
        assert!((ri - i).abs() < 1e-12 && (ra - a).abs() < 1e-10, "{i} {a}: {ri} {ra}");
    }
}

#[test]
fn axial_corrected_z_and_reference_weights_are_the_derivatives() {
    // tool-face independent: the weight is the derivative itself (MDI, MFI: an error of the
    // reference dip and field the correction uses)
    let cases: [(Weighting, Apply, f64); 4] = [
        (Weighting::ABIZ, |g, _, _, e| g[2] += e, 1e-4),
        (Weighting::ASIZ, |g, _, _, e| g[2] *= 1.0 + e, 1e-6),
        (Weighting::MDI, |_, _, r, e| r[1] += e, 1e-7),
        (Weighting::MFI, |_, _, r, e| r[0] += e, 1e-2),
    ];
    for (wf, apply, step) in cases {
        for (i, a) in ATTITUDES {
            let w = weight(wf, &station(i, a));
            let d = fd(i, a, 0.9, &apply, step);
            for k in 0..2 {
                let tol = 1e-6 * (w[1].abs() + w[2].abs()).max(1e-12);
                assert!((w[k + 1] - d[k]).abs() <= tol, "{wf:?} at I {i} A {a}: weight {:?} against {d:?}", &w[1..]);
            }
        }
    }
}

#[test]
fn axial_corrected_xy_weights_are_the_tool_face_average_of_the_derivatives() {
    // as the uncorrected TI terms (tests/iscwsa.rs): Σ wₖwₖᵀ in (I, sin I·A) equals the mean
    // over tool faces of the x and y errors' J Jᵀ
    let sets: [(&[Weighting], [Apply; 2], f64); 4] = [
        (&[Weighting::ABIXY_TI1, Weighting::ABIXY_TI2], [|g, _, _, e| g[0] += e, |g, _, _, e| g[1] += e], 1e-4),
        (
            &[Weighting::ASIXY_TI1, Weighting::ASIXY_TI2, Weighting::ASIXY_TI3],
            [|g, _, _, e| g[0] *= 1.0 + e, |g, _, _, e| g[1] *= 1.0 + e],
            1e-6,
        ),
        (&[Weighting::MBIXY_TI1, Weighting::MBIXY_TI2], [|_, h, _, e| h[0] += e, |_, h, _, e| h[1] += e], 1e-1),
        (
            &[Weighting::MSIXY_TI1, Weighting::MSIXY_TI2, Weighting::MSIXY_TI3],
            [|_, h, _, e| h[0] *= 1.0 + e, |_, h, _, e| h[1] *= 1.0 + e],
            1e-6,
        ),
    ];
    for (terms, apply, step) in sets {
        for (i, a) in ATTITUDES {
            let n = 64;
            let mut mean = [[0.0; 2]; 2];
            for f in 0..n {
                let tf = 2.0 * PI * f as f64 / n as f64;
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

#[test]
fn axial_corrected_singularities_as_the_library_states_them() {
    // ABIXY-TI2 at a vertical station: the library's singularity_north −sin A / G and
    // singularity_east cos A / G are the lateral weight 1/G along (−sin A, cos A), the
    // limit of the formula
    for a in [0.0, 1.0, 2.5, -2.0] {
        let w0 = weight(Weighting::ABIXY_TI2, &station(0.0, a))[2];
        let w1 = weight(Weighting::ABIXY_TI2, &station(1e-7, a))[2];
        let (north, east) = (-a.sin() * w0, a.cos() * w0);
        assert!((north + a.sin() / G).abs() < 1e-15 && (east - a.cos() / G).abs() < 1e-15, "A {a}: {north} {east}");
        assert!((w1 - w0).abs() < 1e-6 / G, "A {a}: {w1} against {w0}");
    }
    // horizontal magnetic east / west: the correction has no sensitivity to the azimuth
    // (the models' hor_ew_exclusion) and the weights grow without bound
    assert!(axial_sensitivity(PI / 2.0, PI / 2.0).abs() < 1e-15);
    let near = weight(Weighting::MBIXY_TI1, &station(PI / 2.0 - 0.01, PI / 2.0 - 0.01))[2].abs();
    let far = weight(Weighting::MBIXY_TI1, &station(PI / 2.0 - 0.01, 0.3))[2].abs();
    assert!(near > 1e3 * far.max(1e-12) || far == 0.0, "{near} {far}");
}

#[test]
fn every_term_of_the_owsg_models_is_evaluated() {
    let names = library::owsg_names();
    for n in ["MWD+SRGM", "MWD+IFR1", "MWD+IFR2+SAG+MS", "MWD+IFR1+AX", "EMS+SRGM+AX", "MWD+HRGM"] {
        assert!(names.iter().any(|x| x == n), "{n} in {names:?}");
    }
    let mut codes = std::collections::BTreeSet::new();
    for n in &names {
        let m = library::owsg(n).expect(n).expect(n);
        codes.extend(m.terms.iter().map(|t| t.code.clone()));
    }
    // 65 distinct codes over the 18 models (the OWSG sheets of set A and MWD+HRGM)
    assert_eq!(codes.len(), 65, "{codes:?}");
}

fn oracle_well() -> survey::Survey {
    survey::parse(include_str!("data/owsg/oracle_well.csv"), &HeaderOptions::default()).expect("oracle well")
}

const WELLENG: [(&str, &str); 17] = [
    ("MWD+SRGM", include_str!("data/owsg/welleng_MWD+SRGM.csv")),
    ("MWD+SRGM+SAG", include_str!("data/owsg/welleng_MWD+SRGM+SAG.csv")),
    ("MWD+SRGM+AX", include_str!("data/owsg/welleng_MWD+SRGM+AX.csv")),
    ("MWD+SRGM+AX+SAG", include_str!("data/owsg/welleng_MWD+SRGM+AX+SAG.csv")),
    ("MWD+IFR1", include_str!("data/owsg/welleng_MWD+IFR1.csv")),
    ("MWD+IFR1+AX", include_str!("data/owsg/welleng_MWD+IFR1+AX.csv")),
    ("MWD+IFR1+AX+SAG", include_str!("data/owsg/welleng_MWD+IFR1+AX+SAG.csv")),
    ("MWD+IFR1+MS", include_str!("data/owsg/welleng_MWD+IFR1+MS.csv")),
    ("MWD+IFR1+SAG", include_str!("data/owsg/welleng_MWD+IFR1+SAG.csv")),
    ("MWD+IFR1+SAG+MS", include_str!("data/owsg/welleng_MWD+IFR1+SAG+MS.csv")),
    ("MWD+IFR2+AX+SAG", include_str!("data/owsg/welleng_MWD+IFR2+AX+SAG.csv")),
    ("MWD+IFR2+SAG", include_str!("data/owsg/welleng_MWD+IFR2+SAG.csv")),
    ("MWD+IFR2+SAG+MS", include_str!("data/owsg/welleng_MWD+IFR2+SAG+MS.csv")),
    ("EMS+SRGM", include_str!("data/owsg/welleng_EMS+SRGM.csv")),
    ("EMS+SRGM+AX", include_str!("data/owsg/welleng_EMS+SRGM+AX.csv")),
    ("EMS+SRGM+AX+SAG", include_str!("data/owsg/welleng_EMS+SRGM+AX+SAG.csv")),
    ("EMS+SRGM+SAG", include_str!("data/owsg/welleng_EMS+SRGM+SAG.csv")),
];

#[test]
fn the_owsg_models_by_name_match_welleng_within_1e_3() {
    // every station below the tie-on (welleng seeds the slot with DRFR, drillcal's tie-on
    // carries no error), every element within 1e-3 of the station's largest element
    let s = oracle_well();
    for (name, text) in WELLENG {
        let m = library::model(name).expect(name);
        let u = uncertainty(&s, &m.terms, &m.short_name, 2.0).expect(name);
        let rows: Vec<Vec<f64>> = text.lines().skip(1).map(|l| l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect()).collect();
        assert_eq!(rows.len(), u.stations.len(), "{name}");
        let mut worst = 0.0f64;
        for (r, st) in rows.iter().zip(&u.stations).skip(1) {
            assert_eq!(r[0], st.md, "{name}");
            let c = &st.cov_nev;
            let got = [c[0][0], c[1][1], c[2][2], c[0][1], c[0][2], c[1][2]];
            let scale = r[1..].iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for k in 0..6 {
                worst = worst.max((got[k] - r[k + 1]).abs() / scale);
            }
        }
        assert!(worst < 1e-3, "{name}: worst relative difference {worst:e}");
    }
}

#[test]
fn the_rev0_models_of_spe67616_table3_are_refused_naming_the_library() {
    // SPE 67616 Table 3 runs over iscwsa:rev0 (tool-face-dependent ABX…MY, AMIC/AMID, bias
    // terms, a zero-uncertainty tie-on): drillcal's engine evaluates Rev5 only
    let e = library::model(include_str!("data/owsg/MWD_Rev0.json")).expect_err("rev0").to_string();
    assert!(e.contains("iscwsa:rev0"), "{e}");
}

#[test]
fn the_gyro_models_of_spe90408_appendix_e_are_refused_naming_the_library() {
    // Appendix E checks gyro models (SPE 90408 Ex1-Ex6, library iscwsa:spe90408 and the
    // gyro survey modes): not applicable to this MWD engine, and refused rather than misread
    let e = library::model(include_str!("data/owsg/SPE90408_Ex1.json")).expect_err("gyro").to_string();
    assert!(e.contains("iscwsa:spe90408"), "{e}");
}

#[test]
fn mwd_srgm_from_iscwsas_files_is_the_rev5_model_on_example_well_1() {
    // OWSG MWD+SRGM has Rev 5.11's magnitudes; read from the library it gives the hand-typed
    // Rev5 set's covariance at every station (DEC-U / DBH-U per well there, global in the
    // Rev5 set: the same along one well), to rounding
    use drillcal::field::well::reference::WELL1_CSV;
    use drillcal::field::well::terms;
    let s = survey::parse(WELL1_CSV, &HeaderOptions::default()).expect("well 1");
    let m = library::model("MWD+SRGM").expect("MWD+SRGM");
    let a = uncertainty(&s, &m.terms, "owsg", 2.0).expect("owsg");
    let b = uncertainty(&s, &terms::rev5(), "rev5", 2.0).expect("rev5");
    for (x, y) in a.stations.iter().zip(&b.stations) {
        let scale = y.cov_nev.iter().flatten().fold(1e-12f64, |m, v| m.max(v.abs()));
        for (p, q) in x.cov_nev.iter().flatten().zip(y.cov_nev.iter().flatten()) {
            assert!((p - q).abs() <= 1e-12 * scale, "md {}: {p} against {q}", y.md);
        }
    }
}

/// ISCWSA's identities of its own files, recomputed by drillcal's canonical form: the
/// Rev0 model of SPE 67616 and an SPE 90408 gyro example (the embedded OWSG models and the
/// Rev5 library are checked in src/field/well/canonical.rs), and a model drillcal writes.
#[test]
fn iscwsa_s_hash_value_and_model_uuid_are_reproduced() {
    use drillcal::field::well::canonical::{content_hash, model_uuid};
    for text in [include_str!("data/owsg/MWD_Rev0.json"), include_str!("data/owsg/SPE90408_Ex1.json")] {
        let v: serde_json::Value = serde_json::from_str(text).expect("json");
        assert_eq!(Some(content_hash(&v).as_str()), v["hash_value"].as_str(), "{}", v["metadata"]["model_id"]);
        let id = v["metadata"]["model_id"].as_str().unwrap_or("");
        assert_eq!(Some(model_uuid(id).as_str()), v["metadata"]["model_uuid"].as_str(), "{id}");
    }
    let written = drillcal::field::well::iscwsa_json::write(&library::model("MWD+IFR1+AX").expect("model"));
    assert_eq!(Some(content_hash(&written).as_str()), written["hash_value"].as_str());
    let mut edited = written.clone();
    edited["terms"][0]["magnitude"] = serde_json::Value::from(0.36);
    assert_ne!(content_hash(&edited), content_hash(&written));
}
