"""Inverse kinematics (Chapter 6): the book's Newton-Raphson against `modern_robotics`, the damped
solver on the benchmark protocol (random configurations inside the limits, their poses as targets),
and the closed forms, with forward kinematics from Pinocchio as the independent judge where the
robot comes from a URDF.
"""

from __future__ import annotations

import pickle

import modern_robotics as book
import numpy as np
import pinocchio as pin
import pytest
import screwkit
from helpers import urdf_path
from pinocchio_helpers import chain
from screwkit import mr, robots, se3

# The benchmark protocol: 10,000 seeded targets per robot, tolerance 1e-6 on ‖ω_b‖ and ‖v_b‖.
PROTOCOL_TARGETS = 10_000
PROTOCOL_SEED = 20261213
PROTOCOL_TOL = 1e-6
REQUIRED_SUCCESS = 0.999

URDF_ARMS = {
    "ur5_urdf": ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    "panda_urdf": ("panda_description/urdf/panda.urdf", "panda_link8"),
}


def load(name: str) -> screwkit.Robot:
    if name in URDF_ARMS:
        path, tip = URDF_ARMS[name]
        return screwkit.Robot.from_urdf(urdf_path(path), tip=tip)
    return robots.load(name)


def sample(robot: screwkit.Robot, n: int, seed: int) -> np.ndarray:
    lower = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    upper = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    return np.random.default_rng(seed).uniform(lower, upper, size=(n, robot.dof))


def pose_errors(T: np.ndarray, T_d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """‖ω_b‖, ‖v_b‖ of log(T⁻¹ T_d), computed here from numpy (not from the solver's report)."""
    R, p = T[..., :3, :3], T[..., :3, 3]
    Rt = np.swapaxes(R, -1, -2)
    inv = np.zeros_like(T)
    inv[..., :3, :3] = Rt
    inv[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, p)
    inv[..., 3, 3] = 1.0
    V = se3.log(inv @ T_d)
    return np.linalg.norm(V[..., :3], axis=-1), np.linalg.norm(V[..., 3:], axis=-1)


# --- the book's Newton-Raphson (mr.IKinBody / mr.IKinSpace) -------------------------------------

BOOK_BLIST = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]]).T
BOOK_SLIST = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]).T
BOOK_M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]], dtype=float)
BOOK_T = np.array([[0, 1, 0, -5], [1, 0, 0, 4], [0, 0, -1, 1.6858], [0, 0, 0, 1]])


def test_docstring_examples_match_the_book_library():
    for ours, theirs, screws in [(mr.IKinBody, book.IKinBody, BOOK_BLIST), (mr.IKinSpace, book.IKinSpace, BOOK_SLIST)]:
        q, ok = ours(screws, BOOK_M, BOOK_T, [1.5, 2.5, 3], 0.01, 0.001)
        q_book, ok_book = theirs(screws, BOOK_M, BOOK_T, np.array([1.5, 2.5, 3]), 0.01, 0.001)
        assert ok and ok_book
        np.testing.assert_allclose(q, q_book, atol=1e-12)


class CountingJacobian:
    """Wraps the book library's Jacobian to count the Newton steps its IKin* take."""

    def __init__(self, func):
        self.func, self.calls = func, 0

    def __call__(self, *args):
        self.calls += 1
        return self.func(*args)


@pytest.mark.parametrize("form", ["body", "space"])
def test_random_cases_match_the_book_library_step_for_step(form, monkeypatch):
    ur5 = robots.load("ur5")
    screws = ur5.screws_body if form == "body" else ur5.screws_space
    ours_f = mr.IKinBody if form == "body" else mr.IKinSpace
    theirs_f = book.IKinBody if form == "body" else book.IKinSpace
    name = "JacobianBody" if form == "body" else "JacobianSpace"
    counter = CountingJacobian(getattr(book.core, name))
    monkeypatch.setattr(book.core, name, counter)
    rng = np.random.default_rng(7)
    compared = 0
    for _ in range(100):
        q_true = rng.uniform(-np.pi, np.pi, 6)
        q0 = q_true + rng.normal(scale=0.3, size=6)
        T = ur5.fk(q_true)
        counter.calls = 0
        q_book, ok_book = theirs_f(screws, ur5.home, T, q0.copy(), 1e-6, 1e-6)
        if np.abs(q_book - q0).max() > np.pi:
            # Newton-Raphson wandered off (a start near a singularity): from there on the iterates
            # depend on rounding, in either library, so there is nothing to compare.
            continue
        compared += 1
        q, ok, iterations, _, _ = screwkit._core.ik_newton(ur5.home, screws, T, q0, 1e-6, 1e-6, form)
        assert ok == ok_book and iterations == counter.calls, (q0.tolist(), ok, ok_book, iterations, counter.calls)
        # Same iterates up to the rounding of the pseudo-inverse, which a near-singular Jacobian
        # (the elbow nearly straight) magnifies to 1e-6 here and there.
        np.testing.assert_allclose(q, q_book, atol=1e-5)
        ours_q, ours_ok = ours_f(screws, ur5.home, T, q0, 1e-6, 1e-6)
        np.testing.assert_array_equal(ours_q, q)
        assert ours_ok == ok
    assert compared >= 80, compared


