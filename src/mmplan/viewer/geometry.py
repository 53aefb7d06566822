"""A robot's visual geometry, read from its URDF: one :class:`VisualShape` per ``<visual>``.

Each shape is expressed in its link's frame (``transform_link_to_visual``, 4 x 4, the
URDF ``<origin>``); primitives keep their URDF dimensions [m], meshes their resolved file
path and scale. Mesh file names may be ``package://pkg/...``, ``file://...``, absolute or
relative to the URDF's folder; packages are looked up in the URDF's ancestors, in
``ROS_PACKAGE_PATH`` and in the folders of the ``example-robot-data`` distribution.
Nothing here needs meshcat.

**Sandbox.** animation.html is a page meant to be shared, and every mesh (and a Collada
mesh's textures) is copied into it, so a mesh file name may only reach files inside the
robot's own folders (:func:`mesh_roots`), compared by real path (symbolic links and
``..`` resolved): the URDF's folder, the ROS package it lies in (the nearest folder up
with a ``package.xml``), the extra package folders given (``package_dirs``, and the
source folders of a composed robot), ``ROS_PACKAGE_PATH`` and example-robot-data's
folders. A ``package://pkg/...`` name resolves only inside the folder of package
``pkg`` (found in the URDF's ancestors, that folder must be one of those roots or hold a
``package.xml``). Any other mesh is refused: a :class:`MeshRefused` warning names it and
the viewer draws a small placeholder box in its place.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..exceptions import MeshRefused, RobotLoadError
from ..mesh_paths import (  # noqa: F401 (re-exported: the viewer's names)
    MeshOutside,
    example_robot_data_dirs,
    mesh_roots,
    package_dirs,
    resolve_mesh_path,
    within,
)
from ..platforms.wheel_geometry import load_urdf_description
from .errors import ViewerError

#: Colour of a visual whose URDF gives none (RGBA in [0, 1]).
DEFAULT_RGBA = (0.7, 0.7, 0.7, 1.0)

#: Mesh formats meshcat's browser viewer parses.
MESH_FORMATS = ("dae", "stl", "obj")

#: Edge [m] of the box drawn in place of a refused mesh.
PLACEHOLDER_SIZE = 0.05

#: Colour of a placeholder box whose URDF gives no colour (RGBA): magenta, to be seen.
PLACEHOLDER_RGBA = (1.0, 0.0, 1.0, 1.0)


@dataclass(frozen=True)
class VisualShape:
    """One ``<visual>`` of a link.

    Attributes:
        link: Name of the link that carries it.
        name: Unique name among the link's visuals (the URDF name, else ``visual_<i>``).
        kind: ``box``, ``cylinder``, ``sphere`` or ``mesh``.
        transform_link_to_visual: The URDF ``<origin>``, (4, 4).
        size: Box edge lengths (3,) [m]; cylinder ``(radius, length)`` [m]; sphere
            ``(radius,)`` [m]; mesh scale (3,) [1].
        rgba: Colour in [0, 1], (4,).
        has_material: Whether the URDF gave a colour (else a mesh keeps its own materials).
        mesh_path: Resolved mesh file (meshes only).
        mesh_roots: Real folders its textures may be read from (meshes only).
    """

    link: str
    name: str
    kind: str
    transform_link_to_visual: np.ndarray
    size: tuple[float, ...]
    rgba: tuple[float, float, float, float] = DEFAULT_RGBA
    has_material: bool = False
    mesh_path: Path | None = None
    mesh_roots: tuple[Path, ...] = ()

    @property
    def mesh_format(self) -> str | None:
        """``dae``, ``stl`` or ``obj`` (meshes only)."""
        return self.mesh_path.suffix.lower().lstrip(".") if self.mesh_path else None


def load_visuals(
    urdf_path: str | os.PathLike[str], extra_package_dirs: Sequence[str | os.PathLike[str]] = ()
) -> list[VisualShape]:
    """Every ``<visual>`` of the URDF, link by link in file order.

    Raises ViewerError naming the file, link and mesh for a URDF that does not parse, a
    mesh that is not found or a mesh format meshcat cannot show.
    """
    try:
        urdf = load_urdf_description(os.fspath(urdf_path))
    except RobotLoadError as exc:
        raise ViewerError(str(exc)) from None
    named = {m.name: m for m in urdf.robot.materials if m.name}
    search = package_dirs(urdf_path, extra_package_dirs)
    roots = mesh_roots(urdf_path, extra_package_dirs)
    shapes: list[VisualShape] = []
    for link in urdf.robot.links:
        used: set[str] = set()
        for i, visual in enumerate(link.visuals):
            name = visual.name or f"visual_{i}"
            if name in used:
                name = f"{name}_{i}"
            used.add(name)
            origin = np.eye(4) if visual.origin is None else np.asarray(visual.origin, float)
            rgba, has_material = _rgba(visual.material, named)
            geometry = visual.geometry
            common = dict(
                link=link.name,
                name=name,
                transform_link_to_visual=origin,
                rgba=rgba,
                has_material=has_material,
            )
            if geometry.box is not None:
                shapes.append(
                    VisualShape(kind="box", size=tuple(map(float, geometry.box.size)), **common)
                )
            elif geometry.cylinder is not None:
                c = geometry.cylinder
                shapes.append(
                    VisualShape(kind="cylinder", size=(float(c.radius), float(c.length)), **common)
                )
            elif geometry.sphere is not None:
                shapes.append(
                    VisualShape(kind="sphere", size=(float(geometry.sphere.radius),), **common)
                )
            elif geometry.mesh is not None:
                shapes.append(_mesh_shape(geometry.mesh, urdf_path, search, roots, common))
    return shapes


def _mesh_shape(mesh, urdf_path, search, roots, common: dict) -> VisualShape:
    """The visual of a URDF ``<mesh>``: its resolved file and scale, or a placeholder box
    (with a MeshRefused warning) for a file outside the robot's folders."""
    link = common["link"]
    try:
        path = resolve_mesh_path(mesh.filename, urdf_path, search, roots)
    except MeshOutside as exc:
        warnings.warn(
            f"link '{link}': {exc}; not read, a placeholder box is drawn",
            MeshRefused,
            stacklevel=3,
        )
        return _placeholder(common, common["has_material"])
    fmt = path.suffix.lower().lstrip(".")
    if fmt not in MESH_FORMATS:
        raise ViewerError(
            f"{urdf_path}: link '{link}': mesh {path.name} has format '{fmt}'; "
            f"the viewer shows {', '.join(MESH_FORMATS)}"
        )
    scale = mesh.scale
    scale = (
        (1.0, 1.0, 1.0)
        if scale is None
        else tuple(float(s) for s in np.broadcast_to(np.asarray(scale, float), (3,)))
    )
    return VisualShape(kind="mesh", size=scale, mesh_path=path, mesh_roots=roots, **common)


def _placeholder(common: dict, has_material: bool) -> VisualShape:
    """The box drawn at a refused mesh's origin (its URDF colour, else magenta)."""
    fields = dict(common)
    if not has_material:
        fields["rgba"], fields["has_material"] = PLACEHOLDER_RGBA, True
    return VisualShape(kind="box", size=(PLACEHOLDER_SIZE,) * 3, **fields)


def _rgba(material, named: dict) -> tuple[tuple[float, float, float, float], bool]:
    """Colour of a visual's material: its own ``<color>``, else the robot-level material
    of the same name, else the default (and False)."""
    if material is None:
        return DEFAULT_RGBA, False
    color = material.color
    if color is None and material.name in named:
        color = named[material.name].color
    if color is None:
        return DEFAULT_RGBA, False
    r, g, b, a = (float(x) for x in np.asarray(color.rgba, float))
    return (r, g, b, a), True
