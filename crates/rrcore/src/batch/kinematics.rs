//! Kinematics of a batch: positions, velocities and accelerations of A, B, C1 and C2 for every
//! design and time ([`crate::algorithm::kinematics`]), and the platform's angle.

use super::inputs::Batch;
use super::inverse::Frame;
use super::per_sample::for_each_sample;
use crate::algorithm::kinematics::{inertial, relative, Geometry};
use crate::error::{Result, Stop, NEVER};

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
pub fn kinematics_until(
    batch: &Batch<'_>,
    frame: Frame,
    out: Vec<&mut [f64]>,
    stop: &Stop,
) -> Result<()> {
    let design = |b: usize| {
        let arm = batch.arm.get(b);
        let g = Geometry {
            l1: arm.l1,
            l2: arm.l2,
            c1: arm.c1,
            c2: arm.c2,
        };
        (g, batch.platform.get(b))
    };
    for_each_sample(
        batch,
        "kinematics",
        &KINEMATICS_NAMES,
        out,
        stop,
        design,
        |d, t, x| {
            let (g, platform) = d;
            let theta = platform.angle_at(t);
            let pts = match frame {
                Frame::Platform => relative(g, x),
                Frame::Inertial => inertial(g, &platform.state_at(t), theta, x),
            };
            let mut v = [0.0; OUTPUTS];
            for (p, pt) in pts.iter().enumerate() {
                v[6 * p..6 * p + 6].copy_from_slice(&[pt.x, pt.y, pt.vx, pt.vy, pt.ax, pt.ay]);
            }
            v[OUTPUTS - 1] = theta;
            v
        },
    )
}
