"""The verdict rules of the measured claims: each can give every verdict it claims to.

The SPH runs are expensive; their rules are plain functions of the evidence, so
here each is fed evidence that passes and evidence pushed past the rule (a
measurement perturbed beyond its tolerance), and must answer accordingly.
"""
import math

import pytest

from ringtheory.claims import annulus, double_ring, ring


def _growth_rows(measured_over_paper, measured_over_full):
    return [{"measured": 1.0, "paper": 1.0 / measured_over_paper, "full": 1.0 / measured_over_full}]


@pytest.mark.parametrize("dev_paper, dev_full, want", [
    (1.002, 1.002, "confirmed"),        # the measurement's own ~0.2 %
    (1.05, 1.002, "corrected"),         # only the full linearisation within 1 %
    (1.05, 1.05, "not reproduced"),     # neither
])
def test_growth_verdict(dev_paper, dev_full, want):
    assert ring.growth_verdict(_growth_rows(dev_paper, dev_full)) == want


def _onset_rows(ratio):
    return [{"measured_periods": 4.0 * ratio, "predicted_periods": 4.0},
            {"measured_periods": 3.9, "predicted_periods": 4.0}]


def _roundoff(measured, precision="float32"):
    return [{"precision": precision, "measured_periods": measured,
             "predicted_periods": measured}]


def test_onset_verdict():
    assert ring.onset_verdict(_onset_rows(1.02), _roundoff(4.9)) == "confirmed"
    assert ring.onset_verdict(_onset_rows(1.2), _roundoff(4.9)) == "not reproduced"  # 20 % late
    # the round-off-seeded ring breaks up too late (float64: ~13 periods) or too early
    assert ring.onset_verdict(_onset_rows(1.02), _roundoff(12.6, "float64")) == "not reproduced"
    assert ring.onset_verdict(_onset_rows(1.02), _roundoff(2.5)) == "not reproduced"
    never = [{"measured_periods": None, "predicted_periods": 4.0}]
    assert ring.onset_verdict(never, _roundoff(4.9)) == "not reproduced"
    assert ring.onset_verdict(_onset_rows(1.02), _roundoff(None)) == "not reproduced"


def test_fig2_verdict():
    # the quick ledger's measured sequence (widths, eccentricities at 0.2, 4.1, 5.8 periods)
    w, e, onset = [4.4e-7, 2.6e-3, 1.25e-2], [2.9e-4, 9.5e-4, 1.9e-3], 2.46e-3
    assert ring.fig2_verdict(w, e, onset) == "confirmed"
    assert ring.fig2_verdict([w[0], w[1], 2 * w[1]], e, onset) == "not reproduced"   # no growth
    assert ring.fig2_verdict(w, [e[0], e[1], e[0]], onset) == "not reproduced"       # not eccentric
    assert ring.fig2_verdict(w, e, onset, (0.2, 4.1, 5.8)) == "confirmed"
    # the same rule in every mode: snapshots at other times (the tiny test's 0.2 and 1
    # periods) or missing ones cannot confirm the printed sequence
    assert ring.fig2_verdict(w[:2], e[:2], onset, (0.2, 1.0)) == "not reproduced"
    assert ring.fig2_verdict(w, e, onset, (0.2, 4.0, 5.8)) == "not reproduced"
    assert ring.fig2_verdict(w[:2], e, onset) == "not reproduced"


def _dr_row(sep, onsets, own, merged, max_sep):
    return {"separation_h": sep, "onset_periods": onsets, "onset_own_periods": own,
            "indistinguishable_periods": merged, "max_separation_h": max_sep}


