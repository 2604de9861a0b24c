"""The annulus across its Reynolds number: the G M <-> Re map, the rules of ``fig1_reynolds``
and ``breakup_origin`` (each shown to give either answer), the laws, and the tiny ledger.
"""
import math

import numpy as np
import pytest

from ringtheory.claims import LedgerConfig
from ringtheory.claims.reynolds import HoldsForSomeGM, OnsetShift, PrintedStatement, _intervals
from ringtheory.experiments.annulus import (
    gm_for_reynolds,
    onset_window,
    reynolds_number,
    series_times,
)
from ringtheory.experiments.annulus_reynolds import power_law, shift_tolerance


def test_reynolds_number_of_the_printed_annulus_and_its_inverse():
    # Re = sqrt(G M r1) / nu: sqrt(0.8) / 2.5e-4 at G M = 1
    assert reynolds_number() == pytest.approx(math.sqrt(0.8) / 2.5e-4, rel=1e-14)
    # Re is linear in sqrt(G M): K^2 G M gives K Re
    assert reynolds_number(100.0) == pytest.approx(10 * reynolds_number(), rel=1e-14)
    for re_ in (3578.0, 1e5, 1e7):
        assert reynolds_number(gm_for_reynolds(re_)) == pytest.approx(re_, rel=1e-12)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_gm_for_reynolds_refuses_a_reynolds_number_that_is_not_positive(bad):
    with pytest.raises(ValueError, match="reynolds"):
        gm_for_reynolds(bad)


def test_series_times_are_revolutions_about_the_given_gm():
    # four times the G M: every checkpoint half as late in code time, same revolutions
    a, b = series_times(2.0), series_times(2.0, gm=4.0)
    assert np.allclose(np.asarray(b) * 2.0, a, rtol=1e-14)


def _run(l1_late, breakup_rev, others_later=True, outward=True, n=4):
    """A synthetic ``data["series"]`` entry at G M = 1, sampled every 0.25 revolutions."""
    rev = 2 * math.pi * 0.8 ** 1.5
    revs = list(np.arange(1, 61) * 0.25)
    t = [x * rev for x in revs]
    l1 = [0.01 if x < 5 else l1_late for x in revs]
    ring0 = breakup_rev
    rest = [ring0 + (0.5 * (k + 1) if outward else -0.1 * (k + 1)) if others_later else ring0 - 1
            for k in range(n - 1)]
    crossing = [ring0] + rest
    onsets = {"0.03": crossing, "0.1": crossing, "0.3": [c + 0.2 for c in crossing],
              "1": [None] * n}
    first = [int(np.argmin(crossing))]
    return {"n_rings": n, "smoothing": "fixed", "h_over_dr": 1.5, "gm": 1.0, "t": t, "l1": l1,
            "revolutions": revs, "breakup_revolutions": ring0, "breakup_rings": first,
            "onsets": onsets, "paused": False}


def test_printed_statement_holds_only_when_every_part_does():
    rule = PrintedStatement()
    good = _run(0.01, 9.0)
    assert rule(good) and all(rule.parts(good).values())
    # each part flipped alone fails the statement
    assert not rule(_run(0.08, 9.0))                           # L1 leaves before the break-up
    assert not rule(_run(0.01, 3.0))                           # break-up before the window
    assert not rule(_run(0.01, 9.0, others_later=False))       # an outer ring first
    bad_order = _run(0.01, 9.0)
    bad_order["onsets"]["0.1"] = [9.0, 14.0, 9.5, 13.0]        # no order across the rings
    assert not rule.parts(bad_order)["outward"]
    lo, hi = onset_window()
    assert f"{lo:.1f}-{hi:.0f}" in rule.describe()


def test_the_units_rule_needs_the_main_run_and_every_convergence_variant():
    rule = HoldsForSomeGM(PrintedStatement(), "21 rings, h = 1.5 dr", ("dt/2", "cut 3h"))
    assert rule([{"x": 1}], {"dt/2": True, "cut 3h": True}) == "confirmed"
    assert rule([{"x": 1}], {"dt/2": True, "cut 3h": False}) == "not reproduced"
    assert rule([], {"dt/2": True, "cut 3h": True}) == "not reproduced"
    assert rule([{"x": 1}], {}) == "not reproduced"
    assert "dt/2, cut 3h" in rule.describe()


