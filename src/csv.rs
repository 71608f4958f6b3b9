//! CSV text → samples (SPEC 5), with errors that name the line and column.
//!
//! Header row required; names case-insensitive; `,` `;` or tab (detected from the
//! header); `#` comments and blank lines ignored; decimal point `.`. Columns: `gx gy gz`
//! and/or `hx hy hz`; optional `ai am ao` (aliases `alpha_i …`, `inner middle outer`),
//! `group`; anything else is kept by name and ignored.

pub use crate::axes::AxisMap;
use crate::error::{Error, Result};
pub use crate::samples::Samples;

/// Documented input limits (README "Limits").
pub mod limits {
    /// Largest CSV text accepted (bytes).
    pub const MAX_BYTES: usize = 128 * 1024 * 1024;
    /// Most data rows.
    pub const MAX_ROWS: usize = 2_000_000;
    /// Longest line (bytes).
    pub const MAX_LINE: usize = 4096;
    /// Widest field (bytes).
    pub const MAX_FIELD: usize = 256;
    /// Most columns.
    pub const MAX_COLUMNS: usize = 64;
}

#[derive(Clone, Copy, PartialEq)]
enum Role {
    G(usize),
    H(usize),
    Angle(usize),
    Group,
    Ignored,
}

fn role(name: &str) -> Role {
    match name.to_ascii_lowercase().as_str() {
        "gx" => Role::G(0),
        "gy" => Role::G(1),
        "gz" => Role::G(2),
        "hx" => Role::H(0),
        "hy" => Role::H(1),
        "hz" => Role::H(2),
        "ai" | "alpha_i" | "inner" => Role::Angle(0),
        "am" | "alpha_m" | "middle" => Role::Angle(1),
        "ao" | "alpha_o" | "outer" => Role::Angle(2),
        "group" => Role::Group,
        _ => Role::Ignored,
    }
}

const ROLE_NAMES: [[&str; 3]; 3] = [["gx", "gy", "gz"], ["hx", "hy", "hz"], ["ai", "am", "ao"]];

fn is_skipped(line: &str) -> bool {
    let t = line.trim();
    t.is_empty() || t.starts_with('#')
}

