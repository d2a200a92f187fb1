//! One design integrated by itself (dopri5, DOP853, sampled torques, the gravity gradient), in `f64`.

use super::inputs::{Method, Row, SimBatch, Times};
use super::lanes::jacobi_series;
use crate::algorithm::accelerations::{accelerations_trig, accelerations_with_drives};
use crate::algorithm::central_field::central_field;
use crate::algorithm::dop853::dop853;
use crate::algorithm::energy::jacobi;
use crate::algorithm::integrate::{dopri5, rk4, Failure, Ode, Stats};
use crate::algorithm::inverse::{Torques, Trig};
use crate::algorithm::torque::{feedforward, interpolate, tracking, Gains};
use crate::columns::{at, TorqueColumns};
use crate::error::Stop;
use crate::lanes::real::fast_sin_cos;
use crate::lanes::real::Lanes;
use crate::lanes::simd;
use crate::model::{Arm, Coeffs, Drives, Law, Platform, State};

/// One design's torque source.
#[derive(Debug, Clone, Copy)]
pub(super) enum Source<'a> {
    Zero,
    Feedforward(Law, Arm, Platform),
    Sampled(&'a [f64], &'a [f64], &'a [f64], bool),
    Tracking(Law, Arm, Platform, Gains<f64>),
}

/// The law's state at `t` by the polynomial `sin_cos` (scalar kernels run dispatched); a
/// point-to-point law runs its lane code on one lane, the same bits as in lanes.
#[inline(always)]
pub(super) fn law_state(law: &Law, t: f64) -> State<f64> {
    match law {
        Law::Cycloidal(l) => l.state_from(t, fast_sin_cos(l.omega0 * t)),
        Law::Spline(l) => l.state(t),
        Law::PointToPoint(l) => l.state(Lanes::<1>([t])).lane(0),
    }
}

/// The gravity gradient's generalized forces on `arm` (zero for a uniform field).
#[inline(always)]
pub(super) fn central_field_forces(arm: &Arm, p: &Platform, phi1: f64, phi2: f64) -> [f64; 2] {
    if p.central_mu == 0.0 {
        [0.0, 0.0]
    } else {
        central_field(arm, p.radius, p.central_mu, phi1, phi2).0
    }
}

impl Source<'_> {
    /// The motor torques at time `t`, state `y` (whose angles' trigonometry is `tr`).
    #[inline(always)]
    pub(super) fn torque(&self, t: f64, y: &[f64; 5], tr: &Trig<f64>) -> Torques<f64> {
        // By reference: a spline law is a few hundred bytes, not worth a copy per evaluation.
        match self {
            Source::Zero => Torques { m1: 0.0, m2: 0.0 },
            Source::Feedforward(law, plan_arm, plan_p) => {
                let r = law_state(law, t);
                let central = central_field_forces(plan_arm, plan_p, r.phi1, r.phi2);
                let rt = Trig::fast(r.phi1, r.phi2);
                feedforward(&plan_arm.coeffs(), &plan_p.state_at(t), &r, &rt, central)
            }
            Source::Sampled(ts, m1, m2, cubic) => Torques {
                m1: interpolate(ts, m1, t, *cubic),
                m2: interpolate(ts, m2, t, *cubic),
            },
            Source::Tracking(law, plan_arm, plan_p, gains) => {
                let r = law_state(law, t);
                let central = central_field_forces(plan_arm, plan_p, y[0], y[1]);
                let (k, p) = (plan_arm.coeffs(), plan_p.state_at(t));
                tracking(&k, &p, &r, [y[0], y[1]], [y[2], y[3]], *gains, tr, central)
            }
        }
    }
}

/// One design's equations of motion, with the cumulative motor work as a fifth state:
/// `y = [phi1, phi2, phi1', phi2', work]`.
pub(super) struct System<'a> {
    arm: Arm,
    k: Coeffs<f64>,
    platform: Platform,
    source: Source<'a>,
    drives: Option<Drives>,
}

