//! CSV text → samples (SPEC 5), with errors that name the line and column.
//!
//! Header row required; names case-insensitive; `,` `;` or tab (detected from the
//! header); `#` comments and blank lines ignored; decimal point `.`. Columns: `gx gy gz`
//! and/or `hx hy hz`; optional `ai am ao` (aliases `alpha_i …`, `inner middle outer`),
//! `group`; anything else is kept by name and ignored.

use crate::error::{Error, Result};
use serde::Serialize;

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

/// Parsed readings. Raw triads as read (axis mappings are applied later).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Samples {
    /// 1-based source line of each row.
    pub lines: Vec<usize>,
    pub g: Option<Vec<[f64; 3]>>,
    pub h: Option<Vec<[f64; 3]>>,
    /// Table angles (α_I, α_M, α_O) in degrees.
    pub angles: Option<Vec<[f64; 3]>>,
    /// Roll-group index per row into `group_labels` (`u32::MAX`: no group).
    pub group: Option<Vec<u32>>,
    pub group_labels: Vec<String>,
    /// Columns present but not used.
    pub ignored_columns: Vec<String>,
}

impl Samples {
    pub fn len(&self) -> usize {
        self.lines.len()
    }
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }
    /// Group label of row `i`, if any.
    pub fn group_of(&self, i: usize) -> Option<&str> {
        let id = *self.group.as_ref()?.get(i)?;
        self.group_labels.get(id as usize).map(String::as_str)
    }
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
    let delim = [',', ';', '\t']
        .into_iter()
        .max_by_key(|d| header.matches(*d).count())
        .filter(|d| header.contains(*d))
        .unwrap_or(',');
    let names: Vec<String> = header.split(delim).map(|s| s.trim().to_string()).collect();
    if names.len() > limits::MAX_COLUMNS {
        return Err(Error::TooLarge { what: format!("the header (line {header_line})"), limit: format!("{} columns", limits::MAX_COLUMNS), found: format!("{} columns", names.len()) });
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
                return Err(Error::csv(header_line, Some(j + 1), Some(n), format!("duplicate column: {n:?} means the same as {:?} (column {})", names[k], k + 1)));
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
                return Err(Error::csv(header_line, None, None, format!("required column {} is missing (the header has {})", ROLE_NAMES[t][a], have.join(", "))));
            }
            cols[t] = Some([idx[0].unwrap_or(0), idx[1].unwrap_or(0), idx[2].unwrap_or(0)]);
        }
    }
    if cols[0].is_none() && cols[1].is_none() {
        return Err(Error::csv(header_line, None, None, format!("required columns missing: need gx,gy,gz and/or hx,hy,hz (the header has {})", names.join(", "))));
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
            return Err(Error::TooLarge { what: "the CSV file".into(), limit: format!("{} rows", limits::MAX_ROWS), found: format!("more rows (line {n})") });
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
                return Err(Error::csv(n, Some(j + 1), Some(&names[j]), format!("field is {} bytes long (limit {})", label.len(), limits::MAX_FIELD)));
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

/// A signed axis permutation: body axis k = `sign[k]`·raw column `src[k]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AxisMap {
    pub src: [usize; 3],
    pub sign: [i8; 3],
}

impl AxisMap {
    pub const IDENTITY: AxisMap = AxisMap { src: [0, 1, 2], sign: [1, 1, 1] };

    /// Parses `+X+Y-Z`, `-Y-X+Z`, … (signs optional, case-insensitive).
    pub fn parse(text: &str, what: &str) -> Result<Self> {
        let bad = |why: &str| Error::input(what, format!("{text:?} is not an axis mapping ({why}); write e.g. +X+Y-Z or -Y+Z-X"));
        let mut src = [0; 3];
        let mut sign = [1i8; 3];
        let mut k = 0;
        let mut pending: i8 = 1;
        for ch in text.trim().chars() {
            match ch {
                '+' => pending = 1,
                '-' | '−' => pending = -1,
                'x' | 'X' | 'y' | 'Y' | 'z' | 'Z' => {
                    if k == 3 {
                        return Err(bad("more than three axes"));
                    }
                    src[k] = (ch.to_ascii_lowercase() as u8 - b'x') as usize;
                    sign[k] = pending;
                    pending = 1;
                    k += 1;
                }
                ' ' => {}
                _ => return Err(bad(&format!("unexpected character {ch:?}"))),
            }
        }
        if k != 3 {
            return Err(bad("it needs three axes"));
        }
        if src[0] == src[1] || src[1] == src[2] || src[0] == src[2] {
            return Err(bad("each of X, Y, Z must appear once"));
        }
        Ok(AxisMap { src, sign })
    }
    pub fn apply(&self, r: &[f64; 3]) -> [f64; 3] {
        std::array::from_fn(|k| self.sign[k] as f64 * r[self.src[k]])
    }
    /// The mapping as a matrix (body = P·raw).
    pub fn matrix(&self) -> nalgebra::Matrix3<f64> {
        let mut m = nalgebra::Matrix3::zeros();
        for k in 0..3 {
            m[(k, self.src[k])] = self.sign[k] as f64;
        }
        m
    }
    /// The nearest signed permutation to a 3×3 matrix.
    pub fn nearest(m: &nalgebra::Matrix3<f64>) -> Self {
        let mut best = (f64::MIN, AxisMap::IDENTITY);
        for perm in [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]] {
            let sign: [i8; 3] = std::array::from_fn(|k| if m[(k, perm[k])] < 0.0 { -1 } else { 1 });
            let score: f64 = (0..3).map(|k| m[(k, perm[k])].abs()).sum();
            if score > best.0 {
                best = (score, AxisMap { src: perm, sign });
            }
        }
        best.1
    }
    /// All 48 signed permutations.
    pub fn all() -> Vec<AxisMap> {
        let mut v = Vec::with_capacity(48);
        for src in [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]] {
            for s in 0..8u8 {
                let sign = std::array::from_fn(|k| if s >> k & 1 == 1 { -1 } else { 1 });
                v.push(AxisMap { src, sign });
            }
        }
        v
    }
}

impl std::fmt::Display for AxisMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for k in 0..3 {
            write!(f, "{}{}", if self.sign[k] < 0 { '-' } else { '+' }, ['X', 'Y', 'Z'][self.src[k]])?;
        }
        Ok(())
    }
}
