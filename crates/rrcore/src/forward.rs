//! Forward dynamics: how the arm moves under given motor torques.
//!
//! The joint accelerations come from the platform-frame equations of docs/theory.md §10.1 (relative
//! terms plus transport, Coriolis, Euler, origin and field forces) solved as a 2x2 system in the
//! mass matrix. The torque sources are evaluated here, in Rust, at every stage of every step.

use crate::batch::{
    at, check_reach, check_times, design_params, extreme_hint, first_nonfinite, ArmColumns,
    CycloidalColumns, NonFiniteAt, PlatformColumns,
};
use crate::error::{checked_len, try_vec, Error, Result, Stop, NEVER};
use crate::gradient::gradient;
use crate::integrate::{dopri5, rk4, Failure, Ode, Stats, Tolerances, INTERRUPTED};
use crate::inverse::{
    inertial, inertial_with_gradient, platform_terms_with_gradient, Torques, Trig,
};
use crate::model::{platform_state, Arm, Coeffs, Platform, PlatformState, Spin};
use crate::motion::{Cycloidal, State};
use crate::real::{fast_sin_cos, Lanes, Real};
use crate::simd;
use rayon::prelude::*;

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
fn accelerations_trig<R: Real>(
    k: &Coeffs<R>,
    p: &PlatformState<R>,
    tr: &Trig<R>,
    phi: [R; 2],
    dphi: [R; 2],
    m: Torques<R>,
    grad: [R; 2],
) -> [R; 2] {
    let zero = R::splat(0.0);
    let x = State {
        phi1: phi[0],
        phi2: phi[1],
        dphi1: dphi[0],
        dphi2: dphi[1],
        ddphi1: zero,
        ddphi2: zero,
    };
    // Motor torques that would hold the arm at zero acceleration, in motor form.
    let h = platform_terms_with_gradient(k, p, &x, tr, grad).total();
    let r1 = (m.m1 - h.m1) - (m.m2 - h.m2);
    let r2 = m.m2 - h.m2;
    let a12c = k.a12 * tr.c;
    let det = k.a11 * k.a22 - a12c * a12c;
    [
        (k.a22 * r1 - a12c * r2) / det,
        (k.a11 * r2 - a12c * r1) / det,
    ]
}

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

/// Fills `row[4]` with the Jacobi integral of the states in `row[0..4]` at the times `t`,
/// [`JACOBI_LANES`] times at a time.
#[inline(always)]
fn jacobi_series(k: &Coeffs<f64>, p: &Platform, t: &[f64], row: &mut [&mut [f64]]) {
    const W: usize = JACOBI_LANES;
    let kl = k.splat::<Lanes<W>>();
    for jb in (0..t.len()).step_by(W) {
        let m = W.min(t.len() - jb);
        let lane = |c: &[f64]| Lanes::<W>::from_fn(|l| c[jb + l.min(m - 1)]);
        let ps = p.state_at(lane(t));
        let h = jacobi(
            &kl,
            &ps,
            [lane(row[0]), lane(row[1])],
            [lane(row[2]), lane(row[3])],
        );
        row[4][jb..jb + m].copy_from_slice(&h.0[..m]);
    }
}

/// Time samples per block in [`jacobi_series`].
const JACOBI_LANES: usize = 8;

/// Where the motor torques come from, over a batch.
#[derive(Debug, Clone, Copy)]
pub enum TorqueColumns<'a> {
    /// No torque: free motion.
    Zero,
    /// The inverse-dynamics torques of a law, planned for the given arm and platform (which may
    /// differ from the simulated ones).
    Feedforward {
        /// The planned motion.
        law: CycloidalColumns<'a>,
        /// The arm the torques were planned for.
        arm: ArmColumns<'a>,
        /// The platform the torques were planned for.
        platform: PlatformColumns<'a>,
    },
    /// Sampled torques at times `t` (increasing): `m1`, `m2` hold `t.len()` values (shared) or
    /// `n * t.len()`; linear or cubic (Catmull-Rom) interpolation, held constant outside.
    Sampled {
        /// Sample times.
        t: &'a [f64],
        /// Motor torque at O.
        m1: &'a [f64],
        /// Motor torque at A.
        m2: &'a [f64],
        /// Cubic Hermite interpolation instead of linear.
        cubic: bool,
    },
    /// Computed-torque control about a reference law, all of it from the controller's model
    /// (`arm`, `platform`) at the actual state `(phi, phi')` and time `t`:
    /// `M = Mhat(phi) a + hhat(phi, phi', t)` with `a = phi_ref'' + kd e' + kp e`,
    /// `e = phi_ref - phi` (absolute angles), i.e. the model's inverse dynamics at
    /// `(phi, phi', a)` (see [`tracking_state`]). `hhat` is everything but the mass-matrix term
    /// (Coriolis-centrifugal, transport, Euler, origin, field, gravity gradient), in motor
    /// torques. With an exact model the error obeys `e'' + kd e' + kp e = 0`. Without
    /// `feedforward` the reference acceleration is dropped from `a` (`a = kd e' + kp e`, the
    /// model's linearization kept): then `e'' + kd e' + kp e = phi_ref''`.
    Tracking {
        /// The reference motion.
        law: CycloidalColumns<'a>,
        /// The controller's model of the arm.
        arm: ArmColumns<'a>,
        /// The controller's model of the platform.
        platform: PlatformColumns<'a>,
        /// Proportional gain (1/s^2).
        kp: &'a [f64],
        /// Derivative gain (1/s).
        kd: &'a [f64],
        /// Include the reference acceleration `phi_ref''` in the commanded acceleration.
        feedforward: bool,
    },
}

