//! Chapter 9 and 11 benches: time-optimal scaling of a UR5 joint line, and a simulated second.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use screwkit::control::{simulate, Integrator, Torques};
use screwkit::model::load;
use screwkit::trajectory::{time_optimal, uniform_grid, JointLine, JointPath, Limits};
use std::hint::black_box;

fn bench_trajectory(c: &mut Criterion) {
    let robot = load("ur5").unwrap();
    let g = Vector3::new(0.0, 0.0, -9.81);
    let path = JointLine::new(&[0.0, -1.5, 1.5, -1.5, -1.5, 0.0], &[1.2, -1.0, 1.9, -2.0, -1.2, 0.8])
        .unwrap()
        .sample(&uniform_grid(1001))
        .unwrap();
    let limits = Limits {
        tau_min: vec![-150.0, -150.0, -150.0, -28.0, -28.0, -28.0],
        tau_max: vec![150.0, 150.0, 150.0, 28.0, 28.0, 28.0],
        dq_max: None,
        ddq_max: None,
    };
    c.bench_function("time_optimal_ur5_1001_samples", |b| {
        b.iter(|| time_optimal(&robot, black_box(&path), &limits, &g).unwrap());
    });
    let q0 = [0.0, -0.5, 0.8, 0.3, 1.0, 0.0];
    c.bench_function("simulate_ur5_rk4_1000_steps", |b| {
        b.iter(|| {
            simulate(
                &robot,
                black_box(&q0),
                &[0.0; 6],
                Torques::Constant(&[0.0; 6]),
                1e-3,
                1000,
                Integrator::Rk4,
                &g,
                None,
            )
            .unwrap()
        });
    });
}

criterion_group!(benches, bench_trajectory);
criterion_main!(benches);
