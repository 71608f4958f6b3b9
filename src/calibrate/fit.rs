//! What the steps found on some rows (docs/MODEL.md §3.1–3.5): the triads with their
//! calibration, the roll groups, the expected fields, the dip used and what was said.
//! The steps make it in order (`calibrate::steps`); the gross-error test, the
//! uncertainty and the report read it.

use super::expected::Expected;
use super::frames::DipSource;
use super::relative::Relative;
use super::triad::{Temps, Triad};
use super::uncertainty::{self, Analysis};
use super::z_align::RollGroup;
use super::Options;
use crate::base::params::{Sensor, Step};
use crate::base::samples::Samples;
use crate::base::warning::Warning;
use std::borrow::Cow;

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
}

impl<'a> Fit<'a> {
    /// The triad of `sensor`, if the file has it.
    pub fn triad(&self, sensor: Sensor) -> Option<&Triad<'a>> {
        self.triads.iter().find(|t| t.sensor == sensor)
    }
    /// The rows' temperature coordinates, if any.
    pub fn x(&self) -> Option<&[f64]> {
        self.temps.as_ref().map(|t| t.x.as_slice())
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
    /// The triad's [`Analysis`] in `fit` (the fit it belongs to), computed once.
    pub fn analysis<'s>(&'s self, fit: &'s Fit) -> &'s Analysis {
        self.analysis.get_or_init(|| uncertainty::analyze(&self.steps(fit)))
    }
}
