//! The spline basis entry (`_core.spline_basis`): the uniform cubic B-spline basis and its
//! derivatives at given `tau` (rrcore::model::spline, docs/theory.md §20), so the Python
//! optimizer chains the core's torque derivatives with the very functions the law evaluates.

use crate::args::{array_arg, count_arg};
use crate::errors::to_py;
use crate::run::{filled, guarded};
use numpy::PyArray1;
use pyo3::prelude::*;

/// The basis of `knots` uniform intervals at `tau` (1-D float64): three flat arrays
/// `[B, dB/dtau, d2B/dtau2]`, each of `len(tau) * (knots + 3)` values, row by row.
#[pyfunction]
#[pyo3(signature = (knots, tau))]
pub fn spline_basis<'py>(
    py: Python<'py>,
    knots: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<Vec<Bound<'py, PyArray1<f64>>>> {
    guarded(py, || {
        let knots = count_arg(py, "knots", knots)?;
        let tau = array_arg(py, "tau", tau)?;
        let tau = tau.as_slice()?;
        // The knot count first (an empty table checks it), so a bad one is never allocated.
        let basis = rrcore::model::spline::basis_table;
        basis(knots, &[], [&mut [], &mut [], &mut []]).map_err(|e| to_py(py, e))?;
        let len = tau.len().saturating_mul(knots.saturating_add(3));
        filled(py, len, "the spline basis", |out| {
            basis(knots, tau, out).map_err(|e| to_py(py, e))
        })
    })
}

/// Registers the entry.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(spline_basis, m)?)?;
    Ok(())
}
