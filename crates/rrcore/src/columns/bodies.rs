//! The columns of the bodies: the arm's bars ([`ArmColumns`]) and the platform
//! ([`PlatformColumns`]), with the design-by-design validation of their values.

use super::broadcast::at;
use crate::checks::{check_len, distinct, indexed};
use crate::error::{Error, Result};
use crate::model::{default_centre, default_inertia, Arm, Platform};

/// The arm's parameters over a batch. `None` for `c` or `J` means a homogeneous bar.
#[derive(Debug, Clone, Copy)]
pub struct ArmColumns<'a> {
    /// Length of OA.
    pub l1: &'a [f64],
    /// Length of AB.
    pub l2: &'a [f64],
    /// Mass of OA.
    pub m1: &'a [f64],
    /// Mass of AB.
    pub m2: &'a [f64],
    /// Centre of OA (default `l1/2`).
    pub c1: Option<&'a [f64]>,
    /// Centre of AB (default `l2/2`).
    pub c2: Option<&'a [f64]>,
    /// Central inertia of OA (default `m1 l1^2/12`).
    pub j1: Option<&'a [f64]>,
    /// Central inertia of AB (default `m2 l2^2/12`).
    pub j2: Option<&'a [f64]>,
    /// Point mass at B (default 0).
    pub payload: Option<&'a [f64]>,
}

impl<'a> ArmColumns<'a> {
    /// Homogeneous bars (centres at mid-length, `J = m l^2 / 12`) and no payload.
    pub fn homogeneous(l1: &'a [f64], l2: &'a [f64], m1: &'a [f64], m2: &'a [f64]) -> Self {
        ArmColumns {
            l1,
            l2,
            m1,
            m2,
            c1: None,
            c2: None,
            j1: None,
            j2: None,
            payload: None,
        }
    }
}

impl ArmColumns<'_> {
    /// The arm of design `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Arm {
        let (l1, l2, m1, m2) = (
            at(self.l1, i),
            at(self.l2, i),
            at(self.m1, i),
            at(self.m2, i),
        );
        Arm {
            l1,
            l2,
            m1,
            m2,
            c1: self.c1.map_or_else(|| default_centre(l1), |c| at(c, i)),
            c2: self.c2.map_or_else(|| default_centre(l2), |c| at(c, i)),
            j1: self
                .j1
                .map_or_else(|| default_inertia(m1, l1), |c| at(c, i)),
            j2: self
                .j2
                .map_or_else(|| default_inertia(m2, l2), |c| at(c, i)),
            payload: self.payload.map_or(0.0, |c| at(c, i)),
        }
    }

    fn columns(&self) -> [(&'static str, Option<&[f64]>); 9] {
        [
            ("l1", Some(self.l1)),
            ("l2", Some(self.l2)),
            ("m1", Some(self.m1)),
            ("m2", Some(self.m2)),
            ("c1", self.c1),
            ("c2", self.c2),
            ("J1", self.j1),
            ("J2", self.j2),
            ("payload", self.payload),
        ]
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        let cols = self.columns();
        for (name, col) in cols {
            if let Some(col) = col {
                check_len(name, col, n)?;
            }
        }
        let m = distinct(&cols.map(|(_, c)| c), n);
        (0..m).try_for_each(|i| self.get(i).validate().map_err(|e| indexed(e, i, n)))
    }
}

/// The platform's parameters over a batch.
#[derive(Debug, Clone, Copy)]
pub struct PlatformColumns<'a> {
    /// Rate at t = 0.
    pub omega: &'a [f64],
    /// Constant angular acceleration.
    pub omega_dot: &'a [f64],
    /// Hinge distance from the axis.
    pub radius: &'a [f64],
    /// Field, platform x.
    pub gx: &'a [f64],
    /// Field, platform y.
    pub gy: &'a [f64],
    /// Spin-up duration (default 0: constant rate).
    pub spin_duration: Option<&'a [f64]>,
    /// Gravitational parameter of a central field's body (default 0: uniform field).
    pub central_mu: Option<&'a [f64]>,
    /// The platform's own moment of inertia about its axis (default 0).
    pub inertia: Option<&'a [f64]>,
}

impl<'a> PlatformColumns<'a> {
    /// A constant rate (no spin-up, no angular acceleration) and a uniform field.
    pub fn uniform(omega: &'a [f64], radius: &'a [f64], gx: &'a [f64], gy: &'a [f64]) -> Self {
        PlatformColumns {
            omega,
            omega_dot: &[0.0],
            radius,
            gx,
            gy,
            spin_duration: None,
            central_mu: None,
            inertia: None,
        }
    }
}

impl PlatformColumns<'_> {
    /// The platform of design `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Platform {
        Platform {
            omega: at(self.omega, i),
            omega_dot: at(self.omega_dot, i),
            radius: at(self.radius, i),
            gx: at(self.gx, i),
            gy: at(self.gy, i),
            spin_duration: self.spin_duration.map_or(0.0, |c| at(c, i)),
            central_mu: self.central_mu.map_or(0.0, |c| at(c, i)),
            inertia: self.inertia.map_or(0.0, |c| at(c, i)),
        }
    }

    /// Whether any design has a gravity gradient.
    pub fn has_central_field(&self) -> bool {
        self.central_mu.is_some_and(|c| c.iter().any(|&v| v != 0.0))
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        let cols = [
            ("omega", self.omega),
            ("omega_dot", self.omega_dot),
            ("radius", self.radius),
            ("gravity_x", self.gx),
            ("gravity_y", self.gy),
        ];
        for (name, col) in cols {
            check_len(name, col, n)?;
        }
        for (name, col) in [
            ("spin_duration", self.spin_duration),
            ("central_mu", self.central_mu),
            ("inertia", self.inertia),
        ] {
            if let Some(col) = col {
                check_len(name, col, n)?;
            }
        }
        let all = [
            Some(self.omega),
            Some(self.omega_dot),
            Some(self.radius),
            Some(self.gx),
            Some(self.gy),
            self.spin_duration,
            self.central_mu,
            self.inertia,
        ];
        let m = distinct(&all, n);
        (0..m).try_for_each(|i| self.get(i).validate().map_err(|e| indexed(e, i, n)))
    }
}

/// With a central field, the arm must not reach the body's centre: `l1 + l2 < radius` for
/// every design. (The field is singular there; the quadrature would return finite but
/// meaningless torques, or none.) Call after both columns are validated.
pub(crate) fn check_reach(arm: &ArmColumns<'_>, p: &PlatformColumns<'_>, n: usize) -> Result<()> {
    if !p.has_central_field() {
        return Ok(());
    }
    let cols = [Some(arm.l1), Some(arm.l2), Some(p.radius), p.central_mu];
    (0..distinct(&cols, n)).try_for_each(|i| {
        let (a, pl) = (arm.get(i), p.get(i));
        if pl.central_mu > 0.0 && a.l1 + a.l2 >= pl.radius {
            Err(indexed(
                Error::parameter(
                    "radius",
                    pl.radius,
                    "must exceed the arm's reach l1 + l2 with a central field \
                     (central_mu > 0): the arm would reach the body's centre",
                ),
                i,
                n,
            ))
        } else {
            Ok(())
        }
    })
}
