//! The kernels' contract, in one place (see the [module doc](super)): on the sample robots of
//! `crate::model::samples` and the built-in ones,
//! 1. generic kernel = book form, to 1e-12 relative:
//!    [`aligned_kinematics_equal_the_product_of_exponentials_to_1e12`] (FK, both Jacobians:
//!    `crate::fk`, `crate::velocity`) and [`the_aligned_fast_paths_equal_the_general_ones_to_1e12`]
//!    (RNEA, mass matrix, ABA: the recursions of `crate::dynamics`);
//! 2. vector form = generic kernel, bit for bit: [`vector_kinematics_equal_the_generic_kernels_bit_for_bit`],
//!    [`vector_motions_equal_the_generic_ones_bit_for_bit`],
//!    [`the_vector_mass_matrix_equals_the_generic_kernel_bit_for_bit`]; these compare something only
//!    where the vector path runs, and [`the_vector_path_runs_wherever_the_cpu_has_it`] fails if it
//!    does not run on a CPU with AVX2 and FMA (unless `SCREWKIT_PORTABLE` asks for the portable path,
//!    which `make test` also runs the core's tests with);
//! 3. a batch's lanes = the single call, bit for bit: [`lanes_give_each_state_its_own_result`] and
//!    [`every_plan_gives_each_item_its_single_call_bit_for_bit`].
#![allow(clippy::float_cmp)]

use super::cpu;
use super::kinematics::{KinematicChain, Pose};
use super::rigid_inertia::RigidInertia;
use super::simd::crba_vector_len;
use super::{build, Lanes};
use crate::batch::BatchPlan;
use crate::model::samples::{mixed_robot, random_chain, sliding_first_robot};
use crate::model::{load, Frame, Robot};
use crate::rigid::{Se3, So3, Wrench};
use nalgebra::{Matrix3, Matrix6, Matrix6xX, Vector3};

#[test]
fn the_vector_path_runs_wherever_the_cpu_has_it() {
    let expected = cpu::cpu_has_vector_features() && !cpu::portable_requested();
    assert_eq!(
        cpu::vector_path(),
        expected,
        "CPU has AVX2 and FMA: {}, {} set: {}",
        cpu::cpu_has_vector_features(),
        cpu::PORTABLE_VAR,
        cpu::portable_requested()
    );
    // Where the vector path runs, say so in the test log: the bit-for-bit tests below then
    // compare two different codes.
    println!("vector path: {}", cpu::vector_path());
}

/// Likewise the batches' eight-wide lanes: they run wherever the vector path does and the CPU has
/// AVX-512F, unless `SCREWKIT_NO_AVX512` is set; so on such a CPU the batch tests compare the
/// eight-wide lanes with the single calls, and with the variable set the four-wide ones.
#[test]
fn the_wide_lanes_run_wherever_the_cpu_has_them() {
    #[cfg(target_arch = "x86_64")]
    let avx512 = std::arch::is_x86_feature_detected!("avx512f");
    #[cfg(not(target_arch = "x86_64"))]
    let avx512 = false;
    let off = std::env::var_os(cpu::NO_AVX512_VAR).is_some_and(|v| !v.is_empty() && v != "0");
    assert_eq!(
        cpu::wide_path(),
        cpu::vector_path() && avx512 && !off,
        "vector path: {}, CPU has AVX-512F: {avx512}, {} set: {off}",
        cpu::vector_path(),
        cpu::NO_AVX512_VAR
    );
    println!("eight-wide lanes: {}", cpu::wide_path());
}

/// A pose of the kernels as an [`Se3`].
pub(super) fn pose_to_se3(x: Pose<f64>) -> Se3 {
    let r = x.r;
    Se3::from_parts(
        So3::from_matrix_unchecked(Matrix3::new(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8])),
        Vector3::new(x.p[0], x.p[1], x.p[2]),
    )
}

/// G = [[A, [b]], [[b]ᵀ, m·1]] from the kernels' 10 numbers (m, b, A).
pub(super) fn rigid_matrix(g: RigidInertia) -> Matrix6<f64> {
    let mut out = Matrix6::zeros();
    let bx = crate::rigid::skew(&g.b);
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&g.a);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&bx);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&bx.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(Matrix3::identity() * g.m));
    out
}

