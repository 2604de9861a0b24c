"""The paper's SPH model, written once: kernel, Kepler frequency and period, viscous softening.

* The 2D Gaussian kernel (section 2),

  .. math:: W(r, h) = \\frac{e^{-r^2/h^2}}{\\pi h^2},

  as a SymPy expression (:func:`kernel_expression`, for derivations) and as
  the NumPy function generated from it by :func:`ringtheory._lambdify.numeric`
  (:func:`kernel`, of the squared separation).
* The Kepler frequency ``Omega = sqrt(G M) r**-1.5`` (:func:`kepler_frequency`) and
  the rotation period ``2 pi r**1.5 / sqrt(G M)`` (:func:`rotation_period`) in code
  units; ``gm`` = G M, the central mass's gravitational parameter, defaults to 1
  (the toolkit's code units; the paper never gives it).
* The default viscous softening ``eta**2 = 0.01 h**2`` (:data:`ETA2_OVER_H2`,
  :func:`default_eta2`); the paper keeps eta only "to prevent singularities".
* The two forms of the linear theory's pair force (:data:`MODELS`,
  :func:`check_model`): ``"full"``, the whole derived coefficient s of (A4), and
  ``"paper"``, its first term dropped as the paper does; ``ringtheory.linear`` and
  ``ringtheory.spectrum`` both take ``model=`` and check it here.

Nothing here imports SymPy at import time.
"""
from __future__ import annotations

import functools
import math

__all__ = [
    "ETA2_OVER_H2",
    "MODELS",
    "check_model",
    "default_eta2",
    "kernel",
    "kernel_expression",
    "kernel_symbols",
    "kepler_frequency",
    "rotation_period",
]

#: eta^2 / h^2 of the viscous softening unless a caller says otherwise
ETA2_OVER_H2 = 0.01

#: the annulus's default smoothing length in ring spacings, h = 1.5 dr (the paper states no
#: h; why 1.5: :func:`ringtheory.sph.annulus`), read by the scene and by its experiments
ANNULUS_H_OVER_DR = 1.5

#: the linear theory's two pair-force forms: "paper" drops the first term of (A4)'s s
MODELS = ("paper", "full")


def check_model(model):
    """``model`` checked: one of :data:`MODELS` (ValueError naming ``model`` otherwise).

    Examples
    --------
    >>> from ringtheory.model import check_model
    >>> check_model("full")
    'full'
    >>> check_model("exact")
    Traceback (most recent call last):
    ...
    ValueError: model must be one of ('paper', 'full'), got 'exact'
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    return model


def default_eta2(h):
    """``eta**2 = 0.01 h**2``: the toolkit's default viscous softening for smoothing length h.

    Examples
    --------
    >>> from ringtheory.model import default_eta2
    >>> round(default_eta2(0.1), 12)      # eta = h / 10
    0.0001
    """
    return ETA2_OVER_H2 * h * h


def _gm(gm):
    """``gm`` checked: a finite float > 0 (ValueError naming ``gm``)."""
    from ringtheory._validation import positive_scalar

    return positive_scalar(gm, "gm")


def kepler_frequency(radius, gm=1.0):
    """Keplerian orbital frequency ``Omega = sqrt(gm) r**-1.5`` in code units.

    Parameters
    ----------
    radius : float or array (> 0)
    gm : float (> 0)
        G M of the central mass (default 1, the toolkit's code units).

    Returns
    -------
    float, or array of the shape of ``radius``

    Examples
    --------
    >>> from ringtheory.model import kepler_frequency
    >>> float(kepler_frequency(1.0))
    1.0
    >>> round(float(kepler_frequency(0.9, gm=4.0)), 6)     # sqrt(gm) r**-1.5
    2.342428
    """
    import numpy as np

    from ringtheory._validation import as_positive

    r = as_positive(radius, "radius")
    out = math.sqrt(_gm(gm)) * r**-1.5
    return float(out) if np.ndim(out) == 0 else out


def _kepler_frequency(radius, gm=1.0):
    """:func:`kepler_frequency` without the checks, for hot paths whose radius and gm are
    checked already (float or array; ``sqrt(1.0) = 1.0``, so gm = 1 gives ``r**-1.5`` bit
    for bit)."""
    return math.sqrt(gm) * radius ** -1.5


def rotation_period(radius, gm=1.0):
    """Keplerian rotation period ``2 pi r**1.5 / sqrt(gm)`` in code units.

    Parameters
    ----------
    radius : float or array (> 0)
    gm : float (> 0)
        G M of the central mass (default 1, the toolkit's code units, where the
        period is ``2 pi r**1.5``).

    Returns
    -------
    float, or array of the shape of ``radius``

    Examples
    --------
    >>> from ringtheory.model import rotation_period
    >>> round(float(rotation_period(0.9)), 4)      # the ring of section 3 (printed: 5.4)
    5.3647
    >>> round(float(rotation_period(1.0, gm=4.0)), 6)      # pi: twice as fast at G M = 4
    3.141593
    """
    import numpy as np

    from ringtheory._validation import as_positive

    r = as_positive(radius, "radius")
    out = 2.0 * math.pi * r**1.5 / math.sqrt(_gm(gm))
    return float(out) if np.ndim(out) == 0 else out


@functools.cache
def kernel_symbols():
    """The symbols of :func:`kernel_expression`: ``(r2, h)``, the squared separation and h.

    Examples
    --------
    >>> from ringtheory.model import kernel_symbols
    >>> r2, h = kernel_symbols()
    >>> print(r2, h, r2.is_nonnegative, h.is_positive)
    r2 h True True
    """
    import sympy as sp

    return sp.Symbol("r2", nonnegative=True), sp.Symbol("h", positive=True)


def kernel_expression(r2=None, h=None):
    """The Gaussian kernel ``exp(-r2/h**2) / (pi h**2)`` as a SymPy expression.

    Parameters
    ----------
    r2, h : sympy expressions, optional
        The squared separation and the smoothing length (default: the symbols
        of :func:`kernel_symbols`).  Pass e.g. ``x**2 + y**2`` to differentiate.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.model import kernel_expression
    >>> print(kernel_expression())
    exp(-r2/h**2)/(pi*h**2)
    >>> r = sp.Symbol("r", positive=True)
    >>> sp.integrate(2 * sp.pi * r * kernel_expression(r**2), (r, 0, sp.oo))   # normalised
    1
    """
    import sympy as sp

    r2_, h_ = kernel_symbols()
    r2 = r2_ if r2 is None else r2
    h = h_ if h is None else h
    return sp.exp(-r2 / h**2) / (sp.pi * h**2)


@functools.cache
def _kernel_numeric():
    from ringtheory._lambdify import numeric

    r2, h = kernel_symbols()
    return numeric((r2, h), kernel_expression(), cse=False)


def kernel(r2, h):
    """The Gaussian kernel W from squared separations, generated from :func:`kernel_expression`.

    Parameters
    ----------
    r2 : array, any shape
        Squared separations ``|r_ij|**2``.
    h : float or array broadcasting with ``r2``
        Smoothing length.

    Returns
    -------
    array, shape of ``r2``

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.model import kernel
    >>> np.round(kernel(np.array([0.0, 0.01, 0.04]), 0.1), 4)   # r = 0, h, 2h at h = 0.1
    array([31.831, 11.71 ,  0.583])
    >>> bool(np.isclose(kernel(0.0, 1.0), 1 / np.pi))
    True
    """
    return _kernel_numeric()(r2, h)
