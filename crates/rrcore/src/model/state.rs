//! The joint state of the arm at one instant: both bars' angles, rates and accelerations.

use crate::lanes::real::{Lanes, Real};

/// Angles, rates and accelerations of both bars at one instant (absolute angles, from the
/// platform's x axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<R> {
    /// Angle of OA (rad).
    pub phi1: R,
    /// Angle of AB (rad).
    pub phi2: R,
    /// Rate of OA (rad/s).
    pub dphi1: R,
    /// Rate of AB (rad/s).
    pub dphi2: R,
    /// Acceleration of OA (rad/s^2).
    pub ddphi1: R,
    /// Acceleration of AB (rad/s^2).
    pub ddphi2: R,
}

impl State<f64> {
    /// Sample `j` of the six state columns `x` (the first six), in
    /// [`crate::batch::STATE_NAMES`] order (`phi1`, `phi2`, `dphi1`, `dphi2`, `ddphi1`,
    /// `ddphi2`).
    #[inline(always)]
    pub fn from_columns<C: AsRef<[f64]>>(x: &[C], j: usize) -> Self {
        State {
            phi1: x[0].as_ref()[j],
            phi2: x[1].as_ref()[j],
            dphi1: x[2].as_ref()[j],
            dphi2: x[3].as_ref()[j],
            ddphi1: x[4].as_ref()[j],
            ddphi2: x[5].as_ref()[j],
        }
    }
}

impl<R: Real> State<R> {
    /// The state at the angles `phi` and rates `dphi` with zero accelerations: where the
    /// torques are the bias forces that the accelerations are solved against.
    #[inline(always)]
    pub(crate) fn unaccelerated(phi: [R; 2], dphi: [R; 2]) -> Self {
        let zero = R::splat(0.0);
        State {
            phi1: phi[0],
            phi2: phi[1],
            dphi1: dphi[0],
            dphi2: dphi[1],
            ddphi1: zero,
            ddphi2: zero,
        }
    }
}

impl<const W: usize> State<Lanes<W>> {
    /// The states of `W` samples, sample `l` in lane `l` (a block gathered from scalar code).
    #[inline(always)]
    pub(crate) fn from_lanes(s: &[State<f64>; W]) -> Self {
        State {
            phi1: Lanes::from_fn(|l| s[l].phi1),
            phi2: Lanes::from_fn(|l| s[l].phi2),
            dphi1: Lanes::from_fn(|l| s[l].dphi1),
            dphi2: Lanes::from_fn(|l| s[l].dphi2),
            ddphi1: Lanes::from_fn(|l| s[l].ddphi1),
            ddphi2: Lanes::from_fn(|l| s[l].ddphi2),
        }
    }

    /// The state in lane `l`.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> State<f64> {
        State {
            phi1: self.phi1.0[l],
            phi2: self.phi2.0[l],
            dphi1: self.dphi1.0[l],
            dphi2: self.dphi2.0[l],
            ddphi1: self.ddphi1.0[l],
            ddphi2: self.ddphi2.0[l],
        }
    }
}
