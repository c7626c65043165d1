"""Where `screwkit.mr` deliberately differs from `modern_robotics` 1.1.1, because the package is wrong.

Every reference value here is computed independently of both libraries: closed forms (Rodrigues,
book eq. 3.51 and 3.88), Taylor series where the closed form cancels, and identities. No number is
a recorded screwkit output. Each test also asserts what the package does instead, as measured
(see the comments), so that the difference is shown, not just claimed.
"""

import math
import warnings

import modern_robotics as mr
import numpy as np
import pytest
import screwkit
from helpers import rodrigues, skew
from screwkit import mr as smr

# Generic (non-coordinate) unit axes.
AXES = [np.array(a) / np.linalg.norm(a)
        for a in ([1.0, 2.0, 3.0], [-0.3, 0.8, 0.5], [0.6, -0.64, 0.48], [1.0, 1.0, 1.0])]
AXIS_IDS = ["123", "-.3.8.5", ".6-.64.48", "111"]
P = np.array([0.3, -0.2, 0.5])  # a generic position / linear part


# ---------------------------------------------------------------------------------------------
# independent closed forms
# ---------------------------------------------------------------------------------------------

def vee(m):
    """The vector of the antisymmetric part, (M - M^T)/2."""
    return 0.5 * np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])


def exp3(v):
    """exp([v]) of a 3-vector by the closed form."""
    theta = float(np.linalg.norm(v))
    return np.eye(3) if theta == 0.0 else rodrigues(v / theta, theta)


def g_matrix(axis, theta):
    """G(theta) = I theta + (1 - cos) [w] + (theta - sin) [w]^2 (book eq. 3.88); p = G(theta) v.

    theta - sin(theta) cancels for small theta: there its Taylor series is used (the first omitted
    term is below 1e-22 for theta < 1e-2)."""
    k = skew(axis)
    one_minus_cos = 2.0 * math.sin(theta / 2.0) ** 2
    if theta < 1e-2:
        t3 = theta ** 3
        theta_minus_sin = t3 / 6.0 - t3 * theta ** 2 / 120.0 + t3 * theta ** 4 / 5040.0
    else:
        theta_minus_sin = theta - math.sin(theta)
    return theta * np.eye(3) + one_minus_cos * k + theta_minus_sin * (k @ k)


def exp6(axis, theta, v):
    """exp([S] theta) for S = (axis, v), |axis| = 1, by the closed form (book eq. 3.88)."""
    t = np.eye(4)
    t[:3, :3] = rodrigues(axis, theta)
    t[:3, 3] = g_matrix(axis, theta) @ v
    return t


def exp6_of_coords(xi):
    """exp of exponential coordinates xi = (omega theta, v theta), omega theta != 0."""
    theta = float(np.linalg.norm(xi[:3]))
    return exp6(xi[:3] / theta, theta, xi[3:] / theta)


def pkg(f, *args):
    """The package, with numpy's warnings about its 0/0 and arccos(<-1) silenced."""
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return f(*args)


def roundtrip_error3(log_mat, r):
    v = np.array([log_mat[2][1], log_mat[0][2], log_mat[1][0]], dtype=float)
    if not np.all(np.isfinite(v)):
        return math.inf
    return float(np.linalg.norm(exp3(v) - r))


def roundtrip_error6(log_mat, t):
    log_mat = np.asarray(log_mat, dtype=float)
    if not np.all(np.isfinite(log_mat)):
        return math.inf
    xi = np.r_[log_mat[2, 1], log_mat[0, 2], log_mat[1, 0], log_mat[:3, 3]]
    if np.linalg.norm(xi[:3]) == 0.0:  # the package's answer for some inputs at pi: no rotation at all
        e = np.eye(4)
        e[:3, 3] = xi[3:]
        return float(np.linalg.norm(e - t))
    return float(np.linalg.norm(exp6_of_coords(xi) - t))


# ---------------------------------------------------------------------------------------------
# 1. logarithms at and near pi
# ---------------------------------------------------------------------------------------------

