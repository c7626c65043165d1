"""Native side by side: screwkit's Rust core against Pinocchio's C++, same chains, same machine,
interleaved, with the ratio screwkit / Pinocchio per operation and robot.

- Pinocchio: benches/native/pinocchio_bench.cpp, compiled here with -O3 -march=native against the
  headers of the `pin` wheel (Eigen from Debian's libeigen3-dev). Its model is Pinocchio's own URDF
  parse (in Python), reduced to the chain, exported as text (the wheel's compiled URDF parser was
  built against other urdfdom headers than Debian's, so the C++ side builds the same model from
  Pinocchio's joint placements and inertias instead).
- screwkit: `cargo run --release --example native_timing`, built with -C target-cpu=native.

Operations: forward kinematics to the tip frame, the tip frame's Jacobian (LOCAL in Pinocchio,
the body Jacobian in screwkit: the same matrix, rows permuted), RNEA, CRBA (full symmetric
matrix) and ABA. Robots: the UR5 and Panda of example-robot-data and seeded random serial chains
of n = 6, 12, 24, 48, 96 revolute joints. The two programs alternate operation by operation: in
each round, each operation is timed by one program and right after by the other (which goes
first alternates between rounds), so both see the machine within a few milliseconds of each
other. Each figure is the median over ROUNDS rounds of each program's own median of REPEATS
timings; a second table gives the ratio taken within each round, its median and range over the
rounds, and a third the ratio of the fastest timings over all rounds.

The strongest native anchor: Pinocchio's code-generated RNEA, CRBA and ABA
(benches/native/pinocchio_codegen.cpp: Pinocchio's CodeGen* generators on CppADCodeGen, the C
compiled at run time with -O3 -march=native), for the UR5 and Panda, timed in the same rounds, against
screwkit's single call. Optional: if it cannot be built, its section says what failed.

Run with `make bench` or `python benches/native.py [--quick] [--fragment PATH]`; `--fragment` also
writes the user page's sections (the per-call tables and the batches) as JSON for benches/report.py.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
from helpers import example_robot_data_dir, urdf_path  # noqa: E402

OUT = ROOT / "target" / "native"
CPP = ROOT / "benches" / "native" / "pinocchio_bench.cpp"
MODEL_HPP = ROOT / "benches" / "native" / "pinocchio_model.hpp"
PIN_BIN = OUT / "pinocchio_bench"
CG_CPP = ROOT / "benches" / "native" / "pinocchio_codegen.cpp"
CG_BIN = OUT / "pinocchio_codegen"
OPS = ["fk", "jacobian", "rnea", "crba", "aba"]
CG_OPS = ["rnea", "crba", "aba"]
# Pinocchio's compile definitions, as its CMake package exports them.
PIN_DEFINES = ["BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30",
               "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "BOOST_FUSION_INVOKE_MAX_ARITY=12"]


def cmeel_include() -> Path:
    return example_robot_data_dir().parents[2] / "include"


def up_to_date(binary: Path, *sources: Path) -> bool:
    return binary.exists() and all(binary.stat().st_mtime > src.stat().st_mtime for src in sources)


def harness_command(source: Path, binary: Path, *includes: Path) -> list[str]:
    return ["g++", "-std=c++17", "-O3", "-march=native", "-DNDEBUG", *(f"-D{d}" for d in PIN_DEFINES),
            "-I/usr/include/eigen3", *(f"-I{i}" for i in includes), str(source), "-o", str(binary)]


def build_pinocchio() -> None:
    if up_to_date(PIN_BIN, CPP, MODEL_HPP):
        return
    if not Path("/usr/include/eigen3/Eigen").is_dir():
        sys.exit("Eigen headers missing: apt-get install libeigen3-dev (make bench does)")
    OUT.mkdir(parents=True, exist_ok=True)
    cmd = harness_command(CPP, PIN_BIN, cmeel_include())
    print("compiling the Pinocchio harness (a few minutes):", " ".join(cmd[:6]), "...", flush=True)
    subprocess.run(cmd, check=True)


def cppadcg_include() -> Path | None:
    """The include folder of the installed cmeel-cppadcodegen (and cmeel-cppad) headers, if any."""
    from importlib import metadata

    try:
        dists = [metadata.distribution(name) for name in ("cmeel-cppad", "cmeel-cppadcodegen")]
    except metadata.PackageNotFoundError:
        return None
    folders = {Path(dist.locate_file("cmeel.prefix/include")) for dist in dists}
    found = [f for f in folders if (f / "cppad" / "cg.hpp").is_file()]
    return found[0] if found and all((f / "cppad" / "cppad.hpp").is_file() for f in folders) else None


def build_codegen() -> str | None:
    """Compile the code-generation harness; None if it is ready, else what failed (for the page)."""
    if up_to_date(CG_BIN, CG_CPP, MODEL_HPP):
        return None
    include = cppadcg_include()
    if include is None:
        return "the CppAD/CppADCodeGen headers are not installed (pip install cmeel-cppad cmeel-cppadcodegen)"
    includes = [cmeel_include()] + ([include] if include != cmeel_include() else [])
    cmd = harness_command(CG_CPP, CG_BIN, *includes) + ["-ldl"]
    print("compiling the Pinocchio code-generation harness (a few minutes):", " ".join(cmd[:6]), "...",
          flush=True)
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        CG_BIN.unlink(missing_ok=True)
        return f"`{' '.join(cmd)}` failed (exit {out.returncode}):\n\n" + excerpt(out.stderr)
    return None


def excerpt(text: str, lines: int = 12) -> str:
    """The first error lines of a compiler's or program's output, as a code block."""
    kept = text.splitlines()
    errors = [i for i, line in enumerate(kept) if "error" in line.lower()]
    start = max(0, errors[0] - 2) if errors else 0
    body = "\n".join(line[:300] for line in kept[start:start + lines])
    return "```\n" + (body or "(no output)") + "\n```"


def run_codegen(model_path: Path) -> tuple[dict, str | None]:
    """Generate (or reuse) and check the libraries for one model: {name: value}, or what failed.
    The compile times of a generation are kept beside the libraries, for the runs that reuse them."""
    out = subprocess.run([str(CG_BIN), str(model_path), "1", "1", "none"], capture_output=True, text=True)
    if out.returncode != 0:
        return {}, f"`{CG_BIN.name} {model_path.name}` failed (exit {out.returncode}):\n\n" + excerpt(
            out.stderr + out.stdout)
    info = {}
    for line in out.stdout.splitlines():
        parts = line.split()
        if parts[0].startswith("cg_gen_"):
            info[parts[0]] = tuple(float(p) for p in parts[1:])
        elif parts[0].startswith("cg_check_"):
            info[parts[0]] = float(parts[1])
    record = OUT / "codegen" / (model_path.name + ".times.json")
    key = hashlib.sha256(model_path.read_bytes()).hexdigest()
    gen = {op: info[f"cg_gen_{op}"] for op in CG_OPS if f"cg_gen_{op}" in info}
    if gen and not any(cached for _, _, cached in gen.values()):
        record.write_text(json.dumps({"model": key, "times": gen}))
    elif record.exists() and json.loads(record.read_text())["model"] == key:
        for op, (tape, compile_s, _) in json.loads(record.read_text())["times"].items():
            if gen.get(op, (0, 0, 0))[2]:
                info[f"cg_gen_{op}"] = (tape, compile_s, 1.0)
    bad = [op for op in CG_OPS if not info.get(f"cg_check_{op}", 1.0) < 1e-9]
    if bad:
        return info, f"the generated {', '.join(bad)} differ from the plain algorithms: " + ", ".join(
            f"{op} {info.get(f'cg_check_{op}', float('nan')):.3g}" for op in bad)
    return info, None


def build_screwkit() -> Path:
    env = dict(os.environ, RUSTFLAGS="-C target-cpu=native", CARGO_TARGET_DIR=str(OUT / "cargo"))
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "screwkit", "--example", "native_timing"],
                   check=True, cwd=ROOT, env=env)
    return OUT / "cargo" / "release" / "examples" / "native_timing"


# --- the chains -------------------------------------------------------------------------------


def random_chain_urdf(n: int, seed: int) -> str:
    """A serial chain of n revolute joints with seeded random geometry and physical inertias."""
    rng = np.random.default_rng(seed)
    links = ['<link name="base"/>']
    joints = []
    for i in range(n):
        mass = rng.uniform(0.5, 3.0)
        a, b, c = rng.uniform(0.05, 0.2, 3)
        ixx, iyy, izz = mass / 12 * (b * b + c * c), mass / 12 * (a * a + c * c), mass / 12 * (a * a + b * b)
        com = rng.uniform(-0.05, 0.05, 3)
        links.append(
            f'<link name="l{i}"><inertial><origin xyz="{com[0]} {com[1]} {com[2]}" rpy="0 0 0"/>'
            f'<mass value="{mass}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/>'
            "</inertial></link>")
        xyz = rng.uniform(-0.2, 0.2, 3)
        rpy = rng.uniform(-np.pi, np.pi, 3)
        axis = np.eye(3)[rng.integers(3)]
        parent = "base" if i == 0 else f"l{i - 1}"
        joints.append(
            f'<joint name="q{i}" type="revolute"><parent link="{parent}"/><child link="l{i}"/>'
            f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/>'
            f'<axis xyz="{axis[0]:g} {axis[1]:g} {axis[2]:g}"/>'
            '<limit lower="-3.14" upper="3.14" effort="100" velocity="3"/></joint>')
    links.append('<link name="tip"/>')
    joints.append(f'<joint name="tip_joint" type="fixed"><parent link="l{n - 1}"/><child link="tip"/>'
                  '<origin xyz="0.1 0 0" rpy="0 0 0"/></joint>')
    return f'<robot name="chain{n}">' + "".join(links + joints) + "</robot>"


def export_pinocchio(urdf: str, tip: str, path: Path) -> int:
    """Pinocchio's model of the URDF, reduced to the joints that support `tip`, as text."""
    full = pin.buildModelFromUrdf(urdf)
    tip_joint = full.frames[full.getFrameId(tip)].parentJoint
    keep = set(full.supports[tip_joint])
    lock = [j for j in range(1, full.njoints) if j not in keep]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    fid = model.getFrameId(tip)
    lines = []
    for j in range(1, model.njoints):
        jm = model.joints[j]
        kind = jm.shortname().replace("JointModel", "")
        axis = [0.0, 0.0, 0.0]
        kinds = {"RX": "RX", "RY": "RY", "RZ": "RZ", "PX": "PX", "PY": "PY", "PZ": "PZ",
                 "RUBX": "RX", "RUBY": "RY", "RUBZ": "RZ"}
        if kind in ("RevoluteUnaligned", "PrismaticUnaligned", "RevoluteUnboundedUnaligned"):
            axis = list(jm.extract().axis)
            kind = "P" if kind.startswith("Prismatic") else "R"
        elif kind in kinds:
            kind = kinds[kind]
        else:
            raise ValueError(f"joint type {kind} is not exported")
        m = model.jointPlacements[j]
        inertia = model.inertias[j]
        inertia_m = inertia.inertia
        lines.append(" ".join(map(str, [
            "joint", model.parents[j], kind, *axis, *m.rotation.reshape(-1), *m.translation, inertia.mass,
            *inertia.lever, inertia_m[0, 0], inertia_m[0, 1], inertia_m[0, 2], inertia_m[1, 1], inertia_m[1, 2],
            inertia_m[2, 2]])))
    f = model.frames[fid]
    lines.append(" ".join(map(str, ["tip", f.parentJoint, *f.placement.rotation.reshape(-1),
                                    *f.placement.translation])))
    path.write_text("\n".join(lines) + "\n")
    return model.nv


