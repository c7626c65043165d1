"""The tour ``screwkit demo`` prints (``make demo``): Chapters 2 to 13 on the built-in robots, and its
figures. Moved here from ``screwkit/__main__.py`` as it was."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def _show(label: str, a: object) -> None:
    rounded = np.round(np.asarray(a, dtype=float), 4) + 0.0  # + 0.0 turns −0.0 into 0.0
    text = np.array2string(rounded, precision=4, suppress_small=True, max_line_width=100)
    lines = text.splitlines()
    print(f"  {label:<28}{lines[0]}")
    for line in lines[1:]:
        print(" " * 30 + line)


def demo() -> None:
    """A short tour: a screw motion, its exponential, logarithm and adjoint (Chapter 3)."""
    from screwkit import se3, so3

    print("screwkit demo — Chapter 3: a screw motion\n")
    q, s, h, theta = [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.1, np.pi / 2
    S = se3.screw_axis(q, s, h)
    print(f"A screw through q = {q} along s = {s} with pitch h = {h} m/rad, turned θ = π/2:")
    _show("screw axis S = (ω, v)", S)
    T = se3.exp(S * theta)
    _show("T = exp([S]θ)", T)
    _show("log T = Sθ", se3.log(T))
    print(f"  {'round trip ‖log T − Sθ‖':<28}{np.linalg.norm(se3.log(T) - S * theta):.1e}")
    _show("[Ad_T]", se3.adjoint(T))
    F_b = np.array([0.0, 0.0, 0.0, 0.0, 0.0, -9.81])
    _show("wrench F_b → F_s", se3.transform_wrench(T, F_b))
    _show("rotation as roll-pitch-yaw", so3.to_rpy(T[:3, :3]))
    _show("rotation as a quaternion", so3.to_quaternion(T[:3, :3]))
    batch = np.random.default_rng(0).normal(size=(100_000, 6))
    Ts = se3.exp(batch)
    print(f"\nA batch: se3.exp of {len(batch):,} random twists → {Ts.shape}; "
          f"every one a rigid motion: {bool(np.all(se3.is_transform(Ts)))}")


def demo_robot() -> None:
    """Chapters 4-5 on the embedded default robot, the UR5: pose, Jacobian, manipulability."""
    from screwkit import robots

    ur5 = robots.load("ur5")
    q = np.array([0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0])
    print(f"\nChapters 4-5: the built-in UR5 ({ur5.dof} joints) at q = {np.round(q, 4).tolist()}")
    _show("end-effector pose T_sb", ur5.fk(q))
    _show("space Jacobian J_s", ur5.jacobian(q))
    e = ur5.manipulability(q, part="linear", frame="body")
    _show("linear ellipsoid semi-axes", e.lengths)
    print(f"  {'μ1 (isotropy)':<28}{e.isotropy:.4f}")
    print(f"  {'μ2 (condition number)':<28}{e.condition:.4f}")
    print(f"  {'μ3 (volume)':<28}{e.volume:.4f}")
    print(f"  {'singular here?':<28}{bool(ur5.is_singular(q))} (and at the wrist singularity θ5 = 0: "
          f"{bool(ur5.is_singular(np.r_[q[:4], 0.0, q[5]]))})")
    _show("τ for 10 N down at the tool", ur5.joint_torques(q, [0, 0, 0, 0, 0, -10.0], frame="space"))


def demo_ik() -> None:
    """Chapter 6 on the UR5: a numerical solve, then every closed-form solution."""
    import time

    from screwkit import robots

    ur5 = robots.load("ur5")
    T_sd = ur5.fk([0.3, -1.2, 1.5, -0.5, 1.1, 0.2])
    print("\nChapter 6: inverse kinematics of the UR5 for the target pose T_sd")
    _show("target T_sd", T_sd)
    start = time.perf_counter()
    r = ur5.ik(T_sd)
    took = time.perf_counter() - start
    print(f"  {'Robot.ik (damped, limits)':<28}converged={r.converged} in {r.iterations} iterations, "
          f"{r.attempts} attempt(s), {took * 1e6:.0f} µs")
    print(f"  {'errors ‖ω_b‖, ‖v_b‖':<28}{r.error_omega:.1e} rad, {r.error_v:.1e} m")
    _show("q", r.q)
    sols = ur5.ik_all(T_sd)
    print(f"  {'Robot.ik_all (closed form)':<28}{len(sols)} solutions, each checked by FK:")
    for k, q in enumerate(sols):
        err = np.abs(ur5.fk(q) - T_sd).max()
        print(f"  {'':<28}{k + 1}. {np.array2string(np.round(q, 4) + 0.0, precision=4, suppress_small=True)}"
              f"  (FK error {err:.0e})")


def demo_dynamics() -> None:
    """Chapter 8 on the UR5: mass matrix, gravity torques, and one step of forward dynamics."""
    from screwkit import robots

    ur5 = robots.load("ur5")
    q = np.array([0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0])
    dq = np.zeros(6)
    print("\nChapter 8: the UR5's dynamics at the same configuration, gravity (0, 0, −9.81) m/s²")
    _show("mass matrix M(θ)", ur5.mass_matrix(q))
    g = ur5.gravity_forces(q)
    _show("gravity torques g(θ) (N·m)", g)
    tau = 0.5 * g  # half the torque that would hold the arm still
    ddq = ur5.forward_dynamics(q, dq, tau)
    _show("θ̈ under τ = g/2 (rad/s²)", ddq)
    dt = 0.01
    print(f"  {'after one 10 ms Euler step':<28}θ = {np.round(q + dt * dq, 4).tolist()}, "
          f"θ̇ = {np.round(dq + dt * ddq, 4).tolist()}")


def demo_trajectory() -> tuple[Any, Any, Any, np.ndarray]:
    """Chapters 9 and 11 on the UR5: a time-optimal move, tracked by computed-torque control."""
    import screwkit
    from screwkit import control, robots, trajectory

    ur5 = robots.load("ur5")
    # Two tool poses, each reached by inverse kinematics (the second from the first, so the arm
    # takes the nearby solution).
    T_start = ur5.fk([0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0])
    T_end = ur5.fk([1.2, -1.0, 1.9, -2.0, -1.2, 0.8])
    q_start = ur5.ik(T_start).check().q
    q_end = ur5.ik(T_end, q_start).check().q
    limits = np.array([150.0, 150.0, 150.0, 28.0, 28.0, 28.0])  # the UR5's rated joint torques (N·m)
    # and the joint speeds within the UR5's rated 3.15 rad/s, which the figure draws as its limits
    best = screwkit.time_optimal(ur5, trajectory.joint_line(q_start, q_end), -limits, limits,
                                 dq_max=ur5.velocity_limits)
    print("\nChapters 9 and 11: a time-optimal UR5 move along the joint-space line, tracked by computed torque")
    _show("from θ = ik(T_start)", q_start)
    _show("to θ = ik(T_end)", q_end)
    print(f"  {'time-optimal duration':<28}{best.duration:.4f} s under |τ| ≤ {limits.tolist()} N·m, "
          f"|θ̇| ≤ {ur5.velocity_limits[0]} rad/s")
    _show("peak |τ| / limit", np.abs(best.tau).max(axis=0) / limits)
    # The motion resampled at the 1 ms control rate (and held at the goal for 0.2 s after), then tracked
    # with a model 10% heavier than the robot.
    dt = 1e-3
    t = np.arange(0.0, best.duration + 0.2, dt)
    ref = [np.column_stack([np.interp(t, best.t, x[:, j]) for j in range(ur5.dof)])
           for x in (best.q, best.dq, best.ddq)]
    ref[1][t > best.duration] = ref[2][t > best.duration] = 0.0  # at rest at the goal
    inertias = ur5.inertias
    assert inertias is not None  # the built-in UR5 has them
    model = screwkit.Robot.from_screws(ur5.home, ur5.screws_space, link_frames=ur5.link_frames,
                                       inertias=inertias * 1.1)
    # Gains per (s + 20)³ = s³ + 60s² + 1200s + 8000: a triple pole at −20 rad/s.
    ct = control.ComputedTorque(kp=1200.0, ki=8000.0, kd=60.0, q_d=ref[0], dq_d=ref[1], ddq_d=ref[2], model=model)
    run = screwkit.simulate(ur5, q_start, np.zeros(6), ct, dt, len(t) - 1)
    err = np.abs(run.q - ref[0])
    print(f"  {'simulated':<28}{len(t) - 1} RK4 steps of 1 ms, model inertias 10% too large")
    _show("max tracking error (rad)", err.max(axis=0))
    print(f"  {'‖θ − θ_end‖ 0.2 s after':<28}{np.linalg.norm(run.q[-1] - q_end):.2e} rad")
    return ur5, best, run, ref[0]


def demo_optimal_control() -> Any:
    """Beyond the book: the derivatives of the dynamics, and iLQR swinging a double pendulum up."""
    from screwkit import control, robots

    ur5 = robots.load("ur5")
    q = np.array([0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0])
    dtau_dq, dtau_ddq, _ = ur5.inverse_dynamics_derivatives(q, np.full(6, 0.5), np.zeros(6))
    print("\nBeyond the book: derivatives of the dynamics, and trajectory optimisation by iLQR")
    print(f"  {'UR5 ∂τ/∂θ, ∂τ/∂θ̇':<28}analytic, {dtau_dq.shape} each; ‖∂τ/∂θ̇‖ at θ̇ = 0.5: "
          f"{np.linalg.norm(dtau_ddq):.4f}")
    pendulum = robots.load("planar_2r")
    g = [0.0, -9.81, 0.0]  # in the plane of the joints: a double pendulum
    run = control.ilqr(pendulum, [-np.pi / 2, 0.0], [0.0, 0.0], [np.pi / 2, 0.0], 200, 0.02, tau_limits=6.0,
                       gravity=g, max_iterations=300, tolerance=1e-8)
    print(f"  {'double pendulum swing-up':<28}|τ| ≤ 6 N·m (holding it level takes 19.62): "
          f"converged={run.converged} in {run.iterations} iterations")
    _show("θ after 4 s (goal π/2, 0)", run.q[-1])
    return run


def demo_mobile() -> None:
    """Chapters 2 and 13: Grübler's count of a Stewart-Gough platform, and mecanum odometry along a square."""
    from screwkit import mechanisms, mobile

    print("\nChapter 2: the Stewart-Gough platform, 14 links (with the ground) and six UPS legs")
    m = mechanisms.dof(14, "UPS" * 6, space="spatial")
    print(f"  {'6(14 − 1 − 18) + 6·6':<28}dof = {m.dof} ({m.note})")
    base = mobile.mecanum_base(0.0475, 0.235, 0.15)
    print("\nChapter 13: the youBot's mecanum base drives a 1 m square by odometry, V_b = F Δθ on SE(2)")
    _show("F = H(0)⁺", base.F)
    r, lw = 0.0475, 0.235 + 0.15
    forward, left = np.full(4, 1.0 / r), np.array([-1.0, 1.0, -1.0, 1.0]) / r  # 1 m each
    turn = np.array([-1.0, 1.0, 1.0, -1.0]) * (np.pi / 2) * lw / r            # +π/2 in place
    q = np.zeros(3)
    for label, dtheta in [("1 m forward", forward), ("1 m left (strafing)", left), ("1 m back", -forward),
                          ("1 m right", -left)]:
        q = base.odometry(q, dtheta)
        _show(f"{label} → q", q)
    q = np.zeros(3)
    for _ in range(4):
        q = base.odometry(base.odometry(q, forward), turn)
    _show("4 × (1 m, turn π/2) → q", q)
    arc = base.odometry(np.zeros(3), forward + turn)  # both at once: a quarter circle of radius 2/π
    _show("1 m turning π/2 at once → q", arc)
    _show("  the arc: (π/2, 2/π, 2/π)", [np.pi / 2, 2 / np.pi, 2 / np.pi])


