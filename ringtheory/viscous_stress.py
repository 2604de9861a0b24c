"""The continuum limit of the paper's SPH viscous force: its shear and bulk viscosity.

The pair force of section 2 (``ringtheory.sph.forces.viscous_pair_coefficient``, every
pair, approaching and receding, density average ``(rho_i + rho_j)/2``),

    a_i = sum_j (m_j / rho_ij) alpha c h [v_ij . r_ij / (r_ij^2 + eta^2)] grad_i W_ij,

with ``v_j`` Taylor-expanded about ``r_i`` and the sum replaced by an integral over a
uniform medium: the linear part of the flow gives no force (odd integrand); the
quadratic part meets the kernel's isotropic fourth moment and gives, in 2D,

    a = nu lap v + zeta grad(div v),   nu = (alpha c h / 8) f(eta^2/h^2),   zeta = 2 nu,

``f(e) = 1 - e + e^2 e^e E1(e)`` (0.99041 at e = 0.01).  Convention (2D): the stress
``sigma = Sigma nu (grad v + grad v^T - I div v) + Sigma zeta I div v``.  In the 3D-style
convention ``Sigma nu (grad v + grad v^T - (2/3) I div v) + Sigma zeta_3 I div v`` (the
Navier-Stokes form, zeta_3 = 0 for Speith & Kley 2003) the same operator has
``zeta_3 = zeta - nu/3 = 5 nu / 3``.  A kernel cut at ``R`` (and the summation density
with the same cut) gives the truncated moments (:func:`viscosity_factor` with
``support``).  At wavenumber k the continuum damping of a shear and a compression wave
is :func:`wave_damping_rates` (exact in k; ``nu k^2 (1 - (kh)^2/12 ...)`` and
``3 nu k^2 (1 - 5 (kh)^2/36 ...)`` for eta = 0).

SymPy is imported inside the functions; numbers come from the same expressions through
:func:`ringtheory._lambdify.numeric`.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ringtheory import _validation as V
from ringtheory.model import ETA2_OVER_H2

__all__ = [
    "CONVENTIONS",
    "continuum_force",
    "moment_factor_expression",
    "sound_speed_for",
    "sph_bulk_viscosity",
    "sph_viscosity",
    "stress_symbols",
    "viscosity_factor",
    "wave_damping_rates",
]

#: the two conventions of the bulk viscosity: "2d" (traceless part with I, zeta = 2 nu)
#: and "3d" (the Navier-Stokes form with (2/3) I, zeta_3 = 5 nu / 3)
CONVENTIONS = ("2d", "3d")


@functools.cache
def stress_symbols():
    """The symbols of this module: alpha, c, h, e = eta^2/h^2, S = R^2/h^2 (cut), nu, zeta.

    Examples
    --------
    >>> from ringtheory.viscous_stress import stress_symbols
    >>> sorted(stress_symbols())
    ['S', 'alpha', 'c', 'e', 'h', 'nu', 'zeta']
    """
    import sympy as sp

    names = ("alpha", "c", "h", "e", "S")
    out = {n: sp.Symbol(n, positive=True) for n in names}
    out["nu"], out["zeta"] = sp.symbols("nu zeta")
    return out


@functools.cache
def moment_factor_expression(truncated=False):
    """``f = 8 M / h^2``: the kernel's fourth moment over its eta = 0, uncut value.

    ``M = (1/8) int r^4 W / (r^2 + eta^2) d^2 r``; with ``u = r^2/h^2`` the radial
    integral is ``(h^2/8) int u^2/(u + e) e^-u du``, which SymPy integrates (uncut:
    ``2 e^e E_3(e)``, rewritten as ``1 - e + e^2 e^e E1(e)`` and checked equal).  Cut at
    ``u = S`` (R = h sqrt(S)), by the partial fractions ``u - e + e^2/(u + e)``:
    ``gamma(2, S) - e gamma(1, S) + e^2 e^e (E1(e) - E1(e + S))``, divided by the cut
    kernel's normalisation ``1 - e^-S`` (the summation density uses the same cut kernel,
    so ``m_j / rho_j`` is ``d^2 r / (1 - e^-S)``).

    Examples
    --------
    >>> from ringtheory.viscous_stress import moment_factor_expression
    >>> print(moment_factor_expression())
    e**2*exp(e)*expint(1, e) - e + 1
    """
    import sympy as sp

    s = stress_symbols()
    e, S = s["e"], s["S"]
    u = sp.Symbol("u", positive=True)
    if not truncated:
        derived = sp.integrate(u**2 / (u + e) * sp.exp(-u), (u, 0, sp.oo))
        closed = 1 - e + e**2 * sp.exp(e) * sp.expint(1, e)
        if sp.simplify(sp.expand_func(derived - closed)) != 0:
            raise ArithmeticError(f"the fourth moment {derived} is not {closed}")
        return closed
    parts = sp.apart(u**2 / (u + e), u)
    poly = sp.Poly(sp.expand(parts - e**2 / (u + e)), u)       # u - e
    if poly.degree() != 1 or sp.simplify(parts - poly.as_expr() - e**2 / (u + e)) != 0:
        raise ArithmeticError(f"unexpected partial fractions {parts}")
    moments = [sp.integrate(u**p * sp.exp(-u), (u, 0, S)) for p in (1, 0)]
    lead = sum(cf * m for cf, m in zip(poly.all_coeffs(), moments))
    # int_0^S e^-u / (u + e) du = e^e int_e^(e+S) e^-w / w dw = e^e (E1(e) - E1(e + S))
    tail = e**2 * sp.exp(e) * (sp.expint(1, e) - sp.expint(1, e + S))
    return (lead + tail) / (1 - sp.exp(-S))


@functools.cache
def continuum_force():
    """The continuum force of the SPH viscous term, derived, and its nu and zeta.

    A general quadratic flow about r_i, ``v(x) = v0 + G x + (1/2) H(x, x)`` (x = r_j - r_i,
    ten free coefficients), gives ``v_ij . r_ij = x . (G x + H(x, x)/2)`` and
    ``grad_i W_ij = 2 x W / h^2``; with ``x = r n`` the angular integrals of the cubic
    terms vanish and the quartic ones meet ``int r^5 W/(r^2 + eta^2) dr =
    h^2 f / (2 pi)`` (:func:`moment_factor_expression`).  The force is matched to
    ``nu lap v + zeta grad div v``.

    Returns
    -------
    dict
        ``"nu"``, ``"zeta"`` (2D convention), ``"zeta_3d"``, ``"force"`` (the two components
        in the H coefficients), ``"linear_force"`` (the force of the linear part: (0, 0)),
        ``"fourth_moment"`` (the angular integrals ``int n_a n_b n_c n_d dtheta``, keyed by
        the index tuple).

    Examples
    --------
    >>> from ringtheory.viscous_stress import continuum_force
    >>> out = continuum_force()
    >>> print(out["nu"]); print(out["zeta"] / out["nu"], out["zeta_3d"] / out["nu"])
    alpha*c*h*(e**2*exp(e)*expint(1, e) - e + 1)/8
    2 5/3
    >>> out["linear_force"]
    (0, 0)
    """
    import itertools

    import sympy as sp

    s = stress_symbols()
    alpha, c, h = s["alpha"], s["c"], s["h"]
    th, rr = sp.symbols("theta r", positive=True)
    n = (sp.cos(th), sp.sin(th))
    G = sp.Matrix(2, 2, sp.symbols("G0:4"))
    Hc = sp.symbols("H0:6")           # H[a][b][c] = d_b d_c v_a, symmetric in b, c
    H = [[[Hc[0], Hc[1]], [Hc[1], Hc[2]]], [[Hc[3], Hc[4]], [Hc[4], Hc[5]]]]
    x = [rr * n[0], rr * n[1]]
    dv_lin = [sum(G[a, b] * x[b] for b in range(2)) for a in range(2)]
    dv_quad = [sp.Rational(1, 2) * sum(H[a][b][cc] * x[b] * x[cc] for b in range(2)
                                       for cc in range(2)) for a in range(2)]
    radial4 = h**2 * moment_factor_expression() / (2 * sp.pi)   # int r^5 w dr
    pref = 2 * alpha * c / h                   # alpha c h * (2 / h^2) of grad_i W

    def angular(expr):
        return sp.integrate(sp.expand(sp.expand_trig(expr)), (th, 0, 2 * sp.pi))

    lin = tuple(sp.simplify(angular(sum(x[a] * dv_lin[a] for a in range(2)) * x[d] / rr**3))
                for d in range(2))
    force = tuple(sp.expand(pref * radial4 * angular(
        sum(x[a] * dv_quad[a] for a in range(2)) * x[d] / rr**4)) for d in range(2))
    nu, zeta = s["nu"], s["zeta"]
    lap = [sum(H[a][b][b] for b in range(2)) for a in range(2)]
    graddiv = [sum(H[b][b][a] for b in range(2)) for a in range(2)]
    eqs = []
    for d in range(2):
        diff = sp.expand(force[d] - nu * lap[d] - zeta * graddiv[d])
        eqs += [diff.coeff(hc) for hc in Hc]
    sol = sp.solve(eqs, (nu, zeta), dict=True)
    if len(sol) != 1:
        raise ArithmeticError("the continuum SPH force is not nu lap v + zeta grad div v")
    nu_s, zeta_s = sp.factor(sol[0][nu]), sp.factor(sol[0][zeta])
    moment = {idx: angular(n[idx[0]] * n[idx[1]] * n[idx[2]] * n[idx[3]])
              for idx in itertools.product(range(2), repeat=4)}
    return {"nu": nu_s, "zeta": zeta_s, "zeta_3d": sp.simplify(zeta_s - nu_s / 3),
            "force": force, "linear_force": lin, "fourth_moment": moment}


@functools.cache
def _factor_function(truncated, e_zero=False):
    """The lambdified factor: uncut f(e), cut f(e, S), or cut at e = 0, f(S)."""
    from ringtheory._lambdify import numeric

    s = stress_symbols()
    expr = moment_factor_expression(truncated)
    if e_zero:
        return numeric([s["S"]], expr.subs(s["e"], 0))
    return numeric([s["e"], s["S"]] if truncated else [s["e"]], expr, cse=False)


def viscosity_factor(eta2_over_h2=ETA2_OVER_H2, support=None):
    """``f(eta^2/h^2)``: nu of the SPH operator over ``alpha h c / 8``.

    Parameters
    ----------
    eta2_over_h2 : float or array >= 0
        ``eta^2 / h^2`` (default 0.01, the toolkit's softening).
    support : float > 0, optional
        Kernel cut R in units of h (None: uncut).  The cut moments include the summation
        density's own cut (:func:`moment_factor_expression`).

    Returns
    -------
    float or ndarray

    Examples
    --------
    >>> from ringtheory.viscous_stress import viscosity_factor
    >>> round(float(viscosity_factor(0.01)), 5), float(viscosity_factor(0.0))
    (0.99041, 1.0)
    >>> round(float(viscosity_factor(0.01, support=3.5)), 6)   # the annulus's 3.5 h cut
    0.990349
    """
    e = V.as_nonnegative(eta2_over_h2, "eta2_over_h2")
    zero = e == 0
    safe = np.where(zero, 1.0, e)                  # e^e E1(e) is infinite at e = 0
    if support is None:
        out = np.where(zero, 1.0, _factor_function(False)(safe))
    else:
        S = V.positive_scalar(support, "support") ** 2
        cut0 = _factor_function(True, e_zero=True)(S) if np.any(zero) else 0.0
        out = np.where(zero, cut0, _factor_function(True)(safe, S))
    return float(out) if out.ndim == 0 else out


def _eta2_over_h2(h, eta2):
    return ETA2_OVER_H2 if eta2 is None else V.nonnegative_scalar(eta2, "eta2") / (h * h)


def sph_viscosity(alpha, c, h, eta2=None, support=None):
    """The kinematic shear viscosity of the SPH operator, ``(alpha c h / 8) f(eta^2/h^2)``.

    Parameters
    ----------
    alpha, c, h : float > 0
    eta2 : float >= 0, optional
        eta^2 (absolute); default ``0.01 h^2``.
    support : float > 0, optional
        Kernel cut in units of h (None: uncut).

    Examples
    --------
    >>> from ringtheory.viscous_stress import sph_viscosity
    >>> round(sph_viscosity(1.0, 0.28, 0.00714) / (0.28 * 0.00714 / 8), 4)
    0.9904
    >>> sph_viscosity(1.0, 0.28, 0.00714, eta2=0.0) == 0.28 * 0.00714 / 8
    True
    """
    alpha = V.positive_scalar(alpha, "alpha")
    c = V.positive_scalar(c, "c")
    h = V.positive_scalar(h, "h")
    return alpha * c * h / 8.0 * float(viscosity_factor(_eta2_over_h2(h, eta2), support))


def sph_bulk_viscosity(alpha, c, h, eta2=None, support=None, convention="2d"):
    """The bulk viscosity of the SPH operator: ``2 nu`` ("2d") or ``5 nu / 3`` ("3d").

    "2d": ``sigma = Sigma nu (grad v + grad v^T - I div v) + Sigma zeta I div v``;
    "3d": ``... - (2/3) I div v) + Sigma zeta_3 I div v`` (Navier-Stokes form).  Both
    give the same force ``nu lap v + 2 nu grad div v``.

    Examples
    --------
    >>> from ringtheory.viscous_stress import sph_bulk_viscosity, sph_viscosity
    >>> nu = sph_viscosity(1.0, 0.28, 0.00714)
    >>> round(sph_bulk_viscosity(1.0, 0.28, 0.00714) / nu, 12)
    2.0
    >>> abs(sph_bulk_viscosity(1.0, 0.28, 0.00714, convention="3d") / nu - 5 / 3) < 5e-13
    True
    """
    if convention not in CONVENTIONS:
        raise ValueError(f"convention must be one of {CONVENTIONS}, got {convention!r}")
    import sympy as sp

    out = continuum_force()
    ratio = float(sp.nsimplify(out["zeta" if convention == "2d" else "zeta_3d"] / out["nu"]))
    return ratio * sph_viscosity(alpha, c, h, eta2, support)


def sound_speed_for(nu, alpha, h, eta2=None, support=None):
    """The sound speed c at which the SPH operator has kinematic viscosity ``nu``.

    ``c = 8 nu / (alpha h f)``, f = :func:`viscosity_factor` (1.0097 times ``8 nu/(alpha
    h)`` at eta^2 = 0.01 h^2).

    Examples
    --------
    >>> from ringtheory.viscous_stress import sound_speed_for, sph_viscosity
    >>> c = sound_speed_for(2.5e-4, 1.0, 0.00714, support=3.5)
    >>> round(sph_viscosity(1.0, c, 0.00714, support=3.5) / 2.5e-4, 12)
    1.0
    """
    nu = V.positive_scalar(nu, "nu")
    alpha = V.positive_scalar(alpha, "alpha")
    h = V.positive_scalar(h, "h")
    return 8.0 * nu / (alpha * h * float(viscosity_factor(_eta2_over_h2(h, eta2), support)))


def wave_damping_rates(k, alpha, c, h, eta2=None, support=None):
    """Continuum damping rates of a shear and a compression wave at wavenumber k, exact in k.

    For ``v_x = A sin(k y)`` (shear) and ``v_x = A sin(k x)`` (compression) the continuum
    SPH force is ``-Gamma A sin(...)`` with, w = W/(r^2 + eta^2) (and the cut kernel's
    normalisation if ``support``),

    ``Gamma_T = (2 pi alpha c / h) int r^3 w [1 - J0(kr) - J2(kr)] dr``,
    ``Gamma_L = (2 pi alpha c / h) int r^3 w [1 - J0(kr) + J2(kr)] dr``

    (angular integrals of ``cos^2(theta) (1 - cos(k r sin theta))`` and of
    ``cos^2(theta) (1 - cos(k r cos theta))``), which tend to ``nu k^2`` and
    ``(nu + zeta) k^2 = 3 nu k^2`` as kh -> 0.

    Returns
    -------
    (Gamma_T, Gamma_L) : two floats

    Examples
    --------
    >>> from ringtheory.viscous_stress import sph_viscosity, wave_damping_rates
    >>> gt, gl = wave_damping_rates(0.01, 1.0, 1.0, 1.0)
    >>> nu = sph_viscosity(1.0, 1.0, 1.0)
    >>> round(gt / (nu * 1e-4), 4), round(gl / (3 * nu * 1e-4), 4)
    (1.0, 1.0)
    """
    from scipy import integrate, special

    k = V.positive_scalar(k, "k")
    alpha = V.positive_scalar(alpha, "alpha")
    c = V.positive_scalar(c, "c")
    h = V.positive_scalar(h, "h")
    eta2 = ETA2_OVER_H2 * h * h if eta2 is None else V.nonnegative_scalar(eta2, "eta2")
    upper = 12.0 * h if support is None else V.positive_scalar(support, "support") * h
    norm = 1.0 if support is None else -math.expm1(-(upper / h) ** 2)

    def w(r):
        return r**3 * np.exp(-(r / h) ** 2) / (math.pi * h * h * (r * r + eta2)) / norm

    def rate(sign):
        def f(r):
            z = k * r
            # 1 - J0 -+ J2 by its series where the difference cancels (z < 1e-2)
            if z < 1e-2:
                return w(r) * (z * z * (1 / 8 if sign < 0 else 3 / 8))
            return w(r) * (1.0 - special.j0(z) + sign * special.jv(2, z))
        val, _ = integrate.quad(f, 0.0, upper, limit=400, epsabs=0.0, epsrel=1e-13,
                                points=[h])
        return 2.0 * math.pi * alpha * c / h * val

    return rate(-1.0), rate(+1.0)
