//! What the steps found on some rows (docs/MODEL.md §3.1–3.5): the triads with their
//! calibration, the roll groups, the expected fields, the dip used and what was said.
//! The steps make it in order (`calibrate::steps`); the gross-error test, the
//! uncertainty and the report read it.

use super::expected::Expected;
use super::frames::DipSource;
use super::relative::Relative;
use super::rolls::RollGroup;
use super::triad::{Temps, Triad};
use super::uncertainty::{self, Propagation};
use super::Options;
use crate::base::params::{Sensor, Step};
use crate::base::samples::Samples;
use crate::base::warning::Warning;
use std::borrow::Cow;
use std::sync::OnceLock;

/// The steps' result on some rows.
pub struct Fit<'a> {
    /// The rows fitted (all of the file's, or those left after excluding gross errors).
    pub samples: Cow<'a, Samples>,
    pub options: &'a Options,
    /// The triads in the file, accelerometer first.
    pub triads: Vec<Triad<'a>>,
    pub groups: Vec<RollGroup>,
    pub expected: Option<Expected>,
    pub temps: Option<Temps>,
    pub dip_used: Option<f64>,
    pub dip_source: DipSource,
    pub steps: Vec<Step>,
    pub warnings: Vec<Warning>,
    pub relative: Option<Relative>,
    /// Each triad's propagation of reading noise, made from this fit (see [`Fit::propagation`]).
    pub propagations: Propagations,
}

/// The propagations of a fit's triads (accelerometer, magnetometer): empty when the fit
/// is made, filled only by [`Fit::propagation`] from the fit that holds them.
#[derive(Default)]
pub struct Propagations([OnceLock<Propagation>; 2]);

impl<'a> Fit<'a> {
    /// The triad of `sensor`, if the file has it.
    pub fn triad(&self, sensor: Sensor) -> Option<&Triad<'a>> {
        self.triads.iter().find(|t| t.sensor == sensor)
    }
    /// The rows' temperature coordinates, if any.
    pub fn x(&self) -> Option<&[f64]> {
        self.temps.as_ref().map(|t| t.x.as_slice())
    }
    /// The propagation of reading noise through the steps of `t`, one of this fit's
    /// triads (docs/MODEL.md §3.6): made from this fit when first asked, then kept, so that
    /// the gross-error test (its leverage terms) and the report (the uncertainties) read
    /// the same one.
    pub fn propagation(&self, t: &Triad<'a>) -> &Propagation {
        debug_assert!(self.triad(t.sensor).is_some_and(|own| std::ptr::eq(own, t)), "a triad of this fit");
        self.propagations.0[t.sensor as usize].get_or_init(|| uncertainty::propagate(t.steps(self)))
    }
}

impl Triad<'_> {
    /// What the steps estimated on this triad of `fit`, for the uncertainty propagation.
    pub fn steps<'s>(&'s self, fit: &'s Fit) -> uncertainty::Steps<'s> {
        uncertainty::Steps {
            raw: &self.raw,
            field: self.field,
            poly: self.poly(fit.x()),
            theta: &self.sf.theta,
            jtj_inv: &self.sf.jtj_inv,
            za: if self.za_ok { Some((&fit.groups, self.cal.phi, self.cal.theta)) } else { None },
            xa: self.xa.as_deref().zip(fit.expected.as_ref()).map(|(used, x)| uncertainty::XaInputs {
                used,
                toolface: uncertainty::ToolFaces::Table(x, self.sensor),
                psi: self.cal.psi,
            }),
        }
    }
}
