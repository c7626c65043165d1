"""benches/report.py assembles docs/benchmarks.md from the bench scripts' fragments: the page's structure.

No timing runs here: the native and book-library sections are rendered by the scripts' own functions
from made-up figures, the IK one is written by hand, and the assembler runs on them in a tmp dir.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest

BENCHES = Path(__file__).resolve().parent.parent / "benches"
sys.path.insert(0, str(BENCHES))

import compare  # noqa: E402
import derivatives  # noqa: E402
import native  # noqa: E402
import report  # noqa: E402
import studies  # noqa: E402

ROBOTS = ["UR5", "Panda", "random chain n=6"]


def native_fragment(ratio: float) -> tuple[list[dict], list[dict]]:
    """The native sections for made-up timings where screwkit takes `ratio` times Pinocchio's time."""
    pin_ns = {"fk": 400.0, "jacobian": 500.0, "rnea": 1400.0, "crba": 800.0, "aba": 3000.0}
    results = {label: {op: (ratio * t, t, ratio * t * 0.9, ratio * t * 1.1) for op, t in pin_ns.items()}
               for label in ROBOTS}
    round_ratios = {label: {op: [ratio * 0.9, ratio, ratio * 1.1] for op in native.OPS} for label in ROBOTS}
    fastest = {label: {op: (ratio * t * 0.9, t * 0.95) for op, t in pin_ns.items()} for label in ROBOTS}
    counts = {label: {op: (700.0, 6) for op in native.OPS} for label in ROBOTS}
    batches = {label: {(plan, op): 100.0 for plan, _ in native.PLANS + native.AVX2_PLANS for op in native.OPS}
               for label in ROBOTS[:2]}
    tables = native.render(results, round_ratios, fastest, counts, batches, rounds=3, batch_count=10000)
    assert set(tables) == {"medians", "rounds", "fastest", "counts", "batches"}
    return native.publish(tables, results, round_ratios)


def derivatives_fragment(ratio: float) -> tuple[list[dict], list[dict]]:
    """The derivatives' sections for made-up timings where screwkit takes `ratio` times Pinocchio's time,
    both growing as n²."""
    results = {}
    for label, n in [("UR5", 6), ("Panda", 7)] + [(f"random chain n={n}", n) for n in derivatives.CHAINS]:
        pin_ns = {"rnea_derivatives": 100.0 * n * n, "aba_derivatives": 150.0 * n * n}
        results[label] = {"n": n} | {op: (ratio * t, t, [ratio * 0.9, ratio, ratio * 1.1]) for op, t in pin_ns.items()}
    fitted, tail = derivatives.slopes(results), derivatives.slopes(results, smallest=24)
    assert all(abs(s - 2.0) < 1e-9 for s in (*fitted.values(), *tail.values()))
    _, native_section, native_goal = derivatives.render_native(results, 3, fitted, tail, "images/x.png")
    rows = [(label, op, form, ratio * 2e-6, 2e-6, 1e-15) for label in ("UR5", "Panda") for op in derivatives.OPS
            for form in ("gravity=", "gravity=, f_tip=")]
    batch_rows = [("UR5", "`inverse_dynamics_derivatives`", 1e-6, 3e-6, 6e-6)]
    sections, goals, _, _ = derivatives.render_python(rows, batch_rows, 1e-15)
    return [native_section, *sections], [native_goal, derivatives.slope_goal(fitted, tail), *goals]


def book_fragment() -> tuple[dict, list[dict]]:
    t = (1e-5, 9e-6, 2e-5)
    rows = [("MatrixExp6", t, (1e-7, 9e-8, 2e-7), 100.0, 20), ("InverseDynamics (UR5)", t, (1e-7,) * 3, 300.0, 1000),
            ("Adjoint", t, (1e-6,) * 3, 10.0, 0)]
    batch_rows = [("se3.exp", t, (1e-8,) * 3, 1000.0, 200)]
    return compare.book_section(rows, batch_rows)