def test_the_onset_shift_reading_tells_a_moved_break_up_from_a_converged_one():
    rule = OnsetShift(("cut 3h", "cut 4h"))
    base = _run(0.01, 5.0)
    same = _run(0.01, 5.1)
    moved = _run(0.01, 7.0)
    tol = 0.1
    answer, names = rule.answer(base, {"cut 3h": same, "cut 4h": moved}, tol, same)
    assert answer == "artifact of the method" and names == ["cut 4h"]
    assert rule(answer) == "confirmed"
    answer, names = rule.answer(base, {"cut 3h": same, "cut 4h": same}, tol, same)
    assert answer.startswith("genuine") and names == []
    assert rule(answer) == "not reproduced"
    # a variant that never breaks up has moved
    never = _run(0.01, 5.0)
    never["onsets"]["0.1"] = [None] * 4
    assert rule.answer(base, {"cut 3h": never, "cut 4h": same}, tol, same)[1] == ["cut 3h"]
    # without a break-up of the base run there is no answer
    assert rule.answer(never, {"cut 3h": same, "cut 4h": same}, tol, same)[0] == "undetermined"


def test_shift_tolerance_is_twice_the_larger_of_the_dt_shift_and_the_sampling():
    base, half = _run(0.01, 5.0), _run(0.01, 5.05)
    # sampled every 0.25 rev: 2 * 0.25 / 5 = 0.1 beats 2 * 0.05 / 5 = 0.02
    assert shift_tolerance(base, half) == pytest.approx(0.1)
    half = _run(0.01, 6.0)
    assert shift_tolerance(base, half) == pytest.approx(0.4)


def test_power_law_recovers_an_exact_law_and_needs_two_points():
    x = [1e3, 1e4, 1e5]
    fit = power_law(x, [2.0 * v ** 0.7 for v in x])
    assert fit["exponent"] == pytest.approx(0.7, rel=1e-12)
    assert fit["prefactor"] == pytest.approx(2.0, rel=1e-10)
    assert fit["range"] == [1e3, 1e5]
    assert power_law([1.0, 2.0], [None, 3.0]) is None


def test_intervals_are_maximal_runs_of_consecutive_reynolds_numbers():
    xs = [{"reynolds": r, "gm": (r * 2.5e-4) ** 2 / 0.8, "ok": ok}
          for r, ok in ((1e3, False), (1e4, True), (2e4, True), (5e4, False), (1e5, True))]
    iv = _intervals(xs, lambda x: x["ok"])
    assert [i["reynolds"] for i in iv] == [[1e4, 2e4], [1e5, 1e5]]
    assert iv[0]["bracket"] == [1e3, 5e4] and iv[1]["bracket"] == [5e4, None]
    # nu at G M = 1 that gives the same Re: sqrt(r1) / Re
    assert iv[0]["nu_at_gm1"] == pytest.approx([math.sqrt(0.8) / 2e4, math.sqrt(0.8) / 1e4])


@pytest.fixture(scope="module")
def tiny_claims(tmp_path_factory):
    from ringtheory.claims.reynolds import claim_breakup_origin, claim_fig1_reynolds

    config = LedgerConfig(tiny=True, out=tmp_path_factory.mktemp("rey"), progress=False)
    return config, claim_fig1_reynolds(config), claim_breakup_origin(config)


def test_tiny_ledger_claims_carry_their_rule_sentence_and_numbers(tiny_claims):
    config, units, origin = tiny_claims
    for claim in (units, origin):
        assert claim.data["rule"] in claim.evidence
        assert claim.verdict in ("confirmed", "not reproduced")
        for name in claim.figures:
            assert (config.out / name).is_file()
    series = units.data["series"]
    assert {x["reynolds_factor"] for x in series} == {1.0, 30.0}
    for x in series:
        assert x["reynolds"] == pytest.approx(x["reynolds_factor"] * reynolds_number(), rel=1e-12)
        assert x["gm"] == x["reynolds_factor"] ** 2
        assert x["nu"] == 2.5e-4
    # each part's Re intervals cover exactly the runs where that part held
    for name, parts in units.data["part_intervals"].items():
        for part, ivs in parts.items():
            held = sorted(x["reynolds"] for x in series
                          if units.data["parts"][f"{name} Re {x['reynolds']:.4g}"][part])
            covered = sorted(x["reynolds"] for x in series
                             if any(i["reynolds"][0] <= x["reynolds"] <= i["reynolds"][1]
                                    for i in ivs))
            assert held == covered, (name, part)
    # the verdict is what the rule says of the recorded evidence
    main = [x for x in series if x["reproduces"]]
    variants = units.data["variants_hold"]
    assert (units.verdict == "confirmed") == bool(main and variants and all(variants.values()))
    assert (origin.verdict == "confirmed") == (origin.data["answer"] == "artifact of the method")


def test_the_scan_run_at_gm_1_is_the_long_series_run_itself(tiny_claims):
    # the G M = 1 run of the scan has the same folder name as an unscaled long run would
    # (no _gm suffix), and the scaled one is named by its G M
    config, _, _ = tiny_claims
    names = sorted(p.name for p in (config.out / "runs").iterdir())
    assert any(n.endswith("_gm900") for n in names)
    assert any("decided" in n and "_gm" not in n for n in names)


