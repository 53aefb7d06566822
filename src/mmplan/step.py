"""Step API for control loops: build once, then one call per control period.

A :class:`Controller` wraps a generator (Eq. (13) or Eq. (20)) that was built once, from a
task file or from Python objects. :meth:`Controller.step` returns the commanded
acceleration ``q''`` at the measured state; :meth:`Controller.advance` also integrates it
over ``dt`` (sampled-data hold or RK4), with exactly the arithmetic of
:func:`mmplan.integrators.integrate`, so a loop of ``advance`` reproduces
:meth:`mmplan.Planner.run` sample by sample. Nothing is parsed or rebuilt per call: the
model, its Pinocchio data, the task, platform and generator buffers are reused.

Example, a 100 Hz loop on the paper's robot (simulated: the state is integrated here;
on a robot, ``q, q_dot`` come from the encoders and ``controller.step`` gives ``q''``)::

    from mmplan.step import Controller

    controller = Controller.from_task_file("configs/paper_eq20.yaml")
    q, q_dot = controller.initial_state()
    for k in range(3000):                                   # 30 s at dt = 0.01 s
        result = controller.advance(k * controller.dt, q, q_dot)  # sampled-data hold
        q, q_dot = result.state                  # result.q_ddot: the command sent
"""

from __future__ import annotations

import math
import os
from typing import NamedTuple

import numpy as np

from .config import LoadedTaskFile, load_task_file
from .exceptions import DimensionError, MmplanError
from .generators import GENERATORS, Evaluation, Gains, Generator
from .integrators import RK4, RollingProjection, check_state, sampled_step
from .kernels import integrators as integrator_kernels
from .limits import StepConstraints
from .model import RobotModel
from .planner import Planner
from .platforms import PlatformConstraint
from .tasks import Task

#: Integration modes of :meth:`Controller.advance` (the fixed-step ones of ``integrate``).
STEP_METHODS = ("sampled", "rk4")


class StepResult(NamedTuple):
    """One control period: the state after ``dt`` and the evaluation at its start.

    Attributes:
        q, q_dot: State at ``t + dt``, shape (nv,) [coordinate units, /s].
        q_ddot: Commanded acceleration at ``t`` (nv,) [/s^2], ``evaluation.q_ddot``.
        evaluation: Everything the generator computed at ``(t, q, q')``: error, error
            rate, manipulability, constraint residual ``A q'``, switching value ``c``.
    """

    q: np.ndarray
    q_dot: np.ndarray
    q_ddot: np.ndarray
    evaluation: Evaluation

    @property
    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """``(q, q')`` at ``t + dt``."""
        return self.q, self.q_dot


