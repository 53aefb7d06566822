"""Where a sweep's runs execute: a Dask client on a cluster, chosen by name.

:data:`BACKENDS` maps a name to a function ``(target, workers) -> context manager
yielding a Backend``:

- ``local``: a :class:`distributed.LocalCluster` on this machine, one single-threaded
  worker *process* per core (runs hold the GIL, so threads would not run in parallel),
  bound to 127.0.0.1, its dashboard on a free port of 127.0.0.1;
- ``scheduler``: an existing Dask scheduler at ``tcp://HOST:PORT`` (started by hand with
  ``dask scheduler`` / ``dask worker``, or by dask-jobqueue, dask-kubernetes ...); its
  workers must import the same mmplan and see the task file's robot files.

Every worker is warmed (:class:`mmplan.sweep.worker.WarmUp`) before the first run.
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

from ..exceptions import SweepError

#: Seconds to wait for an existing scheduler to answer, and for its first worker.
CONNECT_TIMEOUT_S = 10.0


#: Dask settings of the local cluster: no statistical profiler on the workers (its
#: thread takes the GIL from the run every 10 ms to sample its stack); the scheduler
#: gives each worker up to two tasks at a time (``worker-saturation`` 2, Dask's default
#: 1.1 gives one per single-threaded worker), so a worker finishing a task starts the
#: next one at once instead of idling for the round trip to the scheduler (a sweep of
#: short runs: about half its overhead a point, ``sweep.overhead_per_point_ms``).
LOCAL_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.scheduler.worker-saturation": 2.0,
}


@dataclass
class Backend:
    """A connected Dask client and what to tell the user about it."""

    client: Any
    description: str
    dashboard: str | None


def machine_cores() -> int:
    """Cores this process may run on (``sched_getaffinity``, else ``cpu_count``)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@contextlib.contextmanager
def local_cluster(target: str | None, workers: int | None) -> Iterator[Backend]:
    """A LocalCluster of ``workers`` processes (default :func:`machine_cores`)."""
    import dask
    from distributed import Client, LocalCluster

    count = workers or machine_cores()
    with (
        dask.config.set(LOCAL_CONFIG),
        LocalCluster(
            n_workers=count,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",
            silence_logs=logging.CRITICAL,  # a worker outliving the scheduler at exit logs
            # a heartbeat traceback; errors of runs come back as rows, not logs
        ) as cluster,
        Client(cluster) as client,
    ):
        noun = "process" if count == 1 else "processes"
        yield Backend(client, f"LocalCluster, {count} worker {noun}", _dashboard(client))


@contextlib.contextmanager
def existing_scheduler(target: str | None, workers: int | None) -> Iterator[Backend]:
    """A client of the scheduler at ``target``; fails (SweepError) when none answers or
    it has no worker within :data:`CONNECT_TIMEOUT_S`."""
    from distributed import Client

    if workers is not None:
        raise SweepError(
            "--workers applies to the local cluster; an existing scheduler has its own"
        )
    try:
        client = Client(target, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SweepError(f"--scheduler {target}: no Dask scheduler answers ({exc})") from None
    try:
        try:
            client.wait_for_workers(1, timeout=CONNECT_TIMEOUT_S)
        except TimeoutError:
            raise SweepError(
                f"--scheduler {target}: the scheduler has no worker after {CONNECT_TIMEOUT_S:g} s"
            ) from None
        count = len(client.scheduler_info(n_workers=-1)["workers"])
        yield Backend(client, f"scheduler {target}, {count} worker(s)", _dashboard(client))
    finally:
        client.close()


def _dashboard(client: Any) -> str | None:
    """The dashboard link when the scheduler serves one (it needs bokeh)."""
    services = client.scheduler_info().get("services", {})
    return client.dashboard_link if "dashboard" in services else None


BACKENDS: dict[str, Callable[[str | None, int | None], Any]] = {
    "local": local_cluster,
    "scheduler": existing_scheduler,
}


def open_backend(scheduler: str | None, workers: int | None):
    """The backend of ``--scheduler`` (None: a local cluster) as a context manager."""
    if workers is not None and workers < 1:
        raise SweepError(f"--workers must be >= 1, got {workers}")
    return BACKENDS["local" if scheduler is None else "scheduler"](scheduler, workers)


def warm_workers(client: Any, text: str, task_path: str | None) -> None:
    """Register the warm-up plugin on every worker (now and joining later); returns when
    the workers present have run it."""
    from .plugin import WarmUpPlugin

    client.register_plugin(WarmUpPlugin(text, task_path), name=WarmUpPlugin.name)
