//! Spline motion laws (docs/theory.md §20): each joint moves from `phi_i0` by `A_i` over
//! `duration` along its own normalized profile `s_i(tau)`, a cubic spline on `K` uniform
//! intervals of `tau in [0, 1]`, written in the uniform B-spline basis.
//!
//! The profile is `s(tau) = sum_k c_k N(K tau - k + 3)`, `k = 0 .. K + 2`, with `N` the
//! cardinal cubic B-spline on `[0, 4]`. `N` is evaluated branch-free (its four pieces, one
//! picked per sample by value), so one code serves `f64`, lanes and dual numbers. The cost is
//! `K + 3` basis terms per sample, fine for the knot counts an optimizer uses (at most
//! [`MAX_SPLINE_KNOTS`]).

use crate::checks::{finite, law_shape};
use crate::error::{Error, Result};
use crate::lanes::real::Real;
use crate::model::state::State;

/// The most intervals a spline law may have (its coefficients are held inline, so a law stays
/// a plain `Copy` value like the others).
pub const MAX_SPLINE_KNOTS: usize = 29;
/// Coefficients per joint at most (`MAX_SPLINE_KNOTS + 3`).
pub const MAX_SPLINE_COEFFS: usize = MAX_SPLINE_KNOTS + 3;
/// How far the profile's end conditions may miss (`s(0) = 0`, `s(1) = 1`, zero rates there)
/// before the coefficients are refused: rounding of coefficients built in Python.
pub const END_TOLERANCE: f64 = 1e-9;

/// A rest-to-rest move whose joints follow cubic-spline profiles:
/// `phi_i(t) = phi_i0 + A_i s_i(t / duration)` on `[0, duration]`, holding the start pose
/// before and the end pose after (rates and accelerations zero), like
/// [`crate::model::PointToPoint`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spline {
    /// Amplitude of OA (rad).
    pub a1: f64,
    /// Amplitude of AB (rad).
    pub a2: f64,
    /// Duration of the move (s).
    pub duration: f64,
    /// Start angle of OA (rad).
    pub phi10: f64,
    /// Start angle of AB (rad).
    pub phi20: f64,
    /// Number of uniform intervals `K` (the coefficients per joint are `K + 3`).
    pub knots: usize,
    /// The B-spline coefficients of `s_1` and `s_2` (the first `K + 3` of each are used).
    pub coef: [[f64; MAX_SPLINE_COEFFS]; 2],
}

/// `[N, N', N'']` of the cardinal cubic B-spline at `x`: its four cubic pieces on `[0, 1)`,
/// `[1, 2)`, `[2, 3)`, `[3, 4)` (zero outside), the piece picked by [`Real::select_lt`].
///
/// Picking by value (not clamping with `min`/`max`) makes every tie take the piece on its
/// right, for the value and for a dual number's derivatives alike: at a knot, where the
/// spline's third derivative jumps, a derivative through `tau` (a duration's) is then that
/// of one side, the same for every basis function (docs/theory.md §20.1).
#[inline(always)]
fn cardinal<R: Real>(x: R) -> [R; 3] {
    let c = R::splat;
    let zero = c(0.0);
    let (u1, u2) = (x - c(1.0), x - c(2.0));
    let w = c(4.0) - x;
    let pieces = [
        [x * x * x * c(1.0 / 6.0), x * x * c(0.5), x],
        [
            ((c(-3.0) * u1 + c(3.0)) * u1 * u1 + c(3.0) * u1 + c(1.0)) * c(1.0 / 6.0),
            ((c(-3.0) * u1 + c(2.0)) * u1 + c(1.0)) * c(0.5),
            c(1.0) - c(3.0) * u1,
        ],
        [
            ((c(3.0) * u2 - c(6.0)) * u2 * u2 + c(4.0)) * c(1.0 / 6.0),
            (c(3.0) * u2 - c(4.0)) * u2 * c(0.5),
            c(3.0) * u2 - c(2.0),
        ],
        [w * w * w * c(1.0 / 6.0), -(w * w) * c(0.5), w],
    ];
    std::array::from_fn(|i| {
        x.select_lt(
            0.0,
            zero,
            x.select_lt(
                1.0,
                pieces[0][i],
                x.select_lt(
                    2.0,
                    pieces[1][i],
                    x.select_lt(3.0, pieces[2][i], x.select_lt(4.0, pieces[3][i], zero)),
                ),
            ),
        )
    })
}

