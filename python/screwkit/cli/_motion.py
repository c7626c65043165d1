"""``screwkit traj`` and ``plot``: Chapter 9's time-optimal motion, and figures of the CSV files."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import typer

from screwkit.cli import _args
from screwkit.cli._args import BaseOpt, CliError, RobotArg, TipOpt
from screwkit.cli._output import Block, CsvOpt, JsonOpt, Pairs, Report, Text, emit, fmt_vector, matrix, mode, write_csv

PANEL = "Motion"


def traj(waypoints: Annotated[str, typer.Option("--waypoints", metavar="CSV", show_default=False,
                                                help="a CSV of joint waypoints, one row of n values each (at least "
                                                     "2); or the rows inline, separated by ';'")],
         robot: RobotArg = None,
         grid: Annotated[int, typer.Option("--grid", help="samples of the path parameter s")] = 1001,
         velocity_limits: Annotated[bool, typer.Option("--velocity-limits/--no-velocity-limits",
                                                       help="also keep |θ̇| within the robot's velocity limits")]
         = True,
         torque_limits: Annotated[str | None, typer.Option("--torque-limits", metavar="TAU",
                                                           help="|τ| limits (N·m or N), one for all joints or one "
                                                                "each (default: the robot's effort limits)")] = None,
         torque_scale: Annotated[float, typer.Option("--torque-scale", help="use this fraction of the torque "
                                                                            "limits")] = 1.0,
         out: Annotated[Path | None, typer.Option("--out", metavar="CSV", help="write the samples here")] = None,
         base: BaseOpt = None, tip: TipOpt = None, as_json: JsonOpt = False, as_csv: CsvOpt = False) -> None:
    """The time-optimal motion through joint waypoints (MR §9.4), as CSV samples.

    Rest to rest under the robot's effort limits (and velocity limits), along a joint line for 2
    waypoints or a C² spline through more.

    The samples (t, s, s_dot, s_ddot, s_dot_limit, q, dq, ddq, tau) go to --out or, with --csv, to stdout.
    """
    from screwkit import ScrewkitError, trajectory

    how = mode(as_json, as_csv)
    r = _args.robot(robot, base, tip)
    if r.inertias is None:
        raise CliError(f"ROBOT: {r.name} has no inertias, so no torques to limit")
    if ";" in waypoints:
        rows = [p for p in waypoints.split(";") if p.strip()]
        qs = np.array([_args.numbers(p, f"--waypoints (waypoint {k + 1})", r.dof, "joint values")
                       for k, p in enumerate(rows)]).reshape(-1, r.dof)
    else:
        _, qs = _args.table_file(Path(waypoints), "--waypoints", r.dof)
    if len(qs) < 2:
        raise CliError(f"--waypoints: {len(qs)} waypoint; give at least 2")
    if grid < 2:
        raise CliError(f"--grid: at least 2 samples, got {grid}")
    if not (0 < torque_scale and np.isfinite(torque_scale)):
        raise CliError(f"--torque-scale: must be positive, got {torque_scale}")
    if torque_limits is not None:
        effort = _args.gains(torque_limits, "--torque-limits", r.dof, 0.0)
        if not np.all(effort > 0):
            raise CliError(f"--torque-limits: every limit must be positive, got {torque_limits}")
    else:
        effort = np.asarray(r.effort_limits)
        if not np.all(np.isfinite(effort)):
            raise CliError(f"ROBOT: {r.name} has no effort limit on every joint; give --torque-limits")
    effort = effort * torque_scale
    dq_max = np.asarray(r.velocity_limits) if velocity_limits else None
    if dq_max is not None and not np.all(np.isfinite(dq_max)):
        dq_max = np.where(np.isfinite(dq_max), dq_max, 1e9)
    path = trajectory.joint_line(qs[0], qs[1]) if len(qs) == 2 else trajectory.waypoints(qs)
    try:
        best = trajectory.time_optimal(r, path, -effort, effort, dq_max=dq_max, grid=grid, progress=False)
    except ScrewkitError as e:
        raise CliError(f"--waypoints: {e}") from e
    n = r.dof
    header = ["t", "s", "s_dot", "s_ddot", "s_dot_limit", *(f"q{j + 1}" for j in range(n)),
              *(f"dq{j + 1}" for j in range(n)), *(f"ddq{j + 1}" for j in range(n)),
              *(f"tau{j + 1}" for j in range(n))]
    rows = np.column_stack([best.t, best.s, best.s_dot, best.s_ddot, best.s_dot_limit, best.q, best.dq, best.ddq,
                            best.tau]).tolist()
    if out is not None:
        write_csv(out, header, rows)
    peak_tau = np.abs(best.tau).max(axis=0) / effort
    vel = np.asarray(r.velocity_limits)
    limited = np.isfinite(vel)
    peak_dq = np.where(limited, np.abs(best.dq).max(axis=0) / np.where(limited, vel, 1.0), np.nan)
    data: dict[str, Any] = {"robot": r.name, "waypoints": qs, "duration": best.duration, "samples": len(best.t),
            "peak_tau_ratio": peak_tau, "peak_dq_ratio": peak_dq, "out": None if out is None else str(out)}
    blocks: list[Block] = [Text(f"{r.name}: time-optimal motion through {len(qs)} waypoints, {len(best.t)} samples"),
              Pairs(None, [("duration (s)", f"{best.duration:.4f}"), ("torque limits (N·m)", fmt_vector(effort, 1)),
                           ("velocity limits", "off" if not velocity_limits else "on" if limited.any()
                            else "none (the robot has none)")]
                    + ([("samples written to", str(out))] if out is not None else [])),
              matrix(None, np.column_stack([peak_tau, peak_dq]) if limited.any() else peak_tau[:, None],
                     corner="joint", columns=["peak |τ| / limit", "peak |θ̇| / limit"][:2 if limited.any() else 1])]
    emit(Report(data, blocks, header, rows), how)


class Kind(str, Enum):
    auto = "auto"
    trajectory = "trajectory"
    phase = "phase"
    tracking = "tracking"
    base = "base"
    error = "error"


class _Motion:
    """A traj or sim CSV read back as the attributes screwkit.plot looks for."""

    def __init__(self, header: list[str], rows: np.ndarray) -> None:
        self._h, self._rows = header, rows
        self.n = sum(1 for h in header if h.startswith("q") and h[1:].isdigit())

    def col(self, name: str) -> np.ndarray:
        return self._rows[:, self._h.index(name)]

    def group(self, prefix: str) -> np.ndarray:
        return np.column_stack([self.col(f"{prefix}{j + 1}") for j in range(self.n)])

    def has(self, name: str) -> bool:
        return name in self._h


def plot(csv: Annotated[Path, typer.Argument(metavar="CSV", help="a CSV of `screwkit traj`, `sim` or `capstone`",
                                             show_default=False)],
         out: Annotated[Path | None, typer.Option("--out", metavar="PNG", help="the figure (default: CSV with "
                                                                               ".png)")] = None,
         kind: Annotated[Kind, typer.Option("--kind", help="which figure; auto: trajectory for traj and sim files, "
                                                           "base path for the capstone's configurations, X_err for "
                                                           "its errors")] = Kind.auto,
         robot: Annotated[str | None, typer.Option("--robot", help="draw this robot's limits (trajectory)")] = None,
         dpi: Annotated[int, typer.Option("--dpi", help="resolution of the PNG")] = 90,
         as_json: JsonOpt = False) -> None:
    """A figure of screwkit.plot from a CSV the other commands write, saved as a PNG (needs screwkit\\[plot])."""
    how = mode(as_json, False)
    try:
        from screwkit import plot as figures
    except ImportError as e:
        raise CliError(f"plot: needs matplotlib (pip install screwkit[plot]): {e}") from e
    header, rows = _args.table_file(csv, "CSV")
    chosen = _kind(kind, header, rows, csv)
    fig = _figure(figures, chosen, header, rows, csv, robot)
    target = out or csv.with_suffix(".png")
    try:
        fig.savefig(target, dpi=dpi)
    except OSError as e:
        raise CliError(f"--out: cannot write {target}: {e.strerror or e}") from e
    data: dict[str, Any] = {"csv": str(csv), "out": str(target), "kind": chosen.value, "rows": len(rows)}
    emit(Report(data, [Text(f"wrote the {chosen.value} figure of {csv} ({len(rows)} rows) to {target}")]), how)


def _kind(kind: Kind, header: list[str] | None, rows: np.ndarray, csv: Path) -> Kind:
    if kind is not Kind.auto:
        return kind
    if header is not None and "t" in header:
        return Kind.trajectory
    if header is None and rows.shape[1] in (12, 13):
        return Kind.base
    if header is None and rows.shape[1] == 6:
        return Kind.error
    raise CliError(f"CSV: cannot tell what {csv} holds ({rows.shape[1]} columns); choose --kind")


def _figure(figures: Any, kind: Kind, header: list[str] | None, rows: np.ndarray, csv: Path,
            robot: str | None) -> Any:
    if kind is Kind.base:
        if rows.shape[1] < 3:
            raise CliError(f"CSV: {csv}: the base path needs rows of at least (φ, x, y)")
        return figures.base_path(rows)
    if kind is Kind.error:
        if rows.shape[1] != 6:
            raise CliError(f"CSV: {csv}: X_err needs rows of 6 values, got {rows.shape[1]}")
        return figures.capstone_error(rows)
    if header is None:
        raise CliError(f"CSV: {csv} has no header line: write it with `screwkit traj` or `screwkit sim`")
    m = _Motion(header, rows)
    need = {"trajectory": ["t", "q1", "dq1", "tau1"], "phase": ["s", "s_dot", "s_ddot", "s_dot_limit"],
            "tracking": ["t", "q1", "qd1"]}[kind.value]
    missing = [c for c in need if not m.has(c)]
    if m.n == 0 or missing:
        raise CliError(f"CSV: {csv} has no column {missing[0] if missing else 'q1'} for the {kind.value} figure")
    from types import SimpleNamespace

    if kind is Kind.phase:
        return figures.phase_plane(SimpleNamespace(s=m.col("s"), s_dot=m.col("s_dot"), s_ddot=m.col("s_ddot"),
                                                   s_dot_limit=m.col("s_dot_limit"), duration=m.col("t")[-1]))
    if kind is Kind.tracking:
        return figures.tracking_error(SimpleNamespace(t=m.col("t"), q=m.group("q")), m.group("qd"))
    tau = m.group("tau")
    tau = tau[: len(tau) - 1] if np.isnan(tau[-1]).all() else tau  # a simulation holds no torque after its end
    motion = SimpleNamespace(t=m.col("t"), q=m.group("q"), dq=m.group("dq"), tau=tau,
                             **({"ddq": m.group("ddq")} if m.has("ddq1") else {}))
    return figures.trajectory(motion, robot=None if robot is None else _args.robot(robot))


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel=PANEL)(traj)
    app.command(rich_help_panel=PANEL)(plot)
