"""Diagnostics of an SPH scene or state (code units, G M = the scene's ``gm``).

Every function takes a :class:`~.scenes.Scene` or a :class:`~.integrator.State`; the
orbital ones (energy, eccentricities, the ring variables' ``Omega t``, the continuum
torque) read G M from its scene.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .. import _validation as V
from ..model import _kepler_frequency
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
    "ring_surface_density",
    "FourierAmplitudes",
    "ring_width",
    "binned_surface_density",
    "sph_force",
    "sph_ring_torques",
    "continuum_torque",
    "ring_torques",
    "RingTorques",
    "ring_eccentricity",
    "RingEccentricity",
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
    """Total mass ``sum m_i``.

    Examples
    --------
    >>> from ringtheory import sph
    >>> round(sph.total_mass(sph.ring(20)), 12)
    1.0
    """
    return float(np.sum(_arrays(state_or_scene)[2]))


def linear_momentum(state_or_scene):
    """Total linear momentum ``sum m_i v_i``, shape (2,).

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> p = sph.linear_momentum(sph.ring(20))     # a symmetric ring: none
    >>> bool(np.abs(p).max() < 1e-12)
    True
    """
    _, v, m, _, _ = _arrays(state_or_scene)
    return m @ v


def angular_momentum(state_or_scene):
    """Total angular momentum ``L_z = sum m_i (x_i v_{y,i} - y_i v_{x,i})``.

    Examples
    --------
    >>> from ringtheory import sph
    >>> scene = sph.ring(20, radius=0.9)
    >>> round(sph.angular_momentum(scene), 6)      # M sqrt(G M a) for a circular ring
    0.948683
    >>> state = sph.run(scene, 0.5, progress=False)
    >>> bool(abs(sph.angular_momentum(state) - sph.angular_momentum(scene)) < 1e-12)
    True
    """
    x, v, m, _, _ = _arrays(state_or_scene)
    return float(np.sum(m * (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0])))


def energy(state_or_scene, *, components=False):
    """Kinetic plus central-potential energy ``sum m (v^2/2 - gm/sqrt(r^2 + s^2))``.

    gm is the scene's G M.  No self-gravity and no internal energy (isothermal, no
    pressure by default).  With ``components=True`` returns ``(kinetic, potential)``.

    Examples
    --------
    >>> from ringtheory import sph
    >>> scene = sph.ring(20, radius=0.9)
    >>> round(sph.energy(scene), 6)                # -G M M / (2 a)
    -0.555556
    >>> kinetic, potential = sph.energy(scene, components=True)
    >>> round(kinetic, 6), round(potential, 6)
    (0.555556, -1.111111)
    """
    x, v, m, scene, _ = _arrays(state_or_scene)
    components = C.boolean(components, "components")
    kin = 0.5 * float(np.sum(m * np.sum(v * v, axis=1)))
    pot = -scene.gm * float(np.sum(m / np.sqrt(np.sum(x * x, axis=1) + scene.softening ** 2)))
    return (kin, pot) if components else kin + pot


def eccentricities(state_or_scene):
    """Osculating Kepler eccentricities from (r, v), shape (n,).

    ``e = |(v^2 - gm/r) x - (x . v) v| / gm`` with gm the scene's G M (the softening
    is ignored).

    Examples
    --------
    >>> from ringtheory import sph
    >>> e = sph.eccentricities(sph.ring(20))       # circular orbits
    >>> e.shape, bool(e.max() < 1e-12)
    ((20,), True)
    """
    x, v, _, scene, _ = _arrays(state_or_scene)
    gm = scene.gm
    r = np.hypot(x[:, 0], x[:, 1])
    if np.any(r == 0):
        raise ValueError(f"state_or_scene has a particle at the origin (index "
                         f"{int(np.flatnonzero(r == 0)[0])}): its Kepler eccentricity is undefined")
    v2 = np.sum(v * v, axis=1)
    xv = np.sum(x * v, axis=1)
    e = (v2 - gm / r)[:, None] * x - xv[:, None] * v
    return np.hypot(e[:, 0], e[:, 1]) / gm


def _members(scene, ring):
    ring = V.integer_scalar(ring, "ring", minimum=0)
    if ring >= len(scene.ring_radii):
        raise ValueError(f"ring must be < {len(scene.ring_radii)}, got {ring}")
    return ring, np.flatnonzero(scene.ring_index == ring)


def ring_variables(positions, t, radius, theta, gm=1.0):
    """``q_i = r_i/a - 1`` and ``sigma_i = phi_i - Omega t - Theta_i`` wrapped to (-pi, pi].

    The paper's ring variables (section 2) from raw arrays: ``positions`` (m, 2),
    code time ``t``, ring radius ``a = radius`` (Omega = sqrt(gm) a^{-3/2}, gm = G M,
    default 1) and the unperturbed azimuths ``theta`` (m,).  Returns ``(q, sigma)``,
    each (m,).  Unchecked (the callers check their inputs).

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> from ringtheory.sph.diagnostics import ring_variables
    >>> scene = sph.ring(20, radius=0.9)
    >>> q, sigma = ring_variables(scene.positions, 0.0, 0.9, scene.theta0)
    >>> bool(np.abs(q).max() < 1e-12 and np.abs(sigma).max() < 1e-12)
    True
    """
    r = np.hypot(positions[:, 0], positions[:, 1])
    phi = np.arctan2(positions[:, 1], positions[:, 0])
    sigma = np.angle(np.exp(1j * (phi - _kepler_frequency(radius, gm) * t - theta)))
    return r / radius - 1.0, sigma


def ring_displacements(state_or_scene, ring=0):
    """The paper's ring variables q_i and sigma_i (section 2) of one ring.

    ``r_i = a (1 + q_i)`` and ``phi_i = Theta_i + Omega t + sigma_i`` with a the
    ring's unperturbed radius, Omega = sqrt(gm) a^{-3/2} (the scene's G M) and Theta_i the particle's
    unperturbed azimuth; sigma is wrapped to (-pi, pi].

    Returns
    -------
    theta : (n_ring,) array, q : (n_ring,) array, sigma : (n_ring,) array

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> theta, q, sigma = sph.ring_displacements(sph.ring(20))
    >>> theta.shape, q.shape, sigma.shape
    ((20,), (20,), (20,))
    >>> bool(np.abs(q).max() < 1e-12 and np.abs(sigma).max() < 1e-12)   # unperturbed
    True
    """
    x, _, _, scene, t = _arrays(state_or_scene)
    ring, idx = _members(scene, ring)
    a = float(scene.ring_radii[ring])
    theta = scene.theta0[idx]
    q, sigma = ring_variables(x[idx], t, a, theta, scene.gm)
    return theta, q, sigma


class FourierAmplitudes(NamedTuple):
    """Azimuthal Fourier amplitudes of a ring's displacements.

    ``k`` (m,) wave numbers 0..n//2; ``A``, ``B`` (m,) complex with
    ``q_i = sum_k Re(A_k e^{i k Theta_i})``, ``sigma_i = sum_k Re(B_k e^{i k Theta_i})``
    (eqs. 9-10).

    Examples
    --------
    >>> from ringtheory import sph
    >>> amp = sph.fourier_amplitudes(sph.ring(20, noise=1e-3, seed=1))
    >>> type(amp).__name__, len(amp.k)
    ('FourierAmplitudes', 11)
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

    Examples
    --------
    >>> from ringtheory import sph
    >>> amp = sph.fourier_amplitudes(sph.ring(20, noise=1e-3, seed=1))
    >>> amp.k.tolist()                             # k = 0 ... n/2
    [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
    >>> amp.A.shape, amp.B.shape
    ((11,), (11,))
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

    Examples
    --------
    >>> from ringtheory import sph
    >>> bool(sph.ring_width(sph.ring(20))[0] < 1e-12)   # a ring of equal radii
    True
    >>> len(sph.ring_width(sph.annulus(3, 200)))        # one width per ring
    3
    """
    x, _, _, scene, _ = _arrays(state_or_scene)
    r = np.hypot(x[:, 0], x[:, 1])
    rings = range(len(scene.ring_radii)) if ring is None else [_members(scene, ring)[0]]
    out = []
    for k in rings:
        rk = r[scene.ring_index == k]
        out.append(float(np.sqrt(np.mean((rk - rk.mean()) ** 2))))
    return out[0] if ring is not None else np.array(out)


def ring_surface_density(state_or_scene):
    """Surface density of the rings as thin annuli: ``M_k / (2 pi R_k dR_k)`` at each
    ring's mean radius ``R_k`` (``dR = numpy.gradient(R)``), the profile the claims
    ledger compares with the exact solution (its Lagrangian profile).  Unlike bins of a
    fixed width it does not alias with rings that have spread apart.

    Returns
    -------
    R : (n_rings,) array, Sigma : (n_rings,) array

    Examples
    --------
    >>> from ringtheory import sph
    >>> R, sigma = sph.ring_surface_density(sph.annulus(3, 200))
    >>> [round(float(r), 4) for r in R]
    [0.8167, 0.85, 0.8833]
    """
    x, _, m, scene, _ = _arrays(state_or_scene)
    idx = np.asarray(scene.ring_index)
    if len(scene.ring_radii) < 2:
        raise ValueError("state_or_scene must hold at least two rings")
    r = np.hypot(x[:, 0], x[:, 1])
    counts = np.bincount(idx)
    R = np.bincount(idx, weights=r) / counts
    return R, np.bincount(idx, weights=m) / (2.0 * math.pi * R * np.gradient(R))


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

    Examples
    --------
    >>> from ringtheory import sph
    >>> centres, sigma = sph.binned_surface_density(sph.annulus(3, 200))
    >>> [round(float(r), 4) for r in centres]            # the annulus's ring cells
    [0.8167, 0.85, 0.8833]
    >>> sigma.shape
    (3,)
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


# ---------------------------------------------------------------------------
# torque and eccentricity of the annulus's rings
# ---------------------------------------------------------------------------
def sph_force(state_or_scene):
    """The SPH acceleration alone (no central gravity) at the state's own (x, v), shape (n, 2).

    Fixed smoothing: :func:`~.forces.sph_accelerations` with ``gravity=False`` on a
    fresh pair list.  Adaptive smoothing: the integrator's own evaluation (h_i solved
    at these positions) minus the central gravity.  A run's kept acceleration is not
    used: it belongs to the predicted velocity of the last step, not to ``v``.

    Examples
    --------
    >>> from ringtheory import sph
    >>> from ringtheory.sph.diagnostics import sph_force
    >>> sph_force(sph.ring(20)).shape
    (20, 2)
    """
    from ._sph_force import sph_only_acceleration

    x, v, m, scene, t = _arrays(state_or_scene)
    return sph_only_acceleration(x, v, m, scene, t, getattr(state_or_scene, "h_values", None))


def sph_ring_torques(state_or_scene):
    """SPH torque per unit mass of each ring: the ring mean of ``r a_phi = x a_y - y a_x``.

    ``a`` is :func:`sph_force` (the SPH force alone; the central gravity exerts no
    torque).  Within a ring the masses are equal, so this is the ring's torque over its
    mass, ``dL_k/dt / M_k``.

    Returns
    -------
    (n_rings,) array

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> from ringtheory.sph.diagnostics import sph_ring_torques
    >>> torque = sph_ring_torques(sph.annulus(3, 200))
    >>> np.sign(torque).tolist()                 # inner ring loses, outer ring gains
    [-1.0, -1.0, 1.0]
    """
    from ._sph_force import ring_mean_torque

    x, _, _, scene, _ = _arrays(state_or_scene)
    return ring_mean_torque(x, sph_force(state_or_scene), scene.ring_index)


def continuum_torque(r, t, *, nu, r0, l, r1, r2, step=None, gm=1.0):
    """Torque per unit mass of the viscous Keplerian disc at radius r and time t.

    .. math:: T(r, t) = \\frac{1}{\\Sigma r}\\partial_r\\left(\\nu\\Sigma r^3
              \\partial_r\\Omega\\right) = -\\frac{3\\sqrt{GM}\\,\\nu}{2\\Sigma r}
              \\partial_r(\\Sigma r^{1/2}),

    (``r a_phi``, G M = ``gm``, default 1, constant nu; Sigma does not depend on G M,
    so T scales as ``sqrt(gm)``) with Sigma the exact solution
    :func:`ringtheory.spreading.surface_density` of the truncated Gaussian (1) at time
    ``t`` (at t = 0 the Gaussian itself; the window edges are not differentiated:
    give radii inside it).  The derivative is a central difference of step ``step``
    (default ``1e-4 l``: truncation ~(step/l)^2 ~ 1e-8, and the solution's 1e-12
    relative accuracy costs ~1e-12 l/step ~ 1e-8).  At t = 0 it equals
    ``r Omega v_r / 2`` with Pringle's v_r (:func:`ringtheory.spreading.initial_radial_velocity`).

    Returns
    -------
    ndarray, shape of ``r``

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.sph.diagnostics import continuum_torque
    >>> r = np.array([0.82, 0.88])
    >>> t = continuum_torque(r, 0.0, nu=0.00025, r0=0.85, l=0.025, r1=0.8, r2=0.9)
    >>> np.sign(t).tolist()
    [-1.0, 1.0]
    >>> t4 = continuum_torque(r, 0.0, nu=0.00025, r0=0.85, l=0.025, r1=0.8, r2=0.9, gm=4.0)
    >>> bool(np.allclose(t4, 2 * t))                 # T scales as sqrt(G M)
    True
    """
    from ringtheory.spreading import surface_density

    r = V.as_positive(r, "r")
    t = V.nonnegative_scalar(t, "t")
    nu = V.positive_scalar(nu, "nu")
    l = V.positive_scalar(l, "l")
    gm = V.positive_scalar(gm, "gm")
    d = 1e-4 * l if step is None else V.positive_scalar(step, "step")
    kw = dict(nu=nu, r0=r0, l=l, r1=r1, r2=r2)
    S = surface_density(r, t, **kw)
    if not np.all(S > 0):
        k = int(np.argmin(S))
        raise ValueError(f"r={float(np.ravel(r)[k])!r}: the surface density there is "
                         f"{float(np.ravel(S)[k]):.3g} at t={t!r}, so the torque per unit mass "
                         f"is undefined")
    hi, lo = r + d, r - d
    g = (surface_density(hi, t, **kw) * np.sqrt(hi) - surface_density(lo, t, **kw) * np.sqrt(lo))
    return -1.5 * math.sqrt(gm) * nu * (g / (2.0 * d)) / (S * r)


class RingTorques(NamedTuple):
    """Per-ring SPH torque against the continuum torque (:func:`ring_torques`).

    ``radius`` (n_rings,) mean ring radii R_k; ``sph`` and ``continuum`` (n_rings,)
    torques per unit mass; ``ratio`` = sph / continuum; ``gap_over_h`` (n_rings - 1,)
    ``(R_{k+1} - R_k) / h``; ``interior_slope`` the least-squares slope of the ring
    torques ``M_k sph_k`` on ``M_k continuum_k`` over the interior rings 1..n-2 (the
    fraction of the continuum angular-momentum flux that the SPH carries; robust where a
    ring's continuum torque passes through zero, and the edge rings, whose neighbours lie
    on one side only, are left out); ``time``.

    Examples
    --------
    >>> from ringtheory import sph
    >>> from ringtheory.sph.diagnostics import ring_torques
    >>> torques = ring_torques(sph.annulus(3, 200))
    >>> type(torques).__name__, torques.radius.shape, torques.gap_over_h.shape
    ('RingTorques', (3,), (2,))
    """

    radius: np.ndarray
    sph: np.ndarray
    continuum: np.ndarray
    ratio: np.ndarray
    gap_over_h: np.ndarray
    interior_slope: float
    time: float


def ring_torques(state_or_scene):
    """SPH torque per unit mass of each annulus ring against the continuum torque.

    SPH: :func:`sph_ring_torques` (SPH force alone, gravity excluded).  Continuum:
    :func:`continuum_torque` at the ring's current mean radius R_k, with Sigma from the
    *exact* solution (``ringtheory.spreading``) at the state's time, for the scene's
    nu, r0, l, r1, r2 and gm (not from the SPH ring profile: the question is whether the SPH
    force reproduces the viscous torque of the flow it should follow).

    Parameters
    ----------
    state_or_scene : Scene or State of an annulus (``params`` with nu, r0, l, r1, r2)

    Returns
    -------
    RingTorques

    Examples
    --------
    >>> from ringtheory import sph
    >>> from ringtheory.sph.diagnostics import ring_torques
    >>> torques = ring_torques(sph.annulus(3, 200))
    >>> [round(float(x), 2) for x in torques.ratio]   # SPH / continuum, per ring
    [0.47, 0.46, 0.47]
    >>> torques.time
    0.0
    """
    x, _, _, scene, t = _arrays(state_or_scene)
    p = scene.params
    missing = [k for k in ("nu", "r0", "l", "r1", "r2") if k not in p]
    if missing:
        raise ValueError(f"state_or_scene must be an annulus (its params lack {missing}): the "
                         f"continuum torque needs the annulus's nu and profile")
    idx = np.asarray(scene.ring_index)
    R = np.bincount(idx, weights=np.hypot(x[:, 0], x[:, 1])) / np.bincount(idx)
    M = np.bincount(idx, weights=np.asarray(scene.masses))
    sph = sph_ring_torques(state_or_scene)
    cont = continuum_torque(R, t, nu=p["nu"], r0=p["r0"], l=p["l"], r1=p["r1"], r2=p["r2"],
                            gm=scene.gm)
    inner = slice(1, len(R) - 1)
    ts, tc = (M * sph)[inner], (M * cont)[inner]
    den = float(np.dot(tc, tc))
    slope = float(np.dot(ts, tc) / den) if len(R) > 2 and den > 0 else math.nan
    return RingTorques(R, sph, cont, sph / cont, np.diff(R) / scene.h, slope, t)


class RingEccentricity(NamedTuple):
    """Eccentricity of one ring's particles (:func:`ring_eccentricity`).

    The particles' eccentricity vectors are fitted (least squares) as
    ``e_i = E + B e^{i phi_i}`` (complex notation, phi_i the particle's azimuth).
    ``vector`` (2,) is E, the coherent m = 1 part (an elliptical ring of fixed
    orientation; for evenly spread azimuths the ring mean of the vectors);
    ``magnitude`` its length; ``periastron_phase``, ``apastron_phase`` (radians,
    (-pi, pi]) its directions; ``breathing`` = |B|, the m = 0 part (every particle on an
    ellipse at the same epicyclic phase, as a uniform v_r makes it);
    ``rms`` the rms of the particles' own eccentricities; ``incoherent`` the rms of what
    neither part explains; ``gap`` (n_ring,) ring ``ring + 1``'s mean radius minus each
    particle's current radius, in units of h (None for the outermost ring; read beside
    ``cos_anomaly`` it says how near the neighbour a particle is at its apastron: the
    osculating apastron ``a(1 + e)`` itself is not a place the particle reaches when the
    viscous torque sustains a drift, which the osculating orbit counts as eccentricity);
    ``gap_at_apastron_phase``,
    ``gap_at_periastron_phase``: the m <= 1 Fourier fits of the two rings' radii
    ``r(phi)`` differenced at the coherent apastron and periastron phases, in h;
    ``drag`` (n_ring,) |a_sph| of each particle, ``cos_anomaly`` (n_ring,) cosine of
    its true anomaly (-1 at apastron), ``dedt`` (n_ring,) de/dt of each particle from the
    SPH force alone.

    Examples
    --------
    >>> from ringtheory import sph
    >>> from ringtheory.sph.diagnostics import ring_eccentricity
    >>> ecc = ring_eccentricity(sph.annulus(3, 200), ring=0)
    >>> type(ecc).__name__, ecc.vector.shape, ecc.gap.shape[0] > 0
    ('RingEccentricity', (2,), True)
    """

    vector: np.ndarray
    magnitude: float
    periastron_phase: float
    apastron_phase: float
    breathing: float
    rms: float
    incoherent: float
    gap: np.ndarray
    gap_at_apastron_phase: float
    gap_at_periastron_phase: float
    drag: np.ndarray
    cos_anomaly: np.ndarray
    dedt: np.ndarray


def ring_eccentricity(state_or_scene, ring=0):
    """Osculating Kepler eccentricities of one ring's particles and the gap to the next ring.

    Per particle (G M = the scene's gm, softening ignored):
    ``e = ((v^2 - gm/r) x - (x . v) v) / gm``, ``a = 1/(2/r - v^2/gm)``, true anomaly from
    ``cos f = e . x / (|e| r)``, and from the SPH acceleration ``a_s`` alone
    (:func:`sph_force`) ``de/dt = (2 (v . a_s) x - (x . a_s) v - (x . v) a_s) / gm``
    projected on ``e / |e|``.
    See :class:`RingEccentricity` for the fields.

    Parameters
    ----------
    state_or_scene : Scene or State
    ring : int
        Ring number (0: the innermost).

    Examples
    --------
    >>> from ringtheory import sph
    >>> from ringtheory.sph.diagnostics import ring_eccentricity
    >>> ecc = ring_eccentricity(sph.ring(20))      # a circular ring
    >>> bool(ecc.magnitude < 1e-12), ecc.gap is None
    (True, True)
    """
    x, v, _, scene, _ = _arrays(state_or_scene)
    ring, idx = _members(scene, ring)
    xr, vr_ = x[idx], v[idx]
    r = np.hypot(xr[:, 0], xr[:, 1])
    if np.any(r == 0):
        raise ValueError("state_or_scene has a particle of the ring at the origin: its Kepler "
                         "orbit is undefined")
    gm = scene.gm
    v2 = np.sum(vr_ * vr_, axis=1)
    xv = np.sum(xr * vr_, axis=1)
    evec = ((v2 - gm / r)[:, None] * xr - xv[:, None] * vr_) / gm
    e = np.hypot(evec[:, 0], evec[:, 1])
    phi = np.arctan2(xr[:, 1], xr[:, 0])
    ez = (evec[:, 0] + 1j * evec[:, 1])
    # e_i = E + B e^{i phi_i} by least squares: E the fixed ellipse (m = 1), B the
    # breathing (m = 0: the same vector in every particle's own frame); jointly, because
    # the particles' azimuths need not be evenly spread
    basis = np.stack((np.ones_like(phi), np.exp(1j * phi)), axis=1)
    (Ez, b), *_ = np.linalg.lstsq(basis, ez, rcond=None)
    mean = np.array([Ez.real, Ez.imag])
    mag = float(abs(Ez))
    peri = float(np.angle(Ez))
    apo = float(np.angle(-Ez))
    rest = ez - basis @ np.array([Ez, b])
    with np.errstate(divide="ignore", invalid="ignore"):
        cosf = np.where(e > 0, np.sum(evec * xr, axis=1) / (e * r), 1.0)
    acc = sph_force(state_or_scene)[idx]
    va = np.sum(vr_ * acc, axis=1)
    xa = np.sum(xr * acc, axis=1)
    dvec = (2.0 * va[:, None] * xr - xa[:, None] * vr_ - xv[:, None] * acc) / gm
    with np.errstate(divide="ignore", invalid="ignore"):
        dedt = np.where(e > 0, np.sum(dvec * evec, axis=1) / e, 0.0)
    gap = gap_pa = gap_pp = None
    if ring + 1 < len(scene.ring_radii):
        nxt = np.flatnonzero(scene.ring_index == ring + 1)
        x1 = x[nxt]
        r1 = np.hypot(x1[:, 0], x1[:, 1])
        h = scene.h
        gap = (r1.mean() - r) / h

        def fit(rr, ph):                              # r(phi) to m <= 1
            return rr.mean(), 2.0 * np.mean(rr * np.exp(-1j * ph))

        c0, z0 = fit(r, phi)
        c1, z1 = fit(r1, np.arctan2(x1[:, 1], x1[:, 0]))

        def gap_at(p):
            w = np.exp(1j * p)
            return float(((c1 + (z1 * w).real) - (c0 + (z0 * w).real)) / h)

        gap_pa, gap_pp = gap_at(apo), gap_at(peri)
    return RingEccentricity(mean, mag, peri, apo, float(abs(b)), float(np.sqrt(np.mean(e * e))),
                            float(np.sqrt(np.mean(np.abs(rest) ** 2))), gap, gap_pa,
                            gap_pp, np.hypot(acc[:, 0], acc[:, 1]), cosf, dedt)
