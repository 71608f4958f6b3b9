//! Axis mapping faults, found jointly (docs/MODEL.md §3.9). Each check of the steps
//! suggests a mapping on its own — the table check per triad, the dip check for the
//! magnetometer against the accelerometer, the roll groups for a tilted roll axis — and
//! one fault shows in several of them: a mirrored accelerometer also makes the dip vary,
//! which the dip check blames on the magnetometer. So the suggestions are tried together:
//! every combination of one candidate per triad (the mapping in use or one suggested for
//! it) is refitted, and the combination that leaves no fault, changing the fewest triads
//! and then making the dip most constant, is the one reported: applied once, it gives a
//! clean calibration.

use super::{Code, Reason, Status, MAPPING_ROWS};
use crate::base::axes::AxisMap;
use crate::base::geometry::dip_stats_of;
use crate::base::params::Sensor;
use crate::base::samples::Samples;
use crate::base::warning::Warning;
use crate::calibrate::fit::Fit;
use crate::calibrate::report::Report;
use crate::calibrate::{outliers, Options};
use std::borrow::Cow;

/// What the joint search found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Diagnosis {
    /// One `axis_mapping` reason per triad to change (none: no fault).
    pub reasons: Vec<Reason>,
    /// Per triad (accelerometer, magnetometer) the mapping that fixes the calibration,
    /// where it differs from the one used; all `None` when no combination is clean.
    pub fix: [Option<AxisMap>; 2],
    /// Whether a combination that leaves no fault was found.
    pub clean: bool,
}

fn index(s: Sensor) -> usize {
    match s {
        Sensor::Accelerometer => 0,
        Sensor::Magnetometer => 1,
    }
}

/// The faults a fit's warnings report: triad and the mapping each suggests.
fn suggestions(warnings: &[Warning]) -> Vec<(Sensor, AxisMap)> {
    warnings.iter().filter_map(|w| w.suggested_mapping()).collect()
}

/// How a triad's fault shows, in words, from the first warning about it.
fn symptom(warnings: &[Warning], sensor: Sensor) -> String {
    for w in warnings {
        match w {
            Warning::Mirrored { sensor: s, .. } if *s == sensor => {
                return "the triad is mirrored (left-handed) relative to the table".into()
            }
            Warning::AxesOffBody { sensor: s, angle_deg, .. } if *s == sensor => {
                return format!("the triad's axes are {angle_deg:.0}° from the body frame (columns permuted)")
            }
            Warning::RollAxisTilted { sensor: s, tilt_deg, .. } if *s == sensor => {
                return format!("the roll axis is {tilt_deg:.0}° from the triad's z axis")
            }
            _ => {}
        }
    }
    for w in warnings {
        match w {
            Warning::AxesNotShared { dip_std_deg, .. } => {
                return format!("the triads do not share axes (the dip varies by {dip_std_deg:.1}°)")
            }
            Warning::ReversedTriad { dip_mean_deg, given_dip_deg, .. } => {
                return format!("one triad is reversed (the dip {dip_mean_deg:.1}° has the opposite sign of the given {given_dip_deg}°)")
            }
            _ => {}
        }
    }
    "the triads do not share axes".into()
}

/// A refit with mappings `axes` (every row's test off): how many faults it still reports
/// and the dip's spread (degrees; 0 with one triad).
fn refit(s: &Samples, o: &Options, axes: [AxisMap; 2]) -> Option<(usize, f64)> {
    let o2 =
        Options { g_axes: Some(axes[0]), h_axes: Some(axes[1]), outliers: outliers::OutlierMode::Off, corrected_csv: false, ..o.clone() };
    let fit: Fit = crate::calibrate::steps(Cow::Borrowed(s), &o2).ok()?;
    let faults = suggestions(&fit.warnings).len();
    let spread = match fit.triads.as_slice() {
        [g, h] => {
            let (cg, ch) = (g.corrector(fit.x()), h.corrector(fit.x()));
            dip_stats_of(s.len(), 1, |i| (cg.at(i), ch.at(i))).1
        }
        _ => 0.0,
    };
    Some((faults, if spread.is_finite() { spread } else { f64::INFINITY }))
}

