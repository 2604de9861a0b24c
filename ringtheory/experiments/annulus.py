"""The spreading annulus of section 1: one scene factory, the long runs, profiles, nu fit, cost.

Equations.  The exact solution is the paper's Green's-function integral (1)
(:func:`ringtheory.spreading.surface_density`) with Pringle's radial velocity (2) and the
SPH viscosity ``nu = alpha h c / 8``; the SPH profile is the rings' Lagrangian surface
density (:func:`lagrangian_profile`).  Scene: :func:`make_scene`, the one factory of
every annulus run in this package.

What it measures: the effective viscosity (:func:`fig_results`), the long runs read by
``fig1`` and ``inner_edge_onset`` (:func:`long_series`, :func:`annulus_series`), the
departure-time scaling (:func:`departure_scaling`) and the cost of more rings
(:func:`remedy1_cost`).  No verdicts here: the rules are in :mod:`ringtheory.claims.annulus`.

Run alone (the tiny mode's three long runs take a few seconds)::

    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.experiments.annulus import annulus_series, fig_results
    config = LedgerConfig(tiny=True, out="annulus_runs")
    series = annulus_series(config)      # one dict per long run
    fig = fig_results(config)            # L1 and nu fits per ring number

or ``python -m ringtheory.experiments.annulus --help``.  Design notes:
``docs/design/experiments_annulus.rst``.
"""
from __future__ import annotations

import math

import numpy as np

from ringtheory.criteria import (
    BREAKUP_SCATTER,
    DECIDED_SCATTER,
    INNER_EDGE_THRESHOLDS,
    L1_LEVELS,
    ONSET_FACTOR,
)
from ringtheory.engine import END_FILE, checkpointed_series, ended, load_json
from ringtheory.experiments.config import CLAIMS_STOP_ENV
from ringtheory.model import ANNULUS_H_OVER_DR, rotation_period
from ringtheory.paper_setup import ANNULUS
from ringtheory.thresholds import first_crossing

__all__ = [
    "annulus_particles",
    "annulus_settings",
    "breakup_pattern",
    "MAIN_H",
    "ONSET_THRESHOLDS",
    "SNAPSHOT_SCATTER",
    "STOP_RULES",
    "CLAIMS_STOP_ENV",
    "adaptive_supported",
    "claims_stop_of",
    "readers_decided",
    "stop_reason",
    "departure_scaling",
    "remedy1_cost",
    "annulus_series",
    "fig_results",
    "fit_effective_nu",
    "gm_for_reynolds",
    "horizon_time",
    "onset_window",
    "inner_edge_onset",
    "lagrangian_profile",
    "long_series",
    "make_scene",
    "revolution_r1",
    "reynolds_number",
    "ring_profile",
    "series_data",
    "series_times",
    "smoothed_exact_profile",
    "split_times",
]

#: thresholds (in dr) at which every ring's onset is reported: below ~0.05 dr the steady
#: m = 6 lattice response of the ring set-up can already cross, at 1 dr the ring is gone
ONSET_THRESHOLDS = (0.03, 0.1, 0.3, 1.0)


def annulus_particles(n_rings):
    """Particle number at the paper's number density: ``22420 (n_rings/21)^2``.

    Examples
    --------
    >>> from ringtheory.experiments.annulus import annulus_particles
    >>> annulus_particles(21), annulus_particles(7), annulus_particles(3)
    (22420, 2491, 458)
    """
    return int(round(ANNULUS.n_particles * (n_rings / ANNULUS.n_rings) ** 2))


def revolution_r1(gm=1.0):
    """Rotation period at r1 = 0.8 (code units) about a central mass of G M = ``gm``.

    Examples
    --------
    >>> from ringtheory.experiments.annulus import revolution_r1
    >>> round(revolution_r1(), 4), round(revolution_r1(gm=4.0), 4)     # twice as fast at G M = 4
    (4.4959, 2.2479)
    """
    return rotation_period(ANNULUS.r1, gm)


def reynolds_number(gm=1.0, nu=ANNULUS.nu, radius=ANNULUS.r1):
    """The annulus's Reynolds number ``r^2 Omega(r) / nu = sqrt(G M r) / nu`` at ``radius``.

    The one dimensionless number of the SPH annulus that the paper leaves open (it gives
    nu and the lengths, never G M): 3,578 at r1 = 0.8 for the printed nu = 2.5e-4 and
    G M = 1.  The exact solution depends on nu t only; the SPH run on the orbit too.

    Examples
    --------
    >>> from ringtheory.experiments.annulus import reynolds_number
    >>> round(reynolds_number()), round(reynolds_number(gm=100.0))     # ~ sqrt(G M)
    (3578, 35777)
    """
    from ringtheory.model import kepler_frequency

    return float(radius * radius * kepler_frequency(radius, gm) / nu)


def gm_for_reynolds(reynolds, nu=ANNULUS.nu, radius=ANNULUS.r1):
    """The G M that gives the annulus the Reynolds number ``reynolds`` at viscosity ``nu``:
    ``(Re nu)^2 / r`` (the inverse of :func:`reynolds_number`).

    Examples
    --------
    >>> from ringtheory.experiments.annulus import gm_for_reynolds, reynolds_number
    >>> round(gm_for_reynolds(reynolds_number(gm=9.0)), 6)
    9.0
    """
    from ringtheory._validation import positive_scalar

    reynolds = positive_scalar(reynolds, "reynolds")
    return float((reynolds * nu) ** 2 / radius)


def series_times(revolutions, dense_until=1.0, dense_step=0.05, step=0.25, gm=1.0):
    """Checkpoint times (code units): every ``dense_step`` revolutions at r1 up to
    ``dense_until``, then every ``step`` to ``revolutions`` (revolutions about G M = ``gm``).

    Dense early because the fixed-h profile departs within the first revolution (the
    L1 error goes from ~0.02 to ~0.15 between 0.2 and 0.45 revolutions).

    Examples
    --------
    >>> from ringtheory.experiments.annulus import revolution_r1, series_times
    >>> ts = series_times(2.0)
    >>> len(ts), [round(t / revolution_r1(), 2) for t in ts[-6:]]   # dense to 1, then 0.25
    (24, [0.95, 1.0, 1.25, 1.5, 1.75, 2.0])
    """
    rev = revolution_r1(gm)
    dense = np.arange(1, int(round(dense_until / dense_step)) + 1) * dense_step
    late = dense_until + np.arange(1, int(round((revolutions - dense_until) / step)) + 1) * step
    x = np.concatenate([dense[dense <= revolutions + 1e-12], late])
    return tuple(float(v) for v in rev * x)


#: how a long run may end before its last checkpoint: ``None`` runs to the end (12
#: revolutions at r1); ``"broken"`` stops once every ring's rms scatter exceeds one dr
#: (the annulus is no longer rings, the fig1 horizon min(break-up, ten revolutions) is
#: behind it); ``"departed"`` stops once L1 > :data:`DEPARTED_L1` (a cheap run that
#: measures only when the profile leaves the exact solution, for the departure-time
#: scaling); ``"decided"`` stops once every ring's scatter has reached
#: :data:`~ringtheory.criteria.DECIDED_SCATTER` dr, or as ``"broken"``: every rule that
#: reads the break-up (ring 0 first at 0.1 and 0.3 dr, the order across the rings at 0.1
#: dr, the agreement up to ring 0's break-up) is settled then; and at the end of the
#: onset window (15 revolutions) if ring 0 has not reached 0.1 dr; ``"inner"`` as
#: ``"decided"`` for ring 0 alone (a run that only times the inner-edge break-up, as the
#: convergence runs of ``breakup_origin`` do); ``"claims"`` once every reader of the run
#: is decided (:func:`readers_decided`: the stop rule computed from the rules' own
#: horizon, thresholds, levels and onset window, and the figures' snapshot), the rule of
#: the series of :func:`annulus_settings` when the configuration's ``claims_stop`` is True
#: (its default, unless :data:`CLAIMS_STOP_ENV` is ``"0"``)
STOP_RULES = (None, "broken", "departed", "decided", "inner", "claims")
#: the stop rules of :func:`annulus_settings` that ``claims_stop`` replaces by ``"claims"``
_SWITCHED_RULES = (None, "broken")


