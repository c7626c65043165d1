"""Chapter 11: robot control and simulation.

- Controllers, with per-joint gain vectors (a number applies to every joint): :class:`PID`
  (with gravity compensation when given a model, MR eq. 11.36) and :class:`ComputedTorque`
  (MR eq. 11.35), both tracking a reference given per simulation step; the law itself as
  :func:`computed_torque`; task-space feedforward plus PI control as :class:`TaskSpacePI`
  (MR eq. 11.16).
- :func:`simulate`: the motion of a robot under constant torques, a torque table, a controller
  or any Python callable (t, q, dq) -> tau, integrated by "euler" (the book library's
  EulerStep), "semi-implicit-euler" or "rk4" at a fixed step, the torque held over each step.
- :func:`step`: one such step; :func:`step_derivatives`: its linearisation x' ≈ A x + B u (with
  x = (θ, θ̇), u = τ), exact, from the analytic derivatives of the forward dynamics, for LQR,
  iLQR and MPC; :func:`ilqr`: trajectory optimisation by iterative LQR under torque limits.

>>> import numpy as np
>>> from screwkit import control, robots
>>> ur5 = robots.load("ur5")
>>> run = control.simulate(ur5, np.zeros(6), np.zeros(6), ur5.gravity_forces(np.zeros(6)), 1e-3, 100)
>>> run.q.shape, run.tau.shape, bool(np.allclose(run.q, 0.0))
((101, 6), (100, 6), True)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from screwkit import _core

__all__ = ["DIVERGENCE_BOUND", "PID", "ComputedTorque", "SimulationResult", "TaskSpacePI", "computed_torque",
           "IlqrResult", "ilqr", "simulate", "step", "step_derivatives"]

#: Runs of at least this many steps show their progress on stderr when it is a terminal.
PROGRESS_MIN_STEPS = 20_000


@dataclass(frozen=True)
class PID:
    """PID control τ = K_p θ_e + K_i ∫θ_e dt + K_d θ̇_e (+ g̃(θ) from ``model`` if given),
    θ_e = θ_d − θ, tracking ``q_d`` ((steps, n), or a set point (n,)) and ``dq_d`` (default 0)."""

    kp: Any
    ki: Any
    kd: Any
    q_d: Any
    dq_d: Any = None
    model: _core.Robot | None = None
    model_gravity: Any = None


@dataclass(frozen=True)
class ComputedTorque:
    """Computed-torque control τ = M̃(θ)(θ̈_d + K_p θ_e + K_i ∫θ_e dt + K_d θ̇_e) + h̃(θ, θ̇)
    with the model ``model`` (default: the simulated robot itself) and its gravity
    ``model_gravity`` (default: the simulation's), tracking ``q_d``, ``dq_d``, ``ddq_d``
    (rows per step, or a set point). With an exact model the error obeys
    θ̈_e + K_d θ̇_e + K_p θ_e + K_i ∫θ_e = 0 (MR eq. 11.34)."""

    kp: Any
    ki: Any
    kd: Any
    q_d: Any
    dq_d: Any = None
    ddq_d: Any = None
    model: _core.Robot | None = None
    model_gravity: Any = None


def computed_torque(model: _core.Robot, q: Any, dq: Any, e_int: Any, q_d: Any, dq_d: Any, ddq_d: Any, kp: Any,
                    ki: Any, kd: Any, gravity: Any = (0.0, 0.0, -9.81)) -> np.ndarray:
    """The computed-torque law τ = M̃(θ)(θ̈_d + K_p θ_e + K_i e_int + K_d θ̇_e) + h̃(θ, θ̇) with the
    error integral e_int given (MR eq. 11.35), one Newton-Euler pass of ``model``."""
    return _core.computed_torque(model, q, dq, e_int, gravity, q_d, dq_d, ddq_d, kp, ki, kd)


class TaskSpacePI:
    """Task-space feedforward plus PI control (MR eq. 11.16):
    V_b = [Ad_{X⁻¹X_d}] V_d + K_p X_e + K_i ∫X_e dt with [X_e] = log(X⁻¹ X_d), commanding
    joint velocities θ̇ = J_b†(θ) V_b. Gains are numbers or per twist component (6,).

    >>> from screwkit import robots
    >>> ur5 = robots.load("ur5")
    >>> q = np.array([0.1, -1.0, 1.2, -0.5, 0.4, 0.3])
    >>> c = TaskSpacePI(kp=1.0, ki=0.0)
    >>> V_b, dq = c.command(ur5, q, ur5.fk(q), np.zeros(6), 0.01)
    >>> bool(np.allclose(dq, 0.0))
    True
    """

    def __init__(self, kp: Any, ki: Any) -> None:
        self.kp, self.ki = kp, ki
        self.integral = np.zeros(6)
        self.last_error = np.zeros(6)

    def command(self, robot: _core.Robot, q: Any, X_d: Any, V_d: Any, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(V_b, θ̇) at θ towards X_d moving with V_d (its body twist); accumulates ∫X_e."""
        V_b, X_err, dq, self.integral = _core.task_space_command(robot, q, X_d, V_d, self.kp, self.ki, self.integral,
                                                                 float(dt))
        self.last_error = X_err
        return V_b, dq


@dataclass(frozen=True)
class SimulationResult:
    """A simulated motion: ``t``, ``q``, ``dq`` at steps + 1 instants (row 0 the initial state)
    and ``tau`` (steps, n), row k the torque held over [t_k, t_{k+1}]. A run that diverged and
    was stopped (``on_divergence="stop"``) holds the rows up to the last finite state, and
    ``diverged_step`` the step at which the state blew up (None for a complete run)."""

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    tau: np.ndarray
    diverged_step: int | None = None


def step(robot: _core.Robot, q: Any, dq: Any, tau: Any, dt: float, integrator: str = "rk4", *,
         gravity: Any = None, f_tip: Any = None) -> tuple[np.ndarray, np.ndarray]:
    """One step of length ``dt`` from (q, dq) under the torques ``tau`` (held over the step), by
    forward dynamics and ``integrator`` ("euler", "semi-implicit-euler" or "rk4"), as each step
    of :func:`simulate`: returns (q', dq')."""
    return _core.integrate_step(robot, q, dq, tau, float(dt), integrator, gravity=gravity, f_tip=f_tip)


def step_derivatives(robot: _core.Robot, q: Any, dq: Any, tau: Any, dt: float, integrator: str = "rk4", *,
                     gravity: Any = None, f_tip: Any = None) -> tuple[np.ndarray, np.ndarray]:
    """The linearisation of :func:`step` about (q, dq, tau): (A, B) with A = ∂x'/∂x (2n, 2n) and
    B = ∂x'/∂τ (2n, n) for the stacked state x = (θ, θ̇), so that a small change of the state
    and the torques moves the next state by A δx + B δτ. Exact derivatives of the integrator's
    arithmetic (the chain rule through RK4's four stages), from the analytic derivatives of the
    forward dynamics (:meth:`Robot.forward_dynamics_derivatives`), not differences. Batches of
    states (…, n) give (…, 2n, 2n) and (…, 2n, n).

    >>> import numpy as np
    >>> from screwkit import control, robots
    >>> arm = robots.load("three_link")
    >>> A, B = control.step_derivatives(arm, np.zeros(3), np.zeros(3), np.ones(3), 0.01)
    >>> A.shape, B.shape
    ((6, 6), (6, 3))
    """
    return _core.step_derivatives(robot, q, dq, tau, float(dt), integrator, gravity=gravity, f_tip=f_tip)


@dataclass(frozen=True)
class IlqrResult:
    """What :func:`ilqr` found: the times ``t`` (N + 1,), the joint values ``q`` and velocities
    ``dq`` (N + 1, n), the torques ``tau`` (N, n) held over each step, the feedback gains
    ``gains`` (N, n, 2n) with which τ_k + K_k (x − x_k) keeps a perturbed run near the
    trajectory, the cost before the first iteration and after each accepted one (``costs``),
    the iterations run, and whether the cost stopped falling before ``max_iterations``
    (``converged``; a run that did not converge still returns its best trajectory)."""

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    tau: np.ndarray
    gains: np.ndarray
    costs: np.ndarray
    iterations: int
    converged: bool

    @property
    def cost(self) -> float:
        """The final cost."""
        return float(self.costs[-1])


def _per_entry(x: Any, size: int, what: str) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    return np.full(size, float(a)) if a.ndim == 0 else a


def ilqr(robot: _core.Robot, q0: Any, dq0: Any, q_goal: Any, steps: int, dt: float, *, dq_goal: Any = None,
         tau_init: Any = None, tau_limits: Any = None, state_weights: Any = 0.0, final_weights: Any = 1000.0,
         torque_weights: Any = 1e-2, integrator: str = "rk4", gravity: Any = None,
         max_iterations: int = 100, tolerance: float = 1e-6) -> IlqrResult:
    """Trajectory optimisation by iterative LQR with torque limits: the torques τ_0 … τ_{N−1}
    (``steps`` of them, each held over a step of ``dt`` by ``integrator``, as :func:`step`) that
    take (q0, dq0) towards the goal (q_goal, dq_goal, default at rest), minimising

        J = ½ Σ_k [(x_k − x_g)ᵀ Q (x_k − x_g) + τ_kᵀ R τ_k] + ½ (x_N − x_g)ᵀ Q_f (x_N − x_g)

    with x = (θ, θ̇) and the diagonal weights Q = ``state_weights``, Q_f = ``final_weights``
    (each a number or 2n entries, θ's then θ̇'s) and R = ``torque_weights`` (a number or n,
    positive), within ``tau_limits``: None, a number or n entries (symmetric, ±), or a pair
    (lower, upper) of n each. Each iteration linearises every step exactly
    (:func:`step_derivatives`, in parallel in the core), solves the Riccati recursion backwards
    with the torques at a limit held there (the clamped gains of Tassa, Mansard and Todorov,
    2014), and line-searches forwards; it stops when the cost falls by less than ``tolerance``
    relative, or after ``max_iterations`` (``converged`` says which). ``tau_init`` (steps, n) is
    the first guess (default: zeros). Runs in the core with the GIL released; Ctrl-C stops it.

    >>> import numpy as np
    >>> from screwkit import control, robots
    >>> pendulum = robots.load("planar_2r")  # two 1 m, 1 kg rods, turning about z
    >>> down, up = [-np.pi / 2, 0.0], [np.pi / 2, 0.0]
    >>> run = control.ilqr(pendulum, down, [0, 0], up, 200, 0.02, tau_limits=6.0, gravity=[0, -9.81, 0],
    ...                    max_iterations=300, tolerance=1e-8)
    >>> run.converged, bool(np.abs(run.q[-1] - up).max() < 0.05), float(np.abs(run.tau).max())
    (True, True, 6.0)
    """
    n = robot.dof
    steps = int(steps)
    if steps < 1:
        raise _core.ScrewkitError(f"steps: optimise at least one step, got {steps}")
    q_goal = np.asarray(q_goal, dtype=float)
    dq_goal = np.zeros(n) if dq_goal is None else np.asarray(dq_goal, dtype=float)
    if q_goal.shape != (n,) or dq_goal.shape != (n,):
        raise _core.ShapeError(f"q_goal, dq_goal: expected ({n},) each, got {q_goal.shape} and {dq_goal.shape}")
    if tau_limits is None:
        lo, hi = np.full(n, -np.inf), np.full(n, np.inf)
    elif isinstance(tau_limits, tuple) and len(tau_limits) == 2:
        lo, hi = (_per_entry(x, n, "tau_limits") for x in tau_limits)
    else:
        hi = np.abs(_per_entry(tau_limits, n, "tau_limits"))
        lo = -hi
    tau0 = np.zeros((steps, n)) if tau_init is None else np.asarray(tau_init, dtype=float)
    if tau0.shape != (steps, n):
        raise _core.ShapeError(f"tau_init: expected ({steps}, {n}), got {tau0.shape}")
    q, dq, tau, gains, costs, iterations, converged = _core.ilqr(
        robot, q0, dq0, np.concatenate([q_goal, dq_goal]), tau0, float(dt), integrator, gravity,
        _per_entry(state_weights, 2 * n, "state_weights"), _per_entry(final_weights, 2 * n, "final_weights"),
        _per_entry(torque_weights, n, "torque_weights"), lo, hi, int(max_iterations), float(tolerance))
    return IlqrResult(np.arange(steps + 1) * float(dt), q, dq, tau, gains, costs, int(iterations), bool(converged))


#: A joint value or velocity beyond this magnitude (or NaN, or infinite) counts as divergence.
DIVERGENCE_BOUND = 1e100


def simulate(robot: _core.Robot, q0: Any, dq0: Any, controller_or_torques: Any, dt: float, steps: int,
             integrator: str = "rk4", *, gravity: Any = None, progress: bool | None = None,
             on_divergence: str = "raise") -> SimulationResult:
    """Simulates ``steps`` steps of ``dt`` from (q0, dq0) under ``controller_or_torques``: a
    torque vector (n,) held throughout, a table (steps, n) with one row per step, a
    :class:`PID` or :class:`ComputedTorque` (the whole loop runs in the core), or a callable
    ``f(t, q, dq) -> tau`` called at the start of each step. ``integrator`` is "euler",
    "semi-implicit-euler" or "rk4". A long run (≥ ``PROGRESS_MIN_STEPS``) shows a tqdm bar on
    stderr when that is a terminal; ``progress`` forces it on or off. The loop still runs in the
    core with the GIL released; the core reports its steps to the bar about 200 times a run,
    and Ctrl-C stops it within about 20 ms (``KeyboardInterrupt``).

    A run whose state blows up (NaN, infinite, or beyond ``DIVERGENCE_BOUND``: huge gains, a step
    too large) raises :class:`screwkit.SimulationDivergedError` naming the step and the time,
    its ``result`` the run up to the last finite state; with ``on_divergence="stop"`` that
    partial result is returned instead (its ``diverged_step`` set)."""
    if on_divergence not in ("raise", "stop"):
        raise _core.ScrewkitError(f'on_divergence: expected "raise" or "stop", got {on_divergence!r}')
    try:
        return _simulate(robot, q0, dq0, controller_or_torques, dt, steps, integrator, gravity, progress)
    except _core.SimulationDivergedError as e:
        t, q, dq, tau = e.result
        e.result = SimulationResult(t, q, dq, tau, diverged_step=e.step)
        if on_divergence == "stop":
            return e.result
        raise


def _simulate(robot: _core.Robot, q0: Any, dq0: Any, controller_or_torques: Any, dt: float, steps: int,
              integrator: str, gravity: Any, progress: bool | None) -> SimulationResult:
    from screwkit._progress import bar, wanted  # on first use: import screwkit stays cheap

    show = wanted(progress, int(steps), PROGRESS_MIN_STEPS)
    c = controller_or_torques
    with bar(show, int(steps), "simulate", "step") as b:
        report = b.set if show else None
        if isinstance(c, (PID, ComputedTorque)):
            kind = "pid" if isinstance(c, PID) else "computed_torque"
            ddq_d = c.ddq_d if isinstance(c, ComputedTorque) else None
            t, q, dq, tau = _core.simulate_controlled(
                robot, q0, dq0, kind, c.kp, c.ki, c.kd, c.q_d, c.dq_d, ddq_d, float(dt), int(steps), integrator,
                gravity=gravity, model=c.model, model_gravity=c.model_gravity, progress=report)
        elif callable(c):
            t, q, dq, tau = _simulate_callable(robot, q0, dq0, c, float(dt), int(steps), integrator, gravity, b.update)
        else:
            t, q, dq, tau = _core.simulate_torques(robot, q0, dq0, c, float(dt), int(steps), integrator,
                                                   gravity=gravity, progress=report)
    return SimulationResult(t=t, q=q, dq=dq, tau=tau)


def _simulate_callable(robot: _core.Robot, q0: Any, dq0: Any, f: Callable[..., Any], dt: float, steps: int,
                       integrator: str, gravity: Any, advance: Callable[[int], None]) -> tuple[np.ndarray, ...]:
    if steps < 1:
        raise _core.ScrewkitError(f"steps: simulate at least one step, got {steps}")
    n = robot.dof
    q = np.zeros((steps + 1, n))
    dq = np.zeros((steps + 1, n))
    tau = np.zeros((steps, n))
    q[0], dq[0] = np.asarray(q0, dtype=float), np.asarray(dq0, dtype=float)
    for k in range(steps):
        tau[k] = np.asarray(f(k * dt, q[k].copy(), dq[k].copy()), dtype=float)
        try:
            q[k + 1], dq[k + 1] = _core.integrate_step(robot, q[k], dq[k], tau[k], dt, integrator, gravity=gravity)
            blew_up = not (np.all(np.abs(q[k + 1]) <= DIVERGENCE_BOUND)
                           and np.all(np.abs(dq[k + 1]) <= DIVERGENCE_BOUND))
        except _core.NonFiniteError:  # tau was finite: the state overflowed inside the step
            blew_up = bool(np.all(np.isfinite(tau[k])))
            if not blew_up:
                raise
        if blew_up:
            e = _core.SimulationDivergedError(
                f"the simulation diverged at step {k + 1} (t = {(k + 1) * dt} s): the state is no longer finite or "
                "exceeds 1e100; lower the gains or the time step")
            e.step, e.time = k + 1, (k + 1) * dt
            e.result = (np.arange(k + 1) * dt, q[:k + 1], dq[:k + 1], tau[:k])
            raise e
        advance(1)
    return np.arange(steps + 1) * dt, q, dq, tau
