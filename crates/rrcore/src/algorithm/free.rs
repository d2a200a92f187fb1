//! A free platform (docs/theory.md §13): its rate is a state, set by the arm's reaction, a
//! platform torque and a uniform field fixed in inertial space. Three coordinates, the
//! platform angle `theta` and the bar angles `phi1`, `phi2` (absolute from the platform's x
//! axis, as everywhere); one design at a time, in `f64`.
//!
//! The arm's two rows of the equations of motion are the inertial closed form of §6.3 with the
//! platform's instantaneous rate `W` and acceleration `W'` (it is linear in `W'`, whose
//! coefficients are the couplings `b1`, `b2` below); the platform's row is the balance of the
//! total angular momentum about the axis, `d/dt (J W + b1 phi1' + b2 phi2') = tau + tau_g`.

use crate::algorithm::inverse::{inertial, Torques, Trig};
use crate::model::{Arm, Coeffs, Platform, PlatformState, State};

/// What the three-coordinate equations need of one design: the arm's coefficients and mass,
/// the platform's inertia, the hinge offset and the field (inertial, given in the platform's
/// axes at `theta = 0`).
#[derive(Debug, Clone, Copy)]
pub struct FreeModel {
    /// The arm's coefficients (docs/theory.md §3.1).
    pub k: Coeffs<f64>,
    /// The arm's total mass `m1 + m2 + payload` (kg).
    pub mass: f64,
    /// The platform's own inertia about its axis (kg m^2).
    pub ip: f64,
    /// Distance of O from the axis (m).
    pub r: f64,
    /// The field in the platform's axes at `theta = 0` (m/s^2); fixed in inertial space.
    pub g0: [f64; 2],
}

/// The platform row of the 3x3 mass matrix at one configuration: `[J, b1, b2]` with `J` the
/// platform's inertia plus the arm's polar inertia about the axis.
#[derive(Debug, Clone, Copy)]
struct Row {
    j: f64,
    b1: f64,
    b2: f64,
}

impl FreeModel {
    /// The model of `arm` on the free platform `p` (its `inertia`, `radius`, `gx`, `gy`).
    pub fn new(arm: &Arm, p: &Platform) -> Self {
        FreeModel {
            k: arm.coeffs(),
            mass: arm.m1 + arm.m2 + arm.payload,
            ip: p.inertia,
            r: p.radius,
            g0: [p.gx, p.gy],
        }
    }

    /// The field in the platform's axes when the platform has turned by `theta`.
    #[inline(always)]
    pub fn field(&self, theta: f64) -> [f64; 2] {
        let (s, c) = theta.sin_cos();
        [
            self.g0[0] * c + self.g0[1] * s,
            -self.g0[0] * s + self.g0[1] * c,
        ]
    }

    #[inline(always)]
    fn row(&self, tr: &Trig<f64>) -> Row {
        let k = &self.k;
        let a12c = k.a12 * tr.c;
        let (rk1, rk2) = (self.r * k.k1 * tr.c1, self.r * k.k2 * tr.c2);
        Row {
            j: self.ip
                + k.a11
                + k.a22
                + 2.0 * a12c
                + 2.0 * (rk1 + rk2)
                + self.mass * self.r * self.r,
            b1: k.a11 + a12c + rk1,
            b2: a12c + k.a22 + rk2,
        }
    }

    /// The total angular momentum about the axis (platform and arm), kg m^2/s.
    #[inline(always)]
    pub fn momentum(&self, tr: &Trig<f64>, w: f64, dphi: [f64; 2]) -> f64 {
        let m = self.row(tr);
        m.j * w + m.b1 * dphi[0] + m.b2 * dphi[1]
    }

    /// The platform's rate from the total angular momentum `l` about the axis.
    #[inline(always)]
    pub fn rate(&self, tr: &Trig<f64>, l: f64, dphi: [f64; 2]) -> f64 {
        let m = self.row(tr);
        (l - m.b1 * dphi[0] - m.b2 * dphi[1]) / m.j
    }

