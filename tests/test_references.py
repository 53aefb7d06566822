"""Reference trajectories beyond the circle: timing laws, line, waypoints, point, orientation
and pose references (values at the ends, derivatives by finite differences)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mmplan.exceptions import DimensionError, MmplanError
from mmplan.references import (
    Circle,
    FixedOrientation,
    FixedPose,
    Line,
    Point,
    PoseReference,
    Rotation,
    Slerp,
    TimingLaw,
    Waypoints,
)

H = 1e-5


def _fd_check(reference, times, tol=1e-6):
    """d' and d'' of a position reference match central differences at ``times``."""
    for t in times:
        minus, here, plus = (reference.sample(t + k * H) for k in (-1, 0, 1))
        velocity = (plus.value - minus.value) / (2 * H)
        acceleration = (plus.velocity - minus.velocity) / (2 * H)
        assert np.allclose(here.velocity, velocity, atol=tol), t
        assert np.allclose(here.acceleration, acceleration, atol=tol * 10), t


@pytest.mark.parametrize("kind", ["quintic", "cubic"])
def test_timing_law_ends_and_derivatives(kind):
    """s goes 0 -> 1 with zero end velocity; s', s'' match finite differences."""
    law = TimingLaw(2.0, 1.0, kind)
    assert law(0.5) == (0.0, 0.0, 0.0) and law(1.0)[0] == 0.0
    assert law(3.0)[0] == pytest.approx(1.0) and law(4.0) == (1.0, 0.0, 0.0)
    assert law(2.0)[0] == pytest.approx(0.5)
    for t in np.linspace(1.05, 2.95, 9):
        s_m, s_0, s_p = (law(t + k * H) for k in (-1, 0, 1))
        assert s_0[1] == pytest.approx((s_p[0] - s_m[0]) / (2 * H), abs=1e-7)
        assert s_0[2] == pytest.approx((s_p[1] - s_m[1]) / (2 * H), abs=1e-6)
    assert law(1.0 + 1e-9)[1] == pytest.approx(0.0, abs=1e-6)


def test_quintic_has_zero_end_acceleration():
    """The quintic law starts and ends at rest in velocity and acceleration."""
    law = TimingLaw(1.0)
    for t in (1e-9, 1 - 1e-9):
        _, ds, dds = law(t)
        assert abs(ds) < 1e-6 and abs(dds) < 1e-6


def test_bad_timing_laws():
    """A non-positive duration or unknown law is an MmplanError naming it."""
    with pytest.raises(MmplanError, match="duration must be > 0"):
        TimingLaw(0.0)
    with pytest.raises(MmplanError, match="unknown timing law 'linear'"):
        TimingLaw(1.0, kind="linear")


def test_line_segment():
    """A line rests at start before, reaches end after, and its derivatives are exact."""
    line = Line([0.0, 1.0, 2.0], [1.0, -1.0, 2.5], duration=3.0, start_time=0.5)
    assert line.dim == 3
    assert np.allclose(line.sample(0.0).value, [0.0, 1.0, 2.0])
    assert np.allclose(line.sample(10.0).value, [1.0, -1.0, 2.5])
    assert np.allclose(line.sample(2.0).value, [0.5, 0.0, 2.25])  # half-way in time
    _fd_check(line, np.linspace(0.6, 3.4, 8))


def test_line_dimension_mismatch():
    """Start and end of different sizes are a DimensionError."""
    with pytest.raises(DimensionError, match="line end"):
        Line([0, 0], [1, 1, 1], 1.0)


@pytest.mark.parametrize("interpolation", ["spline", "segments"])
def test_waypoints_pass_through_points(interpolation):
    """Waypoint paths reach every point at its time, rest outside, derivatives exact."""
    points = [[0.0, 0.0, 0.5], [0.3, 0.1, 0.6], [0.2, 0.4, 0.4], [0.0, 0.2, 0.5]]
    times = [1.0, 3.0, 4.5, 7.0]
    ref = Waypoints(points, times, interpolation)
    for p, t in zip(points, times, strict=True):
        assert np.allclose(ref.sample(t).value, p, atol=1e-12)
    assert np.allclose(ref.sample(0.0).velocity, 0.0)
    assert np.allclose(ref.sample(1.0 + 1e-9).velocity, 0.0, atol=1e-6)  # clamped start
    assert np.allclose(ref.sample(8.0).value, points[-1])
    inner = [t for t in np.linspace(1.1, 6.9, 12) if min(abs(t - np.array(times))) > 1e-3]
    _fd_check(ref, inner, tol=1e-5)


def test_waypoint_segments_stop_at_each_point():
    """With segments, the path is at rest at every intermediate waypoint."""
    ref = Waypoints([[0, 0], [1, 0], [1, 1]], [0, 1, 2], "segments")
    assert np.allclose(ref.sample(1.0).velocity, 0.0)
    assert np.allclose(ref.sample(1.5).value, [1.0, 0.5])


