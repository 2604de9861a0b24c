"""``ledger.json`` as a document: ``{"meta": ..., "claims": [...]}`` and its JSON Schema.

The schema is checked against the code that writes the ledger (its fields are the
code's), the small validator of ``tests/ledger_schema.py`` is shown to catch each kind
of violation, and ``conftest.py`` validates every ledger the session writes.
"""
import datetime
import importlib.resources
import json
import shutil
import subprocess

import pytest
from ledger_schema import errors, ledger_errors, load_schema

from ringtheory import __version__, paper
from ringtheory._report import ERROR, VERDICTS
from ringtheory.claims import LEDGER_FIELDS, LEDGER_FLAGS, LEDGER_VERDICTS, Claim, LedgerConfig


def _claim(cid, verdict, data=None, falsifiable=None, mutation=""):
    return Claim(id=cid, claim="c", paper_value="p", toolkit_value="t", verdict=verdict,
                 evidence="e", data=data or {}, falsifiable=falsifiable, mutation=mutation)


CLAIMS = [_claim("a", "confirmed"), _claim("b", "not reproduced", {"x": [1.0, float("nan")]}),
          _claim("c", "confirmed")]


def test_the_schema_is_package_data_and_names_the_codes_fields():
    assert importlib.resources.files("ringtheory").joinpath("ledger.schema.json").is_file()
    schema = load_schema()
    item = schema["properties"]["claims"]["items"]
    assert tuple(item["required"]) == LEDGER_FIELDS + LEDGER_FLAGS
    assert set(item["properties"]) == set(LEDGER_FIELDS) | set(LEDGER_FLAGS) | {"data"}
    assert item["properties"]["verdict"]["enum"] == list(LEDGER_VERDICTS)
    meta = schema["properties"]["meta"]
    got = paper.ledger_meta(CLAIMS, LedgerConfig(progress=False))
    assert set(meta["required"]) == set(meta["properties"]) == set(got)
    assert set(meta["properties"]["versions"]["required"]) == {"python", *paper.LIBRARIES}
    assert set(meta["properties"]["units"]["required"]) == set(paper.CODE_UNITS)
    # the verdicts, then the confirmations that cannot fail, then the errors (no verdict)
    assert meta["properties"]["summary"]["required"] == [*VERDICTS, paper.CANNOT_FAIL, ERROR]
    assert list(paper.summary_counts([])) == meta["properties"]["summary"]["required"]
    assert set(LEDGER_VERDICTS) == {*VERDICTS, ERROR}
    assert list(got["summary"]) == meta["properties"]["summary"]["required"]


def test_write_report_writes_the_document(tmp_path):
    config = LedgerConfig(out=tmp_path, progress=False, tiny=True)
    before = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
    json_path, md_path = paper.write_report(CLAIMS, config, engine="dask test cluster")
    assert ledger_errors(json_path) == []
    doc = json.loads(json_path.read_text())
    assert list(doc) == ["meta", "claims"]
    assert doc["claims"] == [c.ledger_entry() for c in CLAIMS]
    assert doc["claims"][1]["data"] == {"x": [1.0, None]}
    meta = doc["meta"]
    assert meta["version"] == __version__ and meta["mode"] == "tiny"
    assert meta["engine"] == "dask test cluster"
    assert meta["summary"] == {"confirmed": 2, "corrected": 0, "not reproduced": 1,
                               "cannot fail": 0, "error": 0}
    assert meta["units"]["G M"] == 1 and "2 pi r^1.5 / sqrt(G M)" in meta["units"]["time"]
    date = datetime.datetime.fromisoformat(meta["date"])
    assert date.utcoffset() == datetime.timedelta(0)
    assert before <= date <= datetime.datetime.now(datetime.timezone.utc)
    import numpy
    import scipy
    assert meta["versions"]["numpy"] == numpy.__version__
    assert meta["versions"]["scipy"] == scipy.__version__
    # the Markdown report renders the same meta block at its top
    head = md_path.read_text().split("| id |")[0]
    for text in ("Mode: **tiny**", "Engine: dask test cluster.", f"ringtheory {__version__}",
                 meta["date"], "Summary: 2 confirmed, 0 corrected, 1 not reproduced, 0 error; no rule "
                 "that cannot fail at its tolerance; 3 without a declared mutation (a, b, c)",
                 f"numpy {numpy.__version__}", meta["units"]["time"]):
        assert text in head, text


def test_git_commit_is_the_checkouts_head_or_null(monkeypatch):
    commit, dirty = paper._git_commit()
    root = paper.LEDGER_SCHEMA.parent.parent
    if shutil.which("git") and (root / ".git").exists():
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
        assert commit == head and isinstance(dirty, bool)
    else:
        assert commit is None and dirty is None

    # no git on the machine: null, never a failure
    def no_git(*args, **kwargs):
        raise FileNotFoundError("git")

    monkeypatch.setattr(subprocess, "run", no_git)
    assert paper._git_commit() == (None, None)
    assert paper.ledger_meta(CLAIMS, LedgerConfig(progress=False))["git_commit"] is None


