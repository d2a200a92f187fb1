//! The regressor of a batch: for every design and time the rows of `Y` with `M = Y pi`
//! ([`crate::algorithm::regressor`], docs/theory.md §17).

use super::inverse::check_out;
use super::motion::joint_states_until;
use super::parallel::for_each_chunk;
use super::Batch;
use crate::algorithm::inverse::Trig;
use crate::algorithm::regressor::{rows, BASE, BASE_NAMES};
use crate::error::{try_vec, Error, Result, Stop, NEVER};
use crate::model::motion::State;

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
/// field (`gradient_mu > 0`) is refused: its gravity gradient is not linear in `pi`. Stops with
/// [`Error::Cancelled`] once `stop` is raised; a non-finite entry is an [`Error::NonFinite`].
#[allow(clippy::needless_range_loop)] // the sample index addresses all eight buffers at once
pub fn regressor_until(batch: &Batch<'_>, out: Vec<&mut [f64]>, stop: &Stop) -> Result<()> {
    batch.validate()?;
    if let Some(b) = (0..batch.platform.gradient_mu.map_or(0, |c| c.len()))
        .find(|&b| batch.platform.gradient_mu.is_some_and(|c| c[b] > 0.0))
    {
        return Err(Error::Parameter {
            name: "gradient_mu".into(),
            value: batch.platform.gradient_mu.map_or(0.0, |c| c[b]),
            index: (batch.motion.n > 1).then_some(b),
            reason: "the central field's gravity gradient is not linear in the inertial \
                     parameters: the regressor needs a uniform field (docs/theory.md §17)",
        });
    }
    let len = batch.motion.samples();
    if out.len() != OUTPUTS {
        return Err(Error::Shape {
            name: "regressor outputs".into(),
            got: out.len(),
            expected: OUTPUTS.to_string(),
        });
    }
    for buf in &out {
        check_out("regressor", buf, len)?;
    }
    let mut states: Vec<Vec<f64>> = try_vec(6, "the joint states")?;
    for _ in 0..6 {
        let mut v = try_vec(len, "the joint states")?;
        v.resize(len, 0.0);
        states.push(v);
    }
    {
        let [a, b, c, d, e, f] = &mut states[..] else {
            unreachable!("six state buffers")
        };
        joint_states_until(&batch.motion, [a, b, c, d, e, f], stop)?;
    }
    let t = batch.motion.t;
    let nt = t.len();
    let bad = for_each_chunk(out, OUTPUTS, stop, |start, bufs| {
        let count = bufs[0].len();
        let mut design = usize::MAX;
        let (mut arm, mut platform) = (batch.arm.get(0), batch.platform.get(0));
        for k in 0..count {
            let i = start + k;
            let (b, j) = (i / nt, i % nt);
            if b != design {
                design = b;
                arm = batch.arm.get(b);
                platform = batch.platform.get(b);
            }
            let x = State {
                phi1: states[0][i],
                phi2: states[1][i],
                dphi1: states[2][i],
                dphi2: states[3][i],
                ddphi1: states[4][i],
                ddphi2: states[5][i],
            };
            let y = rows(
                arm.l1,
                &platform.state_at(t[j]),
                &x,
                &Trig::new(x.phi1, x.phi2),
            );
            for q in 0..BASE {
                bufs[q][k] = y.m1[q];
                bufs[BASE + q][k] = y.m2[q];
            }
        }
    })?;
    debug_assert_eq!(REGRESSOR_NAMES[0], format!("M1.{}", BASE_NAMES[0]));
    match bad {
        Some(at) => Err(batch.nonfinite(REGRESSOR_NAMES[at.buf], at)),
        None => Ok(()),
    }
}
