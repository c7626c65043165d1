"""A Hypothesis fuzzer over every public function and method of the Python API.

The callables are found by introspection (each public module's ``__all__``, the methods of
``Robot`` and of the other classes they export, with an instance built for each), so a new
function is fuzzed without being listed here; ``SKIP`` names the few that are not, with the
reason, and a test keeps it small. Each argument is drawn from a wide strategy: a valid value for
its name (to get past the first check), or garbage: NaN, ±inf, 1e308, -0.0, huge and negative
integers, None, strings, bytes, booleans, ragged and nested lists, arrays of every small shape
and of the wrong dtypes (int8, bool, complex, str, object), callables, objects.

The contract is that of ``tests/test_errors.py``: a call returns a result or raises a
``ScrewkitError``. As there, a ``TypeError`` (or ``OverflowError``) is accepted only where the
signature types the argument (``float``, ``int``, ``str``, ``bool``, ``Robot``, a callable, a
class; annotations read from ``_core.pyi`` for the native functions) and the value drawn is not of
that type: an array argument must refuse garbage with a ``ScrewkitError``. Anything else is a bug:
a ``PanicException`` (a ``BaseException``), ``SystemError``, a plain ``ValueError`` or
``TypeError`` from inside, a crash, or a call running past ``CALL_TIME_LIMIT`` (a ``SIGALRM``
watchdog, and ``faulthandler`` as the last resort for a hang that never returns to Python).

``make test`` runs ``FUZZ_EXAMPLES`` examples per callable, derandomized; ``make fuzz`` sets
``SCREWKIT_FUZZ_EXAMPLES`` (and draws afresh each run).
"""

from __future__ import annotations

import ast
import faulthandler
import inspect
import os
import signal
import time
import types
import warnings
from collections import Counter
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import screwkit
from helpers import urdf_path
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from screwkit import _core, control, inertia, mechanisms, mobile, mr, robots, se3, so3, trajectory

FUZZING = "SCREWKIT_FUZZ_EXAMPLES" in os.environ  # `make fuzz`: more examples, drawn afresh, shrunk
FUZZ_EXAMPLES = int(os.environ.get("SCREWKIT_FUZZ_EXAMPLES", "12"))
PHASES = list(Phase) if FUZZING else [Phase.explicit, Phase.reuse, Phase.generate]
CALL_TIME_LIMIT = 10.0  # seconds per call (a SIGALRM watchdog)
HARD_TIME_LIMIT = 60.0  # faulthandler kills the process if a call never returns to Python

# The modules whose `__all__` is the public API, and the top-level functions.
MODULES = {
    "so3": so3,
    "se3": se3,
    "ik": screwkit.ik,
    "inertia": inertia,
    "mechanisms": mechanisms,
    "mobile": mobile,
    "robots": robots,
    "control": control,
    "trajectory": trajectory,
    "mr": mr,
}
TOP_LEVEL = ["lie_bracket", "simulate", "time_optimal"]

# Not fuzzed, with the reason. Kept small (see test_the_skip_list_stays_small).
SKIP = {
    "mr.NearZero": "a pure comparison |z| < 1e-6 of the book's library, any input answers as Python does",
}
MAX_SKIPPED = 6
# Open bugs the fuzzer found and that are not fixed yet: these callables are marked as expected
# failures, not skipped (docs/reliability.md, "Python API fuzzer"). None is open; the ones found so far
# are fixed and have a regression test at the end of this file.
KNOWN_BUGS: dict[str, str] = {}
MAX_KNOWN_BUGS = 0

UR5 = robots.load("ur5")
THREE = robots.load("three_link")
R = so3.exp([0.1, 0.2, 0.3])
T = se3.exp([0.1, 0.2, 0.3, 1.0, 2.0, 3.0])
V = np.array([0.1, 0.2, 0.3, 1.0, 2.0, 3.0])
Q6 = np.array([0.1, -1.0, 1.2, -0.5, 0.8, 0.3])
SCREWS = np.array([[0, 0, 1, 0, 0, 0], [0, 1, 0, -0.1, 0, 0.2]], dtype=float).T
ROWS = np.tile(Q6, (5, 1))
YOUBOT = mobile.youbot()
PATH = trajectory.joint_line(np.zeros(6), Q6)

