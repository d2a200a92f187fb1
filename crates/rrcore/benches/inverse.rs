//! Criterion benches of rrcore's inverse dynamics (`cargo bench` from the workspace root, or
//! `cargo bench -p rrcore --bench inverse`).
//!
//! Every bench computes the motor torques of [`SAMPLES`] samples per iteration and reports a
//! throughput in samples (elements) per second. Unless its name says `all_threads`, a bench runs
//! on a rayon pool of one thread, so the figures are per core and comparable with the scalar
//! peers of `benches/peers.py`.
//!
//! * `inverse/{fixed,rotating,station,general}/{inertial,platform}`: one design, the cycloidal
//!   law evaluated at 10^5 times (the law's `sin_cos` is part of the cost, as in the peers);
//! * `inverse/station/platform_terms`: the platform frame with its six contributions written out;
//! * `inverse/station/states`: explicit joint states instead of the law;
//! * `inverse/station/designs`: 100 designs (different masses) x 1000 times;
//! * `inverse/station/inertial_all_threads`: the global pool (all cores), for the scaling ratio.
//!
//! The forward benches (accelerations, an RK4 step, RK4 over a batch, dopri5 over a trajectory)
//! are in `forward.rs`, the sweep reductions in `sweep.rs`.

mod common;

use common::one_thread;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rrcore::batch::{
    inverse_dynamics, ArmColumns, Batch, CycloidalColumns, Frame, InverseOut, MotionBatch,
    MotionColumns, PlatformColumns, StateColumns,
};
use rrcore::model::StationField;
use rrcore::{Cycloidal, Platform};
use std::f64::consts::TAU;
use std::hint::black_box;

/// Samples (designs x times) computed per iteration.
const SAMPLES: usize = 100_000;
/// Altitude of the station case (m): 400 km, as in the paper (Platform::station's constants).
const ALTITUDE: f64 = 400e3;

/// One platform case's columns (each of length 1) and whether its bars are general.
struct Columns {
    omega: [f64; 1],
    omega_dot: [f64; 1],
    radius: [f64; 1],
    gx: [f64; 1],
    gy: [f64; 1],
    general_bars: bool,
}

impl Columns {
    fn new(omega: f64, omega_dot: f64, radius: f64, (gx, gy): (f64, f64), general: bool) -> Self {
        Columns {
            omega: [omega],
            omega_dot: [omega_dot],
            radius: [radius],
            gx: [gx],
            gy: [gy],
            general_bars: general,
        }
    }

    fn platform(&self) -> PlatformColumns<'_> {
        PlatformColumns {
            omega_dot: &self.omega_dot,
            ..PlatformColumns::uniform(&self.omega, &self.radius, &self.gx, &self.gy)
        }
    }
}

/// The station of the paper's section 2.3: orbital rate, uniform field toward the Earth.
fn station() -> Columns {
    let p = Platform::station(ALTITUDE, StationField::Uniform);
    Columns::new(p.omega, 0.0, p.radius, (p.gx, p.gy), false)
}

/// The four platform cases: fixed, rotating, station, and a general one (varying rate, offset
/// hinge, a field in the plane, bars with given centres and inertias).
fn cases() -> [(&'static str, Columns); 4] {
    [
        ("fixed", Columns::new(0.0, 0.0, 0.0, (0.0, 0.0), false)),
        ("rotating", Columns::new(1.0, 0.0, 0.0, (0.0, 0.0), false)),
        ("station", station()),
        ("general", Columns::new(0.8, 0.1, 0.7, (0.5, -9.81), true)),
    ]
}

/// Homogeneous unit bars, or general bars (centres and inertias given).
fn arm<'a>(general: bool, m2: &'a [f64]) -> ArmColumns<'a> {
    ArmColumns {
        c1: general.then_some(&[0.45][..]),
        c2: general.then_some(&[0.3][..]),
        j1: general.then_some(&[0.1][..]),
        j2: general.then_some(&[0.02][..]),
        ..ArmColumns::homogeneous(&[1.0], &[1.0], &[1.0], m2)
    }
}

/// The law of the README's example: A1 = 1, A2 = 2, omega0 = 2 pi (period 1 s).
const LAW: CycloidalColumns<'static> = CycloidalColumns {
    a1: &[1.0],
    a2: &[2.0],
    omega0: &[TAU],
    phi10: None,
    phi20: None,
};

/// `n` times spread over one period of the law.
fn times(n: usize) -> Vec<f64> {
    (0..n).map(|j| j as f64 / (n - 1) as f64).collect()
}

