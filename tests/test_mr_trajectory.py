"""screwkit.mr Chapters 9 and 11 against the book's library (modern_robotics 1.1.1): its
docstring examples, seeded random inputs, and the cases where it is wrong or unsafe."""

import matplotlib
import modern_robotics as book
import numpy as np
import pytest
import screwkit
from screwkit import mr

matplotlib.use("Agg")  # the book's SimulateControl plots; under Agg its plt.show() does not block

XSTART = np.array([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]], dtype=float)
XEND = np.array([[0, 0, 1, 0.1], [1, 0, 0, 0], [0, 1, 0, 4.1], [0, 0, 0, 1]], dtype=float)
RNG_SEEDS = range(5)


def test_docstring_examples():
    assert mr.CubicTimeScaling(2, 0.6) == pytest.approx(0.216, abs=1e-15)
    assert mr.QuinticTimeScaling(2, 0.6) == pytest.approx(0.16308, abs=1e-15)
    start, end = np.array([1, 0, 0, 1, 1, 0.2, 0, 1]), np.array([1.2, 0.5, 0.6, 1.1, 2, 2, 0.9, 1])
    traj = mr.JointTrajectory(start, end, 4, 6, 3)
    expected = [[1, 0, 0, 1, 1, 0.2, 0, 1], [1.0208, 0.052, 0.0624, 1.0104, 1.104, 0.3872, 0.0936, 1],
                [1.0704, 0.176, 0.2112, 1.0352, 1.352, 0.8336, 0.3168, 1],
                [1.1296, 0.324, 0.3888, 1.0648, 1.648, 1.3664, 0.5832, 1],
                [1.1792, 0.448, 0.5376, 1.0896, 1.896, 1.8128, 0.8064, 1], [1.2, 0.5, 0.6, 1.1, 2, 2, 0.9, 1]]
    np.testing.assert_allclose(traj, expected, atol=1e-12)
    screw = mr.ScrewTrajectory(XSTART, XEND, 5, 4, 3)
    np.testing.assert_allclose(screw[1][:3], [[0.904, -0.25, 0.346, 0.441], [0.346, 0.904, -0.25, 0.529],
                                              [-0.25, 0.346, 0.904, 1.601]], atol=5e-4)
    np.testing.assert_allclose(screw[2][:3], [[0.346, -0.25, 0.904, -0.117], [0.904, 0.346, -0.25, 0.473],
                                              [-0.25, 0.904, 0.346, 3.274]], atol=5e-4)
    cart = mr.CartesianTrajectory(XSTART, XEND, 5, 4, 5)
    np.testing.assert_allclose(cart[1][:3], [[0.937, -0.214, 0.277, 0.811], [0.277, 0.937, -0.214, 0],
                                             [-0.214, 0.277, 0.937, 1.651]], atol=5e-4)
    assert len(screw) == len(cart) == 4
    np.testing.assert_allclose(screw[-1], XEND, atol=1e-12)
    Mlist, Glist, Slist = mr._three_link()
    tau = mr.ComputedTorque([0.1, 0.1, 0.1], [0.1, 0.2, 0.3], [0.2, 0.2, 0.2], [0, 0, -9.8], Mlist, Glist, Slist,
                            [1.0, 1.0, 1.0], [2, 1.2, 2], [0.1, 0.1, 0.1], 1.3, 1.2, 1.1)
    np.testing.assert_allclose(tau, [133.00525246, -29.94223324, -3.03276856], atol=1e-8)


@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_trajectories_match_the_book_on_random_inputs(seed):
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=7), rng.normal(size=7)
    X0 = mr.MatrixExp6(mr.VecTose3(rng.normal(size=6)))
    X1 = mr.MatrixExp6(mr.VecTose3(rng.normal(size=6) * 0.8))
    Tf, N = rng.uniform(0.5, 5.0), int(rng.integers(2, 30))
    for t in rng.uniform(0, Tf, size=5):
        assert mr.CubicTimeScaling(Tf, t) == pytest.approx(book.CubicTimeScaling(Tf, t), abs=1e-14)
        assert mr.QuinticTimeScaling(Tf, t) == pytest.approx(book.QuinticTimeScaling(Tf, t), abs=1e-14)
    for method in (3, 5):
        np.testing.assert_allclose(mr.JointTrajectory(a, b, Tf, N, method), book.JointTrajectory(a, b, Tf, N, method),
                                   atol=1e-12)
        for ours, theirs in [(mr.ScrewTrajectory(X0, X1, Tf, N, method), book.ScrewTrajectory(X0, X1, Tf, N, method)),
                             (mr.CartesianTrajectory(X0, X1, Tf, N, method),
                              book.CartesianTrajectory(X0, X1, Tf, N, method))]:
            assert isinstance(ours, list) and len(ours) == N
            np.testing.assert_allclose(np.array(ours), np.array(theirs), atol=1e-9)


