"""DAQP called from compiled code (mmplan.limits.daqp_native, mmplan.kernels.daqp) gives
daqp.Model's solutions to the bit: one workspace on random QPs, the bounded solver on
random problems (hard, relaxed, with rows, infeasible), the generator along paths; and
the bounded solve falls back to daqp.Model where the compiled path is not to be used."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan.exceptions import LimitsInfeasible
from mmplan.generators import VibrationReduction
from mmplan.kernels import daqp as daqp_kernels
from mmplan.kernels.daqp_layout import HARD, RELAXED
from mmplan.kernels.generators import STATUS_BOX
from mmplan.limits import BoundedSolver, JointLimits, Limit, StepConstraints, daqp_native
from mmplan.limits.bounded_solve import _Problem
from mmplan.limits.daqp_native import NativeProblem
from mmplan.planner import Planner
from mmplan.recorder import warm_up

from .conftest import CONFIGS


@pytest.fixture(autouse=True)
def compiled_path():
    """Skip where the compiled path is off (daqp not 0.11)."""
    if not daqp_native.available():
        pytest.skip("daqp is not 0.11: the compiled path is off")


def bits(array) -> bytes:
    return np.asarray(array, dtype=float).tobytes()


def fill(problems, rng, nv, m, k, r, n, scale):
    """The same random data of the bounded solve's QP in every workspace of ``problems``."""
    rows = rng.normal(size=(m + k + r, nv))
    f = rng.normal(size=nv)
    lower, upper = -scale * rng.uniform(0.2, 1.0, nv), scale * rng.uniform(0.2, 1.0, nv)
    upper[rng.uniform(size=nv) < 0.2] = 1e30  # some variables unbounded above
    b = rng.normal(size=m + k)
    row_upper = rng.uniform(-0.5, 1.0, r)
    row_lower = np.where(rng.uniform(size=r) < 0.5, -1e30, row_upper - rng.uniform(0, 1, r))
    for problem in problems:
        problem.A[:, :nv] = rows
        problem.f[:nv] = f
        problem.lower[:nv], problem.upper[:nv] = lower, upper
        problem.upper[n : n + m + k] = problem.lower[n : n + m + k] = b
        problem.upper[n + m + k :], problem.lower[n + m + k :] = row_upper, row_lower


def outcome(problem, warm) -> tuple:
    """``problem.solve(warm)`` as comparable bits: the exit flag, x, and where the flag
    is >= 1 lam and the objective; or the error it raised."""
    try:
        x, fval, flag, info = problem.solve(warm)
    except RuntimeError as error:
        return ("raised", str(error))
    if flag < 1:
        return (flag, bits(x))
    return (flag, bits(x), bits(info["lam"]), bits(fval))


def test_native_problem_equals_daqp_model_bit_for_bit(rng):
    """On sequences of random QPs of the bounded solve's form (hard and relaxed, 0 to 3
    inequality rows, bounds loose, active or contradicting the equalities; warm starts
    of every kind), a NativeProblem and a daqp.Model workspace set up once and updated
    return the same exit flags, x, lam and objective bits (or raise the same error
    where the setup failed)."""
    flags = set()
    for trial in range(60):
        nv, m, k = int(rng.integers(3, 9)), int(rng.integers(1, 3)), int(rng.integers(0, 3))
        relaxed, r = trial % 2, int(rng.integers(0, 4))
        n = nv + relaxed * m
        H = np.diag(np.r_[np.ones(nv), np.full(relaxed * m, 1e6)])
        pair = (_Problem(H, nv, m + k, r), NativeProblem(H, nv, m + k, r))
        if relaxed:
            for problem in pair:
                problem.A[:m, nv:] = np.eye(m)
        for _ in range(6):
            fill(pair, rng, nv, m, k, r, n, float(rng.choice([10.0, 1.0, 0.3, 1e-3])))
            warm = rng.choice(np.array([0, 1, 3], dtype=np.int32), nv)
            expected, got = (outcome(p, warm) for p in pair)
            assert got == expected
            flags.add(expected[0])
    assert 1 in flags and any(f != "raised" and f < 1 for f in flags)  # both kinds of draw


