//! `rrplane._core`: the pyo3 binding of rrcore.
//!
//! This crate only moves data: it reads numpy arrays (1-D, contiguous, float64; the Python
//! layer guarantees that), runs the core with the GIL released, and turns `rrcore::Error` into
//! the exceptions of `rrplane.errors`. No dynamics is computed here.
//!
//! No entry can crash the interpreter: every argument is converted by hand (a wrong type is a
//! ParameterError), every input is validated before an output is allocated, outputs come from
//! `numpy.zeros` (a failure is a MemoryError with the bytes asked for), a running computation
//! answers Ctrl-C within ~50 ms (KeyboardInterrupt), and a panic, should one remain, becomes
//! `rrplane.errors.InternalError`.
//!
//! Here: the entries and the module. `columns.rs`: the column groups' schemas and read views;
//! `classes.rs`: their Python classes (`ArmColumns`, ...); `errors.rs`: rrcore's errors as the
//! exceptions of `rrplane.errors`; `args.rs`: scalar arguments; `run.rs`: pools, the GIL
//! released with Ctrl-C polled, and output allocation; `accessors.rs`: kinematics (and the
//! other accessors of one design's dynamics); `sizing.rs`: the shortest move the drives allow.

mod accessors;
mod args;
mod classes;
mod columns;
mod derivatives;
mod errors;
mod reductions;
mod regressor;
mod run;
mod sizing;
mod small;

use args::{
    array_arg, bool_arg, count_arg, float_arg, frame_of, str_arg, threads_arg, times, times_arg,
};
use run::{guarded, run, run_sized, slices, writers, zeros};

use classes::{
    group_arg, law_arg, motion_arg, ArmColumns, InitialColumns, LawColumns, PlatformColumns,
    PointToPointColumns, StateColumns, TorqueColumns,
};
use columns::Columns;
use errors::{param_err, rr_err, to_py, Class};
use numpy::PyReadonlyArray1;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrcore::batch::{
    self, Batch, Frame, FreeColumns, FreeInverseOut, InverseOut, LoadsOut, MotionBatch,
    PlatformTorqueColumns, LOAD_NAMES, TERM_NAMES,
};
use rrcore::forward::{self, Method, SimBatch, SimOut, TorqueColumns as TorqueSource};
use rrcore::integrate::{Tolerances, MAX_STEPS};
use rrcore::sweep;

/// Largest `threads=` accepted (exported as `rrplane._core.MAX_THREADS`): more threads than
/// this only cost memory and start-up time on any machine rrplane targets.
pub const MAX_THREADS: usize = 256;

/// Reads the columns and times of a batch call, checks every input (before anything is
/// allocated) and hands the batch to `f`: the one place where inverse_dynamics and
/// reduce_inverse build their input.
fn with_batch<'py, T>(
    py: Python<'py>,
    n: usize,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    motion: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    f: impl FnOnce(&Batch<'_>) -> PyResult<T>,
) -> PyResult<T> {
    let (arm, platform, motion) = (
        group_arg::<ArmColumns>(py, arm)?.read(py)?,
        group_arg::<PlatformColumns>(py, platform)?.read(py)?,
        motion_arg(py, motion)?.read(py)?,
    );
    let t = times_arg(py, t)?;
    let t = times(py, &t)?;
    let batch = Batch {
        arm: arm.arm()?,
        platform: platform.platform()?,
        motion: MotionBatch {
            n,
            motion: motion.motion()?,
            t,
        },
    };
    batch.validate().map_err(|e| to_py(py, e))?;
    f(&batch)
}

/// The drive trains' columns from a dict of `DriveColumns` fields (`gear1`, ...), or None.
fn drives_arg(py: Python<'_>, drives: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Columns>> {
    match drives.filter(|d| !d.is_none()) {
        Some(d) => {
            let dict = d.cast::<PyDict>().map_err(|_| {
                param_err(
                    py,
                    "drives",
                    Some(d),
                    "drives: expected a dict of DriveColumns fields".to_string(),
                )
            })?;
            Ok(Some(Columns::from_dict(py, &columns::DRIVES, Some(dict))?))
        }
        None => Ok(None),
    }
}

