//! Tests of the sweep reductions: against the stored series, NaN propagation and the flag of
//! non-finite samples, and the two times they need.

use super::*;
use crate::batch::load_tests::{assert_reductions, trapezoid};
use crate::batch::{
    ArmColumns, CycloidalColumns, InverseOut, MotionBatch, MotionColumns, PlatformColumns,
};

#[test]
#[allow(clippy::needless_range_loop)] // index-based on purpose: a plain restatement
fn reductions_match_the_series() {
    let m2: Vec<f64> = (0..37).map(|i| 0.5 + 0.1 * i as f64).collect();
    let t: Vec<f64> = (0..101).map(|j| (j as f64 / 100.0).powf(1.3)).collect(); // uneven
    let batch = Batch {
        arm: ArmColumns::homogeneous(&[1.0], &[0.8], &[1.0], &m2),
        platform: PlatformColumns::uniform(&[1.2], &[0.5], &[0.0], &[-9.81]),
        motion: MotionBatch {
            n: m2.len(),
            motion: MotionColumns::Cycloidal(CycloidalColumns::from_zero(
                &[1.0],
                &[2.0],
                &[std::f64::consts::TAU],
            )),
            t: &t,
        },
    };
    let n = m2.len();
    let mut red: [Vec<f64>; 9] = std::array::from_fn(|_| vec![0.0; n]);
    reduce_inverse(
        &batch,
        Frame::Inertial,
        red.each_mut().map(|v| v.as_mut_slice()),
    )
    .unwrap();
    let nt = t.len();
    let (mut s1, mut s2) = (vec![0.0; n * nt], vec![0.0; n * nt]);
    crate::batch::inverse_dynamics(
        &batch,
        Frame::Inertial,
        InverseOut {
            m1: &mut s1,
            m2: &mut s2,
            terms: None,
        },
    )
    .unwrap();
    let mut states: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; n * nt]);
    {
        let [a, b, c, d, e, f] = &mut states;
        crate::batch::joint_states(&batch.motion, [a, b, c, d, e, f]).unwrap();
    }
    for b in 0..n {
        let row = b * nt..(b + 1) * nt;
        let (m1, m2) = (&s1[row.clone()], &s2[row.clone()]);
        let (d1, d2) = (&states[2][row.clone()], &states[3][row]);
        let p1: Vec<f64> = (0..nt).map(|j| m1[j] * d1[j]).collect();
        let p2: Vec<f64> = (0..nt).map(|j| m2[j] * (d2[j] - d1[j])).collect();
        let trap = |f: &dyn Fn(usize) -> f64| trapezoid(&t, f);
        let max = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let span = t[nt - 1] - t[0];
        let want = [
            max(m1),
            max(m2),
            (trap(&|j| m1[j] * m1[j]) / span).sqrt(),
            (trap(&|j| m2[j] * m2[j]) / span).sqrt(),
            max(&p1),
            max(&p2),
            trap(&|j| p1[j].abs() + p2[j].abs()),
            trap(&|j| p1[j] + p2[j]),
            0.0,
        ];
        assert_reductions(&red, b, &want);
    }
}

#[test]
fn peaks_propagate_nan_and_flag_non_finite_samples() {
    let z = Lanes::splat(0.0);
    let one = Lanes::splat(1.0);
    let mut lanes = [1.0; W];
    lanes[3] = 5.0;
    // Finite samples: peak 5, not flagged.
    let mut acc = Acc::new();
    acc.push(one, Lanes(lanes), one, one, z);
    let r = acc.finish(1.0);
    assert_eq!((r[0], r[8]), (5.0, 0.0));
    // One NaN sample among larger finite ones: M1_peak is NaN, M2_peak is not.
    let mut nan = lanes;
    nan[9] = f64::NAN;
    acc.push(one, Lanes(nan), Lanes::splat(2.0), one, z);
    let r = acc.finish(1.0);
    assert!(r[0].is_nan(), "{r:?}");
    assert_eq!((r[1], r[8]), (2.0, 1.0));
    // An infinite power (finite torque) is flagged and peaks at infinity.
    let mut acc = Acc::new();
    acc.push(one, one, one, Lanes::splat(f64::INFINITY), z);
    let r = acc.finish(1.0);
    assert_eq!((r[4], r[8]), (f64::INFINITY, 1.0));
}

#[test]
fn reductions_need_two_times() {
    let t = [0.0];
    let batch = Batch {
        arm: ArmColumns::homogeneous(&[1.0], &[0.8], &[1.0], &[1.0]),
        platform: PlatformColumns::uniform(&[1.2], &[0.5], &[0.0], &[-9.81]),
        motion: MotionBatch {
            n: 1,
            motion: MotionColumns::Cycloidal(CycloidalColumns {
                a1: &[1.0],
                a2: &[2.0],
                omega0: &[1.0],
                phi10: None,
                phi20: None,
            }),
            t: &t,
        },
    };
    let mut red: [Vec<f64>; 9] = std::array::from_fn(|_| vec![0.0; 1]);
    let [a, b, c, d, e, f, g, h, k] = &mut red;
    let err = reduce_inverse(&batch, Frame::Inertial, [a, b, c, d, e, f, g, h, k]);
    assert!(matches!(err, Err(Error::Shape { got: 1, .. })), "{err:?}");
}
