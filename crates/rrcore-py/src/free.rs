//! The free platform's entries (docs/theory.md §13): the platform drive's arrays and inverse
//! dynamics with the platform turning freely.

use crate::args::{array_arg, flag_arg, threads_arg};
use crate::errors::{param_err, to_py};
use crate::inverse::{named, BatchArg};
use crate::run::{filled, guarded, run};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrcore::batch::{self, FreeColumns, FreeInverseOut, PlatformTorqueColumns};

/// The arrays of a free platform's drive: a constant per design (`platform_torque` alone, 1
/// or n values) or samples (`platform_torque` at the times `platform_torque_t`).
pub(crate) struct DriveArrays<'py> {
    m0: Option<PyReadonlyArray1<'py, f64>>,
    t: Option<PyReadonlyArray1<'py, f64>>,
}

impl<'py> DriveArrays<'py> {
    pub(crate) fn read(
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

    pub(crate) fn columns(&self, cubic: bool) -> Option<PlatformTorqueColumns<'_>> {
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
#[pyo3(signature = (batch, *, platform_torque=None, platform_torque_t=None,
    platform_torque_cubic=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn inverse_free<'py>(
    py: Python<'py>,
    batch: &Bound<'py, PyAny>,
    platform_torque: Option<&Bound<'py, PyAny>>,
    platform_torque_t: Option<&Bound<'py, PyAny>>,
    platform_torque_cubic: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let call = BatchArg::read(py, batch)?;
        let threads = threads_arg(py, threads)?;
        let drive = DriveArrays::read(py, platform_torque, platform_torque_t)?;
        let cubic = platform_torque_cubic.filter(|v| !v.is_none());
        let cubic = flag_arg(py, "platform_torque_cubic", cubic, false)?;
        let free = FreeColumns {
            torque: drive.columns(cubic),
            model_free: false,
        };
        let arrays = call.with(py, |batch| {
            free.validate(&batch.platform, batch.motion.n)
                .map_err(|e| to_py(py, e))?;
            let len = batch.motion.samples();
            filled(
                py,
                len,
                "the free platform's series",
                |[m1, m2, theta, omega]| {
                    run(py, threads, |stop| {
                        let out = FreeInverseOut {
                            m1,
                            m2,
                            theta,
                            omega,
                        };
                        batch::inverse_free_until(batch, &free, out, stop)
                    })
                },
            )
        })?;
        named(py, &batch::free_inverse::FREE_INVERSE_NAMES, arrays)
    })
}

/// Registers the entry.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(inverse_free, m)?)?;
    Ok(())
}
