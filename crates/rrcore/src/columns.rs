//! Structure-of-arrays columns of a batch, and the one set of input validators.
//!
//! A batch has `n` parameter sets (designs). Each parameter is a contiguous slice of length
//! `n`, or of length 1 for a value shared by the whole batch ([`at`] broadcasts it); joint
//! states and sampled torques are series of `T` values (shared) or `n * T`. Every entry point
//! validates its columns with the functions here, so each check and its message is written once.

use crate::error::{checked_len, Error, Result};
use crate::lanes::scan::{first_nonfinite, increasing};
use crate::model::profile::DEFAULT_ACCEL_FRACTION;
use crate::model::{
    default_centre, default_inertia, Arm, Cycloidal, Drive, Drives, Law, Platform, PointToPoint,
    Profile, DRIVE_FIELDS,
};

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
    if !p.has_gradient() {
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

// ---- The column types ----

mod free;
pub use free::{FreeColumns, PlatformTorqueColumns};

/// The two drives' parameters over a batch (docs/theory.md §15): `fields[joint][k]` is the
/// column of [`DRIVE_FIELDS`]`[k]` of drive `joint + 1`, `None` for its default
/// ([`Drive::default`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct DriveColumns<'a> {
    /// The columns, by joint, then in the order of [`DRIVE_FIELDS`].
    pub fields: [[Option<&'a [f64]>; 8]; 2],
}

impl DriveColumns<'_> {
    /// The drives of design `i`.
    #[inline]
    pub fn get(&self, i: usize) -> Drives {
        let one = |j: usize| {
            let d = Drive::default();
            let f = &self.fields[j];
            let v = |k: usize, default: f64| f[k].map_or(default, |c| at(c, i));
            Drive {
                gear: v(0, d.gear),
                rotor_inertia: v(1, d.rotor_inertia),
                viscous: v(2, d.viscous),
                coulomb: v(3, d.coulomb),
                efficiency: v(4, d.efficiency),
                torque_max: v(5, d.torque_max),
                speed_max: v(6, d.speed_max),
                torque_rms_max: v(7, d.torque_rms_max),
            }
        };
        Drives {
            d1: one(0),
            d2: one(1),
        }
    }

    /// Checks lengths against `n` and every design's values (errors name e.g. `gear2`).
    pub fn validate(&self, n: usize) -> Result<()> {
        let mut all = Vec::new();
        for (j, joint) in self.fields.iter().enumerate() {
            for (k, col) in joint.iter().enumerate() {
                if let Some(col) = col {
                    check_len(&format!("{}{}", DRIVE_FIELDS[k], j + 1), col, n)?;
                }
                all.push(*col);
            }
        }
        (0..distinct(&all, n))
            .try_for_each(|i| self.get(i).validate().map_err(|e| indexed(e, i, n)))
    }
}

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
    pub gradient_mu: Option<&'a [f64]>,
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
            gradient_mu: None,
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
            gradient_mu: self.gradient_mu.map_or(0.0, |c| at(c, i)),
            inertia: self.inertia.map_or(0.0, |c| at(c, i)),
        }
    }

    /// Whether any design has a gravity gradient.
    pub fn has_gradient(&self) -> bool {
        self.gradient_mu
            .is_some_and(|c| c.iter().any(|&v| v != 0.0))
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
            ("gradient_mu", self.gradient_mu),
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
            self.gradient_mu,
            self.inertia,
        ];
        let m = distinct(&all, n);
        (0..m).try_for_each(|i| self.get(i).validate().map_err(|e| indexed(e, i, n)))
    }
}

/// The cycloidal law's parameters over a batch.
#[derive(Debug, Clone, Copy)]
pub struct CycloidalColumns<'a> {
    /// Amplitude of OA.
    pub a1: &'a [f64],
    /// Amplitude of AB.
    pub a2: &'a [f64],
    /// Angular frequency.
    pub omega0: &'a [f64],
    /// Start angle of OA (default 0).
    pub phi10: Option<&'a [f64]>,
    /// Start angle of AB (default 0).
    pub phi20: Option<&'a [f64]>,
}

impl<'a> CycloidalColumns<'a> {
    /// The law from rest at `phi = 0` (no start angles).
    pub fn from_zero(a1: &'a [f64], a2: &'a [f64], omega0: &'a [f64]) -> Self {
        CycloidalColumns {
            a1,
            a2,
            omega0,
            phi10: None,
            phi20: None,
        }
    }
}

