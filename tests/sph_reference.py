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
                              support=KERNEL_SUPPORT, gravity=True):
    """The SPH accelerations by an explicit double loop over particles.

    Written independently of :func:`ringtheory.sph.sph_accelerations` from the formulas in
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
