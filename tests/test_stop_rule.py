"""The stop rule computed from the claims (issue 23 target 2): a long annulus run stops
once every reader is decided (:func:`ringtheory.experiments.annulus.readers_decided`), and
the verdicts and every number the rules read are the same with the rule on and off.

The tiny ledger's runs are too short to break up, so there the rule lets every run go to
its end; the second tiny comparison moves the paper's "ten revolutions" to 0.1 (one
constant, read by the rules and the stop alike) and the snapshot scatter to 0.001 dr, so
that the rule stops the runs at 0.2 of their 0.5 revolutions.  The switch is
``LedgerConfig.claims_stop`` (default from ``RINGTHEORY_CLAIMS_STOP``), and a saved claim
resumes only under the setting that made it.  About 35 s of CPU (measured: 34 s user for
the file), nearly all in the tiny comparisons and the resume check.
"""
import dataclasses
import importlib.util
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
CLAIM_IDS = ("fig1", "inner_edge_onset", "nu_alpha_h_c_over_8")


def _bench():
    spec = importlib.util.spec_from_file_location(
        "bench_stop_rule", ROOT / "benchmarks" / "bench_stop_rule.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    return bench


def _ledger(out, claims_stop):
    from ringtheory.claims import get_claim_function
    from ringtheory.experiments.config import LedgerConfig

    config = LedgerConfig(tiny=True, out=out, progress=False, claims_stop=claims_stop)
    return [get_claim_function(cid)(config).ledger_entry() for cid in CLAIM_IDS]


def _on_off(tmp_path, monkeypatch):
    # the switch is the configuration's field: the environment says the opposite, unheard
    from ringtheory.experiments.config import CLAIMS_STOP_ENV

    monkeypatch.setenv(CLAIMS_STOP_ENV, "1")
    off = _ledger(tmp_path / "off", claims_stop=False)
    monkeypatch.setenv(CLAIMS_STOP_ENV, "0")
    on = _ledger(tmp_path / "on", claims_stop=True)
    return off, on


@pytest.mark.parametrize("value, expected", [(None, True), ("1", True), ("0", False),
                                             (" 0 ", False), ("", True), ("off", True)])
def test_the_environment_gives_the_configs_default_only(monkeypatch, value, expected):
    """RINGTHEORY_CLAIMS_STOP sets the default of LedgerConfig.claims_stop (so the CLI and
    bench_stop_rule keep it as their switch), read when the configuration is made; an
    explicit claims_stop wins, and annulus_settings reads the field, not the environment."""
    from ringtheory.experiments.annulus import annulus_settings
    from ringtheory.experiments.config import CLAIMS_STOP_ENV, LedgerConfig

    if value is None:
        monkeypatch.delenv(CLAIMS_STOP_ENV, raising=False)
    else:
        monkeypatch.setenv(CLAIMS_STOP_ENV, value)
    config = LedgerConfig(tiny=True, progress=False)
    assert config.claims_stop is expected
    monkeypatch.setenv(CLAIMS_STOP_ENV, "1" if value == "0" else "0")  # read once, at construction
    assert config.claims_stop is expected
    rules = [stop for *_, stop in annulus_settings(config)["series"]]
    assert rules == (["claims", "claims", "departed"] if expected
                     else [None, "broken", "departed"])
    for explicit in (True, False):
        assert LedgerConfig(tiny=True, progress=False, claims_stop=explicit).claims_stop is explicit
    with pytest.raises(ValueError, match="claims_stop"):
        LedgerConfig(tiny=True, claims_stop="0")


def test_a_saved_claim_resumes_only_under_its_own_stop_rule(tmp_path):
    """results/<id>.json is keyed by the claim id, the mode and the toolkit version only; a
    fig1 saved with the rule on is not resumed by a ledger with it off (nor the reverse):
    its data["series"] stop rules tell.  A claim that reads no long run resumes either way."""
    import io

    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.paper import run_ledger

    def ledger(claims_stop):
        log = io.StringIO()
        config = LedgerConfig(tiny=True, out=tmp_path, stream=log, claims_stop=claims_stop,
                              verbose=True)   # the claims' lines
        claims = {c.id: c for c in run_ledger(config, ["eq7", "fig1"])}
        return claims, log.getvalue()

    on, _ = ledger(True)
    off, log = ledger(False)
    assert "eq7: resumed from saved result" in log
    assert "fig1: saved result not used" in log and "stop rule on, this ledger has it off" in log
    assert [x["stop_rule"] for x in off["fig1"].data["series"]] == [None, "broken", "departed"]
    again, log = ledger(True)          # the runs of both settings are on disk by now
    assert "stop rule off, this ledger has it on" in log
    assert [x["stop_rule"] for x in again["fig1"].data["series"]] == [
        x["stop_rule"] for x in on["fig1"].data["series"]] == ["claims", "claims", "departed"]
    _, log = ledger(True)
    assert "fig1: resumed from saved result" in log


def test_the_switch_reaches_the_claims_on_a_cluster(tmp_path, monkeypatch, cluster_claim_tasks):
    """run_ledger gives each claim task the ledger's claims_stop: a worker does not take
    it from its own environment."""
    from ringtheory import paper
    from ringtheory.experiments.config import CLAIMS_STOP_ENV, LedgerConfig

    config = LedgerConfig(out=tmp_path, progress=False, tiny=True, claims_stop=False)
    seen = cluster_claim_tasks(config, ["fig1"])
    assert [t.kwargs["claims_stop"] for t in seen] == [False]
    monkeypatch.setenv(CLAIMS_STOP_ENV, "1")     # the worker's environment says on
    got = paper.compute_claim(**seen[0].kwargs)
    assert [x["stop_rule"] for x in got["claim"]["data"]["series"]] == [
        None, "broken", "departed"]


def _series(entries):
    return next(e for e in entries if e["id"] == "fig1")["data"]["series"]


def test_tiny_ledger_same_with_the_rule_on_and_off(tmp_path, monkeypatch):
    off, on = _on_off(tmp_path, monkeypatch)
    assert [x["stop_rule"] for x in _series(off)] == [None, "broken", "departed"]
    assert [x["stop_rule"] for x in _series(on)] == ["claims", "claims", "departed"]
    assert _bench().compare(off, on) == {cid: [] for cid in CLAIM_IDS}
    # every run says why it ended, and the evidence names an early stop's reason
    for x in _series(on):
        assert x["stop_reason"]
    fig1 = next(e for e in on if e["id"] == "fig1")
    assert "stopped: its profile departed: L1 > 0.1 at t =" in fig1["evidence"]


def test_tiny_ledger_same_when_the_rule_stops_early(tmp_path, monkeypatch):
    # "ten revolutions" at 0.1 (the fig1 horizon and the onset window, 0.067-0.15, move
    # together: the rules and the stop read the one ANNULUS) and the snapshot at 0.001 dr
    from ringtheory.experiments import annulus as exp

    monkeypatch.setattr(exp, "ANNULUS", dataclasses.replace(exp.ANNULUS,
                                                             breakup_revolutions=0.1))
    monkeypatch.setattr(exp, "SNAPSHOT_SCATTER", (0.001,))
    off, on = _on_off(tmp_path, monkeypatch)
    s_on, s_off = _series(on), _series(off)
    early = [x for x in s_on if x["stop_rule"] == "claims"]
    assert early and all(x["cost"]["stopped_early"] for x in early)
    assert all(x["stop_reason"].startswith("every reader decided at t =") for x in early)
    assert all("fig1: agreement window ended at 0.1 revolutions" in x["stop_reason"]
               for x in early)
    assert (sum(x["cost"]["steps"] for x in s_on) < sum(x["cost"]["steps"] for x in s_off))
    assert _bench().compare(off, on) == {cid: [] for cid in CLAIM_IDS}


def _made_up(n_samples=12):
    from ringtheory.experiments.annulus import revolution_r1

    rev = revolution_r1()
    t = rev * np.arange(1.0, n_samples + 1.0)
    # ring 0 breaks up first, near eight revolutions; ring 1 a revolution later
    sc = np.array([[1e-3 * 3.0 ** (k - 2), 1e-3 * 3.0 ** (k - 3)] for k in range(n_samples)])
    return rev, t, np.minimum(sc, 5.0)


def test_each_reader_decides_at_its_own_time():
    from ringtheory.experiments.annulus import first_crossing, readers_decided

    rev, t, sc = _made_up()
    l1 = np.linspace(0.01, 0.2, len(t))
    first = {}
    for k in range(1, len(t) + 1):
        for reader, why in readers_decided(t[:k], sc[:k], l1[:k]).items():
            if why and reader not in first:
                first[reader] = k - 1
    # fig1: at the first sample at or past ring 0's crossing of 0.1 dr
    b = first_crossing(t, sc[:, 0], 0.1)
    assert t[first["fig1"]] >= b > t[first["fig1"] - 1]
    # and says so, with the break-up's time (not "ten revolutions": b is before them)
    why = readers_decided(t, sc, l1)["fig1"]
    assert why.startswith("agreement window ended at the inner-edge break-up"), why
    assert f"{b / rev:.2f} rev" in why
    # inner_edge_onset: every ring past 0.3 dr; departure: L1 past 0.1; figures: 1 dr
    assert first["inner_edge_onset"] == int(np.argmax(sc[:, 1] >= 0.3))
    assert first["departure_scaling"] == int(np.argmax(l1 >= 0.1))
    assert first["figures"] == int(np.argmax(sc.max(axis=1) >= 1.0))


def test_a_run_without_a_break_up_waits_for_ten_revolutions_and_the_onset_window():
    from ringtheory.experiments.annulus import onset_window, readers_decided, revolution_r1

    rev = revolution_r1()
    t = rev * np.arange(0.5, 16.0, 0.5)
    sc = np.full((len(t), 3), 0.01)
    open_at = [k for k in range(1, len(t) + 1)
               if readers_decided(t[:k], sc[:k])["fig1"] is None]
    assert t[max(open_at) - 1] < 10 * rev <= t[max(open_at)]
    ie = [readers_decided(t[:k], sc[:k])["inner_edge_onset"] for k in range(1, len(t) + 1)]
    k = next(i for i, v in enumerate(ie) if v)
    assert t[k] >= onset_window()[1] * rev * (1 - 1e-12) > t[k - 1]
    assert "not at 0.1 dr by the onset window's end" in ie[k]
    # no ring at a whole dr: the snapshot figure keeps the run to its end
    assert readers_decided(t, sc)["figures"] is None


def test_the_stop_reads_the_rules_constants():
    """The stop rule's thresholds, horizon and window are the rules' own: one constant
    moves both."""
    from ringtheory import criteria
    from ringtheory.claims.annulus import INNER_EDGE_RULE
    from ringtheory.claims.annulus_analysis import AGREEMENT, annulus_window
    from ringtheory.experiments import annulus as exp

    assert exp.INNER_EDGE_THRESHOLDS == INNER_EDGE_RULE.per_run.thresholds
    assert criteria.DECIDED_SCATTER == max(criteria.INNER_EDGE_THRESHOLDS)
    assert exp.DEPARTED_L1 == max(criteria.L1_LEVELS)
    assert AGREEMENT.tolerance == criteria.L1_LEVELS[0]
    rev, t, sc = _made_up()
    b = exp.first_crossing(t, sc[:, 0], criteria.BREAKUP_SCATTER)
    w = annulus_window(b)
    decided = [exp.readers_decided(t[:k], sc[:k])["fig1"] is not None
               for k in range(1, len(t) + 1)]
    assert decided == [bool(tk >= w.horizon_t * (1 - 1e-9)) for tk in t]


@pytest.mark.parametrize("breakup_revolutions", [5.0, 20.0])
def test_moving_ten_revolutions_moves_the_rule_and_the_stop(monkeypatch, breakup_revolutions):
    from ringtheory.claims.annulus_analysis import annulus_window
    from ringtheory.experiments import annulus as exp

    monkeypatch.setattr(exp, "ANNULUS", dataclasses.replace(
        exp.ANNULUS, breakup_revolutions=breakup_revolutions))
    rev = exp.revolution_r1()
    t = rev * np.arange(0.5, 40.0, 0.5)
    sc = np.full((len(t), 2), 0.01)  # no break-up: the horizon is "ten" revolutions
    horizon = annulus_window(None).horizon_t
    assert horizon == pytest.approx(breakup_revolutions * rev)
    first = next(k for k in range(1, len(t) + 1)
                 if exp.readers_decided(t[:k], sc[:k])["fig1"])
    assert t[first - 1] >= horizon * (1 - 1e-9) > t[first - 2]
    # and the onset window's end, where a run without a break-up is decided
    k = next(k for k in range(1, len(t) + 1)
             if exp.readers_decided(t[:k], sc[:k])["inner_edge_onset"])
    assert t[k - 1] == pytest.approx(breakup_revolutions * exp.ONSET_FACTOR * rev)


def test_an_old_folder_without_a_reason_names_its_rule(tmp_path):
    import json

    from ringtheory.engine import END_FILE
    from ringtheory.experiments.annulus import _why_it_ended

    (tmp_path / END_FILE).write_text(json.dumps({"stopped_at": 2.0}))
    records = [{"t": 1.0}, {"t": 2.0}]
    assert _why_it_ended(tmp_path, "broken", records, [1.0, 2.0, 3.0], False, 1.0) == (
        "every ring's rms scatter beyond one dr at t = 2 (0.44 rev)")
    assert _why_it_ended(tmp_path, None, records, [1.0, 2.0], False, 1.0).startswith(
        "ran to its last checkpoint")
