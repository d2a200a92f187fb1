//! Loading blocks of lanes from columns and storing them back, with the tail of a block
//! repeating its last sample so every sample is computed by the same code wherever it falls.

use crate::lanes::real::Lanes;

/// Lanes `c[base + j0 .. base + j0 + W]`, the tail (past `j1`) repeating `c[base + j1 - 1]`.
/// A plain function with plain loops, no closures: a call left in a vector kernel makes the
/// compiler keep every lane in memory around it (all vector registers are caller-saved), which
/// cost the inverse dynamics 30%.
#[inline(always)]
pub(crate) fn load_lanes<const W: usize>(c: &[f64], base: usize, j0: usize, j1: usize) -> Lanes<W> {
    let mut a = [0.0; W];
    if j0 + W <= j1 {
        a.copy_from_slice(&c[base + j0..base + j0 + W]);
    } else {
        for (l, v) in a.iter_mut().enumerate() {
            *v = c[base + (j0 + l).min(j1 - 1)];
        }
    }
    Lanes(a)
}

/// Stores the first `m` lanes of `v` at `buf[k..]` (plain loops, no memcpy call: see
/// [`load_lanes`]).
#[inline(always)]
pub(crate) fn store_lanes<const W: usize>(buf: &mut [f64], k: usize, m: usize, v: &Lanes<W>) {
    if m == W {
        buf[k..k + W].copy_from_slice(&v.0);
    } else {
        for (b, x) in buf[k..k + m].iter_mut().zip(v.0) {
            *b = x;
        }
    }
}
