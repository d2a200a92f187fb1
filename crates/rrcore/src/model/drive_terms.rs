//! The drive trains' arithmetic over a scalar type (docs/theory.md §15, §18.2): the one place
//! the rotors' forces, speeds and the motor-side torques are written. [`crate::model::Drives`]
//! runs it on `f64`; the derivative pass on dual numbers seeded by the drive parameters.

use crate::lanes::real::Real;

/// One joint's drive parameters that enter the torques.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveTerms<R> {
    /// Motor turns per joint turn.
    pub gear: R,
    /// The rotor's spin inertia (kg m^2).
    pub rotor_inertia: R,
    /// Viscous friction at the motor (N m s/rad).
    pub viscous: R,
    /// Coulomb friction at the motor (N m).
    pub coulomb: R,
    /// The gearbox's efficiency.
    pub efficiency: R,
}

/// Both joints' [`DriveTerms`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivesTerms<R> {
    /// The drive at O.
    pub d1: DriveTerms<R>,
    /// The drive at A.
    pub d2: DriveTerms<R>,
}

/// The rotors' generalized forces split as the platform frame's terms: `relative` is the
/// mass-matrix part (in the bars' accelerations), `euler` the part in `W'`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorForces<R = f64> {
    /// `Mr phi''` (Q1, Q2), N m.
    pub relative: [R; 2],
    /// `W' br` (Q1, Q2), N m.
    pub euler: [R; 2],
}

impl<R: Real> RotorForces<R> {
    /// The same forces as joint torques: `M1 = Q1 + Q2`, `M2 = Q2` (eq. (5)), each part.
    #[inline(always)]
    pub fn joint_torques(&self) -> RotorForces<R> {
        let (r, e) = (self.relative, self.euler);
        RotorForces {
            relative: [r[0] + r[1], r[1]],
            euler: [e[0] + e[1], e[1]],
        }
    }
}

/// `1.0` when `v > 0`, `-1.0` when `v < 0`, else `0.0` (NaN too), as a constant of `R`.
#[inline(always)]
fn sign<R: Real>(v: R) -> R {
    let (zero, one) = (R::splat(0.0), R::splat(1.0));
    (-v).select_lt(0.0, one, v.select_lt(0.0, -one, zero))
}

impl<R: Real> DriveTerms<R> {
    /// The motor-side torque for the ideal motor torque `x = M / n` at rotor speed `w`:
    /// `g(x) + viscous w + coulomb sign(w)`, `g(x) = x / efficiency` when the motor delivers
    /// power (`x w > 0`), `x efficiency` otherwise (docs/theory.md §15.4). At efficiency 1
    /// both branches are `x` exactly.
    #[inline(always)]
    pub fn motor_torque(&self, x: R, w: R) -> R {
        let g = (-(x * w)).select_lt(0.0, x / self.efficiency, x * self.efficiency);
        g + self.viscous * w + self.coulomb * sign(w)
    }
}

impl<R: Real> DrivesTerms<R> {
    /// `b = 1 - n2`: the share of OA's rate in rotor 2's absolute rate beyond `W`.
    #[inline(always)]
    fn b(&self) -> R {
        R::splat(1.0) - self.d2.gear
    }

    /// The rotors' mass matrix in the absolute angles (docs/theory.md §15.2) as
    /// `[M11, M12, M22]`: `[J1 n1^2 + J2 (1 - n2)^2, J2 n2 (1 - n2), J2 n2^2]`.
    #[inline(always)]
    pub fn mass_matrix(&self) -> [R; 3] {
        let (j1, n1) = (self.d1.rotor_inertia, self.d1.gear);
        let (j2, n2) = (self.d2.rotor_inertia, self.d2.gear);
        let b = self.b();
        [j1 * n1 * n1 + j2 * b * b, j2 * n2 * b, j2 * n2 * n2]
    }

    /// The coefficients of `W'` in the rotors' generalized forces:
    /// `(J1 n1 + J2 (1 - n2), J2 n2)`.
    #[inline(always)]
    pub fn euler_coefficients(&self) -> [R; 2] {
        let (j1, n1) = (self.d1.rotor_inertia, self.d1.gear);
        let (j2, n2) = (self.d2.rotor_inertia, self.d2.gear);
        [j1 * n1 + j2 * self.b(), j2 * n2]
    }

    /// The rotors' generalized forces at accelerations `(ddphi1, ddphi2)` and platform
    /// acceleration `wd` (they do not depend on the angles, the rates or `W`).
    #[inline(always)]
    pub fn forces(&self, ddphi1: R, ddphi2: R, wd: R) -> RotorForces<R> {
        let [m11, m12, m22] = self.mass_matrix();
        let e = self.euler_coefficients();
        RotorForces {
            relative: [m11 * ddphi1 + m12 * ddphi2, m12 * ddphi1 + m22 * ddphi2],
            euler: [e[0] * wd, e[1] * wd],
        }
    }

    /// The rate of the rotors' spin angular momentum, `J1 Omega1' + J2 Omega2'`, split as
    /// `[part in the bars' accelerations, part in W']` (docs/theory.md §15.8).
    #[inline(always)]
    pub fn spin_rates(&self, ddphi1: R, ddphi2: R, wd: R) -> [R; 2] {
        let (j1, n1) = (self.d1.rotor_inertia, self.d1.gear);
        let (j2, n2) = (self.d2.rotor_inertia, self.d2.gear);
        [
            j1 * n1 * ddphi1 + j2 * (self.b() * ddphi1 + n2 * ddphi2),
            (j1 + j2) * wd,
        ]
    }

    /// The rotors' speeds relative to their stators, `(n1 phi1', n2 (phi2' - phi1'))`.
    #[inline(always)]
    pub fn rotor_speeds(&self, dphi1: R, dphi2: R) -> [R; 2] {
        [self.d1.gear * dphi1, self.d2.gear * (dphi2 - dphi1)]
    }

    /// The motor-side torques `(tau1, tau2)` for joint torques `(m1, m2)` at rotor speeds `w`.
    #[inline(always)]
    pub fn motor_torques(&self, m1: R, m2: R, w: [R; 2]) -> [R; 2] {
        [
            self.d1.motor_torque(m1 / self.d1.gear, w[0]),
            self.d2.motor_torque(m2 / self.d2.gear, w[1]),
        ]
    }
}
