//! The derivatives with respect to explicit joint states (docs/theory.md §18) against central
//! differences of the values; the Python suite checks them against SymPy to 1e-11.

use super::derivatives::inverse_derivatives;
use super::derivatives::params::{Param, STATE_PARAMS};
use super::derivatives::tests::assert_central_difference;
use super::{
    inverse_dynamics, ArmColumns, Batch, CycloidalColumns, Frame, InverseOut, MotionBatch,
    MotionColumns, PlatformColumns, StateColumns,
};

/// Six state columns over `t` (no law's: each entry its own function of time).
fn states(t: &[f64]) -> Vec<Vec<f64>> {
    let f: [fn(f64) -> f64; 6] = [
        |t| 0.3 + 0.8 * (1.3 * t).sin(),
        |t| -0.5 + 1.1 * (0.7 * t).cos(),
        |t| 1.04 * (1.3 * t).cos() - 0.2,
        |t| -0.77 * (0.7 * t).sin() + 0.4,
        |t| -1.352 * (1.3 * t).sin() + 0.9,
        |t| -0.539 * (0.7 * t).cos() - 1.3,
    ];
    f.iter()
        .map(|g| t.iter().map(|&x| g(x)).collect())
        .collect()
}

/// A platform with every term (rate, acceleration, offset, field).
fn general_platform() -> PlatformColumns<'static> {
    PlatformColumns {
        omega_dot: &[-0.2],
        ..PlatformColumns::uniform(&[0.7], &[1.3], &[0.4], &[-9.81])
    }
}

/// One design moving along the explicit joint states `x` (six columns) at the times `t`.
fn explicit<'a>(x: &'a [Vec<f64>], t: &'a [f64]) -> MotionBatch<'a> {
    MotionBatch {
        n: 1,
        motion: MotionColumns::States(StateColumns {
            phi1: &x[0],
            phi2: &x[1],
            dphi1: &x[2],
            dphi2: &x[3],
            ddphi1: &x[4],
            ddphi2: &x[5],
        }),
        t,
    }
}

/// The torques (M1 then M2) and, with `wrt`, their derivatives, on a platform with every
/// term (rate, acceleration, offset, field).
fn run(x: &[Vec<f64>], t: &[f64], frame: Frame, wrt: &[Param]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let z = [0.3];
    let batch = Batch {
        arm: ArmColumns {
            payload: Some(&z),
            ..ArmColumns::homogeneous(&[1.1], &[0.8], &[2.0], &[0.9])
        },
        platform: general_platform(),
        motion: explicit(x, t),
    };
    let (mut m1, mut m2) = (vec![0.0; t.len()], vec![0.0; t.len()]);
    let out = InverseOut {
        m1: &mut m1,
        m2: &mut m2,
        terms: None,
    };
    inverse_dynamics(&batch, frame, out).unwrap();
    let mut d = vec![vec![0.0; t.len()]; 2 * wrt.len()];
    let bufs = d.iter_mut().map(|b| &mut b[..]).collect();
    inverse_derivatives(&batch, frame, wrt, false, bufs).unwrap();
    m1.extend(m2);
    (m1, d)
}

#[test]
fn state_derivatives_match_central_differences() {
    let t: Vec<f64> = (0..9).map(|j| 0.27 * j as f64).collect();
    let x = states(&t);
    for frame in [Frame::Inertial, Frame::Platform] {
        let (_, d) = run(&x, &t, frame, &STATE_PARAMS);
        for (k, p) in STATE_PARAMS.iter().enumerate() {
            let h = 1e-6;
            let at = |s: f64| {
                let mut y = x.clone();
                y[k].iter_mut().for_each(|v| *v += s * h);
                run(&y, &t, frame, &[]).0
            };
            assert_central_difference(*p, frame, &t, &d[2 * k..2 * k + 2], h, at);
        }
    }
}

#[test]
fn a_law_has_no_state_entries() {
    let (a1, a2, w0, t) = ([0.8], [1.2], [2.0], [0.0, 1.0]);
    let z = [0.0];
    let batch = Batch {
        arm: ArmColumns::homogeneous(&[1.0], &[1.0], &[1.0], &[1.0]),
        platform: PlatformColumns::uniform(&z, &z, &z, &z),
        motion: MotionBatch {
            n: 1,
            motion: MotionColumns::Cycloidal(CycloidalColumns::from_zero(&a1, &a2, &w0)),
            t: &t,
        },
    };
    for p in STATE_PARAMS {
        let mut b = [vec![0.0; 2], vec![0.0; 2]];
        let bufs = b.iter_mut().map(|b| &mut b[..]).collect();
        let e = inverse_derivatives(&batch, Frame::Inertial, &[p], false, bufs).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("{} = NaN", p.name())) && msg.contains("explicit joint"),
            "{msg}"
        );
    }
}

