//! ODE integrators over fixed-size states: classic RK4 and Dormand–Prince 5(4) (DOP853, the
//! eighth-order pair, is in [`super::dop853`] and shares the settings and helpers here).
//!
//! Written by hand rather than taken from an ODE crate: the batch runs one integration per
//! design inside rayon's parallel loop, so the steppers must work on stack arrays with no
//! allocation and report failures as values. Both write the state at every requested output
//! time into a caller-provided callback.

use super::start_step::initial_step;
use crate::error::Stop;
use crate::lanes::real::Real;

/// Steps between two polls of the [`Stop`] flag (a poll is one relaxed load; this keeps even a
/// single long integration responsive to Ctrl-C within milliseconds).
pub(crate) const POLL_STEPS: u64 = 256;

/// The reason of a [`Failure`] caused by a raised [`Stop`] flag.
pub const INTERRUPTED: &str = "interrupted";

/// A system `y' = f(t, y)` with `N` states of scalar type `S` (`f64`, or lanes that carry
/// several systems integrated together with the same steps).
pub trait Ode<const N: usize, S = f64> {
    /// The derivative at `(t, y)`.
    fn rhs(&self, t: f64, y: &[S; N]) -> [S; N];
}

/// Step counts of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps (always 0 for RK4).
    pub rejected: u64,
    /// Right-hand side evaluations (SciPy's `nfev`), including the starting step's.
    pub evaluations: u64,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Time reached.
    pub t: f64,
    /// What went wrong.
    pub reason: String,
    /// The lane that failed (0 for a scalar integration).
    pub lane: usize,
}

impl Failure {
    /// The batch's error when its trajectory `index` failed so: [`crate::Error::Cancelled`]
    /// when it was stopped, else [`crate::Error::Integration`] with the reason.
    pub(crate) fn into_error(self, index: usize) -> crate::Error {
        if self.reason == INTERRUPTED {
            return crate::Error::Cancelled;
        }
        crate::Error::Integration {
            index,
            t: self.t,
            reason: self.reason,
        }
    }
}

#[inline(always)]
pub(crate) fn axpy<const N: usize, S: Real>(
    y: &[S; N],
    h: f64,
    terms: &[(f64, &[S; N])],
) -> [S; N] {
    let mut out = *y;
    for (c, k) in terms {
        let hc = S::splat(h * c);
        for (o, ki) in out.iter_mut().zip(k.iter()) {
            *o = *o + hc * *ki;
        }
    }
    out
}

/// DOPRI5's step factor after an accepted step with error `err` (at most 1 after a rejection).
/// Shared with the lanes' stepper ([`super::dopri5_lanes`]), so that a lane takes this
/// integrator's steps bit for bit.
#[inline(always)]
pub(crate) fn accept_factor(err: f64, rejected_last: bool) -> f64 {
    let fac = 0.9 * err.max(1e-10).powf(-0.2);
    fac.clamp(0.2, if rejected_last { 1.0 } else { 10.0 })
}

/// DOPRI5's step factor after a rejected step with error `err`, shared as [`accept_factor`].
#[inline(always)]
pub(crate) fn reject_factor(err: f64) -> f64 {
    (0.9 * err.powf(-0.2)).max(0.2)
}

pub(crate) fn finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// One classic fourth-order Runge–Kutta step of size `h` from `(t, y)`.
#[inline(always)]
pub fn rk4_step<const N: usize, S: Real>(f: &impl Ode<N, S>, t: f64, y: &[S; N], h: f64) -> [S; N] {
    let k1 = f.rhs(t, y);
    let k2 = f.rhs(t + 0.5 * h, &axpy(y, 0.5 * h, &[(1.0, &k1)]));
    let k3 = f.rhs(t + 0.5 * h, &axpy(y, 0.5 * h, &[(1.0, &k2)]));
    let k4 = f.rhs(t + h, &axpy(y, h, &[(1.0, &k3)]));
    axpy(
        y,
        h / 6.0,
        &[(1.0, &k1), (2.0, &k2), (2.0, &k3), (1.0, &k4)],
    )
}

/// Steps RK4 takes over the interval `dt` with the largest step `step`.
#[inline(always)]
fn rk4_steps(dt: f64, step: Option<f64>) -> f64 {
    // The relative slack keeps an interval that is a whole number of steps (up to rounding,
    // e.g. 0.005 / 0.001 = 5.000000000000001) from gaining an extra step.
    step.map_or(1.0, |s| (dt / s * (1.0 - 1e-12)).ceil().max(1.0))
}

