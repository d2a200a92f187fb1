//! Inverse dynamics from Python: `inverse_dynamics` (its first step the small path of one
//! design, `small.rs`), the sweep's reductions of a batch (`reduce_inverse`), and the reading
//! of a batch call's columns that every batch entry shares ([`with_batch`], [`batch_series`]).

use crate::args::{count_arg, flag_arg, frame_arg, threads_arg, times, times_arg, unset};
use crate::classes::{group_arg, motion_arg, ArmColumns, PlatformColumns};
use crate::columns::{self, Columns};
use crate::errors::{param_err, rr_err, to_py, Class};
use crate::fields::Fields;
use crate::out;
use crate::run::{guarded, run, run_sized, slices, writers, zeros};
use crate::small;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rrcore::batch::reduce;
use rrcore::batch::{
    self, Batch, Frame, InverseOut, LoadsOut, MotionBatch, LOAD_NAMES, TERM_NAMES,
};
use rrcore::error::Stop;

/// A batch call's first argument, `(n, arm, platform, motion, t)`: the count of designs, the
/// column groups (`ArmColumns`, `PlatformColumns`, a law's columns or `StateColumns`, each a
/// class instance or a dict of its fields) and the times. Every batch entry takes it whole.
pub(crate) struct BatchArg<'py> {
    /// The count as given (an entry reads it with [`BatchArg::count`]).
    pub(crate) n: Bound<'py, PyAny>,
    pub(crate) arm: Bound<'py, PyAny>,
    pub(crate) platform: Bound<'py, PyAny>,
    pub(crate) motion: Bound<'py, PyAny>,
    pub(crate) t: Bound<'py, PyAny>,
}

impl<'py> BatchArg<'py> {
    /// Unpacks the tuple (anything else is a ParameterError naming it).
    pub(crate) fn read(py: Python<'py>, batch: &Bound<'py, PyAny>) -> PyResult<Self> {
        let bad = || {
            param_err(
                py,
                "batch",
                Some(batch),
                "batch: expected a tuple (n, arm, platform, motion, t)",
            )
        };
        let tuple = batch.cast::<PyTuple>().map_err(|_| bad())?;
        if tuple.len() != 5 {
            return Err(bad());
        }
        let item = |i: usize| tuple.get_item(i);
        let (n, arm, platform, motion, t) = (item(0)?, item(1)?, item(2)?, item(3)?, item(4)?);
        Ok(BatchArg {
            n,
            arm,
            platform,
            motion,
            t,
        })
    }

    /// The count of designs.
    pub(crate) fn count(&self, py: Python<'py>) -> PyResult<usize> {
        count_arg(py, "n", &self.n)
    }

