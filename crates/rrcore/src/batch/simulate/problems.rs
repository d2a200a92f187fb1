//! What went wrong first over a simulation's parallel tasks: the lowest design's integration
//! failure and the first non-finite output.

use crate::algorithm::integrate::{Failure, Stats};
use crate::batch::parallel::NonFiniteAt;
use crate::error::Stop;
use crate::lanes::scan::first_nonfinite;
use rayon::prelude::*;
use std::sync::Mutex;

/// The first non-finite value of a design's output row, as a flat sample index.
fn row_nonfinite(b: usize, nt: usize, row: &[&mut [f64]]) -> Option<NonFiniteAt> {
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

/// Runs `run(first, rows, stats)` in parallel on consecutive groups of `size` designs (their
/// output rows of `nt` samples and step counts; `first` is the group's first design), a group
/// skipped once `stop` is raised, and gathers what went wrong first: the failure `run` returns
/// (design and why) and the first non-finite value of the rows it wrote. The one driver of
/// every simulation path, whatever a group is (lanes of designs, or one design).
pub(super) fn run_groups<const K: usize, F>(
    rows: &mut [[&mut [f64]; K]],
    stats: &mut [Stats],
    size: usize,
    nt: usize,
    stop: &Stop,
    run: F,
) -> FirstProblem
where
    F: Fn(usize, &mut [[&mut [f64]; K]], &mut [Stats]) -> Option<(usize, Failure)> + Sync,
{
    let problem = Mutex::new(FirstProblem::default());
    // Rare (an error follows), so a lock is fine.
    let report = || problem.lock().unwrap_or_else(|e| e.into_inner());
    rows.par_chunks_mut(size)
        .zip(stats.par_chunks_mut(size))
        .enumerate()
        .for_each(|(g, (rows, stats))| {
            if stop.raised() {
                return;
            }
            let first = g * size;
            if let Some((b, f)) = run(first, rows, stats) {
                report().fail(b, f);
            }
            let bad = rows
                .iter()
                .enumerate()
                .find_map(|(l, row)| row_nonfinite(first + l, nt, row));
            if let Some(at) = bad {
                report().bad(at);
            }
        });
    problem.into_inner().unwrap_or_else(|e| e.into_inner())
}

/// [`run_groups`] one design at a time: `run(b, row)` integrates design `b` into its row and
/// returns its step counts or its failure.
pub(super) fn run_designs<const K: usize, F>(
    rows: &mut [[&mut [f64]; K]],
    stats: &mut [Stats],
    nt: usize,
    stop: &Stop,
    run: F,
) -> FirstProblem
where
    F: Fn(usize, &mut [&mut [f64]; K]) -> Result<Stats, Failure> + Sync,
{
    run_groups(rows, stats, 1, nt, stop, |b, rows, stats| {
        match run(b, &mut rows[0]) {
            Ok(s) => {
                stats[0] = s;
                None
            }
            Err(f) => Some((b, f)),
        }
    })
}
