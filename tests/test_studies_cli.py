"""`screwkit study reach` and `screwkit study ik` through Typer's test runner, against the app in
screwkit/studies/_cli.py (the `screwkit` command mounts it as its `study` group). The run on a
cluster (`--scheduler`) is in test_studies_cluster.py."""

from __future__ import annotations

import json

import numpy as np
import pytest
from screwkit import robots, studies
from screwkit.studies import IkDataset, ReachabilityMap
from screwkit.studies._cli import app
from typer.testing import CliRunner


@pytest.fixture
def runner():
    return CliRunner()


def test_reach_writes_the_map_and_a_json_summary(runner, tmp_path):
    out = tmp_path / "reach.npz"
    res = runner.invoke(app, ["reach", "ur5", "--voxel", "0.3", "--orientations", "6", "--out", str(out), "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    m = ReachabilityMap.load(out)
    assert m == studies.reachability(robots.load("ur5"), voxel=0.3, orientations=6)
    assert summary["voxels"] == len(m) and summary["reachable_voxels"] == int(m.reachable.sum())
    assert summary["method"] == "closed-form" and summary["where"] == "this machine"
    assert summary["ik_targets"] == 6 * len(m) and summary["ik_targets_per_second"] > 0


def test_ik_writes_the_data_set_and_a_table(runner, tmp_path):
    out = tmp_path / "ik.npz"
    res = runner.invoke(app, ["ik", "ur5", "-n", "40", "--seed", "3", "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "samples" in res.stdout and "converged" in res.stdout and "this machine" in res.stdout
    data = IkDataset.load(out)
    assert data == studies.ik_dataset(robots.load("ur5"), 40, seed=3)
    np.testing.assert_allclose(robots.load("ur5").fk(data.q_sampled), data.T)


def test_help_describes_the_commands(runner):
    res = runner.invoke(app, ["--help"])
    assert res.exit_code == 0 and "reach" in res.stdout and "ik" in res.stdout
    res = runner.invoke(app, ["reach", "--help"])
    assert res.exit_code == 0 and "--voxel" in res.stdout and "--scheduler" in res.stdout


@pytest.mark.parametrize(("args", "message"), [
    (["reach", "ur5", "--voxel", "0"], "voxel: expected a positive"),
    (["reach", "ur5", "--voxel", "nan"], "voxel: expected a positive"),
    (["reach", "nosuch"], "neither a built-in robot"),
    (["ik", "ur5", "-n", "0"], "n: expected a whole number"),
    (["ik", "ur5", "-n", "5", "--out", "/no/such/dir/ik.npz"], "--out: cannot write"),
])
def test_bad_input_is_one_line_and_exit_2(runner, tmp_path, args, message):
    res = runner.invoke(app, args + ([] if "--out" in args else ["--out", str(tmp_path / "x.npz")]))
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("screwkit study: error: ") and message in lines[0], res.stderr
    assert "Traceback" not in res.output


def test_the_screwkit_command_mounts_the_study_group(runner, tmp_path):
    from screwkit.cli import app as screwkit_app

    res = runner.invoke(screwkit_app, ["study", "--help"])
    assert res.exit_code == 0 and "reach" in res.stdout and "ik" in res.stdout
    out = tmp_path / "reach.npz"
    res = runner.invoke(screwkit_app, ["study", "reach", "ur5", "--voxel", "0.4", "--orientations", "4",
                                       "--out", str(out), "--json"])
    assert res.exit_code == 0, res.output
    assert ReachabilityMap.load(out) == studies.reachability(robots.load("ur5"), voxel=0.4, orientations=4)
    bad = runner.invoke(screwkit_app, ["study", "reach", "ur5", "--voxel", "0", "--out", str(out)])
    assert bad.exit_code == 2 and "voxel" in bad.output and "Traceback" not in bad.output
