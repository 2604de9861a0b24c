"""The run engine: checkpointed SPH runs and independent tasks, on an explicit executor.

One engine serves the ledger (``ringtheory paper``), the sweeps (``ringtheory sweep``) and
the campaigns of the claims:

Design notes: ``docs/design/engine.rst``.
"""
from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import os
import pathlib
import re
import socket
import sys
import time
import traceback
import uuid
from dataclasses import dataclass, field

from ringtheory._io import WriteFailed, atomic_write_text
from ringtheory._validation import positive_scalar

__all__ = [
    "END_FILE",
    "RESUMES_FILE",
    "RUN_FILE",
    "ClusterExecutor",
    "DirectoryBusy",
    "EngineUnavailable",
    "LedgerProgress",
    "SerialExecutor",
    "Task",
    "TaskResult",
    "WorkerExecutor",
    "WriteFailed",
    "checkpointed_series",
    "digest",
    "directory_lock",
    "ended",
    "execute",
    "load_json",
    "open_executor",
    "run_time_left",
    "run_tasks",
    "save_json",
    "saved_result",
    "spent",
    "task_executor",
]

#: the one line every command prints when the optional extra is absent
MISSING_EXTRA = ('needs the optional dask extra, which is not installed: '
                 'pip install "ringtheory[distributed]"')

#: the file in a run's folder that says the run has ended for good (its stop rule fired,
#: or its dt became unstable); a run short of its last checkpoint without it was paused
END_FILE = "stopped_early"
#: the file in a run's folder that lists every session that resumed it (t, step, checkpoint)
RESUMES_FILE = "resumes.json"
#: the file in a run's folder that says what the run is for (its checkpoint times, label,
#: budget): what the progress line's estimate reads
RUN_FILE = "run.json"
#: prefix of the dask key of an SPH run (the rest is a hash of its folder)
RUN_KEY_PREFIX = "ringtheory-run-"
#: seconds between two looks at the cluster while a task runs (progress, a lost scheduler)
HEARTBEAT_S = 2.0


# --------------------------------------------------------------------------------------
# one digest, one JSON format on disk
# --------------------------------------------------------------------------------------

