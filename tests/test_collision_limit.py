"""The collision limit in plans and in the step API: rows of the bounded solve that keep
every pair at its security distance, the record of what they did, obstacles that move
between steps, and bad collision input as clean errors."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from mmplan.cli import main
from mmplan.collision.record import CollisionRecord
from mmplan.exceptions import CollisionError, ConfigError, MmplanError
from mmplan.limits import LIMITS, StepConstraints
from mmplan.limits.collision import CollisionLimit
from mmplan.planner import Planner
from mmplan.step import Controller

from .conftest import CONFIGS

#: The Z1 on a differential drive, short runs (the arm reaches forward and up).
Z1 = yaml.safe_load((CONFIGS / "z1_position_eq20.yaml").read_text())


def task(tmp_path, name="z1", **sections):
    data = yaml.safe_load(yaml.safe_dump(Z1))
    data["name"] = name
    data["simulation"] = {"duration": 4.0, "dt": 0.01, "integrator": "rk4"}
    data.update(sections)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def collision_limit(planner) -> CollisionLimit:
    return next(lim for lim in planner.generator.limits if isinstance(lim, CollisionLimit))


def tool_position(planner, q, frame="gripperStator") -> np.ndarray:
    model = planner.model
    model.update(q)
    return np.array(model.frame_placement(model.frame_id(frame)).translation)


def obstacle_columns(record: CollisionRecord, name: str) -> np.ndarray:
    return np.array([label.startswith(f"{name} -- ") for label in record.pairs])


def test_registered_and_off_for_a_robot_without_geometry():
    """The limit is one entry of LIMITS; the paper robot has no collision geometry, so no
    limit is built and Result.collision is None (its plan is the closed form)."""
    assert LIMITS["collision"] is CollisionLimit
    planner = Planner.from_yaml(CONFIGS / "paper_eq20.yaml")
    assert not any(isinstance(lim, CollisionLimit) for lim in planner.generator.limits)


def test_no_pair_near_adds_no_row(tmp_path):
    """Far from everything the limit asks nothing: StepConstraints() (0 rows)."""
    planner = Planner.from_yaml(task(tmp_path))
    limit = collision_limit(planner)
    far = limit.collision.detection_distance
    step = limit.constraints(planner.model, planner.q0, planner.q_dot0, 0.01)
    found = limit.collision.distances(planner.q0)
    assert (step.rows == 0) == (found.count == 0)
    if found.count:
        assert np.all(found.distance < far)
    assert StepConstraints().rows == 0


@pytest.fixture(scope="module")
def through_ball(tmp_path_factory):
    """A ball placed where the unconstrained plan's tool passes at t = 2 s: the plans
    without and with the collision limit."""
    tmp = tmp_path_factory.mktemp("ball")
    off = Planner.from_yaml(task(tmp, "off", collision={"enabled": False}))
    free = off.run()
    centre = tool_position(off, free.q[200])
    ball = {"name": "ball", "type": "sphere", "radius": 0.05, "xyz": [float(x) for x in centre]}
    on = Planner.from_yaml(task(tmp, "on", obstacles=[ball]))
    return free, on, on.run()


def test_a_plan_that_collides_keeps_the_security_distance(through_ball):
    """Without the limit the tool goes through the ball; with it every ball pair keeps
    d >= d_s - 1e-4 m at every sample, rows were binding, and the rolling residual
    ||A q'|| stays small (the Pfaffian rows are hard in every solve)."""
    free, planner, result = through_ball
    limit = collision_limit(planner)
    columns = obstacle_columns(result.collision, "ball")
    index = np.flatnonzero(
        [limit.collision.collision.objects[b].obstacle for _, b in limit.collision.selection.pairs]
    )
    crossing = min(
        limit.collision.distance_pass.compute(q, np.inf, index).distance.min() for q in free.q[::5]
    )
    assert crossing < 0  # the unconstrained plan collides
    record = result.collision
    assert result.status == "ok"
    assert record.distances.shape == (len(result.t), len(record.pairs))
    ball = record.distances[:, columns]
    assert np.isfinite(ball).any()
    assert np.nanmin(ball) >= record.security_distance - 1e-4
    assert np.nanmin(record.distances) >= record.self_security_distance - 1e-4
    assert record.binding.max() >= 1 and record.active.max() >= record.binding.max()
    # rolling residual: at rounding without the rows; with them RK4 combines stage
    # accelerations whose active set changes inside a step (2.5e-6 at worst), and
    # q' is projected back onto A's null space after such steps (Result.projection)
    assert free.constraint_residual.max() < 1e-8
    assert result.constraint_residual.max() < 1e-10
    assert result.projection is not None and result.projection.max() > 0


