"""The single ring of sections 2-3: measured growth rates, noisy break-up, Fig. 2.

* ``ring_growth_sph``: the SPH ring seeded with linear eigenmodes
  (:func:`ringtheory.growth_measurement.measure_growth`) grows at the rate of
  the dispersion relation (15); the first-order rate 3 g Phi (18) beside it.
* ``ring_onset``: a noise-seeded ring breaks up when the linear prediction
  (:func:`ringtheory.spectrum.predict_onset`) says; the noise amplitude that
  gives the paper's onset of about four rotation periods.
* ``fig2``: the paper's ring at 0.2, 4.1 and 5.8 rotation periods.

The paper's ring: n = 200 at radius 0.9, alpha = 0.07, c = 0.05.  It states
epsilon ~ 4/9 but not h; the break-up runs use the h that gives epsilon = 4/9
(``ringtheory.lattice.h_for_epsilon``, 0.784 particle spacings); the growth
rates use h = 1 and 1.5 spacings.
"""
from __future__ import annotations

import math

import numpy as np

from ringtheory.checks.rules import criterion, measurement
from ringtheory.claims import Claim
from ringtheory.claims._runs import checkpointed_series, load_json, save_json
from ringtheory.criteria import GROWTH_RTOL, ONSET_RTOL, ONSET_WIDTH_OVER_H, PLAUSIBLE_NOISE
from ringtheory.model import ETA2_OVER_H2, rotation_period
from ringtheory.paper_setup import RING
from ringtheory.thresholds import first_crossing

__all__ = [
    "paper_ring_h",
    "growth_table",
    "growth_verdict",
    "onset_time",
    "onset_verdict",
    "fig2_at_printed_times",
    "fig2_verdict",
    "claim_ring_growth",
    "claim_ring_onset",
    "claim_fig2",
]



def _ring_text():
    return f"n={RING.n}, a={RING.radius:g}, alpha={RING.alpha:g}, c={RING.c:g}"


def period():
    """Rotation period of the paper's ring (code units)."""
    return rotation_period(RING.radius)


def paper_ring_h():
    """h (code units) giving the paper's epsilon = 4/9 on the n = 200 ring at radius 0.9.

    Examples
    --------
    >>> from ringtheory.claims.ring import paper_ring_h
    >>> from ringtheory.paper_setup import RING
    >>> h = paper_ring_h()
    >>> round(h, 5), round(h / (RING.dtheta * RING.radius), 3)      # in particle spacings
    (0.02217, 0.784)
    """
    from ringtheory.lattice import h_for_epsilon

    return h_for_epsilon(RING.n, RING.epsilon) * RING.radius


# --------------------------------------------------------------------------------------
# linear growth rates
# --------------------------------------------------------------------------------------

def _growth_settings(config):
    if config.tiny:
        return {"h_factors": (1.0,), "ks": (50, 100)}
    return {"h_factors": (1.0, 1.5), "ks": (5, 10, 20, 50, 100)}


