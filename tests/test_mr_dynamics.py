"""`screwkit.mr` as a drop-in for the Chapter 8 (dynamics) functions of `modern_robotics` 1.1.1.

Four kinds of evidence:
1. every numeric "Example Input / Output" of the book library's docstrings (core.py, CHAPTER 8),
   copied here verbatim and compared at the precision at which it is printed; the same inputs
   through the package itself, compared with screwkit.mr at 1e-10. The two *Trajectory docstrings
   only plot their results: their example inputs are run through both libraries (1e-9 relative);
2. seeded random states, gravities and tip wrenches for the book's 3-link robot and the UR5, run
   through both libraries (1e-9 relative);
3. the book library's defects (a zero for "no tip forces", integer trajectories, joint angles
   under 1e-6 taken for zero, a float intRes), each test asserting what the package does and what
   screwkit.mr does instead;
4. the shape of what comes back (tuples, array shapes, dtypes) and plain-list inputs.
"""

import functools

import modern_robotics as mr
import numpy as np
import pytest
import screwkit
from screwkit import mr as smr

NAMES = [
    "ad", "InverseDynamics", "MassMatrix", "VelQuadraticForces", "GravityForces", "EndEffectorForces",
    "ForwardDynamics", "EulerStep", "InverseDynamicsTrajectory", "ForwardDynamicsTrajectory",
]

# ---------------------------------------------------------------------------------------------
# the book library's 3-link example robot, copied from its docstrings (core.py, InverseDynamics)
# ---------------------------------------------------------------------------------------------

M01 = np.array([[1, 0, 0, 0],
                [0, 1, 0, 0],
                [0, 0, 1, 0.089159],
                [0, 0, 0, 1]])
M12 = np.array([[0, 0, 1, 0.28],
                [0, 1, 0, 0.13585],
                [-1, 0, 0, 0],
                [0, 0, 0, 1]])
M23 = np.array([[1, 0, 0, 0],
                [0, 1, 0, -0.1197],
                [0, 0, 1, 0.395],
                [0, 0, 0, 1]])
M34 = np.array([[1, 0, 0, 0],
                [0, 1, 0, 0],
                [0, 0, 1, 0.14225],
                [0, 0, 0, 1]])
G1 = np.diag([0.010267, 0.010267, 0.00666, 3.7, 3.7, 3.7])
G2 = np.diag([0.22689, 0.22689, 0.0151074, 8.393, 8.393, 8.393])
G3 = np.diag([0.0494433, 0.0494433, 0.004095, 2.275, 2.275, 2.275])
GLIST = np.array([G1, G2, G3])
MLIST = np.array([M01, M12, M23, M34])
SLIST = np.array([[1, 0, 1, 0, 1, 0],
                  [0, 1, 0, -0.089, 0, 0],
                  [0, 1, 0, -0.089, 0, 0.425]]).T
ROBOT3 = (MLIST, GLIST, SLIST)

# the common example state of the docstrings
THETA = np.array([0.1, 0.1, 0.1])
DTHETA = np.array([0.1, 0.2, 0.3])
DDTHETA = np.array([2, 1.5, 1])
G_DOC = np.array([0, 0, -9.8])
FTIP = np.array([1, 1, 1, 1, 1, 1])
TAU = np.array([0.5, 0.6, 0.7])


def ur5_lists():
    r = screwkit.robots.load("ur5")
    return r.link_frames, r.inertias, r.screws_space


def rel_err(got, ref):
    """max |got - ref| / max(1, max |ref|): relative to the result's scale, absolute below 1."""
    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    assert got.shape == ref.shape, f"shape {got.shape}, expected {ref.shape}"
    return float(np.max(np.abs(got - ref)) / max(1.0, float(np.max(np.abs(ref)))))


def test_every_name_is_there():
    missing = [n for n in NAMES if not callable(getattr(smr, n, None))]
    assert not missing, f"screwkit.mr lacks {missing}"
    assert set(NAMES) <= set(smr.__all__)


def test_the_shipped_three_link_robot_is_the_docstrings_robot():
    # screwkit.robots.load("three_link") and screwkit.mr._three_link() carry the numbers above
    r = screwkit.robots.load("three_link")
    np.testing.assert_array_equal(r.link_frames, MLIST)
    np.testing.assert_array_equal(r.inertias, GLIST)
    np.testing.assert_array_equal(r.screws_space, SLIST)
    for a, b in zip(smr._three_link(), ROBOT3, strict=True):
        np.testing.assert_array_equal(a, b)


# ---------------------------------------------------------------------------------------------
# 1. the documented examples (numbers copied from the docstrings of modern_robotics/core.py 1.1.1)
# ---------------------------------------------------------------------------------------------

