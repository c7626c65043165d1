//! The document, as read: the links and joints of a URDF, each attribute parsed and checked,
//! and the helpers over `roxmltree` that read them.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;

use crate::error::{Error, Result};
use crate::model::JointKind;
use crate::rigid::inertia::{assess, Verdict};
use crate::rigid::{Se3, So3};

/// An `<axis>` whose norm is at or below this is refused as the zero vector: it has no direction.
const AXIS_NORM_THRESHOLD: f64 = 1e-12;

/// A link's `<inertial>`: mass, and the pose (in the link frame) and matrix of its inertia,
/// with how that matrix fares under the inertia policy (judged in `extract_chain`, which knows
/// whether the link moves).
pub(super) struct Inertial {
    pub(super) mass: f64,
    pub(super) origin: Se3,
    pub(super) inertia: Matrix3<f64>,
    pub(super) verdict: Verdict,
}

pub(super) struct Link {
    pub(super) name: String,
    pub(super) inertial: Option<Inertial>,
}

/// A joint type as URDF names it; `Other` holds floating, planar and unknown types.
pub(super) enum JointType {
    Moving(JointKind),
    Fixed,
    Other(String),
}

pub(super) struct Joint {
    pub(super) name: String,
    pub(super) kind: JointType,
    pub(super) parent: usize,
    pub(super) child: usize,
    pub(super) origin: Se3,
    /// Unit axis (moving joints; (1, 0, 0) for the others).
    pub(super) axis: Vector3<f64>,
    pub(super) lower: f64,
    pub(super) upper: f64,
    pub(super) velocity: f64,
    pub(super) effort: f64,
    pub(super) mimic: Option<Mimic>,
}

/// A joint's `<mimic joint multiplier offset>`: its position is multiplier · q_joint + offset.
pub(super) struct Mimic {
    pub(super) joint: String,
    pub(super) multiplier: f64,
    pub(super) offset: f64,
}

pub(super) struct Model {
    pub(super) links: Vec<Link>,
    pub(super) joints: Vec<Joint>,
    link_index: HashMap<String, usize>,
}

impl Model {
    pub(super) fn parse(root: Node) -> Result<Model> {
        let mut links = Vec::new();
        let mut link_index = HashMap::new();
        for (i, node) in children(root, "link").enumerate() {
            let name = node.attribute("name").ok_or_else(|| {
                urdf_error(
                    format!("link #{}", i + 1),
                    "missing attribute name (links are counted from 1 in document order)",
                )
            })?;
            let element = format!("link {name:?}");
            if link_index.insert(name.to_owned(), links.len()).is_some() {
                return Err(urdf_error(element, "duplicate link name"));
            }
            let inertial = match child(node, "inertial") {
                Some(n) => Some(parse_inertial(&element, n)?),
                None => None,
            };
            links.push(Link {
                name: name.to_owned(),
                inertial,
            });
        }
        let mut joints = Vec::new();
        let mut joint_names = HashMap::new();
        for (i, node) in children(root, "joint").enumerate() {
            let name = node.attribute("name").ok_or_else(|| {
                urdf_error(
                    format!("joint #{}", i + 1),
                    "missing attribute name (joints are counted from 1 in document order)",
                )
            })?;
            if joint_names.insert(name.to_owned(), i).is_some() {
                return Err(urdf_error(format!("joint {name:?}"), "duplicate joint name"));
            }
            joints.push(parse_joint(name, node, &link_index)?);
        }
        Ok(Model {
            links,
            joints,
            link_index,
        })
    }

    /// The index of a link asked for by name (`role` is "base" or "tip", for the message).
    pub(super) fn find_link(&self, name: Option<&str>, role: &str) -> Result<Option<usize>> {
        match name {
            None => Ok(None),
            Some(name) => self.link_index.get(name).copied().map(Some).ok_or_else(|| {
                urdf_error(
                    format!("link {name:?}"),
                    format!("the requested {role} link is not found in the document"),
                )
            }),
        }
    }

    pub(super) fn link_element(&self, link: usize) -> String {
        format!("link {:?}", self.links[link].name)
    }
}

