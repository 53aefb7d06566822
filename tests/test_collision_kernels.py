"""The compiled parts of the collision rows (:mod:`mmplan.kernels.collision`) against
Pinocchio and their numpy twins, and the bounding-sphere prefilter against coal."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mmplan.collision import CollisionConfig, build_collision, parse_obstacles
from mmplan.collision.constraints import DRIFT_STEP, KINK_TOLERANCE, distance_bounds
from mmplan.collision.distances import DistancePass, _chain
from mmplan.kernels import collision as collision_kernels
from mmplan.model import RobotModel

from .collision_scene import build
from .conftest import ROBOTS as ROBOTS_DIR


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    return build(tmp_path_factory.mktemp("prims"))


@pytest.fixture(scope="module")
def panda():
    """The Panda on the differential-drive base, its SRDF pairs and a sphere, a box and a
    floor plane as obstacles (hull, box, sphere and plane pairs)."""
    robot = RobotModel(ROBOTS_DIR / "panda_diffdrive.urdf")
    obstacles = parse_obstacles(
        [
            {"name": "ball", "type": "sphere", "radius": 0.05, "xyz": [0.5, 0.1, 0.6]},
            {"name": "table", "type": "box", "size": [0.4, 0.6, 0.05], "xyz": [0.6, 0, 0.4]},
            {"name": "floor", "type": "plane", "normal": [0, 0, 1], "offset": -0.05},
        ]
    )
    rows = build_collision(robot, CollisionConfig(), obstacles, arm="panda")
    return robot, rows


ROBOT_FILES = ("panda_diffdrive", "ur5_diffdrive", "tiago_planar", "z1_mecanum", "unicycle_scara")


@pytest.mark.parametrize("name", ROBOT_FILES)
def test_joint_frames_match_pinocchio(name):
    """The compiled forward kinematics of the chain gives Pinocchio's joint poses (every
    joint, random states, planar roots, wheels and prismatic joints included)."""
    robot = RobotModel(ROBOTS_DIR / f"{name}.urdf")
    chain = _chain(robot.model)
    assert chain is not None  # every shipped robot has one-coordinate joints only
    data = robot.model.createData()
    nj = robot.model.njoints
    R, p = np.zeros((nj, 3, 3)), np.zeros((nj, 3))
    R[:] = np.eye(3)
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-3.0, 3.0, robot.nv)
        pin.forwardKinematics(robot.model, data, robot.to_pinocchio(q))
        collision_kernels.joint_frames(q, *chain, R, p, np.zeros((3, 3)))
        for j in range(1, nj):
            np.testing.assert_allclose(R[j], data.oMi[j].rotation, rtol=0, atol=1e-12)
            np.testing.assert_allclose(p[j], data.oMi[j].translation, rtol=0, atol=1e-12)


def test_joint_frames_of_the_scene(scene):
    """The test robot (prismatic x, y, a continuous yaw, revolute arm) too."""
    robot, collision, selection = scene
    dp = DistancePass(robot, collision, selection.pairs)
    assert dp._chain is not None
    rng = np.random.default_rng(5)
    for _ in range(10):
        dp.placements(rng.uniform(-2.0, 2.0, robot.nv))
        R, p = dp._joint_frames()
        for j in range(1, robot.model.njoints):
            np.testing.assert_allclose(R[j], dp.data.oMi[j].rotation, rtol=0, atol=1e-12)
            np.testing.assert_allclose(p[j], dp.data.oMi[j].translation, rtol=0, atol=1e-12)


def numpy_sphere_gaps(dp: DistancePass) -> np.ndarray:
    """The prefilter's gaps in numpy from Pinocchio's joint poses (its numpy twin)."""
    pose = dp.joint_poses()
    centers = np.einsum("gij,gj->gi", pose[:, :3, :3], dp.center) + pose[:, :3, 3]
    a, b = dp.pairs[:, 0], dp.pairs[:, 1]
    gap = np.linalg.norm(centers[b] - centers[a], axis=1) - dp.radius[a] - dp.radius[b]
    planar = dp._plane[b]
    pa, pb = a[planar], b[planar]
    height = np.einsum("ij,ij->i", centers[pa], dp._plane_normal[pb])
    gap[planar] = height - dp._plane_offset[pb] - dp.radius[pa]
    return gap


def test_sphere_gaps_match_numpy_and_bound_coal(panda):
    """The compiled gaps equal the numpy twin; each is a lower bound of coal's distance
    (so the prefilter keeps every pair coal finds within the detection distance); the
    candidates are exactly the pairs below the detection distance."""
    robot, rows = panda
    dp = rows.distance_pass
    every = np.arange(len(dp.pairs))
    rng = np.random.default_rng(7)
    kept = found_near = 0
    for _ in range(40):
        q = rng.uniform(-2.0, 2.0, robot.nv)
        dp.placements(q)
        gap = dp.sphere_gaps()
        np.testing.assert_allclose(gap, numpy_sphere_gaps(dp), rtol=0, atol=1e-12)
        candidates = dp._prefilter(rows.detection_distance).copy()
        np.testing.assert_array_equal(candidates, np.flatnonzero(gap < rows.detection_distance))
        d = dp.query(every).distance
        assert np.all(gap <= d + 1e-9)
        near = np.flatnonzero(d < rows.detection_distance)
        assert set(near) <= set(candidates)
        found = rows.distances(q)
        np.testing.assert_array_equal(found.index, near)
        kept += candidates.size
        found_near += near.size
    assert found_near > 0 and kept < 40 * len(dp.pairs) / 2  # it does filter


def test_moved_obstacle_moves_its_sphere(panda):
    """A moved obstacle's bounding sphere follows it (the prefilter sees it there)."""
    robot, rows = panda
    dp = rows.distance_pass
    q = np.zeros(robot.nv)
    ball = next(i for i, o in enumerate(rows.collision.objects) if o.name == "ball")
    pairs = np.flatnonzero(dp.pairs[:, 1] == ball)
    rows.set_obstacle_pose("ball", [10.0, 0.0, 0.5])
    dp.placements(q)
    assert np.all(dp.sphere_gaps()[pairs] > 9.0)
    rows.set_obstacle_pose("ball", [0.5, 0.1, 0.6])
    dp.placements(q)
    np.testing.assert_allclose(dp.sphere_gaps(), numpy_sphere_gaps(dp), rtol=0, atol=1e-12)


