"""Distances, distance Jacobians, drift and rows of :mod:`mmplan.collision` on primitives."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan.collision.constraints import (
    AHEAD_STEPS,
    CollisionConstraints,
    _moved,
    braking,
    distance_bounds,
)
from mmplan.collision.distances import DistancePass
from mmplan.exceptions import CollisionError

from .collision_scene import build


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    return build(tmp_path_factory.mktemp("prims"))


def kinds(collision, selection, index):
    a, b = selection.pairs[index]
    return collision.objects[a].kind, collision.objects[b].kind


def test_distance_jacobian_matches_finite_differences(scene):
    """J_d q' equals the central difference of d along q + t q' on sphere, capsule and
    plane pairs over random states (planar root moving), penetrating states included."""
    robot, collision, selection = scene
    dp = DistancePass(robot, collision, selection.pairs)
    every = np.arange(len(selection.pairs))
    rng = np.random.default_rng(1)
    h, checked, penetrating = 1e-6, 0, 0
    for _ in range(60):
        q, q_dot = rng.uniform(-1.5, 1.5, robot.nv), rng.normal(size=robot.nv)
        found = dp.compute(q, np.inf, every, jacobians=True)
        J = dp.jacobians(found)
        plus = dp.compute(q + h * q_dot, np.inf, every).distance
        minus = dp.compute(q - h * q_dot, np.inf, every).distance
        np.testing.assert_allclose(J @ q_dot, (plus - minus) / (2 * h), atol=2e-8)
        checked += found.count
        penetrating += int(np.sum(found.distance < 0))
    assert checked == 60 * len(selection.pairs)
    assert penetrating >= 20  # the sign in penetration is checked too
    assert np.any(J[:, robot.index("x_c")]) and np.any(J[:, robot.index("theta")])


def test_witness_points_and_normal_agree(scene):
    """coal's convention holds in and out of contact: p_B - p_A = d n, |n| = 1."""
    robot, collision, selection = scene
    dp = DistancePass(robot, collision, selection.pairs)
    rng = np.random.default_rng(4)
    for _ in range(20):
        found = dp.compute(
            rng.uniform(-1.5, 1.5, robot.nv), np.inf, np.arange(len(selection.pairs))
        )
        np.testing.assert_allclose(np.linalg.norm(found.normal, axis=1), 1.0, atol=1e-9)
        np.testing.assert_allclose(
            found.point_b - found.point_a, found.distance[:, None] * found.normal, atol=1e-9
        )


def test_drift_two_spheres_exact(scene):
    """On sphere pairs (robot-robot and robot-obstacle) d'' = J_d q'' + c matches the
    second difference of d along q + q' t + q'' t^2 / 2 to 1e-6 m/s^2."""
    robot, collision, selection = scene
    rows = CollisionConstraints(robot, collision, selection, detection_distance=100.0)
    dp = rows.distance_pass
    rng = np.random.default_rng(2)
    worst, count = 0.0, 0
    for _ in range(40):
        q, q_dot = rng.uniform(-1.5, 1.5, robot.nv), rng.normal(size=robot.nv)
        q_ddot = rng.normal(scale=2.0, size=robot.nv)
        out = rows.evaluate(q, q_dot, 0.01)
        spheres = [
            i
            for i, k in enumerate(out.distances.index)
            if kinds(collision, selection, k) == ("sphere", "sphere")
        ]
        index = out.distances.index[spheres]

        def d(t, index=index, q=q, q_dot=q_dot, q_ddot=q_ddot):
            return dp.compute(q + t * q_dot + 0.5 * t * t * q_ddot, np.inf, index).distance

        def second(h):
            return (d(h) - 2 * d(0.0) + d(-h)) / h**2

        truth = (4 * second(5e-4) - second(1e-3)) / 3  # Richardson: O(h^4)
        predicted = out.G[spheres] @ q_ddot + out.drift[spheres]
        worst = max(worst, float(np.max(np.abs(predicted - truth))))
        count += len(spheres)
    assert count > 100
    assert worst < 1e-6


BOX = {"name": "crate", "type": "box", "size": [0.3, 0.2, 0.25], "xyz": [0.6, -0.3, 0.3]}


