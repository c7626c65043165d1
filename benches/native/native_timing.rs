//! Native timings of screwkit's core, the counterpart of benches/native/pinocchio_bench.cpp:
//! `native_timing URDF TIP CALLS REPEATS [OP]` prints "op median_ns min_ns max_ns" per operation, the
//! time per call over REPEATS timings of CALLS calls, inputs seeded and uniform in [-1, 1].
//! benches/native.py runs both, interleaved, and prints the ratios. With OP = `batch` it times
//! batches of CALLS states instead, per item, for each [`BatchPlan`]: one lane and one thread,
//! SIMD lanes on one thread, and SIMD lanes across all threads.
use nalgebra::Vector3;
use screwkit::batch::BatchPlan;
use screwkit::model::{Frame, Robot};
use screwkit::rigid::Wrench;
use std::hint::black_box;
use std::time::Instant;

fn time_op(name: &str, calls: usize, repeats: usize, mut f: impl FnMut()) {
    // An optional fifth argument times that operation only (for profiling); `methods` times them all.
    if std::env::args()
        .nth(5)
        .is_some_and(|only| only != name && only != "methods")
    {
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
    for (op, c) in screwkit::profiling::operation_counts(&robot).unwrap_or_default() {
        println!("count_{op} {} {}", c.flops(), c.sin_cos);
    }
    // The single call's compiled RNEA (crates/screwkit/src/kernels/compiled), a fused
    // multiply-add as one operation: without a tip wrench, with one.
    if let Some((without, with)) = screwkit::profiling::compiled_rnea_operations(&robot) {
        println!("compiled_rnea {without} {with}");
    }
    if let Some((without, with)) = screwkit::profiling::compiled_aba_operations(&robot) {
        println!("compiled_aba {without} {with}");
    }
    if args.get(5).is_some_and(|op| op == "batch") {
        batches(&robot, calls, repeats, &mut uniform);
        return;
    }
    if args.get(5).is_some_and(|op| op == "methods" || op.starts_with("m_")) {
        methods(&robot, calls, repeats, (&q, &dq, &ddq));
        return;
    }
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
    // The derivatives of the dynamics (issue 24): ∂τ/∂θ, ∂τ/∂θ̇, M; and ∂θ̈/∂θ, ∂θ̈/∂θ̇, M⁻¹.
    let (mut d1, mut d2, mut d3) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    time_op("rnea_derivatives", calls, repeats, || {
        robot
            .inverse_dynamics_derivatives_into(&mut ws, black_box(&q), &dq, &ddq, &g, &f_tip, &mut d1, &mut d2, &mut d3)
            .unwrap();
        black_box((&d1, &d2, &d3));
    });
    time_op("aba_derivatives", calls, repeats, || {
        robot
            .forward_dynamics_derivatives_into(
                &mut ws,
                black_box(&q),
                &dq,
                &ddq,
                &g,
                &f_tip,
                &mut tau,
                &mut d1,
                &mut d2,
                &mut d3,
            )
            .unwrap();
        black_box((&d1, &d2, &d3));
    });
}

/// Per-item times of batches of `count` states, for each plan.
fn batches(robot: &Robot, count: usize, repeats: usize, uniform: &mut impl FnMut() -> f64) {
    let n = robot.dof();
    let mut rows = || (0..count * n).map(|_| uniform()).collect::<Vec<f64>>();
    let (q, dq, x) = (rows(), rows(), rows());
    let g = Vector3::new(0.0, 0.0, -9.81);
    let f_tip = Wrench::default();
    let plans = [
        (
            "scalar",
            BatchPlan {
                simd: false,
                threads: false,
            },
        ),
        (
            "simd",
            BatchPlan {
                simd: true,
                threads: false,
            },
        ),
        ("simd_threads", BatchPlan::default()),
    ];
    let (mut pose, mut jac, mut tau, mut mm) = (
        vec![0.0; 16 * count],
        vec![0.0; 6 * n * count],
        vec![0.0; n * count],
        vec![0.0; n * n * count],
    );
    for (label, plan) in plans {
        let only = std::env::var("SK_BATCH_ONLY").ok();
        let per_item = |name: &str, f: &mut dyn FnMut()| {
            if only.as_ref().is_some_and(|o| *o != format!("{name}_{label}")) {
                return;
            }
            let mut t: Vec<f64> = (0..repeats)
                .map(|_| {
                    let t0 = Instant::now();
                    f();
                    t0.elapsed().as_secs_f64() * 1e9 / count as f64
                })
                .collect();
            t.sort_by(f64::total_cmp);
            println!(
                "batch_{name}_{label} {:.2} {:.2} {:.2}",
                t[t.len() / 2],
                t[0],
                t[t.len() - 1]
            );
        };
        per_item("fk", &mut || robot.fk_batch_with_plan(&q, &mut pose, plan).unwrap());
        per_item("jacobian", &mut || {
            robot.jacobian_batch_with_plan(&q, Frame::Body, &mut jac, plan).unwrap()
        });
        per_item("rnea", &mut || {
            robot
                .inverse_dynamics_batch_with_plan(&q, &dq, &x, &g, &f_tip, &mut tau, plan)
                .unwrap();
        });
        per_item("crba", &mut || {
            robot.mass_matrix_batch_with_plan(&q, &mut mm, plan).unwrap()
        });
        per_item("aba", &mut || {
            robot
                .forward_dynamics_batch_with_plan(&q, &dq, &x, &g, &f_tip, &mut tau, plan)
                .unwrap();
        });
        black_box((&pose, &jac, &tau, &mm));
    }
}

/// The native time of each public `Robot` method as the Python bindings call it (the `_into` form
/// with a kept workspace), on one state, the gravity and tip wrench given: what a Python call of
/// the same method costs beyond this is the binding's overhead (benches/methods.py).
fn methods(robot: &Robot, calls: usize, repeats: usize, (q, dq, ddq): (&[f64], &[f64], &[f64])) {
    let n = robot.dof();
    let g = Vector3::new(0.1, -0.2, -9.7);
    let f_tip = Wrench::new(Vector3::new(0.3, -0.5, 0.2), Vector3::new(4.0, -1.0, 2.5));
    let mut ws = robot.workspace();
    let (mut v, mut m) = (vec![0.0; n], vec![0.0; n * n]);
    time_op("m_fk", calls, repeats, || {
        black_box(robot.fk(black_box(q)).unwrap());
    });
    time_op("m_fk_body", calls, repeats, || {
        black_box(robot.fk_body(black_box(q)).unwrap());
    });
    time_op("m_link_poses", calls, repeats, || {
        robot
            .link_poses_each(black_box(q), |i, t| {
                black_box((i, t));
            })
            .unwrap();
    });
    time_op("m_jacobian_space", calls, repeats, || {
        black_box(robot.jacobian_into(&mut ws, black_box(q), Frame::Space).unwrap());
    });
    time_op("m_jacobian_body", calls, repeats, || {
        black_box(robot.jacobian_into(&mut ws, black_box(q), Frame::Body).unwrap());
    });
    time_op("m_inverse_dynamics", calls, repeats, || {
        robot
            .inverse_dynamics_into(&mut ws, black_box(q), dq, ddq, &g, &Wrench::default(), &mut v)
            .unwrap();
        black_box(&v);
    });
    time_op("m_inverse_dynamics_f_tip", calls, repeats, || {
        robot
            .inverse_dynamics_into(&mut ws, black_box(q), dq, ddq, &g, &f_tip, &mut v)
            .unwrap();
        black_box(&v);
    });
    time_op("m_mass_matrix", calls, repeats, || {
        robot.mass_matrix_into(&mut ws, black_box(q), &mut m).unwrap();
        black_box(&m);
    });
    time_op("m_gravity_forces", calls, repeats, || {
        robot.gravity_forces_into(&mut ws, black_box(q), &g, &mut v).unwrap();
        black_box(&v);
    });
    time_op("m_velocity_forces", calls, repeats, || {
        robot.velocity_forces_into(&mut ws, black_box(q), dq, &mut v).unwrap();
        black_box(&v);
    });
    time_op("m_end_effector_forces", calls, repeats, || {
        robot
            .end_effector_forces_into(&mut ws, black_box(q), &f_tip, &mut v)
            .unwrap();
        black_box(&v);
    });
    time_op("m_coriolis_matrix", calls, repeats, || {
        robot.coriolis_matrix_into(&mut ws, black_box(q), dq, &mut m).unwrap();
        black_box(&m);
    });
    time_op("m_forward_dynamics", calls, repeats, || {
        robot
            .forward_dynamics_into(&mut ws, black_box(q), dq, ddq, &g, &Wrench::default(), &mut v)
            .unwrap();
        black_box(&v);
    });
    time_op("m_forward_dynamics_f_tip", calls, repeats, || {
        robot
            .forward_dynamics_into(&mut ws, black_box(q), dq, ddq, &g, &f_tip, &mut v)
            .unwrap();
        black_box(&v);
    });
    time_op("m_kinetic_energy", calls, repeats, || {
        black_box(robot.kinetic_energy_into(&mut ws, black_box(q), dq).unwrap());
    });
    time_op("m_potential_energy", calls, repeats, || {
        black_box(robot.potential_energy(black_box(q), &g).unwrap());
    });
}
