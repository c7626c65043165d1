"""screwkit.se3: rigid-body motions, twists and wrenches (MR §3.3-3.4), against numpy closed forms."""

import numpy as np
import pytest
import screwkit
from helpers import hat, random_rotation, random_transform, rodrigues
from screwkit import se3, so3


def expm(a, terms=60):
    """The matrix exponential by its power series (in scaled-and-squared form): independent of
    every closed form under test."""
    k = max(0, int(np.ceil(np.log2(max(np.abs(a).max(), 1e-300)))) + 1)
    a = a / 2.0**k
    out, term = np.eye(len(a)), np.eye(len(a))
    for n in range(1, terms):
        term = term @ a / n
        out = out + term
    for _ in range(k):
        out = out @ out
    return out


@pytest.mark.parametrize("theta", [0.0, 1e-12, 1e-8, 1e-6, 0.05, 1.0, 2.5, np.pi - 1e-6])
def test_exp_is_the_matrix_exponential_and_log_inverts_it(theta):
    S = np.r_[np.array([0.36, -0.48, 0.8]), [0.3, 1.2, -0.7]]
    V = S * theta if theta > 0 else np.r_[0.0, 0.0, 0.0, 0.4, -0.1, 2.0]
    T = se3.exp(V)
    assert np.allclose(T, expm(hat(V)), atol=1e-13)
    assert np.allclose(se3.log(T), V, atol=1e-9 if theta > 3 else 1e-13)
    assert np.abs(se3.exp(se3.log(T)) - T).max() < 1e-13


def test_from_rp_to_rp_inverse(rng):
    R, p = random_rotation(rng), rng.normal(size=3)
    T = se3.from_rp(R, p)
    assert np.array_equal(T[:3, :3], R) and np.array_equal(T[:3, 3], p)
    R2, p2 = se3.to_rp(T)
    assert np.array_equal(R2, R) and np.array_equal(p2, p)
    assert np.allclose(se3.inverse(T), np.linalg.inv(T), atol=1e-13)


def test_adjoint_moves_twists_like_conjugation(rng):
    # [Ad_T] V = T [V] T⁻¹ (MR Prop. 3.20 / eq. 3.83)
    T, V = random_transform(rng), rng.normal(size=6)
    lhs = hat(se3.adjoint(T) @ V)
    assert np.allclose(lhs, T @ hat(V) @ np.linalg.inv(T), atol=1e-13)
    assert np.allclose(se3.transform_twist(T, V), se3.adjoint(T) @ V, atol=1e-14)


def test_ad_is_the_lie_bracket(rng):
    # [ad_V1] V2 = vee([V1][V2] − [V2][V1]) (MR §8.2.2)
    V1, V2 = rng.normal(size=6), rng.normal(size=6)
    assert np.allclose(hat(se3.ad(V1) @ V2), hat(V1) @ hat(V2) - hat(V2) @ hat(V1), atol=1e-14)


def test_wrench_transform_is_the_transposed_adjoint_and_keeps_power(rng):
    T_ab, V_b, F_b = random_transform(rng), rng.normal(size=6), rng.normal(size=6)
    F_a = se3.transform_wrench(T_ab, F_b)
    assert np.allclose(F_a, np.linalg.inv(se3.adjoint(T_ab)).T @ F_b, atol=1e-13)
    assert F_a @ se3.transform_twist(T_ab, V_b) == pytest.approx(F_b @ V_b, rel=1e-12)


def test_screw_axes():
    # MR Example 3.26 style: a revolute axis ẑ through q = (3, 0, 0) with pitch 2
    assert np.allclose(se3.screw_axis([3, 0, 0], [0, 0, 1], 2.0), [0, 0, 1, 0, -3, 2])
    assert np.allclose(se3.screw_axis([3, 0, 0], [0, 0, 5], 2.0), [0, 0, 1, 0, -3, 2])
    assert np.allclose(se3.screw_axis_translation([0, 3, 4]), [0, 0, 0, 0, 0.6, 0.8])
    # exp along a zero-pitch axis rotates points about it: q stays put
    T = se3.exp(se3.screw_axis([3, 0, 0], [0, 0, 1], 0.0) * 1.3)
    assert np.allclose(T @ [3, 0, 0, 1], [3, 0, 0, 1], atol=1e-15)
    with pytest.raises(screwkit.ZeroVectorError):
        se3.screw_axis([0, 0, 0], [0, 0, 0], 0.0)


def test_axis_angle():
    S, theta = se3.axis_angle([0, 0, 2, 0, -6, 4])
    assert theta == 2.0 and np.allclose(S, [0, 0, 1, 0, -3, 2])
    S, theta = se3.axis_angle([0, 0, 0, 0, 3, 4])
    assert theta == 5.0 and np.allclose(S, [0, 0, 0, 0, 0.6, 0.8])
    with pytest.raises(screwkit.ZeroVectorError):
        se3.axis_angle(np.zeros(6))