def test_drift_on_capsules_and_boxes_matches_second_differences(tmp_path):
    """On capsule and box pairs (and spheres against them, and the plane), d'' = J_d q'' +
    c matches the second difference of d along q + q' t + q'' t^2 / 2 to 1e-6 m/s^2
    wherever d is smooth over the difference's window (its two step sizes agree: no
    change of the closest features inside it, as on a box's edge)."""
    robot, collision, selection = build(tmp_path, [BOX])
    rows = CollisionConstraints(robot, collision, selection, detection_distance=100.0)
    dp = rows.distance_pass
    rng = np.random.default_rng(9)
    checked: dict[tuple[str, str], int] = {}
    worst = 0.0
    for _ in range(40):
        q, q_dot = rng.uniform(-1.5, 1.5, robot.nv), rng.normal(size=robot.nv)
        q_ddot = rng.normal(scale=2.0, size=robot.nv)
        out = rows.evaluate(q, q_dot, 0.01)
        index = out.distances.index
        r = index.size

        def d(t, index=index, q=q, q_dot=q_dot, q_ddot=q_ddot):
            return dp.compute(q + t * q_dot + 0.5 * t * t * q_ddot, np.inf, index).distance

        def second(h):
            return (d(h) - 2 * d(0.0) + d(-h)) / h**2

        coarse, fine = second(1e-3), second(5e-4)
        truth = (4 * fine - coarse) / 3
        predicted = out.G[:r] @ q_ddot + out.drift[:r]
        for i, k in enumerate(index):
            pair = kinds(collision, selection, k)
            if "sphere" == pair[0] == pair[1] or abs(fine[i] - coarse[i]) > 1e-3:
                continue
            checked[pair] = checked.get(pair, 0) + 1
            worst = max(worst, abs(float(predicted[i] - truth[i])))
    assert {("capsule", "box"), ("sphere", "box"), ("capsule", "capsule")} <= set(checked)
    assert sum(checked.values()) > 300
    assert worst < 1e-6


POST = {"name": "post", "type": "cylinder", "radius": 0.05, "length": 0.4, "xyz": [0.5, 0.4, 0.4]}


def test_closed_form_drift_equals_the_central_difference(tmp_path):
    """The closed-form drift (:mod:`mmplan.collision.drift`) of each pair it applies to
    (most of them: spheres, capsules, vertices, edges and faces of boxes and hulls, the
    plane, a cylinder's side and caps) equals the central difference of ``d'`` over ``+- 1e-5 s``
    to 1e-6 m/s^2 where that difference is smooth (its one-sided halves agree); the
    others (a cylinder's rim, parallel features) are NaN there (the rows difference
    them: the drift tests above)."""
    import pinocchio as pin

    from mmplan.collision.pairs import select_pairs

    robot, collision, _ = build(tmp_path, [BOX, POST])
    frame = robot.model.getFrameId("link2", pin.BODY)
    tilt = pin.SE3(pin.rpy.rpyToMatrix(0.4, 0.2, -0.3), np.array([0.15, 0.0, 0.05]))
    hull = hull_box(np.array([0.05, 0.04, 0.03]))  # a hull: vertices, edges, faces
    collision.add("link2/hull", "link2", robot.model.frames[frame].parentJoint, tilt, "mesh",
                  hull, frame=frame)  # fmt: skip
    selection = select_pairs(collision)
    rows = CollisionConstraints(robot, collision, selection, detection_distance=100.0)
    dp = rows.distance_pass
    rng = np.random.default_rng(11)
    h, worst, closed, total = 1e-5, 0.0, 0, 0
    for _ in range(40):
        q, q_dot = rng.uniform(-1.5, 1.5, robot.nv), rng.normal(size=robot.nv)
        found = dp.compute(q, 100.0, jacobians=True)
        d_dot = dp.jacobians(found) @ q_dot
        c, count = dp.closed_drift(found, q_dot)
        plus_minus = []
        for there in (q + h * q_dot, q - h * q_dot):
            dp.placements(there, jacobians=True)
            plus_minus.append(dp.rates(found.index, q_dot))
        plus, minus = plus_minus
        central = (plus - minus) / (2 * h)
        smooth = np.abs(plus - 2 * d_dot + minus) / h < 1e-3
        known = ~np.isnan(c)
        assert count == known.sum()
        closed, total = closed + int(known.sum()), total + found.count
        if np.any(known & smooth):
            worst = max(worst, float(np.max(np.abs(c - central)[known & smooth])))
    assert 0.8 * total < closed < total
    assert worst < 1e-6


