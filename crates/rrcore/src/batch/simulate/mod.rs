//! Forward dynamics of a batch: every design integrated over the output times under its
//! torque source, with the Jacobi integral and the motor work. RK4 with a law-based (or no)
//! torque runs designs together in lanes ([`lanes`]); dopri5, sampled torques and the
//! gravity gradient run one design at a time ([`scalar`]); so do free platforms, with three
//! coordinates ([`free`], docs/theory.md §13).

mod adaptive_lanes;
mod free;
mod lanes;
mod scalar;

use crate::algorithm::integrate::{Failure, Stats, Tolerances, INTERRUPTED};
use crate::batch::parallel::{design_params, extreme_hint, NonFiniteAt};
use crate::checks::{check_times, finite_column, series_column};
use crate::columns::{check_reach, ArmColumns, DriveColumns, FreeColumns, PlatformColumns};
use crate::error::{checked_len, try_vec, Error, Result, Stop, NEVER};
use crate::lanes::scan::first_nonfinite;
use crate::lanes::simd;
use adaptive_lanes::{AdaptiveChunk, ADAPTIVE_CHUNK};
use lanes::{Rk4Group, RK4_LANES};
use rayon::prelude::*;
use scalar::ScalarDesign;

// Kept at this path for the binding and the benches.
pub use crate::algorithm::accelerations::accelerations;
pub use crate::algorithm::energy::jacobi;
pub use crate::columns::{PlatformTorqueColumns, TorqueColumns};

/// One design's six output series (phi1, phi2, phi1', phi2', H, work), `T` values each.
type Row<'c> = [&'c mut [f64]; 6];

/// Names of the output series, in the order of [`SimOut::series`].
pub const SERIES_NAMES: [&str; 6] = ["phi1", "phi2", "dphi1", "dphi2", "H", "work"];

/// Names of a free platform's two extra series, in the order of [`SimOut::platform`].
pub const PLATFORM_SERIES_NAMES: [&str; 2] = ["theta", "omega"];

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
    /// Adaptive DOP853 (Hairer's eighth-order pair) with its seventh-order dense output.
    Dop853(Tolerances),
}

impl Method {
    /// The adaptive method used when none is named for `torque`: DOP853 below
    /// [`crate::algorithm::integrate::DOP853_BELOW_RTOL`] unless the torques are sampled, dopri5
    /// otherwise (see [`crate::algorithm::integrate::default_is_dop853`]).
    pub fn adaptive(tol: Tolerances, torque: &TorqueColumns<'_>) -> Method {
        let smooth = !matches!(torque, TorqueColumns::Sampled { .. });
        if crate::algorithm::integrate::default_is_dop853(tol.rtol, smooth) {
            Method::Dop853(tol)
        } else {
            Method::Dopri5(tol)
        }
    }

    /// The method's name, as `simulate(method=...)` takes it.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Rk4 { .. } => "rk4",
            Method::Dopri5(_) => "dopri5",
            Method::Dop853(_) => "dop853",
        }
    }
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
    /// Some: the platforms are free (docs/theory.md §13), their rate a state started at
    /// `platform.omega`; None: the platforms' rate follows their law.
    pub free: Option<FreeColumns<'a>>,
    /// Some: drive trains (docs/theory.md §15), their rotors' inertia integrated with the arm
    /// (one design at a time); `H` then includes the rotors' share (§15.5).
    pub drives: Option<DriveColumns<'a>>,
}

