"""The spreading annulus: Lynden-Bell & Pringle evolution of the Gaussian of eq. (1).

Paper section 1.  A Keplerian annulus (G M = 1) with constant kinematic
viscosity ``nu`` obeys the thin-disc diffusion equation

.. math:: \\partial_t \\Sigma = \\frac{3}{r}\\partial_r\\left[r^{1/2}
          \\partial_r(\\nu\\Sigma r^{1/2})\\right].

Its solution for the truncated Gaussian initial profile (1) is the
convolution of the Lynden-Bell & Pringle (1974) Green's function (zero torque
at r = 0) over ``[r1, r2]``,

.. math:: \\Sigma(r,t) = \\frac{1}{r^{1/4}\\,6\\nu t}\\int_{r_1}^{r_2}
          r'^{5/4} e^{-((r'-r_0)/l)^2} e^{-(r^2+r'^2)/(12\\nu t)}
          I_{1/4}\\!\\left(\\frac{r r'}{6\\nu t}\\right) dr' ,

the unnumbered equation after (1).  This module evaluates it three ways
(``method="fast"`` float64 Gauss-Legendre with exponentially scaled Bessel
functions, ``method="mpmath"`` arbitrary precision with a cross-validated
error, ``method="quad"`` the obvious per-point ``scipy.integrate.quad``),
the small-t form (2), Pringle's initial radial velocity, and
:func:`equation_checks`.  The independent method-of-lines solver lives in
:mod:`ringtheory.spreading_solver`.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ringtheory import _validation as V
from ringtheory._lambdify import numeric

__all__ = [
    "initial_surface_density",
    "initial_radial_velocity",
    "surface_density",
    "surface_density_small_t",
    "equation_checks",
    "symbols",
    "initial_profile_expression",
    "radial_velocity_expression",
    "greens_kernel_expression",
    "small_t_kernel_expression",
]


# --------------------------------------------------------------------------
# argument checks
# --------------------------------------------------------------------------
def _check_profile(r0, l, r1, r2):
    r0 = V.finite_scalar(r0, "r0")
    l = V.positive_scalar(l, "l")
    r1 = V.nonnegative_scalar(r1, "r1")
    r2 = V.positive_scalar(r2, "r2")
    if not r1 < r2:
        raise ValueError(f"r1 must be < r2, got r1={r1!r}, r2={r2!r}")
    return r0, l, r1, r2


# --------------------------------------------------------------------------
# symbolic forms (plain functions returning SymPy objects)
# --------------------------------------------------------------------------
@functools.cache
def symbols():
    """SymPy symbols used by this module: ``r, rp, t, nu, r0, l`` (all positive
    except ``r0``, which is real) and ``x`` (the Bessel argument)."""
    import sympy as sp

    r, rp, t, nu, l, x = sp.symbols("r r' t nu l x", positive=True)
    r0 = sp.Symbol("r_0", real=True)
    return {"r": r, "rp": rp, "t": t, "nu": nu, "r0": r0, "l": l, "x": x}


def initial_profile_expression(var=None):
    """The Gaussian of eq. (1) inside the window, ``exp(-((var - r0)/l)**2)``."""
    import sympy as sp

    s = symbols()
    var = s["r"] if var is None else var
    return sp.exp(-((var - s["r0"]) / s["l"]) ** 2)


def radial_velocity_expression():
    """Pringle's (1981) radial velocity for the Gaussian of (1), as SymPy.

    .. math:: v_r = -\\frac{3}{\\Sigma R^{1/2}}\\partial_R[\\nu\\Sigma R^{1/2}]

    with constant ``nu``; simplified, this is
    ``-3 nu (1/(2 r) - 2 (r - r0)/l**2)``.
    """
    import sympy as sp

    s = symbols()
    r, nu = s["r"], s["nu"]
    Sigma = initial_profile_expression(r)
    vr = -3 / (Sigma * sp.sqrt(r)) * sp.diff(nu * Sigma * sp.sqrt(r), r)
    return sp.simplify(sp.expand(vr))


def greens_kernel_expression():
    """Integrand of the unnumbered solution after (1) (without ``dr'``).

    Returns the SymPy expression of
    ``r'**(5/4) exp(-((r'-r0)/l)**2) exp(-(r**2+r'**2)/(12 nu t))
    I_{1/4}(r r'/(6 nu t)) / (r**(1/4) 6 nu t)``.
    """
    import sympy as sp

    s = symbols()
    r, rp, t, nu = s["r"], s["rp"], s["t"], s["nu"]
    return (rp ** sp.Rational(5, 4) * initial_profile_expression(rp)
            * sp.exp(-(r**2 + rp**2) / (12 * nu * t))
            * sp.besseli(sp.Rational(1, 4), r * rp / (6 * nu * t))
            / (r ** sp.Rational(1, 4) * 6 * nu * t))


def small_t_kernel_expression():
    """Integrand of the small-t form (2), derived, not typed from the paper.

    Replaces ``I_{1/4}(x)`` in :func:`greens_kernel_expression` by its
    large-argument asymptotic form ``exp(x)/sqrt(2 pi x)`` (the leading term of
    ``sympy.besseli(1/4, x).series(x, oo)``, checked in the derivation script)
    and separates the Gaussian factors.  Returns ``(prefactor, expr)`` where
    ``expr = prefactor * exp(-((r'-r0)/l)**2) * exp(-(r'-r)**2/(12 nu t))``
    and ``prefactor`` simplifies to ``r'**(3/4) / (r**(3/4) sqrt(12 pi nu t))``:
    the square root in (2) covers ``12 nu t`` as well as ``pi``.
    """
    import sympy as sp

    s = symbols()
    r, rp, t, nu, x = s["r"], s["rp"], s["t"], s["nu"], s["x"]
    arg = r * rp / (6 * nu * t)
    asym = (sp.exp(x) / sp.sqrt(2 * sp.pi * x)).subs(x, arg)
    kernel = greens_kernel_expression().subs(sp.besseli(sp.Rational(1, 4), arg), asym)
    gauss = initial_profile_expression(rp) * sp.exp(-(rp - r) ** 2 / (12 * nu * t))
    ratio = sp.simplify(sp.powsimp(sp.expand_power_base(kernel / gauss, force=True),
                                   force=True))
    if ratio.has(sp.exp):
        # the exponents must combine exactly; anything else is a derivation bug
        ratio = sp.simplify(sp.expand(sp.powsimp(ratio, combine="exp")))
    return ratio, ratio * gauss


# --------------------------------------------------------------------------
# eq. (1) and Pringle's v_r
# --------------------------------------------------------------------------
@functools.cache
def _vr_numeric():
    s = symbols()
    return numeric((s["r"], s["nu"], s["r0"], s["l"]), radial_velocity_expression())


def initial_surface_density(r, *, r0, l, r1, r2):
    """Initial surface density of eq. (1), peak value 1.

    .. math:: \\Sigma_0(r) = \\exp\\{-((r-r_0)/l)^2\\}\\ \\text{for } r_1<r<r_2,
              \\ 0 \\text{ elsewhere.}  \\qquad (1)

    Parameters
    ----------
    r : array_like, any shape, >= 0
        Radii.
    r0 : float
        Radius of maximum density.
    l : float > 0
        Width of the Gaussian.
    r1, r2 : float, 0 <= r1 < r2
        Inner and outer edge of the annulus (strict inequalities in (1): the
        value at ``r1`` and ``r2`` themselves is 0).

    Returns
    -------
    ndarray, shape of ``r``
    """
    r0, l, r1, r2 = _check_profile(r0, l, r1, r2)
    r = V.as_nonnegative(r, "r")
    inside = (r > r1) & (r < r2)
    return np.where(inside, np.exp(-((r - r0) / l) ** 2), 0.0)


def initial_radial_velocity(r, *, nu, r0, l):
    """Pringle's (1981) initial radial velocity for the Gaussian of eq. (1).

    .. math:: v_r = -\\frac{3}{\\Sigma R^{1/2}}\\frac{\\partial}{\\partial R}
              [\\nu\\Sigma R^{1/2}] = -3\\nu\\left(\\frac{1}{2r}
              - \\frac{2(r-r_0)}{l^2}\\right)

    The closed form is derived by SymPy (:func:`radial_velocity_expression`)
    and compiled through :func:`ringtheory._lambdify.numeric`.  It is the
    Gaussian's value at every ``r > 0`` (the window ``[r1, r2]`` does not
    enter: outside it ``Sigma = 0`` and ``v_r`` is undefined).

    Parameters
    ----------
    r : array_like, any shape, > 0
    nu : float > 0
        Kinematic viscosity.
    r0 : float
    l : float > 0

    Returns
    -------
    ndarray, shape of ``r``
        Radial velocity in code units.
    """
    nu = V.positive_scalar(nu, "nu")
    r0 = V.finite_scalar(r0, "r0")
    l = V.positive_scalar(l, "l")
    r = V.as_positive(r, "r")
    return np.asarray(_vr_numeric()(r, nu, r0, l), dtype=float) * np.ones_like(r)
