"""Every Robot method gives the same answer whatever form its arguments come in, and `out=`.

A user passes joint vectors as float64 arrays, lists, tuples, float32 arrays, strided views and
numpy scalars, leaves optional arguments out or gives them, and batches in C or Fortran order. The
bindings read some of these forms straight onto the stack and convert the others through numpy;
here each form is checked against the plain float64 call bit for bit (float32 against the same
values widened to float64), each batch against its rows' single calls, and `out=` against a fresh
result.
"""

from __future__ import annotations

import numpy as np
import pytest
import screwkit
from helpers import urdf_path
from screwkit import Robot

G = np.array([0.1, -0.2, -9.7])


class Sub(np.ndarray):
    """An ndarray subclass, as np.memmap and others are."""

F_TIP = np.array([0.3, -0.5, 0.2, 4.0, -1.0, 2.5])


def robots() -> list[Robot]:
    return [
        screwkit.robots.load("ur5"),
        Robot.from_urdf(str(urdf_path("panda_description/urdf/panda.urdf")), tip="panda_link8"),
    ]


# name -> (the per-row arguments it takes, given as joint vectors; the optional keyword arguments given)
METHODS = {
    "fk": (1, {}),
    "fk body": (1, {"frame": "body"}),
    "link_poses": (1, {}),
    "jacobian": (1, {}),
    "jacobian body": (1, {"frame": "body"}),
    "inverse_dynamics": (3, {}),
    "inverse_dynamics gravity": (3, {"gravity": G}),
    "inverse_dynamics f_tip": (3, {"f_tip": F_TIP}),
    "inverse_dynamics both": (3, {"gravity": G, "f_tip": F_TIP}),
    "mass_matrix": (1, {}),
    "velocity_forces": (2, {}),
    "gravity_forces": (1, {}),
    "gravity_forces gravity": (1, {"gravity": G}),
    "end_effector_forces": (1, {"f_tip": F_TIP}),
    "coriolis_matrix": (2, {}),
    "forward_dynamics": (3, {}),
    "forward_dynamics gravity": (3, {"gravity": G}),
    "forward_dynamics f_tip": (3, {"f_tip": F_TIP}),
    "kinetic_energy": (2, {}),
    "potential_energy": (1, {}),
    "potential_energy gravity": (1, {"gravity": G}),
}


def call(robot: Robot, key: str, rows: list, **extra) -> object:
    name = key.split()[0]
    count, kwargs = METHODS[key]
    return getattr(robot, name)(*rows[:count], **kwargs, **extra)