/// The mappings in use, per triad.
fn in_use(r: &Report) -> [AxisMap; 2] {
    [&r.accelerometer, &r.magnetometer].map(|t| t.as_ref().map_or(AxisMap::IDENTITY, |t| t.axes))
}

/// Finds the one mapping per triad that fixes every fault the report's warnings show.
pub fn diagnose(s: &Samples, o: &Options, r: &Report) -> Diagnosis {
    let found = suggestions(&r.warnings);
    if found.is_empty() {
        return Diagnosis::default();
    }
    let current = in_use(r);
    let mut candidates: [Vec<AxisMap>; 2] = [vec![current[0]], vec![current[1]]];
    for (sensor, m) in &found {
        let c = &mut candidates[index(*sensor)];
        if !c.contains(m) {
            c.push(*m);
        }
    }
    // a mapping fault is gross: a few thousand rows show it
    let stride = s.len().div_ceil(MAPPING_ROWS).max(1);
    let sub: Cow<Samples> =
        if stride > 1 { Cow::Owned(s.subset(&(0..s.len()).step_by(stride).collect::<Vec<_>>())) } else { Cow::Borrowed(s) };
    let mut best: Option<(usize, f64, [AxisMap; 2])> = None;
    for &g in &candidates[0] {
        for &h in &candidates[1] {
            let axes = [g, h];
            if axes == current {
                continue;
            }
            let Some((faults, spread)) = refit(&sub, o, axes) else { continue };
            if faults > 0 {
                continue;
            }
            let changes = (0..2).filter(|&k| axes[k] != current[k]).count();
            if best.as_ref().is_none_or(|b| (changes, spread) < (b.0, b.1)) {
                best = Some((changes, spread, axes));
            }
        }
    }
    let mut d = Diagnosis::default();
    match best {
        Some((_, spread, axes)) => {
            d.clean = true;
            for sensor in Sensor::BOTH {
                let k = index(sensor);
                if axes[k] == current[k] {
                    continue;
                }
                d.fix[k] = Some(axes[k]);
                let dip =
                    if spread > 0.0 && spread.is_finite() { format!(" (the dip then varies by {spread:.2}°)") } else { String::new() };
                let m = format!(
                    "{sensor}: {} — set the {sensor} axes to {} and calibrate again: with it the calibration shows no axis fault{dip}",
                    symptom(&r.warnings, sensor),
                    axes[k]
                );
                let mut reason = Reason::new(Code::AxisMapping, Status::Fail, m).of(sensor);
                reason.mapping = Some(axes[k]);
                d.reasons.push(reason);
            }
        }
        None => {
            // no combination is clean: say what was found, each triad once
            for sensor in Sensor::BOTH {
                let Some((_, m)) = found.iter().find(|(s, _)| *s == sensor) else { continue };
                let text = format!(
                    "{sensor}: {} — no single axis mapping of the suggested ones makes the calibration clean; check the columns (the nearest: {m})",
                    symptom(&r.warnings, sensor)
                );
                d.reasons.push(Reason::new(Code::AxisMapping, Status::Fail, text).of(sensor));
            }
        }
    }
    d
}

/// Makes the warnings suggest the joint mapping: a warning about a triad the fix changes
/// suggests the fix; one about a triad it leaves alone is dropped (it was a symptom of
/// the other triad's fault), and so is "not static" (a wrong mapping, not motion, put the
/// rows beyond the limit). Without a clean fix the warnings stay as they are.
pub fn reconcile(warnings: &mut Vec<Warning>, d: &Diagnosis) {
    if !d.clean {
        return;
    }
    warnings.retain_mut(|w| {
        if matches!(w, Warning::NotStatic { .. }) {
            return false;
        }
        match w.suggested_mapping_mut() {
            Some((sensor, mapping)) => match d.fix[index(sensor)] {
                Some(m) => {
                    *mapping = m;
                    true
                }
                None => false,
            },
            None => true,
        }
    });
}
