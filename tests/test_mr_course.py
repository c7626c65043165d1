"""The numbers the book and the course print, pasted in: `screwkit.mr` side by side with `modern_robotics`.

The book's docstrings and the course's capstone pages print matrices with three to eight decimals, so
most of them are not rotations to 1e-6. The book library computes its formulas on them; `screwkit.mr`
gives the same numbers (to 1e-9 relative or better) and warns once per call site with
`screwkit.NotARotationWarning`. The capstone (`screwkit.mobile.capstone`) takes the course's inputs
as printed and reproduces the values the course publishes for its Milestones 1-3.
"""

from __future__ import annotations

import subprocess
import sys
import warnings

import modern_robotics as book
import numpy as np
import pytest
import screwkit
from screwkit import mr
from screwkit.mobile import capstone


def same(ours, theirs, rtol=1e-9):
    """Equal to rtol relative to the size of the book's answer (entries that are 0 in one and
    1e-17 in the other count as equal)."""
    if isinstance(theirs, tuple):
        assert isinstance(ours, tuple) and len(ours) == len(theirs)
        for a, b in zip(ours, theirs, strict=True):
            same(a, b, rtol)
        return
    if isinstance(theirs, (bool, np.bool_)):
        assert ours == theirs
        return
    theirs = np.asarray(theirs, dtype=float)
    ours = np.asarray(ours, dtype=float)
    assert ours.shape == theirs.shape
    scale = max(float(np.abs(theirs).max(initial=0.0)), 1e-300)
    assert float(np.abs(ours - theirs).max(initial=0.0)) <= rtol * scale, (ours, theirs)


def warns(function=None):
    """Expects NotARotationWarning (from `function` when named: the only warning raised then)."""
    if function is None:
        return pytest.warns(screwkit.NotARotationWarning)
    return pytest.warns(screwkit.NotARotationWarning, match=rf"screwkit\.mr\.{function}:")


# ---------------------------------------------------------------- the book's printed matrices

# DistanceToSO3's and DistanceToSE3's example inputs (far from the groups on purpose).
BOOK_NOT_SO3 = np.array([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]])
BOOK_NOT_SE3 = np.array([[1.0, 0.0, 0.0, 1.2], [0.0, 0.1, -0.95, 1.5], [0.0, 1.0, 0.1, -0.9],
                         [0.0, 0.0, 0.1, 0.98]])
# ProjectToSO3's and ProjectToSE3's example inputs: rotations printed with 3 decimals.
BOOK_PRINTED_R = np.array([[0.675, 0.150, 0.720], [0.370, 0.771, -0.511], [-0.630, 0.619, 0.472]])
BOOK_PRINTED_T = np.array([[0.675, 0.150, 0.720, 1.2], [0.370, 0.771, -0.511, 5.4],
                           [-0.630, 0.619, 0.472, 3.6], [0.003, 0.002, 0.010, 0.9]])
# CartesianTrajectory's and ScrewTrajectory's example outputs, as printed (3 decimals).
BOOK_CARTESIAN_1 = np.array([[0.937, -0.214, 0.277, 0.811], [0.277, 0.937, -0.214, 0.0],
                             [-0.214, 0.277, 0.937, 1.651], [0.0, 0.0, 0.0, 1.0]])
BOOK_SCREW_1 = np.array([[0.904, -0.25, 0.346, 0.441], [0.346, 0.904, -0.25, 0.529],
                         [-0.25, 0.346, 0.904, 1.601], [0.0, 0.0, 0.0, 1.0]])
# MatrixExp3's example output, as printed (8 decimals): a rotation to about 1e-8.
BOOK_EXP3_OUTPUT = np.array([[-0.69492056, 0.71352099, 0.08929286], [-0.19200697, -0.30378504, 0.93319235],
                             [0.69297817, 0.6313497, 0.34810748]])

ROTATIONS = {"not SO(3)": BOOK_NOT_SO3, "printed 3 decimals": BOOK_PRINTED_R,
             "Cartesian[1] printed": BOOK_CARTESIAN_1[:3, :3], "screw[1] printed": BOOK_SCREW_1[:3, :3]}