def state(robot: Robot, count: int | None = None, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    shape = (robot.dof,) if count is None else (count, robot.dof)
    return [rng.uniform(-1.5, 1.5, size=shape) for _ in range(3)]


def same(a: object, b: object) -> bool:
    if isinstance(a, float) != isinstance(b, float):
        return False
    a, b = np.atleast_1d(a), np.atleast_1d(b)
    return a.dtype == b.dtype and a.shape == b.shape and bool(np.all(a.view(np.uint64) == b.view(np.uint64)))


@pytest.mark.parametrize("key", METHODS)
def test_every_argument_form_gives_the_float64_answer_bit_for_bit(key: str) -> None:
    for robot in robots():
        rows = state(robot)
        expected = call(robot, key, rows)
        forms = {
            "list": [r.tolist() for r in rows],
            "tuple": [tuple(r.tolist()) for r in rows],
            "numpy scalars": [list(r) for r in rows],
            "column of a C array (strided)": [np.stack(rows, axis=1)[:, k] for k in range(3)],
            "row of a Fortran array (strided)": [np.asfortranarray(np.stack(rows))[k] for k in range(3)],
            "every other entry": [np.repeat(r, 2)[::2] for r in rows],
            "read-only": [np.frombuffer(r.tobytes()) for r in rows],
            "reversed view": [r[::-1].copy()[::-1] for r in rows],
            "big-endian": [r.astype(">f8") for r in rows],
            "unaligned": [np.frombuffer(b"\0" + r.tobytes(), dtype=np.float64, offset=1) for r in rows],
            "ndarray subclass": [r.view(Sub) for r in rows],
        }
        for form, given in forms.items():
            assert same(call(robot, key, given), expected), (robot.name, key, form)
        # float32 in: the float32 values, widened exactly
        low = [r.astype(np.float32) for r in rows]
        assert same(call(robot, key, low), call(robot, key, [x.astype(np.float64) for x in low])), (robot.name, key)
        # ints, and a list holding a mix of ints and floats
        ints = [np.array([1, -1, 0, 2, 0, 1, -2][: robot.dof]) for _ in range(3)]
        assert same(call(robot, key, [x.tolist() for x in ints]), call(robot, key, [x.astype(float) for x in ints]))
        # integer arrays, contiguous or strided, widened exactly
        for kind in (np.int64, np.int32):
            given = [x.astype(kind) for x in ints]
            assert same(call(robot, key, given), call(robot, key, [x.astype(float) for x in ints])), (key, kind)
            given = [np.repeat(x.astype(kind), 2)[::2] for x in ints]
            assert same(call(robot, key, given), call(robot, key, [x.astype(float) for x in ints])), (key, kind)


@pytest.mark.parametrize("key", METHODS)
def test_a_batch_in_any_order_is_its_rows_single_calls_bit_for_bit(key: str) -> None:
    for robot in robots():
        for count in (3, 700):  # below and above the size where batches run on the lanes and threads
            rows = state(robot, count, seed=count)
            batch = call(robot, key, rows)
            for form, given in {
                "C": rows,
                "Fortran": [np.asfortranarray(r) for r in rows],
                "float32 widened": [r.astype(np.float32).astype(np.float64) for r in rows],
            }.items():
                result = call(robot, key, given)
                for k in (0, 1, count - 1):
                    one = call(robot, key, [r[k] for r in given])
                    assert same(np.asarray(result)[k], one), (robot.name, key, form, count, k)
                if form == "C":
                    assert same(result, batch)


@pytest.mark.parametrize("key", METHODS)
def test_a_batch_in_any_layout_or_float32_equals_its_c_order_float64_copy(key: str) -> None:
    for robot in robots():
        rows = state(robot, 700, seed=7)
        stacked = np.stack(rows, axis=2)
        for form, given in {
            "Fortran": [np.asfortranarray(r) for r in rows],
            "every other row": [np.repeat(r, 2, axis=0)[::2] for r in rows],
            "reversed rows": [r[::-1] for r in rows],
            "reversed columns": [r[:, ::-1] for r in rows],
            "a slice of a stacked array": [stacked[..., k] for k in range(3)],
            "one row broadcast": [np.broadcast_to(r[0], r.shape) for r in rows],
            "3-D": [r.reshape(7, 100, -1) for r in rows],
            "3-D Fortran": [np.asfortranarray(r.reshape(7, 100, -1)) for r in rows],
            "float32": [r.astype(np.float32) for r in rows],
            "float32 Fortran": [np.asfortranarray(r.astype(np.float32)) for r in rows],
            "float32 every other row": [np.repeat(r.astype(np.float32), 2, axis=0)[::2] for r in rows],
            "int64": [np.round(4 * r).astype(np.int64) for r in rows],
            "int32 Fortran": [np.asfortranarray(np.round(4 * r).astype(np.int32)) for r in rows],
            "int64 every other row": [np.repeat(np.round(4 * r).astype(np.int64), 2, axis=0)[::2] for r in rows],
            "list of lists": [r.tolist() for r in rows],
            "tuple of tuples": [tuple(map(tuple, r.tolist())) for r in rows],
            "list of arrays": [list(r) for r in rows],
            "list of float32 arrays": [list(r.astype(np.float32)) for r in rows],
            "list of lists of ints": [np.round(4 * r).astype(int).tolist() for r in rows],
            "list of lists and arrays": [[x.tolist() if k % 2 else x for k, x in enumerate(r)] for r in rows],
        }.items():
            expected = call(robot, key, [np.array(g, dtype=np.float64, order="C") for g in given])
            assert same(call(robot, key, given), expected), (robot.name, key, form)


@pytest.mark.parametrize(
    "key", [k for k in METHODS if not k.startswith(("kinetic_energy", "potential_energy"))]
)
def test_out_is_written_and_returned(key: str) -> None:
    robot = screwkit.robots.load("ur5")
    for count in (None, 5, 600):
        rows = state(robot, count, seed=3)
        expected = np.asarray(call(robot, key, rows))
        out = np.full(expected.shape, np.nan)
        got = call(robot, key, rows, out=out)
        assert got is out
        assert same(out, expected), (key, count)
        # again into the same memory: nothing of the last call is left
        rows2 = state(robot, count, seed=4)
        call(robot, key, rows2, out=out)
        assert same(out, call(robot, key, rows2)), (key, count)


def test_a_wrong_out_is_refused_with_what_was_expected() -> None:
    robot = screwkit.robots.load("ur5")
    q = np.zeros((4, 6))
    for bad, why in [
        (np.zeros((4, 5)), "got shape [4, 5]"),
        (np.zeros((4, 6), dtype=np.float32), "got a float32 array of shape [4, 6]"),
        (np.zeros((6, 4)).T, "got shape [4, 6], not C-contiguous"),
        (np.zeros(24), "got shape [24]"),
        ([[0.0] * 6] * 4, "got a list"),
    ]:
        with pytest.raises(screwkit.ShapeError, match=r"out: expected shape \[4, 6\] \(a C-contiguous") as e:
            robot.gravity_forces(q, out=bad)
        assert why in str(e.value), str(e.value)
    frozen = np.zeros((4, 6))
    frozen.flags.writeable = False
    with pytest.raises(screwkit.ShapeError, match="cannot be written"):
        robot.gravity_forces(q, out=frozen)
    # a bad input is still reported as that input (the kernels check every row before writing)
    out = np.full((4, 6), 7.0)
    q[2, 1] = np.nan
    with pytest.raises(screwkit.ScrewkitError, match="q"):
        robot.gravity_forces(q, out=out)
    assert np.all(out == 7.0)


def test_the_parts_of_the_dynamics_are_the_inverse_dynamics_with_the_rest_zero() -> None:
    for robot in robots():
        q, dq, ddq = state(robot, 50, seed=9)
        zero = np.zeros_like(q)
        # Equal in value (the parts without θ̇ leave out terms that are exact zeros, so at most the
        # sign of a zero differs), as single calls and as batches.
        for k in (slice(None), 0):
            assert np.array_equal(robot.gravity_forces(q[k], gravity=G),
                                  robot.inverse_dynamics(q[k], zero[k], zero[k], gravity=G))
            assert same(robot.velocity_forces(q[k], dq[k]),
                        robot.inverse_dynamics(q[k], dq[k], zero[k], gravity=np.zeros(3)))
            assert np.array_equal(robot.end_effector_forces(q[k], F_TIP),
                                  robot.inverse_dynamics(q[k], zero[k], zero[k], gravity=np.zeros(3), f_tip=F_TIP))
        m = robot.mass_matrix(q)
        ke = 0.5 * np.einsum("ki,kij,kj->k", dq, m, dq)
        np.testing.assert_allclose(robot.kinetic_energy(q, dq), ke, rtol=1e-12)
        c = robot.coriolis_matrix(q, dq)
        np.testing.assert_allclose(np.einsum("kij,kj->ki", c, dq), robot.velocity_forces(q, dq), rtol=1e-10,
                                   atol=1e-12)


def test_a_list_that_is_not_numbers_still_gets_the_general_message() -> None:
    robot = screwkit.robots.load("ur5")
    with pytest.raises(screwkit.ScrewkitError, match="q"):
        robot.gravity_forces(["a"] * 6)
    with pytest.raises(screwkit.ShapeError, match="q"):
        robot.gravity_forces([0.0] * 5)
    with pytest.raises(screwkit.ScrewkitError, match="complex"):
        robot.gravity_forces(np.zeros(6, dtype=complex))
    # a bool list goes through numpy's conversion, as before
    assert same(robot.gravity_forces([True, False] * 3), robot.gravity_forces([1.0, 0.0] * 3))
    # an int too large for a float is refused, as numpy's conversion refuses it
    with pytest.raises(screwkit.ScrewkitError, match="too large"):
        robot.gravity_forces([10**400] + [0.0] * 5)


def test_lists_of_every_kind_of_number_read_as_numpy_converts_them() -> None:
    class Float(float):
        pass

    class List(list):
        pass

    robot = screwkit.robots.load("ur5")
    q = [0.5, -1.25, 2.0**60, 3, -(2**53) - 1, 1e-300]
    expected = robot.inverse_dynamics(np.array(q, dtype=float), np.array(q[::-1], dtype=float), np.ones(6),
                                      gravity=G)
    for given in (q, tuple(q), List(q), [Float(x) for x in q], [np.float64(x) for x in q]):
        got = robot.inverse_dynamics(given, list(reversed(q)), (1, 1, 1, 1, 1, 1), gravity=G.tolist())
        assert same(got, expected), type(given)


def test_the_native_timer_measures_the_core_inside_one_call_and_leaves_calls_alone() -> None:
    from screwkit._core import _native_ns

    robot = screwkit.robots.load("ur5")
    q, dq, ddq = state(robot)
    ns = _native_ns(robot.inverse_dynamics, q, dq, ddq, repeat=200, gravity=G)
    assert np.isfinite(ns) and 0 < ns < 1e6
    # a batch has no single-call row: nothing timed; and the next calls are not repeated
    assert np.isnan(_native_ns(lambda: robot.inverse_dynamics(*state(robot, 10)), repeat=50))
    assert same(robot.inverse_dynamics(q, dq, ddq, gravity=G), robot.inverse_dynamics(q, dq, ddq, gravity=G))
    with pytest.raises(screwkit.ShapeError):
        _native_ns(robot.fk, np.zeros(5), repeat=10)
    assert np.isnan(_native_ns(lambda: None))


def test_the_in_call_timer_times_each_calls_core_and_leaves_later_calls_alone() -> None:
    from screwkit._core import _in_call_ns

    robot = screwkit.robots.load("ur5")
    q, dq, ddq = state(robot)
    results = []
    ns = _in_call_ns(lambda: results.append(robot.inverse_dynamics(q, dq, ddq, gravity=G)), calls=300)
    assert np.isfinite(ns) and 0 < ns < 1e6
    # every call computed its result as usual
    assert len(results) == 300 and all(same(r, results[0]) for r in results)
    assert np.isnan(_in_call_ns(lambda: robot.inverse_dynamics(*state(robot, 10)), calls=5))  # a batch: no row
    assert np.isnan(_in_call_ns(lambda: None, calls=5))
    # an error stops the calls and reaches the caller; the timer is off afterwards
    calls = []

    def bad() -> None:
        calls.append(1)
        robot.fk(np.zeros(5))

    with pytest.raises(screwkit.ShapeError):
        _in_call_ns(bad, calls=10)
    assert len(calls) == 1
    assert np.isnan(_in_call_ns(lambda: None, calls=1))
    assert same(robot.inverse_dynamics(q, dq, ddq, gravity=G), results[0])
