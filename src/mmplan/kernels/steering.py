"""Compiled rows of the steered bases and their steering objective, for the fused
evaluation (:func:`mmplan.kernels.generators.fused_evaluation`).

- :func:`car_like_rows`: ``A(q)`` and ``A' q'`` of :class:`mmplan.platforms.CarLike`
  (its ``compute_matrix`` and ``compute_drift``, the same operations in the same order);
- :func:`ackermann_rows`: the same of :class:`mmplan.platforms.ackermann.Ackermann`;
- :func:`steering_update`: ``g`` of :class:`mmplan.objectives.Steering` (its ``update``).

The Python methods rotate planar vectors with numpy's ``@``, which hands a 2 x 2 product
to BLAS (``dgemv``, whose kernels sum with fused multiply-adds in an order of their own)
and a 2-vector product to ``ddot``: here the same products go through ``np.dot``, which
numba hands to the same BLAS routines, so the rows keep their bits
(:func:`mmplan.platforms.platform.compiled_rows_match` checks this on the machine
before a compiled form is used). Every other step is the scalar arithmetic of the
methods.
"""

from __future__ import annotations

import math

import numpy as np

from .hypot import python_norm
from .lazy import kernel
from .linalg import copy_rows

#: ``constants`` of :func:`car_like_rows`: ``a, f_r, f_l, p, d, b`` (two each, the
#: platform-frame vectors of :class:`mmplan.platforms.CarLike`), then ``s``.
CAR_A, CAR_F_RIGHT, CAR_F_LEFT, CAR_PIVOT, CAR_OFFSET, CAR_AXLE = 0, 2, 4, 6, 8, 10
CAR_SIGN = 12


@kernel
def _vector(values: np.ndarray, start: int) -> np.ndarray:
    """``values[start:start + 2]`` as a new contiguous (2,) array (what BLAS is given)."""
    out = np.empty(2)
    out[0], out[1] = values[start], values[start + 1]
    return out


@kernel
def _rot2(angle: float) -> np.ndarray:
    """``Rz(angle)`` (2, 2) as :func:`mmplan.platforms.urdf_wheels.rot2` builds it."""
    c, s = math.cos(angle), math.sin(angle)
    R = np.empty((2, 2))
    R[0, 0], R[0, 1], R[1, 0], R[1, 1] = c, -s, s, c
    return R


@kernel
def _rotate_z(v: np.ndarray) -> np.ndarray:
    """``z x v`` for planar ``v``, (2,)."""
    out = np.empty(2)
    out[0], out[1] = -v[1], v[0]
    return out


@kernel
def car_like_rows(q, q_dot, x, y, theta, delta, constants, pfaffian, A, A_drift) -> None:
    """``A(q)`` (4, nv) and ``A'(q, q') q'`` (4,) of a car-like base (the rows of
    :mod:`mmplan.platforms.car_like`): the constant rows ``pfaffian`` with the x, y
    columns ``R a, R f_r, R f_l, R S b`` and the front row's theta column
    ``(p + S d) x S b``; ``x, y, theta, delta`` the coordinates' indices."""
    copy_rows(pfaffian, A)
    s = constants[CAR_SIGN]
    R = _rot2(q[theta])
    S = _rot2(s * q[delta])
    n = np.dot(S, _vector(constants, CAR_AXLE))
    Sd = np.dot(S, _vector(constants, CAR_OFFSET))
    p = _vector(constants, CAR_PIVOT)
    P0, P1 = p[0] + Sd[0], p[1] + Sd[1]
    Ra = np.dot(R, _vector(constants, CAR_A))
    Rf_right = np.dot(R, _vector(constants, CAR_F_RIGHT))
    Rf_left = np.dot(R, _vector(constants, CAR_F_LEFT))
    Rn = np.dot(R, n)
    A[0, x], A[0, y] = Ra[0], Ra[1]
    A[1, x], A[1, y] = Rf_right[0], Rf_right[1]
    A[2, x], A[2, y] = Rf_left[0], Rf_left[1]
    A[3, x], A[3, y] = Rn[0], Rn[1]
    A[3, theta] = P0 * n[1] - P1 * n[0]
    V = np.empty(2)
    V[0], V[1] = q_dot[x], q_dot[y]
    w, dd = q_dot[theta], q_dot[delta]
    psi = w + s * dd
    zn = _rotate_z(n)
    A_drift[0] = w * np.dot(_rotate_z(Ra), V)
    A_drift[1] = w * np.dot(_rotate_z(Rf_right), V)
    A_drift[2] = w * np.dot(_rotate_z(Rf_left), V)
    A_drift[3] = psi * np.dot(_rotate_z(Rn), V) + s * w * dd * (p[0] * zn[1] - p[1] * zn[0])


