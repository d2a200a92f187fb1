//! Adaptive integration of `W` systems in vector lanes, each lane with its own time, step
//! size, acceptance and output times (docs/theory.md §21).
//!
//! The scalar integrators ([`super::integrate::dopri5`], [`super::dop853::dop853`]) step one
//! system; here `W` systems share each right-hand side evaluation (one [`Lanes`] call), while
//! everything that decides a step is per lane: the step `h`, the error norm, accept or reject,
//! the next output index, the step budget and the failure. A lane's arithmetic is the scalar
//! integrator's, operation for operation (lane operations are element-wise IEEE arithmetic),
//! so a lane's trajectory is the scalar one bit for bit, whatever the other lanes hold. When a
//! lane's system is done (or fails), the lane takes the next system of the chunk
//! ([`LaneProblem::load`]); lanes with nothing left idle with a zero step.

use super::integrate::{step_guard, within_budget, Failure, Stats, Tolerances};
use super::start_step::{start_first, start_second, StartNorms};
use crate::error::Stop;
use crate::lanes::real::{Lanes, Real};

/// A system `y' = f(t, y)` in `W` lanes, each lane at its own time.
pub(crate) trait LaneOde<const N: usize, const W: usize> {
    /// The derivative of every lane at its `(t, y)`.
    fn rhs(&self, t: Lanes<W>, y: &[Lanes<W>; N]) -> [Lanes<W>; N];
}

/// The systems integrated, `items` of them, and where their results go.
pub(crate) trait LaneProblem<const N: usize, const W: usize>: LaneOde<N, W> {
    /// Puts system `item` into lane `lane` (its parameters); returns its initial state.
    fn load(&mut self, lane: usize, item: usize) -> [f64; N];
    /// The state of system `item` at output time `j`.
    fn write(&mut self, item: usize, j: usize, y: &[f64; N]);
    /// System `item` is done: its step counts, or why it stopped.
    fn finish(&mut self, item: usize, result: Result<Stats, Failure>);
}

/// An embedded Runge–Kutta pair stepped in lanes (the arithmetic of its scalar integrator).
pub(crate) trait LaneMethod<const N: usize, const W: usize> {
    /// The method's name in failure messages.
    const NAME: &'static str;
    /// One over the error estimator's order plus one (for the starting step and the factors).
    const EXPONENT: f64;
    /// Right-hand sides per trial step.
    const STAGES: u64;
    /// Extra right-hand sides of the dense output on a step with an output inside.
    const DENSE_STAGES: u64;
    /// The stage that holds `f(t1, y1)` after a trial (the next step's first, by
    /// first-same-as-last).
    const LAST: usize;
    /// The stages of the last trial step, `k[0]` the first.
    fn stages(&mut self) -> &mut [[Lanes<W>; N]];
    /// The first stage `f(t, y)` (set at the start, and by first-same-as-last after a step).
    #[inline(always)]
    fn first(&mut self) -> &mut [Lanes<W>; N] {
        &mut self.stages()[0]
    }
    /// A trial step of size `h` from `(tc, y)` ending at `t1`: the new state, the error norm
    /// of each lane and whether its trial is finite.
    fn trial<F: LaneOde<N, W>>(
        &mut self,
        f: &F,
        tc: Lanes<W>,
        y: &[Lanes<W>; N],
        h: Lanes<W>,
        t1: Lanes<W>,
        tol: &Tolerances,
    ) -> ([Lanes<W>; N], [f64; W], [bool; W]);
    /// Readies the dense output of the trial step (all lanes; used where a lane needs it).
    fn prepare_dense<F: LaneOde<N, W>>(
        &mut self,
        f: &F,
        tc: Lanes<W>,
        y: &[Lanes<W>; N],
        y1: &[Lanes<W>; N],
        h: Lanes<W>,
    );
    /// Lane `l`'s dense output at `theta` of the step from `y` (its values) to `y1`.
    fn dense_at(&self, l: usize, y: &[f64; N], y1: &[f64; N], h: f64, theta: f64) -> [f64; N];
    /// Lane `l` accepted its step: its last stage becomes its next first.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // one lane of two stages: a plain loop reads best
    fn advance(&mut self, l: usize) {
        let k = self.stages();
        for i in 0..N {
            k[0][i].0[l] = k[Self::LAST][i].0[l];
        }
    }
    /// The step factor after an accepted step with error `err`.
    fn accept_factor(err: f64, rejected_last: bool) -> f64;
    /// The step factor after a rejected step with error `err`.
    fn reject_factor(err: f64) -> f64;
}

