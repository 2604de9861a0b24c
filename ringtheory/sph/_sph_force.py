"""The SPH acceleration alone (no central gravity) of given arrays, for the diagnostics
and the scene builder (which cannot import the state or the diagnostics: they import it).

Fixed smoothing: :func:`.forces.sph_accelerations` with ``gravity=False`` on a fresh
pair list.  Adaptive smoothing: the integrator's own evaluation (h_i solved at these
positions, :mod:`.smoothing`) minus the central gravity.
"""
from __future__ import annotations

import numpy as np


def sph_only_acceleration(positions, velocities, masses, scene, time=0.0, guess=None):
    """(n, 2) SPH acceleration at (positions, velocities) with ``scene``'s SPH parameters."""
    from .forces import central_gravity, sph_accelerations
    from .neighbours import build_pairs

    if scene.smoothing == "fixed":
        pl = build_pairs(positions, scene.support * scene.h, 0.0)
        return sph_accelerations(positions, velocities, masses, pl, **scene.physics(),
                                 gravity=False)[0]
    from .smoothing import _adaptive_evaluate, _build_adaptive_pairs

    h0 = np.full(len(masses), scene.h) if guess is None else np.asarray(guess, dtype=float)
    pl = _build_adaptive_pairs(positions, h0, scene.support, 0.5, time, velocities=velocities,
                               gm=scene.gm)
    acc = _adaptive_evaluate(positions, velocities, masses, scene, pl, h0, time)[2]
    return acc - central_gravity(positions, scene.softening, scene.gm)


def ring_mean_torque(positions, acceleration, ring_index):
    """Ring means of ``r a_phi = x a_y - y a_x`` (torque per unit mass), shape (n_rings,)."""
    idx = np.asarray(ring_index)
    tq = positions[:, 0] * acceleration[:, 1] - positions[:, 1] * acceleration[:, 0]
    return np.bincount(idx, weights=tq) / np.bincount(idx)
