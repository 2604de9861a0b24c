"""``ringtheory paper``: check every claim of the paper and write a report.

Runs every claim of :data:`ringtheory.claims.REGISTRY` -- the equations via the
theory modules, the printed numbers by arithmetic, the single-ring growth
rates, break-up, double ring and spreading annulus by SPH simulation -- and
writes into the report directory (``--out DIR``, default ``paper_report``) the
ledger, its figures, one result file per claim and the checkpointed runs.

Design notes: ``docs/design/paper.rst``.
"""
from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time
import traceback

from ringtheory import engine
from ringtheory._io import WriteFailed, atomic_write_text
from ringtheory._options import (
    INTERRUPTED,
    add_progress_flags,
    check_writable,
    interrupt_once,
    negative_values,
)
from ringtheory._progress import emit
from ringtheory.claims import (
    LEDGER_FIELDS,
    LEDGER_FLAGS,
    REGISTRY,
    Claim,
    LedgerConfig,
    failed_claim,
    get_claim_function,
    jsonable,
)

__all__ = ["CANNOT_FAIL", "LEDGER_SCHEMA", "compute_claim", "ledger_document", "ledger_meta",
           "kept", "main", "report_claims", "result_digest", "run_ledger", "source_digest",
           "summary_counts", "write_report"]

#: the JSON Schema of ``ledger.json`` (package data; the tests validate every ledger they
#: write against it)
LEDGER_SCHEMA = pathlib.Path(__file__).with_name("ledger.schema.json")
#: the code units, in words, as ``meta["units"]`` records them (``ringtheory.model``)
CODE_UNITS = {
    "G M": 1,
    "length": "code length: the paper's dimensionless radius (the ring at 0.9, the annulus "
              "from r1 = 0.80 to r2 = 0.90)",
    "time": "code time: a rotation period at radius r is 2 pi r^1.5 / sqrt(G M) "
            "(5.4 at r = 0.9)",
}
#: the libraries whose versions ``meta["versions"]`` records, beside Python
LIBRARIES = ("numpy", "scipy", "sympy", "mpmath")
#: the summary's count of confirmations by a rule that cannot fail at its tolerance
#: (:attr:`ringtheory.claims.Claim.cannot_fail`), which are not counted as confirmed
CANNOT_FAIL = "cannot fail"


def summary_counts(claims):
    """``{verdict: count, "cannot fail": count, "error": count}``: each verdict's claims,
    zeros included, except that a confirmation by a rule that cannot fail at its tolerance
    (``falsifiable`` False) counts under ``"cannot fail"``, not under ``"confirmed"``; a
    claim whose computation raised counts under ``"error"`` (no verdict, and outside the
    falsifiability counts).

    Examples
    --------
    >>> from ringtheory.claims import Claim
    >>> from ringtheory.paper import summary_counts
    >>> def claim(verdict, falsifiable):
    ...     return Claim("x", "c", "p", "t", verdict, "e", falsifiable=falsifiable)
    >>> summary_counts([claim("confirmed", True), claim("confirmed", False),
    ...                 claim("not reproduced", True), claim("error", None)])
    {'confirmed': 1, 'corrected': 0, 'not reproduced': 1, 'cannot fail': 1, 'error': 1}
    """
    from ringtheory._report import ERROR, VERDICTS

    counts = {v: 0 for v in VERDICTS}
    counts[CANNOT_FAIL] = 0
    counts[ERROR] = 0
    for c in claims:
        counts[CANNOT_FAIL if c.cannot_fail else c.verdict] += 1
    return counts


def _summary_text(claims, zeros=False):
    """The summary in words: each verdict's count (confirmations by a rule that cannot
    fail apart, with their ids; errors counted, outside the falsifiability counts), and
    how many rules cannot fail."""
    from ringtheory._report import ERROR

    counts = summary_counts(claims)
    shown = [f"{n} {v}" for v, n in counts.items() if v != CANNOT_FAIL and (zeros or n)]
    text = ", ".join(shown) if shown else "no claims"
    ids = [c.id for c in claims if c.cannot_fail]
    if ids:
        text += (f"; {len(ids)} more confirmed by a rule that cannot fail at its tolerance, "
                 f"not counted among the confirmations ({', '.join(ids)})")
    else:
        text += "; no rule that cannot fail at its tolerance"
    unassessed = [c.id for c in claims if c.falsifiable is None and c.verdict != ERROR]
    if unassessed:
        text += (f"; {len(unassessed)} without a declared mutation ({', '.join(unassessed)})")
    return text



