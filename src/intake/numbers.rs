//! Numbers in cells: a decimal point, or a decimal comma where the columns are separated
//! by `;` or tabs; finite values only; messages that say how to fix a cell
//! (docs/FORMATS.md "CSV input").

use super::limits;
use crate::base::error::{Error, Result};
use crate::base::warning::Warning;

/// The decimal separator of a file: decided by the first number that has one, then the
/// same for every number.
pub(super) struct Decimals {
    delimiter: u8,
    /// `.` or `,` once decided (0: not yet).
    sep: u8,
    /// Where it was decided: line and cell.
    first: Option<(usize, String)>,
}

impl Decimals {
    pub(super) fn new(delimiter: u8) -> Self {
        Decimals { delimiter, sep: 0, first: None }
    }

    /// The number in `cell` when it is plainly written in the file's decimal style.
    #[inline(always)]
    pub(super) fn quick(&self, cell: &[u8]) -> Option<f64> {
        match fast(trim(cell)) {
            Some((x, sep)) if sep == 0 || sep == self.sep => Some(x),
            _ => None,
        }
    }

    /// A cell before the decimal separator is decided, one with the other separator, or
    /// not a number.
    #[cold]
    pub(super) fn other(&mut self, c: &[u8], line: usize, col: usize, name: &str) -> Result<f64> {
        let e = |m: String| Error::csv(line, Some(col + 1), Some(name), m);
        let text = || String::from_utf8_lossy(c);
        if c.is_empty() {
            return Err(e("empty cell: a number is required".into()));
        }
        if c.len() > limits::MAX_FIELD {
            return Err(e(format!("field is {} bytes long (limit {})", c.len(), limits::MAX_FIELD)));
        }
        let (point, comma) = (c.contains(&b'.'), c.contains(&b','));
        let x = if comma && !point { with_comma(c) } else { std::str::from_utf8(c).ok().and_then(plain) };
        let Some(x) = x else {
            let text = text();
            if text.parse::<f64>().is_ok_and(|x| !x.is_finite()) {
                return Err(e(format!("{text:?} is not a finite number")));
            }
            if point && comma {
                return Err(e(format!("{text:?} is not a number: write it without a thousands separator")));
            }
            let style = if self.sep == b',' { "decimal comma ','" } else { "decimal point '.'" };
            return Err(e(format!("{text:?} is not a number ({style})")));
        };
        let sep = match (point, comma) {
            (_, true) => b',',
            (true, false) => b'.',
            (false, false) => return Ok(x),
        };
        if sep == b',' && self.delimiter == b',' {
            return Err(e(format!(
                "{:?} is not a number: write decimals with a point, or separate columns with ';' to use decimal commas",
                text()
            )));
        }
        if self.sep == 0 {
            self.decide(sep, line, c);
        } else if self.sep != sep {
            let (this, that) = if sep == b',' { ("a decimal comma", "a decimal point") } else { ("a decimal point", "a decimal comma") };
            let (l, first) = self.first.clone().unwrap_or_default();
            return Err(e(format!(
                "{:?} has {this}, but line {l} has {that} ({first:?}): write every number with the same decimal separator",
                text()
            )));
        }
        Ok(x)
    }

    #[cold]
    fn decide(&mut self, sep: u8, line: usize, c: &[u8]) {
        self.sep = sep;
        self.first = Some((line, String::from_utf8_lossy(c).into_owned()));
    }

    /// The warning that decimal commas were read, if they were.
    pub(super) fn warning(&self) -> Option<Warning> {
        match (&self.first, self.sep) {
            (Some((line, _)), b',') => Some(Warning::DecimalComma { separator: (self.delimiter as char).to_string(), line: *line }),
            _ => None,
        }
    }
}

/// A finite number written as Rust (and every spreadsheet) writes it with a decimal point.
#[inline]
fn plain(c: &str) -> Option<f64> {
    let x: f64 = c.parse().ok()?;
    (x.is_finite() && c.len() <= limits::MAX_FIELD).then_some(x)
}

/// A finite number written with a decimal comma.
fn with_comma(c: &[u8]) -> Option<f64> {
    let mut buf = [0u8; limits::MAX_FIELD];
    let t = buf.get_mut(..c.len())?;
    for (d, s) in t.iter_mut().zip(c) {
        *d = if *s == b',' { b'.' } else { *s };
    }
    plain(std::str::from_utf8(t).ok()?)
}

/// Whether a cell reads as a number in either decimal style (a units row has none).
pub(super) fn is_number(cell: &[u8]) -> bool {
    let c = trim(cell);
    let t = String::from_utf8_lossy(c).replace(',', ".");
    t.parse::<f64>().is_ok()
}

