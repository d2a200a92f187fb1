//! The parameters a derivative can be taken with respect to: the arm's, the platform's, the
//! motion law's, the explicit joint states' entries and the drive trains', with their public
//! names, and the directions one pass seeds.

/// A parameter a derivative can be taken with respect to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    /// Length of OA.
    L1,
    /// Length of AB.
    L2,
    /// Mass of OA.
    M1,
    /// Mass of AB.
    M2,
    /// Centre of OA.
    C1,
    /// Centre of AB.
    C2,
    /// Central inertia of OA.
    J1,
    /// Central inertia of AB.
    J2,
    /// Point mass at B.
    Payload,
    /// Platform rate at t = 0.
    Omega,
    /// Platform angular acceleration.
    OmegaDot,
    /// Distance of O from the axis.
    Radius,
    /// Field along the platform's x axis.
    GravityX,
    /// Field along the platform's y axis.
    GravityY,
    /// Spin-up duration.
    SpinDuration,
    /// The platform's own inertia.
    Inertia,
    /// A station's altitude: moves the radius, the orbital rate and the field together.
    Altitude,
    /// Amplitude of OA.
    A1,
    /// Amplitude of AB.
    A2,
    /// The cycloidal law's angular frequency.
    Omega0,
    /// A point-to-point move's duration.
    Duration,
    /// Start angle of OA.
    Phi10,
    /// Start angle of AB.
    Phi20,
    /// Explicit joint states' absolute angle of OA at each sample (docs/theory.md §18).
    Phi1,
    /// Explicit joint states' absolute angle of AB at each sample.
    Phi2,
    /// Explicit joint states' rate of OA at each sample.
    Dphi1,
    /// Explicit joint states' rate of AB at each sample.
    Dphi2,
    /// Explicit joint states' acceleration of OA at each sample.
    Ddphi1,
    /// Explicit joint states' acceleration of AB at each sample.
    Ddphi2,
    /// Drive 1's gear ratio (docs/theory.md §18.2).
    Gear1,
    /// Drive 2's gear ratio.
    Gear2,
    /// Rotor 1's spin inertia.
    RotorInertia1,
    /// Rotor 2's spin inertia.
    RotorInertia2,
    /// Drive 1's viscous friction.
    Viscous1,
    /// Drive 2's viscous friction.
    Viscous2,
    /// Drive 1's Coulomb friction.
    Coulomb1,
    /// Drive 2's Coulomb friction.
    Coulomb2,
    /// Drive 1's gearbox efficiency.
    Efficiency1,
    /// Drive 2's gearbox efficiency.
    Efficiency2,
}

/// Every parameter, in the order of [`PARAM_NAMES`].
pub const PARAMS: [Param; 39] = [
    Param::L1,
    Param::L2,
    Param::M1,
    Param::M2,
    Param::C1,
    Param::C2,
    Param::J1,
    Param::J2,
    Param::Payload,
    Param::Omega,
    Param::OmegaDot,
    Param::Radius,
    Param::GravityX,
    Param::GravityY,
    Param::SpinDuration,
    Param::Inertia,
    Param::Altitude,
    Param::A1,
    Param::A2,
    Param::Omega0,
    Param::Duration,
    Param::Phi10,
    Param::Phi20,
    Param::Phi1,
    Param::Phi2,
    Param::Dphi1,
    Param::Dphi2,
    Param::Ddphi1,
    Param::Ddphi2,
    Param::Gear1,
    Param::Gear2,
    Param::RotorInertia1,
    Param::RotorInertia2,
    Param::Viscous1,
    Param::Viscous2,
    Param::Coulomb1,
    Param::Coulomb2,
    Param::Efficiency1,
    Param::Efficiency2,
];

/// The explicit joint states' entries, in the order of the state columns
/// (`phi1 phi2 dphi1 dphi2 ddphi1 ddphi2`).
pub const STATE_PARAMS: [Param; 6] = {
    // The six entries of [`PARAMS`] from `phi1` on, so that the list is written once.
    assert!(matches!(PARAMS[FIRST_STATE], Param::Phi1));
    assert!(matches!(PARAMS[FIRST_STATE + 5], Param::Ddphi2));
    let mut s = [Param::Phi1; 6];
    let mut i = 0;
    while i < 6 {
        s[i] = PARAMS[FIRST_STATE + i];
        i += 1;
    }
    s
};

/// Where the explicit joint states' entries start in [`PARAMS`].
const FIRST_STATE: usize = 23;

/// The parameters' public names (those of the Python API and the parameter table).
pub const PARAM_NAMES: [&str; 39] = [
    "l1",
    "l2",
    "m1",
    "m2",
    "c1",
    "c2",
    "J1",
    "J2",
    "payload",
    "omega",
    "omega_dot",
    "radius",
    "gravity_x",
    "gravity_y",
    "spin_duration",
    "inertia",
    "altitude",
    "A1",
    "A2",
    "omega0",
    "duration",
    "phi10",
    "phi20",
    "phi1",
    "phi2",
    "dphi1",
    "dphi2",
    "ddphi1",
    "ddphi2",
    "gear1",
    "gear2",
    "rotor_inertia1",
    "rotor_inertia2",
    "viscous1",
    "viscous2",
    "coulomb1",
    "coulomb2",
    "efficiency1",
    "efficiency2",
];

impl Param {
    /// The parameter of a public name (None for an unknown one: the caller lists
    /// [`PARAM_NAMES`]).
    pub fn from_name(name: &str) -> Option<Param> {
        PARAM_NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| PARAMS[i])
    }

    /// The public name.
    pub fn name(self) -> &'static str {
        PARAM_NAMES[PARAMS.iter().position(|p| *p == self).unwrap_or(0)]
    }
}

/// Directions per pass: the largest dual width (more parameters take several passes).
pub const MAX_DIRECTIONS: usize = 8;
