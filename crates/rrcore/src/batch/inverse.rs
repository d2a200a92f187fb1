//! Inverse dynamics of a batch: the motor torques of every design at every time, in the
//! inertial or the platform frame (with each term's contribution), block by block of
//! [`W`] time samples in lanes.

use super::motion::{with_variant, DesignWork, SharedMotion, StateSource};
use super::parallel::for_each_chunk;
use super::Batch;
use crate::algorithm::gradient::gradient;
use crate::algorithm::inverse::{
    inertial_with_gradient, platform_terms_with_gradient, Terms, Torques,
};
use crate::error::{Error, Result, Stop, NEVER};
use crate::lanes::io::store_lanes;
use crate::lanes::real::{Lanes, Real};
use crate::lanes::W;
use crate::model::{Arm, Coeffs, Platform, State};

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
    "gradient",
];

fn term_list<R: Real>(t: &Terms<R>) -> [Torques<R>; 7] {
    [
        t.relative,
        t.transport,
        t.coriolis,
        t.euler,
        t.origin,
        t.gravity,
        t.gradient,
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

pub(crate) fn check_out(name: &str, buf: &[f64], len: usize) -> Result<()> {
    if buf.len() == len {
        Ok(())
    } else {
        Err(Error::Shape {
            name: name.to_string(),
            got: buf.len(),
            expected: len.to_string(),
        })
    }
}

/// One design segment's torques (M1, M2, then the terms if asked), [`W`] time samples at a
/// time.
struct InverseSegment<'a, 'b, 'c, 'd> {
    batch: &'a Batch<'a>,
    frame: Frame,
    with_terms: bool,
    design: &'d Design,
    range: (usize, usize, usize),
    bufs: &'b mut [&'c mut [f64]],
}

impl DesignWork for InverseSegment<'_, '_, '_, '_> {
    type Output = ();
    #[inline(always)]
    fn run<S: StateSource, const SPIN: bool>(self, src: S) {
        let InverseSegment {
            batch,
            frame,
            with_terms,
            design,
            range: (j0, j1, k0),
            bufs,
        } = self;
        for jb in (j0..j1).step_by(W) {
            let blk = design.block::<S, SPIN>(batch, frame, src, jb, j1);
            let k = k0 + (jb - j0);
            let m = W.min(j1 - jb);
            let store = |buf: &mut [f64], v: &Lanes<W>| store_lanes(buf, k, m, v);
            if let (true, Some(terms)) = (with_terms, &blk.terms) {
                for (i, term) in term_list(terms).iter().enumerate() {
                    store(bufs[2 + 2 * i], &term.m1);
                    store(bufs[3 + 2 * i], &term.m2);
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
    with_terms: bool,
    start: usize,
    bufs: &mut [&mut [f64]],
) {
    let len = bufs[0].len();
    for (b, j0, j1, k0) in batch.motion.segments(start, len) {
        let design = batch.design(b);
        let work = InverseSegment {
            batch,
            frame,
            with_terms,
            design: &design,
            range: (j0, j1, k0),
            bufs,
        };
        with_variant(shared, design.spins(), work);
    }
}

/// One design's constants, as lanes.
pub(crate) struct Design {
    b: usize,
    arm: Arm,
    coeffs: Coeffs<Lanes<W>>,
    platform: Platform,
}

/// The torques of one block of [`W`] time samples of one design.
pub(crate) struct Block {
    /// The joint states.
    pub x: State<Lanes<W>>,
    /// The motor torques.
    pub total: Torques<Lanes<W>>,
    /// Platform frame only: each term's contribution.
    pub terms: Option<Terms<Lanes<W>>>,
}

impl Batch<'_> {
    #[inline(always)]
    pub(crate) fn design(&self, b: usize) -> Design {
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

    /// Torques at the times `jb .. min(jb + W, j1)` (the tail repeats its last time).
    #[inline(always)]
    pub(crate) fn block<S: StateSource, const SPIN: bool>(
        &self,
        batch: &Batch<'_>,
        frame: Frame,
        src: S,
        jb: usize,
        j1: usize,
    ) -> Block {
        let (t, x, tr) = src.states(&batch.motion, self.b, jb, j1);
        let p = self.platform.state_with::<_, SPIN>(t);
        let grad = self.gradient(&x);
        let (total, terms) = match frame {
            Frame::Inertial => (
                inertial_with_gradient(&self.coeffs, &p, &x, &tr, grad),
                None,
            ),
            Frame::Platform => {
                let terms = platform_terms_with_gradient(&self.coeffs, &p, &x, &tr, grad);
                (terms.total(), Some(terms))
            }
        };
        Block { x, total, terms }
    }

    /// The gravity gradient's generalized forces at the block's angles (zero for a uniform
    /// field; the rare central-field case is computed lane by lane).
    #[inline(always)]
    fn gradient(&self, x: &State<Lanes<W>>) -> [Lanes<W>; 2] {
        if self.platform.gradient_mu == 0.0 {
            return [Lanes::splat(0.0), Lanes::splat(0.0)];
        }
        self.gradient_lanes(x)
    }

    /// The gradient lane by lane, kept out of line: it is rare, and inlined it would crowd the
    /// vector kernel's registers (measured: 26% slower inverse dynamics).
    #[cold]
    #[inline(never)]
    fn gradient_lanes(&self, x: &State<Lanes<W>>) -> [Lanes<W>; 2] {
        let p = &self.platform;
        let q: [[f64; 2]; W] = std::array::from_fn(|l| {
            gradient(&self.arm, p.radius, p.gradient_mu, x.phi1.0[l], x.phi2.0[l]).0
        });
        [Lanes::from_fn(|l| q[l][0]), Lanes::from_fn(|l| q[l][1])]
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
    batch.validate()?;
    let len = batch.motion.samples();
    check_out("M1", out.m1, len)?;
    check_out("M2", out.m2, len)?;
    let with_terms = out.terms.is_some();
    let mut bufs = vec![out.m1, out.m2];
    if let Some(terms) = out.terms {
        if terms.len() != 2 * TERM_NAMES.len() {
            return Err(Error::Shape {
                name: "terms".into(),
                got: terms.len(),
                expected: (2 * TERM_NAMES.len()).to_string(),
            });
        }
        for t in &terms {
            check_out("terms", t, len)?;
        }
        bufs.extend(terms);
    }
    let shared = batch.motion.shared();
    // M1 and M2 are scanned: a non-finite term makes its total non-finite too.
    let bad = for_each_chunk(bufs, 2, stop, |start, bufs| {
        inverse_chunk(batch, frame, shared.as_ref(), with_terms, start, bufs)
    })?;
    match bad {
        Some(at) => Err(batch.nonfinite(["M1", "M2"][at.buf], at)),
        None => Ok(()),
    }
}
