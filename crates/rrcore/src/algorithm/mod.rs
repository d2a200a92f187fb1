//! The algorithms of one design, each in its own file and generic over the scalar type
//! ([`crate::lanes::real::Real`]: one sample in `f64`, or a block of samples in lanes):
//!
//! * [`inverse`]: motor torques of a motion, inertial and platform frame (with its terms);
//! * [`forward`]: joint accelerations under given torques (the mass-matrix solve);
//! * [`energy`]: the Jacobi integral;
//! * [`gradient`]: the central field's gravity-gradient forces and potential;
//! * [`kinematics`]: positions, velocities, accelerations of A, B and the centres;
//! * [`torque`]: the motor-torque laws (feedforward, computed-torque tracking, sampled);
//! * [`integrate`]: the RK4 and Dormand–Prince integrators.

pub mod energy;
pub mod forward;
pub mod gradient;
pub mod integrate;
pub mod inverse;
pub mod kinematics;
pub mod torque;
