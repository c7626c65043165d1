"""The book library's formulas, written out in numpy, for :mod:`screwkit.mr`'s off-group inputs.

``screwkit.mr`` sends every rotation, transformation and unit axis to the core. A matrix that is
further than :data:`OFF_GROUP_TOLERANCE` from what the function expects (a rotation printed with
three decimals, say) is none of those, and the core's algorithms, which rely on the group's
structure, have no meaning for it. The book library still answers: its formulas are plain
arithmetic on the entries. These functions are that arithmetic, so ``screwkit.mr`` gives the same
numbers for such inputs (and warns with :class:`screwkit.NotARotationWarning`).

Each function follows the book's equation, not its code: MR eq. 3.51 (Rodrigues), the logarithm
algorithm of §3.2.3.3, eq. 3.88 and the SE(3) logarithm of §3.3.3.2, eq. 3.20 (the adjoint).
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from screwkit import _core
from screwkit._warnings import NotARotationWarning

#: How far an input may be from a rotation (‖RᵀR − I‖_F, and det R > 0), a transformation (also
#: its last row), a skew-symmetric matrix (‖A + Aᵀ‖_F) or a unit vector (|‖s‖ − 1|) before
#: ``screwkit.mr`` stops calling the core and computes the book's formula on it, with a warning.
OFF_GROUP_TOLERANCE = 1e-6

#: Within this of a rotation (‖RᵀR − I‖_F) a matrix is one to rounding: there the core's algorithms
#: and the book's formulas agree to about 20 times this, relative. Between it and
#: :data:`OFF_GROUP_TOLERANCE` (a rotation printed with 8 to 11 decimals, say) the logarithms and
#: exponentials take the book's formulas, so as to give the book's numbers to 1e-9, except where
#: the book's answer is wrong (:func:`book_log_is_wrong`).
EXACT_TOLERANCE = 1e-12

#: Closer than this to π the book's θ/(2 sin θ)(R − Rᵀ) loses more than 1e-9 (relative): θ from
#: arccos((tr R − 1)/2) carries an error ε/(π − θ), and θ/sin θ amplifies it by 1/(π − θ) again.
NEAR_PI = 1e-3
_COS_NEAR_PI = float(np.cos(np.pi - NEAR_PI))

#: The book library's ``NearZero`` threshold.
_NEAR_ZERO = 1e-6

Array = NDArray[np.float64]
F = TypeVar("F", bound=Callable[..., Any])


def quiet(f: F) -> F:
    """Runs f without numpy's floating-point warnings: the book's formulas on huge or degenerate
    input overflow or divide by zero, and the callers check the results (:func:`result`)."""

    @functools.wraps(f)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with np.errstate(all="ignore"):
            return f(*args, **kwargs)

    return wrapper  # type: ignore[return-value]


def warn(function: str, what: str, stacklevel: int = 3) -> None:
    """One NotARotationWarning, attributed to the caller of the public ``mr`` function.

    The text is fixed for each (function, argument) so Python's registry shows it once per call
    site."""
    warnings.warn(
        f"screwkit.mr.{function}: {what}; computing what the book library's formula gives for it "
        "(screwkit.so3.project / screwkit.se3.project give the nearest rotation or transformation)",
        NotARotationWarning,
        stacklevel=stacklevel,
    )


def finite(x: Any, shape: tuple[int, ...], what: str) -> Array:
    """x as a float64 array of the given shape with finite entries, else the core's errors."""
    try:
        raw = np.asarray(x)
    except (TypeError, ValueError) as e:
        raise _core.ShapeError(f"{what}: expected an array of shape {shape}, got {type(x).__name__}") from e
    if raw.dtype.kind not in "biuf":
        raise _core.ScrewkitError(f"{what}: expected real numbers, got an array of dtype {raw.dtype}")
    a = raw.astype(float)
    if a.shape != shape:
        raise _core.ShapeError(f"{what}: expected shape {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise _core.NonFiniteError(f"{what}: contains NaN or infinity")
    return a


@quiet
def rotation_distance(R: Array) -> float:
    """‖RᵀR − I‖_F, or infinity when det R ≤ 0."""
    if float(np.linalg.det(R)) <= 0.0:
        return float("inf")
    return float(np.linalg.norm(R.T @ R - np.eye(3)))


@quiet
def transform_distance(T: Array) -> float:
    """The larger of the rotation block's :func:`rotation_distance` and the last row's distance
    to (0, 0, 0, 1)."""
    bottom = float(np.linalg.norm(T[3] - np.array([0.0, 0.0, 0.0, 1.0])))
    return max(bottom, rotation_distance(T[:3, :3]))


def is_rotation(R: Array) -> bool:
    return rotation_distance(R) <= OFF_GROUP_TOLERANCE


def is_transform(T: Array) -> bool:
    return transform_distance(T) <= OFF_GROUP_TOLERANCE


@quiet
def is_skew(A: Array) -> bool:
    return float(np.linalg.norm(A + A.T)) <= OFF_GROUP_TOLERANCE


@quiet
def is_twist_matrix(A: Array) -> bool:
    return is_skew(A[:3, :3]) and float(np.linalg.norm(A[3])) <= OFF_GROUP_TOLERANCE


@quiet
def book_log_is_wrong(R: Array) -> bool:
    """Where the book's logarithm of a rotation is wrong: (tr R − 1)/2 rounds to 1 (the book
    returns zero for angles below about 1.5e-8) or the angle is within :data:`NEAR_PI` of π."""
    c = (np.trace(R) - 1.0) / 2.0
    return bool(c >= 1.0 or c <= _COS_NEAR_PI)


def result(a: Any, function: str) -> Any:
    """a (an array, or a tuple of them), unless the book's formula gave NaN or infinity for this
    input: then a NotARotationError (a ScrewkitError) that says so."""
    parts = a if isinstance(a, tuple) else (a,)
    if not all(np.all(np.isfinite(np.asarray(x, dtype=float))) for x in parts):
        raise _core.NotARotationError(
            f"screwkit.mr.{function}: the book's formula has no finite value for this input (the book "
            "library returns NaN or infinity); is the matrix a rotation or transformation, and are the "
            "numbers of a sensible size?"
        )
    return a


def skew(w: Array) -> Array:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def unskew(A: Array) -> Array:
    """The book's so3ToVec: the entries (2,1), (0,2), (1,0), whatever the rest holds."""
    return np.array([A[2, 1], A[0, 2], A[1, 0]])


@quiet
def exp3(A: Array) -> Array:
    """Rodrigues' formula with [ω̂] = A/θ, θ = ‖(A21, A02, A10)‖ (MR eq. 3.51), on A as given."""
    theta = float(np.linalg.norm(unskew(A)))
    if theta < _NEAR_ZERO:
        return np.eye(3)
    w = A / theta
    return np.eye(3) + np.sin(theta) * w + (1.0 - np.cos(theta)) * (w @ w)


@quiet
def log3(R: Array) -> Array:
    """The three cases of the book's logarithm (MR §3.2.3.3), on R as given."""
    return _log3(R)


def _log3(R: Array) -> Array:
    c = (np.trace(R) - 1.0) / 2.0
    if c >= 1.0:
        return np.zeros((3, 3))
    if c <= -1.0:
        # a column of R + I = 2ω̂ω̂ᵀ (MR eq. 3.58-3.60): the third if its diagonal entry is not
        # near zero, else the second, else the first
        k = 2 if abs(1.0 + R[2, 2]) >= _NEAR_ZERO else 1 if abs(1.0 + R[1, 1]) >= _NEAR_ZERO else 0
        w = (R + np.eye(3))[:, k] / np.sqrt(2.0 * (1.0 + R[k, k]))
        return skew(np.pi * w)
    theta = float(np.arccos(c))
    return theta / (2.0 * np.sin(theta)) * (R - R.T)


def transform(R: Array, p: Array) -> Array:
    return np.r_[np.c_[R, p], [[0.0, 0.0, 0.0, 1.0]]]


@quiet
def trans_inv(T: Array) -> Array:
    Rt = T[:3, :3].T
    return transform(Rt, -Rt @ T[:3, 3])


@quiet
def adjoint(T: Array) -> Array:
    R, p = T[:3, :3], T[:3, 3]
    out = np.zeros((6, 6))
    out[:3, :3] = R
    out[3:, 3:] = R
    out[3:, :3] = skew(p) @ R
    return out


@quiet
def exp6(A: Array) -> Array:
    """exp of a 4×4 matrix read as [[ω̂θ, vθ], ...] (MR eq. 3.88), on A as given."""
    W, v = A[:3, :3], A[:3, 3]
    theta = float(np.linalg.norm(unskew(W)))
    if theta < _NEAR_ZERO:
        return transform(np.eye(3), v)
    w = W / theta
    g = np.eye(3) * theta + (1.0 - np.cos(theta)) * w + (theta - np.sin(theta)) * (w @ w)
    return transform(exp3(W), g @ v / theta)


@quiet
def log6(T: Array) -> Array:
    """The book's SE(3) logarithm (MR §3.3.3.2), on T as given. The angle is the arccos of
    (tr R − 1)/2 clipped to [−1, 1] (the book takes it unclipped and returns NaN below −1)."""
    R, p = T[:3, :3], T[:3, 3]
    W = log3(R)
    if not np.all(np.isfinite(W)):
        return np.full((4, 4), np.nan)
    out = np.zeros((4, 4))
    if not np.any(W):
        out[:3, 3] = p
        return out
    theta = float(np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)))
    g_inv = np.eye(3) - W / 2.0 + (1.0 / theta - 1.0 / np.tan(theta / 2.0) / 2.0) * (W @ W) / theta
    out[:3, :3] = W
    out[:3, 3] = g_inv @ p
    return out


