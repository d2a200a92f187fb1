//! Tests of the batch simulation: accelerations against inverse dynamics, computed-torque
//! tracking, sampled-torque interpolation, the drivers (budget, cancel, extreme designs).

use super::lanes::{LaneSource, LaneSystem, PlatformLanes};
use super::scalar::{central_field_forces, Source};
use super::*;
use crate::algorithm::accelerations::{accelerations, accelerations_trig};
use crate::algorithm::integrate::{Ode, Tolerances};
use crate::algorithm::inverse::{inertial, Trig};
use crate::algorithm::torque::{interpolate, Gains};
use crate::columns::{ArmColumns, FreeColumns, PlatformColumns};
use crate::lanes::real::{Lanes, Real};
use crate::model::{Arm, Cycloidal, Law, Platform, State};

#[test]
fn accelerations_invert_the_inverse_dynamics() {
    let arm = Arm {
        l1: 1.1,
        l2: 0.7,
        m1: 1.5,
        m2: 0.8,
        c1: 0.4,
        c2: 0.3,
        j1: 0.1,
        j2: 0.02,
        payload: 0.3,
    };
    let k = arm.coeffs();
    let p = Platform {
        omega: 1.3,
        omega_dot: 0.2,
        radius: 2.0,
        gx: 0.5,
        gy: -9.81,
        spin_duration: 0.0,
        central_mu: 0.0,
        inertia: 0.0,
    }
    .state_at(0.7);
    for i in 0..40 {
        let x = i as f64;
        let s = State {
            phi1: (0.3 * x).sin() * 3.0,
            phi2: (0.8 * x).cos() * 3.0,
            dphi1: (1.1 * x).cos() * 2.0,
            dphi2: (0.5 * x).sin() * 4.0,
            ddphi1: (1.7 * x).sin() * 20.0,
            ddphi2: (2.3 * x).cos() * 20.0,
        };
        let m = inertial(&k, &p, &s, &Trig::new(s.phi1, s.phi2));
        let a = accelerations(&k, &p, [s.phi1, s.phi2], [s.dphi1, s.dphi2], m);
        assert!(
            (a[0] - s.ddphi1).abs() < 1e-11 && (a[1] - s.ddphi2).abs() < 1e-11,
            "{a:?}"
        );
    }
}

#[test]
fn computed_torque_with_the_exact_model_imposes_the_commanded_acceleration() {
    // M(phi) phi'' + h = Mhat a + hhat with Mhat = M, hhat = h: phi'' = a, in the scalar
    // source (with a central field) and in the lanes alike.
    let arm = Arm::homogeneous(1.0, 0.8, 2.0, 1.0);
    let k = arm.coeffs();
    let p = Platform {
        omega: 1.2,
        omega_dot: 0.3,
        radius: 3.0,
        gx: -5.0,
        gy: 1.0,
        spin_duration: 0.0,
        central_mu: 50.0,
        inertia: 0.0,
    };
    let law = Cycloidal {
        a1: 1.0,
        a2: 2.0,
        omega0: std::f64::consts::TAU,
        phi10: 0.0,
        phi20: 0.0,
    };
    let (kp, kd) = (100.0, 7.0);
    for i in 0..20 {
        let x = i as f64;
        let t = 0.05 * x;
        let y = [
            (0.3 * x).sin(),
            (0.7 * x).cos(),
            (1.1 * x).cos(),
            (0.5 * x).sin(),
            0.0,
        ];
        let r = law.state(t);
        let want = [
            r.ddphi1 + kd * (r.dphi1 - y[2]) + kp * (r.phi1 - y[0]),
            r.ddphi2 + kd * (r.dphi2 - y[3]) + kp * (r.phi2 - y[1]),
        ];
        let tr = Trig::fast(y[0], y[1]);
        let m = Source::Tracking(
            Law::Cycloidal(law),
            arm,
            p,
            Gains {
                kp,
                kd,
                feedforward: true,
            },
        )
        .torque(t, &y, &tr);
        let central = central_field_forces(&arm, &p, y[0], y[1]);
        let ps = p.state_at(t);
        let a = accelerations_trig(&k, &ps, &tr, [y[0], y[1]], [y[2], y[3]], m, central);
        assert!((a[0] - want[0]).abs() < 1e-11 && (a[1] - want[1]).abs() < 1e-11);
        // The lanes (uniform field: no gradient there).
        let uniform = Platform {
            central_mu: 0.0,
            inertia: 0.0,
            ..p
        };
        let lanes = LaneSystem::<1> {
            k: k.splat(),
            platforms: PlatformLanes::gather(&[uniform]),
            source: LaneSource::Law {
                laws: [Law::Cycloidal(law)],
                plan_k: k.splat(),
                plan_p: PlatformLanes::gather(&[uniform]),
                gains: Some(Gains {
                    kp: Lanes::splat(kp),
                    kd: Lanes::splat(kd),
                    feedforward: true,
                }),
            },
        };
        let dy = lanes.rhs(t, &y.map(Lanes::splat));
        assert!((dy[2].0[0] - want[0]).abs() < 1e-11 && (dy[3].0[0] - want[1]).abs() < 1e-11);
    }
}