# (name, args, documented output, atol). Outputs printed with 8 decimals get atol 1e-8; the
# MassMatrix output is printed with 9 significant digits, its largest entry 2.25433380e+01 to 1e-7
# (the exact value is 22.54333804 to 8 decimals): atol 1e-7; exact decimal outputs 1e-12.
EXAMPLES = [
    # ad docstring: V = [1, 2, 3, 4, 5, 6]
    ("ad", (np.array([1, 2, 3, 4, 5, 6]),),
     np.array([[0, -3, 2, 0, 0, 0],
               [3, 0, -1, 0, 0, 0],
               [-2, 1, 0, 0, 0, 0],
               [0, -6, 5, 0, -3, 2],
               [6, 0, -4, 3, 0, -1],
               [-5, 4, 0, -2, 1, 0]]), 1e-12),
    ("InverseDynamics", (THETA, DTHETA, DDTHETA, G_DOC, FTIP, *ROBOT3),
     np.array([74.69616155, -33.06766016, -3.23057314]), 1e-8),
    ("MassMatrix", (THETA, *ROBOT3),
     np.array([[2.25433380e+01, -3.07146754e-01, -7.18426391e-03],
               [-3.07146754e-01, 1.96850717e+00, 4.32157368e-01],
               [-7.18426391e-03, 4.32157368e-01, 1.91630858e-01]]), 1e-7),
    ("VelQuadraticForces", (THETA, DTHETA, *ROBOT3),
     np.array([0.26453118, -0.05505157, -0.00689132]), 1e-8),
    ("GravityForces", (THETA, G_DOC, *ROBOT3),
     np.array([28.40331262, -37.64094817, -5.4415892]), 1e-8),
    ("EndEffectorForces", (THETA, FTIP, *ROBOT3),
     np.array([1.40954608, 1.85771497, 1.392409]), 1e-8),
    ("ForwardDynamics", (THETA, DTHETA, TAU, G_DOC, FTIP, *ROBOT3),
     np.array([-0.97392907, 25.58466784, -32.91499212]), 1e-8),
    # EulerStep docstring: dt = 0.1; outputs printed with 2 decimals, exact in decimal
    ("EulerStep", (THETA, DTHETA, DDTHETA, 0.1),
     (np.array([0.11, 0.12, 0.13]), np.array([0.3, 0.35, 0.4])), 1e-12),
]
EXAMPLE_IDS = [e[0] for e in EXAMPLES]


def assert_close(got, expected, atol, what=""):
    if isinstance(expected, tuple):
        assert isinstance(got, tuple) and len(got) == len(expected), f"{what}: {type(got)}"
        for i, (g, e) in enumerate(zip(got, expected, strict=True)):
            assert_close(g, e, atol, f"{what}[{i}]")
        return
    g, e = np.asarray(got, dtype=float), np.asarray(expected, dtype=float)
    assert g.shape == e.shape, f"{what}: shape {g.shape}, expected {e.shape}"
    np.testing.assert_allclose(g, e, rtol=0.0, atol=atol, err_msg=what)


def test_every_name_with_a_printed_output_has_an_example():
    # the two *Trajectory docstrings print nothing (they plot): see the tests below
    assert sorted(EXAMPLE_IDS) == sorted(set(NAMES) - {"InverseDynamicsTrajectory", "ForwardDynamicsTrajectory"})


@pytest.mark.parametrize("name, args, expected, atol", EXAMPLES, ids=EXAMPLE_IDS)
def test_documented_example(name, args, expected, atol):
    assert_close(getattr(smr, name)(*args), expected, atol, f"screwkit.mr.{name}")


@pytest.mark.parametrize("name, args, expected, atol", EXAMPLES, ids=EXAMPLE_IDS)
def test_documented_example_parity_with_package(name, args, expected, atol):
    ref = getattr(mr, name)(*args)
    # the package reproduces its own documentation (sanity check of the copied numbers)
    assert_close(ref, expected, atol, f"modern_robotics.{name}")
    assert_close(getattr(smr, name)(*args), ref, 1e-10, f"screwkit.mr.{name} vs modern_robotics.{name}")


@functools.cache
def _id_trajectory_example():
    """The inputs of the InverseDynamicsTrajectory docstring: a quintic joint trajectory (the
    package's Chapter 9 JointTrajectory, method 5) from 0 to pi/2 in Tf = 3 s, N = 1000 points,
    velocities and accelerations by backward differences, Ftipmat all ones."""
    thetastart = np.array([0, 0, 0])
    thetaend = np.array([np.pi / 2, np.pi / 2, np.pi / 2])
    Tf, N, method = 3, 1000, 5
    traj = mr.JointTrajectory(thetastart, thetaend, Tf, N, method)
    thetamat = np.array(traj).copy()
    dthetamat = np.zeros((1000, 3))
    ddthetamat = np.zeros((1000, 3))
    dt = Tf / (N - 1.0)
    for i in range(np.array(traj).shape[0] - 1):
        dthetamat[i + 1, :] = (thetamat[i + 1, :] - thetamat[i, :]) / dt
        ddthetamat[i + 1, :] = (dthetamat[i + 1, :] - dthetamat[i, :]) / dt
    g = np.array([0, 0, -9.8])
    Ftipmat = np.ones((N, 6))
    return thetamat, dthetamat, ddthetamat, g, Ftipmat


@functools.cache
def _package_id_trajectory():
    """The package's torques for the documented trajectory (1000 calls, ~1.5 s: computed once)."""
    return mr.InverseDynamicsTrajectory(*_id_trajectory_example(), *ROBOT3)


