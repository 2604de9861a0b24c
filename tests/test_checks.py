"""The checks layer: one registry, and every verdict able to come out otherwise.

Each row's verdict is what its rule says about (derived, printed).  The
mutation tests below show that for every row: a comparison becomes
``confirmed`` when the printed form is replaced by the derived one and
``corrected`` when it is perturbed; a criterion flips between ``confirmed``
and ``not reproduced`` when its evidence is pushed past the rule.  A new row
without a mutation here fails :func:`test_every_row_has_a_mutation`.
"""
import numpy as np
import pytest
import sympy as sp

from ringtheory import checks
from ringtheory._report import VERDICTS
from ringtheory.checks.rules import Close, Equal, Holds, SymbolicEqual, count_verdicts, least_favourable

COMPARISONS = (SymbolicEqual, Equal, Close)


@pytest.fixture(scope="module")
def evidence():
    """``{id: (derived, printed)}`` for every row, each computed once."""
    return {cid: (row.derived(), row.printed()) for cid, row in checks.rows().items()}


def _perturbed(value, rule):
    """A printed form that differs from ``value`` by more than the rule allows."""
    if isinstance(rule, Close):
        v = np.asarray(value, dtype=float)
        return v + 10 * (rule.atol + rule.rtol * float(np.max(np.abs(v)))) + 1e-3 * (1 + np.abs(v))
    if isinstance(rule, Equal):
        return {**value, "extra root": 1} if isinstance(value, dict) else ("not", value)
    if isinstance(value, (tuple, list)):
        return (_perturbed(value[0], rule),) + tuple(value[1:])
    return value + sp.Symbol("mutation")


#: criterion rows: evidence pushed past the rule (flips the verdict whichever it is now)
BREAK = {
    "greens_function_solution": lambda d: {**d, "solves": not d["solves"]},
    "pringle_vr": lambda d: {**d, "from_solution": d["from_vr"] * (1.01 if np.allclose(
        d["from_solution"], d["from_vr"], rtol=1e-4) else 1.0)},
    "eq18_exact": lambda d: {**d, "min_growing": 0 if d["min_growing"] else 1},
    "eq18_validity": lambda d: {**d, "err_small": d["second_order_estimate"] * (
        1.0 if abs(d["err_small"] / d["second_order_estimate"] - 1) > 0.01 else 1.5)},
    "continuum_limits": lambda d: {**d, "local": 0.01 if d["local"] > 0.1 else 0.5},
    "stability_2Phi_minus_Psi": lambda d: {**d, "worst_exact_rate": -1e-3 if d[
        "worst_exact_rate"] >= 0 else 1e-3},
    "stability_2Phi_plus_Psi": lambda d: {**d, "counterexamples": 0 if d["counterexamples"]
                                          else 1},
    "epsilon_4_9": lambda d: {**d, "h_over_dtheta": 1.0 if not 0.5 <= d["h_over_dtheta"] <= 2
                              else 3.0},
    "gamma_small": lambda d: {**d, "first_order_error": 0.01 if abs(d["first_order_error"]) > 0.1
                              else 0.5},
    "short_wavelength_fastest": lambda d: [d[0] - 1] + list(d[1:]),
}


def test_registry_is_keyed_by_unique_ids_in_paper_order():
    ids = [row.id for section in checks.SECTIONS for row in checks.section_rows(section)]
    assert ids == list(checks.rows())
    assert len(ids) == len(set(ids))
    with pytest.raises(ValueError, match="check_id"):
        checks.get("eq99")


def test_every_row_has_a_mutation():
    for cid, row in checks.rows().items():
        assert isinstance(row.rule, COMPARISONS) or cid in BREAK, cid
    assert set(BREAK) <= set(checks.rows())


@pytest.mark.parametrize("cid", [c for c, r in checks.rows().items()
                                 if isinstance(r.rule, COMPARISONS)])
