"""`screwkit.mr` as a drop-in for the Chapter 3 and helper functions of `modern_robotics` 1.1.1.

Three kinds of evidence:
1. every "Example Input / Output" of the book library's docstrings (core.py, BASIC HELPER FUNCTIONS
   and CHAPTER 3), copied here verbatim and compared at the precision at which it is printed;
2. the same examples and thousands of seeded random inputs run through the package itself, compared
   with screwkit.mr (1e-12 on the examples, 1e-9 on random inputs, away from the zones near 0 and
   pi where the package is wrong: those are in test_mr_defects.py);
3. the shape of what comes back (tuples, array shapes, Python types) and plain-list inputs.
"""

import math

import modern_robotics as mr
import numpy as np
import pytest
import screwkit
from helpers import random_rotation, random_unit, skew
from screwkit import mr as smr

NAMES = [
    "NearZero", "Normalize", "RotInv", "VecToso3", "so3ToVec", "AxisAng3", "MatrixExp3", "MatrixLog3",
    "RpToTrans", "TransToRp", "TransInv", "VecTose3", "se3ToVec", "Adjoint", "ScrewToAxis", "AxisAng6",
    "MatrixExp6", "MatrixLog6", "ProjectToSO3", "ProjectToSE3", "DistanceToSO3", "DistanceToSE3",
    "TestIfSO3", "TestIfSE3",
]

# Random inputs per function (the package itself costs up to ~70 us a call).
N_RANDOM = 2000
# Angles of random rotations stay this far from 0 and pi (the defect zones).
ANGLE_MARGIN = 1e-3


# ---------------------------------------------------------------------------------------------
# helpers (Rodrigues, random rotations and [ω] are shared: tests/helpers.py)
# ---------------------------------------------------------------------------------------------

def _flat(out):
    """Any result (array, tuple of arrays and floats, float, bool) as one flat float array."""
    if isinstance(out, tuple):
        return np.concatenate([_flat(o) for o in out])
    return np.asarray(out, dtype=float).ravel()


def assert_close(got, expected, atol, rtol=0.0, what=""):
    """Same structure (tuple length, shapes) and values within atol + rtol*|expected|.

    `atol` may be a tuple, one tolerance per element of a tuple result."""
    if isinstance(expected, tuple):
        assert isinstance(got, tuple), f"{what}: expected a tuple, got {type(got)}"
        assert len(got) == len(expected), f"{what}: tuple of {len(got)}, expected {len(expected)}"
        atols = atol if isinstance(atol, tuple) else (atol,) * len(expected)
        for i, (g, e, a) in enumerate(zip(got, expected, atols, strict=True)):
            assert_close(g, e, a, rtol, f"{what}[{i}]")
        return
    if isinstance(expected, (bool, np.bool_)):
        assert bool(got) == bool(expected), f"{what}: got {got}, expected {expected}"
        return
    g = np.asarray(got, dtype=float)
    e = np.asarray(expected, dtype=float)
    assert g.shape == e.shape, f"{what}: shape {g.shape}, expected {e.shape}"
    np.testing.assert_allclose(g, e, rtol=rtol, atol=atol, err_msg=what)


def random_angle(rng):
    return rng.uniform(ANGLE_MARGIN, math.pi - ANGLE_MARGIN)


def random_transform(rng):
    t = np.eye(4)
    t[:3, :3] = random_rotation(rng, ANGLE_MARGIN)
    t[:3, 3] = rng.uniform(-2.0, 2.0, 3)
    return t


def se3_matrix(omega, v):
    return np.r_[np.c_[skew(omega), v], np.zeros((1, 4))]


def random_twist(rng):
    """Exponential coordinates (omega theta, v theta) with |omega theta| in (1e-3, pi - 1e-3)."""
    return np.r_[random_unit(rng) * random_angle(rng), rng.uniform(-2.0, 2.0, 3)]


def noise_scale(rng):
    # 1e-5 .. 1e-3: straddles the package's TestIfSO3 threshold (1e-3 on ||M^T M - I||_F),
    # so both True and False come out of TestIfSO3/SE3.
    return 10.0 ** rng.uniform(-5.0, -3.0)