def test_double_ring_verdict():
    good = [_dr_row(1.0, [4.0, 4.1], [4.2, 4.0], 1.0, 1.5),
            _dr_row(3.0, [3.8, 4.3], [4.1, 4.2], 7.5, 4.0)]
    assert double_ring.double_ring_verdict(good)[0] == "confirmed"
    # the rings below 2h drifting past 2h (as in the quick ledger) is reported, not tested:
    # the paper does not print that they stay within 2h
    drift = [dict(good[0], max_separation_h=2.5), good[1]]
    verdict, tests = double_ring.double_ring_verdict(drift)
    assert verdict == "confirmed" and not tests["one_band_below"]
    # the quick ledger's failure the verdict stands on: the rings above 2h never merge
    never = [good[0], dict(good[1], indistinguishable_periods=None)]
    verdict, tests = double_ring.double_ring_verdict(never)
    assert verdict == "not reproduced" and not tests["merged_above"]
    outer_first = [good[0], dict(good[1], onset_periods=[4.3, 3.8])]
    assert double_ring.double_ring_verdict(outer_first)[0] == "not reproduced"
    # "indistinguishable after eight orbits": one peak by 8 orbits, not by 10
    assert double_ring.double_ring_verdict([good[0], dict(good[1], indistinguishable_periods=8.0)]
                                           )[0] == "confirmed"
    verdict, tests = double_ring.double_ring_verdict(
        [good[0], dict(good[1], indistinguishable_periods=9.0)])
    assert verdict == "not reproduced" and not tests["merged_above"]
    # "broke up first after four rotation periods": the inner onset (own periods) within a
    # factor 1.5 of 4, i.e. 2.67-6, and the outer at the same phase
    low, high = double_ring.onset_window()
    assert (low, high) == pytest.approx((4.0 / 1.5, 6.0))
    for own, want in ((5.9, "confirmed"), (6.2, "not reproduced"), (2.7, "confirmed"),
                      (2.6, "not reproduced")):
        row = dict(good[1], onset_periods=[own, own * 1.05], onset_own_periods=[own, own * 1.02])
        verdict, tests = double_ring.double_ring_verdict([good[0], row])
        assert verdict == want and tests["onset_above"] is (want == "confirmed"), own
    # an empty side of 2h tests nothing there: it fails
    for rows in ([good[0]], [good[1]], []):
        verdict, tests = double_ring.double_ring_verdict(rows)
        assert verdict == "not reproduced", rows
    assert not double_ring.double_ring_verdict([good[0]])[1]["merged_above"]
    assert not double_ring.double_ring_verdict([good[1]])[1]["together_below"]


REV = 2 * 3.141592653589793 * 0.8**1.5  # one revolution at r1


def _series(l1=0.03, end_rev=12.0, breakup=None, **kw):
    revs = [0.05 * k for k in range(1, 21)] + [1 + 0.25 * k for k in range(1, int((end_rev - 1) / 0.25) + 1)]
    return dict({"n_rings": 7, "smoothing": "fixed", "h_over_dr": 1.5,
                 "t": [r * REV for r in revs], "l1": [l1] * len(revs),
                 "breakup_revolutions": breakup}, **kw)


def test_fig1_verdict():
    good = _series()
    assert annulus.fig1_verdict([good])[0] == "confirmed"
    # mutation: one late sample (9 revolutions) at L1 = 0.06
    late = _series()
    i = min(range(len(late["t"])), key=lambda k: abs(late["t"][k] - 9 * REV))
    late["l1"][i] = 0.06
    verdict, checks = annulus.fig1_verdict([late])
    assert verdict == "not reproduced"
    assert checks[0]["first_above_t"] == late["t"][i] and checks[0]["held_until_t"] < 9 * REV
    # ... unless the break-up came before it: the rule's horizon is min(break-up, 10 rev)
    assert annulus.fig1_verdict([dict(late, breakup_revolutions=8.0)])[0] == "confirmed"
    # ... but not a break-up before the paper's window (6.7-15 rev): the 21-ring h = dr run
    # of --full broke at 0.235 rev with L1 <= 0.05 until then, which is no agreement "until
    # the break-up after ten revolutions"
    early = _series()
    early["l1"] = [0.03 if t <= 0.3 * REV else 0.3 for t in early["t"]]
    verdict, checks = annulus.fig1_verdict([dict(early, breakup_revolutions=0.235)])
    assert verdict == "not reproduced" and not checks[0]["late_enough"] and checks[0]["reached"]
    assert annulus.fig1_verdict([dict(late, breakup_revolutions=6.5)])[0] == "not reproduced"
    assert annulus.fig1_verdict([dict(late, breakup_revolutions=6.7)])[0] == "confirmed"
    # a run that ended before its horizon (no break-up seen, 5 revolutions) cannot confirm
    assert annulus.fig1_verdict([_series(end_rev=5.0)])[0] == "not reproduced"
    # the agreement at t <= 1 alone is not enough (the sub-interval of the old rule)
    early_only = _series()
    early_only["l1"] = [0.03 if t <= 1.0 else 0.3 for t in early_only["t"]]
    assert annulus.fig1_verdict([early_only])[0] == "not reproduced"
    # some run holding is enough; skipped runs do not count
    skipped = {"n_rings": 7, "smoothing": "adaptive", "h_over_dr": None, "skipped": "no builder"}
    assert annulus.fig1_verdict([late, skipped, good])[0] == "confirmed"
    assert annulus.fig1_verdict([skipped])[0] == "not reproduced"


def _onsets(r0_01=9.0, r0_03=9.6, others=(10.0, 10.5, 11.0)):
    return {"0.03": [1.0, 1.0, 1.0, 1.0], "0.1": [r0_01, *others],
            "0.3": [r0_03, *(None if o is None else o + 0.5 for o in others)],
            "1": [None, None, None, None]}


