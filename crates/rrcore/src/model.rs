//! Parameters of one design: the arm's bars and the platform it stands on.

use crate::error::{Error, Result};
use crate::real::Real;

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

    /// The inertia coefficients of the equations of motion (the payload is a point mass at
    /// distance `l2` from A: it adds `mp l1^2`, `mp l2^2`, `mp l1 l2`, `mp l1`, `mp l2`).
    #[inline(always)]
    pub fn coeffs(&self) -> Coeffs<f64> {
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

/// The platform: a rate about an axis normal to the plane, hinge O at `radius` from the axis
/// on the platform's x axis, uniform field `(gx, gy)` fixed in the platform frame.
///
/// The rate is `omega s(t) + omega_dot t`, with `s = 1` or, when `spin_duration = D > 0`, the
/// cycloidal spin-up `s(t) = tau - sin(2 pi tau)/(2 pi)`, `tau = clamp(t/D, 0, 1)`: from rest to
/// `omega` over `D` with zero acceleration at both ends. With `gradient_mu > 0` the field is
/// the exact central field of a body of that gravitational parameter at distance `radius`
/// (the uniform part `(gx, gy)` plus the gravity gradient, see [`crate::gradient`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Platform {
    /// Rate at t = 0 (rad/s).
    pub omega: f64,
    /// Constant angular acceleration (rad/s^2).
    pub omega_dot: f64,
    /// Distance of O from the rotation axis (m).
    pub radius: f64,
    /// Field along the platform's x axis (m/s^2).
    pub gx: f64,
    /// Field along the platform's y axis (m/s^2).
    pub gy: f64,
    /// Duration of the spin-up from rest to `omega` (s); 0 for a constant rate.
    pub spin_duration: f64,
    /// Gravitational parameter of the central body for the gravity gradient (m^3/s^2); 0
    /// for a uniform field.
    pub gradient_mu: f64,
}

impl Platform {
    /// Checks that every parameter is finite, the radius, spin-up duration and gradient
    /// parameter are not negative, and a gradient has a centre to point to.
    pub fn validate(&self) -> Result<()> {
        finite("omega", self.omega)?;
        finite("omega_dot", self.omega_dot)?;
        non_negative("radius", self.radius)?;
        finite("gravity_x", self.gx)?;
        finite("gravity_y", self.gy)?;
        non_negative("spin_duration", self.spin_duration)?;
        non_negative("gradient_mu", self.gradient_mu)?;
        if self.gradient_mu > 0.0 && self.radius <= 0.0 {
            return Err(Error::parameter(
                "radius",
                self.radius,
                "must be positive with a gravity gradient (the distance from the body's centre)",
            ));
        }
        Ok(())
    }

    /// The platform's rate and acceleration at time `t`.
    #[inline(always)]
    pub fn state_at<R: Real>(&self, t: R) -> PlatformState<R> {
        if self.spin_duration > 0.0 {
            self.state_with::<R, true>(t)
        } else {
            self.state_with::<R, false>(t)
        }
    }

    /// [`Platform::state_at`] with the spin-up decided at compile time (`SPIN` must be
    /// `spin_duration > 0`): vector kernels pick the variant per design, outside their time
    /// loop, so the rare spin-up's `sin_cos` does not weigh on the common case.
    #[inline(always)]
    pub fn state_with<R: Real, const SPIN: bool>(&self, t: R) -> PlatformState<R> {
        let s = R::splat;
        let spin = SPIN.then(|| Spin {
            duration: s(self.spin_duration),
            on: s(1.0),
        });
        let (omega, omega_dot) = (s(self.omega), s(self.omega_dot));
        platform_state(
            omega,
            omega_dot,
            s(self.radius),
            s(self.gx),
            s(self.gy),
            spin,
            t,
        )
    }
}