def claims_stop_of(series):
    """The ``claims_stop`` that made the long runs ``series`` (a claim's ``data["series"]``,
    or :func:`annulus_series`): True if a run stopped by ``"claims"``, False if one kept a
    rule that ``claims_stop`` replaces (None or ``"broken"``), None if no run tells (none
    ran, or every run keeps its rule either way, as ``"departed"`` and the Reynolds scan's
    ``"decided"`` and ``"inner"`` do).  What the ledger checks before it resumes a saved
    claim (:func:`ringtheory.paper.run_ledger`).

    Examples
    --------
    >>> from ringtheory.experiments.annulus import claims_stop_of
    >>> claims_stop_of([{"stop_rule": "claims"}, {"stop_rule": "departed"}])
    True
    >>> claims_stop_of([{"stop_rule": None}, {"stop_rule": "broken"}])
    False
    >>> claims_stop_of([{"stop_rule": "decided"}, {"skipped": "no adaptive h"}]) is None
    True
    """
    rules = {x["stop_rule"] for x in series or ()
             if isinstance(x, dict) and "stop_rule" in x and not x.get("skipped")}
    if "claims" in rules:
        return True
    if rules & set(_SWITCHED_RULES):
        return False
    return None
#: the L1 level at which a ``"departed"`` run stops (the larger of :data:`~ringtheory.criteria.L1_LEVELS`)
DEPARTED_L1 = 0.1


def annulus_settings(config):
    """Resolutions, times and run lengths for the configuration's mode.

    ``series`` lists the long runs that feed ``fig1`` and ``inner_edge_onset``: each
    is ``(n_rings, smoothing, h_factor, stop)``; h is ``h_factor`` ring spacings
    (nominal h of the adaptive runs), ``stop`` one of :data:`STOP_RULES`.  The main
    fixed run (h = 1.5 dr) and the adaptive run go to ``series_revolutions`` (12
    revolutions at r1: the paper's ten, and room to see a break-up shortly after
    them); the h variants stop once every ring is broken, and one run at more rings
    stops at its departure (L1 > 0.1), so that the departure time is measured at two
    ring numbers even in quick mode.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus import annulus_settings
    >>> s = annulus_settings(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> s["fig_rings"], s["fig_times"], s["resolution"]
    (3, (0.25, 0.5), (3, 5))
    >>> s["series"]                       # with the claims' stop rule on (the default)
    ((3, 'fixed', 1.5, 'claims'), (3, 'adaptive', 1.5, 'claims'), (4, 'fixed', 1.5, 'departed'))

    The runs that went to the end or until every ring was broken (None, ``"broken"``)
    stop by ``"claims"`` (:func:`readers_decided`) when ``config.claims_stop`` is True (its
    default, unless the environment variable :data:`CLAIMS_STOP_ENV` is ``"0"`` when the
    configuration is made); the ``"departed"`` run keeps its rule (its end, L1 past the
    larger of :data:`~ringtheory.criteria.L1_LEVELS`, is what it is for).  A run's stop
    rule is in its folder name, so switching the rule computes (or reads) the other folder:

    >>> off = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False, claims_stop=False)
    >>> annulus_settings(off)["series"]
    ((3, 'fixed', 1.5, None), (3, 'adaptive', 1.5, 'broken'), (4, 'fixed', 1.5, 'departed'))
    """
    out = _settings(config)
    if config.claims_stop:
        out["series"] = tuple((n, sm, hf, "claims" if stop in _SWITCHED_RULES else stop)
                              for n, sm, hf, stop in out["series"])
    return out


def _settings(config):
    if config.tiny:
        return {"fig_rings": 3, "fig_times": (0.25, 0.5), "late_times": (1.0,),
                "resolution": (3, 5),
                "series": ((3, "fixed", 1.5, None), (3, "adaptive", 1.5, "broken"),
                           (4, "fixed", 1.5, "departed")),
                "series_times": series_times(0.5, dense_until=0.2, dense_step=0.05, step=0.1)}
    if config.full:
        return {"fig_rings": 21, "fig_times": (0.25, 0.5, 1.0), "late_times": (2.0, 4.0),
                "resolution": (11, 21, 41),
                "series": ((21, "fixed", 1.5, None), (21, "adaptive", 1.5, "broken"),
                           (21, "fixed", 1.0, "broken"), (21, "fixed", 2.0, "broken"),
                           (7, "fixed", 1.5, None), (7, "adaptive", 1.5, None),
                           (11, "fixed", 1.5, "broken"), (11, "adaptive", 1.5, "broken"),
                           (11, "fixed", 1.0, "broken"), (11, "fixed", 2.0, "broken"),
                           (41, "fixed", 1.5, "broken"), (41, "adaptive", 1.5, "broken")),
                "series_times": series_times(MAX_REVOLUTIONS)}
    return {"fig_rings": 11, "fig_times": (0.25, 0.5, 1.0), "late_times": (2.0, 4.0),
            "resolution": (5, 7, 11),
            "series": ((7, "fixed", 1.5, None), (7, "adaptive", 1.5, None),
                       (7, "fixed", 1.0, "broken"), (7, "fixed", 2.0, "broken"),
                       (11, "fixed", 1.5, "departed")),
            "series_times": series_times(MAX_REVOLUTIONS)}


#: the main smoothing length, in ring spacings: the scene's default.  At t = 0 the SPH
#: viscous torque on the interior rings is 0.99-1.07 of the continuum torque at 1.5 dr,
#: against 0.88-0.91 at h = dr (spacing-limited) and 1.01-1.15 at 2 dr (smoothing over
#: h/l); measured in tests/test_sph_scenes.py and the ``ringtheory.sph.annulus`` docstring
MAIN_H = ANNULUS_H_OVER_DR
#: the longest annulus run, in revolutions at r1 (the paper's ten and room beyond): the
#: long series here, the set-up variants and the kernel-cut runs
MAX_REVOLUTIONS = 12.0

#: number of innermost rings whose azimuthal m-mode amplitudes are recorded
MODE_RINGS = 3
#: highest azimuthal mode number recorded
MODE_MAX = 32
#: significant digits of the recorded lattice spectrum of ring 0 (its growth is read on a
#: logarithmic scale over ~15 e-folds: 3 digits put 1e-3 relative error on each sample)
SPECTRUM_DIGITS = 3


def adaptive_supported():
    """True when :func:`ringtheory.sph.annulus` accepts ``smoothing="adaptive"``.

    Examples
    --------
    >>> from ringtheory.experiments.annulus import adaptive_supported
    >>> adaptive_supported()
    True
    """
    import inspect

    from ringtheory.sph import annulus

    return "smoothing" in inspect.signature(annulus).parameters


def make_scene(n_rings, h_factor=MAIN_H, smoothing="fixed", *, gm=1.0, support=None,
               stagger=True, phase_seed=None, radial_velocity="pringle", switch=False,
               kernel="cut"):
    """The paper's annulus at ``n_rings`` rings, ``h = h_factor`` ring spacings: the one
    scene factory of every annulus experiment.

    ``smoothing="adaptive"`` asks the scene builder for per-particle h (nominal
    ``h_factor dr``); :func:`adaptive_supported` says whether it can.  ``gm`` is G M of
    the central mass (nu stays the printed one, so ``gm`` sets the Reynolds number,
    :func:`reynolds_number`); ``support`` the kernel cut in h (default the scene's);
    ``stagger`` as for :func:`ringtheory.sph.annulus`; ``phase_seed`` (an int) turns
    every ring by its own random angle (``numpy.random.default_rng(phase_seed)``, uniform
    over one particle spacing), another lattice of the same rings; ``radial_velocity``
    (``"pringle"``, ``"zero"`` or ``"torque"``) and ``switch`` (Monaghan's) as for
    :func:`ringtheory.sph.annulus`, the set-up variants of
    :mod:`ringtheory.experiments.annulus_setup`; ``kernel`` (``"cut"``, ``"shifted"``,
    ``"shifted_force"``) as for :class:`ringtheory.sph.Scene`.

    Examples
    --------
    >>> from ringtheory.experiments.annulus import make_scene
    >>> scene = make_scene(3)                      # h = 1.5 ring spacings
    >>> scene.n, round(scene.h, 4), scene.smoothing, scene.gm
    (458, 0.05, 'fixed', 1.0)
    >>> make_scene(3, smoothing="adaptive", gm=4.0).smoothing
    'adaptive'
    >>> make_scene(3, radial_velocity="zero").n
    458
    """
    from ringtheory.sph import annulus

    if smoothing not in ("fixed", "adaptive"):
        raise ValueError(f"smoothing must be 'fixed' or 'adaptive', got {smoothing!r}")
    dr = (ANNULUS.r2 - ANNULUS.r1) / n_rings
    kw = {} if smoothing == "fixed" else {"smoothing": "adaptive"}
    if gm != 1.0:
        kw["gm"] = gm
    if support is not None:
        kw["support"] = support
    if kernel != "cut":
        kw["kernel"] = kernel
    if not stagger:
        kw["stagger"] = False
    if radial_velocity != "pringle":
        kw["radial_velocity"] = radial_velocity
    if switch:
        kw["switch"] = True
    scene = annulus(n_rings, annulus_particles(n_rings), r1=ANNULUS.r1, r2=ANNULUS.r2,
                    r0=ANNULUS.r0, l=ANNULUS.l, nu=ANNULUS.nu, h=h_factor * dr, **kw)
    if phase_seed is None:
        return scene
    return _turn_rings(scene, phase_seed)


