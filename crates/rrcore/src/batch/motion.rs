//! The designs' motion over the shared times: a law per design or explicit states
//! ([`MotionBatch`]), the part every design shares computed once ([`SharedMotion`]), where a
//! kernel's block of states comes from ([`StateSource`]), and the joint states as output.

use super::inverse::check_out;
use super::parallel::{extreme_hint, for_each_chunk};
use crate::algorithm::inverse::Trig;
use crate::columns::{check_times, MotionColumns};
use crate::error::{checked_len, Error, Result, Stop, NEVER};
use crate::lanes::io::load_lanes;
use crate::lanes::real::{Lanes, Real};
use crate::lanes::{simd, W};
use crate::model::{Law, PointToPoint, State};

/// How `n` designs move at the shared times `t`.
#[derive(Debug, Clone, Copy)]
pub struct MotionBatch<'a> {
    /// Number of designs.
    pub n: usize,
    /// The joints' motion.
    pub motion: MotionColumns<'a>,
    /// Time samples shared by all designs (s).
    pub t: &'a [f64],
}

impl MotionBatch<'_> {
    /// Checks the design count, the times and the motion.
    pub fn validate(&self) -> Result<()> {
        if self.n == 0 {
            return Err(Error::Shape {
                name: "batch".into(),
                got: 0,
                expected: "at least one design".into(),
            });
        }
        check_times("t", self.t, 1)?;
        checked_len(self.n, self.t.len(), "the designs' time series")?;
        match &self.motion {
            MotionColumns::Cycloidal(law) => law.validate(self.n),
            MotionColumns::PointToPoint(law) => law.validate(self.n),
            MotionColumns::States(states) => states.validate(self.n, self.t.len()),
        }
    }

    /// Number of samples, `n * T` (saturating; [`MotionBatch::validate`] refuses a batch
    /// whose count overflows).
    pub fn samples(&self) -> usize {
        self.n.saturating_mul(self.t.len())
    }

    /// The design's motion parameters (the law's; explicit states have none per design).
    pub(crate) fn params(&self, b: usize) -> Vec<(&'static str, f64)> {
        match &self.motion {
            MotionColumns::Cycloidal(law) => Law::Cycloidal(law.get(b)).params(),
            MotionColumns::PointToPoint(law) => Law::PointToPoint(law.get(b)).params(),
            MotionColumns::States(_) => Vec::new(),
        }
    }

    /// The explicit states of design `b` at sample `j` (none for a law).
    pub(crate) fn state_params(&self, b: usize, j: usize) -> Vec<(&'static str, f64)> {
        let nt = self.t.len();
        match &self.motion {
            MotionColumns::Cycloidal(_) | MotionColumns::PointToPoint(_) => Vec::new(),
            MotionColumns::States(s) => s
                .columns()
                .iter()
                .map(|(k, c)| (*k, if c.len() == nt { c[j] } else { c[b * nt + j] }))
                .collect(),
        }
    }

    /// Splits the flat samples `start .. start + len` by design: yields `(b, j0, j1, k0)` for
    /// design `b`'s times `j0..j1`, whose outputs start at `k0` within the range. (An iterator,
    /// not a callback: the loop body must stay inside the dispatched kernel, see `simd`.)
    #[inline(always)]
    pub(crate) fn segments(
        &self,
        start: usize,
        len: usize,
    ) -> impl Iterator<Item = (usize, usize, usize, usize)> {
        let nt = self.t.len();
        let end = start + len;
        let mut idx = start;
        std::iter::from_fn(move || {
            if idx >= end {
                return None;
            }
            let b = idx / nt;
            let seg_end = end.min((b + 1) * nt);
            let seg = (b, idx - b * nt, seg_end - b * nt, idx - start);
            idx = seg_end;
            Some(seg)
        })
    }

    /// The states of design `b` at `W` times `t[j0 + l]` (lanes past `j1` repeat the last
    /// time, so every sample is computed by the same code wherever it falls).
    #[inline(always)]
    pub(crate) fn lanes<const W: usize>(
        &self,
        b: usize,
        j0: usize,
        j1: usize,
        pre: Pre<W>,
    ) -> (Lanes<W>, State<Lanes<W>>) {
        let nt = self.t.len();
        let t = load_lanes(self.t, 0, j0, j1);
        let x = match &self.motion {
            MotionColumns::Cycloidal(law) => match pre {
                Pre::Clock(sc) => law.get(b).state_from(t, sc),
                _ => law.get(b).state(t),
            },
            MotionColumns::PointToPoint(law) => match pre {
                Pre::Profile(p) => law.get(b).state_from(p),
                _ => law.get(b).state(t),
            },
            MotionColumns::States(s) => {
                let base = |c: &[f64]| if c.len() == nt { 0 } else { b * nt };
                let pick = |c: &[f64]| load_lanes(c, base(c), j0, j1);
                State {
                    phi1: pick(s.phi1),
                    phi2: pick(s.phi2),
                    dphi1: pick(s.dphi1),
                    dphi2: pick(s.dphi2),
                    ddphi1: pick(s.ddphi1),
                    ddphi2: pick(s.ddphi2),
                }
            }
        };
        (t, x)
    }
}

