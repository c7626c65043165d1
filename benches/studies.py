"""screwkit.studies: the UR5's reachability map (5 cm voxels, 64 orientations) on this machine and
on a Dask LocalCluster of one and of two worker processes, and a paper estimate of the same map at
1 cm on 100 workers from the measured per-task figures.

Each worker is one process with one thread (`threads_per_worker=1`) whose native batches run on
one core (`RAYON_NUM_THREADS=1`), so one worker to two is one core to two. The cluster's maps are
checked to equal the local one bit for bit before anything is reported. The one- and two-worker
clusters are timed in alternation, so both see the same load on a shared machine. The per-task figures come
from Dask's task stream: compute time as the worker measured it, and the overhead per task as
(workers × wall time − Σ compute) / tasks; bytes are those of the pickled task and its result.

Run with `make bench`, or `python benches/studies.py [--voxel 0.05] [--orientations 64]
[--fragment PATH] [--figures DIR]` (`--figures` writes the slices of the map, reach_ur5_slice_*.png).
"""

from __future__ import annotations

import argparse
import functools
import math
import os
import pickle
import sys
import time
from pathlib import Path

import numpy as np
from screwkit import robots, studies
from screwkit.studies import _dask, _reach

sys.path.insert(0, str(Path(__file__).resolve().parent))

PAPER_VOXEL = 0.01
PAPER_WORKERS = 100
SPEEDUP_GOAL = 1.7


def voxel_count(radius: float, voxel: float) -> int:
    """The voxel centres within `radius` of the centre, counted layer by layer (as voxel_centers keeps them)."""
    n = int(np.floor(radius / voxel))
    ticks = np.arange(-n, n + 1) * voxel
    yz = ticks[:, None] ** 2 + ticks[None, :] ** 2
    return int(sum(np.count_nonzero(x * x + yz <= radius * radius) for x in ticks))


def timed_run(client, ur5, voxel: float, orientations: int, reference) -> dict:
    """One study on `client`: wall time and the task stream's figures; the map must equal `reference`."""
    import cloudpickle
    from distributed import get_task_stream

    workers = len(client.scheduler_info()["workers"])
    cpu0 = client.run(time.process_time)
    with get_task_stream(client) as stream:
        t0 = time.perf_counter()
        m = studies.reachability(ur5, voxel=voxel, orientations=orientations, client=client, progress=False)
        wall = time.perf_counter() - t0
    cpu = sum(t - cpu0[w] for w, t in client.run(time.process_time).items())
    assert m == reference, f"the map on {workers} workers differs from the local one"
    computes = [sum(s["stop"] - s["start"] for s in r["startstops"] if s["action"] == "compute") for r in stream.data]
    tasks = len(computes)
    chunk = math.ceil((len(m) - _dask.PROBE_ITEMS) / max(tasks - 1, 1))
    rotations = _reach.orientation_set(orientations)
    task = functools.partial(_reach._chunk, ur5, m.centers[:chunk], rotations, m.method, m.seed, 0)
    empty = functools.partial(_reach._chunk, ur5, m.centers[:0], rotations, m.method, m.seed, 0)
    return {"workers": workers, "wall": wall, "cores": cpu / wall, "tasks": tasks, "chunk": chunk,
            "compute": float(sum(computes)),
            "task_median": float(np.median(computes)), "task_bytes": len(cloudpickle.dumps(task)),
            "result_bytes": len(pickle.dumps(task())), "fixed_bytes": len(cloudpickle.dumps(empty))}


