"""Benchmark: ringtheory.sph on the paper's annulus, as ratios measured in one run.

The paper's annulus (21 rings, 22,420 particles, section 1, figure 1) with the
scene's defaults.  Every figure is a ratio of two things timed in this run,
interleaved (the machine is shared; absolute timings mean little):

1. ``--against COMMIT``: simulated time per wall second against the
   integrator of an earlier commit, both with default settings and start-up
   included.  The old package is extracted with ``git archive COMMIT
   ringtheory`` and both run the same driver in a subprocess (``run(scene,
   0)`` for the start-up, then ``run`` through the checkpoint times).  Scene
   accuracy: the largest difference of particle radii at the last time (in
   units of the ring spacing dr) and the Fig. 1 L1 error (Lagrangian ring
   profile against the exact solution) at each checkpoint, for both, and how
   long both held; ``--floor-skin S`` adds this tree with another skin, whose
   differences are the round-off floor (after the annulus's break-up round-off
   grows: no change can be held to less).
2. Steady-state step against a deliberately straightforward baseline with
   the same h, support, scene and KDK-predictor scheme: ``cKDTree.query_pairs
   (support h, output_type="ndarray")`` every step, per-pair arrays for dx,
   r^2, W, rho (bincount), v.r and the viscous factor, and a bincount scatter
   of +-m f dx.  The two forces are checked against each other first.
3. Start-up (everything before the first step of a fresh ``run``) against
   the cost of 3 steady steps (pair-list rebuilds included).
4. Particle-steps per second at PySPH's settings (Gaussian cut at 3h,
   h = 0.0065, about 41 neighbours), for comparison with the figure measured
   for PySPH 1.0b2 on this machine: 0.18 M particle-steps/s with OpenMP on 2
   threads (0.115 M serial).  PySPH is not run here.

5. ``--breakdown T``: where the time of a run of this tree to t = T goes, per
   stretch of simulated time: pair-list builds, the periodic Lanczos
   re-checks of the viscous limit, and the rest (the force and the kicks);
   and the speed-up a run with free builds and re-checks would have, the
   ceiling of any pair-list or re-check policy.  Fractions of one run.

Also: the force with 1 and with 2 threads (the result is the same bit for
bit; the default is what measured faster), and with ``--out DIR`` a chart
``bench_sph.png`` of cost against accuracy for the kernel cut, the time step
and the skin, measured on a smaller annulus (``--chart-rings``) against a
reference run (4h cut, a quarter of the default step).

Run:
  python benchmarks/bench_sph.py --against 88145ce --out bench_out
  python benchmarks/bench_sph.py --against 88145ce --t-end 44.96 --floor-skin 0.55 --steps 2 --repeat 1
  python benchmarks/bench_sph.py --n-rings 3 --n-particles 300 --steps 3 --repeat 1   (a quick check)
  python benchmarks/bench_sph.py --steps 2 --repeat 1 --breakdown 44.96   (the ten-revolution run)
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from ringtheory import sph
from ringtheory.paper_setup import ANNULUS
from ringtheory.sph import _threads
from ringtheory.sph.integrator import step

#: Fig. 1 times (code units) checked for the L1 error
FIG1_TIMES = (0.25, 0.5, 1.0)
#: later times checked too when ``--t-end`` reaches them (the break-up is near t = 8)
LATER_TIMES = (2.0, 3.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0)

# The driver run by both the current and the old package, in a subprocess.
_DRIVER = r"""
import json, sys, time
import numpy as np
sys.path.insert(0, sys.argv[1])
from ringtheory import sph
n_rings, n_particles, out = int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
times = [float(t) for t in sys.argv[5].split(",")]
kw = {"skin": float(sys.argv[6])} if len(sys.argv) > 6 else {}
sc = sph.annulus(n_rings, n_particles)
t0 = time.perf_counter()
st = sph.run(sc, 0.0, progress=False, **kw)
startup = time.perf_counter() - t0
walls, pos = [], {}
for t in times:
    st = sph.run(st, t, progress=False, **kw)
    walls.append(time.perf_counter() - t0)
    pos["x%d" % len(walls)] = st.positions
