"""Sweeps of independent tasks: in-process, or on a ``dask.distributed`` cluster.

A :class:`Task` is a small frozen record -- a key, the name of an importable
function ``"module:function"`` and its keyword arguments (JSON values) -- so it
pickles in a few hundred bytes and means the same thing on any worker.  Seeds
belong in the keyword arguments: a task gives the same numbers wherever it runs.
A task returns a small JSON value (observables, paths of the snapshots it
saved), never a whole SPH state: big arrays stay where they were computed.

:func:`run_sweep` runs a list of tasks

* serially in this process (``client=None``), or
* on a ``dask.distributed.Client`` (``pip install "ringtheory[distributed]"``),

returns one :class:`TaskResult` per task in submission order, and writes each
finished task to ``out/<key>.json`` the moment it completes (written to a
temporary file and renamed), so a killed sweep, run again with the same
``out``, computes only the tasks that have no checkpoint.  A checkpoint is
reused only for the same function and keyword arguments (a digest of both is
stored with it).  A task that raises is reported with its traceback in its
result; the others go on, and a failed task is retried by the next run.

``ringtheory sweep SPEC --out DIR`` (:func:`main`) runs a grid of SPH scenes
described in a JSON (or, on Python >= 3.11, TOML) file; see :func:`load_spec`.
"""
from __future__ import annotations

import argparse
import contextlib
import hashlib
import importlib
import itertools
import json
import math
import os
import pathlib
import re
import socket
import sys
import time
import traceback
import uuid
from dataclasses import dataclass, field

from ringtheory._io import atomic_write_text

__all__ = [
    "Task",
    "TaskResult",
    "EngineUnavailable",
    "EXPERIMENTS",
    "OBSERVABLES",
    "SpecError",
    "engine",
    "load_spec",
    "main",
    "run_sweep",
    "sph_run",
    "sweep_tasks",
]

_KEY_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._=+,-]{0,150}$")
_FUNC_RE = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$")

#: the one line every command prints when the optional extra is absent
MISSING_EXTRA = ('needs the optional dask extra, which is not installed: '
                 'pip install "ringtheory[distributed]"')


class EngineUnavailable(RuntimeError):
    """The distributed engine cannot be used (extra missing, scheduler unreachable).

    Examples
    --------
    >>> from ringtheory.sweep import EngineUnavailable
    >>> issubclass(EngineUnavailable, RuntimeError)
    True
    """


def _canonical(obj):
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=True)


@dataclass(frozen=True)
class Task:
    """One independent unit of work.

    Attributes
    ----------
    key : str
        Unique within a sweep; letters, digits and ``._=+,-`` (it names the
        checkpoint file ``<key>.json``).
    func : str
        ``"package.module:function"``, importable on every worker.
    kwargs : dict
        Keyword arguments of ``func``: JSON values only (numbers, strings,
        booleans, None, lists, dicts), so the checkpoint can record them and a
        worker rebuilds everything (seeds included) from them.

    Examples
    --------
    >>> from ringtheory.sweep import Task
    >>> task = Task("ring20", "ringtheory.sweep:sph_run",
    ...             {"scene": "ring", "params": {"n": 20}, "t_end": 0.1,
    ...              "observables": [{"name": "angular_momentum_drift"}]})
    >>> task.key, task.func
    ('ring20', 'ringtheory.sweep:sph_run')
    """

    key: str
    func: str
    kwargs: dict = field(default_factory=dict)

    def __post_init__(self):
        if not isinstance(self.key, str) or not _KEY_RE.match(self.key):
            raise ValueError(f"key must be 1-151 characters of letters, digits and ._=+,- "
                             f"starting with a letter or digit, got {self.key!r}")
        if not isinstance(self.func, str) or not _FUNC_RE.match(self.func):
            raise ValueError(f"func must be 'module:function', got {self.func!r}")
        if not isinstance(self.kwargs, dict):
            raise ValueError(f"kwargs must be a dict, got {type(self.kwargs).__name__}")
        try:
            _canonical(self.kwargs)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"kwargs must hold JSON values only ({exc})") from None

    @property
    def digest(self):
        """sha256 of the function name and keyword arguments (what the checkpoint must match)."""
        return hashlib.sha256(_canonical({"func": self.func, "kwargs": self.kwargs})
                              .encode()).hexdigest()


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
    >>> from ringtheory.sweep import Task, run_sweep
    >>> task = Task("ring20", "ringtheory.sweep:sph_run",
    ...             {"scene": "ring", "params": {"n": 20}, "t_end": 0.1,
    ...              "observables": [{"name": "ring_width"}]})
    >>> out = tempfile.mkdtemp()
    >>> [first] = run_sweep([task], out=out, progress=False)
    >>> first.ok, first.resumed, first.error
    (True, False, '')
    >>> [again] = run_sweep([task], out=out, progress=False)   # read from its checkpoint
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