@quiet
def fk(M: Array, screws: Array, theta: Array, frame: str) -> Array:
    """The product of exponentials (MR eq. 4.14 / 4.16) with M as given."""
    product = np.eye(4)
    for k in range(screws.shape[1]):
        S = screws[:, k] * theta[k]
        product = product @ exp6(np.r_[np.c_[skew(S[:3]), S[3:]], np.zeros((1, 4))])
    return product @ M if frame == "space" else M @ product


@quiet
def ik(screws: Array, M: Array, T: Array, theta0: Array, eomg: float, ev: float, frame: str) -> tuple[Array, bool]:
    """The book's Newton-Raphson iteration (MR §6.2.2), at most 20 steps, on M and T as given."""
    theta = theta0.copy()

    def error() -> Array:
        t_sb = fk(M, screws, theta, frame)
        V = result(log6_as_mr(trans_inv(t_sb) @ T), "IKin")
        Vb = np.r_[unskew(V[:3, :3]), V[:3, 3]]
        return adjoint(t_sb) @ Vb if frame == "space" else Vb

    V = error()
    done = bool(np.linalg.norm(V[:3]) <= eomg and np.linalg.norm(V[3:]) <= ev)
    for _ in range(20):
        if done:
            break
        J = _core.jacobian_screws(screws, theta, frame)
        theta = theta + np.linalg.pinv(J) @ V
        V = error()
        done = bool(np.linalg.norm(V[:3]) <= eomg and np.linalg.norm(V[3:]) <= ev)
    return theta, done


