//! The scalar arguments of the entries (counts, threads, reals, flags, strings, times,
//! frame), converted by hand so that a wrong type is a ParameterError naming the argument.

use crate::errors::param_err;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyString, PyTuple};
use rrcore::batch::Frame;

/// A count argument (`n`): a non-negative Python or numpy integer, not a bool.
pub fn count_arg(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<usize> {
    let bad = || {
        param_err(
            py,
            name,
            Some(v),
            format!("{name} = {v}: expected a non-negative integer"),
        )
    };
    if v.is_instance_of::<PyBool>()
        || v.is_instance_of::<PyFloat>()
        || v.is_instance_of::<PyString>()
    {
        return Err(bad());
    }
    v.extract::<usize>().map_err(|_| bad())
}

/// Largest `threads=` accepted (exported as `rrplane._core.MAX_THREADS`): more threads than
/// this only cost memory and start-up time on any machine rrplane targets.
pub const MAX_THREADS: usize = 256;

/// `threads=`: None, or an integer in `1 ..= MAX_THREADS`.
pub fn threads_arg(py: Python<'_>, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    let Some(v) = v.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    let bad = || {
        param_err(
            py,
            "threads",
            Some(v),
            format!("threads = {v}: expected None or an integer from 1 to {MAX_THREADS}"),
        )
    };
    let k = count_arg(py, "threads", v).map_err(|_| bad())?;
    if k == 0 || k > MAX_THREADS {
        return Err(bad());
    }
    Ok(Some(k))
}

/// A real-number argument: a Python or numpy number (not a bool or a string).
pub fn float_arg(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    let bad = || {
        param_err(
            py,
            name,
            Some(v),
            format!("{name} = {v}: expected a real number"),
        )
    };
    if v.is_instance_of::<PyBool>() || v.is_instance_of::<PyString>() {
        return Err(bad());
    }
    if !(v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>() || v.hasattr("__float__")?) {
        return Err(bad());
    }
    v.extract::<f64>().map_err(|_| bad())
}

/// A flag argument: exactly True or False (or a numpy bool).
pub fn bool_arg(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    v.extract::<bool>().map_err(|_| {
        param_err(
            py,
            name,
            Some(v),
            format!("{name} = {v}: expected True or False"),
        )
    })
}

/// An optional flag argument ([`bool_arg`]): `default` when unset.
pub fn flag_arg(
    py: Python<'_>,
    name: &str,
    v: Option<&Bound<'_, PyAny>>,
    default: bool,
) -> PyResult<bool> {
    v.map_or(Ok(default), |v| bool_arg(py, name, v))
}

/// A string argument.
pub fn str_arg(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    v.extract::<String>().map_err(|_| {
        param_err(
            py,
            name,
            Some(v),
            format!("{name} = {v}: expected a string"),
        )
    })
}

pub fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// The times: a 1-D, contiguous float64 array.
pub fn times_arg<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
) -> PyResult<PyReadonlyArray1<'py, f64>> {
    let t: PyReadonlyArray1<'py, f64> = v.extract().map_err(|_| {
        // A 1-D float64 array that cannot be borrowed is one another call is writing.
        let message = if v.cast::<PyArray1<f64>>().is_ok() {
            "t: the array is in use (another call is writing it, as its out=)".to_string()
        } else {
            format!(
                "t: expected a 1-D float64 numpy array, got {}",
                type_name(v)
            )
        };
        param_err(py, "t", Some(v), message)
    })?;
    if t.as_slice().is_err() {
        return Err(param_err(
            py,
            "t",
            None,
            "t: array is not contiguous and aligned",
        ));
    }
    Ok(t)
}

/// The times as a slice (contiguity checked by [`times_arg`]).
pub fn times<'a>(py: Python<'_>, t: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
    t.as_slice()
        .map_err(|_| param_err(py, "t", None, "t: array is not contiguous"))
}

/// The optional `frame` argument ([`frame_of`]): the inertial formulation when unset.
pub fn frame_arg(py: Python<'_>, v: Option<&Bound<'_, PyAny>>) -> PyResult<Frame> {
    v.map_or(Ok(Frame::Inertial), |f| frame_of(py, f))
}

