//! The joint state of the arm at one instant: both bars' angles, rates and accelerations.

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
