"""The annulus's inner-edge break-up time against the kernel cut (section 1).

Equations.  A Gaussian kernel truncated at ``R h`` jumps by ``e^{-R^2}`` of its peak
there, a seed; growing from it at a rate gamma, the break-up comes at
``t ~ ln(1/seed) / gamma = R^2 / gamma``, later as R grows, until round-off.

What it measures (:func:`cut_runs`, :func:`cut_onsets`): the fixed-h annulus of
``inner_edge_onset`` at each cut of :data:`CUTS`, ring 0's crossing of each scatter
threshold.  No verdicts here: the rule is in :mod:`ringtheory.claims.annulus_cut`.

Run alone (tiny mode, a few seconds)::

    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.experiments.annulus_cut import cut_runs
    runs = cut_runs(LedgerConfig(tiny=True, out="cut_runs"))

or ``python -m ringtheory.experiments.annulus_cut --help``.  Design notes:
``docs/design/experiments_annulus_cut.rst``.
"""
from __future__ import annotations

import math

import numpy as np

from ringtheory.criteria import BREAKUP_SCATTER, INNER_EDGE_THRESHOLDS
from ringtheory.engine import checkpointed_series
from ringtheory.experiments.annulus import (
    MAIN_H,
    MAX_REVOLUTIONS,
    inner_edge_onset,
    make_scene,
    revolution_r1,
)

__all__ = ["CUTS", "LINEAR_AMPLITUDE", "MAX_REVOLUTIONS", "SAMPLE_REVOLUTIONS", "SHIFTED_CUTS",
           "cut_onsets", "cut_runs", "cut_settings", "growing_mode", "linear_end"]

#: Kernel cuts (units of h) run: from the annulus's cheapest to past the round-off floor
#: (e^{-36} = 2.3e-16 at 6h).
CUTS = (3.0, 4.0, 5.0, 6.0, 7.0)
#: Cuts (units of h) also run with the other kernels of :mod:`ringtheory.sph.kernel`, per
#: kernel: ``"shifted"`` (the density's W - W(R h): is the density's jump the seed?) and
#: ``"shifted_force"`` (density and pair force both zero at the cut: is the force's jump
#: the seed?); quick mode runs the first cut only (3h: a few seconds each)
SHIFTED_CUTS = {"shifted": (3.0, 4.0), "shifted_force": (3.0, 4.0)}
#: ring 0's growing mode is linear up to this amplitude (dr): a tenth of the break-up
#: scatter :data:`~ringtheory.criteria.BREAKUP_SCATTER`
LINEAR_AMPLITUDE = 0.1 * BREAKUP_SCATTER
#: Checkpoint spacing, in revolutions at r1.
SAMPLE_REVOLUTIONS = 0.05


def cut_settings(config):
    """Ring number, cuts and run length (revolutions at r1) of the configuration's mode.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_cut import cut_settings
    >>> cut_settings(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    {'n_rings': 3, 'cuts': (3.0, 4.0), 'shifted_cuts': {'shifted_force': (3.0,)}, 'max_rev': 0.3}
    """
    if config.tiny:
        return {"n_rings": 3, "cuts": (3.0, 4.0), "shifted_cuts": {"shifted_force": (3.0,)},
                "max_rev": 0.3}
    variants = (SHIFTED_CUTS if config.full else
                {k: v[:1] for k, v in SHIFTED_CUTS.items()})
    return {"n_rings": 21 if config.full else 7, "cuts": CUTS, "shifted_cuts": variants,
            "max_rev": MAX_REVOLUTIONS}


