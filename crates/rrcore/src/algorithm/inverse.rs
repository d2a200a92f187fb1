//! Motor torques of one sample, by the two formulations of docs/theory.md §6.3 and §7.2.
//!
//! [`inertial`] is the closed form of Lagrange's equations in the inertial frame (the paper's
//! (6), (11), (28) generalized); [`platform_terms`] is the relative (platform-frame) form plus
//! the generalized inertial forces ((20), (33) generalized). They are separate code on purpose:
//! their agreement is the numerical form of the paper's "the two methods lead to identical
//! results".

use crate::lanes::real::{fast_sin_cos, Real};
use crate::model::State;
use crate::model::{Coeffs, PlatformState};
use nalgebra::{Matrix2, Vector2};

/// The two motor torques: M1 (platform on OA, at O) and M2 (OA on AB, at A), N m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torques<R> {
    /// Motor at O.
    pub m1: R,
    /// Motor at A.
    pub m2: R,
}

/// From generalized forces to motor torques, by the virtual work (5):
/// `Q1 = M1 - M2`, `Q2 = M2`.
#[inline(always)]
pub fn motor_torques<R: Real>(q1: R, q2: R) -> Torques<R> {
    Torques {
        m1: q1 + q2,
        m2: q2,
    }
}

/// Sines and cosines one sample needs: of both angles and of `phi2 - phi1` (by angle
/// addition, so a sample costs two `sin_cos`, not three).
#[derive(Debug, Clone, Copy)]
pub struct Trig<R> {
    /// sin(phi1)
    pub s1: R,
    /// cos(phi1)
    pub c1: R,
    /// sin(phi2)
    pub s2: R,
    /// cos(phi2)
    pub c2: R,
    /// sin(phi2 - phi1)
    pub s: R,
    /// cos(phi2 - phi1)
    pub c: R,
}

impl Trig<f64> {
    /// [`Trig::new`] by the polynomial `sin_cos` (for scalar kernels run under
    /// [`crate::lanes::simd::dispatch`], where its fused multiply-adds are hardware instructions).
    #[inline(always)]
    pub fn fast(phi1: f64, phi2: f64) -> Self {
        Self::from_sin_cos(fast_sin_cos(phi1), fast_sin_cos(phi2))
    }
}

impl<R: Real> Trig<R> {
    /// Trigonometry of the angles `phi1`, `phi2`.
    #[inline(always)]
    pub fn new(phi1: R, phi2: R) -> Self {
        Self::from_sin_cos(phi1.sin_cos(), phi2.sin_cos())
    }

    /// From `(sin phi1, cos phi1)` and `(sin phi2, cos phi2)`.
    #[inline(always)]
    pub fn from_sin_cos((s1, c1): (R, R), (s2, c2): (R, R)) -> Self {
        Trig {
            s1,
            c1,
            s2,
            c2,
            s: s2 * c1 - c2 * s1,
            c: c2 * c1 + s2 * s1,
        }
    }
}

/// Inertial-frame closed form, written with the absolute rates `phi_i' + W` and the inertial
/// acceleration of O, `-W^2 R i1 + W' R j1`:
///
/// ```text
/// Q1 = A11 phi1'' + A12 c phi2'' - A12 s (phi2' + W)^2 + K1 R (W^2 s1 + W' c1)
///      + W'(A11 + A12 c) - K1 (-gx s1 + gy c1)
/// Q2 = A12 c phi1'' + A22 phi2'' + A12 s (phi1' + W)^2 + K2 R (W^2 s2 + W' c2)
///      + W'(A12 c + A22) - K2 (-gx s2 + gy c2)
/// ```
#[inline(always)]
pub fn inertial<R: Real>(
    k: &Coeffs<R>,
    p: &PlatformState<R>,
    x: &State<R>,
    tr: &Trig<R>,
) -> Torques<R> {
    let zero = R::splat(0.0);
    inertial_with_central_field(k, p, x, tr, [zero, zero])
}

