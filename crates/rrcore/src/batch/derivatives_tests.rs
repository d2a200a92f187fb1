//! Tests of the derivative pass: the derivatives of the torques and loads against central
//! differences in both frames, and the refusal of a law's parameters on explicit joint states.

use super::params::PARAMS;
use super::*;
use crate::batch::{
    inverse_dynamics, ArmColumns, CycloidalColumns, InverseOut, MotionBatch, PlatformColumns,
};

/// One design's inputs by [`PARAM_NAMES`] (altitude and duration unused here).
fn values() -> Vec<f64> {
    vec![
        1.1, 0.8, 2.0, 0.9, 0.45, 0.35, 0.25, 0.06, 0.3, 0.7, -0.2, 1.3, 0.4, -9.81, 0.9, 5.0, 0.0,
        0.8, -1.4, 2.2, 0.0, 0.3, -0.5,
    ]
}

fn run(v: &[f64], t: &[f64], frame: Frame, wrt: &[Param]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let one = |i: usize| std::slice::from_ref(&v[i]);
    let batch = Batch {
        arm: ArmColumns {
            c1: Some(one(4)),
            c2: Some(one(5)),
            j1: Some(one(6)),
            j2: Some(one(7)),
            payload: Some(one(8)),
            ..ArmColumns::homogeneous(one(0), one(1), one(2), one(3))
        },
        platform: PlatformColumns {
            omega_dot: one(10),
            spin_duration: Some(one(14)),
            inertia: Some(one(15)),
            ..PlatformColumns::uniform(one(9), one(11), one(12), one(13))
        },
        motion: MotionBatch {
            n: 1,
            motion: MotionColumns::Cycloidal(CycloidalColumns {
                phi10: Some(one(21)),
                phi20: Some(one(22)),
                ..CycloidalColumns::from_zero(one(17), one(18), one(19))
            }),
            t,
        },
    };
    let (mut m1, mut m2) = (vec![0.0; t.len()], vec![0.0; t.len()]);
    inverse_dynamics(
        &batch,
        frame,
        InverseOut {
            m1: &mut m1,
            m2: &mut m2,
            terms: None,
        },
    )
    .unwrap();
    let mut d = vec![vec![0.0; t.len()]; 2 * wrt.len()];
    inverse_derivatives(
        &batch,
        frame,
        wrt,
        false,
        d.iter_mut().map(|b| &mut b[..]).collect(),
    )
    .unwrap();
    m1.extend(m2);
    (m1, d)
}

/// Asserts that `d`, the derivatives of M1 and M2 at the times `t` along `p`, match the central
/// difference of the torques (M1 then M2) that `at(s)` gives with `p` moved by `s h`.
pub(in crate::batch) fn assert_central_difference(
    p: Param,
    frame: Frame,
    t: &[f64],
    d: &[Vec<f64>],
    h: f64,
    at: impl Fn(f64) -> Vec<f64>,
) {
    let (up, down) = (at(1.0), at(-1.0));
    for j in 0..t.len() {
        for o in 0..2 {
            let fd = (up[o * t.len() + j] - down[o * t.len() + j]) / (2.0 * h);
            let exact = d[o][j];
            assert!(
                (fd - exact).abs() <= 1e-6 * exact.abs().max(1.0),
                "{} {frame:?} t={} out {o}: {fd} vs {exact}",
                p.name(),
                t[j]
            );
        }
    }
}

/// Every parameter of a cycloidal design against a central difference of the values (the
/// production lane path); the Python suite checks against SymPy to 1e-11.
#[test]
fn derivatives_match_central_differences() {
    let t: Vec<f64> = (0..23).map(|j| 0.13 * j as f64).collect();
    // The parameters of `values()` (the first 23: no states, no drives).
    let wrt: Vec<Param> = PARAMS[..23]
        .iter()
        .copied()
        .filter(|p| !matches!(p, Param::Altitude | Param::Duration))
        .collect();
    for frame in [Frame::Inertial, Frame::Platform] {
        let (_, d) = run(&values(), &t, frame, &wrt);
        for (k, p) in wrt.iter().enumerate() {
            let i = PARAMS.iter().position(|q| q == p).unwrap();
            let h = 1e-6 * values()[i].abs().max(1.0);
            let at = |s: f64| {
                let mut v = values();
                v[i] += s * h;
                run(&v, &t, frame, &[]).0
            };
            assert_central_difference(*p, frame, &t, &d[2 * k..2 * k + 2], h, at);
        }
    }
}

#[test]
fn explicit_states_have_no_law_parameters() {
    let (z, s, t) = ([0.0], [0.0, 0.0], [0.0, 1.0]);
    let batch = Batch {
        arm: ArmColumns::homogeneous(&[1.0], &[1.0], &[1.0], &[1.0]),
        platform: PlatformColumns::uniform(&z, &z, &z, &z),
        motion: MotionBatch {
            n: 1,
            motion: MotionColumns::States(crate::batch::StateColumns {
                phi1: &s,
                phi2: &s,
                dphi1: &s,
                dphi2: &s,
                ddphi1: &s,
                ddphi2: &s,
            }),
            t: &t,
        },
    };
    let mut b = [vec![0.0; 2], vec![0.0; 2]];
    let e = inverse_derivatives(
        &batch,
        Frame::Inertial,
        &[Param::A1],
        false,
        b.iter_mut().map(|b| &mut b[..]).collect(),
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("A1 = NaN"), "{e}");
}
