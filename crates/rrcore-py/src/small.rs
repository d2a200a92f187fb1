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

use crate::args::is_str;
use crate::columns::{Schema, ARM, LAW, PLATFORM, POINT_TO_POINT};
use crate::errors::{param_err, to_py};
use crate::out::{fresh_pair, out_array};
use crate::run::{guarded, run_sized, INLINE_WORK};
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyDict, PyTuple, PyType};
use rrcore::batch::{self, Batch, Frame, InverseOut, MotionBatch};

/// The fields this path knows, per schema, in the order [`OneDesign`] holds them (its `arm`,
/// `platform` and `motion` read them by position). A group with any other field set (a field
/// added later, say) is not held here, and its calls take the general path.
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
            "central_mu",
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

/// One design's group (arm, platform or law): each known field's single value (None when
/// unset), in the order of its [`KNOWN`] list, so that a call reads them by position. Every
/// `OneDesign` passed its group's core `validate` at construction ([`one_design`]).
#[pyclass(frozen, module = "rrplane._core")]
pub struct OneDesign {
    schema: &'static Schema,
    values: Vec<Option<f64>>,
}

impl OneDesign {
    /// The field at position `i` of the group's [`KNOWN`] list, as a column of one value.
    fn get(&self, i: usize) -> Option<&[f64]> {
        self.values.get(i)?.as_ref().map(std::slice::from_ref)
    }

    /// A required field (present by construction: the group was built by its schema).
    fn need(&self, i: usize) -> &[f64] {
        self.get(i).unwrap_or(&[])
    }

    pub(crate) fn arm(&self) -> batch::ArmColumns<'_> {
        batch::ArmColumns {
            l1: self.need(0),
            l2: self.need(1),
            m1: self.need(2),
            m2: self.need(3),
            c1: self.get(4),
            c2: self.get(5),
            j1: self.get(6),
            j2: self.get(7),
            payload: self.get(8),
        }
    }

    pub(crate) fn platform(&self) -> batch::PlatformColumns<'_> {
        batch::PlatformColumns {
            omega: self.need(0),
            omega_dot: self.need(1),
            radius: self.need(2),
            gx: self.need(3),
            gy: self.need(4),
            spin_duration: self.get(5),
            central_mu: self.get(6),
            inertia: self.get(7),
        }
    }

    fn motion(&self) -> batch::MotionColumns<'_> {
        if self.schema.class == POINT_TO_POINT.class {
            return batch::MotionColumns::PointToPoint(batch::PointToPointColumns {
                a1: self.need(0),
                a2: self.need(1),
                duration: self.need(2),
                profile: self.need(3),
                accel_fraction: self.get(4),
                phi10: self.get(5),
                phi20: self.get(6),
            });
        }
        batch::MotionColumns::Cycloidal(batch::CycloidalColumns {
            a1: self.need(0),
            a2: self.need(1),
            omega0: self.need(2),
            phi10: self.get(3),
            phi20: self.get(4),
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
        for (name, _) in schema.fields {
            if !known.contains(name) && held.get(name)?.is_some() {
                return Ok(None);
            }
        }
        let mut values = Vec::with_capacity(known.len());
        for name in known.iter() {
            match held.get(name)? {
                None => values.push(None),
                Some([v]) => values.push(Some(*v)),
                Some(_) => return Ok(None),
            }
        }
        let held = OneDesign { schema, values };
        // The core's own rule for the group, once: a call then checks only what joins the
        // groups and the times (`batch::inverse_one_checked`). A group it refuses is not held,
        // and its calls take the general path, which says why.
        let checked = if schema.class == ARM.class {
            held.arm().validate(1)
        } else if schema.class == PLATFORM.class {
            held.platform().validate(1)
        } else {
            held.motion().validate(1, 1)
        };
        if checked.is_err() {
            return Ok(None);
        }
        Ok(Some(Bound::new(py, held)?))
    })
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
        // Each group in its own slot (a OneDesign is read by position: a law's in the arm's
        // slot would be computed as an arm). Anything else takes the general path.
        let law = [LAW.class, POINT_TO_POINT.class].contains(&motion.schema.class);
        if arm.schema.class != ARM.class || platform.schema.class != PLATFORM.class || !law {
            return Ok(None);
        }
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

