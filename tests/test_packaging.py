"""The package as users meet it: the README's examples run, and importing stays cheap."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
IMPORT_BUDGET_US = 30_000  # import screwkit may cost at most 30 ms more than import numpy
DOC_IMAGES = ROOT / "docs" / "images"


def readme_blocks(lang):
    text = (ROOT / "README.md").read_text()
    return re.findall(rf"```{lang}\n(.*?)```", text, flags=re.S)


def test_readme_python_examples_run():
    blocks = readme_blocks("python")
    assert len(blocks) >= 2
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})  # noqa: S102 - the README is ours


def test_readme_rust_example_is_a_doctest():
    # lib.rs includes the README, so `cargo test --doc` runs its rust blocks.
    assert readme_blocks("rust")
    assert 'include_str!("../../../README.md")' in (ROOT / "crates/screwkit/src/lib.rs").read_text()


def import_time_us(stmt):
    out = subprocess.run([sys.executable, "-X", "importtime", "-c", stmt], capture_output=True, text=True, check=True)
    times = {}
    for line in out.stderr.splitlines():
        m = re.match(r"import time:\s+(\d+) \|\s+(\d+) \| (\s*)(\S+)", line)
        if m:
            times[m.group(4)] = int(m.group(2))
    return times, out.stderr


def test_import_costs_little_beyond_numpy():
    # -X importtime reports each module's cumulative time; with numpy already loaded, screwkit's
    # figure is what it adds. Best of three runs, against noise from the other core.
    costs = []
    for _ in range(3):
        times, _ = import_time_us("import numpy; import screwkit")
        costs.append(times["screwkit"])
    assert min(costs) < IMPORT_BUDGET_US, costs


def test_import_loads_neither_plotting_nor_the_mr_layer():
    code = ("import sys, screwkit; print(sorted(m for m in sys.modules if m.startswith(('matplotlib', 'screwkit.mr', "
            "'screwkit.cli', 'typer', 'rich', 'click', 'dask', 'distributed'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_cli_demo_runs_and_writes_its_figures_into_the_docs():
    # The demo's figures in docs/images are the ones this run writes.
    out = subprocess.run([sys.executable, "-m", "screwkit", "demo", "--figures", str(DOC_IMAGES)], capture_output=True,
                         text=True, check=True, timeout=120)
    assert "exp([S]θ)" in out.stdout and "round trip" in out.stdout
    assert f"in {DOC_IMAGES}/" in out.stdout and "screwkit view" in out.stdout
    for name in ("trajectory", "phase_plane", "tracking_error", "ilqr_swing_up", "ellipsoids", "base_path",
                 "capstone_error"):
        assert (DOC_IMAGES / f"{name}.png").stat().st_size > 10_000


def test_cli_view_plays_the_capstone_csv_and_exits(tmp_path):
    csv = tmp_path / "youbot.csv"
    subprocess.run([sys.executable, "-m", "screwkit", "capstone", str(csv)], capture_output=True, check=True)
    out = subprocess.run([sys.executable, "-m", "screwkit", "view", "--capstone", str(csv), "--once", "--speed", "500"],
                         capture_output=True, text=True, check=True, timeout=60)
    assert "screwkit viewer at http://127.0.0.1:" in out.stdout
    bad = tmp_path / "bad.csv"
    bad.write_text("1,2,3\n")
    fail = subprocess.run([sys.executable, "-m", "screwkit", "view", "--capstone", str(bad), "--once"],
                          capture_output=True, text=True, timeout=60)
    assert fail.returncode != 0 and "rows of 13" in fail.stderr
