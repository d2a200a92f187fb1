//! Small calls: one design's parameters held as plain numbers (`OneDesign`, built once per
//! frozen model object and cached there by the Python layer), and the small path, the first
//! step of the `inverse_dynamics` entry given the model objects, which computes one design's
//! torques at a few times inline, without the thread pool.
//!
//! A call of one design and up to a hundred samples does microseconds of arithmetic; reading
//! nine to twenty column arrays (each a numpy borrow), a hand-off to the pool and numpy's
//! allocator cost ten times that. Here the parameters are read once, at construction, and the
//! call checks only what changes between calls: the times (the core's one rule, same messages)
//! and the output arrays. Anything this path does not handle returns None, and the caller takes
//! the general path: it never answers differently, only faster.

use crate::args::is_str;
use crate::columns::{Schema, ARM, LAW, PLATFORM, POINT_TO_POINT};
use crate::errors::to_py;
use crate::fields::Fields;
use crate::out::fresh_pair;
use crate::run::{guarded, INLINE_WORK};
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyDict, PyType};
use rrcore::batch::{self, Batch, MotionBatch};

/// One design's group (arm, platform or law): each field of its schema, in the schema's
/// order, as its single value (None when unset). Every `OneDesign` passed its group's core
/// `validate` at construction ([`one_design`]).
#[pyclass(frozen, module = "rrplane._core")]
pub struct OneDesign {
    schema: &'static Schema,
    values: Vec<Option<f64>>,
}

impl Fields for OneDesign {
    fn schema(&self) -> &'static Schema {
        self.schema
    }

    fn at(&self, i: usize) -> PyResult<Option<&[f64]>> {
        let value = self.values.get(i).and_then(|v| v.as_ref());
        Ok(value.map(std::slice::from_ref))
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
        let held = cols.read(py)?;
        let mut values = Vec::with_capacity(schema.fields.len());
        for i in 0..schema.fields.len() {
            match held.at(i)? {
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
            held.arm().map(|c| c.validate(1))
        } else if schema.class == PLATFORM.class {
            held.platform().map(|c| c.validate(1))
        } else {
            held.motion().map(|c| c.validate(1, 1))
        };
        if !matches!(checked, Ok(Ok(()))) {
            return Ok(None);
        }
        Ok(Some(Bound::new(py, held)?))
    })
}

/// What the small path recognises, registered once by the Python layer at import
/// ([`register_inverse`]): the model classes (exactly these, no subclass), the Python function
/// that makes and caches a model object's `OneDesign` (`rrplane.model._cache.one_design`,
/// called on an object's first small call), and the result class with the instance
/// `__dict__` of a plain inertial result (every field, defaults filled) to copy.
pub(crate) struct Models {
    arm: Py<PyType>,
    platform: Py<PyType>,
    laws: [Py<PyType>; 2],
    one_design: Py<PyAny>,
    result: Py<PyType>,
    template: Py<PyDict>,
}

static MODELS: PyOnceLock<Models> = PyOnceLock::new();

/// Registers the classes of the small path (called once, by `rrplane.dynamics`): `Arm`,
/// `Platform`, the laws `(Cycloidal, PointToPoint)`, the cache's `one_design`, `InverseResult`
/// and the `__dict__` of a plain inertial result (every field, in order, with its default;
/// `t`, `M1`, `M2` replaced).
#[pyfunction]
pub fn register_inverse(
    py: Python<'_>,
    arm: Bound<'_, PyType>,
    platform: Bound<'_, PyType>,
    laws: (Bound<'_, PyType>, Bound<'_, PyType>),
    one_design: Bound<'_, PyAny>,
    result: Bound<'_, PyType>,
    template: Bound<'_, PyDict>,
) -> PyResult<()> {
    let models = Models {
        arm: arm.unbind(),
        platform: platform.unbind(),
        laws: [laws.0.unbind(), laws.1.unbind()],
        one_design: one_design.unbind(),
        result: result.unbind(),
        template: template.unbind(),
    };
    // A second registration (a reload) keeps the first: the classes are the same.
    let _ = MODELS.set(py, models);
    Ok(())
}

/// One design's groups held by the model objects of a small call.
pub(crate) struct Design<'py> {
    pub(crate) arm: Bound<'py, OneDesign>,
    pub(crate) platform: Bound<'py, OneDesign>,
}

