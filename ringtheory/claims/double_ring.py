"""Two concentric rings closer and farther apart than 2h (section 3).

The paper: with separation < 2h "the two rings acted as one and were
disturbed in a similar manner as was the one ring system"; with separation
> 2h "the inner ring broke up first after four rotation periods, followed by
the outer ring at its equivalent rotational phase. The two rings were
indistinguishable after eight orbits."

Runs: ``ringtheory.sph.double_ring(separation, n=200, radius=0.9)`` with the
single ring's h (epsilon = 4/9), alpha = 0.07, c = 0.05 and the noise that
gives the single ring its 4-period onset (``ringtheory.claims.ring``), for
separations 1, 1.5 (< 2h) and 2.5, 3 (> 2h), to 10 rotation periods, with the
fixed h; and again with the adaptive h of section 4 (quick mode: at 1.5 and 2.5 h) (``smoothing="adaptive"``:
h_i from the number density, calibrated so that h_i = h at t = 0; the separation is
in units of that nominal h).  The verdict is the paper's statement, tested on the
fixed-h runs (the paper's method); the evidence says whether the adaptive runs
would give the same verdict under the same rule.

Measured per ring: onset (rms radial width about the ring's own mean radius
reaching 0.1 h), in rotation periods at 0.9 and in the ring's own periods;
"indistinguishable": the first time the two rings' radial distributions
merge into one peak.  Two equal Gaussians of rms w are unimodal exactly when
their centres are at most 2w apart; with two widths the criterion used is
``|R_1 - R_0| <= 2 sqrt((w_0^2 + w_1^2)/2)``.
"""
from __future__ import annotations

import numpy as np

from ringtheory.checks.rules import criterion
from ringtheory.claims import Claim
from ringtheory.claims._runs import checkpointed_series
from ringtheory.model import rotation_period
from ringtheory.paper_setup import DOUBLE_RING, RING
from ringtheory.thresholds import first_crossing

__all__ = ["double_ring_run", "double_ring_verdict", "claim_double_ring_2h"]


#: the smoothing modes run (the verdict reads the first)
SMOOTHINGS = ("fixed", "adaptive")


def _settings(config):
    """Separations (in h) and run length; ``adaptive_separations`` are the adaptive runs'
    (quick mode: the two nearest 2h on either side, to keep the quick ledger short -- an
    adaptive step costs several fixed ones; ``--full``: all four)."""
    if config.tiny:
        return {"separations": (1.0, 3.0), "adaptive_separations": (1.0, 3.0), "periods": 2.0}
    if config.full:
        return {"separations": (1.0, 1.5, 2.5, 3.0), "adaptive_separations": (1.0, 1.5, 2.5, 3.0),
                "periods": 10.0}
    return {"separations": (1.0, 1.5, 2.5, 3.0), "adaptive_separations": (1.5, 2.5),
            "periods": 10.0}


def _record(state):
    from ringtheory.sph import ring_width

    x = np.asarray(state.positions)
    r = np.hypot(x[:, 0], x[:, 1])
    idx = np.asarray(state.scene.ring_index)
    return {"width": [float(w) for w in ring_width(state)],
            "R": [float(r[idx == k].mean()) for k in (0, 1)]}


def double_ring_run(config, separation, periods, h, noise, seed=1, smoothing="fixed"):
    """Checkpointed double-ring run; records every 0.05 periods (at radius 0.9).

    ``smoothing="adaptive"``: per-particle h (nominal ``h``), see :mod:`ringtheory.sph`.
    """
    from ringtheory.sph import double_ring

    if smoothing not in SMOOTHINGS:
        raise ValueError(f"smoothing must be one of {SMOOTHINGS}, got {smoothing!r}")
    per = rotation_period(RING.radius)
    times = [per * 0.05 * i for i in range(1, int(round(periods / 0.05)) + 1)]
    key = (f"double_ring_s{separation:g}_h{h:.8g}_noise{noise:.6e}_seed{seed}_T{periods:g}"
           + ("" if smoothing == "fixed" else f"_{smoothing}"))
    kw = {} if smoothing == "fixed" else {"smoothing": smoothing}
    return checkpointed_series(
        config, key,
        lambda: double_ring(separation, n=RING.n, radius=RING.radius, h=h, alpha=RING.alpha,
                            c=RING.c, noise=noise, seed=seed, **kw),
        times, _record, label=f"double ring {separation:g} h {smoothing}")[0]


