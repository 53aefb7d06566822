"""Quintic Hermite interpolation of a sampled plan: values consistent with q, q', q''.

On a sample interval ``[t_k, t_k + dt]`` with ``tau = (t - t_k) / dt`` the quintic

    q(t) = sum_j  H0_j(tau) q_j + dt H1_j(tau) q'_j + dt^2 H2_j(tau) q''_j,  j = k, k+1

matches position, velocity and acceleration at both ends (C2 across samples), so the
actuated coordinates of the compliant model follow the plan's q, q', q'' exactly at the
samples and smoothly between them.
"""

from __future__ import annotations

import numpy as np


def _basis(tau: np.ndarray, order: int) -> tuple[np.ndarray, ...]:
    """The six quintic Hermite basis functions (or their ``order``-th tau derivative)
    for ``(p0, v0, a0, p1, v1, a1)``, each of tau's shape."""
    coefficients = np.array(
        [  # rows: basis; columns: tau^0 .. tau^5
            [1, 0, 0, -10, 15, -6],
            [0, 1, 0, -6, 8, -3],
            [0, 0, 0.5, -1.5, 1.5, -0.5],
            [0, 0, 0, 10, -15, 6],
            [0, 0, 0, -4, 7, -3],
            [0, 0, 0, 0.5, -1, 0.5],
        ]
    )
    for _ in range(order):
        coefficients = coefficients[:, 1:] * np.arange(1, coefficients.shape[1])
    powers = np.stack([tau**j for j in range(coefficients.shape[1])], axis=-1)
    return tuple(powers @ row for row in coefficients)


def hermite(
    times: np.ndarray, q: np.ndarray, q_dot: np.ndarray, q_ddot: np.ndarray, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, q', q'' at times ``t`` (T,) from samples at uniform ``times`` (N,), arrays
    (N, n); returns three (T, n) arrays. Times past the last sample are clamped to it."""
    times = np.asarray(times, dtype=float)
    t = np.clip(np.asarray(t, dtype=float), times[0], times[-1])
    if len(times) < 2:
        shape = (len(t), q.shape[1])
        return np.broadcast_to(q[0], shape).copy(), np.zeros(shape), np.zeros(shape)
    dt = float(times[1] - times[0])
    k = np.minimum(((t - times[0]) / dt).astype(int), len(times) - 2)
    tau = ((t - times[k]) / dt)[:, None]
    ends = (
        q[k],
        dt * q_dot[k],
        dt**2 * q_ddot[k],
        q[k + 1],
        dt * q_dot[k + 1],
        dt**2 * q_ddot[k + 1],
    )
    out = []
    for order in range(3):
        basis = _basis(tau, order)
        out.append(sum(b * e for b, e in zip(basis, ends, strict=True)) / dt**order)
    return out[0], out[1], out[2]
