//! The chain and its bodies: the moving joints of the path from base to tip, the fixed joints
//! merged into them, and the mass properties of every link lumped onto the body that carries it.

use std::collections::{HashMap, HashSet};

use nalgebra::Matrix3;

use super::tree::Tree;
use super::xml::{urdf_error, Joint, JointType, Model};
use super::{ChainJoint, UrdfChain};
use crate::error::Result;
use crate::model::{Doubt, JointKind, LoadedBecause, ModelWarning};
use crate::rigid::inertia::Verdict;
use crate::rigid::{Se3, So3, SpatialInertia};

pub(super) fn extract_chain(
    model: &Model,
    tree: &Tree,
    robot_name: String,
    base: usize,
    tip: usize,
    path: &[usize],
) -> Result<UrdfChain> {
    let ChainJoints {
        chain_index,
        followed,
        independent,
        warnings: mimic_warnings,
    } = chain_joints(model, path)?;

    // Poses at q = 0 of every link below the base: in the base frame, and in the frame of the
    // body (0 = base, k = chain joint k − 1) that carries it. The second is composed only from
    // that body's frame on, so a link on a joint's frame has exactly the identity.
    let n = model.links.len();
    let mut pose_in_base = vec![Se3::identity(); n];
    let mut pose_in_body = vec![Se3::identity(); n];
    let mut body_of = vec![0_usize; n];
    let subtree = tree.subtree(model, base);
    for &l in &subtree {
        for &j in &tree.child_joints[l] {
            let joint = &model.joints[j];
            let c = joint.child;
            let origin = if chain_index.contains_key(&j) && !independent.contains(&j) {
                home_origin(joint)
            } else {
                joint.origin
            };
            pose_in_base[c] = pose_in_base[l] * origin;
            if let Some(&k) = chain_index.get(&j) {
                body_of[c] = k + 1;
                pose_in_body[c] = Se3::identity();
            } else {
                body_of[c] = body_of[l];
                pose_in_body[c] = pose_in_body[l] * joint.origin;
            }
        }
    }

    let mut warnings = judge_inertias(model, path, &chain_index, &subtree, &body_of)?;
    warnings.extend(mimic_warnings);

    let mut parts: Vec<Vec<(f64, Se3, Matrix3<f64>)>> = vec![Vec::new(); chain_index.len() + 1];
    for &l in &subtree {
        if let Some(inertial) = &model.links[l].inertial {
            parts[body_of[l]].push((inertial.mass, pose_in_body[l] * inertial.origin, inertial.inertia));
        }
    }
    let mut bodies = parts.iter().map(|p| lump(p));
    let base_body = bodies.next().unwrap_or_else(SpatialInertia::zero);

    let joints = path
        .iter()
        .filter(|j| chain_index.contains_key(j))
        .zip(bodies)
        .map(|(&j, body)| {
            let joint = &model.joints[j];
            let JointType::Moving(kind) = joint.kind else {
                unreachable!("only moving joints are in the chain")
            };
            // A mimic joint moves by multiplier · q, q the followed joint's coordinate, whose
            // name and limits the chain joint takes.
            let (coordinate, multiplier) = match (followed.get(&j), &joint.mimic) {
                (Some(&t), Some(m)) => (&model.joints[t], m.multiplier),
                _ => (joint, 1.0),
            };
            ChainJoint {
                name: coordinate.name.clone(),
                kind,
                child_link: model.links[joint.child].name.clone(),
                pose_home: pose_in_base[joint.child],
                axis: joint.axis,
                multiplier,
                mimics: followed.contains_key(&j).then(|| joint.name.clone()),
                lower: coordinate.lower,
                upper: coordinate.upper,
                velocity_limit: coordinate.velocity,
                effort_limit: coordinate.effort,
                body,
            }
        })
        .collect();

    Ok(UrdfChain {
        robot_name,
        base: model.links[base].name.clone(),
        tip: model.links[tip].name.clone(),
        joints,
        tip_pose_home: pose_in_base[tip],
        base_body,
        warnings,
    })
}

