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
the small-t form (2) and Pringle's initial radial velocity; the checks
against the printed forms are :mod:`ringtheory.checks.section1`.  The
independent method-of-lines solver lives in :mod:`ringtheory.spreading_solver`.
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
    except ``r0``, which is real) and ``x`` (the Bessel argument).

    Examples
    --------
    >>> from ringtheory.spreading import symbols
    >>> s = symbols()
    >>> sorted(s)
    ['l', 'nu', 'r', 'r0', 'rp', 't', 'x']
    >>> s["nu"].is_positive, s["r0"].is_real, s["r0"].is_positive
    (True, True, None)
    """
    import sympy as sp

    r, rp, t, nu, l, x = sp.symbols("r r' t nu l x", positive=True)
    r0 = sp.Symbol("r_0", real=True)
    return {"r": r, "rp": rp, "t": t, "nu": nu, "r0": r0, "l": l, "x": x}


def initial_profile_expression(var=None):
    """The Gaussian of eq. (1) inside the window, ``exp(-((var - r0)/l)**2)``.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.spreading import initial_profile_expression, symbols
    >>> print(initial_profile_expression())
    exp(-(r - r_0)**2/l**2)
    >>> s = symbols()
    >>> initial_profile_expression(s["rp"]).subs(s["rp"], s["r0"])     # 1 at the centre
    1
    """
    import sympy as sp

    s = symbols()
    var = s["r"] if var is None else var
    return sp.exp(-((var - s["r0"]) / s["l"]) ** 2)


def radial_velocity_expression():
    """Pringle's (1981) radial velocity for the Gaussian of (1), as SymPy.

    .. math:: v_r = -\\frac{3}{\\Sigma R^{1/2}}\\partial_R[\\nu\\Sigma R^{1/2}]

    with constant ``nu``; simplified, this is
    ``-3 nu (1/(2 r) - 2 (r - r0)/l**2)``.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.spreading import radial_velocity_expression, symbols
    >>> s = symbols()
    >>> r, nu, r0, l = s["r"], s["nu"], s["r0"], s["l"]
    >>> vr = radial_velocity_expression()
    >>> sp.simplify(vr - (-3 * nu * (1 / (2 * r) - 2 * (r - r0) / l**2))) == 0
    True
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

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.spreading import greens_kernel_expression, symbols
    >>> s = symbols()
    >>> kernel = greens_kernel_expression()
    >>> kernel.has(sp.besseli(sp.Rational(1, 4), s["r"] * s["rp"] / (6 * s["nu"] * s["t"])))
    True
    >>> sorted(str(x) for x in kernel.free_symbols)
    ['l', 'nu', 'r', "r'", 'r_0', 't']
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

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.spreading import small_t_kernel_expression, symbols
    >>> s = symbols()
    >>> r, rp, t, nu = s["r"], s["rp"], s["t"], s["nu"]
    >>> prefactor, expr = small_t_kernel_expression()
    >>> target = rp**sp.Rational(3, 4) / (r**sp.Rational(3, 4) * sp.sqrt(12 * sp.pi * nu * t))
    >>> sp.simplify(prefactor - target) == 0
    True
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

    Examples
    --------
    >>> from ringtheory import initial_surface_density
    >>> from ringtheory.paper_setup import ANNULUS as A
    >>> import math
    >>> s = initial_surface_density([0.79, 0.85, 0.875], r0=A.r0, l=A.l, r1=A.r1, r2=A.r2)
    >>> s[:2].tolist(), abs(float(s[2]) - math.exp(-1)) < 5e-9       # one width l out: e^-1
    ([0.0, 1.0], True)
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

    Raises
    ------
    ValueError
        For bad arguments, and where ``v_r`` exceeds the float range (e.g.
        ``l = 1e-200``), naming ``nu``, ``l`` and ``r``.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import initial_radial_velocity
    >>> from ringtheory.paper_setup import ANNULUS as A
    >>> print(np.round(initial_radial_velocity([0.85, 0.875], nu=A.nu, r0=A.r0, l=A.l), 6))
    [-0.000441  0.059571]
    """
    nu = V.positive_scalar(nu, "nu")
    r0 = V.finite_scalar(r0, "r0")
    l = V.positive_scalar(l, "l")
    r = V.as_positive(r, "r")
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        # NumPy scalars: the Python float l**2 of l = 1e300 would raise OverflowError
        vr = np.asarray(_vr_numeric()(r, np.float64(nu), np.float64(r0), np.float64(l)),
                        dtype=float) * np.ones_like(r)
    if not np.all(np.isfinite(vr)):
        i = np.unravel_index(np.argmin(np.isfinite(vr)), vr.shape) if vr.ndim else ()
        raise ValueError(f"v_r = -3 nu (1/(2r) - 2(r - r0)/l^2) overflows the float range at "
                         f"nu={nu!r}, l={l!r}, r={float(r[i])!r} (nu, l or r outside the range of "
                         f"the closed form)")
    return vr


# --------------------------------------------------------------------------
# the Green's-function solution: shared geometry of the integrand
# --------------------------------------------------------------------------
#: e-folds below the integrand's maximum at which the fast quadrature stops:
#: what is dropped is < e^-36 ~ 2e-16 of the peak times the decay length,
#: i.e. < ~2e-16 of the integral (the slow factors r'^(3/2) g(x) vary by O(1)
#: only).  A narrower support needs fewer nodes: measured, 36 e-folds with
#: 3 x 16 nodes beat 50 e-folds with 4 x 20.
_FAST_EFOLDS = 36.0
#: composite Gauss-Legendre rule of the fast path: panels x nodes per panel,
#: for the plain branch (offsets from the peak) and the u-substituted branch
#: near r' = 0.  Chosen by measurement against an 8 x 40 rule on 20000
#: points over five parameter sets: 3 x 16 / 4 x 16 reach the ~1e-13 floor
#: of log-space rounding, 2 x 16 / 3 x 16 do not (6e-11).
_FAST_PANELS = 3
_FAST_PANELS_U = 4
_FAST_NODES = 16
_GAMMA_5_4 = math.gamma(1.25)
#: the fast path integrates in u = r'^(1/2) (which makes r'^(3/2) dr'
#: polynomial; r'^(1/4) for the r'^(3/4) of (2)) only where the integrand at
#: r' = a ~ 0 exceeds e^_U_SWITCH of its peak: below that the endpoint
#: singularity is negligible, while the substitution would squeeze a Gaussian
#: sitting far from 0 into too few nodes (r'^(1/4) there gave 8e-12 errors)
_U_SWITCH = -30.0
#: points per chunk in the vectorised evaluation (bounds memory to ~ 10 MB)
_CHUNK = 8192


def _window_geometry(r, s, r0, l, r1, r2, efolds, xp=np):
    """Where the integrand of the Green's-function solution lives in r'.

    The two Gaussian factors combine exactly (the I_{1/4} factor is handled
    exponentially scaled): with the kernel width ``s = sqrt(12 nu t)``,
    ``E(r') = -(r'-r0)^2/l^2 - (r'-r)^2/s^2 = -(r'-m)^2/w^2 - (r-r0)^2/(l^2+s^2)``,
    ``m = phi r0 + (1-phi) r``, ``phi = s^2/(l^2+s^2)``, ``w = l s/hypot(l, s)``.

    Returns ``c`` (the maximiser of E on [r1, r2]), ``cm = c - m``, ``w``,
    ``Emax = E(c)`` and the offsets ``(lo, hi)`` from c of the part of the
    window where ``E > Emax - efolds``, i.e. ``[c + lo, c + hi]``.  Every
    difference (``c - m``, ``r1 - c``, ``r2 - c``) is formed from the exact
    differences ``r_i - r0`` and ``r_i - r``, never from a rounded m: at small
    t the kernel width can be 1e-8 and a rounding of m by 1e-16 would already
    cost 1e-8 relative accuracy at the window edges.  Only ratios to
    ``hypot(l, s)`` are formed, so nothing overflows for huge t.  Works
    elementwise on arrays (``xp=np``) or on mpmath scalars (``xp=None``).
    """
    if xp is np:
        hyp = np.hypot(l, s)
        sqrt, amax, amin = np.sqrt, np.maximum, np.minimum
    else:
        import mpmath as mp
        hyp = mp.hypot(l, s)
        sqrt, amax, amin = mp.sqrt, max, min
    phi = (s / hyp) ** 2
    psi = (l / hyp) ** 2                    # 1 - phi without cancellation
    w = l * (s / hyp)
    d1 = (r1 - r0) * phi + (r1 - r) * psi   # r1 - m
    d2 = (r2 - r0) * phi + (r2 - r) * psi   # r2 - m
    if xp is np:
        below, above = d1 > 0, d2 < 0
        c = np.where(below, r1, np.where(above, r2, r0 * phi + r * psi))
        cm = np.where(below, d1, np.where(above, d2, 0.0))
    else:
        if d1 > 0:
            c, cm = r1, d1
        elif d2 < 0:
            c, cm = r2, d2
        else:
            c, cm = r0 * phi + r * psi, mp.mpf(0)
    Emax = -((r - r0) / hyp) ** 2 - (cm / w) ** 2
    d = abs(cm)
    root_e = sqrt(efolds)
    half = np.hypot(d, root_e * w) if xp is np else mp.hypot(d, root_e * w)
    delta = root_e * w * (root_e * w / (half + d))   # stable form of half - d
    lo = amax(d1 - cm, -delta)              # r1 - c, exact 0 when c = r1
    hi = amin(d2 - cm, delta)
    return c, cm, w, Emax, lo, hi


@functools.cache
def _gauss_legendre(panels, nodes):
    """Composite GL nodes and weights on [0, 1]: arrays (panels*nodes,)."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    edges = np.linspace(0.0, 1.0, panels + 1)
    X = ((x[None, :] + 1) / 2 * np.diff(edges)[:, None] + edges[:-1, None]).ravel()
    W = (w[None, :] / 2 * np.diff(edges)[:, None]).ravel()
    return X, W


