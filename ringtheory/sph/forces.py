"""Forces of the SPH ring model: central gravity, summation density, viscosity.

Everything is computed on per-pair arrays from a :class:`~.neighbours.PairList`
and scattered back onto particles with ``np.bincount`` (never ``a[idx] += x``,
which applies a repeated index once).  No N x N array is formed.

Viscous acceleration (section 2, Monaghan 1992 eq. 4.1):

.. math::

    \\mathbf a_i = \\sum_j \\frac{m_j}{\\bar\\rho_{ij}}\\,(\\alpha c + \\beta|\\mu_{ij}|)\\,
        \\mu_{ij}\\,\\nabla_i W_{ij}, \\qquad
    \\mu_{ij} = \\frac{h\\,\\mathbf v_{ij}\\cdot\\mathbf r_{ij}}{r_{ij}^2 + \\eta^2},
    \\qquad \\nabla_i W_{ij} = -\\frac{2\\mathbf r_{ij}}{h^2} W_{ij}.

With ``beta = 0`` this is the paper's force.  The paper writes ``m_j/rho_j``;
here ``rho_bar_ij = (rho_i + rho_j)/2`` as in Monaghan's Pi_ij, so that the pair
force is antisymmetric (``m_i a_ij = -m_j a_ji``) and directed along r_ij:
linear and angular momentum are conserved to round-off.  For a uniform ring
(all rho_j equal) the two forms are identical; the density of an equal-mass
ring is ``rho = epsilon m / h^2``, the paper's epsilon.

By default the force acts on *all* pairs, approaching and receding, as the
linear analysis assumes.  ``switch=True`` gives Monaghan's (1992) form, zero for
receding pairs (``v_ij . r_ij >= 0``).  The ``beta`` term is the quadratic
(``mu^2``) term of Monaghan's Pi_ij: ``Pi_ij = -(alpha c + beta |mu|) mu / rho_bar``
equals Monaghan's ``(-alpha c mu + beta mu^2)/rho_bar`` for approaching pairs
(mu < 0), and written with ``|mu|`` it stays dissipative when it also acts on
receding pairs (``switch=False``).

Optional pressure (``pressure=True``): isothermal ``P = c^2 rho`` with the
symmetric ``-sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) grad_i W_ij``.  No self-gravity.
"""
from __future__ import annotations

import math

import numpy as np

from .kernel import KERNEL_SUPPORT

__all__ = [
    "central_gravity",
    "summation_density",
    "sph_accelerations",
    "brute_force_accelerations",
]


def central_gravity(positions, softening=0.0):
    """Acceleration of the central point mass G M = 1 at the origin.

    Parameters
    ----------
    positions : (n, 2) array
    softening : float
        Plummer softening length s: ``a = -x / (|x|^2 + s^2)^{3/2}``.

    Returns
    -------
    (n, 2) array
    """
    x = positions[:, 0]
    y = positions[:, 1]
    r2 = x * x + y * y + softening * softening
    f = -1.0 / (r2 * np.sqrt(r2))
    return np.stack((f * x, f * y), axis=1)


def _pair_geometry(positions, pairs, cutoff, h):
    """Per-pair (i, j, dx, dy, r2, e) over the candidate list, with
    ``e = exp(-r2/h^2)`` inside the cut-off and exactly 0 outside.

    Pairs beyond the cut are kept with zero weight rather than compressed
    away: a boolean compress of five pair arrays costs more than the
    arithmetic on the ~30 % extra pairs that the skin brings.
    """
    i, j = pairs.i, pairs.j
    xs = np.ascontiguousarray(positions[:, 0])
    ys = np.ascontiguousarray(positions[:, 1])
    dx = np.take(xs, i)
    dx -= np.take(xs, j)
    dy = np.take(ys, i)
    dy -= np.take(ys, j)
    r2 = dx * dx
    r2 += dy * dy
    e = np.exp(r2 * (-1.0 / (h * h)))
    e *= r2 < cutoff * cutoff
    return i, j, dx, dy, r2, e


def summation_density(positions, masses, pairs, h, support=KERNEL_SUPPORT):
    """Summation density ``rho_i = sum_j m_j W_ij``, self term included.

    Parameters
    ----------
    positions : (n, 2) array
    masses : (n,) array
    pairs : PairList
        Built with ``cutoff >= support * h``.
    h : float
    support : float
        Kernel cut-off in units of h.

    Returns
    -------
    (n,) array
        For an equal-mass ring, ``rho h^2 / m`` is the paper's epsilon.
    """
    i, j, _, _, _, e = _pair_geometry(positions, pairs, support * h, h)
    return _density(masses, i, j, e, h)


def _scatter(idx, weights, n):
    """``out[k] = sum of weights where idx == k`` (float even when empty)."""
    return np.bincount(idx, weights=weights, minlength=n).astype(float, copy=False)


