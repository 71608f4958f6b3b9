//! Axis mappings: which signed raw column carries each body axis (docs/MODEL.md §5).

use crate::base::error::{Error, Parameter, Result};

/// A signed axis permutation: body axis k = `sign[k]`·raw column `src[k]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, type = "string"))]
pub struct AxisMap {
    pub src: [usize; 3],
    pub sign: [i8; 3],
}

impl AxisMap {
    pub const IDENTITY: AxisMap = AxisMap { src: [0, 1, 2], sign: [1, 1, 1] };

    /// Parses `+X+Y-Z`, `-Y-X+Z`, … (signs optional, case-insensitive).
    pub fn parse(text: &str, what: Parameter) -> Result<Self> {
        let bad = |why: &str| Error::input(what.clone(), format!("{text:?} is not an axis mapping ({why}); write e.g. +X+Y-Z or -Y+Z-X"));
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
    /// A proper mapping whose body z is the signed raw axis nearest `u` (the roll axis as
    /// the triad sees it), body x the first remaining raw axis, body y the other.
    pub fn with_z_along(u: &nalgebra::Vector3<f64>) -> Self {
        let k = (0..3).max_by(|&a, &b| u[a].abs().total_cmp(&u[b].abs())).unwrap_or(2);
        let rest: Vec<usize> = (0..3).filter(|&a| a != k).collect();
        let z = if u[k] < 0.0 { -1 } else { 1 };
        let mut m = AxisMap { src: [rest[0], rest[1], k], sign: [1, 1, z] };
        if m.matrix().determinant() < 0.0 {
            m.sign[1] = -1;
        }
        m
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

impl Default for AxisMap {
    fn default() -> Self {
        AxisMap::IDENTITY
    }
}

/// In a file a mapping is its text (`+X+Y-Z`); an empty text is no mapping.
impl serde::Serialize for AxisMap {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for AxisMap {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        if text.trim().is_empty() {
            return Ok(AxisMap::IDENTITY);
        }
        AxisMap::parse(&text, Parameter::Axes).map_err(serde::de::Error::custom)
    }
}