def run(cmd: list[str], env: dict[str, str] | None = None) -> dict[str, float]:
    out = subprocess.run(cmd, check=True, capture_output=True, text=True,
                         env=None if env is None else {**os.environ, **env}).stdout
    res = {}
    for line in out.splitlines():
        parts = line.split()
        if parts[0] in OPS or parts[0].startswith(("batch_", "count_")):
            res[parts[0]] = float(parts[1])
        if parts[0] in OPS:
            res[f"{parts[0]}_min"] = float(parts[2])
        if parts[0] in (f"cg_{op}" for op in CG_OPS):  # the generated code's, named as the plain op
            res[parts[0][3:]] = float(parts[1])
    return res


PLANS = [("scalar", "one lane, one thread"), ("simd", "SIMD lanes, one thread"),
         ("simd_threads", "SIMD lanes, all threads")]
# The same batches with the eight-wide AVX-512 lanes switched off (a CPU with AVX2 only runs these).
AVX2_PLANS = [("simd4", "4 AVX2 lanes (`SCREWKIT_NO_AVX512=1`), one thread")]
LANES_GOAL, THREADS_GOAL = 3.0, 6.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer calls and rounds (a smoke run)")
    parser.add_argument("--build-only", action="store_true", help="compile both timing programs, time nothing")
    parser.add_argument("--fragment", metavar="PATH", help="also write the user page's sections as JSON for report.py")
    args = parser.parse_args()
    calls, repeats, rounds = (2000, 5, 3) if args.quick else (10000, 7, 15)
    if shutil.which("g++") is None:
        sys.exit("g++ is needed for the Pinocchio harness")
    build_pinocchio()
    cg_failed = build_codegen()
    if cg_failed:
        print("the code-generation harness is skipped:", cg_failed, file=sys.stderr)
    ours_bin = build_screwkit()
    if args.build_only:
        return
    OUT.mkdir(parents=True, exist_ok=True)
    robots = [("UR5", urdf_path("ur_description/urdf/ur5_robot.urdf"), "tool0"),
              ("Panda", urdf_path("panda_description/urdf/panda.urdf"), "panda_link8")]
    for n in (6, 12, 24, 48, 96):
        path = OUT / f"chain{n}.urdf"
        path.write_text(random_chain_urdf(n, seed=n))
        robots.append((f"random chain n={n}", str(path), "tip"))
    results, round_ratios, fastest = {}, {}, {}
    codegen = {"failed": cg_failed, "robots": {}}
    for index, (label, urdf, tip) in enumerate(robots):
        model_path = OUT / (label.replace(" ", "_").replace("=", "") + ".pin.txt")
        nv = export_pinocchio(urdf, tip, model_path)
        # Fewer calls for long chains (the mass matrix grows as n²), at least 200 per timing.
        k = str(max(200, int(calls / max(1.0, nv / 6) ** 2)))
        # Pinocchio's generated code, for the UR5 and Panda: generated (or reused) and checked first.
        with_cg = index < 2 and not codegen["failed"]
        if with_cg:
            info, codegen["failed"] = run_codegen(model_path)
            with_cg = not codegen["failed"]
            if with_cg:
                codegen["robots"][label] = {"info": info, "runs": []}
        pin_runs, our_runs = [], []
        for r in range(rounds):
            # Operation by operation, back to back, the order alternating between rounds: the
            # programs see the machine within milliseconds of each other.
            pin_round, our_round, cg_round = {}, {}, {}
            for op in OPS:
                group = [(pin_round, [str(PIN_BIN), str(model_path), k, str(repeats), op]),
                         (our_round, [str(ours_bin), urdf, tip, k, str(repeats), op])]
                if with_cg and op in CG_OPS:
                    group.append((cg_round, [str(CG_BIN), str(model_path), k, str(repeats), op]))
                for into, cmd in group if r % 2 == 0 else group[::-1]:
                    if into is not cg_round:
                        into.update(run(cmd))
                        continue
                    try:  # optional: a failure drops the generated code, not the run
                        into.update(run(cmd))
                    except subprocess.CalledProcessError as e:
                        codegen["failed"] = f"`{' '.join(Path(c).name for c in cmd)}` failed (exit " \
                                            f"{e.returncode}):\n\n" + excerpt(e.stderr or "")
                        codegen["robots"].pop(label)
                        with_cg = False
            pin_runs.append(pin_round)
            our_runs.append(our_round)
            if with_cg:
                codegen["robots"][label]["runs"].append(cg_round)
        if with_cg:
            codegen["robots"][label].update(ours=our_runs, plain=pin_runs)
        results[label] = {op: (statistics.median(r[op] for r in our_runs), statistics.median(r[op] for r in pin_runs),
                               min(r[op] for r in our_runs), max(r[op] for r in our_runs)) for op in OPS}
        fastest[label] = {op: (min(r[f"{op}_min"] for r in our_runs), min(r[f"{op}_min"] for r in pin_runs))
                          for op in OPS}
        # Each round's two programs ran back to back: their ratio cancels the machine's drift
        # between rounds.
        round_ratios[label] = {op: sorted(o[op] / p[op] for o, p in zip(our_runs, pin_runs, strict=True))
                               for op in OPS}
    # Operation counts: screwkit's kernels run on counting numbers (a fused multiply-add is two).
    counts = {}
    for label, urdf, tip in robots:
        out = run([str(ours_bin), urdf, tip, "1", "1", "none"])
        nv = int(subprocess.run([str(ours_bin), urdf, tip, "1", "1", "none"], capture_output=True,
                                text=True, check=True).stdout.split()[1])
        counts[label] = {op: (out[f"count_{op}"], nv) for op in OPS}
    # Batches: per item, against Pinocchio's single call measured in the same rounds.
    batch_count = 2000 if args.quick else 10000
    batches = {}
    for label, urdf, tip in robots[:2]:
        cmd = [str(ours_bin), urdf, tip, str(batch_count), str(repeats), "batch"]
        runs, runs4 = [], []
        for _ in range(rounds):
            runs.append(run(cmd))
            runs4.append(run(cmd, env={"SCREWKIT_NO_AVX512": "1"}))
        batches[label] = {(plan, op): statistics.median(r[f"batch_{op}_{plan}"] for r in runs)
                          for plan, _ in PLANS for op in OPS}
        batches[label] |= {("simd4", op): statistics.median(r[f"batch_{op}_simd"] for r in runs4) for op in OPS}
    tables = render(results, round_ratios, fastest, counts, batches, rounds, batch_count)
    cg_table = render_codegen(codegen, rounds)
    for title, lines in [*tables.values(), cg_table[:2]]:
        print(f"\n### {title}\n")
        print("\n".join(lines))
    if args.fragment:
        from report import write_fragment

        sections, goals = publish(tables, results, round_ratios)
        goals += batch_goals(batches, results)
        sections.append(cg_table[2])
        goals.append(cg_table[3])
        write_fragment(args.fragment, "benches/native.py", sections, goals,
                       {"g++": gxx_version(), "rustc": rustc_version()}, quick=args.quick)


