"""Dynamic execution of a plan on the compliant model (the integration scheme).

The actuated coordinates ``q_a`` follow the plan (quintic Hermite between its samples,
:mod:`.hermite`); the compliant ones obey

    M_cc(q) q_c'' = -(M_ca(q) q_a'' + h_c(q, q')) + G(q_c)^T f(q_c, q_c', t)
                    - K_j q_c - C_j q_c'

(``M_ca q_a'' + h_c`` by one RNEA with the compliant accelerations set to 0, ``M_cc``
by CRBA, ``f`` the contact forces of :mod:`.compliant`, ``K_j``, ``C_j`` the diagonal
torsional springs of a compliant arm mount, zero for the chassis coordinates).
Scheme: the linearly implicit midpoint rule with step ``h`` (``vibration.dt``, default
1 ms): at ``t_n + h/2`` the dynamics are evaluated once at the predicted midpoint
``(q_n + h/2 v_n, v_n + h/2 a_{n-1/2})`` and the contact springs' stiffness
``K = G^T diag(k) G`` and damping ``D = G^T diag(c) G`` (plus ``K_j``, ``C_j``) are
taken implicitly,

    (M_cc + h/2 D + h^2/4 K) a = Q - (M_ca q_a'' + h_c) + h/2 D a_{n-1/2},
    v_{n+1} = v_n + h a,   q_{n+1} = q_n + h (v_n + h/2 a),

which is the implicit midpoint rule exactly for a linear spring-damper system (energy-
conserving without damping, A-stable) and second order otherwise. One RNEA and one CRBA
per step; at 1 ms the chassis modes (5-15 Hz, ``omega h < 0.1``) have phase errors below
``(omega h)^2 / 12 < 1e-3``.

Excitations (``vibration.floor.enabled``, ``vibration.inertial``): (a) the floor height
``r_i`` under contact ``i`` read at its rolled distance (``r phi`` for a wheel, the path
length of its contact point for a caster), relative to the height at the start, so a
contact at rest is not excited; (b) the plan's ``q_a'`` and ``q_a''`` in the RNEA (off:
the arm only sets the configuration, the loads are gravity's).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..interrupts import run_interruptibly
from .compliant import CompliantModel
from .floor import FloorProfile
from .hermite import hermite

STATUS_OK = "ok"
STATUS_DIVERGED = "diverged"
#: Compliant displacement beyond which a run counts as diverged: heave [m], angles [rad].
DIVERGENCE_BOUND = 0.5


@dataclass(frozen=True)
class Plan:
    """The rigid plan's samples: ``times`` (N,) [s] at a uniform step, ``q``, ``q_dot``,
    ``q_ddot`` (N, n_a), and the platform's ``x``, ``y``, ``theta`` indices."""

    times: np.ndarray
    q: np.ndarray
    q_dot: np.ndarray
    q_ddot: np.ndarray
    x_index: int
    y_index: int
    theta_index: int


@dataclass
class DynamicRun:
    """A dynamic execution, samples at ``t = 0, h, 2h ...`` (``N`` of them).

    Attributes:
        t: (N,) [s]; q_c, v_c: (N, n_c) compliant coordinates [m, rad] and rates.
        forces: (N, C) contact forces [N]; floor: (N, C) floor height under each
            contact relative to the start [m] (at the sample times).
        ee_rigid, ee_compliant: (N, 3) end-effector positions [m] of the rigid plan and
            of the compliant model; deviation: (N, 3) their difference less the start's
            static sag (``ee_offset``, (3,)).
        q_c_start: (n_c,) static equilibrium at the start.
        status: ``ok`` or ``diverged`` (with ``message`` and ``diverged_at`` [s]).
        wall_s: Wall time of the integration and the end-effector positions [s].
    """

    t: np.ndarray
    q_c: np.ndarray
    v_c: np.ndarray
    forces: np.ndarray
    floor: np.ndarray
    ee_rigid: np.ndarray
    ee_compliant: np.ndarray
    deviation: np.ndarray
    ee_offset: np.ndarray
    q_c_start: np.ndarray
    dt: float
    status: str = STATUS_OK
    message: str = ""
    diverged_at: float | None = None
    wall_s: float = 0.0


def contact_distances(
    model: CompliantModel, plan: Plan, t: np.ndarray, q_a: np.ndarray, v_a: np.ndarray, h: float
) -> tuple[np.ndarray, np.ndarray]:
    """Rolled distance ``s_i`` [m] and its rate [m/s] of each contact at times ``t``
    (T,), from the actuated states there: ``r phi`` for a wheel, the cumulative path
    length of the contact point for a caster (``h`` the spacing of ``t``). (T, C) each."""
    C = len(model.contacts)
    s = np.zeros((len(t), C))
    rate = np.zeros((len(t), C))
    theta = q_a[:, plan.theta_index]
    for i, contact in enumerate(model.contacts):
        if contact.wheel >= 0:
            s[:, i] = contact.radius * q_a[:, contact.wheel]
            rate[:, i] = contact.radius * v_a[:, contact.wheel]
        else:
            px, py = contact.point[0], contact.point[1]
            w = v_a[:, plan.theta_index]
            vx = v_a[:, plan.x_index] - w * (np.sin(theta) * px + np.cos(theta) * py)
            vy = v_a[:, plan.y_index] + w * (np.cos(theta) * px - np.sin(theta) * py)
            speed = np.hypot(vx, vy)
            rate[:, i] = speed
            s[:, i] = np.cumsum(speed) * h - 0.5 * speed * h
    return s, rate


