//! Gross errors (docs/MODEL.md §3.8): a reading bumped on the table, a tool laid down
//! nearby. After a fit, every row's residual is tested against a limit in robust standard
//! deviations ([`limit_for`]: 5, higher in long files and in the shortest); the suspects
//! are left out and the fit repeated until no new row is flagged.
//!
//! The residual: with table angles, the whole corrected vector minus the field the table
//! says it should see (a bump in any direction shows); without angles, each triad's
//! modulus residual and, with both triads, the row's dip minus the mean dip. The fit pulls
//! towards every row it uses, by the row's leverage (12 parameters per 24 rows in a small
//! profile), so each residual is studentized: with D = ∂ρ/∂r, C = ∂ρ/∂θ, L_i the row's
//! influence on the estimate (§3.6) and U = Σ_j L_j L_jᵀ,
//! `ρ_i ≈ (D + C·L_i)·n_i + C·Σ_{j≠i} L_j·n_j`, whose covariance whitens it (a row the fit
//! did not use: `D·Dᵀ + C·U·Cᵀ`). Above 20,000 rows the terms in C are O(p/N) and left out.
//! σ is robust (`robust_sigma`) over the whitened residuals of the rows fitted, floored at
//! 10⁻⁶ of the field.

mod residuals;
mod terms;

use super::fit::Fit;
use super::Options;
use crate::base::error::Result;
use crate::base::params::Sensor;
use crate::base::samples::Samples;
use crate::base::warning::Warning;
pub use residuals::test;
use serde::Serialize;
use std::borrow::Cow;
pub use terms::TriadTerms;

/// A row's residual beyond this many robust σ is a suspected gross error — or beyond the
/// limit that keeps the chance of any false alarm in a clean file at [`FALSE_ALARM`],
/// where that is higher (large files: 6.4 σ for a million rows with table angles).
pub const LIMIT_SIGMA: f64 = 5.0;
/// Chance that a clean file has a row beyond the limit, above 5 σ.
pub const FALSE_ALARM: f64 = 0.01;

/// The limit for `tests` residuals of `dims` components, with σ estimated on `dof` degrees
/// of freedom: the larger of [`LIMIT_SIGMA`] and the level a clean file exceeds with
/// probability [`FALSE_ALARM`] (Bonferroni). A residual divided by an estimated σ has
/// heavier tails than one divided by the true σ (F, not χ²), which matters in a small
/// file: 12 rows with table angles leave a robust σ ~19 degrees of freedom, where 5 σ is
/// exceeded 62 times as often as the normal tail says (the limit there: 5.53 robust σ,
/// `residuals::file_limit`).
pub fn limit_for(tests: usize, dims: usize, dof: f64) -> f64 {
    let p = FALSE_ALARM / tests.max(1) as f64;
    let tail = |x: f64| crate::base::distributions::studentized_tail(x, dims, dof);
    let (mut lo, mut hi) = (LIMIT_SIGMA, 60.0);
    if tail(lo) <= p {
        return LIMIT_SIGMA;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if tail(mid) > p {
            lo = mid
        } else {
            hi = mid
        }
    }
    hi
}

/// More than this share of rows beyond the limit: the readings are not static.
pub const NOT_STATIC_SHARE: f64 = 0.2;
/// Above this many rows the leverage terms (O(p/N)) are left out.
const LEVERAGE_ROWS: usize = 20_000;
/// A row whose leverage exceeds this cannot be checked: the fit rests on it alone, and
/// an error there is absorbed instead of showing in its residual.
pub const MAX_LEVERAGE: f64 = 0.9;

/// The test of every row: its largest residual in robust σ, and its leverage (the share
/// of its own reading the fit absorbs; the largest over the triads).
#[derive(Debug, Clone, Default)]
pub struct Tested {
    pub stats: Vec<Option<RowTest>>,
    /// Empty where the leverage terms were left out (above 20,000 rows: all about 0).
    pub leverage: Vec<f32>,
    /// The limit in robust σ for this file (see [`limit_for`]).
    pub limit: f64,
    triads: Vec<TriadTerms>,
}

/// What the test said of one row (the largest over what was tested).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RowTest {
    /// Residual in robust σ (a test statistic: single precision is plenty, and a million
    /// rows take 8 MB).
    pub sigma: f32,
    /// Which residual: a triad, or the dip of the pair.
    pub by: Suspect,
}

/// What flagged a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "lowercase")]
pub enum Suspect {
    Accelerometer,
    Magnetometer,
    Dip,
}

impl From<Sensor> for Suspect {
    fn from(s: Sensor) -> Self {
        match s {
            Sensor::Accelerometer => Suspect::Accelerometer,
            Sensor::Magnetometer => Suspect::Magnetometer,
        }
    }
}

impl std::fmt::Display for Suspect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Suspect::Accelerometer => "accelerometer",
            Suspect::Magnetometer => "magnetometer",
            Suspect::Dip => "dip",
        })
    }
}

/// A row left out of the fit (`excluded_rows[]`).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct ExcludedRow {
    pub line: usize,
    pub triad: Suspect,
    pub residual_sigma: f64,
}