TRANSFORMS = {"not SE(3)": BOOK_NOT_SE3, "printed 3 decimals": BOOK_PRINTED_T,
              "Cartesian[1] printed": BOOK_CARTESIAN_1, "screw[1] printed": BOOK_SCREW_1}


@pytest.mark.parametrize("R", ROTATIONS.values(), ids=ROTATIONS.keys())
@pytest.mark.parametrize("name", ["RotInv", "MatrixLog3"])
def test_the_books_printed_rotations(name, R):
    with warns(name):
        ours = getattr(mr, name)(R)
    same(ours, getattr(book, name)(R))


@pytest.mark.parametrize("T", TRANSFORMS.values(), ids=TRANSFORMS.keys())
@pytest.mark.parametrize("name", ["TransInv", "Adjoint", "MatrixLog6", "TransToRp"])
def test_the_books_printed_transforms(name, T):
    with warns(name):
        ours = getattr(mr, name)(T)
    same(ours, getattr(book, name)(T))


@pytest.mark.parametrize("R", ROTATIONS.values(), ids=ROTATIONS.keys())
def test_rp_to_trans_of_printed_rotations(R):
    with warns("RpToTrans"):
        ours = mr.RpToTrans(R, [1.0, 2.0, 5.0])
    same(ours, book.RpToTrans(R, [1.0, 2.0, 5.0]))


def test_a_rotation_printed_with_8_decimals_gives_the_books_numbers_without_a_warning():
    # ‖RᵀR − I‖ ≈ 1e-8: a rotation to screwkit.mr's 1e-6, so no warning, and the book's numbers
    # (its formula: the core's logarithm would differ by ~1e-8 here, a matrix that is no rotation)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        same(mr.MatrixLog3(BOOK_EXP3_OUTPUT), book.MatrixLog3(BOOK_EXP3_OUTPUT), rtol=1e-12)
        same(mr.RotInv(BOOK_EXP3_OUTPUT), book.RotInv(BOOK_EXP3_OUTPUT), rtol=1e-15)
        T = book.RpToTrans(BOOK_EXP3_OUTPUT, [1.0, -2.0, 0.5])
        same(mr.MatrixLog6(T), book.MatrixLog6(T), rtol=1e-12)
        # ... and the exponential of the logarithm comes back to the printed matrix
        same(mr.MatrixExp3(mr.MatrixLog3(BOOK_EXP3_OUTPUT)), BOOK_EXP3_OUTPUT, rtol=1e-7)


def test_the_books_project_examples_and_the_tie_at_minus_identity():
    same(mr.ProjectToSO3(BOOK_PRINTED_R), book.ProjectToSO3(BOOK_PRINTED_R), rtol=1e-12)
    same(mr.ProjectToSE3(BOOK_PRINTED_T), book.ProjectToSE3(BOOK_PRINTED_T), rtol=1e-12)
    # −I: every rotation by π is equally near; the book picks diag(−1, −1, 1), and so do we
    assert np.array_equal(mr.ProjectToSO3(-np.eye(3)), np.diag([-1.0, -1.0, 1.0]))
    assert np.array_equal(book.ProjectToSO3(-np.eye(3)), np.diag([-1.0, -1.0, 1.0]))
    T = -np.eye(4)
    T[3, 3], T[:3, 3] = 1.0, [0.1, 0.2, 0.3]
    same(mr.ProjectToSE3(T), book.ProjectToSE3(T), rtol=1e-15)


def test_non_skew_matrices_get_the_books_exponential_and_vector():
    A = np.array([[0.001, -3.0, 2.0], [3.0, 0.0, -1.0], [-2.0, 1.002, 0.0]])  # printed, not skew
    for name in ("MatrixExp3", "so3ToVec"):
        with warns(name):
            same(getattr(mr, name)(A), getattr(book, name)(A))
    B = np.r_[np.c_[A, [1.0, 2.0, 3.0]], [[0.0, 0.0, 0.0, 0.0]]]
    for name in ("MatrixExp6", "se3ToVec"):
        with warns(name):
            same(getattr(mr, name)(B), getattr(book, name)(B))


