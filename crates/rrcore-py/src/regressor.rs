//! The regressor entry (`_core.regressor`): `M = Y pi` in the base inertial parameters
//! (rrcore::regressor, docs/theory.md §17).

use crate::inverse::sample_series;
use crate::run::guarded;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrcore::batch::regressor::{regressor_until, REGRESSOR_NAMES};

/// The regressor of a batch: a dict of eight flat arrays of `n * len(t)` values named by
/// `REGRESSOR_NAMES` (`M1.A11` ... `M2.K2`). Arguments as for `inverse_dynamics`; the motion
/// is a law or joint states. A central field is a ParameterError.
#[pyfunction]
#[pyo3(signature = (batch, threads=None))]
pub fn regressor<'py>(
    py: Python<'py>,
    batch: &Bound<'py, PyAny>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let names = &REGRESSOR_NAMES;
        sample_series(py, batch, names, "the regressor", threads, regressor_until)
    })
}

/// Registers the entry and the names of its columns and of the base parameters.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(regressor, m)?)?;
    m.add("REGRESSOR_NAMES", REGRESSOR_NAMES.to_vec())?;
    m.add(
        "BASE_NAMES",
        rrcore::algorithm::regressor::BASE_NAMES.to_vec(),
    )?;
    Ok(())
}