#: ``fdata`` of :func:`steering_update`: ``k_p``, the look-ahead squared [m^2], the
#: clip range ``lo, hi`` [rad], the point ``m`` (2), the forward direction ``f`` (2),
#: then per steering coordinate the six constants of
#: :meth:`mmplan.platforms.steering.SteeringGeometry.coefficients`.
STEER_GAIN, STEER_LOOKAHEAD_SQ, STEER_LO, STEER_HI, STEER_POINT, STEER_FORWARD = 0, 1, 2, 3, 4, 6
STEER_LINES = 8
#: ``idata``: the planar indices ``x, y, theta``, the count ``t`` of target rows and
#: their ``(axis, task row)`` pairs, then the count of steering coordinates and their
#: indices.
STEER_TARGETS = 3


@kernel
def _wrap(angle: float) -> float:
    """``angle`` in ``(-pi, pi]``."""
    return math.atan2(math.sin(angle), math.cos(angle))


@kernel
def angle_of(kappa, c1, d1, c2, d2, k, sign) -> float:
    """:func:`mmplan.platforms.steering.angle_of`: the steering angle [rad] of
    curvature ``kappa`` [1/m] for one steered line."""
    A, B, C = kappa * c1 - c2, kappa * d1 - d2, -kappa * k
    rho = python_norm((A, B))
    phase = math.atan2(B, A)
    spread = 0.0
    if rho > 0:
        ratio = C / rho
        clipped = ratio if ratio < 1.0 else 1.0
        clipped = clipped if clipped > -1.0 else -1.0
        spread = math.acos(clipped)
    first, second = _wrap(phase + spread), _wrap(phase - spread)
    psi = second if abs(second) < abs(first) else first
    if abs(psi) > math.pi / 2:  # the same line, the wheel turned round
        psi = _wrap(psi + math.pi)
    return psi * sign


@kernel
def steering_update(position, error, q, fdata, idata, out) -> None:
    """``g = k_p (delta* - delta)`` on the steering coordinates into ``out`` (nv,):
    ``delta*`` each line's :func:`angle_of` the curvature of the circle from ``m``
    along the heading through the target ``T = p - e`` (the task frame's origin
    ``position`` less the task error ``error`` on its x, y rows), clipped to
    ``[lo, hi]`` (:meth:`mmplan.objectives.Steering.update`)."""
    ix, iy, itheta, targets = idata[0], idata[1], idata[2], idata[STEER_TARGETS]
    tx, ty = position[0], position[1]
    for r in range(targets):
        axis, row = idata[STEER_TARGETS + 1 + 2 * r], idata[STEER_TARGETS + 2 + 2 * r]
        if axis == 0:
            tx -= error[row]
        else:
            ty -= error[row]
    theta = q[itheta]
    c, s = math.cos(theta), math.sin(theta)
    mx, my = fdata[STEER_POINT], fdata[STEER_POINT + 1]
    dx = tx - (q[ix] + c * mx - s * my)
    dy = ty - (q[iy] + s * mx + c * my)
    rx, ry = c * dx + s * dy, -s * dx + c * dy  # R^T (T - m_w)
    squared, floor = rx * rx + ry * ry, fdata[STEER_LOOKAHEAD_SQ]
    f0, f1 = fdata[STEER_FORWARD], fdata[STEER_FORWARD + 1]
    kappa = 2.0 * (f0 * ry - f1 * rx) / (floor if floor > squared else squared)
    lo, hi, k_p = fdata[STEER_LO], fdata[STEER_HI], fdata[STEER_GAIN]
    lines = STEER_TARGETS + 1 + 2 * targets
    for i in range(idata[lines]):
        j = idata[lines + 1 + i]
        base = STEER_LINES + 6 * i
        angle = angle_of(
            kappa,
            fdata[base],
            fdata[base + 1],
            fdata[base + 2],
            fdata[base + 3],
            fdata[base + 4],
            fdata[base + 5],
        )
        raised = angle if angle > lo else lo
        out[j] = k_p * ((raised if raised < hi else hi) - q[j])


#: ``constants`` of :func:`ackermann_rows`: ``a, f_r, f_l, F_l, F_r, b_l, b_r, h_l, h_r,
#: e_l, e_r`` (two each, the platform-frame vectors of
#: :class:`mmplan.platforms.ackermann.Ackermann`), then ``m`` (2) and ``s_l, s_r``.
ACK_A, ACK_F_REAR, ACK_F_FRONT, ACK_B, ACK_PIVOT, ACK_OFFSET, ACK_MIDPOINT = 0, 2, 6, 10, 14, 18, 22
ACK_SIGNS = 24