/// [`inertial`] with the gravity gradient's generalized forces `central` (see
/// [`crate::algorithm::central_field`]) added to the field.
#[inline(always)]
pub fn inertial_with_central_field<R: Real>(
    k: &Coeffs<R>,
    p: &PlatformState<R>,
    x: &State<R>,
    tr: &Trig<R>,
    central: [R; 2],
) -> Torques<R> {
    let Trig {
        s1,
        c1,
        s2,
        c2,
        s,
        c,
    } = *tr;
    let a12c = k.a12 * c;
    let a12s = k.a12 * s;
    let th1 = x.dphi1 + p.w; // absolute rates of the bars
    let th2 = x.dphi2 + p.w;
    let w2r = p.w * p.w * p.r;
    let wdr = p.wd * p.r;
    let q1 = k.a11 * x.ddphi1 + a12c * x.ddphi2 - a12s * th2 * th2
        + k.k1 * (w2r * s1 + wdr * c1)
        + p.wd * (k.a11 + a12c)
        - k.k1 * (p.gy * c1 - p.gx * s1)
        - central[0];
    let q2 = a12c * x.ddphi1
        + k.a22 * x.ddphi2
        + a12s * th1 * th1
        + k.k2 * (w2r * s2 + wdr * c2)
        + p.wd * (a12c + k.a22)
        - k.k2 * (p.gy * c2 - p.gx * s2)
        - central[1];
    motor_torques(q1, q2)
}

/// What each physical effect of the platform frame contributes to an output `T` of one
/// sample: the motor torques ([`Terms`]) or the loads on the platform
/// ([`super::loads::LoadTerms`]), in the order of the batch's `TERM_NAMES`.
///
/// `relative` is the relative motion's own part; the others are the inertial and field
/// effects T, C, E, O, G of docs/theory.md §7.2 (and the gravity gradient), each on the side
/// of the output, so that the contributions add up to it (`total`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Effects<T> {
    /// The relative motion. Torques: `A11 phi1'' + A12 c phi2'' - A12 s phi2'^2`,
    /// `A12 c phi1'' + A22 phi2'' + A12 s phi1'^2`; loads: `-sum m a_rel` and minus the rate of
    /// the relative angular momentum about O.
    pub relative: T,
    /// The rotation. Torques: minus the transport forces, eq. (16); loads: the centrifugal
    /// force of the rotation about O, `W^2 sum m rho` (no moment about O).
    pub transport: T,
    /// Torques: minus the Coriolis forces, eqs. (17)-(19); loads: the Coriolis force
    /// `-2 W k x sum m v_rel` and its moment `-W dJ_O/dt`.
    pub coriolis: T,
    /// Torques: minus the Euler forces of a varying rate W'; loads: the Euler force
    /// `-W' k x sum m rho`, its moment `-W' J_O` (`M0` also holds `Ip W'`).
    pub euler: T,
    /// Torques: minus the forces of the origin's acceleration, eqs. (31)-(32); loads: the
    /// acceleration of O, `-m_total a_O` and its moment.
    pub origin: T,
    /// Torques: minus the field's generalized forces, eqs. (24)-(27); loads: the uniform field,
    /// the arm's weight `m_total g` and its moment.
    pub gravity: T,
    /// The gravity gradient (central field only; for the torques minus its generalized
    /// forces); the term named `central_field` in the batch's `TERM_NAMES`.
    pub central_field: T,
}

impl<T: Copy> Effects<T> {
    /// The terms as a list, in the order of their names.
    #[inline(always)]
    pub fn list(&self) -> [T; 7] {
        [
            self.relative,
            self.transport,
            self.coriolis,
            self.euler,
            self.origin,
            self.gravity,
            self.central_field,
        ]
    }
}

/// What each physical effect contributes to the motor torques, in the platform frame
/// ([`platform_terms`]): the generalized inertial and field forces moved to the torque side
/// (their negatives), so that they add up to the motor torques ([`Terms::total`]).
pub type Terms<R> = Effects<Torques<R>>;

impl<R: Real> Effects<Torques<R>> {
    /// The motor torques: the sum of all contributions.
    #[inline(always)]
    pub fn total(&self) -> Torques<R> {
        // From the relative term on, in the order of the list (the sum's rounding is fixed).
        let [relative, parts @ ..] = self.list();
        let mut sum = relative;
        for p in parts {
            sum.m1 = sum.m1 + p.m1;
            sum.m2 = sum.m2 + p.m2;
        }
        sum
    }
}

