//! The Jacobi integral (docs/theory.md §9.3): the energy-like quantity conserved in free
//! motion on a platform turning at a constant rate.

use crate::algorithm::inverse::Trig;
use crate::lanes::real::Real;
use crate::model::{Coeffs, PlatformState};

/// The Jacobi integral of docs/theory.md §9.3:
/// `H = T_rel - W^2 J_O/2 - W^2 R (K1 cos phi1 + K2 cos phi2) - K1 g.e1 - K2 g.e2`, with
/// `e_i = (cos phi_i, sin phi_i)`. Constant in free motion at constant W; with motor torques,
/// `dH/dt = M1 phi1' + M2 (phi2' - phi1')`.
#[inline(always)]
pub fn jacobi<R: Real>(k: &Coeffs<R>, p: &PlatformState<R>, phi: [R; 2], dphi: [R; 2]) -> R {
    let tr = Trig::new(phi[0], phi[1]);
    let a12c = k.a12 * tr.c;
    let half = R::splat(0.5);
    let t_rel = half
        * (k.a11 * dphi[0] * dphi[0]
            + R::splat(2.0) * a12c * dphi[0] * dphi[1]
            + k.a22 * dphi[1] * dphi[1]);
    let j_o = k.a11 + k.a22 + R::splat(2.0) * a12c;
    let w2 = p.w * p.w;
    t_rel
        - half * w2 * j_o
        - w2 * p.r * (k.k1 * tr.c1 + k.k2 * tr.c2)
        - k.k1 * (p.gx * tr.c1 + p.gy * tr.s1)
        - k.k2 * (p.gx * tr.c2 + p.gy * tr.s2)
}