// 1. Generic kernel = book form.

#[test]
fn aligned_kinematics_equal_the_product_of_exponentials_to_1e12() {
    let mut robots: Vec<Robot> = ["ur5", "panda", "three_link", "planar_2r", "planar_3r"]
        .map(|n| load(n).unwrap())
        .into();
    robots.push(mixed_robot());
    for robot in &robots {
        let name = robot.name.clone();
        let chain = robot.kinematic_chain.as_ref().unwrap();
        let n = robot.dof();
        for k in 0..50 {
            let q: Vec<f64> = (0..n)
                .map(|i| (0.37 * f64::from(k) + 1.1 * i as f64).sin() * 4.0)
                .collect();
            // The book's forms: the product of exponentials and eqs. 5.11 and 5.18.
            let t = crate::fk::fk_space(&robot.home, &robot.screws_space, &q).to_matrix();
            let fk = pose_to_se3(chain.fk(&q)).to_matrix();
            assert!((fk - t).amax() <= 1e-12 * t.amax(), "{name} fk");
            let mut j = vec![0.0; 6 * n];
            for frame in [Frame::Space, Frame::Body] {
                let mut reference = Matrix6xX::zeros(n);
                let tb = match frame {
                    Frame::Space => {
                        crate::velocity::jacobian_space_into(&robot.screws_space, &q, &mut reference);
                        chain.jacobian_space(&q, &mut j)
                    }
                    Frame::Body => {
                        crate::velocity::jacobian_body_into(&robot.screws_body, &q, &mut reference);
                        chain.jacobian_body(&q, &mut vec![[0.0; 3]; n], &mut j)
                    }
                };
                assert!((pose_to_se3(tb).to_matrix() - t).amax() <= 1e-12 * t.amax());
                let got = Matrix6xX::from_column_slice(&j);
                assert!(
                    (&got - &reference).amax() <= 1e-12 * reference.amax(),
                    "{name} {frame:?}: {}",
                    (&got - &reference).amax()
                );
            }
        }
    }
}

/// The derivatives of the dynamics: their kernel against the book form to 1e-12, and the M they
/// return the mass matrix's, bit for bit.
#[test]
fn the_derivatives_kernel_equals_the_book_form_to_1e12() {
    let mut robots: Vec<Robot> = ["ur5", "three_link", "planar_3r", "panda"]
        .map(|n| load(n).unwrap())
        .into();
    // Chains on each route of the kernel: column writes (n < 12), rows, and n ≥ 64.
    robots.extend([
        mixed_robot(),
        sliding_first_robot(),
        random_chain(3),
        random_chain(20),
        random_chain(66),
    ]);
    for fast in robots {
        let name = fast.name.clone();
        let mut general = fast.clone();
        general.dynamics.as_mut().unwrap().kernel = None;
        for k in 0..10 {
            let q: Vec<f64> = (0..fast.dof())
                .map(|i| (0.7 * f64::from(k) + 1.3 * i as f64).sin() * 3.0)
                .collect();
            let dq: Vec<f64> = q.iter().map(|x| (2.0 * x).cos()).collect();
            let ddq: Vec<f64> = q.iter().map(|x| (3.0 * x).sin() * 2.0).collect();
            let g = Vector3::new(0.3, -0.2, -9.81);
            let f_tip = Wrench::new(Vector3::new(0.5, -1.0, 0.2), Vector3::new(3.0, 1.0, -2.0));
            let da = fast.inverse_dynamics_derivatives(&q, &dq, &ddq, &g, &f_tip).unwrap();
            let db = general.inverse_dynamics_derivatives(&q, &dq, &ddq, &g, &f_tip).unwrap();
            for (what, x, y) in [
                ("dtau_dq", &da.0, &db.0),
                ("dtau_ddq", &da.1, &db.1),
                ("M", &da.2, &db.2),
            ] {
                assert!(
                    (x - y).amax() <= 1e-12 * y.amax().max(1.0),
                    "{name}: {what} {}",
                    (x - y).amax()
                );
            }
            assert_eq!(da.2, fast.mass_matrix(&q).unwrap(), "{name}: M");
            let fa = fast.forward_dynamics_derivatives(&q, &dq, &ddq, &g, &f_tip).unwrap();
            let fb = general.forward_dynamics_derivatives(&q, &dq, &ddq, &g, &f_tip).unwrap();
            // As exact as M's conditioning allows (θ̈ itself is, see below).
            let cond = fast.dof() as f64 * 1e3;
            for (what, x, y) in [
                ("dddq_dq", &fa.0, &fb.0),
                ("dddq_ddq", &fa.1, &fb.1),
                ("Minv", &fa.2, &fb.2),
            ] {
                assert!(
                    (x - y).amax() <= 1e-12 * cond * y.amax().max(1.0),
                    "{name}: {what} {}",
                    (x - y).amax()
                );
            }
        }
    }
}

