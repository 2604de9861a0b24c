"""Ctrl-C (issue 33 target 4): SIGINT to a real ``ringtheory paper`` process, serial and
with ``--workers 2``, stops it within 10 s with exit code 130, one line that says what was
kept and how to resume, no traceback and no process left behind; the same command then
resumes from what was kept.  Also ``ringtheory simulate``."""
import json
import os
import pathlib
import re
import signal
import subprocess
import sys
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
ENV = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
           MPLBACKEND="Agg")
#: claims with checkpointed SPH runs (the tiny mode: seconds each)
IDS = ["ring_onset", "double_ring_2h", "fig1", "inner_edge_onset", "eq7"]
KEPT = re.compile(r"ringtheory paper: interrupted: (\d+) claims and (\d+) runs kept in "
                  r"(\S+); run the same command to resume")
#: the brief's bound on the time from SIGINT to the process's end
STOP_S = 10.0


def _argv(out, *extra):
    return [sys.executable, "-m", "ringtheory", "paper", "--tiny", "--out", str(out),
            *[a for cid in IDS for a in ("--only", cid)], *extra]


def _checkpointed(out):
    runs = out / "runs"
    return sorted(runs.glob("*/records.json")) if runs.is_dir() else []


def _alive(pgid):
    """Processes of the group ``pgid`` that still run (zombies are not running)."""
    ps = subprocess.run(["ps", "-eo", "pid=,pgid=,stat="], capture_output=True, text=True)
    return [line for line in ps.stdout.splitlines()
            if int(line.split()[1]) == pgid and not line.split()[2].startswith("Z")]


def _interrupt(out, *extra, wait_s=300.0):
    """Start the ledger, SIGINT it once a run has a checkpoint; (process, seconds to stop,
    records kept per run)."""
    proc = subprocess.Popen(_argv(out, *extra), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=ENV, start_new_session=True)
    t_end = time.monotonic() + wait_s
    while not _checkpointed(out) and proc.poll() is None and time.monotonic() < t_end:
        time.sleep(0.1)
    assert proc.poll() is None, "the ledger ended before a run wrote a checkpoint"
    assert _checkpointed(out), "no checkpoint in time"
    time.sleep(0.5)
    os.kill(proc.pid, signal.SIGINT)
    t0 = time.monotonic()
    try:
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    stopped = time.monotonic() - t0
    kept = {p.parent.name: json.loads(p.read_text()) for p in _checkpointed(out)}
    # give the kernel a moment to reap; then nothing of the group may run
    for _ in range(20):
        if not _alive(proc.pid):
            break
        time.sleep(0.25)
    assert not _alive(proc.pid), _alive(proc.pid)
    return proc, stdout, stderr, stopped, kept


def _check(out, extra=()):
    proc, stdout, stderr, stopped, kept = _interrupt(out, *extra)
    assert proc.returncode == 130, stderr
    assert stopped < STOP_S, stopped
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    found = [line for line in stderr.splitlines() if "interrupted" in line]
    assert len(found) == 1, stderr
    m = KEPT.fullmatch(found[0])
    assert m, found[0]
    claims, runs = int(m[1]), int(m[2])
    assert runs == len(kept) >= 1
    saved = sorted((out / "results").glob("*.json")) if (out / "results").is_dir() else []
    assert claims == len(saved)
    # the same command resumes: the kept claims are not recomputed, the kept records of
    # each run are the start of its records (wall-clock fields included: not recomputed)
    again = subprocess.run(_argv(out, *extra), capture_output=True, text=True, env=ENV,
                           timeout=600)
    assert again.returncode == 0, again.stderr
    if claims:
        assert f"({len(IDS) - claims} of {len(IDS)} asked for" in again.stdout, again.stdout
    for name, records in kept.items():
        now = json.loads((out / "runs" / name / "records.json").read_text())
        assert now[:len(records)] == records, name
    return stopped


def test_ctrl_c_serial(tmp_path):
    """~15 s."""
    _check(tmp_path / "s")


@pytest.mark.slow
def test_ctrl_c_with_two_workers(tmp_path):
    """The local cluster and its two worker processes shut down.  ~40 s."""
    pytest.importorskip("distributed")
    _check(tmp_path / "w", ("--workers", "2"))


def test_ctrl_c_simulate(tmp_path):
    """The last snapshot is named, with the option that resumes from it.  ~10 s."""
    out = tmp_path / "sim"
    proc = subprocess.Popen([sys.executable, "-m", "ringtheory", "simulate", "ring", "--n",
                             "200", "--orbits", "1000", "--snapshot-every", "50", "--force",
                             "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=ENV, start_new_session=True)
    snaps = out / "snapshots"
    t_end = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < t_end and \
            len(list(snaps.glob("snapshot_*.npz")) if snaps.is_dir() else []) < 2:
        time.sleep(0.1)
    os.kill(proc.pid, signal.SIGINT)
    t0 = time.monotonic()
    _, stderr = proc.communicate(timeout=60)
    assert time.monotonic() - t0 < STOP_S
    assert proc.returncode == 130 and "Traceback" not in stderr, stderr
    [line] = [x for x in stderr.splitlines() if "interrupted" in x]
    m = re.fullmatch(r"ringtheory simulate: interrupted: \d+ snapshots kept in \S+; resume "
                     r"with --resume (\S+)", line)
    assert m and pathlib.Path(m[1]).is_file(), line