/// One design's torque source.
#[derive(Debug, Clone, Copy)]
enum Source<'a> {
    Zero,
    Feedforward(Cycloidal, Arm, Platform),
    Sampled(&'a [f64], &'a [f64], &'a [f64], bool),
    Tracking(Cycloidal, Arm, Platform, f64, f64, bool),
}

/// The law's state at `t` by the polynomial `sin_cos` (scalar kernels run dispatched).
#[inline(always)]
fn law_state(law: &Cycloidal, t: f64) -> State<f64> {
    law.state_from(t, fast_sin_cos(law.w0 * t))
}

/// The gravity gradient's generalized forces on `arm` (zero for a uniform field).
#[inline(always)]
fn gradient_forces(arm: &Arm, p: &Platform, phi1: f64, phi2: f64) -> [f64; 2] {
    if p.gradient_mu == 0.0 {
        [0.0, 0.0]
    } else {
        gradient(arm, p.radius, p.gradient_mu, phi1, phi2).0
    }
}

/// The inverse-dynamics torques of state `x` at time `t`, planned for `arm` on `p`.
#[inline(always)]
fn planned(arm: &Arm, p: &Platform, x: &State<f64>, t: f64) -> Torques<f64> {
    planned_trig(arm, p, x, &Trig::fast(x.phi1, x.phi2), t)
}

/// [`planned`] with the angles' trigonometry already at hand.
#[inline(always)]
fn planned_trig(arm: &Arm, p: &Platform, x: &State<f64>, tr: &Trig<f64>, t: f64) -> Torques<f64> {
    let grad = gradient_forces(arm, p, x.phi1, x.phi2);
    inertial_with_gradient(&arm.coeffs(), &p.state_at(t), x, tr, grad)
}

/// The state at which the computed-torque law evaluates the controller's inverse dynamics:
/// the actual angles `phi` and rates `dphi` with the commanded acceleration
/// `a = phi_ref'' [if feedforward] + kd e' + kp e`, `e = phi_ref - phi`, where `r` is the
/// reference's state. Inverse dynamics is linear in the accelerations, so its torques at this
/// state are `Mhat(phi) a + hhat(phi, phi', t)`.
#[inline(always)]
fn tracking_state<R: Real>(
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
fn interpolate(ts: &[f64], ys: &[f64], t: f64, cubic: bool) -> f64 {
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

impl Source<'_> {
    /// The motor torques at time `t`, state `y` (whose angles' trigonometry is `tr`).
    #[inline(always)]
    fn torque(&self, t: f64, y: &[f64; 5], tr: &Trig<f64>) -> Torques<f64> {
        match *self {
            Source::Zero => Torques { m1: 0.0, m2: 0.0 },
            Source::Feedforward(law, plan_arm, plan_p) => {
                planned(&plan_arm, &plan_p, &law_state(&law, t), t)
            }
            Source::Sampled(ts, m1, m2, cubic) => Torques {
                m1: interpolate(ts, m1, t, cubic),
                m2: interpolate(ts, m2, t, cubic),
            },
            Source::Tracking(law, plan_arm, plan_p, kp, kd, ff) => {
                let r = law_state(&law, t);
                let x = tracking_state(&r, [y[0], y[1]], [y[2], y[3]], kp, kd, ff);
                planned_trig(&plan_arm, &plan_p, &x, tr, t)
            }
        }
    }
}

/// One design's equations of motion, with the cumulative motor work as a fifth state:
/// `y = [phi1, phi2, phi1', phi2', work]`.
struct System<'a> {
    arm: Arm,
    k: Coeffs<f64>,
    platform: Platform,
    source: Source<'a>,
}

impl Ode<5> for System<'_> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 5]) -> [f64; 5] {
        let tr = Trig::fast(y[0], y[1]);
        let m = self.source.torque(t, y, &tr);
        let p = self.platform.state_at(t);
        let grad = gradient_forces(&self.arm, &self.platform, y[0], y[1]);
        let [a1, a2] = accelerations_trig(&self.k, &p, &tr, [y[0], y[1]], [y[2], y[3]], m, grad);
        [y[2], y[3], a1, a2, m.m1 * y[2] + m.m2 * (y[3] - y[2])]
    }
}

/// Designs integrated together by RK4, one per lane (the same steps for all). Lanes are
/// element-wise, so each design's result does not depend on its neighbours.
const RK4_LANES: usize = 8;

