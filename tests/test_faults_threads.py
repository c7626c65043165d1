"""Under load: eight Python threads calling one Robot get the serial run's results bit for bit,
with no deadlock between the GIL and the Rust thread pool; robots and results pickle and copy."""

from __future__ import annotations

import copy
import pickle
import threading
from collections.abc import Callable
from typing import Any

import numpy as np
import screwkit
from screwkit import control, robots, trajectory

THREADS = 8
ROUNDS = 3


def _workload(r: screwkit.Robot) -> dict[str, Callable[[], Any]]:
    rng = np.random.default_rng(7)
    q1 = rng.uniform(-1, 1, 6)
    qs = rng.uniform(-1, 1, (3000, 6))  # above every threshold: GIL released, rayon threads
    targets = r.fk(rng.uniform(-1, 1, (96, 6)))
    path = trajectory.joint_line([0.0, -1.0, 1.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.5, 0.5, 0.5, 0.5])
    pid = control.PID(kp=50.0, ki=1.0, kd=10.0, q_d=np.full(6, 0.2), model=r)
    return {
        "fk": lambda: r.fk(q1),
        "fk batch": lambda: r.fk(qs),
        "jacobian batch": lambda: r.jacobian(qs, "body"),
        "ik": lambda: r.ik(targets[0]).q,
        "ik batch": lambda: r.ik(targets, restarts=2).q,
        "inverse_dynamics": lambda: r.inverse_dynamics(q1, q1, q1),
        "inverse_dynamics batch": lambda: r.inverse_dynamics(qs, qs, qs),
        "mass_matrix batch": lambda: r.mass_matrix(qs),
        "forward_dynamics": lambda: r.forward_dynamics(q1, q1, q1),
        "forward_dynamics batch": lambda: r.forward_dynamics(qs, qs, qs),
        "time_optimal": lambda: screwkit.time_optimal(r, path, grid=400).tau,
        "simulate": lambda: control.simulate(r, q1, np.zeros(6), pid, 1e-3, 2000).q,
    }


def test_eight_threads_on_one_robot_equal_the_serial_run_bit_for_bit() -> None:
    r = robots.load("ur5")
    work = _workload(r)
    serial = {name: f() for name, f in work.items()}
    results: list[dict[str, Any]] = [{} for _ in range(THREADS)]
    errors: list[BaseException] = []
    start = threading.Barrier(THREADS)

    def worker(k: int) -> None:
        try:
            start.wait()
            names = list(work)
            for rnd in range(ROUNDS):
                # each thread in its own order, so different methods overlap
                for name in names[k + rnd:] + names[:k + rnd]:
                    out = work[name]()
                    if name in results[k]:
                        assert np.array_equal(out, results[k][name])
                    results[k][name] = out
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not any(t.is_alive() for t in threads), "a thread hung (GIL/rayon deadlock?)"
    assert not errors, errors
    for k in range(THREADS):
        for name, expected in serial.items():
            got = results[k][name]
            assert got.shape == expected.shape, name
            assert np.array_equal(got, expected), f"thread {k}, {name}: differs from the serial run"
            assert got.tobytes() == expected.tobytes(), name  # bit for bit, signed zeros included


def test_robots_and_results_pickle_and_copy() -> None:
    r = robots.load("ur5")
    q = np.array([0.1, -0.7, 0.9, 0.2, -0.4, 0.3])
    for clone in (pickle.loads(pickle.dumps(r)), copy.copy(r), copy.deepcopy(r)):
        assert np.array_equal(clone.fk(q), r.fk(q))
        assert np.array_equal(clone.mass_matrix(q), r.mass_matrix(q))
    single = r.ik(r.fk(q))
    batch = r.ik(r.fk(np.stack([q, -q, 0.5 * q])))
    for res in (single, batch):
        for clone in (pickle.loads(pickle.dumps(res)), copy.copy(res), copy.deepcopy(res)):
            assert type(clone) is screwkit.IkResult
            for field in ("q", "converged", "iterations", "attempts", "error_omega", "error_v"):
                assert np.array_equal(getattr(clone, field), getattr(res, field)), field
            assert repr(clone) == repr(res)
            clone.check()
    sim = control.simulate(r, q, np.zeros(6), np.zeros(6), 1e-3, 50)
    again = pickle.loads(pickle.dumps(sim))
    assert np.array_equal(again.q, sim.q) and np.array_equal(copy.deepcopy(sim).tau, sim.tau)
    path = trajectory.joint_line(np.zeros(6), q)
    best = screwkit.time_optimal(r, path, grid=100)
    assert np.array_equal(pickle.loads(pickle.dumps(best)).tau, best.tau)