/// What a block's law may take from the cache instead of computing it.
#[derive(Clone, Copy)]
pub(crate) enum Pre<const W: usize> {
    /// Nothing: the law computes its state.
    None,
    /// The cycloidal law's clock `(sin omega0 t, cos omega0 t)`.
    Clock((Lanes<W>, Lanes<W>)),
    /// The point-to-point profile in time, `[s, ds/dt, d2s/dt2]`.
    Profile([Lanes<W>; 3]),
}

/// What every design of a batch shares of its motion, computed once per call: a sweep over
/// arms and platforms then pays only the dynamics' arithmetic per design, and a sweep over
/// amplitudes skips the law's own `sin_cos`. Computed by the same lane code as the per-design
/// path, so the results are the same bits either way. Each column is padded to whole lane
/// blocks plus one by repeating the last time.
pub(crate) enum SharedMotion {
    /// Every design moves the same way (one law, or explicit states shared by all).
    Full(Box<FullMotion>),
    /// One `omega0` with amplitudes per design: the law's clock only.
    Clock(Clock),
    /// One duration, profile and accelerating fraction with amplitudes or start angles per
    /// design: the profile in time only.
    Profile(ProfileColumns),
}

/// The point-to-point profile `s, ds/dt, d2s/dt2` at the shared times.
pub(crate) struct ProfileColumns {
    cols: [Vec<f64>; 3],
}

/// The whole shared motion: times, joint states and their trigonometry.
pub(crate) struct FullMotion {
    t: Vec<f64>,
    phi: [Vec<f64>; 2],
    dphi: [Vec<f64>; 2],
    ddphi: [Vec<f64>; 2],
    /// `sin phi1, cos phi1, sin phi2, cos phi2, sin(phi2 - phi1), cos(phi2 - phi1)`.
    trig: [Vec<f64>; 6],
}

impl FullMotion {
    /// Every column, in the order [`FullKernel`] fills them.
    fn columns_mut(&mut self) -> [&mut Vec<f64>; 13] {
        let FullMotion {
            t,
            phi: [p1, p2],
            dphi: [d1, d2],
            ddphi: [a1, a2],
            trig: [s1, c1, s2, c2, s, c],
        } = self;
        [t, p1, p2, d1, d2, a1, a2, s1, c1, s2, c2, s, c]
    }
}

/// The law's clock `sin(omega0 t)`, `cos(omega0 t)` at the shared times.
pub(crate) struct Clock {
    sin: Vec<f64>,
    cos: Vec<f64>,
}

/// Largest time count for which [`SharedMotion`] is built (its columns must stay small).
const SHARED_MAX_TIMES: usize = 1 << 16;

/// Fills the columns of the full shared motion, [`W`] times at a time.
struct FullKernel<'a> {
    motion: &'a MotionBatch<'a>,
    out: &'a mut FullMotion,
}

