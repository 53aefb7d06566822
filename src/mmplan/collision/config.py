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
plane is the half-space below it, ``normal^T x <= offset``. Errors name the key as
``obstacles[i].field``.
"""

from __future__ import annotations

import functools
import math
from typing import Annotated, Any, Literal

import pydantic
from pydantic import Field, model_validator

from ..exceptions import ConfigError, did_you_mean
from ..schema import ByType, PositiveReal, Real, Section

Vector3 = tuple[Real, Real, Real]


class _Placed(Section):
    """Name and world pose of an obstacle [m, rad]."""

    name: str = Field(min_length=1, max_length=100)
    xyz: Vector3 = (0.0, 0.0, 0.0)
    rpy: Vector3 = (0.0, 0.0, 0.0)


class BoxObstacle(_Placed):
    type: Literal["box"] = "box"
    size: tuple[PositiveReal, PositiveReal, PositiveReal]


class CylinderObstacle(_Placed):
    type: Literal["cylinder"] = "cylinder"
    radius: PositiveReal
    length: PositiveReal


class CapsuleObstacle(_Placed):
    type: Literal["capsule"] = "capsule"
    radius: PositiveReal
    length: PositiveReal


class SphereObstacle(_Placed):
    type: Literal["sphere"] = "sphere"
    radius: PositiveReal


class MeshObstacle(_Placed):
    """A mesh file under the task file's folder (its convex hull is used)."""

    type: Literal["mesh"] = "mesh"
    path: str = Field(min_length=1)
    scale: tuple[PositiveReal, PositiveReal, PositiveReal] = (1.0, 1.0, 1.0)


class PlaneObstacle(Section):
    """The half-space ``normal^T x <= offset`` (``normal`` need not be unit)."""

    type: Literal["plane"] = "plane"
    name: str = Field(min_length=1, max_length=100)
    normal: Vector3 = (0.0, 0.0, 1.0)
    offset: Real = 0.0

    @model_validator(mode="after")
    def _nonzero(self) -> PlaneObstacle:
        if not math.hypot(*self.normal) > 1e-9:
            raise ValueError("normal must not be zero")
        return self


Obstacle = Annotated[
    BoxObstacle
    | CylinderObstacle
    | CapsuleObstacle
    | SphereObstacle
    | MeshObstacle
    | PlaneObstacle,
    ByType(),
]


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


@functools.cache
def _obstacles_adapter() -> Any:
    """The validator of an ``obstacles`` list, built on first use (building it costs
    tens of milliseconds, and most task files have no obstacles)."""
    return pydantic.TypeAdapter(list[Obstacle])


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
        obstacles = tuple(_obstacles_adapter().validate_python(data))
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


_BY_TYPE = {
    kind.model_fields["type"].default: kind
    for kind in (
        BoxObstacle,
        CylinderObstacle,
        CapsuleObstacle,
        SphereObstacle,
        MeshObstacle,
        PlaneObstacle,
    )
}


def _check_keys(item: Any, i: int, path: str | None) -> None:
    """ConfigError for a key obstacle ``i`` of its type does not have, naming
    ``obstacles[i].key`` and the closest valid key."""
    kind = _BY_TYPE.get(item.get("type")) if isinstance(item, dict) else None
    if kind is None:
        return
    fields = kind.model_fields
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
