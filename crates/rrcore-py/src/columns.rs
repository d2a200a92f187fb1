//! The column groups that cross from Python into the core: their schemas (field names,
//! written once), the checked arrays of a group ([`Columns`]) and their read views ([`Held`])
//! that become rrcore's column structs. The Python classes are in `classes.rs`.
//!
//! Each group's field names are written once, in its [`Schema`] here; Python builds a group
//! with keyword arguments (`_core.ArmColumns(l1=..., l2=..., ...)`, each a 1-D contiguous
//! float64 array of length 1 or n) and reads the names back from the class's `FIELDS`. An
//! unknown or missing field is a ParameterError at construction, so a key cannot be spelled
//! differently on the two sides. The binding's entries also accept a plain dict of the same
//! fields, checked by the same code.

use crate::errors::{param_err, rr_err, Class};
use crate::fields::Fields;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The fields of a column group: its name in messages, its class and `(field, required)`.
pub struct Schema {
    /// The group's name in messages (`arm.l1`).
    pub what: &'static str,
    /// The Python class.
    pub class: &'static str,
    /// The fields and whether each is required.
    pub fields: &'static [(&'static str, bool)],
}

impl Schema {
    pub fn names(&self) -> Vec<&'static str> {
        self.fields.iter().map(|(f, _)| *f).collect()
    }
}

pub const ARM: Schema = Schema {
    what: "arm",
    class: "ArmColumns",
    fields: &[
        ("l1", true),
        ("l2", true),
        ("m1", true),
        ("m2", true),
        ("c1", false),
        ("c2", false),
        ("J1", false),
        ("J2", false),
        ("payload", false),
    ],
};

pub const PLATFORM: Schema = Schema {
    what: "platform",
    class: "PlatformColumns",
    fields: &[
        ("omega", true),
        ("omega_dot", true),
        ("radius", true),
        ("gravity_x", true),
        ("gravity_y", true),
        ("spin_duration", false),
        ("central_mu", false),
        ("inertia", false),
    ],
};

pub const LAW: Schema = Schema {
    what: "motion",
    class: "LawColumns",
    fields: &[
        ("A1", true),
        ("A2", true),
        ("omega0", true),
        ("phi10", false),
        ("phi20", false),
    ],
};

/// A point-to-point law; `profile` holds the profiles' codes (their index in
/// `_core.PROFILES`, as float64 like every other column).
pub const POINT_TO_POINT: Schema = Schema {
    what: "motion",
    class: "PointToPointColumns",
    fields: &[
        ("A1", true),
        ("A2", true),
        ("duration", true),
        ("profile", true),
        ("accel_fraction", false),
        ("phi10", false),
        ("phi20", false),
    ],
};

/// A spline move (docs/theory.md §20): `coef1`, `coef2` are the joints' B-spline coefficients
/// (`K + 3` each, shared by every design; the core checks their counts and end conditions).
pub const SPLINE: Schema = Schema {
    what: "motion",
    class: "SplineColumns",
    fields: &[
        ("A1", true),
        ("A2", true),
        ("duration", true),
        ("coef1", true),
        ("coef2", true),
        ("phi10", false),
        ("phi20", false),
    ],
};

pub const STATES: Schema = Schema {
    what: "motion",
    class: "StateColumns",
    fields: &[
        ("phi1", true),
        ("phi2", true),
        ("dphi1", true),
        ("dphi2", true),
        ("ddphi1", true),
        ("ddphi2", true),
    ],
};

pub const INITIAL: Schema = Schema {
    what: "initial",
    class: "InitialColumns",
    fields: &[
        ("phi1", true),
        ("phi2", true),
        ("dphi1", true),
        ("dphi2", true),
    ],
};

/// The drive trains: every field optional (default: an ideal direct drive), named by the
/// parameter and the joint (`gear1`, ..., `torque_rms_max2`).
pub const DRIVES: Schema = Schema {
    what: "drives",
    class: "DriveColumns",
    fields: &[
        ("gear1", false),
        ("rotor_inertia1", false),
        ("viscous1", false),
        ("coulomb1", false),
        ("efficiency1", false),
        ("torque_max1", false),
        ("speed_max1", false),
        ("torque_rms_max1", false),
        ("gear2", false),
        ("rotor_inertia2", false),
        ("viscous2", false),
        ("coulomb2", false),
        ("efficiency2", false),
        ("torque_max2", false),
        ("speed_max2", false),
        ("torque_rms_max2", false),
    ],
};

/// The array fields of a torque source (its law, arm and platform are groups of their own).
pub const TORQUE: Schema = Schema {
    what: "torque",
    class: "TorqueColumns",
    fields: &[
        ("t", false),
        ("M1", false),
        ("M2", false),
        ("kp", false),
        ("kd", false),
    ],
};

/// The checked arrays of one group, in the order of its schema's fields.
pub struct Columns {
    schema: &'static Schema,
    arrays: Vec<Option<Py<PyArray1<f64>>>>,
}