def test_setup_failure_raises_as_daqp_model():
    """A workspace whose setup fails (a bound with lower > upper) raises daqp.Model's
    RuntimeError at that solve and every later one, whatever the data then."""
    for cls in (_Problem, NativeProblem):
        problem = cls(np.eye(3), 3, 1)
        problem.A[0] = 1.0
        problem.upper[:3], problem.lower[:3] = 1.0, -1.0
        problem.upper[3] = problem.lower[3] = 0.5
        problem.upper[1] = -2.0
        for _ in range(2):
            with pytest.raises(RuntimeError, match="Model has not been set up"):
                problem.solve(np.zeros(3, dtype=np.int32))
            problem.upper[1] = 1.0


def test_a_step_whose_workspace_cannot_be_set_up_is_limits_infeasible(rng):
    """A Pfaffian row on two coordinates whose box pins both (lower = upper: DAQP's
    initial working set overdetermined, exit flag -6 at setup, as an Ackermann base's row
    with both hinges braked): the compiled path and daqp.Model's both raise the same
    LimitsInfeasible naming the time, not daqp.Model's RuntimeError, at that solve and
    the next."""
    nv, m, k = 5, 1, 1
    J, A = rng.normal(size=(m, nv)), np.array([[0.0, 0.0, 0.0, 1.0, 2.0]])
    lb, ub = np.full(nv, -10.0), np.full(nv, 10.0)
    lb[3:], ub[3:] = (0.2, -0.3), (0.2, -0.3)
    args = (rng.normal(size=nv), J, rng.normal(size=m), A, np.array([-0.4]), lb, ub)
    messages = set()
    for solver in (BoundedSolver(nv, m, k), python_path(BoundedSolver(nv, m, k))):
        for t in (1.25, 1.26):
            with pytest.raises(LimitsInfeasible, match="could not set up") as caught:
                solver.solve(t, *args)
            assert f"t = {t:.4f} s" in str(caught.value)
            messages.add(str(caught.value).replace(f"{t:.4f}", "T"))
    assert len(messages) == 1


def python_path(solver: BoundedSolver) -> BoundedSolver:
    """``solver`` with the compiled path switched off (before its first solve)."""
    solver._native = False
    return solver


def same_solution(a, b) -> None:
    assert bits(a.q_ddot) == bits(b.q_ddot)
    assert bits(a.slack) == bits(b.slack)
    assert np.array_equal(a.active, b.active)
    assert (a.lowered is None) == (b.lowered is None)
    if a.lowered is not None:
        assert bits(a.lowered) == bits(b.lowered)


@pytest.mark.parametrize("damping", [0.0, 0.1])
def test_bounded_solver_equals_the_python_path(rng, damping):
    """BoundedSolver.solve through the compiled path and through daqp.Model, on random
    slowly changing problems (box, 0 to 2 rows, two-sided or one-sided): the same
    solutions, active sets, warm starts, solve counts and exit flags to the bit, the same
    first phase where even the relaxed problem is infeasible, and the same
    LimitsInfeasible where there are no rows to move."""
    outcomes = set()
    for trial in range(40):
        nv, m, k = int(rng.integers(4, 9)), int(rng.integers(1, 3)), int(rng.integers(0, 3))
        native = BoundedSolver(nv, m, k, damping=damping)
        python = python_path(BoundedSolver(nv, m, k, damping=damping))
        J, A = rng.normal(size=(m, nv)), rng.normal(size=(k, nv))
        q0, b_J, b_A = rng.normal(size=nv), rng.normal(size=m), 0.3 * rng.normal(size=k)
        scale = float(rng.choice([0.05, 0.3, 1.0]))
        lb, ub = -scale * np.abs(rng.normal(size=nv)), scale * np.abs(rng.normal(size=nv))
        lb[0], ub[0] = -np.inf, np.inf
        r = trial % 3
        G = rng.normal(size=(r, nv)) if r else None
        lo = -np.abs(rng.normal(size=r)) + 0.5 * (trial % 2) if r else None
        hi = np.where(rng.uniform(size=r) < 0.5, np.inf, lo + 1.0) if r else None
        for _ in range(6):
            J, q0 = J + 0.05 * rng.normal(size=J.shape), q0 + 0.05 * rng.normal(size=nv)
            b_J = b_J + 0.2 * rng.normal(size=m)
            args = (0.0, q0, J, b_J, A, b_A, lb, ub, G, lo, hi)
            try:
                a = python.solve(*args)
            except LimitsInfeasible as error:
                with pytest.raises(LimitsInfeasible) as caught:
                    native.solve(*args)
                assert str(caught.value) == str(error)
                outcomes.add("infeasible")
            else:
                same_solution(a, native.solve(*args))
                outcomes.add("lowered" if a.lowered is not None else "solved")
            assert np.array_equal(native._warm, python._warm)
            assert (native.solves, native._flag) == (python.solves, python._flag)
    assert native.native and not python.native
    assert {"solved", "lowered", "infeasible"} <= outcomes