# Valid values by parameter name: a drawn argument is one of these half the time, so that the
# garbage in the other arguments reaches past the first check.
VALID: dict[str, list[Any]] = {
    "omega": [V[:3]],
    "omega_theta": [V[:3]],
    "so3mat": [so3.skew(V[:3])],
    "R": [R],
    "R1": [R],
    "R2": [R],
    "M": [R, T],
    "rpy": [V[:3]],
    "angles": [V[:3]],
    "q": [so3.to_quaternion(R), Q6, V[:3]],
    "p": [V[3:]],
    "T": [T, 2.0],
    "V": [V, V[:3]],
    "se3mat": [se3.hat(V)],
    "twist": [V],
    "s": [V[:3], np.linspace(0, 1, 5)],
    "h": [0.5],
    "v": [V[3:], 1.0],
    "T_ab": [T],
    "V_b": [V],
    "F_b": [V],
    "screws": [SCREWS],
    "thetalist": [[0.3, -0.2], [0.1, 0.2, 0.3]],
    "thetalist0": [[0.3, -0.2]],
    "eomg": [0.01],
    "ev": [0.001],
    "name": ["ur5", "panda"],
    "mass": [1.0],
    "a": [0.1],
    "b": [0.2],
    "c": [0.3],
    "radius": [0.1],
    "height": [0.2],
    "length": [0.5],
    "I": [np.eye(3)],
    "G": [np.eye(6)],
    "G_b": [np.eye(6)],
    "T_ba": [T],
    "Vdot": [V],
    "l1": [1.0],
    "l2": [1.0],
    "l3": [0.5],
    "x": [0.5],
    "y": [0.5],
    "phi": [0.3],
    "Mlist": [THREE.link_frames],
    "Glist": [THREE.inertias],
    "Slist": [THREE.screws_space, SCREWS],
    "Blist": [SCREWS],
    "dthetalist": [[0.1, 0.2, 0.3]],
    "ddthetalist": [[0.1, 0.2, 0.3]],
    "taulist": [[0.1, 0.2, 0.3]],
    "g": [[0, 0, -9.8]],
    "Ftip": [np.ones(6)],
    "dt": [0.01],
    "intRes": [2],
    "thetamat": [np.ones((4, 3))],
    "dthetamat": [np.ones((4, 3))],
    "ddthetamat": [np.ones((4, 3))],
    "taumat": [np.ones((4, 3))],
    "Ftipmat": [np.ones((4, 6))],
    "Tf": [2.0],
    "t": [0.6, [0.5, 1.5]],
    "thetastart": [[0.1, 0.2]],
    "thetaend": [[0.5, -0.2]],
    "N": [5],
    "method": [3, 5],
    "Xstart": [T],
    "Xend": [T @ T],
    "eint": [[0.1, 0.1, 0.1]],
    "thetalistd": [[0.2, 0.2, 0.2]],
    "dthetalistd": [[0.1] * 3],
    "ddthetalistd": [[0.1] * 3],
    "Kp": [1.3, np.eye(6)],
    "Ki": [1.2, np.eye(6)],
    "Kd": [1.1],
    "thetamatd": [np.ones((4, 3))],
    "dthetamatd": [np.ones((4, 3))],
    "ddthetamatd": [np.ones((4, 3))],
    "gtilde": [[0, 0, -9.8]],
    "Mtildelist": [THREE.link_frames],
    "Gtildelist": [THREE.inertias],
    "z": [0.1],
    "omg": [V[:3]],
    "expc3": [V[:3]],
    "expc6": [V],
    "mat": [R, T],
    "robot": [UR5, YOUBOT],
    "model": [UR5],
    "q_start": [np.zeros(6)],
    "q_end": [Q6],
    "qs": [ROWS],
    "times": [[0.0, 1.0, 2.0]],
    "points": [[[0.0, 1.0], [1.0, 0.0], [0.5, 0.5]]],
    "X_start": [T],
    "X_end": [T],
    "path": [PATH],
    "theta": [ROWS],
    "dtheta": [ROWS * 0 + 1.0],
    "ddtheta": [ROWS * 0],
    "tau_min": [-np.full(6, 150.0)],
    "tau_max": [np.full(6, 150.0)],
    "dq": [np.zeros(6)],
    "tau": [np.zeros(6)],
    "q0": [Q6],
    "dq0": [np.zeros(6)],
    "steps": [3],
    "q_goal": [Q6 + 0.1],
    "gains": [np.zeros((3, 6, 12))],
    "costs": [np.array([2.0, 1.0])],
    "iterations": [1],
    "converged": [True],
    "integrator": ["rk4", "euler"],
    "kp": [10.0],
    "ki": [1.0],
    "kd": [2.0],
    "q_d": [Q6],
    "dq_d": [np.zeros(6)],
    "ddq_d": [np.zeros(6)],
    "gravity": [[0, 0, -9.81]],
    "wrench": [V],
    "frame": ["space", "body"],
    "part": ["linear", "angular"],
    "T_sd": [UR5.fk(Q6)],
    "urdf": [urdf_path("ur_description/urdf/ur5_robot.urdf")],
    "table": [[[0.0, np.pi / 2, 0.1, 0.0], [0.4, 0.0, 0.0, 0.0]]],
    "convention": ["standard", "modified"],
    "controller_or_torques": [np.zeros(6)],
    "n_links": [4],
    "joints": ["RRRR"],
    "letter": ["R"],
    "space": ["planar", "spatial"],
    "A": [lambda q: np.atleast_2d(q)],
    "g1": [lambda q: np.roll(q, 1)],
    "g2": [np.sin],
    "fields": [[lambda q: np.roll(q, 1), np.sin]],
    "config": [np.r_[0.1, 0.2, -0.1, 0.3, -0.4, 0.5, -1.2, 0.2]],
    "speeds": [np.zeros(9)],
    "j": [1.0],
    "order": [3, 5],
    "ddq": [np.zeros(6)],
    "f_tip": [np.zeros(6)],
    "ddx": [np.zeros(6)],
    "constraints": [np.eye(6)[:2]],
    "base": [None],
    "tip": [None],
    "taus": [np.zeros((3, 6))],
    "X_d": [T],
    "V_d": [np.zeros(6)],
    "e_int": [np.zeros(6)],
    "r": [0.05],
    "d": [0.2],
    "l": [0.2],
    "w": [0.1],
    "wheelbase": [1.0],
    "max_steer": [0.5],
    "speed": [1.0],
    "steer": [0.1],
    "positions": [[[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]],
    "betas": [[0.0, 1.0, 2.0]],
    "gammas": [[0.0, 0.1, 0.2]],
    "radii": [[0.1] * 3],
    "freedoms": [1],
    "planar_constraints": [2],
    "spatial_constraints": [5],
    "dof": [1],
    "m": [3],
    "n_joints": [4],
    "n": [3],
    "holonomic": [1],
    "nonholonomic": [0],
    "lie_rank": [3],
    "vectors": [np.eye(3)],
    "rank": [3],
    "rank_by_depth": [[2, 3]],
    "T_b0": [YOUBOT.T_b0],
    "M_0e": [YOUBOT.M_0e],
    "B_list": [YOUBOT.B_list],
    "duration": [1.0],
    "s_dot": [np.ones(5)],
    "s_ddot": [np.zeros(5)],
    "s_dot_limit": [np.ones(5)],
}

# Instances whose public methods are fuzzed, by class name; classes exported without one here are
# flagged by test_every_exported_class_is_covered.
INSTANCES: dict[str, Callable[[], object]] = {
    "Robot": lambda: UR5,
    "IkResult": lambda: UR5.ik(UR5.fk(Q6)),
    "Ellipsoid": lambda: UR5.manipulability(Q6),
    "JointPath": lambda: PATH,
    "TimeScaling": lambda: trajectory.cubic(2.0),
    "TimeOptimalResult": lambda: trajectory.time_optimal(UR5, PATH, grid=21),
    "SimulationResult": lambda: control.simulate(UR5, Q6, np.zeros(6), np.zeros(6), 0.01, 3),
    "PID": lambda: control.PID(10.0, 1.0, 2.0, Q6),
    "ComputedTorque": lambda: control.ComputedTorque(10.0, 1.0, 2.0, Q6, model=UR5),
    "TaskSpacePI": lambda: control.TaskSpacePI(np.eye(6), np.eye(6)),
    "WheeledBase": lambda: mobile.mecanum_base(0.05, 0.2, 0.1),
    "MobileManipulator": lambda: YOUBOT,
    "Mobility": lambda: mechanisms.dof(4, "RRRR"),
    "Joint": lambda: mechanisms.Joint("R", 1, 2, 5),
    "Pfaffian": lambda: mechanisms.pfaffian(lambda q: np.atleast_2d(q), np.zeros(3)),
    "LieRank": lambda: mobile.lie_algebra_rank([lambda q: np.roll(q, 1), np.sin], np.zeros(3)),
    "IlqrResult": lambda: control.ilqr(UR5, Q6, np.zeros(6), Q6 + 0.1, 3, 0.01, max_iterations=2),
}

# --- the callables --------------------------------------------------------------------------


def _stub_annotations() -> dict[str, dict[str, tuple[str, bool]]]:
    """(annotation, required) of each parameter of the native functions and methods, from
    `_core.pyi`, by name (`so3_exp`, `Robot.fk`, `TimeScaling.__call__`)."""
    tree = ast.parse(Path(_core.__file__).with_name("_core.pyi").read_text())
    out: dict[str, dict[str, tuple[str, bool]]] = {}

    def params(f: ast.FunctionDef) -> dict[str, tuple[str, bool]]:
        positional = f.args.posonlyargs + f.args.args
        first_default = len(positional) - len(f.args.defaults)
        found = {
            a.arg: (ast.unparse(a.annotation) if a.annotation else "Any", i < first_default)
            for i, a in enumerate(positional)
        }
        for a, d in zip(f.args.kwonlyargs, f.args.kw_defaults, strict=True):
            found[a.arg] = (ast.unparse(a.annotation) if a.annotation else "Any", d is None)
        found.pop("self", None)
        found.pop("cls", None)
        return found

    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out[node.name] = params(node)
        elif isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    out[f"{node.name}.{item.name}"] = params(item)
    return out


STUBS = _stub_annotations()


def _public(obj: object) -> list[str]:
    names = getattr(obj, "__all__", None)
    if names is None:
        names = [n for n in dir(obj) if not n.startswith("_")]
    return list(names)


def _callables() -> Iterator[tuple[str, Callable[..., Any]]]:
    seen: set[int] = set()
    for mod_name, mod in MODULES.items():
        for name in _public(mod):
            obj = getattr(mod, name)
            if isinstance(obj, type) and (issubclass(obj, BaseException) or not _constructible(obj)):
                continue
            if callable(obj) and id(obj) not in seen:
                seen.add(id(obj))
                yield f"{mod_name}.{name}", obj
    for name in TOP_LEVEL:
        yield f"screwkit.{name}", getattr(screwkit, name)
    for cls_name, make in INSTANCES.items():
        instance = make()
        for name in dir(type(instance)):
            if name.startswith("_") and name != "__call__":
                continue
            attr = inspect.getattr_static(type(instance), name)
            owner = next(c for c in type(instance).__mro__ if name in vars(c))
            if owner.__module__ == "builtins":  # tuple.count and the like
                continue
            if isinstance(attr, (property,)) or not callable(getattr(instance, name, None)):
                continue
            if name == "__call__" and not callable(instance):
                continue
            yield f"{cls_name}.{name}", getattr(instance, name)


def _native(func: object) -> bool:
    """A function, method or class of the compiled module (whatever its `__module__` says)."""
    if isinstance(func, type):
        return getattr(_core, func.__name__, None) is func
    owner = getattr(func, "__self__", None)
    if owner is not None and not isinstance(owner, types.ModuleType):
        return _native(type(owner))  # a bound method, or a method-wrapper such as __call__
    return isinstance(func, types.BuiltinFunctionType)


def _signature(name: str, func: Callable[..., Any]) -> list[tuple[str, str, bool]]:
    """(parameter, annotation, required) for each parameter that can be passed by name: from the
    stubs for a native callable, else from the signature."""
    stub = STUBS.get(name) if "." in name and _native(func) else None
    if stub is None and _native(func):
        stub = STUBS.get(getattr(func, "__name__", ""))
    if stub is None and isinstance(func, type) and _native(func):
        stub = STUBS.get(f"{func.__name__}.__new__") or STUBS.get(f"{func.__name__}.__init__")
    if stub is not None:
        return [(p, ann, required) for p, (ann, required) in stub.items()]
    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):
        return []
    out = []
    for p in sig.parameters.values():
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) or p.name == "self":
            continue
        ann = "Any" if p.annotation is inspect.Parameter.empty else str(p.annotation)
        out.append((p.name, ann, p.default is inspect.Parameter.empty))
    return out


