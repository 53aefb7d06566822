"""The state a run starts from: ``(q0, q_dot0)`` of a task file's ``initial_state``."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .exceptions import at_key
from .model import RobotModel


def initial_state(
    model: RobotModel, q: Mapping[str, float], q_dot: Mapping[str, float]
) -> tuple[np.ndarray, np.ndarray]:
    """``q0``, ``q_dot0``, shape (nv,) each [rad, m; rad/s, m/s]: the named coordinates
    set, the others 0; an unknown name is an error under
    ``initial_state.<q|q_dot>.<name>``."""
    q0, q_dot0 = np.zeros(model.nv), np.zeros(model.nv)
    for field, values, target in (("q", q, q0), ("q_dot", q_dot, q_dot0)):
        for name, value in values.items():
            with at_key(f"initial_state.{field}.{name}"):
                target[model.index(name)] = value
    return q0, q_dot0
