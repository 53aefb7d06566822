"""The limits family: a new limit is one class plus one registry line, its rows are hard
in the bounded solve, and the closed form stays bit for bit where they are inactive."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mmplan.config import load_task_file
from mmplan.generators import PseudoInverse, VibrationReduction
from mmplan.limits import (
    LIMITS,
    JointLimits,
    Limit,
    StepConstraints,
    combine,
    limits_from_config,
)
from mmplan.planner import Planner
from mmplan.references import Circle
from mmplan.step import Controller
from mmplan.tasks import PositionTask

from .conftest import CONFIGS


class ElbowFloor(Limit):
    """Throwaway plugin: the row ``q_2'' >= floor`` [rad/s^2] while the elbow is not
    moving up (``q_2' <= 0``), no row otherwise (the row count changes during a run)."""

    floor = 0.0  # set by each test

    def __init__(self, index: int, nv: int, floor: float):
        self.index, self.nv, self.floor = index, nv, floor

    def constraints(self, model, q, q_dot, dt):
        if q_dot[self.index] > 0:
            return StepConstraints(G=np.zeros((0, self.nv)))
        G = np.zeros((1, self.nv))
        G[0, self.index] = 1.0
        return StepConstraints(G=G, row_lower=np.array([self.floor]))

    @classmethod
    def from_config(cls, model, cfg, **context):
        return cls(model.index("q_2"), model.nv, cls.floor)


def test_a_registered_limit_is_built_from_the_task_file(monkeypatch):
    """One class and one LIMITS line: the planner builds it through the registry's
    reader, the generator holds it, the Controller and the run honour it."""
    free = Planner.from_yaml(CONFIGS / "paper_eq20.yaml")
    free_run = dataclasses.replace(free, duration=3.0).run()
    i = free.model.index("q_2")
    assert (free_run.q_ddot[free_run.q_dot[:, i] <= 0, i] < -0.05 - 1e-6).any()
    monkeypatch.setitem(LIMITS, "elbow_floor", ElbowFloor)
    monkeypatch.setattr(ElbowFloor, "floor", -0.05)
    planner = Planner.from_yaml(CONFIGS / "paper_eq20.yaml")
    assert [type(lim) for lim in planner.generator.limits] == [ElbowFloor]
    short = dataclasses.replace(planner, duration=3.0)
    result = short.run()
    assert result.status == "ok"
    braking = result.q_dot[:, i] <= 0
    assert np.all(result.q_ddot[braking, i] >= -0.05 - 1e-9)
    at_floor = braking & (np.abs(result.q_ddot[:, i] + 0.05) <= 1e-9)
    assert at_floor.any()  # the row was active
    assert result.slack is not None and not result.slack.any()  # task rows held
    k = int(np.flatnonzero(at_floor)[0])
    a = Controller.from_planner(planner).step(result.t[k], result.q[k], result.q_dot[k])
    assert a[i] >= -0.05 - 1e-9


def test_reader_builds_every_registered_limit(paper_model, monkeypatch):
    """limits_from_config asks every registered type, in order; None answers drop out."""
    monkeypatch.setitem(LIMITS, "elbow_floor", ElbowFloor)
    loaded = load_task_file(CONFIGS / "paper_eq20.yaml").config  # joint limits off
    built = limits_from_config(paper_model, loaded, free=("x_c", "y_c", "theta"))
    assert [type(lim) for lim in built] == [ElbowFloor]


@pytest.mark.parametrize("cls", [PseudoInverse, VibrationReduction])
def test_rows_hold_when_active_and_the_closed_form_stays_when_not(
    cls, paper_model, paper_platform, rng
):
    """A row below the closed form's q_2'' leaves it bit for bit; a row above it is met
    to 1e-9 by the bounded solve, with the Pfaffian rows exact."""
    task = PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))
    free = cls(paper_model, task, paper_platform)
    i = paper_model.index("q_2")
    limit = ElbowFloor(i, paper_model.nv, 0.0)
    bounded = cls(paper_model, task, paper_platform, limits=[limit])
    for _ in range(10):
        q = rng.uniform(-1.0, 1.0, paper_model.nv)
        v = rng.uniform(-0.3, 0.3, paper_model.nv)
        v[i] = -abs(v[i])  # the row applies
        t = float(rng.uniform(0, 10))
        a = free.evaluate(t, q, v).q_ddot
        limit.floor = a[i] - 1.0
        ev = bounded.evaluate(t, q, v, bounded.step_constraints(q, v, 0.01))
        assert np.array_equal(ev.q_ddot, a) and ev.slack == 0.0
        limit.floor = a[i] + 1.0
        ev = bounded.evaluate(t, q, v, bounded.step_constraints(q, v, 0.01))
        assert ev.q_ddot[i] >= limit.floor - 1e-9 and abs(ev.q_ddot[i] - limit.floor) <= 1e-9
        A = paper_platform.compute_matrix(q)
        b_A = paper_platform.compute_drift(q, v) + 3.0 * (A @ v)
        assert np.max(np.abs(A @ ev.q_ddot + b_A)) <= 1e-9


def test_boxes_intersect_and_rows_stack():
    """combine: largest lower, smallest upper (the earlier box where they leave
    nothing), rows stacked with open sides as -inf / inf; one part passes unchanged."""
    one = StepConstraints(np.array([-1.0, -2.0, 0.0]), np.array([1.0, 2.0, 0.5]))
    assert combine([one], 3) is one
    two = StepConstraints(np.array([-0.5, 3.0, -1.0]), np.array([2.0, 4.0, 0.2]))
    G = np.eye(3)[:2]
    rows = StepConstraints(G=G, row_upper=np.array([1.0, 2.0]))
    both = combine([one, two, rows], 3)
    assert both.lower.tolist() == [-0.5, -2.0, 0.0]
    assert both.upper.tolist() == [1.0, 2.0, 0.2]
    assert both.rows == 2 and np.array_equal(both.G, G)
    assert both.row_lower.tolist() == [-np.inf, -np.inf] and both.row_upper.tolist() == [1, 2]


def test_joint_limits_give_a_box():
    """JointLimits asks for a box only (the viability bounds), no rows."""
    lim = JointLimits(("a",), [-1.0], [1.0], [2.0], [5.0])
    step = lim.constraints(None, np.zeros(1), np.zeros(1), 0.01)
    assert step.G is None and step.rows == 0 and step.lower[0] < 0 < step.upper[0]
