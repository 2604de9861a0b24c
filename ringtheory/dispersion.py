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


#: above this max(|g Phi|, |g Psi|) the Cardano form is not tried (measured against
#: mpmath: its small roots are wrong from ~1e14 on)
_CARDANO_MAX = 1e6


def _backward_error(r, a):
    """Relative backward error ``|p(r)| / sum_j |a_j| |r|^j`` of roots ``r`` (m, 3) of the
    monic cubic with coefficients ``a`` (m, 3) = [a2, a1, a0], evaluated without overflow
    (in ``u = 1/r`` where ``|r| > 1``), and the Newton step ``p/p'`` there."""
    a2, a1, a0 = (a[:, j:j + 1] for j in range(3))
    big = np.abs(r) > 1
    with np.errstate(all="ignore"):
        # |r| <= 1: Horner in r
        p = ((r + a2) * r + a1) * r + a0
        dp = (3 * r + 2 * a2) * r + a1
        den = ((np.abs(r) + np.abs(a2)) * np.abs(r) + np.abs(a1)) * np.abs(r) + np.abs(a0)
        # |r| > 1: p / r^3 as a polynomial in u = 1/r
        u = np.where(big, 1 / np.where(big, r, 1), 0)
        q = ((a0 * u + a1) * u + a2) * u + 1
        dq = (a1 * u + 2 * a2) * u + 3
        au = np.abs(u)
        qden = ((np.abs(a0) * au + np.abs(a1)) * au + np.abs(a2)) * au + 1
        err = np.where(big, np.abs(q) / qden, np.abs(p) / np.where(den > 0, den, 1))
        step = np.where(big, r * q / dq, p / dp)
    return err, step


def _scaled_roots(a):
    """Roots (m, 3) of the monic cubics ``w^3 + a2 w^2 + a1 w + a0`` (``a`` (m, 3)), for
    coefficients of any magnitude up to the float range.

    The companion matrix of the cubic rescaled by a power of two ``S`` (Fujiwara's
    bound: every root has ``|w| <= 2 S``) gives the largest root to relative
    precision; the other two come from backward deflation (``w^2 + b w + c`` with
    ``c = -a0/w1``, ``b = (c - a1)/w1``, stable for the largest root) and the
    cancellation-free quadratic formula.  Plain companion eigenvalues instead have
    *absolute* errors ~ eps |w1|, which swamp the small roots once
    ``|w1| >~ 1e16`` (and the coefficients overflow beyond ~1e100).
    """
    a2, a1, a0 = a[:, 0], a[:, 1], a[:, 2]
    with np.errstate(all="ignore"):
        bound = np.maximum.reduce([np.abs(a2), np.sqrt(np.abs(a1)), np.cbrt(np.abs(a0)),
                                   np.full(a2.shape, np.finfo(float).tiny)])
        S = np.ldexp(1.0, np.frexp(bound)[1])[:, None]                     # power of two
        comp = np.zeros(a.shape[:1] + (3, 3), dtype=complex)
        comp[:, 0, 0] = -a2 / S[:, 0]
        comp[:, 0, 1] = -a1 / S[:, 0] / S[:, 0]
        comp[:, 0, 2] = -a0 / S[:, 0] / S[:, 0] / S[:, 0]
        comp[:, 1, 0] = comp[:, 2, 1] = 1.0
        z = np.linalg.eigvals(comp)
        w1 = np.take_along_axis(z, np.argmax(np.abs(z), axis=1)[:, None], axis=1)[:, 0] * S[:, 0]
        nz = w1 != 0
        w1s = np.where(nz, w1, 1)
        c = np.where(nz, -a0 / w1s, 0)
        b = np.where(nz, (c - a1) / w1s, a2)
        m = np.maximum(np.abs(b), np.sqrt(np.abs(c)))
        ms = np.where(m > 0, np.ldexp(1.0, np.frexp(m)[1]), 1.0)
        bb, cc = b / ms, c / ms / ms
        d = np.sqrt(bb * bb - 4 * cc)
        qq = np.where(np.abs(bb + d) >= np.abs(bb - d), -(bb + d) / 2, -(bb - d) / 2)
        w2 = qq * ms
        w3 = np.where(qq != 0, cc / np.where(qq != 0, qq, 1), 0) * ms
        r = np.stack([w1, w2, w3], axis=1)
    err, step = _backward_error(r, a)                  # one Newton step, kept where it helps
    trial = r - np.where(np.isfinite(step), step, 0)
    err_t, _ = _backward_error(trial, a)
    return np.where(err_t < err, trial, r)