/// The total number of RK4 steps through the times `t` with the largest step `step` (as a
/// float: with an absurd step it exceeds every integer type). Checked against `max_steps`
/// before integrating, so a tiny step fails at once instead of running for years.
pub fn rk4_step_count(t: &[f64], step: Option<f64>) -> f64 {
    t.windows(2).map(|w| rk4_steps(w[1] - w[0], step)).sum()
}

/// RK4 with a fixed step through the output times `t` (increasing). Each interval
/// `[t_j, t_j+1]` is split into `ceil(dt / step)` equal steps (one step when `step` is None).
/// `out(j, y)` receives the state at `t[j]`, starting with `y0` at `t[0]`. With lanes, the
/// integration fails when any lane stops being finite. Fails at once when the steps needed
/// exceed `max_steps`, and with the reason [`INTERRUPTED`] once `stop` is raised.
#[inline(always)]
pub fn rk4<const N: usize, S: Real>(
    f: &impl Ode<N, S>,
    t: &[f64],
    y0: [S; N],
    step: Option<f64>,
    max_steps: u64,
    stop: &Stop,
    mut out: impl FnMut(usize, &[S; N]),
) -> Result<Stats, Failure> {
    let needed = rk4_step_count(t, step);
    if needed > max_steps as f64 {
        return Err(Failure {
            t: t[0],
            reason: format!(
                "RK4 needs {needed:.3e} steps with step = {:e}, more than max_steps = \
                 {max_steps} (raise step or max_steps)",
                step.unwrap_or(f64::NAN)
            ),
            lane: 0,
        });
    }
    let mut y = y0;
    let mut stats = Stats::default();
    out(0, &y);
    for j in 1..t.len() {
        let dt = t[j] - t[j - 1];
        let m = rk4_steps(dt, step) as u64;
        let h = dt / m as f64;
        for i in 0..m {
            if i % POLL_STEPS == 0 && stop.raised() {
                return Err(Failure {
                    t: t[j - 1] + i as f64 * h,
                    reason: INTERRUPTED.into(),
                    lane: 0,
                });
            }
            y = rk4_step(f, t[j - 1] + i as f64 * h, &y, h);
        }
        stats.accepted += m;
        stats.evaluations += 4 * m;
        if let Some(lane) = y.iter().filter_map(|v| v.first_nonfinite()).min() {
            return Err(Failure {
                t: t[j],
                reason: "the state is no longer finite".into(),
                lane,
            });
        }
        out(j, &y);
    }
    Ok(stats)
}

/// The largest step budget (`max_steps`) accepted for one trajectory, by either method: at
/// 10-100 ns a step, about 10-100 s of work, far beyond any motion of this arm; a budget
/// above it would let a call run for hours before it could fail.
pub const MAX_STEPS: u64 = 1_000_000_000;

/// Settings of the adaptive methods ([`dopri5`] and [`super::dop853::dop853`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step allowed (`f64::INFINITY` for none).
    pub max_step: f64,
    /// Smallest step allowed before the integration is declared failed.
    pub min_step: f64,
    /// Most steps (accepted + rejected) allowed.
    pub max_steps: u64,
}

/// Below this `rtol` the default adaptive method is DOP853, at or above it dopri5.
///
/// The rule behind `simulate`'s default `method`: an eighth-order pair takes far fewer steps
/// than a fifth-order one once the tolerance is tight (on the benches' 10 s trajectory at
/// 1e-8, about 5x fewer steps for 2x the stages each), while at loose tolerances dopri5's
/// six stages a step cost less. The default tolerances (`rtol` = 1e-10) are below it, so the
/// default method is DOP853 — except under sampled torques (see [`default_is_dop853`]).
pub const DOP853_BELOW_RTOL: f64 = 1e-8;

/// Whether the adaptive method (when none is named) is DOP853: for `rtol` below
/// [`DOP853_BELOW_RTOL`] with a smooth right-hand side; dopri5 otherwise. Sampled torques are
/// not smooth (linear interpolation has kinks at the samples, cubic Hermite jumps in its
/// second derivative): an eighth-order error estimate misjudges steps across them, so DOP853
/// rejects more steps than it accepts there and still errs more than dopri5 (measured: 4e-9
/// against 4e-10 at rtol = 1e-12 on 400 cubic samples, with 2.5x the right-hand sides).
pub fn default_is_dop853(rtol: f64, smooth: bool) -> bool {
    smooth && rtol < DOP853_BELOW_RTOL
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            max_step: f64::INFINITY,
            min_step: 0.0,
            max_steps: 1_000_000,
        }
    }
}