/// `[B_k, dB_k/dtau, d2B_k/dtau2]` of basis function `k` of `knots` uniform intervals at `tau`
/// (the value is the spline's with coefficient `k` one and the others zero).
#[inline(always)]
pub fn basis<R: Real>(knots: usize, k: usize, tau: R) -> [R; 3] {
    let kf = knots as f64;
    let [n, dn, ddn] = cardinal(tau * R::splat(kf) - R::splat(k as f64 - 3.0));
    [n, dn * R::splat(kf), ddn * R::splat(kf * kf)]
}

/// `[s, ds/dtau, d2s/dtau2]` of the splines with coefficients `coef[0]` and `coef[1]` at `tau`.
#[inline(always)]
pub fn profiles<R: Real>(
    knots: usize,
    coef: &[[f64; MAX_SPLINE_COEFFS]; 2],
    tau: R,
) -> [[R; 3]; 2] {
    let zero = R::splat(0.0);
    let mut out = [[zero; 3]; 2];
    for k in 0..knots + 3 {
        let b = basis(knots, k, tau);
        for (o, c) in out.iter_mut().zip(coef) {
            for (oi, bi) in o.iter_mut().zip(b) {
                *oi = *oi + R::splat(c[k]) * bi;
            }
        }
    }
    out
}

/// The basis of `knots` uniform intervals at every `tau`: `out[d][i * (knots + 3) + k]` is the
/// `d`-th derivative (0, 1, 2) of basis function `k` at `tau[i]` (an optimizer chains the
/// torques' derivatives with these; the values are the law's own arithmetic).
pub fn basis_table(knots: usize, tau: &[f64], out: [&mut [f64]; 3]) -> Result<()> {
    if knots == 0 || knots > MAX_SPLINE_KNOTS {
        return Err(Error::parameter(
            "knots",
            knots as f64,
            "must lie in 1 to 29 (uniform intervals of the spline)",
        ));
    }
    let m = knots + 3;
    crate::checks::finite_column("tau", tau, tau.len())?;
    let need = tau.len().checked_mul(m);
    if out.iter().any(|o| Some(o.len()) != need) {
        return Err(Error::Shape {
            name: "spline basis output".into(),
            got: out[0].len(),
            expected: format!("{} x {m}", tau.len()),
        });
    }
    let [v, d, dd] = out;
    for (i, &x) in tau.iter().enumerate() {
        for k in 0..m {
            let [b, db, ddb] = basis(knots, k, x);
            v[i * m + k] = b;
            d[i * m + k] = db;
            dd[i * m + k] = ddb;
        }
    }
    Ok(())
}

/// The end conditions of one profile from its coefficients: `[s(0), s'(0), s(1), s'(1)]`
/// (closed forms of the uniform basis at the end knots: `N(1), N(2), N(3) = 1/6, 4/6, 1/6`).
pub fn end_conditions(c: &[f64]) -> [f64; 4] {
    let n = c.len();
    let k = (n - 3) as f64;
    [
        (c[0] + 4.0 * c[1] + c[2]) / 6.0,
        k * (c[2] - c[0]) / 2.0,
        (c[n - 3] + 4.0 * c[n - 2] + c[n - 1]) / 6.0,
        k * (c[n - 1] - c[n - 3]) / 2.0,
    ]
}