#[test]
fn the_aligned_fast_paths_equal_the_general_ones_to_1e12() {
    let mut robots: Vec<Robot> = ["ur5", "three_link", "planar_3r"].map(|n| load(n).unwrap()).into();
    robots.push(mixed_robot());
    robots.push(sliding_first_robot());
    robots.push(random_chain(3));
    robots.push(random_chain(20));
    for fast in robots {
        let name = fast.name.clone();
        assert!(fast.dynamics.as_ref().unwrap().kernel.is_some());
        let mut general = fast.clone();
        general.dynamics.as_mut().unwrap().kernel = None;
        for k in 0..20 {
            let q: Vec<f64> = (0..fast.dof())
                .map(|i| (0.7 * f64::from(k) + 1.3 * i as f64).sin() * 3.0)
                .collect();
            let (a, b) = (fast.mass_matrix(&q).unwrap(), general.mass_matrix(&q).unwrap());
            assert!((&a - &b).amax() <= 1e-12 * b.amax(), "{name}: {}", (&a - &b).amax());
            let dq: Vec<f64> = q.iter().map(|x| (2.0 * x).cos()).collect();
            let ddq: Vec<f64> = q.iter().map(|x| (3.0 * x).sin() * 2.0).collect();
            let g = Vector3::new(0.3, -0.2, -9.81);
            let f_tip = Wrench::new(Vector3::new(0.5, -1.0, 0.2), Vector3::new(3.0, 1.0, -2.0));
            let ta = fast.inverse_dynamics(&q, &dq, &ddq, &g, &f_tip).unwrap();
            let tb = general.inverse_dynamics(&q, &dq, &ddq, &g, &f_tip).unwrap();
            assert!(
                (&ta - &tb).amax() <= 1e-12 * tb.amax(),
                "{name}: τ {}",
                (&ta - &tb).amax()
            );
            let (ca, cb) = (
                fast.coriolis_matrix(&q, &dq).unwrap(),
                general.coriolis_matrix(&q, &dq).unwrap(),
            );
            assert!(
                (&ca - &cb).amax() <= 1e-12 * cb.amax().max(1.0),
                "{name}: C {}",
                (&ca - &cb).amax()
            );
            let fa = fast.forward_dynamics(&q, &dq, ta.as_slice(), &g, &f_tip).unwrap();
            let fb = general.forward_dynamics(&q, &dq, ta.as_slice(), &g, &f_tip).unwrap();
            // θ̈ is as exact as M's conditioning allows: on the short chains the two paths agree
            // to 1e-12 relative, and on every chain the fast θ̈ reproduces τ to 1e-12 relative
            // (its backward error, the measure that does not depend on cond(M)).
            if fast.dof() <= 6 {
                assert!(
                    (&fa - &fb).amax() <= 1e-12 * fb.amax(),
                    "{name}: θ̈ {}",
                    (&fa - &fb).amax()
                );
            }
            let back = general.inverse_dynamics(&q, &dq, fa.as_slice(), &g, &f_tip).unwrap();
            assert!(
                (&back - &ta).amax() <= 1e-12 * ta.amax(),
                "{name}: τ(θ̈) {}",
                (&back - &ta).amax()
            );
            let mut ws = fast.workspace();
            let mut into = vec![0.0; fast.dof()];
            fast.forward_dynamics_into(&mut ws, &q, &dq, ta.as_slice(), &g, &f_tip, &mut into)
                .unwrap();
            assert_eq!(into.as_slice(), fa.as_slice());
            // Newton-Euler at rest (the parts of τ without θ̇) against the general path, and equal
            // in value to the full kernel with θ̇ = 0: the terms it leaves out are exact zeros.
            let (ga, gb) = (
                fast.gravity_forces(&q, &g).unwrap(),
                general.gravity_forces(&q, &g).unwrap(),
            );
            assert!(
                (&ga - &gb).amax() <= 1e-12 * gb.amax(),
                "{name}: g {}",
                (&ga - &gb).amax()
            );
            let (ea, eb) = (
                fast.end_effector_forces(&q, &f_tip).unwrap(),
                general.end_effector_forces(&q, &f_tip).unwrap(),
            );
            assert!(
                (&ea - &eb).amax() <= 1e-12 * eb.amax(),
                "{name}: JᵀF {}",
                (&ea - &eb).amax()
            );
            let (ka, kb) = (
                fast.kinetic_energy(&q, &dq).unwrap(),
                general.kinetic_energy(&q, &dq).unwrap(),
            );
            assert!((ka - kb).abs() <= 1e-12 * kb.abs(), "{name}: K {ka} {kb}");
            let n = fast.dof();
            let kernel = fast.dynamics.as_ref().unwrap().kernel.as_ref().unwrap();
            let (mut motions, mut scratch) = (vec![[0.0; 3]; n], vec![[0.0; 6]; n]);
            let (mut rest, mut full) = (vec![0.0; n], vec![0.0; n]);
            let (gv, fv) = ([g.x, g.y, g.z], super::dynamics::six_of(&f_tip));
            kernel.rnea_at_rest(&q, &ddq, gv, &fv, &mut motions, &mut scratch, &mut rest);
            kernel.rnea(&q, &vec![0.0; n], &ddq, gv, &fv, &mut motions, &mut scratch, &mut full);
            assert_eq!(rest, full, "{name}");
        }
    }
}

