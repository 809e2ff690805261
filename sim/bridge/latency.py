"""``RoundTrips``: the round-trip times of the bridge, and their median, p99 and jitter.

A round trip is the wall time from publishing the state of tick ``k`` to receiving the
command that answers tick ``k`` (the transport both ways plus the controller's tick).
"""

from __future__ import annotations

import numpy as np


class RoundTrips:
    """Send times of the recent ticks and the measured round trips [s]."""

    def __init__(self, ring: int = 4096):
        self._sent = np.full(ring, np.nan)
        self._tick = np.full(ring, -1, dtype=np.int64)
        self.rtt_s: list[float] = []

    def sent(self, tick: int, wall_s: float) -> None:
        """Tick ``tick``'s state was published at ``wall_s`` (``time.perf_counter``)."""
        i = tick % len(self._sent)
        self._sent[i], self._tick[i] = wall_s, tick

    def answered(self, tick: int, wall_s: float) -> float | None:
        """The round trip of a command answering ``tick`` (None: too old to know)."""
        i = tick % len(self._sent)
        if self._tick[i] != tick:
            return None
        rtt = wall_s - float(self._sent[i])
        self.rtt_s.append(rtt)
        return rtt

    def summary(self) -> dict:
        """``{"n", "median_ms", "p99_ms", "jitter_ms" (std), "max_ms"}`` (NaN when none)."""
        x = np.asarray(self.rtt_s) * 1e3
        if x.size == 0:
            return {"n": 0, "median_ms": float("nan"), "p99_ms": float("nan"),
                    "jitter_ms": float("nan"), "max_ms": float("nan")}
        return {"n": int(x.size), "median_ms": float(np.median(x)),
                "p99_ms": float(np.percentile(x, 99)), "jitter_ms": float(np.std(x)),
                "max_ms": float(x.max())}

    def line(self) -> str:
        """One line: ``round trip median 0.31 ms, p99 0.92 ms, jitter (std) 0.12 ms``."""
        s = self.summary()
        return (f"round trip median {s['median_ms']:.3f} ms, p99 {s['p99_ms']:.3f} ms, "
                f"jitter (std) {s['jitter_ms']:.3f} ms over {s['n']} commands")