def test_drift_vanishes_at_rest_and_scales_with_speed_squared(scene):
    """c is zero at q' = 0 and quadratic in q' (c(2 q') = 4 c(q')), as d'' at q'' = 0 is."""
    robot, collision, selection = scene
    rows = CollisionConstraints(robot, collision, selection, detection_distance=100.0)
    rng = np.random.default_rng(3)
    q, q_dot = rng.uniform(-1.5, 1.5, robot.nv), rng.normal(size=robot.nv)
    at_rest = rows.evaluate(q, np.zeros(robot.nv), 0.01)
    assert at_rest.drift.shape == (at_rest.distances.count,) and not np.any(at_rest.drift)
    slow, fast = rows.evaluate(q, q_dot, 0.01), rows.evaluate(q, 2 * q_dot, 0.01)
    r = slow.distances.count  # the pair rows (look-ahead rows depend on the step's reach)
    assert np.max(np.abs(slow.drift[:r])) > 0.1
    np.testing.assert_allclose(fast.drift[:r], 4 * slow.drift[:r], rtol=1e-4, atol=1e-6)


def test_rows_are_the_pairs_within_detection(scene):
    """rows() gives one row per pair closer than the detection distance, G = J_d and
    lower = lb_d - c; no pair near: (0, nv) and (0,)."""
    robot, collision, selection = scene
    rows = CollisionConstraints(robot, collision, selection, detection_distance=0.3)
    rng = np.random.default_rng(5)
    q, q_dot = rng.uniform(-1.5, 1.5, robot.nv), rng.normal(size=robot.nv)
    out = rows.evaluate(q, q_dot, 0.01)
    G, lower = rows.rows(q, q_dot, 0.01)
    every = rows.distance_pass.compute(q, np.inf, np.arange(len(selection.pairs)))
    r = int(np.sum(every.distance < 0.3))
    assert out.distances.count == r and G.shape == (r + out.ahead.size, robot.nv)
    again = rows.distance_pass.compute(q, np.inf, out.distances.index, jacobians=True)
    np.testing.assert_allclose(G[:r], rows.distance_pass.jacobians(again))
    lb = distance_bounds(
        out.distances.distance, G[:r] @ q_dot, 0.01, rows.security[out.distances.index], 1.0
    )
    np.testing.assert_allclose(lower[:r], lb - out.drift[:r])
    np.testing.assert_allclose(lower, out.bound - out.drift)
    far = np.zeros(robot.nv)
    far[robot.index("x_c")] = 50.0  # away from the obstacles, arm stretched out
    near = CollisionConstraints(robot, collision, selection)  # detection 0.15 m
    G, lower = near.rows(far, rng.normal(size=robot.nv), 0.01)
    assert G.shape == (0, robot.nv) and lower.shape == (0,)


def test_distance_bound_stops_at_the_security_distance():
    """Holding d'' at lb_d each step, a pair entering from 0.15 m stops short of d_s
    (never below): at up to 0.5 m/s braking no harder than a_d (beyond the last step or
    two), faster than a_d can stop braking with d'^2 / (2 (d - d_s)) from the start (not
    a_d, then tens of m/s^2 at d_s); far from d_s the bound allows closing (lb_d < 0)."""
    dt, d_s, a_d = 0.01, 0.02, 1.0
    for speed in (0.1, 0.3, 0.5, 0.8, 1.5):
        d, v = 0.15, -speed
        needed = max(a_d, speed**2 / (2 * (d - d_s)))
        assert float(braking(d, v, d_s, a_d)) == pytest.approx(needed)
        worst = 0.0
        for _ in range(2000):
            a = float(distance_bounds(d, v, dt, d_s, a_d))
            if d - d_s > 1e-3:
                worst = max(worst, a)
            d, v = d + dt * v + 0.5 * dt * dt * a, v + dt * a
            assert d >= d_s - 1e-12
        assert abs(v) < 1e-2
        assert worst <= 1.05 * needed + 0.05
    assert distance_bounds(0.15, 0.0, dt, d_s, a_d) < 0
    assert distance_bounds(0.0, 0.0, dt, d_s, a_d) > 0  # inside d_s: push apart


