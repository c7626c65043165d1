"""Side-by-side timings: screwkit against the book's own library (`modern-robotics`), in one run.

Run with `make bench` (or `python benches/compare.py`). Prints markdown tables with the machine,
versions and commit; with `--fragment PATH` it also writes its sections (the book's library, every
Python peer, Chapters 9 and 11) as JSON for benches/report.py, which assembles docs/benchmarks.md
from them. The Pinocchio-only table (`robot_benchmarks`) is printed, not published: the section
against every peer supersedes it. Each figure is the median of REPEATS timings
(each of `number` calls), with the spread (min-max over the repeats) beside it. The section against every
Python peer (Pinocchio, dynibo, the Robotics Toolbox, `modern_robotics`) is in peers.py; `--only-peers` runs it alone.
"""

from __future__ import annotations

import argparse
import datetime
import platform
import statistics
import sys
import timeit
from collections.abc import Callable
from pathlib import Path

import modern_robotics as mr_book
import numpy as np
import screwkit
from screwkit import mr, se3, so3

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from helpers import example_robot_data_dir  # noqa: E402  (the one locator, shared with the tests)

REPEATS = 7
BATCH = 100_000


def per_call(f: Callable[[], object], number: int) -> tuple[float, float, float]:
    """Median, min and max seconds per call over REPEATS timings of `number` calls."""
    f()
    runs = [t / number for t in timeit.repeat(f, number=number, repeat=REPEATS)]
    return statistics.median(runs), min(runs), max(runs)


