"""Viewer without a browser: URDF geometry, mesh paths, frames, FK, scene, HTML, server."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import urllib.request
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from mmplan.model import RobotModel
from mmplan.result import Result
from mmplan.viewer import ViewerError, ViewOptions, ViewRun, build_scene
from mmplan.viewer.animation import quaternions_xyzw
from mmplan.viewer.geometry import example_robot_data_dirs, load_visuals, resolve_mesh_path
from mmplan.viewer.html import offline_problems, static_html, write_animation
from mmplan.viewer.motion import (
    compute_motion,
    frame_indices,
    frame_stride,
    manipulability_ellipsoid,
)
from mmplan.viewer.objects import visual_node_transform, visual_object

from .conftest import CONFIGS, PAPER_URDF

PANDA = Path("panda_description/urdf/panda.urdf")


def fake_result(model: RobotModel, q: np.ndarray, dt: float, platform=(), m: int = 2) -> Result:
    """A Result holding trajectory ``q`` (for geometry tests on robots mmplan cannot plan)."""
    n = len(q)
    z = np.zeros
    return Result(
        coordinate_names=model.coordinate_names,
        component_names=("x", "y")[:m],
        platform_indices=np.array(platform, dtype=int),
        wheel_indices=np.array([], int),
        generator="test",
        dt=dt,
        duration=dt * (n - 1),
        t=dt * np.arange(n),
        q=q,
        q_dot=z((n, model.nv)),
        q_ddot=z((n, model.nv)),
        error=z((n, m)),
        error_rate=z((n, m)),
        reference=z((n, m)),
        manipulability=z(n),
        constraint_residual=z(n),
        switching=z(n),
    )


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    """A 2 s Eq. (20) run of the paper's task."""
    from mmplan.config import load_task_file
    from mmplan.planner import Planner

    text = (CONFIGS / "paper_eq20.yaml").read_text().replace("duration: 30.0", "duration: 2.0")
    text = text.replace("../robots/", f"{PAPER_URDF.parent}/")
    path = tmp_path_factory.mktemp("cfg") / "short.yaml"
    path.write_text(text)
    planner = Planner.from_task_file(load_task_file(path))
    return planner, planner.run()


# ----------------------------------------------------------------- geometry
def test_paper_visuals_are_primitives_with_urdf_sizes_and_colours():
    """The paper URDF's visuals load per link with their URDF kind, size and colour."""
    shapes = {s.name: s for s in load_visuals(PAPER_URDF)}
    assert shapes["platform_body"].kind == "box"
    assert shapes["platform_body"].size == (1.15, 0.5, 0.12)
    assert shapes["platform_body"].link == "base_link"
    assert shapes["platform_body"].rgba == (0.25, 0.45, 0.75, 1.0)  # named robot material
    assert shapes["wheel_left_tyre"].kind == "cylinder"
    assert shapes["wheel_left_tyre"].size == (0.075, 0.04)
    assert shapes["ee_tool"].kind == "sphere" and shapes["ee_tool"].size == (0.04,)
    assert {s.link for s in shapes.values()} == {
        "base_link",
        "wheel_right",
        "wheel_left",
        "link_1",
        "link_2",
        "ee",
    }


def test_cylinder_node_turns_three_js_y_axis_onto_urdf_z_axis():
    """A cylinder's node maps three.js's cylinder axis (local y) onto the URDF axis (z)."""
    tyre = next(s for s in load_visuals(PAPER_URDF) if s.name == "wheel_right_tyre")
    T = visual_node_transform(tyre)
    urdf_axis = tyre.transform_link_to_visual[:3, :3] @ np.array([0.0, 0.0, 1.0])
    np.testing.assert_allclose(T[:3, :3] @ np.array([0.0, 1.0, 0.0]), urdf_axis, atol=1e-12)
    # the tyre (rpy = pi/2 about x) is a wheel: its axis is the link's y axis
    np.testing.assert_allclose(np.abs(urdf_axis), [0.0, 1.0, 0.0], atol=1e-12)
    lowered = visual_object(tyre).lower()
    geometry = lowered["geometries"][0]
    assert geometry["type"] == "CylinderGeometry"
    assert geometry["height"] == 0.04 and geometry["radiusTop"] == 0.075