def simulate(
    model: CompliantModel,
    plan: Plan,
    ee_frame: str,
    dt: float = 1e-3,
    profiles: list[FloorProfile] | None = None,
    inertial: bool = True,
    q_c0: np.ndarray | None = None,
    v_c0: np.ndarray | None = None,
) -> DynamicRun:
    """Execute ``plan`` on ``model`` with step ``dt`` [s] (see the module docstring).

    ``profiles``: one floor profile per contact (None: a flat floor). ``q_c0``,
    ``v_c0``: initial compliant state (default: the static equilibrium at the start,
    at rest). A non-finite state or a displacement beyond :data:`DIVERGENCE_BOUND`
    stops the run with status ``diverged``; the samples up to then are kept."""
    started = time.perf_counter()
    h = float(dt)
    end = float(plan.times[-1])
    steps = int(math.floor(end / h + 1e-9))
    nodes = np.arange(steps + 1) * h
    mids = nodes[:-1] + 0.5 * h
    qa_m, va_m, aa_m = hermite(plan.times, plan.q, plan.q_dot, plan.q_ddot, mids)
    qa_n, va_n, _ = hermite(plan.times, plan.q, plan.q_dot, plan.q_ddot, nodes)
    floor = _floor_inputs(model, plan, profiles, h, (mids, qa_m, va_m), (nodes, qa_n, va_n))
    if not inertial:
        va_m = np.zeros_like(va_m)
        aa_m = np.zeros_like(aa_m)
    q_start = model.static_equilibrium(plan.q[0])
    q_c = q_start.copy() if q_c0 is None else np.asarray(q_c0, dtype=float).copy()
    v_c = np.zeros(model.nc) if v_c0 is None else np.asarray(v_c0, dtype=float).copy()
    out_q, out_v, forces, count = _integrate(model, h, qa_m, va_m, aa_m, floor, q_c, v_c)
    status, message, diverged_at = STATUS_OK, "", None
    if count < steps + 1:
        status, diverged_at = STATUS_DIVERGED, float(nodes[count])
        message = (
            f"the compliant coordinates left |q_c| < {DIVERGENCE_BOUND} at "
            f"t = {nodes[count]:.4f} s (dynamic divergence; try a smaller vibration.dt)"
        )
    ee_rigid, ee_comp, offset = _end_effector(model, ee_frame, qa_n[:count], out_q, q_start)
    return DynamicRun(
        t=nodes[:count],
        q_c=out_q[:count],
        v_c=out_v[:count],
        forces=forces[:count],
        floor=floor[2][:count],
        ee_rigid=ee_rigid,
        ee_compliant=ee_comp,
        deviation=ee_comp - ee_rigid - offset,
        ee_offset=offset,
        q_c_start=q_start,
        dt=h,
        status=status,
        message=message,
        diverged_at=diverged_at,
        wall_s=time.perf_counter() - started,
    )


