"""Ctrl-C during long native work: SIGINT stops a long batch (IK over millions of targets,
mass matrices of 5e6 states, so3.exp over 2e7 rotations), a long simulation, a trajectory
optimisation (iLQR) or a reachability study within 0.2 s with KeyboardInterrupt, no Rust thread
left running, and the process usable afterwards.

Each case runs in a child process that prints "started", then starts the long call; the test
sends SIGINT half a second later (the dynamics batch, whose input takes a while to copy, says
when, from a tenth of it timed first), and the child prints how long after the signal the
KeyboardInterrupt arrived, how much CPU the process burned over 0.3 s starting 0.2 s after it
(≈ 0: the rayon threads stopped; the 0.2 s let a thread of its own free the interrupted batch's
buffers), and the result of a call made afterwards."""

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
from screwkit import control, robots, so3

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
    case = "dyn-calibrated"
if case != "dyn-calibrated":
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


# The dynamics batch times itself: its wait is the child's (see CHILD).
@pytest.mark.parametrize(("case", "wait"), [("ik", 0.5), ("simulate", 0.5), ("dyn", None), ("so3", 0.5), ("ilqr", 0.5),
                                            ("study", 0.5)])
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
