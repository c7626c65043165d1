//! Robots shipped with screwkit: no files, no network. Each function's doc says where its numbers
//! come from.

// The numbers are written exactly as their sources print them, digit for digit, so that they can
// be checked against those sources; separators would break that.
#![allow(clippy::unreadable_literal)]

use super::{DhConvention, DhRow, Frame, JointKind, Robot, RobotDescription};
use crate::error::{Error, Result};
use crate::rigid::{Se3, So3, SpatialInertia, Twist};
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};
use std::f64::consts::{FRAC_PI_2, PI};

/// The names [`load`] knows.
#[must_use]
pub fn names() -> &'static [&'static str] {
    &["panda", "planar_2r", "planar_3r", "three_link", "ur5"]
}

/// A built-in robot by name (see [`names`]).
///
/// # Errors
/// [`Error::InvalidArgument`] for an unknown name, listing the known ones.
///
/// # Example
/// ```
/// let ur5 = screwkit::model::load("ur5").unwrap();
/// assert_eq!(ur5.dof(), 6);
/// ```
pub fn load(name: &str) -> Result<Robot> {
    match name {
        "ur5" => ur5(),
        "panda" => panda(),
        "planar_2r" => planar(2),
        "planar_3r" => planar(3),
        "three_link" => three_link(),
        _ => Err(Error::InvalidArgument {
            what: "name",
            reason: format!(
                "no built-in robot {name:?}; the built-in robots are {}",
                names().join(", ")
            ),
        }),
    }
}

/// A 4×4 transformation from its rows (row-major literal).
fn t(rows: [[f64; 4]; 3]) -> Se3 {
    let mut m = Matrix4::identity();
    for (i, r) in rows.iter().enumerate() {
        for (j, &x) in r.iter().enumerate() {
            m[(i, j)] = x;
        }
    }
    Se3::from_matrix_unchecked(&m)
}

fn twist(x: [f64; 6]) -> Twist {
    Twist::from_vector(&Vector6::from_column_slice(&x))
}

fn diag6(x: [f64; 6]) -> Matrix6<f64> {
    Matrix6::from_diagonal(&Vector6::from_column_slice(&x))
}

fn home_of(frames: &[Se3]) -> Se3 {
    frames.iter().fold(Se3::identity(), |a, f| a * *f)
}