/// The moving joints of a path (see [`chain_joints`]).
#[derive(Default)]
struct ChainJoints {
    /// Each moving joint of the path, by its index in the model, with its index in the chain.
    chain_index: HashMap<usize, usize>,
    /// A `<mimic>` joint whose followed joint is off the chain, with that joint.
    followed: HashMap<usize, usize>,
    /// A `<mimic>` joint whose followed joint is on the chain too: loaded as an independent joint.
    independent: HashSet<usize>,
    /// A warning for each of those.
    warnings: Vec<ModelWarning>,
}

/// The moving joints of `path`, refusing a joint type a serial chain cannot represent.
fn chain_joints(model: &Model, path: &[usize]) -> Result<ChainJoints> {
    // The moving joints of the path, each with its index in the chain; a <mimic> joint's
    // coordinate is that of the joint it follows (which must exist) when that is off the chain.
    // When it is on the chain too, the two are loaded as independent joints, as Pinocchio loads
    // them by default (mimic=False), with a warning naming the coupling that is not enforced.
    let mut out = ChainJoints::default();
    for &j in path {
        let joint = &model.joints[j];
        let element = format!("joint {:?}", joint.name);
        match &joint.kind {
            JointType::Fixed => {}
            JointType::Moving(_) if joint.mimic.is_some() => {
                match mimic_target(model, path, j)? {
                    Followed::OffChain(t) => {
                        out.followed.insert(j, t);
                    }
                    Followed::OnChain(warning) => {
                        out.independent.insert(j);
                        out.warnings.push(warning);
                    }
                }
                out.chain_index.insert(j, out.chain_index.len());
            }
            JointType::Moving(_) => {
                out.chain_index.insert(j, out.chain_index.len());
            }
            JointType::Other(t) => {
                return Err(urdf_error(
                    element,
                    format!(
                        "a {t:?} joint on the chain cannot be represented in a serial chain of \
                         one-degree-of-freedom joints"
                    ),
                ))
            }
        }
    }
    Ok(out)
}

/// What a `<mimic>` joint of the chain follows.
enum Followed {
    /// A joint off the chain, whose coordinate the mimic joint takes.
    OffChain(usize),
    /// A moving joint on the chain too: the two are loaded as independent joints, with this
    /// warning.
    OnChain(ModelWarning),
}

/// The joint that the `<mimic>` joint `j` on the chain follows: it must exist and be a moving
/// joint. On the chain too (two chain joints driven by one coordinate, which a serial chain of
/// independent joints does not represent), the two are loaded as independent joints, as
/// Pinocchio does by default, with a warning; off the chain it must have no `<mimic>` of its own,
/// and the multiplier must not be zero.
fn mimic_target(model: &Model, path: &[usize], j: usize) -> Result<Followed> {
    let joint = &model.joints[j];
    let Some(mimic) = &joint.mimic else {
        unreachable!("called for <mimic> joints")
    };
    let element = format!("joint {:?} <mimic>", joint.name);
    let Some(t) = model.joints.iter().position(|o| o.name == mimic.joint) else {
        return Err(urdf_error(
            element,
            format!("the joint it follows, {:?}, does not exist", mimic.joint),
        ));
    };
    let target = &model.joints[t];
    if matches!(target.kind, JointType::Moving(_)) && path.contains(&t) {
        return Ok(Followed::OnChain(ModelWarning {
            link: model.links[joint.child].name.clone(),
            what: "URDF <mimic>".to_owned(),
            defect: Doubt::MimicOnChain {
                joint: joint.name.clone(),
                master: target.name.clone(),
                multiplier: mimic.multiplier,
                offset: mimic.offset,
            },
            loaded_because: LoadedBecause::AsIndependentJoints,
        }));
    }
    let reason = if !matches!(target.kind, JointType::Moving(_)) {
        Some("is not a moving joint".to_owned())
    } else if target.mimic.is_some() {
        Some("is itself a <mimic> joint".to_owned())
    } else if mimic.multiplier == 0.0 {
        Some("is followed with multiplier 0: the joint would not move".to_owned())
    } else {
        None
    };
    match reason {
        Some(r) => Err(urdf_error(
            element,
            format!("the joint it follows, {:?}, {r}", mimic.joint),
        )),
        None => Ok(Followed::OffChain(t)),
    }
}

