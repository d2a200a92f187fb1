//! What went wrong first over a simulation's parallel tasks: the lowest design's integration
//! failure and the first non-finite output.

use super::inputs::Row;
use crate::algorithm::integrate::Failure;
use crate::batch::parallel::NonFiniteAt;
use crate::lanes::scan::first_nonfinite;

/// The first non-finite value of a design's output row, as a flat sample index.
pub(super) fn row_nonfinite(b: usize, nt: usize, row: &Row<'_>) -> Option<NonFiniteAt> {
    row.iter().enumerate().find_map(|(i, buf)| {
        first_nonfinite(buf).map(|j| NonFiniteAt {
            index: b * nt + j,
            buf: i,
            value: buf[j],
        })
    })
}

/// What went wrong first (lowest design index) over the parallel tasks.
#[derive(Default)]
pub(super) struct FirstProblem {
    pub(super) failure: Option<(usize, Failure)>,
    pub(super) nonfinite: Option<NonFiniteAt>,
}

impl FirstProblem {
    pub(super) fn fail(&mut self, b: usize, f: Failure) {
        if self.failure.as_ref().is_none_or(|(i, _)| b < *i) {
            self.failure = Some((b, f));
        }
    }

    pub(super) fn bad(&mut self, at: NonFiniteAt) {
        if self
            .nonfinite
            .is_none_or(|g| (at.index, at.buf) < (g.index, g.buf))
        {
            self.nonfinite = Some(at);
        }
    }
}
