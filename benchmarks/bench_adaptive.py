"""Benchmark: adaptive against fixed smoothing length on the paper's annulus.

Cost.  The paper's annulus (21 rings, 22,420 particles, h = 1.5 dr) is
advanced by the same KDK-predictor step (``ringtheory.sph.integrator.step``)
with ``smoothing="fixed"`` and ``smoothing="adaptive"``, in interleaved
rounds so that the load of a shared machine falls on both alike; it reports
the cost per step of each, their ratio (median over rounds), the number of
evaluations of the number density n_i that the h solve takes per step, and
the candidate pairs of both lists.  Only the in-run ratio means anything.

Chart (``--chart PNG``).  Runs an adaptive annulus (default 11 rings,
6,152 particles, h = 1.5 dr) to the times ``--times``, checkpointed as
snapshots in ``--out`` (an interrupted chart resumes from them), and plots
h_i against radius at each time.  It prints, per time, the h_i range, the
largest gap between neighbouring rings in units of their mean h and in
units of the scene's h (the fixed-h measure), the L1 error of the Lagrangian
ring profile against the exact solution and the fitted nu_eff / nu, both
exactly as the claims ledger measures them for fixed h
(``ringtheory.claims.annulus``).

Run:  python benchmarks/bench_adaptive.py [--steps 6 --rounds 3] [--n-rings 21 --n-particles 22420]
      python benchmarks/bench_adaptive.py --chart h_vs_r.png --times 0 0.5 1 2 4 8 16
The cost part takes about a minute at paper resolution; the chart about
1.5 s per step on a loaded machine (700 steps to t = 16 at 11 rings).
"""
from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np

from ringtheory import sph
from ringtheory.sph.integrator import step
from ringtheory.sph.state import DEFAULT_SKIN, _ensure_forces


def _scene(n_rings, n_particles, h_over_dr, smoothing):
    dr = 0.1 / n_rings
    return sph.annulus(n_rings, n_particles, h=h_over_dr * dr, smoothing=smoothing)


def _advance(state, dt, steps):
    """Wall time of ``steps`` steps, and the h-solve evaluations of each."""
    iters = []
    t0 = time.perf_counter()
    for _ in range(steps):
        step(state, dt)
        state.time += dt
        iters.append(state.h_iterations)
    return time.perf_counter() - t0, iters


def cost(args):
    fixed = _scene(args.n_rings, args.n_particles, args.h_over_dr, "fixed")
    adaptive = fixed.with_(smoothing="adaptive")
    dt = sph.stability_limits(fixed)["dt_default"]
    states = {"fixed": sph.initial_state(fixed), "adaptive": sph.initial_state(adaptive)}
    for st in states.values():
        _ensure_forces(st, DEFAULT_SKIN)
        _advance(st, dt, 1)                       # warm-up (first list, first solve)
    walls = {k: [] for k in states}
    iters = []
    for _ in range(args.rounds):
        for name, st in states.items():
            w, it = _advance(st, dt, args.steps)
            walls[name].append(w / args.steps)
            if name == "adaptive":
                iters += it
    f = statistics.median(walls["fixed"])
    a = statistics.median(walls["adaptive"])
    h = states["adaptive"].smoothing_lengths / fixed.h
    print(f"annulus {args.n_rings} rings, {fixed.n} particles, h = {args.h_over_dr:g} dr, "
          f"dt = {dt:.4g}, {args.rounds} interleaved rounds of {args.steps} steps "
          f"(to t = {states['fixed'].time:.3g})")
    print(f"fixed h:    {1e3 * f:9.1f} ms/step, {len(states['fixed'].pairs.i)} candidate pairs")
    print(f"adaptive h: {1e3 * a:9.1f} ms/step, {len(states['adaptive'].pairs.i)} candidate pairs, "
          f"h_i / h in [{h.min():.3f}, {h.max():.3f}]")
    print(f"adaptive / fixed cost per step: {a / f:.2f} (median of rounds)")
    print(f"h solve: {np.mean(iters):.2f} evaluations of n_i per step (min {min(iters)}, "
          f"max {max(iters)})")