#[test]
fn interpolation_is_exact_on_lines_and_cubics_hold_outside() {
    let ts = [0.0, 0.5, 1.5, 2.0];
    let ys = [1.0, 2.0, 4.0, 5.0]; // the line 1 + 2 t
    for cubic in [false, true] {
        for &t in &[0.1, 0.7, 1.2, 1.9] {
            assert!((interpolate(&ts, &ys, t, cubic) - (1.0 + 2.0 * t)).abs() < 1e-14);
        }
        assert_eq!(interpolate(&ts, &ys, -1.0, cubic), 1.0);
        assert_eq!(interpolate(&ts, &ys, 3.0, cubic), 5.0);
    }
}

fn free_batch<'a>(omega: &'a [f64], t: &'a [f64]) -> SimBatch<'a> {
    SimBatch {
        n: omega.len(),
        arm: ArmColumns::homogeneous(&[1.0], &[0.8], &[1.0], &[0.5]),
        platform: PlatformColumns::uniform(omega, &[0.5], &[0.0], &[-9.81]),
        torque: TorqueColumns::Zero,
        q0: [&[0.3], &[1.0]],
        dq0: [&[0.0], &[0.0]],
        t,
        free: None,
        drives: None,
    }
}

fn sim(b: &SimBatch<'_>, method: Method, stop: &Stop) -> Result<Vec<Stats>> {
    let len = b.n * b.t.len();
    let mut series: Vec<Vec<f64>> = (0..6).map(|_| vec![0.0; len]).collect();
    let mut it = series.iter_mut();
    let series = std::array::from_fn(|_| it.next().unwrap().as_mut_slice());
    simulate_until(
        b,
        method,
        SimOut {
            series,
            platform: None,
        },
        stop,
    )
}

#[test]
fn drivers_budget_cancel_and_name_extreme_designs() {
    let t: Vec<f64> = (0..11).map(|j| j as f64 / 10.0).collect();
    let omega = [1.0, 2.0, 1e200, 0.5];
    let rk4 = |step, max_steps| Method::Rk4 { step, max_steps };
    // Design 2 spins at 1e200 rad/s: both integrators fail on it, naming the rate.
    for method in [rk4(None, 1000), Method::Dopri5(Tolerances::default())] {
        match sim(&free_batch(&omega, &t), method, &NEVER).unwrap_err() {
            Error::Integration { index, reason, .. } => {
                assert_eq!(index, 2);
                assert!(reason.contains("omega = 1e200"), "{reason}");
            }
            e => panic!("{e}"),
        }
    }
    // 10 intervals of 0.1 with step 1e-3: 1000 steps per design, within a budget of 1000.
    let ok = [1.0, 2.0];
    let stats = sim(&free_batch(&ok, &t), rk4(Some(1e-3), 1000), &NEVER).unwrap();
    assert!(stats.iter().all(|s| s.accepted == 1000), "{stats:?}");
    let e = sim(&free_batch(&ok, &t), rk4(Some(1e-3), 999), &NEVER).unwrap_err();
    assert!(e.to_string().contains("max_steps = 999"), "{e}");
    // A raised flag stops both paths.
    let stop = Stop::new();
    stop.raise();
    for method in [
        rk4(Some(1e-9), u64::MAX),
        Method::Dopri5(Tolerances::default()),
    ] {
        let e = sim(&free_batch(&ok, &t), method, &stop).unwrap_err();
        assert_eq!(e, Error::Cancelled);
    }
}