fn parse_joint(name: &str, node: Node, link_index: &HashMap<String, usize>) -> Result<Joint> {
    let element = format!("joint {name:?}");
    let type_name = node
        .attribute("type")
        .ok_or_else(|| urdf_error(&element, "missing attribute type"))?;
    let kind = match (JointKind::from_name(type_name), type_name) {
        (Some(kind), _) => JointType::Moving(kind),
        (None, "fixed") => JointType::Fixed,
        (None, other) => JointType::Other(other.to_owned()),
    };
    let link_of = |tag: &str| -> Result<usize> {
        let sub = format!("{element} <{tag}>");
        let link = child(node, tag)
            .ok_or_else(|| urdf_error(&element, format!("missing <{tag} link=\"…\"/>")))?
            .attribute("link")
            .ok_or_else(|| urdf_error(&sub, "missing attribute link"))?;
        link_index.get(link).copied().ok_or_else(|| {
            urdf_error(
                &element,
                format!("missing link: its {tag} link {link:?} does not exist"),
            )
        })
    };
    let parent = link_of("parent")?;
    let child_link = link_of("child")?;
    let origin = parse_origin(&element, node)?;

    let mut axis = Vector3::x();
    if let Some(n) = child(node, "axis") {
        if let Some(v) = parse_vec3(&format!("{element} <axis>"), n, "xyz")? {
            axis = v;
        }
    }
    if let JointType::Moving(_) = kind {
        let norm = axis.norm();
        if norm <= AXIS_NORM_THRESHOLD {
            return Err(urdf_error(
                format!("{element} <axis>"),
                format!("the zero vector has no direction (norm {norm:.3e})"),
            ));
        }
        axis /= norm;
    }

    let (lower, upper, velocity, effort) = parse_limit(&element, node, &kind)?;

    let mimic = match child(node, "mimic") {
        Some(n) => {
            let sub = format!("{element} <mimic>");
            let joint = n
                .attribute("joint")
                .ok_or_else(|| urdf_error(&sub, "missing attribute joint (the joint it follows)"))?;
            Some(Mimic {
                joint: joint.to_owned(),
                multiplier: parse_f64(&sub, n, "multiplier")?.unwrap_or(1.0),
                offset: parse_f64(&sub, n, "offset")?.unwrap_or(0.0),
            })
        }
        None => None,
    };
    Ok(Joint {
        name: name.to_owned(),
        kind,
        parent,
        child: child_link,
        origin,
        axis,
        lower,
        upper,
        velocity,
        effort,
        mimic,
    })
}

/// (lower, upper, velocity, effort) of a joint's `<limit>`, with URDF's rules: required for
/// revolute and prismatic joints, lower and upper default to 0, continuous joints are unbounded.
fn parse_limit(element: &str, node: Node, kind: &JointType) -> Result<(f64, f64, f64, f64)> {
    let Some(n) = child(node, "limit") else {
        return match kind {
            JointType::Moving(k @ (JointKind::Revolute | JointKind::Prismatic)) => {
                Err(urdf_error(element, format!("a {} joint requires <limit>", k.name())))
            }
            _ => Ok((f64::NEG_INFINITY, f64::INFINITY, f64::INFINITY, f64::INFINITY)),
        };
    };
    let sub = format!("{element} <limit>");
    let lower = parse_f64(&sub, n, "lower")?.unwrap_or(0.0);
    let upper = parse_f64(&sub, n, "upper")?.unwrap_or(0.0);
    let velocity = parse_f64(&sub, n, "velocity")?.unwrap_or(f64::INFINITY);
    let effort = parse_f64(&sub, n, "effort")?.unwrap_or(f64::INFINITY);
    for (attr, value) in [("velocity", velocity), ("effort", effort)] {
        if value < 0.0 {
            return Err(urdf_error(&sub, format!("{attr} limit {value} is negative")));
        }
    }
    if let JointType::Moving(JointKind::Continuous) = kind {
        return Ok((f64::NEG_INFINITY, f64::INFINITY, velocity, effort));
    }
    if lower > upper {
        return Err(urdf_error(&sub, format!("lower limit {lower} > upper limit {upper}")));
    }
    Ok((lower, upper, velocity, effort))
}