def test_fk_ik_and_trajectories_with_printed_poses():
    # The book's FKinBody/IKinBody robot (3 joints), targets printed with 3 decimals.
    M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1.0]])
    Blist = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]]).T
    Slist = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]).T
    M_printed = M.copy()
    M_printed[:3, :3] = book.MatrixExp3(book.VecToso3([0.0, 0.0, 0.3])).round(3) @ M[:3, :3]
    with warns("FKinBody"):
        same(mr.FKinBody(M_printed, Blist, [1.0, 2.0, 3.0]), book.FKinBody(M_printed, Blist, [1.0, 2.0, 3.0]))
    with warns("FKinSpace"):
        same(mr.FKinSpace(M_printed, Slist, [1.0, 2.0, 3.0]), book.FKinSpace(M_printed, Slist, [1.0, 2.0, 3.0]))
    T = book.FKinBody(M, Blist, [1.4, 2.7, 2.9]).round(3)
    with warns("IKinBody"):
        same(mr.IKinBody(Blist, M, T, [1.5, 2.5, 3], 0.01, 0.001),
             book.IKinBody(Blist, M, T, [1.5, 2.5, 3], 0.01, 0.001))
    with warns("IKinSpace"):
        same(mr.IKinSpace(Slist, M, T, [1.5, 2.5, 3], 0.01, 0.001),
             book.IKinSpace(Slist, M, T, [1.5, 2.5, 3], 0.01, 0.001))
    for name in ("ScrewTrajectory", "CartesianTrajectory"):
        with warns(name):
            ours = getattr(mr, name)(BOOK_SCREW_1, BOOK_CARTESIAN_1, 5, 4, 3)
        for a, b in zip(ours, getattr(book, name)(BOOK_SCREW_1, BOOK_CARTESIAN_1, 5, 4, 3), strict=True):
            same(a, b)


def test_random_printed_rotations_and_transforms_give_the_books_numbers():
    """300 random poses printed with 2, 3, 4 and 8 decimals, through every function that takes one."""
    rng = np.random.default_rng(23)
    for decimals in (2, 3, 4, 8):
        for _ in range(75):
            w = rng.normal(size=3)
            w *= rng.uniform(0.05, 3.0) / np.linalg.norm(w)
            R = book.MatrixExp3(book.VecToso3(w)).round(decimals)
            T = book.RpToTrans(R, rng.normal(size=3).round(decimals))
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", screwkit.NotARotationWarning)
                for name in ("RotInv", "MatrixLog3"):
                    same(getattr(mr, name)(R), getattr(book, name)(R))
                for name in ("TransInv", "Adjoint", "MatrixLog6", "TransToRp"):
                    same(getattr(mr, name)(T), getattr(book, name)(T))


# ---------------------------------------------------------------- the warning, and what is refused


def test_the_warning_is_a_user_warning_shown_once_per_call_site():
    assert issubclass(screwkit.NotARotationWarning, UserWarning)
    assert issubclass(screwkit.NotARotationWarning, screwkit.ScrewkitWarning)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        for _ in range(3):
            mr.TransInv(BOOK_PRINTED_T)  # one call site: one warning
        mr.TransInv(BOOK_PRINTED_T)  # another line: another
    assert [w.category for w in caught] == [screwkit.NotARotationWarning] * 2
    assert all(w.filename == __file__ for w in caught)  # the user's line, not screwkit's
    assert "so3.project" in str(caught[0].message) or "se3.project" in str(caught[0].message)


def test_the_modern_api_stays_strict():
    with pytest.raises(screwkit.NotARotationError, match="so3.project"):
        screwkit.so3.log(BOOK_PRINTED_R)
    with pytest.raises(screwkit.ScrewkitError, match="project"):
        screwkit.se3.inverse(BOOK_CARTESIAN_1)
    with pytest.raises(screwkit.ScrewkitError, match="last row"):
        screwkit.se3.inverse(BOOK_PRINTED_T)


