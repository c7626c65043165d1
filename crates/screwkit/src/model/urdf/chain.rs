//! The chain and its bodies: the moving joints of the path from base to tip, the fixed joints
//! merged into them, and the mass properties of every link lumped onto the body that carries it.

use std::collections::HashMap;

use nalgebra::Matrix3;

use super::tree::Tree;
use super::xml::{urdf_error, JointType, Model};
use super::{ChainJoint, UrdfChain};
use crate::error::Result;
use crate::model::{LoadedBecause, ModelWarning};
use crate::rigid::inertia::Verdict;
use crate::rigid::{Se3, SpatialInertia};

pub(super) fn extract_chain(
    model: &Model,
    tree: &Tree,
    robot_name: String,
    base: usize,
    tip: usize,
    path: &[usize],
) -> Result<UrdfChain> {
    // The moving joints of the path, each with its index in the chain.
    let mut chain_index: HashMap<usize, usize> = HashMap::new();
    for &j in path {
        let joint = &model.joints[j];
        let element = format!("joint {:?}", joint.name);
        match &joint.kind {
            JointType::Fixed => {}
            JointType::Moving(_) if joint.mimic => {
                return Err(urdf_error(
                    element,
                    "a <mimic> joint on the chain is not an independent degree of freedom; a \
                     serial chain cannot represent it",
                ))
            }
            JointType::Moving(_) => {
                chain_index.insert(j, chain_index.len());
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
            pose_in_base[c] = pose_in_base[l] * joint.origin;
            if let Some(&k) = chain_index.get(&j) {
                body_of[c] = k + 1;
                pose_in_body[c] = Se3::identity();
            } else {
                body_of[c] = body_of[l];
                pose_in_body[c] = pose_in_body[l] * joint.origin;
            }
        }
    }

    let warnings = judge_inertias(model, path, &chain_index, &subtree, &body_of)?;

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
            ChainJoint {
                name: joint.name.clone(),
                kind,
                child_link: model.links[joint.child].name.clone(),
                pose_home: pose_in_base[joint.child],
                axis: joint.axis,
                lower: joint.lower,
                upper: joint.upper,
                velocity_limit: joint.velocity,
                effort_limit: joint.effort,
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
            defect: *defect,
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