// Dormand–Prince 5(4) tableau (Hairer, Nørsett, Wanner, Solving ODEs I, Table 5.2).
pub(crate) const C2: f64 = 1.0 / 5.0;
pub(crate) const C3: f64 = 3.0 / 10.0;
pub(crate) const C4: f64 = 4.0 / 5.0;
pub(crate) const C5: f64 = 8.0 / 9.0;
pub(crate) const A21: f64 = 1.0 / 5.0;
pub(crate) const A31: f64 = 3.0 / 40.0;
pub(crate) const A32: f64 = 9.0 / 40.0;
pub(crate) const A41: f64 = 44.0 / 45.0;
pub(crate) const A42: f64 = -56.0 / 15.0;
pub(crate) const A43: f64 = 32.0 / 9.0;
pub(crate) const A51: f64 = 19372.0 / 6561.0;
pub(crate) const A52: f64 = -25360.0 / 2187.0;
pub(crate) const A53: f64 = 64448.0 / 6561.0;
pub(crate) const A54: f64 = -212.0 / 729.0;
pub(crate) const A61: f64 = 9017.0 / 3168.0;
pub(crate) const A62: f64 = -355.0 / 33.0;
pub(crate) const A63: f64 = 46732.0 / 5247.0;
pub(crate) const A64: f64 = 49.0 / 176.0;
pub(crate) const A65: f64 = -5103.0 / 18656.0;
pub(crate) const A71: f64 = 35.0 / 384.0;
pub(crate) const A73: f64 = 500.0 / 1113.0;
pub(crate) const A74: f64 = 125.0 / 192.0;
pub(crate) const A75: f64 = -2187.0 / 6784.0;
pub(crate) const A76: f64 = 11.0 / 84.0;
// Error estimate: fifth- minus fourth-order weights.
pub(crate) const E1: f64 = 71.0 / 57600.0;
pub(crate) const E3: f64 = -71.0 / 16695.0;
pub(crate) const E4: f64 = 71.0 / 1920.0;
pub(crate) const E5: f64 = -17253.0 / 339200.0;
pub(crate) const E6: f64 = 22.0 / 525.0;
pub(crate) const E7: f64 = -1.0 / 40.0;
// Dense output of order 4 (Hairer's dopri5 `contd5`).
pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
pub(crate) const D7: f64 = 69997945.0 / 29380423.0;

fn error_norm<const N: usize>(
    err: &[f64; N],
    y0: &[f64; N],
    y1: &[f64; N],
    tol: &Tolerances,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let sc = tol.atol + tol.rtol * y0[i].abs().max(y1[i].abs());
        sum += (err[i] / sc) * (err[i] / sc);
    }
    (sum / N as f64).sqrt()
}

/// A step cap that needs more steps than the budget fails at once (as RK4's does), instead
/// of running for years before `max_steps` is reached.
pub(crate) fn within_budget(
    method: &str,
    t0: f64,
    t_end: f64,
    tol: &Tolerances,
) -> Result<(), Failure> {
    let needed = (t_end - t0) / tol.max_step;
    if needed > tol.max_steps as f64 {
        return Err(Failure {
            t: t0,
            reason: format!(
                "{method} needs at least {needed:.3e} steps with max_step = {:e}, more than \
                 max_steps = {} (raise max_step or max_steps)",
                tol.max_step, tol.max_steps
            ),
            lane: 0,
        });
    }
    Ok(())
}

/// The start shared by dopri5 and DOP853: the step budget checked against the span, the
/// initial state written at `t[0]`; on a span with nothing to step (one time, or all equal)
/// the initial state written at every time. Returns whether there is stepping to do.
#[inline(always)]
pub(crate) fn adaptive_start<const N: usize>(
    method: &str,
    t: &[f64],
    y0: &[f64; N],
    tol: &Tolerances,
    out: &mut impl FnMut(usize, &[f64; N]),
) -> Result<bool, Failure> {
    let (t0, t_end) = (t[0], t[t.len() - 1]);
    within_budget(method, t0, t_end, tol)?;
    out(0, y0);
    if t.len() == 1 || t_end == t0 {
        for j in 1..t.len() {
            out(j, y0);
        }
        return Ok(false);
    }
    Ok(true)
}

/// The checks before every adaptive step, shared by dopri5 and DOP853: Ctrl-C (polled every
/// [`POLL_STEPS`] steps), the step budget (accepted + rejected) and the step's underflow.
#[inline(always)]
pub(crate) fn step_guard(
    stats: &Stats,
    tc: f64,
    h: f64,
    tol: &Tolerances,
    stop: &Stop,
) -> Result<(), Failure> {
    let steps = stats.accepted + stats.rejected;
    let fail = |reason: String| {
        Err(Failure {
            t: tc,
            reason,
            lane: 0,
        })
    };
    if steps.is_multiple_of(POLL_STEPS) && stop.raised() {
        return fail(INTERRUPTED.into());
    }
    if steps >= tol.max_steps {
        return fail(format!("max_steps = {} exceeded", tol.max_steps));
    }
    if h < tol.min_step || tc + h == tc {
        return fail(format!("step size {h:e} underflow"));
    }
    Ok(())
}

