//! Chapter 8 benches: Newton-Euler inverse dynamics (RNEA), the mass matrix (CRBA) and forward
//! dynamics (ABA), one call and per item of a batch of 1,000, on the robots of `common`.
#![allow(missing_docs)]

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use screwkit::rigid::Wrench;
use std::hint::black_box;
use std::time::Duration;

const BATCH: usize = 1000;

fn bench_dynamics(c: &mut Criterion) {
    let g = Vector3::new(0.0, 0.0, -9.81);
    let f_tip = Wrench::default();
    for (name, robot) in common::robots() {
        let n = robot.dof();
        let (q, dq, x) = (common::state(n, 0.1), common::state(n, 0.7), common::state(n, 1.3));
        let mut ws = robot.workspace();
        let (mut tau, mut m) = (vec![0.0; n], vec![0.0; n * n]);
        c.bench_function(&format!("rnea_{name}"), |b| {
            b.iter(|| {
                robot
                    .inverse_dynamics_into(
                        &mut ws,
                        black_box(&q),
                        black_box(&dq),
                        black_box(&x),
                        &g,
                        &f_tip,
                        &mut tau,
                    )
                    .unwrap();
                black_box(&tau);
            });
        });
        c.bench_function(&format!("crba_{name}"), |b| {
            b.iter(|| {
                robot.mass_matrix_into(&mut ws, black_box(&q), &mut m).unwrap();
                black_box(&m);
            });
        });
        c.bench_function(&format!("aba_{name}"), |b| {
            b.iter(|| {
                robot
                    .forward_dynamics_into(
                        &mut ws,
                        black_box(&q),
                        black_box(&dq),
                        black_box(&x),
                        &g,
                        &f_tip,
                        &mut tau,
                    )
                    .unwrap();
                black_box(&tau);
            });
        });
        if n > 12 {
            continue; // batches: the arms and the short chains
        }
        let rows = |s: f64| {
            (0..BATCH)
                .flat_map(|k| common::state(n, s + k as f64))
                .collect::<Vec<f64>>()
        };
        let (qs, dqs, xs) = (rows(0.1), rows(0.7), rows(1.3));
        let (mut taus, mut ms) = (vec![0.0; BATCH * n], vec![0.0; BATCH * n * n]);
        c.bench_function(&format!("rnea_batch{BATCH}_{name}"), |b| {
            b.iter(|| {
                robot
                    .inverse_dynamics_batch(black_box(&qs), &dqs, &xs, &g, &f_tip, &mut taus)
                    .unwrap();
                black_box(&taus);
            });
        });
        c.bench_function(&format!("crba_batch{BATCH}_{name}"), |b| {
            b.iter(|| {
                robot.mass_matrix_batch(black_box(&qs), &mut ms).unwrap();
                black_box(&ms);
            });
        });
        c.bench_function(&format!("aba_batch{BATCH}_{name}"), |b| {
            b.iter(|| {
                robot
                    .forward_dynamics_batch(black_box(&qs), &dqs, &xs, &g, &f_tip, &mut taus)
                    .unwrap();
                black_box(&taus);
            });
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(200)).measurement_time(Duration::from_millis(600));
    targets = bench_dynamics
}
criterion_main!(benches);
