"""Chapter 2: the joint catalogue, Grübler's formula on the book's mechanisms, Pfaffian constraints."""

import numpy as np
import pytest
import screwkit
from screwkit import mechanisms


def test_the_catalogue_is_table_2_1():
    table = {"R": (1, 2, 5), "P": (1, 2, 5), "H": (1, None, 5), "C": (2, None, 4), "U": (2, None, 4), "S": (3, None, 3)}
    for letter, (f, planar, spatial) in table.items():
        j = mechanisms.JOINTS[letter]
        assert (j.freedoms, j.planar_constraints, j.spatial_constraints) == (f, planar, spatial)
        if planar is not None:
            assert f + planar == 3
        assert f + spatial == 6


@pytest.mark.parametrize(
    ("name", "n_links", "joints", "space", "expected"),
    [
        ("four-bar", 4, "RRRR", "planar", 1),
        ("slider-crank", 4, "RRRP", "planar", 1),
        ("planar five-bar", 5, "RRRRR", "planar", 2),
        # 6(14 − 1 − 18) + 6·(2 + 1 + 3): ground, platform and two links per leg (MR Example 2.5)
        ("Stewart-Gough, 6 UPS", 14, "UPS" * 6, "spatial", 6),
        # with SPS legs each leg also spins about its own axis: six internal freedoms
        ("Stewart-Gough, 6 SPS", 14, "SPS" * 6, "spatial", 12),
        # 3 legs of 5 links with 3 R and 4 S, two platforms: 6(17 − 1 − 21) + 9 + 36 (MR Example 2.6);
        # only 3 of the 15 show at the platform, the rest spin links of the parallelograms
        ("Delta", 17, "RRRSSSS" * 3, "spatial", 15),
        # a serial 6R arm: N = 7, J = 6
        ("6R arm", 7, "R" * 6, "spatial", 6),
    ],
)
def test_grubler_on_the_books_mechanisms(name, n_links, joints, space, expected):
    m = mechanisms.dof(n_links, joints, space=space)
    assert m.dof == expected, name
    assert int(m) == expected
    assert m.n_joints == len(joints)
    assert "independent" in m.note


def test_joints_as_freedoms_letters_or_a_mix():
    assert mechanisms.dof(14, [2, 1, 3] * 6, space="spatial").dof == 6
    assert mechanisms.dof(14, ["U", "P", "S"] * 6, space="spatial").dof == 6
    assert mechanisms.dof(14, ["U", 1, "S"] * 6, space="spatial").dof == 6
    assert mechanisms.dof(4, "r r r p").dof == 1


def pin_constraints(q, anchors, arms, offsets):
    """Cranks from ground `anchors` (lengths `arms`, angles q[:k]) pinned to one coupler at (x, y, ψ) = q[k:]."""
    k = len(anchors)
    x, y, psi = q[k:]
    c, s = np.cos(psi), np.sin(psi)
    out = []
    for i, (a, arm, o) in enumerate(zip(anchors, arms, offsets, strict=True)):
        tip = np.array(a) + arm * np.array([np.cos(q[i]), np.sin(q[i])])
        out.extend(tip - (np.array([x, y]) + [c * o - 0.0, s * o]))
    return np.array(out)


def jacobian_rank(f, q, h=1e-6):
    J = np.array([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(len(q))]).T
    return np.linalg.matrix_rank(J, tol=1e-6)


def test_an_overconstrained_parallelogram_moves_although_grubler_says_zero():
    # Three parallel cranks of length 1 from (0, 0), (1, 0), (2, 0), pinned to one coupler at 0, 1, 2
    # along it: N = 5 (ground, 3 cranks, coupler), J = 6 revolute joints.
    assert mechanisms.dof(5, "R" * 6).dof == 0
    # The derivation: q = (θ1, θ2, θ3, x, y, ψ), six loop-closure equations. With equal, parallel
    # cranks the middle crank's constraints repeat the others' (they are dependent): the constraint
    # Jacobian has rank 5, leaving one freedom, the parallelogram's swing.
    theta = 1.1
    q = np.array([theta, theta, theta, np.cos(theta), np.sin(theta), 0.0])
    closure = lambda q: pin_constraints(q, [(0, 0), (1, 0), (2, 0)], [1.0] * 3, [0.0, 1.0, 2.0])  # noqa: E731
    assert np.allclose(closure(q), 0.0)
    assert jacobian_rank(closure, q) == 5  # 6 − 5 = 1 freedom: the true dof
    # Anchor the middle crank elsewhere (at (1.3, 0), its length whatever closes the loop here) and
    # the constraints are independent: the same count (0) is now right, the structure is rigid.
    middle = np.array([np.cos(theta) + 1.0 - 1.3, np.sin(theta)])
    arms = [1.0, float(np.linalg.norm(middle)), 1.0]
    closure2 = lambda q: pin_constraints(q, [(0, 0), (1.3, 0), (2, 0)], arms, [0.0, 1.0, 2.0])  # noqa: E731
    q2 = q.copy()
    q2[1] = np.arctan2(middle[1], middle[0])
    assert np.allclose(closure2(q2), 0.0, atol=1e-12)
    assert jacobian_rank(closure2, q2) == 6


