"""Chapters 9 and 11 in `make bench` (compare.py calls `trajectory_section`): time-optimal scaling against toppra,
and a course-style `mr.ForwardDynamicsTrajectory` against the book's library."""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from xml.etree import ElementTree

import modern_robotics as mr_book
import numpy as np
import screwkit
from screwkit import mr, trajectory

GRID = 1001  # samples of s, the same for both
FDT_ROWS, FDT_STEPS = 200, 200  # the course's ForwardDynamicsTrajectory: 200 rows × 200 Euler steps
BOOK_ROWS = 3  # the book's library is timed on this many rows (2 intervals) and extrapolated


def _best(f: Callable[[], object], repeats: int) -> float:
    f()
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        out.append(time.perf_counter() - t)
    return min(out)


def _fmt(t: float) -> str:
    return f"{t * 1e3:.2f} ms" if t < 1 else f"{t:.2f} s"


class _TopprapPath:
    def __init__(self, path: trajectory.JointPath) -> None:
        self.path = path

    def __call__(self, s: object, order: int = 0) -> np.ndarray:
        scalar = np.isscalar(s)
        out = self.path.sample(np.atleast_1d(s))[order]
        return out[0] if scalar else out

    @property
    def dof(self) -> int:
        return self.path.dof

    @property
    def path_interval(self) -> np.ndarray:
        return np.array([0.0, 1.0])

    @property
    def waypoints(self) -> None:
        return None


def time_optimal_rows(root: str, repeats: int) -> list[tuple[str, float, float, float, float]]:
    """(robot, screwkit s, toppra s, screwkit T, toppra T) on a seeded random path per robot."""
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    ta.setup_logging("WARNING")
    geometric_path = type("P", (_TopprapPath, ta.interpolator.AbstractGeometricPath), {})
    rows = []
    for label, rel, tip in [("UR5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
                            ("Panda", "panda_description/urdf/panda.urdf", "panda_hand")]:
        xml = Path(os.path.join(root, rel)).read_text()
        robot = screwkit.Robot.from_urdf(xml, tip=tip)
        efforts = {j.get("name"): float(j.find("limit").get("effort"))  # type: ignore[union-attr]
                   for j in ElementTree.fromstring(xml).iter("joint") if j.find("limit") is not None}
        effort = np.array([efforts[n] for n in robot.joint_names])
        rng = np.random.default_rng(0)
        mid, half = (robot.lower + robot.upper) / 2, 0.4 * (robot.upper - robot.lower)
        path = trajectory.waypoints(rng.uniform(mid - half, mid + half, size=(4, robot.dof)))
        grid = np.linspace(0.0, 1.0, GRID)
        torque = constraint.JointTorqueConstraint(
            lambda q, qd, qdd, r=robot: r.inverse_dynamics(q, qd, qdd), np.vstack([-effort, effort]).T,
            np.zeros(robot.dof), discretization_scheme=constraint.DiscretizationType.Collocation)

        def theirs(path=path, torque=torque, grid=grid) -> float:
            _, sd, *_ = algo.TOPPRA([torque], geometric_path(path), gridpoints=grid).compute_parameterization(0, 0)
            return float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))

        def ours(robot=robot, path=path, effort=effort) -> float:
            return screwkit.time_optimal(robot, path, -effort, effort, grid=GRID).duration

        rows.append((label, _best(ours, repeats), _best(theirs, repeats), ours(), theirs()))
    return rows


def forward_dynamics_trajectory(repeats: int) -> tuple[float, float]:
    """(screwkit s, book s extrapolated) for the course-style run on the book's UR5 lists."""
    ur5 = screwkit.robots.load("ur5")
    mlist, glist, slist = ur5.link_frames, ur5.inertias, ur5.screws_space
    q0, dq0, g = np.full(6, 0.1), np.zeros(6), [0.0, 0.0, -9.81]
    taus = np.tile(np.linspace(-1.0, 1.0, 6), (FDT_ROWS, 1))
    ftips = np.zeros((FDT_ROWS, 6))
    dt = 0.01

    def ours() -> object:
        return mr.ForwardDynamicsTrajectory(q0, dq0, taus, g, ftips, mlist, glist, slist, dt, FDT_STEPS)

    def book() -> object:
        return mr_book.ForwardDynamicsTrajectory(q0, dq0, taus[:BOOK_ROWS], g, ftips[:BOOK_ROWS], mlist, glist,
                                                 slist, dt, FDT_STEPS)

    t_ours = _best(ours, repeats)
    t = time.perf_counter()
    book()
    t_book = (time.perf_counter() - t) * (FDT_ROWS - 1) / (BOOK_ROWS - 1)
    return t_ours, t_book


def trajectory_section(root: str, quick: bool) -> tuple[dict, list[dict]]:
    """Chapters 9 and 11 as markdown lines, and their goals."""
    from report import goal, version

    repeats = 2 if quick else 5
    lines = [
        f"Chapter 9: time-optimal time scaling of a seeded random path through 4 waypoints ({GRID} samples "
        f"of s, torque limits from the URDF), against toppra {version('toppra')} on the same path, grid and limits "
        "(toppra's collocation scheme, with screwkit's inverse dynamics as its `inv_dyn`); best of "
        f"{repeats}:",
        "",
        "| robot | screwkit | toppra | speed-up | goal | total time screwkit / toppra |",
        "|---|---|---|---|---|---|",
    ]
    speedups = []
    for label, o, p, t_o, t_p in time_optimal_rows(root, repeats):
        speedups.append((label, p / o))
        lines.append(f"| {label} | {_fmt(o)} | {_fmt(p)} | {p / o:.0f}x | ≥ 10x | {t_o:.6f} s / {t_p:.6f} s "
                     f"({(t_o - t_p) / t_p:+.1e}) |")
    t_ours, t_book = forward_dynamics_trajectory(1 if quick else 3)
    lines += [
        "",
        f"Chapter 11: a course-style `mr.ForwardDynamicsTrajectory` (UR5, {FDT_ROWS} rows × {FDT_STEPS} Euler "
        f"steps each); the book's library timed on {BOOK_ROWS} rows and extrapolated:",
        "",
        "| run | modern_robotics | screwkit.mr | speed-up | goal |",
        "|---|---|---|---|---|",
        f"| {FDT_ROWS} × {FDT_STEPS} | {_fmt(t_book)} (extrapolated) | {_fmt(t_ours)} | {t_book / t_ours:.0f}x "
        "| under 1 s |",
    ]
    goals = [
        goal("trajectory", "time-optimal scaling: at least 10x faster than toppra",
             ", ".join(f"{label} {x:.0f}x" for label, x in speedups), min(x for _, x in speedups) >= 10),
        goal("trajectory", f"`mr.ForwardDynamicsTrajectory`, {FDT_ROWS} × {FDT_STEPS} steps: under 1 s",
             _fmt(t_ours), t_ours < 1.0),
    ]
    title = "Chapters 9 and 11: time-optimal scaling and simulation"
    return {"key": "trajectory", "title": title, "body_lines": lines}, goals