/// What the fast entries recognise, registered once by the Python layer at import
/// ([`register_inverse`]): the model classes (exactly these, no subclass: their caches are
/// filled by `rrplane._small.one_design` only) and the result class with the instance
/// `__dict__` of a plain inertial result (every field, defaults filled) to copy.
pub(crate) struct InverseFast {
    pub(crate) arm: Py<PyType>,
    pub(crate) platform: Py<PyType>,
    laws: [Py<PyType>; 2],
    result: Py<PyType>,
    template: Py<PyDict>,
}

pub(crate) static INVERSE_FAST: PyOnceLock<InverseFast> = PyOnceLock::new();

/// Registers the classes of [`inverse_fast`] (called once, by `rrplane.dynamics`): `Arm`,
/// `Platform`, the laws `(Cycloidal, PointToPoint)`, `InverseResult` and the `__dict__` of a
/// plain inertial result (every field, in order, with its default; `t`, `M1`, `M2` replaced).
#[pyfunction]
pub fn register_inverse(
    py: Python<'_>,
    arm: Bound<'_, PyType>,
    platform: Bound<'_, PyType>,
    laws: (Bound<'_, PyType>, Bound<'_, PyType>),
    result: Bound<'_, PyType>,
    template: Bound<'_, PyDict>,
) -> PyResult<()> {
    let fast = InverseFast {
        arm: arm.unbind(),
        platform: platform.unbind(),
        laws: [laws.0.unbind(), laws.1.unbind()],
        result: result.unbind(),
        template: template.unbind(),
    };
    // A second registration (a reload) keeps the first: the classes are the same.
    let _ = INVERSE_FAST.set(py, fast);
    Ok(())
}

/// The `OneDesign` cached on a model object of exactly the class `class` whose group has the
/// schema `schema`, or None (another class, no cache yet, or not one design).
pub(crate) fn held<'py>(
    obj: &Bound<'py, PyAny>,
    class: &Py<PyType>,
    schema: &Schema,
) -> PyResult<Option<Bound<'py, OneDesign>>> {
    if obj.get_type_ptr() != class.as_ptr().cast::<pyo3::ffi::PyTypeObject>() {
        return Ok(None);
    }
    let Some(v) = obj.getattr_opt(intern!(obj.py(), "_one_design"))? else {
        return Ok(None);
    };
    Ok(v.cast_into::<OneDesign>()
        .ok()
        .filter(|d| d.get().schema.class == schema.class))
}

/// The times of a fast call: an exact `numpy.ndarray`, 1-D, of native float64, C-contiguous
/// and aligned, of 1 ..= `most` samples; None otherwise (the general path converts or refuses
/// it with its message).
pub(crate) fn fast_times<'py>(
    t: &Bound<'py, PyAny>,
    most: usize,
) -> Option<Bound<'py, PyArray1<f64>>> {
    if !t.is_exact_instance_of::<numpy::PyUntypedArray>() {
        return None;
    }
    let t = t.cast::<PyArray1<f64>>().ok()?;
    let aligned = (t.data() as usize).is_multiple_of(std::mem::align_of::<f64>());
    let len = t.len();
    (aligned && t.is_c_contiguous() && len > 0 && len <= most).then(|| t.clone())
}

/// A new instance of the dataclass `class` whose `__dict__` is `dict`: what
/// `object.__new__(class)` and `object.__setattr__(r, "__dict__", dict)` do, by the C API's
/// `PyType_GenericNew` and `PyObject_GenericSetAttr` (the frozen dataclass's `__init__` costs
/// thirteen `object.__setattr__` calls, and two calls through Python a tenth of a small call).
#[allow(unsafe_code)]
pub fn instance<'py>(
    py: Python<'py>,
    class: &Bound<'py, PyType>,
    dict: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::ffi;
    // SAFETY: `class` is a type object (held by the caller, so alive); `PyType_GenericNew`
    // is `object.__new__` without its argument check (it takes none here) and ignores its
    // argument pointers; it returns a new reference or NULL with an exception set.
    let obj = unsafe {
        let new = ffi::PyType_GenericNew(
            class.as_ptr().cast(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
        );
        Bound::from_owned_ptr_or_err(py, new)?
    };
    // SAFETY: three live objects; the generic setattr finds the class's `__dict__` descriptor
    // (a dataclass without slots has one), as `object.__setattr__` does, and returns -1 with
    // an exception set on failure.
    let r = unsafe {
        ffi::PyObject_GenericSetAttr(
            obj.as_ptr(),
            intern!(py, "__dict__").as_ptr(),
            dict.as_ptr(),
        )
    };
    if r < 0 {
        return Err(PyErr::fetch(py));
    }
    Ok(obj)
}