#: ``g(x) = exp(-x) I_{1/4}(x) / (x/2)^{1/4}`` is evaluated by its power
#: series below ``_X_HANKEL`` and by the Hankel expansion above; both are
#: Horner sums in plain NumPy.  scipy's ``ive(0.25, x)`` is accurate (2.5e-14)
#: but costs ~5x the 36-term sum, and returns NaN from x ~ 1.08e9 on.
#: Measured against mpmath (tests): 36 series terms reach 2e-16 up to x = 20;
#: 25 Hankel terms reach 2e-16 from x = 20 (all terms are positive for order
#: 1/4; the exponentially small companion term is e^-2x < 5e-18 there).
_X_HANKEL = 20.0
_HANKEL_TERMS = 25
_SERIES_TERMS = 36


@functools.cache
def _hankel_coefficients(order=0.25, terms=_HANKEL_TERMS):
    """``a_k`` in ``exp(-x) I_v(x) ~ (2 pi x)^{-1/2} sum_k (-1)^k a_k / x^k``,
    ``a_k = prod_{j=1..k} (4 v^2 - (2j-1)^2) / (k! 8^k)`` (DLMF 10.40.1)."""
    mu = 4 * order * order
    a, out = 1.0, [1.0]
    for k in range(1, terms):
        a *= (mu - (2 * k - 1) ** 2) / (k * 8)
        out.append(a * (-1) ** k)
    return np.array(out)


@functools.cache
def _series_coefficients(terms=_SERIES_TERMS):
    """``1/(k! Gamma(k + 5/4))``: ``I_{1/4}(x)/(x/2)^{1/4} = sum_k c_k (x^2/4)^k``
    (DLMF 10.25.2)."""
    return np.array([1.0 / (math.factorial(k) * math.gamma(k + 1.25)) for k in range(terms)])


def _horner(coeffs, z):
    acc = np.full_like(z, coeffs[-1])
    for c in coeffs[-2::-1]:
        acc *= z
        acc += c
    return acc


