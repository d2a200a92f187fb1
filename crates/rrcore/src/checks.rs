//! The one set of input validators, so that each check and its message is written once:
//! single values (the model's `validate` methods) and columns of a batch (length 1 or `n`,
//! series of `T` or `n * T` values, output times). A leaf: it depends on the error type and
//! the lane scans only.

use crate::error::{Error, Result};
use crate::lanes::scan::{first_nonfinite, increasing};

// ---- Validators of single values (the model's `validate` methods use them) ----

pub(crate) fn finite(name: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::parameter(name, v, "must be finite"))
    }
}

pub(crate) fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(name, v, "must be positive and finite"))
    }
}

pub(crate) fn non_negative(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(name, v, "must be non-negative and finite"))
    }
}

/// The checks every motion law makes of its shape, in this order (the first bad value is the
/// one reported): the amplitudes `A1 A2` finite, its time scale `scale` (`omega0` or
/// `duration`) positive, the start angles `phi10 phi20` finite. `angles` is
/// `[A1, A2, phi10, phi20]`.
pub(crate) fn law_shape(angles: [f64; 4], scale: (&str, f64)) -> Result<()> {
    finite("A1", angles[0])?;
    finite("A2", angles[1])?;
    positive(scale.0, scale.1)?;
    finite("phi10", angles[2])?;
    finite("phi20", angles[3])
}

pub(crate) fn centre(name: &str, c: f64, l: f64) -> Result<()> {
    if c.is_finite() && c > 0.0 && c <= l {
        Ok(())
    } else {
        Err(Error::parameter(
            name,
            c,
            "must lie in (0, l]: the centre of mass is on the bar, beyond its hinge",
        ))
    }
}

// ---- Validators of columns ----

pub(crate) fn check_len(name: &str, col: &[f64], n: usize) -> Result<()> {
    if col.len() == 1 || col.len() == n {
        Ok(())
    } else {
        Err(Error::Shape {
            name: name.to_string(),
            got: col.len(),
            expected: if n == 1 {
                "1".into()
            } else {
                format!("1 or {n}")
            },
        })
    }
}

/// The designs a validation must visit: `n` when some column has a value per design, else one
/// (a batch of shared values is checked once, however large `n` is).
pub(crate) fn distinct(cols: &[Option<&[f64]>], n: usize) -> usize {
    if cols.iter().flatten().any(|c| c.len() > 1) {
        n
    } else {
        n.min(1)
    }
}

/// The one check of output times for every entry point: at least `min_len` samples, all
/// finite, strictly increasing. The error names the index of the first offender.
pub fn check_times(name: &str, t: &[f64], min_len: usize) -> Result<()> {
    if t.len() < min_len.max(1) {
        return Err(Error::Shape {
            name: name.into(),
            got: t.len(),
            expected: format!("at least {} time samples", min_len.max(1)),
        });
    }
    // Fast path, vectorized (it reads every time of every call).
    if increasing(t) && first_nonfinite(t).is_none() {
        return Ok(());
    }
    if let Some(j) = t.iter().position(|v| !v.is_finite()) {
        return Err(Error::Parameter {
            name: name.into(),
            value: t[j],
            index: Some(j),
            reason: "times must be finite",
        });
    }
    if let Some(j) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::Parameter {
            name: name.into(),
            value: t[j + 1],
            index: Some(j + 1),
            reason: "times must be strictly increasing",
        });
    }
    Ok(())
}

/// Adds the batch index to a parameter error (only for batched columns).
pub(crate) fn indexed(e: Error, i: usize, n: usize) -> Error {
    match e {
        Error::Parameter {
            name,
            value,
            reason,
            ..
        } => Error::Parameter {
            name,
            value,
            index: (n > 1).then_some(i),
            reason,
        },
        other => other,
    }
}

/// A column of length 1 or `n`, every value finite (initial states, gains).
pub(crate) fn finite_column(name: &str, col: &[f64], n: usize) -> Result<()> {
    if col.len() != 1 && col.len() != n {
        return Err(Error::Shape {
            name: name.into(),
            got: col.len(),
            expected: format!("1 or {n}"),
        });
    }
    check_finite(name, col)
}

/// A series of `nt` values shared by every design or `all = n * nt`, every value finite;
/// `expected` describes the two lengths for the error.
pub(crate) fn series_column(
    name: &str,
    col: &[f64],
    nt: usize,
    all: usize,
    expected: impl FnOnce() -> String,
) -> Result<()> {
    if col.len() != nt && col.len() != all {
        return Err(Error::Shape {
            name: name.to_string(),
            got: col.len(),
            expected: expected(),
        });
    }
    check_finite(name, col)
}

/// Every value finite; the error names the index of the first that is not.
fn check_finite(name: &str, col: &[f64]) -> Result<()> {
    match col.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Error::Parameter {
            name: name.to_string(),
            value: col[i],
            index: Some(i),
            reason: "must be finite",
        }),
        None => Ok(()),
    }
}
