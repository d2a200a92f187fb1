//! RK4 over a group of designs at once, one design per lane (the same steps for all; lanes
//! are element-wise, so each design's result does not depend on its neighbours).

use super::inputs::{Row, SimBatch, Times};
use crate::algorithm::accelerations::accelerations_trig;
use crate::algorithm::energy::jacobi;
use crate::algorithm::integrate::{rk4, Failure, Ode, Stats};
use crate::algorithm::inverse::{Torques, Trig};
use crate::algorithm::torque::{feedforward, tracking, Gains};
use crate::columns::at;
use crate::error::Stop;
use crate::lanes::real::{Lanes, Real};
use crate::lanes::simd;
use crate::model::{platform_state, Coeffs, Law, Platform, PlatformState, Spin, State};

/// Designs integrated together by RK4, one per lane (the same steps for all). Lanes are
/// element-wise, so each design's result does not depend on its neighbours.
pub(super) const RK4_LANES: usize = 8;

pub(super) fn gather_coeffs<const W: usize>(c: &[Coeffs<f64>; W]) -> Coeffs<Lanes<W>> {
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
pub(super) struct PlatformLanes<const W: usize> {
    pub(super) omega: Lanes<W>,
    pub(super) omega_dot: Lanes<W>,
    pub(super) radius: Lanes<W>,
    pub(super) gx: Lanes<W>,
    pub(super) gy: Lanes<W>,
    /// Present when any lane spins up (lanes at a constant rate have `on = 0`).
    pub(super) spin: Option<Spin<Lanes<W>>>,
}

impl<const W: usize> PlatformLanes<W> {
    pub(super) fn gather(p: &[Platform; W]) -> Self {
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
pub(super) fn gather_platform<const W: usize>(
    p: &PlatformLanes<W>,
    t: f64,
) -> PlatformState<Lanes<W>> {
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
pub(super) fn gather_law<const W: usize>(laws: &[Law; W], t: f64) -> State<Lanes<W>> {
    let s: [State<f64>; W] = std::array::from_fn(|l| laws[l].state(t));
    State::from_lanes(&s)
}

/// The law-based torque sources, for a group of lanes.
#[derive(Clone, Copy)]
pub(super) enum LaneSource<const W: usize> {
    Zero,
    /// Law, planned coefficients and platforms (the controller's model, with Tracking); with
    /// Tracking, gains and the feedforward flag.
    Law {
        laws: [Law; W],
        plan_k: Coeffs<Lanes<W>>,
        plan_p: PlatformLanes<W>,
        gains: Option<Gains<Lanes<W>>>,
    },
}

pub(super) struct LaneSystem<const W: usize> {
    pub(super) k: Coeffs<Lanes<W>>,
    pub(super) platforms: PlatformLanes<W>,
    pub(super) source: LaneSource<W>,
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
                // No gravity gradient in lanes (it keeps the scalar path).
                match gains {
                    None => feedforward(plan_k, &pp, &x, &Trig::new(x.phi1, x.phi2), [zero, zero]),
                    Some(g) => tracking(
                        plan_k,
                        &pp,
                        &x,
                        [y[0], y[1]],
                        [y[2], y[3]],
                        *g,
                        &tr,
                        [zero, zero],
                    ),
                }
            }
        };
        let p = gather_platform(&self.platforms, t);
        let no_central_field = [zero, zero];
        let [a1, a2] = accelerations_trig(
            &self.k,
            &p,
            &tr,
            [y[0], y[1]],
            [y[2], y[3]],
            m,
            no_central_field,
        );
        [y[2], y[3], a1, a2, m.m1 * y[2] + m.m2 * (y[3] - y[2])]
    }
}

/// Fills `row[4]` with the Jacobi integral of the states in `row[0..4]` at the times `t`,
/// [`JACOBI_LANES`] times at a time.
#[inline(always)]
pub(super) fn jacobi_series(k: &Coeffs<f64>, p: &Platform, t: &[f64], row: &mut [&mut [f64]]) {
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
pub(super) const JACOBI_LANES: usize = 8;

/// One group of lanes: RK4 over designs `first .. first + rows.len()`.
pub(super) struct Rk4Group<'a, 'b, 'c> {
    pub(super) batch: &'a SimBatch<'a>,
    pub(super) times: Times<'a>,
    pub(super) first: usize,
    pub(super) step: Option<f64>,
    pub(super) max_steps: u64,
    pub(super) stop: &'a Stop,
    pub(super) rows: &'b mut [Row<'c>],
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
        let source = match batch.torque.law_based() {
            Some(lt) => LaneSource::Law {
                laws: std::array::from_fn(|l| lt.law.get(b[l])),
                plan_k: gather_coeffs(&std::array::from_fn(|l| lt.arm.get(b[l]).coeffs())),
                plan_p: PlatformLanes::gather(&std::array::from_fn(|l| lt.platform.get(b[l]))),
                gains: lt.gains.map(|g| Gains {
                    kp: Lanes::from_fn(|l| at(g.kp, b[l])),
                    kd: Lanes::from_fn(|l| at(g.kd, b[l])),
                    feedforward: g.feedforward,
                }),
            },
            None => LaneSource::Zero,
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
        let every = self.times.every;
        // The callback only scatters the lanes (closures are compiled apart from the
        // dispatched kernel); H is computed after, in time lanes, by the kernel itself.
        let result = rk4(
            &sys,
            self.times.grid,
            y0,
            self.step,
            self.max_steps,
            self.stop,
            |j, y| {
                if j % every != 0 {
                    return;
                }
                let j = j / every;
                for (l, row) in rows.iter_mut().enumerate() {
                    for i in 0..4 {
                        row[i][j] = y[i].0[l];
                    }
                    row[5][j] = y[4].0[l];
                }
            },
        );
        for (row, (k, p)) in rows.iter_mut().zip(arms.iter().zip(platforms.iter())) {
            jacobi_series(k, p, self.times.t_out, &mut row[..]);
        }
        result.map_err(|f| (self.first + f.lane, f))
    }
}
