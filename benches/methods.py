"""Every public Robot method from Python, as users call it, against Pinocchio's Python equivalent.

Run with `make bench` (or `python benches/methods.py [--quick] [--fragment PATH]`). For the UR5 (to
`tool0`) and the Panda (to `panda_link8`), each method is timed as a single call in the forms users
write: the optional arguments left out, given (gravity, a tip wrench, a frame), and the joint
vectors as Python lists. Beside it: Pinocchio's Python call that computes the same thing, on the
same URDF, checked equal before it is timed; the native time of the same operation in screwkit's
Rust core, measured inside the same Python call (`screwkit._core._native_ns` repeats the core's
`_into` call on the kept workspace), right after each Python timing; and the binding's overhead,
the Python call's time minus the native time. All the calls of one method are timed together,
round by round (`paired_rounds`), and the ratio and the overhead are taken within each round, so
that they hold while the machine drifts.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
import timeit
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pinocchio as pin
from peers import peer_urdf
from screwkit import Robot
from screwkit._core import _in_call_ns, _native_ns

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
from helpers import urdf_path, vw_to_wv  # noqa: E402

ROBOTS = [("UR5", "ur_description/urdf/ur5_robot.urdf", "tool0"), ("Panda", "panda_description/urdf/panda.urdf",
                                                                     "panda_link8")]
G = np.array([0.0, 0.0, -9.81])
F_TIP = np.array([0.3, -0.5, 0.2, 4.0, -1.0, 2.5])  # (m, f) the tip applies, in the tip frame
DYNAMICS_GOAL, KINEMATICS_GOAL, OVERHEAD_GOAL = 0.5, 0.7, 200e-9
# Rounds per method: one call here is 0.1-2 µs, so a round of all its forms is short and 15 of them
# still take only seconds; fewer left the overhead (a difference of two timings) noisy by ±100 ns.
ROUNDS = 15
KINEMATICS = ("fk", "link_poses", "jacobian")


class Case:
    """One method: screwkit's forms (label -> call), Pinocchio's call, the op of `native_timing ... methods`
    that computes the same (for counting its instructions under callgrind), and a check."""

    def __init__(self, method: str, forms: dict[str, Callable[[], object]], pinocchio: Callable[[], object],
                 native: str, check: Callable[[], float]) -> None:
        self.method, self.forms, self.pinocchio, self.native, self.check = method, forms, pinocchio, native, check


def native_time(call: Callable[[], object], quick: bool) -> float:
    """Seconds per call of the core computation inside `call` (one single call of a Robot method):
    `screwkit._core._native_ns` repeats the method's core call inside that very Python call."""
    # The least of three: the core's time only ever grows with the machine's noise.
    return min(_native_ns(call, repeat=500 if quick else 5_000) for _ in range(3)) * 1e-9


def in_call_time(call: Callable[[], object], quick: bool) -> float:
    """Seconds of the core computation inside `call` as a loop of calls meets it: the median over many
    calls, each timed inside the call as it runs (`screwkit._core._in_call_ns`)."""
    return _in_call_ns(call, calls=200 if quick else 2_000) * 1e-9