def test_look_ahead_rows(scene):
    """A pair whose closest features change within the next steps gets a second row (the
    capsule and the plane switch features on random motions); each has finite data."""
    robot, collision, selection = scene
    rows = CollisionConstraints(robot, collision, selection, detection_distance=100.0)
    rng = np.random.default_rng(7)
    seen = 0
    for _ in range(40):
        q, q_dot = rng.uniform(-1.5, 1.5, robot.nv), rng.normal(scale=3.0, size=robot.nv)
        out = rows.evaluate(q, q_dot, 0.01)
        r = out.distances.count
        assert out.G.shape[0] == r + out.ahead.size == out.lower.size == out.bound.size
        seen += out.ahead.size
        assert set(out.ahead) <= set(out.distances.index)
        assert np.all(np.isfinite(out.G)) and np.all(np.isfinite(out.lower))
        if not out.ahead.size:
            continue
        # the same rows from scratch: the features at q + T q', moved back to q
        dt, T = 0.01, AHEAD_STEPS * 0.01
        dp = DistancePass(robot, collision, selection.pairs)
        there = dp.compute(q + T * q_dot, np.inf, out.ahead)
        poses_there = dp.joint_poses()
        dp.placements(q, jacobians=True)
        here = dp.joint_poses()
        a, b = dp.pairs[out.ahead, 0], dp.pairs[out.ahead, 1]
        pa = _moved(poses_there[a], here[a], there.point_a)
        pb = _moved(poses_there[b], here[b], there.point_b)
        d = np.einsum("ij,ij->i", there.normal, pb - pa)
        G = dp.point_jacobians(out.ahead, pa, pb, there.normal)
        c = 2 * (there.distance - d - T * (G @ q_dot)) / T**2
        lb = distance_bounds(d, G @ q_dot, dt, rows.security[out.ahead], rows.deceleration)
        np.testing.assert_allclose(out.G[r:], G, atol=1e-12)
        np.testing.assert_allclose(out.drift[r:], c, rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(out.lower[r:], lb - c, rtol=1e-9, atol=1e-6)
    assert seen > 0


def test_look_ahead_jacobian_matches_finite_differences(scene):
    """The look-ahead row's Jacobian: witness points found at another state, fixed to
    their bodies and moved back to q (``_moved``), with a normal fixed in the world;
    n^T (J_B(p_B) - J_A(p_A)) q' equals the central difference of n^T (p_B - p_A)."""
    robot, collision, selection = scene
    dp = DistancePass(robot, collision, selection.pairs)
    every = np.arange(len(selection.pairs))
    a, b = dp.pairs[:, 0], dp.pairs[:, 1]
    rng = np.random.default_rng(8)
    h = 1e-6
    for _ in range(20):
        q, q_dot = rng.uniform(-1.5, 1.5, robot.nv), rng.normal(size=robot.nv)
        there = dp.compute(q + 0.05 * q_dot, np.inf, every)
        poses_there = dp.joint_poses()

        def proxy(x, there=there, poses_there=poses_there):
            dp.placements(x, jacobians=True)
            here = dp.joint_poses()
            pa = _moved(poses_there[a], here[a], there.point_a)
            pb = _moved(poses_there[b], here[b], there.point_b)
            return np.einsum("ij,ij->i", there.normal, pb - pa), pa, pb

        _, pa, pb = proxy(q)
        J = dp.point_jacobians(every, pa, pb, there.normal)
        fd = (proxy(q + h * q_dot)[0] - proxy(q - h * q_dot)[0]) / (2 * h)
        np.testing.assert_allclose(J @ q_dot, fd, atol=1e-8)


def test_bad_parameters_are_errors(scene):
    """Non-positive distances or a detection distance below d_s are errors naming the key."""
    robot, collision, selection = scene
    with pytest.raises(CollisionError, match="collision.security_distance"):
        CollisionConstraints(robot, collision, selection, security_distance=0.0)
    with pytest.raises(CollisionError, match="detection_distance"):
        CollisionConstraints(robot, collision, selection, detection_distance=0.015)
    with pytest.raises(CollisionError, match="positive step"):
        distance_bounds(0.1, 0.0, 0.0, 0.02, 1.0)


def test_initial_contact_is_an_error_naming_both(scene):
    """A state in contact raises naming both shapes' links (or the obstacle)."""
    robot, collision, selection = scene
    rows = CollisionConstraints(robot, collision, selection)
    q = np.zeros(robot.nv)  # link3's sphere 22 mm into the ball
    touching = rows.contacts(q)
    assert [(a, b) for a, b, _ in touching] == [("link3", "ball")]
    assert touching[0][2] == pytest.approx(np.hypot(0.08, 0.1) - 0.15)
    with pytest.raises(CollisionError, match="link3 and ball"):
        rows.check_initial_state(q)
    q[robot.index("x_c")] = 50.0
    rows.check_initial_state(q)


def test_distance_jacobian_kernel_matches_numpy(scene):
    """kernels.limits.distance_jacobians equals its numpy twin: n^T J_v + (p x n)^T J_w on
    the coordinates that move each shape's joint, B's minus A's."""
    robot, collision, selection = scene
    dp = DistancePass(robot, collision, selection.pairs)
    every = np.arange(len(selection.pairs))
    rng = np.random.default_rng(10)
    for _ in range(10):
        found = dp.compute(rng.uniform(-1.5, 1.5, robot.nv), np.inf, every, jacobians=True)
        J = np.asarray(dp.data.J)
        a, b = dp.pairs[found.index, 0], dp.pairs[found.index, 1]
        n = found.normal

        def side(p, shape, n=n, J=J):
            weights = np.hstack([n, np.cross(p, n)])
            return (weights @ J) * dp._support[dp.joint[shape]]

        twin = side(found.point_b, b) - side(found.point_a, a)
        np.testing.assert_allclose(dp.jacobians(found), twin, rtol=1e-12, atol=1e-14)


def hull_box(half):
    """A box-shaped coal.Convex of half sizes ``half``."""
    import coal

    pts = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half
    faces = [[0, 1, 2], [1, 2, 3], [4, 5, 6], [5, 6, 7], [0, 1, 4], [1, 4, 5]]
    faces += [[2, 3, 6], [3, 6, 7], [0, 2, 4], [2, 4, 6], [1, 3, 5], [3, 5, 7]]
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(faces), len(pts))
    bvh.addVertices(pts.astype(float))
    bvh.addTriangles(np.array(faces))
    bvh.endModel()
    bvh.buildConvexHull(True, "Qt")
    return bvh.convex


