"""The paper's three scenes as data: a ring, a double ring, the annulus; one module each.

==========================  ===============================================  ==========
module                      scene                                            name
==========================  ===============================================  ==========
:mod:`.ring_scene`          :func:`ring`, a single ring (sections 2-3)       ``ring``
:mod:`.double_ring_scene`   :func:`double_ring`, two rings (section 3)       ``double_ring``
:mod:`.annulus_scene`       :func:`annulus`, the annulus (section 1)         ``annulus``
==========================  ===============================================  ==========

:mod:`.base` holds :class:`Scene`, the private ``_setup`` the set-up helpers the builders
share, and :mod:`.registry` the :class:`SceneEntry` of each scene: :data:`REGISTRY`
below is the list the command line (``ringtheory simulate``) and the sweep
(``ringtheory sweep``) read their choices, options and defaults from.  Adding a
scene is one module that defines its builder and its ``SCENE`` entry, and one line
here (CONTRIBUTING.md, "Worked example: add a scene").  ``double-ring`` is an alias of
``double_ring``: everywhere a scene is named, it is read as the canonical name.

A :class:`Scene` is positions, velocities, masses and the SPH parameters,
plus the labels a diagnostic needs (which ring each particle belongs to, its
unperturbed azimuth Theta_i and the rings' unperturbed radii).  The integrator
knows nothing about scenes beyond these fields.

Resolution: each builder takes the particle numbers as arguments and defaults
to the paper's case (200 particles per ring; 21 rings and 22,420 particles for
the annulus).  The ring's particle number is its physics (the spectrum depends
on n), so it is not a resolution knob.  For the annulus, 7 rings (2,491
particles) already follow Lynden-Bell & Pringle's width to 3 % over 0.2
orbits; at t = 2.5 the Kolmogorov distance to LBP falls 0.175 -> 0.121 ->
0.105 for 7 -> 14 -> 21 rings (tests/test_sph_resolution.py), so questions
about early spreading need no more than ~2,500 particles.  The smoothing length
h is not stated in the paper; the ring's
default is the particle spacing ``2 pi a / n`` (which gives epsilon = 0.564;
the paper's epsilon ~ 4/9 corresponds to h ~ 0.79 spacing).

G M.  Every builder takes ``gm`` (G M of the central mass, default 1, the code
units of the paper's numbers; the paper never gives G M).  The orbits are
Keplerian for it (``Omega = sqrt(gm) a^-1.5``), a seeded eigenmode is the one of
the ring-unit sound speed ``c sqrt(a/gm)``, and the SPH annulus's one dimensionless
number, its Reynolds number ``Re = r1^2 Omega(r1) / nu = sqrt(gm r1) / nu``, depends
on it.  A run at (K^2 gm, K nu) -- for a ring (K^2 gm, K c) -- is the run at (gm, nu)
with times divided by K and velocities multiplied by K (tests/test_gm_scaling.py).
"""
from __future__ import annotations

from . import annulus_scene, double_ring_scene, ring_scene
from ._setup import _place as _place  # noqa: F401 -- growth_measurement and tests import it here
from .annulus_scene import ANNULUS_SUPPORT, RADIAL_VELOCITIES, annulus
from .base import Scene
from .double_ring_scene import double_ring
from .registry import PHYSICS_OPTIONS, Option, Registry, SceneEntry
from .ring_scene import ring

__all__ = ["Scene", "ring", "double_ring", "annulus", "ANNULUS_SUPPORT", "RADIAL_VELOCITIES",
           "REGISTRY", "Registry", "SceneEntry", "Option", "PHYSICS_OPTIONS"]

#: The scenes of ``ringtheory simulate`` and ``ringtheory sweep``, by canonical name.
#: A new scene: its module's ``SCENE`` appended here.
REGISTRY = Registry([
    ring_scene.SCENE,
    double_ring_scene.SCENE,
    annulus_scene.SCENE,
])