def _turn_rings(scene, seed):
    """``scene`` with each ring turned by a random angle in [0, 2 pi / N_k) (its own lattice
    phase); positions, velocities and theta0 turn together, so every orbit is unchanged."""
    from ringtheory._validation import integer_scalar

    seed = integer_scalar(seed, "phase_seed", minimum=0)
    rng = np.random.default_rng(seed)
    counts = np.bincount(np.asarray(scene.ring_index))
    turn = (rng.random(len(counts)) * 2.0 * math.pi / counts)[np.asarray(scene.ring_index)]
    c, s = np.cos(turn), np.sin(turn)

    def rotate(a):
        a = np.asarray(a)
        return np.stack((c * a[:, 0] - s * a[:, 1], s * a[:, 0] + c * a[:, 1]), axis=1)

    params = dict(scene.params, phase_seed=int(seed))
    return scene.with_(positions=rotate(scene.positions), velocities=rotate(scene.velocities),
                       theta0=np.asarray(scene.theta0) + turn, params=params)


def ring_profile(state):
    """Ring means of radius and summation density, and the inner-edge diagnostics.

    Parameters
    ----------
    state : ringtheory.sph.State
        An annulus state with ``density`` set.

    Returns
    -------
    dict
        ``R`` (n_rings,) mean radii, ``rho`` (n_rings,) mean summation density,
        ``rho_std`` (n_rings,), ``scatter`` (n_rings,) rms radial scatter of each
        ring about its mean radius, ``ecc`` (n_rings,) rms eccentricity; ``modes``
        (MODE_RINGS, MODE_MAX): the innermost rings' amplitudes of the radial displacement
        (in dr) at m = 1..MODE_MAX in azimuth; ``spectrum0`` (n0 // 2 + 1,): ring 0's
        radial displacement (dr) at every lattice wavenumber k = 0..n0 // 2 of its
        particles taken in their set-up order (the section-2 k: particle j at phase
        2 pi j k / n0), :data:`SPECTRUM_DIGITS` digits; ``lattice_peak`` (n_rings, 2):
        ``[k, amplitude]`` of its largest lattice wavenumber above
        MODE_MAX (the short waves ``modes`` cannot see), for every ring.

    Examples
    --------
    >>> from ringtheory.experiments.annulus import make_scene, ring_profile
    >>> from ringtheory.sph import run
    >>> p = ring_profile(run(make_scene(3), 0.05, progress=False))
    >>> sorted(p)
    ['R', 'ecc', 'h', 'lattice_peak', 'modes', 'rho', 'rho_std', 'scatter', 'spectrum0']
    >>> len(p["spectrum0"]) == int((make_scene(3).ring_index == 0).sum()) // 2 + 1
    True
    >>> [round(float(r), 3) for r in p["R"]]
    [0.813, 0.85, 0.887]
    """
    from ringtheory.sph import build_pairs, eccentricities, summation_density

    sc = state.scene
    x = np.asarray(state.positions)
    rho = state.density
    if rho is None:
        rho = summation_density(x, state.masses, build_pairs(x, sc.support * sc.h, 0.0), sc.h,
                                sc.support, sc.kernel)
    r = np.hypot(x[:, 0], x[:, 1])
    e = eccentricities(state)
    idx = np.asarray(sc.ring_index)
    nr = len(sc.ring_radii)
    phi = np.arctan2(x[:, 1], x[:, 0])
    dr = sc.params.get("dr", 1.0)
    try:
        hs = getattr(state, "smoothing_lengths", None)
    except (AttributeError, ValueError):
        hs = None
    if hs is not None:
        hs = np.broadcast_to(np.asarray(hs, dtype=float), r.shape)
        out_h = [float(hs[idx == k].mean()) for k in range(len(sc.ring_radii))]
    m = np.arange(1, MODE_MAX + 1)
    out = {key: [] for key in ("R", "rho", "rho_std", "scatter", "ecc", "modes",
                               "lattice_peak")}
    theta0 = np.asarray(sc.theta0)
    for k in range(nr):
        sel = idx == k
        rk = r[sel]
        d = (rk - rk.mean()) / dr
        if k < MODE_RINGS:
            amp = 2.0 / d.size * np.abs(np.exp(-1j * np.outer(m, phi[sel])) @ d)
            out["modes"].append([float(a) for a in amp])
        # the same displacement over the ring's lattice (particles in set-up order)
        lat = 2.0 / d.size * np.abs(np.fft.rfft(d[np.argsort(theta0[sel], kind="stable")]))
        if k == 0:
            out["spectrum0"] = [float(f"{a:.{SPECTRUM_DIGITS}g}") for a in lat]
        top = (MODE_MAX + 1 + int(np.argmax(lat[MODE_MAX + 1:])) if lat.size > MODE_MAX + 1
               else int(np.argmax(lat)))
        out["lattice_peak"].append([top, float(f"{lat[top]:.4g}")])
        out["R"].append(float(rk.mean()))
        out["rho"].append(float(np.mean(rho[sel])))
        out["rho_std"].append(float(np.std(rho[sel])))
        out["scatter"].append(float(np.sqrt(np.mean((rk - rk.mean()) ** 2))))
        out["ecc"].append(float(np.sqrt(np.mean(e[sel] ** 2))))
    if hs is not None:
        out["h"] = out_h
    return out


def smoothed_exact_profile(r, t, nu, h, nodes=16):
    """Exact Sigma(r, t) of the paper's annulus, smoothed by the projected kernel.

    ``int Sigma(r - x) exp(-x^2/h^2) / (sqrt(pi) h) dx`` by Gauss-Hermite
    quadrature (``nodes`` points; exact for the kernel, and the integrand is
    smooth on the scale h).  ``h = 0`` returns Sigma itself.

    Parameters
    ----------
    r : (m,) array
    t, nu, h : float

    Returns
    -------
    (m,) array

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.experiments.annulus import smoothed_exact_profile
    >>> from ringtheory.paper_setup import ANNULUS
    >>> r = np.linspace(0.7, 1.1, 5)
    >>> np.round(smoothed_exact_profile(r, 10.0, ANNULUS.nu, h=0.0), 3)       # Sigma itself
    array([0.079, 0.137, 0.126, 0.061, 0.015])
    >>> np.round(smoothed_exact_profile(r, 10.0, ANNULUS.nu, h=0.02), 3)
    array([0.079, 0.137, 0.125, 0.061, 0.016])
    """
    from ringtheory.spreading import surface_density

    r = np.asarray(r, dtype=float)
    kw = dict(nu=nu, **ANNULUS.profile)
    if h == 0:
        return surface_density(r, t, **kw)
    u, w = np.polynomial.hermite.hermgauss(nodes)
    rr = r[:, None] + h * u[None, :]
    vals = surface_density(np.clip(rr, 1e-6, None), t, **kw)
    return (vals * w).sum(axis=1) / math.sqrt(math.pi)


def fit_effective_nu(R, rho, t, h, nu_guess):
    """Least-squares nu of the smoothed exact profile through the ring means.

    Returns
    -------
    nu_fit : float

    Examples
    --------
    Ring means sampled from the smoothed exact profile at twice the printed nu:

    >>> import numpy as np
    >>> from ringtheory.experiments.annulus import fit_effective_nu, smoothed_exact_profile
    >>> from ringtheory.paper_setup import ANNULUS
    >>> R = np.linspace(0.8, 1.0, 21)
    >>> rho = smoothed_exact_profile(R, 40.0, 2 * ANNULUS.nu, 0.015)
    >>> round(fit_effective_nu(R, rho, 40.0, 0.015, nu_guess=ANNULUS.nu) / ANNULUS.nu, 4)
    2.0
    """
    from scipy.optimize import minimize_scalar

    R = np.asarray(R, float)
    rho = np.asarray(rho, float)

    def misfit(lognu):
        return float(np.sum((rho - smoothed_exact_profile(R, t, math.exp(lognu), h)) ** 2))

    lo, hi = math.log(nu_guess / 10.0), math.log(nu_guess * 10.0)
    res = minimize_scalar(misfit, bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-5})
    return math.exp(res.x)


def _l1(R, rho, model):
    R, rho, model = map(np.asarray, (R, rho, model))
    return float(np.sum(np.abs(rho - model)) / np.sum(np.abs(model)))