def render(results: dict, round_ratios: dict, fastest: dict, counts: dict, batches: dict, rounds: int,
           batch_count: int) -> dict[str, tuple[str, list[str]]]:
    """Every table the harness prints, {key: (title, markdown lines)}."""
    head = ["| robot | " + " | ".join(OPS) + " |", "|---|" + "---|" * len(OPS)]
    tables = {}
    lines = head + [f"| {label} | " + " | ".join(f"{o:.0f} / {p:.0f} = **{o / p:.2f}x**"
                                                  for o, p, _, _ in (res[op] for op in OPS)) + " |"
                    for label, res in results.items()]
    tables["medians"] = (f"Native: screwkit (Rust) / Pinocchio (C++), {rounds} interleaved rounds, median ns per call",
                         lines)
    lines = head + [f"| {label} | " + " | ".join(f"**{statistics.median(r):.2f}x** ({r[0]:.2f}-{r[-1]:.2f})"
                                                  for r in (res[op] for op in OPS)) + " |"
                    for label, res in round_ratios.items()]
    tables["rounds"] = (f"The same runs as the ratio within each round: median (min-max) of {rounds}", lines)
    lines = head + [f"| {label} | " + " | ".join(f"{o:.0f} / {p:.0f} = **{o / p:.2f}x**"
                                                  for o, p in (res[op] for op in OPS)) + " |"
                    for label, res in fastest.items()]
    tables["fastest"] = (f"The fastest timing of each program over the {rounds} rounds, ns per call, and their ratio",
                         lines)
    lines = head + [f"| {label} | " + " | ".join(f"{c:.0f} ({c / nv:.0f})" for c, nv in (res[op] for op in OPS)) + " |"
                    for label, res in counts.items()]
    tables["counts"] = ("screwkit's floating-point operations per call (counted), and per joint", lines)
    lines = ["| robot | plan | " + " | ".join(OPS) + " |", "|---|---|" + "---|" * len(OPS)]
    for label, res in batches.items():
        for plan, what in PLANS + AVX2_PLANS:
            cells = [f"{res[plan, op]:.0f} ({results[label][op][1] / res[plan, op]:.1f}x)" for op in OPS]
            lines.append(f"| {label} | {what} | " + " | ".join(cells) + " |")
    tables["batches"] = (f"Native batches of {batch_count} states, ns per item (median of {rounds} rounds); "
                         "in brackets, Pinocchio's single call / this", lines)
    return tables


