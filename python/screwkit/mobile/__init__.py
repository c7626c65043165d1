"""Chapter 13: wheeled mobile robots — bases, odometry, mobile manipulation, controllability.

Chassis configurations are q = (φ, x, y) and planar body twists V_b = (ω_bz, v_bx, v_by), as in the
book. Every base (:class:`WheeledBase`) has ``H0`` (m, 3): wheel speeds u = H(0) V_b (MR eq. 13.5),
``H(phi)`` (u = H(φ) q̇), ``F = H0⁺`` (3, m), the odometry matrix, and ``odometry(q, dtheta)``: the
body twist V_b = F Δθ integrated exactly on SE(2) (MR §13.4). Build bases with
:func:`mecanum_base` (the youBot's layout), :func:`omni_base` (three omniwheels),
:func:`omnidirectional` (any wheels), :func:`diff_drive` and :func:`car`.
:class:`MobileManipulator` adds an arm: ``jacobian(theta)`` is J_e = [J_base J_arm] (MR §13.5);
:func:`youbot` is the course's KUKA youBot, and :mod:`screwkit.mobile.capstone` its pick and place.
:func:`lie_bracket` and :func:`lie_algebra_rank` test controllability of driftless systems
(MR §13.3.2).

>>> import numpy as np
>>> from screwkit import mobile
>>> base = mobile.mecanum_base(0.0475, 0.235, 0.15)
>>> q = base.odometry([0.0, 0.0, 0.0], [-1.0, 1.0, -1.0, 1.0])   # wheels turned 1 rad: sideways
>>> bool(np.allclose(q, [0.0, 0.0, 0.0475]))
True
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from screwkit import _core
from screwkit._core import LIE_MAX_DEPTH, LIE_RANK_TOLERANCE, MobileManipulator, WheeledBase

__all__ = [
    "LIE_MAX_DEPTH",
    "LIE_RANK_TOLERANCE",
    "LieRank",
    "MobileManipulator",
    "WheeledBase",
    "car",
    "diff_drive",
    "lie_algebra_rank",
    "lie_bracket",
    "mecanum_base",
    "omni_base",
    "omnidirectional",
    "youbot",
]

VectorField = Callable[[NDArray[np.float64]], ArrayLike]


def mecanum_base(r: float, l: float, w: float) -> WheeledBase:  # noqa: E741 - the book's l
    """Four mecanum wheels of radius r at (±l, ±w) in the youBot layout (MR eq. 13.10).

    Wheels 1-4 are front-left, front-right, rear-right, rear-left; H(0) =
    (1/r)[[−l−w, 1, −1], [l+w, 1, 1], [l+w, 1, −1], [−l−w, 1, 1]].
    """
    return WheeledBase.mecanum(r, l, w)


def omni_base(r: float, d: float) -> WheeledBase:
    """Three omniwheels of radius r at distance d from the centre, 120° apart (MR eq. 13.9)."""
    return WheeledBase.omni(r, d)


def diff_drive(r: float, d: float) -> WheeledBase:
    """A diff-drive: wheels of radius r at (0, ±d), left then right (MR §13.3.1)."""
    return WheeledBase.diff_drive(r, d)


def car(r: float, d: float, wheelbase: float, max_steer: float) -> WheeledBase:
    """A car: the rear axle of a diff-drive plus front wheels ``wheelbase`` ahead, steered by |ψ| ≤ max_steer.

    H0, F and odometry are the rear axle's; ``car_twist(v, psi)`` gives V_b = (v tan ψ/ℓ, v, 0).
    """
    return WheeledBase.car(r, d, wheelbase, max_steer)


def omnidirectional(positions: ArrayLike, betas: ArrayLike, gammas: ArrayLike, radii: ArrayLike) -> WheeledBase:
    """An omnidirectional base from its wheels (MR eq. 13.5, Figure 13.5).

    ``positions`` (m, 2): the wheels (x_i, y_i) in {b}; ``betas`` (m,): driving directions β_i;
    ``gammas`` (m,): roller angles γ_i (0 omniwheel, ±π/4 mecanum); ``radii``: (m,) or one radius.
    Raises :class:`screwkit.ScrewkitError` unless H(0) has rank 3.
    """
    # One radius for every wheel is spread here; every other value goes to the core as given, whose
    # conversion refuses what is not an array of real numbers with a ScrewkitError naming it.
    if _real_number(radii):
        try:
            m = len(betas)  # type: ignore[arg-type]
        except TypeError:
            m = 1  # betas is not a sequence: the core refuses it
        radii = np.full(m, float(radii))  # type: ignore[arg-type]
    return WheeledBase.omnidirectional(positions, betas, gammas, radii)


def _real_number(x: object) -> bool:
    """True for one real number (a Python or numpy integer or float, or a 0-d array of one), not a bool."""
    if isinstance(x, np.ndarray):
        return x.ndim == 0 and x.dtype.kind in "iuf"
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)


def youbot() -> MobileManipulator:
    """The course's KUKA youBot: mecanum base r = 0.0475, l = 0.235, w = 0.15, and its 5-joint arm.

    T_b0 = (I, (0.1662, 0, 0.0026)), M_0e = (I, (0.033, 0, 0.6546)), chassis 0.0963 m up, and the
    body screws of the course's capstone page.
    """
    return _core.mobile_youbot()


def lie_bracket(g1: VectorField, g2: VectorField, q: ArrayLike, *, step: float | None = None) -> NDArray[np.float64]:
    """The Lie bracket ``[g1, g2](q) = (∂g2/∂q) g1 − (∂g1/∂q) g2`` (MR §13.3.2) of two vector fields.

    ``g1``, ``g2`` map q (n,) to (n,). Derivatives are central finite differences along the other
    field (four evaluations in all), step ``step``·max(1, ‖q‖∞), by default ε^(1/3) ≈ 6e-6, which
    gives a relative error of about 1e-10 for smooth fields. An exception raised by a field
    propagates.

    >>> import numpy as np
    >>> drive = lambda q: [0.0, np.cos(q[0]), np.sin(q[0])]   # the unicycle, q = (φ, x, y)
    >>> turn = lambda q: [1.0, 0.0, 0.0]
    >>> np.round(lie_bracket(drive, turn, [0.0, 0.0, 0.0]), 9) + 0.0   # sideways: (0, sin φ, −cos φ)
    array([ 0.,  0., -1.])
    """
    return _core.mobile_lie_bracket(g1, g2, q, step=step)


class LieRank(NamedTuple):
    """The Lie algebra rank test at q: ``controllable`` when ``rank == n``."""

    rank: int
    n: int
    #: the rank after the fields alone, then after each depth of brackets
    rank_by_depth: list[int]
    #: the fields and brackets evaluated at q, as columns
    vectors: NDArray[np.float64]

    @property
    def controllable(self) -> bool:
        """Rank n: small-time locally controllable at q (Chow's theorem)."""
        return self.rank == self.n


def lie_algebra_rank(
    fields: Sequence[VectorField],
    q: ArrayLike,
    *,
    depth: int = LIE_MAX_DEPTH,
    tol: float = LIE_RANK_TOLERANCE,
) -> LieRank:
    """The Lie algebra rank test for the driftless system q̇ = Σ gᵢ(q) uᵢ at q (MR §13.3.2).

    The rank of the fields and their iterated brackets [gᵢ, gⱼ], [gᵢ, [gⱼ, g_k]], … up to ``depth``
    nested brackets (at most :data:`LIE_MAX_DEPTH` = 3), stopping at rank n. Brackets of depth d
    use finite differences of step ε^(1/(d+2)), relative error about ε^(2/(d+2)) (≈ 5e-11, 1.5e-8,
    5e-7); ``tol`` is relative to the largest singular value.
    """
    rank, n, by_depth, vectors = _core.mobile_lie_algebra_rank(fields, q, depth=depth, tol=tol)
    return LieRank(rank, n, list(by_depth), vectors)


def __getattr__(name: str) -> object:
    # `screwkit.mobile.capstone` loads on first use (after a bare `import screwkit`).
    if name == "capstone":
        import importlib

        return importlib.import_module("screwkit.mobile.capstone")
    raise AttributeError(f"module 'screwkit.mobile' has no attribute {name!r}")