np.savez(out, **pos)
print(json.dumps({"package": sph.__file__, "startup": startup, "walls": walls,
                  "steps": int(st.step), "dt": float(st.dt), "builds": int(st.pairs.builds),
                  "support": float(sc.support)}))
"""


def baseline_accelerations(x, v, m, sc):
    """The straightforward force: fresh query_pairs each call, per-pair arrays, bincount."""
    h, n = sc.h, len(m)
    p = cKDTree(x).query_pairs(sc.support * h, output_type="ndarray")
    i, j = p[:, 0], p[:, 1]
    d = x[i] - x[j]
    r2 = d[:, 0] ** 2 + d[:, 1] ** 2
    w = np.exp(-r2 / h ** 2) / (math.pi * h ** 2)
    rho = m / (math.pi * h ** 2) + np.bincount(i, m[j] * w, n) + np.bincount(j, m[i] * w, n)
    vr = (v[i, 0] - v[j, 0]) * d[:, 0] + (v[i, 1] - v[j, 1]) * d[:, 1]
    f = (sc.alpha * sc.c * h * vr / (r2 + sc.eta2) / (0.5 * (rho[i] + rho[j]))
         * (-2.0 / h ** 2) * w)
    acc = np.empty((n, 2))
    for k in range(2):
        acc[:, k] = np.bincount(i, m[j] * f * d[:, k], n) - np.bincount(j, m[i] * f * d[:, k], n)
    r2c = x[:, 0] ** 2 + x[:, 1] ** 2
    acc -= x / (r2c * np.sqrt(r2c))[:, None]
    return acc


class _Baseline:
    """The KDK-predictor scheme around the straightforward force."""

    def __init__(self, sc):
        self.sc = sc
        self.x, self.v, self.m = (np.array(sc.positions), np.array(sc.velocities),
                                  np.array(sc.masses))
        self.a = baseline_accelerations(self.x, self.v, self.m, sc)

    def step(self, dt):
        vh = self.v + 0.5 * dt * self.a
        self.x = self.x + dt * vh
        self.a = baseline_accelerations(self.x, vh + 0.5 * dt * self.a, self.m, self.sc)
        self.v = vh + 0.5 * dt * self.a


_CPU = {"ours": 0.0, "base": 0.0}


def _timed_steps(st, k, threads=None, cpu=None):
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(k):
        step(st, st.dt, threads=threads)
        st.time += st.dt
    if cpu:
        _CPU[cpu] += time.process_time() - c0
    return time.perf_counter() - t0


def _ring_l1(scene, positions, t):
    from ringtheory.experiments.annulus import _l1, lagrangian_profile, smoothed_exact_profile

    idx = np.asarray(scene.ring_index)
    r = np.hypot(positions[:, 0], positions[:, 1])
    R = np.bincount(idx, weights=r) / np.bincount(idx)
    M = np.bincount(idx, weights=np.asarray(scene.masses))
    return _l1(R, lagrangian_profile(R, M), smoothed_exact_profile(R, t, scene.params["nu"], 0.0))


def _radius_gap(a, b, dr):
    """Largest difference of the particles' radii between two runs, in ring spacings."""
    return float(np.abs(np.hypot(*a.T) - np.hypot(*b.T)).max()) / dr


def _old_package(commit, tmp):
    os.makedirs(tmp, exist_ok=True)
    out = subprocess.run(f"git -C {ROOT} archive {commit} ringtheory | tar -x -C {tmp}",
                         shell=True, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"cannot extract {commit}: {out.stderr}")
    return tmp


