//! Point-to-point motion laws (docs/theory.md §14): a normalized profile `s(tau)` on
//! `tau in [0, 1]`, `s(0) = 0`, `s(1) = 1`, scaled to an amplitude and a duration.
//!
//! Every profile is written once, generic over [`Real`], with analytic first and second
//! derivatives; piecewise profiles pick their segment with [`Real::select_lt`] (branch-free
//! in lanes). The forms are those of Norton's *Cam Design and Manufacturing Handbook* (ch. 3).

use crate::checks::law_shape;
use crate::error::{Error, Result};
use crate::lanes::real::Real;
use crate::model::state::State;
use std::f64::consts::{PI, TAU};

/// A normalized rise profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    /// `s = tau - sin(2 pi tau)/(2 pi)`.
    Cycloidal,
    /// Simple harmonic, `s = (1 - cos(pi tau))/2`.
    Harmonic,
    /// The 3-4-5 polynomial, `s = 10 tau^3 - 15 tau^4 + 6 tau^5`.
    Poly345,
    /// The 4-5-6-7 polynomial, `s = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7`.
    Poly4567,
    /// Modified trapezoidal acceleration (sine ramps over eighths, constant in between).
    ModifiedTrapezoid,
    /// Modified sine acceleration (quarter sines of period 1/2 at the ends, 3/2 between).
    ModifiedSine,
    /// Constant acceleration over `accel_fraction`, coasting, constant deceleration.
    Trapezoidal,
}

impl Profile {
    /// Every profile, in the order of its code.
    pub const ALL: [Profile; 7] = [
        Profile::Cycloidal,
        Profile::Harmonic,
        Profile::Poly345,
        Profile::Poly4567,
        Profile::ModifiedTrapezoid,
        Profile::ModifiedSine,
        Profile::Trapezoidal,
    ];

    /// The public name (Python, TOML and the CLI use it).
    pub fn name(self) -> &'static str {
        match self {
            Profile::Cycloidal => "cycloidal",
            Profile::Harmonic => "harmonic",
            Profile::Poly345 => "poly345",
            Profile::Poly4567 => "poly4567",
            Profile::ModifiedTrapezoid => "modified_trapezoid",
            Profile::ModifiedSine => "modified_sine",
            Profile::Trapezoidal => "trapezoidal",
        }
    }

    /// The profile's code in a column of floats (its index in [`Profile::ALL`]).
    pub fn code(self) -> f64 {
        Profile::ALL.iter().position(|p| *p == self).unwrap_or(0) as f64
    }

    /// The profile of a name (None for an unknown one; the caller's message lists
    /// [`Profile::names`]).
    pub fn from_name(name: &str) -> Option<Profile> {
        Profile::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The known names, in code order.
    pub fn names() -> Vec<&'static str> {
        Profile::ALL.iter().map(|p| p.name()).collect()
    }

    /// The profile of a code; the error lists the codes and names.
    pub fn from_code(code: f64) -> Result<Profile> {
        Profile::ALL
            .into_iter()
            .find(|p| p.code() == code)
            .ok_or_else(|| {
                Error::parameter(
                    "profile",
                    code,
                    "must be the code of a known profile: 0 cycloidal, 1 harmonic, 2 poly345, \
                     3 poly4567, 4 modified_trapezoid, 5 modified_sine, 6 trapezoidal",
                )
            })
    }

    /// `[s, ds/dtau, d2s/dtau2]` at `x` in `[0, 1]` (`accel_fraction` is the trapezoid's, in
    /// `(0, 1/2]`; the other profiles ignore it). Where `s''` jumps (the trapezoid's joints,
    /// the harmonic's ends) the value is that of the segment nearer the middle of the move.
    #[inline(always)]
    pub fn eval<R: Real>(self, x: R, accel_fraction: f64) -> [R; 3] {
        let c = R::splat;
        match self {
            Profile::Cycloidal => {
                let (sn, cs) = (c(TAU) * x).sin_cos();
                [x - sn * c(1.0 / TAU), c(1.0) - cs, c(TAU) * sn]
            }
            Profile::Harmonic => {
                let (sn, cs) = (c(PI) * x).sin_cos();
                [
                    (c(1.0) - cs) * c(0.5),
                    sn * c(PI / 2.0),
                    cs * c(PI * PI / 2.0),
                ]
            }
            Profile::Poly345 => {
                let x2 = x * x;
                [
                    x2 * x * (c(10.0) + x * (c(-15.0) + c(6.0) * x)),
                    x2 * (c(30.0) + x * (c(-60.0) + c(30.0) * x)),
                    x * (c(60.0) + x * (c(-180.0) + c(120.0) * x)),
                ]
            }
            Profile::Poly4567 => {
                let x2 = x * x;
                [
                    x2 * x2 * (c(35.0) + x * (c(-84.0) + x * (c(70.0) - c(20.0) * x))),
                    x2 * x * (c(140.0) + x * (c(-420.0) + x * (c(420.0) - c(140.0) * x))),
                    x2 * (c(420.0) + x * (c(-1680.0) + x * (c(2100.0) - c(840.0) * x))),
                ]
            }
            Profile::ModifiedTrapezoid => mirrored(x, modified_trapezoid_half),
            Profile::ModifiedSine => mirrored(x, modified_sine_half),
            Profile::Trapezoidal => mirrored(x, |u| trapezoidal_half(u, accel_fraction)),
        }
    }
}