def _constructible(cls: type) -> bool:
    """A class users build themselves (not one only the library returns, like IkResult)."""
    if _native(cls):
        return f"{cls.__name__}.__new__" in STUBS or f"{cls.__name__}.__init__" in STUBS
    return True


CALLABLES = dict(_callables())
FUZZED = sorted(n for n in CALLABLES if n not in SKIP)


# --- the strategies ---------------------------------------------------------------------------

WILD_FLOATS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e308, -1e308, 5e-324, np.pi, 1e-12, 1e6]),
)
SHAPES = hnp.array_shapes(min_dims=0, max_dims=4, min_side=0, max_side=7)
COMMON_SHAPES = st.sampled_from(
    [
        (3,),
        (6,),
        (3, 3),
        (4, 4),
        (6, 6),
        (2, 3),
        (5, 6),
        (6, 2),
        (2, 4, 4),
        (2, 3, 3),
        (0,),
        (0, 3),
        (1, 6),
        (7,),
        (4, 3),
    ]
)


class Opaque:
    pass


def _arrays() -> st.SearchStrategy[Any]:
    floats = hnp.arrays(np.float64, st.one_of(SHAPES, COMMON_SHAPES), elements=WILD_FLOATS)
    other = hnp.arrays(
        st.sampled_from([np.float32, np.int8, np.int64, np.bool_, np.complex128, np.uint16]),
        st.one_of(SHAPES, COMMON_SHAPES),
    )
    strings = hnp.arrays(hnp.unicode_string_dtypes(max_len=3), COMMON_SHAPES)
    objects = st.builds(lambda n: np.array([Opaque()] * n, dtype=object), st.integers(0, 4))
    views = st.builds(lambda a: a[::2] if a.ndim else a, floats)  # non-contiguous
    return st.one_of(floats, floats, other, strings, objects, views)


