"""screwkit.studies on a real Dask cluster: a `distributed.LocalCluster` of two worker processes
(no mock scheduler), started once for the module. Every study there equals the local run with the
same seed bit for bit, whatever the chunk size; a worker killed in the middle loses nothing; bad
clients and unpicklable work give one clear StudyError, and nothing hangs."""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest
import screwkit

# Imported plainly: a missing dask or distributed fails the module, it never skips it.
from distributed import Client, LocalCluster
from screwkit import robots, studies
from screwkit.studies import StudyError, _dask


@pytest.fixture(scope="module")
def cluster():
    # RAYON_NUM_THREADS=1: each worker process computes on one core, as threads_per_worker says.
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      env={"RAYON_NUM_THREADS": "1"}) as c:
        yield c


@pytest.fixture(scope="module")
def client(cluster):
    with Client(cluster) as cl:
        cl.wait_for_workers(2, timeout=60)
        yield cl


@pytest.fixture(scope="module")
def ur5():
    return robots.load("ur5")


@pytest.fixture(scope="module")
def local_map(ur5):
    return studies.reachability(ur5, voxel=0.2, orientations=12, progress=False)


def test_reachability_on_the_cluster_equals_the_local_run_bit_for_bit(client, ur5, local_map):
    for chunk in (None, 37):
        remote = studies.reachability(ur5, voxel=0.2, orientations=12, client=client, chunk_size=chunk,
                                      progress=False)
        assert remote == local_map, chunk
        assert remote.score.tobytes() == local_map.score.tobytes()
        assert remote.manipulability.tobytes() == local_map.manipulability.tobytes()
    print(f"\nreachability on 2 workers: {len(local_map)} voxels, equal to the local map bit for bit")


def test_a_scheduler_address_works_as_a_client(cluster, ur5, local_map):
    remote = studies.reachability(ur5, voxel=0.2, orientations=12, client=cluster.scheduler_address, progress=False)
    assert remote == local_map


def test_numerical_reachability_and_the_ik_dataset_equal_their_local_runs(client):
    panda = robots.load("panda")
    here = studies.reachability(panda, voxel=0.35, orientations=4, seed=3, progress=False)
    there = studies.reachability(panda, voxel=0.35, orientations=4, seed=3, client=client, chunk_size=9,
                                 progress=False)
    assert here.method == "numerical" and here == there
    data = studies.ik_dataset(panda, 300, seed=5, progress=False)
    for chunk in (None, 41):
        assert studies.ik_dataset(panda, 300, seed=5, client=client, chunk_size=chunk, progress=False) == data
    assert data.converged.mean() > 0.9


def _perturbed_gravity_torque(scale: float) -> np.ndarray:
    ur5 = robots.load("ur5")
    return ur5.gravity_forces([0.0, -1.0, 1.0, 0.0, 0.5, 0.0], [0.0, 0.0, -9.81 * scale])


def test_sweep_returns_in_input_order_and_matches_the_local_run(client):
    scales = list(np.linspace(0.9, 1.1, 23))
    here = studies.sweep(_perturbed_gravity_torque, scales)
    there = studies.sweep(_perturbed_gravity_torque, scales, client=client, chunk_size=4)
    assert len(there) == 23 and all(np.array_equal(a, b) for a, b in zip(here, there, strict=True))
    offset = 7
    assert studies.sweep(lambda x: x + offset, range(50), client=client) == list(range(7, 57))  # closures travel
    assert studies.sweep(abs, [], client=client) == []


def test_an_exception_in_the_function_comes_back_as_itself(client):
    def fail(x):
        if x == 3:
            raise ArithmeticError("three")
        return x

    with pytest.raises(ArithmeticError, match="three"):
        studies.sweep(fail, range(6), client=client, chunk_size=1)


