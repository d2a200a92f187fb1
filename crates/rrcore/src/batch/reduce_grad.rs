//! Gradients of the sweep's reductions ([`super::reduce`]) with respect to named parameters
//! (docs/theory.md §19): per design, the derivative of each reduction's own formula, with the
//! per-sample derivatives of the torques, the rates and the loads from the dual-number kernel
//! ([`super::derivatives`]) and the same trapezoid weights as the reductions.
//!
//! With `w_j` the trapezoid weights, `S = t_last - t_0` and `x'` the derivative along one
//! parameter:
//!
//! * an rms `sqrt(sum w M^2 / S)` has `sum(w M M') / (S rms)` (0 where the rms is 0);
//! * `work = sum w (|P1| + |P2|)` has `sum w (sgn P1 P1' + sgn P2 P2')`, `net_work` has
//!   `sum w (P1' + P2')`, `angular_impulse = sum w M0` has `sum w M0'`;
//! * a peak `max_j |M_j|` has `sgn(M_j*) M'_j*` at the peak's sample `j*` (the first of equal
//!   maxima), `F_peak` has `(Fx Fx' + Fy Fy') / F` there: the derivative of the sample that
//!   is the peak, which is the peak's derivative while that sample stays the largest; where
//!   the peak moves to another sample it is a one-sided (generalized) derivative.
//!
//! `sgn 0 = 0`. Each design is reduced by one task, in time order, so the result does not
//! depend on the threads. Non-finite samples give non-finite gradients (the reductions flag
//! such designs with `nonfinite`), never an error.

use super::derivatives::params::{Param, MAX_DIRECTIONS};
use super::derivatives::{check_params, Job};
use super::inputs::Batch;
use super::inverse::Frame;
use super::parallel::{check_count, check_out, for_each_chunk_of};
use super::reduce::trapezoid_weights;
use crate::checks::check_times;
use crate::error::{Result, Stop};
use crate::lanes::dual::Dual;

/// The reductions of [`super::reduce::REDUCTIONS`] that have a gradient, in the order of
/// [`reduce_gradients_until`]'s outputs (`nonfinite`, a flag, has none).
pub const GRADIENT_REDUCTIONS: [&str; 8] = [
    "M1_peak", "M2_peak", "M1_rms", "M2_rms", "P1_peak", "P2_peak", "work", "net_work",
];

/// The reductions of the loads that have a gradient: all of
/// [`super::reduce::LOAD_REDUCTIONS`], in their order.
pub const LOAD_GRADIENT_REDUCTIONS: [&str; 5] =
    ["F_peak", "Mz_peak", "M0_peak", "M0_rms", "angular_impulse"];

/// Designs per parallel task.
const DESIGNS_PER_TASK: usize = 16;

/// Number of output buffers per parameter.
pub fn gradients_per_direction(with_loads: bool) -> usize {
    GRADIENT_REDUCTIONS.len()
        + if with_loads {
            LOAD_GRADIENT_REDUCTIONS.len()
        } else {
            0
        }
}

/// Writes the gradients of the reductions of every design (`n` values per buffer): buffer
/// `d * q + r` (q = [`gradients_per_direction`]) holds reduction `r` of
/// [`GRADIENT_REDUCTIONS`] (then with `with_loads` of [`LOAD_GRADIENT_REDUCTIONS`])
/// differentiated along `wrt[d]`, in the formulation `frame`. The parameters refused are
/// those of [`super::derivatives::inverse_derivatives`]. The times need two samples.
pub fn reduce_gradients_until(
    batch: &Batch<'_>,
    frame: Frame,
    wrt: &[Param],
    with_loads: bool,
    out: Vec<&mut [f64]>,
    stop: &Stop,
) -> Result<()> {
    batch.validate()?;
    check_times("t", batch.motion.t, 2)?;
    check_params(batch, wrt)?;
    let n = batch.motion.n;
    let per = gradients_per_direction(with_loads);
    check_count("gradient outputs", out.len(), per * wrt.len())?;
    for buf in &out {
        check_out("gradients", buf, n)?;
    }
    let weights = trapezoid_weights(batch.motion.t)?;
    // Joint states are read from the batch's own columns (shared by every design or not), so
    // nothing of the chunk's `n * T` size is held.
    let job = Job {
        batch,
        frame,
        with_loads,
        states: None,
        drives: None, // the batch has no drive trains (a sweep with drives refuses wrt)
        slots: &[],
    };
    for_each_chunk_of(DESIGNS_PER_TASK, out, 0, stop, |start, bufs| {
        for k in 0..bufs[0].len() {
            for (g, group) in wrt.chunks(MAX_DIRECTIONS).enumerate() {
                let first = g * MAX_DIRECTIONS * per;
                let bufs = &mut bufs[first..first + group.len() * per];
                let b = start + k;
                match group.len() {
                    1 => design::<1>(&job, &weights, group, b, k, bufs),
                    2 => design::<2>(&job, &weights, group, b, k, bufs),
                    3 | 4 => design::<4>(&job, &weights, group, b, k, bufs),
                    _ => design::<MAX_DIRECTIONS>(&job, &weights, group, b, k, bufs),
                }
            }
        }
    })?;
    Ok(())
}

