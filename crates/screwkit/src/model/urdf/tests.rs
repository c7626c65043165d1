//! The parser as a whole, through [`parse_chain`]: a small arm computed by hand, a tree, and one
//! bad document of each kind.

use super::*;
use crate::error::Error;
use crate::model::Robot;
use crate::rigid::So3;
use approx::assert_relative_eq;
use nalgebra::Matrix3;

/// The `(element, reason)` of the [`Error::Urdf`] that parsing `xml` must give.
fn urdf_err(xml: &str, base: Option<&str>, tip: Option<&str>) -> (String, String) {
    match parse_chain(xml, base, tip) {
        Err(Error::Urdf { element, reason }) => (element, reason),
        other => panic!("expected Error::Urdf, got {other:?}"),
    }
}

/// Asserts the error names `element` (a substring) and its reason contains `word`.
fn assert_urdf_err(xml: &str, base: Option<&str>, tip: Option<&str>, element: &str, word: &str) {
    let (e, r) = urdf_err(xml, base, tip);
    assert!(
        e.contains(element),
        "element {e:?} should contain {element:?} (reason: {r})"
    );
    assert!(r.contains(word), "reason {r:?} should contain {word:?} (element: {e})");
}

fn robot(body: &str) -> String {
    format!(r#"<robot name="r">{body}</robot>"#)
}

fn link(name: &str) -> String {
    format!(r#"<link name="{name}"/>"#)
}

/// A link with a point-ish mass `m` at `xyz` and inertia diag(i, i, i).
fn massive_link(name: &str, m: f64, xyz: &str, i: f64) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{xyz}"/><mass value="{m}"/>
               <inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial></link>"#
    )
}

/// A joint of type `kind` from `parent` to `child` with a limit and `extra` children.
fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
               <limit lower="-1" upper="1" effort="1" velocity="1"/>{extra}</joint>"#
    )
}

fn rev(name: &str, parent: &str, child: &str) -> String {
    joint(name, "revolute", parent, child, "")
}

/// a → b → c through revolute joints j1, j2, with `j2` replaced by `j2_xml` when given.
fn three(j2_xml: Option<&str>) -> String {
    let j2 = j2_xml.map_or_else(|| rev("j2", "b", "c"), str::to_owned);
    robot(&format!(
        "{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        rev("j1", "a", "b"),
        j2
    ))
}

// -----------------------------------------------------------------------------------------
// A small arm computed by hand
// -----------------------------------------------------------------------------------------

const ARM: &str = r#"
      <robot name="two_link">
        <link name="base">
          <inertial><origin xyz="0 0 0.1"/><mass value="2"/>
            <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
          <visual><geometry><box size="1 1 1"/></geometry></visual>
        </link>
        <link name="upper">
          <inertial><origin xyz="0.5 0 0" rpy="0 0 1.5707963267948966"/><mass value="1"/>
            <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
        </link>
        <link name="fore">
          <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
            <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
        </link>
        <link name="tool">
          <inertial><mass value="0.5"/>
            <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
        </link>
        <joint name="shoulder" type="revolute">
          <parent link="base"/><child link="upper"/>
          <origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/>
          <axis xyz="0 0 2"/>
          <limit lower="-1" upper="1" effort="10" velocity="2"/>
        </joint>
        <joint name="elbow" type="revolute">
          <parent link="upper"/><child link="fore"/>
          <origin xyz="1 0 0" rpy="1.5707963267948966 0 0"/>
          <axis xyz="0 0 1"/>
          <limit lower="-2" upper="2.5"/>
        </joint>
        <joint name="tool_joint" type="fixed">
          <parent link="fore"/><child link="tool"/>
          <origin xyz="0.5 0 0"/>
        </joint>
        <transmission name="t1"><joint name="shoulder"/></transmission>
        <gazebo reference="upper"><material>Gazebo/Red</material></gazebo>
      </robot>"#;