def fmt(t: float) -> str:
    return f"{t * 1e9:.0f} ns" if t < 1e-6 else f"{t * 1e6:.2f} µs"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer calls per timing (a smoke run)")
    parser.add_argument("--only-peers", action="store_true", help="only the section against all peers (peers.py)")
    parser.add_argument("--fragment", metavar="PATH", help="also write the sections as JSON for benches/report.py")
    args = parser.parse_args()
    scale = 0.1 if args.quick else 1.0
    from peers import peers_section  # Chapters 4-5 and 8 against every peer (benches/peers.py)
    from trajectory_bench import trajectory_section  # Chapters 9 and 11 (benches/trajectory_bench.py)

    root = str(example_robot_data_dir())
    if args.only_peers:
        print_header()
        print("\n" + "\n".join(peers_section(root, args.quick)[0]["body_lines"]))
        return

    rng = np.random.default_rng(0)
    twist = np.array([0.3, -1.1, 0.7, 0.5, 0.2, -1.4])
    se3mat = mr_book.VecTose3(twist)
    T = mr_book.MatrixExp6(se3mat)
    R = T[:3, :3]
    so3mat = se3mat[:3, :3]
    twists = rng.normal(size=(BATCH, 6))
    Ts = se3.exp(twists)

    n_book, n_ours = int(2000 * scale) or 1, int(50_000 * scale) or 1
    rows = []

    def pair(name: str, book: Callable[[], object], ours: Callable[[], object], goal: float) -> None:
        b, o = per_call(book, n_book), per_call(ours, n_ours)
        rows.append((name, b, o, b[0] / o[0], goal))

    pair("MatrixExp3", lambda: mr_book.MatrixExp3(so3mat), lambda: mr.MatrixExp3(so3mat), 0)
    pair("MatrixLog3", lambda: mr_book.MatrixLog3(R), lambda: mr.MatrixLog3(R), 0)
    pair("MatrixExp6", lambda: mr_book.MatrixExp6(se3mat), lambda: mr.MatrixExp6(se3mat), 20)
    pair("MatrixLog6", lambda: mr_book.MatrixLog6(T), lambda: mr.MatrixLog6(T), 20)
    pair("Adjoint", lambda: mr_book.Adjoint(T), lambda: mr.Adjoint(T), 0)
    pair("TransInv", lambda: mr_book.TransInv(T), lambda: mr.TransInv(T), 0)
    ur5 = screwkit.robots.load("ur5")
    slist, home, q6 = ur5.screws_space, ur5.home, np.full(6, 0.3)
    pair("FKinSpace (UR5)", lambda: mr_book.FKinSpace(home, slist, q6), lambda: mr.FKinSpace(home, slist, q6), 100)
    pair("JacobianSpace (UR5)", lambda: mr_book.JacobianSpace(slist, q6), lambda: mr.JacobianSpace(slist, q6), 100)
    mlist, glist = ur5.link_frames, ur5.inertias
    dq6, g3, ftip = np.full(6, 0.2), np.array([0, 0, -9.81]), np.ones(6)
    n_slow = max(1, int(20 * scale))
    for name, book, ours in [
        ("InverseDynamics (UR5)", lambda: mr_book.InverseDynamics(q6, dq6, dq6, g3, ftip, mlist, glist, slist),
         lambda: mr.InverseDynamics(q6, dq6, dq6, g3, ftip, mlist, glist, slist)),
        ("MassMatrix (UR5)", lambda: mr_book.MassMatrix(q6, mlist, glist, slist),
         lambda: mr.MassMatrix(q6, mlist, glist, slist)),
        ("ForwardDynamics (UR5)", lambda: mr_book.ForwardDynamics(q6, dq6, dq6, g3, ftip, mlist, glist, slist),
         lambda: mr.ForwardDynamics(q6, dq6, dq6, g3, ftip, mlist, glist, slist)),
    ]:
        b, o = per_call(book, n_slow), per_call(ours, n_ours)
        rows.append((name, b, o, b[0] / o[0], 1000))

    # Batches: screwkit's per-item time on 100,000 items against one book call each.
    n_batch = max(1, int(10 * scale))
    batch_rows = []
    for name, book, ours, goal in [
        ("se3.exp", lambda: mr_book.MatrixExp6(se3mat), lambda: se3.exp(twists), 200),
        ("se3.log", lambda: mr_book.MatrixLog6(T), lambda: se3.log(Ts), 200),
        ("so3.exp", lambda: mr_book.MatrixExp3(so3mat), lambda: so3.exp(twists[:, :3]), 0),
    ]:
        b = per_call(book, n_book)
        o = tuple(x / BATCH for x in per_call(ours, n_batch))
        batch_rows.append((name, b, o, b[0] / o[0], goal))

    robot_rows = robot_benchmarks(scale)

    print_header()
    book, book_goals = book_section(rows, batch_rows)
    print("\n" + "\n".join(book["body_lines"]))
    print_robot_rows(robot_rows)
    peers, peers_goals = peers_section(root, args.quick)
    print("\n" + "\n".join(peers["body_lines"]))
    trajectory, trajectory_goals = trajectory_section(root, args.quick)
    print("\n" + "\n".join(trajectory["body_lines"]))
    if args.fragment:
        from report import section, version, write_fragment

        sections = [section(s["key"], s["title"], s["body_lines"]) for s in (book, peers, trajectory)]
        dists = ("modern-robotics", "dynibo", "roboticstoolbox-python", "toppra", "example-robot-data")
        versions = {dist: version(dist) for dist in dists}
        write_fragment(args.fragment, "benches/compare.py", sections, book_goals + peers_goals + trajectory_goals,
                       versions, quick=args.quick)