/// Output buffers of [`simulate`], each `n * T` values (design-major).
#[derive(Debug)]
pub struct SimOut<'a> {
    /// phi1, phi2, phi1', phi2', the Jacobi integral H and the cumulative motor work (on a
    /// free platform: the total energy and the work of the motors and the platform's drive).
    pub series: [&'a mut [f64]; 6],
    /// A free platform's angle (0 at `t[0]`) and rate; required when the batch is free.
    pub platform: Option<[&'a mut [f64]; 2]>,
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
        if let Some(d) = &self.drives {
            d.validate(n)?;
            if self.free.is_some() {
                return Err(Error::parameter(
                    "drives",
                    f64::NAN,
                    "drive trains are not modelled on a free platform",
                ));
            }
        }
        if let Some(free) = &self.free {
            free.validate(&self.platform, n)?;
            if free.model_free {
                match self.torque {
                    TorqueColumns::Tracking { platform, .. } => {
                        free.validate(&platform, n)?;
                    }
                    _ => {
                        return Err(Error::parameter(
                            "torque",
                            f64::NAN,
                            "only a tracking controller can model a free platform \
                             (feedforward needs the rate it was planned for)",
                        ));
                    }
                }
            }
        }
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
            Method::Dopri5(tol) | Method::Dop853(tol) => {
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
    simulate_every(batch, method, 1, out, stop)
}

/// The output times of [`simulate_every`]: `t[0], t[every], t[2 every], ...` (the last at or
/// before `t[T - 1]`).
pub fn output_times(t: &[f64], every: usize) -> Vec<f64> {
    t.iter().step_by(every.max(1)).copied().collect()
}

/// [`simulate_until`] writing only every `every`-th time of `batch.t` (see [`output_times`];
/// `out` holds `n * output_times(t, every).len()` values per series). RK4 still steps
/// through every time of `t` (refined by its `step`), up to the last output time, so its
/// outputs equal those of the full run bitwise; the adaptive methods integrate to the last
/// output time with the same steps as for the output times alone.
pub fn simulate_every(
    batch: &SimBatch<'_>,
    method: Method,
    every: usize,
    out: SimOut<'_>,
    stop: &Stop,
) -> Result<Vec<Stats>> {
    batch.validate(&method)?;
    if every == 0 {
        return Err(Error::parameter("output_every", 0.0, "must be at least 1"));
    }
    let t_out = output_times(batch.t, every);
    let grid = &batch.t[..(t_out.len() - 1) * every + 1];
    let (n, nt) = (batch.n, t_out.len());
    let len = checked_len(n, nt, "the simulation's series")?;
    if let Some(free) = batch.free {
        if every != 1 {
            // The free path writes every time of `t`; thinning it is not built yet.
            return Err(Error::parameter(
                "output_every",
                every as f64,
                "is not available on a free platform: give the output times as t itself",
            ));
        }
        return free::simulate_free(batch, &free, method, out, stop);
    }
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
    let plan_central_field = match batch.torque {
        TorqueColumns::Feedforward { platform, .. } | TorqueColumns::Tracking { platform, .. } => {
            platform.has_central_field()
        }
        _ => false,
    };
    let lane_sources = !matches!(batch.torque, TorqueColumns::Sampled { .. })
        && !batch.platform.has_central_field()
        && !plan_central_field
        && batch.drives.is_none();
    let lanes = matches!(method, Method::Rk4 { .. }) && lane_sources;
    if adaptive_lanes::qualifies(batch, &method, lane_sources, &t_out) {
        // dopri5 and DOP853 with the same sources: designs in lanes, each lane with its own
        // steps (docs/theory.md §21); a lane that finishes takes the next design of its chunk.
        rows.par_chunks_mut(ADAPTIVE_CHUNK)
            .zip(stats.par_chunks_mut(ADAPTIVE_CHUNK))
            .enumerate()
            .for_each(|(g, (rows, stats))| {
                let first = g * ADAPTIVE_CHUNK;
                if stop.raised() {
                    return;
                }
                let r = simd::dispatch(AdaptiveChunk {
                    batch,
                    t_out: &t_out,
                    method,
                    stop,
                    first,
                    rows,
                    stats,
                });
                if let Some((b, f)) = r {
                    report(&|p| p.fail(b, f.clone()));
                }
                for (l, row) in rows.iter().enumerate() {
                    if let Some(at) = row_nonfinite(first + l, nt, row) {
                        report(&|p| p.bad(at));
                        break;
                    }
                }
            });
    } else if let (true, Method::Rk4 { step, max_steps }) = (lanes, method) {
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
                    grid,
                    t_out: &t_out,
                    every,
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
                    grid,
                    t_out: &t_out,
                    every,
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
            t: t_out[j],
            hint: extreme_hint(&design_params(&arm, &p), Some(&arm), Some(&p)),
        });
    }
    Ok(stats)
}

#[cfg(test)]
mod tests;
