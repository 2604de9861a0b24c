"""Sweeps of SPH runs: a spec file, its grid of tasks, the observables, and the command.

``ringtheory sweep SPEC --out DIR`` (:func:`main`) runs a grid of SPH scenes
described in a JSON (or, on Python >= 3.11, TOML) file (see :func:`load_spec`), or of an
experiment's task (:data:`EXPERIMENTS`), serially or on ``dask.distributed``, and writes
``table.csv``, ``table.json`` and a chart per observable.  The runs themselves go through
the run engine, :mod:`ringtheory.engine`: each grid point is a :class:`Task` (a key, the
task function -- :func:`sph_run` or the experiment's -- and JSON keyword arguments,
seeds included, so a task gives the same numbers wherever it runs), checkpointed to
``DIR/tasks/<key>.json`` the moment it completes with a digest of its function and
arguments, so a killed sweep, run again with the same ``DIR``, computes only the tasks
that have no matching checkpoint.  A grid point's key is ``run-`` and its task's digest
(:func:`task_key`), not its place in the grid, so several specs may share one ``DIR``:
their different runs never take each other's files, and a run they share is computed
once (``table.csv``, ``table.json`` and the charts are the last sweep's).  A task returns
a small JSON value (observables, the path of the snapshot it saved), never a whole SPH
state.  ``DIR`` is held by one sweep at a time (``DIR/.ringtheory-sweep.lock``), as
``ringtheory paper`` holds its report.

:func:`run_sweep` (``client=None``: serial; a ``dask.distributed.Client``: on its
cluster) is :func:`ringtheory.engine.run_tasks`; :class:`Task`, :class:`TaskResult` and
:class:`EngineUnavailable` are the engine's, re-exported.
"""
from __future__ import annotations

import argparse
import io
import itertools
import json
import math
import pathlib
import sys

from ringtheory import engine as _engine
from ringtheory._io import atomic_write_text
from ringtheory.engine import (  # execute: re-exported, as before the engine
    MISSING_EXTRA,
    EngineUnavailable,
    Task,
    TaskResult,
    execute,  # noqa: F401
)

__all__ = [
    "Task",
    "TaskResult",
    "EngineUnavailable",
    "EXPERIMENTS",
    "OBSERVABLES",
    "SpecError",
    "load_spec",
    "main",
    "run_sweep",
    "sph_run",
    "sweep_tasks",
    "task_key",
]

#: the file in a sweep's output directory that one ``ringtheory sweep`` process holds
LOCK_FILE = ".ringtheory-sweep.lock"


class SweepBusy(_engine.DirectoryBusy):
    """Another ``ringtheory sweep`` process is writing into the same output directory."""


def _canonical(obj):
    return _engine.canonical_json(obj)