def near_rotation(rng):
    return random_rotation(rng, ANGLE_MARGIN) + noise_scale(rng) * rng.normal(size=(3, 3))


def near_transform(rng):
    return random_transform(rng) + noise_scale(rng) * rng.normal(size=(4, 4))


# ---------------------------------------------------------------------------------------------
# 1. the documented examples (numbers copied from the docstrings of modern_robotics/core.py 1.1.1)
# ---------------------------------------------------------------------------------------------

# (name, args, documented output, tolerance). Outputs printed with 8 decimals get atol 1e-8; exact
# integer outputs 1e-12; other tolerances are explained where they appear.
EXAMPLES = [
    # NearZero docstring: z = -1e-7 -> True
    ("NearZero", (-1e-7,), True, 0.0),
    # Normalize docstring: V = [1, 2, 3]
    ("Normalize", (np.array([1, 2, 3]),), np.array([0.26726124, 0.53452248, 0.80178373]), 1e-8),
    # RotInv docstring
    ("RotInv", (np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]]),),
     np.array([[0, 1, 0], [0, 0, 1], [1, 0, 0]]), 1e-12),
    # VecToso3 docstring: omg = [1, 2, 3]
    ("VecToso3", (np.array([1, 2, 3]),), np.array([[0, -3, 2], [3, 0, -1], [-2, 1, 0]]), 1e-12),
    # so3ToVec docstring
    ("so3ToVec", (np.array([[0, -3, 2], [3, 0, -1], [-2, 1, 0]]),), np.array([1, 2, 3]), 1e-12),
    # AxisAng3 docstring: expc3 = [1, 2, 3]; the angle is printed with 16 digits
    ("AxisAng3", (np.array([1, 2, 3]),),
     (np.array([0.26726124, 0.53452248, 0.80178373]), 3.7416573867739413), (1e-8, 1e-12)),
    # MatrixExp3 docstring
    ("MatrixExp3", (np.array([[0, -3, 2], [3, 0, -1], [-2, 1, 0]]),),
     np.array([[-0.69492056, 0.71352099, 0.08929286],
               [-0.19200697, -0.30378504, 0.93319235],
               [0.69297817, 0.6313497, 0.34810748]]), 1e-8),
    # MatrixLog3 docstring
    ("MatrixLog3", (np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]]),),
     np.array([[0, -1.20919958, 1.20919958],
               [1.20919958, 0, -1.20919958],
               [-1.20919958, 1.20919958, 0]]), 1e-8),
    # RpToTrans docstring
    ("RpToTrans", (np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]]), np.array([1, 2, 5])),
     np.array([[1, 0, 0, 1], [0, 0, -1, 2], [0, 1, 0, 5], [0, 0, 0, 1]]), 1e-12),
    # TransToRp docstring
    ("TransToRp", (np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]),),
     (np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]]), np.array([0, 0, 3])), 1e-12),
    # TransInv docstring
    ("TransInv", (np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]),),
     np.array([[1, 0, 0, 0], [0, 0, 1, -3], [0, -1, 0, 0], [0, 0, 0, 1]]), 1e-12),
    # VecTose3 docstring
    ("VecTose3", (np.array([1, 2, 3, 4, 5, 6]),),
     np.array([[0, -3, 2, 4], [3, 0, -1, 5], [-2, 1, 0, 6], [0, 0, 0, 0]]), 1e-12),
    # se3ToVec docstring
    ("se3ToVec", (np.array([[0, -3, 2, 4], [3, 0, -1, 5], [-2, 1, 0, 6], [0, 0, 0, 0]]),),
     np.array([1, 2, 3, 4, 5, 6]), 1e-12),
    # Adjoint docstring
    ("Adjoint", (np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]),),
     np.array([[1, 0, 0, 0, 0, 0],
               [0, 0, -1, 0, 0, 0],
               [0, 1, 0, 0, 0, 0],
               [0, 0, 3, 1, 0, 0],
               [3, 0, 0, 0, 0, -1],
               [0, 0, 0, 0, 1, 0]]), 1e-12),
    # ScrewToAxis docstring: q = [3, 0, 0], s = [0, 0, 1], h = 2
    ("ScrewToAxis", (np.array([3, 0, 0]), np.array([0, 0, 1]), 2),
     np.array([0, 0, 1, 0, -3, 2]), 1e-12),
    # AxisAng6 docstring: expc6 = [1, 0, 0, 1, 2, 3]
    ("AxisAng6", (np.array([1, 0, 0, 1, 2, 3]),),
     (np.array([1.0, 0.0, 0.0, 1.0, 2.0, 3.0]), 1.0), 1e-12),
    # MatrixExp6 docstring. The input is pi/2 and 3 pi/4 truncated to 8 decimals, so the exact
    # result differs from the printed 0.0 / 1.0 / 3.0 by up to 1.02e-8: atol 1e-7.
    ("MatrixExp6", (np.array([[0, 0, 0, 0],
                              [0, 0, -1.57079632, 2.35619449],
                              [0, 1.57079632, 0, 2.35619449],
                              [0, 0, 0, 0]]),),
     np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 1.0, 0.0, 3.0], [0, 0, 0, 1]]), 1e-7),
    # MatrixLog6 docstring
    ("MatrixLog6", (np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]),),
     np.array([[0, 0, 0, 0],
               [0, 0, -1.57079633, 2.35619449],
               [0, 1.57079633, 0, 2.35619449],
               [0, 0, 0, 0]]), 1e-8),
    # ProjectToSO3 docstring
    ("ProjectToSO3", (np.array([[0.675, 0.150, 0.720],
                                [0.370, 0.771, -0.511],
                                [-0.630, 0.619, 0.472]]),),
     np.array([[0.67901136, 0.14894516, 0.71885945],
               [0.37320708, 0.77319584, -0.51272279],
               [-0.63218672, 0.61642804, 0.46942137]]), 1e-8),
    # ProjectToSE3 docstring
    ("ProjectToSE3", (np.array([[0.675, 0.150, 0.720, 1.2],
                                [0.370, 0.771, -0.511, 5.4],
                                [-0.630, 0.619, 0.472, 3.6],
                                [0.003, 0.002, 0.010, 0.9]]),),
     np.array([[0.67901136, 0.14894516, 0.71885945, 1.2],
               [0.37320708, 0.77319584, -0.51272279, 5.4],
               [-0.63218672, 0.61642804, 0.46942137, 3.6],
               [0.0, 0.0, 0.0, 1.0]]), 1e-8),
    # DistanceToSO3 docstring: printed with 5 decimals (0.08835)
    ("DistanceToSO3", (np.array([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]]),), 0.08835, 1e-5),
    # DistanceToSE3 docstring: printed with 6 decimals (0.134931)
    ("DistanceToSE3", (np.array([[1.0, 0.0, 0.0, 1.2],
                                 [0.0, 0.1, -0.95, 1.5],
                                 [0.0, 1.0, 0.1, -0.9],
                                 [0.0, 0.0, 0.1, 0.98]]),), 0.134931, 1e-6),
    # TestIfSO3 docstring
    ("TestIfSO3", (np.array([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]]),), False, 0.0),
    # TestIfSE3 docstring
    ("TestIfSE3", (np.array([[1.0, 0.0, 0.0, 1.2],
                             [0.0, 0.1, -0.95, 1.5],
                             [0.0, 1.0, 0.1, -0.9],
                             [0.0, 0.0, 0.1, 0.98]]),), False, 0.0),
]
EXAMPLE_IDS = [e[0] for e in EXAMPLES]