@pytest.mark.parametrize(
    "points, times, message",
    [
        ([[0, 0]], [0], "at least 2 points"),
        ([[0, 0], [1, 1]], [0, 1, 2], "2 points but 3 times"),
        ([[0, 0], [1, 1]], [1, 1], "increase strictly"),
        ([[0, 0], [1, 1, 1]], [0, 1], "same dimension"),
    ],
)
def test_bad_waypoints(points, times, message):
    """Malformed waypoints are MmplanErrors saying what is wrong."""
    with pytest.raises(MmplanError, match=message):
        Waypoints(points, times)


def test_point_is_constant():
    """A point reference has zero velocity and acceleration."""
    ref = Point([1.0, 2.0, 3.0])
    sample = ref.sample(5.0)
    assert ref.dim == 3 and np.allclose(sample.value, [1, 2, 3])
    assert not sample.velocity.any() and not sample.acceleration.any()


def test_circle_in_a_tilted_plane():
    """A 3-D circle stays in the plane of its axes at its radius (derivatives exact)."""
    ref = Circle([1.0, 0.0, 0.5], 0.2, 0.7, 0.3, axes=((1, 0, 0), (0, 0.8, 0.6)))
    normal = np.cross([1, 0, 0], [0, 0.8, 0.6])
    for t in np.linspace(0, 9, 7):
        offset = ref.sample(t).value - ref.center
        assert abs(offset @ normal) < 1e-12 and np.linalg.norm(offset) == pytest.approx(0.2)
    _fd_check(ref, np.linspace(0.1, 9, 6))


def _orientation_fd(ref, times):
    """R' = [w]x R and w' match finite differences."""
    for t in times:
        minus, here, plus = (ref.sample(t + k * H) for k in (-1, 0, 1))
        dR = (plus.rotation - minus.rotation) / (2 * H)
        w_fd = pin.unSkew(dR @ here.rotation.T)
        assert np.allclose(here.angular_velocity, w_fd, atol=1e-6), t
        dw = (plus.angular_velocity - minus.angular_velocity) / (2 * H)
        assert np.allclose(here.angular_acceleration, dw, atol=1e-5), t
        assert np.allclose(here.rotation.T @ here.rotation, np.eye(3), atol=1e-12)


def test_fixed_orientation():
    """A fixed orientation is R(rpy) with zero angular velocity."""
    ref = FixedOrientation([0.1, -0.2, 0.3])
    s = ref.sample(2.0)
    assert np.allclose(s.rotation, pin.rpy.rpyToMatrix(0.1, -0.2, 0.3))
    assert not s.angular_velocity.any()


def test_rotation_about_world_axis():
    """A constant-rate rotation turns by w t about its world axis."""
    ref = Rotation([0, 0, 2.0], 0.5, [0.3, 0.0, 0.0])
    s = ref.sample(2.0)
    assert np.allclose(s.rotation, pin.rpy.rpyToMatrix(0, 0, 1.0) @ pin.rpy.rpyToMatrix(0.3, 0, 0))
    assert np.allclose(s.angular_velocity, [0, 0, 0.5])
    _orientation_fd(ref, [0.0, 1.3, 4.0])


def test_slerp_reaches_the_end_orientation():
    """Slerp starts at R0, ends at R1, along the geodesic; derivatives exact."""
    ref = Slerp([0.1, 0.2, 0.3], [-0.4, 0.5, 1.2], duration=4.0, start_time=1.0)
    assert np.allclose(ref.sample(0.0).rotation, pin.rpy.rpyToMatrix(0.1, 0.2, 0.3))
    assert np.allclose(ref.sample(6.0).rotation, pin.rpy.rpyToMatrix(-0.4, 0.5, 1.2))
    _orientation_fd(ref, np.linspace(1.1, 4.9, 6))


def test_bad_orientation_references():
    """Zero axes, wrong rpy sizes and half-turn slerps are MmplanErrors."""
    with pytest.raises(MmplanError, match="axis must be a non-zero 3-vector"):
        Rotation([0, 0, 0], 1.0)
    with pytest.raises(MmplanError, match="rpy must be 3 finite angles"):
        FixedOrientation([0, 0])
    with pytest.raises(MmplanError, match="half a turn apart"):
        Slerp([0, 0, 0], [np.pi, 0, 0], 1.0)


def test_pose_reference_samples_six_components():
    """A pose reference samples (p, log R), (p', w), (p'', w') and its pose parts."""
    ref = PoseReference(Line([0, 0, 0], [1, 0, 0], 2.0), Rotation([0, 0, 1], 0.2))
    s = ref.sample(1.0)
    assert ref.dim == 6 and s.value.shape == (6,)
    assert np.allclose(s.value[3:], [0, 0, 0.2]) and np.allclose(s.velocity[3:], [0, 0, 0.2])
    pose = ref.sample_pose(1.0)
    assert np.allclose(pose.position, s.value[:3])
    with pytest.raises(MmplanError, match="needs a 3-D position reference"):
        PoseReference(Point([0, 0]), FixedOrientation([0, 0, 0]))


def test_fixed_pose():
    """A fixed pose is constant in position and orientation."""
    ref = FixedPose([0.5, 0.1, 0.9], [np.pi, 0, 0])
    a, b = ref.sample_pose(0.0), ref.sample_pose(7.0)
    assert np.allclose(a.position, b.position) and np.allclose(a.rotation, b.rotation)
    assert not b.velocity.any() and not b.angular_velocity.any()
