"""Figures of each chapter's results, with matplotlib: ``pip install screwkit[plot]``.

Each function returns a :class:`matplotlib.figure.Figure` (made without pyplot, so nothing is shown
and no global state changes: save it with ``fig.savefig("out.png")``, or display it in a notebook),
with its axes labelled in SI units and its limits drawn as dashed lines:

- :func:`trajectory`: θ, θ̇, θ̈ and τ against time for a :func:`screwkit.time_optimal` or
  :func:`screwkit.simulate` result, the velocity and torque limits drawn, saturated stretches bold.
- :func:`phase_plane`: the (s, ṡ) plane of a time-optimal scaling, with the velocity limit curve.
- :func:`tracking_error`: the joint errors θ_d − θ of a simulated controller against its reference.
- :func:`ellipsoids`: the manipulability and force ellipsoids at the tool (MR §5.4), in 2D for a
  planar arm, in 3D otherwise.
- :func:`base_path`: a mobile base's path (x, y) with heading marks.
- :func:`capstone_error`: the six components of X_err over time, the capstone's plot.

matplotlib is imported by the first call, not by ``import screwkit.plot``.

>>> import numpy as np
>>> from screwkit import plot, robots
>>> fig = plot.ellipsoids(robots.load("planar_2r"), [0.3, 1.2])
>>> [ax.get_xlabel() for ax in fig.axes]
['x (m)']
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from screwkit import _core

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["base_path", "capstone_error", "ellipsoids", "phase_plane", "tracking_error", "trajectory"]

#: A torque within this fraction of its limit counts as saturated in :func:`trajectory`.
SATURATION = 0.995


def _figure(rows: int = 1, cols: int = 1, *, height: float = 3.0, **kw: Any) -> tuple[Figure, Any]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, height * rows), layout="constrained")
    return fig, fig.subplots(rows, cols, squeeze=False, **kw)


def _limit_lines(ax: Any, limits: Any, colors: list[Any], what: str) -> None:
    if limits is None:
        return
    lo, hi = limits
    labelled = False
    for j, c in enumerate(colors):
        for v in (lo[j], hi[j]):
            if np.isfinite(v):
                ax.axhline(v, color=c, linestyle="--", linewidth=0.8, label=None if labelled else f"{what} limit")
                labelled = True


def _bounds(x: Any, n: int) -> tuple[np.ndarray, np.ndarray] | None:
    if x is None:
        return None
    if isinstance(x, tuple) and len(x) == 2:
        return np.broadcast_to(np.asarray(x[0], float), (n,)), np.broadcast_to(np.asarray(x[1], float), (n,))
    hi = np.broadcast_to(np.abs(np.asarray(x, float)), (n,))
    return -hi, hi


def trajectory(result: Any, *, robot: _core.Robot | None = None, tau_limits: Any = None,
               dq_limits: Any = None) -> Figure:
    """θ, θ̇, θ̈ and τ against t for a time-optimal or simulated motion (anything with ``t``, ``q``,
    ``dq``, ``tau`` and, if it has it, ``ddq``; a simulation's θ̈ is differenced from θ̇).

    Limits: ``tau_limits`` and ``dq_limits`` as a number or (n,) (symmetric) or a (lower, upper)
    pair; by default the ``robot``'s ``effort_limits`` and ``velocity_limits`` where finite.
    Stretches where a torque is within 0.5 % of its limit are drawn bold (a time-optimal motion
    saturates one joint at every instant, MR §9.4)."""
    t, q, dq, tau = (np.asarray(getattr(result, k), dtype=float) for k in ("t", "q", "dq", "tau"))
    n = q.shape[1]
    ddq = getattr(result, "ddq", None)
    ddq = np.gradient(dq, t, axis=0) if ddq is None else np.asarray(ddq, dtype=float)
    t_tau = t[: len(tau)]
    if robot is not None:
        tau_limits = robot.effort_limits if tau_limits is None else tau_limits
        dq_limits = robot.velocity_limits if dq_limits is None else dq_limits
    tau_b, dq_b = _bounds(tau_limits, n), _bounds(dq_limits, n)
    fig, axes = _figure(4, 1, height=2.2, sharex=True)
    ax_q, ax_dq, ax_ddq, ax_tau = axes[:, 0]
    colors = [f"C{j}" for j in range(n)]
    for j in range(n):
        ax_q.plot(t, q[:, j], color=colors[j], label=f"joint {j + 1}")
        ax_dq.plot(t, dq[:, j], color=colors[j])
        ax_ddq.plot(t, ddq[:, j], color=colors[j])
        style = {"drawstyle": "steps-post"} if len(tau) < len(t) else {}
        ax_tau.plot(t_tau, tau[:, j], color=colors[j], **style)
        if tau_b is not None:
            lo, hi = tau_b[0][j], tau_b[1][j]
            sat = (tau[:, j] >= SATURATION * hi) | (tau[:, j] <= SATURATION * lo)
            if sat.any():
                ax_tau.plot(t_tau, np.where(sat, tau[:, j], np.nan), color=colors[j], linewidth=3.5, alpha=0.6,
                            label="saturated" if j == 0 else None, **style)
    _limit_lines(ax_dq, dq_b, colors, "velocity")
    _limit_lines(ax_tau, tau_b, colors, "torque")
    ax_q.set_ylabel("θ (rad)")
    ax_dq.set_ylabel("θ̇ (rad/s)")
    ax_ddq.set_ylabel("θ̈ (rad/s²)")
    ax_tau.set_ylabel("τ (N·m)")
    ax_tau.set_xlabel("t (s)")
    ax_q.legend(loc="upper right", fontsize="small", ncols=min(n, 4))
    for ax in (ax_dq, ax_tau):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize="small")
        ax.margins(y=0.15)
    for ax in axes[:, 0]:
        ax.grid(alpha=0.3)
    return fig


def phase_plane(result: Any) -> Figure:
    """The (s, ṡ) plane of a :func:`screwkit.time_optimal` result: the chosen ṡ(s) under the
    velocity limit curve ṡ_lim(s) (MR §9.4.1, Figures 9.11-9.13), s̈ marked bang-bang."""
    s, s_dot, s_lim = (np.asarray(getattr(result, k), dtype=float) for k in ("s", "s_dot", "s_dot_limit"))
    s_ddot = np.asarray(result.s_ddot, dtype=float)
    fig, axes = _figure(1, 1, height=4.0)
    ax = axes[0, 0]
    top = 1.3 * float(np.max(s_dot)) if np.max(s_dot) > 0 else 1.0
    finite = np.isfinite(s_lim)
    ax.plot(s[finite], np.minimum(s_lim[finite], 10 * top), "k--", label="velocity limit curve ṡ_lim(s)")
    ax.fill_between(s, np.where(finite, np.minimum(s_lim, 10 * top), 10 * top), 10 * top, color="0.85",
                    label="inadmissible")
    acc = s_ddot >= 0
    ax.plot(s, s_dot, color="C0", linewidth=2, label="ṡ(s)")
    ax.scatter(s[acc][:: max(1, len(s) // 60)], s_dot[acc][:: max(1, len(s) // 60)], s=8, color="C2",
               label="s̈ ≥ 0 (accelerating)", zorder=3)
    ax.scatter(s[~acc][:: max(1, len(s) // 60)], s_dot[~acc][:: max(1, len(s) // 60)], s=8, color="C3",
               label="s̈ < 0 (braking)", zorder=3)
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(0.0, top)
    ax.set_xlabel("s (path parameter, 0 to 1)")
    ax.set_ylabel("ṡ (1/s)")
    ax.set_title(f"time-optimal scaling: T = {float(result.duration):.3f} s")
    ax.legend(loc="upper right", fontsize="small")
    ax.grid(alpha=0.3)
    return fig


def _reference_at(reference: Any, t: np.ndarray) -> np.ndarray:
    if hasattr(reference, "q"):
        if hasattr(reference, "t"):
            rt = np.asarray(reference.t, dtype=float)
            rq = np.asarray(reference.q, dtype=float)
            return np.column_stack([np.interp(t, rt, rq[:, j]) for j in range(rq.shape[1])])
        reference = reference.q
    ref = np.asarray(reference, dtype=float)
    if ref.ndim == 1:
        return np.broadcast_to(ref, (len(t), len(ref)))
    if len(ref) < len(t):
        raise _core.ShapeError(f"reference: expected {len(t)} rows (one per simulated instant), got {len(ref)}")
    return ref[: len(t)]


def tracking_error(sim: Any, reference: Any) -> Figure:
    """θ_d − θ against t for a :func:`screwkit.simulate` result ``sim`` and its ``reference``:
    rows (N, n) at the simulated instants, a set point (n,), or a result with ``t`` and ``q``
    (a time-optimal motion, interpolated at the simulated instants)."""
    t, q = np.asarray(sim.t, dtype=float), np.asarray(sim.q, dtype=float)
    err = _reference_at(reference, t) - q
    fig, axes = _figure(1, 1, height=3.5)
    ax = axes[0, 0]
    for j in range(q.shape[1]):
        ax.plot(t, err[:, j], label=f"joint {j + 1}: max |e| = {np.abs(err[:, j]).max():.2e} rad")
    ax.axhline(0.0, color="k", linewidth=0.6)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("θ_d − θ (rad)")
    ax.set_title("tracking error")
    ax.legend(loc="upper right", fontsize="small")
    ax.grid(alpha=0.3)
    return fig


def _is_planar(screws: np.ndarray) -> bool:
    w, v = screws[:3], screws[3:]
    return bool(np.allclose(w[:2], 0.0) and np.allclose(v[2], 0.0))


def ellipsoids(robot: _core.Robot, q: Any, *, scale: float = 1.0) -> Figure:
    """The arm at q and its linear manipulability ellipsoid (semi-axes √λ_i of J_v J_vᵀ, in m/s
    per rad/s of joint speed) and force ellipsoid (N per N·m of joint torque) at the tool
    (MR §5.4), both drawn ``scale`` metres per unit about the tool; in the xy-plane for a planar
    arm (every ω along z), in 3D otherwise."""
    from screwkit.view._geometry import body_motions, book_chain

    q = np.asarray(q, dtype=float)
    S = np.asarray(robot.screws_space, dtype=float)
    chain = book_chain(S, robot.home)
    D = body_motions(S, q)
    pts = [np.zeros(3)] + [(D[i] @ np.r_[p, 1.0])[:3] for i, p in enumerate(chain.joint_points)]
    T = np.asarray(robot.fk(q), dtype=float)
    pts.append(T[:3, 3])
    arm = np.array(pts)
    J_v = T[:3, :3] @ np.asarray(robot.jacobian(q, frame="body"), dtype=float)[3:]  # tool velocity in {s}
    planar = _is_planar(S)
    J = J_v[:2] if planar else J_v
    A = J @ J.T
    lam, vecs = np.linalg.eigh(A)
    lam = np.maximum(lam, 0.0)
    with np.errstate(divide="ignore"):
        forces = 1.0 / np.sqrt(lam)
    kinds = [("manipulability (m/s per rad/s)", np.sqrt(lam), "C2"), ("force (N per N·m)", forces, "C3")]
    if planar:
        fig, axes = _figure(1, 1, height=5.0)
        ax = axes[0, 0]
        ax.plot(arm[:, 0], arm[:, 1], "-o", color="C1", linewidth=3, label="arm")
        a = np.linspace(0.0, 2 * np.pi, 200)
        for label, lengths, c in kinds:
            lengths = np.where(np.isfinite(lengths), lengths, np.nan)
            pts2 = vecs @ (np.vstack([np.cos(a), np.sin(a)]) * (scale * lengths)[:, None])
            ax.plot(T[0, 3] + pts2[0], T[1, 3] + pts2[1], color=c, label=f"{label}: {lengths.round(3).tolist()}")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    else:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(7.0, 6.0), layout="constrained")
        ax = fig.add_subplot(projection="3d")
        ax.plot(arm[:, 0], arm[:, 1], arm[:, 2], "-o", color="C1", linewidth=3, label="arm")
        u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 30), np.linspace(0, np.pi, 15))
        sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
        for label, lengths, c in kinds:
            finite = np.where(np.isfinite(lengths), lengths, np.nan)
            e = np.einsum("ij,jkl->ikl", vecs * (scale * finite), sphere)
            ax.plot_wireframe(T[0, 3] + e[0], T[1, 3] + e[1], T[2, 3] + e[2], color=c, linewidth=0.4,
                              label=f"{label}: {finite.round(3).tolist()}")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.set_aspect("equal")
    ax.set_title(f"{robot.name}: ellipsoids at the tool, q = {np.round(q, 3).tolist()}")
    ax.legend(loc="upper left", fontsize="small")
    return fig


def base_path(q: Any, *, every: int | None = None) -> Figure:
    """A mobile base's path: q (N, 3) chassis configurations (φ, x, y) (or the capstone's rows,
    whose first three are these), with an arrow for the heading φ every ``every`` rows."""
    q = np.asarray(q, dtype=float)
    if q.ndim != 2 or q.shape[1] < 3:
        raise _core.ShapeError(f"q: expected (N, 3) chassis configurations (φ, x, y), got {q.shape}")
    phi, x, y = q[:, 0], q[:, 1], q[:, 2]
    k = every or max(1, len(q) // 15)
    fig, axes = _figure(1, 1, height=5.0)
    ax = axes[0, 0]
    ax.plot(x, y, color="C0", label="path of the chassis frame {b}")
    ax.quiver(x[::k], y[::k], np.cos(phi[::k]), np.sin(phi[::k]), color="C1", angles="xy", width=0.004,
              label="heading φ")
    ax.plot(x[0], y[0], "go", label="start")
    ax.plot(x[-1], y[-1], "rs", label="end")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("base path from odometry")
    ax.legend(loc="best", fontsize="small")
    ax.grid(alpha=0.3)
    return fig


def capstone_error(result: Any, dt: float | None = None) -> Figure:
    """The six components of X_err = log(X⁻¹X_d)∨ over time for a capstone result (anything with
    ``X_err`` (N − 1, 6), or the array itself): the angular ones in rad, the linear ones in m."""
    from screwkit.mobile.capstone import TRAJECTORY_DT

    err = np.asarray(getattr(result, "X_err", result), dtype=float)
    t = np.arange(len(err)) * (TRAJECTORY_DT if dt is None else dt)
    fig, axes = _figure(2, 1, height=2.6, sharex=True)
    ax_w, ax_v = axes[:, 0]
    for j, name in enumerate(("ω_x", "ω_y", "ω_z")):
        ax_w.plot(t, err[:, j], label=name)
    for j, name in enumerate(("v_x", "v_y", "v_z")):
        ax_v.plot(t, err[:, 3 + j], label=name)
    ax_w.set_ylabel("angular X_err (rad)")
    ax_v.set_ylabel("linear X_err (m)")
    ax_v.set_xlabel("t (s)")
    ax_w.set_title("capstone: X_err = log(X⁻¹X_d)")
    for ax in (ax_w, ax_v):
        ax.axhline(0.0, color="k", linewidth=0.6)
        ax.legend(loc="upper right", fontsize="small", ncols=3)
        ax.grid(alpha=0.3)
    return fig


_SLICE_AXES = {"x": 0, "y": 1, "z": 2}


def reachability_slice(reach_map: Any, axis: str = "z", at: float | None = None, *,
                       value: str = "score") -> Figure:
    """A slice of a :class:`screwkit.studies.ReachabilityMap`: the layer of voxels whose centres lie
    nearest the plane ``axis`` = ``at`` (m; default: through the reach sphere's centre), coloured
    by ``value`` ("score", the fraction of orientations reached, on [0, 1]; or "manipulability",
    the best √det(J Jᵀ) there), with the reach sphere's outline. Voxels outside the sphere are
    left blank."""
    if axis not in _SLICE_AXES:
        raise _core.ScrewkitError(f"axis: expected 'x', 'y' or 'z', got {axis!r}")
    if value not in ("score", "manipulability"):
        raise _core.ScrewkitError(f"value: expected 'score' or 'manipulability', got {value!r}")
    a = _SLICE_AXES[axis]
    u, v = [i for i in range(3) if i != a]
    centers = np.asarray(reach_map.centers, dtype=float)
    voxel, c = float(reach_map.voxel), np.asarray(reach_map.sphere_center, dtype=float)
    plane = c[a] if at is None else float(at)
    if not np.isfinite(plane) or abs(plane - c[a]) > reach_map.sphere_radius:
        raise _core.ScrewkitError(f"at: {axis} = {at} m is outside the reach sphere "
                                  f"({c[a] - reach_map.sphere_radius:.3f} to {c[a] + reach_map.sphere_radius:.3f} m)")
    layer = c[a] + voxel * np.round((plane - c[a]) / voxel)
    sel = np.abs(centers[:, a] - layer) < 0.25 * voxel
    data = np.asarray(getattr(reach_map, value), dtype=float)[sel]
    iu = np.round((centers[sel, u] - c[u]) / voxel).astype(int)
    iv = np.round((centers[sel, v] - c[v]) / voxel).astype(int)
    n = int(np.floor(reach_map.sphere_radius / voxel))
    image = np.full((2 * n + 1, 2 * n + 1), np.nan)
    image[iv + n, iu + n] = data  # rows: the second in-plane axis, upwards
    fig, axes = _figure(height=6.0)
    ax = axes[0, 0]
    names = "xyz"
    half = (n + 0.5) * voxel
    vmax = 1.0 if value == "score" else (float(np.nanmax(image)) if np.any(image > 0) else 1.0)
    im = ax.imshow(image, origin="lower", cmap="viridis", vmin=0.0, vmax=vmax, interpolation="nearest",
                   extent=(c[u] - half, c[u] + half, c[v] - half, c[v] + half))
    t = np.linspace(0.0, 2.0 * np.pi, 200)
    r = np.sqrt(max(reach_map.sphere_radius**2 - (layer - c[a]) ** 2, 0.0))
    ax.plot(c[u] + r * np.cos(t), c[v] + r * np.sin(t), color="0.5", linewidth=0.8, linestyle="--",
            label="reach sphere")
    ax.set_xlabel(f"{names[u]} (m)")
    ax.set_ylabel(f"{names[v]} (m)")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize="small")
    label = "fraction of orientations reached" if value == "score" else "best manipulability √det(J Jᵀ)"
    fig.colorbar(im, ax=ax, label=label, shrink=0.8)
    ax.set_title(f"{reach_map.robot_name}: {axis} = {layer:.3f} m, {voxel * 100:g} cm voxels, "
                 f"{reach_map.orientations} orientations")
    return fig


__all__ += ["reachability_slice"]
