"""Bad input to every public function gives a ScrewkitError, never a crash or a Rust panic.

Each function is called with valid arguments in every position but one, and garbage in that one:
NaN, infinities, wrong shapes, empty and 0-d arrays, ragged lists, strings, None, objects. The
only acceptable outcomes are a result or a ScrewkitError (a ValueError). A pyo3 PanicException
derives from BaseException, so it would fail here, as would a TypeError from deep inside.
"""

import inspect
import warnings

import numpy as np
import pytest
import screwkit
from screwkit import _core, mr, se3, so3

R = so3.exp([0.1, 0.2, 0.3])
T = se3.exp([0.1, 0.2, 0.3, 1.0, 2.0, 3.0])
V = np.array([0.1, 0.2, 0.3, 1.0, 2.0, 3.0])
Q = so3.to_quaternion(R)

# Valid arguments by parameter name; each function's signature picks its own.
VALID = {
    "omega": V[:3], "omega_theta": V[:3], "so3mat": so3.skew(V[:3]), "R": R, "R1": R, "R2": R,
    "M": R, "rpy": V[:3], "angles": V[:3], "q": Q, "p": V[3:], "T": T, "V": V, "se3mat": se3.hat(V),
    "twist": V, "s": V[:3], "h": 0.5, "v": V[3:], "T_ab": T, "V_b": V, "F_b": V,
    "screws": np.array([[0, 0, 1, 0, 0, 0], [0, 1, 0, -0.1, 0, 0.2]], dtype=float).T, "thetalist": [0.3, -0.2],
    "name": "ur5",
    "mass": 1.0, "a": 0.1, "b": 0.2, "c": 0.3, "radius": 0.1, "height": 0.2, "length": 0.5, "I": np.eye(3),
    "G": np.eye(6), "G_b": np.eye(6), "T_ba": T, "Vdot": V,
    "thetalist0": [0.3, -0.2], "eomg": 0.01, "ev": 0.001, "l1": 1.0, "l2": 1.0, "l3": 0.5, "x": 0.5, "y": 0.5,
    "phi": 0.3,
}
# Parameters whose valid value differs by function.
OVERRIDES = {
    ("se3_screw_axis", "q"): V[:3], ("se3_is_transform", "M"): T, ("se3_project", "M"): T,
    ("se3_distance_to_se3", "M"): T, ("se3_orthogonality", "M"): T, ("fk_screws", "M"): T,
    ("euler_step", "thetalist"): [0.1, 0.2, 0.3], ("inertia_steiner", "q"): V[:3], ("ik_newton", "M"): T,
}
MR_VALID = {
    "z": 0.1, "V": V[:3], "R": R, "omg": V[:3], "so3mat": so3.skew(V[:3]), "expc3": V[:3], "p": V[3:],
    "T": T, "q": V[:3], "s": V[:3], "h": 0.5, "expc6": V, "se3mat": se3.hat(V), "mat": R,
    "M": T, "Slist": VALID["screws"], "Blist": VALID["screws"], "thetalist": [0.3, -0.2],
    "thetalist0": [0.3, -0.2], "eomg": 0.01, "ev": 0.001,
}
THREE = screwkit.robots.load("three_link")
DYN = {
    "Mlist": THREE.link_frames, "Glist": THREE.inertias, "Slist": THREE.screws_space, "thetalist": [0.1, 0.2, 0.3],
    "dthetalist": [0.1, 0.2, 0.3], "ddthetalist": [0.1, 0.2, 0.3], "taulist": [0.1, 0.2, 0.3], "g": [0, 0, -9.8],
    "Ftip": np.ones(6), "thetamat": np.ones((4, 3)), "dthetamat": np.ones((4, 3)), "ddthetamat": np.ones((4, 3)),
    "taumat": np.ones((4, 3)), "Ftipmat": np.ones((4, 6)), "dt": 0.01, "intRes": 2, "V": np.ones(6),
}
DYN_FUNCS = {"ad", "InverseDynamics", "MassMatrix", "VelQuadraticForces", "GravityForces", "EndEffectorForces",
             "ForwardDynamics", "EulerStep", "InverseDynamicsTrajectory", "ForwardDynamicsTrajectory"}