def test_distance_bounds_kernel_equals_numpy():
    """The compiled lb_d is numpy's bit for bit: slow and fast closing, opening, inside
    d_s, radicand below zero."""
    rng = np.random.default_rng(2)
    d = np.r_[rng.uniform(-0.01, 0.2, 300), 0.011, 0.05]
    d_dot = np.r_[rng.normal(scale=0.5, size=300), -5.0, -0.001]
    d_s = np.where(rng.uniform(size=d.size) < 0.5, 0.01, 0.02)
    for dt, a_d in ((0.01, 1.0), (0.001, 3.0), (0.05, 0.2)):
        out = np.empty(d.size)
        collision_kernels.distance_bounds(d, d_dot, dt, d_s, a_d, out)
        np.testing.assert_array_equal(out, distance_bounds(d, d_dot, dt, d_s, a_d))


def test_central_drift_kernel_equals_numpy():
    """The compiled central difference and kink test are numpy's bit for bit."""
    rng = np.random.default_rng(8)
    d_dot = rng.normal(size=50)
    plus = d_dot + rng.normal(scale=1e-5, size=50)
    minus = d_dot - rng.normal(scale=1e-5, size=50)
    plus[::7] += 1e-3  # kinks
    h = DRIFT_STEP
    c, kink = np.empty(50), np.empty(50, dtype=bool)
    count = collision_kernels.central_drift(plus, minus, d_dot, h, KINK_TOLERANCE, c, kink)
    twin = (plus - minus) / (2.0 * h)
    np.testing.assert_array_equal(c, twin)
    expected = np.abs(plus - 2.0 * d_dot + minus) / h > KINK_TOLERANCE + 0.1 * np.abs(twin)
    np.testing.assert_array_equal(kink, expected)
    assert count == expected.sum() > 0


def test_rates_and_shape_poses_equal_the_long_way(scene):
    """DistancePass.rates is jacobians(query(...)) @ q' bit for bit, shape_poses the rows
    of joint_poses (the drift and the look-ahead take the short ways)."""
    robot, collision, selection = scene
    dp = DistancePass(robot, collision, selection.pairs)
    every = np.arange(len(selection.pairs))
    rng = np.random.default_rng(11)
    for _ in range(10):
        q, q_dot = rng.uniform(-1.5, 1.5, robot.nv), rng.normal(size=robot.nv)
        dp.placements(q, jacobians=True)
        long_way = dp.jacobians(dp.query(every)) @ q_dot
        np.testing.assert_array_equal(dp.rates(every, q_dot), long_way)
        shapes = rng.integers(0, len(dp.joint), size=4)
        np.testing.assert_array_equal(dp.shape_poses(shapes), dp.joint_poses()[shapes])