def test_run_summary_has_exactly_the_declared_fields(tiny_claims):
    from ringtheory.experiments.annulus_reynolds import SUMMARY_FIELDS

    _, units, _ = tiny_claims
    for row in units.data["table"]:
        assert tuple(row) == SUMMARY_FIELDS


def test_a_study_spec_gives_the_ledgers_numbers(tiny_claims, tmp_path):
    # the same task code: a sweep of the tiny scan reproduces the tiny ledger's table, every
    # field but the CPU time
    import json

    from ringtheory import sweep

    _, units, _ = tiny_claims
    spec = tmp_path / "study.json"
    spec.write_text(json.dumps({"experiment": "annulus_reynolds",
                                "fixed": {"n_rings": 3, "revolutions": 0.3},
                                "axes": {"reynolds_factor": [1, 30]}}))
    assert sweep.main([str(spec), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    rows = json.loads((tmp_path / "out" / "table.json").read_text())
    ledger = {r["reynolds"]: r for r in units.data["table"]}
    assert len(rows) == 2
    for row in rows:
        want = ledger[row["reynolds"]]
        for field, value in want.items():
            if field in ("cpu_s", "cpu_us_per_particle_step"):
                continue
            assert row[field] == value, field


@pytest.mark.parametrize("spec, match", [
    ({"experiment": "nope", "axes": {}}, "experiment"),
    ({"experiment": "annulus_reynolds", "t_end": 1.0}, "t_end"),
    ({"experiment": "annulus_reynolds", "fixed": {"bogus": 1}}, "fixed.bogus"),
    ({"experiment": "annulus_reynolds", "observables": ["bogus"]}, "observables"),
])
def test_a_bad_experiment_spec_names_its_field(tmp_path, spec, match):
    import json

    from ringtheory import sweep

    path = tmp_path / "s.json"
    path.write_text(json.dumps(spec))
    with pytest.raises(sweep.SpecError, match=match):
        sweep.load_spec(path)


def test_the_study_files_in_the_repository_load():
    import pathlib

    from ringtheory import sweep

    root = pathlib.Path(__file__).resolve().parents[1] / "studies"
    files = sorted(root.glob("*.json"))
    assert files
    for f in files:
        spec = sweep.load_spec(f)
        assert spec["experiment"] == "annulus_reynolds"


def test_each_explanation_is_supported_only_when_its_timing_fits():
    from edge_growth_support import synthetic_run

    from ringtheory.experiments.annulus_reynolds import (
        COUPLING_EXPLANATION,
        LINEAR_EXPLANATION,
        explanations,
    )

    probe = explanations(synthetic_run(breakup_rev=5.0))
    predicted = probe["linear"]["predicted_revolutions"]
    fits = explanations(synthetic_run(breakup_rev=predicted * 1.1, gap_rev=None))
    assert fits["supported"] == [LINEAR_EXPLANATION]
    late = explanations(synthetic_run(breakup_rev=predicted * 3.0, gap_rev=predicted))
    assert late["supported"] == [COUPLING_EXPLANATION]
    assert late["coupling"]["lead_revolutions"] == pytest.approx(2 * predicted)
    # seeded with the growing mode's own amplitude, not ring 0's scatter (the steady
    # response): the prediction is where the synthetic mode reaches sqrt(2) 0.1 dr
    assert fits["linear"]["seed_dr"] < 1e-3 * fits["linear"]["steady_dr"]
    assert explanations(synthetic_run(breakup_rev=None)) is None


def test_a_decided_run_stops_at_the_window_end_when_ring_0_has_not_broken(tmp_path, monkeypatch):
    # with the onset window's end moved to 0.1 revolutions, a 3-ring run (no break-up in
    # 0.3 revolutions) stops at the first sample at or past 0.1 rev, and says so
    from ringtheory.experiments import annulus as A

    monkeypatch.setattr(A, "onset_window", lambda: (0.05, 0.1))
    config = LedgerConfig(tiny=True, out=tmp_path, progress=False)
    x = A.long_series(config, 3, "fixed", 1.5, "decided", A.series_times(0.3))
    assert x["breakup_revolutions"] is None
    assert x["revolutions"][-1] == pytest.approx(0.1, rel=1e-9)
    assert x["cost"]["stopped_early"]
    # the same run under the "broken" rule goes on to its end
    y = A.long_series(config, 3, "fixed", 1.5, "broken", A.series_times(0.3))
    assert y["revolutions"][-1] == pytest.approx(0.3, rel=1e-9)
