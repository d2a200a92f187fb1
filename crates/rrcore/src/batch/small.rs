//! The small call: the inertial-frame torques of one design at a few times, on the calling
//! thread, with the general path's bits and errors ([`inverse_one_checked`]).
//!
//! Its kernel differs from the general one only in the width of the last blocks: the general
//! path computes a whole block of [`W`] lanes for a tail of any length, which for a call of one
//! sample was a fifth of the call (15 lanes computed and thrown away). Here the tail is
//! computed in blocks of [`NARROW`] lanes. Lane arithmetic is the same at every width (plain
//! IEEE operations and the same polynomial `sin_cos` lane by lane), so every sample comes out
//! with the same bits wherever and in whichever block width it falls.

use super::inputs::Batch;
use super::inverse::Design;
use super::parallel::{check_out, NonFiniteAt, CHUNK};
use crate::checks::check_times;
use crate::columns::check_reach;
use crate::error::{Error, Result};
use crate::lanes::io::store_lanes;
use crate::lanes::scan::first_nonfinite;
use crate::lanes::{simd, W};

/// Lanes of the tail's blocks: one AVX2 register (half an AVX-512 one), so a tail of up to
/// `W - 1` samples costs at most about one full block.
const NARROW: usize = 4;

/// One design's torques into `m1`, `m2` (one value per time), compiled per instruction set and
/// spin-up variant like the general kernels.
struct SmallInverse<'a, 'b, const SPIN: bool> {
    batch: &'a Batch<'a>,
    m1: &'b mut [f64],
    m2: &'b mut [f64],
}

impl<const SPIN: bool> simd::Kernel for SmallInverse<'_, '_, SPIN> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let SmallInverse { batch, m1, m2 } = self;
        let j1 = m1.len();
        let full = j1 - j1 % W;
        let wide: Design = batch.design(0);
        for jb in (0..full).step_by(W) {
            let m = wide.inertial_block::<SPIN>(&batch.motion, jb, j1);
            store_lanes(m1, jb, W, &m.m1);
            store_lanes(m2, jb, W, &m.m2);
        }
        let narrow: Design<NARROW> = batch.design_lanes(0);
        for jb in (full..j1).step_by(NARROW) {
            let m = narrow.inertial_block::<SPIN>(&batch.motion, jb, j1);
            let k = NARROW.min(j1 - jb);
            store_lanes(m1, jb, k, &m.m1);
            store_lanes(m2, jb, k, &m.m2);
        }
    }
}

/// The inertial-frame torques of one design at its times (at most [`CHUNK`] of them), for a
/// caller that has already checked the design's arm, platform and motion law each by its own
/// `validate` with `n = 1` (the binding does so once per frozen model object): the per-call
/// checks left are those that join them (the reach) and the times. The torques are
/// [`super::inverse_dynamics_with_loads_until`]'s bit for bit (see the module docs), here on
/// the calling thread without the chunk table, and the same error on a non-finite torque.
///
/// # Errors
/// [`Error::Shape`] if the batch is not of one design, has more than [`CHUNK`] samples or an
/// output is not of its length; the times' and the reach's errors; [`Error::NonFinite`].
pub fn inverse_one_checked(batch: &Batch<'_>, m1: &mut [f64], m2: &mut [f64]) -> Result<()> {
    let len = batch.motion.t.len();
    if batch.motion.n != 1 || len > CHUNK {
        return Err(Error::Shape {
            name: "batch".into(),
            got: batch.motion.samples(),
            expected: format!("one design of at most {CHUNK} samples"),
        });
    }
    check_times("t", batch.motion.t, 1)?;
    check_reach(&batch.arm, &batch.platform, 1)?;
    check_out("M1", m1, len)?;
    check_out("M2", m2, len)?;
    // One design: the general path has no shared motion to cache either (`shared` is None
    // below two designs), so its source is the law, as here.
    if batch.design(0).spins() {
        simd::dispatch(SmallInverse::<true> { batch, m1, m2 });
    } else {
        simd::dispatch(SmallInverse::<false> { batch, m1, m2 });
    }
    let bufs = [&*m1, &*m2];
    // The lowest sample first, M1 before M2 at a sample: as the general path reports it.
    let bad = (0..2)
        .filter_map(|i| first_nonfinite(bufs[i]).map(|j| (j, i)))
        .min();
    match bad {
        Some((index, buf)) => {
            let value = bufs[buf][index];
            let at = NonFiniteAt { index, buf, value };
            Err(batch.nonfinite(["M1", "M2"][buf], at))
        }
        None => Ok(()),
    }
}
