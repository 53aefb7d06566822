"""The bounded solve on the last active set (one compiled call) gives what DAQP gives:
on robot states along a path with bounds active, and on random QPs against the exact
(rational) optimum."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from mmplan.generators import VibrationReduction
from mmplan.limits import BoundedSolver, JointLimits
from mmplan.planner import Planner

from .conftest import CONFIGS


def daqp_only(nv: int, m: int, k: int, damping: float = 0.0) -> BoundedSolver:
    """A solver with the last-active-set path switched off: every solve by DAQP, as the
    bounded solve was before it."""
    return BoundedSolver(nv, m, k, damping=damping, last_active_set=False)


def reference(gen, t, q, v, step):
    """The QP of ``gen`` at ``(t, q, q')`` solved by DAQP alone (a fresh solver given
    ``gen``'s warm start), or None where the closed form keeps ``step``."""
    gen.model.update(q, v)
    ts = gen.task.compute(gen.model, v, t)
    q0, _, _ = gen.null_space_acceleration(t, q, v, ts.error, ts.error_rate)
    q0 = np.zeros(gen.nv) if q0 is None else q0
    A = gen.platform.compute_matrix(q)
    b_J, b_A = gen._rhs(ts, gen.platform.compute_drift(q, v), A @ v)
    ref = daqp_only(gen.nv, gen.m, gen.k, gen.damping)
    ref._warm[:] = gen.solver._warm
    return ref.solve(t, q0, ts.jacobian, b_J, A, b_A, step.lower, step.upper)


@pytest.mark.parametrize("damping", [0.0, 0.05])
@pytest.mark.parametrize("robot", ["paper", "panda"])
def test_last_active_set_equals_daqp_along_a_path(robot, damping, rng):
    """Along a path of states with the arm's acceleration bound active, each bounded
    evaluation equals DAQP's solve from the same warm start to 1e-12 (relative), with
    the same active bounds (on the paper robot some end on the last active set, with no
    DAQP call)."""
    config = "paper_eq20.yaml" if robot == "paper" else "panda_pose_eq20.yaml"
    planner = Planner.from_yaml(CONFIGS / config)
    g = planner.generator
    nv, arm = g.nv, g.arm_indices
    acc = np.full(nv, np.inf)
    acc[arm] = 0.3
    inf = np.full(nv, np.inf)
    limits = JointLimits(g.model.coordinate_names, -inf, inf, inf, acc)
    gen = VibrationReduction(g.model, g.task, g.platform, damping=damping, limits=limits)
    gen.solver.last_active_set = True
    compared = 0
    for _ in range(4):
        q = rng.uniform(-1.0, 1.0, nv)
        q[arm] = rng.uniform(-0.5, 0.5, arm.size)
        v = rng.uniform(-0.3, 0.3, nv)
        t = float(rng.uniform(0.0, 5.0))
        for _ in range(15):
            step = gen.step_constraints(q, v, 0.01)
            ref = reference(gen, t, q, v, step)
            ev = gen.evaluate(t, q, v, step)
            if ev.bounded is not None:
                scale = max(1.0, float(np.max(np.abs(ref.q_ddot))))
                assert np.max(np.abs(ev.q_ddot - ref.q_ddot)) <= 1e-12 * scale
                assert np.array_equal(ev.bounded, ref.active)
                compared += 1
            q, v, t = q + 0.01 * v, v + 0.01 * ev.q_ddot, t + 0.01
    assert compared >= 30
    if robot == "paper":  # the Panda's 6-row pose task relaxes: DAQP decides those
        assert gen.solver.warm_solves > 0


def exact_optimum(q0, J, b_J, A, b_A, held, values):
    """``argmin 1/2 ||x - q0''||^2`` with ``J x = -b_J``, ``A x = -b_A`` and ``x_i =
    values_i`` on ``held``, by exact rational elimination of its KKT system."""
    nv = q0.size
    C = np.vstack([J, A, np.eye(nv)[held]])
    rhs = np.r_[-b_J, -b_A, values[held]]
    p = C.shape[0]
    K = np.block([[np.eye(nv), C.T], [C, np.zeros((p, p))]])
    b = np.r_[q0, rhs]
    N = K.shape[0]
    M = [[Fraction(float(x)) for x in K[i]] + [Fraction(float(b[i]))] for i in range(N)]
    for c in range(N):
        pivot = max(range(c, N), key=lambda i: abs(M[i][c]))
        M[c], M[pivot] = M[pivot], M[c]
        for i in range(N):
            if i != c and M[i][c] != 0:
                f = M[i][c] / M[c][c]
                M[i] = [a - f * e for a, e in zip(M[i], M[c], strict=True)]
    return np.array([float(M[i][N] / M[i][i]) for i in range(nv)])


def test_last_active_set_is_the_exact_optimum_on_random_qps(rng):
    """On random hard QPs (box and one-sided rows, solved in sequences so warm starts
    apply), what ends on the last active set is the exact optimum on its active set to
    1e-12 and within 1e-9 of DAQP's answer, with the same active bounds."""
    hits = 0
    for trial in range(40):
        nv, m, k = int(rng.integers(5, 10)), int(rng.integers(1, 3)), int(rng.integers(0, 3))
        new = BoundedSolver(nv, m, k, last_active_set=True)
        ref = daqp_only(nv, m, k)
        J, A = rng.normal(size=(m, nv)), rng.normal(size=(k, nv))
        q0, b_J, b_A = rng.normal(size=nv), rng.normal(size=m), rng.normal(size=k)
        lb, ub = -0.5 * np.abs(rng.normal(size=nv)), 0.5 * np.abs(rng.normal(size=nv))
        lb[:2], ub[:2] = -np.inf, np.inf
        r = trial % 3
        G = rng.normal(size=(r, nv)) if r else None
        lo = -np.abs(rng.normal(size=r)) - 1.0 if r else None
        hi = np.full(r, np.inf) if r else None
        for _ in range(8):  # a slowly changing problem, as from step to step
            J, A = J + 0.01 * rng.normal(size=J.shape), A + 0.01 * rng.normal(size=A.shape)
            q0, b_J = q0 + 0.01 * rng.normal(size=nv), b_J + 0.01 * rng.normal(size=m)
            before = new.warm_solves
            try:
                a = ref.solve(0.0, q0, J, b_J, A, b_A, lb, ub, G, lo, hi)
            except Exception:  # noqa: BLE001 (infeasible draws: the same error below)
                with pytest.raises(Exception):  # noqa: B017
                    new.solve(0.0, q0, J, b_J, A, b_A, lb, ub, G, lo, hi)
                continue
            b = new.solve(0.0, q0, J, b_J, A, b_A, lb, ub, G, lo, hi)
            assert np.array_equal(a.active, b.active)
            assert np.max(np.abs(a.q_ddot - b.q_ddot)) <= 1e-9
            if new.warm_solves > before and not np.any(b.slack):
                hits += 1
                x = exact_optimum(q0, J, b_J, A, b_A, b.active, b.q_ddot)
                assert np.max(np.abs(b.q_ddot - x)) <= 1e-12 * max(1.0, np.max(np.abs(x)))
    assert hits >= 100