def test_every_name_is_there_and_every_name_has_an_example():
    missing = [n for n in NAMES if not callable(getattr(smr, n, None))]
    assert not missing, f"screwkit.mr lacks {missing}"
    assert sorted(EXAMPLE_IDS) == sorted(NAMES)


@pytest.mark.parametrize("name, args, expected, atol", EXAMPLES, ids=EXAMPLE_IDS)
def test_documented_example(name, args, expected, atol):
    got = getattr(smr, name)(*args)
    assert_close(got, expected, atol, what=f"screwkit.mr.{name}")


@pytest.mark.parametrize("name, args, expected, atol", EXAMPLES, ids=EXAMPLE_IDS)
def test_documented_example_parity_with_package(name, args, expected, atol):
    ref = getattr(mr, name)(*args)
    # the package reproduces its own documentation (sanity check of the copied numbers)
    assert_close(ref, expected, atol, what=f"modern_robotics.{name}")
    got = getattr(smr, name)(*args)
    if isinstance(ref, tuple):
        ref = tuple(np.asarray(r, dtype=float) if np.ndim(r) else float(r) for r in ref)
    assert_close(got, ref, 1e-12, what=f"screwkit.mr.{name} vs modern_robotics.{name}")


# ---------------------------------------------------------------------------------------------
# 2. parity with the package on seeded random inputs
# ---------------------------------------------------------------------------------------------

