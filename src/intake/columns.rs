//! Column names → what each column holds: the aliases, units in brackets, the checks on a
//! header (docs/FORMATS.md "CSV input").

use super::limits;
use crate::base::error::{Error, Oversized, Result, SizeUnit};
use crate::base::params::Sensor;
use crate::base::warning::Warning;

/// What a column holds.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Role {
    G(usize),
    H(usize),
    Angle(usize),
    Temp,
    Group,
    /// Measured depth (metres, or feet with a `[ft]` unit) and the survey run.
    Md,
    Run,
    Ignored,
}

impl Role {
    pub(super) fn is_triad(self) -> bool {
        matches!(self, Role::G(_) | Role::H(_))
    }
    /// In words, for the message about two columns with one role.
    fn describe(self) -> String {
        const AXIS: [char; 3] = ['x', 'y', 'z'];
        const ANGLE: [&str; 3] = ["inner", "middle", "outer"];
        match self {
            Role::G(a) => format!("the accelerometer {} axis", AXIS[a]),
            Role::H(a) => format!("the magnetometer {} axis", AXIS[a]),
            Role::Angle(a) => format!("the {} table angle", ANGLE[a]),
            Role::Temp => "the temperature".into(),
            Role::Group => "the roll group".into(),
            Role::Md => "the measured depth".into(),
            Role::Run => "the survey run".into(),
            Role::Ignored => "nothing".into(),
        }
    }
}

/// A column name as compared: trimmed, lower case, without units in brackets (`Gx [g]`,
/// `Temp (°C)`).
pub(super) fn key(name: &str) -> String {
    let mut s = name.trim();
    if let Some(inner) = s.strip_prefix('"').and_then(|t| t.strip_suffix('"')) {
        s = inner.trim();
    }
    if let Some(open) = s.rfind(['[', '(']) {
        let close = if s[open..].starts_with('[') { ']' } else { ')' };
        if open > 0 && s.ends_with(close) {
            s = s[..open].trim_end();
        }
    }
    s.to_ascii_lowercase()
}

/// Whether a column name carries a unit of feet in brackets (`MD [ft]`, `depth (feet)`).
fn is_feet(name: &str) -> bool {
    let n = name.trim().trim_matches('"').to_ascii_lowercase();
    ["[ft]", "(ft)", "[feet]", "(feet)", "[ft.]", "(ft.)"].iter().any(|u| n.replace(' ', "").ends_with(u))
}

/// The role of a column from its [`key`].
pub(super) fn role(key: &str) -> Role {
    let axis = |t: &str| ["x", "y", "z"].iter().position(|a| *a == t);
    match key {
        "gx" | "ax" => Role::G(0),
        "gy" | "ay" => Role::G(1),
        "gz" | "az" => Role::G(2),
        "hx" | "bx" | "mx" => Role::H(0),
        "hy" | "by" | "my" => Role::H(1),
        "hz" | "bz" | "mz" => Role::H(2),
        "ai" | "alpha_i" | "inner" => Role::Angle(0),
        "am" | "alpha_m" | "middle" => Role::Angle(1),
        "ao" | "alpha_o" | "outer" => Role::Angle(2),
        "temp" | "temperature" | "temp_c" | "t_c" => Role::Temp,
        "group" => Role::Group,
        "md" | "depth" | "measured_depth" | "measured depth" => Role::Md,
        "run" => Role::Run,
        _ => {
            // accel_x, acc_x, mag_x (also with ' ', '.', '-' or nothing before the axis)
            for (prefix, make) in [("accel", Role::G as fn(usize) -> Role), ("acc", Role::G), ("mag", Role::H)] {
                if let Some(rest) = key.strip_prefix(prefix) {
                    let rest = rest.strip_prefix(['_', ' ', '.', '-']).unwrap_or(rest);
                    if let Some(a) = axis(rest) {
                        return make(a);
                    }
                }
            }
            Role::Ignored
        }
    }
}

/// Whether some of these names are those of a triad's column (a header, not a preamble line).
pub(super) fn names_a_triad(names: &[String]) -> bool {
    names.iter().any(|n| role(&key(n)).is_triad())
}

/// Where a cell goes.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Slot {
    /// Index into a row's values: g 0–2, h 3–5, angles 6–8, temperature 9, md 10.
    Value(usize),
    Group,
    Run,
    Skip,
}

/// A checked header.
pub(super) struct Header {
    pub line: usize,
    /// As written (trimmed), trailing empty names dropped.
    pub names: Vec<String>,
    pub keys: Vec<String>,
    pub slots: Vec<Slot>,
    /// Which of g, h, angles, temperature the file has.
    pub has: [bool; 4],
    pub has_group: bool,
    /// Whether the file has measured depths (in feet: `md [ft]`) and survey runs.
    pub has_md: bool,
    pub md_feet: bool,
    pub has_run: bool,
    pub ignored: Vec<String>,
    /// Which columns were read as which triad, where they have other names.
    pub aliases: Vec<Warning>,
}

const CANONICAL: [[&str; 3]; 3] = [["gx", "gy", "gz"], ["hx", "hy", "hz"], ["ai", "am", "ao"]];

