"""Two ``ringtheory paper`` processes on one report directory: the second refuses, and a
killed holder leaves nothing stuck (real processes, a real kill)."""
import signal
import subprocess
import sys
import time

import pytest

from ringtheory import paper

HOLD = """
import sys, time
from ringtheory.paper import report_lock
with report_lock(sys.argv[1]):
    print("held", flush=True)
    time.sleep(60)
"""


@pytest.fixture
def holder(tmp_path):
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(tmp_path)], stdout=subprocess.PIPE,
                            text=True)
    assert proc.stdout.readline().strip() == "held"
    yield proc
    proc.kill()
    proc.wait(10)


def test_a_second_ledger_on_the_same_out_refuses_with_the_holder_named(tmp_path, holder, capsys):
    rc = paper.main(["--tiny", "--quiet", "--only", "eq7", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 1
    assert f"process {holder.pid}" in err and "in use" in err
    assert not (tmp_path / "ledger.json").exists()   # it wrote nothing


def test_a_killed_holder_leaves_no_stuck_lock(tmp_path, holder, capsys):
    holder.send_signal(signal.SIGKILL)
    holder.wait(10)
    time.sleep(0.1)
    rc = paper.main(["--tiny", "--quiet", "--only", "eq7", "--out", str(tmp_path)])
    assert rc == 0, capsys.readouterr().err
    assert (tmp_path / "ledger.json").is_file()
    # and the lock is free again once the ledger is done
    with paper.report_lock(tmp_path):
        pass
