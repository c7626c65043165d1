"""``screwkit fk``, ``jacobian`` and ``ik``: Chapters 4 to 6 on the command line."""

from __future__ import annotations

import sys
from enum import Enum
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer

from screwkit.cli import _args
from screwkit.cli._args import BaseOpt, CliError, RobotArg, TipOpt
from screwkit.cli._output import Block, CsvOpt, JsonOpt, Pairs, Report, Text, emit, fmt, fmt_vector, matrix, mode

if TYPE_CHECKING:
    from screwkit import Robot

PANEL = "Kinematics"
TWIST = ["ω_x", "ω_y", "ω_z", "v_x", "v_y", "v_z"]
#: A target counts as out of reach when it is this much (relative) beyond the reach bound.
REACH_MARGIN = 1e-9
#: Errors below this are shown as "< 1e-09" in tables (JSON and CSV carry them exactly).
TINY = 1e-9

QOpt = Annotated[str | None, typer.Option("--q", metavar="Q", help="joint values, comma-separated (rad or m); "
                                                                   "default all 0")]


class Frame(str, Enum):
    space = "space"
    body = "body"


def _pose_blocks(T: np.ndarray) -> list[Pairs]:
    from screwkit import so3

    R = T[:3, :3]
    return [Pairs(None, [("position (m)", fmt_vector(T[:3, 3])), ("roll, pitch, yaw (rad)", fmt_vector(so3.to_rpy(R))),
                         ("quaternion (w, x, y, z)", fmt_vector(so3.to_quaternion(R)))])]


def fk(robot: RobotArg = None, q: QOpt = None,
       frame: Annotated[Frame, typer.Option("--frame", help="the product of exponentials in the space (T = e^[S1]θ1 "
                                                            "… M) or body (T = M e^[B1]θ1 …) form")] = Frame.space,
       link: Annotated[str | None, typer.Option("--link", help="the pose of this link's frame instead of the tip's "
                                                               "(see `screwkit info`)")] = None,
       base: BaseOpt = None, tip: TipOpt = None, as_json: JsonOpt = False, as_csv: CsvOpt = False) -> None:
    """Forward kinematics (MR §4.1): the tip's pose T_sb(θ), or a link's, as a 4×4 matrix."""
    from screwkit import so3

    how = mode(as_json, as_csv)
    r = _args.robot(robot, base, tip)
    qv = _args.joints(q, "--q", r)
    if link is None:
        T = np.asarray(r.fk(qv, frame.value))
    else:
        if link not in r.link_names:
            raise CliError(f"--link: {r.name} has no link {link!r} (its links: {', '.join(r.link_names)})")
        T = np.asarray(r.link_poses(qv))[r.link_names.index(link)]
    tip_name = r.link_names[-1] if r.link_names else None
    data: dict[str, Any] = {"robot": r.name, "q": qv, "frame": frame.value, "link": link or tip_name,
            "T": T, "position": T[:3, 3], "rpy": so3.to_rpy(T[:3, :3]), "quaternion": so3.to_quaternion(T[:3, :3])}
    what = f"link {link}" if link else "the tip"
    blocks: list[Block] = [Text(f"{r.name} at q = {fmt_vector(qv)}: the pose of {what} in {{s}}"),
              matrix("T_sb" if link is None else f"T_s,{link}", T, rows=["", "", "", ""], columns=["", "", "", ""]),
              *_pose_blocks(T)]
    emit(Report(data, blocks, None, T.tolist()), how)