def _floor_inputs(
    model: CompliantModel,
    plan: Plan,
    profiles: list[FloorProfile] | None,
    h: float,
    at_mids: tuple[np.ndarray, np.ndarray, np.ndarray],
    at_nodes: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Floor heights under each contact, relative to the start: at the step midpoints
    (steps, C) [m], their rates (steps, C) [m/s] and at the nodes (steps + 1, C) [m];
    ``at_mids`` / ``at_nodes`` the times and actuated ``q_a``, ``q_a'`` there (the
    rolled distance follows the plan's rates even when ``inertial`` is off)."""
    mids, nodes = at_mids[0], at_nodes[0]
    C = len(model.contacts)
    floor_m = np.zeros((len(mids), C))
    floor_rate_m = np.zeros((len(mids), C))
    floor_n = np.zeros((len(nodes), C))
    if profiles is not None:
        s_m, rate_m = contact_distances(model, plan, *at_mids, h)
        s_n, _ = contact_distances(model, plan, *at_nodes, h)
        for i, profile in enumerate(profiles):
            z0 = profile.evaluate(np.array([s_n[0, i]]))[0][0]
            z, slope = profile.evaluate(s_m[:, i])
            floor_m[:, i] = z - z0
            floor_rate_m[:, i] = slope * rate_m[:, i]
            floor_n[:, i] = profile.evaluate(s_n[:, i])[0] - z0
    return floor_m, floor_rate_m, floor_n


#: Pinocchio configurations of the plan are built a block of this many steps at a time.
CHUNK = 4096


def _integrate(
    model: CompliantModel,
    h: float,
    qa_m: np.ndarray,
    va_m: np.ndarray,
    aa_m: np.ndarray,
    floor: tuple[np.ndarray, np.ndarray, np.ndarray],
    q_c: np.ndarray,
    v_c: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The implicit midpoint steps from ``(q_c, v_c)`` (updated in place), the actuated
    motion ``q_a, q_a', q_a''`` at the step midpoints (steps, n_a) each: compliant
    positions and rates (steps + 1, n_c), contact forces (steps + 1, C) [N] and the
    count of samples kept (fewer than steps + 1 when it diverged). The steps run in a
    worker thread (:func:`mmplan.interrupts.run_interruptibly`): the first loads or
    compiles the kernels (numba imported there too), and a stop signal meanwhile stops
    the command at once."""
    done: list[tuple[np.ndarray, np.ndarray, np.ndarray, int]] = []
    args = (model, h, qa_m, va_m, aa_m, floor, q_c, v_c)
    run_interruptibly(lambda: done.append(_steps(*args)))
    return done[0]


def _steps(
    model: CompliantModel,
    h: float,
    qa_m: np.ndarray,
    va_m: np.ndarray,
    aa_m: np.ndarray,
    floor: tuple[np.ndarray, np.ndarray, np.ndarray],
    q_c: np.ndarray,
    v_c: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The loop of :func:`_integrate`."""
    from . import kernels  # numba, compiled on first use

    steps, nc, nv = len(qa_m), model.nc, model.nv
    floor_m, floor_rate_m = floor[0], floor[1]
    out_q = np.empty((steps + 1, nc))
    out_v = np.empty((steps + 1, nc))
    forces = np.empty((steps + 1, len(model.contacts)))
    out_q[0], out_v[0] = q_c, v_c
    heights, G = model.contact_kinematics(q_c)
    forces[0] = model.k * (model.rest_heights - heights) - model.c * (G @ v_c)
    act, idx = model.actuated, np.asarray(model.compliant, dtype=np.int64)
    slots = np.array(
        [
            model.coordinates.index(n) if n in model.coordinates else -1
            for n in ("heave", "roll", "pitch")
        ],
        dtype=np.int64,
    )
    v_full = np.zeros(nv)
    a_full = np.zeros(nv)
    a_prev = np.zeros(nc)
    comp, comp_q = model.compliant, model.compliant_q
    pin_model, pin_data = model.model, model.data
    for n in range(steps):
        if n % CHUNK == 0:
            configs = model.configurations(qa_m[n : n + CHUNK])
        q = configs[n % CHUNK]
        q[comp_q] = q_c + (0.5 * h) * v_c
        v_full[act] = va_m[n]
        v_full[comp] = v_c + (0.5 * h) * a_prev
        a_full[act] = aa_m[n]
        bias = pin.rnea(pin_model, pin_data, q, v_full, a_full)[idx]
        M = pin.crba(pin_model, pin_data, q)
        largest = kernels.midpoint_step(
            q_c,
            v_c,
            a_prev,
            M,
            idx,
            bias,
            floor_m[n],
            floor_rate_m[n],
            slots,
            model.points,
            model.z0,
            model.k,
            model.c,
            model.rest_heights,
            model.joint_k,
            model.joint_c,
            h,
            forces[n + 1],
        )
        out_q[n + 1], out_v[n + 1] = q_c, v_c
        if not largest < DIVERGENCE_BOUND:
            return out_q, out_v, forces, n + 1
    return out_q, out_v, forces, steps + 1


def _end_effector(
    model: CompliantModel, ee_frame: str, qa_n: np.ndarray, out_q: np.ndarray, q_start: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World positions (count, 3) [m] of frame ``ee_frame`` on the rigid plan ``qa_n``
    (count, n_a) and on the compliant model (``out_q``), and the static offset (3,) of
    the equilibrium ``q_start`` at the start."""
    count = len(qa_n)
    frame_id = model.full.frame_id(ee_frame)
    ee_rigid = np.empty((count, 3))
    ee_comp = np.empty((count, 3))
    for start in range(0, count, CHUNK):
        configs = model.configurations(qa_n[start : min(start + CHUNK, count)])
        for j, q in enumerate(configs):
            ee_rigid[start + j] = model.frame_position(frame_id, q)
            q[model.compliant_q] = out_q[start + j]
            ee_comp[start + j] = model.frame_position(frame_id, q)
    offset = model.frame_position(frame_id, model.configuration(qa_n[0], q_start)) - ee_rigid[0]
    return ee_rigid, ee_comp, offset


def energy(model: CompliantModel, q_a: np.ndarray, q_c: np.ndarray, v_c: np.ndarray) -> float:
    """Mechanical energy [J] of the compliant model with the actuated coordinates at rest
    at ``q_a``: ``1/2 v_c^T M_cc v_c + gravity potential + sum 1/2 k_i delta_i^2`` (flat
    floor)."""
    q = model.configuration(q_a, q_c)
    M = model.mass_matrix_cc(q)
    potential = pin.computePotentialEnergy(model.model, model.data, q)
    delta = model.rest_heights - model.contact_heights(q_c)
    springs = 0.5 * np.sum(model.k * delta**2) + 0.5 * np.sum(model.joint_k * q_c**2)
    return float(0.5 * v_c @ M @ v_c + potential + springs)
