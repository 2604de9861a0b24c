"""Benchmark: particle-steps per second of ringtheory.sph on the paper's annulus.

The paper's annulus (21 rings, 22,420 particles, section 1, figure 1) is
advanced with the KDK-predictor scheme by

* ``ringtheory.sph`` (vectorised per-pair arrays, ``np.bincount`` scatter,
  cKDTree pair list with a skin reused while valid), and
* a deliberately straightforward baseline in the same run: the same force and
  the same scheme, but a fresh ``cKDTree`` every step and a Python loop over
  particles with ``query_ball_point`` and NumPy over each particle's
  neighbours (density first, then forces);
* and, for information, a "naive vectorised" variant: ``query_pairs`` every
  step (no skin) and ``np.add.at`` scatter.

It checks that the three give the same accelerations (to 1e-10 relative),
reports particle-steps/s and their ratios (timings are noisy on a shared
machine; only in-run ratios mean anything) and extrapolates the wall time of
the paper's run, 10 orbits at r1 (t = 10 * 2 pi r1^1.5), from the measured
steps (the number of pair-list rebuilds per step is measured too).  With
``--run-10-orbits`` it also runs those 10 orbits and reports the measured wall
time beside the extrapolation: the extrapolation uses the cost per step at
t = 0, while the spreading annulus has fewer neighbours per particle later
(measured once: 237 s against an extrapolated 8.5 min).

Run:  python benchmarks/bench_sph.py [--steps 30] [--baseline-steps 2] [--n-rings 21 --n-particles 22420] [--run-10-orbits]
Takes about a minute at paper resolution (plus about 4 minutes with --run-10-orbits).
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.spatial import cKDTree

from ringtheory import sph
from ringtheory.sph.integrator import DEFAULT_SKIN, step


def baseline_accelerations(x, v, m, sc):
    """The same force, written the obvious way: loop over particles."""
    h, rc = sc.h, sc.support * sc.h
    n = len(m)
    tree = cKDTree(x)
    neigh = tree.query_ball_point(x, rc)
    rho = np.empty(n)
    for i in range(n):
        nb = np.asarray(neigh[i])
        d = x[i] - x[nb]
        r2 = np.einsum("ij,ij->i", d, d)
        rho[i] = np.sum(m[nb] * np.exp(-r2 / h ** 2)) / (math.pi * h ** 2)
    acc = np.empty((n, 2))
    for i in range(n):
        nb = np.asarray(neigh[i])
        nb = nb[nb != i]
        d = x[i] - x[nb]
        r2 = np.einsum("ij,ij->i", d, d)
        w = np.exp(-r2 / h ** 2) / (math.pi * h ** 2)
        mu = h * np.einsum("ij,ij->i", v[i] - v[nb], d) / (r2 + sc.eta2)
        pi_ij = -sc.alpha * sc.c * mu / (0.5 * (rho[i] + rho[nb]))
        gradw = (-2.0 / h ** 2) * w[:, None] * d
        acc[i] = -np.sum((m[nb] * pi_ij)[:, None] * gradw, axis=0)
    r2 = np.einsum("ij,ij->i", x, x)
    acc -= x / (r2 * np.sqrt(r2))[:, None]
    return acc


def naive_vectorised_accelerations(x, v, m, sc):
    """Vectorised, but a fresh query_pairs each call and np.add.at scatter."""
    h, n = sc.h, len(m)
    p = cKDTree(x).query_pairs(sc.support * h, output_type="ndarray")
    i, j = p[:, 0], p[:, 1]
    d = x[i] - x[j]
    r2 = np.einsum("ij,ij->i", d, d)
    w = np.exp(-r2 / h ** 2) / (math.pi * h ** 2)
    rho = m / (math.pi * h ** 2)
    np.add.at(rho, i, m[j] * w)
    np.add.at(rho, j, m[i] * w)
    mu = h * np.einsum("ij,ij->i", v[i] - v[j], d) / (r2 + sc.eta2)
    f = (sc.alpha * sc.c * mu / (0.5 * (rho[i] + rho[j])) * (-2.0 / h ** 2) * w)[:, None] * d
    acc = np.zeros((n, 2))
    np.add.at(acc, i, m[j][:, None] * f)
    np.add.at(acc, j, -m[i][:, None] * f)
    r2c = np.einsum("ij,ij->i", x, x)
    acc -= x / (r2c * np.sqrt(r2c))[:, None]
    return acc


def kdk_steps(force, x, v, m, sc, dt, steps):
    """The KDK-predictor scheme around a plain force function."""
    a = force(x, v, m, sc)
    t0 = time.perf_counter()
    for _ in range(steps):
        vh = v + 0.5 * dt * a
        x = x + dt * vh
        a = force(x, vh + 0.5 * dt * a, m, sc)
        v = vh + 0.5 * dt * a
    return x, v, time.perf_counter() - t0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=30)
    p.add_argument("--baseline-steps", type=int, default=2)
    p.add_argument("--n-rings", type=int, default=21)
    p.add_argument("--n-particles", type=int, default=22420)
    p.add_argument("--skin", type=float, default=DEFAULT_SKIN)
    p.add_argument("--run-10-orbits", action="store_true",
                   help="also run the 10 orbits at r1 and report the measured wall time")
    args = p.parse_args(argv)

    sc = sph.annulus(args.n_rings, args.n_particles)
    n = sc.n
    lim = sph.stability_limits(sc)
    dt = lim["dt_default"]
    print(f"annulus: {args.n_rings} rings, {n} particles, h = {sc.h:.4g}, alpha = {sc.alpha}, "
          f"c = {sc.c:.4g}; dt = {dt:.4g} (viscous limit {lim['dt_viscous']:.4g}, "
          f"lambda_max = {lim['viscous_rate']:.4g})")
    x0, v0 = np.array(sc.positions), np.array(sc.velocities)

    # consistency of the three force implementations at t = 0
    st = sph.initial_state(sc)
    from ringtheory.sph.integrator import _ensure_forces

    _ensure_forces(st, args.skin)
    a_ours = st.acceleration
    a_base = baseline_accelerations(x0, v0, sc.masses, sc)
    a_naive = naive_vectorised_accelerations(x0, v0, sc.masses, sc)
    visc = a_ours - sph.central_gravity(x0)
    scale = np.abs(visc).max()
    print(f"max |a_ours - a_baseline| / max|a_visc| = {np.abs(a_ours - a_base).max() / scale:.2e}; "
          f"naive: {np.abs(a_ours - a_naive).max() / scale:.2e}")

    # ours: the integrator's own step (includes pair-list checks and rebuilds)
    step(st, dt)
    st.time += dt
    builds0 = st.pairs.builds
    t0 = time.perf_counter()
    for _ in range(args.steps):
        step(st, dt)
        st.time += dt
    t_ours = time.perf_counter() - t0
    rebuilds = (st.pairs.builds - builds0) / args.steps
    _, _, t_base = kdk_steps(baseline_accelerations, x0, v0, sc.masses, sc, dt, args.baseline_steps)
    _, _, t_naive = kdk_steps(naive_vectorised_accelerations, x0, v0, sc.masses, sc, dt,
                              max(3, args.steps // 5))
    rate_ours = n * args.steps / t_ours
    rate_base = n * args.baseline_steps / t_base
    rate_naive = n * max(3, args.steps // 5) / t_naive
    print(f"ringtheory.sph      : {rate_ours:10.4g} particle-steps/s ({t_ours / args.steps * 1e3:.1f} ms"
          f"/step, {rebuilds:.2f} pair-list builds per step, {len(st.pairs.i)} candidate pairs)")
    print(f"baseline (loop)     : {rate_base:10.4g} particle-steps/s ({t_base / args.baseline_steps:.2f}"
          f" s/step)")
    print(f"naive vectorised    : {rate_naive:10.4g} particle-steps/s")
    print(f"speed-up vs baseline: {rate_ours / rate_base:.1f}x (target >= 3x); "
          f"vs naive vectorised: {rate_ours / rate_naive:.2f}x")
    t10 = 10 * 2 * math.pi * sc.params["r1"] ** 1.5
    nsteps = math.ceil(t10 / dt)
    print(f"paper run, 10 orbits at r1 = {sc.params['r1']}: t = {t10:.4g}, {nsteps} steps of dt = "
          f"{dt:.4g}; extrapolated from {args.steps} measured steps: "
          f"{nsteps * t_ours / args.steps / 60:.1f} min (baseline: "
          f"{nsteps * t_base / args.baseline_steps / 3600:.1f} h)")
    if args.run_10_orbits:
        t0 = time.perf_counter()
        end = sph.run(sc, t10, dt=dt, progress=True)
        wall = time.perf_counter() - t0
        print(f"paper run, 10 orbits at r1, measured: {wall:.1f} s ({end.step} steps, "
              f"{wall / end.step * 1e3:.1f} ms/step, {end.pairs.builds} pair-list builds, "
              f"{len(end.pairs.i)} candidate pairs at the end)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
