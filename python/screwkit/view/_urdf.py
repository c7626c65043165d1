"""The visual geometry of a URDF (meshes and primitives) as parts of the viewer's chain.

The URDF is read with ``yourdfpy`` (its parser only: the poses come from screwkit). Each link is
fixed in the body of the last chain joint on its path to the root (links before the first joint
in the base); its home pose is the product of the joint origins from the root at zero joint
values, which is also screwkit's home. Mesh files (STL, DAE, OBJ, …) load with ``trimesh``;
``package://name/rest`` resolves against ``package_dirs``, ``ROS_PACKAGE_PATH`` and the folders
above the URDF (a folder called ``name``, or one holding ``name/``), a relative path against the
URDF's folder.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from screwkit.view._geometry import Part

DEFAULT_COLOR = (180, 180, 190)


def resolve(filename: str, urdf_dir: Path, package_dirs: Sequence[str | os.PathLike[str]] = ()) -> Path:
    """The file a URDF's mesh filename names; FileNotFoundError saying where it looked."""
    if filename.startswith("file://"):
        return Path(filename[len("file://"):])
    if not filename.startswith("package://"):
        p = Path(filename)
        return p if p.is_absolute() else urdf_dir / p
    package, _, rest = filename[len("package://"):].partition("/")
    roots = [Path(d) for d in package_dirs]
    roots += [Path(d) for d in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if d]
    roots += [urdf_dir, *urdf_dir.parents]
    tried = []
    for root in roots:
        for candidate in (root / rest if root.name == package else None, root / package / rest):
            if candidate is not None:
                tried.append(candidate)
                if candidate.is_file():
                    return candidate
    raise FileNotFoundError(f"{filename}: not found (looked at {[str(t) for t in tried[:6]]} and more); "
                            "pass package_dirs=")


def _origin(o: Any) -> np.ndarray:
    return np.eye(4) if o is None else np.asarray(o, dtype=float)


def _color(visual: Any, materials: dict[str, Any]) -> tuple[int, int, int] | None:
    m = visual.material
    if m is None:
        return None
    if m.color is None and m.name in materials:
        m = materials[m.name]
    if m is None or m.color is None:
        return None
    rgba = np.asarray(m.color.rgba, dtype=float)
    return (int(255 * rgba[0]), int(255 * rgba[1]), int(255 * rgba[2]))


def _mesh(geometry: Any, urdf_dir: Path, package_dirs: Sequence[str | os.PathLike[str]]) -> Any:
    import trimesh

    if geometry.box is not None:
        return trimesh.creation.box(extents=geometry.box.size)
    if geometry.cylinder is not None:
        return trimesh.creation.cylinder(radius=geometry.cylinder.radius, height=geometry.cylinder.length)
    if geometry.sphere is not None:
        return trimesh.creation.icosphere(subdivisions=2, radius=geometry.sphere.radius)
    if geometry.mesh is not None:
        mesh = trimesh.load(str(resolve(geometry.mesh.filename, urdf_dir, package_dirs)), force="mesh")
        if geometry.mesh.scale is not None:
            mesh.apply_scale(np.broadcast_to(np.asarray(geometry.mesh.scale, dtype=float), (3,)))
        return mesh
    return None


def visual_parts(urdf: str | os.PathLike[str], joint_names: Sequence[str], base: str | None = None,
                 package_dirs: Sequence[str | os.PathLike[str]] = ()) -> list[Part]:
    """Every ``<visual>`` of the URDF as a part of the chain whose joints are ``joint_names``
    (in order), poses in the frame of ``base`` (default: the root link)."""
    import yourdfpy

    path = Path(urdf)
    model = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False).robot
    parent_joint = {j.child: j for j in model.joints}
    index = {name: i + 1 for i, name in enumerate(joint_names)}
    materials = {m.name: m for m in model.materials}

    def home(link: str) -> np.ndarray:
        T = np.eye(4)
        while link in parent_joint:
            j = parent_joint[link]
            T = _origin(j.origin) @ T
            link = j.parent
        return T

    def body(link: str) -> int:
        while link in parent_joint:
            j = parent_joint[link]
            if j.name in index:
                return index[j.name]
            link = j.parent
        return 0

    T_base_inv = np.linalg.inv(home(base)) if base is not None else np.eye(4)
    parts = []
    for link in model.links:
        T_link = T_base_inv @ home(link.name)
        b = body(link.name)
        for k, v in enumerate(link.visuals):
            mesh = _mesh(v.geometry, path.parent, package_dirs)
            if mesh is not None:
                parts.append(Part(b, mesh, T_link @ _origin(v.origin), _color(v, materials), f"{link.name}_{k}"))
    return parts