def _density(masses, i, j, e, h):
    n = len(masses)
    norm = 1.0 / (math.pi * h * h)
    rho = np.array(masses, dtype=float)          # self term, W(0) = norm
    rho += _scatter(i, masses[j] * e, n)
    rho += _scatter(j, masses[i] * e, n)
    rho *= norm
    return rho


def sph_accelerations(positions, velocities, masses, pairs, *, h, alpha, c, eta2,
                      beta=0.0, switch=False, pressure=False, softening=0.0,
                      support=KERNEL_SUPPORT, gravity=True):
    """Total acceleration: central gravity + SPH viscosity (+ optional pressure).

    Parameters
    ----------
    positions, velocities : (n, 2) arrays
    masses : (n,) array
    pairs : PairList
        Candidate pairs; those farther than ``support * h`` are dropped here.
    h, alpha, c, eta2 : float
        Smoothing length, viscosity coefficient, sound speed, eta^2 (absolute).
    beta : float
        Coefficient of the quadratic viscosity term.
    switch : bool
        Monaghan's (1992) switch: viscosity only on approaching pairs.
    pressure : bool
        Add the isothermal pressure force, P = c^2 rho.
    softening : float
        Softening of the central mass.
    support : float
        Kernel cut-off in units of h.
    gravity : bool
        Include the central mass (False gives the SPH part alone).

    Returns
    -------
    acc : (n, 2) array
    rho : (n,) array
        Summation density.
    """
    n = len(masses)
    i, j, dx, dy, r2, e = _pair_geometry(positions, pairs, support * h, h)
    rho = _density(masses, i, j, e, h)
    f = np.zeros_like(r2)
    if alpha != 0.0 or beta != 0.0:
        vx = np.ascontiguousarray(velocities[:, 0])
        vy = np.ascontiguousarray(velocities[:, 1])
        mu = np.take(vx, i)
        mu -= np.take(vx, j)
        mu *= dx
        t = np.take(vy, i)
        t -= np.take(vy, j)
        t *= dy
        mu += t                                   # v_ij . r_ij
        r2 += eta2
        mu *= h
        mu /= r2                                  # mu_ij = h v.r / (r^2 + eta^2)
        if switch:
            np.minimum(mu, 0.0, out=mu)
        if beta != 0.0:
            coeff = alpha * c + beta * np.abs(mu)
            mu *= coeff
        else:
            mu *= alpha * c
        rbar = np.take(rho, i)
        rbar += np.take(rho, j)                   # 2 rho_bar
        mu /= rbar
        mu *= 2.0
        f = mu
    if pressure:
        f -= (c * c) * (1.0 / np.take(rho, i) + 1.0 / np.take(rho, j))
    # grad_i W_ij = (-2/h^2) W_ij r_ij = gw r_ij
    e *= -2.0 / (math.pi * h ** 4)
    f *= e
    # pair term: a_i += m_j f r_ij, a_j -= m_i f r_ij
    fi = masses[j] * f
    fj = masses[i] * f
    ax = _scatter(i, fi * dx, n) - _scatter(j, fj * dx, n)
    ay = _scatter(i, fi * dy, n) - _scatter(j, fj * dy, n)
    acc = np.stack((ax, ay), axis=1)
    if gravity:
        acc += central_gravity(positions, softening)
    return acc, rho


def brute_force_accelerations(positions, velocities, masses, *, h, alpha, c, eta2,
                              beta=0.0, switch=False, pressure=False, softening=0.0,
                              support=KERNEL_SUPPORT, gravity=True):
    """The same accelerations by an explicit double loop over particles (tests only).

    Written independently of :func:`sph_accelerations` from the formulas in
    the module docstring, in the paper's per-particle form
    ``a_i = sum_j m_j Pi_ij grad_i W_ij``.
    """
    x = np.asarray(positions, float)
    v = np.asarray(velocities, float)
    m = np.asarray(masses, float)
    n = len(m)
    rc2 = (support * h) ** 2

    def W(d2):
        return math.exp(-d2 / h ** 2) / (math.pi * h ** 2)

    rho = np.zeros(n)
    for a in range(n):
        for b in range(n):
            d = x[a] - x[b]
            d2 = float(d @ d)
            if d2 < rc2:
                rho[a] += m[b] * W(d2)
    acc = np.zeros((n, 2))
    for a in range(n):
        for b in range(n):
            if a == b:
                continue
            d = x[a] - x[b]
            d2 = float(d @ d)
            if d2 >= rc2:
                continue
            gradW = -2.0 * d / h ** 2 * W(d2)
            mu = h * float((v[a] - v[b]) @ d) / (d2 + eta2)
            if switch and mu > 0:
                mu = 0.0
            visc = (alpha * c + beta * abs(mu)) * mu / (0.5 * (rho[a] + rho[b]))
            acc[a] += m[b] * visc * gradW
            if pressure:
                acc[a] -= m[b] * (c ** 2 / rho[a] + c ** 2 / rho[b]) * gradW
        if gravity:
            r2 = float(x[a] @ x[a]) + softening ** 2
            acc[a] -= x[a] / r2 ** 1.5
    return acc, rho