/// A free platform of inertia 1.5 at `radius` from O, starting at 0.8 rad/s, with a sampled
/// motor torque (constant) and no field: the total momentum about the axis is constant and the
/// energy changes by the motors' work.
#[test]
fn a_free_platform_conserves_momentum_and_balances_energy() {
    use crate::algorithm::free::FreeModel;
    let t: Vec<f64> = (0..=50).map(|i| 0.1 * i as f64).collect();
    for radius in [0.0, 0.7] {
        let mut b = free_batch(&[0.8], &t);
        let r = [radius];
        b.platform = PlatformColumns {
            inertia: Some(&[1.5]),
            ..PlatformColumns::uniform(&[0.8], &r, &[0.0], &[0.0])
        };
        b.torque = TorqueColumns::Sampled {
            t: &[0.0, 10.0],
            m1: &[0.4, 0.4],
            m2: &[-0.1, -0.1],
            cubic: false,
        };
        b.free = Some(FreeColumns::default());
        let len = t.len();
        let mut bufs: Vec<Vec<f64>> = (0..8).map(|_| vec![0.0; len]).collect();
        let (series, platform) = bufs.split_at_mut(6);
        let mut it = series.iter_mut();
        let series = std::array::from_fn(|_| it.next().unwrap().as_mut_slice());
        let [th, w] = platform else { unreachable!() };
        let tol = Tolerances {
            rtol: 1e-12,
            atol: 1e-12,
            ..Tolerances::default()
        };
        let out = SimOut {
            series,
            platform: Some([th.as_mut_slice(), w.as_mut_slice()]),
        };
        simulate(&b, Method::Dopri5(tol), out).unwrap();
        let model = FreeModel::new(&b.arm.get(0), &b.platform.get(0));
        let l: Vec<f64> = (0..len)
            .map(|j| {
                let tr = Trig::new(bufs[0][j], bufs[1][j]);
                model.momentum(&tr, bufs[7][j], [bufs[2][j], bufs[3][j]])
            })
            .collect();
        for (j, lj) in l.iter().enumerate() {
            assert!((lj - l[0]).abs() < 1e-10 * l[0].abs(), "{j}: {lj} {}", l[0]);
            // H - H0 = work, and the work of constant torques is their closed form.
            let work = 0.4 * (bufs[0][j] - bufs[0][0])
                - 0.1 * ((bufs[1][j] - bufs[1][0]) - (bufs[0][j] - bufs[0][0]));
            assert!((bufs[4][j] - bufs[4][0] - work).abs() < 1e-10, "{j}");
            assert!((bufs[5][j] - work).abs() < 1e-10, "{j}");
        }
        assert_eq!(bufs[6][0], 0.0);
        assert_eq!(bufs[7][0], 0.8);
    }
}

#[test]
fn a_free_platform_refuses_a_rate_law_and_no_inertia() {
    let t = [0.0, 1.0];
    let mut b = free_batch(&[0.8], &t);
    b.free = Some(FreeColumns::default());
    let method = Method::Dopri5(Tolerances::default());
    let e = b.validate(&method).unwrap_err().to_string();
    assert!(e.starts_with("inertia = 0"), "{e}");
    b.platform.inertia = Some(&[2.0]);
    b.platform.omega_dot = &[0.1];
    let e = b.validate(&method).unwrap_err().to_string();
    assert!(e.starts_with("omega_dot = 0.1"), "{e}");
    b.platform.omega_dot = &[0.0];
    assert!(b.validate(&method).is_ok());
    b.platform.spin_duration = Some(&[1.0]);
    let e = b.validate(&method).unwrap_err().to_string();
    assert!(e.starts_with("spin_duration = 1"), "{e}");
}

#[test]
fn the_default_adaptive_method_and_output_every() {
    let tol = |rtol| Tolerances {
        rtol,
        ..Tolerances::default()
    };
    let zero = TorqueColumns::Zero;
    assert_eq!(
        Method::adaptive(Tolerances::default(), &zero).name(),
        "dop853"
    );
    assert_eq!(Method::adaptive(tol(1e-8), &zero).name(), "dopri5");
    assert_eq!(Method::adaptive(tol(9.9e-9), &zero).name(), "dop853");
    let sampled = TorqueColumns::Sampled {
        t: &[0.0, 1.0],
        m1: &[0.0, 1.0],
        m2: &[0.0, 1.0],
        cubic: true,
    };
    assert_eq!(Method::adaptive(tol(1e-12), &sampled).name(), "dopri5");
    // Every 5th of 11 times: t = 0, 0.5, 1; the same values as the full run's, bitwise.
    let t: Vec<f64> = (0..11).map(|j| j as f64 / 10.0).collect();
    let b = free_batch(&[1.0, 2.0], &t);
    let rk4 = Method::Rk4 {
        step: Some(1e-3),
        max_steps: 10_000,
    };
    let run = |every: usize| -> Result<(Vec<Vec<f64>>, Vec<Stats>)> {
        let len = 2 * output_times(&t, every).len();
        let mut series: Vec<Vec<f64>> = (0..6).map(|_| vec![0.0; len]).collect();
        let mut it = series.iter_mut();
        let out = SimOut {
            series: std::array::from_fn(|_| it.next().unwrap().as_mut_slice()),
            platform: None,
        };
        let stats = simulate_every(&b, rk4, every, out, &NEVER)?;
        Ok((series, stats))
    };
    let (full, _) = run(1).unwrap();
    let (part, stats) = run(5).unwrap();
    assert!(stats.iter().all(|s| s.accepted == 1000), "{stats:?}");
    for (f, p) in full.iter().zip(&part) {
        for d in 0..2 {
            for (k, j) in [0, 5, 10].iter().enumerate() {
                assert_eq!(p[d * 3 + k].to_bits(), f[d * 11 + j].to_bits());
            }
        }
    }
    let e = run(0).unwrap_err();
    assert!(e.to_string().contains("output_every"), "{e}");
}
