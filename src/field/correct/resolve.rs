//! What a run's geometry cannot resolve, and why, in words: a term whose posterior σ is
//! more than half its prior σ is left near the calibration's value by the prior, and the
//! user is told which shots' attitudes failed to separate it.

use super::msa::{RunResult, NAMES};
use super::Shot;
use crate::base::warning::{Unresolved, Warning};

/// Tool faces spanning less than this (degrees) count as one tool face.
const ONE_TOOLFACE_DEG: f64 = 30.0;
/// A correlation beyond this names the term an unresolved one is confounded with.
const CONFOUNDED: f64 = 0.7;

/// The smallest arc (degrees) that holds every angle, and its middle.
fn span(mut deg: Vec<f64>) -> (f64, f64) {
    deg.iter_mut().for_each(|a| *a = a.rem_euclid(360.0));
    deg.sort_by(f64::total_cmp);
    let (Some(&first), Some(&last)) = (deg.first(), deg.last()) else { return (0.0, 0.0) };
    // the largest gap between neighbours (the wrap-around one included) is what the arc leaves out
    let (mut gap, mut after) = (first + 360.0 - last, first);
    for w in deg.windows(2) {
        if w[1] - w[0] > gap {
            gap = w[1] - w[0];
            after = w[1];
        }
    }
    let arc = 360.0 - gap;
    (arc, (after + arc / 2.0).rem_euclid(360.0))
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)))
}

/// The warnings of one MSA run.
pub(super) fn notices(label: &str, shots: &[Shot], r: &RunResult) -> Vec<Warning> {
    let mut out = Vec::new();
    let lines: Vec<usize> = shots.iter().map(|s| s.line).collect();
    let run = label.to_string();
    if !r.fit.converged {
        out.push(Warning::MsaNotConverged { run: run.clone(), lines: lines.clone(), iterations: r.fit.iterations });
    }
    let (tf_span, tf_mid) = span(shots.iter().map(|s| s.g.y.atan2(-s.g.x).to_degrees()).collect());
    let one_tf = tf_span < ONE_TOOLFACE_DEG;
    if one_tf {
        out.push(Warning::OneToolface { run: run.clone(), lines: lines.clone(), span_deg: tf_span, toolface_deg: tf_mid });
    }
    let incl = range(shots.iter().map(|s| (s.g.z / s.g.norm()).clamp(-1.0, 1.0).acos().to_degrees()));
    let azimuths: Vec<f64> = r.shots.iter().filter_map(|c| c.azimuth_deg).collect();
    let (az_span, az_mid) = span(azimuths);
    let corr = r.report.correlations.as_ref().map(|c| &c.matrix);
    let mut unresolved = Vec::new();
    let mut reasons = Vec::new();
    for (k, t) in r.report.terms.iter().enumerate() {
        if t.resolved {
            continue;
        }
        unresolved.push(NAMES[k].to_string());
        let partner = corr
            .and_then(|m| (0..8).filter(|&j| j != k).map(|j| (j, m[k][j])).max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())))
            .filter(|(_, c)| c.abs() > CONFOUNDED);
        let why = if one_tf && matches!(k, 0 | 1 | 3 | 4) {
            "the shots are at one tool face".to_string()
        } else if let Some((j, c)) = partner {
            format!("not separable from {} (correlation {c:+.2}) at these attitudes", NAMES[j])
        } else {
            "the shots' attitudes carry too little information on it".to_string()
        };
        reasons.push(format!("{} (posterior σ {:.2} × prior): {why}", NAMES[k], t.std / t.prior_std));
    }
    if !unresolved.is_empty() {
        out.push(Warning::MsaUnresolved {
            run,
            lines,
            terms: unresolved,
            why: Box::new(Unresolved { inclination_deg: [incl.0, incl.1], azimuth_span_deg: az_span, azimuth_mid_deg: az_mid, reasons }),
        });
    }
    out
}
