"""The book library's dynamics, written out in numpy, for Mlist entries that are not transformations.

``screwkit.mr`` builds a :class:`screwkit.Robot` from the book's lists (Mlist, Glist, Slist) and
runs the core. A link frame M_{i-1,i} printed with a few decimals is no rigid transformation, the
core refuses it, and the book library still answers: its Newton-Euler passes (MR §8.3.2,
eq. 8.50-8.56) are arithmetic on the matrices as given. :class:`BookChain` is that arithmetic, with
the methods of :class:`screwkit.Robot` that ``screwkit.mr`` calls, so the dynamics functions give
the book's numbers for such lists too (with a :class:`screwkit.NotARotationWarning`).

The derived quantities follow the book's definitions: M(θ) column by column from inverse dynamics
with unit accelerations (eq. 8.57), c, g and Jᵀ F_tip from inverse dynamics with the other terms
zero, θ̈ = M⁻¹(τ − c − g − Jᵀ F_tip), and Euler steps.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from screwkit import _core
from screwkit import _mr_book as book

Array = NDArray[np.float64]


def _ad(V: Array) -> Array:
    """[ad_V] (MR eq. 8.38)."""
    out = np.zeros((6, 6))
    out[:3, :3] = book.skew(V[:3])
    out[3:, :3] = book.skew(V[3:])
    out[3:, 3:] = book.skew(V[:3])
    return out


class BookChain:
    """The book's lists, checked for shapes and finite numbers, with the book's dynamics."""

    def __init__(self, Mlist: Any, Glist: Any, Slist: Any) -> None:  # noqa: N803 - the book's names
        try:
            screws = np.asarray(Slist, dtype=float)
        except (TypeError, ValueError) as e:
            raise _core.ShapeError("Slist: expected an array of shape (6, n)") from e
        if screws.ndim != 2 or screws.shape[0] != 6 or screws.shape[1] == 0:
            raise _core.ShapeError(f"Slist: expected shape (6, n), got {screws.shape}")
        n = screws.shape[1]
        self.n = n
        self.screws = book.finite(screws, (6, n), "Slist")
        self.frames = book.finite(Mlist, (n + 1, 4, 4), "Mlist")
        self.inertias = book.finite(Glist, (n, 6, 6), "Glist")

    def _vector(self, x: Any, what: str, size: int | None = None) -> Array:
        return book.finite(x, (self.n if size is None else size,), what)

    @book.quiet
    def _rnea(self, q: Array, dq: Array, ddq: Array, g: Array, f_tip: Array) -> Array:
        n, S, M, G = self.n, self.screws, self.frames, self.inertias
        A = np.zeros((6, n))
        ad_t = [np.zeros((6, 6))] * (n + 1)
        V = np.zeros((6, n + 1))
        dV = np.zeros((6, n + 1))
        dV[3:, 0] = -g
        ad_t[n] = book.adjoint(book.trans_inv(M[n]))
        m_i = np.eye(4)
        for i in range(n):
            m_i = m_i @ M[i]
            A[:, i] = book.adjoint(book.trans_inv(m_i)) @ S[:, i]
            twist = -A[:, i] * q[i]
            step = book.exp6_as_mr(np.r_[np.c_[book.skew(twist[:3]), twist[3:]], np.zeros((1, 4))])
            ad_t[i] = book.adjoint(step @ book.trans_inv(M[i]))
            V[:, i + 1] = ad_t[i] @ V[:, i] + A[:, i] * dq[i]
            dV[:, i + 1] = ad_t[i] @ dV[:, i] + A[:, i] * ddq[i] + _ad(V[:, i + 1]) @ A[:, i] * dq[i]
        F = f_tip.copy()
        tau = np.zeros(n)
        for i in range(n - 1, -1, -1):
            F = ad_t[i + 1].T @ F + G[i] @ dV[:, i + 1] - _ad(V[:, i + 1]).T @ (G[i] @ V[:, i + 1])
            tau[i] = F @ A[:, i]
        return book.result(tau, "InverseDynamics")

    def inverse_dynamics(self, q: Any, dq: Any, ddq: Any, *, gravity: Any, f_tip: Any = None) -> Array:
        a = np.asarray(q, dtype=float)
        g = book.finite(gravity, (3,), "g")
        if a.ndim == 2:  # a trajectory, one state per row
            rows = a.shape[0]
            dqs, ddqs = (book.finite(x, (rows, self.n), name) for x, name in ((dq, "dthetamat"), (ddq, "ddthetamat")))
            tips = np.zeros((rows, 6)) if f_tip is None else book.finite(f_tip, (rows, 6), "Ftipmat")
            qs = book.finite(a, (rows, self.n), "thetamat")
            return np.array([self._rnea(qs[k], dqs[k], ddqs[k], g, tips[k]) for k in range(rows)])
        tip = np.zeros(6) if f_tip is None else book.finite(f_tip, (6,), "Ftip")
        return self._rnea(self._vector(q, "thetalist"), self._vector(dq, "dthetalist"),
                          self._vector(ddq, "ddthetalist"), g, tip)

    def mass_matrix(self, q: Any) -> Array:
        q = self._vector(q, "thetalist")
        zero = np.zeros(self.n)
        return np.column_stack([self._rnea(q, zero, e, np.zeros(3), np.zeros(6)) for e in np.eye(self.n)])

    def velocity_forces(self, q: Any, dq: Any) -> Array:
        return self._rnea(self._vector(q, "thetalist"), self._vector(dq, "dthetalist"), np.zeros(self.n),
                          np.zeros(3), np.zeros(6))

    def gravity_forces(self, q: Any, *, gravity: Any) -> Array:
        zero = np.zeros(self.n)
        return self._rnea(self._vector(q, "thetalist"), zero, zero, book.finite(gravity, (3,), "g"), np.zeros(6))

    def end_effector_forces(self, q: Any, f_tip: Any) -> Array:
        zero = np.zeros(self.n)
        return self._rnea(self._vector(q, "thetalist"), zero, zero, np.zeros(3), book.finite(f_tip, (6,), "Ftip"))

    @book.quiet
    def forward_dynamics(self, q: Any, dq: Any, tau: Any, *, gravity: Any, f_tip: Any = None) -> Array:
        q, dq = self._vector(q, "thetalist"), self._vector(dq, "dthetalist")
        tip = np.zeros(6) if f_tip is None else book.finite(f_tip, (6,), "Ftip")
        rhs = (self._vector(tau, "taulist") - self.velocity_forces(q, dq) - self.gravity_forces(q, gravity=gravity)
               - self.end_effector_forces(q, tip))
        try:
            return book.result(np.linalg.solve(self.mass_matrix(q), rhs), "ForwardDynamics")
        except np.linalg.LinAlgError as e:
            raise _core.ScrewkitError("ForwardDynamics: the mass matrix is singular for these lists") from e

    def simulate(self, q: Any, dq: Any, taumat: Any, dt: float, *, gravity: Any, f_tips: Any = None,
                 substeps: int = 1) -> tuple[Array, Array]:
        """The book's ForwardDynamicsTrajectory: row 0 is the initial state, then intRes Euler steps
        of dt/intRes under each row of torques but the last."""
        taus = np.asarray(taumat, dtype=float)
        rows = taus.shape[0] if taus.ndim == 2 else -1
        taus = book.finite(taus, (rows, self.n), "taumat")
        tips = np.zeros((rows, 6)) if f_tips is None else book.finite(f_tips, (rows, 6), "Ftipmat")
        theta, dtheta = self._vector(q, "thetalist"), self._vector(dq, "dthetalist")
        thetas, dthetas = [theta], [dtheta]
        h = dt / substeps
        for k in range(rows - 1):
            for _ in range(substeps):
                ddtheta = self.forward_dynamics(theta, dtheta, taus[k], gravity=gravity, f_tip=tips[k])
                theta, dtheta = theta + h * dtheta, dtheta + h * ddtheta
            thetas.append(theta)
            dthetas.append(dtheta)
        return np.array(thetas), np.array(dthetas)

    def computed_torque(self, q: Any, dq: Any, eint: Any, g: Any, qd: Any, dqd: Any, ddqd: Any, kp: float,
                        ki: float, kd: float) -> Array:
        """The book's ComputedTorque: M(θ)(Kp e + Ki (eint + e) + Kd ė) + τ_ID(θ, θ̇, θ̈_d)."""
        q, dq = self._vector(q, "thetalist"), self._vector(dq, "dthetalist")
        e = self._vector(qd, "thetalistd") - q
        de = self._vector(dqd, "dthetalistd") - dq
        feedback = kp * e + ki * (self._vector(eint, "eint") + e) + kd * de
        return self.mass_matrix(q) @ feedback + self.inverse_dynamics(q, dq, ddqd, gravity=g)


