"""Robot.from_urdf: refused documents (one kind each) and small robots whose every number is derived by hand.

Conventions checked (URDF's, as documented in crates/screwkit/src/model/urdf.rs): a joint's <origin> is
Trans(xyz)·Rz(yaw)·Ry(pitch)·Rx(roll) in its parent link's frame; <axis> is in the joint frame; a revolute
screw axis is S = (ω, −ω × q) with ω and q in the base frame (MR §4.1.2), a prismatic one (0, v̂); the link
frame {i} has joint i's orientation and its origin at the centre of mass of what joint i moves.
"""

from __future__ import annotations

import errno
import math
import re
from pathlib import Path

import numpy as np
import pytest
import screwkit
from helpers import rot_x, rot_y, rot_z, urdf_path

Robot = screwkit.Robot

# ---------------------------------------------------------------------------------------------------------------
# Building blocks (the same shapes as the Rust tests' helpers)
# ---------------------------------------------------------------------------------------------------------------

LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def robot(body: str) -> str:
    return f'<robot name="r">{body}</robot>'


def link(name: str) -> str:
    return f'<link name="{name}"/>'


def massive_link(name: str, m: float | str, xyz: str = "0 0 0", i: float | tuple = 0.0) -> str:
    """A link with mass m whose centre of mass sits at xyz in the link frame, inertia diag(i) (i: 1 or 3 numbers)."""
    ixx, iyy, izz = i if isinstance(i, tuple) else (i, i, i)
    return (
        f'<link name="{name}"><inertial><origin xyz="{xyz}"/><mass value="{m}"/>'
        f'<inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial></link>'
    )


def joint(name: str, kind: str, parent: str, child: str, extra: str = LIMIT) -> str:
    return f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{extra}</joint>'


def rev(name: str, parent: str, child: str, extra: str = "") -> str:
    return joint(name, "revolute", parent, child, LIMIT + extra)


def three(j2: str | None = None) -> str:
    """a →(j1) b →(j2) c through revolute joints, with j2 replaced by `j2` when given."""
    return robot(link("a") + link("b") + link("c") + rev("j1", "a", "b") + (j2 or rev("j2", "b", "c")))


def assert_urdf_error(xml: str, element: str, reason: str, base: str | None = None, tip: str | None = None):
    """from_urdf(xml) raises UrdfError "URDF <element>: …<reason>…" (both literal)."""
    pattern = "^" + re.escape(f"URDF {element}: ") + ".*" + re.escape(reason)
    with pytest.raises(screwkit.UrdfError, match=pattern) as info:
        Robot.from_urdf(xml, base=base, tip=tip)
    return info


# ---------------------------------------------------------------------------------------------------------------
# 1. Refused documents
# ---------------------------------------------------------------------------------------------------------------


def test_urdf_error_is_a_screwkit_error_and_a_value_error():
    assert issubclass(screwkit.UrdfError, screwkit.ScrewkitError)
    assert issubclass(screwkit.UrdfError, ValueError)


def test_not_xml():
    # <link> is never closed: roxmltree rejects the text; the element is the whole document.
    info = assert_urdf_error('<robot><link name="a"></robot>', "document", "")
    assert "link" in str(info.value).removeprefix("URDF document: "), "the reason names the unclosed tag"


def test_root_not_robot():
    assert_urdf_error('<sdf><link name="a"/></sdf>', "document", "the root element is <sdf>, expected <robot>")


def test_no_links():
    assert_urdf_error('<robot name="r"/>', "robot", "no links")


def test_duplicate_link():
    assert_urdf_error(robot(link("a") + link("a")), 'link "a"', "duplicate link name")


def test_duplicate_joint():
    xml = robot(link("a") + link("b") + link("c") + rev("j", "a", "b") + rev("j", "b", "c"))
    assert_urdf_error(xml, 'joint "j"', "duplicate joint name")


def test_missing_parent_link():
    assert_urdf_error(three(rev("j2", "nowhere", "c")), 'joint "j2"', 'missing link: its parent link "nowhere"')


def test_missing_child_link():
    assert_urdf_error(three(rev("j2", "b", "nowhere")), 'joint "j2"', 'missing link: its child link "nowhere"')


def test_link_with_two_parents():
    # c is the child of j1 (from a) and of j2 (from b): not a tree.
    xml = robot(link("a") + link("b") + link("c") + rev("j1", "a", "c") + rev("j2", "b", "c"))
    assert_urdf_error(xml, 'link "c"', 'loop: the link is the child of two joints, "j1" and "j2"')


def test_cycle():
    # r → (nothing); a → b → c → a: each link has one parent, but none of a, b, c is reached from the root r.
    # The joint closing the cycle is the last of it in the document, j3.
    xml = robot(
        link("r") + link("a") + link("b") + link("c") + rev("j1", "a", "b") + rev("j2", "b", "c") + rev("j3", "c", "a")
    )
    assert_urdf_error(xml, 'joint "j3"', 'cycle through the links "a" → "b" → "c" → "a"')


def test_joint_from_a_link_to_itself_is_a_cycle():
    assert_urdf_error(robot(link("a") + rev("self", "a", "a")), 'joint "self"', "cycle")


def test_two_roots():
    # a → c, and b alone: a and b are both roots (listed sorted).
    xml = robot(link("b") + link("a") + link("c") + rev("j", "a", "c"))
    assert_urdf_error(xml, "robot", 'more than one root link (a link that is no joint\'s child): "a", "b"')


