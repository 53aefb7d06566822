"""The last step of robot building: a yourdfpy ``Robot`` written once as URDF text.

Same inputs give the same bytes: numbers are written with 12 significant digits (no
``1e-17`` noise from matrix round trips) and origins as ``xyz``/``rpy`` of the URDF
convention ``T = [Rz(yaw) Ry(pitch) Rx(roll), xyz]``.
"""

from __future__ import annotations

import math

import numpy as np
import yourdfpy
from lxml import etree

#: Attributes whose numbers are rounded (an origin's ``xyz`` is written by the writer).
NUMBER_ATTRIBUTES = (
    "xyz",
    "size",
    "rgba",
    "scale",
    "ixx",
    "ixy",
    "ixz",
    "iyy",
    "iyz",
    "izz",
    "value",
    "radius",
    "length",
    "lower",
    "upper",
    "effort",
    "velocity",
    "multiplier",
    "offset",
    "damping",
    "friction",
)


def format_number(value: float) -> str:
    """``value`` with 12 significant digits; ``0`` for ``|value| < 1e-14`` and ``-0``."""
    value = float(value)
    if abs(value) < 1e-14:
        return "0"
    text = f"{value:.12g}"
    return "0" if text == "-0" else text


def format_numbers(values) -> str:
    """Space-separated :func:`format_number` of ``values``."""
    return " ".join(format_number(v) for v in values)


def rpy_of(R: np.ndarray) -> tuple[float, float, float]:
    """URDF ``(roll, pitch, yaw)`` [rad] of a rotation matrix ``R``, (3, 3); at gimbal lock
    (``cos(pitch) = 0``) the whole turn about z goes into yaw."""
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if abs(math.cos(pitch)) < 1e-12:
        return (0.0, pitch, math.atan2(-R[0, 1], R[1, 1]))
    return (math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0]))


def keep_filename(fname: str) -> str:
    """yourdfpy filename handler that leaves mesh names as written."""
    return fname


class _Writer(yourdfpy.URDF):
    """yourdfpy's writer with origins rounded by :func:`format_number`."""

    def _write_origin(self, xml_parent, origin):
        if origin is None:
            return
        xyz = format_numbers(origin[:3, 3])
        rpy = format_numbers(rpy_of(origin[:3, :3]))
        etree.SubElement(xml_parent, "origin", attrib={"xyz": xyz, "rpy": rpy})


def write_urdf(robot: yourdfpy.Robot, header: str = "") -> str:
    """URDF text of a yourdfpy ``Robot`` (pretty-printed, rounded numbers, ``header`` as
    the first comment; ``--`` in it is written ``- -``, which XML comments cannot hold)."""
    writer = _Writer(
        robot=robot,
        build_scene_graph=False,
        load_meshes=False,
        build_collision_scene_graph=False,
        load_collision_meshes=False,
        filename_handler=keep_filename,
    )
    root = writer._write_robot(robot)
    for element in root.iter():
        for key in NUMBER_ATTRIBUTES:
            text = element.get(key)
            if text is None or key == "xyz" and element.tag == "origin":
                continue
            try:
                element.set(key, format_numbers(float(v) for v in text.split()))
            except ValueError:
                pass
    if header:
        root.insert(0, etree.Comment(header.replace("--", "- -")))
    body = etree.tostring(root, pretty_print=True, encoding="unicode")
    return '<?xml version="1.0"?>\n' + body