pub fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

impl Columns {
    /// Reads the fields of `schema` from `fields` (name -> 1-D contiguous float64 array; None
    /// for an optional field means: not given). Unknown and missing fields are refused.
    pub fn from_dict(
        py: Python<'_>,
        schema: &'static Schema,
        fields: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let what = schema.what;
        let mut arrays: Vec<Option<Py<PyArray1<f64>>>> =
            schema.fields.iter().map(|_| None).collect();
        if let Some(fields) = fields {
            for (k, v) in fields.iter() {
                let name: String = k.extract().map_err(|_| {
                    param_err(
                        py,
                        what,
                        Some(&k),
                        format!("{what}: key {k} is not a string"),
                    )
                })?;
                let Some(i) = schema.fields.iter().position(|(f, _)| *f == name) else {
                    return Err(param_err(
                        py,
                        &format!("{what}.{name}"),
                        None,
                        format!(
                            "{what}.{name}: {} has no field {name:?} (its fields: {})",
                            schema.class,
                            schema.names().join(", ")
                        ),
                    ));
                };
                if v.is_none() && !schema.fields[i].1 {
                    continue;
                }
                let key = format!("{what}.{name}");
                let arr = v.cast::<PyArray1<f64>>().map_err(|_| {
                    param_err(
                        py,
                        &key,
                        Some(&v),
                        format!(
                            "{key}: expected a 1-D float64 numpy array, got {}",
                            type_name(&v)
                        ),
                    )
                })?;
                if !arr.is_contiguous() {
                    return Err(param_err(
                        py,
                        &key,
                        None,
                        format!("{key}: array is not contiguous"),
                    ));
                }
                arrays[i] = Some(arr.clone().unbind());
            }
        }
        for ((name, required), a) in schema.fields.iter().zip(&arrays) {
            if *required && a.is_none() {
                let key = format!("{what}.{name}");
                return Err(param_err(py, &key, None, format!("missing input {key}")));
            }
        }
        Ok(Columns { schema, arrays })
    }

    /// The group's schema.
    pub fn schema(&self) -> &'static Schema {
        self.schema
    }

    pub fn clone_ref(&self, py: Python<'_>) -> Self {
        Columns {
            schema: self.schema,
            arrays: self
                .arrays
                .iter()
                .map(|a| a.as_ref().map(|a| a.clone_ref(py)))
                .collect(),
        }
    }

    /// Read access to the arrays for the duration of a call.
    pub fn read<'py>(&self, py: Python<'py>) -> PyResult<Held<'py>> {
        let arrays = self
            .arrays
            .iter()
            .zip(self.schema.fields)
            .map(|(a, (name, _))| {
                a.as_ref()
                    .map(|a| {
                        a.bind(py).try_readonly().map_err(|_| {
                            let key = format!("{}.{name}", self.schema.what);
                            param_err(py, &key, None, format!("{key}: array is being written"))
                        })
                    })
                    .transpose()
            })
            .collect::<PyResult<_>>()?;
        Ok(Held {
            py,
            schema: self.schema,
            arrays,
        })
    }
}

/// The arrays of one group, borrowed for reading while a call runs.
pub struct Held<'py> {
    py: Python<'py>,
    schema: &'static Schema,
    arrays: Vec<Option<PyReadonlyArray1<'py, f64>>>,
}

impl Fields for Held<'_> {
    fn schema(&self) -> &'static Schema {
        self.schema
    }

    fn at(&self, i: usize) -> PyResult<Option<&[f64]>> {
        match self.arrays.get(i) {
            Some(None) => Ok(None),
            Some(Some(a)) => a.as_slice().map(Some).map_err(|_| {
                let key = format!("{}.{}", self.schema.what, self.schema.fields[i].0);
                param_err(
                    self.py,
                    &key,
                    None,
                    format!("{key}: array is not contiguous"),
                )
            }),
            None => Err(rr_err(
                self.py,
                Class::Internal,
                format!("internal error: {} has no field {i}", self.schema.class),
            )),
        }
    }
}

pub fn field_of(py: Python<'_>, c: &Columns, name: &str) -> PyResult<Option<Py<PyArray1<f64>>>> {
    match c.schema.fields.iter().position(|(f, _)| *f == name) {
        Some(i) => Ok(c.arrays[i].as_ref().map(|a| a.clone_ref(py))),
        None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
            "{} has no field {name:?}",
            c.schema.class
        ))),
    }
}

pub fn repr_of(py: Python<'_>, c: &Columns) -> String {
    let parts: Vec<String> = c
        .schema
        .fields
        .iter()
        .zip(&c.arrays)
        .filter_map(|((name, _), a)| {
            a.as_ref()
                .map(|a| format!("{name}=<{} values>", a.bind(py).len()))
        })
        .collect();
    format!("{}({})", c.schema.class, parts.join(", "))
}
