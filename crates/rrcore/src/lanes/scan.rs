//! Vectorized scans of whole slices (all finite, strictly increasing), dispatched to the
//! widest instruction set: they read every input and every output of every call.

use crate::lanes::simd;

/// The first value of `buf` that is not finite. Fast path without branches (`x * 0` is 0 for a
/// finite `x` and NaN otherwise; eight sums let the compiler vectorize), so checking every
/// output while it is still in cache costs about a percent of computing it.
#[inline]
pub(crate) fn first_nonfinite(buf: &[f64]) -> Option<usize> {
    if simd::dispatch(AllFinite(buf)) {
        None
    } else {
        buf.iter().position(|v| !v.is_finite())
    }
}

/// Whether every value is finite, compiled for the widest vectors (see `simd`).
struct AllFinite<'a>(&'a [f64]);

impl simd::Kernel for AllFinite<'_> {
    type Output = bool;
    #[inline(always)]
    fn run(self) -> bool {
        let mut acc = [0.0f64; 16];
        let mut blocks = self.0.chunks_exact(16);
        for c in &mut blocks {
            for (a, v) in acc.iter_mut().zip(c) {
                *a += v * 0.0;
            }
        }
        let tail: f64 = blocks.remainder().iter().map(|v| v * 0.0).sum();
        acc.iter().sum::<f64>() + tail == 0.0
    }
}

/// Whether the times increase strictly (a NaN fails `>`), compiled for the widest vectors.
struct Increasing<'a>(&'a [f64]);

impl simd::Kernel for Increasing<'_> {
    type Output = bool;
    #[inline(always)]
    fn run(self) -> bool {
        let t = self.0;
        if t.len() < 2 {
            return true;
        }
        // Branch-free over blocks: count the steps that increase (a NaN fails `>`).
        let (a, b) = (&t[..t.len() - 1], &t[1..]);
        let mut good = [0u64; 8];
        let mut ca = a.chunks_exact(8);
        let mut cb = b.chunks_exact(8);
        for (x, y) in (&mut ca).zip(&mut cb) {
            for l in 0..8 {
                good[l] += u64::from(y[l] > x[l]);
            }
        }
        let tail = ca
            .remainder()
            .iter()
            .zip(cb.remainder())
            .filter(|(x, y)| y > x)
            .count();
        good.iter().sum::<u64>() + tail as u64 == a.len() as u64
    }
}

/// Whether the values increase strictly (a NaN fails), vectorized.
#[inline]
pub(crate) fn increasing(t: &[f64]) -> bool {
    simd::dispatch(Increasing(t))
}