fn gather_coeffs<const W: usize>(c: &[Coeffs<f64>; W]) -> Coeffs<Lanes<W>> {
    Coeffs {
        a11: Lanes::from_fn(|l| c[l].a11),
        a12: Lanes::from_fn(|l| c[l].a12),
        a22: Lanes::from_fn(|l| c[l].a22),
        k1: Lanes::from_fn(|l| c[l].k1),
        k2: Lanes::from_fn(|l| c[l].k2),
    }
}

/// The platforms of the lanes, as lanes of parameters (gathered once per group).
#[derive(Clone, Copy)]
struct PlatformLanes<const W: usize> {
    omega: Lanes<W>,
    omega_dot: Lanes<W>,
    radius: Lanes<W>,
    gx: Lanes<W>,
    gy: Lanes<W>,
    /// Present when any lane spins up (lanes at a constant rate have `on = 0`).
    spin: Option<Spin<Lanes<W>>>,
}

impl<const W: usize> PlatformLanes<W> {
    fn gather(p: &[Platform; W]) -> Self {
        let spins = p.iter().any(|p| p.spin_duration > 0.0);
        PlatformLanes {
            omega: Lanes::from_fn(|l| p[l].omega),
            omega_dot: Lanes::from_fn(|l| p[l].omega_dot),
            radius: Lanes::from_fn(|l| p[l].radius),
            gx: Lanes::from_fn(|l| p[l].gx),
            gy: Lanes::from_fn(|l| p[l].gy),
            spin: spins.then(|| Spin {
                // Any positive duration serves the lanes that do not spin (they are blended out).
                duration: Lanes::from_fn(|l| {
                    if p[l].spin_duration > 0.0 {
                        p[l].spin_duration
                    } else {
                        1.0
                    }
                }),
                on: Lanes::from_fn(|l| if p[l].spin_duration > 0.0 { 1.0 } else { 0.0 }),
            }),
        }
    }
}

#[inline(always)]
fn gather_platform<const W: usize>(p: &PlatformLanes<W>, t: f64) -> PlatformState<Lanes<W>> {
    platform_state(
        p.omega,
        p.omega_dot,
        p.radius,
        p.gx,
        p.gy,
        p.spin,
        Lanes::splat(t),
    )
}

#[inline(always)]
fn gather_law<const W: usize>(laws: &[Cycloidal; W], t: f64) -> State<Lanes<W>> {
    let s: [State<f64>; W] = std::array::from_fn(|l| laws[l].state(t));
    State {
        phi1: Lanes::from_fn(|l| s[l].phi1),
        phi2: Lanes::from_fn(|l| s[l].phi2),
        dphi1: Lanes::from_fn(|l| s[l].dphi1),
        dphi2: Lanes::from_fn(|l| s[l].dphi2),
        ddphi1: Lanes::from_fn(|l| s[l].ddphi1),
        ddphi2: Lanes::from_fn(|l| s[l].ddphi2),
    }
}

/// The law-based torque sources, for a group of lanes.
#[derive(Clone, Copy)]
enum LaneSource<const W: usize> {
    Zero,
    /// Law, planned coefficients and platforms (the controller's model, with Tracking); with
    /// Tracking, gains and the feedforward flag.
    Law {
        laws: [Cycloidal; W],
        plan_k: Coeffs<Lanes<W>>,
        plan_p: PlatformLanes<W>,
        gains: Option<(Lanes<W>, Lanes<W>, bool)>,
    },
}

struct LaneSystem<const W: usize> {
    k: Coeffs<Lanes<W>>,
    platforms: PlatformLanes<W>,
    source: LaneSource<W>,
}

impl<const W: usize> Ode<5, Lanes<W>> for LaneSystem<W> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[Lanes<W>; 5]) -> [Lanes<W>; 5] {
        let tr = Trig::new(y[0], y[1]);
        let zero = Lanes::splat(0.0);
        let m = match &self.source {
            LaneSource::Zero => Torques { m1: zero, m2: zero },
            LaneSource::Law {
                laws,
                plan_k,
                plan_p,
                gains,
            } => {
                let x = gather_law(laws, t);
                let pp = gather_platform(plan_p, t);
                match gains {
                    None => inertial(plan_k, &pp, &x, &Trig::new(x.phi1, x.phi2)),
                    Some((kp, kd, ff)) => {
                        let phi = [y[0], y[1]];
                        let u = tracking_state(&x, phi, [y[2], y[3]], *kp, *kd, *ff);
                        inertial(plan_k, &pp, &u, &tr)
                    }
                }
            }
        };
        let p = gather_platform(&self.platforms, t);
        let no_gradient = [zero, zero];
        let [a1, a2] =
            accelerations_trig(&self.k, &p, &tr, [y[0], y[1]], [y[2], y[3]], m, no_gradient);
        [y[2], y[3], a1, a2, m.m1 * y[2] + m.m2 * (y[3] - y[2])]
    }
}

/// One design's six output series (phi1, phi2, phi1', phi2', H, work), `T` values each.
type Row<'c> = [&'c mut [f64]; 6];

