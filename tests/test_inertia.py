"""screwkit.inertia: rotational and spatial inertia, single-body dynamics (MR §8.2), against numpy.

References are built here without screwkit: closed forms by summing grids of point masses, Steiner
and rotations by moving the point masses, adjoints and Newton-Euler written out.
"""

import inspect

import numpy as np
import pytest
import screwkit
import screwkit.inertia as inertia
from helpers import random_rotation, random_transform, rodrigues, rot_z


def skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def adjoint(T):
    """[Ad_T] = [[R, 0], [[p]R, R]] (MR Def. 3.20), written out."""
    R, p = T[:3, :3], T[:3, 3]
    ad = np.zeros((6, 6))
    ad[:3, :3] = ad[3:, 3:] = R
    ad[3:, :3] = skew(p) @ R
    return ad


def ad(V):
    """[ad_V] = [[[ω], 0], [[v], [ω]]] (MR eq. 8.38), written out."""
    out = np.zeros((6, 6))
    out[:3, :3] = out[3:, 3:] = skew(V[:3])
    out[3:, :3] = skew(V[3:])
    return out


def point_mass_inertia(masses, points, about=None):
    """Σ m_i (|p_i − q|²·1 − (p_i − q)(p_i − q)ᵀ) with q = `about` (the origin by default): the
    definition (MR eq. 8.24) for point masses."""
    d = points if about is None else points - about
    per_point = np.einsum("ij,ij->i", d, d)[:, None, None] * np.eye(3) - d[:, :, None] * d[:, None, :]
    return np.einsum("i,ijk->jk", masses, per_point)


def midpoints(lo, hi, n):
    h = (hi - lo) / n
    return lo + h * (np.arange(n) + 0.5)


def spatial_by_hand(m, I_b):
    G = np.zeros((6, 6))
    G[:3, :3] = I_b
    G[3:, 3:] = m * np.eye(3)
    return G


def close(a, b, tol):
    """|a − b| ≤ tol relative to the larger of the two (entrywise maximum)."""
    a, b = np.asarray(a), np.asarray(b)
    return np.abs(a - b).max() <= tol * max(np.abs(a).max(), np.abs(b).max(), 1e-300)


def a_body(rng, n=7):
    """Random point masses with their centre of mass at the origin."""
    m = rng.uniform(0.5, 2.0, size=n)
    p = rng.normal(size=(n, 3))
    return m, p - (m @ p) / m.sum()


# ---------------------------------------------------------------- closed forms


def test_box_by_a_grid_of_point_masses():
    m, (a, b, c), n = 2.0, (0.3, 0.5, 0.7), 40
    x, y, z = np.meshgrid(
        midpoints(-a / 2, a / 2, n), midpoints(-b / 2, b / 2, n), midpoints(-c / 2, c / 2, n), indexing="ij"
    )
    points = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    coarse = point_mass_inertia(np.full(len(points), m / len(points)), points)
    assert close(inertia.box(m, a, b, c), coarse, 1e-3)


def test_cylinder_by_a_polar_grid_of_point_masses():
    m, r, h = 1.5, 0.2, 0.9
    rr, th, zz = np.meshgrid(
        midpoints(0, r, 60), midpoints(0, 2 * np.pi, 64), midpoints(-h / 2, h / 2, 40), indexing="ij"
    )
    points = np.stack([(rr * np.cos(th)).ravel(), (rr * np.sin(th)).ravel(), zz.ravel()], axis=1)
    w = rr.ravel()  # the area element r dr dθ
    assert close(inertia.cylinder(m, r, h), point_mass_inertia(m * w / w.sum(), points), 1e-3)


def sphere_points(r, ph, th):
    return np.stack([r * np.sin(ph) * np.cos(th), r * np.sin(ph) * np.sin(th), r * np.cos(ph)], axis=-1).reshape(-1, 3)


def test_sphere_by_a_spherical_grid_of_point_masses():
    m, R = 3.0, 0.4
    rr, ph, th = np.meshgrid(midpoints(0, R, 60), midpoints(0, np.pi, 60), midpoints(0, 2 * np.pi, 64), indexing="ij")
    w = (rr**2 * np.sin(ph)).ravel()  # the volume element r² sin φ dr dφ dθ
    assert close(inertia.sphere(m, R), point_mass_inertia(m * w / w.sum(), sphere_points(rr, ph, th)), 1e-3)


