//! Sweep reductions: per-design summaries of the torques, computed while the torques are
//! produced, so a sweep over millions of designs never holds their time series.
//!
//! With `P1 = M1 phi1'` and `P2 = M2 (phi2' - phi1')` the motors' powers and integrals by the
//! trapezoidal rule over `t`, each design gets:
//! `M1_peak, M2_peak = max |M|`, `M1_rms, M2_rms = sqrt(int M^2 dt / (t_last - t_0))`,
//! `P1_peak, P2_peak = max |P|`, `work = int (|P1| + |P2|) dt`, `net_work = int (P1 + P2) dt`,
//! and `nonfinite`: 1 when any torque or power sample of the design is not finite, else 0.
//! A peak over samples of which one is NaN is NaN (never the maximum of the others).
//! With the loads on the platform (docs/theory.md §12; [`reduce_inverse_with_loads`]) also
//! `F_peak = max |F|` (the force at O), `Mz_peak = max |Mz|`, `M0_peak = max |M0|`,
//! `M0_rms` and `angular_impulse = int M0 dt`, the angular momentum the platform's drive (a
//! station's wheels) must supply over the motion; non-finite loads show in their peaks (NaN or
//! infinite) and set `nonfinite` too.
//! The integrals are sums `sum_j w_j f_j` with the trapezoid weights of `t`. Each design is
//! reduced by one task, in a fixed order (lane-wise over its times, then across the lanes), so
//! the result does not depend on how the designs are spread over threads.

use crate::algorithm::loads::Loads;
use crate::batch::inputs::Batch;
use crate::batch::inverse::{Design, Frame};
use crate::batch::linear::Linear;
use crate::batch::motion::shared::SharedMotion;
use crate::batch::motion::source::{with_variant, DesignWork, StateSource};
use crate::batch::parallel::for_each_chunk_of;
use crate::checks::check_times;
use crate::error::{try_vec, Error, Result, Stop, NEVER};
use crate::lanes::real::{Lanes, Real};
use crate::lanes::simd;
use crate::lanes::W;

/// Names of the reductions, in the order of [`reduce_inverse`]'s outputs.
pub const REDUCTIONS: [&str; 9] = [
    "M1_peak",
    "M2_peak",
    "M1_rms",
    "M2_rms",
    "P1_peak",
    "P2_peak",
    "work",
    "net_work",
    "nonfinite",
];

/// Names of the reductions of the loads, in the order of [`reduce_inverse_with_loads`]'s
/// `loads` outputs.
pub const LOAD_REDUCTIONS: [&str; 5] =
    ["F_peak", "Mz_peak", "M0_peak", "M0_rms", "angular_impulse"];

/// Index of `nonfinite` in [`REDUCTIONS`].
const NONFINITE: usize = 8;

/// Designs per parallel task.
const DESIGNS_PER_TASK: usize = 16;

/// Trapezoid weights of the times: `int f dt = sum w_j f_j` with `w_j = (t_j+1 - t_j-1)/2`
/// (half intervals at the ends), padded with zeros to whole lane blocks so the tail lanes
/// (which repeat the last sample) weigh nothing.
pub(crate) fn trapezoid_weights(t: &[f64]) -> Result<Vec<f64>> {
    let nt = t.len();
    let len = nt.div_ceil(W) * W;
    let mut w = try_vec(len, "the trapezoid weights")?;
    w.resize(len, 0.0);
    for j in 1..nt {
        let h = 0.5 * (t[j] - t[j - 1]);
        w[j - 1] += h;
        w[j] += h;
    }
    Ok(w)
}

/// Lane-wise running maxima of |M1|, |M2|, |P1|, |P2| and weighted sums of M1^2, M2^2,
/// |P1| + |P2| and P1 + P2, reduced across lanes in a fixed order at the end; `bad` turns NaN
/// once any of the four is not finite.
struct Acc {
    peak: [Lanes<W>; 4],
    sum: [Lanes<W>; 4],
    bad: Lanes<W>,
}

#[inline(always)]
fn abs(x: Lanes<W>) -> Lanes<W> {
    x.max(-x)
}

/// The larger of `a` and `b`, NaN when either is NaN (`f64::max` drops a NaN).
#[inline(always)]
fn max_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || a > b {
        a
    } else {
        b
    }
}

impl Acc {
    #[inline(always)]
    fn new() -> Self {
        let z = Lanes::splat(0.0);
        Acc {
            peak: [z; 4],
            sum: [z; 4],
            bad: z,
        }
    }

