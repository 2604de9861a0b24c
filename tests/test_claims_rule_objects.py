"""The measured claims' rules as objects (:mod:`ringtheory.claims.rules` and the rule objects
of the claims modules): each can give each of its verdicts, its sentence names the values of
its constants, and no rule over a time series passes on a part of the window it reads.

All on made-up evidence: well under a second.
"""
import dataclasses

import pytest

from ringtheory import criteria
from ringtheory.claims import annulus, annulus_cut, annulus_setup, double_ring, reynolds, ring
from ringtheory.claims.annulus_analysis import AGREEMENT, agreement, annulus_window
from ringtheory.claims.rules import AllOf, AnyRun, RatioWithin, Rule, Window, WithinUntil
from ringtheory.experiments.annulus import revolution_r1
from ringtheory.paper_setup import ANNULUS, DOUBLE_RING, RING

REV = revolution_r1()

#: every rule object a measured claim prints, by claim id
RULES = {
    "fig1": annulus.FIG1_RULE,
    "inner_edge_onset": annulus.INNER_EDGE_RULE,
    "nu_alpha_h_c_over_8": annulus.NU_RULE,
    "annulus_setup_variants": annulus_setup.VARIANTS_RULE,
    "annulus_torque": annulus_setup.TORQUE_RULE,
    "inner_edge_mechanism": annulus_setup.MECHANISM_RULE,
    "breakup_kernel_cut": annulus_cut.KernelCutRule(0.1),
    "double_ring_2h": double_ring.DOUBLE_RING_RULE,
    "ring_growth_sph": ring.GROWTH_RULE,
    "ring_onset": ring.ONSET_RULE,
    "fig2": ring.FIG2_ROUNDOFF_RULE,
}


#: rules that carry the hook without declaring mutations (none left)
HOOK_ONLY = set()


@pytest.mark.parametrize("claim_id", sorted(RULES))
def test_every_rule_declares_its_mutations_and_a_made_up_input(claim_id):
    from ringtheory.checks.rules import Mutation

    rule = RULES[claim_id]
    if claim_id in HOOK_ONLY:
        assert rule.mutations() == ()
        return
    mutations = rule.mutations()
    assert mutations and all(isinstance(m, Mutation) and m.name for m in mutations)
    assert len({m.name for m in mutations}) == len(mutations)
    assert isinstance(rule.reference(), tuple)


@pytest.mark.parametrize("claim_id", sorted(RULES))
def test_every_rule_is_a_rule_with_a_sentence(claim_id):
    rule = RULES[claim_id]
    assert isinstance(rule, Rule)
    sentence = rule.sentence()
    assert sentence.startswith("Verdict rule: confirmed if") and sentence.endswith(".")
    assert "not reproduced" in sentence


# --- the sentence names the constants: change one, the sentence changes --------------------
@pytest.mark.parametrize("rule, field, value, words", [
    (AGREEMENT, "tolerance", 0.07, "L1 <= 0.07"),
    (annulus_setup.TORQUE_RULE, "tolerance", 0.2, "within 20% of 1"),
    (annulus.NU_RULE, "rtol", 0.08, "within 0.08 of 1"),
    (annulus.INNER_EDGE_RULE.per_run, "factor", 2.0, "within a factor 2 of 10 revolutions (5.0-20"),
    (annulus.INNER_EDGE_RULE.per_run, "thresholds", (0.2, 0.5), "at 0.2 and 0.5 dr"),
    (annulus_cut.KernelCutRule(0.1), "tolerance", 0.3, "agree within 0.3 revolution"),
    (annulus_cut.KernelCutRule(0.1), "rate_rtol", 0.2, "within 20 % of the largest"),
    (annulus_cut.KernelCutRule(0.1), "seed_exponent", 0.8, "with p below 0.8"),
    (double_ring.DOUBLE_RING_RULE, "merged_orbits", 9.0, "by the printed 9 orbits"),
    (double_ring.DOUBLE_RING_RULE, "about_factor", 2.0, "within 2.00-8: a factor 2"),
    (double_ring.DOUBLE_RING_RULE, "together_rtol", 0.2, "agree within 20 %"),
    (ring.GROWTH_RULE, "rtol", 0.02, "within 2 % of (15)"),
    (ring.ONSET_RULE, "rtol", 0.25, "within 25 % of the linear prediction"),
    (ring.ONSET_RULE, "factor", 2.0, "factor 2 of the printed 4 periods (2 .. 8)"),
    (ring.FIG2_RULE, "growth", 4.0, "grows 4x or more"),
    (reynolds.PrintedStatement(), "tolerance", 0.07, "L1 <= 0.07"),
    (reynolds.OnsetShift(("cut 3h",)), "method_variants", ("dt/2",), "changes (dt/2;"),
    (reynolds.BreakupOrigin(), "slower", 20.0, "grows at least 20x slower"),
    (reynolds.BreakupOrigin(), "k_over_n", 0.4, "k >= 0.4 n"),
    (reynolds.BreakupOrigin(), "continuum_rtol", 0.5, "within 50% of the SPH rate"),
    (reynolds.SpiralPresent(), "over_spreading", 3.0, "faster than 3 x 3 nu"),
])
def test_describe_names_the_values_of_its_constants(rule, field, value, words):
    assert words not in rule.describe()
    changed = dataclasses.replace(rule, **{field: value})
    assert words in changed.describe(), changed.describe()


