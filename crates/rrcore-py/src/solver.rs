//! The solver's options of `simulate`, read once for both of its paths ([`Solver::read`]), and
//! the choice of where an integration runs ([`integrate`]).

use crate::args::{count_arg, float_arg, plain_count, plain_positive, str_arg};
use crate::errors::param_err;
use crate::run::{run_here, run_sized, INLINE_WORK};
use pyo3::prelude::*;
use rrcore::algorithm::integrate::{Tolerances, MAX_STEPS};
use rrcore::batch::simulate::{Method, TorqueColumns as TorqueSource};
use rrcore::error::Stop;

/// The methods by name, as `simulate(method=...)` takes them.
/// (exported as `rrplane._core.METHODS`: the Python layer's list of them, in its order)
pub(crate) const METHODS: [&str; 3] = ["dopri5", "dop853", "rk4"];

/// The solver's options of a call, read once by [`Solver::read`] for both paths.
pub(crate) struct Solver {
    /// The method named, or None (the core's adaptive choice for the torque source).
    method: Option<&'static str>,
    tol: Tolerances,
    /// RK4's largest step.
    step: Option<f64>,
    /// Write every `every`-th output time.
    pub(crate) every: usize,
}

/// The solver's options of a `simulate` call as given (None: not passed).
#[derive(Clone, Copy)]
pub(crate) struct SolverArgs<'a, 'py> {
    pub(crate) method: Option<&'a Bound<'py, PyAny>>,
    pub(crate) rtol: Option<&'a Bound<'py, PyAny>>,
    pub(crate) atol: Option<&'a Bound<'py, PyAny>>,
    pub(crate) step: Option<&'a Bound<'py, PyAny>>,
    pub(crate) max_step: Option<&'a Bound<'py, PyAny>>,
    pub(crate) min_step: Option<&'a Bound<'py, PyAny>>,
    pub(crate) max_steps: Option<&'a Bound<'py, PyAny>>,
    pub(crate) output_every: Option<&'a Bound<'py, PyAny>>,
}

/// One option's reading: `Ok(Some(v))`; `Ok(None)`, the small path declines the value (the
/// general path then converts or refuses it, with its message); `Err`, the general path's
/// refusal.
type Read<T> = PyResult<Option<T>>;

