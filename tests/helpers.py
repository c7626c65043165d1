"""Helpers shared by the Python tests and the benches (`benches/*.py` put this folder on sys.path).

Independent references written in plain numpy (elementary rotations, Rodrigues, [V]), seeded random
rotations and transforms, the one locator of example-robot-data's URDFs, and the one permutation
between Pinocchio's (v, ω) and the book's (ω, v). Nothing here imports screwkit or Pinocchio, so a
bench can use it without paying for either. The Pinocchio-side conventions are in
`pinocchio_helpers.py`; fixtures and hooks are in `conftest.py`.
"""

from __future__ import annotations

import importlib.metadata
import math
import site
import sys
from pathlib import Path

import numpy as np

# --- independent references --------------------------------------------------------------------


def rot_x(a: float) -> np.ndarray:
    """Rot(x̂, a), written out (MR eq. 3.12's elementary rotation); an independent reference."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def skew(w: np.ndarray) -> np.ndarray:
    """[ω] ∈ so(3) (MR eq. 3.30), written out."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def rodrigues(axis: np.ndarray, theta: float) -> np.ndarray:
    """exp([ω̂]θ) for a unit axis by Rodrigues' formula (MR eq. 3.51), in plain numpy.

    1 − cos θ is written 2 sin²(θ/2), so there is no cancellation at tiny angles (test_mr_defects
    relies on that)."""
    k = skew(axis)
    return np.eye(3) + math.sin(theta) * k + 2.0 * math.sin(theta / 2.0) ** 2 * (k @ k)


def hat(V: np.ndarray) -> np.ndarray:
    """[V] ∈ se(3) (MR eq. 3.71), written out: an independent reference."""
    w, v = V[:3], V[3:]
    m = np.zeros((4, 4))
    m[:3, :3] = skew(w)
    m[:3, 3] = v
    return m


# --- seeded random inputs ----------------------------------------------------------------------


def random_unit(rng: np.random.Generator, n: int | None = None) -> np.ndarray:
    """A random unit 3-vector, or n of them as an (n, 3) array."""
    v = rng.normal(size=(3,) if n is None else (n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def random_rotation(rng: np.random.Generator, margin: float = 0.0) -> np.ndarray:
    """A rotation about a random axis by an angle uniform in [margin, π − margin), built without screwkit.

    A margin keeps the angle away from 0 and π (test_mr_rigid's random inputs avoid the zones where
    `modern_robotics` is wrong)."""
    return rodrigues(random_unit(rng), rng.uniform(margin, math.pi - margin))


def random_transform(rng: np.random.Generator) -> np.ndarray:
    """A random rotation and a standard-normal translation."""
    t = np.eye(4)
    t[:3, :3] = random_rotation(rng)
    t[:3, 3] = rng.normal(size=3)
    return t


# --- example-robot-data ------------------------------------------------------------------------

_ROBOTS_SUBDIR = Path("cmeel.prefix") / "share" / "example-robot-data" / "robots"


def example_robot_data_dir() -> Path:
    """The `robots/` folder of the installed `example-robot-data` distribution.

    Tries the distribution's own file locator first, then every site-packages folder on the path.
    Raises FileNotFoundError (so a test errors, rather than skips) if it is not installed: it is a
    declared test dependency.
    """
    candidates: list[Path] = []
    try:
        dist = importlib.metadata.distribution("example-robot-data")
        candidates.append(Path(str(dist.locate_file(_ROBOTS_SUBDIR))))
    except importlib.metadata.PackageNotFoundError:
        pass
    roots = list(site.getsitepackages()) + [site.getusersitepackages()] + list(sys.path)
    candidates.extend(Path(r) / _ROBOTS_SUBDIR for r in roots if r)
    for c in candidates:
        if c.is_dir():
            return c
    raise FileNotFoundError(
        f"example-robot-data robots not found (a declared test dependency: `make install`); looked in {candidates}"
    )


def urdf_path(relative: str) -> str:
    """The absolute path of a URDF given relative to example-robot-data's `robots/` folder."""
    path = example_robot_data_dir() / relative
    if not path.is_file():
        raise FileNotFoundError(f"example-robot-data has no {relative} (looked for {path})")
    return str(path)


# --- Pinocchio's (v, ω) and the book's (ω, v) --------------------------------------------------


def vw_to_wv(x: np.ndarray) -> np.ndarray:
    """Permute a 6-vector, or the rows of a 6×n matrix, from Pinocchio's (v, ω) to the book's (ω, v).

    The swap is its own inverse, so it also takes (ω, v) to (v, ω)."""
    x = np.asarray(x)
    if x.shape[0] != 6:
        raise ValueError(f"expected 6 rows, got shape {x.shape}")
    return np.concatenate([x[3:6], x[0:3]], axis=0)
