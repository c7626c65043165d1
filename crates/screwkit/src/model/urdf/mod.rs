//! URDF import: the serial chain from a base link to a tip link, in the book's terms (MR §4.2).
//!
//! [`parse_chain`] reads a URDF document (the ROS *Unified Robot Description Format*) with
//! `roxmltree`, builds its kinematic tree, checks it is one, and extracts the path of joints from a
//! base link to a tip link: the moving joints (revolute, continuous, prismatic) with their home
//! poses, axes and limits, the fixed joints merged into them, and the mass properties of every link
//! lumped onto the body that carries it. Only `<link>`, `<joint>` and their kinematic and inertial
//! children are read; visuals, collisions, materials, transmissions and simulator extensions are
//! ignored.
//!
//! # Conventions (those of URDF)
//! - A joint's `<origin xyz rpy>` places the joint frame in its parent link's frame:
//!   T = Trans(xyz)·Rot(rpy), Rot(rpy) = Rot(ẑ, yaw)·Rot(ŷ, pitch)·Rot(x̂, roll)
//!   ([`So3::from_rpy`]); the child link frame is the joint frame, and the joint's motion acts
//!   after the origin.
//! - `<axis xyz>` is in the joint frame, (1, 0, 0) when absent.
//! - A link's `<inertial><origin>` places its centre of mass and the axes of its `<inertia>` in
//!   the link frame.
//!
//! [`So3::from_rpy`]: crate::rigid::So3::from_rpy

mod chain;
#[cfg(test)]
mod tests;
mod to_robot;
mod tree;
mod xml;

use nalgebra::Vector3;
use roxmltree::Document;

use crate::error::Result;
use crate::model::{JointKind, ModelWarning};
use crate::rigid::Se3;
use crate::rigid::SpatialInertia;
use chain::extract_chain;
use tree::Tree;
use xml::{urdf_error, Model};

/// One moving joint of the chain, with the body it moves.
///
/// The frames are URDF's: the joint frame is the frame of its child link, placed by the joint's
/// `<origin>` (and the origins of the fixed joints before it on the chain) at q = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainJoint {
    /// The joint's URDF name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// The URDF child link of this joint; its frame is the joint frame.
    pub child_link: String,
    /// Pose of the joint frame (= its child link frame) in the base link frame at q = 0.
    pub pose_home: Se3,
    /// Unit axis in the joint frame (URDF `<axis xyz>`, (1, 0, 0) when absent, normalised).
    pub axis: Vector3<f64>,
    /// The joint moves by `multiplier` times its coordinate: 1, except for a `<mimic>` joint,
    /// which moves by multiplier · q + offset with q the coordinate of the joint it follows (the
    /// offset is in `pose_home`).
    pub multiplier: f64,
    /// For a `<mimic>` joint, its own name (`name` is then the followed joint's, whose
    /// coordinate and limits it takes); `None` otherwise.
    pub mimics: Option<String>,
    /// Lower joint limit from `<limit lower>` (rad or m; 0 when the attribute is absent);
    /// −∞ for a continuous joint.
    pub lower: f64,
    /// Upper joint limit from `<limit upper>` (rad or m; 0 when the attribute is absent);
    /// +∞ for a continuous joint.
    pub upper: f64,
    /// `<limit velocity>` (rad/s or m/s), +∞ when absent.
    pub velocity_limit: f64,
    /// `<limit effort>` (N·m or N), +∞ when absent.
    pub effort_limit: f64,
    /// Lumped mass properties of every link this joint moves rigidly (its child link, the links
    /// fixed to it, the off-chain branches hanging from them and, for the last joint, everything
    /// beyond the tip), in the joint frame.
    pub body: SpatialInertia,
}

/// The serial chain of a URDF document from a base link to a tip link.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfChain {
    /// The `<robot name>` attribute, `""` when absent.
    pub robot_name: String,
    /// The base link's name; every pose is expressed in its frame.
    pub base: String,
    /// The tip link's name.
    pub tip: String,
    /// The moving joints from base to tip, in order.
    pub joints: Vec<ChainJoint>,
    /// Pose of the tip link frame in the base frame at q = 0 (the book's home configuration M).
    pub tip_pose_home: Se3,
    /// Lumped mass properties of what rides on the base (the base link and everything fixed to
    /// it), in the base frame. Informational: a fixed base does not move.
    pub base_body: SpatialInertia,
    /// What was loaded with a warning: a link that does not move on this chain and whose
    /// `<inertia>` is clearly not positive semi-definite, and a `<mimic>` joint following a
    /// joint on the same chain, loaded as an independent joint (see [`parse_chain`]).
    /// [`Robot::from_chain`](crate::model::Robot::from_chain) passes them on to
    /// [`Robot::warnings`](crate::model::Robot::warnings).
    pub warnings: Vec<ModelWarning>,
}