def canonical_json(obj):
    """The canonical JSON text of ``obj``: sorted keys, no spaces (NaN allowed; other
    values by their ``str``).  What :func:`digest` hashes."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=True, default=str)


def digest(obj):
    """sha256 (hex) of the canonical JSON of ``obj``: the engine's one integrity stamp.

    A task checkpoint stores ``digest({"func": name, "kwargs": kwargs})``, a ledger
    result ``digest({"id", "mode", "version", "claim"})``; a file whose content no longer
    matches its stamp was edited, damaged or made by other inputs, and is recomputed.

    Examples
    --------
    >>> from ringtheory.engine import digest
    >>> digest({"b": 1, "a": [1.5, None]}) == digest({"a": [1.5, None], "b": 1})
    True
    >>> len(digest("x")), digest({"a": 1}) == digest({"a": 2})
    (64, False)
    """
    return hashlib.sha256(canonical_json(obj).encode()).hexdigest()


def save_json(path, obj):
    """Write ``obj`` as compact JSON to ``path``, atomically (NumPy numbers as floats).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from ringtheory.engine import load_json, save_json
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "r.json"
    >>> load_json(save_json(path, [{"t": 0.5}]))
    [{'t': 0.5}]
    """
    # atomic: two processes writing the same file never interleave, and a reader
    # sees the old or the new file
    # compact: a run's records are rewritten at every checkpoint, and may hold positions
    return atomic_write_text(path, json.dumps(obj, separators=(",", ":"), default=float))


def load_json(path, default=None):
    """The JSON value in ``path``, or ``default`` when it is absent or unreadable.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from ringtheory.engine import load_json
    >>> load_json(pathlib.Path(tempfile.mkdtemp()) / "absent.json", default=[])
    []
    """
    try:
        return json.loads(pathlib.Path(path).read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return default


# --------------------------------------------------------------------------------------
# executors
# --------------------------------------------------------------------------------------

class EngineUnavailable(RuntimeError):
    """The distributed engine cannot be used (extra missing, scheduler unreachable or
    lost).

    Examples
    --------
    >>> from ringtheory.engine import EngineUnavailable
    >>> issubclass(EngineUnavailable, RuntimeError)
    True
    """


def run_key(folder):
    """The dask key of the SPH run in ``folder``: the same for every claim that asks."""
    name = hashlib.sha256(str(pathlib.Path(folder).resolve()).encode()).hexdigest()[:24]
    return f"{RUN_KEY_PREFIX}{name}"


class SerialExecutor:
    """Everything in this process, one thing after the other.

    ``run(folder, fn)`` integrates one SPH run (``fn()``) here; ``runs_in_flight()`` is
    the number being integrated now; ``listeners`` are called (no argument) when a run
    starts or ends (the ledger's progress line).

    Examples
    --------
    >>> from ringtheory.engine import SerialExecutor
    >>> ex = SerialExecutor()
    >>> ex.description, ex.slots, ex.run("runs/a", lambda: ex.runs_in_flight())
    ('serial', 1, 1)
    >>> ex.runs_in_flight()
    0
    """

    description = "serial"
    client = None
    slots = 1

    def __init__(self):
        self._folders = []
        self.listeners = []

    def _changed(self):
        for listener in self.listeners:
            listener()

    def run(self, folder, fn):
        self._folders.append(pathlib.Path(folder))
        self._changed()
        try:
            return fn()
        finally:
            self._folders.remove(pathlib.Path(folder))
            self._changed()

    def checkpointed(self, folder):
        """A run wrote a checkpoint (the listeners may redraw)."""
        self._changed()

    def runs_in_flight(self):
        return len(self._folders)

    def folders_in_flight(self, runs_dir=None):
        """The folders of the runs being integrated now."""
        return list(self._folders)

    def for_tasks(self):
        """The executor the runs of a task use (here: this one)."""
        return self


class WorkerExecutor:
    """The executor of the runs of a task that runs on a dask worker.

    Each run becomes a cluster task of its own, keyed by its folder (:func:`run_key`):
    claims that share a run compute it once, and the task waiting for it gives its
    worker thread to other work meanwhile (``worker_client`` secedes).  Called outside a
    worker, a run is integrated here.  Stateless, so it pickles.

    Examples
    --------
    >>> from ringtheory.engine import WorkerExecutor
    >>> WorkerExecutor().run("runs/a", lambda: 42)      # not on a worker: runs here
    42
    """

    description = "dask worker"
    client = None
    slots = 1

    def run(self, folder, fn):
        try:
            from distributed import worker_client

            ctx = worker_client()
            client = ctx.__enter__()
        except (ImportError, ValueError):
            return fn()
        try:
            return client.submit(fn, key=run_key(folder), pure=False).result()
        finally:
            ctx.__exit__(None, None, None)

    def runs_in_flight(self):
        return 0

    def for_tasks(self):
        return self


def task_executor():
    """The executor for the runs of a task: :class:`WorkerExecutor` on a dask worker,
    else a :class:`SerialExecutor`.

    Examples
    --------
    >>> from ringtheory.engine import task_executor
    >>> task_executor().description
    'serial'
    """
    try:
        from distributed import get_worker

        get_worker()
    except (ImportError, ValueError):
        return SerialExecutor()
    return WorkerExecutor()


class ClusterExecutor:
    """Work on a ``dask.distributed`` cluster, through ``client``.

    ``run(folder, fn)`` submits an SPH run as a cluster task keyed by its folder and
    waits for it; :func:`run_tasks` submits tasks; ``runs_in_flight()`` asks the
    scheduler how many run tasks are being processed; ``slots`` is the number of worker
    threads (at start).  A task's own runs use :meth:`for_tasks` (a
    :class:`WorkerExecutor`).  Made by :func:`open_executor`.

    Examples
    --------
    >>> from ringtheory.engine import ClusterExecutor
    >>> ClusterExecutor.for_tasks(None).description
    'dask worker'
    """

    def __init__(self, client, description="dask cluster", address=None):
        self.client, self.description = client, description
        self.address = address
        try:
            self.slots = max(1, sum(w.get("nthreads", 1) for w in
                                    client.scheduler_info().get("workers", {}).values()))
        except Exception:  # a scheduler that does not answer: one slot
            self.slots = 1

    def run(self, folder, fn):
        return self.client.submit(fn, key=run_key(folder), pure=False).result()

    def _run_keys(self):
        try:
            processing = self.client.processing()
        except Exception:  # the scheduler is gone: the next wait says so
            return []
        return [str(k) for keys in processing.values() for k in keys
                if str(k).startswith(RUN_KEY_PREFIX)]

    def runs_in_flight(self):
        return len(self._run_keys())

    def folders_in_flight(self, runs_dir):
        """The folders under ``runs_dir`` of the run tasks being processed now (a run
        whose folder is elsewhere counts as None)."""
        keys = self._run_keys()
        if not keys:
            return []
        runs_dir = pathlib.Path(runs_dir)
        known = ({run_key(f): f for f in runs_dir.iterdir() if f.is_dir()}
                 if runs_dir.is_dir() else {})
        return [known.get(k) for k in keys]

    def for_tasks(self):
        return WorkerExecutor()

    def lost(self):
        """True once the client has lost its scheduler."""
        return getattr(self.client, "status", "running") not in ("running", "newly-created")


def _import_distributed():
    try:
        import distributed
    except ImportError:
        raise EngineUnavailable(MISSING_EXTRA) from None
    return distributed


@contextlib.contextmanager
def _quiet_distributed():
    """The client's own logging off: a lost scheduler is one line of ours, not its
    tracebacks.  ``distributed`` sets levels on its child loggers too, so each is
    silenced; they are restored on a normal exit only (after a loss, the client's
    reconnection keeps logging from its own thread until the process ends)."""
    import logging

    names = ["distributed"] + [n for n in logging.Logger.manager.loggerDict
                               if n.startswith("distributed.")]
    loggers = [logging.getLogger(n) for n in names]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL)
    yield
    for lg, level in zip(loggers, levels):
        lg.setLevel(level)


#: Variables that dask's nanny sets in a worker's environment before it starts
#: (``distributed.nanny.pre-spawn-environ``) and that a LocalCluster of this engine's
#: does not.  ``MALLOC_TRIM_THRESHOLD_=65536`` switches off glibc's dynamic mmap threshold,
#: so every large NumPy temporary is mapped and unmapped anew, which makes the SPH step
#: several times dearer (``benchmarks/bench_worker_env.py``; figures:
#: docs/design/performance.rst).  A worker of ``--scheduler`` is started by its owner;
#: :func:`worker_environment_warning` names the variable there.
WORKER_ENVIRON_UNSET = ("MALLOC_TRIM_THRESHOLD_",)


def worker_environment_warning(environ=None):
    """A one-line warning if ``environ`` (default this process's) sets a variable of
    :data:`WORKER_ENVIRON_UNSET`, else None.

    Examples
    --------
    >>> from ringtheory.engine import worker_environment_warning
    >>> worker_environment_warning({}) is None
    True
    >>> print(worker_environment_warning({"MALLOC_TRIM_THRESHOLD_": "65536"}))  # doctest: +ELLIPSIS
    MALLOC_TRIM_THRESHOLD_=65536 in this worker's environment: ...
    """
    env = os.environ if environ is None else environ
    found = [f"{k}={env[k]}" for k in WORKER_ENVIRON_UNSET if k in env]
    if not found:
        return None
    return (f"{', '.join(found)} in this worker's environment: NumPy's large temporaries are "
            "then mapped and unmapped at every use (the SPH step costs 3.75-3.9 times the CPU); "
            "start the workers with distributed.nanny.pre-spawn-environ."
            f"{WORKER_ENVIRON_UNSET[0]} set to null in the dask config")


def _warn_worker_environment(client, stream=None):
    """Print :func:`worker_environment_warning` of each worker of ``client`` that has one
    (a diagnostic: a worker that cannot answer is passed over)."""
    try:
        found = client.run(worker_environment_warning)
    except Exception:  # noqa: BLE001 (a diagnostic never stops the ledger)
        return
    for address, message in sorted(found.items()):
        if message:
            print(f"[engine] worker {address}: {message}", file=stream or sys.stderr, flush=True)


@contextlib.contextmanager
def _sigint_ignored():
    """SIGINT ignored within (in the main thread; elsewhere nothing changes)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _end_children(timeout=3.0):
    """Terminate (then kill) the worker processes this process started that still run."""
    import multiprocessing

    children = multiprocessing.active_children()
    for child in children:
        with contextlib.suppress(Exception):
            child.terminate()
    for child in children:
        with contextlib.suppress(Exception):
            child.join(timeout)
            if child.is_alive():
                child.kill()


@contextlib.contextmanager
def open_executor(workers=None, scheduler=None):
    """Yield the executor: serial, a ``LocalCluster`` of ``workers`` processes, or a
    running scheduler at ``scheduler`` (``tcp://HOST:PORT``).

    Raises
    ------
    EngineUnavailable
        ``dask.distributed`` is not installed, or the scheduler cannot be reached.

    Examples
    --------
    >>> from ringtheory.engine import open_executor
    >>> with open_executor() as executor:       # neither workers nor scheduler
    ...     print(executor.description, executor.client)
    serial None
    """
    if workers is not None and scheduler is not None:
        raise ValueError("workers and scheduler exclude each other; give one")
    if workers is None and scheduler is None:
        yield SerialExecutor()
        return
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be a positive integer, got {workers!r}")
    distributed = _import_distributed()
    import logging

    if workers is not None:
        import dask

        # no dashboard is started, so the workers' sampling profiler (which interrupts
        # the computing thread every 10 ms to record its stack) would serve nothing; and
        # the nanny's MALLOC_TRIM_THRESHOLD_ is dropped (WORKER_ENVIRON_UNSET)
        # the worker processes are started with SIGINT ignored (they inherit it): a Ctrl-C
        # reaches this process alone, which then shuts the cluster down in order
        with dask.config.set({"distributed.worker.profile.enabled": False,
                              **{f"distributed.nanny.pre-spawn-environ.{k}": None
                                 for k in WORKER_ENVIRON_UNSET}}), _sigint_ignored():
            cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                               processes=True, dashboard_address=None,
                                               silence_logs=logging.ERROR)
        interrupted = False
        try:
            with distributed.Client(cluster) as client:
                yield ClusterExecutor(client, f"dask LocalCluster, {workers} worker processes")
        except KeyboardInterrupt:
            interrupted = True
            raise
        finally:
            if interrupted:   # Ctrl-C: shut down quietly, and no worker may outlive it
                with _quiet_distributed(), contextlib.suppress(Exception):
                    cluster.close(timeout=5)
                _end_children()
            else:
                cluster.close()
        return
    if not isinstance(scheduler, str) or "://" not in scheduler:
        raise ValueError(f"scheduler must be an address like tcp://HOST:PORT, got {scheduler!r}")
    with _quiet_distributed():
        try:
            client = distributed.Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise EngineUnavailable(f"cannot reach the dask scheduler at {scheduler} "
                                    f"({exc})") from None
        try:
            n = len(client.scheduler_info().get("workers", {}))
            _warn_worker_environment(client)
            yield ClusterExecutor(client, f"dask scheduler {scheduler} ({n} workers at start)",
                                  address=scheduler)
        finally:
            with contextlib.suppress(Exception):
                client.close(timeout=5)