# Rows of that trajectory whose joint angles are all below 1e-6 (rows 1-3: 1.6e-8, 1.3e-7, 4.2e-7
# rad). There the package's MatrixExp6 takes each joint's rotation for the identity (its NearZero
# test, the Chapter 3 tiny-angle defect of test_mr_defects.py), and its torques are off by up to
# 7e-5: see test_tiny_angles_in_the_documented_trajectory below.
TINY_ROWS = [1, 2, 3]


def test_inverse_dynamics_trajectory_documented_example():
    args = (*_id_trajectory_example(), *ROBOT3)
    thetamat = args[0]
    ref = _package_id_trajectory()
    assert np.flatnonzero((np.abs(thetamat).max(axis=1) < 1e-6) & (np.abs(thetamat).max(axis=1) > 0)).tolist() == \
        TINY_ROWS
    got = smr.InverseDynamicsTrajectory(*args)
    assert isinstance(got, np.ndarray) and got.shape == ref.shape == (1000, 3) and got.dtype == np.float64
    rows = np.setdiff1d(np.arange(1000), TINY_ROWS)
    assert rel_err(got[rows], ref[rows]) <= 1e-9
    # what the docstring's plot shows: the torques stay within its y-limits (-40, 120)
    assert -40.0 < got.min() and got.max() < 120.0
    # and each row is InverseDynamics of that row
    i = 637
    np.testing.assert_allclose(got[i], smr.InverseDynamics(*(a[i] for a in args[:3]), args[3], args[4][i], *ROBOT3),
                               rtol=0.0, atol=1e-12)


def test_tiny_angles_in_the_documented_trajectory():
    """In rows 1-3 of the documented trajectory all angles are s (1, 1, 1) with s < 1e-6. The
    reference: the package's own InverseDynamics at s' = h, 2h, 3h (h = 1e-5, where its MatrixExp6
    is exact to rounding) along the same direction, extrapolated to s by the quadratic through
    those three points (the torque is analytic in s; the cubic remainder is ~1e-13 here)."""
    thetamat, dthetamat, ddthetamat, g, Ftipmat = _id_trajectory_example()
    h = 1e-5
    nodes = np.array([h, 2 * h, 3 * h])
    for i in TINY_ROWS:
        s = thetamat[i, 0]
        np.testing.assert_array_equal(thetamat[i], s)   # a point on the line s (1, 1, 1)
        rest = (dthetamat[i], ddthetamat[i], g, Ftipmat[i], *ROBOT3)
        values = np.array([mr.InverseDynamics(np.full(3, x), *rest) for x in nodes])
        weights = np.array([np.prod([(s - nodes[m]) / (nodes[j] - nodes[m]) for m in range(3) if m != j])
                            for j in range(3)])
        expected = weights @ values
        got = smr.InverseDynamics(thetamat[i], *rest)
        pkg = mr.InverseDynamics(thetamat[i], *rest)
        assert np.max(np.abs(got - expected)) < 1e-11, f"row {i}: {got - expected}"
        # measured: the package is off by 2.6e-6, 2.0e-5, 6.9e-5 in tau_1 on rows 1, 2, 3
        assert np.max(np.abs(pkg - expected)) > 1e-6, f"row {i}: {pkg - expected}"
    # the same rows through the trajectory functions
    ours = smr.InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, g, Ftipmat, *ROBOT3)
    theirs = _package_id_trajectory()
    assert np.max(np.abs(ours[TINY_ROWS] - theirs[TINY_ROWS])) > 1e-6


# the inputs of the ForwardDynamicsTrajectory docstring
FD_TAUMAT = np.array([[3.63, -6.58, -5.57], [3.74, -5.55, -5.5],
                      [4.31, -0.68, -5.19], [5.18, 5.63, -4.31],
                      [5.85, 8.17, -2.59], [5.78, 2.79, -1.7],
                      [4.99, -5.3, -1.19], [4.08, -9.41, 0.07],
                      [3.56, -10.1, 0.97], [3.49, -9.41, 1.23]])
FD_FTIPMAT = np.ones((np.array(FD_TAUMAT).shape[0], 6))
FD_DT = 0.1
FD_INTRES = 8


def test_forward_dynamics_trajectory_documented_example():
    args = (THETA, DTHETA, FD_TAUMAT, G_DOC, FD_FTIPMAT, *ROBOT3, FD_DT, FD_INTRES)
    ref = mr.ForwardDynamicsTrajectory(*args)
    got = smr.ForwardDynamicsTrajectory(*args)
    assert isinstance(got, tuple) and len(got) == 2
    for g, r, what in zip(got, ref, ("thetamat", "dthetamat"), strict=True):
        assert isinstance(g, np.ndarray) and g.shape == r.shape == (10, 3) and g.dtype == np.float64, what
        assert rel_err(g, r) <= 1e-9, what
    # row 0 is the initial state; the docstring's plot has y-limits (-12, 10)
    np.testing.assert_array_equal(got[0][0], THETA)
    np.testing.assert_array_equal(got[1][0], DTHETA)
    assert -12.0 < min(got[0].min(), got[1].min()) and max(got[0].max(), got[1].max()) < 10.0


# ---------------------------------------------------------------------------------------------
# 2. parity with the package on seeded random inputs
# ---------------------------------------------------------------------------------------------

# States per robot. The package is slow (one UR5 InverseDynamics ~2.5 ms; MassMatrix is n of them,
# ForwardDynamics 2n + 3), so the O(n) calls get more states than MassMatrix and ForwardDynamics.
N_CHEAP = 300
N_DEAR = 60

