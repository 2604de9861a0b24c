"""The spreading Gaussian annulus of section 1 (figure 1).

21 rings, 22,420 particles between r1 = 0.8 and r2 = 0.9, masses following the
surface density of eq. (1), Keplerian orbits plus a radial velocity per ring
(:data:`ringtheory.paper_setup.ANNULUS`); the SPH parameters the paper leaves open are
chosen in :func:`annulus`.  For 7 rings (2,491 particles) the width already follows
Lynden-Bell & Pringle to 3 % over 0.2 orbits; at t = 2.5 the Kolmogorov distance to LBP
falls 0.175 -> 0.121 -> 0.105 for 7 -> 14 -> 21 rings (tests/test_sph_resolution.py).
Run alone: ``ringtheory simulate annulus --n-rings 7 --n-particles 2500 --orbits 1``.
"""
from __future__ import annotations

import math

import numpy as np

from ... import _validation as V
from ...model import ANNULUS_H_OVER_DR
from ...paper_setup import ANNULUS
from ...viscous_stress import viscosity_factor
from .. import _checks as C
from ..smoothing import check_smoothing
from ._setup import _check_placed, _default_h, _eta2, _place, _ring_particles
from .base import Scene
from .registry import PHYSICS_OPTIONS, Option, SceneEntry

__all__ = ["annulus", "ANNULUS_SUPPORT", "RADIAL_VELOCITIES", "SCENE"]


#: Kernel cut of the annulus, in units of h: the cheapest cut whose particle radii stay
#: below the time-step error against the 4h cut (``benchmarks/bench_sph.py``); the
#: inner-edge break-up depends on the cut at any value, which ``breakup_kernel_cut``
#: measures.  Figures: docs/design/performance.rst.
ANNULUS_SUPPORT = 3.5


