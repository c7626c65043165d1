"""The course's mobile-manipulation capstone: the youBot picks a cube up and puts it down.

Named after the course's three milestones: :func:`next_state` (the kinematic simulator),
:func:`trajectory_generator` (the eight-segment end-effector reference, rows of 13 as the course's
CSV: r11, r12, r13, r21, r22, r23, r31, r32, r33, px, py, pz, gripper) and :func:`feedback_control`
(feedforward plus PI task-space control, MR eq. 11.16). :func:`simulate` runs them together and
:func:`pick_and_place` runs the course's default scene; ``python -m screwkit capstone out.csv``
writes its CSV for the course's CoppeliaSim scene.

Configurations have 12 values: chassis (φ, x, y), arm θ1…θ5, wheels 1…4; speeds 9: wheels u1…u4,
then θ̇1…θ̇5. :func:`feedback_control` also takes the 8 values (φ, x, y, θ1…θ5) of the course's
Milestone 3 test (the wheel angles do not enter J_e). Joint limits and self-collision are not
modelled.

Matrices may be given as the course prints them, with three or four decimals: one that is further
than 1e-6 from a rigid transformation is replaced by the nearest one (:func:`screwkit.se3.project`)
with a :class:`screwkit.NotARotationWarning`.

>>> import numpy as np
>>> from screwkit.mobile import capstone
>>> config = np.zeros(12)
>>> for _ in range(100):                       # the course's test: 1 s at u = 10 rad/s
...     config = capstone.next_state(config, [10, 10, 10, 10, 0, 0, 0, 0, 0], 0.01, 20.0)
>>> round(float(config[1]), 6)
0.475
"""

from __future__ import annotations

import os
import warnings
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from screwkit import _core
from screwkit._core import CAPSTONE_PINV_TOLERANCE, TRAJECTORY_DT, MobileManipulator
from screwkit._mr_book import finite, is_transform
from screwkit._warnings import NotARotationWarning

__all__ = [
    "CAPSTONE_PINV_TOLERANCE",
    "CONFIG_INITIAL",
    "TCE_GRASP",
    "TCE_STANDOFF",
    "TRAJECTORY_DT",
    "TSC_FINAL",
    "TSC_INITIAL",
    "TSE_INITIAL",
    "Control",
    "Result",
    "feedback_control",
    "next_state",
    "pick_and_place",
    "simulate",
    "trajectory_generator",
    "write_csv",
]


def _pose(R: ArrayLike, p: ArrayLike) -> NDArray[np.float64]:  # noqa: N803
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def _rot_y(a: float) -> NDArray[np.float64]:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


#: The reference's first end-effector pose (the course's suggestion).
TSE_INITIAL = _pose([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]], [0.0, 0.0, 0.5])
#: The cube's initial pose in the course's default scene, 1 m ahead, on the floor (side 5 cm).
TSC_INITIAL = _pose(np.eye(3), [1.0, 0.0, 0.025])
#: The cube's goal in the course's default scene: turned −π/2, 1 m to the right.
TSC_FINAL = _pose([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], [0.0, -1.0, 0.025])
#: Grasp: the gripper's z-axis tilted 3π/4 about the cube's y, pointing down at the cube's centre.
TCE_GRASP = _pose(_rot_y(3 * np.pi / 4), [0.0, 0.0, 0.0])
#: Standoff: the grasp orientation, 10 cm above the cube.
TCE_STANDOFF = _pose(_rot_y(3 * np.pi / 4), [0.0, 0.0, 0.1])
#: The robot's start: 30° and 0.2 m (or more) away from the reference's first pose.
CONFIG_INITIAL = np.array([np.pi / 6, -0.1, 0.1, 0.0, 0.0, 0.2, -1.6, 0.0, 0.0, 0.0, 0.0, 0.0])


def _transform(T: ArrayLike, what: str, function: str) -> NDArray[np.float64]:
    """T, or the nearest rigid transformation with a NotARotationWarning when T is off by > 1e-6
    (a matrix printed with a few decimals)."""
    m = finite(T, (4, 4), what)
    if is_transform(m):
        return m
    warnings.warn(
        f"screwkit.mobile.capstone.{function}: {what} is not a rigid transformation (as printed with a few "
        "decimals); using the nearest one, screwkit.se3.project(" + what + ")",
        NotARotationWarning,
        stacklevel=3,
    )
    return np.asarray(_core.se3_project(m), dtype=float)


