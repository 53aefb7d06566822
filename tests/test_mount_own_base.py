"""Arms mounted on one's own base URDF (mmplan.robots.mount_on_urdf, ``mmplan mount --on``),
mesh names resolved per source file, and xacro leftovers refused."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from mmplan.cli import main
from mmplan.exceptions import MeshWarning, MountError, RobotLoadError
from mmplan.model import RobotModel
from mmplan.robots import mount_on_urdf
from mmplan.robots.loading import cached_urdf
from mmplan.robots.pipeline import compose_on_base_urdf

#: A triangle: enough of an STL for trimesh and the viewer.
STL = """solid t
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 0.1 0 0
vertex 0 0.1 0
endloop
endfacet
endsolid t
"""

BASE = """<robot name="my_base">
  <material name="Grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="base_link">
    <inertial><mass value="12"/><inertia ixx="0.4" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.6"/>
    </inertial>
    <visual><geometry><mesh filename="package://my_base/meshes/body.stl"/></geometry>
      <material name="Grey"/></visual>
  </link>
  {wheels}
</robot>"""

WHEEL = """<link name="{side}_wheel">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/>
    </geometry></visual>
  </link>
  <joint name="{side}_wheel_joint" type="continuous"><parent link="base_link"/>
    <child link="{side}_wheel"/><origin xyz="0 {y} 0.1"/><axis xyz="0 1 0"/></joint>"""

ARM = """<robot name="toy_arm">
  <material name="Grey"><color rgba="{grey} 1"/></material>
  <link name="{root}">
    <inertial><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual><geometry><mesh filename="meshes/link.stl"/></geometry><material name="Grey"/></visual>
  </link>
  <link name="l1">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.5"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.1 0 0"/><mass value="1"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="{root}"/><child link="l1"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.7" upper="1.8" effort="20" velocity="3"/>
  </joint>
  <joint name="tool_joint" type="fixed"><parent link="l2"/><child link="tool"/>
    <origin xyz="0.2 0 0"/></joint>
</robot>"""


def _base(tmp_path: Path) -> Path:
    """A two-wheel base in a ROS layout: ws/my_base/urdf/base.urdf with its mesh in
    ws/my_base/meshes, named package://my_base/meshes/body.stl."""
    package = tmp_path / "ws" / "my_base"
    (package / "meshes").mkdir(parents=True)
    (package / "urdf").mkdir()
    (package / "meshes" / "body.stl").write_text(STL)
    wheels = "\n  ".join(
        WHEEL.format(side=side, y=y) for side, y in (("right", -0.25), ("left", 0.25))
    )
    path = package / "urdf" / "base.urdf"
    path.write_text(BASE.format(wheels=wheels))
    return path


def _arm(tmp_path: Path, grey: str = "0.5 0.5 0.5", root: str = "arm_base") -> Path:
    """A 2-joint arm in another folder, with a mesh relative to its file."""
    folder = tmp_path / "arms"
    (folder / "meshes").mkdir(parents=True, exist_ok=True)
    (folder / "meshes" / "link.stl").write_text(STL)
    path = folder / f"arm_{root}.urdf"
    path.write_text(ARM.format(grey=grey, root=root))
    return path


def _compose(tmp_path: Path, **kwargs) -> Path:
    text = mount_on_urdf(_base(tmp_path), "base_link", _arm(tmp_path), (0.1, 0, 0.2), **kwargs)
    out = tmp_path / "out" / "composed.urdf"
    out.parent.mkdir(exist_ok=True)
    out.write_text(text)
    return out


def test_arm_on_own_base_loads_with_meshes_inertias_and_limits(tmp_path):
    """The composed URDF, in a third folder, loads in Pinocchio (planar root, then the
    base's wheels and the arm) and in yourdfpy with both sources' meshes; it keeps both
    sources' inertias and joint limits."""
    path = _compose(tmp_path)
    model = pin.buildModelFromUrdf(str(path))
    names = [model.names[j] for j in range(1, model.njoints)]
    assert names[:3] == ["x_c", "y_c", "theta"]
    assert set(names[3:]) == {"right_wheel_joint", "left_wheel_joint", "j1", "j2"}
    j2 = model.getJointId("j2")
    i = model.joints[j2].idx_q
    assert (model.lowerPositionLimit[i], model.upperPositionLimit[i]) == (-1.7, 1.8)
    assert model.velocityLimit[model.joints[j2].idx_v] == 3.0
    assert model.inertias[model.getJointId("j1")].mass == pytest.approx(1.5 + 0.0)
    urdf = yourdfpy.URDF.load(str(path), load_meshes=True, build_collision_scene_graph=False)
    meshes = [
        v.geometry.mesh.filename
        for link in urdf.robot.links
        for v in link.visuals
        if v.geometry.mesh is not None
    ]
    assert len(meshes) == 2 and all(Path(m).is_file() for m in meshes)
    assert urdf.link_map["base_link"].inertial.mass == 12.0
    assert np.allclose(np.diag(urdf.link_map["base_link"].inertial.inertia), (0.4, 0.5, 0.6))
    assert len(urdf.scene.geometry) >= 2  # the meshes were read
    text = path.read_text()
    assert (
        "Wheels (right, left): right_wheel_joint, left_wheel_joint; r = 0.1 m, a = 0.25 m" in text
    )


