"""Trajectory optimisation by iLQR (screwkit.control.ilqr): the double pendulum swung up and the
UR5 moved between two poses, each within its torque limits, the result being the integrator's
own run under its torques; what it reports when it does not converge; its refusals."""

from __future__ import annotations

import numpy as np
import pytest
import screwkit
from screwkit import control

DOWN, UP = np.array([-np.pi / 2, 0.0]), np.array([np.pi / 2, 0.0])
G_PLANE = np.array([0.0, -9.81, 0.0])  # the pendulum turns about z: gravity in its plane


def swing_up(limit: float = 6.0, **kw) -> control.IlqrResult:
    pendulum = screwkit.robots.load("planar_2r")
    kw = {"max_iterations": 300, "tolerance": 1e-8, **kw}
    return control.ilqr(pendulum, DOWN, [0, 0], UP, 200, 0.02, tau_limits=limit, gravity=G_PLANE, **kw)


def test_ilqr_swings_the_double_pendulum_up_within_its_limits() -> None:
    run = swing_up()
    assert run.converged
    assert np.abs(run.q[-1] - UP).max() < 0.05 and np.abs(run.dq[-1]).max() < 0.3
    assert np.abs(run.tau).max() <= 6.0 and np.abs(run.tau).max() > 5.99  # the limit binds
    assert np.all(np.diff(run.costs) < 0) and run.cost < 1e-2 * run.costs[0]
    assert run.q.shape == run.dq.shape == (201, 2) and run.tau.shape == (200, 2) and run.gains.shape == (200, 2, 4)
    np.testing.assert_array_equal(run.t, np.arange(201) * 0.02)
    # The trajectory is the simulation under the optimised torques, bit for bit.
    pendulum = screwkit.robots.load("planar_2r")
    sim = control.simulate(pendulum, DOWN, [0, 0], run.tau, 0.02, 200, "rk4", gravity=G_PLANE)
    np.testing.assert_array_equal(sim.q, run.q)
    np.testing.assert_array_equal(sim.dq, run.dq)


def test_the_feedback_gains_hold_a_perturbed_run_near_the_trajectory() -> None:
    run = swing_up()
    pendulum = screwkit.robots.load("planar_2r")
    q, dq = DOWN + [0.01, -0.01], np.zeros(2)
    worst_open, worst_closed = 0.0, 0.0
    qo, dqo = q.copy(), dq.copy()
    for k in range(200):
        x = np.concatenate([q, dq]) - np.concatenate([run.q[k], run.dq[k]])
        tau = np.clip(run.tau[k] + run.gains[k] @ x, -6, 6)
        q, dq = control.step(pendulum, q, dq, tau, 0.02, gravity=G_PLANE)
        qo, dqo = control.step(pendulum, qo, dqo, run.tau[k], 0.02, gravity=G_PLANE)
        worst_closed = max(worst_closed, np.abs(q - run.q[k + 1]).max())
        worst_open = max(worst_open, np.abs(qo - run.q[k + 1]).max())
    # Open loop the error grows to a swing of its own; the gains keep it a fraction of that, and
    # bring the pendulum up all the same.
    assert worst_closed < 0.1 * worst_open, (worst_closed, worst_open)
    assert np.abs(q - UP).max() < 0.1


def test_ilqr_moves_the_ur5_between_two_poses_under_its_torque_limits() -> None:
    ur5 = screwkit.robots.load("ur5")
    q0, q1 = np.array([0.0, -1.2, 1.5, -0.3, 1.57, 0.0]), np.array([1.4, -0.6, 0.9, -1.0, 1.0, 0.5])
    limits = np.array([150.0, 150.0, 150.0, 28.0, 28.0, 28.0])  # the UR5's effort limits, N·m
    steps, dt = 60, 0.01
    run = control.ilqr(ur5, q0, np.zeros(6), q1, steps, dt, tau_init=np.tile(ur5.gravity_forces(q0), (steps, 1)),
                       tau_limits=limits, state_weights=np.r_[np.zeros(6), np.ones(6)], final_weights=1e5,
                       torque_weights=1e-4, max_iterations=300, tolerance=1e-9)
    assert run.converged
    assert np.abs(run.q[-1] - q1).max() < 0.005 and np.abs(run.dq[-1]).max() < 0.1
    assert np.abs(run.dq).max() < 3.0  # the velocity weight keeps the wrist from spinning
    assert np.all(np.abs(run.tau) <= limits)
    assert np.any(np.isclose(np.abs(run.tau), limits).any(axis=0)), "a 0.6 s move should meet a limit"


def test_a_run_that_did_not_converge_says_so_and_keeps_its_best() -> None:
    run = swing_up(max_iterations=3)
    assert not run.converged and run.iterations == 3
    assert run.cost < run.costs[0]


def test_ilqr_refuses_bad_problems() -> None:
    pendulum = screwkit.robots.load("planar_2r")

    def call(**kw):
        args = {"robot": pendulum, "q0": DOWN, "dq0": [0, 0], "q_goal": UP, "steps": 10, "dt": 0.02, **kw}
        return control.ilqr(**args)

    with pytest.raises(screwkit.ScrewkitError, match="torque_weights"):
        call(torque_weights=0.0)
    with pytest.raises(screwkit.ScrewkitError, match="state_weights"):
        call(state_weights=-1.0)
    with pytest.raises(screwkit.ScrewkitError, match="tau_min"):
        call(tau_limits=(np.ones(2), -np.ones(2)))
    with pytest.raises(screwkit.ScrewkitError, match="dt"):
        call(dt=0.0)
    with pytest.raises(screwkit.ScrewkitError, match="steps"):
        call(steps=0)
    with pytest.raises(screwkit.ShapeError, match="tau_init"):
        call(tau_init=np.zeros((9, 2)))
    with pytest.raises(screwkit.ShapeError, match="q_goal"):
        call(q_goal=[0.0])
    with pytest.raises(screwkit.NonFiniteError, match="q0"):
        call(q0=[np.nan, 0.0])
    with pytest.raises(screwkit.ScrewkitError, match="integrator"):
        call(integrator="leapfrog")