/// The error norm's scale of one component, `atol + rtol max(|y|, |y1|)`, as the scalar
/// integrators compute it (the same operations in every lane).
#[inline(always)]
pub(crate) fn error_scale<const W: usize>(tol: &Tolerances, y: Lanes<W>, y1: Lanes<W>) -> Lanes<W> {
    let abs = |v: Lanes<W>| Lanes(v.0.map(f64::abs));
    Lanes::splat(tol.atol) + Lanes::splat(tol.rtol) * abs(y).max(abs(y1))
}

/// Whether every component of each of `ys` is finite, lane by lane (a trial that is not is
/// rejected, as in the scalar integrators).
#[inline(always)]
pub(crate) fn finite_lanes<const N: usize, const W: usize>(ys: &[&[Lanes<W>; N]]) -> [bool; W] {
    std::array::from_fn(|l| ys.iter().all(|y| (0..N).all(|i| y[i].0[l].is_finite())))
}

/// Lane `l` of the states `y`.
#[inline(always)]
fn lane<const N: usize, const W: usize>(y: &[Lanes<W>; N], l: usize) -> [f64; N] {
    std::array::from_fn(|i| y[i].0[l])
}

/// The per-lane state of the driver.
struct LaneState {
    /// The lane's system, `None` when the lane idles.
    item: Option<usize>,
    tc: f64,
    h: f64,
    next: usize,
    rejected_last: bool,
    fresh: bool,
    stats: Stats,
}

