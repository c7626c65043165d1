"""A 3D viewer in the browser: ``pip install screwkit[view]``.

:class:`Viewer` starts a local web server (nothing starts, and viser is not imported, until one is
made) and draws the robot: a URDF's visual meshes and primitives when given a URDF, otherwise the
book's drawing (joints as cylinders along their axes, links as capsules between them), or the
capstone's youBot for a :class:`screwkit.mobile.MobileManipulator`. ``show(q)`` poses it,
``play(t, q)`` animates a joint trajectory, and one call each adds the teaching overlays: the
frames, the screw axes, the ellipsoids at the tool, the tool's path, an IK target.

Built on `viser <https://viser.studio>`_ rather than meshcat: both serve a three.js client from
Python, but viser is actively released (meshcat-python's last release is from 2021), ships its
client inside the wheel (nothing is fetched at run time), picks and reports its port, has labels,
splines and GUI controls, and loads meshes through trimesh (DAE with pycollada), which screwkit
uses for URDF visuals. Poses always come from screwkit's own kinematics, never the viewer's.

>>> from screwkit import robots, view          # cheap: the server starts in Viewer()
>>> callable(view.Viewer)
True
"""

from __future__ import annotations

import contextlib
import io
import os
import socket
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from screwkit import _core
from screwkit.view._geometry import Part, ellipsoid_pose, pose

__all__ = ["Viewer", "free_port"]

#: Colours (RGB) of the overlays.
COLORS = {"manipulability": (40, 170, 90), "force": (200, 60, 60), "axis": (120, 60, 200), "path": (30, 30, 30),
          "target": (230, 40, 160)}