# --- the damped solver: the benchmark protocol ---------------------------------------------------


@pytest.mark.parametrize("name", ["ur5_urdf", "panda_urdf", "ur5", "panda", "planar_3r"])
def test_benchmark_protocol(name):
    """10,000 random configurations inside the limits, their FK poses as targets: at least 99.9 %
    solved to 1e-6, every answer inside the limits, and re-verified by FK computed apart from the
    solver (by Pinocchio for the URDF robots)."""
    robot = load(name)
    q_true = sample(robot, PROTOCOL_TARGETS, PROTOCOL_SEED)
    targets = robot.fk(q_true)
    result = robot.ik(targets, tol_omega=PROTOCOL_TOL, tol_v=PROTOCOL_TOL)
    converged = result.converged
    rate = converged.mean()
    assert rate >= REQUIRED_SUCCESS, f"{name}: {rate:.4%} converged"
    assert np.all((result.q >= robot.lower) & (result.q <= robot.upper)), "an answer outside the limits"
    if name in URDF_ARMS:
        path, tip = URDF_ARMS[name]
        pc = chain(pin.buildModelFromUrdf(urdf_path(path)), None, tip, robot.joint_names)
        data = pc.model.createData()
        reached = np.array([pc.kinematics(q, data)[0] for q in result.q[converged][:2000]])
        ew, ev = pose_errors(reached, targets[converged][:2000])
    else:
        ew, ev = pose_errors(robot.fk(result.q[converged]), targets[converged])
    # Pinocchio's FK differs from ours by rounding (1e-10 at most, tests/test_kinematics_pin.py).
    slack = 1e-9 if name in URDF_ARMS else 1e-12
    assert ew.max() <= PROTOCOL_TOL + slack and ev.max() <= PROTOCOL_TOL + slack, (ew.max(), ev.max())
    np.testing.assert_allclose(result.error_omega[converged][: len(ew)], ew[: len(ew)], atol=1e-9)


# --- the damped solver: its promises -------------------------------------------------------------


def test_single_result_fields_and_types():
    ur5 = robots.load("ur5")
    T = ur5.fk([0.3, -1.2, 1.5, -0.5, 1.1, 0.2])
    r = ur5.ik(T)
    assert r.converged is True and isinstance(r.iterations, int) and isinstance(r.error_v, float)
    assert r.q.shape == (6,) and r.attempts >= 1
    assert r.error_omega <= 1e-6 and r.error_v <= 1e-6
    assert r.check() is r
    assert "converged=True" in repr(r)
    with pytest.raises(screwkit.ScrewkitError, match="truth value"):
        bool(r)


def test_an_unreachable_target_reports_the_best_guess_and_check_raises():
    ur5 = robots.load("ur5")
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.5]  # the UR5 reaches about 1 m
    r = ur5.ik(far, restarts=3)
    assert r.converged is False and r.attempts == 4
    assert np.all((r.q >= ur5.lower) & (r.q <= ur5.upper))
    ew, ev = pose_errors(ur5.fk(r.q), far)
    assert ev > 1.5 and np.isclose(ev, r.error_v) and np.isclose(ew, r.error_omega)
    with pytest.raises(screwkit.IkNotConvergedError, match="did not converge") as info:
        r.check()
    np.testing.assert_array_equal(info.value.best, r.q)
    assert info.value.error_v == r.error_v and info.value.index is None
    batch = ur5.ik(np.stack([ur5.fk(np.zeros(6)), far]), restarts=1)
    assert batch.converged.tolist() == [True, False]
    with pytest.raises(screwkit.IkNotConvergedError, match="item 1") as info:
        batch.check()
    assert info.value.index == 1