GARBAGE = st.one_of(
    WILD_FLOATS,
    st.integers(-3, 60),
    st.sampled_from([2**31, 2**63 - 1, 2**64, 2**100, -(2**63), -1]),
    st.none(),
    st.booleans(),
    st.text(max_size=8),
    st.binary(max_size=8),
    st.just(Opaque()),
    st.just(lambda *a, **k: np.nan),
    st.just({}),
    st.lists(WILD_FLOATS, max_size=7),
    st.lists(st.one_of(WILD_FLOATS, st.lists(WILD_FLOATS, max_size=3)), max_size=5),  # ragged
    st.lists(st.lists(WILD_FLOATS, min_size=3, max_size=4), max_size=5),
    _arrays(),
)
# Counts that set the amount of work: a legitimately long or huge call is not a hang, and huge
# inputs are tests/test_faults_inputs.py's subject, so these get small numbers only.
COUNTS = {
    "steps",
    "N",
    "intRes",
    "int_res",
    "grid",
    "restarts",
    "max_iterations",
    "n_links",
    "k",
    "samples",
    "order",
    "n",
}


def _argument(name: str) -> st.SearchStrategy[Any]:
    valid = VALID.get(name)
    garbage = GARBAGE
    if name in COUNTS:
        small = st.one_of(st.integers(-3, 40), st.floats(-3.0, 40.0), st.sampled_from([np.nan, np.inf, -np.inf]))
        garbage = st.one_of(small, st.none(), st.text(max_size=3), _arrays())
    if valid:
        return st.one_of(st.sampled_from(valid), garbage)
    return garbage


