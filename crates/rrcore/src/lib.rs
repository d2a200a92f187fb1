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
//! Where things live (one concept per room; algorithms apart from batching). Each item has one
//! path, its room's:
//!
//! * [`model`]: one design's parameters (arm, platform, motion law) and derived coefficients;
//! * `checks`: the one set of input validators (single values and columns), a leaf;
//! * [`columns`]: the structure-of-arrays columns of a batch;
//! * [`lanes`]: the scalar type (`f64` or lanes, [`lanes::real`]), SIMD dispatch
//!   ([`lanes::simd`]), lane load/store and scans;
//! * [`algorithm`]: inverse dynamics, the accelerations of forward dynamics, the Jacobi
//!   integral, the central field's gravity gradient, torque laws and integrators, each once,
//!   generic over the scalar type;
//! * [`batch`]: batches over designs and times run in parallel: motion, inverse dynamics,
//!   simulation ([`batch::simulate`]), reductions ([`batch::reduce`]), derivatives;
//! * [`error`]: the error type and cancellation.
//!
//! The crate root re-exports only the main types used by the binding and the benches.

pub mod algorithm;
pub mod batch;
pub(crate) mod checks;
pub mod columns;
pub mod error;
pub mod lanes;
pub mod model;

pub use error::{Error, Result};
pub use model::{Arm, Coeffs, Cycloidal, Platform, Profile, State};
