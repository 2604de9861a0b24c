"""The ledger's saved results are checked before they are trusted, and bad report
paths are answered in one line: damaged or hand-edited cache entries are recomputed
(and the log says why), a directory in place of ledger.json or a file in place of
--out ends the command with one line on stderr and a non-zero exit."""
import io
import json
import os
import pathlib
import subprocess
import sys

import pytest

from ringtheory import paper
from ringtheory.claims import LedgerConfig

ROOT = pathlib.Path(__file__).resolve().parents[1]
ENV = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
           MPLBACKEND="Agg")
CID = "period_5.4"  # the cheapest claim: arithmetic on the printed numbers


def _config(tmp_path):
    stream = io.StringIO()
    # verbose: the claims' own lines (resumed, recomputed) are read back
    return LedgerConfig(out=tmp_path, progress=True, stream=stream, verbose=True), stream


def _result(tmp_path):
    return tmp_path / "results" / f"{CID}.json"


def _edit(path, change):
    saved = json.loads(path.read_text())
    change(saved)
    path.write_text(json.dumps(saved))


def test_saved_result_carries_a_digest_of_result_and_inputs(tmp_path):
    config, _ = _config(tmp_path)
    first = paper.run_ledger(config, [CID])
    saved = json.loads(_result(tmp_path).read_text())
    assert saved["digest"] == paper.result_digest(saved["claim"], CID, "quick")
    assert saved["engine"] == "serial"
    # the digest binds the inputs: another mode or claim id gives another digest
    assert paper.result_digest(saved["claim"], CID, "full") != saved["digest"]
    assert paper.result_digest(saved["claim"], "tau_nu", "quick") != saved["digest"]
    config2, log = _config(tmp_path)
    assert paper.run_ledger(config2, [CID]) == first
    assert "resumed from saved result" in log.getvalue()


@pytest.mark.parametrize("damage, why", [
    (lambda p: p.write_text("[]"), "holds no result entry"),
    (lambda p: p.write_text('{"mode": "quick", "claim": ['), "damaged"),
    (lambda p: p.write_bytes(b"\xff\xfe\x00"), "damaged"),
    (lambda p: _edit(p, lambda d: d["claim"].pop("evidence")), "digest"),
    (lambda p: _edit(p, lambda d: d["claim"].update(verdict="plausible")), "digest"),
    # a hand-edited verdict, even a valid one, is not trusted
    (lambda p: _edit(p, lambda d: d["claim"].update(verdict="not reproduced")), "digest"),
    (lambda p: _edit(p, lambda d: d.pop("digest")), "digest"),
])
def test_damaged_or_edited_cache_entry_is_recomputed(tmp_path, damage, why):
    config, _ = _config(tmp_path)
    good = paper.run_ledger(config, [CID])
    damage(_result(tmp_path))
    config2, log = _config(tmp_path)
    again = paper.run_ledger(config2, [CID])
    assert again == good and again[0].verdict == good[0].verdict
    text = log.getvalue()
    assert "saved result not used" in text and why in text and "recomputing" in text
    # and the recomputed entry is sound again
    assert paper._load_saved(config2, CID)[0] == good[0]


def test_digest_matching_entry_with_broken_fields_is_still_refused(tmp_path):
    """A digest is recomputed by anyone; the fields are checked as well."""
    config, _ = _config(tmp_path)
    paper.run_ledger(config, [CID])

    def unknown_verdict(d):
        d["claim"]["verdict"] = "plausible"
        d["digest"] = paper.result_digest(d["claim"], CID, "quick")

    _edit(_result(tmp_path), unknown_verdict)
    claim, why = paper._load_saved(config, CID)
    assert claim is None and "verdict" in why

    def missing(d):
        del d["claim"]["paper_value"]
        d["digest"] = paper.result_digest(d["claim"], CID, "quick")

    _edit(_result(tmp_path), missing)
    claim, why = paper._load_saved(config, CID)
    assert claim is None and "paper_value" in why


def test_repeated_only_lists_the_claim_once(tmp_path):
    config, _ = _config(tmp_path)
    got = paper.run_ledger(config, [CID, CID])
    assert [c.id for c in got] == [CID]


def _paper(*args):
    return subprocess.run([sys.executable, "-m", "ringtheory", "paper", "--only", CID, *args],
                          capture_output=True, text=True, env=ENV, timeout=120)


def _one_line_failure(proc, *words):
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert all(w in lines[0] for w in words), lines[0]


def test_cli_bad_report_paths_are_one_line(tmp_path):
    (tmp_path / "afile").write_text("x")
    _one_line_failure(_paper("--out", str(tmp_path / "afile"), "--quiet"), "--out",
                      "existing file")
    (tmp_path / "rep" / "ledger.json").mkdir(parents=True)
    _one_line_failure(_paper("--out", str(tmp_path / "rep"), "--quiet"), "ledger.json",
                      "directory")
    (tmp_path / "rep2" / "results" / f"{CID}.json").mkdir(parents=True)
    _one_line_failure(_paper("--out", str(tmp_path / "rep2"), "--quiet"), "cannot write")
    bad = subprocess.run([sys.executable, "-m", "ringtheory", "paper", "--workers", "0",
                          "--out", str(tmp_path / "w")], capture_output=True, text=True,
                         env=ENV, timeout=120)
    assert bad.returncode == 2 and "--workers must be a positive integer" in bad.stderr


def test_cli_only_twice_lists_once(tmp_path):
    proc = _paper("--only", CID, "--out", str(tmp_path), "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert [e["id"] for e in json.loads((tmp_path / "ledger.json").read_text())["claims"]] == [CID]
    assert proc.stdout.count(CID) == 1