def _bessel_ratio(x):
    """``g(x) = exp(-x) I_{1/4}(x) / (x/2)^{1/4}``, finite at x = 0 (g(0) = 1/Gamma(5/4)).

    Power series (DLMF 10.25.2) times ``exp(-x)`` for x < 20, Hankel
    expansion (DLMF 10.40.1) above; see ``_X_HANKEL``.

    Parameters
    ----------
    x : ndarray, >= 0, any shape

    Returns
    -------
    ndarray, shape of x
    """
    x = np.asarray(x, dtype=float)
    large = x >= _X_HANKEL
    out = np.empty(x.shape)
    xs = x[~large]
    out[~large] = _horner(_series_coefficients(), xs * xs / 4) * np.exp(-xs)
    xl = x[large]
    series = _horner(_hankel_coefficients(), 1.0 / xl)
    # (2 pi x)^(-1/2) (x/2)^(-1/4) = 2^(1/4) (2 pi)^(-1/2) x^(-3/4)
    sq = np.sqrt(xl)
    out[large] = series * (2 ** 0.25 / math.sqrt(2 * math.pi)) / (sq * np.sqrt(sq))
    return out


def _log_bessel_ratio(logx):
    """``log g(x)`` from ``log x`` (same branches as :func:`_bessel_ratio`).

    Works from log x so that x = 2 r r'/s^2 may exceed the float range.
    """
    large = logx >= math.log(_X_HANKEL)
    out = np.empty(logx.shape)
    with np.errstate(under="ignore"):
        xs = np.exp(logx[~large])
    out[~large] = np.log(_horner(_series_coefficients(), xs * xs / 4)) - xs
    lx = logx[large]
    series = _horner(_hankel_coefficients(), np.exp(-lx))
    out[large] = (np.log(series) - 0.5 * math.log(2 * math.pi) - 0.75 * lx
                  + 0.25 * math.log(2.0))
    return out


#: Chebyshev points at which the Bessel factor is evaluated, per point, on
#: supports far from r' = 0 (a >= 2 (b - a)); it is then interpolated to the
#: Gauss nodes.  g(x) is analytic there with its nearest singularity (x = 0
#: of the x^(-3/4) behaviour) >= 5 half-widths away, so 16 points interpolate
#: to (5 + sqrt 24)^-16 ~ 1e-16.
_BESSEL_CHEB = 16


@functools.cache
def _cheb_to_nodes(m, X):
    """(len(X), m) barycentric interpolation matrix from m Chebyshev points
    of the first kind on [0, 1] to the points X, and those Chebyshev points."""
    X = np.asarray(X)
    k = np.arange(m)
    xi = (1 - np.cos((2 * k + 1) * np.pi / (2 * m))) / 2
    wb = (-1.0) ** k * np.sin((2 * k + 1) * np.pi / (2 * m))
    d = X[:, None] - xi[None, :]
    M = wb[None, :] / d
    M /= M.sum(axis=1, keepdims=True)
    return M, xi


def _log_node_sum(r, logs, tau, rp, logjac, cm, w, W, kind, affine=None):
    """``log sum_i W_i f(r'_i) J_i`` for one quadrature branch: rows are
    points, columns nodes; ``f`` is the integrand divided by ``exp(Emax)``,
    ``logjac`` the log of the Jacobian (a column or a full array).
    ``affine = (X, lo_end, hi_end)``: the nodes are ``lo_end + (hi_end -
    lo_end) X``, which lets the Bessel factor be interpolated (see
    ``_BESSEL_CHEB``) on rows far from r' = 0.

    Rows whose Bessel arguments x = 2 r r'/s^2 are all below 1e290 are summed
    directly (``(r'/r'_max)^(3/2) g(x) e^dE``: every factor is in [tiny, 1]);
    the rest, which only occur for absurdly large r/s, in log space.
    """
    inv_w = (1.0 / w)[:, None]
    tw = tau * inv_w
    with np.errstate(invalid="ignore"):           # 0 * inf where tau == 0
        dE = tw * (tw + 2.0 * cm[:, None] * inv_w)
    np.negative(dE, out=dE)
    if not np.all(np.isfinite(dE)):
        dE = np.where(tau == 0, 0.0, dE)
    out = np.empty(r.shape)
    pw = 1.5 if kind == "greens" else 0.75
    if kind == "greens":
        logx_row = math.log(2.0) + np.log(r) - 2 * logs + np.log(np.max(rp, axis=1))
        direct = logx_row < math.log(1e290)
    else:
        direct = np.ones(r.shape, dtype=bool)
    every = bool(np.all(direct))
    i = slice(None) if every else np.flatnonzero(direct)
    if every or i.size:
        rpi = rp[i]
        top = np.max(rpi, axis=1)
        q = rpi / top[:, None]
        f = q * np.sqrt(q) if kind == "greens" else np.sqrt(q * np.sqrt(q))
        if kind == "greens":
            sv = np.exp(logs[i])[:, None]
            scale = 2.0 * (r[i][:, None] / sv) / sv
            if affine is not None:
                Xn, e0, e1 = affine
                e0, e1 = e0[i], e1[i]
                far = e0 >= 2.0 * (e1 - e0)
            else:
                far = np.zeros(rpi.shape[0], dtype=bool)
            M, xi = _cheb_to_nodes(_BESSEL_CHEB, tuple(Xn)) if affine is not None else (None, None)
            if np.all(far):
                xc = scale * (e0[:, None] + (e1 - e0)[:, None] * xi[None, :])
                g = _bessel_ratio(xc.ravel()).reshape(xc.shape) @ M.T
            else:
                g = np.empty(rpi.shape)
                if np.any(far):
                    rc = e0[far, None] + (e1 - e0)[far, None] * xi[None, :]
                    xc = scale[far] * rc
                    g[far] = _bessel_ratio(xc.ravel()).reshape(xc.shape) @ M.T
                xn = scale[~far] * rpi[~far]
                g[~far] = _bessel_ratio(xn.ravel()).reshape(xn.shape)
            f *= g
        lj = logjac[i] if logjac.shape[0] == r.shape[0] else logjac
        dEi = dE[i]
        if lj.shape[1] == 1:
            if every:                   # dE is not needed after this
                f *= np.exp(dEi, out=dEi)
            else:
                f *= np.exp(dEi)
            total = f @ W
            with np.errstate(divide="ignore"):
                out[i] = np.log(total) + pw * np.log(top) + lj[:, 0]
        else:
            ljmax = np.max(lj, axis=1)
            total = (f * np.exp(dEi + lj - ljmax[:, None])) @ W
            with np.errstate(divide="ignore"):
                out[i] = np.log(total) + pw * np.log(top) + ljmax
    i = np.flatnonzero(~direct)
    if i.size:
        logrp = np.log(rp[i])
        logx = math.log(2.0) + (np.log(r[i]) - 2 * logs[i])[:, None] + logrp
        lf = pw * logrp + _log_bessel_ratio(logx.ravel()).reshape(logx.shape)
        lf += dE[i]
        lf += logjac[i] if logjac.shape[0] == r.shape[0] else logjac
        top = np.max(lf, axis=1)
        safe = np.isfinite(top)
        shift = np.where(safe, top, 0.0)
        total = np.sum(W[None, :] * np.exp(lf - shift[:, None]), axis=1)
        out[i] = np.where(safe, shift + np.log(total), -np.inf)
    return out