    #[inline(always)]
    fn push(&mut self, w: Lanes<W>, m1: Lanes<W>, m2: Lanes<W>, d1: Lanes<W>, d2: Lanes<W>) {
        let (p1, p2) = (m1 * d1, m2 * (d2 - d1));
        let v = [abs(m1), abs(m2), abs(p1), abs(p2)];
        for (pk, x) in self.peak.iter_mut().zip(v) {
            for (a, b) in pk.0.iter_mut().zip(x.0) {
                *a = max_nan(*a, b);
            }
        }
        // x * 0 is 0 for a finite x, NaN for an infinite or NaN one.
        self.bad = self.bad + (v[0] + v[1] + v[2] + v[3]) * Lanes::splat(0.0);
        self.sum[0] = self.sum[0] + w * m1 * m1;
        self.sum[1] = self.sum[1] + w * m2 * m2;
        self.sum[2] = self.sum[2] + w * (v[2] + v[3]);
        self.sum[3] = self.sum[3] + w * (p1 + p2);
    }

    fn finish(&self, span: f64) -> [f64; 9] {
        let max = |x: &Lanes<W>| x.0.iter().fold(0.0f64, |a, &v| max_nan(a, v));
        let bad = self.bad.0.iter().any(|v| *v != 0.0);
        let sum = |x: &Lanes<W>| x.0.iter().sum::<f64>();
        let rms = |s: f64| if span > 0.0 { (s / span).sqrt() } else { 0.0 };
        [
            max(&self.peak[0]),
            max(&self.peak[1]),
            rms(sum(&self.sum[0])),
            rms(sum(&self.sum[1])),
            max(&self.peak[2]),
            max(&self.peak[3]),
            sum(&self.sum[2]),
            sum(&self.sum[3]),
            if bad { 1.0 } else { 0.0 },
        ]
    }
}

/// Lane-wise running maxima of |F|, |Mz|, |M0| and weighted sums of M0^2 and M0.
struct LoadAcc {
    peak: [Lanes<W>; 3],
    sum: [Lanes<W>; 2],
}

impl LoadAcc {
    #[inline(always)]
    fn new() -> Self {
        let z = Lanes::splat(0.0);
        LoadAcc {
            peak: [z; 3],
            sum: [z; 2],
        }
    }

    #[inline(always)]
    fn push(&mut self, w: Lanes<W>, l: &Loads<Lanes<W>>) {
        let f = Lanes::from_fn(|i| l.fx.0[i].hypot(l.fy.0[i]));
        let v = [f, abs(l.mz), abs(l.m0)];
        for (pk, x) in self.peak.iter_mut().zip(v) {
            for (a, b) in pk.0.iter_mut().zip(x.0) {
                *a = max_nan(*a, b);
            }
        }
        self.sum[0] = self.sum[0] + w * l.m0 * l.m0;
        self.sum[1] = self.sum[1] + w * l.m0;
    }

    fn finish(&self, span: f64) -> [f64; 5] {
        let max = |x: &Lanes<W>| x.0.iter().fold(0.0f64, |a, &v| max_nan(a, v));
        let sum = |x: &Lanes<W>| x.0.iter().sum::<f64>();
        let rms = if span > 0.0 {
            (sum(&self.sum[0]) / span).sqrt()
        } else {
            0.0
        };
        [
            max(&self.peak[0]),
            max(&self.peak[1]),
            max(&self.peak[2]),
            rms,
            sum(&self.sum[1]),
        ]
    }
}

struct ReduceChunk<'a, 'b, 'c> {
    batch: &'a Batch<'a>,
    frame: Frame,
    loads: bool,
    /// The shared regressor, when the designs differ only in inertial parameters.
    linear: Option<&'a Linear>,
    shared: Option<&'a SharedMotion>,
    weights: &'a [f64],
    start: usize,
    out: &'b mut [&'c mut [f64]],
}