def annulus(n_rings=ANNULUS.n_rings, n_particles=ANNULUS.n_particles, *, r1=ANNULUS.r1,
            r2=ANNULUS.r2, r0=ANNULUS.r0, l=ANNULUS.l, nu=ANNULUS.nu,
            alpha=1.0, h=None, eta2=None, radial_velocity="pringle", stagger=True, beta=0.0,
            switch=False, pressure=False, softening=0.0, support=ANNULUS_SUPPORT,
            smoothing="fixed", gm=1.0, kernel="cut"):
    """The spreading Gaussian annulus of section 1 (figure 1).

    ``n_rings`` concentric rings at the midpoints ``r_k = r1 + (k + 1/2) dr``
    of equal-width cells ``dr = (r2 - r1)/n_rings``; ring k holds
    ``N_k ~ n_particles r_k / sum r`` particles (largest-remainder rounding to
    the exact total), which gives a uniform number density (azimuthal spacing
    ``2 pi sum(r)/n_particles``, about dr).  Each particle of ring k has mass
    ``m_k = Sigma0(r_k) 2 pi r_k dr / N_k`` so that Sigma binned on the cells
    equals eq. (1) (peak 1) at t = 0, the normalisation of
    :mod:`ringtheory.spreading`.  Velocities are Keplerian plus a radial
    velocity per ring, by default Pringle's v_r
    (:func:`ringtheory.spreading.initial_radial_velocity`; see ``radial_velocity``).
    The surface density of eq. (1) and Pringle's v_r do not depend on G M (the
    diffusion equation of Sigma holds nu alone); the orbits do, and with them the
    Reynolds number ``Re = r1^2 Omega(r1) / nu = sqrt(gm r1) / nu`` (paper's case,
    gm = 1: Re = 3578).

    The choice of SPH parameters (not stated in the paper): ``h = 1.5 dr``,
    ``alpha = 1`` and then ``c = 8 nu / (alpha h f)`` so that the continuum
    viscosity of the SPH operator, ``(alpha h c / 8) f``, is the asked nu: f =
    :func:`ringtheory.viscous_stress.viscosity_factor` of ``eta^2/h^2`` and the
    kernel cut (0.99035 at 0.01 and 3.5 h; the paper's ``nu = alpha h c / 8``
    ignores eta).  Paper case: h = 0.00714, c = 0.2827 (0.2800 without f).
    Only the product ``alpha c h`` enters the force when there is no pressure.
    Why 1.5 dr: the discrete SPH shear viscosity equals ``alpha h c / 8`` only
    when the particle spacing is << h and h << l.  Measured on this annulus
    at t = 0 (azimuthal viscous force per ring against the continuum
    ``(1/(Sigma r^2)) d/dr(nu Sigma r^3 dOmega/dr)``, tests/test_sph_scenes.py):
    h = dr gives 0.88-0.91 of it (spacing-limited, the same at 42 rings),
    h = 1.5 dr gives 0.99-1.07, h = 2 dr 1.01-1.15 (smoothing over h/l).
    1.5 dr is also the cheapest per orbit (the viscous step limit scales as
    h^2 / nu).

    Parameters
    ----------
    n_rings : int >= 1
    n_particles : int >= n_rings
        Paper: 21 rings, 22,420 particles.
    r1, r2, r0, l : float
        Annulus edges, Gaussian centre and width of eq. (1).
    nu : float > 0
        Kinematic viscosity (paper 2.5e-4).
    alpha : float > 0
    h : float, optional
        Default ``1.5 dr``.
    eta2 : float, optional
        Default ``0.01 h^2``.
    radial_velocity : {"pringle", "zero", "torque"}
        The initial radial velocity of each ring.  ``"pringle"`` (default, as in
        the paper): Pringle's continuum v_r of the Gaussian at the ring radius.
        ``"zero"``: circular Keplerian orbits.  ``"torque"``: the v_r that the
        SPH's own torque at t = 0 sustains.  A ring of Keplerian particles
        (specific angular momentum ``j = (gm r)^(1/2)``) under the torque per unit
        mass ``T_k = <r a_phi>_k`` drifts at ``v_r = T_k / (dj/dr) =
        2 (R_k / gm)^(1/2) T_k`` (``= 2 a_phi / Omega``); T_k is the ring mean of the
        SPH force alone (:func:`~.diagnostics.sph_ring_torques`) on the Keplerian
        scene (v_r = 0).  With the continuum torque in place of T_k this is
        Pringle's v_r (tests/test_sph_scenes.py).  The v_r it adds changes the
        torque itself by < 1e-6 of it (measured at 7 and 21 rings, h = dr and
        1.5 dr: 1e-14 to 2e-7), so no iteration is made.  True and False are read as ``"pringle"`` and
        ``"zero"`` (the former boolean form).  ``params["v_r"]`` records the
        value of each ring.
    stagger : bool
        Rotate every other ring by half its azimuthal spacing.
    beta, switch, pressure, softening
        See :class:`Scene`.
    support : float
        Kernel cut in units of h; default :data:`ANNULUS_SUPPORT` = 3.5 (the
        rings keep ``KERNEL_SUPPORT`` = 4 for their growth rates at 1e-3).
    smoothing : {"fixed", "adaptive"}
        See :class:`Scene`.  Adaptive: eta_h is calibrated so that the middle
        ring keeps h_i = h at t = 0 (interior rings within 0.5 % of h; the
        edge rings get about 1.24 h at h = 1.5 dr, 1.16 h at h = dr, from
        their missing outer neighbours).
    gm : float > 0
        G M of the central mass (default 1): Keplerian speeds ``sqrt(gm / r)``.
    kernel : {"cut", "shifted"}
        The summation density's kernel, cut sharply or shifted to zero at the cut
        (:class:`Scene`, :mod:`ringtheory.sph.kernel`).

    Returns
    -------
    Scene
        ``params`` holds r1, r2, r0, l, nu, dr, n_per_ring, the ring radii and gm.

    Examples
    --------
    >>> from ringtheory import sph
    >>> scene = sph.annulus(3, 200)
    >>> scene.positions.shape, scene.support
    ((200, 2), 3.5)
    >>> [round(float(r), 4) for r in scene.ring_radii]
    [0.8167, 0.85, 0.8833]
    """
    from ringtheory.spreading import initial_radial_velocity, initial_surface_density

    check_smoothing(smoothing)
    gm = V.positive_scalar(gm, "gm")
    n_rings = V.integer_scalar(n_rings, "n_rings", minimum=1)
    n_particles = V.integer_scalar(n_particles, "n_particles", minimum=n_rings)
    r1 = C.orbit_radius(r1, "r1", gm)
    r2 = C.orbit_radius(r2, "r2", gm)
    if not r1 < r2:
        raise ValueError(f"r1 must be < r2, got r1={r1}, r2={r2}")
    r0 = V.finite_scalar(r0, "r0")
    l = V.positive_scalar(l, "l")
    nu = V.positive_scalar(nu, "nu")
    alpha = V.positive_scalar(alpha, "alpha")
    radial_velocity = _radial_velocity_option(radial_velocity)
    stagger = C.boolean(stagger, "stagger")
    switch, pressure = C.boolean(switch, "switch"), C.boolean(pressure, "pressure")
    dr = (r2 - r1) / n_rings
    h = _default_h(h, ANNULUS_H_OVER_DR * dr,
                   f"the default {ANNULUS_H_OVER_DR:g} (r2 - r1) / n_rings")
    eta2 = _eta2(eta2, h)
    support = V.positive_scalar(support, "support")
    # the SPH operator's nu is (alpha h c / 8) f(eta^2/h^2) with the cut kernel's moments
    # (ringtheory.viscous_stress): c is the sound speed that gives the asked nu
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        e = eta2 / (h * h)
        factor = float(viscosity_factor(e, support)) if math.isfinite(e) else math.nan
        c = 8.0 * nu / (alpha * h * factor)
    if not math.isfinite(c) or c <= 0:
        raise ValueError(f"nu={nu!r}, alpha={alpha!r} and h={h!r} give a non-finite sound speed "
                         f"c = 8 nu / (alpha h f)")
    radii = r1 + (np.arange(n_rings) + 0.5) * dr
    share = n_particles * radii / radii.sum()
    counts = np.floor(share).astype(int)
    short = n_particles - counts.sum()
    counts[np.argsort(-(share - counts), kind="stable")[:short]] += 1
    if counts.min() < 2:
        raise ValueError(f"n_particles={n_particles} too small for {n_rings} rings")
    with np.errstate(over="ignore", under="ignore"):        # an underflow is reported below
        sigma0 = initial_surface_density(radii, r0=r0, l=l, r1=r1, r2=r2)
    # the particle masses follow Sigma0: a ring where eq. (1) underflows would get mass 0
    cell_mass = sigma0 * 2.0 * math.pi * radii * dr / counts
    if not np.all(cell_mass > 0):
        k = int(np.argmin(cell_mass))
        raise ValueError(f"r0={r0!r} and l={l!r} put the ring at r = {radii[k]:.6g} "
                         f"{abs(radii[k] - r0) / l:.3g} widths l from r0, where the surface "
                         f"density of eq. (1) underflows to {sigma0[k]:.3g}: its particles would "
                         f"have no mass (keep r0 within about 25 l of [r1, r2])")
    with np.errstate(over="ignore", invalid="ignore"):      # checked just below
        vr = (initial_radial_velocity(radii, nu=nu, r0=r0, l=l)
              if radial_velocity == "pringle" else np.zeros(n_rings))
    if not np.all(np.isfinite(vr)):
        raise ValueError(f"nu={nu!r}, r0={r0!r} and l={l!r} give a non-finite initial radial "
                         f"velocity (Pringle's v_r overflows)")
    pos, vel, mass, index, theta0 = [], [], [], [], []
    for k, (a, nk) in enumerate(zip(radii, counts)):
        offset = math.pi / nk if (stagger and k % 2) else 0.0
        theta = _ring_particles(nk, a, offset)
        p, v = _place(a, theta, np.zeros(nk), np.zeros(nk), np.zeros(nk), np.zeros(nk), gm)
        cth, sth = np.cos(theta), np.sin(theta)
        v = v + vr[k] * np.stack((cth, sth), axis=1)
        pos.append(p)
        vel.append(v)
        mass.append(np.full(nk, sigma0[k] * 2.0 * math.pi * a * dr / nk))
        _check_placed(p, v, f"r1={r1!r}, r2={r2!r}, nu={nu!r}")
        index.append(np.full(nk, k))
        theta0.append(theta)
    params = dict(n_rings=n_rings, n_particles=n_particles, r1=r1, r2=r2, r0=r0, l=l, nu=nu,
                  dr=dr, n_per_ring=[int(x) for x in counts], radial_velocity=radial_velocity,
                  stagger=bool(stagger), v_r=[float(x) for x in vr], gm=gm)
    scene = Scene("annulus", np.concatenate(pos), np.concatenate(vel), np.concatenate(mass),
                  smoothing=smoothing, gm=gm,
                  h=h, alpha=alpha, c=c, eta2=eta2, beta=beta, switch=switch, pressure=pressure,
                  softening=softening, support=support, kernel=kernel,
                  ring_index=np.concatenate(index),
                  theta0=np.concatenate(theta0), ring_radii=radii, params=params)
    if radial_velocity == "torque":
        scene = _with_torque_radial_velocity(scene)
    return scene