def _drive(path, args, times, out, skin=None):
    res = subprocess.run([sys.executable, "-c", _DRIVER, str(path), str(args.n_rings),
                          str(args.n_particles), out, ",".join(f"{t:.17g}" for t in times)]
                         + ([] if skin is None else [f"{skin:.17g}"]),
                         capture_output=True, text=True, cwd=tempfile.gettempdir())
    if res.returncode != 0:
        raise SystemExit(res.stderr[-3000:])
    info = json.loads(res.stdout.strip().splitlines()[-1])
    with np.load(out) as f:
        info["positions"] = [f[f"x{k + 1}"] for k in range(len(times))]
    return info


def against(args, sc):
    """Target 1: simulated time per wall second against an earlier commit.

    The scene accuracy is read at every checkpoint (the Fig. 1 times and, for a long
    ``--t-end``, :data:`LATER_TIMES`); with ``--floor-skin S`` this tree is also run with
    a skin of S h, which changes only when the lists are rebuilt, so its differences
    from the default run are the round-off floor that any faithful change must reach
    (the annulus is chaotic after its break-up: round-off grows there)."""
    times = sorted(set(t for t in FIG1_TIMES + LATER_TIMES if t < args.t_end) | {args.t_end})
    with tempfile.TemporaryDirectory() as tmp:
        old_path = _old_package(args.against, Path(tmp) / "old")
        runs = {"old": [], "new": []}
        for _ in range(args.repeat):
            for name, path in (("old", old_path), ("new", ROOT)):
                runs[name].append(_drive(path, args, times, str(Path(tmp) / f"{name}.npz")))
        floor = (None if args.floor_skin is None else
                 _drive(ROOT, args, times, str(Path(tmp) / "floor.npz"), skin=args.floor_skin))
    old, new = runs["old"][-1], runs["new"][-1]
    w_old = min(r["walls"][-1] for r in runs["old"])
    w_new = min(r["walls"][-1] for r in runs["new"])
    dr = sc.params["dr"]
    print(f"[1] annulus to t = {args.t_end:g} with default settings, start-up included "
          f"(best of {args.repeat}, interleaved):")
    for name, r in (("old", old), ("new", new)):
        w = min(q["walls"][-1] for q in runs[name])
        print(f"    {name:3s} ({args.against if name == 'old' else 'this tree'}): {w:7.2f} s "
              f"(start-up {min(q['startup'] for q in runs[name]):.2f} s, {r['steps']} steps of "
              f"dt = {r['dt']:.4g}, {r['builds']} pair-list builds, support {r['support']:g}h)")
    print(f"    speed-up in simulated time: {w_old / w_new:.2f}x (target >= 3x)")
    print("    scene accuracy (targets: radii within 0.01 dr, Fig. 1 L1 within 0.005)"
          + ("" if floor is None else f"; floor: this tree with skin {args.floor_skin:g}h"))
    held = {"radii": None, "l1": None}
    for k, t in enumerate(times):
        xo, xn = old["positions"][k], new["positions"][k]
        lo, ln = _ring_l1(sc, xo, t), _ring_l1(sc, xn, t)
        dR = _radius_gap(xn, xo, dr)
        line = (f"    t = {t:6.3g}: max |r_new - r_old| {dR:.2e} dr; L1 old {lo:.4f}, new {ln:.4f}, "
                f"difference {abs(ln - lo):.1e}")
        if floor is not None:
            xf = floor["positions"][k]
            line += (f"; floor {_radius_gap(xf, xn, dr):.1e} dr, "
                     f"L1 {abs(_ring_l1(sc, xf, t) - ln):.1e}")
        print(line)
        for key, ok in (("radii", dR <= 0.01), ("l1", abs(ln - lo) <= 0.005)):
            if ok and held[key] == (times[k - 1] if k else None):
                held[key] = t
    print(f"    accuracy held from the start to t = {held['radii']} (radii) and t = {held['l1']} "
          f"(L1) of {args.t_end:g}")
    return w_old / w_new


