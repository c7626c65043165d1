"""``screwkit robots``, ``info`` and ``dof``: the robots at hand, one robot's model, and Grübler's count."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
import typer

from screwkit.cli import _args
from screwkit.cli._args import BaseOpt, CliError, RobotArg, TipOpt
from screwkit.cli._output import Block, CsvOpt, Grid, JsonOpt, Pairs, Report, Text, emit, fmt, matrix, mode

PANEL = "Robots and mechanisms"
TWIST = ["ω_x", "ω_y", "ω_z", "v_x", "v_y", "v_z"]


def robots(
    builtin: Annotated[bool, typer.Option("--builtin", help="only the built-in robots (no file paths)")] = False,
    as_json: JsonOpt = False,
    as_csv: CsvOpt = False,
) -> None:
    """The built-in robots, and the example URDFs of example-robot-data when it is installed.

    Any of these names is a ROBOT for the other commands.
    """
    from screwkit import robots as builtins

    how = mode(as_json, as_csv)
    names = builtins.names()
    loaded = [builtins.load(n) for n in names]
    found = None if builtin else _args.examples()
    rows = [[n, "built-in", str(r.dof), ""] for n, r in zip(names, loaded, strict=True)]
    rows += [[e.name, "example-robot-data", "", str(e.path)] for e in found or []]
    data: dict[str, Any] = {"builtin": [{"name": n, "dof": r.dof} for n, r in zip(names, loaded, strict=True)]}
    blocks: list[Block] = [Grid("Built-in robots", ["name", "joints"], [[r[0], r[2]] for r in rows[:len(names)]])]
    if not builtin:
        data["examples"] = None if found is None else [{"name": e.name, "path": str(e.path)} for e in found]
        if found is None:
            blocks.append(Text("example-robot-data is not installed (pip install example-robot-data): "
                               "its URDFs would be listed here."))
        else:
            root = _args.examples_root()
            blocks.append(Grid(f"example-robot-data URDFs ({len(found)}), in {root}/", ["name", "file"],
                               [[e.name, str(e.path.relative_to(root))] for e in found]))
    emit(Report(data, blocks, ["name", "source", "joints", "path"], rows), how)


def info(robot: RobotArg = None, base: BaseOpt = None, tip: TipOpt = None, as_json: JsonOpt = False,
         as_csv: CsvOpt = False) -> None:
    """A robot's model: joints, limits, home pose M, screw axes and link masses.

    The joints with their type, position limits, velocity and effort limits; the home pose M (the tip
    at q = 0); the space and body screw axes S_i and B_i (MR §4.1); the mass of each link.
    """
    how = mode(as_json, as_csv)
    r = _args.robot(robot, base, tip)
    G = r.inertias
    masses = [None] * r.dof if G is None else [float(g[3, 3]) for g in G]
    links = r.link_names
    S, B = np.asarray(r.screws_space), np.asarray(r.screws_body)
    joints = [{"name": r.joint_names[i], "type": r.joint_types[i], "lower": r.lower[i], "upper": r.upper[i],
               "velocity_limit": r.velocity_limits[i], "effort_limit": r.effort_limits[i],
               "link": links[i] if i < len(links) else None, "mass": masses[i],
               "screw_space": S[:, i], "screw_body": B[:, i]} for i in range(r.dof)]
    data: dict[str, Any] = {"name": r.name, "dof": r.dof, "joints": joints, "home": r.home, "screws_space": S,
                            "screws_body": B,
            "masses": masses, "tip": links[-1] if links else None}
    table = [[str(i + 1), j["name"], j["type"], fmt(j["lower"]), fmt(j["upper"]), fmt(j["velocity_limit"]),
              fmt(j["effort_limit"]), j["link"] or "", "" if j["mass"] is None else fmt(j["mass"])]
             for i, j in enumerate(joints)]
    axis_rows = [str(i + 1) for i in range(r.dof)]
    blocks: list[Block] = [
        Pairs(None, [("robot", r.name), ("joints", str(r.dof)), ("tip link", data["tip"] or "")]),
        Grid("Joints (limits in rad or m; velocity in rad/s or m/s; effort in N·m or N; mass of the link it "
             "moves, kg)", ["joint", "name", "type", "lower", "upper", "velocity", "effort", "link", "mass"], table),
        matrix("Home pose M (the tip frame at q = 0)", r.home, rows=["", "", "", ""], columns=["", "", "", ""]),
        matrix("Space screw axes S_i = (ω, v)", S.T, rows=axis_rows, columns=TWIST, corner="joint"),
        matrix("Body screw axes B_i = (ω, v)", B.T, rows=axis_rows, columns=TWIST, corner="joint"),
    ]
    header = ["joint", "name", "type", "lower", "upper", "velocity_limit", "effort_limit", "link", "mass",
              *(f"S_{c}" for c in ("wx", "wy", "wz", "vx", "vy", "vz")),
              *(f"B_{c}" for c in ("wx", "wy", "wz", "vx", "vy", "vz"))]
    rows = [[i + 1, j["name"], j["type"], j["lower"], j["upper"], j["velocity_limit"], j["effort_limit"],
             j["link"], j["mass"], *S[:, i], *B[:, i]] for i, j in enumerate(joints)]
    emit(Report(data, blocks, header, rows), how)


def dof(
    links: Annotated[int, typer.Option("--links", help="N, the number of links counting the ground")],
    joints: Annotated[str, typer.Option("--joints", help="the joints' letters (R, P, H, C, U, S), e.g. RRRR; "
                                                         "or their freedoms, comma-separated: 1,1,2")],
    planar: Annotated[bool, typer.Option("--planar/--spatial", help="m = 3 (planar) or m = 6 (spatial)")] = True,
    as_json: JsonOpt = False,
    as_csv: CsvOpt = False,
) -> None:
    """Degrees of freedom by Grübler's formula dof = m(N − 1 − J) + Σ f_i (MR eq. 2.4).

    Exact only if the joint constraints are independent.
    """
    from screwkit import ScrewkitError, mechanisms

    how = mode(as_json, as_csv)
    spec: str | list[int] = joints.strip()
    if "," in joints or joints.strip().isdigit():
        spec = [int(x) for x in _args.numbers(joints, "--joints")]
    try:
        m = mechanisms.dof(links, spec, space="planar" if planar else "spatial")
    except ScrewkitError as e:
        raise CliError(f"--joints/--links: {e}") from e
    data: dict[str, Any] = {"dof": m.dof, "m": m.m, "links": m.n_links, "joints": m.n_joints, "freedoms": m.freedoms,
            "space": "planar" if planar else "spatial", "note": m.note}
    blocks: list[Block] = [Pairs(None, [("dof", str(m.dof)),
                           ("formula", f"{m.m}({m.n_links} − 1 − {m.n_joints}) + {m.freedoms} = {m.dof}"),
                           ("space", f"{data['space']} (m = {m.m})"), ("note", m.note)])]
    emit(Report(data, blocks, list(data)[:-1], [[data[k] for k in list(data)[:-1]]]), how)


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel=PANEL)(robots)
    app.command(rich_help_panel=PANEL)(info)
    app.command(rich_help_panel=PANEL)(dof)