ROBOTS = {"three_link": lambda: ROBOT3, "ur5": ur5_lists}


def random_state(rng, n):
    return dict(
        theta=rng.uniform(-np.pi, np.pi, n),
        dtheta=rng.uniform(-2.0, 2.0, n),
        ddtheta=rng.uniform(-5.0, 5.0, n),
        tau=rng.uniform(-20.0, 20.0, n),
        g=rng.normal(size=3) * 10.0 ** rng.uniform(-1.0, 1.3),   # any direction, 0.1 .. 20 m/s^2
        Ftip=rng.normal(size=6) * 5.0,
    )


# name -> (arguments from a state, states)
RANDOM_CALLS = {
    "InverseDynamics": (lambda s: (s["theta"], s["dtheta"], s["ddtheta"], s["g"], s["Ftip"]), N_CHEAP),
    "VelQuadraticForces": (lambda s: (s["theta"], s["dtheta"]), N_CHEAP),
    "GravityForces": (lambda s: (s["theta"], s["g"]), N_CHEAP),
    "EndEffectorForces": (lambda s: (s["theta"], s["Ftip"]), N_CHEAP),
    "MassMatrix": (lambda s: (s["theta"],), N_DEAR),
    "ForwardDynamics": (lambda s: (s["theta"], s["dtheta"], s["tau"], s["g"], s["Ftip"]), N_DEAR),
}


@pytest.mark.parametrize("robot", sorted(ROBOTS))
@pytest.mark.parametrize("name", sorted(RANDOM_CALLS))
def test_random_parity_with_package(name, robot):
    lists = ROBOTS[robot]()
    n = np.shape(lists[2])[1]
    make_args, count = RANDOM_CALLS[name]
    rng = np.random.default_rng(80000 + 10 * sorted(RANDOM_CALLS).index(name) + sorted(ROBOTS).index(robot))
    worst, worst_state = 0.0, None
    for _ in range(count):
        state = random_state(rng, n)
        args = (*make_args(state), *lists)
        err = rel_err(getattr(smr, name)(*args), getattr(mr, name)(*args))
        if err > worst:
            worst, worst_state = err, state
    assert worst <= 1e-9, f"{name} on {robot}: relative error {worst:.3e} at {worst_state}"


def test_random_parity_ad_and_euler_step():
    rng = np.random.default_rng(80100)
    for _ in range(1000):
        V = rng.normal(size=6) * 3.0
        np.testing.assert_allclose(smr.ad(V), mr.ad(V), rtol=0.0, atol=1e-15)
        n = int(rng.integers(1, 8))
        th, dth, ddth = rng.normal(size=(3, n))
        dt = rng.uniform(1e-4, 0.5)
        assert_close(smr.EulerStep(th, dth, ddth, dt), mr.EulerStep(th, dth, ddth, dt), 1e-15)


@pytest.mark.parametrize("robot", sorted(ROBOTS))
def test_random_trajectory_parity_with_package(robot):
    lists = ROBOTS[robot]()
    n = np.shape(lists[2])[1]
    rng = np.random.default_rng(80200 + sorted(ROBOTS).index(robot))
    N = 25
    thetamat, dthetamat, ddthetamat = rng.uniform(-2.0, 2.0, (3, N, n))
    g = rng.normal(size=3) * 5.0
    Ftipmat = rng.normal(size=(N, 6))
    args = (thetamat, dthetamat, ddthetamat, g, Ftipmat, *lists)
    assert rel_err(smr.InverseDynamicsTrajectory(*args), mr.InverseDynamicsTrajectory(*args)) <= 1e-9

    # a short simulation: small torques about the gravity-holding ones, so the motion stays tame
    N = 8
    theta0 = rng.uniform(-2.0, 2.0, n)
    hold = mr.GravityForces(theta0, g, *lists)
    taumat = hold + rng.normal(size=(N, n)) * 0.1
    Ftipmat = rng.normal(size=(N, 6)) * 0.1
    args = (theta0, rng.normal(size=n) * 0.2, taumat, g, Ftipmat, *lists, 0.02, 4)
    got, ref = smr.ForwardDynamicsTrajectory(*args), mr.ForwardDynamicsTrajectory(*args)
    for a, b, what in zip(got, ref, ("thetamat", "dthetamat"), strict=True):
        assert rel_err(a, b) <= 1e-9, what


# ---------------------------------------------------------------------------------------------
# 3. the book library's defects, and what screwkit.mr does instead
# ---------------------------------------------------------------------------------------------

def _short_trajectory(rng, N=6, n=3):
    return rng.uniform(-1.5, 1.5, (3, N, n))