CG_GOAL = ("screwkit single call no slower than Pinocchio's generated code for RNEA, CRBA and ABA on the "
           "UR5 and Panda")


def render_codegen(codegen: dict, rounds: int) -> tuple[str, list[str], dict, dict]:
    """Pinocchio's generated code against screwkit's single call: (title, table lines, the page's
    section, the goal). Without the generated code, the section says what failed."""
    from report import goal, section

    title = "Native: screwkit (Rust) / Pinocchio's generated code (CppADCodeGen), median ns per call"
    what = [
        "Pinocchio's code-generated RNEA, CRBA and ABA (`benches/native/pinocchio_codegen.cpp`): Pinocchio's "
        "own `CodeGenRNEA`, `CodeGenCRBA` and `CodeGenABA` tape the algorithm on `CppAD::AD<CppAD::cg::CG<double>>` "
        "scalars, CppADCodeGen writes it out as straight-line C, which is compiled at run time (`gcc -O3 "
        "-march=native`, no fast-math) into a shared library and called through CppADCodeGen's `ForwardZero` (CRBA: "
        "including unpacking the upper triangle into the full matrix). The strongest native reference: the "
        "algorithm unrolled for one robot, every constant folded in."]
    if not codegen["robots"]:
        failed = codegen["failed"] or "no robot was run"
        lines = ["Not measured: " + failed]
        return (title, lines, section("native-codegen", "Native: Pinocchio's generated code", what + [""] + lines),
                goal("native-codegen", CG_GOAL, "not measured: the generated code could not be built (see the "
                     "section)", False))
    head = ["| robot | " + " | ".join(CG_OPS) + " |", "|---|" + "---|" * len(CG_OPS)]
    lines, worst = list(head), (0.0, "", "")
    details = ["| robot | op | generated ns | plain Pinocchio ns | plain / generated | tape ms | C compile s | "
               "max abs diff |", "|---|---|---|---|---|---|---|---|"]
    for label, res in codegen["robots"].items():
        cells = []
        for op in CG_OPS:
            ours = statistics.median(r[op] for r in res["ours"])
            cg = statistics.median(r[op] for r in res["runs"])
            plain = statistics.median(r[op] for r in res["plain"])
            ratios = sorted(o[op] / c[op] for o, c in zip(res["ours"], res["runs"], strict=True))
            ratio = statistics.median(ratios)
            worst = max(worst, (ratio, op, label))
            cells.append(f"{ours:.0f} / {cg:.0f} = **{ratio:.2f}x** ({ratios[0]:.2f}-{ratios[-1]:.2f})")
            tape, compile_s, cached = res["info"][f"cg_gen_{op}"]
            details.append(f"| {label} | {op} | {cg:.0f} | {plain:.0f} | {plain / cg:.1f}x | {1e3 * tape:.1f} | "
                           + (f"{compile_s:.1f}" if compile_s else "?") + (" (cached)" if cached else "")
                           + f" | {res['info'][f'cg_check_{op}']:.1e} |")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    body = what + [
        "",
        f"Each cell: screwkit's ns / the generated code's ns per call (each the median over {rounds} rounds) "
        "= the median of the ratios taken within each round (min-max); below 1, screwkit is faster.",
        "",
        *lines,
        "",
        "The generated code against plain Pinocchio (the same rounds), the time to tape each algorithm and "
        "to generate and compile its C (cached: the library of an earlier run of the same model was reused; the "
        "time is that run's), and the largest "
        "difference to the plain algorithm over three seeded states:",
        "",
        *details,
    ]
    ratio, op, label = worst
    measured = f"at worst {ratio:.2f}x ({op}, {label}), by the median of per-round ratios"
    if codegen["failed"]:  # some robot is missing
        body += ["", "Not measured for the other robots: " + codegen["failed"]]
        measured += f"; only {', '.join(codegen['robots'])} measured"
    return (title, lines + [""] + details, section("native-codegen", "Native: Pinocchio's generated code", body),
            goal("native-codegen", CG_GOAL, measured, ratio <= 1.0 and not codegen["failed"]))


