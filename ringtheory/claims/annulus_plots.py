"""The figures of the annulus claims: Fig. 1, L1(t), the resolution study, the inner edge and
the x-y snapshot at the break-up.

Each takes the analysis of :mod:`ringtheory.experiments.annulus` and writes
one PNG into the report directory, returning its file name.
"""
from __future__ import annotations

import numpy as np

from ringtheory.experiments.annulus import (
    BREAKUP_SCATTER,
    revolution_r1,
    smoothed_exact_profile,
    split_times,
)
from ringtheory.paper_setup import ANNULUS

__all__ = ["plot_breakup_snapshot", "plot_fig1", "plot_inner_edge", "plot_l1_all",
           "plot_resolution", "plot_reynolds_scan"]


def _label(x):
    h = "adaptive h" if x["smoothing"] == "adaptive" else f"h = {x['h_over_dr']:g} dr"
    return f"{x['n_rings']} rings, {h}"


def plot_fig1(config, series, panels=6, name="fig1_annulus.png"):
    """Fig. 1: exact profiles (lines) and SPH ring profiles (points) up to the break-up.

    One panel per run of the main fixed h and of the adaptive h (the first of each in
    ``series``), at ``panels`` times spread over 0 .. min(break-up, ten revolutions)
    (revolutions about each run's own G M).  Written to ``name``.

    Examples
    --------
    A 3-ring run over 0.2 revolution, the picture written into ``config.out``:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.experiments.annulus import long_series, series_times
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> x = long_series(config, 3, "fixed", 1.5, None, series_times(0.2))   # 0.2 revolution
    >>> from ringtheory.claims.annulus_plots import plot_fig1
    >>> name = plot_fig1(config, [x])
    >>> name, (config.out / name).is_file()
    ('fig1_annulus.png', True)
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ringtheory.experiments.annulus import horizon_time, lagrangian_profile

    picks = []
    for kind in ("fixed", "adaptive"):
        got = [x for x in series if x["smoothing"] == kind]
        if got:
            picks.append(got[0])
    fig, axes = plt.subplots(1, max(len(picks), 1), figsize=(7 * max(len(picks), 1), 4.5),
                             squeeze=False)
    r = np.linspace(0.60, 1.10, 600)
    for ax, x in zip(axes[0], picks):
        rev = revolution_r1(x.get("gm", 1.0))
        horizon = horizon_time(x["breakup_revolutions"], x.get("gm", 1.0))
        t = np.asarray(x["t"])
        ok = np.flatnonzero(t <= horizon * (1 + 1e-12))
        if ok.size == 0:
            ok = np.arange(len(t))
        idx = sorted(set(np.linspace(0, ok[-1], min(panels, ok.size)).round().astype(int)))
        colors = plt.cm.viridis(np.linspace(0, 0.9, len(idx) + 1))
        ax.plot(r, smoothed_exact_profile(r, 1e-9, ANNULUS.nu, 0.0), color=colors[0], lw=1,
                label="t = 0 (eq. 1)")
        rec = x["records"]
        masses = x["ring_masses"]
        for i, col in zip(idx, colors[1:]):
            R = np.asarray(rec[i]["R"])
            ax.plot(r, smoothed_exact_profile(r, t[i], ANNULUS.nu, 0.0), color=col, lw=1.2)
            ax.plot(R, lagrangian_profile(R, masses), "o", color=col, ms=4,
                    label=f"{t[i] / rev:.2f} rev: L1 = {x['l1'][i]:.3f}")
        ax.set_xlabel("r")
        ax.set_ylabel("Sigma")
        b = x["breakup_revolutions"]
        re_ = f", Re = {x['reynolds']:.3g}" if x.get("gm", 1.0) != 1.0 else ""
        ax.set_title(f"{_label(x)}{re_}: lines exact, points SPH\n(to "
                     + (f"break-up at {b:.2f} rev)" if b is not None and b * rev < horizon * 1.0001
                        else f"{horizon / rev:.0f} revolutions at r1)"), fontsize=9)
        ax.legend(fontsize=7)
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


def plot_l1_all(config, series):
    """L1(t) against the exact solution for every run, on one chart.

    Examples
    --------
    A 3-ring run over 0.2 revolution, the picture written into ``config.out``:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.experiments.annulus import long_series, series_times
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> x = long_series(config, 3, "fixed", 1.5, None, series_times(0.2))   # 0.2 revolution
    >>> from ringtheory.claims.annulus_plots import plot_l1_all
    >>> name = plot_l1_all(config, [x])
    >>> name, (config.out / name).is_file()
    ('annulus_l1.png', True)
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    # one colour per run (the default cycle repeats after ten), adaptive runs dashed; a run
    # paused by the run budget ends in a cross
    colours = plt.get_cmap("tab20")(np.arange(len(series)) % 20)
    for x, colour in zip(series, colours):
        adaptive = x["smoothing"] == "adaptive"
        line, = ax.semilogy(x["revolutions"], np.maximum(x["l1"], 1e-6),
                            "--o" if adaptive else "-o", ms=2.5, color=colour,
                            label=_label(x) + (" (paused)" if x.get("paused") else ""))
        if x.get("paused") and x["revolutions"]:
            ax.plot(x["revolutions"][-1], max(x["l1"][-1], 1e-6), "x", ms=8, color=colour)
        b = x["breakup_revolutions"]
        if b is not None:
            ax.axvline(b, color=line.get_color(), ls=":", lw=1)
    ax.axhline(0.05, color="k", ls="--", lw=1, label="L1 = 0.05 (fig1 rule)")
    ax.axhline(0.1, color="grey", ls="--", lw=1)
    ax.axvline(ANNULUS.breakup_revolutions, color="r", lw=1, label="ten revolutions (paper)")
    ax.set_xlabel("revolutions at r1")
    ax.set_ylabel("L1 error of the ring profile")
    ax.set_title("Annulus: departure from the exact solution (dotted: break-up of each run)")
    ax.legend(fontsize=7)
    name = "annulus_l1.png"
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


