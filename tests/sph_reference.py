"""Brute-force references for the SPH tests: explicit double loops over particles.

Written independently of the vectorised code in :mod:`ringtheory.sph`, from
the formulas of the force module's docstring, so that the tests compare two
implementations rather than one with itself.
"""
import math

import numpy as np

from ringtheory.sph import (
    KERNEL_SUPPORT,  # the cut is a parameter, not part of the formulas
)


def brute_force_accelerations(positions, velocities, masses, *, h, alpha, c, eta2,
                              beta=0.0, switch=False, pressure=False, softening=0.0,
                              support=KERNEL_SUPPORT, gravity=True, gm=1.0, kernel="cut"):
    """The SPH accelerations by an explicit double loop over particles.

    Written independently of :func:`ringtheory.sph.sph_accelerations` from the formulas in
    the module docstring, in the paper's per-particle form
    ``a_i = sum_j m_j Pi_ij grad_i W_ij``.  ``kernel="shifted"``: the density's
    kernel is ``W(r) - W(support h)`` inside the cut (the gradient is W's);
    ``"shifted_force"``: ``W(r) - W(R h) - (r - R h) W'(R h)`` for density and gradient.
    """
    x = np.asarray(positions, float)
    v = np.asarray(velocities, float)
    m = np.asarray(masses, float)
    n = len(m)
    rc2 = (support * h) ** 2

    def W(d2):
        return math.exp(-d2 / h ** 2) / (math.pi * h ** 2)

    rc = support * h
    dW_cut = -2.0 * rc / h ** 2 * W(rc2)           # dW/dr at the cut

    def Wd(d2):                                      # the density's kernel
        if kernel == "shifted":
            return W(d2) - W(rc2)
        if kernel == "shifted_force":
            return W(d2) - W(rc2) - (math.sqrt(d2) - rc) * dW_cut
        return W(d2)

    def gradW(d, d2):
        g = -2.0 * d / h ** 2 * W(d2)
        if kernel == "shifted_force" and d2 > 0:
            g = g - dW_cut * d / math.sqrt(d2)
        return g

    rho = np.zeros(n)
    for a in range(n):
        for b in range(n):
            d = x[a] - x[b]
            d2 = float(d @ d)
            if d2 < rc2:
                rho[a] += m[b] * Wd(d2)
    acc = np.zeros((n, 2))
    for a in range(n):
        for b in range(n):
            if a == b:
                continue
            d = x[a] - x[b]
            d2 = float(d @ d)
            if d2 >= rc2:
                continue
            grad = gradW(d, d2)
            mu = h * float((v[a] - v[b]) @ d) / (d2 + eta2)
            if switch and mu > 0:
                mu = 0.0
            visc = (alpha * c + beta * abs(mu)) * mu / (0.5 * (rho[a] + rho[b]))
            acc[a] += m[b] * visc * grad
            if pressure:
                acc[a] -= m[b] * (c ** 2 / rho[a] + c ** 2 / rho[b]) * grad
        if gravity:
            r2 = float(x[a] @ x[a]) + softening ** 2
            acc[a] -= gm * x[a] / r2 ** 1.5
    return acc, rho


def brute_force_pairs(positions, cutoff):
    """All pairs (i < j) with ``|r_ij| < cutoff`` by a double loop."""
    positions = np.asarray(positions, dtype=float)
    n = len(positions)
    out = []
    for a in range(n):
        for b in range(a + 1, n):
            d = positions[a] - positions[b]
            if d @ d < cutoff * cutoff:
                out.append((a, b))
    return np.array(out, dtype=np.int64).reshape(-1, 2)


def brute_force_number_density(positions, smoothing_lengths, support=KERNEL_SUPPORT):
    """``n_a = sum_b (exp(-r_ab^2/h_a^2) - exp(-support^2))/(pi h_a^2)`` over
    ``r_ab < support h_a``, self included (the kernel shifted to be continuous at its cut)."""
    x = np.asarray(positions, float)
    hs = np.asarray(smoothing_lengths, float)
    n = len(x)
    out = np.zeros(n)
    for a in range(n):
        for b in range(n):
            d = x[a] - x[b]
            d2 = float(d @ d)
            if d2 < (support * hs[a]) ** 2:
                out[a] += (math.exp(-d2 / hs[a] ** 2) - math.exp(-support ** 2)) / (
                    math.pi * hs[a] ** 2)
    return out