# Measured on the package (1.1.1), over 2000 random axes each:
#  - pi - 1e-6 and pi - 1e-7: (tr R - 1)/2 is a hair above -1, arccos is ill-conditioned there and
#    theta/(2 sin theta) (R - R^T) amplifies the rounding: exp(log R) misses R by 2e-4 .. 4e-3
#    (1e-6) and 2e-3 .. 0.5 (1e-7).
#  - pi - 1e-8 and pi - 1e-9: (tr R - 1)/2 rounds to -1, the package takes its "theta = pi" branch
#    and returns angle exactly pi: error >= delta (1.4e-9 at least for 1e-9); and in ~40 % of
#    the axes its branch picks a sign that makes exp(log R) miss R by up to 2.8.
#  - exactly pi: for ~40 % of axes either (tr R - 1)/2 is a hair above -1 (the generic branch then
#    divides rounding noise by sin(theta) ~ 1e-8: garbage, or zero when R is exactly symmetric)
#    or the pi branch picks the wrong sign; MatrixLog6 then returns NaN (arccos of < -1) in ~30 %.
NEAR_PI = [1e-9, 1e-8, 1e-7, 1e-6]


@pytest.mark.parametrize("delta", [0.0] + NEAR_PI, ids=lambda d: f"pi-{d:g}")
@pytest.mark.parametrize("axis", AXES, ids=AXIS_IDS)
def test_log3_near_pi_is_exact(axis, delta):
    theta = math.pi - delta
    r = rodrigues(axis, theta)
    ours = smr.MatrixLog3(r)
    v = np.array([ours[2, 1], ours[0, 2], ours[1, 0]])
    assert np.abs(ours + ours.T).max() < 1e-14  # skew-symmetric
    assert roundtrip_error3(ours, r) < 1e-12
    assert abs(np.linalg.norm(v) - theta) < 1e-12
    if delta > 0.0:  # the sign of the axis is defined by the antisymmetric part of R
        assert np.linalg.norm(v - theta * axis) < 1e-12
    else:  # at pi, +axis and -axis are both logarithms
        assert min(np.linalg.norm(v - theta * axis), np.linalg.norm(v + theta * axis)) < 1e-12
    # ... also through screwkit's own exponential
    assert np.linalg.norm(smr.MatrixExp3(ours) - r) < 1e-12

    if delta > 0.0:
        # the package is measurably worse: off by at least the distance to pi (see above)
        err_pkg = roundtrip_error3(pkg(mr.MatrixLog3, r), r)
        assert err_pkg > 1e-10
        assert err_pkg > 1e3 * roundtrip_error3(ours, r)


@pytest.mark.parametrize("delta", [0.0] + NEAR_PI, ids=lambda d: f"pi-{d:g}")
@pytest.mark.parametrize("axis", AXES, ids=AXIS_IDS)
def test_log6_near_pi_is_exact(axis, delta):
    theta = math.pi - delta
    t = exp6(axis, theta, P)
    ours = smr.MatrixLog6(t)
    assert ours.shape == (4, 4) and np.all(ours[3] == 0.0)
    assert roundtrip_error6(ours, t) < 1e-12
    xi = np.r_[ours[2, 1], ours[0, 2], ours[1, 0], ours[:3, 3]]
    assert abs(np.linalg.norm(xi[:3]) - theta) < 1e-12
    if delta > 0.0:
        assert np.linalg.norm(xi - theta * np.r_[axis, P]) < 1e-12
    assert np.linalg.norm(smr.MatrixExp6(ours) - t) < 1e-12

    if delta > 0.0:
        err_pkg = roundtrip_error6(pkg(mr.MatrixLog6, t), t)
        assert err_pkg > 1e-10
        assert err_pkg > 1e3 * roundtrip_error6(ours, t)


