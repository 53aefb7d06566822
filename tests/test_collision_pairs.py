"""Pair selection of :mod:`mmplan.collision.pairs`: adjacency, SRDF, ignore, wheels on the
floor; and the collision model's shapes (:mod:`mmplan.collision.geometry`)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mmplan.collision.config import parse_obstacles
from mmplan.collision.geometry import CollisionModel
from mmplan.collision.obstacles import add_obstacles
from mmplan.collision.pairs import (
    adjacent_links,
    catalogue_srdf,
    mounted_rename,
    read_srdf,
    select_pairs,
    srdf_link_names,
)
from mmplan.exceptions import CollisionError
from mmplan.model import RobotModel
from mmplan.robots.library import package_dirs

from .conftest import ROOT

UR5 = ROOT / "robots" / "ur5_diffdrive.urdf"


@pytest.fixture(scope="module")
def ur5():
    robot = RobotModel(UR5)
    return robot, CollisionModel(robot)


def link_pairs(collision, selection):
    return {
        frozenset((collision.objects[a].link, collision.objects[b].link))
        for a, b in selection.pairs
    }


def test_shapes_follow_the_urdf(ur5):
    """One shape per <collision>, on the joint and at the placement Pinocchio's own
    URDF reader gives; meshes as hulls; the planar root's links have none."""
    robot, collision = ur5
    reference = pin.buildGeomFromUrdf(
        robot.model, str(UR5), pin.COLLISION, package_dirs=package_dirs()
    )
    assert collision.count == len(reference.geometryObjects)
    for mine, theirs in zip(
        collision.geometry_model.geometryObjects, reference.geometryObjects, strict=True
    ):
        assert mine.parentJoint == theirs.parentJoint
        assert mine.placement.isApprox(theirs.placement, 1e-9)
    kinds = {o.link: o.kind for o in collision.objects}
    assert kinds["base_link"] == "box" and kinds["upper_arm_link"] == "convex"
    assert {"world", "x_link", "y_link"} <= set(collision.links_without_geometry)


def test_paper_robot_has_no_geometry():
    """The paper's robot has no collision elements: every link is reported."""
    robot = RobotModel(ROOT / "robots" / "unicycle_scara.urdf")
    collision = CollisionModel(robot)
    assert collision.count == 0
    assert set(collision.links_without_geometry) == set(collision.links)
    assert select_pairs(collision).pairs == ()


def test_visual_geometry_option():
    """geometry='visual' takes the <visual> elements; anything else is an error."""
    robot = RobotModel(UR5)
    visual = CollisionModel(robot, geometry="visual")
    assert visual.count >= 11
    with pytest.raises(CollisionError, match="collision, visual"):
        CollisionModel(robot, geometry="meshes")


def test_adjacent_links_moveit_rule(ur5):
    """Adjacent: the same body (through the fixed mount), or parent and child joints,
    bridging bodies without shapes; not two joints apart, not siblings."""
    _, collision = ur5
    adjacent = adjacent_links(collision)
    for a, b in [
        ("base_link", "arm_base_link"),  # fixed mount: one body
        ("base_link", "shoulder_link"),  # through the fixed mount, one joint
        ("base_link", "wheel_right"),
        ("shoulder_link", "upper_arm_link"),
        ("wrist_3_link", "ee_link"),
    ]:
        assert frozenset((a, b)) in adjacent, (a, b)
    for a, b in [
        ("base_link", "upper_arm_link"),
        ("wheel_right", "wheel_left"),
        ("upper_arm_link", "wrist_1_link"),
    ]:
        assert frozenset((a, b)) not in adjacent, (a, b)
    kept = link_pairs(collision, select_pairs(collision))
    assert frozenset(("base_link", "upper_arm_link")) in kept
    assert frozenset(("base_link", "shoulder_link")) not in kept


def test_srdf_disables_pairs(ur5, tmp_path):
    """An SRDF's disable_collisions removes the pair with its reason."""
    _, collision = ur5
    srdf = tmp_path / "r.srdf"
    srdf.write_text(
        '<robot name="r"><disable_collisions link1="base_link" link2="upper_arm_link" '
        'reason="Never"/></robot>'
    )
    disabled = read_srdf(srdf, collision.links)
    selection = select_pairs(collision, disabled=disabled)
    assert frozenset(("base_link", "upper_arm_link")) not in link_pairs(collision, selection)
    assert selection.removed[frozenset(("base_link", "upper_arm_link"))] == "Never"


