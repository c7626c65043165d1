"""``screwkit dyn`` and ``sim``: Chapter 8's dynamics and Chapter 11's controlled motion."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer

from screwkit.cli import _args
from screwkit.cli._args import BaseOpt, CliError, RobotArg, TipOpt
from screwkit.cli._output import (
    Block,
    CsvOpt,
    JsonOpt,
    Pairs,
    Report,
    Text,
    emit,
    fmt_vector,
    matrix,
    mode,
    write_csv,
)

if TYPE_CHECKING:
    from screwkit import Robot

PANEL = "Dynamics and control"
GRAVITY = "0,0,-9.81"
#: sim's default gains: computed torque with a triple pole at −20 rad/s, (s + 20)³ = s³ + 60s² + 1200s +
#: 8000 (the demo's); PID mild enough for a light wrist at the default 1 ms step.
GAINS = {"computed-torque": (1200.0, 8000.0, 60.0), "pid": (50.0, 0.0, 5.0)}
#: Simulations of more steps than this are refused (about a minute of the UR5 in the core).
MAX_STEPS = 2_000_000

GravityOpt = Annotated[str, typer.Option("--gravity", metavar="GX,GY,GZ", help="gravity in {s} (m/s²)")]


def _needs_inertias(r: Robot) -> np.ndarray:
    G = r.inertias
    if G is None:
        raise CliError(f"ROBOT: {r.name} has no inertias (a URDF without <inertial>, or a kinematic model)")
    return np.asarray(G)


def dyn(robot: RobotArg = None,
        q: Annotated[str | None, typer.Option("--q", metavar="Q", help="joint values (default 0)")] = None,
        dq: Annotated[str | None, typer.Option("--dq", metavar="DQ", help="joint velocities (default 0)")] = None,
        ddq: Annotated[str | None, typer.Option("--ddq", metavar="DDQ", help="joint accelerations (default 0)")] = None,
        gravity: GravityOpt = GRAVITY,
        base: BaseOpt = None, tip: TipOpt = None, as_json: JsonOpt = False, as_csv: CsvOpt = False) -> None:
    """Inverse dynamics (MR §8.3): τ, the mass matrix M, and the forces c and g.

    τ = M(θ)θ̈ + c(θ, θ̇) + g(θ), with the velocity forces c = C(θ, θ̇)θ̇ and the gravity forces g.
    """
    how = mode(as_json, as_csv)
    r = _args.robot(robot, base, tip)
    _needs_inertias(r)
    qv, dqv, ddqv = (_args.joints(x, name, r) for x, name in ((q, "--q"), (dq, "--dq"), (ddq, "--ddq")))
    g = _args.numbers(gravity, "--gravity", 3)
    tau = np.asarray(r.inverse_dynamics(qv, dqv, ddqv, gravity=g))
    M = np.asarray(r.mass_matrix(qv))
    c = np.asarray(r.velocity_forces(qv, dqv))
    gf = np.asarray(r.gravity_forces(qv, gravity=g))
    data: dict[str, Any] = {"robot": r.name, "q": qv, "dq": dqv, "ddq": ddqv, "gravity": g, "tau": tau, "M": M,
                            "c": c, "g": gf}
    joints = [str(j + 1) for j in range(r.dof)]
    blocks: list[Block] = [Text(f"{r.name} at q = {fmt_vector(qv)}, gravity {fmt_vector(g, 2)} m/s²"),
              matrix("Joint forces (N·m or N)", np.column_stack([tau, c, gf]), rows=joints, corner="joint",
                     columns=["τ", "c(θ, θ̇)", "g(θ)"]),
              matrix("Mass matrix M(θ)", M, rows=joints, columns=joints)]
    rows = [["tau", *tau], ["c", *c], ["g", *gf], *([f"M{i + 1}", *M[i]] for i in range(r.dof))]
    emit(Report(data, blocks, ["quantity", *(f"j{j + 1}" for j in range(r.dof))], rows), how)


class Controller(str, Enum):
    computed_torque = "computed-torque"
    pid = "pid"


def _reference(r: Robot, goal: str | None, reference: Path | None, dt: float, duration: float | None,
               hold: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(t, q_d, dq_d, ddq_d) at the control instants."""
    n = r.dof
    if (goal is None) == (reference is None):
        raise CliError("--goal, --reference: give one (a set point, or a traj CSV to track)")
    if goal is not None:
        q_goal = _args.joints(goal, "--goal", r)
        steps = _steps(1.0 if duration is None else duration, dt)
        t = np.arange(steps + 1) * dt
        return t, np.tile(q_goal, (len(t), 1)), np.zeros((len(t), n)), np.zeros((len(t), n))
    assert reference is not None
    header, rows = _args.table_file(reference, "--reference")
    cols = _columns(header, n, ("t", "q", "dq", "ddq"), "--reference", reference)
    t_ref = rows[:, cols["t"][0]]
    end = float(t_ref[-1]) + hold if duration is None else duration
    t = np.arange(_steps(end, dt) + 1) * dt
    ref = [np.column_stack([np.interp(t, t_ref, rows[:, c]) for c in cols[k]]) for k in ("q", "dq", "ddq")]
    after = t > t_ref[-1]
    ref[1][after] = ref[2][after] = 0.0  # at rest at the end
    return t, ref[0], ref[1], ref[2]


