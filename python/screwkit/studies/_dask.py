"""Running a study: on this machine, or on a Dask cluster in tasks of about a second each.

A study is a number of items (voxels, samples, parameter sets) and a function ``make_task(start,
stop)`` that returns a picklable callable computing the items [start, stop). The results of the
tasks come back in input order. Each task's answer depends only on its items, so the cut (the
chunk size, the number of workers, which worker reruns a lost task) never changes the result.

dask and distributed are imported here, inside the functions, and only when a client is given.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

from screwkit import _progress
from screwkit.studies._common import StudyError

#: The wall time a task should take on a worker (s): long enough that the scheduler's overhead per
#: task (about a millisecond) is noise, short enough that a lost worker costs little.
TASK_SECONDS = 1.0
#: How long to wait for a scheduler at an address, and for a cluster to have a worker (s).
CONNECT_TIMEOUT = 10.0
#: Tasks per worker at least, where the study is short enough to allow it, so all workers get work.
TASKS_PER_WORKER = 2
#: The probe tasks that are timed to size the others: how many, and items in each.
PROBES = 8
PROBE_ITEMS = 4
#: Show a progress bar (when stderr is a terminal) from this many items.
PROGRESS_MIN_ITEMS = 2_000

MakeTask = Callable[[int, int], Callable[[], Any]]


def _timed(task: Callable[[], Any]) -> tuple[Any, float]:
    t0 = time.perf_counter()
    out = task()
    return out, time.perf_counter() - t0


def connect(client: Any) -> tuple[Any, bool]:
    """(the Client, whether we opened it) for a Client, a scheduler address or None."""
    if client is None:
        return None, False
    try:
        from distributed import Client
    except ImportError as e:
        raise StudyError("client: a cluster needs dask and distributed: pip install screwkit[studies]") from e
    owned = False
    if isinstance(client, str):
        try:
            client = Client(client, timeout=f"{CONNECT_TIMEOUT}s")
        except (OSError, TimeoutError, ValueError) as e:
            raise StudyError(f"client: no Dask scheduler answers at {client!r} ({e})") from None
        owned = True
    elif not isinstance(client, Client):
        raise StudyError(f"client: expected a dask.distributed.Client, a scheduler address or None, "
                         f"got {type(client).__name__}")
    if client.status != "running":
        raise StudyError(f"client: the Dask client is {client.status}, not running (open a new one)")
    try:
        client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError) as e:
        if owned:
            client.close()
        raise StudyError(f"client: the cluster has no worker after {CONNECT_TIMEOUT:g} s ({e})") from None
    return client, owned


def check_pickles(obj: Any, what: str) -> None:
    """Raise StudyError if ``obj`` does not pickle the way Dask sends it (cloudpickle)."""
    import cloudpickle  # type: ignore[import-untyped]

    try:
        cloudpickle.dumps(obj)
    except Exception as e:  # pickling raises whatever the object's __reduce__ raises
        raise StudyError(f"{what} does not pickle, so it cannot travel to Dask workers: {type(e).__name__}: {e}") \
            from None


def run(make_task: MakeTask, n: int, *, client: Any, chunk_size: int | None, progress: bool | None, desc: str,
        what: str, local_chunk: int, unit: str = "item") -> list[Any]:
    """The tasks' results, in order, for the items [0, n). ``what`` names the payload in a pickling
    error. Without a client, the tasks run here one after the other, ``local_chunk`` items each (or
    ``chunk_size``)."""
    show = _progress.wanted(progress, n, PROGRESS_MIN_ITEMS)
    dask_client, owned = connect(client)
    if dask_client is None:
        step = chunk_size or local_chunk
        out = []
        with _progress.bar(show, n, desc, unit) as bar:
            for a in range(0, n, step):
                b = min(n, a + step)
                out.append(make_task(a, b)())
                bar.update(b - a)
        return out
    try:
        check_pickles(make_task(0, min(n, 1)), what)
        return _run_dask(dask_client, make_task, n, chunk_size, show, desc, unit)
    finally:
        if owned:
            dask_client.close()


def _run_dask(client: Any, make_task: MakeTask, n: int, chunk_size: int | None, show: bool, desc: str,
              unit: str) -> list[Any]:
    from distributed import as_completed

    results: dict[int, Any] = {}
    with _progress.bar(show, n, desc, unit) as bar:
        ranges = [(0, n)]
        if chunk_size is None:
            # Probe tasks of a few items each, spread over the range (the cost of an item varies
            # along it: in a reachability map, from a corner of the sphere that nothing reaches to
            # its dear middle), timed on the workers, size the others; their answers are kept.
            probes = _probe_ranges(n)
            futures = [client.submit(_timed, make_task(a, b), pure=False) for a, b in probes]
            seconds = 0.0
            for (a, b), (out, dt) in zip(probes, _gather(futures), strict=True):
                results[a] = out
                seconds += dt
                bar.update(b - a)
            ranges = [(b0, a1) for (_, b0), (a1, _) in zip([(0, 0), *probes], [*probes, (n, n)], strict=True)]
            probed = sum(b - a for a, b in probes)
            workers = max(1, len(client.scheduler_info().get("workers", {})))
            per_item = max(seconds, 1e-6) / probed
            spread = math.ceil(max(n - probed, 1) / (TASKS_PER_WORKER * workers))
            chunk_size = max(1, min(round(TASK_SECONDS / per_item), spread))
        bounds = [(a, min(hi, a + chunk_size)) for lo, hi in ranges for a in range(lo, hi, chunk_size)]
        futures = [client.submit(make_task(a, b), pure=False) for a, b in bounds]
        index = {f.key: i for i, f in enumerate(futures)}
        try:
            for future in as_completed(futures):
                i = index[future.key]
                results[bounds[i][0]] = _result(future)
                bar.update(bounds[i][1] - bounds[i][0])
                future.release()
        finally:
            client.cancel([f for f in futures if f.status == "pending"])
    return [results[a] for a in sorted(results)]


def _probe_ranges(n: int) -> list[tuple[int, int]]:
    """PROBES ranges of PROBE_ITEMS items at the middles of PROBES equal parts of [0, n) (fewer
    when n is small), in order and disjoint."""
    size = min(PROBE_ITEMS, max(1, n // PROBES))
    starts = sorted({min(n - size, (2 * k + 1) * n // (2 * PROBES) - size // 2) for k in range(PROBES)})
    out: list[tuple[int, int]] = []
    for a in starts:
        a = max(a, out[-1][1] if out else 0)
        if a < n:
            out.append((a, min(n, a + size)))
    return out


def _gather(futures: list[Any]) -> list[Any]:
    out = [_result(f) for f in futures]
    for f in futures:
        f.release()
    return out


def _result(future: Any) -> Any:
    from distributed import KilledWorker

    try:
        return future.result()
    except KilledWorker as e:
        raise StudyError(f"a study task failed on every worker it was given ({e})") from None
    except Exception as e:
        if type(e).__name__ in {"CancelledError", "FutureCancelledError"}:
            raise StudyError(f"the study was cancelled (the client or cluster closed?): {e}") from None
        raise
