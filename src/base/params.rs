//! Names the whole crate shares: the two sensors, the calibration steps, the twelve
//! parameters of a triad and their groups, and the nominal (perfect) triad
//! (docs/MODEL.md §2). Their serde names are the JSON's.

use serde::{Deserialize, Serialize};

/// Which triad of the module.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "lowercase")]
pub enum Sensor {
    Accelerometer,
    Magnetometer,
}

impl Sensor {
    pub const BOTH: [Sensor; 2] = [Sensor::Accelerometer, Sensor::Magnetometer];
    /// `accelerometer` / `magnetometer`.
    pub fn name(self) -> &'static str {
        match self {
            Sensor::Accelerometer => "accelerometer",
            Sensor::Magnetometer => "magnetometer",
        }
    }
    /// The field it reads: `g` / `h` (CSV column prefix, short labels).
    pub fn letter(self) -> char {
        match self {
            Sensor::Accelerometer => 'g',
            Sensor::Magnetometer => 'h',
        }
    }
}

impl std::fmt::Display for Sensor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A calibration step (docs/MODEL.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "lowercase")]
pub enum Step {
    /// Sensor frame: scale factors, misalignments, biases.
    Sf,
    /// Z-axis alignment: φ, θ from roll groups.
    Za,
    /// X-axis alignment: ψ from tool faces.
    Xa,
    /// Magnetometer aligned to the accelerometer without table angles.
    Relative,
}

impl std::fmt::Display for Step {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Step::Sf => "sf",
            Step::Za => "za",
            Step::Xa => "xa",
            Step::Relative => "relative",
        })
    }
}

/// Parameter group, for the dilution maxima.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "lowercase")]
pub enum ParamGroup {
    Scale,
    Misalignment,
    Bias,
    Alignment,
}

impl ParamGroup {
    pub const ALL: [ParamGroup; 4] = [ParamGroup::Scale, ParamGroup::Misalignment, ParamGroup::Bias, ParamGroup::Alignment];
}

/// Names of the nine sensor-frame parameters, in vector order.
pub const SF_NAMES: [&str; 9] = ["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz", "b_x", "b_y", "b_z"];
/// Names of all twelve parameters of a triad, in vector order.
pub const PARAM_NAMES: [&str; 12] = ["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz", "b_x", "b_y", "b_z", "phi", "theta", "psi"];
/// Names of the six entries of M, in vector order.
pub const M_NAMES: [&str; 6] = ["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz"];

/// The nominal sensor frame: M = I, b = 0.
pub const NOMINAL_SF: [f64; 9] = [1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0];

/// The step that estimates parameter `k` ([`PARAM_NAMES`] order).
pub fn step_of(k: usize) -> Step {
    match k {
        0..=8 => Step::Sf,
        9 | 10 => Step::Za,
        _ => Step::Xa,
    }
}

/// The group of parameter `k` ([`PARAM_NAMES`] order).
pub fn group_of(k: usize) -> ParamGroup {
    match k {
        0 | 3 | 5 => ParamGroup::Scale,
        1 | 2 | 4 => ParamGroup::Misalignment,
        6..=8 => ParamGroup::Bias,
        _ => ParamGroup::Alignment,
    }
}
