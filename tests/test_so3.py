"""screwkit.so3: rotations (MR §3.2) and Appendix B, against closed forms written here in numpy."""

import numpy as np
import pytest
import screwkit
from helpers import random_rotation, random_unit, rodrigues, rot_x, rot_y, rot_z
from screwkit import so3

NAMED_ANGLES = [0.0, 1e-12, 1e-8, 1e-6, 1e-3, 0.5, 2.0, np.pi - 1e-3, np.pi - 1e-6, np.pi - 1e-9, np.pi]


def test_skew_is_the_cross_product(rng):
    w, x = rng.normal(size=3), rng.normal(size=3)
    assert np.allclose(so3.skew(w) @ x, np.cross(w, x), atol=1e-15)
    assert np.allclose(so3.unskew(so3.skew(w)), w, atol=0)


@pytest.mark.parametrize("theta", NAMED_ANGLES)
def test_exp_is_rodrigues_and_log_inverts_it(theta):
    axis = np.array([0.36, -0.48, 0.8])  # a unit vector on no coordinate plane
    R = so3.exp(axis * theta)
    assert np.allclose(R, rodrigues(axis, theta), atol=1e-15)
    w = so3.log(R)
    assert np.abs(so3.exp(w) - R).max() < 1e-14
    if theta < np.pi - 1e-8:
        assert np.allclose(w, axis * theta, rtol=1e-9, atol=1e-300)
    else:
        # at π, ±ω̂π are both logarithms
        assert min(np.abs(w - axis * theta).max(), np.abs(w + axis * theta).max()) < 1e-7
    assert 0.0 <= np.linalg.norm(w) <= np.pi + 1e-15


def test_tiny_rotations_keep_their_first_order_term():
    # exp([ω]) = I + [ω] + O(θ²); the book's library returns I below 1e-6 rad.
    w = np.array([3e-9, -1e-9, 2e-9])
    R = so3.exp(w)
    assert R[2, 1] == pytest.approx(w[0], rel=1e-12)
    assert R[0, 2] == pytest.approx(w[1], rel=1e-12)
    assert np.allclose(so3.log(R), w, rtol=1e-12, atol=0)


def test_log_of_half_turns_about_each_axis():
    for k in range(3):
        w = np.zeros(3)
        w[k] = np.pi
        R = np.diag([-1.0, -1.0, -1.0])
        R[k, k] = 1.0  # Rot(axis k, π) = 2êêᵀ − I
        assert np.allclose(np.abs(so3.log(R)), w, atol=1e-15)


def test_inverse_is_the_transpose(rng):
    R = random_rotation(rng)
    assert np.allclose(so3.inverse(R), R.T, atol=0)
    assert np.allclose(so3.inverse(R) @ R, np.eye(3), atol=1e-15)


def test_axis_angle_and_its_zero_vector(rng):
    axis, theta = so3.axis_angle([0.0, 3.0, 4.0])
    assert theta == 5.0 and np.allclose(axis, [0.0, 0.6, 0.8])
    with pytest.raises(screwkit.ZeroVectorError):
        so3.axis_angle(np.zeros(3))


def test_validation_reports_by_how_much():
    with pytest.raises(screwkit.NotARotationError, match=r"det = -1\.0"):
        so3.log(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(screwkit.NotARotationError, match=r"‖RᵀR − I‖_F = 3\.637e-1,"):
        so3.log(1.1 * np.eye(3))  # ‖1.21 I − I‖_F = 0.21·√3
    assert so3.is_rotation(rot_x(0.3)) and not so3.is_rotation(1.1 * np.eye(3))
    # a tolerance opens the check: four printed decimals pass at 1e-3
    assert so3.is_rotation(np.round(rot_x(0.3), 4), tol=1e-3)
    assert not so3.is_rotation(np.round(rot_x(0.3), 4))


def test_project_is_nearest_also_for_det_below_zero(rng):
    # For M = Q1·diag(3, 2, −1)·Q2 the SVD is U = Q1, Σ = diag(3, 2, 1), Vᵀ = diag(1, 1, −1)·Q2, and
    # the nearest rotation U·diag(1, 1, det(UVᵀ))·Vᵀ is Q1·Q2 (Kabsch / orthogonal Procrustes).
    q1, q2 = random_rotation(rng), random_rotation(rng)
    M = q1 @ np.diag([3.0, 2.0, -1.0]) @ q2
    R = so3.project(M)
    assert np.allclose(R, q1 @ q2, atol=1e-13)
    assert so3.distance_to_so3(M) == pytest.approx(np.linalg.norm(M - q1 @ q2), rel=1e-12)
    # and no nearby rotation is closer
    for _ in range(200):
        other = R @ rodrigues(random_unit(rng), rng.uniform(0, 1e-2))
        assert np.linalg.norm(M - other) >= np.linalg.norm(M - R) - 1e-15


def test_geodesic_distance(rng):
    R = random_rotation(rng)
    assert so3.distance(R, R @ rot_z(0.7)) == pytest.approx(0.7, abs=1e-14)
    assert so3.distance(R, R @ rot_x(np.pi)) == pytest.approx(np.pi, abs=1e-14)


def test_rpy_is_z_yaw_y_pitch_x_roll(rng):
    for _ in range(50):
        roll, yaw = rng.uniform(-np.pi, np.pi, size=2)
        pitch = rng.uniform(-np.pi / 2, np.pi / 2)
        R = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)
        assert np.allclose(so3.from_rpy([roll, pitch, yaw]), R, atol=1e-15)
        assert np.allclose(so3.to_rpy(R), [roll, pitch, yaw], atol=1e-12)