# --------------------------------------------------------------------------------------
# checkpointed SPH runs
# --------------------------------------------------------------------------------------

def checkpointed_series(config, key, make_scene, times, diagnose, *, label=None, stop=None,
                        history=False, budget_s=None, dt=None):
    """Run ``make_scene()`` through ``times``, recording ``diagnose(state)`` at each.

    The run goes through ``config.executor`` (None: this process): on a cluster it is a
    task of its own, named after its folder.

    Parameters
    ----------
    config : ringtheory.claims.LedgerConfig
        Anything with ``run_dir`` (the folder of the runs), ``log(text)`` and
        ``executor``.
    key : str
        Directory name under ``config.run_dir``; must encode every parameter
        of the run (a different run needs a different key).
    make_scene : callable () -> ringtheory.sph.Scene
    times : sequence of float
        Increasing checkpoint times (code units).
    diagnose : callable (State) -> dict
        JSON-serialisable record; ``"t"``, ``"step"``, ``"wall"`` (cumulative
        wall time of the run, over resumed sessions too) and ``"cpu"`` (CPU seconds
        of the integrating process since the previous record, every thread) are added.
    label : str, optional
        Name in the progress lines.
    stop : callable (list of records) -> bool, optional
        Checked after each checkpoint; True ends the run early (the question is
        answered); a non-empty string does too and says why (kept as ``"reason"`` in
        the run's end file, :data:`END_FILE`).  An early end is remembered, so a resumed
        run returns the same, shorter list.  A run whose dt becomes unstable on the way
        (:class:`ringtheory.sph.UnstableStepError`) also ends the list early; its
        last record then says so under ``"ended"``.
    history : bool
        Call ``diagnose(state, records)`` with the records so far (those of earlier
        sessions too), so that a record can depend on what came before.
    budget_s : float, optional
        Cap on the run's integration wall time, cumulative over resumed sessions
        (the records' ``"wall"``): once a checkpoint finds it spent, the run pauses
        there and the list comes back shorter than ``times``.  Unlike ``stop``, the
        pause is not remembered: a later call with a larger (or no) budget resumes
        the run from that checkpoint.  Default: no cap.
    dt : float, optional
        Fixed time step of a run started from ``make_scene()`` (default: the
        integrator's); a resumed run keeps the dt of its snapshot.  ``key`` must name it.

    Returns
    -------
    records : list of dict
        One per checkpoint time, in order.
    seconds : float
        Wall time spent integrating in this call (0 when all was resumed).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory import sph
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.engine import checkpointed_series
    >>> config = LedgerConfig(out=tempfile.mkdtemp(), progress=False)
    >>> records, _ = checkpointed_series(config, "ring20", lambda: sph.ring(20), [0.05, 0.1],
    ...                                  lambda st: {"n": st.n})
    >>> [(r["t"], r["n"]) for r in records]
    [(0.05, 20), (0.1, 20)]
    >>> again, seconds = checkpointed_series(config, "ring20", lambda: sph.ring(20),
    ...                                      [0.05, 0.1], lambda st: {"n": st.n})
    >>> again == records, seconds                  # read from its folder
    (True, 0.0)
    """
    if budget_s is not None:
        budget_s = positive_scalar(budget_s, "budget_s")
    if dt is not None:
        dt = positive_scalar(dt, "dt")
    series = functools.partial(_series, config, key, make_scene, times, diagnose, label, stop,
                               history, budget_s, dt)
    executor = getattr(config, "executor", None)
    if executor is None:
        return series()
    return executor.run(config.run_dir / key, series)