def test_fewer_than_two_points_and_unknown_methods_are_clear_errors():
    for N in (0, 1, 1.5, "abc"):
        with pytest.raises(screwkit.ScrewkitError, match="N: expected a (real )?number"):
            mr.JointTrajectory([0.0], [1.0], 1.0, N, 3)
    # as the book: N is truncated (int(N)), and a method other than 3 is quintic (with a warning)
    np.testing.assert_array_equal(mr.JointTrajectory([0.0], [1.0], 1.0, 2.5, 3), [[0.0], [1.0]])
    with pytest.warns(screwkit.ScrewkitWarning, match="method 4 is neither 3"):
        Xs = mr.ScrewTrajectory(XSTART, XEND, 1.0, 5, 4)
    for ours, theirs in zip(Xs, book.ScrewTrajectory(XSTART, XEND, 1.0, 5, 4), strict=True):
        np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-14)
    with pytest.raises(ZeroDivisionError):
        book.JointTrajectory(np.zeros(1), np.ones(1), 1.0, 1, 3)  # the book divides by zero


@pytest.mark.parametrize("angle", [np.pi, np.pi - 1e-7])
def test_near_pi_rotations_end_at_the_right_pose(angle):
    X1 = XSTART @ mr.MatrixExp6(mr.VecTose3([0.0, angle, 0.0, 0.3, 0.0, 0.2]))
    for f in (mr.ScrewTrajectory, mr.CartesianTrajectory):
        np.testing.assert_allclose(f(XSTART, X1, 1.0, 5, 5)[-1], X1, atol=1e-9)
    if angle != np.pi:
        # The book's logarithm misses rotations within 1e-6 of π: its last pose is not X_end.
        theirs = book.ScrewTrajectory(XSTART, X1, 1.0, 5, 5)[-1]
        assert not np.allclose(theirs, X1, atol=1e-3)


def reference(rows, dt, thetaend, thetastart):
    traj = book.JointTrajectory(thetastart, thetaend, rows * dt, rows, 5)
    d = np.zeros_like(traj)
    dd = np.zeros_like(traj)
    d[1:] = np.diff(traj, axis=0) / dt
    dd[1:] = np.diff(d, axis=0) / dt
    return traj, d, dd


def test_simulate_control_matches_the_book(monkeypatch):
    # One seed: the book's own run costs seconds (it plots).
    seed = 0
    import matplotlib.pyplot as plt

    monkeypatch.setattr(plt, "show", lambda *a, **k: None)
    rng = np.random.default_rng(seed)
    Mlist, Glist, Slist = mr._three_link()
    Mtilde = Mlist.copy()
    Mtilde[1:, :3, 3] += rng.normal(scale=0.02, size=(3, 3))
    Gtilde = Glist * rng.uniform(0.8, 1.2)
    rows, dt = 40, 0.01
    q0 = rng.normal(size=3) * 0.3
    qd, dqd, ddqd = reference(rows, dt, q0 + rng.normal(size=3), q0)
    args = (q0, np.zeros(3), [0, 0, -9.8], np.zeros((rows, 6)), Mlist, Glist, Slist, qd, dqd, ddqd,
            [0.8, 0.2, -8.8], Mtilde, Gtilde, 20, 10, 18, dt, 4)
    taus, thetas = mr.SimulateControl(*args)
    book_taus, book_thetas = book.SimulateControl(*args)
    np.testing.assert_allclose(thetas, book_thetas, atol=1e-9)
    np.testing.assert_allclose(taus, book_taus, atol=1e-7 * np.abs(book_taus).max())
    c = mr.ComputedTorque(q0, np.zeros(3), np.full(3, 0.1), [0, 0, -9.8], Mtilde, Gtilde, Slist, qd[3], dqd[3],
                          ddqd[3], 20, 10, 18)
    np.testing.assert_allclose(c, book.ComputedTorque(q0, np.zeros(3), np.full(3, 0.1), [0, 0, -9.8], Mtilde,
                                                      Gtilde, Slist, qd[3], dqd[3], ddqd[3], 20, 10, 18), atol=1e-9)


def test_simulate_control_opens_no_plot_window(monkeypatch):
    import matplotlib.pyplot as plt

    def refuse(*a, **k):
        raise AssertionError("SimulateControl must not plot")

    monkeypatch.setattr(plt, "show", refuse)
    Mlist, Glist, Slist = mr._three_link()
    ref = np.full((5, 3), 0.1)
    taus, thetas = mr.SimulateControl([0.1] * 3, [0] * 3, [0, 0, -9.8], 0, Mlist, Glist, Slist, ref, 0 * ref, 0 * ref,
                                      [0, 0, -9.8], Mlist, Glist, 20, 10, 18, 0.01, 10)
    assert taus.shape == thetas.shape == (5, 3)