#[test]
fn gravity_torques_equal_newton_euler_at_rest_in_value() {
    let mut robots: Vec<Robot> = ["ur5", "panda", "three_link", "planar_3r"]
        .map(|n| load(n).unwrap())
        .into();
    robots.extend([mixed_robot(), sliding_first_robot(), random_chain(3), random_chain(20)]);
    for robot in robots {
        let (name, n) = (robot.name.clone(), robot.dof());
        let kernel = robot.dynamics.as_ref().unwrap().kernel.as_ref().unwrap();
        let (mut motions, mut scratch) = (vec![[0.0; 3]; n], vec![[0.0; 6]; n]);
        let (mut rest, mut gravity_only) = (vec![0.0; n], vec![0.0; n]);
        for k in 0..20 {
            let q: Vec<f64> = (0..n)
                .map(|i| (0.7 * f64::from(k) + 1.3 * i as f64).sin() * 3.0)
                .collect();
            let g = [0.3, -0.2 * f64::from(k % 3), -9.81];
            // `==`: equal in value, only the sign of a zero may differ.
            kernel.rnea_at_rest(
                &q,
                &vec![0.0; n],
                g,
                &[[0.0; 3]; 2],
                &mut motions,
                &mut scratch,
                &mut rest,
            );
            kernel.gravity_torques(&q, g, &mut motions, &mut scratch, &mut gravity_only);
            assert_eq!(gravity_only, rest, "{name}: gravity torques");
            let public = robot.gravity_forces(&q, &Vector3::new(g[0], g[1], g[2])).unwrap();
            assert_eq!(gravity_only.as_slice(), public.as_slice(), "{name}: gravity_forces");
        }
    }
}

// 2. Vector form = generic kernel.

/// Robots with revolute, prismatic, helical and unnormalised joints, and chains longer than
/// one chunk of sines.
fn robots() -> Vec<Robot> {
    let mut robots = vec![
        mixed_robot(),
        sliding_first_robot(),
        random_chain(3),
        random_chain(13),
        random_chain(20),
    ];
    robots.extend(["ur5", "panda", "three_link", "planar_3r"].map(|name| load(name).unwrap()));
    robots
}

