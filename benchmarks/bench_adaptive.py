"""Benchmark: adaptive against fixed smoothing length on the paper's annulus.

Cost.  The paper's annulus (21 rings, 22,420 particles, h = 1.5 dr) is
advanced by the same KDK-predictor step (``ringtheory.sph.integrator.step``)
with ``smoothing="fixed"`` and ``smoothing="adaptive"``, in interleaved
rounds so that the load of a shared machine falls on both alike; it reports
the cost per step of each, their ratio (median over rounds), the number of
evaluations of the number density n_i that the h solve takes per step, and
the candidate pairs of both lists.  Only the in-run ratio means anything.

Revolutions (``--revolutions R``).  The same comparison over the first R
revolutions at r1 (the annulus's inner edge, ``ringtheory.paper_setup.ANNULUS.r1``
as the scene builder takes it; period ``ringtheory.model.rotation_period``), in
interleaved blocks of ``--block`` steps, from t = 0: per code the ms per step,
the microseconds per particle-step (wall and CPU), the pair-list builds and the
h-solve evaluations, and the ratio adaptive / fixed of the whole run.  At
paper resolution two revolutions are ~920 steps of each code (a few minutes).
It also counts, at each block's end, the pairs that interact (closer than
``support h``, or ``support max(h_i, h_j)``): every code must visit them, so their
ratio is the floor of adaptive / fixed per particle-step for a code whose cost per
interacting pair is the fixed path's.  The adaptive h keeps each particle's
neighbour number as the annulus spreads, the fixed h's falls, so on this scene the
floor grows with time; the code's own share is the cost per interacting pair-step.

Cost chart (``--chart-cost PNG``).  For the adaptive path, the cost per step
(CPU time) against the h-solve tolerance (``--tolerances``) and the pair-list
skin (``--skins``, in units of h), each run from t = 0 over ``--revolutions``
(default 2) revolutions at r1 of an annulus (default 11 rings), with the fixed-h
run of the same scene as the baseline, and beside it the L1 error at the end
as the claims ledger measures it.  The L1 depends on the tolerance only (the
skin changes which zero-weight pairs the list carries, not the force).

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
      python benchmarks/bench_adaptive.py --revolutions 2
      python benchmarks/bench_adaptive.py --chart-cost cost.png [--n-rings 11]
      python benchmarks/bench_adaptive.py --chart h_vs_r.png --times 0 0.5 1 2 4 8 16
The cost part takes about a minute at paper resolution; the chart about
1.5 s per step on a loaded machine (700 steps to t = 16 at 11 rings).
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from ringtheory import sph
from ringtheory.model import rotation_period
from ringtheory.paper_setup import ANNULUS
from ringtheory.sph import smoothing
from ringtheory.sph.integrator import step
from ringtheory.sph.state import DEFAULT_SKIN, _ensure_forces


def _paper_density(n_rings):
    """Particles of an n_rings annulus at the paper's density (22,420 in 21 rings)."""
    return round(ANNULUS.n_particles * (n_rings / ANNULUS.n_rings) ** 2)


def _revolution(scene):
    """The rotation period at r1, the annulus's inner edge (the scene builder's default)."""
    return rotation_period(ANNULUS.r1, scene.gm)


def _scene(n_rings, n_particles, h_over_dr, smoothing):
    dr = 0.1 / n_rings
    return sph.annulus(n_rings, n_particles, h=h_over_dr * dr, smoothing=smoothing)


def _advance(state, dt, steps, skin=DEFAULT_SKIN, cpu=False):
    """Wall time of ``steps`` steps, and the h-solve evaluations of each (and, with
    ``cpu``, the process CPU time as a third value)."""
    iters = []
    c0 = time.process_time()
    t0 = time.perf_counter()
    for _ in range(steps):
        step(state, dt, skin)
        state.time += dt
        iters.append(state.h_iterations)
    wall = time.perf_counter() - t0
    if cpu:
        return wall, iters, time.process_time() - c0
    return wall, iters


