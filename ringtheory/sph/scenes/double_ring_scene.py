"""Two concentric rings ``separation * h`` apart (section 3).

The paper's double ring: two rings of the paper's ring (:data:`ringtheory.paper_setup.RING`)
straddling a = 0.9, closer or farther than the kernel's "radius of influence" 2h
(:data:`ringtheory.paper_setup.DOUBLE_RING`); below 2h they merge.
Run alone: ``ringtheory simulate double_ring --separation 3 --orbits 8``.
"""
from __future__ import annotations

import math

import numpy as np

from ... import _validation as V
from ...paper_setup import DOUBLE_RING, RING
from .. import _checks as C
from ..kernel import KERNEL_SUPPORT
from ..smoothing import check_smoothing
from ._setup import _check_placed, _common, _default_h, _eta2, _place, _ring_particles
from .base import Scene
from .registry import PHYSICS_OPTIONS, Option, SceneEntry

__all__ = ["double_ring", "SEPARATION", "SCENE"]

#: default separation in units of h: above the paper's 2h (``DOUBLE_RING.threshold_h``),
#: where the rings stay apart
SEPARATION = 1.5 * DOUBLE_RING.threshold_h


def double_ring(separation=SEPARATION, n=RING.n, radius=RING.radius, *, h=None, alpha=RING.alpha,
                c=RING.c, eta2=None, noise=0.0, seed=None, beta=0.0, switch=False, pressure=False,
                softening=0.0, support=KERNEL_SUPPORT, smoothing="fixed", gm=1.0,
                kernel="cut"):
    """Two concentric rings ``separation * h`` apart, centred on ``radius`` (section 3).

    Parameters
    ----------
    separation : float > 0
        Radial distance between the rings in units of h (the paper compares
        separations below and above 2h); default :data:`SEPARATION` = 3.
    n : int
        Particles per ring.
    radius : float
        Mean radius; the rings sit at ``radius -+ separation h / 2``.
    h : float, optional
        Default the particle spacing ``2 pi radius / n``.
    alpha, c, eta2, noise, seed, beta, switch, pressure, softening, support, smoothing, gm, kernel
        As for :func:`ring` (noise draws independent displacements for all 2n;
        adaptive eta_h is calibrated on the outer ring).

    Returns
    -------
    Scene
        ``ring_index`` 0 for the inner ring and 1 for the outer; ``params`` holds
        separation, radius, n, noise, seed, gm.

    Examples
    --------
    >>> from ringtheory import sph
    >>> scene = sph.double_ring(3.0, n=20)
    >>> scene.positions.shape
    (40, 2)
    >>> gap = scene.ring_radii[1] - scene.ring_radii[0]
    >>> round(float(gap / scene.h), 6)
    3.0
    """
    check_smoothing(smoothing)
    gm = V.positive_scalar(gm, "gm")
    separation = V.positive_scalar(separation, "separation")
    n = V.ring_particles(n, meaning="particles")
    radius = C.orbit_radius(radius, "radius", gm)
    h = _default_h(h, 2.0 * math.pi * radius / n, "the default 2 pi radius / n")
    eta2 = _eta2(eta2, h)
    noise = V.nonnegative_scalar(noise, "noise")
    switch, pressure = C.boolean(switch, "switch"), C.boolean(pressure, "pressure")
    if seed is not None:
        seed = V.integer_scalar(seed, "seed", minimum=0)
    com = _common(alpha, c, beta, softening, support, kernel)
    radii = np.array([radius - 0.5 * separation * h, radius + 0.5 * separation * h])
    if radii[0] <= 0:
        raise ValueError(f"separation too large: inner ring radius {radii[0]} <= 0")
    for a in radii:
        C.orbit_radius(a, "radius -+ separation h / 2", gm)
    rng = np.random.default_rng(seed)
    theta = _ring_particles(n, radius)
    pos, vel = [], []
    for a in radii:
        q = noise * rng.standard_normal(n) if noise else np.zeros(n)
        s = noise * rng.standard_normal(n) if noise else np.zeros(n)
        with np.errstate(over="ignore", invalid="ignore"):  # checked just below
            p, v = _place(a, theta, q, s, np.zeros(n), np.zeros(n), gm)
        _check_placed(p, v, f"noise={noise!r}")
        pos.append(p)
        vel.append(v)
    params = dict(separation=separation, radius=radius, n=n, noise=noise, seed=seed, gm=gm)
    return Scene("double_ring", np.concatenate(pos), np.concatenate(vel), np.full(2 * n, 1.0 / n),
                 smoothing=smoothing, gm=gm,
                 h=h, eta2=eta2, switch=switch, pressure=pressure,
                 ring_index=np.repeat([0, 1], n), theta0=np.tile(theta, 2), ring_radii=radii,
                 params=params, **com)


#: the registry entry of the double ring (:data:`ringtheory.sph.scenes.REGISTRY`);
#: ``double-ring`` is the command line's former spelling
SCENE = SceneEntry(
    "double_ring", double_ring, "two rings separation * h apart (section 3)",
    options=(Option("separation", float, "distance between the rings in units of h"),
             Option("n", int, "particles per ring"),
             Option("radius", float, "mean radius of the rings"),
             Option("c", float, "sound speed"),
             Option("noise", float, "relative random displacement"),
             Option("seed", int, "seed of the noise"),
             *PHYSICS_OPTIONS),
    aliases=("double-ring",))