def test_srdf_unknown_link_is_an_error(ur5, tmp_path):
    """An SRDF naming a link the robot lacks is an error naming it (Pinocchio skips it)."""
    _, collision = ur5
    srdf = tmp_path / "r.srdf"
    srdf.write_text(
        '<robot name="r">\n<disable_collisions link1="base_link" link2="uper_arm_link"/></robot>'
    )
    with pytest.raises(CollisionError, match=r"line 2.*link2='uper_arm_link'.*upper_arm_link"):
        read_srdf(srdf, collision.links)
    srdf.write_text("<robot><disable_collisions link1=")
    with pytest.raises(CollisionError, match="does not parse"):
        read_srdf(srdf, collision.links)
    with pytest.raises(CollisionError, match="does not exist"):
        read_srdf(tmp_path / "none.srdf", collision.links)


def test_catalogue_srdf_on_a_mounted_arm(ur5):
    """example-robot-data's UR5 SRDF applies to the mounted UR5: its base_link is the
    mounted arm_base_link; its disabled wrist pairs leave the selection."""
    _, collision = ur5
    path = catalogue_srdf("ur5")
    assert path is not None and catalogue_srdf("nothing") is None
    rename = mounted_rename(srdf_link_names(path), collision.links)
    assert rename == {"base_link": "arm_base_link"}
    disabled = read_srdf(path, collision.links, rename)
    kept = link_pairs(collision, select_pairs(collision, disabled=disabled))
    assert frozenset(("wrist_1_link", "wrist_3_link")) not in kept
    assert frozenset(("arm_base_link", "upper_arm_link")) not in kept
    assert frozenset(("base_link", "upper_arm_link")) in kept  # the platform's body stays


def test_ignore_list(ur5):
    """collision.ignore removes link pairs; an unknown name is an error naming it."""
    _, collision = ur5
    selection = select_pairs(collision, ignore=[("base_link", "upper_arm_link")])
    assert frozenset(("base_link", "upper_arm_link")) not in link_pairs(collision, selection)
    with pytest.raises(CollisionError, match="'upper_arm'.*upper_arm_link"):
        select_pairs(collision, ignore=[("base_link", "upper_arm")])
    assert len(select_pairs(collision, self_collision=False).pairs) == 0


def test_obstacle_pairs_and_wheels_on_the_floor(tmp_path):
    """Obstacles pair with every robot shape, not with each other; a plane not with the
    wheels (ground_links)."""
    robot = RobotModel(UR5)
    collision = CollisionModel(robot)
    add_obstacles(
        collision,
        parse_obstacles(
            [
                {"name": "floor", "type": "plane"},
                {
                    "name": "post",
                    "type": "cylinder",
                    "radius": 0.05,
                    "length": 1.0,
                    "xyz": [1, 0, 0.5],
                },
            ]
        ),
        tmp_path,
    )
    selection = select_pairs(collision, ground_links=["wheel_right", "wheel_left"])
    pairs = link_pairs(collision, selection)
    assert frozenset(("floor", "post")) not in pairs
    assert frozenset(("floor", "wheel_right")) not in pairs
    assert frozenset(("post", "wheel_right")) in pairs
    assert frozenset(("floor", "upper_arm_link")) in pairs
    assert all(
        collision.objects[b].obstacle or not collision.objects[a].obstacle
        for a, b in selection.pairs
    )


def test_build_collision_for_the_ur5_task():
    """build_collision applies the catalogue UR5 SRDF (renamed on the mount), the wheels'
    floor exemption and the section's distances; the UR5 task starts clear."""
    from mmplan.collision import CollisionConfig, build_collision

    robot = RobotModel(UR5)
    floor = parse_obstacles([{"name": "floor", "type": "plane"}])
    rows = build_collision(
        robot,
        CollisionConfig(detection_distance=0.2),
        floor,
        arm="ur5",
        wheel_joints=["phi_1", "phi_2"],
    )
    pairs = link_pairs(rows.collision, rows.selection)
    assert frozenset(("wrist_1_link", "wrist_3_link")) not in pairs
    assert frozenset(("floor", "wheel_left")) not in pairs
    assert frozenset(("floor", "base_link")) in pairs
    assert rows.detection_distance == 0.2
    q0 = np.zeros(robot.nv)
    for name, value in [
        ("shoulder_lift_joint", -1.2),
        ("elbow_joint", 1.5),
        ("wrist_1_joint", -1.9),
    ]:
        q0[robot.index(name)] = value
    rows.check_initial_state(q0)
