//! URDF chains in the book's terms: screw axes, link frames at the centres of mass, spatial
//! inertias.

use super::{parse_chain, UrdfChain};
use crate::error::Result;
use crate::model::{Frame, JointKind, Robot, RobotDescription};
use crate::rigid::{Se3, So3, SpatialInertia, Twist};

/// # Import from URDF (Chapter 4)
impl Robot {
    /// The serial chain from `base` (default: the root link) to `tip` (default: the single leaf)
    /// of a URDF document, in the book's form (see [`parse_chain`] for what is merged, lumped or
    /// refused). Joint i's screw axis is S_i = (ω̂, −ω̂ × p) for a revolute joint at p with axis
    /// ω̂ in {s} (MR §4.1.2), (0, v̂) for a prismatic one. Link frame {i} has the orientation of
    /// joint i's frame and its origin at the centre of mass of what joint i moves (the joint
    /// frame when that is massless); {n+1} is the tip link's frame.
    ///
    /// What loads with a warning (see the policy on [`SpatialInertia`]) is listed in
    /// [`Robot::warnings`]: first the importer's (links that do not move), then those of
    /// [`Robot::new`] on the lumped bodies.
    ///
    /// # Errors
    /// [`Error::Urdf`](crate::Error::Urdf) from the parser, or if the chain has no moving joint;
    /// [`Error::Model`](crate::Error::Model) from [`Robot::new`] (a lumped body whose inertia is
    /// clearly not positive semi-definite).
    pub fn from_urdf(xml: &str, base: Option<&str>, tip: Option<&str>) -> Result<Robot> {
        Self::from_chain(&parse_chain(xml, base, tip)?)
    }

    /// The robot of a parsed chain (see [`Robot::from_urdf`]).
    ///
    /// # Errors
    /// [`Error::Urdf`](crate::Error::Urdf) if the chain has no moving joint.
    pub fn from_chain(chain: &UrdfChain) -> Result<Robot> {
        if chain.joints.is_empty() {
            return Err(crate::Error::Urdf {
                element: format!("link {:?}", chain.tip),
                reason: format!("the chain from {:?} to {:?} has no moving joint", chain.base, chain.tip),
            });
        }
        let mut screws = Vec::with_capacity(chain.joints.len());
        let mut frames = Vec::with_capacity(chain.joints.len() + 1);
        let mut previous = Se3::identity();
        for j in &chain.joints {
            let axis = j.pose_home.rotation().matrix() * j.axis;
            let p = j.pose_home.translation();
            let unit = match j.kind {
                JointKind::Prismatic => Twist::new(nalgebra::Vector3::zeros(), axis),
                _ => Twist::new(axis, -axis.cross(p)),
            };
            // A <mimic> joint moves by its multiplier times the followed joint's coordinate.
            screws.push(unit * j.multiplier);
            let com = j.pose_home * Se3::from_parts(So3::identity(), j.body.com);
            frames.push(previous.inverse() * com);
            previous = com;
        }
        frames.push(previous.inverse() * chain.tip_pose_home);
        let mut robot = Robot::new(RobotDescription {
            screws,
            link_frames: Some(frames),
            // Link frame {i} sits at the body's centre of mass: G_i = [[I_c, 0], [0, m·1]].
            inertias: Some(
                chain
                    .joints
                    .iter()
                    .map(|j| {
                        SpatialInertia {
                            com: nalgebra::Vector3::zeros(),
                            ..j.body
                        }
                        .matrix()
                    })
                    .collect(),
            ),
            joint_kinds: Some(chain.joints.iter().map(|j| j.kind).collect()),
            lower: Some(chain.joints.iter().map(|j| j.lower).collect()),
            upper: Some(chain.joints.iter().map(|j| j.upper).collect()),
            velocity_limits: Some(chain.joints.iter().map(|j| j.velocity_limit).collect()),
            effort_limits: Some(chain.joints.iter().map(|j| j.effort_limit).collect()),
            joint_names: Some(chain.joints.iter().map(|j| j.name.clone()).collect()),
            link_names: Some(
                chain
                    .joints
                    .iter()
                    .map(|j| j.child_link.clone())
                    .chain(std::iter::once(chain.tip.clone()))
                    .collect(),
            ),
            // a mimic joint's multiplier other than ±1 scales its screw axis
            allow_unnormalized: chain.joints.iter().any(|j| (j.multiplier.abs() - 1.0).abs() > 0.0),
            ..RobotDescription::new(&chain.robot_name, chain.tip_pose_home, Frame::Space)
        })?;
        robot.warnings.splice(0..0, chain.warnings.iter().cloned());
        Ok(robot)
    }
}