def test_hollow_sphere_by_point_masses_on_the_sphere():
    m, R = 3.0, 0.4
    ph, th = np.meshgrid(midpoints(0, np.pi, 60), midpoints(0, 2 * np.pi, 64), indexing="ij")
    w = np.sin(ph).ravel()  # the area element sin φ dφ dθ
    assert close(inertia.hollow_sphere(m, R), point_mass_inertia(m * w / w.sum(), sphere_points(R, ph, th)), 1e-3)


def test_rod_by_point_masses_on_a_line():
    m, L = 1.2, 2.0
    x = midpoints(-L / 2, L / 2, 200)
    points = np.stack([x, np.zeros_like(x), np.zeros_like(x)], axis=1)
    assert close(inertia.rod(m, L), point_mass_inertia(np.full(len(x), m / len(x)), points), 1e-3)


def test_exact_formulas():
    m, a, b, c, r, h = 1.3, 0.3, 0.5, 0.7, 0.25, 1.1
    cases = [
        (inertia.box(m, a, b, c), m / 12 * np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2])),
        (inertia.cylinder(m, r, h), np.diag([m * (3 * r**2 + h**2) / 12] * 2 + [m * r**2 / 2])),
        (inertia.sphere(m, r), 2 / 5 * m * r**2 * np.eye(3)),
        (inertia.hollow_sphere(m, r), 2 / 3 * m * r**2 * np.eye(3)),
        (inertia.rod(m, h), np.diag([0.0, m * h**2 / 12, m * h**2 / 12])),
    ]
    for got, want in cases:
        assert got.shape == (3, 3) and got.dtype == np.float64
        assert close(got, want, 1e-15)


def test_a_cube_and_a_cylinder_with_height_sqrt3_radius_are_isotropic():
    I_b = inertia.box(6.0, 0.5, 0.5, 0.5)
    assert close(I_b, np.eye(3) * 6.0 * 0.25 / 6, 1e-15)
    J = inertia.cylinder(2.0, 0.3, np.sqrt(3) * 0.3)
    assert close(J, np.eye(3) * 2.0 * 0.09 / 2, 1e-15)


def test_zero_sizes_and_masses_are_allowed():
    assert np.array_equal(inertia.box(0.0, 1.0, 1.0, 1.0), np.zeros((3, 3)))
    assert np.array_equal(inertia.box(12.0, 1.0, 0.0, 0.0), inertia.rod(12.0, 1.0))
    assert np.array_equal(inertia.sphere(1.0, 0.0), np.zeros((3, 3)))


# ---------------------------------------------------------------- Steiner and rotation


def test_steiner_matches_point_mass_sums(rng):
    m, p = a_body(rng)
    I_c = point_mass_inertia(m, p)
    for q in [rng.normal(size=3), np.zeros(3), np.array([10.0, 0.0, 0.0])]:
        assert close(inertia.steiner(I_c, m.sum(), q), point_mass_inertia(m, p, about=q), 1e-13)


def test_steiner_batches_points(rng):
    m, p = a_body(rng)
    I_c, qs = point_mass_inertia(m, p), rng.normal(size=(5, 3))
    out = inertia.steiner(I_c, m.sum(), qs)
    assert out.shape == (5, 3, 3)
    for q, got in zip(qs, out, strict=True):
        assert close(got, point_mass_inertia(m, p, about=q), 1e-13)


def test_rotate_matches_rotated_point_masses(rng):
    m, p = a_body(rng)
    R_bc = random_rotation(rng)
    # {c} shares the origin of {b}: the points in {c} coordinates are R_bcᵀ p
    assert close(inertia.rotate(point_mass_inertia(m, p), R_bc), point_mass_inertia(m, p @ R_bc), 1e-13)


def test_rotate_a_quarter_turn_swaps_the_axes():
    I_b = inertia.box(12.0, 3.0, 1.0, 1.0)
    assert close(inertia.rotate(I_b, rot_z(np.pi / 2)), inertia.box(12.0, 1.0, 3.0, 1.0), 1e-15)