def on_clusters(ur5, voxel: float, orientations: int, reference, rounds: int) -> tuple[list[dict], list[float]]:
    """The best run of each cluster (1 and 2 workers), timed in alternation `rounds` times so both see
    the same load, and the speed-up within each round."""
    from distributed import Client, LocalCluster

    kw = {"threads_per_worker": 1, "processes": True, "dashboard_address": ":0", "env": {"RAYON_NUM_THREADS": "1"}}
    with LocalCluster(n_workers=1, **kw) as c1, Client(c1) as one, LocalCluster(n_workers=2, **kw) as c2, \
            Client(c2) as two:
        for client, w in ((one, 1), (two, 2)):
            client.wait_for_workers(w, timeout=60)
            studies.reachability(ur5, voxel=0.5, orientations=2, client=client, progress=False)  # import screwkit
        best: dict[int, dict] = {}
        ratios = []
        for _ in range(rounds):
            pair = [timed_run(client, ur5, voxel, orientations, reference) for client in (one, two)]
            ratios.append(pair[0]["wall"] / pair[1]["wall"])
            for r in pair:
                if r["workers"] not in best or r["wall"] < best[r["workers"]]["wall"]:
                    best[r["workers"]] = r
    return [best[1], best[2]], ratios


def measure(voxel: float, orientations: int, figures: Path | None, rounds: int) -> dict:
    ur5 = robots.load("ur5")
    t0 = time.perf_counter()
    local = studies.reachability(ur5, voxel=voxel, orientations=orientations, progress=False)
    t_local = time.perf_counter() - t0
    if figures is not None:
        from screwkit import plot

        figures.mkdir(parents=True, exist_ok=True)
        for axis in ("y", "z"):
            plot.reachability_slice(local, axis).savefig(figures / f"reach_ur5_slice_{axis}.png", dpi=110)
    runs, ratios = on_clusters(ur5, voxel, orientations, local, rounds)
    return {"voxel": voxel, "orientations": orientations, "voxels": len(local), "reachable": int(local.reachable.sum()),
            "mean_score": float(local.score.mean()), "local": t_local, "runs": runs, "ratios": ratios,
            "load": os.getloadavg()[0], "radius": local.sphere_radius,
            "paper_voxels": voxel_count(local.sphere_radius, PAPER_VOXEL)}


