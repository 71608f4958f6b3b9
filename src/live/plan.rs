//! Which orientation the session asks for next: the fixed profile's in order (a retake
//! first again), or in adaptive mode the design's first determining set and then its
//! proposals (docs/MODEL.md §10.3).

use super::options::ProfileChoice;
use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::Orientation;
use crate::design::adaptive::Candidates;
use std::collections::VecDeque;

/// The orientations still to take.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Asked for in order: the fixed profile, or adaptive mode's first set; retakes go first.
    queue: VecDeque<Orientation>,
    /// The orientations of the profile in all (fixed profiles).
    pub total: Option<usize>,
    adaptive: Option<super::adaptive::Adaptive>,
}

impl Plan {
    pub fn new(choice: &ProfileChoice, dip_deg: f64, noise: f64, candidates: &Candidates) -> Result<Plan> {
        match choice.orientations(dip_deg)? {
            Some(list) => {
                if list.is_empty() {
                    return Err(Error::input(Parameter::Profile, "the profile has no orientations"));
                }
                Ok(Plan { total: Some(list.len()), queue: list.into(), adaptive: None })
            }
            None => {
                let a = super::adaptive::Adaptive::new(dip_deg, noise, candidates.clone())?;
                Ok(Plan { queue: a.first_set()?.into(), total: None, adaptive: Some(a) })
            }
        }
    }

    /// The orientation asked for now, if any.
    pub fn next(&self) -> Option<Orientation> {
        self.queue.front().copied().or_else(|| self.adaptive.as_ref().and_then(|a| a.next()))
    }

    /// The orientation asked for was taken.
    pub fn taken(&mut self) {
        if self.queue.pop_front().is_none() {
            if let Some(a) = &mut self.adaptive {
                a.taken();
            }
        }
    }

    /// Asks for `o` again, before anything else.
    pub fn retake(&mut self, o: Orientation) {
        self.queue.push_front(o);
    }

    /// After a calibration of the stations `taken` (adaptive mode proposes the next, at
    /// each triad's station σ `noise` where known, unless `done`: the calibration reached
    /// its target).
    pub fn update(&mut self, taken: &[Orientation], estimate: Option<&[[f64; 9]; 2]>, noise: Option<[f64; 2]>, done: bool) -> Result<()> {
        match &mut self.adaptive {
            Some(a) if self.queue.is_empty() => a.propose(taken, estimate, noise, done),
            _ => Ok(()),
        }
    }

    /// Whether the session has every station it asks for.
    pub fn done(&self) -> bool {
        self.queue.is_empty() && self.adaptive.as_ref().is_none_or(|a| a.done())
    }

    /// Adaptive mode's words on its proposal (target and limiting parameter), if any.
    pub fn words(&self) -> Option<String> {
        self.adaptive.as_ref().and_then(|a| a.words())
    }
}