def test_same_seed_same_answer_and_batches_equal_single_calls():
    panda = robots.load("panda")
    targets = panda.fk(sample(panda, 50, 3))
    batch = panda.ik(targets, seed=11)
    again = panda.ik(targets, seed=11)
    np.testing.assert_array_equal(batch.q, again.q)
    for i in range(0, 50, 7):
        one = panda.ik(targets[i], seed=11)
        np.testing.assert_array_equal(one.q, batch.q[i])
        assert one.iterations == batch.iterations[i] and one.converged == batch.converged[i]
    # Leading dimensions are kept.
    shaped = panda.ik(targets[:6].reshape(2, 3, 4, 4), seed=11)
    assert shaped.q.shape == (2, 3, 7) and shaped.converged.shape == (2, 3)
    np.testing.assert_array_equal(shaped.q.reshape(6, 7), batch.q[:6])


def test_q0_seeds_the_first_attempt():
    ur5 = robots.load("ur5")
    q_true = np.array([0.3, -1.2, 1.5, -0.5, 1.1, 0.2])
    r = ur5.ik(ur5.fk(q_true), q_true + 0.01)
    assert r.attempts == 1 and r.iterations <= 5
    np.testing.assert_allclose(r.q, q_true, atol=1e-6)
    qs = sample(ur5, 4, 0)
    rb = ur5.ik(ur5.fk(qs), qs + 0.001)  # one start per target
    np.testing.assert_allclose(rb.q, qs, atol=1e-6)
    with pytest.raises(screwkit.ShapeError, match="q0"):
        ur5.ik(ur5.fk(qs), np.zeros((3, 6)))
    with pytest.raises(screwkit.ShapeError, match="q0"):
        ur5.ik(ur5.fk(q_true), np.zeros(5))


def test_limits_hold_even_when_the_target_needs_them_broken():
    panda = robots.load("panda")
    q = np.array([0.2, 0.3, -0.2, 0.6, 0.1, 1.5, 0.3])  # joint 4 above its upper limit −0.07
    r = panda.ik(panda.fk(q), restarts=5)
    assert np.all((r.q >= panda.lower) & (r.q <= panda.upper))
    free = panda.ik(panda.fk(q), respect_limits=False)
    assert free.converged and np.all(np.abs(free.q) <= np.pi)


def test_revolute_angles_are_wrapped_into_the_limits():
    ur5 = robots.load("ur5")  # limits ±2π
    q = np.array([3.0, -1.0, 1.0, 0.5, 1.0, -3.0])
    r = ur5.ik(ur5.fk(q), q + 2 * np.pi * np.array([1, 0, 0, 0, 0, -1]) + 0.01)
    assert r.converged and np.all(np.abs(r.q) <= 2 * np.pi)


def test_rest_posture_pulls_a_redundant_arm_in_the_null_space():
    panda = robots.load("panda")
    rest = 0.5 * (panda.lower + panda.upper)
    goal = rest + np.array([0.2, -0.15, 0.1, 0.2, -0.1, 0.1, 0.3])
    start = goal + np.array([0.6, -0.5, 0.7, -0.4, 0.5, -0.3, 0.6])
    plain = panda.ik(panda.fk(goal), start)
    pulled = panda.ik(panda.fk(goal), start, rest=rest)
    assert plain.converged and pulled.converged
    # Closer to rest than the plain answer, and no farther than the goal itself (a solution).
    assert np.linalg.norm(pulled.q - rest) < np.linalg.norm(plain.q - rest)
    assert np.linalg.norm(pulled.q - rest) <= np.linalg.norm(goal - rest) + 1e-6
    # At the answer, the pull has no component left in the null space of J_b: a local optimum.
    J = panda.jacobian(pulled.q, frame="body")
    null = np.eye(7) - np.linalg.pinv(J) @ J
    assert np.linalg.norm(null @ (rest - pulled.q)) < 1e-4


def test_bad_options_are_errors():
    ur5 = robots.load("ur5")
    T = ur5.fk(np.zeros(6))
    for kwargs in [dict(tol_omega=0.0), dict(tol_v=np.nan), dict(max_iterations=0), dict(restarts=-1),
                   dict(rest_gain=1.5), dict(rest=np.zeros(5)), dict(rest=[0, 0, 0, np.nan, 0, 0])]:
        with pytest.raises(screwkit.ScrewkitError):
            ur5.ik(T, **kwargs)
    with pytest.raises(screwkit.NotARotationError):
        ur5.ik(np.diag([1.0, 2.0, 1.0, 1.0]))