/// The drives' reductions (DRIVE_REDUCTIONS) of the series `tau1, tau2, w1, w2` (each
/// `n * len(t)` values) over `t`: a dict of arrays of `n` values.
#[pyfunction]
fn reduce_drives<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    drives: &Bound<'py, PyAny>,
    tau1: &Bound<'py, PyAny>,
    tau2: &Bound<'py, PyAny>,
    w1: &Bound<'py, PyAny>,
    w2: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let t = times_arg(py, t)?;
        let t = times(py, &t)?;
        let cols = drives_arg(py, Some(drives))?
            .ok_or_else(|| param_err(py, "drives", None, "drives: a dict is required"))?;
        let held = cols.read(py)?;
        let dc = held.drives()?;
        let arrs = [
            array_arg(py, "tau1", tau1)?,
            array_arg(py, "tau2", tau2)?,
            array_arg(py, "w1", w1)?,
            array_arg(py, "w2", w2)?,
        ];
        let mut series: Vec<&[f64]> = Vec::new();
        for a in &arrs {
            series.push(
                a.as_slice()
                    .map_err(|_| param_err(py, "drives", None, "series not contiguous"))?,
            );
        }
        let n = if t.is_empty() {
            0
        } else {
            series[0].len() / t.len()
        };
        let arrays = zeros::<f64>(
            py,
            batch::DRIVE_REDUCTIONS.len(),
            n,
            "float64",
            "reductions",
        )?;
        {
            let mut w = writers(&arrays);
            let bufs = slices(py, &mut w)?;
            let Ok(out) = <[&mut [f64]; 7]>::try_from(bufs) else {
                return Err(rr_err(
                    py,
                    Class::Internal,
                    "seven reduction buffers expected",
                ));
            };
            batch::reduce_drives(t, &dc, [series[0], series[1], series[2], series[3]], out)
                .map_err(|e| to_py(py, e))?;
        }
        let out = PyDict::new(py);
        for (key, a) in batch::DRIVE_REDUCTIONS.iter().zip(arrays) {
            out.set_item(key, a)?;
        }
        Ok(out)
    })
}