impl ReduceChunk<'_, '_, '_> {
    fn run(self) {
        let t = self.batch.motion.t;
        let span = t[t.len() - 1] - t[0];
        let fast = self.linear.map(|lin| {
            simd::dispatch(LinearChunk {
                lin,
                batch: self.batch,
                weights: self.weights,
                span,
                start: self.start,
                count: self.out[0].len(),
            })
        });
        for k in 0..self.out[0].len() {
            if let Some(Some(values)) = fast.as_ref().map(|f| f[k]) {
                for (buf, v) in self.out.iter_mut().zip(values) {
                    buf[k] = v;
                }
                continue;
            }
            let design = self.batch.design(self.start + k);
            let work = ReduceDesign {
                batch: self.batch,
                frame: self.frame,
                loads: self.loads,
                weights: self.weights,
                design: &design,
            };
            let (acc, loads) = with_variant(self.shared, design.spins(), work);
            let loads = loads.map(|l| l.finish(span));
            let mut torques = acc.finish(span);
            // A design whose loads overflow (a huge platform inertia times its acceleration,
            // say) while its torques are finite is flagged too: `nonfinite` covers every
            // reduction the sweep returns, never an infinite peak passed as a number.
            if loads.iter().flatten().any(|v| !v.is_finite()) {
                torques[NONFINITE] = 1.0;
            }
            let values = torques.into_iter().chain(loads.into_iter().flatten());
            for (buf, v) in self.out.iter_mut().zip(values) {
                buf[k] = v;
            }
        }
    }
}

/// The fast path's reductions of `count` designs from `start` (None for a design whose
/// reductions are not all finite: the direct path redoes it), compiled for the best
/// instruction set.
struct LinearChunk<'a> {
    lin: &'a Linear,
    batch: &'a Batch<'a>,
    weights: &'a [f64],
    span: f64,
    start: usize,
    count: usize,
}

impl simd::Kernel for LinearChunk<'_> {
    type Output = Vec<Option<[f64; 9]>>;
    #[inline(always)]
    fn run(self) -> Self::Output {
        let mut out = Vec::with_capacity(self.count);
        let mut k = 0;
        while k < self.count {
            let m = W.min(self.count - k);
            let group = self
                .lin
                .reduce(self.batch, self.start + k, m, self.weights, self.span);
            out.extend_from_slice(&group[..m]);
            k += m;
        }
        out
    }
}

/// One design's reductions over all its times.
struct ReduceDesign<'a> {
    batch: &'a Batch<'a>,
    frame: Frame,
    loads: bool,
    weights: &'a [f64],
    design: &'a Design,
}

impl DesignWork for ReduceDesign<'_> {
    type Output = (Acc, Option<LoadAcc>);
    #[inline(always)]
    fn run<S: StateSource, const SPIN: bool>(self, src: S) -> Self::Output {
        if self.loads {
            self.run_with::<S, SPIN, true>(src)
        } else {
            self.run_with::<S, SPIN, false>(src)
        }
    }
}

impl ReduceDesign<'_> {
    #[inline(always)]
    fn run_with<S: StateSource, const SPIN: bool, const LOADS: bool>(
        self,
        src: S,
    ) -> (Acc, Option<LoadAcc>) {
        let nt = self.batch.motion.t.len();
        let mut acc = Acc::new();
        let mut loads = LOADS.then(LoadAcc::new);
        for jb in (0..nt).step_by(W) {
            let blk = self
                .design
                .block_with::<S, SPIN, LOADS>(self.batch, self.frame, src, jb, nt);
            let mut w = [0.0; W];
            w.copy_from_slice(&self.weights[jb..jb + W]);
            let (m, x) = (&blk.total, &blk.x);
            acc.push(Lanes(w), m.m1, m.m2, x.dphi1, x.dphi2);
            if let (Some(la), Some(l)) = (loads.as_mut(), blk.loads.as_ref()) {
                la.push(Lanes(w), l);
            }
        }
        (acc, loads)
    }
}

/// The reductions of [`REDUCTIONS`] of given series (each `n * T` values, design-major, over
/// the times `t`): `m1`, `m2` the torques, `dphi1`, `dphi2` the rates. The same arithmetic as
/// [`reduce_inverse`] (one design per task, lanes over its times), for torques computed by
/// another pass (the drive trains' rotors added to the arm's, docs/theory.md §15).
pub fn reduce_series(
    t: &[f64],
    series: [&[f64]; 4],
    out: [&mut [f64]; 9],
    stop: &Stop,
) -> Result<()> {
    check_times("t", t, 2)?;
    let nt = t.len();
    let n = series[0].len() / nt;
    for (name, s) in ["M1", "M2", "dphi1", "dphi2"].iter().zip(series) {
        crate::batch::parallel::check_out(name, s, n * nt)?;
    }
    for (name, o) in REDUCTIONS.iter().zip(&out) {
        crate::batch::parallel::check_out(name, o, n)?;
    }
    let w = trapezoid_weights(t)?;
    let span = t[nt - 1] - t[0];
    let bufs: Vec<&mut [f64]> = out.into_iter().collect();
    for_each_chunk_of(1, bufs, 0, stop, |b, c| {
        let mut acc = Acc::new();
        for jb in (0..nt).step_by(W) {
            // Tail lanes repeat the last sample; their weight is zero.
            let lane = |x: &[f64]| Lanes::<W>::from_fn(|l| x[b * nt + (jb + l).min(nt - 1)]);
            let wl = Lanes::<W>::from_fn(|l| w[jb + l]);
            let [m1, m2, d1, d2] = series;
            acc.push(wl, lane(m1), lane(m2), lane(d1), lane(d2));
        }
        for (o, v) in c.iter_mut().zip(acc.finish(span)) {
            o[0] = v;
        }
    })?;
    Ok(())
}