def _integral_fast_flat(r, t, nu, r0, l, r1, r2, kind):
    """Green's-function solution (``kind="greens"``) or the small-t form (2)
    (``kind="small_t"``) at t > 0, for 1-D arrays r, t of the same length.

    Both integrands are ``slow(r') * exp(E(r'))`` with the combined Gaussian
    exponent E of :func:`_window_geometry`.  The node sum is taken relative to
    ``exp(Emax)`` and the slow factors relative to their largest value (in
    log space for rows with absurd x = 2 r r'/s^2 > 1e290), and prefactors
    are added in log space, so no intermediate overflows for any r, t, r0,
    l; the result underflows to 0.0 only below the float range.  If the kernel
    width ``sqrt(12 nu t)`` itself underflows, the t -> 0+ limit is returned
    (Sigma0 inside, Sigma0/2 on an edge r1 > 0 or r2, the error being
    O(sqrt(12 nu t)/l) < 1e-140).
    """
    s = math.sqrt(12.0 * nu) * np.sqrt(t)
    c, cm, w, Emax, lo, hi = _window_geometry(r, s, r0, l, r1, r2, _FAST_EFOLDS)
    a, b = np.maximum(c + lo, r1), np.minimum(c + hi, r2)   # clamp the rounding
    tiny = ~(w > 1e-300)                 # kernel below float range: limit below
    w = np.where(tiny, 1.0, w)
    logs = np.log(s)
    # near r' = 0 the factor r'^(3/2) (r'^(3/4) for (2)) is not polynomial:
    # there integrate in u = r'^(1/p), p = 2 (4), which makes it so; only
    # where the integrand at r' = a ~ 0 matters (> e^_U_SWITCH of the peak),
    # elsewhere the map would squeeze the Gaussian
    with np.errstate(invalid="ignore"):
        dE_a = -(lo / w) * ((lo + 2.0 * cm) / w)
    use_u = (a < (b - a)) & ~(dE_a < _U_SWITCH)
    logI = np.full(r.shape, -np.inf)     # rows with a tiny kernel stay -inf
    use_u &= ~tiny
    # linear branch: offsets tau = r' - c keep r' - c exact for the narrow
    # small-t kernel
    j = np.flatnonzero(~use_u & ~tiny)
    if j.size:
        X, W = _gauss_legendre(_FAST_PANELS, _FAST_NODES)
        tau = lo[j, None] + (hi - lo)[j, None] * X[None, :]
        rp = c[j, None] + tau
        logjac = np.log(hi - lo)[j, None]
        logI[j] = _log_node_sum(r[j], logs[j], tau, rp, logjac, cm[j], w[j], W, kind,
                                affine=(X, (c + lo)[j], (c + hi)[j]))
    j = np.flatnonzero(use_u)
    if j.size:
        X, W = _gauss_legendre(_FAST_PANELS_U, _FAST_NODES)
        p = 2 if kind == "greens" else 4
        ua, ub = a[j] ** (1.0 / p), b[j] ** (1.0 / p)
        u = ua[:, None] + (ub - ua)[:, None] * X[None, :]
        rp = u * u if p == 2 else (u * u) * (u * u)
        tau = rp - c[j, None]
        logjac = math.log(p) + (p - 1) * np.log(u) + np.log(ub - ua)[:, None]
        logI[j] = _log_node_sum(r[j], logs[j], tau, rp, logjac, cm[j], w[j], W, kind)
    if kind == "greens":
        logpre = math.log(2.0) - 2.5 * logs              # 2/s^2 * (s^2)^(-1/4)
    else:
        logpre = -0.75 * np.log(r) - 0.5 * math.log(math.pi) - logs
    out = np.exp(logpre + Emax + logI)
    # kernel narrower than the float range: the t -> 0+ limit
    if np.any(tiny):
        inside = (r > r1) & (r < r2)
        edge = ((r == r1) & (r1 > 0)) | (r == r2)
        g0 = np.exp(-((r - r0) / l) ** 2)
        lim = np.where(inside | ((r == 0) & (r1 == 0)), g0, np.where(edge, g0 / 2, 0.0))
        out = np.where(tiny, lim, out)
    return out


def _evaluate_fast(r, t, nu, r0, l, r1, r2, kind):
    r, t = np.broadcast_arrays(r, t)
    shape = r.shape
    rf, tf = r.ravel(), t.ravel()
    out = np.empty(rf.shape, dtype=float)
    zero = tf == 0
    out[zero] = initial_surface_density(rf[zero], r0=r0, l=l, r1=r1, r2=r2)
    idx = np.flatnonzero(~zero)
    # overflow to inf / underflow to 0 of intermediate exponentials is part of
    # the design (they only ever enter as exp(-inf) = 0); invalid stays loud
    with np.errstate(over="ignore", under="ignore", divide="ignore"):
        for start in range(0, idx.size, _CHUNK):
            j = idx[start:start + _CHUNK]
            out[j] = _integral_fast_flat(rf[j], tf[j], nu, r0, l, r1, r2, kind)
    return out.reshape(shape)