def test_inner_edge_verdict():
    v = {"n_rings": 4, "smoothing": "fixed", "h_over_dr": 1.5, "onsets": _onsets()}
    assert annulus.inner_edge_verdict([v]) == "confirmed"
    assert annulus.inner_edge_verdict([dict(v, onsets=_onsets(r0_01=1.84, r0_03=2.1))]) \
        == "not reproduced"                                                    # too early
    assert annulus.inner_edge_verdict([dict(v, onsets=_onsets(others=(8.0, 10, 11)))]) \
        == "not reproduced"                                                    # ring 1 first
    assert annulus.inner_edge_verdict([dict(v, onsets=_onsets(r0_03=16.0))]) \
        == "not reproduced"                                   # not robust to the threshold
    assert annulus.inner_edge_verdict([dict(v, onsets=_onsets(r0_01=None, r0_03=None))]) \
        == "not reproduced"                                                    # never
    assert annulus.inner_edge_verdict([{"skipped": "no builder"}, v]) == "confirmed"


def test_a_paused_run_is_undecided_for_fig1_only_while_it_is_within_tolerance():
    """A run the budget paused before its horizon (5 of 10 revolutions) cannot confirm,
    and is undecided while every sample so far is within L1 <= 0.05; a sample above it
    settles the rule against the run, whatever the rest would show."""
    paused = _series(end_rev=5.0, paused=True)
    verdict, checks = annulus.fig1_verdict([paused])
    assert verdict == "not reproduced" and checks[0]["undecided"]
    paused["l1"][3] = 0.06
    assert not annulus.fig1_verdict([paused])[1][0]["undecided"]
    # a run that ended by itself (not paused) is settled; a paused run past its horizon too
    assert not annulus.fig1_verdict([_series(end_rev=5.0)])[1][0]["undecided"]
    done = annulus.fig1_verdict([_series(paused=True)])
    assert done[0] == "confirmed" and not done[1][0]["undecided"]


@pytest.mark.parametrize("onsets, cut, want", [
    (_onsets(r0_01=None, r0_03=None, others=(None, None, None)), 2.0, True),   # nothing yet
    (_onsets(r0_01=9.0, r0_03=None, others=(None, None, None)), 9.2, True),    # half settled
    (_onsets(r0_01=9.0, r0_03=9.6), 12.0, False),          # settled for (the rule holds)
    (_onsets(r0_01=1.4, r0_03=None, others=(None, None, None)), 2.0, False),   # too early
    (_onsets(r0_01=None, r0_03=None, others=(1.0, None, None)), 2.0, False),   # ring 1 first
    (_onsets(r0_01=None, r0_03=None, others=(None, None, None)), 16.0, False),  # window past
])
def test_inner_edge_undecided_reads_what_the_rest_of_a_paused_run_could_change(onsets, cut,
                                                                                want):
    v = {"n_rings": 4, "smoothing": "fixed", "h_over_dr": 1.5, "onsets": onsets,
         "revolutions": [0.05, cut], "paused": True}
    assert annulus.inner_edge_undecided(v) is want
    assert annulus.inner_edge_undecided(dict(v, paused=False)) is False


def test_nu_verdict():
    good = {"patch": 0.955, "decay": 1.049, "torque": 1.0}
    assert annulus.nu_verdict(good) == "confirmed"
    # one measurement off by more than 5 %: the SPH force has another viscosity
    for name in good:
        for off in (0.90, 3.0):
            assert annulus.nu_verdict(dict(good, **{name: off})) == "not reproduced"
    # a measurement missing or not a number: the law was not tested
    for unfitted in (None, float("nan"), float("inf"), -float("inf"), 0.0, -1.0):
        assert annulus.nu_verdict(dict(good, torque=unfitted)) == "not reproduced", unfitted
    assert annulus.nu_verdict({"patch": 1.0, "decay": 1.0}) == "not reproduced"
    assert annulus.nu_verdict(None) == "not reproduced"


def _departed(n, t_dep, interval=0.05 * REV, steps_per_time=50.0, cpu_us=10.0):
    # a fixed h = 1.5 dr run that first reaches L1 = 0.1 at t_dep
    from ringtheory.experiments.annulus import annulus_particles

    fa = {"t": t_dep, "revolutions": t_dep / REV, "sample_interval_t": interval}
    return {"n_rings": n, "smoothing": "fixed", "h_over_dr": 1.5, "t": [t_dep],
            "first_above": {"0.05": fa, "0.1": fa}, "n_particles": annulus_particles(n),
            "cost": {"steps_per_time": steps_per_time * (n / 7) ** 2,
                     "cpu_us_per_particle_step": cpu_us}}