def cases(robot: Robot, urdf_copy: str, tip: str, q: np.ndarray, dq: np.ndarray, x: np.ndarray) -> list[Case]:
    m = pin.buildModelFromUrdf(urdf_copy)
    m.gravity = pin.Motion(np.r_[G, 0.0, 0.0, 0.0])
    m0 = m.copy()
    m0.gravity = pin.Motion.Zero()
    d, d0, fid = m.createData(), m0.createData(), m.getFrameId(tip)
    local, world = pin.ReferenceFrame.LOCAL, pin.ReferenceFrame.WORLD
    # The tip wrench as Pinocchio's external force on the last joint's body, in that joint's frame, (f, m):
    # the environment pushes back on the tip with -F_tip.
    placement = m.frames[fid].placement
    last = m.frames[fid].parentJoint
    f_on_tip = pin.Force(-F_TIP[3:], -F_TIP[:3])
    fext = pin.StdVec_Force()
    for j in range(m.njoints):
        fext.append(placement.act(f_on_tip) if j == last else pin.Force.Zero())
    r, ql, dql, xl = robot, q.tolist(), dq.tolist(), x.tolist()
    tau = r.inverse_dynamics(q, dq, x, gravity=G)
    taul = tau.tolist()

    def fk():
        pin.forwardKinematics(m, d, q)
        return pin.updateFramePlacement(m, d, fid).homogeneous

    def link_poses():
        pin.forwardKinematics(m, d, q)
        pin.updateFramePlacements(m, d)

    def full(a):
        return np.triu(a) + np.triu(a, 1).T

    def diff(a, b) -> float:
        return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))

    return [
        Case("fk", {"default": lambda: r.fk(q), "frame=\"body\"": lambda: r.fk(q, frame="body"),
                    "lists": lambda: r.fk(ql)}, fk, "fk", lambda: diff(fk(), r.fk(q))),
        Case("link_poses", {"default": lambda: r.link_poses(q), "lists": lambda: r.link_poses(ql)}, link_poses,
             "link_poses", lambda: 0.0),
        Case("jacobian (body)", {"frame=\"body\"": lambda: r.jacobian(q, frame="body"),
                                 "lists": lambda: r.jacobian(ql, frame="body")},
             lambda: pin.computeFrameJacobian(m, d, q, fid, local), "jacobian_body",
             lambda: diff(vw_to_wv(pin.computeFrameJacobian(m, d, q, fid, local)), r.jacobian(q, frame="body"))),
        Case("jacobian (space)", {"default": lambda: r.jacobian(q), "lists": lambda: r.jacobian(ql)},
             lambda: pin.computeFrameJacobian(m, d, q, fid, world), "jacobian_space",
             lambda: diff(vw_to_wv(pin.computeFrameJacobian(m, d, q, fid, world)), r.jacobian(q))),
        Case("inverse_dynamics", {"default": lambda: r.inverse_dynamics(q, dq, x),
                                  "gravity=": lambda: r.inverse_dynamics(q, dq, x, gravity=G),
                                  "lists, gravity=": lambda: r.inverse_dynamics(ql, dql, xl, gravity=G)},
             lambda: pin.rnea(m, d, q, dq, x), "inverse_dynamics",
             lambda: diff(pin.rnea(m, d, q, dq, x), r.inverse_dynamics(q, dq, x, gravity=G))),
        Case("inverse_dynamics (f_tip)", {"gravity=, f_tip=": lambda: r.inverse_dynamics(q, dq, x, gravity=G,
                                                                                            f_tip=F_TIP)},
             lambda: pin.rnea(m, d, q, dq, x, fext), "inverse_dynamics_f_tip",
             lambda: diff(pin.rnea(m, d, q, dq, x, fext), r.inverse_dynamics(q, dq, x, gravity=G, f_tip=F_TIP))),
        Case("mass_matrix", {"default": lambda: r.mass_matrix(q), "lists": lambda: r.mass_matrix(ql)},
             lambda: pin.crba(m, d, q), "mass_matrix", lambda: diff(full(pin.crba(m, d, q)), r.mass_matrix(q))),
        Case("gravity_forces", {"default": lambda: r.gravity_forces(q),
                                "gravity=": lambda: r.gravity_forces(q, gravity=G)},
             lambda: pin.computeGeneralizedGravity(m, d, q), "gravity_forces",
             lambda: diff(pin.computeGeneralizedGravity(m, d, q), r.gravity_forces(q, gravity=G))),
        Case("velocity_forces", {"default": lambda: r.velocity_forces(q, dq),
                                 "lists": lambda: r.velocity_forces(ql, dql)},
             lambda: pin.nonLinearEffects(m0, d0, q, dq), "velocity_forces",
             lambda: diff(pin.nonLinearEffects(m0, d0, q, dq), r.velocity_forces(q, dq))),
        Case("coriolis_matrix", {"default": lambda: r.coriolis_matrix(q, dq)},
             lambda: pin.computeCoriolisMatrix(m, d, q, dq), "coriolis_matrix",
             lambda: diff(pin.computeCoriolisMatrix(m, d, q, dq), r.coriolis_matrix(q, dq))),
        Case("forward_dynamics", {"default": lambda: r.forward_dynamics(q, dq, tau),
                                  "gravity=": lambda: r.forward_dynamics(q, dq, tau, gravity=G),
                                  "lists, gravity=": lambda: r.forward_dynamics(ql, dql, taul, gravity=G)},
             lambda: pin.aba(m, d, q, dq, tau), "forward_dynamics",
             lambda: diff(pin.aba(m, d, q, dq, tau), r.forward_dynamics(q, dq, tau, gravity=G))),
        Case("forward_dynamics (f_tip)", {"gravity=, f_tip=": lambda: r.forward_dynamics(q, dq, tau, gravity=G,
                                                                                            f_tip=F_TIP)},
             lambda: pin.aba(m, d, q, dq, tau, fext), "forward_dynamics_f_tip",
             lambda: diff(pin.aba(m, d, q, dq, tau, fext), r.forward_dynamics(q, dq, tau, gravity=G, f_tip=F_TIP))),
        Case("kinetic_energy", {"default": lambda: r.kinetic_energy(q, dq)},
             lambda: pin.computeKineticEnergy(m, d, q, dq), "kinetic_energy",
             lambda: abs(pin.computeKineticEnergy(m, d, q, dq) - r.kinetic_energy(q, dq))),
        Case("potential_energy", {"default": lambda: r.potential_energy(q),
                                  "gravity=": lambda: r.potential_energy(q, gravity=G)},
             lambda: pin.computePotentialEnergy(m, d, q), "potential_energy",
             # Pinocchio's zero of height is its base origin, screwkit's too: the same number
             lambda: abs(pin.computePotentialEnergy(m, d, q) - r.potential_energy(q, gravity=G))),
        Case("end_effector_forces", {"f_tip": lambda: r.end_effector_forces(q, F_TIP)},
             lambda: pin.rnea(m0, d0, q, 0 * q, 0 * q, fext), "end_effector_forces",
             lambda: diff(pin.rnea(m0, d0, q, 0 * q, 0 * q, fext), r.end_effector_forces(q, F_TIP))),
    ]


