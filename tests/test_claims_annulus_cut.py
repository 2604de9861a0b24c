"""The break-up time against the kernel cut: its rule, and the claim in its tiny run."""
import math

from ringtheory.claims import LedgerConfig
from ringtheory.claims.annulus import INNER_EDGE_THRESHOLDS, ONSET_FACTOR
from ringtheory.claims.annulus_cut import (
    claim_breakup_kernel_cut,
    converged_onset,
    cut_readings,
    kernel_cut_verdict,
)
from ringtheory.experiments.annulus_cut import cut_onsets
from ringtheory.paper_setup import ANNULUS


def _runs(*onsets, seed=lambda cut: 1e-9, rates=None):
    """Made-up cut runs at 3, 4, ... h: ring-0 onsets, and the growing mode's rate (7.3 per
    revolution, the measured one) and seed (default the same at every cut)."""
    rates = rates or [7.3] * len(onsets)
    return [{"cut": 3.0 + k, "onsets": {f"{t:g}": v for t in INNER_EDGE_THRESHOLDS},
             "growth": {"rate_per_rev": rates[k], "seed_dr": seed(3.0 + k)}}
            for k, v in enumerate(onsets)]


def test_rule_needs_a_converged_onset_near_ten_revolutions():
    ten = ANNULUS.breakup_revolutions
    assert kernel_cut_verdict(_runs(2.0, ten, ten + 0.05), 0.1) == "confirmed"
    # not converged: the two largest cuts still disagree
    assert kernel_cut_verdict(_runs(ten - 1, ten, ten + 0.5), 0.1) == "not reproduced"
    # converged, but far from ten revolutions (the measured case: 3.4 rev at 7 rings)
    assert kernel_cut_verdict(_runs(1.3, 3.4, 3.4), 0.1) == "not reproduced"
    # just outside the window
    far = ten * ONSET_FACTOR * 1.01
    assert kernel_cut_verdict(_runs(2.0, far, far), 0.1) == "not reproduced"
    # no break-up in the largest cut: never confirmed
    assert kernel_cut_verdict(_runs(2.0, ten, None), 0.1) == "not reproduced"
    assert converged_onset(_runs(2.0, 3.4, 3.45), 0.1, 0.1) == 3.45


def test_rule_reads_rate_and_seed_separately():
    # mutation tests on made-up runs that would otherwise confirm (converged near ten)
    ten = ANNULUS.breakup_revolutions
    onsets = (ten - 1, ten, ten + 0.05)
    assert kernel_cut_verdict(_runs(*onsets), 0.1) == "confirmed"
    # the growth rate of one cut 20 % off the others': not converged in the cut
    for k in (0, 2):
        for f in (0.8, 1.2):
            rates = [7.3, 7.3, 7.3]
            rates[k] *= f
            assert kernel_cut_verdict(_runs(*onsets, rates=rates), 0.1) == "not reproduced"
    # within the tolerance (the measured 12 % spread of single modes) it still is
    assert kernel_cut_verdict(_runs(*onsets, rates=[8.1, 7.3, 7.3]), 0.1) == "confirmed"
    # the seed is the cut's jump (the measured case: ~8e-3 e^-R^2 dr, p = 0.96), or follows it
    # at half its exponent: the onset is the cut's, not the model's
    for p in (1.0, 0.5):
        seed = (lambda c, p=p: 8e-3 * math.exp(-p * c * c))
        assert kernel_cut_verdict(_runs(*onsets, seed=seed), 0.1) == "not reproduced"
    # a seed 10x smaller at each larger cut is p = ln 10 / 7 ~ 0.33 per unit R^2 from 3 to
    # 4h: below the exponent, so not "the cut's"
    seed = (lambda c: 1e-6 * 10.0 ** -(c - 3.0))
    x = cut_readings(_runs(*onsets, seed=seed))
    assert 0.25 < x["seed_exponent"] < 0.5
    # the break-up time -30 % / +30 %: 7 and 13 rev are inside the window (6.7-15), 5 is not
    for f, want in ((0.7, "confirmed"), (1.3, "confirmed"), (0.5, "not reproduced")):
        got = kernel_cut_verdict(_runs(*(f * o for o in onsets)), 0.1)
        assert got == want, f
    # the shifted kernel's runs are not part of the convergence series
    runs = _runs(*onsets) + [{"kernel": "shifted", "cut": 3.0, "onsets": {
        f"{t:g}": 1.0 for t in INNER_EDGE_THRESHOLDS}, "growth": None}]
    assert kernel_cut_verdict(runs, 0.1) == "confirmed"


