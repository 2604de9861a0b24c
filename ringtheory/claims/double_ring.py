"""Two concentric rings closer and farther apart than 2h (section 3).

The paper: with separation < 2h "the two rings acted as one and were
disturbed in a similar manner as was the one ring system"; with separation
> 2h "the inner ring broke up first after four rotation periods, followed by
the outer ring at its equivalent rotational phase. The two rings were
indistinguishable after eight orbits."

Runs (the experiment :mod:`ringtheory.experiments.double_ring`; nothing here runs one):
``ringtheory.sph.double_ring(separation, n=200, radius=0.9)`` with the
single ring's h (epsilon = 4/9), alpha = 0.07, c = 0.05 and the noise that
gives the single ring its 4-period onset (``ringtheory.experiments.ring``), for
separations 1, 1.5 (< 2h) and 2.5, 3 (> 2h), to 10 rotation periods, with the
fixed h; and again with the adaptive h of section 4 (quick mode: at 1.5 and 2.5 h) (``smoothing="adaptive"``:
h_i from the number density, calibrated so that h_i = h at t = 0; the separation is
in units of that nominal h).  The verdict is the paper's statement, tested on the
fixed-h runs (the paper's method); the evidence says whether the adaptive runs
would give the same verdict under the same rule.

Design notes: ``docs/design/claims_double_ring.rst``.
"""
from __future__ import annotations

from dataclasses import dataclass

from ringtheory.checks.rules import criterion
from ringtheory.claims import Claim
from ringtheory.claims.rules import Mutation, Rule, cannot_fail_sentence, flag_fields
from ringtheory.criteria import ABOUT_FACTOR, DOUBLE_PHASE_RTOL, DOUBLE_TOGETHER_RTOL
from ringtheory.experiments.double_ring import double_ring_series
from ringtheory.paper_setup import DOUBLE_RING

__all__ = ["ABOUT_FACTOR", "DOUBLE_RING_RULE", "DoubleRingRule", "double_ring_verdict",
           "claim_double_ring_2h", "onset_window"]