/// Names of the output series, in the order of [`SimOut::series`].
pub const SERIES_NAMES: [&str; 6] = ["phi1", "phi2", "dphi1", "dphi2", "H", "work"];

/// One group of lanes: RK4 over designs `first .. first + rows.len()`.
struct Rk4Group<'a, 'b, 'c> {
    batch: &'a SimBatch<'a>,
    first: usize,
    step: Option<f64>,
    max_steps: u64,
    stop: &'a Stop,
    rows: &'b mut [Row<'c>],
}

impl Rk4Group<'_, '_, '_> {
    /// The lane designs (the last design repeated to fill the group).
    fn designs(&self) -> [usize; RK4_LANES] {
        let last = self.first + self.rows.len() - 1;
        std::array::from_fn(|l| (self.first + l).min(last))
    }
}

impl simd::Kernel for Rk4Group<'_, '_, '_> {
    type Output = std::result::Result<Stats, (usize, Failure)>;
    #[inline(always)]
    fn run(self) -> Self::Output {
        let b = self.designs();
        let batch = self.batch;
        let arms: [Coeffs<f64>; RK4_LANES] = std::array::from_fn(|l| batch.arm.get(b[l]).coeffs());
        let platforms: [Platform; RK4_LANES] = std::array::from_fn(|l| batch.platform.get(b[l]));
        // The planned law, arm and platform of the lanes (Feedforward and Tracking alike).
        let law_source =
            |law: &CycloidalColumns, arm: &ArmColumns, platform: &PlatformColumns, gains| {
                LaneSource::Law {
                    laws: std::array::from_fn(|l| law.get(b[l])),
                    plan_k: gather_coeffs(&std::array::from_fn(|l| arm.get(b[l]).coeffs())),
                    plan_p: PlatformLanes::gather(&std::array::from_fn(|l| platform.get(b[l]))),
                    gains,
                }
            };
        let source = match &batch.torque {
            TorqueColumns::Feedforward { law, arm, platform } => {
                law_source(law, arm, platform, None)
            }
            TorqueColumns::Tracking {
                law,
                arm,
                platform,
                kp,
                kd,
                feedforward,
            } => {
                let kp = Lanes::from_fn(|l| at(kp, b[l]));
                let kd = Lanes::from_fn(|l| at(kd, b[l]));
                law_source(law, arm, platform, Some((kp, kd, *feedforward)))
            }
            _ => LaneSource::Zero,
        };
        let sys = LaneSystem {
            k: gather_coeffs(&arms),
            platforms: PlatformLanes::gather(&platforms),
            source,
        };
        let y0 = [
            Lanes::from_fn(|l| at(batch.q0[0], b[l])),
            Lanes::from_fn(|l| at(batch.q0[1], b[l])),
            Lanes::from_fn(|l| at(batch.dq0[0], b[l])),
            Lanes::from_fn(|l| at(batch.dq0[1], b[l])),
            Lanes::splat(0.0),
        ];
        let rows = self.rows;
        // The callback only scatters the lanes (closures are compiled apart from the
        // dispatched kernel); H is computed after, in time lanes, by the kernel itself.
        let result = rk4(
            &sys,
            batch.t,
            y0,
            self.step,
            self.max_steps,
            self.stop,
            |j, y| {
                for (l, row) in rows.iter_mut().enumerate() {
                    for i in 0..4 {
                        row[i][j] = y[i].0[l];
                    }
                    row[5][j] = y[4].0[l];
                }
            },
        );
        for (row, (k, p)) in rows.iter_mut().zip(arms.iter().zip(platforms.iter())) {
            jacobi_series(k, p, batch.t, &mut row[..]);
        }
        result.map_err(|f| (self.first + f.lane, f))
    }
}

/// One design integrated by itself (dopri5, sampled torques, the gravity gradient), run
/// dispatched so its polynomial `sin_cos` uses hardware FMA.
struct ScalarDesign<'a, 'b, 'c> {
    batch: &'a SimBatch<'a>,
    method: Method,
    stop: &'a Stop,
    b: usize,
    row: &'b mut Row<'c>,
}

impl simd::Kernel for ScalarDesign<'_, '_, '_> {
    type Output = std::result::Result<Stats, Failure>;
    #[inline(always)]
    fn run(self) -> Self::Output {
        let (batch, b, row) = (self.batch, self.b, self.row);
        let arm = batch.arm.get(b);
        let sys = System {
            arm,
            k: arm.coeffs(),
            platform: batch.platform.get(b),
            source: batch.source(b),
        };
        let y0 = [
            at(batch.q0[0], b),
            at(batch.q0[1], b),
            at(batch.dq0[0], b),
            at(batch.dq0[1], b),
            0.0,
        ];
        let write = |j: usize, y: &[f64; 5]| {
            let p = sys.platform.state_at(batch.t[j]);
            let mut h = jacobi(&sys.k, &p, [y[0], y[1]], [y[2], y[3]]);
            if sys.platform.gradient_mu != 0.0 {
                let pl = &sys.platform;
                h += gradient(&sys.arm, pl.radius, pl.gradient_mu, y[0], y[1]).1;
            }
            for (buf, v) in row.iter_mut().zip([y[0], y[1], y[2], y[3], h, y[4]]) {
                buf[j] = v;
            }
        };
        match self.method {
            Method::Rk4 { step, max_steps } => {
                rk4(&sys, batch.t, y0, step, max_steps, self.stop, write)
            }
            Method::Dopri5(tol) => dopri5(&sys, batch.t, y0, &tol, self.stop, write),
        }
    }
}

