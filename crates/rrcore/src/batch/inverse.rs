//! Inverse dynamics of a batch: the motor torques of every design at every time, in the
//! inertial or the platform frame (with each term's contribution), block by block of
//! [`W`] time samples in lanes; optionally the loads on the platform (docs/theory.md §12) in
//! the same pass, by the same frame.

use super::inputs::Batch;
use super::motion::shared::SharedMotion;
use super::motion::source::{with_variant, DesignWork, StateSource};
use super::motion::{MotionBatch, Pre};
use super::parallel::{check_out, for_each_chunk};
use crate::algorithm::central_field::{central_field, central_field_wrench};
use crate::algorithm::inverse::{
    inertial_with_central_field, platform_terms_with_central_field, Terms, Torques, Trig,
};
use crate::algorithm::loads::{self, Bodies, LoadTerms, Loads};
use crate::error::{Error, Result, Stop, NEVER};
use crate::lanes::io::store_lanes;
use crate::lanes::real::{Lanes, Real};
use crate::lanes::W;
use crate::model::{Arm, Coeffs, Platform, PlatformState, State};

/// Which formulation computes the torques.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// Inertial-frame closed form ([`inertial`]).
    Inertial,
    /// Platform frame with generalized inertial forces ([`platform_terms`]).
    Platform,
}

/// Names of the platform-frame contributions, in the order of [`InverseOut::terms`].
pub const TERM_NAMES: [&str; 7] = [
    "relative",
    "transport",
    "coriolis",
    "euler",
    "origin",
    "gravity",
    "central_field",
];

/// Names of the loads, in the order of [`LoadsOut::loads`]: the force of the arm on the
/// platform at O (platform axes), its torque about O, the drive's torque about the axis.
pub const LOAD_NAMES: [&str; 4] = ["Fx", "Fy", "Mz", "M0"];

/// Output buffers of the loads ([`inverse_dynamics_with_loads`]), each of `n * T` values.
#[derive(Debug)]
pub struct LoadsOut<'a> {
    /// Four buffers: `Fx`, `Fy`, `Mz`, `M0` ([`LOAD_NAMES`]).
    pub loads: Vec<&'a mut [f64]>,
    /// Platform frame only: 28 buffers, the four loads of each of [`TERM_NAMES`] in turn
    /// (`[relative.Fx, relative.Fy, relative.Mz, relative.M0, transport.Fx, ...]`).
    pub terms: Option<Vec<&'a mut [f64]>>,
}

fn term_list<R: Real>(t: &Terms<R>) -> [Torques<R>; 7] {
    [
        t.relative,
        t.transport,
        t.coriolis,
        t.euler,
        t.origin,
        t.gravity,
        t.central_field,
    ]
}

/// Output buffers of [`inverse_dynamics`], each of `n * T` values.
#[derive(Debug)]
pub struct InverseOut<'a> {
    /// Motor torque at O.
    pub m1: &'a mut [f64],
    /// Motor torque at A.
    pub m2: &'a mut [f64],
    /// Platform frame only: 14 buffers, the M1 and M2 contributions of each of
    /// [`TERM_NAMES`] in turn (`[relative.m1, relative.m2, transport.m1, ...]`).
    pub terms: Option<Vec<&'a mut [f64]>>,
}

/// One design segment's torques (M1, M2, then the terms if asked), [`W`] time samples at a
/// time.
struct InverseSegment<'a, 'b, 'c, 'd> {
    batch: &'a Batch<'a>,
    frame: Frame,
    with: Outputs,
    design: &'d Design,
    range: (usize, usize, usize),
    bufs: &'b mut [&'c mut [f64]],
}

/// Which outputs a call fills. The buffers are `[M1, M2]`, then the four loads if `loads`,
/// then the torque terms (14) if `terms`, then the load terms (28) if `load_terms`.
#[derive(Debug, Clone, Copy)]
struct Outputs {
    terms: bool,
    loads: bool,
    load_terms: bool,
}

impl DesignWork for InverseSegment<'_, '_, '_, '_> {
    type Output = ();
    #[inline(always)]
    fn run<S: StateSource, const SPIN: bool>(self, src: S) {
        if self.with.loads {
            self.run_with::<S, SPIN, true>(src)
        } else {
            self.run_with::<S, SPIN, false>(src)
        }
    }
}

