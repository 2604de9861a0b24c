"""Numeric roots of the dispersion relation (15) of the viscous ring.

.. math:: \\omega^3 - i g\\Phi\\omega^2 + (2 i g\\Psi - 1)\\omega - 3 i g\\Phi = 0 \\qquad (15)

All formulas come from :mod:`ringtheory.linear` (the cubic as derived from
(13), (14), its Cardano roots and the perturbative roots (16)-(18)) through
the single lambdify layer :func:`ringtheory._lambdify.numeric`; nothing is
re-typed here.  The cubic depends on ``g, Phi, Psi`` only through
``x = g Phi`` and ``y = g Psi``.

Root order, everywhere: ``[omega ~ gamma, omega ~ 1 + gamma, omega ~ -1 + gamma]``,
i.e. the partners of (18), (16), (17).  A mode ``exp(i omega tau)`` grows at
the rate ``-Im(omega)`` per unit tau.
"""
from __future__ import annotations

import functools
import itertools

import numpy as np

from ringtheory import _validation as _v
from ringtheory._lambdify import numeric
from ringtheory.thresholds import first_crossing

__all__ = [
    "dispersion_roots",
    "perturbative_roots",
    "second_order_roots",
    "cubic_residual",
    "first_order_error",
    "error_crossing",
    "match_roots",
    "UNPERTURBED",
]

#: the inviscid frequencies of the three branches, in the root order
UNPERTURBED = np.array([0.0, 1.0, -1.0], dtype=complex)
_PERMS = np.array(list(itertools.permutations(range(3))))


@functools.cache
def _functions():
    import sympy as sp

    from ringtheory import linear as L

    cubic = L.dispersion_cubic("paper")
    args = (L.g, L.Phi, L.Psi)
    closed = sp.solve(cubic, L.omega)
    gam1 = L.perturbative_gammas(1)
    gam2 = L.perturbative_gammas(2)
    first = [w0 + gam1[w0][0] for w0 in (0, 1, -1)]
    second = [w0 + gam2[w0][0] + gam2[w0][1] for w0 in (0, 1, -1)]
    coeffs = sp.Poly(cubic, L.omega).all_coeffs()
    return {
        "closed": numeric(args, closed),
        "poly": numeric((L.omega,) + args, cubic),
        "dpoly": numeric((L.omega,) + args, sp.diff(cubic, L.omega)),
        "coeffs": numeric(args, coeffs),
        "first": numeric(args, first),
        "second": numeric(args, second),
    }


def _inputs(g, Phi, Psi):
    gv = _v.as_finite(g, "g")
    Phiv = _v.as_finite(Phi, "Phi")
    Psiv = _v.as_finite(Psi, "Psi")
    try:
        gv, Phiv, Psiv = np.broadcast_arrays(gv, Phiv, Psiv)
    except ValueError as exc:
        raise ValueError(f"g, Phi and Psi must broadcast together, got shapes "
                         f"{np.shape(g)}, {np.shape(Phi)}, {np.shape(Psi)}") from exc
    return gv, Phiv, Psiv


def _stack(values, shape):
    return np.stack([np.broadcast_to(np.asarray(v, dtype=complex), shape) for v in values], axis=-1)


def _unordered_roots(x, y):
    """All three roots of (15) for g = 1, Phi = x, Psi = y (1-D arrays): closed form, polished."""
    f = _functions()
    one = np.ones_like(x)
    with np.errstate(all="ignore"):
        r = _stack(f["closed"](one + 0j, x + 0j, y + 0j), x.shape)
        for _ in range(2):                       # Newton polish of the Cardano roots
            p = f["poly"](r, one[:, None], x[:, None], y[:, None])
            dp = f["dpoly"](r, one[:, None], x[:, None], y[:, None])
            r = r - p / dp
    scale = 1.0 + np.abs(r)
    resid = np.abs(f["poly"](r, one[:, None], x[:, None], y[:, None])) / scale**3
    bad = ~np.all(np.isfinite(r), axis=-1) | np.any(resid > 1e-10, axis=-1)
    if np.any(bad):                              # degenerate Cardano branch: companion matrix
        c = _stack(f["coeffs"](one[bad], x[bad], y[bad]), (int(bad.sum()),))
        comp = np.zeros((c.shape[0], 3, 3), dtype=complex)
        comp[:, 0, :] = -c[:, 1:] / c[:, :1]
        comp[:, 1, 0] = comp[:, 2, 1] = 1.0
        r[bad] = np.linalg.eigvals(comp)
    return r


