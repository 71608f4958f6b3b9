//! Sums over rows in fixed blocks of [`BLOCK`] rows, added in block order: natively the
//! blocks run on all cores (rayon), in wasm one after another — the same blocks and the
//! same order of addition, so both give the same bits.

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
