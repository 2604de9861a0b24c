"""``paper --only`` adds to a report and never shrinks it (issue 32, finding 4).

Reproduced first: ``paper --only eq19 --out DIR`` on a complete directory rewrote
``ledger.json`` and ``ledger.md`` with the one claim.
"""
import json

from ringtheory import paper


def _ids(out):
    return [c["id"] for c in json.loads((out / "ledger.json").read_text())["claims"]]


def test_only_adds_to_the_report_and_says_what_it_recomputed(tmp_path, capsys):
    out = tmp_path / "r"
    base = ["--tiny", "--out", str(out), "--quiet"]
    assert paper.main(base + ["--only", "eq7", "--only", "eq8"]) == 0
    assert _ids(out) == ["eq7", "eq8"]
    capsys.readouterr()
    assert paper.main(base + ["--only", "eq8", "--fresh"]) == 0
    text = capsys.readouterr().out
    assert "recomputed: all 1 claims asked for" in text
    assert "report: 2 claims, 1 of them from earlier calls" in text
    assert _ids(out) == ["eq7", "eq8"]
    assert "| eq7 |" in (out / "ledger.md").read_text()
    doc = json.loads((out / "ledger.json").read_text())
    assert doc["meta"]["summary"]["confirmed"] == 2
    # a resumed claim is not recomputed, and the console says so
    assert paper.main(base + ["--only", "eq7"]) == 0
    assert "recomputed: none (0 of 1 asked for" in capsys.readouterr().out
    assert _ids(out) == ["eq7", "eq8"]
