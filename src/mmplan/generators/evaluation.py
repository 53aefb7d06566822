"""What one generator evaluation returns (:class:`Evaluation`)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Evaluation(NamedTuple):
    """One generator evaluation at ``(t, q, q')``, with the quantities a run records."""

    q_ddot: np.ndarray  # (nv,)
    error: np.ndarray  # e, (m,)
    error_rate: np.ndarray  # e', (m,)
    manipulability: float  # v(q)
    constraint_residual: np.ndarray  # A q', (k,)
    switching: float  # c of Eq. (21) (Eq. (20) only; nan for Eq. (13))
    slack: float = 0.0  # ||s|| of the task rows relaxed by the joint bounds (0: exact)
    bounded: np.ndarray | None = None  # (nv,) bool: joint bounds active (None: none)


def closed_form(
    q_ddot: np.ndarray,
    error: np.ndarray,
    error_rate: np.ndarray,
    manipulability: float,
    residual: np.ndarray,
    switching: float,
) -> Evaluation:
    """``Evaluation(q_ddot, error, error_rate, manipulability, residual, switching)``
    (no slack, no bound active), built without the keyword handling of the named
    tuple's constructor: the compiled evaluation's return, once per evaluation."""
    fields = (q_ddot, error, error_rate, manipulability, residual, switching, 0.0, None)
    return _new(Evaluation, fields)


_new = tuple.__new__
