"""Every SPH-backed claim's rule faces its mutations: the verdict changes where the paper
would then be wrong, and a rule that survives every mutation is reported as one that
cannot fail at its tolerance (``falsifiable`` False, not counted among the confirmations).

The evidence is made up in the shape of each rule's input (the rule's ``reference()``,
on which the paper's statement holds) or is the quick ledger's measured numbers, as
tests/test_claims_rules.py uses them; nothing here runs a simulation but the tiny claims
at the end.  Well under a second, but for those.
"""
import dataclasses
import tempfile

import pytest

from ringtheory.checks.rules import CONFIRMED, Mutation
from ringtheory.claims import (
    Claim,
    LedgerConfig,
    annulus,
    annulus_cut,
    annulus_setup,
    double_ring,
    reynolds,
    ring,
)
from ringtheory.claims.annulus_analysis import thin_disc_sentence, thin_disc_validity
from ringtheory.claims.rules import Rule, cannot_fail_sentence
from ringtheory.paper_setup import ANNULUS


def _verdicts(rule, args, verdict=None):
    """``{mutation name: verdict}`` of ``rule``'s mutations applied to ``args``."""
    verdict = verdict or rule
    return {m.name: verdict(*m(*args)) for m in rule.mutations()}


def _fig1(xs):
    return annulus.fig1_verdict(xs)[0]


def _variants(runs):
    return annulus_setup.variants_verdict(annulus_setup.with_agreement(runs))


def _torque(t, fraction, horizon):
    return annulus_setup.torque_verdict(t, fraction, horizon)[0]


def _mechanism(*args):
    return annulus_setup.mechanism_verdict(*args)[0]


_REYNOLDS = reynolds.HoldsForSomeGM(reynolds.PrintedStatement(), "7 rings, h = 1.5 dr",
                                    ("dt/2", "cut 3h", "cut 4h"))

#: claim id -> (rule, verdict function of the rule's input or None for the rule itself,
#: the mutations that must flip a confirmed verdict, those that must not: they lie
#: inside the rule's tolerance, which the ledger then says)
CASES = {
    "ring_growth_sph": (ring.GROWTH_RULE, None,
                        {"measured growth rates x 0.8", "measured growth rates x 1.2"}, set()),
    "ring_onset": (ring.ONSET_RULE, None,
                   {"SPH onsets x 1.2 (off the linear prediction)",
                    "SPH onsets x 0.8 (off the linear prediction)"},
                   # at the printed four periods the factor-1.5 window ("about four") holds
                   # the onset under +-20 % in the rate (3.3, 5.0) and a tenfold seed (one
                   # period per decade at 2.37 e-folds per period): on the measured float32
                   # onset (4.9) the slower rate flips it (below)
                   {"growth rate x 1.2 (every onset and its prediction / 1.2)",
                    "growth rate x 0.8 (every onset and its prediction / 0.8)",
                    "round-off seed x 10 (its onsets - ln 10 / the fastest rate)",
                    "round-off seed x 0.1 (its onsets + ln 10 / the fastest rate)"}),
    "fig2": (ring.FIG2_ROUNDOFF_RULE, None,
             {"break-up time +30 % (+1.2 periods)", "break-up time -30 % (-1.2 periods)",
              "seed x 10", "seed x 0.1"}, set()),
    "double_ring_2h": (double_ring.DOUBLE_RING_RULE, double_ring.DOUBLE_RING_RULE.of_rows,
                       {"rings > 2h apart never merge",
                        "rings < 2h apart break up apart (outer onset +30 %)"},
                       # "after four rotation periods" is read within a factor 1.5
                       {"break-up times +30 %", "break-up times -30 %"}),
    "fig1": (annulus.FIG1_RULE, _fig1,
             {"L1 + 0.05 (the profile further off the solution)", "break-up x 0.5"},
             {"break-up x 1.3", "break-up x 0.7"}),
    "inner_edge_onset": (annulus.INNER_EDGE_RULE, annulus.inner_edge_verdict,
                         {"ring 1 breaks up 10 % before ring 0", "break-up x 0.5"},
                         {"break-up x 1.3", "break-up x 0.7"}),
    "annulus_setup_variants": (annulus_setup.VARIANTS_RULE, _variants,
                               {"L1 + 0.05 (the profile further off the solution)",
                                "break-up x 0.5"}, {"break-up x 1.3", "break-up x 0.7"}),
    "annulus_torque": (annulus_setup.TORQUE_RULE, _torque,
                       {"SPH torque x 0.8", "SPH torque x 1.25"}, set()),
    "inner_edge_mechanism": (annulus_setup.MECHANISM_RULE, _mechanism,
                             {"the same drag at apastron as at periastron",
                              "e_na constant (the non-axisymmetric eccentricity not forced "
                              "to grow)",
                              "apastron and periastron gaps exchanged"}, set()),
    "breakup_kernel_cut": (annulus_cut.KernelCutRule(0.1), None,
                           {"the smaller cuts' growth rates x 0.7 (rate not converged)",
                            "every seed x e^(-R^2) (the seed follows the cut's jump)",
                            "the largest cut's onsets moved by 3 tolerances",
                            "break-up x 0.5 at every cut"},
                           {"break-up x 1.3 at every cut", "break-up x 0.7 at every cut"}),
    "fig1_reynolds": (_REYNOLDS, _REYNOLDS.of_runs,
                      {"L1 + 0.05 (the profile further off the solution) in every run",
                       "break-up x 0.5 in every run"},
                      {"break-up x 1.3 in every run", "break-up x 0.7 in every run"}),
}

