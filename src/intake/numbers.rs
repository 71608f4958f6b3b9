//! Numbers in cells: a decimal point, or a decimal comma where the columns are separated
//! by `;` or tabs; finite values only; messages that say how to fix a cell
//! (docs/FORMATS.md "CSV input").

use super::limits;
use crate::error::{Error, Result};
use crate::warning::Warning;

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

    /// The number in `cell` (column `col`, 0-based, named `name`) of line `line`.
    #[inline]
    pub(super) fn number(&mut self, cell: &[u8], line: usize, col: usize, name: &str) -> Result<f64> {
        let c = trim(cell);
        if let Some((x, sep)) = scan(c) {
            if (sep == 0 || sep == self.sep) && c.len() <= limits::MAX_FIELD {
                return Ok(x);
            }
        }
        self.slow(c, line, col, name)
    }

    /// Everything but a plain number in the file's decimal style: the first decimal
    /// separator, the errors.
    #[cold]
    fn slow(&mut self, c: &[u8], line: usize, col: usize, name: &str) -> Result<f64> {
        let e = |m: String| Error::csv(line, Some(col + 1), Some(name), m);
        let text = String::from_utf8_lossy(c);
        if c.is_empty() {
            return Err(e("empty cell: a number is required".into()));
        }
        if c.len() > limits::MAX_FIELD {
            return Err(e(format!("field is {} bytes long (limit {})", c.len(), limits::MAX_FIELD)));
        }
        let Some((x, sep)) = scan(c) else {
            if text.parse::<f64>().is_ok_and(|x| !x.is_finite()) {
                return Err(e(format!("{text:?} is not a finite number")));
            }
            if c.contains(&b'.') && c.contains(&b',') {
                return Err(e(format!("{text:?} is not a number: write it without a thousands separator")));
            }
            let style = if self.sep == b',' { "decimal comma ','" } else { "decimal point '.'" };
            return Err(e(format!("{text:?} is not a number ({style})")));
        };
        if sep == b',' && !matches!(self.delimiter, b';' | b'\t') {
            return Err(e(format!(
                "{text:?} is not a number: write decimals with a point, or separate columns with ';' to use decimal commas"
            )));
        }
        match &self.first {
            None => {
                self.sep = sep;
                self.first = Some((line, text.into_owned()));
                Ok(x)
            }
            Some((l, first)) => {
                let (this, that) = if sep == b',' { ("a decimal comma", "a decimal point") } else { ("a decimal point", "a decimal comma") };
                Err(e(format!(
                    "{text:?} has {this}, but line {l} has {that} ({first:?}): write every number with the same decimal separator"
                )))
            }
        }
    }

    /// The warning that decimal commas were read, if they were.
    pub(super) fn warning(&self) -> Option<Warning> {
        match (&self.first, self.sep) {
            (Some((line, _)), b',') => {
                Some(Warning::DecimalComma { separator: (self.delimiter as char).to_string(), line: *line })
            }
            _ => None,
        }
    }
}

/// Whether a cell reads as a number in either decimal style (a units row has none).
pub(super) fn is_number(cell: &[u8]) -> bool {
    let c = trim(cell);
    scan(c).is_some() || std::str::from_utf8(c).is_ok_and(|t| t.parse::<f64>().is_ok())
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

/// `[sign] digits [sep digits] [e [sign] digits]` (at least one digit, `sep` `.` or `,`)
/// → its value, bit-identical to `str::parse::<f64>` (with `,` read as `.`), and the
/// separator (0 if none). `None` for anything else (`nan`, `inf` and text included).
#[inline]
fn scan(b: &[u8]) -> Option<(f64, u8)> {
    let (neg, mut i) = match b.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let (mut mant, mut sig, mut digits, mut exp) = (0u64, 0usize, 0usize, 0i64);
    let mut sep = 0u8;
    let mut frac = false;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_digit() {
            digits += 1;
            if mant != 0 || c != b'0' {
                sig += 1;
                // past 19 digits the value only goes to the exact path below
                mant = mant.wrapping_mul(10).wrapping_add((c - b'0') as u64);
            }
            exp -= frac as i64;
        } else if (c == b'.' || c == b',') && !frac {
            frac = true;
            sep = c;
        } else {
            break;
        }
        i += 1;
    }
    if digits == 0 {
        return None;
    }
    if i < b.len() && (b[i] | 0x20) == b'e' {
        i += 1;
        let eneg = match b.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let start = i;
        let mut e = 0i64;
        while i < b.len() && b[i].is_ascii_digit() {
            e = (e * 10 + (b[i] - b'0') as i64).min(1 << 20);
            i += 1;
        }
        if i == start {
            return None;
        }
        exp += if eneg { -e } else { e };
    }
    if i != b.len() {
        return None;
    }
    // exact operands, one correctly rounded operation (Clinger's fast path)
    let x = if mant == 0 {
        0.0
    } else if sig <= 19 && mant <= 1 << 53 && (-22..=22).contains(&exp) {
        let m = mant as f64;
        if exp >= 0 {
            m * POW10[exp as usize]
        } else {
            m / POW10[(-exp) as usize]
        }
    } else {
        return exact(b, sep).map(|x| (x, sep));
    };
    Some((if neg { -x } else { x }, sep))
}

/// The correctly rounded value by the standard library (the decimal comma as a point).
#[cold]
fn exact(b: &[u8], sep: u8) -> Option<f64> {
    let mut buf = [0u8; limits::MAX_FIELD];
    let t = buf.get_mut(..b.len())?;
    t.copy_from_slice(b);
    if sep == b',' {
        t.iter_mut().filter(|c| **c == b',').for_each(|c| *c = b'.');
    }
    std::str::from_utf8(t).ok()?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scan_agrees_with_the_standard_library() {
        let cases = [
            "0", "-0", "-0.0", "1", "+1", ".5", "5.", "-1.030000865", "0.000000001", "123456789012345678", "1234567890123456789012",
            "9007199254740993", "1e5", "1E-5", "2.5e+300", "1e-400", "4.9e-324", "0.1", "0.30000000000000004", "17976931348623157e292",
            "00000000000000000000000000001.5", "1.7976931348623157e308",
        ];
        for t in cases {
            let want: f64 = t.parse().expect(t);
            let (got, _) = scan(t.as_bytes()).expect(t);
            assert_eq!(got.to_bits(), want.to_bits(), "{t}");
            let comma = t.replace('.', ",");
            assert_eq!(scan(comma.as_bytes()).map(|x| x.0.to_bits()), Some(want.to_bits()), "{comma}");
        }
        for t in ["", "-", ".", "e5", "1e", "1.2.3", "1,2.3", "nan", "inf", "1 2", "0x10", "1_000"] {
            assert_eq!(scan(t.as_bytes()), None, "{t}");
        }
    }
}
