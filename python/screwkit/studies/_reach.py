"""The reachability (capability) map of an arm: Zacharias, Borst and Hirzinger, "Capturing robot
workspace structure: representing robot capabilities", IROS 2007; ROS's Reuleaux (Makhal and
Goins, 2018) computes the same kind of map."""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass
from typing import Any

import numpy as np

from screwkit import _core, so3
from screwkit.studies import _dask
from screwkit.studies._common import (
    StudyError,
    check_robot,
    positive_float,
    positive_int,
    sampling_box,
    seed_of,
    uniform_rows,
)

#: The super-Fibonacci constants (Alexa 2022, Algorithm 1): φ = √2 and ψ, the real root of ψ⁴ = ψ + 4.
PHI = np.sqrt(2.0)
PSI = 1.533751168755204288118041
#: Random restarts of the numerical solver per target, for robots without a closed form.
NUMERICAL_RESTARTS = 4
#: Voxels per task when the study runs here (the progress bar advances by this many).
LOCAL_CHUNK = 512
#: Random-number streams of the numerical solver's starts (see ``uniform_rows``).
_STREAM_STARTS = 2
_FORMAT = 1


def orientation_set(k: int) -> np.ndarray:
    """k rotations (k, 3, 3) spread evenly on SO(3): the super-Fibonacci spiral of M. Alexa,
    "Super-Fibonacci Spirals: Fast, Low-Discrepancy Sampling of SO(3)", CVPR 2022 (Algorithm 1).
    Deterministic: the same k gives the same set. Sample i (s = i + ½) is the unit quaternion
    (√(s/k) sin(2πs/φ), √(s/k) cos(2πs/φ), √(1 − s/k) sin(2πs/ψ), √(1 − s/k) cos(2πs/ψ)), read
    scalar first.

    >>> R = orientation_set(64)
    >>> R.shape, bool(np.allclose(R.mean(axis=0), 0.0, atol=0.05))   # E[R] = 0 under the uniform measure
    ((64, 3, 3), True)
    """
    k = positive_int(k, "orientations")
    s = np.arange(k) + 0.5
    r, big_r = np.sqrt(s / k), np.sqrt(1.0 - s / k)
    alpha, beta = 2.0 * np.pi * s / PHI, 2.0 * np.pi * s / PSI
    quat = np.column_stack([r * np.sin(alpha), r * np.cos(alpha), big_r * np.sin(beta), big_r * np.cos(beta)])
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    return so3.from_quaternion(quat)


def _closest_on_line(p0: np.ndarray, d: np.ndarray, x: np.ndarray) -> np.ndarray:
    return p0 + np.dot(x - p0, d) * d


def _axes(robot: _core.Robot) -> list[tuple[np.ndarray, np.ndarray] | None]:
    # Each revolute joint's axis at home as (a point, a unit direction); None for a prismatic one.
    out: list[tuple[np.ndarray, np.ndarray] | None] = []
    for S in np.asarray(robot.screws_space, dtype=float).T:
        w, v = S[:3], S[3:]
        nw = np.linalg.norm(w)
        out.append(None if nw < 1e-12 else (np.cross(w, v) / nw**2, w / nw))
    return out


def reach_sphere(robot: _core.Robot) -> tuple[np.ndarray, float]:
    """A sphere (centre c, radius R) that holds the tool's origin at every configuration.

    The bound: take a point a_i on each revolute axis. a_i and a_{i+1} are both fixed in link i,
    so ‖a_{i+1} − a_i‖ is the same at every configuration; a prismatic joint adds at most its travel
    max(|lower|, |upper|). So ‖p(θ) − a_1‖ ≤ Σ ‖a_{i+1} − a_i‖ + Σ travel + ‖p − a_n‖, with the
    distances taken at θ = 0 and c = a_1 (the origin of {s} when the first joint is prismatic).
    a_1 is the foot on axis 1 of the common perpendicular with axis 2, each later a_i the point of
    its axis nearest a_{i−1}. A guaranteed bound, not the tightest one: for the UR5 it is 1.10 m
    about the shoulder (the arm reaches about 0.95 m)."""
    axes = _axes(robot)
    M = np.asarray(robot.home, dtype=float)
    tool = M[:3, 3]
    lower, upper = np.asarray(robot.lower, float), np.asarray(robot.upper, float)
    revolute = [a for a in axes if a is not None]
    if axes[0] is None:
        center = np.zeros(3)
    else:
        p1, d1 = axes[0]
        center = _closest_on_line(p1, d1, tool)
        if len(revolute) > 1:
            p2, d2 = revolute[1]
            n = np.cross(d1, d2)
            if np.linalg.norm(n) > 1e-9:  # the foot of the common perpendicular on axis 1
                t = np.dot(np.cross(p2 - p1, d2), n) / np.dot(n, n)
                center = p1 + t * d1
    radius, anchor = 0.0, center
    for j, a in enumerate(axes):
        if a is None:
            travel = max(abs(lower[j]), abs(upper[j]))
            if not np.isfinite(travel):
                raise StudyError(f"robot: prismatic joint {j + 1} has no finite limits, so its reach is unbounded")
            radius += travel
        else:
            nxt = _closest_on_line(a[0], a[1], anchor)
            radius += float(np.linalg.norm(nxt - anchor))
            anchor = nxt
    radius += float(np.linalg.norm(tool - anchor))
    return center, radius