def _result_path(config, claim_id):
    path = config.out / "results"
    path.mkdir(parents=True, exist_ok=True)
    return path / f"{claim_id}.json"


def _stored_form(claim):
    """The claim as the result file holds it (JSON types only, NaN as null)."""
    d = claim.as_dict()
    d["data"] = jsonable(d.get("data") or {})
    return json.loads(json.dumps(d, default=str, allow_nan=False))


def result_digest(claim_dict, claim_id, mode):
    """sha256 of a stored claim together with its inputs: id, mode, toolkit version.

    A result file whose claim no longer matches its digest was edited or damaged
    after it was written; the ledger then recomputes the claim rather than trust it.
    (An integrity check against accidents and hand edits, not a signature.)  It is the
    run engine's one stamp, :func:`ringtheory.engine.digest`, of
    ``{"id", "mode", "version", "claim"}`` (the same value as before the engine).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.paper import compute_claim, result_digest
    >>> stored = compute_claim("eq7", tiny=True, out=tempfile.mkdtemp())["claim"]
    >>> digest = result_digest(stored, "eq7", "tiny")
    >>> len(digest), digest == result_digest(stored, "eq7", "quick")   # the mode is an input
    (64, False)
    """
    from ringtheory import __version__

    return engine.digest({"id": claim_id, "mode": mode, "version": __version__,
                          "claim": claim_dict})


def _load_saved(config, claim_id):
    """``(claim, None)`` for a sound saved result, else ``(None, why it is not used)``.

    ``why`` is None when there is simply nothing usable to resume (no file, a
    failed attempt, another mode); a string when the file is unusable and the
    log should say so (damaged, edited, not a result).
    """
    path = _result_path(config, claim_id)
    if not path.exists():
        return None, None
    if not path.is_file():
        return None, f"{path} is not a file"
    try:
        saved = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        return None, f"{path} is damaged ({type(exc).__name__})"
    if not isinstance(saved, dict) or not isinstance(saved.get("claim"), dict):
        return None, f"{path} holds no result entry (expected an object with a 'claim')"
    if saved.get("mode") != config.mode:
        return None, None
    if saved.get("error"):
        return None, f"its last attempt ended in an error ({path} holds the traceback)"
    if saved.get("incomplete"):
        return None, f"{path} was computed from runs the run budget paused"
    stored = saved["claim"]
    if saved.get("digest") != result_digest(stored, claim_id, config.mode):
        return None, (f"{path} does not match its digest (edited by hand, damaged, or from "
                      "another toolkit version)")
    if stored.get("id") != claim_id:
        return None, f"{path} holds claim {stored.get('id')!r}, not {claim_id!r}"
    # the file is named by the claim and its digest covers id, mode and version only: the
    # stop rules of the runs it read (in its digested data) say which claims_stop made it
    from ringtheory.experiments.annulus import claims_stop_of

    used = claims_stop_of((stored.get("data") or {}).get("series"))
    if used is not None and used != config.claims_stop:
        return None, (f"{path} was computed with the claims' stop rule "
                      f"{'on' if used else 'off'}, this ledger has it "
                      f"{'on' if config.claims_stop else 'off'}")
    missing = [f for f in LEDGER_FIELDS if not isinstance(stored.get(f), str)]
    if missing:
        return None, f"{path} lacks the field(s) {missing}"
    if any(f not in stored for f in LEDGER_FLAGS):
        return None, f"{path} was saved before the claims recorded whether they can fail"
    try:
        return Claim.from_dict(stored), None
    except (TypeError, ValueError) as exc:
        return None, f"{path} holds no valid claim ({exc})"


def _save(config, claim, seconds, error=False, engine="serial", traceback_text=""):
    stored = _stored_form(claim)
    # a claim read from runs the budget paused is kept for the report, not for resuming
    incomplete = bool((claim.data or {}).get("incomplete_runs"))
    payload = {"mode": config.mode, "seconds": seconds, "error": error,
               "incomplete": incomplete, "engine": engine,
               "digest": result_digest(stored, claim.id, config.mode), "claim": stored}
    if error:
        payload["traceback"] = traceback_text
    atomic_write_text(_result_path(config, claim.id), json.dumps(payload, indent=2))


