//! Replays every input kept in `fuzz/regressions/<target>/` through the same function the
//! `cargo fuzz` target of that name calls (`fuzz/src/lib.rs`, included here), on stable: the
//! crashes the fuzzers found (and the hand-written inputs beside them) stay fixed in `make test`.
//!
//! Each target's function panics if the contract breaks (a panic in screwkit, an error without a
//! message, a result that breaks its invariant); each input must also finish within
//! `TIME_LIMIT`, so an input that once hung the fuzzer fails here if it hangs again.

#[allow(unreachable_pub, dead_code)]
#[path = "../../../fuzz/src/lib.rs"]
mod targets;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use targets::{Outcome, TARGETS};

/// The longest one input may take (debug build).
const TIME_LIMIT: Duration = Duration::from_secs(20);

fn regressions() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions")
}

fn inputs(target: &str) -> Vec<PathBuf> {
    let dir = regressions().join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')))
        .collect();
    files.sort();
    files
}

/// Replays a target's inputs; returns how many it answered, refused and skipped.
fn replay(target: &str) -> [usize; 3] {
    let run = TARGETS.iter().find(|(n, _)| *n == target).expect("a known target").1;
    let files = inputs(target);
    assert!(!files.is_empty(), "no inputs in fuzz/regressions/{target}");
    let mut counts = [0; 3];
    for f in &files {
        let data = std::fs::read(f).unwrap();
        let start = Instant::now();
        let outcome = run(&data);
        let took = start.elapsed();
        assert!(took <= TIME_LIMIT, "{}: took {took:?}", f.display());
        counts[match outcome {
            Outcome::Answered => 0,
            Outcome::Refused => 1,
            Outcome::Skipped => 2,
        }] += 1;
    }
    counts
}

#[test]
fn every_target_has_a_regression_folder() {
    let mut dirs: Vec<String> = std::fs::read_dir(regressions())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && n != "README.md")
        .collect();
    dirs.sort();
    let mut names: Vec<String> = TARGETS.iter().map(|(n, _)| (*n).to_owned()).collect();
    names.sort();
    assert_eq!(dirs, names);
}

#[test]
fn urdf_bytes_regressions() {
    let [answered, refused, _] = replay("urdf_bytes");
    assert!(answered >= 1 && refused >= 1, "{answered} answered, {refused} refused");
}

#[test]
fn urdf_mutate_regressions() {
    let [answered, refused, _] = replay("urdf_mutate");
    assert!(answered >= 1 && refused >= 1, "{answered} answered, {refused} refused");
}

#[test]
fn constructors_regressions() {
    let [answered, refused, _] = replay("constructors");
    assert!(answered >= 1 && refused >= 1, "{answered} answered, {refused} refused");
}

#[test]
fn rigid_log_regressions() {
    let [answered, _, _] = replay("rigid_log");
    assert!(answered >= 1, "{answered} answered");
}

#[test]
fn ik_regressions() {
    let [answered, refused, _] = replay("ik");
    assert!(answered >= 1 && refused >= 1, "{answered} answered, {refused} refused");
}

// --- the bugs the fuzzers found, each also kept as an input in fuzz/regressions/ -------------

use nalgebra::{Matrix3, Vector3};
use screwkit::ik::IkOptions;
use screwkit::model::{load, Frame, Robot, RobotDescription};
use screwkit::rigid::{orthogonality_error, Se3, So3, Twist};
use screwkit::Error;

/// rigid_log, crash-2e2d7996…: the SVD of a matrix with an entry of 1.1e307 overflowed and
/// `So3::project` returned NaN (so did `so3.project`, `se3.project` and `mr.ProjectToSO3`).
#[test]
fn so3_project_of_entries_near_overflow_or_subnormal_is_a_rotation() {
    let mut m = Matrix3::identity();
    m[(1, 0)] = -1.107e307;
    for m in [
        m,
        Matrix3::identity() * 1e300,
        Matrix3::identity() * 1e-310,
        Matrix3::from_element(f64::MAX),
    ] {
        let r = So3::project("M", &m).unwrap();
        assert!(
            orthogonality_error(r.matrix()) < 1e-12 && r.matrix().determinant() > 0.0,
            "{m} -> {}",
            r.matrix()
        );
    }
    // scaling does not change the answer
    let m = Matrix3::new(0.9, -0.2, 0.1, 0.3, 1.1, 0.0, -0.1, 0.05, 0.95);
    let (a, b) = (So3::project("M", &m).unwrap(), So3::project("M", &(m * 1e305)).unwrap());
    assert!((a.matrix() - b.matrix()).amax() < 1e-14);
}

/// constructors, crash-1474b368…: `Robot::new` accepted a home pose of NaN (`Se3::exp` of a NaN
/// twist), and NaN link frames passed the product check (NaN > tol is false).
#[test]
fn robot_new_refuses_a_home_pose_or_link_frames_with_nan() {
    let nan = Se3::exp(&Twist::new(Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros()));
    let screws = vec![Twist::new(Vector3::z(), Vector3::zeros())];
    let e = Robot::new(RobotDescription {
        screws: screws.clone(),
        ..RobotDescription::new("nan", nan, Frame::Space)
    })
    .unwrap_err();
    assert!(matches!(e, Error::NonFinite { what: "home", .. }), "{e:?}");
    let e = Robot::new(RobotDescription {
        screws,
        link_frames: Some(vec![nan, nan]),
        ..RobotDescription::new("nan frames", Se3::identity(), Frame::Space)
    })
    .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFinite {
                what: "link_frames",
                ..
            }
        ),
        "{e:?}"
    );
}

