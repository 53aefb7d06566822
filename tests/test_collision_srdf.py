"""The SRDF writer (:mod:`mmplan.collision.srdf`, ``mmplan collisions``) and the
independent mesh check (:mod:`mmplan.collision.check`)."""

from __future__ import annotations

import numpy as np
import pytest
from lxml import etree

from mmplan.cli import main
from mmplan.collision.check import check_states
from mmplan.collision.geometry import CollisionModel
from mmplan.collision.pairs import read_srdf, select_pairs
from mmplan.collision.srdf import classify_pairs, link_pairs, sample_states, srdf_text
from mmplan.exceptions import CollisionError
from mmplan.model import RobotModel

from .conftest import ROOT

REASONS = {"Adjacent", "Default", "Always", "Never"}


def test_collisions_command_on_a_catalogue_arm(tmp_path, capsys):
    """`mmplan collisions ur5 -o F.srdf` writes valid XML, every entry with a MoveIt
    reason, the adjacent chain as Adjacent; mmplan reads it back."""
    out = tmp_path / "ur5.srdf"
    assert main(["collisions", "ur5", "-o", str(out), "--samples", "300"]) == 0
    printed = capsys.readouterr().out
    assert f"wrote {out}" in printed and "Adjacent" in printed
    root = etree.parse(str(out)).getroot()
    entries = root.findall("disable_collisions")
    assert root.tag == "robot" and entries
    assert {e.get("reason") for e in entries} <= REASONS
    pairs = {frozenset((e.get("link1"), e.get("link2"))): e.get("reason") for e in entries}
    assert pairs[frozenset(("base_link", "shoulder_link"))] == "Adjacent"
    assert pairs[frozenset(("upper_arm_link", "forearm_link"))] == "Adjacent"
    robot = RobotModel(ROOT / "robots" / "ur5_diffdrive.urdf")
    links = [n.removeprefix("arm_") for n in CollisionModel(robot).links]
    assert read_srdf(out, links)


def test_classification_rules(tmp_path):
    """Default = in contact at the initial state, Never = in no random state, Always =
    in >= 95 %; the random states lie within the joint limits."""
    robot = RobotModel(ROOT / "robots" / "ur5_diffdrive.urdf")
    collision = CollisionModel(robot)
    states = sample_states(robot, 200, np.random.default_rng(0))
    model = robot.model
    for j in range(1, model.njoints):
        joint = model.joints[j]
        if joint.nq == 1:
            lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
            values = states[:, joint.idx_v]
            assert np.all(values >= lo - 1e-12) and np.all(values <= hi + 1e-12)
    folded = np.zeros(robot.nv)
    folded[robot.index("shoulder_lift_joint")] = 1.2  # the upper arm down through the body
    reasons = classify_pairs(robot, collision, samples=200, initial=folded)
    by_pair = {frozenset((r.link1, r.link2)): r for r in reasons}
    assert len(reasons) == len(link_pairs(collision))
    assert by_pair[frozenset(("base_link", "upper_arm_link"))].reason == "Default"
    assert by_pair[frozenset(("wheel_right", "wheel_left"))].reason == "Never"
    for r in reasons:
        if r.reason == "Never":
            assert r.contacts == 0
        if r.reason == "Always":
            assert r.contacts >= 190
    text = srdf_text("ur5_diffdrive", reasons, 200)
    assert etree.fromstring(text.encode()).tag == "robot"
    with pytest.raises(CollisionError, match="samples"):
        classify_pairs(robot, collision, samples=0)


def test_independent_check_on_meshes():
    """The BVH-mesh check finds the upper arm inside the platform body where the hull
    distance is negative too, and nothing at the UR5 task's initial state."""
    robot = RobotModel(ROOT / "robots" / "ur5_diffdrive.urdf")
    q0 = np.zeros(robot.nv)
    for name, value in [
        ("shoulder_lift_joint", -1.2),
        ("elbow_joint", 1.5),
        ("wrist_1_joint", -1.9),
        ("wrist_2_joint", -1.57),
    ]:
        q0[robot.index(name)] = value
    folded = np.zeros(robot.nv)
    folded[robot.index("shoulder_lift_joint")] = 1.2
    report = check_states(robot, [q0, folded])
    assert report.samples == 2 and len(report.pairs) == 41
    assert report.samples_in_contact() == [1]
    assert ("base_link", "upper_arm_link") in report.contacts
    assert not check_states(robot, [folded], skip=[("base_link", "upper_arm_link")]).contacts.get(
        ("base_link", "upper_arm_link")
    )
    from mmplan.collision.constraints import CollisionConstraints

    collision = CollisionModel(robot)
    rows = CollisionConstraints(robot, collision, select_pairs(collision))
    hull_contacts = {(a, b) for a, b, _ in rows.contacts(folded)}
    assert set(report.contacts) <= hull_contacts  # hulls contain the meshes