def test_arm_on_own_base_plans_with_mmplan_run(tmp_path):
    """`mmplan mount ARM --on BASE --at LINK -o X` writes a robot that `mmplan run` plans
    as is (differential drive, wheels read from the URDF)."""
    out = tmp_path / "robot" / "mine.urdf"
    argv = ["mount", str(_arm(tmp_path)), "--on", str(_base(tmp_path)), "--at", "base_link"]
    assert main([*argv, "--xyz", "0.1", "0", "0.2", "-o", str(out)]) == 0
    task = tmp_path / "task.yaml"
    task.write_text(
        f"""robot: {{urdf: {out}}}
platform: {{type: differential_drive}}
task: {{type: position, frame: tool, components: [x, y]}}
reference: {{type: point, position: [1.0, 0.3]}}
initial_state: {{q: {{j2: 0.5}}}}
simulation: {{duration: 0.1, dt: 0.02}}
"""
    )
    run = tmp_path / "run"
    argv = ["run", str(task), "--out", str(run), "--quiet", "--no-figures", "--no-animation"]
    code = main(argv)
    assert code == 0
    summary = json.loads((run / "summary.json").read_text())
    assert summary["status"] == "ok" and summary["steps"] == 5
    assert summary["constraint_residual_max"] < 1e-9  # both wheels roll without slip
    header = (run / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert {"right_wheel_joint", "left_wheel_joint", "j1", "j2"} <= set(header)


def test_name_clashes_are_refused_or_prefixed(tmp_path):
    """An arm link named like a base link is refused, naming it; --prefix renames it."""
    base, arm = _base(tmp_path), _arm(tmp_path, root="base_link")
    with pytest.raises(MountError, match=r"\['base_link'\] clash with the base's"):
        mount_on_urdf(base, "base_link", arm)
    text = mount_on_urdf(base, "base_link", arm, prefix="arm_")
    model = pin.buildModelFromXML(text)
    assert model.existFrame("arm_base_link") and model.existFrame("base_link")
    code = main(["mount", str(arm), "--on", str(base), "-o", str(tmp_path / "x.urdf")])
    assert code == 2


def test_materials_merged_when_equal_and_renamed_when_not(tmp_path):
    """Two materials named Grey: one when they are the same colour, the arm's renamed
    (and its visuals with it) when they differ."""
    base = _base(tmp_path)
    same = yourdfpy.URDF.load(
        str(_write(tmp_path / "same.urdf", mount_on_urdf(base, None, _arm(tmp_path)))),
        load_meshes=False,
    )
    assert [m.name for m in same.robot.materials] == ["Grey"]
    other = _arm(tmp_path, grey="0.9 0.1 0.1", root="arm_root")
    text = mount_on_urdf(base, None, other, prefix="arm_")
    robot = yourdfpy.URDF.load(str(_write(tmp_path / "d.urdf", text)), load_meshes=False).robot
    colours = {m.name: tuple(m.color.rgba) for m in robot.materials}
    assert colours == {"Grey": (0.5, 0.5, 0.5, 1.0), "arm_Grey": (0.9, 0.1, 0.1, 1.0)}
    arm_root = next(link for link in robot.links if link.name == "arm_root")
    assert arm_root.visuals[0].material.name == "arm_Grey"
    pin.buildModelFromXML(text)  # no "material 'Grey' is not unique"


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def test_package_uri_resolution_and_unresolved_mesh_warning(tmp_path):
    """package://NAME/... resolves against a folder NAME above the URDF or a given
    package folder; one found nowhere is a MeshWarning naming the mesh."""
    base = _base(tmp_path)
    moved = tmp_path / "elsewhere" / "base.urdf"
    moved.parent.mkdir()
    moved.write_text(base.read_text())
    arm = _arm(tmp_path)
    with pytest.warns(MeshWarning, match="package://my_base/meshes/body.stl"):
        text = mount_on_urdf(moved, None, arm)
    assert 'filename="package://my_base/meshes/body.stl"' in text
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshWarning)
        text = mount_on_urdf(moved, None, arm, package_dirs=[tmp_path / "ws"])
    assert str((tmp_path / "ws" / "my_base" / "meshes" / "body.stl").resolve()) in text