VALID.update({k: DYN[k] for k in ("Mlist", "Glist", "Slist")})
VALID["dthetalist"] = VALID["ddthetalist"] = DYN["dthetalist"]
VALID["dt"] = 0.01
# Chapters 2 and 13 (mechanisms, mobile, capstone): per-function values, fields that work in any dimension.
YOUBOT = screwkit.mobile.youbot()
YB_CONFIG = np.array([0.1, 0.2, -0.1, 0.3, -0.4, 0.5, -1.2, 0.2, 0.0, 0.0, 0.0, 0.0])
YB_X = YOUBOT.end_effector(YB_CONFIG[:3], YB_CONFIG[3:8])
YB_ROW = np.r_[YB_X[:3, :3].ravel(), YB_X[:3, 3], 0.0]
CH2_13 = {
    "letter": "R", "n_links": 4, "joints": "RRRR", "A": lambda q: np.atleast_2d(q), "g1": lambda q: np.roll(q, 1),
    "g2": lambda q: np.sin(q), "fields": [lambda q: np.roll(q, 1), np.sin], "robot": YOUBOT, "config": YB_CONFIG,
    "speeds": np.zeros(9), "max_speed": 10.0, "Tse_initial": T, "Tsc_initial": T, "Tsc_final": T, "Tce_grasp": T,
    "Tce_standoff": T, "k": 1, "X": YB_X, "Xd": YB_X, "Xd_next": YB_X, "Kp": np.eye(6), "Ki": np.eye(6),
    "reference": np.array([YB_ROW, YB_ROW, YB_ROW]), "q": Q, "dt": 0.01,
}
CH2_13_FUNCS = ["mechanisms_joint", "mechanisms_dof", "mechanisms_pfaffian", "mobile_lie_bracket",
                "mobile_lie_algebra_rank", "mobile_youbot", "capstone_next_state", "capstone_trajectory_generator",
                "capstone_feedback_control", "capstone_simulate"]
OVERRIDES.update({(f, p): v for f in CH2_13_FUNCS for p, v in CH2_13.items()})
VALID.update({k: v for k, v in CH2_13.items() if k not in VALID})
MR_OVERRIDES = {("VecTose3", "V"): V, ("ScrewToAxis", "s"): V[:3] / np.linalg.norm(V[:3]), ("ProjectToSE3", "mat"): T,
                ("DistanceToSE3", "mat"): T, ("TestIfSE3", "mat"): T}

# Chapters 9 and 11: the native functions on a UR5, and the book's trajectory and control functions.
UR5 = screwkit.robots.load("ur5")
_S = np.linspace(0.0, 1.0, 5)
_Q6 = np.array([0.1, -1.0, 1.2, -0.5, 0.8, 0.3])
_ROWS = np.tile(_Q6, (5, 1))
CH9_11 = {
    "robot": UR5, "model": UR5, "q_start": [0.1, 0.2], "q_end": [0.3, 0.5], "times": [0.0, 1.0, 2.0],
    "points": [[0.0, 1.0], [1.0, 0.0], [0.5, 0.5]], "t": [0.5, 1.5], "X_start": T, "X_end": T, "s": _S,
    "theta": _ROWS, "dtheta": _ROWS * 0 + 1.0, "ddtheta": _ROWS * 0, "tau_min": -np.full(6, 150.0),
    "tau_max": np.full(6, 150.0), "q": _Q6, "dq": np.zeros(6), "tau": np.zeros(6),
    "dt": 0.01, "q0": _Q6, "dq0": np.zeros(6), "steps": 3, "kind": "computed_torque", "kp": 10.0, "ki": 1.0,
    "kd": 2.0, "q_d": _Q6, "dq_d": np.zeros(6), "ddq_d": np.zeros(6), "e_int": np.zeros(6), "gravity": [0, 0, -9.81],
    "gravity_model": [0, 0, -9.81], "f_tips": np.zeros((5, 6)), "int_res": 2, "X_d": T, "V_d": np.zeros(6),
    "integral": np.zeros(6), "goal": np.zeros(12), "tau_init": np.zeros((3, 6)), "state_weights": np.zeros(12),
    "final_weights": np.ones(12), "torque_weights": np.ones(6), "max_iterations": 2, "tolerance": 1e-6,
    "integrator": "rk4", "samples": 1001,
}
CH9_11_FUNCS = ["joint_line_sample", "via_points", "waypoints_sample", "screw_path", "cartesian_path", "path_dynamics",
                "time_optimal", "time_optimal_check", "integrate_step", "step_derivatives", "simulate_torques",
                "simulate_controlled", "computed_torque", "simulate_control_book", "task_space_command", "ilqr"]