def ik_fragment() -> tuple[list[dict], list[dict]]:
    lines = ["The protocol.", "", "| robot / solver | median per solve | success |", "|---|---|---|",
             "| UR5: screwkit `Robot.ik` | 14.7 µs | 100.00% |"]
    return [report.section("ik", "Inverse kinematics (Chapter 6)", lines)], [
        report.goal("ik", "IK on the UR5: at most half the Toolbox's median time", "14.7 µs against 118 µs", True)]


@pytest.fixture
def fragments(tmp_path: Path) -> Path:
    folder = tmp_path / "bench"
    native_sections, native_goals = native_fragment(0.3)
    report.write_fragment(folder / "native.json", "benches/native.py", native_sections, native_goals, {"g++": "12"})
    book, book_goals = book_fragment()
    report.write_fragment(folder / "compare.json", "benches/compare.py",
                          [report.section(book["key"], book["title"], book["body_lines"])], book_goals,
                          {"modern-robotics": "1.1.1"})
    ik_sections, ik_goals = ik_fragment()
    report.write_fragment(folder / "ik.json", "benches/ik.py", ik_sections, ik_goals)
    report.write_fragment(folder / "derivatives.json", "benches/derivatives.py", *derivatives_fragment(0.3))
    methods = [report.section("methods", "From Python: every method, as users call it",
                              ["| robot | method | form | screwkit | Pinocchio | ratio |", "|---|---|---|---|---|---|",
                               "| UR5 | `mass_matrix` | default | 400 ns | 1.70 µs | 0.24 |"])]
    report.write_fragment(folder / "methods.json", "benches/methods.py", methods,
                          [report.goal("methods", "every dynamics method: at most 0.5x", "worst 0.24x", True)])
    run = {"workers": 1, "wall": 34.0, "tasks": 31, "chunk": 1500, "compute": 33.0, "task_median": 1.1,
           "task_bytes": 45_000, "result_bytes": 25_000, "fixed_bytes": 8_700, "cores": 0.98}
    figures = {"voxel": 0.05, "orientations": 64, "voxels": 45_025, "reachable": 28_487, "mean_score": 0.51,
               "local": 40.0, "radius": 1.103, "paper_voxels": 5_625_901,
               "runs": [run, run | {"workers": 2, "wall": 18.0, "compute": 34.0, "cores": 1.9}]}
    report.write_fragment(folder / "studies.json", "benches/studies.py", *studies.render(figures))
    return folder


def tables(page: str) -> list[list[str]]:
    """Every markdown table of the page, as its lines."""
    out, current = [], []
    for line in page.splitlines() + [""]:
        if line.startswith("|"):
            current.append(line)
        elif current:
            out.append(current)
            current = []
    return out


def assemble(folder: Path, tmp_path: Path) -> str:
    out = tmp_path / "benchmarks.md"
    report.main([str(folder), "--out", str(out)])
    return out.read_text()


def test_page_has_the_header_goals_and_one_section_per_comparison(fragments, tmp_path):
    page = assemble(fragments, tmp_path)
    lines = page.splitlines()
    assert lines[0] == "# Benchmarks"
    assert len(lines) <= 200
    headings = [line[3:] for line in lines if line.startswith("## ")]
    assert headings == ["The run", "Goals", "Native: the Rust core against Pinocchio's C++", "Native batches",
                        "From Python: every method, as users call it",
                        "From Python: the book's library (`modern_robotics`)", "Inverse kinematics (Chapter 6)",
                        "Derivatives of the dynamics, natively", "Derivatives of the dynamics, from Python",
                        "Derivatives of the dynamics: batches", "Studies on Dask: the UR5's reachability map"]
    run = dict(re.findall(r"^\| (command|date|commit|machine|versions) \| (.*) \|$", page, flags=re.M))
    assert run["command"] == "`make bench`"
    assert run["commit"] == f"`{report.commit()}`"
    assert run["machine"] == report.machine()
    assert report.cpu_name() in run["machine"]
    for name in ("Python", "numpy", "pin", "screwkit", "modern-robotics", "g++"):
        assert re.search(rf"(^|, ){re.escape(name)} \S", run["versions"]), (name, run["versions"])
    # The goals: native (met at 0.3x), the methods, the book's single calls (InverseDynamics missed) and
    # batches, IK, the derivatives (native, slope, Python: met at 0.3x).
    goals = next(t for t in tables(page) if t[0] == "| goal | measured | status |")[2:]
    assert len(goals) == 9
    assert sum(row.endswith("| met |") for row in goals) == 8
    assert sum(row.endswith("| **missed** |") for row in goals) == 1
    assert "8 of 9 met." in page
    assert "at worst 0.30x (rnea_derivatives, random chain n=96)" in page
    assert "1.89x (best 34.0 s on 1 worker, 18.0 s on 2)" in page
    assert "at most 0.30x by the median of per-round ratios" in page
    assert "`InverseDynamics (UR5)` 300x (goal 1000x)" in page
    # Every table is well formed: a header, a separator, and rows of the header's width.
    for table in tables(page):
        width = table[0].count("|")
        assert re.fullmatch(r"\|(---\|)+", table[1]), table[1]
        assert all(row.count("|") == width for row in table), table
    # Sections measured at the run's commit carry no note.
    assert "measured at commit" not in page.lower()


