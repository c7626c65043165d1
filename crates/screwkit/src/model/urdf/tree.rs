//! The kinematic tree of a URDF: its check (one root, no link with two parents, no cycle), the
//! subtree and the single leaf below a link, and the path of joints from a base link to a tip link.

use super::xml::{urdf_error, Model};
use crate::error::{Error, Result};

pub(super) struct Tree {
    /// The joint whose child each link is, if any.
    parent_joint: Vec<Option<usize>>,
    /// The joints whose parent each link is, in document order.
    pub(super) child_joints: Vec<Vec<usize>>,
    pub(super) root: usize,
}

impl Tree {
    pub(super) fn build(model: &Model) -> Result<Tree> {
        let n = model.links.len();
        if n == 0 {
            return Err(urdf_error("robot", "the robot has no links"));
        }
        let mut parent_joint: Vec<Option<usize>> = vec![None; n];
        let mut child_joints = vec![Vec::new(); n];
        for (j, joint) in model.joints.iter().enumerate() {
            if let Some(first) = parent_joint[joint.child] {
                return Err(urdf_error(
                    model.link_element(joint.child),
                    format!(
                        "loop: the link is the child of two joints, {:?} and {:?} (a URDF is a \
                         tree: each link has at most one parent joint)",
                        model.joints[first].name, joint.name
                    ),
                ));
            }
            parent_joint[joint.child] = Some(j);
            child_joints[joint.parent].push(j);
        }
        let roots: Vec<usize> = (0..n).filter(|&l| parent_joint[l].is_none()).collect();

        // Every link reachable from a root is in the forest; any other link sits on, or hangs
        // from, a cycle, since following parent joints from it never ends at a root.
        let mut reached = vec![false; n];
        let mut stack = roots.clone();
        while let Some(l) = stack.pop() {
            reached[l] = true;
            stack.extend(child_joints[l].iter().map(|&j| model.joints[j].child));
        }
        if let Some(start) = (0..n).find(|&l| !reached[l]) {
            return Err(cycle_error(model, &parent_joint, start));
        }
        if let [root] = roots.as_slice() {
            return Ok(Tree {
                parent_joint,
                child_joints,
                root: *root,
            });
        }
        let mut names: Vec<String> = roots.iter().map(|&l| format!("{:?}", model.links[l].name)).collect();
        names.sort();
        Err(urdf_error(
            "robot",
            format!(
                "more than one root link (a link that is no joint's child): {}; a URDF is one \
                 tree",
                names.join(", ")
            ),
        ))
    }

    /// The links of the subtree rooted at `base` (base first, parents before children).
    pub(super) fn subtree(&self, model: &Model, base: usize) -> Vec<usize> {
        let mut order = vec![base];
        let mut i = 0;
        while i < order.len() {
            let l = order[i];
            order.extend(self.child_joints[l].iter().map(|&j| model.joints[j].child));
            i += 1;
        }
        order
    }

    /// The single leaf below `base` (a link with no child joint; `base` itself if it has none).
    pub(super) fn single_leaf(&self, model: &Model, base: usize) -> Result<usize> {
        let leaves: Vec<usize> = self
            .subtree(model, base)
            .into_iter()
            .filter(|&l| self.child_joints[l].is_empty())
            .collect();
        if let [leaf] = leaves.as_slice() {
            return Ok(*leaf);
        }
        let mut names: Vec<String> = leaves.iter().map(|&l| format!("{:?}", model.links[l].name)).collect();
        names.sort();
        Err(urdf_error(
            "robot",
            format!(
                "the tree below the base link {:?} has several leaves ({}); name the tip link",
                model.links[base].name,
                names.join(", ")
            ),
        ))
    }

    /// The joints from `base` to `tip`, in order.
    pub(super) fn path(&self, model: &Model, base: usize, tip: usize) -> Result<Vec<usize>> {
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            match self.parent_joint[link] {
                Some(j) => {
                    path.push(j);
                    link = model.joints[j].parent;
                }
                None => {
                    return Err(urdf_error(
                        model.link_element(tip),
                        format!(
                            "the tip link is not a descendant of the base link {:?}: no chain \
                             leads from the base to it",
                            model.links[base].name
                        ),
                    ))
                }
            }
        }
        path.reverse();
        Ok(path)
    }
}

/// The error for a cycle reached by following parent joints from `start`: it names the joint of
/// the cycle that comes last in the document (the one that closes it) and lists the cycle's links.
fn cycle_error(model: &Model, parent_joint: &[Option<usize>], start: usize) -> Error {
    let mut seen = vec![false; model.links.len()];
    let mut link = start;
    while !seen[link] {
        seen[link] = true;
        // A link not reached from any root has a parent joint (else it would be a root).
        link = parent_joint[link].map_or(link, |j| model.joints[j].parent);
    }
    let first = link;
    let mut cycle_links = Vec::new();
    let mut cycle_joints = Vec::new();
    loop {
        cycle_links.push(link);
        let Some(j) = parent_joint[link] else { break };
        cycle_joints.push(j);
        link = model.joints[j].parent;
        if link == first {
            break;
        }
    }
    // Parent to child, from the link that comes first in the document, back to it.
    cycle_links.reverse();
    let lowest = (0..cycle_links.len()).min_by_key(|&i| cycle_links[i]).unwrap_or(0);
    cycle_links.rotate_left(lowest);
    cycle_links.push(cycle_links[0]);
    let names: Vec<String> = cycle_links
        .iter()
        .map(|&l| format!("{:?}", model.links[l].name))
        .collect();
    let closing = cycle_joints.iter().copied().max().unwrap_or(0);
    urdf_error(
        format!("joint {:?}", model.joints[closing].name),
        format!(
            "loop: the joints form a cycle through the links {} (a URDF is a tree)",
            names.join(" → ")
        ),
    )
}
