//! Native timings of screwkit's core, the counterpart of benches/native/pinocchio_bench.cpp:
//! `native_timing URDF TIP CALLS REPEATS [OP]` prints "op median_ns min_ns max_ns" per operation, the
//! time per call over REPEATS timings of CALLS calls, inputs seeded and uniform in [-1, 1].
//! benches/native.py runs both, interleaved, and prints the ratios.
use nalgebra::Vector3;
use screwkit::model::Robot;
use screwkit::rigid::Wrench;
use std::hint::black_box;
use std::time::Instant;

fn time_op(name: &str, calls: usize, repeats: usize, mut f: impl FnMut()) {
    // An optional fifth argument times that operation only (for profiling).
    if std::env::args().nth(5).is_some_and(|only| only != name) {
        return;
    }
    for _ in 0..calls {
        f();
    }
    let mut per_call: Vec<f64> = (0..repeats)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..calls {
                f();
            }
            t0.elapsed().as_secs_f64() * 1e9 / calls as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    println!(
        "{name} {:.2} {:.2} {:.2}",
        per_call[per_call.len() / 2],
        per_call[0],
        per_call[per_call.len() - 1]
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 5 {
        eprintln!("usage: native_timing URDF TIP CALLS REPEATS");
        std::process::exit(2);
    }
    let urdf = std::fs::read_to_string(&args[1]).expect("a readable URDF");
    let robot = Robot::from_urdf(&urdf, None, Some(&args[2])).expect("a serial chain");
    let (calls, repeats): (usize, usize) = (args[3].parse().unwrap(), args[4].parse().unwrap());
    let n = robot.dof();
    let mut state = 20_261_213_u64;
    let mut uniform = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    };
    let q: Vec<f64> = (0..n).map(|_| uniform()).collect();
    let dq: Vec<f64> = (0..n).map(|_| uniform() - 0.5).collect();
    let ddq: Vec<f64> = (0..n).map(|_| uniform() - 0.5).collect();
    let g = Vector3::new(0.0, 0.0, -9.81);
    let f_tip = Wrench::default();
    let mut ws = robot.workspace();
    let mut tau = vec![0.0; n];
    println!("nv {n}");
    time_op("fk", calls, repeats, || {
        black_box(robot.fk(black_box(&q)).unwrap());
    });
    time_op("jacobian", calls, repeats, || {
        black_box(robot.jacobian_body_into(&mut ws, black_box(&q)).unwrap());
    });
    time_op("rnea", calls, repeats, || {
        robot
            .inverse_dynamics_into(&mut ws, black_box(&q), &dq, &ddq, &g, &f_tip, &mut tau)
            .unwrap();
        black_box(&tau);
    });
    let mut m = vec![0.0; n * n];
    time_op("crba", calls, repeats, || {
        robot.mass_matrix_into(&mut ws, black_box(&q), &mut m).unwrap();
        black_box(&m);
    });
    time_op("aba", calls, repeats, || {
        robot
            .forward_dynamics_into(&mut ws, black_box(&q), &dq, &ddq, &g, &f_tip, &mut tau)
            .unwrap();
        black_box(&tau);
    });
}
