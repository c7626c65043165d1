"""screwkit.trajectory: time scalings, joint and task-space paths, via points (MR §9.1-9.3)."""

import numpy as np
import pytest
import screwkit
from screwkit import se3, trajectory

SCALINGS = [trajectory.cubic(2.0), trajectory.quintic(0.5), trajectory.trapezoidal(v=1.0, a=2.0),
            trajectory.trapezoidal(v=1.2, T=1.5), trajectory.trapezoidal(a=5.0, T=1.0),
            trajectory.s_curve(1.0, 2.0, 10.0), trajectory.s_curve(10.0, 2.0, 10.0),
            trajectory.s_curve(3.0, 50.0, 20.0)]


@pytest.mark.parametrize("ts", SCALINGS, ids=repr)
def test_time_scalings_go_from_rest_to_rest_with_consistent_derivatives(ts):
    t = np.linspace(0.0, ts.duration, 2001)
    s, sd, sdd = ts(t)
    assert s[0] == 0.0 and s[-1] == 1.0 and sd[0] == 0.0 and sd[-1] == 0.0
    assert np.all(np.diff(s) >= -1e-15)
    dt = t[1] - t[0]
    np.testing.assert_allclose(np.gradient(s, dt)[1:-1], sd[1:-1], atol=2e-2 * np.abs(sd).max())
    np.testing.assert_allclose(np.cumsum(sdd[:-1]) * dt, sd[1:], atol=2e-2 * np.abs(sd).max())
    assert ts(-1.0) == (0.0, 0.0, 0.0) and ts(ts.duration + 1.0) == (1.0, 0.0, 0.0)


def test_trapezoidal_feasibility_conditions_are_checked():
    with pytest.raises(screwkit.ScrewkitError, match=r"v²/a"):
        trajectory.trapezoidal(v=2.0, a=2.0)
    with pytest.raises(screwkit.ScrewkitError, match=r"1 < vT ≤ 2"):
        trajectory.trapezoidal(v=3.0, T=1.0)
    with pytest.raises(screwkit.ScrewkitError, match=r"aT² ≥ 4"):
        trajectory.trapezoidal(a=1.0, T=1.0)
    with pytest.raises(screwkit.ScrewkitError, match="exactly two"):
        trajectory.trapezoidal(v=1.0)
    with pytest.raises(screwkit.ScrewkitError, match="positive"):
        trajectory.cubic(-1.0)
    # From (v, a): T = (a + v²)/(va), and the other pairs give the same profile back.
    ts = trajectory.trapezoidal(v=0.8, a=1.5)
    assert ts.duration == pytest.approx((1.5 + 0.64) / (0.8 * 1.5))
    t = np.linspace(0, ts.duration, 50)
    np.testing.assert_allclose(trajectory.trapezoidal(v=0.8, T=ts.duration)(t)[0], ts(t)[0], atol=1e-12)


def test_s_curve_respects_velocity_acceleration_and_jerk():
    for v, a, j in [(1.0, 2.0, 10.0), (10.0, 2.0, 10.0), (10.0, 20.0, 1.0)]:
        ts = trajectory.s_curve(v, a, j)
        t = np.linspace(0, ts.duration, 4001)
        _, sd, sdd = ts(t)
        assert sd.max() <= v * (1 + 1e-12) and np.abs(sdd).max() <= a * (1 + 1e-12)
        assert np.abs(np.diff(sdd)).max() <= j * (t[1] - t[0]) * (1 + 1e-9)
    assert trajectory.s_curve(1.0, 2.0, 10.0).duration < trajectory.s_curve(1.0, 2.0, 5.0).duration


def test_joint_paths_and_their_derivatives():
    line = trajectory.joint_line([0.0, 1.0], [2.0, -1.0])
    q, dq, ddq = line.sample([0.0, 0.5, 1.0])
    np.testing.assert_allclose(q, [[0, 1], [1, 0], [2, -1]])
    np.testing.assert_allclose(dq, [[2, -2]] * 3)
    assert np.all(ddq == 0)
    qs = np.array([[0.0, 0.0], [1.0, 2.0], [0.5, -1.0], [2.0, 0.0]])
    path = trajectory.waypoints(qs)
    np.testing.assert_allclose(path(np.linspace(0, 1, 4)), qs, atol=1e-12)
    s = np.linspace(0, 1, 20001)
    q, dq, ddq = path.sample(s)
    h = s[1] - s[0]
    np.testing.assert_allclose(np.gradient(q, h, axis=0)[1:-1], dq[1:-1], atol=1e-6)
    np.testing.assert_allclose(np.gradient(dq, h, axis=0)[1:-1], ddq[1:-1], atol=1e-2)  # θ⃛ jumps at knots
    np.testing.assert_allclose(ddq[[0, -1]], 0.0, atol=1e-9)  # natural ends
    with pytest.raises(screwkit.ShapeError):
        trajectory.joint_line([0.0], [1.0, 2.0])
    with pytest.raises(screwkit.ScrewkitError):
        trajectory.waypoints([[0.0, 1.0]])


def test_via_points_cubic_and_quintic():
    times, pts = [0.0, 1.0, 3.0], [[0.0], [1.0], [0.0]]
    t = np.linspace(0, 3, 601)
    for order in (3, 5):
        q, dq, ddq = trajectory.via_points(times, pts, t, order=order, ends="rest")
        np.testing.assert_allclose(q[[0, 200, 600], 0], [0, 1, 0], atol=1e-12)
        np.testing.assert_allclose(dq[[0, 600], 0], 0, atol=1e-12)
        assert np.abs(np.diff(ddq[:, 0])).max() < 0.1  # continuous acceleration
    # Given knot velocities (MR eq. 9.27-9.30): the cubic segments match them.
    _, dq, _ = trajectory.via_points(times, pts, times, velocities=[[0.0], [0.5], [0.0]])
    np.testing.assert_allclose(dq[:, 0], [0, 0.5, 0], atol=1e-12)
    with pytest.raises(screwkit.ScrewkitError, match="order"):
        trajectory.via_points(times, pts, t, order=4)
    with pytest.raises(screwkit.ScrewkitError, match="increase"):
        trajectory.via_points([0.0, 2.0, 1.0], pts, t)


def test_screw_and_cartesian_paths():
    X0 = se3.exp([0.1, 0.2, 0.3, 1.0, 0.0, 0.0])
    X1 = se3.exp([0.0, 0.0, 2.0, 0.0, 1.0, 0.5])
    s = np.linspace(0, 1, 11)
    screw = trajectory.screw_path(X0, X1, s)
    cart = trajectory.cartesian_path(X0, X1, s)
    assert screw.shape == cart.shape == (11, 4, 4)
    for path in (screw, cart):
        np.testing.assert_allclose(path[0], X0, atol=1e-12)
        np.testing.assert_allclose(path[-1], X1, atol=1e-12)
    # The Cartesian origin moves on the straight line; the screw's twist is constant.
    np.testing.assert_allclose(cart[:, :3, 3], X0[:3, 3] + np.outer(s, X1[:3, 3] - X0[:3, 3]), atol=1e-12)
    twists = se3.log(np.linalg.inv(screw[:-1]) @ screw[1:])
    np.testing.assert_allclose(twists, np.broadcast_to(twists[0], twists.shape), atol=1e-12)
    np.testing.assert_allclose(trajectory.screw_path(X0, X1, 0.5), screw[5], atol=1e-15)
