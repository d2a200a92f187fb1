//! The columns of series over the times: explicit joint states ([`StateColumns`]), how the
//! joints move ([`MotionColumns`]) and where the motor torques come from ([`TorqueColumns`]).

use super::bodies::{ArmColumns, PlatformColumns};
use super::laws::{CycloidalColumns, LawColumns, PointToPointColumns, SplineColumns};
use crate::algorithm::torque::Gains;
use crate::checks::series_column;
use crate::error::{checked_len, Result};

/// Explicit joint states: each slice has `T` values (shared by all designs) or `n * T`.
#[derive(Debug, Clone, Copy)]
pub struct StateColumns<'a> {
    /// Angle of OA.
    pub phi1: &'a [f64],
    /// Angle of AB.
    pub phi2: &'a [f64],
    /// Rate of OA.
    pub dphi1: &'a [f64],
    /// Rate of AB.
    pub dphi2: &'a [f64],
    /// Acceleration of OA.
    pub ddphi1: &'a [f64],
    /// Acceleration of AB.
    pub ddphi2: &'a [f64],
}

impl StateColumns<'_> {
    pub(crate) fn columns(&self) -> [(&'static str, &[f64]); 6] {
        [
            ("phi1", self.phi1),
            ("phi2", self.phi2),
            ("dphi1", self.dphi1),
            ("dphi2", self.dphi2),
            ("ddphi1", self.ddphi1),
            ("ddphi2", self.ddphi2),
        ]
    }

    pub(crate) fn validate(&self, n: usize, nt: usize) -> Result<()> {
        let all = checked_len(n, nt, "the joint states")?;
        for (name, col) in self.columns() {
            series_column(name, col, nt, all, || {
                format!("{nt} (the times) or {all} (designs x times)")
            })?;
        }
        Ok(())
    }
}

/// How the joints move: a law per design, or explicit states.
#[derive(Debug, Clone, Copy)]
pub enum MotionColumns<'a> {
    /// The cycloidal law (1)-(2).
    Cycloidal(CycloidalColumns<'a>),
    /// A point-to-point move (docs/theory.md §14).
    PointToPoint(PointToPointColumns<'a>),
    /// A spline move (docs/theory.md §20).
    Spline(SplineColumns<'a>),
    /// Sampled angles, rates and accelerations.
    States(StateColumns<'a>),
}

impl MotionColumns<'_> {
    /// Checks the motion's columns for `n` designs at `nt` times (each law's own rule).
    pub fn validate(&self, n: usize, nt: usize) -> Result<()> {
        match self {
            MotionColumns::Cycloidal(law) => law.validate(n),
            MotionColumns::PointToPoint(law) => law.validate(n),
            MotionColumns::Spline(law) => law.validate(n),
            MotionColumns::States(states) => states.validate(n, nt),
        }
    }
}

/// Where the motor torques come from, over a batch.
#[derive(Debug, Clone, Copy)]
pub enum TorqueColumns<'a> {
    /// No torque: free motion.
    Zero,
    /// The inverse-dynamics torques of a law, planned for the given arm and platform (which may
    /// differ from the simulated ones).
    Feedforward {
        /// The planned motion.
        law: LawColumns<'a>,
        /// The arm the torques were planned for.
        arm: ArmColumns<'a>,
        /// The platform the torques were planned for.
        platform: PlatformColumns<'a>,
    },
    /// Sampled torques at times `t` (increasing): `m1`, `m2` hold `t.len()` values (shared) or
    /// `n * t.len()`; linear or cubic (Catmull-Rom) interpolation, held constant outside.
    Sampled {
        /// Sample times.
        t: &'a [f64],
        /// Motor torque at O.
        m1: &'a [f64],
        /// Motor torque at A.
        m2: &'a [f64],
        /// Cubic Hermite interpolation instead of linear.
        cubic: bool,
    },
    /// Computed-torque control about a reference law, all of it from the controller's model
    /// (`arm`, `platform`) at the actual state `(phi, phi')` and time `t`:
    /// `M = Mhat(phi) a + hhat(phi, phi', t)` with `a = phi_ref'' + kd e' + kp e`,
    /// `e = phi_ref - phi` (absolute angles), i.e. the model's inverse dynamics at
    /// `(phi, phi', a)` (see [`tracking_state`]). `hhat` is everything but the mass-matrix term
    /// (Coriolis-centrifugal, transport, Euler, origin, field, gravity gradient), in motor
    /// torques. With an exact model the error obeys `e'' + kd e' + kp e = 0`. Without
    /// `feedforward` the reference acceleration is dropped from `a` (`a = kd e' + kp e`, the
    /// model's linearization kept): then `e'' + kd e' + kp e = phi_ref''`.
    Tracking {
        /// The reference motion.
        law: LawColumns<'a>,
        /// The controller's model of the arm.
        arm: ArmColumns<'a>,
        /// The controller's model of the platform.
        platform: PlatformColumns<'a>,
        /// Proportional gain (1/s^2).
        kp: &'a [f64],
        /// Derivative gain (1/s).
        kd: &'a [f64],
        /// Include the reference acceleration `phi_ref''` in the commanded acceleration.
        feedforward: bool,
    },
}

/// The columns of a law-based torque, feedforward and tracking alike: the planned law, arm
/// and platform, and with tracking the gains' columns.
#[derive(Clone, Copy)]
pub(crate) struct LawTorque<'a> {
    pub(crate) law: LawColumns<'a>,
    pub(crate) arm: ArmColumns<'a>,
    pub(crate) platform: PlatformColumns<'a>,
    pub(crate) gains: Option<Gains<&'a [f64]>>,
}

impl<'a> TorqueColumns<'a> {
    /// The law-based torque's columns; `None` for no torque or sampled torques.
    pub(crate) fn law_based(&self) -> Option<LawTorque<'a>> {
        match *self {
            TorqueColumns::Feedforward { law, arm, platform } => Some(LawTorque {
                law,
                arm,
                platform,
                gains: None,
            }),
            TorqueColumns::Tracking {
                law,
                arm,
                platform,
                kp,
                kd,
                feedforward,
            } => Some(LawTorque {
                law,
                arm,
                platform,
                gains: Some(Gains {
                    kp,
                    kd,
                    feedforward,
                }),
            }),
            TorqueColumns::Zero | TorqueColumns::Sampled { .. } => None,
        }
    }
}
