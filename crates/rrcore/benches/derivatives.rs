//! Criterion benches of the derivative pass (`cargo bench -p rrcore --bench derivatives`):
//! the motor torques' derivatives with respect to k parameters by dual numbers
//! (`rrcore::batch::derivatives`, k = 1, 2, 4, 8 directions in one pass) against value passes
//! of the same samples: the production inverse dynamics (lanes of 16 samples, the shared-motion
//! cache) and the derivative pass with no direction asked (the same per-sample dual code with
//! k = 0 would compute nothing: its value pass is the one-direction pass minus the directions,
//! so the fair ratio is against the scalar value pass, `value/scalar`, which runs the same
//! generic kernels per sample in `f64`).
//!
//! One design on the general platform (rate change, radius, field), the cycloidal law at
//! [`SAMPLES`] times, one thread. The target: a pass of k directions costs about
//! `1 + k` value passes.

mod common;

use common::{config, one_thread};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rrcore::algorithm::inverse::{inertial, Trig};
use rrcore::batch::derivatives::inverse_derivatives;
use rrcore::batch::derivatives::params::Param;
use rrcore::batch::{
    inverse_dynamics, ArmColumns, Batch, CycloidalColumns, Frame, InverseOut, MotionBatch,
    MotionColumns, PlatformColumns,
};
use rrcore::model::{Arm, Cycloidal, Platform};
use std::hint::black_box;

/// Time samples per iteration.
const SAMPLES: usize = 20_000;

/// The directions of the k-direction passes, in order.
const WRT: [Param; 8] = [
    Param::M2,
    Param::Omega,
    Param::A1,
    Param::L1,
    Param::Radius,
    Param::Omega0,
    Param::GravityY,
    Param::Payload,
];

fn bench(c: &mut Criterion) {
    let t: Vec<f64> = (0..SAMPLES)
        .map(|j| 3.0 * j as f64 / SAMPLES as f64)
        .collect();
    let batch = Batch {
        arm: ArmColumns {
            payload: Some(&[0.3]),
            ..ArmColumns::homogeneous(&[1.0], &[0.8], &[2.0], &[0.9])
        },
        platform: PlatformColumns {
            omega_dot: &[-0.2],
            ..PlatformColumns::uniform(&[0.7], &[1.3], &[0.4], &[-9.81])
        },
        motion: MotionBatch {
            n: 1,
            motion: MotionColumns::Cycloidal(CycloidalColumns::from_zero(&[0.8], &[-1.4], &[2.2])),
            t: &t,
        },
    };
    let mut g = c.benchmark_group("derivatives");
    g.throughput(Throughput::Elements(SAMPLES as u64));
    let pool = one_thread();
    {
        let (mut m1, mut m2) = (vec![0.0; SAMPLES], vec![0.0; SAMPLES]);
        g.bench_function("value/lanes", |b| {
            pool.install(|| {
                b.iter(|| {
                    inverse_dynamics(
                        &batch,
                        Frame::Inertial,
                        InverseOut {
                            m1: &mut m1,
                            m2: &mut m2,
                            terms: None,
                        },
                    )
                    .unwrap();
                    black_box(m1[SAMPLES / 2])
                })
            })
        });
        // The value pass of the derivative pass's own structure: per sample, the law, the
        // platform state and the inertial kernel in f64.
        let (arm, platform): (Arm, Platform) = (batch.arm.get(0), batch.platform.get(0));
        let law = Cycloidal {
            a1: 0.8,
            a2: -1.4,
            omega0: 2.2,
            phi10: 0.0,
            phi20: 0.0,
        };
        g.bench_function("value/scalar", |b| {
            b.iter(|| {
                for (j, &tj) in t.iter().enumerate() {
                    let k = arm.coeffs();
                    let x = law.params::<f64>().state(tj);
                    let p = platform.state_at(tj);
                    let m = inertial(&k, &p, &x, &Trig::new(x.phi1, x.phi2));
                    m1[j] = m.m1;
                    m2[j] = m.m2;
                }
                black_box(m1[SAMPLES / 2])
            })
        });
        for k in [1usize, 2, 4, 8] {
            let mut bufs = vec![vec![0.0; SAMPLES]; 2 * k];
            g.bench_with_input(BenchmarkId::new("dual", k), &k, |b, &k| {
                pool.install(|| {
                    b.iter(|| {
                        let out = bufs.iter_mut().map(|v| &mut v[..]).collect();
                        inverse_derivatives(&batch, Frame::Inertial, &WRT[..k], false, out)
                            .unwrap();
                        black_box(bufs[0][SAMPLES / 2])
                    })
                })
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = config(3);
    targets = bench
}
criterion_main!(benches);