def _together(r):
    a, b = r["onset_periods"]
    return a is not None and b is not None and abs(a - b) <= 0.1 * max(a, b)


def _inner_first_same_phase(r):
    a, b = r["onset_own_periods"]
    ta, tb = r["onset_periods"]
    return a is not None and b is not None and ta < tb and abs(a - b) <= 0.15 * a


def double_ring_verdict(rows, *, tiny=False):
    """Verdict of the double-ring runs, and the four tests it combines.

    Below 2h (:data:`ringtheory.paper_setup.DOUBLE_RING`) the two onsets must agree
    within 10 % and the rings never drift more than 2h apart (one band); above 2h
    the inner ring goes first, both onsets agree within 15 % in their own rotation
    periods and the rings become indistinguishable within 10 periods.  ``tiny`` (a
    framework test): only that there are rows.

    Returns
    -------
    (str, dict)
        The verdict and ``{"together_below", "one_band_below", "phase_above",
        "merged_above"}``.
    """
    two_h = DOUBLE_RING.threshold_h
    below = [r for r in rows if r["separation_h"] < two_h]
    above = [r for r in rows if r["separation_h"] > two_h]
    tests = {
        "together_below": all(_together(r) for r in below),
        "one_band_below": all(r["max_separation_h"] < two_h for r in below),
        "phase_above": all(_inner_first_same_phase(r) for r in above),
        "merged_above": all(r["indistinguishable_periods"] is not None
                            and r["indistinguishable_periods"] <= 10.0 for r in above),
    }
    if tiny:
        return criterion(bool(rows)), tests
    return criterion(all(tests.values())), tests


def _rows(config, s, h, noise, width, smoothing):
    """One row of measurements per separation, for one smoothing mode."""
    per = rotation_period(RING.radius)
    rows = []
    for sep in s["separations" if smoothing == "fixed" else "adaptive_separations"]:
        recs = double_ring_run(config, sep, s["periods"], h, noise, smoothing=smoothing)
        t = np.array([r["t"] for r in recs])
        w = np.array([r["width"] for r in recs])
        R = np.array([r["R"] for r in recs])
        radii = (RING.radius - 0.5 * sep * h, RING.radius + 0.5 * sep * h)
        on = [first_crossing(t, w[:, k], width) for k in (0, 1)]
        dist = np.abs(R[:, 1] - R[:, 0])
        merged = np.flatnonzero(dist <= 2.0 * np.sqrt(0.5 * (w[:, 0] ** 2 + w[:, 1] ** 2)))
        t_merge = float(t[merged[0]]) if merged.size else None
        rows.append({
            "separation_h": sep,
            "smoothing": smoothing,
            "onset_periods": [None if x is None else x / per for x in on],
            "onset_own_periods": [None if x is None else x / rotation_period(a)
                                  for x, a in zip(on, radii)],
            "indistinguishable_periods": None if t_merge is None else t_merge / per,
            "final_separation_h": float(dist[-1] / h),
            "max_separation_h": float(dist.max() / h),
            "final_distance_over_widths": float(dist[-1] / np.sqrt(0.5 * (w[-1, 0] ** 2
                                                                         + w[-1, 1] ** 2))),
            "cost": {"steps": int(recs[-1]["step"]), "wall_s": float(recs[-1]["wall"])},
        })
    return rows


