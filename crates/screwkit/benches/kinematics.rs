//! Chapters 4-5 benches: forward kinematics to the tip and the space and body Jacobians, one call
//! and per item of a batch of 1,000, on the robots of `common`.
#![allow(missing_docs)]

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use screwkit::model::Frame;
use std::hint::black_box;
use std::time::Duration;

const BATCH: usize = 1000;

fn bench_kinematics(c: &mut Criterion) {
    for (name, robot) in common::robots() {
        let n = robot.dof();
        let q = common::state(n, 0.3);
        let mut ws = robot.workspace();
        c.bench_function(&format!("fk_{name}"), |b| b.iter(|| robot.fk(black_box(&q)).unwrap()));
        c.bench_function(&format!("jacobian_space_{name}"), |b| {
            b.iter(|| {
                black_box(robot.jacobian_space_into(&mut ws, black_box(&q)).unwrap());
            });
        });
        c.bench_function(&format!("jacobian_body_{name}"), |b| {
            b.iter(|| {
                black_box(robot.jacobian_body_into(&mut ws, black_box(&q)).unwrap());
            });
        });
        if n > 12 {
            continue;
        }
        let qs: Vec<f64> = (0..BATCH).flat_map(|k| common::state(n, k as f64)).collect();
        let (mut poses, mut jac) = (vec![0.0; BATCH * 16], vec![0.0; BATCH * 6 * n]);
        c.bench_function(&format!("fk_batch{BATCH}_{name}"), |b| {
            b.iter(|| {
                robot.fk_batch(black_box(&qs), &mut poses).unwrap();
                black_box(&poses);
            });
        });
        c.bench_function(&format!("jacobian_body_batch{BATCH}_{name}"), |b| {
            b.iter(|| {
                robot.jacobian_batch(black_box(&qs), Frame::Body, &mut jac).unwrap();
                black_box(&jac);
            });
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(200)).measurement_time(Duration::from_millis(600));
    targets = bench_kinematics
}
criterion_main!(benches);