def _doc():
    return paper.ledger_document(CLAIMS, LedgerConfig(progress=False))


@pytest.mark.parametrize("break_it, word", [
    (lambda d: d.pop("meta"), "lacks 'meta'"),                                   # required
    (lambda d: d["claims"][0].pop("evidence"), "lacks 'evidence'"),              # required, items
    (lambda d: d["claims"][1].update(verdict="refuted"), "is not one of"),       # enum
    (lambda d: d["meta"].update(mode="fast"), "is not one of"),                  # enum
    (lambda d: d["claims"][0].update(note="x"), "unexpected property 'note'"),   # additionalProperties
    (lambda d: d.update(extra=1), "unexpected property 'extra'"),                # additionalProperties
    (lambda d: d["meta"]["summary"].update(confirmed=2.0), "is not of type"),    # type integer
    (lambda d: d["meta"].update(git_commit=3), "is not of type"),                # type string/null
    (lambda d: d.update(claims={}), "is not of type"),                           # type array
    (lambda d: d["claims"][0].update(data=[1]), "is not of type"),               # type object
    (lambda d: d["claims"][0].update(falsifiable="yes"), "is not of type"),      # boolean/null
    (lambda d: d["claims"][0].pop("mutation"), "lacks 'mutation'"),              # required
    (lambda d: d["meta"]["summary"].pop("cannot fail"), "lacks 'cannot fail'"),  # required
    (lambda d: d["meta"]["summary"].pop("error"), "lacks 'error'"),              # required
])
def test_the_validator_catches_each_kind_of_violation(break_it, word):
    schema = load_schema()
    doc = _doc()
    assert errors(doc, schema) == []
    break_it(doc)
    got = errors(doc, schema)
    assert got and any(word in e for e in got), got


def test_the_old_bare_list_and_non_strict_json_fail(tmp_path):
    old = tmp_path / "old" / "ledger.json"
    old.parent.mkdir()
    old.write_text(json.dumps([c.ledger_entry() for c in CLAIMS[:1]]))
    assert ledger_errors(old)
    nan = tmp_path / "nan" / "ledger.json"
    nan.parent.mkdir()
    doc = _doc()
    doc["claims"][1]["data"] = {"x": float("nan")}
    nan.write_text(json.dumps(doc))
    assert any("not strict JSON" in e for e in ledger_errors(nan))
    # (the session check of conftest.py must not trip on these two on purpose)
    old.unlink()
    nan.unlink()


def test_the_validator_refuses_keywords_it_does_not_implement():
    with pytest.raises(ValueError, match="minimum"):
        errors(1, {"type": "integer", "minimum": 0})


def test_a_rule_that_cannot_fail_is_flagged_and_not_counted_as_confirmed(tmp_path):
    claims = [_claim("a", "confirmed", falsifiable=True, mutation="flips it: x 0.8"),
              _claim("eps", "confirmed", falsifiable=False,
                     mutation="cannot fail at this tolerance: does not flip it: x 1.25"),
              _claim("b", "not reproduced", falsifiable=True, mutation="flips it: -30 %")]
    config = LedgerConfig(out=tmp_path, progress=False, tiny=True)
    json_path, md_path = paper.write_report(claims, config)
    assert ledger_errors(json_path) == []
    doc = json.loads(json_path.read_text())
    assert [(e["falsifiable"], e["mutation"][:12]) for e in doc["claims"]] == [
        (True, "flips it: x "), (False, "cannot fail "), (True, "flips it: -3")]
    assert doc["meta"]["summary"] == {"confirmed": 1, "corrected": 0, "not reproduced": 1,
                                      "cannot fail": 1, "error": 0}
    md = md_path.read_text()
    assert ("Summary: 1 confirmed, 0 corrected, 1 not reproduced, 0 error; 1 more confirmed by a rule "
            "that cannot fail at its tolerance, not counted among the confirmations (eps)") in md
    table = md.split("## Falsifiability")[1].split("\n## ")[0]
    assert "| id | verdict | falsifiable | mutation |" in table
    for e in doc["claims"]:
        assert f"| {e['id']} | {e['verdict']} |" in table
    assert "| eps | confirmed | **false** (cannot fail at this tolerance) |" in table
    printed = paper._summary(claims)
    assert "[cannot fail]" in printed.splitlines()[1]
    assert printed.splitlines()[-1] == (
        "summary: 1 confirmed, 1 not reproduced; 1 more confirmed by a rule that cannot fail "
        "at its tolerance, not counted among the confirmations (eps)")
