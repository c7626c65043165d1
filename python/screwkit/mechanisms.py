"""Chapter 2: mechanisms — the joint catalogue, Grübler's formula and Pfaffian constraints.

:data:`JOINTS` is MR Table 2.1: each joint letter with its freedoms f and the constraints
c = m − f it imposes between two planar (m = 3) or spatial (m = 6) bodies (``None``: no planar
version). :func:`dof` is Grübler's formula dof = m(N − 1 − J) + Σ fᵢ (MR eq. 2.4), with N counting the
ground. It holds **only when the joint constraints are independent**: an overconstrained
mechanism (a parallelogram with a redundant fifth link, a planar four-bar counted as a spatial one)
moves more than the formula says. :func:`pfaffian` tells holonomic from nonholonomic velocity
constraints A(q) q̇ = 0 (MR §2.4) by the Lie brackets of the vector fields they allow.

>>> from screwkit import mechanisms
>>> mechanisms.dof(4, "RRRR").dof                      # the four-bar linkage
1
>>> mechanisms.dof(14, "UPS" * 6, space="spatial").dof  # the Stewart-Gough platform
6
>>> mechanisms.JOINTS["U"]
Joint(letter='U', freedoms=2, planar_constraints=None, spatial_constraints=4)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from screwkit import _core

__all__ = ["JOINTS", "Joint", "Mobility", "Pfaffian", "dof", "pfaffian"]


class Joint(NamedTuple):
    """One row of MR Table 2.1."""

    letter: str
    freedoms: int
    planar_constraints: int | None
    spatial_constraints: int | None


JOINTS: dict[str, Joint] = {c: Joint(*_core.mechanisms_joint(c)) for c in "RPHCUS"}


class Mobility(NamedTuple):
    """Grübler's count dof = m(N − 1 − J) + Σ fᵢ, and its inputs.

    The count is the true number of degrees of freedom only if the joints' constraints are
    independent; dependent (redundant) constraints make the true value larger. ``int(result)`` is
    ``result.dof``.
    """

    dof: int
    m: int
    n_links: int
    n_joints: int
    freedoms: int

    def __int__(self) -> int:
        return self.dof

    @property
    def note(self) -> str:
        """What the number means."""
        return "Grübler's formula: exact only if the joint constraints are independent"


def dof(n_links: int, joints: str | Sequence[str | int], space: str = "planar") -> Mobility:
    """Grübler's formula (MR eq. 2.4) for ``n_links`` links (counting the ground) and ``joints``.

    ``joints`` is a string of letters (``"RRRP"``), or a sequence of letters and/or freedoms
    (``["U", "P", "S"]``, ``[1, 1, 2]``). ``space`` is ``"planar"`` (m = 3; only R and P joints)
    or ``"spatial"`` (m = 6). Raises :class:`screwkit.ScrewkitError` for an unknown letter, a
    spatial joint in a planar mechanism, or a freedom outside 1…m − 1.

    >>> dof(5, "RRRRRR").dof   # parallelogram + redundant link: the formula says 0, it moves (1)
    0
    """
    return Mobility(*_core.mechanisms_dof(n_links, joints, space))


class Pfaffian(NamedTuple):
    """The classification of k independent constraints A(q) q̇ = 0 at q."""

    n: int
    constraints: int
    holonomic: int
    nonholonomic: int
    #: rank of the Lie algebra of the allowed velocity fields (n − holonomic), None if k = n
    lie_rank: int | None
    #: the fields and brackets evaluated at q, as columns (None if k = n)
    vectors: NDArray[np.float64] | None


def pfaffian(
    A: Callable[[NDArray[np.float64]], ArrayLike],  # noqa: N803 - the book's A(q)
    q: ArrayLike,
    *,
    depth: int = _core.LIE_MAX_DEPTH,
    tol: float = _core.LIE_RANK_TOLERANCE,
) -> Pfaffian:
    """Tells how many of the Pfaffian constraints A(q) q̇ = 0 are holonomic at q (MR §2.4).

    ``A`` maps q (n,) to the (k, n) constraint matrix. The velocities allowed near q are spanned by
    the smooth fields gⱼ(q') = (I − A(q')⁺A(q')) nⱼ (nⱼ a null-space basis at q); holonomic
    constraints are n minus the rank of the Lie algebra these fields generate (brackets up to
    ``depth`` nested, by finite differences: see :func:`screwkit.mobile.lie_bracket`). An
    exception raised by ``A`` propagates.

    >>> import numpy as np
    >>> rolling = lambda q: [[0.0, np.sin(q[0]), -np.cos(q[0])]]   # the unicycle, q = (φ, x, y)
    >>> pfaffian(rolling, [0.3, 0.0, 0.0]).nonholonomic
    1
    """
    n, k, hol, nonhol, lie = _core.mechanisms_pfaffian(A, q, depth=depth, tol=tol)
    if lie is None:
        return Pfaffian(n, k, hol, nonhol, None, None)
    return Pfaffian(n, k, hol, nonhol, lie[0], lie[3])