/// Checks one joint's coefficients: their count (`K + 3` for `1 <= K <= MAX_SPLINE_KNOTS`),
/// finiteness, and the rest-to-rest end conditions to [`END_TOLERANCE`].
pub fn check_coefficients(name: &'static str, c: &[f64]) -> Result<()> {
    if c.len() < 4 || c.len() > MAX_SPLINE_COEFFS {
        return Err(Error::parameter(
            name,
            c.len() as f64,
            "is the count of coefficients given: a spline needs K + 3 of them for K = 1 to 29 \
             uniform intervals",
        ));
    }
    for &v in c {
        finite(name, v)?;
    }
    let [s0, v0, s1, v1] = end_conditions(c);
    let ends = [
        (
            s0,
            0.0,
            "is s(0) of this profile: a rest-to-rest spline starts at s(0) = 0",
        ),
        (
            v0,
            0.0,
            "is s'(0) of this profile: a rest-to-rest spline starts at rest, s'(0) = 0",
        ),
        (
            s1,
            1.0,
            "is s(1) of this profile: a rest-to-rest spline ends at s(1) = 1",
        ),
        (
            v1,
            0.0,
            "is s'(1) of this profile: a rest-to-rest spline ends at rest, s'(1) = 0",
        ),
    ];
    for (got, want, why) in ends {
        if (got - want).abs() > END_TOLERANCE {
            return Err(Error::parameter(name, got, why));
        }
    }
    Ok(())
}

impl Spline {
    /// The law from its parameters and each joint's coefficients (checked by
    /// [`Spline::validate`]; a count beyond [`MAX_SPLINE_COEFFS`] or two counts that differ
    /// are refused here).
    pub fn new(a: [f64; 2], duration: f64, phi0: [f64; 2], coef: [&[f64]; 2]) -> Result<Spline> {
        let names = ["coef1", "coef2"];
        let mut held = [[0.0; MAX_SPLINE_COEFFS]; 2];
        for ((h, c), name) in held.iter_mut().zip(coef).zip(names) {
            check_coefficients(name, c)?;
            h[..c.len()].copy_from_slice(c);
        }
        if coef[0].len() != coef[1].len() {
            return Err(Error::parameter(
                "coef2",
                coef[1].len() as f64,
                "is the count of coef2: it must equal coef1's (both joints' splines share the \
                 intervals)",
            ));
        }
        Ok(Spline {
            a1: a[0],
            a2: a[1],
            duration,
            phi10: phi0[0],
            phi20: phi0[1],
            knots: coef[0].len() - 3,
            coef: held,
        })
    }

    /// Checks amplitudes and start angles are finite and `duration > 0` (the coefficients are
    /// checked when the law is made).
    pub fn validate(&self) -> Result<()> {
        law_shape(
            [self.a1, self.a2, self.phi10, self.phi20],
            ("duration", self.duration),
        )
    }

    /// The state at time `t`.
    #[inline(always)]
    pub fn state<R: Real>(&self, t: R) -> State<R> {
        let c = R::splat;
        self.state_of(
            [c(self.a1), c(self.a2)],
            [c(self.phi10), c(self.phi20)],
            c(self.duration),
            t,
        )
    }