def test_example_robot_data_located_from_distribution_files():
    """example-robot-data's robots folder is found through importlib.metadata."""
    dirs = example_robot_data_dirs()
    assert dirs, "example-robot-data is a dependency and must be found"
    assert (dirs[1] / PANDA).is_file()


def test_panda_meshes_resolve_from_package_urls():
    """panda.urdf's package:// .dae meshes resolve to files and lower to Collada objects."""
    urdf = example_robot_data_dirs()[1] / PANDA
    shapes = load_visuals(urdf)
    meshes = [s for s in shapes if s.kind == "mesh"]
    assert len(meshes) >= 10
    assert all(s.mesh_path.is_file() and s.mesh_format == "dae" for s in meshes)
    link1 = next(s for s in meshes if s.link == "panda_link1")
    assert link1.mesh_path.name == "link1.dae"
    obj = visual_object(link1).lower()["object"]
    assert obj["type"] == "_meshfile_object" and obj["format"] == "dae"
    assert "<COLLADA" in obj["data"]


def test_relative_and_missing_mesh_paths(tmp_path):
    """A relative mesh path resolves against the URDF folder; a missing one names itself."""
    (tmp_path / "meshes").mkdir()
    stl = tmp_path / "meshes" / "part.stl"
    stl.write_bytes(b"\0" * 80 + (0).to_bytes(4, "little"))
    urdf = tmp_path / "robot.urdf"
    assert resolve_mesh_path("meshes/part.stl", urdf, []) == stl
    assert resolve_mesh_path(f"file://{stl}", urdf, []) == stl
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "m.stl").write_bytes(stl.read_bytes())
    assert resolve_mesh_path("package://pkg/m.stl", urdf, [tmp_path]) == tmp_path / "pkg" / "m.stl"
    with pytest.raises(ViewerError, match="nothere.stl"):
        resolve_mesh_path("meshes/nothere.stl", urdf, [])
    with pytest.raises(ViewerError, match="package 'nopkg'"):
        resolve_mesh_path("package://nopkg/m.stl", urdf, [tmp_path])


def test_mesh_scale_folded_into_node_transform(tmp_path):
    """A URDF mesh scale ends up in the visual node's transform."""
    stl = tmp_path / "part.stl"
    stl.write_bytes(b"\0" * 80 + (0).to_bytes(4, "little"))
    urdf = tmp_path / "r.urdf"
    urdf.write_text(
        '<robot name="r"><link name="a"><visual><origin xyz="1 0 0"/><geometry>'
        '<mesh filename="part.stl" scale="2 3 4"/></geometry></visual></link></robot>'
    )
    (shape,) = load_visuals(urdf)
    assert shape.kind == "mesh" and shape.size == (2.0, 3.0, 4.0)
    np.testing.assert_allclose(
        visual_node_transform(shape), [[2, 0, 0, 1], [0, 3, 0, 0], [0, 0, 4, 0], [0, 0, 0, 1]]
    )
    assert visual_object(shape).lower()["geometries"][0]["format"] == "stl"


# ----------------------------------------------------------------- frames and math
def test_frame_stride_and_indices():
    """Subsampling keeps every stride-th sample and caps the frame rate."""
    assert frame_stride(0.01, None) == 1
    assert frame_stride(0.01, 100) == 1
    assert frame_stride(0.01, 50) == 2
    assert frame_stride(0.01, 30) == 4  # ceil(3.33): 25 frames/s <= 30
    assert frame_stride(0.05, 60) == 1
    np.testing.assert_array_equal(frame_indices(7, 3), [0, 3, 6])
    assert len(frame_indices(201, 2)) == 101
    assert len(frame_indices(3001, 4)) == 751


def test_quaternions_match_pinocchio_and_stay_continuous(rng):
    """Quaternions (x, y, z, w) equal Pinocchio's up to sign, consecutive ones agree in sign."""
    R = np.stack([pin.exp3(rng.normal(size=3) * 2) for _ in range(200)])
    q = quaternions_xyzw(R)
    for Rk, qk in zip(R, q, strict=True):
        ref = pin.Quaternion(Rk).coeffs()  # (x, y, z, w)
        assert min(np.linalg.norm(qk - ref), np.linalg.norm(qk + ref)) < 1e-12
    smooth = np.stack([pin.exp3(np.array([0.0, 0.0, a])) for a in np.linspace(0, 12, 400)])
    qs = quaternions_xyzw(smooth)
    assert np.all(np.sum(qs[1:] * qs[:-1], axis=1) > 0)


