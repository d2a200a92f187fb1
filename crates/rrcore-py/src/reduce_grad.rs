//! Gradients of the sweep's reductions with respect to named parameters
//! (`rrcore::batch::reduce_grad`, docs/theory.md §19).

use crate::args::{flag_arg, frame_arg, threads_arg};
use crate::derivatives::params_arg;
use crate::inverse::{batch_series, BatchArg};
use crate::run::{guarded, run};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrcore::batch::reduce_grad::{
    gradients_per_direction, reduce_gradients_until, GRADIENT_REDUCTIONS, LOAD_GRADIENT_REDUCTIONS,
};

/// Gradients of a batch's reductions: a dict of arrays of `n` values keyed
/// `"<name>/<reduction>"` for every parameter name of `wrt` (a list of names from
/// `DERIVATIVE_PARAMS`) and every reduction of `GRADIENT_REDUCTIONS` (with `loads`, also of
/// `LOAD_GRADIENT_REDUCTIONS`). Arguments as for `reduce_inverse`.
#[pyfunction]
#[pyo3(signature = (batch, wrt, frame=None, loads=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn reduce_gradients<'py>(
    py: Python<'py>,
    batch: &Bound<'py, PyAny>,
    wrt: &Bound<'py, PyAny>,
    frame: Option<&Bound<'py, PyAny>>,
    loads: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let call = BatchArg::read(py, batch)?;
        let frame = frame_arg(py, frame)?;
        let with_loads = flag_arg(py, "loads", loads, false)?;
        let threads = threads_arg(py, threads)?;
        let (params, names) = params_arg(py, wrt)?;
        let per = gradients_per_direction(with_loads);
        let reductions: Vec<&str> = GRADIENT_REDUCTIONS
            .iter()
            .chain(LOAD_GRADIENT_REDUCTIONS.iter())
            .copied()
            .collect();
        let keys: Vec<String> = (0..per * params.len())
            .map(|k| format!("{}/{}", names[k / per], reductions[k % per]))
            .collect();
        batch_series(py, call, &keys, true, "the gradients", |batch, bufs| {
            run(py, threads, |stop| {
                reduce_gradients_until(batch, frame, &params, with_loads, bufs, stop)
            })
        })
    })
}

/// Registers the entry and the names of the reductions that have gradients.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(reduce_gradients, m)?)?;
    m.add("GRADIENT_REDUCTIONS", GRADIENT_REDUCTIONS.to_vec())?;
    m.add(
        "LOAD_GRADIENT_REDUCTIONS",
        LOAD_GRADIENT_REDUCTIONS.to_vec(),
    )?;
    Ok(())
}
