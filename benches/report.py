"""Assemble docs/benchmarks.md, the user page, from the fragments the bench scripts write.

`make bench` runs `benches/compare.py`, `benches/methods.py`, `benches/ik.py`, `benches/native.py`,
`benches/derivatives.py` and `benches/studies.py` with
`--fragment target/bench/<name>.json`, then this script, which writes the page: a header (command,
date, commit, CPU, versions), the goals and whether each is met, and one section per comparison.
Nothing on the page is typed by hand; history and analysis go in docs/performance-notes.md.

A fragment is JSON:

    {"script": "benches/native.py", "commit": "abc1234", "date": "2026-12-18", "quick": false,
     "versions": {"pin": "4.1.0"},
     "sections": [{"key": "native", "title": "...", "body": "markdown", "commit": "(optional)"}],
     "goals": [{"section": "native", "goal": "...", "measured": "...", "met": true}]}

Run with `python benches/report.py [FRAGMENT_DIR] [--out docs/benchmarks.md]`. After one script re-run
alone, `--update` puts its sections and goals in place on the existing page (each marked with the
commit it was measured at) and leaves the rest of the page, and its header, as the full run wrote
them.
"""

from __future__ import annotations

import argparse
import collections
import datetime
import importlib.metadata
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FRAGMENTS = ROOT / "target" / "bench"
PAGE = ROOT / "docs" / "benchmarks.md"
# The scripts whose fragments make the page; a missing one is an error (a partial run is not published).
EXPECTED = ("compare", "methods", "ik", "native", "derivatives", "studies")
# Sections in the order a user reads them; keys not listed come after, in fragment order.
ORDER = ("native", "native-batches", "native-codegen", "methods", "peers", "book", "ik", "trajectory",
         "derivatives", "derivatives-python", "derivatives-batches", "studies")
HEADER_VERSIONS = {"Python": None, "numpy": "numpy", "pin": "pin", "screwkit": "screwkit"}

INTRO = """\
screwkit against its peers, timed side by side on one machine in one run: the Rust core against
Pinocchio's C++ natively; from Python against Pinocchio, dynibo, the Robotics Toolbox and the book's
own library `modern-robotics`; inverse kinematics against the Robotics Toolbox; time-optimal scaling
against toppra; the derivatives of the dynamics against Pinocchio's analytic ones. Each peer's
result is checked against screwkit's before it is timed. Timings on a shared machine drift (by up
to 60 % within the hour on the 2-core virtual machine screwkit is benchmarked on): compare the
ratios, each taken within one run, rather than times across runs.

Written by `make bench` (`benches/report.py` assembles it from the bench scripts); do not edit it by
hand. How the figures got here, and what was tried on the way: [performance-notes.md](performance-notes.md)."""


# --- what the scripts call ------------------------------------------------------------------------


def commit() -> str:
    """`git rev-parse --short HEAD`, or "unknown" outside a checkout."""
    try:
        out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=ROOT)
        return out.stdout.strip() or "unknown"
    except OSError:
        return "unknown"


def cpu_name() -> str:
    """The `model name` of /proc/cpuinfo (else what `platform` knows)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> str:
    return f"{cpu_name()}, {platform.machine()}, {len(os.sched_getaffinity(0))} cores, {platform.system()}"


def version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def section(key: str, title: str, lines: list[str]) -> dict:
    return {"key": key, "title": title, "body": "\n".join(lines).strip("\n")}


def goal(section_key: str, what: str, measured: str, met: bool) -> dict:
    return {"section": section_key, "goal": what, "measured": measured, "met": bool(met)}


def write_fragment(path: str | os.PathLike, script: str, sections: list[dict], goals: list[dict],
                   versions: dict[str, str] | None = None, quick: bool = False) -> None:
    """Write one script's fragment (its markdown sections and goals) for `report.py` to assemble."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fragment = {
        "script": script,
        "commit": commit(),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d"),
        "quick": quick,
        "machine": machine(),
        "versions": versions or {},
        "sections": sections,
        "goals": goals,
    }
    path.write_text(json.dumps(fragment, indent=1, ensure_ascii=False) + "\n")


# --- the page ---------------------------------------------------------------------------------------


def load(folder: Path, expected: tuple[str, ...] = EXPECTED) -> list[dict]:
    """The fragments in `folder`, expected ones first; raises if one of `expected` is missing."""
    found = {p.stem: json.loads(p.read_text()) for p in sorted(folder.glob("*.json"))}
    missing = [name for name in expected if name not in found]
    if missing:
        raise FileNotFoundError(f"no fragment for {', '.join(missing)} in {folder} (did make bench run them all?)")
    return [found[n] for n in expected] + [f for n, f in found.items() if n not in expected]


def header_versions(fragments: list[dict]) -> str:
    parts = {"Python": platform.python_version()}
    parts |= {name: version(dist) for name, dist in HEADER_VERSIONS.items() if dist}
    for f in fragments:
        for name, v in f.get("versions", {}).items():
            parts.setdefault(name, v)
    return ", ".join(f"{name} {v}" for name, v in parts.items())