OVERRIDES.update({(f, p): v for f in CH9_11_FUNCS for p, v in CH9_11.items()})
OVERRIDES.update({("simulate_control_book", p): _ROWS for p in ("q_d", "dq_d", "ddq_d")})
VALID.update({k: v for k, v in CH9_11.items() if k not in VALID})
# Arguments the signature types (a Robot, a count; float gains of simulate_control_book): other types
# are a TypeError there.
TYPED = {"robot", "model", "steps", "int_res", "kp", "ki", "kd", "max_iterations", "samples"}
DYN.update({
    "Tf": 2.0, "t": 0.6, "thetastart": [0.1, 0.2], "thetaend": [0.5, -0.2], "N": 5, "method": 3, "Xstart": T,
    "Xend": T @ T, "eint": [0.1, 0.1, 0.1], "thetalistd": [0.2, 0.2, 0.2], "dthetalistd": [0.1, 0.1, 0.1],
    "ddthetalistd": [0.1, 0.1, 0.1], "Kp": 1.3, "Ki": 1.2, "Kd": 1.1, "thetamatd": np.ones((4, 3)),
    "dthetamatd": np.ones((4, 3)), "ddthetamatd": np.ones((4, 3)), "gtilde": [0, 0, -9.8],
    "Mtildelist": THREE.link_frames, "Gtildelist": THREE.inertias,
})
DYN_FUNCS |= {"CubicTimeScaling", "QuinticTimeScaling", "JointTrajectory", "ScrewTrajectory", "CartesianTrajectory",
              "ComputedTorque", "SimulateControl"}


class Opaque:
    pass


GARBAGE = [
    np.nan, np.inf, -np.inf, 0.0, 1e308, None, "abc", b"xyz", Opaque(), [1.0, [2.0, 3.0]], [[1.0, 2.0], [3.0]],
    [], np.zeros(0), np.zeros((0, 3)), np.zeros((3, 0)), np.array(1.0), np.zeros(2), np.zeros(7), np.zeros((3, 4)),
    np.zeros((4, 3)), np.zeros((2, 2, 2)), np.full((3, 3), np.nan), np.full((4, 4), np.inf), np.full(6, np.nan),
    np.ones((5, 3, 3)) * np.nan, np.eye(3) * 1e300, np.eye(4) * -1.0, np.array(["a", "b", "c"]),
    np.array([1 + 2j, 0, 0]), np.zeros((2, 3), dtype=np.int8), np.ones(3, dtype=bool), np.zeros((1, 1, 1, 1, 6)),
]


def native_functions():
    return sorted(n for n in dir(_core) if callable(getattr(_core, n)) and not n[0].isupper() and not n.startswith("_"))


def call_with(func, args):
    try:
        func(*args)
    except screwkit.ScrewkitError:
        pass


def valid_args(name, params, table, overrides):
    return [overrides.get((name, p), table[p]) for p in params]