impl CycloidalColumns<'_> {
    /// The law of design `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Cycloidal {
        Cycloidal {
            a1: at(self.a1, i),
            a2: at(self.a2, i),
            omega0: at(self.omega0, i),
            phi10: self.phi10.map_or(0.0, |c| at(c, i)),
            phi20: self.phi20.map_or(0.0, |c| at(c, i)),
        }
    }

    fn columns(&self) -> [(&'static str, Option<&[f64]>); 5] {
        [
            ("A1", Some(self.a1)),
            ("A2", Some(self.a2)),
            ("omega0", Some(self.omega0)),
            ("phi10", self.phi10),
            ("phi20", self.phi20),
        ]
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        validate_law_columns(&self.columns(), n, |i| self.get(i).validate())
    }

    /// True when the amplitudes and start angles are shared (every design moves alike).
    pub(crate) fn pose_shared(&self) -> bool {
        self.columns()
            .iter()
            .all(|(_, c)| c.is_none_or(|c| c.len() == 1))
    }
}

/// Lengths of a law's columns against `n`, then every distinct design's values.
fn validate_law_columns(
    cols: &[(&'static str, Option<&[f64]>)],
    n: usize,
    check: impl Fn(usize) -> Result<()>,
) -> Result<()> {
    for (name, col) in cols {
        if let Some(col) = col {
            check_len(name, col, n)?;
        }
    }
    let all: Vec<Option<&[f64]>> = cols.iter().map(|(_, c)| *c).collect();
    (0..distinct(&all, n)).try_for_each(|i| check(i).map_err(|e| indexed(e, i, n)))
}

/// The point-to-point law's parameters over a batch. `profile` holds the profiles' codes
/// ([`Profile::code`], a float column like every other).
#[derive(Debug, Clone, Copy)]
pub struct PointToPointColumns<'a> {
    /// Amplitude of OA.
    pub a1: &'a [f64],
    /// Amplitude of AB.
    pub a2: &'a [f64],
    /// Duration of the move.
    pub duration: &'a [f64],
    /// Codes of the profiles.
    pub profile: &'a [f64],
    /// The trapezoid's accelerating fraction (default 1/3).
    pub accel_fraction: Option<&'a [f64]>,
    /// Start angle of OA (default 0).
    pub phi10: Option<&'a [f64]>,
    /// Start angle of AB (default 0).
    pub phi20: Option<&'a [f64]>,
}

impl PointToPointColumns<'_> {
    /// The law of design `i` (an invalid profile code, refused by
    /// [`PointToPointColumns::validate`], reads as the cycloidal profile).
    #[inline(always)]
    pub fn get(&self, i: usize) -> PointToPoint {
        PointToPoint {
            a1: at(self.a1, i),
            a2: at(self.a2, i),
            duration: at(self.duration, i),
            phi10: self.phi10.map_or(0.0, |c| at(c, i)),
            phi20: self.phi20.map_or(0.0, |c| at(c, i)),
            accel_fraction: self
                .accel_fraction
                .map_or(DEFAULT_ACCEL_FRACTION, |c| at(c, i)),
            profile: Profile::from_code(at(self.profile, i)).unwrap_or(Profile::Cycloidal),
        }
    }

    fn columns(&self) -> [(&'static str, Option<&[f64]>); 7] {
        [
            ("A1", Some(self.a1)),
            ("A2", Some(self.a2)),
            ("duration", Some(self.duration)),
            ("profile", Some(self.profile)),
            ("accel_fraction", self.accel_fraction),
            ("phi10", self.phi10),
            ("phi20", self.phi20),
        ]
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        validate_law_columns(&self.columns(), n, |i| {
            Profile::from_code(at(self.profile, i))?;
            self.get(i).validate()
        })
    }

    /// True when duration, profile and accelerating fraction are shared: the profile in time
    /// is then the same for every design.
    pub(crate) fn timing_shared(&self) -> bool {
        let one = |c: Option<&[f64]>| c.is_none_or(|c| c.len() == 1);
        one(Some(self.duration)) && one(Some(self.profile)) && one(self.accel_fraction)
    }

    /// True when every parameter is shared.
    pub(crate) fn all_shared(&self) -> bool {
        self.columns()
            .iter()
            .all(|(_, c)| c.is_none_or(|c| c.len() == 1))
    }
}

/// A motion law over a batch: the cycloidal law or a point-to-point move.
#[derive(Debug, Clone, Copy)]
pub enum LawColumns<'a> {
    /// The paper's law.
    Cycloidal(CycloidalColumns<'a>),
    /// A point-to-point move.
    PointToPoint(PointToPointColumns<'a>),
}

impl<'a> From<CycloidalColumns<'a>> for LawColumns<'a> {
    fn from(l: CycloidalColumns<'a>) -> Self {
        LawColumns::Cycloidal(l)
    }
}

impl<'a> From<PointToPointColumns<'a>> for LawColumns<'a> {
    fn from(l: PointToPointColumns<'a>) -> Self {
        LawColumns::PointToPoint(l)
    }
}

