"""The claims ledger serially and on a local dask cluster, in one run.

Times ``ringtheory paper`` (each engine in a fresh report directory, as a
subprocess, so both pay the same imports) serially and with ``--workers W``,
checks that both ledgers agree in every field except timings, and reports:

* the speed-up ``T_serial / T_workers``;
* the engine's overhead per task, measured apart: ``N`` no-op tasks through
  ``run_sweep`` on the same kind of cluster (submit, schedule, return,
  checkpoint), per task;
* what more workers would give, from the per-claim costs of the serial run:
  the wall time of W workers is at least ``max(longest claim, total / W)``;
  the longest-first greedy schedule is printed beside that bound.

Sizes: the default is the quick ledger (every claim, reduced SPH resolution);
``--full`` the paper-resolution ledger (about 17 minutes serially on an idle
core); ``--quick`` a few cheap claims in the framework-test configuration
(what the test suite runs, seconds).  On a shared machine the numbers move with
the load: compare the two engines of one run, not runs of different days.

    python benchmarks/bench_sweep.py [--quick | --full] [--workers 2]
"""
from __future__ import annotations

import argparse
import heapq
import json
import logging
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
QUICK_IDS = ("period_5.4", "fig1", "nu_alpha_h_c_over_8", "double_ring_2h")
_TIMING = re.compile(r"\d+(\.\d+)? s\b")


def _ledger(out, extra, ids):
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               MPLBACKEND="Agg")
    cmd = [sys.executable, "-m", "ringtheory", "paper", "--out", str(out), "--quiet", *extra]
    for cid in ids:
        cmd += ["--only", cid]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{proc.stderr}")
    seconds = {}
    for f in sorted((out / "results").glob("*.json")):
        seconds[f.stem] = json.loads(f.read_text())["seconds"]
    entries = json.loads((out / "ledger.json").read_text())["claims"]  # meta: engine, date
    return wall, seconds, entries


def _masked(entries):
    # the text fields with their timings masked; ``data`` is left out: it is not text (the
    # regex cannot read it) and its run costs (wall_s, cpu_s) differ between engines
    return [{k: _TIMING.sub("<t> s", v) for k, v in e.items() if k != "data"} for e in entries]


def _greedy(costs, workers):
    """Longest-first list schedule: the makespan on ``workers`` identical workers."""
    loads = [0.0] * workers
    heapq.heapify(loads)
    for c in sorted(costs, reverse=True):
        heapq.heappush(loads, heapq.heappop(loads) + c)
    return max(loads)


def _noop_overhead(workers, n):
    """Seconds per no-op task through run_sweep on a LocalCluster (checkpointed)."""
    import dask
    from distributed import Client, LocalCluster

    from ringtheory.sweep import Task, run_sweep

    tasks = [Task(key=f"noop{i:04d}", func="builtins:dict", kwargs={"i": i}) for i in range(n)]
    dask.config.set({"distributed.worker.profile.enabled": False})
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client, tempfile.TemporaryDirectory() as tmp:
        run_sweep(tasks[:2], client=client, progress=False)  # warm the workers
        t0 = time.perf_counter()
        res = run_sweep(tasks, client=client, out=tmp, progress=False)
        per = (time.perf_counter() - t0) / n
    assert all(r.ok for r in res)
    return per


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    size = p.add_mutually_exclusive_group()
    size.add_argument("--quick", action="store_true", help="a few tiny claims (seconds)")
    size.add_argument("--full", action="store_true", help="the paper-resolution ledger")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--noop-tasks", type=int, default=200)
    args = p.parse_args(argv)
    extra = ["--tiny"] if args.quick else (["--full"] if args.full else [])
    ids = QUICK_IDS if args.quick else ()
    label = "tiny subset " + ", ".join(ids) if args.quick else ("full" if args.full else "quick")
    print(f"ledger: {label}; {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f} at start (a shared machine: numbers move with the load)")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        ts, cost, serial = _ledger(tmp / "serial", extra, ids)
        print(f"serial:            {ts:8.1f} s wall")
        tp, _, parallel = _ledger(tmp / "dask", extra + ["--workers", str(args.workers)], ids)
        print(f"--workers {args.workers}:       {tp:8.1f} s wall")
    same = _masked(serial) == _masked(parallel)
    print(f"ledgers identical except timings: {same}")
    print(f"speed-up serial / --workers {args.workers}: {ts / tp:.2f}")
    per = _noop_overhead(args.workers, args.noop_tasks)
    print(f"engine overhead: {per * 1e3:.1f} ms per task ({args.noop_tasks} no-op tasks on "
          f"{args.workers} workers, checkpoint written)")
    total, longest = sum(cost.values()), max(cost.values())
    top = sorted(cost.items(), key=lambda kv: -kv[1])[:3]
    print(f"serial per-claim costs: total {total:.1f} s over {len(cost)} claims, longest "
          + ", ".join(f"{k} {v:.1f} s" for k, v in top))
    print("workers  bound max(longest, total/W)  greedy schedule  predicted speed-up")
    for w in (1, 2, 4, 8, 16):
        bound = max(longest, total / w)
        print(f"{w:7d}  {bound:27.1f}  {_greedy(cost.values(), w):15.1f}  {total / bound:17.2f}")
    print(f"beyond {total / longest:.1f} workers nothing is gained: the longest claim "
          f"({top[0][0]}) bounds the wall time")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