def test_manipulability_ellipsoid_axes_and_volume(rng):
    """Ellipsoid axes are a rotation, semi-axes multiply to sqrt(det(J J^T))."""
    J = rng.normal(size=(2, 2))
    R, radii = manipulability_ellipsoid(J, [0, 1])
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    assert radii[2] == 0.0
    assert radii[0] * radii[1] == pytest.approx(np.sqrt(np.linalg.det(J @ J.T)))
    # J maps the unit disc onto the ellipse: J J^T = R diag(r^2) R^T on the task plane
    M = (R[:2, :2] * radii[:2] ** 2) @ R[:2, :2].T
    np.testing.assert_allclose(M, J @ J.T, atol=1e-12)


def test_motion_is_forward_kinematics_of_result(paper_run, paper_model):
    """Link placements and the end-effector come from Pinocchio FK of Result.q."""
    planner, result = paper_run
    links = ["base_link", "link_2", "ee"]
    motion = compute_motion(
        planner.model, result, links, "ee", (0, 1), tuple(planner.generator.arm_indices)
    )
    for i in (0, 57, len(result.t) - 1):
        paper_model.update(result.q[i])
        for j, link in enumerate(links):
            M = paper_model.frame_placement(paper_model.frame_id(link))
            np.testing.assert_allclose(
                motion.transforms_world_to_link[i, j], M.homogeneous, atol=1e-12
            )
        # reference overlay: d(t) in x, y, the end-effector's z
        np.testing.assert_allclose(motion.reference_position[i, :2], result.reference[i])
        assert motion.reference_position[i, 2] == pytest.approx(motion.ee_position[i, 2])
        # e = f(q) - d: the end-effector overlay minus the reference overlay is the error
        np.testing.assert_allclose(
            motion.ee_position[i, :2] - result.reference[i], result.error[i], atol=1e-9
        )
        x, y = result.q[i, planner.platform.platform_indices[:2]]
        np.testing.assert_allclose(motion.platform_position[i], [x, y, 0.0])
    manip = np.prod(motion.ellipse_radii[:, :2], axis=1)
    np.testing.assert_allclose(manip, result.manipulability, rtol=1e-6, atol=1e-9)


# ----------------------------------------------------------------- scene and HTML
def test_scene_animates_every_link_with_one_key_per_frame(paper_run):
    """Each animated node has ceil(N / stride) keys at frames 0..F-1 and fps 1/(stride dt)."""
    planner, result = paper_run
    run = ViewRun.from_planner("paper", planner, result)
    scene = build_scene([run], ViewOptions(max_fps=50, ellipsoid=True))
    (layout,) = scene.runs
    stride = frame_stride(result.dt, 50)
    frames = len(frame_indices(len(result.t), stride))
    assert len(layout.sample_indices) == frames == scene.num_frames == 101
    (animation,) = [c for c in scene.commands if c["type"] == "set_animation"]
    paths = {a["path"] for a in animation["animations"]}
    assert set(layout.link_paths.values()) <= paths
    assert f"{layout.root}/overlays/manipulability" in paths
    for clip in (a["clip"] for a in animation["animations"]):
        assert clip["fps"] == pytest.approx(1.0 / (stride * result.dt))
        for track in clip["tracks"]:
            assert [k["time"] for k in track["keys"]] == list(range(frames))
    set_objects = {c["path"] for c in scene.commands if c["type"] == "set_object"}
    for name in ("reference", "reference_point", "ee_trace", "platform_path"):
        assert f"{layout.root}/overlays/{name}" in set_objects
    assert f"{layout.link_paths['wheel_left']}/wheel_left_tyre" in set_objects


def test_every_sample_is_a_frame_without_fps_cap(paper_run):
    """--view-fps 0 (max_fps None) gives one frame per sample."""
    planner, result = paper_run
    scene = build_scene([ViewRun.from_planner("p", planner, result)], ViewOptions(max_fps=None))
    assert scene.num_frames == len(result.t) == 201


