//! Output arrays of the entries: the caller's `out=` arrays checked (shape, layout, distinct,
//! writable) and new arrays filled before anyone else sees them. Every entry that writes
//! arrays takes them from here, so that the same `out=` mistake gets the same message.

use crate::errors::param_err;
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// A shape as Python writes it: `(3,)`, `(2, 3)`.
pub(crate) fn py_shape(s: &[usize]) -> String {
    match s {
        [k] => format!("({k},)"),
        _ => format!(
            "({})",
            s.iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// An output array given by the caller (`out=`): a C-contiguous float64 array of shape
/// `shape`, or a ParameterError naming it and what is wrong (a read-only one is refused when
/// it is borrowed for writing, [`try_writers`]).
pub(crate) fn out_array<'py>(
    py: Python<'py>,
    name: &str,
    v: &Bound<'py, PyAny>,
    shape: &[usize],
) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
    let bad = |why: String| param_err(py, name, None, format!("{name}: {why}"));
    let a = v.cast::<numpy::PyArrayDyn<f64>>().map_err(|_| {
        bad(format!(
            "expected a float64 numpy array to fill, got {}",
            crate::args::type_name(v)
        ))
    })?;
    if !a.is_c_contiguous() {
        return Err(bad("the array to fill is not C-contiguous".into()));
    }
    if !(a.data() as usize).is_multiple_of(std::mem::align_of::<f64>()) {
        return Err(bad(
            "the array to fill is misaligned (its data does not start on an 8-byte \
             boundary: a view into a byte buffer at an odd offset); pass numpy.empty(shape)"
                .into(),
        ));
    }
    if a.shape() != shape {
        return Err(bad(format!(
            "the array to fill has shape {}; expected {}",
            py_shape(a.shape()),
            py_shape(shape)
        )));
    }
    Ok(a.clone())
}

/// The caller's `out=(M1, M2)` of a batch entry: two distinct 1-D arrays of `len` values each
/// (checked by [`out_array`]).
pub(crate) fn out_pair<'py>(
    py: Python<'py>,
    pair: &(Bound<'py, PyAny>, Bound<'py, PyAny>),
    len: usize,
) -> PyResult<Vec<Bound<'py, PyArray1<f64>>>> {
    let a1 = out_array(py, "out.M1", &pair.0, &[len])?;
    let a2 = out_array(py, "out.M2", &pair.1, &[len])?;
    if a1.is(&a2) {
        return Err(param_err(
            py,
            "out",
            None,
            "out: M1 and M2 are the same array",
        ));
    }
    Ok(vec![
        a1.cast_into::<PyArray1<f64>>()?,
        a2.cast_into::<PyArray1<f64>>()?,
    ])
}

/// Mutable views of output arrays, some of them the caller's: an array already borrowed (an
/// input given as an output too, say) is a ParameterError, not a panic.
pub(crate) fn try_writers<'py>(
    py: Python<'py>,
    arrays: &[Bound<'py, PyArray1<f64>>],
) -> PyResult<Vec<numpy::PyReadwriteArray1<'py, f64>>> {
    arrays
        .iter()
        .map(|a| {
            a.try_readwrite().map_err(|_| {
                param_err(
                    py,
                    "out",
                    None,
                    "out: an array to fill is read-only or in use (is it also an input, or \
                     given twice?)",
                )
            })
        })
        .collect()
}

/// The caller's `out=` of `simulate`: `k` distinct 1-D arrays of `len` values each.
pub(crate) fn out_series<'py>(
    py: Python<'py>,
    given: &[Bound<'py, PyAny>],
    k: usize,
    len: usize,
) -> PyResult<Vec<Bound<'py, PyArray1<f64>>>> {
    if given.len() != k {
        return Err(param_err(
            py,
            "out",
            None,
            format!("out: expected {k} arrays to fill, got {}", given.len()),
        ));
    }
    let mut arrays: Vec<Bound<'py, PyArray1<f64>>> = Vec::with_capacity(k);
    for (i, v) in given.iter().enumerate() {
        let a = out_array(py, &format!("out[{i}]"), v, &[len])?.cast_into::<PyArray1<f64>>()?;
        if arrays.iter().any(|b| b.is(&a)) {
            return Err(param_err(py, "out", None, "out: an array is given twice"));
        }
        arrays.push(a);
    }
    Ok(arrays)
}

/// New float64 arrays of zeros (`fresh`, just made by the caller and not yet seen by anyone
/// else) handed to `fill` as mutable slices, without rust-numpy's borrow tracking.
#[allow(unsafe_code)]
pub(crate) fn fill_fresh<R>(
    fresh: &[Bound<'_, PyArray1<f64>>],
    fill: impl FnOnce(Vec<&mut [f64]>) -> PyResult<R>,
) -> PyResult<R> {
    let mut slices = Vec::with_capacity(fresh.len());
    for a in fresh {
        // SAFETY: each array was just made by the caller, contiguous, and no other reference
        // to it exists until the caller returns it: these slices are its only views while
        // `fill` runs. Python code that may run meanwhile (other threads while the GIL is
        // released, a signal handler) cannot reach them, so rust-numpy's borrow tracking (a
        // registration per array, a sizeable part of a small call) has nothing to guard.
        slices.push(unsafe { a.as_slice_mut()? });
    }
    fill(slices)
}

/// Two float64 arrays (`M1`, `M2`).
pub(crate) type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Two new float64 arrays of `len` values, written by `fill` before anyone else sees them:
/// `fill` must write every value when it returns Ok (the small path's kernel does; on an error
/// the arrays are dropped unseen). Not zeroed first: for a one-sample call, numpy's zeroing
/// allocation was a measurable part of the call.
#[allow(unsafe_code)]
pub(crate) fn fresh_pair<'py>(
    py: Python<'py>,
    len: usize,
    fill: impl FnOnce(&mut [f64], &mut [f64]) -> PyResult<()>,
) -> PyResult<ArrayPair<'py>> {
    // SAFETY: float64 arrays (any bit pattern is a value, nothing to drop), written whole by
    // `fill` before they are returned, and dropped without being read when it fails.
    let pair = unsafe {
        [
            PyArray1::<f64>::new(py, len, false),
            PyArray1::<f64>::new(py, len, false),
        ]
    };
    fill_fresh(&pair, |mut s| {
        let (m2, m1) = (s.pop().unwrap_or_default(), s.pop().unwrap_or_default());
        fill(m1, m2)
    })?;
    let [a1, a2] = pair;
    Ok((a1, a2))
}
