"""Chapter 9: trajectory generation.

- Time scalings s(t) from 0 to 1, at rest at both ends (MR §9.2.2): :func:`cubic`,
  :func:`quintic`, :func:`trapezoidal` (any two of v, a, T, with the book's feasibility checks)
  and the jerk-limited :func:`s_curve`. Each is a :class:`TimeScaling`; calling it with times
  gives (s, ṡ, s̈).
- Joint paths θ(s), s ∈ [0, 1] (:class:`JointPath`): :func:`joint_line`, :func:`waypoints`
  (smooth through them) and :func:`from_callable` for any θ(s) with its derivatives.
- Task-space paths: :func:`screw_path` and :func:`cartesian_path` (MR §9.2.1).
- Via-point trajectories in time: :func:`via_points` (MR §9.3), cubic or quintic.
- :func:`time_optimal`: the minimum-time motion along a joint path under torque (and optional
  speed and acceleration) limits (MR §9.4).

>>> import numpy as np
>>> from screwkit import trajectory
>>> s, s_dot, s_ddot = trajectory.cubic(2.0)(0.6)
>>> round(s, 6)
0.216
>>> line = trajectory.joint_line([0.0, 0.0], [1.0, 2.0])
>>> line(0.5).tolist()
[0.5, 1.0]
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from screwkit import _core
from screwkit._core import TimeScaling

__all__ = [
    "JointPath",
    "TimeOptimalResult",
    "TimeScaling",
    "cartesian_path",
    "cubic",
    "from_callable",
    "joint_line",
    "quintic",
    "s_curve",
    "screw_path",
    "time_optimal",
    "trapezoidal",
    "via_points",
    "waypoints",
]

#: Samples of s on which :func:`time_optimal` works when no grid is given.
DEFAULT_GRID = 1001
#: Grids of at least this many samples show a progress bar (on a terminal) while the path is sampled.
PROGRESS_MIN_SAMPLES = 50_000
#: The path is sampled this many values of s at a time when a bar is shown.
PROGRESS_CHUNK = 5000


def cubic(T: float) -> TimeScaling:
    """The cubic time scaling s = 3(t/T)² − 2(t/T)³ (MR eq. 9.4-9.5).

    >>> cubic(2.0).duration
    2.0
    """
    return TimeScaling.cubic(T)


def quintic(T: float) -> TimeScaling:
    """The quintic time scaling s = 10(t/T)³ − 15(t/T)⁴ + 6(t/T)⁵, zero acceleration at the ends.

    >>> round(quintic(2.0)(0.6)[0], 5)
    0.16308
    """
    return TimeScaling.quintic(T)


def trapezoidal(*, v: float | None = None, a: float | None = None, T: float | None = None) -> TimeScaling:
    """The trapezoidal time scaling from exactly two of the coasting velocity v, the
    acceleration a and the duration T (MR §9.2.2.2); infeasible pairs (v²/a > 1, vT ∉ (1, 2],
    aT² < 4) raise :class:`screwkit.ScrewkitError` saying which condition fails.

    >>> trapezoidal(v=1.0, a=2.0).duration
    1.5
    """
    return TimeScaling.trapezoidal(v=v, a=a, T=T)


def s_curve(v: float, a: float, j: float) -> TimeScaling:
    """The shortest jerk-limited (S-curve) time scaling with |ṡ| ≤ v, |s̈| ≤ a, |s⃛| ≤ j.

    >>> ts = s_curve(1.0, 2.0, 10.0)
    >>> [round(float(x), 9) for x in ts(ts.duration)]
    [1.0, 0.0, 0.0]
    """
    return TimeScaling.s_curve(v, a, j)


class JointPath:
    """A joint path θ(s), s ∈ [0, 1]. ``sample(s)`` gives (θ, θ', θ'') at the values s, each
    (N, n); calling the path gives θ alone ((n,) for a number s)."""

    dof: int

    def sample(self, s: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(θ(s), dθ/ds, d²θ/ds²) at the values ``s`` (N,), each (N, n): with a time scaling,
        θ̇ = θ' ṡ and θ̈ = θ' s̈ + θ'' ṡ² (MR §9.1)."""
        raise NotImplementedError

    def __call__(self, s: Any) -> np.ndarray:
        values = _path_parameters(s)
        scalar = np.ndim(s) == 0
        q = self.sample(values)[0]
        return q[0] if scalar else q


def _path_parameters(s: Any) -> np.ndarray:
    """``s`` (a number or (N,)) as a float64 array (N,), or a ScrewkitError saying what it is."""
    try:
        raw = np.asarray(s)
    except (TypeError, ValueError) as e:  # a ragged list
        raise _core.ShapeError(f"s: expected a number or an array (N,) of path parameters, got {type(s).__name__}") \
            from e
    if raw.dtype.kind not in "biuf":
        raise _core.ScrewkitError(f"s: expected real numbers (path parameters in [0, 1]), got "
                                  f"{type(s).__name__} of dtype {raw.dtype}")
    if raw.ndim > 1:
        raise _core.ShapeError(f"s: expected a number or an array (N,) of path parameters, got shape {raw.shape}")
    return np.atleast_1d(raw.astype(float))


class _JointLine(JointPath):
    def __init__(self, q_start: Any, q_end: Any) -> None:
        self._args = (q_start, q_end)
        self.dof = len(_core.joint_line_sample(q_start, q_end, [0.0])[0][0])

    def sample(self, s: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return _core.joint_line_sample(*self._args, s)

    def __repr__(self) -> str:
        return f"joint_line({np.asarray(self._args[0]).tolist()}, {np.asarray(self._args[1]).tolist()})"


class _Waypoints(JointPath):
    def __init__(self, qs: Any) -> None:
        self._qs = qs
        self.dof = _core.waypoints_sample(qs, [0.0])[0].shape[1]

    def sample(self, s: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return _core.waypoints_sample(self._qs, s)

    def __repr__(self) -> str:
        return f"waypoints({np.asarray(self._qs).tolist()})"


class _Callable(JointPath):
    def __init__(self, theta: Callable[[float], Any], dtheta: Callable[[float], Any],
                 ddtheta: Callable[[float], Any]) -> None:
        self._f = (theta, dtheta, ddtheta)
        self.dof = int(np.size(theta(0.0)))

    def sample(self, s: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = _path_parameters(s)
        rows = [np.array([np.asarray(f(float(x)), dtype=float).reshape(-1) for x in s]) for f in self._f]
        return rows[0], rows[1], rows[2]


def joint_line(q_start: Any, q_end: Any) -> JointPath:
    """The straight line θ(s) = θ_start + s(θ_end − θ_start) in joint space (MR eq. 9.1).

    >>> joint_line([0.0], [2.0]).sample([0.25])[1].tolist()
    [[2.0]]
    """
    return _JointLine(q_start, q_end)


def waypoints(qs: Any) -> JointPath:
    """The smooth path through the waypoints qs (k, n): the natural C² cubic spline with its k
    knots evenly spaced in s.

    >>> waypoints([[0.0], [1.0], [0.0]])(0.5).round(12).tolist()
    [1.0]
    """
    return _Waypoints(qs)


def from_callable(theta: Callable[[float], Any], dtheta: Callable[[float], Any],
                  ddtheta: Callable[[float], Any]) -> JointPath:
    """Any path θ(s), s ∈ [0, 1], given as callables for θ, θ' = dθ/ds and θ'' = d²θ/ds² (each
    taking a float s and returning (n,)). They are sampled in Python on the grid; the dynamics
    and the time scaling run in the core.

    >>> p = from_callable(lambda s: [np.sin(s)], lambda s: [np.cos(s)], lambda s: [-np.sin(s)])
    >>> p.sample([0.0])[1].tolist()
    [[1.0]]
    """
    return _Callable(theta, dtheta, ddtheta)


def screw_path(X_start: Any, X_end: Any, s: Any) -> np.ndarray:
    """The constant screw motion X(s) = X_start exp(log(X_start⁻¹ X_end) s) (MR eq. 9.7):
    (4, 4) for a number s, (N, 4, 4) for N values. Exact at s = 1, also for rotations by π.

    >>> bool(np.allclose(screw_path(np.eye(4), np.diag([1.0, -1.0, -1.0, 1.0]), 1.0), np.diag([1, -1, -1, 1])))
    True
    """
    return _core.screw_path(X_start, X_end, s)


def cartesian_path(X_start: Any, X_end: Any, s: Any) -> np.ndarray:
    """The decoupled motion: the origin on the straight line p(s), the rotation
    R(s) = R_start exp(log(R_startᵀ R_end) s) (MR eq. 9.8-9.9)."""
    return _core.cartesian_path(X_start, X_end, s)


def via_points(times: Any, points: Any, t: Any, *, order: int = 3, velocities: Any = None,
               accelerations: Any = None, ends: str = "natural") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The via-point trajectory through ``points`` (k, n) at ``times`` (k,) (MR §9.3), cubic
    (``order=3``, positions and velocities at the knots, MR eq. 9.27-9.30) or quintic
    (``order=5``, also accelerations), evaluated at t (N,): (θ, θ̇, θ̈), each (N, n). Knot
    velocities and accelerations default to those of the C² cubic spline with ``ends``
    "natural" (zero second derivative) or "rest" (zero velocity).

    >>> q, dq, ddq = via_points([0.0, 1.0, 2.0], [[0.0], [1.0], [0.0]], [1.0], ends="rest")
    >>> q.tolist(), dq.round(12).tolist()
    ([[1.0]], [[0.0]])
    """
    return _core.via_points(times, points, t, order=order, velocities=velocities, accelerations=accelerations,
                            ends=ends)


@dataclass(frozen=True)
class TimeOptimalResult:
    """A time-optimal motion, sampled where the path was: ``t``, ``s``, ``s_dot``, ``s_ddot``
    (N,), and ``q``, ``dq``, ``ddq``, ``tau`` (N, n); ``duration`` is ``t[-1]``. s̈ is constant
    between samples (the value of the segment starting at each), and every sampled torque is
    within the limits. ``s_dot_limit`` is the velocity-limit curve (MR §9.4.1): the largest ṡ
    at each s with some admissible s̈ (inf where nothing bounds it); ``s_dot`` stays under it."""

    duration: float
    t: np.ndarray
    s: np.ndarray
    s_dot: np.ndarray
    s_ddot: np.ndarray
    s_dot_limit: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    tau: np.ndarray


def time_optimal(robot: _core.Robot, path: JointPath, tau_min: Any = None, tau_max: Any = None, *,
                 dq_max: Any = None, ddq_max: Any = None, gravity: Any = None,
                 grid: Any = DEFAULT_GRID, progress: bool | None = None) -> TimeOptimalResult:
    """The minimum-time, rest-to-rest motion along ``path`` with τ_min ≤ τ ≤ τ_max (and, if
    given, |θ̇| ≤ dq_max and |θ̈| ≤ θ̈_max), by the path dynamics m(s)s̈ + c(s)ṡ² + g(s) = τ,
    the velocity-limit curve and the bang-bang switching structure (MR §9.4), computed on
    ``grid`` (a number of evenly spaced samples of s, or the samples themselves, from 0 to 1).

    ``tau_min`` and ``tau_max`` default to ∓ the robot's ``effort_limits`` (from the URDF's
    ``<limit effort>``, or the built-in robot's ratings); a robot without them needs both given.
    A path on which the robot cannot hold still (a static torque limit violated) raises
    :class:`screwkit.ScrewkitError` saying at which s and for which joint.

    On a fine grid (≥ ``PROGRESS_MIN_SAMPLES``) a tqdm bar on stderr, when that is a terminal,
    follows the sampling of the path (the slow part for a :func:`from_callable` path, whose
    callables run in Python); the scaling itself is one call to the core (about 0.6 s for 10⁵
    samples of a UR5 path). ``progress`` forces the bar on or off.

    >>> from screwkit import robots
    >>> ur5 = robots.load("ur5")
    >>> path = joint_line([0.0, -1.0, 1.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.5, 0.5, 0.5, 0.5])
    >>> best = time_optimal(ur5, path, -np.full(6, 150.0), np.full(6, 150.0))
    >>> bool(best.duration > 0 and np.all(np.abs(best.tau) <= 150.0 + 1e-6))
    True
    >>> rated = time_optimal(ur5, path)          # the UR5's rated torques, 150 and 28 N·m
    >>> bool(np.all(np.abs(rated.tau) <= ur5.effort_limits * (1 + 1e-9)) and rated.duration >= best.duration)
    True
    """
    if tau_min is None or tau_max is None:
        effort = robot.effort_limits
        if not np.all(np.isfinite(effort)):
            raise _core.ScrewkitError("tau_min, tau_max: this robot has no effort limits (effort_limits is inf); "
                                      "pass both")
        tau_min = -effort if tau_min is None else tau_min
        tau_max = effort if tau_max is None else tau_max
    if np.ndim(grid) == 0:
        samples = int(grid)
        if samples > 0:  # refused before numpy allocates the grid when the whole would not fit in memory
            _core.time_optimal_check(robot, samples)
        s = np.linspace(0.0, 1.0, samples)
    else:
        s = np.asarray(grid, dtype=float)
    from screwkit._progress import bar, wanted  # on first use: import screwkit stays cheap

    show = wanted(progress, len(s), PROGRESS_MIN_SAMPLES)
    if show:
        parts = []
        with bar(True, len(s), "time_optimal: sampling the path", "s") as b:
            for k in range(0, len(s), PROGRESS_CHUNK):
                parts.append(path.sample(s[k:k + PROGRESS_CHUNK]))
                b.update(len(parts[-1][0]))
        theta, dtheta, ddtheta = (np.concatenate([p[i] for p in parts]) for i in range(3))
    else:
        theta, dtheta, ddtheta = path.sample(s)
    out = _core.time_optimal(robot, s, theta, dtheta, ddtheta, tau_min, tau_max, dq_max=dq_max, ddq_max=ddq_max,
                             gravity=gravity)
    return TimeOptimalResult(**out)
