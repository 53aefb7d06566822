"""A progress bar for runs, drawn on a terminal's stderr and nowhere else (tqdm).

:class:`ProgressBar` is the ``progress(t, duration)`` callback of
:meth:`mmplan.planner.Planner.run`, a thin adapter over ``tqdm``: it draws only when its
stream is a terminal (``isatty()``), so redirected output, pipes, CI logs and the files
a run writes never contain it; only once a run has lasted ``delay_s`` (tqdm's
``delay``: a run that takes a moment shows nothing); and at most every
``min_interval_s`` (tqdm's ``mininterval``). tqdm is imported only when a bar is drawn.
"""

from __future__ import annotations

import sys
from typing import Any, TextIO

#: The bar's text: ``label [#########.........]  12.3/30.0 s sim  00:04``.
BAR_FORMAT = "{desc} [{bar}] {n:6.1f}/{total:.1f} s sim  {elapsed}"


class ProgressBar:
    """Simulated time [s] of a run out of its duration, redrawn in place.

    Args:
        label: What is running (a task file name).
        stream: Where to draw; default ``sys.stderr``. Nothing is drawn unless
            ``stream.isatty()`` is true and ``enabled`` is true.
        enabled: False to switch the bar off (``--quiet``).
        delay_s: Wall time [s] before the first draw.
        min_interval_s: Least wall time [s] between two draws.
        width: Characters of the bar itself.
    """

    def __init__(
        self,
        label: str,
        stream: TextIO | None = None,
        enabled: bool = True,
        delay_s: float = 0.5,
        min_interval_s: float = 0.1,
        width: int = 30,
    ):
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(enabled and callable(isatty) and isatty())
        self.delay_s = delay_s
        self.min_interval_s = min_interval_s
        self.width = width
        self._bar: Any = None

    def __call__(self, t: float, duration: float) -> None:
        """Report simulated time ``t`` [s] out of ``duration`` [s]."""
        if not self.enabled:
            return
        if self._bar is None:
            from tqdm import tqdm

            self._bar = tqdm(
                total=float(duration),
                desc=self.label,
                file=self.stream,
                delay=self.delay_s,
                mininterval=self.min_interval_s,
                miniters=0,
                bar_format=BAR_FORMAT.replace("{bar}", f"{{bar:{self.width}}}"),
                ascii=".#",
                dynamic_ncols=False,
                leave=True,
            )
        shown = min(max(float(t), 0.0), float(duration))
        self._bar.update(shown - self._bar.n)

    def close(self) -> None:
        """End the bar's line (if one was drawn) so later output starts on a new line."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> ProgressBar:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
