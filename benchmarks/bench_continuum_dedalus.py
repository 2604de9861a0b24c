"""Growth rates of the annulus's modes from the Dedalus eigenvalue problem, and their cost.

For each bulk-over-shear ratio zeta/nu (2D convention), each G M (Re = sqrt(G M r1)/nu at
the paper's nu) and each radial resolution nr, the fastest-growing resolved mode in [r1, r2]
of every m (``ringtheory.continuum_dedalus.leading_modes``) and the seconds each m took
(building Dedalus's matrices dominates; the machine's load makes them noisy).  Writes
``OUT/continuum_dedalus.json`` and prints one table row per (zeta/nu, gm, m) with the rate
at each nr and the relative change between the two highest nr (the convergence).

Run (3-50 s per m and nr, by the machine's load; 153 cases per nr by default)::

    OMP_NUM_THREADS=1 python benchmarks/bench_continuum_dedalus.py --nr 96 --out a
    OMP_NUM_THREADS=1 python benchmarks/bench_continuum_dedalus.py --nr 128 --out b \
        --against a/continuum_dedalus.json
    python benchmarks/bench_continuum_dedalus.py --table a/*.json b/*.json --out c  # merge
    python benchmarks/bench_continuum_dedalus.py --ms 0 1 --gm 1 --nr 32 48 --zeta 2  # tiny
"""
import argparse
import json
import math
import pathlib
import time


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ms", type=int, nargs="+", default=list(range(17)))
    p.add_argument("--gm", type=float, nargs="+", default=[1.0, 100.0, 900.0])
    p.add_argument("--zeta", type=float, nargs="+", default=[2.0, 1 / 3, 0.0])
    p.add_argument("--nr", type=int, nargs="+", default=[96, 128])
    p.add_argument("--out", default="bench_out")
    p.add_argument("--table", nargs="+", default=None, metavar="JSON",
                   help="no computation: merge these runs' continuum_dedalus.json into "
                        "OUT/continuum_dedalus.md (one row per zeta/nu, gm, m; the rate at "
                        "each nr and the relative change between the two highest)")
    p.add_argument("--against", default=None,
                   help="a previous run's continuum_dedalus.json (another nr): each row's "
                        "relative change is taken against its rate of the same case")
    a = p.parse_args(argv)
    if a.table:
        return write_table(a.table, pathlib.Path(a.out))

    from ringtheory.continuum_dedalus import ContinuumSetup, leading_modes, spreading_rate

    before = {}
    if a.against:
        for row in json.loads(pathlib.Path(a.against).read_text())["rows"]:
            key = [k for k in row if k.startswith("s_nr") and row[k] is not None]
            if key:
                before[(row["zeta_over_nu"], row["gm"], row["m"])] = complex(*row[key[-1]])
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for z in a.zeta:
        for gm in a.gm:
            setup = ContinuumSetup(zeta_over_nu=z, gm=gm)
            per_nr = {}
            for nr in a.nr:
                for m in a.ms:
                    t0 = time.perf_counter()
                    mode = leading_modes([m], nr=nr, setup=setup)[m]
                    dt = time.perf_counter() - t0
                    per_nr.setdefault(nr, {})[m] = (mode, dt)
            for m in a.ms:
                rates = {nr: per_nr[nr][m][0] for nr in a.nr}
                row = {"zeta_over_nu": z, "gm": gm, "reynolds": setup.reynolds, "m": m,
                       "spreading_rate": spreading_rate(setup),
                       "seconds": {str(nr): per_nr[nr][m][1] for nr in a.nr}}
                for nr, mode in rates.items():
                    row[f"s_nr{nr}"] = None if mode is None else [mode.s.real, mode.s.imag]
                    row[f"efolds_per_period_nr{nr}"] = None if mode is None else \
                        mode.efolds_per_period
                hi = [rates[nr] for nr in sorted(a.nr)[-2:]]
                prev = before.get((z, gm, m))
                if len(a.nr) > 1 and all(x is not None for x in hi):
                    row["relative_change"] = _change(hi[1].s, hi[0].s)
                elif prev is not None and hi[-1] is not None:
                    row["relative_change"] = _change(hi[-1].s, prev)
                else:
                    row["relative_change"] = None
                rows.append(row)
                best = rates[max(a.nr)]
                rate = "none" if best is None else f"{best.s.real:+.6e}"
                ef = "" if best is None else f"{best.efolds_per_period:+.4f}"
                rc = row["relative_change"]
                rcs = "-" if rc is None else f"{rc:.1e}"
                secs = " ".join(f"{per_nr[nr][m][1]:.1f}" for nr in a.nr)
                print(f"zeta/nu={z:.3f} gm={gm:g} Re={setup.reynolds:.0f} m={m:2d} "
                      f"Re(s)={rate} e-folds/rev(r1)={ef} change={rcs} seconds={secs}",
                      flush=True)
            _write(out, a, rows)      # after each (zeta/nu, gm): a long run keeps its part
    _write(out, a, rows)
    print(f"wrote {out / 'continuum_dedalus.json'}")


