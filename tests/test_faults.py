"""Faults at scale, for real: a dask worker killed (SIGKILL) in the middle of an SPH run, the
scheduler lost in the middle of a ledger, a full disk during a checkpoint and during the
ledger write, and two sweeps on one output directory (issue 23).

The cluster is a real ``dask scheduler`` and ``dask worker`` (with its nanny) started as
subprocesses on 127.0.0.1; the ledgers are tiny (``--tiny``: the double ring and the
noisy ring, runs of 40-60 checkpoints and a few seconds).  The full-disk tests inject
``OSError(ENOSPC)`` into the writes, in-process.
"""
import errno
import io
import json
import os
import pathlib
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from test_sweep import masked

from ringtheory import engine, paper, sph
from ringtheory.claims import LedgerConfig

ROOT = pathlib.Path(__file__).resolve().parents[1]
# worker processes and subprocesses must import this checkout of ringtheory
ENV = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
           MPLBACKEND="Agg")
#: two tiny SPH claims: the double ring (six runs of 40 checkpoints) and the noisy ring
CLAIMS = ["ring_onset", "double_ring_2h"]
#: fields of a run's records that are timings (the only ones allowed to differ)
TIMINGS = {"wall", "cpu"}


def _only(ids):
    return [a for cid in ids for a in ("--only", cid)]


def _paper(args, **kw):
    return subprocess.run([sys.executable, "-m", "ringtheory", "paper", *args],
                          capture_output=True, text=True, env=ENV, timeout=400, **kw)


def _ledger(out):
    return json.loads((pathlib.Path(out) / "ledger.json").read_text())["claims"]


def _records(folder):
    return [{k: v for k, v in r.items() if k not in TIMINGS}
            for r in json.loads((folder / "records.json").read_text())]


@pytest.fixture(scope="module")
def serial_reference(tmp_path_factory):
    """The tiny ledger of CLAIMS, serial, as the cluster runs must reproduce it."""
    out = tmp_path_factory.mktemp("serial")
    proc = _paper(["--tiny", "--quiet", *_only(CLAIMS), "--out", str(out)])
    assert proc.returncode == 0, proc.stderr
    return out


# --------------------------------------------------------------------------------------
# a scheduler and a worker as processes
# --------------------------------------------------------------------------------------

def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _kill_group(proc):
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    proc.wait(timeout=30)


class Cluster:
    """``dask scheduler`` and one ``dask worker`` (nanny, one process, one thread)."""

    def __init__(self, tmp_path):
        pytest.importorskip("distributed")
        bindir = pathlib.Path(sys.executable).parent
        self.cli = [str(bindir / "dask")] if (bindir / "dask").exists() else [
            sys.executable, "-m", "distributed.cli.dask_scheduler"]
        self.tmp = tmp_path
        self.port = _free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.logs = []
        # own sessions: a kill of the group takes the nanny and its worker together
        self.scheduler = self._start(["scheduler", "--host", "127.0.0.1", "--port",
                                      str(self.port), "--no-dashboard"], "scheduler.log")
        self.worker = self._start(["worker", self.address, "--nthreads", "1", "--nworkers",
                                   "1", "--no-dashboard", "--local-directory",
                                   str(tmp_path / "w")], "worker.log")
        self.wait_for_worker()

    def _start(self, args, log):
        self.logs.append(fh := open(self.tmp / log, "w"))  # noqa: SIM115 (closed in stop)
        return subprocess.Popen(self.cli + args, env=ENV, stdout=fh, stderr=subprocess.STDOUT,
                                start_new_session=True)

    def wait_for_worker(self, timeout=120):
        from distributed import Client

        deadline = time.time() + timeout
        while True:
            try:
                with Client(self.address, timeout="5s") as c:
                    pids = c.run(os.getpid)
                    if pids:
                        return pids
            except OSError:
                pass
            if time.time() > deadline or self.scheduler.poll() is not None:
                raise RuntimeError("dask scheduler/worker did not start:\n"
                                   + (self.tmp / "scheduler.log").read_text()
                                   + (self.tmp / "worker.log").read_text())
            time.sleep(0.3)

    def stop(self):
        for p in (self.worker, self.scheduler):
            _kill_group(p)
        for fh in self.logs:
            fh.close()


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    yield c
    c.stop()


