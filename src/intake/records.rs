//! The records under the header, read by csv-core (quoting, CRLF, line breaks in quotes):
//! readings, comments, a units row, repeated headers, a truncated last line
//! (docs/FORMATS.md "CSV input").

use super::columns::{self, Header, Slot};
use super::lines::Csv;
use super::numbers::{self, Decimals};
use super::rows::Rows;
use super::{limits, Parsed};
use crate::base::error::{Error, Oversized, Result, SizeUnit};
use crate::base::warning::Warning;
use csv_core::ReadRecordResult;

/// The rows under the header.
pub(super) struct Data {
    header: Header,
    csv: Csv,
    /// The record being read: its field bytes and field ends.
    out: Vec<u8>,
    ends: Vec<usize>,
    nout: usize,
    nend: usize,
    numbers: Decimals,
    rows: Rows,
    /// The next record is the first under a header (a units row may be).
    after_header: bool,
    units: Vec<usize>,
    repeated: Vec<usize>,
    truncated: Option<Warning>,
    /// Bytes read by csv-core, and those still expected (0: unknown).
    read: usize,
    /// csv-core's line count when the record being read began (line ends inside quotes
    /// are looked for only when a record took more than its own).
    start_line: u64,
    rest: usize,
}

/// Most fields a record may have (more is refused as a ragged row).
const MAX_FIELDS: usize = 2 * limits::MAX_COLUMNS + 2;

/// Rows read before the room for the rest is estimated.
const SAMPLE_ROWS: usize = 1024;

impl Data {
    pub(super) fn new(header: Header, delimiter: u8, rest: usize) -> Data {
        let mut csv = Csv::new(delimiter);
        // an empty line first: csv-core strips a BOM only from its first input, which here is mid-file
        let _ = csv.read_record(b"\n", &mut [0u8; 1], &mut [0usize; 1]);
        csv.set_line(header.line as u64 + 1);
        let rows = Rows::new(&header);
        Data {
            csv,
            out: vec![0; limits::MAX_LINE],
            ends: vec![0; MAX_FIELDS],
            nout: 0,
            nend: 0,
            numbers: Decimals::new(delimiter),
            rows,
            after_header: true,
            units: vec![],
            repeated: vec![],
            truncated: None,
            read: 0,
            start_line: header.line as u64 + 1,
            rest,
            header,
        }
    }

    /// Reads `input`; an empty `input` is the end of the file.
    pub(super) fn feed(&mut self, mut input: &[u8]) -> Result<()> {
        loop {
            let eof = input.is_empty();
            let (res, nin, o, e) = self.csv.read_record(input, &mut self.out[self.nout..], &mut self.ends[self.nend..]);
            let last = if nin > 0 { input[nin - 1] } else { 0 };
            input = &input[nin..];
            self.read += nin;
            self.nout += o;
            self.nend += e;
            match res {
                ReadRecordResult::Record => {
                    // the line the record starts on: its end, less the line ends inside quotes
                    let (now, ended) = (self.csv.line(), (last == b'\n') as u64);
                    let end = now.saturating_sub(ended) as usize;
                    let inside = if now.saturating_sub(self.start_line) > ended { newlines(&self.out[..self.nout]) } else { 0 };
                    let line = end.saturating_sub(inside);
                    self.start_line = now;
                    let r = self.record(line, !eof);
                    (self.nout, self.nend) = (0, 0);
                    r?;
                }
                ReadRecordResult::OutputFull => {
                    let line = (self.csv.line() as usize).saturating_sub(newlines(&self.out[..self.nout]));
                    return Err(limits::long_line(line));
                }
                ReadRecordResult::OutputEndsFull => {
                    let line = (self.csv.line() as usize).saturating_sub(newlines(&self.out[..self.nout]));
                    let m = format!("ragged row: more than {MAX_FIELDS} fields, the header has {}", self.header.names.len());
                    return Err(Error::csv(line, None, None, m));
                }
                ReadRecordResult::End => return Ok(()),
                ReadRecordResult::InputEmpty if input.is_empty() => return Ok(()),
                ReadRecordResult::InputEmpty => {}
            }
        }
    }

    fn field(&self, k: usize) -> &[u8] {
        let start = if k == 0 { 0 } else { self.ends[k - 1] };
        &self.out[start..self.ends[k]]
    }

