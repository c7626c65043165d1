"""Chapter 6: inverse kinematics.

- :meth:`screwkit.Robot.ik`: the numerical solver for any robot — damped least squares
  (Levenberg-Marquardt, with damping that vanishes at the target so the last steps converge
  quadratically), revolute angles wrapped, every iterate inside the joint limits, seeded random
  restarts, a null-space pull toward a rest posture for redundant arms, and batches of targets in
  parallel. It returns an :class:`IkResult`; a target it cannot reach gives ``converged=False``
  with the best guess and its errors, and :meth:`IkResult.check` raises
  :class:`IkNotConvergedError` then.
- :meth:`screwkit.Robot.ik_all`: every closed-form solution for the geometries that have one
  (UR-type arms: up to 8; planar 2R and 3R arms), each checked by forward kinematics.
- :func:`planar_2r`, :func:`planar_3r`: the book's law-of-cosines solutions (MR §6.1.1).
- :func:`screwkit.mr.IKinBody`, :func:`screwkit.mr.IKinSpace`: the book's Newton-Raphson.

The errors are those of the book's body twist [V_b] = log(T_sb(θ)⁻¹ T_sd): ``error_omega`` = ‖ω_b‖
(rad) and ``error_v`` = ‖v_b‖ (m).

>>> import numpy as np
>>> from screwkit import robots
>>> ur5 = robots.load("ur5")
>>> T = ur5.fk([0.3, -1.2, 1.5, -0.5, 1.1, 0.2])
>>> r = ur5.ik(T)
>>> bool(r.converged), bool(np.allclose(ur5.fk(r.q), T, atol=1e-6))
(True, True)
>>> ur5.ik_all(T).shape                         # the UR5's 8 closed-form solutions
(8, 6)
>>> planar_2r(1.0, 1.0, 1.0, 1.0).round(6)      # elbow down, then elbow up
array([[ 0.      ,  1.570796],
       [ 1.570796, -1.570796]])
"""

from screwkit._core import IkNotConvergedError, IkResult
from screwkit._core import ik_planar_2r as planar_2r
from screwkit._core import ik_planar_3r as planar_3r

__all__ = ["IkNotConvergedError", "IkResult", "planar_2r", "planar_3r"]