def test_where_the_book_crashes_screwkit_says_what_is_wrong():
    with pytest.raises(ZeroDivisionError):
        book.JointTrajectory([0.0], [1.0], 1.0, 1, 3)
    with pytest.raises(screwkit.ScrewkitError, match="N: expected a number of points ≥ 2"):
        mr.JointTrajectory([0.0], [1.0], 1.0, 1, 3)
    # Ftipmat: the book's docstrings say to pass 0 for no tip forces, and its code then fails
    Mlist, Glist, Slist = mr._three_link()
    q = np.zeros((2, 3))
    with pytest.raises(IndexError):
        book.InverseDynamicsTrajectory(q, q, q, [0, 0, -9.8], 0, Mlist, Glist, Slist)
    same(mr.InverseDynamicsTrajectory(q, q, q, [0, 0, -9.8], 0, Mlist, Glist, Slist),
         book.InverseDynamicsTrajectory(q, q, q, [0, 0, -9.8], np.zeros((2, 6)), Mlist, Glist, Slist))
    with pytest.raises(IndexError):
        book.InverseDynamicsTrajectory(q, q, q, [0, 0, -9.8], 1, Mlist, Glist, Slist)
    with pytest.raises(screwkit.ShapeError, match=r"Ftipmat: expected shape \(N, 6\), or 0"):
        mr.InverseDynamicsTrajectory(q, q, q, [0, 0, -9.8], 1, Mlist, Glist, Slist)
    # −I as a rotation: the book's logarithm divides 0 by 0
    with warns("MatrixLog3"), pytest.raises(screwkit.NotARotationError, match="NaN"):
        mr.MatrixLog3(-np.eye(3))


# ---------------------------------------------------------------- the capstone, as the course states it

# Milestone 3's test (the course's wiki page "Mobile Manipulation Capstone"): the 8 numbers
# (φ, x, y, θ1…θ5), X_d, X_d,next, X as printed (3 decimals), Ki = 0, Δt = 0.01.
M3_CONFIG = [0, 0, 0, 0, 0, 0.2, -1.6, 0]
M3_XD = np.array([[0, 0, 1, 0.5], [0, 1, 0, 0], [-1, 0, 0, 0.5], [0, 0, 0, 1]])
M3_XD_NEXT = np.array([[0, 0, 1, 0.6], [0, 1, 0, 0], [-1, 0, 0, 0.3], [0, 0, 0, 1]])
M3_X = np.array([[0.170, 0, 0.985, 0.387], [0, 1, 0, 0], [-0.985, 0, 0.170, 0.570], [0, 0, 0, 1]])
# What the course publishes for Kp = 0 and for Kp = I.
M3_PUBLISHED = {
    0.0: ([0, 0, 0, 21.409, 0, 6.455], [157.2, 157.2, 157.2, 157.2, 0, -652.9, 1398.6, -745.7, 0]),
    1.0: ([0, 0.171, 0, 21.488, 0, 6.562], [157.5, 157.5, 157.5, 157.5, 0, -654.3, 1400.9, -746.8, 0]),
}
M3_X_ERR = [0, 0.171, 0, 0.080, 0, 0.107]
M3_VD = [0, 0, 0, 20, 0, 10]
M3_AD_VD = [0, 0, 0, 21.409, 0, 6.455]
# The youBot as the course gives it: T_b0, M_0e, B_i, r, l, w.
T_B0 = np.array([[1, 0, 0, 0.1662], [0, 1, 0, 0], [0, 0, 1, 0.0026], [0, 0, 0, 1]])
M_0E = np.array([[1, 0, 0, 0.033], [0, 1, 0, 0], [0, 0, 1, 0.6546], [0, 0, 0, 1]])
B_LIST = np.array([[0, 0, 1, 0, 0.033, 0], [0, -1, 0, -0.5076, 0, 0], [0, -1, 0, -0.3526, 0, 0],
                   [0, -1, 0, -0.2176, 0, 0], [0, 0, 1, 0, 0, 0]]).T
R_WHEEL, L_HALF, W_HALF = 0.0475, 0.235, 0.15