@dataclass(frozen=True)
class DoubleRingRule(Rule):
    """The ``double_ring_2h`` rule: the paper's sentences on two rings either side of 2h,
    with the printed numbers of :data:`~ringtheory.paper_setup.DOUBLE_RING` and the
    tolerances of :mod:`ringtheory.criteria`.

    :meth:`tests` gives the four tests of the rule on the rows (each over the runs on its
    side of ``threshold_h``; a side without runs fails) and, for the evidence only,
    ``one_band_below`` (the rings below 2h never drift more than 2h apart: a reading the
    paper does not print, so not part of the verdict); the call gives the verdict from the
    rule's four.

    Examples
    --------
    >>> from ringtheory.claims.double_ring import DoubleRingRule
    >>> rule = DoubleRingRule()
    >>> below = {"separation_h": 1.0, "onset_periods": [4.0, 4.1], "max_separation_h": 1.1}
    >>> above = {"separation_h": 3.0, "onset_periods": [3.9, 4.6],
    ...          "onset_own_periods": [4.1, 4.3], "indistinguishable_periods": 7.5}
    >>> rule(rule.tests([below, above])), rule(rule.tests([below]))
    ('confirmed', 'not reproduced')
    >>> far = dict(below, max_separation_h=2.6)     # drifted past 2h: reported, not tested
    >>> rule.tests([far, above])["one_band_below"], rule.of_rows([far, above])
    (False, 'confirmed')
    >>> "within 10 %" in DoubleRingRule(together_rtol=0.1).describe()
    True
    """

    threshold_h: float = DOUBLE_RING.threshold_h
    onset_periods: float = DOUBLE_RING.onset_periods
    merged_orbits: float = DOUBLE_RING.indistinguishable_orbits
    about_factor: float = ABOUT_FACTOR
    together_rtol: float = DOUBLE_TOGETHER_RTOL
    phase_rtol: float = DOUBLE_PHASE_RTOL

    @property
    def window(self):
        """``(low, high)`` in the inner ring's own periods: "after about four"."""
        return (self.onset_periods / self.about_factor, self.onset_periods * self.about_factor)

    def describe(self):
        low, high = self.window
        two_h = f"{self.threshold_h:g}h"
        return (f"confirmed if below {two_h} the two onsets agree within "
                f"{self.together_rtol * 100:g} % (the rings 'acted as one'), and above {two_h} "
                "the inner ring breaks up first, after about "
                f"{self.onset_periods:g} rotation periods (its onset in its own periods "
                f"within {low:.2f}-{high:g}: a factor {self.about_factor:g} either side, the "
                "window the annulus uses for its 'after ten revolutions'), both onsets agree "
                f"within {self.phase_rtol * 100:g} % in their own rotation periods (the outer 'at "
                "its equivalent rotational phase') and the rings are indistinguishable (one "
                "radial peak: |R1 - R0| <= 2 sqrt((w0^2 + w1^2)/2)) by the printed "
                f"{self.merged_orbits:g} orbits (periods at 0.9); each side of {two_h} needs "
                "at least one run; else not reproduced (how far the rings below "
                f"{two_h} drift apart is reported, not tested: the paper does not print that "
                f"they stay within {two_h})")

    def _together(self, r):
        a, b = r["onset_periods"]
        return a is not None and b is not None and abs(a - b) <= self.together_rtol * max(a, b)

    def _inner_about_four(self, r):
        low, high = self.window
        a, b = r["onset_periods"]
        own = r["onset_own_periods"][0]
        return (a is not None and own is not None and (b is None or a < b)
                and low <= own <= high)

    def _inner_first_same_phase(self, r):
        a, b = r["onset_own_periods"]
        ta, tb = r["onset_periods"]
        return (a is not None and b is not None and ta < tb
                and abs(a - b) <= self.phase_rtol * a)

    def _merged_by_printed(self, r):
        t = r["indistinguishable_periods"]
        return t is not None and t <= self.merged_orbits * (1 + 1e-12)

    #: the tests the verdict reads (``one_band_below`` is reported, not tested)
    RULE_TESTS = ("together_below", "onset_above", "phase_above", "merged_above")

    def tests(self, rows):
        """``{"together_below", "one_band_below", "onset_above", "phase_above",
        "merged_above"}`` -> bool over ``rows`` (the verdict reads all but
        ``one_band_below``)."""
        two_h = self.threshold_h
        below = [r for r in rows if r["separation_h"] < two_h]
        above = [r for r in rows if r["separation_h"] > two_h]
        return {
            "together_below": bool(below) and all(self._together(r) for r in below),
            "one_band_below": bool(below) and all(r["max_separation_h"] < two_h
                                                  for r in below),
            "onset_above": bool(above) and all(self._inner_about_four(r) for r in above),
            "phase_above": bool(above) and all(self._inner_first_same_phase(r)
                                               for r in above),
            "merged_above": bool(above) and all(self._merged_by_printed(r) for r in above),
        }

    def __call__(self, tests):
        return criterion(all(tests.get(name, False) for name in self.RULE_TESTS))

    def of_rows(self, rows):
        """The verdict of the rows (``self(self.tests(rows))``)."""
        return self(self.tests(rows))

    def mutations(self):
        """Changes of the rows (the runs) under which the paper would be wrong: the rings
        above 2h never merge (each still apart at the end, as measured); the rings below 2h
        break up apart (the outer ring's onset 30 % later); and, which the factor-1.5
        window tolerates, both break-ups 30 % later or earlier."""
        two_h = self.threshold_h

        def above(r):
            return r["separation_h"] > two_h

        def scaled(r, f):
            return dict(r, onset_periods=[None if x is None else f * x
                                          for x in r["onset_periods"]],
                        onset_own_periods=[None if x is None else f * x
                                           for x in r["onset_own_periods"]])

        def never_merged(rows):
            return ([dict(r, indistinguishable_periods=None) if above(r) else r
                     for r in rows],)

        def apart_below(rows):
            out = []
            for r in rows:
                if not above(r):
                    a, b = r["onset_periods"]
                    r = dict(r, onset_periods=[a, None if b is None else 1.3 * b])
                out.append(r)
            return (out,)

        return (Mutation("rings > 2h apart never merge", never_merged),
                Mutation("rings < 2h apart break up apart (outer onset +30 %)", apart_below),
                Mutation("break-up times +30 %", lambda rows: ([scaled(r, 1.3) for r in rows],)),
                Mutation("break-up times -30 %", lambda rows: ([scaled(r, 0.7) for r in rows],)))

    def reference(self):
        """Made-up runs, one each side of 2h, as the paper describes them."""
        below = {"separation_h": 1.0, "onset_periods": [4.0, 4.1], "max_separation_h": 1.1,
                 "onset_own_periods": [4.1, 4.2], "indistinguishable_periods": None}
        above = {"separation_h": 3.0, "onset_periods": [3.9, 4.6],
                 "onset_own_periods": [4.1, 4.3], "indistinguishable_periods": 7.5,
                 "max_separation_h": 3.2}
        return ([below, above],)


