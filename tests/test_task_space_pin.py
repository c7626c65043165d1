"""`Robot.task_space_dynamics(q, dq, frame=...)` in the end-effector ("body") and the space frame,
against Λ = J⁻ᵀ M J⁻¹ and η = J⁻ᵀ h − Λ J̇ θ̇ built from Pinocchio's mass matrix, nonlinear effects and
frame Jacobians (J̇ θ̇ by a central difference of Pinocchio's Jacobian along θ̇), on the UR5 URDF.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import screwkit
from helpers import urdf_path
from pinocchio_helpers import base_gravity, chain

H = 1e-6  # central-difference step for J̇ θ̇


@pytest.fixture(scope="module")
def ur5():
    path = urdf_path("ur_description/urdf/ur5_robot.urdf")
    robot = screwkit.Robot.from_urdf(path, tip="tool0")
    model = pin.buildModelFromUrdf(path)
    return robot, chain(model, None, "tool0", robot.joint_names), model.createData()


@pytest.mark.parametrize("frame", ["body", "space"])
def test_task_space_dynamics_against_pinocchio(ur5, frame):
    robot, pc, data = ur5
    index = 2 if frame == "body" else 1  # PinChain.kinematics: (T, J_s, J_b)
    g = base_gravity(pc)
    rng = np.random.default_rng(8)
    for _ in range(20):
        q, dq = rng.uniform(-2.0, 2.0, 6), rng.normal(size=6)
        J = pc.kinematics(q)[index]
        if np.linalg.svd(J, compute_uv=False).min() < 1e-2:
            continue  # near a singularity Λ is ill-conditioned: compared elsewhere
        pq = pc.configuration(q)
        M = pin.crba(pc.model, data, pq)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.nonLinearEffects(pc.model, data, pq, dq)
        jdot_dq = (pc.kinematics(q + H * dq)[index] - pc.kinematics(q - H * dq)[index]) @ dq / (2 * H)
        J_inv = np.linalg.inv(J)
        lam = J_inv.T @ M @ J_inv
        eta = J_inv.T @ h - lam @ jdot_dq
        got_lam, got_eta = robot.task_space_dynamics(q, dq, gravity=g, frame=frame)
        scale = np.abs(lam).max()
        assert np.abs(got_lam - lam).max() <= 1e-9 * scale
        assert np.abs(got_eta - eta).max() <= 1e-6 * max(1.0, np.abs(eta).max())  # the difference's error


def test_the_two_frames_are_one_wrench_and_one_twist(ur5):
    """F_b = [Ad_T_sb]ᵀ F_s and V_s = [Ad_T_sb] V_b, so Λ_b = Adᵀ Λ_s Ad, and both give Jᵀ F = τ."""
    robot = ur5[0]
    q, dq, ddq = np.array([0.3, -1.1, 1.4, -0.6, 0.9, 0.2]), np.array([0.5, -0.3, 0.2, 0.4, -0.6, 0.1]), np.ones(6)
    ad = screwkit.se3.adjoint(robot.fk(q))
    lam_s, _ = robot.task_space_dynamics(q, dq, frame="space")
    lam_b, _ = robot.task_space_dynamics(q, dq)
    np.testing.assert_allclose(ad.T @ lam_s @ ad, lam_b, rtol=1e-9, atol=1e-9 * np.abs(lam_b).max())
    tau = robot.inverse_dynamics(q, dq, ddq)
    for frame in ("body", "space"):
        J = robot.jacobian(q, frame=frame)
        Jp = robot.jacobian(q + 1e-6 * dq, frame=frame)
        Jm = robot.jacobian(q - 1e-6 * dq, frame=frame)
        vdot = J @ ddq + (Jp - Jm) @ dq / 2e-6
        lam, eta = robot.task_space_dynamics(q, dq, frame=frame)
        np.testing.assert_allclose(J.T @ (lam @ vdot + eta), tau, rtol=1e-6, atol=1e-6)
    with pytest.raises(screwkit.ScrewkitError, match="frame"):
        robot.task_space_dynamics(q, dq, frame="world")


def test_a_batch_in_the_space_frame_is_its_single_calls(ur5):
    robot = ur5[0]
    rng = np.random.default_rng(12)
    q, dq = rng.uniform(-1.0, 1.0, (4, 6)) + np.array([0, -1.0, 1.2, -0.5, 0.8, 0.3]), rng.normal(size=(4, 6))
    lam, eta = robot.task_space_dynamics(q, dq, frame="space")
    assert lam.shape == (4, 6, 6) and eta.shape == (4, 6)
    for k in range(4):
        one = robot.task_space_dynamics(q[k], dq[k], frame="space")
        np.testing.assert_array_equal(lam[k], one[0])
        np.testing.assert_array_equal(eta[k], one[1])
