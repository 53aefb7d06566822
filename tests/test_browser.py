"""The view in a real browser (headless Chromium via Playwright): animation.html and the
live ``mmplan run --view`` page hold the robot's links, the run's frames, the planner's
end-effector positions, and render something; ``--view`` serves and stops on Ctrl-C."""

from __future__ import annotations

import io
import queue
import re
import signal
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from mmplan.model import RobotModel
from mmplan.run_folder import read_trajectory
from mmplan.viewer.geometry import load_visuals
from mmplan.viewer.motion import frame_indices, frame_stride
from mmplan.viewer.scene import DEFAULT_MAX_FPS

from .conftest import CONFIGS, PAPER_URDF, ROOT

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-dev-shm-usage",  # containers often have a small /dev/shm
]
ARTIFACTS = ROOT / "test-artifacts"
RUN_NAME = "paper_eq20"
DT = 0.01
DURATION = 2.0

pytestmark = pytest.mark.skipif(
    not CHROMIUM.exists(), reason=f"{CHROMIUM} is absent (apt-get install chromium; CI has it)"
)

#: Reads the scene of a meshcat page: link names under ``/meshcat/<run>/robot``, the
#: keyframe count of every animation track, the clip durations, and (after seeking to
#: ``time``) the end-effector node's position in the ``/meshcat`` frame (= planner world).
SCENE_JS = """
(args) => {
  const THREE = MeshCat.THREE;
  const v = window.viewer;
  const root = v.scene_tree.children["meshcat"];
  const robot = root.children[args.run].children["robot"];
  v.animator.pause();
  v.animator.seek(args.time);
  v.scene.updateMatrixWorld(true);
  const ee = robot.children[args.ee].object;
  const p = root.object.worldToLocal(ee.getWorldPosition(new THREE.Vector3()));
  const named = Object.keys(robot.children).filter(n => v.scene.getObjectByName(n) !== undefined);
  return {
    links: Object.keys(robot.children),
    named: named,
    keys: v.animator.actions.map(a => a.getClip().tracks.map(t => t.times.length)).flat(),
    durations: v.animator.actions.map(a => a.getClip().duration),
    ee: [p.x, p.y, p.z],
  };
}
"""

SCENE_LOADED_JS = """
(run) => window.viewer && window.viewer.scene_tree.children["meshcat"] !== undefined
  && window.viewer.scene_tree.children["meshcat"].children[run] !== undefined
  && window.viewer.animator.actions.length > 0
"""


@pytest.fixture(scope="module")
def short_config(tmp_path_factory) -> Path:
    """configs/paper_eq20.yaml cut to 2 s."""
    text = (CONFIGS / "paper_eq20.yaml").read_text()
    text = text.replace("duration: 30.0", f"duration: {DURATION}")
    text = text.replace("../robots/", f"{PAPER_URDF.parent}/")
    assert f"duration: {DURATION}" in text and f"dt: {DT}" in text
    path = tmp_path_factory.mktemp("config") / "paper_eq20_short.yaml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def run_dir(short_config, tmp_path_factory) -> Path:
    """Output folder of ``mmplan run`` on the short config (with animation.html)."""
    from mmplan.cli import main

    out = tmp_path_factory.mktemp("run")
    assert main(["run", str(short_config), "--out", str(out), "--quiet", "--no-figures"]) == 0
    assert (out / "animation.html").is_file()
    return out


@pytest.fixture(scope="module")
def expected(run_dir):
    """What the page must show, from trajectory.csv and Pinocchio FK: link names, frame
    count, and the end-effector position of every frame."""
    header, table = read_trajectory(run_dir / "trajectory.csv")
    model = RobotModel(PAPER_URDF)
    q = table[:, [header.index(name) for name in model.coordinate_names]]
    stride = frame_stride(DT, DEFAULT_MAX_FPS)
    samples = frame_indices(len(q), stride)
    ee_id = model.frame_id("ee")
    ee = []
    for i in samples:
        model.update(q[i])
        ee.append(model.frame_placement(ee_id).translation.copy())
    links = sorted({s.link for s in load_visuals(PAPER_URDF)} | {"ee"})
    return {
        "links": links,
        "frames": len(samples),
        "stride": stride,
        "ee": np.array(ee),
        "duration": (samples[-1]) * DT,
    }


