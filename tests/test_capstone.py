"""The course's youBot capstone: NextState, TrajectoryGenerator, FeedbackControl and the whole pick and place."""

import subprocess
import sys

import numpy as np
import pytest
import screwkit
from screwkit import se3
from screwkit.mobile import capstone

# ---------------------------------------------------------------- NextState


def run(speeds, max_speed=20.0, steps=100):
    config = np.zeros(12)
    for _ in range(steps):
        config = capstone.next_state(config, speeds, 0.01, max_speed)
    return config


def test_next_state_passes_the_courses_three_tests():
    # The course's Milestone 1: 100 steps of 0.01 s from the zero configuration.
    assert np.allclose(run([10, 10, 10, 10, 0, 0, 0, 0, 0])[:3], [0.0, 0.475, 0.0], atol=1e-12)
    assert np.allclose(run([-10, 10, -10, 10, 0, 0, 0, 0, 0])[:3], [0.0, 0.0, 0.475], atol=1e-12)
    assert np.allclose(run([-10, 10, 10, -10, 0, 0, 0, 0, 0])[:3], [1.234, 0.0, 0.0], atol=1e-3)
    # … and with the limit at 5 rad/s, half as far.
    assert np.allclose(run([10, 10, 10, 10, 0, 0, 0, 0, 0], max_speed=5.0)[:3], [0.0, 0.2375, 0.0], atol=1e-12)


def test_next_state_steps_joints_and_wheels_by_euler_and_clamps():
    c = capstone.next_state(np.arange(12.0), [1, 2, 3, 4, 50, -50, 0.5, 0, -1], 0.1, 10.0)
    assert np.allclose(c[3:8], np.arange(3.0, 8.0) + 0.1 * np.array([10, -10, 0.5, 0, -1]))
    assert np.allclose(c[8:], np.arange(8.0, 12.0) + 0.1 * np.array([1, 2, 3, 4]))
    with pytest.raises(screwkit.ShapeError, match="speeds"):
        capstone.next_state(np.zeros(12), np.zeros(8), 0.01, 10.0)
    with pytest.raises(screwkit.ScrewkitError, match="dt"):
        capstone.next_state(np.zeros(12), np.zeros(9), 0.0, 10.0)


# ---------------------------------------------------------------- FeedbackControl

CONFIG = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.2, -1.6, 0.0, 0.0, 0.0, 0.0, 0.0])
XD = np.array([[0, 0, 1, 0.5], [0, 1, 0, 0], [-1, 0, 0, 0.5], [0, 0, 0, 1.0]])
XD_NEXT = np.array([[0, 0, 1, 0.6], [0, 1, 0, 0], [-1, 0, 0, 0.3], [0, 0, 0, 1.0]])


def youbot_X(config):
    return screwkit.mobile.youbot().end_effector(config[:3], config[3:8])


def test_feedback_control_reproduces_the_courses_published_values():
    # The course's Milestone 3 test; its numbers carry 3 decimals (speeds 1).
    X = youbot_X(CONFIG)
    published_X = np.array([[0.170, 0, 0.985, 0.387], [0, 1, 0, 0], [-0.985, 0, 0.170, 0.570], [0, 0, 0, 1]])
    assert np.allclose(X, published_X, atol=1e-3)
    c = capstone.feedback_control(CONFIG, X, XD, XD_NEXT, 0.0, 0.0, 0.01)
    assert np.allclose(c.V, [0, 0, 0, 21.409, 0, 6.455], atol=1e-3)
    assert np.allclose(c.X_err, [0, 0.171, 0, 0.080, 0, 0.107], atol=1e-3)
    assert np.allclose(c.speeds, [157.2, 157.2, 157.2, 157.2, 0, -652.9, 1398.6, -745.7, 0], atol=0.1)
    c = capstone.feedback_control(CONFIG, X, XD, XD_NEXT, np.eye(6), np.zeros((6, 6)), 0.01)
    assert np.allclose(c.V, [0, 0.171, 0, 21.488, 0, 6.562], atol=1e-3)