impl Models {
    /// The `OneDesign` of a model object of exactly the class `class` whose group has the
    /// schema `schema` (made and cached by the registered `one_design` on the object's first
    /// call), or None (another class, or not one design the small path takes).
    fn held<'py>(
        &self,
        obj: &Bound<'py, PyAny>,
        class: &Py<PyType>,
        schema: &Schema,
    ) -> PyResult<Option<Bound<'py, OneDesign>>> {
        if obj.get_type_ptr() != class.as_ptr().cast::<pyo3::ffi::PyTypeObject>() {
            return Ok(None);
        }
        let py = obj.py();
        let v = match obj.getattr_opt(intern!(py, "_one_design"))? {
            Some(v) => v,
            None => self.one_design.bind(py).call1((obj,))?,
        };
        Ok(v.cast_into::<OneDesign>()
            .ok()
            .filter(|d| d.get().schema.class == schema.class))
    }

    /// The arm's and the platform's `OneDesign`, or None.
    pub(crate) fn design<'py>(
        &self,
        arm: &Bound<'py, PyAny>,
        platform: &Bound<'py, PyAny>,
    ) -> PyResult<Option<Design<'py>>> {
        let Some(arm) = self.held(arm, &self.arm, &ARM)? else {
            return Ok(None);
        };
        let Some(platform) = self.held(platform, &self.platform, &PLATFORM)? else {
            return Ok(None);
        };
        Ok(Some(Design { arm, platform }))
    }

    /// A law's `OneDesign` (a `Cycloidal` or a `PointToPoint`), or None.
    fn law<'py>(&self, motion: &Bound<'py, PyAny>) -> PyResult<Option<Bound<'py, OneDesign>>> {
        match self.held(motion, &self.laws[0], &LAW)? {
            Some(m) => Ok(Some(m)),
            None => self.held(motion, &self.laws[1], &POINT_TO_POINT),
        }
    }
}

/// The registered model classes, or None before `rrplane.dynamics` is imported.
pub(crate) fn models(py: Python<'_>) -> Option<&Models> {
    MODELS.get(py)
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

/// The first step of `inverse_dynamics` when it is given the model objects (`n` None): the
/// plain call `inverse_dynamics(arm, platform, motion, t)` of one design, computed inline and
/// returned as the `InverseResult`, or None when anything differs from it (an option not at
/// its default, a model object not of exactly its class or not one design, times that are
/// not a small 1-D float64 array, ...): the caller then gives the general entry the columns.
/// The answers are the general path's bits (same kernel, same chunk), and the errors it
/// raises (the times, by the core's one rule) the same messages.
#[allow(clippy::too_many_arguments)]
pub(crate) fn inverse<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyAny>,
    platform: &Bound<'py, PyAny>,
    motion: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    frame: Option<&Bound<'py, PyAny>>,
    plain: bool,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    let Some(models) = models(py) else {
        return Ok(None);
    };
    // As the Python layer passes it (None there is the caller's, refused by the general path).
    let inertial = frame.is_some_and(|f| is_str(f, "inertial"));
    if !(plain && inertial) {
        return Ok(None);
    }
    let Some(design) = models.design(arm, platform)? else {
        return Ok(None);
    };
    let Some(m) = models.law(motion)? else {
        return Ok(None);
    };
    let Some(times) = fast_times(t, INLINE_WORK) else {
        return Ok(None);
    };
    let Some(pair) = with_times(&times, |ts| {
        let len = ts.len();
        let (a, p, m) = (design.arm.get(), design.platform.get(), m.get());
        let batch = Batch {
            arm: a.arm()?,
            platform: p.platform()?,
            motion: MotionBatch {
                n: 1,
                motion: m.motion()?,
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
    let d = models.template.bind(py).copy()?;
    d.set_item(intern!(py, "t"), times)?;
    d.set_item(intern!(py, "M1"), a1)?;
    d.set_item(intern!(py, "M2"), a2)?;
    instance(py, models.result.bind(py), &d).map(Some)
}

/// Whether a flag is exactly False (as the Python layer passes its default).
pub(crate) fn is_false(v: Option<&Bound<'_, PyAny>>) -> bool {
    v.is_some_and(|v| v.is(PyBool::new(v.py(), false)))
}

/// Registers the small path's entries and class.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(one_design, m)?)?;
    m.add_function(wrap_pyfunction!(detached_runs, m)?)?;
    m.add_function(wrap_pyfunction!(register_inverse, m)?)?;
    m.add_class::<OneDesign>()?;
    Ok(())
}
