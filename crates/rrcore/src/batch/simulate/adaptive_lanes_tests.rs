//! The adaptive lanes against the scalar path: each design of a batch integrated in lanes is
//! the one-design (scalar) integration bit for bit, whatever its neighbours, the batch size,
//! the order of the designs or the thread count; failures are reported as the scalar path
//! reports them; the Jacobi integral of a torque-free rotating platform is conserved.

use super::ADAPTIVE_LANES as W;
use crate::algorithm::integrate::Tolerances;
use crate::batch::simulate::*;
use crate::columns::{ArmColumns, CycloidalColumns, LawColumns, PointToPointColumns};
use crate::columns::{PlatformColumns, TorqueColumns};
use crate::error::{Error, Stop, NEVER};

/// Per-design parameters of a test batch (every column of length n).
#[derive(Clone)]
struct Designs {
    m2: Vec<f64>,
    omega: Vec<f64>,
    spin: Vec<f64>,
    q1: Vec<f64>,
    dq2: Vec<f64>,
    a1: Vec<f64>,
    omega0: Vec<f64>,
    kp: Vec<f64>,
}

/// The torque source of a test batch.
#[derive(Clone, Copy, Debug)]
enum Src {
    Zero,
    Feedforward,
    Tracking,
    PointToPoint,
}

impl Designs {
    /// `n` designs of mixed masses, platform rates and initial states (design `i` differs
    /// from `i + 1` in every column, so no two lanes step alike).
    fn mixed(n: usize) -> Self {
        let f = |a: f64, b: f64, p: f64| -> Vec<f64> {
            (0..n).map(|i| a + b * ((i as f64 * p).sin())).collect()
        };
        Designs {
            m2: f(1.0, 0.6, 1.3),
            omega: f(0.8, 0.7, 0.7),
            spin: (0..n).map(|i| if i % 3 == 1 { 1.5 } else { 0.0 }).collect(),
            q1: f(0.3, 0.5, 2.1),
            dq2: f(0.0, 2.0, 0.9),
            a1: f(1.0, 0.5, 1.7),
            omega0: f(3.0, 1.0, 0.4),
            kp: f(50.0, 30.0, 1.1),
        }
    }

    /// The designs at `idx`, in that order.
    fn pick(&self, idx: &[usize]) -> Self {
        let p = |v: &Vec<f64>| idx.iter().map(|&i| v[i]).collect();
        Designs {
            m2: p(&self.m2),
            omega: p(&self.omega),
            spin: p(&self.spin),
            q1: p(&self.q1),
            dq2: p(&self.dq2),
            a1: p(&self.a1),
            omega0: p(&self.omega0),
            kp: p(&self.kp),
        }
    }

    fn n(&self) -> usize {
        self.m2.len()
    }
}

/// The outputs of one run: the six series (design-major) and the step counts, or the error.
struct Run {
    series: Vec<Vec<f64>>,
    result: Result<Vec<Stats>>,
}

fn run(d: &Designs, src: Src, t: &[f64], method: Method, stop: &Stop) -> Run {
    let n = d.n();
    let cyc = LawColumns::Cycloidal(CycloidalColumns::from_zero(&d.a1, &[-0.5], &d.omega0));
    let ptp = LawColumns::PointToPoint(PointToPointColumns {
        a1: &d.a1,
        a2: &[0.7],
        duration: &[1.3],
        profile: &[4.0],
        accel_fraction: None,
        phi10: None,
        phi20: None,
    });
    let arm = ArmColumns::homogeneous(&[1.0], &[0.8], &[1.2], &d.m2);
    let platform = PlatformColumns {
        spin_duration: Some(&d.spin),
        ..PlatformColumns::uniform(&d.omega, &[0.4], &[0.3], &[-9.81])
    };
    // The controller's model: a lighter arm on a platform of rate 1 (a model error).
    let plan_arm = ArmColumns::homogeneous(&[1.0], &[0.8], &[1.0], &[1.0]);
    let plan_p = PlatformColumns::uniform(&[1.0], &[0.4], &[0.0], &[-9.81]);
    let torque = match src {
        Src::Zero => TorqueColumns::Zero,
        Src::Feedforward => TorqueColumns::Feedforward {
            law: cyc,
            arm: plan_arm,
            platform: plan_p,
        },
        Src::PointToPoint => TorqueColumns::Feedforward {
            law: ptp,
            arm: plan_arm,
            platform: plan_p,
        },
        Src::Tracking => TorqueColumns::Tracking {
            law: cyc,
            arm: plan_arm,
            platform: plan_p,
            kp: &d.kp,
            kd: &[8.0],
            feedforward: true,
        },
    };
    let batch = SimBatch {
        n,
        arm,
        platform,
        torque,
        q0: [&d.q1, &[1.0]],
        dq0: [&[0.0], &d.dq2],
        t,
        free: None,
        drives: None,
    };
    let mut series: Vec<Vec<f64>> = (0..6).map(|_| vec![0.0; n * t.len()]).collect();
    let mut it = series.iter_mut();
    let out = SimOut {
        series: std::array::from_fn(|_| it.next().unwrap().as_mut_slice()),
        platform: None,
    };
    let result = simulate_until(&batch, method, out, stop);
    Run { series, result }
}