/// Keep suspected gross errors in the fit (`--outliers keep`) or leave them out; or do
/// not test the rows at all (`off`: simulated modules of the accuracy prediction, where
/// every reading is good by construction and the test would only cost time).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "lowercase")]
pub enum OutlierMode {
    #[default]
    Exclude,
    Keep,
    Off,
}

/// What the gross-error test did.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// Per row of the file: its largest residual in robust σ against the final fit, and
    /// its leverage.
    pub tested: Tested,
    /// Rows left out of the fit.
    pub excluded: Vec<ExcludedRow>,
    pub warnings: Vec<Warning>,
}

impl Outcome {
    fn with(mut self, tested: Tested) -> Self {
        self.tested = tested;
        self
    }
    /// Whether row `i` was left out.
    pub fn mask(&self, lines: &[u32]) -> Vec<bool> {
        if self.excluded.is_empty() {
            return vec![];
        }
        let out: std::collections::HashSet<usize> = self.excluded.iter().map(|e| e.line).collect();
        lines.iter().map(|&l| out.contains(&(l as usize))).collect()
    }
}

/// Rows beyond the limit, ascending.
fn beyond(tested: &Tested) -> Vec<usize> {
    tested.stats.iter().enumerate().filter(|(_, t)| t.is_some_and(|t| f64::from(t.sigma) > tested.limit)).map(|(i, _)| i).collect()
}

/// The rows to leave out next: those beyond the limit within a factor 2 of the worst. A
/// large error also pulls the fit away from good rows, which then look bad too; they come
/// back once the worst is out. Errors of like size go together (a million rows need not
/// be refitted once per bumped reading).
fn worst_of(tested: &Tested, rows: &[usize]) -> Vec<usize> {
    let top = rows.iter().filter_map(|&i| tested.stats[i]).map(|t| f64::from(t.sigma)).fold(0.0, f64::max);
    rows.iter().copied().filter(|&i| tested.stats[i].is_some_and(|t| f64::from(t.sigma) >= (0.5 * top).max(tested.limit))).collect()
}

/// The steps on some rows (`calibrate::steps`): the loop repeats them, it does not own them.
pub type Steps = for<'a> fn(Cow<'a, Samples>, &'a Options) -> Result<Fit<'a>>;

fn rows_of(excluded: &[usize], n: usize) -> Vec<usize> {
    let mut out = vec![true; n];
    for &i in excluded {
        out[i] = false;
    }
    (0..n).filter(|&i| out[i]).collect()
}

/// Up to this many rows, the candidates are ranked by a leave-one-out test (see
/// [`TriadTerms::left_out`]): a large error in a small file pulls the whole fit, and the
/// robust σ, towards it, and shows fully only once its row is left out.
const TRY_WORST_ROWS: usize = 1000;
/// Candidates looked at by the leave-one-out test.
const CANDIDATES: usize = 5;

/// The next rows to leave out, and whether the plain test already flagged them.
fn candidates(tested: &Tested, used: &[usize], n: usize) -> Option<(Vec<usize>, bool)> {
    let stat = |i: usize| tested.stats[i].map_or(0.0, |t| f64::from(t.sigma));
    let suspects: Vec<usize> = used.iter().copied().filter(|&i| stat(i) > tested.limit).collect();
    if n > TRY_WORST_ROWS || tested.triads.iter().all(|t| !t.has_leverage()) {
        return (!suspects.is_empty()).then(|| (worst_of(tested, &suspects), true));
    }
    let mut top: Vec<usize> = used.iter().copied().filter(|&i| tested.stats[i].is_some()).collect();
    top.sort_by(|&a, &b| stat(b).total_cmp(&stat(a)));
    top.truncate(CANDIDATES);
    let scored = top.into_iter().map(|i| (i, tested.left_out(i, used).unwrap_or(0.0).max(stat(i))));
    let (best, score) = scored.max_by(|a, b| a.1.total_cmp(&b.1))?;
    // close calls are settled by a real refit
    (score > 0.8 * tested.limit).then(|| (vec![best], stat(best) > tested.limit))
}

/// What the search found: the rows to leave out, the fit and the test without them, and
/// a row that could not be left out too.
type Found<'a> = (Vec<usize>, Fit<'a>, Tested, Option<Warning>);

