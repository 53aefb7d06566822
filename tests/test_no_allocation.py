"""The compiled calls an evaluation and an RK4 step make from Python allocate nothing:
they are compiled without numba's runtime (mmplan.kernels.lazy.entry_kernel), so
numba refuses an allocation in them when it compiles them, and their array arguments
are unboxed without a counted wrapper. Checked here by numba's own allocation counters
around evaluations with and without a bound active."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan.generators.compiled_bounded import FusedBounded
from mmplan.integrators import RK4
from mmplan.kernels import daqp as daqp_kernels
from mmplan.kernels import generators as generator_kernels
from mmplan.kernels import integrators as integrator_kernels
from mmplan.limits import JointLimits
from mmplan.planner import Planner

from .conftest import CONFIGS


def allocations(action) -> dict[str, int]:
    """What numba's runtime allocated and freed while ``action()`` ran (its counters
    switched on for the call): ``alloc``, ``free``, ``mi_alloc``, ``mi_free``."""
    from numba.core.runtime import _nrt_python, rtsys

    was_on = _nrt_python.memsys_stats_enabled()
    _nrt_python.memsys_enable_stats()
    try:
        before = rtsys.get_allocation_stats()
        action()
        after = rtsys.get_allocation_stats()
    finally:
        if not was_on:
            _nrt_python.memsys_disable_stats()
    return {name: getattr(after, name) - getattr(before, name) for name in after._fields}


NONE = {"alloc": 0, "free": 0, "mi_alloc": 0, "mi_free": 0}


def joint_limits_only(name: str):
    """The generator of the task file ``name`` with its joint limits only (its collision
    rows, whose distance queries allocate, taken off)."""
    gen = Planner.from_yaml(CONFIGS / f"{name}.yaml").generator
    gen.limits = tuple(lim for lim in gen.limits if isinstance(lim, JointLimits))
    gen._model_free = True
    return gen


@pytest.mark.parametrize("name", ["paper_eq20", "paper_eq13", "z1_mecanum_position_eq20"])
def test_an_evaluation_and_an_rk4_step_allocate_nothing_in_compiled_code(name):
    """The paper robot (differential drive, no limits) and the omnidirectional base with
    its joint limits: evaluations at ``t`` and RK4 steps."""
    gen = joint_limits_only(name)
    nv = gen.nv
    q, v = np.full(nv, 0.1), np.full(nv, 0.05)
    a1 = gen.evaluate(0.0, q, v).q_ddot  # compiles (and loads) what the loop calls
    rk4 = RK4(nv)
    rk4.step(gen.acceleration, 0.0, q, v, 0.01, a1)

    def loop():
        for k in range(20):
            a = gen.evaluate(0.01 * k, q, v).q_ddot
            rk4.step(gen.acceleration, 0.01 * k, q, v, 0.01, a)

    assert allocations(loop) == NONE
    assert generator_kernels.fused_evaluation.targetoptions["_nrt"] is False
    assert integrator_kernels.rk4_stage.targetoptions["_nrt"] is False


def test_a_bounded_evaluation_allocates_nothing_in_compiled_code(rng):
    """The Panda with its joint limits only: evaluations whose closed form breaks a
    bound have the box's QP solved in the same compiled call (DAQP's own C code
    allocates with malloc, outside numba's counters, only when it sets up)."""
    gen = joint_limits_only("panda_position_eq20")
    nv = gen.nv
    states = [(rng.uniform(-2, 2, nv), rng.uniform(-1, 1, nv)) for _ in range(40)]
    for q, v in states:  # compiles, sets DAQP up, builds the lane
        gen.evaluate(1.0, q, v)
    bounded = []

    def loop():
        for q, v in states:
            bounded.append(gen.evaluate(1.0, q, v).bounded is not None)

    assert allocations(loop) == NONE
    assert any(bounded) and not all(bounded)
    assert isinstance(gen._fused_bounded, FusedBounded) and gen._fused_bounded.joins()
    assert daqp_kernels.fused_box_evaluation.targetoptions["_nrt"] is False


def test_an_entry_kernel_is_compiled_without_the_runtime_that_allocation_needs():
    """What makes the counts above hold for every state: an entry kernel is compiled
    without numba's runtime, and numba compiles no allocation without it."""
    import numba

    from mmplan.kernels.lazy import WITHOUT_RUNTIME, entry_kernel, load

    @entry_kernel
    def allocating(n):
        return np.zeros(n)[0]

    assert load(allocating).targetoptions["_nrt"] is False
    with pytest.raises(numba.core.errors.TypingError, match="empty|zeros"):
        numba.njit(**WITHOUT_RUNTIME)(allocating.py_func)(3)


def test_every_kernel_sets_whether_it_runs_with_numba_s_runtime():
    """A kernel that leaves numba's ``_nrt`` option unset takes its first caller's: one
    first compiled for an entry kernel would lose the runtime too (and fail where it
    builds an array), or not, by the order of the first calls. Every plain kernel sets
    it on, every entry kernel off; only the inlined helpers, compiled into their
    callers, leave it."""
    from mmplan.kernels import lazy

    for pending in lazy._deferred:
        options = lazy.load(pending).targetoptions  # wraps any registered since a load
        if pending.inline:
            assert "_nrt" not in options, pending.py_func.__qualname__
        else:
            assert options["_nrt"] is pending.runtime, pending.py_func.__qualname__
    assert {p.runtime for p in lazy._deferred if not p.inline} == {True, False}
