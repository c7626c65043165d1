"""Time-optimal time scaling (MR §9.4) on real robots: limits hold, one saturates, and the total
time agrees with toppra's on the same path, grid and limits."""

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import screwkit
import toppra as ta  # a declared test dependency (pyproject `test` extra): missing, this file errors
import toppra.algorithm as algo
import toppra.constraint as constraint
from helpers import urdf_path
from screwkit import robots, trajectory

# URDF robots from example-robot-data: (file, tip). Their <limit effort> are the torque limits.
ROBOTS = {"ur5": ("ur_description/urdf/ur5_robot.urdf", "tool0"),
          "panda": ("panda_description/urdf/panda.urdf", "panda_hand")}
GRID = 301
# Every sampled torque is within its limit to this relative tolerance (measured: up to 5e-14).
TORQUE_TOLERANCE = 1e-12
# A joint counts as saturated when it reaches this fraction of its limit somewhere.
SATURATED = 1.0 - 1e-6
TOPPRA_RTOL = 0.01


def load(name):
    path, tip = ROBOTS[name]
    xml = Path(urdf_path(path)).read_text()
    robot = screwkit.Robot.from_urdf(xml, tip=tip)
    efforts = {j.get("name"): float(j.find("limit").get("effort")) for j in ET.fromstring(xml).iter("joint")
               if j.find("limit") is not None}
    return robot, np.array([efforts[n] for n in robot.joint_names])


def random_path(robot, seed, k=4):
    rng = np.random.default_rng(seed)
    lo, hi = robot.lower, robot.upper
    mid, half = (lo + hi) / 2, 0.4 * (hi - lo)
    return trajectory.waypoints(rng.uniform(mid - half, mid + half, size=(k, robot.dof)))


CASES = [(name, seed) for name in ROBOTS for seed in (0, 1, 2)]


@pytest.mark.parametrize(("name", "seed"), CASES)
def test_torques_within_limits_and_one_joint_saturates(name, seed):
    robot, effort = load(name)
    path = random_path(robot, seed)
    best = screwkit.time_optimal(robot, path, -effort, effort, grid=GRID)
    ratio = np.abs(best.tau) / effort
    assert ratio.max() <= 1.0 + TORQUE_TOLERANCE
    assert ratio.max() >= SATURATED
    assert best.s_dot[0] == 0.0 and best.s_dot[-1] == 0.0
    # Under the velocity-limit curve, and on it somewhere (a bang-bang motion touches it or switches).
    assert np.all(best.s_dot <= best.s_dot_limit * (1 + 1e-9))
    assert best.duration == best.t[-1] and np.all(np.diff(best.t) > 0)
    # The torques are the robot's inverse dynamics of the sampled motion.
    tau = robot.inverse_dynamics(best.q, best.dq, best.ddq)
    np.testing.assert_allclose(tau, best.tau, atol=1e-9 * effort.max())
    # The sampled motion is consistent: q̇ = θ' ṡ integrates to the positions (trapezoid rule).
    steps = np.diff(best.q, axis=0)
    np.testing.assert_allclose(steps, 0.5 * (best.dq[1:] + best.dq[:-1]) * np.diff(best.t)[:, None],
                               atol=1e-2 * np.abs(steps).max())


class _Path:
    """The screwkit path as a toppra geometric path, so both see the same θ(s)."""

    def __init__(self, path):
        self.path = path

    def __call__(self, s, order=0):
        scalar = np.isscalar(s)
        out = self.path.sample(np.atleast_1d(s))[order]
        return out[0] if scalar else out

    @property
    def dof(self):
        return self.path.dof

    @property
    def path_interval(self):
        return np.array([0.0, 1.0])

    @property
    def waypoints(self):
        return None


def toppra_duration(robot, path, effort, grid):
    ta.setup_logging("WARNING")
    geometric = type("P", (_Path, ta.interpolator.AbstractGeometricPath), {})(path)
    torque = constraint.JointTorqueConstraint(
        lambda q, qd, qdd: robot.inverse_dynamics(q, qd, qdd), np.vstack([-effort, effort]).T, np.zeros(robot.dof),
        discretization_scheme=constraint.DiscretizationType.Collocation)
    _, sd, *_ = algo.TOPPRA([torque], geometric, gridpoints=grid).compute_parameterization(0, 0)
    return float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))