def test_the_batch_goals_take_the_worst_operation():
    pin_ns = {"fk": 400.0, "jacobian": 500.0, "rnea": 1400.0, "crba": 800.0, "aba": 3000.0}
    results = {label: {op: (100.0, t, 90.0, 110.0) for op, t in pin_ns.items()} for label in ROBOTS[:2]}
    # One state 90 ns; the lanes 30 (3.0x) except the Panda's jacobian at 31 (2.9x); all threads 20
    # (Pinocchio's fk 400 ns: 20x) except the UR5's fk at 70 (5.7x).
    batches = {label: {(plan, op): {"scalar": 90.0, "simd": 30.0, "simd4": 45.0, "simd_threads": 20.0}[plan]
                       for plan, _ in native.PLANS + native.AVX2_PLANS for op in native.OPS} for label in ROBOTS[:2]}
    lanes, threads = native.batch_goals(batches, results)
    assert lanes["met"] and threads["met"]
    assert "at worst 3.0x" in lanes["measured"] and "four AVX2 lanes alone at worst 2.0x" in lanes["measured"]
    batches["Panda"]["simd", "jacobian"] = 31.0
    batches["UR5"]["simd_threads", "fk"] = 70.0
    lanes, threads = native.batch_goals(batches, results)
    assert not lanes["met"] and "2.9x (jacobian, Panda)" in lanes["measured"]
    assert not threads["met"] and "5.7x (fk, UR5)" in threads["measured"]


def test_native_goal_is_missed_above_0_4x(tmp_path):
    sections, goals = native_fragment(0.45)
    assert [s["key"] for s in sections] == ["native", "native-batches"]
    assert goals == [report.goal("native", goals[0]["goal"], goals[0]["measured"], False)]
    assert "0.45x" in goals[0]["measured"]


def test_derivatives_goals_are_missed_above_their_bounds():
    sections, goals = derivatives_fragment(0.6)
    assert [s["key"] for s in sections] == ["derivatives", "derivatives-python", "derivatives-batches"]
    assert [g["met"] for g in goals] == [False, True, True]  # native above 0.5x; the slope; Python within 0.7x
    assert "0.60x" in goals[0]["measured"]
    assert not derivatives_fragment(0.75)[1][2]["met"]
    assert "![Native time of the derivatives against n, log-log](images/x.png)" in sections[0]["body"]


def test_a_section_from_another_commit_or_a_quick_run_says_so(fragments, tmp_path):
    path = fragments / "ik.json"
    fragment = json.loads(path.read_text())
    fragment["commit"], fragment["date"], fragment["quick"] = "0000000", "2026-12-13", True
    path.write_text(json.dumps(fragment))
    page = assemble(fragments, tmp_path)
    section = page.split("## Inverse kinematics (Chapter 6)\n\n", 1)[1]
    assert section.startswith("*Measured at commit `0000000` (2026-12-13), not at the commit above; "
                              "a quick smoke run (`--quick`), not a full one.*")