def _ring_stats(state, hs):
    from ringtheory.claims.annulus_analysis import (
        _l1,
        fit_effective_nu,
        lagrangian_profile,
        smoothed_exact_profile,
    )
    from ringtheory.paper_setup import ANNULUS

    sc = state.scene
    idx = np.asarray(sc.ring_index)
    nr = len(sc.ring_radii)
    r = np.hypot(*np.asarray(state.positions).T)
    R = np.array([r[idx == k].mean() for k in range(nr)])
    hk = np.array([hs[idx == k].mean() for k in range(nr)])
    gaps = np.diff(R)
    out = {"R": R, "h_ring": hk, "gap_over_hij": float(np.max(gaps / (0.5 * (hk[1:] + hk[:-1])))),
           "gap_over_h": float(np.max(gaps) / sc.h)}
    if state.time > 0:
        nu = ANNULUS.nu
        masses = np.bincount(idx, weights=np.asarray(sc.masses))
        sig = lagrangian_profile(R, masses)
        out["L1"] = _l1(R, sig, smoothed_exact_profile(R, state.time, nu, 0.0))
        out["nu_ratio"] = fit_effective_nu(R, sig, state.time, 0.0, nu) / nu
    return out


def chart(args):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n_particles = args.n_particles
    if n_particles is None:
        n_particles = round(22420 * (args.n_rings / 21) ** 2)
    scene = _scene(args.n_rings, n_particles, args.h_over_dr, "adaptive")
    rev = 2 * math.pi * 0.8 ** 1.5
    state = sph.initial_state(scene)
    _ensure_forces(state, DEFAULT_SKIN)
    fig, ax = plt.subplots(figsize=(8, 5))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(args.times)))
    print(f"adaptive annulus: {args.n_rings} rings, {scene.n} particles, h = {args.h_over_dr:g} dr "
          f"= {scene.h:.4g}, eta_h = {scene.eta_h:.5f}")
    t_wall = time.perf_counter()
    for t, col in zip(sorted(args.times), colors):
        snap = out / f"adaptive_t{t:g}.npz"
        if snap.exists():
            state = sph.load_snapshot(snap)
        elif t > state.time:
            state = sph.run(state, t, progress=not args.no_progress,
                            snapshot_every=args.snapshot_every, snapshot_path=out / "snapshots")
            sph.save_snapshot(state, snap)
        hs = state.smoothing_lengths
        st = _ring_stats(state, hs)
        r = np.hypot(*np.asarray(state.positions).T)
        ax.plot(r, hs / scene.h, ".", ms=1, color=col, alpha=0.4)
        ax.plot(st["R"], st["h_ring"] / scene.h, "o-", ms=4, color=col,
                label=f"t = {t:g} ({t / rev:.2f} rev at r1)")
        line = (f"t = {t:6.3g} ({t / rev:5.2f} rev): h_i/h in [{hs.min() / scene.h:.3f}, "
                f"{hs.max() / scene.h:.3f}], ring means {np.round(st['h_ring'] / scene.h, 2)}; "
                f"max gap = {st['gap_over_hij']:.2f} h_ij = {st['gap_over_h']:.2f} h")
        if "L1" in st:
            line += f"; L1 = {st['L1']:.4f}, nu_eff/nu = {st['nu_ratio']:.3f}"
        print(line, flush=True)
    ax.set_xlabel("r")
    ax.set_ylabel("h_i / h")
    ax.set_title(f"adaptive h: {args.n_rings} rings, {scene.n} particles, h = {args.h_over_dr:g} dr "
                 "(dots particles, circles ring means)")
    ax.legend(fontsize=8)
    fig.savefig(args.chart, dpi=110, bbox_inches="tight")
    plt.close(fig)
    print(f"chart {args.chart}; wall {time.perf_counter() - t_wall:.1f} s")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--n-rings", type=int, default=None,
                   help="rings (default 21 for the cost, 11 for the chart)")
    p.add_argument("--n-particles", type=int, default=None,
                   help="particles (default 22420 (n_rings/21)^2, the paper's density)")
    p.add_argument("--h-over-dr", type=float, default=1.5, help="scene h in units of dr")
    p.add_argument("--steps", type=int, default=6, help="steps per round")
    p.add_argument("--rounds", type=int, default=3, help="interleaved rounds")
    p.add_argument("--chart", default=None, help="write the h_i(r) chart to this PNG")
    p.add_argument("--times", type=float, nargs="+", default=[0, 0.5, 1, 2, 4, 8, 16])
    p.add_argument("--out", default="bench_adaptive_runs", help="snapshot directory (chart)")
    p.add_argument("--snapshot-every", type=int, default=100)
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--cost", action="store_true", help="with --chart: measure the cost too")
    args = p.parse_args(argv)
    if args.chart:
        if args.n_rings is None:
            args.n_rings = 11
        chart(args)
    if args.cost or not args.chart:
        if args.n_rings is None:
            args.n_rings = 21
        if args.n_particles is None:
            args.n_particles = round(22420 * (args.n_rings / 21) ** 2)
        cost(args)


if __name__ == "__main__":
    main()
