"""Checkpointed SPH runs for the claims: resumable, with progress.

:func:`checkpointed_series` integrates a scene through a list of times and
records a diagnostic dict at each; after every checkpoint the SPH state
(``ringtheory.sph.save_snapshot``) and the records so far are written to
``<report>/runs/<key>/``, so an interrupted ledger resumed with the same
``--out`` continues from the last checkpoint and never repeats finished work.

On a dask cluster (``ringtheory paper --workers N`` / ``--scheduler``) the
ledger sets :data:`RUN_EXECUTOR` on its workers: every run then becomes a
cluster task of its own, named after its folder, so claims that share a run
(Fig. 1 and nu share the annulus runs) compute it once, and a claim waiting
for a run gives its worker to other work meanwhile.
"""
from __future__ import annotations

import functools
import json
import time

from ringtheory._io import atomic_write_text
from ringtheory._validation import positive_scalar

__all__ = ["checkpointed_series", "save_json", "load_json", "spent", "RUN_EXECUTOR"]

#: None: runs are integrated in this process.  Else a callable ``(folder, fn) -> fn()``
#: that may run ``fn`` elsewhere, once per folder (set by the distributed ledger).
RUN_EXECUTOR = None


def save_json(path, obj):
    # atomic: two processes writing the same file never interleave, and a reader
    # sees the old or the new file
    # compact: a run's records are rewritten at every checkpoint, and may hold positions
    atomic_write_text(path, json.dumps(obj, separators=(",", ":"), default=float))


def load_json(path, default=None):
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return default


def checkpointed_series(config, key, make_scene, times, diagnose, *, label=None, stop=None,
                        history=False, budget_s=None, dt=None):
    """Run ``make_scene()`` through ``times``, recording ``diagnose(state)`` at each.

    Parameters
    ----------
    config : ringtheory.claims.LedgerConfig
    key : str
        Directory name under ``config.out/runs``; must encode every parameter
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
        answered).  An early end is remembered, so a resumed run returns the
        same, shorter list.  A run whose dt becomes unstable on the way
        (:class:`ringtheory.sph.UnstableStepError`) also ends the list early; its
        last record then says so under ``"ended"``.
    history : bool
        Call ``diagnose(state, records)`` with the records so far (those of earlier
        sessions too), so that a record can depend on what came before (e.g. keep
        the particle positions only at the first checkpoint past an event).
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
    """
    if budget_s is not None:
        budget_s = positive_scalar(budget_s, "budget_s")
    if dt is not None:
        dt = positive_scalar(dt, "dt")
    series = functools.partial(_series, config, key, make_scene, times, diagnose, label, stop,
                               history, budget_s, dt)
    if RUN_EXECUTOR is not None:
        return RUN_EXECUTOR(config.run_dir / key, series)
    return series()


#: the file in a run's folder that says the run has ended for good (its stop rule fired,
#: or its dt became unstable); a run short of its last checkpoint without it was paused
END_FILE = "stopped_early"


def ended(folder):
    """True when the run in ``folder`` has ended before its last checkpoint for good (a
    resumed ledger returns its shorter list); False for a run paused by its budget."""
    return (folder / END_FILE).exists()


def spent(records, budget_s):
    """True when the run behind ``records`` has used up ``budget_s`` of integration wall
    time (cumulative over its sessions; None: no cap)."""
    return budget_s is not None and bool(records) and records[-1].get("wall", 0.0) >= budget_s


def _series(config, key, make_scene, times, diagnose, label, stop, history=False,
            budget_s=None, dt=None):
    from ringtheory.sph import Scene, UnstableStepError, load_snapshot, run, save_snapshot

    folder = config.run_dir / key
    folder.mkdir(parents=True, exist_ok=True)
    rec_path, snap_path = folder / "records.json", folder / "state.npz"
    done_path = folder / END_FILE
    records = load_json(rec_path, default=[]) or []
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
        if snap_path.exists():
            state = load_snapshot(snap_path)
            config.log(f"    {label or key}: resuming at t = {state.time:.4g} "
                       f"({done}/{len(times)} checkpoints done)")
        else:
            records, done = [], 0
    if state is None:
        state = make_scene()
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
        save_snapshot(state, snap_path)
        save_json(rec_path, records)
        config.log(f"    {label or key}: checkpoint {number}/{len(times)} t = {t:.4g} "
                   f"step {state.step} ({time.perf_counter() - t0:.1f} s)")
        if stop is not None and stop(records):
            save_json(done_path, {"stopped_at": t})
            config.log(f"    {label or key}: stopped early at t = {t:.4g} (question answered)")
            break
        if number < len(times) and spent(records, budget_s):
            config.log(f"    {label or key}: paused at t = {t:.4g}: its {budget_s:.4g} s "
                       "budget is spent (a larger budget resumes it here)")
            break
    return records, time.perf_counter() - t0