def _unordered_roots(x, y):
    """All three roots of (15) for g = 1, Phi = x, Psi = y (1-D arrays).

    The Cardano closed form, Newton-polished, where its roots pass a backward-error
    test (relative residual <= 1e-13 per root, and the three roots reproduce the
    coefficients through Vieta's relations); elsewhere (degenerate branches, and
    large ``|g Phi|, |g Psi|``, where Cardano's intermediate powers lose the small
    roots or overflow) the scaled companion matrix with deflation,
    :func:`_scaled_roots`.
    """
    f = _functions()
    one = np.ones_like(x)
    c = _stack(f["coeffs"](one, x, y), x.shape)
    a = c[:, 1:] / c[:, :1]                                  # monic: [a2, a1, a0]
    if x.size and np.maximum(np.abs(x), np.abs(y)).min() > _CARDANO_MAX:
        return _scaled_roots(a)
    with np.errstate(all="ignore"):
        r = _stack(f["closed"](one + 0j, x + 0j, y + 0j), x.shape)
        for _ in range(2):                       # Newton polish of the Cardano roots
            p = f["poly"](r, one[:, None], x[:, None], y[:, None])
            dp = f["dpoly"](r, one[:, None], x[:, None], y[:, None])
            r = r - p / dp
        err, _ = _backward_error(r, a)
        # Vieta: the roots must be the three roots, not one root found twice
        s1 = r.sum(-1)
        s2 = r[:, 0] * r[:, 1] + r[:, 0] * r[:, 2] + r[:, 1] * r[:, 2]
        s3 = r.prod(-1)
        mag = np.abs(r)
        e1 = np.abs(s1 + a[:, 0]) / (mag.sum(-1) + np.abs(a[:, 0]))
        e2 = np.abs(s2 - a[:, 1]) / (mag[:, 0] * mag[:, 1] + mag[:, 0] * mag[:, 2]
                                     + mag[:, 1] * mag[:, 2] + np.abs(a[:, 1]))
        e3 = np.abs(s3 + a[:, 2]) / (mag.prod(-1) + np.abs(a[:, 2]))
        vieta = np.maximum.reduce([e1, e2, e3])
    bad = (~np.all(np.isfinite(r), axis=-1) | np.any(~(err <= 1e-13), axis=-1)
           | ~(vieta <= 1e-12) | (np.maximum(np.abs(x), np.abs(y)) > _CARDANO_MAX))
    if np.any(bad):
        r[bad] = _scaled_roots(a[bad])
    return r


def match_roots(prev, new):
    """Root continuation: permute the columns of ``new`` (m, 3) to be nearest to ``prev`` (m, 3).

    Of the six orderings of each row the one with the smallest sum of squared
    distances to ``prev`` is taken.  Used by :func:`dispersion_roots` and by
    ``ringtheory.spectrum`` to follow the three branches from (0, 1, -1).

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.dispersion import match_roots
    >>> prev = np.array([[0, 1, -1]], dtype=complex)
    >>> new = np.array([[-1.01, 0.01, 0.99]], dtype=complex)
    >>> print(np.round(match_roots(prev, new).real, 2))     # reordered to follow (0, 1, -1)
    [[ 0.01  0.99 -1.01]]
    """
    cost = np.abs(new[:, _PERMS] - prev[:, None, :]) ** 2          # (m, 6, 3)
    best = _PERMS[np.argmin(cost.sum(-1), axis=1)]                 # (m, 3)
    return np.take_along_axis(new, best, axis=1)


#: largest |g Phi|, |g Psi| accepted: the coefficient 3 g Phi of (15) must stay finite
_MAX_COEFFICIENT = 1e300


