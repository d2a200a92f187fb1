//! Reductions of series computed by another pass (`rrcore::batch::reduce::reduce_series`): a sweep
//! with drive trains reduces the joint torques that include the rotors.

use crate::args::{array_arg, threads_arg, times, times_arg};
use crate::errors::{param_err, rr_err, to_py, Class};
use crate::fields::Fields;
use crate::inverse::drives_arg;
use crate::run::{guarded, run, slices, writers, zeros};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrcore::batch;
use rrcore::batch::reduce::{reduce_series as core_reduce_series, REDUCTIONS};

/// The reductions `REDUCTIONS` of the series `M1`, `M2`, `dphi1`, `dphi2` (each
/// `n * len(t)` values, design-major) over `t`: a dict of arrays of `n` values.
#[pyfunction]
#[pyo3(signature = (t, m1, m2, dphi1, dphi2, *, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn reduce_series<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    m1: &Bound<'py, PyAny>,
    m2: &Bound<'py, PyAny>,
    dphi1: &Bound<'py, PyAny>,
    dphi2: &Bound<'py, PyAny>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let threads = threads_arg(py, threads)?;
        let t = times_arg(py, t)?;
        let t = times(py, &t)?;
        let arrs = [
            array_arg(py, "M1", m1)?,
            array_arg(py, "M2", m2)?,
            array_arg(py, "dphi1", dphi1)?,
            array_arg(py, "dphi2", dphi2)?,
        ];
        let mut series: Vec<&[f64]> = Vec::new();
        for (a, name) in arrs.iter().zip(["M1", "M2", "dphi1", "dphi2"]) {
            series.push(a.as_slice().map_err(|_| {
                param_err(py, name, None, format!("{name}: array is not contiguous"))
            })?);
        }
        let n = if t.is_empty() {
            0
        } else {
            series[0].len() / t.len()
        };
        let arrays = zeros::<f64>(py, REDUCTIONS.len(), n, "float64", "reductions")?;
        {
            let mut w = writers(&arrays);
            let bufs = slices(py, &mut w)?;
            let Ok(out) = <[&mut [f64]; 9]>::try_from(bufs) else {
                return Err(rr_err(
                    py,
                    Class::Internal,
                    "nine reduction buffers expected",
                ));
            };
            let s = [series[0], series[1], series[2], series[3]];
            run(py, threads, |stop| core_reduce_series(t, s, out, stop))?;
        }
        let out = PyDict::new(py);
        for (key, a) in REDUCTIONS.iter().zip(arrays) {
            out.set_item(key, a)?;
        }
        Ok(out)
    })
}

/// Registers the entry.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(reduce_series, m)?)?;
    m.add_function(wrap_pyfunction!(reduce_drives, m)?)?;
    m.add("DRIVE_REDUCTIONS", rrcore::batch::DRIVE_REDUCTIONS.to_vec())?;
    Ok(())
}

/// The drives' reductions (DRIVE_REDUCTIONS) of the series `tau1, tau2, w1, w2` (each
/// `n * len(t)` values) over `t`: a dict of arrays of `n` values.
#[pyfunction]
pub(crate) fn reduce_drives<'py>(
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
