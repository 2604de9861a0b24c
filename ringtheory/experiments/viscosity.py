"""The SPH kinematic viscosity measured where it is measurable (``nu_alpha_h_c_over_8``).

Three measurements of the package's own viscous force, each compared with the paper's
``nu = alpha h c / 8`` for the unscaled alpha (``alpha_scale`` multiplies the alpha of
the SPH evaluation only: the mutation test of the claim):

* ``patch``: nu of a periodic patch without gravity with the annulus's local lattice
  (:func:`ringtheory.sph.periodic.measure_viscosity`, ``"staggered"``: rows dr apart,
  every other one shifted by half a spacing) at the annulus's h/dr, from the shear wave
  ``v_x = A sin(k y)`` at two k extrapolated to k -> 0; zeta from the compression wave;
  the same on the hexagonal lattice (isotropic to rank 4: the lattice error is then
  ~1e-3) and on the staggered lattice at h/dr = 1, 1.5, 2 (how the lattice error falls);
* ``decay``: the shear wave's decay in time on the same patch
  (:func:`~ringtheory.sph.periodic.shear_wave_decay`), its ``Gamma / k^2`` divided by the
  continuum's own finite-k factor ``Gamma_cont(k) / (nu k^2)``
  (:func:`ringtheory.viscous_stress.wave_damping_rates`, derived, not fitted);
* ``torque``: the SPH viscous torque on the annulus's interior rings at t = 0 against
  the continuum torque of the scene's nu (:func:`ringtheory.sph.diagnostics.ring_torques`,
  the interior slope), times ``nu_scene / (alpha h c / 8)``.

The t <= 1 radial-drift fit of :mod:`ringtheory.experiments.annulus` is not among them: over
t < 1/Omega a torque moves a ring radially only at O(t^3), and the fitted nu moves opposite
to the true one when the SPH viscosity is scaled.  No verdicts here.
"""
from __future__ import annotations

import time as _time

from ringtheory.experiments.annulus import MAIN_H, annulus_settings, make_scene

__all__ = ["PATCH_LATTICE", "RESOLUTIONS", "TORQUE_MIN_RINGS", "nu_evidence", "nu_measurements"]

#: the annulus's local lattice (staggered rings, radial and azimuthal spacing ~ dr)
PATCH_LATTICE = "staggered"
#: the h/dr of the patch's resolution table (the annulus's h variants)
RESOLUTIONS = (1.0, 1.5, 2.0)
#: particles along the wave: k dr = 2 pi / 64 at mode 1, kh = 0.147 at h = 1.5 dr
N_WAVE = 64
#: the decay's patch: kh = 0.29 at h = 1.5 dr (37 RK4 steps for 0.1 e-fold, ~3 s)
DECAY_N_WAVE = 32
DECAY_EFOLDS = 0.1
#: the fewest annulus rings whose t = 0 torque is read: at 3 and 5 rings the Gaussian has
#: 1 and 3 interior rings and the torque is resolution-limited (0.45 and 0.88 of the
#: continuum's; 0.99 / 1.02 / 0.997 at 7 / 11 / 21 rings)
TORQUE_MIN_RINGS = 7


