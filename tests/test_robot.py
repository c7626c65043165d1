"""screwkit.Robot and screwkit.robots: construction, validation, FK, Jacobians, statics and
ellipsoids (MR Chapters 4-5), against closed forms and identities computed here."""

import pickle

import numpy as np
import pytest
import screwkit
from helpers import rot_x, rot_z, urdf_path
from screwkit import robots, se3


def planar(lengths):
    """The book's planar nR arm (Example 4.1) from its screw axes: joints about z at the
    cumulative link lengths, end-effector at the end of the last link."""
    x = np.concatenate([[0.0], np.cumsum(lengths)])
    screws = np.array([[0, 0, 1, 0, -xi, 0] for xi in x[:-1]], dtype=float).T
    M = np.eye(4)
    M[0, 3] = x[-1]
    return screwkit.Robot.from_screws(M, screws, name="planar")


def planar_fk(lengths, q):
    """Closed-form planar FK: position Σ l_i (cos, sin)(θ1 + … + θi), heading Σ θ."""
    phi = np.cumsum(q)
    return np.sum(np.array(lengths) * np.cos(phi)), np.sum(np.array(lengths) * np.sin(phi)), phi[-1]


def test_planar_fk_matches_the_closed_form(rng):
    lengths = [1.0, 0.7, 0.4]
    r = planar(lengths)
    for _ in range(100):
        q = rng.uniform(-np.pi, np.pi, 3)
        T = r.fk(q)
        x, y, phi = planar_fk(lengths, q)
        assert np.allclose(T[:3, 3], [x, y, 0.0], atol=1e-14)
        assert np.allclose(T[:3, :3], rot_z(phi), atol=1e-14)
        assert np.allclose(r.fk(q, frame="body"), T, atol=1e-14)


def test_planar_jacobian_matches_the_closed_form(rng):
    # For a planar arm, the body-frame linear velocity of the tip, rotated into {s}, is the
    # derivative of (x, y) in the closed form: ∂x/∂θ_j = −Σ_{i≥j} l_i sin φ_i, ∂y/∂θ_j = Σ_{i≥j} l_i cos φ_i.
    lengths = np.array([1.0, 0.7, 0.4])
    r = planar(lengths)
    q = rng.uniform(-np.pi, np.pi, 3)
    phi = np.cumsum(q)
    dx = np.array([-np.sum(lengths[j:] * np.sin(phi[j:])) for j in range(3)])
    dy = np.array([np.sum(lengths[j:] * np.cos(phi[j:])) for j in range(3)])
    J_b = r.jacobian(q, frame="body")
    R = r.fk(q)[:3, :3]
    v_s = R @ J_b[3:]
    assert np.allclose(v_s[0], dx, atol=1e-14) and np.allclose(v_s[1], dy, atol=1e-14)
    assert np.allclose(J_b[2], 1.0)  # every joint turns the tip about z at unit rate


def test_body_jacobian_is_the_adjoint_of_the_space_jacobian(rng):
    r = robots.load("ur5")
    for _ in range(50):
        q = rng.uniform(-np.pi, np.pi, 6)
        T = r.fk(q)
        assert np.allclose(r.jacobian(q, "body"), se3.adjoint(se3.inverse(T)) @ r.jacobian(q, "space"), atol=1e-13)


def test_jacobian_columns_are_derivatives_of_fk(rng):
    # [V_s] = Ṫ T⁻¹ (MR eq. 3.75): finite differences of FK give each column of J_s.
    r = robots.load("panda")
    q = rng.uniform(r.lower, r.upper)
    J = r.jacobian(q)
    h = 1e-6
    T = r.fk(q)
    for j in range(r.dof):
        dq = np.zeros(r.dof)
        dq[j] = h
        dT = (r.fk(q + dq) - r.fk(q - dq)) / (2 * h)
        twist = dT @ np.linalg.inv(T)
        col = np.array([twist[2, 1], twist[0, 2], twist[1, 0], *twist[:3, 3]])
        assert np.allclose(col, J[:, j], atol=1e-8)


