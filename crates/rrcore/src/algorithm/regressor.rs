//! The regressor: the motor torques as a linear function of the arm's base inertial
//! parameters, `M = Y pi` (docs/theory.md §17).
//!
//! Given the kinematics (angles, rates, accelerations), the platform (rate, acceleration,
//! hinge radius, uniform field) and the length `l1`, the inertial-frame torques of
//! [`crate::algorithm::inverse::inertial`] are linear in the coefficients `A11, A12, A22, K1,
//! K2`, and `A12 = l1 K2` exactly (both bars' masses beyond A sit at their distance from A
//! along AB). The base parameters are therefore `pi = (A11, A22, K1, K2)`:
//!
//! ```text
//! Q1 = A11 (phi1'' + W') + K1 g1 + K2 l1 (c phi2'' - s (phi2' + W)^2 + W' c)
//! Q2 = A22 (phi2'' + W') + K2 [g2 + l1 (c phi1'' + s (phi1' + W)^2 + W' c)]
//! g_i = R (W^2 s_i + W' c_i) - (gy c_i - gx s_i)
//! M1 = Q1 + Q2, M2 = Q2
//! ```
//!
//! This is separate code from the closed form on purpose: the tests check `Y pi` against it.
//! The gravity gradient of a central field is not linear in these parameters (it depends on the
//! bars' mass distribution, not only on its moments) and has no regressor here.

use crate::algorithm::inverse::Trig;
use crate::lanes::real::Real;
use crate::model::State;
use crate::model::{Arm, PlatformState};

/// Number of base parameters.
pub const BASE: usize = 4;

/// Names of the base parameters, in the order of the regressor's columns.
pub const BASE_NAMES: [&str; BASE] = ["A11", "A22", "K1", "K2"];

/// The regressor's rows of one sample: `M1 = m1 . pi`, `M2 = m2 . pi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rows<R> {
    /// The row of M1 (N m per unit of each base parameter).
    pub m1: [R; BASE],
    /// The row of M2.
    pub m2: [R; BASE],
}

/// The regressor's rows at one sample (inertial-frame torques, uniform field).
#[inline(always)]
pub fn rows<R: Real>(l1: R, p: &PlatformState<R>, x: &State<R>, tr: &Trig<R>) -> Rows<R> {
    let zero = R::splat(0.0);
    let th1 = x.dphi1 + p.w; // absolute rates of the bars
    let th2 = x.dphi2 + p.w;
    let w2r = p.w * p.w * p.r;
    let wdr = p.wd * p.r;
    let g1 = w2r * tr.s1 + wdr * tr.c1 - (p.gy * tr.c1 - p.gx * tr.s1);
    let g2 = w2r * tr.s2 + wdr * tr.c2 - (p.gy * tr.c2 - p.gx * tr.s2);
    let v1 = tr.c * x.ddphi2 - tr.s * th2 * th2 + p.wd * tr.c;
    let v2 = tr.c * x.ddphi1 + tr.s * th1 * th1 + p.wd * tr.c;
    let q1 = [x.ddphi1 + p.wd, zero, g1, l1 * v1];
    let q2 = [zero, x.ddphi2 + p.wd, zero, g2 + l1 * v2];
    Rows {
        m1: [q1[0] + q2[0], q1[1] + q2[1], q1[2] + q2[2], q1[3] + q2[3]],
        m2: q2,
    }
}

/// The base parameters of an arm, `(A11, A22, K1, K2)` (docs/theory.md §3.1, §17).
#[inline(always)]
pub fn base_params(arm: &Arm) -> [f64; BASE] {
    let k = arm.coeffs();
    [k.a11, k.a22, k.k1, k.k2]
}

/// `row . pi`.
#[inline(always)]
pub fn dot<R: Real>(row: &[R; BASE], pi: &[R; BASE]) -> R {
    row[0] * pi[0] + row[1] * pi[1] + row[2] * pi[2] + row[3] * pi[3]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::inverse::inertial;

    /// `Y pi` is the closed form's torques, for arms with centres, inertias and payloads off
    /// the homogeneous defaults, on a platform with every term (rate, acceleration, radius,
    /// field) non-zero.
    #[test]
    fn y_times_pi_is_the_closed_form() {
        let p = PlatformState {
            w: 0.7,
            wd: -0.3,
            r: 1.9,
            gx: 0.4,
            gy: -2.5,
        };
        let mut worst: f64 = 0.0;
        for i in 0..50 {
            let f = i as f64;
            let arm = Arm {
                l1: 0.6 + 0.01 * f,
                l2: 0.9 - 0.005 * f,
                m1: 1.0 + 0.1 * f,
                m2: 0.3 + 0.05 * f,
                c1: 0.2 + 0.004 * f,
                c2: 0.1 + 0.008 * f,
                j1: 0.01 * (1.0 + f),
                j2: 0.02 + 0.001 * f,
                payload: 0.05 * f,
            };
            let x = State {
                phi1: 0.3 * f,
                phi2: -0.2 * f + 1.0,
                dphi1: (0.1 * f).sin(),
                dphi2: 1.5 - 0.05 * f,
                ddphi1: (0.37 * f).cos() * 3.0,
                ddphi2: -2.0 + 0.1 * f,
            };
            let tr = Trig::new(x.phi1, x.phi2);
            let m = inertial(&arm.coeffs(), &p, &x, &tr);
            let y = rows(arm.l1, &p, &x, &tr);
            let pi = base_params(&arm);
            let scale = m.m1.abs().max(m.m2.abs()).max(1.0);
            worst = worst
                .max((dot(&y.m1, &pi) - m.m1).abs() / scale)
                .max((dot(&y.m2, &pi) - m.m2).abs() / scale);
        }
        assert!(worst < 1e-13, "worst relative difference {worst:e}");
    }
}