def test_static_html_is_self_contained(paper_run, tmp_path):
    """animation.html inlines meshcat's viewer and loads nothing from the network."""
    planner, result = paper_run
    scene = build_scene([ViewRun.from_planner("p", planner, result)])
    path = write_animation(tmp_path / "animation.html", scene)
    page = path.read_text()
    assert offline_problems(page) == []
    assert "MeshCat" in page and "handle_command_bytearray" in page
    assert "<script src" not in page
    assert offline_problems('<script src="https://cdn.example/x.js"></script>')
    assert offline_problems('<img src="//example.org/a.png">')
    assert static_html(scene).count('"') > len(scene.commands)


def test_planner_does_not_import_meshcat():
    """Importing mmplan, planning and the viewer package leave meshcat unimported."""
    code = (
        "import sys, mmplan, mmplan.planner, mmplan.cli, mmplan.viewer;"
        "print(json.dumps([m for m in sys.modules if m.split('.')[0] == 'meshcat']))"
    )
    out = subprocess.run(
        [sys.executable, "-c", "import json;" + code], capture_output=True, text=True, check=True
    ).stdout
    assert json.loads(out) == []


def test_missing_meshcat_gives_install_hint(monkeypatch):
    """Without meshcat, building a scene object says how to install it."""
    from mmplan.viewer.errors import require_meshcat

    monkeypatch.setitem(sys.modules, "meshcat", None)
    with pytest.raises(ViewerError, match="pip install meshcat"):
        require_meshcat()


def test_wrong_q_shape_is_rejected(paper_model):
    """A q array of the wrong width is a ViewerError, not a traceback."""
    bad = fake_result(paper_model, np.zeros((3, paper_model.nv)), 0.1)
    bad.q = np.zeros((3, 2))
    with pytest.raises(ViewerError, match="shape"):
        compute_motion(paper_model, bad, ["base_link"], "ee", (0, 1), (5, 6))


# ----------------------------------------------------------------- server
def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_connect_to_absent_server_is_a_clear_error():
    """--zmq-url with nothing listening fails fast with a message naming the URL."""
    from mmplan.viewer.server import MeshcatServer

    url = f"tcp://127.0.0.1:{_free_port()}"
    with pytest.raises(ViewerError, match=f"no meshcat server answers at --zmq-url {url}"):
        MeshcatServer.connect(url, timeout=0.5)


def test_busy_web_port_moves_to_next_free_port(paper_run):
    """With port 7000 taken, the server serves on another port, says so, and answers."""
    from mmplan.viewer.server import MeshcatServer

    blocker = socket.socket()
    blocker.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # despite TIME_WAIT
    try:
        try:
            blocker.bind(("0.0.0.0", 7000))
            blocker.listen(1)
        except OSError:
            pass  # someone else listens on 7000: the server must move all the same
        with MeshcatServer.start() as server:
            assert not server.web_url.startswith("http://127.0.0.1:7000/")
            assert any("port 7000 is busy" in n for n in server.notes)
            planner, result = paper_run
            server.send(build_scene([ViewRun.from_planner("p", planner, result)]))
            with urllib.request.urlopen(server.web_url, timeout=10) as reply:
                assert reply.status == 200 and b"MeshCat" in reply.read()
            process = server.process
        assert process.poll() is not None  # closed: the server process is gone
    finally:
        blocker.close()


def test_reference_overlay_takes_position_columns_of_a_pose_reference(paper_model, rng):
    """For a pose task (x, y, z, rx, ry, rz) the reference overlay is d's first 3 columns."""
    q = rng.normal(size=(4, paper_model.nv))
    result = fake_result(paper_model, q, 0.1)
    result.reference = rng.normal(size=(4, 6))
    motion = compute_motion(paper_model, result, ["base_link"], "ee", (0, 1, 2, -1, -1, -1), (5, 6))
    np.testing.assert_allclose(motion.reference_position, result.reference[:, :3])
    none = compute_motion(paper_model, result, ["base_link"], "ee", (-1,) * 6, (5, 6))
    assert none.reference_position is None


