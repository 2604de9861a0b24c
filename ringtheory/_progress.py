"""Progress on stderr for any long computation (no dependency): a bar (:class:`Progress`)
and the one status line of a ledger or sweep (:class:`StatusLine`).

On a terminal a status line rewrites itself (``\\r``, then the line cleared); on a pipe or
a file it is printed at most every :data:`PIPE_PERIOD_S` seconds.  Other messages go
through :func:`emit`, which first clears a status line drawn on the same stream.

>>> bar = Progress(0.0, 10.0, enabled=False)
>>> bar.update(5.0, step=50)
>>> bar.close(10.0, step=100)
"""
from __future__ import annotations

import sys
import time as _time

__all__ = ["PIPE_PERIOD_S", "Progress", "StatusLine", "emit", "is_tty"]

#: at most one status line per this many seconds when the stream is not a terminal
PIPE_PERIOD_S = 30.0
#: at most one redraw per this many seconds on a terminal
TTY_PERIOD_S = 0.25
_CLEAR = "\r\x1b[K"
_DRAWN = set()   # ids of the streams that show an unfinished status line now


def is_tty(stream):
    """True when ``stream`` is a terminal (a stream without ``isatty`` is not).

    >>> import io
    >>> is_tty(io.StringIO())
    False
    """
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def emit(msg, stream=None):
    """Print ``msg`` as a line of its own on ``stream`` (default stderr), clearing a status
    line drawn there first.

    >>> import sys
    >>> emit("a warning", sys.stdout)
    a warning
    """
    stream = stream or sys.stderr
    if id(stream) in _DRAWN:
        _DRAWN.discard(id(stream))
        stream.write(_CLEAR)
    print(msg, file=stream, flush=True)


class StatusLine:
    """One status line on ``stream``: rewritten in place on a terminal (at most every
    :data:`TTY_PERIOD_S` s), else a line at most every ``period_s`` seconds; ``every``
    prints each line asked for (a ``--verbose`` log).

    Examples
    --------
    >>> import io
    >>> stream = io.StringIO()
    >>> line = StatusLine(stream, period_s=30.0)
    >>> line.draw("1/3"); line.draw("2/3"); line.close("3/3")  # on a pipe: first and last
    >>> stream.getvalue().splitlines()
    ['1/3', '3/3']
    """

    def __init__(self, stream=None, *, period_s=PIPE_PERIOD_S, every=False, tty=None):
        self.stream = stream
        self.tty = is_tty(self._out) if tty is None else bool(tty)
        self.every = every
        self.period_s = TTY_PERIOD_S if self.tty else period_s
        self._last_time = -float("inf")
        self._last_text = None

    @property
    def _out(self):
        return self.stream or sys.stderr

    def draw(self, text, force=False):
        """Show ``text`` (throttled; ``force`` only redraws a terminal line at once)."""
        now = _time.perf_counter()
        if not self.every:
            if self.tty and not force and now - self._last_time < self.period_s:
                return
            if not self.tty and now - self._last_time < self.period_s:
                return
        self._last_time, self._last_text = now, text
        out = self._out
        if self.tty and not self.every:
            out.write(_CLEAR + text)
            out.flush()
            _DRAWN.add(id(out))
        else:
            emit(text, out)

    def close(self, text=None):
        """Show the final ``text`` (always) and end the line."""
        out = self._out
        if text is not None and (self.every or self.tty or text != self._last_text):
            if self.tty and not self.every:
                out.write(_CLEAR + text)
                _DRAWN.add(id(out))
            else:
                emit(text, out)
                return
        if id(out) in _DRAWN:
            _DRAWN.discard(id(out))
            out.write("\n")
            out.flush()


class Progress:
    """Progress from ``t0`` to ``t1`` on stderr: a bar rewritten in place on a terminal (at
    most every 0.25 s), a line at most every :data:`PIPE_PERIOD_S` s elsewhere.

    Parameters
    ----------
    t0, t1 : float
        Start and end of the range that ``update`` reports positions in.
    enabled : bool
        False draws nothing (the calls are then free).
    width : int
        Number of characters of the bar.
    stream : file, optional
        Where it is drawn (default stderr).
    """

    def __init__(self, t0, t1, enabled, width=30, stream=None):
        self.t0, self.t1 = t0, t1
        self.enabled = enabled
        self.width = width
        self.start = _time.perf_counter()
        self.line = StatusLine(stream) if enabled else None

    def _text(self, t, step):
        now = _time.perf_counter()
        frac = 1.0 if self.t1 <= self.t0 else min(1.0, (t - self.t0) / (self.t1 - self.t0))
        done = int(round(frac * self.width))
        elapsed = now - self.start
        eta = elapsed * (1 - frac) / frac if frac > 0 else float("nan")
        return (f"[{'#' * done}{'.' * (self.width - done)}] {100 * frac:5.1f}% "
                f"t={t:.4g} step={step} elapsed={elapsed:.1f}s eta={eta:.1f}s")

    def update(self, t, step, force=False):
        """Show position ``t`` after ``step`` steps (throttled)."""
        if self.enabled:
            self.line.draw(self._text(t, step), force=force)

    def close(self, t, step):
        """Draw the final position and end the line."""
        if self.enabled:
            self.line.close(self._text(t, step))