def _compute(config, cid):
    """Run one claim; ``(claim, traceback)``: a claim that raises becomes an ``error``
    entry (:func:`ringtheory.claims.failed_claim`) whose evidence is the exception, with
    its formatted traceback ("" for a claim that ran) for the result file."""
    try:
        return get_claim_function(cid)(config), ""
    except WriteFailed:
        raise  # the disk failed, not the claim: the ledger stops, what it wrote stays
    except ImportError as exc:
        # a piece of the toolkit is absent: say so, and retry on resume
        return (failed_claim(cid, f"could not run: a toolkit module is missing ({exc})."),
                traceback.format_exc())
    except Exception as exc:  # report the failure honestly, keep going
        return (failed_claim(cid, f"the computation raised {type(exc).__name__}: {exc}"),
                traceback.format_exc())


def _clip(text, width):
    """``text`` on one line, cut to ``width`` characters with an ellipsis when longer."""
    line = " ".join(str(text).split())
    return line if len(line) <= width else line[:width - 1] + "\u2026"


def _reason(claim):
    """The one-line reason of an ``error`` entry, for the console."""
    return _clip(claim.evidence, 160)


def compute_claim(claim_id, full=False, tiny=False, out="paper_report", run_budget_s=None,
                  claims_stop=None):
    """One claim on a dask worker: the task function of the distributed ledger.

    Builds its own :class:`LedgerConfig` (no stream: it does not pickle, and the
    client shows the progress; ``claims_stop`` None: the configuration's default, from
    the environment of the process it runs in, so :func:`run_ledger` passes the ledger's
    own) with the executor of a task
    (:func:`ringtheory.engine.task_executor`): on a worker each SPH run becomes a
    cluster task of its own, elsewhere it is integrated here.

    Returns
    -------
    dict
        ``claim`` (as the result file stores it), ``error`` (bool: the claim raised, its
        verdict is ``error``) and ``traceback`` ("" unless it raised).

    Raises
    ------
    ringtheory._io.WriteFailed
        A checkpoint or result could not be written.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.paper import compute_claim
    >>> result = compute_claim("eq7", tiny=True, out=tempfile.mkdtemp())
    >>> result["error"], result["claim"]["verdict"]
    (False, 'confirmed')
    """
    # (a fresh config has an empty in-process analysis cache: a long-lived worker
    # never serves a previous ledger's analysis of runs deleted or changed since)
    switch = {} if claims_stop is None else {"claims_stop": claims_stop}
    config = LedgerConfig(full=full, out=pathlib.Path(out), progress=False, tiny=tiny,
                          run_budget_s=run_budget_s, executor=engine.task_executor(), **switch)
    claim, tb = _compute(config, claim_id)
    return {"claim": _stored_form(claim), "error": bool(tb), "traceback": tb}


def _verdict_line(config, claim):
    """How a claim's closing line is printed: always for an ``error``, else only with
    ``--verbose`` (the progress line counts the claims)."""
    from ringtheory._report import ERROR

    return config.log if claim.verdict == ERROR else config.detail


