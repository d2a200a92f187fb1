//! Forward dynamics from Python: `simulate`, every torque source and initial state of a batch read,
//! validated and run with the GIL released (docs/theory.md §10).

use crate::args::{
    count_arg, flag_arg, plain_count, plain_pair, str_arg, threads_arg, times, times_arg, unset,
    MAX_THREADS,
};
use crate::classes::{group_arg, ArmColumns, InitialColumns, PlatformColumns, TorqueColumns};
use crate::errors::{param_err, rr_err, to_py, Class};
use crate::fields::Fields;
use crate::free::DriveArrays;
use crate::inverse::drives_arg;
use crate::out;
use crate::run::guarded;
use crate::run::{slices, zeros};
use crate::small;
use crate::solver::{integrate, Solver, SolverArgs};
use crate::states::six;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PySlice, PyType};
use rrcore::algorithm::integrate::{Tolerances, DOP853_BELOW_RTOL, MAX_STEPS};
use rrcore::batch::simulate::{self as core_sim, SimBatch, SimOut, TorqueColumns as TorqueSource};
use rrcore::batch::FreeColumns;
use rrcore::error::Stop;

/// Forward dynamics of a batch. `torque_kind` is one of zero, feedforward, sampled, tracking;
/// `torque` (TorqueColumns) holds its columns (`law`, `arm`, `platform` of the plan; `t`, `M1`,
/// `M2`; `kp`, `kd`). `initial` (InitialColumns) holds `phi1`, `phi2`, `dphi1`, `dphi2`.
/// Returns a dict of flat arrays `phi1 phi2 dphi1 dphi2 H work` (`n * len(t)`) and `accepted`,
/// `rejected`, `evaluations` (`n`) and `method` (the method's name). `max_steps` bounds the
/// steps of every method (RK4 refuses a step needing more). Unset tolerances are the core's
/// (`DEFAULT_*`); an unset method is DOP853 for `rtol < DOP853_BELOW_RTOL` (dopri5 under
/// sampled torques), else dopri5.
/// `output_every = k` writes only `t[::k]` (RK4 still steps through every time of `t`).
/// `out`: the series' arrays to fill instead of fresh ones (six, eight on a free platform, in
/// the order of the names above; each 1-D, C-contiguous, writeable float64 of `n * len(t)`).
#[pyfunction]
#[pyo3(signature = (n, arm, platform, torque_kind, torque, initial, t, *, method=None,
    rtol=None, atol=None, step=None, max_step=None, min_step=None, max_steps=None,
    cubic=None, feedforward=None, threads=None, free=None, model_free=None,
    platform_torque=None, platform_torque_t=None, platform_torque_cubic=None,
    output_every=None, drives=None, out=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    torque_kind: &Bound<'py, PyAny>,
    torque: &Bound<'py, PyAny>,
    initial: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    method: Option<&Bound<'py, PyAny>>,
    rtol: Option<&Bound<'py, PyAny>>,
    atol: Option<&Bound<'py, PyAny>>,
    step: Option<&Bound<'py, PyAny>>,
    max_step: Option<&Bound<'py, PyAny>>,
    min_step: Option<&Bound<'py, PyAny>>,
    max_steps: Option<&Bound<'py, PyAny>>,
    cubic: Option<&Bound<'py, PyAny>>,
    feedforward: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    free: Option<&Bound<'py, PyAny>>,
    model_free: Option<&Bound<'py, PyAny>>,
    platform_torque: Option<&Bound<'py, PyAny>>,
    platform_torque_t: Option<&Bound<'py, PyAny>>,
    platform_torque_cubic: Option<&Bound<'py, PyAny>>,
    output_every: Option<&Bound<'py, PyAny>>,
    drives: Option<&Bound<'py, PyAny>>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    guarded(py, || {
        let given = |v: Option<&Bound<'py, PyAny>>| v.filter(|v| !v.is_none()).cloned();
        let options = SolverArgs {
            method,
            rtol,
            atol,
            step,
            max_step,
            min_step,
            max_steps,
            output_every,
        };
        if n.is_none() {
            // The model objects of one design: the small path, or None.
            let plain = torque_kind.is_none()
                && torque.is_none()
                && [cubic, feedforward, free, model_free, drives, out]
                    .into_iter()
                    .chain([platform_torque, platform_torque_t, platform_torque_cubic])
                    .all(unset);
            let Some(solver) = Solver::read(py, true, &options)? else {
                return Ok(py.None().into_bound(py));
            };
            let r = if plain {
                small_simulate(py, arm, platform, initial, t, threads, solver)?
            } else {
                None
            };
            return Ok(r.unwrap_or_else(|| py.None().into_bound(py)));
        }
        let drive_cols = drives_arg(py, drives)?;
        let drive_held = drive_cols.as_ref().map(|c| c.read(py)).transpose()?;
        let drive_cols = drive_held.as_ref().map(|h| h.drives()).transpose()?;
        let flag = |name: &str, v: Option<&Bound<'py, PyAny>>, default: bool| {
            flag_arg(py, name, given(v).as_ref(), default)
        };
        let n = count_arg(py, "n", n)?;
        let Some(solver) = Solver::read(py, false, &options)? else {
            return Err(rr_err(py, Class::Internal, "the solver's options unread"));
        };
        let out: Option<Vec<Bound<'py, PyAny>>> = given(out)
            .map(|o| o.extract())
            .transpose()
            .map_err(|_| param_err(py, "out", None, "out: expected a list of arrays"))?;
        let cubic = flag("cubic", cubic, false)?;
        let feedforward = flag("feedforward", feedforward, true)?;
        let is_free = flag("free", free, false)?;
        let model_free = flag("model_free", model_free, false)?;
        let drive = DriveArrays::read(py, platform_torque, platform_torque_t)?;
        let drive_cubic = flag("platform_torque_cubic", platform_torque_cubic, false)?;
        let threads = threads_arg(py, threads)?;
        let torque_kind_name = str_arg(py, "torque_kind", torque_kind)?;
        let arm = group_arg::<ArmColumns>(py, arm)?.read(py)?;
        let platform = group_arg::<PlatformColumns>(py, platform)?.read(py)?;
        let torque = TorqueColumns::arg(py, torque)?;
        let torque = torque.get();
        let initial = group_arg::<InitialColumns>(py, initial)?.read(py)?;
        let t = times_arg(py, t)?;
        let t = times(py, &t)?;
        let source = torque.arrays().read(py)?;
        // The plan's groups, read only for the kinds that use them.
        let planned = matches!(torque_kind_name.as_str(), "feedforward" | "tracking");
        let plan = if planned {
            Some((
                torque.group(py, "law")?.read(py)?,
                torque.group(py, "arm")?.read(py)?,
                torque.group(py, "platform")?.read(py)?,
            ))
        } else {
            None
        };
        let torque = match (torque_kind_name.as_str(), &plan) {
            ("zero", _) => TorqueSource::Zero,
            ("feedforward", Some((law, plan_arm, plan_platform))) => TorqueSource::Feedforward {
                law: law.law()?,
                arm: plan_arm.arm()?,
                platform: plan_platform.platform()?,
            },
            ("sampled", _) => TorqueSource::Sampled {
                t: source.need("t")?,
                m1: source.need("M1")?,
                m2: source.need("M2")?,
                cubic,
            },
            ("tracking", Some((law, plan_arm, plan_platform))) => TorqueSource::Tracking {
                law: law.law()?,
                arm: plan_arm.arm()?,
                platform: plan_platform.platform()?,
                kp: source.need("kp")?,
                kd: source.need("kd")?,
                feedforward,
            },
            (other, _) => {
                return Err(param_err(
                    py,
                    "torque_kind",
                    Some(torque_kind),
                    format!(
                        "torque_kind = {other:?}: expected 'zero', 'feedforward', 'sampled' or \
                         'tracking'"
                    ),
                ));
            }
        };
        let method = solver.method(&torque);
        let every = solver.every;
        let (q0, dq0) = initial.initial()?;
        let free = is_free.then(|| FreeColumns {
            torque: drive.columns(drive_cubic),
            model_free,
        });
        let batch = SimBatch {
            n,
            arm: arm.arm()?,
            platform: platform.platform()?,
            torque,
            q0,
            dq0,
            t,
            free,
            drives: drive_cols,
        };
        // Every input is checked before anything is allocated.
        batch.validate(&method).map_err(|e| to_py(py, e))?;
        let len = n.saturating_mul(core_sim::output_times(t, every).len());
        let k = if is_free { 8 } else { 6 };
        let arrays = match &out {
            None => zeros::<f64>(py, k, len, "float64", "the simulated series")?,
            Some(given) => out::out_series(py, given, k, len)?,
        };
        let counts = zeros::<u64>(py, 3, n, "uint64", "the step counts")?;
        let stats = {
            let mut w = out::try_writers(py, &arrays)?;
            let mut bufs = slices(py, &mut w)?;
            let platform = if is_free {
                let extra = bufs.split_off(6);
                let pair: [&mut [f64]; 2] = extra
                    .try_into()
                    .map_err(|_| rr_err(py, Class::Internal, "two platform buffers expected"))?;
                Some(pair)
            } else {
                None
            };
            let series = six(py, bufs)?;
            let job = |stop: &Stop| {
                core_sim::simulate_every(&batch, method, every, SimOut { series, platform }, stop)
            };
            integrate(py, n, &method, t.len(), threads, job)?
        };
        for (a, pick) in counts.iter().zip([
            (|s: &rrcore::algorithm::integrate::Stats| s.accepted) as fn(&_) -> u64,
            |s| s.rejected,
            |s| s.evaluations,
        ]) {
            let mut w = a.readwrite();
            let buf = w
                .as_slice_mut()
                .map_err(|_| rr_err(py, Class::Internal, "output array is not contiguous"))?;
            for (x, s) in buf.iter_mut().zip(&stats) {
                *x = pick(s);
            }
        }
        let out = PyDict::new(py);
        let names = core_sim::SERIES_NAMES
            .iter()
            .chain(core_sim::PLATFORM_SERIES_NAMES.iter());
        for (name, a) in names.zip(arrays) {
            out.set_item(name, a)?;
        }
        let [accepted, rejected, evaluations]: [Bound<'py, PyArray1<u64>>; 3] =
            counts
                .try_into()
                .map_err(|_| rr_err(py, Class::Internal, "three count arrays expected"))?;
        out.set_item("accepted", accepted)?;
        out.set_item("rejected", rejected)?;
        out.set_item("evaluations", evaluations)?;
        out.set_item("method", method.name())?;
        Ok(out.into_any())
    })
}

