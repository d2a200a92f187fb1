//! Structure-of-arrays columns of a batch.
//!
//! A batch has `n` parameter sets (designs). Each parameter is a contiguous slice of length
//! `n`, or of length 1 for a value shared by the whole batch ([`at`] broadcasts it); joint
//! states and sampled torques are series of `T` values (shared) or `n * T`. Every entry point
//! validates its columns with the one set of validators (`crate::checks`) and, for an arm on
//! a central field, `check_reach` (in `bodies`).
//!
//! The column types live beside, one file per group: [`bodies`] (the arm and the platform),
//! [`laws`] (the motion laws), [`series`] (explicit states and the torque sources), `free`
//! (a free platform's drive), `drives` (the drive trains); `broadcast` holds [`at`]. This
//! file only declares them and re-exports their types.

mod bodies;
mod broadcast;
mod drives;
mod free;
mod laws;
mod series;
pub(crate) use bodies::check_reach;
pub use bodies::{ArmColumns, PlatformColumns};
pub(crate) use broadcast::at;
pub use drives::DriveColumns;
pub use free::{FreeColumns, PlatformTorqueColumns};
pub use laws::{CycloidalColumns, LawColumns, PointToPointColumns, SplineColumns};
pub use series::{MotionColumns, StateColumns, TorqueColumns};
