"""Habits shared by every ``ringtheory`` command line (derive, paper, simulate, sweep).

The same progress flags (:func:`add_progress_flags`), negative numbers as option values
(:func:`negative_values`), a "did you mean" for a near-miss name (:func:`did_you_mean`),
writes checked before the work starts (:func:`check_writable`) and one Ctrl-C that stops
the work while the clean-up runs undisturbed (:func:`interrupt_once`, exit code
:data:`INTERRUPTED`).
"""
from __future__ import annotations

import contextlib
import os
import pathlib
import re
import signal
import threading

__all__ = ["INTERRUPTED", "add_progress_flags", "check_writable", "did_you_mean",
           "interrupt_once", "negative_values"]

#: the exit code of a command stopped by Ctrl-C (128 + SIGINT, as a shell reports it)
INTERRUPTED = 130

_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.I)


def add_progress_flags(parser):
    """Add ``--quiet`` (alias ``--no-progress``: no progress on stderr) and ``--verbose``
    (more detail than the default), mutually exclusive, as ``args.quiet`` and
    ``args.verbose``.

    Examples
    --------
    >>> import argparse
    >>> from ringtheory._options import add_progress_flags
    >>> parser = argparse.ArgumentParser()
    >>> add_progress_flags(parser)
    >>> args = parser.parse_args(["--no-progress"])
    >>> args.quiet, args.verbose
    (True, False)
    """
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--quiet", "--no-progress", dest="quiet", action="store_true",
                       help="no progress on stderr (--no-progress is the same flag); "
                            "warnings and errors are still printed")
    group.add_argument("--verbose", action="store_true",
                       help="a line per step of the work (claim, run, checkpoint) on stderr "
                            "besides the one progress line")


def negative_values(argv):
    """``argv`` with ``--opt -1e-4`` joined into ``--opt=-1e-4``, so that a negative number
    reaches the option's own range check (argparse reads ``-1e-4`` as an unknown flag).

    Examples
    --------
    >>> from ringtheory._options import negative_values
    >>> negative_values(["annulus", "--nu", "-1e-4", "--gm", "-2", "--quiet"])
    ['annulus', '--nu=-1e-4', '--gm=-2', '--quiet']
    """
    argv = list(argv)
    out = []
    i = 0
    while i < len(argv):
        tok = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else None
        if (isinstance(tok, str) and tok.startswith("--") and "=" not in tok and len(tok) > 2
                and isinstance(nxt, str) and _NUMBER.match(nxt)):
            out.append(f"{tok}={nxt}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def did_you_mean(word, choices):
    """``" (did you mean 'x'?)"`` for the closest of ``choices`` to ``word``, else "".

    Examples
    --------
    >>> from ringtheory._options import did_you_mean
    >>> did_you_mean("fig1_reynold", ["fig1", "fig1_reynolds", "eq7"])
    " (did you mean 'fig1_reynolds'?)"
    >>> did_you_mean("zzz", ["fig1"])
    ''
    """
    import difflib

    close = difflib.get_close_matches(str(word), [str(c) for c in choices], n=3, cutoff=0.6)
    if not close:
        return ""
    return " (did you mean " + " or ".join(repr(c) for c in close) + "?)"


def check_writable(path, flag, kind="file"):
    """Raise ``ValueError`` naming ``flag`` when ``path`` cannot be written -- before any
    work is done: for ``kind="file"`` its folder must exist and take a new file (a probe
    file is created and removed) and the path must not be a folder; for ``kind="dir"`` the
    folder (when it exists) must take a new file, else its nearest existing parent must.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory._options import check_writable
    >>> check_writable(tempfile.mkdtemp() + "/out.json", "--json")
    >>> check_writable("/nonexistent-folder/out.json", "--json")
    Traceback (most recent call last):
    ...
    ValueError: --json '/nonexistent-folder/out.json': the folder '/nonexistent-folder' does not exist
    """
    import tempfile

    path = pathlib.Path(path)
    if kind == "file":
        if path.is_dir():
            raise ValueError(f"{flag} {str(path)!r} is a folder, not a file")
        folder = path.parent if str(path.parent) else pathlib.Path(".")
        if not folder.is_dir():
            raise ValueError(f"{flag} {str(path)!r}: the folder {str(folder)!r} does not exist")
        if path.exists() and not os.access(path, os.W_OK):
            raise ValueError(f"{flag} {str(path)!r} cannot be written (read-only)")
    else:
        if path.exists() and not path.is_dir():
            raise ValueError(f"{flag} {str(path)!r} is an existing file, not a folder")
        folder = path
        while not folder.exists():
            folder = folder.parent
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".ringtheory-probe-"):
            pass
    except OSError as exc:
        raise ValueError(f"{flag} {str(path)!r} cannot be written: {str(folder)!r} takes no "
                         f"new file ({exc.strerror or exc})") from None


@contextlib.contextmanager
def interrupt_once():
    """Within it, the first SIGINT raises ``KeyboardInterrupt`` and every later one is
    ignored, so that the clean-up that follows (a cluster shut down, a lock released) is
    not cut short by a second Ctrl-C.  The previous handler is restored on exit.  Outside
    the main thread it does nothing.

    Examples
    --------
    >>> import os, signal, time
    >>> from ringtheory._options import interrupt_once
    >>> try:
    ...     with interrupt_once():
    ...         os.kill(os.getpid(), signal.SIGINT)
    ...         time.sleep(1)
    ... except KeyboardInterrupt:
    ...     print("stopped")
    stopped
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
