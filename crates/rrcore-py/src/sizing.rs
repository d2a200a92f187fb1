//! Sizing: the shortest duration of a move the drives allow (`rrcore::batch::sizing`).

use crate::args::{count_arg, float_arg, threads_arg};
use crate::classes::{group_arg, law_arg, ArmColumns, PlatformColumns};
use crate::columns::{self, Columns};
use crate::errors::param_err;
use crate::fields::Fields;
use crate::inverse::named;
use crate::run::{filled, guarded, run};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrcore::batch::sizing::{
    min_duration as core_min_duration, SizingOptions, SizingOut, FLOOR, LIMIT_NAMES, NO_BINDING,
};

/// The shortest duration of each design's law (`LawColumns` or `PointToPointColumns`; its
/// own duration is the search's start) such that both drives (a dict of `DriveColumns`
/// fields, `gear1` ...) stay within their limits, on a platform of constant rate. Returns a
/// dict of arrays of `n` values: `duration` (s; inf: no duration meets the limits, 0: none
/// binds), `binding` (index in `LIMIT_NAMES`, -1: none), `evaluations`, and one ratio of a
/// limit to its use per name of `LIMIT_NAMES`.
#[pyfunction]
#[pyo3(signature = (n, arm, platform, law, drives, *, samples=None, max_iter=None, rtol=None,
    threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn min_duration<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    law: &Bound<'py, PyAny>,
    drives: &Bound<'py, PyAny>,
    samples: Option<&Bound<'py, PyAny>>,
    max_iter: Option<&Bound<'py, PyAny>>,
    rtol: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let n = count_arg(py, "n", n)?;
        let given = |v: Option<&Bound<'py, PyAny>>| v.filter(|v| !v.is_none()).cloned();
        let mut opts = SizingOptions::default();
        if let Some(v) = given(samples) {
            opts.samples = count_arg(py, "samples", &v)?;
        }
        if let Some(v) = given(max_iter) {
            opts.max_iter = count_arg(py, "max_iter", &v)?;
        }
        if let Some(v) = given(rtol) {
            opts.rtol = float_arg(py, "rtol", &v)?;
        }
        let threads = threads_arg(py, threads)?;
        let dict = drives.cast::<PyDict>().map_err(|_| {
            param_err(
                py,
                "drives",
                Some(drives),
                "drives: expected a dict of DriveColumns fields".to_string(),
            )
        })?;
        let dcols = Columns::from_dict(py, &columns::DRIVES, Some(dict))?;
        let (a, p, l) = (
            group_arg::<ArmColumns>(py, arm)?.read(py)?,
            group_arg::<PlatformColumns>(py, platform)?.read(py)?,
            law_arg(py, law)?.read(py)?,
        );
        let dh = dcols.read(py)?;
        let (a, p, l, d) = (a.arm()?, p.platform()?, l.law()?, dh.drives()?);
        let arrays = filled(
            py,
            n,
            "the sizing",
            |[duration, binding, evaluations, m0, m1, m2, m3, m4, m5]| {
                let out = SizingOut {
                    duration,
                    binding,
                    evaluations,
                    margins: [m0, m1, m2, m3, m4, m5],
                };
                run(py, threads, |stop| {
                    core_min_duration(n, &a, &p, &l, &d, &opts, out, stop)
                })
            },
        )?;
        let names: Vec<&str> = ["duration", "binding", "evaluations"]
            .into_iter()
            .chain(LIMIT_NAMES)
            .collect();
        named(py, &names, arrays)
    })
}

/// Registers the sizing entry and its constants.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(min_duration, m)?)?;
    m.add("LIMIT_NAMES", LIMIT_NAMES.to_vec())?;
    m.add("NO_BINDING", NO_BINDING)?;
    m.add("SIZING_FLOOR", FLOOR)?;
    Ok(())
}