def run_ledger(config, ids=None, *, fresh=False, executor=None, recomputed=None):
    """Compute (or load) every claim; return the list of :class:`Claim`.

    Parameters
    ----------
    config : ringtheory.claims.LedgerConfig
    ids : sequence of str, optional
        Only these claim ids (default: all of :data:`REGISTRY`); repeats are dropped.
    fresh : bool
        Ignore saved claim results in ``config.out/results`` (the SPH runs
        checkpointed in ``config.out/runs`` are still reused).
    executor : ringtheory.engine.SerialExecutor or ClusterExecutor, optional
        Where the claims run (:func:`ringtheory.engine.open_executor`); default
        ``config.executor``, else serially in this process.  On a cluster each claim is
        a task (:func:`compute_claim`) and ``config.out`` must be on a filesystem every
        worker sees.  ``executor.description`` is stored in each result file.
    recomputed : list, optional
        When given, the ids of the claims computed in this call (not resumed) are
        appended to it, in order.

    A claim's saved result (``config.out/results/<id>.json``) is resumed when it was
    computed in ``config.mode`` by this toolkit version (its digest), finished, from runs
    the budget did not pause, and -- for the claims that read the long annulus runs,
    ``fig1`` and ``inner_edge_onset`` -- with ``config.claims_stop`` (told by the stop
    rules of its ``data["series"]``, :func:`ringtheory.experiments.annulus.claims_stop_of`);
    otherwise it is recomputed and the log says why.

    Progress goes to ``config.stream``: a line per claim, and the ledger's one
    progress line (:class:`ringtheory.engine.LedgerProgress`: claims done of total,
    runs in flight, the estimate of the time left).

    Raises
    ------
    ringtheory.engine.EngineUnavailable
        The cluster's scheduler was lost (the claims finished before stay saved).
    ringtheory._io.WriteFailed
        A result or checkpoint could not be written (a full disk).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.paper import run_ledger
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> [(c.id, c.verdict) for c in run_ledger(config, ["eq7"])]
    [('eq7', 'confirmed')]
    >>> sorted(p.name for p in config.out.iterdir())       # the resume state
    ['results']
    """
    known = [cid for cid, *_ in REGISTRY]
    ids = known if ids is None else list(dict.fromkeys(ids))
    for cid in ids:
        if cid not in known:
            from ringtheory._options import did_you_mean

            raise ValueError(f"ids must name registered claims: {cid!r} is not one"
                             f"{did_you_mean(cid, known)}; the claims: {', '.join(known)}")
    executor = executor or getattr(config, "executor", None) or engine.SerialExecutor()
    where = executor.description
    config.out.mkdir(parents=True, exist_ok=True)
    if fresh:
        config.clear_cache()  # in-process analysis shared between claims (annulus runs)
    found = {}
    t_all = time.perf_counter()
    bar = engine.LedgerProgress(len(ids), executor, runs_dir=config.out / "runs",
                                enabled=config.progress, stream=config.stream,
                                verbose=config.verbose)
    todo = []
    for number, cid in enumerate(ids, 1):
        saved, why = (None, None) if fresh else _load_saved(config, cid)
        if saved is not None:
            config.detail(f"[{number}/{len(ids)}] {cid}: resumed from saved result ({saved.verdict})")
            found[cid] = saved
            bar.done += 1
            continue
        if why:
            config.log(f"[{number}/{len(ids)}] {cid}: saved result not used: {why}; recomputing")
        todo.append((number, cid))
    if recomputed is not None:
        recomputed.extend(cid for _, cid in todo)
    bar.show(force=True)
    if executor.client is None:
        previous = getattr(config, "executor", None)
        config.executor = executor  # the claims' runs go through it
        listeners = getattr(executor, "listeners", [])
        listeners.append(bar.show)
        try:
            for number, cid in todo:
                config.detail(f"[{number}/{len(ids)}] {cid}: computing ({config.mode}) ...")
                bar.started()
                t0 = time.perf_counter()
                claim, tb = _compute(config, cid)
                seconds = time.perf_counter() - t0
                _save(config, claim, seconds, error=bool(tb), engine=where, traceback_text=tb)
                _verdict_line(config, claim)(f"[{number}/{len(ids)}] {cid}: {claim.verdict} "
                                             f"({seconds:.1f} s)")
                found[cid] = claim
                bar.finished(seconds)
        finally:
            listeners.remove(bar.show)
            config.executor = previous
    elif todo:
        config.detail(f"ledger: {len(todo)} claims on {where} ({config.mode}) ...")
        tasks = [engine.Task(key=cid, func=compute_claim,
                             kwargs={"claim_id": cid, "full": config.full, "tiny": config.tiny,
                                     "out": str(config.out.resolve()),
                                     "run_budget_s": config.run_budget_s,
                                     "claims_stop": config.claims_stop}) for _, cid in todo]
        numbers = {cid: number for number, cid in todo}
        unfinished = [len(todo)]
        for _ in range(min(bar.slots, len(todo))):   # one claim per worker thread at a time
            bar.started()

        def arrived(task, res):
            cid = task.key
            if res.ok:
                claim, error = Claim.from_dict(res.value["claim"]), res.value["error"]
                tb = res.value.get("traceback", "")
            elif res.error.startswith(f"{WriteFailed.__name__}:"):
                raise WriteFailed(res.error)  # a full disk on the worker: stop, keep the rest
            else:  # the engine lost the task: an honest entry, retried on resume
                claim = failed_claim(cid, f"the task failed on the cluster: {res.error}")
                error, tb = True, res.traceback
            _save(config, claim, res.seconds, error=error, engine=where, traceback_text=tb)
            _verdict_line(config, claim)(f"[{numbers[cid]}/{len(ids)}] {cid}: "
                                         f"{claim.verdict} ({res.seconds:.1f} s on "
                                         f"{res.worker or 'the cluster'})")
            found[cid] = claim
            unfinished[0] -= 1
            bar.finished(res.seconds)
            if bar.running < min(bar.slots, unfinished[0]):
                bar.started()   # the thread it freed takes the next claim

        engine.run_tasks(tasks, executor, progress=False, on_result=arrived, label="ledger",
                         heartbeat=bar.show)
    claims = [found[cid] for cid in ids]
    bar.close()
    config.log(f"ledger: {len(claims)} claims in {time.perf_counter() - t_all:.1f} s ({where})")
    return claims


