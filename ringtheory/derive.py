"""``ringtheory derive``: every derivation, each beside the paper's printed form.

Each theory module listed in :data:`PROVIDERS` exposes
``equation_checks() -> list[ringtheory._report.Check]``; this command collects
them in the paper's order and prints printed form, derived form and verdict.
"""
from __future__ import annotations

import argparse
import importlib
import json
import sys
import time

from ringtheory._report import format_checks

#: modules with an ``equation_checks()`` function, in the paper's order
PROVIDERS = (
    "ringtheory.spreading",   # section 1: eq (2), the Green's-function solution, v_r
    "ringtheory.linear",      # section 2 and appendix: A1-A4, (5)-(18), nu = alpha h c / 8
    "ringtheory.lattice",     # Phi, Psi, epsilon, (19), (20), stability conditions
)


def collect(providers=PROVIDERS, *, stream=None):
    """Run every provider; return the list of checks (in order)."""
    checks = []
    for name in providers:
        t0 = time.perf_counter()
        module = importlib.import_module(name)
        got = list(module.equation_checks())
        if stream is not None:
            print(f"# {name}: {len(got)} results in {time.perf_counter() - t0:.1f} s",
                  file=stream, flush=True)
        checks.extend(got)
    return checks


def main(argv=None):
    parser = argparse.ArgumentParser(prog="ringtheory derive", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", metavar="FILE", help="also write the checks as JSON")
    parser.add_argument("--only", metavar="MODULE", action="append",
                        help="run only this provider (e.g. ringtheory.linear); repeatable")
    args = parser.parse_args(argv)
    providers = tuple(args.only) if args.only else PROVIDERS
    checks = collect(providers, stream=sys.stderr)
    print(format_checks(checks))
    counts = {}
    for c in checks:
        counts[c.verdict] = counts.get(c.verdict, 0) + 1
    print("summary: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump([c.as_dict() for c in checks], fh, indent=2, default=str)
    return 0
