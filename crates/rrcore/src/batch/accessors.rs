//! The accessors of rigid-body libraries for a batch (docs/theory.md §16.4): the mass matrix,
//! the bias forces (everything but the mass-matrix term, `M(phi) phi'' + h = Q`) and the
//! energies (kinetic, potential, Jacobi integral) at every design and time.

use super::inputs::Batch;
use super::per_sample::for_each_sample;
use crate::algorithm::central_field::central_field;
use crate::algorithm::energy::jacobi;
use crate::algorithm::inverse::{inertial_with_central_field, Trig};
use crate::error::{Result, Stop, NEVER};
use crate::model::State;
use crate::model::{Coeffs, PlatformState};

/// Number of outputs of [`accessors_until`].
pub const OUTPUTS: usize = 8;

/// The outputs' names, in order: the mass matrix's entries `M11 M12 M22` (kg m^2), the bias
/// forces `h1 h2` (N m, generalized forces of the absolute angles), the kinetic energy `T`,
/// the potential `V` and the Jacobi integral `H` (J).
pub const ACCESSOR_NAMES: [&str; OUTPUTS] = ["M11", "M12", "M22", "h1", "h2", "T", "V", "H"];

/// The mass matrix of the absolute angles, `[[A11, A12 c], [A12 c, A22]]` with
/// `c = cos(phi2 - phi1)`, as `[M11, M12, M22]`.
#[inline(always)]
pub fn mass_matrix_entries(k: &Coeffs<f64>, tr: &Trig<f64>) -> [f64; 3] {
    let a12c = k.a12 * tr.c;
    [k.a11, a12c, k.a22]
}

/// The arm's kinetic energy in the inertial frame (J): with `W` the platform's rate, `R` the
/// hinge's distance from the axis and `J_O = A11 + A22 + 2 A12 c`,
///
/// ```text
/// T = T_rel + W [(A11 + A12 c) phi1' + (A12 c + A22) phi2' + R (K1 c1 phi1' + K2 c2 phi2')]
///       + W^2/2 [J_O + 2 R (K1 c1 + K2 c2) + m R^2]
/// ```
///
/// (`m` the arm's whole mass): the relative, mixed and transport parts of §16.4.
#[inline(always)]
pub fn kinetic(
    k: &Coeffs<f64>,
    mass: f64,
    p: &PlatformState<f64>,
    x: &State<f64>,
    tr: &Trig<f64>,
) -> f64 {
    let a12c = k.a12 * tr.c;
    let (d1, d2) = (x.dphi1, x.dphi2);
    let t_rel = 0.5 * (k.a11 * d1 * d1 + 2.0 * a12c * d1 * d2 + k.a22 * d2 * d2);
    let first = k.k1 * tr.c1 + k.k2 * tr.c2; // x moment of the arm about O, over the masses
    let mixed =
        (k.a11 + a12c) * d1 + (a12c + k.a22) * d2 + p.r * (k.k1 * tr.c1 * d1 + k.k2 * tr.c2 * d2);
    let j_o = k.a11 + k.a22 + 2.0 * a12c;
    t_rel + p.w * mixed + 0.5 * p.w * p.w * (j_o + 2.0 * p.r * first + mass * p.r * p.r)
}

/// [`accessors_until`] that is never cancelled.
pub fn accessors(batch: &Batch<'_>, out: Vec<&mut [f64]>) -> Result<()> {
    accessors_until(batch, out, &NEVER)
}

/// Writes the [`OUTPUTS`] buffers of `n * T` values (design-major, [`ACCESSOR_NAMES`]) along
/// the batch's motion: the mass matrix at its angles, the bias forces at its angles and
/// rates (its accelerations ignored, the platform's rate and acceleration those at each time),
/// and the energies. `V` is the field's potential in the platform frame, zero at O
/// (`-K1 g.e1 - K2 g.e2` plus the gravity gradient's); `H` the Jacobi integral of §9.3 with
/// the gradient's potential. Stops with [`Error::Cancelled`] once `stop` is raised; a
/// non-finite output is an [`Error::NonFinite`].
pub fn accessors_until(batch: &Batch<'_>, out: Vec<&mut [f64]>, stop: &Stop) -> Result<()> {
    let design = |b: usize| {
        let arm = batch.arm.get(b);
        (arm, batch.platform.get(b), arm.coeffs())
    };
    for_each_sample(
        batch,
        "accessors",
        &ACCESSOR_NAMES,
        out,
        stop,
        design,
        |d, t, x| {
            let (arm, platform, k) = d;
            // The bias forces ignore the joint accelerations.
            let x = State {
                ddphi1: 0.0,
                ddphi2: 0.0,
                ..*x
            };
            let tr = Trig::new(x.phi1, x.phi2);
            let p = platform.state_at(t);
            let (central, dv) = if platform.central_mu > 0.0 {
                central_field(arm, platform.radius, platform.central_mu, x.phi1, x.phi2)
            } else {
                ([0.0; 2], 0.0)
            };
            // h: the generalized forces Q1 = M1 - M2, Q2 = M2 at zero joint acceleration.
            let h = inertial_with_central_field(k, &p, &x, &tr, central);
            let v =
                -k.k1 * (p.gx * tr.c1 + p.gy * tr.s1) - k.k2 * (p.gx * tr.c2 + p.gy * tr.s2) + dv;
            let m = mass_matrix_entries(k, &tr);
            [
                m[0],
                m[1],
                m[2],
                h.m1 - h.m2,
                h.m2,
                kinetic(k, arm.params().mass(), &p, &x, &tr),
                v,
                jacobi(k, &p, [x.phi1, x.phi2], [x.dphi1, x.dphi2]) + dv,
            ]
        },
    )
}