def report_claims(config, claims):
    """Every claim the report directory holds: ``claims`` (just computed or resumed) and,
    in the registry's order, the saved result of each other registered claim in
    ``config.mode`` -- so a ``--only`` call adds to a report and never shrinks it.

    A saved result is used when :func:`run_ledger` would resume it, or when it is the
    ``error`` entry of a failed attempt (the report shows the failure); a result of
    another mode, damaged or edited, is left out.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.paper import report_claims, run_ledger
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> _ = run_ledger(config, ["eq7", "eq8"])
    >>> [c.id for c in report_claims(config, run_ledger(config, ["eq8"]))]
    ['eq7', 'eq8']
    """
    have = {c.id: c for c in claims}
    out = []
    for cid, *_ in REGISTRY:
        if cid in have:
            out.append(have[cid])
            continue
        saved, _ = _load_saved(config, cid)
        if saved is None:
            saved = _saved_error(config, cid)
        if saved is not None:
            out.append(saved)
    return out


def _saved_traceback(config, cid):
    try:
        return json.loads(_result_path(config, cid).read_text()).get("traceback", "")
    except (OSError, ValueError, AttributeError):
        return ""


def _saved_error(config, cid):
    """The ``error`` entry a failed attempt in ``config.mode`` saved, else None."""
    try:
        saved = json.loads(_result_path(config, cid).read_text())
        if saved.get("mode") == config.mode and saved.get("error"):
            claim = Claim.from_dict(saved["claim"])
            return claim if claim.id == cid else None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, AttributeError, TypeError,
            ValueError, KeyError):
        pass
    return None


def _md_escape(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def _git_commit():
    """``(commit, dirty)`` of the git checkout holding this package's source, else
    ``(None, None)``: an installed copy (its folder is not the top of a work tree), no
    git on the machine, or any failure of git never stops a report."""
    import subprocess

    root = pathlib.Path(__file__).resolve().parent.parent

    def git(*args):
        return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True,
                              timeout=10, check=True).stdout.strip()

    try:
        # the package's own tree, not a repository that merely contains an install of it
        if pathlib.Path(git("rev-parse", "--show-toplevel")).resolve() != root:
            return None, None
        commit = git("rev-parse", "HEAD")
        dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    except (OSError, subprocess.SubprocessError, ValueError):
        return None, None
    return commit or None, dirty


def source_digest():
    """``"sha256:<hex>"`` of the package's own source: every ``.py`` and ``.json`` file
    under the installed ``ringtheory`` folder, by relative path and content, in path
    order.  It names the code that wrote a ledger however the package was installed
    (``pip install .`` from a clone has no git commit), and equals the digest of the
    checkout it came from.

    Examples
    --------
    >>> from ringtheory.paper import source_digest
    >>> d = source_digest()
    >>> d.startswith("sha256:"), len(d)
    (True, 71)
    """
    import hashlib

    root = pathlib.Path(__file__).resolve().parent
    h = hashlib.sha256()
    files = sorted(p for p in root.rglob("*") if p.suffix in (".py", ".json") and p.is_file()
                   and "__pycache__" not in p.parts)
    for p in files:
        h.update(p.relative_to(root).as_posix().encode() + b"\0")
        h.update(p.read_bytes() + b"\0")
    return "sha256:" + h.hexdigest()


def ledger_meta(claims, config, engine="serial"):
    """The ``meta`` block of ``ledger.json``: what produced the ledger, and its verdicts.

    ``version`` (``ringtheory.__version__``), ``source_digest`` (:func:`source_digest`,
    there however the package was installed), ``git_commit`` and ``git_dirty`` (tracked
    files changed since that commit; both null outside a git checkout of the package),
    ``mode`` (quick / full / tiny), ``engine`` (as ``ledger.md`` records it: "serial",
    "dask LocalCluster, N worker processes", "dask scheduler ADDR"), ``date`` (UTC, ISO
    8601, to the second), ``versions`` (Python and :data:`LIBRARIES`), ``units``
    (:data:`CODE_UNITS`) and ``summary`` (:func:`summary_counts`: the count of each
    verdict, zeros included, confirmations by a rule that cannot fail counted apart).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.paper import ledger_meta, run_ledger
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> meta = ledger_meta(run_ledger(config, ["eq7"]), config)
    >>> meta["mode"], meta["engine"]
    ('tiny', 'serial')
    >>> sorted(meta)            # doctest: +NORMALIZE_WHITESPACE
    ['date', 'engine', 'git_commit', 'git_dirty', 'mode', 'source_digest', 'summary', 'units',
     'version', 'versions']
    """
    import datetime
    import importlib.metadata
    import platform

    from ringtheory import __version__

    versions = {"python": platform.python_version()}
    for lib in LIBRARIES:
        try:
            versions[lib] = importlib.metadata.version(lib)
        except importlib.metadata.PackageNotFoundError:
            versions[lib] = None
    commit, dirty = _git_commit()
    return {
        "version": __version__,
        "source_digest": source_digest(),
        "git_commit": commit,
        "git_dirty": dirty,
        "mode": config.mode,
        "engine": engine,
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "versions": versions,
        "units": dict(CODE_UNITS),
        "summary": summary_counts(claims),
    }


