"""Every ledger names the code that wrote it, however the package was installed (issue
32, finding 6).

Reproduced first: installed from a clone (``pip install .``), the ledger recorded
``ringtheory 0.1.0 (not a git checkout)`` and ``git_commit: null``: nothing named the code.
Here the installed copy is the package folder copied out of the checkout (what ``pip
install .`` puts in site-packages), run in a fresh interpreter.
"""
import json
import os
import shutil
import subprocess
import sys

from ringtheory import paper

PROBE = ("import json; from ringtheory import paper; from ringtheory.claims import LedgerConfig;"
         "m = paper.ledger_meta([], LedgerConfig(progress=False));"
         "print(json.dumps({k: m[k] for k in ('source_digest', 'git_commit', 'version')}))")


def test_an_installed_copy_records_the_source_digest_of_its_checkout(tmp_path):
    package = paper.LEDGER_SCHEMA.parent
    shutil.copytree(package, tmp_path / "site" / "ringtheory",
                    ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "site")}
    proc = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                          env=env, cwd=tmp_path, timeout=120, check=True)
    meta = json.loads(proc.stdout)
    assert meta["git_commit"] is None                      # not a git checkout ...
    assert meta["source_digest"] == paper.source_digest()  # ... but the same code, named
    # one changed byte in the source is another digest
    target = tmp_path / "site" / "ringtheory" / "model.py"
    target.write_text(target.read_text() + "\n")
    again = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                           env=env, cwd=tmp_path, timeout=120, check=True)
    assert json.loads(again.stdout)["source_digest"] != meta["source_digest"]


def test_the_markdown_report_names_the_source(tmp_path):
    from ringtheory.claims import LedgerConfig

    config = LedgerConfig(tiny=True, out=tmp_path, progress=False)
    _, md = paper.write_report(paper.run_ledger(config, ["eq7"]), config)
    assert f"source {paper.source_digest()}" in md.read_text()
