//! Where a kernel's block of states comes from ([`StateSource`]): the law per design, or the
//! shared cache of [`super::shared::SharedMotion`]; and [`with_variant`], which picks the source and
//! the spin-up variant once per design segment.

use super::shared::{block, Clock, FullMotion, ProfileColumns, SharedMotion};
use super::{MotionBatch, Pre};
use crate::algorithm::inverse::Trig;
use crate::lanes::real::Lanes;
use crate::lanes::{simd, W};
use crate::model::State;

/// Where a block's times, joint states and their trigonometry come from. Chosen once per
/// design segment, so that each dispatched kernel has a single source: a kernel holding all
/// three (a branch per block) ran the common case 30% slower.
pub(crate) trait StateSource: Copy {
    /// What the law of the block starting at time `jb` takes from the cache: by default
    /// nothing.
    #[inline(always)]
    fn pre(&self, _jb: usize) -> Pre<W> {
        Pre::None
    }

    /// The block of design `b` starting at time `jb` (lanes past `j1` repeat a sample): by
    /// default the law's, given what [`StateSource::pre`] takes from the cache.
    #[inline(always)]
    fn states(
        &self,
        motion: &MotionBatch<'_>,
        b: usize,
        jb: usize,
        j1: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>) {
        let (t, x) = motion.lanes::<W>(b, jb, j1, self.pre(jb));
        (t, x, Trig::new(x.phi1, x.phi2))
    }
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

impl StateSource for Computed {}

// The whole motion is cached: no law to evaluate, so the states are read, not computed.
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
    fn pre(&self, jb: usize) -> Pre<W> {
        Pre::Clock((block(&self.0.sin, jb), block(&self.0.cos, jb)))
    }
}

impl StateSource for ProfileCache<'_> {
    #[inline(always)]
    fn pre(&self, jb: usize) -> Pre<W> {
        Pre::Profile(self.0.cols.each_ref().map(|c| block(c, jb)))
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