def match_roots(prev, new):
    """Root continuation: permute the columns of ``new`` (m, 3) to be nearest to ``prev`` (m, 3).

    Of the six orderings of each row the one with the smallest sum of squared
    distances to ``prev`` is taken.  Used by :func:`dispersion_roots` and by
    ``ringtheory.spectrum`` to follow the three branches from (0, 1, -1).
    """
    cost = np.abs(new[:, _PERMS] - prev[:, None, :]) ** 2          # (m, 6, 3)
    best = _PERMS[np.argmin(cost.sum(-1), axis=1)]                 # (m, 3)
    return np.take_along_axis(new, best, axis=1)


def dispersion_roots(g, Phi, Psi):
    """Exact roots of the dispersion relation (15), ordered by branch.

    Parameters
    ----------
    g : float or array
        ``2 alpha c h / epsilon`` in ring units.
    Phi, Psi : float or array, broadcasting with ``g``
        The lattice sums of (13), (14).

    Returns
    -------
    ndarray, complex, shape (..., 3)
        The roots ``[omega ~ gamma, omega ~ 1 + gamma, omega ~ -1 + gamma]``.
        Each root is followed continuously from its inviscid value (0, 1, -1)
        along ``(s g Phi, s g Psi)``, ``s: 0 -> 1``, by matching the roots at
        successive ``s`` (geometric steps of about 6 %); where two branches
        collide on that path the labelling past the collision is a convention.

    Notes
    -----
    The roots are SymPy's Cardano solution of the derived cubic, lambdified
    and polished by two Newton steps; where that closed form is degenerate
    the companion-matrix eigenvalues are used.
    """
    gv, Phiv, Psiv = _inputs(g, Phi, Psi)
    shape = gv.shape
    x = (gv * Phiv).ravel()
    y = (gv * Psiv).ravel()
    prev = np.broadcast_to(UNPERTURBED, (x.size, 3)).copy()
    size = np.maximum(np.abs(x), np.abs(y))
    if x.size:
        s_min = min(1.0, 1e-3 / max(size.max(), 1e-300))
        n_steps = max(2, int(np.ceil(40 * np.log10(1.0 / s_min))) + 1) if s_min < 1 else 1
        for s in np.geomspace(s_min, 1.0, n_steps):
            prev = match_roots(prev, _unordered_roots(s * x, s * y))
    return prev.reshape(shape + (3,))


def perturbative_roots(g, Phi, Psi):
    """First-order roots (18), (16), (17) of (15).

    .. math:: \\omega \\approx -3 i g\\Phi,\\quad 1 + i g(2\\Phi-\\Psi),\\quad -1 + i g(2\\Phi+\\Psi)

    Parameters
    ----------
    g, Phi, Psi : float or arrays broadcasting together

    Returns
    -------
    ndarray, complex, shape (..., 3)
        ``[omega ~ gamma, omega ~ 1 + gamma, omega ~ -1 + gamma]`` as derived
        by :func:`ringtheory.linear.perturbative_gammas` (first order).
    """
    gv, Phiv, Psiv = _inputs(g, Phi, Psi)
    return _stack(_functions()["first"](gv, Phiv, Psiv), gv.shape)


def second_order_roots(g, Phi, Psi):
    """Roots of (15) to second order in g, same order as :func:`perturbative_roots`.

    Returns
    -------
    ndarray, complex, shape (..., 3)
    """
    gv, Phiv, Psiv = _inputs(g, Phi, Psi)
    return _stack(_functions()["second"](gv, Phiv, Psiv), gv.shape)


