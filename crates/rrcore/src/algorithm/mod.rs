//! The algorithms of one design, each in its own file and generic over the scalar type
//! ([`crate::lanes::real::Real`]: one sample in `f64`, or a block of samples in lanes):
//!
//! * [`inverse`]: motor torques of a motion, inertial and platform frame (with its terms);
//! * [`accelerations`]: joint accelerations under given torques (the mass-matrix solve);
//! * [`loads`]: the loads on the platform (force and torque at O, the drive's torque), inertial
//!   and platform frame (with its terms);
//! * [`energy`]: the Jacobi integral;
//! * [`central_field`]: the central field's gravity-gradient forces and potential;
//! * [`regressor`]: the torques as a linear function of the base inertial parameters;
//! * [`kinematics`]: positions, velocities, accelerations of A, B and the centres;
//! * [`torque`]: the motor-torque laws (feedforward, computed-torque tracking, sampled);
//! * [`free`]: the three-coordinate equations of a free platform (f64 only);
//! * [`integrate`]: the RK4 and Dormand–Prince 5(4) integrators;
//! * [`dop853`]: Hairer's eighth-order Dormand–Prince pair with its dense output;
//! * `integrate_lanes`: the adaptive driver of `W` systems in vector lanes, each lane with its
//!   own step; `dopri5_lanes`, `dop853_lanes`: the two pairs stepped in lanes, each lane the
//!   scalar integrator's arithmetic.

pub mod accelerations;
pub mod central_field;
pub mod dop853;
pub(crate) mod dop853_lanes;
pub(crate) mod dopri5_lanes;
pub mod energy;
pub mod free;
pub mod integrate;
pub(crate) mod integrate_lanes;
pub mod inverse;
pub mod kinematics;
pub mod loads;
pub mod regressor;
pub(crate) mod start_step;
#[cfg(test)]
pub(crate) mod test_cases;
pub mod torque;