@pytest.mark.parametrize("name", native_functions())
def test_every_native_function_refuses_garbage_cleanly(name):
    func = getattr(_core, name)
    required = inspect.Parameter.empty
    params = [p for p in inspect.signature(func).parameters.values() if p.kind is p.POSITIONAL_OR_KEYWORD]
    params = [p for p in params if p.default is required]
    names = [p.name for p in params]
    args = valid_args(name, names, VALID, OVERRIDES)
    func(*args)  # the valid call works
    for i, pname in enumerate(names):
        for g in GARBAGE:
            plain_float = ("h", "dt", "mass", "a", "b", "c", "radius", "height", "length", "eomg", "ev", "l1", "l2",
                           "l3", "x", "y", "phi", "tolerance")
            if (pname in plain_float and not isinstance(g, float)) or (pname == "name" and not isinstance(g, str)):
                continue  # h is a float, name a str: other types there are a TypeError from the signature
            whole = ("robot", "model", "steps", "int_res", "max_iterations", "samples")
            if (pname in TYPED and (pname in whole or not isinstance(g, float))) or (
                    pname in ("kind", "integrator") and not isinstance(g, str)):
                continue  # typed by the signature
            call_with(func, args[:i] + [g] + args[i + 1 :])


@pytest.mark.parametrize("name", [n for n in mr.__all__ if n != "NearZero"])
def test_every_mr_function_refuses_garbage_cleanly(name):
    func = getattr(mr, name)
    names = list(inspect.signature(func).parameters)
    table = {**MR_VALID, **DYN} if name in DYN_FUNCS else MR_VALID
    args = valid_args(name, names, table, MR_OVERRIDES)
    func(*args)
    for i, pname in enumerate(names):
        for g in GARBAGE:
            if pname in ("h", "dt", "intRes", "eomg", "ev") and not isinstance(g, float):
                continue
            # screwkit.mr takes what the book library takes: a matrix that is no rotation (the
            # zeros, -I, 1e300·I here), or a method other than 3 and 5, gets the book's answer
            # with a ScrewkitWarning (NotARotationWarning), not an error; anything else still
            # raises a ScrewkitError or answers
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", screwkit.ScrewkitWarning)
                call_with(func, args[:i] + [g] + args[i + 1 :])


Z6 = np.zeros(6)
ROBOT_METHODS = {
    "fk": (), "link_poses": (), "jacobian": (), "is_singular": (), "manipulability": (), "force_ellipsoid": (),
    "joint_torques": (V,), "inverse_dynamics": (Z6, Z6), "mass_matrix": (), "velocity_forces": (Z6,),
    "gravity_forces": ([0.0, 0.0, -9.81],), "end_effector_forces": (V,), "coriolis_matrix": (Z6,), "christoffel": (),
    "forward_dynamics": (Z6, Z6), "kinetic_energy": (Z6,), "potential_energy": ([0.0, 0.0, -9.81],),
    "task_space_dynamics": (np.full(6, 0.1),), "constraint_projections": (np.eye(6)[:2],),
    "constrained_dynamics": (Z6, Z6, np.eye(6)[:2]),
    "inverse_dynamics_derivatives": (Z6, Z6), "forward_dynamics_derivatives": (Z6, Z6), "jacobian_derivative": (Z6,),
    "fk_derivatives": (),
}
# A configuration away from the UR5's singularities, where every method has an answer.
Q_OK = np.array([0.1, -1.0, 1.2, -0.5, 0.8, 0.3])


@pytest.mark.parametrize("name", sorted(ROBOT_METHODS))
def test_every_robot_method_refuses_garbage_cleanly(name):
    robot = screwkit.robots.load("ur5")
    method = getattr(robot, name)
    args = [Q_OK, *ROBOT_METHODS[name]]
    method(*args)
    for g in GARBAGE + [np.zeros(5), np.zeros((3, 5)), np.full((2, 6), np.nan)]:
        for i in range(len(args)):
            call_with(method, args[:i] + [g] + args[i + 1 :])


@pytest.mark.parametrize("name", ["ik", "ik_all"])
def test_inverse_kinematics_refuses_garbage_cleanly(name):
    robot = screwkit.robots.load("ur5")
    method = getattr(robot, name)
    T_ok = robot.fk(Q_OK)
    method(T_ok)
    for g in GARBAGE + [np.zeros((2, 4, 4)), np.full((2, 4, 4), np.nan)]:
        call_with(method, [g])
        if name == "ik":
            call_with(method, [T_ok, g])
            call_with(lambda x: method(T_ok, rest=x), [g])
            call_with(lambda x: method(np.stack([T_ok, T_ok]), x), [g])


