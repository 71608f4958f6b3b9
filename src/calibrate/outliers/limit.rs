//! Step 2 of the gross-error test: the limit a file's residuals are held to, in robust σ
//! (docs/MODEL.md §3.8) — 5, or higher where a clean file would exceed 5 too often (long
//! files, and the shortest, whose σ is itself uncertain).

use crate::base::distributions::studentized_tail;
use crate::base::stats::{robust_sigma_efficiency, robust_sigma_mean};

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
/// [`for_file`]).
pub fn limit_for(tests: usize, dims: usize, dof: f64) -> f64 {
    let p = FALSE_ALARM / tests.max(1) as f64;
    let tail = |x: f64| studentized_tail(x, dims, dof);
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

/// What a file's limit depends on.
pub struct FileShape {
    /// Rows in the file, and rows the fit used.
    pub rows: usize,
    pub used: usize,
    /// Triads in the fit.
    pub triads: usize,
    /// The most coefficients a triad's sensor frame fitted.
    pub coefficients: usize,
    /// Whether the file has table angles.
    pub angles: bool,
}

/// The limit for a file: a residual per triad per row (3 components with table angles,
/// else 1, and the dip of the pair). σ is the robust σ of the used rows' residual
/// components: worth their number less the parameters fitted to them (the sensor frame's
/// and, with angles, the three alignment angles) times the robust σ's efficiency in
/// degrees of freedom, and reading low by [`robust_sigma_mean`]; the limit, set in true
/// σ, is divided by that mean to be one in robust σ.
pub fn for_file(f: &FileShape) -> f64 {
    let per_row = if f.angles { f.triads } else { f.triads + (f.triads == 2) as usize };
    let dims = if f.angles { 3 } else { 1 };
    let params = if f.triads == 0 { 0 } else { f.coefficients + if f.angles { 3 } else { 0 } };
    let comps = dims * f.used;
    let dof = robust_sigma_efficiency(comps) * (comps as f64 - params as f64);
    limit_for(f.rows * per_row, dims, dof) / robust_sigma_mean(comps)
}

/// The limit for the fit without some rows, whose residuals are divided by the fit's own
/// noise estimate σ̂ on `dof` degrees of freedom (§3.6): a row left out is independent of
/// the rows that predict it and of σ̂, so its residual in σ̂ has the tail of
/// [`studentized_tail`] (F(k, ν)), nothing to correct; Bonferroni over the `testable` rows'
/// residuals (per row: a triad's, or the dip of the pair). ν is at most the residuals'
/// rank, their components less the parameters, counting the repeats of a setting (angles
/// and temperature, `settings` of them) once: they share what the model leaves there.
pub fn for_refit(f: &FileShape, testable: usize, dof: f64, settings: usize) -> f64 {
    let per_row = if f.angles { f.triads } else { f.triads + (f.triads == 2) as usize };
    let dims = if f.angles { 3 } else { 1 };
    let params = if f.triads == 0 { 0 } else { f.coefficients + if f.angles { 3 } else { 0 } };
    let rank = (dims * f.used.min(settings)) as f64 - params as f64;
    limit_for(testable * per_row, dims, dof.min(rank).max(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fit without one row of a 12-row profile with table angles: ν = 3·11 − 12 = 21
    /// at most, 12 testable rows of 2 triads, so F(3, 21)'s level for 24 residuals (5.28);
    /// a larger ν is capped there, and repeats of one setting count once.
    #[test]
    fn the_deletion_limit_is_f_on_the_rank() {
        let shape = FileShape { rows: 12, used: 11, triads: 2, coefficients: 9, angles: true };
        let want = limit_for(24, 3, 21.0);
        assert!(want > 5.2 && want < 5.4, "{want}");
        assert_eq!(for_refit(&shape, 12, 60.0, 11), want);
        assert_eq!(for_refit(&shape, 12, 15.0, 11), limit_for(24, 3, 15.0));
        // 11 rows read at 7 settings: ν ≤ 3·7 − 12 = 9
        assert_eq!(for_refit(&shape, 12, 60.0, 7), limit_for(24, 3, 9.0));
    }
}
