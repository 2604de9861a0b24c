"""The local (shearing-sheet) dispersion relation of a thin viscous Keplerian disc.

SymPy linearises the 2D continuity and momentum equations in the shearing sheet (x radial,
y azimuthal, frame rotating at Omega, background ``v_y = -q Omega x``, uniform Sigma_0) with
isothermal pressure ``c^2`` (c may be 0: the paper's SPH has no pressure) and the viscous
stress ``T = Sigma nu (grad v + grad v^T - lambda I div v) + Sigma zeta I div v``,
``nu = nu0 (Sigma/Sigma_0)^beta``, ``zeta = (zeta/nu) nu``.  ``convention="2d"`` (default,
the continuum statement's) has lambda = 1, ``"3d"`` has lambda = 2/3 (Schmit & Tscharnuter
1995; Speith & Kley 2003); the same stress has ``zeta_2d = zeta_3d + nu/3``.  Axisymmetric
perturbations ``exp(i k x + s t)`` (Re s > 0 grows) give a cubic in s: the epicyclic pair
``s ~ +-i sqrt(kappa^2 + c^2 k^2)``, ``kappa^2 = 2 (2 - q) Omega^2``, and the secular root
``s ~ 0``.  The uniform sheet has no accretion flow: Pringle's ``v_r ~ nu / r`` is dropped.

Why the axisymmetric relation governs the m = 1 eccentric mode: a non-axisymmetric sheet wave
is sheared, ``k_x(t) = k_x0 + q Omega k_y t``, and only transient; but a tightly wound m-armed
free oscillation of the slow branch (local frequency ``m Omega - kappa``) winds at ``dk/dt =
-d(m Omega - kappa)/dr``: for m = 1 zero in a Keplerian disc, kappa = Omega (the sheet, with
constant kappa, keeps the shear ``q Omega m / r`` and misses the cancellation).  A slowly
precessing m = 1 mode with ``k >> 1/r`` is thus locally an axisymmetric free epicyclic
oscillation (``omega - Omega = -kappa``): it grows at the epicyclic branch's Re s at the same
k, which is why no shearing-wave solution is given here.

Roots are numbers from the SymPy coefficients (:func:`ringtheory._lambdify.numeric`): the
companion matrix's eigenvalues, Newton-polished, in the order of :func:`growth_rates`.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ringtheory import _validation as _v
from ringtheory._lambdify import numeric

__all__ = [
    "CONVENTIONS",
    "symbols",
    "linear_operator",
    "background_residuals",
    "dispersion_relation_symbolic",
    "dispersion_coefficients_symbolic",
    "small_nu_rates_symbolic",
    "epicyclic_growth_symbolic",
    "critical_beta_symbolic",
    "hypothesis_growth",
    "zeta_in_convention",
    "dispersion_coefficients",
    "growth_rates",
    "operator_eigenvalues",
    "small_nu_rates",
    "fastest_growth",
    "FastestGrowth",
    "annulus_local_growth",
    "AnnulusLocalGrowth",
]

#: stress convention -> the coefficient lambda (an exact fraction) of ``-lambda I div v``
CONVENTIONS = {"2d": "1", "3d": "2/3"}


@dataclass(frozen=True)
class Symbols:
    """The SymPy symbols of the shearing sheet (see :func:`symbols`)."""

    s: object
    k: object
    Omega: object
    nu: object
    zeta_over_nu: object
    beta: object
    c: object
    q: object

    @property
    def args(self):
        """The argument order of every lambdified function: ``(k, Omega, nu, z, beta, c, q)``."""
        return (self.k, self.Omega, self.nu, self.zeta_over_nu, self.beta, self.c, self.q)


@functools.cache
def symbols():
    """The symbols ``s, k, Omega, nu, zeta_over_nu, beta, c, q`` (a :class:`Symbols`).

    Examples
    --------
    >>> from ringtheory.shearing_sheet import symbols
    >>> S = symbols()
    >>> S.args
    (k, Omega, nu, z, beta, c, q)
    """
    import sympy as sp

    return Symbols(s=sp.Symbol("s"), k=sp.Symbol("k", positive=True),
                   Omega=sp.Symbol("Omega", positive=True), nu=sp.Symbol("nu", nonnegative=True),
                   zeta_over_nu=sp.Symbol("z", nonnegative=True), beta=sp.Symbol("beta", real=True),
                   c=sp.Symbol("c", nonnegative=True), q=sp.Symbol("q", real=True))


def _convention(convention):
    if not isinstance(convention, str) or convention not in CONVENTIONS:
        raise ValueError(f"convention must be one of {sorted(CONVENTIONS)}, got {convention!r}")
    return convention


@functools.cache
def _perturbed(convention):
    """(zeroth-order residuals, first-order equations) of the sheet, from the full equations."""
    import sympy as sp

    S = symbols()
    lam = sp.Rational(CONVENTIONS[convention])
    x, y, t, eps = sp.symbols("x y t epsilon", real=True)
    Sig0 = sp.Symbol("Sigma_0", positive=True)
    sig, u, v = sp.symbols("sigma_hat u_hat v_hat")
    phase = sp.exp(sp.I * S.k * x + S.s * t)
    Sigma = Sig0 * (1 + eps * sig * phase)
    vel = sp.Matrix([eps * u * phase, -S.q * S.Omega * x + eps * v * phase])
    nu = S.nu * (Sigma / Sig0) ** S.beta
    zeta = S.zeta_over_nu * nu
    X = (x, y)
    G = sp.Matrix(2, 2, lambda i, j: sp.diff(vel[i], X[j]))          # G_ij = d v_i / d x_j
    div = G.trace()
    T = Sigma * nu * (G + G.T - lam * sp.eye(2) * div) + Sigma * zeta * sp.eye(2) * div
    divT = [sp.diff(T[i, 0], x) + sp.diff(T[i, 1], y) for i in range(2)]
    coriolis = (-2 * S.Omega * vel[1], 2 * S.Omega * vel[0])           # 2 Omega z x v
    tidal = (2 * S.q * S.Omega**2 * x, 0)
    eqs = [(sp.diff(Sigma, t) + sp.diff(Sigma * vel[0], x) + sp.diff(Sigma * vel[1], y)) / Sig0]
    for i in range(2):
        adv = sum(vel[j] * sp.diff(vel[i], X[j]) for j in range(2))
        eqs.append(sp.diff(vel[i], t) + adv + coriolis[i] - tidal[i]
                   + S.c**2 * sp.diff(Sigma, X[i]) / Sigma - divT[i] / Sigma)
    zeroth = [sp.simplify(e.subs(eps, 0)) for e in eqs]
    first = [sp.expand(sp.simplify(sp.diff(e, eps).subs(eps, 0) / phase)) for e in eqs]
    return zeroth, first, (sig, u, v)


def background_residuals(convention="2d"):
    """The equations evaluated on the background (uniform Sigma_0, ``v_y = -q Omega x``).

    Returns
    -------
    list of 3 SymPy expressions: continuity, x and y momentum (all zero: the background
    is an exact solution of the sheet).

    Examples
    --------
    >>> from ringtheory.shearing_sheet import background_residuals
    >>> background_residuals()
    [0, 0, 0]
    """
    return list(_perturbed(_convention(convention))[0])


@functools.cache
def linear_operator(convention="2d"):
    """The 3x3 SymPy matrix A with ``s X = A X`` for ``X = (delta Sigma / Sigma_0, u_x, u_y)``.

    Derived by linearising the full equations (no linearised equation is typed).

    Examples
    --------
    >>> from ringtheory.shearing_sheet import linear_operator
    >>> linear_operator()[0, :]                     # continuity: s sigma = -i k u_x
    Matrix([[0, -I*k, 0]])
    """
    import sympy as sp

    S = symbols()
    _, first, X = _perturbed(_convention(convention))
    M = sp.Matrix(first).jacobian(sp.Matrix(X))
    A = sp.simplify(S.s * sp.eye(3) - M)
    if A.has(S.s):
        raise RuntimeError("the linearised sheet is not first order in time")
    return A


@functools.cache
def dispersion_relation_symbolic(convention="2d"):
    """``D(s) = det(s I - A)``, the monic cubic in s, expanded and collected in s.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.shearing_sheet import dispersion_relation_symbolic, symbols
    >>> S = symbols()
    >>> D = dispersion_relation_symbolic()
    >>> kappa2 = 2 * (2 - S.q) * S.Omega**2
    >>> sp.expand(D.subs(S.nu, 0) - S.s * (S.s**2 + kappa2 + S.c**2 * S.k**2))   # inviscid
    0
    """
    import sympy as sp

    S = symbols()
    D = (S.s * sp.eye(3) - linear_operator(convention)).det()
    return sp.collect(sp.expand(D), S.s)


@functools.cache
def dispersion_coefficients_symbolic(convention="2d"):
    """``[1, a2, a1, a0]`` of ``D(s) = s^3 + a2 s^2 + a1 s + a0`` (SymPy, factored).

    Examples
    --------
    >>> from ringtheory.shearing_sheet import dispersion_coefficients_symbolic
    >>> dispersion_coefficients_symbolic()[1]      # minus the trace of A
    k**2*nu*(z + 2)
    """
    import sympy as sp

    S = symbols()
    coeffs = sp.Poly(dispersion_relation_symbolic(convention), S.s).all_coeffs()
    if len(coeffs) != 4 or coeffs[0] != 1:
        raise RuntimeError(f"the dispersion relation is not a monic cubic: {coeffs}")
    return [sp.factor(a) for a in coeffs]


def _omega0(S):
    import sympy as sp

    return sp.sqrt(2 * (2 - S.q) * S.Omega**2 + S.c**2 * S.k**2)


@functools.cache
def small_nu_rates_symbolic(convention="2d"):
    """First order in nu of the three roots: ``[i w0 + d, -i w0 + d, s_sec]``.

    ``w0 = sqrt(kappa^2 + c^2 k^2)``; derived by putting ``nu -> e nu`` (zeta follows) in
    ``D(s)`` and solving the order-e equation ``s1 = -(dD/de) / (dD/ds)`` at ``s0``.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.shearing_sheet import small_nu_rates_symbolic, symbols
    >>> S = symbols()
    >>> sec = small_nu_rates_symbolic()[2]
    >>> sp.simplify(sec.subs({S.c: 0, S.q: sp.Rational(3, 2)}))   # viscous diffusion, 3 nu (1 + beta)
    -3*k**2*nu*(beta + 1)
    """
    import sympy as sp

    S = symbols()
    e = sp.Symbol("e")
    D = dispersion_relation_symbolic(convention).subs(S.nu, e * S.nu)
    w0 = _omega0(S)
    out = []
    for s0 in (sp.I * w0, -sp.I * w0, sp.Integer(0)):
        num = sp.diff(D, e).subs({e: 0}).subs(S.s, s0)
        den = sp.diff(D, S.s).subs({e: 0}).subs(S.s, s0)
        out.append(s0 + sp.simplify(-num / den))
    return out


@functools.cache
def epicyclic_growth_symbolic(convention="2d"):
    """Re s of the epicyclic pair to first order in nu (a growth rate; < 0 is damping).

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.shearing_sheet import epicyclic_growth_symbolic, symbols
    >>> S = symbols()
    >>> g = epicyclic_growth_symbolic().subs({S.c: 0, S.q: sp.Rational(3, 2)})
    >>> sp.expand(g)                                # (k^2/2) nu (1 + 3 beta - z)
    3*beta*k**2*nu/2 - k**2*nu*z/2 + k**2*nu/2
    """
    import sympy as sp

    S = symbols()
    w0 = _omega0(S)
    first = small_nu_rates_symbolic(convention)[0]
    growth = sp.simplify(sp.expand(first - sp.I * w0))
    if sp.simplify(sp.im(growth.subs({S.k: 1, S.Omega: 1, S.nu: 1, S.zeta_over_nu: 1,
                                      S.beta: 0, S.c: 0, S.q: 1}))) != 0:
        raise RuntimeError("the first-order epicyclic correction is not real")
    return sp.factor(growth)


@functools.cache
def critical_beta_symbolic(convention="2d", *, pressureless_keplerian=True):
    """The beta at which the first-order epicyclic growth changes sign.

    With ``pressureless_keplerian`` (c = 0, q = 3/2) a function of ``z = zeta/nu`` alone.

    Examples
    --------
    >>> from ringtheory.shearing_sheet import critical_beta_symbolic
    >>> critical_beta_symbolic("2d"), critical_beta_symbolic("3d")
    (z/3 - 1/3, z/3 - 2/9)
    """
    import sympy as sp

    S = symbols()
    g = epicyclic_growth_symbolic(convention)
    if pressureless_keplerian:
        g = g.subs({S.c: 0, S.q: sp.Rational(3, 2)})
    (beta_c,) = sp.solve(sp.numer(sp.together(g)), S.beta)
    return sp.expand(beta_c)


def hypothesis_growth():
    """The issue's hypothesis, as a growth rate: ``-(k^2/2)[zeta - nu (1 + 3 beta)]``.

    Pressureless, 2D convention, Keplerian; :func:`epicyclic_growth_symbolic` is what the
    derivation gives (the tests compare the two).

    Examples
    --------
    >>> from ringtheory.shearing_sheet import hypothesis_growth
    >>> hypothesis_growth()
    -k**2*(nu*z - nu*(3*beta + 1))/2
    """
    S = symbols()
    return -(S.k**2 / 2) * (S.zeta_over_nu * S.nu - S.nu * (1 + 3 * S.beta))


def zeta_in_convention(zeta_over_nu, frm, to):
    """Convert ``zeta/nu`` of one stress convention to the other (``zeta_2d = zeta_3d + nu/3``).

    Examples
    --------
    >>> from ringtheory.shearing_sheet import zeta_in_convention
    >>> abs(zeta_in_convention(0.0, "3d", "2d") - 1 / 3) < 5e-13   # Navier-Stokes, zero bulk
    True
    >>> abs(zeta_in_convention(2.0, "2d", "3d") - 5 / 3) < 5e-13   # the SPH pair operator
    True
    """
    z = _v.finite_scalar(zeta_over_nu, "zeta_over_nu")
    frm, to = _convention(frm), _convention(to)
    lam = {"2d": 1.0, "3d": 2.0 / 3.0}
    return z - lam[frm] + lam[to]    # -lambda nu + zeta is the same in both


# ------------------------------------------------------------------ numerics

@functools.cache
def _functions(convention):
    S = symbols()
    return {"coeffs": numeric(S.args, dispersion_coefficients_symbolic(convention)),
            "operator": numeric(S.args, linear_operator(convention)),
            "small": numeric(S.args, small_nu_rates_symbolic(convention))}


def _inputs(k, omega, nu, zeta_over_nu, beta, c, q):
    vals = [_v.as_nonnegative(k, "k"), _v.as_positive(omega, "omega"),
            _v.as_nonnegative(nu, "nu"), _v.as_nonnegative(zeta_over_nu, "zeta_over_nu"),
            _v.as_finite(beta, "beta"), _v.as_nonnegative(c, "c"), _v.as_finite(q, "q")]
    if not np.all(vals[-1] < 2):
        raise ValueError(f"q must be < 2 (kappa^2 = 2 (2 - q) Omega^2 > 0), got {q!r}")
    try:
        return np.broadcast_arrays(*vals)
    except ValueError as exc:
        raise ValueError("k, omega, nu, zeta_over_nu, beta, c and q must broadcast together, "
                         f"got shapes {[np.shape(a) for a in vals]}") from exc


def dispersion_coefficients(k, *, omega, nu, zeta_over_nu=2.0, beta=0.0, c=0.0, q=1.5,
                            convention="2d"):
    """``[1, a2, a1, a0]`` of the cubic ``s^3 + a2 s^2 + a1 s + a0 = 0`` (real).

    Parameters
    ----------
    k : float or array (>= 0)
        Radial wavenumber.
    omega : float or array (> 0)
        Orbital frequency of the sheet (``ringtheory.model.kepler_frequency``).
    nu, zeta_over_nu, beta, c : float or array
        Kinematic viscosity (>= 0), bulk-to-shear ratio in ``convention`` (>= 0),
        ``d ln nu / d ln Sigma``, isothermal sound speed (>= 0).
    q : float or array (< 2)
        Shear rate ``-d ln Omega / d ln r``; 3/2 for Keplerian.
    convention : {"2d", "3d"}
        Trace term of the stress (module docstring).

    Returns
    -------
    ndarray of shape ``broadcast + (4,)``

    Examples
    --------
    >>> from ringtheory.shearing_sheet import dispersion_coefficients
    >>> dispersion_coefficients(10.0, omega=1.0, nu=1e-3).round(6).tolist()
    [1.0, 0.4, 1.03, 0.3]
    """
    args = _inputs(k, omega, nu, zeta_over_nu, beta, c, q)
    f = _functions(_convention(convention))["coeffs"]
    shape = args[0].shape
    return np.stack([np.broadcast_to(np.asarray(a, dtype=float), shape) for a in f(*args)],
                    axis=-1)


def _polish(r, a):
    """Two Newton steps on the monic cubics ``a`` (m, 3), each kept only where it helps."""
    a2, a1, a0 = (a[:, j:j + 1] for j in range(3))
    for _ in range(2):
        p = ((r + a2) * r + a1) * r + a0
        dp = (3 * r + 2 * a2) * r + a1
        with np.errstate(all="ignore"):
            trial = r - np.where(dp != 0, p / np.where(dp != 0, dp, 1), 0)
        pt = ((trial + a2) * trial + a1) * trial + a0
        r = np.where(np.abs(pt) < np.abs(p), trial, r)
    return r


def _order(r):
    """Order each row of roots (m, 3) as the module docstring says."""
    out = np.empty_like(r)
    for i, row in enumerate(r):
        if np.any(row.imag != 0):
            real = row[np.argmin(np.abs(row.imag))]
            pair = row[np.abs(row.imag) > 0]
            upper = pair[np.argmax(pair.imag)]
            out[i] = (upper, np.conj(upper), real.real)
        else:
            small = np.argmin(np.abs(row))
            big = np.sort(np.delete(row.real, small))[::-1]
            out[i] = (big[0], big[1], row[small].real)
    return out


def _cubic_roots(coeffs):
    """Roots (m, 3) of monic real cubics with coefficients ``coeffs`` (m, 4)."""
    a = coeffs[:, 1:]
    bound = np.maximum.reduce([np.abs(a[:, 0]), np.sqrt(np.abs(a[:, 1])), np.cbrt(np.abs(a[:, 2])),
                               np.full(len(a), np.finfo(float).tiny)])
    scale = np.ldexp(1.0, np.frexp(bound)[1])                 # a power of two: exact scaling
    b = a / np.stack([scale, scale**2, scale**3], axis=-1)
    comp = np.zeros((len(a), 3, 3))
    comp[:, 0, :] = -b
    comp[:, 1, 0] = comp[:, 2, 1] = 1.0
    r = _polish(np.linalg.eigvals(comp).astype(complex), b)
    # a real cubic's roots are real or conjugate pairs: make the pair exactly conjugate
    return _order(r) * scale[:, None]


def growth_rates(k, *, omega, nu, zeta_over_nu=2.0, beta=0.0, c=0.0, q=1.5, convention="2d"):
    """The three roots s of the dispersion relation (``exp(i k x + s t)``; Re s > 0 grows).

    Parameters are those of :func:`dispersion_coefficients`.

    Returns
    -------
    complex ndarray of shape ``broadcast + (3,)``: ``[epicyclic Im > 0, epicyclic Im < 0,
    secular (real)]``; when all three are real (no pressure, ``nu k^2 >~ Omega``), ``[the two
    largest |s|, Re descending; the smallest |s|]``, the secular root's continuation.

    Examples
    --------
    >>> from ringtheory.shearing_sheet import growth_rates
    >>> s = growth_rates(10.0, omega=1.0, nu=1e-4, zeta_over_nu=0.0)   # Navier-Stokes, 2D
    >>> [round(float(x), 6) for x in (s[0].real, s[0].imag, s[2].real)]  # overstable pair
    [0.004994, 1.000187, -0.029988]
    >>> round(float(growth_rates(10.0, omega=1.0, nu=1e-4)[0].real), 6)  # zeta = 2 nu: damped
    -0.005
    """
    coeffs = dispersion_coefficients(k, omega=omega, nu=nu, zeta_over_nu=zeta_over_nu,
                                     beta=beta, c=c, q=q, convention=convention)
    shape = coeffs.shape[:-1]
    return _cubic_roots(coeffs.reshape(-1, 4)).reshape(shape + (3,))


def operator_eigenvalues(k, *, omega, nu, zeta_over_nu=2.0, beta=0.0, c=0.0, q=1.5,
                         convention="2d"):
    """Eigenvalues of the linearised operator A (an independent route to the roots, unordered).

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.shearing_sheet import growth_rates, operator_eigenvalues
    >>> ev = operator_eigenvalues(5.0, omega=1.0, nu=1e-3)
    >>> s = growth_rates(5.0, omega=1.0, nu=1e-3)
    >>> max(float(np.abs(s - e).min()) for e in ev) < 1e-12      # the same three roots
    True
    """
    args = _inputs(k, omega, nu, zeta_over_nu, beta, c, q)
    f = _functions(_convention(convention))["operator"]
    shape = args[0].shape
    flat = [np.asarray(a, dtype=float).reshape(-1) for a in args]
    mats = np.array([np.asarray(f(*vals), dtype=complex) for vals in zip(*flat)])
    return np.linalg.eigvals(mats.reshape(-1, 3, 3)).reshape(shape + (3,))


def small_nu_rates(k, *, omega, nu, zeta_over_nu=2.0, beta=0.0, c=0.0, q=1.5, convention="2d"):
    """First order in ``nu k^2 / Omega`` of the three roots, in the order of :func:`growth_rates`.

    ``D(-s; -nu) = -D(s; nu)``, so Re s is odd in nu and Im s even: these rates are wrong by
    ``O((nu k^2/Omega)^3) Omega`` in Re s and by an ``O((nu k^2/Omega)^2) Omega`` frequency
    shift in Im s.  For zeta = 2 nu, beta = 0, c = 0 (the SPH operator) the cubic factorises,
    ``(s + 3 nu k^2)(s^2 + nu k^2 s + Omega^2)``: its rates Re s are then exact while
    ``nu k^2 < 2 Omega`` (beyond, the pair is real).

    Examples
    --------
    >>> from ringtheory.shearing_sheet import small_nu_rates
    >>> s = small_nu_rates(10.0, omega=1.0, nu=1e-4, zeta_over_nu=0.0)
    >>> [round(float(x), 6) for x in (s[0].real, s[2].real)]    # (k^2/2) nu, -3 nu k^2
    [0.005, -0.03]
    """
    args = _inputs(k, omega, nu, zeta_over_nu, beta, c, q)
    f = _functions(_convention(convention))["small"]
    shape = args[0].shape
    return np.stack([np.broadcast_to(np.asarray(v, dtype=complex), shape) for v in f(*args)],
                    axis=-1)


@dataclass(frozen=True)
class FastestGrowth:
    """The fastest-growing root over k (:func:`fastest_growth`).

    Attributes
    ----------
    k, rate, frequency : float
        Wavenumber, Re s (1/time) and Im s of the fastest root there.
    branch : int
        Its index in the order of :func:`growth_rates` (0, 1: epicyclic; 2: secular).
    grows : bool
        ``rate > 0``.
    at_edge : bool
        The maximum lies at an end of the searched k range (it is then a bound, not a
        maximum: e.g. a stable sheet, whose supremum 0 is reached only as k -> 0).
    k_range : tuple of float
        The range searched.

    Examples
    --------
    >>> from ringtheory.shearing_sheet import fastest_growth
    >>> fastest_growth(omega=1.0, nu=1e-4, zeta_over_nu=0.0).grows
    True
    """

    k: float
    rate: float
    frequency: float
    branch: int
    grows: bool
    at_edge: bool
    k_range: tuple


def _max_rate(logk, kw):
    s = growth_rates(np.exp(logk), **kw)
    return s.real.max(axis=-1)


def fastest_growth(*, omega, nu, zeta_over_nu=2.0, beta=0.0, c=0.0, q=1.5, convention="2d",
                   k_range=None, points=400):
    """The largest Re s over k > 0 and where it is.

    Parameters
    ----------
    omega, nu, zeta_over_nu, beta, c, q, convention : as :func:`dispersion_coefficients`,
        scalars; nu > 0.
    k_range : (k_min, k_max), optional
        Default ``1e-3 k_* ... 1e3 k_*`` with ``k_* = sqrt(Omega / nu)`` (the scale where
        ``nu k^2 = Omega``), widened to cover ``Omega / c`` if c > 0.
    points : int
        Log-spaced grid that brackets the maximum before a bounded scalar refinement.

    Returns
    -------
    FastestGrowth

    Examples
    --------
    >>> from ringtheory.shearing_sheet import fastest_growth
    >>> f = fastest_growth(omega=1.0, nu=1e-4, zeta_over_nu=0.0)    # pressureless, beta = 0
    >>> round(f.rate, 4), round(f.k * (1e-4) ** 0.5, 3), f.branch   # rate/Omega, k sqrt(nu/Omega)
    (0.0747, 0.533, 0)
    """
    from scipy.optimize import minimize_scalar

    omega = _v.positive_scalar(omega, "omega")
    nu = _v.positive_scalar(nu, "nu")
    kw = dict(omega=omega, nu=nu, zeta_over_nu=_v.nonnegative_scalar(zeta_over_nu, "zeta_over_nu"),
              beta=_v.finite_scalar(beta, "beta"), c=_v.nonnegative_scalar(c, "c"),
              q=_v.finite_scalar(q, "q"), convention=convention)
    points = _v.integer_scalar(points, "points", minimum=8)
    if k_range is None:
        scales = [math.sqrt(omega / nu)] + ([omega / kw["c"]] if kw["c"] > 0 else [])
        k_range = (1e-3 * min(scales), 1e3 * max(scales))
    if np.shape(k_range) != (2,):
        raise ValueError(f"k_range must be (k_min, k_max), got {k_range!r}")
    lo, hi = (_v.positive_scalar(x, "k_range") for x in k_range)
    if not lo < hi:
        raise ValueError(f"k_range must be (k_min, k_max) with k_min < k_max, got {k_range!r}")
    grid = np.linspace(math.log(lo), math.log(hi), points)
    rates = _max_rate(grid, kw)
    i = int(np.argmax(rates))
    logk = grid[i]
    if 0 < i < points - 1:
        res = minimize_scalar(lambda x: -float(_max_rate(x, kw)), bounds=(grid[i - 1], grid[i + 1]),
                              method="bounded", options={"xatol": 1e-10})
        if -res.fun >= rates[i]:
            logk = float(res.x)
    k = math.exp(logk)
    s = growth_rates(k, **kw)
    b = int(np.argmax(s.real))
    return FastestGrowth(k=k, rate=float(s[b].real), frequency=float(s[b].imag), branch=b,
                         grows=bool(s[b].real > 0), at_edge=i in (0, points - 1),
                         k_range=(lo, hi))


@dataclass(frozen=True)
class AnnulusLocalGrowth:
    """The local growth of an annulus of given width (:func:`annulus_local_growth`).

    Attributes
    ----------
    width, radius, omega, period : float
        The annulus width, the radius where Omega and the rotation period are taken, both.
    k_fit : float
        ``pi / width``, the longest radial wavelength that fits (half a wave).
    rates : (3,) complex ndarray
        The roots at ``k_fit`` (order of :func:`growth_rates`).
    rate_fit, efolds_fit : float
        Largest Re s at ``k_fit`` (1/time) and the e-folds per rotation period at radius.
    fastest : FastestGrowth
        The fastest root over wavelengths that fit (``k >= k_fit``).
    efolds_fastest : float
        ``fastest.rate * period``.

    Examples
    --------
    >>> from ringtheory.shearing_sheet import annulus_local_growth
    >>> g = annulus_local_growth(zeta_over_nu=0.0)          # the paper's annulus, Navier-Stokes
    >>> round(g.k_fit, 3), round(g.efolds_fit, 3)
    (31.416, 0.411)
    """

    width: float
    radius: float
    omega: float
    period: float
    k_fit: float
    rates: np.ndarray
    rate_fit: float
    efolds_fit: float
    fastest: FastestGrowth
    efolds_fastest: float

    def as_dict(self):
        """JSON-ready numbers (roots as ``[re, im]`` pairs), for a claim's ``data``.

        Examples
        --------
        >>> from ringtheory.shearing_sheet import annulus_local_growth
        >>> d = annulus_local_growth().as_dict()
        >>> sorted(d)[:4], d["fastest"]["grows"]
        (['efolds_fastest', 'efolds_fit', 'fastest', 'k_fit'], False)
        """
        from dataclasses import asdict

        out = {name: getattr(self, name) for name in
               ("width", "radius", "omega", "period", "k_fit", "rate_fit", "efolds_fit",
                "efolds_fastest")}
        out["rates"] = [[float(s.real), float(s.imag)] for s in self.rates]
        out["fastest"] = asdict(self.fastest) | {"k_range": list(self.fastest.k_range)}
        return out


def annulus_local_growth(width=None, *, radius=None, nu=None, zeta_over_nu=2.0, beta=0.0,
                         c=0.0, gm=1.0, q=1.5, convention="2d"):
    """The local growth rate of an annulus at the longest wavelength that fits, ``k = pi/width``.

    Parameters
    ----------
    width : float, optional
        Radial width (default the paper's truncation ``r2 - r1``, ``ANNULUS``).
    radius : float, optional
        Where Omega and the period are taken (default the inner edge ``r1``).
    nu : float, optional
        Kinematic viscosity (default the paper's ``ANNULUS.nu``).
    zeta_over_nu, beta, c, q, convention : as :func:`dispersion_coefficients`.
    gm : float
        G M of the central mass (the Reynolds scan varies it at fixed nu).

    Returns
    -------
    AnnulusLocalGrowth

    Examples
    --------
    >>> from ringtheory.shearing_sheet import annulus_local_growth
    >>> g = annulus_local_growth()                           # zeta = 2 nu (the SPH operator)
    >>> g.rate_fit < 0, g.fastest.grows
    (True, False)
    """
    from ringtheory.model import kepler_frequency, rotation_period
    from ringtheory.paper_setup import ANNULUS

    width = _v.positive_scalar(ANNULUS.r2 - ANNULUS.r1 if width is None else width, "width")
    radius = _v.positive_scalar(ANNULUS.r1 if radius is None else radius, "radius")
    nu = _v.positive_scalar(ANNULUS.nu if nu is None else nu, "nu")
    omega = kepler_frequency(radius, gm)
    period = rotation_period(radius, gm)
    kw = dict(omega=omega, nu=nu, zeta_over_nu=zeta_over_nu, beta=beta, c=c, q=q,
              convention=convention)
    k_fit = math.pi / width
    rates = growth_rates(k_fit, **kw)
    rate_fit = float(rates.real.max())
    default_hi = 1e3 * max([math.sqrt(omega / nu)] + ([omega / c] if c > 0 else []))
    fastest = fastest_growth(**kw, k_range=(k_fit, max(default_hi, 10 * k_fit)))
    return AnnulusLocalGrowth(width=width, radius=radius, omega=omega, period=period,
                              k_fit=k_fit, rates=rates, rate_fit=rate_fit,
                              efolds_fit=rate_fit * period, fastest=fastest,
                              efolds_fastest=fastest.rate * period)