impl InverseSegment<'_, '_, '_, '_> {
    #[inline(always)]
    fn run_with<S: StateSource, const SPIN: bool, const LOADS: bool>(self, src: S) {
        let InverseSegment {
            batch,
            frame,
            with,
            design,
            range: (j0, j1, k0),
            bufs,
        } = self;
        let nl = if LOADS { LOAD_NAMES.len() } else { 0 };
        let nt = if with.terms { 2 * TERM_NAMES.len() } else { 0 };
        for jb in (j0..j1).step_by(W) {
            let blk = design.block_with::<S, SPIN, LOADS>(batch, frame, src, jb, j1);
            let k = k0 + (jb - j0);
            let m = W.min(j1 - jb);
            let store = |buf: &mut [f64], v: &Lanes<W>| store_lanes(buf, k, m, v);
            if let (true, Some(terms)) = (with.terms, &blk.terms) {
                for (i, term) in term_list(terms).iter().enumerate() {
                    store(bufs[2 + nl + 2 * i], &term.m1);
                    store(bufs[3 + nl + 2 * i], &term.m2);
                }
            }
            if let (true, Some(terms)) = (with.load_terms, &blk.load_terms) {
                for (i, term) in terms.list().iter().enumerate() {
                    let base = 2 + nl + nt + 4 * i;
                    for (o, v) in [term.fx, term.fy, term.mz, term.m0].iter().enumerate() {
                        store(bufs[base + o], v);
                    }
                }
            }
            if let Some(l) = &blk.loads {
                for (o, v) in [l.fx, l.fy, l.mz, l.m0].iter().enumerate() {
                    store(bufs[2 + o], v);
                }
            }
            store(bufs[0], &blk.total.m1);
            store(bufs[1], &blk.total.m2);
        }
    }
}

/// Torques of the flat samples `start ..` into `bufs`, design segment by design segment, each
/// run as its own dispatched kernel variant.
fn inverse_chunk(
    batch: &Batch<'_>,
    frame: Frame,
    shared: Option<&SharedMotion>,
    with: Outputs,
    start: usize,
    bufs: &mut [&mut [f64]],
) {
    let len = bufs[0].len();
    for (b, j0, j1, k0) in batch.motion.segments(start, len) {
        let design = batch.design(b);
        let work = InverseSegment {
            batch,
            frame,
            with,
            design: &design,
            range: (j0, j1, k0),
            bufs,
        };
        with_variant(shared, design.spins(), work);
    }
}

/// One design's constants, as lanes (`L` of them: [`W`], or fewer for the small call's tail).
pub(crate) struct Design<const L: usize = W> {
    b: usize,
    arm: Arm,
    coeffs: Coeffs<Lanes<L>>,
    platform: Platform,
}

/// What the loads need of a design beyond the torques' coefficients.
struct LoadDesign {
    bodies: Bodies<Lanes<W>>,
    mass: Lanes<W>,
    inertia: Lanes<W>,
}

/// The torques of one block of [`W`] time samples of one design.
pub(crate) struct Block {
    /// The joint states.
    pub x: State<Lanes<W>>,
    /// The motor torques.
    pub total: Torques<Lanes<W>>,
    /// Platform frame only: each term's contribution.
    pub terms: Option<Terms<Lanes<W>>>,
    /// The loads, when asked for.
    pub loads: Option<Loads<Lanes<W>>>,
    /// Platform frame with loads: each term's loads.
    pub load_terms: Option<LoadTerms<Lanes<W>>>,
}

impl Batch<'_> {
    #[inline(always)]
    pub(crate) fn design(&self, b: usize) -> Design {
        self.design_lanes(b)
    }

    #[inline(always)]
    pub(crate) fn design_lanes<const L: usize>(&self, b: usize) -> Design<L> {
        let arm = self.arm.get(b);
        Design {
            b,
            arm,
            coeffs: arm.coeffs().splat(),
            platform: self.platform.get(b),
        }
    }
}

impl Design {
    /// Whether this design's platform spins up (the `SPIN` of [`Design::block`]).
    #[inline(always)]
    pub(crate) fn spins(&self) -> bool {
        self.platform.spin_duration > 0.0
    }