# name -> function of a Generator returning one argument tuple
RANDOM_ARGS = {
    "NearZero": lambda rng: (rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-9.0, -3.0),),
    "Normalize": lambda rng: (rng.normal(size=3) * 10.0 ** rng.uniform(-3.0, 3.0),),
    "RotInv": lambda rng: (random_rotation(rng, ANGLE_MARGIN),),
    "VecToso3": lambda rng: (rng.uniform(-5.0, 5.0, 3),),
    "so3ToVec": lambda rng: (skew(rng.uniform(-5.0, 5.0, 3)),),
    "AxisAng3": lambda rng: (random_unit(rng) * rng.uniform(1e-3, 10.0),),
    "MatrixExp3": lambda rng: (skew(random_unit(rng) * random_angle(rng)),),
    "MatrixLog3": lambda rng: (random_rotation(rng, ANGLE_MARGIN),),
    "RpToTrans": lambda rng: (random_rotation(rng, ANGLE_MARGIN), rng.uniform(-2.0, 2.0, 3)),
    "TransToRp": lambda rng: (random_transform(rng),),
    "TransInv": lambda rng: (random_transform(rng),),
    "VecTose3": lambda rng: (rng.uniform(-5.0, 5.0, 6),),
    "se3ToVec": lambda rng: (se3_matrix(rng.uniform(-5, 5, 3), rng.uniform(-5, 5, 3)),),
    "Adjoint": lambda rng: (random_transform(rng),),
    "ScrewToAxis": lambda rng: (rng.uniform(-2.0, 2.0, 3), random_unit(rng), rng.uniform(-2.0, 2.0)),
    "AxisAng6": lambda rng: (random_twist(rng),),
    "MatrixExp6": lambda rng: (se3_matrix(random_twist(rng)[:3], rng.uniform(-2, 2, 3)),),
    "MatrixLog6": lambda rng: (random_transform(rng),),
    "ProjectToSO3": lambda rng: (near_rotation(rng),),
    "ProjectToSE3": lambda rng: (near_transform(rng),),
    "DistanceToSO3": lambda rng: (near_rotation(rng),),
    "DistanceToSE3": lambda rng: (near_transform(rng),),
    "TestIfSO3": lambda rng: (near_rotation(rng),),
    "TestIfSE3": lambda rng: (near_transform(rng),),
}