impl simd::Kernel for FullKernel<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let nt = self.motion.t.len();
        let o = self.out;
        for jb in (0..nt).step_by(W) {
            let (t, x) = self.motion.lanes::<W>(0, jb, nt, Pre::None);
            let tr = Trig::new(x.phi1, x.phi2);
            let vals = [
                t, x.phi1, x.phi2, x.dphi1, x.dphi2, x.ddphi1, x.ddphi2, tr.s1, tr.c1, tr.s2,
                tr.c2, tr.s, tr.c,
            ];
            for (col, v) in o.columns_mut().into_iter().zip(vals) {
                col[jb..jb + W].copy_from_slice(&v.0);
            }
        }
        pad(nt, o.columns_mut());
    }
}

/// Fills the law's clock, [`W`] times at a time (`omega0` is shared: a one-value column).
struct ClockKernel<'a> {
    t: &'a [f64],
    omega0: f64,
    out: &'a mut Clock,
}

impl simd::Kernel for ClockKernel<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let nt = self.t.len();
        let o = self.out;
        for jb in (0..nt).step_by(W) {
            let t = load_lanes::<W>(self.t, 0, jb, nt);
            let (s, c) = (Lanes::splat(self.omega0) * t).sin_cos();
            o.sin[jb..jb + W].copy_from_slice(&s.0);
            o.cos[jb..jb + W].copy_from_slice(&c.0);
        }
        pad(nt, [&mut o.sin, &mut o.cos]);
    }
}

/// Fills the profile in time of a law shared by every design's timing, [`W`] times at a time.
struct ProfileKernel<'a> {
    t: &'a [f64],
    law: PointToPoint,
    out: &'a mut ProfileColumns,
}

impl simd::Kernel for ProfileKernel<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let nt = self.t.len();
        let o = self.out;
        for jb in (0..nt).step_by(W) {
            let t = load_lanes::<W>(self.t, 0, jb, nt);
            for (col, v) in o.cols.iter_mut().zip(self.law.profile_at(t)) {
                col[jb..jb + W].copy_from_slice(&v.0);
            }
        }
        pad(nt, o.cols.iter_mut());
    }
}

/// The extra block repeats the last sample (its lanes are never stored).
fn pad<'c>(nt: usize, cols: impl IntoIterator<Item = &'c mut Vec<f64>>) {
    let end = nt.div_ceil(W) * W;
    for col in cols {
        let last = col[nt - 1];
        col[end..].fill(last);
    }
}

impl MotionBatch<'_> {
    /// The shared part of the motion, when there is one worth caching.
    pub(crate) fn shared(&self) -> Option<SharedMotion> {
        let nt = self.t.len();
        if self.n < 2 || nt > SHARED_MAX_TIMES {
            return None;
        }
        // One extra block, so a block starting at any time (segments start anywhere) fits.
        let padded = nt.div_ceil(W) * W + W;
        let col = || vec![0.0; padded];
        let full = || {
            let mut out = FullMotion {
                t: col(),
                phi: [col(), col()],
                dphi: [col(), col()],
                ddphi: [col(), col()],
                trig: std::array::from_fn(|_| col()),
            };
            simd::dispatch(FullKernel {
                motion: self,
                out: &mut out,
            });
            SharedMotion::Full(Box::new(out))
        };
        match &self.motion {
            MotionColumns::PointToPoint(l) if l.all_shared() => Some(full()),
            MotionColumns::PointToPoint(l) if l.timing_shared() => {
                let mut out = ProfileColumns {
                    cols: [col(), col(), col()],
                };
                simd::dispatch(ProfileKernel {
                    t: self.t,
                    law: l.get(0),
                    out: &mut out,
                });
                Some(SharedMotion::Profile(out))
            }
            MotionColumns::Cycloidal(l) if l.omega0.len() == 1 => {
                if l.pose_shared() {
                    Some(full())
                } else {
                    let mut out = Clock {
                        sin: col(),
                        cos: col(),
                    };
                    simd::dispatch(ClockKernel {
                        t: self.t,
                        omega0: l.omega0[0],
                        out: &mut out,
                    });
                    Some(SharedMotion::Clock(out))
                }
            }
            MotionColumns::States(s) if s.columns().iter().all(|(_, c)| c.len() == nt) => {
                Some(full())
            }
            _ => None,
        }
    }
}

