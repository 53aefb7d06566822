"""meshcat scene objects for URDF visuals and overlay lines (imports meshcat lazily).

A primitive keeps its URDF dimensions: three.js boxes and spheres match URDF's, but a
three.js cylinder's axis is its local y where URDF's is z, so a cylinder's node transform
is ``origin @ R_x(pi/2)`` (:func:`visual_node_transform`). A mesh's scale is folded into
the same node transform. A ``.dae`` mesh whose URDF gives no colour keeps the materials
of the Collada file; any other mesh takes the URDF colour.
"""

from __future__ import annotations

import base64
import mimetypes
import os
import re
import uuid
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .errors import ViewerError, require_meshcat
from .geometry import MeshRefused, VisualShape, within

#: ``R_x(pi/2)``: maps three.js's cylinder axis (y) onto URDF's (z).
CYLINDER_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])


def rgba_to_hex(rgba) -> int:
    """``0xRRGGBB`` of an RGBA colour in [0, 1]."""
    r, g, b = (int(round(255 * min(max(float(c), 0.0), 1.0))) for c in rgba[:3])
    return (r << 16) | (g << 8) | b


def visual_node_transform(shape: VisualShape) -> np.ndarray:
    """Transform of a visual's node in its link's node, (4, 4): the URDF origin, then the
    cylinder axis change or the mesh scale."""
    T = np.asarray(shape.transform_link_to_visual, dtype=float)
    if shape.kind == "cylinder":
        return T @ CYLINDER_Y_TO_Z
    if shape.kind == "mesh":
        return T @ np.diag([*shape.size, 1.0])
    return T.copy()


def visual_object(shape: VisualShape):
    """The meshcat object (geometry + material) of one URDF visual."""
    require_meshcat()
    import meshcat.geometry as g

    material = g.MeshPhongMaterial(color=rgba_to_hex(shape.rgba), opacity=float(shape.rgba[3]))
    if shape.kind == "box":
        return g.Mesh(g.Box(list(shape.size)), material)
    if shape.kind == "cylinder":
        radius, length = shape.size
        return g.Mesh(g.Cylinder(length, radius), material)
    if shape.kind == "sphere":
        return g.Mesh(g.Sphere(shape.size[0]), material)
    fmt = shape.mesh_format
    path = shape.mesh_path
    if path is None:
        raise ViewerError(
            f"link '{shape.link}': visual '{shape.name}' of kind '{shape.kind}' has no mesh file"
        )
    if fmt == "stl":
        geometry = g.StlMeshGeometry.from_file(str(path))
    elif fmt == "dae" and not shape.has_material:
        return ColladaObject(path, shape.mesh_roots or (path.parent.resolve(),))
    else:
        geometry = g.MeshGeometry(path.read_text(errors="replace"), fmt)
    return g.Mesh(geometry, material)


#: Leading bytes of the image formats a texture may have (PNG, JPEG, GIF, BMP, WebP).
IMAGE_MAGIC = {
    ".png": (b"\x89PNG\r\n\x1a\n",),
    ".jpg": (b"\xff\xd8\xff",),
    ".jpeg": (b"\xff\xd8\xff",),
    ".gif": (b"GIF87a", b"GIF89a"),
    ".bmp": (b"BM",),
    ".webp": (b"RIFF",),
}


def is_image(path: Path) -> bool:
    """Whether ``path`` is named and starts like an image file (:data:`IMAGE_MAGIC`)."""
    magic = IMAGE_MAGIC.get(path.suffix.lower())
    if magic is None or not path.is_file():
        return False
    with open(path, "rb") as handle:
        head = handle.read(12)
    return any(head.startswith(m) for m in magic) and (
        path.suffix.lower() != ".webp" or head[8:12] == b"WEBP"
    )


class ColladaObject:
    """A ``.dae`` file shown with its own materials (meshcat's ``_meshfile_object``);
    the textures it names are embedded as data URIs, so no file is fetched. A texture is
    read only if it is an image file (:func:`is_image`) inside ``roots`` (real paths, see
    :mod:`mmplan.viewer.geometry`); any other is refused with a MeshRefused warning
    naming the mesh, and the mesh is shown untextured."""

    def __init__(self, path: Path, roots: Sequence[Path] = ()):
        self.uuid = str(uuid.uuid1())
        self.path = Path(path)
        self.data = self.path.read_text(errors="replace")
        self.resources: dict[str, str] = {}
        roots = tuple(roots) or (self.path.parent.resolve(),)
        for name in set(re.findall(r"<init_from>\s*([^<\s]+)\s*</init_from>", self.data)):
            local = name[len("file://") :] if name.startswith("file://") else name
            image = self.path.parent / local
            if not image.exists():
                continue
            if not (within(image, roots) and is_image(Path(os.path.realpath(image)))):
                warnings.warn(
                    f"mesh {self.path}: texture '{name}' is not an image file inside the "
                    "robot's folders; not read",
                    MeshRefused,
                    stacklevel=2,
                )
                continue
            mime = mimetypes.guess_type(image.name)[0] or "application/octet-stream"
            encoded = base64.b64encode(image.read_bytes()).decode("ascii")
            self.resources[name] = f"data:{mime};base64,{encoded}"

    def lower(self) -> dict:
        return {
            "metadata": {"version": 4.5, "type": "Object"},
            "geometries": [],
            "materials": [],
            "object": {
                "uuid": self.uuid,
                "type": "_meshfile_object",
                "format": "dae",
                "data": self.data,
                "resources": self.resources,
                "matrix": list(np.eye(4).flatten()),
            },
        }


def line_object(points: np.ndarray, rgba, linewidth: float = 2.0):
    """A polyline through ``points`` (K, 3) [m]."""
    require_meshcat()
    import meshcat.geometry as g

    position = np.ascontiguousarray(np.asarray(points, dtype=np.float32).T)  # (3, K)
    material = g.LineBasicMaterial(
        color=rgba_to_hex(rgba), linewidth=linewidth, opacity=float(rgba[3])
    )
    return g.Line(g.PointsGeometry(position), material)


def sphere_object(radius: float, rgba):
    """A sphere marker of ``radius`` [m]."""
    require_meshcat()
    import meshcat.geometry as g

    return g.Mesh(
        g.Sphere(radius), g.MeshPhongMaterial(color=rgba_to_hex(rgba), opacity=float(rgba[3]))
    )


def triad_object(scale: float = 1.0):
    """x, y, z axes (red, green, blue) of length ``scale`` [m]."""
    require_meshcat()
    import meshcat.geometry as g

    return g.triad(scale)