def test_feedback_control_terms_derived_by_hand():
    X = youbot_X(CONFIG)
    # V_d = log(X_d⁻¹ X_d,next)/Δt: X_d,next is X_d moved (0.1, 0, −0.2) in {s}, which X_d's axes
    # see as (0.2, 0, 0.1) (x_d = −z_s, z_d = x_s): no rotation, so V_d = (0, 0, 0, 20, 0, 10).
    c = capstone.feedback_control(CONFIG, XD, XD, XD_NEXT, 0.0, 0.0, 0.01)
    assert np.allclose(c.V, [0, 0, 0, 20, 0, 10], atol=1e-12) and np.allclose(c.X_err, 0.0)
    # The integral term: Ki = k·I and an integral passed in give V += k(∫ + X_err dt), and the new
    # integral is returned.
    base = capstone.feedback_control(CONFIG, X, XD, XD_NEXT, 0.0, 0.0, 0.01)
    prior = np.array([0.1, -0.2, 0.3, 0.0, 0.5, -0.1])
    c = capstone.feedback_control(CONFIG, X, XD, XD_NEXT, 0.0, 2.0, 0.01, integral=prior)
    assert np.allclose(c.integral, prior + base.X_err * 0.01)
    assert np.allclose(c.V, base.V + 2.0 * c.integral)
    # Gains as 6-vectors are diagonals; speeds reproduce V through J_e (it has full row rank here).
    kp = np.array([1.0, 2, 3, 4, 5, 6])
    c = capstone.feedback_control(CONFIG, X, XD, XD_NEXT, kp, 0.0, 0.01)
    assert np.allclose(c.V, base.V + kp * base.X_err)
    J = screwkit.mobile.youbot().jacobian(CONFIG[3:8])
    assert np.allclose(J @ c.speeds, c.V)


# ---------------------------------------------------------------- TrajectoryGenerator

T_SC, T_SC_F = capstone.TSC_INITIAL, capstone.TSC_FINAL
GRASP, STANDOFF = capstone.TCE_GRASP, capstone.TCE_STANDOFF


def pose(row):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = row[:9].reshape(3, 3), row[9:12]
    return T


def steps(seconds):
    return int(np.ceil(seconds / 0.01 - 1e-9))


def test_the_eight_segments_and_their_timing():
    rows = capstone.trajectory_generator(capstone.TSE_INITIAL, T_SC, T_SC_F, GRASP, STANDOFF, 1)
    assert rows.shape[1] == 13
    assert np.allclose(pose(rows[0]), capstone.TSE_INITIAL) and rows[0, 12] == 0
    # Segment lengths by the documented rule max(1 s, d/0.25, angle/0.5), gripper 0.63 s.
    def move(a, b):
        d = np.linalg.norm(b[:3, 3] - a[:3, 3])
        angle = np.linalg.norm(se3.log(se3.inverse(a) @ b)[:3])
        return steps(max(1.0, d / 0.25, angle / 0.5))

    s1, g1, s2, g2 = T_SC @ STANDOFF, T_SC @ GRASP, T_SC_F @ STANDOFF, T_SC_F @ GRASP
    lengths = [move(capstone.TSE_INITIAL, s1), move(s1, g1), 63, move(g1, s1), move(s1, s2), move(s2, g2), 63,
               move(g2, s2)]
    assert lengths[1] == 100  # 0.1 m takes the minimum 1 s
    ends = np.cumsum(lengths)
    assert len(rows) == 1 + ends[-1]
    for end, target in zip(ends, [s1, g1, g1, s1, s2, g2, g2, s2], strict=True):
        assert np.allclose(pose(rows[end]), target, atol=1e-12)
    # Gripper: open until the close segment starts, closed until the open segment starts.
    grip = rows[:, 12]
    assert np.all(grip[: ends[1] + 1] == 0) and np.all(grip[ends[1] + 1 : ends[5] + 1] == 1)
    assert np.all(grip[ends[5] + 1 :] == 0)
    # While the gripper acts, the pose holds.
    assert np.allclose(rows[ends[1] : ends[2] + 1, :12], rows[ends[1], :12])
    # Standoff → grasp is a pure translation: the quintic scaling puts the middle row at the midpoint.
    mid = pose(rows[ends[0] + 50])
    assert np.allclose(mid[:3, 3], (s1[:3, 3] + g1[:3, 3]) / 2, atol=1e-12)
    assert np.allclose(mid[:3, :3], g1[:3, :3])
    # Every row is a rigid motion; starts and ends of moves are at rest (quintic: zero velocity).
    assert all(se3.is_transform(pose(r)) for r in rows)
    step = np.linalg.norm(np.diff(rows[:, 9:12], axis=0), axis=1)
    assert step[0] < 1e-5 and step[ends[0] - 1] < 1e-5 and step.max() < 0.01


