"""The single ring of sections 2-3: the growth measurement, the noisy-ring series and the Fig. 2 run.

Equations.  The paper's ring (:data:`ringtheory.paper_setup.RING`, G M = 1); a
perturbation ``exp(i k theta + s t)`` grows at the rate of the dispersion relation (15)
(:func:`ringtheory.spectrum.growth_rates`), to first order ``3 g Phi`` (18); the break-up
runs use the h that gives epsilon = 4/9 (:func:`paper_ring_h`).

What it measures: the growth rates against (15) (:func:`growth_table`), the noisy-ring
onsets against their predictions (:func:`onset_results`) and Fig. 2 (:func:`fig2_run`).
No verdicts here: the rules are in :mod:`ringtheory.claims.ring`.

Run alone (tiny mode: one noisy ring for 3 periods, a few seconds)::

    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.experiments.ring import fig2_run, onset_results
    config = LedgerConfig(tiny=True, out="ring_runs")
    onsets = onset_results(config)       # measured and predicted onsets per noise and seed
    fig2 = fig2_run(config)

or ``python -m ringtheory.experiments.ring --help``.  Design notes:
``docs/design/experiments_ring.rst``.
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
    "SEED_PRECISIONS",
    "fig2_run",
    "growth_settings",
    "growth_table",
    "noise_for_onset",
    "onset_results",
    "onset_settings",
    "onset_time",
    "paper_ring_h",
    "period",
    "roundoff_seed",
]

#: the machine precisions whose round-off of the noise-free ring set-up seeds the break-up
#: runs: the paper does not state its code's precision, so both of the two candidates
SEED_PRECISIONS = ("float64", "float32")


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
                config.detail(f"    growth h={f:g} spacing, k={k}: running")
                m = measure_growth(RING.n, RING.radius, h, RING.alpha, RING.c, k,
                                   progress=config.verbose and config.progress)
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


def _lattice_perturbation(scene):
    """(q, sigma, dq, dsigma) of a single-ring scene against its exact lattice.

    The lattice ``a (cos Theta_i, sin Theta_i)``, ``Theta_i = 2 pi i / n``, and its circular
    velocity are computed in 30 digits (mpmath), so that float64 round-off (~1e-16) is
    resolved: displacements projected on the exact radial and azimuthal directions, / a;
    velocity errors / (a Omega).
    """
    import mpmath

    n = len(scene.positions)
    with mpmath.workdps(30):
        a = mpmath.mpf(scene.ring_radii[0])
        vk = mpmath.sqrt(mpmath.mpf(scene.gm) / a)          # circular speed, a Omega
        pert = []
        for (x, y), (u, v), i in zip(scene.positions.tolist(), scene.velocities.tolist(),
                                     range(n)):
            th = 2 * mpmath.pi * i / n
            c, s = mpmath.cos(th), mpmath.sin(th)
            dx, dy = mpmath.mpf(x) - a * c, mpmath.mpf(y) - a * s
            du, dv = mpmath.mpf(u) + vk * s, mpmath.mpf(v) - vk * c
            pert.append([float((dx * c + dy * s) / a), float((-dx * s + dy * c) / a),
                         float((du * c + dv * s) / vk), float((-du * s + dv * c) / vk)])
    return tuple(np.array(pert).T)


def roundoff_seed(h, precision="float64"):
    """The paper's ring without noise, positions and velocities rounded to ``precision``,
    and the perturbation that rounding leaves: the set-up's own seed of the break-up.

    The exact lattice (``a (cos Theta_i, sin Theta_i)``, circular speed) is computed in
    30-digit arithmetic (mpmath) and the scene's positions and velocities measured
    against it: ``q_i`` and ``sigma_i`` are the radial and azimuthal displacements / a,
    ``dq_i``, ``dsigma_i`` the velocity errors / (a Omega).  ``"float32"`` rounds the
    float64 scene's positions and velocities to single precision (a set-up stored in
    single precision; the run itself stays float64).

    Parameters
    ----------
    h : float > 0
        Smoothing length.
    precision : {"float64", "float32"}

    Returns
    -------
    (Scene, dict)
        The scene and its seed: ``precision``, ``q_rms``, ``sigma_rms``, ``dq_rms``,
        ``dsigma_rms`` and ``fast_band_power`` (mean ``|Q_k|^2 + |S_k|^2`` over the modes
        within 10 % of the fastest growth rate, over its mean for all k = 1 ... n-1: 1
        for white noise, which :func:`ringtheory.spectrum.predict_onset` assumes).

    Examples
    --------
    >>> from ringtheory.experiments.ring import paper_ring_h, roundoff_seed
    >>> scene, seed = roundoff_seed(paper_ring_h(), "float32")
    >>> 1e-9 < seed["q_rms"] < 1e-7, 1e-9 < seed["sigma_rms"] < 1e-7    # ~ 2^-24 / sqrt(3)
    (True, True)
    >>> _, seed64 = roundoff_seed(paper_ring_h())
    >>> 1e-18 < seed64["q_rms"] < 1e-15
    True
    """
    from ringtheory import _validation as V
    from ringtheory.sph import ring

    h = V.positive_scalar(h, "h")
    if precision not in SEED_PRECISIONS:
        raise ValueError(f"precision must be one of {SEED_PRECISIONS}, got {precision!r}")
    scene = ring(RING.n, RING.radius, h=h, alpha=RING.alpha, c=RING.c)
    if precision == "float32":
        scene = scene.with_(
            positions=np.asarray(scene.positions, np.float32).astype(float),
            velocities=np.asarray(scene.velocities, np.float32).astype(float))
    q, sigma, dq, dsigma = _lattice_perturbation(scene)
    rates = _ring_spectrum(h).growth_rate
    k = np.arange(1, RING.n)
    power = (np.abs(np.fft.fft(q)) ** 2 + np.abs(np.fft.fft(sigma)) ** 2)[1:]
    fast = rates[np.minimum(k, RING.n - k)] >= 0.9 * np.max(rates)    # (rates of k = n - k)
    rms = lambda z: float(np.sqrt(np.mean(z ** 2)))  # noqa: E731
    return scene, {"precision": precision, "q_rms": rms(q), "sigma_rms": rms(sigma),
                   "dq_rms": rms(dq), "dsigma_rms": rms(dsigma),
                   "fast_band_power": float(np.mean(power[fast]) / np.mean(power)),
                   "fast_band_k": [int(k[fast][0]), int(k[fast][-1])]}


def onset_settings(config):
    """Noise amplitudes, seeds and run length (rotation periods) of the noisy-ring series,
    and the run lengths of the round-off-seeded rings, in the configuration's mode.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.ring import onset_settings
    >>> onset_settings(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    {'amplitudes': (0.0001,), 'seeds': (1,), 'periods': 3.0, 'roundoff_periods': {'float32': 6.0}}
    """
    if config.tiny:
        return {"amplitudes": (1e-4,), "seeds": (1,), "periods": 3.0,
                "roundoff_periods": {"float32": 6.0}}
    # float64 round-off (~1e-16) takes ~13 periods to the onset width, float32 ~5
    return {"amplitudes": (1e-9, 1e-6), "seeds": (1, 2), "periods": 7.0,
            "roundoff_periods": {"float64": 16.0, "float32": 8.0}}


def _fitted_rate(records, width):
    """Least-squares e-folding rate (per code time) of the rms width between 1e-3 and 0.3
    of the onset ``width`` (the exponential phase: above the round-off floor's first
    transient, below the non-linear break-up), or None with fewer than 3 samples there."""
    t = np.array([r["t"] for r in records])
    w = np.array([r["width"] for r in records])
    sel = (w >= 1e-3 * width) & (w <= 0.3 * width)
    if np.count_nonzero(sel) < 3:
        return None
    return float(np.polyfit(t[sel], np.log(w[sel]), 1)[0])


def _roundoff_series(config, precision, n_periods, h, scene):
    per = period()
    times = [per * 0.05 * i for i in range(1, int(round(n_periods / 0.05)) + 1)]
    key = f"ring_roundoff_{precision}_h{h:.8g}_T{n_periods:g}"
    return checkpointed_series(config, key, lambda: scene, times, _ring_record,
                               label=f"noise-free ring, {precision} set-up")[0]


def onset_results(config):
    """The noisy-ring series and the round-off-seeded rings of the configuration's mode
    (:func:`onset_settings`): each measured onset (rms width first at 0.1 h) and its
    prediction from its seed.

    Returns
    -------
    dict
        ``h``, ``width`` (the onset width), ``rows`` (the noise series: ``amplitude``,
        ``seed``, ``predicted_periods``, ``measured_periods`` (None: never)),
        ``roundoff`` (per precision: the :func:`roundoff_seed` record, its
        ``predicted_periods`` and ``measured_periods``, the fitted e-folding rate of the
        width ``fitted_rate`` beside the fastest linear rate ``fastest_rate``, both per
        rotation period), ``periods`` (the noise series' run length) and
        ``noise_for_printed_onset`` (the white noise whose predicted onset is the printed
        four periods: reported, not used).

    Examples
    --------
    The tiny mode's one ring at noise 1e-4 for 3 periods and the float32 set-up for 6
    (a few seconds):

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.ring import onset_results
    >>> res = onset_results(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> [(r["amplitude"], round(r["predicted_periods"], 2), round(r["measured_periods"], 2))
    ...  for r in res["rows"]]
    [(0.0001, 1.17, 1.14)]
    >>> [(r["precision"], round(r["predicted_periods"], 1), round(r["measured_periods"], 1))
    ...  for r in res["roundoff"]]
    [('float32', 5.0, 4.9)]
    """
    from ringtheory.spectrum import predict_onset

    h = paper_ring_h()
    width = ONSET_WIDTH_OVER_H * h
    s = onset_settings(config)
    spec = _ring_spectrum(h)
    per = period()
    rows = []
    for a in s["amplitudes"]:
        pred = predict_onset(spec, a, width)
        for seed in s["seeds"]:
            recs = _noisy_ring_series(config, a, seed, s["periods"], h,
                                      f"noisy ring {a:.2e} seed {seed}")
            t_on = onset_time(recs, width)
            rows.append({"amplitude": a, "seed": seed, "predicted_periods": pred.periods,
                         "measured_periods": None if t_on is None else t_on / per})
    roundoff = []
    for precision, n_periods in s["roundoff_periods"].items():
        scene, info = roundoff_seed(h, precision)
        pred = predict_onset(spec, info["q_rms"], width, azimuthal_amplitude=info["sigma_rms"])
        recs = _roundoff_series(config, precision, n_periods, h, scene)
        t_on = onset_time(recs, width)
        rate = _fitted_rate(recs, width)
        roundoff.append({**info, "predicted_periods": float(pred.periods),
                         "measured_periods": None if t_on is None else t_on / per,
                         "fitted_rate": None if rate is None else rate * per,
                         "fastest_rate": float(np.max(spec.growth_rate)) * per,
                         "run_periods": n_periods})
    return {"h": h, "width": width, "rows": rows, "roundoff": roundoff, "periods": s["periods"],
            "noise_for_printed_onset": noise_for_onset(RING.onset_periods, h, width)}


def fig2_run(config):
    """The round-off-seeded rings of Fig. 2 (:func:`roundoff_seed`, every precision of
    :data:`SEED_PRECISIONS`), h for epsilon = 4/9, at the printed 0.2, 4.1 and 5.8
    rotation periods (tiny mode: float32 only, at 0.2 and 1).

    Returns
    -------
    dict
        ``h``, ``width`` (the onset width 0.1 h), ``periods`` (the snapshot times in
        rotation periods) and ``runs``: per precision ``precision``, ``seed`` (the
        :func:`roundoff_seed` record), ``records`` (the checkpointed run's rms ``width``
        and ``ecc_rms`` at each time) and ``snapshots`` (``(periods, positions (n, 2)
        array, rms eccentricity)`` at each, from the same run again in memory, for the plot).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.ring import fig2_run
    >>> x = fig2_run(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> run = x["runs"][0]
    >>> x["periods"], run["precision"], len(run["records"]), run["snapshots"][0][1].shape
    ((0.2, 1.0), 'float32', 2, (200, 2))
    """
    from ringtheory.sph import eccentricities, run

    h = paper_ring_h()
    width = ONSET_WIDTH_OVER_H * h
    per = period()
    fig_periods = RING.fig2_periods if not config.tiny else (0.2, 1.0)
    precisions = SEED_PRECISIONS if not config.tiny else ("float32",)
    runs = []
    for precision in precisions:
        scene, info = roundoff_seed(h, precision)
        records = checkpointed_series(config, f"fig2_roundoff_{precision}_h{h:.8g}",
                                      lambda sc=scene: sc, [per * x for x in fig_periods],
                                      _ring_record, label=f"Fig. 2 ring, {precision} set-up")[0]
        # positions for the plot (cheap: the same run again, in memory)
        states = []
        state = scene
        for x in fig_periods:
            state = run(state, per * x, progress=False)
            states.append((x, np.array(state.positions), float(np.sqrt(np.mean(
                eccentricities(state) ** 2)))))
        runs.append({"precision": precision, "seed": info, "records": records,
                     "snapshots": states})
    return {"h": h, "width": width, "periods": fig_periods, "runs": runs}


def _alone(config):
    fig2 = fig2_run(config)
    fig2["runs"] = [{k: v for k, v in r.items() if k != "snapshots"} for r in fig2["runs"]]
    return {"growth": growth_table(config), "onsets": onset_results(config), "fig2": fig2}


def main(argv=None):
    """Run the growth grid, the noisy-ring series and the Fig. 2 run alone
    (``python -m ringtheory.experiments.ring --help``); returns the exit code."""
    from ringtheory.experiments._cli import run_alone

    return run_alone(argv, name="ring", doc=__doc__, compute=_alone)


if __name__ == "__main__":
    raise SystemExit(main())
