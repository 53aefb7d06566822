"""Base class of the limits family: what a limit asks of the acceleration ``q''`` over
one step, and how the asks of several limits combine.

A limit sees the state at the start of the step actually integrated, ``(q, q')``, and
the step's length ``dt`` [s], and returns a :class:`StepConstraints`: an optional box
``lower <= q'' <= upper`` (nv,) and optional general rows ``row_lower <= G q'' <=
row_upper`` (``G`` (r, nv), ``r`` free to change from step to step, 0 when nothing
applies). Every acceleration profile that keeps them over the step must keep the limit
at the step's end and leave a way to keep it for the whole future (viability).

The generator (:class:`mmplan.generators.Generator`) computes its closed form first and
returns it, bit for bit, when it satisfies every box and row; otherwise it solves the
bounded least-squares problem of :mod:`mmplan.limits.bounded_solve`, in which limit
boxes and rows are hard (never relaxed). A new kind of limit is one subclass in a file
of this package plus one line in :data:`mmplan.limits.LIMITS`.
"""

from __future__ import annotations

import abc
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from ..model import RobotModel


class StepConstraints(NamedTuple):
    """What limits ask of ``q''`` [coordinate unit / s^2] over one step.

    Attributes:
        lower, upper: Box ``lower <= q'' <= upper``, (nv,) each, ``-inf`` / ``inf``
            where a coordinate is free; both None: no box.
        G: General rows (r, nv); None: no rows.
        row_lower, row_upper: ``row_lower <= G q'' <= row_upper``, (r,) each, ``-inf`` /
            ``inf`` on the open side of a one-sided row (None: that whole side is open).

    A one-sided row ``g^T q'' >= h`` (a distance kept from an obstacle, say) is
    ``StepConstraints(G=g[None], row_lower=np.array([h]))``; no rows at all this step is
    ``StepConstraints()`` (or ``G`` of shape (0, nv)).
    """

    lower: np.ndarray | None = None
    upper: np.ndarray | None = None
    G: np.ndarray | None = None
    row_lower: np.ndarray | None = None
    row_upper: np.ndarray | None = None

    @property
    def rows(self) -> int:
        """Number of general rows ``r``."""
        return 0 if self.G is None else int(self.G.shape[0])


class LimitRecording(abc.ABC):
    """What a limit records of a run, one sample at a time, for one field of the
    :class:`~mmplan.result.Result` (``field``): read-only, it never feeds the plan."""

    field: str

    @abc.abstractmethod
    def sample(self, k: int, t: float, q_dot: np.ndarray, evaluation: Any) -> None:
        """Store sample ``k`` at ``t`` [s] from the limit's rows of that sample and the
        generator's ``evaluation`` there."""

    @abc.abstractmethod
    def result(self, count: int) -> Any:
        """The field's value for the first ``count`` samples."""