impl Solver {
    /// Reads `method rtol atol step max_step min_step max_steps output_every` (unset: the
    /// core's defaults). `plain`: the small path's reading, which takes only the plain values
    /// the Python layer would pass on unchanged (an exact str, float or int in its domain) and
    /// declines anything else with `Ok(None)`.
    pub(crate) fn read<'py>(
        py: Python<'py>,
        plain: bool,
        args: &SolverArgs<'_, 'py>,
    ) -> Read<Solver> {
        let given = |v: Option<&Bound<'py, PyAny>>| v.filter(|v| !v.is_none()).cloned();
        // A real option: None (unset), or its value.
        let real = |name: &str, v: Option<&Bound<'py, PyAny>>| -> Read<Option<f64>> {
            match given(v) {
                None => Ok(Some(None)),
                Some(v) if plain => Ok(plain_positive(&v).ok()),
                Some(v) => float_arg(py, name, &v).map(|x| Some(Some(x))),
            }
        };
        // A count option in `1 ..= most`: None (unset), or its value.
        let count = |name: &str, v: Option<&Bound<'py, PyAny>>, most: u64| -> Read<Option<u64>> {
            match given(v) {
                None => Ok(Some(None)),
                Some(v) if plain => Ok(plain_count(&v, 1, most).ok()),
                Some(v) => {
                    let k = count_arg(py, name, &v)? as u64;
                    if k == 0 || k > most {
                        let range = if most == u64::MAX {
                            "a positive integer".to_string()
                        } else {
                            format!("an integer from 1 to {most}")
                        };
                        return Err(param_err(
                            py,
                            name,
                            Some(&v),
                            format!("{name} = {k}: expected {range}"),
                        ));
                    }
                    Ok(Some(Some(k)))
                }
            }
        };
        let method = match given(args.method) {
            None => None,
            Some(m) if plain => match METHODS.into_iter().find(|n| crate::args::is_str(&m, n)) {
                Some(n) => Some(n),
                None => return Ok(None),
            },
            Some(m) => {
                let name = str_arg(py, "method", &m)?;
                let Some(n) = METHODS.into_iter().find(|n| *n == name) else {
                    return Err(param_err(
                        py,
                        "method",
                        None,
                        format!("method = {name:?}: expected 'rk4', 'dopri5' or 'dop853'"),
                    ));
                };
                Some(n)
            }
        };
        // The Python layer always passes these three as numbers (their defaults are numbers):
        // None there is the caller's, which the general path refuses by name.
        if plain
            && [args.rtol, args.atol, args.max_steps]
                .iter()
                .any(|v| given(*v).is_none())
        {
            return Ok(None);
        }
        let defaults = Tolerances::default();
        let (Some(rtol), Some(atol), Some(step), Some(max_step), Some(min_step)) = (
            real("rtol", args.rtol)?,
            real("atol", args.atol)?,
            real("step", args.step)?,
            real("max_step", args.max_step)?,
            // The small path is never given a least step (the Python layer's default).
            if plain && given(args.min_step).is_some() {
                None
            } else {
                real("min_step", args.min_step)?
            },
        ) else {
            return Ok(None);
        };
        let (Some(max_steps), Some(every)) = (
            count("max_steps", args.max_steps, MAX_STEPS)?,
            count("output_every", args.output_every, u64::MAX)?,
        ) else {
            return Ok(None);
        };
        let Ok(every) = usize::try_from(every.unwrap_or(1)) else {
            return Ok(None);
        };
        let tol = Tolerances {
            rtol: rtol.unwrap_or(defaults.rtol),
            atol: atol.unwrap_or(defaults.atol),
            max_step: max_step.unwrap_or(defaults.max_step),
            min_step: min_step.unwrap_or(defaults.min_step),
            max_steps: max_steps.unwrap_or(defaults.max_steps),
        };
        Ok(Some(Solver {
            method,
            tol,
            step,
            every,
        }))
    }

    /// The method for a torque source.
    pub(crate) fn method(&self, torque: &TorqueSource<'_>) -> Method {
        let (tol, max_steps) = (self.tol, self.tol.max_steps);
        match self.method {
            None => Method::adaptive(tol, torque),
            Some("rk4") => Method::Rk4 {
                step: self.step,
                max_steps,
            },
            Some("dopri5") => Method::Dopri5(tol),
            Some(_) => Method::Dop853(tol),
        }
    }
}

/// Runs the integration `job` of `n` trajectories: inline with the GIL held only when the
/// steps are bounded small up front (RK4 on the output times, or a small max_steps); else one
/// trajectory runs on this thread with the GIL released, polling Ctrl-C itself (an adaptive
/// run may take many more steps than outputs, and must stay interruptible); a batch runs on
/// the pool.
pub(crate) fn integrate<T: Send>(
    py: Python<'_>,
    n: usize,
    method: &Method,
    outputs: usize,
    threads: Option<usize>,
    job: impl FnOnce(&Stop) -> rrcore::Result<T> + Send,
) -> PyResult<T> {
    let max_steps = match method {
        Method::Rk4 { max_steps, .. } => *max_steps,
        Method::Dopri5(tol) | Method::Dop853(tol) => tol.max_steps,
    };
    let steps = match method {
        Method::Rk4 { step: None, .. } => outputs as u64,
        _ => max_steps,
    };
    let work = (n as u64).saturating_mul(steps.min(max_steps));
    let work = usize::try_from(work).unwrap_or(usize::MAX);
    if work > INLINE_WORK && n == 1 {
        run_here(py, job)
    } else {
        run_sized(py, work, threads, job)
    }
}