def _interacting_pairs(state):
    """Pairs of the state's list that interact: closer than ``support h`` (fixed) or
    ``support max(h_i, h_j)`` (adaptive), the pairs any code must visit."""
    from ringtheory.sph.forces import _separations

    i, j = state.pairs.i, state.pairs.j
    _, _, r2 = _separations(state.positions, i, j)
    h = np.broadcast_to(np.asarray(state.smoothing_lengths, float), (state.n,))
    lim = state.scene.support * np.maximum(np.take(h, i), np.take(h, j))
    return int(np.count_nonzero(r2 < lim * lim))


def revolutions(args):
    """Fixed and adaptive h from t = 0 over ``args.revolutions`` revolutions at r1,
    interleaved in blocks of ``args.block`` steps."""
    fixed = _scene(args.n_rings, args.n_particles, args.h_over_dr, "fixed")
    adaptive = fixed.with_(smoothing="adaptive")
    dt = sph.stability_limits(fixed)["dt_default"]
    t_end = args.revolutions * _revolution(fixed)
    total = max(1, round(t_end / dt))
    states = {"fixed": sph.initial_state(fixed), "adaptive": sph.initial_state(adaptive)}
    wall = {k: 0.0 for k in states}
    cpu = {k: 0.0 for k in states}
    evals = []
    for name, st in states.items():           # the first list and force, timed as a step's
        c0, t0 = time.process_time(), time.perf_counter()
        _ensure_forces(st, args.skin)
        wall[name] += time.perf_counter() - t0
        cpu[name] += time.process_time() - c0
    done = 0
    blocks = []
    pair_steps = {k: 0 for k in states}            # candidate pairs summed over the steps
    # interacting pairs, sampled at each block's end (untimed) and weighted by its steps
    inter = {k: 0.0 for k in states}
    while done < total:
        k = min(args.block, total - done)
        per = {}
        for name, st in states.items():
            before = len(st.pairs.i)
            w, it, c = _advance(st, dt, k, args.skin, cpu=True)
            pair_steps[name] += k * 0.5 * (before + len(st.pairs.i))
            wall[name] += w
            cpu[name] += c
            per[name] = w
            if name == "adaptive":
                evals += it
            inter[name] += k * _interacting_pairs(st)
        blocks.append(per["adaptive"] / per["fixed"])
        done += k
        if not args.no_progress:
            print(f"  step {done}/{total}: adaptive / fixed {blocks[-1]:.2f} in this block, "
                  f"{wall['adaptive'] / wall['fixed']:.2f} so far", flush=True)
    n = fixed.n
    h = states["adaptive"].smoothing_lengths / fixed.h
    print(f"annulus {args.n_rings} rings, {n} particles, h = {args.h_over_dr:g} dr, dt = {dt:.4g}, "
          f"skin = {args.skin:g} h: {total} steps of each code to t = {total * dt:.4g} = "
          f"{total * dt / _revolution(fixed):.3f} revolutions at r1, interleaved in blocks of "
          f"{args.block}")
    for name, st in states.items():
        extra = ""
        if name == "adaptive":
            extra = (f", {np.mean(evals):.2f} h-solve evaluations of n_i per step "
                     f"({sum(evals)} in all, max {max(evals)}), h_i / h in "
                     f"[{h.min():.3f}, {h.max():.3f}] at the end")
        print(f"{name + ' h:':12s}{1e3 * wall[name] / total:8.1f} ms/step, "
              f"{1e6 * wall[name] / (total * n):6.2f} us/particle-step wall, "
              f"{1e6 * cpu[name] / (total * n):6.2f} us CPU; {st.pairs.builds} list builds, "
              f"{pair_steps[name] / total:.0f} candidate pairs per step on average "
              f"({len(st.pairs.i)} at the end), {1e9 * wall[name] / pair_steps[name]:.0f} ns "
              f"wall per candidate pair-step{extra}")
    print(f"adaptive / fixed per particle-step: {wall['adaptive'] / wall['fixed']:.2f} wall, "
          f"{cpu['adaptive'] / cpu['fixed']:.2f} CPU (whole run); blocks: median "
          f"{statistics.median(blocks):.2f}, range {min(blocks):.2f}..{max(blocks):.2f}")
    per_pair = (wall["adaptive"] / pair_steps["adaptive"]) / (wall["fixed"] / pair_steps["fixed"])
    print(f"adaptive / fixed per candidate pair-step: {per_pair:.2f} wall (the adaptive h keeps "
          f"its neighbour number as the annulus spreads; the fixed h's falls)")
    # The floor: a code must visit every interacting pair, so adaptive / fixed per
    # particle-step is at least (interacting pairs ratio) x (cost per interacting pair
    # ratio); the first factor is the physics of the two h, the second the code's.
    floor = inter["adaptive"] / inter["fixed"]
    per_inter = (wall["adaptive"] / inter["adaptive"]) / (wall["fixed"] / inter["fixed"])
    print(f"interacting pairs per step (sampled at each block's end): fixed "
          f"{inter['fixed'] / total:.0f}, adaptive {inter['adaptive'] / total:.0f}; adaptive / "
          f"fixed {floor:.2f}: the ratio per particle-step if an adaptive interacting pair "
          f"cost what a fixed one does; per interacting pair-step the adaptive code costs "
          f"{per_inter:.2f} x the fixed one (wall)")
    return {"ratio_wall": wall["adaptive"] / wall["fixed"], "ratio_cpu": cpu["adaptive"] / cpu["fixed"],
            "interacting_ratio": floor, "per_interacting_pair": per_inter}


