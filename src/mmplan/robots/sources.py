"""The first step of robot building: read the source URDFs (an arm, a base, a whole robot).

Each source is parsed into a yourdfpy ``Robot`` (after Pinocchio has loaded it: yourdfpy
recovers from malformed XML) and its mesh names are made valid from any folder, since
the composed URDF is written elsewhere:

* a relative path (or ``file://`` one) becomes absolute, relative to the source file;
* ``package://NAME/rest`` is kept when it resolves against
  :func:`mmplan.robots.library.package_dirs` (example-robot-data); otherwise it becomes
  the absolute path of ``<dir>/NAME/rest`` for the first folder ``NAME`` beside or above
  the source file (the ROS layout) or among the given package folders;
* a name that resolves nowhere is kept, with a :class:`~mmplan.exceptions.MeshWarning`
  naming the mesh and the source.
"""

from __future__ import annotations

import copy
import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import yourdfpy

from ..exceptions import MeshWarning, RobotLoadError
from ..model import load_pinocchio_model
from ..platforms.wheel_geometry import load_urdf_description
from .library import arm_spec, example_robot_urdf, is_catalogue_name, resolve_package_uri
from .urdf_write import keep_filename


@dataclass(frozen=True)
class ArmSource:
    """Where an arm comes from: its URDF file and the name written into the header."""

    path: Path
    label: str
    default_locked: dict[str, float]
    ee_frame: str | None


def resolve_arm(arm: str | os.PathLike[str], relative_to: Path | None = None) -> ArmSource:
    """A catalogue name (``panda``) or a URDF path (relative to ``relative_to``)."""
    text = os.fspath(arm)
    if is_catalogue_name(text) and not (relative_to or Path.cwd()).joinpath(text).is_file():
        spec = arm_spec(text)
        return ArmSource(
            example_robot_urdf(spec.urdf),
            f"example-robot-data:{spec.name}",
            dict(spec.locked),
            spec.ee_frame,
        )
    path = Path(os.path.expanduser(text))
    if not path.is_absolute() and relative_to is not None:
        path = relative_to / path
    if not path.is_file():
        raise RobotLoadError(f"{path}: arm URDF file does not exist")
    return ArmSource(path.resolve(), path.name, {}, None)


def load_urdf(path: Path) -> yourdfpy.URDF:
    """Parse a URDF's structure with yourdfpy (no meshes) after checking that Pinocchio
    loads it (yourdfpy recovers from malformed XML); RobotLoadError names the file."""
    load_pinocchio_model(str(path))
    return load_urdf_description(str(path), filename_handler=keep_filename)


def read_source(path: Path, package_dirs: Sequence[str | os.PathLike[str]] = ()) -> yourdfpy.Robot:
    """A copy of the ``Robot`` of the URDF at ``path`` with its mesh names resolved (module
    docstring), ready to be composed."""
    robot = copy.deepcopy(load_urdf(path).robot)
    resolve_meshes(robot, path, package_dirs)
    return robot


def root_link(robot: yourdfpy.Robot, where: str) -> str:
    """The one link that is no joint's child; RobotLoadError when there is not exactly one."""
    children = {j.child for j in robot.joints}
    roots = [link.name for link in robot.links if link.name not in children]
    if len(roots) != 1:
        raise RobotLoadError(f"{where}: URDF must have exactly one root link, found {roots}")
    return roots[0]


def resolve_meshes(
    robot: yourdfpy.Robot, source: Path, package_dirs: Sequence[str | os.PathLike[str]] = ()
) -> None:
    """Rewrite, in place, the mesh names of ``robot`` read from the URDF file ``source``
    (module docstring); warns once per mesh that resolves nowhere."""
    for link in robot.links:
        for element in list(link.visuals) + list(link.collisions):
            mesh = element.geometry.mesh if element.geometry is not None else None
            if mesh is None or mesh.filename is None:
                continue
            mesh.filename = resolve_mesh(mesh.filename, source, package_dirs)


def resolve_mesh(
    name: str, source: Path, package_dirs: Sequence[str | os.PathLike[str]] = ()
) -> str:
    """The mesh name to write for ``name`` found in the URDF file ``source``."""
    local = name[len("file://") :] if name.startswith("file://") else name
    if "://" not in local and not os.path.isabs(local):
        return str((source.parent / local).resolve())
    if not name.startswith("package://") or resolve_package_uri(name) is not None:
        return name
    found = package_file(name, source, package_dirs)
    if found is not None:
        return str(found.resolve())
    package = name[len("package://") :].partition("/")[0]
    warnings.warn(
        f"{source}: mesh '{name}' resolves nowhere (no folder '{package}' beside or above "
        "the URDF, nor among the package folders); the composed URDF keeps the name",
        MeshWarning,
        stacklevel=2,
    )
    return name


def package_file(
    uri: str, source: Path, package_dirs: Sequence[str | os.PathLike[str]] = ()
) -> Path | None:
    """File of ``package://NAME/rest``: ``<dir>/NAME/rest`` for ``dir`` the source's folder
    or one above it (the ROS layout), then each of ``package_dirs``; None if none exists."""
    package, _, rest = uri[len("package://") :].partition("/")
    folder = source.resolve().parent
    for base in [folder, *folder.parents, *(Path(d) for d in package_dirs)]:
        candidate = base / package / rest
        if candidate.is_file():
            return candidate
    return None