/// Lanes `col[jb .. jb + W]` of a padded shared column.
#[inline(always)]
fn block(col: &[f64], jb: usize) -> Lanes<W> {
    let mut a = [0.0; W];
    a.copy_from_slice(&col[jb..jb + W]);
    Lanes(a)
}

/// Where a block's times, joint states and their trigonometry come from. Chosen once per
/// design segment, so that each dispatched kernel has a single source: a kernel holding all
/// three (a branch per block) ran the common case 30% slower.
pub(crate) trait StateSource: Copy {
    /// The block of design `b` starting at time `jb` (lanes past `j1` repeat a sample).
    fn states(
        &self,
        motion: &MotionBatch<'_>,
        b: usize,
        jb: usize,
        j1: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>);
}

/// The law (or explicit states) evaluated per design.
#[derive(Clone, Copy)]
pub(crate) struct Computed;

/// The whole motion from the cache (every design moves the same way).
#[derive(Clone, Copy)]
pub(crate) struct FullCache<'a>(&'a FullMotion);

/// The law's clock `sin, cos (omega0 t)` from the cache, the rest per design.
#[derive(Clone, Copy)]
pub(crate) struct ClockCache<'a>(&'a Clock);

/// The point-to-point profile in time from the cache, the rest per design.
#[derive(Clone, Copy)]
pub(crate) struct ProfileCache<'a>(&'a ProfileColumns);

impl StateSource for Computed {
    #[inline(always)]
    fn states(
        &self,
        m: &MotionBatch<'_>,
        b: usize,
        jb: usize,
        j1: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>) {
        let (t, x) = m.lanes::<W>(b, jb, j1, Pre::None);
        (t, x, Trig::new(x.phi1, x.phi2))
    }
}

impl StateSource for FullCache<'_> {
    #[inline(always)]
    fn states(
        &self,
        _: &MotionBatch<'_>,
        _: usize,
        jb: usize,
        _: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>) {
        let m = self.0;
        let x = State {
            phi1: block(&m.phi[0], jb),
            phi2: block(&m.phi[1], jb),
            dphi1: block(&m.dphi[0], jb),
            dphi2: block(&m.dphi[1], jb),
            ddphi1: block(&m.ddphi[0], jb),
            ddphi2: block(&m.ddphi[1], jb),
        };
        let tr = Trig {
            s1: block(&m.trig[0], jb),
            c1: block(&m.trig[1], jb),
            s2: block(&m.trig[2], jb),
            c2: block(&m.trig[3], jb),
            s: block(&m.trig[4], jb),
            c: block(&m.trig[5], jb),
        };
        (block(&m.t, jb), x, tr)
    }
}

impl StateSource for ClockCache<'_> {
    #[inline(always)]
    fn states(
        &self,
        m: &MotionBatch<'_>,
        b: usize,
        jb: usize,
        j1: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>) {
        let clock = (block(&self.0.sin, jb), block(&self.0.cos, jb));
        let (t, x) = m.lanes::<W>(b, jb, j1, Pre::Clock(clock));
        (t, x, Trig::new(x.phi1, x.phi2))
    }
}

impl StateSource for ProfileCache<'_> {
    #[inline(always)]
    fn states(
        &self,
        m: &MotionBatch<'_>,
        b: usize,
        jb: usize,
        j1: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>) {
        let p = self.0.cols.each_ref().map(|c| block(c, jb));
        let (t, x) = m.lanes::<W>(b, jb, j1, Pre::Profile(p));
        (t, x, Trig::new(x.phi1, x.phi2))
    }
}

/// Work to run on one design with a state source and a spin-up flag fixed at compile time.
pub(crate) trait DesignWork {
    /// What it returns.
    type Output;
    /// Does it.
    fn run<S: StateSource, const SPIN: bool>(self, src: S) -> Self::Output;
}

