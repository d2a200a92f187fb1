//! Hairer's starting step of the adaptive integrators: an explicit Euler step's behaviour
//! sets the scale. Written in two parts around its second right-hand side, so that the lanes'
//! driver ([`super::integrate_lanes`]), which evaluates that right-hand side for all lanes
//! at once, runs per lane the arithmetic of the scalar [`initial_step`].

use super::integrate::{axpy, Ode, Tolerances};

/// What the first part hands to the second: the norm of `f0`, the trial step `h0` and the
/// span that caps both steps.
pub(crate) struct StartNorms {
    d1: f64,
    /// The explicit Euler trial step; the second right-hand side is at `t0 + h0`.
    pub(crate) h0: f64,
    span: f64,
}

#[inline(always)]
fn start_norm<const N: usize>(v: &[f64; N], y0: &[f64; N], tol: &Tolerances) -> f64 {
    let s: f64 = (0..N)
        .map(|i| (v[i] / (tol.atol + tol.rtol * y0[i].abs())).powi(2))
        .sum();
    (s / N as f64).sqrt()
}

/// The first part, from `f0 = f(t0, y0)`: the trial step `h0` (at most `span`).
#[inline(always)]
pub(crate) fn start_first<const N: usize>(
    y0: &[f64; N],
    f0: &[f64; N],
    tol: &Tolerances,
    span: f64,
) -> StartNorms {
    let (d0, d1) = (start_norm(y0, y0, tol), start_norm(f0, y0, tol));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    StartNorms {
        d1,
        h0: h0.min(span),
        span,
    }
}

/// The second part, from `f1 = f(t0 + h0, y0 + h0 f0)`: the starting step; `exponent` is one
/// over the error estimator's order plus one (1/5 for dopri5, 1/8 for DOP853).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // the scalar code's loop, kept for its arithmetic
pub(crate) fn start_second<const N: usize>(
    s: &StartNorms,
    y0: &[f64; N],
    f0: &[f64; N],
    f1: &[f64; N],
    tol: &Tolerances,
    exponent: f64,
) -> f64 {
    let (d1, h0, span) = (s.d1, s.h0, s.span);
    let mut diff = [0.0; N];
    for i in 0..N {
        diff[i] = f1[i] - f0[i];
    }
    let d2 = start_norm(&diff, y0, tol) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(exponent)
    };
    (100.0 * h0).min(h1).min(span).min(tol.max_step)
}

/// The starting step of one system from `(t0, y0)` with `f0 = f(t0, y0)`.
pub(crate) fn initial_step<const N: usize>(
    f: &impl Ode<N>,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    tol: &Tolerances,
    span: f64,
    exponent: f64,
) -> f64 {
    let s = start_first(y0, f0, tol, span);
    let y1 = axpy(y0, s.h0, &[(1.0, f0)]);
    let f1 = f.rhs(t0 + s.h0, &y1);
    start_second(&s, y0, f0, &f1, tol, exponent)
}
