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


#: ``tuple.__new__``: ``new_tuple(Evaluation, fields)`` builds an evaluation from all eight
#: fields without the keyword handling of the named tuple's constructor (a third of its
#: time), for the compiled evaluation's once-per-call return.
new_tuple = tuple.__new__