def free_port(host: str = "127.0.0.1") -> int:
    """A TCP port nobody listens on now (the OS picks it)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


class Viewer:
    """The robot in a browser at :attr:`url`.

    ``robot`` is a :class:`screwkit.Robot`, a URDF path (loaded with ``Robot.from_urdf(path, base,
    tip)``), or a :class:`screwkit.mobile.MobileManipulator` (the youBot: configurations of 12 or
    13 values, the course's CSV rows). ``urdf`` gives the URDF a ``Robot`` was made from, so its
    visuals are drawn; ``package_dirs`` where ``package://`` names resolve. ``port=None`` takes a
    free port. ``shadows`` and ``environment`` (image-based lighting) cost most of a frame; turn
    them off where WebGL runs in software (headless browsers, remote desktops). Use it as a
    context manager, or call :meth:`close`.
    """

    def __init__(self, robot: Any, host: str = "127.0.0.1", port: int | None = None, *,
                 urdf: str | os.PathLike[str] | None = None, base: str | None = None, tip: str | None = None,
                 package_dirs: Sequence[str | os.PathLike[str]] = (), cube: Any = None, shadows: bool = True,
                 environment: bool = True) -> None:
        if isinstance(robot, (str, Path)):
            urdf, robot = robot, _core.Robot.from_urdf(robot, base, tip)
        if isinstance(robot, _core.MobileManipulator):
            from screwkit.view._youbot import YoubotModel

            self.model: Any = YoubotModel(robot, cube)
        elif isinstance(robot, _core.Robot):
            from screwkit.view._models import ArmModel

            self.model = ArmModel(robot, urdf, base, package_dirs)
        else:
            raise TypeError(f"robot: expected a screwkit.Robot, a URDF path or a MobileManipulator, got {type(robot)}")
        import viser

        self.host = host
        self.port = free_port(host) if port is None else int(port)
        with contextlib.redirect_stdout(io.StringIO()):  # viser prints a banner whatever `verbose` says
            self._server = viser.ViserServer(host=host, port=self.port, verbose=False)
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._player: threading.Thread | None = None
        self._ellipsoids: dict[str, Any] = {}
        self._ellipsoid_part = "linear"
        self._tool_frame: Any = None
        self._build_scene(shadows, environment)
        self.q = self.model.initial()
        self.show(self.q)

    # -- the scene ------------------------------------------------------------------------------

    def _build_scene(self, shadows: bool, environment: bool) -> None:
        self._server.gui.configure_theme(show_logo=False, show_share_button=False)
        self._server.gui.main_panel.minimize()
        scene = self._server.scene
        scene.configure_default_lights(True, cast_shadow=shadows)
        if not environment:
            scene.configure_environment_map(None)
        scene.set_up_direction("+z")
        size = float(self.model.size)
        scene.add_grid("/grid", width=4 * size, height=4 * size, cell_size=size / 8, section_size=size / 2)
        cam = self._server.initial_camera
        cam.position = np.asarray(getattr(self.model, "camera", (1.1 * size, -1.1 * size, 0.8 * size)), dtype=float)
        cam.look_at = np.asarray(self.model.look_at, dtype=float)
        cam.up = (0.0, 0.0, 1.0)
        self._bodies = [scene.add_frame(f"/robot/body{i}", show_axes=False) for i in range(self.model.n_bodies)]
        for k, part in enumerate(self.model.parts):
            self._add_part(f"/robot/body{part.body}/{part.name or k}_{k}", part)

    def _add_part(self, name: str, part: Part) -> None:
        position, wxyz = pose(part.T_home)
        scene = self._server.scene
        if part.color is None and getattr(part.mesh, "visual", None) is not None and part.mesh.visual.kind:
            scene.add_mesh_trimesh(name, part.mesh, position=position, wxyz=wxyz)
        else:
            scene.add_mesh_simple(name, np.asarray(part.mesh.vertices, dtype=np.float32),
                                  np.asarray(part.mesh.faces, dtype=np.uint32), color=part.color or (180, 180, 190),
                                  position=position, wxyz=wxyz)

    @property
    def url(self) -> str:
        """The address to open in a browser."""
        host = "127.0.0.1" if self.host in ("0.0.0.0", "") else self.host
        return f"http://{host}:{self.port}/"

    # -- posing and playing ---------------------------------------------------------------------

    def show(self, q: Any) -> None:
        """Poses the robot at q ((n,) joint values; for the youBot a configuration of 12 or 13)."""
        q = self.model.check(q)
        with self._lock:
            self.q = q
            bodies = self.model.bodies(q)
            with self._server.atomic():
                for node, T in zip(self._bodies, bodies, strict=True):
                    node.position, node.wxyz = pose(T)
                if self._tool_frame is not None:
                    self._tool_frame.position, self._tool_frame.wxyz = pose(self.model.tool(q))
                self._update_ellipsoids(q)

    def play(self, t: Any, q: Any, speed: float = 1.0, loop: bool = False, *, wait: bool | None = None) -> None:
        """Animates the joint trajectory q (N, n) at the times t (N,) in seconds, ``speed`` times
        real time, once or in a ``loop``. It waits until the motion ends unless ``loop`` (then
        it plays in the background until :meth:`stop`, :meth:`close` or the next play); ``wait``
        overrides that. For the youBot, each pass starts with the cube where it first lay."""
        t = np.asarray(t, dtype=float).reshape(-1)
        qs = np.asarray(q, dtype=float)
        if qs.ndim != 2 or len(qs) != len(t):
            raise _core.ShapeError(f"t, q: expected (N,) times and (N, n) rows, got {t.shape} and {qs.shape}")
        if speed <= 0:
            raise _core.ScrewkitError(f"speed: expected a positive factor, got {speed}")
        for row in (qs[0], qs[-1]):
            self.model.check(row)
        self.stop()
        self._stop.clear()
        self._player = threading.Thread(target=self._run, args=(t - t[0], qs, float(speed), loop), daemon=True)
        self._player.start()
        if (not loop) if wait is None else wait:
            self._player.join()

    def _run(self, t: np.ndarray, qs: np.ndarray, speed: float, loop: bool) -> None:
        while True:
            if hasattr(self.model, "reset"):  # the youBot's cube back where it lay, out of the gripper
                self.model.reset()
            start = time.perf_counter()
            for tk, qk in zip(t, qs, strict=True):
                delay = tk / speed - (time.perf_counter() - start)
                if self._stop.wait(max(delay, 0.0)) if delay > 0 else self._stop.is_set():
                    return
                self.show(qk)
            if not loop:
                return

    def stop(self) -> None:
        """Stops a motion that :meth:`play` started."""
        self._stop.set()
        if self._player is not None and self._player is not threading.current_thread():
            self._player.join()
        self._player = None

    def close(self) -> None:
        """Stops playing and shuts the server down."""
        self.stop()
        with contextlib.redirect_stdout(io.StringIO()):  # and "Server stopped"
            self._server.stop()

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- overlays -------------------------------------------------------------------------------

    def show_frames(self, links: bool = True, size: float | None = None) -> None:
        """The frames {s} (fixed) and {b} (the tool), and with ``links`` every link frame {i}."""
        length = 0.15 * self.model.size if size is None else float(size)
        scene = self._server.scene
        scene.add_frame("/frames/s", axes_length=length, axes_radius=length / 20)
        scene.add_label("/frames/s/label", "{s}", position=(0.0, 0.0, -length / 4))
        self._tool_frame = scene.add_frame("/frames/b", axes_length=length, axes_radius=length / 20)
        scene.add_label("/frames/b/label", "{b}")
        if links:
            for i, (body, T, label) in enumerate(self.model.link_frames_home):
                position, wxyz = pose(T)
                name = f"/robot/body{body}/frame{i + 1}"
                scene.add_frame(name, axes_length=0.6 * length, axes_radius=length / 30, position=position, wxyz=wxyz)
                scene.add_label(f"{name}/label", label)
        self.show(self.q)

    def show_screw_axes(self, length: float | None = None) -> None:
        """Each screw axis S_i as a line through its joint (moving with the body before it), with a
        label giving its pitch h (m/rad; ∞ for a prismatic joint)."""
        half = (0.5 if length is None else float(length) / 2) * self.model.size
        scene = self._server.scene
        for i, (a, p) in enumerate(zip(self.model.axes, self.model.chain.joint_points, strict=True)):
            parent = f"/robot/body{self.model.axis_body(i)}/axis{i + 1}"
            seg = np.array([[p - half * a.direction, p + half * a.direction]], dtype=np.float32)
            scene.add_line_segments(parent, seg, COLORS["axis"], thickness=0.006 * self.model.size)
            h = "∞ (prismatic)" if not np.isfinite(a.pitch) else f"{a.pitch:.3g} m/rad"
            scene.add_label(f"{parent}/label", f"S{i + 1}, h = {h}", position=tuple(p + half * a.direction))

    def show_ellipsoids(self, manipulability: bool = True, force: bool = True, part: str = "linear",
                        size: float | None = None) -> None:
        """The manipulability and force ellipsoids at the tool (MR §5.4, ``part`` "linear" or
        "angular"), redrawn at every :meth:`show`. Each is scaled so its longest semi-axis is
        ``size`` (default a quarter of the robot's reach); their semi-axis lengths are labelled."""
        if not hasattr(self.model, "ellipsoids"):
            raise _core.ScrewkitError("show_ellipsoids: needs a serial arm (a screwkit.Robot)")
        self._ellipsoid_part = part
        self._ellipsoid_size = 0.25 * self.model.size if size is None else float(size)
        for name, on in (("manipulability", manipulability), ("force", force)):
            if on and name not in self._ellipsoids:
                node = self._server.scene.add_icosphere(f"/ellipsoids/{name}", radius=1.0, color=COLORS[name],
                                                        opacity=0.45, subdivisions=3)
                label = self._server.scene.add_label(f"/ellipsoids/{name}_label", name)
                self._ellipsoids[name] = (node, label)
        self.show(self.q)

    def _update_ellipsoids(self, q: np.ndarray) -> None:
        if not self._ellipsoids:
            return
        center = self.model.tool(q)[:3, 3]
        for name, axes, lengths in self.model.ellipsoids(q, self._ellipsoid_part):
            if name not in self._ellipsoids:
                continue
            node, label = self._ellipsoids[name]
            finite = np.where(np.isfinite(lengths), lengths, 1e3 * np.nanmax(lengths[np.isfinite(lengths)], initial=1))
            T, scale = ellipsoid_pose(axes, finite / finite.max() * self._ellipsoid_size, center)
            node.position, node.wxyz = pose(T)
            node.scale = tuple(float(s) for s in scale)
            label.position = tuple(center + T[:3, 0] * scale[0])
            label.text = f"{name}: " + ", ".join(f"{x:.3g}" for x in lengths)

    def show_path(self, q: Any, color: tuple[int, int, int] | None = None) -> None:
        """The path of the tool's origin along the joint trajectory q (N, n), as a line."""
        qs = np.asarray(q, dtype=float)
        points = self.model.tool_path(qs)
        seg = np.stack([points[:-1], points[1:]], axis=1).astype(np.float32)
        self._server.scene.add_line_segments("/path", seg, color or COLORS["path"], thickness=0.004 * self.model.size)

    def show_target(self, T_sd: Any, name: str = "target") -> None:
        """A target pose T_sd (4, 4) for IK: a frame and a small sphere at its origin."""
        T = np.asarray(T_sd, dtype=float)
        position, wxyz = pose(T)
        length = 0.12 * self.model.size
        self._server.scene.add_frame(f"/{name}", axes_length=length, axes_radius=length / 20, position=position,
                                     wxyz=wxyz)
        self._server.scene.add_icosphere(f"/{name}/dot", radius=length / 6, color=COLORS["target"], opacity=0.6)
        self._server.scene.add_label(f"/{name}/label", name)

    def show_reachability(self, reach_map: Any, *, min_score: float = 0.0, cut: str | None = None,
                          size: float = 0.8) -> None:
        """A :class:`screwkit.studies.ReachabilityMap` as voxels coloured by score (viridis: dark
        purple for few orientations, yellow for all): the reached ones, or those scoring at least
        ``min_score``. ``cut`` hides half the sphere so the inside shows ("y": the + side of the
        plane y = centre, "-y": the − side); each square's edge is ``size`` times the voxel. The
        cameras turn to frame the sphere."""
        from screwkit.view._reach import add_reachability

        add_reachability(self._server, reach_map, min_score=min_score, cut=cut, size=size)

    def set_visible(self, visible: bool) -> None:
        """Shows or hides the robot (the overlays stay)."""
        for node in self._bodies:
            node.visible = visible