#[test]
fn hand_computed_arm() {
    let chain = parse_chain(ARM, None, None).unwrap();
    assert_eq!(chain.robot_name, "two_link");
    assert_eq!((chain.base.as_str(), chain.tip.as_str()), ("base", "tool"));
    assert_eq!(chain.joints.len(), 2, "the fixed tool joint is merged");
    let (sh, el) = (&chain.joints[0], &chain.joints[1]);
    assert_eq!((sh.name.as_str(), sh.child_link.as_str()), ("shoulder", "upper"));
    assert_eq!((el.name.as_str(), el.child_link.as_str()), ("elbow", "fore"));
    assert_eq!((sh.kind, el.kind), (JointKind::Revolute, JointKind::Revolute));

    // Shoulder: Trans(0, 0, 1)·Rz(π/2), which maps x̂ → ŷ, ŷ → −x̂.
    let rz = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    assert_relative_eq!(*sh.pose_home.translation(), Vector3::new(0.0, 0.0, 1.0));
    assert_relative_eq!(*sh.pose_home.rotation().matrix(), rz, epsilon = 1e-15);
    // Elbow: shoulder·Trans(1, 0, 0)·Rx(π/2). Position (0, 0, 1) + Rz(π/2)(1, 0, 0) =
    // (0, 1, 1). Rotation Rz·Rx has columns Rz·x̂ = ŷ, Rz·(Rx ŷ = ẑ) = ẑ, Rz·(Rx ẑ = −ŷ) = x̂.
    let r_el = Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    assert_relative_eq!(
        *el.pose_home.translation(),
        Vector3::new(0.0, 1.0, 1.0),
        epsilon = 1e-15
    );
    assert_relative_eq!(*el.pose_home.rotation().matrix(), r_el, epsilon = 1e-15);
    // Tip: elbow·Trans(0.5, 0, 0): (0, 1, 1) + R_el(0.5, 0, 0) = (0, 1.5, 1), rotation R_el.
    assert_relative_eq!(
        *chain.tip_pose_home.translation(),
        Vector3::new(0.0, 1.5, 1.0),
        epsilon = 1e-15
    );
    assert_relative_eq!(*chain.tip_pose_home.rotation().matrix(), r_el, epsilon = 1e-15);

    // Axes in the joint frame: (0, 0, 2) normalised; the elbow's ẑ is x̂ in the base frame.
    assert_eq!(sh.axis, Vector3::z());
    assert_eq!(el.axis, Vector3::z());
    assert_relative_eq!(
        el.pose_home.rotation().matrix() * el.axis,
        Vector3::x(),
        epsilon = 1e-15
    );

    // Limits: given, and +∞ for absent velocity and effort.
    assert_eq!(
        (sh.lower, sh.upper, sh.effort_limit, sh.velocity_limit),
        (-1.0, 1.0, 10.0, 2.0)
    );
    assert_eq!((el.lower, el.upper), (-2.0, 2.5));
    assert_eq!((el.effort_limit, el.velocity_limit), (f64::INFINITY, f64::INFINITY));

    // Base body: the base link alone, mass 2 at (0, 0, 0.1), inertia 0.1·1.
    assert_eq!(chain.base_body.mass, 2.0);
    assert_relative_eq!(chain.base_body.com, Vector3::new(0.0, 0.0, 0.1));
    assert_relative_eq!(chain.base_body.i_c, Matrix3::identity() * 0.1);

    // Shoulder body: "upper" alone, mass 1 at (0.5, 0, 0); its inertia diag(0.01, 0.02, 0.03)
    // is turned by Rz(π/2) of its inertial origin: Rz diag(a, b, c) Rzᵀ = diag(b, a, c).
    assert_eq!(sh.body.mass, 1.0);
    assert_relative_eq!(sh.body.com, Vector3::new(0.5, 0.0, 0.0), epsilon = 1e-15);
    assert_relative_eq!(
        sh.body.i_c,
        Matrix3::from_diagonal(&Vector3::new(0.02, 0.01, 0.03)),
        epsilon = 1e-15
    );

    // Elbow body: "fore" (0.5 kg at x = 0.25) and the fixed "tool" (0.5 kg at x = 0.5 in the
    // elbow frame): 1 kg at x = 0.375. Each is d = ∓0.125 x̂ from it, so Steiner adds
    // 0.5·0.125²·diag(0, 1, 1) = diag(0, 0.0078125, 0.0078125) for each:
    // diag(0.001 + 0.001, 0.002 + 0.001 + 0.015625, 0.002 + 0.001 + 0.015625).
    assert_eq!(el.body.mass, 1.0);
    assert_relative_eq!(el.body.com, Vector3::new(0.375, 0.0, 0.0), epsilon = 1e-15);
    assert_relative_eq!(
        el.body.i_c,
        Matrix3::from_diagonal(&Vector3::new(0.002, 0.018_625, 0.018_625)),
        epsilon = 1e-15
    );
}