/// `sgn x` with `sgn 0 = 0` (`f64::signum(0.0)` is 1) and NaN kept.
#[inline(always)]
fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0
    }
}

/// A running peak of `|x|` and the derivatives of `|x|` at its sample.
#[derive(Clone, Copy)]
struct Peak<const K: usize> {
    v: f64,
    d: [f64; K],
}

impl<const K: usize> Peak<K> {
    fn new() -> Self {
        Peak {
            v: 0.0,
            d: [0.0; K],
        }
    }

    /// A sample of magnitude `v` with derivatives `d`: kept if strictly larger (the first of
    /// equal maxima stays), or NaN (a NaN peak stays NaN, as the reduction's).
    #[inline(always)]
    fn push(&mut self, v: f64, d: [f64; K]) {
        if !self.v.is_nan() && (v.is_nan() || v > self.v) {
            self.v = v;
            self.d = d;
        }
    }

    /// `|x|` of a dual.
    #[inline(always)]
    fn push_abs(&mut self, x: &Dual<K>) {
        let s = sgn(x.v);
        self.push(x.v.abs(), x.d.map(|d| s * d));
    }
}

/// `acc += w * a * b'` along every direction.
#[inline(always)]
fn add_to<const K: usize>(acc: &mut [f64; K], w: f64, a: f64, b: &[f64; K]) {
    for (s, d) in acc.iter_mut().zip(b) {
        *s += w * a * d;
    }
}

/// The gradient of an rms from `sum w M^2` and `sum w M M'`.
fn rms_grad(sq: f64, cross: f64, span: f64) -> f64 {
    let rms = if span > 0.0 { (sq / span).sqrt() } else { 0.0 };
    if rms.is_nan() {
        return f64::NAN; // a non-finite series: its gradient too (as the peaks' and works')
    }
    if rms > 0.0 {
        cross / (span * rms)
    } else {
        0.0
    }
}