/// A profile antisymmetric about the middle, `s(1 - x) = 1 - s(x)`, from its first half:
/// `s' (x) = s'(1 - x)` and `s''(x) = -s''(1 - x)`.
#[inline(always)]
fn mirrored<R: Real>(x: R, half: impl Fn(R) -> [R; 3]) -> [R; 3] {
    let one = R::splat(1.0);
    let [s, v, a] = half(x.min(one - x));
    [x.select_lt(0.5, s, one - s), v, x.select_lt(0.5, a, -a)]
}

/// Modified trapezoid on `u in [0, 1/2]`: `s'' = Ca sin(4 pi u)` to 1/8, `Ca` to 3/8, then
/// `Ca cos(4 pi (u - 3/8))`; `Ca = 8 pi/(pi + 2)` makes `s(1/2) = 1/2`.
#[inline(always)]
fn modified_trapezoid_half<R: Real>(u: R) -> [R; 3] {
    let c = R::splat;
    let k = 4.0 * PI;
    let ca = 8.0 * PI / (PI + 2.0);
    // One sin_cos serves the two sine segments (the middle one has none).
    let arg = u.select_lt(0.125, c(k) * u, c(k) * (u - c(0.375)).max(c(0.0)));
    let (sn, cs) = arg.sin_cos();
    let (v1, s1) = (ca / k, ca / k * (0.125 - 1.0 / k));
    let (v2, s2) = (v1 + ca / 4.0, s1 + v1 / 4.0 + ca / 32.0);
    let seg1 = [
        c(ca / k) * (u - sn * c(1.0 / k)),
        c(ca / k) * (c(1.0) - cs),
        c(ca) * sn,
    ];
    let d = u - c(0.125);
    let seg2 = [
        c(s1) + d * (c(v1) + c(ca / 2.0) * d),
        c(v1) + c(ca) * d,
        c(ca),
    ];
    let w = u - c(0.375);
    let seg3 = [
        c(s2) + c(v2) * w + c(ca / (k * k)) * (c(1.0) - cs),
        c(v2) + c(ca / k) * sn,
        c(ca) * cs,
    ];
    pick3(u, 0.125, 0.375, seg1, seg2, seg3)
}