def course_feedback(lib, config, X, Kp):
    """The course's FeedbackControl written with a book-library module `lib` (its Milestone 3 page)."""
    Vd = lib.se3ToVec(lib.MatrixLog6(lib.TransInv(M3_XD) @ M3_XD_NEXT)) / 0.01
    X_err = lib.se3ToVec(lib.MatrixLog6(lib.TransInv(X) @ M3_XD))
    ad_vd = lib.Adjoint(lib.TransInv(X) @ M3_XD) @ Vd
    V = ad_vd + Kp * X_err
    k = 1.0 / (L_HALF + W_HALF)
    F = R_WHEEL / 4 * np.array([[-k, k, k, -k], [1, 1, 1, 1], [-1, 1, -1, 1]])
    F6 = np.r_[np.zeros((2, 4)), F, np.zeros((1, 4))]
    theta = np.asarray(config[3:8], dtype=float)
    T0e = lib.FKinBody(M_0E, B_LIST, theta)
    Je = np.c_[lib.Adjoint(lib.TransInv(T0e) @ lib.TransInv(T_B0)) @ F6, lib.JacobianBody(B_LIST, theta)]
    return Vd, ad_vd, V, X_err, np.linalg.pinv(Je) @ V


@pytest.mark.parametrize("Kp", [0.0, 1.0], ids=["Kp=0", "Kp=I"])
def test_milestone_3_the_course_computation_side_by_side(Kp):
    """The course's computation on the printed X, with the book library and with screwkit.mr: the
    same numbers, and screwkit.mr warns that X is not a transformation."""
    theirs = course_feedback(book, M3_CONFIG, M3_X, Kp)
    with warns() as caught:
        ours = course_feedback(mr, M3_CONFIG, M3_X, Kp)
    assert {str(w.message).split(":")[0] for w in caught} == {
        "screwkit.mr.TransInv", "screwkit.mr.MatrixLog6", "screwkit.mr.Adjoint"}
    for a, b in zip(ours, theirs, strict=True):
        same(a, b)
    # the published V_d and X_err come out (the printed X carries 3 decimals)
    np.testing.assert_allclose(ours[0], M3_VD, atol=1e-9)
    np.testing.assert_allclose(ours[3], M3_X_ERR, atol=1e-3)


@pytest.mark.parametrize("Kp", [0.0, 1.0], ids=["Kp=0", "Kp=I"])
def test_milestone_3_as_the_course_states_it(Kp):
    """capstone.feedback_control with the course's 8 numbers and the printed X (replaced by the
    nearest transformation, with a warning) gives the published V and speeds.

    The course computed its numbers from the exact X (the end effector at that configuration);
    printed with 3 decimals, X moves V by up to 2.5e-3 (so V is checked to 3e-3, and the speeds,
    published with one decimal, to 0.06). The book's formula on the printed X as it is, above,
    lands 9e-3 from the published 21.409; the nearest transformation 4e-4."""
    V_published, speeds_published = M3_PUBLISHED[Kp]
    with pytest.warns(screwkit.NotARotationWarning, match="X is not a rigid transformation"):
        c = capstone.feedback_control(M3_CONFIG, M3_X, M3_XD, M3_XD_NEXT, Kp * np.eye(6), np.zeros((6, 6)), 0.01)
    np.testing.assert_allclose(c.V, V_published, atol=3e-3)
    np.testing.assert_allclose(c.X_err, M3_X_ERR, atol=1e-3)
    np.testing.assert_allclose(c.speeds, speeds_published, atol=0.06)
    # With the exact X, the published numbers to their last digit, and the course's own
    # computation (book library, exact X) to 1e-9.
    exact = np.r_[M3_CONFIG, np.zeros(4)]
    X = screwkit.mobile.youbot().end_effector(exact[:3], exact[3:8])
    assert np.abs(X - M3_X).max() < 5e-4  # what the course printed
    c = capstone.feedback_control(M3_CONFIG, X, M3_XD, M3_XD_NEXT, Kp, 0.0, 0.01)
    np.testing.assert_allclose(c.V, V_published, atol=5e-4)
    np.testing.assert_allclose(c.speeds, speeds_published, atol=0.05)
    _, ad_vd, V, X_err, speeds = course_feedback(book, M3_CONFIG, X, Kp)
    np.testing.assert_allclose(ad_vd, M3_AD_VD, atol=5e-4)
    same(c.V, V)
    same(c.X_err, X_err)
    same(c.speeds, speeds, rtol=1e-8)
    # the 12-number configuration gives the same (the wheel angles do not enter J_e)
    c12 = capstone.feedback_control(np.r_[M3_CONFIG, 1.0, 2.0, 3.0, 4.0], X, M3_XD, M3_XD_NEXT, Kp, 0.0, 0.01)
    np.testing.assert_array_equal(c12.speeds, c.speeds)


