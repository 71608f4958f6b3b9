//! The reader behind [`parse`](super::parse), [`read`](super::read) and [`Stream`]:
//! lines up to the header (comments, the preamble, which delimiter), then the records
//! ([`super::records`]); docs/FORMATS.md "CSV input". Holds one line or record at a
//! time, never the text.

use super::columns::{self, Header};
use super::records::Data;
use super::{limits, lines, Parsed};
use crate::base::error::{Error, Result};
use crate::base::warning::Warning;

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
    /// A `declination` line above the header ([`Parsed::declination`]).
    declination: Option<(usize, String)>,
    /// After the header.
    data: Option<Box<Data>>,
    /// The first error: every later call returns it.
    failed: Option<Error>,
}

/// How far into the file [`binary`] looks.
const SNIFF_BYTES: usize = 4096;

/// What a chunk starting at byte `start` of the file shows of a binary file, if anything:
/// a known signature at the very start, or a NUL byte (never in text) in the first
/// [`SNIFF_BYTES`] bytes.
fn binary(start: usize, bytes: &[u8]) -> Option<&'static str> {
    if start >= SNIFF_BYTES {
        return None;
    }
    const SIGNATURES: [(&[u8], &str); 6] = [
        (b"\x89PNG", "a PNG image"),
        (b"\xff\xd8\xff", "a JPEG image"),
        (b"GIF8", "a GIF image"),
        (b"%PDF-", "a PDF document"),
        (b"PK\x03\x04", "a ZIP archive (an .xlsx workbook is one: save it as CSV)"),
        (b"\xd0\xcf\x11\xe0", "an Office document (an .xls workbook: save it as CSV)"),
    ];
    if start == 0 {
        if let Some((_, kind)) = SIGNATURES.iter().find(|(sig, _)| bytes.starts_with(sig)) {
            return Some(kind);
        }
    }
    let head = &bytes[..bytes.len().min(SNIFF_BYTES - start)];
    head.contains(&0).then_some("it has binary bytes (NUL)")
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

    /// A stream of `len` bytes in all (0: unknown), to make room for the rows once.
    pub fn with_len_hint(len: usize) -> Self {
        Stream {
            bytes: 0,
            head_bytes: 0,
            len_hint: len,
            line: vec![],
            line_no: 1,
            first: None,
            preamble: vec![],
            declination: None,
            data: None,
            failed: None,
        }
    }

    /// Reads the next bytes of the file.
    pub fn push(&mut self, bytes: &[u8]) -> Result<()> {
        if let Some(e) = &self.failed {
            return Err(e.clone());
        }
        let start = self.bytes;
        self.bytes += bytes.len();
        let utf16 = start == 0 && (bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]));
        let r = if utf16 {
            Err(Error::csv(1, None, None, "the file is UTF-16 text: save it as CSV UTF-8"))
        } else if let Some(kind) = binary(start, bytes) {
            Err(Error::csv(1, None, None, format!("not a text file: {kind}; expected CSV text (a header row such as gx,gy,gz,hx,hy,hz)")))
        } else if self.bytes > limits::MAX_BYTES {
            Err(Error::file_too_large(None, limits::MAX_BYTES))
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
        let mut parsed = d.finish(warnings)?;
        parsed.declination = self.declination;
        Ok(parsed)
    }

    fn take(&mut self, mut bytes: &[u8]) -> Result<()> {
        while self.data.is_none() && !bytes.is_empty() {
            let (part, rest, done) = match bytes.iter().position(|&c| c == b'\n') {
                Some(i) => (&bytes[..i], &bytes[i + 1..], true),
                None => (bytes, &[][..], false),
            };
            if self.line.len() + part.len() > limits::MAX_LINE {
                return Err(limits::long_line(self.line_no));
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
        if let Some(value) = declination_line(t) {
            self.declination = Some((n, value));
            return Ok(());
        }
        if t.is_empty() || t[0] == b'#' || t.iter().all(|c| b",;\t ".contains(c)) {
            return Ok(());
        }
        match lines::detect(t) {
            Some((delimiter, names)) => {
                let rest = self.len_hint.saturating_sub(self.head_bytes);
                self.data = Some(Box::new(Data::new(Header::new(n, names)?, delimiter, rest)));
            }
            None => {
                if self.first.is_none() {
                    self.first = Some((n, lines::guess_split(t)));
                }
                self.preamble.push(n);
            }
        }
        Ok(())
    }
}

/// The value of a `declination` header line (`declination,-4.2`, `declination: -4.2`,
/// `# dec = 3°`; names as the Well survey reader's), if `t` is one.
fn declination_line(t: &[u8]) -> Option<String> {
    let text = std::str::from_utf8(t).ok()?.trim_start_matches('#').trim();
    let k = text.find([',', ';', '\t', ':', '='])?;
    let name: String = text[..k].chars().filter(char::is_ascii_alphanumeric).collect::<String>().to_ascii_lowercase();
    if !matches!(name.as_str(), "declination" | "dec" | "magneticdeclination") {
        return None;
    }
    let value = text[k + 1..].trim().trim_matches([',', ';', '\t']).trim();
    (!value.is_empty()).then(|| value.trim_end_matches('°').trim().to_string())
}

#[cfg(test)]
mod tests {
    use super::declination_line;

    #[test]
    fn a_declination_line_gives_its_value() {
        assert_eq!(declination_line(b"declination,-4.2").as_deref(), Some("-4.2"));
        assert_eq!(declination_line(b"# Declination: 3.5\xc2\xb0").as_deref(), Some("3.5"));
        assert_eq!(declination_line(b"dec;12,,").as_deref(), Some("12"));
        assert_eq!(declination_line(b"dip,72"), None);
        assert_eq!(declination_line(b"declination,"), None);
        assert_eq!(declination_line(b"gx,gy,gz"), None);
    }
}