@quiet
def book_exp_is_wrong(W: Array) -> bool:
    """Where the book's exponential is wrong: it rounds rotations below 1e-6 rad (its NearZero)
    to none at all."""
    return float(np.linalg.norm(unskew(W))) < _NEAR_ZERO


# The logarithms and exponentials as screwkit.mr computes them (without its warnings): the core
# for a rotation to rounding and where the book's formula is wrong, the book's formula otherwise.


@quiet
def log3_as_mr(R: Array) -> Array:
    d = rotation_distance(R)
    if d <= EXACT_TOLERANCE or (d <= OFF_GROUP_TOLERANCE and book_log_is_wrong(R)):
        return np.asarray(_core.so3_log_hat(R, tol=OFF_GROUP_TOLERANCE), dtype=float)
    return log3(R)


@quiet
def log6_as_mr(T: Array) -> Array:
    d = transform_distance(T)
    if d <= EXACT_TOLERANCE or (d <= OFF_GROUP_TOLERANCE and book_log_is_wrong(T[:3, :3])):
        return np.asarray(_core.se3_log_hat(T, tol=OFF_GROUP_TOLERANCE), dtype=float)
    return log6(T)


@quiet
def exp3_as_mr(A: Array) -> Array:
    if np.array_equal(A, -A.T) or (is_skew(A) and book_exp_is_wrong(A)):
        return np.asarray(_core.so3_exp_hat(A, tol=OFF_GROUP_TOLERANCE), dtype=float)
    return exp3(A)


@quiet
def exp6_as_mr(A: Array) -> Array:
    W = A[:3, :3]
    if (np.array_equal(W, -W.T) and not np.any(A[3])) or (is_twist_matrix(A) and book_exp_is_wrong(W)):
        return np.asarray(_core.se3_exp_hat(A, tol=OFF_GROUP_TOLERANCE), dtype=float)
    return exp6(A)
