"""Section 1: the spreading annulus -- the Green's-function solution, (2) and Pringle's v_r.

The derivations are :mod:`ringtheory.spreading`'s; this module sets each
beside the printed form and lets a rule give the verdict.  Parameters: the
Fig. 1 annulus (:data:`ringtheory.paper_setup.ANNULUS`).
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ringtheory.checks.rules import Holds, Mutation, Row, SymbolicEqual
from ringtheory.model import rotation_period
from ringtheory.paper_setup import ANNULUS

__all__ = ["ROWS"]


def _fig1():
    return dict(nu=ANNULUS.nu, **ANNULUS.profile)


# --------------------------------------------------------------------------- the solution after (1)
@functools.cache
def _greens():
    from ringtheory.spreading import greens_pde_residual, initial_surface_density, surface_density

    P = _fig1()
    resid = greens_pde_residual()
    r_in = np.linspace(0.82, 0.88, 13)
    sig0 = initial_surface_density(r_in, **ANNULUS.profile)
    ts = np.array([1e-2, 1e-3, 1e-4])
    dev = [float(np.max(np.abs(surface_density(r_in, tk, **P) - sig0))) for tk in ts]
    ratios = [dev[i] / dev[i + 1] for i in range(len(dev) - 1)]
    return {"residual": [str(c) for c in resid], "solves": all(c == 0 for c in resid),
            "t": ts.tolist(), "max_dev": dev, "ratios": ratios}


def _greens_text(d, p):
    return (p,
            "kernel solves dSigma/dt = (3/r) d_r[r^(1/2) d_r(nu Sigma r^(1/2))]: residual "
            f"coefficients {d['residual']}; max|Sigma - Sigma0| on r in [0.82, 0.88] at t = "
            f"{d['t']}: " + ", ".join(f"{x:.3g}" for x in d["max_dev"]),
            "SymPy substitution, Bessel functions reduced to I_{1/4}, I_{5/4} by the recurrence. "
            "The convolution tends to Sigma0 linearly in t (deviation ratios per decade "
            + ", ".join(f"{q:.2f}" for q in d["ratios"]) + "; figure-1 parameters).")


GREENS = Row(
    "greens_function_solution",
    "Green's-function solution for the truncated Gaussian (after eq. 1)",
    derived=_greens,
    printed=lambda: ("Sigma = 1/(r^(1/4) 6 nu t) Int_{r1}^{r2} r'^(5/4) exp(-((r'-r0)/l)^2) "
                     "exp(-(r^2+r'^2)/(12 nu t)) I_{1/4}(r' r/(6 nu t)) dr'"),
    # a linear approach to Sigma0 divides the deviation by 10 per decade of t; 8..12
    # allows the O(t^2) term at t = 1e-2
    rule=Holds(lambda d, p: d["solves"] and all(8 < q < 12 for q in d["ratios"]),
               "the PDE residual is identically 0 and the deviation from Sigma0 falls by "
               "8-12x per decade of t (linear in t)"),
    describe=_greens_text,
    data=lambda d, p: {k: d[k] for k in ("residual", "t", "max_dev")},
    # the integral leaving a residual in the diffusion equation: not its solution
    mutations=(Mutation("a non-zero PDE residual", lambda d, p: (
        {**d, "residual": ["nu*t"] * len(d["residual"]), "solves": False}, p)),),
)


# --------------------------------------------------------------------------- (2)
def _eq2_symbols():
    from ringtheory.spreading import symbols

    s = symbols()
    return s["r"], s["rp"], s["t"], s["nu"]


def _eq2_root_all():
    import sympy as sp

    r, rp, t, nu = _eq2_symbols()
    return rp ** sp.Rational(3, 4) / (r ** sp.Rational(3, 4) * sp.sqrt(sp.pi * 12 * nu * t))


def _eq2_printed():
    """The prefactor of (2) read literally: 1/(r^(3/4) sqrt(pi) 12 nu t)."""
    import sympy as sp

    r, rp, t, nu = _eq2_symbols()
    return rp ** sp.Rational(3, 4) / (r ** sp.Rational(3, 4) * sp.sqrt(sp.pi) * 12 * nu * t)


def _eq2_derived():
    import sympy as sp

    from ringtheory.spreading import small_t_kernel_expression

    pre, _ = small_t_kernel_expression()
    return sp.simplify(pre)


@functools.cache
def _eq2_numbers():
    from ringtheory.spreading import surface_density, surface_density_small_t

    P = _fig1()
    t_period = rotation_period(ANNULUS.r1)          # one period at r1, code units
    rr = np.array([0.83, 0.85, 0.87])
    rel = float(np.max(np.abs(surface_density_small_t(rr, t_period, **P)
                              / surface_density(rr, t_period, **P) - 1)))
    return {"literal_factor": 1.0 / math.sqrt(12 * ANNULUS.nu * t_period),
            "rel_error_one_period": rel,
            "next_order_estimate": 9 * ANNULUS.nu * t_period / (16 * ANNULUS.r0 ** 2)}


def _eq2_text(d, p):
    import sympy as sp

    from ringtheory.checks.rules import symbolic_equal

    n = _eq2_numbers()
    root_all = symbolic_equal(d, _eq2_root_all())
    return ("Sigma ~ 1/(r^(3/4) sqrt(pi) 12 nu t) Int r'^(3/4) exp(-((r'-r0)/l)^2) "
            "exp(-(r'-r)^2/(12 nu t)) dr'   [prefactor read literally: " + sp.sstr(p) + "]",
            f"prefactor {sp.sstr(d)} = r'^(3/4)/(r^(3/4) sqrt(12 pi nu t))",
            "The root covers 12 nu t: the derived prefactor equals r'^(3/4)/(r^(3/4) "
            f"sqrt(pi*12 nu t)) (SymPy: {root_all}); only that form makes the t -> 0 limit "
            "Sigma0 (the Gaussian in r' integrates to sqrt(12 pi nu t)). Read literally, the "
            f"printed form is too large by 1/sqrt(12 nu t) = {n['literal_factor']:.3g} at one "
            "period at r1 for the figure-1 parameters. With the root corrected, (2) is low by "
            f"{n['rel_error_one_period']:.3g} relative there (leading term of the next Hankel "
            f"order, 9 nu t/(16 r^2) = {n['next_order_estimate']:.3g}).")


EQ2 = Row("eq2", "Small-t form (2) from I_{1/4}(x) ~ e^x / sqrt(2 pi x)",
          derived=_eq2_derived, printed=_eq2_printed, rule=SymbolicEqual(),
          describe=_eq2_text, data=lambda d, p: dict(_eq2_numbers()))


# --------------------------------------------------------------------------- Pringle's v_r
@functools.cache
def _pringle():
    """dSigma/dt at t -> 0 two ways: from the solution, and from continuity with the printed v_r."""
    import sympy as sp

    from ringtheory._lambdify import numeric
    from ringtheory.spreading import (
        initial_surface_density,
        radial_velocity_expression,
        surface_density,
        symbols,
    )

    s = symbols()
    r, nu, r0, l = s["r"], s["nu"], s["r0"], s["l"]
    P = _fig1()
    vr = radial_velocity_expression()
    rq = np.linspace(0.83, 0.87, 9)
    Sig0 = sp.exp(-((r - r0) / l) ** 2)
    cont = numeric((r, nu, r0, l), -sp.diff(r * Sig0 * vr, r) / r)
    from_vr = np.asarray(cont(rq, P["nu"], P["r0"], P["l"]), dtype=float)
    dt = 1e-3
    s0 = initial_surface_density(rq, **ANNULUS.profile)
    d1 = (surface_density(rq, dt, **P) - s0) / dt
    d2 = (surface_density(rq, dt / 2, **P) - s0) / (dt / 2)
    from_solution = 2 * d2 - d1                             # Richardson: O(dt^2)
    return {"vr": vr, "from_solution": from_solution, "from_vr": from_vr}


def _pringle_rel(d):
    return float(np.max(np.abs(d["from_solution"] - d["from_vr"])) / np.max(np.abs(d["from_vr"])))


def _pringle_text(d, p):
    import sympy as sp

    return (p,
            f"v_r = {sp.sstr(d['vr'])} = -3 nu (1/(2r) - 2(r - r0)/l^2)",
            "Closed form derived by SymPy. With this v_r the continuity equation -(1/r) d_r(r "
            "Sigma0 v_r) gives the solution's own dSigma/dt at t -> 0 (Richardson from Sigma(r, "
            f"1e-3) and Sigma(r, 5e-4), r in [0.83, 0.87]): max relative difference "
            f"{_pringle_rel(d):.2g}.")


PRINGLE = Row(
    "pringle_vr", "Pringle's initial radial velocity for the Gaussian",
    derived=_pringle, printed=lambda: "v_r = -3/(Sigma R^(1/2)) d/dR[nu Sigma R^(1/2)]",
    # the Richardson estimate of dSigma/dt from Sigma at t = 1e-3, 5e-4 has an O(dt^2)
    # error ~1e-5 relative; 1e-4 leaves a factor 10
    rule=Holds(lambda d, p: _pringle_rel(d) <= 1e-4,
               "the solution's dSigma/dt at t -> 0 equals -(1/r) d_r(r Sigma0 v_r) with the "
               "printed v_r to 1e-4 relative (Richardson error ~1e-5)"),
    describe=_pringle_text,
    data=lambda d, p: {"rel_rate_diff": _pringle_rel(d)},
    # the solution's initial rate 1 % off the printed v_r's: the printed v_r not the one
    mutations=(Mutation("the solution's dSigma/dt 1 % off the printed v_r's", lambda d, p: (
        {**d, "from_solution": d["from_vr"] * 1.01}, p)),),
)

#: the checks of section 1, in the paper's order
ROWS = (GREENS, EQ2, PRINGLE)