    /// The velocity terms of the platform's row: `J' W + b1' phi1' + b2' phi2'`.
    #[inline(always)]
    fn h_theta(&self, tr: &Trig<f64>, w: f64, dphi: [f64; 2]) -> f64 {
        let k = &self.k;
        let dc = tr.s * (dphi[0] - dphi[1]); // d/dt cos(phi2 - phi1)
        let (d1, d2) = (
            -self.r * k.k1 * tr.s1 * dphi[0],
            -self.r * k.k2 * tr.s2 * dphi[1],
        );
        let dj = 2.0 * k.a12 * dc + 2.0 * (d1 + d2);
        let db1 = k.a12 * dc + d1;
        let db2 = k.a12 * dc + d2;
        dj * w + db1 * dphi[0] + db2 * dphi[1]
    }

    /// The field's torque about the axis on the arm, `k . (F x g)` with `F` the arm's first
    /// moment about the axis (the platform's own centre of mass is on the axis).
    #[inline(always)]
    pub fn field_torque(&self, tr: &Trig<f64>, g: [f64; 2]) -> f64 {
        let k = &self.k;
        let fx = self.mass * self.r + k.k1 * tr.c1 + k.k2 * tr.c2;
        let fy = k.k1 * tr.s1 + k.k2 * tr.s2;
        fx * g[1] - fy * g[0]
    }

    #[inline(always)]
    fn platform_state(&self, w: f64, wd: f64, g: [f64; 2]) -> PlatformState<f64> {
        PlatformState {
            w,
            wd,
            r: self.r,
            gx: g[0],
            gy: g[1],
        }
    }