/// Rate and acceleration during a spin-up.
#[inline(always)]
fn spin_rate<R: Real>(omega: R, omega_dot: R, Spin { duration, on }: Spin<R>, t: R) -> (R, R) {
    let (zero, one) = (R::splat(0.0), R::splat(1.0));
    let two_pi = R::splat(std::f64::consts::TAU);
    let tau = (t / duration).max(zero).min(one);
    let (sn, cs) = (two_pi * tau).sin_cos();
    // Blend so that lanes with `on = 0` get exactly s = 1, s' = 0.
    let s = one + on * ((tau - sn / two_pi) - one);
    let ds = on * ((one - cs) / duration);
    (omega * s + omega_dot * t, omega * ds + omega_dot)
}

/// A spin-up, for [`platform_state`]: its duration (positive in every lane) and `on`, 1 in the
/// lanes that spin up and 0 in those at a constant rate.
#[derive(Debug, Clone, Copy)]
pub struct Spin<R> {
    /// Duration (s).
    pub duration: R,
    /// 1 where the lane spins up, 0 where its rate is constant.
    pub on: R,
}

/// The platform's state at time `t` from its parameters (lanes may hold several platforms):
/// rate `omega s(t) + omega_dot t`, acceleration `omega s'(t) + omega_dot` (see [`Platform`]).
#[inline(always)]
pub fn platform_state<R: Real>(
    omega: R,
    omega_dot: R,
    radius: R,
    gx: R,
    gy: R,
    spin: Option<Spin<R>>,
    t: R,
) -> PlatformState<R> {
    let (w, wd) = match spin {
        None => (omega + omega_dot * t, omega_dot),
        Some(spin) => spin_rate(omega, omega_dot, spin, t),
    };
    PlatformState {
        w,
        wd,
        r: radius,
        gx,
        gy,
    }
}

/// What the dynamics needs of the platform at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformState<R> {
    /// Rate W (rad/s).
    pub w: R,
    /// Angular acceleration W' (rad/s^2).
    pub wd: R,
    /// Hinge distance R from the axis (m).
    pub r: R,
    /// Field, platform x (m/s^2).
    pub gx: R,
    /// Field, platform y (m/s^2).
    pub gy: R,
}

pub(crate) fn finite(name: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::parameter(name, v, "must be finite"))
    }
}

pub(crate) fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(name, v, "must be positive and finite"))
    }
}

pub(crate) fn non_negative(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(name, v, "must be non-negative and finite"))
    }
}

fn centre(name: &str, c: f64, l: f64) -> Result<()> {
    if c.is_finite() && c > 0.0 && c <= l {
        Ok(())
    } else {
        Err(Error::parameter(
            name,
            c,
            "must lie in (0, l]: the centre of mass is on the bar, beyond its hinge",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn homogeneous_coefficients_match_the_paper() {
        // Eqs. (7)-(9): A11 = (m1/3 + m2) l1^2, A22 = m2 l2^2/3, A12 = m2 l1 l2/2.
        let arm = Arm::homogeneous(1.3, 0.7, 2.0, 0.5);
        let k = arm.coeffs();
        assert!((k.a11 - (2.0 / 3.0 + 0.5) * 1.3 * 1.3).abs() < 1e-15);
        assert!((k.a22 - 0.5 * 0.7 * 0.7 / 3.0).abs() < 1e-15);
        assert!((k.a12 - 0.5 * 1.3 * 0.7 / 2.0).abs() < 1e-15);
        assert!((k.k1 - (1.0 + 0.5) * 1.3).abs() < 1e-15);
        assert!((k.k2 - 0.5 * 0.35).abs() < 1e-15);
    }

    #[test]
    fn validation_names_the_parameter() {
        let mut arm = Arm::homogeneous(1.0, 1.0, 1.0, 1.0);
        arm.m2 = -1.0;
        let e = arm.validate().unwrap_err();
        assert!(e.to_string().starts_with("m2 = -1"), "{e}");
        arm.m2 = 1.0;
        arm.c1 = 1.5;
        assert!(arm
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("c1 = 1.5"));
        let p = Platform {
            radius: f64::NAN,
            ..Platform::default()
        };
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("radius = NaN"));
    }
}