def test_run_without_meshcat_plans_and_warns(tmp_path, monkeypatch, capsys):
    """Without meshcat, mmplan run still plans and writes its files, warning that
    animation.html was not written; --view then fails with the install hint (exit 2)."""
    from mmplan.cli import main

    text = (CONFIGS / "paper_eq20.yaml").read_text().replace("duration: 30.0", "duration: 0.5")
    config = tmp_path / "short.yaml"
    config.write_text(text.replace("../robots/", f"{PAPER_URDF.parent}/"))
    monkeypatch.setitem(sys.modules, "meshcat", None)
    assert main(["run", str(config), "--out", str(tmp_path / "o"), "--quiet", "--no-figures"]) == 0
    assert (tmp_path / "o" / "trajectory.csv").is_file()
    assert not (tmp_path / "o" / "animation.html").exists()
    assert "animation.html not written" in capsys.readouterr().err
    assert (
        main(
            [
                "run",
                str(config),
                "--out",
                str(tmp_path / "o"),
                "--quiet",
                "--no-figures",
                "--no-animation",
                "--view",
            ]
        )
        == 2
    )
    assert "pip install meshcat" in capsys.readouterr().err


# ----------------------------------------------------------------- overlay colours
def _set_objects(scene):
    return {c["path"]: c["object"] for c in scene.commands if c["type"] == "set_object"}


def _line_points(obj) -> np.ndarray:
    """Vertices (K, 3) of a lowered meshcat Line."""
    ext = obj["geometries"][0]["data"]["attributes"]["position"]["array"]
    return np.frombuffer(ext.data, dtype=np.float32).reshape(-1, 3)


def test_each_run_traces_in_its_generator_colour(paper_run):
    """Two runs (Eq. (13), Eq. (20)) get the figures' red and blue end-effector traces and
    distinct lighter platform paths; the reference keeps its green."""
    import copy

    from mmplan.figures.style import GENERATOR_COLORS

    planner, result = paper_run
    as_eq13 = copy.copy(result)
    as_eq13.generator = "eq13"
    scene = build_scene(
        [ViewRun.from_planner("a", planner, as_eq13), ViewRun.from_planner("b", planner, result)]
    )
    objects = _set_objects(scene)

    def colour(path):
        return objects[path]["materials"][0]["color"]

    red, blue = (int(GENERATOR_COLORS[g][1:], 16) for g in ("eq13", "eq20"))
    assert colour("/meshcat/a/overlays/ee_trace") == red
    assert colour("/meshcat/b/overlays/ee_trace") == blue
    platforms = {colour(f"/meshcat/{r}/overlays/platform_path") for r in "ab"}
    assert len(platforms) == 2 and not platforms & {red, blue}
    assert colour("/meshcat/a/overlays/reference") == colour("/meshcat/b/overlays/reference")


def test_reference_line_is_drawn_above_the_trace(paper_run):
    """The reference line lies REFERENCE_LIFT above d(t) and is sent after the trace, so a
    trace that tracks it does not hide it."""
    from mmplan.viewer.scene import REFERENCE_LIFT

    planner, result = paper_run
    scene = build_scene([ViewRun.from_planner("p", planner, result)])
    (layout,) = scene.runs
    objects = _set_objects(scene)
    reference = _line_points(objects["/meshcat/p/overlays/reference"])
    np.testing.assert_allclose(
        reference,
        layout.motion.reference_position + [0.0, 0.0, REFERENCE_LIFT],
        atol=1e-6,
    )
    assert REFERENCE_LIFT > 0
    order = [c["path"] for c in scene.commands if c["type"] == "set_object"]
    assert order.index("/meshcat/p/overlays/reference") > order.index(
        "/meshcat/p/overlays/ee_trace"
    )


# ----------------------------------------------------------------- --zmq-url
@pytest.mark.parametrize(
    "url", ["foo", "tcp://127.0.0.1", "tcp://:6000", "tcp://h:0", "tcp://h:99999", "http://h:6000"]
)
def test_malformed_zmq_urls_are_refused(url):
    """An address that is not tcp://HOST:PORT is a ViewerError naming it, also in connect
    (no raw zmq error)."""
    from mmplan.viewer.server import MeshcatServer, check_zmq_url

    with pytest.raises(ViewerError, match="tcp://HOST:PORT") as exc:
        check_zmq_url(url)
    assert repr(url) in str(exc.value)
    with pytest.raises(ViewerError, match="tcp://HOST:PORT"):
        MeshcatServer.connect(url, timeout=0.2)


