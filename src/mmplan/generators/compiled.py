"""One compiled call per generator evaluation (:func:`mmplan.kernels.generators.fused_evaluation`).

A :class:`FusedEvaluation` is built once per generator, where the platform and every
objective have a compiled form (the platform
:meth:`~mmplan.platforms.PlatformConstraint.kernel_form`, each objective
:meth:`~mmplan.objectives.Objective.kernel_form`) and the generator has no damping. A
task with a compiled form (:meth:`~mmplan.tasks.Task.kernel_form`: rows of the frame's
position) has its terms formed in the call; any other (the pose task) computes them in
Python as on the Python path (:meth:`~mmplan.tasks.Task.compute`) and hands them to the
call (``FLAG_GIVEN_TASK`` of the same kernel), which does the rest. The
families hand it their data once, when it is built, packed into two preallocated arrays
(the layout of :mod:`mmplan.kernels.generators`, ``H_*``, ``I_*``, ``F_*``):

- ``ints`` (int64): the sizes ``nv, m, k, n``, the platform's code and columns, the bounds
  of every part of both arrays, then the task rows (m), the arm coordinates (r), the
  manipulability rows, the chain's columns and coordinates, each objective's update
  code and weight code (n each);
- ``floats`` (float64): ``lambda^2`` and the limits' step, ``Ll, Lv, Lc``, each objective's
  weight parameter, the platform's constants, then rows of nv (the constant Pfaffian
  rows, ``A``, the objectives' ``g_i`` and ``d_i``, the task Jacobian, the joint limits'
  table), then ``J q'``, the task drift, ``A' q'``, ``q0''``, the weights and the
  call's scratch (it allocates nothing: it is compiled without numba's runtime,
  :func:`mmplan.kernels.lazy.entry_kernel`).

Per evaluation, Python runs Pinocchio (one kinematics pass, then the frame's Jacobian,
placement and drift read from its data: :meth:`mmplan.model.RobotModel.frame_terms_reader`),
samples the reference, forms ``J q'`` with numpy (BLAS's order of the sum, as the task's
``J @ q'``: the plan keeps its bits), and makes one call of 13 arguments. Where the only
limit is a :class:`~mmplan.limits.JointLimits` (model free), that call also checks the
closed form against it (:meth:`~mmplan.limits.JointLimits.admits`' arithmetic) and,
once the bounded solve's compiled lane exists, solves the box's QP where the check
fails (:func:`mmplan.kernels.daqp.fused_box_evaluation`, a 14th argument: the lane).
Anything without a compiled form keeps the Python path of :class:`~mmplan.generators.Generator`.

The steered bases' rows (car-like and Ackermann) are 2 x 2 rotations that numpy's ``@``
hands to BLAS, whose kernels sum with fused multiply-adds in an order of their own: the
compiled rows make the same products through ``np.dot``, which numba hands to the same
BLAS routines (:mod:`mmplan.kernels.steering`;
:func:`~mmplan.platforms.platform.compiled_rows_match` checks the bits on the machine
first). The steering objective reads the task frame's origin: a position task's call has
it, and a task whose terms are handed in hands it in too.

The pose task's terms have no compiled form: its orientation terms are 3 x 3 products in
BLAS and Pinocchio's ``log3``; they stay numpy's and are handed in. What else keeps the
Python path: a damped generator (the task-priority form), a plugged-in family without a
``kernel_form``, and a subclass that overrides a compiled family's methods.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..kernels import generators as kernels
from ..kernels import objectives as objective_kernels
from .evaluation import Evaluation, new_tuple

Generator = Any  # mmplan.generators.Generator (not imported: it imports this module)


def _bounds(sizes) -> list[int]:
    """Offsets of consecutive parts of ``sizes``: ``[0, s0, s0 + s1, ...]``."""
    out = [0]
    for size in sizes:
        out.append(out[-1] + int(size))
    return out


def _objective_data(objective_forms) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The objectives' float and integer data (each form's items after its three codes,
    concatenated) and their bounds: ``n + 1`` offsets into the floats, then ``n + 1``
    into the integers."""
    floats = [np.asarray(f[3] if len(f) > 3 else (), float) for f in objective_forms]
    ints = [np.asarray(f[4] if len(f) > 3 else (), np.int64) for f in objective_forms]
    bounds = _bounds(a.size for a in floats) + _bounds(a.size for a in ints)
    return (
        np.concatenate([np.zeros(0), *floats]),
        np.concatenate([np.zeros(0, np.int64), *ints]),
        np.array(bounds, dtype=np.int64),
    )