def test_floating_joint_on_the_chain():
    assert_urdf_error(
        three(joint("j2", "floating", "b", "c")), 'joint "j2"', '"floating" joint on the chain cannot be represented'
    )


def test_planar_joint_on_the_chain():
    assert_urdf_error(three(joint("j2", "planar", "b", "c")), 'joint "j2"', '"planar" joint on the chain')


def test_unknown_joint_type_on_the_chain():
    assert_urdf_error(three(joint("j2", "spherical", "b", "c")), 'joint "j2"', "serial chain")


def test_mimic_joint_on_the_chain():
    # j2 follows j1, which is on the chain too: one coordinate for two joints of a serial chain.
    # Loaded as two independent joints, as Pinocchio loads it by default, with a warning.
    xml = three(rev("j2", "b", "c", '<mimic joint="j1" multiplier="2" offset="0.25"/>'))
    with pytest.warns(screwkit.ScrewkitWarning) as caught:
        r = Robot.from_urdf(xml)
    (w,) = [str(x.message) for x in caught]
    assert w.startswith('link "c", URDF <mimic>: joint "j2" mimics joint "j1" (multiplier 2, offset 0.25), which '
                        "is on the same chain"), w
    assert "independent joints" in w, w
    independent = Robot.from_urdf(three(rev("j2", "b", "c")))
    assert r.joint_names == independent.joint_names == ["j1", "j2"]
    q = np.array([0.3, -0.7])
    np.testing.assert_array_equal(r.fk(q), independent.fk(q))
    # the joint it follows must exist
    xml = three(rev("j2", "b", "c", '<mimic joint="nowhere"/>'))
    assert_urdf_error(xml, 'joint "j2" <mimic>', 'the joint it follows, "nowhere", does not exist')


def test_the_pandas_right_finger_follows_the_left_as_pinocchio_says():
    """panda_finger_joint2 mimics panda_finger_joint1 (multiplier 1, offset 0): with the right
    finger as the tip, the chain's last coordinate is panda_finger_joint1's. Pinocchio (which
    loads the mimic as an independent joint) with finger_joint2 = q agrees."""
    import pinocchio as pin
    from pinocchio_helpers import chain as pin_chain

    path = urdf_path("panda_description/urdf/panda.urdf")
    r = Robot.from_urdf(path, tip="panda_rightfinger")
    assert r.joint_names == [*(f"panda_joint{i}" for i in range(1, 8)), "panda_finger_joint1"]
    assert r.link_names[-1] == "panda_rightfinger"
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    pc = pin_chain(model, None, "panda_rightfinger", [*r.joint_names[:7], "panda_finger_joint2"])
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = np.r_[rng.uniform(-1.5, 1.5, 7), rng.uniform(0.0, 0.04)]
        T, J_s, _ = pc.kinematics(q, data)
        np.testing.assert_allclose(r.fk(q), T, atol=1e-12)
        np.testing.assert_allclose(r.jacobian(q), J_s, atol=1e-12)


def test_malformed_number():
    xml = three(rev("j2", "b", "c", '<origin xyz="1 2"/>'))
    assert_urdf_error(xml, 'joint "j2" <origin>', 'attribute xyz="1 2": expected 3 numbers, got 2')


def test_word_instead_of_number():
    xml = three(rev("j2", "b", "c", '<origin rpy="0 zero 0"/>'))
    assert_urdf_error(xml, 'joint "j2" <origin>', '"zero" is not a number')


def test_nan():
    xml = three(rev("j2", "b", "c", '<axis xyz="NaN 0 1"/>'))
    assert_urdf_error(xml, 'joint "j2" <axis>', '"NaN" is not a finite number')


def test_infinite_mass():
    assert_urdf_error(robot(massive_link("a", "inf", i=0.1)), 'link "a" <mass>', "not a finite number")


def test_zero_axis():
    xml = three(rev("j2", "b", "c", '<axis xyz="0 0 0"/>'))
    assert_urdf_error(xml, 'joint "j2" <axis>', "the zero vector has no direction")


def test_lower_above_upper():
    xml = three(joint("j2", "prismatic", "b", "c", '<limit lower="1" upper="0.5" effort="1" velocity="1"/>'))
    assert_urdf_error(xml, 'joint "j2" <limit>', "lower limit 1 > upper limit 0.5")


def test_negative_velocity_limit():
    xml = three(joint("j2", "revolute", "b", "c", '<limit lower="0" upper="1" velocity="-1"/>'))
    assert_urdf_error(xml, 'joint "j2" <limit>', "velocity limit -1 is negative")


def test_negative_mass():
    assert_urdf_error(robot(massive_link("a", -1.0, i=0.1)), 'link "a" <mass>', "negative mass -1")


BAD_INERTIA = '<inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/>'


def test_inertia_not_positive_semi_definite():
    # [[1, 2, 0], [2, 1, 0], [0, 0, 1]] has eigenvalues 1 + 2 = 3, 1 − 2 = −1 (on x ± y) and 1. On a
    # link that moves with its joint it would make the dynamics wrong: refused.
    bad = f'<link name="a"><inertial><mass value="1"/>{BAD_INERTIA}</inertial></link>'
    xml = robot(link("b") + bad + rev("j", "b", "a"))
    assert_urdf_error(xml, 'link "a" <inertia>', "not positive semi-definite")


