"""Leaks: resident memory stays flat over many calls of each public method (results, errors and
batches alike) and over thousands of robots built and dropped.

Runs in a child process that reads its resident set from /proc/self/statm: after a warm-up of a
tenth of the calls (allocator pools, numpy caches), RSS must not grow by more than
`GROWTH_LIMIT_MB` over the calls. The counts keep the test near 20 s; docs/reliability.md gives
what a million calls of each did when run by hand (`python tests/test_faults_leaks.py 1000000`,
and `... 1000000 ik,simulate` for the costly ones at full count)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

GROWTH_LIMIT_MB = 3.0

CHILD = r'''
import json, os, sys, warnings
import numpy as np
import screwkit
from screwkit import control, robots, se3, so3, trajectory

SCALE = float(sys.argv[1])  # calls of a cheap method
page = os.sysconf("SC_PAGE_SIZE")


def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * page


r = robots.load("ur5")
rng = np.random.default_rng(1)
q = rng.uniform(-1, 1, 6)
qs = rng.uniform(-1, 1, (64, 6))
T = r.fk(q)
Ts = r.fk(qs[:8])
bad = np.array([np.nan, 0, 0, 0, 0, 0])
huge = np.broadcast_to(q, (2**33, 6))
path = trajectory.joint_line(np.zeros(6), q)
pid = control.PID(kp=50.0, ki=1.0, kd=10.0, q_d=np.zeros(6), model=r)
out = np.empty((64, 4, 4))
screws = r.screws_space
M = r.home


def raises(f):
    def g():
        try:
            f()
        except screwkit.ScrewkitError:
            return
        raise AssertionError("did not raise")
    return g


def diverges():
    try:
        control.simulate(r, q, np.zeros(6), np.full(6, 1e12), 1.0, 50, "euler")
    except screwkit.SimulationDivergedError as e:
        assert e.result.q.shape[0] == e.step


cheap, ik, slow = 1.0, 0.05, 0.002
kept = []
methods = {
    # the control: a real leak of 128 bytes a call, which the measure must see
    "control: a deliberate leak": (lambda: kept.append(bytes(128)), cheap),
    "fk": (lambda: r.fk(q), cheap),
    "fk list": (lambda: r.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), cheap),
    "fk batch out=": (lambda: r.fk(qs, out=out), cheap / 4),
    "fk body": (lambda: r.fk(q, "body"), cheap),
    "link_poses": (lambda: r.link_poses(q), cheap),
    "jacobian": (lambda: r.jacobian(q), cheap),
    "jacobian batch": (lambda: r.jacobian(qs), cheap / 4),
    "manipulability": (lambda: r.manipulability(q), cheap / 2),
    "is_singular": (lambda: r.is_singular(q), cheap),
    "joint_torques": (lambda: r.joint_torques(q, np.ones(6)), cheap),
    "inverse_dynamics": (lambda: r.inverse_dynamics(q, q, q), cheap),
    "inverse_dynamics batch": (lambda: r.inverse_dynamics(qs, qs, qs), cheap / 4),
    "forward_dynamics": (lambda: r.forward_dynamics(q, q, q), cheap),
    "mass_matrix": (lambda: r.mass_matrix(q), cheap),
    "velocity_forces": (lambda: r.velocity_forces(q, q), cheap),
    "gravity_forces": (lambda: r.gravity_forces(q), cheap),
    "end_effector_forces": (lambda: r.end_effector_forces(q, np.ones(6)), cheap),
    "coriolis_matrix": (lambda: r.coriolis_matrix(q, q), cheap / 2),
    "kinetic_energy": (lambda: r.kinetic_energy(q, q), cheap),
    "ik": (lambda: r.ik(T), ik),
    "ik batch": (lambda: r.ik(Ts), ik / 8),
    "ik result pickle": (lambda: __import__("pickle").loads(__import__("pickle").dumps(r.ik(T))), ik),
    "so3.exp": (lambda: so3.exp(q[:3]), cheap),
    "so3.log": (lambda: so3.log(T[:3, :3]), cheap),
    "se3.exp": (lambda: se3.exp(q), cheap),
    "se3.log": (lambda: se3.log(T), cheap),
    "se3.inverse": (lambda: se3.inverse(T), cheap),
    "se3.adjoint": (lambda: se3.adjoint(T), cheap),
    "simulate": (lambda: control.simulate(r, q, np.zeros(6), pid, 1e-3, 50), slow * 10),
    "time_optimal": (lambda: screwkit.time_optimal(r, path, grid=50), slow),
    "error: NaN": (raises(lambda: r.fk(bad)), cheap),
    "error: shape": (raises(lambda: r.fk(np.zeros(5))), cheap),
    "error: not a rotation": (raises(lambda: so3.log(np.ones((3, 3)))), cheap),
    "error: too large": (raises(lambda: r.fk(huge)), cheap / 4),
    "error: diverged": (diverges, slow * 10),
}

ONLY = sys.argv[2].split(",") if len(sys.argv) > 2 else None  # by hand: these methods, SCALE calls each
report = {}
for name, (f, weight) in methods.items():
    if ONLY is not None and name not in ONLY:
        continue
    calls = int(SCALE) if ONLY is not None else max(int(SCALE * weight), 50)
    for _ in range(max(calls // 10, 10)):
        f()
    before = rss()
    for _ in range(calls):
        f()
    report[name] = [calls, (rss() - before) / 2**20]

for name, build in {} if ONLY is not None else {
    "robots.load": lambda: robots.load("ur5"),
    "Robot.from_screws": lambda: screwkit.Robot.from_screws(M, screws),
    "Robot pickle": lambda: __import__("pickle").loads(__import__("pickle").dumps(r)),
}.items():
    count = max(int(SCALE / 100), 2000)
    for _ in range(200):
        x = build()
        x.fk(q)
    before = rss()
    for _ in range(count):
        x = build()
        x.fk(q)
        del x
    report["built and dropped: " + name] = [count, (rss() - before) / 2**20]
print(json.dumps(report))
'''


def run(scale: int, only: str | None = None) -> dict[str, list[float]]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    args = [sys.executable, "-c", CHILD, str(scale)] + ([only] if only else [])
    proc = subprocess.run(args, capture_output=True, text=True, env=env, timeout=7200)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_resident_memory_stays_flat() -> None:
    report = run(200_000)
    for name, (calls, growth) in report.items():
        print(f"{name:32s} {int(calls):>9,d} calls  RSS {growth:+.2f} MB")
    control = report.pop("control: a deliberate leak")[1]
    assert control > 5 * GROWTH_LIMIT_MB, f"the measure missed a leak of 128 bytes a call ({control:.2f} MB)"
    grew = {k: v for k, v in report.items() if v[1] > GROWTH_LIMIT_MB}
    assert not grew, f"resident memory grew by more than {GROWTH_LIMIT_MB} MB: {grew}"


if __name__ == "__main__":  # by hand: python tests/test_faults_leaks.py 1000000 [ik,simulate,...]
    scale = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    for name, (calls, growth) in run(scale, sys.argv[2] if len(sys.argv) > 2 else None).items():
        print(f"{name:32s} {int(calls):>9,d} calls  RSS {growth:+.2f} MB")
