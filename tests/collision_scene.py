"""A small planar-root robot with primitive collision shapes and obstacles, for the tests
of :mod:`mmplan.collision` (written to a temporary folder)."""

from __future__ import annotations

from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

from mmplan.collision.config import parse_obstacles
from mmplan.collision.geometry import CollisionModel
from mmplan.collision.obstacles import add_obstacles
from mmplan.collision.pairs import select_pairs
from mmplan.model import RobotModel

URDF = """<?xml version="1.0"?>
<robot name="prims">
  <link name="world"/>
  <link name="x_link"/>
  <link name="y_link"/>
  <link name="base_link">
    <collision><origin xyz="0.1 0 0.15"/><geometry><sphere radius="0.2"/></geometry></collision>
  </link>
  <link name="link1">
    <collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="link2">
    <collision><origin xyz="0.2 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="link3">
    <collision><origin xyz="0.2 0.02 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="x_c" type="prismatic"><parent link="world"/><child link="x_link"/>
    <axis xyz="1 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="y_c" type="prismatic"><parent link="x_link"/><child link="y_link"/>
    <axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="theta" type="continuous"><parent link="y_link"/><child link="base_link"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/>
    <origin xyz="0.1 0 0.4"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="link2"/><child link="link3"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
"""

OBSTACLES = [
    {"name": "ball", "type": "sphere", "radius": 0.1, "xyz": [0.7, 0.1, 0.5]},
    {
        "name": "bar",
        "type": "capsule",
        "radius": 0.03,
        "length": 0.6,
        "xyz": [0.5, -0.2, 0.6],
        "rpy": [0.3, 1.2, 0.0],
    },
    {"name": "floor", "type": "plane", "normal": [0, 0, 1], "offset": -0.3},
]


def build(folder: Path, extra=()):
    """``(robot, collision, selection)``: the robot, its shapes plus a capsule on link3,
    the obstacles (and ``extra`` obstacle specs) and all non-adjacent pairs."""
    path = folder / "prims.urdf"
    path.write_text(URDF)
    robot = RobotModel(path)
    collision = CollisionModel(robot)
    model = robot.model
    frame = model.getFrameId("link3", pin.BODY)
    joint = model.frames[frame].parentJoint
    tilt = pin.SE3(pin.rpy.rpyToMatrix(0.0, 1.3, 0.2), np.array([0.1, -0.03, 0.01]))
    collision.add(
        "link3/capsule", "link3", joint, tilt, "capsule", coal.Capsule(0.03, 0.2), frame=frame
    )
    add_obstacles(collision, parse_obstacles([*OBSTACLES, *extra]), folder)
    return robot, collision, select_pairs(collision)