impl LawColumns<'_> {
    /// The law of design `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Law {
        match self {
            LawColumns::Cycloidal(l) => Law::Cycloidal(l.get(i)),
            LawColumns::PointToPoint(l) => Law::PointToPoint(l.get(i)),
        }
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        match self {
            LawColumns::Cycloidal(l) => l.validate(n),
            LawColumns::PointToPoint(l) => l.validate(n),
        }
    }
}

/// Explicit joint states: each slice has `T` values (shared by all designs) or `n * T`.
#[derive(Debug, Clone, Copy)]
pub struct StateColumns<'a> {
    /// Angle of OA.
    pub phi1: &'a [f64],
    /// Angle of AB.
    pub phi2: &'a [f64],
    /// Rate of OA.
    pub dphi1: &'a [f64],
    /// Rate of AB.
    pub dphi2: &'a [f64],
    /// Acceleration of OA.
    pub ddphi1: &'a [f64],
    /// Acceleration of AB.
    pub ddphi2: &'a [f64],
}

impl StateColumns<'_> {
    pub(crate) fn columns(&self) -> [(&'static str, &[f64]); 6] {
        [
            ("phi1", self.phi1),
            ("phi2", self.phi2),
            ("dphi1", self.dphi1),
            ("dphi2", self.dphi2),
            ("ddphi1", self.ddphi1),
            ("ddphi2", self.ddphi2),
        ]
    }

    pub(crate) fn validate(&self, n: usize, nt: usize) -> Result<()> {
        let all = checked_len(n, nt, "the joint states")?;
        for (name, col) in self.columns() {
            series_column(name, col, nt, all, || {
                format!("{nt} (the times) or {all} (designs x times)")
            })?;
        }
        Ok(())
    }
}

/// How the joints move: a law per design, or explicit states.
#[derive(Debug, Clone, Copy)]
pub enum MotionColumns<'a> {
    /// The cycloidal law (1)-(2).
    Cycloidal(CycloidalColumns<'a>),
    /// A point-to-point move (docs/theory.md §14).
    PointToPoint(PointToPointColumns<'a>),
    /// Sampled angles, rates and accelerations.
    States(StateColumns<'a>),
}

/// Where the motor torques come from, over a batch.
#[derive(Debug, Clone, Copy)]
pub enum TorqueColumns<'a> {
    /// No torque: free motion.
    Zero,
    /// The inverse-dynamics torques of a law, planned for the given arm and platform (which may
    /// differ from the simulated ones).
    Feedforward {
        /// The planned motion.
        law: LawColumns<'a>,
        /// The arm the torques were planned for.
        arm: ArmColumns<'a>,
        /// The platform the torques were planned for.
        platform: PlatformColumns<'a>,
    },
    /// Sampled torques at times `t` (increasing): `m1`, `m2` hold `t.len()` values (shared) or
    /// `n * t.len()`; linear or cubic (Catmull-Rom) interpolation, held constant outside.
    Sampled {
        /// Sample times.
        t: &'a [f64],
        /// Motor torque at O.
        m1: &'a [f64],
        /// Motor torque at A.
        m2: &'a [f64],
        /// Cubic Hermite interpolation instead of linear.
        cubic: bool,
    },
    /// Computed-torque control about a reference law, all of it from the controller's model
    /// (`arm`, `platform`) at the actual state `(phi, phi')` and time `t`:
    /// `M = Mhat(phi) a + hhat(phi, phi', t)` with `a = phi_ref'' + kd e' + kp e`,
    /// `e = phi_ref - phi` (absolute angles), i.e. the model's inverse dynamics at
    /// `(phi, phi', a)` (see [`tracking_state`]). `hhat` is everything but the mass-matrix term
    /// (Coriolis-centrifugal, transport, Euler, origin, field, gravity gradient), in motor
    /// torques. With an exact model the error obeys `e'' + kd e' + kp e = 0`. Without
    /// `feedforward` the reference acceleration is dropped from `a` (`a = kd e' + kp e`, the
    /// model's linearization kept): then `e'' + kd e' + kp e = phi_ref''`.
    Tracking {
        /// The reference motion.
        law: LawColumns<'a>,
        /// The controller's model of the arm.
        arm: ArmColumns<'a>,
        /// The controller's model of the platform.
        platform: PlatformColumns<'a>,
        /// Proportional gain (1/s^2).
        kp: &'a [f64],
        /// Derivative gain (1/s).
        kd: &'a [f64],
        /// Include the reference acceleration `phi_ref''` in the commanded acceleration.
        feedforward: bool,
    },
}