/// Parses CSV text into [`Samples`].
pub fn parse(text: &str) -> Result<Samples> {
    if text.len() > limits::MAX_BYTES {
        return Err(Error::TooLarge {
            what: "the CSV file".into(),
            limit: format!("{} MiB", limits::MAX_BYTES >> 20),
            found: format!("{:.1} MiB", text.len() as f64 / 1048576.0),
        });
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut all = text.split('\n').enumerate().map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)));
    let (header_line, header) = loop {
        match all.next() {
            None => return Err(Error::csv(1, None, None, "the file is empty: expected a header row such as gx,gy,gz,hx,hy,hz")),
            Some((n, l)) if l.len() > limits::MAX_LINE => return Err(long_line(n, l.len())),
            Some((_, l)) if is_skipped(l) => continue,
            Some(x) => break x,
        }
    };
    let delim = [',', ';', '\t'].into_iter().max_by_key(|d| header.matches(*d).count()).filter(|d| header.contains(*d)).unwrap_or(',');
    let names: Vec<String> = header.split(delim).map(|s| s.trim().to_string()).collect();
    if names.len() > limits::MAX_COLUMNS {
        return Err(Error::TooLarge {
            what: format!("the header (line {header_line})"),
            limit: format!("{} columns", limits::MAX_COLUMNS),
            found: format!("{} columns", names.len()),
        });
    }
    let roles: Vec<Role> = names.iter().map(|n| role(n)).collect();
    for (j, n) in names.iter().enumerate() {
        if n.is_empty() && j + 1 < names.len() {
            return Err(Error::csv(header_line, Some(j + 1), None, "empty column name in the header"));
        }
        if let Some(k) = names[..j].iter().position(|m| m.eq_ignore_ascii_case(n) && !m.is_empty()) {
            return Err(Error::csv(header_line, Some(j + 1), Some(n), format!("duplicate column: {n:?} is also column {}", k + 1)));
        }
        if roles[j] != Role::Ignored {
            if let Some(k) = roles[..j].iter().position(|r| *r == roles[j]) {
                return Err(Error::csv(
                    header_line,
                    Some(j + 1),
                    Some(n),
                    format!("duplicate column: {n:?} means the same as {:?} (column {})", names[k], k + 1),
                ));
            }
        }
    }
    let find = |r: Role| roles.iter().position(|x| *x == r);
    // a triad (or the angles) is present when any of its columns is; then all three are required
    let mut cols: [Option<[usize; 3]>; 3] = [None, None, None];
    for (t, make) in [Role::G as fn(usize) -> Role, Role::H, Role::Angle].into_iter().enumerate() {
        let idx: Vec<Option<usize>> = (0..3).map(|a| find(make(a))).collect();
        if idx.iter().any(Option::is_some) {
            if let Some(a) = idx.iter().position(Option::is_none) {
                let have: Vec<&str> = (0..3).filter(|&a| idx[a].is_some()).map(|a| ROLE_NAMES[t][a]).collect();
                return Err(Error::csv(
                    header_line,
                    None,
                    None,
                    format!("required column {} is missing (the header has {})", ROLE_NAMES[t][a], have.join(", ")),
                ));
            }
            cols[t] = Some([idx[0].unwrap_or(0), idx[1].unwrap_or(0), idx[2].unwrap_or(0)]);
        }
    }
    if cols[0].is_none() && cols[1].is_none() {
        return Err(Error::csv(
            header_line,
            None,
            None,
            format!("required columns missing: need gx,gy,gz and/or hx,hy,hz (the header has {})", names.join(", ")),
        ));
    }
    let group_col = find(Role::Group);
    let mut s = Samples {
        ignored_columns: names.iter().zip(&roles).filter(|(n, r)| **r == Role::Ignored && !n.is_empty()).map(|(n, _)| n.clone()).collect(),
        ..Default::default()
    };
    let mut tri: [Vec<[f64; 3]>; 3] = [vec![], vec![], vec![]];
    let mut groups: Vec<u32> = vec![];
    let mut label_ids: std::collections::HashMap<String, u32> = std::collections::HashMap::new();
    let mut fields: Vec<&str> = Vec::with_capacity(names.len());
    for (n, line) in all {
        if line.len() > limits::MAX_LINE {
            return Err(long_line(n, line.len()));
        }
        if is_skipped(line) {
            continue;
        }
        if s.lines.len() >= limits::MAX_ROWS {
            return Err(Error::TooLarge {
                what: "the CSV file".into(),
                limit: format!("{} rows", limits::MAX_ROWS),
                found: format!("more rows (line {n})"),
            });
        }
        fields.clear();
        fields.extend(line.split(delim).map(str::trim));
        // a trailing empty field past the header is tolerated (trailing delimiter)
        while fields.len() > names.len() && fields.last() == Some(&"") {
            fields.pop();
        }
        if fields.len() != names.len() {
            return Err(Error::csv(n, None, None, format!("ragged row: {} fields, the header has {}", fields.len(), names.len())));
        }
        for (t, c) in cols.iter().enumerate() {
            if let Some(c) = c {
                let mut v = [0.0; 3];
                for a in 0..3 {
                    v[a] = number(fields[c[a]], n, c[a], &names[c[a]])?;
                }
                tri[t].push(v);
            }
        }
        if let Some(j) = group_col {
            let label = fields[j];
            if label.len() > limits::MAX_FIELD {
                return Err(Error::csv(
                    n,
                    Some(j + 1),
                    Some(&names[j]),
                    format!("field is {} bytes long (limit {})", label.len(), limits::MAX_FIELD),
                ));
            }
            groups.push(if label.is_empty() {
                u32::MAX
            } else {
                match label_ids.get(label) {
                    Some(&k) => k,
                    None => {
                        s.group_labels.push(label.to_string());
                        let k = (s.group_labels.len() - 1) as u32;
                        label_ids.insert(label.to_string(), k);
                        k
                    }
                }
            });
        }
        s.lines.push(n);
    }
    if s.lines.is_empty() {
        return Err(Error::csv(header_line, None, None, "header only: the file has no data rows"));
    }
    let [g, h, a] = tri;
    s.g = cols[0].map(|_| g);
    s.h = cols[1].map(|_| h);
    s.angles = cols[2].map(|_| a);
    s.group = group_col.map(|_| groups);
    Ok(s)
}

fn long_line(n: usize, len: usize) -> Error {
    Error::TooLarge { what: format!("line {n}"), limit: format!("{} bytes", limits::MAX_LINE), found: format!("{len} bytes") }
}

fn number(field: &str, line: usize, col: usize, name: &str) -> Result<f64> {
    let e = |m: String| Error::csv(line, Some(col + 1), Some(name), m);
    if field.is_empty() {
        return Err(e("empty cell: a number is required".into()));
    }
    if field.len() > limits::MAX_FIELD {
        return Err(e(format!("field is {} bytes long (limit {})", field.len(), limits::MAX_FIELD)));
    }
    let x: f64 = field.parse().map_err(|_| e(format!("{field:?} is not a number (decimal point '.')")))?;
    if !x.is_finite() {
        return Err(e(format!("{field:?} is not a finite number")));
    }
    Ok(x)
}