def run_sweep(tasks, *, client=None, out=None, progress=True, stream=None, on_result=None,
              label="sweep"):
    """Run independent tasks; return their :class:`TaskResult` in submission order.

    :func:`ringtheory.engine.run_tasks` on a :class:`ringtheory.engine.ClusterExecutor` of
    ``client`` (default: serially in this process).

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
    >>> from ringtheory.sweep import Task, run_sweep, sph_run
    >>> tasks = [Task("ring20", sph_run,
    ...               {"scene": "ring", "params": {"n": 20}, "t_end": 0.1,
    ...                "observables": [{"name": "angular_momentum_drift"}]}),
    ...          Task("broken", sph_run,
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
    executor = None if client is None else _engine.ClusterExecutor(client)
    return _engine.run_tasks(tasks, executor, out=out, progress=progress, stream=stream,
                             on_result=on_result, label=label)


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

#: the experiments a spec may name instead of a scene, and what each is; its task function
#: (the ledger's own run code, so a study gives the ledger's numbers) and the fields of
#: its summary that a spec may take as observables come from :func:`_experiment`
EXPERIMENTS = {
    "annulus_reynolds": "the annulus across its Reynolds number "
                        "(ringtheory.experiments.annulus_reynolds.scan_task)",
}


def _experiment(name):
    """``(task function, its keywords, its summary fields)`` of experiment ``name``."""
    import inspect

    if name == "annulus_reynolds":
        from ringtheory.experiments import annulus_reynolds

        func, fields = annulus_reynolds.scan_task, annulus_reynolds.SUMMARY_FIELDS
    else:
        raise KeyError(name)
    keywords = set(inspect.signature(func).parameters) - {"out"}
    return func, keywords, tuple(fields)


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


#: hex digits of the task's digest in its key (96 bits, as many as the engine's run keys)
KEY_DIGITS = 24


def task_key(func, kwargs):
    """``run-`` and the first :data:`KEY_DIGITS` hex digits of the digest of a sweep task
    (:func:`ringtheory.engine.digest` of its function's name and keywords), with the
    keywords that only follow from the output directory left out: an experiment's ``out``,
    and an SPH run's ``snapshot`` path (whether it saves one stays in).  So the key does
    not depend on its own file names or on where ``DIR`` is, and two tasks share a key
    only when they are the same run.

    Examples
    --------
    >>> from ringtheory.sweep import sph_run, task_key
    >>> kw = {"scene": "ring", "params": {"n": 20}, "t_end": 0.1, "observables": [],
    ...       "snapshot": "/a/snapshots/x.npz"}
    >>> key = task_key(sph_run, kw)
    >>> key.startswith("run-"), len(key)
    (True, 28)
    >>> key == task_key(sph_run, {**kw, "snapshot": "/elsewhere/y.npz"})   # only its path
    True
    >>> key == task_key(sph_run, {**kw, "snapshot": None})                 # saves none
    False
    >>> key == task_key(sph_run, {**kw, "t_end": 0.2})
    False
    """
    kw = dict(kwargs)
    if func is sph_run:
        kw["snapshot"] = kw.get("snapshot") is not None
    else:
        kw.pop("out", None)
    name = Task("key", func).name
    return "run-" + _engine.digest({"func": name, "kwargs": kw})[:KEY_DIGITS]


def _legacy_task(spec, out, i, point):
    """Grid point ``i`` as sweeps named it before :func:`task_key`: ``run{i:04d}``, its
    snapshot ``snapshots/run{i:04d}.npz``."""
    key = f"run{i:04d}"
    return Task(key=key, func=spec.get("func", sph_run), kwargs=_kwargs(spec, out, point, key))


def _kwargs(spec, out, point, key):
    if "experiment" in spec:
        # the experiment checkpoints its runs under out/runs, as the ledger does
        return {"out": str(out.resolve()), **spec["fixed"], **point}
    snap = (str((out / "snapshots" / f"{key}.npz").resolve())
            if spec["save_snapshots"] else None)
    return {"scene": spec["scene"], "params": {**spec["fixed"], **point},
            "t_end": spec["t_end"], "observables": spec["observables"], "snapshot": snap}


def sweep_tasks(spec, out):
    """The grid of a validated spec as tasks, with the axis values of each.

    Each task's key is :func:`task_key` (``run-<digest>``; a point given twice in the
    grid gets ``-2``, ``-3``, ... after it), and an SPH run saves its final state to
    ``out/snapshots/<key>.npz``.  A point that a sweep of an older version finished in
    ``out/tasks`` under its grid number (``run0000.json``, with the same arguments)
    keeps that name, so such a ``DIR`` resumes without computing it again.

    Examples
    --------
    >>> import json, os, tempfile
    >>> from ringtheory.sweep import load_spec, sweep_tasks, task_key
    >>> out = tempfile.mkdtemp()
    >>> path = os.path.join(out, "spec.json")
    >>> with open(path, "w") as f:
    ...     json.dump({"scene": "ring", "fixed": {"n": 20}, "axes": {"alpha": [0.05, 0.1]},
    ...                "t_end": 0.1, "observables": ["ring_width"]}, f)
    >>> tasks, axes = sweep_tasks(load_spec(path), out)
    >>> [t.key == task_key(t.func, t.kwargs) for t in tasks], axes
    ([True, True], [{'alpha': 0.05}, {'alpha': 0.1}])
    >>> tasks[1].kwargs["params"], tasks[1].kwargs["snapshot"].endswith(tasks[1].key + ".npz")
    ({'n': 20, 'alpha': 0.1}, True)
    """
    out = pathlib.Path(out)
    names = list(spec["axes"])
    func = spec.get("func", sph_run)
    tasks, points, seen = [], [], {}
    for i, values in enumerate(itertools.product(*(spec["axes"][n] for n in names))):
        point = dict(zip(names, values))
        legacy = _legacy_task(spec, out, i, point)
        if _engine.saved_result(out / "tasks", legacy) is not None:
            tasks.append(legacy)   # finished by an older sweep: read, not recomputed
            points.append(point)
            continue
        key = task_key(func, _kwargs(spec, out, point, "key"))
        seen[key] = seen.get(key, 0) + 1
        if seen[key] > 1:          # the same run twice in the grid: keys must be distinct
            key = f"{key}-{seen[key]}"
        tasks.append(Task(key=key, func=func, kwargs=_kwargs(spec, out, point, key)))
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
    atomic_write_text(out / "table.json", json.dumps(rows, indent=1, allow_nan=True))
    header = list(rows[0]) if rows else ["key"]
    text = io.StringIO(newline="")
    w = csv.DictWriter(text, fieldnames=header)
    w.writeheader()
    for row in rows:
        w.writerow({k: ("" if v is None else v) for k, v in row.items()})
    atomic_write_text(out / "table.csv", text.getvalue())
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
            # a seed (or any value that is not a number) names a run, it is not a quantity:
            # its points are not joined, and its ticks are its values
            categorical = not numeric_x or "seed" in x_name.lower()
            for gkey, grp in groups.items():
                pts = [(r[x_name], r[col]) for r in grp
                       if isinstance(r[col], (int, float)) and not isinstance(r[col], bool)]
                if not pts:
                    continue
                xs = [str(p[0]) if categorical else p[0] for p in pts]
                label = ", ".join(f"{o}={v}" for o, v in zip(others, gkey)) or None
                ax.plot(xs, [p[1] for p in pts], "o" if categorical else "o-", label=label)
            if numeric_x and not categorical and all(isinstance(r[x_name], int) for r in rows):
                from matplotlib.ticker import MaxNLocator

                ax.xaxis.set_major_locator(MaxNLocator(integer=True))
            ax.set_xlabel(x_name + (" (each a separate run)" if categorical else ""))
            if numeric_x and not categorical and all(r[x_name] > 0 for r in rows):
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


def _check_cost(spec, args, prog):
    """Estimate every SPH run of the grid (:func:`ringtheory.sph.cli.estimate_scene_cost`)
    before any starts: print the total past a minute (any with --verbose), and refuse a
    grid with a run whose memory exceeds what the machine has free (unless --force)."""
    import itertools

    if "experiment" in spec:
        return
    from ringtheory.sph.cli import estimate_scene_cost
    from ringtheory.sph.cost import _duration, check_fits

    names = list(spec["axes"])
    costs = []
    for values in itertools.product(*(spec["axes"][n] for n in names)):
        point = dict(zip(names, values))
        cost = estimate_scene_cost(spec["scene"], {**spec["fixed"], **point},
                                   t_end=spec["t_end"])
        if cost is not None:
            costs.append((point, cost))
    if not costs:
        return
    total = sum(c.seconds for _, c in costs)
    point, big = max(costs, key=lambda pc: pc[1].memory)
    what = ", ".join(f"{k}={v}" for k, v in point.items()) or "the run"
    check_fits(big.memory, f"~{_duration(total)} of CPU for {len(costs)} runs; the largest "
               f"({what}): {big.describe()}", total, prog=prog, what=f"the run {what}",
               force=args.force, verbose=args.verbose, quiet=args.quiet)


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
    >>> sorted(os.listdir(os.path.join(out, "sweep")))   # the lock file stays, unlocked
    ['.ringtheory-sweep.lock', 'ring_width.png', 'snapshots', 'table.csv', 'table.json', 'tasks']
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
    from ringtheory._options import add_progress_flags, check_writable, negative_values

    parser.add_argument("--force", action="store_true",
                        help="run even when a run's memory estimate (ringtheory.sph.cost) "
                             "exceeds what the machine has free")
    add_progress_flags(parser)
    args = parser.parse_args(negative_values(sys.argv[1:] if argv is None else argv))
    if args.workers is not None and args.workers < 1:
        parser.error(f"--workers must be a positive integer, got {args.workers}")
    try:
        spec = load_spec(args.spec)
    except SpecError as exc:
        return _fail(prog, str(exc), 2)
    out = pathlib.Path(args.out)
    if out.exists() and not out.is_dir():
        return _fail(prog, f"--out {str(out)!r} is an existing file, not a directory")
    try:      # before any run starts
        check_writable(out, "--out", kind="dir")
    except ValueError as exc:
        return _fail(prog, f"cannot write into {str(out)!r}: {exc}")
    try:
        _check_cost(spec, args, prog)
    except ValueError as exc:
        return _fail(prog, str(exc), 2)
    from ringtheory._options import INTERRUPTED, interrupt_once

    try:
        # one sweep per DIR: two would compute every task twice (no file is corrupted,
        # each is replaced whole, but the CPU-hours of a long grid are spent twice)
        with interrupt_once(), _engine.directory_lock(out, LOCK_FILE, error=SweepBusy):
            (out / "snapshots").mkdir(parents=True, exist_ok=True)
            tasks, points = sweep_tasks(spec, out)
            with _engine.open_executor(args.workers, args.scheduler) as executor:
                if not args.quiet:
                    print(f"{prog}: {len(tasks)} runs on {executor.description}",
                          file=sys.stderr)
                # progress names each run by its parameters (its key only with --verbose)
                names = {t.key: ", ".join(f"{k}={v}" for k, v in p.items()) or t.key
                         for t, p in zip(tasks, points)}
                if args.verbose:
                    names = {k: f"{v} ({k})" for k, v in names.items()}
                results = _engine.run_tasks(tasks, executor, out=out / "tasks",
                                            progress=not args.quiet, names=names,
                                            verbose=args.verbose)
            rows, cols = _write_table(out, spec, points, results)
            charts = _plot(out, spec, rows, cols)
    except KeyboardInterrupt:
        from ringtheory._progress import emit

        done = len(list((out / "tasks").glob("*.json"))) if (out / "tasks").is_dir() else 0
        emit(f"{prog}: interrupted: {done} runs kept in {out / 'tasks'}; run the same command "
             "to resume", sys.stderr)
        return INTERRUPTED
    except SweepBusy as exc:
        return _fail(prog, str(exc))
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
        if args.verbose:
            print(r.traceback, file=sys.stderr)
    print(f"table: {out / 'table.csv'} and {out / 'table.json'}; charts: "
          + ", ".join(p.name for p in charts))
    return 1 if failed else 0