#[test]
fn explicit_base_and_tip_cut_the_chain() {
    // From "upper" to "fore": one joint, poses relative to "upper"; "base" is the fixed world,
    // and "tool", beyond the tip, rides on the elbow's body.
    let chain = parse_chain(ARM, Some("upper"), Some("fore")).unwrap();
    assert_eq!(chain.joints.len(), 1);
    let el = &chain.joints[0];
    assert_relative_eq!(*el.pose_home.translation(), Vector3::new(1.0, 0.0, 0.0));
    assert_relative_eq!(*chain.tip_pose_home.translation(), Vector3::new(1.0, 0.0, 0.0));
    assert_eq!(el.body.mass, 1.0);
    assert_relative_eq!(el.body.com, Vector3::new(0.375, 0.0, 0.0), epsilon = 1e-15);
    assert_eq!(chain.base_body.mass, 1.0, "the base body is \"upper\"");
    assert_relative_eq!(chain.base_body.com, Vector3::new(0.5, 0.0, 0.0), epsilon = 1e-15);

    // Base = tip: no joints, identity pose, and everything below rides on the base.
    let chain = parse_chain(ARM, Some("fore"), Some("fore")).unwrap();
    assert!(chain.joints.is_empty());
    assert_eq!(chain.tip_pose_home, Se3::identity());
    assert_eq!(chain.base_body.mass, 1.0);
    assert_relative_eq!(chain.base_body.com, Vector3::new(0.375, 0.0, 0.0), epsilon = 1e-15);
}

#[test]
fn fixed_joints_before_the_first_moving_joint_compose_into_its_pose() {
    // world →(fixed, z = 1) mount →(fixed, x = 2, yaw π/2) shoulder link → prismatic along ẑ.
    let xml = robot(&format!(
        r#"{}{}{}{}
               <joint name="f1" type="fixed"><parent link="world"/><child link="mount"/>
                 <origin xyz="0 0 1"/></joint>
               <joint name="f2" type="fixed"><parent link="mount"/><child link="s"/>
                 <origin xyz="2 0 0" rpy="0 0 1.5707963267948966"/></joint>
               <joint name="p" type="prismatic"><parent link="s"/><child link="slider"/>
                 <origin xyz="1 0 0"/><axis xyz="0 0 -1"/>
                 <limit lower="0" upper="0.5" effort="100" velocity="0.1"/></joint>"#,
        link("world"),
        massive_link("mount", 3.0, "0 0 0", 0.0),
        link("s"),
        link("slider"),
    ));
    let chain = parse_chain(&xml, None, None).unwrap();
    assert_eq!(chain.joints.len(), 1);
    let p = &chain.joints[0];
    assert_eq!(p.kind, JointKind::Prismatic);
    assert_eq!(p.axis, -Vector3::z());
    assert_eq!((p.lower, p.upper), (0.0, 0.5));
    // (0, 0, 1) + (2, 0, 0) + Rz(π/2)(1, 0, 0) = (2, 1, 1).
    assert_relative_eq!(*p.pose_home.translation(), Vector3::new(2.0, 1.0, 1.0), epsilon = 1e-15);
    // The mount rides on the base: 3 kg at (0, 0, 1).
    assert_eq!(chain.base_body.mass, 3.0);
    assert_relative_eq!(chain.base_body.com, Vector3::new(0.0, 0.0, 1.0));
    // A massless body is exactly zero.
    assert_eq!(p.body, SpatialInertia::zero());
}