def _fig_series(config, n_rings, times, h_factor=MAIN_H):
    key = (f"annulus_fig_n{n_rings}_h{h_factor:g}dr"
           + "_t" + "_".join(f"{t:g}" for t in times))
    return checkpointed_series(config, key, lambda: make_scene(n_rings, h_factor), times,
                               ring_profile, label=f"annulus {n_rings} rings h={h_factor:g}dr")


def lagrangian_profile(R, ring_masses):
    """Surface density of thin rings: ``M_k / (2 pi R_k dR_k)``, ``dR = gradient(R)``.

    Parameters
    ----------
    R : (n_rings,) array
        Mean ring radii (increasing).
    ring_masses : (n_rings,) array

    Returns
    -------
    (n_rings,) array

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.experiments.annulus import lagrangian_profile
    >>> np.round(lagrangian_profile(np.array([0.8, 0.9, 1.0]), np.full(3, 0.1)), 4)
    array([0.1989, 0.1768, 0.1592])
    """
    R = np.asarray(R, float)
    if R.size < 2:
        raise ValueError("R must hold at least two rings")
    return np.asarray(ring_masses, float) / (2.0 * math.pi * R * np.gradient(R))


def analyse_fig(config, n_rings, times, h_factor=MAIN_H):
    """L1 errors and nu fits of one resolution at the Fig. 1 (and late) times."""
    records, _ = _fig_series(config, n_rings, times, h_factor)
    scene = make_scene(n_rings, h_factor)
    h, nu = scene.h, ANNULUS.nu
    idx = np.asarray(scene.ring_index)
    masses = np.bincount(idx, weights=np.asarray(scene.masses))
    rows = []
    for rec in records:
        t, R, rho = rec["t"], rec["R"], rec["rho"]
        sigma = lagrangian_profile(R, masses)
        exact = smoothed_exact_profile(R, t, nu, 0.0)
        nu_fit = fit_effective_nu(R, sigma, t, 0.0, nu)
        rows.append({"t": t, "L1": _l1(R, sigma, exact), "L1_summation": _l1(R, rho, exact),
                     "max_gap_over_h": float(np.max(np.diff(R)) / h),
                     "nu_fit": nu_fit, "nu_ratio": nu_fit / nu, "wall": rec["wall"],
                     "step": rec["step"], "R": R, "rho": list(sigma)})
    return {"n_rings": n_rings, "n_particles": scene.n, "h": h,
            "nu_set": scene.alpha * scene.h * scene.c / 8.0, "rows": rows}


def fig_results(config):
    """Fig. 1 analysis at every resolution of the mode, computed once per configuration.

    Kept in ``config.cache`` (cleared by ``config.clear_cache()``).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus import fig_results
    >>> res = fig_results(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> sorted(res), sorted(res[3])                  # the tiny mode's 3 and 5 rings
    ([3, 5], ['h', 'n_particles', 'n_rings', 'nu_set', 'rows'])
    >>> [r["t"] for r in res[3]["rows"]], res[3]["rows"][0]["L1"] < 0.2
    ([0.25, 0.5, 1.0], True)
    """
    key = ("annulus_fig", str(config.out), config.mode)
    if key not in config.cache:
        s = annulus_settings(config)
        times = tuple(s["fig_times"]) + tuple(s["late_times"])
        config.cache[key] = {nr: analyse_fig(config, nr, times)
                             for nr in sorted(set(s["resolution"]) | {s["fig_rings"]})}
    return config.cache[key]


def split_times(rows, fig_times):
    """``(early, late)``: the rows at the Fig. 1 times and the rows after them.

    Examples
    --------
    >>> from ringtheory.experiments.annulus import split_times
    >>> split_times([{"t": 1.0}, {"t": 2.0}, {"t": 5.0}], fig_times=(1.0, 2.0))
    ([{'t': 1.0}, {'t': 2.0}], [{'t': 5.0}])
    """
    early = [r for r in rows if any(abs(r["t"] - t) < 1e-12 for t in fig_times)]
    late = [r for r in rows if r not in early]
    return early, late


def inner_edge_onset(records, dr, threshold=BREAKUP_SCATTER, ring=0):
    """First time ring ``ring``'s rms radial scatter reaches ``threshold * dr``.

    :func:`ringtheory.thresholds.first_crossing` (``>=``, log(scatter) interpolated
    linearly in t: the growth is exponential).

    Parameters
    ----------
    records : list of dict
        ``ring_profile`` records with ``t`` and ``scatter``.
    dr : float
        Initial ring spacing.
    ring : int
        Which ring (0: the innermost).

    Returns
    -------
    float or None
        The crossing time; None if never reached.

    Examples
    --------
    >>> from ringtheory.experiments.annulus import inner_edge_onset
    >>> records = [{"t": 0.0, "scatter": [0.001, 0.0]}, {"t": 1.0, "scatter": [0.01, 0.0]},
    ...            {"t": 2.0, "scatter": [0.1, 0.001]}]
    >>> round(inner_edge_onset(records, dr=0.1), 6)        # ring 0 reaches 0.1 dr at t = 1
    1.0
    >>> inner_edge_onset(records, dr=0.1, ring=1) is None
    True
    """
    return first_crossing([r["t"] for r in records],
                          [r["scatter"][ring] / dr for r in records], threshold)


def _series_key(n_rings, smoothing, h_factor, stop, times, support, gm=1.0, dt_factor=1.0,
                stagger=True, phase_seed=None, kernel="cut"):
    # v4: records carry the particle positions at and after the break-up.  The G M, dt and
    # lattice variants are named only when they differ from the default, so that the runs
    # at G M = 1 keep their folders (and a resumed ledger its runs)
    extra = "".join((f"_gm{gm:.6g}" if gm != 1.0 else "",
                     f"_dt{dt_factor:g}" if dt_factor != 1.0 else "",
                     "_nostagger" if not stagger else "",
                     f"_phase{phase_seed}" if phase_seed is not None else "",
                     f"_{kernel}" if kernel != "cut" else ""))
    return (f"annulus_series_v4_n{n_rings}_{smoothing}_h{h_factor:g}dr_cut{support:g}h_"
            f"{stop or 'nostop'}_n{len(times)}_tmax{times[-1]:.5g}{extra}")


#: the particle positions are kept in a run's record at the first checkpoint at which
#: some ring's rms scatter reaches each of these (in dr): the break-up onset and a ring
#: scattered over a whole ring spacing (for the x-y snapshot, like the paper's Fig. 2)
SNAPSHOT_SCATTER = (BREAKUP_SCATTER, 1.0)


def _xy(state):
    # 6 decimals: positions ~ 1, the break-up scatter 0.1 dr >= 2.4e-4 at 41 rings
    return [[round(float(a), 6), round(float(b), 6)] for a, b in np.asarray(state.positions)]


def _first_rings(crossing):
    """Every ring that crosses together with the first one (ties at a sample time)."""
    got = [(t_, k) for k, t_ in enumerate(crossing) if t_ is not None]
    if not got:
        return []
    first = min(got)[0]
    return [k for t_, k in got if t_ <= first * (1 + 1e-12)]


