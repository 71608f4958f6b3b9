//! The bodies of the fuzz targets, shared by `fuzz_targets/*.rs` (libFuzzer) and by
//! `tests/fuzz_regressions.rs` (which includes this file with `#[path]` and runs the
//! committed corpus natively). Depends on `drillcal` only.
//!
//! Every entry point must return (an `Ok` or an `Err`), never panic. Beyond that a few
//! cheap invariants are asserted: they are part of the API's contract.

use drillcal::base::axes::AxisMap;
use drillcal::base::dip::{parse_angle, parse_dip};
use drillcal::base::error::Parameter;
use drillcal::calibrate::{calibrate_csv, Options};
use drillcal::intake::parse;

/// `csv_parse`: arbitrary bytes → UTF-8 (lossy) → `intake::parse`; the raw bytes, pushed
/// to an `intake::Stream` in two chunks, read the same as one.
pub fn csv_parse(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(p) = parse(&text) {
        let s = &p.samples;
        let n = s.len();
        assert!(n > 0, "parse returned Ok with no rows");
        for (what, v) in [("g", &s.g), ("h", &s.h), ("angles", &s.angles)] {
            if let Some(v) = v {
                assert_eq!(v.len(), n, "{what} has {} rows, lines has {n}", v.len());
                assert!(v.iter().flatten().all(|x| x.is_finite()), "{what} has a non-finite value");
            }
        }
        if let Some(t) = &s.temp {
            assert_eq!(t.len(), n, "temp has {} rows, lines has {n}", t.len());
            assert!(t.iter().all(|x| x.is_finite()), "temp has a non-finite value");
        }
        assert!(s.g.is_some() || s.h.is_some(), "parse returned Ok without a triad");
        if let Some(g) = &s.group {
            assert_eq!(g.len(), n);
            assert!(g.iter().all(|&k| k == u32::MAX || (k as usize) < s.group_labels.len()));
        }
        assert!(s.lines.windows(2).all(|w| w[0] < w[1]), "line numbers not increasing");
    }
    let whole = pushed(data, &[data.len()]);
    let split = pushed(data, &[data.len() / 3, data.len()]);
    assert_eq!(whole, split, "chunked input reads differently");
}

/// `data` pushed to a `Stream` in chunks ending at `cuts`, as text.
fn pushed(data: &[u8], cuts: &[usize]) -> String {
    let mut s = drillcal::intake::Stream::new();
    let mut start = 0;
    for &end in cuts {
        if let Err(e) = s.push(&data[start..end]) {
            return format!("{e:?}");
        }
        start = end;
    }
    format!("{:?}", s.finish())
}

/// `dip_parse`: arbitrary bytes → UTF-8 (lossy) → `parse_dip`, `parse_angle`,
/// `AxisMap::parse`.
pub fn dip_parse(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(d) = parse_dip(&text) {
        assert!((-90.0..=90.0).contains(&d), "parse_dip({text:?}) = {d}, outside [-90, 90]");
    }
    if let Ok(a) = parse_angle(&text, Parameter::Dip) {
        assert!(a.is_finite(), "parse_angle({text:?}) = {a}");
    }
    if let Ok(m) = AxisMap::parse(&text, Parameter::GAxes) {
        // a mapping prints as text that parses back to itself
        let back = AxisMap::parse(&m.to_string(), Parameter::GAxes);
        assert_eq!(back.ok(), Some(m), "AxisMap {text:?} → {m} does not round-trip");
    }
}

/// Axis-map texts the `calibrate` target can pick besides the 48 signed permutations.
const ODD_AXES: [&str; 16] =
    ["", " ", "+X+X+Z", "XYZ", "xyz", "-x-y-z", "+X+Y", "+X+Y+Z+X", "−Y−X+Z", "+Q+Y+Z", "++X+Y+Z", "X Y Z", "+X+Y-", "-", "+Z+Y+X", "é"];

/// The mapping byte `b` picks, read as the CLI reads `--g-axes` (an empty text: none).
fn axes(b: u8, p: Parameter) -> drillcal::Result<Option<AxisMap>> {
    let all = AxisMap::all();
    let k = b as usize % 64;
    let text = if k < all.len() { all[k].to_string() } else { ODD_AXES[k - all.len()].to_string() };
    Some(text).filter(|t| !t.trim().is_empty()).map(|t| AxisMap::parse(&t, p)).transpose()
}

