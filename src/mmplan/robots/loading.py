"""Build the robot of a task file's ``robot`` section: a URDF, a whole mobile manipulator
(``planar_root``) or an arm mounted on a differential-drive base.

Composed URDFs are written once to a cache folder under a name that includes the hash
of their text (``$MMPLAN_CACHE``, default ``~/.cache/mmplan/robots``; the system's
temporary folder when that is not writable), so that the viewer and the wheel-geometry
reader find a real file and equal inputs share it.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

from ..exceptions import RobotLoadError, did_you_mean
from ..model import RobotModel
from ..output import write_atomic
from .library import MOBILE_MANIPULATORS, mobile_manipulator_urdf

if TYPE_CHECKING:
    from .base import BaseDescription

# .base, .mount and .wheels (yourdfpy, trimesh) are imported where a URDF is composed:
# a robot given as a plain URDF file needs none of them.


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


def base_from_config(cfg) -> BaseDescription:
    """:class:`BaseDescription` of a ``robot.base`` section."""
    from .base import BaseDescription

    return BaseDescription(
        wheel_radius=cfg.wheel_radius,
        half_axle=cfg.half_axle,
        wheel_width=cfg.wheel_width,
        body_size=tuple(cfg.body_size),
        body_offset=cfg.body_offset,
        body_elevation=cfg.body_elevation,
        name=cfg.name,
    )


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
    if hasattr(cfg, "arm"):
        from .mount import mount_arm, resolve_arm

        mount = None if cfg.mount is None else {"xyz": cfg.mount.xyz, "rpy": cfg.mount.rpy}
        arm = cfg.arm
        relative_to = resolve(".")
        text = mount_arm(
            base_from_config(cfg.base), arm, mount, cfg.locked_joints, relative_to=relative_to
        )
        source = resolve_arm(arm, relative_to)
        shown = str(source.path) if source.label == source.path.name else source.label
        return cached_urdf(text, Path(arm).stem), f"{shown} (mounted by mmplan)"
    urdf = cfg.urdf
    catalogue = urdf in MOBILE_MANIPULATORS and not resolve(urdf).is_file()
    path = mobile_manipulator_urdf(urdf) if catalogue else resolve(urdf)
    if not path.is_file():
        path = _packaged_robot(urdf, path)
    label = f"example-robot-data:{urdf}" if catalogue else path.name
    shown = label if catalogue else str(path)
    if cfg.planar_root:
        from .wheels import add_planar_root

        text = add_planar_root(path, cfg.locked_joints, wheels=wheels, label=label)
        return cached_urdf(text, f"{path.stem}_planar"), f"{shown} (with mmplan's planar root)"
    if cfg.locked_joints:
        from .mount import load_urdf, lock_joints, root_link, write_urdf

        robot = load_urdf(path).robot
        values = lock_joints(robot, dict(cfg.locked_joints), label)
        root_link(robot, str(path))
        text = write_urdf(robot, f" {label} with locked joints {sorted(values)} ")
        return cached_urdf(text, f"{path.stem}_locked"), f"{shown} (with locked joints)"
    return path, shown


def _packaged_robot(name: str, path: Path) -> Path:
    """The packaged robot ``name`` (``unicycle_scara``: ``robots/unicycle_scara.urdf``
    shipped with mmplan, :mod:`mmplan.data`) for a ``robot.urdf`` that is no file."""
    from ..data import packaged_robot, packaged_robots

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
    """Folders of the URDF files a ``robot`` section names (the arm's, or the URDF's):
    a composed URDF lives in the cache, and its meshes in these folders, which the
    viewer's mesh sandbox (:func:`mmplan.viewer.geometry.mesh_roots`) then accepts."""
    name = cfg.arm if hasattr(cfg, "arm") else cfg.urdf
    path = resolve(name)
    return (str(path.parent),) if path.is_file() else ()


def robot_error_key(cfg, exc: Exception) -> str:
    """Dotted task-file key of an error raised while building the ``robot`` section."""
    from ..exceptions import JointNotFound
    from .base import BaseError
    from .mount import CompositionError, MountError

    if not hasattr(cfg, "arm"):
        if isinstance(exc, JointNotFound):
            return "robot.locked_joints"
        return "robot.urdf"
    if isinstance(exc, BaseError):
        return "robot.base"
    if isinstance(exc, JointNotFound) or (isinstance(exc, MountError) and "locked" in str(exc)):
        return "robot.locked_joints"
    if isinstance(exc, MountError) and not isinstance(exc, CompositionError):
        return "robot.mount"
    return "robot.arm"
