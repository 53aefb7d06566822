"""Circle reference and position task: d, d', d'' by finite differences; task error terms."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan.exceptions import MmplanError
from mmplan.references import Circle
from mmplan.tasks import PositionTask


def test_papers_circle():
    """d(t) = (4 + 0.4 cos t, 3 + 0.4 sin t)."""
    circle = Circle([4.0, 3.0], 0.4)
    for t in (0.0, 1.3, 27.0):
        assert np.allclose(circle.sample(t).value, [4 + 0.4 * np.cos(t), 3 + 0.4 * np.sin(t)])


@pytest.mark.parametrize("axes", [None, [[1, 0, 1], [0, 1, 0]], [[0, 0, 1], [1, 1, 0]]])
def test_derivatives_match_finite_differences(axes):
    """d' and d'' equal central differences of d and d' (circles in any plane)."""
    center = [4.0, 3.0] if axes is None else [1.0, 0.5, 0.8]
    circle = Circle(center, 0.3, angular_rate=-1.7, phase=0.4, axes=axes)
    h = 1e-6
    for t in (0.0, 0.9, 12.0):
        s = circle.sample(t)
        plus, minus = circle.sample(t + h), circle.sample(t - h)
        assert np.allclose(s.velocity, (plus.value - minus.value) / (2 * h), atol=1e-8)
        assert np.allclose(s.acceleration, (plus.velocity - minus.velocity) / (2 * h), atol=1e-8)
        assert np.linalg.norm(s.value - circle.center) == pytest.approx(0.3)


def test_bad_circles():
    """Parallel axes, wrong axis sizes and 1-D centres are rejected."""
    with pytest.raises(MmplanError, match="parallel"):
        Circle([0, 0, 0], 1.0, axes=[[1, 0, 0], [2, 0, 0]])
    with pytest.raises(MmplanError, match="expected shape"):
        Circle([0, 0, 0], 1.0, axes=[[1, 0], [0, 1]])
    with pytest.raises(MmplanError, match="circle needs 2 or more"):
        Circle([0.0], 1.0)


def test_position_task_terms(paper_model, rng):
    """e'' = J q'' + drift: the task's drift equals d/dt of e' along a trajectory with q''."""
    task = PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))
    h = 1e-6
    for _ in range(5):
        q, v, a = rng.normal(size=7), rng.normal(size=7), rng.normal(size=7)
        t = rng.uniform(0, 10)
        paper_model.update(q, v)
        ts = task.compute(paper_model, v, t)

        def error_rate(s, q=q, v=v, a=a, t=t):
            qs, vs = q + s * v + 0.5 * s * s * a, v + s * a
            paper_model.update(qs, vs)
            return task.compute(paper_model, vs, t + s).error_rate

        fd = (error_rate(h) - error_rate(-h)) / (2 * h)
        assert np.allclose(ts.jacobian @ a + ts.drift, fd, atol=1e-6)


def test_position_task_components():
    """Unknown or repeated components are rejected."""
    from mmplan.model import RobotModel

    from .conftest import PAPER_URDF

    model = RobotModel(PAPER_URDF)
    with pytest.raises(MmplanError, match="distinct names"):
        PositionTask(model, "ee", Circle([0, 0], 1), ("x", "x"))
    with pytest.raises(MmplanError, match="distinct names"):
        PositionTask(model, "ee", Circle([0, 0], 1), ("x", "w"))
