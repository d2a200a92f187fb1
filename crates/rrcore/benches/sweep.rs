//! Criterion benches of rrcore's sweep reductions (`cargo bench` from the workspace root, or
//! `cargo bench -p rrcore --bench sweep`).
//!
//! `sweep/reductions/{one_thread,all_threads}`: `sweep::reduce_inverse` (peak |M|, rms, power
//! peaks, work and net work by trapezoid) of 10^4 designs (100 lengths x 100 masses of AB, on
//! the station, the cycloidal law) x 1000 samples per iteration; throughput in design-samples
//! per second. The peer is numpy computing the same reductions chunk by chunk
//! (`benches/peers.py`).

mod common;

use common::one_thread;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rrcore::batch::reduce::reduce_inverse;
use rrcore::batch::{
    ArmColumns, Batch, CycloidalColumns, Frame, MotionBatch, MotionColumns, PlatformColumns,
};
use rrcore::model::StationField;
use rrcore::Platform;
use std::f64::consts::TAU;
use std::hint::black_box;

/// Altitude of the station case (m): 400 km, as in the paper (Platform::station's constants).
const ALTITUDE: f64 = 400e3;
/// Lengths (and masses) of AB per axis of the design grid.
const SIDE: usize = 100;
/// Samples per design.
const SAMPLES: usize = 1000;

fn bench_reductions(c: &mut Criterion) {
    let n = SIDE * SIDE;
    let axis = |lo: f64, hi: f64| -> Vec<f64> {
        (0..SIDE)
            .map(|i| lo + (hi - lo) * i as f64 / (SIDE - 1) as f64)
            .collect()
    };
    let (lengths, masses) = (axis(0.5, 1.5), axis(0.5, 2.0));
    let l2: Vec<f64> = (0..n).map(|i| lengths[i / SIDE]).collect();
    let m2: Vec<f64> = (0..n).map(|i| masses[i % SIDE]).collect();
    let t: Vec<f64> = (0..SAMPLES)
        .map(|j| j as f64 / (SAMPLES - 1) as f64)
        .collect();
    let p = Platform::station(ALTITUDE, StationField::Uniform);
    let (omega, radius, gx) = ([p.omega], [p.radius], [p.gx]);
    let batch = Batch {
        arm: ArmColumns::homogeneous(&[1.0], &l2, &[1.0], &m2),
        platform: PlatformColumns::uniform(&omega, &radius, &gx, &[0.0]),
        motion: MotionBatch {
            n,
            motion: MotionColumns::Cycloidal(CycloidalColumns {
                a1: &[1.0],
                a2: &[2.0],
                omega0: &[TAU],
                phi10: None,
                phi20: None,
            }),
            t: &t,
        },
    };
    let mut out: [Vec<f64>; 9] = std::array::from_fn(|_| vec![0.0; n]);
    let mut run = || {
        let [a, b, c, d, e, f, g, h, k] = &mut out;
        reduce_inverse(
            black_box(&batch),
            Frame::Inertial,
            [a, b, c, d, e, f, g, h, k],
        )
        .expect("a valid batch");
        black_box(&out);
    };
    let pool = one_thread();
    let mut group = c.benchmark_group("sweep/reductions");
    group.throughput(Throughput::Elements((n * SAMPLES) as u64));
    group.bench_function("one_thread", |b| pool.install(|| b.iter(&mut run)));
    group.bench_function("all_threads", |b| b.iter(&mut run));
    group.finish();
}

criterion_group! {
    name = benches;
    config = common::config(4);
    targets = bench_reductions
}
criterion_main!(benches);
