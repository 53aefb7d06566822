"""Compiled vector arithmetic of :mod:`mmplan.integrators`: the RK4 stages and update,
the sampled-data hold and the divergence check. Each equals the numpy expression in its
docstring exactly (elementwise, no sums reordered).
"""

from __future__ import annotations

import math

import numpy as np

from .lazy import kernel


# ------------------------------------------------------------------ integrator arithmetic
@kernel
def euler_pair(q, u, v, a, h: float, q_out, v_out) -> None:
    """``q_out = q + h u``, ``v_out = v + h a``: an RK4 stage state (``u`` the previous
    stage's velocity). Outputs are passed in (cheaper than returning a tuple)."""
    for i in range(q.size):
        q_out[i] = q[i] + h * u[i]
        v_out[i] = v[i] + h * a[i]


@kernel
def rk4_combine(q, v, v2, v3, v4, a1, a2, a3, a4, dt: float, q_out, v_out) -> None:
    """``q_out = q + dt/6 (v + v4 + 2 (v2 + v3))``, ``v_out = v + dt/6 (a1 + a4 +
    2 (a2 + a3))``: the RK4 update from the four stage slopes."""
    sixth = dt / 6.0
    for i in range(q.size):
        q_out[i] = q[i] + sixth * (v[i] + v4[i] + 2.0 * (v2[i] + v3[i]))
        v_out[i] = v[i] + sixth * (a1[i] + a4[i] + 2.0 * (a2[i] + a3[i]))


@kernel
def hold(q, v, a, dt: float, q_out, v_out) -> None:
    """``q_out = q + dt v + dt^2/2 a``, ``v_out = v + dt a``: ``a`` held over ``dt``."""
    half_dt_sq = 0.5 * dt * dt
    for i in range(q.size):
        q_out[i] = q[i] + dt * v[i] + half_dt_sq * a[i]
        v_out[i] = v[i] + dt * a[i]


@kernel
def state_within(q: np.ndarray, v: np.ndarray, max_speed: float) -> bool:
    """True if every ``q_i, v_i`` is finite and every ``|v_i| <= max_speed``."""
    for i in range(q.size):
        if not math.isfinite(q[i]):
            return False
    for i in range(v.size):
        if not abs(v[i]) <= max_speed:  # also False for NaN
            return False
    return True