/// Which integrator, with its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Classic RK4; `step` refines the spacing of the output times.
    Rk4 {
        /// Largest step (default: the output spacing).
        step: Option<f64>,
        /// Most steps allowed (over all the output intervals); more needed is an error before
        /// any step is taken.
        max_steps: u64,
    },
    /// Adaptive Dormand–Prince 5(4) with dense output.
    Dopri5(Tolerances),
}

/// A batch of `n` designs to simulate over the output times `t`.
#[derive(Debug, Clone, Copy)]
pub struct SimBatch<'a> {
    /// Number of designs.
    pub n: usize,
    /// The simulated arms.
    pub arm: ArmColumns<'a>,
    /// The simulated platforms.
    pub platform: PlatformColumns<'a>,
    /// The motor torques.
    pub torque: TorqueColumns<'a>,
    /// Initial angles `[phi1, phi2]` (columns of length 1 or n).
    pub q0: [&'a [f64]; 2],
    /// Initial rates `[phi1', phi2']` (columns of length 1 or n).
    pub dq0: [&'a [f64]; 2],
    /// Output times, strictly increasing.
    pub t: &'a [f64],
}

/// Output buffers of [`simulate`], each `n * T` values (design-major).
#[derive(Debug)]
pub struct SimOut<'a> {
    /// phi1, phi2, phi1', phi2', the Jacobi integral H and the cumulative motor work.
    pub series: [&'a mut [f64]; 6],
}

fn finite_column(name: &str, col: &[f64], n: usize) -> Result<()> {
    if col.len() != 1 && col.len() != n {
        return Err(Error::Shape {
            name: name.into(),
            got: col.len(),
            expected: format!("1 or {n}"),
        });
    }
    match col.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Error::Parameter {
            name: name.into(),
            value: col[i],
            index: Some(i),
            reason: "must be finite",
        }),
        None => Ok(()),
    }
}