/// Joint values in [−3, 3]; from trial 20 on, one beyond the polynomial sines' range.
fn state(n: usize, trial: usize) -> Vec<f64> {
    let mut q: Vec<f64> = (0..n)
        .map(|i| ((i * 7 + trial * 13) % 17) as f64 * 0.37 - 3.0)
        .collect();
    if trial >= 20 {
        q[trial % n] = 3.0e5;
    }
    q
}

/// The vector forms against the generic kernels they stand in for.
#[test]
fn vector_kinematics_equal_the_generic_kernels_bit_for_bit() {
    for robot in &robots() {
        let chain = robot.kinematic_chain.as_ref().unwrap();
        let n = robot.dof();
        for trial in 0..24 {
            let q = state(n, trial);
            assert_eq!(chain.fk_one(&q), chain.fk_columns(&q), "{} fk", robot.name());
            let (mut a, mut b) = (vec![0.0; 6 * n], vec![0.0; 6 * n]);
            chain.jacobian_space_one(&q, &mut a);
            chain.jacobian_space(&q, &mut b);
            assert_eq!(a, b, "{} space Jacobian", robot.name());
            let mut motions = vec![[0.0; 3]; n];
            chain.jacobian_body_one(&q, &mut motions, &mut a);
            chain.jacobian_body(&q, &mut motions, &mut b);
            assert_eq!(a, b, "{} body Jacobian", robot.name());
        }
    }
}

#[test]
fn vector_motions_equal_the_generic_ones_bit_for_bit() {
    for robot in &robots() {
        let chain = robot.kinematic_chain.as_ref().unwrap();
        let n = robot.dof();
        for trial in 0..24 {
            let mut q = state(n, trial);
            if trial == 23 {
                q[0] = f64::NAN;
            }
            let (mut a, mut b) = (vec![[0.0; 3]; n], vec![[0.0; 3]; n]);
            chain.motions.fill_one(&q, &mut a);
            chain.motions.fill(&q, &mut b);
            let bits = |m: &[[f64; 3]]| m.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a), bits(&b), "{} motions", robot.name());
        }
    }
}

#[test]
fn the_vector_mass_matrix_equals_the_generic_kernel_bit_for_bit() {
    let mut checked = 0;
    for robot in &robots() {
        // (every robot here has inertias; the guard is for one that had none)
        let Some(chain) = robot.dynamics.as_ref().and_then(|d| d.kernel.as_ref()) else {
            continue;
        };
        checked += 1;
        let n = robot.dof();
        let mut motions = vec![[0.0; 3]; n];
        let mut scratch = vec![[0.0; super::dynamics::CRBA_SCRATCH]; n];
        let mut rows = vec![0.0; crba_vector_len(n)];
        for trial in 0..24 {
            let q = state(n, trial);
            let (mut a, mut b) = (vec![f64::NAN; n * n], vec![f64::NAN; n * n]);
            chain.crba_one(&q, &mut motions, &mut scratch, &mut rows, &mut a);
            chain.crba(&q, &mut motions, &mut scratch, &mut b);
            assert_eq!(a, b, "{} mass matrix", robot.name());
        }
    }
    assert_eq!(checked, 9);
}

// 3. Lanes = single call.

fn rows(n: usize, count: usize, seed: f64) -> Vec<f64> {
    (0..n * count)
        .map(|k| ((k as f64) * 0.731 + seed).sin() * 2.0)
        .collect()
}

#[test]
fn lanes_give_each_state_its_own_result() {
    let robot = load("ur5").unwrap();
    let chain = KinematicChain::of(&robot.screws_space, &robot.home).unwrap();
    let states: Vec<Vec<f64>> = (0..4)
        .map(|k| (0..6).map(|i| f64::from(k) - 0.5 * f64::from(i)).collect())
        .collect();
    let lanes: Vec<Lanes<4>> = (0..6).map(|i| Lanes(build(|k| states[k][i]))).collect();
    let mut j4 = vec![Lanes([0.0; 4]); 36];
    let t4 = chain.jacobian_body(&lanes, &mut [[Lanes([0.0; 4]); 3]; 6], &mut j4);
    for (k, q) in states.iter().enumerate() {
        let mut j = vec![0.0; 36];
        let t = chain.jacobian_body(q, &mut [[0.0; 3]; 6], &mut j);
        assert_eq!(t.p[0], t4.p[0].0[k]);
        for e in 0..36 {
            assert_eq!(j[e], j4[e].0[k]);
        }
    }
}