def test_inertia_not_positive_semi_definite_on_the_base_is_a_warning():
    # The same matrix on the base link, which no joint moves, cannot enter the dynamics: the chain
    # loads, with a ScrewkitWarning naming the link and its smallest principal moment.
    bad = f'<link name="a"><inertial><mass value="1"/>{BAD_INERTIA}</inertial></link>'
    xml = robot(bad + link("b") + rev("j", "a", "b"))
    with pytest.warns(screwkit.ScrewkitWarning, match='"a"') as caught:
        r = Robot.from_urdf(xml)
    assert r.dof == 1
    assert len(caught) == 1 and "-1" in str(caught[0].message)


def test_inertial_without_inertia():
    xml = robot('<link name="a"><inertial><mass value="1"/></inertial></link>')
    assert_urdf_error(xml, 'link "a" <inertial>', "missing <inertia")


def test_link_without_name():
    assert_urdf_error(robot(link("a") + "<link/>"), "link #2", "missing attribute name")


def test_joint_without_type():
    xml = three('<joint name="j2"><parent link="b"/><child link="c"/></joint>')
    assert_urdf_error(xml, 'joint "j2"', "missing attribute type")


def test_base_not_found():
    assert_urdf_error(three(), 'link "nope"', "the requested base link is not found", base="nope")


def test_tip_not_found():
    assert_urdf_error(three(), 'link "nope"', "the requested tip link is not found", tip="nope")


def test_tip_not_below_base():
    assert_urdf_error(three(), 'link "a"', 'the tip link is not a descendant of the base link "b"', base="b", tip="a")


def test_revolute_without_limit():
    xml = three('<joint name="j2" type="revolute"><parent link="b"/><child link="c"/></joint>')
    assert_urdf_error(xml, 'joint "j2"', "a revolute joint requires <limit>")


def test_prismatic_without_limit():
    xml = three('<joint name="j2" type="prismatic"><parent link="b"/><child link="c"/></joint>')
    assert_urdf_error(xml, 'joint "j2"', "a prismatic joint requires <limit>")


def test_numbers_are_checked_above_the_base_too():
    # "Every numeric attribute is parsed strictly … in every <link> and <joint> of the document": the world link
    # is ignored with base="l0", but its mass is still read.
    xml = tower().replace('<mass value="10.0"/>', '<mass value="ten"/>')
    assert '"ten"' in xml
    assert_urdf_error(xml, 'link "world" <mass>', '"ten" is not a number', base="l0")


def test_chain_without_moving_joint_is_refused():
    # base →(fixed) tool: the chain is parsed but has no degree of freedom.
    xml = robot(link("base") + link("tool") + joint("f", "fixed", "base", "tool", ""))
    with pytest.raises(screwkit.UrdfError, match='link "tool": the chain from "base" to "tool" has no moving joint'):
        Robot.from_urdf(xml)


def test_nonexistent_path_raises_os_error(tmp_path):
    missing = tmp_path / "no_such_robot.urdf"
    with pytest.raises(OSError, match=re.escape(str(missing))):
        Robot.from_urdf(str(missing))
    with pytest.raises(OSError):
        Robot.from_urdf(missing)


def test_a_string_without_angle_brackets_is_read_as_a_path_and_says_so(tmp_path):
    # A string that holds no '<' cannot be URDF XML: it is taken as a path, and a mistyped XML
    # string then gets a FileNotFoundError that says how it was read.
    with pytest.raises(FileNotFoundError, match="holds no '<', so it was read as a path") as info:
        Robot.from_urdf("robot name=arm")
    assert info.value.errno == errno.ENOENT
    # a file that exists but is not XML is a UrdfError that says so and shows how it begins
    path = tmp_path / "notes.urdf"
    path.write_text("this is not a robot description\n")
    with pytest.raises(screwkit.UrdfError, match=r"URDF document: is not well-formed XML \(.*\); it begins "
                                                 r'"this is not a robot description"'):
        Robot.from_urdf(path)


def test_nonexistent_path_is_file_not_found(tmp_path):
    # Python's own convention for a missing file (open(), pathlib.Path.read_text()): FileNotFoundError, an
    # OSError subclass with errno ENOENT, so that `except FileNotFoundError` works.
    missing = tmp_path / "no_such_robot.urdf"
    with pytest.raises(FileNotFoundError) as info:
        Robot.from_urdf(missing)
    assert info.value.errno == errno.ENOENT


# ---------------------------------------------------------------------------------------------------------------
# 2. Good documents
# ---------------------------------------------------------------------------------------------------------------

L1, L2 = 1.0, 0.8

ARM_2R = f"""<?xml version="1.0"?>
<robot name="planar_2r">
  <link name="base"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="tool"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="{L1} 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/><child link="tool"/>
    <origin xyz="{L2} 0 0"/>
  </joint>
</robot>"""


def planar_fk(q: np.ndarray) -> np.ndarray:
    """Closed-form FK of the 2R planar arm, q of shape (k, 2) → (k, 4, 4)."""
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    T = np.zeros((len(q), 4, 4))
    T[:, 0, 0], T[:, 0, 1] = np.cos(q12), -np.sin(q12)
    T[:, 1, 0], T[:, 1, 1] = np.sin(q12), np.cos(q12)
    T[:, 2, 2] = T[:, 3, 3] = 1.0
    T[:, 0, 3] = L1 * np.cos(q1) + L2 * np.cos(q12)
    T[:, 1, 3] = L1 * np.sin(q1) + L2 * np.sin(q12)
    return T


