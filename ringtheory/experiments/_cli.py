"""``python -m ringtheory.experiments.<name>``: run one experiment alone, without the ledger.

Each experiment module ends with ``main(argv)`` built here: ``--out DIR`` (runs
checkpointed under ``DIR/runs``, resumable), ``--mode tiny|quick|full`` (the
:class:`~ringtheory.experiments.config.LedgerConfig` modes), ``--quiet``; the result is
written to ``DIR/<name>.json`` and its path printed.
"""
from __future__ import annotations

import argparse
import json
import pathlib


def _jsonable(obj):
    # numbers of NumPy, tuples and paths, as strict JSON (no NaN: None)
    import math

    import numpy as np

    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, (np.integer, np.bool_)):
        return obj.item()
    if isinstance(obj, pathlib.Path):
        return str(obj)
    return obj


def run_alone(argv, *, name, doc, compute):
    """Parse ``argv``, run ``compute(config)`` and write its result to ``<out>/<name>.json``.

    Returns the exit code (0).
    """
    from ringtheory.experiments.config import LedgerConfig

    first, _, rest = (doc or "").strip().partition("\n")
    parser = argparse.ArgumentParser(
        prog=f"python -m ringtheory.experiments.{name}", description=first,
        epilog=rest.strip(), formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=f"experiment_{name}", metavar="DIR",
                        help="report directory: runs checkpointed in DIR/runs (reuse it to "
                             "resume), the result in DIR/%(prog)s.json (default: %(default)s)"
                        .replace("%(prog)s", name))
    parser.add_argument("--mode", choices=("tiny", "quick", "full"), default="tiny",
                        help="the ledger's modes: tiny (seconds; a framework test), quick "
                             "(the quick ledger's runs), full (the paper's resolution; "
                             "hours); default: %(default)s")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = parser.parse_args(argv)
    config = LedgerConfig(tiny=args.mode == "tiny", full=args.mode == "full", out=args.out,
                          progress=not args.quiet)
    config.out.mkdir(parents=True, exist_ok=True)
    path = config.out / f"{name}.json"
    path.write_text(json.dumps(_jsonable(compute(config)), indent=1, allow_nan=False))
    print(path)
    return 0
