"""The derivatives of the dynamics (issue 24, "Fast"): screwkit against Pinocchio's analytic
derivatives (`computeRNEADerivatives`, `computeABADerivatives`, Carpentier and Mansard 2018).

- Native: the ops `rnea_derivatives` (∂τ/∂θ, ∂τ/∂θ̇, M) and `aba_derivatives` (∂θ̈/∂θ, ∂θ̈/∂θ̇,
  M⁻¹) of screwkit's `native_timing` and of `benches/native/pinocchio_bench.cpp`, on the UR5, the
  Panda and the seeded random chains of n = 6 ... 96 of benches/native.py (its chains, its model
  export and its harnesses, imported from it), measured as native.py measures: paired rounds, the
  two programs back to back with the order alternating, the median of each program's medians and
  the median (min-max) of the ratios taken within each round. Fewer calls for long chains.
- The O(n²) curve: the random chains' times against n, log-log (`--figures DIR` writes
  derivatives_scaling.png there), and the fitted slope of log time against log n.
- From Python: one call per form (gravity=, and gravity= with f_tip=, Pinocchio with `fext`) on
  the UR5 and Panda against Pinocchio's Python, checked equal (1e-9 relative) first, the two calls
  timed together round by round (`peers.timed_together`).
- Batches: 1,000 states of `inverse_dynamics_derivatives` and `control.step_derivatives` (RK4) per
  item, against a Python loop of screwkit's single calls and a Python loop over Pinocchio (for the
  step: RK4's chain rule written in numpy around `computeABADerivatives`, checked equal).

The harnesses are not rebuilt here: a missing one is built by native.py's build functions.
Run with `make bench` or `python benches/derivatives.py [--quick] [--fragment PATH] [--figures DIR]`.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np
import pinocchio as pin

BENCHES = Path(__file__).resolve().parent
ROOT = BENCHES.parent
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(BENCHES))
import native  # noqa: E402
from helpers import urdf_path  # noqa: E402
from peers import peer_urdf, timed_together  # noqa: E402
from pinocchio_helpers import base_gravity, chain, from_tangent, reduced_model, tip_external_forces  # noqa: E402

OPS = ("rnea_derivatives", "aba_derivatives")
PIN_NAMES = {"rnea_derivatives": "computeRNEADerivatives", "aba_derivatives": "computeABADerivatives"}
OUR_NAMES = {"rnea_derivatives": "inverse_dynamics_derivatives", "aba_derivatives": "forward_dynamics_derivatives"}
CHAINS = (6, 12, 24, 48, 96)
ARMS = [("UR5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
        ("Panda", "panda_description/urdf/panda.urdf", "panda_link8")]
NATIVE_GOAL, PYTHON_GOAL, SLOPE_GOAL = 0.5, 0.7, 2.2
G_WORLD = np.array([0.0, 0.0, -9.81])
F_TIP = np.array([0.3, -0.5, 0.2, 4.0, -1.0, 2.5])  # (m, f) the tip applies, in the tip frame
TOL = 1e-9
BATCH, DT = 1000, 0.01
FIGURE = "derivatives_scaling.png"


# --- native -----------------------------------------------------------------------------------------


def harnesses() -> tuple[Path, Path]:
    """The two timing programs, as built by native.py; built by it only if one is missing."""
    ours = native.OUT / "cargo" / "release" / "examples" / "native_timing"
    if not native.PIN_BIN.exists():
        native.build_pinocchio()
    if not ours.exists():
        ours = native.build_screwkit()
    return native.PIN_BIN, ours


def run_op(cmd: list[str], op: str) -> float:
    """The median ns per call a harness prints for `op` (its line `op median min max`)."""
    for line in native.subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines():
        parts = line.split()
        if parts and parts[0] == op:
            return float(parts[1])
    raise RuntimeError(f"`{' '.join(cmd)}` printed no {op}")


def native_robots() -> list[tuple[str, str, str, int]]:
    """(label, URDF, tip, n) as native.py times them: its URDFs, tips and seeded chains."""
    robots = [(label, urdf_path(path), tip) for label, path, tip in ARMS]
    native.OUT.mkdir(parents=True, exist_ok=True)
    for n in CHAINS:
        path = native.OUT / f"chain{n}.urdf"
        path.write_text(native.random_chain_urdf(n, seed=n))
        robots.append((f"random chain n={n}", str(path), "tip"))
    out = []
    for label, urdf, tip in robots:
        model_path = native.OUT / (label.replace(" ", "_").replace("=", "") + ".pin.txt")
        out.append((label, urdf, tip, native.export_pinocchio(urdf, tip, model_path)))
    return out


def measure_native(calls: int, repeats: int, rounds: int) -> dict:
    """{label: {"n": n, op: (our median ns, Pinocchio's median ns, sorted per-round ratios)}}."""
    pin_bin, ours_bin = harnesses()
    results = {}
    for label, urdf, tip, nv in native_robots():
        model_path = native.OUT / (label.replace(" ", "_").replace("=", "") + ".pin.txt")
        # The output is n² and the passes over it too: fewer calls for long chains (as native.py scales).
        k = str(max(10, int(calls / max(1.0, nv / 6) ** 2)))
        runs = {op: ([], []) for op in OPS}
        for r in range(rounds):
            for op in OPS:
                ours, theirs = runs[op]
                group = [(theirs, [str(pin_bin), str(model_path), k, str(repeats), op]),
                         (ours, [str(ours_bin), urdf, tip, k, str(repeats), op])]
                for into, cmd in group if r % 2 == 0 else group[::-1]:
                    into.append(run_op(cmd, op))
        results[label] = {"n": nv} | {
            op: (statistics.median(o), statistics.median(p), sorted(a / b for a, b in zip(o, p, strict=True)))
            for op, (o, p) in runs.items()}
        print(f"  {label}: " + ", ".join(f"{op} {results[label][op][0]:.0f} / {results[label][op][1]:.0f} ns"
                                        for op in OPS), flush=True)
    return results


def slopes(results: dict, smallest: int = 6) -> dict[tuple[str, str], float]:
    """The slope of log time against log n over the random chains of at least `smallest` joints, per
    (op, "screwkit" | "Pinocchio")."""
    chains = [res for label, res in results.items() if label.startswith("random chain") and res["n"] >= smallest]
    n = np.log([res["n"] for res in chains])
    return {(op, lib): float(np.polyfit(n, np.log([res[op][i] for res in chains]), 1)[0])
            for op in OPS for i, lib in ((0, "screwkit"), (1, "Pinocchio"))}


def figure(results: dict, path: Path) -> None:
    """The random chains' native times against n, log-log, both ops and both libraries."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    chains = [res for label, res in results.items() if label.startswith("random chain")]
    n = np.array([res["n"] for res in chains], dtype=float)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    # One colour per library, one marker and line per op.
    styles = {"rnea_derivatives": ("o", "-"), "aba_derivatives": ("s", "--")}
    for op in OPS:
        marker, line = styles[op]
        for i, lib, colour in ((0, "screwkit", "tab:blue"), (1, "Pinocchio", "tab:orange")):
            t = np.array([res[op][i] for res in chains]) * 1e-3
            ax.loglog(n, t, line, marker=marker, color=colour, label=f"{lib} {op}")
    ref = np.array([res["rnea_derivatives"][0] for res in chains])[0] * 1e-3 * (n / n[0]) ** 2
    ax.loglog(n, ref, ":", color="grey", label="∝ n²")
    ax.set_xlabel("joints n (random chains)")
    ax.set_ylabel("µs per call (native)")
    ax.set_xticks(n, [f"{int(x)}" for x in n])
    ax.set_title("Derivatives of the dynamics: native time against n")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def render_native(results: dict, rounds: int, fitted: dict, tail: dict,
                  figure_path: str | None) -> tuple[list[str], dict, dict]:
    """The native table's lines, the page's section and the goal; `fitted` and `tail` are the slopes
    over all the random chains and over those of n ≥ 24."""
    from report import goal, section

    lines = ["| robot | n | " + " | ".join(OPS) + " |", "|---|---|" + "---|" * len(OPS)]
    worst = (0.0, "", "")
    for label, res in results.items():
        cells = []
        for op in OPS:
            ours, theirs, ratios = res[op]
            ratio = statistics.median(ratios)
            worst = max(worst, (ratio, op, label))
            cells.append(f"{ours:.0f} / {theirs:.0f} = **{ratio:.2f}x** ({ratios[0]:.2f}-{ratios[-1]:.2f})")
        lines.append(f"| {label} | {res['n']} | " + " | ".join(cells) + " |")
    slope_line = ("Fitted slope of log time against log n over the random chains (n = 6 ... 96): " + "; ".join(
        f"`{op}` screwkit **{fitted[op, 'screwkit']:.2f}**, Pinocchio {fitted[op, 'Pinocchio']:.2f}" for op in OPS)
        + " (2 is O(n²), 3 is O(n³)); over n = 24 ... 96 only, where the goal is judged (below, a call's fixed "
        "cost flattens the curve): " + "; ".join(
        f"`{op}` screwkit {tail[op, 'screwkit']:.2f}, Pinocchio {tail[op, 'Pinocchio']:.2f}" for op in OPS) + ".")
    body = [
        "screwkit's `inverse_dynamics_derivatives_into` (∂τ/∂θ, ∂τ/∂θ̇ and M) and "
        "`forward_dynamics_derivatives_into` (∂θ̈/∂θ, ∂θ̈/∂θ̇ and M⁻¹) in `native_timing` against Pinocchio's "
        "`computeRNEADerivatives` and `computeABADerivatives` in `pinocchio_bench.cpp`, with gravity, on the "
        "chains of the native section. The two programs alternate op by op, round by round. Each cell: "
        f"screwkit's ns / Pinocchio's ns per call (each the median over {rounds} rounds of its own median) "
        "= the median of the ratios taken within each round (min-max); below 1, screwkit is faster.",
        "",
        *lines,
        "",
        slope_line,
    ]
    if figure_path:
        body += ["", f"![Native time of the derivatives against n, log-log]({figure_path})"]
    ratio, op, label = worst
    g = goal("derivatives", f"derivatives natively, UR5, Panda and random chains n = 6 ... 96: at most {NATIVE_GOAL}x "
             "Pinocchio's time", f"at worst {ratio:.2f}x ({op}, {label}), by the median of per-round ratios",
             ratio <= NATIVE_GOAL)
    return lines + ["", slope_line], section("derivatives", "Derivatives of the dynamics, natively", body), g


def slope_goal(fitted: dict, tail: dict) -> dict:
    """Judged on the slope over n = 24 ... 96 (`tail`): below that, a call's fixed cost flattens the curve."""
    from report import goal

    worst = max((tail[op, "screwkit"], op) for op in OPS)
    return goal("derivatives", "derivatives' cost grows as O(n²): slope of log time against log n of screwkit's "
                f"native time over the random chains n = 24 ... 96 at most {SLOPE_GOAL}",
                f"at worst {worst[0]:.2f} ({worst[1]}); over n = 24 ... 96 " + ", ".join(
                    f"{op} {tail[op, 'screwkit']:.2f}" for op in OPS) + "; over n = 6 ... 96 " + ", ".join(
                    f"{op} {fitted[op, 'screwkit']:.2f}" for op in OPS), worst[0] <= SLOPE_GOAL)


# --- from Python --------------------------------------------------------------------------------------


def rel(a, b) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))


def full(m: np.ndarray) -> np.ndarray:
    """Pinocchio fills the upper triangle of M and M⁻¹ only."""
    return np.triu(m) + np.triu(m, 1).T


class Arm:
    """One arm in both libraries, at one seeded state: screwkit's Robot, Pinocchio's reduced model."""

    def __init__(self, label: str, path: str, tip: str, folder: str) -> None:
        from screwkit import Robot

        urdf = urdf_path(path)
        self.label, self.robot = label, Robot.from_urdf(urdf, tip=tip)
        self.model = reduced_model(pin.buildModelFromUrdf(peer_urdf(urdf, set(self.robot.joint_names), folder)),
                                   self.robot.joint_names)
        self.model.gravity = pin.Motion(np.r_[G_WORLD, 0.0, 0.0, 0.0])
        self.data = self.model.createData()
        self.pc = chain(self.model, None, tip, self.robot.joint_names)
        assert self.pc.idx_v == list(range(self.robot.dof)), "the chain's joints are Pinocchio's, in its order"
        self.g = base_gravity(self.pc)  # screwkit's gravity, in the chain's base frame
        self.fext = pin.StdVec_Force()
        for f in tip_external_forces(self.pc, F_TIP):
            self.fext.append(f)
        rng = np.random.default_rng(24)
        r = self.robot
        lower, upper = np.maximum(r.lower, -np.pi), np.minimum(r.upper, np.pi)
        self.q = rng.uniform(lower, upper)
        self.dq, self.ddq = rng.normal(size=r.dof), rng.normal(size=r.dof)
        self.tau = r.inverse_dynamics(self.q, self.dq, self.ddq, gravity=self.g)
        self.pq = self.pc.configuration(self.q)
        self.states = rng.uniform(lower, upper, size=(BATCH, r.dof)), *rng.normal(size=(2, BATCH, r.dof))

    def forms(self, op: str) -> dict[str, tuple]:
        """{form: (screwkit's call, Pinocchio's call)} for one op."""
        r, m, d, q, dq, pq, g, fext = self.robot, self.model, self.data, self.q, self.dq, self.pq, self.g, self.fext
        if op == "rnea_derivatives":
            x = self.ddq
            return {"gravity=": (lambda: r.inverse_dynamics_derivatives(q, dq, x, gravity=g),
                                 lambda: pin.computeRNEADerivatives(m, d, pq, dq, x)),
                    "gravity=, f_tip=": (lambda: r.inverse_dynamics_derivatives(q, dq, x, gravity=g, f_tip=F_TIP),
                                         lambda: pin.computeRNEADerivatives(m, d, pq, dq, x, fext))}
        x = self.tau
        return {"gravity=": (lambda: r.forward_dynamics_derivatives(q, dq, x, gravity=g),
                             lambda: pin.computeABADerivatives(m, d, pq, dq, x)),
                "gravity=, f_tip=": (lambda: r.forward_dynamics_derivatives(q, dq, x, gravity=g, f_tip=F_TIP),
                                     lambda: pin.computeABADerivatives(m, d, pq, dq, x, fext))}

    def check(self, ours, theirs) -> float:
        """The largest relative difference of the three matrices (Pinocchio's third symmetrised)."""
        theirs = [np.array(x) for x in theirs]
        theirs[2] = full(theirs[2])
        return max(rel(a, from_tangent(self.pc, b)) for a, b in zip(ours, theirs, strict=True))

    def pin_step_derivatives(self, q, dq, tau) -> tuple[np.ndarray, np.ndarray]:
        """RK4's (A, B) through Pinocchio: each stage's ∂f/∂x = [[0, 1], [∂θ̈/∂θ, ∂θ̈/∂θ̇]] and ∂f/∂τ =
        [0; M⁻¹] from `computeABADerivatives`, chained through the stages as screwkit's step is."""
        m, d, n = self.model, self.data, self.robot.dof
        kq, kv = np.zeros(n), np.zeros(n)  # the previous stage's slope, and its derivatives by x and τ
        dkq, dkv, dkq_u, dkv_u = np.zeros((n, 2 * n)), np.zeros((n, 2 * n)), np.zeros((n, n)), np.zeros((n, n))
        dq_x, dv_x = np.eye(2 * n)[:n], np.eye(2 * n)[n:]
        sums = [np.zeros((n, 2 * n)), np.zeros((n, 2 * n)), np.zeros((n, n)), np.zeros((n, n))]
        for h, w in ((0.0, 1.0), (DT / 2, 2.0), (DT / 2, 2.0), (DT, 1.0)):
            sq, sv = q + h * kq, dq + h * kv
            dsq, dsv, dsq_u, dsv_u = dq_x + h * dkq, dv_x + h * dkv, h * dkq_u, h * dkv_u
            a_q, a_v, minv = pin.computeABADerivatives(m, d, sq, sv, tau)
            kq, kv = sv, np.array(d.ddq)
            dkq, dkv = dsv, a_q @ dsq + a_v @ dsv
            dkq_u, dkv_u = dsv_u, a_q @ dsq_u + a_v @ dsv_u + full(minv)
            for total, k in zip(sums, (dkq, dkv, dkq_u, dkv_u), strict=True):
                total += w * k
        return (np.vstack([dq_x + DT / 6 * sums[0], dv_x + DT / 6 * sums[1]]),
                np.vstack([DT / 6 * sums[2], DT / 6 * sums[3]]))


def fmt(t: float) -> str:
    return f"{t * 1e9:.0f} ns" if t < 1e-6 else f"{t * 1e6:.2f} µs"


def measure_python(quick: bool) -> tuple[list[tuple], list[tuple], float]:
    """Rows (robot, op, form, ours s, Pinocchio s, ratio, diff), batch rows, the largest difference."""
    from screwkit import control

    budget = 0.004 if quick else 0.03
    rows, batch_rows, worst_diff = [], [], 0.0
    with tempfile.TemporaryDirectory() as folder:
        for label, path, tip in ARMS:
            arm = Arm(label, path, tip, folder)
            for op in OPS:
                for form, (ours, theirs) in arm.forms(op).items():
                    diff = arm.check(ours(), theirs())
                    if diff > TOL:
                        raise AssertionError(f"{label} {op} {form}: screwkit and Pinocchio differ by {diff:.1e}")
                    worst_diff = max(worst_diff, diff)
                    t = timed_together({"sk": ours, "pin": theirs}, budget)
                    rows.append((label, op, form, t["sk"][0], t["pin"][0], diff))
            batch_rows += measure_batches(arm, control, quick)
    return rows, batch_rows, worst_diff


def measure_batches(arm: Arm, control, quick: bool) -> list[tuple]:
    """Per item: the batch call, a loop of single screwkit calls, a loop over Pinocchio (checked)."""
    r, m, d, g, pc = arm.robot, arm.model, arm.data, arm.g, arm.pc
    count = 100 if quick else BATCH
    qs, dqs, xs = (s[:count] for s in arm.states)
    pqs = [pc.configuration(q) for q in qs]
    taus = r.inverse_dynamics(qs, dqs, xs, gravity=g)

    def rnea_batch():
        return r.inverse_dynamics_derivatives(qs, dqs, xs, gravity=g)

    def rnea_loop():
        return [r.inverse_dynamics_derivatives(qs[i], dqs[i], xs[i], gravity=g) for i in range(count)]

    def rnea_pin():
        return [pin.computeRNEADerivatives(m, d, pqs[i], dqs[i], xs[i]) for i in range(count)]

    def step_batch():
        return control.step_derivatives(r, qs, dqs, taus, DT, "rk4", gravity=g)

    def step_loop():
        return [control.step_derivatives(r, qs[i], dqs[i], taus[i], DT, "rk4", gravity=g) for i in range(count)]

    def step_pin():
        return [arm.pin_step_derivatives(pqs[i], dqs[i], taus[i]) for i in range(count)]

    # Checked first: the batch equals the single calls bit for bit, Pinocchio to TOL.
    out, loop = rnea_batch(), rnea_loop()
    assert all(np.array_equal(out[k][i], loop[i][k]) for i in range(count) for k in range(3))
    for i in range(0, count, max(1, count // 20)):
        a, b, mm = pin.computeRNEADerivatives(m, d, pqs[i], dqs[i], xs[i])
        assert arm.check([x[i] for x in out], [a, b, mm]) <= TOL
    out, loop = step_batch(), step_loop()
    assert all(np.array_equal(out[k][i], loop[i][k]) for i in range(count) for k in range(2))
    for i in range(0, count, max(1, count // 20)):
        big_a, big_b = arm.pin_step_derivatives(pqs[i], dqs[i], taus[i])
        diff = max(rel(out[0][i], big_a), rel(out[1][i], big_b))
        assert diff <= TOL, f"{arm.label}: RK4 through Pinocchio differs from step_derivatives by {diff:.1e}"
    budget = 0.01 if quick else 0.05
    rows = []
    for what, fs in (("`inverse_dynamics_derivatives`", (rnea_batch, rnea_loop, rnea_pin)),
                     ("`control.step_derivatives` (RK4)", (step_batch, step_loop, step_pin))):
        t = timed_together(dict(zip(("batch", "loop", "pin"), fs, strict=True)), budget)
        rows.append((arm.label, what, *(t[k][0] / count for k in ("batch", "loop", "pin"))))
    return rows


def render_python(rows: list[tuple], batch_rows: list[tuple], worst_diff: float) -> tuple[list[dict], list[dict],
                                                                                          list[str], list[str]]:
    """The page's two Python sections, the goal, and the printed tables."""
    from report import goal, section

    table = ["| robot | method (Pinocchio's) | form | screwkit | Pinocchio | ratio | max rel diff |",
             "|---|---|---|---|---|---|---|"]
    worst = (0.0, "")
    for label, op, form, ours, theirs, diff in rows:
        ratio = ours / theirs
        worst = max(worst, (ratio, f"{label} {OUR_NAMES[op]} {form}"))
        table.append(f"| {label} | `{OUR_NAMES[op]}` (`{PIN_NAMES[op]}`) | {form} | {fmt(ours)} | {fmt(theirs)} | "
                     f"**{ratio:.2f}** | {diff:.0e} |")
    batch = ["| robot | method | batch call | loop of single calls | loop over Pinocchio | loop / batch | "
             "Pinocchio / batch |", "|---|---|---|---|---|---|---|"]
    for label, what, b, loop, theirs in batch_rows:
        batch.append(f"| {label} | {what} | {fmt(b)} | {fmt(loop)} | {fmt(theirs)} | {loop / b:.1f}x | "
                     f"{theirs / b:.1f}x |")
    body = [
        "One call from Python, as users write it, against Pinocchio's Python call that computes the same "
        "(`computeRNEADerivatives(model, data, q, v, a[, fext])`, `computeABADerivatives(model, data, q, v, tau"
        "[, fext])`, gravity set on its model once): the tip wrench is screwkit's `f_tip=` and Pinocchio's "
        "`fext` on the last joint. Each result is checked equal to Pinocchio's first (the largest difference, "
        "relative to the matrix's largest entry, is in the last column; Pinocchio's M and M⁻¹ are "
        "symmetrised first, since it fills the upper triangle only, while screwkit returns them whole). "
        "*ratio* is screwkit's time over Pinocchio's, the two calls timed together round by round (medians of "
        "7 rounds).",
        "",
        *table,
    ]
    batch_body = [
        f"Batches of {BATCH:,} states (…, n) from Python, per item, against a Python loop of screwkit's "
        "single calls and a Python loop over Pinocchio: `computeRNEADerivatives` for the former; for "
        f"`control.step_derivatives` (RK4, dt = {DT}, the linearisation (A, B) of one step) the chain rule "
        "through RK4's four stages written in numpy around `computeABADerivatives`, checked equal to "
        "screwkit's to 1e-9. Every batch item equals its single call bit for bit.",
        "",
        *batch,
    ]
    g = goal("derivatives-python", "derivatives from Python, UR5 and Panda, gravity= and f_tip=: at most "
             f"{PYTHON_GOAL}x Pinocchio's time", f"worst {worst[0]:.2f}x ({worst[1]})", worst[0] <= PYTHON_GOAL)
    sections = [section("derivatives-python", "Derivatives of the dynamics, from Python", body),
                section("derivatives-batches", "Derivatives of the dynamics: batches", batch_body)]
    return sections, [g], table, batch


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="fewer calls and rounds (a smoke run)")
    parser.add_argument("--fragment", metavar="PATH", help="also write the sections as JSON for benches/report.py")
    parser.add_argument("--figures", type=Path, help=f"write the O(n²) curve ({FIGURE}) there")
    args = parser.parse_args()
    calls, repeats, rounds = (300, 3, 3) if args.quick else (3000, 7, 15)
    print("native:", flush=True)
    results = measure_native(calls, repeats, rounds)
    fitted, tail = slopes(results), slopes(results, smallest=24)
    figure_link = None
    if args.figures:
        figure(results, args.figures / FIGURE)
        figure_link = f"images/{FIGURE}" if args.figures.resolve() == (ROOT / "docs" / "images").resolve() \
            else str(args.figures / FIGURE)
    native_lines, native_section, native_goal = render_native(results, rounds, fitted, tail, figure_link)
    print(f"\n### Native: screwkit / Pinocchio (C++), {rounds} paired rounds, median ns per call\n")
    print("\n".join(native_lines))
    print("\nfrom Python:", flush=True)
    rows, batch_rows, worst_diff = measure_python(args.quick)
    sections, goals, table, batch = render_python(rows, batch_rows, worst_diff)
    print("\n### From Python\n\n" + "\n".join(table))
    print(f"\nlargest relative difference from Pinocchio: {worst_diff:.1e}")
    print("\n### Batches, per item\n\n" + "\n".join(batch))
    if args.fragment:
        from report import write_fragment

        write_fragment(args.fragment, "benches/derivatives.py", [native_section, *sections],
                       [native_goal, slope_goal(fitted, tail), *goals], {"pin": pin.__version__}, quick=args.quick)


if __name__ == "__main__":
    main()