def test_record_contract(through_ball):
    """CollisionRecord: labels, nan beyond detection, counts, events, distances."""
    _, planner, result = through_ball
    record = result.collision
    assert all(" -- " in label for label in record.pairs)
    assert len(set(record.pairs)) == len(record.pairs)
    assert any(label.startswith("ball -- ") for label in record.pairs)
    within = np.isfinite(record.distances)
    assert np.array_equal(within.sum(axis=1), record.active)
    assert np.all(record.distances[within] < record.detection_distance)
    assert record.active.dtype.kind == "i" and record.binding.dtype.kind == "i"
    assert np.all(record.binding <= record.active)
    for event in record.events:
        assert set(event) == {"t", "kind", "pair", "detail"}
        assert event["kind"] in ("entering_too_fast", "task_relaxed")
        assert event["pair"] in record.pairs
    assert (record.security_distance, record.self_security_distance) == (0.02, 0.01)


def test_an_obstacle_dead_ahead_stops_the_differential_drive(tmp_path):
    """A wall across the path of a target beyond it: the base (which cannot slide
    sideways) stops short of the wall, every pair keeps d >= d_s - 1e-4 m (the gripper's
    hull slides along the wall, its closest features changing: the look-ahead rows), the
    rows are never moved, and the run says the arm entered too fast and the task was
    relaxed."""
    wall = {"name": "wall", "type": "box", "size": [0.1, 4.0, 2.0], "xyz": [1.5, 0.0, 1.0]}
    path = task(
        tmp_path,
        "wall",
        reference={"type": "point", "position": [3.0, 0.0, 0.5]},
        obstacles=[wall],
    )
    result = Planner.from_yaml(path).run()
    record = result.collision
    assert result.status == "ok"
    face = 1.5 - 0.05
    assert result.q[:, 0].max() < face - 0.3  # the base's centre, its body 0.3 m ahead of it
    columns = obstacle_columns(record, "wall")
    assert np.nanmin(record.distances[:, columns]) >= record.security_distance - 1e-4
    assert np.nanmin(record.distances) >= record.self_security_distance - 1e-4
    relaxed = [e for e in record.events if e["kind"] == "task_relaxed"]
    assert relaxed and result.slack.max() > 0
    fast = [e for e in record.events if e["kind"] == "entering_too_fast"]
    assert fast and all("braked at" in e["detail"] for e in fast)  # braked, not moved
    assert np.linalg.norm(result.error[-1]) > 0.5  # the target beyond the wall is not reached
    assert result.constraint_residual.max() < 1e-10  # as in the ball test: projected


def test_controller_sees_an_obstacle_moved_between_steps(tmp_path):
    """Step API: an obstacle far away adds no row; moved next to the tool (as a camera
    would report it) the next step has rows and keeps clear of it; bad names are errors."""
    ball = {"name": "ball", "type": "sphere", "radius": 0.05, "xyz": [10.0, 10.0, 10.0]}
    planner = Planner.from_yaml(task(tmp_path, "moving", obstacles=[ball]))
    controller = Controller.from_planner(planner)
    limit = collision_limit(planner)
    q, v = controller.initial_state()
    tool = tool_position(planner, q)
    controller.set_obstacle_pose("ball", tool + np.array([0.12, 0.0, 0.0]), (0.0, 0.0, 0.0))
    t = 0.0
    closest = np.inf
    for _ in range(150):
        step = controller.advance(t, q, v)
        t, (q, v) = t + controller.dt, step.state
        found = limit.collision.distances(q)
        ball_pairs = [
            d
            for k, d in zip(found.index, found.distance, strict=True)
            if "ball" in limit.collision.pair_names(int(k))
        ]
        closest = min([closest, *ball_pairs])
    assert limit.last is not None
    assert closest < limit.collision.detection_distance  # the ball was seen
    assert closest >= limit.collision.security_distance - 1e-4
    with pytest.raises(CollisionError, match="unknown obstacle 'bal'"):
        controller.set_obstacle_pose("bal", (0, 0, 0))
    paper = Controller.from_planner(Planner.from_yaml(CONFIGS / "paper_eq20.yaml"))
    with pytest.raises(MmplanError, match="no collision limit"):
        paper.set_obstacle_pose("ball", (0, 0, 0))


def bad_cases():
    return {
        "negative radius": (
            {"obstacles": [{"name": "b", "type": "sphere", "radius": -1, "xyz": [2, 0, 1]}]},
            "obstacles[0].radius",
        ),
        "unknown type": (
            {"obstacles": [{"name": "b", "type": "cube", "size": [1, 1, 1]}]},
            "obstacles[0]",
        ),
        "duplicate name": (
            {
                "obstacles": [
                    {"name": "b", "type": "sphere", "radius": 0.1, "xyz": [3, 0, 1]},
                    {"name": "b", "type": "sphere", "radius": 0.1, "xyz": [4, 0, 1]},
                ]
            },
            "obstacles[1].name",
        ),
        "misspelt obstacle key": (
            {"obstacles": [{"name": "b", "type": "sphere", "raduis": 0.1}]},
            "did you mean 'radius'",
        ),
        "misspelt collision key": (
            {"collision": {"detection_distanse": 0.2}},
            "did you mean 'detection_distance'",
        ),
        "missing SRDF": ({"robot_srdf": "nope.srdf"}, "robot.srdf"),
        "SRDF with an unknown link": ({"robot_srdf": "bad.srdf"}, "robot.srdf"),
        "ignore names an unknown link": (
            {"collision": {"ignore": [["link01", "lnk02"]]}},
            "collision.ignore",
        ),
        "initial contact": (
            {"obstacles": [{"name": "block", "type": "box", "size": [1, 1, 1], "xyz": [0, 0, 0]}]},
            "block",
        ),
    }


