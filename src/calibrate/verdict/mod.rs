//! The verdict on a calibration (docs/MODEL.md §3.9): `pass`, `review` or `fail`, with
//! the reasons behind it. The worst reason decides.
//!
//! The judgement runs in this order, because a fault found early explains later symptoms:
//! 1. the axis mappings ([`mapping`]): a mirrored or permuted triad also makes the
//!    residuals large and serially correlated, so while one is found, nothing is said
//!    about motion or gross errors;
//! 2. the fit itself and the typed dip ([`checks`]);
//! 3. motion ([`motion`]), then gross errors, redundancy, the module's own residuals
//!    against the field acceptance limits, temperature and the error model ([`checks`]).
//!
//! Every threshold is a named constant here, each explained in docs/MODEL.md §3.9.

mod checks;
pub mod mapping;
pub mod motion;
pub mod reason;

pub use reason::{Code, Reason, Status, Verdict};

use super::report::Report;
use super::Options;
use crate::base::limits::{BLimit, Limits};
use crate::base::samples::Samples;

/// Motion: the lag-1 autocorrelation of the modulus residual over consecutive readings
/// that are not repeats must stay below `MOTION_Z / √n` (a static run's is about normal
/// with standard deviation 1/√n: a false alarm has probability 3·10⁻⁵ per triad).
pub const MOTION_Z: f64 = 4.0;
/// Two consecutive readings repeat (the same dwell) when they differ by at most this many
/// reading-noise σ (the norm of a difference of two readings at rest is √2·σ·χ₃: this
/// tolerance splits a dwell with probability 4·10⁻⁴).
pub const DWELL_SIGMA: f64 = 6.0;
/// The quantile of the consecutive differences the reading noise is taken from: with
/// two or more readings per orientation, at least half the differences are repeats.
pub const DWELL_QUANTILE: f64 = 0.25;
/// A typed dip disagrees with the data's own dip beyond this many standard errors …
pub const DIP_SIGMA: f64 = 3.0;
/// … and beyond this many degrees (the World Magnetic Model's own dip uncertainty is
/// about 0.2°–0.3° (1σ); a lab's local anomaly adds to it).
pub const DIP_MIN_DEG: f64 = 0.5;
/// Fewer residual degrees of freedom than this in a triad's sensor frame: no redundancy.
pub const MIN_DOF: usize = 1;
/// The module's own residuals are judged against this share of the field acceptance limits.
pub const ACCEPTANCE_SHARE: f64 = 0.5;
/// Where the magnetometer's unit is unknown and the Btotal limit is in nT, the limit as
/// a share of the field: 300 nT of a 50,000 nT field.
pub const B_FRACTION_UNKNOWN_UNIT: f64 = 0.006;
/// A standard error above this multiple of its ISCWSA MWD term is flagged.
pub const ERROR_MODEL_RATIO: f64 = 1.0;
/// Above this many rows the mapping search refits every k-th row only (a mapping is a
/// gross fault: a few thousand rows show it as well as a million).
pub const MAPPING_ROWS: usize = 4000;

/// Judges the finished report `r` of the calibration of `s` and puts the verdict in it;
/// the warnings that suggest an axis mapping then suggest the joint one.
pub fn attach(s: &Samples, o: &Options, limits: &Limits<BLimit>, r: &mut Report) {
    let d = mapping::diagnose(s, o, r);
    r.verdict = judge_with(s, limits, r, &d);
    mapping::reconcile(&mut r.warnings, &d);
}

/// Judges a finished calibration of `s` (every row of the file) made with options `o`;
/// `limits` are the field acceptance limits (`--limits`, as for `apply`).
pub fn judge(s: &Samples, o: &Options, limits: &Limits<BLimit>, r: &Report) -> Verdict {
    judge_with(s, limits, r, &mapping::diagnose(s, o, r))
}

fn judge_with(s: &Samples, limits: &Limits<BLimit>, r: &Report, mapping: &mapping::Diagnosis) -> Verdict {
    let mut reasons = checks::fit(r);
    if mapping.clean {
        // a mapping fault makes the data's dip, its residuals and its gross errors meaningless
        reasons.extend(mapping.reasons.iter().cloned());
    } else {
        // a fault no mapping fixes: motion (which also spreads the dip) explains it first
        let tests = motion::test(s, r);
        let many_rows = tests.iter().any(|t| t.limit < 1.0);
        let motion = motion::judge_tests(&tests);
        if motion.is_none() {
            reasons.extend(mapping.reasons.iter().cloned());
            reasons.extend(checks::dip(r).filter(|_| mapping.reasons.is_empty()));
        }
        reasons.extend(motion);
        reasons.extend(checks::gross_errors(r, many_rows));
        reasons.extend(checks::acceptance(r, limits));
        reasons.extend(checks::error_model(r));
    }
    reasons.extend(checks::redundancy(r));
    reasons.extend(checks::temperature(r));
    Verdict::of(reasons)
}