/// Integrates systems `0 .. items` of `p` from `t[0]` to the last output time (`t` strictly
/// increasing, at least two times), `W` at a time, each lane as the method's scalar
/// integrator would: `p.write(item, j, y)` receives the state at `t[j]` and `p.finish` the
/// step counts or the failure. Systems are taken in order as lanes free up.
#[inline(always)]
pub(crate) fn integrate_lanes<const N: usize, const W: usize, M, P>(
    method: &mut M,
    p: &mut P,
    items: usize,
    t: &[f64],
    tol: &Tolerances,
    stop: &Stop,
) where
    M: LaneMethod<N, W>,
    P: LaneProblem<N, W>,
{
    let (t0, t_end) = (t[0], t[t.len() - 1]);
    if let Err(f) = within_budget(M::NAME, t0, t_end, tol) {
        for item in 0..items {
            p.finish(item, Err(f.clone()));
        }
        return;
    }
    let span = t_end - t0;
    let mut y = [Lanes::<W>::splat(0.0); N];
    let mut taken = 0;
    let mut st: [LaneState; W] = std::array::from_fn(|_| LaneState {
        item: None,
        tc: t0,
        h: 0.0,
        next: 1,
        rejected_last: false,
        fresh: false,
        stats: Stats::default(),
    });
    for (l, s) in st.iter_mut().enumerate() {
        // Idle lanes hold a copy of the first system (finite values, no slow paths).
        let item = if taken < items {
            taken += 1;
            Some(taken - 1)
        } else {
            None
        };
        let y0 = p.load(l, item.unwrap_or(0));
        for i in 0..N {
            y[i].0[l] = y0[i];
        }
        if let Some(it) = item {
            p.write(it, 0, &y0);
        }
        s.item = item;
        s.fresh = item.is_some();
    }
    while st.iter().any(|s| s.item.is_some()) {
        if st.iter().any(|s| s.fresh) {
            // The starting step of the new lanes (two right-hand sides, for all lanes).
            let f0 = p.rhs(Lanes::splat(t0), &y);
            let starts: [StartNorms; W] =
                std::array::from_fn(|l| start_first(&lane(&y, l), &lane(&f0, l), tol, span));
            let h0 = Lanes::from_fn(|l| if st[l].fresh { starts[l].h0 } else { 0.0 });
            let mut y1 = y;
            for i in 0..N {
                // The scalar `axpy(y0, h0, &[(1.0, f0)])`.
                y1[i] = y1[i] + h0 * Lanes::splat(1.0) * f0[i];
            }
            let f1 = p.rhs(Lanes::splat(t0) + h0, &y1);
            let k0 = method.first();
            for (l, s) in st.iter_mut().enumerate() {
                if !s.fresh {
                    continue;
                }
                for i in 0..N {
                    k0[i].0[l] = f0[i].0[l];
                }
                let (y0l, f0l, f1l) = (lane(&y, l), lane(&f0, l), lane(&f1, l));
                s.h = start_second(&starts[l], &y0l, &f0l, &f1l, tol, M::EXPONENT);
                s.stats.evaluations += 2;
                s.fresh = false;
            }
        }
        // The checks before the step (budget, underflow, Ctrl-C), per lane.
        let mut active = [false; W];
        let mut last = [false; W];
        let mut h_try = [0.0; W];
        for (l, s) in st.iter_mut().enumerate() {
            let Some(item) = s.item else { continue };
            if let Err(f) = step_guard(&s.stats, s.tc, s.h, tol, stop) {
                p.finish(item, Err(f));
                s.item = None;
                continue;
            }
            active[l] = true;
            last[l] = s.tc + s.h >= t_end;
            h_try[l] = if last[l] { t_end - s.tc } else { s.h };
        }
        let tc = Lanes::from_fn(|l| st[l].tc);
        let h = Lanes(h_try);
        let t1 = Lanes::from_fn(|l| if last[l] { t_end } else { st[l].tc + h_try[l] });
        if active.iter().any(|&a| a) {
            let (y1, err, ok) = method.trial(p, tc, &y, h, t1, tol);
            // Which accepted lanes have an output strictly inside their step.
            let mut accepted = [false; W];
            let mut dense = [false; W];
            for l in 0..W {
                if !active[l] {
                    continue;
                }
                let s = &mut st[l];
                s.stats.evaluations += M::STAGES;
                if !ok[l] || !err[l].is_finite() {
                    // A non-finite trial is treated as a failed step: shrink and retry.
                    s.stats.rejected += 1;
                    s.h = 0.2 * h_try[l];
                    s.rejected_last = true;
                } else if err[l] <= 1.0 {
                    accepted[l] = true;
                    let mut j = s.next;
                    while j < t.len() && (t[j] <= t1.0[l] || last[l]) {
                        dense[l] |= t[j] != t1.0[l];
                        j += 1;
                    }
                } else {
                    s.stats.rejected += 1;
                    s.h = h_try[l] * M::reject_factor(err[l]);
                    s.rejected_last = true;
                }
            }
            if dense.iter().any(|&d| d) {
                method.prepare_dense(p, tc, &y, &y1, h);
            }
            for l in 0..W {
                if !accepted[l] {
                    continue;
                }
                let s = &mut st[l];
                let item = s.item.unwrap_or(0);
                s.stats.accepted += 1;
                if dense[l] {
                    s.stats.evaluations += M::DENSE_STAGES;
                }
                let (yl, y1l) = (lane(&y, l), lane(&y1, l));
                let t1l = t1.0[l];
                while s.next < t.len() && (t[s.next] <= t1l || last[l]) {
                    let yo = if t[s.next] == t1l {
                        y1l // exact at the step's end
                    } else {
                        method.dense_at(l, &yl, &y1l, h_try[l], (t[s.next] - s.tc) / h_try[l])
                    };
                    p.write(item, s.next, &yo);
                    s.next += 1;
                }
                for i in 0..N {
                    y[i].0[l] = y1l[i];
                }
                method.advance(l);
                s.tc = t1l;
                let fac = M::accept_factor(err[l], s.rejected_last);
                s.h = (h_try[l] * fac).min(tol.max_step);
                s.rejected_last = false;
                if s.next >= t.len() {
                    p.finish(item, Ok(s.stats));
                    s.item = None;
                }
            }
        }
        // Lanes that are done take the next systems.
        for (l, s) in st.iter_mut().enumerate() {
            if s.item.is_some() || taken >= items {
                continue;
            }
            let item = taken;
            taken += 1;
            let y0 = p.load(l, item);
            for i in 0..N {
                y[i].0[l] = y0[i];
            }
            p.write(item, 0, &y0);
            *s = LaneState {
                item: Some(item),
                tc: t0,
                h: 0.0,
                next: 1,
                rejected_last: false,
                fresh: true,
                stats: Stats::default(),
            };
        }
    }
}