def _resolve(func):
    module, name = func.split(":")
    return getattr(importlib.import_module(module), name)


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
    """
    t0 = time.perf_counter()
    out = {"ok": True, "value": None, "error": "", "traceback": "", "worker": _worker_name()}
    try:
        value = _resolve(task.func)(**task.kwargs)
        json.dumps(value, allow_nan=True)
        out["value"] = value
    except Exception as exc:  # reported with its traceback, the sweep goes on
        out.update(ok=False, error=f"{type(exc).__name__}: {exc}",
                   traceback=traceback.format_exc())
    out["seconds"] = time.perf_counter() - t0
    return out


def _atomic_write_json(path, obj):
    atomic_write_text(path, json.dumps(obj, indent=1, allow_nan=True))


def _checkpoint_path(out, task):
    return pathlib.Path(out) / f"{task.key}.json"


def _load_checkpoint(out, task):
    """The saved result of ``task`` or None (absent, damaged, another task, or failed)."""
    path = _checkpoint_path(out, task)
    if not path.is_file():
        return None
    try:
        saved = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if (not isinstance(saved, dict) or saved.get("digest") != task.digest
            or saved.get("ok") is not True or "value" not in saved):
        return None
    return TaskResult(key=task.key, ok=True, value=saved["value"],
                      seconds=float(saved.get("seconds", 0.0) or 0.0),
                      worker=str(saved.get("worker", "")), resumed=True)


def _save_checkpoint(out, task, raw):
    _atomic_write_json(_checkpoint_path(out, task),
                       {"key": task.key, "func": task.func, "kwargs": task.kwargs,
                        "digest": task.digest, **raw})


class _Progress:
    """One line per finished task on stderr, with the count, the time and an estimate."""

    def __init__(self, total, enabled, stream=None, label="sweep"):
        self.total, self.enabled, self.label = total, enabled, label
        self.stream = stream
        self.done = 0
        self.t0 = time.perf_counter()

    def log(self, text):
        if self.enabled:
            print(text, file=self.stream or sys.stderr, flush=True)

    def finished(self, result):
        self.done += 1
        elapsed = time.perf_counter() - self.t0
        what = ("resumed" if result.resumed else
                f"done in {result.seconds:.1f} s" if result.ok else f"FAILED ({result.error})")
        left = ""
        if 0 < self.done < self.total and not result.resumed:
            left = f", about {elapsed / self.done * (self.total - self.done):.0f} s left"
        self.log(f"[{self.label} {self.done}/{self.total}] {result.key}: {what} "
                 f"({elapsed:.1f} s elapsed{left})")


def run_sweep(tasks, *, client=None, out=None, progress=True, stream=None, on_result=None,
              label="sweep"):
    """Run independent tasks; return their :class:`TaskResult` in submission order.

    Parameters
    ----------
    tasks : sequence of Task
        Keys must be distinct.
    client : distributed.Client, optional
        Run on this cluster; default: serially in this process.
    out : path, optional
        Checkpoint folder: each finished task is written to ``out/<key>.json``
        at once, and tasks with a matching checkpoint are not run again.
    progress : bool
        A line per finished task on ``stream`` (default stderr).
    on_result : callable (Task, TaskResult) -> None, optional
        Called in this process as each task finishes (completion order).

    Returns
    -------
    list of TaskResult

    Examples
    --------
    >>> import os, tempfile
    >>> from ringtheory.sweep import Task, run_sweep
    >>> tasks = [Task("ring20", "ringtheory.sweep:sph_run",
    ...               {"scene": "ring", "params": {"n": 20}, "t_end": 0.1,
    ...                "observables": [{"name": "angular_momentum_drift"}]}),
    ...          Task("broken", "ringtheory.sweep:sph_run",
    ...               {"scene": "ring", "params": {"n": -1}, "t_end": 0.1, "observables": []})]
    >>> out = tempfile.mkdtemp()
    >>> results = run_sweep(tasks, out=out, progress=False)
    >>> [(r.key, r.ok) for r in results]              # a failed task does not stop the rest
    [('ring20', True), ('broken', False)]
    >>> drift = results[0].value["observables"]["angular_momentum_drift"]
    >>> abs(drift) < 1e-12, results[0].value["steps"]
    (True, 4)
    >>> sorted(os.listdir(out))          # one record each; the failed one is run again next time
    ['broken.json', 'ring20.json']
    """
    tasks = list(tasks)
    for i, t in enumerate(tasks):
        if not isinstance(t, Task):
            raise ValueError(f"tasks[{i}] must be a ringtheory.sweep.Task, got {type(t).__name__}")
    keys = [t.key for t in tasks]
    if len(set(keys)) != len(keys):
        dup = sorted({k for k in keys if keys.count(k) > 1})
        raise ValueError(f"tasks must have distinct keys, repeated: {dup}")
    if out is not None:
        out = pathlib.Path(out)
        if out.exists() and not out.is_dir():
            raise ValueError(f"out must be a directory, {str(out)!r} is a file")
        out.mkdir(parents=True, exist_ok=True)
    bar = _Progress(len(tasks), progress, stream, label)
    results = [None] * len(tasks)

    def finish(i, raw):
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
            results[i] = saved
            bar.finished(saved)
            if on_result is not None:
                on_result(t, saved)
        else:
            pending.append(i)
    if client is None:
        for i in pending:
            finish(i, execute(tasks[i]))
        return results
    from distributed import as_completed

    run_id = uuid.uuid4().hex[:8]
    futures = {}
    for i in pending:
        fut = client.submit(execute, tasks[i], key=f"ringtheory-{tasks[i].key}-{run_id}",
                            pure=False)
        futures[fut] = i
    try:
        for fut in as_completed(list(futures)):
            i = futures[fut]
            try:
                raw = fut.result()
            except Exception as exc:  # the engine lost the task (worker died, ...)
                raw = {"ok": False, "value": None, "error": f"{type(exc).__name__}: {exc}",
                       "traceback": "".join(traceback.format_exception(exc)),
                       "seconds": 0.0, "worker": ""}
            finish(i, raw)
    finally:
        for fut in futures:
            fut.release()
    return results


# --------------------------------------------------------------------------------------
# engines
# --------------------------------------------------------------------------------------

def _import_distributed():
    try:
        import distributed
    except ImportError:
        raise EngineUnavailable(MISSING_EXTRA) from None
    return distributed


@contextlib.contextmanager
def engine(workers=None, scheduler=None):
    """Yield ``(client, description)``: serial, a LocalCluster, or a running scheduler.

    Parameters
    ----------
    workers : int, optional
        Start a ``LocalCluster`` of this many worker processes (one thread each).
    scheduler : str, optional
        Address of a running scheduler, ``tcp://HOST:PORT``.
    Neither: ``(None, "serial")``.

    Raises
    ------
    EngineUnavailable
        ``dask.distributed`` is not installed, or the scheduler cannot be reached.

    Examples
    --------
    >>> from ringtheory.sweep import engine
    >>> with engine() as (client, description):       # neither workers nor scheduler
    ...     print(client, description)
    None serial
    """
    if workers is not None and scheduler is not None:
        raise ValueError("workers and scheduler exclude each other; give one")
    if workers is None and scheduler is None:
        yield None, "serial"
        return
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be a positive integer, got {workers!r}")
    distributed = _import_distributed()
    import logging

    if workers is not None:
        import dask

        # no dashboard is started, so the workers' sampling profiler (which interrupts
        # the computing thread every 10 ms to record its stack) would serve nothing
        with dask.config.set({"distributed.worker.profile.enabled": False}):
            cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                               processes=True, dashboard_address=None,
                                               silence_logs=logging.ERROR)
        try:
            with distributed.Client(cluster) as client:
                yield client, f"dask LocalCluster, {workers} worker processes"
        finally:
            cluster.close()
        return
    if not isinstance(scheduler, str) or "://" not in scheduler:
        raise ValueError(f"scheduler must be an address like tcp://HOST:PORT, got {scheduler!r}")
    try:
        client = distributed.Client(scheduler, timeout="10s")
    except (OSError, TimeoutError) as exc:
        raise EngineUnavailable(f"cannot reach the dask scheduler at {scheduler} ({exc})") from None
    try:
        n = len(client.scheduler_info().get("workers", {}))
        yield client, f"dask scheduler {scheduler} ({n} workers at start)"
    finally:
        client.close()


# --------------------------------------------------------------------------------------
# SPH grids: observables, the run task, the spec file
# --------------------------------------------------------------------------------------

def _obs_ring_width(state, initial, ring=0):
    from ringtheory.sph import ring_width

    return float(ring_width(state, ring))


def _obs_fourier(state, initial, k, ring=0):
    from ringtheory.sph import fourier_amplitudes

    amp = fourier_amplitudes(state, ring)
    if k >= len(amp.k):
        raise ValueError(f"k must be <= {len(amp.k) - 1} (n // 2 of ring {ring}), got {k}")
    return float(abs(amp.A[k]))


def _drift(now, then):
    return float((now - then) / abs(then)) if then != 0 else float(now - then)


def _obs_angular_momentum_drift(state, initial):
    from ringtheory.sph import angular_momentum

    return _drift(angular_momentum(state), angular_momentum(initial))


def _obs_energy_drift(state, initial):
    from ringtheory.sph import energy

    return _drift(energy(state), energy(initial))


def _obs_eccentricity_rms(state, initial):
    import numpy as np

    from ringtheory.sph import eccentricities

    return float(np.sqrt(np.mean(eccentricities(state) ** 2)))


#: name -> (function(state, initial_scene, **params), {param: required?}, description)
OBSERVABLES = {
    "ring_width": (_obs_ring_width, {"ring": False},
                   "rms radial width of ring `ring` (default 0) at the end of the run"),
    "fourier_amplitude": (_obs_fourier, {"k": True, "ring": False},
                          "|A_k| of the radial displacement q of ring `ring` (eqs. 9-10), mode `k`"),
    "angular_momentum_drift": (_obs_angular_momentum_drift, {},
                               "(L_z(t_end) - L_z(0)) / |L_z(0)|"),
    "energy_drift": (_obs_energy_drift, {}, "(E(t_end) - E(0)) / |E(0)|"),
    "eccentricity_rms": (_obs_eccentricity_rms, {}, "rms osculating eccentricity"),
}

def _scene_registry():
    """The scenes a spec may name: :data:`ringtheory.sph.scenes.REGISTRY` (read at each call)."""
    from ringtheory.sph import scenes

    return scenes.REGISTRY


def observable_column(spec):
    """Column name of an observable spec: ``fourier_amplitude_k5``, ``ring_width_ring1``."""
    name = spec["name"]
    params = "".join(f"_{p}{spec[p]}" for p in sorted(spec) if p != "name")
    return name + params


def sph_run(scene, params, t_end, observables, snapshot=None):
    """One SPH run of a sweep: build ``scene(**params)``, run to ``t_end``, measure.

    Parameters
    ----------
    scene : str
        A name (or alias) of :data:`ringtheory.sph.scenes.REGISTRY`: ``"ring"``,
        ``"double_ring"`` or ``"annulus"``.
    params : dict
        Keywords of the builder (seeds included).
    t_end : float
        End time (code units).
    observables : list of dict
        ``{"name": ..., **params}`` of :data:`OBSERVABLES`.
    snapshot : str, optional
        Save the final state here (an .npz; only its path comes back).

    Returns
    -------
    dict
        ``observables`` {column: float}, ``steps``, ``t``, ``n_particles``, ``snapshot``.

    Examples
    --------
    >>> from ringtheory.sweep import sph_run
    >>> result = sph_run("ring", {"n": 20}, 0.1, [{"name": "ring_width"}])
    >>> sorted(result)
    ['n_particles', 'observables', 'snapshot', 'steps', 't']
    >>> result["n_particles"], result["t"], result["observables"]["ring_width"] < 1e-12
    (20, 0.1, True)
    """
    from ringtheory import sph

    initial = _scene_registry()[_scene_registry().canonical(scene)](**params)
    state = sph.run(initial, t_end, progress=False)
    values = {}
    for ob in observables:
        fn = OBSERVABLES[ob["name"]][0]
        values[observable_column(ob)] = fn(state, initial,
                                           **{k: v for k, v in ob.items() if k != "name"})
    path = None
    if snapshot is not None:
        path = str(sph.save_snapshot(state, snapshot))
    return {"observables": values, "steps": int(state.step), "t": float(state.time),
            "n_particles": int(initial.n), "snapshot": path}


class SpecError(ValueError):
    """A sweep spec that cannot be run; the message names the field.

    Examples
    --------
    >>> import json, os, tempfile
    >>> from ringtheory.sweep import SpecError, load_spec
    >>> path = os.path.join(tempfile.mkdtemp(), "spec.json")
    >>> with open(path, "w") as f:
    ...     json.dump({"scene": "ring"}, f)
    >>> try:
    ...     load_spec(path)
    ... except SpecError as err:
    ...     print(err)
    spec field 't_end' is missing
    """


_SPEC_FIELDS = {"scene", "experiment", "fixed", "axes", "t_end", "observables",
                "save_snapshots"}

#: the experiments a spec may name instead of a scene: the task function (the ledger's own
#: run code, so a study gives the ledger's numbers), and the fields of its summary that a
#: spec may take as observables
EXPERIMENTS = {
    "annulus_reynolds": ("ringtheory.experiments.annulus_reynolds:scan_task",
                         "ringtheory.experiments.annulus_reynolds:SUMMARY_FIELDS"),
}


def _experiment(name):
    """``(task function name, its keywords, its summary fields)`` of experiment ``name``."""
    import inspect

    func, fields = EXPERIMENTS[name]
    keywords = set(inspect.signature(_resolve(func)).parameters) - {"out"}
    return func, keywords, tuple(_resolve(fields))


def _grid(spec, keywords, owner):
    """The spec's ``fixed`` and ``axes`` tables, checked: tables of the ``keywords`` of
    ``owner`` (named in the message), no keyword in both, every axis a non-empty list."""
    fixed, axes = spec.get("fixed", {}), spec.get("axes", {})
    for name, table in (("fixed", fixed), ("axes", axes)):
        if not isinstance(table, dict):
            raise SpecError(f"spec field {name!r} must be a table of keyword: value")
        for kw in table:
            if kw not in keywords:
                raise SpecError(f"spec field '{name}.{kw}': {kw!r} is not a keyword of "
                                f"{owner} (keywords: {sorted(keywords)})")
    both = sorted(set(fixed) & set(axes))
    if both:
        raise SpecError(f"spec fields 'fixed' and 'axes' both set {both}; give each keyword once")
    for kw, values in axes.items():
        if not isinstance(values, list) or not values:
            raise SpecError(f"spec field 'axes.{kw}' must be a non-empty list of values")
    return fixed, axes


def _load_experiment_spec(spec):
    """Validate a spec that names an ``experiment`` (no scene, no t_end: the experiment's
    own keywords set its run); observables are fields of its summary (default all)."""
    if spec["experiment"] not in EXPERIMENTS:
        raise SpecError(f"spec field 'experiment' must be one of {sorted(EXPERIMENTS)}, got "
                        f"{spec['experiment']!r}")
    for name in ("scene", "t_end", "save_snapshots"):
        if name in spec:
            raise SpecError(f"spec field {name!r} does not go with 'experiment' (the "
                            f"experiment's keywords set its run)")
    func, keywords, fields = _experiment(spec["experiment"])
    fixed, axes = _grid(spec, keywords, f"the {spec['experiment']} experiment")
    obs = spec.get("observables", list(fields))
    if not isinstance(obs, list) or not obs:
        raise SpecError("spec field 'observables' must be a non-empty list")
    for i, ob in enumerate(obs):
        if ob not in fields:
            raise SpecError(f"spec field 'observables[{i}]': {ob!r} is not a field of the "
                            f"{spec['experiment']} summary (fields: {list(fields)})")
    if len(set(obs)) != len(obs):
        raise SpecError(f"spec field 'observables' names the same field twice: {obs}")
    return {"experiment": spec["experiment"], "func": func, "fixed": dict(fixed),
            "axes": dict(axes), "observables": [{"name": o} for o in obs]}


def _number(value, where, *, positive=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SpecError(f"spec field {where!r} must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise SpecError(f"spec field {where!r} must be > 0, got {value!r}")
    return float(value)


def load_spec(path):
    """Read and validate a sweep spec (``.json``, or ``.toml`` on Python >= 3.11).

    Fields::

        scene        a name of ringtheory.sph.scenes.REGISTRY: "ring" | "double_ring"
                     | "annulus" ("double-ring" is read as "double_ring")
        experiment   instead of scene (and without t_end): one of :data:`EXPERIMENTS`,
                     e.g. "annulus_reynolds"; fixed and axes are then keywords of its
                     task function, observables fields of its summary (default all)
        fixed        {keyword: value}    keywords given to every run
        axes         {keyword: [values]} the grid is their Cartesian product
                     (any keyword of the builder, e.g. gm = G M of the central mass;
                     the orbital observables read the scene's gm)
        t_end        run length (code units; a rotation period at r is
                     2 pi r^1.5 / sqrt(gm))
        observables  ["ring_width", {"name": "fourier_amplitude", "k": 5}, ...]
        save_snapshots  true (default) | false: keep each run's final state

    Returns
    -------
    dict
        The normalised spec (``observables`` as dicts).

    Raises
    ------
    SpecError
        Naming the field at fault.

    Examples
    --------
    >>> import json, os, tempfile
    >>> from ringtheory.sweep import load_spec
    >>> path = os.path.join(tempfile.mkdtemp(), "spec.json")
    >>> with open(path, "w") as f:
    ...     json.dump({"scene": "ring", "fixed": {"n": 20}, "axes": {"alpha": [0.05, 0.1]},
    ...                "t_end": 0.1, "observables": ["ring_width"]}, f)
    >>> spec = load_spec(path)
    >>> spec["observables"], spec["save_snapshots"]
    ([{'name': 'ring_width'}], True)
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise SpecError(f"spec {str(path)!r} is not a file")
    text = path.read_bytes()
    if path.suffix.lower() == ".toml":
        try:
            import tomllib
        except ImportError:
            raise SpecError("a TOML spec needs Python >= 3.11 (tomllib); write the spec as "
                            "JSON instead") from None
        try:
            spec = tomllib.loads(text.decode())
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise SpecError(f"spec {str(path)!r} is not valid TOML: {exc}") from None
    else:
        try:
            spec = json.loads(text)
        except (ValueError, UnicodeDecodeError) as exc:
            raise SpecError(f"spec {str(path)!r} is not valid JSON: {exc}") from None
    if not isinstance(spec, dict):
        raise SpecError("the spec must be a table / object with the fields "
                        f"{sorted(_SPEC_FIELDS)}")
    unknown = sorted(set(spec) - _SPEC_FIELDS)
    if unknown:
        raise SpecError(f"unknown spec field(s) {unknown}; the fields are {sorted(_SPEC_FIELDS)}")
    if "experiment" in spec:
        return _load_experiment_spec(spec)
    for name in ("scene", "t_end", "observables"):
        if name not in spec:
            raise SpecError(f"spec field {name!r} is missing")
    try:
        name = _scene_registry().canonical(spec["scene"])     # an alias reads as its name
    except ValueError as exc:
        raise SpecError(f"spec field 'scene': {exc}") from None
    entry = _scene_registry()[name]
    allowed = set(entry.parameters())
    fixed, axes = _grid(spec, allowed, entry.label)
    for kw, value in list(fixed.items()) + [(f"{k}[]", v) for k, vs in axes.items() for v in vs]:
        try:
            _canonical(value)
        except (TypeError, ValueError):
            raise SpecError(f"spec field {kw!r} holds a value that is not a plain number, "
                            f"string, boolean or list: {value!r}") from None
    t_end = _number(spec["t_end"], "t_end", positive=True)
    obs = spec["observables"]
    if not isinstance(obs, list) or not obs:
        raise SpecError("spec field 'observables' must be a non-empty list")
    norm = []
    for i, ob in enumerate(obs):
        ob = {"name": ob} if isinstance(ob, str) else ob
        if not isinstance(ob, dict) or not isinstance(ob.get("name"), str):
            raise SpecError(f"spec field 'observables[{i}]' must be a name or "
                            "{name = ..., params...}")
        if ob["name"] not in OBSERVABLES:
            raise SpecError(f"spec field 'observables[{i}]': unknown observable {ob['name']!r} "
                            f"(known: {sorted(OBSERVABLES)})")
        params = OBSERVABLES[ob["name"]][1]
        for p in ob:
            if p != "name" and p not in params:
                raise SpecError(f"spec field 'observables[{i}].{p}': {ob['name']} takes only "
                                f"{sorted(params) or 'no parameters'}")
        for p, required in params.items():
            if required and p not in ob:
                raise SpecError(f"spec field 'observables[{i}].{p}' is missing "
                                f"({ob['name']} needs it)")
            if p in ob and (isinstance(ob[p], bool) or not isinstance(ob[p], int) or ob[p] < 0):
                raise SpecError(f"spec field 'observables[{i}].{p}' must be an integer >= 0, "
                                f"got {ob[p]!r}")
        norm.append(dict(ob))
    cols = [observable_column(o) for o in norm]
    if len(set(cols)) != len(cols):
        raise SpecError(f"spec field 'observables' names the same observable twice: {cols}")
    save = spec.get("save_snapshots", True)
    if not isinstance(save, bool):
        raise SpecError(f"spec field 'save_snapshots' must be true or false, got {save!r}")
    return {"scene": name, "fixed": dict(fixed), "axes": dict(axes), "t_end": t_end,
            "observables": norm, "save_snapshots": save}


def sweep_tasks(spec, out):
    """The grid of a validated spec as tasks, with the axis values of each.

    Examples
    --------
    >>> import json, os, tempfile
    >>> from ringtheory.sweep import load_spec, sweep_tasks
    >>> out = tempfile.mkdtemp()
    >>> path = os.path.join(out, "spec.json")
    >>> with open(path, "w") as f:
    ...     json.dump({"scene": "ring", "fixed": {"n": 20}, "axes": {"alpha": [0.05, 0.1]},
    ...                "t_end": 0.1, "observables": ["ring_width"]}, f)
    >>> tasks, axes = sweep_tasks(load_spec(path), out)
    >>> [t.key for t in tasks], axes
    (['run0000', 'run0001'], [{'alpha': 0.05}, {'alpha': 0.1}])
    >>> tasks[1].kwargs["params"]
    {'n': 20, 'alpha': 0.1}
    """
    out = pathlib.Path(out)
    names = list(spec["axes"])
    tasks, points = [], []
    for i, values in enumerate(itertools.product(*(spec["axes"][n] for n in names))):
        point = dict(zip(names, values))
        key = f"run{i:04d}"
        if "experiment" in spec:
            # the experiment checkpoints its runs under out/runs, as the ledger does
            tasks.append(Task(key=key, func=spec["func"],
                              kwargs={"out": str(out.resolve()), **spec["fixed"], **point}))
            points.append(point)
            continue
        snap = (str((out / "snapshots" / f"{key}.npz").resolve())
                if spec["save_snapshots"] else None)
        tasks.append(Task(key=key, func="ringtheory.sweep:sph_run",
                          kwargs={"scene": spec["scene"], "params": {**spec["fixed"], **point},
                                  "t_end": spec["t_end"], "observables": spec["observables"],
                                  "snapshot": snap}))
        points.append(point)
    return tasks, points


def _write_table(out, spec, points, results):
    import csv

    cols = [observable_column(o) for o in spec["observables"]]
    rows = []
    for point, res in zip(points, results):
        row = {"key": res.key, **point}
        value = res.value or {}
        for c in cols:
            row[c] = value.get("observables", {}).get(c) if res.ok else None
        if "experiment" not in spec:  # an experiment's own fields are its observables
            row.update(steps=value.get("steps"), n_particles=value.get("n_particles"),
                       snapshot=value.get("snapshot"))
        row.update(seconds=round(res.seconds, 3), ok=res.ok, error=res.error)
        rows.append(row)
    _atomic_write_json(out / "table.json", rows)
    header = list(rows[0]) if rows else ["key"]
    tmp = out / ".table.csv.tmp"
    with tmp.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=header)
        w.writeheader()
        for row in rows:
            w.writerow({k: ("" if v is None else v) for k, v in row.items()})
    os.replace(tmp, out / "table.csv")
    return rows, cols


