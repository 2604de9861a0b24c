"""The three figures of the annulus claims: Fig. 1, the resolution study, the inner edge.

Each takes the analysis of :mod:`ringtheory.claims.annulus_analysis` and writes
one PNG into the report directory, returning its file name.
"""
from __future__ import annotations

import numpy as np

from ringtheory.claims.annulus_analysis import (
    BREAKUP_SCATTER,
    revolution_r1,
    smoothed_exact_profile,
    split_times,
)
from ringtheory.paper_setup import ANNULUS

__all__ = ["plot_fig1", "plot_inner_edge", "plot_resolution"]


def plot_fig1(config, result, times):
    """Fig. 1: exact profiles (lines) and SPH ring profiles (points) at every saved time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    r = np.linspace(0.70, 1.00, 600)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(times) + 1))
    ax.plot(r, smoothed_exact_profile(r, 1e-9, ANNULUS.nu, 0.0), color=colors[0], lw=1,
            label="t = 0 (eq. 1)")
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(result["rows"]) + 1))
    for row, col in zip(result["rows"], colors[1:]):
        late = not any(abs(row["t"] - t) < 1e-12 for t in times)
        ax.plot(r, smoothed_exact_profile(r, row["t"], ANNULUS.nu, 0.0), color=col, lw=1.2,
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


def plot_resolution(config, results, s):
    """Cost against error over the resolutions of the Fig. 1 study."""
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


def plot_inner_edge(config, records, dr, h, n_rings, onset):
    """Scatter of the inner, middle and outer rings, and the gap of the first two, in time."""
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