def test_a_missing_fragment_is_an_error(fragments, tmp_path):
    (fragments / "native.json").unlink()
    with pytest.raises(SystemExit, match="no fragment for native"):
        assemble(fragments, tmp_path)


def codegen_runs(ours: float, generated: float) -> dict:
    """Made-up rounds of Pinocchio's generated code for the UR5 and Panda (native.py's `codegen`)."""
    info = {**{f"cg_gen_{op}": (0.001, 1.5, 0.0) for op in native.CG_OPS},
            **{f"cg_check_{op}": 1e-14 for op in native.CG_OPS}}
    rounds = [{op: 1.0 + 0.1 * r for op in native.CG_OPS} for r in range(3)]
    scaled = lambda t: [{op: t * x for op, x in r.items()} for r in rounds]  # noqa: E731
    return {"failed": None, "robots": {label: {"info": info, "runs": scaled(generated), "ours": scaled(ours),
                                               "plain": scaled(2 * generated)} for label in ROBOTS[:2]}}


def test_codegen_section_and_goal():
    title, lines, section, goal = native.render_codegen(codegen_runs(150.0, 200.0), rounds=3)
    assert section["key"] == goal["section"] == "native-codegen"
    assert goal["met"] and "at worst 0.75x" in goal["measured"]
    assert "| UR5 | 165 / 220 = **0.75x** (0.75-0.75) |" in section["body"]  # medians of 3 rounds
    for table in tables(section["body"]):
        assert all(row.count("|") == table[0].count("|") for row in table), table
    assert not native.render_codegen(codegen_runs(250.0, 200.0), rounds=3)[3]["met"]
    failed = {"failed": "`g++ x.cpp` failed:\n\n```\nx.cpp:1: error: no\n```", "robots": {}}
    _, _, section, goal = native.render_codegen(failed, rounds=3)
    assert not goal["met"] and "not measured" in goal["measured"]
    assert "x.cpp:1: error: no" in section["body"]


def test_update_replaces_only_the_rerun_sections_and_goals(fragments, tmp_path):
    page_path = tmp_path / "benchmarks.md"
    before = assemble(fragments, tmp_path)
    rerun = tmp_path / "rerun"
    report.write_fragment(rerun / "derivatives.json", "benches/derivatives.py", *derivatives_fragment(0.6))
    fragment = json.loads((rerun / "derivatives.json").read_text())
    fragment["commit"], fragment["date"] = "1111111", "2026-12-24"
    (rerun / "derivatives.json").write_text(json.dumps(fragment))
    report.main([str(rerun), "--out", str(page_path), "--update"])
    after = page_path.read_text()
    split = lambda page: dict(part.partition("\n")[::2] for part in page.split("\n## ")[1:])  # noqa: E731
    old, new = split(before), split(after)
    assert list(old) == list(new)  # the same sections, in the same order
    rerun_titles = {s["title"] for s in fragment["sections"]}
    assert len(rerun_titles) == 3
    for title in old:
        if title in rerun_titles:
            assert new[title] != old[title]
            assert new[title].startswith("\n*Measured at commit `1111111` (2026-12-24) by "
                                         "`benches/derivatives.py` alone, not at the commit above.*")
        elif title == "Goals":
            # The native derivatives' goal is missed at 0.6x; the other eight goals are unchanged.
            assert "7 of 9 met." in new[title] and "8 of 9 met." in old[title]
            assert "0.60x" in new[title] and "0.60x" not in old[title]
        else:
            assert new[title] == old[title], title
    # Updating again with the same fragment changes nothing.
    report.main([str(rerun), "--out", str(page_path), "--update"])
    assert page_path.read_text() == after
    # A fragment whose section the page does not have is refused.
    fragment["sections"][0]["title"] = "Something new"
    (rerun / "derivatives.json").write_text(json.dumps(fragment))
    with pytest.raises(SystemExit, match="no section titled 'Something new'"):
        report.main([str(rerun), "--out", str(page_path), "--update"])