def test_rotate_checks_the_rotation():
    with pytest.raises(screwkit.NotARotationError, match="R: not a rotation"):
        inertia.rotate(np.eye(3), np.diag([1.0, 1.0, -1.0]))
    inertia.rotate(np.eye(3), rodrigues(np.array([0.0, 0.6, 0.8]), 1.0) + 1e-9, tol=1e-6)


# ---------------------------------------------------------------- spatial inertia


def test_spatial_is_the_block_diagonal_matrix():
    I_b = inertia.box(2.0, 0.3, 0.4, 0.5)
    assert np.array_equal(inertia.spatial(2.0, I_b), spatial_by_hand(2.0, I_b))
    assert inertia.spatial(2.0, np.stack([I_b, 2 * I_b])).shape == (2, 6, 6)


def test_transform_is_ad_transpose_g_ad(rng):
    G_b = spatial_by_hand(1.7, inertia.cylinder(1.7, 0.2, 0.6))
    T_ba = random_transform(rng)
    Ad = adjoint(T_ba)
    assert close(inertia.transform(G_b, T_ba), Ad.T @ G_b @ Ad, 1e-14)


def test_transform_agrees_with_steiner_and_rotate(rng):
    m, I_b = 1.7, inertia.box(1.7, 0.2, 0.6, 0.9)
    G_b = inertia.spatial(m, I_b)
    T_ba = random_transform(rng)
    R, p = T_ba[:3, :3], T_ba[:3, 3]
    G_a = inertia.transform(G_b, T_ba)
    r = -R.T @ p  # the centre of mass (the origin of {b}) in {a}
    assert close(G_a[:3, :3], inertia.steiner(inertia.rotate(I_b, R), m, r), 1e-13)
    assert close(G_a[:3, 3:], m * skew(r), 1e-13)
    assert close(G_a[3:, :3], m * skew(r).T, 1e-13)
    assert close(G_a[3:, 3:], m * np.eye(3), 1e-14)
    inertia.check_spatial(G_a)


def test_transform_of_a_pure_translation_is_steiner():
    m, I_b = 2.0, inertia.box(2.0, 0.4, 0.9, 1.3)
    T_ba = np.eye(4)
    T_ba[:3, 3] = p = np.array([0.5, -1.0, 2.0])
    G_a = inertia.transform(inertia.spatial(m, I_b), T_ba)
    assert close(G_a[:3, :3], inertia.steiner(I_b, m, p), 1e-14)
    assert close(G_a[:3, 3:], -m * skew(p), 1e-14)


def test_transform_of_a_pure_rotation_is_rotate(rng):
    m, I_b = 2.0, inertia.box(2.0, 0.4, 0.9, 1.3)
    T_ba = np.eye(4)
    T_ba[:3, :3] = R = random_rotation(rng)
    assert close(inertia.transform(inertia.spatial(m, I_b), T_ba), spatial_by_hand(m, inertia.rotate(I_b, R)), 1e-14)


def test_transform_checks_the_transform():
    with pytest.raises(screwkit.NotATransformError, match="T_ba"):
        inertia.transform(np.eye(6), np.diag([1.0, 1.0, 1.0, 2.0]))


# ---------------------------------------------------------------- single-body dynamics


def test_body_wrench_is_newton_euler_at_the_centre_of_mass(rng):
    # MR eq. 8.40: m_b = I ω̇ + ω × Iω, f_b = m(v̇ + ω × v)
    m, I_b = 1.3, inertia.box(1.3, 0.2, 0.5, 0.3)
    V, Vdot = rng.normal(size=6), rng.normal(size=6)
    w, v, wd, vd = V[:3], V[3:], Vdot[:3], Vdot[3:]
    F = inertia.body_wrench(inertia.spatial(m, I_b), V, Vdot)
    assert close(F, np.r_[I_b @ wd + np.cross(w, I_b @ w), m * (vd + np.cross(w, v))], 1e-14)


def test_body_wrench_reduces_to_newton_and_to_euler():
    m, I_b = 2.5, inertia.box(2.5, 0.3, 0.4, 0.5)
    G = inertia.spatial(m, I_b)
    F = inertia.body_wrench(G, [0, 0, 0, 1.0, -2.0, 3.0], [0, 0, 0, 0.5, 0.1, -9.81])
    assert close(F, [0, 0, 0, m * 0.5, m * 0.1, -m * 9.81], 1e-15)
    w, wd = np.array([3.0, -1.0, 2.0]), np.array([0.2, 0.7, -1.5])
    F = inertia.body_wrench(G, np.r_[w, 0, 0, 0], np.r_[wd, 0, 0, 0])
    assert close(F, np.r_[I_b @ wd + np.cross(w, I_b @ w), 0, 0, 0], 1e-14)


