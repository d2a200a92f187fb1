//! Drive trains: a gearbox and a motor at each joint (docs/theory.md §15).
//!
//! Motor 1's stator is on the platform at O, motor 2's on OA at A. `gear` n is motor turns per
//! joint turn, so the rotors turn relative to their stators at `w1 = n1 phi1'` and
//! `w2 = n2 (phi2' - phi1')`. Each rotor's spin inertia enters the Lagrangian with its
//! absolute rate (`W + n1 phi1'`, `W + phi1' + n2 (phi2' - phi1')`), which gives more than the
//! usual reflected inertia `n^2 J` on the diagonal: cross terms and terms in `W'`.

use crate::checks::{non_negative, positive};
use crate::error::{Error, Result};
use nalgebra::Matrix2;

use super::drive_terms::{DriveTerms, DrivesTerms, RotorForces};

/// One joint's drive: gear ratio, rotor inertia, friction, efficiency and the motor's limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Motor turns per joint turn (> 0).
    pub gear: f64,
    /// The rotor's spin inertia about its axis, motor side (kg m^2).
    pub rotor_inertia: f64,
    /// Viscous friction at the motor, N m s/rad (motor side).
    pub viscous: f64,
    /// Coulomb friction at the motor, N m (motor side).
    pub coulomb: f64,
    /// The gearbox's efficiency, in (0, 1].
    pub efficiency: f64,
    /// Peak motor torque, N m (> 0, may be infinite).
    pub torque_max: f64,
    /// Peak rotor speed relative to the stator, rad/s (> 0, may be infinite).
    pub speed_max: f64,
    /// RMS motor torque, N m (> 0, may be infinite).
    pub torque_rms_max: f64,
}

impl Default for Drive {
    /// A direct, ideal drive: gear 1, no rotor inertia, no friction, efficiency 1, no limits.
    fn default() -> Self {
        Drive {
            gear: 1.0,
            rotor_inertia: 0.0,
            viscous: 0.0,
            coulomb: 0.0,
            efficiency: 1.0,
            torque_max: f64::INFINITY,
            speed_max: f64::INFINITY,
            torque_rms_max: f64::INFINITY,
        }
    }
}

fn limit(name: &str, v: f64) -> Result<()> {
    // A limit may be infinite (no limit), never zero, negative or NaN.
    if v > 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(
            name,
            v,
            "must be positive (inf: no limit)",
        ))
    }
}

/// The names of one joint's drive parameters in messages, columns and the parameter table:
/// the parameter's name followed by the joint's number (`gear1`, `rotor_inertia2`, ...).
pub const DRIVE_FIELDS: [&str; 8] = [
    "gear",
    "rotor_inertia",
    "viscous",
    "coulomb",
    "efficiency",
    "torque_max",
    "speed_max",
    "torque_rms_max",
];

impl Drive {
    /// Checks every parameter of the drive at joint `joint` (1 or 2; the error names e.g.
    /// `gear2`).
    pub fn validate(&self, joint: usize) -> Result<()> {
        let name = |f: &str| format!("{f}{joint}");
        positive(&name("gear"), self.gear)?;
        non_negative(&name("rotor_inertia"), self.rotor_inertia)?;
        non_negative(&name("viscous"), self.viscous)?;
        non_negative(&name("coulomb"), self.coulomb)?;
        let e = self.efficiency;
        if !(e.is_finite() && e > 0.0 && e <= 1.0) {
            return Err(Error::parameter(
                &name("efficiency"),
                e,
                "must lie in (0, 1]",
            ));
        }
        limit(&name("torque_max"), self.torque_max)?;
        limit(&name("speed_max"), self.speed_max)?;
        limit(&name("torque_rms_max"), self.torque_rms_max)
    }

    /// The motor-side torque for the ideal motor torque `x = M / n` at rotor speed `w`:
    /// `g(x) + viscous w + coulomb sign(w)`, `g(x) = x / efficiency` when the motor delivers
    /// power (`x w > 0`), `x efficiency` otherwise (docs/theory.md §15.4; the arithmetic is
    /// [`DriveTerms::motor_torque`]'s).
    #[inline]
    pub fn motor_torque(&self, x: f64, w: f64) -> f64 {
        self.terms().motor_torque(x, w)
    }

