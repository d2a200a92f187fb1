//! Lanes: the scalar type the algorithms are generic over ([`real`]: `f64` or [`real::Lanes`]
//! of several samples; [`dual`]: forward-mode derivatives), the run-time choice of instruction set ([`simd`]), loading and storing
//! blocks of lanes ([`io`]) and vectorized scans of whole slices ([`scan`]).

pub mod dual;
pub mod io;
pub mod real;
pub(crate) mod scan;
pub mod simd;

/// Lanes per block (time samples of one design): two AVX-512 registers (four AVX2): two independent dependency chains per
/// operation keep the FMA units busy (measured: 16 beats 8 and 32).
pub(crate) const W: usize = 16;
