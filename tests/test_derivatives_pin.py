"""The derivatives of the dynamics against Pinocchio's analytic ones (`computeRNEADerivatives`,
`computeABADerivatives`, Carpentier and Mansard 2018) on the arms of test_dynamics_pin.py, and
against differences of screwkit's own dynamics: central differences, and complex steps (the
dynamics are real-analytic, so a complex step i·h gives the derivative to rounding, with no
cancellation), run on `screwkit.mr`'s pure-numpy Newton-Euler which takes complex numbers.

Conventions (gravity in the chain's base frame, the book's tip wrench as Pinocchio's `fext`,
joint order) are those of `pinocchio_helpers`; the derivatives are with respect to the joint
coordinates, which for these revolute joints are Pinocchio's tangent coordinates too.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import screwkit
from pinocchio_helpers import from_tangent, tip_external_forces
from test_dynamics_pin import SPECS, TOL_PIN, Case, assert_rel, make_case

STATES = 40  # of the fixture's 200, per arm


@pytest.fixture(scope="module", params=SPECS, ids=[s.id for s in SPECS])
def case(request) -> Case:
    return make_case(request.param)


def pin_rnea_derivatives(c: Case) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    model, data, pc = c.pc.model, c.data, c.pc
    out = []
    for i in range(STATES):
        fext = tip_external_forces(pc, c.f_tip[i])
        a, b, m = pin.computeRNEADerivatives(model, data, c.pin_q(i), c.v(c.dq[i]), c.v(c.ddq[i]), fext)
        m = np.triu(m) + np.triu(m, 1).T  # the upper triangle only
        out.append([from_tangent(pc, x) for x in (a, b, m)])
    return tuple(np.array([o[k] for o in out]) for k in range(3))


def pin_aba_derivatives(c: Case) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    model, data, pc = c.pc.model, c.data, c.pc
    out = []
    for i in range(STATES):
        fext = tip_external_forces(pc, c.f_tip[i])
        a, b, minv = pin.computeABADerivatives(model, data, c.pin_q(i), c.v(c.dq[i]), c.v(c.tau[i]), fext)
        minv = np.triu(minv) + np.triu(minv, 1).T
        out.append([from_tangent(pc, x) for x in (a, b, minv)])
    return tuple(np.array([o[k] for o in out]) for k in range(3))


def test_inverse_dynamics_derivatives_match_pinocchio(case: Case) -> None:
    s = slice(0, STATES)
    got = case.robot.inverse_dynamics_derivatives(
        case.q[s], case.dq[s], case.ddq[s], gravity=case.gravity, f_tip=case.f_tip[s]
    )
    for what, x, y in zip(("dtau_dq", "dtau_ddq", "M"), got, pin_rnea_derivatives(case), strict=True):
        assert_rel(x, y, TOL_PIN, f"{what} vs pin.computeRNEADerivatives", case)


def test_forward_dynamics_derivatives_match_pinocchio(case: Case) -> None:
    s = slice(0, STATES)
    got = case.robot.forward_dynamics_derivatives(
        case.q[s], case.dq[s], case.tau[s], gravity=case.gravity, f_tip=case.f_tip[s]
    )
    # ∂θ̈/∂x = −M⁻¹ ∂τ/∂x: as exact as M's conditioning allows (the Panda's and the Talos arms' M
    # reach cond ~1e4 to 1e5), so the tolerance is Pinocchio's 1e-9 scaled by it, per state.
    cond = np.linalg.cond(case.robot.mass_matrix(case.q[s]))
    for what, x, y in zip(("dddq_dq", "dddq_ddq", "Minv"), got, pin_aba_derivatives(case), strict=True):
        err = np.abs(x - y).reshape(STATES, -1).max(axis=1) / np.maximum(1.0, np.abs(y).reshape(STATES, -1).max(axis=1))
        bound = TOL_PIN * np.maximum(1.0, cond / 100.0)
        i = int(np.argmax(err / bound))
        assert err[i] <= bound[i], f"{case.spec.id} {what}: {err[i]:.2e} > {bound[i]:.0e} at state {i}"


def test_the_batch_rows_equal_the_single_calls(case: Case) -> None:
    s = slice(0, 5)
    batch = case.robot.inverse_dynamics_derivatives(case.q[s], case.dq[s], case.ddq[s], gravity=case.gravity)
    for i in range(5):
        one = case.robot.inverse_dynamics_derivatives(case.q[i], case.dq[i], case.ddq[i], gravity=case.gravity)
        for x, y in zip(batch, one, strict=True):
            np.testing.assert_array_equal(x[i], y)


# --- against differences of screwkit's own dynamics ---------------------------------------------

H = 1e-6


def central(f, x: np.ndarray) -> np.ndarray:
    """Columns of ∂f/∂x by central differences, f: (n,) → (n,)."""
    n = len(x)
    cols = [(f(x + H * e) - f(x - H * e)) / (2 * H) for e in np.eye(n)]
    return np.array(cols).T


ROBOTS = ["ur5", "panda", "three_link", "planar_3r"]


@pytest.mark.parametrize("name", ROBOTS)
def test_the_derivatives_are_those_of_central_differences(name: str) -> None:
    r = screwkit.robots.load(name)
    rng = np.random.default_rng(7)
    g, f_tip = np.array([0.3, -0.2, -9.81]), rng.normal(size=6)
    for _ in range(5):
        check_against_central_differences(r, *rng.normal(size=(3, r.dof)), g, f_tip)


def check_against_central_differences(r, q, dq, ddq, g, f_tip) -> None:
    a, b, m = r.inverse_dynamics_derivatives(q, dq, ddq, gravity=g, f_tip=f_tip)

    def tau(q_, dq_, ddq_):
        return r.inverse_dynamics(q_, dq_, ddq_, gravity=g, f_tip=f_tip)

    scale = max(1.0, np.abs(a).max(), np.abs(b).max())
    np.testing.assert_allclose(a, central(lambda x: tau(x, dq, ddq), q), atol=1e-6 * scale)
    np.testing.assert_allclose(b, central(lambda x: tau(q, x, ddq), dq), atol=1e-6 * scale)
    # ∂τ/∂θ̈ is M exactly: the mass matrix's own numbers, bit for bit.
    np.testing.assert_array_equal(m, r.mass_matrix(q))
    # The forward dynamics' at τ = ddq (any torques will do).
    x, y, minv = r.forward_dynamics_derivatives(q, dq, ddq, gravity=g, f_tip=f_tip)

    def fd(q_, dq_):
        return r.forward_dynamics(q_, dq_, ddq, gravity=g, f_tip=f_tip)

    scale = max(1.0, np.abs(x).max(), np.abs(y).max())
    np.testing.assert_allclose(x, central(lambda v: fd(v, dq), q), atol=1e-6 * scale)
    np.testing.assert_allclose(y, central(lambda v: fd(q, v), dq), atol=1e-6 * scale)
    np.testing.assert_allclose(minv @ m, np.eye(r.dof), atol=1e-10 * np.linalg.cond(m))


def complex_step_rnea(mlist, glist, slist, q, dq, ddq, g, f_tip):
    """Newton-Euler in the book's form (MR §8.3.2), in numpy, for complex inputs: the book library's
    algorithm as `screwkit.mr` documents it, written out here so a complex step can pass through."""
    n = len(q)
    dtype = np.result_type(q, dq, ddq, complex)
    def ad(v):
        w, u = v[:3], v[3:]
        out = np.zeros((6, 6), dtype=dtype)
        out[:3, :3] = skew(w)
        out[3:, :3] = skew(u)
        out[3:, 3:] = skew(w)
        return out

    def skew(w):
        return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]], dtype=dtype)

    def exp6(s, theta):  # e^{[S]θ} (MR eq. 3.88), for any screw: |ω| > 0 is scaled out first
        w, v = np.real(s[:3]), np.real(s[3:])  # the screws are real
        t = np.eye(4, dtype=dtype)
        norm = np.linalg.norm(w)
        if norm < 1e-12:
            t[:3, 3] = v * theta
            return t
        k, angle, v = skew(w / norm), theta * norm, v / norm
        r = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
        t[:3, :3] = r
        t[:3, 3] = (np.eye(3) * angle + (1 - np.cos(angle)) * k + (angle - np.sin(angle)) * k @ k) @ v
        return t

    def adjoint(t):
        r, p = t[:3, :3], t[:3, 3]
        out = np.zeros((6, 6), dtype=dtype)
        out[:3, :3] = r
        out[3:, :3] = skew(p) @ r
        out[3:, 3:] = r
        return out

    def inv(t):
        r, p = t[:3, :3], t[:3, 3]
        out = np.eye(4, dtype=dtype)
        out[:3, :3] = r.T
        out[:3, 3] = -r.T @ p
        return out

    m_prev = np.eye(4)
    a_list, t_list = [], []
    for i in range(n):
        m_i = m_prev @ mlist[i]
        a_list.append(adjoint(inv(m_i)) @ slist[:, i])
        m_prev = m_i
    v = np.zeros(6, dtype=dtype)
    vd = np.concatenate([np.zeros(3), -np.asarray(g)]).astype(dtype)
    vs, vds = [], []
    for i in range(n):
        t = exp6(-a_list[i], q[i]) @ inv(mlist[i])
        t_list.append(t)
        v = adjoint(t) @ v + a_list[i] * dq[i]
        vd = adjoint(t) @ vd + ad(v) @ a_list[i] * dq[i] + a_list[i] * ddq[i]
        vs.append(v)
        vds.append(vd)
    f = np.asarray(f_tip, dtype=dtype)
    t_next = inv(mlist[n])
    tau = np.zeros(n, dtype=dtype)
    for i in reversed(range(n)):
        f = adjoint(t_next).T @ f + glist[i] @ vds[i] - ad(vs[i]).T @ (glist[i] @ vs[i])
        tau[i] = f @ a_list[i]
        t_next = t_list[i]
    return tau


@pytest.mark.parametrize("name", ["ur5", "three_link"])
def test_the_derivatives_are_those_of_complex_steps(name: str) -> None:
    r = screwkit.robots.load(name)
    mlist, glist, slist = r.link_frames, r.inertias, r.screws_space
    rng = np.random.default_rng(11)
    g, f_tip = np.array([0.0, 0.0, -9.81]), rng.normal(size=6)
    q, dq, ddq = rng.normal(size=(3, r.dof))
    # The complex-step Newton-Euler is the book's: at a real state it is screwkit's τ.
    np.testing.assert_allclose(
        complex_step_rnea(mlist, glist, slist, q, dq, ddq, g, f_tip).real,
        r.inverse_dynamics(q, dq, ddq, gravity=g, f_tip=f_tip),
        rtol=1e-12, atol=1e-12,
    )
    a, b, _ = r.inverse_dynamics_derivatives(q, dq, ddq, gravity=g, f_tip=f_tip)
    h = 1e-30
    for which, got in ((0, a), (1, b)):
        cols = []
        for e in np.eye(r.dof):
            args = [q.astype(complex), dq.astype(complex), ddq]
            args[which] = args[which] + 1j * h * e
            cols.append(complex_step_rnea(mlist, glist, slist, *args, g, f_tip).imag / h)
        np.testing.assert_allclose(got, np.array(cols).T, rtol=1e-10, atol=1e-10 * np.abs(got).max())