def test_departure_scaling_and_remedy1_cost():
    # the departure time doubles from 7 to 14 rings: p = 1; 10 revolutions from a departure
    # of 2.5 revolutions at 14 rings need 4x the rings, 56
    series = [_departed(7, 1.25 * REV), _departed(14, 2.5 * REV),
              dict(_departed(14, 9.0), h_over_dr=2.0),            # another h: not read
              {"n_rings": 21, "smoothing": "fixed", "h_over_dr": 1.5, "skipped": "x"}]
    sc = annulus.departure_scaling(series)
    assert [q["n_rings"] for q in sc["points"]] == [7, 14]
    assert sc["exponent"] == pytest.approx(1.0)
    # the sampling resolution (half an interval of 0.05 rev at 1.25 rev: 2 %) widens p
    assert sc["exponent_upper"] == pytest.approx(1.0 + 2 * 0.02 / math.log(2.0))
    rc = annulus.remedy1_cost(series, sc)
    assert rc["steps_exponent"] == pytest.approx(2.0)
    central = rc["needed"][0]
    assert central["n_rings"] == pytest.approx(56.0)
    # CPU = cost per particle-step x particles x steps per unit time x ten revolutions
    from ringtheory.experiments.annulus import annulus_particles

    want = 10e-6 * annulus_particles(56) * 50.0 * (56 / 7) ** 2 * 10 * REV
    assert central["cpu_s"] == pytest.approx(want, rel=1e-3)  # particles rounded to int
    assert rc["unbounded"] is False
    # no growth with the number of rings (as measured at fixed h/dr): unbounded
    flat = [_departed(7, 1.7), _departed(11, 1.7), _departed(21, 1.7)]
    sc = annulus.departure_scaling(flat)
    assert sc["exponent"] == pytest.approx(0.0, abs=1e-12) and sc["exponent_upper"] > 0
    rc = annulus.remedy1_cost(flat, sc)
    assert rc["needed"][0]["n_rings"] is None and rc["unbounded"] is False
    # beyond the float range it says so (None), never inf
    assert rc["needed"][1]["n_rings"] is None or math.isfinite(rc["needed"][1]["n_rings"])
    falling = [_departed(7, 2.0, interval=1e-3), _departed(11, 1.0, interval=1e-3)]
    rc = annulus.remedy1_cost(falling, annulus.departure_scaling(falling))
    assert rc["unbounded"] is True
    # with the integrator's step limits in the data: dt = min(orbital, viscous ~ N^-2)
    limited = [dict(x, cost=dict(x["cost"], dt_orbital_t0=0.02, dt_viscous_t0=0.04))
               for x in series[:2]]
    rc = annulus.remedy1_cost(limited, annulus.departure_scaling(limited))
    # 14 rings: viscous 0.04 -> orbital-limited, 0.02; 56 rings: 0.04 (14/56)^2 = 0.0025
    assert rc["cost"]["steps_14_rings"] == pytest.approx(10 * REV / 0.02)
    assert rc["cost"]["steps_41_rings"] == pytest.approx(10 * REV / (0.04 * (14 / 41) ** 2))
    # one ring number: no scaling, no extrapolation
    one = annulus.departure_scaling([_departed(7, 1.7)])
    assert one["exponent"] is None and annulus.remedy1_cost([_departed(7, 1.7)], one)["needed"] == []


def test_follows_to_inner_edge_breakup_needs_both_rules():
    good = _series(breakup=9.0, onsets=_onsets())
    assert annulus.follows_to_inner_edge_breakup([good]) == ["7 rings, h = 1.5 dr"]
    early = _series(breakup=9.0, onsets=_onsets(r0_01=1.84, r0_03=2.1))
    assert annulus.follows_to_inner_edge_breakup([early]) == []
    bad_l1 = dict(good, l1=[0.2] * len(good["l1"]))
    assert annulus.follows_to_inner_edge_breakup([bad_l1]) == []


def test_no_verdict_rule_reads_the_mode():
    """Tiny mode shrinks settings (resolution, duration), never a rule: no verdict function
    of a claims module takes ``tiny`` (or the config), so every mode answers by one rule."""
    import importlib
    import inspect

    from ringtheory.claims import REGISTRY

    for module in sorted({m for _, m, _ in REGISTRY}):
        mod = importlib.import_module(f"ringtheory.claims.{module}")
        for name, fn in inspect.getmembers(mod, inspect.isfunction):
            if name.endswith("_verdict") and fn.__module__ == mod.__name__:
                params = set(inspect.signature(fn).parameters)
                assert not params & {"tiny", "config", "mode"}, (module, name, params)