def _steps(duration: float, dt: float) -> int:
    if not (dt > 0 and np.isfinite(dt)):
        raise CliError(f"--dt: must be a positive number of seconds, got {dt}")
    if not (duration > 0 and np.isfinite(duration)):
        raise CliError(f"--duration: must be a positive number of seconds, got {duration}")
    steps = int(round(duration / dt))
    if steps < 1 or steps > MAX_STEPS:
        raise CliError(f"--duration/--dt: {steps} steps; simulate between 1 and {MAX_STEPS:,}")
    return steps


def _columns(header: list[str] | None, n: int, groups: tuple[str, ...], name: str, path: Path) -> dict[str, list[int]]:
    if header is None:
        raise CliError(f"{name}: {path} has no header line (write it with `screwkit traj --out`)")
    out = {}
    for g in groups:
        names = [g] if g == "t" else [f"{g}{j + 1}" for j in range(n)]
        missing = [c for c in names if c not in header]
        if missing:
            raise CliError(f"{name}: {path} has no column {missing[0]} (expected {', '.join(names)} for {n} joints)")
        out[g] = [header.index(c) for c in names]
    return out


def sim(robot: RobotArg = None,
        goal: Annotated[str | None, typer.Option("--goal", metavar="Q", help="a set point to regulate to")] = None,
        reference: Annotated[Path | None, typer.Option("--reference", metavar="CSV",
                                                       help="a motion to track: the CSV of `screwkit traj`")] = None,
        q0: Annotated[str | None, typer.Option("--q0", metavar="Q", help="the initial joint values (default: the "
                                                                         "reference's start, or 0)")] = None,
        controller: Annotated[Controller, typer.Option("--controller", help="computed torque (MR eq. 11.35) or PID "
                                                                            "with gravity compensation (eq. 11.36)")]
        = Controller.computed_torque,
        kp: Annotated[str | None, typer.Option("--kp", help="proportional gain(s) (default 1200; pid 50)")] = None,
        ki: Annotated[str | None, typer.Option("--ki", help="integral gain(s) (default 8000; pid 0)")] = None,
        kd: Annotated[str | None, typer.Option("--kd", help="derivative gain(s) (default 60; pid 5)")] = None,
        model_error: Annotated[float, typer.Option("--model-error", help="the controller's model has inertias "
                                                                         "(1 + this) times the robot's")] = 0.0,
        dt: Annotated[float, typer.Option("--dt", help="the control and integration step (s)")] = 1e-3,
        duration: Annotated[float | None, typer.Option("--duration", help="seconds simulated (default: 1 s for "
                                                                          "--goal, the reference's + --hold)")] = None,
        hold: Annotated[float, typer.Option("--hold", help="seconds at rest after the reference ends")] = 0.2,
        gravity: GravityOpt = GRAVITY,
        out: Annotated[Path | None, typer.Option("--out", metavar="CSV", help="write the samples here")] = None,
        base: BaseOpt = None, tip: TipOpt = None, as_json: JsonOpt = False, as_csv: CsvOpt = False) -> None:
    """A controller simulated on the robot (MR §11.4): computed torque or PID, RK4 at a fixed step.

    The torques are not limited. The samples (t, q, dq, tau, and the reference qd) go to --out or, with
    --csv, to stdout.
    """
    from screwkit import Robot, control

    how = mode(as_json, as_csv)
    r = _args.robot(robot, base, tip)
    G = _needs_inertias(r)
    if not (np.isfinite(model_error) and model_error > -1):
        raise CliError(f"--model-error: must be > −1, got {model_error}")
    g = _args.numbers(gravity, "--gravity", 3)
    t, q_d, dq_d, ddq_d = _reference(r, goal, reference, dt, duration, hold)
    start = _args.joints(q0, "--q0", r) if q0 is not None else (q_d[0] if reference is not None else np.zeros(r.dof))
    k = [_args.gains(x, f"--{nm}", r.dof, d) for x, nm, d in zip((kp, ki, kd), ("kp", "ki", "kd"),
                                                                  GAINS[controller.value], strict=True)]
    model = r if model_error == 0 else Robot.from_screws(r.home, r.screws_space, link_frames=r.link_frames,
                                                         inertias=G * (1 + model_error))
    steps = len(t) - 1
    c: Any
    if controller is Controller.computed_torque:
        c = control.ComputedTorque(kp=k[0], ki=k[1], kd=k[2], q_d=q_d, dq_d=dq_d, ddq_d=ddq_d, model=model)
    else:
        c = control.PID(kp=k[0], ki=k[1], kd=k[2], q_d=q_d, dq_d=dq_d, model=model)
    run = control.simulate(r, start, np.zeros(r.dof), c, dt, steps, gravity=g, progress=False)
    err = np.abs(q_d - run.q)
    final = float(np.linalg.norm(q_d[-1] - run.q[-1]))
    data: dict[str, Any] = {"robot": r.name, "controller": controller.value, "steps": steps, "dt": dt,
                            "duration": float(t[-1]),
            "model_error": model_error, "q_final": run.q[-1], "error_final": final, "max_error": err.max(axis=0),
            "max_tau": np.abs(run.tau).max(axis=0), "out": None if out is None else str(out)}
    n = r.dof
    header = ["t", *(f"q{j + 1}" for j in range(n)), *(f"dq{j + 1}" for j in range(n)),
              *(f"tau{j + 1}" for j in range(n)), *(f"qd{j + 1}" for j in range(n))]
    tau = np.vstack([run.tau, np.full((1, n), np.nan)])  # the torque held over each step; none after the last
    rows = np.column_stack([run.t, run.q, run.dq, tau, q_d]).tolist()
    if out is not None:
        write_csv(out, header, rows)
    joints = [str(j + 1) for j in range(n)]
    blocks: list[Block] = [Text(f"{r.name}: {controller.value} control, {steps} RK4 steps of {dt * 1e3:g} ms "
                   f"({t[-1]:.3f} s), model inertias × {1 + model_error:g}"),
              matrix(None, np.column_stack([err.max(axis=0), np.abs(run.tau).max(axis=0)]), rows=joints,
                     corner="joint", columns=["max |θ_d − θ| (rad)", "max |τ| (N·m)"]),
              Pairs(None, [("final q", fmt_vector(run.q[-1])), ("final ‖θ_d − θ‖ (rad)", f"{final:.2e}")]
                    + ([("samples written to", str(out))] if out is not None else []))]
    emit(Report(data, blocks, header, rows), how)


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel=PANEL)(dyn)
    app.command(rich_help_panel=PANEL)(sim)