/// Motor torques of a batch: returns a dict of flat arrays of `n * len(t)` values, `M1`,
/// `M2` and, when `terms` (platform frame), `<term>.M1`, `<term>.M2` for every term. With
/// `loads`, also the loads on the platform `Fx`, `Fy`, `Mz`, `M0` (LOAD_NAMES) and, with
/// `terms` in the platform frame, `<term>.Fx` ... `<term>.M0`.
/// `arm`, `platform`: ArmColumns, PlatformColumns; `motion`: LawColumns or StateColumns.
#[pyfunction]
/// `out=(M1, M2)`: two 1-D, C-contiguous, writeable float64 arrays of `n * len(t)` values to
/// fill instead of fresh ones (returned under `M1`, `M2`).
#[pyo3(signature = (n, arm, platform, motion, t, frame=None, terms=None, threads=None,
    loads=None, drives=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn inverse_dynamics<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    motion: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    frame: Option<&Bound<'py, PyAny>>,
    terms: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    loads: Option<&Bound<'py, PyAny>>,
    drives: Option<&Bound<'py, PyAny>>,
    out: Option<(Bound<'py, PyAny>, Bound<'py, PyAny>)>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let n = count_arg(py, "n", n)?;
        let frame = frame.map_or(Ok(Frame::Inertial), |f| frame_of(py, f))?;
        let drive_cols = drives_arg(py, drives)?;
        let drive_held = drive_cols.as_ref().map(|c| c.read(py)).transpose()?;
        let drive_cols = drive_held.as_ref().map(|h| h.drives()).transpose()?;
        let terms = terms.map_or(Ok(false), |v| bool_arg(py, "terms", v))?;
        let loads = loads.map_or(Ok(false), |v| bool_arg(py, "loads", v))?;
        let threads = threads_arg(py, threads)?;
        let terms = terms && frame == Frame::Platform;
        // Output names, in the order of the buffers.
        let mut names: Vec<String> = vec!["M1".into(), "M2".into()];
        if terms {
            for t in TERM_NAMES {
                names.extend([format!("{t}.M1"), format!("{t}.M2")]);
            }
        }
        if loads {
            names.extend(LOAD_NAMES.iter().map(|s| s.to_string()));
            if terms {
                for t in TERM_NAMES {
                    names.extend(LOAD_NAMES.iter().map(|l| format!("{t}.{l}")));
                }
            }
        }
        if drive_cols.is_some() {
            names.extend(batch::DRIVE_OUTPUTS.iter().map(|s| s.to_string()));
        }
        with_batch(py, n, arm, platform, motion, t, |batch| {
            let len = batch.motion.samples();
            let arrays = match &out {
                None => zeros::<f64>(py, names.len(), len, "float64", "the torques")?,
                Some(pair) => {
                    let mut given = small::out_pair(py, pair, len)?;
                    given.extend(zeros::<f64>(
                        py,
                        names.len() - 2,
                        len,
                        "float64",
                        "the torques",
                    )?);
                    given
                }
            };
            {
                let mut w = small::try_writers(py, &arrays)?;
                let mut bufs = slices(py, &mut w)?;
                let drive_bufs = if drive_cols.is_some() {
                    bufs.split_off(bufs.len() - batch::DRIVE_OUTPUTS.len())
                } else {
                    Vec::new()
                };
                let nt = if terms { 2 * TERM_NAMES.len() } else { 0 };
                let mut rest = bufs.split_off(2);
                let mut load_bufs = rest.split_off(nt);
                let load_terms = load_bufs.split_off(load_bufs.len().min(LOAD_NAMES.len()));
                let (Some(m2), Some(m1)) = (bufs.pop(), bufs.pop()) else {
                    return Err(rr_err(py, Class::Internal, "two torque buffers expected"));
                };
                run_sized(py, len, threads, |stop| {
                    let out = InverseOut {
                        m1,
                        m2,
                        terms: terms.then_some(rest),
                    };
                    let loads = loads.then(|| LoadsOut {
                        loads: load_bufs,
                        terms: terms.then_some(load_terms),
                    });
                    let drives =
                        match (drive_cols.as_ref(), <[&mut [f64]; 4]>::try_from(drive_bufs)) {
                            (Some(c), Ok([tau1, tau2, w1, w2])) => {
                                Some((c, batch::DriveOut { tau1, tau2, w1, w2 }))
                            }
                            _ => None,
                        };
                    batch::inverse_dynamics_with_drives_until(
                        batch, frame, out, loads, drives, stop,
                    )
                })?;
            }
            Ok(arrays)
        })
        .and_then(|arrays| {
            let out = PyDict::new(py);
            for (key, a) in names.iter().zip(arrays) {
                out.set_item(key, a)?;
            }
            Ok(out)
        })
    })
}

/// Six mutable output slices.
fn six<'a>(py: Python<'_>, bufs: Vec<&'a mut [f64]>) -> PyResult<[&'a mut [f64]; 6]> {
    bufs.try_into()
        .map_err(|_| rr_err(py, Class::Internal, "six output buffers expected"))
}

/// Joint states of a motion (LawColumns or StateColumns) at the times `t`, for `n` designs: a
/// list of six flat arrays phi1, phi2, dphi1, dphi2, ddphi1, ddphi2.
#[pyfunction]
#[pyo3(signature = (n, motion, t))]
fn joint_states<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    motion: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
) -> PyResult<Vec<Bound<'py, PyArray1<f64>>>> {
    guarded(py, || {
        let n = count_arg(py, "n", n)?;
        let held = motion_arg(py, motion)?.read(py)?;
        let t = times_arg(py, t)?;
        let t = times(py, &t)?;
        let motion = MotionBatch {
            n,
            motion: held.motion()?,
            t,
        };
        motion.validate().map_err(|e| to_py(py, e))?;
        let arrays = zeros::<f64>(py, 6, motion.samples(), "float64", "the joint states")?;
        {
            let mut w = writers(&arrays);
            let out = six(py, slices(py, &mut w)?)?;
            run(py, None, |stop| {
                batch::joint_states_until(&motion, out, stop)
            })?;
        }
        Ok(arrays)
    })
}