def test_comparison_confirms_the_derived_form_and_corrects_a_perturbed_one(cid, evidence):
    row = checks.get(cid)
    derived, printed = evidence[cid]
    assert row.evaluate(derived=derived, printed=derived).verdict == "confirmed"
    assert row.evaluate(derived=derived, printed=_perturbed(derived, row.rule)).verdict == "corrected"
    # the report's verdict is the rule applied to the computed evidence
    assert checks.result(cid).verdict == row.rule(derived, printed)


@pytest.mark.parametrize("cid", sorted(BREAK))
def test_criterion_flips_when_its_evidence_crosses_the_rule(cid, evidence):
    row = checks.get(cid)
    derived, printed = evidence[cid]
    now = row.evaluate(derived=derived, printed=printed).verdict
    flipped = row.evaluate(derived=BREAK[cid](derived), printed=printed).verdict
    assert {now, flipped} == {"confirmed", "not reproduced"}, (now, flipped)
    assert checks.result(cid).verdict == now


def test_the_stated_corrections_are_computed(evidence):
    # what the paper prints and the toolkit derives differ here; each verdict comes
    # from its rule, and the mutation tests above show it could have been 'confirmed'
    got = {cid: checks.result(cid).verdict for cid in
           ("eq2", "eq15_full", "k0_force", "epicyclic_damping", "A4_reduction", "eq19",
            "eq20", "tau_nu", "A4_spectrum")}
    assert set(got.values()) == {"corrected"}, got
    # tau_nu: the fully corrected time scale (factor 4 of (19), c in ring units) at hk = 1
    d, p = evidence["tau_nu"]
    assert 0.78 < d < 0.80 and p == 1.178


def test_rule_helpers():
    assert least_favourable(["confirmed", "not reproduced", "corrected"]) == "not reproduced"
    assert least_favourable(["confirmed", "corrected"]) == "corrected"
    with pytest.raises(ValueError):
        least_favourable([])

    class V:
        def __init__(self, verdict):
            self.verdict = verdict

    assert count_verdicts([V("corrected"), V("confirmed"), V("corrected")]) == {
        "corrected": 2, "confirmed": 1}
    assert Holds(lambda d, p: d > 0, "positive")(1, None) == VERDICTS[0]
    assert Close(rtol=1e-3)(1.0005, 1.0) == "confirmed"
    assert Close(rtol=1e-3)(1.002, 1.0) == "corrected"
    assert Close(atol=0.05)(5.36, 5.4) == "confirmed"
    assert Close()(np.ones(2), np.ones(3)) == "corrected"      # shapes differ


def test_every_row_states_whether_it_can_fail():
    # each criterion declares the mutations under which the paper would be wrong (a
    # comparison has one: the printed form changed), so no row is left unassessed
    for cid, row in checks.rows().items():
        assert row.row_mutations(), cid
        check = checks.result(cid)
        assert check.falsifiable in (True, False), cid
        assert check.mutation, cid


def test_epsilon_4_9_cannot_fail_for_any_plausible_epsilon():
    check = checks.result("epsilon_4_9")
    assert check.verdict == "confirmed" and check.falsifiable is False
    assert check.mutation.startswith("cannot fail at this tolerance")
    # the passing range of epsilon is computed: 1/pi (no h gives less) to about 1.13
    lo, hi = check.data["passing_epsilon"]
    assert check.data["epsilon_floor"] == pytest.approx(1 / np.pi)
    assert 1 / np.pi < lo < 0.34 and 1.1 < hi < 1.15
    assert "cannot fail for any plausible epsilon" in check.note
    # each mutation still gives an h of order the spacing
    row = checks.get("epsilon_4_9")
    d, p = row.derived(), row.printed()
    for m in row.row_mutations():
        assert row.rule(*m(d, p)) == "confirmed", m.name
    # while an epsilon above the range would fail it: the rule is an inversion, not a test
    from ringtheory.checks.section2_sums import _epsilon
    assert row.rule(_epsilon(1.2 * hi), p) == "not reproduced"