def render(fragments: list[dict], run: dict[str, str]) -> str:
    """The page. `run` has the header's command, date, commit, machine and versions (`run_header`)."""
    sections = [(s, f) for f in fragments for s in f["sections"]]
    rank = {key: i for i, key in enumerate(ORDER)}
    sections.sort(key=lambda sf: rank.get(sf[0]["key"], len(ORDER)))
    out = ["# Benchmarks", "", INTRO, "", "## The run", "", "| | |", "|---|---|"]
    for name in ("command", "date", "commit", "machine", "versions"):
        out.append(f"| {name} | {f'`{run[name]}`' if name == 'commit' else run[name]} |")

    def measured_at(s: dict, f: dict) -> str | None:
        at = s.get("commit", f["commit"])
        note = []
        if at != run["commit"]:
            note.append(f"measured at commit `{at}` ({s.get('date', f['date'])}), not at the commit above")
        if f.get("machine", run["machine"]) != run["machine"]:
            note.append(f"measured on {f['machine']}")
        if f.get("quick"):
            note.append("a quick smoke run (`--quick`), not a full one")
        return "; ".join(note) or None

    goals = [g for f in fragments for g in f["goals"]]
    goals.sort(key=lambda g: rank.get(g["section"], len(ORDER)))
    met = sum(g["met"] for g in goals)
    out += ["", "## Goals", "", f"{met} of {len(goals)} met.", "", "| goal | measured | status |", "|---|---|---|"]
    out += [f"| {g['goal']} | {g['measured']} | {'met' if g['met'] else '**missed**'} |" for g in goals]
    for s, f in sections:
        out += ["", f"## {s['title']}", ""]
        note = measured_at(s, f)
        if note:
            out += [f"*{note[0].upper() + note[1:]}.*", ""]
        out.append(s["body"])
    return "\n".join(out) + "\n"


def run_header(fragments: list[dict], command: str = "make bench") -> dict[str, str]:
    """The header: the commit checked out now, and the machine and newest date of the fragments (where
    the figures were measured; this script only assembles them)."""
    machines = collections.Counter(f.get("machine") for f in fragments if f.get("machine"))
    return {
        "command": f"`{command}`",
        "date": max((f["date"] for f in fragments), default="unknown"),
        "commit": commit(),
        "machine": machines.most_common(1)[0][0] if machines else machine(),
        "versions": header_versions(fragments),
    }


def parse_page(text: str) -> tuple[dict[str, str], list[dict], list[tuple[str, str]]]:
    """An assembled page back into its run header, its goals (as `goal` makes them) and its sections
    as (title, body) in page order (a section's note line, if any, is kept in its body)."""
    parts = text.split("\n## ")
    run: dict[str, str] = {}
    goals: list[dict] = []
    sections: list[tuple[str, str]] = []
    for part in parts[1:]:
        title, _, body = part.partition("\n")
        body = body.strip("\n")
        rows = [line for line in body.splitlines() if line.startswith("| ")]
        if title == "The run":
            for row in rows[1:]:  # after the empty header row (the separator is not a "| " row)
                name, value = row[2:-2].split(" | ", 1)
                run[name] = value.strip("`") if name == "commit" else value
        elif title == "Goals":
            for row in rows[1:]:
                what, measured, status = (c.strip() for c in row[2:-2].split(" | "))
                goals.append({"section": None, "goal": what, "measured": measured, "met": status == "met"})
        else:
            sections.append((title, body))
    return run, goals, sections


def update(text: str, fragments: list[dict]) -> str:
    """The page `text` with the sections and goals of `fragments` (a partial re-run) put in place of
    those of the same title and goal, each re-run section marked with the commit and date it was
    measured at; the header (the full run's) and every other section stay as they were."""
    run, goals, sections = parse_page(text)
    fresh = {s["title"]: (s, f) for f in fragments for s in f["sections"]}
    unknown = [t for t in fresh if t not in {title for title, _ in sections}]
    if unknown:
        raise ValueError(f"no section titled {', '.join(map(repr, unknown))} on the page: run the whole make bench")
    new_goals = {g["goal"]: g for f in fragments for g in f["goals"]}
    goals = [new_goals.pop(g["goal"], g) for g in goals] + list(new_goals.values())
    met = sum(g["met"] for g in goals)
    out = [text.split("\n## ")[0].rstrip("\n"), "", "## The run", "", "| | |", "|---|---|"]
    out += [f"| {name} | {f'`{v}`' if name == 'commit' else v} |" for name, v in run.items()]
    out += ["", "## Goals", "", f"{met} of {len(goals)} met.", "", "| goal | measured | status |", "|---|---|---|"]
    out += [f"| {g['goal']} | {g['measured']} | {'met' if g['met'] else '**missed**'} |" for g in goals]
    for title, body in sections:
        out += ["", f"## {title}", ""]
        if title in fresh:
            s, f = fresh[title]
            note = f"measured at commit `{s.get('commit', f['commit'])}` ({s.get('date', f['date'])}) by " \
                   f"`{f['script']}` alone, not at the commit above"
            if f.get("machine", run.get("machine")) != run.get("machine"):
                note += f"; measured on {f['machine']}"
            if f.get("quick"):
                note += "; a quick smoke run (`--quick`), not a full one"
            out += [f"*{note[0].upper() + note[1:]}.*", "", s["body"]]
        else:
            out.append(body)
    return "\n".join(out) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fragments", nargs="?", type=Path, default=FRAGMENTS, help="folder of the fragments")
    parser.add_argument("--out", type=Path, default=PAGE, help="the page to write (default docs/benchmarks.md)")
    parser.add_argument("--update", action="store_true",
                        help="a partial re-run: replace on the page `--out` only the sections and goals of "
                             "the fragments found, each marked with its commit")
    args = parser.parse_args(argv)
    if args.update:
        fragments = load(args.fragments, expected=())
        if not fragments:
            sys.exit(f"no fragment in {args.fragments}")
        try:
            args.out.write_text(update(args.out.read_text(), fragments))
        except ValueError as e:
            sys.exit(str(e))
        print(f"updated {args.out} from {len(fragments)} fragments in {args.fragments}")
        return
    try:
        fragments = load(args.fragments)
    except FileNotFoundError as e:
        sys.exit(str(e))
    run = run_header(fragments)
    args.out.write_text(render(fragments, run))
    print(f"wrote {args.out} from {len(fragments)} fragments in {args.fragments}")


if __name__ == "__main__":
    main()
