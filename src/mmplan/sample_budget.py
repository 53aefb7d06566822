"""The samples a run may hold: ``simulation.duration / dt`` checked against the memory
of its :class:`~mmplan.result.Result`, when the planner is built (before anything runs).

A leaf module (no numpy), so that building a planner (``mmplan validate``) needs none of
the recording loop's modules (:mod:`mmplan.recorder`)."""

from __future__ import annotations

from .exceptions import ConfigError

#: Largest sampled trajectory a run may hold in memory [bytes].
MAX_RESULT_BYTES = 4 * 2**30

#: Most samples a run may hold: its trajectory.csv (about 0.5 kB a sample for the paper
#: robot), figures and animation stay within a few GiB of memory and disk.
MAX_SAMPLES = 2_000_000


def check_samples(duration: float, dt: float, nv: int, task_dim: int, path: str | None) -> None:
    """A ConfigError under ``simulation.dt`` when ``dt`` [s] exceeds the ``duration`` [s] or
    the run would hold more than :data:`MAX_SAMPLES` samples or :data:`MAX_RESULT_BYTES`
    (``nv`` coordinates and ``task_dim`` task rows a sample)."""
    if dt > duration:
        raise ConfigError(f"dt = {dt} exceeds duration = {duration}", path, "simulation.dt")
    steps = duration / dt  # a float: inf for dt = 1e-300 and duration = 1e300
    stored = (steps + 1) * (3 * nv + 3 * task_dim + 3) * 8  # bytes of the Result
    if stored > MAX_RESULT_BYTES or steps + 1 > MAX_SAMPLES:
        raise ConfigError(
            f"duration / dt = {steps:.3g} steps would need {stored / 2**30:.3g} GiB "
            f"of samples (at most {MAX_SAMPLES:.3g} samples and "
            f"{MAX_RESULT_BYTES / 2**30:.0f} GiB): use a larger dt or a shorter duration",
            path,
            "simulation.dt",
        )