def steady(args, sc):
    """Targets 2 and 3 and the thread choice.

    Every timed stretch starts from the same fresh state at t = 0 (the
    spreading annulus loses neighbours as it goes, so a later stretch would
    be cheaper): ours and the baseline cover the same steps."""
    st0 = sph.run(sc, 0.0, progress=False)          # start-up once (dt, pairs, a)
    base = _Baseline(sc)
    visc = np.abs(st0.acceleration - sph.central_gravity(st0.positions)).max()
    err = np.abs(st0.acceleration - base.a).max() / visc
    print(f"force check: max |a_ours - a_baseline| / max |a_visc| = {err:.1e}")
    if not err < 1e-10:
        raise SystemExit("the baseline and the package disagree")
    _timed_steps(st0.copy(), 2)                     # warm (chunks, pair masses)
    t_ours = t_base = 0.0
    t_start = math.inf
    t_thr = {1: 0.0, 2: 0.0}
    k = args.steps
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        fresh = sph.run(sc, 0.0, progress=False)
        t_start = min(t_start, time.perf_counter() - t0)
        del fresh
        st = st0.copy()
        t_ours += _timed_steps(st, k)
        base = _Baseline(sc)
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(k):
            base.step(st0.dt)
        t_base += time.perf_counter() - t0
        _CPU["base"] += time.process_time() - c0
        for threads in (1, 2):
            t_thr[threads] += _timed_steps(st0.copy(), k, threads=threads,
                                           cpu="ours" if threads == 1 else None)
    s_ours, s_base = t_ours / (k * args.repeat), t_base / (k * args.repeat)
    n = sc.n
    print(f"[2] steady step, support {sc.support:g}h, h = {sc.h:.4g}, the first {k} steps from t = 0 "
          f"(x {args.repeat}, interleaved): ours {s_ours * 1e3:.1f} ms ({n / s_ours / 1e6:.3f} M "
          f"particle-steps/s; {len(st.pairs.i)} candidate pairs, {st.pairs.builds} pair-list "
          f"builds in {st.step} steps), baseline {s_base * 1e3:.1f} ms; speed-up vs baseline: "
          f"{s_base / s_ours:.2f}x (target >= 3x)")
    c_ours, c_base = (_CPU[q] / (k * args.repeat) for q in ("ours", "base"))
    print(f"    CPU time per step on 1 thread (less sensitive to a shared machine): ours "
          f"{c_ours * 1e3:.1f} ms, baseline {c_base * 1e3:.1f} ms: {c_base / c_ours:.2f}x; "
          f"{n / c_ours / 1e6:.3f} M particle-steps per CPU second")
    print(f"[3] start-up of a fresh run (best of {args.repeat}): {t_start * 1e3:.1f} ms = "
          f"{t_start / s_ours:.2f} steps (target <= 3)")
    r1, r2 = (t_thr[q] / (k * args.repeat) for q in (1, 2))
    print(f"    threads: 1 thread {r1 * 1e3:.1f} ms/step, 2 threads {r2 * 1e3:.1f} ms/step "
          f"(ratio {r1 / r2:.2f}; default {_threads.DEFAULT_THREADS})")
    t10 = 10 * 2 * math.pi * sc.params["r1"] ** 1.5
    print(f"    paper run, 10 orbits at r1 (t = {t10:.4g}): {math.ceil(t10 / st0.dt)} steps of "
          f"dt = {st0.dt:.4g}, extrapolated from the first steps "
          f"{math.ceil(t10 / st0.dt) * s_ours / 60:.1f} min")
    return s_base / s_ours


def pysph_matched(args):
    """Target 4: PySPH's settings (cut 3h, h = 0.0065)."""
    sc = sph.annulus(args.n_rings, args.n_particles, h=0.0065, support=3.0)
    st = sph.run(sc, 0.0, progress=False)
    _timed_steps(st.copy(), 2)
    best = {}
    k = args.steps
    cpu = math.inf
    for _ in range(args.repeat):
        for threads in (1, 2):
            c0 = time.process_time()
            t = _timed_steps(st.copy(), k, threads=threads) / k
            if threads == 1:
                cpu = min(cpu, (time.process_time() - c0) / k)
            best[threads] = min(best.get(threads, math.inf), t)
    neigh = 2 * len(st.pairs.i) / sc.n
    rates = {k: sc.n / v / 1e6 for k, v in best.items()}
    print(f"[4] PySPH's settings (cut 3h, h = 0.0065, {neigh:.0f} candidate neighbours): "
          f"{rates[1]:.3f} M particle-steps/s on 1 thread, {rates[2]:.3f} M on 2 threads; "
          f"PySPH 1.0b2 measured 0.18 M on 2 threads: {max(rates.values()) / 0.18:.2f}x "
          f"(target >= 2x); per CPU second on 1 thread: {sc.n / cpu / 1e6:.3f} M")


