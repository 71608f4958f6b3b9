//! Gross errors (docs/MODEL.md §3.8): a reading bumped on the table, a tool laid down
//! nearby. [`fit_robust`] reads top to bottom, each step a function of what it needs that
//! returns its own result: 1. every row's residual in robust standard deviations
//! ([`residuals`]); 2. the file's limit for them ([`limit`]: 5, higher in long files and
//! in the shortest); 3. the search ([`search`]): the suspects left out and the fit
//! repeated, each refit tested by steps 1 and 2 again, until no new row is flagged;
//! 4. the outcome ([`outcome`]): the rows left out or kept, and what is said.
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
//! 10⁻⁶ of the field: the screen. A fit without some rows (fewer than 200) is tested in its
//! own noise estimate σ̂ instead, and a row stays out only by that deletion test — its
//! residual as the fit without it predicts it, against F(k, ν) (§3.8); a row that fit does
//! not predict cannot be tested, and is said so.

mod limit;
mod residuals;
mod terms;

use super::fit::Fit;
use super::Options;
use crate::base::error::Result;
use crate::base::params::Sensor;
use crate::base::samples::Samples;
use crate::base::warning::Warning;
pub use limit::{limit_for, FALSE_ALARM, LIMIT_SIGMA};
use residuals::Residuals;
use serde::Serialize;
use std::borrow::Cow;
pub use terms::TriadTerms;

/// More than this share of rows beyond the limit: the readings are not static.
pub const NOT_STATIC_SHARE: f64 = 0.2;
/// Above this many rows the leverage terms (O(p/N)) are left out.
const LEVERAGE_ROWS: usize = 20_000;
/// A row whose leverage exceeds this cannot be checked: the fit rests on it alone, and
/// an error there is absorbed instead of showing in its residual.
pub const MAX_LEVERAGE: f64 = 0.9;
/// A row left out of a fit cannot be checked by it where its prediction spreads more than
/// this in its own reading's noise, in some direction: `h/(1 − h)` at `h` =
/// [`MAX_LEVERAGE`], the spread a least-squares fit without a row of that leverage gives
/// its prediction (docs/MODEL.md §3.8). The rows left do not determine what it should read.
pub const MAX_PREDICTION_SPREAD: f64 = MAX_LEVERAGE / (1.0 - MAX_LEVERAGE);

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

/// Steps 1 and 2 on one fit: every row of `all` against a fit made on the rows `used`
/// (ascending indices into `all`; `None`: all of them) — its largest residual in robust σ
/// (none where its leverage is beyond [`MAX_LEVERAGE`]) and the file's limit.
pub fn test(fit: &Fit, all: &Samples, used: Option<&[usize]>) -> Tested {
    let Residuals { stats, leverage, triads, dof } = residuals::studentized(fit, all, used);
    let shape = limit::FileShape {
        rows: all.len(),
        used: used.map_or(all.len(), <[usize]>::len),
        triads: fit.triads.len(),
        coefficients: fit.triads.iter().map(|t| t.sf.theta.len()).max().unwrap_or(0),
        angles: all.angles.is_some(),
    };
    let limit = match dof {
        Some(dof) => {
            let settings = used.map_or(all.len(), |u| distinct_settings(all, u));
            limit::for_refit(&shape, stats.iter().filter(|t| t.is_some()).count(), dof, settings)
        }
        None => limit::for_file(&shape),
    };
    Tested { stats, leverage, limit, triads }
}

/// How many distinct settings (table angles and temperature) the rows `used` were read
/// at: repeats of one share whatever residual the model leaves there (§3.8).
fn distinct_settings(all: &Samples, used: &[usize]) -> usize {
    let Some(angles) = &all.angles else { return used.len() };
    let mut keys: Vec<[u64; 4]> = used
        .iter()
        .map(|&i| {
            let a = angles[i];
            let t = all.temp.as_ref().map_or(0.0, |t| t[i]);
            [a[0].to_bits(), a[1].to_bits(), a[2].to_bits(), t.to_bits()]
        })
        .collect();
    keys.sort_unstable();
    keys.dedup();
    keys.len()
}

