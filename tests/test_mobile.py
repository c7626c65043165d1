"""Chapter 13: Lie brackets and controllability, wheeled bases, odometry, the mobile-manipulator Jacobian."""

import numpy as np
import pytest
import screwkit
from screwkit import mobile, se3

# ---------------------------------------------------------------- Lie brackets


def drive(q):
    return np.array([0.0, np.cos(q[0]), np.sin(q[0])])


def turn(q):
    return np.array([1.0, 0.0, 0.0])


def test_the_unicycle_bracket_is_the_sideways_direction():
    for phi in [0.0, 0.4, -2.5]:
        b = screwkit.lie_bracket(drive, turn, [phi, 3.0, -1.0])
        assert np.allclose(b, [0.0, np.sin(phi), -np.cos(phi)], atol=1e-9)


def test_brackets_of_linear_fields_are_commutators_and_antisymmetric():
    rng = np.random.default_rng(1)
    A1, A2, q = rng.normal(size=(3, 3)), rng.normal(size=(3, 3)), rng.normal(size=3)
    b = mobile.lie_bracket(lambda x: A1 @ x, lambda x: A2 @ x, q)
    assert np.allclose(b, (A2 @ A1 - A1 @ A2) @ q, atol=1e-8)
    assert np.allclose(mobile.lie_bracket(lambda x: A2 @ x, lambda x: A1 @ x, q), -b, atol=1e-12)


def test_the_default_step_is_accurate_to_1e_9_and_a_coarse_one_is_not():
    q = [0.7, 0.0, 0.0]
    exact = np.array([0.0, np.sin(0.7), -np.cos(0.7)])
    assert np.abs(mobile.lie_bracket(drive, turn, q) - exact).max() < 1e-9
    # h = 0.1: the O(h²) truncation error of central differences, (h²/6)·|g'''| ≈ 1.6e-3, shows
    assert 1e-4 < np.abs(mobile.lie_bracket(drive, turn, q, step=0.1) - exact).max() < 1e-2


def test_an_exception_in_a_field_reaches_the_caller():
    def bad(q):
        raise KeyError("inside g")

    with pytest.raises(KeyError, match="inside g"):
        mobile.lie_bracket(bad, turn, [0.0, 0.0, 0.0])
    with pytest.raises(screwkit.ShapeError, match="g2"):
        mobile.lie_bracket(drive, lambda q: [1.0, 0.0], [0.0, 0.0, 0.0])
    with pytest.raises(screwkit.ScrewkitError, match="callable"):
        mobile.lie_bracket(drive, 3.0, [0.0, 0.0, 0.0])  # type: ignore[arg-type]


def planar(F, i):
    """The chassis field of wheel i for a base with odometry matrix F: q̇ = Rot(φ) F eᵢ."""

    def g(q):
        c, s = np.cos(q[0]), np.sin(q[0])
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]]) @ F[:, i]

    return g


def test_the_unicycle_and_the_diff_drive_are_controllable_at_depth_one():
    r = mobile.lie_algebra_rank([drive, turn], [0.2, 0.0, 0.0])
    assert (r.rank, r.n, r.rank_by_depth, r.controllable) == (3, 3, [2, 3], True)
    F = mobile.diff_drive(0.1, 0.25).F
    r = mobile.lie_algebra_rank([planar(F, 0), planar(F, 1)], [1.0, 2.0, -3.0])
    assert r.rank_by_depth == [2, 3] and r.controllable


def test_the_car_is_controllable_at_depth_two():
    # q = (φ, x, y, ψ): drive the rear axle, g1 = (tan ψ/ℓ, cos φ, sin φ, 0); steer, g2 = (0, 0, 0, 1).
    ell = 2.5
    g1 = lambda q: [np.tan(q[3]) / ell, np.cos(q[0]), np.sin(q[0]), 0.0]  # noqa: E731
    g2 = lambda q: [0.0, 0.0, 0.0, 1.0]  # noqa: E731
    r = mobile.lie_algebra_rank([g1, g2], [0.3, 1.0, 2.0, 0.1])
    assert r.rank_by_depth == [2, 3, 4] and r.controllable
    # By hand: [g1, g2] = −∂g1/∂ψ = (−sec²ψ/ℓ, 0, 0, 0).
    b = mobile.lie_bracket(g1, g2, [0.3, 1.0, 2.0, 0.1])
    assert np.allclose(b, [-1 / np.cos(0.1) ** 2 / ell, 0, 0, 0], atol=1e-9)


def test_rotations_on_a_sphere_are_not_controllable_in_space():
    # Holonomic: q̇ = u1 (e_x × q) + u2 (e_y × q) keeps |q|; the brackets give e_z × q, still tangent.
    g1 = lambda q: np.cross([1.0, 0, 0], q)  # noqa: E731
    g2 = lambda q: np.cross([0, 1.0, 0], q)  # noqa: E731
    r = mobile.lie_algebra_rank([g1, g2], [0.3, -0.4, 0.5])
    assert r.rank == 2 and not r.controllable
    assert r.rank_by_depth == [2, 2]  # depth 1 adds nothing, so no deeper bracket can


