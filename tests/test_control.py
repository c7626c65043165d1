"""Control and simulation (MR Chapter 11): integrators, energy, PID and computed torque against
the theory, task-space PI, and every way of giving torques to screwkit.simulate."""

import numpy as np
import pytest
import screwkit
from screwkit import control, robots, trajectory

UR5 = robots.load("ur5")
Q0 = np.array([0.0, -0.5, 0.8, 0.3, 1.0, 0.0])
ENERGY_RTOL = 1e-6


def energy(robot, q, dq):
    return robot.kinetic_energy(q, dq) + robot.potential_energy(q)


def test_free_swinging_ur5_conserves_energy_under_rk4():
    # 5 s at 1 ms from rest, every joint free: a violent tumble (the elbow turns more than 2π).
    run = screwkit.simulate(UR5, Q0, np.zeros(6), np.zeros(6), 1e-3, 5000, "rk4")
    e = energy(UR5, run.q, run.dq)
    k = UR5.kinetic_energy(run.q, run.dq)
    assert np.ptp(run.q[:, 2]) > 2 * np.pi
    # Relative to the largest kinetic energy reached (the energy that changed form), and to E(0).
    drift = np.abs(e - e[0]).max()
    assert drift <= ENERGY_RTOL * k.max() and drift <= ENERGY_RTOL * abs(e[0]), (drift, k.max(), e[0])


def test_euler_drifts_and_semi_implicit_euler_stays_bounded():
    runs = {name: screwkit.simulate(UR5, Q0, np.zeros(6), np.zeros(6), 1e-3, 1000, name)
            for name in ("euler", "semi-implicit-euler", "rk4")}
    drift = {name: np.abs(energy(UR5, r.q, r.dq) - energy(UR5, Q0, np.zeros(6))).max() for name, r in runs.items()}
    assert drift["rk4"] < drift["semi-implicit-euler"] < drift["euler"]
    with pytest.raises(screwkit.ScrewkitError, match="integrator"):
        screwkit.simulate(UR5, Q0, np.zeros(6), np.zeros(6), 1e-3, 10, "leapfrog")


def test_every_torque_source_gives_the_same_motion():
    tau = UR5.gravity_forces(Q0) * 0.7
    steps = 50
    a = screwkit.simulate(UR5, Q0, np.zeros(6), tau, 1e-3, steps)
    b = screwkit.simulate(UR5, Q0, np.zeros(6), np.tile(tau, (steps, 1)), 1e-3, steps)
    c = screwkit.simulate(UR5, Q0, np.zeros(6), lambda t, q, dq: tau, 1e-3, steps)
    for r in (b, c):
        np.testing.assert_allclose(r.q, a.q, atol=1e-14)
        np.testing.assert_allclose(r.tau, a.tau, atol=1e-14)
    assert a.t.shape == (steps + 1,) and a.q.shape == (steps + 1, 6) and a.tau.shape == (steps, 6)
    with pytest.raises(screwkit.ShapeError):
        screwkit.simulate(UR5, Q0, np.zeros(6), np.zeros((steps - 1, 6)), 1e-3, steps)


def test_a_long_run_shows_progress(capfd):
    # A tqdm bar, fed from inside the core's loop (GIL released between reports).
    screwkit.simulate(UR5, Q0, np.zeros(6), np.zeros(6), 1e-3, 200, progress=True)
    err = capfd.readouterr().err
    assert "simulate: 100%" in err and "200/200" in err
    pid = control.PID(kp=10.0, ki=1.0, kd=1.0, q_d=Q0)
    quiet = screwkit.simulate(UR5, Q0, np.zeros(6), pid, 1e-3, 1000, progress=False)
    loud = screwkit.simulate(UR5, Q0, np.zeros(6), pid, 1e-3, 1000, progress=True)
    assert "1000/1000" in capfd.readouterr().err
    np.testing.assert_array_equal(quiet.q, loud.q)  # reporting changes nothing
    screwkit.simulate(UR5, Q0, np.zeros(6), lambda t, q, dq: np.zeros(6), 1e-3, 20, progress=True)
    assert "20/20" in capfd.readouterr().err
    screwkit.simulate(UR5, Q0, np.zeros(6), np.zeros(6), 1e-3, 200)  # not a terminal: quiet
    assert capfd.readouterr().err == ""


def test_pid_with_gravity_compensation_reaches_its_set_point():
    goal = Q0 + 0.2
    # Per-joint gains scaled by each joint's inertia, a triple pole at −10 rad/s:
    # (s + 10)³ = s³ + 30s² + 300s + 1000.
    m = np.diag(UR5.mass_matrix(goal))
    kp, kd, ki = 300.0 * m, 30.0 * m, 1000.0 * m
    pid = control.PID(kp=kp, ki=ki, kd=kd, q_d=goal, model=UR5)
    run = screwkit.simulate(UR5, Q0, np.zeros(6), pid, 1e-3, 4000)
    np.testing.assert_allclose(run.q[-1], goal, atol=1e-4)
    # Without the gravity model a plain PD settles off the set point.
    pd = control.PID(kp=kp, ki=0.0, kd=kd, q_d=goal)
    sag = screwkit.simulate(UR5, Q0, np.zeros(6), pd, 1e-3, 4000).q[-1] - goal
    assert np.abs(sag).max() > 1e-2


def quintic_reference(q_start, q_end, T, dt):
    steps = round(T / dt)
    s, sd, sdd = trajectory.quintic(T)(np.arange(steps + 1) * dt)
    d = np.asarray(q_end) - np.asarray(q_start)
    return steps, q_start + np.outer(s, d), np.outer(sd, d), np.outer(sdd, d)