#[test]
fn continuous_joints_are_unbounded_whatever_their_limit() {
    let xml = three(Some(&joint("j2", "continuous", "b", "c", "")));
    let chain = parse_chain(&xml, None, None).unwrap();
    let j2 = &chain.joints[1];
    assert_eq!(j2.kind, JointKind::Continuous);
    assert_eq!((j2.lower, j2.upper), (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!((j2.velocity_limit, j2.effort_limit), (1.0, 1.0));
    // Without <limit> at all.
    let xml = three(Some(
        r#"<joint name="j2" type="continuous"><parent link="b"/><child link="c"/></joint>"#,
    ));
    let j2 = parse_chain(&xml, None, None).unwrap().joints[1].clone();
    assert_eq!((j2.lower, j2.upper), (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(j2.axis, Vector3::x(), "the default axis");
}

// -----------------------------------------------------------------------------------------
// A tree
// -----------------------------------------------------------------------------------------

/// base →(j1: revolute, z = 1) torso, which carries two arms:
/// left (y = +0.5) and right (y = −0.5, yaw π), the right one a mimic of the left.
fn tree() -> String {
    robot(&format!(
        r#"{}{}{}{}
               <joint name="j1" type="revolute"><parent link="base"/><child link="torso"/>
                 <origin xyz="0 0 1"/><axis xyz="0 0 1"/>
                 <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
               <joint name="left" type="revolute"><parent link="torso"/><child link="left_arm"/>
                 <origin xyz="0 0.5 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
               <joint name="right" type="revolute"><parent link="torso"/><child link="right_arm"/>
                 <origin xyz="0 -0.5 0" rpy="0 0 3.141592653589793"/>
                 <limit lower="-1" upper="1" effort="1" velocity="1"/>
                 <mimic joint="left" multiplier="-1" offset="0"/></joint>"#,
        link("base"),
        massive_link("torso", 4.0, "0 0 0", 0.1),
        massive_link("left_arm", 1.0, "0.2 0 0", 0.0),
        massive_link("right_arm", 2.0, "0.3 0 0", 0.0),
    ))
}

#[test]
fn tree_default_tip_lists_the_leaves() {
    assert_urdf_err(&tree(), None, None, "robot", r#""left_arm", "right_arm""#);
}

#[test]
fn tree_with_a_tip_lumps_the_other_branch() {
    let chain = parse_chain(&tree(), None, Some("left_arm")).unwrap();
    let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "left"]);
    // The right arm (a mimic joint, off the chain: held at zero) rides on the torso.
    // Its CoM in the torso frame: (0, −0.5, 0) + Rz(π)(0.3, 0, 0) = (−0.3, −0.5, 0).
    // Total 4 + 2 = 6 kg at (2·(−0.3, −0.5, 0))/6 = (−0.1, −1/6, 0).
    let torso = &chain.joints[0].body;
    assert_eq!(torso.mass, 6.0);
    assert_relative_eq!(torso.com, Vector3::new(-0.1, -1.0 / 6.0, 0.0), epsilon = 1e-15);
    // About that CoM: torso (4 kg, 0.1·1) at d₁ = (0.1, 1/6, 0), right arm (2 kg, point) at
    // d₂ = (−0.2, −1/3, 0). Σ m d dᵀ: xx = 4·0.01 + 2·0.04 = 0.12, yy = 4/36 + 2/9 = 1/3,
    // xy = 4·(0.1/6) + 2·(0.2/3) = 0.2; Σ m‖d‖² = 0.12 + 1/3. So
    // I = 0.1·1 + (0.12 + 1/3)·1 − Σ m d dᵀ.
    #[rustfmt::skip]
    let expected = Matrix3::new(
        0.1 + 1.0 / 3.0, -0.2, 0.0,
        -0.2, 0.1 + 0.12, 0.0,
        0.0, 0.0, 0.1 + 0.12 + 1.0 / 3.0,
    );
    assert_relative_eq!(torso.i_c, expected, epsilon = 1e-14);
    // The left arm is its own body: 1 kg at (0.2, 0, 0) in its joint frame.
    let left = &chain.joints[1];
    assert_eq!(left.body.mass, 1.0);
    assert_relative_eq!(left.body.com, Vector3::new(0.2, 0.0, 0.0));
    assert_relative_eq!(*left.pose_home.translation(), Vector3::new(0.0, 0.5, 1.0));
}

#[test]
fn off_chain_joints_of_any_type_are_held_at_zero() {
    // A floating joint off the chain is fine; the base here is "torso", so "base" is world.
    let xml = tree().replace(
        r#"type="revolute"><parent link="torso"/><child link="right_arm"/>"#,
        r#"type="floating"><parent link="torso"/><child link="right_arm"/>"#,
    );
    assert!(xml.contains("floating"));
    let chain = parse_chain(&xml, Some("torso"), Some("left_arm")).unwrap();
    assert_eq!(chain.joints.len(), 1);
    assert_eq!(chain.base_body.mass, 6.0);
    assert_relative_eq!(
        chain.base_body.com,
        Vector3::new(-0.1, -1.0 / 6.0, 0.0),
        epsilon = 1e-15
    );
}

// -----------------------------------------------------------------------------------------
// Bad documents, one kind each
// -----------------------------------------------------------------------------------------

#[test]
fn not_xml() {
    assert_urdf_err(r#"<robot><link name="a"></robot>"#, None, None, "document", "");
    let (e, r) = urdf_err("not xml at all", None, None);
    assert_eq!(e, "document");
    assert!(!r.is_empty());
}

#[test]
fn root_not_robot() {
    assert_urdf_err(r#"<sdf><link name="a"/></sdf>"#, None, None, "document", "<robot>");
}

#[test]
fn no_links() {
    assert_urdf_err(r#"<robot name="r"/>"#, None, None, "robot", "no links");
}

#[test]
fn duplicate_link() {
    let xml = robot(&format!("{}{}", link("a"), link("a")));
    assert_urdf_err(&xml, None, None, r#"link "a""#, "duplicate");
}

#[test]
fn duplicate_joint() {
    let xml = robot(&format!(
        "{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        rev("j", "a", "b"),
        rev("j", "b", "c")
    ));
    assert_urdf_err(&xml, None, None, r#"joint "j""#, "duplicate");
}

#[test]
fn missing_parent_link() {
    let xml = three(Some(&rev("j2", "nowhere", "c")));
    assert_urdf_err(&xml, None, None, r#"joint "j2""#, "missing link");
    assert!(urdf_err(&xml, None, None).1.contains("nowhere"));
}

#[test]
fn missing_child_link() {
    let xml = three(Some(&rev("j2", "b", "nowhere")));
    assert_urdf_err(&xml, None, None, r#"joint "j2""#, "missing link");
    assert!(urdf_err(&xml, None, None).1.contains("child"));
}

#[test]
fn link_with_two_parents() {
    let xml = robot(&format!(
        "{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        rev("j1", "a", "c"),
        rev("j2", "b", "c")
    ));
    assert_urdf_err(&xml, None, None, r#"link "c""#, "loop");
}

#[test]
fn cycle() {
    // r → a → b → c → a: every link of the cycle has one parent, yet none is reached from r.
    let xml = robot(&format!(
        "{}{}{}{}{}{}{}",
        link("r"),
        link("a"),
        link("b"),
        link("c"),
        rev("j1", "a", "b"),
        rev("j2", "b", "c"),
        rev("j3", "c", "a"),
    ));
    let (e, r) = urdf_err(&xml, None, None);
    assert_eq!(e, r#"joint "j3""#, "the joint closing the cycle ({r})");
    assert!(r.contains("loop") && r.contains("cycle"), "{r}");
    assert!(r.contains(r#""a" → "b" → "c" → "a""#), "{r}");
    // A joint from a link to itself.
    let xml = robot(&format!("{}{}", link("a"), rev("self", "a", "a")));
    assert_urdf_err(&xml, None, None, r#"joint "self""#, "cycle");
}

#[test]
fn two_roots() {
    let xml = robot(&format!(
        "{}{}{}{}",
        link("b"),
        link("a"),
        link("c"),
        rev("j", "a", "c")
    ));
    assert_urdf_err(
        &xml,
        None,
        None,
        "robot",
        r#"root link (a link that is no joint's child): "a", "b""#,
    );
}

#[test]
fn floating_joint_on_the_chain() {
    let xml = three(Some(&joint("j2", "floating", "b", "c", "")));
    assert_urdf_err(
        &xml,
        None,
        None,
        r#"joint "j2""#,
        "cannot be represented in a serial chain",
    );
}

#[test]
fn planar_joint_on_the_chain() {
    let xml = three(Some(&joint("j2", "planar", "b", "c", "")));
    assert_urdf_err(&xml, None, None, r#"joint "j2""#, "planar");
}

#[test]
fn unknown_joint_type_on_the_chain() {
    let xml = three(Some(&joint("j2", "spherical", "b", "c", "")));
    assert_urdf_err(&xml, None, None, r#"joint "j2""#, "serial chain");
}

#[test]
fn mimic_joint_following_a_joint_on_the_chain_loads_as_an_independent_joint() {
    use crate::model::{Doubt, LoadedBecause};
    // As Pinocchio loads it by default (mimic=False): j2 keeps its own name, coordinate, limits
    // and home pose (the offset ignored), and a warning names the coupling left out.
    let origin = r#"<origin xyz="0 0 1"/><axis xyz="0 1 0"/>"#;
    let mimic = format!(r#"{origin}<mimic joint="j1" multiplier="-2" offset="0.3"/>"#);
    let free = three(Some(&joint("j2", "revolute", "b", "c", origin)));
    let coupled = three(Some(&joint("j2", "revolute", "b", "c", &mimic)));
    let (a, b) = (
        parse_chain(&free, None, None).unwrap(),
        parse_chain(&coupled, None, None).unwrap(),
    );
    assert_eq!(a.joints, b.joints);
    assert_eq!(a.tip_pose_home, b.tip_pose_home);
    let [w] = &b.warnings[..] else {
        panic!("{:?}", b.warnings)
    };
    assert_eq!((w.link.as_str(), w.what.as_str()), ("c", "URDF <mimic>"));
    assert_eq!(w.loaded_because, LoadedBecause::AsIndependentJoints);
    let Doubt::MimicOnChain {
        joint: name,
        master,
        multiplier,
        offset,
    } = &w.defect
    else {
        panic!("{w}")
    };
    assert_eq!(
        (name.as_str(), master.as_str(), *multiplier, *offset),
        ("j2", "j1", -2.0, 0.3)
    );
    let text = w.to_string();
    for part in [
        r#"joint "j2" mimics joint "j1""#,
        "-2",
        "0.3",
        "independent",
        "Pinocchio",
    ] {
        assert!(text.contains(part), "{text}");
    }
    let r = Robot::from_urdf(&coupled, None, None).unwrap();
    assert_eq!(r.joint_names(), ["j1", "j2"]);
    assert_eq!(r.warnings(), &b.warnings[..]);
    // A master that is not a moving joint is still refused, on the chain or off it.
    let fixed = robot(&format!(
        "{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        joint("j1", "fixed", "a", "b", ""),
        joint("j2", "revolute", "b", "c", r#"<mimic joint="j1"/>"#)
    ));
    assert_urdf_err(&fixed, None, None, r#"joint "j2" <mimic>"#, "is not a moving joint");
}

#[test]
fn mimic_joint_following_a_joint_that_does_not_exist() {
    let xml = three(Some(&joint("j2", "revolute", "b", "c", r#"<mimic joint="j9"/>"#)));
    assert_urdf_err(&xml, None, None, r#"joint "j2" <mimic>"#, r#""j9", does not exist"#);
    let xml = three(Some(&joint("j2", "revolute", "b", "c", "<mimic/>")));
    assert_urdf_err(&xml, None, None, r#"joint "j2" <mimic>"#, "missing attribute joint");
}

#[test]
fn mimic_joint_as_the_tip_follows_its_multiplier_and_offset() {
    // The right arm follows the left with multiplier −1; with an offset of 0.25 rad too.
    let xml = tree().replace(r#"multiplier="-1" offset="0""#, r#"multiplier="-1" offset="0.25""#);
    let chain = parse_chain(&xml, None, Some("right_arm")).unwrap();
    let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        ["j1", "left"],
        "the mimic joint takes the coordinate of the one it follows"
    );
    let right = &chain.joints[1];
    assert_eq!((right.multiplier, right.mimics.as_deref()), (-1.0, Some("right")));
    assert_eq!((right.lower, right.upper), (-1.0, 1.0));
    // At q = 0 the right arm stands at its offset: Rz(π)·Rx(0.25) (the default axis is x).
    let expected = So3::exp(&Vector3::new(0.0, 0.0, std::f64::consts::PI)).matrix()
        * So3::exp(&Vector3::new(0.25, 0.0, 0.0)).matrix();
    assert_relative_eq!(*right.pose_home.rotation().matrix(), expected, epsilon = 1e-15);
    // Its screw axis is −1 times the joint's: θ_right = −q + 0.25
    let r = crate::model::Robot::from_chain(&chain).unwrap();
    let axis = right.pose_home.rotation().matrix() * Vector3::x();
    assert_relative_eq!(r.screws_space()[1].w, -axis, epsilon = 1e-15);
    for q in [-0.7, 0.0, 0.4] {
        // the tip turned by q about the joint axis: the right arm at −q (+ the offset)
        let t = r.fk(&[0.0, q]).unwrap();
        let turned = right.pose_home.rotation().matrix() * So3::exp(&Vector3::new(-q, 0.0, 0.0)).matrix();
        assert_relative_eq!(*t.rotation().matrix(), turned, epsilon = 1e-14);
    }
}

#[test]
fn malformed_number() {
    let xml = three(Some(&joint("j2", "revolute", "b", "c", r#"<origin xyz="1 2"/>"#)));
    let (e, r) = urdf_err(&xml, None, None);
    assert_eq!(e, r#"joint "j2" <origin>"#);
    assert!(
        r.contains("xyz") && r.contains(r#""1 2""#) && r.contains("expected 3 numbers"),
        "{r}"
    );
    let xml = three(Some(&joint("j2", "revolute", "b", "c", r#"<origin rpy="0 zero 0"/>"#)));
    assert_urdf_err(&xml, None, None, r#"joint "j2" <origin>"#, r#""zero" is not a number"#);
}

#[test]
fn nan_number() {
    let xml = three(Some(&joint("j2", "revolute", "b", "c", r#"<axis xyz="NaN 0 1"/>"#)));
    assert_urdf_err(&xml, None, None, r#"joint "j2" <axis>"#, "not a finite number");
    let xml = robot(&massive_link("a", 1.0, "0 0 0", 0.1).replace(r#"value="1""#, r#"value="inf""#));
    assert_urdf_err(&xml, None, None, r#"link "a" <mass>"#, "finite");
}

#[test]
fn zero_axis() {
    let xml = three(Some(&joint("j2", "revolute", "b", "c", r#"<axis xyz="0 0 0"/>"#)));
    assert_urdf_err(&xml, None, None, r#"joint "j2" <axis>"#, "zero");
}

#[test]
fn lower_above_upper() {
    let xml = three(Some(
        r#"<joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>
               <limit lower="1" upper="0.5"/></joint>"#,
    ));
    assert_urdf_err(&xml, None, None, r#"joint "j2" <limit>"#, "lower");
}

#[test]
fn negative_mass() {
    let xml = robot(&massive_link("a", -1.0, "0 0 0", 0.1));
    assert_urdf_err(&xml, None, None, r#"link "a""#, "negative mass");
}

#[test]
fn inertia_not_positive_semi_definite() {
    // Eigenvalues of [[1, 2, 0], [2, 1, 0], [0, 0, 1]] are 3, 1, −1: refused on a link that moves
    // (before the policy of issue 17 this link was the root, refused too; there it now warns,
    // see `a_bad_inertia_that_does_not_move_is_a_warning`).
    let xml = robot(&format!(
        r#"{}<link name="a"><inertial><mass value="1"/>
                 <inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>{}"#,
        link("root"),
        rev("j", "root", "a")
    ));
    assert_urdf_err(&xml, None, None, r#"link "a" <inertia>"#, "positive semi-definite");
    let (_, reason) = urdf_err(&xml, None, None);
    assert!(
        reason.contains("λ1 = -1.000000e0") && reason.contains(r#"joint "j""#),
        "{reason}"
    );
    assert!(matches!(Robot::from_urdf(&xml, None, None), Err(Error::Urdf { .. })));
}

/// A link with mass 1 at its origin and the inertia matrix given as (ixx, ixy, ixz, iyy, iyz, izz).
fn link_with_inertia(name: &str, i: [&str; 6]) -> String {
    let [ixx, ixy, ixz, iyy, iyz, izz] = i;
    format!(
        r#"<link name="{name}"><inertial><mass value="1"/><inertia ixx="{ixx}" ixy="{ixy}"
               ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" izz="{izz}"/></inertial></link>"#
    )
}

/// The only warning of a robot, which must have exactly one.
fn only_warning(r: &Robot) -> &crate::model::ModelWarning {
    match r.warnings() {
        [w] => w,
        other => panic!("expected one warning, got {other:?}"),
    }
}

#[test]
fn a_bad_inertia_that_does_not_move_is_a_warning() {
    use crate::model::{Doubt, LoadedBecause};
    use crate::rigid::InertiaDefect;
    // Romeo's root link `body` (romeo_laas_small.urdf): smallest eigenvalue −2.13e-2.
    let romeo_body = [
        "0.0564204",
        "7.26322e-05",
        "-0.0575115",
        "0.0521042",
        "-3.39086e-05",
        "0.021185",
    ];
    let xml = robot(&format!(
        "{}{}{}{}{}",
        link_with_inertia("body", romeo_body),
        massive_link("a", 1.0, "0 0 0", 0.1),
        massive_link("b", 1.0, "0 0 0", 0.1),
        rev("j1", "body", "a"),
        rev("j2", "a", "b"),
    ));
    // the root is the base: it does not move
    let r = Robot::from_urdf(&xml, None, None).unwrap();
    let w = only_warning(&r);
    assert_eq!((w.link.as_str(), w.what.as_str()), ("body", "URDF <inertia>"));
    assert_eq!(w.loaded_because, LoadedBecause::DoesNotMove);
    let Doubt::Inertia(InertiaDefect::NotPositiveSemiDefinite {
        moments: [l1, ..],
        scale,
    }) = w.defect
    else {
        panic!("{w}")
    };
    assert!((l1 + 2.134_675e-2).abs() < 1e-8 && scale == 0.057_511_5, "{w}");
    assert!(w.to_string().contains("does not move"), "{w}");
    // a chain from `a` on: `body` is not below the base, part of the fixed world
    let r = Robot::from_urdf(&xml, Some("a"), None).unwrap();
    assert_eq!(only_warning(&r).loaded_because, LoadedBecause::DoesNotMove);
    // the same link fixed to the base (TIAGo's base antenna: 1 mg, eigenvalue −3.5e-8 kg·m², that
    // is −0.58 of its own largest entry)
    let antenna = [
        "0.00000002371",
        "0.00000006119",
        "0.00000001179",
        "0.00000002833",
        "0.00000000774",
        "0.00000003849",
    ];
    let xml = robot(&format!(
        "{}{}{}{}{}",
        link("base"),
        link_with_inertia("antenna", antenna),
        massive_link("a", 1.0, "0 0 0", 0.1),
        joint("fix", "fixed", "base", "antenna", ""),
        rev("j1", "base", "a"),
    ));
    let r = Robot::from_urdf(&xml, None, Some("a")).unwrap();
    assert_eq!(only_warning(&r).link, "antenna");
    // and moving, it is refused
    let xml = robot(&format!(
        "{}{}{}",
        link("base"),
        link_with_inertia("antenna", antenna),
        rev("j1", "base", "antenna"),
    ));
    assert_urdf_err(
        &xml,
        None,
        None,
        r#"link "antenna" <inertia>"#,
        "positive semi-definite",
    );
}

#[test]
fn a_moving_inertia_positive_semi_definite_to_rounding_is_a_warning() {
    use crate::model::{Doubt, LoadedBecause};
    use crate::rigid::InertiaDefect;
    // [[½, ½ + 3.5e-8], [½ + 3.5e-8, ½]] has eigenvalues −3.5e-8 and 1 + 3.5e-8; with izz = 1 the
    // largest entry is 1, so λ1 is −3.5e-8 relative.
    let xml = robot(&format!(
        "{}{}{}",
        link("base"),
        link_with_inertia("a", ["0.5", "0.500000035", "0", "0.5", "0", "1"]),
        rev("j1", "base", "a"),
    ));
    assert!(parse_chain(&xml, None, None).unwrap().warnings.is_empty());
    let r = Robot::from_urdf(&xml, None, None).unwrap();
    let w = only_warning(&r);
    assert_eq!((w.link.as_str(), w.what.as_str()), ("a", "inertia G_1"));
    assert_eq!(w.loaded_because, LoadedBecause::WithinRounding);
    let Doubt::Inertia(InertiaDefect::NotPositiveSemiDefinite { moments: [l1, ..], .. }) = w.defect else {
        panic!("{w}")
    };
    assert!((l1 + 3.5e-8).abs() < 1e-12, "{w}");
}

#[test]
fn a_triangle_inequality_violation_is_a_warning() {
    use crate::model::{Doubt, LoadedBecause};
    use crate::rigid::InertiaDefect;
    // principal moments 0.1, 0.1, 1: 0.1 + 0.1 < 1 by 0.8
    let xml = robot(&format!(
        "{}{}{}",
        link("base"),
        link_with_inertia("a", ["0.1", "0", "0", "0.1", "0", "1"]),
        rev("j1", "base", "a"),
    ));
    let r = Robot::from_urdf(&xml, None, None).unwrap();
    let w = only_warning(&r);
    assert_eq!((w.link.as_str(), w.loaded_because), ("a", LoadedBecause::NotEnforced));
    let Doubt::Inertia(InertiaDefect::TriangleInequality { shortfall, .. }) = w.defect else {
        panic!("{w}")
    };
    assert_relative_eq!(shortfall, 0.8, epsilon = 1e-12);
    assert!(
        r.dynamics.as_ref().is_some_and(|d| d.kernel.is_some()),
        "the fast path still serves it"
    );
}

#[test]
fn base_not_found() {
    assert_urdf_err(&three(None), Some("nope"), None, r#"link "nope""#, "base");
}

#[test]
fn tip_not_found() {
    assert_urdf_err(&three(None), None, Some("nope"), r#"link "nope""#, "tip");
}

#[test]
fn tip_not_below_base() {
    assert_urdf_err(&three(None), Some("b"), Some("a"), r#"link "a""#, "not a descendant");
}

#[test]
fn revolute_without_limit() {
    let xml = three(Some(
        r#"<joint name="j2" type="revolute"><parent link="b"/><child link="c"/></joint>"#,
    ));
    assert_urdf_err(&xml, None, None, r#"joint "j2""#, "requires <limit>");
}

#[test]
fn prismatic_without_limit() {
    let xml = three(Some(
        r#"<joint name="j2" type="prismatic"><parent link="b"/><child link="c"/></joint>"#,
    ));
    assert_urdf_err(&xml, None, None, r#"joint "j2""#, "requires <limit>");
}

#[test]
fn missing_attributes() {
    let xml = robot(r#"<link name="a"/><link/>"#);
    assert_urdf_err(&xml, None, None, "link #2", "name");
    let xml = three(Some(r#"<joint name="j2"><parent link="b"/><child link="c"/></joint>"#));
    assert_urdf_err(&xml, None, None, r#"joint "j2""#, "type");
    let xml = three(Some(r#"<joint name="j2" type="fixed"><parent link="b"/></joint>"#));
    assert_urdf_err(&xml, None, None, r#"joint "j2""#, "<child");
    let xml = robot(r#"<link name="a"><inertial><mass value="1"/></inertial></link>"#);
    assert_urdf_err(&xml, None, None, r#"link "a" <inertial>"#, "<inertia");
}

#[test]
fn negative_velocity_limit() {
    let xml = three(Some(
        r#"<joint name="j2" type="revolute"><parent link="b"/><child link="c"/>
               <limit lower="0" upper="1" velocity="-1"/></joint>"#,
    ));
    assert_urdf_err(&xml, None, None, r#"joint "j2" <limit>"#, "negative");
}
