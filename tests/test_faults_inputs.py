"""Huge inputs: a batch whose copy or result would not fit in memory raises a clear
ScrewkitError before allocating (never aborting the process); an empty batch returns an empty
result of the right shape; chains of 1,000 joints work (no stack overflow)."""

from __future__ import annotations

import numpy as np
import pytest
import screwkit
from screwkit import control, robots, se3, so3

UR5 = robots.load("ur5")
HUGE = 2**33


@pytest.mark.parametrize(("name", "call", "what", "values"), [
    ("fk", lambda q: UR5.fk(q), "q", HUGE * 6),
    ("jacobian", lambda q: UR5.jacobian(q), "q", HUGE * 6),
    ("forward_dynamics", lambda q: UR5.forward_dynamics(q, q, q), "q", HUGE * 6),
    ("inverse_dynamics", lambda q: UR5.inverse_dynamics(q, np.zeros(6), np.zeros(6)), "q", HUGE * 6),
    ("mass_matrix", lambda q: UR5.mass_matrix(q), "q", HUGE * 6),
    ("so3.exp", lambda q: so3.exp(q[:, :3]), "omega_theta", HUGE * 3),
    ("se3.exp", lambda q: se3.exp(q), None, HUGE * 6),
])
def test_a_batch_that_cannot_fit_is_refused_before_allocating(name: str, call, what, values) -> None:  # type: ignore[no-untyped-def]
    q = np.broadcast_to(np.full(6, 0.1), (HUGE, 6))  # 412 GB if copied; no memory of its own
    with pytest.raises(screwkit.ScrewkitError) as info:
        call(q)
    msg = str(info.value)
    assert f"{values} values ({values * 8} bytes) would not fit in memory" in msg, msg
    if what is not None:
        assert msg.startswith(f"{what}:"), msg


def test_huge_ik_targets_and_simulations_are_refused() -> None:
    T = np.broadcast_to(np.eye(4), (HUGE, 4, 4))
    with pytest.raises(screwkit.ScrewkitError, match=r"^T_sd: .* would not fit in memory"):
        UR5.ik(T)
    with pytest.raises(screwkit.ScrewkitError, match=r"^q: .* would not fit in memory"):
        control.simulate(UR5, np.zeros(6), np.zeros(6), np.zeros(6), 1e-3, 2**40)


def test_a_result_that_cannot_fit_is_refused_before_allocating() -> None:
    # Small inputs (320 MB) whose result, 40000 mass matrices of 1000 x 1000, is 320 GB.
    chain = _chain(1000)
    q = np.broadcast_to(np.zeros(1000), (40_000, 1000))
    with pytest.raises(screwkit.ScrewkitError, match=r"^the result: 40000000000 values \(320000000000 bytes\)"):
        chain.mass_matrix(q)


def test_empty_batches_give_empty_results_of_the_right_shape() -> None:
    z = np.zeros((0, 6))
    assert UR5.fk(z).shape == (0, 4, 4)
    assert UR5.link_poses(z).shape[0] == 0
    assert UR5.jacobian(z).shape == (0, 6, 6)
    assert UR5.mass_matrix(z).shape == (0, 6, 6)
    assert UR5.inverse_dynamics(z, z, z).shape == (0, 6)
    assert UR5.forward_dynamics(z, z, z).shape == (0, 6)
    assert UR5.gravity_forces(z).shape == (0, 6)
    assert UR5.velocity_forces(z, z).shape == (0, 6)
    assert UR5.ik(np.zeros((0, 4, 4))).q.shape == (0, 6)
    assert UR5.fk(np.zeros((0, 3, 6))).shape == (0, 3, 4, 4)
    assert so3.exp(np.zeros((0, 3))).shape == (0, 3, 3)
    assert se3.exp(np.zeros((0, 6))).shape == (0, 4, 4)


def _chain(n: int, link: float = 0.01) -> screwkit.Robot:
    """A 3-D chain of n revolute joints along x, axes alternating z and y, each link a 10 g rod
    of length `link` with its centre of mass between two joints."""
    x = np.arange(n) * link
    w = np.zeros((n, 3))
    w[::2, 2] = 1.0
    w[1::2, 1] = 1.0
    p = np.stack([x, np.zeros(n), np.zeros(n)], axis=1)
    screws = np.hstack([w, -np.cross(w, p)]).T  # (6, n): v = -ω × p
    frames = np.tile(np.eye(4), (n + 1, 1, 1))
    frames[:, 0, 3] = link
    frames[0, 0, 3] = frames[n, 0, 3] = link / 2
    M = np.eye(4)
    M[0, 3] = n * link
    m = 0.01
    I_rod = np.diag([1e-8, m * link**2 / 12, m * link**2 / 12])
    G = np.zeros((n, 6, 6))
    G[:, :3, :3] = I_rod
    G[:, 3:, 3:] = m * np.eye(3)
    return screwkit.Robot.from_screws(M, screws, link_frames=frames, inertias=G, name=f"chain{n}")