#: SPH-backed claims whose mutations are tested by a test of their own below
HOOK_ONLY = {"nu_alpha_h_c_over_8": annulus.NU_RULE,
             "breakup_origin": reynolds.BreakupOrigin(),
             "lyubarskij_spiral": reynolds.SpiralPresent()}


def test_every_sph_claim_is_covered():
    from ringtheory.claims import REGISTRY

    sph = {cid for cid, module, _ in REGISTRY if module not in ("theory", "numbers")}
    assert sph == set(CASES) | set(HOOK_ONLY)


@pytest.mark.parametrize("claim_id", sorted(CASES))
def test_the_mutations_flip_the_verdict_where_the_paper_would_be_wrong(claim_id):
    rule, verdict, flips, keeps = CASES[claim_id]
    verdict = verdict or rule
    args = rule.reference()
    assert args is not None, claim_id
    assert verdict(*args) == CONFIRMED, claim_id          # the paper's statement, made up
    got = _verdicts(rule, args, verdict)
    assert set(got) == flips | keeps, got
    assert {name for name, v in got.items() if v != CONFIRMED} == flips, got
    f = rule.falsification(*args, verdict=verdict)
    assert f["falsifiable"] is True and f["tested_on"] == "its own evidence"
    assert all(name in f["mutation"] for name in flips)


# --- the quick ledger's measured numbers ------------------------------------------------------
#: ring_onset's white-noise rows as the quick ledger measured them (noise 1e-9 and 1e-6, two
#: seeds each), and its round-off-seeded rings (float64, float32; fastest linear mode 2.37
#: e-folds per rotation period)
ONSET_ROWS = [{"measured_periods": m, "predicted_periods": p}
              for m, p in ((6.247, 6.221), (6.090, 6.221), (3.234, 3.235), (3.099, 3.235))]
ROUNDOFF = [{"precision": p, "measured_periods": m, "predicted_periods": q, "fastest_rate": 2.37}
            for p, m, q in (("float64", 12.59, 13.43), ("float32", 4.87, 5.02))]


def test_ring_onset_on_the_quick_ledger_numbers():
    rule = ring.ONSET_RULE
    assert rule(ONSET_ROWS, ROUNDOFF) == CONFIRMED
    got = _verdicts(rule, (ONSET_ROWS, ROUNDOFF))
    # the float32 onset 4.87 is near the window's upper edge (6): 20 % slower growth takes
    # it to 6.09 periods, past it; 20 % faster (4.06) stays
    assert got["growth rate x 0.8 (every onset and its prediction / 0.8)"] == "not reproduced"
    assert got["growth rate x 1.2 (every onset and its prediction / 1.2)"] == CONFIRMED
    # a tenfold seed moves it by ln 10 / 2.37 = 0.97 periods: 3.90 and 5.84, both inside
    # (the full propagator puts the tenth seed's prediction at 6.0, on the edge:
    # tests/test_claims_ring.py::test_onset_window_edge_at_a_tenth_of_the_seed)
    seeds = [rule.mutations()[i](ONSET_ROWS, ROUNDOFF)[1][1] for i in (2, 3)]
    assert [round(r["measured_periods"], 2) for r in seeds] == [3.9, 5.84]
    assert got["round-off seed x 10 (its onsets - ln 10 / the fastest rate)"] == CONFIRMED
    assert got["round-off seed x 0.1 (its onsets + ln 10 / the fastest rate)"] == CONFIRMED
    # the comparison with the linear prediction is a real test: SPH 20 % off flips it
    assert got["SPH onsets x 1.2 (off the linear prediction)"] == "not reproduced"
    assert got["SPH onsets x 0.8 (off the linear prediction)"] == "not reproduced"
    # the float64 ring alone (13 periods) is not about four, whatever its seed x 10
    assert rule(ONSET_ROWS, ROUNDOFF[:1]) == "not reproduced"
    f = rule.falsification(ONSET_ROWS, ROUNDOFF)
    assert f["falsifiable"] is True and f["tested_on"] == "its own evidence"
    assert "does not flip it: growth rate x 1.2" in f["mutation"]


