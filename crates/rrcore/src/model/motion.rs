//! Joint motion: the paper's cycloidal law, eqs. (1)-(2), the point-to-point laws of
//! docs/theory.md §14 (normalized cam profiles, [`Profile`]), and explicit joint states.

use crate::checks::law_shape;
use crate::error::Result;
use crate::lanes::real::Real;
pub use crate::model::profile::{PointToPoint, Profile, DEFAULT_ACCEL_FRACTION};
pub use crate::model::spline::Spline;
use crate::model::state::State;
use std::f64::consts::PI;

/// `phi_i(t) = phi_i0 + A_i omega0/(2 pi) (t - sin(omega0 t)/omega0)`: each bar goes from its
/// start angle `phi_i0` by `A_i` over `T = 2 pi / omega0`, at rest at both ends (and, as the
/// paper's formula does, keeps going past one period).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycloidal {
    /// Amplitude of OA (rad).
    pub a1: f64,
    /// Amplitude of AB (rad).
    pub a2: f64,
    /// Angular frequency omega0 (rad/s).
    pub omega0: f64,
    /// Start angle of OA (rad).
    pub phi10: f64,
    /// Start angle of AB (rad).
    pub phi20: f64,
}

impl Cycloidal {
    /// Checks amplitudes are finite and `omega0 > 0`.
    pub fn validate(&self) -> Result<()> {
        law_shape(
            [self.a1, self.a2, self.phi10, self.phi20],
            ("omega0", self.omega0),
        )
    }

    /// Duration of the motion, `2 pi / omega0`.
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega0
    }

    /// The state at time `t`; one `sin_cos` serves both bars.
    #[inline(always)]
    pub fn state<R: Real>(&self, t: R) -> State<R> {
        self.state_from(t, (R::splat(self.omega0) * t).sin_cos())
    }

    /// [`Cycloidal::state`] with `(sin omega0 t, cos omega0 t)` given (shared by laws of one `omega0`).
    #[inline(always)]
    pub fn state_from<R: Real>(&self, t: R, sc: (R, R)) -> State<R> {
        let c = R::splat;
        cycloidal_state(
            [c(self.phi10), c(self.phi20)],
            [
                c(self.a1 * self.omega0 / (2.0 * PI)),
                c(self.a2 * self.omega0 / (2.0 * PI)),
            ],
            c(self.omega0),
            c(1.0 / self.omega0),
            t,
            sc,
        )
    }

    /// The law's parameters in a scalar type (for a derivative pass).
    pub fn params<R: Real>(&self) -> CycloidalParams<R> {
        let c = R::splat;
        CycloidalParams {
            a1: c(self.a1),
            a2: c(self.a2),
            omega0: c(self.omega0),
            phi10: c(self.phi10),
            phi20: c(self.phi20),
        }
    }
}

/// The cycloidal law's parameters in a scalar type `R` (a derivative pass seeds them as dual
/// numbers); fields as in [`Cycloidal`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycloidalParams<R> {
    /// Amplitude of OA (rad).
    pub a1: R,
    /// Amplitude of AB (rad).
    pub a2: R,
    /// Angular frequency omega0 (rad/s).
    pub omega0: R,
    /// Start angle of OA (rad).
    pub phi10: R,
    /// Start angle of AB (rad).
    pub phi20: R,
}

impl<R: Real> CycloidalParams<R> {
    /// The state at time `t`, by the same arithmetic as [`Cycloidal::state`].
    #[inline(always)]
    pub fn state(&self, t: R) -> State<R> {
        let two_pi = R::splat(2.0 * PI);
        cycloidal_state(
            [self.phi10, self.phi20],
            [
                self.a1 * self.omega0 / two_pi,
                self.a2 * self.omega0 / two_pi,
            ],
            self.omega0,
            R::splat(1.0) / self.omega0,
            t,
            (self.omega0 * t).sin_cos(),
        )
    }
}