fn run(batch: &Batch<'_>, frame: Frame, m1: &mut [f64], m2: &mut [f64]) {
    let out = InverseOut {
        m1,
        m2,
        terms: None,
    };
    inverse_dynamics(black_box(batch), frame, out).expect("valid batch");
    black_box((&*m1, &*m2));
}

fn bench_cases(c: &mut Criterion) {
    let pool = one_thread();
    let t = times(SAMPLES);
    let (mut m1, mut m2) = (vec![0.0; SAMPLES], vec![0.0; SAMPLES]);
    let mut group = c.benchmark_group("inverse");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    for (name, cols) in cases() {
        let batch = Batch {
            arm: arm(cols.general_bars, &[1.0]),
            platform: cols.platform(),
            motion: MotionBatch {
                n: 1,
                motion: MotionColumns::Cycloidal(LAW),
                t: &t,
            },
        };
        for (frame, label) in [(Frame::Inertial, "inertial"), (Frame::Platform, "platform")] {
            group.bench_function(BenchmarkId::new(name, label), |b| {
                pool.install(|| b.iter(|| run(&batch, frame, &mut m1, &mut m2)));
            });
        }
    }
    group.finish();
}

fn bench_station_variants(c: &mut Criterion) {
    let pool = one_thread();
    let cols = station();
    let t = times(SAMPLES);
    let (mut m1, mut m2) = (vec![0.0; SAMPLES], vec![0.0; SAMPLES]);
    let law_batch = Batch {
        arm: arm(false, &[1.0]),
        platform: cols.platform(),
        motion: MotionBatch {
            n: 1,
            motion: MotionColumns::Cycloidal(LAW),
            t: &t,
        },
    };
    let mut group = c.benchmark_group("inverse/station");
    group.throughput(Throughput::Elements(SAMPLES as u64));

    // The platform frame with each term's contributions written to its own buffer.
    let mut parts = vec![vec![0.0; SAMPLES]; 12];
    group.bench_function("platform_terms", |b| {
        pool.install(|| {
            b.iter(|| {
                let out = InverseOut {
                    m1: &mut m1,
                    m2: &mut m2,
                    terms: Some(parts.iter_mut().map(|p| p.as_mut_slice()).collect()),
                };
                inverse_dynamics(black_box(&law_batch), Frame::Platform, out).expect("valid");
            })
        });
    });

    // Explicit joint states (the law evaluated once, outside the timing).
    let law = Cycloidal {
        a1: 1.0,
        a2: 2.0,
        omega0: TAU,
        phi10: 0.0,
        phi20: 0.0,
    };
    let states: Vec<_> = t.iter().map(|&tj| law.state(tj)).collect();
    let col = |f: fn(&rrcore::State<f64>) -> f64| states.iter().map(f).collect::<Vec<f64>>();
    let (p1, p2, d1, d2, a1, a2) = (
        col(|x| x.phi1),
        col(|x| x.phi2),
        col(|x| x.dphi1),
        col(|x| x.dphi2),
        col(|x| x.ddphi1),
        col(|x| x.ddphi2),
    );
    let states_batch = Batch {
        motion: MotionBatch {
            n: 1,
            motion: MotionColumns::States(StateColumns {
                phi1: &p1,
                phi2: &p2,
                dphi1: &d1,
                dphi2: &d2,
                ddphi1: &a1,
                ddphi2: &a2,
            }),
            t: &t,
        },
        ..law_batch
    };
    group.bench_function("states", |b| {
        pool.install(|| b.iter(|| run(&states_batch, Frame::Inertial, &mut m1, &mut m2)));
    });

    // 100 designs (masses of AB from 0.5 to 2 kg) x 1000 shared times.
    let designs = 100;
    let m2_col: Vec<f64> = (0..designs)
        .map(|i| 0.5 + 1.5 * i as f64 / (designs - 1) as f64)
        .collect();
    let t_short = times(SAMPLES / designs);
    let designs_batch = Batch {
        arm: arm(false, &m2_col),
        platform: cols.platform(),
        motion: MotionBatch {
            n: designs,
            motion: MotionColumns::Cycloidal(LAW),
            t: &t_short,
        },
    };
    group.bench_function("designs", |b| {
        pool.install(|| b.iter(|| run(&designs_batch, Frame::Inertial, &mut m1, &mut m2)));
    });

    // The global pool: every core (or RAYON_NUM_THREADS).
    group.bench_function("inertial_all_threads", |b| {
        b.iter(|| run(&law_batch, Frame::Inertial, &mut m1, &mut m2));
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = common::config(2);
    targets = bench_cases, bench_station_variants
}
criterion_main!(benches);
