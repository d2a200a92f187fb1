//! `rrcore`: the numerical core of rrplane.
//!
//! Dynamics of the planar rotation-rotation mechanism of Petre, Stroe and Craifaleanu,
//! "Rotation-Rotation Mechanism moving with Respect to a Plane" (INCAS Bulletin 11(4), 2019):
//! two bars OA and AB, hinged at O on a platform that may rotate about an axis at distance R
//! from O and carry a uniform field, driven by motors M1 (at O) and M2 (at A).
//!
//! The crate is pure Rust (no Python). The specification is docs/theory.md; by its §2,
//! angles `phi1`, `phi2` are absolute (from the platform's x axis), M1 = Q1 + Q2 and M2 = Q2.
//!
//! * [`model`]: parameters of one design (arm, platform) and their derived coefficients;
//! * [`motion`]: the paper's cycloidal motion law and explicit joint states;
//! * [`inverse`]: the torques of one sample, in the inertial and in the platform frame;
//! * [`batch`]: structure-of-arrays batches over designs and times, run in parallel;
//! * [`forward`], [`integrate`]: forward dynamics under motor torques, RK4 and Dormand–Prince.

pub mod batch;
pub mod error;
pub mod forward;
pub mod gradient;
pub mod integrate;
pub mod inverse;
pub mod model;
pub mod motion;
pub mod real;
pub mod simd;
pub mod sweep;

pub use error::{Error, Result};
pub use model::{Arm, Coeffs, Platform, PlatformState};
pub use motion::{Cycloidal, State};
pub use real::Real;
