//! `rrplane._core`: the pyo3 binding of rrcore.
//!
//! This crate only moves data: it reads numpy arrays (1-D, contiguous, float64; the Python
//! layer guarantees that), runs the core with the GIL released, and turns `rrcore::Error` into
//! the exceptions of `rrplane.errors`. No dynamics is computed here.
//!
//! No entry can crash the interpreter: every argument is converted by hand (a wrong type is a
//! ParameterError), every input is validated before an output is allocated, outputs come from
//! `numpy.zeros` (a failure is a MemoryError with the bytes asked for), a running computation
//! answers Ctrl-C within ~50 ms (KeyboardInterrupt), and a panic, should one remain, becomes
//! `rrplane.errors.InternalError`.
//!
//! This file is the registry only: one entry per operation, each in the file of its concern:
//! - `inverse.rs`: inverse dynamics (its first step the small path of one design, `small.rs`)
//!   and the sweep's reductions of a batch; `states.rs`: joint states, validation, times;
//! - `simulate.rs`: forward dynamics (its first step the small path too), `solver.rs` its
//!   solver's options; `free.rs`: the free platform's drive and inverse dynamics;
//! - `accessors.rs`: kinematics, mass matrix, bias forces, energies; `derivatives.rs`: the
//!   derivatives by dual numbers; `regressor.rs`: the regressor; `sizing.rs`: the shortest move
//!   the drives allow; `reductions.rs`: reductions of given series and of the drives;
//!   `reduce_grad.rs`: the gradients of the sweep's reductions; `spline.rs`: spline bases;
//! - `columns.rs`: the column groups' schemas and read views, `fields.rs` their conversions
//!   into rrcore's column structs; `classes.rs`: their Python classes
//!   (`ArmColumns`, ...); `errors.rs`: rrcore's errors as the exceptions of `rrplane.errors`;
//!   `args.rs`: scalar arguments; `out.rs`: `out=` arrays; `run.rs`: pools, the GIL released
//!   with Ctrl-C polled, and output allocation.

mod accessors;
mod args;
mod classes;
mod columns;
mod derivatives;
mod errors;
mod fields;
mod free;
mod inverse;
mod out;
mod reduce_grad;
mod reductions;
mod regressor;
mod run;
mod simulate;
mod sizing;
mod small;
mod solver;
mod spline;
mod states;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    inverse::register(m)?;
    states::register(m)?;
    simulate::register(m)?;
    free::register(m)?;
    small::register(m)?;
    accessors::register(m)?;
    derivatives::register(m)?;
    regressor::register(m)?;
    reduce_grad::register(m)?;
    sizing::register(m)?;
    reductions::register(m)?;
    spline::register(m)?;
    classes::register(m)?;
    args::register(m)?;
    Ok(())
}