def test_planar_2r_screws():
    r = Robot.from_urdf(ARM_2R)
    assert r.dof == 2
    assert list(r.joint_names) == ["j1", "j2"]
    assert list(r.joint_types) == ["revolute", "revolute"]
    np.testing.assert_array_equal(r.lower, [-3.1, -2.5])
    np.testing.assert_array_equal(r.upper, [3.1, 2.5])
    # S1: ω = ẑ through q = 0, v = 0. S2: ω = ẑ through q = (1, 0, 0):
    # ω × q = (0·0 − 1·0, 1·1 − 0·0, 0·0 − 0·1) = (0, 1, 0), so v = (0, −1, 0).
    expected = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -L1, 0]], dtype=float).T
    np.testing.assert_allclose(r.screws_space, expected, atol=1e-15)
    # Body axes in the tool frame {b} at (1.8, 0, 0) with the base's orientation: joint 1 is at −1.8 x̂ from it,
    # ẑ × (−1.8, 0, 0) = (0, −1.8, 0) so v = (0, 1.8, 0); joint 2 at −0.8 x̂: v = (0, 0.8, 0).
    expected_b = np.array([[0, 0, 1, 0, L1 + L2, 0], [0, 0, 1, 0, L2, 0]], dtype=float).T
    np.testing.assert_allclose(r.screws_body, expected_b, atol=1e-15)


def test_planar_2r_home_and_fk(rng):
    r = Robot.from_urdf(ARM_2R)
    # Home: the tool at x = l1 + l2 = 1.8, no rotation.
    home = np.eye(4)
    home[0, 3] = L1 + L2
    np.testing.assert_allclose(r.home, home, atol=1e-15)
    assert list(r.link_names) == ["link1", "link2", "tool"]
    q = rng.uniform(-2.5, 2.5, size=(20, 2))
    np.testing.assert_allclose(r.fk(q), planar_fk(q), atol=1e-12)
    for qi in q[:3]:
        np.testing.assert_allclose(r.fk(qi), planar_fk(qi[None])[0], atol=1e-12)
        np.testing.assert_allclose(r.fk(qi, frame="body"), planar_fk(qi[None])[0], atol=1e-12)


def test_planar_2r_space_jacobian(rng):
    r = Robot.from_urdf(ARM_2R)
    q = rng.uniform(-2.5, 2.5, size=2)
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    # J_s = [S1, Ad(e^[S1]q1) S2]: joint 2's axis is ẑ through (c1, s1, 0), ẑ × (c1, s1, 0) = (−s1, c1, 0),
    # so its v = (s1, −c1, 0).
    expected = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, s1, -c1, 0]]).T
    np.testing.assert_allclose(r.jacobian(q, "space"), expected, atol=1e-12)


def test_path_str_pathlib_and_text_give_the_same_robot(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(ARM_2R)
    robots = [Robot.from_urdf(ARM_2R), Robot.from_urdf(str(path)), Robot.from_urdf(path), Robot.from_urdf(Path(path))]
    for r in robots[1:]:
        assert r.dof == 2
        np.testing.assert_array_equal(r.screws_space, robots[0].screws_space)
        np.testing.assert_array_equal(r.home, robots[0].home)
        assert list(r.joint_names) == list(robots[0].joint_names)


def test_origin_rpy_rotates_the_axis():
    roll, pitch, yaw = 0.3, -0.2, 1.1
    p = np.array([0.1, 0.2, 0.3])
    xml = robot(
        link("base")
        + link("l1")
        + rev("j", "base", "l1", f'<origin xyz="0.1 0.2 0.3" rpy="{roll} {pitch} {yaw}"/><axis xyz="0 1 0"/>')
    )
    r = Robot.from_urdf(xml)
    R = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)  # URDF: Rot(rpy) = Rz(yaw)·Ry(pitch)·Rx(roll)
    omega = R @ np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(r.screws_space[:3, 0], omega, atol=1e-14)
    np.testing.assert_allclose(r.screws_space[3:, 0], -np.cross(omega, p), atol=1e-14)
    # The tip (l1, massless) is the joint frame: Trans(p)·R.
    np.testing.assert_allclose(r.home[:3, :3], R, atol=1e-14)
    np.testing.assert_allclose(r.home[:3, 3], p, atol=1e-15)


