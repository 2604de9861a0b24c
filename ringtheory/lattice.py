"""Lattice sums :math:`\\Phi(k)`, :math:`\\Psi(k)` and :math:`\\epsilon` of a discrete SPH ring.

Paper, section 2, from (13) to (20).  A ring of ``n`` equally spaced particles
(spacing :math:`\\Delta\\Theta = 2\\pi/n`) in *ring units* (lengths divided by the
ring radius ``a``), with the paper's Gaussian kernel on the chord distance, has the sums printed after (14).

Design notes: ``docs/design/lattice.rst``.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ringtheory._validation import (
    as_integer,
    as_positive,
    nonnegative_scalar,
    positive_scalar,
    ring_particles,
)
from ringtheory.model import kernel_expression
from ringtheory.paper_setup import RING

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
]

#: (k, neighbour) pairs per block in :func:`lattice_sums` (~32 MB per float array)
_BLOCK_ELEMENTS = 4_000_000


def _ring_args(n, h):
    n = ring_particles(n)
    h = positive_scalar(h, "h")
    return n, h


def _reduce_k(k, n):
    """``k`` (integer array) reduced into ``(-n/2, n/2]`` as floats: the sums have period n in k."""
    return (np.mod(k + (n - 1) // 2, n) - (n - 1) // 2).astype(float)


#: alias terms at most: the Poisson/alias sums below need ~13/(n h) of them
_MAX_ALIASES = 10_000


def _check_aliases(n, h, what):
    """Refuse an h for which the alias sum of ``what`` would need more than _MAX_ALIASES terms.

    The p-th alias carries ``exp(-(h n p)^2/4)`` (line) or ``ive(n p, 2/h^2)``
    ``~ exp(-(h n p)^2/4)`` (Bessel): below 1e-18 of the first for ``h n p > 13``.
    """
    if not n * h * _MAX_ALIASES > 13.0:
        raise ValueError(f"h={h!r} is too small for {what} with n={n}: its alias sum needs "
                         f"~{13.0 / (n * h):.3g} terms (> {_MAX_ALIASES}); use lattice_sums "
                         f"(the direct sum) there")


# The Gaussian of the lattice sums, for any float h.  The SPH hot paths evaluate the
# same kernel through ringtheory.sph.kernel (_gaussian, _norm), a layer above this one,
# so these two forms (r2 / h^2 here, r2 * (-1/h^2) there) are the kernel's only homes.

def _h2_in_range(h2):
    """h^2 a finite normal float (no OverflowError of ``h**2``, no 0/0 of an underflow)."""
    return 0.0 < h2 < math.inf and h2 >= np.finfo(float).tiny


def _over_h2(r2, h):
    """``r2 / h^2`` without the OverflowError of the Python float ``h**2`` (h = 1e160)
    and without the 0/0 of an underflowed ``h^2`` (h = 1e-200)."""
    h2 = h * h
    if _h2_in_range(h2):
        return r2 / h2
    with np.errstate(over="ignore"):
        return (r2 / h) / h


def _gaussian(r2, h):
    """``exp(-r^2/h^2)`` for any float h > 0 (0 where it underflows)."""
    with np.errstate(under="ignore"):
        return np.exp(-_over_h2(r2, h))


def _kernel(r2, h):
    """``W = exp(-r^2/h^2)/(pi h^2)`` for any float h > 0 (0 where it underflows)."""
    h2 = h * h
    if _h2_in_range(h2):
        return _gaussian(r2, h) / (np.pi * h2)
    with np.errstate(over="ignore", under="ignore"):
        return _gaussian(r2, h) / (np.pi * h) / h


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

    Examples
    --------
    >>> from ringtheory import lattice_sums
    >>> Phi, Psi = lattice_sums(10, 200, 0.0245)     # k = 10 on a ring of 200, h in ring units
    >>> round(float(Phi), 4), round(float(Psi), 4)
    (10.308, 1.0217)
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    eta2 = nonnegative_scalar(eta2, "eta2")
    return _lattice_sums(k, n, h, eta2)


def _lattice_sums(k, n, h, eta2):
    """:func:`lattice_sums` without the checks (``k`` an int64 array, n, h, eta2 checked)."""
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

    Examples
    --------
    >>> from ringtheory import ring_epsilon
    >>> from ringtheory.lattice import h_for_epsilon
    >>> import math
    >>> round(float(ring_epsilon(200, 2 * math.pi / 200)), 4)   # h = the spacing
    0.5643
    >>> round(float(h_for_epsilon(200, 4 / 9)), 5)                        # the paper's 4/9
    0.02463
    """
    n, h = _ring_args(n, h)
    return _ring_epsilon(n, h)


