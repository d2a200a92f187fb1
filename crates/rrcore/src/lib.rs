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
//! Where things live (one concept per room; algorithms apart from batching):
//!
//! * [`model`]: one design's parameters (arm, platform, motion law) and derived coefficients;
//! * [`columns`]: the structure-of-arrays columns of a batch and the one set of validators;
//! * [`lanes`]: the scalar type (`f64` or lanes), SIMD dispatch, lane load/store and scans;
//! * [`algorithm`]: inverse dynamics, accelerations, Jacobi integral, gravity gradient,
//!   torque laws and integrators, each once, generic over the scalar type;
//! * [`batch`]: batches over designs and times run in parallel: motion, inverse dynamics,
//!   simulation, reductions;
//! * [`error`]: the error type and cancellation.
//!
//! The older flat paths (`rrcore::forward`, `rrcore::sweep`, `rrcore::simd`, ...) are kept as
//! re-exports of their new rooms, so callers need not change.

pub mod algorithm;
pub mod batch;
pub mod columns;
pub mod error;
pub mod lanes;
pub mod model;

pub use algorithm::{dop853, gradient, integrate, inverse};
pub use batch::reduce as sweep;
pub use batch::simulate as forward;
pub use lanes::{real, simd};
pub use model::motion;

pub use error::{Error, Result};
pub use model::{Arm, Coeffs, Platform, PlatformState};
pub use motion::{Cycloidal, Law, PointToPoint, Profile, Spline, State};
pub use real::Real;