def test_zero_for_no_tip_forces_inverse_dynamics_trajectory():
    """The docstring: "If there are no tip forces the user should input a zero and a zero matrix
    will be used". The package then indexes np.array(0).T[:, i] and fails."""
    thetamat, dthetamat, ddthetamat = _short_trajectory(np.random.default_rng(80300))
    N = thetamat.shape[0]
    with pytest.raises(IndexError):
        mr.InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, G_DOC, 0, *ROBOT3)
    got = smr.InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, G_DOC, 0, *ROBOT3)
    explicit = smr.InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, G_DOC, np.zeros((N, 6)), *ROBOT3)
    np.testing.assert_array_equal(got, explicit)
    # ... which is what the package computes when given the zero matrix explicitly
    ref = mr.InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, G_DOC, np.zeros((N, 6)), *ROBOT3)
    assert rel_err(got, ref) <= 1e-10
    # 0.0 is a zero too; another scalar is refused (it is neither zero nor N x 6)
    np.testing.assert_array_equal(
        smr.InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, G_DOC, 0.0, *ROBOT3), explicit)
    with pytest.raises(screwkit.ShapeError, match="Ftipmat"):
        smr.InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, G_DOC, 1, *ROBOT3)


def test_zero_for_no_tip_forces_forward_dynamics_trajectory():
    """The same docstring sentence in ForwardDynamicsTrajectory, the same IndexError."""
    N = len(FD_TAUMAT)
    with pytest.raises(IndexError):
        mr.ForwardDynamicsTrajectory(THETA, DTHETA, FD_TAUMAT, G_DOC, 0, *ROBOT3, FD_DT, FD_INTRES)
    got = smr.ForwardDynamicsTrajectory(THETA, DTHETA, FD_TAUMAT, G_DOC, 0, *ROBOT3, FD_DT, FD_INTRES)
    explicit = smr.ForwardDynamicsTrajectory(THETA, DTHETA, FD_TAUMAT, G_DOC, np.zeros((N, 6)), *ROBOT3, FD_DT,
                                             FD_INTRES)
    ref = mr.ForwardDynamicsTrajectory(THETA, DTHETA, FD_TAUMAT, G_DOC, np.zeros((N, 6)), *ROBOT3, FD_DT, FD_INTRES)
    for a, b, r in zip(got, explicit, ref, strict=True):
        np.testing.assert_array_equal(a, b)
        assert rel_err(a, r) <= 1e-9
    with pytest.raises(screwkit.ShapeError, match="Ftipmat"):
        smr.ForwardDynamicsTrajectory(THETA, DTHETA, FD_TAUMAT, G_DOC, 2.0, *ROBOT3, FD_DT, FD_INTRES)


def test_integer_trajectory_gives_truncated_integer_torques():
    """The package allocates its result as a copy of thetamat, so an integer thetamat gives an
    integer result: each torque truncated toward zero."""
    rng = np.random.default_rng(80400)
    N = 20
    thetamat, dthetamat, ddthetamat = rng.integers(-3, 4, (3, N, 3))
    Ftipmat = rng.integers(-2, 3, (N, 6))
    as_float = [np.asarray(a, dtype=float) for a in (thetamat, dthetamat, ddthetamat, Ftipmat)]

    ref_int = mr.InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, G_DOC, Ftipmat, *ROBOT3)
    ref_float = mr.InverseDynamicsTrajectory(*as_float[:3], G_DOC, as_float[3], *ROBOT3)
    assert np.issubdtype(ref_int.dtype, np.integer)
    assert ref_float.dtype == np.float64
    assert not np.array_equal(ref_int, ref_float)
    np.testing.assert_array_equal(ref_int, np.trunc(ref_float))   # truncated, not rounded
    assert np.max(np.abs(ref_int - ref_float)) > 0.5              # errors of order one torque unit

    got = smr.InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, G_DOC, Ftipmat, *ROBOT3)
    assert got.dtype == np.float64
    assert rel_err(got, ref_float) <= 1e-10

    # the result's dtype follows thetamat alone: integer positions with float rates still truncate
    mixed = mr.InverseDynamicsTrajectory(thetamat, *as_float[1:3], G_DOC, as_float[3], *ROBOT3)
    assert np.issubdtype(mixed.dtype, np.integer)
    np.testing.assert_array_equal(mixed, np.trunc(ref_float))
    got_mixed = smr.InverseDynamicsTrajectory(thetamat, *as_float[1:3], G_DOC, as_float[3], *ROBOT3)
    assert got_mixed.dtype == np.float64 and rel_err(got_mixed, ref_float) <= 1e-10


def test_integer_torques_in_forward_dynamics_trajectory_are_fine_in_both():
    """ForwardDynamicsTrajectory casts its results to float (thetamat = taumat.copy().astype(float)):
    integer torques, and integer initial states, are no defect there. Both libraries agree."""
    taumat = np.array([[4, -7, -6], [4, -6, -5], [4, -1, -5], [5, 6, -4], [6, 8, -3]])
    ftip = np.ones((5, 6), dtype=int)
    theta0, dtheta0 = np.array([0, 1, 0]), np.array([0, 0, 1])
    ref_int = mr.ForwardDynamicsTrajectory(theta0, dtheta0, taumat, G_DOC, ftip, *ROBOT3, FD_DT, FD_INTRES)
    ref_float = mr.ForwardDynamicsTrajectory(theta0.astype(float), dtheta0.astype(float), taumat.astype(float),
                                             G_DOC, ftip.astype(float), *ROBOT3, FD_DT, FD_INTRES)
    got = smr.ForwardDynamicsTrajectory(theta0, dtheta0, taumat, G_DOC, ftip, *ROBOT3, FD_DT, FD_INTRES)
    for a, r_int, r_float in zip(got, ref_int, ref_float, strict=True):
        assert r_int.dtype == np.float64 and a.dtype == np.float64
        np.testing.assert_array_equal(r_int, r_float)
        assert rel_err(a, r_float) <= 1e-9


