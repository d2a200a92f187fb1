//! Inverse dynamics on a free platform (docs/theory.md §13.4): the motor torques of a
//! prescribed arm motion when the platform turns freely, with the platform's angle and rate.
//!
//! The platform's state is `(theta, L)`, `L` the total angular momentum about the axis; it
//! obeys `theta' = W`, `L' = tau + tau_g`, with the rate `W = (L - b . phi') / J` following
//! from the momentum at every instant. Without field and platform torque `L'` is exactly zero,
//! so the rate is the momentum's, to rounding; otherwise `(theta, L)` is integrated by the
//! Dormand–Prince pair at [`TOLERANCES`]. The arm's motion must be a law (it is evaluated
//! between the output times).

use super::inputs::Batch;
use super::parallel::{design_params, extreme_hint};
use crate::algorithm::free::FreeModel;
use crate::algorithm::integrate::{dopri5, Failure, Ode, Tolerances};
use crate::algorithm::inverse::Trig;
use crate::columns::{FreeColumns, MotionColumns};
use crate::error::{try_vec, Error, Result, Stop, NEVER};
use crate::lanes::scan::first_nonfinite;
use crate::model::Cycloidal;
use rayon::prelude::*;

/// The integrator's settings for the platform's state: far tighter than the torques need, so
/// the rate's error stays at the level of rounding for smooth motions.
pub const TOLERANCES: Tolerances = Tolerances {
    rtol: 1e-13,
    atol: 1e-13,
    max_step: f64::INFINITY,
    min_step: 0.0,
    max_steps: 1_000_000,
};

/// Names of the outputs, in the order of [`FreeInverseOut`]'s fields.
pub const FREE_INVERSE_NAMES: [&str; 4] = ["M1", "M2", "theta", "omega"];

/// Output buffers of [`inverse_free`], each of `n * T` values.
#[derive(Debug)]
pub struct FreeInverseOut<'a> {
    /// Motor torque at O.
    pub m1: &'a mut [f64],
    /// Motor torque at A.
    pub m2: &'a mut [f64],
    /// The platform's angle (0 at `t[0]`).
    pub theta: &'a mut [f64],
    /// The platform's rate.
    pub omega: &'a mut [f64],
}

struct PlatformOde<'a> {
    model: FreeModel,
    law: Cycloidal,
    free: &'a FreeColumns<'a>,
    b: usize,
}

impl Ode<2> for PlatformOde<'_> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 2]) -> [f64; 2] {
        let x = self.law.state(t);
        let tr = Trig::new(x.phi1, x.phi2);
        let w = self.model.rate(&tr, y[1], [x.dphi1, x.dphi2]);
        let g = self.model.field(y[0]);
        let tau = self.free.torque_at(self.b, t);
        [w, tau + self.model.field_torque(&tr, g)]
    }
}

/// Motor torques, platform angle and rate of every design on its free platform; the
/// platform starts at `theta = 0` with the rate `omega` of its columns at `t[0]`.
pub fn inverse_free(
    batch: &Batch<'_>,
    free: &FreeColumns<'_>,
    out: FreeInverseOut<'_>,
) -> Result<()> {
    inverse_free_until(batch, free, out, &NEVER)
}

/// [`inverse_free`], stopping early with [`Error::Cancelled`] once `stop` is raised.
pub fn inverse_free_until(
    batch: &Batch<'_>,
    free: &FreeColumns<'_>,
    out: FreeInverseOut<'_>,
    stop: &Stop,
) -> Result<()> {
    batch.validate()?;
    let (n, nt) = (batch.motion.n, batch.motion.t.len());
    free.validate(&batch.platform, n)?;
    let MotionColumns::Cycloidal(laws) = batch.motion.motion else {
        return Err(Error::parameter(
            "motion",
            f64::NAN,
            "must be a motion law on a free platform (the platform's rate is integrated \
             between the output times)",
        ));
    };
    let len = batch.motion.samples();
    let bufs = [out.m1, out.m2, out.theta, out.omega];
    for (name, buf) in FREE_INVERSE_NAMES.iter().zip(bufs.iter()) {
        super::parallel::check_out(name, buf, len)?;
    }
    let t = batch.motion.t;
    let mut rows: Vec<[&mut [f64]; 4]> = try_vec(n, "the designs' rows")?;
    let mut parts = bufs.map(|s| s.chunks_mut(nt));
    for _ in 0..n {
        rows.push(parts.each_mut().map(|p| p.next().unwrap_or_default()));
    }
    let failure = std::sync::Mutex::new(None::<(usize, Failure)>);
    rows.par_iter_mut().enumerate().for_each(|(b, row)| {
        if stop.raised() {
            return;
        }
        let (arm, p) = (batch.arm.get(b), batch.platform.get(b));
        let ode = PlatformOde {
            model: FreeModel::new(&arm, &p),
            law: laws.get(b),
            free,
            b,
        };
        let x0 = ode.law.state(t[0]);
        let tr0 = Trig::new(x0.phi1, x0.phi2);
        let l0 = ode.model.momentum(&tr0, p.omega, [x0.dphi1, x0.dphi2]);
        let write = |j: usize, y: &[f64; 2]| {
            let x = ode.law.state(t[j]);
            let tr = Trig::new(x.phi1, x.phi2);
            let w = ode.model.rate(&tr, y[1], [x.dphi1, x.dphi2]);
            let tau = free.torque_at(b, t[j]);
            let (_, m) = ode.model.inverse(y[0], w, &x, &tr, tau);
            for (buf, v) in row.iter_mut().zip([m.m1, m.m2, y[0], w]) {
                buf[j] = v;
            }
        };
        if let Err(f) = dopri5(&ode, t, [0.0, l0], &TOLERANCES, stop, write) {
            let mut first = failure.lock().unwrap_or_else(|e| e.into_inner());
            if first.as_ref().is_none_or(|(i, _)| b < *i) {
                *first = Some((b, f));
            }
        }
    });
    stop.check()?;
    if let Some((index, f)) = failure.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(f.into_error(index));
    }
    for (b, row) in rows.iter().enumerate() {
        for (name, buf) in FREE_INVERSE_NAMES.iter().zip(row.iter()) {
            if let Some(j) = first_nonfinite(buf) {
                let (arm, p) = (batch.arm.get(b), batch.platform.get(b));
                return Err(Error::NonFinite {
                    output: name,
                    value: buf[j],
                    design: b,
                    sample: j,
                    t: t[j],
                    hint: extreme_hint(&design_params(&arm, &p), Some(&arm), Some(&p)),
                });
            }
        }
    }
    Ok(())
}
