//! The columns that make a batch's platforms free (docs/theory.md §13): the platform's drive
//! and the checks a free platform needs.

use super::bodies::PlatformColumns;
use super::broadcast::at;
use crate::checks::{check_times, distinct, finite_column, indexed, series_column};
use crate::error::{checked_len, Error, Result};

/// A torque about the axis applied to a free platform (its drive), over a batch.
#[derive(Debug, Clone, Copy)]
pub enum PlatformTorqueColumns<'a> {
    /// A constant torque per design (a column of length 1 or n), N m.
    Constant(&'a [f64]),
    /// Torques at times `t` (increasing): `m0` holds `t.len()` values (shared) or
    /// `n * t.len()`; linear or cubic (Catmull-Rom) interpolation, held constant outside.
    Sampled {
        /// Sample times.
        t: &'a [f64],
        /// Platform torque (N m).
        m0: &'a [f64],
        /// Cubic Hermite interpolation instead of linear.
        cubic: bool,
    },
}

impl PlatformTorqueColumns<'_> {
    /// Checks lengths against `n` and that every value is finite.
    pub fn validate(&self, n: usize) -> Result<()> {
        match *self {
            PlatformTorqueColumns::Constant(c) => finite_column("platform_torque", c, n),
            PlatformTorqueColumns::Sampled { t, m0, .. } => {
                check_times("platform_torque.t", t, 1)?;
                let all = checked_len(n, t.len(), "the sampled platform torques")?;
                series_column("platform_torque.M0", m0, t.len(), all, || {
                    format!("{} or {all}", t.len())
                })
            }
        }
    }

    /// Design `b`'s torque at time `tt`.
    #[inline(always)]
    pub fn at(&self, b: usize, tt: f64) -> f64 {
        match *self {
            PlatformTorqueColumns::Constant(c) => at(c, b),
            PlatformTorqueColumns::Sampled { t, m0, cubic } => {
                let row = if m0.len() == t.len() {
                    m0
                } else {
                    &m0[b * t.len()..(b + 1) * t.len()]
                };
                crate::algorithm::torque::interpolate(t, row, tt, cubic)
            }
        }
    }
}

/// What makes a batch's platforms free (docs/theory.md §13): their rate is a state, started at
/// `omega`, driven by the arm's reaction, the field and `torque`.
#[derive(Debug, Clone, Copy, Default)]
pub struct FreeColumns<'a> {
    /// The platform's drive (None: no torque).
    pub torque: Option<PlatformTorqueColumns<'a>>,
    /// A tracking controller's model platform is free too: the controller uses the measured
    /// platform angle and rate and the free platform's inverse dynamics (and knows `torque`).
    pub model_free: bool,
}

impl FreeColumns<'_> {
    /// Design `b`'s platform torque at time `t` (0 without a drive).
    #[inline(always)]
    pub fn torque_at(&self, b: usize, t: f64) -> f64 {
        self.torque.map_or(0.0, |c| c.at(b, t))
    }

    /// Checks the drive and that every design's platform can be free: a positive inertia
    /// (with none the rate is undetermined when the hinge is on the axis) and no rate law
    /// (omega_dot, spin_duration) or central field, which fix or presume the rate.
    pub fn validate(&self, platform: &PlatformColumns<'_>, n: usize) -> Result<()> {
        if let Some(tq) = self.torque {
            tq.validate(n)?;
        }
        let all = [
            Some(platform.omega),
            Some(platform.omega_dot),
            Some(platform.radius),
            Some(platform.gx),
            Some(platform.gy),
            platform.spin_duration,
            platform.central_mu,
            platform.inertia,
        ];
        let m = distinct(&all, n);
        (0..m).try_for_each(|i| {
            let p = platform.get(i);
            let e = if p.inertia.is_nan() || p.inertia <= 0.0 {
                Some(Error::parameter(
                    "inertia",
                    p.inertia,
                    "must be positive on a free platform (with none its rate is undetermined \
                     when the hinge is on the axis)",
                ))
            } else if p.omega_dot != 0.0 {
                Some(Error::parameter(
                    "omega_dot",
                    p.omega_dot,
                    "must be 0 on a free platform: its rate is a state, not a law",
                ))
            } else if p.spin_duration != 0.0 {
                Some(Error::parameter(
                    "spin_duration",
                    p.spin_duration,
                    "must be 0 on a free platform: its rate is a state, not a law",
                ))
            } else if p.central_mu != 0.0 {
                Some(Error::parameter(
                    "central_mu",
                    p.central_mu,
                    "must be 0 on a free platform (a central field presumes the orbital rate)",
                ))
            } else {
                None
            };
            e.map_or(Ok(()), |e| Err(indexed(e, i, n)))
        })
    }
}
