//! Small calls: one design's parameters held as plain numbers (`OneDesign`, built once per
//! frozen model object and cached there by the Python layer), and the entry that computes one
//! design's torques at a few times inline, without the thread pool.
//!
//! A call of one design and up to a hundred samples does microseconds of arithmetic; reading
//! nine to twenty column arrays (each a numpy borrow), a hand-off to the pool and numpy's
//! allocator cost ten times that. Here the parameters are read once, at construction, and the
//! call checks only what changes between calls: the times (the core's one rule, same messages)
//! and the output arrays. Anything this path does not handle returns None, and the caller takes
//! the general path: it never answers differently, only faster.

use crate::columns::{Schema, ARM, LAW, PLATFORM, POINT_TO_POINT};
use crate::errors::{param_err, to_py};
use crate::run::{guarded, run_sized, INLINE_WORK};
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rrcore::batch::{self, Batch, Frame, InverseOut, MotionBatch};

/// The fields this path knows, per schema. A group with any other field set (a field added
/// later, say) is not held here, and its calls take the general path.
const KNOWN: [(&str, &[&str]); 4] = [
    (
        "ArmColumns",
        &["l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload"],
    ),
    (
        "PlatformColumns",
        &[
            "omega",
            "omega_dot",
            "radius",
            "gravity_x",
            "gravity_y",
            "spin_duration",
            "gradient_mu",
            "inertia",
        ],
    ),
    ("LawColumns", &["A1", "A2", "omega0", "phi10", "phi20"]),
    (
        "PointToPointColumns",
        &[
            "A1",
            "A2",
            "duration",
            "profile",
            "accel_fraction",
            "phi10",
            "phi20",
        ],
    ),
];

/// One design's group (arm, platform or law): each field's single value, or None when unset.
#[pyclass(frozen, module = "rrplane._core")]
pub struct OneDesign {
    schema: &'static Schema,
    values: Vec<Option<f64>>,
}

impl OneDesign {
    fn get(&self, name: &str) -> Option<&[f64]> {
        let i = self.schema.fields.iter().position(|(f, _)| *f == name)?;
        self.values[i].as_ref().map(std::slice::from_ref)
    }

    /// A required field (present by construction: the group was built by its schema).
    fn need(&self, name: &str) -> &[f64] {
        self.get(name).unwrap_or(&[])
    }

    fn arm(&self) -> batch::ArmColumns<'_> {
        batch::ArmColumns {
            l1: self.need("l1"),
            l2: self.need("l2"),
            m1: self.need("m1"),
            m2: self.need("m2"),
            c1: self.get("c1"),
            c2: self.get("c2"),
            j1: self.get("J1"),
            j2: self.get("J2"),
            payload: self.get("payload"),
        }
    }

    fn platform(&self) -> batch::PlatformColumns<'_> {
        batch::PlatformColumns {
            omega: self.need("omega"),
            omega_dot: self.need("omega_dot"),
            radius: self.need("radius"),
            gx: self.need("gravity_x"),
            gy: self.need("gravity_y"),
            spin_duration: self.get("spin_duration"),
            gradient_mu: self.get("gradient_mu"),
            inertia: self.get("inertia"),
        }
    }

    fn motion(&self) -> batch::MotionColumns<'_> {
        if self.schema.class == POINT_TO_POINT.class {
            return batch::MotionColumns::PointToPoint(batch::PointToPointColumns {
                a1: self.need("A1"),
                a2: self.need("A2"),
                duration: self.need("duration"),
                profile: self.need("profile"),
                accel_fraction: self.get("accel_fraction"),
                phi10: self.get("phi10"),
                phi20: self.get("phi20"),
            });
        }
        batch::MotionColumns::Cycloidal(batch::CycloidalColumns {
            a1: self.need("A1"),
            a2: self.need("A2"),
            omega0: self.need("omega0"),
            phi10: self.get("phi10"),
            phi20: self.get("phi20"),
        })
    }
}