/// ik, crash-1999f6c3…: `ik_all` answered NaN joint values for a target of NaN, and `ik` a
/// guess; both, and `ik_batch`, now refuse it.
#[test]
fn ik_refuses_a_target_with_nan() {
    let ur5 = load("ur5").unwrap();
    let nan = Se3::exp(&Twist::new(Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros()));
    let opts = IkOptions::default();
    let e = ur5.ik_all(&nan, true, 1e-9).unwrap_err();
    assert!(matches!(e, Error::NonFinite { what: "T_sd", .. }), "{e:?}");
    let e = ur5.ik(&nan, None, &opts).unwrap_err();
    assert!(matches!(e, Error::NonFinite { what: "T_sd", .. }), "{e:?}");
    let ok = ur5.fk(&[0.1; 6]).unwrap();
    let e = ur5.ik_batch(&[ok, nan], &[], &opts).unwrap_err();
    assert!(matches!(e, Error::InBatch { index: 1, .. }), "{e:?}");
}

/// constructors, crash-ca5ebb70…: M at x = −1.8e308 with finite screws in both frames, whose
/// compiled chain overflowed: fk(0) was inf.
#[test]
fn robot_new_refuses_a_model_whose_home_overflows() {
    let w = Vector3::z();
    let p = Vector3::new(-f64::MAX, 0.0, 0.0);
    let screws = vec![Twist::new(w, -w.cross(&(p * 0.5)))];
    let home = Se3::from_parts(So3::exp(&Vector3::new(0.3, 0.2, 0.1)), p);
    match Robot::new(RobotDescription {
        screws,
        ..RobotDescription::new("far", home, Frame::Space)
    }) {
        Ok(r) => assert!(r.fk(&[0.0]).unwrap().to_matrix().iter().all(|x| x.is_finite())),
        Err(e) => assert!(e.to_string().contains("overflow"), "{e}"),
    }
}

/// constructors, crash-db0bd6c2…: finite screws (v ≈ 1e292) and a finite M (p ≈ 1.5e308) whose
/// body-frame screws [Ad_M⁻¹] S overflow to inf and NaN were accepted, and fk(0) was inf.
#[test]
fn robot_new_refuses_screws_that_overflow_in_the_other_frame() {
    let w = Vector3::new(0.0, -0.823_080_879_011_505_5, 0.567_924_173_288_694_9);
    let screws = vec![Twist::new(
        w,
        Vector3::new(9.979_201_547_673_6e291, -4.117_450_256_343_038, -5.967_336_372_833_415),
    )];
    let rotation = So3::exp(&(Vector3::x() * 0.823_080_879_011_505_5_f64.atan2(0.567_924_173_288_694_9)));
    let home = Se3::from_parts(
        rotation,
        Vector3::new(7.25, 1.479_646_845_635_423_7e308, -1.020_953_387_443_443e308),
    );
    let e = Robot::new(RobotDescription {
        screws,
        ..RobotDescription::new("overflow", home, Frame::Space)
    })
    .unwrap_err();
    assert!(
        e.to_string().contains("overflows when expressed in the other frame"),
        "{e}"
    );
}

/// ik, crash-4cb17c46…: for a finite target 1e300 away, the UR closed form gave candidates of
/// NaN, whose NaN errors passed the `ew > tol || ev > tol` filter; `ik_all` answered them. And
/// crash-3ecbe855…: a target at (0, 1.8e308, 1.8e308) gave `ik` an error ‖v_b‖ of NaN. A target
/// whose position's norm overflows is now refused by all three.
#[test]
fn ik_refuses_a_target_out_of_floating_point_reach() {
    let ur5 = load("ur5").unwrap();
    let opts = IkOptions::default();
    for p in [
        Vector3::new(6.3e-22, -1.375_821_026_829_817_8e120, 1e300),
        Vector3::new(0.0, f64::MAX, f64::MAX),
    ] {
        let far = Se3::from_parts(So3::identity(), p);
        for e in [
            ur5.ik_all(&far, true, 1e-9).unwrap_err(),
            ur5.ik(&far, None, &opts).unwrap_err(),
        ] {
            assert!(matches!(e, Error::InvalidArgument { what: "T_sd", .. }), "{e:?}");
        }
    }
    // 1e150 away is refused by neither: ik gives up, ik_all finds nothing
    let far = Se3::from_parts(So3::identity(), Vector3::new(0.0, 0.0, 1e150));
    assert!(ur5.ik_all(&far, true, 1e-9).unwrap().is_empty());
    let sol = ur5.ik(&far, None, &opts).unwrap();
    assert!(
        !sol.converged && sol.error_v.is_finite() && sol.error_v > 1e149,
        "{sol:?}"
    );
}

/// constructors, crash-2c2659dc…: with `allow_unnormalized`, a revolute joint of ‖ω‖ = 1e-16 was
/// accepted (the rule was ω ≠ 0) and fk(0) missed M by 4.8e-7.
#[test]
fn robot_new_refuses_a_revolute_axis_of_no_length() {
    let tiny = Twist::new(Vector3::from_element(1e-16), Vector3::from_element(1e-16));
    let e = Robot::new(RobotDescription {
        screws: vec![tiny],
        joint_kinds: Some(vec![screwkit::model::JointKind::Revolute]),
        allow_unnormalized: true,
        ..RobotDescription::new("tiny", Se3::identity(), Frame::Space)
    })
    .unwrap_err();
    assert!(e.to_string().contains("screw axis 1"), "{e}");
}
