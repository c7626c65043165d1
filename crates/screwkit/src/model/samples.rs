//! Sample robots for tests, benchmarks and examples: chains that exercise every kind of joint
//! (revolute, prismatic, helical, an unnormalised screw), a first joint that slides, and seeded
//! random chains of any length, each with link frames and rigid-body inertias, so that every
//! algorithm (kinematics and dynamics, book form and compiled kernels) runs on them.
//!
//! # Example
//! ```
//! use screwkit::model::samples;
//! let r = samples::random_chain(12);
//! assert_eq!(r.dof(), 12);
//! let m = r.mass_matrix(&vec![0.3; 12]).unwrap();
//! assert!((&m - m.transpose()).amax() < 1e-12);
//! assert_eq!(samples::mixed_robot().dof(), 5);
//! assert_eq!(samples::sliding_first_robot().dof(), 4);
//! // Physically valid inertias: nothing to warn about.
//! assert!(r.warnings().is_empty() && samples::mixed_robot().warnings().is_empty());
//! ```

use super::{Frame, Robot, RobotDescription};
use crate::rigid::{Se3, So3, Twist};
use nalgebra::{Matrix6, Vector3, Vector6};

/// A chain with every kind of joint: revolute, prismatic, helical, one unnormalised screw.
#[must_use]
pub fn mixed_robot() -> Robot {
    let screws = vec![
        Twist::new(Vector3::new(0.0, 0.0, 1.0), Vector3::zeros()),
        Twist::new(Vector3::zeros(), Vector3::new(0.6, 0.0, 0.8)),
        Twist::new(Vector3::new(0.0, 0.6, 0.8), Vector3::new(0.3, -0.4, 0.35)),
        Twist::new(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.2, 0.1, -0.3)),
        Twist::new(Vector3::new(0.0, 2.0, 0.0), Vector3::new(0.0, 0.0, 1.0)),
    ];
    chain_of(screws)
}

/// The mixed robot's joints with the prismatic one first, then the unnormalised one: the
/// mass matrix's sums sit in joint 0's frame, where a first joint that slides or screws
/// needs its link's first moment and mass.
#[must_use]
pub fn sliding_first_robot() -> Robot {
    let screws = vec![
        Twist::new(Vector3::zeros(), Vector3::new(0.6, 0.0, 0.8)),
        Twist::new(Vector3::new(0.0, 2.0, 0.0), Vector3::new(0.0, 0.0, 1.0)),
        Twist::new(Vector3::new(0.0, 0.6, 0.8), Vector3::new(0.3, -0.4, 0.35)),
        Twist::new(Vector3::new(0.0, 0.0, 1.0), Vector3::zeros()),
    ];
    chain_of(screws)
}

/// A chain of `n` joints, mostly revolute, about seeded random axes.
///
/// # Panics
/// For `n = 0`: a robot has at least one joint.
#[must_use]
pub fn random_chain(n: usize) -> Robot {
    let screws = (0..n)
        .map(|i| {
            let x = i as f64;
            let w = Vector3::new((1.3 * x).sin(), (0.7 * x + 1.0).cos(), 0.5).normalize();
            let p = Vector3::new(0.1 * x, (0.3 * x).sin(), 0.05 * x);
            if i % 7 == 3 {
                Twist::new(Vector3::zeros(), w)
            } else {
                Twist::new(w, -w.cross(&p))
            }
        })
        .collect();
    chain_of(screws)
}

/// A robot with these space screws, link frames whose product is M and box-like inertias
/// (principal moments that meet the triangle inequality) away from the frames' origins.
fn chain_of(screws: Vec<Twist>) -> Robot {
    let n = screws.len();
    let home = Se3::from_parts(So3::exp(&Vector3::new(0.2, -0.1, 0.4)), Vector3::new(0.5, 0.3, 0.9));
    let mut frames: Vec<Se3> = (0..n)
        .map(|i| {
            let x = (i % 5) as f64;
            Se3::from_parts(
                So3::exp(&Vector3::new(0.3 * x - 0.5, 0.2, -0.1 * x)),
                Vector3::new(0.1, -0.05 * x, 0.2),
            )
        })
        .collect();
    let so_far = frames.iter().fold(Se3::identity(), |t, f| t * *f);
    frames.push(so_far.inverse() * home);
    let inertias = (0..n)
        .map(|i| {
            let x = (i % 5) as f64;
            let g_c = Matrix6::from_diagonal(&Vector6::new(0.02 + 0.002 * x, 0.03, 0.015, 1.5 + x, 1.5 + x, 1.5 + x));
            let t = Se3::from_parts(
                So3::exp(&Vector3::new(0.1, -0.3 * x, 0.2)),
                Vector3::new(0.05, 0.02 * x, -0.1),
            );
            t.adjoint().transpose() * g_c * t.adjoint()
        })
        .collect();
    Robot::new(RobotDescription {
        screws,
        allow_unnormalized: true,
        link_frames: Some(frames),
        inertias: Some(inertias),
        ..RobotDescription::new(&format!("chain{n}"), home, Frame::Space)
    })
    .unwrap_or_else(|e| unreachable!("a sample robot is valid: {e}"))
}

/// The kinematics alone of `robot` (its screw axes in {s}, joint kinds and home pose; no link
/// frames, no inertias), for the errors of the dynamics on a robot without inertias.
///
/// ```
/// use screwkit::model::{load, samples};
/// let bare = samples::kinematics_only(&load("panda").unwrap());
/// assert!(bare.mass_matrix(&[0.0; 7]).is_err());
/// ```
///
/// # Panics
/// Never for a robot that was itself valid.
#[must_use]
pub fn kinematics_only(robot: &Robot) -> Robot {
    Robot::new(RobotDescription {
        screws: robot.screws_space().to_vec(),
        joint_kinds: Some(robot.joint_kinds().to_vec()),
        allow_unnormalized: true,
        ..RobotDescription::new(robot.name(), *robot.home(), Frame::Space)
    })
    .expect("the screw axes of a valid robot make a valid robot")
}
