"""The `screwkit` command line: every command's numbers equal the Python API's.

Most run in-process through Typer's CliRunner; a few run `python -m screwkit` and the installed
console script as subprocesses, as a user does. The failure modes are in test_cli_errors.py.
"""

import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import screwkit
import typer.main
from helpers import urdf_path
from screwkit import control, mechanisms, robots, trajectory
from screwkit.cli import app
from typer.testing import CliRunner

Q = "0,-1.57,1.57,-1.57,-1.57,0"
QV = np.array([0.0, -1.57, 1.57, -1.57, -1.57, 0.0])
UR5 = robots.load("ur5")
COMMANDS = ["robots", "info", "dof", "fk", "jacobian", "ik", "dyn", "sim", "traj", "plot", "demo", "capstone", "view",
            "study"]


def run(*args, code=0):
    result = CliRunner().invoke(app, [str(a) for a in args])
    assert result.exit_code == code, (result.exit_code, result.stdout, result.stderr)
    return result


def run_json(*args, code=0):
    result = run(*args, "--json", code=code)
    lines = result.stdout.strip().splitlines()
    assert len(lines) == 1  # one JSON object
    return json.loads(lines[0])


def test_every_command_is_registered_and_has_help():
    assert list(typer.main.get_command(app).commands) == COMMANDS
    top = run("--help").stdout
    for name in COMMANDS:
        assert name in top
        assert "Usage: screwkit " + name in " ".join(run(name, "--help").stdout.split())


def test_robots_lists_the_builtins_and_the_example_urdfs():
    data = run_json("robots")
    assert [r["name"] for r in data["builtin"]] == robots.names()
    assert [r["dof"] for r in data["builtin"]] == [robots.load(n).dof for n in robots.names()]
    found = {e["name"]: Path(e["path"]) for e in data["examples"]}
    assert found["ur5_robot"] == Path(urdf_path("ur_description/urdf/ur5_robot.urdf"))
    assert len(found) > 50 and all(p.is_file() and p.suffix == ".urdf" for p in found.values())
    table = run("robots", "--builtin").stdout
    assert "ur5" in table and "panda" in table and "example-robot-data" not in table
    full = run("robots").stdout  # every name whole, files relative to the folder named once
    assert all(f" {name} " in full for name in found) and " ur_description/urdf/ur5_robot.urdf" in full


def test_info_matches_the_model():
    data = run_json("info")  # ROBOT left out: the UR5
    assert data["name"] == "ur5" and data["dof"] == 6
    assert np.array_equal(data["home"], UR5.home)
    assert np.array_equal(data["screws_space"], UR5.screws_space)
    assert np.array_equal(data["screws_body"], UR5.screws_body)
    assert data["masses"] == [3.7, 8.393, 2.275, 1.219, 1.219, 0.1879]
    assert np.array_equal([j["effort_limit"] for j in data["joints"]], UR5.effort_limits)
    assert np.array_equal([j["upper"] for j in data["joints"]], UR5.upper)
    assert [j["name"] for j in data["joints"]] == UR5.joint_names
    table = run("info", "ur5").stdout
    assert "shoulder_pan_joint" in table and "150.0000" in table and "Body screw axes" in table


def test_info_reads_a_urdf_with_base_and_tip():
    path = urdf_path("ur_description/urdf/ur5_robot.urdf")
    expected = screwkit.Robot.from_urdf(path, base="base_link", tip="wrist_3_link")
    data = run_json("info", path, "--base", "base_link", "--tip", "wrist_3_link")
    assert data["dof"] == 6 and np.array_equal(data["home"], expected.home)
    assert np.array_equal(data["screws_space"], expected.screws_space)
    assert data["masses"] == [float(g[3, 3]) for g in expected.inertias]
    # by its example-robot-data name
    header, *rows = run("info", "ur5_robot", "--tip", "tool0", "--csv").stdout.strip().splitlines()
    assert header.startswith("joint,name,type,lower,upper") and len(rows) == 6


@pytest.mark.parametrize("q_arg", [["--q", "-1,0.5,0.3,-0.2,1,2"], ["--q=-1,0.5,0.3,-0.2,1,2"]])
def test_fk_takes_negative_numbers_either_way(q_arg):
    data = run_json("fk", "ur5", *q_arg)
    assert np.array_equal(data["T"], UR5.fk([-1, 0.5, 0.3, -0.2, 1, 2]))


