"""The inner-edge mode measured at one Reynolds number across resolutions, and the cost of
measuring it.

Runs (or resumes, from ``--out``) the Reynolds scan's run at Reynolds factor ``--factor``
(Re = K x 3,578, G M = K^2 at the printed nu) for each ``--rings``, exactly as the
ledger's scan (:func:`ringtheory.experiments.annulus_reynolds.scan_task`'s run), then
measures ring 0's growing mode with
:func:`ringtheory.experiments.edge_growth.edge_growth` and prints one line per ring
number: k, k/n0, the wavelength in particle spacings, the fitted rate and its e-folding
time at r1, the fit window, the seed apart from the steady lattice response, ring 0's
measured epsilon, section 2's rate at k with it (coupled) and for the isolated ring, the
rate against the ring number (a continuum mode's would not move), and the CPU seconds of
the run and of the measurement.  Writes ``edge_growth.json`` into ``--out``.

    python benchmarks/bench_edge_growth.py --rings 7 11 21 41 --factor 30 --out DIR \
        --save benchmarks/edge_growth_K30.txt

(7-41 rings at K = 30: about 190 s of CPU for the four runs, 0.1-0.2 s per measurement
(the first also imports, ~1 s);
the measured table is ``benchmarks/edge_growth_K30.txt``.)
"""
from __future__ import annotations

import argparse
import json
import pathlib
import time


def measure(out, rings, factor, revolutions):
    from ringtheory.experiments.annulus_reynolds import (
        SCAN_REVOLUTIONS,
        _run,
        power_law,
        reynolds_settings,
    )
    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.experiments.edge_growth import edge_growth

    config = LedgerConfig(out=out, progress=False)
    settings = dict(reynolds_settings(config),
                    revolutions=revolutions if revolutions else SCAN_REVOLUTIONS)
    rows = []
    for n in rings:
        x = _run(config, settings, n, "fixed", 1.5, factor)
        t0 = time.process_time()
        g = edge_growth(x)
        cpu = time.process_time() - t0
        row = {"n_rings": n, "reynolds": x["reynolds"], "gm": x["gm"],
               "breakup_revolutions": x["onsets"]["0.1"][0], "run_cpu_s": x["cost"]["cpu_s"],
               "measure_cpu_s": cpu}
        if g is not None:
            row.update({k: g[k] for k in ("n0", "k", "k_over_n", "wavelength_spacings", "rate",
                                          "efolding_revolutions", "seed_dr", "seed_t0_dr",
                                          "steady", "epsilon", "epsilon_isolated", "place",
                                          "first_breakup_rings")})
            row["fit"] = g["fit"]
            row["section2_coupled"] = g["section2"]["coupled"]["rate"]
            row["section2_isolated"] = g["section2"]["isolated"]["rate"]
            row["period_r1"] = g["period_r1"]
        rows.append(row)
    law = power_law([r["n_rings"] for r in rows], [r.get("rate") for r in rows])
    return {"factor": factor, "rows": rows, "rate_against_rings": law}


def report(result):
    lines = []
    for r in result["rows"]:
        b = r["breakup_revolutions"]
        head = (f"{r['n_rings']:3d} rings, Re {r['reynolds']:.3g}: ring 0 breaks at "
                f"{'-' if b is None else f'{b:.2f}'} rev; ")
        if r.get("rate") is None:
            lines.append(head + "no exponential phase measured"
                         + ("" if "k" in r else " (no lattice spectrum)")
                         + f"; run {r['run_cpu_s']:.1f} s CPU, measure {r['measure_cpu_s']:.2f} s")
            continue
        f = r["fit"]
        lines.append(
            head + f"k = {r['k']} of {r['n0']} (k/n {r['k_over_n']:.3f}, {r['wavelength_spacings']:.2f} "
            f"spacings), rate {r['rate']:.4g}/time = {r['efolding_revolutions']:.3f} rev per e-fold "
            f"over {f['window'][0] / r['period_r1']:.2f}-{f['window'][1] / r['period_r1']:.2f} rev "
            f"({f['samples']} samples, residual {f['residual_rms']:.3f}); seed {r['seed_dr']:.2g} dr "
            f"(t = 0: {r['seed_t0_dr']:.2g}), steady k = {r['steady']['k']} at "
            f"{r['steady']['amplitude_dr']:.2g} dr; epsilon {r['epsilon']:.3f} (isolated "
            f"{r['epsilon_isolated']:.3f}); section 2 at k: coupled {r['section2_coupled']:.4g} "
            f"({r['section2_coupled'] / r['rate']:.3f}x), isolated {r['section2_isolated']:.4g} "
            f"({r['section2_isolated'] / r['rate']:.3f}x); first envelope to saturate: ring "
            f"{r['place']}, first to break: {r['first_breakup_rings']}; run {r['run_cpu_s']:.1f} s "
            f"CPU, measure {r['measure_cpu_s']:.2f} s")
    law = result["rate_against_rings"]
    lines.append("rate ~ n_rings^" + (f"{law['exponent']:.3f} over {law['points']} ring numbers"
                                      if law else " - (fewer than two rates)"))
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rings", type=int, nargs="+", default=[7, 11, 21, 41])
    p.add_argument("--factor", type=float, default=30.0, help="Reynolds factor K (G M = K^2)")
    p.add_argument("--revolutions", type=float, default=None,
                   help="run length in revolutions at r1 (default the scan's)")
    p.add_argument("--out", default="bench_edge_growth")
    p.add_argument("--save", default=None, help="also write the printed report to this file")
    a = p.parse_args(argv)
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    result = measure(out, a.rings, a.factor, a.revolutions)
    text = report(result)
    print(text)
    if a.save:
        pathlib.Path(a.save).write_text(
            f"python benchmarks/bench_edge_growth.py --rings {' '.join(map(str, a.rings))} "
            f"--factor {a.factor:g}\n" + text + "\n")
    (out / "edge_growth.json").write_text(json.dumps(result, indent=1, default=str))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