impl Tested {
    /// Row `k` as a fit without it would test it, to first order (the largest over the
    /// triads; `None` without the leverage terms).
    fn left_out(&self, k: usize, used: &[usize]) -> Option<f64> {
        self.triads.iter().filter_map(|t| t.left_out(k, used)).reduce(f64::max)
    }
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

/// A function that fits some rows (`calibrate::steps`): the search repeats it, it does not own it.
pub type FitRows = for<'a> fn(Cow<'a, Samples>, &'a Options) -> Result<Fit<'a>>;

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

/// What the search found.
enum Search<'a> {
    /// Nothing to leave out (not searched, none found, or the search stopped), and what
    /// is said instead.
    Nothing(Option<Warning>),
    /// The rows to leave out with the fit and the test without them, and a row that could
    /// not be left out too.
    Found { excluded: Vec<usize>, fit: Box<Fit<'a>>, tested: Tested, failed: Option<Warning> },
}

/// Whether the fit on every row can tell its gross errors (`Err`: not, and what is said).
fn searchable(fit0: &Fit, tested0: &Tested, s: &Samples) -> std::result::Result<(), Option<Warning>> {
    let n = s.len();
    // a mirrored or permuted triad puts rows beyond the limit too: they are not judged
    // until the mapping (which the verdict names) is fixed
    if fit0.warnings.iter().any(|w| matches!(w, Warning::Mirrored { .. } | Warning::AxesOffBody { .. })) {
        return Err(None);
    }
    // most rows beyond the limit: not a few bumps
    let suspects = beyond(tested0);
    if suspects.len() as f64 > 0.5 * n as f64 {
        return Err(Some(Warning::NotStatic { rows_beyond: suspects.len(), rows: n, limit_sigma: tested0.limit }));
    }
    // a nearly unobservable fit cannot tell a bad reading from a weak direction: its
    // suspects are named, not left out
    if fit0.triads.iter().any(|t| !t.sf.weak.is_empty()) {
        let lines = suspects.iter().map(|&i| s.line(i)).collect::<Vec<_>>();
        return Err((!lines.is_empty()).then_some(Warning::GrossErrorsKept { lines, limit_sigma: tested0.limit }));
    }
    Ok(())
}

/// Step 3: finds the gross errors. Refits without the worst suspects, tests each refit
/// (steps 1 and 2), until the fit without them finds none among the rows it uses; a row
/// stays out only if the fit without it puts it beyond the limit.
fn search<'a>(s: &'a Samples, o: &'a Options, fit_rows: FitRows, tested0: &Tested) -> Search<'a> {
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
            return Search::Nothing(Some(Warning::NotStatic { rows_beyond: out.len(), rows: n, limit_sigma: tested.limit }));
        }
        let used = rows_of(&out, n);
        let refit = match fit_rows(Cow::Owned(s.subset(&used)), o) {
            Ok(f) => f,
            Err(_) if !flagged => break,
            Err(e) => {
                let w = Warning::ExclusionFailed { lines: lines(&next), reason: e.to_string() };
                if found.is_none() {
                    return Search::Nothing(Some(w));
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
        // a suspect the rows left do not predict (§3.8) cannot be told from a good reading
        // the fit needs: said, not left out
        if flagged && next.iter().any(|&i| retested.stats[i].is_none()) {
            failed = Some(Warning::ExclusionFailed {
                lines: lines(&next),
                reason: "the other rows do not determine what it should read".into(),
            });
            break;
        }
        if next.iter().all(|&i| retested.stats[i].is_none_or(|t| f64::from(t.sigma) <= retested.limit)) {
            break; // predicted by the fit without them, they are fine
        }
        excluded = out;
        found = Some((refit, retested));
    }
    match found {
        Some((fit, tested)) => Search::Found { excluded, fit: Box::new(fit), tested, failed },
        None => Search::Nothing(failed),
    }
}

/// Every row against the fit without it (docs/MODEL.md §3.8): its residual in the
/// least-squares scale of the other rows (`None`: not testable) and the limit that test is
/// held to. The search tests only its suspects so; this tests every row, one refit each,
/// to check the statistic's distribution on clean files.
pub fn deletion_test(s: &Samples, o: &Options, fit_rows: FitRows) -> Result<Vec<(Option<f64>, f64)>> {
    (0..s.len())
        .map(|i| {
            let used: Vec<usize> = (0..s.len()).filter(|&j| j != i).collect();
            let refit = fit_rows(Cow::Owned(s.subset(&used)), o)?;
            let tested = test(&refit, s, Some(&used));
            Ok((tested.stats[i].map(|t| f64::from(t.sigma)), tested.limit))
        })
        .collect()
}

/// Step 4: the fit to report and what the test did — the rows left out (or, kept by the
/// user, named), rows that cannot be tested, what the search said.
fn outcome<'a>(s: &Samples, mode: OutlierMode, fit0: Fit<'a>, tested0: Tested, search: Search<'a>) -> (Fit<'a>, Outcome) {
    let lines = |rows: &[usize]| rows.iter().map(|&i| s.line(i)).collect::<Vec<_>>();
    let untestable: Vec<usize> = (0..s.len()).filter(|&i| tested0.leverage.get(i).is_some_and(|&h| f64::from(h) > MAX_LEVERAGE)).collect();
    let mut warnings = Vec::new();
    if !untestable.is_empty() {
        warnings.push(Warning::Untestable { lines: lines(&untestable), max_leverage: MAX_LEVERAGE });
    }
    let (excluded, fit, tested) = match search {
        Search::Nothing(said) => {
            warnings.extend(said);
            return (fit0, Outcome { tested: tested0, excluded: vec![], warnings });
        }
        Search::Found { excluded, fit, tested, failed } => {
            warnings.extend(failed);
            (excluded, fit, tested)
        }
    };
    if mode == OutlierMode::Keep {
        // each row against the fit without the suspects
        warnings.push(Warning::GrossErrorsKept { lines: lines(&excluded), limit_sigma: tested.limit });
        return (fit0, Outcome { tested, excluded: vec![], warnings });
    }
    let excluded = excluded
        .iter()
        .map(|&i| {
            let t = tested.stats[i].unwrap_or(RowTest { sigma: f32::NAN, by: Suspect::Dip });
            ExcludedRow { line: s.line(i), triad: t.by, residual_sigma: f64::from(t.sigma) }
        })
        .collect();
    (*fit, Outcome { tested, excluded, warnings })
}

/// Fits every row, then the gross-error test in its four steps — unless the user keeps
/// the suspects (then they are named), or so many rows fail that the readings cannot
/// have been static (more than 20 % would have to go).
pub fn fit_robust<'a>(s: &'a Samples, o: &'a Options, fit_rows: FitRows) -> Result<(Fit<'a>, Outcome)> {
    let fit0 = fit_rows(Cow::Borrowed(s), o)?;
    if o.outliers == OutlierMode::Off {
        return Ok((fit0, Outcome::default()));
    }
    // 1. every row's residual in robust σ and 2. the file's limit
    let tested0 = test(&fit0, s, None);
    // 3. the search, where the fit can tell gross errors
    let search = match searchable(&fit0, &tested0, s) {
        Ok(()) => search(s, o, fit_rows, &tested0),
        Err(said) => Search::Nothing(said),
    };
    // 4. the outcome
    Ok(outcome(s, o.outliers, fit0, tested0, search))
}
