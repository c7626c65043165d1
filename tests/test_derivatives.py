"""The derivatives beyond the dynamics' (tests/test_derivatives_pin.py has those): J̇ and ∂J/∂θ of
the kinematics, and the linearisation of one integrator step, each against central differences
of screwkit's own functions; their batches, shapes and refusals."""

from __future__ import annotations

import numpy as np
import pytest
import screwkit
from screwkit import control

H = 1e-6


def jac_rate(r: screwkit.Robot, q: np.ndarray, dq: np.ndarray, frame: str) -> np.ndarray:
    return (r.jacobian(q + H * dq, frame) - r.jacobian(q - H * dq, frame)) / (2 * H)


@pytest.mark.parametrize("name", ["ur5", "panda", "three_link", "planar_3r"])
@pytest.mark.parametrize("frame", ["space", "body"])
def test_jacobian_derivative_and_fk_derivatives_are_those_of_differences(name: str, frame: str) -> None:
    r = screwkit.robots.load(name)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, dq = rng.normal(size=(2, r.dof))
        j_dot = r.jacobian_derivative(q, dq, frame)
        np.testing.assert_allclose(j_dot, jac_rate(r, q, dq, frame), atol=1e-8)
        j, h = r.fk_derivatives(q, frame)
        np.testing.assert_array_equal(j, r.jacobian(q, frame))
        assert h.shape == (6, r.dof, r.dof)
        for k in range(r.dof):
            e = np.eye(r.dof)[k]
            diff = (r.jacobian(q + H * e, frame) - r.jacobian(q - H * e, frame)) / (2 * H)
            np.testing.assert_allclose(h[:, :, k], diff, atol=1e-8)
        # J̇ = Σ_k ∂J/∂θ_k θ̇_k
        np.testing.assert_allclose(h @ dq, j_dot, atol=1e-12)


def test_the_tip_acceleration_is_j_ddq_plus_j_dot_dq() -> None:
    """V̇_s = J_s θ̈ + J̇_s θ̇ along a path θ(t), against the difference of V_s = J_s θ̇."""
    r = screwkit.robots.load("ur5")
    q0, v0, a0 = np.array([0.2, -0.7, 1.1, 0.3, -0.5, 0.8]), np.full(6, 0.4), np.linspace(-1, 1, 6)

    def twist(t: float) -> np.ndarray:
        q, dq = q0 + v0 * t + 0.5 * a0 * t * t, v0 + a0 * t
        return r.jacobian(q, "space") @ dq

    rate = (twist(H) - twist(-H)) / (2 * H)
    np.testing.assert_allclose(r.jacobian(q0) @ a0 + r.jacobian_derivative(q0, v0) @ v0, rate, atol=1e-8)


def test_batches_of_the_kinematic_derivatives_equal_their_rows() -> None:
    r = screwkit.robots.load("panda")
    rng = np.random.default_rng(5)
    q, dq = rng.normal(size=(2, 4, r.dof))
    jd = r.jacobian_derivative(q, dq, "body")
    j, h = r.fk_derivatives(q)
    assert jd.shape == (4, 6, 7) and j.shape == (4, 6, 7) and h.shape == (4, 6, 7, 7)
    for i in range(4):
        np.testing.assert_array_equal(jd[i], r.jacobian_derivative(q[i], dq[i], "body"))
        np.testing.assert_array_equal(h[i], r.fk_derivatives(q[i])[1])


@pytest.mark.parametrize("integrator", ["euler", "semi-implicit-euler", "rk4"])
def test_step_derivatives_are_those_of_differences_of_the_step(integrator: str) -> None:
    r = screwkit.robots.load("ur5")
    rng = np.random.default_rng(9)
    q, dq, tau = rng.normal(size=(3, 6))
    g, f_tip, dt = np.array([0.0, 0.2, -9.81]), rng.normal(size=6), 0.005
    a, b = control.step_derivatives(r, q, dq, tau, dt, integrator, gravity=g, f_tip=f_tip)
    assert a.shape == (12, 12) and b.shape == (12, 6)

    def nxt(x: np.ndarray, u: np.ndarray) -> np.ndarray:
        q1, dq1 = control.step(r, x[:6], x[6:], u, dt, integrator, gravity=g, f_tip=f_tip)
        return np.concatenate([q1, dq1])

    x = np.concatenate([q, dq])
    cols_a = [(nxt(x + H * e, tau) - nxt(x - H * e, tau)) / (2 * H) for e in np.eye(12)]
    cols_b = [(nxt(x, tau + H * e) - nxt(x, tau - H * e)) / (2 * H) for e in np.eye(6)]
    np.testing.assert_allclose(a, np.array(cols_a).T, atol=1e-7)
    np.testing.assert_allclose(b, np.array(cols_b).T, atol=1e-7)
    # The step itself is simulate's.
    run = control.simulate(r, q, dq, tau, dt, 1, integrator, gravity=g)
    q1, dq1 = control.step(r, q, dq, tau, dt, integrator, gravity=g)
    np.testing.assert_array_equal(run.q[1], q1)
    np.testing.assert_array_equal(run.dq[1], dq1)


def test_step_derivatives_take_batches_of_states() -> None:
    r = screwkit.robots.load("three_link")
    rng = np.random.default_rng(1)
    q, dq, tau = rng.normal(size=(3, 5, 3))
    a, b = control.step_derivatives(r, q, dq, tau, 0.01)
    assert a.shape == (5, 6, 6) and b.shape == (5, 6, 3)
    for i in range(5):
        ai, bi = control.step_derivatives(r, q[i], dq[i], tau[i], 0.01)
        np.testing.assert_array_equal(a[i], ai)
        np.testing.assert_array_equal(b[i], bi)


def test_the_derivatives_refuse_bad_input_clearly() -> None:
    r = screwkit.robots.load("ur5")
    z = np.zeros(6)
    with pytest.raises(screwkit.ShapeError, match="dq"):
        r.inverse_dynamics_derivatives(z, np.zeros(5), z)
    with pytest.raises(screwkit.NonFiniteError, match="q"):
        r.forward_dynamics_derivatives(np.full(6, np.nan), z, z)
    with pytest.raises(screwkit.NonFiniteError, match="gravity"):
        r.inverse_dynamics_derivatives(z, z, z, gravity=[0, 0, np.inf])
    with pytest.raises(screwkit.ShapeError):
        r.jacobian_derivative(z, np.zeros(7))
    with pytest.raises(screwkit.ScrewkitError, match="frame"):
        r.fk_derivatives(z, "world")
    with pytest.raises(screwkit.ScrewkitError, match="dt"):
        control.step_derivatives(r, z, z, z, -0.1)
    with pytest.raises(screwkit.ScrewkitError, match="integrator"):
        control.step_derivatives(r, z, z, z, 0.1, "leapfrog")
    kinematic = screwkit.Robot.from_screws(r.home, r.screws_space)
    with pytest.raises(screwkit.ModelError, match="inertias"):
        kinematic.inverse_dynamics_derivatives(z, z, z)


def test_an_empty_batch_gives_empty_results() -> None:
    r = screwkit.robots.load("ur5")
    e = np.zeros((0, 6))
    a, b, m = r.inverse_dynamics_derivatives(e, e, e)
    assert a.shape == b.shape == m.shape == (0, 6, 6)
