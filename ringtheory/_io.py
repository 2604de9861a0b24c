"""Atomic file writes: a reader sees the old file or the new one, never a part.

Each writer writes a temporary file of its own (named with its process id and
a random tag, so two processes writing the same path never share one) and
renames it over the target.  Used by the ledger, the claims' run checkpoints
and the sweeps.
"""
from __future__ import annotations

import os
import pathlib
import uuid

__all__ = ["atomic_write_text"]


def atomic_write_text(path, text):
    """Write ``text`` to ``path`` atomically; return the path.

    Parameters
    ----------
    path : str or os.PathLike
    text : str
    """
    path = pathlib.Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path
