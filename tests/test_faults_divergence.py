"""Divergence: a simulation that blows up raises SimulationDivergedError (a ScrewkitError) naming
the step and the time, with the partial result attached, instead of returning arrays of NaN;
on_divergence="stop" returns the partial result."""

from __future__ import annotations

import numpy as np
import pytest
import screwkit
from screwkit import control, robots

UR5 = robots.load("ur5")
Q0 = np.full(6, 0.3)


def _runs() -> dict[str, tuple[object, float, str]]:
    """Ways to blow a simulation up: huge gains, a step far too large, a huge constant torque,
    and the same through a Python callable."""
    return {
        "huge gains": (control.PID(kp=1e9, ki=0.0, kd=1e7, q_d=np.zeros(6)), 1e-2, "rk4"),
        "computed torque, step too large": (control.ComputedTorque(kp=400.0, ki=0.0, kd=40.0, q_d=np.zeros(6)),
                                            0.5, "euler"),
        "huge torque": (np.full(6, 1e12), 1.0, "euler"),
        "callable": (lambda t, q, dq: -1e9 * q - 1e7 * dq, 1e-2, "rk4"),
    }


@pytest.mark.parametrize("name", list(_runs()))
def test_a_run_that_blows_up_raises_with_where_and_the_partial_result(name: str) -> None:
    torques, dt, integrator = _runs()[name]
    steps = 400
    with pytest.raises(screwkit.SimulationDivergedError) as info:
        control.simulate(UR5, Q0, np.zeros(6), torques, dt, steps, integrator)
    e = info.value
    assert isinstance(e, screwkit.ScrewkitError)
    assert 1 <= e.step < steps
    assert e.time == pytest.approx(e.step * dt)
    assert f"step {e.step}" in str(e) and "diverged" in str(e)
    part = e.result
    assert isinstance(part, control.SimulationResult) and part.diverged_step == e.step
    # rows up to the last finite state, the state of step e.step left out
    assert part.t.shape == (e.step,) and part.q.shape == (e.step, 6) and part.dq.shape == (e.step, 6)
    assert part.tau.shape == (e.step - 1, 6)
    for x in (part.t, part.q, part.dq, part.tau):
        assert np.all(np.isfinite(x))
    assert np.array_equal(part.q[0], Q0)
    assert np.allclose(part.t, np.arange(e.step) * dt)

    stopped = control.simulate(UR5, Q0, np.zeros(6), torques, dt, steps, integrator, on_divergence="stop")
    assert stopped.diverged_step == e.step
    assert np.array_equal(stopped.q, part.q) and np.array_equal(stopped.tau, part.tau)


def test_the_partial_rows_are_the_full_runs_rows() -> None:
    # Up to the divergence, the stopped run is the run itself: the same rows as a shorter run.
    torques, dt, integrator = np.full(6, 1e3), 0.02, "euler"
    stopped = control.simulate(UR5, Q0, np.zeros(6), torques, dt, 4000, integrator, on_divergence="stop")
    k = stopped.diverged_step
    assert k is not None and k > 2
    short = control.simulate(UR5, Q0, np.zeros(6), torques, dt, k - 1, integrator)
    assert short.diverged_step is None
    assert np.array_equal(short.q, stopped.q) and np.array_equal(short.dq, stopped.dq)


def test_a_stable_run_is_untouched_and_bad_options_are_refused() -> None:
    pid = control.PID(kp=100.0, ki=1.0, kd=20.0, q_d=np.zeros(6), model=UR5)
    run = control.simulate(UR5, Q0, np.zeros(6), pid, 1e-3, 500, on_divergence="stop")
    assert run.diverged_step is None and run.q.shape == (501, 6) and np.all(np.isfinite(run.q))
    with pytest.raises(screwkit.ScrewkitError, match="on_divergence"):
        control.simulate(UR5, Q0, np.zeros(6), pid, 1e-3, 5, on_divergence="ignore")


def test_the_native_entry_point_raises_too() -> None:
    from screwkit import _core

    with pytest.raises(_core.SimulationDivergedError) as info:
        _core.simulate_torques(UR5, Q0, np.zeros(6), np.full(6, 1e12), 1.0, 100, "euler")
    t, q, dq, tau = info.value.result
    assert info.value.step == len(t) and q.shape == (len(t), 6) and tau.shape == (len(t) - 1, 6)
