"""When a growing quantity first reaches a level: the one threshold-crossing rule.

Used for every onset time in the toolkit (ring break-up, double ring, the
annulus inner edge) and for the validity limit of the first-order roots.

Convention: a sample *reaches* the level when ``value >= level``.  Between the
last sample below and the first sample at or above the level, ``log(value)``
is interpolated linearly in ``x`` (or in ``log(x)`` with ``log_x=True``): the
quantities crossed here grow exponentially, so this is exact for a pure
exponential.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["first_crossing"]


def first_crossing(x, values, level, *, log_x=False):
    """The first ``x`` at which ``values`` reaches ``level`` (``values >= level``).

    Parameters
    ----------
    x : (m,) array
        Increasing sample positions (times, or ``g Phi``).
    values : (m,) array
        Positive samples of the growing quantity.
    level : float (> 0)
    log_x : bool
        Interpolate in ``log(x)`` (for logarithmic grids) instead of ``x``.

    Returns
    -------
    float or None
        ``None`` if no sample reaches ``level``; ``x[0]`` if the first does
        (the crossing is then only bounded above by it).

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.thresholds import first_crossing
    >>> t = np.linspace(0.0, 5.0, 6)
    >>> round(first_crossing(t, np.exp(t), 10.0), 6)     # exact for an exponential: ln 10
    2.302585
    >>> first_crossing(t, np.exp(t), 1e9) is None          # never reached
    True
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(values, dtype=float)
    if x.shape != v.shape or x.ndim != 1:
        raise ValueError(f"x and values must be 1-D of one length, got {x.shape}, {v.shape}")
    if not (level > 0 and math.isfinite(level)):
        raise ValueError(f"level must be positive and finite, got {level!r}")
    reached = np.flatnonzero(v >= level)
    if not reached.size:
        return None
    i = int(reached[0])
    if i == 0:
        return float(x[0])
    a, b = math.log(max(v[i - 1], 1e-300)), math.log(v[i])
    frac = (math.log(level) - a) / (b - a) if b != a else 1.0
    if log_x:
        lo, hi = math.log(x[i - 1]), math.log(x[i])
        return float(math.exp(lo + frac * (hi - lo)))
    return float(x[i - 1] + frac * (x[i] - x[i - 1]))