def book_section(rows: list, batch_rows: list) -> tuple[dict, list[dict]]:
    """The section against the book's library, as markdown lines, and its goals."""
    from report import goal

    lines = [
        "Single calls, `screwkit.mr` against `modern_robotics` (same function, same input). Each figure is the "
        f"median of {REPEATS} timings, the spread (min-max) in brackets:",
        "",
        "| function | modern_robotics | screwkit.mr | speed-up | goal |",
        "|---|---|---|---|---|",
    ]
    for name, b, o, ratio, g in rows:
        lines.append(f"| `{name}` | {fmt(b[0])} ({fmt(b[1])}-{fmt(b[2])}) | {fmt(o[0])} ({fmt(o[1])}-{fmt(o[2])}) "
                     f"| {ratio:.0f}x | {f'≥ {g}x' if g else ''} |")
    lines += [
        "",
        f"Batches of {BATCH:,} items, per item, against one `modern_robotics` call:",
        "",
        "| operation | modern_robotics per call | screwkit per item | speed-up | goal |",
        "|---|---|---|---|---|",
    ]
    for name, b, o, ratio, g in batch_rows:
        lines.append(f"| `{name}` | {fmt(b[0])} | {fmt(o[0])} ({fmt(o[1])}-{fmt(o[2])}) | {ratio:.0f}x "
                     f"| {f'≥ {g}x' if g else ''} |")
    goals = []
    for what, table in [("`screwkit.mr` single calls", rows),
                        (f"`se3`/`so3` batches of {BATCH:,}, per item,", batch_rows)]:
        with_goal = [(name, ratio, g) for name, _, _, ratio, g in table if g]
        missed = [f"`{name}` {ratio:.0f}x (goal {g}x)" for name, ratio, g in with_goal if ratio < g]
        measured = (f"{len(with_goal) - len(missed)} of {len(with_goal)} met"
                    + (f"; missed: {', '.join(missed)}" if missed else ""))
        goals.append(goal("book", f"{what} against `modern_robotics`: each one's speed-up goal", measured,
                          not missed))
    return {"key": "book", "title": "From Python: the book's library (`modern_robotics`)", "body_lines": lines}, goals


def print_header() -> None:
    from importlib.metadata import version

    from report import commit, cpu_name

    print(f"screwkit {screwkit.__version__} (commit {commit()}), modern-robotics {version('modern-robotics')}, "
          f"numpy {np.__version__}, Python {platform.python_version()}")
    print(f"{cpu_name()}, {platform.machine()}, {len(__import__('os').sched_getaffinity(0))} cores; "
          f"{datetime.date.today().isoformat()}; median of {REPEATS} repeats, spread min-max\n")