def test_a_killed_worker_loses_nothing(client, ur5, local_map):
    # Many small tasks, slowed down so the study is still running when a worker process dies; the
    # nanny restarts the worker, Dask reruns the lost tasks, and the map is the same.
    pids = client.run(os.getpid)
    assert len(pids) == 2
    outcome: dict[str, object] = {}

    def study() -> None:
        try:
            outcome["map"] = studies.reachability(ur5, voxel=0.2, orientations=12, client=client, chunk_size=3,
                                                  progress=False)
        except Exception as e:  # reported below
            outcome["error"] = e

    thread = threading.Thread(target=study)
    thread.start()
    deadline = time.monotonic() + 60
    victim = None
    while time.monotonic() < deadline and victim is None:
        busy = {w: tasks for w, tasks in client.processing().items() if tasks}
        if busy:
            victim = next(iter(busy))
        else:
            time.sleep(0.01)
    assert victim is not None, "no task ever ran"
    os.kill(pids[victim], signal.SIGKILL)
    killed_at = time.monotonic()
    assert thread.is_alive(), "the study ended before the worker was killed: nothing was tested"
    thread.join(timeout=120)
    assert not thread.is_alive(), "the study hung after a worker died"
    assert "error" not in outcome, outcome.get("error")
    assert outcome["map"] == local_map
    client.wait_for_workers(2, timeout=60)
    new_pids = client.run(os.getpid)
    assert pids[victim] not in new_pids.values()
    print(f"\nkilled worker {victim} (pid {pids[victim]}); the study finished {time.monotonic() - killed_at:.2f} s "
          f"later, equal to the local map; workers now {sorted(new_pids.values())}")


def test_bad_clients_and_unpicklable_work_are_clear_errors(client, ur5, monkeypatch):
    closed = Client(client.scheduler.address)
    closed.close()
    t0 = time.monotonic()
    with pytest.raises(StudyError, match="closed"):
        studies.reachability(ur5, voxel=0.3, client=closed)
    with pytest.raises(StudyError, match="closed"):
        studies.sweep(abs, [1], client=closed)
    monkeypatch.setattr(_dask, "CONNECT_TIMEOUT", 1.0)
    with pytest.raises(StudyError, match="no Dask scheduler"):
        studies.ik_dataset(ur5, 10, client="tcp://127.0.0.1:9")
    with LocalCluster(n_workers=0, processes=False, dashboard_address=":0") as empty, Client(empty) as idle:
        with pytest.raises(StudyError, match="no worker"):
            studies.sweep(abs, [1, 2], client=idle)
    with pytest.raises(StudyError, match="expected a dask.distributed.Client"):
        studies.ik_dataset(ur5, 10, client=42)
    lock = threading.Lock()

    class Arm:  # a robot with a lock: it does not pickle
        def __init__(self):
            self.robot, self.lock = ur5, lock

    arm = Arm()
    with pytest.raises(StudyError, match="does not pickle"):
        studies.sweep(lambda q: arm.robot.fk(q), [np.zeros(6)], client=client)
    with pytest.raises(StudyError, match=r"items\[1\] does not pickle"):
        studies.sweep(abs, [1, lock], client=client)
    with pytest.raises(StudyError, match="expected a screwkit.Robot"):
        studies.reachability(arm, client=client)
    assert isinstance(StudyError("x"), screwkit.ScrewkitError)
    assert time.monotonic() - t0 < 30


def test_the_command_line_runs_a_study_on_the_scheduler(cluster, ur5, local_map, tmp_path):
    import json

    from screwkit.studies import ReachabilityMap
    from screwkit.studies._cli import app
    from typer.testing import CliRunner

    out = tmp_path / "reach.npz"
    res = CliRunner().invoke(app, ["reach", "ur5", "--voxel", "0.2", "--orientations", "12", "--out", str(out),
                                   "--scheduler", cluster.scheduler_address, "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["where"] == cluster.scheduler_address
    assert ReachabilityMap.load(out) == local_map


def test_the_docs_page_examples_run(tmp_path, monkeypatch):
    # docs/studies.md: here, on a LocalCluster of its own, and the slice figure.
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "studies.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 3
    monkeypatch.chdir(tmp_path)
    for code in blocks:
        exec(compile(code, "docs/studies.md", "exec"), {"__name__": "docs_studies"})
    assert (tmp_path / "reach.npz").exists() and (tmp_path / "reach_slice.png").stat().st_size > 10_000
