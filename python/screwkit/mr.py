"""The book library's functions, drop-in: ``from screwkit import mr`` replaces
``import modern_robotics as mr``.

Names, argument order, defaults, return types and shapes are those of ``modern-robotics`` 1.1.1.
Every call that the book library answers with finite numbers gets the same numbers here (to 1e-9
relative or better), except where the book's answer is wrong. No input that the book library
takes is refused: a matrix further than 1e-6 from a rotation, a transformation, so(3) or se(3)
(a matrix printed with three or four decimals, say), or an axis off unit length, gets what the
book's formula computes on it, with a :class:`screwkit.NotARotationWarning` (once per line of
your code). Where the book crashes or returns NaN, a :class:`screwkit.ScrewkitError` says what
is wrong. The computation runs in screwkit's core wherever the input is what the function expects.

Where the answers differ (the full table, with the numbers, is ``docs/mr-differences.md``):

============================================  ==============================  ======================
input                                         book library                    ``screwkit.mr``
============================================  ==============================  ======================
``MatrixLog3/6`` of a rotation by θ,          inaccurate (relative error      the logarithm to 1e-12
π − θ < 1e-3, or exactly π                    ~4e-16/(π − θ)²), a wrong sign
                                              or NaN at π
``MatrixLog3/6``, θ < ~1.5e-8 rad             zero                            θω̂
``MatrixExp3/6``, ‖ω‖θ < 1e-6                 no rotation (identity)          the exponential
``ScrewTrajectory``, ``CartesianTrajectory``  the logarithms above            exact; ends at X_end
near π or under 1e-6 rad
``ProjectToSO3/SE3``, det < 0                 a farther rotation (third       the nearest rotation;
                                              column flipped)                 ties (−I) as the book
``Normalize``, ``AxisAng3/6`` of zero         NaN                             ZeroVectorError
NaN or infinity in the input                  NaN                             NonFiniteError
a non-rotation whose formula is NaN           NaN                             NotARotationError
(``MatrixLog3(-I)``)
a wrong shape (``VecToso3`` of 4 numbers)     ignores entries, or IndexError  ShapeError
``Ftipmat = 0`` (its docstrings' advice)      IndexError                      zero tip wrenches
N < 2 points; Tf ≤ 0                          ZeroDivisionError, empty, or a  ScrewkitError
                                              number for Tf < 0
``intRes`` a whole float (8.0)                TypeError                       8 steps
``SimulateControl``                           opens a plot window             no window
integer input                                 integer arrays (same values)    float64 arrays
============================================  ==============================  ======================

Same numbers with a warning: every function on a matrix more than 1e-6 off its group or
algebra (NotARotationWarning), a Glist entry that is no spatial inertia (a ScrewkitWarning),
``ScrewToAxis`` with ‖s‖ ≠ 1 (the book's axis, scaled by ‖s‖),
a ``method`` other than 3 or 5 (quintic, with a ScrewkitWarning). Between 1e-12 and 1e-6 off
(a rotation printed with 8 decimals) the book's formulas run, without a warning.

Each docstring names the modern function it wraps.

>>> import numpy as np
>>> from screwkit import mr
>>> T = mr.MatrixExp6(mr.VecTose3([0, 0, 0, 0, 0, 1]))   # a unit translation along z
>>> T[:3, 3].tolist()
[0.0, 0.0, 1.0]
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from screwkit import _core
from screwkit import _mr_book as _book
from screwkit._core import ScrewkitWarning
from screwkit._mr_book import OFF_GROUP_TOLERANCE
from screwkit._mr_book_dynamics import BookChain
from screwkit._mr_book_dynamics import simulate_control as _book_simulate_control

#: The tolerance handed to the core's checks (‖RᵀR − I‖_F, skew-symmetry): the threshold of the
#: book library's own ``TestIfSO3``. What reaches the core is within ``OFF_GROUP_TOLERANCE``
#: (1e-6) of its group; what is further takes the book's formulas (``screwkit._mr_book``).
MR_TOLERANCE = 1e-3

#: A rotation to rounding: within this of its group a matrix goes straight to the core (see
#: ``screwkit._mr_book.EXACT_TOLERANCE``); the others take the slower checks of ``_mr_book``.
_EXACT = _book.EXACT_TOLERANCE
_OFF_GROUP = (_core.NotARotationError, _core.NotATransformError, _core.NotSkewSymmetricError)

#: Singular values σ2, σ3 closer than this (relative to σ1) are a tie in ``ProjectToSO3``.
_TIE = 1e-12

#: What the book's ``DistanceToSO3``/``DistanceToSE3`` return when det R ≤ 0.
_LARGE_DISTANCE = 1e9

__all__ = [
    "ForwardDynamicsTrajectory",
    "InverseDynamicsTrajectory",
    "EulerStep",
    "ForwardDynamics",
    "EndEffectorForces",
    "GravityForces",
    "VelQuadraticForces",
    "MassMatrix",
    "InverseDynamics",
    "ad",
    "FKinBody",
    "FKinSpace",
    "JacobianBody",
    "JacobianSpace",
    "IKinBody",
    "IKinSpace",
    "Adjoint",
    "AxisAng3",
    "AxisAng6",
    "DistanceToSE3",
    "DistanceToSO3",
    "MatrixExp3",
    "MatrixExp6",
    "MatrixLog3",
    "MatrixLog6",
    "NearZero",
    "Normalize",
    "ProjectToSE3",
    "ProjectToSO3",
    "RotInv",
    "RpToTrans",
    "ScrewToAxis",
    "TestIfSE3",
    "TestIfSO3",
    "TransInv",
    "TransToRp",
    "VecToso3",
    "VecTose3",
    "se3ToVec",
    "so3ToVec",
]

# ----------------------------------------------------------------- basic helpers


def NearZero(z: Any) -> Any:
    """Determines whether a scalar is small enough to be treated as zero: ``abs(z) < 1e-6``.

    >>> NearZero(-1e-7)
    True
    """
    return abs(z) < 1e-6


def Normalize(V: Any) -> np.ndarray:
    """Normalizes a vector (``screwkit`` core ``normalize``); a zero vector raises ZeroVectorError.

    >>> Normalize([1, 2, 3]).round(8).tolist()
    [0.26726124, 0.53452248, 0.80178373]
    """
    return _core.normalize(V)


# ----------------------------------------------------------------- Chapter 3


def RotInv(R: Any) -> np.ndarray:
    """Inverts a rotation matrix (:func:`screwkit.so3.inverse`).

    >>> RotInv([[0, 0, 1], [1, 0, 0], [0, 1, 0]]).tolist()
    [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
    """
    try:  # on its group to rounding: straight to the core
        return _core.so3_inverse(R, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(R, (3, 3), "R")
    if _book.is_rotation(m):
        return _core.so3_inverse(m, tol=MR_TOLERANCE)
    _book.warn("RotInv", "R is not a rotation")
    return m.T.copy()


def VecToso3(omg: Any) -> np.ndarray:
    """Converts a 3-vector to an so(3) representation (:func:`screwkit.so3.skew`).

    >>> VecToso3([1, 2, 3]).tolist()
    [[0.0, -3.0, 2.0], [3.0, 0.0, -1.0], [-2.0, 1.0, 0.0]]
    """
    return _core.so3_skew(omg)


def so3ToVec(so3mat: Any) -> np.ndarray:
    """Converts an so(3) representation to a 3-vector (:func:`screwkit.so3.unskew`).

    >>> so3ToVec([[0, -3, 2], [3, 0, -1], [-2, 1, 0]]).tolist()
    [1.0, 2.0, 3.0]
    """
    try:  # on its group to rounding: straight to the core
        return _core.so3_unskew(so3mat, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(so3mat, (3, 3), "so3mat")  # the book's entries (the core averages A and −Aᵀ)
    if not _book.is_skew(m):
        _book.warn("so3ToVec", "so3mat is not skew-symmetric")
    return _book.unskew(m)


def AxisAng3(expc3: Any) -> tuple[np.ndarray, float | np.ndarray]:
    """Converts exponential coordinates for rotation to (unit axis, angle)
    (:func:`screwkit.so3.axis_angle`).

    >>> omghat, theta = AxisAng3([1, 2, 3])
    >>> omghat.round(8).tolist(), round(theta, 12)
    ([0.26726124, 0.53452248, 0.80178373], 3.741657386774)
    """
    return _core.so3_axis_angle(expc3)


def MatrixExp3(so3mat: Any) -> np.ndarray:
    """Computes the matrix exponential of a matrix in so(3) (:func:`screwkit.so3.exp`).

    >>> MatrixExp3([[0, -3, 2], [3, 0, -1], [-2, 1, 0]]).round(8).tolist()[0]
    [-0.69492056, 0.71352099, 0.08929286]
    """
    try:  # on its group to rounding: straight to the core
        return _core.so3_exp_hat(so3mat, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(so3mat, (3, 3), "so3mat")
    if not _book.is_skew(m):
        _book.warn("MatrixExp3", "so3mat is not skew-symmetric")
    return _book.result(_book.exp3_as_mr(m), "MatrixExp3")


def MatrixLog3(R: Any) -> np.ndarray:
    """Computes the matrix logarithm of a rotation matrix (:func:`screwkit.so3.log`).

    >>> MatrixLog3([[0, 0, 1], [1, 0, 0], [0, 1, 0]]).round(8).tolist()[0]
    [0.0, -1.20919958, 1.20919958]
    """
    try:  # on its group to rounding: straight to the core
        return _core.so3_log_hat(R, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(R, (3, 3), "R")
    if not _book.is_rotation(m):
        _book.warn("MatrixLog3", "R is not a rotation")
    return _book.result(_book.log3_as_mr(m), "MatrixLog3")


def RpToTrans(R: Any, p: Any) -> np.ndarray:
    """Converts a rotation matrix and a position vector into a homogeneous transformation
    (:func:`screwkit.se3.from_rp`).

    >>> RpToTrans([[1, 0, 0], [0, 0, -1], [0, 1, 0]], [1, 2, 5])[:, 3].tolist()
    [1.0, 2.0, 5.0, 1.0]
    """
    try:  # on its group to rounding: straight to the core
        return _core.se3_from_rp(R, p, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(R, (3, 3), "R")
    if _book.is_rotation(m):
        return _core.se3_from_rp(m, p, tol=MR_TOLERANCE)
    _book.warn("RpToTrans", "R is not a rotation")
    return _book.transform(m, _book.finite(p, (3,), "p"))


def TransToRp(T: Any) -> tuple[np.ndarray, np.ndarray]:
    """Converts a homogeneous transformation into (R, p) (:func:`screwkit.se3.to_rp`).

    >>> R, p = TransToRp([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]])
    >>> p.tolist()
    [0.0, 0.0, 3.0]
    """
    try:  # on its group to rounding: straight to the core
        return _core.se3_to_rp(T, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(T, (4, 4), "T")
    if _book.is_transform(m):
        return _core.se3_to_rp(m, tol=MR_TOLERANCE)
    _book.warn("TransToRp", "T is not a rigid transformation")
    return m[:3, :3].copy(), m[:3, 3].copy()


def TransInv(T: Any) -> np.ndarray:
    """Inverts a homogeneous transformation (:func:`screwkit.se3.inverse`).

    >>> (TransInv([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]])[:3, 3] + 0.0).tolist()
    [0.0, -3.0, 0.0]
    """
    try:  # on its group to rounding: straight to the core
        return _core.se3_inverse(T, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(T, (4, 4), "T")
    if _book.is_transform(m):
        return _core.se3_inverse(m, tol=MR_TOLERANCE)
    _book.warn("TransInv", "T is not a rigid transformation")
    return _book.result(_book.trans_inv(m), "TransInv")


def VecTose3(V: Any) -> np.ndarray:
    """Converts a spatial velocity 6-vector into a 4x4 matrix in se(3) (:func:`screwkit.se3.hat`).

    >>> VecTose3([1, 2, 3, 4, 5, 6])[0].tolist()
    [0.0, -3.0, 2.0, 4.0]
    """
    return _core.se3_hat(V)


def se3ToVec(se3mat: Any) -> np.ndarray:
    """Converts an se(3) matrix into a spatial velocity 6-vector (:func:`screwkit.se3.vee`).

    >>> se3ToVec([[0, -3, 2, 4], [3, 0, -1, 5], [-2, 1, 0, 6], [0, 0, 0, 0]]).tolist()
    [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    """
    try:  # on its group to rounding: straight to the core
        return _core.se3_vee(se3mat, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(se3mat, (4, 4), "se3mat")  # the book's entries (the core averages A and −Aᵀ)
    if not _book.is_twist_matrix(m):
        _book.warn("se3ToVec", "se3mat is not in se(3)")
    return np.r_[_book.unskew(m[:3, :3]), m[:3, 3]]


def Adjoint(T: Any) -> np.ndarray:
    """Computes the 6x6 adjoint representation [Ad_T] (:func:`screwkit.se3.adjoint`).

    >>> Adjoint([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]])[4].tolist()
    [3.0, 0.0, 0.0, 0.0, 0.0, -1.0]
    """
    try:  # on its group to rounding: straight to the core
        return _core.se3_adjoint(T, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(T, (4, 4), "T")
    if _book.is_transform(m):
        return _core.se3_adjoint(m, tol=MR_TOLERANCE)
    _book.warn("Adjoint", "T is not a rigid transformation")
    return _book.result(_book.adjoint(m), "Adjoint")


def ScrewToAxis(q: Any, s: Any, h: float) -> np.ndarray:
    """Converts a point q, a unit direction s and a pitch h into a normalized screw axis
    (:func:`screwkit.se3.screw_axis`). An ``s`` off unit length by more than 1e-6 gets the book's
    (s, q × s + h s) as given, with a NotARotationWarning.

    >>> ScrewToAxis([3, 0, 0], [0, 0, 1], 2).tolist()
    [0.0, 0.0, 1.0, 0.0, -3.0, 2.0]
    """
    direction = _book.finite(s, (3,), "s")
    if abs(float(np.linalg.norm(direction)) - 1.0) <= OFF_GROUP_TOLERANCE:
        return _core.se3_screw_axis(q, direction, float(h))
    _book.warn("ScrewToAxis", "s is not a unit vector")
    point = _book.finite(q, (3,), "q")
    pitch = _number(h, "h")
    with np.errstate(all="ignore"):
        return _book.result(np.r_[direction, np.cross(point, direction) + pitch * direction], "ScrewToAxis")


def AxisAng6(expc6: Any) -> tuple[np.ndarray, float | np.ndarray]:
    """Converts exponential coordinates Sθ into (S, θ) (:func:`screwkit.se3.axis_angle`).

    >>> S, theta = AxisAng6([1, 0, 0, 1, 2, 3])
    >>> S.tolist(), theta
    ([1.0, 0.0, 0.0, 1.0, 2.0, 3.0], 1.0)
    """
    return _core.se3_axis_angle(expc6)


def MatrixExp6(se3mat: Any) -> np.ndarray:
    """Computes the matrix exponential of an se(3) matrix (:func:`screwkit.se3.exp`).

    >>> se3mat = [[0, 0, 0, 0], [0, 0, -1.57079632, 2.35619449],
    ...           [0, 1.57079632, 0, 2.35619449], [0, 0, 0, 0]]
    >>> MatrixExp6(se3mat).round(6).tolist()[2]
    [0.0, 1.0, 0.0, 3.0]
    """
    try:  # on its group to rounding: straight to the core
        return _core.se3_exp_hat(se3mat, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(se3mat, (4, 4), "se3mat")
    if not _book.is_twist_matrix(m):
        _book.warn("MatrixExp6", "se3mat is not in se(3)")
    return _book.result(_book.exp6_as_mr(m), "MatrixExp6")


def MatrixLog6(T: Any) -> np.ndarray:
    """Computes the matrix logarithm of a homogeneous transformation (:func:`screwkit.se3.log`).

    >>> MatrixLog6([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]).round(8).tolist()[1]
    [0.0, 0.0, -1.57079633, 2.35619449]
    """
    try:  # on its group to rounding: straight to the core
        return _core.se3_log_hat(T, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(T, (4, 4), "T")
    if not _book.is_transform(m):
        _book.warn("MatrixLog6", "T is not a rigid transformation")
    return _book.result(_book.log6_as_mr(m), "MatrixLog6")


def ProjectToSO3(mat: Any) -> np.ndarray:
    """Returns the nearest rotation to mat, also when det(mat) < 0 (:func:`screwkit.so3.project`).
    Where several rotations are equally near (det < 0 and the two smallest singular values
    equal, as for −I), the book's choice: flip the third column of U Vᵀ.

    >>> mat = [[0.675, 0.150, 0.720], [0.370, 0.771, -0.511], [-0.630, 0.619, 0.472]]
    >>> ProjectToSO3(mat).round(8).tolist()[0]
    [0.67901136, 0.14894516, 0.71885945]
    >>> (ProjectToSO3(-np.eye(3)) + 0.0).tolist()
    [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    R = _core.so3_project(mat)
    if _measure_one(_core.so3_orthogonality, mat, 3, "mat")[1] >= 0.0:
        return R
    tie = _book_tie(_book.finite(mat, (3, 3), "mat"))
    return R if tie is None else tie


def _book_tie(m: np.ndarray) -> np.ndarray | None:
    """The book's nearest rotation where the nearest is not unique (det < 0, σ2 = σ3), else None."""
    U, sigma, Vt = np.linalg.svd(m)
    R = U @ Vt
    if np.linalg.det(R) >= 0.0 or sigma[1] - sigma[2] > _TIE * sigma[0]:
        return None
    R[:, 2] = -R[:, 2]
    return R


def ProjectToSE3(mat: Any) -> np.ndarray:
    """Returns the nearest transformation to mat (:func:`screwkit.se3.project`).

    >>> mat = [[0.675, 0.150, 0.720, 1.2], [0.370, 0.771, -0.511, 5.4],
    ...        [-0.630, 0.619, 0.472, 3.6], [0.003, 0.002, 0.010, 0.9]]
    >>> ProjectToSE3(mat).round(8).tolist()[3]
    [0.0, 0.0, 0.0, 1.0]
    """
    T = _core.se3_project(mat)
    m = _book.finite(mat, (4, 4), "mat")
    if _core.so3_orthogonality(m[:3, :3])[1] >= 0.0:
        return T
    tie = _book_tie(m[:3, :3])
    return T if tie is None else _book.transform(tie, m[:3, 3])


def DistanceToSO3(mat: Any) -> float:
    """‖matᵀmat − I‖_F if det(mat) > 0, else 1e9: the book's measure of the distance to SO(3)
    (:func:`screwkit.so3.distance_to_so3` is the true Frobenius distance).

    >>> round(DistanceToSO3([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]]), 5)
    0.08835
    """
    error, det = _one_matrix(_core.so3_orthogonality(mat), "DistanceToSO3", 3, "so3.distance_to_so3")
    return float(error) if det > 0 else _LARGE_DISTANCE


def DistanceToSE3(mat: Any) -> float:
    """The book's measure of the distance to SE(3): ‖[[RᵀR, 0], [last row]] − I‖_F if det R > 0,
    else 1e9 (:func:`screwkit.se3.distance_to_se3` is the true Frobenius distance).

    >>> mat = [[1.0, 0.0, 0.0, 1.2], [0.0, 0.1, -0.95, 1.5], [0.0, 1.0, 0.1, -0.9], [0.0, 0.0, 0.1, 0.98]]
    >>> round(DistanceToSE3(mat), 6)
    0.134931
    """
    error, det = _one_matrix(_core.se3_orthogonality(mat), "DistanceToSE3", 4, "se3.distance_to_se3")
    return float(error) if det > 0 else _LARGE_DISTANCE


def _measure_one(measure: Any, mat: Any, size: int, what: str) -> tuple[float, float]:
    """(error, det) of ``measure(mat)`` (the core's orthogonality of one matrix); a stack of
    matrices, which the book's functions do not take, is a ShapeError as a wrong shape is."""
    pair = np.asarray(measure(mat))
    if pair.shape != (2,):
        raise _core.ShapeError(f"{what}: expected shape ({size}, {size}), got {pair.shape[:-1] + (size, size)}")
    return float(pair[0]), float(pair[1])


def _one_matrix(measured: Any, function: str, size: int, batched: str) -> tuple[float, float]:
    """The (error, det) of one matrix; a stack is refused, as the book library's ``if det > 0``
    refuses it (with numpy's "truth value ... ambiguous"), but with a ShapeError that says so."""
    pair = np.asarray(measured)  # (error, det) for one matrix, (..., 2) for a stack
    if pair.shape != (2,):
        raise _core.ShapeError(f"{function}: mat: expected one {size}×{size} matrix, got a stack of shape "
                               f"{pair.shape[:-1] + (size, size)}; screwkit.{batched} takes stacks")
    return float(pair[0]), float(pair[1])


def TestIfSO3(mat: Any) -> bool:
    """True if DistanceToSO3(mat) < 1e-3.

    >>> TestIfSO3([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]])
    False
    """
    return bool(abs(DistanceToSO3(mat)) < 1e-3)


def TestIfSE3(mat: Any) -> bool:
    """True if DistanceToSE3(mat) < 1e-3.

    >>> TestIfSE3([[1.0, 0.0, 0.0, 1.2], [0.0, 0.1, -0.95, 1.5], [0.0, 1.0, 0.1, -0.9], [0.0, 0.0, 0.1, 0.98]])
    False
    """
    return bool(abs(DistanceToSE3(mat)) < 1e-3)


# ----------------------------------------------------------------- Chapter 4


def FKinBody(M: Any, Blist: Any, thetalist: Any) -> np.ndarray:
    """Forward kinematics in the body frame: M e^{[B1]θ1} ⋯ e^{[Bn]θn} (MR eq. 4.16;
    :meth:`screwkit.Robot.fk` with frame="body"). Blist is 6×n, one screw axis per column.

    >>> M = [[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]]
    >>> Blist = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]]).T
    >>> (FKinBody(M, Blist, [np.pi / 2.0, 3, np.pi]).round(8)[:3] + 0.0).tolist()
    [[0.0, 1.0, 0.0, -5.0], [1.0, 0.0, 0.0, 4.0], [0.0, 0.0, -1.0, 1.68584073]]
    """
    return _fk(M, Blist, thetalist, "body", "FKinBody")


def FKinSpace(M: Any, Slist: Any, thetalist: Any) -> np.ndarray:
    """Forward kinematics in the space frame: e^{[S1]θ1} ⋯ e^{[Sn]θn} M (MR eq. 4.14;
    :meth:`screwkit.Robot.fk`). Slist is 6×n, one screw axis per column.

    >>> M = [[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]]
    >>> Slist = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]).T
    >>> (FKinSpace(M, Slist, [np.pi / 2.0, 3, np.pi]).round(8)[:3] + 0.0).tolist()
    [[0.0, 1.0, 0.0, -5.0], [1.0, 0.0, 0.0, 4.0], [0.0, 0.0, -1.0, 1.68584073]]
    """
    return _fk(M, Slist, thetalist, "space", "FKinSpace")


def _fk(M: Any, screws: Any, thetalist: Any, frame: str, name: str) -> np.ndarray:
    try:
        return _core.fk_screws(M, screws, thetalist, frame, tol=_EXACT)
    except _OFF_GROUP:
        pass
    m = _book.finite(M, (4, 4), "M")
    if _book.is_transform(m):
        return _core.fk_screws(m, screws, thetalist, frame, tol=MR_TOLERANCE)
    _book.warn(name, "M is not a rigid transformation", stacklevel=4)
    product = _core.fk_screws(np.eye(4), screws, thetalist, frame, tol=MR_TOLERANCE)
    with np.errstate(all="ignore"):
        return _book.result(product @ m if frame == "space" else m @ product, name)


# ----------------------------------------------------------------- Chapter 5


def JacobianBody(Blist: Any, thetalist: Any) -> np.ndarray:
    """The body Jacobian J_b (MR eq. 5.18; :meth:`screwkit.Robot.jacobian` with frame="body").

    >>> Blist = np.array([[0, 0, 1, 0, 0.2, 0.2], [1, 0, 0, 2, 0, 3],
    ...                   [0, 1, 0, 0, 2, 1], [1, 0, 0, 0.2, 0.3, 0.4]]).T
    >>> JacobianBody(Blist, [0.2, 1.1, 0.1, 1.2]).round(8)[0].tolist()
    [-0.04528405, 0.99500417, 0.0, 1.0]
    """
    return _core.jacobian_screws(Blist, thetalist, "body")


def JacobianSpace(Slist: Any, thetalist: Any) -> np.ndarray:
    """The space Jacobian J_s (MR eq. 5.11; :meth:`screwkit.Robot.jacobian`).

    >>> Slist = np.array([[0, 0, 1, 0, 0.2, 0.2], [1, 0, 0, 2, 0, 3],
    ...                   [0, 1, 0, 0, 2, 1], [1, 0, 0, 0.2, 0.3, 0.4]]).T
    >>> JacobianSpace(Slist, [0.2, 1.1, 0.1, 1.2]).round(8)[0].tolist()
    [0.0, 0.98006658, -0.09011564, 0.95749426]
    """
    return _core.jacobian_screws(Slist, thetalist, "space")


# ----------------------------------------------------------------- Chapter 6


def IKinBody(Blist: Any, M: Any, T: Any, thetalist0: Any, eomg: float, ev: float) -> tuple[np.ndarray, bool]:
    """Newton-Raphson inverse kinematics in the body frame (MR §6.2.2): from ``thetalist0``,
    θ ← θ + J_b⁺ V_b with [V_b] = log(T_sb(θ)⁻¹ T), at most 20 steps, until ‖ω_b‖ ≤ ``eomg`` and
    ‖v_b‖ ≤ ``ev``. Returns (thetalist, success), as the book's. For a solver that respects joint
    limits and restarts until it succeeds, see :meth:`screwkit.Robot.ik`.

    >>> Blist = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]]).T
    >>> M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])
    >>> T = np.array([[0, 1, 0, -5], [1, 0, 0, 4], [0, 0, -1, 1.6858], [0, 0, 0, 1]])
    >>> thetalist, success = IKinBody(Blist, M, T, [1.5, 2.5, 3], 0.01, 0.001)
    >>> thetalist.round(8).tolist(), success
    ([1.57073819, 2.999667, 3.14153913], True)
    """
    return _ik(Blist, M, T, thetalist0, eomg, ev, "body", "IKinBody")


def IKinSpace(Slist: Any, M: Any, T: Any, thetalist0: Any, eomg: float, ev: float) -> tuple[np.ndarray, bool]:
    """Newton-Raphson inverse kinematics in the space frame (the book's ``IKinSpace``):
    θ ← θ + J_s⁺ V_s with V_s = [Ad_{T_sb}] V_b; as :func:`IKinBody` otherwise.

    >>> Slist = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]).T
    >>> M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])
    >>> T = np.array([[0, 1, 0, -5], [1, 0, 0, 4], [0, 0, -1, 1.6858], [0, 0, 0, 1]])
    >>> thetalist, success = IKinSpace(Slist, M, T, [1.5, 2.5, 3], 0.01, 0.001)
    >>> thetalist.round(8).tolist(), success
    ([1.57073783, 2.99966384, 3.1415342], True)
    """
    return _ik(Slist, M, T, thetalist0, eomg, ev, "space", "IKinSpace")


def _ik(screws: Any, M: Any, T: Any, thetalist0: Any, eomg: float, ev: float, frame: str,
        name: str) -> tuple[np.ndarray, bool]:
    # (the distances computed in the core: the common case stays fast)
    measured = (_measure_one(_core.se3_orthogonality, x, 4, what) for x, what in ((M, "M"), (T, "T")))
    exact = all(error <= _EXACT and det > 0.0 for error, det in measured)
    if exact:
        q, converged, _, _, _ = _core.ik_newton(M, screws, T, thetalist0, eomg, ev, frame)
        return np.array(q), converged
    m, t = _book.finite(M, (4, 4), "M"), _book.finite(T, (4, 4), "T")
    if not (_book.is_transform(m) and _book.is_transform(t)):
        _book.warn(name, "M or T is not a rigid transformation", stacklevel=4)
    _core.jacobian_screws(screws, thetalist0, frame)  # checks the screws and the angles' length
    q0 = np.asarray(thetalist0, dtype=float).reshape(-1)
    return _book.result(_book.ik(np.asarray(screws, dtype=float).reshape(6, -1), m, t, q0, float(eomg), float(ev),
                                 frame), name)


# ----------------------------------------------------------------- Chapter 8


def ad(V: Any) -> np.ndarray:
    """The 6×6 matrix [ad_V] of a twist (MR eq. 8.38; :func:`screwkit.se3.ad`).

    >>> ad([1, 2, 3, 4, 5, 6])[3].tolist()
    [0.0, -6.0, 5.0, 0.0, -3.0, 2.0]
    """
    return _core.se3_ad(V)


# The book's dynamics functions take the robot as three lists and are called with the same lists
# over and over (a simulation loop, an exercise). Validating the lists and building a Robot costs
# more than the dynamics themselves (4.7 µs against 2 µs for the inverse dynamics of the book's
# 3-link robot), so the last robot built is kept with the exact lists it was built from and reused
# when the same lists come again. Nested lists, tuples and float64 arrays are compared by the core
# in one pass over their shapes and values (`_core.ListsKey`, about 0.1 µs for the UR5's); other
# arrays of numbers by their dtype, shape and bytes through numpy (`_ArrayKey`, about 1.8 µs).
# Lists that numpy does not turn into an array of numbers skip the cache: the core then says what
# is wrong.
# Link frames M_{i-1,i} that are not transformations to rounding (printed with a few decimals) get
# the book's own Newton-Euler arithmetic (`_mr_book_dynamics.BookChain`), which the core's Robot
# cannot represent; beyond 1e-6 with a NotARotationWarning. The cache keeps that distance too.
# Likewise a Glist entry that is not a symmetric positive semi-definite matrix (which the core
# refuses as a spatial inertia), with a ScrewkitWarning.
class _ArrayKey:
    """The lists as numpy arrays' dtypes, shapes and bytes."""

    def __init__(self, arrays: tuple[tuple[np.dtype[Any], tuple[int, ...], bytes], ...]) -> None:
        self.arrays = arrays

    @staticmethod
    def of(Mlist: Any, Glist: Any, Slist: Any) -> _ArrayKey | None:
        key = []
        for x in (Mlist, Glist, Slist):
            try:
                a = np.asarray(x)
            except (ValueError, TypeError):
                return None
            if a.dtype.kind not in "biuf":
                return None
            key.append((a.dtype, a.shape, a.tobytes()))
        return _ArrayKey(tuple(key))

    def same(self, Mlist: Any, Glist: Any, Slist: Any) -> bool:
        other = _ArrayKey.of(Mlist, Glist, Slist)
        return other is not None and other.arrays == self.arrays


_last_robot: tuple[_core.ListsKey | _ArrayKey, Any, float, bool] | None = None


def _robot(Mlist: Any, Glist: Any, Slist: Any, name: str) -> Any:
    global _last_robot
    last = _last_robot
    if last is not None and last[0].same(Mlist, Glist, Slist):
        robot, off, not_inertias = last[1], last[2], last[3]
    else:
        key = _core.lists_key(Mlist, Glist, Slist) or _ArrayKey.of(Mlist, Glist, Slist)
        if key is None:
            return _core.robot_from_lists(Mlist, Glist, Slist)
        off, not_inertias = _frames_off_group(Mlist), _not_inertias(Glist)
        book = off > _book.EXACT_TOLERANCE or not_inertias
        robot = BookChain(Mlist, Glist, Slist) if book else _core.robot_from_lists(Mlist, Glist, Slist)
        _last_robot = (key, robot, off, not_inertias)
    if off > OFF_GROUP_TOLERANCE:
        _book.warn(name, "an Mlist entry is not a rigid transformation", stacklevel=4)
    if not_inertias:
        warnings.warn(f"screwkit.mr.{name}: a Glist entry is not a symmetric positive semi-definite matrix (no "
                      "spatial inertia); computing what the book library's formula gives for it", ScrewkitWarning,
                      stacklevel=3)
    return robot


def _not_inertias(Glist: Any) -> bool:
    """Whether a Glist entry is clearly no spatial inertia: not symmetric, or an eigenvalue below
    −1e-9 times its largest entry (the core refuses those; the book computes with them)."""
    a = np.asarray(Glist)
    if a.ndim != 3 or a.shape[1:] != (6, 6) or a.dtype.kind not in "biuf" or not np.all(np.isfinite(a)):
        return False  # the core says what is wrong
    g = a.astype(float)
    scale = np.abs(g).max(axis=(1, 2))
    if np.any(np.abs(g - g.transpose(0, 2, 1)).max(axis=(1, 2)) > 1e-12 * scale):
        return True
    return bool(np.any(np.linalg.eigvalsh(g).min(axis=1) < -1e-9 * scale))


def _frames_off_group(Mlist: Any) -> float:
    """The largest distance of an Mlist entry to SE(3); 0 for lists the core will refuse anyway."""
    a = np.asarray(Mlist)
    if a.ndim != 3 or a.shape[1:] != (4, 4) or a.shape[0] < 2 or a.dtype.kind not in "biuf" or \
            not np.all(np.isfinite(a)):
        return 0.0
    with np.errstate(all="ignore"):
        R = a[:, :3, :3].astype(float)
        if np.any(np.linalg.det(R) <= 0.0):
            return float("inf")
        orthogonality = np.linalg.norm(R.transpose(0, 2, 1) @ R - np.eye(3), axis=(1, 2))
        bottom = np.linalg.norm(a[:, 3] - np.array([0.0, 0.0, 0.0, 1.0]), axis=1)
    return float(max(orthogonality.max(), bottom.max()))


def _tip_wrenches(Ftipmat: Any) -> Any:
    # The book's docstrings say to pass a zero when there are no tip forces (its own code then
    # fails with an IndexError); a zero stands for zero wrenches here (None: the default).
    if np.isscalar(Ftipmat) or (isinstance(Ftipmat, np.ndarray) and Ftipmat.ndim == 0):
        if isinstance(Ftipmat, (int, float, np.number, np.ndarray)) and Ftipmat == 0:
            return None
        raise _core.ShapeError(f"Ftipmat: expected shape (N, 6), or 0 for no tip forces, got {Ftipmat!r}")
    return Ftipmat


def InverseDynamics(thetalist: Any, dthetalist: Any, ddthetalist: Any, g: Any, Ftip: Any, Mlist: Any, Glist: Any,
                    Slist: Any) -> np.ndarray:
    """Inverse dynamics by the recursive Newton-Euler algorithm (MR §8.3.2;
    :meth:`screwkit.Robot.inverse_dynamics`).

    >>> from screwkit.mr import _three_link
    >>> Mlist, Glist, Slist = _three_link()
    >>> InverseDynamics([0.1, 0.1, 0.1], [0.1, 0.2, 0.3], [2, 1.5, 1], [0, 0, -9.8], [1, 1, 1, 1, 1, 1],
    ...                 Mlist, Glist, Slist).round(8).tolist()
    [74.69616155, -33.06766016, -3.23057314]
    """
    robot = _robot(Mlist, Glist, Slist, "InverseDynamics")
    return robot.inverse_dynamics(thetalist, dthetalist, ddthetalist, gravity=g, f_tip=Ftip)


def MassMatrix(thetalist: Any, Mlist: Any, Glist: Any, Slist: Any) -> np.ndarray:
    """The mass matrix M(θ) (MR eq. 8.57; :meth:`screwkit.Robot.mass_matrix`), by the
    composite-rigid-body algorithm rather than n calls of inverse dynamics.

    >>> from screwkit.mr import _three_link
    >>> MassMatrix([0.1, 0.1, 0.1], *_three_link()).round(6)[0].tolist()
    [22.543338, -0.307147, -0.007184]
    """
    return _robot(Mlist, Glist, Slist, "MassMatrix").mass_matrix(thetalist)


def VelQuadraticForces(thetalist: Any, dthetalist: Any, Mlist: Any, Glist: Any, Slist: Any) -> np.ndarray:
    """The Coriolis and centripetal terms c(θ, θ̇) (:meth:`screwkit.Robot.velocity_forces`).

    >>> from screwkit.mr import _three_link
    >>> VelQuadraticForces([0.1, 0.1, 0.1], [0.1, 0.2, 0.3], *_three_link()).round(8).tolist()
    [0.26453118, -0.05505157, -0.00689132]
    """
    return _robot(Mlist, Glist, Slist, "VelQuadraticForces").velocity_forces(thetalist, dthetalist)


def GravityForces(thetalist: Any, g: Any, Mlist: Any, Glist: Any, Slist: Any) -> np.ndarray:
    """The gravity torques g(θ) (:meth:`screwkit.Robot.gravity_forces`).

    >>> from screwkit.mr import _three_link
    >>> GravityForces([0.1, 0.1, 0.1], [0, 0, -9.8], *_three_link()).round(8).tolist()
    [28.40331262, -37.64094817, -5.4415892]
    """
    return _robot(Mlist, Glist, Slist, "GravityForces").gravity_forces(thetalist, gravity=g)


def EndEffectorForces(thetalist: Any, Ftip: Any, Mlist: Any, Glist: Any, Slist: Any) -> np.ndarray:
    """The torques Jᵀ(θ) F_tip for a tip wrench in the end-effector frame
    (:meth:`screwkit.Robot.end_effector_forces`).

    >>> from screwkit.mr import _three_link
    >>> EndEffectorForces([0.1, 0.1, 0.1], [1, 1, 1, 1, 1, 1], *_three_link()).round(8).tolist()
    [1.40954608, 1.85771497, 1.392409]
    """
    return _robot(Mlist, Glist, Slist, "EndEffectorForces").end_effector_forces(thetalist, Ftip)


def ForwardDynamics(thetalist: Any, dthetalist: Any, taulist: Any, g: Any, Ftip: Any, Mlist: Any, Glist: Any,
                    Slist: Any) -> np.ndarray:
    """Forward dynamics θ̈ (MR §8.5; :meth:`screwkit.Robot.forward_dynamics`), by the O(n)
    articulated-body algorithm rather than forming and solving M θ̈ = τ − h.

    >>> from screwkit.mr import _three_link
    >>> ForwardDynamics([0.1, 0.1, 0.1], [0.1, 0.2, 0.3], [0.5, 0.6, 0.7], [0, 0, -9.8], [1, 1, 1, 1, 1, 1],
    ...                 *_three_link()).round(8).tolist()
    [-0.97392907, 25.58466784, -32.91499212]
    """
    robot = _robot(Mlist, Glist, Slist, "ForwardDynamics")
    return robot.forward_dynamics(thetalist, dthetalist, taulist, gravity=g, f_tip=Ftip)


def EulerStep(thetalist: Any, dthetalist: Any, ddthetalist: Any, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One Euler step: (θ + dt θ̇, θ̇ + dt θ̈).

    >>> [x.round(8).tolist() for x in EulerStep([0.1, 0.1, 0.1], [0.1, 0.2, 0.3], [2, 1.5, 1], 0.1)]
    [[0.11, 0.12, 0.13], [0.3, 0.35, 0.4]]
    """
    return _core.euler_step(thetalist, dthetalist, ddthetalist, float(dt))


def InverseDynamicsTrajectory(thetamat: Any, dthetamat: Any, ddthetamat: Any, g: Any, Ftipmat: Any, Mlist: Any,
                              Glist: Any, Slist: Any) -> np.ndarray:
    """The torques along a trajectory, one row per time step (N×n; a batch of
    :meth:`screwkit.Robot.inverse_dynamics`). ``Ftipmat`` is N×6, or 0 for no tip forces. Always
    floating point (the book's returns integer torques for integer trajectories).

    >>> from screwkit.mr import _three_link
    >>> q = [[0.1, 0.1, 0.1], [0.2, 0.1, 0.0]]
    >>> taus = InverseDynamicsTrajectory(q, np.zeros((2, 3)), np.zeros((2, 3)), [0, 0, -9.8], 0, *_three_link())
    >>> bool(np.allclose(taus[0], GravityForces(q[0], [0, 0, -9.8], *_three_link())))
    True
    """
    robot = _robot(Mlist, Glist, Slist, "InverseDynamicsTrajectory")
    return robot.inverse_dynamics(thetamat, dthetamat, ddthetamat, gravity=g, f_tip=_tip_wrenches(Ftipmat))


def ForwardDynamicsTrajectory(thetalist: Any, dthetalist: Any, taumat: Any, g: Any, Ftipmat: Any, Mlist: Any,
                              Glist: Any, Slist: Any, dt: float, intRes: int) -> tuple[np.ndarray, np.ndarray]:
    """Simulates the motion under a torque history (N×n), by ``intRes`` Euler steps per ``dt``
    (:meth:`screwkit.Robot.simulate`). Returns (thetamat, dthetamat), N×n each; row 0 is the
    initial state. ``Ftipmat`` is N×6, or 0 for no tip forces.

    >>> from screwkit.mr import _three_link
    >>> hold = GravityForces([0.1, 0.1, 0.1], [0, 0, -9.8], *_three_link())   # torques that hold it still
    >>> thetamat, dthetamat = ForwardDynamicsTrajectory([0.1, 0.1, 0.1], [0, 0, 0], [hold] * 3, [0, 0, -9.8], 0,
    ...                                                 *_three_link(), 0.1, 8)
    >>> thetamat.shape, bool(np.allclose(thetamat, 0.1) and np.allclose(dthetamat, 0.0))
    ((3, 3), True)
    """
    substeps = float(intRes)
    if not (1 <= substeps <= 2**32 and substeps.is_integer()):
        raise _core.ScrewkitError(f"intRes: expected a whole number of Euler steps from 1 to 2**32, got {intRes!r}")
    robot = _robot(Mlist, Glist, Slist, "ForwardDynamicsTrajectory")
    return robot.simulate(thetalist, dthetalist, taumat, float(dt), gravity=g, f_tips=_tip_wrenches(Ftipmat),
                          substeps=int(substeps))


def _three_link() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The book library's 3-link example robot (Mlist, Glist, Slist), as printed in its docstrings."""
    r = _core.load_robot("three_link")
    frames, inertias = r.link_frames, r.inertias
    assert frames is not None and inertias is not None  # the built-in has both
    return frames, inertias, r.screws_space


# Chapter 9 and 11: trajectory generation, robot control.

__all__ += ["CubicTimeScaling", "QuinticTimeScaling", "JointTrajectory", "ScrewTrajectory", "CartesianTrajectory",
            "ComputedTorque", "SimulateControl"]


def _number(x: Any, what: str) -> float:
    a = np.asarray(x) if isinstance(x, (int, float, np.number, np.ndarray)) else None
    if a is None or a.shape != () or a.dtype.kind not in "biuf":
        raise _core.ScrewkitError(f"{what}: expected a real number, got {x!r}")
    return float(a)


def _times(Tf: Any, N: Any, method: Any) -> tuple[Any, np.ndarray]:
    """The time scaling of a `method` (3: cubic, 5: quintic) and its s at N evenly spaced times."""
    count = _number(N, "N")
    if not 2 <= count < 2**32 + 1:  # the book truncates N (int(N)) and divides by N - 1
        raise _core.ScrewkitError(f"N: expected a number of points ≥ 2 (the first and the last), got {N!r}")
    m = _number(method, "method")
    if m not in (3.0, 5.0):
        warnings.warn(f"screwkit.mr: method {method!r} is neither 3 (cubic) nor 5 (quintic); taken as quintic, "
                      "as the book library does", ScrewkitWarning, stacklevel=3)
    T = _number(Tf, "Tf")
    scaling = _core.TimeScaling.cubic(T) if m == 3.0 else _core.TimeScaling.quintic(T)
    n = int(count)
    return scaling, scaling(np.arange(n) * (T / (n - 1.0)))[0]


def CubicTimeScaling(Tf: Any, t: Any) -> Any:
    """s(t) = 3(t/T)² − 2(t/T)³ (MR eq. 9.4; :func:`screwkit.trajectory.cubic`). Held at 0 before
    t = 0 and at 1 after Tf (the book's polynomial runs on beyond them).

    >>> round(CubicTimeScaling(2, 0.6), 12)
    0.216
    """
    return _scaling(_core.TimeScaling.cubic, Tf, t, lambda x: 3.0 * x**2 - 2.0 * x**3)


def QuinticTimeScaling(Tf: Any, t: Any) -> Any:
    """s(t) = 10(t/T)³ − 15(t/T)⁴ + 6(t/T)⁵ (:func:`screwkit.trajectory.quintic`), held outside
    [0, Tf] like :func:`CubicTimeScaling`.

    >>> round(QuinticTimeScaling(2, 0.6), 12)
    0.16308
    """
    return _scaling(_core.TimeScaling.quintic, Tf, t, lambda x: 10.0 * x**3 - 15.0 * x**4 + 6.0 * x**5)


def _scaling(kind: Any, Tf: Any, t: Any, polynomial: Any) -> Any:
    """The core's time scaling on [0, Tf]; outside, the book's polynomial runs on (the core holds
    s at 0 and 1 there)."""
    T = _number(Tf, "Tf")
    s = kind(T)(t)[0]
    x = np.asarray(t, dtype=float) / T
    outside = (x < 0.0) | (x > 1.0)
    if not np.any(outside):
        return s
    with np.errstate(all="ignore"):
        beyond = _book.result(polynomial(x), "TimeScaling (the book's polynomial beyond [0, Tf])")
    return float(beyond) if np.ndim(s) == 0 else np.where(outside, beyond, s)


def JointTrajectory(thetastart: Any, thetaend: Any, Tf: Any, N: Any, method: Any) -> np.ndarray:
    """The straight line in joint space under a cubic (method 3) or quintic (5) time scaling, N
    rows Tf/(N − 1) apart (:func:`screwkit.trajectory.joint_line`). N < 2 and other methods
    raise :class:`screwkit.ScrewkitError` (the book's divides by zero, or silently takes any
    other method as quintic).

    >>> JointTrajectory([1, 0, 0, 1, 1, 0.2, 0, 1], [1.2, 0.5, 0.6, 1.1, 2, 2, 0.9, 1], 4, 6, 3)[1].round(4).tolist()
    [1.0208, 0.052, 0.0624, 1.0104, 1.104, 0.3872, 0.0936, 1.0]
    """
    _, s = _times(Tf, N, method)
    return _core.joint_line_sample(thetastart, thetaend, s)[0]


def ScrewTrajectory(Xstart: Any, Xend: Any, Tf: Any, N: Any, method: Any) -> list[np.ndarray]:
    """N poses along the constant screw motion X_start exp(log(X_start⁻¹ X_end) s(t))
    (:func:`screwkit.trajectory.screw_path`); the last is X_end also for rotations by (or
    within 1e-6 of) π, where the book's logarithm is wrong.

    >>> Xs = ScrewTrajectory(np.array([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]]),
    ...                      np.array([[0, 0, 1, 0.1], [1, 0, 0, 0], [0, 1, 0, 4.1], [0, 0, 0, 1]]), 5, 4, 3)
    >>> Xs[1].round(3)[:3].tolist()
    [[0.904, -0.25, 0.346, 0.441], [0.346, 0.904, -0.25, 0.529], [-0.25, 0.346, 0.904, 1.601]]
    """
    _, s = _times(Tf, N, method)
    start, end = _book.finite(Xstart, (4, 4), "Xstart"), _book.finite(Xend, (4, 4), "Xend")
    if max(_book.transform_distance(start), _book.transform_distance(end)) <= _book.EXACT_TOLERANCE:
        return list(_core.screw_path(start, end, s, tol=MR_TOLERANCE))
    if not (_book.is_transform(start) and _book.is_transform(end)):
        _book.warn("ScrewTrajectory", "Xstart or Xend is not a rigid transformation")
    log = _book.result(_book.log6_as_mr(_book.trans_inv(start) @ end), "ScrewTrajectory")
    with np.errstate(all="ignore"):
        return [_book.result(start @ _book.exp6_as_mr(log * si), "ScrewTrajectory") for si in s]


def CartesianTrajectory(Xstart: Any, Xend: Any, Tf: Any, N: Any, method: Any) -> list[np.ndarray]:
    """N poses with the origin on the straight line and the rotation decoupled
    (:func:`screwkit.trajectory.cartesian_path`).

    >>> Xs = CartesianTrajectory(np.array([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]]),
    ...                          np.array([[0, 0, 1, 0.1], [1, 0, 0, 0], [0, 1, 0, 4.1], [0, 0, 0, 1]]), 5, 4, 5)
    >>> Xs[1].round(3)[:3].tolist()
    [[0.937, -0.214, 0.277, 0.811], [0.277, 0.937, -0.214, 0.0], [-0.214, 0.277, 0.937, 1.651]]
    """
    _, s = _times(Tf, N, method)
    start, end = _book.finite(Xstart, (4, 4), "Xstart"), _book.finite(Xend, (4, 4), "Xend")
    if max(_book.transform_distance(start), _book.transform_distance(end)) <= _book.EXACT_TOLERANCE:
        return list(_core.cartesian_path(start, end, s, tol=MR_TOLERANCE))
    if not (_book.is_transform(start) and _book.is_transform(end)):
        _book.warn("CartesianTrajectory", "Xstart or Xend is not a rigid transformation")
    R0, p0, p1 = start[:3, :3], start[:3, 3], end[:3, 3]
    log = _book.result(_book.log3_as_mr(R0.T @ end[:3, :3]), "CartesianTrajectory")
    with np.errstate(all="ignore"):
        return [_book.result(_book.transform(R0 @ _book.exp3_as_mr(log * si), si * p1 + (1.0 - si) * p0),
                             "CartesianTrajectory") for si in s]


def ComputedTorque(thetalist: Any, dthetalist: Any, eint: Any, g: Any, Mlist: Any, Glist: Any, Slist: Any,
                   thetalistd: Any, dthetalistd: Any, ddthetalistd: Any, Kp: Any, Ki: Any, Kd: Any) -> np.ndarray:
    """The computed-torque law M(θ)(Kp e + Ki (eint + e) + Kd ė + θ̈_d) + h(θ, θ̇), e = θ_d − θ
    (MR eq. 11.35; :func:`screwkit.control.computed_torque`), one Newton-Euler pass.

    >>> from screwkit.mr import _three_link
    >>> ComputedTorque([0.1, 0.1, 0.1], [0.1, 0.2, 0.3], [0.2, 0.2, 0.2], [0, 0, -9.8], *_three_link(),
    ...                [1.0, 1.0, 1.0], [2, 1.2, 2], [0.1, 0.1, 0.1], 1.3, 1.2, 1.1).round(8).tolist()
    [133.00525246, -29.94223324, -3.03276856]
    """
    gains = [_number(k, name) for k, name in ((Kp, "Kp"), (Ki, "Ki"), (Kd, "Kd"))]
    robot = _robot(Mlist, Glist, Slist, "ComputedTorque")
    if isinstance(robot, BookChain):
        return robot.computed_torque(thetalist, dthetalist, eint, g, thetalistd, dthetalistd, ddthetalistd, *gains)
    return _core.computed_torque(robot, thetalist, dthetalist, eint, g, thetalistd,
                                 dthetalistd, ddthetalistd, *gains, book_integral=True)


def SimulateControl(thetalist: Any, dthetalist: Any, g: Any, Ftipmat: Any, Mlist: Any, Glist: Any, Slist: Any,
                    thetamatd: Any, dthetamatd: Any, ddthetamatd: Any, gtilde: Any, Mtildelist: Any,
                    Gtildelist: Any, Kp: Any, Ki: Any, Kd: Any, dt: float,
                    intRes: Any) -> tuple[np.ndarray, np.ndarray]:
    """Simulates computed-torque control with the model (gtilde, Mtildelist, Gtildelist) of the
    robot (g, Mlist, Glist), tracking the reference rows, ``intRes`` Euler steps per ``dt``; the
    loop runs in the core. Returns (taumat, thetamat), N×n each, and opens no plot window (the
    book's blocks on one). ``Ftipmat`` is N×6, or 0 for no tip forces.

    >>> from screwkit.mr import _three_link
    >>> ref = np.full((5, 3), 0.1)
    >>> taumat, thetamat = SimulateControl([0.1] * 3, [0] * 3, [0, 0, -9.8], 0, *_three_link(), ref, 0 * ref,
    ...                                    0 * ref, [0, 0, -9.8], *_three_link()[:2], 20, 10, 18, 0.01, 10)
    >>> thetamat.shape, bool(np.allclose(thetamat, 0.1))
    ((5, 3), True)
    """
    steps = _number(intRes, "intRes")
    if not (1 <= steps <= 2**32 and steps.is_integer()):
        raise _core.ScrewkitError(f"intRes: expected a whole number of Euler steps from 1 to 2**32, got {intRes!r}")
    kp, ki, kd = (_number(k, name) for k, name in ((Kp, "Kp"), (Ki, "Ki"), (Kd, "Kd")))
    robot = _robot(Mlist, Glist, Slist, "SimulateControl")
    model = _robot(Mtildelist, Gtildelist, Slist, "SimulateControl")
    if isinstance(robot, BookChain) or isinstance(model, BookChain):
        return _book_simulate_control(robot, model, thetalist, dthetalist, g, gtilde, _tip_wrenches(Ftipmat),
                                      thetamatd, dthetamatd, ddthetamatd, kp, ki, kd, float(dt), int(steps))
    return _core.simulate_control_book(robot, model, thetalist, dthetalist, g, gtilde, _tip_wrenches(Ftipmat),
                                       thetamatd, dthetamatd, ddthetamatd, kp, ki, kd, float(dt), int(steps))
