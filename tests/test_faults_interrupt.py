"""Ctrl-C during long native work: SIGINT stops a long batch (IK over millions of targets,
mass matrices of 5e6 states, so3.exp over 2e7 rotations, a paired per-item map), the copy of a
large input into Rust, a long simulation (screwkit's, and the book's SimulateControl and
ForwardDynamicsTrajectory), a time-optimal scaling, a trajectory optimisation (iLQR) or a
reachability study within 0.2 s with KeyboardInterrupt, no Rust thread left running, and the
process usable afterwards.

Each case runs in a child process that prints "started", then starts the long call; the test
sends SIGINT half a second later (or, for the cases whose speed swings with the machine, when
the child says, from a tenth of the work timed first), and the child prints how long after the
signal the KeyboardInterrupt arrived, how much CPU the process burned over 0.3 s starting 0.2 s
after it (≈ 0: the rayon threads stopped; the 0.2 s let a thread of its own free the interrupted
batch's buffers), and the result of a call made afterwards."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest

CHILD = r"""
import json, sys, time, resource
import numpy as np
import screwkit
from screwkit import control, inertia, robots, so3, trajectory

r = robots.load("ur5")
rng = np.random.default_rng(0)
case = sys.argv[1]
if case == "ik":
    T = r.fk(rng.uniform(-1, 1, (1000, 6)))
    T = np.tile(T, (2000, 1, 1))  # 2e6 targets: tens of seconds on 2 cores
    call = lambda: r.ik(T)
elif case == "so3":
    W = rng.uniform(-1, 1, (20_000_000, 3))  # a per-item map: about 2 s
    call = lambda: so3.exp(W)
elif case == "ilqr":
    # 1,500 steps: about 40 ms an iteration, and Ctrl-C is looked for between them
    call = lambda: control.ilqr(r, np.zeros(6), np.zeros(6), np.full(6, 0.5), 1500, 1e-3, max_iterations=100_000,
                                tolerance=0.0)
elif case == "study":
    from screwkit import studies
    # about 5e5 voxels of 2 cm times 64 orientations: minutes of closed-form IK, here
    call = lambda: studies.reachability(r, voxel=0.02, progress=False)
elif case == "simulate":
    pid = control.PID(kp=50.0, ki=1.0, kd=10.0, q_d=np.full(6, 0.2), model=r)
    call = lambda: control.simulate(r, np.zeros(6), np.zeros(6), pid, 1e-4, 5_000_000)
elif case == "copy":
    # The copy of a large input into Rust, with the GIL held: 2e7 rows (960 MB) of q and as many
    # of dq for kinetic energies (a small result). A tenth of q's copy, timed here through a call
    # that copies and then refuses the shape (7 columns), says when the copy of q surely runs:
    # four times that (q's copy takes about 8.6 times it, dq's as much after).
    X = rng.uniform(-1, 1, (20_000_000, 6))
    bad = np.ones((2_000_000, 7))
    call = lambda: r.kinetic_energy(X, X)
    t0 = time.time()
    try:
        r.fk(bad)
    except screwkit.ShapeError:
        pass
    print("started", 4.0 * (time.time() - t0), flush=True)
    case = "calibrated"