def test_the_sentences_hold_the_criteria_and_the_printed_numbers():
    assert f"L1 <= {criteria.L1_TOLERANCE:g}" in annulus.FIG1_RULE.describe()
    low = ANNULUS.breakup_revolutions / criteria.ONSET_FACTOR
    assert f"no earlier than {low:.1f} revolutions" in annulus.FIG1_RULE.describe()
    assert annulus.FIG1_RULE.describe() != annulus_setup.VARIANTS_RULE.describe()
    assert AGREEMENT.statement() in annulus_setup.VARIANTS_RULE.describe()  # one per-run rule
    assert f"after about {DOUBLE_RING.onset_periods:g}" in double_ring.DOUBLE_RING_RULE.describe()
    assert f"{RING.fig2_periods[2]:g} periods" in ring.FIG2_RULE.describe()
    assert ring.FIG2_RULE.describe()[13:] in ring.FIG2_ROUNDOFF_RULE.describe()
    assert f"> {criteria.ISOLATION_GAP:g} h" in annulus_setup.MECHANISM_RULE.describe()


# --- the window: reached, late enough, no pass on a sub-interval -------------------------------
def _series(revolutions, l1=0.01, step=0.25):
    t = [k * step * REV for k in range(int(round(revolutions / step)) + 1)]
    return t, [l1] * len(t)


def test_window_reached_and_late_enough():
    w = annulus_window(11 * REV)
    assert w.horizon_t == pytest.approx(10 * REV) and w.late_enough
    assert not annulus_window(2 * REV).late_enough            # a break-up long before ten
    assert w.reached(_series(10)[0]) and not w.reached(_series(9)[0])


@pytest.mark.parametrize("revolutions, breakup, holds", [
    (12, 11, True),          # agrees to ten revolutions, breaks up after
    (9.5, None, False),      # stops before its horizon: the rest is unread
    (12, 2, False),          # agrees until an early break-up: a sub-interval of "ten"
    (12, 8, True),           # a break-up inside the onset window ends it
])
def test_agreement_never_passes_on_a_sub_interval(revolutions, breakup, holds):
    t, l1 = _series(revolutions)
    a = agreement(t, l1, None if breakup is None else breakup * REV)
    assert a["holds"] is holds
    assert annulus.FIG1_RULE([a["holds"]]) == ("confirmed" if holds else "not reproduced")


def test_torque_rule_needs_its_horizon_and_every_sample():
    t = [0.0, 1.0, 2.0]
    assert annulus_setup.torque_verdict(t, [1.0, 1.05, 0.95], 2.0)[0] == "confirmed"
    assert annulus_setup.torque_verdict(t, [1.0, 1.2, 1.0], 2.0)[0] == "not reproduced"
    assert annulus_setup.torque_verdict(t, [1.0, float("nan"), 1.0], 2.0)[0] == "not reproduced"
    assert annulus_setup.torque_verdict(t[:2], [1.0, 1.0], 2.0)[0] == "not reproduced"
    a = annulus_setup.TORQUE_RULE.assess(t, [1.0, 1.0, 1.0], Window(2.0))
    assert annulus_setup.TORQUE_RULE(a) == "confirmed"


# --- each rule object can give each of its verdicts --------------------------------------------
def test_within_until_and_window_objects():
    rule = WithinUntil("x", 1.0)
    assert rule(rule.assess([0, 1], [0.5, 0.9], Window(1.0))) == "confirmed"
    assert rule(rule.assess([0, 1], [0.5, 1.1], Window(1.0))) == "not reproduced"
    assert rule(rule.assess([0, 1], [0.5, 0.9], Window(1.0, earliest_t=2.0))) == "not reproduced"
    assert rule(rule.assess([], [], Window(0.0))) == "not reproduced"          # no sample


