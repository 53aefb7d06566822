"""The obstacles family: a new obstacle type is one class plus one registry line; it
validates in a task file (its keys checked), joins the collision model (distances, the
step API's moves) and the viewer, and leaves the schema when unregistered."""

from __future__ import annotations

from typing import Literal

import coal
import numpy as np
import pytest
import yaml

from mmplan.cli import main
from mmplan.collision.config import parse_obstacles
from mmplan.config import load_task_file
from mmplan.exceptions import ConfigError
from mmplan.limits.collision import CollisionLimit
from mmplan.obstacles import (
    OBSTACLES,
    DrawnPart,
    Obstacle,
    PlacedObstacle,
    PlacedSection,
    build_obstacle,
)
from mmplan.planner import Planner
from mmplan.schema import PositiveReal
from mmplan.step import Controller

from .conftest import CONFIGS


class Cube(PlacedObstacle):
    """Throwaway plugin: a cube of edge ``edge`` [m] (a box under another type name)."""

    class Config(PlacedSection):
        type: Literal["cube"] = "cube"
        edge: PositiveReal

    shape_kind = "box"

    def __init__(self, name, edge, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)):
        super().__init__(name, xyz, rpy)
        self.edge = float(edge)

    def shape(self, folder, key):
        return coal.Box(self.edge, self.edge, self.edge)

    def parts(self):
        return [DrawnPart("cube", "box", (self.edge,) * 3, np.eye(4))]

    def bounding_radius(self):
        return self.edge * 3**0.5 / 2


FAR = [10.0, 10.0, 10.0]


def task(tmp_path, obstacle: dict):
    """The Z1 on a differential drive with one obstacle (far away at first)."""
    data = yaml.safe_load((CONFIGS / "z1_position_eq20.yaml").read_text())
    data["simulation"] = {"duration": 0.1, "dt": 0.01, "integrator": "rk4"}
    data["obstacles"] = [obstacle]
    path = tmp_path / f"{obstacle['type']}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def obstacle_distances(planner, name, xyz) -> list[float]:
    """Distances [m] of ``name``'s pairs after the step API moved it to ``xyz``."""
    controller = Controller.from_planner(planner)
    controller.set_obstacle_pose(name, xyz)
    q, _ = controller.initial_state()
    limit = next(lim for lim in planner.generator.limits if isinstance(lim, CollisionLimit))
    found = limit.collision.distances(q)
    return [
        float(d)
        for k, d in zip(found.index, found.distance, strict=True)
        if name in limit.collision.pair_names(int(k))
    ]


def test_every_registered_obstacle_is_a_family_member():
    """Each registered type is an Obstacle whose Config's ``type`` is its registry name."""
    for name, kind in OBSTACLES.items():
        assert issubclass(kind, Obstacle)
        assert kind.Config.model_fields["type"].default == name


def test_a_throwaway_obstacle_is_one_class_and_one_line(tmp_path, monkeypatch, capsys):
    """Registered by one line, a cube validates (its keys checked, its type among the
    valid ones), is built by the registry, measures the same distances as the box of its
    size wherever the step API moves both, and is drawn by the viewer."""
    monkeypatch.setitem(OBSTACLES, "cube", Cube)
    cube = {"name": "block", "type": "cube", "edge": 0.2, "xyz": FAR}
    with pytest.raises(ConfigError, match="did you mean 'edge'") as err:
        parse_obstacles([{"name": "block", "type": "cube", "egde": 0.2}])
    assert err.value.key == "obstacles[0].egde"
    with pytest.raises(ConfigError, match="unknown obstacle type 'cub'.*cube") as err:
        parse_obstacles([{**cube, "type": "cub"}])
    assert err.value.key == "obstacles[0]"
    path = task(tmp_path, cube)
    assert main(["validate", str(path)]) == 0, capsys.readouterr().err
    assert "block (box)" in capsys.readouterr().out
    loaded = load_task_file(path)
    assert isinstance(build_obstacle(loaded.config.obstacles[0]), Cube)
    box = {"name": "block", "type": "box", "size": [0.2] * 3, "xyz": FAR}
    planners = [Planner.from_yaml(path), Planner.from_yaml(task(tmp_path, box))]
    q, _ = Controller.from_planner(planners[0]).initial_state()
    planners[0].model.update(q)
    tool = planners[0].model.frame_placement(planners[0].model.frame_id("gripperStator"))
    near = np.asarray(tool.translation) + [0.2, 0.0, 0.0]
    cube_d, box_d = (obstacle_distances(p, "block", near) for p in planners)
    assert cube_d and cube_d == box_d  # seen next to the tool, as the box is

    from mmplan.viewer.obstacles import obstacle_parts, obstacle_points

    pytest.importorskip("meshcat")
    parts = obstacle_parts(loaded.config.obstacles[0], tmp_path)
    assert [name for name, _, _ in parts] == ["cube"]
    assert obstacle_points(loaded.config.obstacles).shape == (8, 3)


def test_the_throwaway_obstacle_leaves_the_schema_when_unregistered():
    """After the test above, its type is unknown again (the schema follows the registry)."""
    with pytest.raises(ConfigError, match="unknown obstacle type 'cube'"):
        parse_obstacles([{"name": "block", "type": "cube", "edge": 0.2}])
