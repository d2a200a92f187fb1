//! Exact derivatives of the motor torques and the loads with respect to named parameters
//! (the core's dual-number pass, `rrcore::batch::derivatives`).

use crate::args::{flag_arg, frame_arg, str_arg, threads_arg};
use crate::errors::param_err;
use crate::fields::Fields;
use crate::inverse::{batch_series, drives_arg, BatchArg};
use crate::run::{guarded, run_sized};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rrcore::batch::derivatives::inverse_derivatives_with_drives_until;
use rrcore::batch::derivatives::outputs::output_names;
use rrcore::batch::derivatives::params::{Param, PARAM_NAMES};

/// Derivatives of a batch's torques (and with `loads` its loads): a dict of flat arrays of
/// `n * len(t)` values keyed `"<name>/<output>"` (`M1 M2`, then `Fx Fy Mz M0`) for every
/// parameter name of `wrt`, a list of names from `DERIVATIVE_PARAMS`. With `drives` (a dict
/// of `DriveColumns` fields) the torques include the rotors and each name also has `tau1`,
/// `tau2` (the motor-side torques' derivatives, after the loads).
#[pyfunction]
#[pyo3(signature = (batch, wrt, frame=None, loads=None, threads=None,
    drives=None))]
#[allow(clippy::too_many_arguments)]
pub fn inverse_derivatives<'py>(
    py: Python<'py>,
    batch: &Bound<'py, PyAny>,
    wrt: &Bound<'py, PyAny>,
    frame: Option<&Bound<'py, PyAny>>,
    loads: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    drives: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let call = BatchArg::read(py, batch)?;
        let frame = frame_arg(py, frame)?;
        let with_loads = flag_arg(py, "loads", loads, false)?;
        let threads = threads_arg(py, threads)?;
        let drive_cols = drives_arg(py, drives)?;
        let drive_held = drive_cols.as_ref().map(|c| c.read(py)).transpose()?;
        let drive_cols = drive_held.as_ref().map(|h| h.drives()).transpose()?;
        let (params, names) = params_arg(py, wrt)?;
        let outputs = output_names(with_loads, drive_cols.is_some());
        let per = outputs.len();
        let keys: Vec<String> = (0..per * params.len())
            .map(|k| format!("{}/{}", names[k / per], outputs[k % per]))
            .collect();
        batch_series(py, call, &keys, false, "the derivatives", |batch, bufs| {
            // A derivative sample costs a few value samples: inline below a chunk's worth.
            let work = batch.motion.samples().saturating_mul(1 + params.len());
            run_sized(py, work, threads, |stop| {
                let drives = drive_cols.as_ref();
                inverse_derivatives_with_drives_until(
                    batch, drives, frame, &params, with_loads, bufs, stop,
                )
            })
        })
    })
}

/// The parameters of a `wrt` list of names (from `DERIVATIVE_PARAMS`, each once), with the
/// names as given.
pub(crate) fn params_arg(
    py: Python<'_>,
    wrt: &Bound<'_, PyAny>,
) -> PyResult<(Vec<Param>, Vec<String>)> {
    let list = wrt.cast::<PyList>().map_err(|_| {
        param_err(
            py,
            "wrt",
            Some(wrt),
            format!("wrt = {wrt}: expected a list of parameter names"),
        )
    })?;
    let mut params: Vec<Param> = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for item in list.iter() {
        let name = str_arg(py, "wrt", &item)?;
        let p = Param::from_name(&name).ok_or_else(|| {
            param_err(
                py,
                "wrt",
                Some(&item),
                format!(
                    "wrt = {name:?}: not a parameter with a derivative; the known ones are {}",
                    PARAM_NAMES.join(", ")
                ),
            )
        })?;
        if params.contains(&p) {
            return Err(param_err(
                py,
                "wrt",
                Some(&item),
                format!("wrt = {name:?}: named twice"),
            ));
        }
        params.push(p);
        names.push(name);
    }
    Ok((params, names))
}

/// Registers the derivative pass and its parameter names.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(inverse_derivatives, m)?)?;
    m.add("DERIVATIVE_PARAMS", PARAM_NAMES.to_vec())?;
    Ok(())
}