def test_robot_constructors_refuse_garbage_cleanly():
    M = np.eye(4)
    screws = VALID["screws"]
    screwkit.Robot.from_screws(M, screws)
    for g in GARBAGE:
        call_with(screwkit.Robot.from_screws, [g, screws])
        call_with(screwkit.Robot.from_screws, [M, g])
        call_with(screwkit.Robot.from_dh, [g])
        call_with(lambda x: screwkit.Robot.from_screws(M, screws, link_frames=x), [g])
        call_with(lambda x: screwkit.Robot.from_screws(M, screws, inertias=x), [g])
        call_with(lambda x: screwkit.Robot.from_screws(M, screws, lower=x), [g])


@pytest.mark.parametrize("tol", [np.nan, -1.0, np.inf])
def test_bad_tolerances_are_refused(tol):
    with pytest.raises(screwkit.ScrewkitError, match="tol"):
        so3.log(R, tol=tol)


def test_messages_name_the_argument_and_the_shapes():
    with pytest.raises(screwkit.ShapeError, match=r"R: expected shape \(\.\.\., 3, 3\), got \(3, 4\)"):
        so3.log(np.zeros((3, 4)))
    with pytest.raises(screwkit.ShapeError, match=r"twist: expected shape \(\.\.\., 6\), got \(5,\)"):
        se3.exp(np.zeros(5))
    with pytest.raises(screwkit.NonFiniteError, match=r"omega_theta: value NaN at flat index 1"):
        so3.exp([0.0, np.nan, 0.0])
    with pytest.raises(screwkit.ScrewkitError, match="expected an array of real numbers"):
        so3.exp("abc")
    # numpy would drop the imaginary part silently
    with pytest.raises(screwkit.ScrewkitError, match="complex"):
        so3.exp(np.array([1j, 0.0, 0.0]))


def test_the_hierarchy_is_rooted_at_value_error():
    for cls in [screwkit.ShapeError, screwkit.NonFiniteError, screwkit.NotARotationError, screwkit.NotATransformError,
                screwkit.NotSkewSymmetricError, screwkit.ZeroVectorError, screwkit.NotAUnitQuaternionError]:
        assert issubclass(cls, screwkit.ScrewkitError)
    assert issubclass(screwkit.ScrewkitError, ValueError)


MOBILE_METHODS = {"H": (0.3,), "odometry": ([0.0, 0.0, 0.0], np.ones(4)), "car_twist": (1.0, 0.1)}
ARM_METHODS = {"jacobian": (np.zeros(5),), "chassis_pose": (np.zeros(3),), "end_effector": (np.zeros(3), np.zeros(5))}
BASE_MAKERS = {"mecanum": (0.05, 0.2, 0.1), "omni": (0.05, 0.2), "diff_drive": (0.1, 0.2), "car": (0.1, 0.2, 1.0, 0.5),
               "omnidirectional": ([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]], [0.0, 1.0, 2.0], [0.0, 0.1, 0.2], [0.1] * 3)}


def test_every_mobile_method_and_constructor_refuses_garbage_cleanly():
    base = screwkit.mobile.mecanum_base(0.05, 0.2, 0.1)
    calls = [(getattr(base, n), a) for n, a in MOBILE_METHODS.items() if n != "car_twist"]
    calls += [(screwkit.mobile.car(0.1, 0.2, 1.0, 0.5).car_twist, MOBILE_METHODS["car_twist"])]
    calls += [(getattr(YOUBOT, n), a) for n, a in ARM_METHODS.items()]
    calls += [(getattr(screwkit.mobile.WheeledBase, n), a) for n, a in BASE_MAKERS.items()]
    calls += [(screwkit.mobile.MobileManipulator, (base, YOUBOT.T_b0, YOUBOT.M_0e, YOUBOT.B_list))]
    for method, args in calls:
        method(*args)
        for g in GARBAGE:
            for i in range(len(args)):
                call_with(method, [*args[:i], g, *args[i + 1 :]])
