//! Readings as the calibrator sees them: raw triads, table angles, roll groups, the
//! source line of every row. Made by the CSV reader and by the simulator.

use crate::base::params::Sensor;
use serde::Serialize;

/// Parsed readings. Raw triads as read (axis mappings are applied later).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Samples {
    /// 1-based source line of each row (a file is at most 128 MiB: its lines fit 32 bits,
    /// and a million rows take 4 MB less).
    pub lines: Vec<u32>,
    pub g: Option<Vec<[f64; 3]>>,
    pub h: Option<Vec<[f64; 3]>>,
    /// Table angles (α_I, α_M, α_O) in degrees.
    pub angles: Option<Vec<[f64; 3]>>,
    /// Temperature of each row (°C).
    pub temp: Option<Vec<f64>>,
    /// Roll-group index per row into `group_labels` (`u32::MAX`: no group).
    pub group: Option<Vec<u32>>,
    pub group_labels: Vec<String>,
    /// Columns present but not used.
    pub ignored_columns: Vec<String>,
    /// Measured depth of each row (metres), for survey shots.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub md: Option<Vec<f64>>,
    /// Survey run per row, an index into `run_labels`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub run: Option<Vec<u32>>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub run_labels: Vec<String>,
}

impl Samples {
    pub fn len(&self) -> usize {
        self.lines.len()
    }
    /// The source line of row `i`.
    pub fn line(&self, i: usize) -> usize {
        self.lines[i] as usize
    }
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }
    /// Group label of row `i`, if any.
    pub fn group_of(&self, i: usize) -> Option<&str> {
        let id = *self.group.as_ref()?.get(i)?;
        self.group_labels.get(id as usize).map(String::as_str)
    }
    /// Run label of row `i`, if the file has runs.
    pub fn run_of(&self, i: usize) -> Option<&str> {
        let id = *self.run.as_ref()?.get(i)?;
        self.run_labels.get(id as usize).map(String::as_str)
    }
    /// The raw readings of one triad, if the file has it.
    pub fn triad(&self, sensor: Sensor) -> Option<&[[f64; 3]]> {
        match sensor {
            Sensor::Accelerometer => self.g.as_deref(),
            Sensor::Magnetometer => self.h.as_deref(),
        }
    }
    /// The rows `keep` (ascending indices), everything else alike.
    pub fn subset(&self, keep: &[usize]) -> Samples {
        fn pick<T: Clone>(v: &Option<Vec<T>>, keep: &[usize]) -> Option<Vec<T>> {
            v.as_ref().map(|v| keep.iter().map(|&i| v[i].clone()).collect())
        }
        Samples {
            lines: keep.iter().map(|&i| self.lines[i]).collect(),
            g: pick(&self.g, keep),
            h: pick(&self.h, keep),
            angles: pick(&self.angles, keep),
            temp: pick(&self.temp, keep),
            group: pick(&self.group, keep),
            group_labels: self.group_labels.clone(),
            ignored_columns: self.ignored_columns.clone(),
            md: pick(&self.md, keep),
            run: pick(&self.run, keep),
            run_labels: self.run_labels.clone(),
        }
    }
}
