"""Cost and convergence of the global-mode eigenvalue problem (ringtheory.global_modes).

Three parts, written by this script into ``--out`` (default: this directory):

* cost per m against radial resolution: CPU seconds of one dense eigenvalue solve at
  n_r (the operator build included) for m = 1 and m = 8, and the error of the fastest
  rate against the finest grid, as a chart (``bench_global_modes.png``) and a table;
* the growth spectra: ``fastest_mode`` for m = 0..16, zeta / nu = 2, 1/3, 0, at the
  Reynolds factors K of the quick scan (G M = K^2, nu = 2.5e-4), for the paper's Gaussian
  and for the Lynden-Bell & Pringle ring at the printed break-up time (ten revolutions
  at r1), each with the digits its two resolutions agree to and the background's
  spreading rate; the figure ``global_modes_spectrum.png`` and ``global_modes.json``;
* the quick-ledger budget: the wall and CPU time of the 17 m x 3 zeta x 3 K set at the
  default n_r, and its ratio to the set at 1.5 n_r (ratios only; the machine is shared).

All tables go to ``RESULTS_global_modes.md`` with the commit the script ran on.  Run:
``python benchmarks/bench_global_modes.py [--out DIR] [--quick]`` (single-threaded BLAS;
``--quick`` a tiny version for the test suite).
"""
from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")          # before numpy: one BLAS thread
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import pathlib  # noqa: E402
import subprocess  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
ZETAS = (("zeta = 2 nu (SPH)", 2.0), ("zeta = nu/3 (NS, 3D conv.)", 1.0 / 3.0),
         ("zeta = 0 (2D conv.)", 0.0))


