"""Cross-checks of screwkit's kinematics and lumped inertias against Pinocchio on the real URDFs of
example-robot-data (DESIGN.md, verification layer 3).

Every convention conversion (Pinocchio's (v, ω) order, world vs base frame, continuous joints'
(cos θ, sin θ) coordinates) lives in `pinocchio_helpers`. Tolerances: tip pose 1e-10, Jacobians
1e-9 (max abs entry), screwkit's own space/body identities 1e-12, built-in robots 1e-9.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest
import screwkit
from helpers import urdf_path
from pinocchio_helpers import (
    ARM_CHAINS,
    MIMIC_CHAINS,
    PinChain,
    Spec,
    adjoint,
    body_frame_id,
    chain,
    inverse_transform,
    load_chain,
)

N_CONFIGS = 200
SEED = 20240611

TOL_FK = 1e-10
TOL_JAC = 1e-9
TOL_SELF = 1e-12
TOL_BUILTIN = 1e-9
TOL_INERTIA = 1e-9


SPECS = [*ARM_CHAINS, *MIMIC_CHAINS]


def sample_configurations(robot: screwkit.Robot, n: int, seed: int) -> np.ndarray:
    """n seeded configurations uniform within the joint limits; [-π, π] where a limit is infinite."""
    lower = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    upper = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    return np.random.default_rng(seed).uniform(lower, upper, size=(n, robot.dof))


def max_error(got: np.ndarray, expected: np.ndarray) -> tuple[float, int]:
    """The largest absolute entry of got − expected, and the index (along axis 0) where it is."""
    err = np.abs(np.asarray(got) - np.asarray(expected)).reshape(len(got), -1).max(axis=1)
    i = int(np.argmax(err))
    return float(err[i]), i


def assert_close(got, expected, tol: float, what: str, configs: np.ndarray | None = None) -> None:
    got, expected = np.asarray(got), np.asarray(expected)
    assert got.shape == expected.shape, f"{what}: shape {got.shape} != {expected.shape}"
    err, i = max_error(got, expected)
    where = f" at q = {configs[i].tolist()}" if configs is not None else f" at index {i}"
    assert err <= tol, f"{what}: max abs error {err:.3e} > {tol:.0e}{where}"


@dataclass
class Case:
    spec: Spec
    robot: screwkit.Robot
    pin_chain: PinChain
    q: np.ndarray  # (N, n)
    pin_t: np.ndarray  # (N, 4, 4)
    pin_js: np.ndarray  # (N, 6, n)
    pin_jb: np.ndarray  # (N, 6, n)


def pin_kinematics(pc: PinChain, configs: np.ndarray):
    data = pc.model.createData()
    out = [pc.kinematics(q, data) for q in configs]
    return tuple(np.array(x) for x in zip(*out, strict=True))


@pytest.fixture(scope="module", params=SPECS, ids=[s.id for s in SPECS])
def case(request) -> Case:
    spec: Spec = request.param
    path = urdf_path(spec.urdf)
    robot = load_chain(spec, path)
    pc = chain(pin.buildModelFromUrdf(path), spec.base, spec.tip, robot.joint_names)
    q = sample_configurations(robot, N_CONFIGS, SEED)
    return Case(spec, robot, pc, q, *pin_kinematics(pc, q))


# --- against Pinocchio -------------------------------------------------------------------------


def test_chain_matches_urdf(case: Case) -> None:
    """The chain screwkit extracts is the one Pinocchio sees: same number of 1-dof joints, the tip."""
    robot, pc = case.robot, case.pin_chain
    assert robot.dof == len(pc.joint_names) >= 6
    assert robot.link_names[-1] == case.spec.tip
    # The chain joints support the tip in Pinocchio's tree, in the same order.
    tip_joint = pc.model.frames[body_frame_id(pc.model, case.spec.tip)].parentJoint
    support = list(pc.model.supports[tip_joint])
    assert [j for j in support if j in pc.joint_ids] == pc.joint_ids


def test_fk_matches_pinocchio(case: Case) -> None:
    got = np.array([case.robot.fk(q) for q in case.q])
    assert_close(got, case.pin_t, TOL_FK, f"{case.spec.id} T_base_tip", case.q)


def test_space_jacobian_matches_pinocchio(case: Case) -> None:
    got = np.array([case.robot.jacobian(q, "space") for q in case.q])
    assert_close(got, case.pin_js, TOL_JAC, f"{case.spec.id} J_s", case.q)


def test_body_jacobian_matches_pinocchio(case: Case) -> None:
    got = np.array([case.robot.jacobian(q, "body") for q in case.q])
    assert_close(got, case.pin_jb, TOL_JAC, f"{case.spec.id} J_b", case.q)


# --- screwkit's own identities and batches -----------------------------------------------------


def test_fk_body_form_equals_space_form(case: Case) -> None:
    t_space = case.robot.fk(case.q)
    t_body = case.robot.fk(case.q, frame="body")
    assert_close(t_body, t_space, TOL_SELF, f"{case.spec.id} fk body vs space", case.q)


def test_body_jacobian_is_adjoint_of_space_jacobian(case: Case) -> None:
    robot = case.robot
    t_sb = robot.fk(case.q)
    j_s = robot.jacobian(case.q, "space")
    j_b = robot.jacobian(case.q, "body")
    expected = np.array([adjoint(inverse_transform(t)) @ j for t, j in zip(t_sb, j_s, strict=True)])
    assert_close(j_b, expected, TOL_SELF, f"{case.spec.id} J_b vs Ad(T_bs) J_s", case.q)


def test_batch_fk_equals_rows(case: Case) -> None:
    batch = case.robot.fk(case.q)
    assert batch.shape == (N_CONFIGS, 4, 4)
    rows = np.array([case.robot.fk(q) for q in case.q])
    assert np.array_equal(batch, rows)
    assert np.array_equal(
        case.robot.fk(case.q, frame="body"), np.array([case.robot.fk(q, frame="body") for q in case.q])
    )


@pytest.mark.parametrize("frame", ["space", "body"])
def test_batch_jacobian_equals_rows(case: Case, frame: str) -> None:
    batch = case.robot.jacobian(case.q, frame)
    assert batch.shape == (N_CONFIGS, 6, case.robot.dof)
    rows = np.array([case.robot.jacobian(q, frame) for q in case.q])
    assert np.array_equal(batch, rows)


# --- built-in robots against the URDFs ---------------------------------------------------------


def _builtin_vs_urdf(name: str, urdf: str, tip: str):
    builtin = screwkit.robots.load(name)
    path = urdf_path(urdf)
    pc = chain(pin.buildModelFromUrdf(path), None, tip, builtin.joint_names)
    q = sample_configurations(builtin, N_CONFIGS, SEED + 1)
    t_urdf0, _, _ = pc.kinematics(np.zeros(builtin.dof))
    c = inverse_transform(t_urdf0) @ builtin.home  # constant tip offset, URDF tip → built-in tip
    t_urdf, js_urdf, jb_urdf = pin_kinematics(pc, q)
    return builtin, path, q, c, t_urdf, js_urdf, jb_urdf


@pytest.mark.parametrize(
    "name, urdf, tip",
    [
        ("ur5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
        ("panda", "panda_description/urdf/panda.urdf", "panda_link8"),
    ],
)
def test_builtin_kinematics_match_urdf(name: str, urdf: str, tip: str) -> None:
    builtin, _, q, c, t_urdf, js_urdf, jb_urdf = _builtin_vs_urdf(name, urdf, tip)
    assert_close(builtin.fk(q), t_urdf @ c, TOL_BUILTIN, f"built-in {name} T_sb vs URDF·C", q)
    # The space frames coincide, so the space Jacobians agree without any offset.
    assert_close(builtin.jacobian(q, "space"), js_urdf, TOL_BUILTIN, f"built-in {name} J_s", q)
    ad_c_inv = adjoint(inverse_transform(c))
    assert_close(builtin.jacobian(q, "body"), ad_c_inv @ jb_urdf, TOL_BUILTIN, f"built-in {name} J_b", q)


def test_builtin_ur5_model_equals_from_urdf() -> None:
    """The built-in UR5's link frames and inertias are the URDF's numbers (robots.py says so)."""
    builtin = screwkit.robots.load("ur5")
    path = urdf_path("ur_description/urdf/ur5_robot.urdf")
    from_urdf = screwkit.Robot.from_urdf(path, tip="tool0")
    pc = chain(pin.buildModelFromUrdf(path), None, "tool0", builtin.joint_names)
    t_urdf0, _, _ = pc.kinematics(np.zeros(builtin.dof))
    c = inverse_transform(t_urdf0) @ builtin.home
    assert builtin.joint_names == from_urdf.joint_names
    assert builtin.inertias is not None and from_urdf.inertias is not None
    assert_close(builtin.inertias[:, 3, 3], from_urdf.inertias[:, 3, 3], TOL_BUILTIN, "UR5 masses")
    assert_close(builtin.inertias, from_urdf.inertias, TOL_BUILTIN, "UR5 G_i")
    n = builtin.dof
    assert_close(builtin.link_frames[:n], from_urdf.link_frames[:n], TOL_BUILTIN, "UR5 M_{i-1,i}")
    assert_close(builtin.link_frames[n:], from_urdf.link_frames[n:] @ c, TOL_BUILTIN, "UR5 M_{n,n+1}·C")
    assert_close(builtin.screws_space.T, from_urdf.screws_space.T, TOL_BUILTIN, "UR5 S_i")
    # The built-in's limits are exactly ±2π, ±π; the URDF's are rounded (6.28318530718): 4e-13 apart.
    assert_close(
        np.stack([builtin.lower, builtin.upper]),
        np.stack([from_urdf.lower, from_urdf.upper]),
        TOL_BUILTIN,
        "UR5 limits",
    )


# --- lumped inertias ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "urdf, tip, locked",
    [
        ("ur_description/urdf/ur5_robot.urdf", "tool0", []),
        ("panda_description/urdf/panda.urdf", "panda_link8", ["panda_finger_joint1", "panda_finger_joint2"]),
    ],
    ids=["ur5", "panda_link8"],
)
def test_lumped_inertias_match_pinocchio(urdf: str, tip: str, locked: list[str]) -> None:
    """Mass and centre of mass of each chain body in the base frame at q = 0, and the total mass.

    Pinocchio lumps fixed-joint links into their parent joint's body; joints off the chain (the
    Panda's fingers) are locked at neutral with buildReducedModel, so that model.inertias[j] is
    what screwkit calls G_j (links beyond the tip ride on the last body).
    """
    path = urdf_path(urdf)
    robot = screwkit.Robot.from_urdf(path, tip=tip)
    model = pin.buildModelFromUrdf(path)
    if locked:
        model = pin.buildReducedModel(model, [model.getJointId(j) for j in locked], pin.neutral(model))
    pc = chain(model, None, tip, robot.joint_names)
    data = model.createData()
    pin.forwardKinematics(model, data, pc.configuration(np.zeros(robot.dof)))
    pin.updateFramePlacements(model, data)
    t_base_o = inverse_transform(data.oMf[body_frame_id(model, pc.base)].homogeneous)

    g = robot.inertias
    assert g is not None and g.shape == (robot.dof, 6, 6)
    poses = robot.link_poses(np.zeros(robot.dof))
    assert poses.shape == (robot.dof + 1, 4, 4)

    masses = g[:, 3, 3]
    pin_masses = np.array([model.inertias[j].mass for j in pc.joint_ids])
    assert_close(masses, pin_masses, TOL_INERTIA, "masses")
    assert abs(masses.sum() - pin_masses.sum()) <= TOL_INERTIA
    # Every moving body of the (reduced) Pinocchio model is a chain body: nothing lost or added.
    assert abs(masses.sum() - sum(model.inertias[j].mass for j in range(1, model.njoints))) <= TOL_INERTIA

    pin_com, pin_rot_inertia = [], []
    for j in pc.joint_ids:
        t = t_base_o @ data.oMi[j].homogeneous
        inertia = model.inertias[j]
        pin_com.append(t[:3, :3] @ inertia.lever + t[:3, 3])
        pin_rot_inertia.append(t[:3, :3] @ inertia.inertia @ t[:3, :3].T)
    n = robot.dof
    assert_close(poses[:n, :3, 3], np.array(pin_com), TOL_INERTIA, "centres of mass in {s}")
    # Beyond the brief's mass and CoM: the rotational inertia about the CoM, in base axes, and the
    # book's block structure G = [[I, 0], [0, m·1]] in the CoM frame.
    rot = poses[:n, :3, :3]
    sk_rot_inertia = rot @ g[:, :3, :3] @ np.transpose(rot, (0, 2, 1))
    assert_close(sk_rot_inertia, np.array(pin_rot_inertia), TOL_INERTIA, "rotational inertia in {s} axes")
    assert np.all(g[:, :3, 3:] == 0.0) and np.all(g[:, 3:, :3] == 0.0)
    assert_close(g[:, 3:, 3:], masses[:, None, None] * np.eye(3), 0.0, "m·1 block")