/// Platform-frame formulation: relative Lagrange equations plus generalized inertial forces
/// (table of docs/theory.md §7.2, each term with its own sign there):
///
/// ```text
/// T = (+A12 W^2 s, -A12 W^2 s)            C = (+2 A12 W phi2' s, -2 A12 W phi1' s)
/// E = (-W'(A11 + A12 c), -W'(A12 c + A22)) O = (-K1 R (W^2 s1 + W' c1), -K2 R (W^2 s2 + W' c2))
/// G = (K1 (-gx s1 + gy c1), K2 (-gx s2 + gy c2))
/// ```
#[inline(always)]
pub fn platform_terms<R: Real>(
    k: &Coeffs<R>,
    p: &PlatformState<R>,
    x: &State<R>,
    tr: &Trig<R>,
) -> Terms<R> {
    let zero = R::splat(0.0);
    platform_terms_with_central_field(k, p, x, tr, [zero, zero])
}

/// [`platform_terms`] with the gravity gradient's generalized forces `central` as its own term.
#[inline(always)]
pub fn platform_terms_with_central_field<R: Real>(
    k: &Coeffs<R>,
    p: &PlatformState<R>,
    x: &State<R>,
    tr: &Trig<R>,
    central: [R; 2],
) -> Terms<R> {
    let Trig {
        s1,
        c1,
        s2,
        c2,
        s,
        c,
    } = *tr;
    let a12c = k.a12 * c;
    let a12s = k.a12 * s;
    let w2 = p.w * p.w;
    let two = R::splat(2.0);
    // Generalized forces of the table, per coordinate.
    let rel = (
        k.a11 * x.ddphi1 + a12c * x.ddphi2 - a12s * x.dphi2 * x.dphi2,
        a12c * x.ddphi1 + k.a22 * x.ddphi2 + a12s * x.dphi1 * x.dphi1,
    );
    let tra = (a12s * w2, -(a12s * w2));
    let cor = (two * a12s * p.w * x.dphi2, -(two * a12s * p.w * x.dphi1));
    let eul = (-(p.wd * (k.a11 + a12c)), -(p.wd * (a12c + k.a22)));
    let ori = (
        -(k.k1 * p.r * (w2 * s1 + p.wd * c1)),
        -(k.k2 * p.r * (w2 * s2 + p.wd * c2)),
    );
    let gra = (
        k.k1 * (p.gy * c1 - p.gx * s1),
        k.k2 * (p.gy * c2 - p.gx * s2),
    );
    let required = |f: (R, R)| motor_torques(-f.0, -f.1);
    Terms {
        relative: motor_torques(rel.0, rel.1),
        transport: required(tra),
        coriolis: required(cor),
        euler: required(eul),
        origin: required(ori),
        gravity: required(gra),
        central_field: required((central[0], central[1])),
    }
}

/// The mass matrix of the platform-frame equations in the absolute angles,
/// `[[A11, A12 cos(phi2 - phi1)], [A12 cos(phi2 - phi1), A22]]`.
pub fn mass_matrix(k: &Coeffs<f64>, phi1: f64, phi2: f64) -> Matrix2<f64> {
    let a12c = k.a12 * (phi2 - phi1).cos();
    Matrix2::new(k.a11, a12c, a12c, k.a22)
}

