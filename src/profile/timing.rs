//! How long a list of orientations takes on the table (docs/MODEL.md §4.4).

use super::Station;
use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::{wrap_deg, Orientation};
use serde::Serialize;

/// How the orientation lists are timed.
#[derive(Debug, Clone, Copy, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(default)]
pub struct Timing {
    /// Dwell per orientation (s).
    pub dwell_s: f64,
    /// Table move rate (°/s); axes move together, so a move takes the largest axis change.
    pub move_rate_deg_s: f64,
    /// Oven set-points the list is run at (docs/MODEL.md §6).
    pub setpoints: usize,
    /// Oven settling time before each set-point (minutes).
    pub settle_min: f64,
}

impl Default for Timing {
    fn default() -> Self {
        Timing { dwell_s: 30.0, move_rate_deg_s: 10.0, setpoints: 1, settle_min: 45.0 }
    }
}

impl Timing {
    /// Table and oven: the list once per set-point, each after the oven settles (s).
    pub fn oven_s(&self, list_s: f64) -> f64 {
        self.setpoints as f64 * (list_s + 60.0 * self.settle_min)
    }
}

impl Timing {
    pub fn validate(&self) -> Result<()> {
        if !(self.dwell_s.is_finite() && self.dwell_s >= 0.0) {
            return Err(Error::input(Parameter::Dwell, format!("must be a finite number of seconds ≥ 0, got {}", self.dwell_s)));
        }
        if !(self.move_rate_deg_s.is_finite() && self.move_rate_deg_s > 0.0) {
            return Err(Error::input(Parameter::MoveRate, format!("must be a finite rate > 0 °/s, got {}", self.move_rate_deg_s)));
        }
        if !(1..=100).contains(&self.setpoints) {
            return Err(Error::input(Parameter::SetPoints, format!("must be 1 to 100, got {}", self.setpoints)));
        }
        if !(self.settle_min.is_finite() && (0.0..=10_000.0).contains(&self.settle_min)) {
            return Err(Error::input(Parameter::Settle, format!("must be 0 to 10000 minutes, got {}", self.settle_min)));
        }
        Ok(())
    }
    /// Total time (s) of an orientation list in its order: dwell at each plus the moves.
    pub fn total_s(&self, list: &[Orientation]) -> f64 {
        let moves: f64 = list
            .windows(2)
            .map(|w| {
                let d = |a: f64, b: f64| wrap_deg(b - a, 360.0).abs();
                d(w[0].alpha_i_deg, w[1].alpha_i_deg).max(d(w[0].alpha_m_deg, w[1].alpha_m_deg)).max(d(w[0].alpha_o_deg, w[1].alpha_o_deg))
            })
            .sum();
        list.len() as f64 * self.dwell_s + moves / self.move_rate_deg_s
    }
    /// [`Timing::total_s`] of a profile's station list.
    pub fn stations_s(&self, list: &[Station]) -> f64 {
        self.total_s(&list.iter().map(Station::orientation).collect::<Vec<_>>())
    }
}
