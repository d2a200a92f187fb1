//! The designs' motion over the shared times: a law per design or explicit states
//! ([`MotionBatch`], with [`Pre`], what a block may take from the cache), the part every design
//! shares computed once ([`shared::SharedMotion`]), where a kernel's block of states comes from
//! ([`source::StateSource`]), and the joint states as output. `shared` and `source` build on
//! this file's types; nothing here imports them.

use super::parallel::{check_out, extreme_hint, for_each_chunk};
use crate::checks::check_times;
use crate::columns::MotionColumns;
use crate::error::{checked_len, Error, Result, Stop, NEVER};
use crate::lanes::io::load_lanes;
use crate::lanes::real::Lanes;
use crate::lanes::{simd, W};
use crate::model::{Law, State};

pub(crate) mod shared;
pub(crate) mod source;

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
        self.motion.validate(self.n, self.t.len())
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
            MotionColumns::Spline(law) => Law::Spline(law.get(b)).params(),
            MotionColumns::States(_) => Vec::new(),
        }
    }

    /// The explicit states of design `b` at sample `j` (none for a law).
    pub(crate) fn state_params(&self, b: usize, j: usize) -> Vec<(&'static str, f64)> {
        let nt = self.t.len();
        match &self.motion {
            MotionColumns::Cycloidal(_)
            | MotionColumns::PointToPoint(_)
            | MotionColumns::Spline(_) => Vec::new(),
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
            MotionColumns::Spline(law) => law.get(b).state(t),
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
