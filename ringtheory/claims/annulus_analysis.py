"""The spreading annulus of section 1: runs, profiles, fits and break-up times (no plots, no verdicts).

Scene: ``ringtheory.sph.annulus`` (concentric rings of uniform number
density, masses proportional to eq. (1), Keplerian plus Pringle's v_r,
``h = 1.5 dr`` (:data:`MAIN_H`, the scene's default; 1 and 2 dr and an adaptive
h as variants), ``c = 8 nu / (alpha h)``), with the Fig. 1 parameters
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

Long runs (:func:`long_series`).  ``fig1`` and ``inner_edge_onset`` read the
same runs: 12 revolutions at r1 for the main h (sampled every 0.05
revolutions to one revolution, then every 0.25), the variants until every ring
has broken up.  Quick mode: 7 rings; ``--full``: 21 rings (the paper's 22,420
particles) and 41.

Resolution.  Particle number scales as ``22420 (n_rings/21)^2`` (uniform
number density, as in the paper).  The short runs behind the nu fit and the
resolution study (t <= 4): 5, 7, 11 rings in quick mode (the fit at 11),
11, 21, 41 in ``--full``.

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
    "L1_LEVELS",
    "MAIN_H",
    "ONSET_THRESHOLDS",
    "adaptive_supported",
    "annulus_series",
    "fig_results",
    "fit_effective_nu",
    "horizon_time",
    "inner_edge_onset",
    "lagrangian_profile",
    "long_series",
    "make_scene",
    "revolution_r1",
    "ring_profile",
    "series_data",
    "series_times",
    "smoothed_exact_profile",
    "split_times",
]

#: inner ring "breaks up" when its rms radial scatter exceeds this fraction of the
#: initial ring spacing dr (the rings are then visibly no longer circles: a tenth of
#: the distance to the neighbouring ring)
BREAKUP_SCATTER = 0.1
#: thresholds (in dr) at which every ring's onset is reported: below ~0.05 dr the steady
#: m = 6 lattice response of the ring set-up can already cross, at 1 dr the ring is gone
ONSET_THRESHOLDS = (0.03, 0.1, 0.3, 1.0)
#: L1 levels whose first crossing is reported (the fig1 tolerance, and twice it)
L1_LEVELS = (0.05, 0.1)


def annulus_particles(n_rings):
    """Particle number at the paper's number density: ``22420 (n_rings/21)^2``."""
    return int(round(ANNULUS.n_particles * (n_rings / ANNULUS.n_rings) ** 2))


def revolution_r1():
    """Rotation period at r1 = 0.8 (code units)."""
    return rotation_period(ANNULUS.r1)


def series_times(revolutions, dense_until=1.0, dense_step=0.05, step=0.25):
    """Checkpoint times (code units): every ``dense_step`` revolutions at r1 up to
    ``dense_until``, then every ``step`` to ``revolutions``.

    Dense early because the fixed-h profile departs within the first revolution (the
    L1 error goes from ~0.02 to ~0.15 between 0.2 and 0.45 revolutions).
    """
    rev = revolution_r1()
    dense = np.arange(1, int(round(dense_until / dense_step)) + 1) * dense_step
    late = dense_until + np.arange(1, int(round((revolutions - dense_until) / step)) + 1) * step
    x = np.concatenate([dense[dense <= revolutions + 1e-12], late])
    return tuple(float(v) for v in rev * x)


def annulus_settings(config):
    """Resolutions, times and run lengths for the configuration's mode.

    ``series`` lists the long runs that feed ``fig1`` and ``inner_edge_onset``: each
    is ``(n_rings, smoothing, h_factor, stop_when_broken)``; h is ``h_factor`` ring
    spacings (nominal h of the adaptive runs).  The main run, h = 1.5 dr without the
    stop rule, reaches ``series_revolutions`` (12 revolutions at r1: the paper's ten,
    and room to see a break-up shortly after them); the others stop once every ring's
    scatter exceeds one dr (the annulus is no longer rings, the rule's horizon
    min(break-up, ten revolutions) is behind them).
    """
    if config.tiny:
        return {"fig_rings": 3, "fig_times": (0.25, 0.5), "late_times": (1.0,),
                "resolution": (3, 5),
                "series": ((3, "fixed", 1.5, False), (3, "adaptive", 1.5, True)),
                "series_times": series_times(0.5, dense_until=0.2, dense_step=0.05, step=0.1)}
    if config.full:
        return {"fig_rings": 21, "fig_times": (0.25, 0.5, 1.0), "late_times": (2.0, 4.0),
                "resolution": (11, 21, 41),
                "series": ((21, "fixed", 1.5, False), (21, "adaptive", 1.5, True),
                           (21, "fixed", 1.0, True), (21, "fixed", 2.0, True),
                           (41, "fixed", 1.5, True), (41, "adaptive", 1.5, True)),
                "series_times": series_times(12.0)}
    return {"fig_rings": 11, "fig_times": (0.25, 0.5, 1.0), "late_times": (2.0, 4.0),
            "resolution": (5, 7, 11),
            "series": ((7, "fixed", 1.5, False), (7, "adaptive", 1.5, True),
                       (7, "fixed", 1.0, True), (7, "fixed", 2.0, True)),
            "series_times": series_times(12.0)}


