"""Quintic Hermite interpolation of a sampled plan: values consistent with q, q', q''.

On a sample interval ``[t_k, t_k + dt]`` with ``tau = (t - t_k) / dt`` the quintic

    q(t) = sum_j  H0_j(tau) q_j + dt H1_j(tau) q'_j + dt^2 H2_j(tau) q''_j,  j = k, k+1

matches position, velocity and acceleration at both ends (C2 across samples), so the
actuated coordinates of the compliant model follow the plan's q, q', q'' exactly at the
samples and smoothly between them. The spline is the one ``mmplan export`` resamples
with (:func:`mmplan.export.resample.quintic_hermite`).
"""

from __future__ import annotations

import numpy as np

from ..export.resample import quintic_hermite


def hermite(
    times: np.ndarray, q: np.ndarray, q_dot: np.ndarray, q_ddot: np.ndarray, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, q', q'' at times ``t`` (T,) from samples at ``times`` (N,), arrays (N, n);
    returns three (T, n) arrays. Times outside the samples are clamped to them."""
    times = np.asarray(times, dtype=float)
    t = np.clip(np.asarray(t, dtype=float), times[0], times[-1])
    return quintic_hermite(times, q, q_dot, q_ddot, t)