def robot_benchmarks(scale: float) -> list[tuple[str, str, tuple, tuple, float, str]]:
    """Chapters 4-5 on the UR5 and the Panda, loaded from the same URDFs by both libraries."""
    import os

    import pinocchio as pin
    from screwkit import Robot

    root = str(example_robot_data_dir())
    rows = []
    n_single, n_batch = int(20_000 * scale) or 1, 10_000
    for label, path, tip in [
        ("UR5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
        ("Panda", "panda_description/urdf/panda.urdf", "panda_link8"),
    ]:
        urdf = os.path.join(root, path)
        robot = Robot.from_urdf(urdf, tip=tip)
        model = pin.buildModelFromUrdf(urdf)
        data, fid, n = model.createData(), model.getFrameId(tip), robot.dof
        rng = np.random.default_rng(1)
        Q = rng.uniform(np.maximum(robot.lower, -np.pi), np.minimum(robot.upper, np.pi), size=(n_batch, n))
        QP = np.tile(pin.neutral(model), (n_batch, 1))
        QP[:, :n] = Q  # the chain joints come first in both models (the Panda's fingers stay at 0)
        q, qp = Q[0], QP[0]

        def pin_fk(qp=qp, model=model, data=data, fid=fid):
            pin.forwardKinematics(model, data, qp)
            return pin.updateFramePlacement(model, data, fid).homogeneous

        def pin_jac(qp=qp, model=model, data=data, fid=fid):
            return pin.computeFrameJacobian(model, data, qp, fid, pin.ReferenceFrame.WORLD)

        def pin_fk_loop(QP=QP, model=model, data=data, fid=fid):
            # a Python user of Pinocchio collects the 4×4 poses as screwkit returns them
            return [pin_fk(x, model, data, fid) for x in QP]

        def pin_jac_loop(QP=QP, model=model, data=data, fid=fid):
            return [pin_jac(x, model, data, fid) for x in QP]

        single = [
            ("fk", lambda r=robot, q=q: r.fk(q), pin_fk),
            ("jacobian", lambda r=robot, q=q: r.jacobian(q), pin_jac),
        ]
        for op, ours, theirs in single:
            o, p = per_call(ours, n_single), per_call(theirs, n_single)
            rows.append((label, f"`{op}` single call", o, p, p[0] / o[0], "≥ 1x"))
        # Chapter 8: the Panda's fingers are held at zero in both (screwkit lumps them; in Pinocchio
        # they are joints at q = 0 with zero velocity and acceleration, which gives the same torques
        # on the arm joints).
        nv = model.nv
        DQ = rng.normal(size=(n_batch, n))
        DDQ = rng.normal(size=(n_batch, n))
        VP, AP = np.zeros((n_batch, nv)), np.zeros((n_batch, nv))
        VP[:, :n], AP[:, :n] = DQ, DDQ
        dq, ddq, vp, ap = DQ[0], DDQ[0], VP[0], AP[0]
        tau = robot.inverse_dynamics(q, dq, ddq)
        taup = np.zeros(nv)
        taup[:n] = tau
        TAU = robot.inverse_dynamics(Q, DQ, DDQ)
        TAUP = np.zeros((n_batch, nv))
        TAUP[:, :n] = TAU

        def pin_rnea_loop(QP=QP, VP=VP, AP=AP, model=model, data=data):
            return [pin.rnea(model, data, x, v, a) for x, v, a in zip(QP, VP, AP, strict=True)]

        def pin_crba_loop(QP=QP, model=model, data=data):
            return [pin.crba(model, data, x) for x in QP]

        def pin_aba_loop(QP=QP, VP=VP, TAUP=TAUP, model=model, data=data):
            return [pin.aba(model, data, x, v, t) for x, v, t in zip(QP, VP, TAUP, strict=True)]

        dyn_single = [
            ("inverse_dynamics", lambda r=robot, q=q, dq=dq, ddq=ddq: r.inverse_dynamics(q, dq, ddq),
             lambda m=model, d=data, qp=qp, vp=vp, ap=ap: pin.rnea(m, d, qp, vp, ap)),
            ("mass_matrix", lambda r=robot, q=q: r.mass_matrix(q), lambda m=model, d=data, qp=qp: pin.crba(m, d, qp)),
            ("forward_dynamics", lambda r=robot, q=q, dq=dq, tau=tau: r.forward_dynamics(q, dq, tau),
             lambda m=model, d=data, qp=qp, vp=vp, taup=taup: pin.aba(m, d, qp, vp, taup)),
        ]
        for op, ours, theirs in dyn_single:
            o, p = per_call(ours, n_single), per_call(theirs, n_single)
            rows.append((label, f"`{op}` single call", o, p, p[0] / o[0], "≥ 1x"))
        for op, ours, theirs in [
            ("fk", lambda r=robot, Q=Q: r.fk(Q), pin_fk_loop),
            ("jacobian", lambda r=robot, Q=Q: r.jacobian(Q), pin_jac_loop),
            ("inverse_dynamics", lambda r=robot, Q=Q, DQ=DQ, DDQ=DDQ: r.inverse_dynamics(Q, DQ, DDQ), pin_rnea_loop),
            ("mass_matrix", lambda r=robot, Q=Q: r.mass_matrix(Q), pin_crba_loop),
            ("forward_dynamics", lambda r=robot, Q=Q, DQ=DQ, T=TAU: r.forward_dynamics(Q, DQ, T), pin_aba_loop),
        ]:
            o = tuple(x / n_batch for x in per_call(ours, max(1, int(20 * scale))))
            p = tuple(x / n_batch for x in per_call(theirs, 1))
            rows.append((label, f"`{op}` batch of {n_batch:,}, per item", o, p, p[0] / o[0], "≥ 4x"))
    return rows


def print_robot_rows(rows: list) -> None:
    print("\nChapters 4-5 and 8 from Python, screwkit against Pinocchio (same URDF; Pinocchio's Jacobian is its "
          "WORLD frame Jacobian, the batch is a Python loop over Pinocchio calls):\n")
    print("| robot | operation | screwkit | Pinocchio | speed-up | goal |")
    print("|---|---|---|---|---|---|")
    for label, op, o, p, ratio, goal in rows:
        print(f"| {label} | {op} | {fmt(o[0])} ({fmt(o[1])}-{fmt(o[2])}) | {fmt(p[0])} ({fmt(p[1])}-{fmt(p[2])}) "
              f"| {ratio:.1f}x | {goal} |")


if __name__ == "__main__":
    main()
