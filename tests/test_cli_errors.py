"""The `screwkit` command line on bad input: one line on stderr naming the argument, exit status 2,
no traceback unless --debug (CliRunner in-process, and one subprocess)."""

import subprocess
import sys

import pytest
from screwkit.cli import app
from typer.testing import CliRunner

Q = "0,-1.57,1.57,-1.57,-1.57,0"
BAD_URDF = '<robot name="r"><link name="a"/><joint name="j" type="revolute"><parent link="a"/>'


def fails(*args, code=2, env=None, app_=app):
    result = CliRunner().invoke(app_, [str(a) for a in args], env=env)
    assert result.exit_code == code, (result.exit_code, result.stdout, result.stderr)
    return result


def one_line(result):
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr and "Traceback" not in result.stdout
    return lines[0]


@pytest.mark.parametrize(("args", "words"), [
    (["fk", "--q", "1,2,3"], ["screwkit fk: error:", "--q", "expected 6 joint values", "got 3"]),
    (["fk", "--q", "0,1,x,3,4,5"], ["--q", "'x'", "not a number"]),
    (["fk", "--q", "0,1,nan,3,4,5"], ["--q", "finite"]),
    (["jacobian", "--q", ""], ["--q", "got nothing"]),
    (["dyn", "--dq", "1,2"], ["--dq", "expected 6"]),
    (["dyn", "--gravity", "0,-9.81"], ["--gravity", "expected 3"]),
    (["ik", "--xyz", "3,0,0"], ["--xyz", "out of reach of ur5", "at most"]),
    (["ik", "--xyz", "1.2,0,0.1", "--all"], ["--xyz", "no closed-form solution", "out of reach"]),
    (["ik", "--T", "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0"], ["--T", "expected 16 numbers"]),
    (["ik", "--T", "2,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1"], ["--T", "not a rigid transform"]),
    (["ik"], ["--xyz", "required"]),
    (["ik", "--xyz", "0.4,0.1,0.4", "--T", "1"], ["--T", "not both"]),
    (["ik", "--xyz", "0.4,0.1", "--rpy", "0,0,0"], ["--xyz", "expected 3"]),
    (["ik", "panda", "--xyz", "0.4,0.1,0.4", "--all"], ["--all", "no closed form"]),
    (["info", "nope"], ["ROBOT", "unknown robot 'nope'", "ur5"]),
    (["info", "/no/such/robot.urdf"], ["ROBOT", "no such URDF file", "/no/such/robot.urdf"]),
    (["info", "ur5", "--tip", "tool0"], ["--base/--tip", "built-in"]),
    (["fk", "--link", "elbow"], ["--link", "no link 'elbow'", "wrist_1_link"]),
    (["fk", "--json", "--csv"], ["--json, --csv", "choose one"]),
    (["fk", "--frame", "world"], ["screwkit fk: error:", "--frame", "world"]),
    (["fk", "--bogus"], ["No such option: --bogus", "screwkit fk --help"]),
    (["frobnicate"], ["No such command 'frobnicate'"]),
    (["dof", "--links", "4"], ["Missing option '--joints'"]),
    (["dof", "--links", "4", "--joints", "RRXR"], ["--joints", "X"]),
    (["dof", "--links", "four", "--joints", "RRRR"], ["'--links'", "integer"]),
    (["traj", "--waypoints", "/no/such.csv"], ["--waypoints", "no such file"]),
    (["traj", "planar_2r", "--waypoints", "0,0;1,1"], ["ROBOT", "no effort limit", "--torque-limits"]),
    (["traj", "--waypoints", "0,0,0,0,0,0;1,1,1,1,1,1", "--torque-limits", "0"], ["--torque-limits", "positive"]),
    (["sim"], ["--goal, --reference", "give one"]),
    (["sim", "--goal", Q, "--dt", "0"], ["--dt", "positive"]),
    (["sim", "--goal", Q, "--kp", "1,2"], ["--kp", "1 or 6 gains"]),
    (["sim", "panda", "--goal", "0,0,0,0,0,0,0", "--duration", "1e9"], ["--duration/--dt", "steps"]),
    (["plot", "/no/such.csv"], ["CSV", "no such file"]),
    (["view", "nope"], ["ROBOT", "nope"]),
    (["view", "--capstone", "/no/such.csv"], ["--capstone", "no such file"]),
])
def test_bad_input_is_one_line_naming_the_argument_and_status_2(args, words):
    line = one_line(fails(*args))
    for w in words:
        assert w in line, line


