# ruff: noqa: N803  (argument names are the binary's: R, M, T, V, T_ab, ...; stubtest checks them)
# Type stubs for the native module `screwkit._core` (crates/screwkit-py). Docstrings live in the binary.
#
# Every function takes one item or a batch with leading dimensions and returns results stacked the
# same way. Scalar-valued functions return a Python float (or bool) for a single item and an array
# for a batch.
#
# Every keyword-only `tol` defaults to 1e-6 (DEFAULT_TOLERANCE; QUATERNION_TOLERANCE, also 1e-6,
# for so3_from_quaternion). The stubs spell the default `...` because the binary's
# __text_signature__ does (pyo3 renders a non-literal default that way) and stubtest compares them.

import os
from collections.abc import Callable, Iterable
from typing import Any, Final, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from screwkit._ellipsoid import Ellipsoid

__all__ = [
    "ScrewkitError",
    "ScrewkitWarning",
    "ShapeError",
    "NonFiniteError",
    "NotARotationError",
    "NotATransformError",
    "NotSkewSymmetricError",
    "ZeroVectorError",
    "NotAUnitQuaternionError",
    "so3_skew",
    "so3_unskew",
    "so3_exp",
    "so3_log",
    "so3_exp_hat",
    "so3_log_hat",
    "so3_inverse",
    "so3_axis_angle",
    "so3_is_rotation",
    "so3_project",
    "so3_distance_to_so3",
    "so3_orthogonality",
    "so3_distance",
    "so3_from_rpy",
    "so3_to_rpy",
    "so3_from_zxz",
    "so3_to_zxz",
    "so3_from_quaternion",
    "so3_to_quaternion",
    "se3_from_rp",
    "se3_to_rp",
    "se3_inverse",
    "se3_hat",
    "se3_vee",
    "se3_exp",
    "se3_log",
    "se3_exp_hat",
    "se3_log_hat",
    "se3_adjoint",
    "se3_ad",
    "se3_screw_axis",
    "se3_screw_axis_translation",
    "se3_axis_angle",
    "se3_transform_twist",
    "se3_transform_wrench",
    "se3_is_transform",
    "se3_project",
    "se3_distance_to_se3",
    "se3_orthogonality",
    "normalize",
    "UrdfError",
    "ModelError",
    "Robot",
    "load_robot",
    "robot_names",
    "fk_screws",
    "jacobian_screws",
    "robot_from_lists",
    "lists_key",
    "ListsKey",
    "euler_step",
    "INERTIA_TOLERANCE",
    "inertia_box",
    "inertia_cylinder",
    "inertia_sphere",
    "inertia_hollow_sphere",
    "inertia_rod",
    "inertia_steiner",
    "inertia_rotate",
    "inertia_spatial",
    "inertia_transform",
    "inertia_check",
    "inertia_check_spatial",
    "inertia_body_wrench",
    "inertia_kinetic_energy",
    "IkNotConvergedError",
    "SimulationDivergedError",
    "IkResult",
    "_ik_result_from_state",
    "ik_newton",
    "ik_planar_2r",
    "ik_planar_3r",
    "DEFAULT_TOLERANCE",
    "__version__",
]

DEFAULT_TOLERANCE: Final[float]
__version__: Final[str]

# ---------------------------------------------------------------- exceptions (errors.rs)

class ScrewkitError(ValueError): ...
class ShapeError(ScrewkitError): ...
class NonFiniteError(ScrewkitError): ...
class NotARotationError(ScrewkitError): ...
class NotATransformError(ScrewkitError): ...
class NotSkewSymmetricError(ScrewkitError): ...
class ZeroVectorError(ScrewkitError): ...
class NotAUnitQuaternionError(ScrewkitError): ...
class UrdfError(ScrewkitError): ...
class ModelError(ScrewkitError): ...
class ScrewkitWarning(UserWarning): ...

class IkNotConvergedError(ScrewkitError):
    best: NDArray[np.float64]
    error_omega: float
    error_v: float
    index: int | None

class SimulationDivergedError(ScrewkitError):
    step: int
    time: float
    # (t, q, dq, tau) from _core's simulate_*; screwkit.control.simulate puts a SimulationResult here.
    result: Any

