"""What the viewer needs of a robot, whatever kind it is: its parts (each fixed in one body), the
poses of its bodies at a configuration, its tool pose and its link frames. :class:`ArmModel` wraps a
:class:`screwkit.Robot` (URDF visuals, or the book's drawing); the youBot's is in ``_youbot.py``."""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from screwkit import _core, se3
from screwkit.view._geometry import Part, body_motions, book_chain, book_parts, joint_axes


class ArmModel:
    """A serial arm: body i moves with D_i(q) = exp([S_1]q_1) ⋯ exp([S_i]q_i)."""

    def __init__(self, robot: _core.Robot, urdf: str | os.PathLike[str] | None = None, base: str | None = None,
                 package_dirs: Sequence[str | os.PathLike[str]] = ()) -> None:
        self.robot = robot
        self.dof = robot.dof
        self.screws = np.asarray(robot.screws_space, dtype=float)
        self.home = np.asarray(robot.home, dtype=float)
        self.n_bodies = robot.dof + 1
        self.axes = joint_axes(self.screws)
        self.chain = book_chain(self.screws, self.home)
        points = [*self.chain.joint_points, self.home[:3, 3]]
        reach = max(float(np.linalg.norm(p)) for p in points)
        self.size = max(reach, 0.2)
        self.look_at = (0.0, 0.0, 0.35 * self.size)
        if urdf is not None:
            from screwkit.view._urdf import visual_parts

            self.parts: list[Part] = visual_parts(urdf, robot.joint_names, base, package_dirs)
        else:
            self.parts = book_parts(self.chain, scale=self.size / 0.8)
        # Link frame {i} at home, fixed in body i; the last, {n+1}, is the end-effector (in body n).
        try:
            homes = np.asarray(robot.link_poses(np.zeros(self.dof)), dtype=float)
        except _core.ScrewkitError:
            homes = np.array([np.eye(4) for _ in range(self.dof)] + [self.home])
        self.link_frames_home = [(min(i + 1, self.dof), T, f"{{{i + 1}}}") for i, T in enumerate(homes)]

    def initial(self) -> np.ndarray:
        return np.zeros(self.dof)

    def axis_body(self, i: int) -> int:
        """The body joint i + 1's axis is fixed in (the one before the joint)."""
        return i

    def check(self, q: Any) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape != (self.dof,):
            raise _core.ShapeError(f"q: expected ({self.dof},) joint values for {self.robot.name}, got {q.shape}")
        return q

    def bodies(self, q: np.ndarray) -> np.ndarray:
        """(n + 1, 4, 4): body i's motion from home; a part's pose is bodies[i] @ part.T_home."""
        return body_motions(self.screws, q)

    def tool(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(self.robot.fk(q), dtype=float)

    def tool_path(self, qs: np.ndarray) -> np.ndarray:
        return np.asarray(self.robot.fk(qs), dtype=float)[:, :3, 3]

    def ellipsoids(self, q: np.ndarray, part: str) -> list[tuple[str, np.ndarray, np.ndarray]]:
        """The manipulability and force ellipsoids at the tool (MR §5.4), from the body Jacobian,
        their axes turned into {s}: (name, axes (k, k) as columns, semi-axis lengths (k,))."""
        R_sb = self.tool(q)[:3, :3]
        out = []
        for name, e in (("manipulability", self.robot.manipulability(q, part=part, frame="body")),
                        ("force", self.robot.force_ellipsoid(q, part=part, frame="body"))):
            out.append((name, R_sb @ np.asarray(e.axes, dtype=float), np.asarray(e.lengths, dtype=float)))
        return out


def screws_from_body(M: np.ndarray, B: np.ndarray) -> np.ndarray:
    """S_i = [Ad_M] B_i (MR eq. 4.16), the space screws of a body-form list (6, n)."""
    return np.asarray(se3.adjoint(M), dtype=float) @ np.asarray(B, dtype=float)


__all__ = ["ArmModel", "screws_from_body"]
