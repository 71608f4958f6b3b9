//! One line before the header: csv-core readers (kept for reuse), the fields of a line,
//! and which delimiter a header uses.

use super::columns::{key, role};
use std::cell::RefCell;

thread_local! {
    /// Built readers, by delimiter: building one takes longer than reading a small file,
    /// and csv-core's `Reader::clone` does not copy the built tables.
    static READERS: RefCell<Vec<(u8, csv_core::Reader)>> = const { RefCell::new(Vec::new()) };
}

/// A csv-core reader for `delimiter` with `#` comments and `\n` line ends, as new; back to
/// the pool when dropped.
pub(super) struct Csv {
    delimiter: u8,
    reader: Option<csv_core::Reader>,
}

impl Csv {
    pub(super) fn new(delimiter: u8) -> Csv {
        let pooled = READERS
            .try_with(|p| p.try_borrow_mut().ok().and_then(|mut p| p.iter().rposition(|r| r.0 == delimiter).map(|k| p.swap_remove(k).1)))
            .ok()
            .flatten();
        let reader = pooled.map_or_else(
            // records end at '\n' only, as lines are counted; the '\r' of CRLF is trimmed with the blanks
            || csv_core::ReaderBuilder::new().delimiter(delimiter).comment(Some(b'#')).terminator(csv_core::Terminator::Any(b'\n')).build(),
            |mut r| {
                r.reset();
                r
            },
        );
        Csv { delimiter, reader: Some(reader) }
    }
}

impl Csv {
    pub(super) fn read_record(
        &mut self,
        input: &[u8],
        output: &mut [u8],
        ends: &mut [usize],
    ) -> (csv_core::ReadRecordResult, usize, usize, usize) {
        match &mut self.reader {
            Some(r) => r.read_record(input, output, ends),
            None => (csv_core::ReadRecordResult::End, 0, 0, 0), // only after drop
        }
    }

    pub(super) fn line(&self) -> u64 {
        self.reader.as_ref().map_or(0, |r| r.line())
    }

    pub(super) fn set_line(&mut self, line: u64) {
        if let Some(r) = &mut self.reader {
            r.set_line(line);
        }
    }
}

impl Drop for Csv {
    fn drop(&mut self) {
        if let Some(r) = self.reader.take() {
            let d = self.delimiter;
            let _ = READERS.try_with(|p| {
                if let Ok(mut p) = p.try_borrow_mut() {
                    if p.len() < 8 {
                        p.push((d, r));
                    }
                }
            });
        }
    }
}

/// The fields of one line split at `delimiter`, quotes removed (RFC 4180), trimmed.
pub(super) fn split(line: &[u8], delimiter: u8) -> Vec<String> {
    let mut r = Csv::new(delimiter);
    let mut out = vec![0u8; line.len() + 1];
    let mut ends = vec![0usize; line.len() + 2];
    let (mut input, mut nout, mut nend) = (line, 0, 0);
    // an empty input ends the record (the line has no terminator)
    loop {
        let (res, nin, o, e) = r.read_record(input, &mut out[nout..], &mut ends[nend..]);
        input = &input[nin..];
        nout += o;
        nend += e;
        if res != csv_core::ReadRecordResult::InputEmpty {
            break;
        }
    }
    let mut start = 0;
    ends[..nend]
        .iter()
        .map(|&end| {
            let f = String::from_utf8_lossy(out.get(start..end).unwrap_or_default()).trim().to_string();
            start = end;
            f
        })
        .collect()
}

/// The header a line is, if it names a triad: its delimiter (`,` `;` or tab, the one
/// that finds the most triad columns) and names.
pub(super) fn detect(line: &[u8]) -> Option<(u8, Vec<String>)> {
    let mut best: Option<(usize, usize, u8, Vec<String>)> = None;
    for d in [b',', b';', b'\t'] {
        if d != b',' && !line.contains(&d) {
            continue;
        }
        let names = split(line, d);
        let triad = names.iter().filter(|n| role(&key(n)).is_triad()).count();
        if triad > 0 && best.as_ref().is_none_or(|b| (triad, names.len()) > (b.0, b.1)) {
            best = Some((triad, names.len(), d, names));
        }
    }
    best.map(|(_, _, d, names)| (d, names))
}

/// The fields of a line that is not a header, split at its most frequent delimiter (for
/// the message when no header is found).
pub(super) fn guess_split(line: &[u8]) -> Vec<String> {
    let d = [b',', b';', b'\t'].into_iter().max_by_key(|d| line.iter().filter(|c| *c == d).count()).unwrap_or(b',');
    split(line, d)
}