def test_body_wrench_in_any_frame_is_the_formula_and_changes_frame_as_a_wrench(rng):
    G_b = inertia.spatial(1.1, inertia.cylinder(1.1, 0.1, 0.5))
    T_ba = random_transform(rng)
    G_a = inertia.transform(G_b, T_ba)
    V_b, Vdot_b = rng.normal(size=6), rng.normal(size=6)
    Ad_ba = adjoint(T_ba)
    V_a, Vdot_a = np.linalg.solve(Ad_ba, V_b), np.linalg.solve(Ad_ba, Vdot_b)  # V_b = [Ad_T_ba] V_a
    F_a = inertia.body_wrench(G_a, V_a, Vdot_a)
    assert close(F_a, G_a @ Vdot_a - ad(V_a).T @ G_a @ V_a, 1e-13)
    # F_a = [Ad_T_ba]ᵀ F_b (MR eq. 3.95)
    assert close(F_a, Ad_ba.T @ inertia.body_wrench(G_b, V_b, Vdot_b), 1e-12)


def test_body_wrench_batches_twists(rng):
    G = inertia.spatial(1.0, inertia.sphere(1.0, 0.1))
    V, Vdot = rng.normal(size=(4, 6)), rng.normal(size=(4, 6))
    out = inertia.body_wrench(G, V, Vdot)
    assert out.shape == (4, 6)
    for i in range(4):
        assert close(out[i], inertia.body_wrench(G, V[i], Vdot[i]), 0.0)
    assert inertia.body_wrench(G, V, Vdot[0]).shape == (4, 6)


def test_kinetic_energy_is_half_mv2_plus_half_wIw(rng):
    m, I_b = 1.5, inertia.box(1.5, 0.3, 0.6, 0.2)
    V = rng.normal(size=6)
    K = inertia.kinetic_energy(inertia.spatial(m, I_b), V)
    assert isinstance(K, float)
    assert close(K, 0.5 * m * V[3:] @ V[3:] + 0.5 * V[:3] @ I_b @ V[:3], 1e-15)


def test_kinetic_energy_does_not_depend_on_the_frame(rng):
    G_b = inertia.spatial(1.5, inertia.box(1.5, 0.3, 0.6, 0.2))
    T_ba = random_transform(rng)
    V_b = rng.normal(size=6)
    V_a = np.linalg.solve(adjoint(T_ba), V_b)
    assert close(inertia.kinetic_energy(inertia.transform(G_b, T_ba), V_a), inertia.kinetic_energy(G_b, V_b), 1e-13)
    batch = inertia.kinetic_energy(G_b, np.stack([V_b, 2 * V_b]))
    assert batch.shape == (2,) and close(batch[1], 4 * batch[0], 1e-15)


# ---------------------------------------------------------------- validity


def test_check_accepts_real_bodies(rng):
    for I_b in [
        inertia.box(1.0, 0.1, 0.2, 0.3),
        inertia.rod(1.0, 2.0),  # semi-definite
        np.zeros((3, 3)),  # a point mass about itself
        inertia.cylinder(2.0, 1.0, 0.0),  # a disc: on the triangle inequality
        inertia.rotate(inertia.box(1.0, 0.1, 0.2, 0.0), random_rotation(rng)),
        point_mass_inertia(*a_body(rng)),
    ]:
        assert inertia.check(I_b) is None
    inertia.check(np.stack([np.eye(3), inertia.rod(1.0, 1.0)]))


def test_check_refuses_an_asymmetric_matrix():
    I_b = np.eye(3)
    I_b[0, 1] = 0.01
    with pytest.raises(screwkit.ScrewkitError, match=r"I: not symmetric: the largest \|I_ij − I_ji\| is 1\.000e-2"):
        inertia.check(I_b)


def test_check_refuses_a_negative_principal_moment(rng):
    R = random_rotation(rng)
    with pytest.raises(screwkit.ScrewkitError, match=r"not positive semi-definite: .* λ1 = -5\.0000"):
        inertia.check(R @ np.diag([-0.5, 2.0, 2.0]) @ R.T)