/// Modified sine on `u in [0, 1/2]`: `s'' = Ca sin(4 pi u)` to 1/8, then
/// `Ca cos(4 pi/3 (u - 1/8))`; `Ca = 4 pi^2/(pi + 4)` makes `s(1/2) = 1/2`.
#[inline(always)]
fn modified_sine_half<R: Real>(u: R) -> [R; 3] {
    let c = R::splat;
    let (k1, k2) = (4.0 * PI, 4.0 * PI / 3.0);
    let ca = 4.0 * PI * PI / (PI + 4.0);
    let w = u - c(0.125);
    let (sn, cs) = u.select_lt(0.125, c(k1) * u, c(k2) * w).sin_cos();
    let (v1, s1) = (ca / k1, ca / k1 * (0.125 - 1.0 / k1));
    let seg1 = [
        c(ca / k1) * (u - sn * c(1.0 / k1)),
        c(ca / k1) * (c(1.0) - cs),
        c(ca) * sn,
    ];
    let seg2 = [
        c(s1) + c(v1) * w + c(ca / (k2 * k2)) * (c(1.0) - cs),
        c(v1) + c(ca / k2) * sn,
        c(ca) * cs,
    ];
    pick3(u, 0.125, 0.125, seg1, seg2, seg2)
}

/// Constant acceleration on `u in [0, 1/2]`: `s'' = Ca` to `f`, then coasting at `Ca f`;
/// `Ca = 1/(f (1 - f))` makes `s(1/2) = 1/2`.
#[inline(always)]
fn trapezoidal_half<R: Real>(u: R, f: f64) -> [R; 3] {
    let c = R::splat;
    let ca = 1.0 / (f * (1.0 - f));
    let seg1 = [c(ca / 2.0) * u * u, c(ca) * u, c(ca)];
    let seg2 = [
        c(ca * f * f / 2.0) + c(ca * f) * (u - c(f)),
        c(ca * f),
        c(0.0),
    ];
    pick3(u, f, f, seg1, seg2, seg2)
}

/// `a` below `e1`, `b` below `e2`, else `c`, component by component.
#[inline(always)]
fn pick3<R: Real>(u: R, e1: f64, e2: f64, a: [R; 3], b: [R; 3], c: [R; 3]) -> [R; 3] {
    std::array::from_fn(|i| u.select_lt(e1, a[i], u.select_lt(e2, b[i], c[i])))
}

/// Each joint moves from `phi_i0` by `A_i` over `duration` along `profile`:
/// `phi_i(t) = phi_i0 + A_i s(t / duration)`. Before `t = 0` the arm holds its start pose and
/// after `t = duration` its end pose (rates and accelerations zero); on `[0, duration]` the
/// profile's formulas hold, ends included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointToPoint {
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
    /// The trapezoid's accelerating fraction of the move, in `(0, 1/2]`.
    pub accel_fraction: f64,
    /// The normalized profile.
    pub profile: Profile,
}

/// The trapezoid's default accelerating fraction.
pub const DEFAULT_ACCEL_FRACTION: f64 = 1.0 / 3.0;

/// Checks `accel_fraction` lies in `(0, 1/2]`.
pub(crate) fn check_accel_fraction(f: f64) -> Result<()> {
    if f.is_finite() && f > 0.0 && f <= 0.5 {
        Ok(())
    } else {
        Err(Error::parameter(
            "accel_fraction",
            f,
            "must lie in (0, 1/2]: the move accelerates for this fraction of its duration \
             and decelerates for as long",
        ))
    }
}

impl PointToPoint {
    /// Checks amplitudes and start angles are finite, `duration > 0` and `accel_fraction`
    /// in `(0, 1/2]`.
    pub fn validate(&self) -> Result<()> {
        law_shape(
            [self.a1, self.a2, self.phi10, self.phi20],
            ("duration", self.duration),
        )?;
        check_accel_fraction(self.accel_fraction)
    }

    /// `[s, ds/dt, d2s/dt2]` at time `t` (the profile in time units; zero rates outside
    /// `[0, duration]`). Shared by all designs of one duration and profile.
    #[inline(always)]
    pub fn profile_at<R: Real>(&self, t: R) -> [R; 3] {
        let c = R::splat;
        let d = self.duration;
        self.profile_with(t, [c(d), c(1.0 / d), c(1.0 / (d * d))])
    }

