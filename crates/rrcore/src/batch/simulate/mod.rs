//! Forward dynamics of a batch: every design integrated over the output times under its
//! torque source, with the Jacobi integral and the motor work. RK4 with a law-based (or no)
//! torque runs designs together in lanes ([`lanes`]); dopri5, sampled torques and the
//! gravity gradient run one design at a time ([`scalar`]).

mod lanes;
mod scalar;

use crate::algorithm::integrate::{Failure, Stats, Tolerances, INTERRUPTED};
use crate::batch::parallel::{design_params, extreme_hint, NonFiniteAt};
use crate::columns::{
    check_reach, check_times, finite_column, series_column, ArmColumns, PlatformColumns,
};
use crate::error::{checked_len, try_vec, Error, Result, Stop, NEVER};
use crate::lanes::scan::first_nonfinite;
use crate::lanes::simd;
use lanes::{Rk4Group, RK4_LANES};
use rayon::prelude::*;
use scalar::ScalarDesign;

// Kept at this path for the binding and the benches.
pub use crate::algorithm::energy::jacobi;
pub use crate::algorithm::forward::accelerations;
pub use crate::columns::TorqueColumns;

/// One design's six output series (phi1, phi2, phi1', phi2', H, work), `T` values each.
type Row<'c> = [&'c mut [f64]; 6];

/// Names of the output series, in the order of [`SimOut::series`].
pub const SERIES_NAMES: [&str; 6] = ["phi1", "phi2", "dphi1", "dphi2", "H", "work"];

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
                    series_column(name, col, t.len(), all, || format!("{} or {all}", t.len()))?;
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
    use super::lanes::{LaneSource, LaneSystem, PlatformLanes};
    use super::scalar::{gradient_forces, Source};
    use super::*;
    use crate::algorithm::forward::accelerations_trig;
    use crate::algorithm::integrate::Ode;
    use crate::algorithm::inverse::{inertial, Trig};
    use crate::algorithm::torque::{interpolate, Gains};
    use crate::lanes::real::{Lanes, Real};
    use crate::model::{Arm, Cycloidal, Platform, State};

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
            let m = Source::Tracking(
                law,
                arm,
                p,
                Gains {
                    kp,
                    kd,
                    feedforward: true,
                },
            )
            .torque(t, &y, &tr);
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
                    gains: Some(Gains {
                        kp: Lanes::splat(kp),
                        kd: Lanes::splat(kd),
                        feedforward: true,
                    }),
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