    /// The parameters that enter the torques, for the generic arithmetic.
    #[inline]
    pub fn terms(&self) -> DriveTerms<f64> {
        DriveTerms {
            gear: self.gear,
            rotor_inertia: self.rotor_inertia,
            viscous: self.viscous,
            coulomb: self.coulomb,
            efficiency: self.efficiency,
        }
    }
}

impl Drive {
    /// [`Drive::motor_torque`] in the limit of an infinitely slow move whose rotor turns in
    /// the direction of `w` (docs/theory.md §15.7): the viscous term vanishes, Coulomb
    /// friction and the efficiency's branch keep the direction's sign (at `w = 0`, a rotor at
    /// rest, they are those of [`Drive::motor_torque`]).
    #[inline]
    pub fn motor_torque_at_rest(&self, x: f64, w: f64) -> f64 {
        let dir = if w > 0.0 {
            1.0
        } else if w < 0.0 {
            -1.0
        } else {
            0.0
        };
        let g = if self.efficiency == 1.0 {
            x
        } else if x * dir > 0.0 {
            x / self.efficiency
        } else {
            x * self.efficiency
        };
        g + self.coulomb * dir
    }
}

/// The two drives of an arm.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drives {
    /// The drive at O (platform on OA).
    pub d1: Drive,
    /// The drive at A (OA on AB).
    pub d2: Drive,
}

impl Drives {
    /// Checks both drives.
    pub fn validate(&self) -> Result<()> {
        self.d1.validate(1)?;
        self.d2.validate(2)
    }

    /// Both drives' parameters that enter the torques, for the generic arithmetic
    /// ([`DrivesTerms`], written once for `f64` and the derivatives' dual numbers).
    #[inline]
    pub fn terms(&self) -> DrivesTerms<f64> {
        DrivesTerms {
            d1: self.d1.terms(),
            d2: self.d2.terms(),
        }
    }

    /// The rotors' mass matrix in the absolute angles (docs/theory.md §15.2):
    /// `[[J1 n1^2 + J2 (1 - n2)^2, J2 n2 (1 - n2)], [J2 n2 (1 - n2), J2 n2^2]]`.
    pub fn mass_matrix(&self) -> Matrix2<f64> {
        let [m11, m12, m22] = self.terms().mass_matrix();
        Matrix2::new(m11, m12, m12, m22)
    }

    /// The coefficients of `W'` in the rotors' generalized forces:
    /// `(J1 n1 + J2 (1 - n2), J2 n2)`.
    pub fn euler_coefficients(&self) -> [f64; 2] {
        self.terms().euler_coefficients()
    }

    /// The rotors' generalized forces at accelerations `(ddphi1, ddphi2)` and platform
    /// acceleration `wd` (they do not depend on the angles, the rates or `W`).
    pub fn forces(&self, ddphi1: f64, ddphi2: f64, wd: f64) -> RotorForces {
        self.terms().forces(ddphi1, ddphi2, wd)
    }

    /// The rate of the rotors' spin angular momentum, `J1 Omega1' + J2 Omega2'`, split as
    /// `[part in the bars' accelerations, part in W']` (docs/theory.md §15.8).
    pub fn spin_rates(&self, ddphi1: f64, ddphi2: f64, wd: f64) -> [f64; 2] {
        self.terms().spin_rates(ddphi1, ddphi2, wd)
    }

    /// The rotors' speeds relative to their stators, `(n1 phi1', n2 (phi2' - phi1'))`.
    #[inline]
    pub fn rotor_speeds(&self, dphi1: f64, dphi2: f64) -> [f64; 2] {
        self.terms().rotor_speeds(dphi1, dphi2)
    }

    /// The motor-side torques `(tau1, tau2)` for joint torques `(m1, m2)` at rotor speeds `w`.
    pub fn motor_torques(&self, m1: f64, m2: f64, w: [f64; 2]) -> [f64; 2] {
        self.terms().motor_torques(m1, m2, w)
    }

    /// The rotors' kinetic energy with their absolute rates (docs/theory.md §15.5).
    pub fn kinetic_energy(&self, w: f64, dphi1: f64, dphi2: f64) -> f64 {
        let r1 = w + self.d1.gear * dphi1;
        let r2 = w + dphi1 + self.d2.gear * (dphi2 - dphi1);
        0.5 * (self.d1.rotor_inertia * r1 * r1 + self.d2.rotor_inertia * r2 * r2)
    }