#: the rule of ``double_ring_2h``
DOUBLE_RING_RULE = DoubleRingRule()



def onset_window():
    """``(low, high)``, in the inner ring's own rotation periods: the onsets the rule counts
    as "after four rotation periods" (:data:`DOUBLE_RING`'s ``onset_periods`` over and
    times :data:`ABOUT_FACTOR`).

    Examples
    --------
    >>> from ringtheory.claims.double_ring import onset_window
    >>> [round(x, 3) for x in onset_window()]         # 4 periods, a factor 1.5 either side
    [2.667, 6.0]
    """
    return DOUBLE_RING_RULE.window


def double_ring_verdict(rows):
    """Verdict of the double-ring runs, and the five tests it combines.

    The printed numbers are :data:`ringtheory.paper_setup.DOUBLE_RING`'s.  Below 2h
    (``threshold_h``) the two onsets must agree within 10 % (whether the rings drift more
    than 2h apart, ``one_band_below``, is reported, not tested).  Above 2h the inner ring
    breaks up first "after four rotation periods" (``onset_periods``: its onset, in its own periods, within
    :func:`onset_window`, a factor :data:`ABOUT_FACTOR` either side), the outer follows
    "at its equivalent rotational phase" (both onsets within 15 % in their own periods)
    and the rings are "indistinguishable after eight orbits" (one radial peak no later
    than ``indistinguishable_orbits`` periods at 0.9).  Each side needs at least one run:
    a test over no runs fails.

    Returns
    -------
    (str, dict)
        The verdict and ``{"together_below", "one_band_below", "onset_above",
        "phase_above", "merged_above"}``.

    Examples
    --------
    One made-up run each side of 2h, as the paper describes them:

    >>> from ringtheory.claims.double_ring import double_ring_verdict
    >>> below = {"separation_h": 1.0, "onset_periods": [4.0, 4.1], "max_separation_h": 1.1}
    >>> above = {"separation_h": 3.0, "onset_periods": [3.9, 4.6],
    ...          "onset_own_periods": [4.1, 4.3], "indistinguishable_periods": 7.5}
    >>> double_ring_verdict([below, above])[0]
    'confirmed'
    >>> verdict, tests = double_ring_verdict([below])       # no run above 2h
    >>> verdict, tests["onset_above"]
    ('not reproduced', False)
    """
    tests = DOUBLE_RING_RULE.tests(rows)
    return DOUBLE_RING_RULE(tests), tests


