"""The viewer's initial camera frames the run: the fit puts every corner of the run's box
in view, tightly and centred (numpy projection), and in headless Chromium the robot's
projected bounding box covers a fair share of the first frame of animation.html and of
the live ``--view`` page, with the robot over the whole run and the reference in view."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mmplan.viewer.camera import (
    FOV_DEG,
    MIN_ASPECT,
    VIEW_DIRECTION,
    camera_basis,
    cube_corners,
    fit_view,
    frame_points,
    shape_radius,
)

from .test_browser import (  # noqa: F401  (fixtures)
    CHROMIUM,
    RUN_NAME,
    _start_view,
    browser,
    open_page,
    run_dir,
    short_config,
    stop_view,
)

#: Least share of the first frame the robot's projected bounding box must cover (the
#: 2 s paper run: the robot at the origin, the reference circle 5 m away; measured 0.26).
MIN_ROBOT_SHARE = 0.10


def project(points, target, offset, aspect, fov=FOV_DEG):
    """Screen coordinates in [-1, 1]^2 of world ``points`` (n, 3) seen from ``target +
    offset`` looking at ``target`` (z up), vertical field of view ``fov`` [deg]."""
    u, r, v = camera_basis(offset)
    camera = np.asarray(target) + np.asarray(offset)
    d = np.asarray(points, dtype=float) - camera
    depth = -(d @ u)
    assert np.all(depth > 0)
    tan_v = math.tan(math.radians(fov) / 2)
    return np.stack([(d @ r) / depth / (tan_v * aspect), (d @ v) / depth / tan_v], axis=1)


def corners(lo, hi):
    return np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )


@pytest.mark.parametrize("seed", range(6))
def test_fit_puts_every_point_in_view_tightly_and_centred(seed):
    rng = np.random.default_rng(seed)
    points = rng.uniform(-5, 5, 3) + rng.uniform(0.1, 8, 3) * rng.uniform(0, 1, (40, 3))
    direction = VIEW_DIRECTION if seed == 0 else rng.uniform(-1, 1, 3) + [0, 0, 1.5]
    target, distance = fit_view(points, direction)
    u, _, _ = camera_basis(direction)
    screen = project(points, target, distance * u, MIN_ASPECT)
    assert np.all(np.abs(screen) <= 1 + 1e-9)
    assert np.isclose(np.abs(screen).max(), 1.0, atol=1e-6)  # no closer view would do
    np.testing.assert_allclose(screen.max(axis=0), -screen.min(axis=0), atol=1e-9)  # centred
    closer = project(points, target, 0.98 * distance * u, MIN_ASPECT)
    assert np.abs(closer).max() > 1  # (from the same target)
    centre, offset = frame_points(points)
    assert np.all(np.abs(project(points, centre, offset, MIN_ASPECT)) < 1)


def test_a_point_is_framed_with_the_smallest_extent():
    point = np.array([1.0, 2.0, 0.5])
    target, offset = frame_points(point[None, :])
    assert np.all(np.abs(target - point) < 0.25)  # perspective centring moves it a little
    screen = project(cube_corners(point, 0.25), target, offset, MIN_ASPECT)
    assert 0.8 < np.abs(screen).max() < 1


def test_shape_radius():
    assert shape_radius("box", (2.0, 2.0, 1.0)) == 1.5
    assert shape_radius("cylinder", (0.3, 0.8)) == 0.5
    assert shape_radius("sphere", (0.2,)) == 0.2


#: The robot's projected bounding box (8 corners of its three.js Box3) at animation time
#: ``time``, in screen coordinates, and the reference line's points on screen.
FRAMING_JS = """
(args) => {
  const THREE = MeshCat.THREE;
  const v = window.viewer;
  v.animator.pause();
  v.animator.seek(args.time);
  v.scene.updateMatrixWorld(true);
  const camera = v.camera;
  camera.updateMatrixWorld(true);
  const run = v.scene_tree.children.meshcat.children[args.run];
  const box = new THREE.Box3().setFromObject(run.children.robot.object);
  const robot = [];
  for (const x of [box.min.x, box.max.x]) for (const y of [box.min.y, box.max.y])
    for (const z of [box.min.z, box.max.z]) {
      const p = new THREE.Vector3(x, y, z).project(camera);
      robot.push([p.x, p.y]);
    }
  let line = null;
  run.children.overlays.children.reference.object.traverse(o => { if (o.geometry) line = o; });
  const position = line.geometry.attributes.position;
  const reference = [];
  for (let i = 0; i < position.count; i += 10) {
    const p = new THREE.Vector3().fromBufferAttribute(position, i);
    line.localToWorld(p);
    p.project(camera);
    reference.push([p.x, p.y]);
  }
  return {robot: robot, reference: reference, aspect: camera.aspect};
}
"""


def check_framing(page, end_time: float) -> float:
    """The robot at the first and last frame and the reference are in view; returns the
    share of the first frame covered by the robot's projected bounding box."""
    first = page.evaluate(FRAMING_JS, {"run": RUN_NAME, "time": 0.0})
    assert first["aspect"] == pytest.approx(1000 / 700)
    robot = np.array(first["robot"])
    assert np.all(np.abs(robot) <= 1.0), robot  # the whole robot is in the frame
    assert np.all(np.abs(np.array(first["reference"])) <= 1.0)  # and the reference path
    last = page.evaluate(FRAMING_JS, {"run": RUN_NAME, "time": end_time})
    assert np.all(np.abs(np.array(last["robot"])) <= 1.0)
    lo, hi = robot.min(axis=0), robot.max(axis=0)
    share = float(np.prod(hi - lo) / 4.0)
    assert share >= MIN_ROBOT_SHARE, f"the robot covers {share:.1%} of the first frame"
    return share


pytestmark = pytest.mark.skipif(
    not CHROMIUM.exists(), reason=f"{CHROMIUM} is absent (apt-get install chromium; CI has it)"
)


def test_animation_html_frames_the_robot_and_reference(browser, run_dir):  # noqa: F811
    page = open_page(browser, (run_dir / "animation.html").as_uri())
    try:
        print(f"robot share of the first frame: {check_framing(page, 2.0):.3f}")
    finally:
        page.close()


def test_live_view_frames_the_robot_and_reference(browser, short_config, tmp_path):  # noqa: F811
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
        ]  # fmt: skip
    )
    try:
        page = open_page(browser, url)
        try:
            check_framing(page, 2.0)
        finally:
            page.close()
    finally:
        stop_view(process)
    assert process.returncode == 0