/// The cycloidal law from `phi_i0`, `g_i = A_i omega0/(2 pi)`, `omega0` and `1/omega0`, with
/// `(sin omega0 t, cos omega0 t)` given: the one body of the law's arithmetic.
#[inline(always)]
fn cycloidal_state<R: Real>(
    phi0: [R; 2],
    [g1, g2]: [R; 2],
    omega0: R,
    inv_omega0: R,
    t: R,
    (s, c): (R, R),
) -> State<R> {
    let u = t - s * inv_omega0; // phi_i = A_i omega0/(2 pi) u
    let v = R::splat(1.0) - c; // phi_i' = A_i omega0/(2 pi) v
    State {
        phi1: phi0[0] + g1 * u,
        phi2: phi0[1] + g2 * u,
        dphi1: g1 * v,
        dphi2: g2 * v,
        ddphi1: g1 * omega0 * s,
        ddphi2: g2 * omega0 * s,
    }
}

/// A motion law of one design: the paper's cycloidal law or a point-to-point move.
// A spline's coefficients are held inline (a few hundred bytes) so that a law stays a plain
// `Copy` value; laws are read per design, by reference in the integrators, never per sample.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// The paper's law (1)-(2), with a start pose.
    Cycloidal(Cycloidal),
    /// A point-to-point move along a normalized profile (docs/theory.md §14).
    PointToPoint(PointToPoint),
    /// A spline move (docs/theory.md §20).
    Spline(Spline),
}

impl Law {
    /// Checks the law's parameters.
    pub fn validate(&self) -> Result<()> {
        match self {
            Law::Cycloidal(l) => l.validate(),
            Law::PointToPoint(l) => l.validate(),
            Law::Spline(l) => l.validate(),
        }
    }

    /// The state at time `t`.
    #[inline(always)]
    pub fn state<R: Real>(&self, t: R) -> State<R> {
        match self {
            Law::Cycloidal(l) => l.state(t),
            Law::PointToPoint(l) => l.state(t),
            Law::Spline(l) => l.state(t),
        }
    }

    /// The parameters by public name (for the hint of an error).
    pub fn params(&self) -> Vec<(&'static str, f64)> {
        // Every law has amplitudes and start angles; the third parameter is its clock.
        let (a1, a2, clock, phi10, phi20) = match self {
            Law::Cycloidal(l) => (l.a1, l.a2, ("omega0", l.omega0), l.phi10, l.phi20),
            Law::PointToPoint(l) => (l.a1, l.a2, ("duration", l.duration), l.phi10, l.phi20),
            Law::Spline(l) => (l.a1, l.a2, ("duration", l.duration), l.phi10, l.phi20),
        };
        vec![
            ("A1", a1),
            ("A2", a2),
            clock,
            ("phi10", phi10),
            ("phi20", phi20),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn law_goes_from_rest_to_rest() {
        let law = Cycloidal {
            a1: 1.0,
            a2: 2.0,
            omega0: 3.0,
            phi10: 0.0,
            phi20: 0.0,
        };
        let s0 = law.state(0.0);
        assert_eq!((s0.phi1, s0.dphi1, s0.ddphi2), (0.0, 0.0, 0.0));
        let s1 = law.state(law.period());
        assert!((s1.phi1 - 1.0).abs() < 1e-15 && (s1.phi2 - 2.0).abs() < 1e-15);
        assert!(s1.dphi1.abs() < 1e-15 && s1.dphi2.abs() < 1e-15);
    }

    #[test]
    fn rates_and_accelerations_are_derivatives() {
        // Central differences of the law itself: an independent check of the closed forms.
        let law = Cycloidal {
            a1: 0.7,
            a2: -1.3,
            omega0: 2.5,
            phi10: 0.4,
            phi20: -2.0,
        };
        let h = 1e-5;
        for &t in &[0.1, 0.9, 1.7, 2.3] {
            let (a, b, m) = (law.state(t - h), law.state(t + h), law.state(t));
            assert!(((b.phi1 - a.phi1) / (2.0 * h) - m.dphi1).abs() < 1e-9);
            assert!(((b.dphi2 - a.dphi2) / (2.0 * h) - m.ddphi2).abs() < 1e-8);
        }
    }
}