impl Header {
    /// Checks the names of header line `line`: size, empty and duplicate names, complete
    /// triads and angles.
    pub(super) fn new(line: usize, mut names: Vec<String>) -> Result<Header> {
        while names.last().is_some_and(|n| n.is_empty()) {
            names.pop();
        }
        if names.len() > limits::MAX_COLUMNS {
            return Err(Error::TooLarge {
                what: Oversized::Header,
                line: Some(line),
                limit: limits::MAX_COLUMNS as f64,
                found: Some(names.len() as f64),
                unit: SizeUnit::Columns,
            });
        }
        let keys: Vec<String> = names.iter().map(|n| key(n)).collect();
        let roles: Vec<Role> = keys.iter().map(|k| role(k)).collect();
        for (j, n) in names.iter().enumerate() {
            if n.is_empty() {
                return Err(Error::csv(line, Some(j + 1), None, "empty column name in the header"));
            }
            if let Some(k) = names[..j].iter().position(|m| m.eq_ignore_ascii_case(n)) {
                return Err(Error::csv(line, Some(j + 1), Some(n), format!("duplicate column: {n:?} is also column {}", k + 1)));
            }
            if roles[j] != Role::Ignored {
                if let Some(k) = roles[..j].iter().position(|r| *r == roles[j]) {
                    return Err(Error::csv(
                        line,
                        Some(j + 1),
                        Some(n),
                        format!(
                            "duplicate column: {n:?} means the same as {:?} (column {}), {}: remove or rename one",
                            names[k],
                            k + 1,
                            roles[j].describe()
                        ),
                    ));
                }
            }
        }
        let find = |r: Role| roles.iter().position(|x| *x == r);
        let mut slots = vec![Slot::Skip; names.len()];
        let mut has = [false; 4];
        let mut aliases = vec![];
        // a triad (or the angles) is present when any of its columns is; then all three are required
        for (t, make) in [Role::G as fn(usize) -> Role, Role::H, Role::Angle].into_iter().enumerate() {
            let idx: Vec<Option<usize>> = (0..3).map(|a| find(make(a))).collect();
            if idx.iter().all(Option::is_none) {
                continue;
            }
            let present: Vec<usize> = idx.iter().flatten().copied().collect();
            if let Some(a) = idx.iter().position(Option::is_none) {
                let have: Vec<&str> = present.iter().map(|&j| names[j].as_str()).collect();
                return Err(Error::csv(
                    line,
                    None,
                    None,
                    format!("required column {} is missing (the header has {})", missing_name(&keys[present[0]], t, a), have.join(", ")),
                ));
            }
            for (a, j) in present.iter().enumerate() {
                slots[*j] = Slot::Value(3 * t + a);
            }
            has[t] = true;
            if t < 2 && present.iter().zip(CANONICAL[t]).any(|(&j, c)| keys[j] != c) {
                let sensor = if t == 0 { Sensor::Accelerometer } else { Sensor::Magnetometer };
                aliases.push(Warning::ColumnsReadAs { sensor, line, columns: present.iter().map(|&j| names[j].clone()).collect() });
            }
        }
        if !has[0] && !has[1] {
            return Err(no_triad(line, &names));
        }
        if let Some(j) = find(Role::Temp) {
            slots[j] = Slot::Value(9);
            has[3] = true;
        }
        let group = find(Role::Group);
        if let Some(j) = group {
            slots[j] = Slot::Group;
        }
        let md = find(Role::Md);
        if let Some(j) = md {
            slots[j] = Slot::Value(10);
        }
        let md_feet = md.is_some_and(|j| is_feet(&names[j]));
        let run = find(Role::Run);
        if let Some(j) = run {
            slots[j] = Slot::Run;
        }
        let ignored = names.iter().zip(&roles).filter(|(_, r)| **r == Role::Ignored).map(|(n, _)| n.clone()).collect();
        Ok(Header {
            line,
            names,
            keys,
            slots,
            has,
            has_group: group.is_some(),
            has_md: md.is_some(),
            md_feet,
            has_run: run.is_some(),
            ignored,
            aliases,
        })
    }

    /// Whether `cells` repeat this header (files joined one after the other).
    pub(super) fn is_repeated_by(&self, cells: &[String]) -> bool {
        let n = cells.iter().rposition(|c| !c.trim().is_empty()).map_or(0, |i| i + 1);
        n == self.keys.len() && cells.iter().zip(&self.keys).all(|(c, k)| key(c) == *k)
    }
}

/// The name of missing axis `a` of triad `t` in the style of a present column (`ax, ay` →
/// `az`), the standard name otherwise.
fn missing_name(present: &str, t: usize, a: usize) -> String {
    match present.chars().last() {
        Some('x' | 'y' | 'z') if t < 2 => format!("{}{}", &present[..present.len() - 1], ['x', 'y', 'z'][a]),
        _ => CANONICAL[t][a].to_string(),
    }
}

/// The error for a file in which no line names a triad; `names` are those of line `line`,
/// the first that is not a comment.
pub(super) fn no_triad(line: usize, names: &[String]) -> Error {
    Error::csv(
        line,
        None,
        None,
        format!(
            "required columns missing: need gx,gy,gz and/or hx,hy,hz (or ax…, Bx…, mx…, accel_x…, mag_x…) in a header row (line {line} has {})",
            names.join(", ")
        ),
    )
}