/// A field modulus from one byte: 2^(v/8) for most values, plus 0, −1, NaN and ∞.
fn field(b: u8) -> f64 {
    match b as i8 {
        -128 => 0.0,
        -127 => -1.0,
        127 => f64::NAN,
        126 => f64::INFINITY,
        v => 2f64.powf(v as f64 / 8.0),
    }
}

/// Options for the `calibrate` target from the first [`HEADER`] bytes of the input:
///
/// | byte | meaning |
/// |---|---|
/// | 0 | flags: bit 0 dip given, 1 g-axes given, 2 h-axes given, 3 corrected CSV, 4 g from byte 5, 5 h from byte 6, 6 dip NaN, 7 unused |
/// | 1, 2 | dip = i16 (little endian) / 256 degrees (73° = `00 49`) |
/// | 3, 4 | g-axes, h-axes: index mod 64 into the 48 signed permutations (`AxisMap::all()`), then 16 malformed texts |
/// | 5, 6 | g, h: 2^(i8/8), or 0 (−128), −1 (−127), ∞ (126), NaN (127) |
/// | 7 | reserved |
///
/// The rest is the CSV text (UTF-8, lossy). A malformed mapping is refused here, where
/// it enters, as the CLI and the page refuse it.
pub fn options(head: &[u8; HEADER]) -> drillcal::Result<Options> {
    let f = head[0];
    let bit = |k: u8| f >> k & 1 == 1;
    let dip = if bit(6) { f64::NAN } else { i16::from_le_bytes([head[1], head[2]]) as f64 / 256.0 };
    Ok(Options {
        dip_deg: bit(0).then_some(dip),
        g: if bit(4) { field(head[5]) } else { 1.0 },
        h: if bit(5) { field(head[6]) } else { 1.0 },
        g_axes: if bit(1) { axes(head[3], Parameter::GAxes)? } else { None },
        h_axes: if bit(2) { axes(head[4], Parameter::HAxes)? } else { None },
        corrected_csv: bit(3),
        ..Default::default()
    })
}

/// Length of the option header of the `calibrate` target.
pub const HEADER: usize = 8;

/// Splits a `calibrate` input into options and CSV text (`None` when shorter than the
/// header, or its mapping is refused).
pub fn calibrate_input(data: &[u8]) -> Option<(Options, String)> {
    let head: &[u8; HEADER] = data.get(..HEADER)?.try_into().ok()?;
    Some((options(head).ok()?, String::from_utf8_lossy(&data[HEADER..]).into_owned()))
}

/// `calibrate`: options from the first bytes, the rest as CSV text → `calibrate_csv`.
pub fn calibrate(data: &[u8]) {
    let Some((o, text)) = calibrate_input(data) else { return };
    if let Ok(r) = calibrate_csv(&text, &o) {
        assert!(r.rows > 0);
        assert!(r.accelerometer.is_some() || r.magnetometer.is_some(), "Ok without a triad");
        assert_eq!(r.corrected_csv.is_some(), o.corrected_csv);
        assert!(r.steps_run.contains(&drillcal::base::params::Step::Sf));
    }
}

/// The option header that encodes `o` (the inverse of [`options`] for the values it can
/// express), used to write seeds: `dip` in 1/256°, axis maps among the 48 permutations.
pub fn header_for(dip: Option<f64>, g_axes: Option<&str>, h_axes: Option<&str>, corrected: bool) -> [u8; HEADER] {
    let index =
        |t: &str| AxisMap::parse(t, Parameter::Axes).ok().and_then(|m| AxisMap::all().iter().position(|x| *x == m)).unwrap_or(0) as u8;
    let mut h = [0u8; HEADER];
    if let Some(d) = dip {
        h[0] |= 1;
        let v = (d * 256.0).round() as i16;
        [h[1], h[2]] = v.to_le_bytes();
    }
    if let Some(a) = g_axes {
        h[0] |= 2;
        h[3] = index(a);
    }
    if let Some(a) = h_axes {
        h[0] |= 4;
        h[4] = index(a);
    }
    if corrected {
        h[0] |= 8;
    }
    h
}
