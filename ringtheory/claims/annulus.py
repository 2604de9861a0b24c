"""The spreading annulus of section 1: Fig. 1, nu = alpha h c / 8, the inner-edge break-up.

Scene: ``ringtheory.sph.annulus`` (concentric rings of uniform number
density, masses proportional to eq. (1), Keplerian plus Pringle's v_r,
``h`` = ring spacing, ``c = 8 nu / (alpha h)``).  Exact solution:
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
"""
from __future__ import annotations

import math

import numpy as np

from ringtheory.claims import Claim
from ringtheory.claims._runs import checkpointed_series

__all__ = [
    "PAPER_ANNULUS",
    "annulus_settings",
    "annulus_particles",
    "ring_profile",
    "smoothed_exact_profile",
    "fit_effective_nu",
    "inner_edge_onset",
    "claim_fig1",
    "claim_nu",
    "claim_inner_edge_onset",
]

#: Fig. 1 caption and section 1
PAPER_ANNULUS = {"r1": 0.80, "r0": 0.85, "r2": 0.90, "l": 0.025, "nu": 2.5e-4,
                 "n_rings": 21, "n_particles": 22420}

#: inner ring "breaks up" when its rms radial scatter exceeds this fraction of the
#: initial ring spacing dr (the rings are then visibly no longer circles: a tenth of
#: the distance to the neighbouring ring)
BREAKUP_SCATTER = 0.1


def annulus_particles(n_rings):
    """Particle number at the paper's number density: ``22420 (n_rings/21)^2``."""
    return int(round(PAPER_ANNULUS["n_particles"] * (n_rings / PAPER_ANNULUS["n_rings"]) ** 2))


def revolution_r1():
    """Rotation period at r1 = 0.8 (code units)."""
    return 2.0 * math.pi * PAPER_ANNULUS["r1"] ** 1.5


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


def _make_scene(n_rings, h_factor=1.0):
    from ringtheory.sph import annulus

    p = PAPER_ANNULUS
    dr = (p["r2"] - p["r1"]) / n_rings
    return annulus(n_rings, annulus_particles(n_rings), r1=p["r1"], r2=p["r2"], r0=p["r0"],
                   l=p["l"], nu=p["nu"], h=h_factor * dr)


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
    from ringtheory.sph import eccentricities, summation_density
    from ringtheory.sph import build_pairs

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

    p = PAPER_ANNULUS
    r = np.asarray(r, dtype=float)
    kw = dict(nu=nu, r0=p["r0"], l=p["l"], r1=p["r1"], r2=p["r2"])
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
    return checkpointed_series(config, key, lambda: _make_scene(n_rings, h_factor), times,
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


def _analyse_fig(config, n_rings, times, h_factor=1.0):
    """L1 errors and nu fits of one resolution at the Fig. 1 (and late) times."""
    records, _ = _fig_series(config, n_rings, times, h_factor)
    scene = _make_scene(n_rings, h_factor)
    h, nu = scene.h, PAPER_ANNULUS["nu"]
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


_CACHE = {}


def _fig_results(config):
    key = (str(config.out), config.mode)
    if key not in _CACHE:
        s = annulus_settings(config)
        res = {}
        times = tuple(s["fig_times"]) + tuple(s["late_times"])
        for nr in sorted(set(s["resolution"]) | {s["fig_rings"]}):
            res[nr] = _analyse_fig(config, nr, times)
        _CACHE[key] = res
    return _CACHE[key]


def _h_study(config):
    """Fig. 1 errors at one resolution for several h / dr (the paper states no h)."""
    s = annulus_settings(config)
    nr = s.get("h_study_rings")
    if not nr:
        return {}
    times = tuple(s["fig_times"]) + tuple(s["late_times"])
    return {f: _analyse_fig(config, nr, times, f) for f in s["h_study"]}


def _plot_fig1(config, result, times):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p = PAPER_ANNULUS
    fig, ax = plt.subplots(figsize=(7, 4.5))
    r = np.linspace(0.70, 1.00, 600)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(times) + 1))
    ax.plot(r, smoothed_exact_profile(r, 1e-9, p["nu"], 0.0), color=colors[0], lw=1,
            label="t = 0 (eq. 1)")
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(result["rows"]) + 1))
    for row, col in zip(result["rows"], colors[1:]):
        late = not any(abs(row["t"] - t) < 1e-12 for t in times)
        ax.plot(r, smoothed_exact_profile(r, row["t"], p["nu"], 0.0), color=col, lw=1.2,
                ls="--" if late else "-")
        ax.plot(row["R"], row["rho"], "o", color=col, ms=4, mfc="none" if late else col,
                label=f"t = {row['t']:g}: L1 = {row['L1']:.3f}" + (" (rings > 2h apart)"
                                                                    if late else ""))
    ax.set_xlabel("r")
    ax.set_ylabel("Sigma")
    ax.set_title(f"Fig. 1: {result['n_rings']} rings, {result['n_particles']} particles; "
                 "lines exact, points SPH")
    ax.legend(fontsize=8)
    name = "fig1_annulus.png"
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