def test_chains_of_a_thousand_joints_work() -> None:
    n = 1000
    r = _chain(n)
    rng = np.random.default_rng(3)
    q, dq, tau = (rng.uniform(-0.05, 0.05, n) for _ in range(3))
    # forward kinematics against the product of exponentials written out here
    T = np.eye(4)
    w = np.zeros((n, 3))
    w[::2, 2] = 1.0
    w[1::2, 1] = 1.0
    p = np.stack([np.arange(n) * 0.01, np.zeros(n), np.zeros(n)], axis=1)
    S = np.hstack([w, -np.cross(w, p)])
    for k in range(n):
        T = T @ se3.exp(S[k] * q[k])
    home = np.eye(4)
    home[0, 3] = n * 0.01
    assert np.allclose(r.fk(q), T @ home, atol=1e-9)
    J = r.jacobian(q)
    assert J.shape == (6, n) and np.allclose(J[:, 0], S[0])
    # dynamics: M symmetric positive definite, ID(q, dq, FD(q, dq, tau)) = tau, h = ID at ddq = 0
    Mq = r.mass_matrix(q)
    assert Mq.shape == (n, n) and np.allclose(Mq, Mq.T, atol=1e-15)
    np.linalg.cholesky(Mq)
    ddq = r.forward_dynamics(q, dq, tau)
    assert np.allclose(r.inverse_dynamics(q, dq, ddq), tau, rtol=1e-6, atol=1e-9)
    h = r.inverse_dynamics(q, dq, np.zeros(n))
    scale = np.abs(Mq) @ np.abs(ddq) + np.abs(h)  # M is ill-conditioned: compare to the terms' size
    assert np.all(np.abs(Mq @ ddq + h - tau) <= 1e-9 * scale + 1e-12)
    # batches of them, and a short simulation
    qs = np.stack([q, -q, 0.5 * q])
    assert np.array_equal(r.fk(qs)[1], r.fk(-q))
    assert r.forward_dynamics(qs, qs, qs).shape == (3, n)
    run = control.simulate(r, q, np.zeros(n), np.zeros(n), 1e-4, 5, "rk4")
    assert run.q.shape == (6, n) and np.all(np.isfinite(run.q))


# A child process under an address-space limit (RLIMIT_AS): past it an allocation fails, and the
# Rust allocator then aborts the process (status 134), as a grid of 3e8 samples did in the fuzzer.
TIME_OPTIMAL_CHILD = r"""
import resource, sys
import numpy as np
import screwkit
from screwkit import _core, robots, trajectory

def vm_size():
    return next(int(l.split()[1]) * 1024 for l in open("/proc/self/status") if l.startswith("VmSize:"))

r = robots.load("ur5")
path = trajectory.joint_line([0.0, -1.0, 1.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.5, 0.5, 0.5, 0.5])
resource.setrlimit(resource.RLIMIT_AS, (vm_size() + (3 << 30), resource.RLIM_INFINITY))  # 3 GiB more
messages = []
try:  # refused before numpy allocates the grid (2.4 GB) and the samples (43 GB)
    trajectory.time_optimal(r, path, grid=3e8)
except screwkit.ScrewkitError as e:
    messages.append(str(e))
# The core's own check: 10**7 samples (1.5 GB of inputs, from views that cost numpy nothing) fit,
# the scaling's work (7.7 GB) does not.
n = 10_000_000
rows = np.broadcast_to(np.zeros(6), (n, 6))
try:
    _core.time_optimal(r, np.linspace(0.0, 1.0, n), rows, rows, rows, -np.full(6, 150.0), np.full(6, 150.0))
except screwkit.ScrewkitError as e:
    messages.append(str(e))
best = trajectory.time_optimal(r, path, grid=1001)  # and the process carries on
messages.append(f"duration {best.duration}")
print("\n".join(messages))
"""


def test_time_optimal_on_a_grid_too_large_raises_under_a_memory_limit() -> None:
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", TIME_OPTIMAL_CHILD], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, f"status {out.returncode}: {out.stderr[-2000:]}"
    lines = out.stdout.strip().splitlines()
    assert len(lines) == 3, out.stdout
    assert lines[0].startswith("the time-optimal scaling: 39600000000 values (316800000000 bytes) would not fit"), lines
    assert lines[1].startswith("the time-optimal scaling: 960000000 values (7680000000 bytes) would not fit"), lines
    assert float(lines[2].split()[1]) > 0.0
