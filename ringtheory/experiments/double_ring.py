"""Two concentric rings closer and farther apart than 2h (section 3): the runs and what they measure.

Equations.  ``ringtheory.sph.double_ring(separation, n=200, radius=0.9)`` with the single
ring's h, alpha, c and onset noise; two rings count as one when
``|R_1 - R_0| <= 2 sqrt((w_0^2 + w_1^2)/2)``.

What it measures (:func:`double_ring_series`, :func:`double_ring_run`): per separation,
with fixed and adaptive h, each ring's onset, when the two become indistinguishable, and
the final and largest separation.  No verdicts here: the rule is in
:mod:`ringtheory.claims.double_ring`.

Run alone (tiny mode: four short double rings, a few seconds)::

    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.experiments.double_ring import double_ring_series
    x = double_ring_series(LedgerConfig(tiny=True, out="double_ring_runs"))
    x["runs"]["fixed"]                   # one row per separation

or ``python -m ringtheory.experiments.double_ring --help``.  Design notes:
``docs/design/experiments_double_ring.rst``.
"""
from __future__ import annotations

import numpy as np

from ringtheory.criteria import ONSET_WIDTH_OVER_H
from ringtheory.engine import checkpointed_series
from ringtheory.model import rotation_period
from ringtheory.paper_setup import RING
from ringtheory.thresholds import first_crossing

__all__ = ["SMOOTHINGS", "double_ring_rows", "double_ring_run", "double_ring_series",
           "double_ring_settings"]


#: the smoothing modes run (the verdict reads the first)
SMOOTHINGS = ("fixed", "adaptive")


def double_ring_settings(config):
    """Separations (in h) and run length; ``adaptive_separations`` are the adaptive runs'
    (quick mode: the two nearest 2h on either side, to keep the quick ledger short -- an
    adaptive step costs several fixed ones; ``--full``: all four).  The quick and full
    runs go to 10 periods, past the printed 8 orbits the rule reads; the tiny framework
    test's 2 periods do not reach them (its verdict is not meant to be read; the rule is
    the same).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.double_ring import double_ring_settings
    >>> double_ring_settings(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    {'separations': (1.0, 3.0), 'adaptive_separations': (1.0, 3.0), 'periods': 2.0}
    """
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

    Examples
    --------
    Rings 3 h apart (about radius 0.9) for 0.1 period, two records:

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.double_ring import double_ring_run
    >>> from ringtheory.experiments.ring import paper_ring_h
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> recs = double_ring_run(config, 3.0, 0.1, paper_ring_h(), noise=1e-4)
    >>> len(recs), round(recs[-1]["t"], 4), [round(r, 4) for r in recs[-1]["R"]]
    (2, 0.5365, [0.8668, 0.9333])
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


def double_ring_rows(config, s, h, noise, width, smoothing):
    """One row of measurements per separation of ``s`` (:func:`double_ring_settings`), for
    one smoothing mode: onsets (width first at ``width``) in periods at 0.9 and in each
    ring's own, the time the rings become one radial peak, separations and cost.

    Examples
    --------
    One fixed-h pair 3 h apart for 0.1 period (too short for an onset):

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.double_ring import double_ring_rows
    >>> from ringtheory.experiments.ring import paper_ring_h
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> h = paper_ring_h()
    >>> s = {"separations": (3.0,), "periods": 0.1}
    >>> [(r["separation_h"], r["onset_periods"]) for r in
    ...  double_ring_rows(config, s, h, 1e-4, 0.1 * h, "fixed")]
    [(3.0, [None, None])]
    """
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




def double_ring_series(config):
    """Every double-ring run of the mode, fixed and adaptive h, with the single ring's h and
    four-period noise.

    Returns
    -------
    dict
        ``settings`` (:func:`double_ring_settings`), ``h``, ``width`` (the onset width),
        ``noise`` and ``runs`` (``{"fixed": rows, "adaptive": rows}``,
        :func:`double_ring_rows`).

    Examples
    --------
    The tiny mode's four runs take ~6 s; :func:`double_ring_run` and
    :func:`double_ring_rows` show one.  The settings it reads:

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.double_ring import double_ring_settings
    >>> double_ring_settings(LedgerConfig(tiny=True, out=tempfile.mkdtemp(),
    ...                                   progress=False))["separations"]
    (1.0, 3.0)
    """
    from ringtheory.experiments.ring import noise_for_onset, paper_ring_h

    s = double_ring_settings(config)
    h = paper_ring_h()
    width = ONSET_WIDTH_OVER_H * h
    noise = noise_for_onset(RING.onset_periods, h, width)
    runs = {mode: double_ring_rows(config, s, h, noise, width, mode) for mode in SMOOTHINGS}
    return {"settings": s, "h": h, "width": width, "noise": noise, "runs": runs}


def _alone(config):
    return double_ring_series(config)


def main(argv=None):
    """Run every double-ring run alone (``python -m ringtheory.experiments.double_ring
    --help``); returns the exit code."""
    from ringtheory.experiments._cli import run_alone

    return run_alone(argv, name="double_ring", doc=__doc__, compute=_alone)


if __name__ == "__main__":
    raise SystemExit(main())
