//! A simulation's inputs: the batch (designs, initial states, torque source, times, drives or
//! a free platform), the integrator with its settings, the output buffers and the names of the
//! series, and the one validation of them all.

use crate::algorithm::integrate::Tolerances;
use crate::checks::{check_times, finite_column, series_column};
use crate::columns::{
    check_reach, ArmColumns, DriveColumns, FreeColumns, PlatformColumns, TorqueColumns,
};
use crate::error::{checked_len, Error, Result};

/// One design's six output series (phi1, phi2, phi1', phi2', H, work), `T` values each.
pub(super) type Row<'c> = [&'c mut [f64]; 6];

/// The times of a simulation, as its kernels read them.
#[derive(Clone, Copy)]
pub(super) struct Times<'a> {
    /// RK4's steps: the times of `batch.t` up to the last output time.
    pub(super) grid: &'a [f64],
    /// The output times (every `every`-th time of the grid).
    pub(super) t_out: &'a [f64],
    pub(super) every: usize,
}

/// Names of the output series, in the order of [`SimOut::series`].
pub const SERIES_NAMES: [&str; 6] = ["phi1", "phi2", "dphi1", "dphi2", "H", "work"];

/// Names of a free platform's two extra series, in the order of [`SimOut::platform`].
pub const PLATFORM_SERIES_NAMES: [&str; 2] = ["theta", "omega"];

/// Which integrator, with its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Classic RK4; `step` refines the spacing of the output times.
    Rk4 {
        /// Largest step (default: the output spacing).
        step: Option<f64>,
        /// Most steps allowed (over all the output intervals); more needed is an error before
        /// any step is taken.
        max_steps: u64,
    },
    /// Adaptive Dormand–Prince 5(4) with dense output.
    Dopri5(Tolerances),
    /// Adaptive DOP853 (Hairer's eighth-order pair) with its seventh-order dense output.
    Dop853(Tolerances),
}

impl Method {
    /// The adaptive method used when none is named for `torque`: DOP853 below
    /// [`crate::algorithm::integrate::DOP853_BELOW_RTOL`] unless the torques are sampled, dopri5
    /// otherwise (see [`crate::algorithm::integrate::default_is_dop853`]).
    pub fn adaptive(tol: Tolerances, torque: &TorqueColumns<'_>) -> Method {
        let smooth = !matches!(torque, TorqueColumns::Sampled { .. });
        if crate::algorithm::integrate::default_is_dop853(tol.rtol, smooth) {
            Method::Dop853(tol)
        } else {
            Method::Dopri5(tol)
        }
    }

    /// The method's name, as `simulate(method=...)` takes it.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Rk4 { .. } => "rk4",
            Method::Dopri5(_) => "dopri5",
            Method::Dop853(_) => "dop853",
        }
    }
}