/// The motor-side torques (tau1 then tau2) of the states `x` with drives `fields` (by joint,
/// the five differentiable fields of `DRIVE_FIELDS`) and, with `wrt`, their derivatives.
fn run_drives(
    x: &[Vec<f64>],
    t: &[f64],
    fields: &[[f64; 5]; 2],
    wrt: &[Param],
) -> (Vec<f64>, Vec<Vec<f64>>) {
    use super::drives::{inverse_dynamics_with_drives_until, DriveOut};
    use super::DriveColumns;
    let cols: Vec<Vec<[f64; 1]>> = fields
        .iter()
        .map(|f| f.iter().map(|v| [*v]).collect())
        .collect();
    let mut drives = DriveColumns::default();
    for (j, joint) in cols.iter().enumerate() {
        for (k, c) in joint.iter().enumerate() {
            drives.fields[j][k] = Some(&c[..]);
        }
    }
    let batch = Batch {
        arm: ArmColumns::homogeneous(&[1.1], &[0.8], &[2.0], &[0.9]),
        platform: general_platform(),
        motion: explicit(x, t),
    };
    let len = t.len();
    let mut v: Vec<Vec<f64>> = (0..6).map(|_| vec![0.0; len]).collect();
    let [m1, m2, tau1, tau2, w1, w2] = &mut v[..] else {
        unreachable!("six buffers")
    };
    let out = InverseOut {
        m1,
        m2,
        terms: None,
    };
    let dout = DriveOut { tau1, tau2, w1, w2 };
    let never = &crate::error::NEVER;
    inverse_dynamics_with_drives_until(
        &batch,
        Frame::Inertial,
        out,
        None,
        Some((&drives, dout)),
        never,
    )
    .unwrap();
    let mut d = vec![vec![0.0; len]; 4 * wrt.len()];
    let bufs = d.iter_mut().map(|b| &mut b[..]).collect();
    super::derivatives::inverse_derivatives_with_drives_until(
        &batch,
        Some(&drives),
        Frame::Inertial,
        wrt,
        false,
        bufs,
        never,
    )
    .unwrap();
    let mut tau = v[2].clone();
    tau.extend(&v[3]);
    (tau, d)
}

#[test]
fn motor_torque_derivatives_match_central_differences() {
    let t: Vec<f64> = (0..7).map(|j| 0.3 + 0.27 * j as f64).collect();
    let x = states(&t);
    // gear, rotor inertia, viscous, Coulomb, efficiency of each joint.
    let fields = [[50.0, 2e-4, 0.01, 0.05, 0.8], [30.0, 1e-4, 0.02, 0.03, 0.7]];
    let wrt = [
        Param::Gear1,
        Param::RotorInertia2,
        Param::Viscous1,
        Param::Coulomb2,
        Param::Efficiency1,
        Param::Efficiency2,
        Param::Ddphi1,
        Param::Dphi2,
    ];
    let (tau, d) = run_drives(&x, &t, &fields, &wrt);
    for (k, p) in wrt.iter().enumerate() {
        let at = |s: f64| {
            let (mut y, mut f) = (x.clone(), fields);
            match k {
                0 => f[0][0] += s,
                1 => f[1][1] += s * 1e-4,
                2 => f[0][2] += s,
                3 => f[1][3] += s,
                4 => f[0][4] += s,
                5 => f[1][4] += s,
                6 => y[4].iter_mut().for_each(|v| *v += s),
                _ => y[3].iter_mut().for_each(|v| *v += s),
            }
            run_drives(&y, &t, &f, &[]).0
        };
        let h = 1e-6;
        let (up, down) = (at(h), at(-h));
        let unit = if k == 1 { 1e-4 } else { 1.0 };
        for j in 0..t.len() {
            for o in 0..2 {
                let fd = (up[o * t.len() + j] - down[o * t.len() + j]) / (2.0 * h * unit);
                // Buffers per direction: M1, M2, tau1, tau2.
                let exact = d[4 * k + 2 + o][j];
                assert!(
                    (fd - exact).abs() <= 1e-6 * exact.abs().max(1.0),
                    "{} t={} tau{}: {fd} vs {exact} (value {})",
                    p.name(),
                    t[j],
                    o + 1,
                    tau[o * t.len() + j]
                );
            }
        }
    }
}