def plot_resolution(config, results, s):
    """Cost against error over the resolutions of the Fig. 1 study.

    Examples
    --------
    The tiny mode's resolution study (3 and 5 rings):

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.experiments.annulus import annulus_settings, fig_results
    >>> from ringtheory.claims.annulus_plots import plot_resolution
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> name = plot_resolution(config, fig_results(config), annulus_settings(config))
    >>> name, (config.out / name).is_file()
    ('annulus_resolution.png', True)
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    cost = [results[n]["rows"][-1]["wall"] for n in sorted(results)]
    err = [np.mean([row["L1"] for row in split_times(results[n]["rows"], s["fig_times"])[0]])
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


def plot_inner_edge(config, x):
    """Every ring's scatter in time with the onset thresholds, the gap of rings 0-1, and
    ring 0's azimuthal m-mode amplitudes.

    Examples
    --------
    A 3-ring run over 0.2 revolution, the picture written into ``config.out``:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.experiments.annulus import long_series, series_times
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> x = long_series(config, 3, "fixed", 1.5, None, series_times(0.2))   # 0.2 revolution
    >>> from ringtheory.claims.annulus_plots import plot_inner_edge
    >>> name = plot_inner_edge(config, x)
    >>> name, (config.out / name).is_file()
    ('annulus_inner_edge.png', True)
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ringtheory.experiments.annulus import ONSET_THRESHOLDS

    records, dr, h, n_rings = x["records"], x["dr"], x["h"], x["n_rings"]
    t = np.asarray(x["revolutions"])
    sc = np.array([r["scatter"] for r in records]) / dr
    fig, ax = plt.subplots(1, 3, figsize=(15, 5), layout="constrained")
    colors = plt.cm.plasma(np.linspace(0, 0.85, n_rings))
    for k in range(n_rings):
        ax[0].semilogy(t, np.maximum(sc[:, k], 1e-12), color=colors[k], lw=1,
                       label=f"ring {k}" if k in (0, n_rings - 1) or n_rings <= 7 else None)
    for thr in ONSET_THRESHOLDS:
        ax[0].axhline(thr, color="k", ls=":", lw=0.8)
    ax[0].axhline(BREAKUP_SCATTER, color="k", ls="--", lw=1)
    ax[0].set_xlabel("revolutions at r1")
    ax[0].set_ylabel("rms radial scatter / dr")
    ax[0].set_title("dotted: onset thresholds; dashed: break-up", fontsize=8)
    # legends below the panels, never over the curves
    ax[0].legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=4)
    if n_rings > 1:
        ax[1].plot(t, [(r["R"][1] - r["R"][0]) / h for r in records])
        ax[1].axhline(2.0, color="k", ls=":", lw=1)
        ax[1].set_ylabel("gap between rings 0 and 1 / h")
        ax[1].set_xlabel("revolutions at r1")
        ax[1].set_title("dotted: 2h, the paper's separation", fontsize=8)
    amp = np.array([m[0] for m in x["modes"]])  # (samples, MODE_MAX), ring 0
    for m in (1, 2, 4, 6, 8, 12, 16, 24):
        if m <= amp.shape[1]:
            ax[2].semilogy(t, np.maximum(amp[:, m - 1], 1e-12), lw=1, label=f"m = {m}")
    ax[2].set_xlabel("revolutions at r1")
    ax[2].set_ylabel("ring 0: |A_m| / dr")
    ax[2].set_title("ring 0's azimuthal modes", fontsize=8)
    ax[2].legend(fontsize=7, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.15))
    fig.suptitle(f"Inner-edge break-up diagnostic ({_label(x)})")
    name = "annulus_inner_edge.png"
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


def _snapshot_runs(series):
    """The main fixed-h run and the first adaptive run of ``series`` (those that ran)."""
    picks = []
    for kind in ("fixed", "adaptive"):
        got = [x for x in series if x["smoothing"] == kind and x.get("snapshots")]
        if got:
            picks.append(got[0])
    return picks


