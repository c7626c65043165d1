"""Inverse kinematics side by side, on the benchmark protocol: random configurations inside the
joint limits (seeded), their forward-kinematics poses as targets, one solve per target.

Solvers: screwkit's ``Robot.ik`` (one call per target, and all targets in one batch call), the
Robotics Toolbox's ``ik_LM`` (C++, where installed) and the book library's ``IKinSpace`` (pure
Python Newton-Raphson from the middle of the joint ranges, no limits). Every answer is judged the
same way, here: converged means ‖ω_b‖ ≤ 1e-6 and ‖v_b‖ ≤ 1e-6 for the twist log(T_sb(q)⁻¹ T_sd)
by screwkit's FK, with q inside the joint limits. The Toolbox's own tolerance is on
E = ½‖e‖², so it is given 5e-13 (‖e‖ ≤ 1e-6).

Run with `make bench`, or `python benches/ik.py [--targets N] [--fragment PATH]` (`--fragment` also
writes the section as JSON for benches/report.py, which assembles docs/benchmarks.md).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import warnings
from pathlib import Path

import modern_robotics as mr_book
import numpy as np
import screwkit
from screwkit import se3

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from helpers import example_robot_data_dir, urdf_path  # noqa: E402

TOL = 1e-6
SEED = 20261213
ROBOTS = {
    "UR5": ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    "Panda": ("panda_description/urdf/panda.urdf", "panda_link8"),
}


def pose_errors(robot: screwkit.Robot, q: np.ndarray, T_d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    T = robot.fk(q)
    inv = np.linalg.inv(T)
    V = se3.log(se3.project(inv @ T_d))
    return np.linalg.norm(V[..., :3], axis=-1), np.linalg.norm(V[..., 3:], axis=-1)


def judged(robot: screwkit.Robot, q: np.ndarray, T_d: np.ndarray) -> np.ndarray:
    ok = np.all(np.isfinite(q), axis=-1)
    q = np.where(ok[:, None], q, 0.0)
    ew, ev = pose_errors(robot, q, T_d)
    inside = np.all((q >= robot.lower - 1e-12) & (q <= robot.upper + 1e-12), axis=-1)
    return ok & (ew <= TOL) & (ev <= TOL) & inside


def timed(solve, targets: np.ndarray, n: int) -> tuple[list[float], np.ndarray]:
    times, qs = [], np.full((len(targets), n), np.nan)
    for i, T in enumerate(targets):
        t0 = time.perf_counter()
        q = solve(T)
        times.append(time.perf_counter() - t0)
        if q is not None:
            qs[i] = q
    return times, qs


def row(name: str, times: list[float], ok: np.ndarray) -> str:
    t = sorted(times)
    p95 = t[min(len(t) - 1, int(0.95 * len(t)))]
    return (f"| {name} | {statistics.median(t) * 1e6:.1f} µs | {p95 * 1e6:.1f} µs | {statistics.mean(t) * 1e6:.1f} µs "
            f"| {ok.mean():.2%} |")


def toolbox():
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import roboticstoolbox as rtb
            import xacrodoc.packages
    except ImportError:
        return None
    xacrodoc.packages.update_package_cache({"example-robot-data": str(example_robot_data_dir().parent)})
    return rtb


def bench_robot(label: str, path: str, tip: str, args: argparse.Namespace, rtb) -> tuple[list[str], dict]:
    """The table rows of one robot, and {solver: (median s per solve, success rate)} for the goals."""
    robot = screwkit.Robot.from_urdf(urdf_path(path), tip=tip)
    rng = np.random.default_rng(SEED)
    q_true = rng.uniform(robot.lower, robot.upper, size=(args.targets, robot.dof))
    targets = robot.fk(q_true)
    n = robot.dof
    lines, stats = [], {}
    times, qs = timed(lambda T: robot.ik(T).q, targets, n)
    ok = judged(robot, qs, targets)
    lines.append(row(f"{label}: screwkit `Robot.ik`", times, ok))
    stats["screwkit"] = (statistics.median(times), float(ok.mean()))
    t0 = time.perf_counter()
    batch = robot.ik(targets)
    per = (time.perf_counter() - t0) / len(targets)
    ok = judged(robot, batch.q, targets)
    lines.append(f"| {label}: screwkit `Robot.ik`, one batch call (all threads) | | | {per * 1e6:.1f} µs | "
                 f"{ok.mean():.2%} |")
    if rtb is not None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ets = rtb.Robot.URDF(urdf_path(path)).ets(end=tip)

        def rtb_solve(T):
            sol = ets.ik_LM(T, tol=0.5 * TOL**2)
            return np.asarray(sol.q)

        times, qs = timed(rtb_solve, targets, n)
        ok = judged(robot, qs, targets)
        lines.append(row(f"{label}: Robotics Toolbox `ik_LM` (C++)", times, ok))
        stats["rtb"] = (statistics.median(times), float(ok.mean()))
    else:
        lines.append(f"| {label}: Robotics Toolbox `ik_LM` | not installed | | | |")
    few = targets[: args.book_targets]
    mid = np.where(np.isfinite(robot.lower) & np.isfinite(robot.upper), 0.5 * (robot.lower + robot.upper), 0.0)
    S, M = robot.screws_space, robot.home
    times, qs = timed(lambda T: mr_book.IKinSpace(S, M, T, mid.copy(), TOL, TOL)[0], few, n)
    lines.append(row(f"{label}: `modern_robotics.IKinSpace` ({len(few)} targets)", times, judged(robot, qs, few)))
    times, qs = timed(lambda T: screwkit.mr.IKinSpace(S, M, T, mid, TOL, TOL)[0], few, n)
    lines.append(row(f"{label}: `screwkit.mr.IKinSpace` ({len(few)} targets)", times, judged(robot, qs, few)))
    return lines, stats


def ik_section(args: argparse.Namespace) -> tuple[dict, list[dict]]:
    """The inverse-kinematics section as markdown lines, and its goals (against the Robotics Toolbox)."""
    from report import goal

    rtb = toolbox()
    lines = [
        f"{args.targets:,} configurations drawn uniformly inside the joint limits (seed {SEED}) on the UR5 "
        "(to `tool0`) and the Panda (to `panda_link8`), their FK poses as targets, one solve per target from "
        f"each solver's default start. Success: ‖ω_b‖ ≤ {TOL:g} and ‖v_b‖ ≤ {TOL:g} for log(T_sb(q)⁻¹ T_sd), "
        "with q inside the limits, judged the same way for every solver. The Toolbox's `ik_LM` bounds "
        "E = ½‖e‖², so it gets `tol=5e-13`. The book's `IKinSpace` starts from the middle of the joint ranges "
        f"and runs on the first {args.book_targets} targets only (no limits, no restarts).",
        "",
        "| robot / solver | median per solve | 95th percentile | mean | success (in limits, verified) |",
        "|---|---|---|---|---|",
    ]
    goals = []
    for label, (path, tip) in ROBOTS.items():
        rows, stats = bench_robot(label, path, tip, args, rtb)
        lines += rows
        what = (f"IK on the {label}: at most half the Robotics Toolbox's median time, and a success rate at "
                "least as high")
        if "rtb" in stats:
            (t_ours, ok_ours), (t_rtb, ok_rtb) = stats["screwkit"], stats["rtb"]
            measured = f"{t_ours * 1e6:.1f} µs against {t_rtb * 1e6:.1f} µs; {ok_ours:.2%} against {ok_rtb:.2%}"
            goals.append(goal("ik", what, measured, t_ours <= 0.5 * t_rtb and ok_ours >= ok_rtb))
        else:
            goals.append(goal("ik", what, "the Robotics Toolbox is not installed", False))
    title = "Inverse kinematics (Chapter 6)"
    return {"key": "ik", "title": title, "body_lines": lines}, goals


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--targets", type=int, default=10_000, help="targets per robot (default 10,000)")
    parser.add_argument("--book-targets", type=int, default=200, help="targets for the pure-Python book library")
    parser.add_argument("--fragment", metavar="PATH", help="also write the section as JSON for benches/report.py")
    args = parser.parse_args()
    section, goals = ik_section(args)
    print(f"\n### {section['title']}\n")
    print("\n".join(section["body_lines"]))
    if args.fragment:
        from report import section as make_section
        from report import version, write_fragment

        write_fragment(args.fragment, "benches/ik.py", [make_section("ik", section["title"], section["body_lines"])],
                       goals, {"roboticstoolbox-python": version("roboticstoolbox-python")},
                       quick=args.targets < 10_000)


if __name__ == "__main__":
    main()
