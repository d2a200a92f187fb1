//! Forward dynamics from Python: `simulate`, every torque source and initial state of a batch read,
//! validated and run with the GIL released (docs/theory.md §10).

use super::*;
use crate::args::{plain_count, plain_pair, plain_positive};
use crate::columns::{ARM, PLATFORM};
use crate::free::DriveArrays;
use pyo3::intern;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PySlice, PyType};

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
    out: Option<Vec<Bound<'py, PyAny>>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let drive_cols = drives_arg(py, drives)?;
        let drive_held = drive_cols.as_ref().map(|c| c.read(py)).transpose()?;
        let drive_cols = drive_held.as_ref().map(|h| h.drives()).transpose()?;
        let defaults = Tolerances::default();
        let given = |v: Option<&Bound<'py, PyAny>>| v.filter(|v| !v.is_none()).cloned();
        let real = |name: &str, v: Option<&Bound<'py, PyAny>>| {
            given(v).map(|v| float_arg(py, name, &v)).transpose()
        };
        let flag = |name: &str, v: Option<&Bound<'py, PyAny>>, default: bool| {
            given(v).map_or(Ok(default), |v| bool_arg(py, name, &v))
        };
        let n = count_arg(py, "n", n)?;
        let method = given(method)
            .map(|m| str_arg(py, "method", &m))
            .transpose()?;
        let every = match given(output_every) {
            None => 1,
            Some(v) => {
                let k = count_arg(py, "output_every", &v)?;
                if k == 0 {
                    return Err(param_err(
                        py,
                        "output_every",
                        Some(&v),
                        "output_every = 0: expected a positive integer".to_string(),
                    ));
                }
                k
            }
        };
        let rtol = real("rtol", rtol)?.unwrap_or(defaults.rtol);
        let atol = real("atol", atol)?.unwrap_or(defaults.atol);
        let step = real("step", step)?;
        let max_step = real("max_step", max_step)?;
        let min_step = real("min_step", min_step)?.unwrap_or(defaults.min_step);
        let max_steps = match given(max_steps) {
            None => defaults.max_steps,
            Some(v) => {
                let k = count_arg(py, "max_steps", &v)?;
                if k == 0 || k as u64 > MAX_STEPS {
                    return Err(param_err(
                        py,
                        "max_steps",
                        Some(&v),
                        format!("max_steps = {k}: expected an integer from 1 to {MAX_STEPS}"),
                    ));
                }
                k as u64
            }
        };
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
                t: source.required("t")?,
                m1: source.required("M1")?,
                m2: source.required("M2")?,
                cubic,
            },
            ("tracking", Some((law, plan_arm, plan_platform))) => TorqueSource::Tracking {
                law: law.law()?,
                arm: plan_arm.arm()?,
                platform: plan_platform.platform()?,
                kp: source.required("kp")?,
                kd: source.required("kd")?,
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
        let tol = Tolerances {
            rtol,
            atol,
            max_step: max_step.unwrap_or(defaults.max_step),
            min_step,
            max_steps,
        };
        let method = match method.as_deref() {
            None => Method::adaptive(tol, &torque),
            Some("rk4") => Method::Rk4 { step, max_steps },
            Some("dopri5") => Method::Dopri5(tol),
            Some("dop853") => Method::Dop853(tol),
            Some(other) => {
                return Err(param_err(
                    py,
                    "method",
                    None,
                    format!("method = {other:?}: expected 'rk4', 'dopri5' or 'dop853'"),
                ));
            }
        };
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
            // Inline with the GIL held only when the steps are bounded small up front (RK4 on
            // the output times, or a small max_steps). Else one trajectory runs on this thread
            // with the GIL released, polling Ctrl-C itself (an adaptive run may take many more
            // steps than outputs, and must stay interruptible); a batch runs on the pool.
            let steps = match &method {
                Method::Rk4 { step: None, .. } => t.len() as u64,
                _ => max_steps,
            };
            let work = (n as u64).saturating_mul(steps.min(max_steps));
            let work = usize::try_from(work).unwrap_or(usize::MAX);
            let job = |stop: &Stop| {
                core_sim::simulate_every(&batch, method, every, SimOut { series, platform }, stop)
            };
            if work > INLINE_WORK && n == 1 {
                run_here(py, job)?
            } else {
                run_sized(py, work, threads, job)?
            }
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
        Ok(out)
    })
}

/// The result class of [`simulate_fast`] and the `__dict__` of a plain result (every field in
/// order with its default), registered by `rrplane.forward` ([`register_simulate`]).
static SIMULATE_FAST: PyOnceLock<(Py<PyType>, Py<PyDict>)> = PyOnceLock::new();

/// Registers `SimulationResult` and its plain `__dict__` for [`simulate_fast`].
#[pyfunction]
pub(crate) fn register_simulate(
    py: Python<'_>,
    result: Bound<'_, PyType>,
    template: Bound<'_, PyDict>,
) -> PyResult<()> {
    let _ = SIMULATE_FAST.set(py, (result.unbind(), template.unbind()));
    Ok(())
}

