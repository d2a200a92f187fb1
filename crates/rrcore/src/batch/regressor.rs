//! The regressor of a batch: for every design and time the rows of `Y` with `M = Y pi`
//! ([`crate::algorithm::regressor`], docs/theory.md §17).

use super::inputs::Batch;
use super::per_sample::for_each_sample;
use crate::algorithm::inverse::Trig;
use crate::algorithm::regressor::{rows, BASE, BASE_NAMES};
use crate::error::{Error, Result, Stop, NEVER};

/// Number of outputs: the rows of M1 and of M2, one column per base parameter.
pub const OUTPUTS: usize = 2 * BASE;

/// The outputs' names, in order: `M1.<base>` then `M2.<base>` for the names of [`BASE_NAMES`].
pub const REGRESSOR_NAMES: [&str; OUTPUTS] = [
    "M1.A11", "M1.A22", "M1.K1", "M1.K2", "M2.A11", "M2.A22", "M2.K1", "M2.K2",
];

/// [`regressor_until`] that is never cancelled.
pub fn regressor(batch: &Batch<'_>, out: Vec<&mut [f64]>) -> Result<()> {
    regressor_until(batch, out, &NEVER)
}

/// Writes the [`OUTPUTS`] buffers of `n * T` values (design-major, [`REGRESSOR_NAMES`]): the
/// regressor's entries of each design's torques at each time, inertial frame. Only the arm's
/// `l1` enters (the lengths fix the kinematics; every inertial parameter is in `pi`). A central
/// field (`central_mu > 0`) is refused: its gravity gradient is not linear in `pi`. Stops with
/// [`Error::Cancelled`] once `stop` is raised; a non-finite entry is an [`Error::NonFinite`].
pub fn regressor_until(batch: &Batch<'_>, out: Vec<&mut [f64]>, stop: &Stop) -> Result<()> {
    batch.validate()?;
    if let Some(b) = (0..batch.platform.central_mu.map_or(0, |c| c.len()))
        .find(|&b| batch.platform.central_mu.is_some_and(|c| c[b] > 0.0))
    {
        return Err(Error::Parameter {
            name: "central_mu".into(),
            value: batch.platform.central_mu.map_or(0.0, |c| c[b]),
            index: (batch.motion.n > 1).then_some(b),
            reason: "the central field's gravity gradient is not linear in the inertial \
                     parameters: the regressor needs a uniform field (docs/theory.md §17)",
        });
    }
    let design = |b: usize| (batch.arm.get(b).l1, batch.platform.get(b));
    debug_assert_eq!(REGRESSOR_NAMES[0], format!("M1.{}", BASE_NAMES[0]));
    for_each_sample(
        batch,
        "regressor",
        &REGRESSOR_NAMES,
        out,
        stop,
        design,
        |d, t, x| {
            let (l1, platform) = d;
            let y = rows(*l1, &platform.state_at(t), x, &Trig::new(x.phi1, x.phi2));
            let mut v = [0.0; OUTPUTS];
            v[..BASE].copy_from_slice(&y.m1);
            v[BASE..].copy_from_slice(&y.m2);
            v
        },
    )
}
