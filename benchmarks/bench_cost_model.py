"""The constants of ringtheory.sph.cost: bytes per pair and per particle, CPU per pair-step.

Runs a ring of 20,000 particles (4 pairs each) and a 7-ring annulus of 20,000 (fixed and
adaptive h) for ``--steps`` steps after the start-up, under tracemalloc; prints, and
writes to ``benchmarks/bench_cost_model.txt``, the peak traced bytes, the pairs, the
fitted bytes per pair and per particle (peak = a pairs + b particles, from the ring and
the fixed-h annulus; the adaptive annulus's per pair beside it) and the CPU seconds per
pair-step, with the estimate of :func:`ringtheory.sph.cost.ring_pairs` beside the real
pair count.  On a shared machine the times move with the load.

    python benchmarks/bench_cost_model.py [--steps 20] [--out benchmarks/bench_cost_model.txt]
"""
from __future__ import annotations

import argparse
import pathlib
import platform
import time
import tracemalloc

import numpy as np


def measure(make, steps):
    from ringtheory import sph

    tracemalloc.start()
    scene = make()
    state = sph.run(scene, 1e-9, progress=False)
    t0, s0 = time.process_time(), state.step
    state = sph.run(state, state.time + steps * state.dt, progress=False)
    cpu = time.process_time() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return scene, len(state.pairs.i), peak, cpu / max(1, state.step - s0)


def main(argv=None):
    from ringtheory import sph
    from ringtheory.sph.cost import ring_pairs
    from ringtheory.sph.state import DEFAULT_SKIN

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--out", default=str(pathlib.Path(__file__).with_name(
        "bench_cost_model.txt")))
    args = parser.parse_args(argv)
    cases = {"ring": lambda: sph.ring(20000), "annulus": lambda: sph.annulus(7, 20000),
             "annulus adaptive": lambda: sph.annulus(7, 20000, smoothing="adaptive")}
    lines = [f"# bench_cost_model.py --steps {args.steps}; python {platform.python_version()}, "
             f"numpy {np.__version__}; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}"]
    got = {}
    for name, make in cases.items():
        scene, pairs, peak, cpu_step = measure(make, args.steps)
        guess = ring_pairs(scene.ring_radii, np.bincount(scene.ring_index),
                           (scene.support + DEFAULT_SKIN) * scene.h)
        got[name] = (scene.n, pairs, peak)
        lines.append(f"{name}: {scene.n} particles, {pairs} pairs (estimate {guess:.0f}), "
                     f"peak {peak / 1e6:.1f} MB = {peak / pairs:.0f} B/pair, "
                     f"{cpu_step / pairs * 1e6:.3f} us CPU per pair-step")
    (n1, p1, m1), (n2, p2, m2) = got["ring"], got["annulus"]
    a, b = np.linalg.solve([[p1, n1], [p2, n2]], [m1, m2])
    lines.append(f"fit peak = a pairs + b particles (ring, annulus): a = {a:.0f} B/pair, "
                 f"b = {b:.0f} B/particle; adaptive annulus "
                 f"{(got['annulus adaptive'][2] - b * n2) / got['annulus adaptive'][1]:.0f} B/pair")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    pathlib.Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