/// The result class of the small path and the `__dict__` of a plain result (every field in
/// order with its default), registered by `rrplane.dynamics.forward` ([`register_simulate`]).
static SIMULATE_RESULT: PyOnceLock<(Py<PyType>, Py<PyDict>)> = PyOnceLock::new();

/// Registers `SimulationResult` and its plain `__dict__` for the small path.
#[pyfunction]
pub(crate) fn register_simulate(
    py: Python<'_>,
    result: Bound<'_, PyType>,
    template: Bound<'_, PyDict>,
) -> PyResult<()> {
    let _ = SIMULATE_RESULT.set(py, (result.unbind(), template.unbind()));
    Ok(())
}

/// The first step of `simulate` given the model objects (`n` None): the plain call
/// `simulate(arm, platform, None, t, q0, dq0, ...)` of one design under no torque, as the
/// `SimulationResult`, or None when the call is not one it takes (a model object not of
/// exactly its class or not one design, `initial` not a pair of plain pairs, times not a 1-D
/// float64 array, ...): the caller then takes the general path. It builds the same
/// `SimBatch` and runs the same validation and integration as the general path, so its
/// answers are the same bits and its errors (those of the times, the tolerances' domain, the
/// integration) the same messages.
fn small_simulate<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    initial: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    threads: Option<&Bound<'py, PyAny>>,
    solver: Solver,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    let (Some(models), Some((result, template))) = (small::models(py), SIMULATE_RESULT.get(py))
    else {
        return Ok(None);
    };
    if threads.is_some_and(|v| plain_count(v, 1, MAX_THREADS as u64).is_err()) {
        return Ok(None);
    }
    let Ok((q0, dq0)) = initial.extract::<(Bound<'py, PyAny>, Bound<'py, PyAny>)>() else {
        return Ok(None);
    };
    let (Ok(q0), Ok(dq0)) = (plain_pair(&q0), plain_pair(&dq0)) else {
        return Ok(None);
    };
    let (q0, dq0) = (q0.unwrap_or([0.0; 2]), dq0.unwrap_or([0.0; 2]));
    let Some(design) = models.design(arm, platform)? else {
        return Ok(None);
    };
    let Some(times) = small::fast_times(t, usize::MAX) else {
        return Ok(None);
    };
    // Borrowed through rust-numpy's tracking, as by the general path.
    let Ok(times_ro) = times.try_readonly() else {
        return Ok(None);
    };
    let Ok(ts) = times_ro.as_slice() else {
        return Ok(None);
    };
    let torque = TorqueSource::Zero;
    let method = solver.method(&torque);
    let every = solver.every;
    let (a, p) = (design.arm.get(), design.platform.get());
    let (q1, q2, d1, d2) = ([q0[0]], [q0[1]], [dq0[0]], [dq0[1]]);
    let batch = SimBatch {
        n: 1,
        arm: a.arm()?,
        platform: p.platform()?,
        torque,
        q0: [&q1, &q2],
        dq0: [&d1, &d2],
        t: ts,
        free: None,
        drives: None,
    };
    batch.validate(&method).map_err(|e| to_py(py, e))?;
    let len = core_sim::output_times(ts, every).len();
    let arrays = zeros::<f64>(py, 6, len, "float64", "the simulated series")?;
    let stats = out::fill_fresh(&arrays, |bufs| {
        let series = six(py, bufs)?;
        let job = |stop: &Stop| {
            let out = SimOut {
                series,
                platform: None,
            };
            core_sim::simulate_every(&batch, method, every, out, stop)
        };
        integrate(py, 1, &method, ts.len(), None, job)
    })?;
    let Some(s) = stats.first() else {
        return Err(rr_err(py, Class::Internal, "one step count expected"));
    };
    // The general path's shapes and flags: its series are views of the binding's arrays
    // (`reshape`), its counts 0-d views of int64 copies, its times `t[::every]`.
    let d = template.bind(py).copy()?;
    // (a step past isize::MAX keeps the first time, as numpy's t[::every] does)
    let step = isize::try_from(every).unwrap_or(isize::MAX);
    let every_slice = PySlice::new(py, 0, isize::MAX, step);
    d.set_item(intern!(py, "t"), times.get_item(every_slice)?)?;
    for (name, a) in core_sim::SERIES_NAMES.iter().zip(&arrays) {
        d.set_item(*name, a.reshape([len])?)?;
    }
    for (name, v) in [
        ("accepted", s.accepted),
        ("rejected", s.rejected),
        ("evaluations", s.evaluations),
    ] {
        let c = PyArray1::<i64>::from_slice(py, &[i64::try_from(v).unwrap_or(i64::MAX)]);
        d.set_item(name, c.reshape(())?)?;
    }
    d.set_item(intern!(py, "method"), method.name())?;
    small::instance(py, result.bind(py), &d).map(Some)
}

/// Registers the entry, its result and the solver's constants.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(register_simulate, m)?)?;
    m.add("MAX_STEPS", MAX_STEPS)?;
    m.add("METHODS", crate::solver::METHODS.to_vec())?;
    // The solver's defaults, read from the core (Python's signatures and help use these).
    let tol = Tolerances::default();
    // simulate's method when none is named: DOP853 below this rtol, else dopri5.
    m.add("DOP853_BELOW_RTOL", DOP853_BELOW_RTOL)?;
    m.add("DEFAULT_RTOL", tol.rtol)?;
    m.add("DEFAULT_ATOL", tol.atol)?;
    m.add("DEFAULT_MIN_STEP", tol.min_step)?;
    m.add("DEFAULT_MAX_STEPS", tol.max_steps)?;
    Ok(())
}
