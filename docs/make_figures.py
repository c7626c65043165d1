"""Run the documentation's code examples: the figures of the site, and the engine of the docs' tests.

`python docs/make_figures.py` (run by `make docs`) executes each tutorial page's Python blocks in
order, in one namespace per page, in a scratch working directory, and copies the figures that the
page saves (`fig.savefig("ch09-time-optimal.png")`) to `docs/images/tutorials`, where the site
shows them. `tests/test_docs.py` runs the same blocks in a temporary directory and checks their output.

The conventions of a page:

- A ```` ```python ```` block runs; the page's blocks share one namespace, like a notebook.
- A ```` ```text ```` block right after a Python block is that block's expected standard output
  (compared line by line, trailing spaces ignored).
- In a ```` ```console ```` block, each `$ screwkit ARGS` line runs `python -m screwkit ARGS`, and the
  lines up to the next `$` are its expected output.
- Other blocks (```` ```sh ````, ```` ```rust ````, ...) are not run here.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
FIGURES = ROOT / "docs" / "images" / "tutorials"
#: How a console block's `screwkit` runs (the runner's own tests point it at a stand-in).
SCREWKIT = [sys.executable, "-m", "screwkit"]
_OPEN = re.compile(r"^(?P<indent> *)```(?P<lang>[\w+-]*)\s*$")


@dataclass
class Block:
    """One fenced block of a page: its language, first line (1-based) and text."""

    lang: str
    line: int
    text: str
    expected: str | None = None  # for a python block: the text block right after it


class ExampleError(AssertionError):
    """A documentation example failed: it raised, or printed something else than the page shows."""


def blocks(markdown: str) -> list[Block]:
    """The fenced blocks of a Markdown text, each python block paired with the text block after it."""
    found: list[Block] = []
    lines = markdown.splitlines()
    i = 0
    previous_end = -10
    while i < len(lines):
        m = _OPEN.match(lines[i])
        if not m:
            i += 1
            continue
        indent, lang, start = m["indent"], m["lang"], i + 1
        j = start
        while j < len(lines) and lines[j].strip() != "```":
            j += 1
        if j == len(lines):
            raise ExampleError(f"line {i + 1}: the ``` block is never closed")
        text = "\n".join(line[len(indent):] if line.startswith(indent) else line for line in lines[start:j])
        gap = lines[previous_end + 1 : i] if previous_end >= 0 else ["x"]
        if lang == "text" and found and found[-1].lang == "python" and not any(s.strip() for s in gap):
            found[-1].expected = text
        else:
            found.append(Block(lang, start, text))
        previous_end = j
        i = j + 1
    return found


def _lines(text: str) -> list[str]:
    out = [line.rstrip() for line in text.splitlines()]
    while out and not out[-1]:
        out.pop()
    while out and not out[0]:
        out.pop(0)
    return out


def _compare(where: str, expected: str, actual: str) -> None:
    if _lines(expected) != _lines(actual):
        raise ExampleError(f"{where}: the output differs from the page.\n--- the page shows:\n{expected}\n"
                           f"--- the code printed:\n{actual}")


def run_console(where: str, text: str, cwd: Path) -> None:
    """Each `$ screwkit ARGS` line as `python -m screwkit ARGS`, its output compared."""
    commands: list[tuple[str, list[str]]] = []
    for line in text.splitlines():
        if line.startswith("$ "):
            commands.append((line[2:], []))
        elif commands:
            commands[-1][1].append(line)
        elif line.strip():
            raise ExampleError(f"{where}: output before the first `$` line: {line!r}")
    for command, expected in commands:
        argv = shlex.split(command)
        if not argv or argv[0] != "screwkit":
            raise ExampleError(f"{where}: only `screwkit` commands run in a console block, not {command!r}")
        env = dict(os.environ, MPLBACKEND="Agg", COLUMNS="100", NO_COLOR="1", TERM="dumb")
        done = subprocess.run([*SCREWKIT, *argv[1:]], cwd=cwd, env=env,
                              capture_output=True, text=True, timeout=120, check=False)
        if done.returncode != 0:
            raise ExampleError(f"{where}: `{command}` exited with {done.returncode}:\n{done.stderr}")
        _compare(f"{where}: `{command}`", "\n".join(expected), done.stdout)


def run_page(page: Path, cwd: Path) -> int:
    """Run a page's examples in `cwd` (which becomes the working directory); returns how many ran."""
    name = page.relative_to(ROOT) if page.is_relative_to(ROOT) else page
    namespace: dict[str, object] = {"__name__": "__docs__"}
    ran = 0
    old = Path.cwd()
    printing = np.get_printoptions()  # a page's np.set_printoptions stays on the page
    os.chdir(cwd)
    try:
        for block in blocks(page.read_text(encoding="utf-8")):
            where = f"{name}:{block.line}"
            if block.lang == "python":
                out = io.StringIO()
                with contextlib.redirect_stdout(out):
                    exec(compile(block.text, where, "exec"), namespace)  # noqa: S102 - the page's own code
                if block.expected is not None:
                    _compare(where, block.expected, out.getvalue())
                ran += 1
            elif block.lang == "console":
                run_console(where, block.text, cwd)
                ran += 1
    finally:
        os.chdir(old)
        np.set_printoptions(**printing)
    return ran


def tutorial_pages() -> list[Path]:
    return sorted((ROOT / "docs" / "tutorials").glob("ch*.md"))


def main() -> None:
    import shutil
    import tempfile

    os.environ.setdefault("MPLBACKEND", "Agg")
    FIGURES.mkdir(parents=True, exist_ok=True)
    for page in tutorial_pages():
        # Each page runs in a scratch directory, and only the figures it saved are kept (a page
        # may also write a CSV, as Chapter 13's capstone does).
        with tempfile.TemporaryDirectory() as scratch:
            run_page(page, Path(scratch))
            made = sorted(Path(scratch).glob("*.png"))
            for figure in made:
                shutil.copyfile(figure, FIGURES / figure.name)
        print(f"{page.relative_to(ROOT)}: {', '.join(f.name for f in made) or 'no figure'}")


if __name__ == "__main__":
    main()
