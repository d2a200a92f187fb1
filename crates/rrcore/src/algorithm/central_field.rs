//! The gravity gradient: the exact central field minus its uniform part.
//!
//! The paper's station carries the uniform field `-mu/R^2` toward the Earth. The exact field
//! on an element at `r = R e1 + rho` (O at distance `R` from the centre, `rho` from O in the
//! platform frame) is `-mu r/|r|^3`. With `u = rho/R` and `s = 2 u_x + |u|^2`, the difference
//! is written so that no digits are lost to cancellation:
//!
//! ```text
//! a_exact - a_uniform = -(mu/R^2) ((q - 1) e1 + q u),   q - 1 = expm1(-3/2 log1p(s))
//! ```
//!
//! and the matching potential is `dV = -(mu/R) ((1 + s)^(-1/2) - 1 + u_x)` per unit mass (its
//! O(u) part cancels exactly and is removed analytically, by a binomial series). Each
//! bar is a uniform rod with its mass, centre and inertia (see [`Arm::rod_half_lengths`]),
//! integrated by an 8-point Gauss–Legendre rule: the integrand is analytic with terms falling
//! like `(l/R)^k`, so the rule is exact to rounding for bars up to kilometres at orbital radii.
//! The payload is a point mass at B. Only absolute positions relative to O are formed, never
//! Earth-centred ones.

use crate::model::Arm;

// Gauss–Legendre, 8 points on [-1, 1].
const NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// `(q - 1, q, (1+s)^(-1/2) - 1 + u_x)` at `u` (positions over R).
#[inline]
fn kernel(ux: f64, uy: f64) -> (f64, f64, f64) {
    let s = 2.0 * ux + ux * ux + uy * uy;
    let l = s.ln_1p();
    let q1 = (-1.5 * l).exp_m1();
    // (1+s)^(-1/2) - 1 + u_x = f(s) - |u|^2/2 with f(s) = (1+s)^(-1/2) - 1 + s/2, whose O(s)
    // part cancels exactly: for small s from its binomial series, so no digits are lost.
    let f = if s.abs() < 1e-3 {
        const C: [f64; 7] = [
            6435.0 / 32768.0,
            -429.0 / 2048.0,
            231.0 / 1024.0,
            -63.0 / 256.0,
            35.0 / 128.0,
            -5.0 / 16.0,
            3.0 / 8.0,
        ];
        s * s * C.iter().fold(0.0, |acc, &c| acc * s + c)
    } else {
        (-0.5 * l).exp_m1() + 0.5 * s
    };
    let v = f - 0.5 * (ux * ux + uy * uy);
    (q1, 1.0 + q1, v)
}

/// Accumulates the gradient's generalized forces and potential of a point mass `m` at
/// `rho = (x, y)` (m, from O) whose position moves with `phi1`, `phi2` by `d1`, `d2`
/// (`d rho / d phi_k`).
/// Also the force `f` and the moment `mz` about O of the difference (for the loads).
struct Sum {
    inv_r: f64,
    q: [f64; 2],
    v: f64,
    f: [f64; 2],
    mz: f64,
}

impl Sum {
    #[inline]
    fn point(&mut self, m: f64, rho: [f64; 2], d1: [f64; 2], d2: [f64; 2]) {
        let (ux, uy) = (rho[0] * self.inv_r, rho[1] * self.inv_r);
        let (qm1, q, v) = kernel(ux, uy);
        // Acceleration difference over mu/R^2, times the mass.
        let ax = -(qm1 + q * ux) * m;
        let ay = -(q * uy) * m;
        self.q[0] += ax * d1[0] + ay * d1[1];
        self.q[1] += ax * d2[0] + ay * d2[1];
        self.v -= m * v;
        self.f[0] += ax;
        self.f[1] += ay;
        self.mz += rho[0] * ay - rho[1] * ax;
    }
}

/// Generalized forces `(Q1, Q2)` (N m) of the gravity gradient and its potential `dV` (J), at
/// angles `phi1`, `phi2`, for O at distance `radius` from a body of gravitational parameter
/// `mu`.
pub fn central_field(arm: &Arm, radius: f64, mu: f64, phi1: f64, phi2: f64) -> ([f64; 2], f64) {
    let sum = integrate(arm, radius, phi1, phi2);
    // Q = (mu/R^2) sum m a~ . d rho/d phi, with a~ the dimensionless difference above.
    let g = mu * sum.inv_r * sum.inv_r;
    ([g * sum.q[0], g * sum.q[1]], mu * sum.inv_r * sum.v)
}

