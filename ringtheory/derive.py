"""``ringtheory derive``: every derivation, each beside the paper's printed form.

The checks live in :mod:`ringtheory.checks`, one module per part of the paper;
this command evaluates every row in the paper's order and prints printed
form, derived form and the verdict its rule computed.
"""
from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time

from ringtheory._report import format_checks

__all__ = ["collect", "main"]


def collect(sections=None, *, stream=None):
    """Evaluate every row of ``sections`` (default: all); return the list of checks, in order.

    Examples
    --------
    >>> from ringtheory.derive import collect
    >>> [(c.id, c.verdict) for c in collect(["section3"])]     # the rotation period 5.4
    [('period_5.4', 'confirmed')]
    """
    from ringtheory import checks

    checks_out = []
    for name in sections or checks.SECTIONS:
        t0 = time.perf_counter()
        got = [checks.result(row.id) for row in checks.section_rows(name)]
        if stream is not None:
            print(f"# ringtheory.checks.{name}: {len(got)} results in "
                  f"{time.perf_counter() - t0:.1f} s", file=stream, flush=True)
        checks_out.extend(got)
    return checks_out


def main(argv=None):
    """``ringtheory derive [--only SECTION] [--json FILE]``: print every derived equation
    beside the printed one, with its verdict; returns the exit code.

    Examples
    --------
    >>> import contextlib, io
    >>> from ringtheory.derive import main
    >>> out = io.StringIO()
    >>> with contextlib.redirect_stdout(out):
    ...     code = main(["--only", "section3"])
    >>> code, out.getvalue().splitlines()[-1]
    (0, 'summary: 1 confirmed')
    """
    from ringtheory.checks import SECTIONS
    from ringtheory.checks.rules import count_verdicts

    parser = argparse.ArgumentParser(prog="ringtheory derive", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", metavar="FILE", help="also write the checks as JSON")
    parser.add_argument("--only", metavar="SECTION", action="append", choices=SECTIONS,
                        help="run only this section of ringtheory.checks; repeatable")
    args = parser.parse_args(argv)
    if args.json:      # refuse a path that cannot be written before the derivations run
        target = pathlib.Path(args.json)
        parent = target.parent if str(target.parent) else pathlib.Path(".")
        if target.is_dir():
            return _fail(f"--json {args.json!r} is a directory, not a file")
        if not parent.is_dir():
            return _fail(f"--json {args.json!r}: the folder {str(parent)!r} does not exist "
                         f"(or is not a folder)")
    checks = collect(tuple(args.only) if args.only else None, stream=sys.stderr)
    print(format_checks(checks))
    print("summary: " + ", ".join(f"{v} {k}" for k, v in count_verdicts(checks).items()))
    if args.json:
        try:
            with open(args.json, "w") as fh:
                json.dump([c.as_dict() for c in checks], fh, indent=2, default=str)
        except OSError as exc:
            return _fail(f"cannot write --json {args.json!r}: {exc.strerror or exc}")
    return 0


def _fail(message, code=1):
    print(f"ringtheory derive: {message}", file=sys.stderr)
    return code