/// Reduces the torques of every design of the batch over its times into nine buffers of `n`
/// values (see [`REDUCTIONS`] and the module docs). The times need at least two samples.
pub fn reduce_inverse(batch: &Batch<'_>, frame: Frame, out: [&mut [f64]; 9]) -> Result<()> {
    reduce_inverse_until(batch, frame, out, &NEVER)
}

/// [`reduce_inverse`], stopping early with [`Error::Cancelled`] once `stop` is raised.
pub fn reduce_inverse_until(
    batch: &Batch<'_>,
    frame: Frame,
    out: [&mut [f64]; 9],
    stop: &Stop,
) -> Result<()> {
    reduce_inverse_with_loads_until(batch, frame, out, None, stop)
}

/// [`reduce_inverse`] and the reductions of the loads ([`LOAD_REDUCTIONS`]) into five more
/// buffers of `n` values, in one pass.
pub fn reduce_inverse_with_loads(
    batch: &Batch<'_>,
    frame: Frame,
    out: [&mut [f64]; 9],
    loads: [&mut [f64]; 5],
) -> Result<()> {
    reduce_inverse_with_loads_until(batch, frame, out, Some(loads), &NEVER)
}

/// [`reduce_inverse_with_loads`] (loads optional), stopping early with [`Error::Cancelled`]
/// once `stop` is raised.
pub fn reduce_inverse_with_loads_until(
    batch: &Batch<'_>,
    frame: Frame,
    out: [&mut [f64]; 9],
    loads: Option<[&mut [f64]; 5]>,
    stop: &Stop,
) -> Result<()> {
    reduce_inverse_paths_until(batch, frame, out, loads, true, stop)
}

/// [`reduce_inverse_with_loads_until`] with the choice of path: `linear` lets a batch whose
/// designs share their kinematics and differ only in inertial parameters take the regressor's
/// fast path ([`crate::batch::linear`]; equal to the direct path up to rounding); `false`
/// always takes the direct path.
pub fn reduce_inverse_paths_until(
    batch: &Batch<'_>,
    frame: Frame,
    out: [&mut [f64]; 9],
    loads: Option<[&mut [f64]; 5]>,
    linear: bool,
    stop: &Stop,
) -> Result<()> {
    batch.validate()?;
    check_times("t", batch.motion.t, 2)?;
    let n = batch.motion.n;
    let with_loads = loads.is_some();
    let mut out: Vec<&mut [f64]> = out.into();
    out.extend(loads.into_iter().flatten());
    if let Some(buf) = out.iter().find(|b| b.len() != n) {
        return Err(Error::Shape {
            name: "reductions".into(),
            got: buf.len(),
            expected: n.to_string(),
        });
    }
    let shared = batch.motion.shared();
    let weights = trapezoid_weights(batch.motion.t)?;
    // The torques are the same in both frames; the loads have no regressor here.
    let linear = match (frame, with_loads, linear) {
        (Frame::Inertial, false, true) => Linear::new(batch, stop)?,
        _ => None,
    };
    // Non-finite reductions are reported per design (`nonfinite`), not as an error.
    for_each_chunk_of(DESIGNS_PER_TASK, out, 0, stop, |start, out| {
        ReduceChunk {
            batch,
            frame,
            loads: with_loads,
            linear: linear.as_ref(),
            shared: shared.as_ref(),
            weights: &weights,
            start,
            out,
        }
        .run()
    })?;
    Ok(())
}

#[cfg(test)]
#[path = "reduce_tests.rs"]
mod tests;