def _plot_resolution(config, results, s):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    cost = [results[n]["rows"][-1]["wall"] for n in sorted(results)]
    err = [np.mean([row["L1"] for row in _split(results[n]["rows"], s["fig_times"])[0]])
           for n in sorted(results)]
    ax.loglog(cost, err, "o-")
    for n, c_, e_ in zip(sorted(results), cost, err):
        ax.annotate(f"{n} rings ({results[n]['n_particles']} particles)", (c_, e_), fontsize=8)
    ax.set_xlabel("wall time of the run [s]")
    ax.set_ylabel("mean L1 error over the Fig. 1 times")
    ax.set_title("Annulus resolution study: cost against error")
    name = "annulus_resolution.png"
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


def _split(rows, fig_times):
    early = [r for r in rows if any(abs(r["t"] - t) < 1e-12 for t in fig_times)]
    late = [r for r in rows if r not in early]
    return early, late


def claim_fig1(config):
    """``fig1``: SPH spreading of the Gaussian annulus agrees with the exact solution."""
    s = annulus_settings(config)
    results = _fig_results(config)
    main = results[s["fig_rings"]]
    figs = [_plot_fig1(config, main, s["fig_times"]), _plot_resolution(config, results, s)]
    res_lines = []
    for n in sorted(results):
        rows = results[n]["rows"]
        res_lines.append(
            f"{n} rings ({results[n]['n_particles']} particles, {rows[-1]['step']} steps, "
            f"{rows[-1]['wall']:.1f} s): L1 = " + ", ".join(f"{r['L1']:.4f}" for r in rows)
            + " (summation density: " + ", ".join(f"{r['L1_summation']:.3f}" for r in rows)
            + "; largest ring gap / h: " + ", ".join(f"{r['max_gap_over_h']:.2f}" for r in rows)
            + ")")
    ns = sorted(results)
    mean_l1 = [np.mean([r["L1"] for r in _split(results[n]["rows"], s["fig_times"])[0]])
               for n in ns]
    converging = all(b <= a * 1.05 for a, b in zip(mean_l1, mean_l1[1:]))
    early, late = _split(main["rows"], s["fig_times"])
    worst = max(r["L1"] for r in early)
    # "good agreement": every Fig. 1 time within 5 % in L1 (the ring profile's own
    # discretisation error, (dr/l)^2/12 ~ 1 % at 11 rings, leaves room for the
    # dynamics), and no growth of the error with resolution
    verdict = "confirmed" if (worst <= 0.05 and converging) else "not reproduced"
    hs = _h_study(config)
    h_txt = "; ".join(
        f"h = {f:g} dr: L1 = " + ", ".join(f"{r['L1']:.3f}" for r in res["rows"])
        for f, res in hs.items())
    times = ", ".join(f"{r['t']:g}" for r in early)
    # from the data: when neighbouring rings first stand more than 2h apart, and which
    # smoothing length of the h study is closest to the solution at the first and last time
    apart = [r["t"] for r in main["rows"] if r["max_gap_over_h"] > 2.0]
    apart_txt = (f"Neighbouring rings stand more than 2h apart from t = {apart[0]:g} on "
                 f"(largest gap / h above), where the paper itself says rings must stay within "
                 f"~2h of each other for the viscous coupling. " if apart else
                 "Neighbouring rings stay within 2h of each other at every saved time. ")
    if hs:
        best = {i: min(hs, key=lambda f: hs[f]["rows"][i]["L1"]) for i in (0, -1)}
        t_first, t_last = (hs[best[0]]["rows"][i]["t"] for i in (0, -1))
        h_best_txt = (f" -- closest to the solution: h = {best[0]:g} dr at t = {t_first:g}, "
                      f"h = {best[-1]:g} dr at t = {t_last:g}. ")
    late_txt = "; ".join(f"t = {r['t']:g}: L1 = {r['L1']:.3f}, largest gap {r['max_gap_over_h']:.2f} h"
                         for r in late)
    return Claim(
        id="fig1",
        claim="Fig. 1: the SPH annulus spreads as the Lynden-Bell & Pringle solution "
              "(good agreement with standard viscous theory)",
        paper_value="SPH points on the exact curves (r1=0.80, r0=0.85, r2=0.90, l=0.025, "
                    "nu=2.5e-4; 22,420 particles in 21 rings); times and errors not stated",
        toolkit_value=f"{s['fig_rings']} rings: L1 = "
                      + ", ".join(f"{r['L1']:.4f}" for r in early) + f" at t = {times}"
                      + ((f"; later the SPH rings depart from the solution ({late_txt})"
                          if max(r["L1"] for r in late) > 0.05 else
                          f"; later too ({late_txt})") if late else ""),
        verdict=verdict,
        evidence=(f"Mode {config.mode}. SPH profile = Lagrangian ring surface density M_k/(2 pi "
                  f"R_k dR_k); exact = spreading.surface_density at R_k; L1 = sum|S_sph - S| / "
                  f"sum S over the rings. h = ring spacing dr (the scene's choice; the paper "
                  f"states no h). Resolution study: " + "; ".join(res_lines)
                  + f". Mean L1 over the Fig. 1 times by resolution "
                  + ", ".join(f"{n}: {e:.4f}" for n, e in zip(ns, mean_l1)) + " -- "
                  + ("does not grow with resolution." if converging else "GROWS with resolution.")
                  + " " + apart_txt
                  + (f"Smoothing-length study at {s['h_study_rings']} rings (t = "
                     + ", ".join(f"{r['t']:g}" for r in main["rows"]) + f"): {h_txt}"
                     + h_best_txt if hs else "")
                  + "Verdict rule: "
                  "confirmed if every Fig. 1 time has L1 <= 0.05 and the error does not grow "
                  "with resolution."),
        data={"h_study": {str(f): [{k: v for k, v in row.items() if k not in ("R", "rho")}
                                   for row in res["rows"]] for f, res in hs.items()},
              "results": {str(n): {"n_particles": r["n_particles"], "h": r["h"],
                                   "rows": [{k: v for k, v in row.items() if k not in ("R", "rho")}
                                            for row in r["rows"]]}
                          for n, r in results.items()}},
        figures=tuple(figs),
    )