def test_fig2_on_the_quick_ledger_numbers():
    # the quick ledger's float32 round-off run (the float64 one is 1e-12 wide at 4.1 periods)
    onset = 2.217e-3
    w, e = [4.20e-8, 3.07e-4, 8.52e-3], [2.90e-4, 2.05e-4, 2.00e-3]
    args = ([(w, e)], onset, (0.2, 4.1, 5.8))
    rule = ring.FIG2_ROUNDOFF_RULE
    assert rule(*args) == "not reproduced"           # 0.14 of the onset width at 4.1 periods
    got = _verdicts(rule, args)
    # the mutation scales the linear widths only: a tenfold seed broadens the ring by 4.1
    # (3.07e-3 > the onset width) but keeps the non-linear 5.8-period width, now under 3x
    # it, so the mutated run stays not reproduced (the simulation with ten times the
    # float32 round-off, tests/test_claims_ring.py, is confirmed)
    assert 10 * w[1] >= onset and w[2] < ring.FIG2_RULE.growth * 10 * w[1]
    assert set(got.values()) == {"not reproduced"}, got
    # not confirmed on its own evidence, so falsifiable; the mutations shown on a made-up run
    f = rule.falsification(*args)
    assert f["falsifiable"] is True and f["tested_on"].startswith("made-up")
    # a break-up 30 % later on the paper-like run: not broadened at 4.1 periods, at the
    # growth rate measured between its first two snapshots
    ref = ring.FIG2_RULE.reference()
    later = ring.FIG2_RULE.mutations()[0]
    assert later(*ref)[0][1] < 0.5 * ref[2]


#: the quick ledger's double rings (fixed h): separations, onsets at 0.9 and in own periods
DR_ROWS = [
    {"separation_h": sep, "onset_periods": list(on), "onset_own_periods": list(own),
     "indistinguishable_periods": None, "max_separation_h": mx,
     "final_distance_over_widths": fd}
    for sep, on, own, mx, fd in (
        (1.0, (4.51, 4.86), (4.59, 4.77), 2.63, 3.26), (1.5, (4.20, 4.55), (4.32, 4.43), 2.69, 3.32),
        (2.5, (3.81, 4.24), (3.99, 4.05), 2.99, 3.37), (3.0, (3.76, 4.28), (3.98, 4.05), 3.29, 3.45))]


def test_double_ring_stands_on_never_merged_not_on_the_2h_drift():
    rule = double_ring.DOUBLE_RING_RULE
    tests = rule.tests(DR_ROWS)
    # the rings below 2h drift past 2h (2.6 h): measured, but not a test of the rule
    assert tests["one_band_below"] is False and "one_band_below" not in rule.RULE_TESTS
    # the one failing test of the rule: above 2h the rings never merged
    assert [n for n in rule.RULE_TESTS if not tests[n]] == ["merged_above"]
    assert rule.of_rows(DR_ROWS) == "not reproduced"
    merged = [dict(r, indistinguishable_periods=7.0) if r["separation_h"] > 2 else r
              for r in DR_ROWS]
    assert rule.of_rows(merged) == CONFIRMED   # had they merged by 8 orbits: confirmed
    assert "does not print that they stay within 2h" in rule.describe()
    # not confirmed on its own evidence, so falsifiable; the mutations shown on made-up runs
    f = rule.falsification(DR_ROWS, verdict=rule.of_rows)
    assert f["falsifiable"] is True and f["tested_on"].startswith("made-up")


# --- the hook for rules rewritten elsewhere ----------------------------------------------------
def test_the_nu_rule_declares_the_sph_viscosity_scaled():
    """SPH nu x 0.8 and x 1.25 (every measured ratio scales with the force's coefficient)
    flip the confirmed verdict; the measured ratios themselves under those alphas are
    tested in tests/test_claims_nu.py."""
    rule = annulus.NU_RULE
    measured = {"patch": 0.977, "decay": 0.977, "torque": 1.023}
    f = rule.falsification(measured)
    assert f["falsifiable"] is True
    assert [m["name"] for m in f["mutations"]] == ["SPH nu x 0.8", "SPH nu x 1.25"]
    assert [m["verdict"] for m in f["mutations"]] == ["not reproduced", "not reproduced"]
    # a rule that failed on its own evidence can fail, whatever it declares
    assert rule.falsification({"patch": 0.7})["falsifiable"] is True


def test_breakup_origin_mutations_flip_the_artifact_reading():
    """On made-up evidence where the paper's reading holds (a lattice mode at section 2's
    rate, a quiet continuum), each declared mutation makes it not confirmed."""
    rule = reynolds.BreakupOrigin()
    args = rule.reference()
    assert rule.of_evidence(*args) == CONFIRMED
    f = rule.falsification(*args, verdict=rule.of_evidence)
    assert f["falsifiable"] is True
    assert all(m["flips"] for m in f["mutations"]), f["mutations"]
    # with no continuum spectrum the answer is undetermined: not confirmed, so falsifiable
    assert rule.falsification(args[0], None, verdict=rule.of_evidence)["falsifiable"] is True


