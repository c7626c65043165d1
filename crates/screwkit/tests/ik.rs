//! Inverse kinematics (MR Chapter 6): the damped solver's promises (limits, determinism,
//! honest failure, batches, the null-space pull) and the closed forms, with property tests.

use proptest::prelude::*;
use screwkit::ik::analytic::{planar_2r, planar_3r, ANALYTIC_TOLERANCE};
use screwkit::ik::IkOptions;
use screwkit::model::{load, Robot};
use screwkit::rigid::Se3;
use screwkit::Error;
use std::f64::consts::PI;

fn within_limits(robot: &Robot, q: &[f64]) -> bool {
    q.iter()
        .zip(robot.lower())
        .zip(robot.upper())
        .all(|((q, l), u)| q >= l && q <= u)
}

fn pose_error(robot: &Robot, q: &[f64], t: &Se3) -> (f64, f64) {
    let e = (robot.fk(q).unwrap().inverse() * *t).log();
    (e.w.norm(), e.v.norm())
}

/// A configuration inside the limits from numbers in [0, 1).
fn inside(robot: &Robot, u: &[f64]) -> Vec<f64> {
    robot
        .lower()
        .iter()
        .zip(robot.upper())
        .zip(u)
        .map(|((l, h), u)| {
            if l.is_finite() {
                l + u * (h - l)
            } else {
                -PI + 2.0 * PI * u
            }
        })
        .collect()
}