def ended(folder):
    """True when the run in ``folder`` has ended before its last checkpoint for good (a
    resumed ledger returns its shorter list); False for a run paused by its budget.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from ringtheory.engine import ended
    >>> ended(pathlib.Path(tempfile.mkdtemp()))
    False
    """
    return (pathlib.Path(folder) / END_FILE).exists()


def spent(records, budget_s):
    """True when the run behind ``records`` has used up ``budget_s`` of integration wall
    time (cumulative over its sessions; None: no cap).

    Examples
    --------
    >>> from ringtheory.engine import spent
    >>> spent([{"wall": 5.0}], 4.0), spent([{"wall": 5.0}], None), spent([], 4.0)
    (True, False, False)
    """
    return budget_s is not None and bool(records) and records[-1].get("wall", 0.0) >= budget_s


def _note_resume(folder, state, done, total):
    """Append this session's resume point to the run's ``resumes.json``."""
    path = folder / RESUMES_FILE
    resumes = load_json(path, default=[]) or []
    resumes.append({"t": float(state.time), "step": int(state.step), "checkpoint": done,
                    "of": total, "host": socket.gethostname(), "pid": os.getpid(),
                    "date": time.strftime("%Y-%m-%d %H:%M:%S")})
    save_json(path, resumes)


def _load_records(path):
    """``(records, None)`` from a run's ``records.json`` ([] when absent), or ``([], why)``
    when the file is there but damaged (truncated, not JSON, not a list of records)."""
    if not path.exists():
        return [], None
    try:
        records = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        return [], f"the records {path} are damaged ({type(exc).__name__}: {exc})"
    if not isinstance(records, list) or not all(
            isinstance(r, dict) and isinstance(r.get("t"), (int, float)) for r in records):
        return [], f"the records {path} are damaged (not a list of records with a time 't')"
    return records, None


def _restart(config, folder, name, why):
    """Say on the console (whatever the progress setting) that a run's checkpoint is
    damaged and that the run starts again from its scene; forget its early end."""
    message = f"warning: run {name}: {why}; starting the run again from t = 0"
    warn = getattr(config, "warn", None)
    (warn or config.log)(message)
    (folder / END_FILE).unlink(missing_ok=True)


def _detail(config):
    """``config.detail`` (a line only with ``--verbose``), else ``config.log``."""
    return getattr(config, "detail", None) or config.log


def _series(config, key, make_scene, times, diagnose, label, stop, history=False,
            budget_s=None, dt=None):
    from ringtheory.sph import Scene, UnstableStepError, load_snapshot, run, save_snapshot

    folder = config.run_dir / key
    folder.mkdir(parents=True, exist_ok=True)
    rec_path, snap_path = folder / "records.json", folder / "state.npz"
    done_path = folder / END_FILE
    records, damaged = _load_records(rec_path)
    if damaged:
        _restart(config, folder, label or key, damaged)
        records = []
    if records and ended(folder):
        return records, 0.0
    times = [float(t) for t in times]
    done = len(records)
    if done and not all(abs(r["t"] - t) < 1e-12 for r, t in zip(records, times)):
        records, done = [], 0  # a different checkpoint list: start again
    state = None
    if done:
        if done == len(times):
            return records[: len(times)], 0.0
        if spent(records, budget_s):
            config.log(f"    {label or key}: paused at t = {records[-1]['t']:.4g} "
                       f"({done}/{len(times)} checkpoints): its {budget_s:.4g} s budget is "
                       "spent")
            return records, 0.0
        try:
            state = load_snapshot(snap_path) if snap_path.exists() else None
        except ValueError as exc:   # truncated or damaged: never read on into a verdict
            _restart(config, folder, label or key, f"the checkpoint is damaged: {exc}")
        if state is not None:
            config.log(f"    {label or key}: resuming at t = {state.time:.4g} "
                       f"({done}/{len(times)} checkpoints done)")
            _note_resume(folder, state, done, len(times))
        else:
            records, done = [], 0
    if state is None:
        state = make_scene()
    manifest = {"key": key, "label": label, "times": times, "budget_s": budget_s, "dt": dt}
    if load_json(folder / RUN_FILE) != manifest:
        save_json(folder / RUN_FILE, manifest)
    executor = getattr(config, "executor", None)
    checkpointed = getattr(executor, "checkpointed", None)
    t0 = time.perf_counter()
    clock = {"cpu": time.process_time()}  # in the process that integrates (a cluster worker)
    wall0 = records[-1].get("wall", 0.0) if records else 0.0

    def record(st):
        rec = dict(diagnose(st, records) if history else diagnose(st))
        rec["t"], rec["step"] = float(st.time), int(st.step)
        rec["wall"] = wall0 + time.perf_counter() - t0  # cumulative integration wall time
        now = time.process_time()
        rec["cpu"], clock["cpu"] = now - clock["cpu"], now
        records.append(rec)

    for number, t in enumerate(times[done:], done + 1):
        try:
            # a given dt starts the run; from then on the state carries it
            state = run(state, t, progress=False,
                        dt=dt if isinstance(state, Scene) else None)
        except UnstableStepError as exc:
            # the dt no longer fits the run (a particle fell far in): end the series here,
            # say so in its last record, and remember it so that a resumed ledger agrees
            if not records:
                record(exc.state)
            records[-1]["ended"] = f"run ended at t = {exc.time:.4g}: {exc}"
            save_json(rec_path, records)
            save_json(done_path, {"stopped_at": exc.time, "reason": str(exc)})
            config.log(f"    {label or key}: ended at t = {exc.time:.4g} ({exc})")
            break
        record(state)
        # the state first, then the records (each replaced whole, or not at all): a write
        # that fails between the two leaves a state one checkpoint ahead of the records,
        # from which a resume records that checkpoint again
        try:
            save_snapshot(state, snap_path)
        except OSError as exc:
            raise WriteFailed(exc.errno, f"cannot write the checkpoint {snap_path}: "
                              f"{exc.strerror or exc}") from exc
        save_json(rec_path, records)
        _detail(config)(f"    {label or key}: checkpoint {number}/{len(times)} t = {t:.4g} "
                   f"step {state.step} ({time.perf_counter() - t0:.1f} s)")
        if checkpointed is not None:
            checkpointed(folder)
        answered = None if stop is None else stop(records)
        if answered:
            # a stop rule that returns a string names why: it goes into the end file
            save_json(done_path, {"stopped_at": t, **({"reason": answered}
                                                      if isinstance(answered, str) else {})})
            _detail(config)(f"    {label or key}: stopped early at t = {t:.4g} "
                       f"({answered if isinstance(answered, str) else 'question answered'})")
            break
        if number < len(times) and spent(records, budget_s):
            config.log(f"    {label or key}: paused at t = {t:.4g}: its {budget_s:.4g} s "
                       "budget is spent (a larger budget resumes it here)")
            break
    return records, time.perf_counter() - t0


