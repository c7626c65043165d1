"""The documentation runs: every example in docs/**/*.md and README.md, and the site's strict build.

Each page's ```python blocks run in order in one namespace (like a notebook), in a temporary working
directory; a ```text block right after one is its expected output, and ```console blocks run the
`screwkit` command (docs/make_figures.py holds the runner, which `make docs` also uses to draw
the tutorials' figures). The runner is tested on small pages under tests/fixtures/docs, including
that a wrong output fails. `mkdocs build --strict` fails on a broken link or a missing API reference.
"""

from __future__ import annotations

import importlib.util
import inspect
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = Path(__file__).resolve().parent / "fixtures" / "docs"

_spec = importlib.util.spec_from_file_location("screwkit_docs_runner", ROOT / "docs" / "make_figures.py")
assert _spec is not None and _spec.loader is not None
runner = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = runner
_spec.loader.exec_module(runner)

PAGES = sorted(ROOT.glob("docs/**/*.md")) + [ROOT / "README.md"]
RUNNABLE = [p for p in PAGES if any(b.lang in ("python", "console") for b in runner.blocks(p.read_text("utf-8")))]


@pytest.mark.parametrize("page", RUNNABLE, ids=[str(p.relative_to(ROOT)) for p in RUNNABLE])
def test_page_examples_run(page: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MPLBACKEND", "Agg")
    assert runner.run_page(page, tmp_path) > 0


def test_every_tutorial_runs_and_has_a_figure() -> None:
    pages = runner.tutorial_pages()
    assert [p.name[:4] for p in pages] == ["ch02", "ch03", "ch04", "ch05", "ch06", "ch08", "ch09", "ch11", "ch13"]
    every = set()
    for page in pages:
        text = page.read_text("utf-8")
        saved = re.findall(r'savefig\("([^"]+\.png)"', text)
        shown = re.findall(r"\]\(\.\./images/tutorials/([^)]+\.png)\)", text)
        assert saved and set(saved) == set(shown), page.name
        assert "plot." in text, f"{page.name}: its figure comes from screwkit.plot"
        assert "$$" in text, f"{page.name}: the chapter's formulas"
        assert "## Where screwkit differs from the book library" in text, page.name
        assert re.search(r"```python\n.*?```\n\n```text\n", text, flags=re.DOTALL), f"{page.name}: an output shown"
        for name in shown:
            assert (runner.FIGURES / name).is_file(), f"{name}: run `make docs` (docs/make_figures.py)"
        every |= set(shown)
    assert {p.name for p in runner.FIGURES.iterdir()} == every, "docs/images/tutorials holds the pages' figures only"


# ---------------------------------------------------------------- the runner itself


@pytest.fixture
def echo_cli(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(runner, "SCREWKIT", [sys.executable, str(FIXTURES / "echo_cli.py")])


def test_runner_passes_a_good_page(tmp_path: Path, echo_cli: None) -> None:
    blocks = runner.blocks((FIXTURES / "good.md").read_text("utf-8"))
    assert [b.lang for b in blocks] == ["python", "python", "sh", "console"]
    assert blocks[0].expected == "x = 42" and blocks[1].expected == "43"
    assert runner.run_page(FIXTURES / "good.md", tmp_path) == 3


@pytest.mark.parametrize(("page", "message"), [
    ("wrong-output.md", "the output differs from the page"),
    ("raises.md", ""),
    ("wrong-console.md", "`screwkit tour`: the output differs"),
    ("failing-console.md", "exited with 3"),
])
def test_runner_fails_a_wrong_page(page: str, message: str, tmp_path: Path, echo_cli: None) -> None:
    with pytest.raises((AssertionError, ValueError)) as caught:
        runner.run_page(FIXTURES / page, tmp_path)
    assert message in str(caught.value)
    if page == "raises.md":
        import screwkit

        assert isinstance(caught.value, screwkit.ScrewkitError)


def test_runner_leaves_numpy_printing_as_it_found_it(tmp_path: Path) -> None:
    import numpy as np

    page = tmp_path / "page.md"
    code = "import numpy as np\nnp.set_printoptions(precision=2)\nprint(np.pi * np.ones(1))"
    page.write_text(f"```python\n{code}\n```\n\n```text\n[3.14]\n```\n")
    before = np.get_printoptions()
    assert runner.run_page(page, tmp_path) == 1
    assert np.get_printoptions() == before


def test_runner_rejects_an_unclosed_block() -> None:
    with pytest.raises(runner.ExampleError, match="never closed"):
        runner.blocks("# t\n\n```python\nprint(1)\n")


# ---------------------------------------------------------------- pages that cannot go stale


def test_mr_table_names_every_function_of_the_book_library() -> None:
    import modern_robotics

    book = {name for name, f in inspect.getmembers(modern_robotics, inspect.isfunction)
            if f.__module__.startswith("modern_robotics")}
    assert len(book) == 47
    text = (ROOT / "docs" / "coming-from-modern-robotics.md").read_text("utf-8")
    rows = re.findall(r"^\| `(\w+)` \| `mr\.(\w+)` \|", text, flags=re.MULTILINE)
    assert sorted(r[0] for r in rows) == sorted(book)
    assert all(a == b for a, b in rows), "each row's screwkit.mr twin has the book's name"
    from screwkit import mr

    assert all(callable(getattr(mr, name)) for name in book)


def test_site_builds_strict(tmp_path: Path) -> None:
    command = [sys.executable, "-m", "mkdocs", "build", "--strict", "--quiet", "-d", str(tmp_path / "site")]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300, check=False,
                          env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert done.returncode == 0, done.stderr
    pages = list((tmp_path / "site").rglob("index.html"))
    assert len(pages) >= 30
    robot = (tmp_path / "site" / "api" / "screwkit" / "index.html").read_text("utf-8")
    assert "screwkit._core.Robot.fk" in robot or "Robot.fk" in robot
    assert "the end-effector pose T_sb" in robot, "the native docstrings reach the API reference"
    assert "<math" in (tmp_path / "site" / "tutorials" / "ch03-rigid-body-motions" / "index.html").read_text("utf-8")