/// Runs `work` dispatched (see `simd`) with the source and spin-up variant of `design`.
#[inline(always)]
pub(crate) fn with_variant<K: DesignWork>(
    shared: Option<&SharedMotion>,
    spins: bool,
    work: K,
) -> K::Output {
    struct Run<K, S, const SPIN: bool>(K, S);
    impl<K: DesignWork, S: StateSource, const SPIN: bool> simd::Kernel for Run<K, S, SPIN> {
        type Output = K::Output;
        #[inline(always)]
        fn run(self) -> K::Output {
            self.0.run::<S, SPIN>(self.1)
        }
    }
    match (shared, spins) {
        (None, false) => simd::dispatch(Run::<K, Computed, false>(work, Computed)),
        (None, true) => simd::dispatch(Run::<K, Computed, true>(work, Computed)),
        (Some(SharedMotion::Full(m)), false) => {
            simd::dispatch(Run::<K, FullCache, false>(work, FullCache(m.as_ref())))
        }
        (Some(SharedMotion::Full(m)), true) => {
            simd::dispatch(Run::<K, FullCache, true>(work, FullCache(m.as_ref())))
        }
        (Some(SharedMotion::Clock(c)), false) => {
            simd::dispatch(Run::<K, ClockCache, false>(work, ClockCache(c)))
        }
        (Some(SharedMotion::Clock(c)), true) => {
            simd::dispatch(Run::<K, ClockCache, true>(work, ClockCache(c)))
        }
        (Some(SharedMotion::Profile(p)), false) => {
            simd::dispatch(Run::<K, ProfileCache, false>(work, ProfileCache(p)))
        }
        (Some(SharedMotion::Profile(p)), true) => {
            simd::dispatch(Run::<K, ProfileCache, true>(work, ProfileCache(p)))
        }
    }
}

/// States of the flat samples `start ..` into six buffers, by the same lane code as the
/// torques (so a law's states and the torques computed from it see the same angles).
struct StatesChunk<'a, 'b, 'c> {
    motion: &'a MotionBatch<'a>,
    start: usize,
    bufs: &'b mut [&'c mut [f64]],
}

impl simd::Kernel for StatesChunk<'_, '_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let len = self.bufs[0].len();
        for (b, j0, j1, k0) in self.motion.segments(self.start, len) {
            for jb in (j0..j1).step_by(W) {
                let (_, x) = self.motion.lanes::<W>(b, jb, j1, Pre::None);
                let k = k0 + (jb - j0);
                let m = W.min(j1 - jb);
                let vals = [x.phi1, x.phi2, x.dphi1, x.dphi2, x.ddphi1, x.ddphi2];
                for (buf, v) in self.bufs.iter_mut().zip(vals) {
                    buf[k..k + m].copy_from_slice(&v.0[..m]);
                }
            }
        }
    }
}

/// The joint states of every sample (the law evaluated, or the explicit states broadcast),
/// into six buffers of `n * T`: phi1, phi2, dphi1, dphi2, ddphi1, ddphi2.
pub fn joint_states(motion: &MotionBatch<'_>, out: [&mut [f64]; 6]) -> Result<()> {
    joint_states_until(motion, out, &NEVER)
}

/// [`joint_states`], stopping early with [`Error::Cancelled`] once `stop` is raised. A
/// non-finite state (an extreme law) is an [`Error::NonFinite`].
pub fn joint_states_until(
    motion: &MotionBatch<'_>,
    out: [&mut [f64]; 6],
    stop: &Stop,
) -> Result<()> {
    motion.validate()?;
    let len = motion.samples();
    for buf in out.iter() {
        check_out("states", buf, len)?;
    }
    let bad = for_each_chunk(out.into(), 6, stop, |start, bufs| {
        simd::dispatch(StatesChunk {
            motion,
            start,
            bufs,
        })
    })?;
    let Some(at) = bad else { return Ok(()) };
    let nt = motion.t.len();
    let (b, j) = (at.index / nt, at.index % nt);
    let mut params = motion.params(b);
    params.extend(motion.state_params(b, j));
    Err(Error::NonFinite {
        output: STATE_NAMES[at.buf],
        value: at.value,
        design: b,
        sample: j,
        t: motion.t[j],
        hint: extreme_hint(&params, None, None),
    })
}

/// Names of [`joint_states`]' outputs, in order.
pub const STATE_NAMES: [&str; 6] = ["phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2"];
