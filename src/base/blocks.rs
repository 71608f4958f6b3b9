//! Sums over rows in fixed blocks of [`BLOCK`] rows, added in block order: natively the
//! blocks run on all cores (rayon), in wasm one after another — the same blocks and the
//! same order of addition, so both give the same bits. Also independent pieces of work
//! side by side ([`both`], [`each_of`]): the same results whichever thread runs them.

use std::ops::Range;

/// Rows per block.
pub const BLOCK: usize = 8192;

/// `f` over the blocks of `0..n` in order, on this thread: the same as one loop over the
/// rows (the same bits), but a call per block. In wasm that is what lets a long pass run
/// optimized code: the engine first compiles a function with its baseline compiler and
/// swaps in optimized code only between calls (there is no on-stack replacement), so a
/// loop over a million rows inside one call would run baseline code to its end.
pub fn each(n: usize, mut f: impl FnMut(Range<usize>)) {
    #[inline(never)]
    fn one(f: &mut impl FnMut(Range<usize>), rows: Range<usize>) {
        f(rows)
    }
    for b in 0..n.div_ceil(BLOCK) {
        one(&mut f, b * BLOCK..((b + 1) * BLOCK).min(n));
    }
}

/// Rows below which [`both`] and [`each_of`] stay on the calling thread: handing work to
/// another thread and waiting for it costs tens of µs on a shared machine (all of 24 rows'
/// calibration is ~150 µs natively, and went to ~290 µs with its triads on two threads).
pub const CONCURRENT_ROWS: usize = 100;

/// `a()` and `b()`, for independent work on `rows` rows (such as the two triads of a
/// calibration): natively at the same time (rayon) from [`CONCURRENT_ROWS`] rows, else and
/// in wasm one after the other.
pub fn both<A: Send, B: Send>(rows: usize, a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B + Send) -> (A, B) {
    #[cfg(not(target_arch = "wasm32"))]
    if rows >= CONCURRENT_ROWS {
        return rayon::join(a, b);
    }
    let _ = rows;
    (a(), b())
}

/// `f` of every item (work on `rows` rows each), natively at the same time as [`both`], the
/// results in order.
pub fn each_of<T: Sync, R: Send>(rows: usize, items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    match items {
        [a, b] => {
            let (x, y) = both(rows, || f(a), || f(b));
            vec![x, y]
        }
        _ => items.iter().map(f).collect(),
    }
}

/// `f` over the blocks of `0..n`, their results in block order.
pub fn results<T: Send>(n: usize, f: impl Fn(Range<usize>) -> T + Sync + Send) -> Vec<T> {
    let range = move |b: usize| b * BLOCK..((b + 1) * BLOCK).min(n);
    map(n.div_ceil(BLOCK), |b| f(range(b)))
}

/// `f` over the blocks of `0..n`, then the blocks' results merged in order.
pub fn fold<T: Send>(n: usize, f: impl Fn(Range<usize>) -> T + Sync + Send, mut merge: impl FnMut(&mut T, T)) -> Option<T> {
    let mut it = results(n, f).into_iter();
    let mut acc = it.next()?;
    for r in it {
        merge(&mut acc, r);
    }
    Some(acc)
}

#[cfg(not(target_arch = "wasm32"))]
fn map<T: Send>(blocks: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    use rayon::prelude::*;
    if blocks <= 1 {
        return (0..blocks).map(f).collect(); // no thread for a small input
    }
    (0..blocks).into_par_iter().map(f).collect()
}

// One call per block, never inlined into the loop over blocks (see [`each`]).
#[cfg(target_arch = "wasm32")]
fn map<T: Send>(blocks: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[inline(never)]
    fn one<T>(f: &impl Fn(usize) -> T, b: usize) -> T {
        f(b)
    }
    (0..blocks).map(|b| one(&f, b)).collect()
}