def _wait_mid_run(runs, proc, lo=3, hi=30, timeout=240):
    """Wait until some run under ``runs`` has between lo and hi checkpoints; return its
    folder and its count (the run is then in the middle: 40-60 checkpoints in all)."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        assert proc.poll() is None, "the ledger ended before the fault could be injected"
        for folder in sorted(runs.glob("*")) if runs.is_dir() else ():
            recs = engine.load_json(folder / "records.json", default=[]) or []
            if lo <= len(recs) <= hi:
                return folder, len(recs)
        time.sleep(0.02)
    raise AssertionError("no run reached the middle in time")


# --------------------------------------------------------------------------------------
# a worker killed in the middle of a run
# --------------------------------------------------------------------------------------

@pytest.mark.slow
def test_killed_worker_mid_run_continues_from_its_checkpoint(cluster, tmp_path,
                                                             serial_reference):
    """SIGKILL the dask worker while it integrates a run: the nanny starts a new one, the
    scheduler gives it the claim again, and the run resumes at its last checkpoint
    (resumes.json says where; its records equal the serial run's, steps included); the
    ledger is the serial one.  ~60 s."""
    from distributed import Client

    out = tmp_path / "d"
    cid = "double_ring_2h"
    proc = subprocess.Popen([sys.executable, "-m", "ringtheory", "paper", "--tiny", "--quiet",
                             "--only", cid, "--out", str(out), "--scheduler", cluster.address],
                            env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        folder, at_kill = _wait_mid_run(out / "runs", proc)
        with Client(cluster.address, timeout="10s") as c:
            [pid] = c.run(os.getpid).values()
        os.kill(pid, signal.SIGKILL)
        stdout, stderr = proc.communicate(timeout=400)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, stderr
    assert cluster.wait_for_worker() and pid not in cluster.wait_for_worker().values()
    # the run went on from a checkpoint, not from t = 0
    resumes = json.loads((folder / engine.RESUMES_FILE).read_text())
    first = resumes[0]
    assert first["checkpoint"] >= at_kill and first["t"] > 0 and first["step"] > 0
    total = len(_records(folder))
    assert first["checkpoint"] < total, "the kill came after the run had finished"
    # bit for bit the serial run: every record, its step count included
    assert _records(folder) == _records(serial_reference / "runs" / folder.name)
    # and the ledger's entry is the serial one
    want = [e for e in _ledger(serial_reference) if e["id"] == cid]
    assert masked(_ledger(out)) == masked(want)


# --------------------------------------------------------------------------------------
# the scheduler lost in the middle, and unreachable
# --------------------------------------------------------------------------------------

@pytest.mark.slow
def test_lost_scheduler_is_one_line_and_a_later_call_resumes(cluster, tmp_path,
                                                             serial_reference):
    """Kill the scheduler (and its worker) while a run is half done: ``ringtheory paper``
    stops with one line and a non-zero exit, writes no ledger, keeps every checkpoint;
    the next call (serial) resumes the half-done run from its checkpoint, reads every
    finished run as it is, and gives the serial ledger.  ~60 s."""
    out = tmp_path / "d"
    proc = subprocess.Popen([sys.executable, "-m", "ringtheory", "paper", "--tiny", "--quiet",
                             *_only(CLAIMS), "--out", str(out), "--scheduler",
                             cluster.address],
                            env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        folder, _ = _wait_mid_run(out / "runs", proc)
        t_lost = time.time()
        _kill_group(cluster.scheduler)
        _kill_group(cluster.worker)   # and its work: the run stops where it is
        stdout, stderr = proc.communicate(timeout=120)
        waited = time.time() - t_lost
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 1, (stdout, stderr)
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in stderr, stderr
    assert "lost the dask scheduler" in lines[0] and cluster.address in lines[0]
    assert "resumes" in lines[0]
    assert waited < 60
    assert not (out / "ledger.json").exists()
    # what was computed is on disk: the half-done run's checkpoint is readable
    recs = _records(folder)
    state = sph.load_snapshot(folder / "state.npz")
    assert 1 <= len(recs) and state.time == pytest.approx(recs[-1]["t"], abs=1e-12)
    done_before = {f.name: (f / "records.json").read_text() for f in (out / "runs").glob("*")
                   if (f / "records.json").is_file()
                   and len(_records(f)) == len(_records(serial_reference / "runs" / f.name))}
    again = _paper(["--tiny", *_only(CLAIMS), "--out", str(out)])
    assert again.returncode == 0, again.stderr
    assert "resuming at t =" in again.stderr
    resumes = json.loads((folder / engine.RESUMES_FILE).read_text())
    assert resumes[0]["checkpoint"] >= len(recs) and resumes[0]["t"] > 0
    # finished runs were read, not rerun (their files untouched)
    assert all((out / "runs" / k / "records.json").read_text() == v
               for k, v in done_before.items())
    assert _records(folder) == _records(serial_reference / "runs" / folder.name)
    assert masked(_ledger(out)) == masked(_ledger(serial_reference))


def test_unreachable_scheduler_is_one_line_and_writes_nothing(tmp_path):
    pytest.importorskip("distributed")
    out = tmp_path / "o"
    proc = _paper(["--only", "period_5.4", "--out", str(out), "--scheduler",
                   f"tcp://127.0.0.1:{_free_port()}"])
    assert proc.returncode == 1
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot reach the dask scheduler" in lines[0], proc.stderr
    assert not (out / "ledger.json").exists() and not (out / "results").exists()


# --------------------------------------------------------------------------------------
# a full disk
# --------------------------------------------------------------------------------------

def _full_disk(monkeypatch, when):
    """Every write whose target ``when(path)`` selects writes half its text and fails
    with ENOSPC, as on a full disk (the temporary file of the atomic writer)."""
    original = pathlib.Path.write_text
    failed = []

    def write_text(self, text, *args, **kw):
        if when(self):
            original(self, text[: len(text) // 2], *args, **kw)
            failed.append(self)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return original(self, text, *args, **kw)

    monkeypatch.setattr(pathlib.Path, "write_text", write_text)
    return failed


TIMES = [0.05, 0.1, 0.15, 0.2]


def _diag(state):
    return {"x0": float(state.positions[0, 0]), "n": state.n}


def _series(tmp_path, key="r"):
    config = LedgerConfig(out=tmp_path, progress=False)
    return engine.checkpointed_series(config, key, lambda: sph.ring(20), TIMES, _diag)


@pytest.fixture(scope="module")
def whole_series(tmp_path_factory):
    recs, _ = _series(tmp_path_factory.mktemp("whole"))
    return [{k: v for k, v in r.items() if k not in TIMINGS} for r in recs]


@pytest.mark.parametrize("which", ["records", "state"])
def test_full_disk_during_a_checkpoint_keeps_the_previous_one(tmp_path, monkeypatch,
                                                              whole_series, which):
    """ENOSPC while checkpoint 3 of 4 is written (its records, or its state): WriteFailed
    names the file, checkpoint 2 stays readable (records and a state at the same time),
    and a later call resumes there and gives the uninterrupted run's records."""
    folder = tmp_path / "runs" / "r"
    calls = {"n": 0}
    if which == "records":
        def when(path):
            if path.name.startswith(".records.json."):
                calls["n"] += 1
                return calls["n"] == 3
            return False

        _full_disk(monkeypatch, when)
    else:
        savez = np.savez

        def failing_savez(file, **arrays):
            calls["n"] += 1
            if calls["n"] == 3:
                pathlib.Path(file).write_bytes(b"PK\x03\x04 half a snapshot")
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            return savez(file, **arrays)

        monkeypatch.setattr(np, "savez", failing_savez)
    with pytest.raises(engine.WriteFailed) as info:
        _series(tmp_path)
    assert info.value.errno == errno.ENOSPC and "No space left" in str(info.value)
    assert str(folder) in str(info.value)
    monkeypatch.undo()
    recs = json.loads((folder / "records.json").read_text())
    assert [r["t"] for r in recs] == TIMES[:2]
    state = sph.load_snapshot(folder / "state.npz")
    # a failed state write leaves checkpoint 2's state; a failed records write comes
    # after its state, which is then checkpoint 3's (the resume records it again)
    assert state.time == pytest.approx(TIMES[1] if which == "state" else TIMES[2], abs=1e-12)
    assert not list(folder.glob(".records.json.*.tmp"))   # the atomic writer cleaned up
    again, _ = _series(tmp_path)
    assert [{k: v for k, v in r.items() if k not in TIMINGS} for r in again] == whole_series
    assert json.loads((folder / engine.RESUMES_FILE).read_text())[0]["checkpoint"] == 2


def test_full_disk_during_the_ledger_write_keeps_the_previous_ledger(tmp_path, monkeypatch,
                                                                     capsys):
    """ENOSPC while ledger.json is written: one line, exit 1, the previous ledger.json
    and ledger.md unchanged and readable, the claim computed meanwhile saved; the next
    call resumes it and writes the new ledger."""
    out = tmp_path / "rep"
    assert paper.main(["--tiny", "--quiet", "--only", "eq7", "--out", str(out)]) == 0
    before = {n: (out / n).read_text() for n in ("ledger.json", "ledger.md")}
    capsys.readouterr()
    failed = _full_disk(monkeypatch, lambda p: p.name.startswith(".ledger.json."))
    rc = paper.main(["--tiny", "--quiet", "--only", "eq7", "--only", "eq5", "--out", str(out)])
    err = capsys.readouterr().err
    monkeypatch.undo()
    assert rc == 1 and failed
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "No space left on device" in lines[0], err
    assert {n: (out / n).read_text() for n in before} == before
    assert [e["id"] for e in json.loads(before["ledger.json"])["claims"]] == ["eq7"]
    assert not list(out.glob(".ledger.json.*"))
    assert (out / "results" / "eq5.json").is_file()
    log = io.StringIO()
    config = LedgerConfig(out=out, progress=True, tiny=True, stream=log, verbose=True)
    claims = paper.run_ledger(config, ["eq7", "eq5"])
    assert "eq5: resumed from saved result" in log.getvalue()
    paper.write_report(claims, config)
    assert [e["id"] for e in _ledger(out)] == ["eq7", "eq5"]


def test_full_disk_during_a_claims_checkpoint_stops_the_ledger(tmp_path, monkeypatch, capsys):
    """A checkpoint that cannot be written is not a verdict: the ledger stops with one
    line (no "not reproduced" entry is saved for the claim), and the claims finished
    before stay saved."""
    out = tmp_path / "rep"
    _full_disk(monkeypatch, lambda p: p.name.startswith(".records.json."))
    rc = paper.main(["--tiny", "--quiet", "--only", "eq7", "--only", "ring_onset", "--out",
                     str(out)])
    err = capsys.readouterr().err
    monkeypatch.undo()
    assert rc == 1 and len(err.strip().splitlines()) == 1 and "No space left" in err, err
    assert (out / "results" / "eq7.json").is_file()
    assert not (out / "results" / "ring_onset.json").exists()
    assert not (out / "ledger.json").exists()


# --------------------------------------------------------------------------------------
# two sweeps on one directory
# --------------------------------------------------------------------------------------

HOLD = """
import sys, time
from ringtheory import engine, sweep
with engine.directory_lock(sys.argv[1], sweep.LOCK_FILE):
    print("held", flush=True)
    time.sleep(60)
"""


def test_a_second_sweep_on_the_same_out_refuses(tmp_path):
    out = tmp_path / "o"
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"scene": "ring", "fixed": {"n": 20}, "t_end": 0.1,
                                "observables": ["ring_width"]}))
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE,
                              text=True, env=ENV)
    try:
        assert holder.stdout.readline().strip() == "held"
        proc = subprocess.run([sys.executable, "-m", "ringtheory", "sweep", str(spec), "--out",
                               str(out)], capture_output=True, text=True, env=ENV, timeout=120)
        assert proc.returncode == 1
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and "in use by process" in lines[0], proc.stderr
        assert f"process {holder.pid}" in lines[0]
        assert not (out / "tasks").exists()   # it computed nothing
    finally:
        holder.kill()
        holder.wait(10)
    # a killed holder leaves no stuck lock
    proc = subprocess.run([sys.executable, "-m", "ringtheory", "sweep", str(spec), "--out",
                           str(out), "--quiet"], capture_output=True, text=True, env=ENV,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
