"""The spreading annulus of section 1: runs, profiles, fits and break-up times (no plots, no verdicts).

Scene: ``ringtheory.sph.annulus`` (concentric rings of uniform number
density, masses proportional to eq. (1), Keplerian plus Pringle's v_r,
``h`` = ring spacing, ``c = 8 nu / (alpha h)``), with the Fig. 1 parameters
of :data:`ringtheory.paper_setup.ANNULUS`.  Exact solution:
``ringtheory.spreading.surface_density`` (the paper's Green's-function
integral).

SPH profile.  The rings stay thin and move radially as wholes, so a binned
histogram of particle masses is a comb.  The "heavy points" of Fig. 1 are the
rings' Lagrangian surface density ``Sigma_k = M_k / (2 pi R_k dR_k)`` (ring mass
over the area between the midpoints to its neighbours, ``dR_k`` from
``numpy.gradient`` of the mean radii R_k), which needs no kernel.  The SPH
summation density ``rho_i = sum_j m_j W_ij`` (in 2D SPH, rho is Sigma) is
recorded too and its L1 error reported beside: it is the profile smoothed by
the kernel and, once neighbouring rings are more than ~2h apart, it measures a
ring's own line density rather than Sigma.

Effective viscosity.  At each Fig. 1 time nu_eff is fitted (least squares on
the Lagrangian ring profile, bounded scalar search in log nu) with the exact
solution as the model, and compared with the nu = alpha h c / 8 that the scene
was built with.

Resolution.  Particle number scales as ``22420 (n_rings/21)^2`` (uniform
number density, as in the paper).  Quick mode: Fig. 1 at 11 rings, the
resolution study at 5, 7, 11 rings and the break-up run at 7 rings; ``--full``:
21 rings (the paper's 22,420 particles), resolution 11, 21, 41.

The analysis of the Fig. 1 runs is kept for the process in the ledger
configuration's cache (``config.cache``), which the claims ``fig1`` and
``nu_alpha_h_c_over_8`` share.
"""
from __future__ import annotations

import math

import numpy as np

from ringtheory.claims._runs import checkpointed_series
from ringtheory.model import rotation_period
from ringtheory.paper_setup import ANNULUS
from ringtheory.thresholds import first_crossing

__all__ = [
    "BREAKUP_SCATTER",
    "annulus_particles",
    "annulus_settings",
    "breakup_pattern",
    "breakup_variant",
    "fig_results",
    "fit_effective_nu",
    "h_study",
    "inner_edge_onset",
    "lagrangian_profile",
    "make_scene",
    "revolution_r1",
    "ring_profile",
    "smoothed_exact_profile",
    "split_times",
]

#: inner ring "breaks up" when its rms radial scatter exceeds this fraction of the
#: initial ring spacing dr (the rings are then visibly no longer circles: a tenth of
#: the distance to the neighbouring ring)
BREAKUP_SCATTER = 0.1


def annulus_particles(n_rings):
    """Particle number at the paper's number density: ``22420 (n_rings/21)^2``."""
    return int(round(ANNULUS.n_particles * (n_rings / ANNULUS.n_rings) ** 2))


def revolution_r1():
    """Rotation period at r1 = 0.8 (code units)."""
    return rotation_period(ANNULUS.r1)


def annulus_settings(config):
    """Resolutions, times and run lengths for the configuration's mode."""
    rev = revolution_r1()
    if config.tiny:
        return {"fig_rings": 3, "fig_times": (0.25, 0.5), "late_times": (1.0,),
                "resolution": (3, 5),
                "breakup_rings": 3, "breakup_h": (1.0,),
                "breakup_times": tuple(rev * np.arange(0.5, 2.01, 0.5))}
    if config.full:
        return {"fig_rings": 21, "fig_times": (0.25, 0.5, 1.0), "late_times": (2.0, 4.0),
                "resolution": (11, 21, 41), "h_study_rings": 21, "h_study": (1.0, 2.0, 3.0),
                "breakup_rings": 21, "breakup_h": (1.0, 2.0),
                "breakup_times": tuple(rev * np.arange(0.25, 15.01, 0.25))}
    return {"fig_rings": 11, "fig_times": (0.25, 0.5, 1.0), "late_times": (2.0, 4.0),
            "resolution": (5, 7, 11), "h_study_rings": 7, "h_study": (1.0, 2.0, 3.0),
            "breakup_rings": 7, "breakup_h": (1.0, 2.0),
            "breakup_times": tuple(rev * np.arange(0.25, 15.01, 0.25))}