def _write(out, a, rows):
    from ringtheory.continuum_dedalus import ContinuumSetup

    meta = {"nu": ContinuumSetup().nu, "ms": a.ms, "nr": a.nr,
            "note": "Re(s) > 0 grows; e-folds per rotation period at r1; relative_change "
                    "|s(nr_max) - s(nr_prev)| / |s(nr_max)|"}
    (out / "continuum_dedalus.json").write_text(json.dumps({"meta": meta, "rows": rows},
                                                           indent=1, default=_num))


def _change(s, s_prev):
    """``|s - s_prev| / |s|``, against s_prev or its conjugate (at m = 0 the spectrum is
    symmetric under conjugation, so either of a pair may lead)."""
    return min(abs(s - s_prev), abs(s - s_prev.conjugate())) / abs(s)


def write_table(files, out):
    """Merge the rows of several runs (each one nr) into one markdown table."""
    cases, nrs = {}, set()
    for f in files:
        for row in json.loads(pathlib.Path(f).read_text())["rows"]:
            key = (row["zeta_over_nu"], row["gm"], row["m"])
            c = cases.setdefault(key, {"reynolds": row["reynolds"],
                                       "spreading_rate": row["spreading_rate"], "s": {}})
            for k, v in row.items():
                if k.startswith("s_nr") and v is not None:
                    c["s"][int(k[4:])] = complex(*v)
                    nrs.add(int(k[4:]))
    nrs = sorted(nrs)
    lines = ["# Leading growth rates of the frozen Gaussian annulus (Dedalus EVP)", "",
             "Written by `benchmarks/bench_continuum_dedalus.py --table`.  Re s > 0 grows "
             "(1/time, code units); e/rev = Re s times the rotation period at r1; change = "
             "|s(nr_max) - s(nr_prev)| / |s(nr_max)| (s_prev or its conjugate); spreading = "
             "the frozen profile's own rate (`spreading_rate`).", "",
             "| zeta/nu | G M | Re | m | " + " | ".join(f"Re s (nr={n})" for n in nrs)
             + " | Im s | e/rev | change | spreading |",
             "|" + "---|" * (8 + len(nrs))]
    from ringtheory.model import rotation_period
    from ringtheory.paper_setup import ANNULUS

    for (z, gm, m), c in sorted(cases.items(), key=lambda kv: (-kv[0][0], kv[0][1], kv[0][2])):
        have = [n for n in nrs if n in c["s"]]
        rates = " | ".join(f"{c['s'][n].real:+.6e}" if n in c["s"] else "-" for n in nrs)
        best = c["s"][have[-1]] if have else None
        change = (f"{_change(best, c['s'][have[-2]]):.1e}" if len(have) > 1 else "-")
        ef = f"{best.real * rotation_period(ANNULUS.r1, gm):+.4e}" if best is not None else "-"
        im = f"{best.imag:+.5g}" if best is not None else "-"
        lines.append(f"| {z:.3g} | {gm:g} | {c['reynolds']:.0f} | {m} | {rates} | {im} | {ef} "
                     f"| {change} | {c['spreading_rate']:.3g} |")
    out.mkdir(parents=True, exist_ok=True)
    (out / "continuum_dedalus.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'continuum_dedalus.md'} ({len(cases)} rows)")


def _num(x):
    if isinstance(x, complex):
        return [x.real, x.imag]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    raise TypeError(type(x))


if __name__ == "__main__":
    main()
