//! Property tests (proptest): geometry identities over random angles and the
//! calibrator's totality (any finite input gives Ok or a typed error, never a panic).
#![cfg(not(target_arch = "wasm32"))]

use drillcal::base::geometry::Orientation;
use drillcal::base::samples::Samples;
use drillcal::calibrate::{calibrate, Options};
use proptest::prelude::*;

proptest! {
    // fixed seed: the same cases on every run (CI reproducible); failures persist in a regressions file
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(20261214), ..ProptestConfig::default() })]

    /// docs/MODEL.md §1: with α_O = 0, h_B(α_I, α_M)/H = g_B(α_I, α_M + δ − 90°)/G.
    #[test]
    fn magnetometer_is_shifted_accelerometer(ai in -720.0f64..720.0, am in -360.0f64..360.0, dip in -90.0f64..=90.0) {
        let h = Orientation::new(ai, am, 0.0).field(dip);
        let g = Orientation::new(ai, am + dip - 90.0, 0.0).gravity();
        prop_assert!((h - g).norm() < 1e-12);
    }

    /// simulate → calibrate round trip over random modules, dips and profiles: the three
    /// steps run and every parameter is within 6 standard deviations of the truth (the
    /// linearized covariance at the simulated noise; the estimated noise is tested by the
    /// coverage tests — with 12 rows its few degrees of freedom make rare 6σ̂ excursions).
    #[test]
    fn simulate_calibrate_round_trip(seed in 0u64..1_000_000, dip in -90.0f64..=90.0, dual in any::<bool>(), noise in 1e-4f64..3e-3) {
        let o = drillcal::simulate::SimOptions { dip_deg: dip, profile: if dual { "dual" } else { "common" }.into(), seed, noise_g: noise, noise_h: noise, ..Default::default() };
        let sim = drillcal::simulate::simulate(&o).expect("simulate");
        let r = calibrate(&sim.samples(), &Options { dip_deg: Some(dip), ..Default::default() });
        let r = match r { Ok(r) => r, Err(e) => { prop_assert!(false, "dip {dip} {}: {e}", o.profile); unreachable!() } };
        prop_assert_eq!(&r.steps_run, &vec![drillcal::base::params::Step::Sf, drillcal::base::params::Step::Za, drillcal::base::params::Step::Xa]);
        for (t, truth) in [(r.accelerometer.as_ref(), &sim.accelerometer), (r.magnetometer.as_ref(), &sim.magnetometer)] {
            let t = t.expect("triad");
            let (e, w, cov) = (t.cal.params(), truth.cal.params(), t.unit_covariance.clone().expect("cov"));
            for k in 0..12 {
                let se = cov[(k, k)].sqrt() * noise;
                prop_assert!((e[k] - w[k]).abs() <= 6.0 * se, "dip {} param {}: {} vs {} ± {}", dip, k, e[k], w[k], se);
            }
        }
    }

    /// Any finite readings and angles: Ok or a typed error, never a panic.
    #[test]
    fn calibrate_is_total(
        rows in proptest::collection::vec((proptest::array::uniform3(-1e3f64..1e3), proptest::array::uniform3(-1e3f64..1e3), proptest::array::uniform3(-400.0f64..400.0)), 0..40),
        angles in any::<bool>(),
        dip in proptest::option::of(-90.0f64..=90.0),
    ) {
        let s = Samples {
            lines: (2..rows.len() as u32 + 2).collect(),
            g: Some(rows.iter().map(|r| r.0).collect()),
            h: Some(rows.iter().map(|r| r.1).collect()),
            angles: if angles { Some(rows.iter().map(|r| r.2).collect()) } else { None },
            ..Default::default()
        };
        let _ = calibrate(&s, &Options { dip_deg: dip, ..Default::default() });
    }
}

/// How a file is written: separator, decimal comma, BOM, line ends, quoting, blanks, names.
#[derive(Debug, Clone)]
struct Dialect {
    sep: char,
    comma: bool,
    bom: bool,
    crlf: bool,
    final_newline: bool,
    quote: Vec<bool>,
    pad: bool,
    names: usize,
}

fn dialect() -> impl Strategy<Value = Dialect> {
    (
        prop::sample::select(vec![',', ';', '\t']),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        proptest::collection::vec(any::<bool>(), 1..40),
        any::<bool>(),
        0usize..4,
    )
        .prop_map(|(sep, comma, bom, crlf, final_newline, quote, pad, names)| Dialect {
            sep,
            comma: comma && sep != ',',
            bom,
            crlf,
            final_newline,
            quote,
            pad,
            names,
        })
}

/// Any finite f64, from tiny subnormals to the largest.
fn finite() -> impl Strategy<Value = f64> {
    use proptest::num::f64::{NEGATIVE, NORMAL, POSITIVE, SUBNORMAL, ZERO};
    prop_oneof![POSITIVE | NEGATIVE | NORMAL | SUBNORMAL | ZERO, -2.0f64..2.0, (-400i32..400).prop_map(f64::from)]
}