#: the main smoothing length, in ring spacings: the scene's default.  At t = 0 the SPH
#: viscous torque on the interior rings is 0.98-1.06 of the continuum torque at 1.5 dr,
#: against 0.87-0.90 at h = dr (spacing-limited) and 1.00-1.14 at 2 dr (smoothing over
#: h/l); measured in tests/test_sph_scenes.py and the ``ringtheory.sph.annulus`` docstring
MAIN_H = 1.5

#: number of innermost rings whose azimuthal m-mode amplitudes are recorded
MODE_RINGS = 3
#: highest azimuthal mode number recorded
MODE_MAX = 32


def adaptive_supported():
    """True when :func:`ringtheory.sph.annulus` accepts ``smoothing="adaptive"``."""
    import inspect

    from ringtheory.sph import annulus

    return "smoothing" in inspect.signature(annulus).parameters


def make_scene(n_rings, h_factor=MAIN_H, smoothing="fixed"):
    """The paper's annulus at ``n_rings`` rings, ``h = h_factor`` ring spacings.

    ``smoothing="adaptive"`` asks the scene builder for per-particle h (nominal
    ``h_factor dr``); :func:`adaptive_supported` says whether it can.
    """
    from ringtheory.sph import annulus

    if smoothing not in ("fixed", "adaptive"):
        raise ValueError(f"smoothing must be 'fixed' or 'adaptive', got {smoothing!r}")
    dr = (ANNULUS.r2 - ANNULUS.r1) / n_rings
    kw = {} if smoothing == "fixed" else {"smoothing": "adaptive"}
    return annulus(n_rings, annulus_particles(n_rings), r1=ANNULUS.r1, r2=ANNULUS.r2,
                   r0=ANNULUS.r0, l=ANNULUS.l, nu=ANNULUS.nu, h=h_factor * dr, **kw)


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
    out = {key: [] for key in ("R", "rho", "rho_std", "scatter", "ecc", "modes")}
    for k in range(nr):
        sel = idx == k
        rk = r[sel]
        if k < MODE_RINGS:
            d = (rk - rk.mean()) / dr
            amp = 2.0 / d.size * np.abs(np.exp(-1j * np.outer(m, phi[sel])) @ d)
            out["modes"].append([float(a) for a in amp])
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
    """
    key = ("annulus_fig", str(config.out), config.mode)
    if key not in config.cache:
        s = annulus_settings(config)
        times = tuple(s["fig_times"]) + tuple(s["late_times"])
        config.cache[key] = {nr: analyse_fig(config, nr, times)
                             for nr in sorted(set(s["resolution"]) | {s["fig_rings"]})}
    return config.cache[key]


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


def _series_key(n_rings, smoothing, h_factor, stop_when_broken, times, support):
    # v3: records carry the m-mode amplitudes, the CPU time of each segment, ring h
    return (f"annulus_series_v3_n{n_rings}_{smoothing}_h{h_factor:g}dr_cut{support:g}h_"
            f"{'stop' if stop_when_broken else 'nostop'}_n{len(times)}_tmax{times[-1]:.5g}")


def _first_rings(crossing):
    """Every ring that crosses together with the first one (ties at a sample time)."""
    got = [(t_, k) for k, t_ in enumerate(crossing) if t_ is not None]
    if not got:
        return []
    first = min(got)[0]
    return [k for t_, k in got if t_ <= first * (1 + 1e-12)]


def long_series(config, n_rings, smoothing, h_factor, stop_when_broken, times):
    """One long annulus run and everything ``fig1`` and ``inner_edge_onset`` read from it.

    Parameters
    ----------
    config : ringtheory.claims.LedgerConfig
    n_rings : int
    smoothing : {"fixed", "adaptive"}
    h_factor : float
        h (the nominal h when adaptive) in ring spacings.
    stop_when_broken : bool
        End the run once every ring's rms scatter exceeds one dr.
    times : sequence of float
        Checkpoint times (code units).

    Returns
    -------
    dict
        JSON-serialisable summary: ``n_rings``, ``smoothing``, ``h_over_dr`` (None
        when adaptive), ``t``, ``l1``, ``breakup_revolutions`` (first crossing of
        :data:`BREAKUP_SCATTER` dr by any ring; None if none), ``breakup_rings``,
        ``first_above`` (first time, code units and revolutions, that L1 reaches each of
        :data:`L1_LEVELS`), ``max_gap_over_h``, ``onsets`` (each ring's crossing, in
        revolutions, at every threshold of :data:`ONSET_THRESHOLDS`), ``modes`` (the
        innermost rings' m-mode amplitudes at every sample), ``cost`` (wall and CPU
        seconds, steps).  ``skipped`` (a reason) instead when the scene builder cannot
        build the configuration.  ``records`` (the raw ring records) is for the plots
        and not part of the ledger data.
    """
    import time as _time

    base = {"n_rings": int(n_rings), "smoothing": smoothing,
            "h_over_dr": None if smoothing == "adaptive" else float(h_factor),
            "nominal_h_over_dr": float(h_factor), "stop_when_broken": bool(stop_when_broken)}
    if smoothing == "adaptive" and not adaptive_supported():
        reason = ("ringtheory.sph.annulus has no 'smoothing' argument in this build, so no "
                  "adaptive-h annulus can be made")
        config.log(f"    annulus {n_rings} rings adaptive h: skipped ({reason})")
        return dict(base, skipped=reason)
    scene = make_scene(n_rings, h_factor, smoothing)
    dr, h = scene.params["dr"], scene.h
    clock = {"last": _time.process_time()}

    def diagnose(state):
        out = ring_profile(state)
        now = _time.process_time()  # CPU of this process (every thread) since the last record
        out["cpu"] = now - clock["last"]
        clock["last"] = now
        return out

    def all_broken(records):  # every ring's scatter beyond a whole ring spacing
        return min(records[-1]["scatter"]) > dr

    records, _ = checkpointed_series(
        config, _series_key(n_rings, smoothing, h_factor, stop_when_broken, times, scene.support),
        lambda: scene, times, diagnose,
        label=f"annulus {n_rings} rings {smoothing} h={h_factor:g}dr",
        stop=all_broken if stop_when_broken else None)
    rev = revolution_r1()
    masses = np.bincount(np.asarray(scene.ring_index), weights=np.asarray(scene.masses))
    t = [float(r["t"]) for r in records]
    l1, gaps = [], []
    for rec in records:
        R = np.asarray(rec["R"])
        sigma = lagrangian_profile(R, masses)
        l1.append(_l1(R, sigma, smoothed_exact_profile(R, rec["t"], ANNULUS.nu, 0.0)))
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
    breakup = min(crossed) if crossed else None
    horizon = horizon_time(breakup)
    first_above = {}
    for level in L1_LEVELS:
        x = first_crossing(t, l1, level)
        first_above[f"{level:g}"] = {"t": x, "revolutions": None if x is None else x / rev}
    upto = [g for tt, g in zip(t, gaps) if tt <= horizon * (1 + 1e-12)]
    gap01 = None
    if main[0] is not None and n_rings > 1:
        i = min(int(np.searchsorted(t, main[0] * rev - 1e-12)), len(records) - 1)
        gap01 = (records[i]["R"][1] - records[i]["R"][0]) / h
        if "h" in records[i]:
            gap01 = gap01 * h / (0.5 * (records[i]["h"][0] + records[i]["h"][1]))
    return dict(
        base, t=t, l1=l1, revolutions=[x / rev for x in t],
        breakup_revolutions=breakup, breakup_rings=_first_rings(main),
        horizon_t=horizon, reached_horizon=bool(t and t[-1] >= horizon * (1 - 1e-9)),
        first_above=first_above, gap_over_h=gaps,
        max_gap_over_h=max(upto) if upto else None, max_gap_over_h_run=max(gaps),
        gap01_over_h_at_onset=gap01, onsets=onsets,
        modes=[[[float(f"{a:.4g}") for a in ring] for ring in rec["modes"]] for rec in records],
        n_particles=int(scene.n), dr=float(dr), h=float(h),
        ring_masses=[float(m) for m in masses],
        cost={"wall_s": float(records[-1]["wall"]),
              "cpu_s": float(sum(r.get("cpu", 0.0) for r in records)),
              "steps": int(records[-1]["step"]), "end_t": t[-1], "end_revolutions": t[-1] / rev,
              "stopped_early": bool(stop_when_broken and len(records) < len(times))},
        records=records)


def horizon_time(breakup_revolutions):
    """The horizon of the ``fig1`` rule: the break-up or ten revolutions at r1, if earlier."""
    rev = revolution_r1()
    ten = ANNULUS.breakup_revolutions * rev
    return ten if breakup_revolutions is None else min(ten, breakup_revolutions * rev)


def annulus_series(config):
    """Every long run of the mode (:func:`annulus_settings` ``series``), computed once.

    Kept in ``config.cache``.
    """
    key = ("annulus_series", str(config.out), config.mode)
    if key not in config.cache:
        s = annulus_settings(config)
        config.cache[key] = [long_series(config, *cfg, s["series_times"]) for cfg in s["series"]]
    return config.cache[key]


def series_data(series):
    """The ledger data of the runs: every field but the raw records."""
    return [{k: v for k, v in x.items() if k != "records"} for x in series]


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
