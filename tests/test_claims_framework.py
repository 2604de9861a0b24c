"""The claims-ledger framework: records, JSON/Markdown report, resume, CLI.

These use only the cheap arithmetic claims (and fake claim functions), so they
run in well under a second; the full quick ledger is ``tests/test_paper.py::
test_quick_ledger_runs`` (slow).
"""
import json
import subprocess
import sys

import numpy as np
import pytest

from ringtheory import claims as claims_pkg
from ringtheory import paper
from ringtheory._report import Check
from ringtheory.checks.rules import Close, Holds, Row
from ringtheory.claims import (
    LEDGER_FIELDS,
    LEDGER_FLAGS,
    LEDGER_VERDICTS,
    Claim,
    LedgerConfig,
    claim_from_check,
)

REQUIRED_IDS = {"eq2", "eq5", "eq6", *(f"eq{n}" for n in range(11, 21)), "tau_nu",
                "nu_alpha_h_c_over_8", "period_5.4", "ring_onset", "double_ring_2h", "fig1",
                "fig2", "inner_edge_onset"}


def test_registry_covers_every_required_id():
    ids = [cid for cid, _, _ in claims_pkg.REGISTRY]
    assert len(ids) == len(set(ids))
    assert REQUIRED_IDS <= set(ids), REQUIRED_IDS - set(ids)
    for cid in ids:  # every registered function exists (imports its module)
        assert callable(claims_pkg.get_claim_function(cid))


def test_registry_is_the_modules_claims_rows_in_order(monkeypatch):
    # the registry is built from each module's CLAIMS rows, in CLAIM_MODULES order, so a
    # claim added to a module's rows is registered with no other edit
    import importlib

    rows = [(cid, m, fn.__name__) for m in claims_pkg.CLAIM_MODULES
            for cid, fn in importlib.import_module(f"ringtheory.claims.{m}").CLAIMS]
    assert list(claims_pkg.REGISTRY) == rows
    numbers = importlib.import_module("ringtheory.claims.numbers")

    def claim_new(config):
        return Claim("new_claim", "c", "p", "t", "confirmed", "e")

    monkeypatch.setattr(numbers, "CLAIMS", numbers.CLAIMS + (("new_claim", claim_new),))
    registry = claims_pkg.ClaimRegistry(claims_pkg.CLAIM_MODULES)
    ids = [cid for cid, _, _ in registry]
    assert ids.index("new_claim") == ids.index("period_5.4") + 1
    assert registry.function("new_claim") is claim_new
    monkeypatch.setattr(numbers, "CLAIMS", numbers.CLAIMS + (("eq7", claim_new),))
    with pytest.raises(ValueError, match="unique"):
        len(claims_pkg.ClaimRegistry(claims_pkg.CLAIM_MODULES))


