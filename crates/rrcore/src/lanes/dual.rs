//! Forward-mode dual numbers: a value and its derivatives along `K` directions, implementing
//! [`Real`] so that every generic kernel (inverse dynamics, loads, kinematics, energy, the
//! motion laws) computes exact first derivatives with the same code that computes its values
//! (docs/theory.md §16.1).
//!
//! `Dual { v, d }` stands for `v + sum_k d[k] e_k` with `e_k e_l = 0`: products follow the
//! product rule, quotients the quotient rule and `sin_cos` the chain rule. Comparisons
//! ([`Real::min`], [`Real::max`], [`Real::select_lt`]) look at the value only and carry the
//! chosen operand's derivatives: the derivative of the branch taken, which is the exact one
//! everywhere except on the switching surface itself (a set of measure zero, where a clamped
//! quantity's derivative is one-sided).

use crate::lanes::real::Real;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value with its derivatives along `K` directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const K: usize> {
    /// The value.
    pub v: f64,
    /// The derivatives, one per direction.
    pub d: [f64; K],
}

impl<const K: usize> Dual<K> {
    /// A constant (zero derivatives).
    #[inline(always)]
    pub fn constant(v: f64) -> Self {
        Dual { v, d: [0.0; K] }
    }

    /// An input seeded along direction `k` (derivative 1 there, 0 elsewhere); a `k >= K`
    /// gives a constant.
    #[inline(always)]
    pub fn seed(v: f64, k: usize) -> Self {
        let mut d = [0.0; K];
        if k < K {
            d[k] = 1.0;
        }
        Dual { v, d }
    }

    /// `self * a + o * b` on the derivatives, `v` as given: the one loop every rule below is.
    #[inline(always)]
    fn lin(v: f64, x: &Self, a: f64, y: &Self, b: f64) -> Self {
        let mut d = [0.0; K];
        for ((r, p), q) in d.iter_mut().zip(x.d).zip(y.d) {
            *r = p * a + q * b;
        }
        Dual { v, d }
    }

    /// The chain rule of a function with value `v` and slope `slope` at `self`.
    #[inline(always)]
    fn chain(&self, v: f64, slope: f64) -> Self {
        Dual {
            v,
            d: self.d.map(|x| x * slope),
        }
    }
}

impl<const K: usize> Add for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::lin(self.v + o.v, &self, 1.0, &o, 1.0)
    }
}

impl<const K: usize> Sub for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::lin(self.v - o.v, &self, 1.0, &o, -1.0)
    }
}

impl<const K: usize> Mul for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self::lin(self.v * o.v, &self, o.v, &o, self.v)
    }
}

impl<const K: usize> Div for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        // (a/b)' = (a' - (a/b) b') / b
        let q = self.v / o.v;
        let inv = 1.0 / o.v;
        Self::lin(q, &self, inv, &o, -q * inv)
    }
}

impl<const K: usize> Neg for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Dual {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}

impl<const K: usize> Real for Dual<K> {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Self::constant(x)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline(always)]
    fn first_nonfinite(self) -> Option<usize> {
        (!self.v.is_finite() || self.d.iter().any(|x| !x.is_finite())).then_some(0)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        if o.v < self.v {
            o
        } else {
            self
        }
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        if o.v > self.v {
            o
        } else {
            self
        }
    }
    #[inline(always)]
    fn select_lt(self, edge: f64, below: Self, above: Self) -> Self {
        if self.v < edge {
            below
        } else {
            above
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rational-trigonometric function and its hand-derived partials.
    fn f<R: Real>(x: R, y: R) -> R {
        let (s, c) = (x * y).sin_cos();
        s * x / (y + R::splat(2.0)) - c * c
    }

    #[test]
    fn derivatives_match_the_hand_calculation() {
        let (x, y) = (0.7, -0.4);
        let xd = Dual::<2>::seed(x, 0);
        let yd = Dual::<2>::seed(y, 1);
        let r = f(xd, yd);
        assert_eq!(r.v, f(x, y));
        let (s, c) = (x * y).sin_cos();
        let g = y + 2.0;
        // d/dx [s x / g - c^2] = y c x / g + s / g + 2 c s y
        let dx = y * c * x / g + s / g + 2.0 * c * s * y;
        // d/dy = x c x / g - s x / g^2 + 2 c s x
        let dy = x * c * x / g - s * x / (g * g) + 2.0 * c * s * x;
        assert!(
            (r.d[0] - dx).abs() < 1e-15 && (r.d[1] - dy).abs() < 1e-15,
            "{r:?}"
        );
    }

    #[test]
    fn branches_carry_the_chosen_side() {
        let x = Dual::<1>::seed(0.3, 0);
        let c = Dual::<1>::constant(1.0);
        assert_eq!(x.min(c).d, [1.0]);
        assert_eq!(x.max(c).d, [0.0]);
        assert_eq!(x.select_lt(0.5, x * x, c).d, [0.6]);
        assert_eq!(Dual::<3>::seed(1.0, 5).d, [0.0; 3]);
        let bad = Dual::<1> {
            v: 1.0,
            d: [f64::NAN],
        };
        assert_eq!(bad.first_nonfinite(), Some(0));
    }
}