def tight_generators(config: str, damping: float = 0.0, acceleration: float = 0.3):
    """An Eq. (20) generator of the task file ``config`` with the arm's accelerations
    limited to ``acceleration``, twice: the compiled bounded solve and the Python path
    (daqp.Model)."""
    g = Planner.from_yaml(CONFIGS / f"{config}.yaml").generator
    nv, arm = g.nv, g.arm_indices
    acc = np.full(nv, np.inf)
    acc[arm] = acceleration
    lower, upper = np.full(nv, -np.inf), np.full(nv, np.inf)
    lower[arm], upper[arm] = -2.0, 2.0
    limits = JointLimits(g.model.coordinate_names, lower, upper, np.full(nv, np.inf), acc)
    gens = [
        VibrationReduction(g.model, g.task, g.platform, damping=damping, limits=limits)
        for _ in range(2)
    ]
    python_path(gens[1].solver)
    return gens


@pytest.mark.parametrize(
    ("config", "damping"),
    [
        ("paper_eq20", 0.0),
        ("panda_position_eq20", 0.0),
        ("panda_pose_eq20", 0.0),
        ("paper_eq20", 0.05),
    ],
)
def test_generator_equals_the_python_path_along_a_path(config, damping, rng, monkeypatch):
    """Along paths of states with the arm's bounds active, evaluations given the step's
    constraints and given none (for a compiled evaluation, the box computed and, once
    its compiled solve is built, solved in the evaluation's own call) equal the Python
    path's (daqp.Model) to the bit: q'', slack, active bounds, solve counts; the Panda's
    pose task relaxes."""
    statuses = []
    one_call = daqp_kernels.fused_box_evaluation

    def counted(*args):
        result = one_call(*args)
        statuses.append(result[0])
        return result

    monkeypatch.setattr(daqp_kernels, "fused_box_evaluation", counted)
    native, python = tight_generators(config, damping)
    bounded = 0
    for _ in range(3):
        q = rng.uniform(-1.0, 1.0, native.nv)
        q[native.arm_indices] = rng.uniform(-0.5, 0.5, native.arm_indices.size)
        v = rng.uniform(-0.3, 0.3, native.nv)
        t = float(rng.uniform(0.0, 5.0))
        for i in range(12):
            step = native.step_constraints(q, v) if i % 2 else None
            a, b = python.evaluate(t, q, v, step), native.evaluate(t, q, v, step)
            assert bits(a.q_ddot) == bits(b.q_ddot)
            assert bits(a.slack) == bits(b.slack)
            assert (a.bounded is None) == (b.bounded is None)
            if a.bounded is not None:
                assert np.array_equal(a.bounded, b.bounded)
                bounded += 1
            assert native.solver.solves == python.solver.solves
            q, v, t = q + 0.01 * v, v + 0.01 * a.q_ddot, t + 0.01
    assert bounded >= 20
    if config != "panda_pose_eq20" and damping == 0.0:  # compiled: one call with the solve
        assert native._fused_bounded is not None and python._fused_bounded is None
        solved = [s - STATUS_BOX for s in statuses if s >= STATUS_BOX]
        assert HARD in solved or RELAXED in solved  # the box's QP in the evaluation's call


def test_warm_up_compiles_the_one_call_bounded_solve(monkeypatch):
    """A run's warm-up whose step has no bound active builds the compiled bounded solve
    all the same and calls the evaluation that solves the box in its own call once,
    checking nothing (flags 0: no QP solved), so that no kernel compiles when a bound
    first becomes active; a generator whose evaluation is not compiled (damped) builds
    none."""
    calls = []
    one_call = daqp_kernels.fused_box_evaluation

    def counted(*args):
        calls.append(args[12])  # flags
        return one_call(*args)

    monkeypatch.setattr(daqp_kernels, "fused_box_evaluation", counted)
    native = tight_generators("paper_eq20", acceleration=1e3)[0]
    damped = tight_generators("paper_eq20", 0.05, acceleration=1e3)[0]
    q0, v0 = np.zeros(native.nv), np.zeros(native.nv)
    warm_up(native, q0, v0, 0.01)
    assert calls == [0] and native._fused_bounded and native._fused_bounded.joins()
    assert native.solver.solves == 0
    warm_up(damped, q0, v0, 0.01)
    assert calls == [0] and damped._fused is None