def test_random_inputs_cover_every_name():
    assert sorted(RANDOM_ARGS) == sorted(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_random_parity_with_package(name):
    rng = np.random.default_rng(20180101 + NAMES.index(name))  # fixed seed per function
    f_pkg, f_ours = getattr(mr, name), getattr(smr, name)
    inputs = [RANDOM_ARGS[name](rng) for _ in range(N_RANDOM)]
    ref = np.array([_flat(f_pkg(*a)) for a in inputs])
    got = np.array([_flat(f_ours(*a)) for a in inputs])
    assert got.shape == ref.shape
    # 1e-9 absolute, plus 1e-9 relative for the few large magnitudes (Normalize inputs, AxisAng3 angles)
    err = np.abs(got - ref) - 1e-9 * np.abs(ref)
    worst = int(np.argmax(err.max(axis=1)))
    assert err.max() <= 1e-9, (
        f"{name}: worst input {inputs[worst]!r}\n got {got[worst]}\n package {ref[worst]}")
    if name in ("TestIfSO3", "TestIfSE3"):
        # the noise straddles the threshold: both answers occur, so the comparison means something
        assert 0 < ref.sum() < N_RANDOM


def test_parity_exact_special_cases():
    """Identity, zero and pure-translation inputs: branches the package handles exactly."""
    p = np.array([0.3, -1.2, 2.5])
    t = np.eye(4)
    t[:3, 3] = p
    cases = [
        ("MatrixExp3", (np.zeros((3, 3)),)),
        ("MatrixLog3", (np.eye(3),)),
        ("MatrixExp6", (np.r_[np.c_[np.zeros((3, 3)), p], np.zeros((1, 4))],)),
        ("MatrixLog6", (t,)),
        ("MatrixLog6", (np.eye(4),)),
        ("AxisAng6", (np.r_[0.0, 0.0, 0.0, p],)),  # pure translation: theta = |v|
        ("ProjectToSO3", (np.eye(3),)),
        ("DistanceToSO3", (np.eye(3),)),
        ("DistanceToSE3", (t,)),
        ("TestIfSO3", (np.eye(3),)),
        ("TestIfSE3", (t,)),
        # a reflection is no rotation (det = -1), whatever its orthogonality
        ("TestIfSO3", (np.diag([1.0, 1.0, -1.0]),)),
        ("TestIfSE3", (np.diag([1.0, 1.0, -1.0, 1.0]),)),
        ("NearZero", (0.0,)),
        ("NearZero", (1e-6,)),  # the package's test is strict: abs(z) < 1e-6
        ("NearZero", (-2e-6,)),
    ]
    for name, args in cases:
        ref = getattr(mr, name)(*args)
        got = getattr(smr, name)(*args)
        if isinstance(ref, tuple):
            ref = tuple(np.asarray(r, dtype=float) if np.ndim(r) else float(r) for r in ref)
        elif isinstance(ref, (bool, np.bool_)):
            ref = bool(ref)
        assert_close(got, ref, 1e-12, what=f"{name}{args}")


# ---------------------------------------------------------------------------------------------
# 3. what comes back, and what goes in
# ---------------------------------------------------------------------------------------------

R0 = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])  # RotInv docstring input
T0 = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]])  # TransToRp docstring input


def _is_float_array(x, shape):
    return isinstance(x, np.ndarray) and x.shape == shape and x.dtype == np.float64


def test_return_structure():
    # arrays: np.ndarray of float64 and the package's shape
    arrays = {
        "Normalize": ((np.array([1.0, 2.0, 3.0]),), (3,)),
        "RotInv": ((R0,), (3, 3)),
        "VecToso3": ((np.array([1.0, 2.0, 3.0]),), (3, 3)),
        "so3ToVec": ((skew([1.0, 2.0, 3.0]),), (3,)),
        "MatrixExp3": ((skew([1.0, 2.0, 3.0]),), (3, 3)),
        "MatrixLog3": ((R0,), (3, 3)),
        "RpToTrans": ((R0, np.array([1.0, 2.0, 5.0])), (4, 4)),
        "TransInv": ((T0,), (4, 4)),
        "VecTose3": ((np.arange(1.0, 7.0),), (4, 4)),
        "se3ToVec": ((smr.VecTose3(np.arange(1.0, 7.0)),), (6,)),
        "Adjoint": ((T0,), (6, 6)),
        "ScrewToAxis": ((np.array([3.0, 0, 0]), np.array([0, 0, 1.0]), 2.0), (6,)),
        "MatrixExp6": ((smr.VecTose3([0.0, 0, 1.0, 1.0, 2.0, 0]),), (4, 4)),
        "MatrixLog6": ((T0,), (4, 4)),
        "ProjectToSO3": ((R0 + 1e-3,), (3, 3)),
        "ProjectToSE3": ((T0 + 1e-3,), (4, 4)),
    }
    for name, (args, shape) in arrays.items():
        out = getattr(smr, name)(*args)
        detail = f"{type(out)} {getattr(out, 'shape', None)} {getattr(out, 'dtype', None)}"
        assert _is_float_array(out, shape), f"{name}: {detail}"

    # tuples
    out = smr.AxisAng3(np.array([1.0, 2.0, 3.0]))
    assert isinstance(out, tuple) and len(out) == 2
    assert _is_float_array(out[0], (3,)) and isinstance(out[1], float)
    out = smr.AxisAng6(np.array([1.0, 0, 0, 1, 2, 3]))
    assert isinstance(out, tuple) and len(out) == 2
    assert _is_float_array(out[0], (6,)) and isinstance(out[1], float)
    out = smr.TransToRp(T0)
    assert isinstance(out, tuple) and len(out) == 2
    assert _is_float_array(out[0], (3, 3)) and _is_float_array(out[1], (3,))

    # scalars: float (np.float64 is a float too), and Python bool
    for name, arg in [("DistanceToSO3", R0), ("DistanceToSE3", T0)]:
        out = getattr(smr, name)(arg)
        assert isinstance(out, float) and np.ndim(out) == 0, f"{name}: {type(out)}"
    for name, arg in [("TestIfSO3", R0), ("TestIfSE3", T0), ("TestIfSO3", 2 * R0)]:
        out = getattr(smr, name)(arg)
        assert isinstance(out, bool), f"{name}: {type(out)}"
    for z in (-1e-7, 0.5, 0):
        assert isinstance(smr.NearZero(z), bool)