def test_inertia_is_rotated_into_the_link_frame():
    # The joint frame is Trans(p)·R as above; the link's <inertial> sits at c = (0.1, 0, 0) with rpy (0, 0, π/2), so
    # its inertia diag(a, b, c) plus ixy reads, in the link (= joint) frame, Rz(π/2)·I·Rz(π/2)ᵀ: Rz(π/2) maps
    # x̂ → ŷ, ŷ → −x̂, so I'_xx = I_yy, I'_yy = I_xx, I'_xy = −I_xy.
    roll, pitch, yaw = 0.3, -0.2, 1.1
    p = np.array([0.1, 0.2, 0.3])
    xml = robot(
        link("base") + f'<link name="l1"><inertial><origin xyz="0.1 0 0" rpy="0 0 {math.pi / 2!r}"/><mass value="2"/>'
        '<inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>'
        + rev("j", "base", "l1", f'<origin xyz="0.1 0.2 0.3" rpy="{roll} {pitch} {yaw}"/><axis xyz="0 1 0"/>')
    )
    r = Robot.from_urdf(xml)
    G = np.asarray(r.inertias)[0]
    np.testing.assert_allclose(G[:3, :3], [[0.02, -0.001, 0], [-0.001, 0.01, 0], [0, 0, 0.03]], atol=1e-15)
    np.testing.assert_allclose(G[3:, 3:], 2 * np.eye(3), atol=0)
    # Link frame {1}: the joint's orientation R, origin at the centre of mass p + R·(0.1, 0, 0).
    R = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)
    pose = r.link_poses(np.zeros(1))[0]
    np.testing.assert_allclose(pose[:3, :3], R, atol=1e-14)
    np.testing.assert_allclose(pose[:3, 3], p + R @ [0.1, 0, 0], atol=1e-14)
    # The end-effector (l1's frame) is at p, so link frame {2} from {1} is Trans(−0.1, 0, 0).
    np.testing.assert_allclose(
        r.link_frames[1], [[1, 0, 0, -0.1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], atol=1e-14
    )


def test_axis_is_normalised():
    # <axis xyz="0 0 2"> is ẑ.
    xml = robot(link("base") + link("l1") + rev("j", "base", "l1", '<axis xyz="0 0 2"/>'))
    np.testing.assert_allclose(Robot.from_urdf(xml).screws_space[:, 0], [0, 0, 1, 0, 0, 0], atol=1e-15)


def test_default_axis_is_x():
    xml = robot(link("base") + link("l1") + rev("j", "base", "l1"))
    np.testing.assert_allclose(Robot.from_urdf(xml).screws_space[:, 0], [1, 0, 0, 0, 0, 0], atol=1e-15)


def arm_with_fixed_in_between() -> str:
    return robot(
        link("base") + link("l1") + link("l1b") + link("l2") + link("tool")
        + rev("j1", "base", "l1", '<axis xyz="0 0 1"/>')
        + joint("f", "fixed", "l1", "l1b", '<origin xyz="0.5 0 0" rpy="0 0 0.4"/>')
        + rev("j2", "l1b", "l2", '<origin xyz="0.5 0.1 0" rpy="0.2 0 0"/><axis xyz="0 0 1"/>')
        + joint("t", "fixed", "l2", "tool", '<origin xyz="0.8 0 0"/>')
    )  # fmt: skip


def arm_with_composed_origin() -> str:
    # Trans(0.5, 0, 0)·Rz(0.4) · Trans(0.5, 0.1, 0)·Rx(0.2)
    #   = Trans((0.5, 0, 0) + Rz(0.4)(0.5, 0.1, 0)) · Rz(0.4)·Rx(0.2),
    # Rz(0.4)(0.5, 0.1, 0) = (0.5 cos 0.4 − 0.1 sin 0.4, 0.5 sin 0.4 + 0.1 cos 0.4, 0), and
    # Rz(0.4)·Rx(0.2) is Rot(rpy = (0.2, 0, 0.4)).
    x = 0.5 + 0.5 * math.cos(0.4) - 0.1 * math.sin(0.4)
    y = 0.5 * math.sin(0.4) + 0.1 * math.cos(0.4)
    return robot(
        link("base") + link("l1") + link("l2") + link("tool")
        + rev("j1", "base", "l1", '<axis xyz="0 0 1"/>')
        + rev("j2", "l1", "l2", f'<origin xyz="{x!r} {y!r} 0" rpy="0.2 0 0.4"/><axis xyz="0 0 1"/>')
        + joint("t", "fixed", "l2", "tool", '<origin xyz="0.8 0 0"/>')
    )  # fmt: skip


def test_fixed_joints_on_the_chain_are_merged(rng):
    a = Robot.from_urdf(arm_with_fixed_in_between())
    b = Robot.from_urdf(arm_with_composed_origin())
    assert a.dof == b.dof == 2
    assert list(a.joint_names) == list(b.joint_names) == ["j1", "j2"]
    # Joint 2's axis: Rz(0.4)·Rx(0.2)·ẑ = Rz(0.4)(0, −sin 0.2, cos 0.2) = (sin 0.4 sin 0.2, −cos 0.4 sin 0.2, cos 0.2).
    omega2 = [math.sin(0.4) * math.sin(0.2), -math.cos(0.4) * math.sin(0.2), math.cos(0.2)]
    np.testing.assert_allclose(a.screws_space[:3, 1], omega2, atol=1e-15)
    np.testing.assert_allclose(a.screws_space, b.screws_space, atol=1e-15)
    np.testing.assert_allclose(a.home, b.home, atol=1e-15)
    np.testing.assert_allclose(a.link_frames, b.link_frames, atol=1e-15)
    q = rng.uniform(-1, 1, size=(20, 2))
    np.testing.assert_allclose(a.fk(q), b.fk(q), atol=1e-12)


def test_prismatic_and_continuous_joints():
    xml = robot(
        link("base") + link("l1") + link("l2")
        # A continuous joint is unbounded even with a <limit>.
        + joint("spin", "continuous", "base", "l1", f'<origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>{LIMIT}')
        + joint("slide", "prismatic", "l1", "l2",
                '<origin xyz="0.2 0 0"/><axis xyz="3 0 4"/><limit lower="0" upper="0.5" effort="5" velocity="1"/>')
    )  # fmt: skip
    r = Robot.from_urdf(xml)
    assert list(r.joint_types) == ["continuous", "prismatic"]
    assert r.lower[0] == -math.inf and r.upper[0] == math.inf
    assert (r.lower[1], r.upper[1]) == (0.0, 0.5)
    # spin: ẑ through (0, 0, 0.5), on the axis, so v = 0. slide: (0, v̂) with v̂ = (3, 0, 4)/5.
    expected = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 0, 0.6, 0, 0.8]], dtype=float).T
    np.testing.assert_allclose(r.screws_space, expected, atol=1e-15)
    # q = (π/2, 0.25): the slide moves l2 from (0.2, 0, 0.5) by 0.25·(0.6, 0, 0.8) to (0.35, 0, 0.7); the spin
    # turns that about ẑ by π/2 to (0, 0.35, 0.7), orientation Rz(π/2).
    T = np.eye(4)
    T[:3, :3] = rot_z(math.pi / 2)
    T[:3, 3] = [0.0, 0.35, 0.7]
    np.testing.assert_allclose(r.fk([math.pi / 2, 0.25]), T, atol=1e-12)