def test_float_integration_resolution():
    """The package passes intRes to range(): 8.0 raises TypeError. screwkit.mr takes an integral
    float as that integer, and refuses a fractional one (rather than truncating 2.5 to 2)."""
    args = (THETA, DTHETA, FD_TAUMAT, G_DOC, FD_FTIPMAT, *ROBOT3, FD_DT)
    with pytest.raises(TypeError):
        mr.ForwardDynamicsTrajectory(*args, 8.0)
    ref = mr.ForwardDynamicsTrajectory(*args, 8)
    got = smr.ForwardDynamicsTrajectory(*args, 8.0)
    for a, r in zip(got, ref, strict=True):
        assert rel_err(a, r) <= 1e-9
    with pytest.raises(TypeError):
        mr.ForwardDynamicsTrajectory(*args, 2.5)
    with pytest.raises(screwkit.ScrewkitError, match="intRes"):
        smr.ForwardDynamicsTrajectory(*args, 2.5)


def test_zero_integration_resolution():
    """intRes = 0: the package silently returns the initial state in every row (its inner loop
    never runs); screwkit.mr refuses it."""
    args = (THETA, DTHETA, FD_TAUMAT, G_DOC, FD_FTIPMAT, *ROBOT3, FD_DT)
    thetamat, dthetamat = mr.ForwardDynamicsTrajectory(*args, 0)
    np.testing.assert_array_equal(thetamat, np.tile(THETA, (len(FD_TAUMAT), 1)))
    np.testing.assert_array_equal(dthetamat, np.tile(DTHETA, (len(FD_TAUMAT), 1)))
    with pytest.raises(screwkit.ScrewkitError, match="intRes"):
        smr.ForwardDynamicsTrajectory(*args, 0)


# ---------------------------------------------------------------------------------------------
# 4. what comes back, and what goes in
# ---------------------------------------------------------------------------------------------

def _is_float_array(x, shape):
    return isinstance(x, np.ndarray) and x.shape == shape and x.dtype == np.float64


def test_return_structure():
    assert _is_float_array(smr.ad([1, 2, 3, 4, 5, 6]), (6, 6))
    assert _is_float_array(smr.InverseDynamics(THETA, DTHETA, DDTHETA, G_DOC, FTIP, *ROBOT3), (3,))
    assert _is_float_array(smr.MassMatrix(THETA, *ROBOT3), (3, 3))
    assert _is_float_array(smr.VelQuadraticForces(THETA, DTHETA, *ROBOT3), (3,))
    assert _is_float_array(smr.GravityForces(THETA, G_DOC, *ROBOT3), (3,))
    assert _is_float_array(smr.EndEffectorForces(THETA, FTIP, *ROBOT3), (3,))
    assert _is_float_array(smr.ForwardDynamics(THETA, DTHETA, TAU, G_DOC, FTIP, *ROBOT3), (3,))
    out = smr.EulerStep(THETA, DTHETA, DDTHETA, 0.1)
    assert isinstance(out, tuple) and len(out) == 2 and all(_is_float_array(o, (3,)) for o in out)
    N = 4
    traj = np.tile(THETA, (N, 1))
    assert _is_float_array(smr.InverseDynamicsTrajectory(traj, traj, traj, G_DOC, 0, *ROBOT3), (N, 3))
    out = smr.ForwardDynamicsTrajectory(THETA, DTHETA, np.zeros((N, 3)), G_DOC, 0, *ROBOT3, 0.01, 2)
    assert isinstance(out, tuple) and len(out) == 2 and all(_is_float_array(o, (N, 3)) for o in out)
    # one row: N = 1 is just the initial state
    out = smr.ForwardDynamicsTrajectory(THETA, DTHETA, np.zeros((1, 3)), G_DOC, 0, *ROBOT3, 0.01, 2)
    np.testing.assert_array_equal(out[0], [THETA])
    np.testing.assert_array_equal(out[1], [DTHETA])


def test_integer_input_gives_float64():
    assert smr.ad(np.array([1, 2, 3, 4, 5, 6])).dtype == np.float64
    assert smr.EulerStep(np.array([1, 2]), np.array([0, 1]), np.array([1, 1]), 1)[0].dtype == np.float64
    m_int = MLIST.round().astype(int)  # an integer robot description is fine too (a different robot)
    assert smr.MassMatrix(np.array([0, 1, 0]), m_int, GLIST, SLIST.astype(int)).dtype == np.float64


