//! Adaptive mode's side of the session: the design's first determining set, then after
//! each station the design's proposal from the stations so far and the module's current
//! estimate (design::adaptive, docs/MODEL.md §4.6, §10.3).

use crate::base::error::Result;
use crate::base::geometry::Orientation;
use crate::design::adaptive::{first_set, propose_next, AdaptiveOptions, Candidates, Proposal};

/// Adaptive mode's state: its options and the last proposal.
#[derive(Debug, Clone)]
pub struct Adaptive {
    options: AdaptiveOptions,
    proposal: Option<Proposal>,
    /// The proposal's orientation was taken: none is open until the next proposal.
    consumed: bool,
    /// The last calibration's worst σ is at or below its target.
    done: bool,
}

impl Adaptive {
    /// `noise`: a station's σ (both triads) until a calibration gives each its own.
    pub fn new(dip_deg: f64, noise: f64, candidates: Candidates) -> Result<Adaptive> {
        let options = AdaptiveOptions { dip_deg, noise_g: noise, noise_h: noise, candidates, target: None };
        Ok(Adaptive { options, proposal: None, consumed: false, done: false })
    }

    pub fn first_set(&self) -> Result<Vec<Orientation>> {
        first_set(&self.options)
    }

    /// The orientation proposed, until it is taken.
    pub fn next(&self) -> Option<Orientation> {
        self.proposal.as_ref().filter(|_| !self.consumed).and_then(|p| p.next)
    }

    pub fn taken(&mut self) {
        self.consumed = true;
    }

    /// The next proposal after the stations `taken`, at the calibration's `estimate`, with
    /// each triad's station σ `noise` (accelerometer, magnetometer: the calibration's, when
    /// there is one); `done`: the calibration's worst σ is at or below its target. The stop
    /// is the calibration's (the σ on screen), not the design's prediction of it, which
    /// differs by a few per cent (docs/MODEL.md §4.6 "Stop").
    pub fn propose(&mut self, taken: &[Orientation], estimate: Option<&[[f64; 9]; 2]>, noise: Option<[f64; 2]>, done: bool) -> Result<()> {
        if let Some([g, h]) = noise.filter(|n| n.iter().all(|s| s.is_finite() && *s > 0.0)) {
            (self.options.noise_g, self.options.noise_h) = (g, h);
        }
        self.done = done;
        self.proposal = if done { None } else { Some(propose_next(taken, estimate, &self.options)?) };
        self.consumed = false;
        Ok(())
    }

    /// Whether every σ is below the target.
    pub fn done(&self) -> bool {
        self.done
    }

    /// The proposal in words: the worst σ now and after, the target, the limiting parameter.
    pub fn words(&self) -> Option<String> {
        let p = self.proposal.as_ref()?;
        let now = p.worst_now.map_or("not yet determined".to_string(), |w| format!("{w:.2e}"));
        Some(format!("adaptive: worst σ {now}, {:.2e} after this station, target {:.2e} ({})", p.worst_after, p.target, p.limiting))
    }
}
