//! The Python classes of the column groups, `rrplane._core.ArmColumns`, `PlatformColumns`,
//! `LawColumns`, `StateColumns`, `InitialColumns` and `TorqueColumns` (frozen; built with
//! keyword arguments checked against the schemas of `columns.rs`), and the conversion of an
//! entry's argument (a class instance or a dict of its fields) into [`Columns`].

use crate::columns::{
    field_of, repr_of, type_name, Columns, Schema, ARM, INITIAL, LAW, PLATFORM, POINT_TO_POINT,
    SPLINE, STATES, TORQUE,
};
use crate::errors::param_err;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::PyClass;

/// A Python class of one column group.
pub trait Group: PyClass<Frozen = pyo3::pyclass::boolean_struct::True> + Sync {
    const SCHEMA: &'static Schema;
    fn columns(&self) -> &Columns;
}

/// A group argument: an instance of `G`'s class or a dict of its fields.
pub fn group_arg<G: Group>(py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<Columns> {
    if let Ok(g) = v.cast::<G>() {
        return Ok(g.get().columns().clone_ref(py));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Columns::from_dict(py, G::SCHEMA, Some(d));
    }
    let what = G::SCHEMA.what;
    Err(param_err(
        py,
        what,
        Some(v),
        format!(
            "{what}: expected rrplane._core.{} (or a dict of its fields), got {}",
            G::SCHEMA.class,
            type_name(v)
        ),
    ))
}

/// A law argument: `LawColumns`, `PointToPointColumns`, `SplineColumns`, or a dict of their
/// fields (a spline when it has `coef1`, else a point-to-point law when it has `duration`).
pub fn law_arg(py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<Columns> {
    if v.cast::<SplineColumns>().is_ok() {
        return group_arg::<SplineColumns>(py, v);
    }
    if let Ok(d) = v.cast::<PyDict>() {
        if d.contains("coef1")? {
            return group_arg::<SplineColumns>(py, v);
        }
    }
    if v.cast::<PointToPointColumns>().is_ok() {
        return group_arg::<PointToPointColumns>(py, v);
    }
    if let Ok(d) = v.cast::<PyDict>() {
        if d.contains("duration")? {
            return group_arg::<PointToPointColumns>(py, v);
        }
    }
    group_arg::<LawColumns>(py, v)
}

/// A motion argument: `LawColumns`, `PointToPointColumns`, `StateColumns`, or a dict of
/// their fields (a law when it has `A1`).
pub fn motion_arg(py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<Columns> {
    if v.cast::<StateColumns>().is_ok() {
        return group_arg::<StateColumns>(py, v);
    }
    if let Ok(d) = v.cast::<PyDict>() {
        if !d.contains("A1")? {
            return group_arg::<StateColumns>(py, v);
        }
    }
    if v.cast::<LawColumns>().is_ok()
        || v.cast::<PointToPointColumns>().is_ok()
        || v.cast::<SplineColumns>().is_ok()
        || v.cast::<PyDict>().is_ok()
    {
        return law_arg(py, v);
    }
    Err(param_err(
        py,
        "motion",
        Some(v),
        format!(
            "motion: expected rrplane._core.LawColumns, PointToPointColumns, SplineColumns or \
             StateColumns \
             (or a dict of their fields), got {}",
            type_name(v)
        ),
    ))
}

macro_rules! group_class {
    ($(#[$doc:meta])* $rust:ident, $schema:ident) => {
        $(#[$doc])*
        #[pyclass(frozen, module = "rrplane._core")]
        pub struct $rust(Columns);

        impl Group for $rust {
            const SCHEMA: &'static Schema = &$schema;
            fn columns(&self) -> &Columns {
                &self.0
            }
        }

        #[pymethods]
        impl $rust {
            #[new]
            #[pyo3(signature = (**fields))]
            fn new(py: Python<'_>, fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
                Columns::from_dict(py, &$schema, fields).map(Self)
            }

            /// The field names, in order.
            #[classattr]
            #[allow(non_snake_case)]
            fn FIELDS() -> Vec<&'static str> {
                $schema.names()
            }

            /// The array of a field (None when an optional field is not given).
            fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Option<Py<PyArray1<f64>>>> {
                field_of(py, &self.0, name)
            }

            fn __repr__(&self, py: Python<'_>) -> String {
                repr_of(py, &self.0)
            }
        }
    };
}

group_class!(
    /// Arm parameters: l1, l2, m1, m2 and the optional c1, c2, J1, J2, payload.
    ArmColumns,
    ARM
);
group_class!(
    /// Platform parameters: omega, omega_dot, radius, gravity_x, gravity_y and the optional
    /// spin_duration, central_mu, inertia.
    PlatformColumns,
    PLATFORM
);
group_class!(
    /// A cycloidal motion law: A1, A2, omega0 and the optional phi10, phi20.
    LawColumns,
    LAW
);
group_class!(
    /// A point-to-point motion law: A1, A2, duration, profile (codes, indices in PROFILES)
    /// and the optional accel_fraction, phi10, phi20.
    PointToPointColumns,
    POINT_TO_POINT
);
group_class!(
    /// A spline move: A1, A2, duration, coef1, coef2 (the joints' B-spline coefficients,
    /// shared by every design) and the optional phi10, phi20.
    SplineColumns,
    SPLINE
);
group_class!(
    /// Explicit joint states (one row of len(t) samples per design).
    StateColumns,
    STATES
);
group_class!(
    /// An initial state: phi1, phi2, dphi1, dphi2.
    InitialColumns,
    INITIAL
);

/// The columns of a torque source: its motion law, planning arm and platform (feedforward and
/// tracking), its samples `t`, `M1`, `M2` (sampled) and gains `kp`, `kd` (tracking). Which
/// fields are needed depends on the kind passed to `simulate`.
#[pyclass(frozen, module = "rrplane._core")]
pub struct TorqueColumns {
    law: Option<Columns>,
    arm: Option<Columns>,
    platform: Option<Columns>,
    arrays: Columns,
}

/// The group fields of a torque source.
const TORQUE_GROUPS: [&str; 3] = ["law", "arm", "platform"];

impl TorqueColumns {
    /// From keyword fields (a group may be its class or a dict of its fields).
    pub fn from_dict(py: Python<'_>, fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let rest = PyDict::new(py);
        let (mut law, mut arm, mut platform) = (None, None, None);
        if let Some(fields) = fields {
            for (k, v) in fields.iter() {
                let key: Option<String> = k.extract().ok();
                match key.as_deref() {
                    _ if v.is_none() => {}
                    Some("law") => law = Some(law_arg(py, &v)?),
                    Some("arm") => arm = Some(group_arg::<ArmColumns>(py, &v)?),
                    Some("platform") => platform = Some(group_arg::<PlatformColumns>(py, &v)?),
                    _ => rest.set_item(k, v)?,
                }
            }
        }
        Ok(TorqueColumns {
            law,
            arm,
            platform,
            arrays: Columns::from_dict(py, &TORQUE, Some(&rest))?,
        })
    }

    /// A required group: law, arm or platform.
    pub fn group(&self, py: Python<'_>, name: &str) -> PyResult<&Columns> {
        let g = match name {
            "law" => &self.law,
            "arm" => &self.arm,
            _ => &self.platform,
        };
        g.as_ref().ok_or_else(|| {
            let key = format!("torque.{name}");
            param_err(py, &key, None, format!("missing input {key}"))
        })
    }

    pub fn arrays(&self) -> &Columns {
        &self.arrays
    }

    /// A torque argument: a `TorqueColumns` or a dict of its fields.
    pub fn arg<'py>(py: Python<'py>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, TorqueColumns>> {
        if let Ok(t) = v.cast::<TorqueColumns>() {
            return Ok(t.clone());
        }
        if let Ok(d) = v.cast::<PyDict>() {
            return Bound::new(py, TorqueColumns::from_dict(py, Some(d))?);
        }
        Err(param_err(
            py,
            "torque",
            Some(v),
            format!(
                "torque: expected rrplane._core.TorqueColumns (or a dict of its fields), got {}",
                type_name(v)
            ),
        ))
    }
}

#[pymethods]
impl TorqueColumns {
    #[new]
    #[pyo3(signature = (**fields))]
    fn new(py: Python<'_>, fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        TorqueColumns::from_dict(py, fields)
    }

    /// The field names, in order: the groups, then the arrays.
    #[classattr]
    #[allow(non_snake_case)]
    fn FIELDS() -> Vec<&'static str> {
        TORQUE_GROUPS
            .iter()
            .copied()
            .chain(TORQUE.names())
            .collect()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let groups: Vec<String> = [
            ("law", &self.law),
            ("arm", &self.arm),
            ("platform", &self.platform),
        ]
        .iter()
        .filter_map(|(n, g)| g.as_ref().map(|g| format!("{n}={}", repr_of(py, g))))
        .collect();
        format!(
            "TorqueColumns({}; {})",
            groups.join(", "),
            repr_of(py, &self.arrays)
        )
    }
}

/// Registers the column classes, the profiles' names and the drive trains' fields.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<ArmColumns>()?;
    m.add_class::<PlatformColumns>()?;
    m.add_class::<LawColumns>()?;
    m.add_class::<PointToPointColumns>()?;
    m.add_class::<SplineColumns>()?;
    m.add_class::<StateColumns>()?;
    m.add_class::<InitialColumns>()?;
    m.add_class::<TorqueColumns>()?;
    // The point-to-point profiles' names, in the order of their codes.
    m.add("PROFILES", rrcore::Profile::names())?;
    m.add("DRIVE_FIELDS", crate::columns::DRIVES.names())?;
    Ok(())
}