def demo_figures(folder: Path, ur5: Any, best: Any, run: Any, reference: np.ndarray, swing: Any) -> list[Path]:
    """The demo's figures as PNG files in ``folder``: the time-optimal move, its phase plane, the
    tracking error of computed torque, the iLQR swing-up, the UR5's and a planar arm's ellipsoids,
    the capstone's base path and X_err."""
    from screwkit import plot, robots
    from screwkit.mobile import capstone

    folder.mkdir(parents=True, exist_ok=True)
    pick = capstone.pick_and_place()
    q = np.array([0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0])
    figures = {
        "trajectory": plot.trajectory(best, robot=ur5),
        "phase_plane": plot.phase_plane(best),
        "tracking_error": plot.tracking_error(run, reference),
        "ilqr_swing_up": plot.trajectory(swing, tau_limits=6.0),
        "ellipsoids": plot.ellipsoids(ur5, q, scale=0.3),
        "ellipsoids_planar": plot.ellipsoids(robots.load("planar_3r"), [0.4, 0.9, -0.6], scale=0.5),
        "base_path": plot.base_path(pick.configs),
        "capstone_error": plot.capstone_error(pick),
    }
    paths = []
    for name, fig in figures.items():
        paths.append(folder / f"{name}.png")
        fig.savefig(paths[-1], dpi=90)
    return paths


def demo_outputs(folder: Path, results: tuple[Any, Any, Any, np.ndarray, Any]) -> None:
    """Writes the figures (when matplotlib is there) and says how to open the viewer."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("\nFigures: pip install screwkit[plot] to have the demo draw them.")
    else:
        paths = demo_figures(folder, *results)
        print(f"\nFigures: {len(paths)} PNG files in {folder.resolve()}/ ({', '.join(p.name for p in paths)})")
    print("The robot in your browser (pip install screwkit[view]): screwkit view ur5, screwkit view path/to.urdf,\n"
          "or screwkit capstone youbot.csv && screwkit view --capstone youbot.csv")


def run(figures: Path) -> None:
    """The whole tour, then its figures in ``figures``."""
    demo()
    demo_robot()
    demo_ik()
    demo_dynamics()
    results = demo_trajectory()
    swing = demo_optimal_control()
    demo_mobile()
    demo_outputs(figures, (*results, swing))
