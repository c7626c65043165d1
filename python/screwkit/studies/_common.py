"""What the studies share: their error, the checks of their arguments, and random draws that depend
only on (seed, item index), never on how the items are cut into tasks."""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

from screwkit import _core


class StudyError(_core.ScrewkitError):
    """A study's bad input (a voxel of zero, n = 0, a closed client, a function that does not pickle)
    or a cluster that could not finish it."""


def check_robot(robot: Any) -> _core.Robot:
    if not isinstance(robot, _core.Robot):
        raise StudyError(f"robot: expected a screwkit.Robot, got {type(robot).__name__}")
    return robot


def positive_float(value: Any, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise StudyError(f"{name}: expected a positive number, got {value!r}") from None
    if not math.isfinite(x) or x <= 0.0:
        raise StudyError(f"{name}: expected a positive, finite number, got {value!r}")
    return x


def positive_int(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 1:
        raise StudyError(f"{name}: expected a whole number ≥ 1, got {value!r}")
    return int(value)


def seed_of(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not 0 <= int(value) < 2**64:
        raise StudyError(f"seed: expected a whole number in [0, 2**64), got {value!r}")
    return int(value)


def uniform_rows(seed: int, stream: int, start: int, count: int, width: int) -> np.ndarray:
    """(count, width) uniform draws in [0, 1); row i depends only on (seed, stream, start + i).

    A counter-based generator (Philox 4×64, Salmon et al. 2011, as numpy ships it) keyed by the seed:
    row r takes the counter blocks [r·B, (r+1)·B) of the stream, B = ⌈width/4⌉ blocks of four 64-bit
    words, so a task that starts at row ``start`` draws exactly the rows a single run would."""
    blocks = -(-width // 4)
    counter = np.array([start * blocks, 0, 0, stream], dtype=np.uint64)
    gen = np.random.Generator(np.random.Philox(key=seed, counter=counter))
    return gen.random((count, 4 * blocks))[:, :width]


def sampling_box(robot: _core.Robot) -> tuple[np.ndarray, np.ndarray]:
    """Where random configurations are drawn: the joint limits, [−π, π] for a revolute joint without
    them; a prismatic joint without limits has no range to draw from (StudyError)."""
    lo, hi = np.array(robot.lower, dtype=float), np.array(robot.upper, dtype=float)
    for j, kind in enumerate(robot.joint_types):
        if not (np.isfinite(lo[j]) and np.isfinite(hi[j])):
            if kind != "revolute":
                raise StudyError(f"robot: joint {j + 1} ({kind}) has no finite limits to draw configurations from")
            lo[j], hi[j] = max(lo[j], -np.pi), min(hi[j], np.pi)
    return lo, hi