@pytest.fixture(scope="module")
def browser():
    """Headless Debian Chromium driven by Playwright (no browser download)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        yield b
        b.close()


def open_page(browser, url: str, requests: list[str] | None = None):
    page = browser.new_page(viewport={"width": 1000, "height": 700})
    if requests is not None:
        page.on("request", lambda r: requests.append(r.url))
    page.goto(url)
    page.wait_for_function(SCENE_LOADED_JS, arg=RUN_NAME, timeout=60_000)
    return page


def check_scene(page, expected, frame: int) -> dict:
    """Assert links, frames and the end-effector at ``frame``; return the scene read."""
    seen = page.evaluate(
        SCENE_JS, {"run": RUN_NAME, "ee": "ee", "time": frame * expected["stride"] * DT}
    )
    assert sorted(seen["links"]) == expected["links"]
    assert sorted(seen["named"]) == expected["links"]  # three.js objects carry the names
    assert set(seen["keys"]) == {expected["frames"]}
    assert expected["frames"] == 101  # 201 samples, a frame every 2 (50 frames/s)
    np.testing.assert_allclose(seen["durations"], expected["duration"], rtol=1e-6)
    error = np.linalg.norm(np.array(seen["ee"]) - expected["ee"][frame])
    assert error < 1e-3, f"end-effector at frame {frame} is {error * 1e3:.3f} mm off"
    return seen


def screenshot_pixels(page, path: Path | None = None) -> np.ndarray:
    from PIL import Image

    page.wait_for_timeout(300)  # let the render loop draw the seeked frame
    png = page.screenshot()
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(png)
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)


def check_renders_robot(page, artifact: Path) -> None:
    """The screenshot is not blank, and hiding the robot changes a visible part of it."""
    shown = screenshot_pixels(page, artifact)
    assert shown.std() > 5.0
    page.evaluate(
        "(run) => { const n = viewer.scene_tree.children.meshcat.children[run]"
        ".children.robot; n.object.visible = false; viewer.set_dirty(); }",
        RUN_NAME,
    )
    hidden = screenshot_pixels(page)
    changed = np.mean(np.abs(shown - hidden).sum(axis=2) > 30)
    assert changed > 0.002, f"the robot covers only {changed:.4%} of the view"


def test_animation_html_in_chromium(browser, run_dir, expected):
    """animation.html (file://) shows the links, the run's frames, the planner's
    end-effector within 1 mm at a chosen frame, renders the robot, and fetches nothing."""
    requests: list[str] = []
    page = open_page(browser, (run_dir / "animation.html").as_uri(), requests)
    try:
        assert page.evaluate("window.mmplanReady") is True
        for frame in (0, 37, expected["frames"] - 1):
            check_scene(page, expected, frame)
        check_renders_robot(page, ARTIFACTS / "browser_animation.png")
        outside = [u for u in requests if not u.startswith(("file:", "data:", "blob:"))]
        assert outside == [] and requests
    finally:
        page.close()


def _start_view(args: list[str]) -> tuple[subprocess.Popen, str]:
    """Start ``mmplan run ... --view`` and return it with the URL it prints."""
    process = subprocess.Popen(
        [sys.executable, "-m", "mmplan", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    lines: queue.Queue[str] = queue.Queue()

    def read() -> None:
        assert process.stdout is not None
        for line in iter(process.stdout.readline, ""):
            lines.put(line)
            if "press Ctrl-C" in line:
                return

    threading.Thread(target=read, daemon=True).start()
    url = None
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None:
        try:
            line = lines.get(timeout=1.0)
        except queue.Empty:
            continue
        match = re.search(r"viewer: (http://\S+)", line)
        if match:
            url = match.group(1)
        if "press Ctrl-C" in line:
            return process, url
    process.kill()
    raise AssertionError(f"--view printed no URL in time: {process.communicate()}")


#: Seconds a stopped `mmplan run --view` may take to exit on a slow, loaded machine.
STOP_TIMEOUT = 120


def stop_view(process: subprocess.Popen, signum: int = signal.SIGINT) -> tuple[str, str]:
    """Send ``signum`` to a `--view` process and collect its output; the process is killed
    on every path (a timeout included), so no test leaves a viewer serving."""
    try:
        process.send_signal(signum)
        return process.communicate(timeout=STOP_TIMEOUT)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()


def test_view_serves_live_page_and_stops_on_ctrl_c(browser, short_config, expected, tmp_path):
    """``mmplan run --view`` answers HTTP on the printed URL, the live page holds the same
    scene, and SIGINT stops it with status 0 and its meshcat server gone."""
    process, url = _start_view(
        [
            "run",
            str(short_config),
            "--out",
            str(tmp_path),
            "--quiet",
            "--no-figures",
            "--no-animation",
            "--view",
        ]
    )
    try:
        assert url and url.startswith("http://127.0.0.1:")
        with urllib.request.urlopen(url, timeout=10) as reply:
            assert reply.status == 200 and b"MeshCat" in reply.read()
        page = open_page(browser, url)
        try:
            check_scene(page, expected, 50)
            check_renders_robot(page, ARTIFACTS / "browser_live.png")
        finally:
            page.close()
    finally:
        out, err = stop_view(process)
    assert process.returncode == 0, err
    assert "viewer: stopped" in out
    assert "Traceback" not in err
    assert not (tmp_path / "animation.html").exists()  # --no-animation
    with pytest.raises((urllib.error.URLError, ConnectionError, OSError)):
        urllib.request.urlopen(url, timeout=5)


def test_zmq_url_sends_to_running_server(browser, short_config, expected, tmp_path):
    """``--zmq-url`` sends the scene to a server already running, then returns 0; with
    ``--ellipsoid`` the ellipsoid node has the arm's singular values (scaled) at a frame."""
    from mmplan.cli import main
    from mmplan.commands.view import saved_view_run
    from mmplan.viewer.motion import compute_motion
    from mmplan.viewer.scene import ELLIPSOID_FLAT, ELLIPSOID_SCALE
    from mmplan.viewer.server import MeshcatServer

    with MeshcatServer.start() as server:
        status = main(
            [
                "run",
                str(short_config),
                "--out",
                str(tmp_path),
                "--quiet",
                "--no-figures",
                "--no-animation",
                "--ellipsoid",
                "--zmq-url",
                server.zmq_url,
            ]
        )
        assert status == 0
        page = open_page(browser, server.web_url)
        try:
            check_scene(page, expected, 100)
            scale = page.evaluate(f"""() => viewer.scene_tree.children.meshcat
                .children["{RUN_NAME}"].children.overlays.children.manipulability
                .object.scale.toArray()""")
        finally:
            page.close()
    run = saved_view_run(tmp_path)
    motion = compute_motion(run.model, run.result, [], "ee", run.task_rows, run.arm_indices)
    radii = motion.ellipse_radii[100 * expected["stride"]]
    np.testing.assert_allclose(
        scale, np.maximum(ELLIPSOID_SCALE * radii, ELLIPSOID_FLAT), rtol=1e-6
    )


def test_compare_view_shows_every_run(browser, short_config, tmp_path):
    """``mmplan compare A B --zmq-url`` puts both runs' robots and animations in the scene."""
    from mmplan.cli import main
    from mmplan.viewer.server import MeshcatServer

    eq13 = tmp_path / "paper_eq13_short.yaml"
    eq13.write_text(
        short_config.read_text()
        .replace("type: eq20", "type: eq13")
        .replace("name: paper_eq20", "name: paper_eq13")
        .replace("gamma: 1.0", "")
    )
    with MeshcatServer.start() as server:
        status = main(
            [
                "compare",
                str(eq13),
                str(short_config),
                "--out",
                str(tmp_path / "cmp"),
                "--quiet",
                "--zmq-url",
                server.zmq_url,
            ]
        )
        assert status == 0
        page = open_page(browser, server.web_url)
        try:
            seen = page.evaluate("""() => {
              const root = viewer.scene_tree.children["meshcat"];
              return Object.fromEntries(["paper_eq13", "paper_eq20"].map(r => [r,
                Object.keys(root.children[r].children["robot"].children)]));
            }""")
            links = sorted({s.link for s in load_visuals(PAPER_URDF)} | {"ee"})
            assert {k: sorted(v) for k, v in seen.items()} == {
                "paper_eq13": links,
                "paper_eq20": links,
            }
            # every link of both robots is animated
            assert page.evaluate("viewer.animator.actions.length") >= 2 * len(links)
        finally:
            page.close()


OBSTACLES_JS = """
(run) => {
  const THREE = MeshCat.THREE;
  const v = window.viewer;
  const root = v.scene_tree.children["meshcat"];
  const node = root.children[run].children["obstacles"];
  v.scene.updateMatrixWorld(true);
  const out = {};
  for (const [name, child] of Object.entries(node.children)) {
    const p = root.object.worldToLocal(child.object.getWorldPosition(new THREE.Vector3()));
    out[name] = {parts: Object.keys(child.children), position: [p.x, p.y, p.z]};
  }
  return out;
}
"""


def test_obstacles_in_animation_html(browser, paper_model, tmp_path):
    """animation.html draws every obstacle of the task file at its world position, with
    its parts (a capsule: cylinder and two caps)."""
    import dataclasses

    from mmplan.viewer import build_scene
    from mmplan.viewer.html import write_animation

    from .test_collision_outputs import OBSTACLES, obstacle_view

    run = dataclasses.replace(obstacle_view(tmp_path, paper_model), name=RUN_NAME)
    page_path = write_animation(tmp_path / "animation.html", build_scene([run]))
    page = open_page(browser, page_path.as_uri())
    try:
        seen = page.evaluate(OBSTACLES_JS, RUN_NAME)
    finally:
        page.close()
    assert sorted(seen) == sorted(o["name"] for o in OBSTACLES)
    assert sorted(seen["bar"]["parts"]) == ["cap_bottom", "cap_top", "cylinder"]
    for obstacle in OBSTACLES:
        if obstacle["type"] != "plane":
            np.testing.assert_allclose(
                seen[obstacle["name"]]["position"], obstacle["xyz"], atol=1e-6
            )
    np.testing.assert_allclose(seen["floor"]["position"], [0, 0, 0.1 - 0.005], atol=1e-6)