def plot_breakup_snapshot(config, series, name="annulus_breakup_xy.png"):
    """x-y positions of the annulus at the break-up, like the paper's Fig. 2.

    One row per run (the main fixed h and the adaptive h): t = 0, the first checkpoint at
    which a ring's scatter reached the break-up threshold, and the first at which one
    reached a whole dr (or the end of the run when it never did), from the positions kept
    in the run's record (no re-run).

    Examples
    --------
    A 3-ring run over 0.2 revolution, the picture written into ``config.out``:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.experiments.annulus import long_series, series_times
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> x = long_series(config, 3, "fixed", 1.5, None, series_times(0.2))   # 0.2 revolution
    >>> from ringtheory.claims.annulus_plots import plot_breakup_snapshot
    >>> name = plot_breakup_snapshot(config, [x])
    >>> name, (config.out / name).is_file()
    ('annulus_breakup_xy.png', True)
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    picks = _snapshot_runs(series)
    cols = max((len(x["snapshots"]) for x in picks), default=1)
    # one x-y scale for every panel, so that radii compare across times and runs
    fig, axes = plt.subplots(max(len(picks), 1), cols, figsize=(4.2 * cols, 4.8 * max(len(picks), 1)),
                             squeeze=False, sharex=True, sharey=True, layout="constrained")
    for row, x in zip(axes, picks):
        rev = revolution_r1(x.get("gm", 1.0))
        ring = np.asarray(x["ring_index"])
        colors = plt.cm.plasma(np.linspace(0, 0.75, x["n_rings"]))[ring]
        for ax, snap in zip(row, x["snapshots"]):
            xy = np.asarray(snap["xy"])
            ax.scatter(xy[:, 0], xy[:, 1], s=0.6, c=colors, linewidths=0)
            ax.set_aspect("equal")
            why = snap["why"]
            what = ("start" if why == "start" else "; ".join(
                "end of run" if w == "end" else f"a ring's scatter >= {w:g} dr" for w in why))
            ax.set_title(f"{_label(x)}\n{snap['t'] / rev:.2f} rev at r1 ({what})", fontsize=8)
            ax.tick_params(labelsize=7, labelbottom=True, labelleft=True)
            ax.set_xlabel("x", fontsize=8)
            ax.set_ylabel("y", fontsize=8)
        for ax in row[len(x["snapshots"]):]:
            ax.axis("off")
    fig.suptitle("Annulus at the inner-edge break-up (x-y; colour: ring, inner dark)",
                 fontsize=10)
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


def plot_reynolds_scan(config, runs, name="reynolds_scan.png"):
    """Departure (L1 first >= 0.05) and inner-edge break-up (ring 0 at 0.1 dr) against the
    Reynolds number, log-log, one line per configuration, the paper's ten revolutions and
    the onset window marked.  ``runs``: the scan (``annulus_reynolds.scan_series``).

    Examples
    --------
    The tiny mode's scan (3 rings at two Reynolds numbers):

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.annulus_plots import plot_reynolds_scan
    >>> from ringtheory.experiments.annulus_reynolds import scan_series
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> name = plot_reynolds_scan(config, scan_series(config))
    >>> name, (config.out / name).is_file()
    ('reynolds_scan.png', True)
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ringtheory.experiments.annulus import onset_window
    from ringtheory.experiments.annulus_reynolds import by_configuration, run_summary

    fig, ax = plt.subplots(figsize=(11, 5), layout="constrained")
    lo, hi = onset_window()
    ax.axhspan(lo, hi, color="0.9", label=f"onset window {lo:.1f}-{hi:.0f} rev")
    ax.axhline(ANNULUS.breakup_revolutions, color="k", lw=0.8, ls=":",
               label="paper: ten revolutions")
    for i, (conf, xs) in enumerate(by_configuration(runs).items()):
        rows = [run_summary(x) for x in xs]
        col = plt.cm.tab10(i % 10)
        re_ = [r["reynolds"] for r in rows]
        dep = [r["l1_005_revolutions"] for r in rows]
        brk = [r["breakup_01_revolutions"] for r in rows]
        ax.plot([a for a, b in zip(re_, dep) if b], [b for b in dep if b], "o--", color=col,
                ms=4, label=f"{conf}: L1 > 0.05")
        ax.plot([a for a, b in zip(re_, brk) if b], [b for b in brk if b], "s-", color=col,
                ms=5, label=f"{conf}: ring 0 breaks up")
        # runs with no break-up by their end: a triangle at the end (a lower bound)
        none = [r for r, b in zip(rows, brk) if b is None]
        if none:
            ax.plot([r["reynolds"] for r in none], [r["end_revolutions"] for r in none], "^",
                    color=col, ms=8, mfc="none",
                    label=f"{conf}: no break-up by the run's end (a lower bound)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Re = r1^2 Omega(r1) / nu  (nu = 2.5e-4; G M = (Re nu)^2 / r1)")
    ax.set_ylabel("revolutions at r1")
    ax.set_title("The annulus against its Reynolds number\n(dashed, circles: departure, "
                 "L1 first > 0.05; solid, squares: ring 0 breaks up)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))   # beside the data
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name
