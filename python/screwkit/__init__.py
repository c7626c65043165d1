"""screwkit: robot mechanics in the screw-theory formulation of *Modern Robotics* (Lynch & Park).

Modules follow the book's chapters:

- :mod:`screwkit.so3`, :mod:`screwkit.se3`: Chapter 3 and Appendix B, rigid-body motions.
- :class:`screwkit.Robot` and :mod:`screwkit.robots`: Chapters 4-5 and 8, robot models (URDF, DH,
  the book's screw lists), forward kinematics, Jacobians, statics, manipulability and dynamics.
- :mod:`screwkit.ik`: Chapter 6, inverse kinematics (:meth:`Robot.ik`, :meth:`Robot.ik_all`).
- :mod:`screwkit.inertia`: Chapter 8 (§8.2), inertia of rigid bodies.
- :mod:`screwkit.trajectory` and :func:`screwkit.time_optimal`: Chapter 9, trajectory generation.
- :mod:`screwkit.control` and :func:`screwkit.simulate`: Chapter 11, control and simulation.
- :mod:`screwkit.mechanisms`: Chapter 2, Grübler's formula and Pfaffian constraints.
- :mod:`screwkit.mobile`: Chapter 13, wheeled bases, odometry, mobile manipulation, Lie brackets.
- :mod:`screwkit.mr`: the book library's function names and signatures, a drop-in.
- :mod:`screwkit.studies`: large studies (reachability maps, IK data sets, sweeps), here or on Dask.

Conventions: twists are (ω, v), wrenches (m, f), SI units, radians. Every function takes one item
or a batch with leading dimensions, and raises a :class:`ScrewkitError` (a ``ValueError``) for bad
input.

>>> import numpy as np
>>> from screwkit import se3
>>> T = se3.exp([0.0, 0.0, np.pi / 2, 0.0, -np.pi / 2, 0.0])
>>> bool(np.allclose(T[:3, 3], [1.0, -1.0, 0.0]))
True
"""

from screwkit import ik, inertia, mechanisms, mobile, robots, se3, so3
from screwkit._core import (
    IkNotConvergedError,
    IkResult,
    ModelError,
    NonFiniteError,
    NotARotationError,
    NotATransformError,
    NotAUnitQuaternionError,
    NotSkewSymmetricError,
    Robot,
    ScrewkitError,
    ScrewkitWarning,
    ShapeError,
    SimulationDivergedError,
    UrdfError,
    ZeroVectorError,
    __version__,
)
from screwkit._ellipsoid import Ellipsoid
from screwkit._warnings import NotARotationWarning
from screwkit.mobile import lie_bracket

__all__ = [
    "Ellipsoid",
    "IkNotConvergedError",
    "IkResult",
    "ModelError",
    "NonFiniteError",
    "NotARotationError",
    "NotARotationWarning",
    "NotATransformError",
    "NotAUnitQuaternionError",
    "NotSkewSymmetricError",
    "ScrewkitError",
    "ScrewkitWarning",
    "Robot",
    "ShapeError",
    "SimulationDivergedError",
    "UrdfError",
    "ZeroVectorError",
    "__version__",
    "ik",
    "inertia",
    "lie_bracket",
    "mechanisms",
    "mobile",
    "robots",
    "se3",
    "so3",
]

# Chapters 9 and 11
from screwkit import control, trajectory  # noqa: E402
from screwkit.control import simulate  # noqa: E402
from screwkit.trajectory import time_optimal  # noqa: E402

__all__ += ["control", "simulate", "time_optimal", "trajectory"]


def __getattr__(name: str) -> object:
    # Submodules and subpackages not imported above (`screwkit.mr`, the optional extras) load on
    # first use, so that `import screwkit` stays cheap and an extra's dependencies are imported
    # only by those who use it.
    if not name.startswith("_"):
        import importlib
        import importlib.util

        if importlib.util.find_spec(f"screwkit.{name}") is not None:
            return importlib.import_module(f"screwkit.{name}")
    raise AttributeError(f"module 'screwkit' has no attribute {name!r}")
