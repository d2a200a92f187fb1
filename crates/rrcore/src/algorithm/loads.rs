//! Loads on the platform of one sample (docs/theory.md §12): the wrench the arm exerts on the
//! platform at the hinge O (force `Fx`, `Fy` in platform axes, torque `Mz` about O) and the
//! torque `M0` the platform's drive must supply about the rotation axis to keep the prescribed
//! rate law.
//!
//! Two formulations, separate code as for the motor torques (§12.3): [`inertial`] is the
//! Newton–Euler balance of each body (bar OA, bar AB, payload) with its inertial acceleration
//! written from the absolute rates `phi_i' + W`; [`platform_terms`] splits the same balance by
//! the effects of the platform frame (relative, transport, Coriolis, Euler, origin, field,
//! gradient), each with its own force, moment and drive torque. In both, `Mz` comes from the
//! bars' angular momentum balance about O; that it equals `-M1` is a check, not an assumption.
//!
//! Positions are formed from O only (never from the rotation axis, §6.4); the drive torque is
//! `M0 = Ip W' - (Mz + R Fy)`, the platform's own inertia plus minus the moment of the arm's
//! wrench about the axis.

use super::inverse::{Effects, Trig};
use crate::lanes::real::Real;
use crate::model::State;
use crate::model::{Arm, Coeffs, PlatformState};

/// The loads of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads<R> {
    /// Force of the arm on the platform at O, along the platform's x axis (N).
    pub fx: R,
    /// Force of the arm on the platform at O, along the platform's y axis (N).
    pub fy: R,
    /// Torque of the arm on the platform about O (N m).
    pub mz: R,
    /// Torque the platform's drive supplies about the rotation axis (N m).
    pub m0: R,
}

impl<R: Real> Loads<R> {
    fn zero() -> Self {
        let z = R::splat(0.0);
        Loads {
            fx: z,
            fy: z,
            mz: z,
            m0: z,
        }
    }

    fn add(self, o: Self) -> Self {
        Loads {
            fx: self.fx + o.fx,
            fy: self.fy + o.fy,
            mz: self.mz + o.mz,
            m0: self.m0 + o.m0,
        }
    }
}

/// The arm's bodies, for the Newton–Euler balance (one value per lane).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bodies<R> {
    /// Masses of OA, AB and the payload at B (kg).
    pub m: [R; 3],
    /// Lengths of OA and AB (m).
    pub l: [R; 2],
    /// Centres of OA (from O) and AB (from A) (m).
    pub c: [R; 2],
    /// Central inertias of OA and AB (kg m^2).
    pub j: [R; 2],
}

impl Bodies<f64> {
    /// The bodies of an arm.
    pub fn of(arm: &Arm) -> Self {
        Bodies {
            m: [arm.m1, arm.m2, arm.payload],
            l: [arm.l1, arm.l2],
            c: [arm.c1, arm.c2],
            j: [arm.j1, arm.j2],
        }
    }

    /// The same bodies in every lane.
    pub fn splat<R: Real>(&self) -> Bodies<R> {
        let s = R::splat;
        Bodies {
            m: self.m.map(s),
            l: self.l.map(s),
            c: self.c.map(s),
            j: self.j.map(s),
        }
    }
}

type V2<R> = (R, R);

#[inline(always)]
fn cross<R: Real>(a: V2<R>, b: V2<R>) -> R {
    a.0 * b.1 - a.1 * b.0
}

#[inline(always)]
fn axpy<R: Real>(a: V2<R>, k: R, b: V2<R>) -> V2<R> {
    (a.0 + k * b.0, a.1 + k * b.1)
}

