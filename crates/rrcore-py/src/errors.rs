//! The exceptions the binding raises: the classes of `rrplane.errors` (defined there, once),
//! built from the core's error variants with their fields as attributes.
//!
//! Every variant of `rrcore::Error` is listed in [`to_py`] (no message matching): the
//! exception's attributes (`name`, `value`, `index`, `t`, ...) come from the variant's fields,
//! its message from the variant's `Display`.

use pyo3::exceptions::{PyKeyboardInterrupt, PyMemoryError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrcore::Error;

/// The exception classes of `rrplane.errors` the binding raises.
#[derive(Debug, Clone, Copy)]
pub enum Class {
    Parameter,
    Shape,
    Integration,
    NonFinite,
    Internal,
}

impl Class {
    fn name(self) -> &'static str {
        match self {
            Class::Parameter => "ParameterError",
            Class::Shape => "ShapeError",
            Class::Integration => "IntegrationError",
            Class::NonFinite => "NonFiniteError",
            Class::Internal => "InternalError",
        }
    }
}

/// An exception of `rrplane.errors` with message `msg` and keyword attributes `fields`.
fn raise_with<'py>(
    py: Python<'py>,
    class: Class,
    msg: String,
    fields: impl FnOnce(&Bound<'py, PyDict>) -> PyResult<()>,
) -> PyErr {
    let made = (|| {
        let kwargs = PyDict::new(py);
        fields(&kwargs)?;
        py.import("rrplane.errors")?
            .getattr(class.name())?
            .call((msg,), Some(&kwargs))
    })();
    match made {
        Ok(exc) => PyErr::from_value(exc),
        // Only when rrplane.errors itself cannot be imported: say so.
        Err(e) => e,
    }
}

/// An exception of `rrplane.errors` with message `msg` and no attributes set.
pub fn rr_err(py: Python<'_>, class: Class, msg: impl Into<String>) -> PyErr {
    raise_with(py, class, msg.into(), |_| Ok(()))
}

/// A ParameterError of the binding's own argument checks: `name` is the argument, `value` the
/// object given (None when there is none to show).
pub fn param_err(
    py: Python<'_>,
    name: &str,
    value: Option<&Bound<'_, PyAny>>,
    msg: impl Into<String>,
) -> PyErr {
    raise_with(py, Class::Parameter, msg.into(), |kw| {
        kw.set_item("name", name)?;
        kw.set_item("value", value)
    })
}

/// Maps a core error to its exception: every variant is listed (no message matching).
pub fn to_py(py: Python<'_>, e: Error) -> PyErr {
    let msg = e.to_string();
    match e {
        Error::Parameter {
            name,
            value,
            index,
            reason,
        } => raise_with(py, Class::Parameter, msg, |kw| {
            kw.set_item("name", name)?;
            kw.set_item("value", value)?;
            kw.set_item("index", index)?;
            kw.set_item("reason", reason)
        }),
        Error::Shape {
            name,
            got,
            expected,
        } => raise_with(py, Class::Shape, msg, |kw| {
            kw.set_item("name", name)?;
            kw.set_item("got", got)?;
            kw.set_item("expected", expected)
        }),
        Error::Integration { index, t, reason } => raise_with(py, Class::Integration, msg, |kw| {
            kw.set_item("index", index)?;
            kw.set_item("t", t)?;
            kw.set_item("reason", reason)
        }),
        Error::NonFinite {
            output,
            value,
            design,
            sample,
            t,
            hint,
        } => raise_with(py, Class::NonFinite, msg, |kw| {
            kw.set_item("name", output)?;
            kw.set_item("value", value)?;
            kw.set_item("index", design)?;
            kw.set_item("sample", sample)?;
            kw.set_item("t", t)?;
            kw.set_item("hint", hint)
        }),
        Error::Memory { .. } => PyMemoryError::new_err(msg),
        Error::Cancelled => PyKeyboardInterrupt::new_err(msg),
    }
}
