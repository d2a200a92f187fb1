//! Dormand–Prince 5(4) stepped in vector lanes ([`super::integrate_lanes`]): each lane takes
//! the scalar [`super::integrate::dopri5`]'s steps, operation for operation.

use super::integrate;
use super::integrate::Tolerances;
use super::integrate_lanes::{error_scale, finite_lanes, LaneMethod, LaneOde};
use crate::lanes::real::{Lanes, Real};

/// Dormand–Prince 5(4) in lanes: [`super::integrate::dopri5`]'s arithmetic per lane.
pub(crate) struct Dopri5Lanes<const N: usize, const W: usize> {
    /// Stages `k1 .. k7` of the last trial step.
    k: [[Lanes<W>; N]; 7],
}

impl<const N: usize, const W: usize> Dopri5Lanes<N, W> {
    /// A stepper with every stage zero.
    pub(crate) fn new() -> Self {
        Dopri5Lanes {
            k: [[Lanes::splat(0.0); N]; 7],
        }
    }
}

/// The scalar `axpy(y, h, terms)`: `y + (h c) k` term by term.
#[inline(always)]
fn axpy_lanes<const N: usize, const W: usize>(
    y: &[Lanes<W>; N],
    h: Lanes<W>,
    terms: &[(f64, &[Lanes<W>; N])],
) -> [Lanes<W>; N] {
    let mut out = *y;
    for (c, k) in terms {
        let hc = h * Lanes::splat(*c);
        for (o, ki) in out.iter_mut().zip(k.iter()) {
            *o = *o + hc * *ki;
        }
    }
    out
}

impl<const N: usize, const W: usize> LaneMethod<N, W> for Dopri5Lanes<N, W> {
    const NAME: &'static str = "dopri5";
    const EXPONENT: f64 = 1.0 / 5.0;
    const STAGES: u64 = 6;
    const DENSE_STAGES: u64 = 0;
    const LAST: usize = 6;

    #[inline(always)]
    fn stages(&mut self) -> &mut [[Lanes<W>; N]] {
        &mut self.k
    }

    #[inline(always)]
    fn trial<F: LaneOde<N, W>>(
        &mut self,
        f: &F,
        tc: Lanes<W>,
        y: &[Lanes<W>; N],
        h: Lanes<W>,
        t1: Lanes<W>,
        tol: &Tolerances,
    ) -> ([Lanes<W>; N], [f64; W], [bool; W]) {
        use super::integrate::{
            A21, A31, A32, A41, A42, A43, A51, A52, A53, A54, A61, A62, A63, A64, A65, A71, A73,
            A74, A75, A76, C2, C3, C4, C5, E1, E3, E4, E5 as EE5, E6, E7,
        };
        let c = |x: f64| tc + Lanes::splat(x) * h;
        let k1 = self.k[0];
        let k2 = f.rhs(c(C2), &axpy_lanes(y, h, &[(A21, &k1)]));
        let k3 = f.rhs(c(C3), &axpy_lanes(y, h, &[(A31, &k1), (A32, &k2)]));
        let k4 = f.rhs(
            c(C4),
            &axpy_lanes(y, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]),
        );
        let k5 = f.rhs(
            c(C5),
            &axpy_lanes(y, h, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
        );
        let k6 = f.rhs(
            tc + h,
            &axpy_lanes(
                y,
                h,
                &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
            ),
        );
        let y1 = axpy_lanes(
            y,
            h,
            &[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
        );
        let k7 = f.rhs(t1, &y1);
        let s = Lanes::splat;
        let mut sum = s(0.0);
        for i in 0..N {
            let e = h
                * (s(E1) * k1[i]
                    + s(E3) * k3[i]
                    + s(E4) * k4[i]
                    + s(EE5) * k5[i]
                    + s(E6) * k6[i]
                    + s(E7) * k7[i]);
            let q = e / error_scale(tol, y[i], y1[i]);
            sum = sum + q * q;
        }
        let err = std::array::from_fn(|l| (sum.0[l] / N as f64).sqrt());
        let ok = finite_lanes(&[&y1]);
        self.k = [k1, k2, k3, k4, k5, k6, k7];
        (y1, err, ok)
    }

    #[inline(always)]
    fn prepare_dense<F: LaneOde<N, W>>(
        &mut self,
        _f: &F,
        _tc: Lanes<W>,
        _y: &[Lanes<W>; N],
        _y1: &[Lanes<W>; N],
        _h: Lanes<W>,
    ) {
        // The fourth-order dense output needs no more stages.
    }

    #[inline(always)]
    fn dense_at(&self, l: usize, y: &[f64; N], y1: &[f64; N], h: f64, theta: f64) -> [f64; N] {
        use super::integrate::{D1, D3, D4, D5, D6, D7};
        let k = |s: usize, i: usize| self.k[s][i].0[l];
        let th1 = 1.0 - theta;
        std::array::from_fn(|i| {
            let r1 = y[i];
            let r2 = y1[i] - y[i];
            let r3 = h * k(0, i) - r2;
            let r4 = r2 - h * k(6, i) - r3;
            let r5 = h
                * (D1 * k(0, i)
                    + D3 * k(2, i)
                    + D4 * k(3, i)
                    + D5 * k(4, i)
                    + D6 * k(5, i)
                    + D7 * k(6, i));
            r1 + theta * (r2 + th1 * (r3 + theta * (r4 + th1 * r5)))
        })
    }

    #[inline(always)]
    fn accept_factor(err: f64, rejected_last: bool) -> f64 {
        integrate::accept_factor(err, rejected_last)
    }

    #[inline(always)]
    fn reject_factor(err: f64) -> f64 {
        integrate::reject_factor(err)
    }
}
