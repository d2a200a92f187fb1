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
//! Here: inverse dynamics, joint states, validation, the sweep's reductions and the module.
//! Beside it, one file per concern:
//! - `simulate.rs`: forward dynamics; `free.rs`: the free platform's drive and inverse dynamics;
//! - `accessors.rs`: kinematics, mass matrix, bias forces, energies; `derivatives.rs`: the
//!   derivatives by dual numbers; `regressor.rs`: the regressor; `sizing.rs`: the shortest move
//!   the drives allow; `reductions.rs`: reductions of given series and of the drives;
//!   `reduce_grad.rs`: the gradients of the sweep's reductions;
//! - `small.rs`: the one-design fast path and `out=` arrays;
//! - `columns.rs`: the column groups' schemas and read views; `classes.rs`: their Python classes
//!   (`ArmColumns`, ...); `errors.rs`: rrcore's errors as the exceptions of `rrplane.errors`;
//!   `args.rs`: scalar arguments; `run.rs`: pools, the GIL released with Ctrl-C polled, and
//!   output allocation.

mod accessors;
mod args;
mod classes;
mod columns;
mod derivatives;
mod errors;
mod free;
mod out;
mod reduce_grad;
mod reductions;
mod regressor;
mod run;
mod simulate;
mod sizing;
mod small;
mod spline;

use args::{
    array_arg, bool_arg, count_arg, float_arg, frame_of, str_arg, threads_arg, times, times_arg,
    MAX_THREADS,
};
use rrcore::error::Stop;
use run::{guarded, run, run_here, run_sized, slices, writers, zeros, INLINE_WORK};

use classes::{
    group_arg, law_arg, motion_arg, ArmColumns, InitialColumns, LawColumns, PlatformColumns,
    PointToPointColumns, SplineColumns, StateColumns, TorqueColumns,
};
use columns::Columns;
use errors::{param_err, rr_err, to_py, Class};
use numpy::PyReadonlyArray1;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrcore::algorithm::integrate::{Tolerances, DOP853_BELOW_RTOL, MAX_STEPS};
use rrcore::batch::reduce;
use rrcore::batch::simulate::{
    self as core_sim, Method, SimBatch, SimOut, TorqueColumns as TorqueSource,
};
use rrcore::batch::{
    self, Batch, Frame, FreeColumns, FreeInverseOut, InverseOut, LoadsOut, MotionBatch,
    PlatformTorqueColumns, LOAD_NAMES, TERM_NAMES,
};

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
pub(crate) fn drives_arg(
    py: Python<'_>,
    drives: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Columns>> {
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
                    let mut given = out::out_pair(py, pair, len)?;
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
                let mut w = out::try_writers(py, &arrays)?;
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
            // Small jobs inline (an optimizer or a simulation's reference calls this often).
            run_sized(py, motion.samples(), None, |stop| {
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

/// Sweep reductions of a batch (rrcore::batch::reduce): a dict of the arrays of `n` values named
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
        let mut names: Vec<&str> = reduce::REDUCTIONS.to_vec();
        if loads {
            names.extend(reduce::LOAD_REDUCTIONS);
        }
        let arrays = with_batch(py, n, arm, platform, motion, t, |batch| {
            batch::check_times("t", batch.motion.t, 2).map_err(|e| to_py(py, e))?;
            let arrays = zeros::<f64>(py, names.len(), n, "float64", "the sweep reductions")?;
            {
                let mut w = writers(&arrays);
                let mut bufs = slices(py, &mut w)?;
                let rest = bufs.split_off(reduce::REDUCTIONS.len());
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
                    reduce::reduce_inverse_paths_until(batch, frame, out, load_out, linear, stop)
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
    m.add_function(wrap_pyfunction!(reductions::reduce_drives, m)?)?;
    m.add_function(wrap_pyfunction!(joint_states, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(reduce_inverse, m)?)?;
    m.add_function(wrap_pyfunction!(free::inverse_free, m)?)?;
    m.add_function(wrap_pyfunction!(check_times, m)?)?;
    m.add_function(wrap_pyfunction!(small::one_design, m)?)?;
    m.add_function(wrap_pyfunction!(regressor::regressor, m)?)?;
    m.add_function(wrap_pyfunction!(spline::spline_basis, m)?)?;
    m.add(
        "REGRESSOR_NAMES",
        rrcore::batch::regressor::REGRESSOR_NAMES.to_vec(),
    )?;
    m.add(
        "BASE_NAMES",
        rrcore::algorithm::regressor::BASE_NAMES.to_vec(),
    )?;
    m.add_function(wrap_pyfunction!(small::inverse_one, m)?)?;
    m.add_function(wrap_pyfunction!(small::inverse_fast, m)?)?;
    m.add_function(wrap_pyfunction!(small::detached_runs, m)?)?;
    m.add_function(wrap_pyfunction!(small::register_inverse, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate_fast, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::register_simulate, m)?)?;
    m.add_class::<small::OneDesign>()?;
    accessors::register(m)?;
    derivatives::register(m)?;
    reduce_grad::register(m)?;
    sizing::register(m)?;
    reductions::register(m)?;
    m.add_class::<ArmColumns>()?;
    m.add_class::<PlatformColumns>()?;
    m.add_class::<LawColumns>()?;
    m.add_class::<PointToPointColumns>()?;
    m.add_class::<SplineColumns>()?;
    // The point-to-point profiles' names, in the order of their codes.
    m.add("PROFILES", rrcore::Profile::names())?;
    m.add_class::<StateColumns>()?;
    m.add_class::<InitialColumns>()?;
    m.add_class::<TorqueColumns>()?;
    m.add("REDUCTIONS", reduce::REDUCTIONS.to_vec())?;
    m.add("SIMD", rrcore::lanes::simd::isa().name())?;
    // Whether the polynomial sin_cos fuses multiply-add (false on a CPU without FMA).
    m.add("FMA", rrcore::lanes::simd::fused())?;
    m.add("TERM_NAMES", TERM_NAMES.to_vec())?;
    m.add("DRIVE_REDUCTIONS", batch::DRIVE_REDUCTIONS.to_vec())?;
    m.add("DRIVE_FIELDS", columns::DRIVES.names())?;
    m.add("LOAD_NAMES", LOAD_NAMES.to_vec())?;
    m.add("LOAD_REDUCTIONS", reduce::LOAD_REDUCTIONS.to_vec())?;
    m.add("MAX_THREADS", MAX_THREADS)?;
    m.add("MAX_STEPS", MAX_STEPS)?;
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
