"""Input checks of the SPH package beyond :mod:`ringtheory._validation`.

Each raises ``ValueError`` naming the argument.  The public functions of
:mod:`ringtheory.sph` call them once per call; the integrator's hot path
(``step``) calls the unchecked private cores instead.
"""
from __future__ import annotations

import math

import numpy as np

from .. import _validation as V
from ..model import _kepler_frequency, rotation_period

__all__ = ["boolean", "particle_positions", "smoothing_length", "orbit_radius"]


def boolean(x, name):
    """``x`` as a Python bool; only ``True``/``False`` (or NumPy bools) are accepted.

    A string such as ``'no'`` or a number is refused rather than read by its truth value.
    """
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    raise ValueError(f"{name} must be True or False, got {x!r}")


def particle_positions(x, name, n=None):
    """A finite float array of shape (n, 2) (any n >= 1 when ``n`` is None)."""
    arr = V.check_shape(V.as_finite(x, name), name, (n, 2))
    if n is None and len(arr) == 0:
        raise ValueError(f"{name} must hold at least one particle, got shape {arr.shape}")
    return arr


#: h must keep h^4 and 1/h^4 finite non-zero floats (the force has 1/h^4).
_H_RANGE = (1e-75, 1e75)


def smoothing_length(h, name="h", source=None):
    """h > 0 inside the range where the force's ``1/(pi h^4)`` is a finite, non-zero float."""
    h = V.positive_scalar(h, name)
    lo, hi = _H_RANGE
    if not lo <= h <= hi:
        what = f"{name}={h!r}" + (f" ({source})" if source else "")
        raise ValueError(f"{what} is outside {lo:g} <= {name} <= {hi:g}, where h^4 and 1/h^4 "
                         f"are finite non-zero floats (the SPH force scales as 1/h^4)")
    return h


def orbit_radius(r, name, gm=1.0):
    """r > 0 whose Kepler frequency ``sqrt(gm) r^-1.5`` and period ``2 pi r^1.5 / sqrt(gm)``
    are finite and non-zero (``gm`` checked by the caller)."""
    r = V.positive_scalar(r, name)
    try:
        omega = _kepler_frequency(r, gm)
        with np.errstate(over="ignore"):
            period = rotation_period(r, gm)
    except (OverflowError, ZeroDivisionError):
        omega = period = math.inf
    if not (math.isfinite(omega) and math.isfinite(period) and omega > 0 and period > 0):
        with_gm = "" if gm == 1.0 else f" with gm={gm!r}"
        raise ValueError(f"{name}={r!r} is out of range{with_gm}: the orbital frequency sqrt(gm) "
                         f"{name}^-1.5 and period 2 pi {name}^1.5 / sqrt(gm) must be finite "
                         f"non-zero floats")
    return r