def _arm_config(config: ArrayLike, robot: MobileManipulator | None) -> ArrayLike:
    """The course's 8-number configuration (chassis and arm, no wheels) padded with zero wheel
    angles, which J_e does not depend on; any other length goes to the core as given."""
    c = np.asarray(config)
    if robot is None and c.shape == (8,):
        return np.r_[c.astype(float), np.zeros(4)]
    return config


def _robot(robot: MobileManipulator | None) -> MobileManipulator:
    return _core.mobile_youbot() if robot is None else robot


def _gain(K: ArrayLike, what: str) -> NDArray[np.float64]:  # noqa: N803
    """A gain as a 6×6 matrix: a scalar k is k·I, a 6-vector its diagonal."""
    try:
        k = np.asarray(K, dtype=float)
    except (TypeError, ValueError) as e:
        raise _core.ScrewkitError(f"{what}: expected a number, a 6-vector or a (6, 6) matrix") from e
    if k.ndim == 0:
        return k * np.eye(6)
    if k.shape == (6,):
        return np.diag(k)
    return k  # the core checks the shape


def next_state(
    config: ArrayLike, speeds: ArrayLike, dt: float, max_speed: float, *, robot: MobileManipulator | None = None
) -> NDArray[np.float64]:
    """NextState: the configuration after ``dt`` at ``speeds`` (each clamped to ±``max_speed``, rad/s).

    Joints and wheels take an Euler step; the chassis follows the wheels' odometry exactly
    (MR §13.4). ``config`` (12,) and ``speeds`` (9,) for the youBot (``robot=None``).
    """
    return _core.capstone_next_state(_robot(robot), config, speeds, dt, max_speed)


def trajectory_generator(
    Tse_initial: ArrayLike,  # noqa: N803 - the course's names
    Tsc_initial: ArrayLike,  # noqa: N803
    Tsc_final: ArrayLike,  # noqa: N803
    Tce_grasp: ArrayLike,  # noqa: N803
    Tce_standoff: ArrayLike,  # noqa: N803
    k: int = 1,
    *,
    linear_speed: float = 0.25,
    angular_speed: float = 0.5,
    min_move_time: float = 1.0,
    gripper_time: float = 0.63,
) -> NDArray[np.float64]:
    """TrajectoryGenerator: the eight-segment pick and place as (N, 13) rows of the course's CSV.

    Segments: to the standoff above the cube, down to the grasp, close the gripper, back up, to the
    standoff above the goal, down, open, back up. Moves follow screw paths with the quintic time
    scaling (MR §9.2) and take max(``min_move_time``, distance/``linear_speed``,
    angle/``angular_speed``) rounded up to 0.01 s; the gripper ``gripper_time`` (the course's
    needs 0.625 s). ``k`` rows per 0.01 s. The first row is ``Tse_initial``, gripper open (0).
    """
    name = "trajectory_generator"
    return _core.capstone_trajectory_generator(
        _transform(Tse_initial, "Tse_initial", name), _transform(Tsc_initial, "Tsc_initial", name),
        _transform(Tsc_final, "Tsc_final", name), _transform(Tce_grasp, "Tce_grasp", name),
        _transform(Tce_standoff, "Tce_standoff", name), k,
        linear_speed=linear_speed, angular_speed=angular_speed, min_move_time=min_move_time,
        gripper_time=gripper_time,
    )


class Control(NamedTuple):
    """The output of :func:`feedback_control`."""

    #: the commanded end-effector twist V in {e}, (6,)
    V: NDArray[np.float64]
    #: the wheel and joint speeds J_e⁺ V, wheels first, (m + n,)
    speeds: NDArray[np.float64]
    #: log(X⁻¹X_d)∨, (6,)
    X_err: NDArray[np.float64]
    #: ∫X_err dt including this step: pass it back as ``integral`` at the next call
    integral: NDArray[np.float64]


