"""Chapter 11: robot control and simulation.

- Controllers, with per-joint gain vectors (a number applies to every joint): :class:`PID`
  (with gravity compensation when given a model, MR eq. 11.36) and :class:`ComputedTorque`
  (MR eq. 11.35), both tracking a reference given per simulation step; the law itself as
  :func:`computed_torque`; task-space feedforward plus PI control as :class:`TaskSpacePI`
  (MR eq. 11.16).
- :func:`simulate`: the motion of a robot under constant torques, a torque table, a controller
  or any Python callable (t, q, dq) -> tau, integrated by "euler" (the book library's
  EulerStep), "semi-implicit-euler" or "rk4" at a fixed step, the torque held over each step.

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
           "simulate"]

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
