"""A URDF read strictly, once, and its kinematic tree checked before any other parser.

Pinocchio's URDF parser (urdfdom) recurses along the tree and crashes the process on a
joint loop or a chain of a few thousand links; yourdfpy recovers from malformed XML (an
undefined entity cuts its tree short while Pinocchio reads the whole file). So every
URDF mmplan loads goes through :func:`read_urdf` first: lxml parses it with no recovery,
no DTD, no entities and no network, and :func:`check_tree` checks that

- every joint names a parent and a child link that exist, and no link is the child of
  two joints (the usual way a loop is written: a ``fixed`` joint from ``ee`` back to
  ``link_1``);
- there is exactly one root link and no joint closes a loop;
- the tree has at most :data:`MAX_LINKS` links, :data:`MAX_DOF` degrees of freedom and
  :data:`MAX_DEPTH` joints from the root to any link (bounded time and memory).

Errors are :class:`~mmplan.exceptions.RobotLoadError` naming the file and the joint (or
link) at fault. :func:`read_urdf` also returns the little that mmplan reads without
yourdfpy (the wheels' cylinders, :mod:`mmplan.platforms.wheel_geometry`), so that
``mmplan validate`` does not import yourdfpy (and trimesh) at all.
"""

from __future__ import annotations

import functools
import math
import os
from dataclasses import dataclass, field

import numpy as np

from ..exceptions import RobotLoadError

#: Most links a URDF may have (the largest shipped robot, TIAGo, has about 40).
MAX_LINKS = 1000

#: Most joints between the root and any link (urdfdom recurses once per joint).
MAX_DEPTH = 256

#: Most degrees of freedom (Pinocchio's ``Data`` grows about as their cube: 12.7 GB for
#: 507 coordinates, 0.5 GB for 157).
MAX_DOF = 128

#: Degrees of freedom of each URDF joint type.
JOINT_DOF = {"revolute": 1, "continuous": 1, "prismatic": 1, "fixed": 0, "planar": 3, "floating": 6}

#: Largest URDF file read [bytes].
MAX_BYTES = 64 * 2**20


@dataclass(frozen=True)
class Cylinder:
    """A ``<cylinder>`` of a link's visual or collision: ``radius`` [m] and the element's
    ``origin`` (4, 4) in the link frame."""

    radius: float
    origin: np.ndarray


@dataclass(frozen=True)
class Geometry:
    """Just the cylinder of a ``<geometry>`` (None for any other shape)."""

    cylinder: Cylinder | None


@dataclass(frozen=True)
class Element:
    """A ``<visual>`` or ``<collision>``: its ``origin`` (4, 4) and geometry."""

    origin: np.ndarray
    geometry: Geometry


@dataclass(frozen=True)
class Link:
    name: str
    visuals: tuple[Element, ...] = ()
    collisions: tuple[Element, ...] = ()


@dataclass(frozen=True)
class Joint:
    """A ``<joint>``: its ``type``, ``parent`` and ``child`` link names, unit-free
    ``axis`` (3,) (None when the URDF gives none) and ``origin`` (4, 4)."""

    name: str
    type: str
    parent: str
    child: str
    axis: np.ndarray | None
    origin: np.ndarray


@dataclass(frozen=True)
class UrdfTree:
    """The links and joints of a checked URDF (``link_map`` / ``joint_map`` by name, the
    names yourdfpy uses, so :func:`~mmplan.platforms.wheel_geometry.wheel_cylinder_radius`
    reads either), its root link and its depth (joints from the root to the deepest link).
    """

    path: str
    name: str
    link_map: dict[str, Link] = field(default_factory=dict)
    joint_map: dict[str, Joint] = field(default_factory=dict)
    root: str = ""
    depth: int = 0


def read_urdf(path: str | os.PathLike[str]) -> UrdfTree:
    """Parse and check the URDF at ``path`` (cached while the file is unchanged); raises
    RobotLoadError naming the file and the joint or link at fault."""
    path = os.fspath(path)
    try:
        stat = os.stat(path)
    except OSError as exc:
        raise RobotLoadError(
            f"{path}: URDF does not load: cannot read it: {exc.strerror or exc}"
        ) from None
    return _read_urdf(os.path.realpath(path), stat.st_mtime_ns, stat.st_size, path)