/// Validates arm, platform and/or motion-law parameters (ArmColumns, PlatformColumns,
/// LawColumns, a dict of DriveColumns fields; each array of length 1 or `n`), raising the core's ParameterError for the first
/// bad value. Lets the Python model objects fail at construction with the core's own rules.
#[pyfunction]
#[pyo3(signature = (n, arm=None, platform=None, motion=None, drives=None))]
fn validate<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    arm: Option<&Bound<'py, PyAny>>,
    platform: Option<&Bound<'py, PyAny>>,
    motion: Option<&Bound<'py, PyAny>>,
    drives: Option<&Bound<'py, PyAny>>,
) -> PyResult<()> {
    guarded(py, || {
        let n = count_arg(py, "n", n)?;
        let check = |r: rrcore::Result<()>| r.map_err(|e| to_py(py, e));
        let given = |v: Option<&Bound<'py, PyAny>>| v.filter(|v| !v.is_none()).cloned();
        let arm = given(arm)
            .map(|v| group_arg::<ArmColumns>(py, &v)?.read(py))
            .transpose()?;
        let platform = given(platform)
            .map(|v| group_arg::<PlatformColumns>(py, &v)?.read(py))
            .transpose()?;
        let motion = given(motion)
            .map(|v| law_arg(py, &v)?.read(py))
            .transpose()?;
        if let Some(arm) = &arm {
            check(arm.arm()?.validate(n))?;
        }
        if let Some(platform) = &platform {
            check(platform.platform()?.validate(n))?;
        }
        if let Some(motion) = &motion {
            check(motion.law()?.validate(n))?;
        }
        if let Some(d) = drives_arg(py, drives)? {
            check(d.read(py)?.drives()?.validate(n))?;
        }
        Ok(())
    })
}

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
fn simulate<'py>(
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
        let len = n.saturating_mul(forward::output_times(t, every).len());
        let k = if is_free { 8 } else { 6 };
        let arrays = match &out {
            None => zeros::<f64>(py, k, len, "float64", "the simulated series")?,
            Some(given) => small::out_series(py, given, k, len)?,
        };
        let counts = zeros::<u64>(py, 3, n, "uint64", "the step counts")?;
        let stats = {
            let mut w = small::try_writers(py, &arrays)?;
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
            // Inline only when the steps are bounded small up front (RK4 on the output times,
            // or a small max_steps): an adaptive run may take many more steps than outputs,
            // and must then stay interruptible.
            let steps = match &method {
                Method::Rk4 { step: None, .. } => t.len() as u64,
                _ => max_steps,
            };
            let work = (n as u64).saturating_mul(steps.min(max_steps));
            run_sized(
                py,
                usize::try_from(work).unwrap_or(usize::MAX),
                threads,
                |stop| {
                    forward::simulate_every(
                        &batch,
                        method,
                        every,
                        SimOut { series, platform },
                        stop,
                    )
                },
            )?
        };
        for (a, pick) in counts.iter().zip([
            (|s: &rrcore::integrate::Stats| s.accepted) as fn(&_) -> u64,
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
        let names = forward::SERIES_NAMES
            .iter()
            .chain(forward::PLATFORM_SERIES_NAMES.iter());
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

/// The arrays of a free platform's drive: a constant per design (`platform_torque` alone, 1
/// or n values) or samples (`platform_torque` at the times `platform_torque_t`).
struct DriveArrays<'py> {
    m0: Option<PyReadonlyArray1<'py, f64>>,
    t: Option<PyReadonlyArray1<'py, f64>>,
}

impl<'py> DriveArrays<'py> {
    fn read(
        py: Python<'py>,
        m0: Option<&Bound<'py, PyAny>>,
        t: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Self> {
        let arr = |name: &str, v: Option<&Bound<'py, PyAny>>| {
            v.filter(|v| !v.is_none())
                .map(|v| array_arg(py, name, v))
                .transpose()
        };
        let out = DriveArrays {
            m0: arr("platform_torque", m0)?,
            t: arr("platform_torque_t", t)?,
        };
        if out.t.is_some() && out.m0.is_none() {
            return Err(param_err(
                py,
                "platform_torque",
                None,
                "platform_torque_t given without platform_torque",
            ));
        }
        Ok(out)
    }

    fn columns(&self, cubic: bool) -> Option<PlatformTorqueColumns<'_>> {
        let m0 = self.m0.as_ref()?.as_slice().ok()?;
        Some(match self.t.as_ref().and_then(|t| t.as_slice().ok()) {
            Some(t) => PlatformTorqueColumns::Sampled { t, m0, cubic },
            None => PlatformTorqueColumns::Constant(m0),
        })
    }
}

