//! Joint states of a motion, validation of parameters and the times' one rule: the entries the
//! model objects use at construction and when asked for their states.

use crate::args::{count_arg, times, times_arg};
use crate::classes::{group_arg, law_arg, motion_arg, ArmColumns, PlatformColumns};
use crate::errors::{rr_err, to_py, Class};
use crate::fields::Fields;
use crate::inverse::drives_arg;
use crate::run::{filled, guarded, run_sized};
use numpy::PyArray1;
use pyo3::prelude::*;
use rrcore::batch::{self, MotionBatch};

/// Six mutable output slices.
pub(crate) fn six<'a>(py: Python<'_>, bufs: Vec<&'a mut [f64]>) -> PyResult<[&'a mut [f64]; 6]> {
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
        filled(py, motion.samples(), "the joint states", |out| {
            // Small jobs inline (an optimizer or a simulation's reference calls this often).
            run_sized(py, motion.samples(), None, |stop| {
                batch::joint_states_until(&motion, out, stop)
            })
        })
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

/// Registers the entries of this file.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(joint_states, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(check_times, m)?)?;
    Ok(())
}
