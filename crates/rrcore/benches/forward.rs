//! Criterion benches of rrcore's forward dynamics (`cargo bench` from the workspace root, or
//! `cargo bench -p rrcore --bench forward`).
//!
//! All run on one thread (a one-thread rayon pool where the core is parallel), so the figures
//! are per core and comparable with the peers of `benches/peers.py`:
//!
//! * `forward/accelerations/{fixed,rotating,station,general}`: `phi''` from the 2x2 system
//!   `[[A11, A12 c], [A12 c, A22]] phi'' = Q - bias` for 10^5 states per iteration;
//! * `forward/rk4_step`: one classic RK4 step of the free arm (4 states), 1000 dependent
//!   steps per iteration;
//! * `forward/rk4_batch`: `batch::simulate::simulate` with RK4, 1000 trajectories (different
//!   masses) x 1000 steps (the peer is numpy's batched RK4 in `benches/peers.py`);
//! * `forward/dopri5`, `forward/dop853`: `batch::simulate::simulate` with Dormand–Prince 5(4)
//!   and with DOP853, one 10 s trajectory at rtol = atol = 1e-8, 1001 output times (the peer
//!   is SciPy's `solve_ivp(method="DOP853")`); each prints its right-hand side count once, so
//!   that the time per right-hand side is the bench's time over it;
//! * `lanes/{dop853,dopri5}_{lanes,scalar}_1000`, `lanes/rk4_lanes_1000`: 1000 designs (masses
//!   of AB from 0.5 to 2 kg) x 10 s at rtol = atol = 1e-8 (1001 output times), in the adaptive
//!   lanes (one batch) against the scalar path on the same designs (one batch of one design
//!   each), with RK4's lanes (1000 steps) beside; before them, one interleaved round-robin
//!   of the five (medians of 5) prints the nanoseconds per right-hand side per trajectory.
//!
//! The sweep reductions are benched in `sweep.rs`.

mod common;

use common::one_thread;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rrcore::algorithm::accelerations::accelerations;
use rrcore::algorithm::integrate::{rk4_step, Ode, Tolerances};
use rrcore::algorithm::inverse::Torques;
use rrcore::batch::simulate::{simulate, Method, SimBatch, SimOut, TorqueColumns};
use rrcore::batch::{ArmColumns, PlatformColumns};
use rrcore::model::StationField;
use rrcore::{Arm, Coeffs, Platform};
use std::f64::consts::FRAC_PI_2;
use std::hint::black_box;
use std::time::Duration;

/// Altitude of the station case (m): 400 km, as in the paper (Platform::station's constants).
const ALTITUDE: f64 = 400e3;
/// States per iteration of the accelerations benches.
const STATES: usize = 100_000;

/// The four platform cases of the inverse benches, with the arm each uses.
fn cases() -> [(&'static str, Arm, Platform); 4] {
    let unit = Arm::homogeneous(1.0, 1.0, 1.0, 1.0);
    [
        ("fixed", unit, Platform::default()),
        (
            "rotating",
            unit,
            Platform {
                omega: 1.0,
                ..Platform::default()
            },
        ),
        (
            "station",
            unit,
            Platform::station(ALTITUDE, StationField::Uniform),
        ),
        (
            "general",
            Arm {
                c1: 0.45,
                c2: 0.3,
                j1: 0.1,
                j2: 0.02,
                ..unit
            },
            Platform {
                omega: 0.8,
                omega_dot: 0.1,
                radius: 0.7,
                gx: 0.5,
                gy: -9.81,
                ..Platform::default()
            },
        ),
    ]
}

/// The forward case of `benches/peers.py`: a platform turning at 0.5 rad/s with the hinge at
/// 0.3 m from the axis and gravity in the plane; the arm starts at rest, 0.3 and 0.5 rad from
/// hanging straight down, with no motor torque.
fn forward_platform() -> Platform {
    Platform {
        omega: 0.5,
        radius: 0.3,
        gy: -9.81,
        ..Platform::default()
    }
}
const Q0: [f64; 2] = [-FRAC_PI_2 + 0.3, -FRAC_PI_2 + 0.5];

fn bench_accelerations(c: &mut Criterion) {
    // A deterministic spread of states and torques (no RNG crate needed).
    let states: Vec<([f64; 2], [f64; 2], Torques<f64>)> = (0..STATES)
        .map(|i| {
            let x = i as f64;
            (
                [(0.37 * x).sin() * 3.0, (0.91 * x + 1.0).cos() * 3.0],
                [(1.3 * x).sin() * 2.0, (0.7 * x).cos() * 4.0],
                Torques {
                    m1: (0.11 * x).sin(),
                    m2: (0.23 * x).cos() * 0.5,
                },
            )
        })
        .collect();
    let mut group = c.benchmark_group("forward/accelerations");
    group.throughput(Throughput::Elements(STATES as u64));
    for (name, arm, platform) in cases() {
        let k: Coeffs<f64> = arm.coeffs();
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                let mut acc = [0.0; 2];
                for (j, (phi, dphi, m)) in states.iter().enumerate() {
                    let p = platform.state_at(j as f64 * 1e-5);
                    let a = accelerations(&k, &p, *phi, *dphi, *m);
                    acc[0] += a[0];
                    acc[1] += a[1];
                }
                black_box(acc)
            });
        });
    }
    group.finish();
}

