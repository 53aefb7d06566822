"""Parameter sweeps on Dask: many runs of one task file with some keys varied.

The data path: ``--set`` texts -> :class:`Axis` (:mod:`.axes`) -> points, each the task
file with those keys set, validated and keyed by a content hash of the resolved file
(:mod:`.points`) -> Dask tasks on a cluster (:mod:`.backends`, :data:`BACKENDS`), each
:func:`~.worker.run_point` on a warm worker -> the journal and the results table
(:mod:`.table`) -> figures of every metric against every swept key and ``report.html``
(:mod:`.figures`, :mod:`.report`).

Importing this package imports neither Dask nor pyarrow nor matplotlib: each is
imported by the function that uses it (the report is :mod:`mmplan.sweep.report`, which
imports the figure modules).
"""

from ..exceptions import SweepError
from .axes import Axis, grid_points, parse_set, random_points
from .backends import BACKENDS, open_backend
from .points import Point, build_points, content_key
from .runner import Sweep, SweepOutcome, plan_sweep, run_sweep
from .table import read_table
from .worker import run_point

__all__ = [
    "BACKENDS",
    "Axis",
    "Point",
    "Sweep",
    "SweepError",
    "SweepOutcome",
    "build_points",
    "content_key",
    "grid_points",
    "open_backend",
    "parse_set",
    "plan_sweep",
    "random_points",
    "read_table",
    "run_point",
    "run_sweep",
]
