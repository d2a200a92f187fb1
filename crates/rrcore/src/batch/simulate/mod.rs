//! Forward dynamics of a batch: every design integrated over the output times under its
//! torque source, with the Jacobi integral and the motor work. RK4 with a law-based (or no)
//! torque runs designs together in lanes ([`lanes`]); dopri5, sampled torques and the
//! gravity gradient run one design at a time ([`scalar`]); so do free platforms, with three
//! coordinates ([`free`], docs/theory.md §13).

mod adaptive_lanes;
mod free;
mod inputs;
mod lanes;
mod problems;
mod scalar;

use crate::algorithm::integrate::{Stats, INTERRUPTED};
use crate::batch::parallel::{check_out, design_params, extreme_hint};
use crate::error::{checked_len, try_vec, Error, Result, Stop, NEVER};
use crate::lanes::simd;
use adaptive_lanes::{AdaptiveChunk, ADAPTIVE_CHUNK};
use inputs::{Row, Times};
use lanes::{Rk4Group, RK4_LANES};
use problems::{run_designs, run_groups};
use scalar::ScalarDesign;

// The simulation's public paths (the binding and the benches use them).
pub use crate::columns::{PlatformTorqueColumns, TorqueColumns};
pub use inputs::{Method, SimBatch, SimOut, PLATFORM_SERIES_NAMES, SERIES_NAMES};

/// Integrates every design of the batch (in parallel, one design per task), writing the output
/// series; returns each design's step counts. The first failing design (lowest index) is
/// reported as [`Error::Integration`]; a non-finite output value (e.g. the Jacobi integral of
/// an extreme platform rate) as [`Error::NonFinite`].
pub fn simulate(batch: &SimBatch<'_>, method: Method, out: SimOut<'_>) -> Result<Vec<Stats>> {
    simulate_until(batch, method, out, &NEVER)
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
        check_out("series", buf, len)?;
    }
    let mut rows: Vec<Row<'_>> = try_vec(n, "the simulation's rows")?;
    let mut parts = out.series.map(|s| s.chunks_mut(nt));
    for _ in 0..n {
        // Every series holds n rows of nt values (checked above).
        rows.push(parts.each_mut().map(|p| p.next().unwrap_or_default()));
    }
    let mut stats: Vec<Stats> = try_vec(n, "the step counts")?;
    stats.resize(n, Stats::default());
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
    let times = Times {
        grid,
        t_out: &t_out,
        every,
    };
    let problem = if adaptive_lanes::qualifies(batch, &method, lane_sources, &t_out) {
        // dopri5 and DOP853 with the same sources: designs in lanes, each lane with its own
        // steps (docs/theory.md §21); a lane that finishes takes the next design of its chunk.
        run_groups(
            &mut rows,
            &mut stats,
            ADAPTIVE_CHUNK,
            nt,
            stop,
            |first, rows, stats| {
                simd::dispatch(AdaptiveChunk {
                    batch,
                    t_out: &t_out,
                    method,
                    stop,
                    first,
                    rows,
                    stats,
                })
            },
        )
    } else if let (true, Method::Rk4 { step, max_steps }) = (lanes, method) {
        // RK4 with a law-based (or no) torque: groups of designs in vector lanes.
        run_groups(
            &mut rows,
            &mut stats,
            RK4_LANES,
            nt,
            stop,
            |first, rows, stats| {
                let r = simd::dispatch(Rk4Group {
                    batch,
                    times,
                    first,
                    step,
                    max_steps,
                    stop,
                    rows,
                });
                r.map(|s| stats.fill(s)).err()
            },
        )
    } else {
        run_designs(&mut rows, &mut stats, nt, stop, |b, row| {
            simd::dispatch(ScalarDesign {
                batch,
                times,
                method,
                stop,
                b,
                row,
            })
        })
    };
    stop.check()?;
    if let Some((index, mut f)) = problem.failure {
        if f.reason != INTERRUPTED {
            let (arm, p) = (batch.arm.get(index), batch.platform.get(index));
            let hint = extreme_hint(&design_params(&arm, &p), Some(&arm), Some(&p));
            if hint.starts_with("extreme") {
                f.reason = format!("{}; {hint}", f.reason);
            }
        }
        return Err(f.into_error(index));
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