def test_log_at_exactly_pi_over_many_axes():
    """Exactly pi (as exactly as floating point allows) about 200 seeded random axes."""
    rng = np.random.default_rng(31415)
    ours3, ours6, pkg3, pkg6 = [], [], [], []
    for _ in range(200):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        r = rodrigues(axis, math.pi)
        t = exp6(axis, math.pi, P)
        ours3.append(roundtrip_error3(smr.MatrixLog3(r), r))
        ours6.append(roundtrip_error6(smr.MatrixLog6(t), t))
        pkg3.append(roundtrip_error3(pkg(mr.MatrixLog3, r), r))
        pkg6.append(roundtrip_error6(pkg(mr.MatrixLog6, t), t))
    assert max(ours3) < 1e-12 and max(ours6) < 1e-12
    # the package fails (NaN, zero or a wrong sign: error > 1e-6) on a sizeable share of the axes
    # (measured on these 200 axes: 38 % for MatrixLog3, 69 % for MatrixLog6, of which 32 % NaN)
    assert np.mean(np.array(pkg3) > 1e-6) > 0.15
    assert np.mean(np.array(pkg6) > 1e-6) > 0.15
    assert any(math.isinf(e) for e in pkg6)  # NaN somewhere in the package's MatrixLog6


# ---------------------------------------------------------------------------------------------
# 2. rotations by less than 1e-6 rad
# ---------------------------------------------------------------------------------------------

TINY = [5e-7, 1e-7, 1e-9, 1e-12]


@pytest.mark.parametrize("theta", TINY)
def test_exp3_tiny_angle_first_order(theta):
    axis = AXES[0]
    r = smr.MatrixExp3(skew(theta * axis))
    # the antisymmetric part of exp([w] theta) is sin(theta) [w] exactly (eq. 3.51; [w]^2 is symmetric)
    assert np.linalg.norm(vee(r) - math.sin(theta) * axis) <= 1e-12 * theta
    assert np.linalg.norm(r - rodrigues(axis, theta)) < 2e-15
    assert abs(r[2, 1] - theta * axis[0]) <= 1e-6 * theta  # first order: R[2,1] ~ theta w_x
    # the package returns the identity below |omega theta| = 1e-6 (its NearZero)
    assert np.array_equal(mr.MatrixExp3(skew(theta * axis)), np.eye(3))


@pytest.mark.parametrize("theta", TINY[:3])
def test_exp6_tiny_angle_first_order(theta):
    axis = AXES[1]
    xi = np.r_[theta * axis, P]  # exponential coordinates (omega theta, v theta), |v theta| ~ 0.6
    se3mat = np.r_[np.c_[skew(xi[:3]), xi[3:]], np.zeros((1, 4))]
    ours = smr.MatrixExp6(se3mat)
    exact = exp6(axis, theta, P / theta)
    assert np.linalg.norm(vee(ours[:3, :3]) - math.sin(theta) * axis) <= 1e-12 * theta
    assert np.linalg.norm(ours - exact) < 1e-14
    # the package: R = I and p = v theta, missing p's first-order term (theta/2) w x (v theta)
    ref = mr.MatrixExp6(se3mat)
    assert np.array_equal(ref[:3, :3], np.eye(3)) and np.array_equal(ref[:3, 3], P)
    assert np.linalg.norm(ref - exact) > 0.4 * theta * np.linalg.norm(np.cross(axis, P))


@pytest.mark.parametrize("theta", [1e-8, 1e-9, 1e-12, 1e-15])
def test_log3_tiny_angle(theta):
    # (the package's MatrixLog3 is accurate down to ~1.5e-8: there (tr R - 1)/2 still differs
    # from 1; below, it rounds to 1 and the package returns zeros)
    axis = AXES[2]
    r = rodrigues(axis, theta)
    ours = smr.MatrixLog3(r)
    v = np.array([ours[2, 1], ours[0, 2], ours[1, 0]])
    assert np.linalg.norm(v - theta * axis) <= 1e-12 * theta
    assert np.array_equal(mr.MatrixLog3(r), np.zeros((3, 3)))


@pytest.mark.parametrize("theta", [1e-9, 1e-12])
def test_log6_tiny_angle(theta):
    axis = AXES[3]
    t = exp6(axis, theta, P / theta)  # exponential coordinates (theta w, P)
    ours = smr.MatrixLog6(t)
    xi = np.r_[ours[2, 1], ours[0, 2], ours[1, 0], ours[:3, 3]]
    assert np.linalg.norm(xi[:3] - theta * axis) <= 1e-12 * theta
    assert np.linalg.norm(xi[3:] - P) < 1e-14
    # the package: no rotation at all, and v theta = p (off by ~(theta/2) |w x P|)
    ref = mr.MatrixLog6(t)
    assert np.array_equal(ref[:3, :3], np.zeros((3, 3)))