def test_a_urdf_that_does_not_parse(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text(BAD_URDF)
    line = one_line(fails("info", bad))
    assert line.startswith("screwkit info: error: ROBOT: ") and str(bad) in line and "XML" in line


def test_files_with_the_wrong_rows(tmp_path):
    wp = tmp_path / "wp.csv"
    wp.write_text("0,1,2\n3,4,5\n")
    assert "expected rows of 6 values, got 3" in one_line(fails("traj", "--waypoints", wp))
    wp.write_text("0,0,0,0,0,0\n")
    assert "give at least 2" in one_line(fails("traj", "--waypoints", wp))
    assert "waypoint 2" in one_line(fails("traj", "--waypoints", "0,0,0,0,0,0;1,2"))
    wp.write_text("0,0,0,0,0,0\n1,a,0,0,0,0\n")
    assert "row 2" in one_line(fails("traj", "--waypoints", wp))
    cap = tmp_path / "cap.csv"
    cap.write_text("1,2,3\n")
    assert "rows of 13" in one_line(fails("view", "--capstone", cap))
    assert "no header line" in one_line(fails("sim", "--reference", cap))
    assert "cannot tell what" in one_line(fails("plot", cap))


def test_debug_shows_the_traceback_then_the_line():
    for args in (["--debug", "info", "nope"], ["info", "nope", "--debug"]):
        result = fails(*args)
        assert "Traceback" in result.stderr and "CliError" in result.stderr
        assert result.stderr.strip().splitlines()[-1].startswith("screwkit info: error: ROBOT: unknown robot")
    assert "Traceback" in fails("info", "nope", env={"SCREWKIT_DEBUG": "1"}).stderr


def test_a_bug_is_still_one_line_and_status_1(monkeypatch):
    import screwkit.robots

    def broken(name):
        raise RuntimeError("boom")

    monkeypatch.setattr(screwkit.robots, "load", broken)
    line = one_line(fails("fk", code=1))
    assert "internal error: RuntimeError: boom" in line and "--debug" in line


def test_no_command_prints_the_help():
    result = CliRunner().invoke(app, [])
    assert result.exit_code == 0 and "Usage: screwkit" in result.stdout and "Kinematics" in result.stdout


def test_as_a_subprocess_too():
    out = subprocess.run([sys.executable, "-m", "screwkit", "fk", "--q", "1,2"], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr == "screwkit fk: error: --q: expected 6 joint values (one per joint of ur5), got 2\n"


SUB_APP = """
import typer
from screwkit.cli._args import CliError
app = typer.Typer(help="a group of commands")


@app.command()
def reach(n: int = 3) -> None:
    \"\"\"A command of the group.\"\"\"
    if n < 0:
        raise CliError(f"--n: must be at least 0, got {n}")
    print(f"reach {n}")
"""


def test_a_sub_app_is_one_entry_and_shares_the_error_policy(tmp_path, monkeypatch):
    import typer
    from screwkit.cli._app import _Group, add_sub_apps

    (tmp_path / "fake_study_cli.py").write_text(SUB_APP)
    monkeypatch.syspath_prepend(str(tmp_path))
    root = typer.Typer(cls=_Group, add_completion=False)

    @root.command()
    def other() -> None:
        pass

    add_sub_apps(root, [("study", "fake_study_cli", "Studies")])
    assert CliRunner().invoke(root, ["study", "reach", "--n", "2"]).stdout == "reach 2\n"
    assert "Studies" in CliRunner().invoke(root, ["--help"]).stdout
    line = one_line(fails("study", "reach", "--n", "-1", app_=root))
    assert line == "screwkit study reach: error: --n: must be at least 0, got -1"
