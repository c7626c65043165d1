"""A data set of poses and their inverse-kinematics solutions (for learning IK, or testing a solver)."""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass
from typing import Any

import numpy as np

from screwkit import _core
from screwkit.studies import _dask
from screwkit.studies._common import StudyError, check_robot, positive_int, sampling_box, seed_of, uniform_rows

#: Random-number streams (see ``uniform_rows``): the sampled configurations, and the solver's starts.
_STREAM_SAMPLES, _STREAM_STARTS = 0, 1
#: Samples per task when the study runs here without a progress bar: one native batch for all.
LOCAL_CHUNK = 1 << 62
_FIELDS = ("q_sampled", "T", "q", "converged", "error_omega", "error_v")
_FORMAT = 1


@dataclass(frozen=True)
class IkDataset:
    """The result of :func:`ik_dataset`.

    Attributes:
        q_sampled: (n, dof) the configurations drawn uniformly inside the joint limits.
        T: (n, 4, 4) their poses T_sb(q_sampled), the IK targets.
        q: (n, dof) what :meth:`Robot.ik` found for each target (another branch than q_sampled, often).
        converged: (n,) whether it met the tolerances inside the limits.
        error_omega, error_v: (n,) ‖ω_b‖ (rad) and ‖v_b‖ (m) of log(T_sb(q)⁻¹ T).
        robot_name, seed: how it was made.
    """

    q_sampled: np.ndarray
    T: np.ndarray
    q: np.ndarray
    converged: np.ndarray
    error_omega: np.ndarray
    error_v: np.ndarray
    robot_name: str
    seed: int

    def __len__(self) -> int:
        return len(self.T)

    def __eq__(self, other: object) -> bool:
        # Equal means bit for bit.
        if not isinstance(other, IkDataset):
            return NotImplemented
        return all(np.array_equal(getattr(self, f), getattr(other, f)) for f in _FIELDS) and \
            (self.robot_name, self.seed) == (other.robot_name, other.seed)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Writes the data set to ``path`` as a numpy ``.npz`` archive (compressed, no pickles)."""
        np.savez_compressed(path, format=_FORMAT, robot_name=self.robot_name, seed=np.uint64(self.seed),
                            **{f: getattr(self, f) for f in _FIELDS})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> IkDataset:
        """Reads a data set that :meth:`save` wrote; StudyError for another file."""
        try:
            with np.load(path, allow_pickle=False) as f:
                if int(f["format"]) != _FORMAT:
                    raise StudyError(f"{path}: IK data set format {int(f['format'])}, expected {_FORMAT}")
                arrays = {name: f[name] for name in _FIELDS}
                return cls(**arrays, robot_name=str(f["robot_name"]), seed=int(f["seed"]))
        except (OSError, KeyError, ValueError) as e:
            if isinstance(e, StudyError):
                raise
            raise StudyError(f"{path}: not a screwkit IK data set ({e})") from None


def _chunk(robot: _core.Robot, seed: int, start: int, stop: int, progress: bool | None) -> dict[str, np.ndarray]:
    lo, hi = sampling_box(robot)
    count = stop - start
    q_sampled = lo + (hi - lo) * uniform_rows(seed, _STREAM_SAMPLES, start, count, robot.dof)
    q0 = lo + (hi - lo) * uniform_rows(seed, _STREAM_STARTS, start, count, robot.dof)
    T = robot.fk(q_sampled)
    res = robot.ik(T, q0=q0, seed=seed, progress=progress)
    return {"q_sampled": q_sampled, "T": T, "q": np.asarray(res.q), "converged": np.asarray(res.converged, dtype=bool),
            "error_omega": np.asarray(res.error_omega, dtype=float), "error_v": np.asarray(res.error_v, dtype=float)}


def ik_dataset(robot: _core.Robot, n: int, *, seed: int = 0, client: Any = None, chunk_size: int | None = None,
               progress: bool | None = None) -> IkDataset:
    """n configurations drawn uniformly inside the joint limits ([−π, π] for a revolute joint without
    them), their poses by forward kinematics, and the solutions :meth:`Robot.ik` finds for those poses
    from a start drawn uniformly in the limits, with its seeded restarts (default tolerances, limits
    respected). Sample i's configuration and start depend only on (``seed``, i): a counter-based
    generator, so the data set is the same bit for bit however it is cut into tasks.

    Without ``client`` it is one native batch here (parallel, with ``Robot.ik``'s progress bar);
    with a ``dask.distributed.Client`` (or an address) it is cut into tasks of about a second
    (``chunk_size`` samples each, or sized by a timed first task).

    # Errors
    StudyError (a ScrewkitError) for n < 1, a robot that is not a screwkit.Robot, a prismatic joint
    without limits, a client that is closed or unreachable.

    >>> from screwkit import robots, studies
    >>> data = studies.ik_dataset(robots.load("ur5"), 100)
    >>> data.T.shape, data.q.shape, bool(data.converged.all())
    ((100, 4, 4), (100, 6), True)
    """
    robot = check_robot(robot)
    n = positive_int(n, "n")
    seed = seed_of(seed)
    if chunk_size is not None:
        chunk_size = positive_int(chunk_size, "chunk_size")
    sampling_box(robot)
    local = client is None

    def make_task(a: int, b: int) -> Any:
        return functools.partial(_chunk, robot, seed, a, b, progress if local else False)

    parts = _dask.run(make_task, n, client=client, chunk_size=chunk_size, progress=False if local else progress,
                      desc=f"IK data set of {robot.name}", what="the robot", local_chunk=LOCAL_CHUNK, unit="pose")
    fields = {f: np.concatenate([p[f] for p in parts]) for f in _FIELDS}
    return IkDataset(**fields, robot_name=robot.name, seed=seed)
