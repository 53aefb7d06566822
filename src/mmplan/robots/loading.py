"""Build the robot of a task file's ``robot`` section: a URDF, a whole mobile manipulator
(``planar_root``), an arm mounted on a differential-drive base or on the user's base URDF
(``base: {urdf, link}``), and load it in Pinocchio
(the last step of :mod:`mmplan.robots.pipeline`).

Composed URDFs are written once to a cache folder under a name that includes the hash
of their text (``$MMPLAN_CACHE``, default ``~/.cache/mmplan/robots``; the system's
temporary folder when that is not writable), so that the viewer and the wheel-geometry
reader find a real file and equal inputs share it.
"""

from __future__ import annotations

import hashlib
import os
import re
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

from ..data import packaged_robot, packaged_robots
from ..exceptions import JointNotFound, RobotBuildError, RobotLoadError, did_you_mean
from ..model import RobotModel
from ..output import write_atomic
from .library import MOBILE_MANIPULATORS, mobile_manipulator_urdf


def cache_dir() -> Path:
    """Folder of composed URDFs (created)."""
    configured = os.environ.get("MMPLAN_CACHE")
    candidates = [Path(configured)] if configured else []
    candidates += [
        Path.home() / ".cache" / "mmplan" / "robots",
        Path(tempfile.gettempdir()) / "mmplan-robots",
    ]
    for folder in candidates:
        try:
            folder.mkdir(parents=True, exist_ok=True)
            if os.access(folder, os.W_OK):
                return folder
        except OSError:
            continue
    raise RobotLoadError(f"no writable folder for composed URDFs among {candidates}")


def cached_urdf(text: str, name: str) -> Path:
    """Write ``text`` to ``<cache>/<name>-<sha256[:12]>.urdf`` (once) and return the path."""
    digest = hashlib.sha256(text.encode()).hexdigest()[:12]
    path = cache_dir() / f"{name}-{digest}.urdf"
    if not path.is_file() or path.read_text() != text:
        write_atomic(path, text)
    return path


class BuiltUrdf(NamedTuple):
    """The URDF a ``robot`` section built, for messages and for reproducing a run.

    Attributes:
        path: The file Pinocchio loads (the user's, or a composed one in :func:`cache_dir`).
        source: The user's file (or catalogue name) it was built from, as messages name it.
        sha256: SHA-256 of ``path``'s bytes (hex).
    """

    path: Path
    source: str
    sha256: str

    def record(self) -> dict[str, str]:
        """``{"path", "source", "sha256"}`` for summary.json."""
        return {"path": str(self.path), "source": self.source, "sha256": self.sha256}


def robot_urdf(cfg, resolve: Callable[[str], Path]) -> Path:
    """URDF file of a ``robot`` section (composed and cached when needed).

    Args:
        cfg: :class:`mmplan.config.RobotConfig` or :class:`mmplan.config.MountedRobotConfig`.
        resolve: Makes a task-file path absolute (relative to the task file).
    """
    return build_robot_urdf(cfg, resolve).path


def build_robot_urdf(
    cfg, resolve: Callable[[str], Path], wheels: tuple[str, str] | None = None
) -> BuiltUrdf:
    """:class:`BuiltUrdf` of a ``robot`` section: :func:`robot_urdf`'s file, the user's file
    it came from and its content hash. ``wheels``: the task file's ``platform.wheels``
    (right, left), used by ``planar_root`` instead of detecting them."""
    path, source = _build(cfg, resolve, wheels)
    return BuiltUrdf(path, source, hashlib.sha256(path.read_bytes()).hexdigest())


def _build(cfg, resolve: Callable[[str], Path], wheels) -> tuple[Path, str]:
    composed = hasattr(cfg, "arm") or cfg.planar_root or cfg.locked_joints
    if composed:
        # yourdfpy and trimesh (about 0.5 s): only for a robot that mmplan composes
        from . import pipeline

    if hasattr(cfg, "arm"):
        built = _compose_arm(pipeline, cfg, resolve, wheels)
        return cached_urdf(built.text, built.stem), built.source
    urdf = cfg.urdf
    catalogue = urdf in MOBILE_MANIPULATORS and not resolve(urdf).is_file()
    path = mobile_manipulator_urdf(urdf) if catalogue else resolve(urdf)
    if not path.is_file():
        path = _packaged_robot(urdf, path)
    label = f"example-robot-data:{urdf}" if catalogue else path.name
    shown = label if catalogue else str(path)
    if not composed:
        return path, shown
    built = pipeline.compose_whole(cfg, path, label, shown, wheels)
    return cached_urdf(built.text, built.stem), built.source