/// Design `b`'s gradients along `group` into `bufs[d * per + r][k]`.
#[allow(clippy::needless_range_loop)] // `d` addresses a direction of every accumulator
fn design<const K: usize>(
    job: &Job<'_, '_>,
    weights: &[f64],
    group: &[Param],
    b: usize,
    k: usize,
    bufs: &mut [&mut [f64]],
) {
    let t = job.batch.motion.t;
    let nt = t.len();
    let span = t[nt - 1] - t[0];
    let z = [0.0; K];
    // Peaks of M1 M2 P1 P2 F Mz M0; sums of w M^2 (M1 M2 M0) and the derivative sums of
    // w M1 M1', w M2 M2', work, net work, w M0 M0', w M0'.
    let mut peak = [Peak::<K>::new(); 7];
    let mut sq = [0.0; 3];
    let mut sum = [z; 6];
    for j in 0..nt {
        let w = weights[j];
        let v = job.sample::<K>(group, b, j, b * nt + j);
        let [m1, m2, fx, fy, mz, m0, _, _, d1, d2] = v;
        let (p1, p2) = (m1 * d1, m2 * (d2 - d1));
        peak[0].push_abs(&m1);
        peak[1].push_abs(&m2);
        peak[2].push_abs(&p1);
        peak[3].push_abs(&p2);
        sq[0] += w * m1.v * m1.v;
        sq[1] += w * m2.v * m2.v;
        add_to(&mut sum[0], w, m1.v, &m1.d);
        add_to(&mut sum[1], w, m2.v, &m2.d);
        add_to(&mut sum[2], w, sgn(p1.v), &p1.d);
        add_to(&mut sum[2], w, sgn(p2.v), &p2.d);
        add_to(&mut sum[3], w, 1.0, &p1.d);
        add_to(&mut sum[3], w, 1.0, &p2.d);
        if job.with_loads {
            let f = fx.v.hypot(fy.v);
            let mut df = z;
            if f > 0.0 {
                for d in 0..K {
                    df[d] = (fx.v * fx.d[d] + fy.v * fy.d[d]) / f;
                }
            } else if f.is_nan() {
                df = [f64::NAN; K];
            }
            peak[4].push(f, df);
            peak[5].push_abs(&mz);
            peak[6].push_abs(&m0);
            sq[2] += w * m0.v * m0.v;
            add_to(&mut sum[4], w, m0.v, &m0.d);
            add_to(&mut sum[5], w, 1.0, &m0.d);
        }
    }
    let per = bufs.len() / group.len();
    for d in 0..group.len() {
        let mut g = [
            peak[0].d[d],
            peak[1].d[d],
            rms_grad(sq[0], sum[0][d], span),
            rms_grad(sq[1], sum[1][d], span),
            peak[2].d[d],
            peak[3].d[d],
            sum[2][d],
            sum[3][d],
            peak[4].d[d],
            peak[5].d[d],
            peak[6].d[d],
            rms_grad(sq[2], sum[4][d], span),
            sum[5][d],
        ];
        // A NaN sample makes its peak NaN: its derivative too.
        for (gi, pk) in [(0, 0), (1, 1), (4, 2), (5, 3), (8, 4), (9, 5), (10, 6)] {
            if peak[pk].v.is_nan() {
                g[gi] = f64::NAN;
            }
        }
        for (r, v) in g.iter().take(per).enumerate() {
            bufs[d * per + r][k] = *v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::load_tests::reductions_with_loads;
    use crate::batch::reduce::{LOAD_REDUCTIONS, REDUCTIONS};
    use crate::batch::{ArmColumns, CycloidalColumns, MotionBatch, MotionColumns, PlatformColumns};
    use crate::error::NEVER;

    /// The 14 reductions of one design with `m2`, `omega`, `A1` given.
    fn reductions(v: [f64; 3], t: &[f64], frame: Frame) -> Vec<f64> {
        let (red, lo) = reductions_with_loads(&batch_of(&v, t), frame);
        red.iter().chain(lo.iter()).map(|x| x[0]).collect()
    }

    fn batch_of<'a>(v: &'a [f64; 3], t: &'a [f64]) -> Batch<'a> {
        Batch {
            arm: ArmColumns::homogeneous(&[1.0], &[0.8], &[1.2], std::slice::from_ref(&v[0])),
            platform: PlatformColumns {
                omega_dot: &[0.3],
                inertia: Some(&[4.0]),
                ..PlatformColumns::uniform(std::slice::from_ref(&v[1]), &[0.7], &[0.5], &[-3.0])
            },
            motion: MotionBatch {
                n: 1,
                motion: MotionColumns::Cycloidal(CycloidalColumns {
                    a1: std::slice::from_ref(&v[2]),
                    a2: &[-1.7],
                    omega0: &[2.5],
                    phi10: None,
                    phi20: None,
                }),
                t,
            },
        }
    }

    /// Every gradient against a central difference of the reductions themselves (the Python
    /// suite checks Richardson-extrapolated differences to 1e-7 on every platform kind).
    #[test]
    fn gradients_match_central_differences_of_the_reductions() {
        let t: Vec<f64> = (0..61).map(|j| 0.041 * j as f64).collect();
        let v = [0.9, 1.1, 0.8];
        let wrt = [Param::M2, Param::Omega, Param::A1];
        for frame in [Frame::Inertial, Frame::Platform] {
            let batch = batch_of(&v, &t);
            let per = gradients_per_direction(true);
            let mut g = vec![vec![0.0; 1]; per * wrt.len()];
            reduce_gradients_until(
                &batch,
                frame,
                &wrt,
                true,
                g.iter_mut().map(|b| &mut b[..]).collect(),
                &NEVER,
            )
            .unwrap();
            let names: Vec<&str> = GRADIENT_REDUCTIONS
                .iter()
                .chain(LOAD_GRADIENT_REDUCTIONS.iter())
                .copied()
                .collect();
            for (d, p) in wrt.iter().enumerate() {
                let h = 1e-6;
                let at = |s: f64| {
                    let mut x = v;
                    x[d] += s * h;
                    reductions(x, &t, frame)
                };
                let (up, down) = (at(1.0), at(-1.0));
                for (r, name) in names.iter().enumerate() {
                    let i = REDUCTIONS
                        .iter()
                        .chain(LOAD_REDUCTIONS.iter())
                        .position(|n| n == name)
                        .unwrap();
                    let fd = (up[i] - down[i]) / (2.0 * h);
                    let exact = g[d * per + r][0];
                    assert!(
                        (fd - exact).abs() <= 1e-5 * exact.abs().max(1.0),
                        "{} {name} {frame:?}: {fd} vs {exact}",
                        p.name()
                    );
                }
            }
        }
    }
}
