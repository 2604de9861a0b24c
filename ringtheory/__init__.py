"""ringtheory: the theory of Maddison, Murray & Monaghan (1995), re-derived and checked.

Units
-----
Code units throughout: the central point mass at the origin with G M = ``gm``
(default 1; the scene builders, ``Scene``, the SPH forces and diagnostics, the
spectrum and ``ringtheory simulate --gm`` take it); lengths in the units of the
scene's radii; times in code units, so a rotation period at radius r is
``2 pi r**1.5 / sqrt(gm)`` (``ringtheory.model.rotation_period``, and
``kepler_frequency`` for Omega).  The SPH kernel is the paper's 2D
Gaussian ``W(r, h) = exp(-r**2/h**2) / (pi h**2)`` and the viscous softening
is ``eta**2 = 0.01 h**2`` unless a caller says otherwise.  The linear theory
(``ringtheory.linear``, ``ringtheory.lattice``) works in *ring units*: lengths
in units of the ring radius a and times in units of ``sqrt(a**3/GM)``; the
functions that take code-unit arguments say how they convert.

Importing this package does no SymPy work and no I/O: the public names below
are loaded from their modules on first access.
"""
from __future__ import annotations

import importlib

__version__ = "0.1.0"

#: public name -> module that defines it
_PUBLIC = {
    # symbolic linear theory and the dispersion relation (paper section 2)
    "dispersion_roots": "ringtheory.dispersion",
    "perturbative_roots": "ringtheory.dispersion",
    "first_order_error": "ringtheory.dispersion",
    "mode_matrix": "ringtheory.linear",
    "ring_linear_operator": "ringtheory.linear",
    # lattice sums and the growth-rate spectrum
    "lattice_sums": "ringtheory.lattice",
    "ring_epsilon": "ringtheory.lattice",
    "phi_long_wavelength": "ringtheory.lattice",
    "ring_g": "ringtheory.spectrum",
    "growth_rates": "ringtheory.spectrum",
    "GrowthSpectrum": "ringtheory.spectrum",
    "eigenmode": "ringtheory.spectrum",
    "predict_onset": "ringtheory.spectrum",
    # the spreading annulus (paper section 1)
    "surface_density": "ringtheory.spreading",
    "surface_density_small_t": "ringtheory.spreading",
    "initial_radial_velocity": "ringtheory.spreading",
    "initial_surface_density": "ringtheory.spreading",
    # simulation checks (paper section 3)
    "measure_growth_rate": "ringtheory.growth_measurement",
}

_SUBMODULES = {
    "linear", "dispersion", "lattice", "spectrum", "spreading",
    "spreading_solver", "global_modes", "sph", "growth_measurement", "paper", "derive",
    "checks", "claims", "model", "paper_setup", "thresholds", "criteria",
    "engine", "experiments", "sweep", "shearing_sheet",
}

__all__ = sorted(_PUBLIC) + sorted(_SUBMODULES)


def __getattr__(name):
    if name in _PUBLIC:
        value = getattr(importlib.import_module(_PUBLIC[name]), name)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        module = importlib.import_module(f"ringtheory.{name}")
        globals()[name] = module
        return module
    raise AttributeError(f"module 'ringtheory' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
