//! Errors returned on bad input; nothing in the crate panics on user data.
//!
//! Also the cancellation flag of long computations ([`Stop`]) and fallible allocation
//! ([`try_vec`]): a size that comes from the caller is never allocated infallibly.

use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};

/// Every way a call into the core can fail.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A parameter has a value outside its physical domain (or is not finite).
    #[error("{name} = {value}{}: {reason}", at(*.index))]
    Parameter {
        /// The parameter's public name (e.g. `m1`, `omega`, `t`).
        name: String,
        /// The offending value.
        value: f64,
        /// Position in the batch (flattened), when the parameter is an array.
        index: Option<usize>,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// An input array has a length that does not fit the others.
    #[error("{name} has length {got}, expected {expected}")]
    Shape {
        /// The input's name.
        name: String,
        /// The length found.
        got: usize,
        /// What was expected, in words (e.g. `1 or 1000`).
        expected: String,
    },
    /// A numerical integration could not proceed.
    #[error("integration failed for batch index {index} at t = {t}: {reason}")]
    Integration {
        /// Flattened batch index of the failing trajectory.
        index: usize,
        /// Time reached when it failed.
        t: f64,
        /// Why it failed.
        reason: String,
    },
    /// A buffer of the size the input asks for cannot be allocated.
    #[error("{}", memory_message(*.bytes, .what))]
    Memory {
        /// The size asked for (`usize::MAX` when the size itself overflows).
        bytes: usize,
        /// What the buffer is for.
        what: String,
    },
    /// A result is not finite although every input is: some input is extreme enough for the
    /// arithmetic to overflow (or to divide by zero).
    #[error(
        "{output} = {value} for design {design} at sample {sample} (t = {t}): the result is \
         not finite; {hint}"
    )]
    NonFinite {
        /// The output (e.g. `M1`, `phi1`, `H`).
        output: &'static str,
        /// The value found.
        value: f64,
        /// Flattened batch index of the design.
        design: usize,
        /// Index of the time sample.
        sample: usize,
        /// The time of that sample.
        t: f64,
        /// Which inputs of the design are extreme (or that none is).
        hint: String,
    },
    /// The caller's [`Stop`] flag was raised; the outputs are incomplete.
    #[error("the computation was interrupted")]
    Cancelled,
}

fn memory_message(bytes: usize, what: &str) -> String {
    if bytes == usize::MAX {
        format!("cannot allocate {what}: the size is more than the address space")
    } else {
        format!("cannot allocate {bytes} bytes for {what}")
    }
}

fn at(index: Option<usize>) -> impl fmt::Display {
    struct At(Option<usize>);
    impl fmt::Display for At {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            match self.0 {
                Some(i) => write!(f, " (at index {i})"),
                None => Ok(()),
            }
        }
    }
    At(index)
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A parameter error for a scalar (non-batched) value.
    pub fn parameter(name: &str, value: f64, reason: &'static str) -> Self {
        Error::Parameter {
            name: name.to_string(),
            value,
            index: None,
            reason,
        }
    }
}

/// A flag that stops a long computation: the core polls it between chunks of work (and every
/// few hundred integration steps) and returns [`Error::Cancelled`] once it is raised. The core
/// never raises it itself; a caller (the Python binding, on Ctrl-C) does, from another thread,
/// or through a poll function ([`Stop::polling`]) that the computation itself calls whenever
/// it reads the flag, for a caller whose computation runs on its own thread.
#[derive(Debug, Default)]
pub struct Stop {
    flag: AtomicBool,
    poll: Option<fn() -> bool>,
}

impl Stop {
    /// A flag that is not raised.
    pub const fn new() -> Self {
        Stop {
            flag: AtomicBool::new(false),
            poll: None,
        }
    }

    /// A flag that is not raised, and that asks `poll` each time it is read while down: once
    /// `poll` returns true the flag is raised. `poll` runs on whichever thread reads the flag
    /// (a pool's worker too), so it must be cheap, thread-safe and decide itself whether it
    /// has anything to do on that thread.
    pub const fn polling(poll: fn() -> bool) -> Self {
        Stop {
            flag: AtomicBool::new(false),
            poll: Some(poll),
        }
    }

    /// Raises the flag: every computation polling it stops soon.
    pub fn raise(&self) {
        self.flag.store(true, Ordering::Relaxed);
    }

    /// Whether the flag was raised (asking the poll function first, if any, while it is down).
    #[inline(always)]
    pub fn raised(&self) -> bool {
        if self.flag.load(Ordering::Relaxed) {
            return true;
        }
        match self.poll {
            None => false,
            Some(poll) => self.ask(poll),
        }
    }

    /// The poll function's answer, raising the flag on true (out of line: the integrators'
    /// step loops read the flag).
    #[inline(never)]
    fn ask(&self, poll: fn() -> bool) -> bool {
        let stop = poll();
        if stop {
            self.raise();
        }
        stop
    }

    /// `Err(Error::Cancelled)` once the flag is raised.
    pub fn check(&self) -> Result<()> {
        if self.raised() {
            Err(Error::Cancelled)
        } else {
            Ok(())
        }
    }
}

/// A flag nobody raises, for callers that do not cancel.
pub static NEVER: Stop = Stop::new();

/// An empty vector with room for `len` values, or [`Error::Memory`] naming `what` and the
/// bytes asked for (an allocation failure must not abort the process).
pub fn try_vec<T>(len: usize, what: &str) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| Error::Memory {
        bytes: len.saturating_mul(std::mem::size_of::<T>()),
        what: what.to_string(),
    })?;
    Ok(v)
}

/// `n * m` values, or [`Error::Memory`] when the count overflows `usize`.
pub fn checked_len(n: usize, m: usize, what: &str) -> Result<usize> {
    n.checked_mul(m).ok_or_else(|| Error::Memory {
        bytes: usize::MAX,
        what: format!("{what} ({n} x {m} values)"),
    })
}

#[cfg(test)]
mod stop_tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

    static ASKED: AtomicUsize = AtomicUsize::new(0);

    /// Says stop from its third call on.
    fn third_time() -> bool {
        ASKED.fetch_add(1, Ordering::Relaxed) >= 2
    }

    #[test]
    fn a_polling_flag_asks_while_down_and_stays_raised() {
        let stop = Stop::polling(third_time);
        assert!(!stop.raised());
        assert!(stop.check().is_ok());
        assert!(stop.raised()); // the third ask raises the flag
        assert!(stop.raised());
        assert!(matches!(stop.check(), Err(Error::Cancelled)));
        assert_eq!(ASKED.load(Ordering::Relaxed), 3); // raised: not asked again
        let plain = Stop::new();
        assert!(!plain.raised());
        plain.raise();
        assert!(plain.raised());
    }
}