def _plot(out, spec, rows, cols):
    """One PNG per observable: against the first axis, a line per other combination."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(spec["axes"])
    paths = []
    for col in cols:
        if not any(isinstance(r[col], (int, float)) and not isinstance(r[col], bool)
                   for r in rows):
            continue  # no number to chart (a list or a word per run, or no value)
        fig, ax = plt.subplots(figsize=(6, 4))
        if names:
            x_name, others = names[0], names[1:]
            groups = {}
            for row in rows:
                groups.setdefault(tuple(row[o] for o in others), []).append(row)
            numeric_x = all(isinstance(r[x_name], (int, float)) and not isinstance(r[x_name], bool)
                            for r in rows)
            for gkey, grp in groups.items():
                pts = [(r[x_name], r[col]) for r in grp
                       if isinstance(r[col], (int, float)) and not isinstance(r[col], bool)]
                if not pts:
                    continue
                xs = [p[0] if numeric_x else str(p[0]) for p in pts]
                label = ", ".join(f"{o}={v}" for o, v in zip(others, gkey)) or None
                ax.plot(xs, [p[1] for p in pts], "o-", label=label)
            ax.set_xlabel(x_name)
            if numeric_x and all(r[x_name] > 0 for r in rows):
                span = max(r[x_name] for r in rows) / min(r[x_name] for r in rows)
                if span >= 100:
                    ax.set_xscale("log")
            if len(groups) > 1:
                ax.legend(fontsize=8)
        else:
            ax.plot([0], [rows[0][col]], "o")
        ax.set_ylabel(col)
        ax.set_title(f"{spec['experiment']}: {col}" if "experiment" in spec
                     else f"{spec['scene']}: {col} at t = {spec['t_end']:g}")
        path = out / f"{col}.png"
        fig.savefig(path, dpi=100, bbox_inches="tight")
        plt.close(fig)
        paths.append(path)
    return paths


def _fail(prog, message, code=1):
    print(f"{prog}: {message}", file=sys.stderr)
    return code


def main(argv=None):
    """``ringtheory sweep SPEC --out DIR [--workers N | --scheduler ADDR]``.

    Examples
    --------
    >>> import json, os, tempfile
    >>> from ringtheory.sweep import main
    >>> out = tempfile.mkdtemp()
    >>> path = os.path.join(out, "spec.json")
    >>> with open(path, "w") as f:
    ...     json.dump({"scene": "ring", "fixed": {"n": 20}, "axes": {"alpha": [0.05, 0.1]},
    ...                "t_end": 0.1, "observables": ["ring_width"]}, f)
    >>> main([path, "--out", os.path.join(out, "sweep"), "--quiet"])   # doctest: +ELLIPSIS
    table: ...table.csv and ...table.json; charts: ring_width.png
    0
    >>> sorted(os.listdir(os.path.join(out, "sweep")))
    ['ring_width.png', 'snapshots', 'table.csv', 'table.json', 'tasks']
    """
    prog = "ringtheory sweep"
    parser = argparse.ArgumentParser(
        prog=prog, description="Run a grid of SPH scenes (a JSON or TOML spec, see "
        "ringtheory.sweep.load_spec) serially or on dask; write table.csv, table.json and a "
        "chart per observable into DIR. Rerun with the same DIR to resume.")
    parser.add_argument("spec", help="the spec file (.json, or .toml on Python >= 3.11)")
    parser.add_argument("--out", required=True, metavar="DIR", help="output directory")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int, metavar="N",
                       help="start a local dask cluster of N worker processes")
    group.add_argument("--scheduler", metavar="ADDR",
                       help="use a running dask scheduler, tcp://HOST:PORT")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = parser.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        parser.error(f"--workers must be a positive integer, got {args.workers}")
    try:
        spec = load_spec(args.spec)
    except SpecError as exc:
        return _fail(prog, str(exc), 2)
    out = pathlib.Path(args.out)
    if out.exists() and not out.is_dir():
        return _fail(prog, f"--out {str(out)!r} is an existing file, not a directory")
    try:
        (out / "snapshots").mkdir(parents=True, exist_ok=True)
        tasks, points = sweep_tasks(spec, out)
        with engine(args.workers, args.scheduler) as (client, where):
            if not args.quiet:
                print(f"{prog}: {len(tasks)} runs on {where}", file=sys.stderr)
            results = run_sweep(tasks, client=client, out=out / "tasks",
                                progress=not args.quiet)
        rows, cols = _write_table(out, spec, points, results)
        charts = _plot(out, spec, rows, cols)
    except EngineUnavailable as exc:
        flag = "--workers" if args.workers is not None else "--scheduler"
        return _fail(prog, f"{flag} {exc}" if exc.args[0] == MISSING_EXTRA else str(exc))
    except OSError as exc:
        return _fail(prog, f"cannot write into {str(out)!r}: {exc}")
    resumed = sum(r.resumed for r in results)
    failed = [r for r in results if not r.ok]
    # this line is the sweep's account of its work (tests count the computed runs by it)
    print(f"{prog}: {len(results)} runs: {len(results) - resumed} computed, {resumed} resumed "
          f"from {out / 'tasks'}, {len(failed)} failed", file=sys.stderr)
    for r in failed:
        print(f"{prog}: {r.key} failed: {r.error}", file=sys.stderr)
    print(f"table: {out / 'table.csv'} and {out / 'table.json'}; charts: "
          + ", ".join(p.name for p in charts))
    return 1 if failed else 0
