//! Batches over designs and times, in structure-of-arrays form, run in parallel.
//!
//! A batch has `n` parameter sets (designs, [`crate::columns`]) and `T` shared time samples.
//! Outputs are flat arrays of `n * T` values, design-major (`out[b * T + j]`).
//!
//! The work is split into fixed chunks of the flat sample index and spread over rayon's pool
//! ([`parallel`]); every sample is computed by the same code whatever the split, so results do
//! not depend on the number of threads.
//!
//! * [`motion`]: the designs' motion over the times, and its cache shared by all designs;
//! * [`inverse`]: inverse dynamics of a batch;
//! * [`drives`]: the drive trains' rotors, motor-side torques and rotor speeds;
//! * [`free_inverse`]: inverse dynamics on a free platform (with its angle and rate);
//! * [`kinematics`]: positions, velocities and accelerations of the arm's points;
//! * [`accessors`]: mass matrix, bias forces and energies;
//! * [`derivatives`]: exact derivatives of the torques and loads by dual numbers;
//! * [`simulate`]: forward dynamics of a batch (RK4 in lanes of designs, or one design at a time);
//! * [`regressor`]: the regressor of the torques in the base inertial parameters;
//! * [`reduce`]: reductions of inverse dynamics over time, without storing the series;
//! * [`reduce_grad`]: the gradients of those reductions with respect to named parameters;
//! * [`sizing`]: the shortest duration of a move the drives allow.

pub mod accessors;
pub mod derivatives;
pub mod drives;
pub mod free_inverse;
mod inputs;
pub mod inverse;
pub mod kinematics;
pub(crate) mod linear;
pub mod motion;
pub(crate) mod parallel;
mod per_sample;
pub mod reduce;
pub mod reduce_grad;
pub mod regressor;
pub mod simulate;
pub mod sizing;
mod small;

// The batch's public paths (the binding and the benches use them).
pub use crate::checks::check_times;
pub use crate::columns::{
    ArmColumns, CycloidalColumns, DriveColumns, FreeColumns, LawColumns, MotionColumns,
    PlatformColumns, PlatformTorqueColumns, PointToPointColumns, SplineColumns, StateColumns,
    TorqueColumns,
};
pub use drives::{
    apply_drives, inverse_dynamics_with_drives_until, reduce_drives, DriveOut, DRIVE_OUTPUTS,
    DRIVE_REDUCTIONS,
};
pub use free_inverse::{inverse_free, inverse_free_until, FreeInverseOut};
pub use inverse::{
    inverse_dynamics, inverse_dynamics_until, inverse_dynamics_with_loads,
    inverse_dynamics_with_loads_until, Frame, InverseOut, LoadsOut, LOAD_NAMES, TERM_NAMES,
};
pub use motion::{joint_states, joint_states_until, MotionBatch, STATE_NAMES};
pub use parallel::CHUNK;
pub use small::inverse_one_checked;

/// The inputs of every batch entry point.
pub use inputs::Batch;

#[cfg(test)]
mod load_tests;
#[cfg(test)]
mod state_derivative_tests;
#[cfg(test)]
mod tests;
