//! What a model was loaded with despite a doubt: [`ModelWarning`], what it is about
//! ([`Doubt`]) and why it was loaded anyway ([`LoadedBecause`]).

use crate::rigid::InertiaDefect;
use std::fmt;

/// Something [`Robot::new`](crate::model::Robot::new) or the URDF importer accepted but a user should know about: an
/// inertia that is not physically valid, loaded under the policy documented on
/// [`SpatialInertia`](crate::rigid::SpatialInertia), or a URDF `<mimic>` coupling two joints of the chain, loaded as
/// independent joints ([`Doubt::MimicOnChain`]). [`Robot::warnings`](crate::model::Robot::warnings) lists them; its `Display` is
/// one line with the numbers.
///
/// # Example
/// ```
/// use screwkit::model::{Frame, LoadedBecause, Robot, RobotDescription};
/// use screwkit::rigid::{Se3, So3, Twist};
/// use nalgebra::{Matrix6, Vector3, Vector6};
/// // principal moments 0.1, 0.1, 1: no body has them (0.1 + 0.1 < 1), yet Pinocchio loads them
/// let g = Matrix6::from_diagonal(&Vector6::new(0.1, 0.1, 1.0, 1.0, 1.0, 1.0));
/// let robot = Robot::new(RobotDescription {
///     screws: vec![Twist::new(Vector3::z(), Vector3::zeros())],
///     link_frames: Some(vec![Se3::identity(), Se3::identity()]),
///     inertias: Some(vec![g]),
///     ..RobotDescription::new("spinner", Se3::identity(), Frame::Space)
/// }).unwrap();
/// let w = &robot.warnings()[0];
/// assert_eq!((w.link.as_str(), w.loaded_because), ("link1", LoadedBecause::NotEnforced));
/// assert!(w.to_string().contains("triangle inequality"));
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ModelWarning {
    /// The link concerned: the robot's name for frame {i} ([`Robot::link_names`](crate::model::Robot::link_names)), or for a URDF,
    /// the `<link>` whose `<inertia>` is at fault.
    pub link: String,
    /// What was judged: `"inertia G_3"` (the spatial inertia of body 3 as given to [`Robot::new`](crate::model::Robot::new),
    /// for a URDF the lumped body) or `"URDF <inertia>"` (one link's matrix as written).
    pub what: String,
    /// What is wrong, with the numbers.
    pub defect: Doubt,
    /// Why it was loaded anyway.
    pub loaded_because: LoadedBecause,
}

/// Why a [`ModelWarning`]'s defect did not refuse the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum LoadedBecause {
    /// Positive semi-definite to the rounding of the input's digits: λ1 ≥
    /// −[`INERTIA_TOLERANCE`](crate::rigid::INERTIA_TOLERANCE)·s.
    WithinRounding,
    /// The triangle inequality is not enforced: Pinocchio loads such inertias, and many published
    /// URDFs have them (placeholders); the model is still the one the file describes.
    NotEnforced,
    /// The link does not move on the chosen chain (the base, a link fixed to it, or a link not
    /// below it), so its inertia cannot enter the dynamics.
    DoesNotMove,
    /// The two joints are loaded as independent joints, each with its own coordinate, as
    /// Pinocchio loads a URDF by default (`mimic=False`); the coupling is not enforced.
    AsIndependentJoints,
}

/// What a [`ModelWarning`] is about.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Doubt {
    /// An inertia that is not physically valid.
    Inertia(InertiaDefect),
    /// A URDF joint `joint` with `<mimic joint="master" multiplier offset>` (θ_joint =
    /// multiplier · θ_master + offset) whose master is on the same chain: one coordinate would
    /// drive two joints of the chain, which a serial chain of independent joints does not
    /// represent.
    MimicOnChain {
        /// The `<mimic>` joint's name.
        joint: String,
        /// The joint it follows, on the chain too.
        master: String,
        /// `<mimic multiplier>` (1 when absent).
        multiplier: f64,
        /// `<mimic offset>` (0 when absent), rad or m.
        offset: f64,
    },
}

impl fmt::Display for Doubt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Doubt::Inertia(d) => d.fmt(f),
            Doubt::MimicOnChain {
                joint,
                master,
                multiplier,
                offset,
            } => write!(
                f,
                "joint {joint:?} mimics joint {master:?} (multiplier {multiplier}, offset {offset}), which is on the \
                 same chain: one coordinate would drive two joints of the chain"
            ),
        }
    }
}

impl fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let why = match self.loaded_because {
            LoadedBecause::WithinRounding => "loaded: within the rounding of its digits",
            LoadedBecause::NotEnforced => "loaded: the triangle inequality is not enforced (as in Pinocchio)",
            LoadedBecause::DoesNotMove => "loaded: the link does not move on this chain",
            LoadedBecause::AsIndependentJoints => {
                "loaded: as two independent joints, each with its own coordinate, as Pinocchio loads it by default \
                 (mimic=False); the coupling is not enforced"
            }
        };
        write!(f, "link {:?}, {}: {} ({why})", self.link, self.what, self.defect)
    }
}
