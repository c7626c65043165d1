"""The one place where Pinocchio's conventions are converted to the book's (Modern Robotics).

Conventions
-----------
Book (screwkit)
    Twists are (ω, v): angular part first. A space Jacobian J_s (MR eq. 5.11) has as columns the
    screw axes of the joints in the space frame {s}, which for a chain cut out of a URDF is the
    chain's BASE link frame (not Pinocchio's world/universe frame); the linear part v is the
    velocity of the (imagined) point of the moving body at the origin of {s}. A body Jacobian J_b
    (eq. 5.18) is the same twist expressed in the tip frame {b}, v being the velocity of the tip
    origin. The adjoint of T = (R, p) is Ad_T = [[R, 0], [[p]R, R]] (eq. 3.83).

Pinocchio
    Spatial motions are (v, ω): linear part first. ``ReferenceFrame.WORLD`` Jacobians give the
    spatial velocity of the frame expressed in the world (universe) axes, with v the velocity of
    the point at the world origin; ``ReferenceFrame.LOCAL`` Jacobians give it in the frame's own
    axes at the frame's origin. Configurations q have ``model.nq`` entries: a revolute or
    prismatic joint has nq = nv = 1; a continuous (unbounded revolute) joint has nq = 2 storing
    (cos θ, sin θ) and nv = 1. Joints of the model that are not in the chain are held at
    ``pin.neutral(model)``.

So, for a chain base → tip with chain joints j_1..j_n (in chain order):

    T_base_tip = (oM_base)⁻¹ · oM_tip
    J_s        = Ad_{(oM_base)⁻¹} · P · J_world[:, idx_v(j_1..j_n)]
    J_b        =                    P · J_local[:, idx_v(j_1..j_n)]     (J_local of the tip frame)

where P swaps the two 3-row blocks, (v, ω) → (ω, v): `helpers.vw_to_wv`, the one swap that the
tests and the benches share.

Dynamics (the functions after `chain`)
    Pinocchio's model is REDUCED to the chain: every joint not on it is locked at
    ``pin.neutral(model)`` with ``pin.buildReducedModel``, so off-chain links ride rigidly on the
    chain (or on the world, above the base) as screwkit assumes, and the base link is fixed to the
    world. Velocities, accelerations and torques are nv-sized (one entry per chain joint, also for
    continuous joints); `to_tangent` / `from_tangent` map them by joint name.

    Gravity: Pinocchio's ``model.gravity`` is in world axes; screwkit's is in its space frame {s},
    the chain's base link, so g_s = R_world_baseᵀ · g_world (`base_gravity`).

    Tip wrench: the book's F_tip = (m, f) is the wrench the end-effector applies TO the
    environment, in the tip frame {b}, and τ contains +J_bᵀ F_tip. Pinocchio's ``fext[j]`` is the
    force (linear, angular) applied ON joint j's body BY the environment, in that joint's LOCAL
    frame, and rnea subtracts J_jᵀ fext[j]. So fext[last joint] = jMf · Force(−f, −m), with jMf the
    tip frame's placement in its parent joint (`tip_external_forces`).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import screwkit
from helpers import vw_to_wv


def adjoint(t: np.ndarray) -> np.ndarray:
    """Ad_T = [[R, 0], [[p]R, R]] (MR eq. 3.83), the book's (ω, v) ordering, in plain numpy."""
    r, p = t[:3, :3], t[:3, 3]
    p_hat = np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])
    ad = np.zeros((6, 6))
    ad[:3, :3] = r
    ad[3:, :3] = p_hat @ r
    ad[3:, 3:] = r
    return ad


def inverse_transform(t: np.ndarray) -> np.ndarray:
    """T⁻¹ = (Rᵀ, −Rᵀp) for a homogeneous transformation."""
    inv = np.eye(4)
    inv[:3, :3] = t[:3, :3].T
    inv[:3, 3] = -t[:3, :3].T @ t[:3, 3]
    return inv


def root_link_name(model: pin.Model) -> str:
    """The URDF root link of a fixed-base model built by `pin.buildModelFromUrdf`."""
    for frame in model.frames:
        if frame.type == pin.FrameType.BODY and frame.parentJoint == 0:
            return frame.name
    raise ValueError("model has no root body frame")


def body_frame_id(model: pin.Model, link: str) -> int:
    """The id of the BODY frame of URDF link `link` (raises if there is none)."""
    if not model.existFrame(link, pin.FrameType.BODY):
        raise KeyError(f"no BODY frame {link!r} in the Pinocchio model")
    return model.getFrameId(link, pin.FrameType.BODY)