def test_integer_input_gives_float64_arrays():
    # the package keeps int dtype for int input; screwkit always returns float64
    assert smr.VecToso3(np.array([1, 2, 3])).dtype == np.float64
    assert smr.RotInv(np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]])).dtype == np.float64
    assert smr.TransInv(T0.astype(int)).dtype == np.float64
    se3_int = np.array([[0, -3, 2, 4], [3, 0, -1, 5], [-2, 1, 0, 6], [0, 0, 0, 0]])
    assert smr.se3ToVec(se3_int).dtype == np.float64


def test_plain_python_lists_are_accepted():
    r_list = [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    t_list = [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]
    cases = [
        ("Normalize", ([1, 2, 3],)),
        ("VecToso3", ([1, 2, 3],)),
        ("so3ToVec", ([[0, -3, 2], [3, 0, -1], [-2, 1, 0]],)),
        ("AxisAng3", ([1, 2, 3],)),
        ("MatrixExp3", ([[0, -3, 2], [3, 0, -1], [-2, 1, 0]],)),
        ("MatrixLog3", (r_list,)),
        ("RotInv", (r_list,)),
        ("RpToTrans", ([[1, 0, 0], [0, 0, -1], [0, 1, 0]], [1, 2, 5])),
        ("TransToRp", (t_list,)),
        ("TransInv", (t_list,)),
        ("VecTose3", ([1, 2, 3, 4, 5, 6],)),
        ("Adjoint", (t_list,)),
        ("ScrewToAxis", ([3, 0, 0], [0, 0, 1], 2)),
        ("AxisAng6", ([1, 0, 0, 1, 2, 3],)),
        ("MatrixLog6", (t_list,)),
        ("MatrixExp6", ([[0, 0, 0, 0], [0, 0, -1.57079632, 2.35619449],
                         [0, 1.57079632, 0, 2.35619449], [0, 0, 0, 0]],)),
        ("ProjectToSO3", ([[0.675, 0.150, 0.720], [0.370, 0.771, -0.511], [-0.630, 0.619, 0.472]],)),
        ("DistanceToSO3", ([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]],)),
        ("TestIfSE3", (t_list,)),
    ]
    for name, args in cases:
        got = getattr(smr, name)(*args)
        # the same values as for arrays (screwkit), and as the package on arrays
        arr_args = tuple(np.array(a, dtype=float) if isinstance(a, list) else a for a in args)
        ref = getattr(mr, name)(*arr_args)
        if isinstance(ref, tuple):
            ref = tuple(np.asarray(r, dtype=float) if np.ndim(r) else float(r) for r in ref)
        elif isinstance(ref, (bool, np.bool_)):
            ref = bool(ref)
        assert_close(got, ref, 1e-12, what=f"{name} on lists")
        assert_close(getattr(smr, name)(*arr_args), got, 0.0, what=f"{name} lists vs arrays")


def test_errors_are_value_errors():
    # the hierarchy the rest of the suite relies on
    assert issubclass(screwkit.ScrewkitError, ValueError)
    for cls in ("ShapeError", "NonFiniteError", "NotARotationError", "ZeroVectorError"):
        assert issubclass(getattr(screwkit, cls), screwkit.ScrewkitError), cls