def scaled_model(robot, mass_scale):
    return screwkit.Robot.from_screws(robot.home, robot.screws_space, link_frames=robot.link_frames,
                                      inertias=robot.inertias * mass_scale)


def predicted_error(robot, model, q_d, dq_d, ddq_d, kp, ki, kd, dt):
    """The tracking error the theory predicts to first order (MR §11.4.1): with τ =
    M̃(θ̈_d + K_p e + K_i ∫e + K_d ė) + h̃ and the robot's M θ̈ + h = τ, linearised about the
    reference, ë + A (K_d ė + K_p e + K_i ∫e) = (I − A) θ̈_d − M⁻¹(h̃ − h) with A = M⁻¹M̃, all at
    (θ_d, θ̇_d). Integrated by RK4 (the terms interpolated linearly between samples)."""
    M = robot.mass_matrix(q_d)
    A = np.linalg.solve(M, model.mass_matrix(q_d))
    dh = (model.inverse_dynamics(q_d, dq_d, np.zeros_like(q_d))
          - robot.inverse_dynamics(q_d, dq_d, np.zeros_like(q_d)))
    d = ddq_d - np.einsum("kij,kj->ki", A, ddq_d) - np.linalg.solve(M, dh[..., None])[..., 0]

    def f(k, x):  # x = (∫e, e, ė) at sample k (fractional: interpolated)
        lo = min(int(k), len(d) - 2)
        w = k - lo
        Ak, dk = (1 - w) * A[lo] + w * A[lo + 1], (1 - w) * d[lo] + w * d[lo + 1]
        i, e, de = x
        return np.array([e, de, dk - Ak @ (kd * de + kp * e + ki * i)])

    x = np.zeros((3, robot.dof))
    out = [x[1].copy()]
    for k in range(len(d) - 1):
        k1 = f(k, x)
        k2 = f(k + 0.5, x + dt / 2 * k1)
        k3 = f(k + 0.5, x + dt / 2 * k2)
        k4 = f(k + 1, x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(x[1].copy())
    return np.array(out)


def test_computed_torque_with_model_error_tracks_with_the_predicted_error():
    dt = 2e-4  # the torque is held over each step: a lag of O(dt) on top of the model error
    q_end = Q0 + np.array([0.8, -0.6, 0.7, 0.5, -0.4, 0.9])
    steps, q_d, dq_d, ddq_d = quintic_reference(Q0, q_end, 1.0, dt)
    kp, ki, kd = np.full(6, 100.0), np.full(6, 20.0), np.full(6, 20.0)
    # The exact model: the error stays at the integration level.
    exact = control.ComputedTorque(kp, ki, kd, q_d, dq_d, ddq_d)
    run = screwkit.simulate(UR5, Q0, np.zeros(6), exact, dt, steps)
    exact_err = np.abs(run.q - q_d).max()
    assert exact_err < 1e-4
    # A model with every inertia 10% too large and gravity 5% too weak.
    model = scaled_model(UR5, 1.1)
    ct = control.ComputedTorque(kp, ki, kd, q_d, dq_d, ddq_d, model=model, model_gravity=[0, 0, -0.95 * 9.81])
    run = screwkit.simulate(UR5, Q0, np.zeros(6), ct, dt, steps)
    err = q_d - run.q
    # The prediction, with h̃ evaluated under the model's gravity g̃. Measured: max |e| ≈ 1e-2 rad,
    # the prediction within 2% of it, the exact model's error (the hold over each step) 5e-5.
    pred = predicted_error(UR5, _WithGravity(model, [0, 0, -0.95 * 9.81]), q_d, dq_d, ddq_d, kp, ki, kd, dt)
    assert np.abs(err).max() > 100 * exact_err  # the model error dominates
    np.testing.assert_allclose(err, pred, atol=0.05 * np.abs(pred).max())


class _WithGravity:
    """A model robot whose inverse dynamics use its own gravity vector."""

    def __init__(self, robot, gravity):
        self.robot, self.gravity, self.dof = robot, gravity, robot.dof

    def mass_matrix(self, q):
        return self.robot.mass_matrix(q)

    def inverse_dynamics(self, q, dq, ddq):
        return self.robot.inverse_dynamics(q, dq, ddq, gravity=self.gravity)


def test_computed_torque_law_matches_its_formula():
    q, dq = Q0, np.full(6, 0.3)
    q_d, dq_d, ddq_d, e_int = Q0 + 0.1, np.full(6, 0.2), np.full(6, -0.5), np.full(6, 0.01)
    kp, ki, kd = np.arange(1.0, 7.0), np.full(6, 2.0), np.full(6, 3.0)
    tau = control.computed_torque(UR5, q, dq, e_int, q_d, dq_d, ddq_d, kp, ki, kd)
    v = ddq_d + kp * (q_d - q) + ki * e_int + kd * (dq_d - dq)
    np.testing.assert_allclose(tau, UR5.mass_matrix(q) @ v + UR5.inverse_dynamics(q, dq, np.zeros(6)), atol=1e-10)


def test_task_space_pi_drives_the_end_effector_to_a_moving_goal():
    dt = 0.01
    q = np.array([0.1, -1.0, 1.2, -0.5, 0.8, 0.3])
    goal = UR5.fk(q + np.array([0.3, 0.2, -0.2, 0.1, 0.2, -0.3]))
    c = control.TaskSpacePI(kp=np.full(6, 6.0), ki=9.0)  # a double pole at −3 rad/s
    for _ in range(500):
        _, dq = c.command(UR5, q, goal, np.zeros(6), dt)
        q = q + dq * dt
    assert np.linalg.norm(c.last_error) < 1e-3
    np.testing.assert_allclose(UR5.fk(q), goal, atol=2e-3)
