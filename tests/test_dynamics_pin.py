"""Cross-checks of screwkit's dynamics against Pinocchio on the real URDFs of example-robot-data, and
physics identities that need no reference library.

Pinocchio's model is reduced to the chain (every other joint locked at neutral), gravity is moved
into the chain's base frame and the book's tip wrench into Pinocchio's `fext`: all conventions live
in `pinocchio_helpers`. Against Pinocchio the tolerance is relative, per state:
‖got − expected‖∞ ≤ 1e-9 · max(1, ‖expected‖∞).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest
import screwkit
from helpers import urdf_path
from pinocchio_helpers import (
    ARM_CHAINS,
    MIMIC_CHAINS,
    PinChain,
    Spec,
    base_gravity,
    base_pose,
    body_frame_id,
    chain,
    from_tangent,
    load_chain,
    reduced_model,
    tip_external_forces,
    to_tangent,
)

N_STATES = 200
SEED = 20240612

TOL_PIN = 1e-9  # relative, against Pinocchio
TOL_AFFINE = 1e-12  # relative: M from unit steps of ddq (τ is affine in ddq: rounding only)
TOL_SELF = 1e-10  # relative: identities screwkit should satisfy to rounding (c = C dq = dqᵀΓdq, ...)
H = 1e-6  # central-difference step
TOL_FD = 1e-6  # absolute (scaled by max(1, ·) where stated): central differences


# The chains of test_kinematics_pin.py. In all of them the base link is aligned with the world at
# neutral, so gravity in {s} is (0, 0, −9.81); the last two (beyond the brief) cut the chain at a
# rotated link, so that the world → base rotation of gravity is exercised: g_s = (9.81, 0, 0) for the
# UR5 from upper_arm_link, (0, 9.81, 0) for the Panda from panda_link2.
SPECS = [
    *ARM_CHAINS,
    Spec("ur5_from_upper_arm", "ur_description/urdf/ur5_robot.urdf", "upper_arm_link", "tool0"),
    Spec("panda_from_link2", "panda_description/urdf/panda.urdf", "panda_link2", "panda_hand"),
    *(s for s in MIMIC_CHAINS if not s.id.startswith("romeo")),
]
# Romeo's finger chains end in a massless link (LFinger13Link, RFinger13Link): M(θ) is singular
# there, so forward dynamics is refused, and they are compared on the inverse dynamics alone
# (test_chains_ending_in_a_massless_link_match_rnea_and_crba).
MASSLESS_TIP = [s for s in MIMIC_CHAINS if s.id.startswith("romeo")]


@dataclass
class Case:
    spec: Spec
    robot: screwkit.Robot
    pc: PinChain  # on the reduced Pinocchio model
    data: pin.Data
    gravity: np.ndarray  # in the chain's base frame {s}
    q: np.ndarray  # (N, n)
    dq: np.ndarray
    ddq: np.ndarray
    tau: np.ndarray
    f_tip: np.ndarray  # (N, 6), (m, f) in the tip frame

    def pin_q(self, i: int) -> np.ndarray:
        return self.pc.configuration(self.q[i])

    def v(self, x: np.ndarray) -> np.ndarray:
        return to_tangent(self.pc, x)


@pytest.fixture(scope="module", params=SPECS, ids=[s.id for s in SPECS])
def case(request) -> Case:
    return make_case(request.param)


def make_case(spec: Spec) -> Case:
    """The chain of `spec` in both libraries, and its seeded states."""
    path = urdf_path(spec.urdf)
    robot = load_chain(spec, path)
    model = reduced_model(pin.buildModelFromUrdf(path), robot.joint_names)
    pc = chain(model, spec.base, spec.tip, robot.joint_names)
    rng = np.random.default_rng(SEED)
    n = robot.dof
    lower = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    upper = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    q = rng.uniform(lower, upper, size=(N_STATES, n))
    dq, ddq, tau = (rng.normal(size=(N_STATES, n)) for _ in range(3))
    f_tip = rng.normal(size=(N_STATES, 6))
    return Case(spec, robot, pc, model.createData(), base_gravity(pc), q, dq, ddq, tau, f_tip)


def rel_errors(got, expected) -> np.ndarray:
    """Per state (axis 0): ‖got − expected‖∞ / max(1, ‖expected‖∞)."""
    got, expected = np.asarray(got, dtype=float), np.asarray(expected, dtype=float)
    assert got.shape == expected.shape, f"shape {got.shape} != {expected.shape}"
    n = len(got)
    diff = np.abs(got - expected).reshape(n, -1).max(axis=1)
    return diff / np.maximum(1.0, np.abs(expected).reshape(n, -1).max(axis=1))


def assert_rel(got, expected, tol: float, what: str, case: Case) -> float:
    err = rel_errors(got, expected)
    i = int(np.argmax(err))
    assert err[i] <= tol, (
        f"{case.spec.id} {what}: relative error {err[i]:.3e} > {tol:.0e} at state {i}: "
        f"q = {case.q[i].tolist()}, dq = {case.dq[i].tolist()}\n got      {np.asarray(got)[i].tolist()}\n"
        f" expected {np.asarray(expected)[i].tolist()}"
    )
    return float(err[i])


def symmetrised(m: np.ndarray) -> np.ndarray:
    """crba fills the upper triangle only."""
    return np.triu(m) + np.triu(m, 1).T


# --- Pinocchio, per state ---------------------------------------------------------------------


def pin_rnea(c: Case, ddq: np.ndarray, f_tip: np.ndarray | None = None) -> np.ndarray:
    model, data, pc = c.pc.model, c.data, c.pc
    out = []
    for i in range(N_STATES):
        args = [model, data, c.pin_q(i), c.v(c.dq[i]), c.v(ddq[i])]
        if f_tip is not None:
            args.append(tip_external_forces(pc, f_tip[i]))
        out.append(from_tangent(pc, pin.rnea(*args)))
    return np.array(out)


def pin_aba(c: Case, tau: np.ndarray, f_tip: np.ndarray | None = None) -> np.ndarray:
    model, data, pc = c.pc.model, c.data, c.pc
    out = []
    for i in range(N_STATES):
        args = [model, data, c.pin_q(i), c.v(c.dq[i]), c.v(tau[i])]
        if f_tip is not None:
            args.append(tip_external_forces(pc, f_tip[i]))
        out.append(from_tangent(pc, pin.aba(*args)))
    return np.array(out)


def pin_crba(c: Case, q: np.ndarray) -> np.ndarray:
    model, data, pc = c.pc.model, c.data, c.pc
    return np.array([from_tangent(pc, symmetrised(pin.crba(model, data, pc.configuration(x)))) for x in q])


def mass_matrix_rate(c: Case, q: np.ndarray, dq: np.ndarray, mass_matrix) -> np.ndarray:
    """Ṁ = dM/dt along θ̇ by central differences (mass_matrix: (N, n) → (N, n, n))."""
    return (mass_matrix(q + H * dq) - mass_matrix(q - H * dq)) / (2 * H)


# --- the chain Pinocchio sees -------------------------------------------------------------------


def test_reduced_model_is_the_chain(case: Case) -> None:
    """Every moving body of the reduced model is a chain body, in chain order; base fixed, tip on the
    last chain joint."""
    model, pc, robot = case.pc.model, case.pc, case.robot
    assert model.nv == robot.dof == len(pc.joint_names)
    assert list(model.names)[1:] == list(robot.joint_names)
    assert pc.idx_v == list(range(robot.dof))
    assert model.frames[body_frame_id(model, pc.tip)].parentJoint == pc.joint_ids[-1]
    base_pose(pc)  # raises if the base link is not fixed to the world
    total = sum(model.inertias[j].mass for j in range(1, model.njoints))
    assert abs(robot.inertias[:, 3, 3].sum() - total) <= 1e-9 * max(1.0, total)


# --- against Pinocchio --------------------------------------------------------------------------


def test_inverse_dynamics_matches_rnea(case: Case) -> None:
    got = case.robot.inverse_dynamics(case.q, case.dq, case.ddq, gravity=case.gravity)
    assert_rel(got, pin_rnea(case, case.ddq), TOL_PIN, "inverse_dynamics vs pin.rnea", case)


def test_mass_matrix_matches_crba(case: Case) -> None:
    assert_rel(case.robot.mass_matrix(case.q), pin_crba(case, case.q), TOL_PIN, "mass_matrix vs pin.crba", case)


@pytest.mark.parametrize("spec", MASSLESS_TIP, ids=[s.id for s in MASSLESS_TIP])
def test_chains_ending_in_a_massless_link_match_rnea_and_crba(spec: Spec) -> None:
    c = make_case(spec)
    assert c.robot.inertias[-1, 3, 3] == 0.0  # the last joint moves no mass
    got = c.robot.inverse_dynamics(c.q, c.dq, c.ddq, gravity=c.gravity)
    assert_rel(got, pin_rnea(c, c.ddq), TOL_PIN, "inverse_dynamics vs pin.rnea", c)
    assert_rel(c.robot.mass_matrix(c.q), pin_crba(c, c.q), TOL_PIN, "mass_matrix vs pin.crba", c)
    tip = c.robot.inverse_dynamics(c.q, c.dq, c.ddq, gravity=c.gravity, f_tip=c.f_tip)
    assert_rel(tip, pin_rnea(c, c.ddq, c.f_tip), TOL_PIN, "inverse_dynamics with f_tip vs pin.rnea fext", c)
    with pytest.raises(screwkit.ModelError, match=f"joint {c.robot.dof}: .*moves no mass"):
        c.robot.forward_dynamics(c.q[0], c.dq[0], c.tau[0], c.gravity)


def test_forward_dynamics_matches_aba(case: Case) -> None:
    got = case.robot.forward_dynamics(case.q, case.dq, case.tau, case.gravity)
    assert_rel(got, pin_aba(case, case.tau), TOL_PIN, "forward_dynamics vs pin.aba", case)


def test_gravity_forces_match_pinocchio(case: Case) -> None:
    model, data, pc = case.pc.model, case.data, case.pc
    expected = np.array(
        [from_tangent(pc, pin.computeGeneralizedGravity(model, data, case.pin_q(i))) for i in range(N_STATES)]
    )
    got = case.robot.gravity_forces(case.q, case.gravity)
    assert_rel(got, expected, TOL_PIN, "gravity_forces vs pin.computeGeneralizedGravity", case)


def test_nonlinear_effects_match_pinocchio(case: Case) -> None:
    model, data, pc = case.pc.model, case.data, case.pc
    expected = np.array(
        [
            from_tangent(pc, pin.nonLinearEffects(model, data, case.pin_q(i), case.v(case.dq[i])))
            for i in range(N_STATES)
        ]
    )
    got = case.robot.velocity_forces(case.q, case.dq) + case.robot.gravity_forces(case.q, case.gravity)
    assert_rel(got, expected, TOL_PIN, "velocity_forces + gravity_forces vs pin.nonLinearEffects", case)


def test_energies_match_pinocchio(case: Case) -> None:
    """Kinetic energy as Pinocchio's; potential energy up to the constant −m_total g_worldᵀ p_base that
    moving the reference point from the world origin to the base origin adds."""
    model, data, pc = case.pc.model, case.data, case.pc
    ke, pe = [], []
    for i in range(N_STATES):
        ke.append(pin.computeKineticEnergy(model, data, case.pin_q(i), case.v(case.dq[i])))
        pe.append(pin.computePotentialEnergy(model, data, case.pin_q(i)))
    total_mass = sum(model.inertias[j].mass for j in range(1, model.njoints))
    offset = -total_mass * float(np.dot(model.gravity.linear, base_pose(pc)[:3, 3]))
    got_ke = case.robot.kinetic_energy(case.q, case.dq)
    got_pe = case.robot.potential_energy(case.q, case.gravity)
    assert_rel(got_ke[:, None], np.array(ke)[:, None], TOL_PIN, "kinetic_energy vs pin", case)
    assert_rel((got_pe + offset)[:, None], np.array(pe)[:, None], TOL_PIN, "potential_energy vs pin", case)


def test_coriolis_matrix_matches_pinocchio(case: Case) -> None:
    """Pinocchio's computeCoriolisMatrix is the same factorization as screwkit's Christoffel C (MR eq.
    8.14), not merely another valid one; both also satisfy c = C θ̇ and Ṁ − 2C skew (checked for
    Pinocchio's here, for screwkit's in the physics tests)."""
    model, data, pc = case.pc.model, case.data, case.pc
    c_pin = np.array(
        [
            from_tangent(pc, pin.computeCoriolisMatrix(model, data, case.pin_q(i), case.v(case.dq[i])))
            for i in range(N_STATES)
        ]
    )
    got = case.robot.coriolis_matrix(case.q, case.dq)
    assert_rel(got, c_pin, TOL_PIN, "coriolis_matrix vs pin.computeCoriolisMatrix", case)
    # Pinocchio's own C: c = C θ̇ against its nonLinearEffects with zero gravity ...
    model0 = model.copy()
    model0.gravity.linear = np.zeros(3)
    data0 = model0.createData()
    c_vec = np.array(
        [
            from_tangent(pc, pin.nonLinearEffects(model0, data0, case.pin_q(i), case.v(case.dq[i])))
            for i in range(N_STATES)
        ]
    )
    assert_rel(np.einsum("nij,nj->ni", c_pin, case.dq), c_vec, TOL_SELF, "pin C dq vs pin c", case)
    # ... and Ṁ − 2C skew-symmetric, Ṁ from central differences of crba.
    m_dot = mass_matrix_rate(case, case.q, case.dq, lambda q: pin_crba(case, q))
    s = m_dot - 2 * c_pin
    skew_err = np.abs(s + np.transpose(s, (0, 2, 1))).max(axis=(1, 2)) / np.maximum(1.0, np.abs(m_dot).max(axis=(1, 2)))
    assert skew_err.max() <= TOL_FD, f"{case.spec.id}: pin Ṁ − 2C not skew: {skew_err.max():.3e}"


def test_tip_wrench_matches_rnea_fext(case: Case) -> None:
    """τ = … + J_bᵀ F_tip with F_tip applied BY the end-effector = Pinocchio's rnea with fext = −F_tip on
    the last joint; the same wrench in forward dynamics against aba."""
    robot = case.robot
    got = robot.inverse_dynamics(case.q, case.dq, case.ddq, gravity=case.gravity, f_tip=case.f_tip)
    expected = pin_rnea(case, case.ddq, case.f_tip)
    assert_rel(got, expected, TOL_PIN, "inverse_dynamics(f_tip) vs pin.rnea(fext)", case)
    # The wrench matters: leaving it out, or flipping its sign, is far outside the tolerance.
    without = robot.inverse_dynamics(case.q, case.dq, case.ddq, gravity=case.gravity)
    assert rel_errors(without, expected).max() > 1e3 * TOL_PIN
    assert rel_errors(2 * without - got, expected).max() > 1e3 * TOL_PIN
    # end_effector_forces is the difference, J_bᵀ F_tip.
    eef = robot.end_effector_forces(case.q, case.f_tip)
    assert_rel(eef, expected - pin_rnea(case, case.ddq), TOL_PIN, "end_effector_forces vs pin", case)
    j_b = robot.jacobian(case.q, "body")
    assert_rel(eef, np.einsum("nji,nj->ni", j_b, case.f_tip), TOL_SELF, "end_effector_forces vs J_bᵀF", case)
    got_fd = robot.forward_dynamics(case.q, case.dq, case.tau, case.gravity, case.f_tip)
    assert_rel(got_fd, pin_aba(case, case.tau, case.f_tip), TOL_PIN, "forward_dynamics(f_tip) vs pin.aba(fext)", case)


# --- batches ------------------------------------------------------------------------------------


def per_row(fn, *arrays: np.ndarray) -> np.ndarray:
    """fn called on each row of the (N, ·) arrays, stacked."""
    return np.array([fn(*(a[i] for a in arrays)) for i in range(N_STATES)])


def test_batch_inverse_dynamics_equals_rows(case: Case) -> None:
    r, g = case.robot, case.gravity
    batch = r.inverse_dynamics(case.q, case.dq, case.ddq, gravity=g)
    assert batch.shape == (N_STATES, r.dof)
    assert np.array_equal(
        batch, per_row(lambda q, dq, a: r.inverse_dynamics(q, dq, a, gravity=g), case.q, case.dq, case.ddq)
    )
    batch = r.inverse_dynamics(case.q, case.dq, case.ddq, gravity=g, f_tip=case.f_tip)
    rows = per_row(
        lambda q, dq, a, f: r.inverse_dynamics(q, dq, a, gravity=g, f_tip=f), case.q, case.dq, case.ddq, case.f_tip
    )
    assert np.array_equal(batch, rows)


def test_batch_mass_matrix_equals_rows(case: Case) -> None:
    batch = case.robot.mass_matrix(case.q)
    assert batch.shape == (N_STATES, case.robot.dof, case.robot.dof)
    assert np.array_equal(batch, per_row(case.robot.mass_matrix, case.q))


def test_batch_forward_dynamics_equals_rows(case: Case) -> None:
    r, g = case.robot, case.gravity
    batch = r.forward_dynamics(case.q, case.dq, case.tau, g)
    assert batch.shape == (N_STATES, r.dof)
    assert np.array_equal(batch, per_row(lambda q, dq, t: r.forward_dynamics(q, dq, t, g), case.q, case.dq, case.tau))
    batch = r.forward_dynamics(case.q, case.dq, case.tau, g, case.f_tip)
    rows = per_row(lambda q, dq, t, f: r.forward_dynamics(q, dq, t, g, f), case.q, case.dq, case.tau, case.f_tip)
    assert np.array_equal(batch, rows)


# --- physics, no Pinocchio ----------------------------------------------------------------------


def test_mass_matrix_is_dtau_dddq(case: Case) -> None:
    """τ is affine in θ̈, so unit steps give the columns of M up to rounding."""
    r, g, n = case.robot, case.gravity, case.robot.dof
    tau0 = r.inverse_dynamics(case.q, case.dq, np.zeros_like(case.q), gravity=g)
    cols = [r.inverse_dynamics(case.q, case.dq, np.tile(e, (N_STATES, 1)), gravity=g) - tau0 for e in np.eye(n)]
    m_fd = np.stack(cols, axis=2)
    scale = np.maximum(1.0, np.abs(tau0).max(axis=1))
    err = np.abs(m_fd - r.mass_matrix(case.q)).max(axis=(1, 2)) / scale
    assert err.max() <= TOL_AFFINE, f"{case.spec.id}: ∂τ/∂θ̈ vs M: {err.max():.3e} at state {int(np.argmax(err))}"


def test_gravity_forces_are_dP_dq(case: Case) -> None:
    r, g, n = case.robot, case.gravity, case.robot.dof
    grad = np.stack(
        [(r.potential_energy(case.q + H * e, g) - r.potential_energy(case.q - H * e, g)) / (2 * H) for e in np.eye(n)],
        axis=1,
    )
    err = np.abs(grad - r.gravity_forces(case.q, g)).max()
    assert err <= TOL_FD, f"{case.spec.id}: ∂P/∂θ vs g: {err:.3e}"


def test_power_balance(case: Case) -> None:
    """τ·θ̇ = dE/dt, E = kinetic + potential, along θ(t) = θ + tθ̇ + ½t²θ̈ (so θ̇(t) = θ̇ + tθ̈)."""
    r, g = case.robot, case.gravity
    tau = r.inverse_dynamics(case.q, case.dq, case.ddq, gravity=g)
    power = np.einsum("ni,ni->n", tau, case.dq)

    def energy(t: float) -> np.ndarray:
        q = case.q + t * case.dq + 0.5 * t * t * case.ddq
        return r.kinetic_energy(q, case.dq + t * case.ddq) + r.potential_energy(q, g)

    de_dt = (energy(H) - energy(-H)) / (2 * H)
    scale = np.maximum(1.0, np.abs(tau * case.dq).sum(axis=1))
    err = np.abs(de_dt - power) / scale
    assert err.max() <= TOL_FD, f"{case.spec.id}: τ·θ̇ vs dE/dt: {err.max():.3e} at state {int(np.argmax(err))}"


def test_mdot_minus_2c_is_skew(case: Case) -> None:
    r = case.robot
    m_dot = mass_matrix_rate(case, case.q, case.dq, r.mass_matrix)
    c = r.coriolis_matrix(case.q, case.dq)
    s = m_dot - 2 * c
    err = np.abs(s + np.transpose(s, (0, 2, 1))).max(axis=(1, 2)) / np.maximum(1.0, np.abs(m_dot).max(axis=(1, 2)))
    assert err.max() <= TOL_FD, f"{case.spec.id}: Ṁ − 2C not skew: {err.max():.3e} at state {int(np.argmax(err))}"


def test_velocity_forces_from_coriolis_and_christoffel(case: Case) -> None:
    """c = C θ̇ = θ̇ᵀ Γ θ̇, C_ij = Σ_k Γ_ijk θ̇_k, Γ symmetric in (j, k)."""
    r = case.robot
    c_vec = r.velocity_forces(case.q, case.dq)
    c_mat = r.coriolis_matrix(case.q, case.dq)
    gamma = r.christoffel(case.q)
    assert gamma.shape == (N_STATES, r.dof, r.dof, r.dof)
    assert_rel(np.einsum("nij,nj->ni", c_mat, case.dq), c_vec, TOL_SELF, "C θ̇ vs c", case)
    assert_rel(np.einsum("nijk,nj,nk->ni", gamma, case.dq, case.dq), c_vec, TOL_SELF, "θ̇ᵀΓθ̇ vs c", case)
    assert_rel(np.einsum("nijk,nk->nij", gamma, case.dq), c_mat, TOL_SELF, "Σ_k Γ_ijk θ̇_k vs C", case)
    assert_rel(gamma, np.transpose(gamma, (0, 1, 3, 2)), TOL_SELF, "Γ_ijk vs Γ_ikj", case)


def test_christoffel_from_mass_matrix_derivatives(case: Case) -> None:
    """Γ_ijk = ½(∂M_ij/∂θ_k + ∂M_ik/∂θ_j − ∂M_jk/∂θ_i) (MR eq. 8.13), ∂M by central differences."""
    r, n = case.robot, case.robot.dof
    # d_m[:, i, j, k] = ∂M_ij/∂θ_k
    d_m = np.stack(
        [(r.mass_matrix(case.q + H * e) - r.mass_matrix(case.q - H * e)) / (2 * H) for e in np.eye(n)], axis=3
    )
    expected = 0.5 * (d_m + np.transpose(d_m, (0, 1, 3, 2)) - np.transpose(d_m, (0, 3, 1, 2)))
    err = np.abs(r.christoffel(case.q) - expected).max()
    assert err <= TOL_FD, f"{case.spec.id}: Γ vs ½(∂M) combination: {err:.3e}"
