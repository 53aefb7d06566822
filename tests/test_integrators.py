"""Integration modes and divergence handling: samples every dt, stop and keep on blow-up."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from mmplan.config import load_task_file
from mmplan.integrators import Diverged, integrate, sample_times
from mmplan.planner import Planner

from .conftest import CONFIGS


def oscillator(t, q, v):
    """q'' = -q: exact solution q = cos t from (1, 0)."""
    return -q


def run_oscillator(method, duration=2.0, dt=0.01, **kw):
    evaluate = lambda t, q, v: SimpleNamespace(q_ddot=oscillator(t, q, v))  # noqa: E731
    return list(
        integrate(
            evaluate, oscillator, np.array([1.0]), np.array([0.0]), duration, dt, method, **kw
        )
    )


def test_sample_times():
    """Samples are 0, dt, ..., duration, also when duration/dt is not an exact float."""
    assert len(sample_times(30.0, 0.01)) == 3001
    assert sample_times(0.3, 0.1)[-1] == pytest.approx(0.3)


@pytest.mark.parametrize("method,tol", [("rk4", 1e-9), ("adaptive", 1e-7), ("sampled", 2e-2)])
def test_modes_sample_every_dt_and_converge(method, tol):
    """Every mode returns one sample per dt and follows q = cos t (RK4 to 4th order,
    sampled-data to first order)."""
    samples = run_oscillator(method)
    t = np.array([s[0] for s in samples])
    q = np.array([s[1][0] for s in samples])
    assert np.allclose(t, np.arange(201) * 0.01)
    assert np.max(np.abs(q - np.cos(t))) < tol


def test_divergence_is_detected():
    """q'' = q grows past max_speed: Diverged names the first time over the bound."""
    grow = lambda t, q, v: q * 100  # noqa: E731
    evaluate = lambda t, q, v: SimpleNamespace(q_ddot=grow(t, q, v))  # noqa: E731
    times = []
    with pytest.raises(Diverged, match="exceeds max_speed") as info:
        for t, *_ in integrate(
            evaluate, grow, np.ones(1), np.zeros(1), 5.0, 0.01, "rk4", max_speed=50.0
        ):
            times.append(t)
    assert info.value.t == pytest.approx(times[-1] + 0.01)


@pytest.fixture(scope="module")
def short_paper(tmp_path_factory):
    loaded = load_task_file(CONFIGS / "paper_eq20.yaml")
    return loaded


def planner_with(loaded, **simulation):
    cfg = loaded.config.model_copy(
        update={"simulation": loaded.config.simulation.model_copy(update=simulation)}
    )
    return Planner.from_task_file(type(loaded)(cfg, loaded.path))


def test_integrators_agree_on_the_paper_example(short_paper):
    """Over 3 s of Eq. (20), adaptive (rtol 1e-8) matches RK4 at dt = 1 ms to 1e-4, and
    RK4 / sampled-data at dt = 10 ms stay within their discretisation error of it."""
    fine = planner_with(short_paper, duration=3.0, dt=0.001).run()
    runs = {
        m: planner_with(short_paper, duration=3.0, integrator=m).run()
        for m in ("rk4", "adaptive", "sampled")
    }
    reference = fine.q[::10]
    for r in runs.values():
        assert r.status == "ok" and len(r.t) == 301
    assert np.max(np.abs(runs["adaptive"].q - reference)) < 1e-4
    assert np.max(np.abs(runs["rk4"].q - reference)) < 0.1
    # Sampled-data is first order: compare where it matters, the end-effector error.
    assert np.max(np.abs(runs["sampled"].error_norm - fine.error_norm[::10])) < 0.05


def test_sampled_mode_tracks_the_paper_task(short_paper):
    """Sampled-data (100 Hz, acceleration held) Eq. (20) also stops the platform and tracks,
    to the hold's O(dt) accuracy, about ||d^(3)|| dt / (2 Ll) = 2 mm."""
    r = planner_with(short_paper, integrator="sampled").run()
    late = r.t >= 15
    assert r.error_norm[late].max() < 3e-3
    assert r.wheel_speed_norm[late].max() < 0.1


def test_diverging_run_keeps_what_it_computed(short_paper):
    """A run past max_speed stops with status diverged, its time, and finite samples."""
    r = planner_with(short_paper, max_speed=5.0, duration=10.0).run()
    assert r.status == "diverged"
    assert 0 < r.diverged_at <= 10.0
    assert r.t[-1] == pytest.approx(r.diverged_at - 0.01)
    assert np.all(np.isfinite(r.columns()[1]))
    assert "max_speed" in r.message


def test_non_finite_acceleration_stops_the_run(short_paper, monkeypatch):
    """A generator that returns NaN at t >= 1 s yields status diverged at 1 s, no NaN kept."""
    planner = planner_with(short_paper, duration=3.0)
    original = planner.generator.evaluate

    def poisoned(t, q, v):
        ev = original(t, q, v)
        return ev._replace(q_ddot=ev.q_ddot * np.nan) if t >= 1.0 - 1e-9 else ev

    monkeypatch.setattr(planner.generator, "evaluate", poisoned)
    r = planner.run()
    assert r.status == "diverged" and r.diverged_at == pytest.approx(1.0)
    assert len(r.t) == 100 and np.all(np.isfinite(r.columns()[1]))