def test_check_refuses_a_violated_triangle_inequality():
    with pytest.raises(screwkit.ScrewkitError, match=r"triangle inequality λ1 \+ λ2 ≥ λ3: .* by 5\.000e-1"):
        inertia.check(np.diag([1.0, 2.0, 3.5]))


def test_check_tolerance_is_relative():
    slightly_off = np.diag([1.0, 2.0, 3.0 + 1e-5]) * 1e-4  # fails by 3e-6 relative to its scale
    with pytest.raises(screwkit.ScrewkitError, match="triangle inequality"):
        inertia.check(slightly_off)
    inertia.check(slightly_off, tol=1e-5)
    assert inertia.INERTIA_TOLERANCE == 1e-6


def test_check_names_the_failing_item_of_a_batch():
    with pytest.raises(screwkit.ScrewkitError, match="item 1 of the batch: I: .*triangle"):
        inertia.check(np.stack([np.eye(3), np.diag([1.0, 1.0, 3.0])]))


def valid_spatial(rng):
    return inertia.transform(inertia.spatial(2.0, inertia.box(2.0, 0.3, 0.4, 0.5)), random_transform(rng))


def test_check_spatial_accepts_real_bodies(rng):
    inertia.check_spatial(valid_spatial(rng))
    point = np.eye(4)
    point[:3, 3] = [1.0, 0.0, 0.0]
    assert inertia.check_spatial(inertia.transform(inertia.spatial(3.0, np.zeros((3, 3))), point)) is None
    inertia.check_spatial(inertia.spatial(1.0, inertia.rod(1.0, 1.0)))
    inertia.check_spatial(np.stack([np.eye(6), valid_spatial(rng)]))


def test_check_spatial_refuses_an_asymmetric_matrix(rng):
    G = valid_spatial(rng)
    G[0, 4] += 0.1
    with pytest.raises(screwkit.ScrewkitError, match="G: not symmetric"):
        inertia.check_spatial(G)


def test_check_spatial_refuses_a_non_positive_mass():
    with pytest.raises(screwkit.ScrewkitError, match=r"the mass m = .* -1\.000000e0 must be positive"):
        inertia.check_spatial(np.diag([1.0, 1.0, 1.0, -1.0, -1.0, -1.0]))
    with pytest.raises(screwkit.ScrewkitError, match="must be positive"):
        inertia.check_spatial(np.zeros((6, 6)))


def test_check_spatial_refuses_an_anisotropic_mass_block():
    with pytest.raises(screwkit.ScrewkitError, match=r"lower-right block must be m·1 \(m = 2\.000000e0\)"):
        inertia.check_spatial(np.diag([1.0, 1.0, 1.0, 1.0, 2.0, 3.0]))


def test_check_spatial_refuses_a_symmetric_off_diagonal_block(rng):
    G = valid_spatial(rng)
    G[0, 3] += 0.1
    G[3, 0] += 0.1
    with pytest.raises(screwkit.ScrewkitError, match="upper-right block must be m\\[r\\], skew-symmetric"):
        inertia.check_spatial(G)


def test_check_spatial_refuses_too_little_inertia_about_the_centre_of_mass():
    # A body of 2 kg with its centre of mass at r = (1, 0, 0) has at least m = 2 kg·m² about y and
    # z at the origin: the upper-left block here has only 1.
    m, r = 2.0, np.array([1.0, 0.0, 0.0])
    G = spatial_by_hand(m, np.diag([0.1, 1.0, 1.0]))
    G[:3, 3:], G[3:, :3] = m * skew(r), m * skew(r).T
    with pytest.raises(
        screwkit.ScrewkitError, match=r"about the centre of mass r = \(1\.000000e0, 0\.000000e0, 0\.000000e0\)"
    ):
        inertia.check_spatial(G)
    G[:3, :3] += m * skew(r).T @ skew(r)
    inertia.check_spatial(G)


# ---------------------------------------------------------------- garbage