def _continuation_sizes(x, y):
    """Path sizes ``max(|s x|, |s y|)`` at which the roots are matched.

    From 1e-3 (roots within 1e-3 of (0, 1, -1)), 40 geometric steps per decade (about
    6 %) while the roots still move relative to each other; beyond ``1e6 R`` (``R`` =
    ``max(|y/x|, |x/y|)^2``, which bounds the crossovers of the cubic's dominant balances
    at ``|s x| ~ 1``, ``|s y| ~ 1``, ``s x^2 ~ y`` and ``s y ~ x``) every root either tends
    to a constant or grows as a power of s (``s`` or ``s^{1/2}``), where nearest matching
    is unambiguous for any step ratio (the right pairing always costs less), and one
    step per decade is taken.
    """
    size = np.maximum(np.abs(x), np.abs(y))
    if not size.size or size.max() <= 1e-3:
        return np.empty(0)
    ax, ay = np.abs(x), np.abs(y)
    both = (ax > 0) & (ay > 0)
    with np.errstate(all="ignore"):
        ratio = np.where(both, np.maximum(ax / np.where(both, ay, 1), ay / np.where(both, ax, 1)), 1)
    R = float(np.clip(np.max(ratio), 1.0, 1e8)) ** 2
    top = float(size.max())
    fine_top = min(top, 1e6 * R)
    fine = np.geomspace(1e-3, fine_top, max(2, int(np.ceil(40 * np.log10(fine_top / 1e-3))) + 1))
    if top <= fine_top:
        return fine
    coarse = np.geomspace(fine_top, top, max(2, int(np.ceil(np.log10(top / fine_top))) + 1))
    return np.concatenate([fine, coarse[1:]])


def _scaled_match(prev, new):
    """:func:`match_roots` at a common power-of-two scale per point: the squared distances would
    overflow for roots beyond ~1e154, and the best permutation does not depend on scale."""
    e = np.frexp(np.maximum(np.abs(new).max(-1), np.abs(prev).max(-1)))[1][:, None]
    return np.ldexp(1.0, e) * match_roots(prev * np.ldexp(1.0, -e), new * np.ldexp(1.0, -e))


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
        successive ``s`` (geometric steps of about 6 %, coarser far in the
        asymptotic range: :func:`_continuation_sizes`); where two branches
        collide on that path the labelling past the collision is a convention.

    Raises
    ------
    ValueError
        If an input is not finite, the shapes do not broadcast, or
        ``|g Phi|`` or ``|g Psi|`` exceeds 1e300 (the cubic's coefficients
        would overflow).

    Notes
    -----
    For ``max(|g Phi|, |g Psi|) <= 1e6`` the roots are SymPy's Cardano solution
    of the derived cubic, lambdified and polished by two Newton steps, kept where
    they pass a backward-error and Vieta test.  Elsewhere (degenerate branches,
    and large arguments, where the float64 closed form and plain companion
    eigenvalues lose the small roots: at g Phi = 1e100 they returned
    ``[1, 0, 1e100 i]`` for the true ``0.5 +- 1.658 i, -1 + 1e100 i``) the scaled
    companion matrix with backward deflation (:func:`_scaled_roots`) is used.
    Tested against ``mpmath.polyroots`` for ``g Phi`` from 1e-12 to 1e200: relative
    error a few ulp per root where the roots are simple (near a double root the
    error grows like ``sqrt(eps)``, as it must for any float64 method).

    Examples
    --------
    The three roots of (15) for a weak viscosity, near 0, +1 and -1:

    >>> from ringtheory import dispersion_roots
    >>> omega = dispersion_roots(0.01, 1.0, 0.5)
    >>> print(", ".join(f"{w:.4f}" for w in omega))
    0.0003-0.0300j, 1.0003+0.0150j, -1.0006+0.0250j
    """
    gv, Phiv, Psiv = _inputs(g, Phi, Psi)
    shape = gv.shape
    with np.errstate(over="ignore"):             # an overflow is refused below, by name
        x = (gv * Phiv).ravel()
        y = (gv * Psiv).ravel()
    prev = np.broadcast_to(UNPERTURBED, (x.size, 3)).copy()
    size = np.maximum(np.abs(x), np.abs(y))
    with np.errstate(over="ignore"):
        too_big = ~(size <= _MAX_COEFFICIENT)
    if np.any(too_big):
        i = int(np.argmax(too_big))
        raise ValueError(f"g * Phi and g * Psi must be at most {_MAX_COEFFICIENT:g} in magnitude "
                         f"(the cubic's coefficients would overflow), got g * Phi = {x[i]!r}, "
                         f"g * Psi = {y[i]!r}")
    for sg in _continuation_sizes(x, y):
        act = np.nonzero(size > sg)[0]
        if act.size == 0:
            break
        s = sg / size[act]
        prev[act] = _scaled_match(prev[act], _unordered_roots(s * x[act], s * y[act]))
    if x.size:
        prev = _scaled_match(prev, _unordered_roots(x, y))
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

    Examples
    --------
    The first-order roots (16)-(18), beside the exact ones of :func:`dispersion_roots`:

    >>> from ringtheory import perturbative_roots
    >>> omega = perturbative_roots(0.01, 1.0, 0.5)
    >>> print(", ".join(f"{w + 0.0:.4f}" for w in omega))
    0.0000-0.0300j, 1.0000+0.0150j, -1.0000+0.0250j
    """
    gv, Phiv, Psiv = _inputs(g, Phi, Psi)
    return _stack(_functions()["first"](gv, Phiv, Psiv), gv.shape)


