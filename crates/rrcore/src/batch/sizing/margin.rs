//! One design's margin as a function of its duration (docs/theory.md §15.7): the unit law at
//! the samples with what does not depend on the duration (the angles' trigonometry, the
//! central field's forces, the platform's state), and the limits' ratios to their uses at a
//! trial `u = 1 / T`.

use crate::algorithm::central_field::central_field;
use crate::algorithm::inverse::{inertial_with_central_field, Trig};
use crate::columns::{ArmColumns, DriveColumns, LawColumns, PlatformColumns};
use crate::error::try_vec;
use crate::model::{Cycloidal, Drives, Law, State};
use std::f64::consts::PI;

/// One design's unit law at the samples and what does not depend on the duration.
pub(super) struct Design {
    pub(super) drives: Drives,
    pub(super) k: crate::model::Coeffs<f64>,
    pub(super) p: crate::model::PlatformState<f64>,
    /// The unit law's states at the samples (`T = 1`).
    pub(super) x: Vec<State<f64>>,
    pub(super) tr: Vec<Trig<f64>>,
    pub(super) central: Vec<[f64; 2]>,
    /// Trapezoid weights of the samples in `tau` (they sum to 1).
    pub(super) weight: Vec<f64>,
}

/// The limits' ratios to their uses (limit / use; `inf` for an infinite limit or no use).
pub(super) type Ratios = [f64; 6];

pub(super) fn min_of(r: &Ratios) -> (f64, usize) {
    let mut best = (f64::INFINITY, usize::MAX);
    for (i, &v) in r.iter().enumerate() {
        if v.is_nan() {
            return (f64::NAN, i);
        }
        if v < best.0 {
            best = (v, i);
        }
    }
    best
}

impl Design {
    /// The ratios at `u = 1 / T`; `u = 0` is the limit `T -> inf` (at rest, rotors turning
    /// infinitely slowly in the move's direction: Coulomb friction and the efficiency's
    /// branch as in the move).
    pub(super) fn ratios(&self, u: f64) -> Ratios {
        let d = &self.drives;
        let (mut peak, mut ms) = ([0.0f64; 4], [0.0f64; 2]);
        for (j, x0) in self.x.iter().enumerate() {
            let x = State {
                phi1: x0.phi1,
                phi2: x0.phi2,
                dphi1: x0.dphi1 * u,
                dphi2: x0.dphi2 * u,
                ddphi1: x0.ddphi1 * (u * u),
                ddphi2: x0.ddphi2 * (u * u),
            };
            let m = inertial_with_central_field(&self.k, &self.p, &x, &self.tr[j], self.central[j]);
            let f = d.forces(x.ddphi1, x.ddphi2, 0.0);
            let (m1, m2) = (m.m1 + f.relative[0] + f.relative[1], m.m2 + f.relative[1]);
            let tau = if u == 0.0 {
                // The direction of each rotor in the move (zero at the ends).
                let w = d.rotor_speeds(x0.dphi1, x0.dphi2);
                [
                    d.d1.motor_torque_at_rest(m1 / d.d1.gear, w[0]),
                    d.d2.motor_torque_at_rest(m2 / d.d2.gear, w[1]),
                ]
            } else {
                d.motor_torques(m1, m2, d.rotor_speeds(x.dphi1, x.dphi2))
            };
            let w = d.rotor_speeds(x.dphi1, x.dphi2);
            let vals = [tau[0].abs(), tau[1].abs(), w[0].abs(), w[1].abs()];
            for (p, v) in peak.iter_mut().zip(vals) {
                *p = if v.is_nan() || p.is_nan() {
                    f64::NAN
                } else {
                    p.max(v)
                };
            }
            ms[0] += self.weight[j] * tau[0] * tau[0];
            ms[1] += self.weight[j] * tau[1] * tau[1];
        }
        let ratio = |lim: f64, used: f64| {
            if used.is_nan() {
                f64::NAN
            } else if lim.is_infinite() || used == 0.0 {
                f64::INFINITY
            } else {
                lim / used
            }
        };
        [
            ratio(d.d1.torque_max, peak[0]),
            ratio(d.d2.torque_max, peak[1]),
            ratio(d.d1.torque_rms_max, ms[0].sqrt()),
            ratio(d.d2.torque_rms_max, ms[1].sqrt()),
            ratio(d.d1.speed_max, peak[2]),
            ratio(d.d2.speed_max, peak[3]),
        ]
    }
}

/// The unit law of a design's law (its duration 1 s).
pub(super) fn unit_law(law: Law) -> (Law, f64) {
    match law {
        Law::Cycloidal(l) => (
            Law::Cycloidal(Cycloidal {
                omega0: 2.0 * PI,
                ..l
            }),
            l.period(),
        ),
        Law::PointToPoint(l) => (
            Law::PointToPoint(crate::model::PointToPoint { duration: 1.0, ..l }),
            l.duration,
        ),
        Law::Spline(l) => (
            Law::Spline(crate::model::Spline { duration: 1.0, ..l }),
            l.duration,
        ),
    }
}

/// Design `b`'s unit law at the samples, its trigonometry and field forces, and the law's own
/// duration; `None` if the buffers cannot be allocated.
pub(super) fn design(
    b: usize,
    arm: &ArmColumns<'_>,
    platform: &PlatformColumns<'_>,
    law: &LawColumns<'_>,
    drives: &DriveColumns<'_>,
    weight: &[f64],
) -> Option<(Design, f64)> {
    let (a, p) = (arm.get(b), platform.get(b));
    let (unit, start) = unit_law(law.get(b));
    let ns = weight.len();
    let mut x = try_vec(ns, "the sizing's samples").ok()?;
    let mut tr = try_vec(ns, "the sizing's samples").ok()?;
    let mut central = try_vec(ns, "the sizing's samples").ok()?;
    for j in 0..ns {
        // j / (ns - 1) exactly 0 and 1 at the ends.
        let tau = j as f64 / (ns - 1) as f64;
        let s: State<f64> = unit.state(tau);
        tr.push(Trig::new(s.phi1, s.phi2));
        central.push(if p.central_mu == 0.0 {
            [0.0, 0.0]
        } else {
            central_field(&a, p.radius, p.central_mu, s.phi1, s.phi2).0
        });
        x.push(s);
    }
    Some((
        Design {
            drives: drives.get(b),
            k: a.coeffs(),
            p: p.state_at(0.0),
            x,
            tr,
            central,
            weight: {
                let mut w = try_vec(ns, "the sizing's samples").ok()?;
                w.extend_from_slice(weight);
                w
            },
        },
        start,
    ))
}