def test_milestone_1_the_courses_three_tests_and_the_chassis_by_the_book():
    """NextState from the zero configuration for 1 s (100 steps of 0.01 s): x = 0.475 m, then
    y = 0.475 m, then φ = 1.234 rad, as the course states; and the chassis as the course's
    odometry writes it with the book library's MatrixExp6 (T_bb' = exp([V_b6]))."""
    k = 1.0 / (L_HALF + W_HALF)
    F = R_WHEEL / 4 * np.array([[-k, k, k, -k], [1, 1, 1, 1], [-1, 1, -1, 1]])
    cases = [([10, 10, 10, 10], [0.0, 0.475, 0.0]), ([-10, 10, -10, 10], [0.0, 0.0, 0.475]),
             ([-10, 10, 10, -10], [1.234, 0.0, 0.0])]
    for u, published in cases:
        config = np.zeros(12)
        for _ in range(100):
            config = capstone.next_state(config, [*u, 0, 0, 0, 0, 0], 0.01, 20.0)
        np.testing.assert_allclose(config[:3], published, atol=5e-4)
        np.testing.assert_allclose(config[8:], 0.01 * 100 * np.array(u, dtype=float), rtol=1e-12)
        Vb = F @ (np.array(u, dtype=float) * 0.01)
        Vb6 = np.r_[0.0, 0.0, Vb, 0.0]
        chassis = {}
        for name, lib in (("book", book), ("mr", mr)):
            T = np.eye(4)
            for _ in range(100):
                T = T @ lib.MatrixExp6(lib.VecTose3(Vb6))
            chassis[name] = np.array([np.arctan2(T[1, 0], T[0, 0]), T[0, 3], T[1, 3]])
        same(chassis["mr"], chassis["book"], rtol=1e-12)
        np.testing.assert_allclose(config[:3], chassis["book"], atol=1e-12)


# The course's Milestone 2 inputs: T_se,initial, the cube at (1, 0, 0) and at (0, −1, −π/2), and
# a grasp with the gripper tilted 3π/4 about the cube's y, as a student prints them (3 decimals).
M2_TSE_INITIAL = np.array([[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0.5], [0, 0, 0, 1]])
M2_TSC_INITIAL = np.array([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0.025], [0, 0, 0, 1]])
M2_TSC_FINAL = np.array([[0, 1, 0, 0], [-1, 0, 0, -1], [0, 0, 1, 0.025], [0, 0, 0, 1]])
M2_TCE_GRASP = np.array([[-0.707, 0, 0.707, 0], [0, 1, 0, 0], [-0.707, 0, -0.707, 0], [0, 0, 0, 1]])
M2_TCE_STANDOFF = np.array([[-0.707, 0, 0.707, 0], [0, 1, 0, 0], [-0.707, 0, -0.707, 0.1], [0, 0, 0, 1]])


