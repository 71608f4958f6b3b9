//! Long runs of lines read on two threads (natively; docs/DECISIONS.md, Throughput). The
//! lines are cut into blocks of about [`BLOCK_BYTES`] at line ends; the first half of a
//! block is read by the file's reader, the second at the same time by a reader that starts
//! on its first line, and its rows are appended. Where something in the second half
//! depended on the lines before — a repeated header or units row, the decimal separator
//! decided there, an error, the row limit — it is read again in order, so that the rows,
//! warnings and messages are exactly those of one reader. After a quote character the
//! rest of the file is read in order (a line end may be inside quotes).

use super::records::Data;
use crate::error::Result;

/// Bytes per block (the second reader's rows are held until appended).
const BLOCK_BYTES: usize = 1 << 20;
/// Below this, one reader.
const MIN_BYTES: usize = 1 << 17;

/// Reads `input` as [`Data::feed`] does.
pub(super) fn feed(d: &mut Data, input: &[u8]) -> Result<()> {
    if !d.quoted && input.contains(&b'"') {
        d.quoted = true;
    }
    if d.quoted || input.len() < MIN_BYTES {
        return d.feed(input);
    }
    // the record in progress ends at the first line end
    let Some(first) = input.iter().position(|&c| c == b'\n').map(|i| i + 1) else { return d.feed(input) };
    d.feed(&input[..first])?;
    let mut rest = &input[first..];
    while rest.len() >= MIN_BYTES {
        let Some(end) = line_end_before(rest, BLOCK_BYTES.min(rest.len())) else { break };
        let (block, after) = rest.split_at(end);
        match line_end_before(block, block.len() / 2) {
            Some(mid) => halves(d, &block[..mid], &block[mid..])?,
            None => d.feed(block)?,
        }
        rest = after;
    }
    if rest.is_empty() {
        Ok(())
    } else {
        d.feed(rest)
    }
}

/// The index just after the last line end in `b[..at]`.
fn line_end_before(b: &[u8], at: usize) -> Option<usize> {
    b[..at].iter().rposition(|&c| c == b'\n').map(|i| i + 1)
}

/// `a` then `b` (whole lines), `b` read by a second reader on another thread.
fn halves(d: &mut Data, a: &[u8], b: &[u8]) -> Result<()> {
    let line = d.next_line() + a.iter().filter(|&&c| c == b'\n').count();
    let sep = d.separator();
    let mut next = d.continuation(line);
    let (first, second) = rayon::join(|| d.feed(a), || next.feed(b));
    first?;
    if second.is_ok() && d.absorb(next, sep, b.len()) {
        return Ok(());
    }
    d.feed(b) // in order: the same rows, warnings and message as one reader
}
