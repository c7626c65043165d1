"""The capstone's youBot for the viewer: chassis box, four mecanum wheels (with rollers, so their
turning shows), the 5-joint arm drawn as the book draws a chain, a gripper and the cube.

Configurations are the course's: (φ, x, y, θ1 … θ5, wheel 1 … 4) and, in a CSV row, the gripper
state (0 open, 1 closed). The cube rests at ``cube`` (default the course's T_sc,initial) and rides
in the gripper from the row where the gripper closes until the row where it opens.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from screwkit import _core
from screwkit.view._geometry import Part, body_motions, book_chain, book_parts, frame_along, joint_axes
from screwkit.view._models import screws_from_body

CHASSIS = (0.50, 0.24, 0.08)  # length, width, height of the chassis box (m)
CUBE_SIDE = 0.05
WHEEL_HALF_TRACK = 0.15  # the course's w (m)
GRASP_DISTANCE = 0.1  # a closing gripper takes the cube if its centre is this near the tool (m)
#: The course's wheel layout: front-left, front-right, rear-right, rear-left at (±l, ±w).
WHEEL_SIGNS = ((1, 1), (1, -1), (-1, -1), (-1, 1))


def _rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    T = np.eye(4)
    T[:3, :3] = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    return T


def _at(p: Any) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


class YoubotModel:
    """Bodies: 0 chassis, 1-4 wheels, 5 the arm's base {0}, 6-10 arm links 1-5, 11 gripper, 12 cube."""

    ARM0, GRIPPER, CUBE = 5, 11, 12

    def __init__(self, robot: _core.MobileManipulator, cube: Any = None) -> None:
        import trimesh

        from screwkit.mobile import capstone

        self.robot = robot
        self.dof = 12
        self.n_bodies = 13
        self.size = 0.9
        self.look_at = (0.45, -0.4, 0.15)
        self.camera = (1.4, -1.5, 0.8)
        self.T_b0 = np.asarray(robot.T_b0, dtype=float)
        self.M = np.asarray(robot.M_0e, dtype=float)
        self.screws = screws_from_body(self.M, robot.B_list)  # in {0}
        self.axes = joint_axes(self.screws)
        self.chain = book_chain(self.screws, self.M)
        # H(0)'s first row is (1/r)(−l−w, 1, −1) (MR eq. 13.10): r and l + w; the course's w = 0.15 m.
        H0 = np.asarray(robot.base.H0, dtype=float)
        self.r = 1.0 / abs(H0[0, 1])
        lw = abs(H0[0, 0]) * self.r
        self._w = min(WHEEL_HALF_TRACK, lw / 2)
        self._l = lw - self._w
        h = float(robot.chassis_height)
        self.wheel_centers = [np.array([sx * self._l, sy * self._w, self.r - h]) for sx, sy in WHEEL_SIGNS]
        dark, grey = (50, 50, 55), (120, 120, 125)
        parts = [Part(0, trimesh.creation.box(extents=CHASSIS), _at((0.0, 0.0, -CHASSIS[2] / 2)), (240, 170, 40),
                      "chassis")]
        for k, c in enumerate(self.wheel_centers):
            hub = trimesh.creation.cylinder(radius=0.7 * self.r, height=0.045)
            parts.append(Part(1 + k, hub, frame_along(np.array([0.0, 1.0, 0.0]), c), dark, f"wheel{k + 1}"))
            for j in range(6):  # rollers at 45° to the axle, as on a mecanum wheel
                a = 2 * np.pi * j / 6
                radial = np.array([np.cos(a), 0.0, np.sin(a)])
                tilt = np.array([0.0, 1.0, 0.0]) + (1 if (k % 2 == 0) else -1) * np.cross(radial, [0.0, 1.0, 0.0])
                roller = trimesh.creation.capsule(height=0.04, radius=0.012)
                parts.append(Part(1 + k, roller, frame_along(tilt, c + 0.82 * self.r * radial), grey,
                                  f"wheel{k + 1}_roller{j}"))
        for p in book_parts(self.chain, scale=0.9, link_color=(255, 140, 0), joint_color=(40, 40, 45)):
            parts.append(Part(self.ARM0 + p.body, p.mesh, p.T_home, p.color, p.name))
        for side in (-1, 1):  # two fingers along the tool's z
            finger = trimesh.creation.box(extents=(0.01, 0.015, 0.045))
            parts.append(Part(self.GRIPPER, finger, _at((0.0, side * 0.025, -0.0225)), dark, f"finger{side}"))
        parts.append(Part(self.GRIPPER, trimesh.creation.box(extents=(0.02, 0.07, 0.015)), _at((0.0, 0.0, -0.05)),
                          dark, "palm"))
        parts.append(Part(self.CUBE, trimesh.creation.box(extents=(CUBE_SIDE,) * 3), np.eye(4), (200, 30, 30), "cube"))
        self.parts = parts
        self.cube_home = np.asarray(capstone.TSC_INITIAL if cube is None else cube, dtype=float)
        self.cube = self.cube_home.copy()
        self.grasp: np.ndarray | None = None  # T_ec while the gripper holds the cube
        # The frames a user of the course knows: the chassis {b}, the arm's base {0}, the gripper {e}.
        self.link_frames_home = [(0, np.eye(4), "{b}"), (self.ARM0, np.eye(4), "{0}"), (self.ARM0 + 5, self.M, "{e}")]

    def initial(self) -> np.ndarray:
        from screwkit.mobile import capstone

        return np.r_[capstone.CONFIG_INITIAL, 0.0]

    def axis_body(self, i: int) -> int:
        return self.ARM0 + i

    def check(self, q: Any) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape not in ((12,), (13,)):
            raise _core.ShapeError(f"q: expected a youBot configuration of 12 or 13 values, got {q.shape}")
        return q if len(q) == 13 else np.r_[q, 0.0]

    def tool(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(self.robot.end_effector(q[:3], q[3:8]), dtype=float)

    def tool_path(self, qs: np.ndarray) -> np.ndarray:
        return np.array([self.tool(self.check(q))[:3, 3] for q in qs])

    def reset(self) -> None:
        """The cube back where it started, out of the gripper."""
        self.cube, self.grasp = self.cube_home.copy(), None

    def bodies(self, q: np.ndarray) -> np.ndarray:
        T_sb = np.asarray(self.robot.chassis_pose(q[:3]), dtype=float)
        T_s0 = T_sb @ self.T_b0
        T_se = self.tool(q)
        out = np.empty((self.n_bodies, 4, 4))
        out[0] = T_sb
        for k, c in enumerate(self.wheel_centers):
            out[1 + k] = T_sb @ _at(c) @ _rot_y(q[8 + k]) @ _at(-c)
        out[self.ARM0:self.ARM0 + 6] = T_s0 @ body_motions(self.screws, q[3:8])
        out[self.GRIPPER] = T_se
        closed = q[12] >= 0.5
        near = np.linalg.norm(self.cube[:3, 3] - T_se[:3, 3]) < GRASP_DISTANCE
        if closed and self.grasp is None and near:
            self.grasp = np.linalg.inv(T_se) @ self.cube
        elif not closed and self.grasp is not None:
            self.cube, self.grasp = T_se @ self.grasp, None
        out[self.CUBE] = T_se @ self.grasp if self.grasp is not None else self.cube
        return out
