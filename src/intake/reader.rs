//! The reading loop behind [`parse`](super::parse), [`read`](super::read) and
//! [`Stream`]: lines up to the header (the preamble, the delimiter), then records by
//! csv-core (quoting, CRLF), with the units row, repeated headers and a truncated last
//! line (docs/FORMATS.md "CSV input"). Holds one line or record at a time, never the text.

use super::columns::{self, Header, Slot};
use super::numbers::{self, Decimals};
use super::rows::Rows;
use super::{limits, Parsed};
use crate::error::{Error, Result};
use crate::warning::Warning;
use csv_core::ReadRecordResult;

/// CSV bytes in, pushed in chunks of any size (split anywhere, even inside a UTF-8
/// character or a quoted field); [`Stream::finish`] gives the samples.
pub struct Stream {
    bytes: usize,
    /// Bytes of the lines above the header, and of the header.
    head_bytes: usize,
    /// The length of the whole input, where known (to reserve room for the rows once).
    len_hint: usize,
    /// Before the header: the line being collected, and its number.
    line: Vec<u8>,
    line_no: usize,
    /// The first line that is not a comment (for the message when no header is found).
    first: Option<(usize, Vec<String>)>,
    preamble: Vec<usize>,
    /// After the header.
    data: Option<Box<Data>>,
    /// The first error: every later call returns it.
    failed: Option<Error>,
}

impl Default for Stream {
    fn default() -> Self {
        Stream::new()
    }
}

impl Stream {
    pub fn new() -> Self {
        Stream::with_len_hint(0)
    }

    /// A stream of `len` bytes in all.
    pub(super) fn with_len_hint(len: usize) -> Self {
        Stream { bytes: 0, head_bytes: 0, len_hint: len, line: vec![], line_no: 1, first: None, preamble: vec![], data: None, failed: None }
    }

    /// Reads the next bytes of the file.
    pub fn push(&mut self, bytes: &[u8]) -> Result<()> {
        if let Some(e) = &self.failed {
            return Err(e.clone());
        }
        self.bytes += bytes.len();
        let r = if self.bytes > limits::MAX_BYTES {
            Err(Error::TooLarge {
                what: "the CSV file".into(),
                limit: format!("{} MiB", limits::MAX_BYTES >> 20),
                found: format!("more than {} MiB", limits::MAX_BYTES >> 20),
            })
        } else {
            self.take(bytes)
        };
        if let Err(e) = &r {
            self.failed = Some(e.clone());
        }
        r
    }

    /// The end of the file: the samples and what was interpreted on the way.
    pub fn finish(mut self) -> Result<Parsed> {
        if let Some(e) = self.failed.take() {
            return Err(e);
        }
        if self.data.is_none() && !self.line.is_empty() {
            self.end_line()?; // a last line without a line end
        }
        let Some(mut d) = self.data.take() else {
            return Err(match self.first {
                None => Error::csv(1, None, None, "the file is empty: expected a header row such as gx,gy,gz,hx,hy,hz"),
                Some((line, names)) => columns::no_triad(line, &names),
            });
        };
        d.feed(&[])?;
        let mut warnings = vec![];
        if !self.preamble.is_empty() {
            warnings.push(Warning::Preamble { lines: self.preamble });
        }
        d.finish(warnings)
    }

    fn take(&mut self, mut bytes: &[u8]) -> Result<()> {
        while self.data.is_none() && !bytes.is_empty() {
            let (part, rest, done) = match bytes.iter().position(|&c| c == b'\n') {
                Some(i) => (&bytes[..i], &bytes[i + 1..], true),
                None => (bytes, &[][..], false),
            };
            if self.line.len() + part.len() > limits::MAX_LINE {
                return Err(long_line(self.line_no));
            }
            self.line.extend_from_slice(part);
            self.head_bytes += part.len() + done as usize;
            bytes = rest;
            if done {
                self.end_line()?;
            }
        }
        match &mut self.data {
            // an empty input would end the file
            Some(d) if !bytes.is_empty() => d.feed(bytes),
            _ => Ok(()),
        }
    }

