//! Chapter 4: robot models — the immutable [`Robot`] (home pose M, screw axes, link frames,
//! inertias, joint types and limits), its scratch [`Workspace`], and importers from URDF and
//! Denavit-Hartenberg tables.

mod builtin;
mod dh;
pub(crate) mod robot;
pub mod samples;
pub mod urdf;

pub use builtin::{load, names};
pub use dh::{DhConvention, DhRow};
pub use robot::{Frame, Robot, RobotDescription, Workspace, MODEL_TOLERANCE};

use nalgebra::{Matrix3, Vector3};

/// The kinds of joint a serial chain is made of (MR §2.2; one degree of freedom each).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// A rotation about an axis; its screw axis has ‖ω‖ = 1 and pitch 0.
    Revolute,
    /// A revolute joint without limits (URDF `continuous`).
    Continuous,
    /// A translation along an axis; its screw axis has ω = 0 and ‖v‖ = 1.
    Prismatic,
}

impl JointKind {
    /// The name used in URDF and in the Python API: `"revolute"`, `"continuous"`, `"prismatic"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        }
    }

    /// The kind of a name as [`JointKind::name`] gives it.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "revolute" => Some(JointKind::Revolute),
            "continuous" => Some(JointKind::Continuous),
            "prismatic" => Some(JointKind::Prismatic),
            _ => None,
        }
    }
}

/// The mass properties of one rigid body: mass, centre of mass and rotational inertia about the
/// centre of mass, both expressed in the body's reference frame (MR §8.2.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyInertia {
    /// Mass m ≥ 0 (kg).
    pub mass: f64,
    /// Centre of mass in the body's frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, in the axes of the body's frame (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl BodyInertia {
    /// No mass at all.
    #[must_use]
    pub fn zero() -> Self {
        BodyInertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }
}
