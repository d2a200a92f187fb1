//! The accessors users of rigid-body libraries expect, beside inverse and forward dynamics:
//! the arm's kinematics (positions, velocities, accelerations of its points), the mass matrix,
//! the bias forces and the energies.

use crate::args::frame_of;
use crate::inverse::sample_series;
use crate::run::guarded;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrcore::batch::accessors::{accessors_until, ACCESSOR_NAMES};
use rrcore::batch::kinematics::{kinematics_until, KINEMATICS_NAMES};
use rrcore::batch::Frame;

/// Kinematics of a batch: a dict of flat arrays of `n * len(t)` values, `A.x`, `A.y`, `A.vx`,
/// ..., `C2.ay` and `theta` (the platform's angle); `frame` "platform" (relative to O, as seen
/// on the platform) or "inertial" (origin on the rotation axis).
#[pyfunction]
#[pyo3(signature = (batch, frame=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn kinematics<'py>(
    py: Python<'py>,
    batch: &Bound<'py, PyAny>,
    frame: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let frame = frame.map_or(Ok(Frame::Platform), |f| frame_of(py, f))?;
        let names = &KINEMATICS_NAMES;
        sample_series(
            py,
            batch,
            names,
            "the kinematics",
            threads,
            |batch, bufs, stop| kinematics_until(batch, frame, bufs, stop),
        )
    })
}

/// Mass matrix, bias forces and energies of a batch along its motion: a dict of flat arrays
/// of `n * len(t)` values keyed by `ACCESSOR_NAMES` (`M11 M12 M22 h1 h2 T V H`).
#[pyfunction]
#[pyo3(signature = (batch, threads=None))]
pub fn dynamics_accessors<'py>(
    py: Python<'py>,
    batch: &Bound<'py, PyAny>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let names = &ACCESSOR_NAMES;
        sample_series(py, batch, names, "the accessors", threads, accessors_until)
    })
}

/// Registers the accessors and their constants.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(kinematics, m)?)?;
    m.add("KINEMATICS_NAMES", KINEMATICS_NAMES.to_vec())?;
    m.add_function(wrap_pyfunction!(dynamics_accessors, m)?)?;
    m.add("ACCESSOR_NAMES", ACCESSOR_NAMES.to_vec())?;
    Ok(())
}
