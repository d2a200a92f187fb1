//! Tests of the loads on the platform over a batch: against single samples, their terms, their
//! reductions against the series, and an overflow flagged.

use super::tests::{batch, owned};
use super::*;
use crate::algorithm::inverse::Trig;

/// Torques and loads of a batch (with the platform frame's terms of both when asked).
fn run_loads(b: &Batch<'_>, frame: Frame, terms: bool) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let len = b.motion.samples();
    let (mut m1, mut m2) = (vec![0.0; len], vec![0.0; len]);
    let mut loads = vec![vec![0.0; len]; 4];
    let mut parts = vec![vec![0.0; len]; 4 * TERM_NAMES.len()];
    let out = InverseOut {
        m1: &mut m1,
        m2: &mut m2,
        terms: None,
    };
    let lo = LoadsOut {
        loads: loads.iter_mut().map(|p| p.as_mut_slice()).collect(),
        terms: terms.then(|| parts.iter_mut().map(|p| p.as_mut_slice()).collect()),
    };
    inverse_dynamics_with_loads(b, frame, out, lo).unwrap();
    (vec![m1, m2], [loads, parts].concat())
}

#[test]
fn loads_of_a_batch_equal_single_samples_and_their_terms_add_up() {
    use crate::algorithm::loads::{self, Bodies};
    let o = owned(70, 90);
    let mut b = batch(&o);
    b.arm.payload = Some(&[0.4]);
    b.platform.inertia = Some(&[2.0]);
    b.platform.spin_duration = Some(&[0.5]);
    let (m, inertial_loads) = run_loads(&b, Frame::Inertial, false);
    let (mp, platform_loads) = run_loads(&b, Frame::Platform, true);
    let nt = o.t.len();
    let len = b.motion.samples();
    for i in 0..len {
        // The loads do not change the torques; Mz = -M1 to rounding.
        assert!((m[0][i] - mp[0][i]).abs() < 1e-12 * m[0][i].abs().max(1.0));
        assert!((inertial_loads[2][i] + m[0][i]).abs() < 1e-12 * m[0][i].abs().max(1.0));
        for q in 0..4 {
            let (a, p) = (inertial_loads[q][i], platform_loads[q][i]);
            assert!((a - p).abs() < 1e-12 * a.abs().max(1.0), "{q} {i}: {a} {p}");
            let sum: f64 = (0..TERM_NAMES.len())
                .map(|k| platform_loads[4 + 4 * k + q][i])
                .sum();
            assert!(
                (sum - p).abs() < 1e-12 * p.abs().max(1.0),
                "{q} {i}: {sum} {p}"
            );
        }
    }
    for i in (0..len).step_by(53) {
        let (d, j) = (i / nt, i % nt);
        let (arm, pl) = (b.arm.get(d), b.platform.get(d));
        let x = b
            .motion
            .lanes::<1>(d, j, j + 1, crate::batch::motion::Pre::None)
            .1;
        let x = x.lane(0);
        let one = loads::inertial(
            &Bodies::of(&arm),
            &pl.state_at(o.t[j]),
            pl.inertia,
            &x,
            &Trig::new(x.phi1, x.phi2),
            [0.0; 3],
        );
        for (q, v) in [one.fx, one.fy, one.mz, one.m0].iter().enumerate() {
            let got = inertial_loads[q][i];
            assert!(
                (got - v).abs() < 1e-12 * v.abs().max(1.0),
                "{q} {i}: {got} {v}"
            );
        }
    }
}

/// The reductions and the loads' reductions of every design of `b` (nine and five buffers of
/// `n` values).
pub(super) fn reductions_with_loads(b: &Batch<'_>, frame: Frame) -> ([Vec<f64>; 9], [Vec<f64>; 5]) {
    let n = b.motion.n;
    let mut red: [Vec<f64>; 9] = std::array::from_fn(|_| vec![0.0; n]);
    let mut lr: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; n]);
    let out = red.each_mut().map(|v| v.as_mut_slice());
    reduce::reduce_inverse_with_loads(b, frame, out, lr.each_mut().map(|v| v.as_mut_slice()))
        .unwrap();
    (red, lr)
}

/// The trapezoid rule of `f(j)` over the times `t`: the reductions' integrals restated.
pub(super) fn trapezoid(t: &[f64], f: &dyn Fn(usize) -> f64) -> f64 {
    (1..t.len())
        .map(|j| 0.5 * (t[j] - t[j - 1]) * (f(j) + f(j - 1)))
        .sum()
}

/// Asserts that the reductions of design `d` (`got[i][d]`) are `want` to rounding.
pub(super) fn assert_reductions(got: &[Vec<f64>], d: usize, want: &[f64]) {
    for (i, w) in want.iter().enumerate() {
        assert!(
            (got[i][d] - w).abs() <= 1e-12 * w.abs().max(1.0),
            "{i} {d}: {} {w}",
            got[i][d]
        );
    }
}

#[test]
#[allow(clippy::needless_range_loop)]
fn load_reductions_match_the_series() {
    let o = owned(21, 77);
    let mut b = batch(&o);
    b.platform.inertia = Some(&[1.5]);
    let (_, l) = run_loads(&b, Frame::Inertial, false);
    let n = b.motion.n;
    let (_, lr) = reductions_with_loads(&b, Frame::Platform);
    let t = &o.t;
    let nt = t.len();
    for d in 0..n {
        let row = |q: usize| &l[q][d * nt..(d + 1) * nt];
        let trap = |f: &dyn Fn(usize) -> f64| trapezoid(t, f);
        let max = |f: &dyn Fn(usize) -> f64| (0..nt).fold(0.0f64, |a, j| a.max(f(j).abs()));
        let (fx, fy, mz, m0) = (row(0), row(1), row(2), row(3));
        let span = t[nt - 1] - t[0];
        let want = [
            max(&|j| fx[j].hypot(fy[j])),
            max(&|j| mz[j]),
            max(&|j| m0[j]),
            (trap(&|j| m0[j] * m0[j]) / span).sqrt(),
            trap(&|j| m0[j]),
        ];
        assert_reductions(&lr, d, &want);
    }
}

#[test]
fn overflowing_loads_are_flagged_nonfinite() {
    // inertia 1e308 with W' = 0.1: M0 ~ 1e307 is finite, its square in M0_rms is not, while the
    // motor torques stay finite. The design must be flagged (and the modest one not).
    let o = owned(2, 31);
    let mut b = batch(&o);
    let inertia: Vec<f64> = vec![1.5, 1e308];
    b.platform.inertia = Some(&inertia);
    let (red, lr) = reductions_with_loads(&b, Frame::Inertial);
    assert!(red[0].iter().all(|v| v.is_finite()), "{:?}", red[0]);
    assert_eq!(red[8], vec![0.0, 1.0], "M0_rms {:?}", lr[3]);
    assert!(lr[3][1].is_infinite() && lr[3][0].is_finite());
}