def claim_nu(config):
    """``nu_alpha_h_c_over_8``: the SPH viscous force acts as nu = alpha h c / 8."""
    s = annulus_settings(config)
    results = _fig_results(config)
    main = results[s["fig_rings"]]
    early, late = _split(main["rows"], s["fig_times"])
    ratios = [r["nu_ratio"] for r in early]
    mean_ratio = float(np.mean(ratios))
    by_res = {n: float(np.mean([r["nu_ratio"] for r in _split(results[n]["rows"],
                                                               s["fig_times"])[0]]))
              for n in sorted(results)}
    try:
        from ringtheory.claims.theory import provider_checks

        theory = [f"[{c.id}] {c.verdict}: {c.derived}" for c in provider_checks("ringtheory.linear")
                  if "nu" in str(c.id).lower() or "viscosity" in str(c.id).lower()]
    except Exception as exc:  # the ledger reports, it does not crash
        theory = [f"(linear theory checks unavailable: {exc})"]
    spread = float(np.std(ratios))
    # 5 %: the fit through 11 ring points of a profile whose L1 error is ~1-4 %
    verdict = "confirmed" if abs(mean_ratio - 1.0) <= 0.05 else "corrected"
    return Claim(
        id="nu_alpha_h_c_over_8",
        claim="The kinematic viscosity of the SPH viscous force is nu = alpha h c / 8",
        paper_value="nu = alpha h c / 8",
        toolkit_value=f"nu_eff / (alpha h c / 8) = {mean_ratio:.3f} (spread {spread:.3f}; "
                      f"{s['fig_rings']} rings, t <= {max(s['fig_times']):g})",
        verdict=verdict,
        evidence=(f"Mode {config.mode}. nu_eff fitted at t = "
                  + ", ".join(f"{r['t']:g}" for r in early) + " to the SPH Lagrangian ring "
                  "profile with the exact solution as model: ratios "
                  + ", ".join(f"{x:.3f}" for x in ratios)
                  + ". Mean ratio by resolution: "
                  + ", ".join(f"{n} rings {v:.3f}" for n, v in by_res.items())
                  + ". At later times (rings > 2h apart) the fit gives "
                  + ", ".join(f"{r['nu_ratio']:.3f} at t = {r['t']:g}" for r in late)
                  + ": no longer a viscosity. Verdict rule: confirmed if |mean ratio - 1| <= 0.05."
                  " Continuum theory (ringtheory.linear): "
                  + ("; ".join(theory) if theory else "no viscosity check found")),
        data={"ratios": ratios, "by_resolution": by_res},
    )


