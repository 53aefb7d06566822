"""URDF pre-check: loops, huge or deep trees and malformed XML are exit 2 naming the joint,
in bounded time and memory, before Pinocchio's parser (which segfaults on them) runs."""

from __future__ import annotations

import os
import resource
import subprocess
import sys

import pytest

from mmplan.exceptions import RobotLoadError

from .conftest import PAPER_URDF, ROOT, paper_config_copy

LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def urdf_with(tmp_path, extra: str, name: str = "robot.urdf", old: str = "</robot>"):
    """The paper URDF with ``extra`` inserted before ``old`` (default: at the end)."""
    text = PAPER_URDF.read_text()
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, extra + old, 1))
    return path


def chain(n: int, joint_type: str = "revolute") -> str:
    """``n`` links hung one below the other from ``ee``."""
    return "".join(
        f'<link name="x{i}"/><joint name="jx{i}" type="{joint_type}">'
        f'<parent link="{"ee" if i == 0 else f"x{i - 1}"}"/><child link="x{i}"/>'
        f'<axis xyz="0 0 1"/>{LIMIT}</joint>'
        for i in range(n)
    )


def validate(tmp_path, urdf) -> subprocess.CompletedProcess:
    """`mmplan validate` of the paper task on ``urdf``, in a process of its own (a
    segfault must not take pytest with it), under 3 GB of address space and 60 s."""
    import yaml

    config = paper_config_copy(tmp_path)
    data = yaml.safe_load(config.read_text())
    data["robot"]["urdf"] = str(urdf)
    config.write_text(yaml.safe_dump(data))

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (3 * 2**30, 3 * 2**30))

    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    return subprocess.run(
        [sys.executable, "-m", "mmplan.cli", "validate", str(config)],
        capture_output=True,
        text=True,
        timeout=60,
        env=env,
        preexec_fn=limit,
    )


@pytest.mark.parametrize(
    "case,extra,words",
    [
        (
            "joint loop",
            '<joint name="loop" type="fixed"><parent link="ee"/><child link="link_1"/></joint>',
            "joint 'loop': link 'link_1' is already the child of joint 'q_1'",
        ),
        ("4000-link chain", chain(4000, "fixed"), "is one more than 1000 links"),
        ("500 joints", chain(500), "past 128 degrees of freedom"),
        ("300 fixed joints deep", chain(300, "fixed"), "more than 256 joints from the root"),
    ],
)
def test_bad_trees_exit_2_naming_the_joint(tmp_path, case, extra, words):
    """A joint loop, a 4,000-link chain, 500 joints (12.7 GB in Pinocchio's Data) and a
    deep chain: exit 2 with one line naming the joint or the limit, no segfault (139),
    no traceback, within the memory limit."""
    done = validate(tmp_path, urdf_with(tmp_path, extra))
    assert done.returncode == 2, (case, done.returncode, done.stderr[-2000:])
    assert words in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert "robot.urdf" in done.stderr and ("joint '" in done.stderr or "link 'x" in done.stderr)


def test_undefined_entity_is_an_error_not_a_short_tree(tmp_path):
    """An undefined XML entity: one strict parse rejects the file (yourdfpy used to cut
    the tree short while Pinocchio read it all, a KeyError)."""
    urdf = urdf_with(tmp_path, ' note="&bogus;"', old=' name="ee"')
    done = validate(tmp_path, urdf)
    assert done.returncode == 2 and "Entity 'bogus' not defined" in done.stderr, done.stderr
    from mmplan.robots.urdf_tree import read_urdf

    with pytest.raises(RobotLoadError, match="not well-formed XML"):
        read_urdf(urdf)


def test_doctype_is_refused(tmp_path):
    """A DTD (entity declarations) is refused outright."""
    path = tmp_path / "dtd.urdf"
    path.write_text(
        '<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY a "b">]><robot name="r">'
        '<link name="a"/></robot>'
    )
    from mmplan.robots.urdf_tree import read_urdf

    with pytest.raises(RobotLoadError, match="DTD"):
        read_urdf(path)


@pytest.mark.parametrize(
    "joints,words",
    [
        (
            '<joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint>',
            "joint 'j': child link 'zz' is not defined",
        ),
        (
            '<joint name="j" type="fixed"><parent link="a"/><child link="a"/></joint>',
            "joint 'j' connects link 'a' to itself",
        ),
        (
            '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>'
            '<joint name="k" type="fixed"><parent link="b"/><child link="a"/></joint>',
            "closes a loop",
        ),
        ("", "expected one root link, found 2"),
    ],
)
def test_tree_errors_name_the_joint(tmp_path, joints, words):
    """Missing links, self-loops, pure loops (no root) and forests name what is wrong."""
    path = tmp_path / "r.urdf"
    path.write_text(f'<robot name="r"><link name="a"/><link name="b"/>{joints}</robot>')
    from mmplan.robots.urdf_tree import read_urdf

    with pytest.raises(RobotLoadError, match=words.replace("(", r"\(")):
        read_urdf(path)


def test_paper_urdf_tree():
    """The paper robot passes: one root, its depth, the wheels' cylinders read."""
    from mmplan.robots.urdf_tree import read_urdf

    tree = read_urdf(PAPER_URDF)
    assert tree.root == "world" and tree.depth == 6
    from mmplan.platforms.wheel_geometry import wheel_cylinder_radius

    assert wheel_cylinder_radius(tree, "phi_1") == pytest.approx(0.075)
