"""A progress bar for runs, drawn on a terminal's stderr and nowhere else.

:class:`ProgressBar` is the ``progress(t, duration)`` callback of
:meth:`mmplan.planner.Planner.run`. It draws only when its stream is a terminal
(``isatty()``), so redirected output, pipes, CI logs and the files a run writes never
contain it, and only once a run has lasted ``delay_s`` (a run that takes a moment shows
nothing).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO


class ProgressBar:
    """``label [#########.........]  12.3/30.0 s sim  4.1 s`` redrawn in place.

    Args:
        label: What is running (a task file name).
        stream: Where to draw; default ``sys.stderr``. Nothing is drawn unless
            ``stream.isatty()`` is true and ``enabled`` is true.
        enabled: False to switch the bar off (``--quiet``).
        delay_s: Wall time [s] before the first draw.
        min_interval_s: Least wall time [s] between two draws.
        width: Characters of the bar itself.
        clock: Monotonic clock [s] (injectable for tests).
    """

    def __init__(
        self,
        label: str,
        stream: TextIO | None = None,
        enabled: bool = True,
        delay_s: float = 0.5,
        min_interval_s: float = 0.1,
        width: int = 30,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(enabled and callable(isatty) and isatty())
        self.delay_s = delay_s
        self.min_interval_s = min_interval_s
        self.width = width
        self.clock = clock
        self.started = clock()
        self.last_draw: float | None = None
        self.drawn = False
        self.last_line = ""

    def __call__(self, t: float, duration: float) -> None:
        """Report simulated time ``t`` [s] out of ``duration`` [s]."""
        if not self.enabled:
            return
        now = self.clock()
        if now - self.started < self.delay_s:
            return
        if self.last_draw is not None and now - self.last_draw < self.min_interval_s:
            return
        self.last_draw = now
        self._draw(t, duration, now)

    def line(self, t: float, duration: float, elapsed: float) -> str:
        """The text of the bar at simulated time ``t`` after ``elapsed`` wall seconds."""
        fraction = min(max(t / duration, 0.0), 1.0) if duration > 0 else 1.0
        filled = int(round(fraction * self.width))
        bar = "#" * filled + "." * (self.width - filled)
        return f"{self.label} [{bar}] {t:6.1f}/{duration:.1f} s sim  {elapsed:5.1f} s"

    def _draw(self, t: float, duration: float, now: float) -> None:
        text = self.line(t, duration, now - self.started)
        pad = " " * max(len(self.last_line) - len(text), 0)
        self.stream.write("\r" + text + pad)
        self.stream.flush()
        self.last_line = text
        self.drawn = True

    def close(self) -> None:
        """End the bar's line (if one was drawn) so later output starts on a new line."""
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()
            self.drawn = False

    def __enter__(self) -> ProgressBar:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