/// The joint's `<origin>`, and for a `<mimic>` joint its motion by the offset after it: at the
/// followed joint's zero the mimic joint stands at its offset.
fn home_origin(joint: &Joint) -> Se3 {
    let (Some(mimic), JointType::Moving(kind)) = (&joint.mimic, &joint.kind) else {
        return joint.origin;
    };
    let at_offset = match kind {
        JointKind::Prismatic => Se3::from_parts(So3::identity(), joint.axis * mimic.offset),
        _ => Se3::from_parts(So3::exp(&(joint.axis * mimic.offset)), nalgebra::Vector3::zeros()),
    };
    joint.origin * at_offset
}

/// Every link's `<inertia>` under the policy on [`SpatialInertia`]: a link that moves with a chain
/// joint and whose matrix is clearly not positive semi-definite (λ1 < −`INERTIA_TOLERANCE`·s, s its
/// largest entry) is refused; the same on a link that does not move on this chain (on the base
/// body, or not below the base) is a warning. Milder defects of a moving link (within rounding,
/// the triangle inequality) are left to `Robot::new`, which judges the lumped body; those of a
/// link that does not move cannot matter and are not reported.
///
/// The triangle inequality is never a refusal: many published URDFs break it with placeholder
/// inertias (13 of the 69 files of example-robot-data 6.0.0, e.g. diag(0, 0, 3e-6) dummies), and
/// Pinocchio loads them; a model built from them is still the model the file describes.
fn judge_inertias(
    model: &Model,
    path: &[usize],
    chain_index: &HashMap<usize, usize>,
    subtree: &[usize],
    body_of: &[usize],
) -> Result<Vec<ModelWarning>> {
    let mut moves = vec![false; model.links.len()];
    for &l in subtree {
        moves[l] = body_of[l] > 0;
    }
    let mut joint_of_body = vec![""; chain_index.len() + 1];
    for &j in path {
        if let Some(&k) = chain_index.get(&j) {
            joint_of_body[k + 1] = &model.joints[j].name;
        }
    }
    let mut warnings = Vec::new();
    for (l, link) in model.links.iter().enumerate() {
        let Some(Verdict::Invalid(defect)) = link.inertial.as_ref().map(|i| &i.verdict) else {
            continue;
        };
        if moves[l] {
            return Err(urdf_error(
                format!("{} <inertia>", model.link_element(l)),
                format!(
                    "the inertia matrix is {defect}; the link moves with joint {:?}, so it enters \
                     the dynamics (on a link that does not move it would only be a warning)",
                    joint_of_body[body_of[l]]
                ),
            ));
        }
        warnings.push(ModelWarning {
            link: link.name.clone(),
            what: "URDF <inertia>".to_owned(),
            defect: Doubt::Inertia(*defect),
            loaded_because: LoadedBecause::DoesNotMove,
        });
    }
    Ok(warnings)
}

/// The mass properties of rigidly joined parts, each (mass, pose of its centre-of-mass frame in
/// the body frame, inertia about its centre of mass in that frame's axes), in the body frame.
fn lump(parts: &[(f64, Se3, Matrix3<f64>)]) -> SpatialInertia {
    let in_body: Vec<SpatialInertia> = parts
        .iter()
        .map(|(m, t, i)| {
            let r = t.rotation().matrix();
            SpatialInertia {
                mass: *m,
                com: *t.translation(),
                i_c: r * i * r.transpose(),
            }
        })
        .collect();
    SpatialInertia::sum(&in_body)
}
