"""A robot refills a result array it returned before only once nothing else can see it.

Single calls return arrays from a short list the robot keeps: an array whose only reference is
that list's is filled again instead of making a new one (numpy's allocation is a fifth of a small
robot's inverse dynamics). Here: results the caller keeps, views, buffers and weak references of
them are never written again; a dropped result is reused (the saving is real) but only while it
is exactly as it was made; and every result is the reference value whatever was reused.
"""

from __future__ import annotations

import threading
import weakref

import numpy as np
import pytest
import screwkit

R = screwkit.robots.load("ur5")
N = R.dof
RNG = np.random.default_rng(7)
STATES = [RNG.normal(size=(3, N)) for _ in range(40)]
G = [0.0, 0.0, -9.0]

# Methods of every result shape a single call makes: (4, 4), (6, n), (n, n), (n,), a pair, three.
CALLS = {
    "fk": lambda r, q, dq, ddq: r.fk(q),
    "jacobian": lambda r, q, dq, ddq: r.jacobian(q, frame="body"),
    "mass_matrix": lambda r, q, dq, ddq: r.mass_matrix(q),
    "inverse_dynamics": lambda r, q, dq, ddq: r.inverse_dynamics(q, dq, ddq, gravity=[0, 0, -9.7]),
    "forward_dynamics": lambda r, q, dq, ddq: r.forward_dynamics(q, dq, ddq),
    "fk_derivatives": lambda r, q, dq, ddq: r.fk_derivatives(q),
    "inverse_dynamics_derivatives": lambda r, q, dq, ddq: r.inverse_dynamics_derivatives(q, dq, ddq),
    "forward_dynamics_derivatives": lambda r, q, dq, ddq: r.forward_dynamics_derivatives(q, dq, ddq, gravity=G),
}


def reference(name: str, state: np.ndarray) -> object:
    """The same call on a batch of one row (a path that never reuses a result), its row taken."""
    q, dq, ddq = (x[None] for x in state)
    got = CALLS[name](R, q, dq, ddq)
    return tuple(x[0] for x in got) if isinstance(got, tuple) else got[0]


def arrays(x: object) -> list[np.ndarray]:
    return list(x) if isinstance(x, tuple) else [x]  # type: ignore[arg-type]


def test_kept_results_are_never_written_again_and_every_result_is_right() -> None:
    kept = []
    for k, state in enumerate(STATES):
        for name in CALLS:
            got = CALLS[name](R, *state)
            kept.append((name, k, got, [a.copy() for a in arrays(got)]))
            if k % 3 == 0:
                del got  # some results dropped straight away, free for reuse
                kept.pop()
    for name, k, got, copies in kept:
        for a, c, ref in zip(arrays(got), copies, arrays(reference(name, STATES[k])), strict=True):
            assert np.array_equal(a, c), (name, k)
            assert np.array_equal(a, ref), (name, k)


def test_a_dropped_result_is_refilled_rather_than_made_again() -> None:
    for name in CALLS:
        robot = screwkit.robots.load("ur5")  # a list of kept results of this method's alone
        first = CALLS[name](robot, *STATES[0])
        ids = {id(a) for a in arrays(first)}
        del first
        again = CALLS[name](robot, *STATES[1])
        assert {id(a) for a in arrays(again)} == ids, name
        for a, ref in zip(arrays(again), arrays(reference(name, STATES[1])), strict=True):
            assert np.array_equal(a, ref)
            assert a.flags.writeable and a.flags.c_contiguous and a.flags.owndata


def as_made(a: np.ndarray, shape: tuple[int, ...]) -> None:
    assert a.shape == shape and a.dtype == np.float64
    assert a.flags.writeable and a.flags.c_contiguous and a.flags.owndata and a.base is None


@pytest.mark.parametrize(
    "change",
    ["reshaped in place", "dtype changed in place", "made read-only", "byte order swapped", "resized"],
)
def test_a_dropped_result_that_was_changed_is_not_reused(change: str) -> None:
    idyn = CALLS["inverse_dynamics"]
    a = idyn(R, *STATES[2])
    old = id(a)
    if change == "reshaped in place":
        a.shape = (2, 3)
    elif change == "dtype changed in place":
        a.dtype = np.int64
    elif change == "made read-only":
        a.setflags(write=False)
    elif change == "byte order swapped":
        a.dtype = a.dtype.newbyteorder()
    else:
        a.resize(12, refcheck=False)
    del a
    b = idyn(R, *STATES[3])
    assert id(b) != old
    as_made(b, (N,))
    assert np.array_equal(b, reference("inverse_dynamics", STATES[3]))


@pytest.mark.parametrize("hold", ["weak reference", "view", "memoryview", "list"])
def test_what_still_sees_a_result_keeps_it_from_reuse(hold: str) -> None:
    robot = screwkit.robots.load("ur5")  # its own list of results, so this one is first in it
    a = robot.fk(STATES[4][0])
    want = a.copy()
    held: object
    if hold == "weak reference":
        held = weakref.ref(a)
    elif hold == "view":
        held = a[1:, :2]
    elif hold == "memoryview":
        held = memoryview(a)
    else:
        held = [a]
    del a
    for state in STATES[5:25]:
        robot.fk(state[0])
    seen = {
        "weak reference": lambda: held(),  # type: ignore[operator]
        "view": lambda: held,
        "memoryview": lambda: np.asarray(held),
        "list": lambda: held[0],  # type: ignore[index]
    }[hold]()
    expected = want[1:, :2] if hold == "view" else want
    assert np.array_equal(seen, expected)


def test_threads_sharing_a_robot_get_their_own_results() -> None:
    failures: list[str] = []

    def work(offset: int) -> None:
        kept = []
        for k in range(200):
            state = STATES[(k + offset) % len(STATES)]
            got = R.forward_dynamics(*state)
            kept.append((got, state))
            if k % 2:
                kept.pop()
        for got, state in kept:
            if not np.array_equal(got, reference("forward_dynamics", state)):
                failures.append(f"thread {offset}")

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert failures == []