@pytest.mark.parametrize(
    ("func", "args", "name"),
    [
        (inertia.box, (-1.0, 1.0, 1.0, 1.0), "mass"),
        (inertia.box, (1.0, np.nan, 1.0, 1.0), "a"),
        (inertia.box, (1.0, 1.0, -0.1, 1.0), "b"),
        (inertia.box, (1.0, 1.0, 1.0, np.inf), "c"),
        (inertia.cylinder, (1.0, -1.0, 1.0), "radius"),
        (inertia.cylinder, (1.0, 1.0, np.nan), "height"),
        (inertia.sphere, (np.nan, 1.0), "mass"),
        (inertia.hollow_sphere, (1.0, -np.inf), "radius"),
        (inertia.rod, (1.0, -2.0), "length"),
        (inertia.steiner, (np.eye(3), -1.0, np.zeros(3)), "mass"),
        (inertia.spatial, (np.nan, np.eye(3)), "mass"),
    ],
)
def test_bad_parameters_are_named(func, args, name):
    with pytest.raises(screwkit.ScrewkitError, match=rf"^{name}: must be finite and non-negative"):
        func(*args)


def test_wrong_shapes_and_non_finite_matrices_are_refused():
    with pytest.raises(screwkit.ShapeError, match=r"I: expected shape \(\.\.\., 3, 3\), got \(6, 6\)"):
        inertia.check(np.eye(6))
    with pytest.raises(screwkit.ShapeError, match=r"G: expected shape \(\.\.\., 6, 6\)"):
        inertia.check_spatial(np.eye(3))
    with pytest.raises(screwkit.ShapeError, match="q"):
        inertia.steiner(np.eye(3), 1.0, np.zeros(4))
    one_g = r"G: expected shape \(6, 6\): one spatial inertia, got batch dimensions \[2\]"
    with pytest.raises(screwkit.ShapeError, match=one_g):
        inertia.body_wrench(np.stack([np.eye(6)] * 2), np.zeros(6), np.zeros(6))
    with pytest.raises(screwkit.ShapeError, match="Vdot"):
        inertia.body_wrench(np.eye(6), np.zeros((2, 6)), np.zeros((3, 6)))
    with pytest.raises(screwkit.NonFiniteError, match="I: value NaN"):
        inertia.check(np.full((3, 3), np.nan))
    with pytest.raises(screwkit.NonFiniteError, match="G: value inf"):
        inertia.body_wrench(np.full((6, 6), np.inf), np.zeros(6), np.zeros(6))
    with pytest.raises(screwkit.ScrewkitError, match="tol"):
        inertia.check(np.eye(3), tol=-1.0)


class Opaque:
    pass


GARBAGE = [
    np.nan, np.inf, -np.inf, -1.0, 0.0, 1e308, None, "abc", Opaque(), [1.0, [2.0, 3.0]], [], np.zeros(0),
    np.zeros((0, 3)), np.array(1.0), np.zeros(2), np.zeros(7), np.zeros((3, 4)), np.zeros((2, 2, 2)),
    np.full((3, 3), np.nan), np.full((6, 6), np.inf), np.full(6, np.nan), np.ones((5, 3, 3)) * np.nan,
    np.eye(3) * 1e300, np.eye(6) * -1.0, np.array(["a", "b", "c"]), np.array([1 + 2j, 0, 0]), np.zeros((1, 1, 1, 1, 6)),
]
VALID = {
    "mass": 1.0, "a": 0.1, "b": 0.2, "c": 0.3, "radius": 0.1, "height": 0.2, "length": 0.5, "I": np.eye(3),
    "q": np.zeros(3), "R": np.eye(3), "G": np.eye(6), "G_b": np.eye(6), "T_ba": np.eye(4), "V": np.ones(6),
    "Vdot": np.ones(6),
}
FLOATS = {"mass", "a", "b", "c", "radius", "height", "length"}


@pytest.mark.parametrize("name", [n for n in inertia.__all__ if n != "INERTIA_TOLERANCE"])
def test_every_function_refuses_garbage_cleanly(name):
    # A result or a ScrewkitError, never a panic; float parameters take only floats (anything else
    # is a TypeError from the signature).
    func = getattr(inertia, name)
    params = [p.name for p in inspect.signature(func).parameters.values() if p.default is inspect.Parameter.empty]
    args = [VALID[p] for p in params]
    func(*args)
    for i, p in enumerate(params):
        for g in GARBAGE:
            if p in FLOATS and not isinstance(g, float):
                continue
            try:
                func(*args[:i], g, *args[i + 1 :])
            except screwkit.ScrewkitError:
                pass