/// Adaptive Dormand–Prince 5(4) with error control from `t[0]` to the last output time.
///
/// Steps are chosen by the error estimate alone (no shortening to hit output times, except the
/// last step, which ends at `t[last]`); the states at the output times come from the method's
/// fourth-order dense output. `out(j, y)` receives the state at `t[j]`. Fails with the reason
/// [`INTERRUPTED`] once `stop` is raised.
#[inline(always)]
pub fn dopri5<const N: usize>(
    f: &impl Ode<N>,
    t: &[f64],
    y0: [f64; N],
    tol: &Tolerances,
    stop: &Stop,
    mut out: impl FnMut(usize, &[f64; N]),
) -> Result<Stats, Failure> {
    let (t0, t_end) = (t[0], t[t.len() - 1]);
    let mut stats = Stats::default();
    let mut y = y0;
    if !adaptive_start("dopri5", t, &y, tol, &mut out)? {
        return Ok(stats);
    }
    let mut k1 = f.rhs(t0, &y);
    let mut h = initial_step(f, t0, &y, &k1, tol, t_end - t0, 1.0 / 5.0);
    stats.evaluations += 2;
    let mut tc = t0;
    let mut next = 1; // next output index
    let mut rejected_last = false;
    while next < t.len() {
        step_guard(&stats, tc, h, tol, stop)?;
        let last = tc + h >= t_end;
        let h_try = if last { t_end - tc } else { h };
        let k2 = f.rhs(tc + C2 * h_try, &axpy(&y, h_try, &[(A21, &k1)]));
        let k3 = f.rhs(tc + C3 * h_try, &axpy(&y, h_try, &[(A31, &k1), (A32, &k2)]));
        let k4 = f.rhs(
            tc + C4 * h_try,
            &axpy(&y, h_try, &[(A41, &k1), (A42, &k2), (A43, &k3)]),
        );
        let k5 = f.rhs(
            tc + C5 * h_try,
            &axpy(&y, h_try, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
        );
        let k6 = f.rhs(
            tc + h_try,
            &axpy(
                &y,
                h_try,
                &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
            ),
        );
        let y1 = axpy(
            &y,
            h_try,
            &[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
        );
        let t1 = if last { t_end } else { tc + h_try };
        let k7 = f.rhs(t1, &y1);
        stats.evaluations += 6;
        let mut e = [0.0; N];
        for i in 0..N {
            e[i] = h_try
                * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        }
        let err = error_norm(&e, &y, &y1, tol);
        if !err.is_finite() || !finite(&y1) {
            // A non-finite trial is treated as a failed step: shrink and retry.
            stats.rejected += 1;
            h = 0.2 * h_try;
            rejected_last = true;
            continue;
        }
        if err <= 1.0 {
            stats.accepted += 1;
            // Dense output on [tc, t1] for every output time it covers.
            while next < t.len() && (t[next] <= t1 || last) {
                let theta = (t[next] - tc) / h_try;
                let th1 = 1.0 - theta;
                let mut yo = [0.0; N];
                for i in 0..N {
                    let r1 = y[i];
                    let r2 = y1[i] - y[i];
                    let r3 = h_try * k1[i] - r2;
                    let r4 = r2 - h_try * k7[i] - r3;
                    let r5 = h_try
                        * (D1 * k1[i]
                            + D3 * k3[i]
                            + D4 * k4[i]
                            + D5 * k5[i]
                            + D6 * k6[i]
                            + D7 * k7[i]);
                    yo[i] = r1 + theta * (r2 + th1 * (r3 + theta * (r4 + th1 * r5)));
                }
                if t[next] == t1 {
                    yo = y1; // exact at the step's end
                }
                out(next, &yo);
                next += 1;
            }
            y = y1;
            k1 = k7; // first same as last
            tc = t1;
            h = (h_try * accept_factor(err, rejected_last)).min(tol.max_step);
            rejected_last = false;
        } else {
            stats.rejected += 1;
            h = h_try * reject_factor(err);
            rejected_last = true;
        }
    }
    Ok(stats)
}

#[cfg(test)]
#[path = "integrate_tests.rs"]
mod tests;