class Controller:
    """Online use of a generator: ``step(t, q, q_dot) -> q''``.

    Args:
        generator: A built :class:`~mmplan.generators.PseudoInverse` (Eq. (13)) or
            :class:`~mmplan.generators.VibrationReduction` (Eq. (20)), with its limits.
        dt: Default control period for :meth:`advance` [s] (None: pass it per call).
        method: Default integration of :meth:`advance`: ``sampled`` (acceleration held
            over ``dt``, what a real loop does) or ``rk4``.
        max_speed: :meth:`advance` raises :class:`~mmplan.exceptions.Diverged` when the
            next state is not finite or some ``|q'_i|`` exceeds it.
        q0, q_dot0: Initial state, returned by :meth:`initial_state` (default zeros).

    Inputs are checked on every call (shape ``(nv,)``, finite values, finite ``t``) and
    raise :class:`~mmplan.exceptions.DimensionError` / :class:`MmplanError` naming the
    argument; float64 arrays of the right shape pass without a copy.
    """

    def __init__(
        self,
        generator: Generator,
        dt: float | None = None,
        method: str = "sampled",
        max_speed: float = 1e3,
        q0: np.ndarray | None = None,
        q_dot0: np.ndarray | None = None,
    ):
        if method not in STEP_METHODS:
            raise MmplanError(f"unknown step method '{method}', expected one of {STEP_METHODS}")
        if dt is not None and not (math.isfinite(dt) and dt > 0):
            raise MmplanError(f"dt must be a positive number of seconds, got {dt}")
        self.generator = generator
        self.model = generator.model
        self.nv = generator.nv
        self.dt = dt
        self.method = method
        self.max_speed = float(max_speed)
        self._shape = (self.nv,)
        self._q0 = np.zeros(self.nv) if q0 is None else self._vector(q0, "q0")
        self._q_dot0 = np.zeros(self.nv) if q_dot0 is None else self._vector(q_dot0, "q_dot0")
        #: ``rk4`` steps that used the bounded solve end with ``q'`` corrected onto the
        #: null space of ``A(q)``, as in a run; ``projection.last_correction`` is the
        #: latest step's ``||dq'||`` (None: no limits, never corrected)
        self.projection = RollingProjection.of(generator)
        self._rk4 = RK4(self.nv)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_planner(cls, planner, method: str | None = None) -> Controller:
        """Reuse a :class:`~mmplan.Planner`'s generator, period, integrator (``sampled``
        or ``rk4``; ``adaptive`` planners step with ``rk4``), speed bound, initial state."""
        if method is None:
            method = planner.integrator if planner.integrator in STEP_METHODS else "rk4"
        return cls(
            planner.generator, planner.dt, method, planner.max_speed, planner.q0, planner.q_dot0
        )

    @classmethod
    def from_task_file(
        cls, source: str | os.PathLike[str] | LoadedTaskFile, method: str | None = None
    ) -> Controller:
        """Build from a task file (path, or an already loaded :class:`LoadedTaskFile`);
        errors are the task file's ConfigErrors."""
        loaded = source if isinstance(source, LoadedTaskFile) else load_task_file(source)
        return cls.from_planner(Planner.from_task_file(loaded), method)

    @classmethod
    def from_objects(
        cls,
        model: RobotModel,
        task: Task,
        platform: PlatformConstraint,
        generator: str = "eq20",
        gains: Gains | None = None,
        dt: float | None = None,
        method: str = "sampled",
        **generator_options,
    ) -> Controller:
        """Build the generator ``generator`` (``eq13`` / ``eq20``) from Python objects;
        ``generator_options`` go to its constructor (``damping``, ``arm_indices``,
        ``gamma``, ``weights``, ``limits``)."""
        if generator not in GENERATORS:
            raise MmplanError(
                f"unknown generator '{generator}', expected one of {sorted(GENERATORS)}"
            )
        built = GENERATORS[generator](model, task, platform, gains=gains, **generator_options)
        return cls(built, dt, method)

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Copies of the initial ``(q, q')`` (from the task file, else zeros)."""
        return self._q0.copy(), self._q_dot0.copy()

    # ------------------------------------------------------------------ per call
    def _vector(self, x, name: str) -> np.ndarray:
        if type(x) is not np.ndarray or x.dtype != np.float64 or x.shape != self._shape:
            try:
                x = np.asarray(x, dtype=float)
            except (TypeError, ValueError):
                raise MmplanError(f"{name} must be an array of {self.nv} numbers") from None
            if x.shape != self._shape:
                raise DimensionError(name, self._shape, x.shape)
        return x

    def _checked(self, t, q, q_dot) -> tuple[float, np.ndarray, np.ndarray]:
        q = self._vector(q, "q")
        q_dot = self._vector(q_dot, "q_dot")
        try:
            t = float(t)
        except (TypeError, ValueError):
            raise MmplanError(f"t must be a number of seconds, got {t!r}") from None
        if not (math.isfinite(t) and integrator_kernels.all_finite(q, q_dot)):
            for name, value in (("t", t), ("q", q), ("q_dot", q_dot)):
                if not np.all(np.isfinite(value)):
                    raise MmplanError(f"{name} is not finite: {value}")
        return t, q, q_dot

    def set_obstacle_pose(self, name: str, xyz, rpy=(0.0, 0.0, 0.0)) -> None:
        """Move obstacle ``name`` of the task's collision limit to the world pose ``xyz``
        [m], ``rpy`` [rad] (a moving obstacle seen by a camera); the next :meth:`step`,
        :meth:`evaluate` or :meth:`advance` keeps clear of it there. Raises
        CollisionError for an unknown obstacle or a plane, MmplanError without a
        collision limit."""
        moved = [lim.set_obstacle_pose(name, xyz, rpy) for lim in self.generator.limits]
        if not any(moved):
            raise MmplanError("the controller has no collision limit (no obstacle to move)")

    def _constraints(self, q, q_dot, dt: float | None) -> StepConstraints | None:
        """The step constraints of the generator's limits for a step of ``dt`` from
        ``(q, q')`` (the generator's ``limits_dt`` when None); None without limits."""
        return self.generator.step_constraints(q, q_dot, dt)

    def evaluate(self, t: float, q, q_dot) -> Evaluation:
        """The generator's full evaluation at ``(t, q, q')`` (acceleration, error, ...);
        with limits, those of a step of the controller's ``dt``."""
        t, q, q_dot = self._checked(t, q, q_dot)
        return self.generator.evaluate(t, q, q_dot, self._constraints(q, q_dot, self.dt))

    def step(self, t: float, q, q_dot) -> np.ndarray:
        """Commanded acceleration ``q''`` at time ``t`` [s] and state ``(q, q')``, each
        shape (nv,); a new array. Raises SingularityError if ``[J; A]`` lost rank.
        With limits (``generator.limits``), ``q''`` held over the controller's ``dt``
        keeps every one of them (joint limits: every joint within its range and velocity
        limit, viability bounds, :mod:`mmplan.limits`)."""
        t, q, q_dot = self._checked(t, q, q_dot)
        return self.generator.evaluate(t, q, q_dot, self._constraints(q, q_dot, self.dt)).q_ddot

    def advance(
        self, t: float, q, q_dot, dt: float | None = None, method: str | None = None
    ) -> StepResult:
        """Evaluate at ``(t, q, q')`` and integrate over ``dt`` (default: the
        controller's): ``sampled`` holds ``q''`` (one evaluation), ``rk4`` takes three
        more evaluations inside the period. The arithmetic is that of
        :func:`~mmplan.integrators.integrate`, limits included (every stage uses the
        step constraints of the step from ``(q, q')``, computed once; an ``rk4`` step
        that used the bounded solve ends with ``q'`` corrected onto the null space of
        ``A(q)``, :attr:`projection`)."""
        t, q, q_dot = self._checked(t, q, q_dot)
        dt = self.dt if dt is None else dt
        if dt is None or not (math.isfinite(dt) and dt > 0):
            raise MmplanError(f"dt must be a positive number of seconds, got {dt}")
        method = self.method if method is None else method
        if method not in STEP_METHODS:
            raise MmplanError(f"unknown step method '{method}', expected one of {STEP_METHODS}")
        generator = self.generator
        projection = self.projection if method == "rk4" else None
        if projection is not None:
            projection.begin()
        step = self._constraints(q, q_dot, dt)
        ev = generator.evaluate(t, q, q_dot, step)
        if method == "sampled":
            q_next, q_dot_next = sampled_step(q, q_dot, ev.q_ddot, dt)
        else:

            def acceleration(ts: float, qs: np.ndarray, vs: np.ndarray) -> np.ndarray:
                return generator.acceleration(ts, qs, vs, step)

            q_next, v_step, within = self._rk4.step(
                acceleration, t, q, q_dot, dt, ev.q_ddot, self.max_speed
            )
            q_dot_next = v_step if projection is None else projection.end(q_next, v_step)
            if within and q_dot_next is v_step:
                return StepResult(q_next, q_dot_next, ev.q_ddot, ev)
        check_state(t + dt, q_next, q_dot_next, self.max_speed)
        return StepResult(q_next, q_dot_next, ev.q_ddot, ev)


__all__ = ["STEP_METHODS", "Controller", "StepResult"]