def test_k_rows_per_hundredth_of_a_second():
    one = capstone.trajectory_generator(capstone.TSE_INITIAL, T_SC, T_SC_F, GRASP, STANDOFF, 1)
    three = capstone.trajectory_generator(capstone.TSE_INITIAL, T_SC, T_SC_F, GRASP, STANDOFF, 3)
    assert len(three) - 1 == 3 * (len(one) - 1)
    assert np.allclose(three[::3], one, atol=1e-12)
    with pytest.raises(screwkit.ScrewkitError, match="k"):
        capstone.trajectory_generator(capstone.TSE_INITIAL, T_SC, T_SC_F, GRASP, STANDOFF, 0)


# ---------------------------------------------------------------- the whole task


def test_the_pick_and_place_converges_and_grasps_where_the_cube_is():
    result = capstone.pick_and_place()
    configs, err, ref = result.configs, result.X_err, result.reference
    assert configs.shape == (len(ref), 13) and err.shape == (len(ref) - 1, 6)
    assert np.allclose(configs[0, :12], capstone.CONFIG_INITIAL)
    # The start is off by ≥ 30° and ≥ 0.2 m, as the course asks; the error is gone within 3 s.
    X0 = youbot_X(capstone.CONFIG_INITIAL)
    e0 = se3.log(se3.inverse(X0) @ capstone.TSE_INITIAL)
    assert np.linalg.norm(e0[:3]) > np.radians(30) and np.linalg.norm(X0[:3, 3] - capstone.TSE_INITIAL[:3, 3]) > 0.2
    norms = np.linalg.norm(err, axis=1)
    assert norms[0] > 0.5 and norms[300:].max() < 2e-3
    # When the gripper closes, the gripper is at the grasp pose within a millimetre.
    close = np.argmax(configs[:, 12] == 1)
    X = youbot_X(configs[close])
    assert np.linalg.norm(X[:3, 3] - (T_SC @ GRASP)[:3, 3]) < 1e-3
    # and when it opens, at the goal's grasp pose.
    release = close + np.argmax(configs[close:, 12] == 0)
    assert np.linalg.norm(youbot_X(configs[release])[:3, 3] - (T_SC_F @ GRASP)[:3, 3]) < 1e-3
    # The chassis rolls by its wheels: odometry of the recorded wheel angles reproduces it.
    base = screwkit.mobile.youbot().base
    q = configs[0, :3]
    for a, b in zip(configs[:-1], configs[1:], strict=True):
        q = base.odometry(q, b[8:12] - a[8:12])
    assert np.allclose(q, configs[-1, :3], atol=1e-9)


def test_the_cli_writes_the_courses_csv(tmp_path):
    out, err = tmp_path / "youbot.csv", tmp_path / "xerr.csv"
    proc = subprocess.run([sys.executable, "-m", "screwkit", "capstone", str(out), "--errors", str(err)],
                          capture_output=True, text=True, check=True)
    assert "wrote" in proc.stdout
    rows = np.loadtxt(out, delimiter=",")
    assert rows.shape[1] == 13 and len(rows) > 1000
    assert np.allclose(rows[0, :12], capstone.CONFIG_INITIAL, atol=1e-6)
    assert np.loadtxt(err, delimiter=",").shape == (len(rows) - 1, 6)


def test_the_demo_shows_chapters_2_and_13(tmp_path):
    out = subprocess.run([sys.executable, "-m", "screwkit", "demo", "--figures", str(tmp_path)], capture_output=True,
                         text=True, check=True).stdout
    assert "Stewart-Gough" in out and "dof = 6" in out and "mecanum" in out


class Opaque:
    pass


@pytest.mark.parametrize("gain", [np.nan, "abc", None, Opaque(), np.ones(5), np.ones((6, 5)), [1.0, [2.0]]])
def test_bad_gains_are_a_screwkit_error(gain):
    X = youbot_X(CONFIG)
    with pytest.raises(screwkit.ScrewkitError):
        capstone.feedback_control(CONFIG, X, XD, XD_NEXT, gain, 0.0, 0.01)
    row = np.r_[X[:3, :3].ravel(), X[:3, 3], 0.0]
    capstone.simulate(CONFIG, [row, row], 1.0, 0.0)  # valid
    with pytest.raises(screwkit.ScrewkitError):
        capstone.simulate(CONFIG, [row, row], 1.0, gain)


def test_a_finer_reference_k_2_converges_too():
    result = capstone.pick_and_place(k=2)
    assert len(result.configs) == 2 * (len(capstone.pick_and_place().configs) - 1) + 1
    assert np.linalg.norm(result.X_err, axis=1)[600:].max() < 2e-3