def test_well_formed_zmq_urls_pass():
    """Host names, IPv4 and bracketed IPv6 addresses with a port are accepted."""
    from mmplan.viewer.server import check_zmq_url

    for url in ("tcp://127.0.0.1:6000", "tcp://localhost:6001", "tcp://[::1]:6000"):
        assert check_zmq_url(url) == url


def test_zmq_error_while_talking_is_a_viewer_error():
    """A zmq error from the socket itself (an address zmq refuses) is a ViewerError naming
    the URL, not a raw zmq.error.ZMQError."""
    from mmplan.viewer.server import MeshcatServer

    server = MeshcatServer("foo", "")  # bypasses connect()'s check of the address
    with pytest.raises(ViewerError, match="meshcat server at foo did not answer"):
        server.request(b"url", timeout=0.2)
    server.close()


def test_run_with_malformed_zmq_url_fails_before_planning(tmp_path, capsys, monkeypatch):
    """mmplan run --zmq-url foo: exit 2 at argument parsing, before any planning."""
    from mmplan.cli import main
    from mmplan.planner import Planner

    monkeypatch.setattr(Planner, "run", lambda *a, **k: 1 / 0)
    with pytest.raises(SystemExit) as exc:
        main(["run", str(CONFIGS / "paper_eq20.yaml"), "--out", str(tmp_path), "--zmq-url", "foo"])
    assert exc.value.code == 2
    assert "'foo' is not a ZeroMQ address tcp://HOST:PORT" in capsys.readouterr().err


# ----------------------------------------------------------------- checks before planning
def _absent_server(monkeypatch):
    """The URL of a port nothing listens on, with a short connect timeout."""
    import mmplan.viewer.server

    monkeypatch.setattr(mmplan.viewer.server, "CONNECT_TIMEOUT_S", 0.3)
    return f"tcp://127.0.0.1:{_free_port()}"


def test_run_with_absent_zmq_server_fails_before_planning(tmp_path, capsys, monkeypatch):
    """mmplan run --zmq-url (nothing listening): exit 2, nothing planned, nothing written."""
    from mmplan.cli import main
    from mmplan.planner import Planner

    url = _absent_server(monkeypatch)
    monkeypatch.setattr(Planner, "run", lambda *a, **k: 1 / 0)
    out = tmp_path / "out"
    assert main(["run", str(CONFIGS / "paper_eq20.yaml"), "--out", str(out), "--zmq-url", url]) == 2
    assert f"no meshcat server answers at --zmq-url {url}" in capsys.readouterr().err
    assert not out.exists()


def test_compare_with_absent_zmq_server_fails_before_planning(tmp_path, capsys, monkeypatch):
    """mmplan compare --zmq-url (nothing listening): exit 2, nothing planned or written."""
    from mmplan.cli import main
    from mmplan.planner import Planner

    url = _absent_server(monkeypatch)
    monkeypatch.setattr(Planner, "run", lambda *a, **k: 1 / 0)
    out = tmp_path / "out"
    configs = [str(CONFIGS / "paper_eq13.yaml"), str(CONFIGS / "paper_eq20.yaml")]
    assert main(["compare", *configs, "--out", str(out), "--zmq-url", url]) == 2
    assert f"no meshcat server answers at --zmq-url {url}" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("command", ["run", "compare"])
@pytest.mark.parametrize("fps", ["-3", "nan", "inf", "-inf", "abc"])
def test_bad_view_fps_fails_at_argument_parsing(command, fps, tmp_path, capsys, monkeypatch):
    """--view-fps negative, non-finite or not a number: exit 2 naming the value, before
    any planning, nothing written."""
    from mmplan.cli import main
    from mmplan.planner import Planner

    monkeypatch.setattr(Planner, "run", lambda *a, **k: 1 / 0)
    out = tmp_path / "out"
    argv = [command, str(CONFIGS / "paper_eq20.yaml"), "--out", str(out), f"--view-fps={fps}"]
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "--view-fps" in err and repr(fps) in err
    assert not out.exists()


def test_view_fps_zero_and_positive_are_accepted():
    """--view-fps 0 (one frame per sample) and a positive rate parse to those numbers."""
    from mmplan.cli import build_parser

    parser = build_parser()
    for fps in ("0", "12.5"):
        args = parser.parse_args(["run", "x.yaml", "--view-fps", fps])
        assert args.view_fps == float(fps)
