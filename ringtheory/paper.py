"""``ringtheory paper``: check every claim of the paper and write a report.

Runs every claim of :data:`ringtheory.claims.REGISTRY` -- the equations via the
theory modules, the printed numbers by arithmetic, the single-ring growth
rates, break-up, double ring and spreading annulus by SPH simulation -- and
writes into the report directory (``--out DIR``, default ``paper_report``):

``ledger.json``   one entry per claim with exactly the fields ``id, claim,
                  paper_value, toolkit_value, verdict, evidence``;
``ledger.md``     the same as a Markdown report, with the figures;
``*.png``         Fig. 1, Fig. 2 and the diagnostic charts;
``results/``      one JSON file per finished claim (the resume state);
``runs/``         cached SPH runs.

Each claim's result is saved the moment it completes, and every SPH run is
checkpointed as it goes, so an interrupted run resumed with the same ``--out``
recomputes only what is missing.  The quick default (about 1 minute on an
idle core, 2-3 minutes on a busy one) uses reduced resolution, stated in each
claim's evidence: the annulus with 5, 7 and 11 rings (Fig. 1 at 11) and the
break-up at 7.  ``--full`` uses the paper's resolution: Fig. 1 with 21 rings
(22,420 particles), the resolution study at 11, 21 and 41 rings (85,000
particles) and the break-up at 21 -- about 17 minutes on one core (measured:
940 s for the three annulus claims, of which 569 s is the 41-ring run, and
under a minute for the rest; not part of the test suite).  Progress goes
to stderr, the summary to stdout.
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import sys
import time
import traceback

from ringtheory.claims import (
    REGISTRY,
    Claim,
    LedgerConfig,
    get_claim_function,
)

__all__ = ["main", "run_ledger", "write_report"]


def _atomic_write(path, text):
    path = pathlib.Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _result_path(config, claim_id):
    path = config.out / "results"
    path.mkdir(parents=True, exist_ok=True)
    return path / f"{claim_id}.json"


def _load_saved(config, claim_id):
    path = _result_path(config, claim_id)
    if not path.exists():
        return None
    try:
        saved = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if saved.get("mode") != config.mode or saved.get("error"):
        return None
    return Claim.from_dict(saved["claim"])


def _save(config, claim, seconds, error=False):
    payload = {"mode": config.mode, "seconds": seconds, "error": error,
               "claim": claim.as_dict()}
    _atomic_write(_result_path(config, claim.id), json.dumps(payload, indent=2, default=str))


def run_ledger(config, ids=None, *, fresh=False):
    """Compute (or load) every claim; return the list of :class:`Claim`.

    Parameters
    ----------
    config : ringtheory.claims.LedgerConfig
    ids : sequence of str, optional
        Only these claim ids (default: all of :data:`REGISTRY`).
    fresh : bool
        Ignore saved claim results in ``config.out/results`` (the SPH runs
        checkpointed in ``config.out/runs`` are still reused).
    """
    known = [cid for cid, _, _ in REGISTRY]
    ids = known if ids is None else list(ids)
    for cid in ids:
        if cid not in known:
            raise ValueError(f"ids must name registered claims ({known}), got {cid!r}")
    config.out.mkdir(parents=True, exist_ok=True)
    if fresh:
        config.clear_cache()  # in-process analysis shared between claims (annulus runs)
    claims = []
    t_all = time.perf_counter()
    for number, cid in enumerate(ids, 1):
        saved = None if fresh else _load_saved(config, cid)
        if saved is not None:
            config.log(f"[{number}/{len(ids)}] {cid}: resumed from saved result ({saved.verdict})")
            claims.append(saved)
            continue
        config.log(f"[{number}/{len(ids)}] {cid}: computing ({config.mode}) ...")
        t0 = time.perf_counter()
        error = False
        try:
            claim = get_claim_function(cid)(config)
        except ImportError as exc:
            # a piece of the toolkit is absent: say so, and retry on resume
            error = True
            claim = Claim(id=cid, claim=f"(claim {cid})", paper_value="", toolkit_value="",
                          verdict="not reproduced",
                          evidence=f"could not run: a toolkit module is missing ({exc}).")
        except Exception as exc:  # report the failure honestly, keep going
            error = True
            tb = traceback.format_exc(limit=3)
            claim = Claim(id=cid, claim=f"(claim {cid})", paper_value="", toolkit_value="",
                          verdict="not reproduced",
                          evidence=f"the check raised {type(exc).__name__}: {exc}. {tb}")
        seconds = time.perf_counter() - t0
        _save(config, claim, seconds, error=error)
        config.log(f"[{number}/{len(ids)}] {cid}: {claim.verdict} ({seconds:.1f} s)")
        claims.append(claim)
    config.log(f"ledger: {len(claims)} claims in {time.perf_counter() - t_all:.1f} s")
    return claims


def _md_escape(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def write_report(claims, config):
    """Write ``ledger.json`` and ``ledger.md`` into ``config.out``; return their paths."""
    entries = [c.ledger_entry() for c in claims]
    json_path = config.out / "ledger.json"
    _atomic_write(json_path, json.dumps(entries, indent=2))
    counts = {}
    for c in claims:
        counts[c.verdict] = counts.get(c.verdict, 0) + 1
    lines = [
        "# Claims ledger: Maddison, Murray & Monaghan (1995)",
        "",
        f"Mode: **{config.mode}** (`ringtheory paper{' --full' if config.full else ''}`). "
        "Code units G M = 1; a rotation period at radius r is 2π r^1.5.",
        "",
        "Summary: " + ", ".join(f"{v} {k}" for k, v in counts.items()),
        "",
        "| id | claim | paper | toolkit | verdict |",
        "|---|---|---|---|---|",
    ]
    for c in claims:
        lines.append(f"| {c.id} | {_md_escape(c.claim)} | {_md_escape(c.paper_value)} | "
                     f"{_md_escape(c.toolkit_value)} | **{c.verdict}** |")
    lines.append("")
    for c in claims:
        lines += [f"## {c.id}: {c.claim}", "",
                  f"- paper: {c.paper_value}", f"- toolkit: {c.toolkit_value}",
                  f"- verdict: **{c.verdict}**", "", c.evidence, ""]
        for fig in c.figures:
            lines += [f"![{c.id}]({fig})", ""]
    md_path = config.out / "ledger.md"
    _atomic_write(md_path, "\n".join(lines))
    return json_path, md_path


def _summary(claims):
    width = max((len(c.id) for c in claims), default=4)
    lines = [f"{c.id:<{width}}  {c.verdict:<15} {c.toolkit_value[:90]}" for c in claims]
    counts = {}
    for c in claims:
        counts[c.verdict] = counts.get(c.verdict, 0) + 1
    lines.append("summary: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="ringtheory paper", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--full", action="store_true",
                        help="paper resolution (about 17 minutes); default: quick reduced runs")
    parser.add_argument("--out", default="paper_report", metavar="DIR",
                        help="report directory (default: paper_report); reuse it to resume")
    parser.add_argument("--only", action="append", metavar="ID",
                        help="compute only this claim id (repeatable)")
    parser.add_argument("--fresh", action="store_true",
                        help="ignore the saved claim results in DIR and recompute every claim "
                             "(SPH runs checkpointed in DIR/runs are reused: delete that folder "
                             "to rerun the simulations)")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    parser.add_argument("--tiny", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    config = LedgerConfig(full=args.full, out=pathlib.Path(args.out),
                          progress=not args.quiet, tiny=args.tiny)
    try:
        claims = run_ledger(config, args.only, fresh=args.fresh)
    except ValueError as exc:
        parser.error(str(exc))
    json_path, md_path = write_report(claims, config)
    print(_summary(claims))
    print(f"report: {md_path} and {json_path}")
    return 0

