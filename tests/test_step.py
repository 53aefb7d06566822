"""Step API: a loop of Controller.advance reproduces Planner.run exactly; inputs checked."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan.config import load_task_file
from mmplan.exceptions import DimensionError, MmplanError
from mmplan.integrators import Diverged
from mmplan.planner import Planner
from mmplan.references import Circle
from mmplan.step import Controller
from mmplan.tasks import PositionTask

from .conftest import CONFIGS


def short_planner(name, integrator, duration=2.0):
    loaded = load_task_file(CONFIGS / name)
    cfg = loaded.config.model_copy(
        update={
            "simulation": loaded.config.simulation.model_copy(
                update={"duration": duration, "integrator": integrator}
            )
        }
    )
    return Planner.from_task_file(type(loaded)(cfg, loaded.path))


@pytest.mark.parametrize("integrator", ["rk4", "sampled"])
@pytest.mark.parametrize("name", ["paper_eq20.yaml", "paper_eq13.yaml"])
def test_advance_loop_reproduces_planner_run(name, integrator):
    """Stepping from the task file's initial state gives Planner.run's samples bit for bit."""
    planner = short_planner(name, integrator)
    result = planner.run()
    controller = Controller.from_planner(planner)
    assert controller.method == integrator and controller.dt == planner.dt
    q, q_dot = controller.initial_state()
    for k, t in enumerate(result.t):
        assert np.array_equal(q, result.q[k]) and np.array_equal(q_dot, result.q_dot[k])
        step = controller.advance(t, q, q_dot)
        assert np.array_equal(step.q_ddot, result.q_ddot[k])
        assert np.array_equal(step.evaluation.error, result.error[k])
        assert step.evaluation.manipulability == result.manipulability[k]
        q, q_dot = step.state
    assert len(result.t) == 201


def test_step_is_the_generator_acceleration(rng):
    """step() returns the generator's q'' at the given state; lists are accepted."""
    controller = Controller.from_task_file(CONFIGS / "paper_eq20.yaml")
    q, q_dot = rng.normal(size=7), rng.normal(size=7)
    q[6] = 1.0
    expected = controller.generator.evaluate(0.7, q, q_dot).q_ddot
    assert np.array_equal(controller.step(0.7, q, q_dot), expected)
    assert np.array_equal(controller.step(0.7, q.tolist(), list(q_dot)), expected)
    assert np.array_equal(controller.evaluate(0.7, q, q_dot).q_ddot, expected)


def test_from_objects_builds_both_generators(paper_model, paper_platform):
    """from_objects builds Eq. (13) / Eq. (20) from Python objects, with the given options."""
    task = PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))
    q = np.array([0, 0, np.pi / 2, 0, 0, np.pi / 4, -np.pi / 4])
    for name in ("eq13", "eq20"):
        controller = Controller.from_objects(
            paper_model, task, paper_platform, name, dt=0.01, damping=0.01
        )
        assert controller.generator.name == name and controller.generator.damping == 0.01
        result = controller.advance(0.0, q, np.zeros(7))
        assert np.all(np.isfinite(result.q_ddot))
        assert np.allclose(result.q, q + 0.5 * 0.01**2 * result.q_ddot)  # sampled hold
    with pytest.raises(MmplanError, match="unknown generator 'eq99'"):
        Controller.from_objects(paper_model, task, paper_platform, "eq99")


@pytest.fixture(scope="module")
def controller():
    return Controller.from_task_file(load_task_file(CONFIGS / "paper_eq20.yaml"))


@pytest.mark.parametrize(
    "q,q_dot,match",
    [
        (np.zeros(6), np.zeros(7), r"q: expected shape \(7,\), got \(6,\)"),
        (np.zeros(7), np.zeros((7, 1)), r"q_dot: expected shape \(7,\), got \(7, 1\)"),
        (np.zeros(7), 3.0, r"q_dot: expected shape \(7,\), got \(\)"),
    ],
)
def test_wrong_shapes_are_rejected(controller, q, q_dot, match):
    """q and q_dot of another shape raise DimensionError naming the argument and shapes."""
    with pytest.raises(DimensionError, match=match):
        controller.step(0.0, q, q_dot)


def test_bad_values_are_rejected(controller):
    """Non-numeric or non-finite inputs and a missing dt raise MmplanError, not NaN."""
    q = np.zeros(7)
    with pytest.raises(MmplanError, match="q must be an array of 7 numbers"):
        controller.step(0.0, ["a"] * 7, q)
    bad = q.copy()
    bad[3] = np.nan
    with pytest.raises(MmplanError, match="q_dot is not finite"):
        controller.step(0.0, q, bad)
    with pytest.raises(MmplanError, match="t is not finite"):
        controller.step(float("inf"), q, q)
    with pytest.raises(MmplanError, match="t must be a number"):
        controller.step("now", q, q)
    with pytest.raises(MmplanError, match="dt must be a positive"):
        controller.advance(0.0, q, q, dt=-0.01)
    with pytest.raises(MmplanError, match="unknown step method 'euler'"):
        controller.advance(0.0, q, q, method="euler")
    with pytest.raises(MmplanError, match="dt must be a positive"):
        Controller(controller.generator).advance(0.0, q, q)


def test_advance_reports_divergence(controller):
    """A next state past max_speed raises Diverged at t + dt, as the integrators do."""
    fast = Controller(controller.generator, dt=0.01, max_speed=1e-6)
    q, q_dot = fast.initial_state()
    q[5], q[6] = np.pi / 4, -np.pi / 4
    with pytest.raises(Diverged, match="exceeds max_speed") as info:
        fast.advance(0.5, q, q_dot)
    assert info.value.t == pytest.approx(0.51)


def test_steps_reuse_the_built_objects(controller, monkeypatch):
    """Stepping parses nothing: with the task-file loader broken, steps still run and the
    model's Pinocchio data is the same object before and after."""
    import mmplan.config
    import mmplan.step

    def broken(*_):
        raise AssertionError("task file parsed during a step")

    monkeypatch.setattr(mmplan.config, "load_task_file", broken)
    monkeypatch.setattr(mmplan.step, "load_task_file", broken)
    data = controller.model.data
    q, q_dot = controller.initial_state()
    for k in range(5):
        q, q_dot = controller.advance(k * 0.01, q, q_dot).state
    assert controller.model.data is data
