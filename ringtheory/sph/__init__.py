"""A compact vectorised 2D SPH integrator for the paper's rings and annulus.

Code units, central point mass at the origin with G M = the scene's ``gm``
(default 1; ``ring(..., gm=...)``, ``Scene.gm``).  The paper's Gaussian
kernel ``W = exp(-r^2/h^2)/(pi h^2)`` cut at ``KERNEL_SUPPORT * h`` (the
annulus at ``ANNULUS_SUPPORT * h`` = 3.5h, its accuracy budget), summation
density, the viscous force of section 2 on all pairs (options: Monaghan's
switch, the beta term, isothermal pressure), KDK leapfrog with a velocity
predictor, cKDTree pair lists with a skin.

One job per module: :mod:`.kernel` (the kernel and its cut), :mod:`.scenes`
(initial conditions: one module per scene, and the registry that ``ringtheory simulate``
and ``ringtheory sweep`` read), :mod:`.neighbours` (pair lists), :mod:`.forces`
(gravity, density, the viscous pair coefficient), :mod:`.smoothing`
(adaptive h_i from the number density, ``smoothing="adaptive"``, and its
per-particle-h force), :mod:`.state` (the state of
a run), :mod:`.integrator` (stepping and ``run``), :mod:`.stability` (the step
limits), :mod:`.snapshots` (save and resume), :mod:`.diagnostics`.

>>> from ringtheory import sph
>>> scene = sph.ring(n=200, radius=0.9, alpha=0.07, c=0.05, noise=1e-4, seed=1)
>>> state = sph.run(scene, t_end=2 * 3.14159 * 0.9**1.5, progress=False)
>>> sph.angular_momentum(state)            # conserved to round-off       # doctest: +SKIP
"""
from .diagnostics import (
    FourierAmplitudes,
    angular_momentum,
    binned_surface_density,
    eccentricities,
    energy,
    fourier_amplitudes,
    linear_momentum,
    ring_displacements,
    ring_surface_density,
    ring_width,
    total_mass,
)
from .forces import central_gravity, sph_accelerations, summation_density
from .integrator import NonFiniteStateError, UnstableStepError, run
from .kernel import KERNEL_SUPPORT, kernel, truncation_cost
from .neighbours import PairList, build_pairs
from .scenes import ANNULUS_SUPPORT, Scene, annulus, double_ring, ring
from .smoothing import (
    SMOOTHING_MODES,
    adaptive_accelerations,
    number_density,
    solve_smoothing_lengths,
)
from .snapshots import load_snapshot, save_snapshot
from .stability import stability_limits, viscous_rate_bound
from .state import State, initial_state

__all__ = [
    "KERNEL_SUPPORT",
    "ANNULUS_SUPPORT",
    "kernel",
    "truncation_cost",
    "Scene",
    "ring",
    "double_ring",
    "annulus",
    "SMOOTHING_MODES",
    "number_density",
    "solve_smoothing_lengths",
    "adaptive_accelerations",
    "State",
    "NonFiniteStateError",
    "UnstableStepError",
    "initial_state",
    "run",
    "stability_limits",
    "viscous_rate_bound",
    "save_snapshot",
    "load_snapshot",
    "PairList",
    "build_pairs",
    "central_gravity",
    "summation_density",
    "sph_accelerations",
    "total_mass",
    "linear_momentum",
    "angular_momentum",
    "energy",
    "eccentricities",
    "ring_displacements",
    "fourier_amplitudes",
    "FourierAmplitudes",
    "ring_width",
    "binned_surface_density",
    "ring_surface_density",
]