# ---------------------------------------------------------------- SO(3)

def so3_skew(omega: ArrayLike) -> NDArray[np.float64]: ...
def so3_unskew(so3mat: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def so3_exp(omega_theta: ArrayLike) -> NDArray[np.float64]: ...
def so3_log(R: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def so3_exp_hat(so3mat: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def so3_log_hat(R: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def so3_inverse(R: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def so3_axis_angle(omega_theta: ArrayLike) -> tuple[NDArray[np.float64], float | NDArray[np.float64]]: ...
def so3_is_rotation(M: ArrayLike, *, tol: float = ...) -> bool | NDArray[np.bool_]: ...
def so3_project(M: ArrayLike) -> NDArray[np.float64]: ...
def so3_distance_to_so3(M: ArrayLike) -> float | NDArray[np.float64]: ...
def so3_orthogonality(M: ArrayLike) -> NDArray[np.float64]: ...
def so3_distance(R1: ArrayLike, R2: ArrayLike, *, tol: float = ...) -> float | NDArray[np.float64]: ...
def so3_from_rpy(rpy: ArrayLike) -> NDArray[np.float64]: ...
def so3_to_rpy(R: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def so3_from_zxz(angles: ArrayLike) -> NDArray[np.float64]: ...
def so3_to_zxz(R: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def so3_from_quaternion(q: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def so3_to_quaternion(R: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...

# ---------------------------------------------------------------- SE(3)

def se3_from_rp(R: ArrayLike, p: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def se3_to_rp(T: ArrayLike, *, tol: float = ...) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def se3_inverse(T: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def se3_hat(V: ArrayLike) -> NDArray[np.float64]: ...
def se3_vee(se3mat: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def se3_exp(twist: ArrayLike) -> NDArray[np.float64]: ...
def se3_log(T: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def se3_exp_hat(se3mat: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def se3_log_hat(T: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def se3_adjoint(T: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def se3_ad(V: ArrayLike) -> NDArray[np.float64]: ...
def se3_screw_axis(q: ArrayLike, s: ArrayLike, h: float) -> NDArray[np.float64]: ...
def se3_screw_axis_translation(v: ArrayLike) -> NDArray[np.float64]: ...
def se3_axis_angle(twist: ArrayLike) -> tuple[NDArray[np.float64], float | NDArray[np.float64]]: ...
def se3_transform_twist(T_ab: ArrayLike, V_b: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def se3_transform_wrench(T_ab: ArrayLike, F_b: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def se3_is_transform(M: ArrayLike, *, tol: float = ...) -> bool | NDArray[np.bool_]: ...
def se3_project(M: ArrayLike) -> NDArray[np.float64]: ...
def se3_distance_to_se3(M: ArrayLike) -> float | NDArray[np.float64]: ...
def se3_orthogonality(M: ArrayLike) -> NDArray[np.float64]: ...
def normalize(V: ArrayLike) -> NDArray[np.float64]: ...

# ---------------------------------------------------------------- robots (model.rs)

@final
class Robot:
    @staticmethod
    def from_screws(
        M: ArrayLike,
        screws: ArrayLike,
        frame: str = "space",
        link_frames: ArrayLike | None = None,
        inertias: ArrayLike | None = None,
        lower: ArrayLike | None = None,
        upper: ArrayLike | None = None,
        joint_types: list[str] | None = None,
        names: list[str] | None = None,
        link_names: list[str] | None = None,
        name: str = "robot",
        allow_unnormalized: bool = False,
        velocity_limits: ArrayLike | None = None,
        effort_limits: ArrayLike | None = None,
    ) -> Robot: ...
    @staticmethod
    def from_urdf(urdf: str | os.PathLike[str], base: str | None = None, tip: str | None = None) -> Robot: ...
    @staticmethod
    def from_dh(
        table: ArrayLike,
        convention: str = "standard",
        joint_types: list[str] | None = None,
        tool: ArrayLike | None = None,
    ) -> Robot: ...
    @property
    def dof(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def link_names(self) -> list[str]: ...
    @property
    def joint_types(self) -> list[str]: ...
    @property
    def lower(self) -> NDArray[np.float64]: ...
    @property
    def upper(self) -> NDArray[np.float64]: ...
    @property
    def velocity_limits(self) -> NDArray[np.float64]: ...
    @property
    def effort_limits(self) -> NDArray[np.float64]: ...
    @property
    def home(self) -> NDArray[np.float64]: ...
    @property
    def screws_space(self) -> NDArray[np.float64]: ...
    @property
    def screws_body(self) -> NDArray[np.float64]: ...
    @property
    def link_frames(self) -> NDArray[np.float64] | None: ...
    @property
    def inertias(self) -> NDArray[np.float64] | None: ...
    def fk(
        self, q: ArrayLike, frame: str = "space", *, out: NDArray[np.float64] | None = None
    ) -> NDArray[np.float64]: ...
    def link_poses(self, q: ArrayLike, *, out: NDArray[np.float64] | None = None) -> NDArray[np.float64]: ...
    def jacobian(
        self, q: ArrayLike, frame: str = "space", *, out: NDArray[np.float64] | None = None
    ) -> NDArray[np.float64]: ...
    def jacobian_derivative(
        self, q: ArrayLike, dq: ArrayLike, frame: str = "space", *, out: NDArray[np.float64] | None = None
    ) -> NDArray[np.float64]: ...
    def fk_derivatives(self, q: ArrayLike, frame: str = "space") -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    def joint_torques(self, q: ArrayLike, wrench: ArrayLike, frame: str = "space") -> NDArray[np.float64]: ...
    def is_singular(self, q: ArrayLike, tol: float = ...) -> bool | NDArray[np.bool_]: ...
    def manipulability(self, q: ArrayLike, part: str = "linear", frame: str = "body") -> Ellipsoid: ...
    def force_ellipsoid(self, q: ArrayLike, part: str = "linear", frame: str = "body") -> Ellipsoid: ...
    def ik(
        self,
        T_sd: ArrayLike,
        q0: ArrayLike | None = None,
        *,
        tol_omega: float = ...,
        tol_v: float = ...,
        respect_limits: bool = True,
        max_iterations: int = ...,
        restarts: int = ...,
        seed: int = 0,
        rest: ArrayLike | None = None,
        rest_gain: float = ...,
        progress: bool | None = None,
    ) -> IkResult: ...
    def ik_all(
        self, T_sd: ArrayLike, *, respect_limits: bool = True, tol: float = ...
    ) -> NDArray[np.float64] | list[NDArray[np.float64]]: ...
    def __reduce__(self) -> tuple[object, tuple[object, ...]]: ...
    def inverse_dynamics(
        self,
        q: ArrayLike,
        dq: ArrayLike,
        ddq: ArrayLike,
        gravity: ArrayLike | None = None,
        f_tip: ArrayLike | None = None,
        *,
        out: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]: ...
    def inverse_dynamics_derivatives(
        self,
        q: ArrayLike,
        dq: ArrayLike,
        ddq: ArrayLike,
        *,
        gravity: ArrayLike | None = None,
        f_tip: ArrayLike | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
    def forward_dynamics_derivatives(
        self,
        q: ArrayLike,
        dq: ArrayLike,
        tau: ArrayLike,
        *,
        gravity: ArrayLike | None = None,
        f_tip: ArrayLike | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
    def mass_matrix(self, q: ArrayLike, *, out: NDArray[np.float64] | None = None) -> NDArray[np.float64]: ...
    def velocity_forces(
        self, q: ArrayLike, dq: ArrayLike, *, out: NDArray[np.float64] | None = None
    ) -> NDArray[np.float64]: ...
    def gravity_forces(
        self, q: ArrayLike, gravity: ArrayLike | None = None, *, out: NDArray[np.float64] | None = None
    ) -> NDArray[np.float64]: ...
    def end_effector_forces(
        self, q: ArrayLike, f_tip: ArrayLike, *, out: NDArray[np.float64] | None = None
    ) -> NDArray[np.float64]: ...
    def coriolis_matrix(
        self, q: ArrayLike, dq: ArrayLike, *, out: NDArray[np.float64] | None = None
    ) -> NDArray[np.float64]: ...
    def christoffel(self, q: ArrayLike) -> NDArray[np.float64]: ...
    def forward_dynamics(
        self,
        q: ArrayLike,
        dq: ArrayLike,
        tau: ArrayLike,
        gravity: ArrayLike | None = None,
        f_tip: ArrayLike | None = None,
        *,
        out: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]: ...
    def kinetic_energy(self, q: ArrayLike, dq: ArrayLike) -> float | NDArray[np.float64]: ...
    def potential_energy(self, q: ArrayLike, gravity: ArrayLike | None = None) -> float | NDArray[np.float64]: ...
    def task_space_dynamics(
        self, q: ArrayLike, dq: ArrayLike, gravity: ArrayLike | None = None, frame: str = "body"
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    def constrained_dynamics(
        self,
        q: ArrayLike,
        dq: ArrayLike,
        tau: ArrayLike,
        A: ArrayLike,
        gravity: ArrayLike | None = None,
        a_dot_dq: ArrayLike | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    def constraint_projections(self, q: ArrayLike, A: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    def simulate(
        self,
        q0: ArrayLike,
        dq0: ArrayLike,
        taus: ArrayLike,
        dt: float,
        gravity: ArrayLike | None = None,
        f_tips: ArrayLike | None = None,
        substeps: int = 1,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...

def load_robot(name: str) -> Robot: ...
def robot_names() -> list[str]: ...
# Doc-hidden, for benches/methods.py: the core's time inside one single call of a Robot method.
def _native_ns(f: Callable[..., object], *args: object, repeat: int = 10_000, **kwargs: object) -> float: ...
def _in_call_ns(f: Callable[[], object], calls: int = 10_000) -> float: ...

__all__ += ["_in_call_ns", "_native_ns"]

def fk_screws(
    M: ArrayLike, screws: ArrayLike, thetalist: ArrayLike, frame: str = "space", *, tol: float = ...
) -> NDArray[np.float64]: ...
def euler_step(
    thetalist: ArrayLike, dthetalist: ArrayLike, ddthetalist: ArrayLike, dt: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def robot_from_lists(Mlist: ArrayLike, Glist: ArrayLike, Slist: ArrayLike) -> Robot: ...

@final
class ListsKey:
    def same(self, Mlist: object, Glist: object, Slist: object) -> bool: ...

def lists_key(Mlist: object, Glist: object, Slist: object) -> ListsKey | None: ...
def jacobian_screws(screws: ArrayLike, thetalist: ArrayLike, frame: str = "space") -> NDArray[np.float64]: ...

# Chapter 8 (§8.2): inertia (screwkit.inertia). Every `tol` of inertia_check* defaults to
# INERTIA_TOLERANCE (1e-6, relative); inertia_rotate's and inertia_transform's to DEFAULT_TOLERANCE.
INERTIA_TOLERANCE: Final[float]

def inertia_box(mass: float, a: float, b: float, c: float) -> NDArray[np.float64]: ...
def inertia_cylinder(mass: float, radius: float, height: float) -> NDArray[np.float64]: ...
def inertia_sphere(mass: float, radius: float) -> NDArray[np.float64]: ...
def inertia_hollow_sphere(mass: float, radius: float) -> NDArray[np.float64]: ...
def inertia_rod(mass: float, length: float) -> NDArray[np.float64]: ...
def inertia_steiner(I: ArrayLike, mass: float, q: ArrayLike) -> NDArray[np.float64]: ...
def inertia_rotate(I: ArrayLike, R: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def inertia_spatial(mass: float, I: ArrayLike) -> NDArray[np.float64]: ...
def inertia_transform(G_b: ArrayLike, T_ba: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def inertia_check(I: ArrayLike, *, tol: float = ...) -> None: ...
def inertia_check_spatial(G: ArrayLike, *, tol: float = ...) -> None: ...
def inertia_body_wrench(G: ArrayLike, V: ArrayLike, Vdot: ArrayLike) -> NDArray[np.float64]: ...
def inertia_kinetic_energy(G: ArrayLike, V: ArrayLike) -> float | NDArray[np.float64]: ...

# Chapter 6: inverse kinematics (ik.rs). Robot.ik's defaults: tol_omega = tol_v = 1e-6,
# max_iterations = 100, restarts = 200, rest_gain = 0.5; ik_all's tol 1e-9; ik_newton's
# max_iterations 20 (the book library's).
@final
class IkResult:
    @property
    def q(self) -> NDArray[np.float64]: ...
    @property
    def converged(self) -> bool | NDArray[np.bool_]: ...
    @property
    def iterations(self) -> int | NDArray[np.int64]: ...
    @property
    def attempts(self) -> int | NDArray[np.int64]: ...
    @property
    def error_omega(self) -> float | NDArray[np.float64]: ...
    @property
    def error_v(self) -> float | NDArray[np.float64]: ...
    def check(self) -> IkResult: ...
    def __bool__(self) -> bool: ...
    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]: ...

def _ik_result_from_state(
    solutions: list[tuple[list[float], bool, int, int, float, float]],
    lead: list[int],
    n: int,
    tol: tuple[float, float],
) -> IkResult: ...

def ik_newton(
    M: ArrayLike,
    screws: ArrayLike,
    T: ArrayLike,
    thetalist0: ArrayLike,
    eomg: float,
    ev: float,
    frame: str = "body",
    max_iterations: int = ...,
) -> tuple[list[float], bool, int, float, float]: ...
def ik_planar_2r(l1: float, l2: float, x: float, y: float) -> NDArray[np.float64]: ...
def ik_planar_3r(l1: float, l2: float, l3: float, x: float, y: float, phi: float) -> NDArray[np.float64]: ...

# Chapter 9: trajectory generation (screwkit.trajectory).
__all__ += [
    "TimeScaling", "joint_line_sample", "via_points", "waypoints_sample", "screw_path", "cartesian_path",
    "path_dynamics", "time_optimal", "time_optimal_check",
]

@final
class TimeScaling:
    @staticmethod
    def cubic(T: float) -> TimeScaling: ...
    @staticmethod
    def quintic(T: float) -> TimeScaling: ...
    @staticmethod
    def trapezoidal(v: float | None = None, a: float | None = None, T: float | None = None) -> TimeScaling: ...
    @staticmethod
    def s_curve(v: float, a: float, j: float) -> TimeScaling: ...
    @property
    def duration(self) -> float: ...
    @property
    def kind(self) -> str: ...
    def __call__(self, t: ArrayLike) -> tuple[Any, Any, Any]: ...

_Triple = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]

def joint_line_sample(q_start: ArrayLike, q_end: ArrayLike, s: ArrayLike) -> _Triple: ...
def via_points(
    times: ArrayLike,
    points: ArrayLike,
    t: ArrayLike,
    order: int = 3,
    velocities: ArrayLike | None = None,
    accelerations: ArrayLike | None = None,
    ends: str = "natural",
) -> _Triple: ...
def waypoints_sample(points: ArrayLike, s: ArrayLike) -> _Triple: ...
def screw_path(X_start: ArrayLike, X_end: ArrayLike, s: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def cartesian_path(X_start: ArrayLike, X_end: ArrayLike, s: ArrayLike, *, tol: float = ...) -> NDArray[np.float64]: ...
def path_dynamics(
    robot: Robot,
    s: ArrayLike,
    theta: ArrayLike,
    dtheta: ArrayLike,
    ddtheta: ArrayLike,
    gravity: ArrayLike | None = None,
) -> _Triple: ...
def time_optimal(
    robot: Robot,
    s: ArrayLike,
    theta: ArrayLike,
    dtheta: ArrayLike,
    ddtheta: ArrayLike,
    tau_min: ArrayLike,
    tau_max: ArrayLike,
    dq_max: ArrayLike | None = None,
    ddq_max: ArrayLike | None = None,
    gravity: ArrayLike | None = None,
) -> dict[str, Any]: ...
def time_optimal_check(robot: Robot, samples: int) -> None: ...

# Chapter 11: control and simulation (screwkit.control).
__all__ += [
    "integrate_step", "step_derivatives", "ilqr", "simulate_torques", "simulate_controlled", "computed_torque",
    "simulate_control_book", "task_space_command",
]

_Sim = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]

def integrate_step(
    robot: Robot,
    q: ArrayLike,
    dq: ArrayLike,
    tau: ArrayLike,
    dt: float,
    integrator: str = "rk4",
    gravity: ArrayLike | None = None,
    f_tip: ArrayLike | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def step_derivatives(
    robot: Robot,
    q: ArrayLike,
    dq: ArrayLike,
    tau: ArrayLike,
    dt: float,
    integrator: str = "rk4",
    gravity: ArrayLike | None = None,
    f_tip: ArrayLike | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def ilqr(
    robot: Robot,
    q0: ArrayLike,
    dq0: ArrayLike,
    goal: ArrayLike,
    tau_init: ArrayLike,
    dt: float,
    integrator: str,
    gravity: ArrayLike | None,
    state_weights: ArrayLike,
    final_weights: ArrayLike,
    torque_weights: ArrayLike,
    tau_min: ArrayLike,
    tau_max: ArrayLike,
    max_iterations: int,
    tolerance: float,
) -> tuple[
    NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], int, bool
]: ...
def simulate_torques(
    robot: Robot,
    q0: ArrayLike,
    dq0: ArrayLike,
    tau: ArrayLike,
    dt: float,
    steps: int,
    integrator: str = "rk4",
    gravity: ArrayLike | None = None,
    progress: Callable[[int], object] | None = None,
) -> _Sim: ...
def simulate_controlled(
    robot: Robot,
    q0: ArrayLike,
    dq0: ArrayLike,
    kind: str,
    kp: ArrayLike,
    ki: ArrayLike,
    kd: ArrayLike,
    q_d: ArrayLike,
    dq_d: ArrayLike | None,
    ddq_d: ArrayLike | None,
    dt: float,
    steps: int,
    integrator: str = "rk4",
    gravity: ArrayLike | None = None,
    model: Robot | None = None,
    model_gravity: ArrayLike | None = None,
    progress: Callable[[int], object] | None = None,
) -> _Sim: ...
def computed_torque(
    model: Robot,
    q: ArrayLike,
    dq: ArrayLike,
    e_int: ArrayLike,
    gravity: ArrayLike,
    q_d: ArrayLike,
    dq_d: ArrayLike,
    ddq_d: ArrayLike,
    kp: ArrayLike,
    ki: ArrayLike,
    kd: ArrayLike,
    *,
    book_integral: bool = False,
) -> NDArray[np.float64]: ...
def simulate_control_book(
    robot: Robot,
    model: Robot,
    q0: ArrayLike,
    dq0: ArrayLike,
    gravity: ArrayLike,
    gravity_model: ArrayLike,
    f_tips: ArrayLike | None,
    q_d: ArrayLike,
    dq_d: ArrayLike,
    ddq_d: ArrayLike,
    kp: float,
    ki: float,
    kd: float,
    dt: float,
    int_res: int,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def task_space_command(
    robot: Robot,
    q: ArrayLike,
    X_d: ArrayLike,
    V_d: ArrayLike,
    kp: ArrayLike,
    ki: ArrayLike,
    integral: ArrayLike,
    dt: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...

# ---------------------------------------------------------------- Chapters 2 and 13: mechanisms.rs, mobile.rs
# (screwkit.mechanisms, screwkit.mobile, screwkit.mobile.capstone). Callables take q (n,) as a float64 array.

__all__ += [
    "mechanisms_joint",
    "mechanisms_dof",
    "mechanisms_pfaffian",
    "mobile_lie_bracket",
    "mobile_lie_algebra_rank",
    "mobile_youbot",
    "WheeledBase",
    "MobileManipulator",
    "capstone_next_state",
    "capstone_trajectory_generator",
    "capstone_feedback_control",
    "capstone_simulate",
    "LIE_RANK_TOLERANCE",
    "LIE_MAX_DEPTH",
    "CAPSTONE_PINV_TOLERANCE",
    "TRAJECTORY_DT",
]

LIE_RANK_TOLERANCE: Final[float]
LIE_MAX_DEPTH: Final[int]
CAPSTONE_PINV_TOLERANCE: Final[float]
TRAJECTORY_DT: Final[float]

_Field = Callable[[NDArray[np.float64]], ArrayLike]
_LieTuple = tuple[int, int, list[int], NDArray[np.float64]]

def mechanisms_joint(letter: str) -> tuple[str, int, int | None, int | None]: ...
def mechanisms_dof(
    n_links: int, joints: str | Iterable[str | int], space: str = "planar"
) -> tuple[int, int, int, int, int]: ...
def mechanisms_pfaffian(
    A: _Field, q: ArrayLike, *, depth: int | None = None, tol: float = ...
) -> tuple[int, int, int, int, _LieTuple | None]: ...
def mobile_lie_bracket(g1: _Field, g2: _Field, q: ArrayLike, *, step: float | None = None) -> NDArray[np.float64]: ...
def mobile_lie_algebra_rank(
    fields: Iterable[_Field], q: ArrayLike, *, depth: int | None = None, tol: float = ...
) -> _LieTuple: ...
@final
class WheeledBase:
    @staticmethod
    def mecanum(r: float, l: float, w: float) -> WheeledBase: ...  # noqa: E741
    @staticmethod
    def omni(r: float, d: float) -> WheeledBase: ...
    @staticmethod
    def diff_drive(r: float, d: float) -> WheeledBase: ...
    @staticmethod
    def car(r: float, d: float, wheelbase: float, max_steer: float) -> WheeledBase: ...
    @staticmethod
    def omnidirectional(positions: ArrayLike, betas: ArrayLike, gammas: ArrayLike, radii: ArrayLike) -> WheeledBase: ...
    @property
    def kind(self) -> str: ...
    @property
    def n_wheels(self) -> int: ...
    @property
    def H0(self) -> NDArray[np.float64]: ...
    @property
    def F(self) -> NDArray[np.float64]: ...
    @property
    def F6(self) -> NDArray[np.float64]: ...
    def H(self, phi: float) -> NDArray[np.float64]: ...
    def odometry(self, q: ArrayLike, dtheta: ArrayLike) -> NDArray[np.float64]: ...
    def car_twist(self, speed: float, steer: float) -> NDArray[np.float64]: ...

@final
class MobileManipulator:
    def __new__(
        cls, base: WheeledBase, T_b0: ArrayLike, M_0e: ArrayLike, B_list: ArrayLike, chassis_height: float = 0.0
    ) -> MobileManipulator: ...
    @property
    def base(self) -> WheeledBase: ...
    @property
    def T_b0(self) -> NDArray[np.float64]: ...
    @property
    def M_0e(self) -> NDArray[np.float64]: ...
    @property
    def B_list(self) -> NDArray[np.float64]: ...
    @property
    def chassis_height(self) -> float: ...
    @property
    def n_joints(self) -> int: ...
    def jacobian(self, theta: ArrayLike) -> NDArray[np.float64]: ...
    def chassis_pose(self, q: ArrayLike) -> NDArray[np.float64]: ...
    def end_effector(self, q: ArrayLike, theta: ArrayLike) -> NDArray[np.float64]: ...

def mobile_youbot() -> MobileManipulator: ...
def capstone_next_state(
    robot: MobileManipulator, config: ArrayLike, speeds: ArrayLike, dt: float, max_speed: float
) -> NDArray[np.float64]: ...
def capstone_trajectory_generator(
    Tse_initial: ArrayLike,
    Tsc_initial: ArrayLike,
    Tsc_final: ArrayLike,
    Tce_grasp: ArrayLike,
    Tce_standoff: ArrayLike,
    k: int,
    *,
    linear_speed: float = 0.25,
    angular_speed: float = 0.5,
    min_move_time: float = 1.0,
    gripper_time: float = 0.63,
) -> NDArray[np.float64]: ...
def capstone_feedback_control(
    robot: MobileManipulator,
    config: ArrayLike,
    X: ArrayLike,
    Xd: ArrayLike,
    Xd_next: ArrayLike,
    Kp: ArrayLike,
    Ki: ArrayLike,
    dt: float,
    *,
    integral: ArrayLike | None = None,
    pinv_tol: float = ...,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
def capstone_simulate(
    robot: MobileManipulator,
    config: ArrayLike,
    reference: ArrayLike,
    Kp: ArrayLike,
    Ki: ArrayLike,
    dt: float,
    max_speed: float,
    *,
    pinv_tol: float = ...,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