def voxel_centers(center: np.ndarray, radius: float, voxel: float) -> np.ndarray:
    """The centres c + voxel·(i, j, k) within ``radius`` of c, in lexicographic (i, j, k) order."""
    n = int(np.floor(radius / voxel))
    ticks = np.arange(-n, n + 1) * voxel
    grid = np.stack(np.meshgrid(ticks, ticks, ticks, indexing="ij"), axis=-1).reshape(-1, 3)
    inside = np.einsum("ij,ij->i", grid, grid) <= radius * radius
    return grid[inside] + center


def yoshikawa(robot: _core.Robot, q: np.ndarray) -> np.ndarray:
    """Yoshikawa's manipulability w = √det(J Jᵀ) of the full 6×n Jacobian (MR §5.4, μ3 of the full
    ellipsoid; |det J| for 6 joints), for rows of q (N, n). The same in the space and body frames."""
    if len(q) == 0:
        return np.zeros(0)
    J = robot.jacobian(q)
    if J.shape[-1] == 6:
        return np.abs(np.linalg.det(J))
    return np.sqrt(np.maximum(np.linalg.det(J @ np.swapaxes(J, -1, -2)), 0.0))


def _targets(centers: np.ndarray, rotations: np.ndarray) -> np.ndarray:
    m, k = len(centers), len(rotations)
    T = np.zeros((m, k, 4, 4))
    T[:, :, :3, :3] = rotations[None]
    T[:, :, :3, 3] = centers[:, None]
    T[:, :, 3, 3] = 1.0
    return T.reshape(m * k, 4, 4)