/// The plain call `simulate(arm, platform, None, t, ...)` of one design under no torque as one
/// entry: the `SimulationResult`, or None when the call is not one it takes (a torque source,
/// `out=`, `platform_torque=`, a model object not of exactly its class or without its
/// `OneDesign` yet, an option of another type than the plain one, ...): the caller then takes
/// the general path. It builds the same `SimBatch` and runs the same validation and
/// integration as the general path, so its answers are the same bits and its errors (those of
/// the times, the tolerances' domain, the integration) the same messages.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate_fast<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    torque: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    q0: &Bound<'py, PyAny>,
    dq0: &Bound<'py, PyAny>,
    method: &Bound<'py, PyAny>,
    rtol: &Bound<'py, PyAny>,
    atol: &Bound<'py, PyAny>,
    step: &Bound<'py, PyAny>,
    max_step: &Bound<'py, PyAny>,
    max_steps: &Bound<'py, PyAny>,
    threads: &Bound<'py, PyAny>,
    output_every: &Bound<'py, PyAny>,
    platform_torque: &Bound<'py, PyAny>,
    out: &Bound<'py, PyAny>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    guarded(py, || {
        let (Some(models), Some((result, template))) =
            (small::INVERSE_FAST.get(py), SIMULATE_FAST.get(py))
        else {
            return Ok(None);
        };
        if !(torque.is_none() && platform_torque.is_none() && out.is_none()) {
            return Ok(None);
        }
        let Some(a) = small::held(arm, &models.arm, &ARM)? else {
            return Ok(None);
        };
        let Some(p) = small::held(platform, &models.platform, &PLATFORM)? else {
            return Ok(None);
        };
        let plain = (|| {
            let method = if method.is_none() {
                None
            } else {
                Some(
                    ["rk4", "dopri5", "dop853"]
                        .into_iter()
                        .find(|m| crate::args::is_str(method, m))
                        .ok_or(())?,
                )
            };
            // rtol and atol are never None here (their defaults are numbers).
            let rtol = plain_positive(rtol)?.ok_or(())?;
            let atol = plain_positive(atol)?.ok_or(())?;
            let step = plain_positive(step)?;
            let max_step = plain_positive(max_step)?;
            let max_steps = plain_count(max_steps, 1, MAX_STEPS)?.ok_or(())?;
            plain_count(threads, 1, MAX_THREADS as u64)?;
            let every = plain_count(output_every, 1, u64::MAX)?.unwrap_or(1);
            let every = usize::try_from(every).map_err(|_| ())?;
            let q0 = plain_pair(q0)?.unwrap_or([0.0; 2]);
            let dq0 = plain_pair(dq0)?.unwrap_or([0.0; 2]);
            Ok::<_, ()>((
                method, rtol, atol, step, max_step, max_steps, every, q0, dq0,
            ))
        })();
        let Ok((method, rtol, atol, step, max_step, max_steps, every, q0, dq0)) = plain else {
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
        let defaults = Tolerances::default();
        let tol = Tolerances {
            rtol,
            atol,
            max_step: max_step.unwrap_or(defaults.max_step),
            min_step: defaults.min_step,
            max_steps,
        };
        let torque = TorqueSource::Zero;
        let method = match method {
            None => Method::adaptive(tol, &torque),
            Some("rk4") => Method::Rk4 { step, max_steps },
            Some("dopri5") => Method::Dopri5(tol),
            Some(_) => Method::Dop853(tol),
        };
        let (a, p) = (a.get(), p.get());
        let (q1, q2, d1, d2) = ([q0[0]], [q0[1]], [dq0[0]], [dq0[1]]);
        let batch = SimBatch {
            n: 1,
            arm: a.arm(),
            platform: p.platform(),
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
        let steps = match &method {
            Method::Rk4 { step: None, .. } => ts.len() as u64,
            _ => max_steps,
        };
        let work = usize::try_from(steps.min(max_steps)).unwrap_or(usize::MAX);
        let stats = out::fill_fresh(&arrays, |bufs| {
            let series = six(py, bufs)?;
            let job = |stop: &Stop| {
                let out = SimOut {
                    series,
                    platform: None,
                };
                core_sim::simulate_every(&batch, method, every, out, stop)
            };
            // As in `simulate`: inline when bounded small, else on this thread, detached.
            if work > INLINE_WORK {
                run_here(py, job)
            } else {
                run_sized(py, work, None, job)
            }
        })?;
        let Some(s) = stats.first() else {
            return Err(rr_err(py, Class::Internal, "one step count expected"));
        };
        // The general path's shapes and flags: its series are views of the binding's arrays
        // (`reshape`), its counts 0-d views of int64 copies, its times `t[::every]`.
        let d = template.bind(py).copy()?;
        let every_slice = PySlice::new(py, 0, isize::MAX, every as isize);
        d.set_item(intern!(py, "t"), times.get_item(every_slice)?)?;
        let names = core_sim::SERIES_NAMES;
        for (name, a) in names.iter().zip(&arrays) {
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
    })
}
