"""The paper's example (METHOD.md): Eq. (20) stops the platform and tracks, Eq. (13) does not."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan.config import load_task_file
from mmplan.planner import Planner
from mmplan.result import summarize

from .conftest import CONFIGS


@pytest.fixture(scope="session")
def paper_runs():
    """Both paper configurations, RK4 at dt = 0.01, gamma = 1.0, 30 s."""
    runs = {}
    for name in ("eq13", "eq20"):
        loaded = load_task_file(CONFIGS / f"paper_{name}.yaml")
        assert loaded.config.simulation.integrator == "rk4"
        assert loaded.config.simulation.dt == 0.01
        runs[name] = Planner.from_task_file(loaded).run()
    return runs


def window(result, start, end=np.inf):
    return (result.t >= start - 1e-9) & (result.t <= end + 1e-9)


def test_eq20_stops_the_platform(paper_runs):
    """Eq. (20): wheel-speed norm below 0.1 rad/s for t >= 12 s."""
    r = paper_runs["eq20"]
    assert r.status == "ok" and r.t[-1] == pytest.approx(30.0)
    assert r.wheel_speed_norm[window(r, 12)].max() < 0.1


def test_eq20_tracks_the_circle(paper_runs):
    """Eq. (20): ||e|| below 1e-4 m for t >= 15 s."""
    r = paper_runs["eq20"]
    assert r.error_norm[window(r, 15)].max() < 1e-4


def test_eq20_keeps_the_arm_dexterous(paper_runs):
    """Eq. (20): manipulability >= 0.75 for t >= 12 s."""
    r = paper_runs["eq20"]
    assert r.manipulability[window(r, 12)].min() >= 0.75


def test_eq20_wheels_roll(paper_runs):
    """Eq. (20): ||A q'|| < 1e-4 m/s over the run and < 1e-9 for t >= 12 s."""
    r = paper_runs["eq20"]
    assert r.constraint_residual.max() < 1e-4
    assert r.constraint_residual[window(r, 12)].max() < 1e-9


def test_stage_one_reaches_the_circle_in_about_ten_seconds(paper_runs):
    """Stage 1: the error decays from about 5.1 m to below 1e-2 m by 10 s (both generators)."""
    for r in paper_runs.values():
        assert r.error_norm[0] == pytest.approx(5.135, abs=1e-3)
        assert r.error_norm[window(r, 10, 10)][0] < 1e-2


def test_eq13_keeps_the_platform_moving(paper_runs):
    """Eq. (13): mean wheel-speed norm over [12 s, 20 s] above 5 rad/s."""
    r = paper_runs["eq13"]
    if r.status == "diverged":
        assert r.diverged_at is not None and r.diverged_at > 20
    assert r.wheel_speed_norm[window(r, 12, 20)].mean() > 5


def test_eq13_tracks_far_worse(paper_runs):
    """Eq. (13): max ||e|| over [12 s, 20 s] at least 100 times Eq. (20)'s."""
    e13 = paper_runs["eq13"].error_norm[window(paper_runs["eq13"], 12, 20)].max()
    e20 = paper_runs["eq20"].error_norm[window(paper_runs["eq20"], 12, 20)].max()
    assert e13 >= 100 * e20


def test_eq13_result_is_finite_up_to_its_end(paper_runs):
    """Eq. (13): whatever its status, every recorded sample is finite."""
    r = paper_runs["eq13"]
    names, table = r.columns()
    assert np.all(np.isfinite(table))
    if r.status != "ok":
        assert r.diverged_at is not None and r.t[-1] <= r.diverged_at


def test_eq20_manipulability_swings_less(paper_runs):
    """Manipulability in stage 2 stays high with small changes for Eq. (20), swings for (13)."""
    m20 = paper_runs["eq20"].manipulability[window(paper_runs["eq20"], 12)]
    m13 = paper_runs["eq13"].manipulability[window(paper_runs["eq13"], 12)]
    assert np.ptp(m20) < 0.25
    assert np.ptp(m13) > 0.5


def test_summary_metrics(paper_runs):
    """summary.json metrics of Eq. (20): tracking stage, stopped platform, finite values."""
    s = summarize(paper_runs["eq20"])
    assert s["status"] == "ok" and s["steps"] == 3000
    assert 9.0 < s["tracking_start_s"] < 12.0
    assert s["tracking_error_max"] < 1e-3
    assert s["platform_stopped_at_s"] < 12.0
    assert s["manipulability_min"] > 0 and s["manipulability_max"] <= 1.0 + 1e-12
    assert s["constraint_residual_max"] < 1e-4
    assert s["us_per_step"] > 0 and s["real_time_factor"] > 0
    s13 = summarize(paper_runs["eq13"])
    # Eq. (13)'s uncontrolled self-motion keeps ||e|| above 1 mm far longer (if ever below).
    assert s13["tracking_start_s"] is None or s13["tracking_start_s"] > 20.0


def test_error_after_first_reach_shows_eq13_leaving_the_circle(paper_runs):
    """Eq. (13) reaches 1 mm early and leaves it (max ||e|| afterwards > 0.1 m); Eq. (20)
    reaches it and stays near it (max afterwards below 2 mm)."""
    s13, s20 = summarize(paper_runs["eq13"]), summarize(paper_runs["eq20"])
    assert s13["tracking_first_reached_s"] < 12.0
    assert s13["tracking_error_max_after_first_reach"] > 0.1
    assert s20["tracking_first_reached_s"] <= s20["tracking_start_s"]
    assert s20["tracking_error_max_after_first_reach"] < 2e-3
