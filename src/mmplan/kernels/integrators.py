"""Compiled vector arithmetic of :mod:`mmplan.integrators`: the RK4 stages and update
(in one preallocated block of stage rows), the sampled-data hold and the divergence and
finiteness checks. Each equals the numpy expression in its
docstring exactly (elementwise, no sums reordered). Each allocates nothing and is called
from Python per step: compiled without numba's runtime (:func:`~mmplan.kernels.lazy.entry_kernel`).
"""

from __future__ import annotations

import math

import numpy as np

from .lazy import entry_kernel


# ------------------------------------------------------------------ integrator arithmetic
@entry_kernel
def rk4_stage(q, v, a, h: float, s: int, work) -> None:
    """RK4 stage state ``s + 2`` (``s = 0, 1, 2``) into the rows of ``work`` (9, n)::

        work[2s]   = q + h u      (u = v for s = 0, else work[2s - 1]: the stage's velocity)
        work[2s+1] = v + h a
        work[6+s]  = a            (kept for :func:`rk4_finish`)

    (rows 0-5: ``q2, v2, q3, v3, q4, v4``; rows 6-8:
    ``a1, a2, a3``)."""
    row = 2 * s
    if s == 0:
        for i in range(q.size):
            work[0, i] = q[i] + h * v[i]
            work[1, i] = v[i] + h * a[i]
            work[6, i] = a[i]
    else:
        for i in range(q.size):
            work[row, i] = q[i] + h * work[row - 1, i]
            work[row + 1, i] = v[i] + h * a[i]
            work[6 + s, i] = a[i]


@entry_kernel
def rk4_finish(q, v, a4, dt: float, work, out, max_speed: float) -> bool:
    """The RK4 update from the stages in ``work`` (rows as :func:`rk4_stage` fills them)
    and ``a4``, into ``out`` (2, n)::

        out[0] = q(t+dt)  = q + dt/6 (v + v4 + 2 (v2 + v3))
        out[1] = q'(t+dt) = v + dt/6 (a1 + a4 + 2 (a2 + a3))

    returns :func:`state_within` of the new state (finite, every ``|q'_i| <=
    max_speed``)."""
    sixth = dt / 6.0
    within = True
    for i in range(q.size):
        q_next = q[i] + sixth * (v[i] + work[5, i] + 2.0 * (work[1, i] + work[3, i]))
        v_next = v[i] + sixth * (work[6, i] + a4[i] + 2.0 * (work[7, i] + work[8, i]))
        out[0, i] = q_next
        out[1, i] = v_next
        if not (math.isfinite(q_next) and abs(v_next) <= max_speed):  # False for NaN
            within = False
    return within


@entry_kernel
def all_finite(q: np.ndarray, v: np.ndarray) -> bool:
    """True if every ``q_i`` and ``v_i`` is finite."""
    for i in range(q.size):
        if not math.isfinite(q[i]):
            return False
    for i in range(v.size):
        if not math.isfinite(v[i]):
            return False
    return True


@entry_kernel
def hold(q, v, a, dt: float, q_out, v_out) -> None:
    """``q_out = q + dt v + dt^2/2 a``, ``v_out = v + dt a``: ``a`` held over ``dt``."""
    half_dt_sq = 0.5 * dt * dt
    for i in range(q.size):
        q_out[i] = q[i] + dt * v[i] + half_dt_sq * a[i]
        v_out[i] = v[i] + dt * a[i]


@entry_kernel
def state_within(q: np.ndarray, v: np.ndarray, max_speed: float) -> bool:
    """True if every ``q_i, v_i`` is finite and every ``|v_i| <= max_speed``."""
    for i in range(q.size):
        if not math.isfinite(q[i]):
            return False
    for i in range(v.size):
        if not abs(v[i]) <= max_speed:  # also False for NaN
            return False
    return True