def feedback_control(
    config: ArrayLike,
    X: ArrayLike,  # noqa: N803 - the course's names
    Xd: ArrayLike,  # noqa: N803
    Xd_next: ArrayLike,  # noqa: N803
    Kp: ArrayLike,  # noqa: N803
    Ki: ArrayLike,  # noqa: N803
    dt: float,
    *,
    integral: ArrayLike | None = None,
    pinv_tol: float = CAPSTONE_PINV_TOLERANCE,
    robot: MobileManipulator | None = None,
) -> Control:
    """FeedbackControl: V = [Ad_{X⁻¹X_d}] V_d + K_p X_err + K_i ∫X_err dt (MR eq. 11.16), and J_e⁺ V.

    V_d = log(X_d⁻¹ X_d,next)∨/Δt; X_err = log(X⁻¹X_d)∨. ``config`` (12,), or the course's (8,)
    without the wheels, gives the arm angles for J_e (MR §13.5); gains are scalars, 6-vectors
    (diagonals) or (6, 6); ``integral`` is the running ∫X_err dt (zero if None). Singular values
    of J_e below ``pinv_tol`` are cut in the pseudo-inverse. X, X_d and X_d,next may be as the
    course prints them (see the module's docstring).
    """
    V, speeds, X_err, new_integral = _core.capstone_feedback_control(
        _robot(robot), _arm_config(config, robot), _transform(X, "X", "feedback_control"),
        _transform(Xd, "Xd", "feedback_control"), _transform(Xd_next, "Xd_next", "feedback_control"),
        _gain(Kp, "Kp"), _gain(Ki, "Ki"), dt,
        integral=integral, pinv_tol=pinv_tol,
    )
    return Control(V, speeds, X_err, new_integral)


class Result(NamedTuple):
    """A simulated pick and place."""

    #: (N, 13): chassis, arm, wheels, gripper — the CSV for the course's scene
    configs: NDArray[np.float64]
    #: (N − 1, 6): X_err at each control step
    X_err: NDArray[np.float64]
    #: (N, 13): the reference rows followed
    reference: NDArray[np.float64]


def simulate(
    config: ArrayLike,
    reference: ArrayLike,
    Kp: ArrayLike,  # noqa: N803
    Ki: ArrayLike,  # noqa: N803
    dt: float = TRAJECTORY_DT,
    max_speed: float = 20.0,
    *,
    pinv_tol: float = CAPSTONE_PINV_TOLERANCE,
    robot: MobileManipulator | None = None,
) -> Result:
    """Follows ``reference`` (N, 13) from ``config``: X from FK, :func:`feedback_control`, :func:`next_state`.

    ``dt`` is the spacing of the rows (0.01 s / k).
    """
    configs, errors = _core.capstone_simulate(
        _robot(robot), config, reference, _gain(Kp, "Kp"), _gain(Ki, "Ki"), dt, max_speed, pinv_tol=pinv_tol
    )
    return Result(configs, errors, np.asarray(reference, dtype=float))


def pick_and_place(
    *,
    config: ArrayLike = CONFIG_INITIAL,
    Tsc_initial: ArrayLike = TSC_INITIAL,  # noqa: N803
    Tsc_final: ArrayLike = TSC_FINAL,  # noqa: N803
    Kp: ArrayLike = 2.0,  # noqa: N803
    Ki: ArrayLike = 0.0,  # noqa: N803
    k: int = 1,
    max_speed: float = 20.0,
) -> Result:
    """The course's whole task in its default scene: reference from :data:`TSE_INITIAL`, then the loop."""
    reference = trajectory_generator(TSE_INITIAL, Tsc_initial, Tsc_final, TCE_GRASP, TCE_STANDOFF, k)
    return simulate(config, reference, Kp, Ki, TRAJECTORY_DT / k, max_speed)


def write_csv(path: str | os.PathLike[str], rows: ArrayLike) -> None:
    """Writes rows as the course's CSV: comma-separated, no header, 6 decimals."""
    np.savetxt(path, np.asarray(rows, dtype=float), delimiter=",", fmt="%.6f")
