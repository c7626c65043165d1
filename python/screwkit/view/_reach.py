"""The reachability overlay: a :class:`screwkit.studies.ReachabilityMap` as coloured voxels, one
unlit square per reached voxel, a voxel's edge wide in world units (a viser point cloud: one draw
call for hundreds of thousands, and the colours on screen are the ramp's own, not shaded)."""

from __future__ import annotations

from typing import Any

import numpy as np

from screwkit import _core

#: The colour ramp of the score, from 0 to 1: viridis at five stops (its published anchor colours),
#: so the viewer needs no matplotlib and matches screwkit.plot.reachability_slice.
RAMP = np.array([[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]], dtype=float)

_AXES = {"x": 0, "y": 1, "z": 2}
#: The camera's direction from the sphere's centre, and its distance in sphere radii.
CAMERA_DIRECTION = np.array([1.1, -1.1, 0.8]) / np.linalg.norm([1.1, -1.1, 0.8])
CAMERA_DISTANCE = 2.3


def score_colors(score: np.ndarray) -> np.ndarray:
    """(N, 3) uint8 RGB of scores in [0, 1] on the viridis ramp."""
    s = np.clip(np.asarray(score, dtype=float), 0.0, 1.0)
    stops = np.linspace(0.0, 1.0, len(RAMP))
    return np.column_stack([np.interp(s, stops, RAMP[:, c]) for c in range(3)]).round().astype(np.uint8)


def visible_voxels(reach_map: Any, min_score: float, cut: str | None) -> np.ndarray:
    """The indices of the voxels drawn: score ≥ ``min_score`` (> 0 when it is 0), and with ``cut``
    only one half of the sphere, so the inside shows: "x", "y" or "z" removes the voxels on the +
    side of the plane through the sphere's centre, "-x", "-y" or "-z" those on the − side."""
    keep = reach_map.score >= min_score if min_score > 0 else reach_map.score > 0
    if cut is not None:
        if cut.lstrip("-") not in _AXES or cut.count("-") > 1:
            raise _core.ScrewkitError(f"cut: expected 'x', 'y', 'z', '-x', '-y', '-z' or None, got {cut!r}")
        a = _AXES[cut.lstrip("-")]
        offset = reach_map.centers[:, a] - reach_map.sphere_center[a]
        keep &= offset >= -1e-9 if cut.startswith("-") else offset <= 1e-9
    return np.flatnonzero(keep)


def add_reachability(server: Any, reach_map: Any, *, min_score: float = 0.0, cut: str | None = None,
                     size: float = 0.8, name: str = "/reachability") -> Any:
    """Adds the voxels to a viser server's scene and frames every camera on the sphere; returns the node."""
    for attr in ("centers", "score", "voxel", "sphere_center", "sphere_radius"):
        if not hasattr(reach_map, attr):
            raise _core.ScrewkitError(f"reach_map: expected a screwkit.studies.ReachabilityMap, got "
                                      f"{type(reach_map).__name__}")
    if not 0.0 < size <= 1.0:
        raise _core.ScrewkitError(f"size: expected the square's edge as a fraction of the voxel in (0, 1], got {size}")
    idx = visible_voxels(reach_map, float(min_score), cut)
    if len(idx) == 0:
        raise _core.ScrewkitError("reach_map: no voxel to show (none reached, or all below min_score)")
    node = server.scene.add_point_cloud(name, np.asarray(reach_map.centers[idx], dtype=np.float32),
                                        score_colors(reach_map.score[idx]), point_size=float(reach_map.voxel) * size,
                                        point_shape="square", point_shading="flat", precision="float32")
    center = np.asarray(reach_map.sphere_center, dtype=float)
    direction = CAMERA_DIRECTION
    if cut is not None:  # mostly square on to the cut face
        normal = np.zeros(3)
        normal[_AXES[cut.lstrip("-")]] = -1.0 if cut.startswith("-") else 1.0
        direction = 0.85 * normal + 0.3 * CAMERA_DIRECTION
        direction /= np.linalg.norm(direction)
    eye = center + direction * CAMERA_DISTANCE * float(reach_map.sphere_radius)
    for camera in [server.initial_camera] + [c.camera for c in server.get_clients().values()]:
        camera.position, camera.look_at = eye, center
    return node