def test_a_robot_shipped_to_another_process_solves_the_same():
    ur5 = robots.load("ur5")
    T = ur5.fk([0.1, -0.4, 0.7, 0.2, 0.5, 0.1])
    clone = pickle.loads(pickle.dumps(ur5))
    np.testing.assert_array_equal(clone.ik(T).q, ur5.ik(T).q)


# --- closed forms ------------------------------------------------------------------------------


def law_of_cosines_2r(l1, l2, x, y):
    """The two elbows of a planar 2R arm, written out here as in MR §6.1.1."""
    c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    out = []
    for t2 in (np.arccos(c2), -np.arccos(c2)):
        t1 = np.arctan2(y, x) - np.arctan2(l2 * np.sin(t2), l1 + l2 * np.cos(t2))
        out.append([np.angle(np.exp(1j * t1)), t2])
    return np.array(out)


def test_planar_closed_forms():
    np.testing.assert_allclose(screwkit.ik.planar_2r(0.7, 0.4, 0.5, 0.6), law_of_cosines_2r(0.7, 0.4, 0.5, 0.6),
                               atol=1e-12)
    assert screwkit.ik.planar_2r(1.0, 1.0, 2.5, 0.0).shape == (0, 2)
    sols = screwkit.ik.planar_3r(1.0, 1.0, 0.5, 1.2, 0.4, 0.9)
    assert sols.shape == (2, 3)
    for t1, t2, t3 in sols:  # the tip reaches (1.2, 0.4) at angle 0.9
        x = np.cos(t1) + np.cos(t1 + t2) + 0.5 * np.cos(t1 + t2 + t3)
        y = np.sin(t1) + np.sin(t1 + t2) + 0.5 * np.sin(t1 + t2 + t3)
        assert np.allclose([x, y, np.angle(np.exp(1j * (t1 + t2 + t3)))], [1.2, 0.4, 0.9])
    three = robots.load("planar_3r")
    q = np.array([0.3, 0.8, -0.6])
    got = three.ik_all(three.fk(q))
    assert got.shape == (2, 3) and np.any(np.all(np.isclose(got, q), axis=1))
    with pytest.raises(screwkit.ScrewkitError, match="l2"):
        screwkit.ik.planar_2r(1.0, 0.0, 1.0, 0.0)


@pytest.mark.parametrize("urdf", ["ur3_robot.urdf", "ur5_robot.urdf", "ur10_robot.urdf"])
def test_ur_closed_form_on_urdf_arms_checked_by_pinocchio(urdf):
    path = urdf_path(f"ur_description/urdf/{urdf}")
    robot = screwkit.Robot.from_urdf(path, tip="tool0")
    pc = chain(pin.buildModelFromUrdf(path), None, "tool0", robot.joint_names)
    data = pc.model.createData()
    counts = []
    for q in sample(robot, 40, 5):
        T = pc.kinematics(q, data)[0]
        sols = robot.ik_all(T)
        counts.append(len(sols))
        assert 1 <= len(sols) <= 8
        for s in sols:  # every solution reaches T by Pinocchio's forward kinematics
            ew, ev = pose_errors(pc.kinematics(s, data)[0], T)
            assert ew < 1e-8 and ev < 1e-8
        wrapped = np.angle(np.exp(1j * (sols - q)))
        assert np.any(np.all(np.abs(wrapped) < 1e-6, axis=1)), "the source configuration is missing"
    assert np.mean(np.array(counts) == 8) >= 0.5, counts


def test_ik_all_batches_and_refusals():
    ur5 = robots.load("ur5")
    qs = sample(ur5, 3, 1)
    out = ur5.ik_all(ur5.fk(qs))
    assert isinstance(out, list) and len(out) == 3 and all(o.shape[1] == 6 for o in out)
    far = np.eye(4)
    far[0, 3] = 5.0
    assert ur5.ik_all(far).shape == (0, 6)
    with pytest.raises(screwkit.ModelError, match="UR-type"):
        robots.load("panda").ik_all(np.eye(4))


# --- properties ----------------------------------------------------------------------------------

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

UNIT = st.floats(0.0, 1.0, allow_nan=False)
# Strictly inside the joint ranges: a target whose in-limit solutions all sit exactly on several
# limits at once is a known hard case (below), not part of this property.
INSIDE = st.floats(1e-3, 1.0 - 1e-3, allow_nan=False)