/// Holds a column group of one design (`ArmColumns`, `PlatformColumns`, `LawColumns` or
/// `PointToPointColumns`, every column of length 1) as a `OneDesign`; None for anything else
/// (a batch, explicit joint states, a field this path does not know).
#[pyfunction]
pub fn one_design<'py>(
    py: Python<'py>,
    group: &Bound<'py, PyAny>,
) -> PyResult<Option<Bound<'py, OneDesign>>> {
    guarded(py, || {
        use crate::classes::PointToPointColumns;
        use crate::classes::{group_arg, ArmColumns, LawColumns, PlatformColumns};
        let cols = if group.cast::<ArmColumns>().is_ok() {
            group_arg::<ArmColumns>(py, group)?
        } else if group.cast::<PlatformColumns>().is_ok() {
            group_arg::<PlatformColumns>(py, group)?
        } else if group.cast::<LawColumns>().is_ok() {
            group_arg::<LawColumns>(py, group)?
        } else if group.cast::<PointToPointColumns>().is_ok() {
            group_arg::<PointToPointColumns>(py, group)?
        } else {
            return Ok(None);
        };
        let schema = cols.schema();
        let Some((_, known)) = KNOWN.iter().find(|(c, _)| *c == schema.class) else {
            return Ok(None);
        };
        debug_assert!(
            [ARM.class, PLATFORM.class, LAW.class, POINT_TO_POINT.class].contains(&schema.class)
        );
        let held = cols.read(py)?;
        let mut values = Vec::with_capacity(schema.fields.len());
        for (name, _) in schema.fields {
            match held.get(name)? {
                None => values.push(None),
                Some(_) if !known.contains(name) => return Ok(None),
                Some([v]) => values.push(Some(*v)),
                Some(_) => return Ok(None),
            }
        }
        Ok(Some(Bound::new(py, OneDesign { schema, values })?))
    })
}

/// A shape as Python writes it: `(3,)`, `(2, 3)`.
pub fn py_shape(s: &[usize]) -> String {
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
pub fn out_array<'py>(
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
    if a.shape() != shape {
        return Err(bad(format!(
            "the array to fill has shape {}; expected {}",
            py_shape(a.shape()),
            py_shape(shape)
        )));
    }
    Ok(a.clone())
}

/// Motor torques of one design (`OneDesign`s of an arm, a platform and a law) at the times `t`,
/// inertial frame: `(M1, M2)`, each a new array of `len(t)` values, or the caller's arrays
/// `out` (a pair, each C-contiguous float64 of `len(t)` values) filled and returned. None when
/// `t` is not a non-empty 1-D contiguous float64 array of at most `INLINE_WORK` samples: the
/// caller then takes the general path, which converts or refuses it.
#[pyfunction]
#[pyo3(signature = (arm, platform, motion, t, out=None))]
pub fn inverse_one<'py>(
    py: Python<'py>,
    arm: &Bound<'py, OneDesign>,
    platform: &Bound<'py, OneDesign>,
    motion: &Bound<'py, OneDesign>,
    t: &Bound<'py, PyAny>,
    out: Option<(Bound<'py, PyAny>, Bound<'py, PyAny>)>,
) -> PyResult<Option<Bound<'py, PyTuple>>> {
    guarded(py, || {
        let Ok(t) = t.cast::<PyArray1<f64>>() else {
            return Ok(None);
        };
        let Ok(t) = t.try_readonly() else {
            return Ok(None);
        };
        let Ok(times) = t.as_slice() else {
            return Ok(None);
        };
        let len = times.len();
        if len == 0 || len > INLINE_WORK {
            return Ok(None);
        }
        let (arm, platform, motion) = (arm.get(), platform.get(), motion.get());
        let batch = Batch {
            arm: arm.arm(),
            platform: platform.platform(),
            motion: MotionBatch {
                n: 1,
                motion: motion.motion(),
                t: times,
            },
        };
        batch.validate().map_err(|e| to_py(py, e))?;
        let (a1, a2) = match &out {
            Some((o1, o2)) => (
                out_array(py, "out.M1", o1, &[len])?.into_any(),
                out_array(py, "out.M2", o2, &[len])?.into_any(),
            ),
            None => (
                PyArray1::<f64>::zeros(py, len, false).into_any(),
                PyArray1::<f64>::zeros(py, len, false).into_any(),
            ),
        };
        if a1.is(&a2) {
            return Err(param_err(
                py,
                "out",
                None,
                "out: M1 and M2 are the same array",
            ));
        }
        {
            let (w1, w2) = (
                a1.cast::<numpy::PyArrayDyn<f64>>()?.try_readwrite(),
                a2.cast::<numpy::PyArrayDyn<f64>>()?.try_readwrite(),
            );
            let (Ok(mut w1), Ok(mut w2)) = (w1, w2) else {
                return Err(param_err(
                    py,
                    "out",
                    None,
                    "out: an array to fill is read-only or in use (it overlaps an input?)",
                ));
            };
            let (m1, m2) = (w1.as_slice_mut()?, w2.as_slice_mut()?);
            run_sized(py, len, None, |stop| {
                let out = InverseOut {
                    m1,
                    m2,
                    terms: None,
                };
                batch::inverse_dynamics_with_loads_until(&batch, Frame::Inertial, out, None, stop)
            })?;
        }
        Ok(Some(PyTuple::new(py, [a1, a2])?))
    })
}

/// The caller's `out=(M1, M2)` of a batch entry: two distinct 1-D arrays of `len` values each
/// (checked by [`out_array`]).
pub fn out_pair<'py>(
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
pub fn try_writers<'py>(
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
pub fn out_series<'py>(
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