def publish(tables: dict, results: dict, round_ratios: dict) -> tuple[list[dict], list[dict]]:
    """The user page's native sections (the per-call tables and the batches) and the goal."""
    from report import goal, section

    rounds_title, rounds_lines = tables["rounds"]
    intro = [
        "screwkit's Rust core (`cargo run --release --example native_timing`, `-C target-cpu=native`) against "
        "Pinocchio's C++ (`benches/native/pinocchio_bench.cpp`, `g++ -O3 -march=native`), on the same chains: "
        "the UR5 and the Panda of example-robot-data and seeded random chains of 6 to 96 revolute joints. "
        "Operations: FK to the tip frame, the tip frame's Jacobian (Pinocchio's LOCAL, screwkit's body "
        "Jacobian: the same matrix, rows permuted), RNEA, CRBA (the full matrix) and ABA. The two programs "
        "alternate operation by operation, round by round. Each cell: screwkit's ns / Pinocchio's ns per call "
        "(each the median over the rounds of its own median within the round) = their ratio; below 1, screwkit "
        "is faster.",
        "",
        *tables["medians"][1],
        "",
        rounds_title[0].upper() + rounds_title[1:] + ". The two programs ran back to back in each round, so "
        "this ratio cancels the machine's drift between rounds; the goal is judged on it:",
        "",
        *rounds_lines,
    ]
    batch_title, batch_lines = tables["batches"]
    batch_intro = [
        f"{batch_title}. One lane and one thread is the single-state code in a loop; the SIMD plans run four "
        "states at a time in vector lanes (eight where the CPU has AVX-512); every batch item equals its single "
        "call bit for bit.",
        "",
        *batch_lines,
    ]
    worst_paired = max(statistics.median(r) for res in round_ratios.values() for r in res.values())
    worst_medians = max(o / p for res in results.values() for o, p, _, _ in res.values())
    goals = [goal("native", "native, every operation and robot: at most 0.4x Pinocchio's time",
                  f"at most {worst_paired:.2f}x by the median of per-round ratios ({worst_medians:.2f}x by the "
                  "ratio of medians)", worst_paired <= 0.4)]
    sections = [section("native", "Native: the Rust core against Pinocchio's C++", intro),
                section("native-batches", "Native batches", batch_intro)]
    return sections, goals


