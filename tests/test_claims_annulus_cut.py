"""The break-up time against the kernel cut: its rule, and the claim in its tiny run."""

from ringtheory.claims import LedgerConfig
from ringtheory.claims.annulus import INNER_EDGE_THRESHOLDS, ONSET_FACTOR
from ringtheory.claims.annulus_cut import (
    claim_breakup_kernel_cut,
    converged_onset,
    kernel_cut_verdict,
)
from ringtheory.experiments.annulus_cut import cut_onsets
from ringtheory.paper_setup import ANNULUS


def _runs(*onsets):
    return [{"cut": 3.0 + k, "onsets": {f"{t:g}": v for t in INNER_EDGE_THRESHOLDS}}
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
    assert [r["cut"] for r in c.data["runs"]] == [3.0, 4.0]
    assert c.verdict == kernel_cut_verdict(c.data["runs"], c.data["tolerance_revolutions"])
    # resumed from its checkpoints: the same claim
    again = claim_breakup_kernel_cut(cfg)
    assert again.data == c.data and again.verdict == c.verdict