def test_rank_test_refuses_bad_depths_and_fields():
    with pytest.raises(screwkit.ScrewkitError, match="depth"):
        mobile.lie_algebra_rank([drive, turn], [0.0, 0.0, 0.0], depth=4)
    with pytest.raises(screwkit.ScrewkitError, match="depth"):
        mobile.lie_algebra_rank([drive, turn], [0.0, 0.0, 0.0], depth=-1)
    with pytest.raises(screwkit.ScrewkitError, match="at least one"):
        mobile.lie_algebra_rank([], [0.0, 0.0, 0.0])


# ---------------------------------------------------------------- bases

R_YB, L_YB, W_YB = 0.0475, 0.235, 0.15


def test_the_mecanum_base_is_the_books():
    base = mobile.mecanum_base(R_YB, L_YB, W_YB)
    lw = L_YB + W_YB
    H0 = np.array([[-lw, 1, -1], [lw, 1, 1], [lw, 1, -1], [-lw, 1, 1]]) / R_YB  # MR eq. 13.10
    assert np.allclose(base.H0, H0)
    F = R_YB / 4 * np.array([[-1 / lw, 1 / lw, 1 / lw, -1 / lw], [1, 1, 1, 1], [-1, 1, -1, 1]])
    assert np.allclose(base.F, F)
    assert np.allclose(base.F, np.linalg.pinv(H0))
    assert np.allclose(base.F6[[2, 3, 4]], F) and np.allclose(base.F6[[0, 1, 5]], 0.0)
    assert base.kind == "omnidirectional" and base.n_wheels == 4


def test_three_omniwheels_are_the_books():
    r, d = 0.05, 0.2
    H0 = np.array([[-d, 1, 0], [-d, -0.5, -np.sin(np.pi / 3)], [-d, -0.5, np.sin(np.pi / 3)]]) / r  # MR eq. 13.9
    assert np.allclose(mobile.omni_base(r, d).H0, H0)


def test_the_general_base_reproduces_the_mecanum_layout():
    q = np.pi / 4
    base = mobile.omnidirectional([[L_YB, W_YB], [L_YB, -W_YB], [-L_YB, -W_YB], [-L_YB, W_YB]], [0, 0, 0, 0],
                                  [-q, q, -q, q], R_YB)
    assert np.allclose(base.H0, mobile.mecanum_base(R_YB, L_YB, W_YB).H0)
    with pytest.raises(screwkit.ScrewkitError, match="rank"):
        mobile.omnidirectional([[0, 1], [0, 2], [0, 3]], [0, 0, 0], [0, 0, 0], 0.1)  # all parallel
    with pytest.raises(screwkit.ScrewkitError, match="roller angle"):
        mobile.omnidirectional([[0, 1], [1, 0], [0, -1]], [0, 1, 2], [0, np.pi / 2, 0], 0.1)


def test_h_of_phi_maps_configuration_rates_to_wheel_speeds():
    base = mobile.omni_base(0.05, 0.2)
    phi, qdot = 0.8, np.array([0.3, 1.0, -0.5])
    c, s = np.cos(phi), np.sin(phi)
    V_b = np.array([qdot[0], c * qdot[1] + s * qdot[2], -s * qdot[1] + c * qdot[2]])  # world → body
    assert np.allclose(base.H(phi) @ qdot, base.H0 @ V_b)


def test_diff_drive_matrices_and_an_arc_by_hand():
    r, d = 0.1, 0.25
    base = mobile.diff_drive(r, d)
    assert np.allclose(base.H0, np.array([[-d, 1, 0], [d, 1, 0]]) / r)
    assert np.allclose(base.F, r * np.array([[-1 / (2 * d), 1 / (2 * d)], [0.5, 0.5], [0, 0]]))
    # Left 10 rad, right 20 rad: ω = r(20 − 10)/(2d) = 2 rad, arc length r(10 + 20)/2 = 1.5 m,
    # radius 0.75 m: from the origin the chassis ends at (0.75 sin 2, 0.75(1 − cos 2)), heading 2.
    q = base.odometry([0.0, 0.0, 0.0], [10.0, 20.0])
    assert np.allclose(q, [2.0, 0.75 * np.sin(2.0), 0.75 * (1 - np.cos(2.0))], atol=1e-15)