    /// Accelerations `(W', [phi1'', phi2''])` at platform angle `theta`, rate `w`, bar angles
    /// `phi` (trigonometry `tr`) and rates `dphi`, under the motor torques `m` and the platform
    /// torque `tau` (N m about the axis, on the platform). The 3x3 system is solved through the
    /// Schur complement of the arm's 2x2 block, `s = J - b^T M^-1 b >= inertia > 0`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn accelerations(
        &self,
        theta: f64,
        w: f64,
        tr: &Trig<f64>,
        phi: [f64; 2],
        dphi: [f64; 2],
        m: Torques<f64>,
        tau: f64,
    ) -> (f64, [f64; 2]) {
        let g = self.field(theta);
        let x = State::unaccelerated(phi, dphi);
        // The arm's rows at zero accelerations (W' = 0 too), in motor form.
        let h = inertial(&self.k, &self.platform_state(w, 0.0, g), &x, tr);
        let r1 = (m.m1 - h.m1) - (m.m2 - h.m2);
        let r2 = m.m2 - h.m2;
        let row = self.row(tr);
        let k = &self.k;
        let a12c = k.a12 * tr.c;
        let det = k.a11 * k.a22 - a12c * a12c;
        let solve = |p: f64, q: f64| [(k.a22 * p - a12c * q) / det, (k.a11 * q - a12c * p) / det];
        let u = solve(r1, r2);
        let v = solve(row.b1, row.b2);
        let s = row.j - row.b1 * v[0] - row.b2 * v[1];
        let rhs = tau + self.field_torque(tr, g) - self.h_theta(tr, w, dphi);
        let wd = (rhs - row.b1 * u[0] - row.b2 * u[1]) / s;
        (wd, [u[0] - v[0] * wd, u[1] - v[1] * wd])
    }

    /// Inverse dynamics at one instant: the platform's acceleration `W'` and the motor torques
    /// that give the bars the accelerations of `x` at platform angle `theta` and rate `w`,
    /// under the platform torque `tau`. `tr` is the trigonometry of `x`'s angles.
    #[inline(always)]
    pub fn inverse(
        &self,
        theta: f64,
        w: f64,
        x: &State<f64>,
        tr: &Trig<f64>,
        tau: f64,
    ) -> (f64, Torques<f64>) {
        let g = self.field(theta);
        let row = self.row(tr);
        let dphi = [x.dphi1, x.dphi2];
        let rhs = tau + self.field_torque(tr, g) - self.h_theta(tr, w, dphi);
        let wd = (rhs - row.b1 * x.ddphi1 - row.b2 * x.ddphi2) / row.j;
        (wd, inertial(&self.k, &self.platform_state(w, wd, g), x, tr))
    }

    /// The total energy of platform and arm: kinetic (the 3x3 quadratic form) plus the
    /// potential of the inertial field, `-F . g` (zero at the axis).
    #[inline(always)]
    pub fn energy(&self, theta: f64, w: f64, tr: &Trig<f64>, dphi: [f64; 2]) -> f64 {
        let k = &self.k;
        let row = self.row(tr);
        let a12c = k.a12 * tr.c;
        let kinetic = 0.5
            * (row.j * w * w
                + 2.0 * w * (row.b1 * dphi[0] + row.b2 * dphi[1])
                + k.a11 * dphi[0] * dphi[0]
                + 2.0 * a12c * dphi[0] * dphi[1]
                + k.a22 * dphi[1] * dphi[1]);
        let g = self.field(theta);
        let fx = self.mass * self.r + k.k1 * tr.c1 + k.k2 * tr.c2;
        let fy = k.k1 * tr.s1 + k.k2 * tr.s2;
        kinetic - (fx * g[0] + fy * g[1])
    }

    /// The platform's row and the arm's 2x2 block, as the full 3x3 mass matrix in the
    /// coordinates `(theta, phi1, phi2)` (for tests and the oracles).
    pub fn mass_matrix(&self, phi: [f64; 2]) -> [[f64; 3]; 3] {
        let tr = Trig::new(phi[0], phi[1]);
        let row = self.row(&tr);
        let a12c = self.k.a12 * tr.c;
        [
            [row.j, row.b1, row.b2],
            [row.b1, self.k.a11, a12c],
            [row.b2, a12c, self.k.a22],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(r: f64, g: [f64; 2]) -> FreeModel {
        let arm = Arm {
            payload: 0.3,
            ..Arm::homogeneous(1.1, 0.8, 1.4, 0.9)
        };
        let p = Platform {
            radius: r,
            gx: g[0],
            gy: g[1],
            inertia: 2.5,
            ..Platform::default()
        };
        FreeModel::new(&arm, &p)
    }

    #[test]
    fn inverse_and_forward_are_each_others_inverse() {
        let f = model(0.7, [0.3, -9.81]);
        let (theta, w, phi, dphi) = (0.4, 0.9, [0.3, -1.2], [0.5, -0.7]);
        let tr = Trig::new(phi[0], phi[1]);
        let m = Torques { m1: 3.0, m2: -1.5 };
        let (wd, a) = f.accelerations(theta, w, &tr, phi, dphi, m, 0.8);
        let x = State {
            phi1: phi[0],
            phi2: phi[1],
            dphi1: dphi[0],
            dphi2: dphi[1],
            ddphi1: a[0],
            ddphi2: a[1],
        };
        let (wd2, m2) = f.inverse(theta, w, &x, &tr, 0.8);
        assert!((wd - wd2).abs() < 1e-13, "{wd} {wd2}");
        assert!((m.m1 - m2.m1).abs() < 1e-12 && (m.m2 - m2.m2).abs() < 1e-12);
    }

    #[test]
    fn the_mass_matrix_is_the_kinetic_energy() {
        // 2 T = q'^T M q' for q' = (W, phi1', phi2'): the energy without field.
        let f = model(0.5, [0.0, 0.0]);
        let (phi, w, dphi) = ([0.2, 1.9], 0.6, [-0.4, 1.3]);
        let mm = f.mass_matrix(phi);
        let q = [w, dphi[0], dphi[1]];
        let mut two_t = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                two_t += q[i] * mm[i][j] * q[j];
            }
        }
        let e = f.energy(0.0, w, &Trig::new(phi[0], phi[1]), dphi);
        assert!((0.5 * two_t - e).abs() < 1e-14, "{two_t} {e}");
    }
}
