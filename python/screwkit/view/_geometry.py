"""Shapes for the viewer, in numpy and trimesh only: the book's drawing of a chain (joints as
cylinders along their axes, links as capsules between joints), the rigid motion of each body, and
poses as viser wants them (position, wxyz quaternion)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from screwkit import se3, so3

#: Radius of a drawn link (m); joints are 1.4 times as thick and 5 times as long.
LINK_RADIUS = 0.025


def pose(T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(position, wxyz) of a transform, as viser's nodes take them."""
    return np.asarray(T[:3, 3], dtype=float), np.asarray(so3.to_quaternion(T[:3, :3]), dtype=float)


def frame_along(z: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """A transform whose z-axis is the unit vector z and whose origin is ``origin``."""
    z = np.asarray(z, dtype=float) / np.linalg.norm(z)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = origin
    return T


def body_motions(screws_space: np.ndarray, q: np.ndarray) -> np.ndarray:
    """D_i(q) = exp([S_1]q_1) ⋯ exp([S_i]q_i) for i = 0 … n (D_0 = I), (n + 1, 4, 4): the rigid
    motion of body i from the home pose (MR eq. 4.14), which carries every point fixed in body i."""
    exps = se3.exp(np.asarray(screws_space, dtype=float).T * np.asarray(q, dtype=float)[:, None])
    out = np.empty((len(q) + 1, 4, 4))
    out[0] = np.eye(4)
    for i, E in enumerate(exps):
        out[i + 1] = out[i] @ E
    return out


@dataclass
class Part:
    """A shape fixed in one body of the chain: ``body`` 0 is the base, i moves with joint i;
    ``T_home`` is its pose at the home configuration, in {s}."""

    body: int
    mesh: Any  # a trimesh.Trimesh
    T_home: np.ndarray
    color: tuple[int, int, int] | None = None
    name: str = ""


@dataclass
class JointAxis:
    """Joint i's axis at home, in {s}: a point, a unit direction, its pitch (m/rad; inf for a
    prismatic joint)."""

    point: np.ndarray
    direction: np.ndarray
    pitch: float


@dataclass
class Chain:
    """What the viewer draws of a serial chain."""

    screws_space: np.ndarray
    home: np.ndarray
    axes: list[JointAxis] = field(default_factory=list)
    joint_points: list[np.ndarray] = field(default_factory=list)


def joint_axes(screws_space: np.ndarray) -> list[JointAxis]:
    """Each screw axis S = (ω, v) as a line: for ω ≠ 0 the point of the axis nearest the origin,
    ω × v / ‖ω‖², and the pitch h = ω·v / ‖ω‖² (MR §3.3.2.2); for ω = 0 a translation along v."""
    out = []
    for S in np.asarray(screws_space, dtype=float).T:
        w, v = S[:3], S[3:]
        nw = float(w @ w)
        if nw > 1e-12:
            out.append(JointAxis(np.cross(w, v) / nw, w / np.sqrt(nw), float(w @ v) / nw))
        else:
            out.append(JointAxis(np.zeros(3), v / np.linalg.norm(v), float("inf")))
    return out


def book_chain(screws_space: np.ndarray, home: np.ndarray) -> Chain:
    """The chain as the book draws it: joint i sits where its axis passes nearest joint i − 1 (joint 1
    nearest the origin), the tool at the origin of M."""
    chain = Chain(np.asarray(screws_space, dtype=float), np.asarray(home, dtype=float), joint_axes(screws_space))
    previous = np.zeros(3)
    for a in chain.axes:
        if np.isfinite(a.pitch):
            p = a.point + a.direction * float((previous - a.point) @ a.direction)
        else:
            p = previous.copy()
        chain.joint_points.append(p)
        previous = p
    return chain


def book_parts(chain: Chain, scale: float = 1.0, link_color: tuple[int, int, int] = (230, 150, 40),
               joint_color: tuple[int, int, int] = (60, 110, 200)) -> list[Part]:
    """Cylinders along the joint axes and capsules between consecutive joints and to the tool."""
    import trimesh

    r = LINK_RADIUS * scale
    parts: list[Part] = []
    points = [np.zeros(3), *chain.joint_points, chain.home[:3, 3]]
    for i in range(len(points) - 1):
        a, b = points[i], points[i + 1]
        length = float(np.linalg.norm(b - a))
        if length > 1e-9:  # link i runs from joint i (the base for i = 0) to the next joint
            mesh = trimesh.creation.capsule(height=length, radius=r)
            parts.append(Part(i, mesh, frame_along(b - a, (a + b) / 2), link_color, f"link{i}"))
    for i, (axis, p) in enumerate(zip(chain.axes, chain.joint_points, strict=True)):
        if np.isfinite(axis.pitch):
            mesh = trimesh.creation.cylinder(radius=1.4 * r, height=5 * r)
        else:
            mesh = trimesh.creation.box(extents=(2.4 * r, 2.4 * r, 5 * r))
        parts.append(Part(i, mesh, frame_along(axis.direction, p), joint_color, f"joint{i + 1}"))
    return parts


def ellipsoid_pose(axes: np.ndarray, lengths: np.ndarray, center: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The transform of a unit sphere's frame onto an ellipsoid (principal axes in columns,
    right-handed) and its per-axis scale."""
    R = np.asarray(axes, dtype=float).copy()
    if np.linalg.det(R) < 0:
        R[:, 2] = -R[:, 2]
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, center
    return T, np.maximum(np.asarray(lengths, dtype=float), 1e-4)