def test_hat_vee():
    V = np.array([1.0, 2, 3, 4, 5, 6])
    assert np.array_equal(se3.hat(V), hat(V))
    assert np.array_equal(se3.vee(hat(V)), V)
    with pytest.raises(screwkit.NotSkewSymmetricError):
        se3.vee(np.eye(4))


def test_validation_of_transforms():
    T = np.eye(4)
    T[3, 2] = 0.1
    with pytest.raises(screwkit.NotATransformError, match="last row"):
        se3.log(T)
    assert not se3.is_transform(T)
    assert se3.is_transform(np.eye(4))
    M = np.eye(4)
    M[:3, :3] = np.diag([1.0, 1.0, -1.0])
    with pytest.raises(screwkit.NotARotationError):
        se3.adjoint(M)


def test_project_and_distance(rng):
    T = random_transform(rng)
    noisy = T.copy()
    noisy[:3, :3] += 1e-3 * rng.normal(size=(3, 3))
    noisy[3] = [0.01, 0.0, 0.0, 0.98]
    P = se3.project(noisy)
    assert se3.is_transform(P, tol=1e-12)
    assert np.array_equal(P[:3, 3], T[:3, 3])
    assert se3.distance_to_se3(noisy) == pytest.approx(np.linalg.norm(noisy - P), rel=1e-12)


def test_batches_broadcast_a_single_transform(rng):
    T = random_transform(rng)
    V = rng.normal(size=(7, 6))
    out = se3.transform_twist(T, V)
    assert out.shape == (7, 6)
    assert np.allclose(out, V @ se3.adjoint(T).T, atol=1e-14)
    Ts = se3.exp(rng.normal(size=(4, 3, 6)))
    assert Ts.shape == (4, 3, 4, 4)
    assert se3.log(Ts).shape == (4, 3, 6)
    assert se3.transform_twist(Ts, V[0]).shape == (4, 3, 6)
    with pytest.raises(screwkit.ShapeError):
        se3.transform_twist(Ts, V)  # batch dimensions (4, 3) and (7,) do not pair
    assert se3.transform_twist(np.zeros((0, 4, 4)), V[0]).shape == (0, 6)


def test_exp_of_a_rotation_about_a_line_through_q(rng):
    # exp of the screw (ω̂, −ω̂ × q)θ is Rot about the line through q: T = [[R, (I − R)q], [0, 1]]
    axis, q, theta = np.array([0.36, -0.48, 0.8]), rng.normal(size=3), 1.1
    R = rodrigues(axis, theta)
    T = se3.exp(np.r_[axis, -np.cross(axis, q)] * theta)
    assert np.allclose(T[:3, :3], R, atol=1e-15)
    assert np.allclose(T[:3, 3], (np.eye(3) - R) @ q, atol=1e-14)
    assert np.allclose(so3.log(T[:3, :3]), axis * theta)


def test_a_large_batch_reports_its_first_bad_item_and_equals_the_single_calls():
    # Batches of at least 2048 items run on several threads, written straight into the result in
    # chunks: every item equals its single call, and of several bad items the first in row order
    # is the one reported, whichever thread met which first.
    rng = np.random.default_rng(3)
    twists = rng.normal(size=(50_000, 6))
    out = se3.exp(twists)
    for k in rng.integers(0, len(twists), 20):
        np.testing.assert_array_equal(out[k], se3.exp(twists[k]))
    np.testing.assert_array_equal(se3.log(out)[:5], np.stack([se3.log(T) for T in out[:5]]))
    for first in (0, 4_097, 37_001, 49_999):
        bad = twists.copy()
        bad[[first, min(first + 9_000, 49_999), 49_999], 2] = np.nan
        with pytest.raises(screwkit.NonFiniteError, match=f"item {first} of the batch"):
            se3.exp(bad)


def test_large_paired_batches_equal_the_single_calls_and_report_the_first_bad_pair():
    rng = np.random.default_rng(4)
    T = se3.exp(rng.normal(size=(20_000, 6)))
    V = rng.normal(size=(20_000, 6))
    both, one_T, one_V = se3.transform_twist(T, V), se3.transform_twist(T[7], V), se3.transform_twist(T, V[7])
    for k in rng.integers(0, len(T), 20):
        np.testing.assert_array_equal(both[k], se3.transform_twist(T[k], V[k]))
        np.testing.assert_array_equal(one_T[k], se3.transform_twist(T[7], V[k]))
        np.testing.assert_array_equal(one_V[k], se3.transform_twist(T[k], V[7]))
    assert se3.transform_twist(T[0], np.zeros((0, 6))).shape == (0, 6)
    bad = V.copy()
    bad[[5_003, 19_000], 1] = np.inf
    with pytest.raises(screwkit.NonFiniteError, match="flat index 30019 "):
        se3.transform_twist(T, bad)