# --- the contract -----------------------------------------------------------------------------


class CallTimedOut(BaseException):  # noqa: N818 - not an error the library raises
    """Raised by the watchdog in a call that ran past CALL_TIME_LIMIT."""


def _on_alarm(signum: int, frame: object) -> None:
    raise CallTimedOut


ARRAY_WORDS = ("ArrayLike", "NDArray", "Sequence", "tuple[", "ndarray", "VectorField", "np.")


def _fits(value: object, annotation: str) -> bool:
    """Whether `value` is of the type a (non-array) annotation names."""
    for alt in (a.strip() for a in annotation.split("|")):
        if alt == "None" and value is None:
            return True
        if alt == "float" and isinstance(value, (int, float, np.integer, np.floating)):
            return True
        if alt == "int" and isinstance(value, (int, np.integer)):
            return True
        if alt == "bool" and isinstance(value, (bool, np.bool_)):
            return True
        if alt.startswith(("str", "Literal")) and isinstance(value, str):
            return True
        if alt.startswith("list[str") and isinstance(value, (list, tuple)) and all(isinstance(v, str) for v in value):
            return True
        if alt.startswith(("os.PathLike", "Path")) and isinstance(value, (str, os.PathLike)):
            return True
        if alt.startswith("Callable") and callable(value):
            return True
        if type(value).__name__ == alt.split(".")[-1].strip("'\""):
            return True
    return False


