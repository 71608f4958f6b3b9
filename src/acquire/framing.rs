//! Bytes off the wire → readings: lines cut wherever a chunk ends (mid-line, mid-UTF-8
//! character), a fixed prefix stripped, a header naming the columns as the intake names
//! a file's (or the columns given), a `t` column as the time base (else the arrival time
//! of the chunk). Every line that is not a reading is counted and named, never fatal
//! (SPEC §12 "Framing").

use crate::base::error::{Error, Parameter, Result};
use crate::intake::fields::{self, Column, Numbers, Separator};
use crate::intake::limits::MAX_LINE;

/// One reading as framed.
#[derive(Debug, Clone, PartialEq)]
pub struct Reading {
    /// Its line of the stream (1-based).
    pub line: usize,
    /// Seconds: the `t` column, else the arrival time.
    pub t: f64,
    pub g: [f64; 3],
    pub h: [f64; 3],
    pub temp: Option<f64>,
}

/// A line that is not a reading, and why.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Refusal {
    /// Its line of the stream (1-based).
    pub line: usize,
    pub message: String,
}

/// What a line gave.
#[derive(Debug, Clone, PartialEq)]
pub enum Framed {
    Reading(Reading),
    Refused(Refusal),
    /// The header line (or the columns given) that names the readings' columns.
    Header {
        line: usize,
        names: Vec<String>,
    },
}

/// Where each reading value is in a line's fields.
#[derive(Debug, Clone)]
struct Layout {
    sep: Option<Separator>,
    names: Vec<String>,
    g: [usize; 3],
    h: [usize; 3],
    temp: Option<usize>,
    time: Option<usize>,
}

impl Layout {
    /// The layout of these names: both triads required; line `line` for the message.
    fn new(names: Vec<String>, sep: Option<Separator>, line: usize) -> std::result::Result<Layout, String> {
        let (mut g, mut h) = ([None; 3], [None; 3]);
        let (mut temp, mut time) = (None, None);
        for (j, n) in names.iter().enumerate() {
            let slot = match fields::column_of(n) {
                Column::G(a) => &mut g[a],
                Column::H(a) => &mut h[a],
                Column::Temp => &mut temp,
                Column::Time => &mut time,
                _ => continue,
            };
            if slot.is_some() {
                return Err(format!("line {line}: two columns name the same value ({n:?} is the second)"));
            }
            *slot = Some(j);
        }
        let all = |t: [Option<usize>; 3]| -> Option<[usize; 3]> { Some([t[0]?, t[1]?, t[2]?]) };
        match (all(g), all(h)) {
            (Some(g), Some(h)) => Ok(Layout { sep, names, g, h, temp, time }),
            _ => Err(format!("line {line}: the header needs gx,gy,gz and hx,hy,hz (it has {})", names.join(", "))),
        }
    }
}

/// The framing options (`--columns`, `--prefix`).
#[derive(Debug, Clone, Default)]
pub struct Framing {
    /// Names of headerless numeric lines, e.g. `gx,gy,gz,hx,hy,hz,temp`.
    pub columns: Option<String>,
    /// Text stripped from the start of each line (`Raw:`).
    pub prefix: Option<String>,
}

/// Lines in, readings out.
pub struct Framer {
    prefix: Option<String>,
    layout: Option<Layout>,
    numbers: Option<Numbers>,
    /// The bytes of the line not yet ended.
    pending: Vec<u8>,
    /// The pending line grew past the limit: the rest of it is dropped.
    overlong: bool,
    line: usize,
}

impl Framer {
    /// A framer; the columns given are checked here.
    pub fn new(f: &Framing) -> Result<Framer> {
        let layout = match &f.columns {
            Some(c) => {
                let names: Vec<String> = c.split([',', ' ', ';']).map(str::trim).filter(|s| !s.is_empty()).map(str::to_string).collect();
                Some(
                    Layout::new(names, None, 0)
                        .map_err(|m| Error::input(Parameter::Columns, m.replace("line 0: the header", "the columns")))?,
                )
            }
            None => None,
        };
        let prefix = f.prefix.as_ref().filter(|p| !p.is_empty()).cloned();
        Ok(Framer { prefix, layout, numbers: None, pending: vec![], overlong: false, line: 0 })
    }

