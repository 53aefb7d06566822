"""Task-file schema of collision avoidance: the ``collision`` section and ``obstacles``.

Obstacles are given in the world frame::

    obstacles:
      - {name: table, type: box, size: [0.8, 1.2, 0.05], xyz: [1.2, 0.0, 0.7], rpy: [0, 0, 0]}
      - {name: post, type: cylinder, radius: 0.05, length: 1.0, xyz: [0.8, -0.5, 0.5]}
      - {name: bar, type: capsule, radius: 0.03, length: 0.6, xyz: [1.0, 0.0, 1.1]}
      - {name: lamp, type: sphere, radius: 0.1, xyz: [1.0, 0.3, 0.9]}
      - {name: shelf, type: mesh, path: meshes/shelf.stl, scale: [1, 1, 1], xyz: [2.0, 0, 0]}
      - {name: floor, type: plane, normal: [0, 0, 1], offset: 0.0}

A box's ``size`` is its full edge lengths [m]; a cylinder and a capsule lie along their
local z (``length`` without the capsule's caps) [m]; ``rpy`` [rad] defaults to zero; a
plane is the half-space below it, ``normal^T x <= offset``. Each type is a member of the
obstacles family (:mod:`mmplan.obstacles`, registry ``OBSTACLES``), its section that
type's ``Config``. Errors name the key as ``obstacles[i].field``.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, TypeAlias

import pydantic
from pydantic import Field

from ..exceptions import ConfigError, did_you_mean
from ..obstacles import OBSTACLES
from ..schema import ByRegistry, PositiveReal, Section

_BY_TYPE = ByRegistry(OBSTACLES, what="obstacle type")

#: An ``obstacles`` entry: a registered obstacle type's section, by ``type``.
ObstacleConfig: TypeAlias = Annotated[Any, _BY_TYPE]


class CollisionConfig(Section):
    """``collision``: avoidance of self-collision and of the obstacles [m, m/s^2]."""

    enabled: bool = True
    self: bool = True
    security_distance: PositiveReal = 0.02
    self_security_distance: PositiveReal = 0.01
    detection_distance: PositiveReal = 0.15
    deceleration: PositiveReal = 1.0
    geometry: Literal["collision", "visual"] = "collision"
    ignore: list[tuple[str, str]] = []


class RobotSrdf(Section):
    """``robot.srdf``: the robot's SRDF (MoveIt convention), relative to the task file;
    its ``disable_collisions`` pairs are not checked (default: the catalogue arm's)."""

    srdf: str | None = Field(None, description="SRDF of the pairs not checked")


_adapter: dict[tuple[int, ...], Any] = {}


def _obstacle_list() -> Any:
    """The validator of an ``obstacles`` list, rebuilt when an obstacle type joined
    :data:`mmplan.obstacles.OBSTACLES` since (a plugin registered at import time)."""
    signature = _BY_TYPE.signature()
    if signature not in _adapter:
        _adapter.clear()
        _adapter[signature] = pydantic.TypeAdapter(list[ObstacleConfig])
    return _adapter[signature]


def parse_obstacles(data: Any, path: str | None = None) -> tuple[Any, ...]:
    """Validate a task file's ``obstacles`` list; ConfigError names ``obstacles[i].field``
    (unknown type, non-positive size, unknown key, duplicate name)."""
    if data is None:
        return ()
    if not isinstance(data, list):
        raise ConfigError(
            f"expected a list of obstacles, got {type(data).__name__}", path, "obstacles"
        )
    for i, item in enumerate(data):
        _check_keys(item, i, path)
    try:
        obstacles = tuple(_obstacle_list().validate_python(data))
    except pydantic.ValidationError as exc:
        error = max(exc.errors(), key=lambda e: len(e["loc"]))
        raise ConfigError(_message(error, data), path, obstacle_key(error["loc"])) from None
    seen: dict[str, int] = {}
    for i, obstacle in enumerate(obstacles):
        if obstacle.name in seen:
            first = seen[obstacle.name]
            raise ConfigError(
                f"duplicate obstacle name {obstacle.name!r} (also obstacles[{first}])",
                path,
                f"obstacles[{i}].name",
            )
        seen[obstacle.name] = i
    return obstacles


def _check_keys(item: Any, i: int, path: str | None) -> None:
    """ConfigError for a key obstacle ``i`` of its type does not have, naming
    ``obstacles[i].key`` and the closest valid key."""
    name = item.get("type") if isinstance(item, dict) else None
    kind = OBSTACLES.get(name) if isinstance(name, str) else None
    if kind is None:
        return
    fields = kind.Config.model_fields
    for key in item:
        if key not in fields:
            hint = did_you_mean(str(key), fields)
            raise ConfigError(
                f"unknown key, not permitted{hint}; valid keys: {', '.join(fields)}",
                path,
                f"obstacles[{i}].{key}",
            )


def obstacle_key(loc: tuple) -> str:
    """``obstacles[i].field[.j]`` of a pydantic error location inside the list."""
    parts = [p for p in loc if not (isinstance(p, str) and p.startswith("type["))]
    key = f"obstacles[{parts[0]}]" if parts else "obstacles"
    for part in parts[1:]:
        key += f"[{part}]" if isinstance(part, int) else f".{part}"
    return key


def _message(error: Any, data: list) -> str:
    msg = str(error["msg"]).removeprefix("Value error, ")
    if error["type"] == "invalid_type" and "valid types" in msg:
        item = data[error["loc"][0]] if isinstance(error["loc"][0], int) else None
        got = item.get("type") if isinstance(item, dict) else None
        return f"unknown obstacle type {got!r}; " + msg[msg.index("valid types") :]
    got = error.get("input")
    if error["type"] != "missing" and not isinstance(got, (dict, list)):
        msg += f" (got {got!r})"
    return msg
