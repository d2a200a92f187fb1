//! Structure-of-arrays columns of a batch.
//!
//! A batch has `n` parameter sets (designs). Each parameter is a contiguous slice of length
//! `n`, or of length 1 for a value shared by the whole batch ([`at`] broadcasts it); joint
//! states and sampled torques are series of `T` values (shared) or `n * T`. Every entry point
//! validates its columns with the one set of validators (`crate::checks`) and, for an arm on
//! a central field, `check_reach` here.
//!
//! The column types live beside, one file per group: [`bodies`] (the arm and the platform),
//! [`laws`] (the motion laws), [`series`] (explicit states and the torque sources), `free`
//! (a free platform's drive).

use crate::checks::{distinct, indexed};
use crate::error::{Error, Result};

/// The value of a column at batch index `i` (a length-1 column is broadcast).
#[inline(always)]
pub(crate) fn at(col: &[f64], i: usize) -> f64 {
    if col.len() == 1 {
        col[0]
    } else {
        col[i]
    }
}

/// With a central field, the arm must not reach the body's centre: `l1 + l2 < radius` for
/// every design. (The field is singular there; the quadrature would return finite but
/// meaningless torques, or none.) Call after both columns are validated.
pub(crate) fn check_reach(arm: &ArmColumns<'_>, p: &PlatformColumns<'_>, n: usize) -> Result<()> {
    if !p.has_central_field() {
        return Ok(());
    }
    let cols = [Some(arm.l1), Some(arm.l2), Some(p.radius), p.gradient_mu];
    (0..distinct(&cols, n)).try_for_each(|i| {
        let (a, pl) = (arm.get(i), p.get(i));
        if pl.gradient_mu > 0.0 && a.l1 + a.l2 >= pl.radius {
            Err(indexed(
                Error::parameter(
                    "radius",
                    pl.radius,
                    "must exceed the arm's reach l1 + l2 with a central field \
                     (gradient_mu > 0): the arm would reach the body's centre",
                ),
                i,
                n,
            ))
        } else {
            Ok(())
        }
    })
}

// ---- The column types, one file per group ----

mod bodies;
mod drives;
mod free;
mod laws;
mod series;
pub use bodies::{ArmColumns, PlatformColumns};
pub use drives::DriveColumns;
pub use free::{FreeColumns, PlatformTorqueColumns};
pub use laws::{CycloidalColumns, LawColumns, PointToPointColumns, SplineColumns};
pub use series::{MotionColumns, StateColumns, TorqueColumns};