def test_milestone_2_takes_the_printed_grasp_and_its_segments_match_the_book():
    with pytest.warns(screwkit.NotARotationWarning) as caught:
        rows = capstone.trajectory_generator(M2_TSE_INITIAL, M2_TSC_INITIAL, M2_TSC_FINAL, M2_TCE_GRASP,
                                             M2_TCE_STANDOFF, 1)
    assert [str(w.message).split(":")[1].split(" is")[0].strip() for w in caught] == ["Tce_grasp", "Tce_standoff"]
    assert rows.shape[1] == 13
    first = np.eye(4)
    first[:3, :3], first[:3, 3] = rows[0, :9].reshape(3, 3), rows[0, 9:12]
    np.testing.assert_allclose(first, M2_TSE_INITIAL, atol=1e-12)
    assert rows[0, 12] == 0 and rows[-1, 12] == 0 and rows[:, 12].max() == 1
    # the reference passes through the standoff and the grasp above and at the cube (the nearest
    # transformations to the printed ones, 3e-4 away)
    poses = np.array([np.r_[np.c_[r[:9].reshape(3, 3), r[9:12]], [[0, 0, 0, 1]]] for r in rows])
    for target in (M2_TSC_INITIAL @ M2_TCE_STANDOFF, M2_TSC_INITIAL @ M2_TCE_GRASP,
                   M2_TSC_FINAL @ M2_TCE_GRASP):
        assert np.abs(poses - target).max(axis=(1, 2)).min() < 1e-3
    # the first segment as the course's TrajectoryGenerator writes it, with the book library and with
    # screwkit.mr on the printed matrices: the same poses
    # (except the first few poses, which turn by less than 1e-6 rad: the book rounds those
    # rotations to none, a difference test_mr_defects.py shows)
    start, goal = M2_TSE_INITIAL, M2_TSC_INITIAL @ M2_TCE_STANDOFF
    with warns("ScrewTrajectory"):
        ours = mr.ScrewTrajectory(start, goal, 5.0, 501, 5)
    angle = np.linalg.norm(book.so3ToVec(book.MatrixLog6(book.TransInv(start) @ goal)[:3, :3]))
    s = np.array([book.QuinticTimeScaling(5.0, 0.01 * i) for i in range(501)])
    theirs = book.ScrewTrajectory(start, goal, 5.0, 501, 5)
    for a, b, si in zip(ours, theirs, s, strict=True):
        if si * angle >= 1e-6:
            same(a, b)
        else:
            assert np.abs(a - b).max() <= si * angle
    assert np.sum(s * angle < 1e-6) < 10