def nu_measurements(n_rings, alpha_scale=1.0, h_factor=MAIN_H):
    """The patch, decay and torque measurements of nu against ``alpha h c / 8``.

    Parameters
    ----------
    n_rings : int
        Rings of the annulus whose t = 0 torque is measured.
    alpha_scale : float > 0
        Multiplies alpha in every SPH evaluation (1: the package's force).
    h_factor : float
        h in ring spacings (the patch's h/dr).

    Returns
    -------
    dict
        ``patch_ratio``, ``decay_ratio``, ``torque_ratio`` (each measured nu over
        ``alpha h c / 8``), ``zeta_over_nu``, and the numbers behind them (``patch``,
        ``hexagonal``, ``resolution``, ``decay``, ``torque``), ``alpha_scale``, ``cpu_s``.

    Examples
    --------
    >>> from ringtheory.experiments.viscosity import nu_measurements
    >>> out = nu_measurements(5)                    # ~2 s CPU
    >>> round(out["patch_ratio"], 3), round(out["hexagonal"]["ratio"], 3)
    (0.977, 0.991)
    """
    from ringtheory._validation import positive_scalar
    from ringtheory.sph.diagnostics import ring_torques
    from ringtheory.sph.periodic import measure_viscosity, shear_wave_decay
    from ringtheory.viscous_stress import viscosity_factor, wave_damping_rates

    scale = positive_scalar(alpha_scale, "alpha_scale")
    h_factor = positive_scalar(h_factor, "h_factor")
    t0 = _time.process_time()
    scene = make_scene(n_rings, h_factor)
    e = scene.eta2 / scene.h ** 2
    support = scene.support
    printed_patch = h_factor / 8.0                  # alpha = c = 1, dr = 1: alpha h c / 8
    kw = dict(alpha=scale, eta2_over_h2=e, support=support)

    def patch(lattice, hd):
        m = measure_viscosity(hd, lattice=lattice, n_wave=N_WAVE, **kw)
        return {"h_over_dr": hd, "lattice": lattice, "nu": m["nu"], "ratio": m["nu"] / (hd / 8),
                "zeta_over_nu": m["zeta_over_nu"], "kh": m["kh"]}

    main = patch(PATCH_LATTICE, h_factor)
    hexagonal = patch("hexagonal", h_factor)
    resolution = [main if hd == h_factor else patch(PATCH_LATTICE, hd) for hd in RESOLUTIONS]
    dec = shear_wave_decay(h_factor, n_wave=DECAY_N_WAVE, efolds=DECAY_EFOLDS,
                           lattice=PATCH_LATTICE, **kw)
    gt, _ = wave_damping_rates(dec["k"], 1.0, 1.0, h_factor, eta2=e * h_factor ** 2,
                               support=support)
    cont_factor = gt / (1.0 / 8.0 * h_factor * float(viscosity_factor(e, support))
                        * dec["k"] ** 2)
    decay_nu = dec["nu_measured"] / cont_factor
    scaled = scene.with_(alpha=scene.alpha * scale)
    tq = ring_torques(scaled)
    printed = scene.alpha * scene.h * scene.c / 8.0
    torque_ratio = float(tq.interior_slope) * scene.params["nu"] / printed
    return {"patch_ratio": main["ratio"], "decay_ratio": decay_nu / printed_patch,
            "torque_ratio": torque_ratio, "zeta_over_nu": main["zeta_over_nu"],
            "patch": main, "hexagonal": hexagonal, "resolution": resolution,
            "decay": {"nu_raw": dec["nu_measured"], "kh": dec["kh"], "steps": dec["steps"],
                      "continuum_k_factor": cont_factor, "fit_rms": dec["fit_rms"],
                      "nu": decay_nu},
            "torque": {"n_rings": int(n_rings), "interior_slope": float(tq.interior_slope),
                       "nu_scene": float(scene.params["nu"]), "alpha_h_c_over_8": printed,
                       "ratio_per_ring": [float(x) for x in tq.ratio]},
            "eta2_over_h2": e, "support": support, "viscosity_factor":
                float(viscosity_factor(e, support)), "alpha_scale": scale,
            "cpu_s": _time.process_time() - t0}


def nu_evidence(config, alpha_scale=1.0):
    """:func:`nu_measurements` at the configuration's Fig. 1 ring number (at least
    :data:`TORQUE_MIN_RINGS`), computed once.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.viscosity import nu_evidence
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> nu_evidence(config)["torque"]["n_rings"]
    7
    """
    key = ("nu_evidence", str(config.out), config.mode, float(alpha_scale))
    if key not in config.cache:
        n = max(annulus_settings(config)["fig_rings"], TORQUE_MIN_RINGS)
        config.cache[key] = nu_measurements(n, alpha_scale)
    return config.cache[key]