def growth_table(config):
    """Measured and predicted growth rates for every (h, k) of the mode's settings.

    Each measurement is cached in ``out/runs/growth_*.json`` as it completes.

    Returns
    -------
    list of dict
        ``h_factor, k, measured, stderr, paper, full, first_order, seconds, steps, filters``.

    Examples
    --------
    A measurement already in ``out/runs`` is not run again; here the tiny mode's two
    (h = 1 spacing, k = 50 and 100) are made-up rates 0.2 % above (15), so only the
    predictions are computed:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims._runs import save_json
    >>> from ringtheory.claims.ring import growth_table
    >>> from ringtheory.paper_setup import RING
    >>> from ringtheory.spectrum import growth_rates
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> spec = growth_rates(RING.n, RING.radius, RING.dtheta * RING.radius, RING.alpha, RING.c,
    ...                     model="paper")
    >>> for k in (50, 100):
    ...     save_json(config.run_dir / f"growth_n200_h1_k{k}.json",
    ...               {"measured": 1.002 * float(spec.growth_rate[k]), "stderr": 1e-5})
    >>> [(r["h_factor"], r["k"], round(r["measured"] / r["paper"], 4)) for r in growth_table(config)]
    [(1.0, 50, 1.002), (1.0, 100, 1.002)]
    """
    from ringtheory.growth_measurement import measure_growth
    from ringtheory.spectrum import first_order_growth, growth_rates

    spacing = RING.dtheta * RING.radius
    s = _growth_settings(config)
    rows = []
    for f in s["h_factors"]:
        h = f * spacing
        spec_paper = growth_rates(RING.n, RING.radius, h, RING.alpha, RING.c, model="paper")
        spec_full = growth_rates(RING.n, RING.radius, h, RING.alpha, RING.c, model="full")
        first = first_order_growth(spec_paper)
        for k in s["ks"]:
            path = config.run_dir / f"growth_n{RING.n}_h{f:g}_k{k}.json"
            saved = load_json(path)
            if saved is None:
                config.log(f"    growth h={f:g} spacing, k={k}: running")
                m = measure_growth(RING.n, RING.radius, h, RING.alpha, RING.c, k,
                                   progress=config.progress)
                saved = {"measured": m.rate, "stderr": m.rate_stderr, "seconds": m.seconds,
                         "steps": m.steps, "filters": m.filters, "dt": m.dt,
                         "window": list(m.window)}
                save_json(path, saved)
            rows.append({"h_factor": f, "k": k, **saved,
                         "paper": float(spec_paper.growth_rate[k]),
                         "full": float(spec_full.growth_rate[k]),
                         "first_order": float(first[k])})
    return rows