class FusedEvaluation:
    """The packed data of one generator's compiled evaluation (module docstring).

    Args:
        generator: The generator; its task, platform and ``objectives`` (none: Eq. (13))
            each give their :meth:`kernel_form`.
        task_form: The task's ``(selector, rows)``, or None: its terms are handed in.
        platform_form: The platform's ``(code, columns, constants, rows)``.
        objective_forms: Each objective's ``(update, weight, parameter)``, (n,), with its
            float and integer data after them where it has any (the steering objective).
        table: The joint limits' table (4, nv) the call checks the closed form against,
            or None.
    """

    def __init__(self, generator: Generator, task_form, platform_form, objective_forms, table):
        gen, manip, model = generator, generator.manipulability, generator.model
        self.frame_id = gen.task.frame_id
        self.sample = gen.task.reference.sample
        #: The task's terms: computed in the call (its rows of the frame's position),
        #: or by the task's own compute in Python, handed in (task_form None).
        self.task = None if task_form is not None else gen.task
        self.model = model
        self.selector: Any
        self.selector, rows = task_form or (None, np.arange(gen.m))
        code, columns, constants, pfaffian = platform_form
        nv, m, k, n = gen.nv, gen.m, gen.k, len(objective_forms)
        self.nv, self.m, self.k, self.n = nv, m, k, n
        float_data, int_data, data_bounds = _objective_data(objective_forms)
        int_parts = [
            np.asarray(rows, dtype=np.int64),
            manip._arm64,
            manip._rows64,
            manip._chain_in_arm,
            manip._chain_coordinates,
            np.array([f[0] for f in objective_forms], dtype=np.int64),
            np.array([f[1] for f in objective_forms], dtype=np.int64),
            int_data,
            data_bounds,
        ]
        velocity_gains = [o.velocity_gain for o in gen.kernel_objectives() or ()]
        self.checks_limits = table is not None
        #: Whether an objective is the steering one (it reads the task frame's origin).
        self.steers = any(f[0] == kernels.UPDATE_STEERING for f in objective_forms)
        float_parts = [
            np.array([gen._damping_sq, gen.limits_dt]),
            gen.Ll,
            gen.Lv,
            gen.Lc,
            np.array([f[2] for f in objective_forms], dtype=float),
            np.asarray(constants, dtype=float),
            np.asarray(pfaffian, dtype=float),  # the constant rows (k, nv)
            np.zeros((k, nv)),  # A
            np.zeros((n, nv)),  # g_i
            np.array(velocity_gains, dtype=float).reshape(n, nv),  # d_i
            np.zeros((m, nv)),  # J
            np.zeros((0, nv)) if table is None else np.asarray(table, dtype=float),
            np.zeros(m),  # J q'
            np.zeros(m),  # task drift
            np.zeros(k),  # A' q'
            np.zeros(nv),  # q0''
            np.zeros(n),  # weights
            float_data,  # the objectives' data
            np.zeros(_work_size(gen, manip)),  # the call's scratch
        ]
        assert len(int_parts) == kernels.I_PARTS and len(float_parts) == kernels.F_PARTS
        header = np.zeros(kernels.HEADER, dtype=np.int64)
        padded = (*columns, *[0] * (kernels.H_COLUMNS - len(columns)))
        header[: kernels.H_IBOUNDS] = (nv, m, k, n, code, *padded)
        ibounds = _bounds(p.size for p in int_parts)
        header[kernels.H_IBOUNDS : kernels.H_FBOUNDS] = [kernels.HEADER + b for b in ibounds]
        fbounds = _bounds(p.size for p in float_parts)
        header[kernels.H_FBOUNDS :] = fbounds
        self.ints = np.concatenate([header, *int_parts]).astype(np.int64)
        self.floats = np.concatenate([p.ravel() for p in float_parts]).astype(float)

        def part(i: int) -> np.ndarray:
            return self.floats[fbounds[i] : fbounds[i + 1]]

        def rows_of(i: int) -> np.ndarray:
            return part(i).reshape(-1, nv)

        self.jq = part(kernels.F_JQ)  # J q' of the task rows, written by numpy each call
        self._J, self._A = rows_of(kernels.F_J), rows_of(kernels.F_A)
        self._drift, self._A_drift = part(kernels.F_DRIFT), part(kernels.F_A_DRIFT)
        self._q0 = part(kernels.F_Q0)
        #: The gains ``Ll, Lv, Lc`` (views: the compiled bounded solve reads them in place).
        self.gains = (part(kernels.F_LL), part(kernels.F_LV), part(kernels.F_LC))
        self.size = nv + 2 * m + k
        self.out = np.zeros(self.size)  # the output of the latest call
        #: Ends of q'', e, e', A q' in the output.
        self.ends = (nv, nv + m, nv + 2 * m, nv + 2 * m + k)
        self._terms = model.frame_terms_reader(self.frame_id)
        self._R = manip._base_rotation  # a view Pinocchio's updates write, or None
        self._rotation = manip._rotation

    @classmethod
    def build(cls, generator: Generator) -> FusedEvaluation | None:
        """The compiled evaluation of ``generator``, or None where a family has no
        compiled form (or the generator damps: the task-priority form stays in Python)."""
        if generator.damping > 0:
            return None
        task_form = generator.task.kernel_form()
        platform_form = generator.platform.kernel_form()
        objectives = generator.kernel_objectives()
        if objectives is None:
            return None
        objective_forms = [o.kernel_form() for o in objectives]
        if platform_form is None or None in objective_forms:
            return None
        pairs = zip(objectives, objective_forms, strict=True)
        if not all(o.varies == (form[0] != 0) for o, form in pairs):
            return None
        manipulations = {
            id(getattr(o, "manipulability", generator.manipulability)) for o in objectives
        }
        if manipulations - {id(generator.manipulability)}:
            return None  # an objective of another frame's manipulability
        steering = [
            o
            for o, form in zip(objectives, objective_forms, strict=True)
            if form[0] == kernels.UPDATE_STEERING
        ]
        if any(o.frame_id != generator.task.frame_id for o in steering):
            return None  # the steering objective reads the task frame's origin
        steered = platform_form[0] in kernels.STEERED_PLATFORMS
        target = SteeredFusedEvaluation if steered else cls
        return target(generator, task_form, platform_form, objective_forms, _table(generator))

    def __call__(
        self, t: float, q: np.ndarray, q_dot: np.ndarray, flags: int, box: Any = None
    ) -> tuple[Evaluation, int]:
        """Kinematics (Pinocchio), the reference and one compiled call: returns
        ``(evaluation, status)``, the evaluation of the closed form (no slack, no bound
        active; undefined where ``status`` is
        :data:`~mmplan.kernels.generators.STATUS_SINGULAR`: ``G`` lost rank), its arrays
        views of one new array, kept as :attr:`out` until the next call; ``flags`` those of
        :func:`~mmplan.kernels.generators.fused_evaluation`. With ``box`` (a
        :class:`~mmplan.generators.compiled_bounded.FusedBounded` of the joint limits'
        box) and ``FLAG_CHECK_LIMITS``, a closed form the limits do not admit has the box's
        QP solved in the same call (:func:`mmplan.kernels.daqp.fused_box_evaluation`:
        ``status`` ``STATUS_BOX`` plus the solve's)."""
        if self.task is None:
            J6, position, drift = self._terms(q, q_dot)
            d, d_dot, d_ddot = self.sample(t)
            J6[self.selector].dot(q_dot, out=self.jq)  # numpy's sum (BLAS), as J @ q'
        else:
            J6, position, drift, d, d_dot, d_ddot = self._given_terms(t, q, q_dot)
            flags |= kernels.FLAG_GIVEN_TASK
        out = self.out = np.empty(self.size)
        R = self._R
        if R is None:
            R = self._rotation()
        if box is None:
            status, manip, c = kernels.fused_evaluation(
                J6, position, drift, d, d_dot, d_ddot, R, q, q_dot, self.ints, self.floats, out,
                flags,
            )  # fmt: skip
        else:
            status, manip, c = box.box_evaluation(
                J6, position, drift, d, d_dot, d_ddot, R, q, q_dot, self.ints, self.floats, out,
                flags, box.lane,
            )  # fmt: skip
        a, b, e, r = self.ends
        return new_tuple(
            Evaluation, (out[:a], out[a:b], out[b:e], manip, out[e:r], c, 0.0, None)
        ), status

    def _given_terms(self, t: float, q: np.ndarray, q_dot: np.ndarray) -> tuple:
        """The arguments of the call in place of the frame's terms and the reference's, for
        a task without a compiled form (``FLAG_GIVEN_TASK``): the kinematics update and
        the task's terms as the Python path computes them (the same calls, in its
        order), the task Jacobian copied into part ``F_J``; returns ``(J6, e, J' q' -
        d'', e', frame origin or e', e')``."""
        model = self.model
        model.update(q, q_dot)
        assert self.task is not None  # only called for a task computed in Python
        ts = self.task.compute(model, q_dot, t)
        J6 = model.frame_jacobian(self.frame_id)  # the manipulability's, as the objectives'
        # the steering objective's target is the frame's origin less e (its own query)
        origin = model.frame_placement(self.frame_id).translation if self.steers else None
        self._J[:] = ts.jacobian  # a copy: the bits of the task's own J
        rate = ts.error_rate
        return J6, ts.error, ts.drift, rate, rate if origin is None else origin, rate

    def terms(self):
        """``(J, task drift, A, A' q', q0'')`` of the last call, copies (the bounded solve
        and the error messages read them)."""
        return (
            self._J.copy(),
            self._drift.copy(),
            self._A.copy(),
            self._A_drift.copy(),
            self._q0.copy(),
        )