@kernel
def _ackermann_terms(s, deltas, b, h, m, a) -> tuple:
    """``(g, dg/d delta_l, dg/d delta_r, d^2g/(d delta_l d delta_r))`` of
    :meth:`mmplan.platforms.ackermann.Ackermann.ackermann`, its operations in order;
    ``b, h`` (2, 2), ``s, deltas`` (2,)."""
    P, Q, dP, dQ = np.empty(2), np.empty(2), np.empty(2), np.empty(2)
    for i in range(2):
        n = np.dot(_rot2(s[i] * deltas[i]), _vector(b[i], 0))
        hm0, hm1 = h[i, 0] - m[0], h[i, 1] - m[1]
        pn = _rotate_z(n)
        P[i] = hm0 * n[1] - hm1 * n[0]
        Q[i] = a[0] * n[1] - a[1] * n[0]
        dP[i] = s[i] * (hm0 * pn[1] - hm1 * pn[0])
        dQ[i] = s[i] * (a[0] * pn[1] - a[1] * pn[0])
    g = P[0] * Q[1] - P[1] * Q[0]
    grad_l = dP[0] * Q[1] - P[1] * dQ[0]
    grad_r = P[0] * dQ[1] - dP[1] * Q[0]
    return g, grad_l, grad_r, dP[0] * dQ[1] - dP[1] * dQ[0]


@kernel
def ackermann_rows(q, q_dot, x, y, theta, left, right, constants, pfaffian, A, A_drift) -> None:
    """``A(q)`` (7, nv) and ``A'(q, q') q'`` (7,) of an Ackermann-steered base (the
    rows of :mod:`mmplan.platforms.ackermann`: its ``compute_matrix`` and
    ``compute_drift``, the same operations in the same order); ``left, right`` the
    hinges' indices."""
    copy_rows(pfaffian, A)
    a = _vector(constants, ACK_A)
    b, h, e = np.empty((2, 2)), np.empty((2, 2)), np.empty((2, 2))
    for i in range(2):
        for c in range(2):
            b[i, c] = constants[ACK_B + 2 * i + c]
            h[i, c] = constants[ACK_PIVOT + 2 * i + c]
            e[i, c] = constants[ACK_OFFSET + 2 * i + c]
    m = _vector(constants, ACK_MIDPOINT)
    s = _vector(constants, ACK_SIGNS)
    hinges = np.empty(2, np.int64)
    hinges[0], hinges[1] = left, right
    deltas, rates = np.empty(2), np.empty(2)
    for i in range(2):
        deltas[i], rates[i] = q[hinges[i]], q_dot[hinges[i]]
    R = _rot2(q[theta])
    V = np.empty(2)
    V[0], V[1] = q_dot[x], q_dot[y]
    w = q_dot[theta]
    Ra = np.dot(R, a)
    A[0, x], A[0, y] = Ra[0], Ra[1]
    A_drift[0] = w * np.dot(_rotate_z(Ra), V)
    for i in range(2):
        Rf = np.dot(R, _vector(constants, ACK_F_REAR + 2 * i))
        A[1 + i, x], A[1 + i, y] = Rf[0], Rf[1]
        A_drift[1 + i] = w * np.dot(_rotate_z(Rf), V)
    for row in range(3, 6):  # front rolling left, right; front left lateral
        i = 0 if row != 4 else 1
        u = _vector(constants, ACK_F_FRONT + 2 * i) if row < 5 else _vector(b[0], 0)
        S = _rot2(s[i] * deltas[i])
        n = np.dot(S, u)
        Rn = np.dot(R, n)  # rot2(th) @ n of the rows and R @ n of the drift: one product
        Se = np.dot(S, _vector(e[i], 0))
        c0, c1 = h[i, 0] + Se[0], h[i, 1] + Se[1]
        A[row, x], A[row, y] = Rn[0], Rn[1]
        A[row, theta] = c0 * n[1] - c1 * n[0]
        A[row, hinges[i]] = s[i] * (e[i, 0] * u[1] - e[i, 1] * u[0])
        dd = s[i] * rates[i]
        pn = _rotate_z(n)
        turn = dd * w * (h[i, 0] * pn[1] - h[i, 1] * pn[0])
        A_drift[row] = (w + dd) * np.dot(_rotate_z(Rn), V) + turn
    g, grad_l, grad_r, mixed = _ackermann_terms(s, deltas, b, h, m, a)
    A[6, left], A[6, right] = grad_l, grad_r
    H = np.empty((2, 2))
    H[0, 0], H[0, 1], H[1, 0], H[1, 1] = -g, mixed, mixed, -g
    A_drift[6] = np.dot(np.dot(rates, H), rates)