def _typed(annotation: str) -> bool:
    """Whether the signature types the argument (a float, an int, a str, a Robot, a callable...)
    rather than taking anything array-like (`ArrayLike`, `Any`, ...)."""
    alts = [a.strip() for a in annotation.split("|")]
    return not any(a == "Any" or a.startswith(ARRAY_WORDS) for a in alts)


def check_call(name: str, func: Callable[..., Any], kwargs: dict[str, Any], params: dict[str, str]) -> str:
    """Calls func(**kwargs) under the watchdog; returns the outcome, or fails the test."""
    old = signal.signal(signal.SIGALRM, _on_alarm)
    faulthandler.dump_traceback_later(HARD_TIME_LIMIT, exit=True)
    # pytest-timeout's own alarm (the signal method) is put back afterwards, less the time spent.
    outer_delay, outer_interval = signal.setitimer(signal.ITIMER_REAL, CALL_TIME_LIMIT)
    start = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            func(**kwargs)
        return "result"
    except CallTimedOut:
        pytest.fail(f"{name}({_show(kwargs)}) ran past {CALL_TIME_LIMIT} s")
    except screwkit.ScrewkitError:
        return "ScrewkitError"
    except (TypeError, OverflowError, ValueError, AttributeError) as e:
        # As tests/test_errors.py: an argument of the wrong kind where the signature types it (a
        # Robot, a float, a str...) may be refused by whatever Python raises. Elsewhere only a
        # ScrewkitError is a refusal.
        mistyped = [k for k, v in kwargs.items() if _typed(params.get(k, "Any")) and not _fits(v, params[k])]
        if mistyped and not isinstance(e, SystemError):
            return "mistyped"
        # The bindings take counts as unsigned integers: a negative or huge int where the stubs say
        # `int` is refused by the conversion (OverflowError), as a float there is (TypeError).
        unsigned = [
            k for k, v in kwargs.items() if params.get(k) == "int" and isinstance(v, int) and not 0 <= v < 2**63
        ]
        if unsigned and isinstance(e, OverflowError):
            return "mistyped"
        pytest.fail(
            f"{name}({_show(kwargs)}) raised {type(e).__module__}.{type(e).__name__}: {e}, though every argument "
            f"the signature types is of its type"
        )
    except OSError:
        # A path that does not exist (Robot.from_urdf: a string without '<' is a path), as
        # tests/test_urdf.py expects: an OSError naming it.
        paths = [k for k, v in kwargs.items() if "PathLike" in params.get(k, "") and isinstance(v, (str, os.PathLike))]
        if not paths:
            pytest.fail(f"{name}({_show(kwargs)}) raised an OSError without a path argument")
        return "mistyped"
    except BaseException as e:  # noqa: BLE001 - PanicException is a BaseException: that is the point
        pytest.fail(f"{name}({_show(kwargs)}) raised {type(e).__module__}.{type(e).__name__}: {e}")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        faulthandler.cancel_dump_traceback_later()
        signal.signal(signal.SIGALRM, old)
        took = time.perf_counter() - start
        if outer_delay > 0:
            signal.setitimer(signal.ITIMER_REAL, max(outer_delay - took, 1e-3), outer_interval)
        TIMES.append(took)
    return "unreachable"


