"""The joint limits' viability bounds on ``q''`` (METHOD.md, "Joint bounds"; A. Del Prete,
IEEE RA-L 3(1), 2018), elementwise: the box of one step and the check of a closed form
against it without building the box. A leaf of the kernels (the bounded solve's
:mod:`.limits` and the compiled evaluation's :mod:`.generators` both read it).
"""

from __future__ import annotations

import math

from .lazy import entry_kernel, kernel


@kernel
def _upper_bound(q, v, dt, q_max, v_max, a_max):
    """The upper bound of one coordinate (scalars; :mod:`mmplan.limits.joint_limits`)."""
    ub = min(a_max, (v_max - v) / dt)
    if math.isfinite(q_max):
        gap = q_max - q
        ub = min(ub, 2.0 * (gap - dt * v) / (dt * dt))
        disc = a_max * (a_max * dt * dt - 4.0 * dt * v + 8.0 * gap)
        if disc >= 0.0:
            ub = min(ub, (-(2.0 * v + a_max * dt) + math.sqrt(disc)) / (2.0 * dt))
        else:  # cannot stop before q_max any more: brake as hard as allowed
            ub = min(ub, -a_max)
    return ub


@kernel
def _box(qi, vi, dt, lower, upper, velocity, acceleration):
    """``(lb, ub)`` of one coordinate (:func:`viability_bounds`)."""
    u = _upper_bound(qi, vi, dt, upper, velocity, acceleration)
    lo = -_upper_bound(-qi, -vi, dt, -lower, velocity, acceleration)
    if lo > u:  # move away from the nearer limit
        if upper - qi < qi - lower:
            lo = u
        else:
            u = lo
    return lo, u


@kernel
def viability_bounds(q, q_dot, dt, lower, upper, velocity, acceleration, lb, ub):
    """Del Prete's viability bounds of a step ``dt`` from ``(q, q')`` (METHOD.md, "Beyond
    the paper"; :meth:`mmplan.limits.JointLimits.constraints`): writes ``lb, ub``
    (nv,); where ``lb > ub`` both take the bound that moves away from the nearer limit."""
    for i in range(q.size):
        lb[i], ub[i] = _box(q[i], q_dot[i], dt, lower[i], upper[i], velocity[i], acceleration[i])


@entry_kernel
def viability_admits(q, q_dot, dt, table, x):
    """True when ``lb <= x <= ub`` for the bounds :func:`viability_box` would write
    (the same arithmetic, nothing stored): the check of a closed form ``x`` (nv,)
    against the joint limits without building their box."""
    for i in range(q.size):
        lo, u = _box(q[i], q_dot[i], dt, table[0, i], table[1, i], table[2, i], table[3, i])
        if not (lo <= x[i] <= u):
            return False
    return True


@entry_kernel
def viability_box(q, q_dot, dt, table, lb, ub):
    """:func:`viability_bounds` with the limits as one array ``table`` (4, nv) (rows
    lower, upper, velocity, acceleration): one call with few arguments for
    :meth:`mmplan.limits.JointLimits.constraints`."""
    viability_bounds(q, q_dot, dt, table[0], table[1], table[2], table[3], lb, ub)