/// The Universal Robots UR5 as in the Modern Robotics course files (the UR5 of the book's
/// Example 4.5, with the dynamics its simulation files use): link frames M_{i−1,i} at the links'
/// centres of mass, spatial inertias G_i, space screw axes S_i, end-effector at the tool flange
/// (x along the flange's x, z out of the flange). Those numbers are the UR5 URDF's (joint
/// origins, masses and diagonal inertias), so FK and Jacobians agree with it to rounding.
/// Joint limits are the URDF's: ±2π, the elbow ±π.
#[allow(clippy::too_many_lines)] // one literal table per book list (Mlist, Glist, Slist)
fn ur5() -> Result<Robot> {
    let frames = vec![
        t([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.089159]]),
        t([[0.0, 0.0, 1.0, 0.28], [0.0, 1.0, 0.0, 0.13585], [-1.0, 0.0, 0.0, 0.0]]),
        t([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, -0.1197], [0.0, 0.0, 1.0, 0.395]]),
        t([[0.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.14225]]),
        t([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.093], [0.0, 0.0, 1.0, 0.0]]),
        t([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.09465]]),
        t([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0823], [0.0, -1.0, 0.0, 0.0]]),
    ];
    let inertias = vec![
        diag6([0.010267495893, 0.010267495893, 0.00666, 3.7, 3.7, 3.7]),
        diag6([0.22689067591, 0.22689067591, 0.0151074, 8.393, 8.393, 8.393]),
        diag6([0.049443313556, 0.049443313556, 0.004095, 2.275, 2.275, 2.275]),
        diag6([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
        diag6([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
        diag6([0.0171364731454, 0.0171364731454, 0.033822, 0.1879, 0.1879, 0.1879]),
    ];
    let screws = vec![
        twist([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
        twist([0.0, 1.0, 0.0, -0.089159, 0.0, 0.0]),
        twist([0.0, 1.0, 0.0, -0.089159, 0.0, 0.425]),
        twist([0.0, 1.0, 0.0, -0.089159, 0.0, 0.81725]),
        twist([0.0, 0.0, -1.0, -0.10915, 0.81725, 0.0]),
        twist([0.0, 1.0, 0.0, 0.005491, 0.0, 0.81725]),
    ];
    let two_pi = 2.0 * PI;
    Robot::new(RobotDescription {
        screws,
        home: home_of(&frames),
        link_frames: Some(frames),
        inertias: Some(inertias),
        lower: Some(vec![-two_pi, -two_pi, -PI, -two_pi, -two_pi, -two_pi]),
        upper: Some(vec![two_pi, two_pi, PI, two_pi, two_pi, two_pi]),
        // Universal Robots' ratings for the UR5 (as in its ROS description): 150 N·m at the
        // shoulder and elbow, 28 N·m at the wrist, 3.15 rad/s at every joint.
        velocity_limits: Some(vec![3.15; 6]),
        effort_limits: Some(vec![150.0, 150.0, 150.0, 28.0, 28.0, 28.0]),
        joint_names: Some(
            [
                "shoulder_pan_joint",
                "shoulder_lift_joint",
                "elbow_joint",
                "wrist_1_joint",
                "wrist_2_joint",
                "wrist_3_joint",
            ]
            .map(String::from)
            .to_vec(),
        ),
        link_names: Some(
            [
                "shoulder_link",
                "upper_arm_link",
                "forearm_link",
                "wrist_1_link",
                "wrist_2_link",
                "wrist_3_link",
                "tool0",
            ]
            .map(String::from)
            .to_vec(),
        ),
        ..RobotDescription::new("ur5", Se3::identity(), Frame::Space)
    })
}

/// A link's `<inertial>` as a URDF prints it, in the link's own frame: mass, centre of mass and
/// (ixx, ixy, ixz, iyy, iyz, izz) about the centre of mass, as the spatial inertia G_i in that
/// frame (MR eq. 8.42: the centre of mass is off the frame's origin).
fn urdf_inertial(mass: f64, com: [f64; 3], i: [f64; 6]) -> Matrix6<f64> {
    let i_c = Matrix3::new(i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5]);
    SpatialInertia {
        mass,
        com: Vector3::from(com),
        i_c,
    }
    .matrix()
}

/// The Franka Emika Panda arm, without a hand, from the modified DH parameters and joint limits
/// of Franka's published robot description: a = (0, 0, 0, 0.0825, −0.0825, 0, 0.088) m,
/// d = (0.333, 0, 0.316, 0, 0.384, 0, 0) m, α = (0, −π/2, π/2, π/2, −π/2, π/2, π/2), and the
/// flange 0.107 m along z of frame 7 (the end-effector, URDF link `panda_link8`). The DH frames
/// are the URDF's link frames, so each G_i is the `<inertial>` of `panda_link{i}` in
/// example-robot-data's `panda_description/urdf/panda.urdf` (masses, centres of mass and
/// inertias digit for digit; `panda_link8` is massless), in frame i.
fn panda() -> Result<Robot> {
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let alpha = [0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2];
    let rows: Vec<DhRow> = (0..7)
        .map(|i| DhRow {
            a: a[i],
            alpha: alpha[i],
            d: d[i],
            theta: 0.0,
        })
        .collect();
    let flange = Se3::from_parts(So3::identity(), Vector3::new(0.0, 0.0, 0.107));
    let r = Robot::from_dh(&rows, DhConvention::Modified, None, Some(flange))?;
    Robot::new(RobotDescription {
        screws: r.screws_space().to_vec(),
        link_frames: r.link_frames().map(<[Se3]>::to_vec),
        inertias: Some(vec![
            urdf_inertial(
                4.970684,
                [0.003875, 0.002081, -0.04762],
                [0.70337, -0.000139, 0.006772, 0.70661, 0.019169, 0.009117],
            ),
            urdf_inertial(
                0.646926,
                [-0.003141, -0.02872, 0.003495],
                [0.007962, -0.003925, 0.010254, 0.02811, 0.000704, 0.025995],
            ),
            urdf_inertial(
                3.228604,
                [2.7518e-02, 3.9252e-02, -6.6502e-02],
                [0.037242, -0.004761, -0.011396, 0.036155, -0.012805, 0.01083],
            ),
            urdf_inertial(
                3.587895,
                [-5.317e-02, 1.04419e-01, 2.7454e-02],
                [0.025853, 0.007796, -0.001332, 0.019552, 0.008641, 0.028323],
            ),
            urdf_inertial(
                1.225946,
                [-1.1953e-02, 4.1065e-02, -3.8437e-02],
                [0.035549, -0.002117, -0.004037, 0.029474, 0.000229, 0.008627],
            ),
            urdf_inertial(
                1.666555,
                [6.0149e-02, -1.4117e-02, -1.0517e-02],
                [0.001964, 0.000109, -0.001158, 0.004354, 0.000341, 0.005433],
            ),
            urdf_inertial(
                0.735522,
                [1.0517e-02, -4.252e-03, 6.1597e-02],
                [0.012516, -0.000428, -0.001196, 0.010027, -0.000741, 0.004815],
            ),
        ]),
        lower: Some(vec![-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]),
        upper: Some(vec![2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]),
        // Franka's published joint speed and torque limits.
        velocity_limits: Some(vec![2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]),
        effort_limits: Some(vec![87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]),
        joint_names: Some((1..=7).map(|i| format!("panda_joint{i}")).collect()),
        link_names: Some((1..=8).map(|i| format!("panda_link{i}")).collect()),
        ..RobotDescription::new("panda", *r.home(), Frame::Space)
    })
}

/// A planar nR arm in the x-y plane (MR Example 4.1 with unit links): revolute joints about ẑ at
/// x = 0, 1, …, n − 1, the end-effector at x = n. Each link is a uniform 1 kg rod of 1 m along x,
/// its frame at the rod's centre: G_i = diag(0, 1/12, 1/12, 1, 1, 1) (a thin rod's inertia,
/// mL²/12 about its centre).
fn planar(n: usize) -> Result<Robot> {
    let z = Vector3::z();
    let screws = (0..n)
        .map(|i| Twist::new(z, Vector3::new(0.0, -(i as f64), 0.0)))
        .collect();
    let mut frames = vec![Se3::from_parts(So3::identity(), Vector3::new(0.5, 0.0, 0.0))];
    frames.extend((1..n).map(|_| Se3::from_parts(So3::identity(), Vector3::x())));
    frames.push(Se3::from_parts(So3::identity(), Vector3::new(0.5, 0.0, 0.0)));
    let rod = diag6([0.0, 1.0 / 12.0, 1.0 / 12.0, 1.0, 1.0, 1.0]);
    Robot::new(RobotDescription {
        screws,
        home: home_of(&frames),
        link_frames: Some(frames),
        inertias: Some(vec![rod; n]),
        ..RobotDescription::new(&format!("planar_{n}r"), Se3::identity(), Frame::Space)
    })
}

/// The 3-link robot of the book library's dynamics examples (`InverseDynamics`, `MassMatrix`, …
/// in `modern_robotics` 1.1.1), with its numbers as printed there: M_{i−1,i}, G_i and S_i.
/// Its first screw axis is not normalised (ω = (1, 0, 1)), as in the original.
fn three_link() -> Result<Robot> {
    let frames = vec![
        t([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.089159]]),
        t([[0.0, 0.0, 1.0, 0.28], [0.0, 1.0, 0.0, 0.13585], [-1.0, 0.0, 0.0, 0.0]]),
        t([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, -0.1197], [0.0, 0.0, 1.0, 0.395]]),
        t([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.14225]]),
    ];
    let inertias = vec![
        diag6([0.010267, 0.010267, 0.00666, 3.7, 3.7, 3.7]),
        diag6([0.22689, 0.22689, 0.0151074, 8.393, 8.393, 8.393]),
        diag6([0.0494433, 0.0494433, 0.004095, 2.275, 2.275, 2.275]),
    ];
    let screws = vec![
        twist([1.0, 0.0, 1.0, 0.0, 1.0, 0.0]),
        twist([0.0, 1.0, 0.0, -0.089, 0.0, 0.0]),
        twist([0.0, 1.0, 0.0, -0.089, 0.0, 0.425]),
    ];
    Robot::new(RobotDescription {
        screws,
        home: home_of(&frames),
        link_frames: Some(frames),
        inertias: Some(inertias),
        joint_kinds: Some(vec![JointKind::Revolute; 3]),
        allow_unnormalized: true,
        ..RobotDescription::new("three_link", Se3::identity(), Frame::Space)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn every_builtin_loads() {
        for name in names() {
            let r = load(name).unwrap();
            assert_eq!(r.name(), *name);
        }
        assert!(load("r2d2").is_err());
    }

    #[test]
    fn ur5_home_is_the_book_example_4_5() {
        // MR Example 4.5: at home the flange sits at (L1 + L2, W1 + W2, H1 − H2) with the book's
        // rounded dimensions L1 = 0.425, L2 = 0.392, W1 = 0.109, W2 = 0.082, H1 = 0.089,
        // H2 = 0.095, and R = [[−1, 0, 0], [0, 0, 1], [0, 1, 0]].
        let m = load("ur5").unwrap().home().to_matrix();
        let expected = Matrix4::new(
            -1.0, 0.0, 0.0, 0.817, 0.0, 0.0, 1.0, 0.191, 0.0, 1.0, 0.0, -0.006, 0.0, 0.0, 0.0, 1.0,
        );
        assert_relative_eq!(m, expected, epsilon = 1e-3);
    }
}