def _show(kwargs: dict[str, Any]) -> str:
    def short(v: object) -> str:
        if isinstance(v, np.ndarray):
            return f"array(shape={v.shape}, dtype={v.dtype}, {np.array2string(v.ravel()[:6], threshold=6)})"
        return repr(v)[:80]

    return ", ".join(f"{k}={short(v)}" for k, v in kwargs.items())


TIMES: list[float] = []
OUTCOMES: dict[str, dict[str, int]] = {}


@pytest.mark.parametrize(
    "name",
    [
        pytest.param(n, marks=pytest.mark.xfail(reason=KNOWN_BUGS[n], strict=False)) if n in KNOWN_BUGS else n
        for n in FUZZED
    ],
)
@settings(
    max_examples=FUZZ_EXAMPLES,
    deadline=None,
    derandomize=not FUZZING,
    database=None,
    phases=PHASES,
    suppress_health_check=list(HealthCheck),
)
@given(data=st.data())
def test_fuzz_public_api(name: str, data: st.DataObject) -> None:
    func = CALLABLES[name]
    sig = _signature(name, func)
    kwargs: dict[str, Any] = {}
    for pname, _ann, required in sig:
        if required or data.draw(st.integers(0, 3), label=f"set {pname}") == 0:
            kwargs[pname] = data.draw(_argument(pname), label=pname)
    outcome = check_call(name, func, kwargs, {p: a for p, a, _ in sig})
    counts = OUTCOMES.setdefault(name, {})
    counts[outcome] = counts.get(outcome, 0) + 1
    assert outcome in ("result", "ScrewkitError", "mistyped")


def test_the_valid_arguments_reach_every_callable() -> None:
    # Each fuzzed callable has an answer with the valid values alone (so the fuzzer's garbage in one
    # argument meets valid ones in the others), or is one whose valid arguments are not by name.
    missing = []
    for name in FUZZED:
        sig = _signature(name, CALLABLES[name])
        absent = [p for p, _a, required in sig if required and p not in VALID]
        if absent:
            missing.append(f"{name}: {absent}")
    assert not missing, f"parameters without a valid value in VALID: {missing}"


def test_the_skip_list_stays_small() -> None:
    assert len(SKIP) <= MAX_SKIPPED, SKIP
    assert len(KNOWN_BUGS) <= MAX_KNOWN_BUGS and set(KNOWN_BUGS) <= set(FUZZED), KNOWN_BUGS
    assert set(SKIP) <= set(CALLABLES), set(SKIP) - set(CALLABLES)
    assert len(FUZZED) >= 150, len(FUZZED)  # every module, Robot and the classes' methods


def test_every_exported_class_is_covered() -> None:
    exported = {
        name
        for mod in MODULES.values()
        for name in _public(mod)
        if isinstance(getattr(mod, name), type) and not issubclass(getattr(mod, name), BaseException)
    }
    exported |= {"Robot", "IkResult", "Ellipsoid"}
    assert exported <= set(INSTANCES), f"classes without an instance to fuzz: {exported - set(INSTANCES)}"


def test_report_the_figures(capsys: pytest.CaptureFixture[str]) -> None:
    # Runs after the fuzzing above (same module, defined later): the figures of docs/reliability.md.
    if not OUTCOMES:
        pytest.skip("the fuzz tests did not run in this session (deselected)")
    totals: Counter[str] = Counter()
    for counts in OUTCOMES.values():
        totals.update(counts)
    calls = sum(totals.values())
    assert calls >= len(OUTCOMES) and set(totals) <= {"result", "ScrewkitError", "mistyped"}
    with capsys.disabled():
        print(
            f"\nPython API fuzzer: {len(OUTCOMES)} callables, {calls} calls ({dict(totals)}), "
            f"slowest call {max(TIMES):.3f} s, total {sum(TIMES):.1f} s in the calls"
        )


# --- regressions: what the fuzzer found, each fixed at its source ----------------------------