def test_contact_patch_rows_on_a_hull_face(tmp_path):
    """A hull lying flat over the floor, within 5 mm of its security distance: besides
    its own row the pair gets rows for three more of the four tied bottom vertices; each
    row's d'' Jacobian is the vertex's height rate (central difference)."""
    import pinocchio as pin

    robot, collision, selection = build(tmp_path)
    model = robot.model
    frame = model.getFrameId("link2", pin.BODY)
    joint = model.frames[frame].parentJoint
    hull = collision.add(
        "link2/hull",
        "link2",
        joint,
        pin.SE3.Identity(),
        "mesh",
        hull_box(np.array([0.05, 0.04, 0.03])),
        frame=frame,
    )
    from mmplan.collision.pairs import select_pairs

    selection = select_pairs(collision)
    floor = next(i for i, o in enumerate(collision.objects) if o.kind == "plane")
    k = next(i for i, (a, b) in enumerate(selection.pairs) if {a, b} == {hull, floor})
    q = np.zeros(robot.nv)
    probe = CollisionConstraints(robot, collision, selection, detection_distance=100.0)
    d = probe.distance_pass.compute(q, np.inf, [k]).distance[0]
    rows = CollisionConstraints(
        robot, collision, selection, security_distance=d - 2e-3, detection_distance=100.0
    )
    out = rows.evaluate(q, np.zeros(robot.nv), 0.01)
    r = out.distances.count
    extra = np.flatnonzero(out.ahead == k)
    assert extra.size == 3
    own = int(np.flatnonzero(out.distances.index == k)[0])
    np.testing.assert_allclose(out.lower[r + extra], out.lower[own], atol=1e-9)  # tied
    dp, h = rows.distance_pass, 1e-6
    q_dot = np.random.default_rng(11).normal(size=robot.nv)
    heights = []
    for sign in (1.0, -1.0):
        dp.placements(q + sign * h * q_dot)
        heights.append(dp.hull_points(hull)[:, 2])
    rates = (heights[0] - heights[1]) / (2 * h)
    for e in extra:
        assert np.min(np.abs(rates - out.G[r + e] @ q_dot)) < 1e-8