@pytest.mark.parametrize("pitch", [np.pi / 2, -np.pi / 2, np.pi / 2 - 1e-9, np.pi / 2 - 1e-6])
def test_rpy_near_and_at_gimbal_lock(pitch):
    R = rot_z(0.4) @ rot_y(pitch) @ rot_x(-1.1)
    rpy = so3.to_rpy(R)
    assert np.abs(so3.from_rpy(rpy) - R).max() < 1e-14
    assert abs(rpy[1] - pitch) < 1e-7


def test_zxz_angles(rng):
    for _ in range(50):
        a, c = rng.uniform(-np.pi, np.pi, size=2)
        b = rng.uniform(0.0, np.pi)
        R = rot_z(a) @ rot_x(b) @ rot_z(c)
        assert np.allclose(so3.from_zxz([a, b, c]), R, atol=1e-15)
        assert np.allclose(so3.to_zxz(R), [a, b, c], atol=1e-11)
    for b in [0.0, np.pi]:
        R = rot_z(0.3) @ rot_x(b) @ rot_z(1.2)
        assert np.abs(so3.from_zxz(so3.to_zxz(R)) - R).max() < 1e-14


def hamilton(p, q):
    """The quaternion product (MR eq. B.13), written out."""
    p0, p1, p2, p3 = p
    q0, q1, q2, q3 = q
    return np.array([
        p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
        p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2,
        p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1,
        p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0,
    ])


@pytest.mark.parametrize("theta", NAMED_ANGLES)
def test_quaternion_is_half_angle_and_round_trips(theta):
    axis = np.array([0.36, -0.48, 0.8])
    R = rodrigues(axis, theta)
    q = so3.to_quaternion(R)
    expected = np.r_[np.cos(theta / 2), np.sin(theta / 2) * axis]
    assert min(np.abs(q - expected).max(), np.abs(q + expected).max()) < 1e-12
    assert q[0] >= 0.0
    assert np.abs(so3.from_quaternion(q) - R).max() < 1e-14


def test_quaternion_product_is_rotation_product(rng):
    R1, R2 = random_rotation(rng), random_rotation(rng)
    q = hamilton(so3.to_quaternion(R1), so3.to_quaternion(R2))
    assert np.allclose(so3.from_quaternion(q), R1 @ R2, atol=1e-14)
    with pytest.raises(screwkit.NotAUnitQuaternionError):
        so3.from_quaternion([1.0, 1.0, 0.0, 0.0])


def test_batches_match_items_and_keep_leading_dimensions(rng):
    w = rng.normal(size=(2, 5, 3))
    R = so3.exp(w)
    assert R.shape == (2, 5, 3, 3)
    for i in range(2):
        for j in range(5):
            assert np.array_equal(R[i, j], so3.exp(w[i, j]))
    assert so3.log(R).shape == (2, 5, 3)
    assert so3.is_rotation(R).shape == (2, 5) and so3.is_rotation(R).all()
    axes, angles = so3.axis_angle(w)
    assert axes.shape == (2, 5, 3) and angles.shape == (2, 5)
    assert np.allclose(angles, np.linalg.norm(w, axis=-1))


def test_large_batches_run_in_parallel_and_agree(rng):
    w = rng.normal(size=(10_000, 3)) * 2.0
    R = so3.exp(w)
    assert np.array_equal(R[1234], so3.exp(w[1234]))
    assert np.abs(so3.exp(so3.log(R)) - R).max() < 1e-13


def test_a_bad_item_in_a_batch_is_named():
    R = np.tile(np.eye(3), (3000, 1, 1))
    R[2024] *= 2.0
    with pytest.raises(screwkit.NotARotationError, match="item 2024 of the batch"):
        so3.log(R)


def test_non_contiguous_and_integer_input():
    R = np.asfortranarray(rot_x(0.3))
    assert np.allclose(so3.log(R), [0.3, 0.0, 0.0])
    big = np.zeros((4, 6))
    big[:3, 1:4] = rot_y(0.2)
    assert np.allclose(so3.log(big[:3, 1:4]), [0.0, 0.2, 0.0])
    assert np.array_equal(so3.skew([1, 2, 3]), so3.skew([1.0, 2.0, 3.0]))
