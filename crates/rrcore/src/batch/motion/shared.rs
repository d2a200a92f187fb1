//! The part of the motion every design of a batch shares, computed once per call
//! ([`SharedMotion`]): the whole motion, the cycloidal law's clock, or a point-to-point
//! profile in time, filled by the same lane code as the per-design path.

use super::{MotionBatch, Pre};
use crate::algorithm::inverse::Trig;
use crate::columns::MotionColumns;
use crate::lanes::io::load_lanes;
use crate::lanes::real::{Lanes, Real};
use crate::lanes::{simd, W};
use crate::model::PointToPoint;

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
    pub(super) cols: [Vec<f64>; 3],
}

/// The whole shared motion: times, joint states and their trigonometry.
pub(crate) struct FullMotion {
    pub(super) t: Vec<f64>,
    pub(super) phi: [Vec<f64>; 2],
    pub(super) dphi: [Vec<f64>; 2],
    pub(super) ddphi: [Vec<f64>; 2],
    /// `sin phi1, cos phi1, sin phi2, cos phi2, sin(phi2 - phi1), cos(phi2 - phi1)`.
    pub(super) trig: [Vec<f64>; 6],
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
    pub(super) sin: Vec<f64>,
    pub(super) cos: Vec<f64>,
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

/// What a column kernel evaluates at a block of shared times: `K` values a time.
trait TimeLaw<const K: usize> {
    /// The values at the times `t`.
    fn at(&self, t: Lanes<W>) -> [Lanes<W>; K];
}

/// The cycloidal law's clock `(sin, cos)(omega0 t)` of one `omega0`.
struct ClockLaw(f64);

impl TimeLaw<2> for ClockLaw {
    #[inline(always)]
    fn at(&self, t: Lanes<W>) -> [Lanes<W>; 2] {
        let (s, c) = (Lanes::splat(self.0) * t).sin_cos();
        [s, c]
    }
}

/// A point-to-point law's profile in time, shared by every design's timing.
impl TimeLaw<3> for PointToPoint {
    #[inline(always)]
    fn at(&self, t: Lanes<W>) -> [Lanes<W>; 3] {
        self.profile_at(t)
    }
}

/// Fills `K` columns of a law of time at the shared times, [`W`] times at a time.
struct TimeKernel<'a, L, const K: usize> {
    t: &'a [f64],
    law: L,
    out: [&'a mut Vec<f64>; K],
}

impl<L: TimeLaw<K>, const K: usize> simd::Kernel for TimeKernel<'_, L, K> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let nt = self.t.len();
        let mut out = self.out;
        for jb in (0..nt).step_by(W) {
            let t = load_lanes::<W>(self.t, 0, jb, nt);
            for (col, v) in out.iter_mut().zip(self.law.at(t)) {
                col[jb..jb + W].copy_from_slice(&v.0);
            }
        }
        pad(nt, out);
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
            MotionColumns::Spline(l) if l.all_shared() => Some(full()),
            MotionColumns::PointToPoint(l) if l.timing_shared() => {
                let mut out = ProfileColumns {
                    cols: [col(), col(), col()],
                };
                simd::dispatch(TimeKernel {
                    t: self.t,
                    law: l.get(0),
                    out: out.cols.each_mut(),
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
                    simd::dispatch(TimeKernel {
                        t: self.t,
                        law: ClockLaw(l.omega0[0]),
                        out: [&mut out.sin, &mut out.cos],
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
pub(super) fn block(col: &[f64], jb: usize) -> Lanes<W> {
    let mut a = [0.0; W];
    a.copy_from_slice(&col[jb..jb + W]);
    Lanes(a)
}
