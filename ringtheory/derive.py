"""``ringtheory derive``: every derivation, each beside the paper's printed form.

The checks live in :mod:`ringtheory.checks`, one module per part of the paper;
this command evaluates every row in the paper's order and prints printed
form, derived form and the verdict its rule computed.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

from ringtheory._report import format_checks

__all__ = ["collect", "main", "summary_line"]


def _evaluate(row):
    """The row's check; a row whose computation raises is an ``error`` record, not a
    verdict (its exception in ``note``, the traceback in ``data``)."""
    import traceback

    from ringtheory import checks
    from ringtheory._report import ERROR, Check

    try:
        return checks.result(row.id)
    except Exception as exc:  # one row's failure never hides the others
        return Check(id=row.id, title=row.title, printed="", derived="", verdict=ERROR,
                     note=f"the computation raised {type(exc).__name__}: {exc}",
                     data={"traceback": traceback.format_exc()})


def collect(sections=None, *, stream=None, ids=None, verbose=False):
    """Evaluate every row of ``sections`` (default: all) -- or, with ``ids``, only those
    check ids -- and return the list of checks, in the paper's order.

    ``stream`` gets a line per section (its count and time); ``verbose`` adds a line
    per row.  A row whose computation raises comes back with the outcome ``error``.

    Examples
    --------
    >>> from ringtheory.derive import collect
    >>> [(c.id, c.verdict) for c in collect(["section3"])]     # the rotation period 5.4
    [('period_5.4', 'confirmed')]
    >>> [c.id for c in collect(ids=["period_5.4"])]
    ['period_5.4']
    """
    from ringtheory import checks

    checks_out = []
    for name in sections or checks.SECTIONS:
        t0 = time.perf_counter()
        got = []
        for row in checks.section_rows(name):
            if ids is not None and row.id not in ids:
                continue
            t_row = time.perf_counter()
            got.append(_evaluate(row))
            if stream is not None and verbose:
                print(f"#   {row.id}: {got[-1].verdict} ({time.perf_counter() - t_row:.2f} s)",
                      file=stream, flush=True)
        if stream is not None and (got or ids is None):
            print(f"# ringtheory.checks.{name}: {len(got)} results in "
                  f"{time.perf_counter() - t0:.1f} s", file=stream, flush=True)
        checks_out.extend(got)
    return checks_out


def summary_line(checks):
    """The closing line of ``ringtheory derive``: the verdicts of the check rows, saying
    that it counts rows of :mod:`ringtheory.checks` (``ringtheory paper`` counts ledger
    claims, a different list: a claim may rest on several rows, or on SPH runs).

    Examples
    --------
    >>> from ringtheory.derive import collect, summary_line
    >>> summary_line(collect(["section3"]))
    'summary: 1 confirmed (1 check rows; ringtheory paper counts ledger claims)'
    """
    from ringtheory.checks.rules import count_verdicts

    counts = ", ".join(f"{v} {k}" for k, v in count_verdicts(checks).items())
    return (f"summary: {counts} ({len(checks)} check rows; ringtheory paper counts "
            "ledger claims)")


def main(argv=None):
    """``ringtheory derive [--only SECTION|ID] [--json FILE] [--quiet|--verbose]``: print
    every derived equation beside the printed one, with its verdict; returns the exit
    code (1 when a row's computation raised, or --json cannot be written).

    Examples
    --------
    >>> import contextlib, io
    >>> from ringtheory.derive import main
    >>> out = io.StringIO()
    >>> with contextlib.redirect_stdout(out):
    ...     code = main(["--only", "section3", "--quiet"])
    >>> code, out.getvalue().splitlines()[-1]     # doctest: +ELLIPSIS
    (0, 'summary: 1 confirmed (1 check rows; ringtheory paper counts ledger claims)')
    """
    from ringtheory import checks as registry
    from ringtheory._options import (
        add_progress_flags,
        check_writable,
        did_you_mean,
        negative_values,
    )
    from ringtheory._report import ERROR
    from ringtheory.checks import SECTIONS

    parser = argparse.ArgumentParser(prog="ringtheory derive", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", metavar="FILE", help="also write the checks as JSON")
    parser.add_argument("--only", metavar="SECTION|ID", action="append",
                        help="derive only this section of ringtheory.checks "
                             f"({', '.join(SECTIONS)}) or this check id, as `ringtheory paper "
                             "--only` computes only the claims named; repeatable")
    add_progress_flags(parser)
    args = parser.parse_args(negative_values(sys.argv[1:] if argv is None else argv))
    sections, ids = None, None
    if args.only:
        known = list(registry.rows())
        bad = [x for x in args.only if x not in SECTIONS and x not in known]
        if bad:
            parser.error(f"--only {bad[0]!r} is neither a section ({', '.join(SECTIONS)}) nor "
                         f"a check id{did_you_mean(bad[0], list(SECTIONS) + known)}")
        named = [x for x in args.only if x in SECTIONS]
        ids = {x for x in args.only if x in known}
        if named and not ids:
            sections, ids = tuple(s for s in SECTIONS if s in named), None
        else:   # check ids, and the rows of any section named beside them
            ids |= {r.id for s in named for r in registry.section_rows(s)}
    if args.json:      # refuse a path that cannot be written before the derivations run
        try:
            check_writable(args.json, "--json")
        except ValueError as exc:
            return _fail(str(exc))
    checks = collect(sections, stream=None if args.quiet else sys.stderr, ids=ids,
                     verbose=args.verbose)
    print(format_checks(checks))
    print(summary_line(checks))
    if args.json:
        try:
            with open(args.json, "w") as fh:
                json.dump([c.as_dict() for c in checks], fh, indent=2, default=str)
        except OSError as exc:
            return _fail(f"cannot write --json {args.json!r}: {exc.strerror or exc}")
    failed = [c for c in checks if c.verdict == ERROR]
    for c in failed:
        print(f"ringtheory derive: {c.id}: error: {c.note}", file=sys.stderr)
        if args.verbose:
            print(c.data.get("traceback", ""), file=sys.stderr)
    return 1 if failed else 0


def _fail(message, code=1):
    print(f"ringtheory derive: {message}", file=sys.stderr)
    return code
