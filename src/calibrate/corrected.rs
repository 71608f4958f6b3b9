//! The corrected readings as CSV (`calibrate --corrected`, the page's download).

use super::quality::TriadRows;
use crate::base::samples::Samples;

/// The rows as CSV, the triads replaced by their corrected readings: `line`, the table
/// angles, `gx gy gz`, `hx hy hz` (corrected), `group`.
pub fn csv(s: &Samples, g: Option<TriadRows>, h: Option<TriadRows>) -> String {
    let mut out = String::with_capacity(s.len() * 96);
    out.push_str("line");
    if s.angles.is_some() {
        out.push_str(",ai,am,ao");
    }
    if g.is_some() {
        out.push_str(",gx,gy,gz");
    }
    if h.is_some() {
        out.push_str(",hx,hy,hz");
    }
    if s.group.is_some() {
        out.push_str(",group");
    }
    out.push('\n');
    use std::fmt::Write;
    for i in 0..s.len() {
        let _ = write!(out, "{}", s.line(i));
        if let Some(a) = &s.angles {
            let _ = write!(out, ",{},{},{}", a[i][0], a[i][1], a[i][2]);
        }
        for c in [g, h].into_iter().flatten() {
            let v = c.at(i);
            let _ = write!(out, ",{:.9},{:.9},{:.9}", v.x, v.y, v.z);
        }
        if s.group.is_some() {
            let _ = write!(out, ",{}", s.group_of(i).unwrap_or(""));
        }
        out.push('\n');
    }
    out
}