def cubic_residual(omega, g, Phi, Psi):
    """Left-hand side of (15) at ``omega`` (complex array broadcasting with g, Phi, Psi)."""
    w = _v.as_finite(omega, "omega", dtype=complex)
    gv, Phiv, Psiv = _inputs(g, Phi, Psi)
    return np.asarray(_functions()["poly"](w, gv, Phiv, Psiv), dtype=complex)


def first_order_error(gPhi, gPsi):
    """Relative error of the first-order shifts gamma (16)-(18) against the exact roots.

    For each branch ``n`` with inviscid frequency ``omega0_n`` in (0, 1, -1),

    .. math:: e_n = |\\gamma^{(1)}_n - \\gamma_n| / |\\gamma_n|,\\qquad \\gamma_n = \\omega_n - \\omega_{0,n},

    the error of the *shift* (the frequency itself is dominated by
    ``omega0 = +-1`` and would hide the failure of (16), (17)).

    Parameters
    ----------
    gPhi, gPsi : float or arrays broadcasting together
        ``g Phi`` and ``g Psi`` (the cubic depends on nothing else).

    Returns
    -------
    ndarray, float, shape (..., 3)
        ``[e_gamma, e_(1+gamma), e_(-1+gamma)]``; ``inf`` where the exact shift is 0.
    """
    x = _v.as_finite(gPhi, "gPhi")
    y = _v.as_finite(gPsi, "gPsi")
    exact = dispersion_roots(1.0, x, y)
    first = perturbative_roots(1.0, x, y)
    gam = exact - UNPERTURBED
    with np.errstate(divide="ignore", invalid="ignore"):
        err = np.abs(first - exact) / np.abs(gam)
    return np.where(np.abs(gam) > 0, err, np.inf)


def error_crossing(ratio, level, branch, *, gPhi_max=1e3, n_grid=200):
    """Smallest ``g Phi`` on the ray ``Psi = ratio * Phi`` where :func:`first_order_error` reaches ``level``.

    "Reaches" is ``error >= level``, the convention of
    :func:`ringtheory.thresholds.first_crossing`.

    Parameters
    ----------
    ratio : float
        ``Psi / Phi`` of the ray.
    level : float
        Relative error threshold (> 0), e.g. 0.01.
    branch : int
        0, 1, 2 for the roots near 0, 1, -1.
    gPhi_max : float
        Upper end of the search (log grid from 1e-6).
    n_grid : int
        Number of grid points; the bracketing interval is then resampled on 129
        points and log(error) interpolated linearly in log(g Phi) (relative
        precision of the crossing ~1e-5 for a smooth error).

    Returns
    -------
    float
        The crossing ``g Phi`` (``nan`` if the error stays below ``level`` up to ``gPhi_max``).
    """
    ratio = _v.finite_scalar(ratio, "ratio")
    level = _v.positive_scalar(level, "level")
    branch = _v.integer_scalar(branch, "branch", minimum=0)
    if branch > 2:
        raise ValueError(f"branch must be 0, 1 or 2, got {branch}")
    gPhi_max = _v.positive_scalar(gPhi_max, "gPhi_max")
    n_grid = _v.integer_scalar(n_grid, "n_grid", minimum=10)
    xs = np.geomspace(1e-6, gPhi_max, n_grid)
    err = first_order_error(xs, ratio * xs)[:, branch]
    reached = np.nonzero(err >= level)[0]
    if reached.size == 0:
        return float("nan")
    j = reached[0]
    if j == 0:
        return float(xs[0])
    # refine inside the bracket on a fine grid, then interpolate log(error) linearly in log(g Phi)
    fine = np.geomspace(xs[j - 1], xs[j], 129)
    ef = first_order_error(fine, ratio * fine)[:, branch]
    return first_crossing(fine, ef, level, log_x=True)