def test_lyubarskij_spiral_rule_can_answer_both_ways():
    rule = reynolds.SpiralPresent()
    assert rule.present([{"m": 1, "rate": 2.0}], spreading_rate=1.2) != rule.present(
        [{"m": 1, "rate": 0.1}], spreading_rate=1.2)


# --- a rule that cannot fail -------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class _Loose(Rule):
    """A made-up rule whose window admits every stated mutation."""

    def describe(self):
        return "confirmed if x lies in 0.01 .. 100, else not reproduced"

    def __call__(self, x):
        return "confirmed" if 0.01 <= x <= 100 else "not reproduced"

    def mutations(self):
        return tuple(Mutation(f"x {f:g}", lambda x, f=f: (f * x,)) for f in (0.1, 10.0))


def test_a_rule_that_survives_every_mutation_cannot_fail():
    f = _Loose().falsification(1.0)
    assert f["falsifiable"] is False
    assert f["mutation"].startswith("cannot fail at this tolerance: does not flip it: x 0.1")
    sentence = cannot_fail_sentence(f)
    assert "cannot fail at this tolerance" in sentence and "not counted" in sentence
    claim = Claim("loose", "c", "p", "t", "confirmed", "e", falsifiable=f["falsifiable"],
                  mutation=f["mutation"])
    assert claim.cannot_fail and claim.ledger_entry()["falsifiable"] is False
    with pytest.raises(ValueError, match="falsifiable"):
        Claim("x", "c", "p", "t", "confirmed", "e", falsifiable="no")


def test_epsilon_claim_cannot_fail():
    from ringtheory.claims import get_claim_function

    claim = get_claim_function("epsilon_4_9")(None)
    assert claim.verdict == "confirmed" and claim.falsifiable is False and claim.cannot_fail
    assert "cannot fail for any plausible epsilon" in claim.evidence
    assert claim.ledger_entry()["falsifiable"] is False


# --- the thin-disc theory at G M = 1 -------------------------------------------------------------
def test_thin_disc_theory_fails_at_gm_1_and_holds_from_the_fair_reynolds_number():
    d = thin_disc_validity()
    # nu/(l^2 Omega(r0)) = 2.5e-4 / (0.025^2 * 0.85^-1.5); Pringle's edge v_r = -3 nu (1/(2
    # r1) - 2 (r1 - r0)/l^2), over v_K = r1^-1/2: computed, here checked by hand
    assert d["nu_over_l2_omega"] == pytest.approx(2.5e-4 / (0.025 ** 2 * 0.85 ** -1.5), rel=1e-12)
    vr = 3 * 2.5e-4 * (1 / (2 * 0.8) - 2 * (0.8 - 0.85) / 0.025 ** 2)
    assert d["edge_vr_over_vk"] == pytest.approx(vr * 0.8 ** 0.5, rel=1e-10)
    assert round(d["nu_over_l2_omega"], 2) == 0.31 and 0.1 < d["edge_vr_over_vk"] < 0.11
    assert d["holds"] is False and d["reynolds"] == pytest.approx(0.8 ** 0.5 / ANNULUS.nu)
    # both fall as 1/sqrt(G M): at the fair G M the worse one is at the tolerance
    fair = thin_disc_validity(d["gm_fair"])
    assert max(fair["nu_over_l2_omega"], fair["edge_vr_over_vk"]) == pytest.approx(0.05)
    assert fair["holds"] and not thin_disc_validity(0.9 * d["gm_fair"])["holds"]
    assert fair["reynolds"] == pytest.approx(d["reynolds_fair"])
    text = thin_disc_sentence(d)
    assert "0.31" in text and "0.11" in text and f"{d['reynolds_fair']:,.0f}" in text
    assert "fig1_reynolds" in text
    with pytest.raises(ValueError, match="gm"):
        thin_disc_validity(-1.0)


@pytest.mark.slow
@pytest.mark.parametrize("claim_id", ["fig1", "inner_edge_onset", "annulus_setup_variants"])
def test_the_annulus_claims_at_gm_1_say_the_thin_disc_theory_fails(claim_id):
    from ringtheory.claims import get_claim_function

    config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    claim = get_claim_function(claim_id)(config)
    assert "the thin-disc theory itself fails here" in claim.evidence
    assert claim.data["thin_disc"]["nu_over_l2_omega"] == pytest.approx(
        thin_disc_validity()["nu_over_l2_omega"])
    assert claim.falsifiable is True and claim.mutation
    assert claim.data["falsification"]["mutation"] == claim.mutation