def test_continuous_without_limit_is_unbounded():
    xml = robot(link("base") + link("l1") + joint("spin", "continuous", "base", "l1", ""))
    r = Robot.from_urdf(xml)
    assert list(r.joint_types) == ["continuous"]
    assert (r.lower[0], r.upper[0]) == (-math.inf, math.inf)


def lumping_tree() -> str:
    """base →(j1) l1 →(j2) l2, with off-chain camera (fixed) and flap (revolute) on l1, gripper (fixed) on l2."""
    half_pi = repr(math.pi / 2)
    return robot(
        link("base")
        + massive_link("l1", 2.0, "0.5 0 0", (0.01, 0.02, 0.03))
        + massive_link("camera", 1.0, "0 0 0.2")
        + massive_link("flap", 0.5, "0.2 0 0")
        + massive_link("l2", 1.0, "0.4 0 0", 0.001)
        + massive_link("gripper", 0.5)
        + rev("j1", "base", "l1", '<axis xyz="0 0 1"/>')
        + joint("cam_mount", "fixed", "l1", "camera", '<origin xyz="0.5 0.3 0"/>')
        + rev("flap_joint", "l1", "flap", f'<origin xyz="0 -0.5 0" rpy="0 0 {half_pi}"/><axis xyz="0 0 1"/>')
        + rev("j2", "l1", "l2", '<origin xyz="1 0 0"/><axis xyz="0 0 1"/>')
        + joint("grip", "fixed", "l2", "gripper", '<origin xyz="0.8 0 0"/>')
    )  # fmt: skip


def steiner(parts: list[tuple[float, np.ndarray, np.ndarray]]) -> tuple[float, np.ndarray, np.ndarray]:
    """(m, c, I) of point-placed parts (m_k, p_k, I_k, axes already aligned): I = Σ I_k + m_k(‖d‖²1 − d dᵀ)."""
    m = sum(p[0] for p in parts)
    c = sum(p[0] * p[1] for p in parts) / m
    inertia = np.zeros((3, 3))
    for mk, pk, ik in parts:
        d = pk - c
        inertia += ik + mk * (d @ d * np.eye(3) - np.outer(d, d))
    return m, c, inertia


def test_tree_without_tip_lists_the_leaves():
    assert_urdf_error(
        lumping_tree(), "robot", 'the tree below the base link "base" has several leaves ("camera", "flap", "gripper")'
    )


