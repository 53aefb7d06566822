"""The objectives family: Eq. (20)'s q0'' is the weighted sum of the listed objectives, the
default list is the paper's pair to the bit, and a new objective is one class plus one
registry line."""

from __future__ import annotations

import dataclasses
from typing import Literal

import numpy as np
import pytest
import yaml

from mmplan.config import load_task_file
from mmplan.exceptions import ConfigError
from mmplan.generators import VibrationReduction
from mmplan.kernels import objectives as objective_kernels
from mmplan.objectives import (
    OBJECTIVES,
    ManipulabilityAscent,
    Objective,
    ObjectiveSection,
    PlatformDamping,
)
from mmplan.planner import Planner
from mmplan.references import Circle
from mmplan.schema import PositiveReal
from mmplan.tasks import PositionTask

from .conftest import CONFIGS


class ElbowSpring(Objective):
    """Throwaway objective: ``a = -k (q_2 - 1)`` on the elbow, weight 1 everywhere."""

    type_name = "elbow_spring"

    class Config(ObjectiveSection):
        type: Literal["elbow_spring"] = "elbow_spring"
        stiffness: PositiveReal = 1.0

    def __init__(self, nv: int, index: int, stiffness: float):
        self.index, self.stiffness = index, stiffness
        self.velocity_gain = np.zeros(nv)

    def update(self, model, t, q, q_dot, error, error_rate, out):
        out[self.index] = -self.stiffness * (q[self.index] - 1.0)
        return None

    def weight(self, c):
        return 1.0

    @classmethod
    def from_config(cls, cfg, context):
        return cls(context.model.nv, int(context.model.index("q_2")), cfg.stiffness)


def paper_data(**generator) -> dict:
    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["robot"]["urdf"] = str((CONFIGS / data["robot"]["urdf"]).resolve())
    data["simulation"]["duration"] = 2.0
    data["generator"].update(generator)
    return data


def write(tmp_path, data) -> object:
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_throwaway_objective_is_one_class_and_one_line(tmp_path, monkeypatch):
    """Registered by one line (after the schema was built without it), the objective
    validates (keys checked, type suggested), the generator holds it, and q0'' is its
    weighted acceleration; unregistered, its type is unknown again."""
    load_task_file(write(tmp_path, paper_data()))  # the schema, built before the plugin
    monkeypatch.setitem(OBJECTIVES, "elbow_spring", ElbowSpring)
    bad = paper_data(objectives=[{"type": "elbow_sprng"}])
    with pytest.raises(ConfigError, match="did you mean 'elbow_spring'") as err:
        load_task_file(write(tmp_path, bad))
    assert err.value.key == "generator.objectives.0"
    bad = paper_data(objectives=[{"type": "elbow_spring", "stifness": 2.0}])
    with pytest.raises(ConfigError, match="did you mean 'stiffness'") as err:
        load_task_file(write(tmp_path, bad))
    assert err.value.key == "generator.objectives.0.stifness"
    data = paper_data(objectives=[{"type": "elbow_spring", "stiffness": 2.0}])
    planner = Planner.from_task_file(load_task_file(write(tmp_path, data)))
    (objective,) = planner.generator.objectives
    assert isinstance(objective, ElbowSpring) and objective.stiffness == 2.0
    gen = planner.generator
    q, v = np.linspace(0.1, 0.7, 7), np.linspace(-0.3, 0.3, 7)
    gen.model.update(q, v)
    q0, manip, _ = gen.null_space_acceleration(0.5, q, v, np.ones(2), np.zeros(2))
    expected = np.zeros(7)
    expected[6] = -2.0 * (q[6] - 1.0)
    assert np.array_equal(q0, expected)
    assert manip == pytest.approx(abs(np.sin(q[6])), abs=1e-12)  # recorded all the same
    assert planner.run().status == "ok"
    monkeypatch.delitem(OBJECTIVES, "elbow_spring")
    with pytest.raises(ConfigError, match="unknown type 'elbow_spring'"):
        load_task_file(write(tmp_path, data))


