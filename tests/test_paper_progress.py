"""The ledger's one progress line (issue 23 target 5): claims done of total, runs in flight
and an estimate of the time left from the measured costs, on stderr, for ``ringtheory
paper`` serial and ``--workers N``; its fields are read back from a tiny ledger and checked
against each other and against the claims' own log lines."""
import io
import json
import os
import pathlib
import re
import subprocess
import sys

import pytest

from ringtheory import engine, paper
from ringtheory.claims import LedgerConfig

ROOT = pathlib.Path(__file__).resolve().parents[1]
ENV = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
           MPLBACKEND="Agg")
#: two claims of arithmetic, then one with SPH runs (the tiny noisy ring: ~2 s)
IDS = ["eq7", "period_5.4", "ring_onset"]
VERDICT_LINE = re.compile(r"^\[(\d+)/(\d+)\] (\S+): (confirmed|corrected|not reproduced) "
                          r"\(([\d.]+) s")


def _progress(text):
    """(line number, fields) of every progress line; every line that starts like one must
    be one in full."""
    out = []
    for i, line in enumerate(text.splitlines()):
        if line.startswith("[ledger] "):
            m = engine.LedgerProgress.PATTERN.fullmatch(line)
            assert m, f"not a progress line: {line!r}"
            out.append((i, {"done": int(m["done"]), "total": int(m["total"]),
                            "runs": int(m["runs"]), "elapsed": float(m["elapsed"]),
                            "eta": None if m["eta"] == "?" else int(m["eta"][:-2])}))
    return out


def _consistent(lines, total, max_runs):
    fields = [f for _, f in lines]
    assert fields, "no progress line"
    assert {f["total"] for f in fields} == {total}
    done = [f["done"] for f in fields]
    assert done == sorted(done) and done[-1] == total
    elapsed = [f["elapsed"] for f in fields]
    assert elapsed == sorted(elapsed)
    assert all(0 <= f["runs"] <= max_runs for f in fields)
    last = fields[-1]
    assert last["eta"] == 0 and last["runs"] == 0
    assert all(f["eta"] is None or f["eta"] >= 0 for f in fields)
    return fields


def test_serial_progress_line_is_consistent_with_the_claims(tmp_path):
    stream = io.StringIO()
    # --verbose: a line per claim, and the progress line after each (read back below)
    config = LedgerConfig(out=tmp_path, tiny=True, progress=True, stream=stream, verbose=True)
    paper.run_ledger(config, IDS)
    text = stream.getvalue()
    lines = _progress(text)
    fields = _consistent(lines, len(IDS), max_runs=1)
    # nothing measured at the start
    assert fields[0]["done"] == 0 and fields[0]["eta"] is None
    # the SPH claim shows its run in flight, with the two cheap claims done
    assert any(f["runs"] == 1 and f["done"] == 2 for f in fields)
    # right after each claim, the estimate is (claims left) x (mean measured cost so far),
    # the costs read from the claims' own lines (printed to 0.1 s; the line rounds to 1 s)
    rows = text.splitlines()
    costs = []
    checked = 0
    for i, f in lines:
        m = VERDICT_LINE.match(rows[i - 1]) if i else None
        if not m:
            continue
        costs.append(float(m[5]))
        assert f["done"] == int(m[1]) and f["runs"] == 0
        want = (len(IDS) - f["done"]) * sum(costs) / len(costs)
        assert abs(f["eta"] - want) <= 0.5 + 0.05 * (len(IDS) - f["done"]) + 1e-9, (f, want)
        checked += 1
    assert checked == len(IDS)
    # resumed: one line, everything done
    again = io.StringIO()
    paper.run_ledger(LedgerConfig(out=tmp_path, tiny=True, progress=True, stream=again,
                                  verbose=True), IDS)
    [(_, resumed)] = _progress(again.getvalue())
    assert (resumed["done"], resumed["runs"], resumed["eta"]) == (len(IDS), 0, 0)


def _paper(out, *extra):
    return subprocess.run([sys.executable, "-m", "ringtheory", "paper", "--tiny",
                           *[a for cid in IDS for a in ("--only", cid)], "--out", str(out),
                           *extra], capture_output=True, text=True, env=ENV, timeout=400)