# --------------------------------------------------------------------------------------
# tasks
# --------------------------------------------------------------------------------------

_KEY_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._=+,-]{0,150}$")
_FUNC_RE = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$")


def _func_name(func):
    """``"module:qualname"`` of a module-level function (what a checkpoint records)."""
    module, qualname = getattr(func, "__module__", None), getattr(func, "__qualname__", None)
    if not module or not qualname or "<" in qualname:
        return None
    return f"{module}:{qualname}"


@dataclass(frozen=True)
class Task:
    """One independent unit of work.

    Attributes
    ----------
    key : str
        Unique within a sweep; letters, digits and ``._=+,-`` (it names the
        checkpoint file ``<key>.json``).
    func : callable
        A module-level function, importable on every worker (passed as the object, so
        the import graph sees it).  ``"package.module:function"`` is still read, for
        tasks written by hand.
    kwargs : dict
        Keyword arguments of ``func``: JSON values only (numbers, strings,
        booleans, None, lists, dicts), so the checkpoint can record them and a
        worker rebuilds everything (seeds included) from them.

    Examples
    --------
    >>> from ringtheory.engine import Task
    >>> from ringtheory.sweep import sph_run
    >>> task = Task("ring20", sph_run,
    ...             {"scene": "ring", "params": {"n": 20}, "t_end": 0.1,
    ...              "observables": [{"name": "angular_momentum_drift"}]})
    >>> task.key, task.name
    ('ring20', 'ringtheory.sweep:sph_run')
    """

    key: str
    func: object
    kwargs: dict = field(default_factory=dict)

    def __post_init__(self):
        if not isinstance(self.key, str) or not _KEY_RE.match(self.key):
            raise ValueError(f"key must be 1-151 characters of letters, digits and ._=+,- "
                             f"starting with a letter or digit, got {self.key!r}")
        if isinstance(self.func, str):
            if not _FUNC_RE.match(self.func):
                raise ValueError(f"func must be a function or 'module:function', got "
                                 f"{self.func!r}")
        elif not callable(self.func) or _func_name(self.func) is None:
            raise ValueError(f"func must be a module-level function (its checkpoint names "
                             f"it), got {self.func!r}")
        if not isinstance(self.kwargs, dict):
            raise ValueError(f"kwargs must be a dict, got {type(self.kwargs).__name__}")
        try:
            json.dumps(self.kwargs, allow_nan=True)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"kwargs must hold JSON values only ({exc})") from None

    @property
    def name(self):
        """``"module:function"`` of the task's function."""
        return self.func if isinstance(self.func, str) else _func_name(self.func)

    @property
    def digest(self):
        """:func:`digest` of the function's name and keyword arguments (what the
        checkpoint must match)."""
        return digest({"func": self.name, "kwargs": self.kwargs})

    def resolve(self):
        """The function itself."""
        if not isinstance(self.func, str):
            return self.func
        import importlib

        module, name = self.func.split(":")
        return getattr(importlib.import_module(module), name)


@dataclass(frozen=True)
class TaskResult:
    """What became of one task.

    ``ok`` False means it raised: ``error`` is ``"ExceptionType: message"`` and
    ``traceback`` the formatted traceback.  ``resumed`` True means it was read
    from its checkpoint, not computed in this call.  ``seconds`` is the task's
    own compute time (from the checkpoint when resumed), ``worker`` where it ran.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.engine import Task, run_tasks
    >>> from ringtheory.sweep import sph_run
    >>> task = Task("ring20", sph_run,
    ...             {"scene": "ring", "params": {"n": 20}, "t_end": 0.1,
    ...              "observables": [{"name": "ring_width"}]})
    >>> out = tempfile.mkdtemp()
    >>> [first] = run_tasks([task], out=out, progress=False)
    >>> first.ok, first.resumed, first.error
    (True, False, '')
    >>> [again] = run_tasks([task], out=out, progress=False)   # read from its checkpoint
    >>> again.ok, again.resumed, again.value == first.value
    (True, True, True)
    """

    key: str
    ok: bool
    value: object = None
    error: str = ""
    traceback: str = ""
    seconds: float = 0.0
    worker: str = ""
    resumed: bool = False


def _worker_name():
    try:
        from distributed import get_worker

        return str(get_worker().address)
    except (ImportError, ValueError):
        return f"{socket.gethostname()}:{os.getpid()}"


def execute(task):
    """Run one task here; never raises for an error of the task itself.

    Returns a dict with ``ok``, ``value``, ``error``, ``traceback``, ``seconds``,
    ``worker``.  A value that is not JSON-serialisable counts as a failure (the
    checkpoint could not hold it).

    Examples
    --------
    >>> from ringtheory.engine import Task, execute
    >>> raw = execute(Task("d", dict, {"a": 1}))
    >>> raw["ok"], raw["value"]
    (True, {'a': 1})
    """
    t0 = time.perf_counter()
    out = {"ok": True, "value": None, "error": "", "traceback": "", "worker": _worker_name()}
    try:
        value = task.resolve()(**task.kwargs)
        json.dumps(value, allow_nan=True)
        out["value"] = value
    except Exception as exc:  # reported with its traceback, the sweep goes on
        out.update(ok=False, error=f"{type(exc).__name__}: {exc}",
                   traceback=traceback.format_exc())
    out["seconds"] = time.perf_counter() - t0
    return out


