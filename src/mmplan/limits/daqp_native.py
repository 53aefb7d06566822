"""DAQP workspaces called from compiled code (:mod:`mmplan.kernels.daqp`): the bounded
solve's QP without ``daqp.Model``'s Python wrapper, the same solutions to the bit.

:class:`NativeProblem` is :class:`mmplan.limits.bounded_solve._Problem` (same buffers,
same :meth:`~NativeProblem.solve`) with DAQP's C structs laid out in numpy arrays it
owns: ``DAQPProblem`` (80 bytes: ``n, m, ms`` int32, the pointers ``H, f, A, bupper,
blower, sense, break_points``, ``nh, problem_type`` int32), ``DAQPResult`` (64 bytes:
``x, lam``, ``fval, soft_slack``, ``exitflag, iter, nodes`` int32, ``solve_time,
setup_time``) and room for ``DAQPWorkspace`` (328 bytes; only DAQP's functions touch
it). These layouts are daqp 0.11's (its ``types.h`` and ``api.h``); pyproject.toml pins
``daqp`` to 0.11.x for them, and :func:`available` says False for another version, for
a wheel without the C symbols, or where the compiled path does not give
``daqp.Model``'s bits on a few QPs of the bounded solve's shapes (hard, relaxed, with
rows, infeasible), checked once per process at the first use: then the bounded solve
keeps ``daqp.Model`` (the Python path, same plans, slower).
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np

from ..kernels.daqp_layout import (
    D_A,
    D_EQ,
    D_F,
    D_LAM,
    D_LOWER,
    D_M,
    D_N,
    D_PROBLEM,
    D_RESULT,
    D_ROWS,
    D_SENSE,
    D_STATE,
    D_TIME,
    D_UPPER,
    D_WORK,
    D_X,
    DESCRIPTOR,
    EQUALITY,
    INF,
    NOT_SET_UP,
    PROBLEM_INT64,
    RESULT_INT64,
    WORKSPACE_INT64,
)

#: daqp versions whose C structs are laid out as here.
SUPPORTED = "0.11."

_verdict: bool | None = None  # available()'s answer, once per process


def available() -> bool:
    """True when the bounded solve may call DAQP from compiled code (module docstring);
    decided once per process, at the first call (the kernels compiled or loaded, a few
    QPs solved both ways)."""
    global _verdict
    if _verdict is None:
        _verdict = _check()
    return _verdict


def _check() -> bool:
    """The version, the library's symbols and the bits of a few solves."""
    from importlib import metadata

    try:
        if not metadata.version("daqp").startswith(SUPPORTED):
            return False
        from ..kernels import daqp as daqp_kernels  # noqa: F401  (loads the library)
    except Exception:  # no such distribution, no such symbol: the Python path
        return False
    try:
        return _same_as_model()
    except Exception:
        return False


def _same_as_model() -> bool:
    """True when :class:`NativeProblem` and ``daqp.Model``
    (:class:`~mmplan.limits.bounded_solve._Problem`) give the same exit flags, ``x`` and
    ``lam`` bits on a sequence of QPs of the bounded solve's form: ``nv`` = 4 bounded
    variables, 2 task and 1 Pfaffian equality rows, hard and relaxed (a slack of weight
    1e6), without and with one inequality row, set up once and updated (bounds that
    hold, that are active, and that contradict the equalities)."""
    from .daqp_model import ModelProblem as _Problem

    rng = np.random.default_rng(20240522)
    nv, m, k = 4, 2, 1
    for relaxed in (0, 1):
        for r in (0, 1):
            n = nv + relaxed * m
            H = np.diag(np.r_[np.ones(nv), np.full(relaxed * m, 1e6)])
            pair = (_Problem(H, nv, m + k, r), NativeProblem(H, nv, m + k, r))
            for problem in pair:
                problem.A[:m, nv:] = np.eye(m) if relaxed else 0.0
            for scale in (10.0, 0.5, 1e-3, 0.2):
                rows = rng.normal(size=(m + k + r, nv))
                f = rng.normal(size=nv)
                bounds = scale * rng.uniform(0.5, 1.0, (2, nv))
                b = rng.normal(size=m + k) * np.r_[np.ones(m), np.full(k, 0.1)]
                row_upper = rng.uniform(-0.2, 0.5, r)
                warm = rng.choice(np.array([0, 1, 3], dtype=np.int32), nv)
                results = []
                for problem in pair:
                    problem.A[:, :nv] = rows
                    problem.f[:nv] = f
                    problem.upper[:nv], problem.lower[:nv] = bounds[0], -bounds[1]
                    problem.upper[n : n + m + k] = problem.lower[n : n + m + k] = b
                    problem.upper[n + m + k :] = row_upper
                    x, _, flag, info = problem.solve(warm)
                    lam = np.asarray(info["lam"], dtype=float) if flag >= 1 else None
                    results.append((int(flag), np.asarray(x).tobytes(), lam))
                (flag, x, lam), (flag_c, x_c, lam_c) = results
                if flag != flag_c or x != x_c:
                    return False
                if lam is not None and lam.tobytes() != lam_c.tobytes():  # type: ignore[union-attr]
                    return False
    return True