    /// The state at time `t` with the amplitudes, start angles and duration in the scalar
    /// type (a derivative pass seeds them), by the same arithmetic as [`Spline::state`].
    #[inline(always)]
    pub fn state_of<R: Real>(&self, amp: [R; 2], phi0: [R; 2], duration: R, t: R) -> State<R> {
        let c = R::splat;
        let one = c(1.0);
        // Division (not a product with 1/d) so that t = d gives exactly tau = 1.
        let tau = (t / duration).max(c(0.0)).min(one);
        let [p1, p2] = profiles(self.knots, &self.coef, tau);
        // 1 on [0, d], 0 outside: the hold (edges compare values only).
        let on = t.select_lt(0.0, c(0.0), (-t).select_lt(-self.duration, c(0.0), one));
        let inv_d = one / duration;
        let (v, a) = (on * inv_d, on * inv_d * inv_d);
        State {
            phi1: phi0[0] + amp[0] * p1[0],
            phi2: phi0[1] + amp[1] * p2[0],
            dphi1: amp[0] * p1[1] * v,
            dphi2: amp[1] * p2[1] * v,
            ddphi1: amp[0] * p1[2] * a,
            ddphi2: amp[1] * p2[2] * a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coefficients of the polynomial `s = 3 tau^2 - 2 tau^3` on `k` intervals, by
    /// interpolating it (a cubic is a spline, so the fit is exact): the Greville abscissae
    /// of the uniform basis are `(k - 1)/K` and a cubic's B-spline coefficient there is the
    /// blossom `c_k = P(a, b, c)` at the three knots, computed here in closed form.
    fn cubic_coefficients(k: usize) -> Vec<f64> {
        // Blossom of P(t) = 3 t^2 - 2 t^3: P(a,b,c) = (a b + b c + c a) - 2 a b c.
        let kf = k as f64;
        (0..k + 3)
            .map(|j| {
                let (a, b, c) = ((j as f64 - 2.0) / kf, (j as f64 - 1.0) / kf, j as f64 / kf);
                (a * b + b * c + c * a) - 2.0 * a * b * c
            })
            .collect()
    }

    #[test]
    fn a_cubic_is_reproduced_with_its_derivatives() {
        for k in [1, 2, 5, 8, MAX_SPLINE_KNOTS] {
            let c = cubic_coefficients(k);
            check_coefficients("coef1", &c).unwrap();
            let law = Spline::new([1.0, 2.0], 1.0, [0.0, 0.0], [&c, &c]).unwrap();
            for i in 0..=40 {
                let tau = i as f64 / 40.0;
                let [p, _] = profiles(k, &law.coef, tau);
                let want = [
                    3.0 * tau * tau - 2.0 * tau * tau * tau,
                    6.0 * tau - 6.0 * tau * tau,
                    6.0 - 12.0 * tau,
                ];
                for (g, w) in p.iter().zip(want) {
                    assert!((g - w).abs() < 1e-12, "K = {k} tau = {tau}: {g} vs {w}");
                }
            }
        }
    }

    #[test]
    fn the_law_holds_outside_the_move_and_scales_with_time() {
        let c = cubic_coefficients(4);
        let law = Spline::new([0.5, -1.0], 2.0, [0.1, 0.2], [&c, &c]).unwrap();
        let before = law.state(-1.0);
        assert_eq!((before.phi1, before.dphi1, before.ddphi2), (0.1, 0.0, 0.0));
        let after = law.state(3.0);
        assert!((after.phi2 - (0.2 - 1.0)).abs() < 1e-15);
        assert_eq!((after.dphi2, after.ddphi1), (0.0, 0.0));
        // Mid-move: tau = 0.5, s' = 1.5 per unit tau: phi1' = A1 s'/T.
        let mid = law.state(1.0);
        assert!((mid.dphi1 - 0.5 * 1.5 / 2.0).abs() < 1e-13);
    }

    #[test]
    fn bad_coefficients_are_refused_by_name() {
        let mut c = cubic_coefficients(3);
        c[0] += 0.01; // s(0) and s'(0) off
        let e = check_coefficients("coef2", &c).unwrap_err().to_string();
        assert!(e.starts_with("coef2 = "), "{e}");
        let e = check_coefficients("coef1", &[0.0; 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains("K + 3"), "{e}");
        let mut c = cubic_coefficients(3);
        c[3] = f64::NAN;
        assert!(check_coefficients("coef1", &c).is_err());
        let (a, b) = (cubic_coefficients(3), cubic_coefficients(4));
        let e = Spline::new([1.0; 2], 1.0, [0.0; 2], [&a, &b])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("coef2 = 7"), "{e}");
    }
}
