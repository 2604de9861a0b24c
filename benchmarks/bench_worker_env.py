"""Benchmark: one SPH job in this process, in a worker of the engine's LocalCluster and in
a worker of dask's default LocalCluster.

dask's nanny sets ``MALLOC_TRIM_THRESHOLD_=65536`` in each worker's environment
(``distributed.nanny.pre-spawn-environ``), which also switches glibc's dynamic mmap
threshold off: every NumPy temporary above 128 kB is then mapped, page-faulted and
unmapped at each use.  ``ringtheory.engine.open_executor`` drops the variable
(``WORKER_ENVIRON_UNSET``).  This script times the same job -- the annulus's first
``--steps`` steps at ``--n-rings`` rings (the paper's density), fixed or adaptive h --
in the three places, one after the other, and reports the CPU and wall time per step
of each and their ratios to this process's.  Only the ratios in one run mean anything.

Run:  python benchmarks/bench_worker_env.py [--n-rings 21] [--smoothing fixed|adaptive] [--steps 24]
(about a minute at 21 rings; needs ``pip install "ringtheory[distributed]"``).
"""
from __future__ import annotations

import argparse
import logging
import time


def job(n_rings, smoothing, steps):
    """CPU and wall seconds per step of ``steps`` steps of the annulus, and the
    worker's MALLOC_TRIM_THRESHOLD_ (None if unset)."""
    import os

    from ringtheory import sph
    from ringtheory.experiments.annulus import make_scene

    state = sph.run(make_scene(n_rings, smoothing=smoothing), 0.0, progress=False)
    t_end = steps * state.dt
    c0, w0 = time.process_time(), time.perf_counter()
    state = sph.run(state, t_end, progress=False)
    return ((time.process_time() - c0) / state.step, (time.perf_counter() - w0) / state.step,
            os.environ.get("MALLOC_TRIM_THRESHOLD_"))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n-rings", type=int, default=21)
    p.add_argument("--smoothing", choices=("fixed", "adaptive"), default="fixed")
    p.add_argument("--steps", type=int, default=24)
    args = p.parse_args(argv)
    import distributed

    from ringtheory.engine import open_executor

    rows = {"this process": job(args.n_rings, args.smoothing, args.steps)}
    with open_executor(workers=1) as ex:
        rows["engine LocalCluster worker"] = ex.client.submit(
            job, args.n_rings, args.smoothing, args.steps, pure=False).result()
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=logging.ERROR) as cl, \
            distributed.Client(cl) as client:
        rows["dask default LocalCluster worker"] = client.submit(
            job, args.n_rings, args.smoothing, args.steps, pure=False).result()
    base_cpu, base_wall, _ = rows["this process"]
    print(f"annulus {args.n_rings} rings, {args.smoothing} h, {args.steps} steps, each place "
          f"in turn")
    for name, (cpu, wall, trim) in rows.items():
        print(f"{name:34s} {1e3 * cpu:7.1f} CPU ms/step ({cpu / base_cpu:4.2f} x), "
              f"{1e3 * wall:7.1f} wall ms/step ({wall / base_wall:4.2f} x); "
              f"MALLOC_TRIM_THRESHOLD_={trim}")


if __name__ == "__main__":
    main()