def _plot_growth(config, rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ringtheory.spectrum import first_order_growth, growth_rates

    spacing = RING.dtheta * RING.radius
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for f, col in zip(sorted({r["h_factor"] for r in rows}), ("C0", "C1")):
        spec = growth_rates(RING.n, RING.radius, f * spacing, RING.alpha, RING.c, model="paper")
        kk = spec.k[1:]
        ax.loglog(kk, spec.growth_rate[1:], color=col, lw=1.2, label=f"(15), h = {f:g} spacing")
        ax.loglog(kk, first_order_growth(spec)[1:], color=col, lw=1, ls="--",
                  label=f"3 g Phi (18), h = {f:g}")
        sel = [r for r in rows if r["h_factor"] == f]
        ax.loglog([r["k"] for r in sel], [r["measured"] for r in sel], "o", color=col,
                  label=f"SPH measured, h = {f:g}")
    ax.set_xlabel("k")
    ax.set_ylabel("growth rate per code time")
    ax.set_title(f"Single ring ({_ring_text()}): linear growth")
    ax.legend(fontsize=7)
    name = "ring_growth_rates.png"
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


def growth_verdict(rows):
    """Verdict of the growth measurements: each row's ``measured`` against ``paper`` / ``full``.

    ``confirmed`` if every measured rate is within :data:`GROWTH_RTOL` of (15)
    (the paper's model), ``corrected`` if only the full linearisation is,
    ``not reproduced`` otherwise.

    Examples
    --------
    >>> from ringtheory.claims.ring import growth_verdict
    >>> growth_verdict([{"measured": 1.0, "paper": 1.005, "full": 0.999}])
    'confirmed'
    >>> growth_verdict([{"measured": 1.0, "paper": 1.05, "full": 0.999}])   # only "full" agrees
    'corrected'
    >>> growth_verdict([{"measured": 1.0, "paper": 1.05, "full": 1.05}])
    'not reproduced'
    """
    worst_paper = max(abs(r["measured"] / r["paper"] - 1) for r in rows)
    worst_full = max(abs(r["measured"] / r["full"] - 1) for r in rows)
    return measurement(worst_paper <= GROWTH_RTOL, worst_full <= GROWTH_RTOL)


def claim_ring_growth(config):
    """``ring_growth_sph``: SPH-measured growth rates against (15) and (18).

    Examples
    --------
    The tiny mode's two measurements take ~9 s; with them cached (made-up rates 0.2 %
    above (15), as in :func:`growth_table`) the claim only predicts and plots:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims._runs import save_json
    >>> from ringtheory.claims.ring import claim_ring_growth
    >>> from ringtheory.paper_setup import RING
    >>> from ringtheory.spectrum import growth_rates
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> spec = growth_rates(RING.n, RING.radius, RING.dtheta * RING.radius, RING.alpha, RING.c,
    ...                     model="paper")
    >>> for k in (50, 100):
    ...     save_json(config.run_dir / f"growth_n200_h1_k{k}.json",
    ...               {"measured": 1.002 * float(spec.growth_rate[k]), "stderr": 1e-5})
    >>> claim = claim_ring_growth(config)
    >>> claim.id, claim.verdict, claim.figures
    ('ring_growth_sph', 'confirmed', ('ring_growth_rates.png',))
    """
    rows = growth_table(config)
    fig = _plot_growth(config, rows)
    dev_paper = [r["measured"] / r["paper"] - 1 for r in rows]
    dev_full = [r["measured"] / r["full"] - 1 for r in rows]
    dev_first = [r["first_order"] / r["full"] - 1 for r in rows]
    worst_paper = max(abs(d) for d in dev_paper)
    worst_full = max(abs(d) for d in dev_full)
    table = "; ".join(
        f"h={r['h_factor']:g}, k={r['k']}: measured {r['measured']:.6g} (+-{r['stderr']:.1g}), "
        f"(15) paper {r['paper']:.6g} ({dp:+.2e}), full {r['full']:.6g} ({df:+.2e}), "
        f"3gPhi {r['first_order']:.6g} ({d1:+.1%} vs exact)"
        for r, dp, df, d1 in zip(rows, dev_paper, dev_full, dev_first))
    verdict = growth_verdict(rows)
    return Claim(
        id="ring_growth_sph",
        claim="Linear stability of the viscous SPH ring: the omega ~ gamma mode is unstable for "
              "every k, at the rate of the dispersion relation (15); the simulation confirms it",
        paper_value="unstable mode exp(3 g Phi t) (18) from (15); 'predictions confirmed by the "
                    "simulation'",
        toolkit_value=f"measured/(15) - 1 within {worst_paper:.2e} (model 'paper'), "
                      f"{worst_full:.2e} (model 'full'); first-order 3gPhi off by up to "
                      f"{max(abs(d) for d in dev_first):.0%}",
        verdict=verdict,
        evidence=(f"SPH ring {_ring_text()}, eta^2={ETA2_OVER_H2:g} h^2, seeded with the "
                  "eigenmode k at amplitude 1e-7, run for 0.5 + 3 predicted e-foldings with the "
                  "ring filtered back to modes 0, +-k every 10 e-foldings of the fastest mode "
                  "(round-off would otherwise seed k ~ 100 and swamp slow modes); rate = "
                  "least-squares slope of log|c_k|. " + table
                  + ". Both the paper's (15) (first term of (A4) dropped) and the full "
                  "linearisation agree with the measurement to 1 %: the dropped term changes the "
                  "rate by less than the measurement error here. The first-order 3 g Phi (18) is "
                  "good at long wavelength but overestimates the short-wavelength rates."),
        data={"rows": rows},
        figures=(fig,),
    )


# --------------------------------------------------------------------------------------
# noise-seeded break-up and Fig. 2
# --------------------------------------------------------------------------------------

def _ring_record(state):
    from ringtheory.sph import eccentricities, ring_width

    return {"width": float(ring_width(state, 0)),
            "ecc_rms": float(np.sqrt(np.mean(eccentricities(state) ** 2)))}


def onset_time(records, width):
    """First time the recorded ring width reaches ``width``.

    :func:`ringtheory.thresholds.first_crossing`: ``width >= level``, log-linear interpolation.

    Returns
    -------
    float or None

    Examples
    --------
    >>> from ringtheory.claims.ring import onset_time
    >>> records = [{"t": 0.0, "width": 1e-4}, {"t": 1.0, "width": 1e-3}, {"t": 2.0, "width": 1e-2}]
    >>> round(onset_time(records, 3e-3), 4)           # log-linear between t = 1 and 2
    1.4771
    >>> onset_time(records[:2], 3e-3) is None         # never reached
    True
    """
    return first_crossing([r["t"] for r in records], [r["width"] for r in records], width)


def _ring_spectrum(h):
    from ringtheory.spectrum import growth_rates

    return growth_rates(RING.n, RING.radius, h, RING.alpha, RING.c, model="full")


def noise_for_onset(periods, h, width):
    """Noise amplitude whose predicted onset (``predict_onset``) is ``periods`` rotations."""
    from scipy.optimize import brentq

    from ringtheory.spectrum import predict_onset

    spec = _ring_spectrum(h)

    def gap(log_amp):
        return predict_onset(spec, math.exp(log_amp), width).periods - periods

    return math.exp(brentq(gap, math.log(1e-15), math.log(width / RING.radius / 2),
                           xtol=1e-4))


def _noisy_ring_series(config, noise, seed, n_periods, h, label):
    from ringtheory.sph import ring

    per = period()
    samples = int(round(n_periods / 0.05))
    times = [per * 0.05 * i for i in range(1, samples + 1)]
    key = f"ring_noise{noise:.6e}_seed{seed}_h{h:.8g}_T{n_periods:g}"
    return checkpointed_series(
        config, key,
        lambda: ring(RING.n, RING.radius, h=h, alpha=RING.alpha, c=RING.c, noise=noise, seed=seed),
        times, _ring_record, label=label)[0]


def _onset_settings(config):
    if config.tiny:
        return {"amplitudes": (1e-4,), "seeds": (1,), "periods": 3.0}
    return {"amplitudes": (1e-9, 1e-6, None), "seeds": (1, 2), "periods": 7.0}


def _onset_results(config):
    from ringtheory.spectrum import predict_onset

    h = paper_ring_h()
    width = ONSET_WIDTH_OVER_H * h
    s = _onset_settings(config)
    amp4 = noise_for_onset(RING.onset_periods, h, width)
    spec = _ring_spectrum(h)
    rows = []
    for amp in s["amplitudes"]:
        a = amp4 if amp is None else amp
        pred = predict_onset(spec, a, width)
        for seed in s["seeds"]:
            recs = _noisy_ring_series(config, a, seed, s["periods"], h,
                                      f"noisy ring {a:.2e} seed {seed}")
            t_on = onset_time(recs, width)
            rows.append({"amplitude": a, "seed": seed, "predicted_periods": pred.periods,
                         "measured_periods": None if t_on is None else t_on / period(),
                         "is_4_orbit_amplitude": amp is None})
    return {"h": h, "width": width, "amp4": amp4, "rows": rows, "periods": s["periods"]}


def onset_verdict(rows, amp4):
    """``confirmed`` if every measured onset is within :data:`ONSET_RTOL` of its prediction
    and the noise ``amp4`` that gives the paper's onset is plausible (:data:`PLAUSIBLE_NOISE`);
    else ``not reproduced``.

    Examples
    --------
    >>> from ringtheory.claims.ring import onset_verdict
    >>> rows = [{"measured_periods": 4.1, "predicted_periods": 4.0}]
    >>> onset_verdict(rows, amp4=1e-7)
    'confirmed'
    >>> onset_verdict(rows, amp4=0.5)                  # implausibly large set-up noise
    'not reproduced'
    >>> onset_verdict([{"measured_periods": None, "predicted_periods": 4.0}], amp4=1e-7)
    'not reproduced'
    """
    devs = [(r["measured_periods"] / r["predicted_periods"] - 1) if r["measured_periods"]
            else math.inf for r in rows]
    lo, hi = PLAUSIBLE_NOISE
    return criterion(max(abs(d) for d in devs) <= ONSET_RTOL and lo <= amp4 <= hi)


def claim_ring_onset(config):
    """``ring_onset``: the noisy ring's instability sets in after ~4 rotation periods.

    Examples
    --------
    The tiny mode runs one ring at noise 1e-4 for 3 periods (about 2 s):

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.ring import claim_ring_onset
    >>> claim = claim_ring_onset(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.id, claim.verdict
    ('ring_onset', 'confirmed')
    >>> [(r["amplitude"], round(r["predicted_periods"], 2), round(r["measured_periods"], 2))
    ...  for r in claim.data["rows"]]
    [(0.0001, 1.17, 1.14)]
    """
    res = _onset_results(config)
    rows = res["rows"]
    devs = [(r["measured_periods"] / r["predicted_periods"] - 1) if r["measured_periods"]
            else math.inf for r in rows]
    worst = max(abs(d) for d in devs)
    four = [r for r in rows if r["is_4_orbit_amplitude"]]
    measured4 = [r["measured_periods"] for r in four]
    table = "; ".join(
        f"noise {r['amplitude']:.3g} (seed {r['seed']}): measured "
        + ("never" if r["measured_periods"] is None else f"{r['measured_periods']:.3f}")
        + f", predicted {r['predicted_periods']:.3f} periods"
        for r in rows)
    verdict = onset_verdict(rows, res["amp4"])
    return Claim(
        id="ring_onset",
        claim="A single ring of ~200 particles at r = 0.9 (alpha=0.07, c=0.05) becomes unstable "
              "after approximately four rotation periods",
        paper_value="onset after ~4 rotation periods (ring broadened); noise level not stated",
        toolkit_value=(f"noise amplitude {res['amp4']:.3g} (rms q and sigma) gives onset at "
                       + ", ".join(f"{m:.2f}" for m in measured4 if m is not None)
                       + " periods (predicted 4.00); measured/predicted within "
                       f"{worst:.1%} over all amplitudes"),
        verdict=verdict,
        evidence=(f"Ring n={RING.n}, a={RING.radius:g}, h = {res['h']:.5f} (epsilon = 4/9), "
                  f"eta^2 = {ETA2_OVER_H2:g} h^2, "
                  f"white noise of rms `noise` in q_i and sigma_i (ringtheory.sph.ring), no "
                  f"velocity noise. Onset = the rms radial width reaching {ONSET_WIDTH_OVER_H} h "
                  f"= {res['width']:.3g}; prediction = ringtheory.spectrum.predict_onset (every "
                  f"mode with its exact linear propagator, model 'full'). " + table
                  + ". The onset time depends on the unstated noise only logarithmically "
                  "(about one e-folding of the fastest mode, 0.2 periods, per factor e). Verdict "
                  "rule: confirmed if every measured onset is within 10 % of its prediction and "
                  "the noise that gives 4 periods is a plausible set-up noise (1e-13 .. 1e-2)."),
        data=res,
    )


def fig2_at_printed_times(periods, width, ecc):
    """True if the snapshots are Fig. 2's: one width and one eccentricity at each of
    :data:`RING`'s ``fig2_periods`` (0.2, 4.1, 5.8 rotation periods), in that order.

    Examples
    --------
    >>> from ringtheory.claims.ring import fig2_at_printed_times
    >>> fig2_at_printed_times((0.2, 4.1, 5.8), [1, 2, 3], [1, 2, 3])
    True
    >>> fig2_at_printed_times((0.2, 1.0), [1, 2], [1, 2])      # the tiny mode's snapshots
    False
    """
    printed = tuple(RING.fig2_periods)
    return (len(periods) == len(printed) and len(list(width)) == len(list(ecc)) == len(printed)
            and all(abs(a - b) <= 1e-9 * b for a, b in zip(periods, printed)))


def fig2_verdict(width, ecc, onset_width, periods=RING.fig2_periods):
    """Verdict of Fig. 2 from the rms widths and eccentricities at the snapshot ``periods``.

    The paper's sequence: intact at 0.2, broadened at ~4 (the onset width reached near
    4.1), broadened significantly at 5.8 with eccentric orbits.  The rms osculating
    eccentricity has a floor ~3e-4 from the leapfrog's shadow orbit ((Omega dt)^2), so
    "eccentric" is measured against the 0.2-period value.  The snapshots must be at the
    printed times (:func:`fig2_at_printed_times`): others (the tiny framework test's two)
    cannot confirm the sequence.

    Examples
    --------
    >>> from ringtheory.claims.ring import fig2_verdict
    >>> fig2_verdict([1e-4, 2e-3, 1e-2], [3e-4, 5e-4, 2e-3], onset_width=2.2e-3)
    'confirmed'
    >>> fig2_verdict([1e-4, 2e-3, 3e-3], [3e-4, 5e-4, 2e-3], onset_width=2.2e-3)  # no growth
    'not reproduced'
    """
    w, e = list(width), list(ecc)
    if not fig2_at_printed_times(periods, w, e):
        return criterion(False)
    return criterion(w[0] < onset_width <= 2 * w[1] and w[2] >= 3 * w[1] and e[2] >= 3 * e[0])


def claim_fig2(config):
    """``fig2``: the noisy ring at 0.2, 4.1 and 5.8 rotation periods.

    Examples
    --------
    The tiny mode's snapshots are at 0.2 and 1 period, which cannot confirm Fig. 2:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.ring import claim_fig2
    >>> claim = claim_fig2(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.verdict, claim.data["periods"], claim.figures
    ('not reproduced', [0.2, 1.0], ('fig2_ring.png',))
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ringtheory.sph import eccentricities, ring, run

    h = paper_ring_h()
    width = ONSET_WIDTH_OVER_H * h
    amp = noise_for_onset(RING.onset_periods, h, width)
    per = period()
    fig_periods = RING.fig2_periods if not config.tiny else (0.2, 1.0)
    scene = ring(RING.n, RING.radius, h=h, alpha=RING.alpha, c=RING.c, noise=amp, seed=1)
    records = checkpointed_series(config, f"fig2_noise{amp:.6e}_h{h:.8g}",
                                  lambda: scene, [per * x for x in fig_periods], _ring_record,
                                  label="Fig. 2 ring")[0]
    # positions for the plot (cheap: the same run again, in memory)
    states = []
    state = scene
    for x in fig_periods:
        state = run(state, per * x, progress=False)
        states.append((x, np.array(state.positions), float(np.sqrt(np.mean(
            eccentricities(state) ** 2)))))
    fig, axes = plt.subplots(2, len(fig_periods), figsize=(4 * len(fig_periods), 7.5))
    for col, (x, pos, ecc) in enumerate(states):
        ax = axes[0, col]
        ax.plot(pos[:, 0], pos[:, 1], ".", ms=3)
        ax.set_aspect("equal")
        ax.set_xlim(-1.1, 1.1)
        ax.set_ylim(-1.1, 1.1)
        ax.set_title(f"{x:g} rotation periods")
        ax2 = axes[1, col]
        phi = np.arctan2(pos[:, 1], pos[:, 0])
        ax2.plot(phi, np.hypot(pos[:, 0], pos[:, 1]) - RING.radius, ".", ms=3)
        ax2.set_xlabel("azimuth")
        ax2.set_ylabel("r - a")
        ax2.set_title(f"rms width {records[col]['width']:.2e}, rms e {ecc:.2e}", fontsize=9)
    fig.suptitle(f"Fig. 2: single ring, {_ring_text()}, noise {amp:.2e}")
    name = "fig2_ring.png"
    fig.savefig(config.out / name, dpi=100, bbox_inches="tight")
    plt.close(fig)
    w = [r["width"] for r in records]
    e = [r["ecc_rms"] for r in records]
    verdict = fig2_verdict(w, e, width, fig_periods)
    return Claim(
        id="fig2",
        claim="Fig. 2: the ring at 0.2, 4.1 and 5.8 rotation periods: slight oscillation, "
              "broadened, then broadened significantly with particles on eccentric orbits",
        paper_value="snapshots at 0.2, 4.1, 5.8 rotation periods",
        toolkit_value="rms width " + ", ".join(f"{x:.2e}" for x in w) + "; rms eccentricity "
                      + ", ".join(f"{x:.2e}" for x in e) + " at " + ", ".join(
                          f"{x:g}" for x in fig_periods) + " periods",
        verdict=verdict,
        evidence=(f"Noise {amp:.3g} (the amplitude whose predicted onset is 4 periods, see "
                  f"ring_onset), seed 1, h = {h:.5f}. Onset width {width:.3g}. Verdict rule: "
                  "confirmed if the snapshots are at the printed 0.2, 4.1 and 5.8 periods, "
                  "the ring is narrower than the onset width at 0.2 periods, at "
                  "least half of it at 4.1, its width grows 3x or more from 4.1 to 5.8 periods "
                  "and its rms eccentricity is 3x or more the 0.2-period value (the leapfrog's "
                  "shadow-orbit floor, ~3e-4) at 5.8. The growth after 4.1 periods is "
                  "non-linear and not fixed by the choice of noise."),
        data={"width": w, "ecc_rms": e, "noise": amp, "periods": list(fig_periods)},
        figures=(name,),
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("ring_growth_sph", claim_ring_growth), ("ring_onset", claim_ring_onset),
          ("fig2", claim_fig2))
