//! DOP853 stepped in vector lanes ([`super::integrate_lanes`]): each lane takes the scalar
//! [`super::dop853::dop853`]'s steps, operation for operation.

use super::dop853;
use super::dop853::tableau::{A, BHH, C, D, E5};
use super::integrate::Tolerances;
use super::integrate_lanes::{error_scale, finite_lanes, LaneMethod, LaneOde};
use crate::lanes::real::{Lanes, Real};

/// The 16 stage derivatives of a DOP853 step in lanes.
type Stages<const N: usize, const W: usize> = [[Lanes<W>; N]; 16];

/// DOP853 in lanes: [`super::dop853::dop853`]'s arithmetic per lane.
pub(crate) struct Dop853Lanes<const N: usize, const W: usize> {
    k: Stages<N, W>,
    /// The dense output's coefficients of the last prepared step.
    c: [[Lanes<W>; N]; 7],
}

impl<const N: usize, const W: usize> Dop853Lanes<N, W> {
    /// A stepper with every stage zero.
    pub(crate) fn new() -> Self {
        Dop853Lanes {
            k: [[Lanes::splat(0.0); N]; 16],
            c: [[Lanes::splat(0.0); N]; 7],
        }
    }
}

/// `sum_j a_j k_j` over a sparse row, in the scalar `combine`'s order.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // plain loops, as in dop853.rs
fn combine<const N: usize, const W: usize>(
    row: &[(usize, f64)],
    k: &Stages<N, W>,
) -> [Lanes<W>; N] {
    let mut s = [Lanes::splat(0.0); N];
    for &(j, a) in row {
        let a = Lanes::splat(a);
        for i in 0..N {
            s[i] = s[i] + a * k[j][i];
        }
    }
    s
}

/// The input of stage `s`, `y + h sum_j a_sj k_j` over the sparse row (the sum first, then
/// one multiply by `h`), in the scalar `stage`'s order.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn stage<const N: usize, const W: usize>(
    y: &[Lanes<W>; N],
    h: Lanes<W>,
    s: usize,
    k: &Stages<N, W>,
) -> [Lanes<W>; N] {
    let sum = combine(A[s], k);
    let mut ys = *y;
    for i in 0..N {
        ys[i] = ys[i] + h * sum[i];
    }
    ys
}

impl<const N: usize, const W: usize> LaneMethod<N, W> for Dop853Lanes<N, W> {
    const NAME: &'static str = "dop853";
    const EXPONENT: f64 = 1.0 / 8.0;
    const STAGES: u64 = 12;
    const DENSE_STAGES: u64 = 3;
    const LAST: usize = 12;

    #[inline(always)]
    fn stages(&mut self) -> &mut [[Lanes<W>; N]] {
        &mut self.k
    }

    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn trial<F: LaneOde<N, W>>(
        &mut self,
        f: &F,
        tc: Lanes<W>,
        y: &[Lanes<W>; N],
        h: Lanes<W>,
        t1: Lanes<W>,
        tol: &Tolerances,
    ) -> ([Lanes<W>; N], [f64; W], [bool; W]) {
        let k = &mut self.k;
        for s in 1..12 {
            k[s] = f.rhs(tc + Lanes::splat(C[s]) * h, &stage(y, h, s, k));
        }
        let b = combine(A[12], k);
        let mut y1 = *y;
        for i in 0..N {
            y1[i] = y1[i] + h * b[i];
        }
        k[12] = f.rhs(t1, &y1);
        // Hairer's error norm, as dop853.rs's `error_norm`.
        let e5s = combine(&E5, k);
        let mut e3s = b;
        for &(j, e) in &BHH {
            let e = Lanes::splat(e);
            for i in 0..N {
                e3s[i] = e3s[i] - e * k[j][i];
            }
        }
        let (mut s5, mut s3) = (Lanes::<W>::splat(0.0), Lanes::<W>::splat(0.0));
        for i in 0..N {
            let sc = error_scale(tol, y[i], y1[i]);
            let (e5, e3) = (e5s[i], e3s[i]);
            s5 = s5 + (e5 / sc) * (e5 / sc);
            s3 = s3 + (e3 / sc) * (e3 / sc);
        }
        let err = std::array::from_fn(|l| {
            let (s5, s3) = (s5.0[l], s3.0[l]);
            if s5 == 0.0 && s3 == 0.0 {
                0.0
            } else {
                h.0[l].abs() * s5 / ((s5 + 0.01 * s3) * N as f64).sqrt()
            }
        });
        let ok = finite_lanes(&[&y1, &k[12]]);
        (y1, err, ok)
    }

    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn prepare_dense<F: LaneOde<N, W>>(
        &mut self,
        f: &F,
        tc: Lanes<W>,
        y: &[Lanes<W>; N],
        y1: &[Lanes<W>; N],
        h: Lanes<W>,
    ) {
        let k = &mut self.k;
        for s in 13..16 {
            k[s] = f.rhs(tc + Lanes::splat(C[s]) * h, &stage(y, h, s, k));
        }
        let c = &mut self.c;
        let two = Lanes::splat(2.0);
        for i in 0..N {
            let dy = y1[i] - y[i];
            c[0][i] = dy;
            c[1][i] = h * k[0][i] - dy;
            c[2][i] = two * dy - h * (k[12][i] + k[0][i]);
        }
        for r in 0..4 {
            let s = combine(&D[r], k);
            for i in 0..N {
                c[3 + r][i] = h * s[i];
            }
        }
    }

    #[inline(always)]
    fn dense_at(&self, l: usize, y: &[f64; N], _y1: &[f64; N], _h: f64, theta: f64) -> [f64; N] {
        let c: [[f64; N]; 7] = std::array::from_fn(|r| std::array::from_fn(|i| self.c[r][i].0[l]));
        dop853::dense_at(&c, y, theta)
    }

    #[inline(always)]
    fn accept_factor(err: f64, rejected_last: bool) -> f64 {
        dop853::accept_factor(err, rejected_last)
    }

    #[inline(always)]
    fn reject_factor(err: f64) -> f64 {
        dop853::reject_factor(err)
    }
}