@dataclass(frozen=True)
class PinChain:
    """A serial chain base → tip of a Pinocchio model, joints in chain (screwkit) order."""

    model: pin.Model
    base: str
    tip: str
    joint_names: tuple[str, ...]

    def __post_init__(self) -> None:
        for name in self.joint_names:
            if not self.model.existJointName(name):
                raise KeyError(f"no joint {name!r} in the Pinocchio model")
            joint = self.model.joints[self.model.getJointId(name)]
            if joint.nv != 1:
                raise ValueError(f"joint {name!r} has nv = {joint.nv}; only 1-dof joints are chained")

    @property
    def joint_ids(self) -> list[int]:
        return [self.model.getJointId(n) for n in self.joint_names]

    @property
    def idx_v(self) -> list[int]:
        """The chain joints' columns in Pinocchio's Jacobians (tangent-space indices)."""
        return [self.model.joints[j].idx_v for j in self.joint_ids]

    def configuration(self, theta: np.ndarray) -> np.ndarray:
        """The full Pinocchio q for the chain joint values θ (chain order); other joints neutral.

        Revolute/prismatic joints (nq = 1) get θ_i; continuous joints (nq = 2) get (cos θ_i, sin θ_i).
        """
        theta = np.asarray(theta, dtype=float)
        if theta.shape != (len(self.joint_names),):
            raise ValueError(f"expected {len(self.joint_names)} joint values, got shape {theta.shape}")
        q = pin.neutral(self.model).copy()
        for jid, value in zip(self.joint_ids, theta, strict=True):
            joint = self.model.joints[jid]
            if joint.nq == 1:
                q[joint.idx_q] = value
            elif joint.nq == 2:
                q[joint.idx_q] = np.cos(value)
                q[joint.idx_q + 1] = np.sin(value)
            else:
                raise ValueError(f"joint {self.model.names[jid]!r} has nq = {joint.nq}")
        return q

    def kinematics(self, theta: np.ndarray, data: pin.Data | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(T_base_tip (4, 4), J_s (6, n), J_b (6, n)) at θ, in the book's conventions."""
        model = self.model
        data = model.createData() if data is None else data
        q = self.configuration(theta)
        base_id = body_frame_id(model, self.base)
        tip_id = body_frame_id(model, self.tip)
        pin.framesForwardKinematics(model, data, q)
        o_m_base = data.oMf[base_id].homogeneous
        o_m_tip = data.oMf[tip_id].homogeneous
        t_base_o = inverse_transform(o_m_base)
        t_base_tip = t_base_o @ o_m_tip
        j_world = pin.computeFrameJacobian(model, data, q, tip_id, pin.ReferenceFrame.WORLD)
        j_local = pin.computeFrameJacobian(model, data, q, tip_id, pin.ReferenceFrame.LOCAL)
        cols = self.idx_v
        j_s = adjoint(t_base_o) @ vw_to_wv(j_world[:, cols])
        j_b = vw_to_wv(j_local[:, cols])
        return t_base_tip, j_s, j_b


def chain(model: pin.Model, base: str | None, tip: str, joint_names) -> PinChain:
    """A PinChain; `base=None` means the URDF root link."""
    return PinChain(model, root_link_name(model) if base is None else base, tip, tuple(joint_names))


# --- dynamics -----------------------------------------------------------------------------------


def reduced_model(model: pin.Model, keep: list[str] | tuple[str, ...]) -> pin.Model:
    """`model` with every joint whose name is not in `keep` locked at ``pin.neutral(model)``."""
    keep = set(keep)
    missing = keep - set(model.names)
    if missing:
        raise KeyError(f"joints {sorted(missing)} not in the Pinocchio model")
    locked = [j for j in range(1, model.njoints) if model.names[j] not in keep]
    if not locked:
        return model
    return pin.buildReducedModel(model, locked, pin.neutral(model))


def base_pose(pc: PinChain, data: pin.Data | None = None) -> np.ndarray:
    """oM_base (4, 4) at θ = 0; in a reduced model the base is fixed to the world (checked)."""
    model = pc.model
    base_id = body_frame_id(model, pc.base)
    if model.frames[base_id].parentJoint != 0:
        raise ValueError(f"base {pc.base!r} moves with joint {model.frames[base_id].parentJoint}; reduce the model")
    data = model.createData() if data is None else data
    pin.framesForwardKinematics(model, data, pc.configuration(np.zeros(len(pc.joint_names))))
    return data.oMf[base_id].homogeneous.copy()


def base_gravity(pc: PinChain) -> np.ndarray:
    """Pinocchio's world gravity ``model.gravity.linear`` in the chain's base axes {s}."""
    return base_pose(pc)[:3, :3].T @ np.asarray(pc.model.gravity.linear)


def to_tangent(pc: PinChain, x: np.ndarray) -> np.ndarray:
    """A chain-ordered (n,) velocity / acceleration / torque as Pinocchio's (nv,) vector (others 0)."""
    out = np.zeros(pc.model.nv)
    out[pc.idx_v] = x
    return out


def from_tangent(pc: PinChain, y: np.ndarray) -> np.ndarray:
    """Pinocchio's (nv,) vector, or (nv, nv) matrix, restricted to the chain joints, chain order."""
    y = np.asarray(y)
    idx = pc.idx_v
    return y[np.ix_(idx, idx)] if y.ndim == 2 else y[idx]


def tip_external_forces(pc: PinChain, f_tip: np.ndarray) -> list[pin.Force]:
    """Pinocchio's ``fext`` for the book's tip wrench F_tip = (m, f) (applied BY the end-effector, in
    the tip frame): −F_tip moved into the LOCAL frame of the tip's parent joint; zero elsewhere."""
    f_tip = np.asarray(f_tip, dtype=float)
    model = pc.model
    frame = model.frames[body_frame_id(model, pc.tip)]
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    fext[frame.parentJoint] = frame.placement.act(pin.Force(-f_tip[3:6], -f_tip[0:3]))
    return fext


# ---------------------------------------------------------------- the chains the cross-checks use


@dataclass(frozen=True)
class Spec:
    id: str
    urdf: str  # relative to example-robot-data's robots/ folder
    base: str | None  # None: the URDF root link
    tip: str
    warns: bool = False  # the chain loads with a ScrewkitWarning (a doubtful inertia that cannot matter)


# Arms from their root, then arm chains cut out of tree robots. TIAGo's base_antenna_{left,right}_link
# have inertias that are not positive semi-definite (eigenvalues -3.5e-8, 3.5e-8, 9.1e-8), a genuine
# defect of that URDF; the antennas are fixed to the base, so they cannot change the arm's dynamics,
# and screwkit loads the arm with a ScrewkitWarning (`warns`), as Pinocchio loads it.
ARM_CHAINS = [
    Spec("ur3", "ur_description/urdf/ur3_robot.urdf", None, "tool0"),
    Spec("ur5", "ur_description/urdf/ur5_robot.urdf", None, "tool0"),
    Spec("ur10", "ur_description/urdf/ur10_robot.urdf", None, "tool0"),
    Spec("panda_hand", "panda_description/urdf/panda.urdf", None, "panda_hand"),
    Spec("panda_link8", "panda_description/urdf/panda.urdf", None, "panda_link8"),
    Spec("kinova", "kinova_description/robots/kinova.urdf", None, "j2s6s200_end_effector"),
    Spec("xarm7", "xarm_description/urdf/xarm7.urdf", None, "link_eef"),
    Spec("talos_reduced_left_arm", "talos_data/robots/talos_reduced.urdf", "torso_2_link", "arm_left_7_link"),
    Spec("talos_full_v2_left_arm", "talos_data/robots/talos_full_v2.urdf", "torso_2_link", "arm_left_7_link"),
    Spec("baxter_right_arm", "baxter_description/urdf/baxter.urdf", "torso", "right_gripper"),
    Spec("romeo_left_arm", "romeo_description/urdf/romeo.urdf", "torso", "l_wrist"),
    Spec("pr2_right_arm", "pr2_description/urdf/pr2.urdf", "torso_lift_link", "r_gripper_tool_frame"),
    Spec("tiago_arm", "tiago_description/robots/tiago.urdf", "torso_lift_link", "arm_7_link", warns=True),
]

# Chains on which a <mimic> joint follows a joint of the same chain (the PR2's gripper finger tips,
# Romeo's fingers): loaded as independent joints, as Pinocchio loads them by default
# (mimic=False), with a ScrewkitWarning naming the coupling left out (`warns`). Romeo's chains
# from its root also carry the root link's inertia warning.
MIMIC_CHAINS = [
    Spec("pr2_r_finger_tip", "pr2_description/urdf/pr2.urdf", None, "r_gripper_l_finger_tip_link", warns=True),
    Spec("pr2_l_finger_tip", "pr2_description/urdf/pr2.urdf", None, "l_gripper_l_finger_tip_link", warns=True),
    Spec("romeo_l_finger13", "romeo_description/urdf/romeo.urdf", None, "LFinger13Link", warns=True),
    Spec("romeo_r_finger13", "romeo_description/urdf/romeo.urdf", None, "RFinger13Link", warns=True),
]


def load_chain(spec: Spec, path: str) -> screwkit.Robot:
    """`Robot.from_urdf` of the spec's chain; it warns (ScrewkitWarning) exactly when `spec.warns`."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = screwkit.Robot.from_urdf(path, base=spec.base, tip=spec.tip)
    assert all(issubclass(w.category, screwkit.ScrewkitWarning) for w in caught), [str(w) for w in caught]
    assert bool(caught) == spec.warns, (spec.id, [str(w.message) for w in caught])
    return robot