def test_import_screwkit_then_the_capstone_loads_on_first_use():
    code = ("import screwkit, sys; assert 'screwkit.mobile.capstone' not in sys.modules; "
            "c = screwkit.mobile.capstone; assert c.feedback_control; m = screwkit.mr; assert m.TransInv; "
            "print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "ok"
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        _ = screwkit.mobile.nothing  # type: ignore[attr-defined]


# ---------------------------------------------------------------- dynamics with printed link frames


def printed_three_link():
    """The book's 3-link robot with M_12 turned by 0.3 rad about x and printed with 3 decimals."""
    Mlist, Glist, Slist = (np.array(x, dtype=float) for x in mr._three_link())
    Mlist[1, :3, :3] = (book.MatrixExp3(book.VecToso3([0.3, 0.0, 0.0])) @ Mlist[1, :3, :3]).round(3)
    return Mlist, Glist, Slist


def test_the_dynamics_functions_with_printed_link_frames():
    lists = printed_three_link()
    q, dq, ddq, g, F = [0.1, 0.1, 0.1], [0.1, 0.2, 0.3], [2, 1.5, 1], [0, 0, -9.8], [1, 1, 1, 1, 1, 1]
    calls = {
        "InverseDynamics": (q, dq, ddq, g, F, *lists),
        "MassMatrix": (q, *lists),
        "VelQuadraticForces": (q, dq, *lists),
        "GravityForces": (q, g, *lists),
        "EndEffectorForces": (q, F, *lists),
        "ForwardDynamics": (q, dq, [0.5, 0.6, 0.7], g, F, *lists),
        "InverseDynamicsTrajectory": (np.tile(q, (3, 1)), np.tile(dq, (3, 1)), np.tile(ddq, (3, 1)), g,
                                      np.ones((3, 6)), *lists),
        "ForwardDynamicsTrajectory": (q, dq, np.full((4, 3), 0.5), g, np.ones((4, 6)), *lists, 0.1, 4),
        "ComputedTorque": (q, dq, [0.2, 0.2, 0.2], g, *lists, [1.0, 1.0, 1.0], [2, 1.2, 2], [0.1, 0.1, 0.1], 1.3,
                           1.2, 1.1),
    }
    for name, args in calls.items():
        with warns(name):
            ours = getattr(mr, name)(*args)
        same(ours, getattr(book, name)(*args), rtol=1e-10)


def test_simulate_control_with_a_printed_model(monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.setattr(plt, "show", lambda: None)  # the book's plots; screwkit.mr draws none
    Mlist, Glist, Slist = mr._three_link()
    Mtilde, Gtilde, _ = printed_three_link()
    ref = np.tile([0.1, 0.2, 0.1], (6, 1))
    args = ([0.1, 0.1, 0.1], [0.0, 0.0, 0.0], [0, 0, -9.8], np.ones((6, 6)), Mlist, Glist, Slist, ref, 0 * ref,
            0 * ref, [0, 0, -9.81], Mtilde, Gtilde * 1.1, 20, 10, 18, 0.01, 5)
    with warns("SimulateControl"):
        ours = mr.SimulateControl(*args)
    same(ours, book.SimulateControl(*args), rtol=1e-9)
    plt.close("all")


def test_the_dynamics_functions_with_lists_that_are_no_inertias():
    """A negative mass, a non-symmetric G: the core refuses such a G as a spatial inertia; the
    book library computes with it, and so does screwkit.mr, with a ScrewkitWarning."""
    Mlist, Glist, Slist = (np.array(x, dtype=float) for x in mr._three_link())
    q, g = [0.1, 0.2, 0.3], [0, 0, -9.8]
    negative = Glist.copy()
    negative[0] = np.diag([0.01, 0.01, 0.006, -3.7, -3.7, -3.7])
    skewed = Glist.copy()
    skewed[1] = skewed[1] + 0.01 * np.triu(np.ones((6, 6)), 1)
    for G in (negative, skewed):
        with pytest.raises(screwkit.ModelError, match="inertia"):
            screwkit._core.robot_from_lists(Mlist, G, Slist)
        with pytest.warns(screwkit.ScrewkitWarning, match="InverseDynamics: a Glist entry is not a symmetric"):
            ours = mr.InverseDynamics(q, q, q, g, np.ones(6), Mlist, G, Slist)
        same(ours, book.InverseDynamics(q, q, q, g, np.ones(6), Mlist, G, Slist), rtol=1e-10)
        with pytest.warns(screwkit.ScrewkitWarning):
            same(mr.MassMatrix(q, Mlist, G, Slist), book.MassMatrix(q, Mlist, G, Slist), rtol=1e-10)


def test_matrices_a_hair_off_their_group_give_the_books_numbers_without_a_warning():
    """Off by 1e-9 (printed with 9 decimals, or perturbed): no warning, and the book's numbers to
    1e-9, where the core's algorithms would differ by about 20 times the distance."""
    rng = np.random.default_rng(9)
    R = book.MatrixExp3(book.VecToso3([0.4, -1.1, 0.7]))
    T = book.RpToTrans(R, [0.3, -0.2, 0.5])
    A = book.VecToso3([0.4, -1.1, 0.7])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for _ in range(20):
            dR = R + 1e-9 * rng.normal(size=(3, 3))
            dT = book.RpToTrans(dR, T[:3, 3])
            dA = A + 1e-9 * rng.normal(size=(3, 3))
            for name, x in (("MatrixLog3", dR), ("RotInv", dR), ("MatrixLog6", dT), ("TransInv", dT),
                            ("Adjoint", dT), ("MatrixExp3", dA), ("so3ToVec", dA)):
                same(getattr(mr, name)(x), getattr(book, name)(x))
            dB = np.r_[np.c_[dA, [1.0, 2.0, 3.0]], np.zeros((1, 4))]
            for name in ("MatrixExp6", "se3ToVec"):
                same(getattr(mr, name)(dB), getattr(book, name)(dB))