    /// The rotors' share of the Jacobi integral `h = sum q' dL/dq' - L` at platform rate `w`:
    /// `1/2 (q'^T Mr q') - 1/2 (J1 + J2) W^2` (the terms linear in the rates cancel).
    pub fn jacobi(&self, w: f64, dphi1: f64, dphi2: f64) -> f64 {
        let m = self.mass_matrix();
        let quad =
            m[(0, 0)] * dphi1 * dphi1 + 2.0 * m[(0, 1)] * dphi1 * dphi2 + m[(1, 1)] * dphi2 * dphi2;
        0.5 * quad - 0.5 * (self.d1.rotor_inertia + self.d2.rotor_inertia) * w * w
    }

    /// Whether the rotors change the dynamics (some rotor inertia is non-zero).
    pub fn has_inertia(&self) -> bool {
        self.d1.rotor_inertia != 0.0 || self.d2.rotor_inertia != 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drives() -> Drives {
        Drives {
            d1: Drive {
                gear: 50.0,
                rotor_inertia: 2e-5,
                ..Drive::default()
            },
            d2: Drive {
                gear: 30.0,
                rotor_inertia: 1e-5,
                ..Drive::default()
            },
        }
    }

    #[test]
    fn forces_are_the_derivative_of_the_kinetic_energy() {
        // d/dt dT/dphi' by central differences of T along a motion with constant
        // accelerations (T has no angle dependence, so Q = d/dt dT/dphi').
        let d = drives();
        let (a1, a2, wd) = (0.7, -1.3, 0.4);
        let (v1, v2, w) = (0.2, 0.5, 1.1);
        let h = 1e-6;
        let p = |t: f64, i: usize| {
            let (r1, r2, rw) = (v1 + a1 * t, v2 + a2 * t, w + wd * t);
            let e = 1e-4;
            let (u1, u2) = if i == 0 { (e, 0.0) } else { (0.0, e) };
            (d.kinetic_energy(rw, r1 + u1, r2 + u2) - d.kinetic_energy(rw, r1 - u1, r2 - u2))
                / (2.0 * e)
        };
        let f = d.forces(a1, a2, wd);
        for i in 0..2 {
            let q = (p(h, i) - p(-h, i)) / (2.0 * h);
            let got = f.relative[i] + f.euler[i];
            assert!(
                (q - got).abs() < 1e-6 * got.abs().max(1e-3),
                "{i}: {q} {got}"
            );
        }
    }

    #[test]
    fn ideal_drive_divides_by_the_gear() {
        let d = drives();
        let w = d.rotor_speeds(0.3, -0.2);
        let t = d.motor_torques(5.0, -2.0, w);
        assert_eq!(t, [5.0 / 50.0, -2.0 / 30.0]);
    }

    #[test]
    fn efficiency_and_friction() {
        let d = Drive {
            gear: 10.0,
            efficiency: 0.8,
            viscous: 0.01,
            coulomb: 0.05,
            ..Drive::default()
        };
        // Motoring: x w > 0, the motor supplies the losses.
        assert!((d.motor_torque(1.0, 2.0) - (1.0 / 0.8 + 0.02 + 0.05)).abs() < 1e-15);
        // Braking: the load drives the motor.
        assert!((d.motor_torque(1.0, -2.0) - (0.8 - 0.02 - 0.05)).abs() < 1e-15);
        assert!((d.motor_torque(1.0, 0.0) - 0.8).abs() < 1e-15);
    }

    #[test]
    fn bad_parameters_are_named() {
        // One bad value at a time on valid drives, and the start of its message.
        let spoilt = |spoil: fn(&mut Drives)| {
            let mut d = Drives::default();
            spoil(&mut d);
            d
        };
        let cases = [
            (spoilt(|d| d.d2.gear = 0.0), "gear2 = 0"),
            (spoilt(|d| d.d1.efficiency = 1.5), "efficiency1 = 1.5"),
            (spoilt(|d| d.d1.torque_max = f64::NAN), "torque_max1 = NaN"),
            (spoilt(|d| d.d1.rotor_inertia = -1.0), "rotor_inertia1 = -1"),
        ];
        for (d, message) in cases {
            let e = d.validate().unwrap_err().to_string();
            assert!(e.starts_with(message), "{e}");
        }
        assert!(Drives::default().validate().is_ok());
    }
}