def _checkpoint_path(out, task):
    return pathlib.Path(out) / f"{task.key}.json"


def _load_checkpoint(out, task):
    """The saved result of ``task`` or None (absent, damaged, another task, or failed)."""
    path = _checkpoint_path(out, task)
    if not path.is_file():
        return None
    saved = load_json(path)
    if (not isinstance(saved, dict) or saved.get("digest") != task.digest
            or saved.get("ok") is not True or "value" not in saved):
        return None
    return TaskResult(key=task.key, ok=True, value=saved["value"],
                      seconds=float(saved.get("seconds", 0.0) or 0.0),
                      worker=str(saved.get("worker", "")), resumed=True)


def saved_result(out, task):
    """The :class:`TaskResult` that :func:`run_tasks` would resume ``task`` from in the
    checkpoint folder ``out`` (``resumed`` True), or None: no ``<key>.json``, damaged, of
    other arguments (another digest), or a failure (run again).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.engine import Task, run_tasks, saved_result
    >>> out = tempfile.mkdtemp()
    >>> task = Task("d", dict, {"a": 1})
    >>> saved_result(out, task) is None
    True
    >>> _ = run_tasks([task], out=out, progress=False)
    >>> saved_result(out, task).value, saved_result(out, Task("d", dict, {"a": 2})) is None
    ({'a': 1}, True)
    """
    return _load_checkpoint(out, task)


def _save_checkpoint(out, task, raw):
    atomic_write_text(_checkpoint_path(out, task),
                      json.dumps({"key": task.key, "func": task.name, "kwargs": task.kwargs,
                                  "digest": task.digest, **raw}, indent=1, allow_nan=True))


class _TaskLines:
    """Progress of :func:`run_tasks`: with ``verbose`` one line per finished task, with the
    count, the time and an estimate; otherwise one status line of the same count
    (:class:`ringtheory._progress.StatusLine`), closed by :meth:`close`."""

    def __init__(self, total, enabled, stream=None, label="sweep", names=None, verbose=True):
        from ringtheory._progress import StatusLine

        self.total, self.enabled, self.label = total, enabled, label
        self.names = names or {}
        self.stream = stream
        self.verbose = verbose
        self.status = StatusLine(stream, every=verbose)
        self.done = self.computed = 0
        self.t0 = time.perf_counter()

    def log(self, text):
        if self.enabled:
            self.status.draw(text)

    def _left(self):
        elapsed = time.perf_counter() - self.t0
        if 0 < self.computed and self.done < self.total:
            return f", about {elapsed / self.done * (self.total - self.done):.0f} s left"
        return ""

    def finished(self, result):
        self.done += 1
        self.computed += not result.resumed
        elapsed = time.perf_counter() - self.t0
        if not self.verbose:
            if self.enabled:
                self.status.draw(self.line(), force=True)
            return
        what = ("resumed" if result.resumed else
                f"done in {result.seconds:.1f} s" if result.ok else f"FAILED ({result.error})")
        left = ""
        if 0 < self.done < self.total and not result.resumed:
            left = f", about {elapsed / self.done * (self.total - self.done):.0f} s left"
        self.log(f"[{self.label} {self.done}/{self.total}] "
                 f"{self.names.get(result.key, result.key)}: {what} "
                 f"({elapsed:.1f} s elapsed{left})")

    def line(self):
        return (f"[{self.label}] {self.done}/{self.total} runs done, "
                f"{time.perf_counter() - self.t0:.1f} s elapsed{self._left()}")

    def close(self):
        if self.enabled and not self.verbose:
            self.status.close(self.line())


def run_tasks(tasks, executor=None, *, out=None, progress=True, stream=None, on_result=None,
              label="sweep", heartbeat=None, names=None, verbose=True):
    """Run independent tasks on ``executor``; return their :class:`TaskResult` in
    submission order.

    Parameters
    ----------
    tasks : sequence of Task
        Keys must be distinct.
    executor : SerialExecutor or ClusterExecutor, optional
        Where they run (default: serially in this process).
    out : path, optional
        Checkpoint folder: each finished task is written to ``out/<key>.json``
        at once, and tasks with a matching checkpoint are not run again.
    progress : bool
        Progress on ``stream`` (default stderr).
    verbose : bool
        With ``progress``: a line per finished task (default); False: one status line
        (rewritten in place on a terminal, else at most one line every 30 s).
    on_result : callable (Task, TaskResult) -> None, optional
        Called in this process as each task finishes (completion order).
    heartbeat : callable () -> None, optional
        Called every :data:`HEARTBEAT_S` seconds while cluster tasks run.
    names : dict, optional
        ``{key: text}``: how the progress lines name a task (a sweep gives its
        parameters); default its key.

    Raises
    ------
    EngineUnavailable
        The cluster's scheduler was lost: the tasks finished before it stay in ``out``
        (and with ``on_result``), the others are computed by the next call.

    Examples
    --------
    >>> import os, tempfile
    >>> from ringtheory.engine import Task, run_tasks
    >>> from ringtheory.sweep import sph_run
    >>> tasks = [Task("ring20", sph_run,
    ...               {"scene": "ring", "params": {"n": 20}, "t_end": 0.1,
    ...                "observables": [{"name": "angular_momentum_drift"}]}),
    ...          Task("broken", sph_run,
    ...               {"scene": "ring", "params": {"n": -1}, "t_end": 0.1, "observables": []})]
    >>> out = tempfile.mkdtemp()
    >>> results = run_tasks(tasks, out=out, progress=False)
    >>> [(r.key, r.ok) for r in results]              # a failed task does not stop the rest
    [('ring20', True), ('broken', False)]
    >>> sorted(os.listdir(out))          # one record each; the failed one is run again next time
    ['broken.json', 'ring20.json']
    """
    tasks = list(tasks)
    for i, t in enumerate(tasks):
        if not isinstance(t, Task):
            raise ValueError(f"tasks[{i}] must be a ringtheory.engine.Task, got "
                             f"{type(t).__name__}")
    keys = [t.key for t in tasks]
    if len(set(keys)) != len(keys):
        dup = sorted({k for k in keys if keys.count(k) > 1})
        raise ValueError(f"tasks must have distinct keys, repeated: {dup}")
    if out is not None:
        out = pathlib.Path(out)
        if out.exists() and not out.is_dir():
            raise ValueError(f"out must be a directory, {str(out)!r} is a file")
        out.mkdir(parents=True, exist_ok=True)
    bar = _TaskLines(len(tasks), progress, stream, label, names, verbose)
    results = [None] * len(tasks)

    def finish(i, raw, saved=None):
        res = saved
        if res is None:
            if out is not None:
                _save_checkpoint(out, tasks[i], raw)
            res = TaskResult(key=tasks[i].key, **raw)
        results[i] = res
        bar.finished(res)
        if on_result is not None:
            on_result(tasks[i], res)

    pending = []
    for i, t in enumerate(tasks):
        saved = _load_checkpoint(out, t) if out is not None else None
        if saved is not None:
            finish(i, None, saved)
        else:
            pending.append(i)
    if bar.enabled and not verbose:
        bar.status.draw(bar.line())
    client = getattr(executor, "client", None)
    if client is None:
        for i in pending:
            finish(i, execute(tasks[i]))
    else:
        beat = heartbeat
        if bar.enabled and not verbose:
            def beat():
                bar.status.draw(bar.line())
                if heartbeat is not None:
                    heartbeat()
        _run_on_cluster(executor, tasks, pending, finish, beat)
    bar.close()
    return results