class NativeProblem:
    """One DAQP workspace of fixed size for :mod:`mmplan.kernels.daqp`: ``n`` variables
    (the first ``nb`` bounded), ``equalities`` equality rows, then ``inequalities``
    two-sided rows; the buffers of :class:`~mmplan.limits.bounded_solve._Problem` (``H,
    f, A, upper, lower, sense``) plus ``x, lam`` and the C structs, all pointed to by
    :attr:`desc` (int64, :data:`mmplan.kernels.daqp.DESCRIPTOR` fields; a row of a
    caller's array when ``desc`` is given, so that a pair of workspaces is one kernel
    argument). Set up at its first solve, freed with it."""

    def __init__(
        self,
        H: np.ndarray,
        nb: int,
        equalities: int,
        inequalities: int = 0,
        desc: np.ndarray | None = None,
    ):
        n = H.shape[0]
        rows = equalities + inequalities
        total = n + rows
        self.H = np.ascontiguousarray(H, dtype=float)
        self.f = np.zeros(n)
        self.A = np.zeros((rows, n))
        self.upper = np.full(total, INF)
        self.lower = np.full(total, -INF)
        self.sense = np.zeros(total, dtype=np.int32)
        self.sense[n : n + equalities] = EQUALITY
        self.x = np.zeros(n)
        self.lam = np.zeros(total)
        self.nb = nb
        self.equalities = equalities
        self._problem = np.zeros(PROBLEM_INT64, dtype=np.int64)
        self._result = np.zeros(RESULT_INT64, dtype=np.int64)
        self._work = np.zeros(WORKSPACE_INT64, dtype=np.int64)
        self._setup_time = np.zeros(1)
        words = self._problem.view(np.int32)
        words[0], words[1], words[2] = n, total, n  # n, m, ms (n simple bounds)
        self._problem[2:8] = [
            a.ctypes.data for a in (self.H, self.f, self.A, self.upper, self.lower, self.sense)
        ]  # break_points NULL, nh = 0, problem_type = 0 (a QP)
        self._result[0], self._result[1] = self.x.ctypes.data, self.lam.ctypes.data
        self.desc = np.zeros(DESCRIPTOR, dtype=np.int64) if desc is None else desc
        d = self.desc
        d[:] = 0
        d[D_N], d[D_M], d[D_EQ], d[D_ROWS] = n, total, equalities, rows
        d[D_PROBLEM] = self._problem.ctypes.data
        d[D_WORK] = self._work.ctypes.data
        d[D_RESULT] = self._result.ctypes.data
        d[D_TIME] = self._setup_time.ctypes.data
        for field, array in (
            (D_F, self.f),
            (D_A, self.A),
            (D_UPPER, self.upper),
            (D_LOWER, self.lower),
            (D_SENSE, self.sense),
            (D_X, self.x),
            (D_LAM, self.lam),
        ):
            d[field] = array.ctypes.data
        # DAQP's allocations freed with the workspace (not at exit: the OS does that)
        buffers = (self._problem, self._result, self._work, self.H, self.f, self.A)
        weakref.finalize(self, _free, self.desc, buffers).atexit = False

    def solve(self, warm: np.ndarray) -> tuple[np.ndarray, float, int, dict[str, Any]]:
        """:meth:`~mmplan.limits.bounded_solve._Problem.solve`: ``(x, fval, exitflag,
        info)`` with ``info["lam"]``, new arrays."""
        from ..kernels import daqp as kd

        sense = self.sense
        sense[: self.nb] = warm
        sense[self.H.shape[0] + self.equalities :] = 0
        flag = kd.workspace_solve(self.desc)
        if flag == NOT_SET_UP:
            raise not_set_up()
        fval = float(self._result.view(np.float64)[2])
        return self.x.copy(), fval, int(flag), {"lam": self.lam.copy()}

    def __reduce__(self):
        """Not picklable (as ``daqp.Model``): its structs hold addresses."""
        raise TypeError("a DAQP workspace cannot be pickled or copied")

    def __deepcopy__(self, memo):
        raise TypeError("a DAQP workspace cannot be pickled or copied")


def _free(desc: np.ndarray, buffers: tuple) -> None:
    """Free DAQP's allocations of a workspace that was set up (``buffers``: the memory
    its structs point to, alive until then)."""
    from ..kernels import daqp as kd

    if desc[D_STATE] == 1:
        kd.workspace_free(desc)


def not_set_up() -> RuntimeError:
    """The error ``daqp.Model`` raises when its setup failed (``setup`` returned a
    negative flag, then ``solve`` or ``update`` was called)."""
    return RuntimeError("Model has not been set up. Call setup() first.")


__all__ = ["NativeProblem", "available"]