    /// Lines read so far (ended ones).
    pub fn lines(&self) -> usize {
        self.line
    }

    /// The column names in use, once known.
    pub fn names(&self) -> Option<&[String]> {
        self.layout.as_ref().map(|l| l.names.as_slice())
    }

    /// The next bytes, arrived at `arrival` seconds: what the lines they end gave.
    pub fn push(&mut self, bytes: &[u8], arrival: f64, out: &mut Vec<Framed>) {
        let mut rest = bytes;
        while let Some(i) = rest.iter().position(|&c| c == b'\n') {
            self.append(&rest[..i]);
            rest = &rest[i + 1..];
            let line = std::mem::take(&mut self.pending);
            let overlong = std::mem::take(&mut self.overlong);
            self.end_line(&line, overlong, arrival, out);
        }
        self.append(rest);
    }

    /// The end of the stream: a line left without its end is refused (the stream stopped
    /// mid-line).
    pub fn finish(&mut self, out: &mut Vec<Framed>) {
        if !self.pending.is_empty() && !self.pending.trim_ascii().is_empty() {
            self.line += 1;
            out.push(Framed::Refused(Refusal { line: self.line, message: "the stream stopped in the middle of this line".into() }));
        }
        self.pending.clear();
    }

    fn append(&mut self, part: &[u8]) {
        if self.pending.len() + part.len() > MAX_LINE {
            self.overlong = true;
            return;
        }
        self.pending.extend_from_slice(part);
    }

    fn end_line(&mut self, raw: &[u8], overlong: bool, arrival: f64, out: &mut Vec<Framed>) {
        self.line += 1;
        let n = self.line;
        let refuse = |m: String| Framed::Refused(Refusal { line: n, message: m });
        if overlong {
            return out.push(refuse(format!("longer than {MAX_LINE} bytes: not a reading line")));
        }
        let Ok(text) = std::str::from_utf8(raw) else {
            return out.push(refuse("garbage bytes (not UTF-8 text)".into()));
        };
        if text.contains('\0') || text.chars().any(|c| c.is_control() && c != '\t' && c != '\r') {
            return out.push(refuse("garbage bytes (control characters)".into()));
        }
        let mut text = text.trim_start_matches('\u{feff}').trim();
        if let Some(p) = &self.prefix {
            match text.strip_prefix(p.as_str()) {
                Some(t) => text = t.trim(),
                None if self.layout.is_some() => return out.push(refuse(format!("no {p:?} prefix"))),
                None => {}
            }
        }
        if text.is_empty() || text.starts_with('#') {
            return;
        }
        if let Some((sep, names)) = fields::header_of(text) {
            let repeated = self.layout.as_ref().is_some_and(|l| l.names.iter().zip(&names).all(|(a, b)| a.eq_ignore_ascii_case(b)));
            if repeated {
                return;
            }
            match Layout::new(names.clone(), Some(sep), n) {
                Ok(l) => {
                    self.numbers = Some(Numbers::new(sep));
                    self.layout = Some(l);
                    out.push(Framed::Header { line: n, names });
                }
                Err(m) => out.push(refuse(m)),
            }
            return;
        }
        let Some(layout) = &mut self.layout else {
            return out.push(refuse("before any header: a header line (gx,gy,gz,hx,hy,hz) or --columns is needed".into()));
        };
        let sep = *layout.sep.get_or_insert_with(|| Separator::of_line(text));
        let numbers = self.numbers.get_or_insert_with(|| Numbers::new(sep));
        let cells = fields::split(text, sep);
        if cells.len() != layout.names.len() {
            let m = format!("{} fields, the columns are {} ({})", cells.len(), layout.names.len(), layout.names.join(","));
            return out.push(refuse(m));
        }
        match read(layout, numbers, &cells, n, arrival) {
            Ok(r) => out.push(Framed::Reading(r)),
            Err(e) => out.push(refuse(e.to_string())),
        }
    }
}

