"""Speed against accuracy for the spreading-annulus solution Sigma(r, t).

Measures, in one run, for every method its worst relative error against an
mpmath reference (``dps = 45``, cross-validated by tanh-sinh vs
Gauss-Legendre) and its time per point:

* ``fast``            -- ``surface_density(method="fast")``, vectorised float64;
* ``quad``            -- per-point ``scipy.integrate.quad`` of the same scaled
                         integrand, told where the peak is, ``epsrel=1e-13``
                         (the baseline: per-point quad done well), and with
                         quad's default tolerance;
* ``quad naive``      -- per-point quad of the printed integrand as typed
                         (unscaled ``iv``; overflows at small t);
* ``mpmath dps=D``    -- the arbitrary-precision path at several D;
* ``small-t (2)``     -- the approximation (2), root settled;
* ``MOL n=N``         -- ``ringtheory.spreading_solver`` at several resolutions
                         (time per point = run time / output points, error
                         after cubic interpolation in x = sqrt(r)).

The fast/quad speed ratio is measured in the same run (the machine is shared
and noisy; only ratios are meaningful).  Writes ``bench_spreading.md`` and
``bench_spreading.png`` (error against time per point) into ``--out``.

Run: ``python benchmarks/bench_spreading.py [--out DIR] [--quick]``;
about 1-2 minutes (``--quick``: ~30 s, fewer reference points).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
import warnings

import numpy as np

from ringtheory.paper_setup import ANNULUS


def _timed(fn, repeat=3):
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main(argv=None):
    import mpmath as mp

    from ringtheory import spreading as S
    from ringtheory.spreading_solver import solve_spreading

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="benchmark_output")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)

    P = dict(nu=ANNULUS.nu, **ANNULUS.profile)     # figure 1, in the order nu, r0, l, r1, r2
    vals = tuple(P.values())
    times = [0.5, 5.0, 50.0] if not args.quick else [0.5, 50.0]
    radii = [0.80, 0.83, 0.85, 0.88, 0.92] if not args.quick else [0.80, 0.85, 0.92]
    pts = [(r, t) for t in times for r in radii]
    R = np.array([p[0] for p in pts])
    T = np.array([p[1] for p in pts])

    print(f"# reference: mpmath dps=45 at {len(pts)} points (figure-1 annulus)", file=sys.stderr)
    t0 = time.perf_counter()
    ref = [S._sigma_mpmath_point(r, t, *vals, 45)[0] for r, t in pts]
    print(f"#   {time.perf_counter() - t0:.1f} s", file=sys.stderr)

    def rel_err(values):
        worst = mp.mpf(0)
        for v, rv in zip(values, ref):
            v = mp.mpf(v) if np.isfinite(float(v)) else mp.inf
            worst = max(worst, abs(v - rv) / rv)
        return worst

    rows = []   # (method, seconds per point, worst relative error, note)

    # fast path: time on a large batch in the same region, error at the points
    rng = np.random.default_rng(0)
    nb = 20000
    rb = rng.uniform(0.78, 0.94, nb)
    tb = 10 ** rng.uniform(math.log10(min(times)), math.log10(max(times)), nb)
    S.surface_density(rb[:10], tb[:10], **P)                      # warm the caches
    tf, _ = _timed(lambda: S.surface_density(rb, tb, **P))
    tf /= nb
    ef = rel_err(S.surface_density(R, T, **P))
    rows.append(("fast", tf, ef, f"batch of {nb}"))

    # per-point quad, done well and with defaults
    tq, vq = _timed(lambda: S._surface_density_quad(R, T, *vals, epsrel=1e-13), repeat=2)
    tq /= len(pts)
    eq = rel_err(vq)
    rows.append(("quad epsrel=1e-13", tq, eq, "scaled integrand, break points"))
    tqd, vqd = _timed(lambda: S._surface_density_quad(R, T, *vals, epsrel=1.49e-8), repeat=2)
    rows.append(("quad default tol", tqd / len(pts), rel_err(vqd), "epsrel=1.49e-8"))
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        tn, vn = _timed(lambda: S._surface_density_quad(R, T, *vals, naive=True), repeat=1)
    bad = int(np.sum(~np.isfinite(vn)))
    rows.append(("quad naive (printed integrand)", tn / len(pts), rel_err(vn),
                 f"{bad}/{len(pts)} inf/nan"))

    # mpmath at several precisions (on a subset: it is slow by design)
    sub = list(range(0, len(pts), max(1, len(pts) // 5)))
    for dps in ((15, 20, 30, 35, 40) if not args.quick else (15, 30, 35)):
        t0 = time.perf_counter()
        got = [S._sigma_mpmath_point(pts[i][0], pts[i][1], *vals, dps) for i in sub]
        tm = (time.perf_counter() - t0) / len(sub)
        with mp.workdps(50):
            em = max(abs(g[0] - ref[i]) / ref[i] for g, i in zip(got, sub))
        validated = min(-float(mp.log10(g[1]["rel_diff"])) if g[1]["rel_diff"] > 0
                        else dps + S._MP_GUARD for g in got)
        rows.append((f"mpmath dps={dps}", tm, em,
                     f"schemes agree to >= {min(validated, dps + S._MP_GUARD):.0f} digits"))

    # the small-t approximation
    S.surface_density_small_t(rb[:10], tb[:10], **P)
    ts_, _ = _timed(lambda: S.surface_density_small_t(rb, tb, **P))
    rows.append(("small-t (2)", ts_ / nb, rel_err(S.surface_density_small_t(R, T, **P)),
                 "approximation: error grows as 9 nu t/(16 r^2)"))

    # method of lines
    from scipy.interpolate import CubicSpline

    for n in ((100, 200, 400, 800, 1600) if not args.quick else (100, 400)):
        t0 = time.perf_counter()
        sol = solve_spreading(np.array(times), n=n, **P)
        tm = time.perf_counter() - t0
        vals_mol = []
        for r, t in pts:
            k = times.index(t)
            spline = CubicSpline(np.sqrt(sol.r), sol.sigma[k])
            vals_mol.append(float(spline(math.sqrt(r))))
        rows.append((f"MOL n={n}", tm / (sol.r.size * len(times)), rel_err(vals_mol),
                     f"{tm:.2f} s per run"))

    ratio = tq / tf
    # both sit at float64 rounding (~few e-15) here: "equal" means within
    # that floor, better means below the baseline's error
    eq_ok = ef <= max(eq, mp.mpf("1e-14"))
    lines = ["| method | time per point [s] | worst rel. error | note |",
             "|---|---:|---:|---|"]
    for name, tp, err, note in rows:
        lines.append(f"| {name} | {tp:.3g} | {mp.nstr(err, 3)} | {note} |")
    lines.append("")
    target = ("met" if ratio >= 100 else "not met" if ratio < 30
              else "required met, goal not met")
    lines.append(f"fast vs per-point quad (epsrel=1e-13): {ratio:.0f}x faster per point "
                 f"(required >= 30x, goal 100x: {target}); "
                 f"accuracy {'equal or better' if eq_ok else 'WORSE'} "
                 f"({mp.nstr(ef, 3)} vs {mp.nstr(eq, 3)})")
    mp35 = [r for r in rows if r[0] == "mpmath dps=35"]
    if mp35:
        lines.append(f"mpmath dps=35 (>= 30 validated digits): {mp35[0][1]:.2f} s per point")
    text = "\n".join(lines)
    print(text)
    with open(os.path.join(args.out, "bench_spreading.md"), "w") as fh:
        fh.write(text + "\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5))
    for name, tp, err, _ in rows:
        e = max(float(err), 1e-60) if np.isfinite(float(err)) else 1e3
        ax.loglog(tp, e, "o")
        ax.annotate(name, (tp, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("time per point [s]")
    ax.set_ylabel("worst relative error vs mpmath (dps 45)")
    ax.set_title("Sigma(r, t): speed against accuracy (figure-1 annulus)")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "bench_spreading.png"), dpi=120)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