/// Inverse dynamics on a free platform (docs/theory.md §13.4): a dict of flat arrays of
/// `n * len(t)` values, `M1`, `M2`, `theta`, `omega`. `motion` must be LawColumns; the
/// platform's drive as for [`simulate`].
#[pyfunction]
#[pyo3(signature = (n, arm, platform, motion, t, *, platform_torque=None, platform_torque_t=None,
    platform_torque_cubic=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn inverse_free<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    motion: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    platform_torque: Option<&Bound<'py, PyAny>>,
    platform_torque_t: Option<&Bound<'py, PyAny>>,
    platform_torque_cubic: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let n = count_arg(py, "n", n)?;
        let threads = threads_arg(py, threads)?;
        let drive = DriveArrays::read(py, platform_torque, platform_torque_t)?;
        let cubic = platform_torque_cubic
            .filter(|v| !v.is_none())
            .map_or(Ok(false), |v| bool_arg(py, "platform_torque_cubic", v))?;
        let free = FreeColumns {
            torque: drive.columns(cubic),
            model_free: false,
        };
        let arrays = with_batch(py, n, arm, platform, motion, t, |batch| {
            free.validate(&batch.platform, n)
                .map_err(|e| to_py(py, e))?;
            let len = batch.motion.samples();
            let arrays = zeros::<f64>(py, 4, len, "float64", "the free platform's series")?;
            {
                let mut w = writers(&arrays);
                let bufs = slices(py, &mut w)?;
                let [m1, m2, theta, omega]: [&mut [f64]; 4] = bufs
                    .try_into()
                    .map_err(|_| rr_err(py, Class::Internal, "four buffers expected"))?;
                run(py, threads, |stop| {
                    let out = FreeInverseOut {
                        m1,
                        m2,
                        theta,
                        omega,
                    };
                    batch::inverse_free_until(batch, &free, out, stop)
                })?;
            }
            Ok(arrays)
        })?;
        let out = PyDict::new(py);
        for (name, a) in batch::free_inverse::FREE_INVERSE_NAMES.iter().zip(arrays) {
            out.set_item(name, a)?;
        }
        Ok(out)
    })
}

/// Sweep reductions of a batch (see rrcore::sweep): a dict of the arrays of `n` values named
/// by `REDUCTIONS` (the last, `nonfinite`, is 1.0 for a design with a non-finite torque or
/// power sample). With `loads`, also the reductions of the loads named by `LOAD_REDUCTIONS`.
/// Arguments as for [`inverse_dynamics`].
/// `linear=False` forces the direct path (default: the regressor's fast path when the designs
/// share their kinematics and differ only in inertial parameters, see rrcore's batch::linear).
#[pyfunction]
#[pyo3(signature = (n, arm, platform, motion, t, frame=None, threads=None, loads=None,
    linear=None))]
#[allow(clippy::too_many_arguments)]
fn reduce_inverse<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    motion: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    frame: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    loads: Option<&Bound<'py, PyAny>>,
    linear: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let n = count_arg(py, "n", n)?;
        let frame = frame.map_or(Ok(Frame::Inertial), |f| frame_of(py, f))?;
        let threads = threads_arg(py, threads)?;
        let loads = loads.map_or(Ok(false), |v| bool_arg(py, "loads", v))?;
        let linear = linear.map_or(Ok(true), |v| bool_arg(py, "linear", v))?;
        let mut names: Vec<&str> = sweep::REDUCTIONS.to_vec();
        if loads {
            names.extend(sweep::LOAD_REDUCTIONS);
        }
        let arrays = with_batch(py, n, arm, platform, motion, t, |batch| {
            batch::check_times("t", batch.motion.t, 2).map_err(|e| to_py(py, e))?;
            let arrays = zeros::<f64>(py, names.len(), n, "float64", "the sweep reductions")?;
            {
                let mut w = writers(&arrays);
                let mut bufs = slices(py, &mut w)?;
                let rest = bufs.split_off(sweep::REDUCTIONS.len());
                let out: [&mut [f64]; 9] = bufs
                    .try_into()
                    .map_err(|_| rr_err(py, Class::Internal, "nine reduction buffers expected"))?;
                let load_out: Option<[&mut [f64]; 5]> = if loads {
                    Some(rest.try_into().map_err(|_| {
                        rr_err(py, Class::Internal, "five load reduction buffers expected")
                    })?)
                } else {
                    None
                };
                run(py, threads, |stop| {
                    sweep::reduce_inverse_paths_until(batch, frame, out, load_out, linear, stop)
                })?;
            }
            Ok(arrays)
        })?;
        let out = PyDict::new(py);
        for (name, a) in names.iter().zip(arrays) {
            out.set_item(name, a)?;
        }
        Ok(out)
    })
}

