//! Chapter 6 benches: a damped IK solve from the default start, the book's Newton-Raphson from a
//! nearby start, and the UR5's eight closed-form solutions.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use screwkit::ik::analytic::ANALYTIC_TOLERANCE;
use screwkit::ik::newton::{ik_space, BOOK_MAX_ITERATIONS};
use screwkit::ik::IkOptions;
use screwkit::model::load;
use std::hint::black_box;

fn bench_ik(c: &mut Criterion) {
    let opts = IkOptions::default();
    for name in ["ur5", "panda"] {
        let robot = load(name).unwrap();
        let q: Vec<f64> = (0..robot.dof()).map(|i| -0.4 + 0.15 * i as f64).collect();
        let target = robot.fk(&q).unwrap();
        c.bench_function(&format!("ik_{name}"), |b| {
            b.iter(|| robot.ik(black_box(&target), None, &opts).unwrap());
        });
        let near: Vec<f64> = q.iter().map(|x| x + 0.05).collect();
        c.bench_function(&format!("ik_newton_space_{name}"), |b| {
            b.iter(|| {
                ik_space(
                    robot.home(),
                    robot.screws_space(),
                    black_box(&target),
                    &near,
                    1e-6,
                    1e-6,
                    BOOK_MAX_ITERATIONS,
                )
            });
        });
    }
    let ur5 = load("ur5").unwrap();
    let target = ur5.fk(&[0.3, -1.2, 1.5, -0.5, 1.1, 0.2]).unwrap();
    c.bench_function("ik_all_ur5", |b| {
        b.iter(|| ur5.ik_all(black_box(&target), true, ANALYTIC_TOLERANCE).unwrap());
    });
}

criterion_group!(benches, bench_ik);
criterion_main!(benches);