def test_any_run_names_the_runs_that_meet_it():
    rule = AnyRun("run", "x", why="y")
    assert rule([False, True]) == "confirmed" and rule([False]) == "not reproduced"
    assert rule([]) == "not reproduced"
    assert rule.evidence(["a", "b"], [False, True]) == "Runs that meet the rule: b."
    assert rule.evidence(["a"], [False]) == "No run meets the rule."


@pytest.mark.parametrize("ratio, want", [(1.02, "confirmed"), (0.7, "corrected"),
                                         (float("nan"), "not reproduced"), (None, "not reproduced")])
def test_ratio_rule_gives_each_verdict(ratio, want):
    assert RatioWithin("r", 0.05)(ratio) == want


def test_all_of_needs_every_test():
    rule = annulus_setup.MECHANISM_RULE
    names = [n for n, _ in rule.tests]
    assert rule(dict.fromkeys(names, True)) == "confirmed"
    for name in names:
        assert rule({**dict.fromkeys(names, True), name: False}) == "not reproduced"
    assert AllOf((("a", "A"),))({}) == "not reproduced"


def _onsets(r0, others=(None, None), r0_03=None):
    return {"onsets": {"0.1": [r0, *others], "0.3": [r0_03 or r0, *others]}}


def test_inner_edge_rule_gives_both_verdicts():
    rule = annulus.INNER_EDGE_RULE
    good, early, outer_first = _onsets(10.0), _onsets(3.0), _onsets(10.0, (9.0, 12.0))
    assert rule([rule.per_run.holds(x) for x in (early, good)]) == "confirmed"
    assert rule([rule.per_run.holds(x) for x in (early, outer_first)]) == "not reproduced"
    assert not rule.per_run.holds(_onsets(None))                # no break-up: cannot confirm


def test_kernel_cut_rule_gives_both_verdicts():
    g = {"rate_per_rev": 7.3, "seed_dr": 1e-9}
    runs = [{"cut": 3.0, "onsets": {"0.1": 9.0, "0.3": 10.0}, "growth": g},
            {"cut": 4.0, "onsets": {"0.1": 9.05, "0.3": 10.0}, "growth": g}]
    assert annulus_cut.KernelCutRule(0.1)(runs) == "confirmed"
    assert annulus_cut.KernelCutRule(0.01)(runs) == "not reproduced"        # not converged
    far = [dict(r, onsets={"0.1": 30.0, "0.3": 31.0}) for r in runs]
    assert annulus_cut.KernelCutRule(0.1)(far) == "not reproduced"           # not near ten


def test_double_ring_rule_gives_both_verdicts():
    rule = double_ring.DOUBLE_RING_RULE
    below = {"separation_h": 1.0, "onset_periods": [4.0, 4.1], "max_separation_h": 1.1}
    above = {"separation_h": 3.0, "onset_periods": [3.9, 4.6],
             "onset_own_periods": [4.1, 4.3], "indistinguishable_periods": 7.5}
    assert rule(rule.tests([below, above])) == "confirmed"
    late = dict(above, indistinguishable_periods=9.0)                     # merged after 8
    assert rule(rule.tests([below, late])) == "not reproduced"
    lenient = dataclasses.replace(rule, merged_orbits=10.0)              # the constant decides
    assert lenient(lenient.tests([below, late])) == "confirmed"
    assert rule(rule.tests([above])) == "not reproduced"                  # no run below 2h


def test_ring_rules_give_each_verdict():
    rows = [{"measured": 1.0, "paper": 1.005, "full": 0.999}]
    assert ring.GROWTH_RULE(rows) == "confirmed"
    assert ring.GROWTH_RULE([dict(rows[0], paper=1.05)]) == "corrected"
    assert ring.GROWTH_RULE([dict(rows[0], paper=1.05, full=1.05)]) == "not reproduced"
    onset = [{"measured_periods": 4.1, "predicted_periods": 4.0}]
    f32 = {"precision": "float32", "measured_periods": 4.9, "predicted_periods": 5.0}
    assert ring.ONSET_RULE(onset, [f32]) == "confirmed"
    assert ring.ONSET_RULE(onset, [dict(f32, measured_periods=6.2)]) == "not reproduced"
    assert ring.ONSET_RULE(onset, []) == "not reproduced"          # no round-off seed read
    w, e, p = [1e-4, 2e-3, 1e-2], [3e-4, 5e-4, 2e-3], (0.2, 4.1, 5.8)
    assert ring.FIG2_RULE(w, e, 2.2e-3, p) == "confirmed"
    assert ring.FIG2_RULE(w, e, 2.2e-3, (0.2, 1.0, 5.8)) == "not reproduced"    # not printed
    assert dataclasses.replace(ring.FIG2_RULE, growth=6.0)(w, e, 2.2e-3, p) == "not reproduced"