def test_fk_frames_links_and_csv():
    data = run_json("fk", "--q", Q)
    assert np.array_equal(data["T"], UR5.fk(QV)) and data["link"] == "tool0"
    assert np.array_equal(data["rpy"], screwkit.so3.to_rpy(UR5.fk(QV)[:3, :3]))
    assert np.array_equal(run_json("fk", "--q", Q, "--frame", "body")["T"], UR5.fk(QV, "body"))
    link = run_json("fk", "--q", Q, "--link", "wrist_1_link")
    assert np.array_equal(link["T"], UR5.link_poses(QV)[UR5.link_names.index("wrist_1_link")])
    rows = np.loadtxt(run("fk", "--q", Q, "--csv").stdout.splitlines(), delimiter=",")
    assert np.array_equal(rows, UR5.fk(QV))
    assert "0.4872" in run("fk", "--q", Q).stdout  # the table: x of the tool, 4 decimals


def test_jacobian_space_and_body():
    for frame in ("space", "body"):
        data = run_json("jacobian", "ur5", "--q", Q, "--frame", frame)
        assert np.array_equal(data["J"], UR5.jacobian(QV, frame))
        assert data["singular"] is False and data["rank"] == 6
    singular = run_json("jacobian", "--q", "0,-1.57,1.57,-1.57,0,0")  # θ5 = 0: the wrist singularity
    assert singular["singular"] is True


def test_ik_numerical_from_xyz_rpy_and_from_t():
    T = UR5.fk([0.3, -1.2, 1.5, -0.5, 1.1, 0.2])
    xyz = ",".join(repr(float(x)) for x in T[:3, 3])
    rpy = ",".join(repr(float(x)) for x in screwkit.so3.to_rpy(T[:3, :3]))
    T_rpy = screwkit.se3.from_rp(screwkit.so3.from_rpy(screwkit.so3.to_rpy(T[:3, :3])), T[:3, 3])
    data = run_json("ik", "--xyz", xyz, "--rpy", rpy)
    expected = UR5.ik(T_rpy)
    assert data["converged"] is True and np.array_equal(data["q"], expected.q)
    assert data["iterations"] == expected.iterations and data["error_v"] == expected.error_v
    assert np.allclose(UR5.fk(data["q"]), T, atol=1e-6)
    by_t = run_json("ik", "--T", ",".join(repr(float(x)) for x in T.ravel()), "--q0", "0.3,-1.2,1.5,-0.5,1.1,0.2")
    assert np.array_equal(by_t["q"], UR5.ik(T, [0.3, -1.2, 1.5, -0.5, 1.1, 0.2]).q)


def test_ik_all_gives_the_closed_form_set():
    T = UR5.fk([0.3, -1.2, 1.5, -0.5, 1.1, 0.2])
    data = run_json("ik", "--T", ",".join(repr(float(x)) for x in T.ravel()), "--all")
    assert np.array_equal(data["solutions"], UR5.ik_all(T)) and len(data["solutions"]) == 8
    assert max(data["fk_errors"]) < 1e-9
    table = run("ik", "--T", ",".join(repr(float(x)) for x in T.ravel()), "--all").stdout
    assert "8 closed-form solutions" in table and "< 1e-09" in table


def test_ik_that_does_not_converge_exits_1_with_its_best_guess():
    # 1.2 m from the base: inside the triangle-inequality bound (1.35 m), beyond the arm's real reach.
    result = run("ik", "--xyz", "1.2,0,0.1", "--json", code=1)
    data = json.loads(result.stdout)
    T = np.eye(4)
    T[:3, 3] = [1.2, 0.0, 0.1]
    expected = UR5.ik(T)
    assert data["converged"] is False and np.array_equal(data["q"], expected.q)
    assert data["error_v"] == expected.error_v > 0.1 and data["attempts"] == expected.attempts
    assert result.stderr.count("\n") == 1 and "did not converge" in result.stderr and "‖v_b‖" in result.stderr
    assert "NOT CONVERGED" in run("ik", "--xyz", "1.2,0,0.1", code=1).stdout


def test_dyn_matches_the_library():
    dq, ddq = "0.1,0.2,0.3,-0.1,0,0.5", "1,0,0,0,-1,0"
    dqv, ddqv = np.array([0.1, 0.2, 0.3, -0.1, 0, 0.5]), np.array([1.0, 0, 0, 0, -1, 0])
    data = run_json("dyn", "--q", Q, "--dq", dq, "--ddq", ddq)
    assert np.array_equal(data["tau"], UR5.inverse_dynamics(QV, dqv, ddqv))
    assert np.array_equal(data["M"], UR5.mass_matrix(QV))
    assert np.array_equal(data["c"], UR5.velocity_forces(QV, dqv))
    assert np.array_equal(data["g"], UR5.gravity_forces(QV))
    moon = run_json("dyn", "--q", Q, "--gravity", "0,0,-1.62")
    assert np.array_equal(moon["g"], UR5.gravity_forces(QV, gravity=[0, 0, -1.62]))
    rows = run("dyn", "--q", Q, "--csv").stdout.strip().splitlines()
    assert rows[0] == "quantity,j1,j2,j3,j4,j5,j6" and rows[1].startswith("tau,") and len(rows) == 1 + 3 + 6