def _commit():
    try:
        out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=HERE,
                             capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=HERE, capture_output=True, text=True, timeout=10).stdout
        return out.stdout.strip() + ("+dirty" if dirty.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _cost_table(ns, ms, gm, zeta):
    import scipy.linalg as sl

    from ringtheory import global_modes as G

    prof = G._profile("gaussian", 2.5e-4, None)
    p = G._params(2.5e-4, gm, zeta, 0.0, 0.0)
    rows = []
    for m in ms:
        tops = {}
        for n in ns:
            t0 = time.process_time()
            red, _, _ = G._operator(m, prof, n, p, "dirichlet")
            s = sl.eigvals(red, check_finite=False)
            cpu = time.process_time() - t0
            s = s[np.isfinite(s)]
            if m == 0:
                s = s[np.abs(s) > 1e-9]
            tops[n] = (cpu, s[np.argmax(s.real)])
        ref = tops[ns[-1]][1]
        for n in ns:
            cpu, top = tops[n]
            rows.append({"m": m, "n_r": n, "cpu_s": cpu, "top_rate": float(top.real),
                         "err_vs_finest": float(abs(top.real - ref.real) / abs(ref.real))})
    return rows


def _spectra(factors, profile_of, n_r, n_max, ms):
    from ringtheory import global_modes as G

    out = {}
    for k in factors:
        gm = float(k) ** 2
        for label, z in ZETAS:
            t0 = time.process_time()
            modes = G.growth_spectrum(ms, profile=profile_of(gm), gm=gm, zeta_over_nu=z,
                                      n_r=n_r, n_max=n_max)
            out[(k, label)] = (modes, time.process_time() - t0)
    return out


def _budget(factors, n_r, ms):
    from ringtheory import global_modes as G

    t0, c0 = time.perf_counter(), time.process_time()
    for k in factors:
        for _, z in ZETAS:
            G.growth_spectrum(ms, gm=float(k) ** 2, zeta_over_nu=z, n_r=n_r)
    return time.perf_counter() - t0, time.process_time() - c0


def _fmt_modes(title, spectra):
    lines = [f"### {title}", "",
             "rate = Re s [1/time]; e/rev = e-folds per rotation at r1; d = digits "
             "(n_r vs 1.5 n_r); `!` not converged at n_max; `s` slower than the "
             "background's spreading (|rate| < |d ln Sigma0/dt| at the peak); "
             "r = radius of max |dSigma|.", ""]
    for (k, label), (modes, cpu) in spectra.items():
        g0 = modes[0]
        lines.append(f"**K = {k} (G M = {k**2:g}, Re = {k * 3578:,}), {label}**: "
                     f"spreading rate {g0.spreading_rate:.4g}, CPU {cpu:.1f} s")
        lines.append("")
        lines.append("| m | rate | e/rev | Im s | r | d | n_r | flags |")
        lines.append("|---|---|---|---|---|---|---|---|")
        for g in modes:
            flags = ("" if g.converged else "!") + ("s" if g.slower_than_spreading else "")
            lines.append(f"| {g.m} | {g.rate:.5g} | {g.rate_per_rev_r1:.4g} | "
                         f"{g.frequency:.5g} | {g.r_peak:.3f} | {g.digits:.1f} | {g.n_r} | "
                         f"{flags} |")
        lines.append("")
    return lines


def _summary(title, spectra):
    """Per K and stress: the fastest converged m, its rate against the spreading rate."""
    lines = [f"### {title}: the fastest converged mode", "",
             "| K | stress | fastest m | rate | e/rev at r1 | rate / spreading | r_peak | "
             "growing m (converged) | not converged |", "|---|---|---|---|---|---|---|---|---|"]
    for (k, label), (modes, _) in spectra.items():
        ok = [g for g in modes if g.converged]
        bad = [g.m for g in modes if not g.converged]
        grow = [g.m for g in ok if g.rate > 0]
        if not ok:
            lines.append(f"| {k} | {label} | - | - | - | - | - | - | {bad} |")
            continue
        g = max(ok, key=lambda x: x.rate)
        lines.append(f"| {k} | {label} | {g.m} | {g.rate:.4g} | {g.rate_per_rev_r1:.3g} | "
                     f"{g.rate / g.spreading_rate:.3g} | {g.r_peak:.3f} | {grow} | {bad} |")
    return lines + [""]


def _json_modes(spectra):
    rows = []
    for (k, label), (modes, _) in spectra.items():
        for g in modes:
            d = dict(g.__dict__)
            d.update({"reynolds_factor": k, "case": label})
            rows.append({a: (None if isinstance(b, float) and not np.isfinite(b) else b)
                         for a, b in d.items()})
    return rows


def _chart(cost, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for m in sorted({r["m"] for r in cost}):
        rs = [r for r in cost if r["m"] == m]
        ns = [r["n_r"] for r in rs]
        a1.loglog(ns, [r["cpu_s"] for r in rs], "o-", label=f"m = {m}")
        a2.semilogy(ns[:-1], [max(r["err_vs_finest"], 1e-16) for r in rs[:-1]], "o-",
                    label=f"m = {m}")
    ns = np.array(sorted({r["n_r"] for r in cost}), dtype=float)
    c0 = max(r["cpu_s"] for r in cost if r["n_r"] == ns[-1])
    a1.loglog(ns, c0 * (ns / ns[-1]) ** 3, "k:", label="~ n_r^3")
    a1.set_xlabel("n_r (Chebyshev intervals)")
    a1.set_ylabel("CPU s per eigenvalue solve")
    a1.set_title("EVP cost per m")
    a1.legend(fontsize=8)
    a2.axhline(1e-3, color="0.5", lw=0.8, ls="--")
    a2.set_xlabel("n_r")
    a2.set_ylabel("|fastest Re s - finest| / |finest|")
    a2.set_title("fastest rate against the finest grid")
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    from ringtheory import global_modes as G
    from ringtheory.model import rotation_period
    from ringtheory.paper_setup import ANNULUS

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(HERE))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--n-max", type=int, default=250,
                    help="finest resolution the spectra may refine to (default 250)")
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    G._coefficient_functions()                       # SymPy once, outside the timings
    if args.quick:
        ns, ms_cost, factors, ms, n_max = (24, 36, 54), (1,), (10,), [0, 1, 2], 60
    else:
        ns, ms_cost, factors, ms, n_max = ((32, 48, 64, 96, 128, 192, 256), (1, 8),
                                           (1, 10, 100), list(range(17)), args.n_max)
    gm_cost = 1e4 if not args.quick else 100.0
    cost = _cost_table(ns, ms_cost, gm=gm_cost, zeta=0.0)
    _chart(cost, out / "bench_global_modes.png")
    n_def = G.DEFAULT_N_R if not args.quick else 24
    gauss = _spectra(factors, lambda gm: "gaussian", n_def, n_max, ms)

    def lbp(gm):
        return ("lbp", ANNULUS.breakup_revolutions * rotation_period(ANNULUS.r1, gm))

    lbp_spectra = _spectra(factors, lbp, n_def, n_max, ms)
    spectra_plot = {f"{label}, K = {k}": modes for (k, label), (modes, _) in gauss.items()}
    G.plot_growth_spectrum(spectra_plot, path=out / "global_modes_spectrum.png",
                           title="Global modes, frozen Gaussian (eq. 1): fastest rate per m")
    G.plot_growth_spectrum({f"{label}, K = {k}": modes
                            for (k, label), (modes, _) in lbp_spectra.items()},
                           path=out / "global_modes_spectrum_lbp.png",
                           title="Global modes, LBP ring at the printed break-up "
                                 "(10 rev at r1)")
    wall1, cpu1 = _budget(factors, n_def, ms)
    wall2, cpu2 = _budget(factors, int(round(1.5 * n_def)), ms)
    lines = ["# Global modes of the viscous annulus: cost and convergence", "",
             f"Written by `benchmarks/bench_global_modes.py{' --quick' if args.quick else ''}`"
             f" at commit {_commit()} (one BLAS thread; a shared, loaded machine: only "
             "ratios are meaningful).", "",
             f"## Cost per m against radial resolution (Gaussian, G M = {gm_cost:g}, "
             "zeta = 0)", "",
             "| m | n_r | CPU s | fastest Re s | rel. error vs finest |",
             "|---|---|---|---|---|"]
    for r in cost:
        lines.append(f"| {r['m']} | {r['n_r']} | {r['cpu_s']:.3f} | {r['top_rate']:.6g} | "
                     f"{r['err_vs_finest']:.1e} |")
    lines += ["", "## Quick-ledger budget", "",
              f"17 m x 3 zeta x K in {factors} at n_r = {n_def} (refining to 3.4 n_r where "
              f"needed): wall {wall1:.1f} s, CPU {cpu1:.1f} s; at n_r = "
              f"{int(round(1.5 * n_def))}: wall {wall2:.1f} s, CPU {cpu2:.1f} s "
              f"(ratio {cpu2 / max(cpu1, 1e-9):.2f}).", ""]
    lines += _summary("Gaussian", gauss)
    lines += _summary("LBP ring at 10 revolutions at r1", lbp_spectra)
    lines += _fmt_modes("Growth spectra, the paper's Gaussian (untruncated, frozen)", gauss)
    lines += _fmt_modes("Growth spectra, LBP ring at 10 revolutions at r1 (frozen)",
                        lbp_spectra)
    (out / "RESULTS_global_modes.md").write_text("\n".join(lines) + "\n")
    (out / "global_modes.json").write_text(json.dumps(
        {"commit": _commit(), "gaussian": _json_modes(gauss), "lbp": _json_modes(lbp_spectra),
         "cost": cost}, indent=1))
    print(f"cost ratio n_r = {ns[-1]} / n_r = {ns[0]} (m = {ms_cost[0]}): "
          f"{cost[len(ns) - 1]['cpu_s'] / max(cost[0]['cpu_s'], 1e-9):.1f}")
    print(f"ledger set: CPU {cpu1:.1f} s at n_r = {n_def}, ratio 1.5 n_r / n_r "
          f"{cpu2 / max(cpu1, 1e-9):.2f}")
    print(f"wrote {out / 'RESULTS_global_modes.md'}")


if __name__ == "__main__":
    main()
