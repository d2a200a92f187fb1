//! The scalar type the kernels are written over.
//!
//! Every formula is written once, generic over [`Real`], so that the same code serves the scalar
//! path (`f64`, with the platform's libm `sin_cos`) and vector lanes ([`Lanes`], one value per
//! time sample or design, with a branch-free polynomial `sin_cos` that the compiler vectorizes).
//!
//! Lane arithmetic is plain IEEE arithmetic and [`poly_sin_cos`] uses correctly rounded fused
//! multiply-adds, so on a CPU with FMA every code path (baseline, AVX2, AVX-512) produces the
//! same bits for the same lanes: the CPU only changes the speed. A CPU without FMA (an x86-64
//! before Haswell) would have to emulate each fused multiply-add by a libm call, about 20x
//! slower, so there the polynomial uses separate multiplies and adds instead
//! ([`poly_sin_cos_unfused`], chosen by [`crate::lanes::simd::fused`] once per process): its
//! results may differ from the FMA machines' in the last bits, but every thread of a process
//! takes the same path, so results still do not depend on the thread count.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Arithmetic the dynamics kernels need.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The same value in every lane.
    fn splat(x: f64) -> Self;
    /// `(sin x, cos x)`.
    fn sin_cos(self) -> (Self, Self);
    /// The first lane that is not finite, if any.
    fn first_nonfinite(self) -> Option<usize>;
    /// Lane-wise minimum.
    fn min(self, o: Self) -> Self;
    /// Lane-wise maximum.
    fn max(self, o: Self) -> Self;
    /// Lane-wise `if self < edge { below } else { above }`: the branch-free choice of a
    /// piecewise formula's segment (a derivative type compares its value, not its rates).
    fn select_lt(self, edge: f64, below: Self, above: Self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn first_nonfinite(self) -> Option<usize> {
        (!self.is_finite()).then_some(0)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        f64::min(self, o)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn select_lt(self, edge: f64, below: Self, above: Self) -> Self {
        if self < edge {
            below
        } else {
            above
        }
    }
}

/// `W` values processed together; every operation is element-wise, written as plain loops
/// over a fixed-size array so the compiler emits vector instructions for the target it was
/// dispatched to (see `crate::lanes::simd`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes<const W: usize>(pub [f64; W]);

impl<const W: usize> Lanes<W> {
    /// Element-wise `f(self, other)`.
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = self.0;
        for (a, b) in r.iter_mut().zip(o.0) {
            *a = f(*a, b);
        }
        Lanes(r)
    }
}

impl<const W: usize> Add for Lanes<W> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.zip(o, |a, b| a + b)
    }
}

impl<const W: usize> Sub for Lanes<W> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.zip(o, |a, b| a - b)
    }
}

impl<const W: usize> Mul for Lanes<W> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self.zip(o, |a, b| a * b)
    }
}

impl<const W: usize> Div for Lanes<W> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        self.zip(o, |a, b| a / b)
    }
}

impl<const W: usize> Neg for Lanes<W> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut r = self.0;
        for v in r.iter_mut() {
            *v = -*v;
        }
        Lanes(r)
    }
}

impl<const W: usize> Real for Lanes<W> {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lanes([x; W])
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (mut s, mut c) = ([0.0; W], [0.0; W]);
        // One test per block of lanes, outside the loops, so that each loop vectorizes.
        if crate::lanes::simd::fused() {
            for ((x, s), c) in self.0.iter().zip(s.iter_mut()).zip(c.iter_mut()) {
                (*s, *c) = poly_sin_cos(*x);
            }
        } else {
            for ((x, s), c) in self.0.iter().zip(s.iter_mut()).zip(c.iter_mut()) {
                (*s, *c) = poly_sin_cos_unfused(*x);
            }
        }
        // Rare: arguments beyond the reduction's exact range take the libm path (a NaN gives
        // NaN either way).
        if self.0.iter().any(|x| x.abs() > POLY_LIMIT) {
            libm_lanes(&self.0, &mut s, &mut c);
        }
        (Lanes(s), Lanes(c))
    }
    #[inline(always)]
    fn first_nonfinite(self) -> Option<usize> {
        self.0.iter().position(|v| !v.is_finite())
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.zip(o, f64::min)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.zip(o, f64::max)
    }
    #[inline(always)]
    fn select_lt(self, edge: f64, below: Self, above: Self) -> Self {
        let mut r = above.0;
        for ((r, x), b) in r.iter_mut().zip(self.0).zip(below.0) {
            if x < edge {
                *r = b;
            }
        }
        Lanes(r)
    }
}

/// The libm `sin_cos` of the lanes beyond [`POLY_LIMIT`], out of line (a call inside a
/// vector kernel's loop makes the compiler spill its lanes around it).
#[cold]
#[inline(never)]
fn libm_lanes<const W: usize>(x: &[f64; W], s: &mut [f64; W], c: &mut [f64; W]) {
    for ((x, s), c) in x.iter().zip(s.iter_mut()).zip(c.iter_mut()) {
        if x.abs() > POLY_LIMIT {
            (*s, *c) = x.sin_cos();
        }
    }
}

impl<const W: usize> Lanes<W> {
    /// Lane `l` is `f(l)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Lanes(std::array::from_fn(f))
    }
}

/// `(sin x, cos x)` by [`poly_sin_cos`] (without FMA: [`poly_sin_cos_unfused`]) within its
/// range, else libm.
#[inline(always)]
pub fn fast_sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= POLY_LIMIT {
        if crate::lanes::simd::fused() {
            poly_sin_cos(x)
        } else {
            poly_sin_cos_unfused(x)
        }
    } else {
        x.sin_cos()
    }
}

