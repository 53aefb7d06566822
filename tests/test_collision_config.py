"""The obstacle schema (:mod:`mmplan.collision.config`) and obstacle shapes
(:mod:`mmplan.collision.obstacles`): bad specs are errors naming obstacles[i].field."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan.collision.config import CollisionConfig, parse_obstacles
from mmplan.collision.geometry import CollisionModel
from mmplan.collision.obstacles import add_obstacles
from mmplan.exceptions import ConfigError
from mmplan.model import RobotModel

from .conftest import ROOT

ISSUE_EXAMPLE = [
    {
        "name": "table",
        "type": "box",
        "size": [0.8, 1.2, 0.05],
        "xyz": [1.2, 0.0, 0.7],
        "rpy": [0, 0, 0],
    },
    {"name": "post", "type": "cylinder", "radius": 0.05, "length": 1.0, "xyz": [0.8, -0.5, 0.5]},
    {"name": "bar", "type": "capsule", "radius": 0.03, "length": 0.6, "xyz": [1.0, 0.0, 1.1]},
    {"name": "lamp", "type": "sphere", "radius": 0.1, "xyz": [1.0, 0.3, 0.9]},
    {
        "name": "shelf",
        "type": "mesh",
        "path": "meshes/shelf.stl",
        "scale": [1, 1, 1],
        "xyz": [2.0, 0, 0],
    },
    {"name": "floor", "type": "plane", "normal": [0, 0, 1], "offset": 0.0},
]

CUBE_STL = (
    """solid cube
"""
    + "".join(
        f"facet normal 0 0 0\nouter loop\nvertex {a}\nvertex {b}\nvertex {c}\nendloop\nendfacet\n"
        for a, b, c in [
            ("0 0 0", "1 0 0", "1 1 0"),
            ("0 0 0", "1 1 0", "0 1 0"),
            ("0 0 1", "1 0 1", "1 1 1"),
            ("0 0 1", "1 1 1", "0 1 1"),
            ("0 0 0", "1 0 0", "1 0 1"),
            ("0 0 0", "1 0 1", "0 0 1"),
            ("0 1 0", "1 1 0", "1 1 1"),
            ("0 1 0", "1 1 1", "0 1 1"),
        ]
    )
    + "endsolid cube\n"
)


def test_issue_example_parses_and_builds(tmp_path):
    """The issue's six obstacles validate and become coal shapes on the world joint; rpy
    defaults to zero; the plane is the half-space below it."""
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "shelf.stl").write_text(CUBE_STL)
    obstacles = parse_obstacles(ISSUE_EXAMPLE)
    assert [o.type for o in obstacles] == ["box", "cylinder", "capsule", "sphere", "mesh", "plane"]
    assert obstacles[1].rpy == (0.0, 0.0, 0.0)
    collision = CollisionModel(RobotModel(ROOT / "robots" / "ur5_diffdrive.urdf"))
    before = collision.count
    indices = add_obstacles(collision, obstacles, tmp_path)
    assert indices == list(range(before, before + 6))
    assert all(collision.objects[i].joint == 0 and collision.objects[i].obstacle for i in indices)
    plane = collision.geometry_model.geometryObjects[indices[-1]].geometry
    np.testing.assert_allclose(plane.n, [0, 0, 1])
    assert collision.objects[indices[4]].kind == "convex"


@pytest.mark.parametrize(
    ("entry", "key", "message"),
    [
        (
            {"name": "a", "type": "cone", "radius": 1},
            "obstacles[0]",
            "unknown obstacle type 'cone'",
        ),
        ({"name": "a", "type": "box", "size": [1, 0, 1]}, "obstacles[0].size[1]", "greater than 0"),
        ({"name": "a", "type": "sphere", "radius": -0.1}, "obstacles[0].radius", "greater than 0"),
        ({"name": "a", "type": "cylinder", "radius": 0.1}, "obstacles[0].length", "required"),
        (
            {"name": "a", "type": "sphere", "radius": 0.1, "colour": 1},
            "obstacles[0].colour",
            "not permitted",
        ),
        (
            {"name": "a", "type": "plane", "normal": [0, 0, 0]},
            "obstacles[0]",
            "normal must not be zero",
        ),
        ({"type": "sphere", "radius": 0.1}, "obstacles[0].name", "required"),
    ],
)
def test_bad_obstacles_name_the_key(entry, key, message):
    """Unknown type, non-positive size, missing or unknown key: ConfigError naming the key."""
    with pytest.raises(ConfigError, match=message) as info:
        parse_obstacles([entry], "task.yaml")
    assert info.value.key == key
    assert str(info.value).startswith(f"task.yaml: key '{key}'")


def test_duplicate_names_and_not_a_list():
    """Two obstacles of one name, or obstacles not a list: errors naming the key."""
    ball = {"name": "ball", "type": "sphere", "radius": 0.1}
    with pytest.raises(ConfigError, match="duplicate obstacle name 'ball'") as info:
        parse_obstacles([ball, {**ball, "xyz": [1, 0, 0]}])
    assert info.value.key == "obstacles[1].name"
    with pytest.raises(ConfigError, match="expected a list"):
        parse_obstacles({"ball": ball})
    assert parse_obstacles(None) == ()


def test_mesh_obstacles_stay_in_the_task_folder(tmp_path):
    """A mesh outside the task file's folder, missing or not a mesh: errors naming
    obstacles[i].path; an obstacle named like a link is an error too."""
    collision = CollisionModel(RobotModel(ROOT / "robots" / "ur5_diffdrive.urdf"))
    outside = tmp_path / "outside.stl"
    outside.write_text(CUBE_STL)
    task = tmp_path / "task"
    task.mkdir()
    (task / "bad.stl").write_text("not a mesh")
    for path, message in [
        ("../outside.stl", "outside the task file's folder"),
        ("none.stl", "does not exist"),
        ("bad.stl", "does not load|no vertices"),
    ]:
        spec = parse_obstacles([{"name": "m", "type": "mesh", "path": path}])
        with pytest.raises(ConfigError, match=message) as info:
            add_obstacles(collision, spec, task)
        assert info.value.key == "obstacles[0].path"
    with pytest.raises(ConfigError, match="is a link") as info:
        add_obstacles(
            collision, parse_obstacles([{"name": "base_link", "type": "sphere", "radius": 1}]), task
        )
    assert info.value.key == "obstacles[0].name"


def test_collision_section_defaults():
    """The collision section's defaults: on, self-collision on, d_s 0.02 / 0.01 m,
    detection 0.15 m; unknown keys are refused."""
    cfg = CollisionConfig()
    assert cfg.enabled and cfg.self and cfg.geometry == "collision"
    assert (cfg.security_distance, cfg.self_security_distance, cfg.detection_distance) == (
        0.02,
        0.01,
        0.15,
    )
    assert CollisionConfig.model_validate({"self": False, "ignore": [["a", "b"]]}).ignore == [
        ("a", "b")
    ]
    with pytest.raises(Exception, match="Extra inputs"):
        CollisionConfig.model_validate({"sefl": False})