def test_joint_torques_are_the_transposed_jacobian_and_do_the_same_work(rng):
    r = robots.load("ur5")
    q = rng.uniform(-np.pi, np.pi, 6)
    F_b = rng.normal(size=6)
    tau = r.joint_torques(q, F_b, frame="body")
    assert np.allclose(tau, r.jacobian(q, "body").T @ F_b, atol=1e-14)
    # the same wrench expressed in {s} gives the same torques (power is frame-invariant)
    F_s = se3.transform_wrench(r.fk(q), F_b)
    assert np.allclose(r.joint_torques(q, F_s, frame="space"), tau, atol=1e-12)


def test_joint_torques_take_one_wrench_for_all_states_or_one_per_state(rng):
    r = robots.load("ur5")
    qs, wrenches = rng.uniform(-np.pi, np.pi, (5, 6)), rng.normal(size=(5, 6))
    per_state = r.joint_torques(qs, wrenches, frame="body")
    one_for_all = r.joint_torques(qs, wrenches[2], frame="body")
    for k in range(5):
        np.testing.assert_array_equal(per_state[k], r.joint_torques(qs[k], wrenches[k], frame="body"))
        np.testing.assert_array_equal(one_for_all[k], r.joint_torques(qs[k], wrenches[2], frame="body"))
    np.testing.assert_allclose(per_state, np.einsum("kri,kr->ki", r.jacobian(qs, "body"), wrenches), atol=1e-13)
    with pytest.raises(screwkit.ShapeError):
        r.joint_torques(qs, wrenches[:3])
    with pytest.raises(screwkit.NonFiniteError, match="wrench"):
        r.joint_torques(qs[0], [0, 0, np.nan, 0, 0, 0])


def test_link_poses_end_with_the_end_effector(rng):
    r = robots.load("ur5")
    q = rng.uniform(-np.pi, np.pi, 6)
    poses = r.link_poses(q)
    assert poses.shape == (7, 4, 4)
    assert np.allclose(poses[-1], r.fk(q), atol=1e-14)
    # at home, the link poses are the running products of the link frames
    home = r.link_poses(np.zeros(6))
    running = np.eye(4)
    for i, M in enumerate(r.link_frames):
        running = running @ M
        assert np.allclose(home[i], running, atol=1e-14)


def test_ur5_wrist_singularity():
    # θ5 = 0 aligns the axes of joints 4 and 6 (MR §5.3 "wrist singularity"), so J loses rank.
    r = robots.load("ur5")
    q = np.array([0.3, -1.0, 1.2, 0.4, 0.0, 0.7])
    assert r.is_singular(q)
    assert np.linalg.matrix_rank(r.jacobian(q), tol=1e-9) == 5
    q[4] = 0.5
    assert not r.is_singular(q)
    assert r.is_singular(np.array([[0.3, -1.0, 1.2, 0.4, 0.0, 0.7], q])).tolist() == [True, False]


def test_manipulability_of_the_planar_2r_closed_form():
    # For unit links at θ = (θ1, θ2), the tip's linear Jacobian in the plane has det = sin θ2, so
    # the planar A = J Jᵀ has eigenvalues with λ1 λ2 = sin² θ2 and λ1 + λ2 = tr = 2 + 2 + 2cos θ2 … we
    # take tr(JJᵀ) = ‖J‖_F² = (1 + 1 + 2 cos θ2) + 1 = 3 + 2 cos θ2 from the closed-form columns.
    r = robots.load("planar_2r")
    q = np.array([0.4, 1.1])
    e = r.manipulability(q, part="linear", frame="body")
    l1, l2 = e.lengths[:2] ** 2
    assert l1 * l2 == pytest.approx(np.sin(q[1]) ** 2, rel=1e-12)
    assert l1 + l2 == pytest.approx(3 + 2 * np.cos(q[1]), rel=1e-12)
    assert e.lengths[2] == 0.0 and e.volume == 0.0 and np.isinf(e.isotropy)
    f = r.force_ellipsoid(q, part="linear", frame="body")
    assert np.allclose(f.lengths[-2:], 1 / e.lengths[1::-1], rtol=1e-12)
    assert np.isinf(f.lengths[0])