def test_growing_mode_fit_and_linear_end():
    # a mode growing e^(3 t) per revolution from 1e-9 dr beside a steady one: rate, seed and
    # the end of its linear growth (1e-2 dr) recovered from the records
    from ringtheory.experiments.annulus import revolution_r1
    from ringtheory.experiments.annulus_cut import growing_mode, linear_end

    rev = revolution_r1()
    recs = [{"t": k * 0.1 * rev, "scatter": [min(1e-9 * math.exp(0.3 * k), 1.0)],
             "modes0": [5e-4, 1e-9 * math.exp(0.3 * k), 1e-12]} for k in range(1, 80)]
    g = growing_mode(recs, 1.0, t_end=4.0 * rev)
    assert g["m"] == 2 and abs(g["rate_per_rev"] - 3.0) < 1e-9
    assert abs(g["seed_dr"] / 1e-9 - 1) < 1e-9 and g["samples"] == 40
    assert abs(linear_end(recs, 1.0) / rev - math.log(1e-2 / 1e-9) / 3.0) < 1e-9


def test_onsets_from_records():
    from ringtheory.experiments.annulus import revolution_r1

    rev = revolution_r1()
    recs = [{"t": k * rev, "scatter": [0.01 * 3 ** k]} for k in range(5)]
    on = cut_onsets(recs, dr=1.0, thresholds=(0.1, 0.3))
    # scatter 0.01, 0.03, 0.09, 0.27, 0.81: 0.1 crossed between 2 and 3 (log-linear)
    assert 2 < on["0.1"] < 3 and 3 < on["0.3"] < 4
    assert cut_onsets(recs, dr=1.0, thresholds=(5.0,)) == {"5": None}


def test_tiny_claim_runs_and_its_verdict_follows_from_its_data(tmp_path):
    cfg = LedgerConfig(out=tmp_path, progress=False, tiny=True)
    c = claim_breakup_kernel_cut(cfg)
    assert c.id == "breakup_kernel_cut"
    assert [(r["kernel"], r["cut"]) for r in c.data["runs"]] == [
        ("cut", 3.0), ("cut", 4.0), ("shifted_force", 3.0)]
    assert c.verdict == kernel_cut_verdict(c.data["runs"], c.data["tolerance_revolutions"])
    # resumed from its checkpoints: the same claim
    again = claim_breakup_kernel_cut(cfg)
    assert again.data == c.data and again.verdict == c.verdict


def test_other_kernels_are_read_beside_the_cut_one():
    from ringtheory.claims.annulus_cut import _kernel_reading

    def run(kernel, onset, seed):
        return {"kernel": kernel, "cut": 3.0, "onsets": {f"{t:g}": onset
                                                         for t in INNER_EDGE_THRESHOLDS},
                "growth": {"rate_per_rev": 7.3, "seed_dr": seed}}

    cut = run("cut", 1.29, 1e-6)
    assert "is not the seed" in _kernel_reading(run("shifted", 1.28, 1.1e-6), cut, 0.1)
    got = _kernel_reading(run("shifted_force", 1.71, 4.8e-8), cut, 0.1)
    assert "is a seed" in got and "21 x lower" in got and "+0.42 rev later" in got
    assert "not decided" in _kernel_reading(run("shifted", None, 1e-6), cut, 0.1)
