"""Collision avoidance as a limit: the rows ``J_d q'' >= lb_d - c`` of every pair closer
than the detection distance (:mod:`mmplan.collision.constraints`), one step at a time.

No pair within the detection distance: no row, and the generator returns its closed form
bit for bit. The rows are hard like every limit's; only the task rows are relaxed, when
nothing else is feasible (:mod:`mmplan.limits.bounded_solve`).

The collision modules (the collision model, coal's distances, their kernels) are
imported when a limit is built: a task whose robot has no shapes never loads them.
"""

from __future__ import annotations

import functools
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import CollisionError, ConfigError, MmplanError
from ..model import RobotModel
from .limit import Limit, LimitRecording, StepConstraints

if TYPE_CHECKING:
    from ..collision.constraints import CollisionConstraints, CollisionRows
    from ..collision.record import CollisionRecord


class CollisionLimit(Limit):
    """Rows of :class:`~mmplan.collision.CollisionConstraints` as a limit.

    Attributes:
        collision: The constraints (pairs, distances, the task's obstacles).
        last: The rows of the latest :meth:`constraints` call (what the recorder reads
            for the sample just computed; never read back by the plan).
    """

    def __init__(self, collision: CollisionConstraints):
        self.collision = collision
        self.last: CollisionRows | None = None

    def constraints(
        self, model: RobotModel, q: np.ndarray, q_dot: np.ndarray, dt: float
    ) -> StepConstraints:
        """``G = J_d`` (r, nv), ``row_lower = lb_d - c`` (r,), no upper side, for the r
        pairs within the detection distance at ``q``; ``StepConstraints()`` when r = 0."""
        rows = self.collision.evaluate(q, q_dot, dt)
        self.last = rows
        if rows.distances.count == 0:
            return StepConstraints()
        return StepConstraints(G=rows.G, row_lower=rows.lower)

    @property
    def restricts(self) -> bool:
        return bool(self.collision.selection.pairs)

    def recording(self, n: int) -> CollisionRecording:
        """The distances, rows and events of each sample (``Result.collision``)."""
        return CollisionRecording(self, n)

    def set_obstacle_pose(self, name: str, xyz, rpy=(0.0, 0.0, 0.0)) -> bool:
        """Move obstacle ``name`` to ``xyz`` [m], ``rpy`` [rad] in the world (next step
        on); raises CollisionError for an unknown obstacle or a plane."""
        self.collision.set_obstacle_pose(name, xyz, rpy)
        return True

    def check_initial(self, q: np.ndarray, q_dot: np.ndarray, path: str | None = None) -> list:
        """Raise ConfigError (key ``initial_state.q``) naming both links (or obstacle and
        link) of every pair in contact at ``q``."""
        try:
            self.collision.check_initial_state(q)
        except CollisionError as exc:
            raise ConfigError(str(exc), path, "initial_state.q") from None
        return []

    @classmethod
    def from_config(cls, model: RobotModel, cfg: Any, **context: Any) -> CollisionLimit | None:
        """The task file's ``collision`` section, ``obstacles`` and ``robot.srdf``
        (``context``: ``path``, the task file; ``wheels``, the wheel joints, whose links
        may touch a floor plane). None when ``collision.enabled`` is false or no pair is
        left (a robot without collision geometry and no obstacle)."""
        section = getattr(cfg, "collision", None)
        if section is None or not section.enabled:
            return None
        path = context.get("path")
        folder = Path(path).parent if path else Path.cwd()
        robot = cfg.robot
        srdf = getattr(robot, "srdf", None)
        srdf_path = (folder / srdf).resolve() if srdf else None
        if srdf_path is not None and not srdf_path.is_file():
            raise ConfigError(f"SRDF file not found: {srdf_path}", path, "robot.srdf")
        if not _has_shapes(model.urdf_path, section.geometry):
            return None  # no robot shape, no pair (and no mesh library loaded)
        from ..collision.build import build_collision

        arm = getattr(robot, "arm", None) or _catalogue_arm(str(getattr(robot, "urdf", "")))
        try:
            built = build_collision(
                model,
                section,
                getattr(cfg, "obstacles", ()),
                folder,
                srdf=srdf_path,
                arm=arm,
                wheel_joints=context.get("wheels", ()),
            )
        except ConfigError as exc:
            raise ConfigError(exc.detail, path, exc.key) from None
        except MmplanError as exc:
            raise ConfigError(str(exc), path, _key_of(str(exc), srdf_path)) from None
        return cls(built) if built.selection.pairs else None


class CollisionRecording(LimitRecording):
    """:class:`~mmplan.collision.record.CollisionSamples` of a run, filled from the rows
    the limit computed for each sample (:attr:`CollisionLimit.last`)."""

    field = "collision"

    def __init__(self, limit: CollisionLimit, n: int):
        from ..collision.record import CollisionSamples

        self.limit = limit
        self.samples = CollisionSamples(limit.collision, n)

    def sample(self, k: int, t: float, q_dot: np.ndarray, evaluation: Any) -> None:
        # the limit's rows of this sample: computed at (q, q') just before ``evaluation``
        self.samples.sample(k, t, q_dot, self.limit.last, evaluation)

    def result(self, count: int) -> CollisionRecord:
        return self.samples.record(count)


def _catalogue_arm(urdf: str) -> str | None:
    """The catalogue arm a robot file is built on, by its name (``panda_diffdrive``:
    panda), whose SRDF then applies; None when none is."""
    from ..collision.pairs import CATALOGUE_SRDF

    stem = Path(urdf).stem
    return next((arm for arm in CATALOGUE_SRDF if stem == arm or stem.startswith(arm + "_")), None)


def _has_shapes(urdf_path: str, geometry: str) -> bool:
    """Whether the URDF has any ``<collision>`` (or ``<visual>``) element with a
    geometry (unreadable: True, the collision model reports it); read once per file
    version (size and modification time) and process: a sweep builds it a point."""
    try:
        info = os.stat(urdf_path)
    except OSError:
        return True
    return _file_has_shapes(str(urdf_path), geometry, info.st_size, info.st_mtime_ns)


@functools.lru_cache(maxsize=64)
def _file_has_shapes(urdf_path: str, geometry: str, size: int, mtime_ns: int) -> bool:
    """:func:`_has_shapes` of the file's version of ``size`` bytes at ``mtime_ns``."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(urdf_path).getroot()
    except (OSError, ET.ParseError):
        return True
    return any(element.find("geometry") is not None for element in root.iter(geometry))


def _key_of(message: str, srdf: Path | None) -> str:
    """The task-file key a collision build error belongs to."""
    if message.startswith("collision.ignore"):
        return "collision.ignore"
    if "srdf" in message.lower() or (srdf is not None and str(srdf) in message):
        return "robot.srdf"
    return "collision"


__all__ = ["CollisionLimit"]
