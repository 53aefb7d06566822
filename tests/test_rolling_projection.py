"""The rolling residual with limits binding: after an RK4 step that used the bounded solve
the velocity is corrected onto the null space of A(q) (``||A q'||`` at rounding, as without
limits), the correction is recorded per sample, and steps of the closed form are untouched."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from mmplan.integrators import ROLLING_TOLERANCE, RollingProjection, rk4_step
from mmplan.planner import Planner
from mmplan.result import summarize
from mmplan.step import Controller

from .conftest import CONFIGS

#: The Z1 on a differential drive: without limits its RK4 plan keeps ||A q'|| at 2e-13.
Z1 = yaml.safe_load((CONFIGS / "z1_position_eq20.yaml").read_text())

#: Ranges the Z1's plan runs into at once (bounds active in about 270 of 401 samples;
#: the task rows are relaxed): before the correction ||A q'|| reached 3.7e-10 m/s.
TIGHT = {
    "joints": {"joint2": {"lower": 1.1, "upper": 1.3}, "joint3": {"lower": -1.5, "upper": -1.3}}
}

WALL = {"name": "wall", "type": "box", "size": [0.1, 4.0, 2.0], "xyz": [1.5, 0.0, 1.0]}

ROLLING = 1e-10  # [m/s]


def z1_task(tmp_path, name, integrator="rk4", **sections):
    data = yaml.safe_load(yaml.safe_dump(Z1))
    data["name"] = name
    data["simulation"] = {"duration": 4.0, "dt": 0.01, "integrator": integrator}
    data.update(sections)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def tight(tmp_path_factory):
    """The Z1 plan with the tight ranges (collision limit off): planner and result."""
    path = z1_task(
        tmp_path_factory.mktemp("tight"), "tight", limits=TIGHT, collision={"enabled": False}
    )
    planner = Planner.from_yaml(path)
    return planner, planner.run()


def test_joint_bounds_keep_the_wheels_rolling(tight):
    """Joint bounds binding in most samples: ||A q'|| <= 1e-10 m/s at every sample, and
    summary.json counts the corrected steps."""
    _, result = tight
    assert result.status == "ok", result.message
    assert result.bounded.any(axis=1).sum() > 100
    assert result.constraint_residual.max() <= ROLLING
    entry = summarize(result)["rolling_projection"]
    assert entry["steps"] == np.count_nonzero(result.projection) > 0
    assert entry["correction_max"] == result.projection.max() > 0
    assert entry["first_s"] <= entry["last_s"]


def test_collision_rows_binding_keep_the_wheels_rolling(tmp_path):
    """The wall ahead of the differential drive (collision rows binding, task relaxed):
    ||A q'|| <= 1e-10 m/s at every sample (1.5e-6 before the correction)."""
    path = z1_task(
        tmp_path, "wall", reference={"type": "point", "position": [3.0, 0.0, 0.5]}, obstacles=[WALL]
    )
    result = Planner.from_yaml(path).run()
    assert result.status == "ok", result.message
    assert result.collision.binding.max() >= 1
    assert result.constraint_residual.max() <= ROLLING
    assert np.count_nonzero(result.projection) > 0


def test_the_correction_recorded_is_the_one_made(tight):
    """A corrected sample, replayed: the RK4 step from the sample before (same step
    constraints) ends at a velocity whose minimum-norm correction onto A's null space is
    the recorded ``||dq'||`` and gives the recorded ``q'``; a step whose sample used the
    bounded solve and that was not corrected left ``||A q'||`` within the tolerance."""
    planner, result = tight
    gen = planner.generator
    bounded_before = np.r_[False, result.bounded[:-1].any(axis=1)]
    kept = bounded_before & (result.projection == 0)
    assert result.constraint_residual[kept].max() <= 1.01 * ROLLING_TOLERANCE
    assert result.projection[0] == 0.0
    k = int(np.argmax(result.projection))
    t, q, v = result.t[k - 1], result.q[k - 1], result.q_dot[k - 1]
    step = gen.step_constraints(q, v, planner.dt)

    def acceleration(ts, qs, vs):
        return gen.acceleration(ts, qs, vs, step)

    q_next, v_raw = rk4_step(acceleration, t, q, v, planner.dt, gen.evaluate(t, q, v, step).q_ddot)
    A = planner.platform.compute_matrix(q_next)
    dv = A.T @ np.linalg.solve(A @ A.T, A @ v_raw)
    assert np.allclose(q_next, result.q[k], rtol=0, atol=1e-12)
    assert np.linalg.norm(dv) == pytest.approx(result.projection[k], rel=1e-3)
    assert np.allclose(v_raw - dv, result.q_dot[k], rtol=0, atol=1e-12)


def test_closed_form_steps_are_left_bit_for_bit():
    """RollingProjection: with no bounded solve since ``begin`` the velocity is returned
    itself (no arithmetic, nothing recorded); after one, ``A q' = 0`` to rounding with the
    minimum-norm correction (in the row space of A), recorded at its sample; a residual
    within the tolerance is left as it is."""
    rng = np.random.default_rng(3)
    A = rng.standard_normal((3, 8))
    count = [0]
    projection = RollingProjection(lambda q: A, lambda: count[0], samples=4)
    q, v = rng.standard_normal(8), rng.standard_normal(8)
    projection.begin()
    assert projection.end(q, v, 1) is v
    assert projection.steps == 0 and projection.last_correction == 0.0
    projection.begin()
    count[0] += 1
    w = projection.end(q, v, 2)
    assert np.abs(A @ w).max() < 1e-14
    dv = v - w
    y, *_ = np.linalg.lstsq(A.T, dv, rcond=None)
    assert np.allclose(A.T @ y, dv, rtol=0, atol=1e-14)  # minimum norm: dv = A^T y
    assert projection.steps == 1
    assert projection.corrections.tolist() == [0.0, 0.0, projection.last_correction, 0.0]
    assert projection.last_correction == pytest.approx(np.linalg.norm(dv), rel=1e-12)
    assert projection.residual_max == pytest.approx(np.linalg.norm(A @ v), rel=1e-12)
    projection.begin()
    count[0] += 1
    assert projection.end(q, w, 3) is w  # ||A w|| at rounding, below the tolerance
    assert projection.steps == 1 and projection.corrections[3] == 0.0


def test_no_correction_without_limits_or_when_sampled(tmp_path):
    """The paper's plan (no limits) has no correction and summary.json says so (null);
    ``sampled`` holds q'' as a robot's loop does and is never corrected."""
    paper = Planner.from_yaml(CONFIGS / "paper_eq20.yaml")
    assert RollingProjection.of(paper.generator) is None
    path = z1_task(tmp_path, "held", "sampled", limits=TIGHT, collision={"enabled": False})
    result = Planner.from_yaml(path).run()
    assert result.bounded.any() and not result.projection.any()
    assert summarize(result)["rolling_projection"]["steps"] == 0


def test_controller_rk4_loop_reproduces_the_run(tight):
    """Controller.advance (rk4) makes the same corrections as the run: a loop from the
    initial state gives its samples bit for bit, and the last step's correction is
    exposed."""
    planner, result = tight
    controller = Controller.from_planner(planner)
    planner.generator.solver.reset()  # the run started from a reset warm start too
    q, v = controller.initial_state()
    for k, t in enumerate(result.t[:-1]):
        q, v = controller.advance(t, q, v).state
        assert np.array_equal(q, result.q[k + 1]) and np.array_equal(v, result.q_dot[k + 1])
        assert controller.projection.last_correction == result.projection[k + 1]
