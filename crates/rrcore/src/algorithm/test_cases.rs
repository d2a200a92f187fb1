//! Cases the algorithms' tests share (test builds only): one spread of joint states, a
//! general arm and platform, the tolerance the two formulations agree to, and the harmonic
//! oscillator the integrators are checked on.

use super::integrate::{Ode, Tolerances};
use crate::model::{Arm, Platform, State};

/// `n` deterministic joint states spread over several turns and rates (no RNG crate needed).
pub(crate) fn sample_states(n: usize) -> Vec<State<f64>> {
    (0..n)
        .map(|i| {
            let x = i as f64;
            State {
                phi1: (0.37 * x).sin() * 3.0,
                phi2: (0.91 * x + 1.0).cos() * 3.0,
                dphi1: (1.3 * x).sin() * 2.0,
                dphi2: (0.7 * x).cos() * 4.0,
                ddphi1: (2.1 * x).sin() * 10.0,
                ddphi2: (1.9 * x).cos() * 10.0,
            }
        })
        .collect()
}

/// An arm with no symmetry: centres off the middles, inertias not a bar's, a payload.
pub(crate) fn general_arm() -> Arm {
    Arm {
        l1: 1.2,
        l2: 0.8,
        m1: 2.0,
        m2: 0.7,
        c1: 0.5,
        c2: 0.45,
        j1: 0.3,
        j2: 0.05,
        payload: 0.3,
    }
}

/// A platform with every effect: rate, rate change, offset, an oblique field and an inertia.
pub(crate) fn general_platform() -> Platform {
    Platform {
        omega: 1.7,
        omega_dot: -0.4,
        radius: 2.5,
        gx: 1.0,
        gy: -9.81,
        spin_duration: 0.0,
        central_mu: 0.0,
        inertia: 3.0,
    }
}

/// A central field where its gradient matters: Earth's gravitational parameter (m^3/s^2)
/// and a station orbit's radius (m).
pub(crate) const EARTH_ORBIT: (f64, f64) = (crate::model::platform::MU_EARTH, 6771e3);

/// Pairs of joint angles `(phi1, phi2)` spread over the turn.
pub(crate) const ANGLE_PAIRS: [(f64, f64); 3] = [(0.3, -1.2), (2.0, 0.4), (-2.5, 3.0)];

/// Whether two formulations of one quantity of size `scale` agree to rounding.
pub(crate) fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-13 * scale.max(1.0)
}

/// `y'' = -y` as a first-order system: `y = (cos t, -sin t)` from `(1, 0)`.
pub(crate) struct Osc;

impl Ode<2> for Osc {
    fn rhs(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
        [y[1], -y[0]]
    }
}

/// `n` equally spaced times from 0 to `end`.
pub(crate) fn times(n: usize, end: f64) -> Vec<f64> {
    (0..n).map(|i| end * i as f64 / (n - 1) as f64).collect()
}

/// The tolerances the integrators are held to on the oscillator: `rtol` from loose to tight,
/// `atol` a hundredth of it (the solution is of order one).
pub(crate) fn oscillator_tolerances() -> [Tolerances; 3] {
    [1e-6, 1e-9, 1e-12].map(|rtol| Tolerances {
        rtol,
        atol: rtol * 1e-2,
        ..Tolerances::default()
    })
}
