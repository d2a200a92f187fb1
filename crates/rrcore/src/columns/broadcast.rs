//! The broadcast rule of a batch's columns: a column of length 1 is one value shared by every
//! design ([`crate::checks`] refuses any other length but `n`).

/// The value of a column at batch index `i` (a length-1 column is broadcast).
#[inline(always)]
pub(crate) fn at(col: &[f64], i: usize) -> f64 {
    if col.len() == 1 {
        col[0]
    } else {
        col[i]
    }
}
