"""One compiled call per generator evaluation (:func:`mmplan.kernels.generators.fused_evaluation`).

A :class:`FusedEvaluation` is built once per generator, where every family in the
evaluation has a compiled form (the task :meth:`~mmplan.tasks.Task.kernel_form`, the
platform :meth:`~mmplan.platforms.PlatformConstraint.kernel_form`, each objective
:meth:`~mmplan.objectives.Objective.kernel_form`) and the generator has no damping; the
families hand it their data then, packed into four preallocated arrays:

- ``ints`` (int64): the header of :mod:`mmplan.kernels.generators` (``nv, m, k, n``, the
  manipulability's sizes, the platform's ``theta`` and wheel columns), then the task
  rows (m), the arm coordinates (r), the manipulability rows, the chain's columns and
  coordinates, each objective's update code and weight code (n each);
- ``params`` (float64): the wheel signs, ``r / 2``, ``lambda^2``, ``Ll, Lv, Lc`` and each
  objective's weight parameter;
- ``mats`` (float64, rows of nv): the constant Pfaffian rows (k), the Pfaffian matrix of
  the evaluation (k), the objectives' ``g_i`` (n) and ``d_i`` (n), the task Jacobian (m);
- ``work`` (float64): ``J q'`` (m), the task drift (m), ``A' q'`` (k), ``q0''`` (nv), the
  weights (n).

Per evaluation, Python runs Pinocchio (one kinematics pass, then the frame's Jacobian,
placement and drift read from its data: :meth:`mmplan.model.RobotModel.frame_terms`),
samples the reference, forms ``J q'`` with numpy (BLAS's order of the sum, as the task's
``J @ q'``: the plan keeps its bits), and makes one call.
Anything without a compiled form keeps the Python path of :class:`~mmplan.generators.Generator`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..kernels import generators as generator_kernels

Generator = Any  # mmplan.generators.Generator (not imported: it imports this module)


class FusedEvaluation:
    """The packed data of one generator's compiled evaluation (module docstring).

    Args:
        generator: The generator; its task, platform and ``objectives`` (none: Eq. (13))
            each give their :meth:`kernel_form`.
        task_form: The task's ``(selector, rows)``.
        platform_form: The platform's ``(theta, right, left, s1, s2, half_r, rows)``.
        objective_forms: Each objective's ``(update, weight, parameter)``, (n,).
    """

    def __init__(self, generator: Generator, task_form, platform_form, objective_forms):
        gen = generator
        manip = gen.manipulability
        self.model = gen.model
        self.task = gen.task
        self.frame_id = gen.task.frame_id
        self.reference = gen.task.reference
        self.manipulability = manip
        self.selector, rows = task_form
        theta, right, left, s1, s2, half_r, pfaffian = platform_form
        nv, m, k, n = gen.nv, gen.m, gen.k, len(objective_forms)
        self.nv, self.m, self.k, self.n = nv, m, k, n
        arm, mrows = manip._arm64, manip._rows64
        chain, chain_coordinates = manip._chain_in_arm, manip._chain_coordinates
        header = np.zeros(generator_kernels.HEADER, dtype=np.int64)
        header[:] = (nv, m, k, n, arm.size, mrows.size, chain.size, theta, right, left)
        self.ints = np.concatenate(
            [
                header,
                np.asarray(rows, dtype=np.int64),
                arm,
                mrows,
                chain,
                chain_coordinates,
                np.array([f[0] for f in objective_forms], dtype=np.int64),
                np.array([f[1] for f in objective_forms], dtype=np.int64),
            ]
        ).astype(np.int64)
        self.params = np.concatenate(
            [
                [s1, s2, half_r, gen._damping_sq],
                gen.Ll,
                gen.Lv,
                gen.Lc,
                np.array([f[2] for f in objective_forms], dtype=float),
            ]
        ).astype(float)
        self.mats = np.zeros((2 * k + 2 * n + m, nv))
        self.mats[:k] = pfaffian
        velocity_gains = [o.velocity_gain for o in gen.kernel_objectives() or ()]
        if velocity_gains:
            self.mats[2 * k + n : 2 * k + 2 * n] = velocity_gains
        self.work = np.zeros(2 * m + k + nv + n)
        self.jq = self.work[:m]  # J q' of the task rows, written by numpy each call
        self.size = nv + 2 * m + k + 2
        self.out = np.zeros(self.size)  # the output of the latest call
        #: Ends of q'', e, e', A q' in the output.
        self.ends = (nv, nv + m, nv + 2 * m, nv + 2 * m + k)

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
        if task_form is None or platform_form is None or None in objective_forms:
            return None
        pairs = zip(objectives, objective_forms, strict=True)
        if not all(o.varies == (form[0] != 0) for o, form in pairs):
            return None
        manipulations = {
            id(getattr(o, "manipulability", generator.manipulability)) for o in objectives
        }
        if manipulations - {id(generator.manipulability)}:
            return None  # an objective of another frame's manipulability
        return cls(generator, task_form, platform_form, objective_forms)

    def __call__(self, t: float, q: np.ndarray, q_dot: np.ndarray, record: bool) -> tuple:
        """Kinematics (Pinocchio), the reference and one compiled call: returns
        ``(q'', e, e', A q', v, c, ok)``, the arrays views of one new array, kept as
        :attr:`out` until the next call (``ok`` False: ``G`` lost rank)."""
        J6, position, drift = self.model.frame_terms(q, q_dot, self.frame_id)
        d, d_dot, d_ddot = self.reference.sample(t)
        np.dot(J6[self.selector], q_dot, out=self.jq)  # numpy's sum, as the task's J @ q'
        out = self.out = np.empty(self.size)
        ok = generator_kernels.fused_evaluation(
            J6,
            self.jq,
            position,
            drift,
            d,
            d_dot,
            d_ddot,
            self.manipulability._rotation(),
            q,
            q_dot,
            self.ints,
            self.params,
            self.mats,
            self.work,
            out,
            record,
        )
        a, b, c, e = self.ends
        return out[:a], out[a:b], out[b:c], out[c:e], float(out[e]), float(out[e + 1]), ok

    def terms(self):
        """``(J, task drift, A, A' q', q0'')`` of the last call, copies (the bounded solve
        and the error messages read them)."""
        k, n, m, nv = self.k, self.n, self.m, self.nv
        J = self.mats[2 * k + 2 * n : 2 * k + 2 * n + m].copy()
        work = self.work
        return (
            J,
            work[m : 2 * m].copy(),
            self.mats[k : 2 * k].copy(),
            work[2 * m : 2 * m + k].copy(),
            work[2 * m + k : 2 * m + k + nv].copy(),
        )
