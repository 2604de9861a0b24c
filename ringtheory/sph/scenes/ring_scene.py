"""A single ring of equally spaced equal-mass particles (sections 2-3).

The paper's ring: ``n`` particles (about 200) on a circle of radius a = 0.9 on
Keplerian orbits, alpha = 0.07, c = 0.05 (:data:`ringtheory.paper_setup.RING`).  It
may carry random displacements (``noise``) or a seeded linear eigenmode of wave
number k (``mode``, :func:`ringtheory.spectrum.eigenmode`) in the paper's ring
variables ``r = a(1+q)``, ``phi = Theta + sigma`` (section 2).  The smoothing length
h is not stated in the paper; the default is the particle spacing ``2 pi a / n``
(epsilon = 0.564; the paper's epsilon ~ 4/9 corresponds to h ~ 0.79 spacing).
Run alone: ``ringtheory simulate ring --orbits 6 --noise 1e-4 --seed 1``.
"""
from __future__ import annotations

import math

import numpy as np

from ... import _validation as V
from ...paper_setup import RING
from .. import _checks as C
from ..kernel import KERNEL_SUPPORT, _ring_epsilon
from ..smoothing import check_smoothing
from ._setup import _check_placed, _common, _default_h, _eta2, _place, _ring_particles
from .base import Scene
from .registry import PHYSICS_OPTIONS, Option, SceneEntry

__all__ = ["ring", "SCENE"]


def _ring_perturbation(n, radius, h, alpha, c, eta2, theta, noise, seed, mode, amplitude,
                       mode_model="full", gm=1.0, em=None):
    """Ring variables (q, sigma, dq, dsigma) of the noise and the seeded mode, and the
    mode's record; ``em`` is the eigenmode when the caller holds it (else computed)."""
    q = np.zeros(n)
    sigma = np.zeros(n)
    dq = np.zeros(n)
    dsigma = np.zeros(n)
    if noise:
        rng = np.random.default_rng(seed)
        with np.errstate(over="ignore"):       # an overflow is reported by ring()
            q += noise * rng.standard_normal(n)
            sigma += noise * rng.standard_normal(n)
    info = {}
    if mode is not None:
        if em is None:
            from ringtheory.spectrum import eigenmode

            # (ring units: c sqrt(a/gm); omega and (A, B) are d/dtau, tau = Omega t)
            em = eigenmode(n, radius, h, alpha, c, mode, eta2=eta2, model=mode_model, gm=gm)
        phase = np.exp(1j * mode * theta)
        iw = 1j * complex(em.omega)
        q += amplitude * np.real(em.A * phase)
        sigma += amplitude * np.real(em.B * phase)
        dq += amplitude * np.real(iw * em.A * phase)
        dsigma += amplitude * np.real(iw * em.B * phase)
        info = {"mode_omega": [complex(em.omega).real, complex(em.omega).imag],
                "mode_growth_rate": float(em.growth_rate)}
    return q, sigma, dq, dsigma, info