def simulate_control(robot: Any, model: Any, q: Any, dq: Any, g: Any, gtilde: Any, f_tips: Any, qd: Any, dqd: Any,
                     ddqd: Any, kp: float, ki: float, kd: float, dt: float, substeps: int) -> tuple[Array, Array]:
    """The book's SimulateControl loop (without its plot), for robots and models of which one at
    least is a :class:`BookChain`; a :class:`screwkit.Robot` answers the same calls."""
    refs = [np.asarray(x, dtype=float) for x in (qd, dqd, ddqd)]
    rows = refs[0].shape[0] if refs[0].ndim == 2 else -1
    n = len(np.asarray(q))
    qd, dqd, ddqd = (book.finite(x, (rows, n), name) for x, name in zip(
        refs, ("thetamatd", "dthetamatd", "ddthetamatd"), strict=True))
    tips = np.zeros((rows, 6)) if f_tips is None else book.finite(f_tips, (rows, 6), "Ftipmat")
    theta, dtheta = np.asarray(q, dtype=float).copy(), np.asarray(dq, dtype=float).copy()
    eint = np.zeros(n)
    taus, thetas = [], []
    h = dt / substeps
    for k in range(rows):
        if isinstance(model, BookChain):
            tau = model.computed_torque(theta, dtheta, eint, gtilde, qd[k], dqd[k], ddqd[k], kp, ki, kd)
        else:
            tau = _core.computed_torque(model, theta, dtheta, eint, gtilde, qd[k], dqd[k], ddqd[k], kp, ki, kd,
                                        book_integral=True)
        for _ in range(substeps):
            ddtheta = robot.forward_dynamics(theta, dtheta, tau, gravity=g, f_tip=tips[k])
            theta, dtheta = theta + h * dtheta, dtheta + h * ddtheta
        taus.append(tau)
        thetas.append(theta)
        eint = eint + dt * (qd[k] - theta)
    return np.array(taus), np.array(thetas)