@pytest.fixture(scope="module")
def waypoints(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli")
    path = folder / "waypoints.csv"
    path.write_text("# q1..q6\n0,-1.57,1.57,-1.57,-1.57,0\n1.2,-1.0,1.9,-2.0,-1.2,0.8\n")
    return path


def test_traj_is_the_time_optimal_motion(waypoints, tmp_path):
    out = tmp_path / "traj.csv"
    data = run_json("traj", "--waypoints", waypoints, "--out", out)
    qs = np.array([[0, -1.57, 1.57, -1.57, -1.57, 0], [1.2, -1.0, 1.9, -2.0, -1.2, 0.8]])
    best = trajectory.time_optimal(UR5, trajectory.joint_line(qs[0], qs[1]), -UR5.effort_limits, UR5.effort_limits,
                                   dq_max=UR5.velocity_limits)
    assert data["duration"] == best.duration and data["samples"] == len(best.t) == 1001
    assert np.isclose(max(data["peak_tau_ratio"]), 1.0)  # time-optimal: some joint at its limit
    header = out.read_text().splitlines()[0].split(",")
    rows = np.loadtxt(out, delimiter=",", skiprows=1)
    assert header[:5] == ["t", "s", "s_dot", "s_ddot", "s_dot_limit"] and rows.shape == (1001, 5 + 4 * 6)
    assert np.array_equal(rows[:, 0], best.t) and np.array_equal(rows[:, header.index("tau2")], best.tau[:, 1])
    stdout_csv = run("traj", "--waypoints", waypoints, "--csv").stdout
    assert stdout_csv == out.read_text()
    inline = run("traj", "--waypoints", "0,-1.57,1.57,-1.57,-1.57,0; 1.2,-1.0,1.9,-2.0,-1.2,0.8", "--csv").stdout
    assert inline == stdout_csv
    arm = robots.load("planar_2r")  # no effort limits of its own
    best_2r = trajectory.time_optimal(arm, trajectory.joint_line([0, 0], [1, 1]), -np.array([20.0, 10.0]),
                                      np.array([20.0, 10.0]))
    assert run_json("traj", "planar_2r", "--waypoints", "0,0;1,1", "--torque-limits", "20,10")["duration"] == \
        best_2r.duration
    slower = run_json("traj", "--waypoints", waypoints, "--torque-scale", "0.5")
    assert slower["duration"] > data["duration"]


def test_sim_regulates_to_a_set_point_as_the_library_does():
    goal = np.array([0.5, -1.0, 1.0, 0.0, 0.0, 0.0])
    data = run_json("sim", "--goal", "0.5,-1,1,0,0,0", "--duration", "0.5")
    steps = 500
    ct = control.ComputedTorque(kp=1200.0, ki=8000.0, kd=60.0, q_d=np.tile(goal, (steps + 1, 1)),
                                dq_d=np.zeros((steps + 1, 6)), ddq_d=np.zeros((steps + 1, 6)), model=UR5)
    run_ = control.simulate(UR5, np.zeros(6), np.zeros(6), ct, 1e-3, steps)
    assert data["steps"] == steps and np.array_equal(data["q_final"], run_.q[-1])
    assert data["error_final"] < 1e-2
    pid = run_json("sim", "--goal", "0.5,-1,1,0,0,0", "--controller", "pid", "--kp", "80", "--kd", "10,10,10,2,2,1")
    assert pid["controller"] == "pid" and pid["steps"] == 1000


def test_sim_tracks_a_traj_csv_and_plot_draws_both(waypoints, tmp_path):
    traj_csv, sim_csv = tmp_path / "traj.csv", tmp_path / "sim.csv"
    run("traj", "--waypoints", waypoints, "--out", traj_csv)
    data = run_json("sim", "--reference", traj_csv, "--model-error", "0.1", "--out", sim_csv)
    assert max(data["max_error"]) < 0.02 and data["error_final"] < 0.01
    header = sim_csv.read_text().splitlines()[0].split(",")
    assert header[:2] == ["t", "q1"] and "qd6" in header and "tau1" in header
    for csv, kind in [(traj_csv, "trajectory"), (sim_csv, "trajectory")]:
        assert run_json("plot", csv)["kind"] == kind
        assert csv.with_suffix(".png").stat().st_size > 10_000
    for csv, kind in [(traj_csv, "phase"), (sim_csv, "tracking")]:
        png = tmp_path / f"{kind}.png"
        assert run_json("plot", csv, "--kind", kind, "--out", png, "--robot", "ur5")["out"] == str(png)
        assert png.stat().st_size > 10_000


def test_dof_is_grueblers_count():
    assert run_json("dof", "--links", "4", "--joints", "RRRR")["dof"] == 1
    stewart = run_json("dof", "--links", "14", "--joints", "UPS" * 6, "--spatial")
    assert stewart["dof"] == mechanisms.dof(14, "UPS" * 6, space="spatial").dof == 6
    assert run_json("dof", "--links", "4", "--joints", "1,1,1,1")["dof"] == 1
    assert "3(4 − 1 − 4) + 4 = 1" in run("dof", "--links", "4", "--joints", "RRRR").stdout
    assert run("dof", "--links", "4", "--joints", "RRRR", "--csv").stdout.splitlines()[0] == \
        "dof,m,links,joints,freedoms,space"


def test_capstone_writes_the_csv_and_plot_draws_it(tmp_path):
    out, err = tmp_path / "youbot.csv", tmp_path / "xerr.csv"
    data = run_json("capstone", out, "--errors", err)
    rows = np.loadtxt(out, delimiter=",")
    assert data["configurations"] == len(rows) and rows.shape[1] == 13
    assert np.isclose(data["x_err_last"], np.linalg.norm(np.loadtxt(err, delimiter=",")[-1]), atol=1e-5)
    assert run_json("plot", out)["kind"] == "base"
    assert run_json("plot", err)["kind"] == "error"


def docs_examples():
    """The ```console examples of docs/cli.md: (command line, expected output) in order."""
    text = (Path(__file__).resolve().parents[1] / "docs" / "cli.md").read_text()
    examples = []
    for block in re.findall(r"```console\n(.*?)```", text, flags=re.S):
        for chunk in re.split(r"^\$ ", block, flags=re.M)[1:]:
            command, _, output = chunk.partition("\n")
            examples.append((command, output))
    return examples


def test_the_docs_examples_print_what_the_docs_say(tmp_path, monkeypatch):
    # In-process, in one scratch folder, in order (a later example reads what an earlier one wrote).
    monkeypatch.chdir(tmp_path)
    examples = docs_examples()
    assert len(examples) >= 25
    commands = {shlex.split(c)[1] for c, _ in examples}
    # demo and study print timings, view serves until stopped (test_studies_cli.py runs study)
    assert commands >= set(COMMANDS) - {"demo", "view", "study"}
    for command, expected in examples:
        argv = shlex.split(command)
        assert argv[0] == "screwkit"
        result = CliRunner().invoke(app, argv[1:])
        assert result.exit_code == 0 and result.output == expected, command


# --- as a user runs it: subprocesses (each ~0.5 s), a representative handful -----------------------


def spawn(*args, exe=(sys.executable, "-m", "screwkit")):
    return subprocess.run([*exe, *map(str, args)], capture_output=True, text=True, timeout=120)


def test_python_m_screwkit_fk_json():
    out = spawn("fk", "--q=-1,0.5,0.3,-0.2,1,2", "--json")
    assert out.returncode == 0, out.stderr
    assert np.array_equal(json.loads(out.stdout)["T"], UR5.fk([-1, 0.5, 0.3, -0.2, 1, 2]))


def test_python_m_screwkit_help_lists_every_command():
    out = spawn("--help")
    assert out.returncode == 0 and all(name in out.stdout for name in COMMANDS)


def test_console_script_runs_the_same_app():
    script = Path(sys.executable).parent / "screwkit"
    assert script.is_file(), f"the console script is not installed ({script}): make build / pip install ."
    out = spawn("ik", "--xyz", "1.2,0,0.1", exe=(str(script),))
    assert out.returncode == 1 and "NOT CONVERGED" in out.stdout and "did not converge" in out.stderr
    entry = [e for e in __import__("importlib.metadata").metadata.entry_points(group="console_scripts")
             if e.name == "screwkit"]
    assert [e.value for e in entry] == ["screwkit.__main__:main"]