def test_odometry_is_exact_where_euler_integration_only_converges():
    base = mobile.mecanum_base(R_YB, L_YB, W_YB)
    q0, dtheta = np.array([0.3, 1.0, -2.0]), np.array([3.0, 9.0, 5.0, 1.0])
    exact = base.odometry(q0, dtheta)
    # Many small exact steps compose to the one big step (a constant twist on SE(2)).
    q = q0.copy()
    for _ in range(100):
        q = base.odometry(q, dtheta / 100)
    assert np.allclose(q, exact, atol=1e-12)
    # Euler on q̇ = Rot(φ)V_b converges to it at first order.
    V_b = base.F @ dtheta
    errs = []
    for n in (100, 1000):
        q = q0.copy()
        for _ in range(n):
            c, s = np.cos(q[0]), np.sin(q[0])
            q = q + np.array([[1, 0, 0], [0, c, -s], [0, s, c]]) @ V_b / n
        errs.append(np.abs(q - exact).max())
    assert errs[1] < errs[0] / 8 and errs[1] < 1e-3
    # The same motion in SE(3): exp of the body twist V_b6 from T_sb(q0).
    T = np.array([[1, 0, 0, q0[1]], [0, 1, 0, q0[2]], [0, 0, 1, 0], [0, 0, 0, 1.0]]) @ se3.exp([0, 0, q0[0], 0, 0, 0])
    T1 = T @ se3.exp([0, 0, V_b[0], V_b[1], V_b[2], 0])
    assert np.allclose([np.arctan2(T1[1, 0], T1[0, 0]), T1[0, 3], T1[1, 3]], exact, atol=1e-12)


def test_the_youbot_drives_turns_and_strafes():
    base = mobile.mecanum_base(R_YB, L_YB, W_YB)
    assert np.allclose(base.odometry([0, 0, 0], np.full(4, 1.0)), [0, R_YB, 0])
    assert np.allclose(base.odometry([0, 0, 0], [-1, 1, -1, 1]), [0, 0, R_YB])
    assert np.allclose(base.odometry([0, 0, 0], [-1, 1, 1, -1]), [R_YB / (L_YB + W_YB), 0, 0])


def test_the_car():
    car = mobile.car(0.3, 0.8, 2.5, 0.6)
    assert car.kind == "car"
    assert np.allclose(car.H0, mobile.diff_drive(0.3, 0.8).H0)  # the rear axle
    assert np.allclose(car.car_twist(2.0, 0.3), [2.0 * np.tan(0.3) / 2.5, 2.0, 0.0])
    with pytest.raises(screwkit.ScrewkitError, match="steering limit"):
        car.car_twist(1.0, 0.7)
    with pytest.raises(screwkit.ScrewkitError, match="car-like"):
        mobile.diff_drive(0.1, 0.2).car_twist(1.0, 0.1)


@pytest.mark.parametrize("make", [lambda: mobile.mecanum_base(0, 1, 1), lambda: mobile.omni_base(-1, 1),
                                  lambda: mobile.diff_drive(0.1, np.nan), lambda: mobile.car(0.1, 0.2, 1, 2.0)])
def test_bad_bases_are_refused(make):
    with pytest.raises(screwkit.ScrewkitError):
        make()


# ---------------------------------------------------------------- mobile manipulation


def test_the_youbot_at_home():
    yb = mobile.youbot()
    assert yb.n_joints == 5 and yb.base.n_wheels == 4
    X = yb.end_effector([0.0, 0.0, 0.0], np.zeros(5))
    assert np.allclose(X[:3, 3], [0.1662 + 0.033, 0.0, 0.0963 + 0.0026 + 0.6546])
    assert np.allclose(yb.chassis_pose([np.pi / 2, 1.0, 2.0])[:3, 3], [1.0, 2.0, 0.0963])


def test_the_mobile_jacobian_is_the_derivative_of_the_pose():
    # Column by column: turn one wheel (through odometry) or one joint by ±h and take
    # log(X⁻¹ X(±h))/(2h), the body twist; J_e = [J_base J_arm] must match (MR §13.5).
    yb = mobile.youbot()
    q, theta, h = np.array([0.4, 0.5, -0.2]), np.array([0.3, -0.4, 0.5, -1.2, 0.2]), 1e-6
    X = yb.end_effector(q, theta)
    J = yb.jacobian(theta)
    assert J.shape == (6, 9)
    for i in range(9):
        cols = []
        for sign in (1, -1):
            e = np.zeros(9)
            e[i] = sign * h
            Xi = yb.end_effector(yb.base.odometry(q, e[:4]), theta + e[4:])
            cols.append(se3.log(se3.inverse(X) @ Xi))
        assert np.allclose((cols[0] - cols[1]) / 2 / h, J[:, i], atol=1e-7), i


def test_a_mobile_manipulator_from_parts():
    yb = mobile.youbot()
    mm = mobile.MobileManipulator(mobile.diff_drive(0.1, 0.2), yb.T_b0, yb.M_0e, yb.B_list[:, :3], 0.1)
    assert mm.jacobian([0.1, 0.2, 0.3]).shape == (6, 5)
    assert np.allclose(mm.B_list, yb.B_list[:, :3])
    with pytest.raises(screwkit.ShapeError, match="theta"):
        mm.jacobian([0.1, 0.2])
    with pytest.raises(screwkit.ScrewkitError):
        mobile.MobileManipulator(yb.base, np.eye(4) * 2, yb.M_0e, yb.B_list)