/// The gravity gradient's force on the whole arm (N, platform axes) and its moment about O
/// (N m), `[Fx, Fy, Mz]`: the field's part the loads of [`crate::algorithm::loads`] add to the
/// uniform field's weight. Same quadrature as [`central_field`].
pub fn central_field_wrench(arm: &Arm, radius: f64, mu: f64, phi1: f64, phi2: f64) -> [f64; 3] {
    let sum = integrate(arm, radius, phi1, phi2);
    let g = mu * sum.inv_r * sum.inv_r;
    [g * sum.f[0], g * sum.f[1], g * sum.mz]
}

/// The quadrature over the bars and the payload.
fn integrate(arm: &Arm, radius: f64, phi1: f64, phi2: f64) -> Sum {
    let (s1, c1) = phi1.sin_cos();
    let (s2, c2) = phi2.sin_cos();
    let (e1, n1) = ([c1, s1], [-s1, c1]);
    let (e2, n2) = ([c2, s2], [-s2, c2]);
    let [a1, a2] = arm.rod_half_lengths();
    let mut sum = Sum {
        inv_r: 1.0 / radius,
        q: [0.0; 2],
        v: 0.0,
        f: [0.0; 2],
        mz: 0.0,
    };
    let a = [arm.l1 * e1[0], arm.l1 * e1[1]]; // A, from O
    let da = [arm.l1 * n1[0], arm.l1 * n1[1]]; // d A / d phi1
    for (x, w) in NODES.iter().zip(WEIGHTS) {
        for sign in [-1.0, 1.0] {
            // Bar 1: rho = s e1, s in [c1 - a1, c1 + a1], mass m1 w/2.
            let s = arm.c1 + sign * x * a1;
            let rho = [s * e1[0], s * e1[1]];
            sum.point(0.5 * w * arm.m1, rho, [s * n1[0], s * n1[1]], [0.0, 0.0]);
            // Bar 2: rho = A + s e2.
            let s = arm.c2 + sign * x * a2;
            let rho = [a[0] + s * e2[0], a[1] + s * e2[1]];
            sum.point(0.5 * w * arm.m2, rho, da, [s * n2[0], s * n2[1]]);
        }
    }
    if arm.payload > 0.0 {
        let rho = [a[0] + arm.l2 * e2[0], a[1] + arm.l2 * e2[1]];
        sum.point(arm.payload, rho, da, [arm.l2 * n2[0], arm.l2 * n2[1]]);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::test_cases::{ANGLE_PAIRS, EARTH_ORBIT};

    fn station_arm() -> Arm {
        let mut arm = Arm::homogeneous(1.0, 1.0, 1.0, 1.0);
        arm.payload = 0.5;
        arm
    }

    #[test]
    fn forces_are_minus_the_potential_gradient() {
        let (mu, r) = EARTH_ORBIT;
        let arm = station_arm();
        for (p1, p2) in ANGLE_PAIRS {
            let (q, _) = central_field(&arm, r, mu, p1, p2);
            let h = 1e-5;
            let dv1 = (central_field(&arm, r, mu, p1 + h, p2).1
                - central_field(&arm, r, mu, p1 - h, p2).1)
                / (2.0 * h);
            let dv2 = (central_field(&arm, r, mu, p1, p2 + h).1
                - central_field(&arm, r, mu, p1, p2 - h).1)
                / (2.0 * h);
            assert!(
                (q[0] + dv1).abs() < 1e-6 * q[0].abs().max(1e-12),
                "{} {}",
                q[0],
                -dv1
            );
            assert!(
                (q[1] + dv2).abs() < 1e-6 * q[1].abs().max(1e-12),
                "{} {}",
                q[1],
                -dv2
            );
        }
    }

    #[test]
    fn leading_order_is_the_tidal_torque() {
        // Hill's frame: V = -(W^2/2) sum dm (2 x^2 - y^2), W^2 = mu/R^3. For a single bar at
        // angle phi with the other folded along it: Q = -dV/dphi = -3 W^2 I sin(phi) cos(phi)
        // about O, with I = sum dm s^2 the second moment about O.
        let (mu, r) = EARTH_ORBIT;
        let w2 = mu / (r * r * r);
        let arm = Arm::homogeneous(1.0, 1.0, 1.0, 1.0);
        let phi: f64 = 0.7;
        let (q, _) = central_field(&arm, r, mu, phi, phi);
        // Both bars along phi: second moments about O: bar 1 m l^2/3, bar 2 m (l^2/3 + l^2 + l^2)
        // = m (7/3) l^2 (from 1 to 2). Total 8/3.
        let i_o = 1.0 / 3.0 + 7.0 / 3.0;
        let tidal = -3.0 * w2 * i_o * phi.sin() * phi.cos();
        let total = q[0] + q[1];
        assert!(
            (total - tidal).abs() < 1e-5 * tidal.abs(),
            "{total} {tidal}"
        );
    }
}