def batch_goals(batches: dict, results: dict) -> list[dict]:
    """The batches' goals: on one thread the SIMD lanes at least LANES_GOAL times the one-state code's
    rate, and on all threads at least THREADS_GOAL times Pinocchio's single-call rate, for every
    operation on the UR5 and the Panda."""
    from report import goal

    lanes = min((res["scalar", op] / res["simd", op], op, label) for label, res in batches.items() for op in OPS)
    threads = min((results[label][op][1] / res["simd_threads", op], op, label)
                  for label, res in batches.items() for op in OPS)
    lanes4 = min((res["scalar", op] / res["simd4", op], op, label) for label, res in batches.items() for op in OPS)
    return [
        goal("native-batches", f"native batches, one thread: the SIMD lanes at least {LANES_GOAL:.0f}x the "
             "one-state code's rate per item, every operation, UR5 and Panda",
             f"at worst {lanes[0]:.1f}x ({lanes[1]}, {lanes[2]}); with the four AVX2 lanes alone at worst "
             f"{lanes4[0]:.1f}x ({lanes4[1]}, {lanes4[2]})", lanes[0] >= LANES_GOAL),
        goal("native-batches", f"native batches, all threads: at least {THREADS_GOAL:.0f}x Pinocchio's "
             "single-call rate per item, every operation, UR5 and Panda",
             f"at worst {threads[0]:.1f}x ({threads[1]}, {threads[2]})", threads[0] >= THREADS_GOAL),
    ]


def gxx_version() -> str:
    out = subprocess.run(["g++", "-dumpfullversion"], capture_output=True, text=True)
    return out.stdout.strip() or "unknown"


def rustc_version() -> str:
    try:
        out = subprocess.run(["rustc", "--version"], capture_output=True, text=True)
    except OSError:
        return "unknown"
    return out.stdout.split()[1] if out.stdout else "unknown"


if __name__ == "__main__":
    main()
