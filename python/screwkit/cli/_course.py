"""``screwkit demo``, ``capstone`` and ``view``: the tour, the course's capstone, and the browser viewer."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import numpy as np
import typer

from screwkit.cli import _args
from screwkit.cli._args import CliError
from screwkit.cli._output import JsonOpt, Report, Text, emit, mode

PANEL = "Tour, capstone and viewer"


def demo(figures: Annotated[Path, typer.Option("--figures", help="the folder for the figures")]
         = Path("screwkit-demo")) -> None:
    """A short tour of what screwkit computes (Chapters 2 to 13), and its figures."""
    from screwkit.cli import _demo

    _demo.run(figures)


def capstone(
    csv: Annotated[Path, typer.Argument(metavar="OUT.csv", help="where to write the configurations (N rows of 13)",
                                        show_default=False)],
    trajectory: Annotated[Path | None, typer.Option("--trajectory", metavar="CSV", help="also write the reference "
                                                    "end-effector trajectory (N rows of 13)")] = None,
    errors: Annotated[Path | None, typer.Option("--errors", metavar="CSV", help="also write X_err (N − 1 rows of "
                                                                                 "6)")] = None,
    kp: Annotated[float, typer.Option("--kp", help="proportional gain")] = 2.0,
    ki: Annotated[float, typer.Option("--ki", help="integral gain")] = 0.0,
    as_json: JsonOpt = False,
) -> None:
    """The youBot pick and place of the course's capstone (MR Chapter 13), as its CSV files."""
    from screwkit.mobile import capstone as cap

    how = mode(as_json, False)
    result = cap.pick_and_place(Kp=kp, Ki=ki)
    for path, rows, name in ((csv, result.configs, "OUT.csv"), (trajectory, result.reference, "--trajectory"),
                             (errors, result.X_err, "--errors")):
        if path is not None:
            try:
                cap.write_csv(path, rows)
            except OSError as e:
                raise CliError(f"{name}: cannot write {path}: {e.strerror or e}") from e
    err = np.linalg.norm(result.X_err, axis=1)
    line = (f"wrote {len(result.configs)} configurations ({len(result.configs) * cap.TRAJECTORY_DT:.2f} s) "
            f"to {csv}; ‖X_err‖ first {err[0]:.3f}, last {err[-1]:.1e}")
    data = {"configurations": len(result.configs), "duration": len(result.configs) * cap.TRAJECTORY_DT,
            "out": str(csv), "trajectory": None if trajectory is None else str(trajectory),
            "errors": None if errors is None else str(errors), "x_err_first": float(err[0]),
            "x_err_last": float(err[-1])}
    emit(Report(data, [Text(line)]), how)


def view(
    robot: Annotated[str | None, typer.Argument(metavar="[ROBOT]", help="a built-in robot, a URDF file or an "
                                                "example-robot-data URDF's name; default ur5", show_default=False)]
    = None,
    capstone: Annotated[Path | None, typer.Option("--capstone", metavar="CSV", help="animate the youBot through "
                                                  "the capstone's CSV (rows of 13)")] = None,
    tip: Annotated[str | None, typer.Option("--tip", help="the URDF's tip link, if it has several leaves")] = None,
    frames: Annotated[bool, typer.Option("--frames", help="draw {s}, {b} and the link frames")] = False,
    speed: Annotated[float, typer.Option("--speed", help="playback speed (1: real time)")] = 1.0,
    once: Annotated[bool, typer.Option("--once", help="play once and exit (default: loop until Ctrl-C)")] = False,
    host: Annotated[str, typer.Option("--host", help="the address to serve on")] = "127.0.0.1",
    port: Annotated[int | None, typer.Option("--port", help="the port (default: a free one)")] = None,
) -> None:
    """The robot in your browser (needs screwkit\\[view]); Ctrl-C stops it."""
    import time

    from screwkit import robots

    motion: np.ndarray | None = None
    times: np.ndarray | None = None
    target: Any
    if capstone is not None:
        from screwkit.mobile import youbot
        from screwkit.mobile.capstone import TRAJECTORY_DT

        _, rows = _args.table_file(capstone, "--capstone")
        if rows.shape[1] not in (12, 13):
            raise CliError(f"--capstone: {capstone}: expected the capstone's rows of 13 (or 12) values, "
                           f"got {rows.shape[1]}")
        target, motion, times = youbot(), rows, np.arange(len(rows)) * TRAJECTORY_DT
    else:
        name = robot or _args.DEFAULT_ROBOT
        if name in robots.names():
            target = robots.load(name)
        else:
            found = {e.name: e.path for e in _args.examples() or []}
            path = found.get(name, Path(name))
            if not path.is_file():
                raise CliError(f"ROBOT: unknown robot or no such URDF file: {name} (`screwkit robots` lists them)")
            target = str(path)
    try:
        from screwkit import view as viewer
    except ImportError as e:
        raise CliError(f"view: needs the viewer's libraries (pip install screwkit[view]): {e}") from e
    with viewer.Viewer(target, host=host, port=port, tip=tip) as v:
        print(f"screwkit viewer at {v.url} (Ctrl-C to stop)", flush=True)
        if frames:
            v.show_frames()
        if motion is not None:
            v.show_path(motion[:: max(1, len(motion) // 400)])
        try:
            if motion is not None and times is not None:
                v.play(times, motion, speed=speed, loop=not once)
            while not once:
                time.sleep(0.5)
        except KeyboardInterrupt:
            pass


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel=PANEL)(demo)
    app.command(rich_help_panel=PANEL)(capstone)
    app.command(rich_help_panel=PANEL)(view)