fn parse_inertial(link_element: &str, node: Node) -> Result<Inertial> {
    let element = format!("{link_element} <inertial>");
    let origin = parse_origin(&element, node)?;

    let mass_element = format!("{link_element} <mass>");
    let mass = child(node, "mass")
        .ok_or_else(|| urdf_error(&element, "missing <mass value=\"…\"/>"))
        .and_then(|n| parse_f64(&mass_element, n, "value"))?
        .ok_or_else(|| urdf_error(&mass_element, "missing attribute value"))?;
    if mass < 0.0 {
        return Err(urdf_error(&mass_element, format!("negative mass {mass}")));
    }

    let inertia_element = format!("{link_element} <inertia>");
    let n = child(node, "inertia").ok_or_else(|| {
        urdf_error(
            &element,
            "missing <inertia ixx=\"…\" ixy=\"…\" ixz=\"…\" iyy=\"…\" iyz=\"…\" izz=\"…\"/>",
        )
    })?;
    let entry = |attr: &str| -> Result<f64> {
        parse_f64(&inertia_element, n, attr)?
            .ok_or_else(|| urdf_error(&inertia_element, format!("missing attribute {attr}")))
    };
    let (ixx, ixy, ixz) = (entry("ixx")?, entry("ixy")?, entry("ixz")?);
    let (iyy, iyz, izz) = (entry("iyy")?, entry("iyz")?, entry("izz")?);
    let inertia = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    // Its own largest entry is the scale: a link's defect is judged against its own inertia.
    let verdict = assess(&inertia, inertia.amax());
    Ok(Inertial {
        mass,
        origin,
        inertia,
        verdict,
    })
}

pub(super) fn urdf_error(element: impl Into<String>, reason: impl Into<String>) -> Error {
    Error::Urdf {
        element: element.into(),
        reason: reason.into(),
    }
}

/// The child elements of `node` with local name `tag`, in document order.
fn children<'a, 'input: 'a>(node: Node<'a, 'input>, tag: &'a str) -> impl Iterator<Item = Node<'a, 'input>> + 'a {
    node.children()
        .filter(move |n| n.is_element() && n.tag_name().name() == tag)
}

/// The first child element of `node` with local name `tag`.
fn child<'a, 'input>(node: Node<'a, 'input>, tag: &str) -> Option<Node<'a, 'input>> {
    node.children().find(|n| n.is_element() && n.tag_name().name() == tag)
}

/// `attr` of `node` as `N` finite numbers separated by whitespace; `None` when absent.
fn parse_floats<const N: usize>(element: &str, node: Node, attr: &str) -> Result<Option<[f64; N]>> {
    let Some(text) = node.attribute(attr) else {
        return Ok(None);
    };
    let words: Vec<&str> = text.split_whitespace().collect();
    let bad = |why: String| urdf_error(element, format!("attribute {attr}={text:?}: {why}"));
    if words.len() != N {
        let noun = if N == 1 { "number" } else { "numbers" };
        return Err(bad(format!("expected {N} {noun}, got {}", words.len())));
    }
    let mut values = [0.0; N];
    for (value, word) in values.iter_mut().zip(&words) {
        *value = word
            .parse::<f64>()
            .map_err(|_| bad(format!("{word:?} is not a number")))?;
        if !value.is_finite() {
            return Err(bad(format!("{word:?} is not a finite number")));
        }
    }
    Ok(Some(values))
}

fn parse_f64(element: &str, node: Node, attr: &str) -> Result<Option<f64>> {
    Ok(parse_floats::<1>(element, node, attr)?.map(|[x]| x))
}

fn parse_vec3(element: &str, node: Node, attr: &str) -> Result<Option<Vector3<f64>>> {
    Ok(parse_floats::<3>(element, node, attr)?.map(Vector3::from))
}

/// The `<origin xyz rpy>` child of `node` as Trans(xyz)·Rot(rpy); the identity when absent.
fn parse_origin(owner: &str, node: Node) -> Result<Se3> {
    let Some(n) = child(node, "origin") else {
        return Ok(Se3::identity());
    };
    let element = format!("{owner} <origin>");
    let xyz = parse_vec3(&element, n, "xyz")?.unwrap_or_else(Vector3::zeros);
    let rpy = parse_vec3(&element, n, "rpy")?.unwrap_or_else(Vector3::zeros);
    Ok(Se3::from_parts(So3::from_rpy(&rpy), xyz))
}