/// A batch of `n` designs to simulate over the output times `t`.
#[derive(Debug, Clone, Copy)]
pub struct SimBatch<'a> {
    /// Number of designs.
    pub n: usize,
    /// The simulated arms.
    pub arm: ArmColumns<'a>,
    /// The simulated platforms.
    pub platform: PlatformColumns<'a>,
    /// The motor torques.
    pub torque: TorqueColumns<'a>,
    /// Initial angles `[phi1, phi2]` (columns of length 1 or n).
    pub q0: [&'a [f64]; 2],
    /// Initial rates `[phi1', phi2']` (columns of length 1 or n).
    pub dq0: [&'a [f64]; 2],
    /// Output times, strictly increasing.
    pub t: &'a [f64],
    /// Some: the platforms are free (docs/theory.md §13), their rate a state started at
    /// `platform.omega`; None: the platforms' rate follows their law.
    pub free: Option<FreeColumns<'a>>,
    /// Some: drive trains (docs/theory.md §15), their rotors' inertia integrated with the arm
    /// (one design at a time); `H` then includes the rotors' share (§15.5).
    pub drives: Option<DriveColumns<'a>>,
}

/// Output buffers of [`simulate`], each `n * T` values (design-major).
#[derive(Debug)]
pub struct SimOut<'a> {
    /// phi1, phi2, phi1', phi2', the Jacobi integral H and the cumulative motor work (on a
    /// free platform: the total energy and the work of the motors and the platform's drive).
    pub series: [&'a mut [f64]; 6],
    /// A free platform's angle (0 at `t[0]`) and rate; required when the batch is free.
    pub platform: Option<[&'a mut [f64]; 2]>,
}

impl SimBatch<'_> {
    /// Checks every input; after this only the integration itself can fail.
    pub fn validate(&self, method: &Method) -> Result<()> {
        let n = self.n;
        if n == 0 {
            return Err(Error::Shape {
                name: "batch".into(),
                got: 0,
                expected: "at least one design".into(),
            });
        }
        check_times("t", self.t, 1)?;
        checked_len(n, self.t.len(), "the designs' time series")?;
        self.arm.validate(n)?;
        self.platform.validate(n)?;
        check_reach(&self.arm, &self.platform, n)?;
        if let Some(d) = &self.drives {
            d.validate(n)?;
            if self.free.is_some() {
                return Err(Error::parameter(
                    "drives",
                    f64::NAN,
                    "drive trains are not modelled on a free platform",
                ));
            }
        }
        if let Some(free) = &self.free {
            free.validate(&self.platform, n)?;
            if free.model_free {
                match self.torque {
                    TorqueColumns::Tracking { platform, .. } => {
                        free.validate(&platform, n)?;
                    }
                    _ => {
                        return Err(Error::parameter(
                            "torque",
                            f64::NAN,
                            "only a tracking controller can model a free platform \
                             (feedforward needs the rate it was planned for)",
                        ));
                    }
                }
            }
        }
        for (name, col) in [("q0[0]", self.q0[0]), ("q0[1]", self.q0[1])] {
            finite_column(name, col, n)?;
        }
        for (name, col) in [("dq0[0]", self.dq0[0]), ("dq0[1]", self.dq0[1])] {
            finite_column(name, col, n)?;
        }
        if let Some(lt) = self.torque.law_based() {
            lt.law.validate(n)?;
            lt.arm.validate(n)?;
            lt.platform.validate(n)?;
            match lt.gains {
                None => check_reach(&lt.arm, &lt.platform, n)?,
                Some(g) => {
                    finite_column("kp", g.kp, n)?;
                    finite_column("kd", g.kd, n)?;
                }
            }
        }
        if let TorqueColumns::Sampled { t, m1, m2, .. } = self.torque {
            check_times("torque.t", t, 1)?;
            let all = checked_len(n, t.len(), "the sampled torques")?;
            for (name, col) in [("torque.M1", m1), ("torque.M2", m2)] {
                series_column(name, col, t.len(), all, || format!("{} or {all}", t.len()))?;
            }
        }
        match method {
            Method::Rk4 { step: Some(h), .. } if !(h.is_finite() && *h > 0.0) => {
                Err(Error::parameter("step", *h, "must be positive and finite"))
            }
            Method::Rk4 { max_steps: 0, .. } => {
                Err(Error::parameter("max_steps", 0.0, "must be at least 1"))
            }
            Method::Dopri5(tol) | Method::Dop853(tol) => {
                let positive = |name: &str, v: f64| {
                    if v.is_finite() && v > 0.0 {
                        Ok(())
                    } else {
                        Err(Error::parameter(name, v, "must be positive and finite"))
                    }
                };
                positive("rtol", tol.rtol)?;
                positive("atol", tol.atol)?;
                if tol.max_step.is_nan() || tol.max_step <= 0.0 {
                    return Err(Error::parameter(
                        "max_step",
                        tol.max_step,
                        "must be positive",
                    ));
                }
                if !(tol.min_step >= 0.0 && tol.min_step.is_finite()) {
                    return Err(Error::parameter(
                        "min_step",
                        tol.min_step,
                        "must be non-negative",
                    ));
                }
                if tol.max_steps == 0 {
                    return Err(Error::parameter("max_steps", 0.0, "must be at least 1"));
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}
