"""Property tests (hypothesis) for the Lie-group identities of Chapter 3.

The identities are checked with numpy's own matrix products and inverses as the independent side.
"""

import numpy as np
from helpers import hat
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from screwkit import se3, so3

finite = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)
vec3 = arrays(np.float64, 3, elements=finite)
vec6 = arrays(np.float64, 6, elements=finite)
unit = vec3.filter(lambda v: np.linalg.norm(v) > 1e-3).map(lambda v: v / np.linalg.norm(v))
# Angles crowd the special places: 0, tiny, and π.
angle = st.one_of(
    st.floats(0.0, np.pi),
    st.floats(0.0, 1e-6),
    st.floats(np.pi - 1e-6, np.pi),
    st.sampled_from([0.0, 1e-12, 1e-8, np.pi - 1e-6, np.pi]),
)
rotation = st.builds(lambda u, t: so3.exp(u * t), unit, angle)
transform = st.builds(lambda r, p: se3.from_rp(r, p), rotation, vec3)
SETTINGS = settings(max_examples=300, deadline=None)



@SETTINGS
@given(rotation)
def test_exp_of_log_is_identity_on_so3(R):
    assert np.abs(so3.exp(so3.log(R)) - R).max() < 1e-12


@SETTINGS
@given(unit, st.floats(0.0, np.pi - 1e-6))
def test_log_of_exp_is_identity_below_pi(u, theta):
    assert np.abs(so3.log(so3.exp(u * theta)) - u * theta).max() < 1e-12


@SETTINGS
@given(transform)
def test_exp_of_log_is_identity_on_se3(T):
    assert np.abs(se3.exp(se3.log(T)) - T).max() < 1e-11 * max(1.0, np.abs(T).max())


@SETTINGS
@given(transform, transform)
def test_adjoint_is_a_homomorphism(T1, T2):
    # Ad(T1 T2) = Ad(T1) Ad(T2)
    assert np.allclose(se3.adjoint(T1 @ T2), se3.adjoint(T1) @ se3.adjoint(T2), atol=1e-11)


@SETTINGS
@given(transform)
def test_adjoint_of_inverse_is_inverse_of_adjoint(T):
    assert np.allclose(se3.adjoint(se3.inverse(T)), np.linalg.inv(se3.adjoint(T)), atol=1e-10)


@SETTINGS
@given(transform, vec6)
def test_adjoint_acts_by_conjugation(T, V):
    # [Ad_T V] = T [V] T⁻¹
    assert np.allclose(hat(se3.adjoint(T) @ V), T @ hat(V) @ se3.inverse(T), atol=1e-10)


@SETTINGS
@given(vec6, vec6, vec6)
def test_ad_is_antisymmetric_and_satisfies_jacobi(A, B, C):
    def br(x, y):
        return se3.ad(x) @ y

    assert np.allclose(br(A, B), -br(B, A), atol=1e-12)
    jacobi = br(A, br(B, C)) + br(B, br(C, A)) + br(C, br(A, B))
    assert np.abs(jacobi).max() < 1e-9


@SETTINGS
@given(transform, vec6, vec6)
def test_power_is_frame_invariant(T, V_b, F_b):
    lhs = se3.transform_wrench(T, F_b) @ se3.transform_twist(T, V_b)
    assert abs(lhs - F_b @ V_b) < 1e-9 * (1.0 + np.abs(T).max() ** 2) * (1 + np.abs(V_b).max() * np.abs(F_b).max())


@SETTINGS
@given(rotation)
def test_quaternion_and_angle_sets_round_trip(R):
    assert np.abs(so3.from_quaternion(so3.to_quaternion(R)) - R).max() < 1e-14
    assert np.abs(so3.from_rpy(so3.to_rpy(R)) - R).max() < 1e-13
    assert np.abs(so3.from_zxz(so3.to_zxz(R)) - R).max() < 1e-13


@SETTINGS
@given(arrays(np.float64, (3, 3), elements=finite))
def test_project_gives_a_rotation_and_is_idempotent(M):
    P = so3.project(M)
    assert np.allclose(P.T @ P, np.eye(3), atol=1e-12) and np.linalg.det(P) > 0
    assert np.allclose(so3.project(P), P, atol=1e-12)