    /// Reads the columns and times, checks every input (before anything is allocated) and
    /// hands the batch to `f`: the one place where the batch entries build their input.
    pub(crate) fn with<T>(
        &self,
        py: Python<'py>,
        f: impl FnOnce(&Batch<'_>) -> PyResult<T>,
    ) -> PyResult<T> {
        let n = self.count(py)?;
        let (arm, platform, motion) = (
            group_arg::<ArmColumns>(py, &self.arm)?.read(py)?,
            group_arg::<PlatformColumns>(py, &self.platform)?.read(py)?,
            motion_arg(py, &self.motion)?.read(py)?,
        );
        let t = times_arg(py, &self.t)?;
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

/// The arrays named `names` of `n * len(t)` values each (or of `n` values with `per_design`)
/// that `fill` writes for a batch call (read by [`with_batch`]), returned as a dict by name:
/// what the batch entries (kinematics, accessors, regressor, derivatives, ...) share.
/// `what` names the arrays in a MemoryError; `fill` gets the batch and the arrays' slices.
/// Reductions per design (`per_design`) need two times at least, checked before anything is
/// allocated.
pub(crate) fn batch_series<'py, S: AsRef<str>>(
    py: Python<'py>,
    call: BatchArg<'py>,
    names: &[S],
    per_design: bool,
    what: &str,
    fill: impl FnOnce(&Batch<'_>, Vec<&mut [f64]>) -> PyResult<()>,
) -> PyResult<Bound<'py, PyDict>> {
    let arrays = call.with(py, |batch| {
        let len = if per_design {
            batch::check_times("t", batch.motion.t, 2).map_err(|e| to_py(py, e))?;
            batch.motion.n
        } else {
            batch.motion.samples()
        };
        let arrays = zeros::<f64>(py, names.len(), len, "float64", what)?;
        {
            let mut w = writers(&arrays);
            fill(batch, slices(py, &mut w)?)?;
        }
        Ok(arrays)
    })?;
    named(py, names, arrays)
}

/// [`batch_series`] of one value per sample, each written by `kernel` (the core's batch pass)
/// on `threads` threads, inline when the batch is small: kinematics, accessors, regressor.
pub(crate) fn sample_series<'py, S: AsRef<str>>(
    py: Python<'py>,
    batch: &Bound<'py, PyAny>,
    names: &[S],
    what: &str,
    threads: Option<&Bound<'py, PyAny>>,
    kernel: impl FnOnce(&Batch<'_>, Vec<&mut [f64]>, &Stop) -> rrcore::Result<()> + Send,
) -> PyResult<Bound<'py, PyDict>> {
    let call = BatchArg::read(py, batch)?;
    let threads = threads_arg(py, threads)?;
    batch_series(py, call, names, false, what, |batch, bufs| {
        let len = batch.motion.samples();
        run_sized(py, len, threads, |stop| kernel(batch, bufs, stop))
    })
}

/// A dict of `arrays` by `names`, in order.
pub(crate) fn named<'py, S: AsRef<str>, A: IntoPyObject<'py>>(
    py: Python<'py>,
    names: &[S],
    arrays: impl IntoIterator<Item = A>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (name, a) in names.iter().zip(arrays) {
        out.set_item(name.as_ref(), a)?;
    }
    Ok(out)
}

/// Motor torques of a batch: returns a dict of flat arrays of `n * len(t)` values, `M1`,
/// `M2` and, when `terms` (platform frame), `<term>.M1`, `<term>.M2` for every term. With
/// `loads`, also the loads on the platform `Fx`, `Fy`, `Mz`, `M0` (LOAD_NAMES) and, with
/// `terms` in the platform frame, `<term>.Fx` ... `<term>.M0`.
/// `arm`, `platform`: ArmColumns, PlatformColumns; `motion`: LawColumns or StateColumns.
/// `out=(M1, M2)`: two 1-D, C-contiguous, writeable float64 arrays of `n * len(t)` values to
/// fill instead of fresh ones (returned under `M1`, `M2`).
///
/// `batch` is `(n, arm, platform, motion, t)` ([`BatchArg`]). With `n` None, `arm`,
/// `platform` and `motion` are the model objects (`rrplane.Arm`, ...) of a call of one
/// design, and the entry's first step is the small path (`small::inverse`): it returns the
/// `InverseResult` of a plain call, or None for any other (the caller then converts the
/// objects to columns and calls again with `n`).
#[pyfunction]
#[pyo3(signature = (batch, frame=None, terms=None, threads=None,
    loads=None, drives=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn inverse_dynamics<'py>(
    py: Python<'py>,
    batch: &Bound<'py, PyAny>,
    frame: Option<&Bound<'py, PyAny>>,
    terms: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    loads: Option<&Bound<'py, PyAny>>,
    drives: Option<&Bound<'py, PyAny>>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    guarded(py, || {
        let call = BatchArg::read(py, batch)?;
        if call.n.is_none() {
            // `loads` as the Python layer passes its default (exactly False); the rest unset.
            let plain =
                small::is_false(loads) && [terms, threads, drives, out].into_iter().all(unset);
            let (arm, platform, motion) = (&call.arm, &call.platform, &call.motion);
            let r = small::inverse(py, arm, platform, motion, &call.t, frame, plain)?;
            return Ok(r.unwrap_or_else(|| py.None().into_bound(py)));
        }
        let out: Option<(Bound<'py, PyAny>, Bound<'py, PyAny>)> = out
            .filter(|o| !o.is_none())
            .map(|o| o.extract())
            .transpose()
            .map_err(|_| param_err(py, "out", None, "out: expected a pair of arrays (M1, M2)"))?;
        let frame = frame_arg(py, frame)?;
        let drive_cols = drives_arg(py, drives)?;
        let drive_held = drive_cols.as_ref().map(|c| c.read(py)).transpose()?;
        let drive_cols = drive_held.as_ref().map(|h| h.drives()).transpose()?;
        let terms = flag_arg(py, "terms", terms, false)?;
        let loads = flag_arg(py, "loads", loads, false)?;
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
        call.with(py, |batch| {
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
        .and_then(|arrays| Ok(named(py, &names, arrays)?.into_any()))
    })
}

/// Sweep reductions of a batch (rrcore::batch::reduce): a dict of the arrays of `n` values named
/// by `REDUCTIONS` (the last, `nonfinite`, is 1.0 for a design with a non-finite torque or
/// power sample). With `loads`, also the reductions of the loads named by `LOAD_REDUCTIONS`.
/// Arguments as for [`inverse_dynamics`].
/// `linear=False` forces the direct path (default: the regressor's fast path when the designs
/// share their kinematics and differ only in inertial parameters, see rrcore's batch::linear).
#[pyfunction]
#[pyo3(signature = (batch, frame=None, threads=None, loads=None,
    linear=None))]
#[allow(clippy::too_many_arguments)]
fn reduce_inverse<'py>(
    py: Python<'py>,
    batch: &Bound<'py, PyAny>,
    frame: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    loads: Option<&Bound<'py, PyAny>>,
    linear: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let call = BatchArg::read(py, batch)?;
        let frame = frame_arg(py, frame)?;
        let threads = threads_arg(py, threads)?;
        let loads = flag_arg(py, "loads", loads, false)?;
        let linear = flag_arg(py, "linear", linear, true)?;
        let mut names: Vec<&str> = reduce::REDUCTIONS.to_vec();
        if loads {
            names.extend(reduce::LOAD_REDUCTIONS);
        }
        batch_series(
            py,
            call,
            &names,
            true,
            "the sweep reductions",
            |batch, mut bufs| {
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
                })
            },
        )
    })
}

/// Registers the entries of this file.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(reduce_inverse, m)?)?;
    m.add("TERM_NAMES", TERM_NAMES.to_vec())?;
    m.add("LOAD_NAMES", LOAD_NAMES.to_vec())?;
    m.add("REDUCTIONS", reduce::REDUCTIONS.to_vec())?;
    m.add("LOAD_REDUCTIONS", reduce::LOAD_REDUCTIONS.to_vec())?;
    m.add("SIMD", rrcore::lanes::simd::isa().name())?;
    // Whether the polynomial sin_cos fuses multiply-add (false on a CPU without FMA).
    m.add("FMA", rrcore::lanes::simd::fused())?;
    Ok(())
}
