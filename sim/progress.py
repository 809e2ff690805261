"""A one-line progress bar on stderr, only when it is a terminal."""

from __future__ import annotations

import sys
import time


class Progress:
    """Progress of simulated time, redrawn at most every ``interval`` s of wall time.

    Args:
        total: Simulated duration [s].
        stream: Output stream (default ``sys.stderr``).
        enabled: None: only if ``stream`` is a TTY.
        interval: Minimum wall time between redraws [s].
    """

    def __init__(self, total: float, stream=None, enabled: bool | None = None,
                 interval: float = 0.25):
        self.total = float(total)
        self.stream = sys.stderr if stream is None else stream
        if enabled is None:
            isatty = getattr(self.stream, "isatty", None)
            enabled = bool(isatty and isatty())
        self.enabled = enabled
        self.interval = interval
        self._t0 = time.perf_counter()
        self._last = -1e9

    def update(self, t: float, force: bool = False) -> None:
        """Redraw for simulated time ``t``."""
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self._last < self.interval:
            return
        self._last = now
        frac = min(max(t / self.total, 0.0), 1.0) if self.total > 0 else 1.0
        width = 30
        fill = int(round(frac * width))
        wall = now - self._t0
        rate = t / wall if wall > 0 else 0.0
        self.stream.write(f"\rsim {t:7.2f}/{self.total:.2f} s [{'#' * fill}{'.' * (width - fill)}]"
                          f" {100 * frac:3.0f}%  {rate:5.2f}x real time")
        self.stream.flush()

    def close(self, t: float) -> None:
        """Final redraw and newline."""
        if self.enabled:
            self.update(t, force=True)
            self.stream.write("\n")
            self.stream.flush()