def test_ellipsoid_measures_and_axes(rng):
    r = robots.load("ur5")
    q = rng.uniform(-np.pi, np.pi, 6)
    e = r.manipulability(q, part="angular", frame="space")
    Jw = r.jacobian(q, "space")[:3]
    A = Jw @ Jw.T
    lam = np.sort(np.linalg.eigvalsh(A))[::-1]
    assert np.allclose(e.lengths, np.sqrt(lam), rtol=1e-12)
    assert e.isotropy == pytest.approx(np.sqrt(lam[0] / lam[-1]), rel=1e-10)
    assert e.condition == pytest.approx(lam[0] / lam[-1], rel=1e-10)
    assert e.volume == pytest.approx(np.sqrt(np.prod(lam)), rel=1e-10)
    for k in range(3):  # axes are eigenvectors
        assert np.allclose(A @ e.axes[:, k], lam[k] * e.axes[:, k], atol=1e-12)
    f = r.force_ellipsoid(q, part="angular", frame="space")
    assert np.allclose(np.sort(f.lengths), np.sort(1 / np.sqrt(lam)), rtol=1e-12)
    assert f.volume == pytest.approx(1 / e.volume, rel=1e-10)
    batch = r.manipulability(np.stack([q, q]), part="full")
    assert batch.lengths.shape == (2, 6) and batch.axes.shape == (2, 6, 6) and batch.volume.shape == (2,)


def test_from_dh_standard_and_modified_match_products_of_dh_transforms(rng):
    def tz(d):
        m = np.eye(4)
        m[2, 3] = d
        return m

    def tx(a):
        m = np.eye(4)
        m[0, 3] = a
        return m

    def rz(t):
        m = np.eye(4)
        m[:3, :3] = rot_z(t)
        return m

    def rx(t):
        m = np.eye(4)
        m[:3, :3] = rot_x(t)
        return m

    table = np.array(
        [[0.1, np.pi / 2, 0.3, 0.2], [0.5, 0.0, 0.0, -0.4], [0.0, -np.pi / 2, 0.2, 0.1], [0.05, 0.3, 0.1, 0.0]]
    )
    std = screwkit.Robot.from_dh(table, convention="standard")
    mod = screwkit.Robot.from_dh(table, convention="modified")
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 4)
        t_std, t_mod = np.eye(4), np.eye(4)
        for (a, alpha, d, theta), qi in zip(table, q, strict=True):
            t_std = t_std @ rz(theta + qi) @ tz(d) @ tx(a) @ rx(alpha)
            t_mod = t_mod @ rx(alpha) @ tx(a) @ tz(d) @ rz(theta + qi)
        assert np.allclose(std.fk(q), t_std, atol=1e-14)
        assert np.allclose(mod.fk(q), t_mod, atol=1e-14)
    kinds = ["revolute", "prismatic", "revolute", "revolute"]
    pris = screwkit.Robot.from_dh(table, convention="modified", joint_types=kinds)
    q = np.array([0.1, 0.25, -0.3, 0.2])
    t = np.eye(4)
    for i, ((a, alpha, d, theta), qi) in enumerate(zip(table, q, strict=True)):
        t = t @ rx(alpha) @ tx(a) @ (tz(d + qi) @ rz(theta) if i == 1 else tz(d) @ rz(theta + qi))
    assert np.allclose(pris.fk(q), t, atol=1e-14)


def test_from_screws_body_form_and_validation():
    r = robots.load("ur5")
    again = screwkit.Robot.from_screws(r.home, r.screws_body, frame="body")
    assert np.allclose(again.screws_space, r.screws_space, atol=1e-14)
    with pytest.raises(screwkit.ModelError, match="not a normalised revolute screw axis"):
        screwkit.Robot.from_screws(np.eye(4), np.array([[0, 0, 2, 0, 0, 0]], dtype=float).T)
    with pytest.raises(screwkit.ModelError, match="lower ≤ upper"):
        screwkit.Robot.from_screws(np.eye(4), r.screws_space, lower=np.ones(6), upper=np.zeros(6))
    with pytest.raises(screwkit.ModelError, match="product"):
        screwkit.Robot.from_screws(np.eye(4), r.screws_space, link_frames=r.link_frames)
    with pytest.raises(screwkit.ShapeError, match=r"\(6, n\)"):
        screwkit.Robot.from_screws(np.eye(4), np.zeros((3, 6)))
    with pytest.raises(screwkit.NotARotationError):
        screwkit.Robot.from_screws(np.diag([2.0, 2.0, 2.0, 1.0]), r.screws_space)
    bad = r.inertias.copy()
    bad[2][0, 0] = -1.0
    with pytest.raises(screwkit.ModelError, match="positive semi-definite"):
        screwkit.Robot.from_screws(r.home, r.screws_space, link_frames=r.link_frames, inertias=bad)
    with pytest.raises(screwkit.ShapeError, match=r"q: expected shape \(\.\.\., 6\)"):
        r.fk(np.zeros(5))


