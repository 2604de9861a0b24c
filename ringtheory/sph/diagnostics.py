"""Diagnostics of an SPH scene or state (code units, G M = 1).

Every function takes a :class:`~.scenes.Scene` or a :class:`~.integrator.State`.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .. import _validation as V
from . import _checks as C

__all__ = [
    "total_mass",
    "linear_momentum",
    "angular_momentum",
    "energy",
    "eccentricities",
    "ring_variables",
    "ring_displacements",
    "fourier_amplitudes",
    "FourierAmplitudes",
    "ring_width",
    "binned_surface_density",
]


def _arrays(obj):
    """(positions, velocities, masses, scene, time) of a Scene or State."""
    from .scenes import Scene
    from .state import State, _check_state

    if isinstance(obj, Scene):
        return obj.positions, obj.velocities, obj.masses, obj, 0.0
    if not isinstance(obj, State):
        raise ValueError(f"state_or_scene must be a Scene or a State, got {type(obj).__name__}")
    _check_state(obj, "state_or_scene")
    return obj.positions, obj.velocities, obj.masses, obj.scene, float(obj.time)


def total_mass(state_or_scene):
    """Total mass ``sum m_i``."""
    return float(np.sum(_arrays(state_or_scene)[2]))


def linear_momentum(state_or_scene):
    """Total linear momentum ``sum m_i v_i``, shape (2,)."""
    _, v, m, _, _ = _arrays(state_or_scene)
    return m @ v


def angular_momentum(state_or_scene):
    """Total angular momentum ``L_z = sum m_i (x_i v_{y,i} - y_i v_{x,i})``."""
    x, v, m, _, _ = _arrays(state_or_scene)
    return float(np.sum(m * (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0])))


def energy(state_or_scene, *, components=False):
    """Kinetic plus central-potential energy ``sum m (v^2/2 - 1/sqrt(r^2 + s^2))``.

    No self-gravity and no internal energy (isothermal, no pressure by
    default).  With ``components=True`` returns ``(kinetic, potential)``.
    """
    x, v, m, scene, _ = _arrays(state_or_scene)
    components = C.boolean(components, "components")
    kin = 0.5 * float(np.sum(m * np.sum(v * v, axis=1)))
    pot = -float(np.sum(m / np.sqrt(np.sum(x * x, axis=1) + scene.softening ** 2)))
    return (kin, pot) if components else kin + pot


def eccentricities(state_or_scene):
    """Osculating Kepler eccentricities from (r, v), shape (n,).

    ``e = |(v^2 - 1/r) x - (x . v) v|`` for G M = 1 (the softening is ignored).
    """
    x, v, _, _, _ = _arrays(state_or_scene)
    r = np.hypot(x[:, 0], x[:, 1])
    if np.any(r == 0):
        raise ValueError(f"state_or_scene has a particle at the origin (index "
                         f"{int(np.flatnonzero(r == 0)[0])}): its Kepler eccentricity is undefined")
    v2 = np.sum(v * v, axis=1)
    xv = np.sum(x * v, axis=1)
    e = (v2 - 1.0 / r)[:, None] * x - xv[:, None] * v
    return np.hypot(e[:, 0], e[:, 1])


def _members(scene, ring):
    ring = V.integer_scalar(ring, "ring", minimum=0)
    if ring >= len(scene.ring_radii):
        raise ValueError(f"ring must be < {len(scene.ring_radii)}, got {ring}")
    return ring, np.flatnonzero(scene.ring_index == ring)


def ring_variables(positions, t, radius, theta):
    """``q_i = r_i/a - 1`` and ``sigma_i = phi_i - Omega t - Theta_i`` wrapped to (-pi, pi].

    The paper's ring variables (section 2) from raw arrays: ``positions`` (m, 2),
    code time ``t``, ring radius ``a = radius`` (Omega = a^{-3/2}) and the
    unperturbed azimuths ``theta`` (m,).  Returns ``(q, sigma)``, each (m,).
    """
    r = np.hypot(positions[:, 0], positions[:, 1])
    phi = np.arctan2(positions[:, 1], positions[:, 0])
    sigma = np.angle(np.exp(1j * (phi - radius**-1.5 * t - theta)))
    return r / radius - 1.0, sigma


def ring_displacements(state_or_scene, ring=0):
    """The paper's ring variables q_i and sigma_i (section 2) of one ring.

    ``r_i = a (1 + q_i)`` and ``phi_i = Theta_i + Omega t + sigma_i`` with a the
    ring's unperturbed radius, Omega = a^{-3/2} and Theta_i the particle's
    unperturbed azimuth; sigma is wrapped to (-pi, pi].

    Returns
    -------
    theta : (n_ring,) array, q : (n_ring,) array, sigma : (n_ring,) array
    """
    x, _, _, scene, t = _arrays(state_or_scene)
    ring, idx = _members(scene, ring)
    a = float(scene.ring_radii[ring])
    theta = scene.theta0[idx]
    q, sigma = ring_variables(x[idx], t, a, theta)
    return theta, q, sigma


class FourierAmplitudes(NamedTuple):
    """Azimuthal Fourier amplitudes of a ring's displacements.

    ``k`` (m,) wave numbers 0..n//2; ``A``, ``B`` (m,) complex with
    ``q_i = sum_k Re(A_k e^{i k Theta_i})``, ``sigma_i = sum_k Re(B_k e^{i k Theta_i})``
    (eqs. 9-10).
    """

    k: np.ndarray
    A: np.ndarray
    B: np.ndarray


def fourier_amplitudes(state_or_scene, ring=0):
    """Fourier amplitudes A_k, B_k of q_i and sigma_i on one ring (eqs. 9-10).

    For equally spaced ``Theta_i = Theta_0 + 2 pi i / n``:
    ``A_k = (w_k / n) sum_i q_i e^{-i k Theta_i}`` with w_k = 1 for k = 0 and
    k = n/2, else 2, so that a pure mode ``q_i = Re(A e^{i k Theta_i})``
    returns A_k = A.

    Returns
    -------
    FourierAmplitudes
        ``k`` (n//2 + 1,), ``A`` and ``B`` complex (n//2 + 1,).
    """
    theta, q, sigma = ring_displacements(state_or_scene, ring)
    n = len(theta)
    k = np.arange(n // 2 + 1)
    w = np.full(len(k), 2.0)
    w[0] = 1.0
    if n % 2 == 0:
        w[-1] = 1.0
    A = np.empty(len(k), complex)
    B = np.empty(len(k), complex)
    for kk in k:           # a loop over k keeps memory O(n)
        e = np.exp(-1j * kk * theta)
        A[kk] = w[kk] / n * (q @ e)
        B[kk] = w[kk] / n * (sigma @ e)
    return FourierAmplitudes(k, A, B)


def ring_width(state_or_scene, ring=None):
    """Radial width of a ring: RMS of ``r - mean(r)`` over its particles.

    Parameters
    ----------
    ring : int, optional
        Ring number; default all rings.

    Returns
    -------
    float (one ring) or (nrings,) array
    """
    x, _, _, scene, _ = _arrays(state_or_scene)
    r = np.hypot(x[:, 0], x[:, 1])
    rings = range(len(scene.ring_radii)) if ring is None else [_members(scene, ring)[0]]
    out = []
    for k in rings:
        rk = r[scene.ring_index == k]
        out.append(float(np.sqrt(np.mean((rk - rk.mean()) ** 2))))
    return out[0] if ring is not None else np.array(out)


def binned_surface_density(state_or_scene, edges=None, bins=None):
    """Surface density Sigma(r) in radial bins: mass / bin area.

    Normalised like :mod:`ringtheory.spreading`: the annulus's masses are
    set so that on its cells ``Sigma = Sigma0(r)`` of eq. (1), peak 1, at t = 0.

    Parameters
    ----------
    edges : (nb + 1,) increasing array, optional
        Bin edges.  Default: for an annulus its ring cells
        ``r1 + k dr`` (``bins`` times finer if given); otherwise ``bins``
        (default 50) equal bins over the particles' radii.
    bins : int, optional

    Returns
    -------
    centres : (nb,) array, Sigma : (nb,) array
    """
    x, _, m, scene, _ = _arrays(state_or_scene)
    r = np.hypot(x[:, 0], x[:, 1])
    if edges is not None and bins is not None:
        raise ValueError("give edges or bins, not both (bins would be ignored)")
    if edges is None:
        p = scene.params
        if scene.name == "annulus" and "r1" in p:
            sub = 1 if bins is None else V.integer_scalar(bins, "bins", minimum=1)
            edges = np.linspace(p["r1"], p["r2"], p["n_rings"] * sub + 1)
        else:
            nb = 50 if bins is None else V.integer_scalar(bins, "bins", minimum=1)
            edges = np.linspace(r.min(), r.max() * (1 + 1e-12), nb + 1)
    edges = V.as_nonnegative(edges, "edges")
    if edges.ndim != 1 or len(edges) < 2 or np.any(np.diff(edges) <= 0):
        raise ValueError("edges must be a 1D increasing array of at least 2 radii")
    mass, _ = np.histogram(r, bins=edges, weights=m)
    area = math.pi * (edges[1:] ** 2 - edges[:-1] ** 2)
    return 0.5 * (edges[1:] + edges[:-1]), mass / area