def second_order_roots(g, Phi, Psi):
    """Roots of (15) to second order in g, same order as :func:`perturbative_roots`.

    Returns
    -------
    ndarray, complex, shape (..., 3)

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.dispersion import dispersion_roots, second_order_roots
    >>> omega = second_order_roots(0.01, 1.0, 0.5)
    >>> print(", ".join(f"{w + 0.0:.4f}" for w in omega))
    0.0003-0.0300j, 1.0003+0.0150j, -1.0006+0.0250j
    >>> bool(np.max(np.abs(omega - dispersion_roots(0.01, 1.0, 0.5))) < 1e-4)  # O(g**3)
    True
    """
    gv, Phiv, Psiv = _inputs(g, Phi, Psi)
    with np.errstate(all="ignore"):
        out = _stack(_functions()["second"](gv, Phiv, Psiv), gv.shape)
    if not np.all(np.isfinite(out)):
        raise ValueError("second-order roots overflow the float range: g * Phi, g * Psi too large "
                         "(the expansion in g is meaningless there anyway)")
    return out


def cubic_residual(omega, g, Phi, Psi):
    """Left-hand side of (15) at ``omega`` (complex array broadcasting with g, Phi, Psi).

    Examples
    --------
    The exact roots make the cubic vanish to rounding:

    >>> import numpy as np
    >>> from ringtheory.dispersion import cubic_residual, dispersion_roots
    >>> omega = dispersion_roots(0.01, 1.0, 0.5)
    >>> bool(np.max(np.abs(cubic_residual(omega, 0.01, 1.0, 0.5))) < 1e-12)
    True
    """
    w = _v.as_finite(omega, "omega", dtype=complex)
    gv, Phiv, Psiv = _inputs(g, Phi, Psi)
    with np.errstate(all="ignore"):
        out = np.asarray(_functions()["poly"](w, gv, Phiv, Psiv), dtype=complex)
    if not np.all(np.isfinite(out)):
        raise ValueError("the cubic (15) overflows the float range at this omega, g, Phi, Psi "
                         "(|omega|^3 or g Phi omega^2 beyond ~1e308)")
    return out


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

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import first_order_error
    >>> print(np.round(first_order_error(0.01, 0.005), 4))    # branches 0, +1, -1
    [0.0101 0.0175 0.0225]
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

    Examples
    --------
    Where the first-order gamma of the branch near 0 is 1 % off, on the ray Psi = Phi / 2:

    >>> from ringtheory.dispersion import error_crossing, first_order_error
    >>> x = error_crossing(0.5, 0.01, 0)
    >>> round(x, 5)
    0.00995
    >>> round(float(first_order_error(x, 0.5 * x)[0]), 4)
    0.01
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