def inner_edge_onset(records, dr, threshold=BREAKUP_SCATTER):
    """First time the innermost ring's rms radial scatter exceeds ``threshold * dr``.

    Parameters
    ----------
    records : list of dict
        ``ring_profile`` records with ``t`` and ``scatter``.
    dr : float
        Initial ring spacing.

    Returns
    -------
    float or None
        Linear interpolation of the crossing time; None if never crossed.
    """
    t = np.array([r["t"] for r in records])
    s = np.array([r["scatter"][0] for r in records]) / dr
    above = np.flatnonzero(s > threshold)
    if not above.size:
        return None
    i = above[0]
    if i == 0:
        return float(t[0])
    # interpolate log(scatter): the growth is exponential
    a, b = math.log(max(s[i - 1], 1e-300)), math.log(s[i])
    frac = (math.log(threshold) - a) / (b - a) if b != a else 1.0
    return float(t[i - 1] + frac * (t[i] - t[i - 1]))


def _plot_inner_edge(config, records, dr, h, n_rings, onset):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rev = revolution_r1()
    t = np.array([r["t"] for r in records]) / rev
    sc = np.array([r["scatter"] for r in records]) / dr
    gap = np.array([r["R"][1] - r["R"][0] for r in records]) / h if n_rings > 1 else None
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for k, lab in ((0, "innermost ring"), (n_rings // 2, "middle ring"), (n_rings - 1, "outermost")):
        ax[0].semilogy(t, np.maximum(sc[:, k], 1e-12), label=lab)
    ax[0].axhline(BREAKUP_SCATTER, color="k", ls=":", lw=1)
    if onset is not None:
        ax[0].axvline(onset / rev, color="r", ls="--", lw=1, label=f"onset {onset / rev:.2f} rev")
    ax[0].set_xlabel("revolutions at r1")
    ax[0].set_ylabel("rms radial scatter / dr")
    ax[0].legend(fontsize=8)
    if gap is not None:
        ax[1].plot(t, gap)
        ax[1].axhline(2.0, color="k", ls=":", lw=1)
        ax[1].set_ylabel("gap between rings 0 and 1 / h")
        ax[1].set_xlabel("revolutions at r1")
    fig.suptitle(f"Inner-edge break-up diagnostic ({n_rings} rings)")
    name = "annulus_inner_edge.png"
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


def _breakup_variant(config, nr, h_factor, times):
    """One break-up run: crossing times of every ring (revolutions at r1) and the gap."""
    scene = _make_scene(nr, h_factor)
    dr = scene.params["dr"]

    def all_broken(records):  # every ring's scatter beyond a whole ring spacing
        return min(records[-1]["scatter"]) > dr

    records, _ = checkpointed_series(
        config, f"annulus_breakup_n{nr}_h{h_factor:g}dr_tmax{times[-1]:.4g}",
        lambda: scene, times, ring_profile, label=f"annulus break-up {nr} rings h={h_factor:g}dr",
        stop=all_broken)
    rev = revolution_r1()
    onset = inner_edge_onset(records, dr)
    first = []
    for k in range(nr):
        sub = [{"t": r["t"], "scatter": [r["scatter"][k]]} for r in records]
        first.append(inner_edge_onset(sub, dr))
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


def claim_inner_edge_onset(config):
    """``inner_edge_onset``: the inner edge starts to break up after ~10 revolutions at r1."""
    s = annulus_settings(config)
    nr = s["breakup_rings"]
    times = s["breakup_times"]
    rev = revolution_r1()
    variants = [_breakup_variant(config, nr, f, times) for f in s["breakup_h"]]
    main = variants[0]
    fig = _plot_inner_edge(config, main["records"], main["dr"], main["h"], nr, main["onset"])

    def fmt(x):
        return "-" if x is None else f"{x:.2f}"

    def fmt_onset(v):
        # a crossing already at the first saved time is only bounded above by it
        r = v["onset_revolutions"]
        if r is not None and r <= v["first_sample_revolutions"] * (1 + 1e-12):
            return f"<= {r:.2f}"
        return fmt(r)

    patterns = {v["h_factor"]: breakup_pattern(v["crossing_revolutions"], v["first_rings"])
                for v in variants}

    def ok(v):
        # "after ten revolutions": the inner ring goes first and the onset lies within a
        # factor 1.5 of ten revolutions (the paper gives one figure)
        r = v["onset_revolutions"]
        return r is not None and v["first_ring"] == 0 and 10 / 1.5 <= r <= 10 * 1.5

    lines = []
    for v in variants:
        lines.append(
            f"h = {v['h_factor']:g} dr ({v['n_particles']} particles, run to "
            f"{v['t_run'] / rev:.1f} revolutions): inner-ring onset {fmt_onset(v)} "
            f"revolutions at r1, first to break: ring(s) "
            + ", ".join(str(k) for k in v["first_rings"]) + ", crossing times by ring "
            + ", ".join(fmt(x) for x in v["crossing_revolutions"])
            + (f", gap rings 0-1 at onset {v['gap_over_h']:.2f} h" if v["gap_over_h"] else "")
            + f"; order of break-up: {patterns[v['h_factor']]}")
    verdict = "confirmed" if any(ok(v) for v in variants) else "not reproduced"
    value = "; ".join(f"h = {v['h_factor']:g} dr: {fmt_onset(v)} revolutions at r1, "
                      f"{patterns[v['h_factor']]}" for v in variants) + f" ({nr} rings)"
    return Claim(
        id="inner_edge_onset",
        claim="After ten revolutions at r = r1 the inner edge of the annulus starts to break up "
              "(the innermost ring separates, loses shape; the effect marches outward)",
        paper_value="~10 revolutions at r1, inner edge first",
        toolkit_value=value,
        verdict=verdict,
        evidence=(f"Mode {config.mode}: {nr} rings, no noise beyond round-off (the paper "
                  f"mentions none), revolutions at r1 = 0.8 (period {rev:.3f}). Diagnostic: rms radial "
                  f"scatter of each ring about its mean radius, in units of the initial ring "
                  f"spacing dr; break-up = scatter > {BREAKUP_SCATTER} dr; a run stops once every "
                  f"ring is beyond one dr. " + "; ".join(lines)
                  + ". The paper states no h, and says the break-up starts at the inner edge "
                  "and marches outward. Verdict rule: "
                  "confirmed if, for an examined h, the innermost ring crosses first and within "
                  "a factor 1.5 of 10 revolutions."),
        data={"variants": [{k: v for k, v in var.items() if k != "records"} for var in variants]},
        figures=(fig,),
    )
