//! A column group's fields and its conversions into rrcore's column structs ([`Fields`]),
//! written once for every holder of a group: the arrays of a call (`columns::Held`) and one
//! design's numbers (`small::OneDesign`).

use crate::columns::{Schema, ARM, DRIVES, INITIAL, LAW, PLATFORM, POINT_TO_POINT, SPLINE, STATES};
use crate::errors::{param_err, rr_err, Class};
use pyo3::prelude::*;
use rrcore::batch;

/// Two columns: `(phi1, phi2)` or `(dphi1, dphi2)`.
type Pair<'a> = [&'a [f64]; 2];

/// The fields of a group, and the group's conversions into rrcore's column structs, written
/// once for every holder of a group: the arrays of a call ([`Held`]) and one design's numbers
/// (`small::OneDesign`).
pub trait Fields {
    /// The group's schema.
    fn schema(&self) -> &'static Schema;

    /// The field at position `i` of the schema, if given.
    fn at(&self, i: usize) -> PyResult<Option<&[f64]>>;

    /// The field `name` of the schema, if given.
    fn get(&self, name: &str) -> PyResult<Option<&[f64]>> {
        let schema = self.schema();
        match schema.fields.iter().position(|(f, _)| *f == name) {
            Some(i) => self.at(i),
            None => Err(Python::attach(|py| {
                let msg = format!("internal error: {} has no field {name}", schema.class);
                rr_err(py, Class::Internal, msg)
            })),
        }
    }

    /// A required field.
    fn need(&self, name: &str) -> PyResult<&[f64]> {
        self.get(name)?.ok_or_else(|| missing(self.schema(), name))
    }

    /// Every field of the group in the order of its schema, which must be `schema` (the
    /// conversions below take them by position, without looking names up), each required one
    /// checked present.
    fn fields_of<const N: usize>(&self, schema: &Schema) -> PyResult<[Option<&[f64]>; N]> {
        let own = self.schema();
        if own.class != schema.class || own.fields.len() != N {
            return Err(Python::attach(|py| {
                let msg = format!("internal error: {} read as {}", own.class, schema.class);
                rr_err(py, Class::Internal, msg)
            }));
        }
        let mut out = [None; N];
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = self.at(i)?;
            if slot.is_none() && own.fields[i].1 {
                return Err(missing(own, own.fields[i].0));
            }
        }
        Ok(out)
    }

    fn arm(&self) -> PyResult<batch::ArmColumns<'_>> {
        let [l1, l2, m1, m2, c1, c2, j1, j2, payload] = self.fields_of(&ARM)?;
        Ok(batch::ArmColumns {
            l1: present(l1),
            l2: present(l2),
            m1: present(m1),
            m2: present(m2),
            c1,
            c2,
            j1,
            j2,
            payload,
        })
    }

    /// The drive trains' columns (every field optional).
    fn drives(&self) -> PyResult<batch::DriveColumns<'_>> {
        let all: [Option<&[f64]>; 16] = self.fields_of(&DRIVES)?;
        let mut fields: [[Option<&[f64]>; 8]; 2] = [[None; 8]; 2];
        for (j, joint) in fields.iter_mut().enumerate() {
            joint.copy_from_slice(&all[8 * j..8 * j + 8]);
        }
        Ok(batch::DriveColumns { fields })
    }

    fn platform(&self) -> PyResult<batch::PlatformColumns<'_>> {
        let [omega, omega_dot, radius, gx, gy, spin_duration, central_mu, inertia] =
            self.fields_of(&PLATFORM)?;
        Ok(batch::PlatformColumns {
            omega: present(omega),
            omega_dot: present(omega_dot),
            radius: present(radius),
            gx: present(gx),
            gy: present(gy),
            spin_duration,
            central_mu,
            inertia,
        })
    }

    /// A motion law: cycloidal, point-to-point or spline, by the group's class.
    fn law(&self) -> PyResult<batch::LawColumns<'_>> {
        let class = self.schema().class;
        if class == SPLINE.class {
            let [a1, a2, duration, coef1, coef2, phi10, phi20] = self.fields_of(&SPLINE)?;
            return Ok(batch::LawColumns::Spline(batch::SplineColumns {
                a1: present(a1),
                a2: present(a2),
                duration: present(duration),
                phi10,
                phi20,
                coef1: present(coef1),
                coef2: present(coef2),
            }));
        }
        if class == POINT_TO_POINT.class {
            let [a1, a2, duration, profile, accel_fraction, phi10, phi20] =
                self.fields_of(&POINT_TO_POINT)?;
            return Ok(batch::LawColumns::PointToPoint(
                batch::PointToPointColumns {
                    a1: present(a1),
                    a2: present(a2),
                    duration: present(duration),
                    profile: present(profile),
                    accel_fraction,
                    phi10,
                    phi20,
                },
            ));
        }
        let [a1, a2, omega0, phi10, phi20] = self.fields_of(&LAW)?;
        Ok(batch::LawColumns::Cycloidal(batch::CycloidalColumns {
            a1: present(a1),
            a2: present(a2),
            omega0: present(omega0),
            phi10,
            phi20,
        }))
    }

    fn states(&self) -> PyResult<batch::StateColumns<'_>> {
        let [phi1, phi2, dphi1, dphi2, ddphi1, ddphi2] = self.fields_of(&STATES)?;
        Ok(batch::StateColumns {
            phi1: present(phi1),
            phi2: present(phi2),
            dphi1: present(dphi1),
            dphi2: present(dphi2),
            ddphi1: present(ddphi1),
            ddphi2: present(ddphi2),
        })
    }

    /// A motion: the law's columns if this is a law, else the joint states.
    fn motion(&self) -> PyResult<batch::MotionColumns<'_>> {
        if [LAW.class, POINT_TO_POINT.class, SPLINE.class].contains(&self.schema().class) {
            Ok(match self.law()? {
                batch::LawColumns::Cycloidal(l) => batch::MotionColumns::Cycloidal(l),
                batch::LawColumns::PointToPoint(l) => batch::MotionColumns::PointToPoint(l),
                batch::LawColumns::Spline(l) => batch::MotionColumns::Spline(l),
            })
        } else {
            Ok(batch::MotionColumns::States(self.states()?))
        }
    }

    /// `(phi, dphi)` of the initial state.
    fn initial(&self) -> PyResult<(Pair<'_>, Pair<'_>)> {
        let [phi1, phi2, dphi1, dphi2] = self.fields_of(&INITIAL)?;
        Ok((
            [present(phi1), present(phi2)],
            [present(dphi1), present(dphi2)],
        ))
    }
}

/// A required field, checked present by [`Fields::fields_of`].
fn present(field: Option<&[f64]>) -> &[f64] {
    field.unwrap_or_default()
}

/// The error of a required field not given.
fn missing(schema: &Schema, name: &str) -> PyErr {
    let key = format!("{}.{name}", schema.what);
    Python::attach(|py| param_err(py, &key, None, format!("missing input {key}")))
}