def _surface_density_fast(r, t, nu, r0, l, r1, r2):
    return _evaluate_fast(r, t, nu, r0, l, r1, r2, "greens")


def _surface_density_quad(r, t, nu, r0, l, r1, r2, *, epsrel=1e-13, naive=False):
    """Per-point ``scipy.integrate.quad``: the baseline of the benchmark.

    ``naive=True`` is the obvious transcription of the printed integrand
    (unscaled ``scipy.special.iv`` times ``exp(-(r^2+r'^2)/12 nu t)``, over
    [r1, r2] with quad's defaults): it returns inf/NaN where ``iv`` overflows
    and misses the narrow small-t kernel.  ``naive=False`` uses the scaled
    integrand of the fast path (scalar ``scipy.special.ive`` calls, the two
    Gaussian exponents combined and shifted by their maximum), tells quad
    where the peak and the support are and asks for ``epsrel`` (quad refuses
    below 50 eps ~ 1.1e-14): per-point quad done well.
    """
    import warnings

    import scipy.integrate as si
    import scipy.special as sc

    r, t = np.broadcast_arrays(np.asarray(r, dtype=float), np.asarray(t, dtype=float))
    out = np.empty(r.shape)
    for k in np.ndindex(r.shape):
        rk, tk = float(r[k]), float(t[k])
        if tk == 0:
            out[k] = float(initial_surface_density(rk, r0=r0, l=l, r1=r1, r2=r2))
            continue
        s2 = 12 * nu * tk
        if naive:
            def f(rp):
                return (rp ** 1.25 * math.exp(-((rp - r0) / l) ** 2)
                        * np.exp(-(rk * rk + rp * rp) / s2) * sc.iv(0.25, rk * rp / (s2 / 2))
                        / (rk ** 0.25 * s2 / 2))
            with np.errstate(all="ignore"):
                out[k] = si.quad(f, r1, r2, limit=200)[0]
            continue
        c, cm, w, Emax, lo, hi = (float(np.ravel(v)[0]) for v in _window_geometry(
            np.array([rk]), math.sqrt(s2), r0, l, r1, r2, _FAST_EFOLDS))
        half_s2 = s2 / 2
        hankel = _hankel_coefficients()[::-1].tolist()

        def f(rp):
            # r'^(3/2) g(x) exp(E(r') - Emax), scalar calls only
            E = -(((rp - r0) / l) ** 2) - (rp - rk) ** 2 / s2 - Emax
            x = rk * rp / half_s2
            if x < 1e-6:
                g = math.exp(-x) * (1 + x * x / 5) / _GAMMA_5_4
            elif x < _X_HANKEL:
                g = sc.ive(0.25, x) / (x / 2) ** 0.25
            else:                     # scipy's ive is NaN beyond x ~ 1.08e9
                inv, acc = 1.0 / x, 0.0
                for a_k in hankel:
                    acc = acc * inv + a_k
                g = acc / math.sqrt(2 * math.pi * x) / (x / 2) ** 0.25
            return rp ** 1.5 * g * math.exp(E)

        pts = [p for p in (c + lo, c, c + hi) if r1 < p < r2]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", si.IntegrationWarning)
            val = si.quad(f, r1, r2, points=pts or None, epsabs=0.0, epsrel=epsrel,
                          limit=200)[0]
        out[k] = math.exp(math.log(2.0) - 1.25 * math.log(s2) + Emax + math.log(val)) \
            if val > 0 else 0.0
    return out[()] if out.ndim == 0 else out


# --------------------------------------------------------------------------
# arbitrary precision with a cross-validated error
# --------------------------------------------------------------------------
#: extra working digits of the mpmath path beyond the requested dps
_MP_GUARD = 10
#: sub-intervals of the integrand's support [a, b] given to mpmath.quad
_MP_SPLITS = 2


def _mp_scaled_bessel(x):
    """``exp(-x) I_{1/4}(x)`` at the working precision.

    ``mpmath.besseli`` times ``exp(-x)`` below ``x = 3 * dps``; above, the
    Hankel series (DLMF 10.40.1), summed until a term falls below the working
    epsilon (for nu = 1/4 all its terms are positive and they decrease until
    k ~ 2x, far beyond the ~dps terms needed; the exponentially small
    companion term is O(e^{-2x}) < 10^(-6 dps)).  3-4x cheaper than besseli
    there; tested against it in ``tests/test_spreading.py``.
    """
    import mpmath as mp

    if x < 3 * mp.mp.dps:
        return mp.besseli(mp.mpf(1) / 4, x) * mp.exp(-x)
    mu = mp.mpf(1) / 4
    term = s = mp.mpf(1)
    eps = mp.eps
    k = 0
    while True:
        k += 1
        term = term * ((2 * k - 1) ** 2 - mu) / (8 * k * x)
        s += term
        if term < eps * s:
            break
    return s / mp.sqrt(2 * mp.pi * x)


def _mp_integrand(r, t, nu, r0, l, shift=0):
    """The Green's-function integrand at arbitrary precision, times ``exp(-shift)``.

    Identical to the printed integrand, regrouped so that the two Gaussian
    exponents are added before exponentiating (``E(r')`` from differences)
    and ``I_{1/4}(x)`` is multiplied by ``exp(-x)`` (:func:`_mp_scaled_bessel`);
    at r = 0 the limit ``r^{-1/4} I_{1/4}(r r'/6 nu t) ->
    (r'/12 nu t)^{1/4} / Gamma(5/4)`` is used.  ``shift`` (normally the
    maximum of E on the window) scales the integrand to O(1): mpmath.quad
    judges convergence by an *absolute* tolerance, so an unscaled integrand of
    size 1e-366 is declared converged after a handful of nodes.
    """
    import mpmath as mp

    six_nt = 6 * nu * t
    s2 = 2 * six_nt
    quarter = mp.mpf(1) / 4
    gamma54 = mp.gamma(1 + quarter)
    rq = r ** quarter

    def f(rp):
        E = -((rp - r0) / l) ** 2 - (rp - r) ** 2 / s2 - shift
        if r == 0:
            bes = (rp / s2) ** quarter / gamma54
        else:
            bes = _mp_scaled_bessel(r * rp / six_nt) / rq
        return rp ** (5 * quarter) * mp.exp(E) * bes / six_nt

    return f