def _work_size(generator: Generator, manip) -> int:
    """Floats of scratch of the call (part ``F_WORK``): the solve's ``Jx, rhs, G`` for
    ``m + k`` rows, then the manipulability's."""
    s, nv = generator.m + generator.k, generator.nv
    kernel = objective_kernels.manipulability_work_size
    size = getattr(kernel, "py_func", kernel)  # its Python (a plain function without the JIT)
    return s * (nv + s + 1) + size(manip._arm64.size, manip._rows64.size, manip._chain_in_arm.size)


def _table(generator: Generator) -> np.ndarray | None:
    """The joint limits' table (4, nv) where they are the generator's only limit and need
    no kinematics (the fused call then checks the closed form against them, as
    :meth:`~mmplan.limits.JointLimits.admits`), else None."""
    from ..limits import JointLimits

    limits = generator.limits
    if len(limits) != 1 or type(limits[0]) is not JointLimits or not generator._model_free:
        return None
    return limits[0].table


class SteeredFusedEvaluation(FusedEvaluation):
    """:class:`FusedEvaluation` of a steered base (car-like, Ackermann): its rows formed
    by a compiled call of their own just before the evaluation's
    (:func:`~mmplan.kernels.generators.steered_platform_rows`, the same operations), so
    that the one kernel other bases compile leaves them out."""

    def __call__(
        self, t: float, q: np.ndarray, q_dot: np.ndarray, flags: int, box: Any = None
    ) -> tuple:
        kernels.steered_platform_rows(q, q_dot, self.ints, self.floats)
        return super().__call__(t, q, q_dot, flags, box)