def long_series(config, n_rings, smoothing, h_factor, stop, times, *, gm=1.0, support=None,
                dt_factor=1.0, stagger=True, phase_seed=None, kernel="cut"):
    """One long annulus run and everything ``fig1`` and ``inner_edge_onset`` read from it.

    Parameters
    ----------
    config : ringtheory.experiments.config.LedgerConfig
    n_rings : int
    smoothing : {"fixed", "adaptive"}
    h_factor : float
        h (the nominal h when adaptive) in ring spacings.
    stop : {None, "broken", "departed", "decided", "inner"}
        How the run may end early (:data:`STOP_RULES`); ``True``/``False`` mean
        ``"broken"``/None.
    times : sequence of float
        Checkpoint times (code units).
    gm : float
        G M of the central mass (nu is the printed one, so this sets the Reynolds number
        :func:`reynolds_number`); times and revolutions are about it.
    support : float, optional
        Kernel cut in units of h (default: the scene builder's, 3.5).
    dt_factor : float
        The run's fixed dt is this times the integrator's default at t = 0 (0.5: the
        time-step convergence check).
    stagger, phase_seed
        The ring lattice (:func:`make_scene`).
    kernel : {"cut", "shifted", "shifted_force"}
        The kernel at its cut (:class:`ringtheory.sph.Scene`); named in the run's key only
        when it is not the default.

    Returns
    -------
    dict
        JSON-serialisable summary: ``gm``, ``nu``, ``reynolds``, ``support``,
        ``dt_factor``, ``stagger``, ``phase_seed``, ``n_rings``, ``smoothing``, ``h_over_dr`` (None
        when adaptive), ``t``, ``l1``, ``breakup_revolutions`` (the inner-edge
        break-up: ring 0's first crossing of :data:`~ringtheory.criteria.BREAKUP_SCATTER` dr; None if none),
        ``first_breakup_revolutions`` (the first crossing by any ring), ``breakup_rings``,
        ``first_above`` (first time, code units and revolutions, that L1 reaches each of
        :data:`~ringtheory.criteria.L1_LEVELS`), ``max_gap_over_h``, ``onsets`` (each ring's crossing, in
        revolutions, at every threshold of :data:`ONSET_THRESHOLDS`), ``modes`` (the
        innermost rings' m-mode amplitudes at every sample), ``cost`` (wall and CPU
        seconds, steps, particle-steps, CPU per particle-step), ``snapshot_revolutions``
        (when the positions were kept).  ``skipped`` (a reason) instead when the scene
        builder cannot build the configuration.  ``records`` (the raw ring records) and
        ``snapshots`` (particle positions at t = 0 and at the kept checkpoints) are for
        the plots and not part of the ledger data.  ``paused`` is True when the run
        stopped short of its end only because ``config.run_budget_s`` was spent (the
        data then end at the pause; a later call with a larger budget resumes it).

    Examples
    --------
    Three fixed-h rings (h = 1.5 dr) for 0.2 revolution at r1:

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus import long_series, series_times
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> x = long_series(config, 3, "fixed", 1.5, None, series_times(0.2))
    >>> x["n_rings"], x["n_particles"], round(x["revolutions"][-1], 3), len(x["l1"])
    (3, 458, 0.2, 4)
    >>> x["breakup_revolutions"] is None                    # too short to break up
    True
    """
    stop = {True: "broken", False: None}.get(stop, stop)
    if stop not in STOP_RULES:
        raise ValueError(f"stop must be one of {STOP_RULES}, got {stop!r}")
    from ringtheory._validation import positive_scalar

    gm = positive_scalar(gm, "gm")
    dt_factor = positive_scalar(dt_factor, "dt_factor")
    base = {"n_rings": int(n_rings), "smoothing": smoothing,
            "h_over_dr": None if smoothing == "adaptive" else float(h_factor),
            "nominal_h_over_dr": float(h_factor), "stop_rule": stop}
    variant = {"gm": float(gm), "nu": ANNULUS.nu, "reynolds": reynolds_number(gm),
               "dt_factor": float(dt_factor), "stagger": bool(stagger),
               "phase_seed": phase_seed, "kernel": kernel}
    if smoothing == "adaptive" and not adaptive_supported():
        reason = ("ringtheory.sph.annulus has no 'smoothing' argument in this build, so no "
                  "adaptive-h annulus can be made")
        config.log(f"    annulus {n_rings} rings adaptive h: skipped ({reason})")
        return dict(base, skipped=reason)
    scene = make_scene(n_rings, h_factor, smoothing, gm=gm, support=support, stagger=stagger,
                       phase_seed=phase_seed, kernel=kernel)
    variant["support"] = float(scene.support)
    dr, h = scene.params["dr"], scene.h
    masses = np.bincount(np.asarray(scene.ring_index), weights=np.asarray(scene.masses))
    t_end = float(times[-1])
    dt_limits = _dt_limits(scene)
    dt = None
    if dt_factor != 1.0:
        default = min(x for x in (dt_limits["dt_orbital_t0"], dt_limits["dt_viscous_t0"])
                      if x is not None)
        dt = dt_factor * default

    def diagnose(state, earlier):
        out = ring_profile(state)
        worst = max(out["scatter"]) / dr
        kept = [thr for r in earlier for thr in r.get("xy_at", [])]
        due = [thr for thr in SNAPSHOT_SCATTER if worst >= thr and thr not in kept]
        if state.time >= t_end * (1 - 1e-12) and not any("xy" in r for r in earlier):
            due.append("end")  # no break-up by the end: keep the last state
        if due:
            out["xy"], out["xy_at"] = _xy(state), due
        return out

    def l1_of(rec):
        R = np.asarray(rec["R"])
        return _l1(R, lagrangian_profile(R, masses),
                   smoothed_exact_profile(R, rec["t"], ANNULUS.nu, 0.0))

    # the fixed runs at the main h feed the departure scaling (its L1 levels)
    reads_l1 = smoothing == "fixed" and abs(h_factor - MAIN_H) < 1e-12

    l1_seen = {}

    def _l1_at(rec):  # each sample's L1 once (the exact profile is an integral per radius)
        if rec["t"] not in l1_seen:
            l1_seen[rec["t"]] = l1_of(rec)
        return l1_seen[rec["t"]]

    def should_stop(records):
        """False to go on, else the reason (a string) that the run's end file keeps."""
        now = records[-1]["t"]
        if stop == "claims":
            readers = readers_decided(
                [r["t"] for r in records], [np.asarray(r["scatter"]) / dr for r in records],
                [_l1_at(r) for r in records] if reads_l1 else None, gm)
            return (all(readers.values()) and stop_reason(stop, now, readers, gm)) or False
        if stop in ("broken", "decided") and min(records[-1]["scatter"]) > dr:
            # every ring's scatter beyond a whole ring spacing
            return stop_reason("broken", now, gm=gm)
        if stop in ("decided", "inner"):
            worst = np.max([r["scatter"] for r in records], axis=0)
            # every ring (or, for "inner", ring 0) has crossed the largest threshold a rule reads
            if np.all((worst if stop == "decided" else worst[:1]) >= DECIDED_SCATTER * dr):
                return stop_reason(stop, now, gm=gm)
            # or ring 0 has not broken up by the onset window's end: no later sample can
            # put its break-up "after ten revolutions"
            late = now >= onset_window()[1] * revolution_r1(gm) * (1 - 1e-12)
            return bool(late and worst[0] < BREAKUP_SCATTER * dr) and stop_reason(stop, now,
                                                                                   gm=gm)
        return (stop == "departed" and l1_of(records[-1]) > DEPARTED_L1
                and stop_reason(stop, now, gm=gm))

    key = _series_key(n_rings, smoothing, h_factor, stop, times, scene.support, gm, dt_factor,
                      stagger, phase_seed, kernel)
    label = f"annulus {n_rings} rings {smoothing} h={h_factor:g}dr" + (
        f" Re={variant['reynolds']:.3g}" if gm != 1.0 else "")
    records, _ = checkpointed_series(
        config, key, lambda: scene, times, diagnose, label=label,
        stop=None if stop is None else should_stop, history=True,
        budget_s=config.run_budget_s, dt=dt)
    # short of its last checkpoint with no end written down (its stop rule or an unstable
    # dt write one): the run budget paused it, and a later call may resume it
    paused = len(records) < len(times) and not ended(config.run_dir / key)
    why = _why_it_ended(config.run_dir / key, stop, records, times, paused, gm)
    rev = revolution_r1(gm)
    t = [float(r["t"]) for r in records]
    l1, gaps = [], []
    for rec in records:
        R = np.asarray(rec["R"])
        l1.append(l1_of(rec))
        # gap over the pair's mean h (the ring means of h_i when adaptive, else the scene's h)
        hk = np.asarray(rec["h"]) if "h" in rec else np.full(R.size, h)
        gaps.append(float(np.max(np.diff(R) / (0.5 * (hk[1:] + hk[:-1])))) if R.size > 1
                    else 0.0)
    onsets = {}
    for thr in ONSET_THRESHOLDS:
        onsets[f"{thr:g}"] = [
            None if x is None else x / rev
            for x in (inner_edge_onset(records, dr, threshold=thr, ring=k)
                      for k in range(n_rings))]
    main = onsets[f"{BREAKUP_SCATTER:g}"]
    crossed = [x for x in main if x is not None]
    # the paper's horizon is the INNER-edge break-up: ring 0's crossing.  The first ring of
    # any can be an outer one answering the steady m = 6 lattice beat of the set-up (at 21
    # rings, h = dr, the outermost ring passes 0.1 dr at 0.22 rev), which would end the
    # fig1 rule long before the inner edge breaks
    breakup = main[0]
    first_breakup = min(crossed) if crossed else None
    horizon = horizon_time(breakup, gm)
    first_above = {}
    for level in L1_LEVELS:
        x = first_crossing(t, l1, level)
        i = None if x is None else int(np.searchsorted(t, x - 1e-12))
        # the sampling interval around the crossing: its resolution
        step = None if i is None else (t[i] - (t[i - 1] if i > 0 else 0.0))
        first_above[f"{level:g}"] = {"t": x, "revolutions": None if x is None else x / rev,
                                     "nu_t": None if x is None else ANNULUS.nu * x,
                                     "sample_interval_t": step}
    upto = [g for tt, g in zip(t, gaps) if tt <= horizon * (1 + 1e-12)]
    gap01 = None
    if main[0] is not None and n_rings > 1:
        i = min(int(np.searchsorted(t, main[0] * rev - 1e-12)), len(records) - 1)
        gap01 = (records[i]["R"][1] - records[i]["R"][0]) / h
        if "h" in records[i]:
            gap01 = gap01 * h / (0.5 * (records[i]["h"][0] + records[i]["h"][1]))
    # when ring 0 loses its neighbour: the first sample at which the gap from ring 0 to
    # ring 1 exceeds the double ring's 2h (section 3), over the pair's mean h
    gap01_series = []
    for rec in records:
        if n_rings < 2:
            break
        g01 = (rec["R"][1] - rec["R"][0]) / h
        if "h" in rec:
            g01 = g01 * h / (0.5 * (rec["h"][0] + rec["h"][1]))
        gap01_series.append(float(g01))
    over = [tt for tt, g in zip(t, gap01_series) if g > 2.0]
    steps, cpu = int(records[-1]["step"]), float(sum(r.get("cpu", 0.0) for r in records))
    snaps = [{"t": 0.0, "why": "start", "xy": _xy(scene)}]
    snaps += [{"t": float(r["t"]), "why": r["xy_at"], "xy": r["xy"]} for r in records
              if "xy" in r]
    return dict(
        base, **variant, paused=paused, stop_reason=why, t=t, l1=l1,
        revolutions=[x / rev for x in t],
        gap01_over_h=gap01_series,
        gap01_over_2h_revolutions=over[0] / rev if over else None,
        ring0_scatter_dr=[float(r["scatter"][0] / dr) for r in records],
        breakup_revolutions=breakup, first_breakup_revolutions=first_breakup,
        breakup_rings=_first_rings(main),
        horizon_t=horizon, reached_horizon=bool(t and t[-1] >= horizon * (1 - 1e-9)),
        first_above=first_above, gap_over_h=gaps,
        max_gap_over_h=max(upto) if upto else None, max_gap_over_h_run=max(gaps),
        gap01_over_h_at_onset=gap01, onsets=onsets,
        modes=[[[float(f"{a:.4g}") for a in ring] for ring in rec["modes"]] for rec in records],
        n_particles=int(scene.n), dr=float(dr), h=float(h), alpha=float(scene.alpha),
        c=float(scene.c), ring0_particles=int(np.sum(np.asarray(scene.ring_index) == 0)),
        ring0_radius=float(scene.ring_radii[0]),
        ring_masses=[float(m) for m in masses],
        snapshot_revolutions=[s_["t"] / rev for s_ in snaps[1:]],
        cost={"wall_s": float(records[-1]["wall"]), "cpu_s": cpu, "steps": steps,
              "end_t": t[-1], "end_revolutions": t[-1] / rev,
              "particle_steps": float(steps) * int(scene.n),
              "cpu_us_per_particle_step": 1e6 * cpu / max(float(steps) * int(scene.n), 1.0),
              "steps_per_time": steps / t[-1] if t[-1] > 0 else None, **dt_limits,
              "stopped_early": bool(stop is not None and not paused and len(records) < len(times)),
              "paused": paused,
              "ended": records[-1].get("ended")},
        records=records, snapshots=snaps, ring_index=[int(k) for k in scene.ring_index])