/// The free arm as a 4-state system, for the single-step bench.
struct Free {
    k: Coeffs<f64>,
    platform: Platform,
}

impl Ode<4> for Free {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let zero = Torques { m1: 0.0, m2: 0.0 };
        let p = self.platform.state_at(t);
        let [a1, a2] = accelerations(&self.k, &p, [y[0], y[1]], [y[2], y[3]], zero);
        [y[2], y[3], a1, a2]
    }
}

fn bench_rk4_step(c: &mut Criterion) {
    let steps = 1000;
    let sys = Free {
        k: Arm::homogeneous(1.0, 1.0, 1.0, 1.0).coeffs(),
        platform: forward_platform(),
    };
    let h = 0.01;
    let mut group = c.benchmark_group("forward");
    group.throughput(Throughput::Elements(steps as u64));
    group.bench_function("rk4_step", |b| {
        b.iter(|| {
            let mut y = [Q0[0], Q0[1], 0.0, 0.0];
            for i in 0..steps {
                y = rk4_step(black_box(&sys), i as f64 * h, &y, h);
            }
            black_box(y)
        });
    });
    group.finish();
}

/// Runs `batch::simulate::simulate` on `n` designs (masses of AB from 0.5 to 2 kg) over `t`.
fn run_simulation(
    m2: &[f64],
    t: &[f64],
    method: Method,
    series: &mut [Vec<f64>; 6],
) -> Vec<rrcore::algorithm::integrate::Stats> {
    let p = forward_platform();
    let batch = SimBatch {
        n: m2.len(),
        arm: ArmColumns::homogeneous(&[1.0], &[1.0], &[1.0], m2),
        platform: PlatformColumns {
            omega: &[p.omega],
            omega_dot: &[p.omega_dot],
            radius: &[p.radius],
            gx: &[p.gx],
            gy: &[p.gy],
            spin_duration: None,
            central_mu: None,
            inertia: None,
        },
        torque: TorqueColumns::Zero,
        q0: [&Q0[..1], &Q0[1..]],
        dq0: [&[0.0], &[0.0]],
        t,
        free: None,
        drives: None,
    };
    let [a, b, c, d, e, f] = series;
    let out = SimOut {
        series: [a, b, c, d, e, f],
        platform: None,
    };
    black_box(simulate(black_box(&batch), method, out).expect("a valid simulation"))
}

/// `n` output times from 0 to 10 s.
fn times(n: usize) -> Vec<f64> {
    (0..n).map(|j| 10.0 * j as f64 / (n - 1) as f64).collect()
}