/// `rows` (angles, g, h) written in `d`: numbers in round-trip form (`{:?}`).
fn write_csv(rows: &[[f64; 9]], d: &Dialect) -> String {
    const NAMES: [[&str; 9]; 4] = [
        ["ai", "am", "ao", "gx", "gy", "gz", "hx", "hy", "hz"],
        ["alpha_i", "alpha_m", "alpha_o", "ax", "ay", "az", "Bx", "By", "Bz"],
        ["inner", "middle", "outer", "accel_x", "accel_y", "accel_z", "mag_x", "mag_y", "mag_z"],
        ["AI [deg]", "AM [deg]", "AO [deg]", "Gx [g]", "Gy [g]", "Gz [g]", "Mx [uT]", "My [uT]", "Mz [uT]"],
    ];
    let eol = if d.crlf { "\r\n" } else { "\n" };
    let mut k = 0;
    let mut cell = |s: String| {
        k += 1;
        let q = d.quote[k % d.quote.len()];
        let s = if q { format!("\"{s}\"") } else { s };
        if d.pad {
            format!(" {s}")
        } else {
            s
        }
    };
    let mut out = String::from(if d.bom { "\u{feff}" } else { "" });
    let header: Vec<String> = NAMES[d.names].iter().map(|n| cell(n.to_string())).collect();
    out += &header.join(&d.sep.to_string());
    for r in rows {
        out += eol;
        let cells: Vec<String> = r
            .iter()
            .map(|x| {
                let t = format!("{x:?}");
                cell(if d.comma { t.replace('.', ",") } else { t })
            })
            .collect();
        out += &cells.join(&d.sep.to_string());
    }
    if d.final_newline {
        out += eol;
    }
    out
}

fn bits(v: &Option<Vec<[f64; 3]>>) -> Vec<[u64; 3]> {
    v.iter().flatten().map(|t| t.map(f64::to_bits)).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, rng_seed: proptest::test_runner::RngSeed::Fixed(20261215), ..ProptestConfig::default() })]

    /// Quoting, BOM, CRLF, separators, blanks, decimal commas and column aliases change
    /// nothing: the same numbers, bit for bit, on the same lines.
    #[test]
    fn every_dialect_reads_the_same_samples(rows in proptest::collection::vec(proptest::array::uniform9(finite()), 1..20), d in dialect()) {
        let text = write_csv(&rows, &d);
        let p = drillcal::intake::parse(&text);
        let p = match p { Ok(p) => p, Err(e) => { prop_assert!(false, "{e}\n{text}"); unreachable!() } };
        let s = &p.samples;
        let col = |t: usize| rows.iter().map(|r| [r[3 * t], r[3 * t + 1], r[3 * t + 2]].map(f64::to_bits)).collect::<Vec<_>>();
        prop_assert_eq!(bits(&s.angles), col(0), "{}", text);
        prop_assert_eq!(bits(&s.g), col(1), "{}", text);
        prop_assert_eq!(bits(&s.h), col(2), "{}", text);
        prop_assert_eq!(&s.lines, &(2..rows.len() as u32 + 2).collect::<Vec<_>>());
        let decimal_comma = p.warnings.iter().any(|w| matches!(w, drillcal::base::warning::Warning::DecimalComma { .. }));
        let has_comma = d.comma && text.lines().skip(1).any(|l| l.contains(','));
        prop_assert_eq!(decimal_comma, has_comma);
    }

    /// A `Stream` given the same bytes in chunks of any sizes (cut inside characters,
    /// quoted fields, line ends) reads exactly what `parse` reads, errors included.
    #[test]
    fn chunks_read_as_the_whole(rows in proptest::collection::vec(proptest::array::uniform9(finite()), 1..12), d in dialect(), cuts in proptest::collection::vec(0usize..64, 0..40), junk in proptest::option::of(any::<String>())) {
        let mut text = write_csv(&rows, &d);
        if let Some(j) = junk {
            text.insert_str(text.len() / 2, &j); // errors and odd bytes must chunk the same too
        }
        let whole = format!("{:?}", drillcal::intake::parse(&text));
        let bytes = text.as_bytes();
        let mut s = drillcal::intake::Stream::new();
        let (mut at, mut result): (usize, Option<String>) = (0, None);
        for c in cuts.iter().chain(std::iter::once(&usize::MAX)) {
            let end = at.saturating_add(*c).min(bytes.len());
            if let Err(e) = s.push(&bytes[at..end]) {
                result = Some(format!("{:?}", Err::<drillcal::intake::Parsed, _>(e)));
                break;
            }
            at = end;
        }
        let chunked = result.unwrap_or_else(|| format!("{:?}", s.finish()));
        prop_assert_eq!(chunked, whole);
    }
}
