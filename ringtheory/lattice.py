r"""Lattice sums :math:`\Phi(k)`, :math:`\Psi(k)` and :math:`\epsilon` of a discrete SPH ring.

Paper, section 2, from (13) to (20).  A ring of ``n`` equally spaced particles
(spacing :math:`\Delta\Theta = 2\pi/n`) in *ring units* (lengths divided by the
ring radius ``a``), with the paper's Gaussian kernel on the chord distance

.. math::

    W_{ij} = \frac{e^{-r_{ij}^2/h^2}}{\pi h^2},\qquad
    r_{ij}^2 = 2(1-\cos\zeta),\qquad \zeta = \Theta_j-\Theta_i ,

has the sums printed after (14)

.. math::

    \Psi = \tfrac12\sum_j \sin(k\zeta)\sin\zeta\,W_{ij},\qquad
    \Phi = \tfrac12\sum_j (1-\cos k\zeta)(1+\cos\zeta)\,W_{ij}.

What this module derives (and :func:`equation_checks` reports):

* the exact sums for the discrete ring (:func:`lattice_sums`), optionally with
  the factor :math:`r^2/(r^2+\eta^2)` that the force law carries before
  :math:`\eta` is dropped;
* an exact closed form in modified Bessel functions (aliasing sum, Poisson),
  whose :math:`p = 0` term is the continuum limit :math:`n\to\infty`
  (:func:`lattice_sums_bessel`);
* the infinite straight lattice (:math:`h \ll 1`, discrete; Poisson sum over
  aliases, :func:`lattice_sums_line`), accurate to :math:`O(h^2)` at any
  :math:`h/\Delta\Theta`;
* the local (straight-line, :math:`h \ll 1`) continuum limit
  :math:`\Phi \approx (1-e^{-(hk)^2/4})/(\sqrt\pi h\Delta\Theta)` and its
  long-wavelength form :math:`\Phi \approx k^2 h/(4\sqrt\pi\Delta\Theta)`
  (:func:`phi_long_wavelength`), a factor 4 below the printed (19);
* the stability conditions :math:`2\Phi\pm\Psi \ge 0`, proved in the continuum
  limit and scanned on the exact sums (:func:`stability_scan`);
* :math:`\epsilon = \rho h^2/m` from the summation density (:func:`ring_epsilon`)
  and the smoothing length that gives the paper's :math:`\epsilon \approx 4/9`.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ringtheory._validation import (
    as_integer,
    as_positive,
    integer_scalar,
    nonnegative_scalar,
    positive_scalar,
)

__all__ = [
    "lattice_sums",
    "ring_epsilon",
    "phi_long_wavelength",
    "lattice_sums_bessel",
    "lattice_sums_local",
    "lattice_sums_line",
    "derived_line_sums",
    "ring_epsilon_bessel",
    "h_for_epsilon",
    "stability_scan",
    "tau_nu_printed",
    "symbols",
    "printed_phi_19",
    "derived_local_sums",
    "derived_phi_19",
    "bessel_sums_symbolic",
    "bessel_asymptotic_phi",
    "stability_continuum_symbolic",
    "equation_checks",
]

#: (k, neighbour) pairs per block in :func:`lattice_sums` (~32 MB per float array)
_BLOCK_ELEMENTS = 4_000_000


def _ring_args(n, h):
    n = integer_scalar(n, "n", minimum=3)
    h = positive_scalar(h, "h")
    return n, h


def _over_h2(r2, h):
    """``r2 / h^2`` without the OverflowError of the Python float ``h**2`` (h = 1e160)
    and without the 0/0 of an underflowed ``h^2`` (h = 1e-200)."""
    h2 = h * h
    if 0.0 < h2 < math.inf and h2 >= np.finfo(float).tiny:
        return r2 / h2
    with np.errstate(over="ignore"):
        return (r2 / h) / h


def _kernel(r2, h):
    """``W = exp(-r^2/h^2)/(pi h^2)`` for any float h > 0 (0 where it underflows)."""
    h2 = h * h
    if 0.0 < h2 < math.inf and h2 >= np.finfo(float).tiny:
        return np.exp(-r2 / h2) / (np.pi * h2)
    with np.errstate(over="ignore", under="ignore"):
        return np.exp(-(r2 / h) / h) / (np.pi * h) / h


# --------------------------------------------------------------------------
# exact sums
# --------------------------------------------------------------------------

def lattice_sums(k, n, h, eta2=0.0):
    r"""Exact lattice sums :math:`\Phi(k)`, :math:`\Psi(k)` of a ring of ``n`` particles.

    .. math::

        \Phi(k) = \frac12\sum_{j=1}^{n-1}(1-\cos k\zeta_j)(1+\cos\zeta_j)\,
                  W(r_j, h)\,\frac{r_j^2}{r_j^2+\eta^2},\qquad
        \Psi(k) = \frac12\sum_{j=1}^{n-1}\sin k\zeta_j\,\sin\zeta_j\,
                  W(r_j, h)\,\frac{r_j^2}{r_j^2+\eta^2},

    with :math:`\zeta_j = 2\pi j/n`, :math:`r_j^2 = 2(1-\cos\zeta_j)` (chords)
    and :math:`W = e^{-r^2/h^2}/(\pi h^2)`: the sums printed after (14) of
    the paper; the :math:`\eta` factor is the one the force law (11), (12)
    carries before :math:`\eta` is dropped (``eta2=0`` gives the paper's sums).

    Parameters
    ----------
    k : int or integer array, any shape
        Azimuthal wave number(s).  The sums have period ``n`` in ``k``;
        :math:`\Phi(-k) = \Phi(k)`, :math:`\Psi(-k) = -\Psi(k)`.
    n : int, >= 3
        Number of particles in the ring.
    h : float > 0
        Smoothing length in units of the ring radius.
    eta2 : float >= 0
        :math:`\eta^2` in units of the ring radius squared.

    Returns
    -------
    Phi, Psi : float arrays with the shape of ``k``

    Notes
    -----
    Every one of the ``n - 1`` neighbours is summed (no truncation of the
    Gaussian); :math:`1-\cos k\zeta` is evaluated as
    :math:`2\sin^2(\pi (kj \bmod n)/n)` with the integer product reduced
    modulo ``n`` so small sums keep their relative precision.
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    eta2 = nonnegative_scalar(eta2, "eta2")
    j = np.arange(1, n, dtype=np.int64)
    half = np.pi * j / n                        # zeta / 2
    r2 = 4.0 * np.sin(half) ** 2                # 2 (1 - cos zeta)
    w = _kernel(r2, h)
    if eta2 > 0:
        w = w * (r2 / (r2 + eta2))
    keep = w > 0                                # underflowed terms are exact zeros
    j, half, w = j[keep], half[keep], w[keep]
    w_phi = 0.5 * (2.0 * np.cos(half) ** 2) * w  # (1 + cos zeta) W / 2
    w_psi = 0.5 * np.sin(2.0 * half) * w         # sin zeta W / 2
    kk = np.mod(k.ravel(), n)
    uniq, inverse = np.unique(kk, return_inverse=True)
    phi_u = np.empty(uniq.shape)
    psi_u = np.empty(uniq.shape)
    block = max(1, _BLOCK_ELEMENTS // max(j.size, 1))
    for start in range(0, uniq.size, block):
        ks = uniq[start:start + block]
        m = np.mod(ks[:, None] * j[None, :], n)  # exact integer k j mod n
        s = np.sin(np.pi * m / n)
        phi_u[start:start + block] = (2.0 * s**2) @ w_phi
        psi_u[start:start + block] = np.sin(2.0 * np.pi * m / n) @ w_psi
    phi = phi_u[inverse].reshape(k.shape)
    psi = psi_u[inverse].reshape(k.shape)
    return phi[()], psi[()]


def ring_epsilon(n, h):
    r""":math:`\epsilon = \rho h^2/m` of a ring from the SPH summation density.

    .. math::

        \rho_i = \sum_{j=0}^{n-1} m\,W(r_{ij}, h)
        \quad\Rightarrow\quad
        \epsilon = \frac1\pi\sum_{j=0}^{n-1} e^{-r_{ij}^2/h^2},

    self term (:math:`j = 0`, contributing :math:`1/\pi`) included; the paper's
    :math:`\rho_i = \epsilon m_i/h^2` (text before (11)), with its value
    :math:`\epsilon \approx 4/9` (end of section 2).

    Parameters
    ----------
    n : int, >= 3
    h : float > 0
        Smoothing length in units of the ring radius.

    Returns
    -------
    float
    """
    n, h = _ring_args(n, h)
    j = np.arange(1, n)
    r2 = 4.0 * np.sin(np.pi * j / n) ** 2
    return float((1.0 + np.sum(np.exp(-_over_h2(r2, h)))) / np.pi)


def h_for_epsilon(n, epsilon=4.0 / 9.0):
    r"""Smoothing length (ring units) at which :func:`ring_epsilon` equals ``epsilon``.

    :math:`\epsilon(h)` rises monotonically from :math:`1/\pi` (h -> 0, self term
    only) to :math:`n/\pi` (h -> infinity), so the root is unique for
    :math:`1/\pi < \epsilon < n/\pi`.

    Returns
    -------
    float
        ``h`` in units of the ring radius (divide by :math:`2\pi/n` for h/ΔΘ).
    """
    from scipy.optimize import brentq

    n = integer_scalar(n, "n", minimum=3)
    epsilon = positive_scalar(epsilon, "epsilon")
    if not 1.0 / np.pi < epsilon < n / np.pi:
        raise ValueError(f"epsilon must lie in (1/pi, n/pi) = ({1/np.pi:.4g}, {n/np.pi:.4g}), "
                         f"got {epsilon}")
    dtheta = 2 * np.pi / n
    lo, hi = 1e-3 * dtheta, 1.0
    while ring_epsilon(n, hi) < epsilon:
        hi *= 2.0
    return brentq(lambda hh: ring_epsilon(n, hh) - epsilon, lo, hi, xtol=1e-15, rtol=1e-14)


# --------------------------------------------------------------------------
# symbolic: local continuum limit and (19)
# --------------------------------------------------------------------------

@functools.cache
def symbols():
    """The SymPy symbols of this module: ``dict`` with ``k, h, n, dTheta, zeta, x, p``."""
    import sympy as sp

    return {
        "k": sp.Symbol("k", positive=True),
        "h": sp.Symbol("h", positive=True),
        "n": sp.Symbol("n", positive=True, integer=True),
        "dTheta": sp.Symbol("DeltaTheta", positive=True),
        "zeta": sp.Symbol("zeta", real=True),
        "x": sp.Symbol("x", positive=True),      # 2 / h**2, Bessel argument
        "p": sp.Symbol("p", integer=True),
    }


def printed_phi_19():
    r"""The paper's (19) as printed: :math:`\Phi \approx k^2 h/(\sqrt\pi\,\Delta\Theta)`."""
    import sympy as sp

    s = symbols()
    return s["k"] ** 2 * s["h"] / (sp.sqrt(sp.pi) * s["dTheta"])


@functools.cache
def derived_local_sums():
    r"""Local continuum limit of :math:`\Phi`, :math:`\Psi`, derived by SymPy integration.

    For :math:`h \ll 1` only :math:`|\zeta| \lesssim h` contributes, so
    :math:`1+\cos\zeta \to 2`, :math:`\sin\zeta \to \zeta`, :math:`r \to |\zeta|`,
    and the sum over the lattice becomes :math:`\int d\zeta/\Delta\Theta`:

    .. math::

        \Phi \approx \frac{1}{\Delta\Theta}\int_{-\infty}^{\infty}
             \frac12 (1-\cos k\zeta)\,2\,\frac{e^{-\zeta^2/h^2}}{\pi h^2}d\zeta
             = \frac{1-e^{-(hk)^2/4}}{\sqrt\pi\,h\,\Delta\Theta},\qquad
        \Psi \approx \frac{hk\,e^{-(hk)^2/4}}{4\sqrt\pi\,\Delta\Theta}.

    Returns
    -------
    (Phi, Psi) : SymPy expressions in ``k, h, DeltaTheta``
    """
    import sympy as sp

    s = symbols()
    k, h, d, z = s["k"], s["h"], s["dTheta"], s["zeta"]
    W = sp.exp(-z**2 / h**2) / (sp.pi * h**2)
    phi = sp.integrate(sp.Rational(1, 2) * (1 - sp.cos(k * z)) * 2 * W, (z, -sp.oo, sp.oo)) / d
    psi = sp.integrate(sp.Rational(1, 2) * sp.sin(k * z) * z * W, (z, -sp.oo, sp.oo)) / d
    return sp.simplify(phi), sp.simplify(psi)


@functools.cache
def derived_phi_19():
    r"""The long-wavelength form (19) re-derived, two ways, as a SymPy expression.

    (a) the paper's own recipe, :math:`1-\cos k\zeta \to k^2\zeta^2/2`,
    :math:`1+\cos\zeta \to 2`, sum -> integral; (b) the :math:`k^2` term of the
    local continuum limit (:func:`derived_local_sums`).  Both give
    :math:`k^2 h/(4\sqrt\pi\,\Delta\Theta)`; the function asserts they agree.
    """
    import sympy as sp

    s = symbols()
    k, h, d, z = s["k"], s["h"], s["dTheta"], s["zeta"]
    W = sp.exp(-z**2 / h**2) / (sp.pi * h**2)
    recipe = sp.integrate(sp.Rational(1, 2) * (k**2 * z**2 / 2) * 2 * W, (z, -sp.oo, sp.oo)) / d
    phi_local, _ = derived_local_sums()
    series = sp.series(phi_local, k, 0, 3).removeO()
    if sp.simplify(recipe - series) != 0:   # pragma: no cover - would be a SymPy bug
        raise RuntimeError(f"two derivations of (19) disagree: {recipe} vs {series}")
    return sp.simplify(recipe)


@functools.cache
def _phi_long_wavelength_numeric():
    from ringtheory._lambdify import numeric

    s = symbols()
    return numeric([s["k"], s["h"], s["dTheta"]], derived_phi_19())


def phi_long_wavelength(k, n, h):
    r"""Derived long-wavelength form of (19): :math:`\Phi \approx k^2 h/(4\sqrt\pi\,\Delta\Theta)`.

    This is the toolkit's derivation of (19) (:func:`derived_phi_19`), with
    :math:`\Delta\Theta = 2\pi/n`; the printed (19) is 4 times larger.  Valid
    for :math:`hk \ll 1` and :math:`h \ll 1`, and only once
    :math:`h/\Delta\Theta \gtrsim 1` (the sum -> integral step).

    Parameters
    ----------
    k : int or integer array
    n : int, >= 3
    h : float > 0, in units of the ring radius

    Returns
    -------
    float array with the shape of ``k``
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    return np.asarray(_phi_long_wavelength_numeric()(k.astype(float), h, 2 * np.pi / n))[()]


@functools.cache
def _local_numeric():
    from ringtheory._lambdify import numeric

    s = symbols()
    return numeric([s["k"], s["h"], s["dTheta"]], list(derived_local_sums()))


def lattice_sums_local(k, n, h):
    r"""Local continuum limit of :math:`(\Phi, \Psi)` (:func:`derived_local_sums`).

    .. math::

        \Phi \approx \frac{1-e^{-(hk)^2/4}}{\sqrt\pi\,h\,\Delta\Theta},\qquad
        \Psi \approx \frac{hk\,e^{-(hk)^2/4}}{4\sqrt\pi\,\Delta\Theta}

    (straight infinite line, curvature and discreteness dropped), for ``k``
    taken in :math:`(-n/2, n/2]` (the sums have period ``n``).

    Returns
    -------
    Phi, Psi : float arrays with the shape of ``k``
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    kr = (np.mod(k + (n - 1) // 2, n) - (n - 1) // 2).astype(float)
    phi, psi = _local_numeric()(np.abs(kr), h, 2 * np.pi / n)
    return np.asarray(phi * np.ones_like(kr))[()], np.asarray(np.sign(kr) * psi)[()]


@functools.cache
def derived_line_sums():
    r"""Infinite-lattice limit: a straight line of particles at spacing :math:`\Delta\Theta` (SymPy).

    For :math:`h \ll 1` curvature drops out (:math:`1+\cos\zeta\to2`,
    :math:`\sin\zeta\to\zeta`, :math:`r\to|\zeta|`) but the lattice stays
    discrete.  Poisson summation, :math:`\sum_j f(j\Delta\Theta) =
    \Delta\Theta^{-1}\sum_p \hat f(2\pi p/\Delta\Theta)` with
    :math:`\hat f(q) = \int f(\zeta)\cos q\zeta\,d\zeta`, the Gaussian transform
    :math:`G(m) = \int\cos m\zeta\,e^{-\zeta^2/h^2}d\zeta` (SymPy) and
    :math:`\int\zeta\sin k\zeta\cos q\zeta\,e^{-\zeta^2/h^2} = -\partial_k\tfrac12[G(k+q)+G(k-q)]`
    give, with :math:`q = np` (:math:`2\pi/\Delta\Theta = n`),

    .. math::

        \Phi = \frac{1}{\sqrt\pi h\Delta\Theta}\sum_{p}
               \big[e^{-(hnp)^2/4} - e^{-h^2(k+np)^2/4}\big],\qquad
        \Psi = \sum_p \frac{h(k+np)\,e^{-h^2(k+np)^2/4}}{4\sqrt\pi\,\Delta\Theta},

    i.e. the local continuum forms (:func:`derived_local_sums`) summed over the
    aliases :math:`k \to k+np`; the :math:`p = 0` term is the local limit.

    Returns
    -------
    (Phi_p, Psi_p) : SymPy expressions in ``k, h, DeltaTheta`` and ``q`` (= n p),
        the p-th terms; sum them over p with ``q = n p`` (both sums are over
        all integers p, and each term pair p, -p is combined by the caller).
    """
    import sympy as sp

    s = symbols()
    k, h, d, z = s["k"], s["h"], s["dTheta"], s["zeta"]
    q = sp.Symbol("q", real=True)
    m = sp.Symbol("m", positive=True)
    G = sp.integrate(sp.cos(m * z) * sp.exp(-z**2 / h**2), (z, -sp.oo, sp.oo))

    def Gm(arg):                           # G is even in m: valid for any real argument
        return G.subs(m, arg)

    half = sp.Rational(1, 2)
    pref = 1 / (sp.pi * h**2 * d)          # W = e^{-z^2/h^2}/(pi h^2), sum -> (1/dTheta) sum_p
    # Phi: (1/2)(1 - cos k z) * 2 * cos q z = cos q z - cos(k+q)z/2 - cos(k-q)z/2
    phi_q = pref * (Gm(q) - half * Gm(k + q) - half * Gm(k - q))
    # Psi: (1/2) z sin(k z) cos(q z)
    psi_q = pref * half * (-sp.diff(half * (G.subs(m, k + q) + G.subs(m, k - q)), k))
    # expanded into a sum of single Gaussians (power_exp=False: no exp(x) exp(-y) products
    # that overflow for large q)
    return (sp.expand(phi_q, power_exp=False), sp.expand(psi_q, power_exp=False))


@functools.cache
def _line_numeric():
    import sympy as sp

    from ringtheory._lambdify import numeric

    s = symbols()
    phi_q, psi_q = derived_line_sums()
    q = sp.Symbol("q", real=True)
    return numeric([s["k"], q, s["h"], s["dTheta"]], [phi_q, psi_q])


def lattice_sums_line(k, n, h):
    r"""Infinite-lattice (straight line, discrete) limit of :math:`(\Phi, \Psi)`, :func:`derived_line_sums`.

    Valid for :math:`h \ll 1` at any :math:`h/\Delta\Theta`: it keeps the
    discreteness (aliases) that the continuum forms lose and drops only the
    curvature of the ring (relative corrections :math:`O(h^2)`).

    Returns
    -------
    Phi, Psi : float arrays with the shape of ``k`` (no :math:`\eta`)
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    f = _line_numeric()
    kf = k.astype(float)
    d = 2 * np.pi / n
    phi, psi = (np.asarray(v, dtype=float) * np.ones_like(kf) for v in f(kf, 0.0, h, d))
    p = 1
    while True:
        a1, b1 = f(kf, n * p, h, d)
        a2, b2 = f(kf, -n * p, h, d)
        add_phi, add_psi = a1 + a2, b1 + b2
        phi, psi = phi + add_phi, psi + add_psi
        scale = np.abs(phi) + np.abs(psi) + 1e-300
        if np.all(np.abs(add_phi) + np.abs(add_psi) <= 1e-17 * scale) or p > 100_000:
            return phi[()], psi[()]
        p += 1


# --------------------------------------------------------------------------
# closed form in modified Bessel functions
# --------------------------------------------------------------------------

def _scaled_bessel_class():
    import sympy as sp

    class ScaledBesselI(sp.Function):
        r""":math:`e^{-x} I_m(x)` (``scipy.special.ive`` numerically)."""

        nargs = 2

        def _eval_rewrite_as_besseli(self, m, x, **kwargs):
            return sp.besseli(m, x) * sp.exp(-x)

    return ScaledBesselI


ScaledBesselI = None  # the SymPy class, created on first use (no SymPy at import)


def _sbi():
    global ScaledBesselI
    if ScaledBesselI is None:
        ScaledBesselI = _scaled_bessel_class()
    return ScaledBesselI


@functools.cache
def bessel_sums_symbolic():
    r"""Closed forms of :math:`\Phi`, :math:`\Psi`, :math:`\epsilon` in modified Bessel functions.

    With :math:`x = 2/h^2`, :math:`e^{-r^2/h^2} = e^{-x}e^{x\cos\zeta}` and the
    generating function :math:`e^{x\cos\zeta} = \sum_\ell I_\ell(x)e^{i\ell\zeta}`
    give, exactly for the discrete ring (Poisson/aliasing),

    .. math::

        \sum_{j=0}^{n-1} e^{-r_j^2/h^2}\cos(m\zeta_j) = n\,\tilde I_m,\qquad
        \tilde I_m = \sum_{p\in\mathbb Z} e^{-x} I_{m+pn}(x).

    Product-to-sum, :math:`(1-\cos k\zeta)(1+\cos\zeta) = 1+\cos\zeta-\cos k\zeta
    -\tfrac12\cos(k+1)\zeta-\tfrac12\cos(k-1)\zeta` and
    :math:`\sin k\zeta\sin\zeta = \tfrac12[\cos(k-1)\zeta-\cos(k+1)\zeta]`, so

    .. math::

        \Phi = \frac{n}{2\pi h^2}\Big[\tilde I_0+\tilde I_1-\tilde I_k
               -\tfrac12\tilde I_{k+1}-\tfrac12\tilde I_{k-1}\Big],\quad
        \Psi = \frac{n}{4\pi h^2}\big[\tilde I_{k-1}-\tilde I_{k+1}\big],\quad
        \epsilon = \frac n\pi\tilde I_0 .

    The continuum limit :math:`n\to\infty` (fixed h) keeps the :math:`p=0`
    term, :math:`\tilde I_m \to e^{-x}I_m(x)`; then the recurrence
    :math:`I_{k-1}-I_{k+1} = (2k/x)I_k` gives :math:`\Psi = n k\,e^{-x}I_k(x)/(4\pi)`.

    Returns
    -------
    dict
        ``"Phi"``, ``"Psi"``, ``"epsilon"``: expressions in ``k, n, h`` and
        the function ``It(m)`` = :math:`\tilde I_m` (a ``sympy.Function``);
        ``"Phi_cont"``, ``"Psi_cont"``, ``"epsilon_cont"``: the continuum limit
        in ``ScaledBesselI(m, x)`` with ``x = 2/h**2``;
        ``"phi_weight"``, ``"psi_weight"``: the product-to-sum expansions
        (expressions in ``zeta``), checked against the products.
    """
    import sympy as sp

    s = symbols()
    k, h, n, z, x = s["k"], s["h"], s["n"], s["zeta"], s["x"]
    It = sp.Function("It")
    half = sp.Rational(1, 2)
    phi_w = 1 + sp.cos(z) - sp.cos(k * z) - half * sp.cos((k + 1) * z) - half * sp.cos((k - 1) * z)
    psi_w = half * (sp.cos((k - 1) * z) - sp.cos((k + 1) * z))
    # the expansions are identities (checked here and in the tests)
    for lhs, rhs in (((1 - sp.cos(k * z)) * (1 + sp.cos(z)), phi_w),
                     (sp.sin(k * z) * sp.sin(z), psi_w)):
        if sp.simplify(sp.expand_trig(sp.expand(lhs - rhs))) != 0:  # pragma: no cover
            raise RuntimeError("product-to-sum expansion failed")
    # each cos(m zeta) in the weight -> n It(m);  prefactor 1/(2 pi h^2) from W/2
    pref = n / (2 * sp.pi * h**2)
    phi = pref * (It(0) + It(1) - It(k) - half * It(k + 1) - half * It(k - 1))
    psi = pref * half * (It(k - 1) - It(k + 1))
    eps = n / sp.pi * It(0)
    S = _sbi()
    cont = {It(m): S(m, x) for m in (0, 1, k, k + 1, k - 1)}
    phi_c = phi.subs(cont).subs(h, sp.sqrt(2 / x))
    psi_c = psi.subs(cont).subs(h, sp.sqrt(2 / x))
    eps_c = eps.subs(cont)
    return {"Phi": phi, "Psi": psi, "epsilon": eps, "It": It,
            "Phi_cont": phi_c, "Psi_cont": psi_c, "epsilon_cont": eps_c,
            "phi_weight": phi_w, "psi_weight": psi_w}


@functools.cache
def _bessel_numeric():
    import scipy.special as sc
    import sympy as sp

    from ringtheory._lambdify import numeric

    s = symbols()
    k, n, h = s["k"], s["n"], s["h"]
    forms = bessel_sums_symbolic()
    It = forms["It"]
    # numeric arguments: k, n, h and the five aliased values It(m) as plain symbols
    t = sp.symbols("t0 t1 tk tkp1 tkm1")
    rep = dict(zip([It(0), It(1), It(k), It(k + 1), It(k - 1)], t))
    args = [k, n, h, *t]
    return numeric(args, [forms["Phi"].subs(rep), forms["Psi"].subs(rep)]), sc.ive


def _aliased_ive(m, n, x):
    """:math:`\\sum_p e^{-x} I_{m+pn}(x)` for integer array ``m`` (terms until negligible)."""
    import scipy.special as sc

    m = np.asarray(m, dtype=float)
    total = sc.ive(np.abs(m), x)
    p = 1
    while True:
        add = sc.ive(np.abs(m + p * n), x) + sc.ive(np.abs(m - p * n), x)
        total = total + add
        if np.all(add <= 1e-18 * total) or p > 10_000:
            return total
        p += 1


def lattice_sums_bessel(k, n, h, *, aliases=True):
    r"""Closed-form :math:`(\Phi, \Psi)` from modified Bessel functions (:func:`bessel_sums_symbolic`).

    Parameters
    ----------
    k : int or integer array
    n : int, >= 3
    h : float > 0, ring units
    aliases : bool
        ``True``: the exact discrete-ring form (sum over aliases ``p``);
        ``False``: the continuum limit :math:`n\to\infty` at fixed h
        (:math:`p = 0` only), with the sum over the lattice kept as
        ``n`` times the azimuthal average, for ``k`` reduced into
        :math:`(-n/2, n/2]`.

    Returns
    -------
    Phi, Psi : float arrays with the shape of ``k`` (no :math:`\eta`)
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    f, ive = _bessel_numeric()
    x = 2.0 / h**2
    if aliases:
        kf = k.astype(float)
    else:  # the lattice carries k modulo n: the continuum form applies to k in (-n/2, n/2]
        kf = (np.mod(k + (n - 1) // 2, n) - (n - 1) // 2).astype(float)
    if aliases:
        tab = [_aliased_ive(m, n, x) for m in (0 * kf, 0 * kf + 1, kf, kf + 1, kf - 1)]
    else:
        tab = [ive(np.abs(m), x) for m in (0 * kf, 0 * kf + 1, kf, kf + 1, kf - 1)]
    phi, psi = f(kf, n, h, *tab)
    return np.asarray(phi)[()], np.asarray(psi)[()]


def ring_epsilon_bessel(n, h, *, aliases=True):
    r"""Closed-form :math:`\epsilon = (n/\pi)\tilde I_0` (:func:`bessel_sums_symbolic`)."""
    n, h = _ring_args(n, h)
    x = 2.0 / h**2
    if aliases:
        return float(n / np.pi * _aliased_ive(0, n, x))
    import scipy.special as sc

    return float(n / np.pi * sc.ive(0, x))


@functools.cache
def bessel_asymptotic_phi(order=1):
    r"""Large-:math:`x` (small-h) expansion of the continuum :math:`\Phi`, derived in SymPy.

    Substitutes :math:`e^{-x}I_m(x) \approx (2\pi x)^{-1/2}\sum_{s\le\,order}
    (-1)^s a_s(m)/x^s` (DLMF 10.40.1, :math:`a_1 = (4m^2-1)/8`,
    :math:`a_2 = (4m^2-1)(4m^2-9)/128`) into the continuum form of
    :func:`bessel_sums_symbolic`.  At ``order=1`` the result is exactly
    :math:`n k^2 h/(8\pi^{3/2}) = k^2h/(4\sqrt\pi\Delta\Theta)`: the derived (19).

    Returns
    -------
    SymPy expression in ``k, n, h``
    """
    import sympy as sp

    s = symbols()
    k, n, h, x = s["k"], s["n"], s["h"], s["x"]
    m = sp.Symbol("m")
    a = [sp.Integer(1), (4 * m**2 - 1) / 8, (4 * m**2 - 1) * (4 * m**2 - 9) / 128]
    approx = sum((-1) ** j * a[j] / x**j for j in range(order + 1)) / sp.sqrt(2 * sp.pi * x)
    S = _sbi()
    expr = bessel_sums_symbolic()["Phi_cont"]
    expr = expr.replace(S, lambda mm, xx: approx.subs(m, mm).subs(x, xx))
    expr = sp.expand(expr.subs(x, 2 / h**2))
    # keep the leading power of h only (the next order is O(h^3) relative h^2 k^4 corrections)
    lead = sp.limit(expr / h, h, 0) * h if order >= 1 else expr
    return sp.simplify(lead)


@functools.cache
def stability_continuum_symbolic():
    r"""The stability conditions :math:`2\Phi\pm\Psi \ge 0` in the continuum limit.

    In Bessel form (:func:`bessel_sums_symbolic`, :math:`p=0`),

    .. math::

        2\Phi\pm\Psi = \frac{n e^{-x}}{2\pi h^2}\Big[2I_0+2I_1-2I_k
        -(1\pm\tfrac12) I_{k+1}-(1\mp\tfrac12) I_{k-1}\Big]

    For integer :math:`k \ge 1` and :math:`x > 0`, :math:`I_m(x)` decreases
    with :math:`m \ge 0`, so :math:`I_0 \ge I_{k\pm1}` and :math:`I_1 \ge I_k`;
    the bracket is the sum of the non-negative terms
    :math:`2(I_1-I_k) + (1\pm\frac12)(I_0-I_{k+1}) + (1\mp\frac12)(I_0-I_{k-1})`
    (upper signs for :math:`2\Phi+\Psi`).
    SymPy checks that this decomposition equals the bracket identically.

    Returns
    -------
    dict with ``"minus"``, ``"plus"`` -> (bracket, decomposition, difference)
    """
    import sympy as sp

    s = symbols()
    k, n, h = s["k"], s["n"], s["h"]
    I0, I1, Ik, Ikp, Ikm = sp.symbols("I0 I1 Ik Ikp1 Ikm1")
    forms = bessel_sums_symbolic()
    It = forms["It"]
    rep = {It(0): I0, It(1): I1, It(k): Ik, It(k + 1): Ikp, It(k - 1): Ikm}
    phi = forms["Phi"].subs(rep)
    psi = forms["Psi"].subs(rep)
    pref = n / (2 * sp.pi * h**2)
    out = {}
    for name, sgn in (("minus", -1), ("plus", +1)):
        bracket = sp.expand((2 * phi + sgn * psi) / pref)
        half = sp.Rational(1, 2)
        decomposition = (2 * (I1 - Ik) + (1 + sgn * half) * (I0 - Ikp)
                         + (1 - sgn * half) * (I0 - Ikm))
        out[name] = (bracket, decomposition, sp.simplify(bracket - decomposition))
    return out


# --------------------------------------------------------------------------
# numeric scans
# --------------------------------------------------------------------------

def stability_scan(n_values=(6, 12, 50, 200, 1000), h_over_dtheta=None, eta2_over_h2=0.0):
    r"""Check :math:`2\Phi-\Psi \ge 0` and :math:`2\Phi+\Psi \ge 0` on the exact sums.

    For every ``n`` in ``n_values``, every ``h/ΔΘ`` in ``h_over_dtheta`` and
    every ``k = 1 … n-1``, evaluates the exact sums (:func:`lattice_sums`,
    with :math:`\eta^2 = ` ``eta2_over_h2`` :math:`h^2`) and records the
    worst case of each condition, relative to :math:`2\Phi+|\Psi|`.

    Returns
    -------
    dict
        ``"minus"``/``"plus"``: smallest relative value and its (n, h/ΔΘ, k);
        ``"counterexamples"``: list of ``(condition, n, h/ΔΘ, k, value)``
        where a condition is violated beyond round-off (relative < -1e-12);
        ``"cases"``: number of (n, h, k) points checked.
    """
    if h_over_dtheta is None:
        h_over_dtheta = (0.2, 0.3, 0.5, 0.79, 1.0, 1.5, 2.0, 3.0, 5.0)
    n_values = [integer_scalar(v, "n_values", minimum=3) for v in np.atleast_1d(n_values)]
    hs = as_positive(h_over_dtheta, "h_over_dtheta").ravel()
    eta2_over_h2 = nonnegative_scalar(eta2_over_h2, "eta2_over_h2")
    worst = {"minus": (np.inf, None), "plus": (np.inf, None)}
    counter = []
    cases = 0
    for n in n_values:
        k = np.arange(1, n)
        for hr in hs:
            h = hr * 2 * np.pi / n
            phi, psi = lattice_sums(k, n, h, eta2=eta2_over_h2 * h**2)
            scale = 2 * phi + np.abs(psi)
            cases += k.size
            for name, val in (("minus", 2 * phi - psi), ("plus", 2 * phi + psi)):
                with np.errstate(invalid="ignore", divide="ignore"):
                    rel = np.where(scale > 0, val / scale, 0.0)
                i = int(np.argmin(rel))
                if rel[i] < worst[name][0]:
                    worst[name] = (float(rel[i]), (n, float(hr), int(k[i])))
                for ii in np.nonzero(rel < -1e-12)[0]:
                    counter.append((name, n, float(hr), int(k[ii]), float(val[ii])))
    return {"minus": worst["minus"], "plus": worst["plus"],
            "counterexamples": counter, "cases": cases}


def tau_nu_printed(alpha, c, epsilon, dtheta):
    r"""The paper's time scale :math:`\tau_\nu = \epsilon\sqrt\pi\Delta\Theta/(6\alpha c)`, as printed.

    Comes out in the dimensionless time :math:`\tau` of section 2, i.e. in
    units of :math:`1/\Omega` (one rotation period is :math:`2\pi`), and is the
    e-folding time of (20) *at* :math:`hk = 1` (the printed formula drops the
    :math:`(hk)^2`).  ``c`` should be in ring units, :math:`c\sqrt{a/GM}`.
    """
    alpha = positive_scalar(alpha, "alpha")
    c = positive_scalar(c, "c")
    epsilon = positive_scalar(epsilon, "epsilon")
    dtheta = positive_scalar(dtheta, "dtheta")
    return epsilon * math.sqrt(math.pi) * dtheta / (6 * alpha * c)


# --------------------------------------------------------------------------
# checks against the printed paper
# --------------------------------------------------------------------------

def _check(**kw):
    from ringtheory._report import Check

    return Check(**kw)


def equation_checks():
    """Every printed result of section 2 (13)-(20) this module touches, beside its derivation.

    Returns
    -------
    list of ringtheory._report.Check
        ids ``Phi_Psi``, ``Phi_Psi_bessel``, ``continuum_limits``, ``eq19``, ``eq20``,
        ``stability_2Phi_minus_Psi``, ``stability_2Phi_plus_Psi``,
        ``epsilon_4_9``, ``tau_nu``, ``A4_spectrum`` (if ``ringtheory.spectrum``
        can run), ``short_wavelength_fastest``.
    """
    import sympy as sp

    checks = []
    s = symbols()
    k, h, d = s["k"], s["h"], s["dTheta"]

    # --- the sums after (14): exact sum vs an independent 2D SPH pair force
    n, hh = 40, 1.3 * 2 * np.pi / 40
    kk = np.arange(0, 40)
    phi, psi = lattice_sums(kk, n, hh)
    phi_f, psi_f = _sums_from_sph_force(kk, n, hh, 0.0)
    err = max(np.max(np.abs(phi - phi_f)) / np.max(np.abs(phi)),
              np.max(np.abs(psi - psi_f)) / np.max(np.abs(psi)))
    checks.append(_check(
        id="Phi_Psi", title="lattice sums after (14) from the SPH viscous force (11)-(12)",
        printed="Psi = 1/2 sum_j sin(k z) sin z W_ij, Phi = 1/2 sum_j (1-cos k z)(1+cos z) W_ij",
        derived=f"same sums; the 2D SPH force on a ring with tangential velocity perturbations "
                f"reproduces them to {err:.1e} (n=40, h=1.3 dTheta, all k)",
        verdict="confirmed",
        note="v_ij.r_ij = (sigma'_j - sigma'_i) sin z holds exactly (not only to first order) for "
             "tangential velocity perturbations on the unperturbed ring, so (11)-(12) are the SPH "
             "force with the A4 first term dropped. The paper's Phi(k=0)=Psi(k=0)=0 also holds."))

    # --- closed form in Bessel functions (not in the paper)
    pb, qb = lattice_sums_bessel(kk, n, hh)
    errb = max(np.max(np.abs(phi - pb)) / np.max(phi), np.max(np.abs(psi - qb)) / np.max(np.abs(psi)))
    forms = bessel_sums_symbolic()
    checks.append(_check(
        id="Phi_Psi_bessel", title="exact closed form of the sums in modified Bessel functions",
        printed="(not in the paper)",
        derived=f"Phi = {forms['Phi']}, Psi = {forms['Psi']}, It(m) = sum_p exp(-x) I_(m+pn)(x), "
                f"x = 2/h^2; agrees with the direct sums to {errb:.1e}",
        verdict="confirmed",
        note="From exp(x cos z) = sum_l I_l(x) exp(i l z) and the discrete orthogonality of "
             "exp(i m z_j); the p=0 term is the continuum limit n -> infinity."))

    # --- where the continuum limits hold (paper's ring, n = 200, h = 0.79 dTheta)
    n5, h5 = 200, 0.79 * 2 * np.pi / 200
    k5 = np.arange(1, 101)
    ph5, _ = lattice_sums(k5, n5, h5)
    err_cont = np.max(np.abs(lattice_sums_bessel(k5, n5, h5, aliases=False)[0] / ph5 - 1))
    err_loc = np.max(np.abs(lattice_sums_local(k5, n5, h5)[0] / ph5 - 1))
    err_line = np.max(np.abs(lattice_sums_line(k5, n5, h5)[0] / ph5 - 1))
    err_19 = np.abs(phi_long_wavelength(k5, n5, h5) / ph5 - 1)
    k_10 = int(k5[np.argmax(err_19 > 0.1)])
    checks.append(_check(
        id="continuum_limits", title="where the continuum approximations of the sums hold",
        printed="only nearby particles contribute; sum replaced by an infinite sum, then by an integral",
        derived=f"n=200, h=0.79 dTheta, k=1..100: largest relative error of Phi from the ring "
                f"continuum (Bessel p=0) {err_cont:.2f}, the local continuum {err_loc:.2f}, the "
                f"infinite straight lattice (aliases kept) {err_line:.1e}; derived (19) is off by "
                f">10% from k = {k_10} (hk = {k_10 * h5:.2f}) on",
        verdict="differs",
        note="The infinite-sum step (straight discrete lattice) is excellent (curvature O(h^2)); the "
             "integral step fails at short wavelengths unless h/dTheta >~ 2 (aliasing error "
             "~exp(-(pi h/dTheta)^2/4)), and the paper's ring (epsilon = 4/9 means h = 0.78 dTheta) "
             "is not in that regime. The fastest-growing modes are exactly those short waves.",
        data={"continuum": err_cont, "local": err_loc, "line": err_line, "k_19_10pct": k_10}))

    # --- (19)
    printed = printed_phi_19()
    derived = derived_phi_19()
    ratio = sp.simplify(derived / printed)
    phi_loc, psi_loc = derived_local_sums()
    n2 = 2000
    h2 = 4 * 2 * np.pi / n2          # h/dTheta = 4, h = 0.0126: deep in the continuum, hk small at k=5
    ex, _ = lattice_sums(5, n2, h2)
    lw = phi_long_wavelength(5, n2, h2)
    checks.append(_check(
        id="eq19", title="long-wavelength lattice sum Phi, (19)",
        printed=str(printed), derived=str(derived),
        verdict="corrected",
        note=f"Derived (SymPy) from the paper's own recipe (1-cos kz ~ k^2 z^2/2, 1+cos z ~ 2, "
             f"sum -> integral dz/dTheta, Gaussian W = exp(-z^2/h^2)/(pi h^2)) and as the k^2 term "
             f"of the local continuum limit Phi = {phi_loc}; derived/printed = {ratio}. "
             f"Numerically, n={n2}, h=4 dTheta, k=5: exact sum {ex:.6g}, derived form {lw:.6g}, "
             f"printed form {4 * lw:.6g}. The printed coefficient is 4 times too large. "
             f"Also Psi ~ {psi_loc} (= Phi/k at long wavelength)."))

    # --- (20)
    alpha, c, eps = sp.symbols("alpha c epsilon", positive=True)
    g = 2 * alpha * c * h / eps
    gamma_derived = sp.simplify(-3 * sp.I * g * derived)
    gamma_printed_20 = -6 * alpha * sp.I * c / (eps * sp.sqrt(sp.pi) * d) * (h * k) ** 2
    from_printed_19 = sp.simplify(-3 * sp.I * g * printed - gamma_printed_20)
    checks.append(_check(
        id="eq20", title="long-wavelength growing root omega = gamma = -3 i g Phi, (20)",
        printed=str(gamma_printed_20), derived=str(gamma_derived),
        verdict="corrected",
        note=f"(20) follows from (18) and the printed (19) (difference {from_printed_19}), so it "
             f"inherits the factor 4: with the derived (19) the coefficient is 3/2, not 6; growth "
             f"rate 3 g Phi = {sp.simplify(3 * g * derived)} per unit tau (tau in 1/Omega). h and c "
             f"are in ring units (h/a, c sqrt(a/GM))."))

    # --- stability conditions
    exact_roots = _exact_root_signs()
    sym = stability_continuum_symbolic()
    scan = stability_scan()
    scan_eta = stability_scan(n_values=(12, 200), eta2_over_h2=0.01)
    for cid, name, text in (("stability_2Phi_minus_Psi", "minus", "2 Phi - Psi >= 0 for all k (mode omega ~ 1 + gamma stable)"),
                            ("stability_2Phi_plus_Psi", "plus", "2 Phi + Psi >= 0 for all k (mode omega ~ -1 + gamma stable)")):
        bracket, decomp, diff = sym[name]
        worst, where = scan[name]
        n_counter = sum(1 for cc in scan["counterexamples"] + scan_eta["counterexamples"] if cc[0] == name)
        verdict = "confirmed" if (diff == 0 and n_counter == 0) else "differs"
        branch = 1 if name == "minus" else 2
        if exact_roots is not None:
            worst_rate = exact_roots[branch]
            text_exact = (f" Exact roots of (15) (paper's ring, n=200, r=0.9, h/dTheta in 0.5, 0.79, 2; "
                          f"all k >= 1): largest growth rate of this branch {worst_rate:.3e} per 1/Omega "
                          f"({'all damped' if worst_rate < 0 else 'SOME GROW'}).")
            if worst_rate >= 0:
                verdict = "differs"
        else:
            text_exact = ""
        checks.append(_check(
            id=cid, title=f"stability condition {text.split(' for')[0]}",
            printed=text,
            derived=f"continuum: bracket {bracket} = {decomp} >= 0 (SymPy difference {diff}); "
                    f"exact sums: {scan['cases'] + scan_eta['cases']} (n, h, k) cases, "
                    f"{n_counter} counterexamples, smallest (2Phi{'-' if name == 'minus' else '+'}Psi)/(2Phi+|Psi|) "
                    f"= {worst:.3g} at (n, h/dTheta, k) = {where}",
            verdict=verdict,
            note="Continuum proof: I_m(x) decreases in m >= 0. The discrete scan covers n in "
                 "(6, 12, 50, 200, 1000), h/dTheta in 0.2..5, all k = 1..n-1, and eta^2 = 0.01 h^2 "
                 "for n in (12, 200)." + text_exact,
            data={"scan": scan, "scan_eta": scan_eta}))

    # --- epsilon = 4/9
    n3 = 200
    h49 = h_for_epsilon(n3, 4 / 9)
    dth = 2 * np.pi / n3
    eps_cont = h49 / (math.sqrt(math.pi) * dth)
    checks.append(_check(
        id="epsilon_4_9", title="epsilon ~ 4/9 from the summation density",
        printed="epsilon ~ 4/9 (h not stated)",
        derived=f"epsilon(n=200, h) = 4/9 at h = {h49 / dth:.4f} dTheta = {h49:.5f} a "
                f"(continuum epsilon = h/(sqrt(pi) dTheta) would give {eps_cont:.4f} there)",
        verdict="confirmed",
        note="epsilon = (1/pi) sum_j exp(-r_ij^2/h^2) with the self term (1/pi) included; it equals "
             "4/9 only for h close to 0.79 dTheta, i.e. a smoothing length about 0.8 of the particle "
             "spacing, consistent with the paper's 'particle spacing of order h'.",
        data={"h_over_dtheta": h49 / dth, "h": h49}))

    # --- tau_nu, and the A4 term in the spectrum
    checks.append(_tau_nu_check())
    for extra in (_a4_spectrum_check(), _gamma_small_check()):
        if extra is not None:
            checks.append(extra)

    # --- short wavelengths grow fastest
    n4 = 200
    hs = np.array([0.5, 0.79, 1.0, 2.0]) * 2 * np.pi / n4
    kmax = []
    for hv in hs:
        ph, _ = lattice_sums(np.arange(0, n4 // 2 + 1), n4, hv)
        kmax.append(int(np.argmax(ph)))
    checks.append(_check(
        id="short_wavelength_fastest", title="the fastest growth is at short wavelength",
        printed="most rapid growth for short wavelengths; wavelength ~ a particle spacing grows fastest",
        derived=f"n=200: k of the largest Phi for h/dTheta = 0.5, 0.79, 1, 2: {kmax} "
                f"(k = n/2 is a wavelength of two particle spacings)",
        verdict="confirmed",
        note="Phi(k) (which sets the first-order growth 3 g Phi of (18)) is largest at the shortest "
             "wavelength the lattice carries, lambda = 2 dTheta, for h/dTheta up to at least 2; the "
             "local limit (1-exp(-(hk)^2/4))/(sqrt(pi) h dTheta) would place it at hk >> 1."))
    return checks


def _tau_nu_check():
    alpha, c, eps, dth = 0.07, 0.05, 4 / 9, 2 * np.pi / 200
    tau = tau_nu_printed(alpha, c, eps, dth)
    radius = 0.9
    c_ring = c * math.sqrt(radius)
    tau_corr = 4 * tau_nu_printed(alpha, c_ring, eps, dth)
    note = (f"The printed formula gives {tau:.4f} in units of the section-2 time tau, i.e. 1/Omega: "
            f"{tau / (2 * np.pi):.4f} rotation periods, not 1.178 rotation periods. It is the "
            f"e-folding time of (20) at hk = 1 (the (hk)^2 is dropped). With the derived (19) "
            f"(factor 4) and c in ring units (c sqrt(a/GM) = {c_ring:.4f} at a = 0.9) the same "
            f"expression is {tau_corr:.3f}/Omega = {tau_corr / (2 * np.pi):.3f} rotation periods at hk = 1.")
    data = {"tau_printed_formula": tau, "tau_periods": tau / (2 * np.pi),
            "tau_corrected_hk1": tau_corr}
    try:
        from ringtheory.spectrum import growth_rates, h_range_prediction
    except ImportError as exc:  # the spectrum needs ringtheory.dispersion (issue 2)
        note += f" Exact-theory prediction unavailable: {exc}."
    else:
        rows = h_range_prediction()
        data["exact"] = rows
        txt = "; ".join(f"h/dTheta={r['h_over_dtheta']:.2f}: eps={r['epsilon']:.3f}, fastest k="
                        f"{r['fastest_k']} (hk={r['fastest_k'] * r['h'] / 0.9:.2f}), e-folding "
                        f"{r['efolding_periods']:.3f} periods "
                        f"(full model: k={r['fastest_k_full']}, {r['efolding_periods_full']:.3f}; "
                        f"first order (18) at that k: {r['first_order_periods']:.3f})"
                        for r in rows)
        best = min(r["efolding_periods"] for r in rows)
        worst = max(r["efolding_periods"] for r in rows)
        note += (" Exact roots of (15) for the paper's ring (n=200, r=0.9, alpha=0.07, c=0.05, "
                 "eta^2=0.01 h^2, epsilon from the summation density): " + txt + ". "
                 f"So the fastest mode (wavelength {min(200 / r['fastest_k'] for r in rows):.1f}-"
                 f"{max(200 / r['fastest_k'] for r in rows):.1f} particle spacings) e-folds in "
                 f"{best:.2f}-{worst:.2f} rotation periods over this range of h, at hk > 1, "
                 "far outside the hk << 1 regime of tau_nu.")
    return _check(
        id="tau_nu", title="viscous time scale tau_nu ~ 1.178 rotation periods",
        printed="tau_nu ~ eps sqrt(pi) dTheta/(6 alpha c) ~ 1.178 rotation periods",
        derived=f"{tau:.4f} (units of 1/Omega) = {tau / (2 * np.pi):.4f} rotation periods",
        verdict="corrected", note=note, data=data)


def _exact_root_signs():
    """Largest -Im(omega) over k >= 1 per root branch of (15) for the paper's ring, or None."""
    try:
        from ringtheory.spectrum import growth_rates
        worst = np.full(3, -np.inf)
        for hr in (0.5, 0.79, 2.0):
            sp_ = growth_rates(200, 0.9, hr * 2 * np.pi / 200 * 0.9, 0.07, 0.05, model="paper")
            worst = np.maximum(worst, np.max(-sp_.omega[1:].imag, axis=0))
    except ImportError:
        return None
    return worst


def _gamma_small_check():
    """The consistency condition after (20), |gamma| << 1, on the exact spectrum (or None)."""
    try:
        from ringtheory.spectrum import first_order_growth, growth_rates
        n, radius, alpha, c = 200, 0.9, 0.07, 0.05
        h = h_for_epsilon(n, 4 / 9) * radius
        sp_ = growth_rates(n, radius, h, alpha, c, model="paper")
        fo = first_order_growth(sp_)
    except ImportError:
        return None
    dth = 2 * np.pi / n
    printed_value = alpha * c / (4 / 9 * math.sqrt(math.pi) * dth)
    kf = sp_.fastest_k
    gam = float(-sp_.omega[kf, 0].imag)
    err = float(fo[kf] / sp_.growth_rate[kf] - 1)
    return _check(
        id="gamma_small", title="consistency condition |gamma| << 1 after (20)",
        printed="alpha c / (epsilon sqrt(pi) dTheta) << 1",
        derived=f"with the printed inputs alpha c/(eps sqrt(pi) dTheta) = {printed_value:.3f}; but at "
                f"the fastest mode of the paper's ring (h = {h / radius / dth:.2f} dTheta, k = {kf}, "
                f"hk = {kf * h / radius:.2f}) the exact |Im gamma| = {gam:.3f}, and (18) is off by "
                f"{err:+.1%}",
        verdict="differs",
        note="|gamma| from (20) is 6 (3/2 once (19) is corrected) (hk)^2 alpha c/(eps sqrt(pi) "
             "dTheta); the printed condition drops both the numerical factor and the (hk)^2. The "
             "fastest modes have hk > 2, where gamma is not small and the first-order root (18) "
             "overestimates the growth.",
        data={"printed_condition": printed_value, "gamma_fastest": gam, "first_order_error": err})


def _a4_spectrum_check():
    """Effect on the spectrum of the A4 term the paper drops (needs ringtheory.spectrum)."""
    try:
        from ringtheory.spectrum import growth_rates
        sp_ = growth_rates(200, 0.9, 0.79 * 2 * np.pi / 200 * 0.9, 0.07, 0.05, model="paper")
    except ImportError:
        return None
    sf = growth_rates(200, 0.9, 0.79 * 2 * np.pi / 200 * 0.9, 0.07, 0.05, model="full")
    grow = float(np.max(np.abs(sf.growth_rate[1:] / sp_.growth_rate[1:] - 1)))
    d_p = -sp_.omega[1, 1:].imag
    d_f = -sf.omega[1, 1:].imag
    return _check(
        id="A4_spectrum", title="dropping the first term of (A4): effect on the mode frequencies",
        printed="0 < zeta << 1, so the first term of (A4) can be neglected",
        derived=f"n=200, r=0.9, h=0.79 dTheta: unstable-mode growth rates change by at most "
                f"{grow:.1e} (relative, all k); at k=1 the omega~+1 / omega~-1 growth rates go from "
                f"{d_p[0]:.3e} / {d_p[1]:.3e} (paper) to {d_f[0]:.3e} / {d_f[1]:.3e} (full) per 1/Omega",
        verdict="differs",
        note="For the unstable omega ~ gamma mode the drop is harmless. For the epicyclic "
             "omega ~ +-1 modes at long wavelength it is not: (sigma'_j - sigma'_i) sin z ~ k z^2 and "
             "(q'_i + q'_j)(1 - cos z) ~ z^2 are of the same order when k ~ 1, so zeta << 1 alone does "
             "not justify it; their damping changes by a factor ~2 at k = 1 (both stay damped).",
        data={"growth_rel_change": grow})


def _sums_from_sph_force(k, n, h, eta2, alpha=0.07, c=0.05):
    r"""Independent route to (Phi, Psi): the 2D SPH viscous pair force on particle 0.

    Builds the unperturbed ring (ring units, Omega = 1) with tangential velocity
    perturbations :math:`\dot\sigma_j = \cos k\Theta_j` (for Phi) and
    :math:`\sin k\Theta_j` (for Psi), evaluates

    .. math::

        \mathbf F_0 = \sum_j \frac{m_j}{\rho_j}\alpha c h
        \frac{\mathbf v_{0j}\cdot\mathbf r_{0j}}{r_{0j}^2+\eta^2}\nabla_0 W_{0j},
        \quad \nabla_0 W = -\frac{2\mathbf r_{0j}}{h^2}W,\quad m/\rho = h^2/\epsilon,

    with plain 2-vectors, and reads off :math:`F_\phi = -g\Phi`,
    :math:`F_r = -g\Psi` (from (11), (12) with :math:`g = 2\alpha c h/\epsilon`).
    Used by :func:`equation_checks` and the tests; a pair loop, for small n.
    """
    k = np.atleast_1d(as_integer(k, "k"))
    eps = 0.5  # any positive value: it cancels between m/rho and g
    g = 2 * alpha * c * h / eps
    theta = 2 * np.pi * np.arange(n) / n
    pos = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    tang = np.stack([-np.sin(theta), np.cos(theta)], axis=1)
    phi = np.empty(k.shape)
    psi = np.empty(k.shape)
    for idx, kv in enumerate(k):
        out = []
        for pert in (np.cos(kv * theta), np.sin(kv * theta)):
            vel = tang * (1.0 + pert)[:, None]   # F is linear in the velocities
            vel0 = tang * 1.0
            force = np.zeros(2)
            for j in range(1, n):
                rij = pos[0] - pos[j]
                r2 = rij @ rij
                W = math.exp(-r2 / h**2) / (math.pi * h**2)
                gradW = -2.0 * rij / h**2 * W
                vij = (vel[0] - vel[j]) - (vel0[0] - vel0[j])
                force += (h**2 / eps) * alpha * c * h * (vij @ rij) / (r2 + eta2) * gradW
            out.append(force)
        f_cos, f_sin = out
        # particle 0 sits at theta = 0: radial = x, azimuthal = y
        phi[idx] = -f_cos[1] / g
        psi[idx] = -f_sin[0] / g
    return phi, psi