def _why_it_ended(folder, stop, records, times, paused, gm):
    """Why a long run ended where it did: its stop rule's reason from the end file (the
    rule's own sentence for a folder written before the rules named it), the unstable dt's,
    its pause or its last checkpoint."""
    if paused:
        return f"paused by its run budget at t = {records[-1]['t']:.4g}"
    if len(records) >= len(times):
        return f"ran to its last checkpoint (t = {records[-1]['t']:.4g})"
    end = load_json(folder / END_FILE, default={}) or {}
    if records[-1].get("ended"):
        return records[-1]["ended"]
    if end.get("reason"):
        return end["reason"]
    at = end.get("stopped_at", records[-1]["t"])
    return stop_reason(stop, at, gm=gm) if stop in _RULE_REASONS else f"stopped at t = {at:.4g}"


def _dt_limits(scene):
    """The integrator's two step limits at t = 0 (its default dt is the smaller):
    ``dt_orbital_t0`` (200 steps per orbit at the innermost particle) and
    ``dt_viscous_t0`` (DT_VISCOUS_FRACTION over the one-pass viscous rate bound)."""
    from ringtheory.sph import viscous_rate_bound
    from ringtheory.sph.stability import DT_VISCOUS_FRACTION, STEPS_PER_ORBIT

    r_min = float(np.min(np.hypot(*np.asarray(scene.positions).T)))
    bound = viscous_rate_bound(scene)
    return {"dt_orbital_t0": rotation_period(r_min, getattr(scene, "gm", 1.0)) / STEPS_PER_ORBIT,
            "dt_viscous_t0": None if bound == 0 else DT_VISCOUS_FRACTION / bound}


def _main_fixed_runs(series):
    """The fixed runs at the main h, one per ring number (the first listed), by ring number."""
    out = {}
    for x in series:
        if (not x.get("skipped") and x["smoothing"] == "fixed"
                and x["h_over_dr"] is not None and abs(x["h_over_dr"] - MAIN_H) < 1e-12):
            out.setdefault(int(x["n_rings"]), x)
    return dict(sorted(out.items()))


def departure_scaling(series, level=0.1):
    """How the departure time (L1 first >= ``level``) scales with the number of rings.

    Reads the fixed runs at the main h (:data:`MAIN_H`) of ``series`` (``data["series"]``):
    ``first_above[level]`` and its sampling interval.  A power law t_dep ~ N^p is fitted by
    least squares in log-log over the ring numbers that departed.  ``exponent_upper`` is
    ``p`` plus the sampling's resolution: each crossing is known to within half the
    sampling interval around it, so p is uncertain by up to
    2 max(interval / (2 t_dep)) / ln(N_max / N_min) -- the most favourable reading for more
    rings.

    Returns
    -------
    dict
        ``level``, ``points`` (``n_rings``, ``t``, ``revolutions``, ``sample_interval_t``
        of each departed run), ``not_departed`` (``n_rings``, ``end_t`` of runs that never
        reached the level), ``exponent`` and ``exponent_upper`` (None with fewer than two
        ring numbers).

    Examples
    --------
    Two made-up fixed runs departing after 1 and 2 revolutions at 7 and 14 rings:

    >>> from ringtheory.experiments.annulus import (annulus_particles, departure_scaling,
    ...                                                 revolution_r1)
    >>> rev = revolution_r1()
    >>> def run(n, t_dep):
    ...     return {"n_rings": n, "smoothing": "fixed", "h_over_dr": 1.5,
    ...             "n_particles": annulus_particles(n), "t": [12 * rev],
    ...             "first_above": {"0.1": {"t": t_dep, "sample_interval_t": 0.25 * rev}},
    ...             "cost": {"steps_per_time": 50.0, "cpu_us_per_particle_step": 10.0}}
    >>> s = departure_scaling([run(7, 1.0 * rev), run(14, 2.0 * rev)])
    >>> round(s["exponent"], 3), round(s["exponent_upper"], 3)      # t_dep ~ N
    (1.0, 1.361)
    """
    rev = revolution_r1()
    points, not_departed = [], []
    for n, x in _main_fixed_runs(series).items():
        fa = x["first_above"][f"{level:g}"]
        if fa["t"] is None:
            not_departed.append({"n_rings": n, "end_t": x["t"][-1] if x["t"] else None})
            continue
        points.append({"n_rings": n, "t": fa["t"], "revolutions": fa["t"] / rev,
                       "sample_interval_t": fa.get("sample_interval_t")})
    out = {"level": level, "points": points, "not_departed": not_departed,
           "exponent": None, "exponent_upper": None}
    if len(points) >= 2:
        ln_n = np.log([q["n_rings"] for q in points])
        ln_t = np.log([q["t"] for q in points])
        p = float(np.polyfit(ln_n, ln_t, 1)[0])
        rel = max((q["sample_interval_t"] or 0.0) / (2.0 * q["t"]) for q in points)
        out["exponent"] = p
        out["exponent_upper"] = p + 2.0 * rel / float(ln_n.max() - ln_n.min())
    return out


def _power(log_value):
    """exp(log_value), None beyond the float range (JSON has no infinity)."""
    return math.exp(log_value) if log_value < 700.0 else None