def _ring_scatter(state):
    """Each ring's rms radial scatter about its mean radius (code units), and ring 0's
    azimuthal modes m = 1 ... N_0 // 2 of ``r - mean(r)`` in units of dr (``modes0``, the
    amplitudes of :func:`~ringtheory.experiments.annulus.ring_profile`'s ``modes``, all of
    them: the break-up grows near the particle spacing, m ~ N_0 / 2)."""
    idx = np.asarray(state.scene.ring_index)
    x = np.asarray(state.positions)
    r = np.hypot(x[:, 0], x[:, 1])
    count = np.bincount(idx)
    mean = np.bincount(idx, weights=r) / count
    var = np.bincount(idx, weights=(r - mean[idx]) ** 2) / count
    sel = idx == 0
    d = (r[sel] - mean[0]) / state.scene.params.get("dr", 1.0)
    phi = np.arctan2(x[sel, 1], x[sel, 0])
    m = np.arange(1, d.size // 2 + 1)
    amp = 2.0 / d.size * np.abs(np.exp(-1j * np.outer(m, phi)) @ d)
    return {"scatter": [float(s) for s in np.sqrt(var)], "modes0": [float(a) for a in amp]}


def cut_onsets(records, dr, thresholds=INNER_EDGE_THRESHOLDS):
    """Ring 0's crossing of each threshold (units of dr), in revolutions at r1 (None: never),
    by :func:`~ringtheory.experiments.annulus.inner_edge_onset`.

    Examples
    --------
    >>> from ringtheory.experiments.annulus_cut import cut_onsets
    >>> records = [{"t": 0.0, "scatter": [0.001, 0.0]}, {"t": 45.0, "scatter": [0.01, 0.0]},
    ...            {"t": 90.0, "scatter": [0.1, 0.001]}]
    >>> {k: round(v, 2) for k, v in cut_onsets(records, dr=0.1).items()}   # t = 45: 10 revolutions
    {'0.1': 10.01, '0.3': 14.78}
    """
    rev = revolution_r1()
    out = {}
    for thr in thresholds:
        c = inner_edge_onset(records, dr, thr) if records else None
        out[f"{thr:g}"] = None if c is None else c / rev
    return out


def _growing_m(records, dr):
    """Index (m - 1) of ring 0's largest mode at its break-up (the first sample with scatter
    >= BREAKUP_SCATTER dr; the last sample if it never breaks up)."""
    at = next((r for r in records if r["scatter"][0] >= BREAKUP_SCATTER * dr), records[-1])
    return int(np.argmax(at["modes0"]))


def linear_end(records, dr):
    """The first time ring 0's growing mode (:func:`growing_mode`'s m) reaches
    :data:`LINEAR_AMPLITUDE` dr, the end of its linear growth (None: never).

    Examples
    --------
    >>> from ringtheory.experiments.annulus_cut import linear_end
    >>> recs = [{"t": t, "scatter": [s * 0.1], "modes0": [1e-4, a]}
    ...         for t, s, a in ((1.0, 1e-3, 1e-6), (2.0, 1e-2, 1e-4), (3.0, 0.2, 1e-1))]
    >>> round(linear_end(recs, dr=0.1), 3)          # 1e-2 dr, log-linear between 2 and 3
    2.667
    """
    from ringtheory.thresholds import first_crossing

    m = _growing_m(records, dr)
    return first_crossing([r["t"] for r in records], [max(r["modes0"][m], 1e-300)
                                                      for r in records], LINEAR_AMPLITUDE)


def growing_mode(records, dr, t_end):
    """Ring 0's growing mode, its rate and its seed, from the recorded mode amplitudes.

    The growing mode is ring 0's largest azimuthal mode m (of ``r - mean r``, in dr) at its
    break-up (the first sample with scatter >= BREAKUP_SCATTER dr; the last sample if it
    never breaks up).  ``ln |a_m|`` is fitted by least squares against t over the samples
    up to ``t_end`` (the runs' common linear window, :func:`cut_runs`): the slope is the
    growth ``rate`` (e-folds per revolution at r1), the fitted value at t = 0 the
    extrapolated ``seed`` (dr); ``first`` is the amplitude measured at the first sample.

    Returns
    -------
    dict or None
        ``m``, ``rate_per_rev``, ``seed_dr``, ``first_dr``, ``window_rev`` ([first, last]
        sample time of the fit), ``samples``; None with fewer than 3 samples.

    Examples
    --------
    >>> import math
    >>> from ringtheory.experiments.annulus import revolution_r1
    >>> from ringtheory.experiments.annulus_cut import growing_mode
    >>> rev = revolution_r1()
    >>> recs = [{"t": k * rev, "scatter": [0.01 * 2.0 ** k], "modes0": [1e-6, 1e-9 * math.e ** (3 * k)]}
    ...         for k in range(1, 6)]
    >>> g = growing_mode(recs, dr=1.0, t_end=4 * rev)
    >>> g["m"], round(g["rate_per_rev"], 6), f"{g['seed_dr']:.2e}", g["samples"]
    (2, 3.0, '1.00e-09', 4)
    """
    m = _growing_m(records, dr)
    rev = revolution_r1()
    pts = [(r["t"] / rev, r["modes0"][m]) for r in records
           if r["t"] <= t_end * (1 + 1e-12) and r["modes0"][m] > 0]
    if len(pts) < 3:
        return None
    t, a = np.array(pts).T
    rate, icpt = (float(v) for v in np.polyfit(t, np.log(a), 1))
    return {"m": m + 1, "rate_per_rev": rate, "seed_dr": math.exp(icpt),
            "first_dr": float(a[0]), "window_rev": [float(t[0]), float(t[-1])],
            "samples": len(pts)}


def cut_runs(config):
    """One run per kernel cut of :func:`cut_settings`, increasing cut, then the other
    kernels' runs (``shifted_cuts``).

    Returns
    -------
    list of dict
        Per run: ``kernel`` (``"cut"``, ``"shifted"``, ``"shifted_force"``), ``cut`` (R), ``seed``
        (``e^{-R^2}``), ``onsets`` (:func:`cut_onsets`), ``growth``
        (:func:`growing_mode` over the runs' common linear window: up to the earliest
        :func:`linear_end`), ``linear_end_revolutions``, ``end_revolutions``, ``steps``,
        ``wall_s``.

    Examples
    --------
    The tiny mode's runs, too short to break up:

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_cut import cut_runs
    >>> runs = cut_runs(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> [(r["kernel"], r["cut"], r["onsets"]["0.1"], round(r["end_revolutions"], 3))
    ...  for r in runs]
    [('cut', 3.0, None, 0.3), ('cut', 4.0, None, 0.3), ('shifted_force', 3.0, None, 0.3)]
    """
    s = cut_settings(config)
    nr = s["n_rings"]
    rev = revolution_r1()
    base = make_scene(nr, MAIN_H)
    dr = base.params["dr"]
    times = [k * SAMPLE_REVOLUTIONS * rev
             for k in range(1, int(round(s["max_rev"] / SAMPLE_REVOLUTIONS)) + 1)]
    top = max(INNER_EDGE_THRESHOLDS)
    runs, kept = [], []
    for kernel, cut in ([("cut", c) for c in s["cuts"]]
                        + [(k, c) for k, cuts in s["shifted_cuts"].items() for c in cuts]):
        def scene(cut=cut, kernel=kernel):
            return make_scene(nr, MAIN_H).with_(support=cut, kernel=kernel)

        name = "" if kernel == "cut" else f"_{kernel}"
        key = f"breakup_cut_v2_n{nr}_h{MAIN_H:g}dr_cut{cut:g}h{name}_n{len(times)}"
        records, _ = checkpointed_series(
            config, key, scene, times, _ring_scatter,
            label=f"annulus {nr} rings, {kernel} kernel at {cut:g}h",
            stop=lambda recs: recs[-1]["scatter"][0] >= top * dr)
        cpu = records[-1]["wall"] if records else 0.0
        kept.append(records)
        runs.append({"kernel": kernel, "cut": float(cut), "seed": math.exp(-cut * cut),
                     "onsets": cut_onsets(records, dr),
                     "end_revolutions": records[-1]["t"] / rev if records else 0.0,
                     "steps": records[-1]["step"] if records else 0, "wall_s": cpu})
    # one linear window for every run: up to the earliest end of linear growth (the rate
    # varies in time, as ring 0 couples to ring 1 and separates, so rates are compared
    # over the same stretch); a run that never leaves it: its own last sample
    ends = [linear_end(r, dr) if r else None for r in kept]
    last = [r[-1]["t"] for r in kept if r]
    t_end = min([e for e in ends if e is not None] or last or [0.0])
    for run, records in zip(runs, kept):
        run["growth"] = growing_mode(records, dr, t_end) if records else None
        run["linear_end_revolutions"] = None if not records or linear_end(records, dr) is None \
            else linear_end(records, dr) / rev
    return runs


def _alone(config):
    return {"settings": cut_settings(config), "runs": cut_runs(config)}


def main(argv=None):
    """Run the kernel-cut runs alone (``python -m ringtheory.experiments.annulus_cut
    --help``); returns the exit code."""
    from ringtheory.experiments._cli import run_alone

    return run_alone(argv, name="annulus_cut", doc=__doc__, compute=_alone)


if __name__ == "__main__":
    raise SystemExit(main())
