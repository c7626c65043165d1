"""screwkit.plot: each figure renders with Agg to PNG, and its labels (with units) and limits are
there, checked through the Figure's artists rather than pixel by pixel."""

from __future__ import annotations

import io

import numpy as np
import pytest
import screwkit
from screwkit import control, plot, robots, trajectory
from screwkit.mobile import capstone


def png(fig) -> bytes:
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=60)  # a Figure made without pyplot draws with Agg
    data = out.getvalue()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    return data


def dashed_levels(ax) -> set[float]:
    return {round(float(line.get_ydata()[0]), 6) for line in ax.get_lines()
            if line.get_linestyle() == "--" and len(set(np.ravel(line.get_ydata()))) == 1}


@pytest.fixture(scope="module")
def ur5():
    return robots.load("ur5")


@pytest.fixture(scope="module")
def best(ur5):
    path = trajectory.joint_line([0.0, -1.0, 1.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.5, 0.5, 0.5, 0.5])
    return screwkit.time_optimal(ur5, path, grid=201)


def test_trajectory_of_a_time_optimal_motion_draws_units_limits_and_saturation(ur5, best):
    fig = plot.trajectory(best, robot=ur5)
    png(fig)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels == ["θ (rad)", "θ̇ (rad/s)", "θ̈ (rad/s²)", "τ (N·m)"]
    assert fig.axes[-1].get_xlabel() == "t (s)"
    ax_tau = fig.axes[3]
    assert {150.0, -150.0, 28.0, -28.0} <= dashed_levels(ax_tau)  # the UR5's rated torques
    assert "saturated" in ax_tau.get_legend_handles_labels()[1]  # a time-optimal motion saturates
    assert np.isclose(max(line.get_xdata()[-1] for line in fig.axes[0].get_lines()), best.duration)


def test_trajectory_of_a_simulation_and_its_tracking_error(ur5, best):
    dt = 2e-3
    t = np.arange(0.0, best.duration, dt)
    ref = [np.column_stack([np.interp(t, best.t, x[:, j]) for j in range(6)]) for x in (best.q, best.dq, best.ddq)]
    ct = control.ComputedTorque(kp=400.0, ki=0.0, kd=40.0, q_d=ref[0], dq_d=ref[1], ddq_d=ref[2])
    run = screwkit.simulate(ur5, best.q[0] + 0.01, np.zeros(6), ct, dt, len(t) - 1, progress=False)
    fig = plot.trajectory(run, tau_limits=150.0, dq_limits=(-3.0, 3.0))
    png(fig)
    assert {3.0, -3.0} <= dashed_levels(fig.axes[1]) and {150.0, -150.0} <= dashed_levels(fig.axes[3])
    fig = plot.tracking_error(run, best)
    png(fig)
    ax = fig.axes[0]
    assert ax.get_ylabel() == "θ_d − θ (rad)" and ax.get_xlabel() == "t (s)"
    first = ax.get_lines()[0].get_ydata()
    assert np.isclose(first[0], -0.01) and abs(first[-1]) < 0.005  # the 0.01 rad start error decays
    fig = plot.tracking_error(run, ref[0])
    assert np.allclose(fig.axes[0].get_lines()[0].get_ydata(), ref[0][:, 0] - run.q[:, 0])


def test_phase_plane_stays_under_the_velocity_limit_curve(best):
    fig = plot.phase_plane(best)
    png(fig)
    ax = fig.axes[0]
    assert ax.get_xlabel().startswith("s") and ax.get_ylabel() == "ṡ (1/s)"
    names = ax.get_legend_handles_labels()[1]
    assert "velocity limit curve ṡ_lim(s)" in names and "ṡ(s)" in names
    assert f"{best.duration:.3f}" in ax.get_title()


def test_ellipsoids_are_2d_for_a_planar_arm_and_3d_otherwise(ur5):
    fig = plot.ellipsoids(robots.load("planar_2r"), [0.3, 1.2])
    png(fig)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("x (m)", "y (m)")
    names = ax.get_legend_handles_labels()[1]
    assert any(n.startswith("manipulability (m/s per rad/s)") for n in names)
    assert any(n.startswith("force (N per N·m)") for n in names)
    # The manipulability ellipse's semi-axes are the singular values of the 2×2 J_v.
    manip = next(line for line in ax.get_lines() if line.get_label().startswith("manipulability"))
    xy = np.column_stack([manip.get_xdata(), manip.get_ydata()])
    arm = robots.load("planar_2r")
    T = arm.fk([0.3, 1.2])
    tip = T[:2, 3]
    J_v = (T[:3, :3] @ arm.jacobian([0.3, 1.2], frame="body")[3:])[:2]  # the tool's (ẋ, ẏ) per θ̇
    sv = np.linalg.svd(J_v, compute_uv=False)
    assert np.isclose(np.linalg.norm(xy - tip, axis=1).max(), sv.max(), rtol=1e-3)
    fig = plot.ellipsoids(ur5, [0.0, -1.2, 1.4, -1.6, -1.57, 0.0])
    png(fig)
    assert fig.axes[0].name == "3d" and fig.axes[0].get_zlabel() == "z (m)"


def test_base_path_and_capstone_error():
    result = capstone.pick_and_place()
    fig = plot.base_path(result.configs)
    png(fig)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("x (m)", "y (m)")
    assert "heading φ" in ax.get_legend_handles_labels()[1]
    fig = plot.capstone_error(result)
    png(fig)
    assert [ax.get_ylabel() for ax in fig.axes] == ["angular X_err (rad)", "linear X_err (m)"]
    assert len(fig.axes[0].get_lines()) == 4 and len(fig.axes[1].get_lines()) == 4  # three and the zero line
    with pytest.raises(screwkit.ShapeError):
        plot.base_path(np.zeros(3))