class Limit(abc.ABC):
    """A restriction of the acceleration a generator may command over one step.

    Subclasses implement :meth:`constraints`; :meth:`from_config` builds one from a task
    file (default: never, the limit is built in Python only).
    """

    @abc.abstractmethod
    def constraints(
        self, model: RobotModel, q: np.ndarray, q_dot: np.ndarray, dt: float
    ) -> StepConstraints:
        """What a step of ``dt`` [s] from ``(q, q')`` (nv,) asks of ``q''``; new arrays.
        May update ``model``'s kinematics (the generator updates it again before it
        evaluates)."""

    #: True when :meth:`constraints` neither reads nor updates the model, so that the
    #: generator may ask :meth:`admits` after its closed form instead of computing the
    #: constraints first.
    model_free: bool = False

    @property
    def restricts(self) -> bool:
        """False when the limit can never ask anything (the generator drops it)."""
        return True

    def admits(self, q: np.ndarray, q_dot: np.ndarray, dt: float, q_ddot: np.ndarray) -> bool:
        """True when ``q''`` (nv,) keeps what :meth:`constraints` would ask of a step of
        ``dt`` [s] from ``(q, q')``, exactly as checking those constraints would say
        (default: computes them; a ``model_free`` limit may check without building
        them)."""
        step = _complete(self.constraints(None, q, q_dot, dt), q.size)  # type: ignore[arg-type]
        ok = step.lower is None or bool(np.all((step.lower <= q_ddot) & (q_ddot <= step.upper)))
        if ok and step.rows:
            g = step.G @ q_ddot
            ok = bool(np.all((step.row_lower <= g) & (g <= step.row_upper)))
        return ok

    def check_initial(self, q: np.ndarray, q_dot: np.ndarray, path: str | None = None) -> list:
        """Notes on the initial state ``(q, q')`` (nv,); raises ConfigError where the
        limit cannot start from it (default: nothing to say)."""
        return []

    def set_obstacle_pose(self, name: str, xyz, rpy=(0.0, 0.0, 0.0)) -> bool:
        """Move the world obstacle ``name`` to ``xyz`` [m], ``rpy`` [rad] from the next
        step on; False when the limit keeps clear of no obstacle (the default)."""
        return False

    def recording(self, n: int) -> LimitRecording | None:
        """What this limit records of a run of ``n`` samples, a field of the Result
        (None: nothing; the joint limits' slack and active bounds are the generator's)."""
        return None

    @classmethod
    def from_config(cls, model: RobotModel, cfg: Any, **context: Any) -> Limit | None:
        """The limit a task file asks for (``cfg``: the whole validated task file), or
        None. ``context`` carries what the planner knows beyond the file (``path``,
        ``free``: coordinates without limits, ``ranges``: platform position ranges);
        a limit takes what it needs and ignores the rest."""
        return None


def _full(value: np.ndarray | None, size: int, fill: float) -> np.ndarray:
    return np.full(size, fill) if value is None else np.asarray(value, dtype=float)


def _complete(part: StepConstraints, nv: int) -> StepConstraints:
    """``part`` with the open sides of its box and rows filled with ``-inf`` / ``inf``
    (itself when nothing is open) and no empty row block."""
    if part.G is None and part.lower is not None and part.upper is not None:
        return part  # a box alone: the joint limits' case
    box = part.lower is None and part.upper is None
    rows = part.rows == 0 or (part.row_lower is not None and part.row_upper is not None)
    if (
        (box or (part.lower is not None and part.upper is not None))
        and rows
        and (part.G is None or part.rows)
    ):
        return part
    lower = upper = None
    if not box:
        lower, upper = _full(part.lower, nv, -np.inf), _full(part.upper, nv, np.inf)
    if not part.rows:
        return StepConstraints(lower, upper)
    r = part.rows
    return StepConstraints(
        lower, upper, part.G, _full(part.row_lower, r, -np.inf), _full(part.row_upper, r, np.inf)
    )


def combine(parts: Sequence[StepConstraints], nv: int) -> StepConstraints:
    """One :class:`StepConstraints` for several limits: boxes intersect (largest lower,
    smallest upper), rows stack, open sides become ``-inf`` / ``inf``. Where two boxes
    leave no acceleration (``lower > upper``), the earlier limit's box is kept (each box
    already moves away from its own limit there). A single complete part is returned as
    it is."""
    if len(parts) == 1:
        return _complete(parts[0], nv)
    lower = upper = None
    blocks, lows, highs = [], [], []
    for part in parts:
        if part.lower is not None or part.upper is not None:
            lo, hi = _full(part.lower, nv, -np.inf), _full(part.upper, nv, np.inf)
            if lower is None or upper is None:
                lower, upper = lo.copy(), hi.copy()
            else:
                new_lo, new_hi = np.maximum(lower, lo), np.minimum(upper, hi)
                empty = new_lo > new_hi
                lower = np.where(empty, lower, new_lo)
                upper = np.where(empty, upper, new_hi)
        if part.rows:
            blocks.append(np.asarray(part.G, dtype=float))
            lows.append(_full(part.row_lower, part.rows, -np.inf))
            highs.append(_full(part.row_upper, part.rows, np.inf))
    if not blocks:
        return StepConstraints(lower, upper)
    return StepConstraints(
        lower, upper, np.vstack(blocks), np.concatenate(lows), np.concatenate(highs)
    )
