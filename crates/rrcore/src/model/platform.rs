//! The platform the arm stands on: its rate law (constant, constant acceleration, cycloidal
//! spin-up), the hinge's distance from the axis, the uniform field and the central field's
//! parameter; the presets built from physical constants ([`Platform::station`]).

use crate::checks::{finite, non_negative};
use crate::error::{Error, Result};
use crate::lanes::real::Real;

/// The platform: a rate about an axis normal to the plane, hinge O at `radius` from the axis
/// on the platform's x axis, uniform field `(gx, gy)` fixed in the platform frame.
///
/// The rate is `omega s(t) + omega_dot t`, with `s = 1` or, when `spin_duration = D > 0`, the
/// cycloidal spin-up `s(t) = tau - sin(2 pi tau)/(2 pi)`, `tau = clamp(t/D, 0, 1)`: from rest to
/// `omega` over `D` with zero acceleration at both ends. With `central_mu > 0` the field is
/// the exact central field of a body of that gravitational parameter at distance `radius`
/// (the uniform part `(gx, gy)` plus the gravity gradient, see
/// [`crate::algorithm::central_field`]).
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
    pub central_mu: f64,
    /// The platform's own moment of inertia about its rotation axis (kg m^2), default 0: the
    /// drive's torque `M0` of the loads includes `inertia * W'` (docs/theory.md §12), and a
    /// free platform (docs/theory.md §13) needs it positive.
    pub inertia: f64,
}

/// Gravitational parameter of the Earth (m^3/s^2), the default of [`Platform::station`].
pub const MU_EARTH: f64 = 3.986004418e14;

/// Mean radius of the Earth (m), the default of [`Platform::station`].
pub const EARTH_RADIUS: f64 = 6371e3;

/// The field a [`Platform::station`] carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StationField {
    /// The paper's uniform field `g_h = mu / r^2` toward the Earth (gradient neglected).
    Uniform,
    /// The exact central field `-mu r/|r|^3` on every element of each bar.
    Central,
}

impl Platform {
    /// A station in circular orbit at `altitude` (m) above the Earth ([`MU_EARTH`],
    /// [`EARTH_RADIUS`]): hinge at the orbit radius `r`, orbital rate `sqrt(mu / r^3)`,
    /// field `(-mu / r^2, 0)` toward the Earth, and with [`StationField::Central`] the gravity
    /// gradient (docs/theory.md §4.6). The same constants as the Python `Platform.station`.
    pub fn station(altitude: f64, field: StationField) -> Self {
        Self::orbit(MU_EARTH, EARTH_RADIUS + altitude, field)
    }

    /// A station in circular orbit of radius `r` (m) about a body of gravitational parameter
    /// `mu` (m^3/s^2); see [`Platform::station`].
    pub fn orbit(mu: f64, r: f64, field: StationField) -> Self {
        Platform {
            omega: (mu / (r * r * r)).sqrt(),
            radius: r,
            gx: -mu / (r * r),
            central_mu: if field == StationField::Central {
                mu
            } else {
                0.0
            },
            ..Platform::default()
        }
    }

    /// Checks that every parameter is finite, the radius, spin-up duration and gradient
    /// parameter are not negative, and a gradient has a centre to point to.
    pub fn validate(&self) -> Result<()> {
        finite("omega", self.omega)?;
        finite("omega_dot", self.omega_dot)?;
        non_negative("radius", self.radius)?;
        finite("gravity_x", self.gx)?;
        finite("gravity_y", self.gy)?;
        non_negative("spin_duration", self.spin_duration)?;
        non_negative("central_mu", self.central_mu)?;
        non_negative("inertia", self.inertia)?;
        if self.central_mu > 0.0 && self.radius <= 0.0 {
            return Err(Error::parameter(
                "radius",
                self.radius,
                "must be positive with a gravity gradient (the distance from the body's centre)",
            ));
        }
        Ok(())
    }

    /// The platform's angle `theta(t)` with `theta(0) = 0` and `theta' = W` (docs/theory.md
    /// §4.3): `omega t + omega_dot t^2 / 2`, or through a spin-up
    /// `omega [D (tau^2/2 - (1 - cos 2 pi tau)/(4 pi^2)) + max(t - D, 0)] + omega_dot t^2 / 2`.
    /// The dynamics never needs it; the inertial kinematics does.
    pub fn angle_at(&self, t: f64) -> f64 {
        let turn = if self.spin_duration > 0.0 {
            let d = self.spin_duration;
            let tau = (t / d).clamp(0.0, 1.0);
            let two_pi = std::f64::consts::TAU;
            d * (0.5 * tau * tau - (1.0 - (two_pi * tau).cos()) / (two_pi * two_pi))
                + (t - d).max(0.0)
        } else {
            t
        };
        self.omega * turn + 0.5 * self.omega_dot * t * t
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