/// A cell without surrounding blanks (and without the quotes a blank before them leaves).
#[inline]
pub(super) fn trim(cell: &[u8]) -> &[u8] {
    let c = cell.trim_ascii();
    match c {
        [b'"', inner @ .., b'"'] => inner.trim_ascii(),
        _ => c,
    }
}

const POW10: [f64; 23] =
    [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22];

/// `[sign] digits [sep digits]` (sep `.` or `,`, at most 19 digits, no exponent) → the
/// value, bit-identical to `str::parse::<f64>` (the separator read as `.`), and the
/// separator (0: none). `None` for anything else, which goes to the standard parser.
#[inline]
fn fast(c: &[u8]) -> Option<(f64, u8)> {
    let (neg, s) = match c {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, c),
    };
    let mut m = 0u64;
    let mut i = 0;
    while i < s.len() && s[i].wrapping_sub(b'0') < 10 {
        m = m.wrapping_mul(10).wrapping_add((s[i] - b'0') as u64);
        i += 1;
    }
    let int_digits = i;
    let mut sep = 0;
    let mut frac = 0;
    if i < s.len() && (s[i] == b'.' || s[i] == b',') {
        sep = s[i];
        i += 1;
        let start = i;
        while let Some(eight) = s.get(i..i + 8).and_then(|b| <[u8; 8]>::try_from(b).ok()) {
            let v = u64::from_le_bytes(eight);
            if !eight_digits(v) {
                break;
            }
            m = m.wrapping_mul(100_000_000).wrapping_add(parse_eight(v));
            i += 8;
        }
        while i < s.len() && s[i].wrapping_sub(b'0') < 10 {
            m = m.wrapping_mul(10).wrapping_add((s[i] - b'0') as u64);
            i += 1;
        }
        frac = i - start;
    }
    let digits = int_digits + frac;
    // 19 digits cannot overflow; with a mantissa ≤ 2^53 and a power ≤ 10^22 both operands
    // are exact and the one division rounds correctly (Clinger's fast path)
    if i != s.len() || digits == 0 || digits > 19 || m > 1 << 53 || frac > 22 {
        return None;
    }
    let x = if frac == 0 { m as f64 } else { m as f64 / POW10[frac] };
    Some((if neg { -x } else { x }, sep))
}

/// Whether eight bytes (little endian) are all ASCII digits.
#[inline]
fn eight_digits(v: u64) -> bool {
    let a = v.wrapping_add(0x4646_4646_4646_4646);
    let b = v.wrapping_sub(0x3030_3030_3030_3030);
    (a | b) & 0x8080_8080_8080_8080 == 0
}

/// The value of eight ASCII digits (little endian), in three multiplications.
#[inline]
fn parse_eight(v: u64) -> u64 {
    const MASK: u64 = 0x0000_00FF_0000_00FF;
    const MUL1: u64 = 0x000F_4240_0000_0064; // 100 + (1000000 << 32)
    const MUL2: u64 = 0x0000_2710_0000_0001; // 1 + (10000 << 32)
    let v = v.wrapping_sub(0x3030_3030_3030_3030);
    let v = v.wrapping_mul(10).wrapping_add(v >> 8);
    (v & MASK).wrapping_mul(MUL1).wrapping_add(((v >> 16) & MASK).wrapping_mul(MUL2)) >> 32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_agrees_with_the_standard_library() {
        let cases = [
            "0",
            "-0",
            "-0.0",
            "1",
            "+1",
            ".5",
            "5.",
            "-1.030000865",
            "0.000000001",
            "123456789012345678",
            "1234567890123456789",
            "9007199254740993",
            "9007199254740992",
            "0.1",
            "0.30000000000000004",
            "12345678.12345678",
            "-0.976528403",
            "00000000001.5",
            "0.0000000000000000000001",
            "3.14159265358979",
        ];
        for t in cases {
            let want: f64 = t.parse().expect(t);
            if let Some((got, _)) = fast(t.as_bytes()) {
                assert_eq!(got.to_bits(), want.to_bits(), "{t}");
            }
            let comma = t.replace('.', ",");
            if let Some((got, _)) = fast(comma.as_bytes()) {
                assert_eq!(got.to_bits(), want.to_bits(), "{comma}");
            }
        }
        assert!(fast(b"-1.030000865").is_some() && fast(b"12345678.12345678").is_some());
        for t in ["", "-", ".", "1e5", "1.2.3", "1,2.3", "nan", "inf", "1 2", "0x10", "1_000", "12345678901234567890"] {
            assert_eq!(fast(t.as_bytes()), None, "{t}");
        }
        assert_eq!(parse_eight(u64::from_le_bytes(*b"12345678")), 12345678);
        assert!(!eight_digits(u64::from_le_bytes(*b"1234567.")));
    }
}