elif case in ("paired", "time_optimal", "mr_simulate", "mr_fdt"):
    # Each is timed on a tenth of its work first; the signal goes at five tenths.
    if case == "paired":  # the paired per-item map of inertia.transform, one G and 4e6 transforms
        Ts = r.fk(rng.uniform(-1, 1, (4_000_000, 6)))
        G = np.diag([0.1, 0.2, 0.3, 2.0, 2.0, 2.0])
        tenth = lambda: inertia.transform(G, Ts[:400_000])
        call = lambda: inertia.transform(G, Ts)
    elif case == "time_optimal":  # one scaling on 10**6 samples (the core's passes, several seconds)
        path = trajectory.joint_line([0.0, -1.0, 1.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.5, 0.5, 0.5, 0.5])
        tenth = lambda: trajectory.time_optimal(r, path, grid=100_000, progress=False)
        call = lambda: trajectory.time_optimal(r, path, grid=1_000_000, progress=False)
    else:  # the book's SimulateControl and ForwardDynamicsTrajectory on its 3-link arm, 3e5 rows
        from screwkit import mr
        lists = mr._three_link()
        g = [0.0, 0.0, -9.8]
        if case == "mr_simulate":
            def run(rows):
                ref = np.tile([0.1, 0.2, 0.3], (rows, 1))
                return mr.SimulateControl(np.zeros(3), np.zeros(3), g, 0, *lists, ref, 0 * ref, 0 * ref, g,
                                          *lists[:2], 20, 10, 18, 0.001, 10)
        else:
            def run(rows):
                taus = np.tile([1.0, 0.5, 0.2], (rows, 1))
                return mr.ForwardDynamicsTrajectory(np.zeros(3), np.zeros(3), taus, g, 0, *lists, 0.001, 20)
        run(1_000)  # builds the robot from the lists once (mr keeps it)
        tenth = lambda: run(30_000)
        call = lambda: run(300_000)
    t0 = time.time()
    tenth()
    print("started", 5.0 * (time.time() - t0), flush=True)
    case = "calibrated"
else:
    X = rng.uniform(-1, 1, (5_000_000, 6))
    call = lambda: r.mass_matrix(X)
    # The input's copy (not interruptible: page faults, mostly) comes first, then the batch,
    # whose 1.4 GB of mass matrices are written chunk by chunk; both swing with the machine. A
    # tenth of the call, timed here, says when it is surely in the batch: seven times that (the
    # whole call measured 18 times it, its copy 3 times).
    t0 = time.time()
    r.mass_matrix(X[:500_000])
    print("started", 7.0 * (time.time() - t0), flush=True)
    case = "calibrated"
if case != "calibrated":
    print("started", flush=True)
began = time.time()
try:
    call()
    print(json.dumps({"finished": True}), flush=True)
    sys.exit(0)
except KeyboardInterrupt:
    caught = time.time()