fn times(n: usize, end: f64) -> Vec<f64> {
    (0..n).map(|j| end * j as f64 / (n - 1) as f64).collect()
}

fn tol(rtol: f64, atol: f64) -> Tolerances {
    Tolerances {
        rtol,
        atol,
        ..Tolerances::default()
    }
}

/// Design `i`'s series of a run of `nt` times, as bits.
fn row_bits(r: &Run, i: usize, nt: usize) -> Vec<u64> {
    r.series
        .iter()
        .flat_map(|s| s[i * nt..(i + 1) * nt].iter().map(|v| v.to_bits()))
        .collect()
}

/// Each design of `d` run alone (the scalar path): its series bits and step counts.
fn alone(d: &Designs, src: Src, t: &[f64], method: Method) -> Vec<(Vec<u64>, Stats)> {
    (0..d.n())
        .map(|i| {
            let r = run(&d.pick(&[i]), src, t, method, &NEVER);
            let s = r.result.as_ref().expect("a valid design")[0];
            (row_bits(&r, 0, t.len()), s)
        })
        .collect()
}

fn methods() -> [Method; 2] {
    [
        Method::Dopri5(tol(1e-7, 1e-9)),
        Method::Dop853(tol(1e-10, 1e-12)),
    ]
}

#[test]
fn every_lane_is_the_scalar_path_bit_for_bit() {
    let n = 2 * W + 3;
    let d = Designs::mixed(n);
    // Output times that do not fall on step ends, and more than one per step at the start.
    let t = times(41, 3.0);
    for method in methods() {
        for src in [
            Src::Zero,
            Src::Feedforward,
            Src::Tracking,
            Src::PointToPoint,
        ] {
            let want = alone(&d, src, &t, method);
            let r = run(&d, src, &t, method, &NEVER);
            let stats = r.result.as_ref().expect("a valid batch");
            for (i, (bits, s)) in want.iter().enumerate() {
                assert_eq!(
                    &row_bits(&r, i, t.len()),
                    bits,
                    "{method:?} {src:?} design {i}"
                );
                assert_eq!(&stats[i], s, "{method:?} {src:?} design {i}");
            }
            // The lanes did step differently: different step counts, and different numbers of
            // rejections (so some lanes rejected trials that others accepted).
            let accepted: Vec<u64> = stats.iter().map(|s| s.accepted).collect();
            let rejected: Vec<u64> = stats.iter().map(|s| s.rejected).collect();
            assert!(accepted.iter().any(|&a| a != accepted[0]), "{accepted:?}");
            assert!(rejected.iter().any(|&r| r != rejected[0]), "{rejected:?}");
            assert!(rejected.iter().any(|&r| r > 0), "{rejected:?}");
        }
    }
}

#[test]
fn a_design_does_not_depend_on_the_batch_its_order_or_the_threads() {
    let t = times(21, 2.0);
    let all = Designs::mixed(3 * W + 2 + 64);
    for method in methods() {
        let src = Src::Tracking;
        let want = alone(&all, src, &t, method);
        // Batch sizes around the lane width and beyond one chunk, and a reversed batch.
        for n in [2, W - 1, W, W + 1, 3 * W + 2, 3 * W + 2 + 64] {
            let mut idx: Vec<usize> = (0..n).collect();
            if n % 2 == 1 {
                idx.reverse();
            }
            let r = run(&all.pick(&idx), src, &t, method, &NEVER);
            let stats = r.result.as_ref().expect("a valid batch");
            for (k, &i) in idx.iter().enumerate() {
                assert_eq!(row_bits(&r, k, t.len()), want[i].0, "n = {n}, design {i}");
                assert_eq!(stats[k], want[i].1);
            }
        }
        // One thread and two threads: the same bits.
        let d = all.pick(&(0..3 * W + 2).collect::<Vec<_>>());
        let on = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| run(&d, src, &t, method, &NEVER).series)
        };
        assert_eq!(on(1), on(2));
    }
}