def ledger_document(claims, config, engine="serial"):
    """``ledger.json`` as a document: ``{"meta": ledger_meta(...), "claims": [entries]}``.

    Each entry is :meth:`Claim.ledger_entry` (the six text fields, and ``data``); the
    claims are the same whichever engine ran them but for timings, ``meta`` says which
    did.  The form is :data:`LEDGER_SCHEMA`.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.paper import ledger_document, run_ledger
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> doc = ledger_document(run_ledger(config, ["eq7"]), config)
    >>> sorted(doc), [c["verdict"] for c in doc["claims"]]
    (['claims', 'meta'], ['confirmed'])
    """
    return {"meta": ledger_meta(claims, config, engine),
            "claims": [c.ledger_entry() for c in claims]}


def _md_meta(meta, config, claims):
    versions = ", ".join(f"{k} {v}" for k, v in meta["versions"].items())
    commit = ("not a git checkout" if meta["git_commit"] is None else
              f"git {meta['git_commit']}" + (" (with uncommitted changes)"
                                             if meta["git_dirty"] else ""))
    commit += f"; source {meta['source_digest']}"
    units = meta["units"]
    return [
        f"Mode: **{meta['mode']}** (`ringtheory paper{' --full' if config.full else ''}`). "
        f"Code units G M = {units['G M']}; {units['length']}; {units['time']}.",
        "",
        f"Engine: {meta['engine']}.",
        "",
        f"ringtheory {meta['version']} ({commit}); {versions}. Written {meta['date']}.",
        "",
        "Summary: " + _summary_text(claims, zeros=True),
    ]


def _flag_word(falsifiable, verdict=None):
    from ringtheory._report import ERROR

    if verdict == ERROR:
        return "null (not assessed: the computation raised)"
    return {True: "true", False: "**false** (cannot fail at this tolerance)",
            None: "null (no mutation declared)"}[falsifiable]


def write_report(claims, config, engine="serial"):
    """Write ``ledger.json`` and ``ledger.md`` into ``config.out``; return their paths.

    Both come from one document, :func:`ledger_document`: ``ledger.json`` is it (strict
    JSON), ``ledger.md`` renders its ``meta`` (mode, units, ``engine`` -- what computed
    the claims: "serial", "dask LocalCluster, N worker processes", "dask scheduler ADDR"
    --, versions, date, summary) at its top and then its claims.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.paper import run_ledger, write_report
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> json_path, md_path = write_report(run_ledger(config, ["eq7"]), config)
    >>> json_path.name, md_path.name
    ('ledger.json', 'ledger.md')
    """
    doc = ledger_document(claims, config, engine)
    json_path = config.out / "ledger.json"
    atomic_write_text(json_path, json.dumps(doc, indent=1, allow_nan=False))
    lines = ["# Claims ledger: Maddison, Murray & Monaghan (1995)", "",
             *_md_meta(doc["meta"], config, claims), "",
             "| id | claim | paper | toolkit | verdict |",
             "|---|---|---|---|---|"]
    for e in doc["claims"]:
        lines.append(f"| {e['id']} | {_md_escape(e['claim'])} | {_md_escape(e['paper_value'])} | "
                     f"{_md_escape(e['toolkit_value'])} | **{e['verdict']}** |")
    lines += ["", "## Falsifiability", "",
              "Whether each rule can fail: its verdict under the stated mutations of its "
              "input, the changes under which the paper would be wrong (on the claim's own "
              "evidence when it is confirmed; else on made-up input where the paper holds). "
              "A confirmation by a rule that survives every mutation cannot fail at its "
              "tolerance and is not counted among the confirmations.", "",
              "| id | verdict | falsifiable | mutation |", "|---|---|---|---|"]
    for e in doc["claims"]:
        lines.append(f"| {e['id']} | {e['verdict']} | {_flag_word(e['falsifiable'], e['verdict'])} | "
                     f"{_md_escape(e['mutation'])} |")
    lines.append("")
    for e, c in zip(doc["claims"], claims):
        lines += [f"## {e['id']}: {e['claim']}", "",
                  f"- paper: {e['paper_value']}", f"- toolkit: {e['toolkit_value']}",
                  f"- verdict: **{e['verdict']}**",
                  f"- falsifiable: {_flag_word(e['falsifiable'], e['verdict'])}; mutation: {e['mutation']}",
                  "", e["evidence"], ""]
        for fig in c.figures:
            lines += [f"![{e['id']}]({fig})", ""]
    md_path = config.out / "ledger.md"
    atomic_write_text(md_path, "\n".join(lines))
    return json_path, md_path