def _bytes(n: float) -> str:
    for unit, size in (("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def render(f: dict) -> tuple[list[dict], list[dict]]:
    """The section and the goal, from the measured figures `f` (see `measure`)."""
    from report import goal, section

    targets = f["voxels"] * f["orientations"]
    one, two = f["runs"]
    ratios = f.get("ratios") or [one["wall"] / two["wall"]]
    speedup = float(np.median(ratios))
    lines = [
        f"The UR5's reachability map (`screwkit.studies.reachability`): {f['voxels']:,} voxels of "
        f"{f['voxel'] * 100:g} cm in its reach sphere (radius {f['radius']:.3f} m), {f['orientations']} "
        f"orientations each (a super-Fibonacci spiral), so {targets:,} IK targets, each solved in closed form "
        f"(`Robot.ik_all`: every solution, checked by FK, in the limits) with the best manipulability over the "
        f"solutions. {f['reachable']:,} voxels are reached, mean score {f['mean_score']:.3f}. Dask workers are "
        "processes of one thread on one core each (`RAYON_NUM_THREADS=1`); every cluster map equals the local "
        f"one bit for bit. The two clusters run in alternation ({len(ratios)} rounds; best time each); the "
        f"speed-up is the median of the per-round ratios ({', '.join(f'{r:.2f}x' for r in ratios)}; the ratio of "
        f"the best times is {one['wall'] / two['wall']:.2f}x). The machine's "
        f"load average when it ended: {f.get('load', float('nan')):.1f} on {os.cpu_count()} cores (the other "
        "engineers' builds and tests share it). *Cores the workers got* is the CPU time of the worker "
        "processes over the wall time: where two workers get less than two cores, the machine, not the "
        "scheduler, bounds the speed-up.",
        "",
        "| where | wall time | IK targets per second | tasks | median task | cores the workers got | "
        "speed-up over 1 worker |",
        "|---|---|---|---|---|---|---|",
        f"| this machine, no client (native batches) | {f['local']:.1f} s | {targets / f['local']:,.0f} | | | | |",
    ]
    for r in (one, two):
        lines.append(f"| LocalCluster, {r['workers']} worker{'s' * (r['workers'] > 1)} | {r['wall']:.1f} s | "
                     f"{targets / r['wall']:,.0f} | {r['tasks']} | {r['task_median']:.2f} s | "
                     f"{r['cores']:.2f} | "
                     f"{'' if r is one else f'{speedup:.2f}x'} |")
    per_voxel = two["compute"] / f["voxels"]
    overhead = max(two["workers"] * two["wall"] - two["compute"], 0.0) / two["tasks"]
    per_voxel_bytes = (two["task_bytes"] - two["fixed_bytes"] + two["result_bytes"]) / two["chunk"]
    paper_compute = f["paper_voxels"] * per_voxel
    paper_chunk = max(1, round(1.0 / per_voxel))
    paper_tasks = math.ceil(f["paper_voxels"] / paper_chunk)
    paper_bytes = paper_tasks * two["fixed_bytes"] + f["paper_voxels"] * per_voxel_bytes
    paper_wall = (paper_compute + paper_tasks * overhead) / PAPER_WORKERS
    lines += [
        "",
        f"**Paper estimate: the same map at {PAPER_VOXEL * 100:g} cm on {PAPER_WORKERS} workers**, from the "
        "two-worker run's per-task figures (not run):",
        "",
        "| quantity | estimate | from |",
        "|---|---|---|",
        f"| voxels | {f['paper_voxels']:,} | the sphere of radius {f['radius']:.3f} m at {PAPER_VOXEL * 100:g} cm "
        f"({f['paper_voxels'] * f['orientations']:,} IK targets) |",
        f"| compute | {paper_compute / 3600:.2f} core-hours | {per_voxel * 1e3:.3f} ms per voxel measured |",
        f"| tasks of about 1 s | {paper_tasks:,} of {paper_chunk:,} voxels | |",
        f"| overhead per task | {overhead * 1e3:.0f} ms against 1 s of compute ({overhead:.1%}) | "
        f"(2 × {two['wall']:.2f} s − {two['compute']:.2f} s) / {two['tasks']} tasks |",
        f"| bytes moved | {_bytes(paper_bytes)} | {_bytes(two['fixed_bytes'])} per task (the pickled robot and "
        f"rotations) + {per_voxel_bytes:.0f} B per voxel (its centre out, score and manipulability back) |",
        f"| wall time on {PAPER_WORKERS} workers | {paper_wall / 60:.1f} min | (compute + tasks × overhead) / "
        f"{PAPER_WORKERS} |",
    ]
    title = "Studies on Dask: the UR5's reachability map"
    measured = f"{speedup:.2f}x (best {one['wall']:.1f} s on 1 worker, {two['wall']:.1f} s on 2)"
    return [section("studies", title, lines)], [
        goal("studies", f"reachability map, 1 to 2 Dask workers: at least {SPEEDUP_GOAL}x faster", measured,
             speedup >= SPEEDUP_GOAL)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--voxel", type=float, default=0.05, help="voxel edge (m), default 0.05")
    parser.add_argument("--orientations", type=int, default=64, help="orientations per voxel, default 64")
    parser.add_argument("--fragment", metavar="PATH", help="also write the section as JSON for benches/report.py")
    parser.add_argument("--figures", type=Path, help="write the map's slices (reach_ur5_slice_*.png) there")
    parser.add_argument("--rounds", type=int, default=3, help="alternating rounds of 1 and 2 workers (default 3)")
    args = parser.parse_args()
    figures = measure(args.voxel, args.orientations, args.figures, args.rounds)
    sections, goals = render(figures)
    print(f"\n### {sections[0]['title']}\n\n{sections[0]['body']}\n")
    for g in goals:
        print(f"goal: {g['goal']}: {g['measured']} ({'met' if g['met'] else 'missed'})")
    if args.fragment:
        from report import version, write_fragment

        write_fragment(args.fragment, "benches/studies.py", sections, goals,
                       {"dask": version("dask"), "distributed": version("distributed")},
                       quick=args.voxel > 0.05 or args.orientations < 64)


if __name__ == "__main__":
    main()