def test_unresolved_mesh_warns_in_mmplan_mount(tmp_path, capsys):
    """`mmplan mount` prints the unresolved mesh as a warning line and still writes."""
    arm = _arm(tmp_path)
    arm.write_text(arm.read_text().replace("meshes/link.stl", "package://nowhere/link.stl"))
    assert main(["mount", str(arm), "-o", str(tmp_path / "c.urdf")]) == 0
    err = capsys.readouterr().err
    assert "warning: " in err and "package://nowhere/link.stl" in err


def test_xacro_leftover_is_a_clean_error(tmp_path, capsys):
    """An attribute holding $(...) or ${...} is an error naming element and attribute and
    saying to run xacro (exit 2 from the CLI)."""
    base = _base(tmp_path)
    base.write_text(
        base.read_text().replace(
            '<origin xyz="0 -0.25 0.1"/>', '<origin xyz="$(optenv X 0 -0.25 0.1)"/>'
        )
    )
    with pytest.raises(
        RobotLoadError,
        match=r"attribute 'xyz' of <origin> of <joint> 'right_wheel_joint'.*run xacro first",
    ):
        mount_on_urdf(base, None, _arm(tmp_path))
    arm = _arm(tmp_path)
    arm.write_text(arm.read_text().replace('upper="2.5"', 'upper="${pi}"'))
    assert main(["mount", str(arm), "-o", str(tmp_path / "c.urdf")]) == 2
    err = capsys.readouterr().err
    assert "attribute 'upper' of <limit> of <joint> 'j1'" in err and "xacro" in err


def test_task_file_form_composes_relative_to_the_task_file(tmp_path):
    """The composer of ``robot: {base: {urdf, link}, arm, mount}`` takes task-file paths
    relative to the task file's folder; the robot loads in mmplan's model."""
    _base(tmp_path), _arm(tmp_path)
    built = compose_on_base_urdf(
        "ws/my_base/urdf/base.urdf",
        "base_link",
        "arms/arm_arm_base.urdf",
        {"xyz": [0.1, 0.0, 0.2]},
        lambda p: tmp_path / p,
    )
    model = RobotModel(cached_urdf(built.text, built.stem))
    assert model.coordinate_names[:3] == ("x_c", "y_c", "theta")
    assert {"j1", "j2", "right_wheel_joint", "left_wheel_joint"} <= set(model.coordinate_names)


def _task_file_form(tmp_path: Path, extra: str = "") -> Path:
    """A task file in its own folder with ``robot: {base: {urdf, link}, arm, mount}``,
    paths relative to it (the base in a ROS layout, the arm in a third folder)."""
    _base(tmp_path), _arm(tmp_path)
    task = tmp_path / "tasks" / "task.yaml"
    task.parent.mkdir()
    task.write_text(
        f"""robot:
  base: {{urdf: ../ws/my_base/urdf/base.urdf, link: base_link}}
  arm: ../arms/arm_arm_base.urdf
  mount: {{xyz: [0.1, 0, 0.2]}}{extra}
platform: {{type: differential_drive}}
task: {{type: position, frame: tool, components: [x, y]}}
reference: {{type: point, position: [1.0, 0.3]}}
initial_state: {{q: {{j2: 0.5}}}}
simulation: {{duration: 0.1, dt: 0.02}}
"""
    )
    return task


def test_task_file_form_runs_and_draws_the_meshes_of_both_sources(tmp_path, capsys):
    """`mmplan run` on ``robot: {base: {urdf, link}, arm, mount}`` builds the robot,
    plans it and writes animation.html with both sources' meshes (the base URDF's folder
    and its package are inside the viewer's mesh sandbox): no warning."""
    task = _task_file_form(tmp_path)
    run = tmp_path / "run"
    assert main(["run", str(task), "--out", str(run), "--quiet", "--no-figures"]) == 0
    assert "warning" not in capsys.readouterr().err
    summary = json.loads((run / "summary.json").read_text())
    assert summary["status"] == "ok" and summary["constraint_residual_max"] < 1e-9
    assert (run / "animation.html").is_file()
    resolved = (run / "config.resolved.yaml").read_text()
    assert str(tmp_path / "ws" / "my_base" / "urdf" / "base.urdf") in resolved


