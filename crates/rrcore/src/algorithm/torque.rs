//! The motor-torque laws, written once and generic over the scalar type: the scalar
//! integrator (one design) and the lane integrator (several designs) both call these.
//!
//! * feedforward: the planned model's inverse dynamics of the reference motion;
//! * tracking: computed-torque control, the planned model's inverse dynamics at the actual state
//!   with the commanded acceleration ([`tracking_state`]);
//! * sampled: torques interpolated from samples ([`interpolate`], scalar only).

use crate::algorithm::inverse::{inertial_with_central_field, Torques, Trig};
use crate::lanes::real::Real;
use crate::model::{Coeffs, PlatformState, State};

/// Feedforward: the planned model's (`k`, `p`) inverse-dynamics torques of the reference state
/// `r`, whose angles' trigonometry is `tr` and gravity-gradient forces `central`.
#[inline(always)]
pub fn feedforward<R: Real>(
    k: &Coeffs<R>,
    p: &PlatformState<R>,
    r: &State<R>,
    tr: &Trig<R>,
    central: [R; 2],
) -> Torques<R> {
    inertial_with_central_field(k, p, r, tr, central)
}

/// Gains of the computed-torque law: proportional `kp` (1/s^2), derivative `kd` (1/s), and
/// whether the reference acceleration is fed forward.
#[derive(Debug, Clone, Copy)]
pub struct Gains<R> {
    /// Proportional gain (1/s^2).
    pub kp: R,
    /// Derivative gain (1/s).
    pub kd: R,
    /// Include the reference acceleration in the commanded acceleration.
    pub feedforward: bool,
}

/// Computed-torque tracking of the reference state `r` from the actual angles `phi` and rates
/// `dphi`: the planned model's inverse dynamics at [`tracking_state`]; `tr` and `central` are the
/// trigonometry and gravity-gradient forces of the actual angles.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn tracking<R: Real>(
    k: &Coeffs<R>,
    p: &PlatformState<R>,
    r: &State<R>,
    phi: [R; 2],
    dphi: [R; 2],
    gains: Gains<R>,
    tr: &Trig<R>,
    central: [R; 2],
) -> Torques<R> {
    let x = tracking_state(r, phi, dphi, gains.kp, gains.kd, gains.feedforward);
    inertial_with_central_field(k, p, &x, tr, central)
}

/// The state at which the computed-torque law evaluates the controller's inverse dynamics:
/// the actual angles `phi` and rates `dphi` with the commanded acceleration
/// `a = phi_ref'' [if feedforward] + kd e' + kp e`, `e = phi_ref - phi`, where `r` is the
/// reference's state. Inverse dynamics is linear in the accelerations, so its torques at this
/// state are `Mhat(phi) a + hhat(phi, phi', t)`.
#[inline(always)]
pub fn tracking_state<R: Real>(
    r: &State<R>,
    phi: [R; 2],
    dphi: [R; 2],
    kp: R,
    kd: R,
    feedforward: bool,
) -> State<R> {
    let (ff1, ff2) = if feedforward {
        (r.ddphi1, r.ddphi2)
    } else {
        (R::splat(0.0), R::splat(0.0))
    };
    State {
        phi1: phi[0],
        phi2: phi[1],
        dphi1: dphi[0],
        dphi2: dphi[1],
        ddphi1: ff1 + kd * (r.dphi1 - dphi[0]) + kp * (r.phi1 - phi[0]),
        ddphi2: ff2 + kd * (r.dphi2 - dphi[1]) + kp * (r.phi2 - phi[1]),
    }
}

/// Linear or cubic Hermite (Catmull-Rom slopes) interpolation of `(ts, ys)` at `t`, held
/// constant outside `[ts[0], ts[last]]`.
pub fn interpolate(ts: &[f64], ys: &[f64], t: f64, cubic: bool) -> f64 {
    let n = ts.len();
    if n == 1 || t <= ts[0] {
        return ys[0];
    }
    if t >= ts[n - 1] {
        return ys[n - 1];
    }
    let i = ts.partition_point(|&x| x <= t) - 1; // ts[i] <= t < ts[i+1]
    let h = ts[i + 1] - ts[i];
    let s = (t - ts[i]) / h;
    if !cubic {
        return ys[i] + s * (ys[i + 1] - ys[i]);
    }
    let slope = |j: usize| {
        let (a, b) = (j.saturating_sub(1), (j + 1).min(n - 1));
        (ys[b] - ys[a]) / (ts[b] - ts[a])
    };
    let (m0, m1) = (slope(i) * h, slope(i + 1) * h);
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * ys[i]
        + (s3 - 2.0 * s2 + s) * m0
        + (-2.0 * s3 + 3.0 * s2) * ys[i + 1]
        + (s3 - s2) * m1
}