def test_lumping_of_branches_and_of_links_beyond_the_tip():
    r = Robot.from_urdf(lumping_tree(), tip="l2")
    assert r.dof == 2
    assert list(r.joint_names) == ["j1", "j2"]
    assert list(r.link_names) == ["l1", "l2", "l2"]
    G = np.asarray(r.inertias)
    poses = r.link_poses(np.zeros(2))

    # Body 1 (frame of j1 = base frame at q = 0):
    #   l1      2 kg at (0.5, 0, 0), inertia diag(0.01, 0.02, 0.03)
    #   camera  1 kg at (0.5, 0.3, 0) + (0, 0, 0.2) = (0.5, 0.3, 0.2)
    #   flap    0.5 kg at (0, −0.5, 0) + Rz(π/2)(0.2, 0, 0) = (0, −0.3, 0)   (its revolute joint held at 0)
    # m = 3.5, Σ m p = (1 + 0.5 + 0, 0.3 − 0.15, 0.2) = (1.5, 0.15, 0.2), c = (3/7, 3/70, 2/35).
    assert G[0, 3, 3] == pytest.approx(3.5, abs=1e-15)
    np.testing.assert_allclose(G[0, 3:, 3:], 3.5 * np.eye(3), atol=1e-15)
    np.testing.assert_allclose(poses[0][:3, 3], [3 / 7, 3 / 70, 2 / 35], atol=1e-15)
    np.testing.assert_allclose(poses[0][:3, :3], np.eye(3), atol=1e-15)
    _, c1, I1 = steiner(
        [
            (2.0, np.array([0.5, 0, 0]), np.diag([0.01, 0.02, 0.03])),
            (1.0, np.array([0.5, 0.3, 0.2]), np.zeros((3, 3))),
            (0.5, np.array([0, -0.3, 0]), np.zeros((3, 3))),
        ]
    )
    np.testing.assert_allclose(c1, [3 / 7, 3 / 70, 2 / 35], atol=1e-15)  # the reference agrees with the hand sum
    np.testing.assert_allclose(G[0, :3, :3], I1, atol=1e-14)
    np.testing.assert_allclose(G[0, :3, 3:], 0, atol=0)

    # Body 2 (frame of j2, at (1, 0, 0)): l2 1 kg at x = 0.4 and the gripper beyond the tip, 0.5 kg at x = 0.8:
    # m = 1.5, c = (0.4 + 0.4)/1.5 = 8/15, i.e. (1 + 8/15, 0, 0) = (23/15, 0, 0) in the base frame.
    # d = −2/15 and 4/15: Σ m d² = 4/225 + 0.5·16/225 = 12/225 = 4/75, so I = 0.001·1 + diag(0, 4/75, 4/75).
    assert G[1, 3, 3] == pytest.approx(1.5, abs=1e-15)
    np.testing.assert_allclose(poses[1][:3, 3], [23 / 15, 0, 0], atol=1e-15)
    np.testing.assert_allclose(G[1, :3, :3], np.diag([0.001, 0.001 + 4 / 75, 0.001 + 4 / 75]), atol=1e-15)

    # The end-effector is the tip l2 itself: (1, 0, 0); link frame {3} is the identity from {2}'s joint frame, so
    # from {2} (at the CoM) it is Trans(−8/15, 0, 0).
    np.testing.assert_allclose(poses[2][:3, 3], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(r.home[:3, 3], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(r.link_frames[2][:3, 3], [-8 / 15, 0, 0], atol=1e-15)
    np.testing.assert_allclose(r.link_frames[0][:3, 3], [3 / 7, 3 / 70, 2 / 35], atol=1e-15)


def test_explicit_tip_in_a_tree_takes_that_branch():
    r = Robot.from_urdf(lumping_tree(), tip="flap")
    assert list(r.joint_names) == ["j1", "flap_joint"]
    G = np.asarray(r.inertias)
    # Body 1 now carries l1 (2 kg at (0.5, 0, 0)), camera (1 kg at (0.5, 0.3, 0.2)), and the whole l2 branch held at
    # zero: l2 1 kg at (1.4, 0, 0), gripper 0.5 kg at (1.8, 0, 0). m = 4.5, Σ m p = (3.8, 0.3, 0.2).
    assert G[0, 3, 3] == pytest.approx(4.5, abs=1e-15)
    np.testing.assert_allclose(r.link_poses(np.zeros(2))[0][:3, 3], np.array([3.8, 0.3, 0.2]) / 4.5, atol=1e-15)
    # Body 2 is the flap: 0.5 kg at (0, −0.3, 0) in the base frame.
    assert G[1, 3, 3] == pytest.approx(0.5, abs=1e-15)
    np.testing.assert_allclose(r.link_poses(np.zeros(2))[1][:3, 3], [0, -0.3, 0], atol=1e-15)
    # flap_joint: ẑ turned by Rz(π/2) is ẑ, through (0, −0.5, 0): ẑ × (0, −0.5, 0) = (0.5, 0, 0), v = (−0.5, 0, 0).
    np.testing.assert_allclose(r.screws_space[:, 1], [0, 0, 1, -0.5, 0, 0], atol=1e-15)


def tower() -> str:
    """world →(j0: ẑ, z = 0.5) l0 →(j1: ŷ, z = 0.3) l1 →(j2: ŷ, z = 0.4) l2, masses 10, 5, 1, 2."""
    return robot(
        massive_link("world", 10.0)
        + massive_link("l0", 5.0, "0 0 0.1")
        + massive_link("l1", 1.0, "0 0 0.1")
        + massive_link("l2", 2.0, "0 0 0.2")
        + rev("j0", "world", "l0", '<origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>')
        + rev("j1", "l0", "l1", '<origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>')
        + rev("j2", "l1", "l2", '<origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>')
    )


def test_default_base_and_tip_of_a_single_chain():
    r = Robot.from_urdf(tower())
    assert r.dof == 3
    assert list(r.joint_names) == ["j0", "j1", "j2"]
    assert list(r.link_names) == ["l0", "l1", "l2", "l2"]
    np.testing.assert_allclose(np.asarray(r.inertias)[:, 3, 3], [5, 1, 2], atol=1e-15)
    # ŷ through (0, 0, z): ŷ × (0, 0, z) = (z, 0, 0), so v = (−z, 0, 0), with z = 0.8 and 1.2.
    expected = np.array([[0, 0, 1, 0, 0, 0], [0, 1, 0, -0.8, 0, 0], [0, 1, 0, -1.2, 0, 0]], dtype=float).T
    np.testing.assert_allclose(r.screws_space, expected, atol=1e-15)
    np.testing.assert_allclose(r.home[:3, 3], [0, 0, 1.2], atol=1e-15)


def test_links_above_the_base_are_ignored():
    r = Robot.from_urdf(tower(), base="l0")
    # j0 is above l0: two joints left, poses in l0's frame; world (10 kg) and l0 (5 kg) carry no body.
    assert r.dof == 2
    assert list(r.joint_names) == ["j1", "j2"]
    np.testing.assert_allclose(np.asarray(r.inertias)[:, 3, 3], [1, 2], atol=1e-15)
    # In l0's frame the joints sit at z = 0.3 and 0.7: v = (−0.3, 0, 0), (−0.7, 0, 0).
    expected = np.array([[0, 1, 0, -0.3, 0, 0], [0, 1, 0, -0.7, 0, 0]], dtype=float).T
    np.testing.assert_allclose(r.screws_space, expected, atol=1e-15)
    np.testing.assert_allclose(r.home[:3, 3], [0, 0, 0.7], atol=1e-15)
    # Centres of mass in l0's frame: l1 at 0.3 + 0.1, l2 at 0.7 + 0.2.
    poses = r.link_poses(np.zeros(2))
    np.testing.assert_allclose(poses[0][:3, 3], [0, 0, 0.4], atol=1e-15)
    np.testing.assert_allclose(poses[1][:3, 3], [0, 0, 0.9], atol=1e-15)


def test_off_chain_floating_and_mimic_joints_are_held_at_zero():
    # Off the chain any joint type is fine: a floating and a mimic joint from b ride rigidly on body 2.
    xml = robot(
        link("a") + link("b") + link("c") + massive_link("float_box", 1.0) + massive_link("mimic_arm", 1.0)
        + rev("j1", "a", "b") + rev("j2", "b", "c")
        + joint("free", "floating", "b", "float_box", '<origin xyz="0 1 0"/>')
        + rev("m", "b", "mimic_arm", '<origin xyz="0 -1 0"/><mimic joint="j1"/>')
    )  # fmt: skip
    r = Robot.from_urdf(xml, tip="c")
    assert list(r.joint_names) == ["j1", "j2"]
    # Body 1 (b): 1 kg at (0, 1, 0) and 1 kg at (0, −1, 0): 2 kg at the origin. Body 2 (c): massless.
    G = np.asarray(r.inertias)
    assert G[0, 3, 3] == pytest.approx(2.0, abs=1e-15)
    np.testing.assert_allclose(r.link_poses(np.zeros(2))[0][:3, 3], 0, atol=1e-15)
    np.testing.assert_allclose(G[1], 0, atol=0)


# ---------------------------------------------------------------------------------------------------------------
# 3. A published URDF: the UR5 of example-robot-data
# ---------------------------------------------------------------------------------------------------------------

UR5 = "ur_description/urdf/ur5_robot.urdf"


@pytest.fixture(scope="module")
def ur5_path() -> Path:
    # example-robot-data is a declared test dependency: missing, the tests error (FileNotFoundError), not skip.
    return Path(urdf_path(UR5))


def test_ur5_without_tip_lists_its_leaves(ur5_path):
    # world → base_link; base_link has the fixed "base" (a leaf) and the arm, whose wrist_3_link ends in the fixed
    # ee_link and tool0 (two more leaves).
    with pytest.raises(screwkit.UrdfError, match=re.escape('several leaves ("base", "ee_link", "tool0")')):
        Robot.from_urdf(ur5_path)


def test_ur5_loads(ur5_path):
    r = Robot.from_urdf(ur5_path, tip="tool0")
    assert r.dof == 6
    assert list(r.joint_names) == [
        "shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"
    ]  # fmt: skip
    assert list(r.joint_types) == ["revolute"] * 6
    assert r.link_names[-1] == "tool0"
    two_pi, pi = 6.28318530718, 3.14159265359  # the URDF's literals
    np.testing.assert_array_equal(r.lower, [-two_pi, -two_pi, -pi, -two_pi, -two_pi, -two_pi])
    np.testing.assert_array_equal(r.upper, [two_pi, two_pi, pi, two_pi, two_pi, two_pi])
    # The masses of the six moving links; ee_link and tool0 (0 kg, fixed to wrist_3_link) add nothing to the last.
    G = np.asarray(r.inertias)
    np.testing.assert_allclose(G[:, 3, 3], [3.7, 8.393, 2.275, 1.219, 1.219, 0.1879], rtol=0, atol=1e-15)
    np.testing.assert_allclose(G[5, :3, :3], np.diag([0.0171364731454, 0.0171364731454, 0.033822]), atol=1e-15)

    # Home by hand: shoulder_pan at (0, 0, 0.089159); shoulder_lift at +0.13585 ŷ with Ry(π/2) (x̂ → −ẑ, ẑ → x̂);
    # elbow at Ry(π/2)(0, −0.1197, 0.425) = (0.425, −0.1197, 0) further; wrist_1 at Ry(π/2)(0, 0, 0.39225) =
    # (0.39225, 0, 0) further, now with Ry(π); wrist_2 +0.093 ŷ; wrist_3 at Ry(π)(0, 0, 0.09465) = −0.09465 ẑ;
    # tool0 +0.0823 ŷ, with Rx(−π/2). Position (0.81725, 0.19145, −0.005491);
    # rotation Ry(π)·Rx(−π/2) = diag(−1, 1, −1)·[[1, 0, 0], [0, 0, 1], [0, −1, 0]] = [[−1, 0, 0], [0, 0, 1], [0, 1, 0]].
    # (The file's π/2 = 1.57079632679 is short by ~5e-12, hence the tolerances.)
    np.testing.assert_allclose(r.home[:3, 3], [0.81725, 0.19145, -0.005491], atol=1e-11)
    np.testing.assert_allclose(r.home[:3, :3], [[-1, 0, 0], [0, 0, 1], [0, 1, 0]], atol=1e-10)

    # Screw axes (the book's Example 4.5 in this file's numbers): ẑ on the base axis; ŷ through
    # (0, 0.13585, 0.089159): ŷ × p = (0.089159, 0, 0), v = (−0.089159, 0, 0); elbow ŷ through
    # (0.425, 0.01615, 0.089159): ŷ × p = (0.089159, 0, −0.425), v = (−0.089159, 0, 0.425).
    np.testing.assert_allclose(r.screws_space[:, 0], [0, 0, 1, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(r.screws_space[:, 1], [0, 1, 0, -0.089159, 0, 0], atol=1e-11)
    np.testing.assert_allclose(r.screws_space[:, 2], [0, 1, 0, -0.089159, 0, 0.425], atol=1e-11)

    # Centres of mass at q = 0: shoulder_link's is its frame (0, 0, 0.089159); upper_arm_link's is 0.28 along its
    # ẑ, which is x̂ of the base: (0.28, 0.13585, 0.089159).
    poses = r.link_poses(np.zeros(6))
    np.testing.assert_allclose(poses[0][:3, 3], [0, 0, 0.089159], atol=1e-12)
    np.testing.assert_allclose(poses[1][:3, 3], [0.28, 0.13585, 0.089159], atol=1e-11)
    np.testing.assert_allclose(poses[-1], r.home, atol=1e-12)