def remedy1_cost(series, scaling, revolutions=None):
    """What the paper's remedy 1 (more rings at h = 1.5 dr) would cost to follow the exact
    solution for ``revolutions`` (default ten) revolutions at r1, from the measured costs.

    Measured, per fixed main-h run of ``series``: CPU seconds per particle-step, steps per
    unit time and the integrator's two step limits at t = 0 (``dt_orbital_t0``,
    ``dt_viscous_t0``; its dt is the smaller, kept for the run).  At N rings: particles
    ``annulus_particles(N)`` (~ N^2); dt = min(dt_orbital, dt_viscous(N_ref) (N_ref/N)^2)
    (the viscous limit ~ h^2/nu at fixed h/dr, N_ref the largest run; without the limits
    in the data, a power law fitted to the measured steps per unit time); CPU per
    particle-step the largest run's.  The ring number that would depart only at
    ``revolutions`` follows from ``scaling`` (:func:`departure_scaling`):
    N_10 = N_ref (T_10 / t_ref)^(1/p), with p the fitted exponent and, the most
    favourable reading, its upper bound; none if p <= 0.

    Returns
    -------
    dict
        ``revolutions``, ``runs`` (``n_rings``, ``n_particles``, ``steps_per_time``,
        ``cpu_us_per_particle_step``, the step limits), ``steps_model``, ``cost``
        (``cpu_s_<N>_rings``: CPU seconds to ``revolutions`` at each run's ring number and
        at 21 and 41 rings, with ``steps_<N>_rings``), ``needed`` (for the fitted exponent
        and its upper bound: ``exponent``, ``n_rings`` and ``cpu_s``; None where unbounded
        or beyond the float range) and ``unbounded`` (True when even the upper exponent
        is <= 0; None without a scaling).

    Examples
    --------
    The made-up runs of :func:`departure_scaling` (t_dep ~ N, costing 10 us CPU a particle-step):

    >>> from ringtheory.experiments.annulus import (annulus_particles, departure_scaling,
    ...                                                 remedy1_cost, revolution_r1)
    >>> rev = revolution_r1()
    >>> def run(n, t_dep):
    ...     return {"n_rings": n, "smoothing": "fixed", "h_over_dr": 1.5,
    ...             "n_particles": annulus_particles(n), "t": [12 * rev],
    ...             "first_above": {"0.1": {"t": t_dep, "sample_interval_t": 0.25 * rev}},
    ...             "cost": {"steps_per_time": 50.0, "cpu_us_per_particle_step": 10.0}}
    >>> series = [run(7, 1.0 * rev), run(14, 2.0 * rev)]
    >>> c = remedy1_cost(series, departure_scaling(series))
    >>> [(round(x["n_rings"]), round(x["cpu_s"])) for x in c["needed"]], c["unbounded"]
    ([(70, 5600), (46, 2386)], False)
    """
    revolutions = ANNULUS.breakup_revolutions if revolutions is None else revolutions
    T = revolutions * revolution_r1()
    runs = []
    for n, x in _main_fixed_runs(series).items():
        c = x["cost"]
        if (c.get("steps_per_time") or 0) > 0 and (c.get("cpu_us_per_particle_step") or 0) > 0:
            runs.append({"n_rings": n, "n_particles": x["n_particles"],
                         "steps_per_time": c["steps_per_time"],
                         "cpu_us_per_particle_step": c["cpu_us_per_particle_step"],
                         "dt_orbital_t0": c.get("dt_orbital_t0"),
                         "dt_viscous_t0": c.get("dt_viscous_t0")})
    out = {"revolutions": revolutions, "runs": runs, "steps_model": None, "steps_exponent": None,
           "cost": {}, "needed": [], "unbounded": None}
    if not runs:
        return out
    ref = runs[-1]
    cpp = ref["cpu_us_per_particle_step"] * 1e-6
    if ref["dt_orbital_t0"] and ref["dt_viscous_t0"]:
        out["steps_model"] = (f"dt = min({ref['dt_orbital_t0']:.4g}, {ref['dt_viscous_t0']:.4g} "
                              f"({ref['n_rings']}/N)^2)")

        def log_steps(n_log):  # ln of steps per unit time at exp(n_log) rings
            visc = math.log(ref["dt_viscous_t0"]) + 2.0 * (math.log(ref["n_rings"]) - n_log)
            return -min(math.log(ref["dt_orbital_t0"]), visc)
    else:
        q = 0.0
        if len(runs) >= 2:
            q = float(np.polyfit(np.log([r["n_rings"] for r in runs]),
                                 np.log([r["steps_per_time"] for r in runs]), 1)[0])
        out["steps_exponent"] = q
        out["steps_model"] = f"steps per unit time ~ N^{q:.3g} (fitted)"

        def log_steps(n_log):
            return math.log(ref["steps_per_time"]) + q * (n_log - math.log(ref["n_rings"]))

    def log_cpu(n_log):  # ln of CPU s to T at exp(n_log) rings
        log_particles = math.log(ANNULUS.n_particles) + 2.0 * (n_log - math.log(ANNULUS.n_rings))
        return math.log(cpp) + log_particles + log_steps(n_log) + math.log(T)

    for n in sorted({r["n_rings"] for r in runs} | {21, 41}):
        out["cost"][f"cpu_s_{n}_rings"] = _power(log_cpu(math.log(n)))
        out["cost"][f"steps_{n}_rings"] = _power(log_steps(math.log(n)) + math.log(T))
    pts = {q_["n_rings"]: q_ for q_ in scaling.get("points", [])}
    if scaling.get("exponent") is not None and pts:
        n_ref = max(pts)
        t_ref = pts[n_ref]["t"]
        for p in (scaling["exponent"], scaling["exponent_upper"]):
            if p is None or p <= 0:
                out["needed"].append({"exponent": p, "n_rings": None, "cpu_s": None})
                continue
            n_log = math.log(n_ref) + math.log(T / t_ref) / p
            out["needed"].append({"exponent": p, "n_rings": _power(n_log),
                                  "cpu_s": _power(log_cpu(n_log))})
        out["unbounded"] = not (scaling["exponent_upper"] > 0)
    return out


def horizon_time(breakup_revolutions, gm=1.0):
    """The horizon of the ``fig1`` rule: the break-up or ten revolutions at r1, if earlier
    (code units, about G M = ``gm``).

    Examples
    --------
    >>> from ringtheory.experiments.annulus import horizon_time, revolution_r1
    >>> round(horizon_time(None) / revolution_r1(), 6), round(horizon_time(5.0) / revolution_r1(), 6)
    (10.0, 5.0)
    """
    rev = revolution_r1(gm)
    ten = ANNULUS.breakup_revolutions * rev
    return ten if breakup_revolutions is None else min(ten, breakup_revolutions * rev)


def onset_window():
    """``(low, high)``, in revolutions at r1: the onsets the rules count as "after ten
    revolutions" (within a factor :data:`~ringtheory.criteria.ONSET_FACTOR` of the paper's figure).

    Examples
    --------
    >>> from ringtheory.experiments.annulus import onset_window
    >>> [round(x, 3) for x in onset_window()]           # ten revolutions, a factor 1.5 either side
    [6.667, 15.0]
    """
    return (ANNULUS.breakup_revolutions / ONSET_FACTOR,
            ANNULUS.breakup_revolutions * ONSET_FACTOR)


#: the end file's reason of a run stopped early by an older rule (folders written before the
#: stop rules named why): what each rule's stop means
_RULE_REASONS = {
    "broken": "every ring's rms scatter beyond one dr",
    "departed": f"its profile departed: L1 > {DEPARTED_L1:g}",
    "decided": (f"every ring's scatter reached {DECIDED_SCATTER:g} dr (or ring 0 had not "
                "reached the break-up by the onset window's end)"),
    "inner": (f"ring 0's scatter reached {DECIDED_SCATTER:g} dr (or it had not reached the "
              "break-up by the onset window's end)"),
    "claims": "every reader decided",
}


