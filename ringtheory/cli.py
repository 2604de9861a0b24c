"""The ``ringtheory`` command line.

Each subcommand lives in its own module with a ``main(argv) -> int``; this
file only dispatches, so ``ringtheory --help`` imports nothing heavy.

    ringtheory derive              re-derive the paper's equations, with verdicts
    ringtheory simulate SCENE ...  run an SPH scene (ring, double_ring, annulus)
    ringtheory paper [--full]      check every claim of the paper, write a report
    ringtheory sweep SPEC --out D  run a grid of SPH scenes, serially or on dask
"""
from __future__ import annotations

import importlib
import sys

#: subcommand -> (module with main(argv), one-line help)
COMMANDS = {
    "derive": ("ringtheory.derive", "re-derive the paper's equations and print verdicts"),
    "simulate": ("ringtheory.sph.cli", "run an SPH scene: ring | double_ring | annulus"),
    "paper": ("ringtheory.paper", "check every claim of the paper and write a report"),
    "sweep": ("ringtheory.sweep", "run a grid of SPH scenes (JSON/TOML spec), serially or on dask"),
}


def _usage():
    lines = ["usage: ringtheory {" + ",".join(COMMANDS) + "} [options]", "", "commands:"]
    lines += [f"  {name:<10} {text}" for name, (_, text) in COMMANDS.items()]
    lines += ["", "Run 'ringtheory COMMAND --help' for a command's options."]
    return "\n".join(lines)


__all__ = ["COMMANDS", "main"]


def main(argv=None):
    """``ringtheory COMMAND ...``: dispatch to the subcommand's ``main`` (:data:`COMMANDS`);
    returns its exit code (2 for an unknown command).

    Examples
    --------
    >>> import contextlib, io
    >>> from ringtheory.cli import main
    >>> out = io.StringIO()
    >>> with contextlib.redirect_stdout(out):
    ...     code = main(["--version"])
    >>> code, out.getvalue().strip() == __import__("ringtheory").__version__
    (0, True)
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(_usage())
        return 0
    if argv[0] in ("-V", "--version"):
        from ringtheory import __version__

        print(__version__)
        return 0
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        print(f"ringtheory: unknown command {name!r}\n\n{_usage()}", file=sys.stderr)
        return 2
    module = importlib.import_module(COMMANDS[name][0])
    return int(module.main(rest) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