#: the initial radial-velocity options of :func:`annulus`
RADIAL_VELOCITIES = ("pringle", "zero", "torque")


def _radial_velocity_option(value):
    if isinstance(value, (bool, np.bool_)):
        return "pringle" if value else "zero"
    if not (isinstance(value, str) and value in RADIAL_VELOCITIES):
        raise ValueError(f"radial_velocity must be one of {RADIAL_VELOCITIES} (or True/False for "
                         f"'pringle'/'zero'), got {value!r}")
    return value


def _with_torque_radial_velocity(scene):
    """The Keplerian annulus ``scene`` with each ring's v_r = 2 (R_k / gm)^(1/2) <r a_phi>_k."""
    from .._sph_force import ring_mean_torque, sph_only_acceleration

    x = scene.positions
    a = sph_only_acceleration(x, scene.velocities, scene.masses, scene)
    torque = ring_mean_torque(x, a, scene.ring_index)     # = diagnostics.sph_ring_torques
    vr = 2.0 * np.sqrt(scene.ring_radii / scene.gm) * torque
    rhat = x / np.hypot(x[:, 0], x[:, 1])[:, None]
    vel = scene.velocities + vr[scene.ring_index][:, None] * rhat
    _check_placed(x, vel, "radial_velocity='torque'")
    params = dict(scene.params, v_r=[float(v) for v in vr])
    return scene.with_(velocities=vel, params=params)


#: the registry entry of the annulus (:data:`ringtheory.sph.scenes.REGISTRY`); its
#: orbits are counted at the inner edge r1
SCENE = SceneEntry(
    "annulus", annulus, "the spreading Gaussian annulus of section 1 (figure 1)",
    options=(Option("n_rings", int, "annulus rings"),
             Option("n_particles", int, "annulus particles"),
             Option("nu", float, "kinematic viscosity (c = 8 nu / (alpha h f))"),
             *PHYSICS_OPTIONS),
    orbit_radius="r1")