@pytest.mark.parametrize("case", list(bad_cases()))
def test_bad_collision_input_exits_2_naming_the_key(tmp_path, capsys, case):
    """Each bad collision input: exit 2 from `mmplan validate`, one line naming the key
    (or both links), no traceback."""
    sections, expected = bad_cases()[case]
    (tmp_path / "bad.srdf").write_text(
        '<robot name="z1"><disable_collisions link1="link01" link2="nolink" reason="x"/></robot>'
    )
    sections = dict(sections)
    srdf = sections.pop("robot_srdf", None)
    path = task(tmp_path, "bad", **sections)
    if srdf is not None:
        data = yaml.safe_load(path.read_text())
        data["robot"]["srdf"] = srdf
        path.write_text(yaml.safe_dump(data))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {path}") and expected in err, err
    assert "Traceback" not in err
    if case == "initial contact":
        assert "initial state is in collision" in err and "base_link" in err


def test_obstacle_errors_name_the_key_in_python(tmp_path):
    """The same errors from Python: ConfigError with ``key`` obstacles[i].field."""
    with pytest.raises(ConfigError) as info:
        Planner.from_yaml(
            task(tmp_path, "k", obstacles=[{"name": "b", "type": "box", "size": [1, 0, 1]}])
        )
    assert info.value.key == "obstacles[0].size[1]"


def test_rows_beyond_the_joints_are_moved_to_the_strongest_braking():
    """A row no acceleration within the box and the Pfaffian rows can keep (G x >= 5
    where at most 2 is possible) is never traded against the task: the first phase finds
    the least it must move (3), the solve keeps the moved row hard (G x = 2, the most the
    joints give), the Pfaffian row exactly and the task row; ``lowered`` says by how
    much. A feasible row is not moved."""
    from mmplan.limits import BoundedSolver

    solver = BoundedSolver(4, 1, 1)
    J, b_J = np.array([[0.0, 0.0, 1.0, 0.0]]), np.array([-0.5])
    A, b_A = np.array([[1.0, -1.0, 0.0, 0.0]]), np.array([0.0])
    lb, ub = np.full(4, -1.0), np.full(4, 1.0)
    G = np.array([[1.0, 1.0, 0.0, 0.0]])
    sol = solver.solve(
        0.0, np.zeros(4), J, b_J, A, b_A, lb, ub, G, np.array([5.0]), np.array([np.inf])
    )
    assert sol.lowered == pytest.approx([3.0], abs=1e-5)
    assert G @ sol.q_ddot == pytest.approx([2.0], abs=1e-5)
    assert A @ sol.q_ddot == pytest.approx(-b_A, abs=1e-12)
    assert J @ sol.q_ddot == pytest.approx(-b_J, abs=1e-9) and not np.any(sol.slack)
    ok = solver.solve(
        0.0, np.zeros(4), J, b_J, A, b_A, lb, ub, G, np.array([1.0]), np.array([np.inf])
    )
    assert ok.lowered is None and G @ ok.q_ddot >= 1.0 - 1e-9


def test_joints_too_slow_to_brake_move_the_rows_and_say_so(tmp_path):
    """The wall again with wheels and joints limited to 2 rad/s^2: the gripper enters
    faster than they can brake it, so the rows are moved to the strongest braking the
    bounds and the Pfaffian rows allow (never traded against the task): the run records
    it, the hulls never touch, and the wheels keep rolling."""
    wall = {"name": "wall", "type": "box", "size": [0.1, 4.0, 2.0], "xyz": [1.5, 0.0, 1.0]}
    slow = {"acceleration": 2.0, "joints": {w: {"acceleration": 2.0} for w in ("phi_1", "phi_2")}}
    path = task(
        tmp_path,
        "slow",
        reference={"type": "point", "position": [3.0, 0.0, 0.5]},
        obstacles=[wall],
        limits=slow,
    )
    result = Planner.from_yaml(path).run()
    record = result.collision
    assert result.status == "ok"
    moved = [e for e in record.events if "rows moved by up to" in e["detail"]]
    assert moved and all(e["kind"] == "entering_too_fast" for e in moved)
    assert np.all(np.diff([e["t"] for e in moved]) > 0.015)  # one per streak of samples
    assert 0 < np.nanmin(record.distances) < record.security_distance
    assert np.all(np.abs(result.q_dot[:, [3, 4]]).max(axis=0) < 1e3)
    assert result.constraint_residual.max() < 1e-5
