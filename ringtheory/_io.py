"""Atomic file writes: a reader sees the old file or the new one, never a part.

Each writer writes a temporary file of its own (named with its process id and
a random tag, so two processes writing the same path never share one) and
renames it over the target.  Used by the ledger, the run engine's checkpoints
and the sweeps.  A write that fails (a full disk, say) leaves the old file as it
was, removes its temporary file and raises :class:`WriteFailed`.
"""
from __future__ import annotations

import os
import pathlib
import uuid

__all__ = ["WriteFailed", "atomic_write_text"]


class WriteFailed(OSError):
    """A file could not be written (a full disk, a read-only folder, ...).

    An ``OSError`` with the ``errno`` of the failure and a message naming the file; the
    previous version of the file is untouched.  Raised through by the ledger and the
    sweeps (a storage fault is not a result of a claim): the command stops with one
    line, and what was written before stays readable.
    """


def atomic_write_text(path, text):
    """Write ``text`` to ``path`` atomically; return the path.

    Parameters
    ----------
    path : str or os.PathLike
    text : str

    Raises
    ------
    WriteFailed
        The temporary file could not be written or renamed; ``path`` is as it was.
    """
    path = pathlib.Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    except WriteFailed:
        raise
    except OSError as exc:
        raise WriteFailed(exc.errno, f"cannot write {path}: {exc.strerror or exc}") from exc
    finally:
        if tmp.exists():
            tmp.unlink()
    return path