time.sleep(0.2)  # the interrupted batch's buffers are freed on a thread of their own meanwhile
cpu0 = sum(resource.getrusage(resource.RUSAGE_SELF)[:2])
time.sleep(0.3)
cpu = sum(resource.getrusage(resource.RUSAGE_SELF)[:2]) - cpu0
q = np.full(6, 0.3)
after = bool(np.allclose(r.ik(r.fk(q)).q, q, atol=1e-6))
after = after and r.forward_dynamics(np.tile(q, (100_000, 1)), q, q).shape == (100_000, 6)
after = after and r.forward_dynamics(np.tile(q, (100_000, 1)), q, q).shape == (100_000, 6)
print(json.dumps({"caught": caught, "ran": caught - began, "cpu_after": cpu, "usable": after}), flush=True)
"""


# The cases without a wait time themselves: their wait is the child's (see CHILD).
@pytest.mark.parametrize(
    ("case", "wait"),
    [("ik", 0.5), ("simulate", 0.5), ("dyn", None), ("so3", 0.5), ("ilqr", 0.5), ("study", 0.5), ("copy", None),
     ("paired", None), ("time_optimal", None), ("mr_simulate", None), ("mr_fdt", None)],
)
def test_ctrl_c_stops_long_work_within_0_2_s(case: str, wait: float | None) -> None:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.Popen([sys.executable, "-c", CHILD, case], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env)
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline().split()
        assert line[0] == "started"
        time.sleep(float(line[1]) if len(line) > 1 else wait)
        sent = time.time()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    report = json.loads(out.strip().splitlines()[-1])
    assert "finished" not in report, f"{case}: the long call ended before the signal"
    latency = report["caught"] - sent
    print(f"{case}: KeyboardInterrupt {latency * 1e3:.1f} ms after SIGINT, {report['ran']:.2f} s into the call, "
          f"CPU over 0.3 s after it {report['cpu_after'] * 1e3:.1f} ms")
    assert 0.0 <= latency < 0.2, f"{case}: {latency:.3f} s from SIGINT to KeyboardInterrupt"
    assert report["cpu_after"] < 0.05, f"{case}: threads still running after the interrupt"
    assert report["usable"]


# What the chunking must not change: the answers. Each is compared with the same work done in
# pieces too small to be chunked (or, for Robot.simulate, with the Euler loop written out).


def test_inputs_copied_in_slices_are_the_same_values() -> None:
    import numpy as np
    import screwkit
    from screwkit import robots

    r = robots.load("ur5")
    rng = np.random.default_rng(5)
    x = rng.uniform(-1, 1, (1_500_000, 6))  # 72 MB: copied in 32 MB slices
    dx = x[::-1].copy()
    pieces = np.concatenate([r.kinetic_energy(x[k : k + 10**5], dx[k : k + 10**5]) for k in range(0, len(x), 10**5)])
    # C order, Fortran order, a strided view, a broadcast view of one row
    for view in (x, np.asfortranarray(x), np.repeat(x, 2, axis=0)[::2]):
        assert np.array_equal(r.kinetic_energy(view, dx), pieces)
    row = np.broadcast_to(x[7], x.shape)
    assert np.array_equal(r.kinetic_energy(row, dx), r.kinetic_energy(x[7], dx))
    as_float32 = x.astype(np.float32)  # cast by numpy one slice at a time
    assert np.array_equal(r.kinetic_energy(as_float32, x), r.kinetic_energy(as_float32.astype(np.float64), x))
    with pytest.raises(screwkit.ScrewkitError, match="q: expected an array of real numbers"):
        r.kinetic_energy(np.full((3_000_000, 6), "a"), x)


def test_paired_maps_in_chunks_give_the_same_answers_and_errors() -> None:
    import numpy as np
    import screwkit
    from screwkit import inertia, robots

    rng = np.random.default_rng(6)
    T = robots.load("ur5").fk(rng.uniform(-1, 1, (200_000, 6)))
    G = np.diag([0.1, 0.2, 0.3, 2.0, 2.0, 2.0])
    Gs = inertia.transform(G, T[::-1])
    V = rng.uniform(-1, 1, (200_000, 6))
    for f, args in [(inertia.transform, (G, T)), (inertia.kinetic_energy, (Gs, V)), (inertia.body_wrench, (G, V, V))]:
        pieces = np.concatenate(
            [f(*(a[k : k + 1000] if a.shape[0] == 200_000 else a for a in args)) for k in range(0, 200_000, 1000)]
        )
        assert np.array_equal(f(*args), pieces)
    bad = V.copy()
    bad[150_000, 2] = np.nan  # flat index 900,002 of the whole array, in a later chunk
    with pytest.raises(screwkit.NonFiniteError, match="V: value NaN at flat index 900002 "):
        inertia.kinetic_energy(Gs, bad)


def test_robot_simulate_in_chunks_is_the_euler_loop() -> None:
    import numpy as np
    from screwkit import robots

    r = robots.load("ur5")
    rows, substeps, dt = 3000, 3, 1e-3  # chunks of 1,365 rows, then more: boundaries inside
    taus = np.tile(np.linspace(-2.0, 2.0, 6), (rows, 1))
    qs, dqs = r.simulate(np.zeros(6), np.zeros(6), taus, dt, substeps=substeps)
    q, dq, h = np.zeros(6), np.zeros(6), dt / substeps
    expected = [q]
    for k in range(rows - 1):
        for _ in range(substeps):
            ddq = r.forward_dynamics(q, dq, taus[k])
            q, dq = q + h * dq, dq + h * ddq
        expected.append(q)
    assert np.array_equal(qs, np.array(expected))
    assert np.array_equal(dqs[-1], dq)