def test_fallback_to_daqp_model(monkeypatch):
    """Another daqp version, a missing symbol or a check that disagrees: available() is
    False and a solver's workspaces are daqp.Model ones, with the same solutions."""
    from importlib import metadata

    assert daqp_native._check()
    monkeypatch.setattr(daqp_native, "_same_as_model", lambda: False)
    assert not daqp_native._check()
    monkeypatch.undo()
    monkeypatch.setattr(metadata, "version", lambda name: "0.12.0")
    assert not daqp_native._check()
    monkeypatch.undo()
    monkeypatch.setattr(daqp_native, "_verdict", False)
    solver = BoundedSolver(4, 1, 1)
    reference = BoundedSolver(4, 1, 1)
    reference._native = True
    assert not solver.native
    rng = np.random.default_rng(3)
    args = (0.0, rng.normal(size=4), rng.normal(size=(1, 4)), np.ones(1), rng.normal(size=(1, 4)))
    box = (np.full(4, -0.1), np.full(4, 0.1))
    a = solver.solve(*args, np.zeros(1), *box)
    b = reference.solve(*args, np.zeros(1), *box)
    assert all(type(p) is _Problem for p in solver._problems.values())
    assert all(type(p) is NativeProblem for p in reference._problems.values())
    same_solution(a, b)


def test_workspace_is_not_copied():
    """A workspace's structs hold addresses: copying or pickling it is refused (as for
    daqp.Model) rather than sharing DAQP's memory."""
    import copy
    import pickle

    problem = NativeProblem(np.eye(2), 2, 1)
    with pytest.raises(TypeError):
        copy.deepcopy(problem)
    with pytest.raises(TypeError):
        pickle.dumps(problem)


class _PushRow(Limit):
    """One row ``q''_i >= 5`` on the first arm coordinate (more than its box allows)."""

    def __init__(self, nv: int, i: int):
        self.G = np.zeros((1, nv))
        self.G[0, i] = 1.0

    def constraints(self, model, q, q_dot, dt):
        return StepConstraints(G=self.G.copy(), row_lower=np.array([5.0]))


def test_generator_infeasible_paths_equal_the_python_path(rng):
    """Where even the relaxed problem is infeasible, a compiled evaluation's bounded solve
    hands over to the same first phase as the Python path (a row asking more than the box
    allows: the rows moved, the same bits) and raises the same LimitsInfeasible (a box
    that leaves the Pfaffian rows no solution)."""
    g = Planner.from_yaml(CONFIGS / "paper_eq20.yaml").generator
    nv, arm = g.nv, g.arm_indices
    acc = np.full(nv, np.inf)
    acc[arm] = 0.3
    inf = np.full(nv, np.inf)
    box = JointLimits(g.model.coordinate_names, -inf, inf, inf, acc)
    tiny = JointLimits(g.model.coordinate_names, -inf, inf, inf, np.full(nv, 1e-9))
    q, v = rng.uniform(-0.5, 0.5, nv), rng.uniform(-0.3, 0.3, nv)
    for limits, infeasible in (((box, _PushRow(nv, int(arm[0]))), False), ((tiny,), True)):
        native, python = (
            VibrationReduction(g.model, g.task, g.platform, limits=limits) for _ in range(2)
        )
        python_path(python.solver)
        for t in (0.5, 0.51):
            if infeasible:
                with pytest.raises(LimitsInfeasible) as expected:
                    python.evaluate(t, q, v)
                with pytest.raises(LimitsInfeasible) as got:
                    native.evaluate(t, q, v)
                assert str(got.value) == str(expected.value)
                continue
            a, b = python.evaluate(t, q, v), native.evaluate(t, q, v)
            assert a.bounded is not None
            assert bits(a.q_ddot) == bits(b.q_ddot) and bits(a.slack) == bits(b.slack)
            assert np.array_equal(a.bounded, b.bounded)
        assert native._fused_bounded is not None
        assert (native.solver.solves, native.solver._flag) == (
            python.solver.solves,
            python.solver._flag,
        )