/// Inertial frame: Newton–Euler of each body. A point at distance `s` along bar `i` from its
/// hinge has the inertial acceleration `a_hinge + s (th_i'' n_i - th_i'^2 u_i)` with the
/// absolute rate `th_i' = phi_i' + W` and `th_i'' = phi_i'' + W'`; O accelerates by
/// `a_O = (-W^2 R, W' R)`. Components are in the platform axes at the instant (an inertial
/// frame aligned with them; the loads' platform components do not depend on the platform
/// angle, §4.3). Each body of mass `m` at `rho` (from O) contributes `m (g - a)` to the force on
/// the platform and `rho x m (g - a)` to the moment about O; the bars' spins add `-J_i th_i''`.
/// `central` is the gravity gradient's force and moment about O on the whole arm
/// ([`crate::algorithm::central_field::central_field_wrench`]); `ip` the platform's inertia.
#[inline(always)]
pub fn inertial<R: Real>(
    b: &Bodies<R>,
    p: &PlatformState<R>,
    ip: R,
    x: &State<R>,
    tr: &Trig<R>,
    central: [R; 3],
) -> Loads<R> {
    let (u1, n1) = ((tr.c1, tr.s1), (-tr.s1, tr.c1));
    let (u2, n2) = ((tr.c2, tr.s2), (-tr.s2, tr.c2));
    let (th1, th2) = (x.dphi1 + p.w, x.dphi2 + p.w);
    let (al1, al2) = (x.ddphi1 + p.wd, x.ddphi2 + p.wd);
    // Acceleration per unit length along each bar, relative to its hinge.
    let e1 = (al1 * n1.0 - th1 * th1 * u1.0, al1 * n1.1 - th1 * th1 * u1.1);
    let e2 = (al2 * n2.0 - th2 * th2 * u2.0, al2 * n2.1 - th2 * th2 * u2.1);
    let a_o = (-(p.w * p.w * p.r), p.wd * p.r);
    let a_a = axpy(a_o, b.l[0], e1);
    let r_a = (b.l[0] * u1.0, b.l[0] * u1.1);
    // (mass, position from O, inertial acceleration) of each body's centre.
    let bodies = [
        (
            b.m[0],
            (b.c[0] * u1.0, b.c[0] * u1.1),
            axpy(a_o, b.c[0], e1),
        ),
        (b.m[1], axpy(r_a, b.c[1], u2), axpy(a_a, b.c[1], e2)),
        (b.m[2], axpy(r_a, b.l[1], u2), axpy(a_a, b.l[1], e2)),
    ];
    let (mut fx, mut fy, mut mz) = (central[0], central[1], central[2]);
    for (m, rho, a) in bodies {
        let f = (m * (p.gx - a.0), m * (p.gy - a.1));
        fx = fx + f.0;
        fy = fy + f.1;
        mz = mz + cross(rho, f);
    }
    mz = mz - b.j[0] * al1 - b.j[1] * al2;
    Loads {
        fx,
        fy,
        mz,
        m0: ip * p.wd - (mz + p.r * fy),
    }
}

/// The loads split by the effects of the platform frame ([`platform_terms`]); they add up to
/// the loads ([`LoadTerms::total`]).
pub type LoadTerms<R> = Effects<Loads<R>>;

impl<R: Real> Effects<Loads<R>> {
    /// The loads: the sum of all contributions.
    #[inline(always)]
    pub fn total(&self) -> Loads<R> {
        self.list().into_iter().fold(Loads::zero(), Loads::add)
    }
}