/// Finds the gross errors: fits, tests every row, and refits without the worst suspects
/// until the fit without them finds none among the rows it uses; a row stays out only if
/// the fit without it puts it beyond the limit. Returns the rows to leave out with the
/// fit and the test without them, or why nothing is left out.
fn search<'a>(s: &'a Samples, o: &'a Options, steps: Steps, tested0: &Tested) -> std::result::Result<Option<Found<'a>>, Warning> {
    let n = s.len();
    let lines = |rows: &[usize]| rows.iter().map(|&i| s.line(i)).collect::<Vec<_>>();
    let (mut excluded, mut found): (Vec<usize>, Option<(Fit, Tested)>) = (Vec::new(), None);
    let mut failed = None;
    for _ in 0..n {
        let tested = found.as_ref().map_or(tested0, |f| &f.1);
        let Some((next, flagged)) = candidates(tested, &rows_of(&excluded, n), n) else { break };
        let mut out = excluded.clone();
        out.extend(&next);
        out.sort_unstable();
        if out.len() as f64 > NOT_STATIC_SHARE * n as f64 {
            if !flagged {
                break;
            }
            return Err(Warning::NotStatic { rows_beyond: out.len(), rows: n, limit_sigma: tested.limit });
        }
        let used = rows_of(&out, n);
        let refit = match steps(Cow::Owned(s.subset(&used)), o) {
            Ok(f) => f,
            Err(_) if !flagged => break,
            Err(e) => {
                let w = Warning::ExclusionFailed { lines: lines(&next), reason: e.to_string() };
                if found.is_none() {
                    return Err(w);
                }
                failed = Some(w); // keep what was found, say what could not go
                break;
            }
        };
        // a row the fit cannot do without (leaving it out makes a sensor frame nearly
        // unobservable) is not tested by leaving it out: its prediction means nothing
        if refit.triads.iter().any(|t| !t.sf.weak.is_empty()) {
            if flagged {
                failed = Some(Warning::ExclusionFailed {
                    lines: lines(&next),
                    reason: "without it a sensor frame is nearly unobservable".into(),
                });
            }
            break;
        }
        let retested = test(&refit, s, Some(&used));
        if next.iter().all(|&i| retested.stats[i].is_none_or(|t| f64::from(t.sigma) <= retested.limit)) {
            break; // predicted by the fit without them, they are fine
        }
        excluded = out;
        found = Some((refit, retested));
    }
    Ok(found.map(|(f, t)| (excluded, f, t, failed)))
}

/// Fits, finds the gross errors (`search`) and refits without them — unless the user
/// keeps them, or so many rows fail that the readings cannot have been static (more than
/// 20 % would have to go).
pub fn fit_robust<'a>(s: &'a Samples, o: &'a Options, steps: Steps) -> Result<(Fit<'a>, Outcome)> {
    let n = s.len();
    let fit0 = steps(Cow::Borrowed(s), o)?;
    if o.outliers == OutlierMode::Off {
        return Ok((fit0, Outcome::default()));
    }
    let tested0 = test(&fit0, s, None);
    let lines = |rows: &[usize]| rows.iter().map(|&i| s.line(i)).collect::<Vec<_>>();
    let untestable: Vec<usize> = (0..n).filter(|&i| tested0.leverage.get(i).is_some_and(|&h| f64::from(h) > MAX_LEVERAGE)).collect();
    let mut outcome = Outcome::default(); // its test: tested0, or the one without the suspects
    if !untestable.is_empty() {
        outcome.warnings.push(Warning::Untestable { lines: lines(&untestable), max_leverage: MAX_LEVERAGE });
    }
    // a mirrored or permuted triad puts rows beyond the limit too: they are not judged
    // until the mapping (which the verdict names) is fixed
    if fit0.warnings.iter().any(|w| matches!(w, Warning::Mirrored { .. } | Warning::AxesOffBody { .. })) {
        return Ok((fit0, outcome.with(tested0)));
    }
    // most rows beyond the limit: not a few bumps (those are searched for below)
    if beyond(&tested0).len() as f64 > 0.5 * n as f64 {
        outcome.warnings.push(Warning::NotStatic { rows_beyond: beyond(&tested0).len(), rows: n, limit_sigma: tested0.limit });
        return Ok((fit0, outcome.with(tested0)));
    }
    // a nearly unobservable fit cannot tell a bad reading from a weak direction: its
    // suspects are named, not left out
    if fit0.triads.iter().any(|t| !t.sf.weak.is_empty()) {
        let suspects = beyond(&tested0);
        if !suspects.is_empty() {
            outcome.warnings.push(Warning::GrossErrorsKept { lines: lines(&suspects), limit_sigma: tested0.limit });
        }
        return Ok((fit0, outcome.with(tested0)));
    }
    let (excluded, fit, tested) = match search(s, o, steps, &tested0) {
        Ok(Some((excluded, fit, tested, failed))) => {
            outcome.warnings.extend(failed);
            (excluded, fit, tested)
        }
        Ok(None) => return Ok((fit0, outcome.with(tested0))),
        Err(w) => {
            outcome.warnings.push(w);
            return Ok((fit0, outcome.with(tested0)));
        }
    };
    if o.outliers == OutlierMode::Keep {
        outcome.warnings.push(Warning::GrossErrorsKept { lines: lines(&excluded), limit_sigma: tested.limit });
        outcome.tested = tested; // each row against the fit without the suspects
        return Ok((fit0, outcome));
    }
    for &i in &excluded {
        let t = tested.stats[i].unwrap_or(RowTest { sigma: f32::NAN, by: Suspect::Dip });
        outcome.excluded.push(ExcludedRow { line: s.line(i), triad: t.by, residual_sigma: f64::from(t.sigma) });
    }
    outcome.tested = tested;
    Ok((fit, outcome))
}