def _run_on_cluster(executor, tasks, pending, finish, heartbeat):
    distributed = _import_distributed()
    client = executor.client
    where = executor.address or "the cluster"
    run_id = uuid.uuid4().hex[:8]
    futures = {client.submit(execute, tasks[i], key=f"ringtheory-{tasks[i].key}-{run_id}",
                             pure=False): i for i in pending}
    left = set(futures)
    try:
        with _quiet_distributed():
            while left:
                try:
                    done, left = distributed.wait(left, timeout=HEARTBEAT_S,
                                                  return_when="FIRST_COMPLETED")
                except TimeoutError:
                    done = set()
                except Exception:  # futures cancelled (the scheduler went away, or a user)
                    done = {f for f in left if f.done()}
                    left = left - done
                if executor.lost():
                    raise EngineUnavailable(
                        f"lost the dask scheduler at {where} with {len(left)} of "
                        f"{len(futures)} tasks unfinished; what finished is on disk, and the "
                        "same command resumes it") from None
                for fut in done:
                    i = futures[fut]
                    try:
                        raw = fut.result()
                    except Exception as exc:  # the engine lost the task (worker died, ...)
                        if executor.lost():
                            raise EngineUnavailable(
                                f"lost the dask scheduler at {where}; what finished is on "
                                "disk, and the same command resumes it") from None
                        raw = {"ok": False, "value": None,
                               "error": f"{type(exc).__name__}: {exc}",
                               "traceback": "".join(traceback.format_exception(exc)),
                               "seconds": 0.0, "worker": ""}
                    finish(i, raw)
                if heartbeat is not None:
                    heartbeat()
    finally:
        for fut in futures:
            with contextlib.suppress(Exception):
                fut.release()


# --------------------------------------------------------------------------------------
# the progress line of a ledger
# --------------------------------------------------------------------------------------

def run_time_left(folder):
    """Measured seconds the run in ``folder`` still needs to its last checkpoint, or None.

    Its own rate so far: the integration wall time of its records (over every session)
    per unit of simulated time, times the simulated time left to the last of the
    checkpoint times its ``run.json`` lists (capped by its budget).  None before its
    first checkpoint.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from ringtheory.engine import run_time_left, save_json
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = save_json(folder / "run.json", {"times": [1.0, 2.0, 4.0], "budget_s": None})
    >>> _ = save_json(folder / "records.json", [{"t": 1.0, "wall": 3.0}])
    >>> run_time_left(folder)            # 3 s per unit of time, 3 units left
    9.0
    """
    folder = pathlib.Path(folder)
    records = load_json(folder / "records.json", default=None)
    manifest = load_json(folder / RUN_FILE, default=None)
    if not records or not isinstance(manifest, dict) or not manifest.get("times"):
        return None
    last = records[-1]
    t, wall = float(last.get("t", 0.0)), float(last.get("wall", 0.0))
    t_end = float(manifest["times"][-1])
    if t <= 0.0:   # (a scene starts at t = 0)
        return None
    left = wall / t * max(0.0, t_end - t)
    budget = manifest.get("budget_s")
    if budget is not None:
        left = min(left, max(0.0, float(budget) - wall))
    return left