/// The generalized forces the joints need at rest in acceleration: `Q = M(phi) phi'' + h`, so
/// `h` gathers the relative Coriolis-centrifugal terms, the transport, Coriolis, Euler, origin
/// and field forces (with the accelerations of `x` ignored).
pub fn bias_forces(k: &Coeffs<f64>, p: &PlatformState<f64>, x: &State<f64>) -> Vector2<f64> {
    let at_rest = State {
        ddphi1: 0.0,
        ddphi2: 0.0,
        ..*x
    };
    let t = inertial(k, p, &at_rest, &Trig::new(x.phi1, x.phi2));
    Vector2::new(t.m1 - t.m2, t.m2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::test_cases::{close, general_arm, general_platform, sample_states};
    use crate::model::{Arm, Platform, StationField};

    #[test]
    fn both_frames_agree_on_general_platforms() {
        let k = general_arm().coeffs();
        // The platform's inertia (general_platform's 3) does not enter the motor torques.
        let plat = general_platform();
        for (i, x) in sample_states(50).iter().enumerate() {
            let p = plat.state_at(0.1 * i as f64);
            let tr = Trig::new(x.phi1, x.phi2);
            let a = inertial(&k, &p, x, &tr);
            let b = platform_terms(&k, &p, x, &tr).total();
            assert!(
                close(a.m1, b.m1, a.m1.abs()) && close(a.m2, b.m2, a.m2.abs()),
                "{a:?} {b:?}"
            );
        }
    }

    #[test]
    fn station_origin_and_field_cancel() {
        // With g_h = W^2 R the O and G terms cancel (weightlessness), so (28) reduces to (11).
        let station = Platform::station(400e3, StationField::Uniform);
        let w = station.omega;
        let rotating = Platform {
            omega: w,
            ..Platform::default()
        };
        let k = Arm::homogeneous(1.0, 1.0, 1.0, 1.0).coeffs();
        for x in sample_states(50) {
            let tr = Trig::new(x.phi1, x.phi2);
            let terms = platform_terms(&k, &station.state_at(0.0), &x, &tr);
            let sum = terms.origin.m1 + terms.gravity.m1;
            assert!(sum.abs() < 1e-14 * terms.origin.m1.abs().max(1.0), "{sum}");
            let a = inertial(&k, &station.state_at(0.0), &x, &tr);
            let b = inertial(&k, &rotating.state_at(0.0), &x, &tr);
            assert!(close(a.m1, b.m1, 10.0) && close(a.m2, b.m2, 10.0));
        }
    }

    #[test]
    fn fixed_platform_at_rest_needs_no_torque() {
        let k = general_arm().coeffs();
        let p = Platform::default().state_at(0.0);
        let x = State {
            phi1: 0.4,
            phi2: -2.0,
            dphi1: 0.0,
            dphi2: 0.0,
            ddphi1: 0.0,
            ddphi2: 0.0,
        };
        let t = inertial(&k, &p, &x, &Trig::new(x.phi1, x.phi2));
        assert_eq!((t.m1, t.m2), (0.0, 0.0));
    }

    #[test]
    fn single_bar_in_gravity_hand_calculation() {
        // Bar 2 folded straight along bar 1, at rest, in a vertical plane (g = (0, -g)): the
        // motor at O holds the whole arm's moment about O, the motor at A the moment of AB about A.
        let arm = Arm::homogeneous(1.0, 0.5, 2.0, 1.0);
        let g = 9.81;
        let p = Platform {
            gy: -g,
            ..Platform::default()
        };
        let phi: f64 = 0.3;
        let x = State {
            phi1: phi,
            phi2: phi,
            dphi1: 0.0,
            dphi2: 0.0,
            ddphi1: 0.0,
            ddphi2: 0.0,
        };
        let t = inertial(&arm.coeffs(), &p.state_at(0.0), &x, &Trig::new(phi, phi));
        let m1 = g * phi.cos() * (2.0 * 0.5 + 1.0 * (1.0 + 0.25));
        let m2 = g * phi.cos() * (1.0 * 0.25);
        assert!(
            (t.m1 - m1).abs() < 1e-14 && (t.m2 - m2).abs() < 1e-14,
            "{t:?}"
        );
    }

    #[test]
    fn matrix_form_reproduces_the_torques() {
        let k = general_arm().coeffs();
        let p = Platform {
            omega: 0.9,
            omega_dot: 0.3,
            radius: 1.5,
            gx: 0.2,
            gy: -3.0,
            spin_duration: 0.0,
            central_mu: 0.0,
            inertia: 0.0,
        }
        .state_at(0.5);
        for x in sample_states(50) {
            let q = mass_matrix(&k, x.phi1, x.phi2) * Vector2::new(x.ddphi1, x.ddphi2)
                + bias_forces(&k, &p, &x);
            let t = inertial(&k, &p, &x, &Trig::new(x.phi1, x.phi2));
            assert!(close(q[0] + q[1], t.m1, t.m1.abs()) && close(q[1], t.m2, t.m2.abs()));
            assert!(mass_matrix(&k, x.phi1, x.phi2).determinant() > 0.0);
        }
    }

    #[test]
    fn torques_scale_with_the_masses() {
        let arm = general_arm();
        let heavy = Arm {
            m1: 3.0 * arm.m1,
            m2: 3.0 * arm.m2,
            j1: 3.0 * arm.j1,
            j2: 3.0 * arm.j2,
            payload: 3.0 * arm.payload,
            ..arm
        };
        let p = Platform {
            omega: 1.1,
            radius: 0.4,
            gy: -9.81,
            ..Platform::default()
        }
        .state_at(0.0);
        for x in sample_states(50) {
            let tr = Trig::new(x.phi1, x.phi2);
            let a = inertial(&arm.coeffs(), &p, &x, &tr);
            let b = inertial(&heavy.coeffs(), &p, &x, &tr);
            assert!(close(3.0 * a.m1, b.m1, b.m1.abs()) && close(3.0 * a.m2, b.m2, b.m2.abs()));
        }
    }
}
