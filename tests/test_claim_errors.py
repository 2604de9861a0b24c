"""A claim whose computation raises is an ``error``, not a verdict (issue 32, finding 1).

Reproduced first: a claim that raised was entered as ``not reproduced``, counted as one
in the summary and ``meta.summary``, and ``ringtheory paper`` exited 0.
"""
import json

from ringtheory import paper
from ringtheory._report import ERROR, OUTCOMES, VERDICTS, Check
from ringtheory.claims import LEDGER_VERDICTS, failed_claim


def _raising(real):
    def get(cid):
        if cid == "eq7":
            def boom(config):
                raise RuntimeError("a deliberate fault\nsecond line")
            return boom
        return real(cid)
    return get


def test_error_is_a_fourth_outcome_not_a_verdict():
    assert ERROR not in VERDICTS and OUTCOMES == VERDICTS + (ERROR,)
    assert LEDGER_VERDICTS == OUTCOMES
    assert failed_claim("x", "why").verdict == ERROR
    assert Check("x", "t", "p", "d", ERROR).verdict == ERROR


def test_a_claim_that_raises(tmp_path, monkeypatch, capsys):
    out = tmp_path / "r"
    monkeypatch.setattr(paper, "get_claim_function", _raising(paper.get_claim_function))
    code = paper.main(["--tiny", "--only", "eq7", "--only", "eq8", "--out", str(out),
                       "--quiet"])
    std = capsys.readouterr()
    assert code == 1
    assert "summary: 1 error, 1 confirmed" in std.out or "summary: 1 confirmed, 1 error" \
        in std.out, std.out
    lines = [x for x in std.err.splitlines() if "eq7: error" in x]
    assert len(lines) == 1 and "RuntimeError: a deliberate fault second line" in lines[0]
    doc = json.loads((out / "ledger.json").read_text())
    assert doc["meta"]["summary"] == {"confirmed": 1, "corrected": 0, "not reproduced": 0,
                                      "cannot fail": 0, "error": 1}
    # an errored claim has no falsifiability: null, and outside the falsifiability counts
    eq7 = doc["claims"][0]
    assert eq7["falsifiable"] is None and eq7["mutation"].startswith("not assessed")
    assert "without a declared mutation (eq7" not in std.out
    assert "| eq7 | error | null (not assessed: the computation raised) |" in \
        (out / "ledger.md").read_text()
    assert [c["verdict"] for c in doc["claims"]] == ["error", "confirmed"]
    assert "**error**" in (out / "ledger.md").read_text()
    saved = json.loads((out / "results" / "eq7.json").read_text())
    assert saved["error"] is True
    assert "Traceback" in saved["traceback"] and "deliberate fault" in saved["traceback"]
    # the next call says why it recomputes, and with the fault gone the claim is confirmed
    monkeypatch.undo()
    assert paper.main(["--tiny", "--only", "eq7", "--out", str(out)]) == 0
    assert "its last attempt ended in an error" in capsys.readouterr().err
    assert "error" not in json.loads((out / "ledger.json").read_text())["claims"][0]["verdict"]
