"""The spreading annulus of section 1 as ledger claims: Fig. 1, nu = alpha h c / 8, the inner edge.

The runs and their analysis are :mod:`ringtheory.claims.annulus_analysis`, the
figures :mod:`ringtheory.claims.annulus_plots`; this module states each claim,
its verdict rule (:func:`fig1_verdict`, :func:`nu_verdict`,
:func:`inner_edge_verdict`) and the evidence.
"""
from __future__ import annotations

import numpy as np

from ringtheory.checks.rules import comparison, criterion
from ringtheory.claims import Claim
from ringtheory.claims.annulus_analysis import (
    BREAKUP_SCATTER,
    annulus_particles,
    annulus_settings,
    breakup_pattern,
    breakup_variant,
    fig_results,
    fit_effective_nu,
    h_study,
    inner_edge_onset,
    lagrangian_profile,
    revolution_r1,
    ring_profile,
    smoothed_exact_profile,
    split_times,
)
from ringtheory.claims.annulus_plots import plot_fig1, plot_inner_edge, plot_resolution
from ringtheory.paper_setup import ANNULUS

__all__ = [
    "BREAKUP_SCATTER",
    "annulus_particles",
    "annulus_settings",
    "breakup_pattern",
    "claim_fig1",
    "claim_inner_edge_onset",
    "claim_nu",
    "fig1_verdict",
    "fit_effective_nu",
    "inner_edge_onset",
    "inner_edge_verdict",
    "lagrangian_profile",
    "nu_verdict",
    "ring_profile",
    "smoothed_exact_profile",
]

#: "good agreement": every Fig. 1 time within 5 % in L1 (the ring profile's own
#: discretisation error, (dr/l)^2/12 ~ 1 % at 11 rings, leaves room for the dynamics)
FIG1_L1 = 0.05
#: the fitted nu agrees with alpha h c / 8 within 5 % (a fit through 11 ring points of a
#: profile whose L1 error is ~1-4 %)
NU_RTOL = 0.05
#: "after ten revolutions": the onset lies within this factor of the paper's figure
ONSET_FACTOR = 1.5


def fig1_verdict(worst_l1, mean_l1_by_resolution):
    """``confirmed`` if every Fig. 1 time has L1 <= :data:`FIG1_L1` and the mean error does
    not grow with resolution (5 % slack between neighbours), else ``not reproduced``.

    Returns
    -------
    (str, bool)
        The verdict and whether the error is non-increasing with resolution.
    """
    m = list(mean_l1_by_resolution)
    converging = all(b <= a * 1.05 for a, b in zip(m, m[1:]))
    return criterion(worst_l1 <= FIG1_L1 and converging), converging


def nu_verdict(mean_ratio):
    """``confirmed`` if the fitted nu_eff/(alpha h c/8) is within :data:`NU_RTOL` of 1; else
    ``corrected`` (the fitted value is the toolkit's corrected viscosity)."""
    return comparison(abs(mean_ratio - 1.0) <= NU_RTOL)


def inner_edge_verdict(variants):
    """``confirmed`` if, for some examined h, the innermost ring crosses first and within a
    factor :data:`ONSET_FACTOR` of the paper's ten revolutions; else ``not reproduced``."""
    target = ANNULUS.breakup_revolutions

    def ok(v):
        r = v["onset_revolutions"]
        return (r is not None and v["first_ring"] == 0
                and target / ONSET_FACTOR <= r <= target * ONSET_FACTOR)

    return criterion(any(ok(v) for v in variants))


def claim_fig1(config):
    """``fig1``: SPH spreading of the Gaussian annulus agrees with the exact solution."""
    s = annulus_settings(config)
    results = fig_results(config)
    main = results[s["fig_rings"]]
    figs = [plot_fig1(config, main, s["fig_times"]), plot_resolution(config, results, s)]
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
    mean_l1 = [np.mean([r["L1"] for r in split_times(results[n]["rows"], s["fig_times"])[0]])
               for n in ns]
    early, late = split_times(main["rows"], s["fig_times"])
    worst = max(r["L1"] for r in early)
    verdict, converging = fig1_verdict(worst, mean_l1)
    hs = h_study(config)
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
                          if max(r["L1"] for r in late) > FIG1_L1 else
                          f"; later too ({late_txt})") if late else ""),
        verdict=verdict,
        evidence=(f"Mode {config.mode}. SPH profile = Lagrangian ring surface density M_k/(2 pi "
                  f"R_k dR_k); exact = spreading.surface_density at R_k; L1 = sum|S_sph - S| / "
                  f"sum S over the rings. h = ring spacing dr (the scene's choice; the paper "
                  f"states no h). Resolution study: " + "; ".join(res_lines)
                  + ". Mean L1 over the Fig. 1 times by resolution "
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
    results = fig_results(config)
    main = results[s["fig_rings"]]
    early, late = split_times(main["rows"], s["fig_times"])
    ratios = [r["nu_ratio"] for r in early]
    mean_ratio = float(np.mean(ratios))
    by_res = {n: float(np.mean([r["nu_ratio"] for r in split_times(results[n]["rows"],
                                                               s["fig_times"])[0]]))
              for n in sorted(results)}
    from ringtheory import checks

    theory = [f"[{c.id}] {c.verdict}: {c.derived}"
              for c in checks.results(("nu_alpha_h_c_over_8",))]
    spread = float(np.std(ratios))
    verdict = nu_verdict(mean_ratio)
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


def claim_inner_edge_onset(config):
    """``inner_edge_onset``: the inner edge starts to break up after ~10 revolutions at r1."""
    s = annulus_settings(config)
    nr = s["breakup_rings"]
    times = s["breakup_times"]
    rev = revolution_r1()
    variants = [breakup_variant(config, nr, f, times) for f in s["breakup_h"]]
    main = variants[0]
    fig = plot_inner_edge(config, main["records"], main["dr"], main["h"], nr, main["onset"])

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
    verdict = inner_edge_verdict(variants)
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