impl Ode<5> for System<'_> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 5]) -> [f64; 5] {
        let tr = Trig::fast(y[0], y[1]);
        let m = self.source.torque(t, y, &tr);
        let p = self.platform.state_at(t);
        let central = central_field_forces(&self.arm, &self.platform, y[0], y[1]);
        let (q, dq) = ([y[0], y[1]], [y[2], y[3]]);
        let [a1, a2] = match &self.drives {
            None => accelerations_trig(&self.k, &p, &tr, q, dq, m, central),
            Some(d) => accelerations_with_drives(&self.k, &p, &tr, q, dq, m, central, d),
        };
        [y[2], y[3], a1, a2, m.m1 * y[2] + m.m2 * (y[3] - y[2])]
    }
}

/// One design integrated by itself (dopri5, sampled torques, the gravity gradient), run
/// dispatched so its polynomial `sin_cos` uses hardware FMA.
pub(super) struct ScalarDesign<'a, 'b, 'c> {
    pub(super) batch: &'a SimBatch<'a>,
    pub(super) times: Times<'a>,
    pub(super) method: Method,
    pub(super) stop: &'a Stop,
    pub(super) b: usize,
    pub(super) row: &'b mut Row<'c>,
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
            drives: batch.drives.map(|d| d.get(b)),
        };
        let y0 = [
            at(batch.q0[0], b),
            at(batch.q0[1], b),
            at(batch.dq0[0], b),
            at(batch.dq0[1], b),
            0.0,
        ];
        let t_out = self.times.t_out;
        // H is computed per output only with the gravity gradient (its potential is a
        // quadrature); otherwise after the integration, in time lanes (a libm sin_cos pair per
        // output would cost as much as the integration's right-hand sides at tight tolerances).
        let per_output = sys.platform.central_mu != 0.0;
        let mut write = |j: usize, y: &[f64; 5]| {
            let mut h = 0.0;
            if per_output {
                let p = sys.platform.state_at(t_out[j]);
                let pl = &sys.platform;
                h = jacobi(&sys.k, &p, [y[0], y[1]], [y[2], y[3]])
                    + central_field(&sys.arm, pl.radius, pl.central_mu, y[0], y[1]).1;
                if let Some(d) = &sys.drives {
                    h += d.jacobi(p.w, y[2], y[3]);
                }
            }
            // Plain stores (iterator adapters are left as calls inside the big kernel).
            let v = [y[0], y[1], y[2], y[3], h, y[4]];
            for i in 0..6 {
                row[i][j] = v[i];
            }
        };
        let result = match self.method {
            Method::Rk4 { step, max_steps } => {
                let every = self.times.every;
                rk4(
                    &sys,
                    self.times.grid,
                    y0,
                    step,
                    max_steps,
                    self.stop,
                    |j, y| {
                        if j % every == 0 {
                            write(j / every, y)
                        }
                    },
                )
            }
            Method::Dopri5(tol) => dopri5(&sys, t_out, y0, &tol, self.stop, write),
            Method::Dop853(tol) => dop853(&sys, t_out, y0, &tol, self.stop, write),
        };
        if !per_output {
            jacobi_series(&sys.k, &sys.platform, t_out, &mut row[..]);
            // The rotors' share of H (docs/theory.md §15.5), per output after the series.
            if let Some(d) = &sys.drives {
                for (j, &t) in t_out.iter().enumerate() {
                    let w = sys.platform.state_at(t).w;
                    row[4][j] += d.jacobi(w, row[2][j], row[3][j]);
                }
            }
        }
        result
    }
}

impl SimBatch<'_> {
    /// Design `b`'s torque source.
    pub(super) fn source(&self, b: usize) -> Source<'_> {
        if let Some(lt) = self.torque.law_based() {
            let (law, arm, platform) = (lt.law.get(b), lt.arm.get(b), lt.platform.get(b));
            return match lt.gains {
                None => Source::Feedforward(law, arm, platform),
                Some(g) => {
                    let gains = Gains {
                        kp: at(g.kp, b),
                        kd: at(g.kd, b),
                        feedforward: g.feedforward,
                    };
                    Source::Tracking(law, arm, platform, gains)
                }
            };
        }
        match self.torque {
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
            // The law-based torques are taken above.
            _ => Source::Zero,
        }
    }
}