/// Checks times by the core's one rule (at least `min_len` samples, finite, strictly
/// increasing), raising ParameterError or ShapeError named `name`: the Python layer checks
/// every `t` it is given (a sweep's before any chunk runs, a SampledTorque's at construction)
/// with this, so there is one rule and one message.
#[pyfunction]
#[pyo3(signature = (name, t, min_len=1))]
fn check_times<'py>(
    py: Python<'py>,
    name: &str,
    t: &Bound<'py, PyAny>,
    min_len: usize,
) -> PyResult<()> {
    guarded(py, || {
        let t = times_arg(py, t)?;
        let s = times(py, &t)?;
        batch::check_times(name, s, min_len).map_err(|e| to_py(py, e))
    })
}

/// The extension module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(reduce_drives, m)?)?;
    m.add_function(wrap_pyfunction!(joint_states, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(reduce_inverse, m)?)?;
    m.add_function(wrap_pyfunction!(inverse_free, m)?)?;
    m.add_function(wrap_pyfunction!(check_times, m)?)?;
    m.add_function(wrap_pyfunction!(small::one_design, m)?)?;
    m.add_function(wrap_pyfunction!(regressor::regressor, m)?)?;
    m.add(
        "REGRESSOR_NAMES",
        rrcore::batch::regressor::REGRESSOR_NAMES.to_vec(),
    )?;
    m.add(
        "BASE_NAMES",
        rrcore::algorithm::regressor::BASE_NAMES.to_vec(),
    )?;
    m.add_function(wrap_pyfunction!(small::inverse_one, m)?)?;
    m.add_class::<small::OneDesign>()?;
    accessors::register(m)?;
    derivatives::register(m)?;
    sizing::register(m)?;
    reductions::register(m)?;
    m.add_class::<ArmColumns>()?;
    m.add_class::<PlatformColumns>()?;
    m.add_class::<LawColumns>()?;
    m.add_class::<PointToPointColumns>()?;
    // The point-to-point profiles' names, in the order of their codes.
    m.add("PROFILES", rrcore::Profile::names())?;
    m.add_class::<StateColumns>()?;
    m.add_class::<InitialColumns>()?;
    m.add_class::<TorqueColumns>()?;
    m.add("REDUCTIONS", sweep::REDUCTIONS.to_vec())?;
    m.add("SIMD", rrcore::simd::isa().name())?;
    // Whether the polynomial sin_cos fuses multiply-add (false on a CPU without FMA).
    m.add("FMA", rrcore::simd::fused())?;
    m.add("TERM_NAMES", TERM_NAMES.to_vec())?;
    m.add("DRIVE_REDUCTIONS", batch::DRIVE_REDUCTIONS.to_vec())?;
    m.add("DRIVE_FIELDS", columns::DRIVES.names())?;
    m.add("LOAD_NAMES", LOAD_NAMES.to_vec())?;
    m.add("LOAD_REDUCTIONS", sweep::LOAD_REDUCTIONS.to_vec())?;
    m.add("MAX_THREADS", MAX_THREADS)?;
    m.add("MAX_STEPS", MAX_STEPS)?;
    // The solver's defaults, read from the core (Python's signatures and help use these).
    let tol = Tolerances::default();
    // simulate's method when none is named: DOP853 below this rtol, else dopri5.
    m.add("DOP853_BELOW_RTOL", rrcore::integrate::DOP853_BELOW_RTOL)?;
    m.add("DEFAULT_RTOL", tol.rtol)?;
    m.add("DEFAULT_ATOL", tol.atol)?;
    m.add("DEFAULT_MIN_STEP", tol.min_step)?;
    m.add("DEFAULT_MAX_STEPS", tol.max_steps)?;
    Ok(())
}