def test_the_planar_four_bar_counted_in_space_is_overconstrained():
    # Spatially the four-bar's joints impose 4 × 5 = 20 constraints on 3 × 6 = 18 freedoms: −2. Its
    # parallel revolute axes make six of them dependent (no motion out of the plane is possible
    # anyway), so it still moves with one freedom, as the planar count says.
    assert mechanisms.dof(4, "RRRR", space="spatial").dof == -2
    assert mechanisms.dof(4, "RRRR", space="planar").dof == 1


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((4, "RRRX"), "unknown joint letter"),
        ((4, "RRRS"), "no planar version"),
        ((4, [1, 1, 1, 0]), "freedoms"),
        ((4, [1, 1, 1, 3]), "freedoms"),
        ((0, "RR"), "ground"),
        ((4, "RRRR", "curved"), "planar"),
    ],
)
def test_bad_mechanisms_are_refused(args, match):
    with pytest.raises(screwkit.ScrewkitError, match=match):
        mechanisms.dof(*args)


def rolling(q):
    # The unicycle / rolling coin, q = (φ, x, y): no sideways velocity, ẋ sin φ − ẏ cos φ = 0.
    return [[0.0, np.sin(q[0]), -np.cos(q[0])]]


def test_the_rolling_constraint_is_nonholonomic():
    c = mechanisms.pfaffian(rolling, [0.3, 1.0, -2.0])
    assert (c.n, c.constraints, c.holonomic, c.nonholonomic, c.lie_rank) == (3, 1, 0, 1, 3)


def test_the_gradient_of_a_function_is_a_holonomic_constraint():
    # Staying on a sphere: q·q̇ = 0 is the derivative of |q|² = const.
    c = mechanisms.pfaffian(lambda q: [q], [0.3, -0.5, 0.8])
    assert (c.constraints, c.holonomic, c.nonholonomic) == (1, 1, 0)


def test_the_four_bar_loop_closure_is_holonomic():
    # MR §2.4: the loop of the four-bar, θ = (θ1, θ2, θ3, θ4), links L1..L4 (ground L4 along x):
    # Σ Lᵢ cos(θ1 + … + θᵢ) = 0, Σ Lᵢ sin(…) = 0, θ1 + … + θ4 = 2π. A(θ) is their Jacobian.
    L = np.array([1.0, 1.5, 1.2, 2.0])

    def A(t):  # noqa: N802
        s = np.cumsum(t)
        rows = [[-sum(L[j] * np.sin(s[j]) for j in range(i, 4)) for i in range(4)],
                [sum(L[j] * np.cos(s[j]) for j in range(i, 4)) for i in range(4)], [1.0, 1.0, 1.0, 1.0]]
        return np.array(rows)

    c = mechanisms.pfaffian(A, [0.5, 1.0, 1.3, 0.7])
    assert (c.n, c.constraints, c.holonomic, c.nonholonomic) == (4, 3, 3, 0)


def test_a_holonomic_and_a_nonholonomic_constraint_together():
    # q = (φ, x, y, z): rolling (nonholonomic) and ż = 0 (holonomic).
    c = mechanisms.pfaffian(lambda q: [[0.0, np.sin(q[0]), -np.cos(q[0]), 0.0], [0, 0, 0, 1.0]], [0.4, 1, -1, 0.5])
    assert (c.constraints, c.holonomic, c.nonholonomic) == (2, 1, 1)


def test_an_exception_in_the_constraint_reaches_the_caller():
    def bad(q):
        raise ZeroDivisionError("inside A")

    with pytest.raises(ZeroDivisionError, match="inside A"):
        mechanisms.pfaffian(bad, [0.0, 0.0, 0.0])
    with pytest.raises(screwkit.ShapeError, match="A"):
        mechanisms.pfaffian(lambda q: np.ones((1, 2)), [0.0, 0.0, 0.0])
    with pytest.raises(screwkit.ScrewkitError, match="callable"):
        mechanisms.pfaffian("not callable", [0.0])  # type: ignore[arg-type]