def _ring_epsilon(n, h):
    """:func:`ring_epsilon` without the checks."""
    j = np.arange(1, n)
    r2 = 4.0 * np.sin(np.pi * j / n) ** 2
    return float((1.0 + np.sum(_gaussian(r2, h))) / np.pi)


def h_for_epsilon(n, epsilon=RING.epsilon):
    r"""Smoothing length (ring units) at which :func:`ring_epsilon` equals ``epsilon``.

    :math:`\epsilon(h)` rises monotonically from :math:`1/\pi` (h -> 0, self term
    only) to :math:`n/\pi` (h -> infinity), so the root is unique for
    :math:`1/\pi < \epsilon < n/\pi`.

    Returns
    -------
    float
        ``h`` in units of the ring radius (divide by :math:`2\pi/n` for h/ΔΘ).

    Examples
    --------
    >>> from ringtheory.lattice import h_for_epsilon, ring_epsilon
    >>> h = h_for_epsilon(200)                    # epsilon = 4/9, the paper's ring
    >>> round(h, 6), round(ring_epsilon(200, h), 6)
    (0.024633, 0.444444)
    """
    from scipy.optimize import brentq

    n = ring_particles(n)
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
    """The SymPy symbols of this module: ``dict`` with ``k, h, n, dTheta, zeta, x, p``.

    Examples
    --------
    >>> from ringtheory.lattice import symbols
    >>> sorted(symbols())
    ['dTheta', 'h', 'k', 'n', 'p', 'x', 'zeta']
    """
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
    r"""The paper's (19) as printed: :math:`\Phi \approx k^2 h/(\sqrt\pi\,\Delta\Theta)`.

    Examples
    --------
    >>> from ringtheory.lattice import printed_phi_19
    >>> print(printed_phi_19())
    h*k**2/(sqrt(pi)*DeltaTheta)
    """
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

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.lattice import derived_local_sums, symbols
    >>> Phi, Psi = derived_local_sums()
    >>> s = symbols()
    >>> sp.simplify(sp.diff(Psi, s["k"]).subs(s["k"], 0) - s["h"] / (4 * sp.sqrt(sp.pi) * s["dTheta"]))
    0
    """
    import sympy as sp

    s = symbols()
    k, h, d, z = s["k"], s["h"], s["dTheta"], s["zeta"]
    W = kernel_expression(z**2, h)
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

    Examples
    --------
    The derived (19) is a quarter of the printed one:

    >>> import sympy as sp
    >>> from ringtheory.lattice import derived_phi_19, printed_phi_19
    >>> sp.simplify(printed_phi_19() / derived_phi_19())
    4
    """
    import sympy as sp

    s = symbols()
    k, h, d, z = s["k"], s["h"], s["dTheta"], s["zeta"]
    W = kernel_expression(z**2, h)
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

    Examples
    --------
    >>> from ringtheory import phi_long_wavelength
    >>> round(float(phi_long_wavelength(10, 200, 0.0245)), 2)
    11.0
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    return np.asarray(_phi_long_wavelength_numeric()(k.astype(float), h, 2 * np.pi / n))[()]