def _timed_run(scene, dt, t_end, skin, tol=None):
    """Run ``scene`` from t = 0 to ``t_end`` by fixed steps; (state, CPU s per step, evals per
    step).  CPU time (both threads), not wall: on a shared machine the wall time of runs
    made one after the other measures the other loads as much as the code."""
    old = smoothing.H_TOLERANCE
    if tol is not None:
        smoothing.H_TOLERANCE = tol               # read by the integrator's h solve at each call
    try:
        state = sph.initial_state(scene)
        steps = max(1, round(t_end / dt))
        t0 = time.process_time()
        _ensure_forces(state, skin)
        ev = []
        for k in range(steps):
            step(state, dt, skin)
            state.time = (k + 1) * dt
            ev.append(state.h_iterations)
        return state, (time.process_time() - t0) / steps, float(np.mean(ev))
    finally:
        smoothing.H_TOLERANCE = old


def chart_cost(args):
    """Adaptive step cost against the h-solve tolerance and the skin, and the L1 at
    the end, over ``args.revolutions`` revolutions at r1."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fixed = _scene(args.n_rings, args.n_particles, args.h_over_dr, "fixed")
    adaptive = fixed.with_(smoothing="adaptive")
    dt = sph.stability_limits(fixed)["dt_default"]
    t_end = args.revolutions * _revolution(fixed)
    print(f"cost chart: annulus {args.n_rings} rings, {fixed.n} particles, h = "
          f"{args.h_over_dr:g} dr, dt = {dt:.4g}, {round(t_end / dt)} steps to t = {t_end:.4g} "
          f"({args.revolutions:g} revolutions at r1)", flush=True)
    rows = []
    base = {}
    for tol in args.tolerances:
        for skin in args.skins:
            if skin not in base:                 # the fixed-h baseline at this skin, just before
                st_f, sf, _ = _timed_run(fixed, dt, t_end, skin)
                base[skin] = (sf, _ring_stats(st_f, st_f.smoothing_lengths)["L1"])
                print(f"  fixed h, skin {skin:g}: {1e3 * sf:.1f} CPU ms/step, "
                      f"L1 = {base[skin][1]:.5f}", flush=True)
            st, sa, ev = _timed_run(adaptive, dt, t_end, skin, tol)
            l1 = _ring_stats(st, st.smoothing_lengths)["L1"]
            rows.append((tol, skin, sa, ev, st.pairs.builds, l1))
            print(f"  adaptive tol {tol:g}, skin {skin:g}: {1e3 * sa:.1f} CPU ms/step "
                  f"({sa / base[skin][0]:.2f} x fixed), {ev:.2f} evaluations/step, "
                  f"{st.pairs.builds} list builds, L1 = {l1:.8f}", flush=True)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.5))
    tols = sorted(set(r[0] for r in rows))
    for skin in args.skins:
        sel = [r for r in rows if r[1] == skin]
        sel.sort()
        ax.semilogx([r[0] for r in sel], [1e3 * r[2] for r in sel], "o-",
                    label=f"skin {skin:g} h ({np.mean([r[4] for r in sel]):.0f} list builds)")
        for r in sel:                             # h-solve evaluations per step at each point
            ax.annotate(f"{r[3]:.2f}", (r[0], 1e3 * r[2]), fontsize=7, xytext=(3, 3),
                        textcoords="offset points")
    for skin, (sf, _) in base.items():
        ax.axhline(1e3 * sf, ls=":", color="gray")
    ax.axhline(1e3 * 2 * base[DEFAULT_SKIN if DEFAULT_SKIN in base else args.skins[0]][0],
               ls="--", color="k", lw=0.8, label="2 x fixed h (target)")
    ax.set_xlabel("h-solve tolerance on n_i h_i^2")
    ax.set_ylabel("CPU ms per step (dotted: fixed h)")
    ax.text(0.02, 0.02, "labels: h-solve evaluations per step", transform=ax.transAxes, fontsize=8)
    ax.set_title(f"adaptive step cost, {args.n_rings} rings, {fixed.n} particles")
    ax.legend(fontsize=8)
    l1 = [np.mean([r[5] for r in rows if r[0] == t]) for t in tols]
    bx.semilogx(tols, l1, "s-", label="adaptive h")
    bx.axhline(base[args.skins[0]][1], ls=":", color="gray", label="fixed h")
    bx.set_xlabel("h-solve tolerance on n_i h_i^2")
    bx.set_ylabel(f"L1 at t = {t_end:.3g} ({args.revolutions:g} rev at r1)")
    bx.set_title("L1 against the exact solution (as the claims ledger)")
    bx.ticklabel_format(axis="y", useOffset=False)
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.chart_cost, dpi=110)
    plt.close(fig)
    print(f"chart {args.chart_cost}")
    return rows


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
    from ringtheory.experiments.annulus import (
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
        n_particles = _paper_density(args.n_rings)
    scene = _scene(args.n_rings, n_particles, args.h_over_dr, "adaptive")
    rev = _revolution(scene)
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
    p.add_argument("--revolutions", type=float, default=None,
                   help="compare the codes over this many revolutions at r1 from t = 0 "
                        "(with --chart-cost: the run length, default 2)")
    p.add_argument("--block", type=int, default=10, help="steps per interleaved block")
    p.add_argument("--skin", type=float, default=DEFAULT_SKIN, help="pair-list skin in h")
    p.add_argument("--chart-cost", default=None,
                   help="write the adaptive cost against tolerance and skin (and L1) to this PNG")
    p.add_argument("--tolerances", type=float, nargs="+", default=[1e-8, 1e-6, 1e-5, 3e-5, 1e-4])
    p.add_argument("--skins", type=float, nargs="+", default=[0.25, 0.5, 1.0])
    args = p.parse_args(argv)
    if args.chart_cost:
        if args.n_rings is None:
            args.n_rings = 11
        if args.n_particles is None:
            args.n_particles = _paper_density(args.n_rings)
        if args.revolutions is None:
            args.revolutions = 2.0
        chart_cost(args)
        return
    if args.revolutions is not None:
        if args.n_rings is None:
            args.n_rings = 21
        if args.n_particles is None:
            args.n_particles = _paper_density(args.n_rings)
        revolutions(args)
        return
    if args.chart:
        if args.n_rings is None:
            args.n_rings = 11
        chart(args)
    if args.cost or not args.chart:
        if args.n_rings is None:
            args.n_rings = 21
        if args.n_particles is None:
            args.n_particles = _paper_density(args.n_rings)
        cost(args)


if __name__ == "__main__":
    main()
