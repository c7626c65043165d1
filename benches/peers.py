"""Chapters 4-5 and 8 in `make bench` (compare.py calls `peers_section`): screwkit against every Python peer.

fk (tip pose), tip-frame Jacobian, inverse dynamics (RNEA), mass matrix (CRBA) and forward dynamics (ABA)
on the UR5 (to `tool0`) and the Panda (the 7-joint arm to `panda_link8`), single calls and batches, against
Pinocchio, dynibo, the Robotics Toolbox for Python and `modern_robotics`. Each peer is checked against
screwkit on one random state before it is timed, and a peer that is not installed is reported, not fatal.
"""

from __future__ import annotations

import functools
import importlib.metadata
import os
import statistics
import sys
import tempfile
import time
import timeit
import warnings
from collections.abc import Callable
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
from compare import REPEATS
from compare import fmt as fmt_us
from screwkit import Robot

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from helpers import vw_to_wv  # noqa: E402  (the one (v, ω) -> (ω, v) swap, shared with the tests)

BATCH = 10_000
OPS = ("fk", "jacobian", "inverse_dynamics", "mass_matrix", "forward_dynamics")
ROBOTS = [
    ("UR5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("Panda", "panda_description/urdf/panda.urdf", "panda_link8"),
]
# A timing (one of REPEATS) lasts about this long, so a slow peer makes fewer calls but has the same statistics;
# a peer without a batch call is timed on as many batch items (at least LOOP_MIN, at most BATCH) as fit.
SINGLE_BUDGET, BATCH_BUDGET, LOOP_MIN = 0.02, 0.05, 10
G_BOOK = np.array([0.0, 0.0, -9.81])  # screwkit's default, and Pinocchio's, RTB's and the book's

Timing = tuple[float, float, float]  # median, min, max seconds (per call or per item)


def timed(f: Callable[[], object], budget: float, items: int = 1) -> Timing:
    """Median, min and max seconds per item over REPEATS timings, each of as many calls as fill `budget`."""
    start = time.perf_counter()
    f()
    number = max(1, round(budget / max(time.perf_counter() - start, 1e-9)))
    runs = [t / number / items for t in timeit.repeat(f, number=number, repeat=REPEATS)]
    return statistics.median(runs), min(runs), max(runs)


def timed_together(fs: dict[str, Callable[[], object]], budget: float, repeats: int = REPEATS) -> dict[str, Timing]:
    """`timed` for several calls at once, their timings interleaved (one of each per round, `repeats`
    rounds), so that the machine's drift within the hour shifts them alike and their ratios hold."""
    numbers = {}
    for name, f in fs.items():
        start = time.perf_counter()
        f()
        numbers[name] = max(1, round(budget / max(time.perf_counter() - start, 1e-9)))
    runs: dict[str, list[float]] = {name: [] for name in fs}
    for _ in range(repeats):
        for name, f in fs.items():
            runs[name].append(timeit.timeit(f, number=numbers[name]) / numbers[name])
    return {name: (statistics.median(r), min(r), max(r)) for name, r in runs.items()}


def _num(x: float) -> str:
    return repr(float(x))


def peer_urdf(urdf: str, joints: set[str], folder: str, lumped: bool = False) -> str:
    """A copy of `urdf` for the peers: geometry dropped (no mesh lookups), every moving joint not in `joints`
    welded at 0 (the Panda's fingers, one of them a mimic joint that dynibo refuses). With `lumped`, each
    moving link carries the inertia of the links welded to it (computed by Pinocchio) and they carry none."""
    tree = ElementTree.parse(urdf)
    robot = tree.getroot()
    for link in robot.findall("link"):
        for tag in ("visual", "collision"):
            for e in link.findall(tag):
                link.remove(e)
    for joint in robot.findall("joint"):
        if joint.get("type") != "fixed" and joint.get("name") not in joints:
            joint.set("type", "fixed")
            for e in joint.findall("mimic"):
                joint.remove(e)
    name = os.path.basename(urdf)
    if lumped:
        import pinocchio as pin

        model = pin.buildModelFromUrdf(peer_urdf(urdf, joints, folder))
        moving = {
            j.find("child").get("link"): j.get("name") for j in robot.findall("joint") if j.get("type") != "fixed"
        }
        for link in robot.findall("link"):
            for e in link.findall("inertial"):
                link.remove(e)
            if link.get("name") in moving:
                inertia = model.inertias[model.getJointId(moving[link.get("name")])]
                c, rot = inertia.lever, inertia.inertia  # CoM and rotational inertia about it, in the link frame
                inertial = ElementTree.SubElement(link, "inertial")
                ElementTree.SubElement(inertial, "origin", xyz=" ".join(map(_num, c)), rpy="0 0 0")
                ElementTree.SubElement(inertial, "mass", value=_num(inertia.mass))
                terms = {f"i{'xyz'[i]}{'xyz'[j]}": _num(rot[i, j]) for i in range(3) for j in range(i, 3)}
                ElementTree.SubElement(inertial, "inertia", **terms)
        name = "lumped_" + name
    path = os.path.join(folder, name)
    tree.write(path)
    return path


def lumped_copy(robot: Robot, urdf: str, folder: str) -> str:
    return peer_urdf(urdf, set(robot.joint_names), folder, lumped=True)


class Peer:
    """One library on one robot: `calls[op](q, dq, x)` is what is timed (x is ddq for RNEA, τ for ABA),
    `batch[op](Q, DQ, X)` its own batch call where it has one (else a Python loop is timed), and
    `to_ours[op](result, q)` turns a result into screwkit's convention for the check (never timed)."""

    gravity = G_BOOK

    def __init__(self) -> None:
        self.calls: dict[str, Callable] = {}
        self.batch: dict[str, Callable] = {}
        self.to_ours: dict[str, Callable] = {}


class Screwkit(Peer):
    def __init__(self, robot: Robot) -> None:
        super().__init__()
        r = robot
        self.calls = {
            "fk": lambda q, dq, x: r.fk(q),
            "jacobian": lambda q, dq, x: r.jacobian(q, frame="body"),
            # as the README writes them: gravity passed
            "inverse_dynamics": lambda q, dq, x: r.inverse_dynamics(q, dq, x, gravity=G_BOOK),
            "mass_matrix": lambda q, dq, x: r.mass_matrix(q),
            "forward_dynamics": lambda q, dq, x: r.forward_dynamics(q, dq, x, gravity=G_BOOK),
        }
        self.batch = self.calls


class Pinocchio(Peer):
    def __init__(self, urdf: str, tip: str) -> None:
        import pinocchio as pin

        super().__init__()
        m = pin.buildModelFromUrdf(urdf)
        d, fid, local = m.createData(), m.getFrameId(tip), pin.ReferenceFrame.LOCAL

        def fk(q, dq, x):
            pin.forwardKinematics(m, d, q)
            return pin.updateFramePlacement(m, d, fid).homogeneous

        self.calls = {
            "fk": fk,
            "jacobian": lambda q, dq, x: pin.computeFrameJacobian(m, d, q, fid, local),
            "inverse_dynamics": lambda q, dq, x: pin.rnea(m, d, q, dq, x),
            "mass_matrix": lambda q, dq, x: pin.crba(m, d, q),
            "forward_dynamics": lambda q, dq, x: pin.aba(m, d, q, dq, x),
        }
        self.to_ours = {"jacobian": lambda j, q: vw_to_wv(j)}


class Dynibo(Peer):
    gravity = np.array([0.0, 0.0, -9.80665])  # fixed in dynibo (standard gravity); not a parameter

    def __init__(self, urdf: str, tip: str) -> None:
        import dynibo

        super().__init__()
        r = dynibo.Robot.from_urdf(urdf)
        tid, n = r.link_id(tip), r.joint_count
        jac, mass, tau, acc = np.empty(6 * n), np.empty(n * n), np.empty(n), np.empty(n)
        # dynibo has no batch call: a (N, n) array is refused ("'ndarray' object is not an instance of
        # 'ndarray'", its 1-D array type failing to extract); it takes one state at a time, writing into `out=`.
        self.calls = {
            "fk": lambda q, dq, x: r.forward_kinematics(q, tid),
            "jacobian": lambda q, dq, x: r.jacobian(q, tid, out=jac),
            "inverse_dynamics": lambda q, dq, x: r.inverse_dynamics(q, dq, x, out=tau),
            "mass_matrix": lambda q, dq, x: r.mass_matrix(q, out=mass),
            "forward_dynamics": lambda q, dq, x: r.forward_dynamics(q, dq, x, out=acc),
        }

        def pose(p, q=None):  # translation and quaternion (x, y, z, w)
            x, y, z, w = p.rotation_xyzw
            T = np.eye(4)
            T[:3, :3] = [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
            T[:3, 3] = p.translation
            return T

        def tip_frame(j, q):  # flat column-major 6×n, (ω, v) in world axes at the tip origin
            R = pose(r.forward_kinematics(q, tid))[:3, :3]
            j = j.reshape(n, 6).T
            return np.vstack([R.T @ j[:3], R.T @ j[3:]])

        self.to_ours = {"fk": pose, "jacobian": tip_frame, "mass_matrix": lambda m, q: m.reshape(n, n).T}


class Rtb(Peer):
    def __init__(self, urdf: str, tip: str) -> None:
        import roboticstoolbox as rtb
        from roboticstoolbox.models.URDF.URDFRobot import URDF_file

        super().__init__()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            links, name, _ = URDF_file(urdf)
            r = rtb.Robot(links, name=name)
        self.calls = {
            "fk": lambda q, dq, x: r.fkine(q, end=tip),
            "jacobian": lambda q, dq, x: r.jacobe(q, end=tip),
            "inverse_dynamics": lambda q, dq, x: r.rne(q, dq, x),
            "mass_matrix": lambda q, dq, x: r.inertia(q),
            "forward_dynamics": lambda q, dq, x: r.accel(q, dq, x),
        }
        # RTB's own (m, n) forms (a C loop for fkine, Python loops for the dynamics); jacobe has none.
        self.batch = {
            "fk": lambda Q, DQ, X: r.fkine(Q, end=tip),
            "inverse_dynamics": lambda Q, DQ, X: r.rne(Q, DQ, X),
            "mass_matrix": lambda Q, DQ, X: r.inertia(Q),
            "forward_dynamics": lambda Q, DQ, X: r.accel(Q, DQ, X),
        }
        self.to_ours = {"fk": lambda T, q: T.A, "jacobian": lambda j, q: vw_to_wv(j)}


class BookLibrary(Peer):
    """`modern_robotics` on screwkit's own lists (M, B, M_i, G_i, S): it checks the algorithms, not the URDF."""

    def __init__(self, robot: Robot) -> None:
        import modern_robotics as mr_book

        super().__init__()
        M, B, S, Ml, Gl = robot.home, robot.screws_body, robot.screws_space, robot.link_frames, robot.inertias
        f0 = np.zeros(6)
        self.calls = {
            "fk": lambda q, dq, x: mr_book.FKinBody(M, B, q),
            "jacobian": lambda q, dq, x: mr_book.JacobianBody(B, q),
            "inverse_dynamics": lambda q, dq, x: mr_book.InverseDynamics(q, dq, x, G_BOOK, f0, Ml, Gl, S),
            "mass_matrix": lambda q, dq, x: mr_book.MassMatrix(q, Ml, Gl, S),
            "forward_dynamics": lambda q, dq, x: mr_book.ForwardDynamics(q, dq, x, G_BOOK, f0, Ml, Gl, S),
        }


# name in the table, distribution, how it is built from (screwkit robot, original URDF, peers' copy, folder, tip)
PEERS: list[tuple[str, str, Callable[..., Peer]]] = [
    ("Pinocchio", "pin", lambda r, urdf, copy, folder, tip: Pinocchio(copy, tip)),
    ("dynibo", "dynibo", lambda r, urdf, copy, folder, tip: Dynibo(copy, tip)),
    ("RTB", "roboticstoolbox-python", lambda r, urdf, copy, folder, tip: Rtb(lumped_copy(r, urdf, folder), tip)),
    ("modern_robotics", "modern-robotics", lambda r, urdf, copy, folder, tip: BookLibrary(r)),
]
MODULES = {
    "pin": "pinocchio",
    "dynibo": "dynibo",
    "roboticstoolbox-python": "roboticstoolbox",
    "modern-robotics": "modern_robotics",
}


def installed() -> tuple[list[tuple[str, str, Callable[..., Peer]]], list[str]]:
    """The peers that import, and a line for each one that does not."""
    ok, missing = [], []
    for name, dist, build in PEERS:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                __import__(MODULES[dist])
            ok.append((name, dist, build))
        except ImportError as e:
            missing.append(f"{name} (`{dist}`): not installed ({e}); its columns are left out.")
    return ok, missing


def states(robot: Robot) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Seeded (Q, DQ, DDQ, TAU = RNEA(Q, DQ, DDQ)) for the batch; row 0 is the single call's state."""
    n = robot.dof
    rng = np.random.default_rng(1)
    Q = rng.uniform(np.maximum(robot.lower, -np.pi), np.minimum(robot.upper, np.pi), size=(BATCH, n))
    DQ, DDQ = rng.normal(size=(BATCH, n)), rng.normal(size=(BATCH, n))
    return Q, DQ, DDQ, robot.inverse_dynamics(Q, DQ, DDQ)


def max_difference(peer: Peer, ours: Screwkit, robot: Robot, op: str, q, dq, ddq, tau) -> float:
    """Largest |peer - screwkit| on one state, in screwkit's conventions (gravity: the peer's)."""
    x = ddq if op == "inverse_dynamics" else tau
    theirs = peer.to_ours.get(op, lambda result, q: result)(peer.calls[op](q, dq, x), q)
    g = peer.gravity
    reference = {
        "inverse_dynamics": lambda: robot.inverse_dynamics(q, dq, ddq, gravity=g),
        "forward_dynamics": lambda: robot.forward_dynamics(q, dq, tau, gravity=g),
    }.get(op, lambda: ours.calls[op](q, dq, x))()
    return float(np.max(np.abs(np.asarray(theirs) - reference)))


def robot_rows(label: str, urdf: str, tip: str, peers: list, folder: str, quick: bool) -> tuple[list, list, list]:
    """(timing rows, check rows, notes) for one robot."""
    single_budget, batch_budget = (SINGLE_BUDGET / 10, BATCH_BUDGET / 10) if quick else (SINGLE_BUDGET, BATCH_BUDGET)
    robot = Robot.from_urdf(urdf, tip=tip)
    copy = peer_urdf(urdf, set(robot.joint_names), folder)
    Q, DQ, DDQ, TAU = states(robot)
    q, dq, ddq, tau = Q[0], DQ[0], DDQ[0], TAU[0]
    ours = Screwkit(robot)
    built, notes = {}, []
    for name, _, build in peers:
        try:
            built[name] = build(robot, urdf, copy, folder, tip)
        except Exception as e:  # a peer that cannot load the robot is reported, not fatal
            notes.append(f"{name} cannot load the {label}: {type(e).__name__}: {e}")
    if "RTB" in built:  # what RTB computes on the copy without the lumping (see the note)
        plain = Rtb(copy, tip)
        off = ", ".join(f"`{op}` {max_difference(plain, ours, robot, op, q, dq, ddq, tau):.1e}" for op in OPS[2:])
        notes.append(f"RTB on the {label}'s copy without the lumping differs from screwkit by: {off}.")
    timing_rows, check_rows = [], []
    for op in OPS:
        X = DDQ if op == "inverse_dynamics" else TAU
        check = [
            max_difference(built[name], ours, robot, op, q, dq, ddq, tau) if name in built else None
            for name, _, _ in peers
        ]
        check_rows.append((label, op, check))
        state = (q, dq, X[0])
        # Single calls: every peer's interleaved with screwkit's, round by round.
        calls = {"screwkit": ours.calls[op]} | {name: built[name].calls[op] for name, _, _ in peers if name in built}
        single = timed_together({name: functools.partial(f, *state) for name, f in calls.items()}, single_budget)
        batch = {"screwkit": (timed(lambda f=ours.batch[op], s=(Q, DQ, X): f(*s), batch_budget, BATCH), "")}
        for name, _, _ in peers:
            if name not in built:
                continue
            peer = built[name]
            k = int(min(BATCH, max(LOOP_MIN, batch_budget / single[name][0])))
            states_k = (Q[:k], DQ[:k], X[:k])
            if op in peer.batch:
                run, how = (lambda f=peer.batch[op], s=states_k: f(*s)), "own batch call"
            else:
                run, how = (lambda f=peer.calls[op], s=states_k: [f(*x) for x in zip(*s, strict=True)]), "loop"
            batch[name] = (timed(run, batch_budget, k), how if k == BATCH else f"{how}, {k:,} items")
        timing_rows.append((label, f"`{op}` single call", {name: (t, "") for name, t in single.items()}))
        timing_rows.append((label, f"`{op}` batch of {BATCH:,}, per item", batch))
    return timing_rows, check_rows, notes


def versions(peers: list) -> str:
    return ", ".join(f"{name} {importlib.metadata.version(dist)}" for name, dist, _ in peers)


def peers_section(root: str, quick: bool) -> tuple[dict, list[dict]]:
    """The section against every peer, as markdown lines, and its goals (against Pinocchio)."""
    from report import goal

    start = time.perf_counter()
    peers, missing = installed()
    timing_rows, check_rows, notes = [], [], []
    with tempfile.TemporaryDirectory() as folder:
        for label, path, tip in ROBOTS:
            t, c, n = robot_rows(label, os.path.join(root, path), tip, peers, folder, quick)
            timing_rows += t
            check_rows += c
            notes += n
    names = [name for name, _, _ in peers]
    lines = [
        f"Chapters 4-5 and 8 from Python, all peers ({versions(peers)}): the UR5 to `tool0`, the Panda's 7-joint "
        "arm to `panda_link8`. Each peer cell is its time, then screwkit's time divided by it (below 1: screwkit "
        f"is faster). A batch is screwkit's one call on {BATCH:,} states; a peer is timed on its own batch call "
        "or on a Python loop, over as many of the states as fit a timing (shown when fewer than all):",
        "",
        "| robot | operation | screwkit | " + " | ".join(f"{n} | screwkit/{n}" for n in names) + " |",
        "|---|---|---|" + "---|---|" * len(names),
    ]
    for label, op, cells in timing_rows:
        line = f"| {label} | {op} | {cell(*cells['screwkit'])} |"
        for name in names:
            if name in cells:
                line += f" {cell(*cells[name])} | {ratio(cells['screwkit'][0][0] / cells[name][0][0])} |"
            else:
                line += " n/a | |"
        lines.append(line)
    lines += [
        "",
        "Largest difference from screwkit on one random state (q, q̇, q̈ and τ = RNEA(q, q̇, q̈)), after "
        "converting conventions:",
        "",
        "| robot | operation | " + " | ".join(names) + " |",
        "|---|---|" + "---|" * len(names),
    ]
    for label, op, diffs in check_rows:
        lines.append(f"| {label} | `{op}` | " + " | ".join("n/a" if d is None else f"{d:.1e}" for d in diffs) + " |")
    lines += [
        "",
        "What each computes, and what the check converts. fk: the tip pose, a 4×4 array (screwkit, Pinocchio, "
        "`modern_robotics`), an SE3 (RTB) or a Pose object holding a translation and a quaternion (dynibo, which "
        "so skips building a matrix). Jacobian: screwkit's body Jacobian J_b in (ω, v); Pinocchio's LOCAL frame "
        "Jacobian and RTB's `jacobe` are the same in (v, ω); dynibo has only its world-aligned Jacobian at the "
        "tip origin, (ω, v), rotated into the tip frame for the check. dynibo's gravity is 9.80665 m/s² and "
        "fixed, so its RNEA and ABA are checked against screwkit with that gravity. The peers load a copy of "
        "the URDF without geometry and with the Panda's fingers welded at 0 (screwkit lumps them into its tip "
        "link). RTB's copy also has the inertia of the links welded after a "
        "joint lumped into that joint's link, because RTB 1.5's `rne` composes the offsets of sibling fixed "
        "links (the Panda's hand, TCP and two fingers) as if they were in series (see below). dynibo is given "
        "`out=` buffers (its fast path). `modern_robotics` runs on screwkit's own lists (M, B, M_i, G_i, S), "
        "so it checks the recursions, not the URDF import.",
    ]
    for line in missing + notes:
        lines += ["", line]
    print(f"\n(The section against every peer took {time.perf_counter() - start:.0f} s.)")
    goals = []
    if "Pinocchio" in names:
        single = [r for r in timing_rows if "single call" in r[1] and "Pinocchio" in r[2]]
        batch = [r for r in timing_rows if "batch" in r[1] and "Pinocchio" in r[2]]
        s_ratios = [cells["screwkit"][0][0] / cells["Pinocchio"][0][0] for _, _, cells in single]
        b_speedups = [cells["Pinocchio"][0][0] / cells["screwkit"][0][0] for _, _, cells in batch]
        goals.append(goal("peers", "single calls from Python: at most 0.7x Pinocchio's time",
                          f"{min(s_ratios):.2f}-{max(s_ratios):.2f}x", max(s_ratios) <= 0.7))
        goals.append(goal("peers", f"batches of {BATCH:,} from Python, gravity passed: at least 20x faster per item "
                          "than a Python loop over Pinocchio", f"{min(b_speedups):.2f}-{max(b_speedups):.1f}x",
                          min(b_speedups) >= 20))
    else:
        goals.append(goal("peers", "single calls and batches against Pinocchio from Python", "Pinocchio not installed",
                          False))
    title = "From Python: Chapters 4-5 and 8 against every peer"
    return {"key": "peers", "title": title, "body_lines": lines}, goals


def fmt(t: float) -> str:
    return f"{t * 1e3:.2f} ms" if t >= 1e-3 else fmt_us(t)


def ratio(r: float) -> str:
    return f"{r:.2f}" if r >= 0.1 else f"1/{1 / r:,.0f}"


def cell(t: Timing, how: str) -> str:
    return f"{fmt(t[0])} ({fmt(t[1])}-{fmt(t[2])})" + (f", {how}" if how else "")