def _sigma_mpmath_point(r, t, nu, r0, l, r1, r2, dps, *, splits=_MP_SPLITS,
                        max_tries=3):
    """One value at ``dps`` digits and the evidence that it has them.

    The integral over the whole window ``[r1, r2]`` is computed twice at
    ``dps + _MP_GUARD`` working digits, by tanh-sinh and by Gauss-Legendre
    quadrature, with break points at the integrand's support ``[a, b]``
    (``_window_geometry`` with ``ln(10) * (dps + guard) + 5`` e-folds) cut into
    ``splits`` pieces.  The value is accepted when the two schemes agree to
    ``10**-(dps - 2)`` relative, three digits more than the promised
    ``dps - 5``; otherwise the splits are doubled and the degree raised.

    Returns
    -------
    value : mpmath.mpf (at ``dps`` digits)
    info : dict
        ``tanh_sinh``, ``gauss_legendre`` (the two values), ``est_tanh_sinh``,
        ``est_gauss_legendre`` (their own error estimates), ``rel_diff``,
        ``tries``.
    """
    import mpmath as mp

    wp = dps + _MP_GUARD
    with mp.workdps(wp):
        r, t, nu, r0, l, r1, r2 = (mp.mpf(v) for v in (r, t, nu, r0, l, r1, r2))
        if t == 0:
            val = mp.exp(-((r - r0) / l) ** 2) if r1 < r < r2 else mp.mpf(0)
            with mp.workdps(dps):
                return +val, {"rel_diff": mp.mpf(0), "tries": 0}
        efolds = mp.log(10) * wp + 5
        c, cm, w, Emax, lo, hi = _window_geometry(r, mp.sqrt(12 * nu * t), r0, l,
                                                  r1, r2, efolds, xp=None)
        a, b = c + lo, c + hi
        f = _mp_integrand(r, t, nu, r0, l, shift=Emax)

        def g(u):
            return 2 * u * f(u * u)
        tol = mp.mpf(10) ** (-(dps - 2))
        for tries in range(1, max_tries + 1):
            n = splits * 2 ** (tries - 1)
            pts = [r1] + [a + (b - a) * k / n for k in range(n + 1)] + [r2]
            # in u = sqrt(r') the factor r'^(3/2) of the integrand becomes
            # 2 u^4 du, smooth at r' = 0 for both schemes
            upts = sorted(set(mp.sqrt(p) for p in pts))
            deg = 6 + 2 * (tries - 1)
            ts, ets = mp.quad(g, upts, method="tanh-sinh", error=True, maxdegree=deg)
            gl, egl = mp.quad(g, upts, method="gauss-legendre", error=True,
                              maxdegree=deg)
            diff = abs(ts - gl) / abs(ts) if ts != 0 else abs(gl)
            if diff <= tol:
                break
        else:
            raise RuntimeError(
                f"mpmath path could not validate {dps} digits at r={r}, t={t}: "
                f"tanh-sinh and Gauss-Legendre differ by {mp.nstr(diff, 3)} relative")
        ts, gl = ts * mp.exp(Emax), gl * mp.exp(Emax)
        info = {"tanh_sinh": ts, "gauss_legendre": gl, "est_tanh_sinh": ets * mp.exp(Emax),
                "est_gauss_legendre": egl * mp.exp(Emax), "rel_diff": diff, "tries": tries}
    with mp.workdps(dps):
        return +ts, info


def _mp_exact(x, name, *, lower=None, strict=False):
    """``x`` as an mpf at the current working precision, without passing through float64.

    Accepts mpf, str (read at the working precision), int, ``fractions.Fraction``,
    ``decimal.Decimal`` and float / NumPy floats (their exact binary value); refuses
    bool, complex, None and anything else.  ``lower``: the value must be ``> lower``
    (``strict``) or ``>= lower``.
    """
    import decimal
    import fractions
    import numbers

    import mpmath as mp

    kinds = "an mpf, str, int, Fraction, Decimal or float"
    if isinstance(x, (bool, np.bool_)) or x is None:
        raise ValueError(f"{name} must be {kinds}, got {x!r}")
    try:
        if isinstance(x, mp.mpf):
            v = +x
        elif isinstance(x, fractions.Fraction):
            v = mp.mpf(x.numerator) / x.denominator
        elif isinstance(x, (numbers.Integral, np.integer)):
            v = mp.mpf(int(x))
        elif isinstance(x, (float, np.floating)):
            v = mp.mpf(float(x))                    # exact: 53 bits < the working precision
        elif isinstance(x, (str, decimal.Decimal)):
            v = mp.mpf(str(x).strip())
        else:
            raise TypeError(type(x).__name__)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be {kinds}, got {x!r}") from exc
    if not mp.isfinite(v):
        raise ValueError(f"{name} must be finite (no NaN or inf), got {x!r}")
    if lower is not None and not (v > lower if strict else v >= lower):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {lower}, got {x!r}")
    return v


def _mp_array(x, name):
    """Object ndarray of the entries of ``x`` (scalar, sequence or array), for :func:`_mp_exact`."""
    import mpmath as mp

    if isinstance(x, (str, mp.mpf)) or np.isscalar(x):
        return np.array(x, dtype=object).reshape(())
    try:
        arr = np.array(x, dtype=object)
    except ValueError as exc:
        raise ValueError(f"{name} must be a scalar or a rectangular array, got {x!r}") from exc
    return arr