def test_robots_pickle_and_print(rng):
    for name in robots.names():
        r = robots.load(name)
        back = pickle.loads(pickle.dumps(r))
        q = rng.uniform(-1, 1, r.dof)
        assert np.array_equal(back.fk(q), r.fk(q))
        assert back.joint_names == r.joint_names and back.name == r.name
        assert (back.link_frames is None) == (r.link_frames is None)
        assert np.array_equal(back.lower, r.lower)
        assert name in repr(r)
    with pytest.raises(screwkit.ScrewkitError, match="ur5"):
        robots.load("r2d2")


def test_batches_stack_and_match_single_calls(rng):
    r = robots.load("panda")
    Q = rng.uniform(r.lower, r.upper, size=(4, 50, 7))
    T = r.fk(Q)
    J = r.jacobian(Q, "body")
    assert T.shape == (4, 50, 4, 4) and J.shape == (4, 50, 6, 7)
    assert np.array_equal(T[2, 17], r.fk(Q[2, 17]))
    assert np.array_equal(J[3, 49], r.jacobian(Q[3, 49], "body"))
    assert r.link_poses(Q).shape == (4, 50, 8, 4, 4)
    assert r.joint_torques(Q, np.ones(6)).shape == (4, 50, 7)
    Q[1, 3, 2] = np.nan
    with pytest.raises(screwkit.NonFiniteError, match="item 53 of the batch"):
        r.fk(Q)


def test_the_book_three_link_robot_keeps_its_unnormalised_axis():
    r = robots.load("three_link")
    assert np.allclose(r.screws_space[:, 0], [1, 0, 1, 0, 1, 0])
    assert r.inertias.shape == (3, 6, 6) and r.link_frames.shape == (4, 4, 4)


# --- velocity and effort limits ------------------------------------------------------------------


def test_urdf_velocity_and_effort_limits_are_kept():
    import xml.etree.ElementTree as ET
    from pathlib import Path

    ur5 = screwkit.Robot.from_urdf(urdf_path("ur_description/urdf/ur5_robot.urdf"), tip="tool0")
    text = Path(urdf_path("ur_description/urdf/ur5_robot.urdf")).read_text()
    limits = {j.get("name"): j.find("limit") for j in ET.fromstring(text).iter("joint") if j.find("limit") is not None}
    expected_effort = [float(limits[n].get("effort")) for n in ur5.joint_names]
    expected_velocity = [float(limits[n].get("velocity")) for n in ur5.joint_names]
    np.testing.assert_array_equal(ur5.effort_limits, expected_effort)
    np.testing.assert_array_equal(ur5.velocity_limits, expected_velocity)


def test_builtin_limits_and_defaults():
    ur5 = robots.load("ur5")
    np.testing.assert_array_equal(ur5.effort_limits, [150.0, 150.0, 150.0, 28.0, 28.0, 28.0])
    assert np.all(robots.load("panda").velocity_limits > 2.0)
    three = robots.load("three_link")
    assert np.all(np.isinf(three.effort_limits)) and np.all(np.isinf(three.velocity_limits))


def test_limits_survive_pickling_and_bad_limits_are_refused():
    r = screwkit.Robot.from_screws(np.eye(4), np.array([[0, 0, 1, 0, 0, 0]], dtype=float).T,
                                   velocity_limits=[2.0], effort_limits=[7.5])
    clone = pickle.loads(pickle.dumps(r))
    assert clone.velocity_limits.tolist() == [2.0] and clone.effort_limits.tolist() == [7.5]
    for bad in ([-1.0], [np.nan], [1.0, 2.0]):
        with pytest.raises(screwkit.ScrewkitError):
            screwkit.Robot.from_screws(np.eye(4), np.array([[0, 0, 1, 0, 0, 0]], dtype=float).T, effort_limits=bad)