def _summary(claims):
    width = max((len(c.id) for c in claims), default=4)
    lines = [f"{c.id:<{width}}  {c.verdict:<15} "
             + ("[cannot fail] " if c.cannot_fail else "") + _clip(c.toolkit_value, 90)
             for c in claims]
    lines.append("summary: " + _summary_text(claims))
    return "\n".join(lines)


def _fail(message, code=1):
    print(f"ringtheory paper: {message}", file=sys.stderr)
    return code


#: the file in the report directory that one ``ringtheory paper`` process holds locked
LOCK_FILE = ".ringtheory-paper.lock"


class ReportBusy(engine.DirectoryBusy):
    """Another ``ringtheory paper`` process is writing into the same report directory."""


def report_lock(out):
    """Hold ``out/.ringtheory-paper.lock`` for the length of a ledger run.

    :func:`ringtheory.engine.directory_lock`: an advisory ``fcntl.flock`` on the open
    file, which the kernel releases when the process ends in any way (a kill
    included), so a dead process never leaves it stuck; it records the holder's pid,
    host and start time for the message of the process that is refused.

    Raises
    ------
    ReportBusy
        When another process holds it.
    """
    return engine.directory_lock(out, LOCK_FILE, error=ReportBusy)


#: ``ringtheory paper --help``'s text: plain, short; the module docstring (the docs' page)
#: has the rest, and measured run times live in ``benchmarks/`` and the README
HELP_TEXT = """Check every claim of the paper; write ledger.json, ledger.md, the figures,
results/ and runs/ into DIR. Rerun with the same DIR to resume; --only ID recomputes
those claims and rewrites the report from every result in DIR. A claim that raises is
entered as 'error' and the command exits 1."""


def kept(out):
    """``(claims, runs)`` kept in the report directory ``out``: the saved claim results,
    and the run folders with at least one checkpoint recorded.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.paper import kept
    >>> kept(tempfile.mkdtemp())
    (0, 0)
    """
    out = pathlib.Path(out)
    results, runs = out / "results", out / "runs"
    claims = len(list(results.glob("*.json"))) if results.is_dir() else 0
    folders = sum(1 for d in runs.iterdir() if (d / "records.json").is_file()) \
        if runs.is_dir() else 0
    return claims, folders