def _surface_density_mpmath(r, t, nu, r0, l, r1, r2, dps):
    """The mpmath path with every input taken exactly (see :func:`surface_density`)."""
    import mpmath as mp

    with mp.workdps(dps + _MP_GUARD):
        nu = _mp_exact(nu, "nu", lower=0, strict=True)
        r0 = _mp_exact(r0, "r0")
        l = _mp_exact(l, "l", lower=0, strict=True)
        r1 = _mp_exact(r1, "r1", lower=0)
        r2 = _mp_exact(r2, "r2", lower=0, strict=True)
        if not r1 < r2:
            raise ValueError(f"r1 must be < r2, got r1={r1}, r2={r2}")
        ra, ta = _mp_array(r, "r"), _mp_array(t, "t")
        try:
            ra, ta = np.broadcast_arrays(ra, ta)
        except ValueError as exc:
            raise ValueError(f"r and t must broadcast, got shapes {ra.shape} and {ta.shape}") from exc
        rv = np.empty(ra.shape, dtype=object)
        tv = np.empty(ra.shape, dtype=object)
        for k in np.ndindex(ra.shape):
            rv[k] = _mp_exact(ra[k], "r", lower=0)
            tv[k] = _mp_exact(ta[k], "t", lower=0)
    out = np.empty(rv.shape, dtype=object)
    for k in np.ndindex(rv.shape):
        try:
            out[k] = _sigma_mpmath_point(rv[k], tv[k], nu, r0, l, r1, r2, dps)[0]
        except RuntimeError as exc:
            # the two quadratures disagree: at extreme nu, t or l the integrand is a spike
            # (sqrt(12 nu t) << the window) or its scales leave what they resolve
            with mp.workdps(dps + _MP_GUARD):
                spread = mp.nstr(mp.sqrt(12 * nu * tv[k]), 3)
            raise ValueError(
                f"surface_density(method='mpmath') cannot reach {dps} digits at r={mp.nstr(rv[k], 8)}, "
                f"t={mp.nstr(tv[k], 8)} with nu={mp.nstr(nu, 8)}, l={mp.nstr(l, 8)}: the diffusion "
                f"length sqrt(12 nu t) = {spread} against l and the window [r1, r2] is outside "
                f"the range its quadrature resolves (check t, nu and l)") from exc
    return out[()] if out.ndim == 0 else out


# --------------------------------------------------------------------------
# public evaluators
# --------------------------------------------------------------------------
_METHODS = ("fast", "mpmath", "quad")


def surface_density(r, t, *, nu, r0, l, r1, r2, method="fast", dps=30):
    """Surface density of the spreading annulus, the solution after eq. (1).

    .. math:: \\Sigma(r,t) = \\frac{1}{r^{1/4}6\\nu t}\\int_{r_1}^{r_2}
              r'^{5/4} e^{-((r'-r_0)/l)^2} e^{-(r^2+r'^2)/(12\\nu t)}
              I_{1/4}\\!\\left(\\frac{r'r}{6\\nu t}\\right)dr'

    (Lynden-Bell & Pringle's Green's function, zero torque at r = 0,
    convolved over the truncated Gaussian (1) of peak 1.)  At ``t = 0`` the
    value is :func:`initial_surface_density` exactly.  At ``r = 0`` the limit
    ``r^{-1/4} I_{1/4}(r r'/6 nu t) -> (r'/12 nu t)^{1/4}/Gamma(5/4)`` is used.

    Parameters
    ----------
    r : array_like, >= 0
        Radii; broadcast against ``t``.
    t : array_like, >= 0
        Times (code units; a period at radius r is ``2 pi r**1.5 / sqrt(GM)``: Sigma
        itself does not depend on G M, the viscous diffusion holds nu alone).
    nu : float > 0
        Constant kinematic viscosity.
    r0, l, r1, r2 : float
        The Gaussian of (1): centre, width (> 0) and window ``0 <= r1 < r2``.
    method : {"fast", "mpmath", "quad"}
        ``"fast"``: vectorised float64; the two Gaussian exponents are combined
        analytically (from exact differences), ``I_{1/4}`` enters
        exponentially scaled as ``g(x) = e^{-x} I_{1/4}(x)/(x/2)^{1/4}`` (power
        series below x = 20, Hankel expansion above), and a 48-node
        composite Gauss-Legendre rule (64 in ``u = sqrt(r')`` near r' = 0) is
        placed on the part of ``[r1, r2]`` within 36 e-folds of the
        integrand's maximum; prefactors are summed in log space.  No overflow
        for any t > 0; relative error <= 1e-12 wherever the value exceeds
        1e-300 (tested against ``"mpmath"``, worst seen 1.6e-13); values
        below the float range are 0.0.  Float64 semantics: every input is
        converted to float64 first (``'0.3'`` or ``mpf('0.3')`` become the
        double nearest 0.3).
        ``"mpmath"``: arbitrary precision; accurate to at least ``dps - 5``
        significant digits *for the inputs exactly as given*, cross-validated
        by two quadrature schemes (tanh-sinh and Gauss-Legendre must agree to
        ``dps - 2`` digits, else RuntimeError); no underflow (values like
        1e-3000 are returned).  No input passes through float64: ``r``, ``t``
        and the parameters may be mpf, str (read at the working precision
        ``dps + 10``), int, ``fractions.Fraction``, ``decimal.Decimal``, or
        float, taken as its exact binary value (so ``0.3`` means the double nearest 0.3,
        about 1.1e-17 below it, and in the far tails that is a
        1e-12 relative difference from ``'0.3'``); they are validated at the
        working precision (finite, ``>= 0`` or ``> 0`` as below).
        ``"quad"``: the same scaled integrand by per-point
        ``scipy.integrate.quad`` (the benchmark's baseline; slow; float64).
    dps : int >= 10
        Decimal digits for ``method="mpmath"``.

    Returns
    -------
    ndarray of float, shape ``broadcast(r, t)`` (``"fast"``, ``"quad"``), or
    mpmath.mpf / object ndarray of mpf (``"mpmath"``).

    Examples
    --------
    The Fig. 1 annulus after one time unit (about a fifth of a revolution at r1):

    >>> import numpy as np
    >>> from ringtheory import surface_density
    >>> from ringtheory.paper_setup import ANNULUS as A
    >>> shape = dict(nu=A.nu, r0=A.r0, l=A.l, r1=A.r1, r2=A.r2)
    >>> print(np.round(surface_density([0.8, 0.85, 0.9], 1.0, **shape), 4))
    [0.2153 0.4145 0.2001]
    >>> float(surface_density(0.85, 0.0, **shape))     # t = 0: Sigma0 of (1)
    1.0
    """
    if not isinstance(method, str) or method not in _METHODS:
        raise ValueError(f"method must be one of {_METHODS}, got {method!r}")
    if method == "mpmath":
        dps = V.integer_scalar(dps, "dps", minimum=10)
        return _surface_density_mpmath(r, t, nu, r0, l, r1, r2, dps)
    nu = V.positive_scalar(nu, "nu")
    r0, l, r1, r2 = _check_profile(r0, l, r1, r2)
    r, t = _radii_and_times(r, t, V.as_nonnegative)
    dps = V.integer_scalar(dps, "dps", minimum=10)
    if method == "fast":
        return _surface_density_fast(r, t, nu, r0, l, r1, r2)
    return _surface_density_quad(r, t, nu, r0, l, r1, r2)


