"""The claims' stop rule on and off: same verdicts, same numbers the rules read, less CPU.

Issue 23 target 2.  The annulus's long runs stop by ``"claims"``
(:func:`ringtheory.experiments.annulus.readers_decided`: once ``fig1``'s agreement window,
``inner_edge_onset``'s thresholds, the departure scaling's L1 levels and the break-up
snapshot are all past) unless ``RINGTHEORY_CLAIMS_STOP=0`` (the default of
``LedgerConfig.claims_stop``, which a caller in Python sets directly), which gives the old
rules (to the end, or until every ring is broken).  This script compares two report directories
written with the rule on and off::

    RINGTHEORY_CLAIMS_STOP=0 ringtheory paper --only fig1 --only nu_alpha_h_c_over_8 \\
        --only inner_edge_onset --out OFF
    ringtheory paper --only fig1 --only nu_alpha_h_c_over_8 --only inner_edge_onset --out ON
    python benchmarks/bench_stop_rule.py OFF ON

and prints, per claim, whether the verdict and every number its rule reads agree
(:func:`rule_read`: the samples up to each run's horizon, the break-up, the crossings at
the inner-edge thresholds, the first L1 crossings, the per-run assessments, the runs that
meet the rule, the departure scaling, the nu ratios), then each run's CPU seconds and
stop reason and the CPU saved (the ratio measured from the two directories' runs).
Exit 1 when anything the rules read differs.  ``tests/test_stop_rule.py`` applies
:func:`compare` to the tiny ledger.
"""
from __future__ import annotations

import argparse
import json
import pathlib
import sys

#: the claims that read the long annulus runs (and nu, which reads the Fig. 1 runs beside)
CLAIMS = ("fig1", "inner_edge_onset", "nu_alpha_h_c_over_8")


def _name(x):
    h = "adaptive" if x["smoothing"] == "adaptive" else f"h={x['h_over_dr']:g}dr"
    return f"{x['n_rings']} rings {h}"


def _run_read(x):
    """What the rules read of one run of ``data["series"]``."""
    from ringtheory.criteria import INNER_EDGE_THRESHOLDS
    from ringtheory.experiments.annulus import MAIN_H

    if x.get("skipped"):
        return {"skipped": x["skipped"]}
    horizon = x["horizon_t"]
    upto = [i for i, t in enumerate(x["t"]) if t <= horizon * (1 + 1e-12)]
    out = {"t_to_horizon": [x["t"][i] for i in upto],
           "l1_to_horizon": [x["l1"][i] for i in upto],
           "horizon_t": horizon, "reached_horizon": x["reached_horizon"],
           "breakup_revolutions": x["breakup_revolutions"], "paused": x.get("paused"),
           "onsets": {f"{thr:g}": x["onsets"][f"{thr:g}"] for thr in INNER_EDGE_THRESHOLDS}}
    if x["smoothing"] == "fixed" and abs(x["h_over_dr"] - MAIN_H) < 1e-12:
        out["first_above"] = x["first_above"]  # the departure scaling's runs
    return out


def rule_read(entry):
    """The verdict and every number of a ledger entry (``{"id", "verdict", "data"}``) that
    its rule reads, as a JSON-comparable dict."""
    d = entry.get("data") or {}
    out = {"verdict": entry["verdict"]}
    if entry["id"] == "nu_alpha_h_c_over_8":
        out.update({k: d.get(k) for k in ("ratios", "rtol")})
        return out
    out["runs"] = {_name(x): _run_read(x) for x in d.get("series", [])}
    for k in ("runs_meeting_rule", "follows_to_inner_edge_breakup", "undecided_runs",
              "incomplete_runs", "tolerance_l1", "verdict_thresholds_dr",
              "onset_window_revolutions"):
        if k in d:
            out[k] = d[k]
    if "assessment" in d:
        out["assessment"] = d["assessment"]
    if "departure_scaling" in d:
        out["departure_scaling"] = d["departure_scaling"]
    return out


def _diff(a, b, path=""):
    """Where two JSON values differ (exact: the same runs to the same samples)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b), key=str):
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'on' if k in b else 'off'}")
            else:
                out += _diff(a[k], b[k], f"{path}/{k}")
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} items off, {len(b)} on"]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in _diff(x, y, f"{path}[{i}]")]
    return [] if a == b else [f"{path}: {a!r} off, {b!r} on"]


def compare(off, on):
    """``{claim id: [differences]}`` between two lists of ledger entries (rule off, on)."""
    a = {e["id"]: e for e in off}
    b = {e["id"]: e for e in on}
    return {cid: _diff(json.loads(json.dumps(rule_read(a[cid]))),
                       json.loads(json.dumps(rule_read(b[cid]))))
            for cid in CLAIMS if cid in a and cid in b}


def _entries(folder):
    doc = json.loads((pathlib.Path(folder) / "ledger.json").read_text())
    return doc["claims"]


def _runs(entries):
    for e in entries:
        if e["id"] == "fig1":
            return {_name(x): x for x in e["data"]["series"] if not x.get("skipped")}
    return {}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("off", help="report directory written with RINGTHEORY_CLAIMS_STOP=0")
    p.add_argument("on", help="report directory written with the rule on")
    args = p.parse_args(argv)
    off, on = _entries(args.off), _entries(args.on)
    bad = False
    for cid, diffs in compare(off, on).items():
        verdicts = ({e["id"]: e["verdict"] for e in off}[cid],
                    {e["id"]: e["verdict"] for e in on}[cid])
        print(f"{cid}: verdict off {verdicts[0]!r}, on {verdicts[1]!r}; numbers the rule "
              f"reads: {'identical' if not diffs else f'{len(diffs)} differ'}")
        for d in diffs[:20]:
            print(f"    {d}")
        bad |= bool(diffs)
    ra, rb = _runs(off), _runs(on)
    tot_a = tot_b = 0.0
    print("runs (CPU s off -> on, revolutions, why it ended with the rule on):")
    for name in ra:
        ca, cb = ra[name]["cost"], rb.get(name, {}).get("cost", {})
        tot_a += ca["cpu_s"]
        tot_b += cb.get("cpu_s", 0.0)
        print(f"  {name}: {ca['cpu_s']:.0f} -> {cb.get('cpu_s', float('nan')):.0f} s CPU, "
              f"{ca['end_revolutions']:.2f} -> {cb.get('end_revolutions', float('nan')):.2f} "
              f"rev; {rb.get(name, {}).get('stop_reason')}")
    if tot_a > 0:
        print(f"long runs: {tot_a:.0f} s CPU off, {tot_b:.0f} s on: {tot_a - tot_b:.0f} s "
              f"saved ({1 - tot_b / tot_a:.0%}; on/off = {tot_b / tot_a:.3f})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