def main(argv=None):
    """``ringtheory paper [--full] [--out DIR] [--only ID] ...``: the ledger and its report.

    Returns the exit code: 0 when the report was written and every claim has a verdict;
    130 when Ctrl-C stopped it (one line says what was kept; the same command resumes);
    1 when a claim's computation raised (its verdict is ``error``; the report is written,
    the console names each with a one-line reason, and ``results/<id>.json`` holds the
    traceback) or the report could not be written.

    Examples
    --------
    >>> import os, tempfile
    >>> from ringtheory.paper import main
    >>> out = tempfile.mkdtemp()
    >>> main(["--only", "eq7", "--out", out, "--quiet"])     # doctest: +ELLIPSIS
    eq7  confirmed ...
    summary: 1 confirmed; no rule that cannot fail at its tolerance
    engine: serial
    recomputed: all 1 claims asked for
    report: ...ledger.md and ...ledger.json
    0
    >>> sorted(os.listdir(out))          # the lock file stays; its flock went with the process
    ['.ringtheory-paper.lock', 'ledger.json', 'ledger.md', 'results']
    """
    parser = argparse.ArgumentParser(prog="ringtheory paper", description=HELP_TEXT,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--full", action="store_true",
                        help="paper resolution: the annulus at 7, 11, 21 and 41 rings over the "
                             "whole run (hours; not part of the tests); default: quick "
                             "reduced runs (minutes)")
    parser.add_argument("--out", default="paper_report", metavar="DIR",
                        help="report directory (default: paper_report); reuse it to resume")
    parser.add_argument("--only", action="append", metavar="ID",
                        help="compute only this claim id (repeatable)")
    parser.add_argument("--fresh", action="store_true",
                        help="recompute every claim, ignoring saved results (the SPH runs "
                             "in DIR/runs are reused)")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int, metavar="N",
                       help="N local dask worker processes (the distributed extra)")
    group.add_argument("--scheduler", metavar="ADDR",
                       help="compute the claims on a running dask scheduler, tcp://HOST:PORT; "
                            "DIR must be on a filesystem the workers share")
    parser.add_argument("--run-budget", type=float, metavar="HOURS",
                        help="pause each long annulus run at HOURS of integration time "
                             "(resumable with a larger budget); default: no cap")
    add_progress_flags(parser)
    parser.add_argument("--tiny", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(negative_values(sys.argv[1:] if argv is None else argv))
    if args.workers is not None and args.workers < 1:
        parser.error(f"--workers must be a positive integer, got {args.workers}")
    out = pathlib.Path(args.out)
    if out.exists() and not out.is_dir():
        return _fail(f"--out {str(out)!r} is an existing file, not a directory")
    for name in ("ledger.json", "ledger.md"):
        if (out / name).is_dir():
            return _fail(f"cannot write the report: {str(out / name)!r} is a directory")
    try:      # before any claim is computed
        check_writable(out, "--out", kind="dir")
    except ValueError as exc:
        return _fail(str(exc))
    budget_s = None
    if args.run_budget is not None:
        from ringtheory._validation import positive_scalar

        try:  # the one positivity check, named after the option
            budget_s = 3600.0 * positive_scalar(args.run_budget, "--run-budget (hours)")
        except ValueError as exc:
            parser.error(str(exc))
    config = LedgerConfig(full=args.full, out=out, progress=not args.quiet, tiny=args.tiny,
                          run_budget_s=budget_s, verbose=args.verbose)
    try:
        with interrupt_once(), report_lock(out), \
                engine.open_executor(args.workers, args.scheduler) as executor:
            where = executor.description
            recomputed = []
            claims = run_ledger(config, args.only, fresh=args.fresh, executor=executor,
                                recomputed=recomputed)
            # --only adds to the report: ledger.json / .md hold every result in DIR
            report = report_claims(config, claims) if args.only else claims
            json_path, md_path = write_report(report, config, engine=where)
    except KeyboardInterrupt:
        # every result and checkpoint is replaced whole, so what is on disk is whole
        claims_kept, runs_kept = kept(out)
        emit(f"ringtheory paper: interrupted: {claims_kept} claims and {runs_kept} runs kept "
             f"in {out}; run the same command to resume", sys.stderr)
        return INTERRUPTED
    except ReportBusy as exc:
        return _fail(str(exc))
    except ValueError as exc:
        parser.error(str(exc))
    except engine.EngineUnavailable as exc:
        flag = "--workers" if args.workers is not None else "--scheduler"
        return _fail(f"{flag} {exc}" if exc.args[0] == engine.MISSING_EXTRA else str(exc))
    except OSError as exc:
        # a full disk included: every file is replaced whole, so the previous ledger and
        # the finished claims and checkpoints stay readable, and the same command resumes
        return _fail(f"cannot write the report into {str(out)!r}: {exc}")
    print(_summary(claims))
    print(f"engine: {where}")
    if recomputed and len(recomputed) == len(claims):
        print(f"recomputed: all {len(claims)} claims asked for")
    else:
        names = ", ".join(recomputed[:8]) + (", \u2026" if len(recomputed) > 8 else "")
        print(f"recomputed: {names or 'none'} ({len(recomputed)} of {len(claims)} asked "
              f"for; the rest resumed from {config.out / 'results'})")
    if len(report) != len(claims):
        print(f"report: {len(report)} claims, {len(report) - len(claims)} of them from earlier "
              "calls in the same directory")
    print(f"report: {md_path} and {json_path}")
    from ringtheory._report import ERROR

    failed = [c for c in claims if c.verdict == ERROR]
    for c in failed:
        print(f"ringtheory paper: {c.id}: error: {_reason(c)} (traceback in "
              f"{_result_path(config, c.id)})", file=sys.stderr)
        if args.verbose:
            print(_saved_traceback(config, c.id), file=sys.stderr)
    return 1 if failed else 0
