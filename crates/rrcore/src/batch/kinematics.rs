//! Kinematics of a batch: positions, velocities and accelerations of A, B, C1 and C2 for every
//! design and time ([`crate::algorithm::kinematics`]), and the platform's angle.

use super::inverse::{check_out, Frame};
use super::motion::joint_states_until;
use super::parallel::for_each_chunk;
use super::Batch;
use crate::algorithm::kinematics::{inertial, relative, Geometry};
use crate::error::{try_vec, Error, Result, Stop, NEVER};
use crate::model::motion::State;

/// Number of outputs: six quantities of each of the four points, then the platform angle.
pub const OUTPUTS: usize = 4 * 6 + 1;

/// The outputs' names, in order: `point.quantity` for the points of
/// [`POINT_NAMES`](crate::algorithm::kinematics::POINT_NAMES) and the
/// quantities of [`POINT_FIELDS`](crate::algorithm::kinematics::POINT_FIELDS), then `theta`.
pub const KINEMATICS_NAMES: [&str; OUTPUTS] = [
    "A.x", "A.y", "A.vx", "A.vy", "A.ax", "A.ay", "B.x", "B.y", "B.vx", "B.vy", "B.ax", "B.ay",
    "C1.x", "C1.y", "C1.vx", "C1.vy", "C1.ax", "C1.ay", "C2.x", "C2.y", "C2.vx", "C2.vy", "C2.ax",
    "C2.ay", "theta",
];

/// [`kinematics_until`] that is never cancelled.
pub fn kinematics(batch: &Batch<'_>, frame: Frame, out: Vec<&mut [f64]>) -> Result<()> {
    kinematics_until(batch, frame, out, &NEVER)
}

/// Writes the [`OUTPUTS`] buffers of `n * T` values (design-major, [`KINEMATICS_NAMES`]):
/// with [`Frame::Platform`] the points relative to O in platform axes as seen on the platform,
/// with [`Frame::Inertial`] in the inertial frame (origin on the axis, the platform's axes at
/// `theta = 0`). `theta` is the platform's angle in both. Stops with [`Error::Cancelled`] once
/// `stop` is raised; a non-finite output is an [`Error::NonFinite`].
// The sample index `k` addresses all 25 output buffers at once, not one slice.
#[allow(clippy::needless_range_loop)]
pub fn kinematics_until(
    batch: &Batch<'_>,
    frame: Frame,
    out: Vec<&mut [f64]>,
    stop: &Stop,
) -> Result<()> {
    batch.validate()?;
    let len = batch.motion.samples();
    if out.len() != OUTPUTS {
        return Err(Error::Shape {
            name: "kinematics outputs".into(),
            got: out.len(),
            expected: OUTPUTS.to_string(),
        });
    }
    for buf in &out {
        check_out("kinematics", buf, len)?;
    }
    // The joint states first (the law evaluated once, by the motion's own code), then the
    // geometry per sample.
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
            let g = Geometry {
                l1: arm.l1,
                l2: arm.l2,
                c1: arm.c1,
                c2: arm.c2,
            };
            let x = State {
                phi1: states[0][i],
                phi2: states[1][i],
                dphi1: states[2][i],
                dphi2: states[3][i],
                ddphi1: states[4][i],
                ddphi2: states[5][i],
            };
            let theta = platform.angle_at(t[j]);
            let pts = match frame {
                Frame::Platform => relative(&g, &x),
                Frame::Inertial => inertial(&g, &platform.state_at(t[j]), theta, &x),
            };
            for (p, pt) in pts.iter().enumerate() {
                let vals = [pt.x, pt.y, pt.vx, pt.vy, pt.ax, pt.ay];
                for (q, v) in vals.into_iter().enumerate() {
                    bufs[6 * p + q][k] = v;
                }
            }
            bufs[OUTPUTS - 1][k] = theta;
        }
    })?;
    match bad {
        Some(at) => Err(batch.nonfinite(KINEMATICS_NAMES[at.buf], at)),
        None => Ok(()),
    }
}