# ---------------------------------------------------------------------------------------------
# 3. ProjectToSO3 of a matrix with det < 0
# ---------------------------------------------------------------------------------------------

def test_project_to_so3_negative_determinant():
    """The nearest rotation to M = Q1 diag(3, 2, -1) Q2 is Q1 Q2.

    Proof. With D = diag(1, 1, -1), M = (Q1 D) diag(3, 2, 1) Q2 is an SVD, U = Q1 D, V^T = Q2.
    For R in SO(3), ||M - R||_F^2 = ||M||^2 + 3 - 2 tr(R^T M), and tr(R^T M) = tr(Z Sigma) = sum
    sigma_i Z_ii with Z = V^T R^T U orthogonal, det Z = det(U) det(V) = -1. Over orthogonal Z with
    det -1 (diagonal entries in [-1, 1], and not all +1), sum sigma_i Z_ii <= sigma_1 + sigma_2 -
    sigma_3, with equality only at Z = D since sigma_2 = 2 > sigma_3 = 1. So R = U D V^T = Q1 Q2,
    unique, at distance ||diag(3, 2, -1) - I||_F = 3. The package instead flips the third column
    of U V^T, which is generally another, farther rotation (measured gap on 2000 random cases:
    6e-4 .. 1.1, median 0.68).
    """
    rng = np.random.default_rng(271828)
    gaps = []
    for _ in range(20):
        q1 = mr.MatrixExp3(mr.VecToso3(rng.uniform(-2.0, 2.0, 3)))
        q2 = mr.MatrixExp3(mr.VecToso3(rng.uniform(-2.0, 2.0, 3)))
        m = q1 @ np.diag([3.0, 2.0, -1.0]) @ q2
        ours = smr.ProjectToSO3(m)
        assert np.linalg.norm(ours - q1 @ q2) < 1e-12
        assert np.linalg.norm(ours.T @ ours - np.eye(3)) < 1e-12
        assert abs(np.linalg.det(ours) - 1.0) < 1e-12
        assert abs(np.linalg.norm(m - ours) - 3.0) < 1e-12
        ref = mr.ProjectToSO3(m)
        gaps.append(np.linalg.norm(m - ref) - np.linalg.norm(m - ours))
    assert min(gaps) > 1e-5  # the package is farther from M in every case
    assert np.median(gaps) > 0.1  # and typically by a lot


def test_project_to_se3_negative_determinant():
    rng = np.random.default_rng(161803)
    q1 = mr.MatrixExp3(mr.VecToso3(rng.uniform(-2.0, 2.0, 3)))
    q2 = mr.MatrixExp3(mr.VecToso3(rng.uniform(-2.0, 2.0, 3)))
    m = np.eye(4)
    m[:3, :3] = q1 @ np.diag([3.0, 2.0, -1.0]) @ q2
    m[:3, 3] = P
    ours = smr.ProjectToSE3(m)
    expected = np.eye(4)
    expected[:3, :3] = q1 @ q2
    expected[:3, 3] = P
    assert np.linalg.norm(ours - expected) < 1e-12
    assert np.linalg.norm(m - mr.ProjectToSE3(m)) > np.linalg.norm(m - ours) + 1e-5


# ---------------------------------------------------------------------------------------------
# 4. zero vectors
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, arg", [
    ("Normalize", np.zeros(3)),
    ("AxisAng3", np.zeros(3)),
    ("AxisAng6", np.zeros(6)),
])
def test_zero_vector_raises(name, arg):
    with pytest.raises(screwkit.ZeroVectorError):
        getattr(smr, name)(arg)
    assert issubclass(screwkit.ZeroVectorError, screwkit.ScrewkitError)
    assert issubclass(screwkit.ScrewkitError, ValueError)
    # the package divides 0 by 0 and hands back NaN
    out = pkg(getattr(mr, name), arg)
    direction = out[0] if isinstance(out, tuple) else out
    assert np.all(np.isnan(direction))