@functools.cache
def _local_numeric():
    import sympy as sp
    from sympy.codegen.cfunctions import expm1

    from ringtheory._lambdify import numeric

    s = symbols()
    k, h, d = s["k"], s["h"], s["dTheta"]
    phi, psi = derived_local_sums()
    # the same Phi as -expm1(-(hk)^2/4)/(sqrt(pi) h dTheta): the derived form
    # (e^u - 1) e^-u overflows to inf * 0 for hk > 53 and cancels for hk << 1
    phi_num = -expm1(-(h * k) ** 2 / 4) / (sp.sqrt(sp.pi) * h * d)
    if sp.simplify(phi_num.rewrite(sp.exp) - phi) != 0:   # pragma: no cover - a SymPy bug
        raise RuntimeError(f"expm1 form of the local Phi differs from {phi}")
    return numeric([k, h, d], [phi_num, psi])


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

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.lattice import lattice_sums, lattice_sums_local
    >>> k = np.array([1, 10, 50])
    >>> Phi, Psi = lattice_sums_local(k, 200, 0.0246)                  # the paper's ring, epsilon ~ 4/9
    >>> np.round(Phi, 3).tolist(), np.round(Psi, 3).tolist()
    ([0.11, 10.961, 229.903], [0.11, 1.088, 3.783])
    >>> np.round(lattice_sums(k, 200, 0.0246)[0], 3).tolist()    # the exact Phi: lower
    [0.105, 10.373, 208.998]
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    kr = _reduce_k(k, n)
    with np.errstate(over="ignore", under="ignore"):   # h^2 of h = 1e300 is inf (exp -> 0)
        phi, psi = _local_numeric()(np.abs(kr), np.float64(h), 2 * np.pi / n)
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

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.lattice import derived_line_sums, derived_local_sums
    >>> Phi_p, Psi_p = derived_line_sums()
    >>> q = [x for x in Phi_p.free_symbols if x.name == "q"][0]
    >>> Phi_loc, Psi_loc = derived_local_sums()
    >>> sp.simplify(Phi_p.subs(q, 0) - Phi_loc) == 0        # p = 0: the local limit
    True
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

    ``h`` with ``n h < 1.3e-3`` (more than 1e4 aliases) is refused: use
    :func:`lattice_sums` there.

    Returns
    -------
    Phi, Psi : float arrays with the shape of ``k`` (no :math:`\eta`)

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.lattice import lattice_sums, lattice_sums_line
    >>> k = np.array([1, 10, 50])
    >>> Phi, Psi = lattice_sums_line(k, 200, 0.0246)                  # the paper's ring, epsilon ~ 4/9
    >>> np.round(Phi, 3).tolist(), np.round(Psi, 3).tolist()
    ([0.105, 10.374, 209.018], [0.105, 1.028, 3.235])
    >>> bool(np.allclose((Phi, Psi), lattice_sums(k, 200, 0.0246), rtol=1e-3))     # O(h**2)
    True
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    if n * h > 110.0:
        # |k + n p| >= n/2 for p != 0: every alias term is below e^-(hn)^2/16 < e^-756 of the
        # p = 0 term (exactly 0 in float64), and the p = 0 term is the local form
        return lattice_sums_local(k, n, h)
    _check_aliases(n, h, "the line sums")
    f = _line_numeric()
    kf = _reduce_k(k, n)           # the alias sum has period n in k: start at its largest terms
    d = 2 * np.pi / n
    hf = np.float64(h)             # h^2 of h = 1e300 is inf (the terms -> 0), not OverflowError
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        phi, psi = (np.asarray(v, dtype=float) * np.ones_like(kf) for v in f(kf, 0.0, hf, d))
        for p in range(1, _MAX_ALIASES + 1):
            a1, b1 = f(kf, n * p, hf, d)
            a2, b2 = f(kf, -n * p, hf, d)
            add_phi, add_psi = a1 + a2, b1 + b2
            phi, psi = phi + add_phi, psi + add_psi
            scale = np.abs(phi) + np.abs(psi) + 1e-300
            if np.all(np.abs(add_phi) + np.abs(add_psi) <= 1e-17 * scale):
                break
    if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(psi))):
        raise ValueError(f"the line sums overflow the float range for h={h!r}, n={n}")
    return phi[()], psi[()]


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

    Examples
    --------
    >>> from ringtheory.lattice import bessel_sums_symbolic
    >>> forms = bessel_sums_symbolic()
    >>> {"Phi", "Psi", "epsilon", "Phi_cont", "Psi_cont", "epsilon_cont"} <= set(forms)
    True
    >>> "ScaledBesselI" in str(forms["Psi_cont"])         # the continuum limit, p = 0
    True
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

    m = np.mod(np.asarray(m, dtype=float), n)      # the sum over p has period n in m
    total = sc.ive(m, x)
    for p in range(1, _MAX_ALIASES + 1):
        add = sc.ive(np.abs(m + p * n), x) + sc.ive(np.abs(m - p * n), x)
        total = total + add
        if np.all(add <= 1e-18 * total):
            break
    return total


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

    ``aliases=True`` refuses ``n h < 1.3e-3`` (more than 1e4 aliases), both
    forms ``h < 1.05e-154`` (``x = 2/h^2`` overflows): use :func:`lattice_sums`.

    Returns
    -------
    Phi, Psi : float arrays with the shape of ``k`` (no :math:`\eta`)

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.lattice import lattice_sums, lattice_sums_bessel
    >>> k = np.array([1, 10, 50])
    >>> Phi, Psi = lattice_sums_bessel(k, 200, 0.0246)                  # the paper's ring, epsilon ~ 4/9
    >>> np.round(Phi, 3).tolist(), np.round(Psi, 3).tolist()
    ([0.105, 10.373, 208.998], [0.105, 1.028, 3.235])
    >>> bool(np.allclose((Phi, Psi), lattice_sums(k, 200, 0.0246), rtol=1e-10))    # exact
    True
    """
    k = as_integer(k, "k")
    n, h = _ring_args(n, h)
    f, ive = _bessel_numeric()
    x = _bessel_x(n, h, aliases)
    # the lattice carries k modulo n (exact for the aliased form, the continuum form applies
    # to k in (-n/2, n/2]); reducing first keeps the alias sums at their largest terms
    kf = _reduce_k(k, n)
    if aliases:
        tab = [_aliased_ive(m, n, x) for m in (0 * kf, 0 * kf + 1, kf, kf + 1, kf - 1)]
    else:
        tab = [ive(np.abs(m), x) for m in (0 * kf, 0 * kf + 1, kf, kf + 1, kf - 1)]
    with np.errstate(over="ignore"):       # h^2 of h = 1e300 is inf: the sums are 0 there
        phi, psi = f(kf, n, np.float64(h), *tab)
    return np.asarray(phi)[()], np.asarray(psi)[()]


def _bessel_x(n, h, aliases):
    """``x = 2/h^2`` for the Bessel forms, refusing the h where the form cannot be summed."""
    if aliases:
        _check_aliases(n, h, "the aliased Bessel sums")
    with np.errstate(under="ignore"):
        x = (2.0 / h) / h                  # no OverflowError of the Python float h**2
    if not math.isfinite(x):
        raise ValueError(f"h={h!r} is too small for the Bessel forms: x = 2/h^2 overflows")
    return x


def ring_epsilon_bessel(n, h, *, aliases=True):
    r"""Closed-form :math:`\epsilon = (n/\pi)\tilde I_0` (:func:`bessel_sums_symbolic`).

    Examples
    --------
    >>> from ringtheory.lattice import ring_epsilon, ring_epsilon_bessel
    >>> round(ring_epsilon_bessel(200, 0.0246), 6), round(ring_epsilon(200, 0.0246), 6)
    (0.443883, 0.443883)
    """
    n, h = _ring_args(n, h)
    x = _bessel_x(n, h, aliases)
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

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.lattice import bessel_asymptotic_phi, symbols
    >>> s = symbols()
    >>> target = s["n"] * s["k"]**2 * s["h"] / (8 * sp.pi**sp.Rational(3, 2))
    >>> sp.simplify(bessel_asymptotic_phi(order=1) - target) == 0      # the derived (19)
    True
    """
    import sympy as sp

    s = symbols()
    h, x = s["h"], s["x"]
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

    Examples
    --------
    >>> from ringtheory.lattice import stability_continuum_symbolic
    >>> conditions = stability_continuum_symbolic()
    >>> [conditions[key][2] for key in ("minus", "plus")]     # bracket - decomposition
    [0, 0]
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

    Examples
    --------
    >>> from ringtheory.lattice import stability_scan
    >>> scan = stability_scan((6, 12), (0.5, 1.0))
    >>> scan["cases"], scan["counterexamples"]
    (32, [])
    >>> round(scan["minus"][0], 6), scan["minus"][1]        # worst case of 2 Phi - Psi >= 0
    (0.333333, (6, 1.0, 1))
    """
    if h_over_dtheta is None:
        h_over_dtheta = (0.2, 0.3, 0.5, 0.79, 1.0, 1.5, 2.0, 3.0, 5.0)
    n_values = [ring_particles(v, "n_values") for v in np.atleast_1d(n_values)]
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
    :math:`(hk)^2`).  ``c`` should be in ring units, :math:`c\sqrt{a/GM}` (so at a
    fixed code-unit c, :math:`\tau_\nu` grows as :math:`\sqrt{GM}` in units of
    :math:`1/\Omega`; in code time it is :math:`\tau_\nu\,a^{3/2}/\sqrt{GM}`).

    Examples
    --------
    The paper's ring: about 1.24 in tau, 0.198 rotation periods (printed: "1.178 periods"):

    >>> import math
    >>> from ringtheory.lattice import tau_nu_printed
    >>> from ringtheory.paper_setup import RING
    >>> tau = tau_nu_printed(RING.alpha, RING.c_ring, RING.epsilon, RING.dtheta)
    >>> round(tau, 4), round(tau / (2 * math.pi), 4)
    (1.2422, 0.1977)
    """
    alpha = positive_scalar(alpha, "alpha")
    c = positive_scalar(c, "c")
    epsilon = positive_scalar(epsilon, "epsilon")
    dtheta = positive_scalar(dtheta, "dtheta")
    return epsilon * math.sqrt(math.pi) * dtheta / (6 * alpha * c)