def readers_decided(t, scatter_dr, l1=None, gm=1.0):
    """Which readers of a long run its samples so far have decided: the ``"claims"`` stop.

    Each rule that reads a run of the series, and each figure drawn from it, looks at the
    run up to a time that the run itself fixes; once every one is past it, no later sample
    can change a verdict or a number the rules read.  From the rules' own constants:

    * ``fig1`` (its per-run rule ``AGREEMENT`` over ``annulus_window``) reads L1 at every
      sample up to :func:`horizon_time`: ring 0's crossing of
      :data:`~ringtheory.criteria.BREAKUP_SCATTER` dr, or ten revolutions at r1
      (``ANNULUS.breakup_revolutions``) if earlier; decided at the first sample at or
      past it (the run has "reached" its horizon).
    * ``inner_edge_onset`` reads every ring's crossing of each of
      :data:`~ringtheory.criteria.INNER_EDGE_THRESHOLDS`: decided at a threshold once
      every ring has crossed it, or once the run is past :func:`onset_window`'s upper end
      (ten revolutions times :data:`~ringtheory.criteria.ONSET_FACTOR`) with ring 0 not
      across (a later crossing is not "after ten revolutions").
    * the departure scaling (``departure_scaling``, read by ``fig1``: the fixed runs at
      :data:`MAIN_H`; pass ``l1`` for those) reads L1's first crossing of each of
      :data:`~ringtheory.criteria.L1_LEVELS`: decided once L1 has reached the largest.
    * the figures' margin: the break-up snapshot (``annulus_breakup_xy.png``) shows the
      first sample at which some ring's scatter reaches each of :data:`SNAPSHOT_SCATTER`
      (a whole dr the last); decided once the largest is reached.  ``fig1``'s profile
      panels stop at the horizon above.

    Parameters
    ----------
    t : (k,) array
        Sample times (code units).
    scatter_dr : (k, n_rings) array
        Each ring's rms radial scatter over the initial ring spacing, at each sample.
    l1 : (k,) array, optional
        The L1 error at each sample, for a run the departure scaling reads.
    gm : float
        G M of the central mass (the revolutions at r1).

    Returns
    -------
    dict
        Reader -> why it is decided (str), or None when a later sample can still change
        what it reads.

    Examples
    --------
    Two made-up rings sampled every revolution, ring 0 breaking up first:

    >>> import numpy as np
    >>> from ringtheory.experiments.annulus import readers_decided, revolution_r1
    >>> rev = revolution_r1()
    >>> t = rev * np.arange(1.0, 10.0)
    >>> sc = np.array([[0.01, 0.01]] * 6 + [[0.2, 0.05], [0.5, 0.4], [1.2, 0.6]])
    >>> d = readers_decided(t[:7], sc[:7])
    >>> [k for k, v in d.items() if v is None]          # after 7 revolutions
    ['inner_edge_onset', 'figures']
    >>> all(readers_decided(t, sc).values())            # after 9: every reader decided
    True
    >>> readers_decided(t, sc)["fig1"][:60]
    'agreement window ended at the inner-edge break-up (ring 0 at'
    """
    t = np.asarray(t, dtype=float)
    sc = np.asarray(scatter_dr, dtype=float).reshape(len(t), -1)
    rev = revolution_r1(gm)
    now = t[-1]
    worst = sc.max(axis=0)
    out = {}
    b = first_crossing(t, sc[:, 0], BREAKUP_SCATTER)
    horizon = horizon_time(None if b is None else b / rev, gm)
    if now >= horizon * (1 - 1e-9):
        out["fig1"] = ("agreement window ended at "
                       + (f"the inner-edge break-up (ring 0 at {BREAKUP_SCATTER:g} dr, t = "
                          f"{horizon:.4g}, {horizon / rev:.2f} rev)" if b is not None
                          and b <= horizon * (1 + 1e-12) else
                          f"{ANNULUS.breakup_revolutions:g} revolutions at r1 (t = {horizon:.4g})"))
    else:
        out["fig1"] = None
    late = now >= onset_window()[1] * rev * (1 - 1e-12)
    why = []
    for thr in INNER_EDGE_THRESHOLDS:
        if np.all(worst >= thr):
            last = max(first_crossing(t, sc[:, k], thr) for k in range(sc.shape[1]))
            why.append(f"{thr:g} dr crossed by every ring (the last at {last / rev:.2f} rev)")
        elif late and worst[0] < thr:
            why.append(f"ring 0 not at {thr:g} dr by the onset window's end "
                       f"({onset_window()[1]:g} rev)")
        else:
            why = None
            break
    out["inner_edge_onset"] = None if why is None else "; ".join(why)
    if l1 is not None:
        top = max(L1_LEVELS)
        x = first_crossing(t, np.asarray(l1, dtype=float), top)
        out["departure_scaling"] = (None if x is None else
                                    "L1 past " + " and ".join(f"{v:g}" for v in L1_LEVELS)
                                    + f" (past {top:g} at {x / rev:.2f} rev)")
    snap = max(SNAPSHOT_SCATTER)
    hit = np.flatnonzero(sc.max(axis=1) >= snap)
    out["figures"] = (None if hit.size == 0 else
                      f"break-up snapshot at {snap:g} dr kept ({t[hit[0]] / rev:.2f} rev)")
    return out


def stop_reason(stop, decided_at=None, readers=None, gm=1.0):
    """The sentence a run's end file keeps for why ``stop`` ended it (``readers``: the
    ``"claims"`` rule's :func:`readers_decided`, ``decided_at``: the sample time).

    Examples
    --------
    >>> from ringtheory.experiments.annulus import stop_reason
    >>> stop_reason("broken")
    "every ring's rms scatter beyond one dr"
    >>> stop_reason("claims", 10.0, {"fig1": "window ended", "figures": "snapshot kept"})
    'every reader decided at t = 10 (2.22 rev): fig1: window ended; figures: snapshot kept'
    """
    text = _RULE_REASONS[stop]
    if decided_at is not None:
        text += f" at t = {decided_at:.4g} ({decided_at / revolution_r1(gm):.2f} rev)"
    if readers:
        text += ": " + "; ".join(f"{k}: {v}" for k, v in readers.items())
    return text


def annulus_series(config):
    """Every long run of the mode (:func:`annulus_settings` ``series``), computed once.

    Kept in ``config.cache``.

    Examples
    --------
    The tiny mode's three runs (about 3 s):

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus import annulus_series
    >>> series = annulus_series(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> [(x["n_rings"], x["smoothing"], x["stop_rule"]) for x in series]
    [(3, 'fixed', 'claims'), (3, 'adaptive', 'claims'), (4, 'fixed', 'departed')]
    """
    # claims_stop too: the same configuration object switched gets the other runs
    key = ("annulus_series", str(config.out), config.mode, config.claims_stop)
    if key not in config.cache:
        s = annulus_settings(config)
        config.cache[key] = [long_series(config, *cfg, s["series_times"]) for cfg in s["series"]]
    return config.cache[key]


def series_data(series):
    """The ledger data of the runs: every field but the raw records and the positions.

    Examples
    --------
    >>> from ringtheory.experiments.annulus import series_data
    >>> series_data([{"n_rings": 3, "records": [{"t": 0.0}], "snapshots": [], "ring_index": [0]}])
    [{'n_rings': 3}]
    """
    return [{k: v for k, v in x.items() if k not in ("records", "snapshots", "ring_index")}
            for x in series]


def breakup_pattern(crossing, first_rings):
    """Describe, from the data, how the break-up runs across the rings.

    Parameters
    ----------
    crossing : sequence of float or None
        Crossing time of each ring, innermost first (None: never crossed).
    first_rings : sequence of int
        The rings that cross first (more than one when they tie at a sample).

    Returns
    -------
    str
        One of "marches outward from the inner edge", "marches inward from the outer
        edge", "both edges before the middle", "no order across the rings", or
        "not every ring broke up".

    Examples
    --------
    >>> from ringtheory.experiments.annulus import breakup_pattern
    >>> breakup_pattern([1.0, 2.0, 3.0, 4.0], first_rings=[0])
    'marches outward from the inner edge'
    >>> breakup_pattern([1.0, 3.0, 3.0, 1.5], first_rings=[0])
    'both edges before the middle'
    >>> breakup_pattern([1.0, None, 3.0], first_rings=[0])
    'not every ring broke up'
    """
    from scipy.stats import spearmanr

    t = [x for x in crossing if x is not None]
    n = len(crossing)
    if len(t) < n or n < 3:
        return "not every ring broke up" if len(t) < n else "too few rings to order"
    rho = spearmanr(np.arange(n), t).statistic
    # |rho| >= 0.8: the crossing times follow the ring order closely (a few local
    # inversions allowed); the edges-first case is told by the first rings
    if rho >= 0.8 and 0 in first_rings:
        return "marches outward from the inner edge"
    if rho <= -0.8 and n - 1 in first_rings:
        return "marches inward from the outer edge"
    mid = float(np.median(t))
    if crossing[0] < mid and crossing[-1] < mid:
        return "both edges before the middle"
    return "no order across the rings"


def _alone(config):
    return {"series": series_data(annulus_series(config)), "fig": fig_results(config)}


def main(argv=None):
    """Run the long runs and the Fig. 1 analysis alone (``python -m ringtheory.experiments.annulus
    --help``); returns the exit code."""
    from ringtheory.experiments._cli import run_alone

    return run_alone(argv, name="annulus", doc=__doc__, compute=_alone)


if __name__ == "__main__":
    raise SystemExit(main())