@functools.lru_cache(maxsize=32)
def _read_urdf(real: str, mtime_ns: int, size: int, shown: str) -> UrdfTree:
    from lxml import etree

    if size > MAX_BYTES:
        raise RobotLoadError(
            f"{shown}: URDF does not load: URDF of {size / 2**20:.0f} MiB (at most 64 MiB)"
        )
    parser = etree.XMLParser(
        recover=False,
        resolve_entities=False,
        load_dtd=False,
        no_network=True,
        huge_tree=False,
        remove_comments=True,
    )
    try:
        with open(real, "rb") as handle:
            root = etree.parse(handle, parser).getroot()
    except etree.XMLSyntaxError as exc:
        raise RobotLoadError(f"{shown}: URDF does not load: not well-formed XML: {exc}") from None
    except OSError as exc:
        raise RobotLoadError(
            f"{shown}: URDF does not load: cannot read it: {exc.strerror or exc}"
        ) from None
    if root.getroottree().docinfo.internalDTD is not None:
        raise RobotLoadError(
            f"{shown}: URDF does not load: URDF declares a DTD (<!DOCTYPE>); not accepted"
        )
    if root.tag != "robot":
        raise RobotLoadError(
            f"{shown}: URDF does not load: URDF root element is <{root.tag}>, not <robot>"
        )
    check_no_xacro(root, shown)
    tree = UrdfTree(shown, str(root.get("name", "")))
    for element in root.iterchildren("link"):
        name = element.get("name")
        if not name:
            raise RobotLoadError(
                f"{shown}: URDF does not load: a <link> has no name (line {element.sourceline})"
            )
        if name in tree.link_map:
            raise RobotLoadError(f"{shown}: URDF does not load: link '{name}' is defined twice")
        tree.link_map[name] = Link(
            name,
            tuple(_element(e, shown, name) for e in element.iterchildren("visual")),
            tuple(_element(e, shown, name) for e in element.iterchildren("collision")),
        )
        if len(tree.link_map) > MAX_LINKS:
            raise RobotLoadError(
                f"{shown}: URDF does not load: link '{name}' (line {element.sourceline}) is "
                f"one more than {MAX_LINKS} links; not accepted"
            )
    for element in root.iterchildren("joint"):
        joint = _joint(element, shown)
        if joint.name in tree.joint_map:
            raise RobotLoadError(
                f"{shown}: URDF does not load: joint '{joint.name}' is defined twice"
            )
        tree.joint_map[joint.name] = joint
    root_link, depth = check_tree(tree)
    object.__setattr__(tree, "root", root_link)
    object.__setattr__(tree, "depth", depth)
    return tree


def check_no_xacro(root, shown: str) -> None:
    """RobotLoadError naming the element and attribute of the first value holding an
    unexpanded xacro expression (``$(...)`` or ``${...}``)."""
    for element in root.iter():
        if not isinstance(element.tag, str):
            continue
        for attribute, value in element.attrib.items():
            if "$(" not in value and "${" not in value:
                continue
            owner = next(
                (
                    f" of <{e.tag}> '{e.get('name')}'"
                    for e in element.iterancestors()
                    if e.get("name") and e.tag != "robot"
                ),
                "",
            )
            named = f" '{element.get('name')}'" if element.get("name") else ""
            raise RobotLoadError(
                f"{shown}: URDF does not load: attribute '{attribute}' of <{element.tag}>"
                f"{named}{owner} (line {element.sourceline}) holds the xacro expression "
                f"{value!r}: run xacro first (xacro FILE.urdf.xacro > FILE.urdf)"
            )