def paired_rounds(case: Case, harness: Callable[[], None], budget: float, quick: bool) -> list[dict[str, float]]:
    """ROUNDS rounds of every form of `case`, Pinocchio's call and an empty function, each timed by timeit
    over as many calls as fill `budget` (the least of three runs of a third of them each, as the native time
    is the least of three), and each form's native time right after. Times are per call, the empty
    function's (the harness: timeit's loop and the call of a function) taken off every other."""
    fs = dict(case.forms) | {"pin": case.pinocchio, "harness": harness}
    numbers = {}
    for name, f in fs.items():
        start = time.perf_counter()
        f()
        numbers[name] = max(1, round(budget / max(time.perf_counter() - start, 1e-9)))
    rounds = []
    for _ in range(ROUNDS):
        # The least of three: a timing only ever grows with the machine's noise (an interrupt, another
        # process), on either side of a difference or a ratio.
        r = {name: min(timeit.repeat(f, number=max(1, numbers[name] // 3), repeat=3)) / max(1, numbers[name] // 3)
             for name, f in fs.items()}
        for name in case.forms:
            r[name] -= r["harness"]
            r[f"native {name}"] = native_time(case.forms[name], quick)
            r[f"in call {name}"] = in_call_time(case.forms[name], quick)
        r["pin"] -= r["harness"]
        rounds.append(r)
    return rounds


def fmt(t: float) -> str:
    return f"{t * 1e9:.0f} ns" if abs(t) < 1e-6 else f"{t * 1e6:.2f} µs"


def methods_section(quick: bool) -> tuple[dict, list[dict]]:
    from report import goal, section

    budget = 0.002 if quick else 0.02
    lines = [
        "Every `Robot` method from Python, one call, in the forms users write, against Pinocchio's Python call that "
        "computes the same (checked equal first: the largest difference is in the last column). *ratio* is "
        "screwkit's time in that form divided by Pinocchio's; *native* the same operation in screwkit's Rust core "
        "(the `_into` call on the kept workspace, repeated inside the same Python call right after the form's "
        "timing; the least of three such timings, the core's code and data hot); *in the call* the same core call "
        "timed inside each of 2000 calls of the form as it runs, the mean of the fastest 90 % (where it is above "
        "*native*, the core fetches its code again after Python's own code has taken the caches: the compiled ABA, "
        "10-15 KB); "
        "*overhead* the Python call minus the native time. 15 rounds, "
        "every call of a method timed in each round (each the least of three timings of a third of the round's calls, "
        "like the native time): each time is the median over the rounds, and the ratio and "
        "the overhead are the medians of those taken within each round (the machine's speed moves by up to 2x "
        "within seconds, which these cancel). Each form is timed as a Python function around the call, and so is "
        "Pinocchio's; the time of timing an empty function in the same rounds (HARNESS) is taken off both "
        "sides, so the times are the calls' own.",
        "",
        "| robot | method | form | screwkit | Pinocchio | ratio | native | in the call | overhead | max diff |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    worst_dyn, worst_kin, worst_overhead, checks, harness_times = 0.0, 0.0, 0.0, [], []
    worst_binding = (0.0, "")

    def harness() -> None:
        return None

    with tempfile.TemporaryDirectory() as folder:
        for label, path, tip in ROBOTS:
            urdf = str(urdf_path(path))
            robot = Robot.from_urdf(urdf, tip=tip)
            copy = peer_urdf(urdf, set(robot.joint_names), folder)
            rng = np.random.default_rng(7)
            q = rng.uniform(np.maximum(robot.lower, -np.pi), np.minimum(robot.upper, np.pi))
            dq, x = rng.normal(size=robot.dof), rng.normal(size=robot.dof)
            all_cases = cases(robot, copy, tip, q, dq, x)
            # Every call once for a while before any is timed: the first second or two of timings in a
            # process ran up to 1.8x slower here (the first method's calls, Pinocchio's and screwkit's alike).
            warm_until = time.perf_counter() + (0.2 if quick else 2.0)
            while time.perf_counter() < warm_until:
                for case in all_cases:
                    for f in [*case.forms.values(), case.pinocchio]:
                        f()
            for case in all_cases:
                error = case.check()
                checks.append(error)
                rounds = paired_rounds(case, harness, budget, quick)
                harness_times.extend(r["harness"] for r in rounds)
                t_pin = statistics.median(r["pin"] for r in rounds)
                for form in case.forms:
                    # Each figure is the median over the rounds; the ratio and the overhead are taken
                    # within each round (the machine's speed moves by up to 2x within seconds here, which
                    # a ratio or a difference of medians over the whole run does not cancel).
                    t_sk = statistics.median(r[form] for r in rounds)
                    t_native = statistics.median(r[f"native {form}"] for r in rounds)
                    ratio = statistics.median(r[form] / r["pin"] for r in rounds)
                    overhead = statistics.median(r[form] - r[f"native {form}"] for r in rounds)
                    t_in_call = statistics.median(r[f"in call {form}"] for r in rounds)
                    binding = statistics.median(r[form] - r[f"in call {form}"] for r in rounds)
                    if case.method.startswith(KINEMATICS):
                        worst_kin = max(worst_kin, ratio)
                    else:
                        worst_dyn = max(worst_dyn, ratio)
                    if "lists" not in form:
                        worst_overhead = max(worst_overhead, overhead)
                        worst_binding = max(worst_binding, (binding, f"{label} `{case.method}` {form}"))
                    lines.append(f"| {label} | `{case.method}` | {form} | {fmt(t_sk)} | {fmt(t_pin)} | {ratio:.2f} | "
                                 f"{fmt(t_native)} | {fmt(t_in_call)} | {fmt(overhead)} | {error:.1e} |")
    lines += [
        "",
        "Pinocchio's equivalents: `forwardKinematics` + `updateFramePlacement` (fk), + `updateFramePlacements` "
        "(link_poses), `computeFrameJacobian` in LOCAL (body) and WORLD (space), `rnea` (with `fext` for the tip "
        "wrench), `crba`, `computeGeneralizedGravity`, `nonLinearEffects` on a copy of the model without gravity "
        "(velocity_forces), `computeCoriolisMatrix`, `aba` (with `fext`), `computeKineticEnergy`, "
        "`computePotentialEnergy`, and `rnea` at rest without gravity with `fext` (end_effector_forces). Its "
        "gravity is set on its model once, as its users do; screwkit's is passed where the form says so. The "
        "overhead goal is checked on array arguments; a list costs its conversion on top.",
        "",
        f"The Python call minus the core's time *in the call* (what is left to the binding and the interpreter, "
        f"array arguments): at worst {fmt(worst_binding[0])} ({worst_binding[1]}).",
    ]
    goals = [
        goal("methods", f"every dynamics method from Python, every form: at most {DYNAMICS_GOAL}x Pinocchio's time",
             f"worst {worst_dyn:.2f}x", worst_dyn <= DYNAMICS_GOAL),
        goal("methods", f"fk, link_poses and the Jacobians from Python: at most {KINEMATICS_GOAL}x Pinocchio's time",
             f"worst {worst_kin:.2f}x", worst_kin <= KINEMATICS_GOAL),
        goal("methods", "binding overhead (Python call minus native time), array arguments: at most 200 ns",
             f"worst {fmt(worst_overhead)}", worst_overhead <= OVERHEAD_GOAL),
    ]
    lines[0] = lines[0].replace("HARNESS", f"median {fmt(float(np.median(harness_times)))}")
    print("\n".join(lines))
    print(f"largest difference from Pinocchio: {max(checks):.1e}")
    return section("methods", "From Python: every method, as users call it", lines), goals


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="shorter timings (a smoke run)")
    parser.add_argument("--fragment", metavar="PATH", help="also write the section as JSON for benches/report.py")
    args = parser.parse_args()
    section, goals = methods_section(args.quick)
    if args.fragment:
        from report import write_fragment

        write_fragment(args.fragment, "benches/methods.py", [section], goals, {"pin": pin.__version__}, args.quick)


if __name__ == "__main__":
    main()
