//! The arm: its two bars OA and AB (lengths, masses, centres, inertias, payload) and the
//! inertia coefficients the dynamics is written in (docs/theory.md §3.1).

use crate::checks::{centre, non_negative, positive};
use crate::error::Result;
use crate::lanes::real::Real;

/// The two bars OA (1) and AB (2).
///
/// `c_i` is the distance of bar i's centre of mass from its hinge, `j_i` its moment of inertia
/// about that centre (about the axis normal to the plane). A homogeneous bar has `c = l/2` and
/// `j = m l^2 / 12` ([`Arm::homogeneous`]). `payload` is a point mass at B (a load in the
/// gripper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arm {
    /// Length of OA (m).
    pub l1: f64,
    /// Length of AB (m).
    pub l2: f64,
    /// Mass of OA (kg).
    pub m1: f64,
    /// Mass of AB (kg).
    pub m2: f64,
    /// Centre of mass of OA, distance from O (m).
    pub c1: f64,
    /// Centre of mass of AB, distance from A (m).
    pub c2: f64,
    /// Inertia of OA about its centre of mass (kg m^2).
    pub j1: f64,
    /// Inertia of AB about its centre of mass (kg m^2).
    pub j2: f64,
    /// Point mass at B (kg).
    pub payload: f64,
}

impl Arm {
    /// Two homogeneous bars (the paper's arm).
    pub fn homogeneous(l1: f64, l2: f64, m1: f64, m2: f64) -> Self {
        Arm {
            l1,
            l2,
            m1,
            m2,
            c1: default_centre(l1),
            c2: default_centre(l2),
            j1: default_inertia(m1, l1),
            j2: default_inertia(m2, l2),
            payload: 0.0,
        }
    }

    /// Checks that every parameter is physical: lengths and masses positive and finite,
    /// `0 < c <= l`, `J >= 0`, payload `>= 0`.
    pub fn validate(&self) -> Result<()> {
        positive("l1", self.l1)?;
        positive("l2", self.l2)?;
        positive("m1", self.m1)?;
        positive("m2", self.m2)?;
        centre("c1", self.c1, self.l1)?;
        centre("c2", self.c2, self.l2)?;
        non_negative("J1", self.j1)?;
        non_negative("J2", self.j2)?;
        non_negative("payload", self.payload)?;
        Ok(())
    }

    /// The inertia coefficients of the equations of motion (see [`ArmParams::coeffs`]).
    #[inline(always)]
    pub fn coeffs(&self) -> Coeffs<f64> {
        self.params().coeffs()
    }

    /// The parameters in a scalar type (`f64` here; a derivative pass seeds some of them as
    /// dual numbers, see [`crate::lanes::dual`]).
    #[inline(always)]
    pub fn params(&self) -> ArmParams<f64> {
        ArmParams {
            l1: self.l1,
            l2: self.l2,
            m1: self.m1,
            m2: self.m2,
            c1: self.c1,
            c2: self.c2,
            j1: self.j1,
            j2: self.j2,
            payload: self.payload,
        }
    }

    /// The half-lengths of uniform rods with each bar's mass, centre and inertia
    /// (`a = sqrt(3 J / m)`; a homogeneous bar gives `l/2`): the mass distribution the gravity
    /// gradient integrates over, exact for homogeneous bars.
    pub fn rod_half_lengths(&self) -> [f64; 2] {
        [
            (3.0 * self.j1 / self.m1).sqrt(),
            (3.0 * self.j2 / self.m2).sqrt(),
        ]
    }
}

/// The arm's nine parameters in a scalar type `R` (fields as in [`Arm`]): the one place the
/// inertia coefficients are formed, for values (`f64`) and for derivatives (dual numbers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmParams<R> {
    /// Length of OA (m).
    pub l1: R,
    /// Length of AB (m).
    pub l2: R,
    /// Mass of OA (kg).
    pub m1: R,
    /// Mass of AB (kg).
    pub m2: R,
    /// Centre of OA from O (m).
    pub c1: R,
    /// Centre of AB from A (m).
    pub c2: R,
    /// Central inertia of OA (kg m^2).
    pub j1: R,
    /// Central inertia of AB (kg m^2).
    pub j2: R,
    /// Point mass at B (kg).
    pub payload: R,
}

impl<R: Real> ArmParams<R> {
    /// The inertia coefficients of the equations of motion (the payload is a point mass at
    /// distance `l2` from A: it adds `mp l1^2`, `mp l2^2`, `mp l1 l2`, `mp l1`, `mp l2`).
    #[inline(always)]
    pub fn coeffs(&self) -> Coeffs<R> {
        let (mp, l1, l2) = (self.payload, self.l1, self.l2);
        let m2l1 = self.m2 * l1;
        Coeffs {
            a11: self.m1 * self.c1 * self.c1 + self.j1 + m2l1 * l1 + mp * l1 * l1,
            a22: self.m2 * self.c2 * self.c2 + self.j2 + mp * l2 * l2,
            a12: m2l1 * self.c2 + mp * l1 * l2,
            k1: self.m1 * self.c1 + m2l1 + mp * l1,
            k2: self.m2 * self.c2 + mp * l2,
        }
    }

    /// The whole mass, bars and payload (kg).
    #[inline(always)]
    pub fn mass(&self) -> R {
        self.m1 + self.m2 + self.payload
    }
}

/// Centre of a homogeneous bar of length `l`.
#[inline(always)]
pub fn default_centre(l: f64) -> f64 {
    0.5 * l
}

/// Central inertia of a homogeneous bar of mass `m`, length `l`.
#[inline(always)]
pub fn default_inertia(m: f64, l: f64) -> f64 {
    m * l * l / 12.0
}

/// Inertia coefficients (docs/theory.md §3.1):
/// `A11 = m1 c1^2 + J1 + m2 l1^2`, `A22 = m2 c2^2 + J2`, `A12 = m2 l1 c2`,
/// first moments `K1 = m1 c1 + m2 l1`, `K2 = m2 c2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coeffs<R> {
    /// A11 (kg m^2).
    pub a11: R,
    /// A12 (kg m^2); the coupling is `A12 cos(phi2 - phi1)`.
    pub a12: R,
    /// A22 (kg m^2).
    pub a22: R,
    /// K1 (kg m).
    pub k1: R,
    /// K2 (kg m).
    pub k2: R,
}

impl Coeffs<f64> {
    /// The same coefficients in every lane.
    #[inline(always)]
    pub fn splat<R: Real>(&self) -> Coeffs<R> {
        Coeffs {
            a11: R::splat(self.a11),
            a12: R::splat(self.a12),
            a22: R::splat(self.a22),
            k1: R::splat(self.k1),
            k2: R::splat(self.k2),
        }
    }
}