    /// Torques at the times `jb .. min(jb + W, j1)` (the tail repeats its last time), with the
    /// loads when `LOADS` (by the same frame).
    #[inline(always)]
    pub(crate) fn block_with<S: StateSource, const SPIN: bool, const LOADS: bool>(
        &self,
        batch: &Batch<'_>,
        frame: Frame,
        src: S,
        jb: usize,
        j1: usize,
    ) -> Block {
        let (t, x, tr) = src.states(&batch.motion, self.b, jb, j1);
        let p = self.platform.state_with::<_, SPIN>(t);
        let central = self.central_field(&x);
        let (total, terms) = match frame {
            Frame::Inertial => (
                inertial_with_central_field(&self.coeffs, &p, &x, &tr, central),
                None,
            ),
            Frame::Platform => {
                let terms = platform_terms_with_central_field(&self.coeffs, &p, &x, &tr, central);
                (terms.total(), Some(terms))
            }
        };
        let (mut loads, mut load_terms) = (None, None);
        if LOADS {
            let (l, lt) = self.loads(frame, &p, &x, &tr);
            loads = Some(l);
            load_terms = lt;
        }
        Block {
            x,
            total,
            terms,
            loads,
            load_terms,
        }
    }

    /// The loads of a block, by `frame` (out of line: the torques' kernel stays as it was).
    #[inline(never)]
    fn loads(
        &self,
        frame: Frame,
        p: &PlatformState<Lanes<W>>,
        x: &State<Lanes<W>>,
        tr: &Trig<Lanes<W>>,
    ) -> (Loads<Lanes<W>>, Option<LoadTerms<Lanes<W>>>) {
        let a = &self.arm;
        let d = LoadDesign {
            bodies: Bodies::of(a).splat(),
            mass: Lanes::splat(a.m1 + a.m2 + a.payload),
            inertia: Lanes::splat(self.platform.inertia),
        };
        let central = self.central_field_wrench(x);
        match frame {
            Frame::Inertial => (
                loads::inertial(&d.bodies, p, d.inertia, x, tr, central),
                None,
            ),
            Frame::Platform => {
                let terms =
                    loads::platform_terms(&self.coeffs, d.mass, p, d.inertia, x, tr, central);
                (terms.total(), Some(terms))
            }
        }
    }

    /// The gravity gradient's force and moment about O at the block's angles (zero for a
    /// uniform field), lane by lane.
    fn central_field_wrench(&self, x: &State<Lanes<W>>) -> [Lanes<W>; 3] {
        let p = &self.platform;
        if p.central_mu == 0.0 {
            return [Lanes::splat(0.0); 3];
        }
        let q: [[f64; 3]; W] = std::array::from_fn(|l| {
            central_field_wrench(&self.arm, p.radius, p.central_mu, x.phi1.0[l], x.phi2.0[l])
        });
        std::array::from_fn(|c| Lanes::from_fn(|l| q[l][c]))
    }
}

impl<const L: usize> Design<L> {
    /// The gravity gradient's generalized forces at the block's angles (zero for a uniform
    /// field; the rare central-field case is computed lane by lane).
    #[inline(always)]
    fn central_field(&self, x: &State<Lanes<L>>) -> [Lanes<L>; 2] {
        if self.platform.central_mu == 0.0 {
            return [Lanes::splat(0.0), Lanes::splat(0.0)];
        }
        self.central_field_lanes(x)
    }

    /// The gradient lane by lane, kept out of line: it is rare, and inlined it would crowd the
    /// vector kernel's registers (measured: 26% slower inverse dynamics).
    #[cold]
    #[inline(never)]
    fn central_field_lanes(&self, x: &State<Lanes<L>>) -> [Lanes<L>; 2] {
        let p = &self.platform;
        let q: [[f64; 2]; L] = std::array::from_fn(|l| {
            central_field(&self.arm, p.radius, p.central_mu, x.phi1.0[l], x.phi2.0[l]).0
        });
        [Lanes::from_fn(|l| q[l][0]), Lanes::from_fn(|l| q[l][1])]
    }

