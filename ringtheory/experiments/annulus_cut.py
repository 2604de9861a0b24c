"""The annulus's inner-edge break-up time against the kernel cut (section 1).

Equations.  The paper's Gaussian kernel ``W = exp(-r^2/h^2) / (pi h^2)`` has no stated
cut; every SPH code cuts it somewhere.  A truncated Gaussian jumps by ``e^{-R^2}`` of its
peak at the cut ``R h``, so a pair crossing the cut gives the particles a kick of that
relative size (the seed).  If the inner-edge break-up grows from such kicks at a rate
gamma, its time is ``t ~ ln(1/seed) / gamma = R^2 / gamma``: it grows with R until the
seed falls below round-off (``e^{-36} = 2.3e-16`` at 6h).

What it measures (:func:`cut_runs`).  The fixed-h annulus of the ``inner_edge_onset``
claim (h = :data:`~ringtheory.experiments.annulus.MAIN_H` dr, the scene of
:func:`ringtheory.experiments.annulus.make_scene`) with its kernel cut at each R of
:data:`CUTS`; ring 0's rms radial scatter every :data:`SAMPLE_REVOLUTIONS` revolutions at
r1, each run ended once it reaches the largest of
:data:`~ringtheory.criteria.INNER_EDGE_THRESHOLDS` dr or at :data:`MAX_REVOLUTIONS`
revolutions; per cut, ring 0's crossing of each threshold (:func:`cut_onsets`).  Quick
mode 7 rings, ``--full`` 21, tiny 3 rings at two cuts.  No verdicts here: the rule is
in :mod:`ringtheory.claims.annulus_cut`.

Run alone (tiny mode, a few seconds)::

    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.experiments.annulus_cut import cut_runs
    runs = cut_runs(LedgerConfig(tiny=True, out="cut_runs"))

or ``python -m ringtheory.experiments.annulus_cut --help``.
"""
from __future__ import annotations

import math

import numpy as np

from ringtheory.criteria import INNER_EDGE_THRESHOLDS
from ringtheory.engine import checkpointed_series
from ringtheory.experiments.annulus import (
    MAIN_H,
    MAX_REVOLUTIONS,
    inner_edge_onset,
    make_scene,
    revolution_r1,
)

__all__ = ["CUTS", "MAX_REVOLUTIONS", "SAMPLE_REVOLUTIONS", "cut_onsets", "cut_runs",
           "cut_settings"]

#: Kernel cuts (units of h) run: from the annulus's cheapest to past the round-off floor
#: (e^{-36} = 2.3e-16 at 6h).
CUTS = (3.0, 4.0, 5.0, 6.0, 7.0)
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
    {'n_rings': 3, 'cuts': (3.0, 4.0), 'max_rev': 0.3}
    """
    if config.tiny:
        return {"n_rings": 3, "cuts": (3.0, 4.0), "max_rev": 0.3}
    return {"n_rings": 21 if config.full else 7, "cuts": CUTS, "max_rev": MAX_REVOLUTIONS}


def _ring_scatter(state):
    """Each ring's rms radial scatter about its mean radius (code units)."""
    idx = np.asarray(state.scene.ring_index)
    r = np.hypot(state.positions[:, 0], state.positions[:, 1])
    count = np.bincount(idx)
    mean = np.bincount(idx, weights=r) / count
    var = np.bincount(idx, weights=(r - mean[idx]) ** 2) / count
    return {"scatter": [float(s) for s in np.sqrt(var)]}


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


def cut_runs(config):
    """One run per kernel cut of :func:`cut_settings`, increasing cut.

    Returns
    -------
    list of dict
        Per cut: ``cut`` (R), ``seed`` (``e^{-R^2}``), ``onsets`` (:func:`cut_onsets`),
        ``end_revolutions``, ``steps``, ``wall_s``.

    Examples
    --------
    The tiny mode's two cuts, too short to break up:

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_cut import cut_runs
    >>> runs = cut_runs(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> [(r["cut"], r["onsets"]["0.1"], round(r["end_revolutions"], 3)) for r in runs]
    [(3.0, None, 0.3), (4.0, None, 0.3)]
    """
    s = cut_settings(config)
    nr = s["n_rings"]
    rev = revolution_r1()
    base = make_scene(nr, MAIN_H)
    dr = base.params["dr"]
    times = [k * SAMPLE_REVOLUTIONS * rev
             for k in range(1, int(round(s["max_rev"] / SAMPLE_REVOLUTIONS)) + 1)]
    top = max(INNER_EDGE_THRESHOLDS)
    runs = []
    for cut in s["cuts"]:
        def scene(cut=cut):
            return make_scene(nr, MAIN_H).with_(support=cut)

        key = f"breakup_cut_v1_n{nr}_h{MAIN_H:g}dr_cut{cut:g}h_n{len(times)}"
        records, _ = checkpointed_series(
            config, key, scene, times, _ring_scatter, label=f"annulus {nr} rings, cut {cut:g}h",
            stop=lambda recs: recs[-1]["scatter"][0] >= top * dr)
        cpu = records[-1]["wall"] if records else 0.0
        runs.append({"cut": float(cut), "seed": math.exp(-cut * cut),
                     "onsets": cut_onsets(records, dr), "end_revolutions":
                     records[-1]["t"] / rev if records else 0.0,
                     "steps": records[-1]["step"] if records else 0, "wall_s": cpu})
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
