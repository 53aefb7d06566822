"""The Dask worker plugin that warms a worker (imports ``distributed``: import this
module only where a sweep runs)."""

from __future__ import annotations

from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

from .worker import warm_up


class WarmUpPlugin(WorkerPlugin):
    """:func:`mmplan.sweep.worker.warm_up` on each worker as it starts (and on workers
    that join later), so a worker's first run is as fast as its last: the kernels are
    loaded from numba's cache and the robot model is built before any timed run."""

    name = "mmplan-warm-up"

    def __init__(self, text: str, task_path: str | None):
        self.text = text
        self.task_path = task_path

    def setup(self, worker: Any) -> None:
        try:
            warm_up(self.text, self.task_path)
        except Exception:  # noqa: S110 (the point's own run reports the error as its row)
            pass