#[test]
fn solves_within_limits_and_tolerances() {
    for name in ["ur5", "panda", "planar_3r"] {
        let robot = load(name).unwrap();
        let n = robot.dof();
        for k in 0..20 {
            let u: Vec<f64> = (0..n).map(|i| ((k * 7 + i * 3) % 10) as f64 / 10.0 + 0.05).collect();
            let target = robot.fk(&inside(&robot, &u)).unwrap();
            let sol = robot.ik(&target, None, &IkOptions::default()).unwrap();
            assert!(sol.converged, "{name} #{k}: {sol:?}");
            assert!(within_limits(&robot, &sol.q), "{name} #{k}: {:?}", sol.q);
            let (ew, ev) = pose_error(&robot, &sol.q, &target);
            assert!(ew <= 1e-6 && ev <= 1e-6, "{name} #{k}: {ew} {ev}");
            assert!((ew - sol.error_omega).abs() < 1e-15 && (ev - sol.error_v).abs() < 1e-15);
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_answer_and_a_batch_matches_single_calls() {
    let robot = load("panda").unwrap();
    let targets: Vec<Se3> = (0..40)
        .map(|k| {
            robot
                .fk(&inside(
                    &robot,
                    &[0.1 + 0.02 * f64::from(k), 0.3, 0.7, 0.2, 0.5, 0.9, 0.4],
                ))
                .unwrap()
        })
        .collect();
    let opts = IkOptions {
        seed: 7,
        ..IkOptions::default()
    };
    let batch = robot.ik_batch(&targets, &[], &opts).unwrap();
    for (t, b) in targets.iter().zip(&batch) {
        let one = robot.ik(t, None, &opts).unwrap();
        assert_eq!(&one, b);
        assert_eq!(robot.ik(t, None, &opts).unwrap(), one);
    }
}

#[test]
fn an_unreachable_target_is_reported_with_the_best_guess() {
    let robot = load("ur5").unwrap();
    let far = Se3::from_parts(screwkit::rigid::So3::identity(), nalgebra::Vector3::new(3.0, 0.0, 0.5));
    let opts = IkOptions {
        restarts: 3,
        ..IkOptions::default()
    };
    let sol = robot.ik(&far, None, &opts).unwrap();
    assert!(!sol.converged);
    assert_eq!(sol.attempts, 4);
    assert!(within_limits(&robot, &sol.q));
    let (ew, ev) = pose_error(&robot, &sol.q, &far);
    assert!((ew - sol.error_omega).abs() < 1e-12 && (ev - sol.error_v).abs() < 1e-12);
    // The arm reaches about 1 m, so the best guess is at least 2 m short.
    assert!(ev > 1.5, "{ev}");
    match sol.into_result(&opts) {
        Err(Error::IkNotConverged { best, error_v, .. }) => {
            assert_eq!(best.len(), 6);
            assert!(error_v > 1.5);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn limits_are_respected_even_when_the_target_needs_them_broken() {
    // A target only reachable with joint 4 outside the Panda's range: the answer stays inside.
    let robot = load("panda").unwrap();
    let mut q = inside(&robot, &[0.5; 7]);
    q[3] = 0.5; // the Panda's joint 4 range is [−3.07, −0.07]
    let target = robot.fk(&q).unwrap();
    let sol = robot
        .ik(
            &target,
            None,
            &IkOptions {
                restarts: 5,
                ..IkOptions::default()
            },
        )
        .unwrap();
    assert!(within_limits(&robot, &sol.q), "{:?}", sol.q);
    let free = robot
        .ik(
            &target,
            None,
            &IkOptions {
                respect_limits: false,
                ..IkOptions::default()
            },
        )
        .unwrap();
    assert!(free.converged);
    assert!(
        free.q.iter().all(|x| x.abs() <= PI),
        "revolute angles wrap into (−π, π]: {:?}",
        free.q
    );
}

#[test]
fn the_rest_posture_pulls_a_redundant_arm_in_its_null_space() {
    let robot = load("panda").unwrap();
    let rest = inside(&robot, &[0.5; 7]);
    let goal = inside(&robot, &[0.6, 0.45, 0.55, 0.5, 0.4, 0.55, 0.7]);
    let target = robot.fk(&goal).unwrap();
    let start = inside(&robot, &[0.8, 0.2, 0.3, 0.7, 0.6, 0.3, 0.1]);
    let plain = robot.ik(&target, Some(&start), &IkOptions::default()).unwrap();
    let pulled = robot
        .ik(
            &target,
            Some(&start),
            &IkOptions {
                rest: Some(rest.clone()),
                ..IkOptions::default()
            },
        )
        .unwrap();
    assert!(plain.converged && pulled.converged);
    let dist = |q: &[f64]| q.iter().zip(&rest).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    assert!(
        dist(&pulled.q) < 0.5 * dist(&plain.q),
        "{} vs {}",
        dist(&pulled.q),
        dist(&plain.q)
    );
}

#[test]
fn bad_options_and_starts_are_errors() {
    let robot = load("ur5").unwrap();
    let t = robot.fk(&[0.1; 6]).unwrap();
    for opts in [
        IkOptions {
            tol_omega: 0.0,
            ..IkOptions::default()
        },
        IkOptions {
            tol_v: f64::NAN,
            ..IkOptions::default()
        },
        IkOptions {
            max_iterations: 0,
            ..IkOptions::default()
        },
        IkOptions {
            rest_gain: 2.0,
            ..IkOptions::default()
        },
        IkOptions {
            rest: Some(vec![0.0; 5]),
            ..IkOptions::default()
        },
    ] {
        assert!(robot.ik(&t, None, &opts).is_err(), "{opts:?}");
    }
    assert!(matches!(
        robot.ik(&t, Some(&[0.0; 5]), &IkOptions::default()),
        Err(Error::Shape { .. })
    ));
    assert!(matches!(
        robot.ik(&t, Some(&[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0]), &IkOptions::default()),
        Err(Error::NonFinite { .. })
    ));
    let starts = vec![vec![0.0; 6]; 2];
    assert!(robot.ik_batch(&[t, t, t], &starts, &IkOptions::default()).is_err());
}

#[test]
fn law_of_cosines_matches_the_robots_closed_form() {
    // The built-in planar 3R has unit links; its ik_all agrees with the law of cosines.
    let robot = load("planar_3r").unwrap();
    let q = [0.4, -1.1, 0.7];
    let t = robot.fk(&q).unwrap();
    let p = t.translation();
    let phi: f64 = q.iter().sum();
    let mut by_cosines = planar_3r(1.0, 1.0, 1.0, p.x, p.y, phi).unwrap();
    let mut by_screws = robot.ik_all(&t, true, ANALYTIC_TOLERANCE).unwrap();
    let key = |s: &[f64]| s[1];
    by_cosines.sort_by(|a, b| key(a).total_cmp(&key(b)));
    by_screws.sort_by(|a, b| key(a).total_cmp(&key(b)));
    assert_eq!(by_screws.len(), 2);
    for (a, b) in by_cosines.iter().zip(&by_screws) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < 1e-9, "{a:?} vs {b:?}");
        }
    }
    let two = load("planar_2r").unwrap();
    let t2 = two.fk(&[0.3, 1.2]).unwrap();
    // A pose fixes the 2R arm's elbow (its orientation is θ₁ + θ₂); a point leaves two.
    let sols = two.ik_all(&t2, true, ANALYTIC_TOLERANCE).unwrap();
    assert_eq!(sols.len(), 1);
    assert!((sols[0][0] - 0.3).abs() < 1e-9 && (sols[0][1] - 1.2).abs() < 1e-9);
    let p2 = t2.translation();
    assert_eq!(planar_2r(1.0, 1.0, p2.x, p2.y).unwrap().len(), 2);
    assert_eq!(planar_2r(1.0, 1.0, 2.0, 0.0).unwrap(), vec![[0.0, 0.0]]);
    assert!(planar_2r(-1.0, 1.0, 0.0, 0.0).is_err());
}

#[test]
fn ik_all_refuses_other_geometries() {
    let robot = load("panda").unwrap();
    let t = robot.fk(&[0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0]).unwrap();
    assert!(matches!(
        robot.ik_all(&t, true, ANALYTIC_TOLERANCE),
        Err(Error::Model { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// Every closed-form UR5 solution reaches the target, and away from singularities one of them
    /// is the configuration the target came from.
    #[test]
    fn ur5_closed_form_contains_the_source(u in proptest::collection::vec(0.0..1.0f64, 6)) {
        let robot = load("ur5").unwrap();
        let q: Vec<f64> = u.iter().map(|u| -PI + 2.0 * PI * u).collect();
        let t = robot.fk(&q).unwrap();
        let sols = robot.ik_all(&t, true, ANALYTIC_TOLERANCE).unwrap();
        for s in &sols {
            let (ew, ev) = pose_error(&robot, s, &t);
            prop_assert!(ew <= ANALYTIC_TOLERANCE && ev <= ANALYTIC_TOLERANCE);
            prop_assert!(within_limits(&robot, s));
        }
        // At a singularity one member stands for a family of solutions, so only away from them
        // must the source itself be among the solutions, and all 8 be there.
        if !robot.is_singular(&q, 1e-3).unwrap() {
            let wrapped = |a: f64, b: f64| ((a - b + PI).rem_euclid(2.0 * PI) - PI).abs();
            prop_assert!(sols.iter().any(|s| s.iter().zip(&q).all(|(a, b)| wrapped(*a, *b) < 1e-6)), "{q:?} not in {sols:?}");
            prop_assert!((1..=8).contains(&sols.len()));
        }
    }
}

#[test]
fn ur5_closed_form_is_complete() {
    // Not every pose has all 8 solutions (a wrist flip can put the elbow out of reach), but most
    // do; where there are fewer, the numerical solver from many random starts finds no other.
    let robot = load("ur5").unwrap();
    let mut counts = [0usize; 9];
    let mut checked = 0;
    let free = IkOptions {
        restarts: 0,
        respect_limits: false,
        ..IkOptions::default()
    };
    let wrapped = |a: f64, b: f64| ((a - b + PI).rem_euclid(2.0 * PI) - PI).abs();
    for k in 0..300u32 {
        let u: Vec<f64> = (0..6u32)
            .map(|i| f64::from((k * 7919 + i * 104_729) % 1000) / 1000.0)
            .collect();
        let q: Vec<f64> = u.iter().map(|u| -PI + 2.0 * PI * u).collect();
        let t = robot.fk(&q).unwrap();
        let sols = robot.ik_all(&t, false, ANALYTIC_TOLERANCE).unwrap();
        counts[sols.len()] += 1;
        if sols.len() < 8 && checked < 10 && !robot.is_singular(&q, 1e-3).unwrap() {
            checked += 1;
            for j in 0..40u32 {
                let q0: Vec<f64> = (0..6u32)
                    .map(|i| -PI + 2.0 * PI * f64::from((j * 31 + i * 17) % 40) / 40.0)
                    .collect();
                let s = robot.ik(&t, Some(&q0), &free).unwrap();
                if s.converged {
                    let known = sols
                        .iter()
                        .any(|a| a.iter().zip(&s.q).all(|(x, y)| wrapped(*x, *y) < 1e-4));
                    assert!(known, "{:?} solves {q:?} but is not among {sols:?}", s.q);
                }
            }
        }
    }
    assert_eq!(counts[0], 0, "{counts:?}");
    assert!(checked == 10 && counts[8] >= 200, "{counts:?}");
}
