"""``screwkit study``: the studies from the command line, as a Typer app (wired in as the ``study``
group of the ``screwkit`` command).

    screwkit study reach ur5 --voxel 0.05 --out reach.npz [--scheduler ADDRESS]
    screwkit study ik ur5 -n 100000 --out ik.npz

Each prints a summary (``--json``: one JSON object on stdout) and writes its result as ``.npz``
(read it back with ``ReachabilityMap.load`` / ``IkDataset.load``). Bad input is one line on stderr
and exit status 2. dask is imported only with ``--scheduler``.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Annotated, Any

import typer

app = typer.Typer(name="study", no_args_is_help=True, add_completion=False,
                  help="Large studies: reachability maps and IK data sets, here or on a Dask cluster.")

RobotArg = Annotated[str, typer.Argument(help="a built-in robot (ur5, panda, ...) or a URDF file")]
Tip = Annotated[str | None, typer.Option(help="the URDF link that is the tool (default: the last)")]
Out = Annotated[Path, typer.Option("--out", "-o", help="where to write the result (.npz)")]
Scheduler = Annotated[str | None, typer.Option(help="a Dask scheduler's address (tcp://host:8786); "
                                                    "without it the study runs on this machine")]
Seed = Annotated[int, typer.Option(help="the seed of every random draw")]
Chunk = Annotated[int | None, typer.Option("--chunk-size", help="items per Dask task (default: about a second)")]
Json = Annotated[bool, typer.Option("--json", help="print the summary as one JSON object")]
Progress = Annotated[bool | None, typer.Option("--progress/--no-progress", help="a progress bar (default: on a "
                                                                                 "terminal)")]


def _fail(message: str) -> typer.Exit:
    typer.echo(f"screwkit study: error: {message}", err=True)
    return typer.Exit(code=2)


def _robot(spec: str, tip: str | None) -> Any:
    from screwkit import Robot, robots

    if spec in robots.names():
        return robots.load(spec)
    if Path(spec).is_file():
        return Robot.from_urdf(spec, tip=tip)
    raise _fail(f"robot: {spec!r} is neither a built-in robot ({', '.join(robots.names())}) nor a URDF file")


def _report(summary: dict[str, Any], as_json: bool) -> None:
    if as_json:
        typer.echo(json.dumps(summary))
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(show_header=False, box=None)
    for key, value in summary.items():
        table.add_row(key.replace("_", " "), f"{value:,.4g}" if isinstance(value, float) else str(value))
    Console().print(table)


def _run(study: Any, out: Path, scheduler: str | None, as_json: bool, fill: Any) -> None:
    from screwkit import ScrewkitError

    t0 = time.perf_counter()
    try:
        result = study(scheduler)
        seconds = time.perf_counter() - t0
        result.save(out)
    except ScrewkitError as e:
        raise _fail(str(e)) from None
    except OSError as e:
        raise _fail(f"--out: cannot write {out}: {e.strerror or e}") from None
    summary = fill(result, seconds)
    summary["seconds"] = round(seconds, 3)
    summary["where"] = scheduler or "this machine"
    summary["out"] = str(out)
    _report(summary, as_json)


@app.command()
def reach(robot: RobotArg, out: Out = Path("reach.npz"),
          voxel: Annotated[float, typer.Option(help="the voxel's edge (m)")] = 0.05,
          orientations: Annotated[int, typer.Option(help="orientations sampled per voxel")] = 64,
          seed: Seed = 0, scheduler: Scheduler = None, chunk_size: Chunk = None, tip: Tip = None,
          as_json: Json = False, progress: Progress = None) -> None:
    """The reachability map of a robot.

    For every voxel of the reach sphere: the fraction of evenly spread orientations reached with
    the joints inside their limits, and the best manipulability there."""
    from screwkit import ScrewkitError, studies

    try:
        arm = _robot(robot, tip)
    except ScrewkitError as e:
        raise _fail(str(e)) from None

    def study(client: str | None) -> Any:
        return studies.reachability(arm, voxel=voxel, orientations=orientations, seed=seed, client=client,
                                    chunk_size=chunk_size, progress=progress)

    def fill(m: Any, seconds: float) -> dict[str, Any]:
        solves = len(m) * m.orientations
        return {"robot": m.robot_name, "method": m.method, "voxel_m": m.voxel, "voxels": len(m),
                "orientations": m.orientations, "reachable_voxels": int(m.reachable.sum()),
                "mean_score": float(m.score.mean()), "ik_targets": solves,
                "ik_targets_per_second": solves / max(seconds, 1e-9)}

    _run(study, out, scheduler, as_json, fill)


@app.command()
def ik(robot: RobotArg, n: Annotated[int, typer.Option("-n", help="how many configurations")] = 10_000,
       out: Out = Path("ik.npz"), seed: Seed = 0, scheduler: Scheduler = None, chunk_size: Chunk = None,
       tip: Tip = None, as_json: Json = False, progress: Progress = None) -> None:
    """An IK data set of a robot.

    n random configurations inside the joint limits, their poses, and the solutions Robot.ik finds
    for those poses from a seeded start."""
    from screwkit import ScrewkitError, studies

    try:
        arm = _robot(robot, tip)
    except ScrewkitError as e:
        raise _fail(str(e)) from None

    def study(client: str | None) -> Any:
        return studies.ik_dataset(arm, n, seed=seed, client=client, chunk_size=chunk_size, progress=progress)

    def fill(d: Any, seconds: float) -> dict[str, Any]:
        return {"robot": d.robot_name, "samples": len(d), "converged": int(d.converged.sum()),
                "converged_fraction": float(d.converged.mean()),
                "ik_solves_per_second": len(d) / max(seconds, 1e-9)}

    _run(study, out, scheduler, as_json, fill)