impl SimBatch<'_> {
    /// Checks every input; after this only the integration itself can fail.
    pub fn validate(&self, method: &Method) -> Result<()> {
        let n = self.n;
        if n == 0 {
            return Err(Error::Shape {
                name: "batch".into(),
                got: 0,
                expected: "at least one design".into(),
            });
        }
        check_times("t", self.t, 1)?;
        checked_len(n, self.t.len(), "the designs' time series")?;
        self.arm.validate(n)?;
        self.platform.validate(n)?;
        check_reach(&self.arm, &self.platform, n)?;
        for (name, col) in [("q0[0]", self.q0[0]), ("q0[1]", self.q0[1])] {
            finite_column(name, col, n)?;
        }
        for (name, col) in [("dq0[0]", self.dq0[0]), ("dq0[1]", self.dq0[1])] {
            finite_column(name, col, n)?;
        }
        match self.torque {
            TorqueColumns::Zero => {}
            TorqueColumns::Feedforward { law, arm, platform } => {
                law.validate(n)?;
                arm.validate(n)?;
                platform.validate(n)?;
                check_reach(&arm, &platform, n)?;
            }
            TorqueColumns::Sampled { t, m1, m2, .. } => {
                check_times("torque.t", t, 1)?;
                let all = checked_len(n, t.len(), "the sampled torques")?;
                for (name, col) in [("torque.M1", m1), ("torque.M2", m2)] {
                    if col.len() != t.len() && col.len() != all {
                        return Err(Error::Shape {
                            name: name.into(),
                            got: col.len(),
                            expected: format!("{} or {all}", t.len()),
                        });
                    }
                    if let Some(i) = col.iter().position(|v| !v.is_finite()) {
                        return Err(Error::Parameter {
                            name: name.into(),
                            value: col[i],
                            index: Some(i),
                            reason: "must be finite",
                        });
                    }
                }
            }
            TorqueColumns::Tracking {
                law,
                arm,
                platform,
                kp,
                kd,
                ..
            } => {
                law.validate(n)?;
                arm.validate(n)?;
                platform.validate(n)?;
                finite_column("kp", kp, n)?;
                finite_column("kd", kd, n)?;
            }
        }
        match method {
            Method::Rk4 { step: Some(h), .. } if !(h.is_finite() && *h > 0.0) => {
                Err(Error::parameter("step", *h, "must be positive and finite"))
            }
            Method::Rk4 { max_steps: 0, .. } => {
                Err(Error::parameter("max_steps", 0.0, "must be at least 1"))
            }
            Method::Dopri5(tol) => {
                let positive = |name: &str, v: f64| {
                    if v.is_finite() && v > 0.0 {
                        Ok(())
                    } else {
                        Err(Error::parameter(name, v, "must be positive and finite"))
                    }
                };
                positive("rtol", tol.rtol)?;
                positive("atol", tol.atol)?;
                if tol.max_step.is_nan() || tol.max_step <= 0.0 {
                    return Err(Error::parameter(
                        "max_step",
                        tol.max_step,
                        "must be positive",
                    ));
                }
                if !(tol.min_step >= 0.0 && tol.min_step.is_finite()) {
                    return Err(Error::parameter(
                        "min_step",
                        tol.min_step,
                        "must be non-negative",
                    ));
                }
                if tol.max_steps == 0 {
                    return Err(Error::parameter("max_steps", 0.0, "must be at least 1"));
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    fn source(&self, b: usize) -> Source<'_> {
        match self.torque {
            TorqueColumns::Zero => Source::Zero,
            TorqueColumns::Feedforward { law, arm, platform } => {
                Source::Feedforward(law.get(b), arm.get(b), platform.get(b))
            }
            TorqueColumns::Sampled { t, m1, m2, cubic } => {
                let row = |c: &'_ [f64]| -> (usize, usize) {
                    if c.len() == t.len() {
                        (0, t.len())
                    } else {
                        (b * t.len(), (b + 1) * t.len())
                    }
                };
                let (a1, e1) = row(m1);
                let (a2, e2) = row(m2);
                Source::Sampled(t, &m1[a1..e1], &m2[a2..e2], cubic)
            }
            TorqueColumns::Tracking {
                law,
                arm,
                platform,
                kp,
                kd,
                feedforward,
            } => Source::Tracking(
                law.get(b),
                arm.get(b),
                platform.get(b),
                at(kp, b),
                at(kd, b),
                feedforward,
            ),
        }
    }
}

/// Integrates every design of the batch (in parallel, one design per task), writing the output
/// series; returns each design's step counts. The first failing design (lowest index) is
/// reported as [`Error::Integration`]; a non-finite output value (e.g. the Jacobi integral of
/// an extreme platform rate) as [`Error::NonFinite`].
pub fn simulate(batch: &SimBatch<'_>, method: Method, out: SimOut<'_>) -> Result<Vec<Stats>> {
    simulate_until(batch, method, out, &NEVER)
}

/// The first non-finite value of a design's output row, as a flat sample index.
fn row_nonfinite(b: usize, nt: usize, row: &Row<'_>) -> Option<NonFiniteAt> {
    row.iter().enumerate().find_map(|(i, buf)| {
        first_nonfinite(buf).map(|j| NonFiniteAt {
            index: b * nt + j,
            buf: i,
            value: buf[j],
        })
    })
}

/// What went wrong first (lowest design index) over the parallel tasks.
#[derive(Default)]
struct FirstProblem {
    failure: Option<(usize, Failure)>,
    nonfinite: Option<NonFiniteAt>,
}

impl FirstProblem {
    fn fail(&mut self, b: usize, f: Failure) {
        if self.failure.as_ref().is_none_or(|(i, _)| b < *i) {
            self.failure = Some((b, f));
        }
    }

    fn bad(&mut self, at: NonFiniteAt) {
        if self
            .nonfinite
            .is_none_or(|g| (at.index, at.buf) < (g.index, g.buf))
        {
            self.nonfinite = Some(at);
        }
    }
}

/// [`simulate`], stopping early with [`Error::Cancelled`] once `stop` is raised.
pub fn simulate_until(
    batch: &SimBatch<'_>,
    method: Method,
    out: SimOut<'_>,
    stop: &Stop,
) -> Result<Vec<Stats>> {
    batch.validate(&method)?;
    let (n, nt) = (batch.n, batch.t.len());
    let len = checked_len(n, nt, "the simulation's series")?;
    for buf in out.series.iter() {
        if buf.len() != len {
            return Err(Error::Shape {
                name: "series".into(),
                got: buf.len(),
                expected: len.to_string(),
            });
        }
    }
    let mut rows: Vec<Row<'_>> = try_vec(n, "the simulation's rows")?;
    let mut parts = out.series.map(|s| s.chunks_mut(nt));
    for _ in 0..n {
        // Every series holds n rows of nt values (checked above).
        rows.push(parts.each_mut().map(|p| p.next().unwrap_or_default()));
    }
    let mut stats: Vec<Stats> = try_vec(n, "the step counts")?;
    stats.resize(n, Stats::default());
    let problem = std::sync::Mutex::new(FirstProblem::default());
    let report = |f: &dyn Fn(&mut FirstProblem)| {
        // Rare (an error follows), so a lock is fine.
        f(&mut problem.lock().unwrap_or_else(|e| e.into_inner()))
    };
    // The lanes take the common case; sampled torques and the gravity gradient (per-sample
    // table lookups, per-lane quadrature) keep the scalar path.
    let plan_gradient = match batch.torque {
        TorqueColumns::Feedforward { platform, .. } | TorqueColumns::Tracking { platform, .. } => {
            platform.has_gradient()
        }
        _ => false,
    };
    let lanes = matches!(method, Method::Rk4 { .. })
        && !matches!(batch.torque, TorqueColumns::Sampled { .. })
        && !batch.platform.has_gradient()
        && !plan_gradient;
    if let (true, Method::Rk4 { step, max_steps }) = (lanes, method) {
        // RK4 with a law-based (or no) torque: groups of designs in vector lanes.
        rows.par_chunks_mut(RK4_LANES)
            .zip(stats.par_chunks_mut(RK4_LANES))
            .enumerate()
            .for_each(|(g, (rows, stats))| {
                let first = g * RK4_LANES;
                if stop.raised() {
                    return;
                }
                let r = simd::dispatch(Rk4Group {
                    batch,
                    first,
                    step,
                    max_steps,
                    stop,
                    rows,
                });
                match r {
                    Ok(s) => stats.fill(s),
                    Err((b, f)) => report(&|p| p.fail(b, f.clone())),
                }
                for (l, row) in rows.iter().enumerate() {
                    if let Some(at) = row_nonfinite(first + l, nt, row) {
                        report(&|p| p.bad(at));
                        break;
                    }
                }
            });
    } else {
        rows.par_iter_mut()
            .zip(stats.par_iter_mut())
            .enumerate()
            .for_each(|(b, (row, stats))| {
                if stop.raised() {
                    return;
                }
                let r = simd::dispatch(ScalarDesign {
                    batch,
                    method,
                    stop,
                    b,
                    row,
                });
                match r {
                    Ok(s) => *stats = s,
                    Err(f) => report(&|p| p.fail(b, f.clone())),
                }
                if let Some(at) = row_nonfinite(b, nt, row) {
                    report(&|p| p.bad(at));
                }
            });
    }
    stop.check()?;
    let problem = problem.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some((index, f)) = problem.failure {
        if f.reason == INTERRUPTED {
            return Err(Error::Cancelled);
        }
        let (arm, p) = (batch.arm.get(index), batch.platform.get(index));
        let hint = extreme_hint(&design_params(&arm, &p), Some(&arm), Some(&p));
        let reason = if hint.starts_with("extreme") {
            format!("{}; {hint}", f.reason)
        } else {
            f.reason
        };
        return Err(Error::Integration {
            index,
            t: f.t,
            reason,
        });
    }
    if let Some(at) = problem.nonfinite {
        let (b, j) = (at.index / nt, at.index % nt);
        let (arm, p) = (batch.arm.get(b), batch.platform.get(b));
        return Err(Error::NonFinite {
            output: SERIES_NAMES[at.buf],
            value: at.value,
            design: b,
            sample: j,
            t: batch.t[j],
            hint: extreme_hint(&design_params(&arm, &p), Some(&arm), Some(&p)),
        });
    }
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Arm;

    #[test]
    fn accelerations_invert_the_inverse_dynamics() {
        let arm = Arm {
            l1: 1.1,
            l2: 0.7,
            m1: 1.5,
            m2: 0.8,
            c1: 0.4,
            c2: 0.3,
            j1: 0.1,
            j2: 0.02,
            payload: 0.3,
        };
        let k = arm.coeffs();
        let p = Platform {
            omega: 1.3,
            omega_dot: 0.2,
            radius: 2.0,
            gx: 0.5,
            gy: -9.81,
            spin_duration: 0.0,
            gradient_mu: 0.0,
        }
        .state_at(0.7);
        for i in 0..40 {
            let x = i as f64;
            let s = State {
                phi1: (0.3 * x).sin() * 3.0,
                phi2: (0.8 * x).cos() * 3.0,
                dphi1: (1.1 * x).cos() * 2.0,
                dphi2: (0.5 * x).sin() * 4.0,
                ddphi1: (1.7 * x).sin() * 20.0,
                ddphi2: (2.3 * x).cos() * 20.0,
            };
            let m = inertial(&k, &p, &s, &Trig::new(s.phi1, s.phi2));
            let a = accelerations(&k, &p, [s.phi1, s.phi2], [s.dphi1, s.dphi2], m);
            assert!(
                (a[0] - s.ddphi1).abs() < 1e-11 && (a[1] - s.ddphi2).abs() < 1e-11,
                "{a:?}"
            );
        }
    }

    #[test]
    fn computed_torque_with_the_exact_model_imposes_the_commanded_acceleration() {
        // M(phi) phi'' + h = Mhat a + hhat with Mhat = M, hhat = h: phi'' = a, in the scalar
        // source (with a central field) and in the lanes alike.
        let arm = Arm::homogeneous(1.0, 0.8, 2.0, 1.0);
        let k = arm.coeffs();
        let p = Platform {
            omega: 1.2,
            omega_dot: 0.3,
            radius: 3.0,
            gx: -5.0,
            gy: 1.0,
            spin_duration: 0.0,
            gradient_mu: 50.0,
        };
        let law = Cycloidal {
            a1: 1.0,
            a2: 2.0,
            w0: std::f64::consts::TAU,
        };
        let (kp, kd) = (100.0, 7.0);
        for i in 0..20 {
            let x = i as f64;
            let t = 0.05 * x;
            let y = [
                (0.3 * x).sin(),
                (0.7 * x).cos(),
                (1.1 * x).cos(),
                (0.5 * x).sin(),
                0.0,
            ];
            let r = law.state(t);
            let want = [
                r.ddphi1 + kd * (r.dphi1 - y[2]) + kp * (r.phi1 - y[0]),
                r.ddphi2 + kd * (r.dphi2 - y[3]) + kp * (r.phi2 - y[1]),
            ];
            let tr = Trig::fast(y[0], y[1]);
            let m = Source::Tracking(law, arm, p, kp, kd, true).torque(t, &y, &tr);
            let grad = gradient_forces(&arm, &p, y[0], y[1]);
            let ps = p.state_at(t);
            let a = accelerations_trig(&k, &ps, &tr, [y[0], y[1]], [y[2], y[3]], m, grad);
            assert!((a[0] - want[0]).abs() < 1e-11 && (a[1] - want[1]).abs() < 1e-11);
            // The lanes (uniform field: no gradient there).
            let uniform = Platform {
                gradient_mu: 0.0,
                ..p
            };
            let lanes = LaneSystem::<1> {
                k: k.splat(),
                platforms: PlatformLanes::gather(&[uniform]),
                source: LaneSource::Law {
                    laws: [law],
                    plan_k: k.splat(),
                    plan_p: PlatformLanes::gather(&[uniform]),
                    gains: Some((Lanes::splat(kp), Lanes::splat(kd), true)),
                },
            };
            let dy = lanes.rhs(t, &y.map(Lanes::splat));
            assert!((dy[2].0[0] - want[0]).abs() < 1e-11 && (dy[3].0[0] - want[1]).abs() < 1e-11);
        }
    }

    #[test]
    fn interpolation_is_exact_on_lines_and_cubics_hold_outside() {
        let ts = [0.0, 0.5, 1.5, 2.0];
        let ys = [1.0, 2.0, 4.0, 5.0]; // the line 1 + 2 t
        for cubic in [false, true] {
            for &t in &[0.1, 0.7, 1.2, 1.9] {
                assert!((interpolate(&ts, &ys, t, cubic) - (1.0 + 2.0 * t)).abs() < 1e-14);
            }
            assert_eq!(interpolate(&ts, &ys, -1.0, cubic), 1.0);
            assert_eq!(interpolate(&ts, &ys, 3.0, cubic), 5.0);
        }
    }

    fn free_batch<'a>(omega: &'a [f64], t: &'a [f64]) -> SimBatch<'a> {
        SimBatch {
            n: omega.len(),
            arm: ArmColumns::homogeneous(&[1.0], &[0.8], &[1.0], &[0.5]),
            platform: PlatformColumns::uniform(omega, &[0.5], &[0.0], &[-9.81]),
            torque: TorqueColumns::Zero,
            q0: [&[0.3], &[1.0]],
            dq0: [&[0.0], &[0.0]],
            t,
        }
    }

    fn sim(b: &SimBatch<'_>, method: Method, stop: &Stop) -> Result<Vec<Stats>> {
        let len = b.n * b.t.len();
        let mut series: Vec<Vec<f64>> = (0..6).map(|_| vec![0.0; len]).collect();
        let mut it = series.iter_mut();
        let series = std::array::from_fn(|_| it.next().unwrap().as_mut_slice());
        simulate_until(b, method, SimOut { series }, stop)
    }

    #[test]
    fn drivers_budget_cancel_and_name_extreme_designs() {
        let t: Vec<f64> = (0..11).map(|j| j as f64 / 10.0).collect();
        let omega = [1.0, 2.0, 1e200, 0.5];
        let rk4 = |step, max_steps| Method::Rk4 { step, max_steps };
        // Design 2 spins at 1e200 rad/s: both integrators fail on it, naming the rate.
        for method in [rk4(None, 1000), Method::Dopri5(Tolerances::default())] {
            match sim(&free_batch(&omega, &t), method, &NEVER).unwrap_err() {
                Error::Integration { index, reason, .. } => {
                    assert_eq!(index, 2);
                    assert!(reason.contains("omega = 1e200"), "{reason}");
                }
                e => panic!("{e}"),
            }
        }
        // 10 intervals of 0.1 with step 1e-3: 1000 steps per design, within a budget of 1000.
        let ok = [1.0, 2.0];
        let stats = sim(&free_batch(&ok, &t), rk4(Some(1e-3), 1000), &NEVER).unwrap();
        assert!(stats.iter().all(|s| s.accepted == 1000), "{stats:?}");
        let e = sim(&free_batch(&ok, &t), rk4(Some(1e-3), 999), &NEVER).unwrap_err();
        assert!(e.to_string().contains("max_steps = 999"), "{e}");
        // A raised flag stops both paths.
        let stop = Stop::new();
        stop.raise();
        for method in [
            rk4(Some(1e-9), u64::MAX),
            Method::Dopri5(Tolerances::default()),
        ] {
            let e = sim(&free_batch(&ok, &t), method, &stop).unwrap_err();
            assert_eq!(e, Error::Cancelled);
        }
    }
}
