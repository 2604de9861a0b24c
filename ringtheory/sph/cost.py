"""What a run will take, estimated from its scene's parameters before anything is built.

Particles sit on rings (radius r_k, N_k particles each, equally spaced); a particle of
ring k sees the particles of ring l whose chord is below the pair list's reach
``(support + skin) h``, so the pair count is a sum over ring pairs, O(rings^2), with no
array of the run's size.  Memory is pairs x :data:`BYTES_PER_PAIR` + particles x
:data:`BYTES_PER_PARTICLE`, time is pair-steps x :data:`SECONDS_PER_PAIR_STEP`; the
constants are measured by ``benchmarks/bench_cost_model.py`` (its output file says
with what).  :func:`available_memory` is what the machine has free.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["ADAPTIVE_PAIR_FACTOR", "BYTES_PER_PAIR", "BYTES_PER_PARTICLE", "SECONDS_PER_PAIR_STEP", "RunCost",
           "available_memory", "ring_pairs", "run_cost"]

#: peak bytes per candidate pair of a run (pair indices, the per-pair arrays of the force
#: and, adaptive h, of the h solve); benchmarks/bench_cost_model.py (its output,
#: bench_cost_model.txt) fitted 178 (fixed h, ring and 7-ring annulus of 20,000) and
#: 221 (adaptive) with tracemalloc: the larger, rounded up
BYTES_PER_PAIR = 230.0
#: peak bytes per particle beside the pairs (positions, velocities, masses, h_i, the
#: integrator's copies); the same fit: 249, rounded up
BYTES_PER_PARTICLE = 300.0
#: CPU seconds per pair and step, by smoothing mode; the same benchmark over 20 steps on a
#: loaded 2-core machine: 0.066 us (annulus) to 0.127 us (ring) fixed h, 0.227 us adaptive
SECONDS_PER_PAIR_STEP = {"fixed": 0.1e-6, "adaptive": 0.23e-6}
#: the running pair list of adaptive h against the t = 0 estimate of :func:`ring_pairs`
#: (h_i grows at the edges; the list covers the largest): the same benchmark measured
#: 7.83e6 against 5.44e6 on the 7-ring annulus, 1.44, rounded up (fixed h: 0.71, the
#: estimate then errs on the large side)
ADAPTIVE_PAIR_FACTOR = 1.5


@dataclass(frozen=True)
class RunCost:
    """The estimate: ``particles``, ``pairs``, ``steps``, ``memory`` (bytes) and
    ``seconds`` (CPU)."""

    particles: int
    pairs: float
    steps: float
    memory: float
    seconds: float

    def describe(self):
        """One line: the figures and the constants behind them."""
        return (f"{self.particles:,} particles, ~{self.pairs:.3g} pairs: ~{_bytes(self.memory)}"
                f" of memory, ~{_duration(self.seconds)} of CPU for >= {self.steps:.3g} steps "
                "(ringtheory.sph.cost, constants from benchmarks/bench_cost_model.py)")


def _bytes(b):
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if b >= size:
            return f"{b / size:.3g} {unit}"
    return f"{b / 1e3:.3g} kB"


def _duration(s):
    for unit, size in (("days", 86400.0), ("hours", 3600.0), ("minutes", 60.0)):
        if s >= size:
            return f"{s / size:.3g} {unit}"
    return f"{s:.2g} s"


def ring_pairs(radii, counts, reach):
    """Pairs (i < j) closer than ``reach`` among particles equally spaced on rings.

    Examples
    --------
    >>> from ringtheory.sph.cost import ring_pairs
    >>> ring_pairs([1.0], [1000], 0.0201)       # spacing 2 pi / 1000: 3 each side
    3000.0
    """
    total = 0.0
    for rk, nk in zip(radii, counts):
        for rl, nl in zip(radii, counts):
            c = (rk * rk + rl * rl - reach * reach) / (2.0 * rk * rl)
            if c >= 1.0:
                continue                    # no chord of ring l within reach
            phi = math.pi if c <= -1.0 else math.acos(c)
            seen = math.floor(nl * phi / math.pi) if nl > 1 else 0
            if rk == rl:                    # the same ring: whole spacings each side
                seen = 2 * math.floor(phi / (2.0 * math.pi / nl) + 1e-9)
            total += nk * min(seen, nl - (rk == rl))
    return total / 2.0


def run_cost(radii, counts, h, support, skin, steps, smoothing="fixed"):
    """:class:`RunCost` of ``steps`` steps of particles on rings (:func:`ring_pairs` at
    reach ``(support + skin) h``).

    Examples
    --------
    >>> from ringtheory.sph.cost import run_cost
    >>> cost = run_cost([0.9], [10**8], 2e-8 * 3.14159 * 0.9, 4.0, 0.5, 200)
    >>> cost.memory > 1e11            # 10^8 particles on a ring: far beyond a laptop
    True
    """
    particles = int(sum(counts))
    pairs = ring_pairs(radii, counts, (support + skin) * h)
    if smoothing == "adaptive":
        pairs *= ADAPTIVE_PAIR_FACTOR
    memory = pairs * BYTES_PER_PAIR + particles * BYTES_PER_PARTICLE
    seconds = pairs * steps * SECONDS_PER_PAIR_STEP.get(smoothing, max(
        SECONDS_PER_PAIR_STEP.values()))
    return RunCost(particles, pairs, float(steps), memory, seconds)


def available_memory():
    """Bytes of memory free for a new run: ``MemAvailable`` of /proc/meminfo, else the
    machine's physical memory (``os.sysconf``), else None.

    Examples
    --------
    >>> from ringtheory.sph.cost import available_memory
    >>> m = available_memory()
    >>> m is None or m > 0
    True
    """
    import os

    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def check_fits(memory, estimate, seconds, *, prog, what="the run", force=False, verbose=False,
               quiet=False, free=None):
    """Print ``estimate`` for work over a minute (any with ``verbose``) and refuse work whose
    ``memory`` (bytes) exceeds the memory free (:func:`available_memory`, or ``free``)
    with a ValueError, unless ``force`` (then a warning).  The one guard of ``simulate``
    and ``sweep``.

    Examples
    --------
    >>> from ringtheory.sph.cost import check_fits
    >>> try:
    ...     check_fits(1e15, "1 PB", 10.0, prog="demo", free=1e9)
    ... except ValueError as e:
    ...     print(e)
    refused: the run would need ~1e+03 TB of memory, more than the 1 GB free; --force runs it anyway
    """
    import sys

    free = available_memory() if free is None else free
    too_big = free is not None and memory > free
    if too_big or verbose or (seconds > 60 and not quiet):
        print(f"{prog}: estimate: {estimate}", file=sys.stderr)
    if too_big:
        message = (f"{what} would need ~{_bytes(memory)} of memory, more than the "
                   f"{_bytes(free)} free")
        if not force:
            raise ValueError(f"refused: {message}; --force runs it anyway")
        print(f"{prog}: warning: {message}; running it (--force)", file=sys.stderr)
