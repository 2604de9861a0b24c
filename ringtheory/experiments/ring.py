"""The single ring of sections 2-3: the growth measurement, the noisy-ring series and the Fig. 2 run.

Equations.  The paper's ring: n = 200 particles at radius a = 0.9, alpha = 0.07,
c = 0.05 (:data:`ringtheory.paper_setup.RING`), G M = 1, so a rotation period is
``2 pi a^(3/2)`` (:func:`period`).  A perturbation ``exp(i k theta + s t)`` grows at the
rate of the dispersion relation (15) (:func:`ringtheory.spectrum.growth_rates`, the
paper's model and the full linearisation), to first order ``3 g Phi`` (18).  The paper
states epsilon ~ 4/9 but not h; the break-up runs use the h that gives epsilon = 4/9
(:func:`paper_ring_h`, ``ringtheory.lattice.h_for_epsilon``, 0.784 particle spacings).
A ring seeded with white noise of rms ``noise`` in q and sigma reaches the onset width
``w = 0.1 h`` (:data:`~ringtheory.criteria.ONSET_WIDTH_OVER_H`) at the time
:func:`ringtheory.spectrum.predict_onset` gives from every mode's exact linear propagator.

What it measures.

* :func:`growth_table`: the SPH ring seeded with the linear eigenmode k
  (:func:`ringtheory.growth_measurement.measure_growth`), its measured growth rate at
  h = 1 and 1.5 particle spacings and k = 5 ... 100, beside (15) in both models and (18).
  Each measurement is cached in ``out/runs/growth_*.json``.
* :func:`onset_results`: the noisy-ring series -- the ring at h for epsilon = 4/9 with
  noise 1e-9, 1e-6 and the amplitude whose predicted onset is the paper's four periods
  (:func:`noise_for_onset`), two seeds each, sampled every 0.05 periods to 7; its
  measured onset (:func:`onset_time`) against the prediction.
* :func:`fig2_run`: the same ring at the four-period noise, seed 1, at Fig. 2's 0.2, 4.1
  and 5.8 rotation periods (0.2 and 1 in tiny mode): rms width, rms eccentricity and the
  particle positions.

No verdicts here: the rules are in :mod:`ringtheory.claims.ring`.

Run alone (tiny mode: one noisy ring for 3 periods, a few seconds)::

    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.experiments.ring import fig2_run, onset_results
    config = LedgerConfig(tiny=True, out="ring_runs")
    onsets = onset_results(config)       # measured and predicted onsets per noise and seed
    fig2 = fig2_run(config)

or ``python -m ringtheory.experiments.ring --help``.
"""
from __future__ import annotations

import math

import numpy as np

from ringtheory.criteria import ONSET_WIDTH_OVER_H
from ringtheory.engine import checkpointed_series, load_json, save_json
from ringtheory.model import rotation_period
from ringtheory.paper_setup import RING
from ringtheory.thresholds import first_crossing

__all__ = [
    "fig2_run",
    "growth_settings",
    "growth_table",
    "noise_for_onset",
    "onset_results",
    "onset_settings",
    "onset_time",
    "paper_ring_h",
    "period",
]


def period():
    """Rotation period of the paper's ring (code units).

    Examples
    --------
    >>> from ringtheory.experiments.ring import period
    >>> round(period(), 4)                                 # 2 pi 0.9^1.5
    5.3647
    """
    return rotation_period(RING.radius)


def paper_ring_h():
    """h (code units) giving the paper's epsilon = 4/9 on the n = 200 ring at radius 0.9.

    Examples
    --------
    >>> from ringtheory.experiments.ring import paper_ring_h
    >>> from ringtheory.paper_setup import RING
    >>> h = paper_ring_h()
    >>> round(h, 5), round(h / (RING.dtheta * RING.radius), 3)      # in particle spacings
    (0.02217, 0.784)
    """
    from ringtheory.lattice import h_for_epsilon

    return h_for_epsilon(RING.n, RING.epsilon) * RING.radius