@settings(max_examples=100, deadline=None)
@given(st.lists(INSIDE, min_size=7, max_size=7), st.integers(0, 2**32))
def test_ik_of_fk_reaches_the_pose_inside_the_limits(u, seed):
    panda = robots.load("panda")
    q = panda.lower + np.array(u) * (panda.upper - panda.lower)
    T = panda.fk(q)
    r = panda.ik(T, seed=seed)
    assert r.converged
    assert np.all((r.q >= panda.lower) & (r.q <= panda.upper))
    ew, ev = pose_errors(panda.fk(r.q), T)
    assert ew <= 1e-6 and ev <= 1e-6


def test_a_target_near_four_limits_is_solved_with_the_default_restarts():
    """Found by hypothesis: a Panda pose with four joints within 2 % of a limit, which about 5 % of
    random starts reach (the rest stall with joints 2 and 7 on their limits). With 50 restarts the
    seeds 31, 37 and 76 (and 113 more of 0-1999) failed; the default now leaves none of 0-1999."""
    panda = robots.load("panda")
    u = np.array([0.5, 0.015625, 0.984375, 0.5, 0.875, 0.0078125, 0.0078125])
    T = panda.fk(panda.lower + u * (panda.upper - panda.lower))
    for seed in (31, 37, 76, 567):
        r = panda.ik(T, seed=seed)
        assert r.converged, seed
        assert np.all((r.q >= panda.lower) & (r.q <= panda.upper))
        ew, ev = pose_errors(panda.fk(r.q), T)  # the pose reached, by forward kinematics
        assert ew <= 1e-6 and ev <= 1e-6, seed
        assert r.attempts > 51, seed  # what 50 restarts could not reach
    assert not panda.ik(T, seed=31, restarts=50).converged  # and with 50 it fails, honestly reported


def test_a_target_on_a_corner_of_the_limits_is_solved_or_honestly_reported():
    """Four Panda joints exactly at their limits (found by hypothesis): with some seeds the solver
    falls into a local minimum on the limit boundary; it then says so, with true errors."""
    panda = robots.load("panda")
    q = panda.lower + np.array([0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.25]) * (panda.upper - panda.lower)
    T = panda.fk(q)
    outcomes = [panda.ik(T, seed=seed) for seed in range(5)]
    assert any(r.converged for r in outcomes)
    for r in outcomes:
        assert np.all((r.q >= panda.lower) & (r.q <= panda.upper))
        ew, ev = pose_errors(panda.fk(r.q), T)
        assert np.isclose(ew, r.error_omega, atol=1e-12) and np.isclose(ev, r.error_v, atol=1e-12)
        assert r.converged == (ew <= 1e-6 and ev <= 1e-6)


@settings(max_examples=100, deadline=None)
@given(st.lists(UNIT, min_size=6, max_size=6))
def test_every_closed_form_solution_reaches_the_pose(u):
    ur5 = robots.load("ur5")
    q = -np.pi + 2 * np.pi * np.array(u)
    T = ur5.fk(q)
    sols = ur5.ik_all(T)
    assert len(sols) >= 1 or ur5.is_singular(q, 1e-3)
    for s in sols:
        ew, ev = pose_errors(ur5.fk(s), T)
        assert ew <= 1e-9 and ev <= 1e-9


def test_a_batch_with_a_progress_bar_gives_the_same_answers(capfd):
    # The bar advances between chunks of the batch; each target's solve depends only on its own
    # target and start, so the answers are bit for bit those of the whole batch.
    ur5 = robots.load("ur5")
    qs = np.random.default_rng(3).uniform(-2.0, 2.0, size=(3000, 6))
    T = ur5.fk(qs)
    for q0 in (None, qs + 0.05):
        quiet = ur5.ik(T, q0, progress=False)
        loud = ur5.ik(T, q0, progress=True)
        assert "ik: 100%" in capfd.readouterr().err
        np.testing.assert_array_equal(quiet.q, loud.q)
        np.testing.assert_array_equal(quiet.converged, loud.converged)
    ur5.ik(T)  # not a terminal: quiet
    assert capfd.readouterr().err == ""
    with pytest.raises(screwkit.ShapeError):  # an error still names the item in the whole batch
        ur5.ik(T, np.zeros((2999, 6)), progress=True)