fn bench_simulate(c: &mut Criterion) {
    let pool = one_thread();
    let mut group = c.benchmark_group("forward");
    // One iteration of the batch takes a few hundred ms: give the ten samples room.
    group.measurement_time(Duration::from_secs(5));

    let (designs, steps) = (1000, 1000);
    let m2: Vec<f64> = (0..designs)
        .map(|i| 0.5 + 1.5 * i as f64 / (designs - 1) as f64)
        .collect();
    let t = times(steps + 1);
    let mut series: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; designs * t.len()]);
    group.throughput(Throughput::Elements((designs * steps) as u64));
    group.bench_function("rk4_batch", |b| {
        pool.install(|| {
            b.iter(|| {
                run_simulation(
                    &m2,
                    &t,
                    Method::Rk4 {
                        step: None,
                        max_steps: 1_000_000,
                    },
                    &mut series,
                )
            })
        });
    });

    let tol = Tolerances {
        rtol: 1e-8,
        atol: 1e-8,
        ..Tolerances::default()
    };
    let mut one: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; t.len()]);
    group.throughput(Throughput::Elements(1));
    for (name, method) in [
        ("dopri5", Method::Dopri5(tol)),
        ("dop853", Method::Dop853(tol)),
    ] {
        let s = run_simulation(&[1.0], &t, method, &mut one)[0];
        eprintln!(
            "forward/{name}: {} accepted, {} rejected, {} right-hand sides per trajectory",
            s.accepted, s.rejected, s.evaluations
        );
        group.bench_function(name, |b| {
            pool.install(|| b.iter(|| run_simulation(&[1.0], &t, method, &mut one)));
        });
    }
    group.finish();
}

/// The adaptive lanes against the scalar path on the same 1000 designs, and RK4's lanes.
fn bench_lanes(c: &mut Criterion) {
    let pool = one_thread();
    let designs = 1000;
    let m2: Vec<f64> = (0..designs)
        .map(|i| 0.5 + 1.5 * i as f64 / (designs - 1) as f64)
        .collect();
    let t = times(1001);
    let tol = Tolerances {
        rtol: 1e-8,
        atol: 1e-8,
        ..Tolerances::default()
    };
    let mut series: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; designs * t.len()]);
    let mut one: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; t.len()]);
    let rk4 = Method::Rk4 {
        step: None,
        max_steps: 1_000_000,
    };
    // (name, method, in lanes: one batch of all; otherwise one batch per design).
    let cases = [
        ("dop853_lanes_1000", Method::Dop853(tol), true),
        ("dop853_scalar_1000", Method::Dop853(tol), false),
        ("dopri5_lanes_1000", Method::Dopri5(tol), true),
        ("dopri5_scalar_1000", Method::Dopri5(tol), false),
        ("rk4_lanes_1000", rk4, true),
    ];
    let mut once = |method: Method, lanes: bool| -> u64 {
        let stats = if lanes {
            run_simulation(&m2, &t, method, &mut series)
        } else {
            m2.iter()
                .flat_map(|m| run_simulation(&[*m], &t, method, &mut one))
                .collect()
        };
        stats.iter().map(|s| s.evaluations).sum()
    };
    // Interleaved: each round runs every case once; medians over the rounds.
    let rounds = 5;
    let mut ns: Vec<Vec<f64>> = vec![Vec::new(); cases.len()];
    let mut evals = vec![0u64; cases.len()];
    pool.install(|| {
        for _ in 0..rounds {
            for (i, (_, method, lanes)) in cases.iter().enumerate() {
                let start = std::time::Instant::now();
                evals[i] = once(*method, *lanes);
                ns[i].push(start.elapsed().as_nanos() as f64);
            }
        }
    });
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    eprintln!("lanes: interleaved, medians of {rounds}, one thread, load average {load}");
    for (i, (name, _, _)) in cases.iter().enumerate() {
        ns[i].sort_by(f64::total_cmp);
        let med = ns[i][rounds / 2];
        eprintln!(
            "lanes/{name}: {:.1} ms, {} right-hand sides, {:.2} ns per right-hand side per \
             trajectory",
            med / 1e6,
            evals[i],
            med / evals[i] as f64
        );
    }
    let mut group = c.benchmark_group("lanes");
    group.measurement_time(Duration::from_secs(5));
    group.throughput(Throughput::Elements(designs as u64));
    for (name, method, lanes) in cases {
        group.bench_function(name, |b| pool.install(|| b.iter(|| once(method, lanes))));
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = common::config(2);
    targets = bench_accelerations, bench_rk4_step, bench_simulate, bench_lanes
}
criterion_main!(benches);