def test_the_default_list_is_the_paper_pair_to_the_bit(tmp_path):
    """A task file naming the default pair plans exactly what one naming none plans."""
    default = Planner.from_task_file(load_task_file(write(tmp_path, paper_data())))
    assert [type(o) for o in default.generator.objectives] == [
        ManipulabilityAscent,
        PlatformDamping,
    ]
    listed = paper_data(objectives=[{"type": "manipulability"}, {"type": "platform_damping"}])
    named = Planner.from_task_file(load_task_file(write(tmp_path, listed)))
    a, b = default.run(), named.run()
    for field in ("q", "q_dot", "q_ddot", "error", "manipulability"):
        assert np.array_equal(getattr(a, field), getattr(b, field))


def test_the_sum_equals_eq20s_closed_form_bit_for_bit(paper_model, paper_platform, rng):
    """q0'' of the default objectives is ``alpha grad v - beta [q_p'; 0]`` as Eq. (20)
    writes it, to the last bit, at random states and switching values."""
    task = PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))
    for gamma in (1.0, 0.3):
        gen = VibrationReduction(paper_model, task, paper_platform, gamma=gamma)
        mask = np.zeros(7)
        mask[paper_platform.platform_indices] = 1.0
        for _ in range(20):
            q, v = rng.uniform(-2, 2, 7), rng.uniform(-1, 1, 7)
            e, de = rng.normal(size=2), rng.normal(size=2)
            paper_model.update(q, v)
            q0, manip, c = gen.null_space_acceleration(0.0, q, v, e, de)
            _, grad = gen.manipulability.gradient(paper_model.frame_jacobian(task.frame_id))
            alpha, beta = c / (c + 1.0), 1.0 / (gamma * (c + 1.0))
            assert np.array_equal(q0, alpha * grad - beta * (mask * v))


def test_weighted_sum_kernel_matches_numpy(rng):
    """``sum_i w_i (g_i + d_i q')`` against numpy, one to four objectives."""
    for n in (1, 2, 4):
        w, g, d, v = (
            rng.normal(size=n),
            rng.normal(size=(n, 9)),
            rng.normal(size=(n, 9)),
            rng.normal(size=9),
        )
        out = np.empty(9)
        objective_kernels.weighted_sum(w, g, d, v, out)
        assert np.allclose(out, (w[:, None] * (g + d * v)).sum(axis=0), rtol=1e-14, atol=1e-14)


def test_damping_gamma_defaults_to_the_generators(tmp_path):
    """platform_damping's gamma is generator.gamma unless the item sets its own."""
    own = paper_data(
        objectives=[{"type": "manipulability"}, {"type": "platform_damping", "gamma": 3.0}]
    )
    planner = Planner.from_task_file(load_task_file(write(tmp_path, own)))
    assert planner.generator.objectives[1].gamma == 3.0
    inherited = dataclasses.replace(planner)  # the generator is shared, not rebuilt
    assert inherited.generator.objectives[1].weight(0.0) == pytest.approx(1.0 / 3.0)
    plain = Planner.from_task_file(load_task_file(write(tmp_path, paper_data(gamma=0.5))))
    assert plain.generator.objectives[1].gamma == 0.5


def test_objectives_that_all_drop_out_are_a_keyed_error(tmp_path):
    """Only steering on a platform that does not steer leaves no objective: a ConfigError
    under generator.objectives, not an empty sum."""
    path = write(tmp_path, paper_data(objectives=[{"type": "steering"}]))
    with pytest.raises(ConfigError, match="all drop out") as err:
        Planner.from_task_file(load_task_file(path))
    assert err.value.key == "generator.objectives"
    with pytest.raises(ConfigError, match="at least 1 item") as err:
        load_task_file(write(tmp_path, paper_data(objectives=[])))
    assert err.value.key == "generator.objectives"
