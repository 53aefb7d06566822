"""Where a URDF's mesh files are, and which of them may be read: the sandbox shared by
the viewer (:mod:`mmplan.viewer.geometry`) and the collision model
(:mod:`mmplan.collision.geometry`).

Mesh file names may be ``package://pkg/...``, ``file://...``, absolute or relative to
the URDF's folder; packages are looked up in the URDF's ancestors, in
``ROS_PACKAGE_PATH`` and in the folders of the ``example-robot-data`` distribution.

**Sandbox.** A mesh file name may only reach files inside the robot's own folders
(:func:`mesh_roots`), compared by real path (symbolic links and ``..`` resolved): the
URDF's folder, the ROS package it lies in (the nearest folder up with a
``package.xml``), the extra package folders given, ``ROS_PACKAGE_PATH`` and
example-robot-data's folders. A ``package://pkg/...`` name resolves only inside the
folder of package ``pkg``. Any other mesh is refused (:class:`MeshOutside`).
"""

from __future__ import annotations

import functools
import os
from collections.abc import Sequence
from pathlib import Path

from .exceptions import ViewerError


class MeshOutside(ViewerError):
    """A mesh name that resolves outside every allowed root (see the module docstring)."""


@functools.cache
def example_robot_data_dirs() -> tuple[Path, ...]:
    """Folders of the installed ``example-robot-data`` distribution that ``package://``
    names resolve against: ``.../share`` (holding ``example-robot-data/robots``) and
    ``.../share/example-robot-data/robots`` (holding ``panda_description`` ...); empty
    when the distribution is not installed. Located from the distribution's file list."""
    import importlib.metadata  # ~15 ms (email, socket): only where a mesh is looked up

    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return ()
    for file in dist.files or ():
        parts = Path(str(file)).parts
        if "example-robot-data" in parts and "robots" in parts:
            i = parts.index("example-robot-data")
            if i + 1 < len(parts) and parts[i + 1] == "robots":
                share = Path(str(dist.locate_file(Path(*parts[:i])))).resolve()
                return (share, share / "example-robot-data" / "robots")
    return ()


def package_dirs(
    urdf_path: str | os.PathLike[str], extra: Sequence[str | os.PathLike[str]] = ()
) -> list[Path]:
    """Folders searched for ``package://<pkg>/...``: ``extra``, the URDF's folder and its
    ancestors, ``ROS_PACKAGE_PATH``, then example-robot-data's folders."""
    here = Path(urdf_path).resolve().parent
    dirs = [Path(d) for d in extra] + [here, *here.parents]
    dirs += [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    dirs += list(example_robot_data_dirs())
    return dirs


def mesh_roots(
    urdf_path: str | os.PathLike[str], extra: Sequence[str | os.PathLike[str]] = ()
) -> tuple[Path, ...]:
    """Real folders a URDF's meshes and textures may be read from: the URDF's folder, the
    nearest folder above it holding a ``package.xml`` (its ROS package), ``extra``,
    ``ROS_PACKAGE_PATH`` and example-robot-data's folders."""
    here = Path(os.path.realpath(Path(urdf_path).parent))
    roots = [here]
    for folder in here.parents:
        if (folder / "package.xml").is_file():
            roots.append(folder)
            break
    explicit = [Path(d) for d in extra]
    explicit += [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    explicit += list(example_robot_data_dirs())
    roots += [Path(os.path.realpath(d)) for d in explicit]
    return tuple(dict.fromkeys(roots))


def within(path: Path, roots: Sequence[Path]) -> bool:
    """Whether the real path of ``path`` lies inside one of the (real) ``roots``."""
    real = Path(os.path.realpath(path))
    return any(real == root or root in real.parents for root in roots)


def resolve_mesh_path(
    filename: str,
    urdf_path: str | os.PathLike[str],
    search: Sequence[Path],
    roots: Sequence[Path] | None = None,
) -> Path:
    """The file a URDF mesh ``filename`` names; raises ViewerError listing where it looked,
    or (a subclass) when it resolves outside the allowed folders.

    ``package://pkg/rest`` is ``<dir>/pkg/rest`` for the first ``dir`` in ``search`` that
    holds it (a folder named ``pkg`` directly inside ``dir``, or ``dir`` itself when its
    name is ``pkg``), and must stay inside that package folder by real path; a package
    folder found in the URDF's own ancestors must be inside ``roots`` or hold a
    ``package.xml``. ``file://`` and absolute paths, and paths relative to the URDF's
    folder, must lie inside ``roots`` (default :func:`mesh_roots` of the URDF plus
    ``search``'s folders that are not the URDF's ancestors).
    """
    here = Path(urdf_path).resolve().parent
    ancestors = {here, *here.parents}
    if roots is None:
        roots = mesh_roots(urdf_path, [d for d in search if Path(d).resolve() not in ancestors])
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://") :].partition("/")
        tried = []
        for base in search:
            for candidate, package_dir in (
                (base / package / rest, base / package),
                (base / rest, base) if base.name == package else (None, None),
            ):
                if candidate is None or package_dir is None:
                    continue
                tried.append(candidate)
                if not candidate.is_file():
                    continue
                real_package = Path(os.path.realpath(package_dir))
                trusted = Path(base).resolve() not in ancestors or (
                    within(real_package, roots) or (real_package / "package.xml").is_file()
                )
                if not trusted or not within(candidate, [real_package]):
                    raise MeshOutside(
                        f"{urdf_path}: mesh '{filename}' resolves to "
                        f"{os.path.realpath(candidate)}, outside package '{package}' "
                        f"({real_package}) and the robot's folders"
                    )
                return candidate
        raise ViewerError(
            f"{urdf_path}: mesh '{filename}' not found; package '{package}' searched in "
            f"{', '.join(str(p) for p in dict.fromkeys(t.parent for t in tried[:6]))}..."
        )
    path = Path(filename[len("file://") :] if filename.startswith("file://") else filename)
    if not path.is_absolute():
        path = Path(urdf_path).resolve().parent / path
    if not path.is_file():
        raise ViewerError(f"{urdf_path}: mesh '{filename}' not found (looked for {path})")
    if not within(path, roots):
        raise MeshOutside(
            f"{urdf_path}: mesh '{filename}' resolves to {os.path.realpath(path)}, outside "
            f"the robot's folders ({', '.join(str(r) for r in roots[:3])}...)"
        )
    return path


__all__ = [
    "MeshOutside",
    "example_robot_data_dirs",
    "mesh_roots",
    "package_dirs",
    "resolve_mesh_path",
    "within",
]
