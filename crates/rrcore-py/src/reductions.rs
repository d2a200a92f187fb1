//! Reductions of series computed by another pass (`rrcore::batch::reduce::reduce_series`): a sweep
//! with drive trains reduces the joint torques that include the rotors.

use crate::args::{array_arg, threads_arg, times, times_arg};
use crate::errors::{param_err, to_py};
use crate::fields::Fields;
use crate::inverse::{drives_arg, named};
use crate::run::{filled, guarded, run};
use numpy::PyReadonlyArray1;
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
        let arrs = series_arrays(
            py,
            [("M1", m1), ("M2", m2), ("dphi1", dphi1), ("dphi2", dphi2)],
        )?;
        let series = series_of(&arrs, ["M1", "M2", "dphi1", "dphi2"], |name| {
            param_err(py, name, None, format!("{name}: array is not contiguous"))
        })?;
        let n = designs(&series, t);
        let arrays = filled::<9>(py, n, "reductions", |out| {
            run(py, threads, |stop| core_reduce_series(t, series, out, stop))
        })?;
        let out = named(py, &REDUCTIONS, arrays)?;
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
        let arrs = series_arrays(py, [("tau1", tau1), ("tau2", tau2), ("w1", w1), ("w2", w2)])?;
        let series = series_of(&arrs, ["tau1", "tau2", "w1", "w2"], |_| {
            param_err(py, "drives", None, "series not contiguous")
        })?;
        let n = designs(&series, t);
        let arrays = filled::<7>(py, n, "reductions", |out| {
            batch::reduce_drives(t, &dc, series, out).map_err(|e| to_py(py, e))
        })?;
        let out = named(py, &batch::DRIVE_REDUCTIONS, arrays)?;
        Ok(out)
    })
}

/// The four series `named` (argument name, object) as 1-D float64 arrays, read in order.
fn series_arrays<'py>(
    py: Python<'py>,
    named: [(&str, &Bound<'py, PyAny>); 4],
) -> PyResult<[PyReadonlyArray1<'py, f64>; 4]> {
    let [a, b, c, d] = named;
    Ok([
        array_arg(py, a.0, a.1)?,
        array_arg(py, b.0, b.1)?,
        array_arg(py, c.0, c.1)?,
        array_arg(py, d.0, d.1)?,
    ])
}

/// The values of the series `arrs` (named `names`), each contiguous, else `refuse(name)`.
fn series_of<'a>(
    arrs: &'a [PyReadonlyArray1<'_, f64>; 4],
    names: [&str; 4],
    refuse: impl Fn(&str) -> PyErr,
) -> PyResult<[&'a [f64]; 4]> {
    let mut series: [&[f64]; 4] = [&[]; 4];
    for ((s, a), name) in series.iter_mut().zip(arrs).zip(names) {
        *s = a.as_slice().map_err(|_| refuse(name))?;
    }
    Ok(series)
}

/// The designs the series hold over `t`: the first one's length over `t`'s (0 without times).
fn designs(series: &[&[f64]; 4], t: &[f64]) -> usize {
    if t.is_empty() {
        0
    } else {
        series[0].len() / t.len()
    }
}