#[test]
fn every_plan_gives_each_item_its_single_call_bit_for_bit() {
    // Widths under, over and a multiple of four; the lanes take rows four values at a time.
    let robots = [
        load("ur5").unwrap(),
        mixed_robot(),
        random_chain(11),
        random_chain(3),
        random_chain(8),
    ];
    let g = Vector3::new(0.2, -0.1, -9.81);
    let f = Wrench::new(Vector3::new(0.3, 0.1, -0.2), Vector3::new(1.0, -2.0, 0.5));
    for r in &robots {
        let n = r.dof();
        // Not a multiple of the lanes (four or eight), more than one task, and over the threshold
        // for threads.
        let count = 4 * super::batch::TASK_ROWS + 7;
        let (mut q, dq, x) = (rows(n, count, 0.1), rows(n, count, 0.7), rows(n, count, 1.3));
        // One group of lanes beyond the polynomial sines' range (row 9, lane 1 of its group).
        q[9 * n + 1] = 3.0e5;
        let mut ws = r.workspace();
        for plan in [
            BatchPlan::default(),
            BatchPlan {
                simd: false,
                threads: true,
            },
            BatchPlan {
                simd: true,
                threads: false,
            },
        ] {
            let mut out = vec![0.0; count * 16];
            r.fk_batch_with_plan(&q, &mut out, plan).unwrap();
            let mut jac = vec![0.0; count * 6 * n];
            r.jacobian_batch_with_plan(&q, Frame::Body, &mut jac, plan).unwrap();
            let mut jac_s = vec![0.0; count * 6 * n];
            r.jacobian_batch_with_plan(&q, Frame::Space, &mut jac_s, plan).unwrap();
            let mut tau = vec![0.0; count * n];
            r.inverse_dynamics_batch_with_plan(&q, &dq, &x, &g, &f, &mut tau, plan)
                .unwrap();
            let mut mm = vec![0.0; count * n * n];
            r.mass_matrix_batch_with_plan(&q, &mut mm, plan).unwrap();
            let mut ddq = vec![0.0; count * n];
            r.forward_dynamics_batch_with_plan(&q, &dq, &x, &g, &f, &mut ddq, plan)
                .unwrap();
            // Every row and every entry: the lanes move rows in and out four at a time, with
            // partial blocks at the ends of rows and a partial group at the end of the batch.
            for k in 0..count {
                let row = |v: &[f64]| v[k * n..(k + 1) * n].to_vec();
                let t = r.fk(&row(&q)).unwrap().to_matrix();
                for e in 0..16 {
                    assert_eq!(out[k * 16 + e], t[(e / 4, e % 4)], "{} {plan:?} row {k}", r.name);
                }
                let j = r.jacobian(&row(&q), Frame::Body).unwrap();
                let j_s = r.jacobian(&row(&q), Frame::Space).unwrap();
                for e in 0..6 * n {
                    assert_eq!(jac[k * 6 * n + e], j[(e / n, e % n)], "{} {plan:?} row {k}", r.name);
                    assert_eq!(jac_s[k * 6 * n + e], j_s[(e / n, e % n)], "{} {plan:?} row {k}", r.name);
                }
                let mut one = vec![0.0; n];
                r.inverse_dynamics_into(&mut ws, &row(&q), &row(&dq), &row(&x), &g, &f, &mut one)
                    .unwrap();
                assert_eq!(&tau[k * n..(k + 1) * n], one.as_slice());
                let m = r.mass_matrix(&row(&q)).unwrap();
                assert_eq!(&mm[k * n * n..(k + 1) * n * n], m.as_slice());
                r.forward_dynamics_into(&mut ws, &row(&q), &row(&dq), &row(&x), &g, &f, &mut one)
                    .unwrap();
                assert_eq!(&ddq[k * n..(k + 1) * n], one.as_slice());
            }
        }
    }
}
