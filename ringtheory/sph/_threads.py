"""The SPH code's thread pool: work split into fixed pieces, run on ``threads`` threads.

NumPy releases the GIL inside its ufunc loops, ``np.take``, ``np.add.reduceat``
and ``np.bincount`` (not in ``np.repeat``, measured), so pieces of one array
computation run in parallel on a thread pool.  Every caller splits its work
into pieces that depend only on the data, never on the number of threads,
and combines the pieces' results in a fixed order: the result is the same
bit for bit with any thread count (and so is a resumed run).
"""
from __future__ import annotations

__all__ = ["DEFAULT_THREADS", "run_pieces"]

#: Threads used when a caller passes ``threads=None``: the development machine's two
#: cores, faster than one (``benchmarks/bench_sph.py`` prints both; figures:
#: docs/design/performance.rst).  The result is identical with any number.
DEFAULT_THREADS = 2

_POOLS = {}


def run_pieces(fn, items, threads=None):
    """``[fn(it) for it in items]``, on ``threads`` threads (None: :data:`DEFAULT_THREADS`)."""
    items = list(items)
    threads = DEFAULT_THREADS if threads is None else int(threads)
    if threads <= 1 or len(items) <= 1:
        return [fn(it) for it in items]
    if threads not in _POOLS:
        from concurrent.futures import ThreadPoolExecutor

        _POOLS[threads] = ThreadPoolExecutor(threads, thread_name_prefix="ringtheory-sph")
    return list(_POOLS[threads].map(fn, items))