def test_a_pipe_gets_a_handful_of_lines_and_verbose_the_checkpoints(tmp_path):
    """stderr to a pipe: the progress line at the start and at the end (the claims take
    less than the 30 s between two lines) and the closing line; no claim or checkpoint
    line.  ``--verbose`` brings both back.  ~15 s."""
    quiet = _paper(tmp_path / "a")
    assert quiet.returncode == 0, quiet.stderr
    lines = quiet.stderr.splitlines()
    assert len(lines) <= 4, lines
    assert "\r" not in quiet.stderr and "checkpoint" not in quiet.stderr
    fields = _consistent(_progress(quiet.stderr), len(IDS), max_runs=1)
    assert fields[0]["done"] == 0
    assert lines[-1].startswith(f"ledger: {len(IDS)} claims in ")
    loud = _paper(tmp_path / "b", "--verbose")
    assert loud.returncode == 0, loud.stderr
    checkpoints = [x for x in loud.stderr.splitlines() if ": checkpoint " in x]
    assert checkpoints, loud.stderr
    assert len(loud.stderr.splitlines()) > len(lines) + len(checkpoints)
    # the same verdicts either way
    assert quiet.stdout.splitlines()[:len(IDS)] == loud.stdout.splitlines()[:len(IDS)]


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_a_terminal_gets_one_line_that_rewrites_itself(tmp_path):
    stream = _Tty()
    paper.run_ledger(LedgerConfig(out=tmp_path, tiny=True, progress=True, stream=stream), IDS)
    text = stream.getvalue()
    # each draw clears the line and writes it again, without a new line
    draws = text.split("\r\x1b[K")[1:]
    assert len(draws) >= 1 + len(IDS), text     # the start, and at least once per claim
    for draw in draws[:-1]:
        assert "\n" not in draw and engine.LedgerProgress.PATTERN.fullmatch(draw), draw
    # the last draw is ended by a new line, then the closing line
    last, closing, empty = draws[-1].split("\n")
    assert engine.LedgerProgress.PATTERN.fullmatch(last)
    assert closing.startswith(f"ledger: {len(IDS)} claims in ") and empty == ""
    assert f"{len(IDS)}/{len(IDS)} claims done" in last


class _Fake:
    """An executor with two slots and one run in flight in a given folder."""

    slots = 2

    def __init__(self, folder):
        self.folder = folder

    def runs_in_flight(self):
        return 1

    def folders_in_flight(self, runs_dir):
        return [self.folder]


def test_estimate_reads_the_run_in_flight_and_the_slots(tmp_path):
    folder = tmp_path / "runs" / "r"
    folder.mkdir(parents=True)
    engine.save_json(folder / engine.RUN_FILE, {"times": [1.0, 2.0, 5.0], "budget_s": None})
    engine.save_json(folder / "records.json", [{"t": 1.0, "wall": 4.0}])
    stream = io.StringIO()
    bar = engine.LedgerProgress(4, _Fake(folder), runs_dir=tmp_path / "runs", stream=stream)
    bar.running = 1
    bar.finished(6.0)  # one claim done in 6 s; one running (its run: 4 s per unit, 4 left)
    bar.running = 2    # two running on two slots, one waiting
    # (max(16 s of the run, 2 x 6 s of the running claims) + 1 waiting x 6 s) / 2 slots
    assert bar.eta() == pytest.approx((16.0 + 6.0) / 2)
    # a budget caps the run's share
    engine.save_json(folder / engine.RUN_FILE, {"times": [1.0, 2.0, 5.0], "budget_s": 5.0})
    assert engine.run_time_left(folder) == pytest.approx(1.0)


@pytest.mark.slow
def test_progress_line_on_a_local_cluster(tmp_path):
    """``ringtheory paper --workers 2``: the same line, from the client, with the runs in
    flight asked of the scheduler (at most one per worker).  ~40 s."""
    pytest.importorskip("distributed")
    out = tmp_path / "d"
    proc = subprocess.run([sys.executable, "-m", "ringtheory", "paper", "--tiny", "--workers",
                           "2", *[a for cid in IDS for a in ("--only", cid)], "--out",
                           str(out), "--verbose"], capture_output=True, text=True, env=ENV,
                          timeout=400)
    assert proc.returncode == 0, proc.stderr
    fields = _consistent(_progress(proc.stderr), len(IDS), max_runs=2)
    assert fields[0]["done"] == 0
    # each claim's own line (--verbose) names the worker it ran on
    assert len(re.findall(r"\(\d+\.\d s on tcp://", proc.stderr)) == len(IDS)
    meta = json.loads((out / "ledger.json").read_text())["meta"]
    assert meta["engine"] == "dask LocalCluster, 2 worker processes"