# ---------------------------------------------------------------------------------------------
# 5. exp(log R) = R over 1000 seeded rotations, a third of them near pi and a third tiny
# ---------------------------------------------------------------------------------------------

def test_exp_log_roundtrip_1000_rotations():
    rng = np.random.default_rng(1000)
    cases = []  # (axis, theta)
    for i in range(1000):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        kind = i % 3
        if kind == 0:
            theta = rng.uniform(0.0, math.pi)
        elif kind == 1:  # pi - 10^u, u in (-12, -6); every 20th exactly pi
            theta = math.pi if i % 20 == 1 else math.pi - 10.0 ** rng.uniform(-12.0, -6.0)
        else:  # 10^u, u in (-12, -6); every 20th exactly 0
            theta = 0.0 if i % 20 == 2 else 10.0 ** rng.uniform(-12.0, -6.0)
        cases.append((axis, theta))
    worst_roundtrip, worst_vector = 0.0, 0.0
    for axis, theta in cases:
        r = rodrigues(axis, theta)
        log_r = smr.MatrixLog3(r)
        worst_roundtrip = max(worst_roundtrip, float(np.linalg.norm(smr.MatrixExp3(log_r) - r)))
        v = np.array([log_r[2, 1], log_r[0, 2], log_r[1, 0]])
        err = np.linalg.norm(v - theta * axis)
        if theta == math.pi:
            err = min(err, np.linalg.norm(v + theta * axis))
        if theta < 1e-6:  # relative to the angle for tiny angles (exactly 0 at theta = 0)
            assert err <= 1e-12 * theta, (axis, theta, v)
        else:
            worst_vector = max(worst_vector, err)
    assert worst_roundtrip < 1e-12
    assert worst_vector < 1e-12


# ---------------------------------------------------------------------------------------------
# 6. bad input raises a ScrewkitError subclass
# ---------------------------------------------------------------------------------------------

R_GOOD = rodrigues(AXES[0], 1.0)


# Matrices that are not rotations: the package computes its formula on them (a number, or NaN);
# screwkit.mr gives the same number with a NotARotationWarning (see test_mr_course.py for the
# printed matrices of the book and the course), and a ScrewkitError where the package's is NaN.


@pytest.mark.parametrize("m", [
    2.0 * np.eye(3),
    np.diag([1.0, 1.0, -1.0]),  # orthogonal, det = -1
    R_GOOD * (1.0 + 2e-3),  # ||M^T M - I||_F = 6.9e-3
    R_GOOD * (1.0 + 3.5e-4),  # ||M^T M - I||_F = 1.21e-3, just above the package's 1e-3
    R_GOOD * (1.0 + 1e-4),  # ||M^T M - I||_F = 3.5e-4
    np.array([[0.6790, 0.1489, 0.7189],  # the ProjectToSO3 docstring output, to 4 decimals:
              [0.3732, 0.7732, -0.5127],  # ||M^T M - I||_F = 9.6e-5
              [-0.6322, 0.6164, 0.4694]]),
    np.zeros((3, 3)),
])
def test_log3_of_non_rotation_warns_and_gives_the_packages_number(m):
    with pytest.warns(screwkit.NotARotationWarning, match="MatrixLog3: R is not a rotation"):
        ours = smr.MatrixLog3(m)
    np.testing.assert_allclose(ours, pkg(mr.MatrixLog3, m), rtol=1e-12, atol=1e-15)


def test_log3_where_the_packages_formula_is_nan_raises():
    # -I: (tr R - 1)/2 = -2, and every 1 + R_kk is 0: the package divides 0 by 0
    assert np.any(np.isnan(pkg(mr.MatrixLog3, -np.eye(3))))
    with pytest.warns(screwkit.NotARotationWarning), pytest.raises(screwkit.NotARotationError, match="NaN"):
        smr.MatrixLog3(-np.eye(3))