/// Platform frame: the balance of the arm as seen on the platform, one term per effect. With
/// `S = K1 u1 + K2 u2` the arm's first moment about O, `V = K1 phi1' n1 + K2 phi2' n2` that of
/// its relative velocity and `J_O = A11 + A22 + 2 A12 c` its polar inertia about O:
///
/// ```text
/// relative  F = -(K1 (phi1'' n1 - phi1'^2 u1) + K2 (phi2'' n2 - phi2'^2 u2))
///           Mz = -((A11 + A12 c) phi1'' + (A12 c + A22) phi2'' - A12 s (phi2'^2 - phi1'^2))
/// transport F = W^2 S,             Mz = 0
/// coriolis  F = -2 W k x V,        Mz = 2 W A12 s (phi2' - phi1')   (= -W dJ_O/dt)
/// euler     F = -W' k x S,         Mz = -W' J_O
/// origin    F = -m a_O,            Mz = -S x a_O
/// gravity   F = m g,               Mz = S x g
/// ```
///
/// and each term's `M0 = -(Mz + R Fy)` (the euler term also `+ Ip W'`). `mass` is the arm's
/// whole mass; `central` as for [`inertial`].
#[inline(always)]
pub fn platform_terms<R: Real>(
    k: &Coeffs<R>,
    mass: R,
    p: &PlatformState<R>,
    ip: R,
    x: &State<R>,
    tr: &Trig<R>,
    central: [R; 3],
) -> LoadTerms<R> {
    let (u1, n1) = ((tr.c1, tr.s1), (-tr.s1, tr.c1));
    let (u2, n2) = ((tr.c2, tr.s2), (-tr.s2, tr.c2));
    let zero = R::splat(0.0);
    let two = R::splat(2.0);
    let first = (k.k1 * u1.0 + k.k2 * u2.0, k.k1 * u1.1 + k.k2 * u2.1); // S
    let r = p.r;
    let term = |fx: R, fy: R, mz: R| Loads {
        fx,
        fy,
        mz,
        m0: -(mz + r * fy),
    };
    let (a12c, a12s) = (k.a12 * tr.c, k.a12 * tr.s);
    // relative
    let d1 = (
        x.ddphi1 * n1.0 - x.dphi1 * x.dphi1 * u1.0,
        x.ddphi1 * n1.1 - x.dphi1 * x.dphi1 * u1.1,
    );
    let d2 = (
        x.ddphi2 * n2.0 - x.dphi2 * x.dphi2 * u2.0,
        x.ddphi2 * n2.1 - x.dphi2 * x.dphi2 * u2.1,
    );
    let l_rate = (k.a11 + a12c) * x.ddphi1 + (a12c + k.a22) * x.ddphi2
        - a12s * (x.dphi2 * x.dphi2 - x.dphi1 * x.dphi1);
    let relative = term(
        -(k.k1 * d1.0 + k.k2 * d2.0),
        -(k.k1 * d1.1 + k.k2 * d2.1),
        -l_rate,
    );
    // transport: centrifugal about O, central, so no moment about O
    let w2 = p.w * p.w;
    let transport = term(w2 * first.0, w2 * first.1, zero);
    // coriolis: -2 W k x V = 2 W (K1 phi1' u1 + K2 phi2' u2), since k x n = -u
    let v = (
        k.k1 * x.dphi1 * u1.0 + k.k2 * x.dphi2 * u2.0,
        k.k1 * x.dphi1 * u1.1 + k.k2 * x.dphi2 * u2.1,
    );
    let coriolis = term(
        two * p.w * v.0,
        two * p.w * v.1,
        two * p.w * a12s * (x.dphi2 - x.dphi1),
    );
    // euler: -W' k x S = (W' S_y, -W' S_x)
    let j_o = k.a11 + k.a22 + two * a12c;
    let mut euler = term(p.wd * first.1, -(p.wd * first.0), -(p.wd * j_o));
    euler.m0 = euler.m0 + ip * p.wd;
    // origin: a_O = (-W^2 R, W' R)
    let a_o = (-(w2 * r), p.wd * r);
    let origin = term(-(mass * a_o.0), -(mass * a_o.1), -cross(first, a_o));
    let g = (p.gx, p.gy);
    let gravity = term(mass * g.0, mass * g.1, cross(first, g));
    let central_field = term(central[0], central[1], central[2]);
    LoadTerms {
        relative,
        transport,
        coriolis,
        euler,
        origin,
        gravity,
        central_field,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::central_field::{central_field, central_field_wrench};
    use crate::algorithm::inverse::{inertial_with_central_field, platform_terms as torque_terms};
    use crate::algorithm::test_cases::{
        close, general_arm as arm, general_platform as general, sample_states, ANGLE_PAIRS,
        EARTH_ORBIT,
    };
    use crate::model::{Platform, StationField};

    fn both(a: &Arm, pl: &Platform, t: f64, x: &State<f64>, central: [f64; 3]) -> [Loads<f64>; 2] {
        let p = pl.state_at(t);
        let tr = Trig::new(x.phi1, x.phi2);
        let mass = a.m1 + a.m2 + a.payload;
        [
            inertial(&Bodies::of(a), &p, pl.inertia, x, &tr, central),
            platform_terms(&a.coeffs(), mass, &p, pl.inertia, x, &tr, central).total(),
        ]
    }

    #[test]
    fn both_frames_agree_and_mz_is_minus_m1() {
        let (a, pl) = (arm(), general());
        for (i, x) in sample_states(40).iter().enumerate() {
            let t = 0.1 * i as f64;
            let [l, q] = both(&a, &pl, t, x, [0.0; 3]);
            let s = l.fx.abs().max(l.fy.abs()).max(l.mz.abs()).max(l.m0.abs());
            for (u, v) in [(l.fx, q.fx), (l.fy, q.fy), (l.mz, q.mz), (l.m0, q.m0)] {
                assert!(close(u, v, s), "{l:?} {q:?}");
            }
            let m = inertial_with_central_field(
                &a.coeffs(),
                &pl.state_at(t),
                x,
                &Trig::new(x.phi1, x.phi2),
                [0.0; 2],
            );
            assert!(close(l.mz, -m.m1, s), "{} {}", l.mz, m.m1);
        }
    }

    #[test]
    fn each_terms_moment_is_minus_its_motor_torque() {
        let (a, pl) = (arm(), general());
        let k = a.coeffs();
        for x in sample_states(40) {
            let p = pl.state_at(0.3);
            let tr = Trig::new(x.phi1, x.phi2);
            let lt = platform_terms(&k, 3.2, &p, 0.0, &x, &tr, [0.0; 3]).list();
            let tt = platform_terms_torques(&k, &p, &x, &tr);
            for (l, m) in lt.iter().zip(tt) {
                assert!(close(l.mz, -m, m.abs()), "{} {}", l.mz, m);
            }
        }
    }

    fn platform_terms_torques(
        k: &Coeffs<f64>,
        p: &PlatformState<f64>,
        x: &State<f64>,
        tr: &Trig<f64>,
    ) -> [f64; 7] {
        let t = torque_terms(k, p, x, tr);
        [
            t.relative.m1,
            t.transport.m1,
            t.coriolis.m1,
            t.euler.m1,
            t.origin.m1,
            t.gravity.m1,
            t.central_field.m1,
        ]
    }

    #[test]
    fn at_rest_in_a_field_the_load_is_the_weight() {
        // Fixed platform, the arm at rest: F = m g, Mz = the weight's moment about O = -M1.
        let a = arm();
        let pl = Platform {
            gx: 0.7,
            gy: -9.81,
            ..Platform::default()
        };
        let x = State {
            phi1: 0.4,
            phi2: -1.1,
            dphi1: 0.0,
            dphi2: 0.0,
            ddphi1: 0.0,
            ddphi2: 0.0,
        };
        let m = a.m1 + a.m2 + a.payload;
        let (u1, u2) = (
            (0.4f64.cos(), 0.4f64.sin()),
            ((-1.1f64).cos(), (-1.1f64).sin()),
        );
        let first = |i: usize| {
            let (p1, p2) = (u1, u2);
            let pick = |v: (f64, f64)| if i == 0 { v.0 } else { v.1 };
            a.m1 * a.c1 * pick(p1)
                + a.m2 * (a.l1 * pick(p1) + a.c2 * pick(p2))
                + a.payload * (a.l1 * pick(p1) + a.l2 * pick(p2))
        };
        let moment = first(0) * -9.81 - first(1) * 0.7;
        for l in both(&a, &pl, 0.0, &x, [0.0; 3]) {
            assert!((l.fx - m * 0.7).abs() < 1e-14 && (l.fy + m * 9.81).abs() < 1e-13);
            assert!((l.mz - moment).abs() < 1e-13, "{} {moment}", l.mz);
            assert!((l.m0 + l.mz).abs() < 1e-13);
        }
    }

    #[test]
    fn the_central_fields_moment_is_the_sum_of_its_generalized_forces() {
        // A rigid turn of the whole arm about O by d: both angles change by d, so the moment
        // about O is Q1 + Q2.
        let (mu, r) = EARTH_ORBIT;
        let a = arm();
        for (p1, p2) in ANGLE_PAIRS {
            let (q, _) = central_field(&a, r, mu, p1, p2);
            let w = central_field_wrench(&a, r, mu, p1, p2);
            assert!((w[2] - (q[0] + q[1])).abs() < 1e-12 * q[0].abs().max(1e-9));
            // Leading order: the tidal force of the first moment, W^2 (2 Sx, -Sy).
            let w2 = mu / (r * r * r);
            let k = a.coeffs();
            let s = (
                k.k1 * p1.cos() + k.k2 * p2.cos(),
                k.k1 * p1.sin() + k.k2 * p2.sin(),
            );
            assert!(
                (w[0] - 2.0 * w2 * s.0).abs() < 1e-5 * w2,
                "{} {}",
                w[0],
                2.0 * w2 * s.0
            );
            assert!(
                (w[1] + w2 * s.1).abs() < 1e-5 * w2,
                "{} {}",
                w[1],
                -w2 * s.1
            );
        }
    }

    #[test]
    fn on_the_station_the_drive_torque_is_the_wrench_about_the_axis() {
        let pl = Platform::station(400e3, StationField::Uniform);
        let a = arm();
        for x in sample_states(40) {
            let [l, q] = both(&a, &pl, 0.0, &x, [0.0; 3]);
            assert!((l.m0 + l.mz + pl.radius * l.fy).abs() <= 1e-9 * l.m0.abs().max(1.0));
            assert!(
                (l.m0 - q.m0).abs() <= 1e-12 * l.m0.abs().max(1.0),
                "{l:?} {q:?}"
            );
        }
    }
}