pub fn frame_of(py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<Frame> {
    match str_arg(py, "frame", v)?.as_str() {
        "inertial" => Ok(Frame::Inertial),
        "platform" => Ok(Frame::Platform),
        other => Err(param_err(
            py,
            "frame",
            Some(v),
            format!("frame = {other:?}: expected 'inertial' or 'platform'"),
        )),
    }
}

/// A 1-D, contiguous float64 array argument named `name`.
pub fn array_arg<'py>(
    py: Python<'py>,
    name: &str,
    v: &Bound<'py, PyAny>,
) -> PyResult<PyReadonlyArray1<'py, f64>> {
    let a: PyReadonlyArray1<'py, f64> = v.extract().map_err(|_| {
        param_err(
            py,
            name,
            Some(v),
            format!(
                "{name}: expected a 1-D float64 numpy array, got {}",
                type_name(v)
            ),
        )
    })?;
    if a.as_slice().is_err() {
        return Err(param_err(
            py,
            name,
            None,
            format!("{name}: array is not contiguous"),
        ));
    }
    Ok(a)
}

/// Whether an optional argument is unset (not passed, or None).
pub(crate) fn unset(v: Option<&Bound<'_, PyAny>>) -> bool {
    v.is_none_or(|v| v.is_none())
}

/// Whether `v` is exactly the str `s` (a str subclass is not: it takes the general path).
pub(crate) fn is_str(v: &Bound<'_, PyAny>, s: &str) -> bool {
    v.cast_exact::<PyString>()
        .is_ok_and(|v| v.to_str().is_ok_and(|v| v == s))
}

/// An argument the fast path takes as it is: None, or a value of exactly the plain type the
/// general path would accept unchanged. `Err(())`: anything else (the general path converts or
/// refuses it, with its message).
pub(crate) type Plain<T> = Result<Option<T>, ()>;

/// None, or an exact float, finite and positive (as `as_real(..., positive=True)` keeps it).
pub(crate) fn plain_positive(v: &Bound<'_, PyAny>) -> Plain<f64> {
    if v.is_none() {
        return Ok(None);
    }
    let x = v.cast_exact::<PyFloat>().map_err(|_| ())?.value();
    (x.is_finite() && x > 0.0).then_some(Some(x)).ok_or(())
}

/// None, or an exact int (not a bool) in `least ..= most`.
pub(crate) fn plain_count(v: &Bound<'_, PyAny>, least: u64, most: u64) -> Plain<u64> {
    if v.is_none() {
        return Ok(None);
    }
    let k: u64 = v
        .cast_exact::<PyInt>()
        .map_err(|_| ())?
        .extract()
        .map_err(|_| ())?;
    (least..=most).contains(&k).then_some(Some(k)).ok_or(())
}

/// None, or an exact tuple or list of two finite numbers (exact floats, or exact ints of at
/// most 2^53 in magnitude, which convert exactly), as `(phi1, phi2)`.
pub(crate) fn plain_pair(v: &Bound<'_, PyAny>) -> Plain<[f64; 2]> {
    if v.is_none() {
        return Ok(None);
    }
    let items: Vec<Bound<'_, PyAny>> = if let Ok(t) = v.cast_exact::<PyTuple>() {
        t.iter().collect()
    } else if let Ok(l) = v.cast_exact::<PyList>() {
        l.iter().collect()
    } else {
        return Err(());
    };
    let one = |x: &Bound<'_, PyAny>| -> Result<f64, ()> {
        if let Ok(f) = x.cast_exact::<PyFloat>() {
            let f = f.value();
            return f.is_finite().then_some(f).ok_or(());
        }
        let i: i64 = x
            .cast_exact::<PyInt>()
            .map_err(|_| ())?
            .extract()
            .map_err(|_| ())?;
        (i.unsigned_abs() <= 1 << 53).then_some(i as f64).ok_or(())
    };
    match items.as_slice() {
        [a, b] => Ok(Some([one(a)?, one(b)?])),
        _ => Err(()),
    }
}

/// Registers the arguments' limits.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("MAX_THREADS", MAX_THREADS)?;
    Ok(())
}