def _chart_run(sc, t_end, dt, skin):
    # CPU seconds (all threads): on a shared machine far steadier than wall time
    c0 = time.process_time()
    st = sph.run(sc, t_end, dt=dt, skin=skin, progress=False, allow_unstable=True)
    return np.hypot(st.positions[:, 0], st.positions[:, 1]), time.process_time() - c0


def chart(args):
    """Cost against accuracy for the cut, the step and the skin (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    nr = args.chart_rings
    npart = int(round(ANNULUS.n_particles * (nr / ANNULUS.n_rings) ** 2))
    base = sph.annulus(nr, npart)
    dr, t_end = base.params["dr"], args.chart_t
    dt0 = sph.run(base, 0.0, progress=False).dt
    rows = {"cut": [], "dt": [], "skin": []}
    # each panel against its own reference, so it shows that lever alone:
    # the cut against 4h (same step), the step against dt/4 (same cut), the
    # skin against 0.5h (a skin changes only the round-off)
    runs = {cut: _chart_run(base.with_(support=cut), t_end, dt0, 0.5) for cut in (2.5, 3.0, 3.5, 4.0)}
    for cut, (r, w) in runs.items():
        rows["cut"].append((f"{cut:g}h", w / t_end, np.abs(r - runs[4.0][0]).max() / dr))
    r_ref, _ = _chart_run(base, t_end, 0.25 * dt0, 0.5)
    for frac in (0.5, 1.0, 1.25):
        r, w = (runs[base.support] if frac == 1.0 and base.support in runs
                else _chart_run(base, t_end, frac * dt0, 0.5))
        rows["dt"].append((f"{frac:g} dt", w / t_end, np.abs(r - r_ref).max() / dr))
    r_skin = runs[base.support][0] if base.support in runs else _chart_run(base, t_end, dt0, 0.5)[0]
    for skin in (0.25, 0.5, 1.0, 1.5):
        r, w = _chart_run(base, t_end, dt0, skin)
        rows["skin"].append((f"skin {skin:g}h", w / t_end, np.abs(r - r_skin).max() / dr))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, (key, data) in zip(axes, rows.items()):
        cost = [d[1] for d in data]
        err = [max(d[2], 1e-16) for d in data]
        ax.loglog(cost, err, "o-")
        for lab, c_, e_ in zip([d[0] for d in data], cost, err):
            ax.annotate(lab, (c_, e_), fontsize=8)
        ax.set_xlabel("CPU seconds per unit simulated time")
        ax.set_ylabel(f"max |r - r_ref| / dr at t = {t_end:g}")
        ref = {"cut": "4h, same dt", "dt": "dt/4, same cut", "skin": "skin 0.5h"}[key]
        ax.set_title(f"{key} (reference {ref})", fontsize=10)
    fig.suptitle(f"SPH annulus ({nr} rings, {npart} particles, default cut "
                 f"{base.support:g}h, default dt = {dt0:.3g}): cost against accuracy")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    path = Path(args.out) / "bench_sph.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    for key, data in rows.items():
        print(f"chart {key}: " + "; ".join(f"{d[0]}: {d[1]:.2f} CPU s/unit time, {d[2]:.1e} dr"
                                            for d in data))
    print(f"chart written to {path}")


def breakdown(args, sc):
    """Item 5: builds, Lanczos re-checks and the rest, per stretch of a run to ``--breakdown``."""
    from ringtheory.sph import integrator

    spent = {"build": 0.0, "recheck": 0.0}

    def timed(name, fn):
        def wrapper(*a, **k):
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                spent[name] += time.perf_counter() - t0
        return wrapper

    real = integrator._build_pairs, integrator.stability_limits
    integrator._build_pairs = timed("build", real[0])
    integrator.stability_limits = timed("recheck", real[1])
    try:
        t_end = args.breakdown
        marks = [t for t in (1.0, 3.0, 5.0, 10.0, 20.0, 30.0, 40.0) if t < t_end] + [t_end]
        t0 = time.perf_counter()
        st = sph.run(sc, 0.0, progress=False)
        rows, last = [], (0.0, time.perf_counter() - t0, 0, st.pairs.builds, 0.0, 0.0)
        for t in marks:
            st = sph.run(st, t, progress=False)
            now = (t, time.perf_counter() - t0, st.step, st.pairs.builds, spent["build"],
                   spent["recheck"])
            rows.append([b - a for a, b in zip(last, now)])
            last = now
    finally:
        integrator._build_pairs, integrator.stability_limits = real
    wall = last[1]
    print(f"[5] where the time goes, this tree, annulus to t = {t_end:g} ({wall:.1f} s, "
          f"{st.step} steps, {st.pairs.builds} pair-list builds):")
    t_from = 0.0
    for dt_, w, steps, builds, b, r in rows:
        print(f"    t {t_from:5.1f}-{t_from + dt_:5.1f}: {steps:5d} steps, builds every "
              f"{steps / max(builds, 1):4.1f} steps; ms per step: builds {1e3 * b / steps:5.1f}, "
              f"Lanczos re-checks {1e3 * r / steps:5.1f}, rest {1e3 * (w - b - r) / steps:5.1f}")
        t_from += dt_
    free = wall - spent["build"] - spent["recheck"]
    print(f"    builds {spent['build']:.1f} s ({spent['build'] / wall:.0%}), re-checks "
          f"{spent['recheck']:.1f} s ({spent['recheck'] / wall:.0%}), rest {free:.1f} s: with "
          f"builds and re-checks free the run would be {wall / free:.2f}x faster than this tree")
    return wall, free


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=20, help="steady steps per repetition")
    p.add_argument("--repeat", type=int, default=3, help="interleaved repetitions")
    p.add_argument("--n-rings", type=int, default=ANNULUS.n_rings)
    p.add_argument("--n-particles", type=int, default=ANNULUS.n_particles)
    p.add_argument("--against", default=None, metavar="COMMIT",
                   help="also run the integrator of COMMIT (needs the git history)")
    p.add_argument("--t-end", type=float, default=1.0, help="simulated time for --against")
    p.add_argument("--floor-skin", type=float, default=None, metavar="S",
                   help="with --against, also run this tree with a skin of S h: the round-off "
                        "floor of the accuracy comparison")
    p.add_argument("--out", default=None, help="directory for the cost/accuracy chart")
    p.add_argument("--chart-rings", type=int, default=7)
    p.add_argument("--chart-t", type=float, default=1.0)
    p.add_argument("--chart-only", action="store_true", help="only the chart (with --out)")
    p.add_argument("--breakdown", type=float, default=None, metavar="T",
                   help="also time the builds, re-checks and the rest of a run to t = T")
    args = p.parse_args(argv)
    if args.chart_only:
        if not args.out:
            raise SystemExit("--chart-only needs --out")
        chart(args)
        return 0

    sc = sph.annulus(args.n_rings, args.n_particles)
    print(f"annulus: {args.n_rings} rings, {sc.n} particles, h = {sc.h:.4g}, support "
          f"{sc.support:g}h, alpha = {sc.alpha}, c = {sc.c:.4g}")
    steady(args, sc)
    pysph_matched(args)
    if args.against:
        against(args, sc)
    if args.breakdown:
        breakdown(args, sc)
    if args.out:
        chart(args)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
