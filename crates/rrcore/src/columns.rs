//! Structure-of-arrays columns of a batch, and the one set of input validators.
//!
//! A batch has `n` parameter sets (designs). Each parameter is a contiguous slice of length
//! `n`, or of length 1 for a value shared by the whole batch ([`at`] broadcasts it); joint
//! states and sampled torques are series of `T` values (shared) or `n * T`. Every entry point
//! validates its columns with the functions here, so each check and its message is written once.
//!
//! The column types live beside, one file per group: [`bodies`] (the arm and the platform),
//! [`laws`] (the motion laws), [`series`] (explicit states and the torque sources), `free`
//! (a free platform's drive).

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

/// The value of a column at batch index `i` (a length-1 column is broadcast).
#[inline(always)]
pub(crate) fn at(col: &[f64], i: usize) -> f64 {
    if col.len() == 1 {
        col[0]
    } else {
        col[i]
    }
}

fn check_len(name: &str, col: &[f64], n: usize) -> Result<()> {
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
fn distinct(cols: &[Option<&[f64]>], n: usize) -> usize {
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
fn indexed(e: Error, i: usize, n: usize) -> Error {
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

/// With a central field, the arm must not reach the body's centre: `l1 + l2 < radius` for
/// every design. (The field is singular there; the quadrature would return finite but
/// meaningless torques, or none.) Call after both columns are validated.
pub(crate) fn check_reach(arm: &ArmColumns<'_>, p: &PlatformColumns<'_>, n: usize) -> Result<()> {
    if !p.has_central_field() {
        return Ok(());
    }
    let cols = [Some(arm.l1), Some(arm.l2), Some(p.radius), p.gradient_mu];
    (0..distinct(&cols, n)).try_for_each(|i| {
        let (a, pl) = (arm.get(i), p.get(i));
        if pl.gradient_mu > 0.0 && a.l1 + a.l2 >= pl.radius {
            Err(indexed(
                Error::parameter(
                    "radius",
                    pl.radius,
                    "must exceed the arm's reach l1 + l2 with a central field \
                     (gradient_mu > 0): the arm would reach the body's centre",
                ),
                i,
                n,
            ))
        } else {
            Ok(())
        }
    })
}

// ---- The column types, one file per group ----

mod bodies;
mod drives;
mod free;
mod laws;
mod series;
pub use bodies::{ArmColumns, PlatformColumns};
pub use drives::DriveColumns;
pub use free::{FreeColumns, PlatformTorqueColumns};
pub use laws::{CycloidalColumns, LawColumns, PointToPointColumns, SplineColumns};
pub use series::{MotionColumns, StateColumns, TorqueColumns};