@pytest.mark.parametrize("s", ["0.5", ["a", "b"], object(), [[0.1, 0.2], [0.3]], np.zeros((2, 2))])
@pytest.mark.parametrize("path", [PATH, trajectory.from_callable(lambda s: [s, s], lambda s: [1, 1], lambda s: [0, 0])])
def test_a_joint_path_refuses_path_parameters_that_are_not_numbers(path: trajectory.JointPath, s: Any) -> None:
    # Was numpy's ValueError "could not convert string to float" or float()'s TypeError.
    with pytest.raises(screwkit.ScrewkitError, match="^s: expected (real numbers|a number or an array)"):
        path(s)
    assert path(0.5).shape == (path.dof,) and path([0.0, 0.5, 1.0]).shape == (3, path.dof)


@pytest.mark.parametrize("argument", ["betas", "radii"])
@pytest.mark.parametrize("garbage", [lambda: 0.0, object()])
def test_omnidirectional_refuses_betas_or_radii_that_are_not_arrays(argument: str, garbage: object) -> None:
    # Was float()'s TypeError: the wrapper converted before the core's checks.
    args = {"positions": [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]], "betas": [0.0, 1.0, 2.0], "gammas": [0.0] * 3,
            "radii": 0.05}
    with pytest.raises(screwkit.ScrewkitError, match=f"^{argument}: expected an array of real numbers"):
        mobile.omnidirectional(**{**args, argument: garbage})
    # One radius for all the wheels is still spread over them.
    np.testing.assert_array_equal(mobile.omnidirectional(**args).H0,
                                  mobile.omnidirectional(**{**args, "radii": [0.05] * 3}).H0)


@pytest.mark.parametrize("function", ["DistanceToSO3", "TestIfSO3", "DistanceToSE3", "TestIfSE3"])
def test_the_book_distance_functions_refuse_a_stack_and_match_the_book_on_one_matrix(function: str) -> None:
    # A stack was numpy's "truth value of an array ... is ambiguous" (the book library's `if det > 0`
    # raises the same); one matrix at a time, as the book's functions take, and a ShapeError saying so.
    import modern_robotics as book

    n = 3 if "SO3" in function else 4
    for lead in [(2,), (1,), (3, 2)]:  # a stack of one is a stack too
        stack = rf"expected one {n}×{n} matrix, got a stack of shape \({', '.join(map(str, lead))}, {n}, {n}\)"
        with pytest.raises(screwkit.ShapeError, match=stack):
            getattr(mr, function)(np.broadcast_to(np.eye(n), (*lead, n, n)))
    rng = np.random.default_rng(22)
    for k in range(50):
        mat = rng.normal(size=(n, n))
        if k % 2:  # near the group, where the answer is not the book's 1e9
            mat = 1e-4 * mat + (so3.exp(rng.normal(size=3)) if n == 3 else se3.exp(rng.normal(size=6)))
        ours, theirs = getattr(mr, function)(mat), getattr(book, function)(mat)
        assert ours == pytest.approx(theirs, rel=1e-12, abs=1e-15), (k, ours, theirs)


@pytest.mark.parametrize("lead", [(1,), (2,)])
def test_the_book_projection_and_ik_refuse_a_stack_with_a_shape_error(lead: tuple[int, ...]) -> None:
    # Found by `make fuzz` (150 examples a callable): a stack of one raised IndexError or "not
    # enough values to unpack", of two numpy's "truth value ... ambiguous"; the book library has
    # no answer for them either (its functions take one matrix).
    shape = ", ".join(map(str, lead))
    with pytest.raises(screwkit.ShapeError, match=rf"^mat: expected shape \(3, 3\), got \({shape}, 3, 3\)"):
        mr.ProjectToSO3(np.broadcast_to(2.0 * np.eye(3), (*lead, 3, 3)))
    stack = np.broadcast_to(np.eye(4), (*lead, 4, 4))
    for ik in (mr.IKinBody, mr.IKinSpace):
        with pytest.raises(screwkit.ShapeError, match=rf"^M: expected shape \(4, 4\), got \({shape}, 4, 4\)"):
            ik(SCREWS, stack, T, [0.3, -0.2], 0.01, 0.001)
        with pytest.raises(screwkit.ShapeError, match=rf"^T: expected shape \(4, 4\), got \({shape}, 4, 4\)"):
            ik(SCREWS, T, stack, [0.3, -0.2], 0.01, 0.001)
    assert mr.ProjectToSO3(2.0 * np.eye(3)).tolist() == np.eye(3).tolist()
