//! Joint motion: the paper's cycloidal law, eqs. (1)-(2), and explicit joint states.

use crate::columns::{finite, positive};
use crate::error::Result;
use crate::lanes::real::Real;
use std::f64::consts::PI;

/// Angles, rates and accelerations of both bars at one instant (absolute angles, from the
/// platform's x axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<R> {
    /// Angle of OA (rad).
    pub phi1: R,
    /// Angle of AB (rad).
    pub phi2: R,
    /// Rate of OA (rad/s).
    pub dphi1: R,
    /// Rate of AB (rad/s).
    pub dphi2: R,
    /// Acceleration of OA (rad/s^2).
    pub ddphi1: R,
    /// Acceleration of AB (rad/s^2).
    pub ddphi2: R,
}

/// `phi_i(t) = A_i omega0/(2 pi) (t - sin(omega0 t)/omega0)`: each bar goes from 0 to `A_i` over
/// `T = 2 pi / omega0`, at rest at both ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycloidal {
    /// Amplitude of OA (rad).
    pub a1: f64,
    /// Amplitude of AB (rad).
    pub a2: f64,
    /// Angular frequency omega0 (rad/s).
    pub omega0: f64,
}

impl Cycloidal {
    /// Checks amplitudes are finite and `omega0 > 0`.
    pub fn validate(&self) -> Result<()> {
        finite("A1", self.a1)?;
        finite("A2", self.a2)?;
        positive("omega0", self.omega0)?;
        Ok(())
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
    pub fn state_from<R: Real>(&self, t: R, (s, c): (R, R)) -> State<R> {
        let omega0 = R::splat(self.omega0);
        let u = t - s * R::splat(1.0 / self.omega0); // phi_i = A_i omega0/(2 pi) u
        let v = R::splat(1.0) - c; // phi_i' = A_i omega0/(2 pi) v
        let g1 = R::splat(self.a1 * self.omega0 / (2.0 * PI));
        let g2 = R::splat(self.a2 * self.omega0 / (2.0 * PI));
        State {
            phi1: g1 * u,
            phi2: g2 * u,
            dphi1: g1 * v,
            dphi2: g2 * v,
            ddphi1: g1 * omega0 * s,
            ddphi2: g2 * omega0 * s,
        }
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
        };
        let h = 1e-5;
        for &t in &[0.1, 0.9, 1.7, 2.3] {
            let (a, b, m) = (law.state(t - h), law.state(t + h), law.state(t));
            assert!(((b.phi1 - a.phi1) / (2.0 * h) - m.dphi1).abs() < 1e-9);
            assert!(((b.dphi2 - a.dphi2) / (2.0 * h) - m.ddphi2).abs() < 1e-8);
        }
    }
}