def _compose_arm(pipeline, cfg, resolve: Callable[[str], Path], wheels):
    """The arm of ``robot: {arm, ...}`` on mmplan's base or on ``base: {urdf, link}``."""
    dirs = [resolve(d) for d in cfg.package_dirs]
    if not hasattr(cfg.base, "urdf"):
        return pipeline.compose_mounted(cfg, resolve, package_dirs=dirs)
    mount = None if cfg.mount is None else {"xyz": cfg.mount.xyz, "rpy": cfg.mount.rpy}
    return pipeline.compose_on_base_urdf(
        cfg.base.urdf,
        cfg.base.link,
        cfg.arm,
        mount,
        resolve,
        locked_joints=cfg.locked_joints,
        prefix=cfg.prefix,
        wheels=wheels,
        package_dirs=[str(d) for d in dirs],
    )


def _packaged_robot(name: str, path: Path) -> Path:
    """The packaged robot ``name`` (``unicycle_scara``: ``robots/unicycle_scara.urdf``
    shipped with mmplan, :mod:`mmplan.data`) for a ``robot.urdf`` that is no file."""
    packaged = packaged_robot(name)
    if packaged is None:
        hint = "" if "/" in name else did_you_mean(name.removesuffix(".urdf"), packaged_robots())
        raise RobotLoadError(
            f"{path}: URDF file does not exist{hint} (packaged robots, named without "
            f"a path: {', '.join(packaged_robots())})"
        )
    return packaged


def load_robot(
    cfg, resolve: Callable[[str], Path], wheels: tuple[str, str] | None = None
) -> RobotModel:
    """:class:`RobotModel` of a ``robot`` section (its ``source_label`` the user's file, its
    ``built`` the :class:`BuiltUrdf`); RobotLoadError / MountError / PlatformError /
    JointNotFound name the file, arm, mount or joint at fault."""
    built = build_robot_urdf(cfg, resolve, wheels)
    model = RobotModel(built.path, source=built.source)
    model.built = built
    model.source_dirs = source_dirs(cfg, resolve)
    return model


def source_dirs(cfg, resolve: Callable[[str], Path]) -> tuple[str, ...]:
    """Folders of the URDF files a ``robot`` section names (the arm's and a base URDF's,
    or the URDF's) and its ``package_dirs``: a composed URDF lives in the cache, and its
    meshes in these folders, which the viewer's mesh sandbox
    (:func:`mmplan.viewer.geometry.mesh_roots`) and the collision geometry then accept."""
    if not hasattr(cfg, "arm"):
        names = [cfg.urdf]
    else:
        names = [cfg.arm, *([cfg.base.urdf] if hasattr(cfg.base, "urdf") else [])]
    files = [path for path in (resolve(name) for name in names) if path.is_file()]
    folders = [str(folder) for path in files for folder in (path.parent, *package_folders(path))]
    folders += [str(resolve(d)) for d in getattr(cfg, "package_dirs", ())]
    return tuple(dict.fromkeys(folders))


def package_folders(path: Path) -> list[Path]:
    """Folders ``<dir>/NAME`` of the ``package://NAME/...`` names in URDF ``path`` that
    resolve in the ROS layout (``dir`` the file's folder or one above it, as
    :func:`mmplan.robots.sources.package_file` resolves them)."""
    try:
        names = dict.fromkeys(re.findall(r"package://([^/\"'<>\s]+)/", path.read_text()))
    except (OSError, UnicodeDecodeError):
        return []
    found = []
    for name in names:
        for base in (path.parent, *path.parent.parents):
            if (base / name).is_dir():
                found.append(base / name)
                break
    return found


def robot_error_key(cfg, exc: Exception) -> str:
    """Dotted task-file key of an error raised while building the ``robot`` section: the
    ``key`` a :class:`~mmplan.exceptions.RobotBuildError` carries, ``robot.locked_joints``
    for an unknown locked joint; for a robot given as a URDF, ``robot.urdf`` otherwise."""
    if isinstance(exc, JointNotFound):
        return "robot.locked_joints"
    if not hasattr(cfg, "arm"):
        return "robot.urdf"
    if isinstance(exc, RobotBuildError):
        return exc.key
    return "robot.arm"


def planar_root_wheels(platform: Any) -> tuple[str, str] | None:
    """``platform.wheels`` (right, left) of a differential drive's section, for
    ``planar_root`` (which adds the planar joints of a two-wheeled base); None otherwise."""
    wheels = platform.wheels
    named = isinstance(wheels, (tuple, list)) and len(wheels) == 2  # not the side form
    return (wheels[0], wheels[1]) if named else None