def test_package_dirs_of_the_task_file_resolve_the_arms_meshes(tmp_path):
    """``robot.package_dirs`` resolves an arm's ``package://NAME/...`` meshes (mmplan's
    base and a base URDF alike), and its folders join loading.source_dirs."""
    from mmplan.config import load_task_file
    from mmplan.robots.loading import load_robot, source_dirs

    shared = tmp_path / "shared" / "toy_meshes" / "meshes"
    shared.mkdir(parents=True)
    (shared / "link.stl").write_text(STL)
    arm = _arm(tmp_path)
    arm.write_text(
        arm.read_text().replace("meshes/link.stl", "package://toy_meshes/meshes/link.stl")
    )
    task = _task_file_form(tmp_path, "\n  package_dirs: [../shared]")
    loaded = load_task_file(task)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshWarning)
        model = load_robot(loaded.config.robot, loaded.resolve)
    urdf = yourdfpy.URDF.load(str(model.urdf_path), build_scene_graph=False, load_meshes=False)
    meshes = [
        v.geometry.mesh.filename
        for link in urdf.robot.links
        for v in link.visuals
        if v.geometry.mesh is not None
    ]
    assert len(meshes) == 2 and all(Path(m).is_file() or "package://" in m for m in meshes)
    dirs = source_dirs(loaded.config.robot, loaded.resolve)
    assert str(tmp_path / "shared") in dirs
    assert str(tmp_path / "ws" / "my_base" / "urdf") in dirs


def test_skipped_animation_names_the_run_folder_not_its_temporary_sibling(
    tmp_path, capsys, monkeypatch
):
    """An animation that cannot be built is skipped with a warning that names the run
    folder (``<out>/animation.html``), never the hidden folder the run is written in."""
    import mmplan.viewer.cli as viewer_cli
    from mmplan.exceptions import ViewerError

    def refuse(runs, options):
        raise ViewerError("mesh 'body.stl' not found")

    monkeypatch.setattr(viewer_cli, "build_scene_reporting", refuse)
    task = _task_file_form(tmp_path)
    run = tmp_path / "run"
    assert main(["run", str(task), "--out", str(run), "--quiet", "--no-figures"]) == 0
    err = capsys.readouterr().err
    assert f"warning: {run / 'animation.html'} not written: mesh 'body.stl' not found" in err
    assert err.count(str(tmp_path)) == 1  # no other folder named


def test_arm_on_a_four_wheel_base_urdf_runs_as_skid_steer(tmp_path):
    """A vendor-style four-wheel base URDF: the wheels are grouped by side, the planar
    root goes under their centroid, and the task-file form plans it with every wheel
    turning (both wheels of a side together)."""
    task = _task_file_form(tmp_path)
    base = tmp_path / "ws" / "my_base" / "urdf" / "base.urdf"
    wheels = "\n  ".join(
        WHEEL.format(side=side, y=y).replace(f'xyz="0 {y} 0.1"', f'xyz="{x} {y} 0.1"')
        for side, x, y in (("fr", 0.2, -0.25), ("fl", 0.2, 0.25), ("rr", -0.2, -0.25),
                           ("rl", -0.2, 0.25))
    )  # fmt: skip
    base.write_text(BASE.format(wheels=wheels))
    run = tmp_path / "run"
    argv = ["run", str(task), "--out", str(run), "--quiet", "--no-figures", "--no-animation"]
    assert main(argv) == 0
    summary = json.loads((run / "summary.json").read_text())
    assert summary["status"] == "ok" and summary["constraint_residual_max"] < 1e-9
    header, *rows = (run / "trajectory.csv").read_text().splitlines()
    names = header.split(",")
    last = dict(zip(names, map(float, rows[-1].split(",")), strict=True))
    assert last["fr_wheel_joint_dot"] == pytest.approx(last["rr_wheel_joint_dot"], abs=1e-9)
    assert last["fl_wheel_joint_dot"] == pytest.approx(last["rl_wheel_joint_dot"], abs=1e-9)
    assert abs(last["fl_wheel_joint_dot"]) > 1e-3
