//! Forward dynamics on a free platform (docs/theory.md §13): three coordinates per design,
//! `y = [theta, phi1, phi2, W, phi1', phi2', work]`, one design at a time in `f64` (no lanes:
//! the platform's row couples every stage to the torque source). The step budget, the Stop
//! polling and the non-finite checks are those of the other paths.

use super::inputs::{Method, SimBatch, SimOut, PLATFORM_SERIES_NAMES, SERIES_NAMES};
use super::problems::run_designs;
use super::scalar::Source;
use crate::algorithm::dop853::dop853;
use crate::algorithm::free::FreeModel;
use crate::algorithm::integrate::{dopri5, rk4, Failure, Ode, Stats};
use crate::algorithm::inverse::{Torques, Trig};
use crate::algorithm::torque::tracking_state;
use crate::batch::parallel::{check_out, design_params, extreme_hint};
use crate::columns::{at, FreeColumns};
use crate::error::{try_vec, Error, Result, Stop};
use crate::lanes::simd;
use crate::model::motion::Law;

/// One design's eight output series: the six of [`SERIES_NAMES`] then theta and omega.
type FreeRow<'c> = [&'c mut [f64]; 8];

/// One design's equations on its free platform.
struct FreeSystem<'a> {
    model: FreeModel,
    source: Source<'a>,
    /// A tracking controller whose model platform is free: its law, model and gains.
    free_tracking: Option<(Law, FreeModel, crate::algorithm::torque::Gains<f64>)>,
    free: FreeColumns<'a>,
    b: usize,
}

impl FreeSystem<'_> {
    /// The motor torques and the platform torque at `(t, y)`.
    #[inline(always)]
    fn torques(&self, t: f64, y: &[f64; 7], tr: &Trig<f64>) -> (Torques<f64>, f64) {
        let tau = self.free.torque_at(self.b, t);
        let m = match &self.free_tracking {
            Some((law, model, gains)) => {
                let r = super::scalar::law_state(law, t);
                let x = tracking_state(
                    &r,
                    [y[1], y[2]],
                    [y[4], y[5]],
                    gains.kp,
                    gains.kd,
                    gains.feedforward,
                );
                model.inverse(y[0], y[3], &x, tr, tau).1
            }
            None => self.source.torque(t, &[y[1], y[2], y[4], y[5], y[6]], tr),
        };
        (m, tau)
    }
}

impl Ode<7> for FreeSystem<'_> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 7]) -> [f64; 7] {
        let tr = Trig::new(y[1], y[2]);
        let (m, tau) = self.torques(t, y, &tr);
        let (wd, [a1, a2]) =
            self.model
                .accelerations(y[0], y[3], &tr, [y[1], y[2]], [y[4], y[5]], m, tau);
        let power = m.m1 * y[4] + m.m2 * (y[5] - y[4]) + tau * y[3];
        [y[3], y[4], y[5], wd, a1, a2, power]
    }
}

/// Integrates every design of a free batch (already validated); see [`super::simulate_until`].
pub(super) fn simulate_free(
    batch: &SimBatch<'_>,
    free: &FreeColumns<'_>,
    method: Method,
    out: SimOut<'_>,
    stop: &Stop,
) -> Result<Vec<Stats>> {
    let (n, nt) = (batch.n, batch.t.len());
    let len = n * nt; // checked by the caller
    let Some(platform) = out.platform else {
        return Err(Error::Shape {
            name: "platform series".into(),
            got: 0,
            expected: format!("two buffers of {len} values (theta, omega)"),
        });
    };
    let [s0, s1, s2, s3, s4, s5] = out.series;
    let [p0, p1] = platform;
    let bufs: [&mut [f64]; 8] = [s0, s1, s2, s3, s4, s5, p0, p1];
    for buf in bufs.iter() {
        check_out("series", buf, len)?;
    }
    let mut rows: Vec<FreeRow<'_>> = try_vec(n, "the simulation's rows")?;
    let mut parts = bufs.map(|s| s.chunks_mut(nt));
    for _ in 0..n {
        rows.push(parts.each_mut().map(|p| p.next().unwrap_or_default()));
    }
    let mut stats: Vec<Stats> = try_vec(n, "the step counts")?;
    stats.resize(n, Stats::default());
    let problem = run_designs(&mut rows, &mut stats, nt, stop, |b, row| {
        simd::dispatch(FreeDesign {
            batch,
            free,
            method,
            stop,
            b,
            row,
        })
    });
    stop.check()?;
    if let Some((index, f)) = problem.failure {
        return Err(f.into_error(index));
    }
    if let Some(at) = problem.nonfinite {
        let (b, j) = (at.index / nt, at.index % nt);
        let (arm, p) = (batch.arm.get(b), batch.platform.get(b));
        let names: [&'static str; 8] = [
            SERIES_NAMES[0],
            SERIES_NAMES[1],
            SERIES_NAMES[2],
            SERIES_NAMES[3],
            SERIES_NAMES[4],
            SERIES_NAMES[5],
            PLATFORM_SERIES_NAMES[0],
            PLATFORM_SERIES_NAMES[1],
        ];
        return Err(Error::NonFinite {
            output: names[at.buf],
            value: at.value,
            design: b,
            sample: j,
            t: batch.t[j],
            hint: extreme_hint(&design_params(&arm, &p), Some(&arm), Some(&p)),
        });
    }
    Ok(stats)
}

