"""The obstacles registry and its reader: the obstacles of a task file's list."""

from __future__ import annotations

from collections.abc import Iterable

from ..schema import Section
from .box import Box
from .capsule import Capsule
from .cylinder import Cylinder
from .mesh import Mesh
from .obstacle import Obstacle
from .plane import Plane
from .sphere import Sphere

#: Obstacle types by their task-file ``type`` (a new kind of obstacle: a file in this
#: package and a line here; the task-file schema follows).
OBSTACLES: dict[str, type[Obstacle]] = {
    "box": Box,
    "cylinder": Cylinder,
    "capsule": Capsule,
    "sphere": Sphere,
    "mesh": Mesh,
    "plane": Plane,
}


def build_obstacle(cfg: Section | Obstacle) -> Obstacle:
    """The :class:`Obstacle` of a validated ``obstacles`` entry (its type's
    ``from_config``); an Obstacle is returned as it is."""
    if isinstance(cfg, Obstacle):
        return cfg
    return OBSTACLES[cfg.type].from_config(cfg)  # type: ignore[attr-defined]


def build_obstacles(cfgs: Iterable[Section | Obstacle]) -> tuple[Obstacle, ...]:
    """:func:`build_obstacle` of each entry, in order."""
    return tuple(build_obstacle(cfg) for cfg in cfgs)


__all__ = ["OBSTACLES", "build_obstacle", "build_obstacles"]