def test_log6_of_non_rigid_transform_warns_and_gives_the_packages_number():
    t = np.eye(4)
    t[:3, 3] = P
    for r in (2.0 * np.eye(3), np.diag([1.0, 1.0, -1.0]), R_GOOD * (1.0 + 1e-4)):
        t[:3, :3] = r
        with pytest.warns(screwkit.NotARotationWarning, match="MatrixLog6: T is not a rigid transformation"):
            ours = smr.MatrixLog6(t)
        np.testing.assert_allclose(ours, pkg(mr.MatrixLog6, t), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("name, arg", [
    ("VecToso3", np.arange(4.0)),
    ("VecToso3", np.arange(2.0)),
    ("VecTose3", np.arange(5.0)),
    ("MatrixLog6", np.eye(3)),
    ("MatrixLog3", np.eye(4)),
    ("MatrixExp3", np.zeros((4, 4))),
    ("MatrixExp6", np.zeros((3, 3))),
    ("so3ToVec", np.zeros((2, 2))),
    ("Adjoint", np.eye(3)),
    ("TransInv", np.eye(3)),
    ("ProjectToSO3", np.eye(4)),
    ("AxisAng6", np.ones(3)),
])
def test_wrong_shape_raises_shape_error(name, arg):
    with pytest.raises(screwkit.ShapeError):
        getattr(smr, name)(arg)


def test_wrong_shape_two_arguments():
    with pytest.raises(screwkit.ShapeError):
        smr.RpToTrans(np.eye(3), np.ones(2))
    with pytest.raises(screwkit.ShapeError):
        smr.ScrewToAxis(np.ones(2), np.array([0.0, 0.0, 1.0]), 1.0)


def _with_nan(a, index):
    a = np.array(a, dtype=float)
    a[index] = np.nan
    return a


@pytest.mark.parametrize("name, arg", [
    ("Normalize", _with_nan(np.ones(3), 1)),
    ("AxisAng3", _with_nan(np.ones(3), 0)),
    ("AxisAng6", _with_nan(np.ones(6), 4)),
    ("MatrixExp3", skew([0.0, np.nan, 0.0])),
    ("MatrixLog3", _with_nan(np.eye(3), (1, 1))),
    ("MatrixExp6", _with_nan(np.zeros((4, 4)), (1, 3))),
    ("MatrixLog6", _with_nan(np.eye(4), (0, 3))),
    ("MatrixLog6", _with_nan(np.eye(4), (2, 2))),
    ("ProjectToSO3", _with_nan(np.eye(3), (2, 0))),
    ("ProjectToSE3", _with_nan(np.eye(4), (0, 0))),
    ("TransInv", _with_nan(np.eye(4), (1, 3))),
    ("Adjoint", _with_nan(np.eye(4), (2, 3))),
    ("MatrixLog3", np.full((3, 3), np.inf)),
])
def test_non_finite_input_raises(name, arg):
    with pytest.raises(screwkit.NonFiniteError):
        getattr(smr, name)(arg)


# ---------------------------------------------------------------------------------------------
# 7. ScrewToAxis with s off unit length: the book's formula, with a warning
# ---------------------------------------------------------------------------------------------

def test_screw_to_axis_with_a_direction_off_unit_length():
    """The book's (s, q × s + h s) as given, with a NotARotationWarning: the package scales the
    whole axis by |s|, and so does screwkit.mr (a unit s gives the normalized screw axis)."""
    q, h = np.array([3.0, 0.0, 0.0]), 2.0
    with pytest.warns(screwkit.NotARotationWarning, match="s is not a unit vector"):
        ours = smr.ScrewToAxis(q, np.array([0.0, 0.0, 2.0]), h)
    assert np.array_equal(ours, [0.0, 0.0, 2.0, 0.0, -6.0, 4.0])
    assert np.array_equal(mr.ScrewToAxis(q, np.array([0, 0, 2]), h), ours)
    q2, s2, h2 = np.array([0.5, -1.0, 2.0]), np.array([1.0, 2.0, 2.0]), -0.7
    with pytest.warns(screwkit.NotARotationWarning):
        ours = smr.ScrewToAxis(q2, s2, h2)
    np.testing.assert_allclose(ours, mr.ScrewToAxis(q2, s2, h2), rtol=1e-15)
    s_hat = s2 / 3.0
    np.testing.assert_allclose(smr.ScrewToAxis(q2, s_hat, h2), np.r_[s_hat, np.cross(q2, s_hat) + h2 * s_hat],
                               rtol=1e-14)
