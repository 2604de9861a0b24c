"""Input checks shared by every module.

Every public function validates its arguments with these helpers so that bad
input (NaN, inf, non-positive where a positive is required, wrong shapes,
non-integers) raises a ``ValueError`` that names the offending argument,
instead of propagating a silent NaN.
"""
from __future__ import annotations

import numbers

import numpy as np

__all__ = [
    "as_finite",
    "as_positive",
    "as_nonnegative",
    "as_integer",
    "finite_scalar",
    "positive_scalar",
    "nonnegative_scalar",
    "integer_scalar",
    "ring_particles",
    "RING_MINIMUM",
    "check_shape",
]

#: The fewest particles a ring may have, one minimum per meaning (checked by
#: :func:`ring_particles`, the one check of a ring's n):
#:
#: * ``"particles"`` (2): a ring of SPH particles (``sph.ring``, ``sph.double_ring``):
#:   its default h, the spacing ``2 pi a / n``, needs two particles;
#: * ``"linear"`` (3): a ring of the linear theory (``lattice``, ``linear``, ``spectrum``,
#:   the growth measurement, a scene's seeded mode): at n = 2 the one neighbour sits at
#:   zeta = pi, where ``1 + cos zeta = sin zeta = 0``, so the sums Phi, Psi after (14)
#:   vanish and the ring has no modes to speak of.
RING_MINIMUM = {"particles": 2, "linear": 3}
_RING_MEANING = {"particles": "a ring of SPH particles",
                 "linear": "a ring of the linear theory: at n = 2 its sums Phi, Psi vanish"}


def as_finite(x, name, *, dtype=float):
    """Return ``x`` as an ndarray of ``dtype``; raise if any entry is not finite.

    ``dtype=complex`` accepts complex input.  Non-numeric input (str, None,
    ragged lists) and booleans (``True`` is not a length) raise too.
    """
    if x is None:
        raise ValueError(f"{name} must be numeric, got None")
    try:
        if np.asarray(x).dtype == bool:
            raise ValueError(f"{name} must be numeric, got a boolean {x!r}")
        arr = np.asarray(x, dtype=dtype)
    except (TypeError, ValueError) as exc:
        if "boolean" in str(exc):
            raise
        kind = "real" if isinstance(x, (complex, np.complexfloating)) else "numeric"
        raise ValueError(f"{name} must be {kind} (and a rectangular array if a sequence), "
                         f"got {x!r}") from exc
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf), got {x!r}")
    return arr


def as_positive(x, name, *, dtype=float):
    """Finite array with every entry > 0."""
    arr = as_finite(x, name, dtype=dtype)
    if not np.all(arr > 0):
        raise ValueError(f"{name} must be > 0, got {x!r}")
    return arr


def as_nonnegative(x, name, *, dtype=float):
    """Finite array with every entry >= 0."""
    arr = as_finite(x, name, dtype=dtype)
    if not np.all(arr >= 0):
        raise ValueError(f"{name} must be >= 0, got {x!r}")
    return arr


def as_integer(x, name):
    """Integer ndarray; floats are accepted only if they are whole numbers.

    Booleans are refused (``True`` is not a wave number).
    """
    arr = np.asarray(x)
    if arr.dtype == bool:
        raise ValueError(f"{name} must be an integer, got a boolean {x!r}")
    if np.issubdtype(arr.dtype, np.integer):
        return arr.astype(np.int64, copy=False)
    arr = as_finite(arr, name)
    if not np.all(arr == np.round(arr)):
        raise ValueError(f"{name} must be an integer (or integer array), got {x!r}")
    if not np.all(np.abs(arr) < 2.0**63):      # astype(int64) would wrap around silently
        raise ValueError(f"{name} must fit a 64-bit integer (|{name}| < 2**63), got {x!r}")
    return arr.astype(np.int64)


def _scalar(arr, name, x):
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar, got shape {arr.shape}")
    return arr[()]


def finite_scalar(x, name):
    """Finite Python float."""
    return float(_scalar(as_finite(x, name), name, x))


def positive_scalar(x, name):
    """Finite Python float > 0."""
    return float(_scalar(as_positive(x, name), name, x))


def nonnegative_scalar(x, name):
    """Finite Python float >= 0."""
    return float(_scalar(as_nonnegative(x, name), name, x))


def integer_scalar(x, name, *, minimum=None):
    """Python int, optionally ``>= minimum``."""
    if isinstance(x, bool):
        raise ValueError(f"{name} must be an integer, got a boolean {x!r}")
    if not isinstance(x, (numbers.Integral, np.integer)):
        val = _scalar(as_integer(x, name), name, x)
    else:
        val = x
    val = int(val)
    if minimum is not None and val < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {val}")
    return val


def ring_particles(n, name="n", *, meaning="linear"):
    """A ring's particle number: a Python int ``>= RING_MINIMUM[meaning]``.

    Examples
    --------
    >>> from ringtheory._validation import ring_particles
    >>> ring_particles(200), ring_particles(2, meaning="particles")
    (200, 2)
    >>> ring_particles(2)
    Traceback (most recent call last):
    ...
    ValueError: n must be >= 3 (a ring of the linear theory: at n = 2 its sums Phi, Psi vanish), got 2
    """
    minimum = RING_MINIMUM[meaning]
    val = integer_scalar(n, name)
    if val < minimum:
        raise ValueError(f"{name} must be >= {minimum} ({_RING_MEANING[meaning]}), got {val}")
    return val


def check_shape(arr, name, shape):
    """Raise unless ``arr.shape`` matches ``shape`` (``None`` entries are free)."""
    arr = np.asarray(arr)
    ok = arr.ndim == len(shape) and all(
        want is None or want == got for want, got in zip(shape, arr.shape)
    )
    if not ok:
        want = "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
    return arr