    /// One record starting on line `line`; `terminated`: it has a line end.
    fn record(&mut self, line: usize, terminated: bool) -> Result<()> {
        let all = self.nend;
        if all == 0 || numbers::trim(self.field(0)).first() == Some(&b'#') || (0..all).all(|k| self.field(k).trim_ascii().is_empty()) {
            return Ok(()); // a comment, or an empty row of a spreadsheet
        }
        let width = self.header.names.len();
        let mut n = all;
        while n > width && self.field(n - 1).trim_ascii().is_empty() {
            n -= 1; // trailing separators
        }
        if std::mem::take(&mut self.after_header) && n <= width && self.is_units_row(n) {
            if self.header.is_repeated_by(&self.cells(n)) {
                self.repeated.push(line);
                self.after_header = true;
            } else {
                self.units.push(line);
            }
            return Ok(());
        }
        if n != width {
            if n < width && !terminated {
                self.truncated = Some(Warning::TruncatedLastLine { line, fields: n, columns: width });
                return Ok(());
            }
            let e = Error::csv(line, None, None, format!("ragged row: {n} fields, the header has {width}"));
            return self.not_a_row(line, n, e);
        }
        let mut v = [0.0f64; 11];
        let mut label = None;
        let mut run = None;
        let mut start = 0;
        for (j, (slot, &end)) in self.header.slots.iter().zip(&self.ends).enumerate() {
            match *slot {
                Slot::Value(k) => {
                    let cell = &self.out[start..end];
                    v[k] = match self.numbers.quick(cell) {
                        Some(x) => x,
                        None => match self.numbers.other(numbers::trim(cell), line, j, &self.header.names[j]) {
                            Ok(x) => x,
                            Err(e) => return self.not_a_row(line, n, e),
                        },
                    };
                }
                Slot::Group => label = Some(j),
                Slot::Run => run = Some(j),
                Slot::Skip => {}
            }
            start = end;
        }
        if self.rows.len() >= limits::MAX_ROWS {
            return Err(Error::TooLarge {
                what: Oversized::File,
                line: Some(line),
                limit: limits::MAX_ROWS as f64,
                found: None,
                unit: SizeUnit::Rows,
            });
        }
        let (out, ends) = (&self.out, &self.ends);
        let cell = |j: Option<usize>| j.map_or(&[][..], |j| numbers::trim(&out[if j == 0 { 0 } else { ends[j - 1] }..ends[j]]));
        let (label, run_label) = (cell(label), cell(run));
        for (text, slot) in [(label, Slot::Group), (run_label, Slot::Run)] {
            if text.len() > limits::MAX_FIELD {
                let j = self.header.slots.iter().position(|s| *s == slot).unwrap_or(0);
                let m = format!("field is {} bytes long (limit {})", text.len(), limits::MAX_FIELD);
                return Err(Error::csv(line, Some(j + 1), Some(&self.header.names[j]), m));
            }
        }
        if self.header.has_run && run_label.is_empty() {
            let j = self.header.slots.iter().position(|s| *s == Slot::Run).unwrap_or(0);
            return Err(Error::csv(line, Some(j + 1), Some(&self.header.names[j]), "empty run label: every shot needs its run"));
        }
        self.rows.push(line, &v, label, run_label);
        if self.rows.len() == SAMPLE_ROWS && self.rest > self.read {
            // the rest of a text of known length has about as many rows per byte as the first
            let more = (self.rest - self.read) as f64 / self.read as f64 * 1.01 * SAMPLE_ROWS as f64;
            self.rows.reserve((more as usize).min(limits::MAX_ROWS));
        }
        Ok(())
    }

    fn cells(&self, n: usize) -> Vec<String> {
        (0..n).map(|k| String::from_utf8_lossy(self.field(k)).trim().to_string()).collect()
    }

    /// Every non-empty cell non-numeric, and some reading's cell not empty: units.
    fn is_units_row(&self, n: usize) -> bool {
        let mut any = false;
        for j in 0..n {
            let c = numbers::trim(self.field(j));
            if !c.is_empty() {
                if numbers::is_number(c) {
                    return false;
                }
                any |= matches!(self.header.slots[j], Slot::Value(_));
            }
        }
        any
    }

    /// A record that is not readings: a repeated header (skipped), another header, or the
    /// error `e`.
    #[cold]
    fn not_a_row(&mut self, line: usize, n: usize, e: Error) -> Result<()> {
        let cells = self.cells(n);
        if self.header.is_repeated_by(&cells) {
            self.repeated.push(line);
            self.after_header = true;
            return Ok(());
        }
        if columns::names_a_triad(&cells) {
            return Err(Error::csv(
                line,
                None,
                None,
                format!(
                    "a header with other columns than line {}'s: files with different columns were joined here; split the file above line {line}",
                    self.header.line
                ),
            ));
        }
        Err(e)
    }

    pub(super) fn finish(self, mut warnings: Vec<Warning>) -> Result<Parsed> {
        if self.rows.is_empty() {
            return Err(Error::csv(self.header.line, None, None, "header only: the file has no data rows"));
        }
        warnings.extend(self.header.aliases.iter().cloned());
        if !self.units.is_empty() {
            warnings.push(Warning::UnitsRow { lines: self.units });
        }
        warnings.extend(self.numbers.warning());
        if !self.repeated.is_empty() {
            warnings.push(Warning::RepeatedHeader { lines: self.repeated });
        }
        warnings.extend(self.truncated);
        Ok(Parsed { samples: self.rows.into_samples(&self.header), warnings, declination: None })
    }
}

/// Line ends inside quoted fields (rare: a fast search first).
#[inline]
fn newlines(b: &[u8]) -> usize {
    if b.contains(&b'\n') {
        b.iter().filter(|&&c| c == b'\n').count()
    } else {
        0
    }
}