def ring(n=RING.n, radius=RING.radius, *, h=None, alpha=RING.alpha, c=RING.c, eta2=None,
         noise=0.0, seed=None, mode=None, amplitude=1e-6, mode_model="full", mass=None, beta=0.0,
         switch=False, pressure=False, softening=0.0, support=KERNEL_SUPPORT, smoothing="fixed",
         gm=1.0, eigenmode=None, kernel="cut"):
    """A single ring of ``n`` equally spaced equal-mass particles (sections 2-3).

    Parameters
    ----------
    n : int >= 2
        Number of particles (paper: about 200).
    radius : float
        Ring radius a (paper: 0.9, period ``2 pi a^1.5 / sqrt(gm) = 5.36`` at gm = 1).
    h : float, optional
        Smoothing length; default the particle spacing ``2 pi a / n``.
    alpha, c : float
        Viscosity coefficient and sound speed (paper: 0.07 and 0.05).
    eta2 : float, optional
        eta^2 in code units; default ``0.01 h^2``.
    noise : float
        Relative amplitude of random displacements: ``q_i`` and ``sigma_i``
        (radial displacement / a and azimuthal shift in radians) drawn from
        ``noise * N(0, 1)``; velocities keep ``dq = dsigma = 0``.
    seed : int or None
        Seed of the local ``numpy.random.default_rng`` for ``noise``.
    mode : int, optional
        Seed the linear eigenmode of wave number k = ``mode`` from
        :func:`ringtheory.spectrum.eigenmode` (model "full"):
        ``q_i = amplitude Re(A e^{i k Theta_i})``, ``sigma_i = amplitude Re(B e^{i k Theta_i})``
        and the matching velocities ``d/dtau = i omega``; 1 <= mode <= n - 1.
        The mode is the one of ``gm``: omega and (A, B) of the ring-unit sound speed
        ``c sqrt(radius / gm)``, and ``d/dt = sqrt(gm) radius^-1.5 d/dtau``.
        The mode's omega and growth rate (per code time) are recorded in ``params``.
    amplitude : float
        Amplitude of the seeded eigenmode (``max(|A|, |B|) = 1`` in the mode).
    mode_model : {"full", "paper"}
        Linear model of the seeded eigenmode (``ringtheory.spectrum.eigenmode``).
    eigenmode : ringtheory.spectrum.Eigenmode, optional
        The eigenmode to seed, when the caller already holds it (as
        :func:`ringtheory.growth_measurement.measure_growth` does): it must be the
        result of ``eigenmode(n, radius, h, alpha, c, mode, eta2=eta2,
        model=mode_model, gm=gm)`` for this ring's arguments, and the scene is then
        bit for bit the one built without it (``tests/test_sph_scenes.py``).  Its k,
        n, radius, model and gm are checked against the ring's (``mode`` defaults
        to its k); h, alpha, c and eta2, which it does not record, are the caller's
        word.
    mass : float, optional
        Particle mass; default ``1/n`` (no self-gravity, so only the ratios
        ``m/rho`` matter).
    beta, switch, pressure, softening, support, smoothing, kernel
        See :class:`Scene` (``smoothing="adaptive"``: h_i from the number
        density, calibrated so that this uniform ring keeps h_i = h).
    gm : float > 0
        G M of the central mass (default 1): circular speed ``sqrt(gm / a)``.  The
        viscosity ``nu = alpha h c / 8`` does not depend on it; the ring-unit sound
        speed ``c sqrt(a/gm)`` does.

    Returns
    -------
    Scene
        ``params`` holds radius, n, noise, seed, mode, amplitude, epsilon, gm.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> scene = sph.ring(20, radius=0.9)
    >>> bool(np.allclose(np.hypot(*scene.positions.T), 0.9))
    True
    >>> round(float(scene.masses.sum()), 12)
    1.0
    """
    check_smoothing(smoothing)
    gm = V.positive_scalar(gm, "gm")
    n = V.ring_particles(n, meaning="particles")
    radius = C.orbit_radius(radius, "radius", gm)
    h = _default_h(h, 2.0 * math.pi * radius / n, "the default 2 pi radius / n")
    eta2 = _eta2(eta2, h)
    noise = V.nonnegative_scalar(noise, "noise")
    amplitude = V.finite_scalar(amplitude, "amplitude")
    switch, pressure = C.boolean(switch, "switch"), C.boolean(pressure, "pressure")
    if mode_model not in ("full", "paper"):
        raise ValueError(f"mode_model must be 'full' or 'paper', got {mode_model!r}")
    if seed is not None:
        seed = V.integer_scalar(seed, "seed", minimum=0)
    if eigenmode is not None:
        mode = _check_eigenmode(eigenmode, mode, n, radius, mode_model, gm)
    if mode is not None:
        mode = V.integer_scalar(mode, "mode", minimum=1)
        if mode > n - 1:
            raise ValueError(f"mode must be <= n - 1 = {n - 1}, got {mode}")
    mass = 1.0 / n if mass is None else V.positive_scalar(mass, "mass")
    com = _common(alpha, c, beta, softening, support, kernel)
    theta = _ring_particles(n, radius)
    q, sigma, dq, dsigma, info = _ring_perturbation(n, radius, h, com["alpha"], com["c"], eta2,
                                                    theta, noise, seed, mode, amplitude,
                                                    mode_model, gm, eigenmode)
    with np.errstate(over="ignore", invalid="ignore"):      # checked just below
        pos, vel = _place(radius, theta, q, sigma, dq, dsigma, gm)
    _check_placed(pos, vel, f"noise={noise!r} and amplitude={amplitude!r}")
    d = 2.0 * radius * np.sin(math.pi * np.arange(1, n) / n)
    epsilon = _ring_epsilon(d, h, com["support"])
    params = dict(radius=radius, n=n, noise=noise, seed=seed, mode=mode, amplitude=amplitude,
                  mode_model=mode_model if mode is not None else None, epsilon=float(epsilon),
                  gm=gm, **info)
    return Scene("ring", pos, vel, np.full(n, mass), h=h, eta2=eta2, switch=switch,
                 smoothing=smoothing, gm=gm,
                 pressure=pressure, ring_index=np.zeros(n, int), theta0=theta,
                 ring_radii=[radius], params=params, **com)


def _check_eigenmode(em, mode, n, radius, mode_model, gm):
    """The mode number of a caller's eigenmode ``em``, after checking it is this ring's."""
    from ringtheory.spectrum import Eigenmode

    if not isinstance(em, Eigenmode):
        raise ValueError(f"eigenmode must be a ringtheory.spectrum.Eigenmode, got "
                         f"{type(em).__name__}")
    if mode is None:
        mode = em.k
    for what, theirs, ours in (("k", em.k, mode), ("n", em.n, n), ("radius", em.radius, radius),
                               ("model", em.model, mode_model), ("gm", em.gm, gm)):
        if theirs != ours:
            name = {"k": "mode", "model": "mode_model"}.get(what, what)
            raise ValueError(f"eigenmode is not this ring's: its {what} is {theirs!r}, the ring's "
                             f"{name} is {ours!r}")
    return mode


#: the registry entry of the ring (:data:`ringtheory.sph.scenes.REGISTRY`)
SCENE = SceneEntry(
    "ring", ring, "a single ring of n particles (sections 2-3): noise or a seeded eigenmode",
    options=(Option("n", int, "particles per ring"),
             Option("radius", float, "ring radius"),
             Option("c", float, "sound speed"),
             Option("noise", float, "relative random displacement"),
             Option("seed", int, "seed of the noise"),
             Option("mode", int, "seed linear eigenmode k"),
             Option("amplitude", float, "eigenmode amplitude"),
             *PHYSICS_OPTIONS))