def jacobian(robot: RobotArg = None, q: QOpt = None,
             frame: Annotated[Frame, typer.Option("--frame", help="J_s (space, MR eq. 5.11) or J_b (body, MR "
                                                                  "eq. 5.18)")] = Frame.space,
             base: BaseOpt = None, tip: TipOpt = None, as_json: JsonOpt = False, as_csv: CsvOpt = False) -> None:
    """The Jacobian (MR §5.1): 6 rows (ω, v) by one column per joint, space or body form."""
    how = mode(as_json, as_csv)
    r = _args.robot(robot, base, tip)
    qv = _args.joints(q, "--q", r)
    J = np.asarray(r.jacobian(qv, frame.value))
    sv = np.linalg.svd(J, compute_uv=False)
    singular = bool(r.is_singular(qv))
    name = "J_s" if frame is Frame.space else "J_b"
    data: dict[str, Any] = {"robot": r.name, "q": qv, "frame": frame.value, "J": J,
                            "rank": int(np.linalg.matrix_rank(J)),
            "singular_values": sv, "singular": singular}
    blocks: list[Block] = [Text(f"{r.name} at q = {fmt_vector(qv)}: the {frame.value} Jacobian {name}"),
              matrix(None, J, rows=TWIST, corner="joint", columns=[str(j + 1) for j in range(r.dof)]),
              Pairs(None, [("singular values", fmt_vector(sv)), ("rank", str(data["rank"])),
                           ("singular", fmt(singular))])]
    emit(Report(data, blocks, None, J.tolist()), how)


def _target(xyz: str | None, rpy: str | None, T: str | None) -> np.ndarray:
    from screwkit import ScrewkitError, se3, so3

    if T is not None:
        if xyz is not None or rpy is not None:
            raise CliError("--T: give either --T or --xyz/--rpy, not both")
        M = _args.numbers(T, "--T", 16, "numbers (the 4×4 matrix, row by row)").reshape(4, 4)
        if not bool(se3.is_transform(M)):
            raise CliError("--T: not a rigid transform (the rotation block must be a rotation to 1e-6 and the "
                           "last row 0, 0, 0, 1)")
        return M
    if xyz is None:
        raise CliError("--xyz: required (the target position x,y,z in m), or the whole pose as --T")
    p = _args.numbers(xyz, "--xyz", 3)
    angles = np.zeros(3) if rpy is None else _args.numbers(rpy, "--rpy", 3)
    try:
        return np.asarray(se3.from_rp(so3.from_rpy(angles), p))
    except ScrewkitError as e:
        raise CliError(f"--rpy: {e}") from e


def _small(x: float) -> str:
    """An error for a table: below ``TINY`` it is rounding, and its digits vary between machines."""
    return f"< {TINY:.0e}" if x < TINY else f"{x:.1e}"


def reach_bound(r: Robot) -> tuple[np.ndarray, float] | None:
    """(p_1, ρ): a point on the first joint axis and a bound on the tip's distance from it, or None
    when the robot has a prismatic joint. Points p_i on consecutive revolute axes i and i + 1 are both
    fixed in link i, so ‖p_tip − p_1‖ ≤ Σ‖p_{i+1} − p_i‖ (+ ‖p_tip − p_n‖) whatever θ is."""
    if any(t != "revolute" for t in r.joint_types):
        return None
    S = np.asarray(r.screws_space, dtype=float)
    points = [np.cross(S[:3, i], S[3:, i]) / float(S[:3, i] @ S[:3, i]) for i in range(r.dof)]  # ω × v ⊥ the axis
    points.append(np.asarray(r.home)[:3, 3])
    rho = sum(float(np.linalg.norm(b - a)) for a, b in zip(points[:-1], points[1:], strict=True))
    return points[0], rho