/// The reading of one line's cells.
fn read(l: &Layout, numbers: &mut Numbers, cells: &[String], line: usize, arrival: f64) -> Result<Reading> {
    let mut num = |j: usize| numbers.read(&cells[j], line, j, &l.names[j]);
    let mut triad = |idx: [usize; 3]| -> Result<[f64; 3]> { Ok([num(idx[0])?, num(idx[1])?, num(idx[2])?]) };
    let g = triad(l.g)?;
    let h = triad(l.h)?;
    let mut num = |j: usize| numbers.read(&cells[j], line, j, &l.names[j]);
    let temp = l.temp.map(&mut num).transpose()?;
    let t = l.time.map(&mut num).transpose()?.unwrap_or(arrival);
    Ok(Reading { line, t, g, h, temp })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(f: &Framing, chunks: &[&[u8]]) -> Vec<Framed> {
        let mut fr = Framer::new(f).unwrap();
        let mut out = vec![];
        for (k, c) in chunks.iter().enumerate() {
            fr.push(c, k as f64, &mut out);
        }
        fr.finish(&mut out);
        out
    }

    fn readings(v: &[Framed]) -> Vec<&Reading> {
        v.iter().filter_map(|f| if let Framed::Reading(r) = f { Some(r) } else { None }).collect()
    }

    fn refusals(v: &[Framed]) -> Vec<&Refusal> {
        v.iter().filter_map(|f| if let Framed::Refused(r) = f { Some(r) } else { None }).collect()
    }

    #[test]
    fn a_header_and_lines_split_anywhere_give_the_readings() {
        let text = "t;Gx [g];gy;gz;Bx;by;bz;temp\n0,05;0,1;0,2;0,9;1;2;3;25\r\n0,10;0,1;0,2;0,9;1;2;3;25\n".as_bytes();
        for cut in 0..text.len() {
            let out = frame(&Framing::default(), &[&text[..cut], &text[cut..]]);
            let r = readings(&out);
            assert_eq!(r.len(), 2, "cut at {cut}");
            assert_eq!((r[1].t, r[1].g, r[1].h, r[1].temp), (0.1, [0.1, 0.2, 0.9], [1.0, 2.0, 3.0], Some(25.0)));
            assert!(refusals(&out).is_empty());
        }
    }

    #[test]
    fn columns_prefix_and_spaces() {
        let f = Framing { columns: Some("gx,gy,gz,hx,hy,hz".into()), prefix: Some("Raw:".into()) };
        let out = frame(&f, &[b"Raw: 1 2 3 4 5 6\nRaw:1  2 3 4 5 6.5\n"]);
        let r = readings(&out);
        assert_eq!(r.len(), 2);
        assert_eq!(r[1].h[2], 6.5);
        assert_eq!(r[0].t, 0.0, "the arrival time without a t column");
        assert!(Framer::new(&Framing { columns: Some("gx,gy".into()), prefix: None }).is_err());
    }

    #[test]
    fn utf8_split_inside_a_character() {
        let text = "# température °C\ngx,gy,gz,hx,hy,hz\n1,2,3,4,5,6\n".as_bytes();
        let cut = text.iter().position(|&c| c == 0xc2).unwrap() + 1;
        let out = frame(&Framing::default(), &[&text[..cut], &text[cut..]]);
        assert_eq!(readings(&out).len(), 1);
        assert!(refusals(&out).is_empty());
    }

    #[test]
    fn every_kind_of_bad_line_is_counted_and_named() {
        let text: &[u8] = b"1,2,3\ngx,gy,gz,hx,hy,hz\n\xff\xfe\x00garbage\n1,2,3,4,5\n1,2,3,4,5,6,7\n1,2,x,4,5,6\n1,2,3,4,5,6\n1,2,3";
        let out = frame(&Framing::default(), &[text]);
        let bad = refusals(&out);
        let words: Vec<&str> = bad.iter().map(|b| b.message.as_str()).collect();
        assert_eq!(bad.iter().map(|b| b.line).collect::<Vec<_>>(), [1, 3, 4, 5, 6, 8], "{words:?}");
        assert!(words[0].contains("before any header"));
        assert!(words[1].contains("garbage"));
        assert!(words[2].contains("5 fields") && words[3].contains("7 fields"));
        assert!(words[4].contains("not a number") && words[4].contains("column 3"), "{}", words[4]);
        assert!(words[5].contains("stopped"));
        assert_eq!(readings(&out).len(), 1);
    }
}