def _radii_and_times(r, t, check_r):
    """``r`` checked by ``check_r``, ``t >= 0``, and the two broadcastable (ValueError)."""
    r = check_r(r, "r")
    t = V.as_nonnegative(t, "t")
    try:
        np.broadcast_shapes(r.shape, t.shape)
    except ValueError as exc:
        raise ValueError(f"r and t must broadcast, got shapes {r.shape} and {t.shape}") from exc
    return r, t


def surface_density_small_t(r, t, *, nu, r0, l, r1, r2):
    """The small-t approximation (2), with the square root settled.

    .. math:: \\Sigma(r,t) \\approx \\frac{1}{r^{3/4}\\sqrt{12\\pi\\nu t}}
              \\int_{r_1}^{r_2} r'^{3/4} e^{-((r'-r_0)/l)^2}
              e^{-(r'-r)^2/(12\\nu t)}\\,dr'  \\qquad (2)

    obtained (:func:`small_t_kernel_expression`) by replacing ``I_{1/4}(x)``
    with ``e^x/sqrt(2 pi x)``.  The paper prints ``sqrt(pi) 12 nu t`` in the
    denominator; the derivation, and the limit t -> 0 (which must return
    Sigma_0), require ``sqrt(pi) sqrt(12 nu t)``.  Evaluated with the fast
    path's quadrature (float64, overflow-safe, 0.0 below the float range).

    Parameters
    ----------
    r : array_like, > 0
        (2) is singular at r = 0, where its asymptotic premise x >> 1 fails.
    t : array_like, >= 0
    nu, r0, l, r1, r2 : float
        As in :func:`surface_density`.

    Returns
    -------
    ndarray, shape ``broadcast(r, t)``

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import surface_density_small_t
    >>> from ringtheory.paper_setup import ANNULUS as A
    >>> shape = dict(nu=A.nu, r0=A.r0, l=A.l, r1=A.r1, r2=A.r2)
    >>> print(np.round(surface_density_small_t([0.8, 0.85, 0.9], 1.0, **shape), 4))
    [0.2153 0.4144 0.2   ]
    """
    nu = V.positive_scalar(nu, "nu")
    r0, l, r1, r2 = _check_profile(r0, l, r1, r2)
    r, t = _radii_and_times(r, t, V.as_positive)
    return _evaluate_fast(r, t, nu, r0, l, r1, r2, "small_t")


# --------------------------------------------------------------------------
# the solution after (1), substituted into the diffusion equation
# --------------------------------------------------------------------------
def greens_pde_residual():
    """Residual of the diffusion equation for the Lynden-Bell & Pringle kernel.

    Substitutes the integrand of the solution after (1) (a delta ring at r'
    convolved with nothing, i.e. the Green's function) into
    ``dG/dt - (3/r) d/dr[r^{1/2} d/dr(nu G r^{1/2})]``, reduces every Bessel
    function to ``I_{1/4}`` and ``I_{5/4}`` by the recurrence
    ``I_{v-1} - I_{v+1} = (2v/z) I_v`` and returns the simplified
    coefficients ``[of I_{1/4}, of I_{5/4}, remainder]`` divided by the
    kernel's non-Bessel factor.  All three are 0 when the kernel solves the
    equation.
    """
    import sympy as sp

    s = symbols()
    r, rp, t, nu = s["r"], s["rp"], s["t"], s["nu"]
    q = sp.Rational(1, 4)
    z = r * rp / (6 * nu * t)
    G = (rp ** sp.Rational(5, 4) / (r ** q * 6 * nu * t)
         * sp.exp(-(r**2 + rp**2) / (12 * nu * t)) * sp.besseli(q, z))
    res = sp.diff(G, t) - 3 / r * sp.diff(sp.sqrt(r) * sp.diff(nu * G * sp.sqrt(r), r), r)
    while True:
        bad = [b for b in res.atoms(sp.besseli) if b.args[0] not in (q, q + 1)]
        if not bad:
            break
        b = max(bad, key=lambda e: abs(e.args[0] - sp.Rational(3, 4)))
        v, zz = b.args
        if v < q:
            rep = sp.besseli(v + 2, zz) + 2 * (v + 1) / zz * sp.besseli(v + 1, zz)
        else:
            rep = sp.besseli(v - 2, zz) - 2 * (v - 1) / zz * sp.besseli(v - 1, zz)
        res = res.subs(b, rep)
    A, B = sp.symbols("A B")
    res = sp.expand(res.subs({sp.besseli(q, z): A, sp.besseli(q + 1, z): B})
                    / G.subs(sp.besseli(q, z), 1))
    return [sp.simplify(res.coeff(A)), sp.simplify(res.coeff(B)),
            sp.simplify(res.subs({A: 0, B: 0}))]