def test_claims_import_and_a_theory_claim_import_no_measured_claim_module():
    # the registry is read lazily: importing ringtheory.claims and fetching a theory claim
    # import neither the SPH claims modules nor the SPH package
    code = ("import sys; from ringtheory.claims import REGISTRY, get_claim_function; "
            "get_claim_function('eq7'); "
            "print(' '.join(sorted(m for m in sys.modules if m.startswith(("
            "'ringtheory.claims.', 'ringtheory.sph')))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.split() == ["ringtheory.claims.theory"]


def test_claim_rejects_unknown_verdict_and_unknown_id():
    with pytest.raises(ValueError, match="verdict"):
        Claim("x", "c", "p", "t", "differs", "e")
    with pytest.raises(ValueError, match="claim_id"):
        claims_pkg.get_claim_function("eq99")


@pytest.mark.parametrize("rule, want, passing", [
    (Holds(lambda d, p: d < 0.1, "the error is below 10 %"), "not reproduced", 0.05),
    (Close(rtol=0.1), "corrected", 0.2),
])
def test_a_failed_theory_check_keeps_its_kind_of_verdict_in_the_ledger(rule, want, passing):
    # a failed criterion must reach the ledger as 'not reproduced', a failed comparison
    # as 'corrected' (the derived form being the correction); the same rows pass when
    # the evidence agrees
    row = Row("x", "t", derived=lambda: 0.5, printed=lambda: 0.2, rule=rule,
              describe=lambda d, p: (str(p), str(d), "why"))
    assert claim_from_check(row.evaluate()).verdict == want
    assert claim_from_check(row.evaluate(derived=passing)).verdict == "confirmed"


def test_check_verdicts_carry_over():
    for v in ("confirmed", "corrected", "not reproduced"):
        chk = Check(id="eq5", title="t", printed="p", derived="d", verdict=v, note="n")
        assert claim_from_check(chk).verdict == v


def _strict_json(text):
    def refuse(name):
        raise AssertionError(f"ledger.json holds {name}: not strict JSON")

    return json.loads(text, parse_constant=refuse)


def test_report_json_has_the_ledger_fields_and_data(tmp_path):
    config = LedgerConfig(out=tmp_path, progress=False)
    got = paper.run_ledger(config, ["period_5.4", "tau_nu"])
    with_data = Claim(id="x_data", claim="c", paper_value="p", toolkit_value="t",
                      verdict="confirmed", evidence="e",
                      data={"series": [{"l1": [0.01, float("nan")], "n": np.int64(3),
                                        "t": np.array([1.0, 2.0])}], 7: float("inf")})
    json_path, md_path = paper.write_report(got + [with_data], config)
    doc = _strict_json(json_path.read_text())
    assert list(doc) == ["meta", "claims"]
    entries = doc["claims"]
    assert [e["id"] for e in entries] == ["period_5.4", "tau_nu", "x_data"]
    for e, c in zip(entries, got + [with_data]):
        # the six text fields, in order, the two falsifiability fields, then data when the
        # claim has numbers behind it
        assert tuple(e)[:6] == LEDGER_FIELDS
        assert tuple(e)[6:8] == LEDGER_FLAGS
        assert tuple(e)[8:] == (("data",) if c.data else ())
        assert e["verdict"] in LEDGER_VERDICTS
        assert all(isinstance(e[f], str) and e[f] for f in LEDGER_FIELDS)
    # NaN and infinity become null, NumPy values plain numbers, int keys strings
    assert entries[-1]["data"] == {"series": [{"l1": [0.01, None], "n": 3, "t": [1.0, 2.0]}],
                                   "7": None}
    md = md_path.read_text()
    assert "| period_5.4 |" in md and "## tau_nu" in md


def test_resume_reuses_saved_results_and_retries_failures(tmp_path, monkeypatch):
    config = LedgerConfig(out=tmp_path, progress=False)
    first = paper.run_ledger(config, ["period_5.4"])
    calls = []

    def must_not_run(cfg):
        calls.append(1)
        raise AssertionError("a saved claim was recomputed")

    monkeypatch.setattr("ringtheory.claims.numbers.claim_period", must_not_run)
    again = paper.run_ledger(config, ["period_5.4"])
    assert again == first and not calls
    # a different mode does not reuse the quick result
    full = LedgerConfig(out=tmp_path, progress=False, full=True)
    failed = paper.run_ledger(full, ["period_5.4"])
    assert calls and failed[0].verdict == "error" and "AssertionError" in failed[0].evidence
    # a failed claim is retried on the next resume, not frozen into the ledger
    monkeypatch.undo()
    retried = paper.run_ledger(full, ["period_5.4"])
    assert retried[0].verdict == "confirmed"


def test_interrupted_run_keeps_finished_claims(tmp_path, monkeypatch):
    config = LedgerConfig(out=tmp_path, progress=False)

    def interrupted(cfg):
        raise KeyboardInterrupt

    monkeypatch.setattr("ringtheory.claims.numbers.claim_tau_nu", interrupted)
    with pytest.raises(KeyboardInterrupt):
        paper.run_ledger(config, ["period_5.4", "tau_nu"])
    assert (tmp_path / "results" / "period_5.4.json").exists()
    assert not (tmp_path / "results" / "tau_nu.json").exists()


def test_cli_writes_report_and_summary(tmp_path):
    out = tmp_path / "rep"
    proc = subprocess.run(
        [sys.executable, "-m", "ringtheory", "paper", "--out", str(out), "--only", "period_5.4",
         "--verbose"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "period_5.4" in proc.stdout and "summary:" in proc.stdout
    assert "computing" in proc.stderr  # progress goes to stderr (a line per claim: --verbose)
    assert (out / "ledger.json").exists() and (out / "ledger.md").exists()
    bad = subprocess.run([sys.executable, "-m", "ringtheory", "paper", "--only", "nope",
                          "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "ids must" in bad.stderr


def test_a_run_whose_dt_becomes_unstable_ends_its_series_and_says_so(tmp_path, monkeypatch):
    """checkpointed_series: an UnstableStepError on the way ends the list at the last
    checkpoint, whose record says why under "ended"; a resumed ledger returns the same."""
    import ringtheory.sph as sph
    from ringtheory.claims import LedgerConfig
    from ringtheory.engine import checkpointed_series

    real = sph.run
    calls = []

    def failing(state, t, **kw):
        calls.append(t)
        if len(calls) == 3:
            raise sph.UnstableStepError("dt=0.1 became unstable at t = 0.25: test",
                                        state=real(state, t - 0.05, **kw))
        return real(state, t, **kw)

    monkeypatch.setattr(sph, "run", failing)
    cfg = LedgerConfig(out=tmp_path, progress=False)
    times = [0.1, 0.2, 0.3, 0.4]
    recs, _ = checkpointed_series(cfg, "unstable", lambda: sph.ring(20), times,
                                  lambda st: {"r": float(np.hypot(*st.positions.T).mean())})
    assert [round(r["t"], 6) for r in recs] == [0.1, 0.2]
    assert "became unstable" in recs[-1]["ended"] and "ended" not in recs[0]
    again, seconds = checkpointed_series(cfg, "unstable", lambda: sph.ring(20), times,
                                         lambda st: {"r": 0.0})
    assert again == recs and seconds == 0.0 and len(calls) == 3


def test_a_run_budget_pauses_a_series_and_a_larger_one_resumes_it(tmp_path):
    """checkpointed_series(budget_s=...): the run pauses at the first checkpoint past its
    budget, without writing an end; the same budget then integrates nothing, and no budget
    resumes it to the end with the records of an uninterrupted run."""
    import ringtheory.sph as sph
    from ringtheory.claims import LedgerConfig
    from ringtheory.engine import checkpointed_series

    def diag(st):
        return {"r": float(np.hypot(*st.positions.T).mean())}

    times = [0.1, 0.2, 0.3]
    cfg = LedgerConfig(out=tmp_path / "a", progress=False)
    recs, _ = checkpointed_series(cfg, "b", lambda: sph.ring(20), times, diag, budget_s=1e-9)
    assert len(recs) == 1 and not (cfg.run_dir / "b" / "stopped_early").exists()
    again, seconds = checkpointed_series(cfg, "b", lambda: sph.ring(20), times, diag,
                                         budget_s=1e-9)
    assert again == recs and seconds == 0.0
    rest, _ = checkpointed_series(cfg, "b", lambda: sph.ring(20), times, diag)
    whole, _ = checkpointed_series(LedgerConfig(out=tmp_path / "w", progress=False), "b",
                                   lambda: sph.ring(20), times, diag)
    assert [r["t"] for r in rest] == [r["t"] for r in whole]
    # resumed from the saved state: the same run up to the pair sums' round-off
    assert [r["r"] for r in rest] == pytest.approx([r["r"] for r in whole], rel=1e-12)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), [1.0, 2.0]])
def test_a_run_budget_must_be_a_positive_finite_number(tmp_path, bad):
    import ringtheory.sph as sph
    from ringtheory.claims import LedgerConfig
    from ringtheory.engine import checkpointed_series

    with pytest.raises(ValueError, match="run_budget_s"):
        LedgerConfig(out=tmp_path, run_budget_s=bad)
    with pytest.raises(ValueError, match="budget_s"):
        checkpointed_series(LedgerConfig(out=tmp_path, progress=False), "k",
                            lambda: sph.ring(20), [0.1], lambda st: {}, budget_s=bad)


@pytest.mark.parametrize("bad", ["0", "-2", "nan", "inf"])
def test_cli_refuses_a_run_budget_that_is_not_positive(tmp_path, capsys, bad):
    with pytest.raises(SystemExit) as exc:
        paper.main(["--out", str(tmp_path), "--only", "period_5.4", "--run-budget", bad])
    assert exc.value.code == 2 and "--run-budget" in capsys.readouterr().err


def test_claims_read_from_paused_runs_say_so_and_are_recomputed(tmp_path):
    """The tiny ledger under a budget too small for any run: fig1 reads every run as far
    as its first checkpoint, lists them as incomplete and those the rest could change,
    is not resumed from its result file, and without the budget the runs finish."""
    import json

    from ringtheory.claims import LedgerConfig

    budget = LedgerConfig(out=tmp_path, progress=False, tiny=True, run_budget_s=1e-9)
    (first,) = paper.run_ledger(budget, ["fig1"])
    names = first.data["incomplete_runs"]
    assert names and set(first.data["undecided_runs"]) <= set(names)
    assert all(x["paused"] and len(x["t"]) == 1 for x in first.data["series"])
    assert "Paused by the run budget" in first.evidence
    saved = json.loads((tmp_path / "results" / "fig1.json").read_text())
    assert saved["incomplete"] is True
    assert paper._load_saved(budget, "fig1")[0] is None
    (done,) = paper.run_ledger(LedgerConfig(out=tmp_path, progress=False, tiny=True), ["fig1"])
    assert done.data["incomplete_runs"] == [] and done.data["undecided_runs"] == []
    assert not any(x["paused"] for x in done.data["series"])
    assert paper._load_saved(budget, "fig1")[0] is not None