def test_plain_python_lists_are_accepted():
    lists = (MLIST.tolist(), GLIST.tolist(), SLIST.tolist())
    cases = [
        ("ad", ([1, 2, 3, 4, 5, 6],)),
        ("InverseDynamics", (THETA.tolist(), DTHETA.tolist(), DDTHETA.tolist(), G_DOC.tolist(), FTIP.tolist(),
                             *lists)),
        ("MassMatrix", (THETA.tolist(), *lists)),
        ("VelQuadraticForces", (THETA.tolist(), DTHETA.tolist(), *lists)),
        ("GravityForces", (THETA.tolist(), G_DOC.tolist(), *lists)),
        ("EndEffectorForces", (THETA.tolist(), FTIP.tolist(), *lists)),
        ("ForwardDynamics", (THETA.tolist(), DTHETA.tolist(), TAU.tolist(), G_DOC.tolist(), FTIP.tolist(),
                             *lists)),
        ("EulerStep", (THETA.tolist(), DTHETA.tolist(), DDTHETA.tolist(), 0.1)),
        ("InverseDynamicsTrajectory", ([THETA.tolist()] * 3, [DTHETA.tolist()] * 3, [DDTHETA.tolist()] * 3,
                                       G_DOC.tolist(), [FTIP.tolist()] * 3, *lists)),
        ("ForwardDynamicsTrajectory", (THETA.tolist(), DTHETA.tolist(), FD_TAUMAT[:3].tolist(), G_DOC.tolist(),
                                       FD_FTIPMAT[:3].tolist(), *lists, FD_DT, FD_INTRES)),
    ]
    assert sorted(c[0] for c in cases) == sorted(NAMES)
    for name, args in cases:
        got = getattr(smr, name)(*args)
        arr_args = tuple(np.array(a, dtype=float) if isinstance(a, list) else a for a in args)
        ref = getattr(mr, name)(*arr_args)
        if isinstance(ref, tuple):
            assert isinstance(got, tuple)
            for a, r in zip(got, ref, strict=True):
                assert rel_err(a, r) <= 1e-9, name
        else:
            assert rel_err(got, ref) <= 1e-10, name


def test_bad_input_is_refused():
    with pytest.raises(screwkit.ShapeError):
        smr.InverseDynamics([0.1, 0.2], DTHETA, DDTHETA, G_DOC, FTIP, *ROBOT3)   # two angles, three joints
    with pytest.raises(screwkit.ShapeError):
        smr.GravityForces(THETA, [0, -9.8], *ROBOT3)
    with pytest.raises(screwkit.ShapeError):
        smr.EndEffectorForces(THETA, [1, 1, 1], *ROBOT3)
    with pytest.raises(screwkit.ShapeError):
        smr.MassMatrix(THETA, MLIST[:3], GLIST, SLIST)   # n frames instead of n + 1
    with pytest.raises(screwkit.ShapeError):
        smr.ad([1, 2, 3])
    with pytest.raises(screwkit.NonFiniteError):
        smr.ForwardDynamics(THETA, [0.1, np.nan, 0.3], TAU, G_DOC, FTIP, *ROBOT3)
    with pytest.raises(screwkit.ShapeError):
        smr.InverseDynamicsTrajectory(np.zeros((3, 3)), np.zeros((4, 3)), np.zeros((3, 3)), G_DOC, 0, *ROBOT3)
    with pytest.raises(screwkit.ShapeError):
        smr.ForwardDynamicsTrajectory(THETA, DTHETA, np.zeros((3, 2)), G_DOC, 0, *ROBOT3, 0.1, 1)
    # a negative mass is no spatial inertia: the core refuses it, but the book computes with it,
    # and so does screwkit.mr, with a warning (test_mr_course.py)
    bad_g = GLIST.copy()
    bad_g[1, 3, 3] = -1.0
    with pytest.raises(screwkit.ModelError):
        screwkit._core.robot_from_lists(MLIST, bad_g, SLIST)
    with pytest.warns(screwkit.ScrewkitWarning, match="Glist entry is not a symmetric positive semi-definite"):
        ours = smr.MassMatrix(THETA, MLIST, bad_g, SLIST)
    np.testing.assert_allclose(ours, mr.MassMatrix(THETA, MLIST, bad_g, SLIST), rtol=1e-10, atol=1e-12)


def test_lists_changed_in_place_are_never_served_from_the_cache():
    # screwkit.mr keeps the last robot built from (Mlist, Glist, Slist) and reuses it when the same
    # values come again; the same arrays modified in place must give the new answer.
    ur5 = screwkit.robots.load("ur5")
    Mlist, Glist, Slist = ur5.link_frames.copy(), ur5.inertias.copy(), ur5.screws_space.copy()
    q, g, f = np.full(6, 0.3), np.array([0.0, 0.0, -9.81]), np.ones(6)
    before = smr.InverseDynamics(q, q, q, g, f, Mlist, Glist, Slist)
    assert np.allclose(before, mr.InverseDynamics(q, q, q, g, f, Mlist, Glist, Slist), rtol=1e-9)
    Glist[2] *= 2.0
    Mlist[3][:3, 3] += 0.01
    Slist[3, 1] -= 1e-3
    after = smr.InverseDynamics(q, q, q, g, f, Mlist, Glist, Slist)
    assert not np.allclose(after, before)
    assert np.allclose(after, mr.InverseDynamics(q, q, q, g, f, Mlist, Glist, Slist), rtol=1e-9)


