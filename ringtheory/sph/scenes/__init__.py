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

Design notes: ``docs/design/sph_scenes.rst``.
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

