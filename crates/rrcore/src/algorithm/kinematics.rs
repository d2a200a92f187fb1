//! Kinematics of one design (docs/theory.md §6.1 and §4.3): positions, velocities and
//! accelerations of the hinge A, the tip B and the bars' centres C1, C2, seen from the platform
//! (relative to O, in platform axes) or from the inertial frame (origin on the rotation axis,
//! axes those of the platform at `t = 0`).

use crate::lanes::real::Real;
use crate::model::PlatformState;
use crate::model::State;

/// Position, velocity and acceleration of one point (m, m/s, m/s^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMotion<R> {
    /// x coordinate.
    pub x: R,
    /// y coordinate.
    pub y: R,
    /// x velocity.
    pub vx: R,
    /// y velocity.
    pub vy: R,
    /// x acceleration.
    pub ax: R,
    /// y acceleration.
    pub ay: R,
}

/// The four points, in the order of [`POINT_NAMES`].
pub type Points<R> = [PointMotion<R>; 4];

/// Names of the points of [`points`]: hinge A, tip B, centres of OA and AB.
pub const POINT_NAMES: [&str; 4] = ["A", "B", "C1", "C2"];

/// Names of the six quantities of a point, in the order they are written.
pub const POINT_FIELDS: [&str; 6] = ["x", "y", "vx", "vy", "ax", "ay"];

/// The bars' geometry the kinematics needs (m): lengths and centres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry<R> {
    /// Length of OA.
    pub l1: R,
    /// Length of AB.
    pub l2: R,
    /// Centre of OA from O.
    pub c1: R,
    /// Centre of AB from A.
    pub c2: R,
}

/// The rotating frame the points are seen from, as the angle, rate and acceleration of the
/// bars' directions relative to the output axes, and the motion of O in those axes.
struct View<R> {
    /// Angles of the bars' directions in the output axes.
    psi: [R; 2],
    /// Their rates.
    dpsi: [R; 2],
    /// Their accelerations.
    ddpsi: [R; 2],
    /// O: position, velocity, acceleration.
    o: PointMotion<R>,
}

/// A point `O + sum_k len_k u(psi_k)` with `u(a) = (cos a, sin a)`: its velocity adds
/// `len psi' n(psi)` and its acceleration `len (psi'' n(psi) - psi'^2 u(psi))`, with
/// `n(a) = (-sin a, cos a)`.
fn along<R: Real>(view: &View<R>, sc: &[(R, R); 2], lens: [R; 2]) -> PointMotion<R> {
    let mut p = view.o;
    for k in 0..2 {
        let (s, c) = sc[k];
        let (l, d, dd) = (lens[k], view.dpsi[k], view.ddpsi[k]);
        p.x = p.x + l * c;
        p.y = p.y + l * s;
        p.vx = p.vx - l * d * s;
        p.vy = p.vy + l * d * c;
        p.ax = p.ax - l * (dd * s + d * d * c);
        p.ay = p.ay + l * (dd * c - d * d * s);
    }
    p
}

/// The points relative to the platform: positions from O in platform axes, velocities and
/// accelerations as seen by an observer on the platform (the relative motion).
#[inline(always)]
pub fn relative<R: Real>(g: &Geometry<R>, x: &State<R>) -> Points<R> {
    let zero = R::splat(0.0);
    let view = View {
        psi: [x.phi1, x.phi2],
        dpsi: [x.dphi1, x.dphi2],
        ddpsi: [x.ddphi1, x.ddphi2],
        o: PointMotion {
            x: zero,
            y: zero,
            vx: zero,
            vy: zero,
            ax: zero,
            ay: zero,
        },
    };
    points(g, &view)
}

/// The points in the inertial frame: origin on the rotation axis, axes those of the platform
/// when its angle `theta` is 0; `p` gives the platform's rate, acceleration and the hinge's
/// distance R from the axis (O is at `R (cos theta, sin theta)`).
#[inline(always)]
pub fn inertial<R: Real>(
    g: &Geometry<R>,
    p: &PlatformState<R>,
    theta: R,
    x: &State<R>,
) -> Points<R> {
    let (st, ct) = theta.sin_cos();
    let (w, wd, r) = (p.w, p.wd, p.r);
    let view = View {
        psi: [theta + x.phi1, theta + x.phi2],
        dpsi: [w + x.dphi1, w + x.dphi2],
        ddpsi: [wd + x.ddphi1, wd + x.ddphi2],
        // O = R e1(theta): velocity R W e2, acceleration R (W' e2 - W^2 e1) (§4.4)
        o: PointMotion {
            x: r * ct,
            y: r * st,
            vx: -(r * w * st),
            vy: r * w * ct,
            ax: -(r * (wd * st + w * w * ct)),
            ay: r * (wd * ct - w * w * st),
        },
    };
    points(g, &view)
}

fn points<R: Real>(g: &Geometry<R>, view: &View<R>) -> Points<R> {
    let zero = R::splat(0.0);
    let sc = [view.psi[0].sin_cos(), view.psi[1].sin_cos()];
    [
        along(view, &sc, [g.l1, zero]),
        along(view, &sc, [g.l1, g.l2]),
        along(view, &sc, [g.c1, zero]),
        along(view, &sc, [g.l1, g.c2]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> State<f64> {
        State {
            phi1: 0.3,
            phi2: -1.1,
            dphi1: 0.7,
            dphi2: 1.9,
            ddphi1: -0.4,
            ddphi2: 2.2,
        }
    }

    /// The inertial velocity and acceleration are the time derivatives of the position (a
    /// fourth-order central difference of positions along a motion with constant ddphi, W').
    #[test]
    fn inertial_rates_are_derivatives_of_positions() {
        let g = Geometry {
            l1: 1.2,
            l2: 0.8,
            c1: 0.5,
            c2: 0.35,
        };
        let (w0, wd, r) = (0.6, 0.25, 2.5);
        let x0 = state();
        let at = |t: f64| {
            let x = State {
                phi1: x0.phi1 + x0.dphi1 * t + 0.5 * x0.ddphi1 * t * t,
                phi2: x0.phi2 + x0.dphi2 * t + 0.5 * x0.ddphi2 * t * t,
                dphi1: x0.dphi1 + x0.ddphi1 * t,
                dphi2: x0.dphi2 + x0.ddphi2 * t,
                ..x0
            };
            let p = PlatformState {
                w: w0 + wd * t,
                wd,
                r,
                gx: 0.0,
                gy: 0.0,
            };
            inertial(&g, &p, w0 * t + 0.5 * wd * t * t, &x)
        };
        let h = 1e-3;
        let d = |f: &dyn Fn(f64) -> f64| {
            (f(-2.0 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2.0 * h)) / (12.0 * h)
        };
        for k in 0..4 {
            let vx = d(&|t| at(t)[k].x);
            let vy = d(&|t| at(t)[k].y);
            let ax = d(&|t| at(t)[k].vx);
            let ay = d(&|t| at(t)[k].vy);
            let p = at(0.0)[k];
            for (num, exact) in [(vx, p.vx), (vy, p.vy), (ax, p.ax), (ay, p.ay)] {
                assert!((num - exact).abs() < 1e-9, "{k}: {num} vs {exact}");
            }
        }
    }
}
