//! Chapter 4: robot models — the immutable [`Robot`] (home pose M, screw axes, link frames,
//! inertias, joint types and limits), its scratch [`Workspace`], and importers from URDF and
//! Denavit-Hartenberg tables.
//!
//! A model that loads but has something a user should know about (an inertia that is not
//! physically valid, see the policy on [`SpatialInertia`]) says so in [`Robot::warnings`].

mod book_lists;
mod builtin;
mod dh;
pub(crate) mod robot;
pub mod samples;
pub mod urdf;
mod warning;
mod workspace;

pub use crate::rigid::{InertiaDefect, SpatialInertia, INERTIA_ROUNDING_TOLERANCE, INERTIA_TOLERANCE};
pub use builtin::{load, names};
pub use dh::{DhConvention, DhRow};
pub use robot::{Frame, Robot, RobotDescription, MODEL_TOLERANCE};
pub use warning::{Doubt, LoadedBecause, ModelWarning};
pub(crate) use workspace::DerivativeLink;
pub use workspace::Workspace;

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
/// centre of mass, in the body's frame (MR §8.2.1).
///
/// The former name of [`SpatialInertia`], kept so that code written against it still compiles: it
/// is the same type (its rotational inertia, once the field `inertia`, is now `i_c`). New code
/// names [`SpatialInertia`].
pub type BodyInertia = SpatialInertia;