def test_lists_that_are_not_real_numbers_skip_the_cache():
    # The cache compares the lists' dtype, shape and bytes: the same values as complex numbers, or
    # a list that is no array at all, go to the core, which refuses them, even right after the real
    # lists were cached.
    smr.MassMatrix(THETA, MLIST, GLIST, SLIST)
    with pytest.raises(screwkit.ScrewkitError, match="complex"):
        smr.MassMatrix(THETA, MLIST, np.asarray(GLIST, dtype=complex), SLIST)
    with pytest.raises(screwkit.ScrewkitError):
        smr.MassMatrix(THETA, MLIST, [GLIST[0], GLIST[1][:3]], SLIST)
    assert np.allclose(smr.MassMatrix(THETA, MLIST, GLIST, SLIST), mr.MassMatrix(THETA, MLIST, GLIST, SLIST))


def _forms(a):
    """The same values as users pass them: arrays in C and Fortran order and as a strided view,
    lists of arrays, nested lists and tuples."""
    a = np.asarray(a, dtype=float)
    wide = np.zeros(a.shape[:-1] + (2 * a.shape[-1],))
    wide[..., ::2] = a
    return [a, np.asfortranarray(a), wide[..., ::2], list(a), a.tolist(), tuple(map(tuple, a.reshape(len(a), -1))) if
            a.ndim == 2 else [tuple(x) for x in a.tolist()]]


def test_the_lists_key_matches_every_form_of_the_same_values_and_nothing_else():
    # `_core.ListsKey` is what `mr._robot` compares to reuse its last robot: a match must mean the
    # same shapes and the same values bit for bit, whatever containers carry them.
    from hypothesis import given, settings
    from hypothesis import strategies as st
    ur5 = screwkit.robots.load("ur5")
    lists = [ur5.link_frames, ur5.inertias, ur5.screws_space]
    key = screwkit._core.lists_key(*lists)
    for m in _forms(lists[0]):
        for g in _forms(lists[1])[::2]:
            for s in _forms(lists[2]):
                assert key.same(m, g, s)

    @settings(max_examples=60, deadline=None)
    @given(which=st.integers(0, 2), at=st.integers(0, 10_000), form=st.integers(0, 5),
           change=st.sampled_from(["next float", "sign", "plus 2", "nan"]))
    def one_value_changed(which, at, form, change):
        changed = [x.copy() for x in lists]
        flat = changed[which].reshape(-1)
        x = flat[at % flat.size]
        flat[at % flat.size] = {"next float": np.nextafter(x, np.inf), "sign": -x, "plus 2": x + 2.0,
                                "nan": np.nan}[change]
        args = list(lists)
        args[which] = _forms(changed[which])[form]
        assert not key.same(*args)

    one_value_changed()
    # Shapes count: the same values in another shape, a list cut short, a ragged list.
    assert not key.same(lists[0], lists[1], lists[2].reshape(-1))
    assert not key.same(lists[0], lists[1], lists[2].T)
    assert not key.same(lists[0][:6], lists[1], lists[2])
    assert not key.same(lists[0], lists[1], lists[2].tolist() + [[0.0] * 6])
    zero = np.zeros((2, 2))
    assert not screwkit._core.lists_key(zero, zero, zero).same(zero, zero, -zero)   # -0.0 is not 0.0
    for ragged in ([[1.0, 2.0], [3.0]], [[1.0, 2.0], 3.0], [3.0, [1.0, 2.0]], [np.zeros(2), np.zeros(3)]):
        assert screwkit._core.lists_key(ragged, zero, zero) is None
    # Other numbers are left to numpy's key (mr._ArrayKey).
    for other in (zero.astype(np.float32), zero.astype(int), zero.astype(complex), [[True, False]], "ab"):
        assert screwkit._core.lists_key(other, zero, zero) is None


def test_the_cache_serves_every_form_of_the_lists_and_sees_changes_in_place():
    ur5 = screwkit.robots.load("ur5")
    q, g, f = np.full(6, 0.3), np.array([0.0, 0.0, -9.81]), np.ones(6)
    M, G, S = ur5.link_frames.copy(), ur5.inertias.copy(), ur5.screws_space.copy()
    want = mr.InverseDynamics(q, q, q, g, f, M, G, S)
    for lists in [(M, G, S), (list(M), list(G), S.tolist()),
                  (M.tolist(), G.tolist(), np.asfortranarray(S)), (M, G.astype(np.float64), S)]:
        np.testing.assert_allclose(smr.InverseDynamics(q, q, q, g, f, *lists), want, rtol=1e-12, atol=1e-12)
    # float32 lists go by numpy's key: cached, and still right when they change.
    M32, G32, S32 = M.astype(np.float32), G.astype(np.float32), S.astype(np.float32)
    for _ in range(2):
        np.testing.assert_allclose(smr.MassMatrix(q, M32, G32, S32), mr.MassMatrix(q, M32, G32, S32), rtol=1e-6,
                                   atol=1e-12)
    G32[1] *= 2
    np.testing.assert_allclose(smr.MassMatrix(q, M32, G32, S32), mr.MassMatrix(q, M32, G32, S32), rtol=1e-6,
                                   atol=1e-12)
    # A list of arrays whose arrays change in place.
    Ml = list(M)
    smr.InverseDynamics(q, q, q, g, f, Ml, G, S)
    Ml[2][:3, 3] += 0.05
    np.testing.assert_allclose(smr.InverseDynamics(q, q, q, g, f, Ml, G, S),
                               mr.InverseDynamics(q, q, q, g, f, Ml, G, S), rtol=1e-9)