def make_scene(n_rings, h_factor=1.0):
    """The paper's annulus at ``n_rings`` rings, ``h = h_factor`` ring spacings."""
    from ringtheory.sph import annulus

    dr = (ANNULUS.r2 - ANNULUS.r1) / n_rings
    return annulus(n_rings, annulus_particles(n_rings), r1=ANNULUS.r1, r2=ANNULUS.r2,
                   r0=ANNULUS.r0, l=ANNULUS.l, nu=ANNULUS.nu, h=h_factor * dr)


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
        ring about its mean radius, ``ecc`` (n_rings,) rms eccentricity.
    """
    from ringtheory.sph import build_pairs, eccentricities, summation_density

    sc = state.scene
    x = np.asarray(state.positions)
    rho = state.density
    if rho is None:
        rho = summation_density(x, state.masses, build_pairs(x, sc.support * sc.h, 0.0), sc.h,
                                sc.support)
    r = np.hypot(x[:, 0], x[:, 1])
    e = eccentricities(state)
    idx = np.asarray(sc.ring_index)
    nr = len(sc.ring_radii)
    out = {key: [] for key in ("R", "rho", "rho_std", "scatter", "ecc")}
    for k in range(nr):
        sel = idx == k
        rk = r[sel]
        out["R"].append(float(rk.mean()))
        out["rho"].append(float(np.mean(rho[sel])))
        out["rho_std"].append(float(np.std(rho[sel])))
        out["scatter"].append(float(np.sqrt(np.mean((rk - rk.mean()) ** 2))))
        out["ecc"].append(float(np.sqrt(np.mean(e[sel] ** 2))))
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


def _fig_series(config, n_rings, times, h_factor=1.0):
    key = (f"annulus_fig_n{n_rings}" + ("" if h_factor == 1.0 else f"_h{h_factor:g}dr")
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
    """
    R = np.asarray(R, float)
    if R.size < 2:
        raise ValueError("R must hold at least two rings")
    return np.asarray(ring_masses, float) / (2.0 * math.pi * R * np.gradient(R))


def analyse_fig(config, n_rings, times, h_factor=1.0):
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
    """
    key = ("annulus_fig", str(config.out), config.mode)
    if key not in config.cache:
        s = annulus_settings(config)
        times = tuple(s["fig_times"]) + tuple(s["late_times"])
        config.cache[key] = {nr: analyse_fig(config, nr, times)
                             for nr in sorted(set(s["resolution"]) | {s["fig_rings"]})}
    return config.cache[key]


def h_study(config):
    """Fig. 1 errors at one resolution for several h / dr (the paper states no h)."""
    s = annulus_settings(config)
    nr = s.get("h_study_rings")
    if not nr:
        return {}
    times = tuple(s["fig_times"]) + tuple(s["late_times"])
    return {f: analyse_fig(config, nr, times, f) for f in s["h_study"]}


def split_times(rows, fig_times):
    """``(early, late)``: the rows at the Fig. 1 times and the rows after them."""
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
    """
    return first_crossing([r["t"] for r in records],
                          [r["scatter"][ring] / dr for r in records], threshold)


def breakup_variant(config, nr, h_factor, times):
    """One break-up run: crossing times of every ring (revolutions at r1) and the gap."""
    scene = make_scene(nr, h_factor)
    dr = scene.params["dr"]

    def all_broken(records):  # every ring's scatter beyond a whole ring spacing
        return min(records[-1]["scatter"]) > dr

    records, _ = checkpointed_series(
        config, f"annulus_breakup_n{nr}_h{h_factor:g}dr_tmax{times[-1]:.4g}",
        lambda: scene, times, ring_profile, label=f"annulus break-up {nr} rings h={h_factor:g}dr",
        stop=all_broken)
    rev = revolution_r1()
    onset = inner_edge_onset(records, dr)
    first = [inner_edge_onset(records, dr, ring=k) for k in range(nr)]
    crossing = [(t_, k) for k, t_ in enumerate(first) if t_ is not None]
    first_ring = min(crossing)[1] if crossing else None
    # every ring that crosses together with the first one (ties at a sample time)
    first_rings = ([k for t_, k in crossing if t_ <= min(crossing)[0] * (1 + 1e-12)]
                   if crossing else [])
    gap_at = None
    if onset is not None and nr > 1:
        i = min(int(np.searchsorted([r["t"] for r in records], onset)), len(records) - 1)
        gap_at = (records[i]["R"][1] - records[i]["R"][0]) / scene.h
    return {"h_factor": h_factor, "n_particles": scene.n, "dr": dr, "h": scene.h,
            "records": records, "onset": onset,
            "onset_revolutions": None if onset is None else onset / rev,
            "crossing_revolutions": [None if t_ is None else t_ / rev for t_ in first],
            "first_ring": first_ring, "first_rings": first_rings, "gap_over_h": gap_at,
            "first_sample_revolutions": records[0]["t"] / rev,
            "t_run": records[-1]["t"]}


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