    /// [`PointToPoint::profile_at`] with the duration `d` given as `[d, 1/d, 1/d^2]` in the
    /// scalar type (a derivative pass seeds it; the hold's edges compare values only).
    #[inline(always)]
    pub fn profile_with<R: Real>(&self, t: R, [d, inv_d, inv_d2]: [R; 3]) -> [R; 3] {
        let c = R::splat;
        // Division (not a product with 1/d) so that t = d gives exactly tau = 1.
        let x = (t / d).max(c(0.0)).min(c(1.0));
        let [s, v, a] = self.profile.eval(x, self.accel_fraction);
        // 1 on [0, d], 0 outside: the hold.
        let on = t.select_lt(0.0, c(0.0), (-t).select_lt(-self.duration, c(0.0), c(1.0)));
        [s, v * on * inv_d, a * on * inv_d2]
    }

    /// The state at time `t`.
    #[inline(always)]
    pub fn state<R: Real>(&self, t: R) -> State<R> {
        self.state_from(self.profile_at(t))
    }

    /// [`PointToPoint::state`] from [`PointToPoint::profile_at`] (shared by laws of one
    /// duration and profile).
    #[inline(always)]
    pub fn state_from<R: Real>(&self, sva: [R; 3]) -> State<R> {
        let c = R::splat;
        ptp_state(
            [c(self.a1), c(self.a2)],
            [c(self.phi10), c(self.phi20)],
            sva,
        )
    }

    /// The state at time `t` with the amplitudes, start angles and duration given in the
    /// scalar type (a derivative pass seeds them), by the same arithmetic as
    /// [`PointToPoint::state`].
    #[inline(always)]
    pub fn state_of<R: Real>(&self, amp: [R; 2], phi0: [R; 2], duration: R, t: R) -> State<R> {
        let one = R::splat(1.0);
        let p = self.profile_with(t, [duration, one / duration, one / (duration * duration)]);
        ptp_state(amp, phi0, p)
    }
}