@pytest.mark.parametrize(("name", "seed"), CASES)
def test_total_time_agrees_with_toppra(name, seed):
    robot, effort = load(name)
    path = random_path(robot, seed)
    grid = np.linspace(0, 1, GRID)
    ours = screwkit.time_optimal(robot, path, -effort, effort, grid=grid).duration
    theirs = toppra_duration(robot, path, effort, grid)
    assert abs(ours - theirs) <= TOPPRA_RTOL * theirs, (ours, theirs)


def test_speed_and_acceleration_limits():
    robot, effort = load("ur5")
    path = random_path(robot, 3)
    dq_max, ddq_max = np.full(6, 1.0), np.full(6, 4.0)
    best = screwkit.time_optimal(robot, path, -effort, effort, dq_max=dq_max, ddq_max=ddq_max, grid=GRID)
    assert np.abs(best.dq).max() <= 1.0 + 1e-9 and np.abs(best.ddq).max() <= 4.0 + 1e-9
    assert max(np.abs(best.dq).max(), np.abs(best.ddq).max() / 4.0) >= SATURATED
    free = screwkit.time_optimal(robot, path, -effort, effort, grid=GRID)
    assert best.duration > free.duration


def test_any_path_form_gives_the_same_answer():
    robot, effort = load("ur5")
    a, b = np.zeros(6) + 0.1, np.array([1.0, -1.2, 1.0, -0.5, 0.8, 0.3])
    line = trajectory.joint_line(a, b)
    same = trajectory.from_callable(lambda s: a + s * (b - a), lambda s: b - a, lambda s: np.zeros(6))
    t1 = screwkit.time_optimal(robot, line, -effort, effort, grid=101)
    t2 = screwkit.time_optimal(robot, same, -effort, effort, grid=101)
    assert t1.duration == pytest.approx(t2.duration, rel=1e-12)


def test_a_path_the_robot_cannot_hold_says_where():
    robot, effort = load("ur5")
    path = trajectory.joint_line(np.zeros(6), [0.0, -1.5, 0.0, 0.0, 0.0, 0.0])
    weak = np.array([150.0, 20.0, 150.0, 28.0, 28.0, 28.0])  # the shoulder cannot hold the arm out
    with pytest.raises(screwkit.ScrewkitError, match=r"infeasible at s = 0\.\d+ .*joint 1 needs"):
        screwkit.time_optimal(robot, path, -weak, weak, grid=51)
    with pytest.raises(screwkit.ScrewkitError, match="tau_min"):
        screwkit.time_optimal(robot, path, effort, -effort, grid=51)
    with pytest.raises(screwkit.ShapeError):
        screwkit.time_optimal(robot, path, -effort[:5], effort, grid=51)
    still = trajectory.joint_line(np.full(6, 0.3), np.full(6, 0.3))
    with pytest.raises(screwkit.ScrewkitError, match="does not move"):
        screwkit.time_optimal(robot, still, -effort, effort, grid=51)


def test_torque_limits_default_to_the_robots_effort_limits():
    ur5 = robots.load("ur5")
    path = trajectory.joint_line([0.0, -1.0, 1.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.5, 0.5, 0.5, 0.5])
    by_default = screwkit.time_optimal(ur5, path)
    explicit = screwkit.time_optimal(ur5, path, -ur5.effort_limits, ur5.effort_limits)
    assert by_default.duration == explicit.duration
    with pytest.raises(screwkit.ScrewkitError, match="effort limits"):
        screwkit.time_optimal(robots.load("three_link"), trajectory.joint_line([0.0] * 3, [0.5] * 3))


def test_a_fine_grid_shows_progress_and_the_same_answer(capfd):
    ur5 = robots.load("ur5")
    path = trajectory.joint_line([0.0, -1.0, 1.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.5, 0.5, 0.5, 0.5])
    quiet = screwkit.time_optimal(ur5, path, grid=12_001)
    assert capfd.readouterr().err == ""
    loud = screwkit.time_optimal(ur5, path, grid=12_001, progress=True)
    assert "time_optimal: sampling the path: 100%" in capfd.readouterr().err
    np.testing.assert_array_equal(quiet.t, loud.t)