    /// The inertial-frame torques of this design at the times `jb .. min(jb + L, j1)` of its
    /// law (the tail repeats its last time): [`Design::block_with`]'s for [`Frame::Inertial`]
    /// without loads, lane for lane the same arithmetic at any `L`.
    #[inline(always)]
    pub(crate) fn inertial_block<const SPIN: bool>(
        &self,
        motion: &MotionBatch<'_>,
        jb: usize,
        j1: usize,
    ) -> Torques<Lanes<L>> {
        let (t, x) = motion.lanes::<L>(self.b, jb, j1, Pre::None);
        let tr = Trig::new(x.phi1, x.phi2);
        let p = self.platform.state_with::<_, SPIN>(t);
        inertial_with_central_field(&self.coeffs, &p, &x, &tr, self.central_field(&x))
    }
}

/// Motor torques of every sample of the batch, by the chosen formulation.
///
/// With [`Frame::Platform`] and `out.terms` given, also each term's contributions.
pub fn inverse_dynamics(batch: &Batch<'_>, frame: Frame, out: InverseOut<'_>) -> Result<()> {
    inverse_dynamics_until(batch, frame, out, &NEVER)
}

/// [`inverse_dynamics`], stopping early with [`Error::Cancelled`] once `stop` is raised.
/// A non-finite torque is an [`Error::NonFinite`] naming the first design and sample.
pub fn inverse_dynamics_until(
    batch: &Batch<'_>,
    frame: Frame,
    out: InverseOut<'_>,
    stop: &Stop,
) -> Result<()> {
    inverse_dynamics_with_loads_until(batch, frame, out, None, stop)
}

/// A group of output buffers, each of `len` values, `count` of them.
fn check_group(name: &str, bufs: &[&mut [f64]], count: usize, len: usize) -> Result<()> {
    if bufs.len() != count {
        return Err(Error::Shape {
            name: name.into(),
            got: bufs.len(),
            expected: count.to_string(),
        });
    }
    bufs.iter().try_for_each(|b| check_out(name, b, len))
}

/// [`inverse_dynamics`] with the loads on the platform (docs/theory.md §12) in the same pass,
/// by the same frame: `loads.loads` gets `Fx, Fy, Mz, M0` and, in the platform frame,
/// `loads.terms` each term's four loads.
pub fn inverse_dynamics_with_loads(
    batch: &Batch<'_>,
    frame: Frame,
    out: InverseOut<'_>,
    loads: LoadsOut<'_>,
) -> Result<()> {
    inverse_dynamics_with_loads_until(batch, frame, out, Some(loads), &NEVER)
}

/// [`inverse_dynamics_with_loads`] (loads optional), stopping early with
/// [`Error::Cancelled`] once `stop` is raised. A non-finite torque or load is an
/// [`Error::NonFinite`] naming the output, the first design and sample.
pub fn inverse_dynamics_with_loads_until(
    batch: &Batch<'_>,
    frame: Frame,
    out: InverseOut<'_>,
    loads: Option<LoadsOut<'_>>,
    stop: &Stop,
) -> Result<()> {
    batch.validate()?;
    let len = batch.motion.samples();
    check_out("M1", out.m1, len)?;
    check_out("M2", out.m2, len)?;
    let with = Outputs {
        terms: out.terms.is_some(),
        loads: loads.is_some(),
        load_terms: loads.as_ref().is_some_and(|l| l.terms.is_some()),
    };
    let mut bufs = vec![out.m1, out.m2];
    let mut rest = Vec::new();
    if let Some(terms) = out.terms {
        check_group("terms", &terms, 2 * TERM_NAMES.len(), len)?;
        rest.extend(terms);
    }
    if let Some(l) = loads {
        check_group("loads", &l.loads, LOAD_NAMES.len(), len)?;
        bufs.extend(l.loads);
        if let Some(terms) = l.terms {
            check_group("load terms", &terms, 4 * TERM_NAMES.len(), len)?;
            rest.extend(terms);
        }
    }
    let scan = bufs.len();
    bufs.extend(rest);
    let shared = batch.motion.shared();
    // The totals are scanned: a non-finite term makes its total non-finite too.
    let bad = for_each_chunk(bufs, scan, stop, |start, bufs| {
        inverse_chunk(batch, frame, shared.as_ref(), with, start, bufs)
    })?;
    const SCANNED: [&str; 6] = ["M1", "M2", "Fx", "Fy", "Mz", "M0"];
    match bad {
        Some(at) => Err(batch.nonfinite(SCANNED[at.buf], at)),
        None => Ok(()),
    }
}