class LedgerProgress:
    """One progress line for a whole ledger, on stderr.

    ``[ledger] D/N claims done, R runs in flight, E s elapsed, eta T s``: D claims
    finished (resumed ones included) of N, R SPH runs being integrated now (asked of
    the executor), E the wall time since the ledger started, and the estimate

    .. math:: T = \\left(\\max\\left(\\sum_{\\rm runs\\ in\\ flight} t_{\\rm left},
              \\sum_{\\rm claims\\ running} (\\bar c - a)_+\\right) + W \\bar c\\right) / s

    from the measured costs so far: :func:`run_time_left` of each run in flight (its own
    wall time per unit of simulated time), :math:`\\bar c` the mean measured wall time of
    the claims computed so far (their SPH runs included), a the age of a claim being
    computed, W the claims still waiting (neither done nor being computed), s the
    executor's slots (worker threads).  ``eta ?`` while nothing measured can tell (no
    claim measured yet, or a claim older than the mean whose runs have no checkpoint
    yet), ``eta 0 s`` at the end.  A line is
    drawn when a claim ends, when a run starts or ends (serial), and otherwise (a
    checkpoint in this process, a heartbeat of the cluster) when the counts changed or
    :data:`PERIOD_S` seconds have passed.

    Examples
    --------
    >>> import io
    >>> from ringtheory.engine import LedgerProgress, SerialExecutor
    >>> stream = io.StringIO()
    >>> bar = LedgerProgress(3, SerialExecutor(), stream=stream)
    >>> bar.finished(None)                 # resumed: no cost measured
    >>> bar.finished(2.0)                  # computed in 2 s: one claim left, 2 s each
    >>> print(stream.getvalue().splitlines()[-1])      # doctest: +ELLIPSIS
    [ledger] 2/3 claims done, 0 runs in flight, ... s elapsed, eta 2 s
    """

    PATTERN = re.compile(r"\[(?P<label>[\w-]+)\] (?P<done>\d+)/(?P<total>\d+) claims done, "
                         r"(?P<runs>\d+) runs? in flight, (?P<elapsed>[\d.]+) s elapsed, "
                         r"eta (?P<eta>\?|\d+ s)")
    #: at most this many seconds between two lines while work goes on
    PERIOD_S = 10.0

    def __init__(self, total, executor=None, *, runs_dir=None, enabled=True, stream=None,
                 label="ledger", verbose=True, tty=None):
        from ringtheory._progress import StatusLine

        self.total, self.executor, self.enabled = total, executor, enabled
        self.verbose = verbose
        self._status = StatusLine(stream, every=verbose, tty=tty)
        self.runs_dir = None if runs_dir is None else pathlib.Path(runs_dir)
        self.stream, self.label = stream, label
        self.done = 0
        self.running = 0   # claims being computed now (serial: 0 or 1)
        self._since = []   # when each of them started
        self.costs = []
        self.t0 = time.perf_counter()
        self._last = None
        self._last_time = -float("inf")

    @property
    def slots(self):
        return max(1, int(getattr(self.executor, "slots", 1) or 1))

    def started(self):
        """A claim is being computed from now on."""
        self.running += 1
        self._since.append(time.perf_counter())

    def finished(self, seconds):
        """A claim finished: ``seconds`` its measured cost, None when it was resumed."""
        self.done += 1
        self.running = max(0, self.running - 1)
        if self._since:
            self._since.pop(0)
        if seconds is not None:
            self.costs.append(float(seconds))
        self.show(force=True)

    def _in_flight(self):
        ex = self.executor
        if ex is None:
            return []
        folders = getattr(ex, "folders_in_flight", None)
        if folders is not None and self.runs_dir is not None:
            return folders(self.runs_dir)
        return [None] * ex.runs_in_flight()

    def eta(self, in_flight=None):
        """Seconds left (see the class), or None when it cannot be told yet."""
        if self.done >= self.total:
            return 0.0
        in_flight = self._in_flight() if in_flight is None else in_flight
        known = [x for x in (run_time_left(f) for f in in_flight if f is not None)
                 if x is not None]
        waiting = max(0, self.total - self.done - self.running)
        if not self.costs and (waiting or (self.running and not known)):
            return None
        mean = sum(self.costs) / len(self.costs) if self.costs else 0.0
        # a claim being computed: the mean cost less the time it has run already, or what
        # its runs say, if more
        now = time.perf_counter()
        ages = [now - t for t in self._since] + [0.0] * (self.running - len(self._since))
        if not known and any(age >= mean for age in ages):
            return None   # a claim past the mean cost, and no run of it measured yet
        running = sum(max(0.0, mean - age) for age in ages)
        return (max(sum(known), running) + waiting * mean) / self.slots

    def line(self):
        in_flight = self._in_flight()
        runs = len(in_flight)
        eta = self.eta(in_flight)
        return (f"[{self.label}] {self.done}/{self.total} claims done, {runs} "
                f"run{'' if runs == 1 else 's'} in flight, "
                f"{time.perf_counter() - self.t0:.1f} s elapsed, "
                f"eta {'?' if eta is None else f'{eta:.0f} s'}")

    def show(self, force=False):
        """Draw the line.  ``verbose``: a line always when ``force``, else when the counts
        changed or :data:`PERIOD_S` passed since the last line.  Otherwise one line that
        rewrites itself on a terminal, or a line at most every
        :data:`ringtheory._progress.PIPE_PERIOD_S` seconds elsewhere."""
        if not self.enabled:
            return
        text = self.line()
        if not self.verbose:
            self._status.draw(text, force=force)
            return
        m = self.PATTERN.match(text)
        state = (m["done"], m["runs"])
        now = time.perf_counter()
        if not force and state == self._last and now - self._last_time < self.PERIOD_S:
            return
        self._last, self._last_time = state, now
        self._status.draw(text)

    def close(self):
        """The last line (always drawn, unless it was the last one printed)."""
        if self.enabled and not self.verbose:
            self._status.close(self.line())


# --------------------------------------------------------------------------------------
# one process per report directory
# --------------------------------------------------------------------------------------

class DirectoryBusy(RuntimeError):
    """Another process holds the directory's lock.

    Examples
    --------
    >>> from ringtheory.engine import DirectoryBusy
    >>> issubclass(DirectoryBusy, RuntimeError)
    True
    """


@contextlib.contextmanager
def directory_lock(out, name, error=DirectoryBusy):
    """Hold ``out/name`` locked (``fcntl.flock``) for the length of the block.

    The kernel releases the lock when the process ends in any way (a kill included),
    so a dead process never leaves it stuck; the file itself stays and is reused.  It
    records the holder's pid, host and start time for the message of the process
    that is refused.

    Raises
    ------
    DirectoryBusy (or ``error``)
        When another process holds it.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.engine import directory_lock
    >>> out = tempfile.mkdtemp()
    >>> with directory_lock(out, ".lock") as path:
    ...     print(path.name, "process" in path.read_text())
    .lock True
    """
    import fcntl

    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / name
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 200, 0).decode(errors="replace").strip() or "another process"
            raise error(f"{str(out)!r} is in use by {holder}: wait for it to finish, or "
                        f"give another --out") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, (f"process {os.getpid()} on {socket.gethostname()} since "
                       f"{time.strftime('%Y-%m-%d %H:%M:%S')}\n").encode(), 0)
        yield path
    finally:
        os.close(fd)  # releases the lock