/// Parses a URDF document and extracts the serial chain from `base` to `tip` (MR §4.2: the home
/// configuration M, and per joint its frame at q = 0, axis, limits and lumped inertia G_i).
///
/// - `base`: the base link; `None` takes the root of the kinematic tree.
/// - `tip`: the tip link; `None` takes the single leaf below the base.
///
/// On the chain, `revolute`, `continuous` and `prismatic` joints become [`ChainJoint`]s and
/// `fixed` joints are merged (their transforms composed into the next joint's home pose, or the
/// tip's). Off the chain but below the base, every joint (of any type, `<mimic>` included) is held
/// at its zero position, so the links it carries ride rigidly on the chain link they hang from.
/// Links not below the base are part of the fixed world and ignored.
///
/// Each body's [`SpatialInertia`] is the sum of its links' `<inertial>`s
/// ([`SpatialInertia::sum`]): total mass, combined centre of mass, and rotational inertia about it
/// by Steiner's theorem (MR §8.2.1), each link's inertia rotated into the body frame:
/// I = Σ R I_link Rᵀ + m(‖d‖²·1 − d dᵀ), with d the link's centre of mass relative to the combined
/// one. A body of zero total mass is [`SpatialInertia::zero`].
///
/// Each link's `<inertia>` is judged under the policy on [`SpatialInertia`], against its own
/// largest entry s: one clearly not positive semi-definite (smallest eigenvalue below
/// −[`INERTIA_TOLERANCE`](crate::rigid::INERTIA_TOLERANCE)·s) is refused on a link that moves with
/// a chain joint, and only listed in [`UrdfChain::warnings`] on a link that does not (the base,
/// links fixed to it, links not below it). The triangle inequality, and defects within rounding,
/// are judged on the lumped bodies by [`Robot::new`](crate::model::Robot::new).
///
/// Every numeric attribute is parsed strictly (a whitespace-separated list of the right length,
/// each entry a finite number), in every `<link>` and `<joint>` of the document.
///
/// # Errors
/// [`Error::Urdf`], whose `element` names the culprit (`document`, `robot`, `link "name"`,
/// `joint "name"`, or one of their children such as `joint "j2" <origin>`), for:
/// - text that is not XML, or whose root element is not `<robot>`;
/// - a `<link>` or `<joint>` without a name, a duplicate name, a joint without `type`, `<parent
///   link>` or `<child link>`, or naming a link that does not exist;
/// - a graph that is not a tree: a link that is the child of two joints, a cycle, no links, or
///   more than one root;
/// - a malformed or non-finite number; a zero `<axis>`; a revolute or prismatic joint without
///   `<limit>`; lower > upper; a negative velocity or effort limit; a negative mass; on a link
///   that moves with a chain joint, an inertia matrix clearly not positive semi-definite; an
///   `<inertial>` without `<mass>` or `<inertia>`;
/// - a `base` or `tip` that does not exist, a tip that is not below the base, several leaves
///   below the base and no `tip`;
/// - on the chain, a `floating`, `planar` or unknown joint type (not representable in a serial
///   chain of one-degree-of-freedom joints); a joint with `<mimic>` whose followed joint does
///   not exist or is not a moving joint, or, off the chain, is itself a mimic, or whose
///   multiplier is 0.
///
/// A `<mimic>` joint on the chain (a gripper finger as the tip) whose followed joint is off the
/// chain moves by multiplier · q + offset: its chain joint takes the followed joint's name,
/// coordinate q and limits, its screw axis is scaled by the multiplier and its home pose is at
/// the offset. When the followed joint is on the chain too (one coordinate for two chain joints,
/// e.g. the PR2's gripper finger tips), the two are loaded as independent joints, each with its
/// own name, coordinate and limits and the `<mimic>` ignored, as Pinocchio loads such a file by
/// default (`mimic=False`); a [`ModelWarning`] in
/// [`UrdfChain::warnings`] ([`Doubt::MimicOnChain`](crate::model::Doubt::MimicOnChain)) names
/// the joint, the joint it follows, the multiplier and the offset.
///
/// # Example
/// ```
/// use screwkit::model::urdf::parse_chain;
/// let urdf = r#"
///   <robot name="arm">
///     <link name="base"/>
///     <link name="tool">
///       <inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
///     </link>
///     <joint name="j1" type="continuous">
///       <parent link="base"/><child link="tool"/>
///       <origin xyz="0 0 1"/><axis xyz="0 0 1"/>
///     </joint>
///   </robot>"#;
/// let chain = parse_chain(urdf, None, None).unwrap();
/// assert_eq!((chain.base.as_str(), chain.tip.as_str()), ("base", "tool"));
/// assert_eq!(chain.joints.len(), 1);
/// assert_eq!(chain.joints[0].pose_home.translation().z, 1.0);
/// assert_eq!(chain.joints[0].body.mass, 2.0);
/// assert!(parse_chain("<robot/>", None, None).is_err()); // no links
/// ```
///
/// [`Error::Urdf`]: crate::Error::Urdf
pub fn parse_chain(xml: &str, base: Option<&str>, tip: Option<&str>) -> Result<UrdfChain> {
    let doc = Document::parse(xml).map_err(|e| {
        let start: String = xml.trim().chars().take(40).collect();
        urdf_error("document", format!("is not well-formed XML ({e}); it begins {start:?}"))
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(urdf_error(
            "document",
            format!("the root element is <{}>, expected <robot>", root.tag_name().name()),
        ));
    }
    let robot_name = root.attribute("name").unwrap_or("").to_owned();
    let model = Model::parse(root)?;
    let tree = Tree::build(&model)?;
    let base = model.find_link(base, "base")?.unwrap_or(tree.root);
    let tip = match model.find_link(tip, "tip")? {
        Some(tip) => tip,
        None => tree.single_leaf(&model, base)?,
    };
    let path = tree.path(&model, base, tip)?;
    extract_chain(&model, &tree, robot_name, base, tip, &path)
}
