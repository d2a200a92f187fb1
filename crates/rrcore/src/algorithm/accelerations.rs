//! Forward dynamics of one design: the joint accelerations under given motor torques, from
//! the platform-frame equations of docs/theory.md §10.1 (relative terms plus transport,
//! Coriolis, Euler, origin and field forces) solved as a 2x2 system in the mass matrix.

use crate::algorithm::inverse::{platform_terms_with_central_field, Torques, Trig};
use crate::lanes::real::Real;
use crate::model::{Coeffs, Drives, PlatformState, State};

/// Joint accelerations `(phi1'', phi2'')` of the arm at angles `phi`, rates `dphi`, under the
/// motor torques `m`: `M(phi) phi'' = Q - h`, with `Q1 = M1 - M2`, `Q2 = M2` and `h` the
/// platform-frame terms at zero acceleration.
#[inline(always)]
pub fn accelerations<R: Real>(
    k: &Coeffs<R>,
    p: &PlatformState<R>,
    phi: [R; 2],
    dphi: [R; 2],
    m: Torques<R>,
) -> [R; 2] {
    let zero = R::splat(0.0);
    accelerations_trig(k, p, &Trig::new(phi[0], phi[1]), phi, dphi, m, [zero, zero])
}

/// [`accelerations`] with the angles' trigonometry already at hand.
#[inline(always)]
pub(crate) fn accelerations_trig<R: Real>(
    k: &Coeffs<R>,
    p: &PlatformState<R>,
    tr: &Trig<R>,
    phi: [R; 2],
    dphi: [R; 2],
    m: Torques<R>,
    central: [R; 2],
) -> [R; 2] {
    let x = State::unaccelerated(phi, dphi);
    // Motor torques that would hold the arm at zero acceleration, in motor form.
    let h = platform_terms_with_central_field(k, p, &x, tr, central).total();
    let r1 = (m.m1 - h.m1) - (m.m2 - h.m2);
    let r2 = m.m2 - h.m2;
    let a12c = k.a12 * tr.c;
    let det = k.a11 * k.a22 - a12c * a12c;
    [
        (k.a22 * r1 - a12c * r2) / det,
        (k.a11 * r2 - a12c * r1) / det,
    ]
}

/// [`accelerations_trig`] with drive trains (docs/theory.md §15.2): the rotors' constant mass
/// matrix joins the arm's and their `W'` terms join the bias, so
/// `(M(phi) + Mr) phi'' = Q - h - W' er`. Friction and efficiency act on the motor side only
/// and do not enter here.
#[allow(clippy::too_many_arguments)]
pub(crate) fn accelerations_with_drives(
    k: &Coeffs<f64>,
    p: &PlatformState<f64>,
    tr: &Trig<f64>,
    phi: [f64; 2],
    dphi: [f64; 2],
    m: Torques<f64>,
    central: [f64; 2],
    d: &Drives,
) -> [f64; 2] {
    let x = State::unaccelerated(phi, dphi);
    let h = platform_terms_with_central_field(k, p, &x, tr, central).total();
    let e = d.euler_coefficients();
    let r1 = (m.m1 - h.m1) - (m.m2 - h.m2) - e[0] * p.wd;
    let r2 = (m.m2 - h.m2) - e[1] * p.wd;
    let mr = d.mass_matrix();
    let (a11, a22) = (k.a11 + mr[(0, 0)], k.a22 + mr[(1, 1)]);
    let a12 = k.a12 * tr.c + mr[(0, 1)];
    let det = a11 * a22 - a12 * a12;
    [(a22 * r1 - a12 * r2) / det, (a11 * r2 - a12 * r1) / det]
}