def _chunk(robot: _core.Robot, centers: np.ndarray, rotations: np.ndarray, method: str, seed: int,
           start: int) -> tuple[np.ndarray, np.ndarray]:
    """(reached orientations, best manipulability) for the voxels [start, start + m) at ``centers``."""
    m, k = len(centers), len(rotations)
    T = _targets(centers, rotations)
    if method == "closed-form":
        solutions = robot.ik_all(T)
        counts = np.fromiter((len(s) for s in solutions), dtype=np.int64, count=m * k)
        reached = counts > 0
        q = np.concatenate([s for s in solutions if len(s)]) if reached.any() else np.zeros((0, robot.dof))
        owner = np.repeat(np.arange(m * k) // k, counts)
    else:
        lo, hi = sampling_box(robot)
        q0 = lo + (hi - lo) * uniform_rows(seed, _STREAM_STARTS, start * k, m * k, robot.dof)
        res = robot.ik(T, q0=q0, seed=seed, restarts=NUMERICAL_RESTARTS, progress=False)
        reached = np.asarray(res.converged, dtype=bool)
        q = np.asarray(res.q)[reached]
        owner = np.flatnonzero(reached) // k
    hits = reached.reshape(m, k).sum(axis=1)
    best = np.zeros(m)
    np.maximum.at(best, owner, yoshikawa(robot, q))
    return hits, best


def has_closed_form(robot: _core.Robot) -> bool:
    """Whether ``Robot.ik_all`` covers this robot's geometry."""
    try:
        robot.ik_all(robot.home)
    except _core.ModelError:
        return False
    return True


@dataclass(frozen=True)
class ReachabilityMap:
    """The result of :func:`reachability`.

    Attributes:
        centers: (K, 3) voxel centres (m) in {s}, every voxel of the reach sphere.
        score: (K,) the fraction of the sampled orientations reached at the centre, in [0, 1].
        manipulability: (K,) the best Yoshikawa manipulability √det(J Jᵀ) among the solutions
            found there (0 where none).
        robot_name, voxel (m), orientations (the number sampled), seed, method ("closed-form" or
        "numerical"), sphere_center (3,) and sphere_radius (m): how it was made.
    """

    centers: np.ndarray
    score: np.ndarray
    manipulability: np.ndarray
    robot_name: str
    voxel: float
    orientations: int
    seed: int
    method: str
    sphere_center: np.ndarray
    sphere_radius: float

    def __len__(self) -> int:
        return len(self.centers)

    def __eq__(self, other: object) -> bool:
        # Equal means bit for bit: the arrays' bytes, and the same metadata.
        if not isinstance(other, ReachabilityMap):
            return NotImplemented
        return all(np.array_equal(a, b) for a, b in ((self.centers, other.centers), (self.score, other.score),
                   (self.manipulability, other.manipulability), (self.sphere_center, other.sphere_center))) and \
            (self.robot_name, self.voxel, self.orientations, self.seed, self.method, self.sphere_radius) == \
            (other.robot_name, other.voxel, other.orientations, other.seed, other.method, other.sphere_radius)

    @property
    def reachable(self) -> np.ndarray:
        """(K,) whether any sampled orientation is reached at the voxel."""
        return self.score > 0

    def save(self, path: str | os.PathLike[str]) -> None:
        """Writes the map to ``path`` as a numpy ``.npz`` archive (compressed, no pickles)."""
        np.savez_compressed(path, format=_FORMAT, centers=self.centers, score=self.score,
                            manipulability=self.manipulability, robot_name=self.robot_name, voxel=self.voxel,
                            orientations=self.orientations, seed=np.uint64(self.seed), method=self.method,
                            sphere_center=self.sphere_center, sphere_radius=self.sphere_radius)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> ReachabilityMap:
        """Reads a map that :meth:`save` wrote; StudyError for another file."""
        try:
            with np.load(path, allow_pickle=False) as f:
                if int(f["format"]) != _FORMAT:
                    raise StudyError(f"{path}: reachability map format {int(f['format'])}, expected {_FORMAT}")
                return cls(f["centers"], f["score"], f["manipulability"], str(f["robot_name"]), float(f["voxel"]),
                           int(f["orientations"]), int(f["seed"]), str(f["method"]), f["sphere_center"],
                           float(f["sphere_radius"]))
        except (OSError, KeyError, ValueError) as e:
            if isinstance(e, StudyError):
                raise
            raise StudyError(f"{path}: not a screwkit reachability map ({e})") from None


def reachability(robot: _core.Robot, *, voxel: float = 0.05, orientations: int = 64, seed: int = 0,
                 client: Any = None, chunk_size: int | None = None, progress: bool | None = None,
                 method: str = "auto") -> ReachabilityMap:
    """The reachability map: for every voxel of the robot's reach sphere (:func:`reach_sphere`, a
    grid of pitch ``voxel`` (m) about its centre), the fraction of ``orientations`` rotations, spread
    evenly on SO(3) by a super-Fibonacci spiral (:func:`orientation_set`, Alexa 2022), for which the
    tool can take the pose (voxel centre, rotation) with the joints inside their limits; and there
    the best Yoshikawa manipulability √det(J Jᵀ) among the solutions (:func:`yoshikawa`). The
    capability map of Zacharias et al. (IROS 2007), as ROS's Reuleaux computes it.

    What the score means depends on ``method``:

    - ``"closed-form"`` (the default where :meth:`Robot.ik_all` covers the geometry: UR-type arms,
      planar 2R/3R): every closed-form solution, each checked by forward kinematics to 1e-9 and
      moved into the limits by whole turns. A pose counts if one exists; this is exact, up to
      poses within rounding of a singularity.
    - ``"numerical"`` (other robots): :meth:`Robot.ik` from a start drawn from (``seed``, target
      index) with a few restarts. A pose counts if the solver converged inside the limits, so the
      score is a lower bound: a reachable pose the solver misses counts as unreachable.

    Without ``client`` it runs here in native batches; with a ``dask.distributed.Client`` (or a
    scheduler address) it is cut into tasks of about a second (``chunk_size`` voxels each, or sized
    by a timed first task). The result is the same bit for bit whatever the client, chunk size or
    number of workers (on workers with the same screwkit build and CPU); a task lost with its worker
    is rerun by Dask. ``progress`` shows a tqdm bar (default: when stderr is a terminal).

    # Errors
    StudyError (a ScrewkitError) for a voxel that is not a positive finite number, orientations < 1,
    a robot that is not a screwkit.Robot, a client that is closed or unreachable.

    >>> from screwkit import robots, studies
    >>> m = studies.reachability(robots.load("ur5"), voxel=0.4, orientations=8)
    >>> m.centers.shape, bool(0.0 < m.score.max() <= 1.0)
    ((81, 3), True)
    """
    robot = check_robot(robot)
    voxel = positive_float(voxel, "voxel")
    k = positive_int(orientations, "orientations")
    seed = seed_of(seed)
    if chunk_size is not None:
        chunk_size = positive_int(chunk_size, "chunk_size")
    if method == "auto":
        method = "closed-form" if has_closed_form(robot) else "numerical"
    elif method not in ("closed-form", "numerical"):
        raise StudyError(f"method: expected 'auto', 'closed-form' or 'numerical', got {method!r}")
    elif method == "closed-form" and not has_closed_form(robot):
        raise StudyError(f"method: Robot.ik_all has no closed form for {robot.name}; use 'numerical'")
    center, radius = reach_sphere(robot)
    centers = voxel_centers(center, radius, voxel)
    rotations = orientation_set(k)

    def make_task(a: int, b: int) -> Any:
        return functools.partial(_chunk, robot, centers[a:b], rotations, method, seed, a)

    parts = _dask.run(make_task, len(centers), client=client, chunk_size=chunk_size, progress=progress,
                      desc=f"reachability of {robot.name}", what="the robot", local_chunk=LOCAL_CHUNK, unit="voxel")
    hits = np.concatenate([p[0] for p in parts])
    best = np.concatenate([p[1] for p in parts])
    return ReachabilityMap(centers, hits / k, best, robot.name, voxel, k, seed, method, center, radius)
