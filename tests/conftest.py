"""Shared fixtures.  Slow checks carry ``@pytest.mark.slow`` and are excluded
by default (``addopts`` in pyproject.toml); run them with ``python -m pytest -m slow``.

Every ``ledger.json`` the tests write -- in process or through ``ringtheory paper``
subprocesses -- lands under pytest's temporary directories (``tmp_path``,
``tmp_path_factory``); at the end of the session :func:`_every_ledger_matches_its_schema`
validates each against ``ringtheory/ledger.schema.json`` (``tests/ledger_schema.py``), so a
ledger of the wrong form fails the run wherever it was written.
"""
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
#: ledger.json files validated at the end of the session (for the terminal summary)
_LEDGERS_CHECKED = []


@pytest.fixture
def repo_root():
    return ROOT


@pytest.fixture
def cluster_claim_tasks(monkeypatch):
    """``capture(config, ids)``: the claim tasks that ``paper.run_ledger`` gives a cluster
    executor, captured instead of run (what a worker would be sent)."""
    from ringtheory import engine, paper

    class Sent(Exception):
        pass

    class Cluster(engine.SerialExecutor):
        client = object()   # looks like a cluster: the claims go to run_tasks

    def capture(config, ids):
        seen = []

        def run_tasks(tasks, executor, **kw):
            seen.extend(tasks)
            raise Sent

        with monkeypatch.context() as m:
            m.setattr(engine, "run_tasks", run_tasks)
            with pytest.raises(Sent):
                paper.run_ledger(config, ids, executor=Cluster())
        return seen

    return capture


@pytest.fixture(scope="session", autouse=True)
def _every_ledger_matches_its_schema(tmp_path_factory):
    yield
    from ledger_schema import ledger_errors, load_schema

    schema = load_schema()
    ledgers = sorted(p for p in tmp_path_factory.getbasetemp().rglob("ledger.json")
                     if p.is_file())  # (a test puts a directory there on purpose)
    _LEDGERS_CHECKED.extend(ledgers)
    bad = [e for p in ledgers for e in ledger_errors(p, schema)]
    assert not bad, "ledger.json not of the schema's form:\n" + "\n".join(bad[:20])


def pytest_terminal_summary(terminalreporter):
    if _LEDGERS_CHECKED:
        terminalreporter.write_line(f"ledger schema: {len(_LEDGERS_CHECKED)} ledger.json "
                                    "file(s) written by the tests validated")