/// The joints' state from the amplitudes, start angles and the profile in time `[s, s', s'']`.
#[inline(always)]
fn ptp_state<R: Real>([a1, a2]: [R; 2], [p10, p20]: [R; 2], [s, v, a]: [R; 3]) -> State<R> {
    State {
        phi1: p10 + a1 * s,
        phi2: p20 + a2 * s,
        dphi1: a1 * v,
        dphi2: a2 * v,
        ddphi1: a1 * a,
        ddphi2: a2 * a,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Peak |s'| and |s''| on a fine grid, and the largest jumps of s, s', s'' between
    /// neighbours (a continuity check: a jump shows as a step much larger than the grid's).
    fn scan(p: Profile) -> ([f64; 2], [f64; 3]) {
        let n = 200_000;
        let (mut peak, mut step) = ([0.0f64; 2], [0.0f64; 3]);
        let mut prev = p.eval(0.0, DEFAULT_ACCEL_FRACTION);
        for i in 1..=n {
            let x = i as f64 / n as f64;
            let cur = p.eval(x, DEFAULT_ACCEL_FRACTION);
            peak[0] = peak[0].max(cur[1].abs());
            peak[1] = peak[1].max(cur[2].abs());
            for k in 0..3 {
                step[k] = step[k].max((cur[k] - prev[k]).abs());
            }
            prev = cur;
        }
        (peak, step)
    }

    #[test]
    fn every_profile_rises_from_rest_to_one() {
        for p in Profile::ALL {
            let [s0, v0, _] = p.eval(0.0, DEFAULT_ACCEL_FRACTION);
            let [s1, v1, _] = p.eval(1.0, DEFAULT_ACCEL_FRACTION);
            let [sm, ..] = p.eval(0.5, DEFAULT_ACCEL_FRACTION);
            // At rest at both ends (s' = 0) for every profile, whatever s'' does there.
            assert!(s0.abs() < 1e-15 && (s1 - 1.0).abs() < 1e-15, "{p:?}");
            assert!(v0.abs() < 1e-15 && v1.abs() < 1e-14, "{p:?}");
            assert!((sm - 0.5).abs() < 1e-15, "{p:?} s(1/2) = {sm}");
        }
    }

    #[test]
    #[allow(clippy::approx_constant)] // the published values, as rounded in print
    fn published_coefficients() {
        // Norton, Cam Design and Manufacturing Handbook, table of peak coefficients.
        let published = [
            (Profile::Cycloidal, 2.0, 6.2832),
            (Profile::Harmonic, 1.5708, 4.9348),
            (Profile::Poly345, 1.875, 5.7735),
            (Profile::Poly4567, 2.1875, 7.5132),
            (Profile::ModifiedTrapezoid, 2.0, 4.8881),
            (Profile::ModifiedSine, 1.7596, 5.5280),
            (Profile::Trapezoidal, 1.5, 4.5),
        ];
        for (p, cv, ca) in published {
            let ([v, a], step) = scan(p);
            assert!((v - cv).abs() < 1e-4, "{p:?} Cv = {v}");
            assert!((a - ca).abs() < 1e-4, "{p:?} Ca = {a}");
            // s and s' continuous everywhere: no step between neighbours beyond the peak rate
            // times the grid's spacing (twice, for margin); s'' too except the trapezoid's,
            // which jumps by Ca (its jerk is infinite), and none has a jerk beyond 80.
            let h = 2.0 / 200_000.0;
            assert!(step[0] < cv * h && step[1] < ca * h, "{p:?} {step:?}");
            if p == Profile::Trapezoidal {
                assert!(step[2] > 4.0, "{p:?} {step:?}");
            } else {
                assert!(step[2] < 80.0 * h, "{p:?} {step:?}");
            }
        }
    }

    #[test]
    fn derivatives_are_the_rates() {
        let h = 1e-6;
        for p in Profile::ALL {
            for &x in &[0.03, 0.2, 0.31, 0.45, 0.55, 0.72, 0.93] {
                let (a, b, m) = (p.eval(x - h, 0.3), p.eval(x + h, 0.3), p.eval(x, 0.3));
                assert!(((b[0] - a[0]) / (2.0 * h) - m[1]).abs() < 1e-7, "{p:?} {x}");
                assert!(((b[1] - a[1]) / (2.0 * h) - m[2]).abs() < 1e-6, "{p:?} {x}");
            }
        }
    }

    #[test]
    fn holds_before_and_after_and_names_round_trip() {
        let law = PointToPoint {
            a1: 1.0,
            a2: -2.0,
            duration: 0.5,
            phi10: 0.3,
            phi20: 0.1,
            accel_fraction: 0.25,
            profile: Profile::Harmonic,
        };
        let before = law.state(-1.0);
        let after = law.state(3.0);
        assert_eq!((before.phi1, before.dphi1, before.ddphi1), (0.3, 0.0, 0.0));
        assert!((after.phi2 - (0.1 - 2.0)).abs() < 1e-15 && after.ddphi2 == 0.0);
        // At the end itself the harmonic's deceleration is -pi^2/2 / d^2 (the formula holds).
        let end = law.state(0.5);
        assert!((end.ddphi1 + PI * PI / 2.0 / 0.25).abs() < 1e-12);
        for p in Profile::ALL {
            assert_eq!(Profile::from_name(p.name()).unwrap(), p);
            assert_eq!(Profile::from_code(p.code()).unwrap(), p);
        }
        assert!(Profile::from_name("cubic").is_none());
        assert_eq!(Profile::names().len(), 7);
        assert!(Profile::from_code(7.0).is_err() && Profile::from_code(0.5).is_err());
        let bad = PointToPoint {
            accel_fraction: 0.6,
            ..law
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("accel_fraction = 0.6"));
    }
}