def brute_force_adaptive_accelerations(positions, velocities, masses, smoothing_lengths, *, h,
                                       alpha, c, eta2, beta=0.0, switch=False, pressure=False,
                                       softening=0.0, support=KERNEL_SUPPORT, gravity=True,
                                       gm=1.0, kernel="cut"):
    """The adaptive-h accelerations by a double loop, in per-particle form.

    From the formulas of ``ringtheory.sph.smoothing``: ``rho_a = sum_b m_b W(r_ab, h_a)``;
    ``a_a = sum_b m_b Pi_ab (grad_a W(r_ab, h_a) + grad_a W(r_ab, h_b)) / 2`` with
    ``Pi_ab = (alpha c_ab + beta |mu_ab|) mu_ab / rho_bar_ab``,
    ``mu_ab = h_ab v_ab . r_ab / (r_ab^2 + eta^2)``, ``h_ab = (h_a + h_b)/2``
    and the sound speed rescaled so that ``c_ab h_ab = c h``.  ``kernel="shifted"``: the
    density's kernel is ``W(r, h_a) - W(support h_a, h_a)`` inside the cut.
    """
    x = np.asarray(positions, float)
    v = np.asarray(velocities, float)
    m = np.asarray(masses, float)
    hs = np.asarray(smoothing_lengths, float)
    n = len(m)

    def W(d2, hh):
        if d2 >= (support * hh) ** 2:
            return 0.0
        return math.exp(-d2 / hh ** 2) / (math.pi * hh ** 2)

    rho = np.zeros(n)
    for a in range(n):
        w_cut = math.exp(-support ** 2) / (math.pi * hs[a] ** 2) if kernel == "shifted" else 0.0
        for b in range(n):
            d = x[a] - x[b]
            d2 = float(d @ d)
            if d2 < (support * hs[a]) ** 2:
                rho[a] += m[b] * (W(d2, hs[a]) - w_cut)
    acc = np.zeros((n, 2))
    for a in range(n):
        for b in range(n):
            if a == b:
                continue
            d = x[a] - x[b]
            d2 = float(d @ d)
            grad = 0.5 * (-2.0 * d / hs[a] ** 2 * W(d2, hs[a]) - 2.0 * d / hs[b] ** 2 * W(d2, hs[b]))
            hab = 0.5 * (hs[a] + hs[b])
            cab = c * h / hab
            mu = hab * float((v[a] - v[b]) @ d) / (d2 + eta2)
            if switch and mu > 0:
                mu = 0.0
            visc = (alpha * cab + beta * abs(mu)) * mu / (0.5 * (rho[a] + rho[b]))
            acc[a] += m[b] * visc * grad
            if pressure:
                acc[a] -= m[b] * (c ** 2 / rho[a] + c ** 2 / rho[b]) * grad
        if gravity:
            r2 = float(x[a] @ x[a]) + softening ** 2
            acc[a] -= gm * x[a] / r2 ** 1.5
    return acc, rho


#: option sets of the force under which the vectorised forces are checked against the loops
FORCE_OPTIONS = [
    dict(),
    dict(switch=True),
    dict(beta=2.0),
    dict(beta=2.0, switch=True),
    dict(pressure=True, softening=0.05),
    dict(support=2.0),
    dict(gm=4.0, softening=0.05),       # G M != 1: the gravity of the scene's gm
    dict(kernel="shifted"),             # the density's kernel shifted to zero at the cut
    dict(kernel="shifted", support=2.0, beta=2.0),   # a shift large enough to matter
]

#: the options of the fixed-h force only (the adaptive path refuses them)
FIXED_FORCE_OPTIONS = FORCE_OPTIONS + [
    dict(kernel="shifted_force"),
    dict(kernel="shifted_force", support=2.0, beta=2.0, pressure=True),
]