/// Largest |x| for which [`poly_sin_cos`] is used: its three-part reduction by pi/2 is exact
/// while the quadrant count times the 24-bit first part stays below 2^53.
pub const POLY_LIMIT: f64 = 1.0e6;

/// `(sin x, cos x)` without branches: quadrant reduction by pi/2 in three parts (Cody and
/// Waite), then Cephes' minimax polynomials on [-pi/4, pi/4] (S. L. Moshier, Cephes Math
/// Library, sin.c). Accurate to about one ulp for |x| <= [`POLY_LIMIT`]. Fused multiply-adds
/// (hardware FMA in the dispatched kernels); see [`poly_sin_cos_unfused`] for CPUs without.
#[inline(always)]
pub fn poly_sin_cos(x: f64) -> (f64, f64) {
    poly_sin_cos_with::<true>(x)
}

/// [`poly_sin_cos`] with separate multiplies and adds (for CPUs without FMA, where a fused
/// multiply-add is a libm call): the same reduction and polynomials, each product rounded.
/// The reduction stays exact, as Cephes designed it for such machines (the parts of pi/2 have
/// few enough bits that `q * P1` and `q * P2` are exact); about one ulp, like the fused form.
#[inline(always)]
pub fn poly_sin_cos_unfused(x: f64) -> (f64, f64) {
    poly_sin_cos_with::<false>(x)
}

/// `a * b + c`, fused (one rounding) or not.
#[inline(always)]
fn madd<const FUSED: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FUSED {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

#[inline(always)]
#[allow(clippy::excessive_precision)] // the constants as Cephes publishes them
fn poly_sin_cos_with<const FUSED: bool>(x: f64) -> (f64, f64) {
    // pi/2 split so that q * P1 and q * P2 are exact for the q in range.
    const P1: f64 = 1.570_796_251_296_997_070_31;
    const P2: f64 = 7.549_789_415_861_596_353_36e-8;
    const P3: f64 = 5.390_302_858_158_119_052_90e-15;
    const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
    // Adding 1.5 * 2^52 rounds to an integer and leaves it in the low mantissa bits.
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    let qm = x * TWO_OVER_PI + MAGIC;
    let quadrant = qm.to_bits();
    let q = qm - MAGIC;
    // Fused multiply-adds: one rounding each, and hardware FMA in the dispatched AVX2 and
    // AVX-512 kernels (the baseline build computes the same bits in software).
    let r = madd::<FUSED>(-q, P3, madd::<FUSED>(-q, P2, madd::<FUSED>(-q, P1, x)));
    let z = r * r;
    let horner = |c: &[f64]| c.iter().fold(0.0f64, |acc, &ci| madd::<FUSED>(acc, z, ci));
    const SIN: [f64; 6] = [
        1.589_623_015_765_465_680_60e-10,
        -2.505_074_776_285_780_728_66e-8,
        2.755_731_362_138_572_452_13e-6,
        -1.984_126_982_958_953_859_96e-4,
        8.333_333_333_322_118_588_78e-3,
        -1.666_666_666_666_663_072_95e-1,
    ];
    const COS: [f64; 6] = [
        -1.135_853_652_138_768_173_00e-11,
        2.087_570_084_197_473_167_78e-9,
        -2.755_731_417_929_673_881_12e-7,
        2.480_158_728_885_170_453_48e-5,
        -1.388_888_888_887_305_641_16e-3,
        4.166_666_666_666_659_292_18e-2,
    ];
    let sin_r = madd::<FUSED>(r * z, horner(&SIN), r);
    let cos_r = madd::<FUSED>(z * z, horner(&COS), madd::<FUSED>(-0.5, z, 1.0));
    // Quadrant k = q mod 4: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s).
    let swap = quadrant & 1 == 1;
    let (s, c) = if swap { (cos_r, sin_r) } else { (sin_r, cos_r) };
    let sin_sign = f64::from_bits(((quadrant >> 1) & 1) << 63);
    let cos_sign = f64::from_bits((((quadrant + 1) >> 1) & 1) << 63);
    (
        f64::from_bits(s.to_bits() ^ sin_sign.to_bits()),
        f64::from_bits(c.to_bits() ^ cos_sign.to_bits()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_sin_cos_matches_libm() {
        let mut worst: f64 = 0.0;
        let mut x = -POLY_LIMIT;
        // Dense near zero and the quadrant edges, sparse far out.
        let mut args: Vec<f64> = (-20000..=20000).map(|i| i as f64 * 1e-3).collect();
        while x < POLY_LIMIT {
            args.push(x);
            x += 97.123_456;
        }
        args.extend([
            0.0,
            -0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            1e-300,
        ]);
        let mut unfused: f64 = 0.0;
        for a in args {
            let (s, c) = poly_sin_cos(a);
            let (s0, c0) = a.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            let (s, c) = poly_sin_cos_unfused(a);
            unfused = unfused.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst < 4.0 * f64::EPSILON, "{worst:e}");
        assert!(unfused < 4.0 * f64::EPSILON, "{unfused:e}");
    }

    #[test]
    fn lanes_beyond_the_limit_use_libm() {
        let x = Lanes([1e7, 0.5, -3e9, 2.0]);
        let (s, c) = x.sin_cos();
        for i in 0..4 {
            let (s0, c0) = x.0[i].sin_cos();
            assert!(
                (s.0[i] - s0).abs() < 4.0 * f64::EPSILON
                    && (c.0[i] - c0).abs() < 4.0 * f64::EPSILON
            );
        }
    }
}