/// How many runs of this module are in progress with the GIL released, in any thread
/// (diagnostics: while none is, a small call reads its times without rust-numpy's borrow
/// tracking).
#[pyfunction]
pub fn detached_runs() -> usize {
    crate::run::detached_runs()
}

/// `f` of the values of `times` (a [`fast_times`] array), or None when they cannot be read
/// now (the caller then takes the general path, which says why).
///
/// An array another call of this module is writing right now (an `out=` of a run with the
/// GIL released) must be refused as by the general path: while such a run exists, the times
/// are borrowed through rust-numpy's tracking, which sees it. While none does (the usual
/// case), nothing of ours can be writing them, and none can start while this thread holds the
/// GIL: they are read directly, without the tracking's registration (a tenth of a small call).
#[allow(unsafe_code)]
fn with_times<R>(times: &Bound<'_, PyArray1<f64>>, f: impl FnOnce(&[f64]) -> R) -> Option<R> {
    if crate::run::detached_runs() == 0 {
        // SAFETY: no run of this module is in progress with the GIL released (the only code of
        // ours that writes arrays without the GIL), and this thread holds the GIL while `f`
        // runs (`f` does not release it): no writer of ours exists while the slice lives.
        let ts = unsafe { times.as_slice() }.ok()?;
        Some(f(ts))
    } else {
        let ro = times.try_readonly().ok()?;
        Some(f(ro.as_slice().ok()?))
    }
}

/// The plain call `inverse_dynamics(arm, platform, motion, t)` of one design as one entry: the
/// `InverseResult`, or None when anything differs from it (an option not at its default, a
/// model object not of exactly its class or without its `OneDesign` yet, a batch, times that
/// are not a small 1-D float64 array, ...): the caller then takes the slower paths, whose
/// answers are the same bits (same kernel, same chunk) and whose errors this entry never
/// pre-empts; the errors it raises (the times, by the core's one rule) are the same too.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn inverse_fast<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    motion: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
    threads: &Bound<'py, PyAny>,
    loads: &Bound<'py, PyAny>,
    platform_torque: &Bound<'py, PyAny>,
    wrt: &Bound<'py, PyAny>,
    out: &Bound<'py, PyAny>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    guarded(py, || {
        let Some(fast) = INVERSE_FAST.get(py) else {
            return Ok(None);
        };
        let defaults = loads.is(PyBool::new(py, false))
            && threads.is_none()
            && platform_torque.is_none()
            && wrt.is_none()
            && out.is_none()
            && is_str(frame, "inertial");
        if !defaults {
            return Ok(None);
        }
        let Some(a) = held(arm, &fast.arm, &ARM)? else {
            return Ok(None);
        };
        let Some(p) = held(platform, &fast.platform, &PLATFORM)? else {
            return Ok(None);
        };
        let m = match held(motion, &fast.laws[0], &LAW)? {
            Some(m) => m,
            None => match held(motion, &fast.laws[1], &POINT_TO_POINT)? {
                Some(m) => m,
                None => return Ok(None),
            },
        };
        let Some(times) = fast_times(t, INLINE_WORK) else {
            return Ok(None);
        };
        let Some(pair) = with_times(&times, |ts| {
            let len = ts.len();
            let (a, p, m) = (a.get(), p.get(), m.get());
            let batch = Batch {
                arm: a.arm(),
                platform: p.platform(),
                motion: MotionBatch {
                    n: 1,
                    motion: m.motion(),
                    t: ts,
                },
            };
            fresh_pair(py, len, |m1, m2| {
                // Inline with the GIL held: at most INLINE_WORK samples, a few tens of us at
                // most (no Ctrl-C poll needed), and the same chunk as on any number of threads;
                // the groups were checked when their OneDesign was made.
                batch::inverse_one_checked(&batch, m1, m2).map_err(|e| to_py(py, e))
            })
        }) else {
            return Ok(None);
        };
        let (a1, a2) = pair?;
        let d = fast.template.bind(py).copy()?;
        d.set_item(intern!(py, "t"), times)?;
        d.set_item(intern!(py, "M1"), a1)?;
        d.set_item(intern!(py, "M2"), a2)?;
        instance(py, fast.result.bind(py), &d).map(Some)
    })
}
