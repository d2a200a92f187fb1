//! The driver of the batch quantities computed sample by sample from the joint states
//! (kinematics, the accessors, the regressor): the outputs checked, the motion's joint states
//! evaluated once by its own code, then a function of each design and sample written in
//! parallel chunks, and the first non-finite output named.

use super::inputs::Batch;
use super::motion::joint_states_until;
use super::parallel::{check_out, for_each_chunk};
use crate::error::{try_vec, Error, Result, Stop};
use crate::model::State;

/// Writes `N` buffers of `n * T` values (design-major, named `names`) along the batch's motion:
/// at flat sample `i` of design `b` and time `t[j]`, `sample(&ctx, t[j], &x)` with `x` the
/// joint state there and `ctx = design(b)` (made once per design and chunk: what a design's
/// samples share, such as its coefficients). `what` names the quantity in the errors. Stops
/// with [`Error::Cancelled`] once `stop` is raised; a non-finite output is an
/// [`Error::NonFinite`] naming its buffer and design.
#[allow(clippy::needless_range_loop)] // the sample index addresses all N buffers at once
pub(crate) fn for_each_sample<D, const N: usize>(
    batch: &Batch<'_>,
    what: &str,
    names: &[&'static str; N],
    out: Vec<&mut [f64]>,
    stop: &Stop,
    design: impl Fn(usize) -> D + Sync + Send,
    sample: impl Fn(&D, f64, &State<f64>) -> [f64; N] + Sync + Send,
) -> Result<()> {
    batch.validate()?;
    let len = batch.motion.samples();
    if out.len() != N {
        return Err(Error::Shape {
            name: format!("{what} outputs"),
            got: out.len(),
            expected: N.to_string(),
        });
    }
    for buf in &out {
        check_out(what, buf, len)?;
    }
    let states = state_columns(batch, len, stop)?;
    let t = batch.motion.t;
    let nt = t.len();
    let bad = for_each_chunk(out, N, stop, |start, bufs| {
        let count = bufs[0].len();
        let mut current = None::<(usize, D)>;
        for q in 0..count {
            let i = start + q;
            let (b, j) = (i / nt, i % nt);
            if current.as_ref().is_none_or(|(c, _)| *c != b) {
                current = Some((b, design(b)));
            }
            let Some((_, ctx)) = current.as_ref() else {
                unreachable!("the design's context was just made")
            };
            let x = State::from_columns(&states, i);
            for (o, v) in sample(ctx, t[j], &x).into_iter().enumerate() {
                bufs[o][q] = v;
            }
        }
    })?;
    match bad {
        Some(at) => Err(batch.nonfinite(names[at.buf], at)),
        None => Ok(()),
    }
}

/// The joint states of every sample (`phi1 phi2 dphi1 dphi2 ddphi1 ddphi2`), by the motion's
/// own code.
pub(crate) fn state_columns(batch: &Batch<'_>, len: usize, stop: &Stop) -> Result<Vec<Vec<f64>>> {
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
    Ok(states)
}