def check_tree(tree: UrdfTree) -> tuple[str, int]:
    """The root link and depth of ``tree``; RobotLoadError naming the joint for a missing
    link, a link with two parents, a loop, no single root, or a tree too deep."""
    where = f"{tree.path}: URDF does not load"
    parent_joint: dict[str, Joint] = {}
    for joint in tree.joint_map.values():
        for role, link in (("parent", joint.parent), ("child", joint.child)):
            if link not in tree.link_map:
                raise RobotLoadError(
                    f"{where}: joint '{joint.name}': {role} link '{link}' is not defined"
                )
        if joint.parent == joint.child:
            raise RobotLoadError(
                f"{where}: joint '{joint.name}' connects link '{joint.child}' to itself (a loop)"
            )
        other = parent_joint.get(joint.child)
        if other is not None:
            raise RobotLoadError(
                f"{where}: joint '{joint.name}': link '{joint.child}' is already the child of "
                f"joint '{other.name}'; a URDF is a tree (no loops, one parent per link)"
            )
        parent_joint[joint.child] = joint
    dof = 0
    for joint in tree.joint_map.values():
        dof += JOINT_DOF.get(joint.type, 1)
        if dof > MAX_DOF:
            raise RobotLoadError(
                f"{where}: joint '{joint.name}' takes the robot past {MAX_DOF} degrees of "
                "freedom; not accepted"
            )
    roots = [name for name in tree.link_map if name not in parent_joint]
    depth_of: dict[str, int] = {}
    for start in tree.link_map:
        chain: list[str] = []
        link = start
        while link not in depth_of and link in parent_joint:
            if link in chain:
                joint = parent_joint[link]
                raise RobotLoadError(
                    f"{where}: joint '{joint.name}' closes a loop through links "
                    f"{', '.join(chain[chain.index(link) :])}; a URDF is a tree"
                )
            chain.append(link)
            link = parent_joint[link].parent
        base = depth_of.get(link, 0)
        for i, name in enumerate(reversed(chain)):
            depth_of[name] = base + i + 1
            if depth_of[name] > MAX_DEPTH:
                raise RobotLoadError(
                    f"{where}: joint '{parent_joint[name].name}' is more than {MAX_DEPTH} "
                    "joints from the root; not accepted"
                )
        depth_of.setdefault(link, 0)
    if len(roots) != 1:
        shown = ", ".join(roots[:5]) + (" ..." if len(roots) > 5 else "")
        raise RobotLoadError(
            f"{where}: expected one root link, found {len(roots)} ({shown or 'none'}); "
            "every other link must be the child of a joint"
        )
    return roots[0], max(depth_of.values(), default=0)


def _floats(text: str | None, count: int, what: str, where: str) -> np.ndarray | None:
    if text is None:
        return None
    try:
        values = np.array([float(v) for v in text.split()], dtype=float)
    except ValueError:
        raise RobotLoadError(f"{where}: {what} '{text[:60]}' is not {count} numbers") from None
    if values.shape != (count,) or not np.all(np.isfinite(values)):
        raise RobotLoadError(f"{where}: {what} '{text[:60]}' is not {count} finite numbers")
    return values


def _origin(element, where: str) -> np.ndarray:
    """The 4 x 4 transform of an element's ``<origin xyz rpy>`` (identity when absent)."""
    origin = element.find("origin")
    T = np.eye(4)
    if origin is None:
        return T
    xyz = _floats(origin.get("xyz"), 3, "origin xyz", where)
    rpy = _floats(origin.get("rpy"), 3, "origin rpy", where)
    if rpy is not None:
        (cr, cp, cy), (sr, sp, sy) = np.cos(rpy), np.sin(rpy)
        T[:3, :3] = [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    if xyz is not None:
        T[:3, 3] = xyz
    return T


def _element(element, where: str, link: str) -> Element:
    here = f"{where}: URDF does not load: link '{link}'"
    cylinder = element.find("geometry/cylinder")
    shape = None
    if cylinder is not None:
        radius = _floats(cylinder.get("radius", "nan"), 1, "cylinder radius", here)
        shape = Cylinder(math.nan if radius is None else float(radius[0]), _origin(element, here))
    return Element(_origin(element, here), Geometry(shape))


def _joint(element, where: str) -> Joint:
    name = element.get("name")
    if not name:
        raise RobotLoadError(
            f"{where}: URDF does not load: a <joint> has no name (line {element.sourceline})"
        )
    here = f"{where}: URDF does not load: joint '{name}'"
    links = []
    for role in ("parent", "child"):
        tag = element.find(role)
        link = None if tag is None else tag.get("link")
        if not link:
            raise RobotLoadError(f"{here} has no <{role} link=...>")
        links.append(link)
    axis_tag = element.find("axis")
    axis = None if axis_tag is None else _floats(axis_tag.get("xyz", "1 0 0"), 3, "axis", here)
    if axis is not None and not math.isfinite(float(np.linalg.norm(axis))):
        raise RobotLoadError(f"{here}: axis is not finite")
    return Joint(
        name, str(element.get("type", "")), links[0], links[1], axis, _origin(element, here)
    )