def growth_settings(config):
    """The (h in particle spacings, k) grid of the growth measurement in the configuration's mode.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.ring import growth_settings
    >>> growth_settings(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    {'h_factors': (1.0,), 'ks': (50, 100)}
    """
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
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.engine import save_json
    >>> from ringtheory.experiments.ring import growth_table
    >>> from ringtheory.paper_setup import RING
    >>> from ringtheory.spectrum import growth_rates
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> spec = growth_rates(RING.n, RING.radius, RING.dtheta * RING.radius, RING.alpha, RING.c,
    ...                     model="paper")
    >>> for k in (50, 100):
    ...     _ = save_json(config.run_dir / f"growth_n200_h1_k{k}.json",
    ...                   {"measured": 1.002 * float(spec.growth_rate[k]), "stderr": 1e-5})
    >>> [(r["h_factor"], r["k"], round(r["measured"] / r["paper"], 4)) for r in growth_table(config)]
    [(1.0, 50, 1.002), (1.0, 100, 1.002)]
    """
    from ringtheory.growth_measurement import measure_growth
    from ringtheory.spectrum import first_order_growth, growth_rates

    spacing = RING.dtheta * RING.radius
    s = growth_settings(config)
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
    >>> from ringtheory.experiments.ring import onset_time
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
    """Noise amplitude whose predicted onset (``predict_onset``) is ``periods`` rotations.

    Examples
    --------
    >>> from ringtheory.experiments.ring import noise_for_onset, paper_ring_h
    >>> h = paper_ring_h()
    >>> f"{noise_for_onset(4.0, h, 0.1 * h):.2e}"          # the paper's four periods
    '...e-...'
    """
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


def onset_settings(config):
    """Noise amplitudes (None: the four-period amplitude), seeds and run length (rotation
    periods) of the noisy-ring series in the configuration's mode.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.ring import onset_settings
    >>> onset_settings(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    {'amplitudes': (0.0001,), 'seeds': (1,), 'periods': 3.0}
    """
    if config.tiny:
        return {"amplitudes": (1e-4,), "seeds": (1,), "periods": 3.0}
    return {"amplitudes": (1e-9, 1e-6, None), "seeds": (1, 2), "periods": 7.0}


def onset_results(config):
    """The noisy-ring series of the configuration's mode (:func:`onset_settings`): per noise
    amplitude and seed, the measured onset (rms width first at 0.1 h) and its prediction.

    Returns
    -------
    dict
        ``h``, ``width`` (the onset width), ``amp4`` (the noise whose predicted onset is
        the paper's four periods), ``rows`` (``amplitude``, ``seed``,
        ``predicted_periods``, ``measured_periods`` (None: never), ``is_4_orbit_amplitude``)
        and ``periods`` (the run length).

    Examples
    --------
    The tiny mode's one ring at noise 1e-4 for 3 periods (about 2 s):

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.ring import onset_results
    >>> res = onset_results(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> [(r["amplitude"], round(r["predicted_periods"], 2), round(r["measured_periods"], 2))
    ...  for r in res["rows"]]
    [(0.0001, 1.17, 1.14)]
    """
    from ringtheory.spectrum import predict_onset

    h = paper_ring_h()
    width = ONSET_WIDTH_OVER_H * h
    s = onset_settings(config)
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




def fig2_run(config):
    """The noisy ring of Fig. 2: the four-period noise (:func:`noise_for_onset`), seed 1,
    h for epsilon = 4/9, at the printed 0.2, 4.1 and 5.8 rotation periods (tiny mode: 0.2
    and 1).

    Returns
    -------
    dict
        ``h``, ``width`` (the onset width 0.1 h), ``noise``, ``periods`` (the snapshot
        times in rotation periods), ``records`` (the checkpointed run's rms ``width`` and
        ``ecc_rms`` at each) and ``snapshots`` (``(periods, positions (n, 2) array, rms
        eccentricity)`` at each, from the same run again in memory, for the plot).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.ring import fig2_run
    >>> x = fig2_run(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> x["periods"], len(x["records"]), x["snapshots"][0][1].shape
    ((0.2, 1.0), 2, (200, 2))
    """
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
    return {"h": h, "width": width, "noise": amp, "periods": fig_periods, "records": records,
            "snapshots": states}


def _alone(config):
    fig2 = {k: v for k, v in fig2_run(config).items() if k != "snapshots"}
    return {"growth": growth_table(config), "onsets": onset_results(config), "fig2": fig2}


def main(argv=None):
    """Run the growth grid, the noisy-ring series and the Fig. 2 run alone
    (``python -m ringtheory.experiments.ring --help``); returns the exit code."""
    from ringtheory.experiments._cli import run_alone

    return run_alone(argv, name="ring", doc=__doc__, compute=_alone)


if __name__ == "__main__":
    raise SystemExit(main())