def claim_double_ring_2h(config):
    """``double_ring_2h``: rings < 2h apart act as one; > 2h apart break up inner first.

    Examples
    --------
    Even the tiny mode runs four double rings (~6 s);
    :func:`ringtheory.experiments.double_ring.double_ring_run` shows one run,
    :func:`double_ring_verdict` the rule.  The ledger finds the claim by its id:

    >>> from ringtheory.claims import get_claim_function
    >>> from ringtheory.claims.double_ring import claim_double_ring_2h
    >>> get_claim_function("double_ring_2h") is claim_double_ring_2h
    True
    """
    x = double_ring_series(config)
    s, h, width, noise, runs = x["settings"], x["h"], x["width"], x["noise"], x["runs"]
    rows = runs["fixed"]
    verdict, tests = double_ring_verdict(rows)
    falsified = DOUBLE_RING_RULE.falsification(rows, verdict=DOUBLE_RING_RULE.of_rows)
    verdict_ad, tests_ad = double_ring_verdict(runs["adaptive"])
    low, high = onset_window()
    four, eight = DOUBLE_RING.onset_periods, DOUBLE_RING.indistinguishable_orbits

    def fmt(x):
        return "never" if x is None else f"{x:.2f}"

    def row_lines(rows):
        return [row_line(r) for r in rows]

    def row_line(r):
        return (
            f"separation {r['separation_h']:g} h: onset inner/outer "
            f"{fmt(r['onset_periods'][0])}/{fmt(r['onset_periods'][1])} periods at 0.9 "
            f"({fmt(r['onset_own_periods'][0])}/{fmt(r['onset_own_periods'][1])} own periods), "
            f"indistinguishable at {fmt(r['indistinguishable_periods'])} periods, ring distance "
            f"max {r['max_separation_h']:.2f} h, final {r['final_separation_h']:.2f} h = "
            f"{r['final_distance_over_widths']:.2f} rms widths ({r['cost']['steps']} steps, "
            f"{r['cost']['wall_s']:.0f} s)")

    lines = row_lines(rows)

    def yn(flag):
        return "yes" if flag else "no"

    def summarise(tests):
        return (f"< 2h: onsets within 10 %: {yn(tests['together_below'])}; > 2h: inner first "
                f"after ~{four:g} periods: {yn(tests['onset_above'])}, outer at its equivalent "
                f"phase: {yn(tests['phase_above'])}, indistinguishable by {eight:g} orbits: "
                f"{yn(tests['merged_above'])} (not tested: rings < 2h stay within 2h: "
                f"{yn(tests['one_band_below'])})")

    def failing(tests):
        return [name for name in DOUBLE_RING_RULE.RULE_TESTS if not tests[name]]

    above = [r for r in rows if r["separation_h"] > DOUBLE_RING.threshold_h]
    apart = [r["final_distance_over_widths"] for r in above
             if r["indistinguishable_periods"] is None]
    stands = ("The verdict stands on " + (", ".join(failing(tests)) or "every test holding")
              + (f": above 2h the rings never merged, still {min(apart):.2f}-{max(apart):.2f} "
                 f"rms widths apart at {s['periods']:g} periods, against the paper's "
                 f"'indistinguishable after {eight:g} orbits'" if apart else "")
              + ". ")

    summary = summarise(tests)
    same = verdict_ad == verdict
    adaptive_text = (
        " Adaptive h (smoothing='adaptive', h_i = eta_h n_i^(-1/2) calibrated to h at t = 0; "
        "separations in that nominal h; "
        + ", ".join(f"{x:g}" for x in s["adaptive_separations"]) + " h): "
        + "; ".join(row_lines(runs["adaptive"]))
        + ". Under the same rule: " + summarise(tests_ad) + f"; it would give '{verdict_ad}', "
        + ("the same verdict: adaptive h does not change it." if same else
           f"not '{verdict}': adaptive h changes the verdict.")
        + " The verdict stands on the fixed-h runs, the paper's method.")
    return Claim(
        id="double_ring_2h",
        claim="Double ring: closer than 2h the rings act as one and break up like one ring; "
              f"farther than 2h the inner ring breaks up first (after ~{four:g} periods), the "
              f"outer at its equivalent rotational phase, indistinguishable after {eight:g} "
              "orbits",
        paper_value=f"2h threshold; inner first after {four:g} periods; indistinguishable after "
                    f"{eight:g} orbits",
        toolkit_value=f"{summary}; adaptive h, same rule: {verdict_ad}",
        verdict=verdict,
        evidence=(f"Mode {config.mode}. n = 200 per ring about radius 0.9, h = {h:.5f} (epsilon "
                  f"= 4/9 of the single ring), noise {noise:.3g} (the single ring's 4-period "
                  f"noise), seed 1, run to {s['periods']:g} periods. Onset = a ring's rms "
                  f"radial width about its own mean radius reaching {width:.3g} (0.1 h). "
                  + "; ".join(lines)
                  + ". " + stands + DOUBLE_RING_RULE.sentence() + cannot_fail_sentence(falsified)
                  + " Mutations: " + falsified["mutation"] + "." + adaptive_text),
        data={"rows": rows, "h": h, "noise": noise, "tests": tests,
              "onset_window_own_periods": [low, high],
              "indistinguishable_orbits": eight,
              "rows_adaptive": runs["adaptive"], "tests_adaptive": tests_ad,
              "verdict_adaptive": verdict_ad, "adaptive_changes_verdict": not same,
              "failing_tests": failing(tests), "falsification": falsified},
        **flag_fields(falsified),
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("double_ring_2h", claim_double_ring_2h),)