    /// One whole line before the header: a comment, a preamble line or the header.
    fn end_line(&mut self) -> Result<()> {
        let n = self.line_no;
        self.line_no += 1;
        let mut l = std::mem::take(&mut self.line);
        if l.last() == Some(&b'\r') {
            l.pop();
        }
        if n == 1 {
            if l.starts_with(&[0xff, 0xfe]) || l.starts_with(&[0xfe, 0xff]) {
                return Err(Error::csv(1, None, None, "the file is UTF-16 text: save it as CSV UTF-8"));
            }
            if l.starts_with("\u{feff}".as_bytes()) {
                l.drain(..3);
            }
        }
        let t = l.trim_ascii();
        if t.is_empty() || t[0] == b'#' || t.iter().all(|c| b",;\t ".contains(c)) {
            return Ok(());
        }
        match columns::detect(t) {
            Some((delimiter, names)) => {
                let rest = self.len_hint.saturating_sub(self.head_bytes);
                self.data = Some(Box::new(Data::new(Header::new(n, names)?, delimiter, rest)));
            }
            None => {
                if self.first.is_none() {
                    self.first = Some((n, columns::guess_split(t)));
                }
                self.preamble.push(n);
            }
        }
        Ok(())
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

fn long_line(line: usize) -> Error {
    Error::TooLarge {
        what: format!("line {line}"),
        limit: format!("{} bytes", limits::MAX_LINE),
        found: format!("more than {} bytes", limits::MAX_LINE),
    }
}

/// The rows under the header.
struct Data {
    header: Header,
    csv: csv_core::Reader,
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
    rest: usize,
}

/// Rows read before the room for the rest is estimated.
const SAMPLE_ROWS: usize = 1024;

impl Data {
    fn new(header: Header, delimiter: u8, rest: usize) -> Data {
        let mut csv = csv_core::ReaderBuilder::new().delimiter(delimiter).comment(Some(b'#')).build();
        // an empty line first: csv-core strips a BOM only from its first input, which here is mid-file
        let _ = csv.read_record(b"\n", &mut [0u8; 1], &mut [0usize; 1]);
        csv.set_line(header.line as u64 + 1);
        let rows = Rows::new(&header);
        Data {
            csv,
            out: vec![0; limits::MAX_LINE],
            ends: vec![0; limits::MAX_LINE + 1],
            nout: 0,
            nend: 0,
            numbers: Decimals::new(delimiter),
            rows,
            after_header: true,
            units: vec![],
            repeated: vec![],
            truncated: None,
            read: 0,
            rest,
            header,
        }
    }

    /// Reads `input`; an empty `input` is the end of the file.
    fn feed(&mut self, mut input: &[u8]) -> Result<()> {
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
                    let end = (self.csv.line() as usize).saturating_sub((last == b'\n') as usize);
                    let line = end.saturating_sub(newlines(&self.out[..self.nout]));
                    let r = self.record(line, !eof);
                    (self.nout, self.nend) = (0, 0);
                    r?;
                }
                ReadRecordResult::OutputFull | ReadRecordResult::OutputEndsFull => {
                    let line = (self.csv.line() as usize).saturating_sub(newlines(&self.out[..self.nout]));
                    return Err(long_line(line));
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
        let mut v = [0.0f64; 10];
        let mut label = None;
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
                Slot::Skip => {}
            }
            start = end;
        }
        if self.rows.len() >= limits::MAX_ROWS {
            return Err(Error::TooLarge {
                what: "the CSV file".into(),
                limit: format!("{} rows", limits::MAX_ROWS),
                found: format!("more rows (line {line})"),
            });
        }
        let (out, ends) = (&self.out, &self.ends);
        let label = label.map_or(&[][..], |j| numbers::trim(&out[if j == 0 { 0 } else { ends[j - 1] }..ends[j]]));
        if label.len() > limits::MAX_FIELD {
            let j = self.header.slots.iter().position(|s| *s == Slot::Group).unwrap_or(0);
            let m = format!("field is {} bytes long (limit {})", label.len(), limits::MAX_FIELD);
            return Err(Error::csv(line, Some(j + 1), Some(&self.header.names[j]), m));
        }
        self.rows.push(line, &v, label);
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

    fn finish(self, mut warnings: Vec<Warning>) -> Result<Parsed> {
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
        Ok(Parsed { samples: self.rows.into_samples(&self.header), warnings })
    }
}