def claim_double_ring_2h(config):
    """``double_ring_2h``: rings < 2h apart act as one; > 2h apart break up inner first."""
    from ringtheory.claims.ring import ONSET_WIDTH_OVER_H, noise_for_onset, paper_ring_h

    s = _settings(config)
    h = paper_ring_h()
    width = ONSET_WIDTH_OVER_H * h
    noise = noise_for_onset(RING.onset_periods, h, width)
    runs = {mode: _rows(config, s, h, noise, width, mode) for mode in SMOOTHINGS}
    rows = runs["fixed"]
    verdict, tests = double_ring_verdict(rows, tiny=config.tiny)
    verdict_ad, tests_ad = double_ring_verdict(runs["adaptive"], tiny=config.tiny)

    def fmt(x):
        return "never" if x is None else f"{x:.2f}"

    def row_lines(rows):
        return [row_line(r) for r in rows]

    def row_line(r):
        return (
            f"separation {r['separation_h']:g} h: onset inner/outer "
            f"{fmt(r['onset_periods'][0])}/{fmt(r['onset_periods'][1])} periods at 0.9 "
            f"({fmt(r['onset_own_periods'][0])}/{fmt(r['onset_own_periods'][1])} own periods), "
            f"indistinguishable at {fmt(r['indistinguishable_periods'])} periods, ring distance "
            f"max {r['max_separation_h']:.2f} h, final {r['final_separation_h']:.2f} h = "
            f"{r['final_distance_over_widths']:.2f} rms widths ({r['cost']['steps']} steps, "
            f"{r['cost']['wall_s']:.0f} s)")

    lines = row_lines(rows)

    def yn(flag):
        return "yes" if flag else "no"

    def summarise(tests):
        return (f"< 2h: onsets within 10 %: {yn(tests['together_below'])}, rings stay within "
                f"2h: {yn(tests['one_band_below'])}; > 2h: inner first and outer at its "
                f"equivalent phase: {yn(tests['phase_above'])}, indistinguishable within 10 "
                f"periods: {yn(tests['merged_above'])}")

    summary = summarise(tests)
    same = verdict_ad == verdict
    adaptive_text = (
        " Adaptive h (smoothing='adaptive', h_i = eta_h n_i^(-1/2) calibrated to h at t = 0; "
        "separations in that nominal h; "
        + ", ".join(f"{x:g}" for x in s["adaptive_separations"]) + " h): "
        + "; ".join(row_lines(runs["adaptive"]))
        + ". Under the same rule: " + summarise(tests_ad) + f"; it would give '{verdict_ad}', "
        + ("the same verdict: adaptive h does not change it." if same else
           f"not '{verdict}': adaptive h changes the verdict.")
        + " The verdict stands on the fixed-h runs, the paper's method.")
    return Claim(
        id="double_ring_2h",
        claim="Double ring: closer than 2h the rings act as one and break up like one ring; "
              "farther than 2h the inner ring breaks up first (after ~4 periods), the outer at "
              "its equivalent rotational phase, indistinguishable after ~8 orbits",
        paper_value="2h threshold; inner first after 4 periods; indistinguishable after 8 orbits",
        toolkit_value=f"{summary}; adaptive h, same rule: {verdict_ad}",
        verdict=verdict,
        evidence=(f"Mode {config.mode}. n = 200 per ring about radius 0.9, h = {h:.5f} (epsilon "
                  f"= 4/9 of the single ring), noise {noise:.3g} (the single ring's 4-period "
                  f"noise), seed 1, run to {s['periods']:g} periods. Onset = a ring's rms "
                  f"radial width about its own mean radius reaching {width:.3g} (0.1 h). "
                  + "; ".join(lines)
                  + ". Verdict rule: confirmed if below 2h the two onsets agree within 10 % and "
                  "the rings never drift more than 2h apart (one band), and above 2h the inner "
                  "ring goes first, both onsets agree within 15 % in their own rotation periods "
                  "and the rings become indistinguishable (one radial peak: |R1 - R0| <= 2 sqrt((w0^2 "
                  "+ w1^2)/2)) within 10 periods." + adaptive_text),
        data={"rows": rows, "h": h, "noise": noise, "tests": tests,
              "rows_adaptive": runs["adaptive"], "tests_adaptive": tests_ad,
              "verdict_adaptive": verdict_ad, "adaptive_changes_verdict": not same},
    )