/// One design: its system, initial state (theta = 0, W = omega) and the integration, run
/// dispatched (the torque sources' polynomial `sin_cos` then uses hardware FMA).
struct FreeDesign<'a, 'b, 'c> {
    batch: &'a SimBatch<'a>,
    free: &'a FreeColumns<'a>,
    method: Method,
    stop: &'a Stop,
    b: usize,
    row: &'b mut FreeRow<'c>,
}

impl simd::Kernel for FreeDesign<'_, '_, '_> {
    type Output = std::result::Result<Stats, Failure>;
    #[inline(always)]
    fn run(self) -> Self::Output {
        let FreeDesign {
            batch,
            free,
            method,
            stop,
            b,
            row,
        } = self;
        run_design(batch, free, method, stop, b, row)
    }
}

#[inline(always)]
fn run_design(
    batch: &SimBatch<'_>,
    free: &FreeColumns<'_>,
    method: Method,
    stop: &Stop,
    b: usize,
    row: &mut FreeRow<'_>,
) -> std::result::Result<Stats, Failure> {
    let (arm, p) = (batch.arm.get(b), batch.platform.get(b));
    let source = batch.source(b);
    let free_tracking = match (free.model_free, source) {
        (true, Source::Tracking(law, plan_arm, plan_p, gains)) => {
            Some((law, FreeModel::new(&plan_arm, &plan_p), gains))
        }
        _ => None,
    };
    let sys = FreeSystem {
        model: FreeModel::new(&arm, &p),
        source,
        free_tracking,
        free: *free,
        b,
    };
    let y0 = [
        0.0,
        at(batch.q0[0], b),
        at(batch.q0[1], b),
        p.omega,
        at(batch.dq0[0], b),
        at(batch.dq0[1], b),
        0.0,
    ];
    let write = |j: usize, y: &[f64; 7]| {
        let tr = Trig::new(y[1], y[2]);
        let e = sys.model.energy(y[0], y[3], &tr, [y[4], y[5]]);
        for (buf, v) in row
            .iter_mut()
            .zip([y[1], y[2], y[4], y[5], e, y[6], y[0], y[3]])
        {
            buf[j] = v;
        }
    };
    match method {
        Method::Rk4 { step, max_steps } => rk4(&sys, batch.t, y0, step, max_steps, stop, write),
        Method::Dopri5(tol) => dopri5(&sys, batch.t, y0, &tol, stop, write),
        Method::Dop853(tol) => free_dop853(&sys, batch.t, y0, &tol, stop, write),
    }
}

/// DOP853 on a free platform, in a frame of its own: without optimization (a debug build, as
/// `cargo test` runs) the inlined stages of every integrator in one frame passed 2 MiB, the
/// default stack of a test thread and of rayon's workers.
#[inline(never)]
fn free_dop853(
    sys: &FreeSystem<'_>,
    t: &[f64],
    y0: [f64; 7],
    tol: &crate::algorithm::integrate::Tolerances,
    stop: &Stop,
    write: impl FnMut(usize, &[f64; 7]),
) -> std::result::Result<Stats, Failure> {
    dop853(sys, t, y0, tol, stop, write)
}