def ik(robot: RobotArg = None,
       xyz: Annotated[str | None, typer.Option("--xyz", metavar="X,Y,Z", help="the target position (m)")] = None,
       rpy: Annotated[str | None, typer.Option("--rpy", metavar="R,P,Y",
                                               help="the target orientation as roll, pitch, yaw (rad); default 0,0,0")]
       = None,
       T: Annotated[str | None, typer.Option("--T", metavar="T11,...,T44",
                                             help="the target pose T_sd, 16 numbers row by row")] = None,
       q0: Annotated[str | None, typer.Option("--q0", metavar="Q", help="the initial guess (default: the middle "
                                                                        "of the joint ranges)")] = None,
       all_: Annotated[bool, typer.Option("--all", help="every closed-form solution (Robot.ik_all: UR-type and "
                                                        "planar 2R/3R arms)")] = False,
       no_limits: Annotated[bool, typer.Option("--no-limits", help="ignore the joint limits")] = False,
       base: BaseOpt = None, tip: TipOpt = None, as_json: JsonOpt = False, as_csv: CsvOpt = False) -> None:
    """Inverse kinematics (MR §6): θ with T_sb(θ) = T_sd, numerically or in closed form.

    Damped least squares from --q0 with seeded restarts (Robot.ik), or every closed-form solution with
    --all (Robot.ik_all). Exit status 1 when the solver does not converge (the best guess and its
    errors are printed); 2 when the target is provably out of reach.
    """
    from screwkit import ScrewkitError

    how = mode(as_json, as_csv)
    r = _args.robot(robot, base, tip)
    T_sd = _target(xyz, rpy, T)
    given = "--T" if T is not None else "--xyz"
    bound = reach_bound(r)
    if bound is not None:
        distance = float(np.linalg.norm(T_sd[:3, 3] - bound[0]))
        if distance > bound[1] * (1 + REACH_MARGIN):
            raise CliError(f"{given}: the target is out of reach of {r.name}: {distance:.4f} m from its first joint "
                           f"axis, and it reaches at most {bound[1]:.4f} m")
    if all_:
        if q0 is not None:
            raise CliError("--q0: not used with --all (the closed form needs no guess)")
        try:
            sols = np.asarray(r.ik_all(T_sd, respect_limits=not no_limits)).reshape(-1, r.dof)
        except ScrewkitError as e:
            raise CliError(f"--all: {e}") from e
        if len(sols) == 0:
            where = "" if no_limits else " within the joint limits (try --no-limits)"
            raise CliError(f"{given}: the target has no closed-form solution{where}: out of reach")
        errors = [float(np.abs(np.asarray(r.fk(s)) - T_sd).max()) for s in sols]
        data: dict[str, Any] = {"robot": r.name, "T_sd": T_sd, "solutions": sols, "fk_errors": errors}
        grid = matrix(None, sols, corner="solution", columns=[f"θ{j + 1}" for j in range(r.dof)])
        grid.columns.append("FK error")
        for row, err in zip(grid.rows, errors, strict=True):
            row.append(_small(err))
        blocks: list[Block] = [Text(f"{r.name}: {len(sols)} closed-form solutions, each checked by forward "
                                    f"kinematics"), grid]
        emit(Report(data, blocks, [f"q{j + 1}" for j in range(r.dof)], sols.tolist()), how)
        return
    guess = None if q0 is None else _args.joints(q0, "--q0", r)
    res = r.ik(T_sd, guess, respect_limits=not no_limits)
    qv = np.asarray(res.q)
    converged = bool(res.converged)
    data = {"robot": r.name, "T_sd": T_sd, "q": qv, "converged": converged, "iterations": int(res.iterations),
            "attempts": int(res.attempts), "error_omega": float(res.error_omega), "error_v": float(res.error_v)}
    blocks = [Text(f"{r.name}: " + ("a solution" if converged else "NOT CONVERGED: the best guess")),
              Pairs(None, [("q", fmt_vector(qv)), ("converged", fmt(converged)),
                           ("iterations", str(data["iterations"])), ("attempts", str(data["attempts"])),
                           ("error ‖ω_b‖ (rad)", _small(data["error_omega"])),
                           ("error ‖v_b‖ (m)", _small(data["error_v"]))])]
    emit(Report(data, blocks, [*(f"q{j + 1}" for j in range(r.dof)), "converged", "error_omega", "error_v"],
                [[*qv, converged, data["error_omega"], data["error_v"]]]), how)
    if not converged:
        sys.stdout.flush()
        sys.stderr.write(f"screwkit ik: did not converge after {data['attempts']} attempts: errors "
                         f"‖ω_b‖ = {data['error_omega']:.1e} rad, ‖v_b‖ = {data['error_v']:.1e} m\n")
        raise typer.Exit(1)


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel=PANEL)(fk)
    app.command(rich_help_panel=PANEL)(jacobian)
    app.command(rich_help_panel=PANEL)(ik)
