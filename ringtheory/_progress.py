"""A minimal progress bar on stderr, for any long computation (no dependency).

>>> bar = Progress(0.0, 10.0, enabled=False)
>>> bar.update(5.0, step=50)
>>> bar.close(10.0, step=100)
"""
from __future__ import annotations

import sys
import time as _time

__all__ = ["Progress"]


class Progress:
    """Progress from ``t0`` to ``t1`` drawn on stderr at most every 0.25 s.

    Parameters
    ----------
    t0, t1 : float
        Start and end of the range that ``update`` reports positions in.
    enabled : bool
        False draws nothing (the calls are then free).
    width : int
        Number of characters of the bar.
    """

    def __init__(self, t0, t1, enabled, width=30):
        self.t0, self.t1 = t0, t1
        self.enabled = enabled
        self.width = width
        self.start = _time.perf_counter()
        self.last = -1.0

    def update(self, t, step, force=False):
        """Show position ``t`` after ``step`` steps (throttled unless ``force``)."""
        if not self.enabled:
            return
        now = _time.perf_counter()
        if not force and now - self.last < 0.25:
            return
        self.last = now
        frac = 1.0 if self.t1 <= self.t0 else min(1.0, (t - self.t0) / (self.t1 - self.t0))
        done = int(round(frac * self.width))
        elapsed = now - self.start
        eta = elapsed * (1 - frac) / frac if frac > 0 else float("nan")
        sys.stderr.write(f"\r[{'#' * done}{'.' * (self.width - done)}] {100 * frac:5.1f}% "
                         f"t={t:.4g} step={step} elapsed={elapsed:.1f}s eta={eta:.1f}s ")
        sys.stderr.flush()

    def close(self, t, step):
        """Draw the final position and end the line."""
        if self.enabled:
            self.update(t, step, force=True)
            sys.stderr.write("\n")
            sys.stderr.flush()