#[test]
fn the_step_budget_and_a_bad_design_fail_as_on_the_scalar_path() {
    let t = times(11, 2.0);
    let d = Designs::mixed(W + 3);
    for method in methods() {
        // A budget some designs exhaust: the error is the lowest such design's, with the time
        // and reason of its scalar run.
        let mut tight = match method {
            Method::Dopri5(t) | Method::Dop853(t) => t,
            _ => unreachable!(),
        };
        let steps: Vec<u64> = alone(&d, Src::Tracking, &t, method)
            .iter()
            .map(|(_, s)| s.accepted + s.rejected)
            .collect();
        let mut sorted = steps.clone();
        sorted.sort();
        tight.max_steps = sorted[sorted.len() / 2];
        let m = match method {
            Method::Dopri5(_) => Method::Dopri5(tight),
            _ => Method::Dop853(tight),
        };
        let first = steps.iter().position(|&s| s > tight.max_steps).unwrap();
        let e = run(&d, Src::Tracking, &t, m, &NEVER).result.unwrap_err();
        let single = run(&d.pick(&[first]), Src::Tracking, &t, m, &NEVER);
        match (e, single.result.unwrap_err()) {
            (
                Error::Integration { index, t, reason },
                Error::Integration {
                    index: 0,
                    t: t0,
                    reason: r0,
                },
            ) => {
                assert_eq!((index, t, &reason), (first, t0, &r0));
                assert!(reason.contains(&format!("max_steps = {}", tight.max_steps)));
            }
            (e, a) => panic!("{e} / {a}"),
        }
        // A design whose platform spins at 1e200 rad/s fails alone, naming its rate; the
        // others' rows are their scalar runs.
        let mut bad = d.clone();
        bad.omega[5] = 1e200;
        let r = run(&bad, Src::Zero, &t, method, &NEVER);
        match r.result.as_ref().unwrap_err() {
            Error::Integration { index, reason, .. } => {
                assert_eq!(*index, 5);
                assert!(reason.contains("omega = 1e200"), "{reason}");
            }
            e => panic!("{e}"),
        }
        let want = alone(&d, Src::Zero, &t, method);
        for (i, (bits, _)) in want.iter().enumerate() {
            if i != 5 {
                assert_eq!(&row_bits(&r, i, t.len()), bits, "design {i}");
            }
        }
        let a = run(&bad.pick(&[5]), Src::Zero, &t, method, &NEVER);
        match (r.result.unwrap_err(), a.result.unwrap_err()) {
            (
                Error::Integration { t, reason, .. },
                Error::Integration {
                    t: t0, reason: r0, ..
                },
            ) => {
                assert_eq!((t, reason), (t0, r0));
            }
            (e, a) => panic!("{e} / {a}"),
        }
        // A raised flag stops the lanes.
        let stop = Stop::new();
        stop.raise();
        let e = run(&d, Src::Zero, &t, method, &stop).result.unwrap_err();
        assert_eq!(e, Error::Cancelled);
    }
}

#[test]
fn the_jacobi_integral_is_conserved_on_a_torque_free_rotating_platform() {
    // No torque, constant rates (no spin-up), field in the plane: H is a first integral.
    let mut d = Designs::mixed(W + 5);
    d.spin.iter_mut().for_each(|s| *s = 0.0);
    let t = times(101, 10.0);
    for method in [
        Method::Dopri5(tol(1e-10, 1e-12)),
        Method::Dop853(tol(1e-10, 1e-12)),
    ] {
        let r = run(&d, Src::Zero, &t, method, &NEVER);
        r.result.as_ref().expect("a valid batch");
        let nt = t.len();
        for i in 0..d.n() {
            let h = &r.series[4][i * nt..(i + 1) * nt];
            let drift = h.iter().map(|v| (v - h[0]).abs()).fold(0.0, f64::max);
            assert!(
                drift < 1e-7 * h[0].abs().max(1.0),
                "{method:?} {i}: {drift:e}"
            );
            // Torque-free: no work.
            assert!(r.series[5][i * nt..(i + 1) * nt].iter().all(|&w| w == 0.0));
        }
    }
}
